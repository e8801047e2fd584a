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


# -- the costs: positive and absolute actuator work on the three routes ------------------


@given(chains(), st.fractions(1, 6, max_denominator=3))
def test_positive_and_absolute_work_agree_on_the_three_routes(chain, span):
    """Random chains: the rational route's positive and absolute work (exact, one root of
    the linear power per piece) satisfy ``|W| <= W_abs = 2 W_pos - W`` and ``W_pos >= max(W,
    0)`` exactly; the double route matches them to 1e-9 and the ODE route to 1e-6."""
    from wormsym.simulate.ivp import simulate_chain_ivp

    blocks, forces, v0 = chain
    n = len(blocks)
    r = simulate_chain(blocks, forces, list(range(n)), v0, (0, span))
    W, P, A = r.actuator_work, r.actuator_work_positive, r.actuator_work_absolute
    assert all(isinstance(x, Fraction) for x in (*P, *A))
    for w, p, a in zip(W, P, A, strict=True):
        assert a == 2 * p - w and p >= max(w, 0) and a >= abs(w) and a >= p
    fblocks = [Block(float(b.mass), float(b.f_fw), float(b.f_bw)) for b in blocks]
    ff = [f.as_float() for f in forces]
    x0, w0 = [float(i) for i in range(n)], [float(v) for v in v0]
    d = simulate_chain(fblocks, ff, x0, w0, (0.0, float(span)), exact=False)
    o = simulate_chain_ivp(fblocks, ff, x0, w0, (0.0, float(span)))
    for route, tol in ((d, 1e-9), (o, 1e-6)):
        for k in ("actuator_work_positive", "actuator_work_absolute"):
            exact = getattr(r, k)
            got = getattr(route, k)
            for x, y in zip(exact, got, strict=True):
                assert abs(float(x) - y) <= tol * (1 + abs(float(x))), (k, x, y)


def test_positive_work_by_hand():
    """Two unit blocks (f_fw = 1/10, f_bw = 1) from rest, f = 1/2 on [0, 1], -2 on [1, 2].

    By hand: on [0, 1] block 1 holds (-1/2 in [-1, 1/10]), block 2 accelerates at 2/5.
    On [1, 2] block 1 slides forward at 19/10; block 2 brakes at -21/10 until it stops at
    s = t - 1 = 4/21, then slides backward at -1. The power -2 (v2 - v1) is negative
    until v2 = v1 (s = 1/10, inside the braking piece) and positive after. SymPy
    integrates that motion; the simulator's rational results must equal it exactly."""
    import sympy as sp

    t, s = sp.symbols("t s")
    R_ = sp.Rational
    v2a = R_(2, 5) * t  # on [0, 1]
    v1b = R_(19, 10) * s  # on s in [0, 1]
    v2b = sp.Piecewise((R_(2, 5) - R_(21, 10) * s, s <= R_(4, 21)), (-(s - R_(4, 21)), True))
    p_a = R_(1, 2) * v2a
    p_b = -2 * (v2b - v1b)
    net = sp.integrate(p_a, (t, 0, 1)) + sp.integrate(p_b, (s, 0, 1))
    pos = sp.integrate(p_a, (t, 0, 1)) + sp.integrate(p_b, (s, R_(1, 10), 1))
    ab = sp.integrate(p_a, (t, 0, 1)) + sp.integrate(sp.Abs(p_b), (s, 0, 1))
    blocks = [Block(1, R(1, 10), 1)] * 2
    f = PiecewiseConstant((0, 1, 2), (R(1, 2), -2))
    r = simulate_chain(blocks, [f], [0, 1], [0, 0], (0, 2))
    assert r.actuator_work == [R(str(sp.nsimplify(net)))]
    assert r.actuator_work_positive == [R(str(pos))]
    assert r.actuator_work_absolute == [R(str(ab))]
    assert r.actuator_work_positive[0] > r.actuator_work[0]  # the root inside a piece counts
