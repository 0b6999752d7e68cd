"""dtraj from Python: read or generate a case, fly its ensemble, read the results.

    import dtraj
    case = dtraj.load_case("examples/pad/case.toml")   # or dtraj.parse_case(toml_text, path)
    case = dtraj.scenario({"debris": {...}, ...})       # or built in Python (dtraj.scenario's doc)
    case.samples = 2000                                # the [monte_carlo] ensemble size
    result = dtraj.run(case, threads=2, progress=print)
    result.summary.to_pandas()                         # summary.csv's columns
    result.probabilities                               # statistics/probabilities.csv's, a dict of arrays
    result.drivers                                     # statistics/drivers.csv: what drives each event
    result.replay(17)                                  # sample 17's time history

The engine runs with the GIL released, on `threads` oneTBB threads. Results
are the CLI's, bit for bit, for the same case: the tables hold the columns of
the files `dtraj run` writes (docs/case_format.md, "Outputs"), as dicts of
NumPy arrays (numbers float64, text object arrays).

Ctrl-C (SIGINT) during `run` stops the engine as it does the CLI's: no new
sample starts, the finished ones are kept, and `run` returns them with
`result.interrupted` True and a RuntimeWarning instead of raising
KeyboardInterrupt, so that the work done is not lost. A `progress` callback
that raises KeyboardInterrupt, or a `cancel` callable that returns True,
does the same; any other exception from a callback stops the run and is
raised.
"""

from collections import namedtuple
import warnings

import numpy as np

from . import _dtraj
from .scenario import AeroTable, Mesh, mesh, parse_aero, read_aero, scenario_text, sphere_aero, write_scenario

__all__ = ["AeroTable", "Case", "InputError", "Mesh", "Progress", "Result", "Table", "load_case", "mesh",
           "merge", "parse_aero", "parse_case", "read_aero", "run", "run_shard", "scenario", "scenario_text", "shard_ranges",
           "force_simd_target", "simd_target", "simd_targets", "sphere_aero", "write_scenario"]

# The SIMD target the batch paths run on, e.g. "AVX3, 8 lanes" (chosen at run
# time for this CPU), the targets this CPU can run (best first), and forcing
# one ("AVX2", ...; "best" to choose again): results are the same bit for bit
# on every target, only the speed differs (`dtraj --simd` on the command line).
simd_target = _dtraj.simd_target
simd_targets = _dtraj.simd_targets
force_simd_target = _dtraj.force_simd_target

# A bad input file: a ValueError with `file`, `line` (0: the file as a whole)
# and `message` (str(e) is "FILE:LINE: message", as the CLI prints it).
InputError = _dtraj.InputError

# What a progress callback receives: samples of the range finished, samples in
# the range, seconds since the run started.
# targets: a precision-driven run's targets as of its last look, a list of
# dicts (event, name, count, samples, p, lo, hi, met); None otherwise
Progress = namedtuple("Progress", ["done", "total", "elapsed_s", "targets"], defaults=[None])


class Table(dict):
    """Columns in file order: name -> NumPy array (float64, or object for text).

    Number columns of the summary, events, statistics and replays are views of
    the engine's own column vectors (no copy); text columns are copied into
    object arrays."""

    @classmethod
    def _from_columns(cls, columns):
        t = cls()
        for name, values in columns:
            t[name] = values if isinstance(values, np.ndarray) else np.array(values, dtype=object)
        return t

    @property
    def rows(self):
        return len(next(iter(self.values()))) if self else 0

    def to_pandas(self):
        import pandas

        return pandas.DataFrame(dict(self), columns=list(self))

    def __repr__(self):
        return f"<dtraj.Table {self.rows} rows: {', '.join(self)}>"


