"""CasADi/IPOPT (direct transcription, complementarity friction) against wormsym's answer.

Usage: ``.venv/bin/python bench/bench_casadi.py [--starts 100] [--N 40] [--out FILE]``

For each point and problem: ``--starts`` random initial guesses; success rate, best and
median values, time per solve, wormsym's answer (value and bound, fast mode), and
whether any local solution beats the proved bound (it must not).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from wormsym.optimize import Constants, Problem, optimize
from wormsym.peers.casadi_worm import solve

POINTS = [
    dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=45.0),
    dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=25.0),
    dict(T=6.0, f_bw=1.0, f_fw=0.2, f_u=3.0, L=8.0),
]


def _row(pt, pb, vals, times, n, ok):
    w = optimize(Problem(pb, "equal", Constants(**pt)), fast=True, paper=False)
    best = (max(vals) if pb == "speed" else min(vals)) if vals else float("nan")
    med = statistics.median(vals) if vals else float("nan")
    if pb == "speed":
        beats = any(v > w.bound * (1 + 1e-9) for v in vals)
    else:
        beats = any(v < w.bound * (1 - 1e-7) for v in vals)
    label = ", ".join(f"{k}={v:g}" for k, v in pt.items())
    return (
        f"| {label} | {pb} | {n} | {ok / n:.0%} | {best:.6g} | {med:.6g} | "
        f"{statistics.mean(times):.2f} | {w.value:.6g} | {w.bound:.6g} | "
        f"{'YES' if beats else 'no'} |"
    )


HEADER = [
    "| point | problem | starts | success | best | median | s/solve | wormsym value "
    "| wormsym bound | beats bound |",
    "|---|---|---|---|---|---|---|---|---|---|",
]


def exact_check(pt, sol) -> str:
    """The best transcription's force simulated exactly: its own V, P_u, E and d drift."""
    import numpy as np

    from wormsym.simulate import PiecewiseConstant, periodic_orbit
    from wormsym.simulate.result import summary

    br = tuple(np.linspace(0.0, pt["T"], len(sol.forces) + 1))
    f = PiecewiseConstant(br, tuple(float(x) for x in sol.forces), periodic=True)
    try:
        orb = periodic_orbit((pt["f_fw"], pt["f_bw"]), f)
    except RuntimeError as exc:
        return f"no periodic orbit ({exc})"
    s = summary(orb.result, pt["T"])
    return (
        f"V = {s['V']:.6g}, P_u = {s['W'] / (pt['T'] * s['X']):.6g}, E = {s['E']:.6g}, "
        f"d drift = {orb.d_drift:.3g}"
    )


def table_from_log(log: str, out: str, N: int) -> int:
    """The table from the per-start lines of a run's stderr (for a run cut short)."""
    import ast
    import re

    runs: dict = {}
    pat = re.compile(r"^(\{.*\}) (speed|energy) start (\d+)/(\d+): (\S+) (\S+) \(([\d.]+) s\)")
    for line in Path(log).read_text().splitlines():
        m = pat.match(line)
        if not m:
            continue
        pt = ast.literal_eval(m.group(1))
        key = (tuple(pt.items()), m.group(2))
        r = runs.setdefault(key, {"vals": [], "times": [], "n": 0, "ok": 0, "of": int(m.group(4))})
        r["n"] += 1
        r["times"].append(float(m.group(7)))
        if m.group(5) in ("Solve_Succeeded", "Solved_To_Acceptable_Level"):
            r["ok"] += 1
            r["vals"].append(float(m.group(6)))
    rows = list(HEADER)
    for (pt, pb), r in runs.items():
        rows.append(_row(dict(pt), pb, r["vals"], r["times"], r["n"], r["ok"]))
    partial = [
        f"{pb} at {dict(pt)}: {r['n']} of {r['of']}"
        for (pt, pb), r in runs.items()
        if r["n"] < r["of"]
    ]
    text = (
        f"CasADi {__import__('casadi').__version__} + IPOPT, N = {N} intervals, "
        "implicit Euler, relaxed complementarity (eps -> 1e-9); built from the log of "
        f"{log}"
        + (f"; cut short: {'; '.join(partial)}" if partial else "")
        + "\n\n"
        + "\n".join(rows)
        + "\n"
    )
    Path(out).write_text(text)
    print(text)
    return 0


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--starts", type=int, default=100)
    ap.add_argument("--N", type=int, default=40)
    ap.add_argument("--points", type=int, default=len(POINTS))
    ap.add_argument("--skip", type=int, default=0, help="skip the first points")
    ap.add_argument("--problems", default="speed,energy")
    ap.add_argument("--out", default="bench/casadi_table.md")
    ap.add_argument(
        "--from-log",
        default=None,
        help="build the table from the stderr log of an earlier (possibly partial) run",
    )
    a = ap.parse_args()
    if a.from_log:
        return table_from_log(a.from_log, a.out, a.N)
    rows = list(HEADER)
    notes: list[str] = []
    for pt in POINTS[a.skip : a.points]:
        for pb in a.problems.split(","):
            vals, times, ok = [], [], 0
            best_sol = None
            for s in range(a.starts):
                r = solve(pb, Constants(**pt), N=a.N, seed=s)
                times.append(r.seconds)
                if r.success:
                    ok += 1
                    vals.append(r.value)
                    if best_sol is None or (
                        r.value > best_sol.value if pb == "speed" else r.value < best_sol.value
                    ):
                        best_sol = r
                print(
                    f"{pt} {pb} start {s + 1}/{a.starts}: {r.status} {r.value:.6g} "
                    f"({r.seconds:.1f} s)",
                    file=sys.stderr,
                    flush=True,
                )
            rows.append(_row(pt, pb, vals, times, a.starts, ok))
            if best_sol is not None:
                label = ", ".join(f"{k}={v:g}" for k, v in pt.items())
                notes.append(
                    f"* {label}, {pb}: the best transcription's force simulated "
                    f"exactly: {exact_check(pt, best_sol)}"
                )
    text = (
        f"CasADi {__import__('casadi').__version__} + IPOPT, N = {a.N} intervals, "
        f"implicit Euler, relaxed complementarity (eps -> 1e-9); {time.ctime()}\n\n"
        + "\n".join(rows)
        + "\n\n"
        + "\n".join(notes)
        + "\n"
    )
    Path(a.out).write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
