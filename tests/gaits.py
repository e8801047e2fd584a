"""Feasible parameter points and forces of the paper's design, for the tests.

Points are drawn with small-denominator rationals inside the derived feasible
intervals; forces are built from the derived boundary values. What the tests then
*expect* (mode durations, periodicity, E, X, work) comes from the exact physics in
:mod:`direct`, never from the formulas that built the force.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction
from fractions import Fraction as Fr

import sympy as sp
from direct import t
from hypothesis import assume
from hypothesis import strategies as st

from wormsym.derive import bounds
from wormsym.export import exact
from wormsym.model.symbols import T1, L, T, Tmin, f_bw, f_fw, f_u, u1, v1

R = sp.Rational


@functools.cache
def _formulas() -> dict:
    return exact.formulas()


class _Formulas(Mapping):
    """``name -> Rational`` of :func:`wormsym.export.exact.formulas` at one point, each
    evaluated when first asked for (a test reads a few of some fifty). ``xreplace``
    (symbols -> Rationals) gives what ``subs`` gives, some 40x faster on Min/Max."""

    def __init__(self, vals: dict):
        self._vals = vals
        self._done: dict = {}

    def __getitem__(self, name):
        if name not in self._done:
            self._done[name] = sp.sympify(_formulas()[name]).xreplace(self._vals)
        return self._done[name]

    def __iter__(self):
        return iter(_formulas())

    def __len__(self):
        return len(_formulas())


@dataclass
class Point:
    vals: dict  # symbol -> Rational
    nums: Mapping  # formula name -> Rational (evaluated lazily)

    def __getitem__(self, k):
        return self.vals[k] if not isinstance(k, str) else self.nums[k]


def _interval(lower, upper, vals):
    """``[max(lower), min(upper)]`` of derived bounds (wormsym.derive.bounds.derive) at ``vals``;
    ``xreplace`` instead of ``feasible_intervals``' ``subs``: the same Rationals, fast."""
    lo = max((sp.sympify(e).xreplace(vals) for e in lower), default=sp.Integer(0))
    return lo, min(sp.sympify(e).xreplace(vals) for e in upper)


@functools.lru_cache(maxsize=256)
def make_point(fbw, rho, eta, period, r1, ru, rv, rt, ell=10) -> Point:
    """A feasible point from relative positions ``r*`` in (0, 1) of each interval."""
    b = bounds.derive()
    vals = {f_bw: fbw, f_fw: rho * fbw, f_u: eta * fbw, T: period, L: R(ell)}
    for var, r, lower, upper in (
        (T1, r1, (), b.T1_upper),
        (u1, ru, b.u1_lower, b.u1_upper),
        (v1, rv, b.v1_lower, b.v1_upper),
        (Tmin, rt, b.Tmin_lower, b.Tmin_upper),
    ):
        lo, hi = _interval(lower, upper, vals)
        vals[var] = lo + r * (hi - lo)
    return Point(vals, _Formulas(vals))


fractions = st.integers(1, 15).map(lambda k: R(k, 16))
points = st.builds(
    make_point,
    fbw=st.sampled_from([R(1), R(3, 2), R(2)]),
    rho=st.sampled_from([R(1, 10), R(1, 4), R(1, 2), R(3, 4)]),
    eta=st.sampled_from([R(2), R(3), R(5)]),
    period=st.sampled_from([R(4), R(10), R(12)]),
    r1=fractions,
    ru=fractions,
    rv=fractions,
    rt=fractions,
)


def linear_force(mean, length, q, fbw, fu):
    """F(s) = mean + k (s - length/2), with |k| as a fraction q of the admissible slope."""
    k = q * 2 * min(mean - fbw, fu - mean) / length
    s = sp.Symbol("s", real=True)
    return sp.expand(mean + k * (s - length / 2)), s


SLOPES = (R(1, 2), R(-1, 3), R(1, 4), R(-1, 2))


def gait_segments(p: Point, slopes=SLOPES, G_force=None):
    """Segments ``(ta, tb, f(t))`` of one period of the paper's symmetric design.

    Case 1 and 3 and the two parts of case 2 each get a linear ``F`` with the
    integral that the derived boundary values demand; ``G_force`` may replace
    case 2 by a list of ``(s_a, s_b, F)`` arcs (local time ``s = t - t2``).
    """
    fbw, fu = p[f_bw], p[f_u]
    T1v, T2v, T3v, Tm = p[T1], p["T2"], p["T3"], p[Tmin]
    t2, t3 = T1v, T1v + T2v
    specs = [
        (0, T1v, p["H_end"], slopes[0]),
        (t2, Tm, p["G_mid"], slopes[1]),
        (t2 + Tm, T2v - Tm, p["G_end"] - p["G_mid"], slopes[2]),
        (t3, T3v, p["I_end"], slopes[3]),
    ]
    half = []
    for k, (start, length, integ, q) in enumerate(specs):
        if k in (1, 2) and G_force is not None:
            continue
        F, s = linear_force(integ / length, length, q, fbw, fu)
        half.append((start, start + length, sp.expand(F.subs(s, t - start))))
    if G_force is not None:
        for sa, sb, F in G_force:
            half.append((t2 + sa, t2 + sb, sp.sympify(F)))
    half.sort(key=lambda seg: seg[0])
    Th = p[T] / 2
    second = [(a + Th, b + Th, -sp.expand(F.subs(t, t - Th))) for a, b, F in half]
    return half + second


