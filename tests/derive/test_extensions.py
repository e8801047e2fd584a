"""Extensions (unequal blocks): reduction to the paper, and exact simulation.

The expected values come from an exact rational integration of Newton's equations
for each block (below; no wormsym derivation), never from the closed forms.
"""

from fractions import Fraction

import pytest
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from wormsym.derive import extensions as ext
from wormsym.derive import gait
from wormsym.model.symbols import T1, T, Tmax, Tmin, f_bw, f_fw, u1, v1

R = sp.Rational


def zero(e):
    return sp.cancel(sp.together(e)) == 0


def test_reduces_to_the_paper():
    g = ext.derive()
    same = {
        ext.m1: 1,
        ext.m2: 1,
        ext.f_fw1: f_fw,
        ext.f_fw2: f_fw,
        ext.f_bw1: f_bw,
        ext.f_bw2: f_bw,
        ext.T4: T1,
        Tmax: Tmin,
    }
    p = gait.derive()
    assert zero(g.T2.subs(same) - p.T2)
    assert zero(g.T3.subs(same) - p.T3)
    assert zero(g.T5.subs(same) - p.T2)
    assert zero(g.T6.subs(same) - p.T3)


def _simulate(segments, masses, frictions, w0):
    """Exact integration of each block (force control decouples them): X, work, d."""
    x = [Fraction(0), Fraction(0)]
    w = [Fraction(v) for v in w0]
    work, t, d_samples = Fraction(0), Fraction(0), []
    for dur, f in segments:
        dur, f = Fraction(str(dur)), Fraction(str(f))
        applied = (-f, f)
        tc = Fraction(0)
        while tc < dur:
            acc, tnext = [], dur
            for i in (0, 1):
                fw, bw = frictions[i]
                if w[i] > 0:
                    a = (applied[i] - fw) / masses[i]
                elif w[i] < 0:
                    a = (applied[i] + bw) / masses[i]
                else:
                    a = (
                        (applied[i] - fw) / masses[i]
                        if applied[i] > fw
                        else ((applied[i] + bw) / masses[i] if applied[i] < -bw else Fraction(0))
                    )
                acc.append(a)
                if w[i] != 0 and a * w[i] < 0:
                    tz = tc - w[i] / a
                    if tz < tnext:
                        tnext = tz
            h = tnext - tc
            dx = [w[i] * h + acc[i] * h * h / 2 for i in (0, 1)]
            # extremum of d inside: d' = w2 - w1 linear
            da = acc[1] - acc[0]
            if da != 0:
                tz = -(w[1] - w[0]) / da
                if 0 <= tz <= h:
                    d_samples.append(x[1] - x[0] + (w[1] - w[0]) * tz + da * tz * tz / 2)
            work += f * (dx[1] - dx[0])
            for i in (0, 1):
                x[i] += dx[i]
                w[i] = w[i] + acc[i] * h
            tc = tnext
        t += dur
    M = masses[0] + masses[1]
    X = (masses[0] * x[0] + masses[1] * x[1]) / M
    return X, work, max(d_samples) - min(d_samples), w, x


@pytest.mark.slow
@settings(max_examples=2)
@given(
    st.sampled_from([R(9, 10), R(1), R(6, 5)]),
    st.sampled_from([R(4, 5), R(1), R(11, 10)]),
    st.sampled_from([R(1, 10), R(1, 8)]),
    st.sampled_from([R(1), R(11, 10)]),
)
def test_unequal_gait_against_exact_simulation(mass1, mass2, fw2, bw2):
    g = ext.derive()
    pt = {
        ext.m1: mass1,
        ext.m2: mass2,
        ext.f_fw1: R(1, 10),
        ext.f_bw1: R(1),
        ext.f_fw2: fw2,
        ext.f_bw2: bw2,
        T: 10,
        T1: R(1, 3),
        ext.T4: R(1, 3),
        Tmin: 2,
        Tmax: 2,
        u1: 3,
        v1: -4,
    }
    assume(g.derivation.conditions_hold(pt))
    segs, w0 = ext.design(pt)
    X, W, E, w_end, _ = _simulate(
        segs,
        (Fraction(str(mass1)), Fraction(str(mass2))),
        ((Fraction(1, 10), Fraction(1)), (Fraction(str(fw2)), Fraction(str(bw2)))),
        [Fraction(str(v)) for v in w0],
    )
    assert [Fraction(str(v)) for v in w0] == w_end  # periodic velocities
    assert sp.nsimplify(g.X.subs(pt)) == sp.Rational(X.numerator, X.denominator)
    assert sp.nsimplify(g.W.subs(pt)) == sp.Rational(W.numerator, W.denominator)
    assert sp.nsimplify(g.E.subs(pt)) == sp.Rational(E.numerator, E.denominator)


def _point(mass2, tmax=2):
    return [1, mass2, R(1, 10), 1, R(1, 10), 1, 10, R(1, 3), R(1, 3), 2, tmax, 3, -4]


@pytest.mark.slow
@pytest.mark.parametrize("mass2", [R(9, 10), R(3, 2)])
def test_periodic_tmax_repeats_d_exactly(mass2):
    """T_max traded for "no drift": both blocks advance equally (independent integrator)."""
    tm = ext.periodic_tmax_exact(_point(mass2))
    assert tm.is_Rational
    assert abs(float(tm) - ext.periodic_tmax([float(v) for v in _point(mass2)])) < 1e-9
    pt = dict(zip(ext.PARAMETERS, _point(mass2, tm), strict=True))
    assert ext.derive().derivation.conditions_hold(pt)
    segs, w0 = ext.design(pt)
    X, W, E, w_end, x = _simulate(
        segs,
        (Fraction(1), Fraction(str(mass2))),
        ((Fraction(1, 10), Fraction(1)), (Fraction(1, 10), Fraction(1))),
        [Fraction(str(v)) for v in w0],
    )
    assert w_end == [Fraction(str(v)) for v in w0]  # velocities repeat
    assert x[0] == x[1] and x[0] > 0  # from x = (0, 0): equal advance, d repeats
    # and the closed forms still give the motion's values
    assert sp.nsimplify(ext.derive().X.subs(pt)) == sp.Rational(X.numerator, X.denominator)
