"""Scenarios built in Python (dtraj.scenario): the case file's tables as
dicts, with the aero table and the surface mesh in memory, give the CLI's
results for the equivalent case file bit for bit, and bad values are refused
as a case file's are."""

import importlib.util
import subprocess
import sys

import numpy as np
import pytest

import dtraj
from conftest import ROOT, assert_table_equals_csv, read_csv, run_cli


def embed_tables():
    """examples/embed/case.toml, built in Python: the sphere table and the
    plate made in memory instead of sphere.aero and plate.obj."""
    ball = dtraj.sphere_aero(cd=0.47, diameter=0.1, alpha_step_deg=30, beta_step_deg=30)
    plate = dtraj.mesh("plate", [[-1, -4, 3], [7, -4, 3], [7, 4, 3], [-1, 4, 3]], np.array([[0, 1, 2], [0, 2, 3]]))
    return {
        "name": "embed",
        "debris": {"aero": ball, "mass": 0.5, "inertia": np.array([5e-4, 5e-4, 5e-4])},
        "environment": {"atmosphere": "us76", "wind": {"model": "constant", "velocity": [4.0, 1.0, 0.0]}},
        "integrator": {"method": "rk4", "dt": 0.005},
        "end": {"t_max": 10.0},
        "initial": {"id": "tower", "position": [0.0, 0.0, 12.0], "velocity": [2.0, 0.0, 3.0],
                    "body_rates_deg": [0.0, 30.0, 0.0]},
        "monte_carlo": {"samples": 200, "seed": 15},
        "dispersions": {
            "position": {"x": {"dist": "normal", "mean": 0.0, "sd": 2.0},
                         "y": {"dist": "normal", "mean": 0.0, "sd": 2.0}},
            "velocity": {"z": {"dist": "uniform", "min": -1.0, "max": 1.0}},
            "attitude": "uniform",
            "rate_magnitude": {"dist": "truncated_normal", "mean": 90.0, "sd": 45.0, "min": 0.0, "max": 360.0},
            "rate_direction": "uniform",
            "inertia_scale": {"dist": "uniform", "min": 0.9, "max": 1.1},
        },
        "surfaces": [{"name": "plate", "mesh": plate, "role": "rebound", "rebound": {"e": 0.6}}],
        "output": {"history": False, "paraview": False},
        "statistics": {"enabled": False},
    }


def test_scenario_in_memory_equals_the_cli_run_of_the_case_file(tmp_path):
    out = tmp_path / "embed"
    run_cli("run", ROOT / "examples/embed/case.toml", "--out", out)
    case = dtraj.scenario(embed_tables())
    assert (case.size, case.debris, case.surfaces) == (200, ["debris"], ["plate"])
    r = dtraj.run(case, threads=2)
    assert r.finished == 200 and r.events.rows > 200  # about 1.6 plate contacts per sample
    assert_table_equals_csv(r.summary, out / "summary.csv")
    assert_table_equals_csv(r.events, out / "events.csv")


