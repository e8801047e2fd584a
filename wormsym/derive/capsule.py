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
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

import mpmath
import sympy as sp

__all__ = ["CapsuleModes", "capsule_modes"]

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
    mpmath.mp.dps = dps + 10
    mp = mpmath.mp

    def num(r) -> mpmath.mpf:
        r = sp.Rational(r)
        return mp.mpf(int(r.p)) / int(r.q)

    m0, m1 = (sp.Rational(x) for x in masses)
    ff, fb = (sp.Rational(x) for x in friction)
    k, rest = (sp.Rational(x) for x in spring)
    c = sp.Rational(damping)
    M = m0 + m1
    mu = m0 * m1 / M
    nm0, nm1, nM = num(m0), num(m1), num(M)
    nk, nl, nc, nff, nfb = num(k), num(rest), num(c), num(ff), num(fb)
    x0, x1, v0, v1 = (x if isinstance(x, mpmath.mpf) else num(x) for x in state)
    modes = []
    clock = mp.mpf(0)
    tiny = mp.mpf(10) ** (-(dps - 5))
    kick = 0  # the direction a shell at rest must slide in (a band just left), else 0
    for _ in range(periods):
        for dur, force in segments:
            f = sp.Rational(force)
            nf = num(f)
            left = num(dur)
            while left > tiny:
                if abs(v0) <= tiny:  # the shell at rest: does it hold?
                    v0 = mp.mpf(0)
                    push = nk * (x1 - x0 - nl) + nc * (v1 - v0) - nf
                    if kick:
                        s = kick
                    elif -nfb <= push <= nff:
                        s = 0
                    else:
                        s = 1 if push > 0 else -1
                else:
                    s = 1 if v0 > 0 else -1
                kick = 0
                d0, w0 = x1 - x0, v1 - v0
                if s == 0:
                    dfun, dder = _oscillator(c / m1, k / m1, (k * rest + f) / m1)
                    xa = x0

                    def pos(tau, xa=xa, dfun=dfun, d0=d0, w0=w0):
                        return xa, xa + dfun(tau, d0, w0)

                    def vel(tau, dder=dder, d0=d0, w0=w0):
                        return mp.mpf(0), dder(tau, d0, w0)

                    def band(tau, dfun=dfun, dder=dder, d0=d0, w0=w0, nf=nf):
                        return nk * (dfun(tau, d0, w0) - nl) + nc * dder(tau, d0, w0) - nf

                    hi = _first_root(lambda u: band(u) - nff, left, dps, -1)
                    lo = _first_root(lambda u: band(u) + nfb, left, dps, 1)
                    ends = [(r, sg) for r, sg in ((hi, 1), (lo, -1)) if r is not None]
                else:
                    Fs = ff if s > 0 else -fb
                    nFs = num(Fs)
                    dfun, dder = _oscillator(c / mu, k / mu, (k * rest + f + m1 / M * Fs) / mu)
                    Xa = (nm0 * x0 + nm1 * x1) / nM
                    Xd = (nm0 * v0 + nm1 * v1) / nM

                    def pos(tau, Xa=Xa, Xd=Xd, nFs=nFs, dfun=dfun, d0=d0, w0=w0):
                        X = Xa + Xd * tau - nFs / nM * tau**2 / 2
                        dd = dfun(tau, d0, w0)
                        return X - nm1 / nM * dd, X + nm0 / nM * dd

                    def vel(tau, Xd=Xd, nFs=nFs, dder=dder, d0=d0, w0=w0):
                        Xv = Xd - nFs / nM * tau
                        dv = dder(tau, d0, w0)
                        return Xv - nm1 / nM * dv, Xv + nm0 / nM * dv

                    r = _first_root(lambda u: vel(u)[0], left, dps, s)
                    ends = [] if r is None else [(r, 0)]
                tau, why = min([(left, 0), *ends], key=lambda e: e[0])
                (x0, x1), (v0, v1) = pos(tau), vel(tau)
                if s == 0:
                    v0 = mp.mpf(0)
                    kick = why  # the push left the band: the shell slides that way (or 0)
                elif ends and tau == ends[0][0]:
                    v0 = mp.mpf(0)  # the shell stopped
                kind = "hold" if s == 0 else ("slide+" if s > 0 else "slide-")
                modes.append((clock, clock + tau, kind))
                clock += tau
                left -= tau
    return CapsuleModes(modes, (x0, x1, v0, v1))
