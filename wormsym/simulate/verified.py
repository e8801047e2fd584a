"""The verified route: each mode's closed form in interval arithmetic (python-flint's arb balls).

The same modes as :mod:`wormsym.simulate.closed` (piecewise-constant actuator forces,
springs and dampers): within a mode the state ``w = (x, v, 1)`` obeys ``w' = A w`` with a
constant matrix ``A`` (the constant forcing in its last column), so ``w(t) = exp(A t) w(0)``.
Here every number is an arb ball ``[m +/- r]`` that is proved to contain the true value:
``exp(A t)`` is python-flint's ``arb_mat.exp`` (a rigorous enclosure, also for a ball
``t``), the model's data are exact rationals, and the working precision is
``digits * log2(10)`` bits plus guard bits.

Events are the closed-form route's: a sliding block's velocity returning to zero, a stuck
block's push (all forces but friction) leaving its static band ``[-f_bw, f_fw]``, and the
force breaks (exact rational times). Each is enclosed rigorously: the mode's time span is
covered by intervals ``I`` on which each event function ``g`` is either proved free of
zeros (``g(I)``, an arb enclosure, excludes 0), or proved to have exactly one (its values
at the ends of ``I`` have opposite signs and ``g'(I)`` excludes 0), and that zero is then
narrowed by the interval Newton operator ``N(I) = m - g(m) / g'(I)``. Where neither can
be proved on an interval shorter than ``SPLIT_LIMIT`` of the span (a tangency, two events
too close to be told apart, an event on a force break), the route refuses with one line
and says so: it never guesses. The mode after an event is decided only from enclosures
that decide it (a velocity or a push whose ball excludes the threshold); at the start,
while the state is still the model's exact rational one, a push exactly on a threshold is
decided exactly (the first non-zero derivative of the push, in rationals).

A frictionless block (``f_fw = f_bw = 0``) has the same equation whichever way it moves:
it has no velocity events (a velocity through zero changes nothing), so its stretch's
state is the sign of its velocity where the stretch starts.

The zeros of ``x_{k+1}' - x_k'`` (the extrema of ``d_k``, where actuator ``k``'s power
changes sign) are enclosed in the same way inside each mode; they split no mode, but give
the excursions' extrema and the positive work. Energy terms are closed forms of the same
balls (the dampers' by Van Loan's block exponential), so the balance
``sum W = sum D + sum D_c + dU + dKE`` holds within the enclosures.

python-flint is imported only here, when the route runs (the ``verified`` extra).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cached_property

import numpy as np

from wormsym.model.crawler import Block, Link
from wormsym.model.force import PiecewiseConstant, as_profile
from wormsym.model.params import ParameterError
from wormsym.simulate.closed import expm
from wormsym.simulate.common import SimulationError
from wormsym.simulate.ivp import EVENT_BASE, EVENTS_PER_SEGMENT, IvpChainResult, Stretch

#: the range of ``--digits``: the significant digits every reported enclosure must reach
DIGITS_RANGE = (6, 100)
#: the default of ``--digits``
DEFAULT_DIGITS = 30
#: guard bits above ``digits * log2(10)`` of the first attempt
GUARD_BITS = 64
#: each further attempt has this many times the guard bits
GUARD_GROWTH = 4
#: attempts at growing precision before the route refuses (enclosures still too wide)
ATTEMPTS = 3
#: an interval of the scan shorter than this fraction of the mode's span that still
#: decides nothing is a tangency or two events too close to be told apart: a refusal
SPLIT_LIMIT = 2.0**-60
#: scan intervals per ``1 / |A|`` (the fastest time scale of the mode), at most
STEPS_PER_SCALE = 4


def check_digits(digits: object) -> int:
    """``digits`` as an int in ``DIGITS_RANGE``, or a one-line ``ParameterError``."""
    lo, hi = DIGITS_RANGE
    text = str(digits).strip()
    ok = isinstance(digits, int) and not isinstance(digits, bool)
    ok = ok or (isinstance(digits, str) and text.isascii() and text.isdigit() and len(text) <= 4)
    if not ok or not lo <= int(text) <= hi:
        raise ParameterError(f"--digits must be an integer in [{lo}, {hi}], got {digits!r:.40}")
    return int(text)


def _flint():
    try:
        import flint
    except ModuleNotFoundError:
        raise ParameterError(
            "the verified route needs python-flint, which is not installed: pip install "
            "'wormsym[verified]' (from a checkout: pip install -e '.[verified]')"
        ) from None
    return flint


class UndecidedError(SimulationError):
    """The enclosures cannot decide what happens next: the route says so instead of guessing.

    A :class:`~wormsym.simulate.SimulationError` (one line on the command line, exit 2).
    """


@dataclass
class Balls:
    """The verified route's enclosures of one span (python-flint ``arb`` balls).

    Every entry below is an ``arb`` ball, or a tuple or list of them, unless it says
    otherwise.

    Attributes
    ----------
    x0, v0, x1, v1 : tuple
        Positions and velocities at the span's start and end.
    times : list
        The end time of each stretch (events and force breaks), in order.
    work, work_positive, dissipation, damping : list
        Per actuator (the first two), per block and per damper, over the span.
    d_min, d_max : list
        Per actuator, the least and largest ``d_k`` on the span.
    turns : list
        Per actuator, a list of the times where ``x_{k+1}' - x_k'`` changes sign inside a
        stretch (the turning points of ``d_k``).
    digits, prec : int
        The requested digits and the working precision in bits.
    masses : tuple
        The blocks' masses (exact rationals).
    springs : tuple
        ``(i, j, stiffness, rest_length)`` per spring (exact rationals).
    span : tuple
        ``(t0, t1)`` (exact rationals).
    """

    x0: tuple
    v0: tuple
    x1: tuple = ()
    v1: tuple = ()
    times: list = field(default_factory=list)
    work: list = field(default_factory=list)
    work_positive: list = field(default_factory=list)
    dissipation: list = field(default_factory=list)
    damping: list = field(default_factory=list)
    d_min: list = field(default_factory=list)
    d_max: list = field(default_factory=list)
    turns: list = field(default_factory=list)
    digits: int = DEFAULT_DIGITS
    prec: int = 0
    masses: tuple = ()
    springs: tuple = ()
    span: tuple = ()


@dataclass
class VerifiedChainResult(IvpChainResult):
    """The verified route's motion: the closed-form route's result, with its enclosures.

    The float properties (those of :class:`~wormsym.simulate.ivp.IvpChainResult`) are the
    balls' midpoints; ``balls`` holds the enclosures (:class:`Balls`).
    """

    balls: Balls | None = None

    @cached_property
    def enclosed(self) -> dict[str, object]:
        """:meth:`wormsym.simulate.verified.VerifiedChainResult.enclosures`, computed once."""
        return self.enclosures()

    def enclosures(self) -> dict[str, object]:
        """Every reported quantity of the span as a ball (or a list of balls).

        The keys of :meth:`wormsym.simulate.crawler.CrawlerRun.report` that are numbers
        (``X``, ``V``, the energy terms, the excursions, ``period_error``,
        ``energy_balance_residual``), and ``x_end``, ``v_end`` (the final state) and
        ``event_times`` (every stretch's end). ``damper_dissipation`` and
        ``spring_energy_change`` only with links.
        """
        b = self.balls
        assert b is not None
        flint = _flint()
        with flint.ctx.workprec(b.prec):
            q = lambda x: flint.arb(flint.fmpq(x.numerator, x.denominator))  # noqa: E731
            n = len(b.x0)
            M = sum(b.masses, Fraction(0))
            disp = [x1 - x0 for x0, x1 in zip(b.x0, b.x1, strict=True)]
            X = sum((q(m) * d for m, d in zip(b.masses, disp, strict=True)), flint.arb(0)) / q(M)
            V = X / q(b.span[1] - b.span[0])
            pairs = zip(b.masses, b.v0, b.v1, strict=True)
            ke = sum((q(m) * (v1 * v1 - v0 * v0) for m, v0, v1 in pairs), flint.arb(0)) / 2

            def stored(x):
                return sum(
                    (q(k) * (x[j] - x[i] - q(r)) ** 2 / 2 for i, j, k, r in b.springs),
                    flint.arb(0),
                )

            dU = stored(b.x1) - stored(b.x0)
            absolute = [2 * p - w for p, w in zip(b.work_positive, b.work, strict=True)]
            errs = [abs(v1 - v0) for v0, v1 in zip(b.v0, b.v1, strict=True)]
            errs += [abs((b.x1[k + 1] - b.x1[k]) - (b.x0[k + 1] - b.x0[k])) for k in range(n - 1)]
            err = errs[0]
            for e in errs[1:]:
                err = _max(err, e)
            zero = flint.arb(0)
            residual = sum(b.work, zero) - sum(b.dissipation, zero) - ke
            out: dict[str, object] = {
                "X": X,
                "V": V,
                "block_displacement": disp,
                "actuator_work": list(b.work),
                "actuator_work_positive": list(b.work_positive),
                "actuator_work_absolute": absolute,
                "dissipation": list(b.dissipation),
            }
            if self.links:
                residual = residual - sum(b.damping, zero) - dU
                out["damper_dissipation"] = list(b.damping)
                out["spring_energy_change"] = dU
            out |= {
                "kinetic_energy_change": ke,
                "excursion_min": list(b.d_min),
                "excursion_max": list(b.d_max),
                "E": [hi - lo for lo, hi in zip(b.d_min, b.d_max, strict=True)],
                "period_error": err,
                "energy_balance_residual": residual,
                "x_end": list(b.x1),
                "v_end": list(b.v1),
                "event_times": list(b.times),
            }
        return out


class _ArbChain:
    """The chain in exact rationals and in arb: masses, friction, links, forces."""

    def __init__(self, blocks: Sequence[Block], links: Sequence[Link], forces, flint) -> None:
        self.flint = flint
        self.n = n = len(blocks)
        q = Fraction
        self.m = [q(b.mass) for b in blocks]
        self.ff = [q(b.f_fw) for b in blocks]
        self.fb = [q(b.f_bw) for b in blocks]
        self.free = [b.f_fw == 0 and b.f_bw == 0 for b in blocks]
        self.forces = forces
        Fx = [[q(0)] * n for _ in range(n)]
        Fv = [[q(0)] * n for _ in range(n)]
        f0 = [q(0)] * n
        self.springs = [lk for lk in links if lk.kind == "spring"]
        self.dampers = [lk for lk in links if lk.kind == "damper"]
        for lk in self.springs:
            i, j = lk.blocks
            k, rest = q(lk.stiffness), q(lk.rest_length)
            for b, s in ((i, 1), (j, -1)):
                Fx[b][j] += s * k
                Fx[b][i] -= s * k
                f0[b] -= s * k * rest
        for lk in self.dampers:
            i, j = lk.blocks
            c = q(lk.damping)
            for b, s in ((i, 1), (j, -1)):
                Fv[b][j] += s * c
                Fv[b][i] -= s * c
        self.Fx, self.Fv, self.f0 = Fx, Fv, f0
        self.links = bool(links)

    def arb(self, x: Fraction):
        """The ball of the rational ``x`` at the working precision."""
        f = self.flint
        return f.arb(f.fmpq(x.numerator, x.denominator))

    def applied(self, fv: Sequence[Fraction]) -> list[Fraction]:
        """Per block ``F_i = f_{i-1} - f_i`` from the actuator forces."""
        F = [Fraction(0)] * self.n
        for k, f in enumerate(fv):
            F[k + 1] += f
            F[k] -= f
        return F

    def push_rows(self, fv: Sequence[Fraction]) -> list[list[Fraction]]:
        """Per block, every force but friction as a row on ``w = (x, v, 1)``."""
        const = self.applied(fv)
        return [self.Fx[i] + self.Fv[i] + [const[i] + self.f0[i]] for i in range(self.n)]


def _sign_of(b) -> int | None:
    """+1, -1 or 0 for a ball that is positive, negative or exactly 0; None if undecided."""
    if b > 0:
        return 1
    if b < 0:
        return -1
    return 0 if b.is_zero() else None


class _ArbMode:
    """One mode: ``A``, the event rows, the state at its start (balls, maybe exact)."""

    def __init__(self, chain: _ArbChain, state: list[int], fv, w0, wq, kicked=()) -> None:
        f = chain.flint
        n = chain.n
        N = 2 * n + 1
        self.chain, self.state, self.fv, self.n, self.N = chain, state, fv, n, N
        rows = chain.push_rows(fv)
        self.push = rows
        Aq = [[Fraction(0)] * N for _ in range(N)]
        fric = []
        for i in range(n):
            fr = chain.ff[i] if state[i] > 0 else -chain.fb[i] if state[i] < 0 else Fraction(0)
            fric.append(0 if chain.free[i] else fr)
            if state[i] != 0 or chain.free[i]:
                Aq[i][n + i] = Fraction(1)
                for c in range(2 * n):
                    Aq[n + i][c] = rows[i][c] / chain.m[i]
                Aq[n + i][2 * n] = (rows[i][2 * n] - fric[i]) / chain.m[i]
        self.fric = fric
        self.Aq = Aq
        self.A = f.arb_mat([[chain.arb(c) for c in r] for r in Aq])
        self.zero = all(c == 0 for r in Aq for c in r)
        self.w0, self.wq = w0, wq
        # blocks whose push just crossed a threshold: velocity and acceleration exactly 0
        self.kicked = tuple(kicked)
        self.scale = max((abs(float(c)) for r in Aq for c in r[: 2 * n]), default=0.0)

    def moving(self, i: int) -> bool:
        """Whether block ``i`` moves in this mode (slides, or is frictionless)."""
        return self.state[i] != 0 or self.chain.free[i]

    def w(self, t):
        """The state ball at local time ``t`` (an arb ball or a number).

        For a ball ``t = m +/- r``, the mean-value form ``w(m) + w'(t) (t - m)``: its radius
        grows by ``|w'| r`` (the motion's speed), not by ``|A| |w| r`` (a naive exponential
        of a ball matrix, tens of times wider here, which compounds from event to event).
        """
        if self.zero:
            return self.w0
        f = self.chain.flint
        if not isinstance(t, f.arb):
            t = f.arb(t)
        if t.rad() == 0:
            return (self.A * t).exp() * self.w0
        m = f.arb(t.mid())
        wm = (self.A * m).exp() * self.w0
        wd = self.A * ((self.A * t).exp() * self.w0)
        return wm + wd * (t - m)

    def row(self, r: Sequence[Fraction]):
        """A rational row as a 1 x N arb matrix."""
        return self.chain.flint.arb_mat([[self.chain.arb(c) for c in r]])

    def order(self, r: Sequence[Fraction]) -> tuple[int, int]:
        """``(j, s)``: the first derivative ``g^(j)(0) = r A^j w0`` that is not 0, its sign.

        Exact (rationals) while the state is the exact start; else from the balls (None if
        no derivative up to ``N - 1`` is decided non-zero; by Cayley-Hamilton ``g = 0``
        if all are exactly 0: returned as ``(N, 0)``).
        """
        if self.wq is not None:
            v = list(self.wq)
            for j in range(self.N):
                val = _dot(r, v)
                if val != 0:
                    return j, 1 if val > 0 else -1
                v = [_dot(row, v) for row in self.Aq]
            return self.N, 0
        M, v = self.row(r), self.w0
        for j in range(self.N):
            s = _sign_of((M * v)[0, 0])
            if s is None:
                break
            if s != 0:
                return j, s
            v = self.A * v
            if j == 0:
                for i in self.kicked:  # the push on its threshold: no acceleration yet
                    v[self.n + i, 0] = self.chain.flint.arb(0)
        raise UndecidedError(
            "a function of the motion starts at zero and its derivatives do not decide its "
            "sign (a tangency at a mode's start): the verified route cannot tell what follows"
        )


@dataclass
class _Fn:
    """An event function ``g = r . w - off`` of a mode: the mode ends where it crosses."""

    kind: str  # "stop", "break" or "vz"
    index: int
    row: list  # rationals, with the offset in the last entry
    direction: int  # stop/break: the slide direction after; vz: 0


def _functions(mode: _ArbMode) -> list[_Fn]:
    ch, n = mode.chain, mode.n
    out = []
    for i in range(n):
        if ch.free[i]:
            continue
        if mode.state[i] != 0:
            r = [Fraction(0)] * mode.N
            r[n + i] = Fraction(1)
            out.append(_Fn("stop", i, r, -mode.state[i]))
        elif ch.links:
            up = list(mode.push[i])
            up[-1] -= ch.ff[i]
            down = list(mode.push[i])
            down[-1] += ch.fb[i]
            out.append(_Fn("break", i, up, 1))
            out.append(_Fn("break", i, down, -1))
    return out


def _vz_functions(mode: _ArbMode) -> list[_Fn]:
    out = []
    n = mode.n
    for k in range(n - 1):
        if not (mode.moving(k) or mode.moving(k + 1)):
            continue  # d_k' = 0 throughout
        r = [Fraction(0)] * mode.N
        r[n + k + 1], r[n + k] = Fraction(1), Fraction(-1)
        out.append(_Fn("vz", k, r, 0))
    return out


class _Scanner:
    """The zeros of a mode's functions on ``[0, S]``, each enclosed or refused."""

    def __init__(self, mode: _ArbMode, fns: list[_Fn]) -> None:
        f = mode.chain.flint
        self.f, self.mode, self.fns = f, mode, fns
        self.R = f.arb_mat([[mode.chain.arb(c) for c in fn.row] for fn in fns]) if fns else None
        self.rows = [mode.row(fn.row) for fn in fns]
        self.drows = [r * mode.A for r in self.rows]
        # each function's order at 0 (0: g(0) != 0) and its sign just after 0
        self.start = [mode.order(fn.row) for fn in fns]
        self.jrows = []
        for r, (j, _) in zip(self.rows, self.start, strict=True):
            for _ in range(min(j, mode.N)):
                r = r * mode.A
            self.jrows.append(r)

    def values_at(self, w) -> list:
        """``g`` of every function at the state ball ``w`` (a list of balls)."""
        G = self.R * w
        return [G[e, 0] for e in range(len(self.fns))]

    def _classify(self, e: int, a, wI, ga, gb) -> str:
        """On ``[a, b]``: ``"free"`` (no zero in ``(a, b]``), ``"one"`` or ``"unknown"``."""
        j, s = self.start[e]
        if a.is_zero() and j > 0:
            if j >= self.mode.N:
                return "free"  # identically zero: it never crosses
            # Lagrange's remainder: g(t) = g^(j)(xi) t^j / j! for some xi in [0, t]
            d = (self.jrows[e] * wI)[0, 0]
            return "free" if _sign_of(d) == s and _sign_of(gb) == s else "unknown"
        gI = (self.rows[e] * wI)[0, 0]
        if gI > 0 or gI < 0:
            return "free"
        dI = (self.drows[e] * wI)[0, 0]
        if not (dI > 0 or dI < 0):
            return "unknown"
        sa, sb = _sign_of(ga), _sign_of(gb)
        if sa in (None, 0) or sb is None:
            return "unknown"
        return "one" if sb == 0 or sa != sb else "free"

    def newton(self, e: int, a, b, sa: int, certain: bool = True):
        """The zero of function ``e`` in ``[a, b]`` (one, proved), narrowed to a ball.

        Interval Newton where it contracts, bisection by the sign at the midpoint where it
        does not; it ends where neither narrows the ball any more (the state's own radius).
        ``certain=False``: ``g`` is monotone on ``[a, b]`` but a zero is not proved; the
        ball returned holds it if there is one, and ``None`` proves there is none.
        """
        f, mode = self.f, self.mode
        row, drow = self.rows[e], self.drows[e]
        I = a.union(b)
        for _ in range(600):
            m = f.arb(I.mid())
            gm = (row * mode.w(m))[0, 0]
            dI = (drow * mode.w(I))[0, 0]
            if dI > 0 or dI < 0:
                N = m - gm / dI
                if not N.overlaps(I):
                    if not certain:
                        return None  # every zero in I lies in N: there is none
                    raise UndecidedError("interval Newton left its bracket (an internal error)")
                J = N.intersection(I)
                if J.rad() < 0.5 * I.rad():
                    I = J
                    continue
            sm = _sign_of(gm)
            if sm is None:
                return I
            if sm == 0:
                return m
            I = m.union(I.upper()) if sm == sa else I.lower().union(m)
        return I

    def scan(self, S, first: bool) -> list[tuple[int, object]]:
        """The zeros on ``(0, S]`` (``S`` a ball: scanned to its upper end).

        ``first``: stop at the first interval with a zero (the mode's event), returning
        every zero in it; else every zero of every function. Returns
        ``[(function index, time ball), ...]`` in time order.
        """
        f, mode = self.f, self.mode
        if not self.fns:
            return []
        S_hi = S.upper()
        span = float(S_hi)
        if span <= 0:
            return []
        hmax = span if mode.scale == 0 else min(span, 1.0 / (STEPS_PER_SCALE * mode.scale))
        hmin = SPLIT_LIMIT * span
        found: list[tuple[int, object]] = []
        a = f.arb(0)
        wa = mode.w0
        ga = self.values_at(wa)
        h = hmax
        cache: dict = {}
        steps = 0

        def step(h):
            # exp(A h) and exp(A [0, h]), once per step length (the scan only decides signs;
            # the zeros themselves are narrowed from the closed form, ``newton``)
            if h not in cache:
                H = f.arb(h)
                cache[h] = ((mode.A * H).exp(), (mode.A * f.arb(0).union(H)).exp())
            return cache[h]

        while True:
            b = a + f.arb(h)
            last = not b < S_hi
            if last:
                b = S_hi
                wb, wI = mode.w(b), mode.w(a.union(b))
            else:
                Eh, EI = step(h)
                wb, wI = Eh * wa, EI * wa
            gb = self.values_at(wb)
            kinds = [self._classify(e, a, wI, ga[e], gb[e]) for e in range(len(self.fns))]
            ends: list[tuple[int, object]] = []
            if last and not first and "unknown" in kinds:
                # the turning points at the mode's end: a zero on the end itself (d_k' = 0
                # where a block stops) leaves g(S) undecided; where g is monotone on the
                # interval, interval Newton encloses the zero it may have there (a ball
                # that then merges with the end) or proves there is none
                for e, k in enumerate(kinds):
                    if k == "unknown" and _sign_of(ga[e]) not in (None, 0):
                        dI = (self.drows[e] * wI)[0, 0]
                        if dI > 0 or dI < 0:
                            z = self.newton(e, a, b, _sign_of(ga[e]), certain=False)
                            kinds[e] = "free" if z is None else "end"
                            if z is not None:
                                ends.append((e, z))
            if "unknown" in kinds:
                h *= 0.5
                if steps:  # a fresh state at a, from the closed form
                    wa, steps = mode.w(a), 0
                    ga = self.values_at(wa)
                if h < hmin:
                    what = ", ".join(
                        f"{self.fns[e].kind} {self.fns[e].index}"
                        for e, k in enumerate(kinds)
                        if k == "unknown"
                    )
                    raise UndecidedError(
                        f"an event ({what}) cannot be separated {float(a.mid()):.6g} after a "
                        "mode's start (a tangency, or two events closer than the enclosures "
                        "tell apart): the verified route refuses rather than guess"
                    )
                continue
            hits = [
                (e, self.newton(e, a, b, _sign_of(ga[e]) or self.start[e][1]))
                for e, k in enumerate(kinds)
                if k == "one"
            ]
            hits += ends
            hits.sort(key=lambda p: float(p[1].mid()))
            if hits and first:
                return hits
            found.extend(hits)
            if last:
                return found
            a, ga, wa = b, gb, wb
            steps += 1
            h = min(2 * h, hmax)


