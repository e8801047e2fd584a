"""wormsym.optimize.lobes: the lobe closed forms against the exact simulator, the search."""

from __future__ import annotations

import math
from fractions import Fraction as Fr

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym.model.params import Constants
from wormsym.optimize import lobes, optimize
from wormsym.optimize.problem import Gait, Problem, admissible, measure
from wormsym.simulate import Block, PiecewiseConstant, simulate, simulate_chain
from wormsym.simulate.result import summary

T, FB, FF, FU = 10.0, 1.0, 0.1, 5.0


def simulate_lobes(g: lobes.LobeGait):
    """One period of the lobe gait's force from its start state, by the exact simulator."""
    segs, state0 = lobes.to_segments(g, FU, FB)
    br = np.concatenate([[0.0], np.cumsum([d for d, _ in segs])])
    force = PiecewiseConstant(tuple(br), tuple(f for _, f in segs), periodic=True)
    r = simulate((FF, FB), force, (0.0, 0.0, *state0), periods=1)
    return r, summary(r, float(br[-1]))


@given(
    u0=st.floats(0.5, 12.0),
    s=st.lists(st.floats(0.0, 1.5), min_size=4, max_size=4),
    tc=st.lists(st.floats(0.0, 2.0), min_size=4, max_size=4),
)
@settings(max_examples=40, deadline=None)
def test_closed_forms_match_the_exact_simulation(u0, s, tc):
    """Any lobe sequence (closed or not): the closed-form advance, moves and end state equal
    the exact simulation of its force (unit masses, F = f_u, c = f_bw)."""
    # arcs shorter than 1e-6 are set to 0 (to_segments merges sub-1e-12 arcs into their
    # neighbour, which for a vanishing hold is a vanishing backward slide)
    arcs = [0.0 if v < 1e-6 else v for pair in zip(s, tc, strict=True) for v in pair]
    x = np.array([u0] + arcs)
    g = lobes.evaluate(x, 2, T, FU, FB, FF)
    if min(lb.u_out for lb in g.lobes) <= 0:
        return  # the blocks stop gliding: outside the family
    r, smp = simulate_lobes(g)
    tot = sum(lb.duration for lb in g.lobes)
    x1, x2, w1, w2 = r.final_state
    assert (x1 + x2) / 2 == pytest.approx(g.V * T, rel=1e-9, abs=1e-9)
    assert (w1 + w2) / 2 == pytest.approx(g.lobes[-1].u_out, rel=1e-9, abs=1e-9)
    assert abs(w2 - w1) <= 1e-9 * max(1.0, u0)  # v = 0 at the end of every lobe
    d = np.concatenate([[0.0], np.cumsum([lb.e * (-1) ** j for j, lb in enumerate(g.lobes)])])
    assert x2 - x1 == pytest.approx(d[-1], rel=1e-9, abs=1e-9)
    assert smp["E"] == pytest.approx(d.max() - d.min(), rel=1e-9, abs=1e-9)
    assert r.t1 == pytest.approx(tot, rel=1e-12)
    # the rear block never slides backward: the hold keeps it at rest (c <= f_bw)
    assert all(min(p.regime) >= 0 for p in r.pieces)


@given(
    u0=st.floats(0.5, 12.0),
    p=st.lists(st.floats(-0.8, 1.5), min_size=4, max_size=4),
    tc=st.lists(st.floats(0.0, 2.0), min_size=4, max_size=4),
)
@settings(max_examples=40, deadline=None)
def test_cut_lobes_match_the_exact_simulation(u0, p, tc):
    """Lobes with their first arc cut (``p < 0``): closed forms equal the exact simulation,
    and no block stops in a cut lobe (both slide forward throughout)."""
    arcs = [0.0 if abs(v) < 1e-6 else v for pair in zip(p, tc, strict=True) for v in pair]
    x = np.array([u0] + arcs)
    g = lobes.evaluate(x, 2, T, FU, FB, FF)
    if min(lb.u_out for lb in g.lobes) <= 0 or min(lb.durations[0] for lb in g.lobes) < 1e-6:
        return  # outside the family, or a cut that ate the whole arc
    r, smp = simulate_lobes(g)
    x1, x2, w1, w2 = r.final_state
    assert (x1 + x2) / 2 == pytest.approx(g.V * T, rel=1e-9, abs=1e-9)
    assert (w1 + w2) / 2 == pytest.approx(g.lobes[-1].u_out, rel=1e-9, abs=1e-9)
    d = np.concatenate([[0.0], np.cumsum([lb.e * (-1) ** j for j, lb in enumerate(g.lobes)])])
    assert x2 - x1 == pytest.approx(d[-1], rel=1e-9, abs=1e-9)
    assert smp["E"] == pytest.approx(d.max() - d.min(), rel=1e-9, abs=1e-9)
    assert all(min(q.regime) >= 0 for q in r.pieces)


