"""The rounding-error model of the generated numeric code, and its scalar (coarse) tier.

:func:`error_model` bounds the rounding error of an expression as
:func:`wormsym.export.catalog.compact` writes it, node by node (IEEE double, round to
nearest, each operation rounded once; the rules in full are in the docstring of
:func:`wormsym.export.numeric_package.python_source`). :func:`guard`,
:func:`ratio_to_value` and :func:`scalarise` turn such a bound into one scalar over all
entries of an array (``NAME_coarse``).
"""

from __future__ import annotations

from collections.abc import Callable

import sympy as sp

from wormsym.export.catalog import Formula, zero_lhs

#: unit roundoff of IEEE double precision (round to nearest)
_U = 2.0**-53
#: the generated error bounds are multiplied by this (covers second-order terms and the
#: rounding of the bound's own evaluation, both far below 1 % where a bound guarantees)
_SAFETY = 2


def _gamma(k: int) -> sp.Float:
    """``gamma_k = k u / (1 - k u)``: the classical bound of ``k`` rounding errors."""
    return sp.Float(k * _U / (1 - k * _U), 17)


def _dyadic(c: sp.Rational) -> bool:
    q = int(c.q)
    return q & (q - 1) == 0 and abs(int(c.p)) < 2**53


class _Err:
    """Static error model of one node of a generated expression (see :func:`error_model`).

    A *polynomial* node (``+, -, *`` and positive integer powers only) has the rigorous
    bound ``|fl(e) - e| <= gamma_k M`` (``M``: the node evaluated on absolute values,
    every subtraction an addition; ``k``: the most rounding errors any monomial of the
    node collects, counting one for the rounding of each input). Other nodes carry an
    absolute error bound ``err`` as an expression of computed values.
    """

    def __init__(self, M=None, k=0, deg=0, err=None):
        self.M, self.k, self.deg, self.err = M, k, deg, err

    @property
    def poly(self) -> bool:
        return self.M is not None

    def abs_err(self) -> sp.Expr:
        return _gamma(self.k) * self.M if self.poly else self.err


