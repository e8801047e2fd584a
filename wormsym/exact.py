"""Exact evaluation of the derived formulas at one parameter point.

Inputs are converted to exact rationals (a float is taken at its exact binary
value), so every result of ``wormsym evaluate`` is the exact value of the derived
formula, rounded only when printed. The derivations are run once per process
(cached); generated numeric evaluators are the fast path for sweeps.
"""

from __future__ import annotations

from fractions import Fraction

import sympy as sp

from . import boundary, bounds, excursion, gait, optimal, performance
from .params import GaitParameters
from .symbols import T1, T3, L, T, Tmin, f_bw, f_fw, f_u, u1, v1

#: CLI/API name -> primary symbol
SYMBOL_OF = {
    "T": T,
    "f_bw": f_bw,
    "f_fw": f_fw,
    "f_u": f_u,
    "L": L,
    "T1": T1,
    "u1": u1,
    "v1": v1,
    "Tmin": Tmin,
}


def to_rational(x: int | float | Fraction) -> sp.Rational:
    """An exact SymPy rational for an int, a Fraction or a (finite) float."""
    if isinstance(x, Fraction):
        return sp.Rational(x.numerator, x.denominator)
    if isinstance(x, int):
        return sp.Integer(x)
    n, d = float(x).as_integer_ratio()
    return sp.Rational(n, d)


def exact_values(p: GaitParameters) -> dict[sp.Symbol, sp.Rational]:
    """``{symbol: Rational}`` for every parameter of ``p``."""
    return {SYMBOL_OF[k]: to_rational(val) for k, val in p.as_dict().items()}


def formulas() -> dict[str, sp.Expr]:
    """Every quantity that ``wormsym evaluate`` reports, as a SymPy expression.

    Keys and meaning (paper normalisation, ``t1 = 0``):

    ``T2, T3`` (``eqn_T2``, ``eqn_T3``); ``c1, c2, c3`` and ``H_end, G_end, I_end,
    G_mid`` (``eqn_*_bound_final``, ``eqn_G_internal``); ``h``
    (``eqn_excursion_compute_final``); ``X, V`` (``eqn_V_final``); ``W1_const,
    W2_const, W3_const, W_const`` (STEP 2); ``tau1, tau2`` (STEP 3); ``W_T, P_u``
    (``eqn_work_final_L`` with the optimal G, ``eqn_P_U``); ``t_dmin = t2 + Tmin``
    and ``t_dmax = t5 + Tmin`` (times of minimum and maximum ``d``); ``E_min, E_max``
    (the excursion that admissible H and I reach with the optimal G); ``sigma_H,
    sigma_I, p_H, p_I`` (length and start of the ``f_u`` arcs of H and I that meet
    ``E(T) = L``); ``V_max`` (problem 2) and ``P_u_floor`` (the friction floor).
    """
    g, b, e = gait.derive(), boundary.derive(), excursion.derive()
    pf, op = performance.derive(), optimal.derive()
    at, p2 = excursion.attainable(), optimal.problem2()
    dur = gait.durations()
    t2 = T1
    return {
        "T2": g.T2,
        "T3": g.T3,
        "c1": b.c1,
        "c2": b.c2,
        "c3": b.c3,
        "H_end": b.H_end,
        "G_end": b.G_end,
        "G_mid": b.G_mid,
        "I_end": b.I_end,
        "h": e.h,
        "X": pf.X,
        "V": pf.V,
        "W1_const": pf.W1_const,
        "W2_const": pf.W2_const,
        "W3_const": pf.W3_const,
        "W_const": pf.W_const,
        "tau1": op.tau1,
        "tau2": op.tau2,
        "W_T": op.W_T,
        "P_u": op.P_u,
        "t_dmin": t2 + Tmin,
        "t_dmax": t2 + Tmin + T / 2,
        "E_min": at.E_min,
        "E_max": at.E_max,
        "sigma_H": at.sigma_H,
        "sigma_I": at.sigma_I,
        "p_H": at.p_H,
        "p_I": at.p_I,
        "V_max": p2.V_max,
        "P_u_floor": p2.P_u_floor,
        "_T3": dur[T3],
    }


def evaluate(
    p: GaitParameters, check: bool = True, strict: bool = False
) -> dict[str, Fraction | bool]:
    """Evaluate every derived quantity exactly at ``p``.

    Parameters
    ----------
    p : GaitParameters
        The parameter point.
    check : bool, default True
        Check the existence conditions of STEP 4 first
        (:func:`wormsym.bounds.check_feasible`); an infeasible point raises
        :class:`~wormsym.params.ParameterError` naming the violated bound.
    strict : bool, default False
        Also raise if ``L`` is outside the attainable interval ``[E_min, E_max]``.

    Returns
    -------
    dict
        ``name -> Fraction`` for :func:`formulas`, plus ``Tmin_lo, Tmin_hi`` (the
        feasible ``Tmin`` interval), ``Tmin_opt`` (the vertex of ``P_u(Tmin)`` clipped
        to it), ``P_u_over_floor`` and ``L_attainable`` (a bool).
    """
    from .params import ParameterError

    vals = exact_values(p)
    iv = bounds.check_feasible(vals) if check else bounds.feasible_intervals(vals)
    out: dict[str, Fraction | bool] = {}
    for name, expr in formulas().items():
        if name.startswith("_"):
            continue
        out[name] = _fraction(sp.sympify(expr).subs(vals))
    if "Tmin" in iv:
        lo, hi = iv["Tmin"]
        vertex = optimal.derive().Tmin_vertex.subs(vals)
        out["Tmin_lo"], out["Tmin_hi"] = _fraction(lo), _fraction(hi)
        out["Tmin_opt"] = _fraction(sp.Min(sp.Max(vertex, lo), hi))
    out["P_u_over_floor"] = out["P_u"] / out["P_u_floor"]  # type: ignore[operator]
    E_lo, E_hi, Lv = out["E_min"], out["E_max"], vals[L]
    out["L_attainable"] = bool(E_lo <= Lv <= E_hi)  # type: ignore[operator]
    if strict and not out["L_attainable"]:
        raise ParameterError(
            f"E(T) = L cannot be met (eqn_excursion_compute_final_L): L = {float(Lv):.12g}, "
            f"attainable interval [{float(E_lo):.12g}, {float(E_hi):.12g}] for these "
            "(T1, u1, v1, Tmin) with the optimal G"
        )
    return out


def _fraction(x: sp.Expr) -> Fraction:
    x = sp.nsimplify(x) if not isinstance(x, sp.Rational) else x
    if not isinstance(x, sp.Rational):
        raise ValueError(f"not a rational number: {x}")
    return Fraction(int(x.p), int(x.q))
