"""wormsym.simulate.ivp: the ODE route (solve_ivp) against the exact route."""

import math
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp
from gaits import points
from hypothesis import given
from hypothesis import strategies as st
from pipeline import _run

from wormsym.model.crawler import Actuator, Block, Crawler, Link
from wormsym.model.params import ParameterError
from wormsym.model.symbols import T
from wormsym.simulate import PiecewiseConstant, Profile, simulate
from wormsym.simulate.chain import simulate_chain
from wormsym.simulate.crawler import report_keys, simulate_model
from wormsym.simulate.ivp import IvpOptions, simulate_linked_chain
from wormsym.simulate.result import summary

segments = st.lists(st.tuples(st.floats(0.05, 1.0), st.floats(-3.0, 3.0)), min_size=1, max_size=8)


@given(segments, st.floats(-2, 2), st.floats(-2, 2))
def test_exact_and_ivp_agree(segs, w1, w2):
    """Random piecewise-constant profiles (sticking included, friction band [-1, 0.5])."""
    breaks = np.concatenate([[0.0], np.cumsum([d for d, _ in segs])])
    force = PiecewiseConstant(tuple(breaks), tuple(v for _, v in segs))
    fr = (0.5, 1.0)
    r1 = simulate(fr, force, (0, 0, w1, w2), t_span=(0, breaks[-1]))
    r2 = simulate(
        fr, force, (0, 0, w1, w2), t_span=(0, breaks[-1]), route="ivp", rtol=1e-11, atol=1e-13
    )
    ts = np.linspace(0, breaks[-1], 37)
    a, b = r1.sample(ts), r2.sample(ts)
    for k in ("x1", "x2", "x1dot", "x2dot"):
        np.testing.assert_allclose(a[k], b[k], atol=1e-7)
    np.testing.assert_allclose(r1.actuator_work, r2.actuator_work, atol=1e-7)
    np.testing.assert_allclose(r1.dissipation, r2.dissipation, atol=1e-7)
    # energy: work in = dissipation + kinetic energy change (both routes)
    for r in (r1, r2):
        np.testing.assert_allclose(
            r.actuator_work, r.dissipation + r.kinetic_energy_change, atol=1e-7
        )


def test_ivp_handles_smooth_force():
    fr = (0.1, 1.0)
    prof = Profile(lambda t: 3 * math.sin(2 * math.pi * t / 4), period=4.0)
    r = simulate(fr, prof, (0, 0, 0, 0), t_span=(0, 8), route="ivp")
    np.testing.assert_allclose(r.actuator_work, r.dissipation + r.kinetic_energy_change, rtol=1e-8)
    assert r.com_distance > 0  # the asymmetric friction drives it forward


# -- the ODE route on every gait wormsym builds (issue 10, item 2) -------------------------

#: The README's example point (optimal design, L attainable).
README_POINT = dict(
    T=10, f_bw=1, f_fw="1/10", f_u=5, L=28, T1="10/33", u1="15/4", v1="-655/132", Tmin="459/220"
)
IVP_TOL = 1e-7


def _assert_routes_agree(r_exact, r_ivp, T):
    """X, V, E, work (signed and positive), dissipation and switch times within 1e-7."""
    a, b = summary(r_exact, T), summary(r_ivp, T)
    for k in (
        "X",
        "V",
        "E",
        "W",
        "actuator_work",
        "actuator_work_positive",
        "actuator_work_absolute",
        "dissipation",
    ):
        assert abs(a[k] - b[k]) <= IVP_TOL * max(1.0, abs(a[k])), (k, a[k], b[k])
    sa, sb = a["switch_times"], b["switch_times"]
    assert len(sa) == len(sb), (sa, sb)
    np.testing.assert_allclose(sb, sa, rtol=0, atol=IVP_TOL)
    assert [m["case"] for m in a["modes"]] == [m["case"] for m in b["modes"]]


