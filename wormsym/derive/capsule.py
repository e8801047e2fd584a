"""A capsule in closed form: a shell on friction and an internal mass on a spring and a damper.

The literature's capsule robot (Chernousko's internal-mass drive; see the book's chapter
on crawlers of N blocks for the references): block 0, the shell (mass ``m0``, isotropic or
asymmetric friction ``f_fw, f_bw``), block 1, the internal mass (``m1``, frictionless),
joined by a spring (``k``, rest length ``l``) and a damper (``c``), and an actuator force
``f(t)`` between them (piecewise constant). With ``d = x1 - x0`` and Newton's equations
(the spring pushes block 0 with ``k (d - l)``, block 1 with the opposite; the damper
likewise with ``c d'``; the actuator pushes block 1 with ``+f`` and block 0 with ``-f``):

* **the shell holds** (``x0' = 0``): ``m1 d'' = -k (d - l) - c d' + f``, a damped forced
  oscillator; it holds while the push on it, ``k (d - l) + c d' - f``, lies in its static
  band ``[-f_bw, f_fw]`` (``eqn_friction``);
* **the shell slides** with sign ``s``: the centre of mass ``X = (m0 x0 + m1 x1)/M`` obeys
  ``M X'' = -F_s`` (the internal forces cancel; ``F_+ = f_fw``, ``F_- = -f_bw``) and
  ``mu d'' = -k (d - l) - c d' + f + (m1/M) F_s`` (``mu = m0 m1 / M``), and
  ``x0' = X' - (m1/M) d'``; the mode ends where ``x0'`` returns to zero.

Each mode's motion is the closed form of a constant-coefficient linear ODE, solved by SymPy
(``dsolve``, the initial state as symbols, so that numbers enter only at mpmath's
precision); the events (a force break, the shell stopping,
the push leaving the band) are the first roots of those closed forms, found with mpmath
at ``dps`` digits by a sign scan and ``findroot``. This is a second simulator for the
capsule, independent of :mod:`wormsym.simulate` (its tests compare the two).

:func:`pair_modes` is the same for two blocks that both touch the ground (the built-in
``spring-pair``: two masses on friction joined by a spring, driven by a periodic force):
each block holds (while its push lies in its band) or slides; one block sliding is a
damped oscillator in ``d`` with the other fixed, both sliding the centre-of-mass and
relative motion above with both frictions.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

import mpmath
import sympy as sp

__all__ = ["CapsuleModes", "capsule_modes", "pair_modes"]

t = sp.Symbol("t", real=True)


@dataclass(frozen=True)
class CapsuleModes:
    """The capsule's motion mode by mode, in closed form.

    Attributes
    ----------
    modes : list
        Per mode ``(t0, t1, kind)``: its start and end times (mpmath numbers) and
        ``"hold"``, ``"slide+"`` or ``"slide-"`` (the shell's state).
    state : tuple
        ``(x0, x1, x0', x1')`` at the end, mpmath numbers at ``dps`` digits.
    """

    modes: list
    state: tuple


Y0, W0 = sp.symbols("y0 w0", real=True)


@lru_cache(maxsize=64)
def _oscillator(a: sp.Expr, b: sp.Expr, g: sp.Expr):
    """``(y, y')`` as mpmath functions of ``(t, y0, w0)``: ``y'' + a y' + b y = g``.

    SymPy's ``dsolve`` with the initial values as symbols (numbers enter only when the
    functions are evaluated, at mpmath's precision: no 15-digit float inside a solve).
    """
    y = sp.Function("y")
    sol = sp.dsolve(
        sp.Eq(y(t).diff(t, 2) + a * y(t).diff(t) + b * y(t), g),
        y(t),
        ics={y(0): Y0, y(t).diff(t).subs(t, 0): W0},
    ).rhs
    return (
        sp.lambdify((t, Y0, W0), sol, "mpmath"),
        sp.lambdify((t, Y0, W0), sol.diff(t), "mpmath"),
    )


def _first_root(fn, span, dps: int, start_sign: int):
    """The first ``tau`` in ``(0, span]`` where ``fn`` leaves the sign ``start_sign``, or None.

    A scan of 400 cells brackets the first cell whose end has the other sign; ``findroot``
    (Anderson's method on the bracket) narrows it to ``dps`` digits.
    """
    mp = mpmath.mp
    n = 400
    prev_t = mp.mpf(0)
    for j in range(1, n + 1):
        tj = span * j / n
        if fn(tj) * start_sign < 0:
            return mp.findroot(fn, (prev_t, tj), solver="anderson", tol=mp.mpf(10) ** (-dps))
        prev_t = tj
    return None


def capsule_modes(
    masses: tuple[Fraction, Fraction],
    friction: tuple[Fraction, Fraction],
    spring: tuple[Fraction, Fraction],
    damping: Fraction,
    segments: list[tuple[Fraction, Fraction]],
    state: tuple,
    periods: int = 1,
    dps: int = 40,
) -> CapsuleModes:
    """The capsule's motion over ``periods`` periods of ``segments``, mode by mode.

    Parameters
    ----------
    masses : (m0, m1)
        Shell and internal mass.
    friction : (f_fw, f_bw)
        The shell's friction (``0 < f_fw <= f_bw``; the internal mass has none).
    spring : (k, l)
        Stiffness and rest length of ``d = x1 - x0``.
    damping : Fraction
        ``c >= 0``.
    segments : list of (duration, force)
        One period of the actuator force.
    state : (x0, x1, x0', x1')
        The start (numbers).
    periods : int
        Periods to run.
    dps : int
        mpmath's working digits for the events and the states.

    Returns
    -------
    CapsuleModes
    """
    out = pair_modes(
        masses, (friction, (Fraction(0), Fraction(0))), spring, damping, segments, state,
        periods, dps,
    )  # fmt: skip
    return CapsuleModes([(a, b, kind.split("/")[0]) for a, b, kind in out.modes], out.state)


def pair_modes(
    masses: tuple[Fraction, Fraction],
    friction: tuple[tuple[Fraction, Fraction], tuple[Fraction, Fraction]],
    spring: tuple[Fraction, Fraction],
    damping: Fraction,
    segments: list[tuple[Fraction, Fraction]],
    state: tuple,
    periods: int = 1,
    dps: int = 40,
) -> CapsuleModes:
    """Two blocks on friction joined by a spring and a damper, mode by mode in closed form.

    Block ``i`` (mass ``m_i``, friction ``friction[i] = (f_fw, f_bw)``, both 0 for a
    frictionless block, which never holds) is pushed by ``P_0 = k (d - l) + c d' - f`` and
    ``P_1 = -P_0`` (``d = x1 - x0``). At rest it holds while ``P_i`` lies in
    ``[-f_bw,i, f_fw,i]``, else it slides in the push's direction; a sliding block has the
    friction ``F_i = f_fw,i`` (forward) or ``-f_bw,i`` (backward) against it. One block
    sliding: ``m_i d'' = -k (d - l) - c d' + f + (F_0 if i = 0 else -F_1)``, the other fixed;
    both: ``M X'' = -(F_0 + F_1)`` and ``mu d'' = -k (d - l) - c d' + f + mu (F_0/m_0 -
    F_1/m_1)``. Events: a sliding block's velocity returning to 0, a holding block's push
    leaving its band, the force breaks. Arguments as :func:`capsule_modes`.

    Returns
    -------
    CapsuleModes
        ``kind`` of each mode is the pair of the blocks' states, e.g. ``"hold/slide+"``.
    """
    mpmath.mp.dps = dps + 10
    mp = mpmath.mp

    def num(r) -> mpmath.mpf:
        r = sp.Rational(r)
        return mp.mpf(int(r.p)) / int(r.q)

    m = [sp.Rational(x) for x in masses]
    fr = [(sp.Rational(a), sp.Rational(b)) for a, b in friction]
    free = [a == 0 and b == 0 for a, b in fr]
    k, rest = (sp.Rational(x) for x in spring)
    c = sp.Rational(damping)
    M = m[0] + m[1]
    mu = m[0] * m[1] / M
    nm, nM = [num(x) for x in m], num(M)
    nk, nl, nc = num(k), num(rest), num(c)
    x, v = [None, None], [None, None]
    x[0], x[1], v[0], v[1] = (q if isinstance(q, mpmath.mpf) else num(q) for q in state)
    modes = []
    clock = mp.mpf(0)
    tiny = mp.mpf(10) ** (-(dps - 5))
    kick = [0, 0]
    names = {-1: "slide-", 0: "hold", 1: "slide+"}
    for _ in range(periods):
        for dur, force in segments:
            f = sp.Rational(force)
            nf = num(f)
            left = num(dur)
            while left > tiny:
                P0 = nk * (x[1] - x[0] - nl) + nc * (v[1] - v[0]) - nf
                pushes = (P0, -P0)
                s = [0, 0]
                for i in (0, 1):
                    if free[i]:
                        s[i] = 2  # always moving, no friction
                    elif abs(v[i]) > tiny:
                        s[i] = 1 if v[i] > 0 else -1
                    elif kick[i]:
                        s[i] = kick[i]
                    elif -num(fr[i][1]) <= pushes[i] <= num(fr[i][0]):
                        s[i] = 0
                    else:
                        s[i] = 1 if pushes[i] > 0 else -1
                    if s[i] == 0:
                        v[i] = mp.mpf(0)
                kick = [0, 0]
                F = [0 if s[i] in (0, 2) else (fr[i][0] if s[i] > 0 else -fr[i][1]) for i in (0, 1)]
                d0, w0 = x[1] - x[0], v[1] - v[0]
                moving = [s[i] != 0 for i in (0, 1)]
                events = []  # (function of tau, sign it starts with, what it ends)
                if not any(moving):

                    def pos(tau, x=tuple(x)):
                        return list(x)

                    def vel(tau):
                        return [mp.mpf(0), mp.mpf(0)]
                elif moving[0] and moving[1]:
                    g = (k * rest + f + mu * (F[0] / m[0] - F[1] / m[1])) / mu
                    dfun, dder = _oscillator(c / mu, k / mu, g)
                    nF = [num(q) for q in F]
                    Xa = (nm[0] * x[0] + nm[1] * x[1]) / nM
                    Xd = (nm[0] * v[0] + nm[1] * v[1]) / nM

                    def pos(tau, Xa=Xa, Xd=Xd, nF=nF, dfun=dfun, d0=d0, w0=w0):
                        X = Xa + Xd * tau - (nF[0] + nF[1]) / nM * tau**2 / 2
                        dd = dfun(tau, d0, w0)
                        return [X - nm[1] / nM * dd, X + nm[0] / nM * dd]

                    def vel(tau, Xd=Xd, nF=nF, dder=dder, d0=d0, w0=w0):
                        Xv = Xd - (nF[0] + nF[1]) / nM * tau
                        dv = dder(tau, d0, w0)
                        return [Xv - nm[1] / nM * dv, Xv + nm[0] / nM * dv]
                else:
                    i = 0 if moving[0] else 1  # the sliding block; the other is fixed
                    j = 1 - i
                    extra = F[0] if i == 0 else -F[1]
                    dfun, dder = _oscillator(c / m[i], k / m[i], (k * rest + f + extra) / m[i])
                    xj = x[j]
                    sgn = -1 if i == 0 else 1  # x_i' = sgn d' (x_j fixed)

                    def pos(tau, xj=xj, i=i, dfun=dfun, d0=d0, w0=w0):
                        dd = dfun(tau, d0, w0)
                        out = [xj, xj]
                        out[i] = xj - dd if i == 0 else xj + dd
                        return out

                    def vel(tau, i=i, dder=dder, d0=d0, w0=w0, sgn=sgn):
                        out = [mp.mpf(0), mp.mpf(0)]
                        out[i] = sgn * dder(tau, d0, w0)
                        return out

                    def push_j(tau, j=j, dfun=dfun, dder=dder, d0=d0, w0=w0, nf=nf):
                        p0 = nk * (dfun(tau, d0, w0) - nl) + nc * dder(tau, d0, w0) - nf
                        return p0 if j == 0 else -p0

                    if not free[j]:
                        ffj, fbj = num(fr[j][0]), num(fr[j][1])
                        events.append((lambda u, pj=push_j, a=ffj: pj(u) - a, -1, ("kick", j, 1)))
                        events.append((lambda u, pj=push_j, b=fbj: pj(u) + b, 1, ("kick", j, -1)))
                for i in (0, 1):
                    if s[i] in (1, -1):
                        events.append((lambda u, i=i, vel=vel: vel(u)[i], s[i], ("stop", i, 0)))
                ends = []
                for fn, sign, what in events:
                    r = _first_root(fn, left, dps, sign)
                    if r is not None:
                        ends.append((r, what))
                tau, what = min([(left, None), *ends], key=lambda e: e[0])
                x, v = pos(tau), vel(tau)
                for i in (0, 1):
                    if s[i] == 0:
                        v[i] = mp.mpf(0)
                if what is not None:
                    kind_, i, sg = what
                    if kind_ == "stop":
                        v[i] = mp.mpf(0)
                    else:
                        kick[i] = sg
                modes.append(
                    (clock, clock + tau, "/".join("free" if q == 2 else names[q] for q in s))
                )
                clock += tau
                left -= tau
    return CapsuleModes(modes, (x[0], x[1], v[0], v[1]))
