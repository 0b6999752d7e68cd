"""Runs from Python: cases edited in code, errors, cancellation, threads."""

import os
import signal
import threading

import numpy as np
import pytest

import dtraj
from conftest import ROOT, assert_table_equals_csv, run_cli


def _assert_runs_identical(one, two, tables):
    for table in tables:
        a, b = getattr(one, table), getattr(two, table)
        assert list(a) == list(b)
        for name in a:
            if a[name].dtype == object:
                assert list(a[name]) == list(b[name]), (table, name)
            else:
                assert a[name].tobytes() == b[name].tobytes(), (table, name)


def test_threads_give_identical_arrays(mc_case, pad_case):
    case = mc_case.copy()
    case.samples = 2000
    one = dtraj.run(case, threads=1, batch_samples=300)
    two = dtraj.run(case, threads=2)
    _assert_runs_identical(one, two, ("summary", "probabilities", "envelopes"))
    case = pad_case.copy()
    case.samples = 100
    _assert_runs_identical(dtraj.run(case, threads=1), dtraj.run(case, threads=2),
                           ("summary", "events", "probabilities", "envelopes"))


def test_every_simd_target_gives_the_same_arrays(mc_case):
    targets = dtraj.simd_targets()
    assert "SCALAR" in targets and dtraj.simd_target().startswith(targets[0] + ",")
    case = mc_case.copy()
    case.samples = 500
    runs = []
    try:
        for target in targets:
            dtraj.force_simd_target(target)
            assert dtraj.simd_target().startswith(target + ",")
            runs.append(dtraj.run(case, threads=2))
    finally:
        dtraj.force_simd_target("best")
    for other in runs[1:]:
        _assert_runs_identical(runs[0], other, ("summary", "probabilities", "envelopes"))
    with pytest.raises(ValueError, match="unknown SIMD target"):
        dtraj.force_simd_target("NEON")


def test_samples_and_seed_change_the_run(mc_case):
    case = mc_case.copy()
    case.samples = 30
    base = dtraj.run(case).summary
    assert base.rows == 30 and mc_case.samples != 30  # copies are independent
    case.seed = case.seed + 1
    other = dtraj.run(case).summary
    assert not np.array_equal(base["x_m"], other["x_m"])
    with pytest.raises(ValueError):
        case.samples = 0


def test_parse_case_builds_a_case_from_toml_text(mc_case):
    path = ROOT / "examples/monte_carlo/case.toml"
    text = path.read_text().replace("[monte_carlo]", "[monte_carlo]\n# generated in code", 1)
    case = dtraj.parse_case(text, path)  # relative paths resolve against the file's folder
    case.samples = 25
    ref = mc_case.copy()
    ref.samples = 25
    a, b = dtraj.run(case).summary, dtraj.run(ref).summary
    for name in a:
        assert list(a[name]) == list(b[name]), name


def test_a_bad_case_raises_input_error_with_file_and_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "bad"\n\n[debris]\nmass = 1.0\nwingspan = 3\n')
    with pytest.raises(dtraj.InputError) as e:
        dtraj.load_case(bad)
    assert isinstance(e.value, ValueError)
    assert e.value.file == str(bad)
    assert e.value.line > 0
    assert str(e.value) == f"{e.value.file}:{e.value.line}: {e.value.message}"
    with pytest.raises(dtraj.InputError) as e:
        dtraj.parse_case("name = [1,\n", "made.toml")
    assert e.value.file == "made.toml" and e.value.line >= 1
    with pytest.raises(dtraj.InputError) as e:
        dtraj.load_case(tmp_path / "missing.toml")
    assert e.value.line == 0


def _big(mc_case):
    case = mc_case.copy()
    case.samples = 5_000_000  # far more than the tests wait for
    return case


def _check_kept(result, mc_case):
    """The samples an interrupted run kept are those of an uninterrupted run."""
    assert result.interrupted and 0 < result.finished < result.end - result.begin
    s = result.summary
    assert s.rows == result.finished
    last = int(s["sample"][-1])
    ref_case = mc_case.copy()
    ref_case.samples = last + 1
    ref = dtraj.run(ref_case, threads=2).summary
    rows = s["sample"].astype(int)
    for name in ("x_m", "y_m", "z_m", "t_end_s", "end_reason"):
        assert list(s[name]) == list(ref[name][rows]), name


