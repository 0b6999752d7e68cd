"""Shards from Python and the Dask recipe (dtraj.distributed): fanned out
over a local Dask cluster of two worker processes and merged, the pad demo's
ensemble gives the CLI's single-run folder byte for byte."""

import filecmp
import json
import os

import pytest

import dtraj
import dtraj.distributed
from conftest import ROOT, run_cli

PAD = ROOT / "examples" / "pad" / "case.toml"


def files(folder):
    out = {}
    for root, _, names in os.walk(folder):
        for n in names:
            if n != ".dtraj.lock":
                p = os.path.join(root, n)
                out[os.path.relpath(p, folder)] = p
    return out


def same_file(a, b, name):
    """Byte for byte, but for the manifest: when, where and how long differ, the run id may not."""
    if name == "manifest.json":
        with open(a) as fa, open(b) as fb:
            ma, mb = json.load(fa), json.load(fb)
        return ma["run_id"] == mb["run_id"] and ma["samples"] == mb["samples"] and ma["inputs"] == mb["inputs"]
    return filecmp.cmp(a, b, shallow=False)


def assert_same_folder(a, b):
    fa, fb = files(a), files(b)
    assert sorted(fa) == sorted(fb)
    assert "summary.h5" in fa and "statistics/probabilities.csv" in fa and "manifest.json" in fa
    for name in fa:
        assert same_file(fa[name], fb[name], name), name


def test_shards_merged_from_python_equal_the_cli_run(tmp_path):
    run_cli("run", PAD, "--samples", 600, "--threads", 2, "--out", tmp_path / "cli")
    case = dtraj.load_case(PAD)
    case.samples = 600
    ranges = dtraj.shard_ranges(600, 4)
    assert ranges == [(0, 150), (150, 300), (300, 450), (450, 600)]
    folders = []
    for a, b in ranges:
        r = dtraj.run_shard(case, a, b, tmp_path / f"s{a}", threads=2)
        assert r["flown"] == b - a and r["missing"] == []
        folders.append(tmp_path / f"s{a}")
    report = dtraj.merge(case, folders[::-1], tmp_path / "merged")
    assert report["finished"] == 600
    assert_same_folder(tmp_path / "cli", tmp_path / "merged")
    with pytest.raises(RuntimeError, match="missing 150:300"):
        dtraj.merge(case, [folders[0], folders[2], folders[3]], tmp_path / "gap")


def test_dask_recipe_equals_the_cli_run(tmp_path):
    from dask import distributed  # python3-dask, python3-distributed: installed by scripts/setup.sh
    run_cli("run", PAD, "--samples", 600, "--threads", 2, "--out", tmp_path / "cli")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            report = dtraj.distributed.run_on_dask(client, PAD, tmp_path / "dask", shards=5, samples=600)
    assert report["finished"] == 600
    shards = tmp_path / "dask" / "shards"
    assert len(os.listdir(shards)) == 5
    # the shard folders sit inside the output; the result set beside them is the CLI's
    merged = {k: v for k, v in files(tmp_path / "dask").items() if not k.startswith("shards")}
    cli = files(tmp_path / "cli")
    assert sorted(merged) == sorted(cli)
    for name in cli:
        assert same_file(cli[name], merged[name], name), name