def _decide_rest(chain: _ArbChain, i: int, push) -> int:
    """A block at rest under ``push`` (ball or rational): +1, -1 or 0, decided or refused."""
    ff, fb = chain.ff[i], chain.fb[i]
    if isinstance(push, Fraction):
        return 1 if push > ff else -1 if push < -fb else 0
    a_ff, a_fb = chain.arb(ff), chain.arb(fb)
    if push > a_ff:
        return 1
    if push < -a_fb:
        return -1
    if push < a_ff and push > -a_fb:
        return 0
    raise UndecidedError(
        f"block {i} at rest is pushed within round-off of a static threshold "
        f"(push {push.str(8)}, band [-{fb}, {ff}]): the enclosure does not decide whether it "
        "slides"
    )


def _dot(r, v):
    return sum((a * b for a, b in zip(r, v, strict=True)), Fraction(0))


def _regime(
    chain: _ArbChain, fv, w0, wq, kick: dict[int, int], moving: dict[int, int]
) -> list[int]:
    """The blocks' states at a mode's start.

    ``moving``: blocks known to slide on (their velocity's sign, proved); ``kick``:
    blocks whose push just left the band. The others are at rest and decided by their
    push; at the exact start a push exactly on a threshold is decided by its first
    non-zero derivative under the regime of the rest (iterated).
    """
    n = chain.n
    rows = chain.push_rows(fv)
    state = [0] * n
    rest = []
    for i in range(n):
        if chain.free[i]:
            state[i] = 0
            continue
        if i in moving:
            state[i] = moving[i]
        elif i in kick:
            state[i] = kick[i]
        else:
            if wq is not None:
                push = _dot(rows[i], wq)
            else:
                push = (chain.flint.arb_mat([[chain.arb(c) for c in rows[i]]]) * w0)[0, 0]
            state[i] = _decide_rest(chain, i, push)
            if state[i] == 0:
                rest.append((i, push))
    if wq is None:
        return state
    for _ in range(n + 1):  # exact start: a push on its threshold, moving out, slides
        changed = False
        probe = _ArbMode(chain, state, fv, w0, wq)
        for i, push in rest:
            if state[i] != 0:
                continue
            for thr, d in ((chain.ff[i], 1), (-chain.fb[i], -1)):
                if push == thr:
                    r = list(rows[i])
                    r[-1] -= thr
                    _, s = probe.order(r)
                    if s == d:
                        state[i], changed = d, True
        if not changed:
            return state
    return state


