"""A sweep from Python (wormsym.verbs.sweep): typed points, resumes, interrupts."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests.sweeps import FIXED, GRID, rows_of, run_sweep
from wormsym.app.cli import sweep_plan
from wormsym.verbs import sweep, sweep_table


def test_resume_skips_the_points_already_there(tmp_path, monkeypatch):
    full = run_sweep(tmp_path, "fresh.csv", "--workers", "1")
    rows = rows_of(full)
    half = tmp_path / "half.csv"
    half.write_text("L,Tmin\n" + "".join(f"{r['L']},{r['Tmin']}\n" for r in rows[:10]))
    out = run_sweep(tmp_path, "out.csv", "--workers", "1", "--points", str(half),
                 argv=[*FIXED])  # fmt: skip
    assert rows_of(out) == rows[:10]
    # a marker in a row already there: kept, so that row is not computed again
    text = out.read_text().replace(rows[0]["P_u"], "12345", 1)
    out.write_text(text)
    calls = []
    real = sweep.run_point
    monkeypatch.setattr(sweep, "run_point", lambda v, a: calls.append(a) or real(v, a))
    run_sweep(tmp_path, "out.csv", "--workers", "1")
    assert len(calls) == 10
    again = rows_of(out)
    assert again[0]["P_u"] == "12345" and again[1:] == rows[1:]
    calls.clear()
    run_sweep(tmp_path, "out.csv", "--workers", "1")
    assert calls == []


def _interrupting_point(verb, argv):
    if ("L", "32") in argv and ("Tmin", "2.2") in argv:
        raise KeyboardInterrupt
    return sweep.run_point(verb, argv)


def test_an_interrupted_sweep_leaves_a_valid_file_that_resumes_to_the_same_table(tmp_path):
    fresh = run_sweep(tmp_path, "fresh.csv", "--workers", "1")
    p = sweep_plan("evaluate", [*FIXED, *GRID])
    out = tmp_path / "out.csv"
    with pytest.raises(KeyboardInterrupt):
        sweep.sweep(p, str(out), backend="serial", fn=_interrupting_point, batch=100)
    part = rows_of(out)
    assert len(part) == 10 and part == rows_of(fresh)[:10]  # the rows done before Ctrl-C
    assert not [f for f in tmp_path.iterdir() if f.name.startswith(".")]  # no temporary file
    counts = sweep.sweep(p, str(out), backend="serial")
    assert counts["skipped"] == 10 and counts["run"] == 10
    assert out.read_bytes() == fresh.read_bytes()


def test_a_python_user_sweeps_typed_points_without_the_command_line(tmp_path):
    """The engine alone (no module of wormsym.app loaded): the rows the command line writes."""
    cli_table = run_sweep(tmp_path, "cli.csv", "--workers", "1")
    out = tmp_path / "py.csv"
    code = f"""
import sys
from fractions import Fraction as F
from wormsym.verbs.evaluate import EvaluateRequest, evaluate_json
from wormsym.verbs.sweep import Verb, plan, sweep
request = EvaluateRequest(T=10, f_bw=1, f_fw=F(1, 10), f_u=5, T1=F(1, 3), u1=F(17, 4),
                          v1=F(-11, 2))
p = plan(Verb.of("evaluate", request, evaluate_json),
         {{"L": "31:33:0.5", "Tmin": [2, F(21, 10), "2.2", F(9, 4)]}})
counts = sweep(p, {str(out)!r}, backend="serial")
print(counts["ok"], sorted(m for m in sys.modules if m.startswith("wormsym.app")))
"""
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=300, cwd=Path(__file__).parents[2])  # fmt: skip
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.split() == ["20", "[]"]
    mine, theirs = rows_of(out), rows_of(cli_table)
    assert [(r["L"], r["Tmin"]) for r in mine] == [(r["L"], r["Tmin"]) for r in theirs]
    for a, b in zip(mine, theirs, strict=True):  # the same --json keys and values
        assert {k: v for k, v in b.items() if k in a} == a
    ident = json.loads(Path(str(out) + sweep_table.SIDECAR).read_text())
    assert ident["constants"] == {"T": "10.0", "f_bw": "1.0", "f_fw": "0.1", "f_u": "5.0"}
