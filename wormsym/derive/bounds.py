"""STEP 4: conditions for the existence of an admissible force.

Paper: ``eqn_bound_final_u``, ``eqn_bound_final_v``, ``eqn_bound_final_Tmin``,
``eqn_bound_final_T1`` and ``eqn_bound_final_eta``.

Since ``F in [f_bw, f_u]``, each of ``H(t1+T1)``, ``G(t2+Tmin)``,
``G(t2+T2) - G(t2+Tmin)`` and ``I(t3+T3)`` must lie between ``f_bw`` and ``f_u``
times the length of its interval; conversely any value in that range is reached
by a constant force, so these bounds (with ``T3 > 0``) are necessary and
sufficient for admissible ``H, G, I`` to exist with the boundary values of
STEP 1. Each bound is linear in one gait variable; it is solved for it here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from itertools import product

import sympy as sp

from wormsym.derive import boundary, gait
from wormsym.derive.calculus import linear_root, tidy
from wormsym.derive.schedule import substitute
from wormsym.model.labels import GAIT_BOUNDS
from wormsym.model.params import check_point
from wormsym.model.symbols import CODE_NAME, T1, T2, T3, Tmin, f_bw, f_fw, f_u, u1, v1

_SYMBOL = {name: s for s, name in CODE_NAME.items()}


def _positive_params() -> dict[sp.Symbol, sp.Expr]:
    # f_bw = f_fw + b, f_u = f_bw + e with b, e > 0: decides signs of coefficients
    b, e = sp.symbols("b_pos e_pos", positive=True)
    return {f_u: f_fw + b + e, f_bw: f_fw + b}


def _sign(expr: sp.Expr) -> int:
    val = sp.cancel(sp.sympify(expr).subs(_positive_params()))
    if val.is_positive:
        return 1
    if val.is_negative:
        return -1
    raise ValueError(f"sign of {expr} not determined")


def solve_linear(margin: sp.Expr, var: sp.Symbol) -> tuple[str, sp.Expr]:
    """Solve ``margin >= 0`` (linear in ``var``) as ``('>=', r)`` or ``('<=', r)``."""
    coeff = sp.diff(margin, var)
    root = tidy(linear_root(margin, var))  # the root may be 0 or negative
    return (">=" if _sign(coeff) > 0 else "<=", root)


@dataclass(frozen=True)
class BoundsResult:
    """Derived existence conditions.

    Attributes
    ----------
    margins : dict
        ``name -> expression`` that must be ``>= 0`` (force bounds on H, G, I).
    v1_lower, v1_upper : tuple
        Lower and upper bounds on ``v1`` (from H and I): ``max(lower) <= v1 <= min(upper)``.
    Tmin_lower, Tmin_upper : tuple
        Bounds on ``Tmin`` (from G); ``eqn_bound_final_Tmin``.
    u1_lower, u1_upper : tuple
        Bounds on ``u1`` for which the ``Tmin`` interval is not empty
        (``eqn_bound_final_u``); redundant ones removed.
    T1_upper : tuple
        ``T3 > 0`` (``eqn_bound_final_T1``) and non-emptiness of the ``v1`` interval.
    """

    margins: dict[str, sp.Expr]
    v1_lower: tuple[sp.Expr, ...]
    v1_upper: tuple[sp.Expr, ...]
    Tmin_lower: tuple[sp.Expr, ...]
    Tmin_upper: tuple[sp.Expr, ...]
    u1_lower: tuple[sp.Expr, ...]
    u1_upper: tuple[sp.Expr, ...]
    T1_upper: tuple[sp.Expr, ...]


def _try_sign(expr: sp.Expr) -> int | None:
    try:
        return _sign(expr)
    except ValueError:
        return None


@cache
def derive() -> BoundsResult:
    """Solve the force bounds of STEP 4 for ``v1``, ``Tmin``, ``u1`` and ``T1``."""
    b = boundary.derive()
    dur = gait.durations()
    T2e, T3e = dur[T2], dur[T3]
    margins = {
        "H >= f_bw T1": b.H_end - f_bw * T1,
        "H <= f_u T1": f_u * T1 - b.H_end,
        "G(Tmin) >= f_bw Tmin": b.G_mid - f_bw * Tmin,
        "G(Tmin) <= f_u Tmin": f_u * Tmin - b.G_mid,
        "G(T2)-G(Tmin) >= f_bw (T2-Tmin)": b.G_end - b.G_mid - f_bw * (T2e - Tmin),
        "G(T2)-G(Tmin) <= f_u (T2-Tmin)": f_u * (T2e - Tmin) - (b.G_end - b.G_mid),
        "I >= f_bw T3": b.I_end - f_bw * T3e,
        "I <= f_u T3": f_u * T3e - b.I_end,
    }
    margins = {k: tidy(vv) for k, vv in margins.items()}
    v_lo, v_hi, tm_lo, tm_hi = [], [], [], []
    for name, m in margins.items():
        var = Tmin if name.startswith("G") else v1
        rel, root = solve_linear(m, var)
        if var is v1:
            (v_lo if rel == ">=" else v_hi).append(root)
        else:
            (tm_lo if rel == ">=" else tm_hi).append(root)
    # u1: each lower bound of Tmin below each upper bound
    u_lo, u_hi = [], []
    for lo, hi in product(tm_lo, tm_hi):
        gap = tidy(hi - lo)
        if not gap.has(u1):
            assert _sign(gap) >= 0  # holds by eta >= 1
            continue
        rel, root = solve_linear(gap, u1)
        (u_lo if rel == ">=" else u_hi).append(root)
    u_lo = [c for c in u_lo if not _is_implied_bound(c, u_lo, lower=True)]
    u_hi = [c for c in u_hi if not _is_implied_bound(c, u_hi, lower=False)]
    # T1: T3 > 0 and each lower bound of v1 below each upper bound
    t1_hi = [tidy(gait.derive().T1_max)]
    for lo, hi in product(v_lo, v_hi):
        gap = tidy(hi - lo)
        if not gap.has(T1):
            continue
        rel, root = solve_linear(gap, T1)
        if rel == ">=":  # a lower bound on T1: here it is T1 >= 0, implied by T1 > 0
            assert sp.cancel(root) == 0, root
        elif not _is_implied_bound(root, t1_hi, lower=False):
            t1_hi.append(root)
    # drop v1 upper bounds implied by others for T1 > 0 (I >= f_bw T3 gives v1 <= -u1)
    v_hi = [c for c in v_hi if not _is_implied_bound(c, v_hi, lower=False)]
    return BoundsResult(
        margins=margins,
        v1_lower=tuple(v_lo),
        v1_upper=tuple(v_hi),
        Tmin_lower=tuple(tm_lo),
        Tmin_upper=tuple(tm_hi),
        u1_lower=tuple(u_lo),
        u1_upper=tuple(u_hi),
        T1_upper=tuple(t1_hi),
    )


def _is_implied_bound(c: sp.Expr, group: list[sp.Expr], lower: bool) -> bool:
    """``c`` is dominated by another member of ``group`` for all positive parameters."""
    for o in group:
        if o is c or sp.cancel(o - c) == 0:
            continue
        sgn = _try_sign(o - c)
        if sgn == (1 if lower else -1):
            return True
    return False


Interval = tuple[sp.Rational, sp.Rational]


@cache
def bound_exprs() -> dict[str, sp.Expr]:
    """The bound formulas named in :data:`wormsym.model.labels.GAIT_BOUNDS` (``T1_hi``, ...).

    ``max`` of the lower and ``min`` of the upper bounds of each gait variable; the
    catalogue exports them under these names.
    """
    r = derive()
    return {
        "T1_hi": sp.Min(*r.T1_upper),
        "u1_lo": sp.Max(*r.u1_lower),
        "u1_hi": sp.Min(*r.u1_upper),
        "v1_lo": sp.Max(*r.v1_lower),
        "v1_hi": sp.Min(*r.v1_upper),
        "Tmin_lo": sp.Max(*r.Tmin_lower),
        "Tmin_hi": sp.Min(*r.Tmin_upper),
    }


def feasible_intervals(values: dict[sp.Symbol, sp.Expr]) -> dict[str, Interval]:
    """Numeric feasible intervals of ``T1``, ``u1``, ``v1``, ``Tmin`` at a parameter point.

    Parameters
    ----------
    values : dict
        Exact values of the primary symbols (``T, f_bw, f_fw, f_u`` at least; the
        interval of each gait variable is computed from the ones before it in the
        order ``T1 -> u1 -> v1 -> Tmin``, as far as they are given).

    Returns
    -------
    dict
        ``{"T1": (lo, hi), "u1": ..., "v1": ..., "Tmin": ...}`` (closed intervals
        except ``T1``, which is open), for the variables whose predecessors are given
        (the rows of :data:`wormsym.model.labels.GAIT_BOUNDS`).
    """
    ex = bound_exprs()
    out: dict[str, Interval] = {}
    for var, needs, lo_name, hi_name, _open in GAIT_BOUNDS:
        if any(_SYMBOL[k] not in values for k in needs if k != var):
            continue
        lo = sp.Integer(0) if lo_name is None else substitute(ex[lo_name], values)
        out[var] = (lo, substitute(ex[hi_name], values))
    return out


def check_feasible(
    values: dict[sp.Symbol, sp.Expr], bound: Callable[[str], sp.Expr] | None = None
) -> dict[str, Interval]:
    """Raise :class:`~wormsym.model.params.ParameterError` unless the point is feasible.

    The rules are :data:`wormsym.model.labels.CONSTANT_RULES` and then
    :data:`wormsym.model.labels.GAIT_BOUNDS` (the gait variables in the order ``T1, u1, v1,
    Tmin``), the same table as :mod:`wormsym.numeric`; the error names the violated
    bound (its paper label) and gives the feasible interval.

    Parameters
    ----------
    values : dict
        Exact values of all nine primary symbols.
    bound : callable, optional
        ``name -> exact value`` of the bound formulas at the point (e.g. compiled
        rational arithmetic, :mod:`wormsym.export.exact`); default: substitution into
        :func:`bound_exprs`.

    Returns
    -------
    dict
        The feasible intervals (see :func:`feasible_intervals`).
    """
    if bound is None:
        ex = bound_exprs()

        def bound(name: str) -> sp.Expr:
            return substitute(ex[name], values)

    named = {CODE_NAME[k]: v for k, v in values.items()}
    return check_point(named, bound, zero=sp.Integer(0))