def _min(a, b):
    lo = a.lower() if a.lower() < b.lower() else b.lower()
    hi = a.upper() if a.upper() < b.upper() else b.upper()
    return lo.union(hi)


def _max(a, b):
    lo = b.lower() if a.lower() < b.lower() else a.lower()
    hi = b.upper() if a.upper() < b.upper() else a.upper()
    return lo.union(hi)


def _nonneg(x):
    if x >= 0:
        return x
    if x <= 0:
        return x * 0
    return x.upper().union(x * 0)


def simulate_chain_verified(
    blocks: Sequence[Block],
    forces: Sequence[PiecewiseConstant],
    links: Sequence[Link],
    state: tuple[Sequence, Sequence],
    t_span: tuple[Fraction, Fraction],
    digits: int = DEFAULT_DIGITS,
    prec: int | None = None,
) -> VerifiedChainResult:
    """A chain with links, mode by mode in closed form, every number an arb enclosure.

    Parameters
    ----------
    blocks : sequence of wormsym.model.crawler.Block
        Rear to front, exact rationals (frictionless blocks allowed).
    forces : sequence of PiecewiseConstant
        The ``N - 1`` actuator forces, rational and piecewise constant.
    links : sequence of wormsym.model.crawler.Link
        Springs and dampers (none is fine).
    state : (x0, v0)
        At ``t_span[0]``: rationals (the model's start) or arb balls (a previous span's end).
    t_span : (t0, t1)
        Rational times.
    digits : int
        The digits the enclosures are asked for (sets the working precision).
    prec : int, optional
        The working precision in bits (default ``digits * log2(10) + GUARD_BITS``).

    Returns
    -------
    VerifiedChainResult
        Float stretches (the balls' midpoints) and ``balls``.

    Raises
    ------
    ParameterError
        A force that is not piecewise constant and rational, or python-flint missing.
    SimulationError
        An event the enclosures cannot separate or decide (one line saying which), or
        the motion chatters.
    """
    flint = _flint()
    n = len(blocks)
    fs = list(forces)
    if len(fs) != n - 1:
        raise ParameterError(f"{n} blocks need N - 1 = {n - 1} actuator forces, got {len(fs)}")
    for k, f in enumerate(fs):
        if not isinstance(f, PiecewiseConstant) or not all(
            isinstance(c, int | Fraction) for c in (*f.breaks, *f.values)
        ):
            raise ParameterError(
                f"actuator {k}: the verified route needs a rational piecewise-constant force"
            )
    for k, lk in enumerate(links):
        if not all(0 <= b < n for b in lk.blocks):
            raise ParameterError(f"link {k} joins blocks {lk.blocks}; the blocks are 0 to {n - 1}")
    t0, t1 = Fraction(t_span[0]), Fraction(t_span[1])
    if not t1 > t0:
        raise ParameterError(f"t_span must have t1 > t0, got ({t0}, {t1})")
    bits = prec or math.ceil(digits * math.log2(10)) + GUARD_BITS
    with flint.ctx.workprec(bits):
        chain = _ArbChain(blocks, links, fs, flint)
        x0, v0 = state
        exact = all(isinstance(c, int | Fraction) for c in (*x0, *v0))
        if exact:
            wq = [Fraction(c) for c in (*x0, *v0)] + [Fraction(1)]
            w0 = flint.arb_mat([[chain.arb(c)] for c in wq])
        else:
            wq = None
            w0 = flint.arb_mat([[c] for c in (*x0, *v0)] + [[flint.arb(1)]])
        balls, stretches = _run(chain, fs, w0, wq, (t0, t1))
        balls.digits, balls.prec, balls.span = digits, bits, (t0, t1)
        balls.masses = tuple(Fraction(b.mass) for b in blocks)
        balls.springs = tuple(
            (lk.blocks[0], lk.blocks[1], Fraction(lk.stiffness), Fraction(lk.rest_length))
            for lk in chain.springs
        )
    profiles = tuple(as_profile(f) for f in fs)
    fblocks = tuple(Block(float(b.mass), float(b.f_fw), float(b.f_bw)) for b in blocks)
    return VerifiedChainResult(fblocks, profiles, stretches, 0.0, tuple(links), balls)


