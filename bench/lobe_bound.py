"""The per-lobe speed bound at the paper's constants, against the closed-form bounds.

Usage: ``.venv/bin/python bench/lobe_bound.py [--out bench/lobe_bound.csv]``

For each ``L`` of ``bench/speed_gaps.csv`` (variant ``E <= L``, where a gait was found): the
best gait found, the least of the closed-form bounds (``speed_bound_closed``, ``E <= L``), the
proved per-lobe bound (``wormsym.optimize.lobe_bound.speed_bound_lobes``, default grids), both
gaps and the per-lobe bound's time. The verdicts use the least of the two. Chapter 10 and the
README read the committed CSV.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from csv_table import write_table

from wormsym.optimize.bounds import speed_bound_closed
from wormsym.optimize.lobe_bound import speed_bound_lobes
from wormsym.optimize.study import read_gaps
from wormsym.paper.reproduce import PAPER

COLUMNS = ["L", "best_found", "bound", "lobe_bound", "gap", "lobe_gap", "seconds"]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="bench/lobe_bound.csv")
    a = ap.parse_args()
    T, fb, ff, fu = PAPER.T, PAPER.f_bw, PAPER.f_fw, PAPER.f_u
    table = read_gaps(Path(__file__).with_name("speed_gaps.csv"))
    rows = []
    for r in table:
        if r.excursion != "at-most" or r.value != r.value:
            continue
        bound = speed_bound_closed(T, r.L, fb, ff, fu, "at-most")
        t = time.perf_counter()
        lobes = speed_bound_lobes(T, r.L, fb, ff, fu)
        sec = time.perf_counter() - t
        if lobes < r.value:
            raise SystemExit(f"L = {r.L:g}: the per-lobe bound {lobes} is below a gait {r.value}")
        rows.append([r.L, r.value, bound, lobes, 1 - r.value / bound, 1 - r.value / lobes,
                     round(sec, 2)])  # fmt: skip
        print(f"L = {r.L:g}: best {r.value:.6g}, bound {bound:.6g} ({100 * rows[-1][4]:.1f} %), "
              f"per-lobe {lobes:.6g} ({100 * rows[-1][5]:.2f} %), {sec:.2f} s",
              file=sys.stderr, flush=True)  # fmt: skip
    write_table(a.out, COLUMNS, rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