def test_keyboard_interrupt_from_progress_keeps_finished_samples(mc_case):
    def progress(p):
        if p.done > 0:
            raise KeyboardInterrupt

    with pytest.warns(RuntimeWarning, match="interrupted"):
        r = dtraj.run(_big(mc_case), threads=2, progress=progress, batch_samples=4096)
    _check_kept(r, mc_case)


def test_cancel_callable_stops_the_run(mc_case):
    seen = []
    r = dtraj.run(_big(mc_case), threads=2, progress=seen.append, batch_samples=4096,
                  cancel=lambda: bool(seen) and seen[-1].done > 0)
    assert seen and all(isinstance(p, dtraj.Progress) for p in seen)
    _check_kept(r, mc_case)


def test_ctrl_c_stops_the_run_and_keeps_finished_samples(mc_case):
    # SIGINT once samples have finished, while the engine runs without the GIL
    timers = []

    def progress(p):
        if p.done > 0 and not timers:
            timers.append(threading.Timer(0.05, os.kill, (os.getpid(), signal.SIGINT)))
            timers[0].start()

    with pytest.warns(RuntimeWarning, match="interrupted"):
        r = dtraj.run(_big(mc_case), threads=2, progress=progress, batch_samples=4096)
    timers[0].join()
    _check_kept(r, mc_case)


def test_other_errors_from_progress_are_raised(mc_case):
    def progress(p):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        dtraj.run(mc_case, progress=progress)


def test_bad_arguments_are_refused(mc_case):
    with pytest.raises(ValueError):
        dtraj.run(mc_case, threads=-1)
    with pytest.raises(ValueError):
        dtraj.run(mc_case, begin=mc_case.size + 5)  # past the ensemble (RunScenario's check)
    r = dtraj.run(mc_case, end=3)
    with pytest.raises(IndexError):
        r.replay(mc_case.size)


def _write_drop_case(path, debris, monte_carlo, dispersions):
    """A sphere dropped from rest at 5 m, landing at its drawn x offset; the
    ground zone "east" is 0.5 <= x <= 2 m, "far" 3 <= x <= 5 m."""
    path.write_text(f"""name = "drop"
{debris}
[integrator]
method = "rk4"
dt = 0.02
[end]
t_max = 10.0
[initial]
position = [0.0, 0.0, 5.0]
[monte_carlo]
{monte_carlo}
[dispersions]
{dispersions}
[statistics]
envelope = false
[[statistics.zones]]
name = "east"
surface = "ground"
min = [0.5, -1, -1]
max = [2, 1, 1]
[[statistics.zones]]
name = "far"
surface = "ground"
min = [3, -1, -1]
max = [5, 1, 1]
[output]
history = false
paraview = false
""")
    return path


def test_a_precision_driven_run_stops_where_the_cli_does(tmp_path):
    """[monte_carlo] target: the run stops at the same look in Python and in
    `dtraj run`, with the same targets table; a fixed case has none."""
    sphere = ROOT / "examples/default/sphere.aero"
    _write_drop_case(
        tmp_path / "case.toml",
        f'[debris]\naero = "{sphere}"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]',
        'seed = 11\nmax_samples = 100000\ntarget = { event = "east", rel_half_width = 0.15 }',
        'position = { x = { dist = "uniform", min = -1.0, max = 1.0 } }',
    )
    seen = []
    r = dtraj.run(dtraj.load_case(tmp_path / "case.toml"), threads=2, progress=seen.append)
    assert r.stopped_by == "targets"
    # the progress carries each target's interval as of the last look
    looked = [p.targets for p in seen if p.targets is not None and p.targets[0]["samples"] > 0]
    assert looked and looked[-1][0]["name"] == "east" and looked[-1][0]["met"]
    assert looked[-1][0]["lo"] <= looked[-1][0]["p"] <= looked[-1][0]["hi"]
    assert r.samples == r.finished == len(r.summary["sample"])
    t = r.targets
    assert list(t["name"]) == ["east"] and t["met"][0] == 1
    assert t["lo"][0] <= 0.25 <= t["hi"][0]  # the known probability
    run_cli("run", tmp_path / "case.toml", "--out", tmp_path / "out")
    assert_table_equals_csv(t, tmp_path / "out/statistics/targets.csv")
    assert_table_equals_csv(r.probabilities, tmp_path / "out/statistics/probabilities.csv")
    fixed = dtraj.run(dtraj.load_case(ROOT / "examples/pad/case.toml"), end=20)
    assert fixed.targets is None and fixed.stopped_by is None