class Case:
    """A case read from a TOML case file (validated, with everything it refers
    to loaded). Change what a notebook varies here; for anything else, edit the
    TOML text and parse it again (`parse_case`)."""

    def __init__(self, native, threads=0):
        self._native = native
        self.threads = threads  # default of run(): engine threads, 0: all cores

    path = property(lambda self: self._native.path, doc="the case file as given")
    monte_carlo = property(lambda self: self._native.monte_carlo, doc="has a [monte_carlo] ensemble")
    releases = property(lambda self: self._native.releases, doc="release ids")
    debris = property(lambda self: self._native.debris, doc="debris class names")
    surfaces = property(lambda self: self._native.surfaces, doc="facility surface names")
    warnings = property(lambda self: self._native.warnings, doc="load-time findings (not errors)")
    size = property(lambda self: self._native.size, doc="samples of the run: the ensemble, or the releases")

    @property
    def name(self):
        return self._native.name

    @name.setter
    def name(self, value):
        self._native.name = str(value)

    @property
    def samples(self):
        """The [monte_carlo] ensemble size (as --samples sets it)."""
        return self._native.samples

    @samples.setter
    def samples(self, n):
        self._require_monte_carlo("samples")
        if int(n) != n or n < 1:
            raise ValueError(f"samples: expected a whole number >= 1, got {n!r}")
        self._native.samples = int(n)

    @property
    def seed(self):
        """The [monte_carlo] seed (Philox key)."""
        return self._native.seed

    @seed.setter
    def seed(self, s):
        self._require_monte_carlo("seed")
        if int(s) != s or not 0 <= s < 2**64:
            raise ValueError(f"seed: expected a whole number in [0, 2^64), got {s!r}")
        self._native.seed = int(s)

    @property
    def statistics(self):
        """Whether the run computes the statistics ([statistics] enabled)."""
        return self._native.statistics

    @statistics.setter
    def statistics(self, on):
        self._native.statistics = bool(on)

    def copy(self):
        return Case(_dtraj.Case(self._native), self.threads)

    def _require_monte_carlo(self, what):
        if not self.monte_carlo:
            raise ValueError(f"{what}: the case has no [monte_carlo] ensemble")

    def __repr__(self):
        kind = f"Monte Carlo, {self.samples} samples, seed {self.seed}" if self.monte_carlo else f"{self.size} releases"
        return f"<dtraj.Case {self.name!r} ({self.path}): {kind}>"


def load_case(path):
    """Reads and validates a case file (the CLI's reader); raises InputError."""
    return Case(_dtraj.read_case(str(path)))


def parse_case(text, path="case.toml"):
    """A case from TOML text: `path` names it in messages, and relative paths
    inside the text resolve against its folder."""
    return Case(_dtraj.parse_case(text, str(path)))


def run_shard(case, begin, end, folder, threads=0, batch=0):
    """Flies samples [begin, end) of `case` into `folder` as part files with a
    manifest (`dtraj run --range A:B`): a shard for `merge`. A folder that
    already holds parts of this shard keeps them and flies what is missing.
    Returns a dict: begin, end, flown, seconds, missing (ranges still to fly),
    warnings. Runs with the GIL released, so Dask (or threads) can fan out."""
    return _dtraj.run_shard(case._native, int(begin), int(end), str(folder), int(threads), int(batch))


def merge(case, shards, out, threads=0, history=True):
    """Writes into `out` the result set of `case` from its shard folders
    (`dtraj merge`): checks that they are of this case and its inputs and
    cover the ensemble once, and writes what one run of the whole ensemble
    writes (summary, events, statistics, histories, ParaView), byte for byte.
    Returns a dict: samples, finished, contacts, histories, file paths."""
    return _dtraj.merge(case._native, [str(s) for s in shards], str(out), int(threads), bool(history))


def shard_ranges(samples, shards):
    """[begin, end) of each of `shards` near-equal parts of `samples` (as
    `dtraj run --shard i/N` cuts them)."""
    q, r = divmod(int(samples), int(shards))
    starts = [i * q + min(i, r) for i in range(int(shards) + 1)]
    return list(zip(starts[:-1], starts[1:]))


def scenario(tables, path="scenario.toml"):
    """A case built in Python: `tables` are the case file's sections as dicts
    (docs/case_format.md), with AeroTable and Mesh objects where files would
    be named (see dtraj.scenario_text and the dtraj.scenario module's doc).
    Validated as a case file is; an InputError names `path` and the line of
    scenario_text(tables) with the offending key. Relative paths in it
    (a CFD field, a release CSV) resolve against the folder of `path`."""
    from .scenario import scenario_native

    return Case(scenario_native(tables, path))


