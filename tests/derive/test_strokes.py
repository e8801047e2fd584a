"""wormsym.derive.strokes: the closed forms against the exact simulator, exactly."""

from fractions import Fraction as Fr

import pytest
import sympy as sp

from wormsym.derive import strokes as S  # noqa: N812
from wormsym.model.crawler import Actuator, Block, Crawler, load_model
from wormsym.model.stroke import Stroke
from wormsym.simulate.crawler import simulate_model

R = sp.Rational


def _fr(x) -> Fr:
    x = sp.Rational(x)
    return Fr(int(x.p), int(x.q))


def _crawler(at, iso: bool) -> Crawler:
    g = {k: _fr(v) for k, v in at.items()}
    if iso:
        blocks = (Block(g[S.m0], g[S.f0], g[S.f0]), Block(g[S.m1], g[S.f1], g[S.f1]))
        pts = [(0, 1), (g[S.T1], 1 + g[S.a]), (g[S.T1] + g[S.T2], 1)]
    else:
        blocks = (
            Block(g[S.m0], g[S.f_fw0], g[S.f_bw0]),
            Block(g[S.m1], g[S.f_fw1], g[S.f_bw1]),
        )
        pts = [(0, 1), (g[S.T] / 2, 1 + g[S.a]), (g[S.T], 1)]
    st = Stroke.from_points(pts)
    return Crawler("x", st.period, blocks, (Actuator((), "length", st),), (0, 1), (0, 0))


def _simulated(at, iso, route="rational"):
    run = simulate_model(_crawler(at, iso), route=route)
    assert run.periodic
    return run.result.com_distance


@pytest.fixture(scope="module")
def anchor():
    return S.two_anchor()


@pytest.fixture(scope="module")
def isotropic():
    return S.isotropic_pair()


TWO_ANCHOR_POINTS = [
    {},
    {S.T: 10, S.m0: 3, S.m1: 1},
    {S.T: 12, S.f_fw0: R(1, 5), S.f_bw1: R(3, 2), S.a: R(1, 3)},
]


@pytest.mark.parametrize("change", TWO_ANCHOR_POINTS)
def test_two_anchor_closed_form_is_the_simulated_displacement(anchor, change):
    at = {**S.TWO_ANCHOR_AT, **change}
    assert S.conditions_hold(anchor, at)
    assert _fr(anchor.X.subs(at)) == _simulated(at, False)  # exactly
    assert _fr(anchor.X_quasistatic.subs(at)) == _simulated(at, False, "quasistatic")


def test_two_anchor_inertia_free_displacement_and_where_it_vanishes():
    X = S.two_anchor_quasistatic()
    vanish = S.two_anchor_vanishes()
    base = {S.a: R(1, 2), S.T: 2, S.m0: 1, S.m1: 1}
    # the four regimes of the friction ratios, each simulated without inertia
    regimes = [
        ({S.f_fw0: R(1, 10), S.f_bw0: 1, S.f_fw1: R(1, 10), S.f_bw1: 1}, R(1, 2)),  # crawls
        ({S.f_fw0: R(1, 2), S.f_bw0: R(1, 2), S.f_fw1: R(1, 5), S.f_bw1: R(1, 5)}, 0),
        ({S.f_fw0: R(1, 5), S.f_bw0: R(1, 5), S.f_fw1: R(1, 2), S.f_bw1: R(1, 2)}, 0),
        ({S.f_fw0: 1, S.f_bw0: R(3, 2), S.f_fw1: R(1, 10), S.f_bw1: R(1, 5)}, 0),
        ({S.f_fw0: R(1, 10), S.f_bw0: R(1, 5), S.f_fw1: 1, S.f_bw1: R(3, 2)}, 0),
    ]
    for fr, expect in regimes:
        at = {**base, **fr}
        x = _simulated(at, False, "quasistatic")
        assert _fr(X.subs(at)) == x
        assert bool(vanish.subs(at)) == (x == 0)
        if expect:
            assert x == _fr(expect)
    # a backward crawler (friction easier backward on both): -a per cycle
    at = {**base, S.f_fw0: 1, S.f_bw0: 1, S.f_fw1: R(1, 10), S.f_bw1: R(1, 10)}
    assert _simulated(at, False, "quasistatic") == _fr(X.subs(at))


def test_isotropic_pair_rate_independence_and_inertia(isotropic):
    at = S.ISOTROPIC_AT
    assert S.conditions_hold(isotropic, at) and isotropic.X_quasistatic == 0
    m = load_model("isotropic-pair")  # the built-in is the witness point
    sim = simulate_model(m, route="rational").result.com_distance
    assert _fr(isotropic.X.subs(at)) == sim != 0
    assert simulate_model(m, route="quasistatic").result.com_distance == 0
    for change in ({S.T1: 12, S.T2: 2}, {S.m0: R(1, 2), S.m1: 1, S.a: R(1, 4)}):
        p = {**at, **change}
        assert S.conditions_hold(isotropic, p)
        assert _fr(isotropic.X.subs(p)) == _simulated(p, True)


def test_the_mass_expansion_is_the_measured_first_order_rate(isotropic):
    X0, C = S.mass_expansion(isotropic)
    assert X0 == 0
    # the blocks and stroke of tests/simulate/test_strokes.py's convergence test
    at = {S.a: R(1, 2), S.T1: 3, S.T2: 1, S.m0: 1, S.m1: 3, S.f0: R(1, 2), S.f1: R(1, 5)}
    assert C.subs(at) > 0  # the number the guide quotes is measured by the simulator
    for e in (R(1, 10), R(1, 100)):
        p = {**at, S.m0: e, S.m1: 3 * e}
        assert _fr(isotropic.X.subs(p)) == _simulated(p, True) == _fr(C.subs(at) * e)
