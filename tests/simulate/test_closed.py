"""wormsym.simulate.closed: each mode's closed form, against SymPy and the other routes.

The expected values are SymPy's (the helpers of ``tests/simulate/test_ivp.py`` derive
each mode from Newton's equations with ``dsolve``), the exact rational route's (chains
without links) and ``scipy.linalg.expm`` (the matrix exponential).
"""

import math
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import expm as scipy_expm

from tests.simulate.test_ivp import _mode, _pair, _released
from wormsym.model.crawler import Actuator, Block, Crawler, Link, load_model
from wormsym.model.force import Profile
from wormsym.model.params import ParameterError
from wormsym.simulate.closed import expm, simulate_chain_closed_form
from wormsym.simulate.crawler import simulate_model

R = Fraction


def _run(model, t_end):
    return simulate_chain_closed_form(
        model.blocks,
        model.forces(False),
        model.links,
        ([float(c) for c in model.x0], [float(c) for c in model.v0]),
        (0, t_end),
    )


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(-3, 3), min_size=25, max_size=25),
    st.floats(0.01, 20),
)
def test_expm_is_scipys(entries, t):
    M = np.array(entries).reshape(5, 5)
    want = scipy_expm(M * t)
    got = expm(M * t)
    scale = np.linalg.norm(want, 1) * (1 + np.linalg.norm(M * t, 1))
    assert np.linalg.norm(got - want, 1) <= 1e-13 * scale


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(-3, 3), min_size=20, max_size=20),
    st.lists(st.floats(-5, 5), min_size=5, max_size=5),
    st.lists(st.floats(-1, 1), min_size=5, max_size=5),
    st.floats(0.0, 1.0),
)
def test_an_event_function_on_a_grid_cell_is_its_taylor_polynomial(entries, w, row, frac):
    """``_Mode._cell_series``: on a cell of the event grid (``|A| h <= 1/GRID_PER_SCALE``
    entrywise) ``row @ expm(A tau) w`` is the polynomial ``sum_k c_k tau^k``, to round-off
    (scipy's expm the reference)."""
    from wormsym.simulate import closed

    A = np.zeros((5, 5))
    A[:4] = np.array(entries).reshape(4, 5)  # the last row of a mode's matrix is zero
    w = np.array(w)
    w[4] = 1.0
    row = np.array(row)
    scale = float(np.max(np.abs(A[:, :4]), initial=0.0)) or 1.0
    h = 1 / (closed.GRID_PER_SCALE * scale)
    mode = object.__new__(closed._Mode)
    mode.A = A
    coef = mode._cell_series(w, row, h)
    tau = frac * h
    got = sum(c * tau**k for k, c in enumerate(coef))
    want = float(row @ scipy_expm(A * tau) @ w)
    size = np.abs(row).sum() * np.abs(scipy_expm(A * tau)).max() * np.abs(w).max()
    assert abs(got - want) <= 1e-13 * max(size, 1e-300)


def test_frictionless_spring_pair_period_amplitude_and_energy_to_round_off():
    m0, m1, k, L, e0 = R(1), R(3), R(4), R(1), R(1, 2)
    X = sp.symbols("X0:2")
    spring = k * (X[1] - X[0] - L)
    t, (x0, x1) = _mode([m0, m1], [spring, -spring], [0, L + e0], [0, 0])
    e = sp.simplify(x1 - x0 - L)
    half = sp.pi / sp.sqrt(sp.simplify(-e.diff(t, 2) / e))
    mu = m0 * m1 / (m0 + m1)
    assert sp.simplify(2 * half - 2 * sp.pi * sp.sqrt(mu / k)) == 0
    model = _pair(m0, m1, (0, 0), (0, 0), [Link("spring", (0, 1), k, L)], (0, L + e0))
    r = _run(model, 12)
    halff = float(half)
    # both blocks stop every half period (two events within round-off: one stop each)
    stops = [s for s in r.stretches if s.t1 < 12 and s.v1 == (0.0, 0.0)]
    assert len(stops) == int(12 / halff)
    for j, s in enumerate(stops, start=1):
        assert abs(s.t1 - j * halff) <= 1e-12 * j * halff
        amp = s.x1[1] - s.x1[0] - float(L)
        assert abs(abs(amp) - float(e0)) <= 1e-12 * float(e0)
    # no loss over 8 modes, to round-off (3e-14 of the stored energy over 22 modes: each mode
    # starts from the last one's rounded state)
    stored = float(k * e0**2 / 2)
    assert abs(r.kinetic_energy_change + r.spring_energy_change) <= 1e-13 * stored


@pytest.mark.parametrize(
    "masses, fr, e0",
    [
        ((R(1), R(2)), ((R(1), R(2)), (R(50), R(50))), R(3)),
        pytest.param(  # the paper's friction ratio: more modes, SymPy takes ~6 s
            (R(1), R(3)), ((R(1, 10), R(1)), (R(40), R(40))), R(1), marks=pytest.mark.slow
        ),
    ],
)
def test_spring_pair_on_friction_rests_where_the_closed_form_says(masses, fr, e0):
    k, L = R(5), R(1)
    x_start = [R(0), L + e0]
    modes, x_rest = _released(masses, fr, k, L, x_start)
    model = _pair(*masses, *fr, [Link("spring", (0, 1), k, L)], x_start)
    r = _run(model, float(modes[-1][0]) + 1)
    x_end, v_end = r.final_state
    assert v_end == [0.0, 0.0]
    for a, b in zip(x_end, x_rest, strict=True):
        assert abs(a - float(b)) <= 1e-13 * float(L + e0)
    ends = [s.t1 for s in r.stretches if any(s.state)]
    assert len(ends) == len(modes)
    for got, (want, _) in zip(ends, modes, strict=True):
        assert abs(got - float(want)) <= 1e-13 * float(want)
    # the balance closes to round-off: friction took the spring's energy
    residual = sum(r.dissipation) + r.spring_energy_change + r.kinetic_energy_change
    assert abs(residual) <= 1e-14 * float(k * e0**2 / 2)


