"""Time of ``wormsym optimize`` at the paper's parameters, and 1000 random forces vs the bounds.

Usage: ``.venv/bin/python bench/bench_optimize.py [--forces 1000]``

``--models``: the full ``optimize --model`` search (default settings; ``--fast`` with
``--fast``) on every built-in model and on the isotropic crawler of chapter 11, both
problems, at each model's own excursions and largest forces (a model of length
actuators: its own excursion, the rate limit twice its own largest rate): the time, the
value, the bound and the gap of each.

``--grid FILE.csv``: the speed problem (both variants, ``--fast``) at the paper's constants
for ``L = 2.5, 5, ..., 65``, one row per point (value, bound, gap, status, strokes, E,
seconds); chapter 10 plots the committed ``bench/speed_gaps.csv``. ``--full`` runs the grid
without ``--fast``.

``--times FILE.csv``: the time of ``optimize`` (as the command runs it:
``wormsym.verbs.optimize.optimize_point``, in this process, so without the interpreter's
start-up) at the paper's constants for ``L = 2.5, 5, ..., 60``, both problems, both
variants, ``--fast`` and full; one row per run (problem, excursion, L, fast, seconds,
value, status) and, last, the slowest run of each kind against the goals (``--fast``
< 5 s, full < 60 s). Run it alone on a quiet machine for the README's figures; on a loaded
one the times are upper estimates.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np
from csv_table import write_table

from wormsym.optimize import Constants, Problem, optimize

sys.path.insert(0, "tests/optimize")
from test_bounds import random_force_verdict  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--forces", type=int, default=1000)
    ap.add_argument("--grid", help="write the speed grid to this CSV and stop")
    ap.add_argument("--full", action="store_true", help="the grid without --fast")
    ap.add_argument("--models", action="store_true", help="optimize --model on the built-ins")
    ap.add_argument("--fast", action="store_true", help="with --models: the --fast search")
    ap.add_argument("--times", help="time every paper-constants point into this CSV and stop")
    a = ap.parse_args()
    if a.times:
        return times(a.times)
    if a.models:
        return models(a.fast)
    P = Constants(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=30.0)  # L: set per run
    if a.grid:
        return grid(a.grid, P, not a.full)
    for fast in (True, False):
        for pb in ("energy", "speed"):
            for L in (30.0, 45.0, 62.0):
                t = time.perf_counter()
                r = optimize(Problem(pb, "equal", P.replace(L=L)), fast=fast)
                dt = time.perf_counter() - t
                pcv = r.as_json()["paper_class_value"]
                print(
                    f"{'fast' if fast else 'full'} {pb:6s} L={L:5g}: {dt:6.2f} s"
                    f"  value {r.value:.6g} bound {r.bound:.6g} gap {r.gap:.4f}"
                    f"  paper class {pcv}",
                    flush=True,
                )
    rng = np.random.default_rng(7)
    n_ok = 0
    t = time.perf_counter()
    for k in range(a.forces):
        n = int(rng.integers(1, 7))
        s = random_force_verdict(
            10.0, 0.1, 1.0, 5.0, rng.uniform(-5, 5, n), rng.uniform(0.05, 1, n)
        )
        n_ok += s is not None
        if (k + 1) % 100 == 0:
            print(
                f"random forces: {k + 1}/{a.forces} ({n_ok} with a d-periodic orbit), "
                f"{time.perf_counter() - t:.1f} s",
                flush=True,
            )
    print(f"bounds held for all {n_ok} admissible random forces of {a.forces}")
    return 0


ISOTROPIC = {
    "name": "isotropic", "period": 100,
    "block": [{"mass": 1, "f_fw": "1/2", "f_bw": "1/2"},
              {"mass": 23, "f_fw": "1/10", "f_bw": "1/10"}],
    "actuator": [{"segments": [[4, "1/2"], [16, 0], [1, -1], [79, 0]]}],
}  # fmt: skip


def models(fast: bool) -> int:
    """Every built-in model and the isotropic crawler: the full (or fast) search, timed."""
    from dataclasses import replace

    from wormsym.model.crawler import builtin_models, load_model, parse_model
    from wormsym.model.params import ParameterError
    from wormsym.optimize.chain_search import CrawlerSettings, solve_crawler
    from wormsym.simulate.crawler import simulate_model

    settings = CrawlerSettings()
    if fast:
        settings = replace(settings, starts=0)
    cases = [(name, load_model(name)) for name in builtin_models()]
    cases.append(("isotropic", parse_model(ISOTROPIC)))
    for name, m in cases:
        if m.prescribed:
            strokes(name, m, settings)
            continue
        route = "closed-form" if (m.links or any(b.frictionless for b in m.blocks)) else "rational"
        r = simulate_model(m, periods=1, route=route).history[0]
        Ls = [
            max(float(e["d_max"] - e["d_min"]), 1e-3)
            for e in (r.excursion_extrema(k) for k in range(m.n - 1))
        ]
        fu = [float(max(abs(f) for _, f in a.segments)) for a in m.actuators]
        for pb in ("speed", "energy"):
            t, c = time.perf_counter(), time.process_time()
            try:
                res = solve_crawler(m, pb, fu, Ls, settings=settings)
                dt, dc = time.perf_counter() - t, time.process_time() - c
                gap = "none" if res.gap is None else f"{res.gap:.4f}"
                print(
                    f"{name:12s} {pb:6s} L={[round(x, 4) for x in Ls]} f_u={fu}: {dt:6.1f} s"
                    f" (CPU {dc:.1f} s)  value {res.value!r} bound {res.bound} gap {gap} "
                    f"{res.status}",
                    flush=True,
                )
            except ParameterError as exc:
                dt = time.perf_counter() - t
                print(f"{name:12s} {pb:6s}: {dt:6.1f} s  {exc}", flush=True)
    return 0


#: the goals of the issue: the slowest ``--fast`` and full run at a paper-constants point
GOALS = {True: 5.0, False: 60.0}


def times(path: str) -> int:
    """Every paper-constants point, both problems and variants, fast and full, timed."""
    from wormsym.model.params import ParameterError
    from wormsym.optimize.lobe_bound import _speed_bound_lobes
    from wormsym.verbs.optimize import optimize_point

    P = Constants(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=30.0)
    cols = ["problem", "excursion", "L", "fast", "seconds", "value", "status"]
    rows = []
    for fast in (True, False):
        for pb in ("speed", "energy"):
            for exc in ("equal", "at-most"):
                for k in range(1, 25):
                    L = 2.5 * k
                    _speed_bound_lobes.cache_clear()  # every run pays for its own bound
                    t = time.perf_counter()
                    try:
                        r = optimize_point(Problem(pb, exc, P.replace(L=L)), fast=fast)
                        value, status = r.value, r.status
                    except ParameterError as exc_:
                        value, status = "", f"none: {exc_}"
                    row = [pb, exc, L, fast, round(time.perf_counter() - t, 2), value, status]
                    rows.append(row)
                    print(",".join(str(x) for x in row), flush=True)
    write_table(path, cols, rows)
    for fast in (True, False):
        worst = max((r for r in rows if r[3] is fast), key=lambda r: r[4])
        ok = "meets" if worst[4] < GOALS[fast] else "MISSES"
        print(
            f"slowest {'--fast' if fast else 'full'}: {worst[4]} s ({worst[0]}, {worst[1]}, "
            f"L = {worst[2]:g}); {ok} the goal < {GOALS[fast]:g} s",
            flush=True,
        )
    return 0


def strokes(name: str, m, settings) -> None:
    """A model of length actuators: the stroke search at its own excursion, the rate limit
    twice its own largest rate."""
    from wormsym.model.params import ParameterError
    from wormsym.optimize import stroke_search as ss

    own = m.strokes
    Ls = tuple(float(ss.stroke_excursion(s)[0]) for s in own)
    rates = tuple(2 * float(ss.rate_extreme(s)) for s in own)
    for pb in ("speed", "energy"):
        t, c = time.perf_counter(), time.process_time()
        try:
            res = ss.solve_strokes(m, pb, ss.StrokeLimits(Ls, rates), settings)
            dt, dc = time.perf_counter() - t, time.process_time() - c
            gap = "none" if res.gap is None else f"{res.gap:.4g}"
            print(
                f"{name:12s} {pb:6s} L={list(Ls)} rate_max={list(rates)}: {dt:6.1f} s (CPU "
                f"{dc:.1f} s)  value {res.value!r} bound {res.bound} gap {gap} {res.status}",
                flush=True,
            )
        except ParameterError as exc:
            dt = time.perf_counter() - t
            print(f"{name:12s} {pb:6s}: {dt:6.1f} s  {exc}", flush=True)


def grid(path: str, P: Constants, fast: bool) -> int:
    from wormsym.model.params import ParameterError

    cols = ["L", "excursion", "value", "bound", "gap", "status", "strokes", "E", "seconds"]
    rows = []
    for exc in ("equal", "at-most"):
        for k in range(1, 27):
            L = 2.5 * k
            try:
                r = optimize(Problem("speed", exc, P.replace(L=L)), fast=fast, paper=False)
                j = r.as_json()
                row = [
                    L,
                    exc,
                    j["value"],
                    j["bound"],
                    j["gap"],
                    j["status"],
                    j["strokes"],
                    j["E"],
                    round(r.seconds, 2),
                ]
            except ParameterError as exc_:
                row = [L, exc, "", "", "", f"none: {exc_}", "", "", ""]
            rows.append(row)
            print(",".join(str(x) for x in row), flush=True)
    write_table(path, cols, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
