"""The map's largest speed gaps beside the relaxations, unchained and with ``u`` chained.

Usage: ``.venv/bin/python bench/chain_relaxation.py [--out bench/chain_relaxation.csv]``

For each friction ratio of ``bench/gap_map.csv`` from 0.3 to 0.9, the point of the largest
speed gap (``E = L``): the best gait found, the proved bound, and the best points that a
multi-start local search finds in three relaxations with 2, 4 and 6 runs:
``wormsym.optimize.lobe_bound.lobe_relaxation`` (the per-lobe inequalities, each run's
entry level of ``u`` free; the runs' lengths and impulses at most ``T`` and ``f_fw T``), the
same with ``exact=True`` (both sums exact, as on every gait) and
``wormsym.optimize.lobe_bound.chain_relaxation`` (exact sums, ``u`` chained through the
runs; ``chained_two`` is its best point with two runs alone, one window of impulse each).
All are *lower* estimates of their suprema,
**not** bounds: they say how far a bound built on each set of inequalities could go at
best. Then the same at the paper's constants, at every ``L`` of ``bench/speed_gaps.csv``
whose gap is above 2 % (``E <= L``). The column ``table`` names the table each point comes
from. Chapter 10 reads the committed ``bench/chain_relaxation.csv``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from csv_table import write_table

from wormsym.optimize.lobe_bound import chain_relaxation, lobe_relaxation
from wormsym.optimize.study import read_gap_map, read_gaps

COLUMNS = [
    "table",
    "ratio",
    "L",
    "best_found",
    "bound",
    "unchained",
    "exact",
    "chained",
    "chained_two",
    "seconds",
]
RATIOS = (0.3, 0.5, 0.7, 0.9)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="bench/chain_relaxation.csv")
    ap.add_argument("--starts", type=int, default=40)
    a = ap.parse_args()
    T, fb, fu = 10.0, 1.0, 5.0
    gmap = read_gap_map(Path(__file__).with_name("gap_map.csv"))
    points = []
    for ratio in RATIOS:
        pts = [r for r in gmap if r.ratio == ratio and r.problem == "speed"
               and r.excursion == "equal" and r.gap == r.gap]  # fmt: skip
        points.append(("gap_map", ratio, max(pts, key=lambda r: r.gap)))
    gaps = read_gaps(Path(__file__).with_name("speed_gaps.csv"))
    points += [("speed_gaps", 0.1, r) for r in gaps if r.excursion == "at-most" and r.gap > 0.02]
    rows = []
    for table, ratio, r in points:
        t = time.perf_counter()
        args = (T, r.L, fb, ratio, fu)
        un = max(lobe_relaxation(*args, runs=n, starts=a.starts) for n in (2, 4, 6))
        ex = max(lobe_relaxation(*args, runs=n, starts=a.starts, exact=True) for n in (2, 4, 6))
        ch = [chain_relaxation(*args, runs=n, starts=a.starts) for n in (2, 4, 6)]
        rows.append([table, ratio, r.L, r.value, r.bound, un, ex, max(ch), ch[0],
                     round(time.perf_counter() - t, 1)])  # fmt: skip
        print(",".join(str(x) for x in rows[-1]), flush=True)
    write_table(a.out, COLUMNS, rows)
    print(f"{len(rows)} points -> {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