def _driven():
    return Crawler(
        "driven",
        R(4),
        (Block(1, R(1, 10), R(1, 2)), Block(2, R(1, 5), 1), Block(1, 0, 0)),
        (
            Actuator(((R(1), R(3)), (R(1), R(0)), (R(1), R(-3)), (R(1), R(0)))),
            Actuator(((R(2), R(1)), (R(2), R(-1)))),
        ),
        (R(0), R(1), R(2)),
        (R(0), R(0), R(0)),
        links=(
            Link("spring", (0, 1), R(2), R(1)),
            Link("damper", (1, 0), damping=R(1, 3)),
            Link("spring", (1, 2), R(3), R(1)),
            Link("damper", (0, 2), damping=R(1, 2)),
        ),
    )


def test_energy_balance_with_dampers_to_round_off_and_the_ivp_route_agrees():
    model = _driven()
    run = simulate_model(model, periods=4, route="closed-form")
    r = run.result
    W = sum(r.actuator_work)
    parts = [sum(r.dissipation), sum(r.damper_dissipation), r.spring_energy_change]
    parts.append(r.kinetic_energy_change)
    scale = sum(map(abs, r.actuator_work)) + sum(map(abs, parts))
    assert W > 0 and min(r.damper_dissipation) > 0
    assert abs(W - sum(parts)) <= 1e-14 * scale
    rep = run.report()
    assert rep["route"] == "closed-form" and "round-off" in rep["accuracy"]
    assert abs(rep["energy_balance_residual"]) <= 1e-14 * scale
    ivp = simulate_model(model, periods=4, route="ivp", rtol=1e-13).result
    (xa, va), (xb, vb) = r.final_state, ivp.final_state
    np.testing.assert_allclose(xa, xb, rtol=0, atol=1e-10)
    np.testing.assert_allclose(va, vb, rtol=0, atol=1e-10)
    np.testing.assert_allclose(r.damper_dissipation, ivp.damper_dissipation, rtol=1e-9)


@pytest.mark.parametrize("name", ["inchworm", "three-piece", "wave-5"])
def test_without_links_the_exact_route_is_matched(name):
    model = load_model(name)
    exact = simulate_model(model, periods=2, route="rational").result
    closed = simulate_model(model, periods=2, route="closed-form").result
    for a, b in zip(exact.final_state, closed.final_state, strict=True):
        np.testing.assert_allclose([float(c) for c in a], b, rtol=0, atol=1e-12)
    np.testing.assert_allclose(
        [float(c) for c in exact.actuator_work], closed.actuator_work, rtol=1e-12, atol=1e-14
    )
    for i in range(model.n):
        want = [m["state"] for m in exact.modes(i)]
        assert [m["state"] for m in closed.modes(i)] == want


def test_a_general_force_is_refused():
    model = _pair(1, 1, (R(1, 10), 1), (R(1, 10), 1), [], (0, 1))
    smooth = Profile(math.sin)
    with pytest.raises(ParameterError, match="closed-form route needs a piecewise-constant"):
        simulate_chain_closed_form(model.blocks, [smooth], (), ([0, 1], [0, 0]), (0, 1))


@st.composite
def _link_models(draw):
    """2 or 3 blocks (some frictionless), 1 to 3 springs or dampers, 4-segment forces."""
    n = draw(st.integers(2, 3))
    blocks = []
    for _ in range(n):
        m = R(draw(st.integers(1, 4)))
        if draw(st.booleans()) and draw(st.booleans()):
            blocks.append(Block(m, 0, 0))
        else:
            ff = R(draw(st.integers(1, 5)), 10)
            blocks.append(Block(m, ff, ff + R(draw(st.integers(0, 10)), 10)))
    acts = tuple(
        Actuator(tuple((R(1), R(draw(st.integers(-30, 30)), 10)) for _ in range(4)))
        for _ in range(n - 1)
    )
    links = []
    for _ in range(draw(st.integers(1, 3))):
        i, j = draw(st.permutations(range(n)))[:2]
        if draw(st.booleans()):
            links.append(Link("spring", (i, j), R(draw(st.integers(1, 20)), 4), R(j - i)))
        else:
            links.append(Link("damper", (i, j), damping=R(draw(st.integers(1, 10)), 10)))
    x0 = tuple(R(i) for i in range(n))
    return Crawler("random", R(4), tuple(blocks), acts, x0, (R(0),) * n, links=tuple(links))


@settings(max_examples=12, deadline=None)
@given(_link_models())
def test_random_link_models_balance_to_round_off_and_match_ivp(model):
    r = simulate_model(model, periods=2, route="closed-form").result
    parts = [sum(r.dissipation), sum(r.damper_dissipation), r.spring_energy_change]
    parts.append(r.kinetic_energy_change)
    scale = sum(map(abs, r.actuator_work)) + sum(map(abs, parts))
    # measured up to 5e-15 on 75 random models
    assert abs(sum(r.actuator_work) - sum(parts)) <= 1e-12 * max(scale, 1e-300)
    ivp = simulate_model(model, periods=2, route="ivp", rtol=1e-12).result
    # measured up to 9e-12 apart (ivp's tolerance)
    np.testing.assert_allclose(r.final_state[0], ivp.final_state[0], rtol=0, atol=1e-7)
    np.testing.assert_allclose(r.final_state[1], ivp.final_state[1], rtol=0, atol=1e-7)
