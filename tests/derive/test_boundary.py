"""STEP 1 boundary conditions against the exact simulation."""

import pytest
import sympy as sp
from direct import t
from gaits import points, simulated_gait
from hypothesis import given

from wormsym.derive import boundary
from wormsym.model.symbols import T1, Tmin, v1


def _at(pcs, time, attr):
    for p in pcs:
        if sp.simplify(p.ta - time) <= 0 <= sp.simplify(p.tb - time):
            return sp.simplify(getattr(p, attr).subs(t, time))
    raise AssertionError(time)


@pytest.mark.slow
@given(points)
def test_boundary_by_direct_integration(p):
    """With the derived H, G, I end values the physics gives x2'(t2) = 0, x1'(t3) = 0,
    v(t4) = -v1 and v(t2 + Tmin) = 0."""
    _, pcs = simulated_gait(p)
    t2 = p[T1]
    t3 = t2 + p["T2"]
    t4 = t3 + p["T3"]
    assert _at(pcs, t2, "w2") == 0
    assert _at(pcs, t3, "w1") == 0
    assert (_at(pcs, t4, "w2") - _at(pcs, t4, "w1")) / 2 == -p[v1]
    tm = t2 + p[Tmin]
    assert _at(pcs, tm, "w2") - _at(pcs, tm, "w1") == 0


def test_constants_free_of_T1():
    b = boundary.derive()
    for c in (b.c1, b.c2, b.c3):
        assert not sp.cancel(c).has(T1)
    assert b.u_t4_minus_u1 == 0