def test_a_cut_lobe_has_no_hold():
    with pytest.raises(ValueError, match="no hold"):
        lobes.lobe(5.0, 0.1, 0.0, FU, FB, FF, cut=0.2)
    lb = lobes.lobe(5.0, 0.0, 0.0, FU, FB, FF, cut=0.2)
    t1, s, t3, _ = lb.durations
    assert s == 0 and t3 == pytest.approx(t1) and lb.e == pytest.approx(2 * FU * t1 * t1)


@pytest.mark.parametrize(("m", "count"), [(1, 2), (2, 5), (3, 13), (4, 35)])
def test_patterns_are_one_per_rotation_class(m, count):
    """Binary necklaces of length 2m (Burnside's count), without the all-small one."""
    pats = lobes.patterns(m)
    assert len(pats) == count
    classes = {min(q[r:] + q[:r] for r in range(2 * m)) for q in pats}
    assert len(classes) == count and all(any(q) for q in pats)
    assert [sum(q) for q in pats] == sorted(sum(q) for q in pats)  # fewest full first


@pytest.mark.parametrize(("L", "m", "equal"), [(17.5, 2, True), (30.0, 1, True), (20.0, 1, False)])
def test_search_returns_closed_gaits_the_simulator_confirms(L, m, equal):
    gs = lobes.search(T, L, FB, FF, FU, m, equal, lobes.SearchOptions(n_starts=3))
    assert gs, "no closed lobe gait found"
    prob = Problem("speed", "equal" if equal else "at-most", Constants(T, FB, FF, FU, L))
    for lg in gs[:2]:
        segs, st0 = lobes.to_segments(lg, FU, FB)
        g = measure(Gait(segs, st0, "lobes"), prob)
        assert admissible(g, prob)
        assert g.V == pytest.approx(lg.V, rel=1e-9)
        assert g.E == pytest.approx(lg.E, rel=1e-9)
        assert g.P_u == pytest.approx(FF / T, rel=1e-9)  # no backward sliding: the floor


def test_unequal_lobes_reach_what_equal_strokes_cannot():
    """At L = 17.5 two equal strokes cannot reach E = L (kappa (T/2)^2/4 = 16.4 < L); two
    unequal lobe pairs can, and move faster than the best one-stroke gait (the relay gait on
    E = L, computed here by bisection on its closed form's excursion)."""
    from wormsym.optimize.relay import relay

    L = 17.5
    gs = lobes.search(T, L, FB, FF, FU, 2, True, lobes.SearchOptions(n_starts=3))
    assert gs and abs(gs[0].E - L) <= 1e-9 * L
    durs = sorted(lb.duration for lb in gs[0].lobes)
    assert durs[-1] - durs[0] > 0.02 * T  # unequal
    lo, hi = FF * (1 + 1e-9), FB
    for _ in range(200):
        c = (lo + hi) / 2
        lo, hi = (c, hi) if relay(T, FB, FF, FU, c).E < L else (lo, c)
    one_stroke = relay(T, FB, FF, FU, (lo + hi) / 2)
    assert gs[0].V > 1.05 * one_stroke.X / T


def test_to_segments_merges_vanished_arcs():
    x = np.array([6.6, 0.9, 0.0, 0.9, 1.4])  # the first lobe has no coast
    g = lobes.evaluate(x, 1, T, FU, FB, FF)
    segs, _ = lobes.to_segments(g, FU, FB)
    assert all(d > 0 for d, _ in segs)
    assert all(a[1] != b[1] for a, b in zip(segs, segs[1:], strict=False))
    assert sum(d for d, _ in segs) == pytest.approx(sum(lb.duration for lb in g.lobes))


@pytest.mark.parametrize("L", [5.0, 20.0])
def test_equal_search_keeps_every_gait_the_at_most_search_finds_with_E_equal_L(L):
    """A lobe gait with ``E = L`` found by the ``E <= L`` search is admissible for ``E = L``:
    the ``E = L`` search (same starts) returns one at least as fast. At ``L = 5`` the
    pinned-lobe formulation alone stalled below the 6-lobe gait (V 2.8529 against 2.8576)."""
    m = 3 if L == 5.0 else 1
    am = [
        g
        for g in lobes.search(T, L, FB, FF, FU, m, False, lobes.SearchOptions(n_starts=2))
        if abs(g.E - L) <= 1e-9 * L
    ]
    eq = lobes.search(T, L, FB, FF, FU, m, True, lobes.SearchOptions(n_starts=2, eq_lobes=(0,)))
    assert am, "the E <= L search meets L at this point"
    assert eq and eq[0].V >= am[0].V * (1 - 1e-12)
    assert all(abs(g.E - L) <= 1e-9 * L for g in eq)