class Result:
    """A finished (or interrupted) run. Tables are built on first use."""

    def __init__(self, session):
        self._s = session
        self._cache = {}

    begin = property(lambda self: self._s.begin, doc="first sample id of the range flown")
    end = property(lambda self: self._s.end, doc="one past the last")
    finished = property(lambda self: self._s.finished, doc="samples flown to their end")
    interrupted = property(lambda self: self._s.interrupted, doc="stopped before every sample of the range finished")
    seconds = property(lambda self: self._s.seconds, doc="wall time of the flight")
    samples = property(lambda self: self._s.samples, doc="samples in the whole ensemble")

    def _table(self, name):
        if name not in self._cache:
            columns = getattr(self._s, name)()
            self._cache[name] = None if columns is None else Table._from_columns(columns)
        return self._cache[name]

    summary = property(lambda self: self._table("summary"), doc="summary.csv: a row per finished sample")
    events = property(lambda self: self._table("events"), doc="events.csv: a row per surface contact")
    probabilities = property(lambda self: self._table("probabilities"),
                             doc="statistics/probabilities.csv (None without statistics)")
    envelopes = property(lambda self: self._table("envelopes"), doc="statistics/envelope.csv")
    impact_planes = property(lambda self: self._table("impact_planes"), doc="statistics/impact_planes.csv")
    zones = property(lambda self: self._table("zones"), doc="statistics/zones.csv")
    energies = property(lambda self: self._table("energies"), doc="statistics/energies.csv")
    targets = property(lambda self: self._table("targets"),
                       doc="statistics/targets.csv of a precision-driven run ([monte_carlo] target; else None)")
    stopped_by = property(lambda self: self._s.stopped_by,
                          doc='a precision-driven run: "targets", "max_samples" or "interrupted"; else None')
    shadow = property(lambda self: self._table("shadow"),
                      doc="statistics/shadow.csv: each event in 6-DOF and its 3-DOF shadow, paired "
                          "(None without [statistics] shadow_3dof)")
    shadow_samples = property(lambda self: self._table("shadow_samples"),
                              doc="statistics/shadow_samples.csv: the samples whose outcome differs between the modes")
    drivers = property(lambda self: self._table("drivers"),
                       doc="statistics/drivers.csv: per event, each drawn input's first-order index and quantiles")

    @property
    def impacts(self):
        """statistics/impacts_<surface>.csv: surface name ("ground" first) -> density bins."""
        if "impacts" not in self._cache:
            bins = self._s.impacts()
            self._cache["impacts"] = None if bins is None else {s: Table._from_columns(c) for s, c in bins}
        return self._cache["impacts"]

    def replay(self, k):
        """Sample k flown again alone on the scalar path: its time history
        (trajectories/<id>.csv's columns)."""
        return Table._from_columns(self._s.replay(int(k)))

    def __repr__(self):
        state = " (interrupted)" if self.interrupted else ""
        return f"<dtraj.Result samples {self.begin}..{self.end}: {self.finished} finished in {self.seconds:.3g} s{state}>"


def run(case, threads=None, begin=0, end=None, progress=None, batch_samples=65536, cancel=None):
    """Flies the samples [begin, end) of `case` (global sample ids; end None:
    the whole ensemble) and returns a Result.

    threads: engine threads (None: case.threads; 0: all cores). progress:
    called with a Progress on this thread about every 0.1 s and at the end.
    cancel: a callable polled as often; returning True stops the run.
    Ctrl-C, or KeyboardInterrupt from `progress`, stops it too: the finished
    samples are returned, `interrupted` set, with a RuntimeWarning."""
    if threads is None:
        threads = case.threads
    if threads < 0:
        raise ValueError(f"threads: expected 0 (all cores) or more, got {threads}")
    if batch_samples < 1:
        raise ValueError(f"batch_samples: expected 1 or more, got {batch_samples}")
    if end is None:
        end = 2**64 - 1

    def poll(done, total, elapsed_s, targets=None):
        if progress is not None:
            progress(Progress(done, total, elapsed_s, targets))
        return bool(cancel()) if cancel is not None else False

    session, error = _dtraj.run(case._native, int(threads), int(begin), int(end), int(batch_samples), poll)
    if error is not None and not isinstance(error, KeyboardInterrupt):
        raise error
    result = Result(session)
    if error is not None:
        warnings.warn(
            f"dtraj.run: interrupted: {result.finished} of {result.end - result.begin} samples finished; "
            "the result holds those",
            RuntimeWarning,
            stacklevel=2,
        )
    return result
