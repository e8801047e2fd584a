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

from wormsym.derive import wave
from wormsym.model.params import ParameterError

F = Fraction
A, tau, m, f_fw, f_bw = wave.A, wave.tau, wave.m, wave.f_fw, wave.f_bw


def zero(e):
    return sp.cancel(sp.together(e)) == 0


@pytest.mark.parametrize("n", [2, 3, *(pytest.param(n, marks=pytest.mark.slow) for n in (4, 5, 6))])
def test_closed_forms_by_hand(n):
    d = wave.derive(n)
    a = A / (n - 1)
    assert zero(d.X - (A - f_fw) * tau**2 / (2 * m) * (A + a) / (a + f_fw))
    assert zero(d.V - d.X / (n * tau))
    assert zero(d.work_per_distance - n * f_fw)
    assert len(d.E) == n - 1 and all(zero(e - d.E[0]) for e in d.E)  # shifted motions
    assert not d.failed_conditions()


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
