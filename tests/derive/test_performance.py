"""STEP 2: X, V, the work and the energy balance against the exact simulation."""

import pytest
import sympy as sp
from direct import d_extrema, integral
from gaits import gait_integrals, points, simulated_gait
from hypothesis import given

from wormsym.derive import performance
from wormsym.model.symbols import JH, JI, JGa, JGb, L, T, f_bw, f_fw


def _sim(p):
    return simulated_gait(p)


def _dissipation(p, pcs):
    """Friction power |f_i x_i'| summed over both blocks (static friction does no work)."""

    def power(piece):
        out = 0
        for w, reg in ((piece.w1, piece.regime[0]), (piece.w2, piece.regime[1])):
            if reg == "+":
                out += p[f_fw] * w
            elif reg == "-":
                out += -p[f_bw] * w
        return out

    return integral(pcs, power)


@pytest.mark.slow
@given(points)
def test_X_by_direct_integration(p):
    _, pcs = _sim(p)
    X = integral(pcs, lambda q: (q.w1 + q.w2) / 2)
    pf = performance.derive()
    assert pf.X.subs(p.vals) == X
    assert pf.V.subs(p.vals) == X / p[T]


@pytest.mark.slow
@given(points)
def test_work_by_direct_integration(p):
    """The paper's W = int f v dt over a period equals the derived W_{T,T1} (with the
    integrals of H and I of the force used), and W_{T,T1} under E(T) = L (with L the
    simulated excursion)."""
    segs, pcs = _sim(p)
    W = integral(pcs, lambda q: q.f * (q.w2 - q.w1) / 2)
    j = gait_integrals(p)
    J = {JH: j["J_H"], JGa: j["J_Ga"], JGb: j["J_Gb"], JI: j["J_I"]}
    pf = performance.derive()
    assert sp.simplify(pf.W_T.subs(p.vals).subs(J) - W) == 0
    (_, dlo), (_, dhi) = d_extrema(pcs)
    vals = dict(p.vals)
    vals[L] = dhi - dlo
    assert sp.simplify(pf.W_T_L.subs(vals).subs(J) - W) == 0


@pytest.mark.slow
@given(points)
def test_energy_balance(p):
    """Physics: actuator work int f (x2' - x1') = friction dissipation over a period (the
    kinetic energy returns). Derived: the dissipation on [t1, t4] (dissipation_half, with
    the integrals J of the force used) is the simulated one, and the paper's W is half
    the simulated dissipation of the period."""
    _, pcs = _sim(p)
    mech = integral(pcs, lambda q: q.f * (q.w2 - q.w1))
    D = _dissipation(p, pcs)
    assert sp.simplify(mech - D) == 0
    pf = performance.derive()
    assert pf.energy_balance == 0
    half = [q for q in pcs if q.tb <= p[T] / 2]
    assert half[-1].tb == p[T] / 2
    j = gait_integrals(p)
    J = {JH: j["J_H"], JGa: j["J_Ga"], JGb: j["J_Gb"], JI: j["J_I"]}
    assert sp.simplify(pf.dissipation_half.subs(p.vals).subs(J) - _dissipation(p, half)) == 0
    assert sp.simplify(pf.W_T.subs(p.vals).subs(J) - D / 2) == 0
