"""wormsym.optimize.lobes: the lobe closed forms against the exact simulator, the search."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym.model.params import Constants
from wormsym.optimize import lobes
from wormsym.optimize.problem import Gait, Problem, admissible, measure
from wormsym.simulate import PiecewiseConstant, simulate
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


@pytest.mark.parametrize(("L", "m", "equal"), [(17.5, 2, True), (30.0, 1, True), (20.0, 1, False)])
def test_search_returns_closed_gaits_the_simulator_confirms(L, m, equal):
    gs = lobes.search(T, L, FB, FF, FU, m, equal, n_starts=3)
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
    gs = lobes.search(T, L, FB, FF, FU, 2, True, n_starts=3)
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
        g for g in lobes.search(T, L, FB, FF, FU, m, False, n_starts=2) if abs(g.E - L) <= 1e-9 * L
    ]
    eq = lobes.search(T, L, FB, FF, FU, m, True, n_starts=2, eq_lobes=(0,))
    assert am, "the E <= L search meets L at this point"
    assert eq and eq[0].V >= am[0].V * (1 - 1e-12)
    assert all(abs(g.E - L) <= 1e-9 * L for g in eq)
