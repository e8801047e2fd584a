"""wormsym.simulate.strokes: prescribed strokes, exactly, and their inertia-free limit.

The simulator's answer is checked against Newton's equations and the friction law
themselves (every mode, every block, every impulse), not against its own output: a
motion that satisfies them is the motion (the Filippov problem has one solution).
"""

from fractions import Fraction as R

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym.model.crawler import Actuator, Block, Crawler, parse_model
from wormsym.model.params import ParameterError
from wormsym.model.stroke import Stroke
from wormsym.simulate.crawler import simulate_model
from wormsym.simulate.strokes import (
    acceleration,
    simulate_strokes,
    simulate_strokes_quasistatic,
)


def _model(blocks, strokes, name="strokes"):
    acts = tuple(Actuator((), "length", s) for s in strokes)
    x0 = [R(0)]
    for s in strokes:
        x0.append(x0[-1] + s.start)
    return Crawler(name, strokes[0].period, tuple(blocks), acts, tuple(x0), (R(0),) * len(blocks))


def _stroke_at(s: Stroke, t):
    """``(d, d')`` of a stroke at ``t`` from its definition (right-continuous)."""
    T = s.period
    u = t - (t // T) * T
    j = max(i for i in range(len(s.rates)) if s.times[i] <= u)
    h = u - s.times[j]
    return (
        s.values[j] + s.rates[j] * h + s.curvatures[j] * h * h / 2,
        s.rates[j] + s.curvatures[j] * h,
    )


def check_newton(res, blocks, strokes, massless=False):
    """Every mode of ``res`` obeys Newton's equations, the friction law and the strokes.

    ``massless``: the inertia-free route's equations, ``0 = f_{i-1} - f_i + R_i``.
    """
    n = len(blocks)
    tr = res.tracks
    for j in range(len(tr[0])):
        t0, t1 = tr[0].t0[j], tr[0].t1[j]
        assert all(tr[i].t0[j] == t0 and tr[i].t1[j] == t1 for i in range(n))
        mid = (t0 + t1) / 2
        for k, s in enumerate(strokes):  # the shape is the prescribed one
            for t in (t0, mid):
                d, r = _stroke_at(s, t)
                x = [tr[i].at(t, j) for i in range(n)]
                assert x[k + 1][0] - x[k][0] == d
                assert x[k + 1][1] - x[k][1] == r
        for i in range(n):
            b = blocks[i]
            v0, v1 = tr[i].v0[j], tr[i].v1[j]
            # friction from Newton: R_i = m_i a_i - f_{i-1} + f_i
            Ri = (0 if massless else b.mass * tr[i].a[j]) - tr[i].fl[j] + tr[i].fr[j]
            state = tr[i].state[j]
            if state == 0:
                assert v0 == 0 == v1 and (massless or tr[i].a[j] == 0)
                assert -b.f_fw <= Ri <= b.f_bw  # static friction within its band
            else:  # sliding one way throughout, kinetic friction against it
                assert v0 * state >= 0 and v1 * state >= 0 and (v0 != 0 or v1 != 0)
                assert Ri == (-b.f_fw if state > 0 else b.f_bw)
        assert tr[0].fl[j] == 0 and tr[n - 1].fr[j] == 0
    for imp in res.impulses:  # momentum kept, and each actuator's impulse block by block
        j = tr[0].t0.index(imp.t)
        before = [tr[i].v1[j - 1] for i in range(n)] if j else res.initial_state[1]
        after = [tr[i].v0[j] for i in range(n)]
        dp = [b.mass * (a - c) for b, a, c in zip(blocks, after, before, strict=True)]
        assert sum(dp) == 0
        assert list(imp.impulse) == [-sum(dp[: k + 1]) for k in range(n - 1)]
        assert list(imp.before) == [before[k + 1] - before[k] for k in range(n - 1)]
        assert list(imp.after) == [after[k + 1] - after[k] for k in range(n - 1)]


def _energy(res):
    return sum(res.actuator_work) - sum(res.dissipation) - res.kinetic_energy_change


TRIANGLE = Stroke.from_points([(0, 1), (R(3), R(3, 2)), (R(4), 1)])  # slow out, fast back
SMOOTH = Stroke.from_rates(R(1), [(0, 0), (1, R(1, 2)), (3, R(-1, 2)), (4, 0)])


@pytest.mark.parametrize("stroke", [TRIANGLE, SMOOTH], ids=["points", "rates"])
@pytest.mark.parametrize(
    "blocks",
    [
        (Block(1, R(1, 10), 1), Block(3, R(1, 10), 1)),
        (Block(2, R(1, 2), R(1, 2)), Block(1, R(1, 5), R(1, 5))),  # isotropic, unequal
        (Block(1, R(1, 10), 1), Block(1, 0, 0)),  # a frictionless front block
    ],
    ids=["anisotropic", "isotropic", "frictionless"],
)
def test_newton_and_exact_energy_balance(stroke, blocks):
    x, v = [R(0), stroke.start], [R(0), R(0)]
    for k in range(3):
        res = simulate_strokes(blocks, [stroke], x, v, (k * stroke.period, (k + 1) * stroke.period))
        check_newton(res, blocks, [stroke])
        assert _energy(res) == 0  # exactly, impulses included
        x, v = res.final_state
    assert isinstance(res.t_start, R)


def test_three_blocks_and_the_rule_of_several_holding():
    # a hold (rate 0) in the middle of the stroke: blocks 0 and 1 hold together
    s0 = Stroke.from_points([(0, 1), (1, 2), (2, 2), (3, 1)])
    s1 = Stroke.from_points([(0, 1), (1, 1), (2, 2), (3, 1)])
    blocks = (Block(1, R(1, 10), 1), Block(2, R(1, 5), R(3, 2)), Block(1, R(1, 10), 1))
    x, v = [R(0), R(1), R(2)], [R(0)] * 3
    for k in range(3):
        res = simulate_strokes(blocks, [s0, s1], x, v, (3 * k, 3 * k + 3))
        check_newton(res, blocks, [s0, s1])
        assert _energy(res) == 0
        x, v = res.final_state
    q = simulate_strokes_quasistatic(blocks, [s0, s1], x, (9, 12))
    check_newton(q, blocks, [s0, s1], massless=True)
    assert sum(q.actuator_work) == sum(q.dissipation) and q.kinetic_energy_change == 0


def test_acceleration_solves_the_set_valued_law():
    # two blocks at rest, no rates: the band holds them (w' = 0, both hold)
    b = [Block(1, R(1, 10), 1), Block(1, R(1, 10), 1)]
    assert acceleration(b, [0, 0], [0, 1], [0, 0]) == (0, [0, 1])
    # a rate ramp c_1' on block 1: block 0 holds iff m_1 c_1' + f_fw_1 <= f_bw_0
    a, hold = acceleration(b, [0, 0], [0, 1], [0, R(9, 10)])
    assert (a, hold) == (0, [0])  # 9/10 + 1/10 = 1 <= f_bw_0 = 1: at the band's edge, held
    a, hold = acceleration(b, [0, 0], [0, 1], [0, 1])  # 1 + 1/10 > 1: block 0 slips back
    assert (a, hold) == (R(-1, 20), [])  # 2 a + 1 = 1 - 1/10
    a, hold = acceleration(b, [0, 0], [0, 1], [0, 2])  # 2 > 1: both move
    # M a + P = R_0 + R_1 with block 0 backward (+1), block 1 forward (-1/10): 2a + 2 = 9/10
    assert (a, hold) == (R(-11, 20), [])


@settings(max_examples=25, deadline=None)
@given(
    m=st.lists(st.integers(1, 5), min_size=2, max_size=3),
    ff=st.lists(st.integers(0, 4), min_size=3, max_size=3),
    extra=st.lists(st.integers(0, 4), min_size=3, max_size=3),
    ts=st.lists(st.integers(1, 4), min_size=2, max_size=3),
    ds=st.lists(st.integers(-2, 2), min_size=2, max_size=3),
)
def test_property_newton_energy_momentum(m, ff, extra, ts, ds):
    n = len(m)
    blocks = [Block(m[i], R(ff[i], 4), R(ff[i] + (extra[i] if ff[i] else 0), 4)) for i in range(n)]
    times = [R(0)]
    for t in ts:
        times.append(times[-1] + t)
    vals = [R(3)] + [R(3) + R(d, 2) for d in ds[: len(ts) - 1]] + [R(3)]
    strokes = [Stroke.from_points(list(zip(times, vals, strict=True)))] * (n - 1)
    T = times[-1]
    x0 = [R(3) * i for i in range(n)]
    v = [R(0)] * n
    x = x0
    for k in range(2):
        res = simulate_strokes(blocks, strokes, x, v, (k * T, (k + 1) * T))
        check_newton(res, blocks, strokes)
        assert _energy(res) == 0
        p0 = sum(b.mass * vi for b, vi in zip(blocks, v, strict=True))
        x, v = res.final_state
        # momentum changes only by friction: p(T) - p(0) = int sum R dt
        imp = sum(
            (b.mass * tr.a[j] - tr.fl[j] + tr.fr[j]) * (tr.t1[j] - tr.t0[j])
            for b, tr in zip(blocks, res.tracks, strict=True)
            for j in range(len(tr))
        )
        assert sum(b.mass * vi for b, vi in zip(blocks, v, strict=True)) - p0 == imp


def test_double_route_agrees_with_the_rational():
    blocks = (Block(1, R(1, 10), 1), Block(3, R(1, 10), 1))
    m = _model(blocks, [TRIANGLE])
    a = simulate_model(m, periods=3, route="rational").report()
    b = simulate_model(m, periods=3, route="double").report()
    for key in ("X", "actuator_work", "dissipation", "actuator_force_min", "actuator_force_max"):
        assert b[key] == pytest.approx(a[key], rel=1e-12, abs=1e-12), key
    assert abs(b["energy_balance_residual"]) < 1e-13 and a["energy_balance_residual"] == 0


def test_quasistatic_is_the_limit_of_vanishing_masses():
    """Masses scaled by eps: the displacement per period converges at the rate O(eps).

    Measured (exact rationals): the error of the periodic displacement is exactly
    proportional to eps here (each rate jump starts a transient of duration O(eps) at
    bounded velocity change, so O(eps) displacement): err(eps) / eps is the same number,
    160/189, for eps = 1/10, 1/100, 1/1000. Two isotropic blocks of different friction:
    the quasistatic displacement is 0 (the grippier block holds throughout), the massive
    one is not (Wagner & Lauga's effect of inertia).
    """
    base = (Block(1, R(1, 2), R(1, 2)), Block(3, R(1, 5), R(1, 5)))
    q = simulate_model(_model(base, [TRIANGLE]), route="quasistatic").result
    X0 = q.com_distance
    errs = {}
    for eps in (R(1, 10), R(1, 100), R(1, 1000)):
        blocks = tuple(Block(b.mass * eps, b.f_fw, b.f_bw) for b in base)
        run = simulate_model(_model(blocks, [TRIANGLE]), route="rational")
        assert run.periodic
        errs[eps] = run.result.com_distance - X0
    ratios = {eps: e / eps for eps, e in errs.items()}
    assert all(e != 0 for e in errs.values())
    assert X0 == 0 and len(set(ratios.values())) == 1  # err = C eps exactly: first order
    assert abs(errs[R(1, 1000)]) < abs(errs[R(1, 10)]) / 50


def test_quasistatic_refuses_a_balance_that_decides_nothing():
    equal = (Block(1, R(1, 2), R(1, 2)), Block(1, R(1, 2), R(1, 2)))
    with pytest.raises(ParameterError, match="does not decide the motion"):
        simulate_model(_model(equal, [TRIANGLE]), route="quasistatic")


def test_routes_refused_for_the_shape_and_for_forces():
    m = _model((Block(1, R(1, 10), 1), Block(1, R(1, 10), 1)), [TRIANGLE])
    for route in ("ivp", "closed-form"):
        with pytest.raises(ParameterError, match="prescribes lengths"):
            simulate_model(m, route=route)
    force = parse_model(
        {
            "period": 2,
            "block": [{"mass": 1, "f_fw": 1, "f_bw": 2}] * 2,
            "actuator": [{"segments": [[1, 3], [1, -3]]}],
        }
    )
    with pytest.raises(ParameterError, match="inertia-free limit of prescribed strokes"):
        simulate_model(force, route="quasistatic")


def test_initial_velocities_give_the_momentum():
    # a block pair thrown forward: the rate is imposed at t = 0 with the momentum kept
    blocks = (Block(1, R(1, 10), 1), Block(1, R(1, 10), 1))
    res = simulate_strokes(blocks, [TRIANGLE], [0, 1], [5, 5], (0, 4))
    imp = res.impulses[0]
    assert imp.t == 0 and res.tracks[0].v0[0] + res.tracks[1].v0[0] == 10
    assert res.tracks[1].v0[0] - res.tracks[0].v0[0] == TRIANGLE.rates[0]
    assert _energy(res) == 0
    with pytest.raises(ParameterError, match="must equal the stroke's"):
        simulate_strokes(blocks, [TRIANGLE], [0, 2], [0, 0], (0, 4))


def test_double_route_when_every_velocity_vanishes_at_once():
    """A smooth stroke whose rate crosses 0 while a block holds: both blocks come to rest.

    In doubles the other velocity is then a round-off residue; taken as a velocity it made
    the blocks stop and start forever (found by a random search); the route takes every
    velocity within round-off of the piece's velocity scale as a zero.
    """
    st = Stroke(
        (R(0), R(7, 6), R(5, 3), R(2)),
        (R(2), R(883, 480), R(47, 24), R(2)),
        (R(-1, 4), R(-1, 40), R(1, 2)),
        (R(27, 140), R(21, 20), R(-9, 4)),
        "rates",
    )
    blocks = (Block(R(1, 3), R(1, 5), R(4, 5)), Block(1, R(1, 5), R(2, 5)))
    m = _model(blocks, [st])
    a = simulate_model(m, periods=3, route="rational")
    b = simulate_model(m, periods=3, route="double")
    assert float(a.result.com_distance) == pytest.approx(b.result.com_distance, rel=1e-12)
    assert len(b.result.tracks[0]) <= 2 * len(a.result.tracks[0])


@settings(max_examples=30, deadline=None)
@given(
    n=st.integers(2, 4),
    data=st.data(),
)
def test_property_double_route_agrees_with_the_rational(n, data):
    ints = st.integers
    blocks = []
    for _ in range(n):
        ff = data.draw(ints(0, 5))
        fb = ff + (data.draw(ints(0, 8)) if ff else 0)
        blocks.append(Block(R(data.draw(ints(1, 6)), data.draw(ints(1, 3))), R(ff, 10), R(fb, 10)))
    strokes = []
    for _ in range(n - 1):
        cuts = sorted(data.draw(st.sets(ints(1, 11), min_size=1, max_size=3)))
        times = [R(0)] + [R(c, 6) for c in cuts] + [R(2)]
        if data.draw(st.booleans()):
            vals = [R(2)] + [R(2) + R(data.draw(ints(-4, 4)), 4) for _ in cuts] + [R(2)]
            strokes.append(Stroke.from_points(list(zip(times, vals, strict=True))))
        else:
            rs = [R(data.draw(ints(-4, 4)), 4) for _ in times]
            rs[-1] = rs[0]
            area = sum(
                (rs[j] + rs[j + 1]) * (times[j + 1] - times[j]) / 2 for j in range(len(times) - 1)
            )
            rs[1] -= area / ((times[2] - times[0]) / 2)  # zero mean (r_1 weighs both pieces)
            strokes.append(Stroke.from_rates(R(2), list(zip(times, rs, strict=True))))
    m = _model(blocks, strokes)
    a = simulate_model(m, periods=2, route="rational").report()
    b = simulate_model(m, periods=2, route="double").report()
    assert a["energy_balance_residual"] == 0
    try:
        q = simulate_model(m, periods=1, route="quasistatic").result
    except ParameterError as exc:
        assert "does not decide the motion" in str(exc)
    else:
        check_newton(q, m.blocks, strokes, massless=True)
        assert sum(q.actuator_work) == sum(q.dissipation)
    for key in ("X", "actuator_work", "dissipation"):
        assert b[key] == pytest.approx(a[key], rel=1e-9, abs=1e-9), key


def test_three_blocks_converge_to_the_inertia_free_route_at_first_order():
    """Three blocks, two strokes with different corners (a random search's case).

    Exact: with the masses scaled by eps, ``X(eps) - X_qs`` is ``C eps`` for small eps
    (the same ratio at 1/1000 and 1/10000; measured C = -107.79 here).
    """
    blocks = (
        Block(R(4, 3), R(1, 2), R(1, 2)),
        Block(R(1, 3), R(7, 10), R(11, 10)),
        Block(2, R(1, 2), R(13, 10)),
    )
    s0 = Stroke.from_points([(0, 2), (1, R(5, 2)), (R(5, 3), 3), (2, 2)])
    s1 = Stroke.from_points(
        [(0, 2), (R(1, 3), R(9, 4)), (R(1, 2), R(5, 4)), (R(3, 2), R(3, 2)), (2, 2)]
    )
    q = simulate_model(_model(blocks, [s0, s1]), route="quasistatic").result.com_distance
    errs = []
    for e in (R(1, 1000), R(1, 10000)):
        scaled = tuple(Block(b.mass * e, b.f_fw, b.f_bw) for b in blocks)
        run = simulate_model(_model(scaled, [s0, s1]), periods=3, route="rational")
        errs.append((run.result.com_distance - q) / e)
    assert errs[0] == errs[1] != 0


def test_the_work_is_bounded_before_simulating():
    # 2000 blocks whose strokes break at 2000 different times: one period is 4e6 block
    # pieces (breaks times blocks), within the segment bound, beyond the pieces'
    n = 2000
    strokes = [Stroke.from_points([(0, 1), (R(k + 1, n + 1), 2), (1, 1)]) for k in range(n - 1)]
    m = _model(tuple(Block(1, R(1, 10), 1) for _ in range(n)), strokes)
    with pytest.raises(ParameterError, match="block pieces.*fewer periods"):
        simulate_model(m, periods=1, route="double")
