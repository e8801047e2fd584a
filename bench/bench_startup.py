"""Cold start of the ``wormsym`` verbs: median wall time of whole processes (issue 19).

Each verb runs ``N`` times as ``python -m wormsym ...`` in a fresh interpreter, after
one warm-up run that also writes the bytecode caches (``PYTHONDONTWRITEBYTECODE`` is
removed from the children's environment: an installed package has its ``.pyc`` files,
so a start that compiles ``formulas.py`` every time would measure the wrong thing).
The goal of every light verb is < 0.3 s; a bare ``python -c pass`` is printed beside
them for scale. On a shared machine the medians move with the load: say so beside the
figures.

Run: python bench/bench_startup.py [N]
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time

#: the README's example point
EXAMPLE = (
    "--T 10 --f-bw 1 --f-fw 1/10 --f-u 5 --L 32.261 --T1 1/3 --u1 5 --v1 -7 --Tmin 2"
).split()

#: (label, arguments, goal in seconds)
VERBS: tuple[tuple[str, list[str], float], ...] = (
    ("--help", ["--help"], 0.3),
    ("evaluate", ["evaluate", *EXAMPLE], 0.3),
    ("evaluate --json", ["evaluate", "--json", *EXAMPLE], 0.3),
    ("simulate (two-block)", ["simulate", *EXAMPLE], 0.3),
    ("simulate --model inchworm", ["simulate", "--model", "inchworm", "--json"], 0.3),
    ("models", ["models"], 0.3),
)


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def median_start(args: list[str], n: int = 7) -> float:
    """The median wall time (s) of ``python -m wormsym ARGS`` over ``n`` runs."""
    cmd = (
        [sys.executable, *args] if args[:1] == ["-c"] else [sys.executable, "-m", "wormsym", *args]
    )
    env = _env()
    subprocess.run(cmd, capture_output=True, env=env)  # warm-up: bytecode, file cache
    ts = []
    for _ in range(n):
        t = time.perf_counter()
        subprocess.run(cmd, capture_output=True, env=env)
        ts.append(time.perf_counter() - t)
    return statistics.median(ts)


def rows(n: int = 7) -> list[tuple[str, float, float]]:
    """``[(verb, median seconds, goal seconds), ...]``, bare python first (goal 0)."""
    out = [("python -c pass (for scale)", median_start(["-c", "pass"], n), 0.0)]
    out += [(label, median_start(args, n), goal) for label, args, goal in VERBS]
    return out


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    print(f"cold start, median of {n} whole processes ({os.cpu_count()} cores)")
    for label, t, goal in rows(n):
        verdict = "" if not goal else ("  ok" if t < goal else "  MISSED")
        want = f"(goal < {goal:.1f} s)" if goal else ""
        print(f"  {label:28s} {t:6.3f} s  {want}{verdict}")


if __name__ == "__main__":
    main()
