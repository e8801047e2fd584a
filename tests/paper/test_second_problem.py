"""The problem-2 placement in the limit T1 -> 0: the closed form, checked by simulation."""

from fractions import Fraction

import pytest
import sympy as sp

from wormsym.derive import optimal
from wormsym.design import simulate_design
from wormsym.paper.second_problem import (
    Constants,
    optimal_pair,
    place,
    small_T1_L_range,
    small_T1_limit,
)
from wormsym.simulate.result import summary

PAPER = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0)
FLOOR = 0.1 / 10


def test_small_T1_limit_closed_form():
    """E0 is concave in Tmin with its peak at the vertex of P_u (a second route: STEP 5),
    is free of v_ratio, and P_u at L = E0 equals the friction floor for every Tmin."""
    lim = small_T1_limit()
    assert sp.cancel(lim.Tmin_peak - optimal.derive().Tmin_vertex) == 0
    from wormsym.model.symbols import f_bw, f_u

    a = lim.E0_coeffs[0].subs(f_u, f_bw + sp.Symbol("e", positive=True))
    assert sp.cancel(a).is_negative
    assert lim.P_u_minus_floor_at_E0 == 0
    exact = Constants(10, 1, Fraction(1, 10), 5, 28)
    lo, hi = small_T1_L_range(exact, Fraction(1, 5))
    assert hi == pytest.approx(26325 / 968, rel=1e-15) and lo == pytest.approx(21.7729338843, 1e-10)


@pytest.mark.parametrize("T1r", [1e-2, 1e-4])
def test_small_T1_limit_by_simulation(T1r):
    """The simulated optimal gait at small T1 (H and I at either end of the attainable
    interval): its excursion tends to E0 and its P_u = W/(T X) to the floor f_fw/T."""
    c = Constants(**PAPER, L=28.0)
    pl = place(c, T1r, 0.0, 0.2, 0.5)
    E0 = 26325 / 968  # E0 at Tmin = 9/4 (its peak), from the closed form above
    T1v = float(pl["T1"])
    for L_far in (40.0, 1.0):  # beyond E_max, below E_min: the nearest end is used
        kw = dict(PAPER, L=L_far, T1=T1v, u1=float(pl["u1"]), v1=float(pl["v1"]), Tmin=2.25)
        _, r = simulate_design(kw, "optimal", unattainable="nearest")
        s = summary(r, PAPER["T"])
        assert s["period_error"] < 1e-12
        assert -1e-9 < s["E"] - E0 < 10 * T1v
        P_u = s["W"] / (PAPER["T"] * s["X"])
        assert -1e-12 < P_u - FLOOR < 0.02 * T1v


def test_floor_reached_only_inside_the_range():
    """Inside [E0_min, E0_max] the optimum of P_u sits at the small-T1 end on the floor;
    above it (L = 28) the optimum is at T1r ~ 0.39 with P_u = 0.011202 > floor."""
    lo, hi = small_T1_L_range(Constants(**PAPER, L=28.0), 0.2)
    inside = optimal_pair(Constants(**PAPER, L=hi - 0.01), 0.2, 0.5)
    assert inside.T1r < 1e-3 and inside.P_u == pytest.approx(FLOOR, rel=1e-9)
    outside = optimal_pair(Constants(**PAPER, L=28.0), 0.2, 0.5)
    assert 28.0 > hi and outside.T1r > 0.3
    assert outside.P_u == pytest.approx(0.011202, abs=5e-7)