def _cuts(forces: Sequence[PiecewiseConstant], t0: Fraction, t1: Fraction) -> list:
    """``[(a, b, forces on [a, b)), ...]``: the force segments, equal neighbours merged."""
    pts = sorted({t0, t1, *(s[0] for f in forces for s in f.segments(t0, t1))})
    out: list = []
    for a, b in zip(pts, pts[1:], strict=False):
        fv = [Fraction(f((a + b) / 2)) for f in forces]
        if out and out[-1][2] == fv:
            out[-1] = (out[-1][0], b, fv)
        else:
            out.append((a, b, fv))
    return out


def _run(chain: _ArbChain, forces, w0, wq, span) -> tuple[Balls, list[Stretch]]:
    f = chain.flint
    n = chain.n
    cuts = _cuts(forces, *span)
    max_events = EVENT_BASE + EVENTS_PER_SEGMENT * n * len(cuts)
    balls = Balls(
        tuple(w0[i, 0] for i in range(n)),
        tuple(w0[n + i, 0] for i in range(n)),
        work=[f.arb(0)] * (n - 1),
        work_positive=[f.arb(0)] * (n - 1),
        dissipation=[f.arb(0)] * n,
        damping=[f.arb(0)] * len(chain.dampers),
        turns=[[] for _ in range(n - 1)],
    )
    d_start = [w0[k + 1, 0] - w0[k, 0] for k in range(n - 1)]
    balls.d_min, balls.d_max = list(d_start), list(d_start)
    stretches: list[Stretch] = []
    start, exact, whole = w0, wq is not None, []
    for a, b, fv in cuts:
        record = (balls, stretches, max_events, span)
        w1, wq1, trace = _segment(chain, (w0, wq), (a, b), fv, record)
        if wq is None and any(not m.zero for m, *_ in trace):
            w1 = _narrowed(chain, w0, w1, trace, [(a, b, fv)])
        w0, wq = w1, wq1
        whole += trace
    if not exact and len(cuts) > 1 and any(not m.zero for m, *_ in whole):
        # the same over the whole span: the balls then grow with the span's own Jacobian,
        # not with the product of its segments' (each wrapped in absolute values)
        w0 = _narrowed(chain, start, w0, whole, cuts)
    balls.x1 = tuple(w0[i, 0] for i in range(n))
    balls.v1 = tuple(w0[n + i, 0] for i in range(n))
    return balls, stretches


