"""wormsym.simulate.verified: the closed forms in arb balls, against SymPy and the other routes.

The expected values are SymPy's (the helpers of ``tests/simulate/test_ivp.py`` derive each
mode from Newton's equations with ``dsolve``), the exact rational route's (chains without
links) and, for the random models, the closed-form route's doubles: an enclosure must hold
every exact value, and lie within the double route's round-off of its answer.
"""

from fractions import Fraction

import pytest
import sympy as sp
from hypothesis import HealthCheck, assume, given, settings

from tests.simulate.test_closed import _link_models
from tests.simulate.test_ivp import _mode, _pair, _released
from wormsym.model.crawler import Actuator, Block, Crawler, Link, load_model
from wormsym.model.params import ParameterError
from wormsym.simulate.crawler import format_report, report_keys, simulate_model
from wormsym.simulate.verified import (
    DIGITS_RANGE,
    UndecidedError,
    check_digits,
    simulate_chain_verified,
)

flint = pytest.importorskip("flint", reason="python-flint (the verified extra) is not installed")
R = Fraction


def _exact(ball) -> tuple[Fraction, Fraction]:
    """An arb ball's midpoint and radius as exact rationals (no rounding)."""
    m, e = ball.mid().man_exp()
    r, f = ball.rad().man_exp()
    return Fraction(int(m)) * Fraction(2) ** int(e), Fraction(int(r)) * Fraction(2) ** int(f)


def _holds(ball, value) -> bool:
    """Whether the ball contains ``value`` (a Fraction exactly; a SymPy number to 60 digits)."""
    mid, rad = _exact(ball)
    if isinstance(value, Fraction | int):
        return abs(mid - value) <= rad
    near = Fraction(str(sp.N(value, 60)))
    return abs(mid - near) <= rad + Fraction(1, 10**55)


def _run(model, t_end, digits=30):
    return simulate_chain_verified(
        model.blocks, model.forces(True), model.links, (model.x0, model.v0), (0, R(t_end)), digits
    )


def test_digits_are_bounded_with_one_line():
    lo, hi = DIGITS_RANGE
    assert check_digits(lo) == lo and check_digits(str(hi)) == hi
    for bad in (lo - 1, hi + 1, "3.5", "x", True, "1" * 50):
        with pytest.raises(ParameterError, match=r"--digits must be an integer in \[6, 100\]"):
            check_digits(bad)


def test_frictionless_spring_pair_period_and_amplitude_lie_in_the_enclosures():
    m0, m1, k, L, e0 = R(1), R(3), R(4), R(1), R(1, 2)
    X = sp.symbols("X0:2")
    spring = k * (X[1] - X[0] - L)
    t, (x0, x1) = _mode([m0, m1], [spring, -spring], [0, L + e0], [0, 0])
    e = sp.simplify(x1 - x0 - L)
    omega2 = sp.simplify(-e.diff(t, 2) / e)  # harmonic: e'' = -omega^2 e
    mu = m0 * m1 / (m0 + m1)
    half = sp.pi / sp.sqrt(omega2)
    assert sp.simplify(2 * half - 2 * sp.pi * sp.sqrt(sp.Rational(mu) / k)) == 0
    assert sp.simplify(e.subs(t, half) + e0) == 0  # the amplitude: -e0 half a period on
    model = _pair(m0, m1, (0, 0), (0, 0), [Link("spring", (0, 1), k, L)], (0, L + e0))
    digits = 30
    r = _run(model, 12, digits)
    b = r.balls
    # no velocity events for frictionless blocks: the turning points of d are the zeros of
    # x_1' - x_0', every half period, each enclosed around j * half
    turns = b.turns[0]
    assert len(turns) == int(12 / float(half))
    for j, tz in enumerate(turns, start=1):
        assert _holds(tz, j * half)
        assert tz.rad() < 10.0 ** -(digits - 5)
    # the amplitude: d runs between L - e0 and L + e0
    assert _holds(b.d_min[0], L - e0) and _holds(b.d_max[0], L + e0)
    assert b.d_min[0].rad() < 10.0 ** -(digits - 5)
    # no loss: kinetic plus stored energy is conserved within the enclosure
    enc = r.enclosed
    total = enc["kinetic_energy_change"] + enc["spring_energy_change"]
    assert total.contains(0) and total.rad() < 10.0 ** -(digits - 5)


@pytest.mark.parametrize(
    "masses, fr, e0",
    [
        ((R(1), R(2)), ((R(1), R(2)), (R(50), R(50))), R(3)),
        pytest.param(  # the paper's friction ratio: more modes, SymPy takes ~6 s
            (R(1), R(3)), ((R(1, 10), R(1)), (R(40), R(40))), R(1), marks=pytest.mark.slow
        ),
    ],
)
def test_unforced_spring_pair_on_friction_rests_inside_the_enclosure(masses, fr, e0):
    k, L = R(5), R(1)
    x_start = [R(0), L + e0]
    modes, x_rest = _released(masses, fr, k, L, x_start)
    model = _pair(*masses, *fr, [Link("spring", (0, 1), k, L)], x_start)
    digits = 25
    r = _run(model, float(modes[-1][0]) + 1, digits)
    b = r.balls
    for ball, want in zip(b.x1, x_rest, strict=True):
        assert _holds(ball, Fraction(str(sp.Rational(want))))
        assert ball.rad() < 10.0 ** -(digits - 5)
    assert all(v.is_zero() for v in b.v1)  # at rest, exactly
    # the stops are the closed form's, each inside its enclosure
    stops = [t for s, t in zip(r.stretches, b.times, strict=True) if any(s.state)]
    assert len(stops) == len(modes)
    for ball, (want, _) in zip(stops, modes, strict=True):
        assert _holds(ball, want)
    # the balance: friction took the spring's energy, within the enclosure
    residual = r.enclosed["energy_balance_residual"]
    assert residual.contains(0) and residual.rad() < 10.0 ** -(digits - 5)


