"""E(T) and h against the exact simulation."""

import pytest
import sympy as sp
from direct import d_extrema, simulate
from gaits import (
    gait_integrals,
    gait_segments,
    initial_velocities,
    integrals_of_force,
    make_point,
    points,
    simulated_gait,
)
from hypothesis import given

from wormsym.derive import excursion
from wormsym.model.symbols import JH, JI, T1, JGa, JGb, L, T, Tmin, f_bw, f_fw
from wormsym.paper import printed

R = sp.Rational


def _J(p, segs=None):
    j = gait_integrals(p) if segs is None else integrals_of_force(p, segs)
    return {JH: j["J_H"], JGa: j["J_Ga"], JGb: j["J_Gb"], JI: j["J_I"]}


@pytest.mark.slow
@given(points)
def test_excursion_by_direct_integration(p):
    """E = max d - min d of the simulated period equals the derived E(T); the extrema
    are at t2 + Tmin and t5 + Tmin; E = L is the derived constraint on J_I - J_H."""
    segs, pcs = simulated_gait(p)
    (tlo, dlo), (thi, dhi) = d_extrema(pcs)
    assert tlo == p[T1] + p[Tmin]
    assert thi == tlo + p[T] / 2
    J = _J(p)
    e = excursion.derive()
    E_formula = e.E.subs(p.vals).subs(J)
    assert sp.simplify(E_formula - (dhi - dlo)) == 0
    vals = dict(p.vals)
    vals[L] = dhi - dlo
    assert sp.simplify(e.D_IH.subs(vals).subs(J) - (J[JI] - J[JH])) == 0


def test_h_printed_integrand_fails():
    """h from the paper's printed integrands (case-2 constant -alpha T1 - u1) gives a
    wrong E; the derived h gives the simulated E."""
    p = make_point(R(1), R(1, 4), R(3), R(10), R(1, 2), R(1, 4), R(1, 2), R(1, 8))
    assert p[Tmin] * 2 != p["T2"]
    segs = gait_segments(p)
    pcs = simulate(segs, p[f_fw], p[f_bw], initial_velocities(p))
    (_, dlo), (_, dhi) = d_extrema(pcs)
    J = _J(p, segs)
    structure = printed.E_STRUCTURE.subs(J)
    from wormsym.paper.register import as_primary

    h_printed = as_primary(printed.H_FUNCTION).subs(p.vals)
    h_derived = excursion.derive().h.subs(p.vals)
    E_printed = structure.subs(printed.h_sym, h_printed)
    E_derived = structure.subs(printed.h_sym, h_derived)
    assert sp.simplify(E_derived - (dhi - dlo)) == 0
    assert sp.simplify(E_printed - (dhi - dlo)) != 0
    # h_printed - h = (alpha - beta) T1 (2 Tmin - T2) = f_fw T1 (2 Tmin - T2)
    diff = sp.simplify(E_printed - E_derived)
    assert diff == 2 * p[f_fw] * p[T1] * (2 * p[Tmin] - p["T2"])
