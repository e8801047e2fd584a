"""Exact evaluation of the derived formulas at one parameter point.

Inputs are converted to exact rationals (a float is taken at its exact binary
value), so every result of ``wormsym evaluate`` is the exact value of the derived
formula, rounded only when printed. The derivations are run once per process
(cached); generated numeric evaluators are the fast path for sweeps.
"""

from __future__ import annotations

from fractions import Fraction

import sympy as sp

from . import bounds, gait
from .catalog import catalog
from .params import GaitParameters
from .symbols import CODE_NAME, T3, L

#: CLI/API name -> primary symbol
SYMBOL_OF = {name: s for s, name in CODE_NAME.items()}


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

    The catalogue :func:`wormsym.catalog.catalog` (names, paper labels, meanings),
    plus ``_T3`` (private: ``T3`` with the derived durations inserted).
    """
    out = {f.name: f.expr for f in catalog()}
    out["_T3"] = gait.durations()[T3]
    return out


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
        ``name -> Fraction`` for every formula of the catalogue, and ``L_attainable``
        (a bool: ``E_min <= L <= E_max``).
    """
    from .labels import unattainable_message
    from .params import ParameterError

    vals = exact_values(p)
    if check:
        bounds.check_feasible(vals)
    out: dict[str, Fraction | bool] = {}
    for name, expr in formulas().items():
        if name.startswith("_"):
            continue
        out[name] = _fraction(sp.sympify(expr).subs(vals))
    E_lo, E_hi, Lv = out["E_min"], out["E_max"], vals[L]
    out["L_attainable"] = bool(E_lo <= Lv <= E_hi)  # type: ignore[operator]
    if strict and not out["L_attainable"]:
        raise ParameterError(unattainable_message(float(Lv), float(E_lo), float(E_hi)))
    return out


def _fraction(x: sp.Expr) -> Fraction:
    """An exact Fraction; every formula is rational in rational inputs."""
    x = sp.sympify(x)
    if not isinstance(x, sp.Rational):
        raise ValueError(f"not a rational number: {x}")
    return Fraction(int(x.p), int(x.q))
