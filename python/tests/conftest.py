"""Shared fixtures of the Python package's tests: the repository, the CLI to
compare with, and the example cases (loaded once: the pad's CFD field takes
a second)."""

import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

import dtraj

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli_path():
    return os.environ.get("DTRAJ_CLI") or str(ROOT / "build" / "dtraj")


def run_cli(*args, cwd=ROOT):
    """`dtraj ARGS...`; returns the completed process (asserts exit 0)."""
    p = subprocess.run([cli_path(), *map(str, args)], cwd=cwd, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p


def read_csv(path):
    """A CSV file as {column: list of text}, in column order."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: [r[j] for r in body] for j, name in enumerate(header)}


def assert_table_equals_csv(table, path, skip=()):
    """Same columns in the same order; numbers equal bit for bit (the CSV holds
    the shortest text that reads back to the same double), text equal; the
    columns in `skip` only present in both."""
    expected = read_csv(path)
    assert list(table) == list(expected)
    for name, text in expected.items():
        if name in skip:
            continue
        got = table[name]
        if got.dtype == object:
            assert list(got) == text, name
        else:
            want = np.array([float(v) for v in text], dtype=np.float64)
            assert got.dtype == np.float64, name
            np.testing.assert_array_equal(got, want, err_msg=name)


@pytest.fixture(scope="session")
def mc_case():
    return dtraj.load_case(ROOT / "examples" / "monte_carlo" / "case.toml")


@pytest.fixture
def pad_case():
    # per test: a test may change it
    return dtraj.load_case(ROOT / "examples" / "pad" / "case.toml")