def error_model(e: sp.Expr) -> _Err:
    """The error model of an expression as :func:`~wormsym.export.catalog.compact` writes it.

    Rational nodes (products with negative powers) add the relative errors of their
    factors; sums of non-polynomial terms add absolute errors and one rounding per
    addition; ``Min``/``Max`` take the largest error of their arguments. ``deg`` is the
    largest total degree in the inputs of any product the evaluation forms (the
    overflow/underflow guard of :mod:`wormsym.numeric` is derived from it).
    """
    if isinstance(e, sp.Symbol):
        return _Err(M=sp.Symbol("A_" + e.name, nonnegative=True), k=1, deg=1)
    if isinstance(e, sp.Rational):
        return _Err(M=abs(e), k=0 if _dyadic(e) else 1, deg=0)
    if isinstance(e, sp.Min | sp.Max):
        parts = [error_model(a) for a in e.args]
        return _Err(err=sp.Max(*(p.abs_err() for p in parts)), deg=max(p.deg for p in parts))
    if isinstance(e, sp.Piecewise):
        # Piecewise((a, Eq(q, 0)), ..., (z, True)): the float test q == 0 can be wrong only
        # where |fl(q)| <= its error bound; there the bound is inf (the caller recomputes
        # exactly), elsewhere the branch taken is the exact one and its bound holds
        args, deg = [], 0
        for val, cond in e.args:
            m = error_model(val)
            deg = max(deg, m.deg)
            if cond is not sp.true:
                q = zero_lhs(cond)
                mq = error_model(q)
                deg = max(deg, mq.deg)
                args.append((sp.oo, sp.Abs(q) <= mq.abs_err()))
            args.append((m.abs_err(), cond))
        return _Err(err=sp.Piecewise(*args), deg=deg)
    if isinstance(e, sp.Pow) and e.exp.is_Integer and e.exp > 0:
        b, n = error_model(e.base), int(e.exp)
        if b.poly:
            return _Err(M=b.M**n, k=n * b.k + n, deg=n * b.deg)
        return _Err(err=(n * b.err / sp.Abs(e.base) + 2 * n * _U) * sp.Abs(e), deg=n * b.deg)
    if isinstance(e, sp.Add):
        parts = [error_model(a) for a in e.args]
        if all(p.poly for p in parts):
            k = max(p.k for p in parts) + len(parts) - 1
            return _Err(M=sp.Add(*(p.M for p in parts)), k=k, deg=max(p.deg for p in parts))
        err = sp.Add(*(p.abs_err() for p in parts))
        err += _gamma(len(parts) - 1) * sp.Add(*(sp.Abs(a) for a in e.args))
        return _Err(err=err, deg=max(p.deg for p in parts))
    if isinstance(e, sp.Mul):
        inverse = [isinstance(a, sp.Pow) and a.exp.is_Integer and a.exp < 0 for a in e.args]
        if not any(inverse):
            parts = [error_model(a) for a in e.args]
            if all(p.poly for p in parts):
                k = sum(p.k for p in parts) + len(parts) - 1
                return _Err(M=sp.Mul(*(p.M for p in parts)), k=k, deg=sum(p.deg for p in parts))
        rel, deg = sp.Integer(2 * len(e.args)) * _U, 0  # one rounding per * and /
        for a, inv in zip(e.args, inverse, strict=True):
            b, n = (error_model(a.base), -int(a.exp)) if inv else (error_model(a), 1)
            base = a.base if inv else a
            if b.poly and (base.is_Number or base.is_Symbol):  # M = |base|: gamma_k
                rel += n * b.k * _U + (2 * n * _U if inv else 0)
            else:
                rel += n * b.abs_err() / sp.Abs(base) + (2 * n * _U if inv else 0)
            deg += n * b.deg
        return _Err(err=rel * sp.Abs(e), deg=deg)
    raise NotImplementedError(f"no error model for {type(e).__name__}: {e}")


def value_and_bound(f: Formula) -> tuple[sp.Expr, sp.Expr, int]:
    """``(value, absolute error bound, degree)`` of a formula's generated code."""
    e = f.code
    m = error_model(e)
    return e, _SAFETY * m.abs_err(), max(m.deg, 1)


#: the largest binary exponent, over all inputs, of any value the error-bounded evaluation
#: forms; with ``|x|`` in ``[2**-E, 2**E]`` (or 0) and ``E * degree <= EXP_BUDGET`` no
#: product overflows or underflows, so the bounds hold
EXP_BUDGET = 900


#: a guard's scalar bound ``B`` is enlarged by this before ``min |q| > B`` is tested: it
#: covers ``B``'s own rounding (a positive expression of fewer than ``2**20`` operations)
SLACK = 1 + sp.Rational(1, 2**30)


def guard(pw: sp.Piecewise, full: Callable[[sp.Expr], sp.Expr]) -> tuple | None:
    """``(q, B, E)`` of a guard's error bound, or ``None`` for any other ``Piecewise``.

    The bound (:func:`error_model`) is ``Piecewise((oo, |q| <= B), (.., Eq(q, 0)), (E,
    True))``. Where ``|fl(q)| > B`` (``B`` bounds ``|fl(q) - q|``) neither ``q`` nor ``fl(q)`` is 0:
    the float test takes the main branch, which is the exact one, and the bound is ``E``.
    So ``min |fl(q)| > max B`` over the entries puts every entry there. ``full`` puts the
    common subexpressions back, to check that each middle condition tests this ``q``.
    """
    args = pw.args
    if len(args) < 2 or args[-1].cond is not sp.true or args[0].expr is not sp.oo:
        return None
    first = args[0].cond
    if not (isinstance(first, sp.LessThan) and isinstance(first.lhs, sp.Abs)):
        return None
    q, B = first.lhs.args[0], first.rhs
    fq = sp.expand(full(q))
    for _, cond in args[1:-1]:
        c = full(cond)
        if not isinstance(c, sp.Equality) or sp.expand(c.lhs - c.rhs - fq) != 0:
            if not isinstance(c, sp.Equality) or sp.expand(c.lhs - c.rhs + fq) != 0:
                return None
    return q, B, args[-1].expr