def _segment(chain: _ArbChain, start, cut, fv, record=None):
    """One force segment ``[a, b)`` from the state ``start = (w0, wq)``, mode by mode.

    ``record = (balls, stretches, max_events, span)`` collects the stretches and the
    energy terms (``None``: only the motion). Returns the state at ``b`` (balls, and the
    exact state if nothing moved) and the trace ``[(mode, event function or None, te,
    state at the mode's start), ...]``.
    """
    f, n = chain.flint, chain.n
    (w0, wq), (a, b) = start, cut
    tc = f.arb(chain.arb(a))
    moving: dict[int, int] = {}
    kick: dict[int, int] = {}
    trace: list = []
    for i in range(n):  # at a cut, the sliding blocks slide on (proved v != 0)
        if not chain.free[i]:
            s = _sign_of(w0[n + i, 0]) if wq is None else _sgn(wq[n + i])
            if s is None:
                raise UndecidedError(
                    f"block {i}'s velocity at the force break t = {a} is within its "
                    "enclosure of zero: the verified route cannot tell whether it slides"
                )
            if s:
                moving[i] = s
    while True:
        if record is not None and len(record[1]) >= record[2]:
            span = record[3]
            raise SimulationError(
                f"more than {record[2]} events on [{span[0]}, {span[1]}]: the motion chatters"
            )
        if len(trace) > EVENT_BASE:
            raise SimulationError(f"more than {EVENT_BASE} events on [{a}, {b}]: it chatters")
        state = _regime(chain, fv, w0, wq, kick, moving)
        mode = _ArbMode(chain, state, fv, w0, wq, kick)
        S = chain.arb(b) - tc
        scan = _Scanner(mode, _functions(mode))
        hits = scan.scan(S, first=True) if not mode.zero else []
        fn = None
        if hits:
            te = hits[0][1]
            if not te < S:
                raise UndecidedError(
                    f"an event falls on the force break t = {b} within its enclosure: the "
                    "verified route cannot tell which comes first"
                )
            rest = [h for h in hits[1:] if h[1].overlaps(te)]
            if rest:
                raise UndecidedError(
                    f"two events near t = {float((tc + te).mid()):.12g} cannot be told "
                    "apart by their enclosures (simultaneous stops, or a tangency): the "
                    "verified route refuses rather than guess"
                )
            fn = scan.fns[hits[0][0]]
        else:
            te = S
        w1 = mode.w(te)
        w1 = _fix(mode, w0, w1, f)
        kick, moving = {}, {}
        if fn is not None:
            i = fn.index
            if fn.kind == "stop":
                w1[n + i, 0] = f.arb(0)
            else:
                kick[i] = fn.direction
            for j in range(n):
                if mode.state[j] != 0 and not (fn.kind == "stop" and j == i):
                    moving[j] = mode.state[j]
        trace.append((mode, fn, te, w0))
        if record is not None:
            balls, stretches = record[0], record[1]
            stretches.append(_stretch(mode, tc, te, w0, w1, balls))
            balls.times.append(tc + te if hits else chain.arb(b))  # a break: exact
        w0 = w1
        if not mode.zero:
            wq = None
        if fn is None:
            return w0, wq, trace
        tc = tc + te


