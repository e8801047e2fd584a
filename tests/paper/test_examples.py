"""wormsym.paper.examples: the Fig. 2 example from the constant-force gait conditions.

The family of orbits it returns is checked by direct exact integration (tests/direct.py):
a force of constant magnitude 5, positive for half a period and negative for the other,
started at (u, v) = (1, v1), returns to its initial velocities after T.
"""

import sympy as sp
from direct import simulate, t

from wormsym.paper.examples import figure2_conditions

R = sp.Rational


def test_no_orbit_at_the_papers_values():
    assert figure2_conditions().positive_roots == []


def test_the_family_is_periodic_by_direct_integration():
    fam = figure2_conditions().family
    x = sp.Symbol("f_bw", positive=True)
    for fbw in (R(1, 2), R(2)):
        T, v1 = fam["T"].subs(x, fbw), fam["v1"].subs(x, fbw)
        assert T > 0 and fam["T1"].subs(x, fbw) > 0
        w0 = (1 - v1, 1 + v1)  # x1' = u - v, x2' = u + v
        pcs = simulate([(0, T / 2, 5), (T / 2, T, -5)], fbw / 2, fbw, w0)
        end = pcs[-1]
        assert (end.w1.subs(t, end.tb), end.w2.subs(t, end.tb)) == w0
    assert sp.limit(fam["v1"], x, 0) == -3  # the paper's v1 only without friction
