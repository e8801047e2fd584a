"""The generic schedule route (wormsym.derive.schedule) against the paper-specific derivation.

Use 1: the paper's constant-piece gait, put through the generic route (which does
not import gait/boundary/excursion/performance), gives T2, T3, c1..c3, X, V, the
work W_T and E(T) identical (``cancel`` to 0) to the paper-specific derivation.
"""

import functools

import pytest
import sympy as sp

from wormsym.derive import boundary, excursion, gait, performance
from wormsym.derive import schedule as S  # noqa: N812
from wormsym.model import modes as model
from wormsym.model.params import ParameterError
from wormsym.model.symbols import JH, JI, T1, JGa, JGb, T, Tmin, f_bw, f_fw, u1, v1

F1, F2a, F2b, F3, D2b, D3 = sp.symbols("F1 F2a F2b F3 D2b D3")


def zero(e):
    return sp.cancel(sp.together(e)) == 0


@functools.cache
def paper_gait():
    """The paper's symmetric constant-piece gait, solved by the generic route only."""
    blk = (S.SymbolicBlock(1, f_fw, f_bw),) * 2
    levels = (F1, F2a, F2b, F3, -F1, -F2a, -F2b, -F3)
    Fw, Bw = S.FORWARD, S.BACKWARD
    m1 = ((Fw,),) * 3 + ((Bw,),) * 2 + ((Fw,),) * 3
    m2 = ((Bw,),) + ((Fw,),) * 6 + ((Bw,),)
    A = S.Assumption((m1, m2), ((S.Site(2), S.Site(6)),))
    d = S.derive(
        blk, S.Schedule((T1, Tmin, D2b, D3) * 2, (levels,)), A, x0=(0, 0), v0=(u1 - v1, u1 + v1)
    )
    sub = {D3: T / 2 - T1 - Tmin - D2b}
    cons = {n.split(":")[0]: e for n, e in d.constraints}
    per = {n.split(":")[0]: e for n, e in d.periodicity}
    iv = d.intervals
    sol = S.solve_chain(
        [
            # momentum after one period, with every rest added back: free of the F's
            (
                sum(cons.values(), sp.Integer(0)).subs(sub)
                + sum(per[f"block {b}"] for b in (0, 1)).subs(sub),
                D2b,
            ),
            (cons["block 1, piece 1, forward"].subs(sub), F1),  # x2'(t2) = 0
            ((iv[1][2].v0 - iv[0][2].v0).subs(sub), F2a),  # d'(t2 + Tmin) = 0
            (cons["block 0, piece 3, backward"].subs(sub), F2b),  # x1'(t3) = 0
            (per["block 1"].subs(sub), F3),  # x2'(T) = x2'(0)
        ]
    )
    full = {**sol, D3: sp.cancel(sub[D3].subs(sol))}
    return d.subs(full), full


def test_generic_route_solves_every_condition():
    d, _ = paper_gait()
    assert all(zero(e) for _, e in d.constraints + d.periodicity)


def test_T2_T3_identical():
    _, s = paper_gait()
    g = gait.derive()
    assert zero(Tmin + s[D2b] - g.T2)
    assert zero(s[D3] - g.T3)


def test_c1_c2_c3_identical():
    _, s = paper_gait()
    b = boundary.derive()
    beta = (f_bw - f_fw) / 2
    assert zero(s[F1] * T1 + f_bw * T1 - b.c1)
    assert zero(s[F2a] * Tmin + s[F2b] * s[D2b] - 2 * beta * T1 - b.c2)
    assert zero(s[F3] * s[D3] + f_bw * T1 - b.c3)


def _constant_J(s):
    """The integrals of H, G, I for the constant pieces (the test's own integration)."""
    tau = sp.Symbol("tau")
    T2 = Tmin + s[D2b]
    G_mid = s[F2a] * Tmin
    return {
        JH: sp.integrate(s[F1] * tau, (tau, 0, T1)),
        JGa: sp.integrate(s[F2a] * tau, (tau, 0, Tmin)),
        JGb: sp.integrate(G_mid + s[F2b] * tau, (tau, 0, T2 - Tmin)),
        JI: sp.integrate(s[F3] * tau, (tau, 0, s[D3])),
    }