def initial_velocities(p: Point):
    """``(x1'(t1), x2'(t1)) = (u1 - v1, u1 + v1)`` (the definitions of u, v)."""
    return (p[u1] - p[v1], p[u1] + p[v1])


def integrals_of_force(p: Point, segs):
    """``J_H, J_Ga, J_Gb, J_I`` computed directly from the force segments.

    ``H, G, I`` are the running integrals of ``F = |f|`` from the start of cases
    1, 2, 3; each ``J`` integrates one of them over its interval.
    """
    t2 = p[T1]
    tm = t2 + p[Tmin]
    t3 = t2 + p["T2"]
    t4 = p[T] / 2

    def running_integral_then_integrate(a, b, start):
        tau = sp.Symbol("tau", real=True)
        total = 0
        for sa, sb, f in segs:
            lo, hi = max(sa, a), min(sb, b)
            if lo >= hi:
                continue
            # running integral of F from `start` to t, for t in [lo, hi]
            before = sum(
                sp.integrate(ff, (t, max(xa, start), min(xb, lo)))
                for xa, xb, ff in segs
                if max(xa, start) < min(xb, lo)
            )
            run = before + sp.integrate(f.subs(t, tau), (tau, lo, t))
            total += sp.integrate(run, (t, lo, hi))
        return sp.simplify(total)

    return {
        "J_H": running_integral_then_integrate(0, t2, 0),
        "J_Ga": running_integral_then_integrate(t2, tm, t2),
        "J_Gb": running_integral_then_integrate(tm, t3, t2),
        "J_I": running_integral_then_integrate(t3, t4, t3),
    }


def _key(p: Point):
    return tuple(sorted((str(k), v) for k, v in p.vals.items()))


_SIMULATED: dict = {}
_INTEGRALS: dict = {}


def simulated_gait(p: Point):
    """``(segments, pieces)`` of the default gait force at ``p``, simulated exactly.

    Cached per point: several tests check different quantities of the same simulation
    (hypothesis draws the same derandomised points for each).
    """
    from direct import simulate

    k = _key(p)
    if k not in _SIMULATED:
        segs = gait_segments(p)
        _SIMULATED[k] = (segs, simulate(segs, p[f_fw], p[f_bw], initial_velocities(p)))
    return _SIMULATED[k]


def gait_integrals(p: Point):
    """``integrals_of_force`` of the default gait force at ``p`` (cached)."""
    k = _key(p)
    if k not in _INTEGRALS:
        _INTEGRALS[k] = integrals_of_force(p, simulated_gait(p)[0])
    return _INTEGRALS[k]


def _attainable_point(fbw, rho, eta, period, r1, ru, rv, rt, rl):
    p0 = make_point(fbw, rho, eta, period, r1, ru, rv, rt)
    lo, hi = p0["E_min"], p0["E_max"]
    return make_point(fbw, rho, eta, period, r1, ru, rv, rt, ell=lo + rl * (hi - lo))


def _fr(x):
    return Fraction(int(x.p), int(x.q))


@st.composite
def scaled_points(draw):
    """A point of the feasible domain (or just outside it) at any scale.

    ``T`` over 1e-9..1e9, the friction scale over 1e-6..1e6 (so ``u1, v1, L`` span far
    more), ``eta - 1`` in [1e-9, 1e-6] or [1e-6, 10], ``rho`` across (0, 1); each gait
    variable at either end of its exact interval or inside; ``L`` at ``E_min``,
    ``E_max`` or between. Inputs exact rationals (points exactly on a bound) or their
    floats.
    """
    T = Fr(10.0 ** draw(st.floats(-9, 9)))
    fbw = Fr(10.0 ** draw(st.floats(-6, 6)))
    gap = draw(st.one_of(st.floats(-9, -6), st.floats(-6, 1)))
    rho = Fr(draw(st.one_of(st.sampled_from([1e-6, 0.5, 1 - 1e-6]), st.floats(1e-3, 0.999))))
    kw = dict(T=T, f_bw=fbw, f_fw=rho * fbw, f_u=(1 + Fr(10.0**gap)) * fbw, L=Fr(1))
    kw.update(T1=Fr(0), u1=Fr(0), v1=Fr(0), Tmin=Fr(0))
    ends = st.one_of(st.sampled_from([0.0, 1.0]), st.floats(0, 1))
    kw["T1"] = exact.value("T1_hi", kw) * Fr(draw(st.floats(1e-3, 0.999)))
    for var in ("u1", "v1", "Tmin"):
        lo, hi = exact.value(f"{var}_lo", kw), exact.value(f"{var}_hi", kw)
        kw[var] = lo + Fr(draw(ends)) * (hi - lo)
    lo, hi = exact.value("E_min", kw), exact.value("E_max", kw)
    kw["L"] = lo + Fr(draw(ends)) * (hi - lo)
    assume(kw["L"] > 0)
    out = draw(st.sampled_from([None, None, None, "u1", "v1", "Tmin"]))
    if out:  # just outside one closed bound
        lo, hi = exact.value(f"{out}_lo", kw), exact.value(f"{out}_hi", kw)
        kw[out] = hi + (hi - lo) / 1000 + abs(hi) / 10**6
    if draw(st.booleans()):
        kw = {k: float(v) for k, v in kw.items()}
    return kw
