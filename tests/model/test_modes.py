"""Model: modes, cases 7/8, closed forms -- against direct exact integration."""

import sympy as sp
from direct import mode_of, simulate, t
from hypothesis import given
from hypothesis import strategies as st

from wormsym.model import modes as model
from wormsym.model.symbols import F, f_bw, f_fw

R = sp.Rational
FW, BW = R(1, 4), R(1)
SPEED = {+1: R(3), -1: R(-3)}


def test_eight_modes_cover_all_sign_combinations():
    signs = {(m.sign_f, m.sign_x1, m.sign_x2) for m in model.modes().values()}
    assert len(signs) == 8


@given(st.integers(1, 8), st.sampled_from([R(2), R(5, 2), R(4)]))
def test_modes_by_direct_newton(case, Fval):
    """u', v' of each mode equal the accelerations of a direct integration."""
    m = model.modes()[case]
    w0 = (SPEED[m.sign_x1], SPEED[m.sign_x2])
    pcs = simulate([(0, R(1, 10), m.sign_f * Fval)], FW, BW, w0)
    p = pcs[0]
    assert mode_of(p) == case
    udot = sp.diff((p.w1 + p.w2) / 2, t)
    vdot = sp.diff((p.w2 - p.w1) / 2, t)
    Fs = sp.Symbol("F", positive=True)
    assert m.udot.subs({Fs: Fval, f_fw: FW, f_bw: BW}) == udot
    assert m.vdot.subs({Fs: Fval, f_fw: FW, f_bw: BW}) == vdot


def test_cases_7_8_impossible():
    imp = model.impossible_cases()
    assert {c.case for c in imp} == {7, 8}
    assert all(c.u_is_negative for c in imp)
    # and only those: every other case has a positive velocity
    for c, m in model.modes().items():
        if c not in (7, 8):
            assert m.sign_x1 > 0 or m.sign_x2 > 0


@given(st.integers(1, 6), st.sampled_from([R(2), R(3)]))
def test_closed_forms_constant_F(case, Fval):
    """d(t), v(t), u(t) for constant F equal a direct integration of x1, x2."""
    cf = model.closed_form(case)
    m = model.modes()[case]
    w0 = (SPEED[m.sign_x1], SPEED[m.sign_x2])
    p = simulate([(0, R(1, 10), m.sign_f * Fval)], FW, BW, w0, x0=(0, 7))[0]
    ti, vi, ui, di = sp.symbols(f"t{case} v{case} u{case} d{case}", real=True)
    Fs = sp.Symbol("F", positive=True)
    sub = {
        ti: 0,
        vi: (w0[1] - w0[0]) / 2,
        ui: (w0[1] + w0[0]) / 2,
        di: 7,
        Fs: Fval,
        f_fw: FW,
        f_bw: BW,
    }
    assert sp.expand(cf.d_const.subs(sub) - (p.x2 - p.x1)) == 0
    assert sp.expand(cf.v_const.subs(sub) - (p.w2 - p.w1) / 2) == 0
    assert sp.expand(cf.u_const.subs(sub) - (p.w2 + p.w1) / 2) == 0


def test_closed_forms_general_F():
    """With F(t) = 2 + t, the general closed form (integrals of F) matches direct."""
    case = 1
    cf = model.closed_form(case)
    Fexpr = 2 + t
    p = simulate([(0, R(1, 10), Fexpr)], FW, BW, (R(3), R(-3)), x0=(0, 7))[0]
    ti, vi, ui, di = sp.symbols(f"t{case} v{case} u{case} d{case}", real=True)
    sub = {ti: 0, vi: -3, ui: 0, di: 7, f_fw: FW, f_bw: BW}
    v = cf.v.subs(sub).replace(F, sp.Lambda(t, 2 + t)).doit()
    d = cf.d.subs(sub).replace(F, sp.Lambda(t, 2 + t)).doit()
    assert sp.expand(v - (p.w2 - p.w1) / 2) == 0
    assert sp.expand(d - (p.x2 - p.x1)) == 0


def test_friction_law():
    xd = sp.Symbol("xd", real=True)
    fr = model.friction(xd)
    assert fr.subs(xd, 1) == -f_fw
    assert fr.subs(xd, -1) == f_bw
    assert fr.subs(xd, 0) == sp.Symbol("f_0", real=True)
