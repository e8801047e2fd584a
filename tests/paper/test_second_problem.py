"""The problem-2 placement in the limit T1 -> 0: the closed form, checked by simulation."""

from fractions import Fraction

import numpy as np
import pytest
import sympy as sp
from gaits import (
    R,
    _attainable_point,
)

from wormsym.derive import optimal
from wormsym.design import simulate_design
from wormsym.model.params import Constants, GaitParameters
from wormsym.model.symbols import f_bw, f_u
from wormsym.paper.second_problem import (
    P_u_grid,
    gait_args,
    optimal_pair,
    place,
    small_T1_L_range,
    small_T1_limit,
)
from wormsym.simulate import PiecewiseConstant, simulate
from wormsym.simulate.result import summary

PAPER = Constants(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=28.0)
FLOOR = 0.1 / 10


@pytest.mark.slow
def test_small_T1_limit_closed_form():
    """E0 is concave in Tmin with its peak at the vertex of P_u (a second route: STEP 5),
    is free of v_ratio, and P_u at L = E0 equals the friction floor for every Tmin."""
    lim = small_T1_limit()
    assert sp.cancel(lim.Tmin_peak - optimal.derive().Tmin_vertex) == 0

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
    pl = place(PAPER, T1r, 0.0, 0.2, 0.5)
    E0 = 26325 / 968  # E0 at Tmin = 9/4 (its peak), from the closed form above
    T1v = float(pl["T1"])
    for L_far in (40.0, 1.0):  # beyond E_max, below E_min: the nearest end is used
        c = PAPER.replace(L=L_far)
        kw = GaitParameters.from_constants(c, T1v, float(pl["u1"]), float(pl["v1"]), Tmin=2.25)
        _, r = simulate_design(kw, "optimal", unattainable="nearest")
        s = summary(r, PAPER.T)
        assert s["period_error"] < 1e-12
        assert -1e-9 < s["E"] - E0 < 10 * T1v
        P_u = s["W"] / (PAPER.T * s["X"])
        assert -1e-12 < P_u - FLOOR < 0.02 * T1v


@pytest.mark.slow
def test_floor_reached_only_inside_the_range():
    """Inside [E0_min, E0_max] the optimum of P_u sits at the small-T1 end on the floor;
    above it (L = 28) the optimum is at T1r ~ 0.39 with P_u = 0.011202 > floor."""
    lo, hi = small_T1_L_range(PAPER, 0.2)
    inside = optimal_pair(PAPER.replace(L=hi - 0.01), 0.2, 0.5)
    assert inside.T1r < 1e-3 and inside.P_u == pytest.approx(FLOOR, rel=1e-9)
    outside = optimal_pair(PAPER, 0.2, 0.5)
    assert 28.0 > hi and outside.T1r > 0.3
    assert outside.P_u == pytest.approx(0.011202, abs=5e-7)


def test_brute_force_P_u_minimum():
    """(c) P_u over a fine grid of feasible (T1r, Tminr): its minimum is where
    optimal_pair (the closed-form Tmin per T1, refined in T1) says."""
    c = Constants(10.0, 1.0, 0.1, 5.0, 26.0)
    opt = optimal_pair(c, 0.2, 0.5)
    n = 601
    T1r = np.linspace(0, 1, n) * 0.998 + 0.001  # T1 > 0: the interval is open
    Tminr = np.linspace(0, 1, n)
    g = P_u_grid(c, T1r[:, None], Tminr[None, :], 0.2, 0.5)
    P = np.where(g["attainable"], g["P_u"], np.inf)
    i, j = np.unravel_index(np.argmin(P), P.shape)
    assert P[i, j] >= opt.P_u - 1e-12  # nothing on the grid beats the optimum
    assert P[i, j] - opt.P_u < 1e-3 * opt.P_u
    # both put the minimum at the small-T1 end, where P_u tends to the friction floor
    # f_fw/T (the gait becomes an inchworm: u1 + v1 -> 0, no block slides backward);
    # the valley is flat (P_u - floor ~ 0.004 T1r^2), so locations agree to ~1e-2
    assert T1r[i] < 0.02 and opt.T1r < 0.02
    assert opt.P_u == pytest.approx(0.1 / 10, rel=1e-9)


def test_energy_floor_is_tight_and_respected():
    """An inchworm gait (F in (f_fw, f_bw]) reaches D/X = 2 f_fw; the paper's optimal
    gaits stay above it."""
    fr = (0.1, 1.0)
    # f = 0.8 (block 2 slides, block 1 sticks), then 0 until block 2 stops, mirrored
    # block 2: accelerates at 0.7 for 1 s (v = 0.7), decelerates at 0.1 for 7 s
    force = PiecewiseConstant((0, 1, 8, 9, 16), (0.8, 0.0, -0.8, 0.0), periodic=True)
    r = simulate(fr, force, (0, 0, 0, 0), periods=3)
    D, X = r.dissipation, r.com_distance
    assert D / X == pytest.approx(2 * 0.1, rel=1e-12)
    assert all(m["regime"] in ("0+", "00", "+0") for m in r.modes())
    floor = optimal.problem2().P_u_floor
    p = _attainable_point(R(1), R(1, 10), R(5), R(10), R(1, 2), R(1, 5), R(1, 2), R(1, 2), R(1, 2))
    assert p["P_u"] > floor.subs(p.vals)


def test_gait_args_are_the_parameter_table_order_in_floats():
    """The evaluators' positional order (T, f_bw, f_fw, f_u, L, T1, u1, v1, Tmin); exact
    constants are passed as floats, the gait variables as given."""
    exact = Constants(10, 1, Fraction(1, 10), 5, 28)
    a = gait_args(exact, 0.5, 2.0, -3.0, np.array([1.0, 2.0]))
    assert a[:5] == (10.0, 1.0, 0.1, 5.0, 28.0) and all(type(x) is float for x in a[:5])
    assert a[5:8] == (0.5, 2.0, -3.0) and a[8].tolist() == [1.0, 2.0]
    assert gait_args(exact, 0.5) == (10.0, 1.0, 0.1, 5.0, 28.0, 0.5, 0.0, 0.0, 0.0)