@pytest.mark.parametrize("kind", ["optimal", "constant"])
def test_ivp_matches_exact_at_the_readme_point(kind):
    from wormsym.design import simulate_design

    _, r1 = simulate_design(README_POINT, kind, route="double")
    _, r2 = simulate_design(README_POINT, kind, route="ivp")
    _assert_routes_agree(r1, r2, 10.0)
    if kind == "optimal":  # the f_bw arcs: block 1 pushed exactly at -f_bw sticks
        assert any(p.edge != (0, 0) for p in r2.pieces)
        assert summary(r2, 10.0)["E"] == pytest.approx(28, abs=IVP_TOL)


@pytest.mark.slow
@given(points, st.sampled_from(["constant", "optimal"]))
def test_ivp_matches_exact_on_random_gaits(p, kind):
    """Random feasible points, both designs (bang-bang G: f_bw arcs at the threshold)."""
    r1, _ = _run(p, kind)
    r2, _ = _run(p, kind, route="ivp")
    _assert_routes_agree(r1, r2, float(p[T]))


def test_ivp_matches_exact_on_the_inchworm_gait():
    """F in (f_fw, f_bw]: one block slides, the other is held (here F < f_bw)."""
    force = PiecewiseConstant((0, 1, 8, 9, 16), (0.8, 0.0, -0.8, 0.0), periodic=True)
    r1 = simulate((0.1, 1.0), force, (0, 0, 0, 0), periods=3)
    r2 = simulate((0.1, 1.0), force, (0, 0, 0, 0), periods=3, route="ivp")
    _assert_routes_agree(r1, r2, 48.0)
    # and exactly at the backward threshold: F = f_bw holds the pushed-back block
    # (block 2: +0.9 for 1 s, then -0.1 until it stops at t = 10)
    force = PiecewiseConstant((0, 1, 10, 11, 20), (1.0, 0.0, -1.0, 0.0), periodic=True)
    r1 = simulate((0.1, 1.0), force, (0, 0, 0, 0), periods=2)
    r2 = simulate((0.1, 1.0), force, (0, 0, 0, 0), periods=2, route="ivp")
    _assert_routes_agree(r1, r2, 40.0)
    assert all(m["regime"] in ("0+", "00", "+0") for m in r2.modes())


@pytest.mark.parametrize("f", [1.0, -1.0, 0.1, -0.1, 0.5])
def test_ivp_at_a_static_threshold_is_a_stick(f):
    """The reported hang: a block at rest pushed exactly at +-f_bw or +-f_fw."""
    force = PiecewiseConstant((0, 1), (f,))
    r1 = simulate((0.1, 1.0), force, (0, 0, 0, 0), t_span=(0, 1))
    r2 = simulate((0.1, 1.0), force, (0, 0, 0, 0), t_span=(0, 1), route="ivp")
    np.testing.assert_allclose(r2.final_state, r1.final_state, atol=IVP_TOL)
    assert [p.regime for p in r2.pieces] == [p.regime for p in r1.pieces]
    # a general (non-piecewise) force sitting on the threshold, then leaving it
    prof = Profile(lambda t: f if t < 0.5 else 2 * f, breakpoints=(0.5,))
    r3 = simulate((0.1, 1.0), prof, (0, 0, 0, 0), t_span=(0, 1), route="ivp")
    r4 = simulate(
        (0.1, 1.0), PiecewiseConstant((0, 0.5, 1), (f, 2 * f)), (0, 0, 0, 0), t_span=(0, 1)
    )
    np.testing.assert_allclose(r3.final_state, r4.final_state, atol=IVP_TOL)


