"""STEP 3/5: the bang-bang G against direct integration, random admissible G, and P_u."""

import pytest
import sympy as sp
from direct import d_extrema, integral, merged_modes, simulate
from direct import simulate as simulate_exact_sym
from gaits import (
    gait_segments,
    initial_velocities,
    integrals_of_force,
    make_point,
    points,
)
from hypothesis import given
from hypothesis import strategies as st

from wormsym.derive import bounds, optimal
from wormsym.model.params import GaitParameters, ParameterError
from wormsym.model.symbols import T1, L, T, Tmin, f_bw, f_fw, f_u, u1, v1
from wormsym.numeric import evaluate_exact

R = sp.Rational


def _optimal_arcs(p):
    op = optimal.derive()
    tau1, tau2 = op.tau1.subs(p.vals), op.tau2.subs(p.vals)
    Tm, T2 = p[Tmin], p["T2"]
    return [(0, tau1, p[f_bw]), (tau1, Tm + tau2, p[f_u]), (Tm + tau2, T2, p[f_bw])]


def _J_of_G(arcs, Tm, T2):
    """int_0^Tm G - int_Tm^T2 G for G(s) = int_0^s F, F piecewise constant; and G(T2)."""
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


def _G_at(arcs, s):
    """G(s) = int_0^s F for piecewise-constant arcs."""
    return sum(c * (min(b, s) - a) for a, b, c in arcs if a < s)


@pytest.mark.slow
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


@pytest.mark.slow
@given(points, st.lists(st.integers(-8, 8), min_size=8, max_size=8))
def test_bang_bang_beats_random_admissible(p, ks):
    """No admissible piecewise-constant G with the same G(Tmin), G(T2) has a smaller
    int_0^Tmin G - int_Tmin^T2 G than the bang-bang one."""
    Tm, T2 = p[Tmin], p["T2"]
    opt_arcs = _optimal_arcs(p)
    J_opt, G_end = _J_of_G(opt_arcs, Tm, T2)
    # the bang-bang G meets both constraints (a wrong tau1, tau2 could undercut every
    # admissible G by violating G(Tmin) = G_mid), and J_opt is the derived J_Ga - J_Gb
    assert G_end == p["G_end"]
    assert _G_at(opt_arcs, Tm) == p["G_mid"]
    op = optimal.derive()
    assert J_opt == (op.J_Ga - op.J_Gb).subs(p.vals)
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


@given(points)
def test_P_u_is_convex_quadratic_in_Tmin(p):
    """P_u (the derived expression, checked against simulations above) is a quadratic
    in Tmin whose coefficients are P_u_coeffs, read off by exact finite differences of
    four values of P_u (not from the polynomial), with a > 0 at every drawn point."""
    op = optimal.derive()
    vals = {k: v for k, v in p.vals.items() if k is not Tmin}
    P = op.P_u.subs(vals)
    q = [P.subs(Tmin, x) for x in range(4)]
    a, b, c = (sp.sympify(k).subs(vals) for k in op.P_u_coeffs)
    assert q[3] - 3 * q[2] + 3 * q[1] - q[0] == 0  # third difference: degree <= 2
    assert q[2] - 2 * q[1] + q[0] == 2 * a
    assert q[1] - q[0] == a + b
    assert q[0] == c
    assert a > 0


def _check_Tmin_opt(p) -> bool:
    """Tmin_opt (the reported vertex, clipped) minimises the exact P_u over the feasible
    Tmin interval: no point of a 64-step rational grid is lower, and an interior vertex
    is the centre of symmetry of the quadratic, P_u(v - e) = P_u(v + e) exactly.
    Returns whether the vertex is interior."""
    op = optimal.derive()
    vals = {k: v for k, v in p.vals.items() if k is not Tmin}
    P = sp.Poly(sp.expand(op.P_u.subs(vals)), Tmin)
    lo, hi = bounds.feasible_intervals(vals)["Tmin"]
    v = p["Tmin_opt"]
    assert lo <= v <= hi
    grid = [lo + (hi - lo) * R(k, 64) for k in range(65)]
    assert all(P.eval(v) <= P.eval(x) for x in grid)
    interior = lo < v < hi
    if interior:
        e = min(v - lo, hi - v) / 2
        assert P.eval(v - e) == P.eval(v + e)
        assert P.eval(v) < P.eval(v + e)
    return interior