def _narrowed(chain: _ArbChain, wa, wb, trace, cuts):
    """The state at the end of ``cuts``' segments, narrowed by the mean-value form.

    Ball arithmetic treats an event time and the state it came from as independent, so the
    balls grow from event to event although the motion may contract. The map ``w_a -> w_b``
    over the segments is smooth on the start ball, its modes fixed (the ball run proved
    them), so ``w_b(x) in w_b(c) + J (x - c)`` with ``c`` the start's midpoint, ``w_b(c)``
    the same segments from the point ``c`` and ``J`` an enclosure of the Jacobian over the
    ball: per event mode ``Phi(te) + w'(te) dte/dw``, ``dte/dw = -r Phi(te) / (r w'(te))``
    (the implicit function), a mode that ends at a force break ``Phi(S)`` and ``-w'(S)``
    times its start time's gradient (0 again after the break: an exact time). The result
    is intersected with the ball run's: both hold the state.
    """
    f, n = chain.flint, chain.n
    N = 2 * n + 1
    c = f.arb_mat([[f.arb(wa[r, 0].mid())] for r in range(N)])
    wc, tc_trace = c, []
    try:
        for a, b, fv in cuts:
            wc, _, part = _segment(chain, (wc, None), (a, b), fv)
            tc_trace += part
    except SimulationError:
        return wb  # the midpoint's own run undecided: keep the ball run's state
    sig = [(m.state, None if fn is None else (fn.kind, fn.index)) for m, fn, *_ in trace]
    if sig != [(m.state, None if fn is None else (fn.kind, fn.index)) for m, fn, *_ in tc_trace]:
        return wb
    J = f.arb_mat(N, N)
    for r in range(N):
        J[r, r] = f.arb(1)
    dt = f.arb_mat(1, N)  # the gradient of the mode's start time (0 at the cut)
    for mode, fn, te, w0 in trace:
        if mode.zero:  # nothing moves, to the next break (an exact time)
            dt = f.arb_mat(1, N)
            continue
        A = mode.A
        Phi = (A * te).exp()
        wd = A * (Phi * w0)  # w'(te)
        if fn is None:  # to the cut: w_b = Phi(b - tc) w, with tc's gradient dt
            J = Phi * J - wd * dt
            dt = f.arb_mat(1, N)  # the next mode starts at the cut: an exact time
            continue
        row = mode.row(fn.row)
        gd = (row * wd)[0, 0]  # g'(te): excludes 0 (the event's Newton proved it)
        if not (gd > 0 or gd < 0):
            return wb
        grad = (row * Phi) * (f.arb(-1) / gd)  # dte/dw, 1 x N
        Jk = Phi + wd * grad
        for i in range(n):  # blocks held in the mode keep their state exactly
            if not mode.moving(i):
                for col in range(N):
                    Jk[i, col] = f.arb(1 if col == i else 0)
                    Jk[n + i, col] = f.arb(1 if col == n + i else 0)
        if fn.kind == "stop":  # the stopped velocity is 0 whatever the start
            for col in range(N):
                Jk[n + fn.index, col] = f.arb(0)
        for col in range(N):
            Jk[2 * n, col] = f.arb(1 if col == 2 * n else 0)
        dt = dt + grad * J
        J = Jk * J
    aff = wc + J * (wa - c)
    out = f.arb_mat(wb)
    for r in range(N):
        x, y = wb[r, 0], aff[r, 0]
        if not x.overlaps(y):
            raise UndecidedError(
                "the verified route's two enclosures of one state are disjoint (an internal "
                "error: please report it)"
            )
        out[r, 0] = x.intersection(y)
    return out


