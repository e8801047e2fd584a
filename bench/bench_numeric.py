"""Benchmarks of the generated evaluators (ratios measured in one run).

1. P_u on a 1000 x 1000 grid of (T1, Tmin): ``wormsym.numeric.P_u`` (validation
   included) vs hand-written numpy of the same formula. Goal: <= 2x (issue 19). Not met
   yet: the error-bounded path costs the generated ``P_u_bound`` kernel (the value and its
   error bound: about 3.5x the hand formula alone) plus the exact STEP 4 checks of
   ``Tmin`` against its two bounds on the full grid; the coarse first tier (bounds from
   the inputs' largest magnitudes, per-entry bounds only where that does not guarantee)
   took it from about 8.5x to about 4x.
2. Per point: ``wormsym.numeric.P_u`` vs SymPy ``subs``/``evalf`` of the derived
   expression on a sample of points. Goal: >= 1e4x faster per point.
3. ``wormsym evaluate`` cold start as a whole process. Goal: < 1 s.
4. The error-bounded path near ``f_u = f_bw`` (``eta = 1 + 1e-7``): how many entries of a
   100 x 100 grid the float error bound cannot guarantee (they are recomputed exactly),
   and the time per entry. Informational (no goal).

``wormsym.numeric`` guarantees every value to 1e-10 (a generated running error
bound beside each float, exact rational fallback where it does not guarantee 1e-10) and
decides every bound exactly; ratio 1 measures that price against plain numpy.

Run: python bench/bench_numeric.py
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time

import numpy as np

from wormsym import numeric
from wormsym.numeric import validate

C = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=28.0)


def hand_P_u(T, f_bw, f_fw, f_u, L, T1, u1, Tmin):
    """P_u = W_T / (T X), typed in by hand from `wormsym derive` (the baseline)."""
    s, d, k = f_bw + f_fw, f_bw - f_fw, f_bw - f_u
    W = (
        L * s / 2
        - T * T * d * d * (f_bw * f_u + f_fw * f_fw + 2 * f_fw * f_u) / (8 * s * k)
        + T * T1 * d * d * (f_fw + f_u) / (4 * k)
        + T * Tmin * f_u * d * s / (2 * k)
        - T1 * T1 * d * d * s / (4 * k)
        - Tmin * Tmin * f_bw * f_u * s / k
        - u1 * u1 * s / k
        + u1 * d * (T * f_fw + T * f_u - 2 * T1 * f_bw - 2 * T1 * f_fw) / (2 * k)
    )
    X = T * u1 + T * T1 * d / 2 - T * T * f_fw * d / (4 * s)
    return W / (T * X)


def timeit(fn, repeat=7):
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts)


def pu_grid(n: int = 1000) -> dict:
    """The section-1 grid: keyword arguments of ``numeric.P_u`` (T1 x Tmin, feasible)."""
    T1 = (np.linspace(0.05, 0.95, n) * numeric.T1_hi(**C))[:, None]
    u1 = 7.0
    lo = numeric.Tmin_lo(**C, T1=T1, u1=u1)
    hi = numeric.Tmin_hi(**C, T1=T1, u1=u1)
    Tmin = lo + np.linspace(0, 1, n)[None, :] * (hi - lo)
    return dict(**C, T1=T1, u1=u1, Tmin=Tmin)


def pu_ratio(n: int = 1000, repeat: int = 7) -> tuple[float, float]:
    """``(error-bounded numeric.P_u, hand-written numpy)`` median seconds on the grid."""
    kw = pu_grid(n)
    np.testing.assert_allclose(numeric.P_u(**kw), hand_P_u(**kw), rtol=1e-12)
    return timeit(lambda: numeric.P_u(**kw), repeat), timeit(lambda: hand_P_u(**kw), repeat)


def main() -> None:
    n = 1000
    T1 = (np.linspace(0.05, 0.95, n) * numeric.T1_hi(**C))[:, None]
    u1 = 7.0
    lo = numeric.Tmin_lo(**C, T1=T1, u1=u1)
    hi = numeric.Tmin_hi(**C, T1=T1, u1=u1)
    Tmin = lo + np.linspace(0, 1, n)[None, :] * (hi - lo)
    a = numeric.P_u(**C, T1=T1, u1=u1, Tmin=Tmin)
    b = hand_P_u(**C, T1=T1, u1=u1, Tmin=Tmin)
    np.testing.assert_allclose(a, b, rtol=1e-12)
    t_gen = timeit(lambda: numeric.P_u(**C, T1=T1, u1=u1, Tmin=Tmin))
    t_hand = timeit(lambda: hand_P_u(**C, T1=T1, u1=u1, Tmin=Tmin))
    t_gen_nocheck = timeit(
        lambda: numeric.formulas.P_u(C["T"], C["f_bw"], C["f_fw"], C["f_u"], C["L"], T1, u1, Tmin)
    )
    print(f"1. P_u on a {n}x{n} grid (median of 7)")
    print(f"   wormsym.numeric.P_u (validated): {t_gen * 1e3:8.2f} ms")
    print(f"   generated kernel, no validation: {t_gen_nocheck * 1e3:8.2f} ms")
    print(f"   hand-written numpy:              {t_hand * 1e3:8.2f} ms")
    print(
        f"   ratio validated/hand = {t_gen / t_hand:.2f}x (goal <= 2x); "
        f"kernel/hand = {t_gen_nocheck / t_hand:.2f}x"
    )

    import sympy as sp

    from wormsym.derive import optimal
    from wormsym.model import symbols

    S = symbols
    expr = optimal.derive().P_u
    pts = [
        (float(T1[i, 0]), float(Tmin[i, j]))
        for i, j in ((0, 0), (500, 500), (999, 3), (10, 900), (700, 100))
    ]
    t = time.perf_counter()
    vals = [
        expr.subs(
            {
                S.T: 10,
                S.f_bw: 1,
                S.f_fw: sp.Rational(1, 10),
                S.f_u: 5,
                S.L: 28,
                S.T1: x,
                S.u1: 7,
                S.Tmin: y,
            }
        ).evalf()
        for x, y in pts
    ]
    t_sym = (time.perf_counter() - t) / len(pts)
    for (x, y), v in zip(pts, vals, strict=True):
        assert abs(float(v) - numeric.P_u(**C, T1=x, u1=u1, Tmin=y)) < 1e-12 * abs(float(v))
    t_num = t_gen / (n * n)
    print("2. per point")
    print(f"   SymPy subs/evalf: {t_sym * 1e6:10.1f} us/point ({len(pts)} points)")
    print(f"   wormsym.numeric:  {t_num * 1e9:10.2f} ns/point (on the grid)")
    print(f"   ratio = {t_sym / t_num:.3g}x faster (goal >= 1e4x)")

    cmd = [
        sys.executable,
        "-m",
        "wormsym",
        "evaluate",
        "--T",
        "10",
        "--f-bw",
        "1",
        "--f-fw",
        "1/10",
        "--f-u",
        "5",
        "--L",
        "28",
        "--T1",
        "10/33",
        "--u1",
        "15/4",
        "--v1",
        "-655/132",
        "--Tmin",
        "459/220",
        "--json",
    ]
    subprocess.run(cmd, check=True, capture_output=True)
    ts = []
    for _ in range(7):
        t = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        ts.append(time.perf_counter() - t)
    base = [sys.executable, "-c", "pass"]
    tb = timeit(lambda: subprocess.run(base, check=True), repeat=7)
    print("3. cold start of `wormsym evaluate --json` (whole process, median of 7)")
    med = statistics.median(ts) * 1e3
    print(f"   {med:.0f} ms (goal < 1000 ms); bare python: {tb * 1e3:.0f} ms")


def bench_near_eta_one() -> None:
    """Section 4: the share of exactly recomputed entries where eta -> 1+."""
    c = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=1.0 + 1e-7, L=1.0)
    n = 100
    T1 = (np.linspace(0.05, 0.95, n) * numeric.T1_hi(**c))[:, None]
    u1 = 0.5 * (numeric.u1_lo(**c, T1=T1) + numeric.u1_hi(**c, T1=T1))
    lo = numeric.Tmin_lo(**c, T1=T1, u1=u1)
    hi = numeric.Tmin_hi(**c, T1=T1, u1=u1)
    Tmin = lo + np.linspace(0, 1, n)[None, :] * (hi - lo)
    kw = dict(**c, T1=T1, u1=u1, Tmin=Tmin)
    inp = validate._Inputs(kw, nan_ok=False)
    v, e = validate._fast("P_u", inp)
    share = float(np.mean(~(e <= numeric.TOL * np.abs(v))))
    t = timeit(lambda: numeric.P_u(**kw, invalid="nan"), repeat=3)
    print("4. P_u near eta = 1 + 1e-7 on a 100x100 grid")
    print(f"   entries recomputed exactly: {share:.1%}; {t / n / n * 1e6:.1f} us/entry")


if __name__ == "__main__":
    main()
    bench_near_eta_one()
