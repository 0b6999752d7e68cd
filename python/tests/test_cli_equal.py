"""The Python path gives the CLI's numbers, bit for bit, for the same case."""

import numpy as np

import dtraj
from conftest import ROOT, assert_table_equals_csv, read_csv, run_cli


def test_monte_carlo_summary_and_statistics_equal_the_cli(mc_case, tmp_path):
    out = tmp_path / "mc"
    run_cli("run", ROOT / "examples/monte_carlo/case.toml", "--samples", 200, "--no-history", "--out", out)
    case = mc_case.copy()
    case.samples = 200
    r = dtraj.run(case, threads=2)
    assert not r.interrupted and r.finished == 200 and r.summary.rows == 200
    assert_table_equals_csv(r.summary, out / "summary.csv")
    assert_table_equals_csv(r.probabilities, out / "statistics/probabilities.csv")
    assert_table_equals_csv(r.envelopes, out / "statistics/envelope.csv")
    assert_table_equals_csv(r.impact_planes, out / "statistics/impact_planes.csv")
    assert_table_equals_csv(r.impacts["ground"], out / "statistics/impacts_ground.csv")
    # number columns view the engine's table (no copy); text columns are object arrays
    assert not r.summary["x_m"].flags.owndata and r.summary["x_m"].base is not None
    assert r.summary["id"].dtype == object


def test_pad_summary_and_events_equal_the_cli(pad_case, tmp_path):
    out = tmp_path / "pad"
    run_cli("run", ROOT / "examples/pad/case.toml", "--samples", 100, "--no-history", "--out", out)
    case = pad_case.copy()
    case.samples = 100
    r = dtraj.run(case, threads=2)
    assert_table_equals_csv(r.summary, out / "summary.csv")
    assert r.events.rows > 100  # the pad's debris bounces: about 3 contacts per sample
    assert_table_equals_csv(r.events, out / "events.csv")
    assert_table_equals_csv(r.zones, out / "statistics/zones.csv")
    # what drives each event: equal to the CLI's table, every event's inputs ranked 1, 2, ...
    assert_table_equals_csv(r.drivers, out / "statistics/drivers.csv")
    d = r.drivers
    assert d.rows > 0 and "release" in set(d["parameter"]) and "debris" in set(d["parameter"])
    ranks = {}
    for e, n, k in zip(d["event"], d["name"], d["rank"]):
        ranks.setdefault((e, n), []).append(k)
    assert ("hit", "deck") in ranks
    assert all(v == list(range(1, len(v) + 1)) for v in ranks.values())
    assert r.events.to_pandas().shape == (r.events.rows, len(r.events))


def test_replay_equals_the_cli_history(mc_case, tmp_path):
    out = tmp_path / "one"
    run_cli("run", ROOT / "examples/monte_carlo/case.toml", "--sample", 7, "--out", out)
    r = dtraj.run(mc_case, begin=7, end=8)
    assert_table_equals_csv(r.replay(7), out / "trajectories/sample_7.csv")
    assert_table_equals_csv(r.summary, out / "summary_sample_7.csv")
    # the replay ends where the ensemble's outcome says
    assert r.replay(7)["x_m"][-1] == r.summary["x_m"][0]


def test_sample_range_is_the_full_runs_slice(mc_case):
    case = mc_case.copy()
    case.samples = 60
    full = dtraj.run(case, threads=2).summary
    part = dtraj.run(case, threads=2, begin=20, end=45, batch_samples=7)
    assert (part.begin, part.end, part.finished) == (20, 45, 25)
    for name, values in part.summary.items():
        assert list(values) == list(full[name][20:45]), name
    np.testing.assert_array_equal(part.summary["sample"], np.arange(20, 45, dtype=float))