# A four-lobe gait at the paper's constants, L = 20, E = L (two full lobes of 20, two
# small lobes of 10.32; one small lobe is *cut*: its first arc ends before the block stops,
# the other holds for 0.0139). Found by lobes.search with cut lobes; its closure equations
# (both full moves L, the small moves equal, u periodic, durations T: five equations in
# u0 and the four holds/cut) solved to 60 digits with mpmath, then written as the force
# below: (duration, force) per segment, from v = 0 with both blocks at u0.
COUNTER_SEGMENTS = (
    ("0.9699896014306441431755321374434565441288", 5),
    ("0.9590607882978337848511811177388760609955", 1),
    ("2.071186416426370948651251839294030175722", -5),
    ("0.8451988599443151418950191502650649312822", -1),
    ("2.106841186615887802604422732450250322337", 5),
    ("2.024219963611343182894445370393377760676", -5),
    ("0.01392216993966925507198155017787718954045", -1),
    ("1.009581013733935740856166102237067015318", 5),
)
COUNTER_U0 = "4.946946967296285130195213900961628375057"


def counterexample_speed() -> float:
    """``V`` of the four-lobe gait, verified in exact rational arithmetic.

    The exact event simulator (Fractions, no tolerance) runs one period from ``(u0, u0)``;
    the checks: velocities and ``d`` periodic to 1e-30, ``E = 20`` to 1e-30, ``|f| <= f_u``,
    no block ever slides backward (``P_u`` at the floor ``f_fw / T``). Returns ``V`` rounded
    down to 1e-12.
    """
    durs = [Fr(a) for a, _ in COUNTER_SEGMENTS]
    durs[-1] = 10 - sum(durs[:-1])  # the period exactly T = 10 (the change is 5e-41)
    br = [Fr(0)]
    for d in durs:
        br.append(br[-1] + d)
    vals = tuple(Fr(f) for _, f in COUNTER_SEGMENTS)
    assert max(abs(f) for f in vals) <= 5
    force = PiecewiseConstant(tuple(br), vals, periodic=True)
    u0 = Fr(COUNTER_U0)
    r = simulate_chain([Block(1, Fr(1, 10), 1)] * 2, [force], [0, 0], [u0, u0], (0, 10))
    assert r.exact
    (_, v0), (x1, v1) = r.initial_state, r.final_state
    tiny = Fr(1, 10**30)
    assert all(abs(b - a) <= tiny for a, b in zip(v0, v1, strict=True))
    assert abs(x1[1] - x1[0]) <= tiny  # d returns (it starts at 0)
    ext = r.excursion_extrema(0)
    assert abs(ext["d_max"] - ext["d_min"] - 20) <= tiny
    assert all(m["state"] in ("forward", "stuck") for i in (0, 1) for m in r.modes(i))
    X = r.com_distance
    # P_u = (W / 2) / (T X) at the floor f_fw / T: every friction loss is forward sliding
    assert abs(r.actuator_work[0] / 2 / (10 * X) - Fr(1, 100)) <= tiny
    return math.floor(float(X / 10) * 1e12) / 1e12


def test_the_four_lobe_counterexample_verifies_exactly():
    """The gait beats the relay gait at L = 20 (V = X/T of the relay: its closed form)."""
    from wormsym.optimize.relay import relay

    V = counterexample_speed()
    lo, hi = FF * (1 + 1e-9), FB
    for _ in range(200):
        c = (lo + hi) / 2
        lo, hi = (c, hi) if relay(T, FB, FF, FU, c).E < 20.0 else (lo, c)
    assert V > 1.001 * relay(T, FB, FF, FU, (lo + hi) / 2).X / T
    assert V <= Problem("speed", "equal", Constants(T, FB, FF, FU, 20.0)).bound()


@pytest.mark.slow
def test_lobe_search_meets_the_counterexample():
    """The lobe search at two pairs, with cut lobes, reaches the verified V (to 1e-9)."""
    V = counterexample_speed()
    gs = lobes.search(T, 20.0, FB, FF, FU, 2, True, lobes.SearchOptions(n_starts=6, cut=True))
    assert gs and gs[0].V >= V - 1e-9


@pytest.mark.slow
@pytest.mark.parametrize("fast", [True, False])
def test_optimize_meets_the_counterexample(fast):
    """``optimize`` meets the verified V within 2e-5 relative (the fast mode's patterns
    converge to 5.157928, 1.6e-5 below): fast in both variants, full in ``equal`` (the
    gait's own; a full at-most search costs 25 s more of CI and runs the same patterns)."""
    V = counterexample_speed()
    for exc in ("equal", "at-most") if fast else ("equal",):
        r = optimize(Problem("speed", exc, Constants(T, FB, FF, FU, 20.0)), fast=fast)
        assert r.value >= V * (1 - 2e-5)