def _sgn(x: Fraction) -> int:
    return 1 if x > 0 else -1 if x < 0 else 0


def _fix(mode: _ArbMode, w0, w1, f):
    """Blocks at rest in the mode keep their exact position and velocity."""
    n = mode.n
    out = f.arb_mat(w1)
    for i in range(n):
        if not mode.moving(i):
            out[i, 0] = w0[i, 0]
            out[n + i, 0] = w0[n + i, 0]
    out[2 * n, 0] = f.arb(1)
    return out


def _stretch(mode: _ArbMode, tc, te, w0, w1, balls: Balls) -> Stretch:
    """The mode as a float :class:`~wormsym.simulate.ivp.Stretch`; its balls into ``balls``."""
    ch, n = mode.chain, mode.n
    f = ch.flint
    # the zeros of d_k' inside the mode: pieces on which each d_k is monotone
    zeros: dict[int, list] = {k: [] for k in range(n - 1)}
    vz = _vz_functions(mode)
    if vz and not mode.zero:
        sc = _Scanner(mode, vz)
        for e, tz in sc.scan(te, first=False):
            zeros[vz[e].index].append(tz)
            balls.turns[vz[e].index].append(tc + tz)
    work, wpos = [], []
    for k in range(n - 1):
        fk = ch.arb(mode.fv[k])
        # merged where they overlap, and with an end they overlap: then each ball holds a
        # time of the mode where d_k takes a value, and between two of them d_k is monotone
        pts: list = []
        for tz in zeros[k]:
            if pts and tz.overlaps(pts[-1]):
                pts[-1] = pts[-1].union(tz)
            else:
                pts.append(tz)
        pts = [p.union(f.arb(0)) if p.overlaps(f.arb(0)) else p for p in pts]
        pts = [p.union(te) if p.overlaps(te) else p for p in pts]
        ds = [w0[k + 1, 0] - w0[k, 0]]
        for p in pts:
            w = mode.w(p)
            ds.append(w[k + 1, 0] - w[k, 0])
        ds.append(w1[k + 1, 0] - w1[k, 0])
        wk = fk * (ds[-1] - ds[0])
        wp = f.arb(0)
        for da, db in zip(ds, ds[1:], strict=False):
            wp = wp + _nonneg(fk * (db - da))
        for d in ds[1:]:
            balls.d_min[k] = _min(balls.d_min[k], d)
            balls.d_max[k] = _max(balls.d_max[k], d)
        balls.work[k] = balls.work[k] + wk
        balls.work_positive[k] = balls.work_positive[k] + wp
        work.append(wk)
        wpos.append(wp)
    diss = []
    for i in range(n):
        dx = w1[i, 0] - w0[i, 0]
        d = ch.arb(abs(mode.fric[i])) * dx * mode.state[i] if not ch.free[i] else f.arb(0)
        balls.dissipation[i] = balls.dissipation[i] + d
        diss.append(d)
    damp = []
    for k, lk in enumerate(ch.dampers):
        c = _damper(mode, lk, te)
        balls.damping[k] = balls.damping[k] + c
        damp.append(c)
    fl = lambda b: float(b.mid())  # noqa: E731
    state = list(mode.state)
    for i in range(n):
        if ch.free[i]:
            s = _sign_of(w0[n + i, 0])
            acc = (mode.A * w0)[n + i, 0]
            state[i] = s if s else (_sign_of(acc) or 0)
    A = np.array([[float(c) for c in r] for r in mode.Aq])
    wf = np.array([fl(w0[i, 0]) for i in range(mode.N)])
    t0f = fl(tc)

    def dense(t, A=A, wf=wf, t0f=t0f):
        ts = np.atleast_1d(np.asarray(t, dtype=float)) - t0f
        r = np.array([(expm(A * s) @ wf)[: 2 * n] for s in ts]).T
        return r[:, 0] if np.ndim(t) == 0 else r

    rel = tuple(tuple(fl(tc + z) for z in zeros[k]) for k in range(n - 1))
    return Stretch(
        t0=t0f,
        t1=fl(tc + te),
        x0=tuple(fl(w0[i, 0]) for i in range(n)),
        v0=tuple(fl(w0[n + i, 0]) for i in range(n)),
        x1=tuple(fl(w1[i, 0]) for i in range(n)),
        v1=tuple(fl(w1[n + i, 0]) for i in range(n)),
        state=tuple(int(s) for s in state),
        edge=(0,) * n,
        force=tuple(float(c) for c in mode.fv),
        work=tuple(fl(c) for c in work),
        work_positive=tuple(fl(c) for c in wpos),
        dissipation=tuple(fl(c) for c in diss),
        rel_zeros=rel,
        dense=dense,
        damping=tuple(fl(c) for c in damp),
    )