@pytest.mark.slow
@given(points)
def test_Tmin_opt_minimises_P_u(p):
    _check_Tmin_opt(p)


@pytest.mark.parametrize(
    "args",
    [
        # the paper's constants (f_bw, rho, eta, T) = (1, 1/10, 5, 10)
        (R(1), R(1, 10), R(5), R(10), R(1, 2), R(1, 5), R(1, 2), R(1, 2)),
        (R(2), R(1, 4), R(3), R(12), R(1, 4), R(1, 2), R(1, 3), R(1, 8)),
    ],
)
def test_Tmin_opt_interior_vertex(args):
    """Points where the vertex lies inside the Tmin interval (so that a wrong vertex is
    not hidden by the clipping)."""
    assert _check_Tmin_opt(make_point(*args))


@given(st.lists(st.integers(0, 16), min_size=6, max_size=6))
def test_attainable_interval_brackets_random_H(ks):
    """Random admissible piecewise-constant H with the derived H(t1+T1): J_H lies in
    [J_H(f_u arc last), J_H(f_u arc first)]."""
    p = make_point(R(1), R(1, 4), R(3), R(10), R(1, 2), R(1, 4), R(1, 2), R(1, 2))
    from wormsym.derive.optimal import attainable, p_arc

    at = attainable()
    lo = at.J_H_of_p.subs(p.vals).subs(p_arc, p[T1] - p["sigma_H"])
    hi = at.J_H_of_p.subs(p.vals).subs(p_arc, 0)
    fbw, fu, T1v, Hend = p[f_bw], p[f_u], p[T1], p["H_end"]
    mean = Hend / T1v
    dev = [R(k - 8, 8) for k in ks]
    dev = [d - sum(dev) / 6 for d in dev]
    scale = min(mean - fbw, fu - mean) / max(max(abs(d) for d in dev), R(1))
    Fs = [mean + scale * d for d in dev]
    assert all(fbw <= F <= fu for F in Fs)
    h = T1v / 6
    J, H = 0, 0
    for F in Fs:
        J += H * h + F * h * h / 2
        H += F * h
    assert H == Hend and lo <= J <= hi
    # the ends themselves, by direct integration of one f_u arc first or last
    sH = p["sigma_H"]
    for arcs, want in (([(sH, fu), (T1v - sH, fbw)], hi), ([(T1v - sH, fbw), (sH, fu)], lo)):
        J, H = 0, 0
        for length, F in arcs:
            J += H * length + F * length * length / 2
            H += F * length
        assert H == Hend and J == want


@pytest.mark.slow
def test_problem2_V_claim():
    """V increases with T1 at fixed u1, but T1 = T rho/(1+rho) is infeasible; over the
    feasible set V <= T beta f_u/(4 alpha), reached for every feasible T1 (simulated)."""
    p2 = optimal.problem2()
    vals = {f_bw: R(1), f_fw: R(1, 10), f_u: R(5), T: R(10)}
    with pytest.raises(ParameterError, match="eqn_bound_final_T1"):
        evaluate_exact(
            GaitParameters(
                T=10, f_bw=1, f_fw="1/10", f_u=5, L=10, T1="10/11", u1=5, v1=-10, Tmin=2
            ).as_dict()
        )
    V_max = float(p2.V_max.subs(vals))
    for T1r in (R(1, 4), R(3, 4)):
        v = dict(vals)
        v[T1] = bounds.feasible_intervals(v)["T1"][1] * T1r
        v[u1] = bounds.feasible_intervals(v)["u1"][1]
        iv = bounds.feasible_intervals(v)
        v[v1] = sum(iv["v1"]) / 2
        v[Tmin] = iv["Tmin"][0]
        assert iv["Tmin"][0] == iv["Tmin"][1]  # u1 at its upper bound pins Tmin
        v[L] = 10
        pt = make_point(R(1), R(1, 10), R(5), R(10), T1r, R(1), R(1, 2), R(0))
        segs = gait_segments(pt)
        pcs = simulate_exact_sym(segs, pt[f_fw], pt[f_bw], initial_velocities(pt))
        X = integral(pcs, lambda q: (q.w1 + q.w2) / 2)
        assert X / pt[T] == p2.V_max.subs(vals)
    assert V_max == pytest.approx(10 * 5 * 0.45 / (4 * 0.55), rel=1e-15)