def load_example():
    spec = importlib.util.spec_from_file_location("pad_probabilities", ROOT / "examples/python/pad_probabilities.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_python_pad_example_equals_the_cli_run_of_its_written_case(tmp_path):
    tables = load_example().pad_scenario(samples=300, seed=5)
    path = dtraj.write_scenario(tables, tmp_path / "case")  # the meshes and both tables as files
    assert sorted(p.name for p in (tmp_path / "case").iterdir()) == [
        "aero_1.aero", "aero_2.aero", "case.toml", "mesh_3_deck.obj", "mesh_4_tower.obj", "mesh_5_vehicle.obj"]
    run_cli("run", path, "--out", tmp_path / "out")
    r = dtraj.run(dtraj.scenario(tables), threads=2)
    assert r.finished == 300
    assert_table_equals_csv(r.summary, tmp_path / "out/summary.csv")
    assert_table_equals_csv(r.events, tmp_path / "out/events.csv")
    # the same numbers; not the same run id: the in-memory case has no files, its written twin has six
    assert_table_equals_csv(r.probabilities, tmp_path / "out/statistics/probabilities.csv", skip=("run_id",))
    assert len(set(r.probabilities["run_id"])) == 1
    assert r.probabilities["run_id"][0] != read_csv(tmp_path / "out/statistics/probabilities.csv")["run_id"][0]
    hits = {n for n, e in zip(r.probabilities["name"], r.probabilities["event"]) if e == "hit"}
    assert {"deck", "tower", "vehicle", "ground"} <= hits


def test_the_python_pad_example_runs(tmp_path):
    png = tmp_path / "impacts.png"
    p = subprocess.run([sys.executable, str(ROOT / "examples/python/pad_probabilities.py"), "--samples", "200",
                        "--threads", "2", "--out", str(png)], capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "200 samples in" in p.stdout and "vehicle" in p.stdout
    assert png.stat().st_size > 10000


def test_scenario_text_with_files_is_a_case_file_the_cli_runs_alike(tmp_path):
    tables = embed_tables()
    ball = tables["debris"]["aero"]
    (tmp_path / "ball.aero").write_text(ball.text())
    tables["debris"]["aero"] = "ball.aero"
    tables["surfaces"][0]["mesh"] = "plate.obj"
    (tmp_path / "plate.obj").write_text("v -1 -4 3\nv 7 -4 3\nv 7 4 3\nv -1 4 3\nf 1 2 3\nf 1 3 4\n")
    tables["monte_carlo"]["samples"] = 40
    tables["output"]["history"] = True
    tables["output"]["history_samples"] = 2
    (tmp_path / "case.toml").write_text(dtraj.scenario_text(tables))
    run_cli("run", tmp_path / "case.toml", "--out", tmp_path / "out")
    case = dtraj.scenario(tables, path=tmp_path / "case.toml")  # the paths resolve against its folder
    r = dtraj.run(case, threads=1)
    assert_table_equals_csv(r.summary, tmp_path / "out/summary.csv")
    assert_table_equals_csv(r.replay(1), tmp_path / "out/trajectories/sample_1.csv")
    # the table survives its text: the same numbers
    assert dtraj.parse_aero(ball.text(), "ball.aero").text() == ball.text()


def test_scenario_errors_name_the_key_and_the_line_of_its_text():
    tables = embed_tables()
    tables["debris"]["mass"] = -1
    with pytest.raises(dtraj.InputError) as e:
        dtraj.scenario(tables)
    line = dtraj.scenario_text(tables).splitlines().index("mass = -1") + 1
    assert (e.value.file, e.value.line) == ("scenario.toml", line)
    assert e.value.message == "debris.mass: expected a number > 0, got -1"

    tables = embed_tables()
    tables["integrator"]["abs_tol"] = 0.0  # the model's own checks (BuildModel) too
    tables["integrator"]["method"] = "dopri54"
    with pytest.raises(dtraj.InputError, match="abs_tol"):
        dtraj.scenario(tables)

    tables = embed_tables()
    tables["debris"]["unknown_key"] = 1
    with pytest.raises(dtraj.InputError, match="unknown_key"):
        dtraj.scenario(tables)

    tables = embed_tables()
    tables["debris"]["aero"] = "no_such.aero"  # not in memory: a path, which must exist
    with pytest.raises(dtraj.InputError, match="no_such.aero"):
        dtraj.scenario(tables)


def test_in_memory_objects_are_checked_where_they_are_made():
    with pytest.raises(ValueError, match=r"vertices: expected an \(n, 3\) array"):
        dtraj.mesh("m", [[0, 0], [1, 0]], [[0, 1, 1]])
    with pytest.raises(ValueError, match="triangles"):
        dtraj.mesh("m", [[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0.0, 1.0, 2.0]])
    with pytest.raises(ValueError):
        dtraj.sphere_aero(cd=-1.0, diameter=0.1)  # MakeSphereDatabase: cd must be finite >= 0
    with pytest.raises(ValueError, match="diameter"):
        dtraj.sphere_aero(cd=0.47)
    with pytest.raises(TypeError, match="debris.mass"):
        dtraj.scenario_text({"debris": {"mass": object()}})


def test_scenario_text_writes_toml_values_exactly():
    text = dtraj.scenario_text({"a": {"x": 0.1, "n": 3, "on": True, "s": 'q"\n', "big": float("inf"),
                                      "v": np.array([1.5, -2.0])}, "b": [{"k": 1}, {"k": 2}], "skip": None})
    assert text.splitlines() == ["[a]", "x = 0.1", "n = 3", "on = true", r's = "q\"\n"', "big = inf",
                                 "v = [1.5, -2.0]", "", "[[b]]", "k = 1", "", "[[b]]", "k = 2"]


def test_a_rising_vehicle_built_in_python_is_hit_in_its_own_frame(tmp_path):
    """A lift-off scenario from Python: a motion, a mesh that moves with it,
    and debris released at times spread over the rise; the events carry the
    contact in the vehicle's frame, and the CLI flies the written case alike."""
    tables = embed_tables()
    box = dtraj.mesh("vehicle", [[-2, -2, 2], [2, -2, 2], [2, 2, 2], [-2, 2, 2],
                                 [-2, -2, 30], [2, -2, 30], [2, 2, 30], [-2, 2, 30]],
                     np.array([[0, 1, 5], [0, 5, 4], [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6],
                               [3, 0, 4], [3, 4, 7], [4, 5, 6], [4, 6, 7], [0, 2, 1], [0, 3, 2]]))
    tables["motions"] = [{"name": "vehicle", "liftoff": {"release_time": 0.0, "acceleration": 12.0}}]
    tables["surfaces"].append({"name": "vehicle", "mesh": box, "motion": "vehicle", "role": "target"})
    tables["initial"] = {"id": "tower", "position": [-6.0, 0.0, 20.0], "velocity": [4.0, 0.0, 0.0]}
    tables["dispersions"] = {"release_time": {"dist": "uniform", "min": 0.0, "max": 1.5}}
    tables["end"] = {"t_max": 8.0}
    tables["monte_carlo"]["samples"] = 300
    r = dtraj.run(dtraj.scenario(tables), threads=2)
    ev = r.events.to_pandas()
    hits = ev[ev.surface == "vehicle"]
    assert len(hits) > 20
    # in W the vehicle had risen by a t^2 / 2 at each contact
    np.testing.assert_allclose(hits.z_m - hits.z_S_m, 0.5 * 12.0 * hits.t_s ** 2, rtol=1e-9, atol=1e-9)
    assert (hits.x_S_m.abs() <= 2 + 1e-6).all() and (hits.z_S_m.between(2 - 1e-6, 30 + 1e-6)).all()
    case = dtraj.write_scenario(tables, tmp_path)  # the meshes written beside it
    run_cli("run", case, "--out", tmp_path / "out")
    assert_table_equals_csv(r.events, tmp_path / "out/events.csv")
