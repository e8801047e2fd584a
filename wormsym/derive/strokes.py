"""Two blocks under a prescribed piecewise-linear stroke: displacement per cycle, derived.

Two blocks (masses ``m0, m1``, frictions ``(f_fw0, f_bw0)``, ``(f_fw1, f_bw1)``) and one
length actuator, ``d = x_1 - x_0`` prescribed with the rate ``r_j`` on the ``j``-th piece of
duration ``h_j`` (:mod:`wormsym.model.stroke`, ``points``). With ``w = x_0'`` the velocities
are ``(w, w + r_j)`` and the sum of Newton's equations is ``M w' = R_0 + R_1`` (``M = m0 +
m1``, ``R_i`` the friction, as in :mod:`wormsym.simulate.strokes`, whose module docstring
derives the sticking rule). This module derives, in SymPy and from those equations alone:

* the **inertia-free** (quasistatic) displacement per cycle: on each piece the block that
  holds is the one whose required friction (from ``R_0 + R_1 = 0`` with the other block
  sliding) lies in its band, and ``x_0`` moves by ``0`` or ``-r_j h_j``;
* the **massive** displacement per cycle of the periodic motion in which every transient
  ends within its piece: at each rate jump the momentum is kept (the two velocity equations
  solved), then the blocks slide with constant acceleration ``(R_0 + R_1) / M`` until the
  piece's holding block comes to rest (each phase's duration solved from ``v = 0``), then it
  holds.

The mode sequence (which block slides which way in each phase) is decided at a rational
*witness* point; the closed form holds wherever the returned conditions hold (the same
modes, every transient shorter than its piece), an open region around the witness. Since
every transient displacement is a velocity jump squared times ``M / F``, the massive
displacement is exactly affine in a common scale ``eps`` of the masses: ``X(eps) = X_qs +
eps C`` (:func:`mass_expansion`), the first-order convergence measured by
``tests/simulate/test_strokes.py``.

The two models of the literature (cited, not transcribed): DeSimone & Tatone (2012), the
two-anchor crawler with a triangular stroke of amplitude ``a`` (:func:`two_anchor`), and
Wagner & Lauga (2013), two isotropic bodies of different friction under a time-asymmetric
stroke (:func:`isotropic_pair`): rate-independent, hence zero, displacement without inertia,
and a displacement with inertia.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import sympy as sp

from wormsym.model.params import ParameterError

#: the symbols of the two blocks
m0, m1 = sp.symbols("m0 m1", positive=True)
f_fw0, f_bw0, f_fw1, f_bw1 = sp.symbols("f_fw0 f_bw0 f_fw1 f_bw1", positive=True)
#: the stroke's amplitude and times
a, T, T1, T2 = sp.symbols("a T T1 T2", positive=True)
#: isotropic frictions (``f_fw = f_bw``) of Wagner & Lauga's two bodies
f0, f1 = sp.symbols("f0 f1", positive=True)
#: a common scale of the masses
eps = sp.Symbol("epsilon", positive=True)


@dataclass(frozen=True)
class StrokeDisplacement:
    """The displacement per cycle of two blocks under a piecewise-linear stroke.

    Attributes
    ----------
    X : sympy.Expr
        The massive displacement per cycle (of every block: the shape is periodic).
    X_quasistatic : sympy.Expr
        The inertia-free displacement per cycle.
    conditions : tuple of sympy.Expr
        Where ``X`` holds: each one ``> 0`` (or ``>= 0``) in the region of the witness.
    holders : tuple of int
        Per piece, the block that holds once the transient is over.
    """

    X: sp.Expr
    X_quasistatic: sp.Expr
    conditions: tuple
    holders: tuple


def _rat(expr) -> sp.Expr:
    """A rational function in lowest terms (every quantity here is one)."""
    return sp.cancel(sp.together(sp.sympify(expr)))


def _value(expr: sp.Expr, at: Mapping) -> sp.Expr:
    return _rat(sp.sympify(expr).subs(at))


def _sign(expr: sp.Expr, at: Mapping) -> int:
    v = _rat(sp.sympify(expr).subs(at))
    if not v.is_Rational:
        raise ParameterError(f"the witness must make every quantity rational, got {v}")
    return int(sp.sign(v))


def quasistatic_holder(r: sp.Expr, fr: Sequence, at: Mapping) -> tuple[int, list]:
    """The block that holds on a piece of rate ``r``, without inertia, and why.

    ``fr = ((f_fw0, f_bw0), (f_fw1, f_bw1))``. Block ``i`` holding, the other slides with
    relative velocity ``+-r`` and kinetic friction; force balance ``R_0 + R_1 = 0`` gives
    the friction block ``i`` must supply, and it holds iff that lies in ``[-f_fw_i,
    f_bw_i]``. Returns the holder at the witness and its conditions (each ``>= 0``).
    """
    s = _sign(r, at)
    if s == 0:
        raise ParameterError("a piece of the stroke has rate 0: both blocks rest")
    out = []
    for i in (0, 1):
        j = 1 - i
        # block j's velocity relative to block i: +r for j = 1, -r for j = 0
        sj = s if j == 1 else -s
        Rj = -fr[j][0] if sj > 0 else fr[j][1]
        need = -Rj  # R_i + R_j = 0
        conds = [need + fr[i][0], fr[i][1] - need]  # -f_fw_i <= need <= f_bw_i
        if all(_sign(c, at) > 0 for c in conds):
            out.append((i, conds))
    if len(out) != 1:
        raise ParameterError(
            "the witness is on a boundary (a holding condition with equality): choose another"
        )
    return out[0]


def _settle(w, rates, j, h, holder, masses, fr, at):
    """Phases from the jump at the start of piece ``j`` until ``holder`` rests.

    Returns ``(dx0, conditions)``: ``x_0``'s displacement over the piece and where it holds.
    """
    M = masses[0] + masses[1]
    c = (sp.Integer(0), rates[j])
    t = sp.Integer(0)
    dx = sp.Integer(0)
    conds = []
    for _ in range(4):  # two blocks: at most two phases before the holder rests
        v = [w + ci for ci in c]
        if _rat(v[holder]) == 0:
            dx += w * (h - t)
            conds.append(h - t)  # the transient ends within the piece
            return _rat(dx), conds
        s = [_sign(vi, at) for vi in v]
        R = []
        for i in (0, 1):
            if s[i] == 0:  # the other block, at rest for an instant: it moves as w does
                s[i] = _sign(-v[holder], at)
            R.append(-fr[i][0] if s[i] > 0 else fr[i][1])
            conds.append(s[i] * v[i] if _rat(v[i]) != 0 else sp.Integer(1))
        acc = (R[0] + R[1]) / M  # M w' = R_0 + R_1 (no rate change inside a piece)
        # the next stop: a velocity decreasing in magnitude reaches 0
        taus = []
        for i in (0, 1):
            if s[i] * _sign(acc, at) < 0:
                taus.append((_rat(-v[i] / acc), i))
        if not taus:
            raise ParameterError("no block comes to rest: the transient does not end")
        tau, i = min(taus, key=lambda p: _value(p[0], at))
        conds.append(tau)
        dx += w * tau + acc * tau**2 / 2
        w = _rat(w + acc * tau)
        t = t + tau
    raise ParameterError("more phases than two blocks can have (a bug: please report it)")


def displacement(
    rates: Sequence, durations: Sequence, masses: Sequence, fr: Sequence, at: Mapping
) -> StrokeDisplacement:
    """Derive the displacement per cycle of two blocks under a piecewise-linear stroke.

    Parameters
    ----------
    rates, durations : sequence of sympy.Expr
        The stroke's rate ``r_j`` and duration ``h_j`` per piece (zero mean: ``sum r_j
        h_j = 0``).
    masses : (sympy.Expr, sympy.Expr)
        ``(m0, m1)``.
    fr : ((f_fw0, f_bw0), (f_fw1, f_bw1))
        The frictions (symbols or numbers).
    at : mapping
        A rational witness point of every symbol: it decides the modes.

    Returns
    -------
    StrokeDisplacement
    """
    if _rat(sum(r * h for r, h in zip(rates, durations, strict=True))) != 0:
        raise ParameterError("the stroke's rate must have zero mean (sum r_j h_j = 0)")
    holders, conds = [], []
    Xqs = sp.Integer(0)
    for r, h in zip(rates, durations, strict=True):
        i, cs = quasistatic_holder(r, fr, at)
        holders.append(i)
        conds += cs
        Xqs += -(r if i == 1 else 0) * h  # w = -c_i: 0 if block 0 holds, -r if block 1
    X = sp.Integer(0)
    m = len(rates)
    for j in range(m):
        jp = (j - 1) % m
        # just before the jump: the previous piece's holder rests (its transient ended)
        w_before = -(rates[jp] if holders[jp] == 1 else 0)
        p = masses[0] * w_before + masses[1] * (w_before + rates[jp])
        w_after = sp.Symbol("w_after")
        # momentum kept across the jump: m0 w + m1 (w + r_j) = p
        (w_plus,) = sp.solve(
            sp.Eq(masses[0] * w_after + masses[1] * (w_after + rates[j]), p), w_after
        )
        dx, cs = _settle(w_plus, rates, j, durations[j], holders[j], masses, fr, at)
        X += dx
        conds += cs
    X = _rat(sp.factor_terms(X))
    return StrokeDisplacement(X, _rat(Xqs), tuple(c for c in conds if c != 1), tuple(holders))


def conditions_hold(res: StrokeDisplacement, at: Mapping) -> bool:
    """Whether every condition of ``res`` holds (strictly) at the point ``at``."""
    return all(_rat(sp.sympify(c).subs(at)) > 0 for c in res.conditions)


def mass_expansion(res: StrokeDisplacement) -> tuple[sp.Expr, sp.Expr]:
    """``(X_qs, C)`` with ``X = X_qs + eps C`` exactly when both masses are scaled by ``eps``.

    Derived: ``X`` with ``m_i -> eps m_i`` is affine in ``eps`` (checked: its second
    derivative vanishes); its value at ``eps = 0`` is the quasistatic displacement.
    """
    Xe = _rat(res.X.subs({m0: eps * m0, m1: eps * m1}, simultaneous=True))
    if _rat(sp.diff(Xe, eps, 2)) != 0:
        raise ParameterError("the displacement is not affine in the mass scale")
    X0 = _rat(Xe.subs(eps, 0))
    if _rat(X0 - res.X_quasistatic) != 0:
        raise ParameterError("the massless limit is not the quasistatic displacement")
    return X0, sp.factor(_rat(sp.diff(Xe, eps)))


#: the two-anchor crawler's witness (DeSimone & Tatone's regime: f_fw < f_bw on both
#: blocks, the rear block heavier, every transient shorter than its half period)
TWO_ANCHOR_AT = {
    a: sp.Rational(1, 2),
    T: 8,
    m0: 2,
    m1: 1,
    f_fw0: sp.Rational(1, 10),
    f_bw0: 1,
    f_fw1: sp.Rational(1, 10),
    f_bw1: 1,
}


def two_anchor(at: Mapping | None = None) -> StrokeDisplacement:
    """DeSimone & Tatone's two-anchor crawler: a triangular stroke of amplitude ``a``.

    ``d`` grows by ``a`` over ``T/2`` and shrinks back over ``T/2`` (rates ``+-2a/T``); the
    frictions are free symbols. The modes are those at ``at`` (default
    ``TWO_ANCHOR_AT``).
    """
    at = TWO_ANCHOR_AT if at is None else at
    r = 2 * a / T
    return displacement((r, -r), (T / 2, T / 2), (m0, m1), ((f_fw0, f_bw0), (f_fw1, f_bw1)), at)


def _two_anchor_halves() -> list[tuple]:
    """Per half of the triangular stroke: (the rear block holds, ``x_0``'s move if not).

    From :func:`quasistatic_holder`'s rule with block 1 sliding: block 0 holds iff the
    friction it must supply, ``-R_1``, lies in ``[-f_fw0, f_bw0]``; otherwise block 1
    holds and ``x_0`` moves by ``-r T/2``.
    """
    r = 2 * a / T
    out = []
    for s, rate in ((1, r), (-1, -r)):
        R1 = -f_fw1 if s > 0 else f_bw1  # block 1 slides with the sign of the rate
        need0 = -R1
        rear = sp.And(need0 + f_fw0 >= 0, f_bw0 - need0 >= 0)
        out.append((rear, -rate * T / 2))
    return out


def two_anchor_quasistatic() -> sp.Expr:
    """The inertia-free displacement per cycle of the two-anchor crawler, every regime.

    A sum of two ``Piecewise`` over the friction ratios (``_two_anchor_halves``): the
    extension moves ``x_0`` by ``-a`` iff the front block holds (``f_fw1 > f_bw0``), the
    contraction by ``+a`` iff the front block holds (``f_bw1 > f_fw0``).
    """
    return sum(
        (sp.Piecewise((0, rear), (move, True)) for rear, move in _two_anchor_halves()),
        sp.Integer(0),
    )


def two_anchor_vanishes() -> sp.Basic:
    """Where the inertia-free displacement of the two-anchor crawler is zero.

    Both halves held by the same block: the rear one (``f_fw1 <= f_bw0`` and ``f_bw1 <=
    f_fw0``) or the front one (``f_fw1 > f_bw0`` and ``f_bw1 > f_fw0``): found by trying
    the four combinations of holders.
    """
    (c1, d1), (c2, d2) = _two_anchor_halves()
    out = []
    for h1 in (True, False):
        for h2 in (True, False):
            value = (0 if h1 else d1) + (0 if h2 else d2)
            if sp.simplify(value) == 0:
                out.append(sp.And(c1 if h1 else sp.Not(c1), c2 if h2 else sp.Not(c2)))
    return sp.simplify_logic(sp.Or(*out))


#: Wagner & Lauga's two bodies: block 0 grippier, block 1 heavier; slow extension over
#: ``T1``, fast contraction over ``T2`` (the built-in ``isotropic-pair``)
ISOTROPIC_AT = {
    a: sp.Rational(1, 2),
    T1: 9,
    T2: 3,
    m0: 1,
    m1: 2,
    f0: sp.Rational(1, 2),
    f1: sp.Rational(1, 5),
}


def isotropic_pair(at: Mapping | None = None) -> StrokeDisplacement:
    """Two isotropic bodies (``f_fw = f_bw = f_i``) under a time-asymmetric stroke.

    ``d`` grows by ``a`` over ``T1`` and shrinks back over ``T2`` (rates ``a/T1``,
    ``-a/T2``). Without inertia the grippier body holds throughout and the displacement is
    0 whatever the rates (rate independence); with inertia it is ``X``.
    """
    at = ISOTROPIC_AT if at is None else at
    return displacement((a / T1, -a / T2), (T1, T2), (m0, m1), ((f0, f0), (f1, f1)), at)
