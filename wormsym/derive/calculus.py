"""Small calculus steps the paper uses, done symbolically.

* :func:`tidy` puts a result in a readable normal form (``collect`` over the gait
  variables with factored coefficients; no blanket ``simplify``).
* :func:`integrate_piece` integrates a polynomial in ``t`` and ``fn(t)`` over a
  case, naming ``int fn dt`` by a symbol.
* :func:`integrate_against_derivative` computes ``int fn'(t) p(t) dt`` for a
  polynomial ``p`` in ``t`` and ``fn(t)`` by substitution (``int fn fn' = fn^2/2``)
  and integration by parts (``int t^k fn' = [t^k fn] - k int t^(k-1) fn``), as the
  paper does for ``W1, W2, W3``.
"""

from __future__ import annotations

import sympy as sp

from wormsym.model.symbols import JH, JI, T1, JGa, JGb, L, Tmin, t, u1, v1

_TIDY_VARS = (JH, JGa, JGb, JI, L, u1, v1, T1, Tmin)


def tidy(expr: sp.Expr) -> sp.Expr:
    """A readable normal form of a rational expression.

    The numerator is collected over the gait variables ``u1, v1, T1, Tmin, L`` and
    the integrals ``J_H, J_Ga, J_Gb, J_I``; each coefficient, divided by the common
    denominator, is factored (``cancel``/``collect``/``factor``, no ``simplify``).
    """
    expr = sp.cancel(sp.together(sp.sympify(expr)))
    num, den = sp.fraction(expr)
    if den.free_symbols & set(_TIDY_VARS):
        return sp.factor(expr)
    parts = sp.collect(sp.expand(num), list(_TIDY_VARS), evaluate=False)
    return sp.Add(*(mono * sp.factor(coeff / den) for mono, coeff in parts.items()))


def _poly_in(expr: sp.Expr, fn_t: sp.Expr) -> sp.Poly:
    return sp.Poly(sp.expand(expr), t, fn_t)


def integrate_piece(
    expr: sp.Expr,
    fn: sp.FunctionClass,
    a: sp.Expr,
    b: sp.Expr,
    integral_symbol: sp.Symbol,
) -> sp.Expr:
    """``int_a^b expr dt`` where ``expr`` is linear in ``fn(t)`` and polynomial in ``t``.

    ``int_a^b fn(t) dt`` is returned as ``integral_symbol``.
    """
    fn_t = fn(t)
    poly = _poly_in(expr, fn_t)
    out = sp.Integer(0)
    for (kt, kf), coeff in poly.terms():
        if kf == 0:
            out += coeff * sp.integrate(t**kt, (t, a, b))
        elif kf == 1 and kt == 0:
            out += coeff * integral_symbol
        else:
            raise ValueError(f"term t**{kt}*{fn_t}**{kf} not supported")
    return sp.expand(out)


def integrate_against_derivative(
    expr: sp.Expr,
    fn: sp.FunctionClass,
    a: sp.Expr,
    b: sp.Expr,
    fn_a: sp.Expr,
    fn_b: sp.Expr,
    integral_symbol: sp.Symbol,
) -> sp.Expr:
    """``int_a^b fn'(t) expr dt`` for ``expr`` polynomial in ``t`` and linear in ``fn(t)``.

    Parameters
    ----------
    expr : sympy.Expr
        The factor multiplying ``fn'(t) = F(t)`` (e.g. the velocity ``v``).
    fn : sympy.FunctionClass
        ``H``, ``G`` or ``I``.
    a, b : sympy.Expr
        Integration limits.
    fn_a, fn_b : sympy.Expr
        ``fn(a)`` and ``fn(b)``.
    integral_symbol : sympy.Symbol
        The name of ``int_a^b fn(t) dt`` in the result.
    """
    fn_t = fn(t)
    poly = _poly_in(expr, fn_t)
    out = sp.Integer(0)
    for (kt, kf), coeff in poly.terms():
        if kf == 1 and kt == 0:  # int fn fn' = [fn^2/2]
            out += coeff * (fn_b**2 - fn_a**2) / 2
        elif kf == 0 and kt == 0:  # int fn' = [fn]
            out += coeff * (fn_b - fn_a)
        elif kf == 0 and kt == 1:  # int t fn' = [t fn] - int fn
            out += coeff * (b * fn_b - a * fn_a - integral_symbol)
        else:
            raise ValueError(f"term t**{kt}*{fn_t}**{kf} not supported")
    return sp.expand(out)
