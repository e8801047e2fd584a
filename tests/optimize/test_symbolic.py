"""wormsym.optimize.symbolic: the closed forms equal the numeric code."""

from __future__ import annotations

import math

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
    # at c = f_bw, F = f_u the relay's V is T beta f_u / (4 alpha), the paper's V_max
    V = sp.factor((cf.X / T_).subs({symbolic.c: fb_, symbolic.F: fu_}))
    assert sp.simplify(V - T_ * (fb_ - ff_) * fu_ / (4 * (fb_ + ff_))) == 0