def test_event_budget_scales_and_fails_cleanly(monkeypatch):
    from wormsym.simulate import SimulationError, ivp

    # the budget grows with the work: 100 segments with a base of 10 events
    n = 100
    force = PiecewiseConstant(tuple(np.linspace(0, 20, n + 1)), tuple([1.5, -1.5] * (n // 2)))
    monkeypatch.setattr(ivp, "EVENT_BASE", 10)
    r = simulate((0.1, 1.0), force, (0, 0, 0, 0), t_span=(0, 20), route="ivp")
    assert len(r.pieces) >= n
    monkeypatch.setattr(ivp, "EVENT_BASE", 3)
    monkeypatch.setattr(ivp, "EVENTS_PER_SEGMENT", 0)
    with pytest.raises(SimulationError, match="more than 3 events") as exc:
        simulate((0.1, 1.0), force, (0, 0, 0, 0), t_span=(0, 20), route="ivp")
    assert "\n" not in str(exc.value)


threshold_segments = st.lists(
    st.tuples(
        st.floats(0.05, 2.0),
        st.one_of(st.sampled_from([0.25, -0.25, 1.5, -1.5, 0.0]), st.floats(-3.0, 3.0)),
    ),
    min_size=1,
    max_size=9,
)


@given(threshold_segments, st.sampled_from([0.0, 1.3, -0.7]), st.booleans())
def test_exact_and_ivp_agree_on_threshold_forces(segs, w, periodic):
    """Forces exactly at +-f_fw, +-f_bw (and 0) mixed with others: the ODE route matches
    the exact one in states, work, positive work and dissipation (1e-7)."""
    fr = (0.25, 1.5)
    breaks = np.concatenate([[0.0], np.cumsum([d for d, _ in segs])])
    force = PiecewiseConstant(tuple(breaks), tuple(v for _, v in segs), periodic=periodic)
    kw = dict(periods=2) if periodic else dict(t_span=(0.0, float(breaks[-1])))
    r1 = simulate(fr, force, (0, 0, w, 0.0), **kw)
    r2 = simulate(fr, force, (0, 0, w, 0.0), route="ivp", **kw)
    np.testing.assert_allclose(r2.final_state, r1.final_state, atol=IVP_TOL)
    for k in ("actuator_work", "actuator_work_positive", "dissipation"):
        assert abs(getattr(r1, k) - getattr(r2, k)) <= IVP_TOL, k


def test_ivp_integrates_across_breaks_where_the_force_does_not_change():
    """A periodic force whose value does not change at its period boundaries (issue 10's
    slow case: 7764 periods of 1e-3) is no discontinuity there: the ODE route integrates
    across, so it has the exact route's few pieces (not one per period) and its values."""
    force = PiecewiseConstant((0, 0.001), (0.0643237023454084,), periodic=True)
    y0, span = (3.0, -2.518, -7.6e-37, -1e-05), (0, 7.764)
    r1 = simulate((1.0, 2.0), force, y0, t_span=span)
    r2 = simulate((1.0, 2.0), force, y0, t_span=span, route="ivp")
    assert len(r2.pieces) <= 5, len(r2.pieces)
    ts = np.linspace(*span, 23)
    a, b = r1.sample(ts), r2.sample(ts)
    for k in ("x1", "x2", "x1dot", "x2dot"):
        np.testing.assert_allclose(a[k], b[k], atol=1e-8)
    np.testing.assert_allclose(r1.actuator_work, r2.actuator_work, atol=1e-8)


# -- links: springs, dampers and frictionless blocks, against closed forms -----------
# The closed forms are derived here with SymPy from Newton's equations (the simulator is
# never consulted for an expected value): a frictionless spring pair, and spring pairs
# on dry friction released from a stretched state, mode after mode (within a mode the
# motion is a linear ODE with constant coefficients, solved by ``dsolve``).

R = Fraction
#: the tightest tolerances of DOP853 that solve_ivp accepts well (rtol >= 100 eps)
TIGHT = IvpOptions(rtol=1e-13, atol=1e-15)


def _pair(m0, m1, fr0, fr1, links, x0, v0=(0, 0), period=1, force=0):
    return Crawler(
        "pair",
        R(period),
        (Block(m0, *fr0), Block(m1, *fr1)),
        (Actuator(((R(period), R(force)),)),),
        tuple(R(c) for c in x0),
        tuple(R(c) for c in v0),
        links=tuple(links),
    )


def _mode(masses, pushes, x, v):
    """SymPy's solution of ``m_i x_i'' = pushes_i(X)`` from ``(x, v)`` at ``t = 0``.

    ``pushes`` are SymPy expressions, linear in the position symbols ``X0, X1, ...``: the
    system ``x'' = A x + b`` is diagonalised exactly (``A = P D P^-1``) and each normal
    coordinate's scalar equation solved by ``dsolve`` (a coupled ``dsolve`` of the system
    took ~20 s). Returns ``t`` and the positions as functions of ``t``.
    """
    t = sp.Symbol("t", real=True)
    n = len(masses)
    xs = sp.symbols(f"X0:{n}")
    A = sp.Matrix([[sp.diff(p, X) / m for X in xs] for m, p in zip(masses, pushes, strict=True)])
    b = sp.Matrix([p.subs(dict.fromkeys(xs, 0)) / m for m, p in zip(masses, pushes, strict=True)])
    assert all(sp.diff(e, X) == 0 for e in A for X in xs)  # linear pushes
    P, D = A.diagonalize()
    Pi = P.inv()
    q0, w0, beta = Pi * sp.Matrix(x), Pi * sp.Matrix(v), Pi * b
    f = sp.Function("q")
    qs = []
    for i in range(n):
        ode = sp.Eq(f(t).diff(t, 2), D[i, i] * f(t) + beta[i])
        ics = {f(0): q0[i], f(t).diff(t).subs(t, 0): w0[i]}
        qs.append(sp.dsolve(ode, f(t), ics=ics).rhs)
    sol = P * sp.Matrix(qs)
    for m, p, xi in zip(masses, pushes, sol, strict=True):  # the solution solves the system
        res = m * xi.diff(t, 2) - p.subs(dict(zip(xs, sol, strict=True)))
        assert sp.simplify(res) == 0
    return t, [sp.simplify(e) for e in sol]


def test_frictionless_spring_pair_period_and_amplitude():
    m0, m1, k, L, e0 = R(1), R(3), R(4), R(1), R(1, 2)
    X = sp.symbols("X0:2")
    spring = k * (X[1] - X[0] - L)
    t, (x0, x1) = _mode([m0, m1], [spring, -spring], [0, L + e0], [0, 0])
    e = sp.simplify(x1 - x0 - L)
    omega2 = sp.simplify(-e.diff(t, 2) / e)  # harmonic: e'' = -omega^2 e, a constant
    assert omega2.free_symbols == set()
    mu = m0 * m1 / (m0 + m1)
    assert sp.simplify(2 * sp.pi / sp.sqrt(omega2) - 2 * sp.pi * sp.sqrt(mu / k)) == 0
    half = sp.pi / sp.sqrt(omega2)
    assert sp.simplify(e.subs(t, half) + e0) == 0  # the amplitude: -e0 half a period on
    assert sp.simplify(x0.diff(t).subs(t, half)) == 0
    model = _pair(m0, m1, (0, 0), (0, 0), [Link("spring", (0, 1), k, L)], (0, L + e0))
    r = simulate_linked_chain(
        model.blocks, model.forces(False), model.links, ([0, 1.5], [0, 0]), (0, 8), TIGHT
    )
    halff = float(half)
    stops = [s for s in r.stretches if s.t1 - s.t0 > 1e-6 and s.t1 < 8]
    assert len(stops) == int(8 / halff)  # both blocks stop every half period
    for j, s in enumerate(stops, start=1):
        assert abs(s.t1 - j * halff) <= 1e-12 * j * halff
        amp = s.x1[1] - s.x1[0] - float(L)
        assert abs(abs(amp) - float(e0)) <= 1e-12 * float(e0)
        assert np.sign(amp) == (-1) ** j
    # energy: the spring's stored energy and the kinetic energy trade, nothing lost
    assert abs(r.kinetic_energy_change + r.spring_energy_change) <= 1e-12 * float(k * e0**2 / 2)
    assert r.dissipation == [0.0, 0.0] and r.actuator_work == [0.0]


def _released(masses, fr, k, L, x):
    """Mode after mode from rest: ``([(t_stop, x)], x_rest)`` until every block stays.

    Derived with SymPy: ``fr[i] = (f_fw, f_bw)``; at rest a block slides iff the spring's
    push leaves its static band ``[-f_bw, f_fw]`` (``eqn_friction``); a mode ends where a
    sliding block's velocity first returns to zero (every sliding block of these
    releases stops at once, which is checked).
    """
    X = sp.symbols("X0:2")
    out, clock = [], sp.Integer(0)
    for _ in range(50):
        e = x[1] - x[0] - L
        push = [k * e, -k * e]
        dirs = [1 if p > f[0] else -1 if p < -f[1] else 0 for p, f in zip(push, fr, strict=True)]
        if not any(dirs):
            return out, x
        # the stuck blocks stay where they are: only the sliding ones are unknowns
        moving = [i for i, d in enumerate(dirs) if d]
        fixed = {X[i]: x[i] for i, d in enumerate(dirs) if not d}
        spring = k * (X[1] - X[0] - L)
        pushes = []
        for i in moving:
            fric = fr[i][0] if dirs[i] > 0 else fr[i][1]
            pushes.append(((spring if i == 0 else -spring) - dirs[i] * fric).subs(fixed))
        rename = {X[i]: sp.Symbol(f"X{j}") for j, i in enumerate(moving)}
        pushes = [p.subs(rename, simultaneous=True) for p in pushes]
        t, sol = _mode(
            [masses[i] for i in moving], pushes, [x[i] for i in moving], [0] * len(moving)
        )
        xs = list(x)
        for j, i in enumerate(moving):
            xs[i] = sol[j]
        zeros = [min(z for z in sp.solve(sp.diff(xs[i], t), t) if z.is_positive) for i in moving]
        ts = zeros[0]
        assert all(sp.simplify(z - ts) == 0 for z in zeros)  # all stop at once
        x = [sp.nsimplify(sp.simplify(sp.sympify(xi).subs(t, ts))) for xi in xs]
        clock += ts
        out.append((clock, x))
    raise AssertionError("no rest in 50 modes")


@pytest.mark.parametrize(
    "masses, fr, e0",
    [
        # block 1 anchored (its band holds any push); block 0 asymmetric
        ((R(1), R(2)), ((R(1), R(2)), (R(50), R(50))), R(3)),
        # equal masses, equal isotropic friction: both slide, mirror images (~9 s: the
        # dsolve of the two coupled equations takes ~20 s)
        pytest.param(
            (R(2), R(2)),
            ((R(1, 4), R(1, 4)), (R(1, 4), R(1, 4))),
            R(2),
            marks=pytest.mark.slow,
        ),
        # block 0 frictionless, block 1 anchored: it never rests (energy only)
        ((R(1), R(1)), ((R(0), R(0)), (R(50), R(50))), R(1)),
    ],
)
def test_spring_pair_on_friction_comes_to_rest_where_the_closed_form_says(masses, fr, e0):
    k, L = R(5), R(1)
    x_start = [R(0), L + e0]
    if fr[0] == (0, 0):
        modes, x_rest = None, None
    else:
        modes, x_rest = _released(masses, fr, k, L, x_start)
    model = _pair(*masses, *fr, [Link("spring", (0, 1), k, L)], x_start)
    t_end = 10.0 if modes is None else float(modes[-1][0]) + 1
    r = simulate_linked_chain(
        model.blocks,
        model.forces(False),
        model.links,
        ([float(c) for c in x_start], [0.0, 0.0]),
        (0, t_end),
        TIGHT,
    )
    x_end, v_end = r.final_state
    if modes is not None:
        assert len(modes) >= 2
        assert v_end == [0.0, 0.0]
        for a, b in zip(x_end, x_rest, strict=True):
            assert abs(a - float(b)) <= 1e-12 * float(L + e0), (x_end, x_rest)
        # the last motion ends at the closed form's last stop time
        last = max(s.t1 for s in r.stretches if any(s.state))
        assert abs(last - float(modes[-1][0])) <= 1e-11 * float(modes[-1][0])
        stored = float(k * (x_rest[1] - x_rest[0] - L) ** 2 / 2 - k * e0**2 / 2)
        assert abs(r.spring_energy_change - stored) <= 1e-12 * float(k * e0**2)
    # the energy balance: no actuator, so 0 = D + dU + dKE, to the integrator's accuracy
    # (rtol 1e-13 per step; measured up to 2e-12 of the stored energy over 10 time units)
    residual = sum(r.dissipation) + r.spring_energy_change + r.kinetic_energy_change
    assert abs(residual) <= 1e-11 * float(k * e0**2 / 2)


def test_damper_dissipates_what_the_balance_misses():
    # two blocks, a spring and a damper, driven by a force: W = D + D_c + dU + dKE
    model = Crawler(
        "driven",
        R(4),
        (Block(1, R(1, 10), R(1, 2)), Block(2, R(1, 5), 1)),
        (Actuator(((R(1), R(3)), (R(1), R(0)), (R(1), R(-3)), (R(1), R(0)))),),
        (R(0), R(1)),
        (R(0), R(0)),
        links=(Link("spring", (0, 1), R(2), R(1)), Link("damper", (1, 0), damping=R(1, 3))),
    )
    run = simulate_model(model, periods=3, route="ivp", rtol=1e-13)
    r = run.result
    assert len(r.damper_dissipation) == 1 and r.damper_dissipation[0] > 0
    total = (
        sum(r.dissipation)
        + sum(r.damper_dissipation)
        + r.spring_energy_change
        + r.kinetic_energy_change
    )
    W = sum(r.actuator_work)
    assert W > 0
    rep = run.report()
    assert tuple(rep) == report_keys(links=True)
    assert abs(W - total) <= 1e-10 * W  # rtol 1e-13, atol 1e-12 of simulate_model
    assert rep["energy_balance_residual"] == pytest.approx(W - total, abs=1e-15)
    # without the damper's share the balance is off by it
    assert abs(W - total + sum(r.damper_dissipation)) > 1e3 * abs(W - total)


@pytest.mark.parametrize("route", ["rational", "double"])
def test_event_routes_refuse_links_and_name_ivp(route):
    model = _pair(1, 1, (R(1, 10), 1), (R(1, 10), 1), [Link("damper", (0, 1), damping=1)], (0, 1))
    with pytest.raises(
        ParameterError, match="springs or dampers.*--route closed-form or --route verified"
    ):
        simulate_model(model, periods=1, route=route)


def test_frictionless_block_on_the_exact_route():
    # no links: the event route takes a frictionless block; f = 1 then -1 for a second
    # each pushes block 1 forward by 1 > f_fw = 1/10 ... and block 0 backward from rest:
    # x_0 = -t^2/2 to t = 1, then decelerated by the same force to rest at t = 2
    f = PiecewiseConstant((0, 1, 2), (R(1), R(-1)), periodic=True)
    r = simulate_chain([(1, 0, 0), (1, R(1, 10), 1)], [f], [0, 1], [0, 0], (0, 2), exact=True)
    x, v = r.final_state
    assert x[0] == -1 and v[0] == 0
    residual = sum(r.actuator_work) - sum(r.dissipation) - r.kinetic_energy_change
    assert residual == 0


def test_frictionless_blocks_only_keep_their_momentum():
    # every block frictionless: the centre of mass moves uniformly, whatever the forces
    model = _pair(1, 2, (0, 0), (0, 0), [Link("spring", (0, 1), 3, 1)], (0, 1), v0=(1, R(1, 2)))
    run = simulate_model(model, periods=2, route="ivp", rtol=1e-13)
    assert run.result.V == pytest.approx(float((1 * 1 + 2 * R(1, 2)) / 3), rel=1e-12)
