"""The paper's second problem, numerically: the best ``(T1, Tmin)`` pair for ``P_u``.

The gait variables are placed by their *relative* position between the lower and
upper bounds of STEP 4, as in the paper's Simulations section:

* ``T1 = T1r * T1_hi`` with ``T1_hi = min(T rho/(1+rho), T rho/(1+rho) (eta-1)/(eta+1))``
  (``bounds="derived"``) or ``T rho/(1+rho)`` (``bounds="paper"``, the printed
  ``eqn_bound_final_T1``);
* ``u1 = u_lo + u_ratio (u_hi - u_lo)`` (``eqn_bound_final_u``);
* ``v1 = v_lo + v_ratio (v_hi - v_lo)`` (``eqn_bound_final_v``; ``bounds="paper"``
  uses the printed ``K``);
* ``Tmin = Tmin_lo + Tminr (Tmin_hi - Tmin_lo)`` (``eqn_bound_final_Tmin``).

For fixed ``T1``, ``P_u`` is a convex quadratic in ``Tmin`` (STEP 5), so the best
``Tmin`` on each interval where ``E(T) = L`` is attainable is the clipped vertex;
the best ``T1r`` is then found by a grid search refined with a bounded scalar
minimisation.

With this placement ``P_u`` depends on neither ``T1`` nor ``v_ratio`` (only the
attainability of ``E(T) = L`` does). As ``T1 -> 0`` the attainable interval
``[E_min, E_max]`` shrinks to one value ``E0(Tmin)`` (:func:`small_T1_limit`, closed
form), and ``P_u`` at ``L = E0(Tmin)`` equals the friction floor ``f_fw/T``. So the
optimum approaches the floor as ``T1 -> 0`` exactly when ``L`` lies in the range of
``E0`` over the limiting ``Tmin`` interval (:func:`small_T1_L_range`; with the paper's
constants and ``u_ratio = 0.2``: ``[21.7729, 26325/968 = 27.1952]``); above it, e.g. at
``L = 28``, the optimum is ``P_u = 0.011202`` at ``T1r = 0.39``.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import cache

import numpy as np
import sympy as sp

from wormsym.derive import bounds, optimal
from wormsym.derive.calculus import tidy
from wormsym.model.params import Constants
from wormsym.model.symbols import PARAMETERS, T1, K, L, T, Tmin, f_bw, f_fw, f_u, u1, v1
from wormsym.numeric import ARGS, PARAMS, formulas
from wormsym.paper import printed
from wormsym.paper.register import as_primary

_ARGS = PARAMETERS  # the one parameter table (wormsym.model.params.GAIT_PARAMETERS)


def paper_bound_exprs() -> tuple[sp.Expr, sp.Expr]:
    """The paper's printed ``T1`` upper bound and ``v1`` lower bound (with its ``K``).

    SymPy expressions in the primary symbols: the placement ``bounds_kind="paper"``
    (also exported as JavaScript for the book's Explore page).
    """
    K_p = as_primary(printed.K_PRINTED)
    return as_primary(printed.T1_BOUNDS[1]), as_primary(printed.V1_BOUNDS[0].subs(K, K_p))


@cache
def _paper_bounds():
    """The paper's printed ``T1`` upper bound and ``v1`` lower bound, numerically.

    With the paper's ``K``; functions of the nine parameters, for ``bounds_kind="paper"``.
    """
    t1_hi, v_lo = paper_bound_exprs()
    return (
        sp.lambdify(_ARGS, t1_hi, modules="numpy", cse=True),
        sp.lambdify(_ARGS, v_lo, modules="numpy", cse=True),
    )


class _Generated:
    """The generated evaluators (no validation), called with all nine parameters."""

    def __getitem__(self, name):
        fn = getattr(formulas, name)
        idx = [PARAMS.index(a) for a in ARGS[name]]
        return lambda *a: fn(*(a[i] for i in idx))


def _fns() -> dict:
    g = _Generated()
    names = (
        "T1_hi",
        "u1_lo",
        "u1_hi",
        "v1_lo",
        "v1_hi",
        "Tmin_lo",
        "Tmin_hi",
        "P_u",
        "E_min",
        "E_max",
    )
    out = {n: g[n] for n in names}
    out["T1_hi_derived"] = out.pop("T1_hi")
    out["T1_hi_paper"], out["v_lo_paper"] = _paper_bounds()
    out["u_lo"], out["u_hi"], out["v_hi"] = out.pop("u1_lo"), out.pop("u1_hi"), out.pop("v1_hi")
    out["v_lo_derived"] = out.pop("v1_lo")
    out["tm_lo"], out["tm_hi"] = out.pop("Tmin_lo"), out.pop("Tmin_hi")
    for key in ("P_u", "E_min", "E_max"):
        out[f"{key}_coeffs"] = [g[f"{key}_{c}"] for c in "abc"]
    return out


def gait_args(
    c: Constants, T1: object, u1: object = 0.0, v1: object = 0.0, Tmin: object = 0.0
) -> tuple:
    """Positional arguments of the generated evaluators (the parameter table's order).

    ``(T, f_bw, f_fw, f_u, L, T1, u1, v1, Tmin)``, the constants ``c`` as floats (the
    evaluators here are numpy functions) and the gait variables as given (floats or
    arrays).
    """
    return (*c.as_floats().astuple(), T1, u1, v1, Tmin)


def place(
    c: Constants,
    T1r: np.ndarray | float,
    Tminr: np.ndarray | float,
    u_ratio: float,
    v_ratio: float,
    bounds_kind: str = "derived",
) -> dict[str, np.ndarray]:
    """Absolute ``T1, u1, v1, Tmin`` from relative positions (see the module docstring)."""
    if bounds_kind not in ("derived", "paper"):
        raise ValueError(f"bounds_kind must be 'derived' or 'paper', got {bounds_kind!r}")
    fn = _fns()
    T1r, Tminr = np.broadcast_arrays(np.asarray(T1r, float), np.asarray(Tminr, float))
    T1v = T1r * fn[f"T1_hi_{bounds_kind}"](*gait_args(c, 0.0))
    u_lo, u_hi = fn["u_lo"](*gait_args(c, T1v)), fn["u_hi"](*gait_args(c, T1v))
    u1v = u_lo + u_ratio * (u_hi - u_lo)
    v_lo = fn[f"v_lo_{bounds_kind}"](*gait_args(c, T1v, u1v))
    v_hi = fn["v_hi"](*gait_args(c, T1v, u1v))
    v1v = v_lo + v_ratio * (v_hi - v_lo)
    tlo, thi = fn["tm_lo"](*gait_args(c, T1v, u1v, v1v)), fn["tm_hi"](*gait_args(c, T1v, u1v, v1v))
    Tm = tlo + Tminr * (thi - tlo)
    return {
        "T1": T1v,
        "u1": u1v,
        "v1": v1v,
        "Tmin": Tm,
        "Tmin_lo": tlo,
        "Tmin_hi": thi,
        "v1_lo": v_lo,
        "v1_hi": v_hi,
        "u1_lo": u_lo,
        "u1_hi": u_hi,
    }


def P_u_grid(c: Constants, T1r, Tminr, u_ratio, v_ratio, bounds_kind="derived") -> dict:
    """``P_u`` (optimal G, ``E = L``) and the attainability of ``L`` on a grid."""
    fn = _fns()
    pl = place(c, T1r, Tminr, u_ratio, v_ratio, bounds_kind)
    a = gait_args(c, pl["T1"], pl["u1"], pl["v1"], pl["Tmin"])
    E_lo, E_hi = fn["E_min"](*a), fn["E_max"](*a)
    return {
        **pl,
        "P_u": fn["P_u"](*a),
        "E_min": E_lo,
        "E_max": E_hi,
        "attainable": (E_lo <= float(c.L)) & (float(c.L) <= E_hi),
    }


def best_Tmin(c: Constants, T1v: float, u1v: float, v1v: float, lo: float, hi: float):
    """The ``Tmin`` in ``[lo, hi]`` minimising ``P_u`` where ``E(T) = L`` is attainable.

    Returns ``(Tmin, P_u)`` or ``(nan, inf)`` if ``L`` is attainable nowhere.
    """
    fn = _fns()
    a = gait_args(c, T1v, u1v, v1v, 0.0)
    cuts = [lo, hi]
    for key in ("E_min_coeffs", "E_max_coeffs"):
        co = [float(f(*a)) for f in fn[key]]
        co[-1] -= float(c.L)
        for r in np.roots(co) if any(co[:-1]) else []:
            if abs(r.imag) < 1e-12 and lo < r.real < hi:
                cuts.append(float(r.real))
    cuts = sorted(cuts)
    pc = [float(f(*a)) for f in fn["P_u_coeffs"]]
    vertex = -pc[1] / (2 * pc[0])
    best = (float("nan"), float("inf"))
    for x0, x1 in zip(cuts, cuts[1:], strict=False):
        mid = 0.5 * (x0 + x1)
        am = gait_args(c, T1v, u1v, v1v, mid)
        if not fn["E_min"](*am) <= float(c.L) <= fn["E_max"](*am):
            continue
        x = min(max(vertex, x0), x1)
        val = float(np.polyval(pc, x))
        if val < best[1]:
            best = (x, val)
    return best


@dataclass(frozen=True)
class OptimalPair:
    """The optimum of the second problem for ``P_u``."""

    T1r: float
    Tminr: float
    T1: float
    Tmin: float
    u1: float
    v1: float
    P_u: float


def optimal_pair(
    c: Constants, u_ratio: float, v_ratio: float, bounds_kind: str = "derived", n_grid: int = 400
) -> OptimalPair:
    """Minimise ``P_u`` over ``(T1r, Tminr)`` subject to ``E(T) = L`` being attainable.

    Raises
    ------
    ValueError
        If ``E(T) = L`` is attainable nowhere on the ``T1`` range.
    """

    def f(T1r: float) -> float:
        pl = place(c, T1r, 0.0, u_ratio, v_ratio, bounds_kind)
        vals = [float(np.asarray(pl[k])) for k in ("T1", "u1", "v1", "Tmin_lo", "Tmin_hi")]
        if not vals[3] <= vals[4]:
            return float("inf")
        return best_Tmin(c, *vals)[1]

    grid = (np.arange(n_grid) + 0.5) / n_grid
    vals = np.array([f(x) for x in grid])
    if not np.isfinite(vals).any():
        raise ValueError("E(T) = L is attainable for no T1 in the range: L is out of reach")
    k = int(np.argmin(vals))
    lo, hi = grid[max(k - 1, 0)] - 0.5 / n_grid, grid[min(k + 1, n_grid - 1)] + 0.5 / n_grid
    from scipy.optimize import minimize_scalar  # ~0.5 s of import: only where it is used

    res = minimize_scalar(
        f, bounds=(max(lo, 1e-12), min(hi, 1 - 1e-12)), method="bounded", options={"xatol": 1e-12}
    )
    T1r = float(res.x) if res.fun <= vals[k] else float(grid[k])
    pl = place(c, T1r, 0.0, u_ratio, v_ratio, bounds_kind)
    T1v, u1v, v1v, tlo, thi = (
        float(np.asarray(pl[k])) for k in ("T1", "u1", "v1", "Tmin_lo", "Tmin_hi")
    )
    Tm, Pu = best_Tmin(c, T1v, u1v, v1v, tlo, thi)
    return OptimalPair(T1r, (Tm - tlo) / (thi - tlo), T1v, Tm, u1v, v1v, Pu)


#: the relative positions of ``u1`` and ``v1`` (the Simulations section's u_ratio, v_ratio)
u_ratio_sym = sp.Symbol("u_ratio", nonnegative=True)
v_ratio_sym = sp.Symbol("v_ratio", nonnegative=True)


@dataclass(frozen=True)
class SmallT1Limit:
    """The placement of the Simulations section in the limit ``T1 -> 0`` (derived bounds).

    Attributes
    ----------
    E0 : sympy.Expr
        ``lim E_min = lim E_max`` as ``T1 -> 0`` with ``u1, v1`` placed by ``u_ratio,
        v_ratio`` (:func:`place`): the attainable interval shrinks to this one value, a
        quadratic in ``Tmin`` free of ``v_ratio``.
    E0_coeffs : tuple
        ``(a, b, c)`` with ``E0 = a Tmin^2 + b Tmin + c``; ``a < 0`` (``f_u > f_bw``).
    Tmin_peak : sympy.Expr
        ``-b/(2a) = T (f_bw - f_fw)/(4 f_bw)``, where ``E0`` is largest (the vertex of
        ``P_u`` in ``Tmin`` too).
    Tmin_lower, Tmin_upper : tuple
        The limits of the ``Tmin`` bounds (``eqn_bound_final_Tmin``).
    P_u : sympy.Expr
        ``P_u`` (optimal G, ``E(T) = L``) with the placement: free of ``T1`` and ``v_ratio``.
    P_u_minus_floor_at_E0 : sympy.Expr
        ``P_u`` at ``L = E0(Tmin)`` minus the friction floor ``f_fw/T``: ``0`` for every
        ``Tmin``.
    """

    E0: sp.Expr
    E0_coeffs: tuple[sp.Expr, sp.Expr, sp.Expr]
    Tmin_peak: sp.Expr
    Tmin_lower: tuple[sp.Expr, ...]
    Tmin_upper: tuple[sp.Expr, ...]
    P_u: sp.Expr
    P_u_minus_floor_at_E0: sp.Expr


@cache
def small_T1_limit() -> SmallT1Limit:
    """Derive the ``T1 -> 0`` limit of the problem-2 placement (see :class:`SmallT1Limit`).

    As ``T1 -> 0`` the placed ``v1`` tends to ``-u1`` (``x2'(t1) -> 0``) and ``I(t3+T3)``
    to ``f_bw T3``: the ``f_u`` arcs of H and I shrink to nothing, so ``E_min`` and
    ``E_max`` meet. The gait becomes an inchworm, and ``P_u`` at ``L = E0`` is the floor.
    """
    bd, at = bounds.derive(), optimal.attainable()
    # the placement of :func:`place` (bounds_kind="derived"), symbolically; for small T1
    # the binding v1 lower bound is the K = 1 + eta branch (the other tends to
    # -(eta-1) f_bw T3 - u1 < -u1)
    u_pl = bd.u1_lower[0] + u_ratio_sym * (bd.u1_upper[0] - bd.u1_lower[0])
    v_pl = bd.v1_lower[0] + v_ratio_sym * (bd.v1_upper[0] - bd.v1_lower[0])

    def placed(e: sp.Expr) -> sp.Expr:
        return sp.sympify(e).subs(v1, v_pl).subs(u1, u_pl)

    # E_min and E_max have no T1 in a denominator: the limit is the value at T1 = 0
    lim = [sp.cancel(sp.together(placed(e).subs(T1, 0))) for e in (at.E_min, at.E_max)]
    assert sp.cancel(lim[0] - lim[1]) == 0
    E0 = lim[1]
    poly = sp.Poly(sp.expand(E0), Tmin)
    assert poly.degree() == 2 and not E0.has(v_ratio_sym)
    a, b, c = (tidy(x) for x in poly.all_coeffs())
    P_u = tidy(placed(optimal.derive().P_u))
    assert not P_u.has(T1) and not P_u.has(v_ratio_sym)
    floor = optimal.problem2().P_u_floor
    return SmallT1Limit(
        E0=tidy(E0),
        E0_coeffs=(a, b, c),
        Tmin_peak=tidy(-b / (2 * a)),
        Tmin_lower=tuple(tidy(placed(x).subs(T1, 0)) for x in bd.Tmin_lower),
        Tmin_upper=tuple(tidy(placed(x).subs(T1, 0)) for x in bd.Tmin_upper),
        P_u=P_u,
        P_u_minus_floor_at_E0=sp.cancel(P_u.subs(L, E0) - floor),
    )


def small_T1_L_range(c: Constants, u_ratio: float) -> tuple[float, float]:
    """``[min, max]`` of ``E0(Tmin)`` over the limiting ``Tmin`` interval.

    The lengths ``L`` for which the optimum of ``P_u`` over the placement approaches the
    friction floor ``f_fw/T`` as ``T1 -> 0`` (for any ``v_ratio``): at ``L = E0(Tmin)``
    the limit gait meets ``E(T) = L`` with ``P_u`` equal to the floor. Outside this range
    the small-``T1`` end cannot meet ``E(T) = L``. Exact rational evaluation of the closed
    form (floats are taken at their exact binary value).
    """
    lim = small_T1_limit()
    vals = {
        T: c.T,
        f_bw: c.f_bw,
        f_fw: c.f_fw,
        f_u: c.f_u,
        u_ratio_sym: u_ratio,
    }
    vals = {k: sp.Rational(Fraction(v)) for k, v in vals.items()}
    lo = max(sp.sympify(x).subs(vals) for x in lim.Tmin_lower)
    hi = min(sp.sympify(x).subs(vals) for x in lim.Tmin_upper)
    if lo > hi:
        raise ValueError("the limiting Tmin interval is empty")
    E0 = sp.sympify(lim.E0).subs(vals)
    peak = sp.sympify(lim.Tmin_peak).subs(vals)
    cands = [E0.subs(Tmin, x) for x in (lo, hi)]
    top = E0.subs(Tmin, peak) if lo <= peak <= hi else max(cands)
    return float(min(cands)), float(top)
