"""wormsym.simulate.exact: the two-block exact route -- static friction band, stopping."""

import pytest

from wormsym.simulate import PiecewiseConstant, simulate


def test_static_friction_band():
    fr = (0.5, 1.0)
    # block 1 is pushed with -f: f = 0.9 -> push -0.9 within [-1, 0.5]: stays; block 2 gets
    # +0.9 > 0.5: breaks away forward
    r = simulate(fr, PiecewiseConstant((0, 1), (0.9,)), (0, 0, 0, 0), t_span=(0, 1))
    x1, x2, w1, w2 = r.final_state
    assert (x1, w1) == (0.0, 0.0)
    assert w2 == pytest.approx(0.4) and x2 == pytest.approx(0.2)
    # exactly at the threshold: sticks
    r = simulate(fr, PiecewiseConstant((0, 1), (0.5,)), (0, 0, 0, 0), t_span=(0, 1))
    assert r.final_state == (0.0, 0.0, 0.0, 0.0)
    assert r.modes()[0]["regime"] == "00"
    # f = -1.2: block 1 gets +1.2 > 0.5 -> forward; block 2 gets -1.2 < -1 -> backward
    r = simulate(fr, PiecewiseConstant((0, 1), (-1.2,)), (0, 0, 0, 0), t_span=(0, 1))
    assert r.modes()[0]["regime"] == "+-"
    assert r.final_state[2] == pytest.approx(0.7) and r.final_state[3] == pytest.approx(-0.2)


def test_block_stops_and_sticks():
    """A sliding block decelerates to rest and stays there when the push is in the band."""
    fr = (0.5, 1.0)
    r = simulate(fr, PiecewiseConstant((0, 3), (0.2,)), (0, 0, 1.0, 0.0), t_span=(0, 3))
    # block 1: push -0.2, friction -0.5 -> a = -0.7, stops at t = 1/0.7, then sticks
    assert r.switch_times()[0] == pytest.approx(1 / 0.7, rel=1e-15)
    assert r.final_state[2] == 0.0
    assert r.final_state[0] == pytest.approx(0.5 / 0.7, rel=1e-14)
