"""Shared by the sweep's tests (tests/app/test_sweep.py, tests/verbs/test_sweep*.py): the
README's point with ``L`` and ``Tmin`` swept, and running a sweep through the command line."""

from __future__ import annotations

import csv

import pytest

from wormsym.app.cli import main

#: the README's point, with L and Tmin swept: 5 x 4 = 20 points, all gaits
FIXED = [
    "--T", "10", "--f-bw", "1", "--f-fw", "1/10", "--f-u", "5",
    "--T1", "1/3", "--u1", "17/4", "--v1=-11/2",
]  # fmt: skip
GRID = ["--L", "31:33:0.5", "--Tmin", "2,2.1,2.2,9/4"]
#: a small grid (L only) at Tmin = 9/4
SIM_ARGV = [*FIXED, "--L", "31:32:0.5", "--Tmin", "9/4"]


def run_sweep(tmp_path, name, *extra, argv=None):
    """``wormsym sweep evaluate`` (default: the grid of FIXED and GRID) into ``tmp_path/name``."""
    out = tmp_path / name
    rc = main(["sweep", "evaluate", *(argv or [*FIXED, *GRID]), "--out", str(out), "--quiet",
               *extra])  # fmt: skip
    assert rc == 0
    return out


def rows_of(path):
    """The rows of a CSV table, as text."""
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def table_name(fmt):
    """``t.csv`` or ``t.parquet`` (the test is skipped without pyarrow)."""
    if fmt == "parquet":
        pytest.importorskip("pyarrow", reason="pyarrow is not installed (pip install pyarrow)")
    return f"t.{fmt}"
