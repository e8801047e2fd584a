"""wormsym.derive.calculus: the calculus steps, against SymPy's integrals of known functions."""

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym.derive.calculus import (
    cancel,
    fraction_polys,
    integrate_against_derivative,
    integrate_piece,
    linear_coefficients,
    linear_root,
    ring_of,
    tidy,
)
from wormsym.model.symbols import JH, T1, H, f_bw, f_fw, t, u1


def test_integrate_piece_names_the_integral():
    expr = 3 + 2 * t + 5 * H(t)
    got = integrate_piece(expr, H, 1, 2, JH)
    # with H(t) = t^2 the symbol stands for int_1^2 t^2 dt
    want = sp.integrate(expr.subs(H(t), t**2), (t, 1, 2))
    assert got.subs(JH, sp.integrate(t**2, (t, 1, 2))) == want
    with pytest.raises(ValueError, match="not supported"):
        integrate_piece(t * H(t), H, 0, 1, JH)


def test_integrate_against_derivative_by_parts():
    expr = 2 + 3 * t + 4 * H(t)
    got = integrate_against_derivative(expr, H, 1, 2, 1, 4, JH)
    # H(t) = t^2: H' = 2 t, H(1) = 1, H(2) = 4
    want = sp.integrate(2 * t * expr.subs(H(t), t**2), (t, 1, 2))
    assert got.subs(JH, sp.integrate(t**2, (t, 1, 2))) == want == 50
    with pytest.raises(ValueError, match="not supported"):
        integrate_against_derivative(t**2, H, 0, 1, 0, 1, JH)


def test_tidy_keeps_the_value_and_collects():
    e = (u1 * f_fw + u1 * f_bw) / 2 + T1 * (f_bw**2 - f_fw**2) / (f_bw - f_fw)
    out = tidy(e)
    assert sp.cancel(out - e) == 0
    assert out == u1 * (f_bw + f_fw) / 2 + T1 * (f_bw + f_fw)


_X, _Y, _Z = sp.symbols("x y z", real=True)
_ATOMS = st.sampled_from([_X, _Y, _Z, u1, T1, sp.Rational(3, 2), sp.Integer(-2), sp.Integer(1)])


def _combine(children):
    return st.one_of(
        st.tuples(children, children).map(lambda ab: ab[0] + ab[1]),
        st.tuples(children, children).map(lambda ab: ab[0] - 3 * ab[1]),
        st.tuples(children, children).map(lambda ab: ab[0] * ab[1]),
        st.tuples(children, st.integers(-2, 2)).map(lambda ab: ab[0] ** ab[1]),
        st.tuples(children, children).map(lambda ab: ab[0] / (ab[1] ** 2 + 1)),
    )


_RATIONAL = st.recursive(_ATOMS, _combine, max_leaves=12)


@settings(max_examples=150, deadline=None)
@given(_RATIONAL)
def test_cancel_is_sympys_cancel(e):
    # the same expression as sympy.cancel (its normal form is the reference), or None
    # with a 1/0 inside, where sympy has zoo or nan
    if e.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        return
    assert sp.srepr(cancel(e)) == sp.srepr(sp.cancel(e))


def test_cancel_shared_tree_and_normalisation():
    a = (_X + 1) / (2 * _Y - 2)
    e = a**2 * (2 * _Y - 2) - (_X**2 + 2 * _X + 1) / (2 * _Y - 2) + _Z / 3
    want = sp.cancel(e)
    assert cancel(e) == want == _Z / 3
    # the denominator's sign and the content as sympy.cancel puts them
    e = (1 - _X) / (2 - 2 * _Y) + _X / 4
    assert sp.srepr(cancel(e)) == sp.srepr(sp.cancel(e))


def test_fraction_polys_is_reduced_and_declines_what_is_not_rational():
    p, q = fraction_polys((_X**2 - 1) / (3 * _X - 3))
    assert (p.as_expr(), q.as_expr()) == (_X + 1, 3)
    for e in (sp.sqrt(_X) + 1, sp.Float(0.5) * _X, H(t) + t, _X / (_Y - _Y), sp.Integer(3)):
        assert fraction_polys(e) is None
    assert cancel(sp.sqrt(_X) / sp.sqrt(_X) + _X) == _X + 1  # the fallback
    twin = sp.Symbol("x", positive=True)  # another symbol named x: no ring order for it
    assert fraction_polys(_X - twin) is None
    assert cancel((_X - twin) / (twin - _X)) == -1


def test_fraction_polys_substitutes_sequentially():
    # as expr.subs(env): a value may hold a later key (x -> y + 1, then y -> z**2)
    env = {_X: _Y + 1, _Y: _Z**2}
    e = _X**2 / (_Y + 1)
    p, q = fraction_polys(e, env, ring_of([e, _Z]))
    assert sp.cancel(p.as_expr() / q.as_expr() - e.subs(env)) == 0
    assert cancel(e, env) == sp.cancel(e.subs(env))


def test_linear_root_and_coefficients():
    e = (3 * _X * _Y + _Y - 2) / (_Y**2 + 1) + _X / _Y
    r = linear_root(e, _X)
    assert sp.cancel(e.subs(_X, r)) == 0
    p, _ = fraction_polys(e)
    c1, c0 = linear_coefficients(p, _X)
    assert sp.cancel(c1.as_expr() * _X + c0.as_expr() - p.as_expr()) == 0
    assert not c1.as_expr().has(_X) and not c0.as_expr().has(_X)
    with pytest.raises(ValueError, match="not linear"):
        linear_root(_X**2 + _Y, _X)
    with pytest.raises(ValueError, match="not linear"):
        linear_root(_Y + 1, _X)
    with pytest.raises(ValueError, match="denominator has"):
        linear_root(_Y / (_X + 1) + 1, _X)
