"""Periodic gait: T2, T3 against an exact simulation of the two-block equations."""

import pytest
import sympy as sp
from direct import merged_modes, t
from gaits import initial_velocities, points, simulated_gait
from hypothesis import given
from hypothesis import strategies as st

from wormsym.derive import gait
from wormsym.model.symbols import T1, T, f_bw, f_fw, rho, to_primary
from wormsym.paper import printed

R = sp.Rational


@pytest.mark.slow
@given(points)
def test_T3_from_sequence(p):
    """The simulated modes are 1..6 with durations T1, T2, T3, T1, T2, T3, and periodic."""
    _, pcs = simulated_gait(p)
    modes = merged_modes(pcs)
    assert [m for m, _ in modes] == [1, 2, 3, 4, 5, 6]
    durs = [d for _, d in modes]
    assert durs == [p[T1], p["T2"], p["T3"]] * 2
    end = pcs[-1]
    assert (end.w1.subs(t, end.tb), end.w2.subs(t, end.tb)) == initial_velocities(p)


def test_T2_ratio_matches_paper_claim():
    r = gait.derive()
    assert sp.cancel(r.T2_over_T1_plus_T3 - to_primary(printed.T2_CLAIM_RATIO)) == 0
    assert r.mirror_ok


@given(st.fractions(min_value=R(1, 100), max_value=R(99, 100)))
def test_T2_printed_is_infeasible(r):
    """eqn_T2 as printed exceeds T/2, so T1 + T3 = T/2 - T2 < 0: no gait."""
    val = printed.T2_PRINTED.subs({rho: sp.Rational(r.numerator, r.denominator), T: 1})
    assert val > R(1, 2)
    derived = gait.derive().T2.subs({f_fw: sp.Rational(r.numerator, r.denominator), f_bw: 1, T: 1})
    assert 0 < derived < R(1, 2)
