"""wormsym.optimize.symbolic: the closed forms equal the numeric code."""

from __future__ import annotations

import math
from fractions import Fraction as Fr

import numpy as np
import pytest
import sympy as sp

from wormsym.model.symbols import L as L_
from wormsym.model.symbols import T as T_
from wormsym.model.symbols import f_bw as fb_
from wormsym.model.symbols import f_fw as ff_
from wormsym.model.symbols import f_u as fu_
from wormsym.optimize import bounds, symbolic
from wormsym.optimize.relay import relay as relay_gait


@pytest.mark.slow
def test_closed_forms_equal_the_numeric_code():
    cf = symbolic.relay_closed_form()
    rng = np.random.default_rng(1)
    for _ in range(20):
        T, ff = rng.uniform(1, 20), rng.uniform(0.05, 1)
        fb = ff * rng.uniform(1.1, 10)
        fu = fb * rng.uniform(1.05, 8)
        c, F = rng.uniform(ff * 1.01, fb), rng.uniform(ff * 1.01, fu)
        L = rng.uniform(0.1, 100)
        sub = {T_: T, fb_: fb, ff_: ff, fu_: fu, L_: L, symbolic.c: c, symbolic.F: F}
        g = relay_gait(T, fb, ff, F, c)
        for num, sym in ((g.E, cf.E), (g.X, cf.X), (g.S, cf.S), (g.p, cf.p), (g.q, cf.q)):
            assert math.isclose(num, float(sym.subs(sub)), rel_tol=1e-12)
        assert cf.P_u == ff_ / T_
        assert math.isclose(
            bounds.speed_bound(L, fb, ff, fu),
            float(symbolic.speed_bound().subs(sub)),
            rel_tol=1e-12,
        )
        assert math.isclose(
            bounds.max_excursion(T, fb, ff, fu),
            float(symbolic.max_excursion().subs(sub)),
            rel_tol=1e-12,
        )
    # the windows bound's two-window case, exactly at rational points
    sym = symbolic.speed_bound_windows()
    for T, fb, ff, fu in ((10, 1, Fr(1, 2), 5), (7, 3, 1, 4), (Fr(5, 2), 2, Fr(1, 10), 9)):
        want = sym.subs({T_: T, fb_: fb, ff_: ff, fu_: fu})
        num = bounds.speed_bound_windows(float(T), float(fb), float(ff), float(fu))
        one = bounds._one_window(float(T), (ff + fb) / 2, (fb - ff) / 2, float(ff), float(fu))
        assert math.isclose(num, max(float(want), one), rel_tol=1e-14)
    # the two-window case at a split s of the impulse (the windows bound with the excursion)
    at = symbolic.speed_bound_windows_share()
    for T, fb, ff, fu in ((10, 1, Fr(1, 2), 5), (7, 3, 1, 4)):
        for s in (Fr(0), Fr(1, 7), Fr(1, 3), Fr(1, 2)):
            want = at.subs({T_: T, fb_: fb, ff_: ff, fu_: fu, symbolic.share: s})
            num = bounds.two_window_case(float(T), float(fb), float(ff), float(fu), float(s))
            assert math.isclose(num, float(want), rel_tol=1e-14)
    # at c = f_bw, F = f_u the relay's V is T beta f_u / (4 alpha), the paper's V_max
    V = sp.factor((cf.X / T_).subs({symbolic.c: fb_, symbolic.F: fu_}))
    assert sp.simplify(V - T_ * (fb_ - ff_) * fu_ / (4 * (fb_ + ff_))) == 0


@pytest.mark.slow
def test_lobe_closed_form_is_the_numeric_lobe():
    """The SymPy derivation from the block equations equals wormsym.optimize.lobes.lobe."""
    import numpy as np
    import sympy as sp

    from wormsym.optimize import lobes

    cf = symbolic.lobe_closed_form()
    rng = np.random.default_rng(5)
    for _ in range(20):
        u0, s, tc = rng.uniform(0.5, 10), rng.uniform(0, 2), rng.uniform(0, 2)
        F, fb, ff = rng.uniform(2, 8), rng.uniform(0.5, 2), rng.uniform(0.01, 0.3)
        c = rng.uniform(ff, fb)
        sub = {symbolic.u0_: u0, symbolic.s_h: s, symbolic.tc_: tc, symbolic.F: F,
               symbolic.c: c, symbolic.f_fw: ff}  # fmt: skip
        lb = lobes.lobe(u0, s, tc, F, c, ff)
        for expr, val in ((cf.t1, lb.durations[0]), (cf.t3, lb.durations[2]),
                          (cf.u_out, lb.u_out), (cf.e, lb.e), (cf.area, lb.area_u)):  # fmt: skip
            assert float(sp.N(expr.subs(sub), 30)) == pytest.approx(val, rel=1e-12, abs=1e-12)
