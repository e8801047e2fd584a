"""wormsym.simulate.chain: the N-block exact simulator."""

from fractions import Fraction

from hypothesis import given
from hypothesis import strategies as st

from wormsym.model.crawler import Block
from wormsym.simulate import PiecewiseConstant, simulate_chain

R = Fraction


rationals = st.fractions(min_value=-4, max_value=4, max_denominator=6)
durations = st.fractions(min_value=R(1, 4), max_value=2, max_denominator=4)


@st.composite
def chains(draw):
    n = draw(st.integers(2, 5))
    blocks = []
    for _ in range(n):
        ff = draw(st.fractions(R(1, 10), 1, max_denominator=10))
        fb = ff + draw(st.fractions(0, 1, max_denominator=10))
        blocks.append(Block(draw(st.fractions(R(1, 2), 3, max_denominator=4)), ff, fb))
    forces = []
    for _ in range(n - 1):
        ds = draw(st.lists(durations, min_size=1, max_size=5))
        vals = draw(st.lists(rationals, min_size=len(ds), max_size=len(ds)))
        br = [R(0)]
        for d in ds:
            br.append(br[-1] + d)
        forces.append(PiecewiseConstant(tuple(br), tuple(vals), periodic=True))
    v0 = draw(st.lists(rationals, min_size=n, max_size=n))
    return blocks, forces, v0


@given(chains(), st.fractions(1, 8, max_denominator=3))
def test_exact_balances_on_rational_chains(chain, span):
    """Energy: sum of actuator work = sum of dissipation + change of kinetic energy;
    momentum: the actuators are internal, so sum m_i dv_i = the friction impulse --
    both as exact rational equalities."""
    blocks, forces, v0 = chain
    n = len(blocks)
    r = simulate_chain(blocks, forces, list(range(n)), v0, (0, span))
    W, D = r.actuator_work, r.dissipation
    assert all(isinstance(x, Fraction) for x in (*W, *D))
    assert sum(W) == sum(D) + r.kinetic_energy_change
    impulse = 0
    for b, tr in zip(r.blocks, r.tracks, strict=True):
        for t0, t1, s, fl, fr in zip(tr.t0, tr.t1, tr.state, tr.fl, tr.fr, strict=True):
            # friction on the block: -f_fw forward, +f_bw backward, -(applied) when stuck
            fric = b.f_fw if s > 0 else (-b.f_bw if s < 0 else fl - fr)
            impulse -= fric * (t1 - t0)
    (_, va), (_, vb) = r.initial_state, r.final_state
    dp = sum(b.mass * (w1 - w0) for b, w0, w1 in zip(r.blocks, va, vb, strict=True))
    assert dp == impulse
    # per block: dissipation >= 0, a stuck block does not move, velocities never
    # change sign inside a piece
    for tr in r.tracks:
        for s, x0, x1, w0, w1 in zip(tr.state, tr.x0, tr.x1, tr.v0, tr.v1, strict=True):
            if s == 0:
                assert x0 == x1 and w0 == w1 == 0
            else:
                assert s * w0 >= 0 and s * w1 >= 0
    assert all(d >= 0 for d in D)


def test_stuck_blocks_are_decided_independently():
    """Three blocks at rest: equal actuator forces leave the middle block with zero net
    push (stuck) while the end blocks break away -- no coupling through the stuck one."""
    blocks = [Block(1, R(1, 10), 1)] * 3
    f = PiecewiseConstant((0, 1), (R(3, 2),))
    r = simulate_chain(blocks, [f, f], [0, 1, 2], [0, 0, 0], (0, 1))
    assert [m["state"] for m in r.modes(1)] == ["stuck"]
    assert r.modes(0)[0]["state"] == "backward"  # -3/2 < -f_bw
    assert r.modes(2)[0]["state"] == "forward"
    x, v = r.final_state
    assert v == [R(-1, 2), 0, R(7, 5)] and x[1] == 1
    # exactly at a threshold: the rear block pushed with -f_bw stays (a stick)
    r = simulate_chain(blocks, [PiecewiseConstant((0, 1), (1,)), f], [0, 1, 2], [0, 0, 0], (0, 1))
    assert r.tracks[0].state == [0] and r.tracks[0].edge == [-1]
