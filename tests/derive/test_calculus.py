"""wormsym.derive.calculus: the calculus steps, against SymPy's integrals of known functions."""

import pytest
import sympy as sp

from wormsym.derive.calculus import integrate_against_derivative, integrate_piece, tidy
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
