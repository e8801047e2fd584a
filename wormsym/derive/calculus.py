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
    given = sp.sympify(expr)
    expr = sp.cancel(given)
    num, den = sp.fraction(expr)
    if den.free_symbols & set(_TIDY_VARS):
        # the factorisation is unique, so factor the expression as given: a product of
        # factored pieces (``lambda_L (T1 - sigma_H)``) is factored piece by piece, not
        # re-factored from its expansion (seconds for p_H and p_I)
        return sp.factor(given)
    parts = sp.collect(sp.expand(num), list(_TIDY_VARS), evaluate=False)
    return sp.Add(*(mono * sp.factor(coeff / den) for mono, coeff in parts.items()))


def linear_root(expr: sp.Expr, x: sp.Symbol) -> sp.Expr:
    """The root of ``expr = 0``, a rational expression whose numerator is linear in ``x``.

    ``-c0 / c1`` from the numerator's coefficients (what ``sp.solve`` returns, without
    its simplification of the whole expression).

    Raises
    ------
    ValueError
        If the numerator is not of degree 1 in ``x``, or the denominator has ``x`` (the
        root might make it vanish).
    """
    num, den = sp.fraction(sp.together(sp.sympify(expr)))
    if den.has(x):
        raise ValueError(f"the denominator has {x}: {den}")
    poly = sp.Poly(sp.expand(num), x)
    if poly.degree() != 1:
        raise ValueError(f"not linear in {x}: {num}")
    c1, c0 = poly.all_coeffs()
    return -c0 / c1


def poly_integral(expr: sp.Expr, x: sp.Symbol, a: sp.Expr, b: sp.Expr) -> sp.Expr:
    """``int_a^b expr dx`` for ``expr`` polynomial in ``x``: the antiderivative's difference.

    The same value as ``sp.integrate(expr, (x, a, b))`` without its general machinery.
    """
    prim = sp.Poly(sp.expand(expr), x).integrate().as_expr()
    return prim.xreplace({x: sp.sympify(b)}) - prim.xreplace({x: sp.sympify(a)})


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
