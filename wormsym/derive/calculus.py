"""Small calculus steps the paper uses, done symbolically.

* :func:`tidy` puts a result in a readable normal form (``collect`` over the gait
  variables with factored coefficients; no blanket ``simplify``).
* :func:`cancel` is ``sympy.cancel`` (the same expression) computed by polynomial
  arithmetic on the expression tree, and :func:`fraction_polys` gives the reduced
  numerator and denominator as polynomials: seconds faster on the large closed forms.
* :func:`integrate_piece` integrates a polynomial in ``t`` and ``fn(t)`` over a
  case, naming ``int fn dt`` by a symbol.
* :func:`integrate_against_derivative` computes ``int fn'(t) p(t) dt`` for a
  polynomial ``p`` in ``t`` and ``fn(t)`` by substitution (``int fn fn' = fn^2/2``)
  and integration by parts (``int t^k fn' = [t^k fn] - k int t^(k-1) fn``), as the
  paper does for ``W1, W2, W3``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from functools import cache

import sympy as sp
from sympy.polys.domains import QQ
from sympy.polys.polyutils import _sort_gens
from sympy.polys.rings import PolyElement, PolyRing

from wormsym.model.symbols import JH, JI, T1, JGa, JGb, L, Tmin, t, u1, v1

_TIDY_VARS = (JH, JGa, JGb, JI, L, u1, v1, T1, Tmin)


class _NotRationalError(Exception):
    """A node that is not a rational function of symbols (a function, a root, a float)."""


def _pair(
    e: sp.Basic, R: PolyRing, memo: dict, env: Mapping[sp.Symbol, sp.Expr]
) -> tuple[PolyElement, PolyElement]:
    """``(numerator, denominator)`` of ``e`` in ``R``, not reduced (one gcd per sum).

    A symbol of ``env`` stands for its value there (itself evaluated with ``env``).
    """
    got = memo.get(e)
    if got is not None:
        return got
    if e.is_Symbol and e in env:
        out = _pair(sp.sympify(env[e]), R, memo, env)
    elif e.is_Symbol:
        out = (R.gens[R.symbols.index(e)] if e in R.symbols else R(e), R.one)
    elif e.is_Rational:
        out = (R.ground_new(R.domain.from_sympy(e)), R.one)
    elif e.is_Add:
        by_den: dict[PolyElement, PolyElement] = {}  # the terms over each denominator
        for a in e.args:
            an, ad = _pair(a, R, memo, env)
            by_den[ad] = by_den[ad] + an if ad in by_den else an
        n, d = R.zero, R.one
        for ad, an in by_den.items():
            if ad == 1:
                n = n + an * d
            elif d == 1:
                n, d = n * ad + an, ad
            else:  # over the least common multiple of the denominators
                g = d.gcd(ad)
                adq, dq = ad.exquo(g), d.exquo(g)
                n, d = n * adq + an * dq, d * adq
        out = (n, d)
    elif e.is_Mul:
        n, d = R.one, R.one
        for a in e.args:
            an, ad = _pair(a, R, memo, env)
            n, d = n * an, d * ad
        out = (n, d)
    elif e.is_Pow and e.exp.is_Integer:
        bn, bd = _pair(e.base, R, memo, env)
        k = int(e.exp)
        if k < 0 and not bn:
            raise _NotRationalError(e)  # 1/0
        out = (bn**k, bd**k) if k >= 0 else (bd**-k, bn**-k)
    else:
        raise _NotRationalError(e)
    memo[e] = out
    return out


def ring_of(exprs: Iterable[sp.Expr]) -> PolyRing | None:
    """The polynomial ring over ``QQ`` in the symbols of ``exprs``, in ``sympy.cancel``'s order.

    ``None`` if there is no symbol, a free symbol is not a plain symbol, or two
    symbols share a name.
    """
    syms: set = set()
    for e in exprs:
        syms |= sp.sympify(e).free_symbols
    if not syms or not all(isinstance(s, sp.Symbol) for s in syms):
        return None
    if len({s.name for s in syms}) < len(syms):
        return None  # two symbols of one name: the order (and so the signs) would be a tie
    return PolyRing(_sort_gens(list(syms)), QQ)


def fraction_polys(
    expr: sp.Expr,
    env: Mapping[sp.Symbol, sp.Expr] | None = None,
    ring: PolyRing | None = None,
) -> tuple[PolyElement, PolyElement] | None:
    """The reduced ``(numerator, denominator)`` of a rational expression, as polynomials.

    Polynomials over ``QQ`` in the expression's symbols (or in ``ring``), ordered as
    ``sympy.cancel`` orders them, normalised as it normalises them
    (``PolyElement.cancel``: coprime, the denominator's leading coefficient positive), so
    that ``p.as_expr() / q.as_expr()`` is ``sympy.cancel(expr)``. The expression tree is
    evaluated bottom-up in polynomial arithmetic (each shared sub-expression once), where
    ``sympy.cancel`` first expands the whole tree into one numerator and denominator.

    Parameters
    ----------
    expr : sympy.Expr
        The expression.
    env : Mapping, optional
        ``{symbol: value}`` substituted during the evaluation, sequentially as
        ``expr.subs(env)`` does (a value may hold a later key, not an earlier one).
    ring : PolyRing, optional
        A ring from :func:`ring_of` holding every symbol met (the default: the symbols
        of ``expr`` and of ``env``'s values).

    Returns
    -------
    tuple of PolyElement or None
        ``None`` when ``expr`` is not a rational function of symbols with rational
        coefficients (a function, a radical, a float), or has no symbol.
    """
    e = sp.sympify(expr)
    env = env or {}
    R = ring or ring_of([e, *env.values()])
    if R is None:
        return None
    try:
        n, d = _pair(e, R, {}, env)
    except (_NotRationalError, ValueError):  # ValueError: a symbol not in the ring
        return None
    if not d:
        return None
    return n.cancel(d)


def linear_coefficients(p: PolyElement, x: sp.Symbol) -> tuple[PolyElement, PolyElement]:
    """``(c1, c0)`` with ``p = c1 x + c0``, polynomials free of ``x``.

    Raises
    ------
    ValueError
        If ``p`` is not of degree 1 in ``x``.
    """
    R = p.ring
    if x not in R.symbols or p.degree(R.symbols.index(x)) != 1:
        raise ValueError(f"not linear in {x}: {p.as_expr()}")
    gx = R(x)
    return p.coeff_wrt(gx, 1), p.coeff_wrt(gx, 0)


def cancel(expr: sp.Expr, env: Mapping[sp.Symbol, sp.Expr] | None = None) -> sp.Expr:
    """``sympy.cancel(expr.subs(env))``, the same expression, by :func:`fraction_polys`.

    Falls back to ``sympy.cancel`` where :func:`fraction_polys` does not apply.
    """
    pq = fraction_polys(expr, env)
    if pq is None:
        return sp.cancel(sp.sympify(expr).subs(env) if env else expr)
    p, q = pq
    return p.as_expr() / q.as_expr()


@cache
def _factor(expr: sp.Expr) -> sp.Expr:
    return sp.factor(expr)  # pure: a coefficient met again is factored once


@cache
def tidy(expr: sp.Expr) -> sp.Expr:
    """A readable normal form of a rational expression.

    The numerator is collected over the gait variables ``u1, v1, T1, Tmin, L`` and
    the integrals ``J_H, J_Ga, J_Gb, J_I``; each coefficient, divided by the common
    denominator, is factored (``cancel``/``collect``/``factor``, no ``simplify``).
    Pure, and memoised (the same expression is met again across the derivations).
    """
    given = sp.sympify(expr)
    pq = fraction_polys(given)
    num, den = sp.fraction(sp.cancel(given)) if pq is None else (p.as_expr() for p in pq)
    if den.free_symbols & set(_TIDY_VARS):
        # the factorisation is unique, so factor the expression as given: a product of
        # factored pieces (``lambda_L (T1 - sigma_H)``) is factored piece by piece, not
        # re-factored from its expansion (seconds for p_H and p_I)
        return sp.factor(given)
    num = sp.expand(num) if pq is None else num  # a polynomial's as_expr is expanded
    parts = sp.collect(num, list(_TIDY_VARS), evaluate=False)
    return sp.Add(*(mono * _factor(coeff / den) for mono, coeff in parts.items()))


def linear_root(expr: sp.Expr, x: sp.Symbol) -> sp.Expr:
    """The root of ``expr = 0``, a rational expression whose numerator is linear in ``x``.

    ``-c0 / c1`` from the coefficients of the reduced numerator (:func:`fraction_polys`;
    what ``sp.solve`` returns, without its simplification of the whole expression).

    Raises
    ------
    ValueError
        If the numerator is not of degree 1 in ``x``, or the denominator has ``x`` (the
        root might make it vanish).
    """
    pq = fraction_polys(expr)
    if pq is not None:
        p, q = pq
        if x in q.ring.symbols and q.degree(q.ring.symbols.index(x)) > 0:
            raise ValueError(f"the denominator has {x}: {q.as_expr()}")
        c1, c0 = linear_coefficients(p, x)
        return -c0.as_expr() / c1.as_expr()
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
