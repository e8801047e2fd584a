"""wormsym.paper.beyond: the results beyond the paper against the exact simulator.

Expected values come from the closed forms of the derive layer (checked there against
the paper and by hand) and, for the wave's distance, from the work-energy balance of one
block; the simulator shares no code with the symbolic routes.
"""

from fractions import Fraction

import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from wormsym.derive import extensions as ext
from wormsym.derive import wave
from wormsym.model.params import ParameterError
from wormsym.paper import beyond

F = Fraction
R = sp.Rational


def _point(mass2, tmax=2):
    return [1, mass2, R(1, 10), 1, R(1, 10), 1, 10, R(1, 3), R(1, 3), 2, tmax, 3, -4]


@pytest.mark.slow
@pytest.mark.parametrize("mass2", [R(9, 10), R(3, 2)])
def test_simulate_design_exact_repeats_at_the_periodic_tmax(mass2):
    tm = ext.periodic_tmax_exact(_point(mass2))
    r = beyond.simulate_design_exact(_point(mass2, tm))
    assert r.period_error == 0
    x0, x1 = r.final_state[0]
    assert x0 == x1 and x0 > 0  # from x = (0, 0): both blocks advance equally


@pytest.mark.slow
def test_mass_ratio_sweep_with_and_without_periodic_d():
    plain = beyond.mass_ratio_sweep([0.8, 1.3, 2.0])
    tuned = beyond.mass_ratio_sweep([0.8, 1.3, 2.0], periodic_d=True)
    assert [r.conditions_hold for r in plain] == [True, True, False]
    for r in plain[:2]:
        assert r.relative_error < 1e-12 and r.period_error > 0.1  # as designed: d drifts
    for r in tuned[:2]:
        assert r.tuned and r.conditions_hold
        assert r.period_error < 1e-12 and r.relative_error < 1e-12
    assert not tuned[2].tuned and tuned[2].Tmax == 2.0  # none found: the point's T_max kept
    with pytest.raises(ParameterError, match="no T_max in"):
        ext.periodic_tmax([float(v) for v in _point(2)])


@pytest.mark.parametrize("n", [2, 3, *(pytest.param(n, marks=pytest.mark.slow) for n in (4, 5, 6))])
def test_wave_closed_forms_against_exact_simulation(n):
    c = beyond.compare_wave(n)
    assert c.periodic and c.period_error == 0
    assert c.equal, (c.closed, c.simulated)
    assert c.closed["X"] > 0 and c.closed["E"][0] > 0
    # the simulated values equal the closed forms of the derivation checked by hand in
    # tests/derive/test_wave.py: X = (A - f_fw) tau^2 / (2 m) (A + a) / (a + f_fw)
    pt = c.point
    a = pt.push / (n - 1)
    want = (pt.push - pt.f_fw) * pt.slot**2 / (2 * pt.mass) * (pt.push + a) / (a + pt.f_fw)
    assert c.simulated["X"] == want


@pytest.mark.slow
@given(
    push=st.fractions(F(1, 2), F(9, 10), max_denominator=50),
    slot=st.fractions(F(1, 2), F(2), max_denominator=16),
    mass=st.fractions(F(1, 2), F(2), max_denominator=16),
    ff=st.fractions(F(1, 20), F(3, 20), max_denominator=40),
)
def test_three_blocks_at_random_points_in_the_region(push, slot, mass, ff):
    """Wherever the derivation's conditions hold, closed forms = exact simulation."""
    pt = wave.WavePoint(mass=mass, f_fw=ff, f_bw=F(1), push=push, slot=slot)
    d = wave.derive(3)
    if d.failed_conditions(pt):
        with pytest.raises(ParameterError, match="does not occur"):
            d.at(pt)
        return
    c = beyond.compare_wave(3, pt)
    assert c.periodic and c.equal, (pt, c.closed, c.simulated)