def ratio_to_value(q: sp.Expr, value: sp.Expr) -> sp.Rational | None:
    """The rational ``c`` with ``value = c q`` identically, or ``None``.

    SymPy writes ``Abs(c q)`` as ``|c| Abs(q)``, so the ``|value|`` of a quotient's
    relative bound often reaches the code as ``Abs(q)``; ``NAME_coarse`` writes it as
    ``|value| / |c|`` to keep the bound's factor ``|value|`` (its ratio ``R`` then needs no
    least ``|value|``). ``c`` is found at two rational points and proved by expanding
    ``value - c q`` to 0, so ``|q| = |value| / |c|`` exactly; the computed ``|value|``
    stands for it as the computed ``|e|`` stands for ``|e|`` everywhere in the model
    (second order, in ``_SAFETY``).
    """
    if value.has(sp.Min, sp.Max, sp.Piecewise) or q.has(sp.Min, sp.Max, sp.Piecewise):
        return None
    if not q.free_symbols <= value.free_symbols:
        return None
    free = sorted(value.free_symbols, key=str)
    points = [
        {x: sp.Integer(7 + 3 * i + k) / (2 * i + 5 + 3 * k) for i, x in enumerate(free)}
        for k in (0, 1)
    ]
    v = [value.xreplace(p) for p in points]
    r = [q.xreplace(p) for p in points]
    if not all(x.is_Rational and x != 0 for x in (*v, *r)):
        return None
    c = v[0] / r[0]
    if c != v[1] / r[1] or sp.expand(sp.fraction(sp.together(value - c * q))[0]) != 0:
        return None
    return c


class NoScalarError(Exception):
    """The bound has a form :func:`scalarise` does not bound monotonically."""


def scalarise(e: sp.Expr, up: bool, span: Callable[[sp.Expr], tuple]) -> sp.Expr:
    """A bound of ``e`` over all entries: the largest (``up``) or the least value.

    ``e`` is an error bound as :func:`error_model` writes it, with the coarse tier's
    scalars ``A_x`` (upper bounds of ``|x|``) and ``Abs(q)`` of computed arrays ``q``.
    Every such bound is built from non-negative numbers, ``A_x``, ``Abs(q)``, ``+``,
    ``*``, integer powers, ``Max`` and ``Min``, so it is monotone in each ``A_x`` and
    ``Abs(q)``: increasing where the node sits under an even number of negative powers,
    decreasing under an odd number. An upper bound over the entries therefore puts
    ``max |q|`` where the polarity is up and ``min |q|`` where it is down (``span(q)``:
    the two scalars' symbols). An ``A_x`` in a down position, a negative number, a raw
    input or anything else (a ``Piecewise``) raises ``NoScalarError``.
    """
    if e.is_Number:
        if e.is_negative or not e.is_finite:
            raise NoScalarError(e)
        return e
    if isinstance(e, sp.Symbol):
        if up and e.name.startswith("A_"):
            return e
        raise NoScalarError(e)
    if isinstance(e, sp.Abs):
        lo, hi = span(e.args[0])
        return hi if up else lo
    if isinstance(e, sp.Add | sp.Mul | sp.Max | sp.Min):
        return e.func(*(scalarise(a, up, span) for a in e.args))
    if isinstance(e, sp.Pow) and e.exp.is_Integer:
        return scalarise(e.base, up if e.exp > 0 else not up, span) ** e.exp
    raise NoScalarError(e)
