"""wormsym.paper.checks: the discretised LP of case 2 reproduces the bang-bang G."""

import numpy as np
import pytest
from gaits import R, make_point

from wormsym.derive import optimal
from wormsym.model.symbols import Tmin, f_bw, f_u
from wormsym.paper import checks


def _J_direct(edges, F, Tm):
    """int_0^Tm G - int_Tm^T2 G, G(Tm), G(T2) for G' = F piecewise constant on edges
    (G is linear on each piece: the trapezoid rule is exact)."""
    G = np.concatenate([[0.0], np.cumsum(F * np.diff(edges))])
    pieces = np.diff(edges) * (G[:-1] + G[1:]) / 2
    k = int(np.argmin(np.abs(edges - Tm)))
    assert edges[k] == pytest.approx(Tm, abs=1e-12)
    return pieces[:k].sum() - pieces[k:].sum(), G[k], G[-1]


@pytest.mark.parametrize("n", [240, 480])
def test_lp_reproduces_bang_bang(n):
    """(b) wormsym.paper.checks.lp_case2: case 2 discretised into n segments, solved as an LP
    with HiGHS. Its objective and constraints are recomputed here from the returned F;
    the LP's optimum cannot be below the continuous one (its forces are admissible) and
    is within one segment's weight above it; its F is bang-bang at tau1, Tmin + tau2."""
    p = make_point(R(1), R(1, 10), R(5), R(10), R(1, 2), R(1, 5), R(1, 2), R(1, 2))
    Tm, T2 = float(p[Tmin]), float(p["T2"])
    Gm, Ge = float(p["G_mid"]), float(p["G_end"])
    fbw, fu = float(p[f_bw]), float(p[f_u])
    lp = checks.lp_case2(Tm, T2, Gm, Ge, fbw, fu, n=n)
    assert lp.status == 0
    F, edges = lp.F, lp.edges
    assert len(F) == n and edges[0] == 0 and edges[-1] == pytest.approx(T2, rel=1e-15)
    assert np.all(F >= fbw - 1e-9) and np.all(F <= fu + 1e-9)
    J, G_Tm, G_T2 = _J_direct(edges, F, Tm)
    assert G_Tm == pytest.approx(Gm, rel=1e-9) and G_T2 == pytest.approx(Ge, rel=1e-9)
    assert lp.J == pytest.approx(J, rel=1e-9, abs=1e-9)
    op = optimal.derive()
    J_opt = float((op.J_Ga - op.J_Gb).subs(p.vals))
    assert J_opt - 1e-9 <= lp.J <= J_opt + (fu - fbw) * T2 * T2 / n
    dt = np.diff(edges)
    interior = np.sum((F > fbw + 1e-7) & (F < fu - 1e-7))
    assert interior <= 2  # at most one partial segment per phase: bang-bang
    on = edges[:-1][F > fu - 1e-7]
    tau1, tau2 = float(op.tau1.subs(p.vals)), float(op.tau2.subs(p.vals))
    assert abs(on.min() - tau1) <= 2 * dt.max()
    assert abs(on.max() + dt.max() - (Tm + tau2)) <= 2 * dt.max()
