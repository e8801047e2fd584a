"""The block wave through the generic schedule route (wormsym.derive.wave).

Expected values: ``X`` from the work-energy balance of one block (pushed with ``A`` for
``tau`` from rest, then braked by ``A/(N-1) + f_fw`` to rest: distance
``(A - f_fw) tau^2 / (2 m) * (A + a) / (a + f_fw)``, ``a = A/(N-1)``); the work per
distance from the friction law (no block slides backward: ``N f_fw``); every other value
from the exact simulation of the same model (``wormsym.simulate.chain``), which shares no
code with the symbolic route.
"""

from fractions import Fraction

import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from wormsym.derive import wave
from wormsym.model.params import ParameterError

F = Fraction
A, tau, m, f_fw, f_bw = wave.A, wave.tau, wave.m, wave.f_fw, wave.f_bw


def zero(e):
    return sp.cancel(sp.together(e)) == 0


@pytest.mark.parametrize("n", [2, 3, *(pytest.param(n, marks=pytest.mark.slow) for n in (4, 5, 6))])
def test_closed_forms_by_hand_and_by_simulation(n):
    d = wave.derive(n)
    a = A / (n - 1)
    assert zero(d.X - (A - f_fw) * tau**2 / (2 * m) * (A + a) / (a + f_fw))
    assert zero(d.V - d.X / (n * tau))
    assert zero(d.work_per_distance - n * f_fw)
    assert len(d.E) == n - 1 and all(zero(e - d.E[0]) for e in d.E)  # shifted motions
    assert not d.failed_conditions()
    c = wave.compare(n)
    assert c.periodic and c.period_error == 0
    assert c.equal, (c.closed, c.simulated)
    assert c.closed["X"] > 0 and c.closed["E"][0] > 0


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
    c = wave.compare(3, pt)
    assert c.periodic and c.equal, (pt, c.closed, c.simulated)


def test_outside_the_region_is_refused():
    d = wave.derive(3)
    far = wave.WavePoint(push=F(3))  # A/(N-1) = 3/2 > f_bw: the held blocks slide back
    assert d.failed_conditions(far)
    with pytest.raises(ParameterError, match="does not occur"):
        d.at(far)


@pytest.mark.slow
def test_degenerate_point_is_refused():
    # N = 6, A = 1/2: a pushed block stops exactly at a slot boundary
    with pytest.raises(ParameterError, match="degenerate"):
        wave.derive(6, wave.WavePoint(push=F(1, 2)))


def test_bad_n():
    with pytest.raises(ParameterError, match="N >= 2"):
        wave.derive(1)