def test_X_V_identical():
    d, _ = paper_gait()
    p = performance.derive()
    assert zero(d.X - p.X)
    assert zero(d.V - p.V)


@pytest.mark.slow
def test_work_identical():
    """The paper's W_T (half the mechanical work) with the constant pieces' J_H, J_I."""
    d, s = paper_gait()
    p = performance.derive()
    assert zero(d.work_total / 2 - p.W_T.subs(_constant_J(s)))
    # energy balance of the generic route: work = dissipation
    assert zero(d.work_total - sum(d.dissipation))


@pytest.mark.slow
def test_excursion_identical():
    d, s = paper_gait()
    e = excursion.derive()
    assert zero(d.excursions[0].E - e.E.subs(_constant_J(s)))
    assert zero(d.excursions[0].t_min - (T1 + Tmin))


def test_block_mode_mass_m_reduces_to_paper_modes():
    g, m = model.modes_general(), model.modes()
    for c in m:
        assert sp.expand(g[c].x1dd - m[c].x1dd) == 0
        assert sp.expand(g[c].vdot - m[c].vdot) == 0


@pytest.mark.slow
def test_infer_finds_the_paper_modes_at_a_point():
    d, s = paper_gait()
    R = sp.Rational
    pt = {T: 10, T1: R(1, 3), Tmin: 2, f_fw: R(1, 10), f_bw: 1, u1: R(3), v1: R(-4)}
    durs = [sp.sympify(x).subs(s).subs(pt) for x in (T1, Tmin, D2b, D3) * 2]
    lev = [sp.sympify(x).subs(s).subs(pt) for x in (F1, F2a, F2b, F3)]
    lev = lev + [-x for x in lev]
    blk = (S.SymbolicBlock(1, pt[f_fw], pt[f_bw]),) * 2
    A, w = S.infer(blk, S.Schedule(durs, (lev,)), v0=(pt[u1] - pt[v1], pt[u1] + pt[v1]))
    assert A.modes == d.assumption.modes
    assert d.conditions_hold(pt), d.failed_conditions(pt)


def test_generic_route_is_independent_of_the_paper_derivation():
    import subprocess
    import sys

    code = (
        "import sys, wormsym.derive.schedule, wormsym.derive.extensions; "
        "bad = [m for m in ('wormsym.derive.gait', 'wormsym.derive.boundary', "
        "'wormsym.derive.excursion', "
        "'wormsym.derive.performance') if m in sys.modules]; print(bad); assert not bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.slow
def test_float_condition_evaluator_agrees_with_the_exact_decision():
    from fractions import Fraction

    from wormsym.derive import wave

    d = wave.derive(3)
    ev = d.derivation.condition_evaluator(wave.PARAMETERS)
    for push in (Fraction(7, 10), Fraction(3), Fraction(11, 10), Fraction(1, 5)):
        pt = wave.WavePoint(push=push)
        floats = [float(v) for v in pt.values().values()]
        assert set(ev(*floats)) == set(d.failed_conditions(pt)), push
    assert ev(*[float(v) for v in wave.WavePoint(push=Fraction(3)).values().values()])
    with pytest.raises(ParameterError, match="not among the parameters"):
        d.derivation.condition_evaluator(wave.PARAMETERS[:-1])


def test_solve_chain_is_triangular_and_checks_linearity():
    a, b, c = sp.symbols("a b c", real=True)
    # a's equation holds the later unknown b: b's solution is substituted into it
    sol = S.solve_chain([(2 * a - b - 1, a), (b * (c + 1) - c, b)])
    assert sol[b] == c / (c + 1)
    a_full = sp.cancel(sol[a].subs(b, sol[b]))
    assert a_full == sp.cancel((1 + c / (c + 1)) / 2)
    # the roots are in sympy.cancel's normal form
    assert all(sp.srepr(v) == sp.srepr(sp.cancel(v)) for v in sol.values())
    with pytest.raises(ParameterError, match="not linear"):
        S.solve_chain([(a**2 - c, a)])
    with pytest.raises(ParameterError, match="not linear"):
        S.solve_chain([(a - 1, a), (a + c, b)])  # b does not appear once a is inserted
