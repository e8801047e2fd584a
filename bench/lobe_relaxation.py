"""The per-lobe relaxation at the paper's constants, beside the best gaits found and the bound.

Usage: ``.venv/bin/python bench/lobe_relaxation.py [--out bench/lobe_relaxation.csv]``

For each ``L`` of ``bench/speed_gaps.csv`` (variant ``E <= L``): the best gait found, the
proved bound (``speed_bound_all``), and the best point a multi-start local search finds in the
relaxation of the per-lobe inequalities (``wormsym.optimize.lobe_bound.lobe_relaxation``) with
2, 4, 6 runs and twice the best gait's stroke count. The relaxation's value is a *lower*
estimate of its supremum, **not** a bound: the column ``gap_if_bound`` says what the gap would
be if a certified maximisation of the relaxation met it. Every gait is a point of the
relaxation, so an estimate below the best gait found is a failed local search (flagged).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

from csv_table import write_table

from wormsym.optimize.bounds import speed_bound_all
from wormsym.optimize.lobe_bound import lobe_relaxation
from wormsym.optimize.study import read_gaps
from wormsym.paper.reproduce import PAPER

COLUMNS = ["L", "best_found", "bound", "relaxation", "runs", "gap_if_bound", "seconds"]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="bench/lobe_relaxation.csv")
    ap.add_argument("--starts", type=int, default=12)
    a = ap.parse_args()
    T, fb, ff, fu = PAPER.T, PAPER.f_bw, PAPER.f_fw, PAPER.f_u
    table = read_gaps(Path(__file__).with_name("speed_gaps.csv"))
    gaps = [r for r in table if r.excursion == "at-most"]
    rows = []
    for r in gaps:
        if r.value != r.value:
            continue
        t = time.perf_counter()
        counts = sorted({2, 4, 6, 2 * max(1, r.strokes)})
        vals = {n: lobe_relaxation(T, r.L, fb, ff, fu, runs=n, starts=a.starts) for n in counts}
        n_best = max(vals, key=vals.get)
        rel = vals[n_best]
        bound = speed_bound_all(T, r.L, fb, ff, fu)
        rows.append([r.L, r.value, bound, rel, n_best, 1 - r.value / rel if rel > 0 else math.nan,
                     round(time.perf_counter() - t, 1)])  # fmt: skip
        flag = "  (below the best gait: the local search failed)" if rel < r.value else ""
        print(f"L = {r.L:g}: best {r.value:.6g}, relaxation {rel:.6g} ({n_best} runs), "
              f"bound {bound:.6g}{flag}", file=sys.stderr, flush=True)  # fmt: skip
    write_table(a.out, COLUMNS, rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
