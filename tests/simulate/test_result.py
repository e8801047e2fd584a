"""wormsym.simulate.result: pieces, cases and the summary, on a motion solved by hand.

Block 1 starts at x1' = 1 under a constant actuator force f = 0.2 (so it is pushed
with -0.2) and f_fw = 0.5: it decelerates at 0.7, stops at t = 1/0.7 after 1/1.4 and
then sticks (the push is inside the static band); block 2 gets +0.2 < f_fw and never
moves. So d goes from 0 to -1/1.4, the work of f is 0.2 (0 - 1/1.4), the dissipation
0.5 / 1.4, and the kinetic energy drops by 1/2.
"""

import pytest

from wormsym.simulate import PiecewiseConstant, simulate
from wormsym.simulate.result import Piece, summary


@pytest.fixture(scope="module")
def result():
    return simulate((0.5, 1.0), PiecewiseConstant((0, 3), (0.2,)), (0, 0, 1.0, 0.0), t_span=(0, 3))


def test_summary_of_a_block_that_stops(result):
    s = summary(result, 3.0)
    stop = 1 / 0.7
    assert s["switch_times"] == pytest.approx([stop], rel=1e-14)
    assert s["E"] == pytest.approx(1 / 1.4, rel=1e-14)
    assert s["X"] == pytest.approx(1 / 2.8, rel=1e-14)
    assert s["V"] == pytest.approx(1 / 2.8 / 3, rel=1e-14)
    assert s["actuator_work"] == pytest.approx(-0.2 / 1.4, rel=1e-14)
    assert s["W"] == pytest.approx(-0.1 / 1.4, rel=1e-14)  # the paper's W: half of it
    assert s["dissipation"] == pytest.approx(0.5 / 1.4, rel=1e-14)
    assert s["kinetic_energy_change"] == pytest.approx(-0.5, rel=1e-14)
    assert s["period_error"] == pytest.approx(1 / 1.4, rel=1e-14)  # d changed by 1/1.4
    assert s["d_min"] == pytest.approx(-1 / 1.4, rel=1e-14) and s["d_max"] == 0
    assert s["route"] == "double"
    assert [m["regime"] for m in s["modes"]] == ["+0", "00"]
    assert [m["case"] for m in s["modes"]] == [None, None]  # a block sticks: no case


def test_sample_and_final_state(result):
    x1, x2, w1, w2 = result.final_state
    assert x1 == pytest.approx(1 / 1.4, rel=1e-14) and (x2, w1, w2) == (0, 0, 0)
    s = result.sample([0.5])
    assert s["x1dot"][0] == pytest.approx(1 - 0.7 * 0.5, rel=1e-14)
    assert s["x1"][0] == pytest.approx(0.5 - 0.35 * 0.25, rel=1e-14)


def test_piece_case_follows_table_one_and_edges():
    def piece(regime, sign_f, edge=(0, 0)):
        z = (0.0, 0.0, 0.0, 0.0)
        return Piece(0.0, 1.0, z, z, regime, sign_f, 0.0, 0.0, 0.0, lambda t: z, (), edge)

    assert piece((1, -1), 1).case == 1
    assert piece((1, 1), 1).case == 2
    assert piece((-1, 1), -1).case == 4
    assert piece((0, 1), -1).case is None
    # stuck exactly at the backward threshold: the boundary of the sliding case
    assert piece((0, 1), -1, edge=(-1, 0)).case == 4


@pytest.mark.parametrize("route", ["double", "ivp"])
def test_pieces_carry_their_force(route):
    """Piece.force: the force on the piece (the schedule's at its middle, every period)."""
    import math

    f = PiecewiseConstant((0, 0.1, 1.1, 2.1, 3.1, 4), (0.0, 0.8, 0.0, -0.8, 0.0), periodic=True)
    res = simulate((0.1, 1.0), f, (0, 0, 0, 0), periods=6, route=route)
    assert len(res.pieces) > 6 * 5
    for p in res.pieces:
        if p.t1 > p.t0:
            assert p.force == f((p.t0 + p.t1) / 2), (p.t0, p.t1)
    # the work on a piece is its force times the change of d = x2 - x1
    work = sum(p.force * ((p.y1[1] - p.y1[0]) - (p.y0[1] - p.y0[0])) for p in res.pieces)
    assert work == pytest.approx(res.actuator_work, rel=1e-12)
    z = (0.0, 0.0, 0.0, 0.0)
    assert math.isnan(Piece(0.0, 1.0, z, z, (0, 0), 0, 0.0, 0.0, 0.0, lambda t: z).force)
