"""Benchmarks of the generated evaluators (ratios measured in one run).

1. On two workloads of 10^6 points, (a) a 1000 x 1000 grid of (T1, Tmin) and (b) a
   sweep of one parameter (``Tmin`` over 10^6 points, every other input a scalar, the
   most common use; :data:`WORKLOADS`): each covered formula's error-bounded
   ``wormsym.numeric.NAME`` (validation included) vs hand-written numpy of the same formula
   (``HAND``), with the parts of the guaranteed path: the STEP 4 checks (``_check``) and
   the guaranteed value (``_value``: which tier settled it and how many entries were
   computed exactly). Goal: <= 2x for ``P_u``; a formula above 2x is named with its
   dominant part. The ratio is the median of the ratios of calls made in turn
   (``interleaved``), which a shared machine's load moves far less than two medians
   taken one after the other; still, run it a few times and compare.
   What made the difference (about 4x before): the error bound is no longer an array.
   The generated ``NAME_coarse`` returns the value and one scalar ``R`` with ``e_i <= R
   |v_i|`` for every entry (exact ``min``/``max`` reductions of the few subexpressions the
   bound divides by, put into the bound monotonically), so the guarantee costs a few
   reductions; the STEP 4 bounds are pre-filtered with one comparison per entry.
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
    s, d = f_bw + f_fw, f_bw - f_fw
    X = T * u1 + T * T1 * d / 2 - T * T * f_fw * d / (4 * s)
    return hand_W_T(T, f_bw, f_fw, f_u, L, T1, u1, Tmin) / (T * X)


def hand_W_T(T, f_bw, f_fw, f_u, L, T1, u1, Tmin):
    """W_T: the numerator of :func:`hand_P_u` (typed in by hand, the baseline)."""
    s, d, k = f_bw + f_fw, f_bw - f_fw, f_bw - f_u
    return (
        L * s / 2
        - T * T * d * d * (f_bw * f_u + f_fw * f_fw + 2 * f_fw * f_u) / (8 * s * k)
        + T * T1 * d * d * (f_fw + f_u) / (4 * k)
        + T * Tmin * f_u * d * s / (2 * k)
        - T1 * T1 * d * d * s / (4 * k)
        - Tmin * Tmin * f_bw * f_u * s / k
        - u1 * u1 * s / k
        + u1 * d * (T * f_fw + T * f_u - 2 * T1 * f_bw - 2 * T1 * f_fw) / (2 * k)
    )


#: the formulas of section 1 and their hand-written baselines (each takes its ARGS)
HAND = {
    "P_u": hand_P_u,
    "W_T": hand_W_T,
    "P_u_over_floor": lambda T, f_bw, f_fw, f_u, L, T1, u1, Tmin: (
        hand_P_u(T, f_bw, f_fw, f_u, L, T1, u1, Tmin) * T / f_fw
    ),
    "t_dmin": lambda T1, Tmin: T1 + Tmin,
    "t_dmax": lambda T, T1, Tmin: T1 + Tmin + T / 2,
}


def timeit(fn, repeat=7):
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts)


def interleaved(*fns, repeat: int = 15) -> list[list[float]]:
    """Seconds of each call of ``fns``, called in turn ``repeat`` times.

    On a shared machine the load moves within a second; timing two functions one after
    the other (7 of one, then 7 of the other) puts a burst into one of them only, while
    in turn both see it: the ratio of their medians is then stable to a few per cent.
    """
    for fn in fns:
        fn()  # warm: first-call costs (imports, caches) are no part of the figure
    ts: list[list[float]] = [[] for _ in fns]
    for _ in range(repeat):
        for fn, out in zip(fns, ts, strict=True):
            t = time.perf_counter()
            fn()
            out.append(time.perf_counter() - t)
    return ts


def pu_grid(n: int = 1000) -> dict:
    """The section-1 grid: keyword arguments of ``numeric.P_u`` (T1 x Tmin, feasible)."""
    T1 = (np.linspace(0.05, 0.95, n) * numeric.T1_hi(**C))[:, None]
    u1 = 7.0
    lo = numeric.Tmin_lo(**C, T1=T1, u1=u1)
    hi = numeric.Tmin_hi(**C, T1=T1, u1=u1)
    Tmin = lo + np.linspace(0, 1, n)[None, :] * (hi - lo)
    return dict(**C, T1=T1, u1=u1, Tmin=Tmin)


def pu_sweep(n: int = 10**6) -> dict:
    """The one-parameter sweep: ``Tmin`` over ``n`` feasible points, every other input a
    scalar (``T1`` halfway to ``T1_hi``, ``u1 = 7``): the most common use."""
    T1 = 0.5 * float(numeric.T1_hi(**C))
    u1 = 7.0
    lo = float(numeric.Tmin_lo(**C, T1=T1, u1=u1))
    hi = float(numeric.Tmin_hi(**C, T1=T1, u1=u1))
    return dict(**C, T1=T1, u1=u1, Tmin=lo + np.linspace(0, 1, n) * (hi - lo))


#: the workloads of section 1, each the keyword arguments of 10^6 points
WORKLOADS = {
    "1000 x 1000 grid of (T1, Tmin)": lambda: pu_grid(1000),
    "sweep of Tmin over 10^6 points, the others scalars": lambda: pu_sweep(10**6),
}


def pu_ratio(n: int = 1000, repeat: int = 7, kw: dict | None = None) -> tuple[float, float]:
    """``(error-bounded numeric.P_u, hand-written numpy)`` median seconds on the grid
    (``kw``: another workload's inputs, e.g. :func:`pu_sweep`)."""
    kw = pu_grid(n) if kw is None else kw
    np.testing.assert_allclose(numeric.P_u(**kw), hand_P_u(**kw), rtol=1e-12)
    a, b = interleaved(lambda: numeric.P_u(**kw), lambda: hand_P_u(**kw), repeat=repeat)
    return statistics.median(a), statistics.median(b)


def _tier(name: str, kw: dict) -> str:
    """Which tier settled ``name`` on ``kw`` (0: one scalar ratio; 1: coarse; 2: entries)."""
    inp = validate._Inputs({k: kw[k] for k in validate.ARGS[name]}, nan_ok=False)
    coarse = inp.coarse(name)
    if coarse is None:
        return "2 (entries)"
    whole = getattr(numeric.formulas, name + "_coarse", None)
    if whole is not None:
        with np.errstate(all="ignore"):
            _, R = whole(*(inp.a[k] for k in validate.ARGS[name]), A=coarse)
        if R <= validate._R_MAX:
            return "0 (scalar R)"
    v, e = validate._fast(name, inp, coarse)
    with np.errstate(all="ignore"):
        n = int(np.sum(~(np.isfinite(v) & (e <= numeric.TOL * np.abs(v)))))
    return f"1 (coarse; {n} entries per entry)"


def formula_rows(n: int = 1000, repeat: int = 15, grid: dict | None = None) -> list[dict]:
    """Section 1: per formula of :data:`HAND`, the median seconds of each part.

    The four parts are timed in turn (:func:`interleaved`); ``check`` includes the input
    conversion, ``value`` is the guaranteed value on converted, checked inputs. ``grid``:
    the inputs (default the ``n x n`` grid, :func:`pu_grid`).
    """
    grid = pu_grid(n) if grid is None else grid
    rows = []
    for name, hand in HAND.items():
        kw = {k: grid[k] for k in validate.ARGS[name]}
        np.testing.assert_allclose(getattr(numeric, name)(**kw), hand(**kw), rtol=1e-12)

        def value(name=name, kw=kw):
            inp = validate._Inputs(kw, nan_ok=False)
            inp.bad = validate._check(inp, raise_=True)
            t = time.perf_counter()
            validate._value(name, inp, True)
            return time.perf_counter() - t

        ts = interleaved(
            lambda name=name, kw=kw: getattr(numeric, name)(**kw),
            lambda hand=hand, kw=kw: hand(**kw),
            lambda kw=kw: validate._check(validate._Inputs(kw, False), True),
            repeat=repeat,
        )
        vals = [value() for _ in range(repeat)]
        total, hand_t, check = (statistics.median(t) for t in ts)
        rows.append(
            dict(
                name=name,
                total=total,
                hand=hand_t,
                check=check,
                value=statistics.median(vals),
                ratio=statistics.median(a / b for a, b in zip(ts[0], ts[1], strict=True)),
                tier=_tier(name, kw),
            )
        )
    return rows


def why(row: dict) -> str:
    """The dominant part of a formula's guaranteed path, for a ratio above 2x."""
    parts = {
        "the exact STEP 4 checks (_check)": row["check"],
        f"the guaranteed value (_value, tier {row['tier']})": row["value"],
    }
    part, t = max(parts.items(), key=lambda kv: kv[1])
    return (
        f"{part} take {t * 1e3:.2f} ms of {row['total'] * 1e3:.2f} ms; the hand formula is "
        f"{row['hand'] * 1e3:.2f} ms, so the fixed costs of the guarantee (input "
        "conversion, a few min/max reductions, one comparison per entry and bound) weigh "
        "more than the formula's own few array operations"
    )


def main() -> None:
    n = 1000
    T1 = (np.linspace(0.05, 0.95, n) * numeric.T1_hi(**C))[:, None]
    u1 = 7.0
    lo = numeric.Tmin_lo(**C, T1=T1, u1=u1)
    hi = numeric.Tmin_hi(**C, T1=T1, u1=u1)
    Tmin = lo + np.linspace(0, 1, n)[None, :] * (hi - lo)
    t_gen = 0.0
    for k, (what, make) in enumerate(WORKLOADS.items()):
        kw = make()
        rows = formula_rows(n, grid=kw)
        p = next(r for r in rows if r["name"] == "P_u")
        args = [kw[a] for a in validate.ARGS["P_u"]]
        nocheck = timeit(lambda args=args: numeric.formulas.P_u(*args))
        if k == 0:
            t_gen = p["total"]
        print(f"1{'ab'[k]}. on a {what}, medians of 15 in turn, ms (goal: P_u <= 2x)")
        print(
            f"   {'formula':16s} {'numeric':>8s} {'hand':>8s} {'ratio':>6s} {'check':>8s} "
            f"{'value':>8s}  tier"
        )
        for r in rows:
            print(
                f"   {r['name']:16s} {r['total'] * 1e3:8.2f} {r['hand'] * 1e3:8.2f} "
                f"{r['ratio']:5.2f}x {r['check'] * 1e3:8.2f} {r['value'] * 1e3:8.2f}"
                f"  {r['tier']}"
            )
        for r in rows:
            if r["ratio"] > 2:
                print(f"   {r['name']} is above 2x ({r['ratio']:.2f}x): {why(r)}")
        print(
            f"   P_u: generated kernel alone (no validation) {nocheck * 1e3:.2f} ms = "
            f"{nocheck / p['hand']:.2f}x hand; ratio validated/hand = "
            f"{p['ratio']:.2f}x (goal <= 2x)"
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
