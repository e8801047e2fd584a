"""wormsym.optimize.pontryagin: the derived conditions, exactly and against the simulator."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym.model.symbols import f_bw, f_fw, f_u
from wormsym.optimize import lobes, symbolic
from wormsym.optimize import pontryagin as pm
from wormsym.simulate import PiecewiseConstant, simulate

p0, p1, p2, p3, P = pm.p0, pm.p1, pm.p2, pm.p3, pm.P


def test_switching_functions_and_rates_by_hand():
    """Both sliding: sigma = p2 - p1, p1' = -(p0/2 - p3), p2' = -(p0/2 + p3)."""
    rates = pm.switching_rates()
    for r in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
        assert rates[r] == (p2 - p1, -2 * p3)
    assert rates[(0, 1)] == (p2, -p3 - p0 / 2)  # block 1 stuck: f moves block 2 only
    assert rates[(1, 0)] == (-p1, p0 / 2 - p3)
    assert rates[(0, 0)] == (0, 0)
    m = pm.mode_conditions((1, 1))
    assert m.costate == {p1: -p0 / 2 + p3, p2: -p0 / 2 - p3, p3: 0}
    assert m.dynamics == {pm.w1: -pm.f - f_fw, pm.w2: pm.f - f_fw, pm.d: pm.w2 - pm.w1}
    back = pm.mode_conditions((-1, 1))
    assert back.dynamics[pm.w1] == -pm.f + f_bw  # backward sliding: friction f_bw forward


def test_energy_switching_function():
    """Dinkelbach's form: sigma = p2 - p1 - p0 v; in mode (+1, +1) its rate is still -2 p3."""
    sigma, rate = pm.switching_rates("energy")[(1, 1)]
    assert sp.expand(sigma - (p2 - p1 - p0 * (pm.w2 - pm.w1) / 2)) == 0
    assert rate == -2 * p3
    with pytest.raises(ValueError):
        pm.mode_conditions((1, 1), "time")


def test_singular_arcs_edges_and_the_boundary():
    sing = pm.singular_conditions()
    assert sing[(1, 1)] == sp.Eq(p3, 0) and sing[(0, 1)] == sp.Eq(p3, -p0 / 2)
    assert sing[(0, 0)] is None
    assert pm.force_levels()["singular_p3"] == (sp.Rational(-1, 2), 0, sp.Rational(1, 2))
    assert pm.force_levels()["bang"] == (-f_u, f_u)
    assert pm.stop_jump(0) == 0 and pm.stop_jump(1) == 0
    ec = pm.edge_corner()
    assert ec["jump"] == 0 and ec["slope_stuck"] == p2 and ec["slope_sliding"] == p2 - p1
    assert ec["condition"].subs({p1: 3, p2: 1}) is sp.true
    assert ec["condition"].subs({p1: 1, p2: 3}) is sp.false
    ba = pm.boundary_arc()
    assert ba.order == 2 and ba.derivatives == (pm.w2 - pm.w1, 2 * pm.f)
    assert ba.control == 0 and ba.p3_rate == pm.nu
    arcs = pm.lobe_order()
    assert [a[1] for a in arcs] == ["(1, 1)", "event", "(0, 1)", "(1, 1)", "(1, 1)"]
    assert arcs[0][2] == (p2 - p1 >= 0) and arcs[0][3] == -2 * p3
    assert arcs[2][2] == ec["condition"] and arcs[2][3] == -p3 - sp.Rational(1, 2)
    assert arcs[4][2] == sp.Eq(pm.f, 0) and arcs[4][3] == pm.nu