@pytest.mark.parametrize("name, periods", [("inchworm", 2), ("wave-5", 2), ("three-piece", 50)])
def test_without_links_the_exact_route_lies_in_the_enclosures(name, periods):
    # three-piece drifts for 50 periods, ~500 events: the narrowing at each force break and
    # period end (the mean-value form) is what keeps its balls at 1e-34 (131 bits)
    model = load_model(name)
    exact = simulate_model(model, periods=periods, route="rational").result
    run = simulate_model(model, periods=periods, route="verified", digits=20)
    enc = run.result.enclosed
    (x, v) = exact.final_state
    for ball, want in zip(enc["x_end"] + enc["v_end"], list(x) + list(v), strict=True):
        assert _holds(ball, want)
    for key in ("actuator_work", "dissipation", "actuator_work_positive"):
        for ball, want in zip(enc[key], getattr(exact, key), strict=True):
            assert _holds(ball, want), key
    assert _holds(enc["X"], exact.com_distance)
    for k in range(model.n - 1):
        ext = exact.excursion_extrema(k)
        assert _holds(enc["excursion_min"][k], ext["d_min"])
        assert _holds(enc["excursion_max"][k], ext["d_max"])


def _values(r):
    (x, v) = r.final_state
    out = list(x) + list(v) + list(r.actuator_work) + list(r.dissipation)
    out += list(r.damper_dissipation) + [r.spring_energy_change, r.kinetic_energy_change]
    return [float(c) for c in out]


def _balls(enc):
    keys = ("actuator_work", "dissipation", "damper_dissipation")
    out = enc["x_end"] + enc["v_end"] + [b for key in keys for b in enc[key]]
    return out + [enc["spring_energy_change"], enc["kinetic_energy_change"]]


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(_link_models())
def test_random_link_models_enclose_the_closed_form_answers(model):
    digits = 20
    try:
        run = simulate_model(model, periods=2, route="verified", digits=digits)
    except UndecidedError:  # a tangency or simultaneous events: said, not guessed
        assume(False)
    closed = simulate_model(model, periods=2, route="closed-form").result
    enc = run.result.enclosed
    balls, doubles = _balls(enc), _values(closed)
    scale = 1 + max(abs(d) for d in doubles)
    for ball, d in zip(balls, doubles, strict=True):
        mid, rad = _exact(ball)
        assert rad < Fraction(10) ** -(digits - 5) * max(1, abs(mid))
        # the doubles are the same closed forms in round-off: within 1e-11 of the scale
        # (measured up to 2.4e-14 on 150 random models, 2 of them refused) of the enclosure
        assert abs(float(mid) - d) <= float(rad) + 1e-11 * scale
    residual = enc["energy_balance_residual"]
    assert residual.contains(0)
    assert run.result.balls.prec >= digits * 3.32


@pytest.mark.parametrize("name", ["spring-pair", "capsule"])
def test_builtin_link_models_report_every_number_with_its_enclosure(name):
    run = simulate_model(load_model(name), route="verified", digits=15)
    rep = run.report()
    assert tuple(k for k in rep if k not in ("digits", "enclosure")) == report_keys(links=True)
    assert rep["route"] == "verified" and rep["digits"] == 15 and run.periodic
    enc = rep["enclosure"]
    for key, val in enc.items():
        for ball in val if isinstance(val, list) else [val]:
            assert set(ball) == {"mid", "rad"} and 0 <= ball["rad"]
            mid = Fraction(ball["mid"])
            assert ball["rad"] <= 10.0**-15 * max(1, abs(float(mid))), key
            if key in rep and not isinstance(val, list):
                assert abs(rep[key] - float(mid)) <= 1e-15 * max(1, abs(float(mid))) + ball["rad"]
    assert "contains 0" in rep["accuracy"]
    # the text shows the digits each enclosure guarantees
    text = format_report(rep)
    assert "event_times" in text and "+/-" in text


def test_a_push_on_a_threshold_after_motion_is_refused_not_guessed():
    # the paper's optimal gait pushes a block exactly at -f_bw after it moved: the balls
    # cannot decide a stick from a slide
    with pytest.raises(UndecidedError, match="does not decide whether it slides"):
        simulate_model(load_model("paper"), periods=1, route="verified")


def test_simultaneous_stops_are_refused():
    # two equal blocks pushed apart by one force stop at the same instant: the two
    # velocity events cannot be told apart by their enclosures
    model = Crawler(
        "twins",
        R(4),
        (Block(1, R(1, 3), R(1, 3)), Block(1, R(1, 3), R(1, 3))),
        (Actuator(((R(1), R(2)), (R(3), R(0)))),),
        (R(0), R(1)),
        (R(0), R(0)),
        links=(Link("damper", (0, 1), damping=R(1, 5)),),
    )
    with pytest.raises(UndecidedError, match="cannot be told apart|cannot be separated"):
        simulate_model(model, periods=1, route="verified")


def test_a_force_must_be_rational_and_piecewise_constant():
    model = load_model("spring-pair")
    with pytest.raises(ParameterError, match="rational piecewise-constant"):
        simulate_chain_verified(
            model.blocks, model.forces(False), model.links, (model.x0, model.v0), (0, 1)
        )