def test_an_importance_sampled_run_gives_the_clis_weights(tmp_path):
    """A proposal (and class proposal weights): the summary's weight column and
    probabilities' ess column from dtraj.run equal dtraj run's files; each
    weight is the likelihood ratio of the draw."""
    sphere = ROOT / "examples/default/sphere.aero"
    body = f'aero = "{sphere}"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]'
    _write_drop_case(
        tmp_path / "case.toml",
        f'[[debris]]\nname = "a"\n{body}\n[[debris]]\nname = "b"\n{body}',
        "seed = 11\nsamples = 500",
        'position = { x = { dist = "normal", mean = 0.0, sd = 1.0, '
        'proposal = { dist = "normal", mean = 3.0, sd = 1.5 } } }\n'
        'debris = { names = ["a", "b"], weights = [0.9, 0.1], proposal_weights = [0.5, 0.5] }',
    )
    r = dtraj.run(dtraj.load_case(tmp_path / "case.toml"), threads=2)
    run_cli("run", tmp_path / "case.toml", "--out", tmp_path / "out")
    assert "weight" in r.summary and "ess" in r.probabilities
    assert_table_equals_csv(r.summary, tmp_path / "out/summary.csv")
    assert_table_equals_csv(r.probabilities, tmp_path / "out/statistics/probabilities.csv")
    x, cls = r.summary["dx_m"], r.summary["debris"]
    share = np.where(cls == "a", 0.9 / 0.5, 0.1 / 0.5)
    ratio = 1.5 * np.exp(-0.5 * x**2 + 0.5 * ((x - 3.0) / 1.5) ** 2)  # phi(x) / (phi((x - 3) / 1.5) / 1.5)
    np.testing.assert_allclose(r.summary["weight"], share * ratio, rtol=1e-12)
    assert np.all(r.probabilities["ess"] > 0)


def test_an_automatic_proposal_is_found_alike_in_python_and_the_cli(tmp_path):
    """[monte_carlo] auto_proposal: the cross-entropy pilots give the same
    proposals, weights and estimates from dtraj.run as from dtraj run."""
    sphere = ROOT / "examples/default/sphere.aero"
    _write_drop_case(
        tmp_path / "case.toml",
        f'[debris]\naero = "{sphere}"\nmass = 0.5\ninertia = [5e-4, 5e-4, 5e-4]',
        'seed = 11\nsamples = 1000\nauto_proposal = { event = "far", pilot = 5000, iterations = 2, min_events = 3 }',
        'position = { x = { dist = "normal", mean = 0.0, sd = 1.0 } }',
    )
    r = dtraj.run(dtraj.load_case(tmp_path / "case.toml"), threads=2)
    run_cli("run", tmp_path / "case.toml", "--out", tmp_path / "out")
    assert_table_equals_csv(r.summary, tmp_path / "out/summary.csv")
    assert_table_equals_csv(r.probabilities, tmp_path / "out/statistics/probabilities.csv")
    far = list(r.probabilities["name"]).index("far")
    assert r.probabilities["count"][far] > 200  # the proposal aims at the zone: a fifth of the samples or more


def test_shadow_pairs_each_sample_with_its_3dof_flight(pad_case):
    path = ROOT / "examples/pad/case.toml"
    text = path.read_text().replace("[statistics]\n", "[statistics]\nshadow_3dof = true\n", 1)
    case = dtraj.parse_case(text, path)
    case.samples = 300
    r = dtraj.run(case, threads=2)
    s, d = r.shadow, r.shadow_samples
    assert list(s)[:4] == ["event", "name", "samples", "k_6dof"]
    assert list(d) == ["sample", "event", "name", "only_in", "run_id"]
    # the 6-DOF side is the run's own probabilities (group "all"), every sample paired
    p = r.probabilities
    all_rows = p["group"] == "all"
    assert list(s["name"]) == list(p["name"][all_rows])
    assert s["k_6dof"].tobytes() == p["count"][all_rows].tobytes()
    assert (s["samples"] == 300).all()
    # the differing samples, counted
    assert d.rows == int((s["only_6dof"] + s["only_3dof"]).sum())
    assert set(d["only_in"]) <= {"6dof", "3dof"}
    # the summary has the shadow's end
    assert list(r.summary)[-5:] == ["shadow_end_reason", "shadow_t_end_s", "shadow_x_m", "shadow_y_m", "shadow_z_m"]
    # without the key: none
    plain = pad_case.copy()
    plain.samples = 20
    none = dtraj.run(plain)
    assert none.shadow is None and none.shadow_samples is None
    assert "shadow_end_reason" not in list(none.summary)
