"""The gap map: both problems' gaps across friction ratios and excursions.

Usage: ``.venv/bin/python bench/gap_map.py [--out bench/gap_map.csv] [--full]``

``T = 10``, ``f_bw = 1``, ``f_u = 5``; ``f_fw/f_bw`` in 0.1, 0.3, 0.5, 0.7, 0.9, 0.99; for each
ratio ``L`` at 5 %, 15 %, ..., 95 % of the proved largest excursion ``kappa T^2/4``; both
problems and both variants (``E = L``, ``E <= L``), ``optimize --fast`` (``--full``: the full
search). One CSV row per point: the value found, the proved bound, the gap and the status,
or ``none: ...`` where no admissible gait was found. Chapter 10 and the README read the
committed ``bench/gap_map.csv``.
"""

from __future__ import annotations

import argparse
import sys
import time

from csv_table import write_table

from wormsym.model.params import Constants, ParameterError
from wormsym.optimize import Problem, optimize
from wormsym.optimize.bounds import max_excursion

RATIOS = (0.1, 0.3, 0.5, 0.7, 0.9, 0.99)
FRACTIONS = tuple((2 * k + 1) / 20 for k in range(10))  # 5 %, 15 %, ..., 95 %
COLUMNS = ["ratio", "problem", "excursion", "L", "value", "bound", "gap", "status", "seconds"]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="bench/gap_map.csv")
    ap.add_argument("--full", action="store_true", help="the full search, not --fast")
    a = ap.parse_args()
    rows = []
    t_all = time.perf_counter()
    for ratio in RATIOS:
        c = Constants(T=10.0, f_bw=1.0, f_fw=ratio, f_u=5.0, L=1.0)
        emax = max_excursion(10.0, 1.0, ratio, 5.0)
        for frac in FRACTIONS:
            L = round(frac * emax, 6)
            for pb in ("speed", "energy"):
                for exc in ("equal", "at-most"):
                    t = time.perf_counter()
                    try:
                        r = optimize(Problem(pb, exc, c.replace(L=L)), fast=not a.full)
                        row = [ratio, pb, exc, L, r.value, r.bound, r.gap, r.status]
                    except ParameterError as err:
                        row = [ratio, pb, exc, L, "", "", "", f"none: {err}"]
                    row.append(round(time.perf_counter() - t, 2))
                    rows.append(row)
                    print(",".join(str(x) for x in row), flush=True)
    write_table(a.out, COLUMNS, rows)
    print(f"{len(rows)} points in {time.perf_counter() - t_all:.0f} s -> {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