@pytest.mark.slow
def test_lobe_jacobian_exact_and_against_the_numeric_lobe():
    J = pm.lobe_jacobian()
    assert sp.simplify(J[0, 0] - 1 / (symbolic.F + f_fw)) == 0  # t1 = u0 / (F + f_fw)
    assert J[0, 1] == 0 and J[0, 2] == 0
    assert sp.simplify(J[2, 2] + f_fw) == 0  # the coast: u' = -f_fw
    pt = {symbolic.u0_: sp.Rational(3), symbolic.s_h: sp.Rational(1, 2),
          symbolic.tc_: sp.Rational(1, 4), symbolic.F: 5, symbolic.c: 1,
          f_fw: sp.Rational(1, 10)}  # fmt: skip
    exact = J.subs(pt)
    assert all(x.is_Rational for x in exact)
    x0 = np.array([3.0, 0.5, 0.25, 5.0, 1.0])

    def out(x):
        lb = lobes.lobe(x[0], x[1], x[2], x[3], x[4], 0.1)
        return np.array([lb.durations[0], lb.durations[2], lb.u_out, lb.e, lb.area_u])

    h = 1e-6
    for j in range(5):
        e = np.zeros(5)
        e[j] = h
        fd = (out(x0 + e) - out(x0 - e)) / (2 * h)
        assert np.allclose(fd, np.array(exact[:, j], dtype=float).ravel(), rtol=1e-7, atol=1e-8)


def _J(ff, fb, br, vals, w0, cd):
    r = simulate(
        (ff, fb), PiecewiseConstant(tuple(br), tuple(vals), False), (0.0, 0.0, *w0),
        t_span=(br[0], br[-1]), route="double",
    )  # fmt: skip
    y = r.final_state
    return (y[0] + y[1]) / 2 + cd * (y[1] - y[0]), r


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_switching_integral_is_the_gradient_of_the_simulated_value(seed):
    """``int_k sigma dt`` (derived adjoint) equals central differences of the simulator.

    Random forces inside ``(-f_bw, f_bw)`` (no block leaves rest backward), random start
    velocities ``> 0`` and a terminal weight on ``d``: blocks stop, stick and restart.
    """
    rng = np.random.default_rng(seed)
    ff, fb, K = 0.1, 1.0, 5
    T = rng.uniform(2, 6)
    br = np.concatenate([[0.0], np.sort(rng.uniform(0, T, K - 1)), [T]])
    vals = rng.uniform(-0.9, 0.9, K)
    vals = np.where(np.abs(np.abs(vals) - ff) < 0.02, vals + 0.05, vals)  # off the threshold
    w0, cd = (rng.uniform(0, 1.5), rng.uniform(0, 1.5)), rng.uniform(-1, 1)
    _, r = _J(ff, fb, br, vals, w0, cd)
    grad = pm.switching_gradient(r, br, cd)
    h = 1e-6
    for k in range(K):
        e = np.zeros(K)
        e[k] = h
        fd = (_J(ff, fb, br, vals + e, w0, cd)[0] - _J(ff, fb, br, vals - e, w0, cd)[0]) / (2 * h)
        assert abs(grad[k] - fd) <= 1e-6 * max(1.0, abs(fd)), (k, grad[k], fd)


def test_switching_integral_exact_in_one_mode():
    """Both blocks forward all the time: ``sigma = 2 c_d (T - t)``, integrated by hand."""
    br = [0.0, 1.0, 2.0]
    _, r = _J(0.1, 1.0, br, [0.2, -0.3], (5.0, 5.0), 0.5)
    assert all(tuple(p.regime) == (1, 1) for p in r.pieces)
    g = pm.switching_gradient(r, br, 0.5)
    # int_0^1 (2 - t) dt = 3/2, int_1^2 (2 - t) dt = 1/2
    assert np.allclose(g, [1.5, 0.5], rtol=1e-12)


@pytest.mark.slow
def test_equal_lobe_sensitivity_is_the_checks_multiplier():
    """At ``E <= L``, ``L = 30`` the answer is two equal lobes: the closed-form ``dV/dL``
    (envelope theorem) equals the multiplier the first-order check fits numerically."""
    from wormsym.optimize import Constants, Problem, optimize

    c = Constants(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=30.0)
    r = optimize(Problem("speed", "at-most", c), fast=True, paper=False)
    assert "[0.5, 0.5]" in r.gait.source
    g = r.gait
    closed = pm.equal_lobe_multiplier(g.segments, g.state0, g.strokes, 10.0, 0.1)
    assert abs(closed - r.necessary.excursion_multiplier) <= 1e-5 * closed
    with pytest.raises(ValueError):
        pm.equal_lobe_multiplier(g.segments[1:], g.state0, g.strokes, 10.0, 0.1)
