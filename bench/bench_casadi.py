"""CasADi/IPOPT (direct transcription, complementarity friction) against wormsym's answer.

Usage: ``.venv/bin/python bench/bench_casadi.py [--starts 100] [--N 40] [--out FILE]``

For each point and problem: ``--starts`` random initial guesses; success rate, best and
median values, time per solve, wormsym's certified answer (value and bound, fast mode), and
whether any local solution beats the certified bound (it must not).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from wormsym.optimize import optimize
from wormsym.peers.casadi_worm import solve

POINTS = [
    dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=45.0),
    dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=25.0),
    dict(T=6.0, f_bw=1.0, f_fw=0.2, f_u=3.0, L=8.0),
]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--starts", type=int, default=100)
    ap.add_argument("--N", type=int, default=40)
    ap.add_argument("--points", type=int, default=len(POINTS))
    ap.add_argument("--skip", type=int, default=0, help="skip the first points")
    ap.add_argument("--problems", default="speed,energy")
    ap.add_argument("--out", default="bench/casadi_table.md")
    a = ap.parse_args()
    rows = [
        "| point | problem | starts | success | best | median | s/solve | wormsym value "
        "| wormsym bound | beats bound |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for pt in POINTS[a.skip : a.points]:
        for pb in a.problems.split(","):
            w = optimize(pb, fast=True, paper=False, **pt)
            vals, times, ok = [], [], 0
            for s in range(a.starts):
                r = solve(pb, N=a.N, seed=s, **pt)
                times.append(r.seconds)
                if r.success:
                    ok += 1
                    vals.append(r.value)
                print(
                    f"{pt} {pb} start {s + 1}/{a.starts}: {r.status} {r.value:.6g} "
                    f"({r.seconds:.1f} s)",
                    file=sys.stderr,
                    flush=True,
                )
            best = (max(vals) if pb == "speed" else min(vals)) if vals else float("nan")
            med = statistics.median(vals) if vals else float("nan")
            beats = (
                any(v > w.bound * (1 + 1e-9) for v in vals)
                if pb == "speed"
                else any(v < w.bound * (1 - 1e-7) for v in vals)
            )
            label = ", ".join(f"{k}={v:g}" for k, v in pt.items())
            rows.append(
                f"| {label} | {pb} | {a.starts} | {ok / a.starts:.0%} | {best:.6g} | "
                f"{med:.6g} | {statistics.mean(times):.2f} | {w.value:.6g} | "
                f"{w.bound:.6g} | {'YES' if beats else 'no'} |"
            )
    text = (
        f"CasADi {__import__('casadi').__version__} + IPOPT, N = {a.N} intervals, "
        f"implicit Euler, relaxed complementarity (eps -> 1e-9); {time.ctime()}\n\n"
        + "\n".join(rows)
        + "\n"
    )
    Path(a.out).write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
