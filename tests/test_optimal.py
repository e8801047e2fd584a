"""STEP 3/5: the bang-bang G against direct integration, random admissible G, and P_u."""

import sympy as sp
from direct import d_extrema, integral, merged_modes, simulate
from gaits import gait_segments, initial_velocities, integrals_of_force, points
from hypothesis import given
from hypothesis import strategies as st

from wormsym import optimal
from wormsym.symbols import T1, L, T, Tmin, f_bw, f_fw, f_u

R = sp.Rational


def _optimal_arcs(p):
    op = optimal.derive()
    tau1, tau2 = op.tau1.subs(p.vals), op.tau2.subs(p.vals)
    Tm, T2 = p[Tmin], p["T2"]
    return [(0, tau1, p[f_bw]), (tau1, Tm + tau2, p[f_u]), (Tm + tau2, T2, p[f_bw])]


def _J_of_G(arcs, Tm, T2):
    """int_0^Tm G - int_Tm^T2 G for G(s) = int_0^s F, F piecewise constant."""
    s = sp.Symbol("s", real=True)
    G0, Ja, Jb = 0, 0, 0
    for a, b, c in arcs:
        g = G0 + c * (s - a)
        for lo, hi, sign in ((a, min(b, Tm), 1), (max(a, Tm), b, -1)):
            if lo < hi:
                val = sp.integrate(g, (s, lo, hi))
                if sign > 0:
                    Ja += val
                else:
                    Jb += val
        G0 += c * (b - a)
    return Ja - Jb, G0


@given(points)
def test_tau_by_direct_integration(p):
    """The bang-bang F of eqn_optimal_G (as derived) drives the physics through the
    gait: v = 0 at t2 + Tmin, x1' = 0 at t3; integrals of G and the work match."""
    arcs = _optimal_arcs(p)
    op = optimal.derive()
    tau1, tau2 = op.tau1.subs(p.vals), op.tau2.subs(p.vals)
    assert 0 <= tau1 <= p[Tmin] and 0 <= tau2 <= p["T2"] - p[Tmin]
    segs = gait_segments(p, G_force=[(a, b, c) for a, b, c in arcs if b > a])
    pcs = simulate(segs, p[f_fw], p[f_bw], initial_velocities(p))
    modes = merged_modes(pcs)
    assert [m for m, _ in modes] == [1, 2, 3, 4, 5, 6]
    assert [d for _, d in modes] == [p[T1], p["T2"], p["T3"]] * 2
    (tlo, dlo), (_, dhi) = d_extrema(pcs)
    assert tlo == p[T1] + p[Tmin]
    j = integrals_of_force(p, segs)
    assert sp.simplify(op.J_Ga.subs(p.vals) - j["J_Ga"]) == 0
    assert sp.simplify(op.J_Gb.subs(p.vals) - j["J_Gb"]) == 0
    W = integral(pcs, lambda q: q.f * (q.w2 - q.w1) / 2)
    vals = dict(p.vals)
    vals[L] = dhi - dlo
    assert sp.simplify(op.W_T.subs(vals) - W) == 0
    X = integral(pcs, lambda q: (q.w1 + q.w2) / 2)
    assert sp.simplify(op.P_u.subs(vals) - W / (p[T] * X)) == 0


@given(points, st.lists(st.integers(-8, 8), min_size=8, max_size=8))
def test_bang_bang_beats_random_admissible(p, ks):
    """No admissible piecewise-constant G with the same G(Tmin), G(T2) has a smaller
    int_0^Tmin G - int_Tmin^T2 G than the bang-bang one."""
    Tm, T2 = p[Tmin], p["T2"]
    J_opt, G_end = _J_of_G(_optimal_arcs(p), Tm, T2)
    assert G_end == p["G_end"]
    fbw, fu = p[f_bw], p[f_u]
    arcs = []
    for (a, b), integ, kk in (
        ((0, Tm), p["G_mid"], ks[:4]),
        ((Tm, T2), p["G_end"] - p["G_mid"], ks[4:]),
    ):
        mean = integ / (b - a)
        dev = [R(k, 8) for k in kk]
        dev = [d - sum(dev) / 4 for d in dev]  # zero mean keeps the integral
        room = min(mean - fbw, fu - mean)
        scale = room / max(max(abs(d) for d in dev), R(1))
        n = 4
        for i, d in enumerate(dev):
            c = mean + scale * d
            assert fbw <= c <= fu
            arcs.append((a + (b - a) * R(i, n), a + (b - a) * R(i + 1, n), c))
    J_rand, G_end_rand = _J_of_G(arcs, Tm, T2)
    assert G_end_rand == p["G_end"]
    assert J_rand >= J_opt


def test_P_u_is_convex_quadratic_in_Tmin():
    op = optimal.derive()
    a, b, c = op.P_u_coeffs
    assert sp.expand(sp.cancel(op.P_u - (a * Tmin**2 + b * Tmin + c))) == 0
    # a > 0 wherever X > 0 and f_u > f_bw: check at a few points
    for vals in (
        {f_bw: 1, f_fw: R(1, 10), f_u: 5, T: 10, T1: R(1, 3), sp.Symbol("u1", real=True): 5},
    ):
        assert a.subs(vals) > 0
