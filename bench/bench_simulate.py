"""Benchmark: the exact event-driven simulator vs the solve_ivp route (rtol 1e-10).

One period of a gait of the paper's design (constant H and I, bang-bang G) at the
paper's physical constants. Both routes run in this process; the script prints the
median time of each, their ratio, and each route's error against the exact
rational values of the derived formulas (period closure, X, W, E).

Run: python bench/bench_simulate.py [--repeat N]
"""

from __future__ import annotations

import argparse
import statistics
import time

from wormsym.design import half_period_arcs, period_force
from wormsym.model.params import GaitParameters
from wormsym.numeric import evaluate_exact
from wormsym.simulate import simulate
from wormsym.simulate.result import summary

POINT = dict(
    T=10,
    f_bw=1,
    f_fw="1/10",
    f_u=5,
    L="22.87",
    T1="10/33",
    u1="15/4",
    v1="-655/132",
    Tmin="459/220",
)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=21)
    args = ap.parse_args()
    p = GaitParameters(**POINT)
    vals = evaluate_exact(p.as_dict())
    arcs = half_period_arcs(vals, p.as_dict(), kind="optimal")
    force = period_force(arcs, p.T)
    y0 = (0.0, 0.0, float(p.u1 - p.v1), float(p.u1 + p.v1))
    fr = (float(p.f_fw), float(p.f_bw))
    # reference values from the exact rational formulas
    X_ref = float(vals["X"])

    def timed(route: str):
        times, res = [], None
        for _ in range(args.repeat):
            t = time.perf_counter()
            res = simulate(fr, force, y0, periods=1, route=route, rtol=1e-10, atol=1e-12)
            times.append(time.perf_counter() - t)
        return statistics.median(times), res

    t_ex, r_ex = timed("double")
    t_iv, r_iv = timed("ivp")
    print(f"one period, {len(arcs) * 2} force segments, {args.repeat} runs each (median)")
    print(
        f"{'route':8s} {'time [s]':>11s} {'period err':>11s} {'X err':>10s} "
        f"{'work-diss':>10s} {'events':>7s}"
    )
    for name, t, r in (("double", t_ex, r_ex), ("ivp", t_iv, r_iv)):
        s = summary(r, float(p.T))
        print(
            f"{name:8s} {t:11.3e} {s['period_error']:11.2e} {abs(s['X'] - X_ref):10.2e} "
            f"{abs(s['actuator_work'] - s['dissipation']):10.2e} {len(r.pieces):7d}"
        )
    print(f"speed ratio ivp/double: {t_iv / t_ex:.1f}x (goal >= 50x)")
    ivp_vs_exact()


def ivp_vs_exact() -> None:
    """The ODE route against the exact one on every gait wormsym builds (issue 10)."""
    from wormsym.design import EXAMPLE_POINT, simulate_design
    from wormsym.simulate import PiecewiseConstant

    print("ivp vs exact (one period; largest |difference| in X, V, E, work, positive work,")
    print("dissipation; in switch times), README point:")
    cases = []
    for kind in ("optimal", "constant"):
        _, r1 = simulate_design(EXAMPLE_POINT, kind, route="double")
        t = time.perf_counter()
        _, r2 = simulate_design(EXAMPLE_POINT, kind, route="ivp")
        cases.append((kind, r1, r2, time.perf_counter() - t, float(EXAMPLE_POINT.T)))
    inch = PiecewiseConstant((0, 1, 10, 11, 20), (1.0, 0.0, -1.0, 0.0), periodic=True)
    r1 = simulate((0.1, 1.0), inch, (0, 0, 0, 0), periods=1)
    t = time.perf_counter()
    r2 = simulate((0.1, 1.0), inch, (0, 0, 0, 0), periods=1, route="ivp")
    cases.append(("inchworm (F = f_bw)", r1, r2, time.perf_counter() - t, 20.0))
    keys = ("X", "V", "E", "W", "actuator_work_positive", "dissipation")
    for name, r1, r2, dt, T in cases:
        a, b = summary(r1, T), summary(r2, T)
        err = max(abs(a[k] - b[k]) for k in keys)
        sw = max(
            (abs(x - y) for x, y in zip(a["switch_times"], b["switch_times"], strict=True)),
            default=0.0,
        )
        print(f"  {name:22s} ivp {dt:6.3f} s   values {err:.1e}   switch times {sw:.1e}")


if __name__ == "__main__":
    main()