def _damper(mode: _ArbMode, lk: Link, te):
    """``int_0^te c (v_j - v_i)^2 dt`` by Van Loan's block exponential, in arb."""
    f, n, N = mode.chain.flint, mode.n, mode.N
    if mode.zero:
        return f.arb(0)
    i, j = lk.blocks
    q = [Fraction(0)] * N
    q[n + j] += 1
    q[n + i] -= 1
    c = Fraction(lk.damping)
    M = [[Fraction(0)] * (2 * N) for _ in range(2 * N)]
    for r in range(N):
        for s in range(N):
            M[r][s] = -mode.Aq[s][r]
            M[r][N + s] = c * q[r] * q[s]
            M[N + r][N + s] = mode.Aq[r][s]
    Ma = f.arb_mat([[mode.chain.arb(x) for x in row] for row in M])
    E = (Ma * te).exp()
    E12 = f.arb_mat([[E[r, N + s] for s in range(N)] for r in range(N)])
    E22 = f.arb_mat([[E[N + r, N + s] for s in range(N)] for r in range(N)])
    G = E22.transpose() * E12
    val = (mode.w0.transpose() * G * mode.w0)[0, 0]
    return _nonneg(val)


def ball_json(x, digits: int) -> dict[str, object]:
    """``{"mid": decimal string, "rad": float}``: a ball that contains the enclosure ``x``.

    The midpoint is printed to ``digits + 3`` significant digits; the radius bounds the
    distance from that decimal to every point of ``x`` (its rounding included), rounded up.
    """
    flint = _flint()
    with flint.ctx.workprec(4 * digits + 128):
        mid = x.mid().str(digits + 3, radius=False)
        rad = float((x - flint.arb(mid)).abs_upper())
    return {"mid": mid, "rad": math.nextafter(rad, math.inf) if rad else 0.0}


def ball_text(x, digits: int) -> str:
    """The enclosure ``x`` as text: the digits it guarantees (at most ``digits``), its radius.

    python-flint's ``[m +/- r]``; an exact value prints as its digits alone.
    """
    return x.str(digits, radius=True)


def enclosure_text(ball: dict, digits: int) -> str:
    """A ``{"mid", "rad"}`` of the JSON report as text: ``[digits +/- radius]``.

    Only the digits the ball guarantees are printed (python-flint's decimal output of the
    ball ``mid +/- rad``, at most ``digits + 3`` of them); an exact value prints alone.
    """
    flint = _flint()
    with flint.ctx.workprec(4 * digits + 128):
        return flint.arb(ball["mid"], ball["rad"]).str(digits + 3, radius=True)
