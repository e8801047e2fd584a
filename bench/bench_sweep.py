"""Throughput of ``wormsym sweep``: points per second, serial vs 2 processes vs Dask (issue 22).

Two sweeps: an ``evaluate`` grid (the README's point, ``L`` x ``Tmin``, N points) and a
small ``optimize --problem energy --fast`` sweep over ``L``. Each runs serial (in this
process), on 2 local processes and on a Dask LocalCluster of 2 workers (skipped, saying
so, where dask.distributed is missing), into a fresh CSV; the wall time includes starting
the pool or the cluster, as a user sees it (one point is run first, untimed, so that
every backend starts with the modules imported). The three tables are checked equal (the
``optimize`` ``seconds`` column aside, a timing). On a shared machine the rates move with
the load: say so beside the figures.

Run: python bench/bench_sweep.py [N]
"""

from __future__ import annotations

import csv
import importlib.util
import os
import sys
import tempfile
import time

from wormsym.app import sweep
from wormsym.app.cli import sweep_verb

EVALUATE = [
    "--T", "10", "--f-bw", "1", "--f-fw", "1/10", "--f-u", "5",
    "--T1", "1/3", "--u1", "17/4", "--v1=-11/2",
]  # fmt: skip
OPTIMIZE = [
    "--problem", "energy", "--fast", "--T", "10", "--f-bw", "1", "--f-fw", "0.1",
    "--f-u", "5", "--L", "10:45:2.5",
]  # fmt: skip


def _table(path: str) -> list[dict]:
    with open(path, newline="") as fh:
        return [{k: v for k, v in r.items() if k != "seconds"} for r in csv.DictReader(fh)]


def bench(label: str, verb: str, args: list[str]) -> None:
    plan = sweep.plan(sweep_verb(verb), args)
    n = len(plan.points)
    backends = [("serial", "serial", 1), ("2 processes", "processes", 2)]
    if importlib.util.find_spec("distributed") is not None:
        backends.append(("Dask, 2 workers", "dask", 2))
    else:
        print("  (Dask skipped: dask.distributed is not installed)", file=sys.stderr)
    sweep.run_point(plan.verb, plan.points[0].argv)  # imports and caches: not timed
    tables = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, backend, workers in backends:
            out = os.path.join(tmp, f"{backend}.csv")
            t0 = time.perf_counter()
            counts = sweep.sweep(plan, out, backend=backend, workers=workers)
            dt = time.perf_counter() - t0
            assert counts["run"] == n, counts
            tables.append(_table(out))
            print(f"{label:28s} {name:16s} {n:5d} points {dt:7.2f} s {n / dt:8.1f} points/s")
    assert all(t == tables[0] for t in tables), "the backends disagree"


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 400
    steps = max(1, n // 20)
    grid = ["--L", f"31:{31 + (steps - 1) * 0.1:.10g}:0.1", "--Tmin", "2:2.19:0.01"]
    print(f"cores: {os.cpu_count()}, load average {os.getloadavg()[0]:.2f}")
    bench("evaluate (L x Tmin)", "evaluate", [*EVALUATE, *grid])
    bench("optimize --fast (L)", "optimize", OPTIMIZE)


if __name__ == "__main__":
    main()
