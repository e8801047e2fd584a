"""N blocks on a line under force-controlled actuators: the exact event-driven route.

The physics
-----------
Blocks ``0 .. N-1`` sit on a line, rear to front. Block ``i`` has mass ``m_i`` and its
own asymmetric Coulomb friction (``eqn_friction``): a kinetic force ``f_fw_i``
against forward sliding (``x_i' > 0``), ``f_bw_i`` against backward sliding, and at
rest static friction that holds the block while the applied force ``F_i`` lies in
the band ``[-f_bw_i, f_fw_i]``. A push exactly at an end of the band (``F_i = f_fw_i``
or ``F_i = -f_bw_i``) does not move a block at rest: static friction reaches its
kinetic value there, and the motion is the boundary of the sliding case (recorded
as ``edge``). Actuator ``k`` (``0 .. N-2``) joins blocks ``k`` and ``k + 1`` and pushes
block ``k + 1`` forward and block ``k`` backward with the signed force ``f_k(t)``::

    F_i(t) = f_{i-1}(t) - f_i(t)        (f_{-1} = f_{N-1} = 0)

so for ``N = 2`` the applied forces are ``(-f, f)``, the paper's ``eqn_dyn``.

Why each block is decided on its own
------------------------------------
The actuators are *force-controlled*: ``f_k(t)`` is a given function of time, not
a constraint between the blocks. So ``F_i(t)`` is known in advance, whatever the
blocks do, and block ``i`` obeys the scalar equation
``m_i x_i'' = F_i(t) - friction_i(x_i', F_i(t))`` with no other block in it. When
several blocks are stuck at once, each one is stuck iff its own ``F_i`` lies in its
own static band, and its static friction is ``-F_i``: nothing about the other
blocks enters (unlike rigid or position-controlled links, where stuck blocks form a
cluster whose friction forces are a complementarity problem). The chain is thus
``N`` independent one-block problems on a shared clock; the coupling appears only in
the excursions ``d_k = x_{k+1} - x_k`` and in the actuators' power
``f_k (x_{k+1}' - x_k')``. :func:`simulate_chain` uses exactly this: each block is
integrated event to event on the breaks of its two actuators.

Exactness
---------
Between events each block's acceleration is constant, so its velocity is linear and
its position quadratic; the events (force breaks, velocity zeros ``t - v/a``) are
rational functions of the data. With int / :class:`~fractions.Fraction` inputs every
number below is a Fraction and the result is exact (no tolerance anywhere); with
floats it is accurate to round-off (a velocity zero within ``SNAP`` of a break is
taken at the break).

Examples
--------
>>> from fractions import Fraction as Fr
>>> from wormsym.simulate import Block, PiecewiseConstant, simulate_chain
>>> worm = [Block(1, Fr(1, 10), 1)] * 2          # the paper's worm: N = 2, unit masses
>>> f = PiecewiseConstant((0, 1, 10, 11, 20), (Fr(4, 5), 0, Fr(-4, 5), 0), periodic=True)
>>> r = simulate_chain(worm, [f], x0=[0, 0], v0=[0, 0], t_span=(0, 20))
>>> r.com_distance, r.actuator_work, r.dissipation   # exact Fractions
(Fraction(14, 5), [Fraction(14, 25)], [Fraction(7, 25), Fraction(7, 25)])
>>> [m["state"] for m in r.modes(1)]
['forward', 'stuck']

The float route is the same call with float inputs (or ``exact=False``); the ODE
route for the same chain is :func:`wormsym.simulate.ivp.integrate_chain`.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from fractions import Fraction

from wormsym.model.crawler import Block
from wormsym.model.force import PiecewiseConstant
from wormsym.model.params import Number, ParameterError, as_number
from wormsym.simulate.common import ChainQuantities, SimulationError, to_float

SNAP = 64 * 2.220446049250313e-16  #: float route: a velocity zero this close (rel.) to a break
STATE_NAMES = {1: "forward", -1: "backward", 0: "stuck"}
#: Largest magnitude a float result may reach (beyond it the energy balance overflows).
FLOAT_LIMIT = 1e150


@dataclass
class Track:
    """The motion of one block, piece by piece (parallel lists, one entry per piece).

    On piece ``j`` (``t0[j] <= t <= t1[j]``) the block has constant acceleration
    ``a[j]``: ``x(t) = x0[j] + v0[j] s + a[j] s^2 / 2``, ``v = v0[j] + a[j] s`` with
    ``s = t - t0[j]``; ``x1, v1`` are the values at ``t1`` (``v1 = 0`` exactly where the
    block comes to rest). ``state`` is ``+1`` (sliding forward), ``-1`` (backward) or
    ``0`` (stuck); ``edge`` is ``+1`` / ``-1`` for a stuck block pushed exactly at its
    forward / backward static threshold (else 0). ``fl`` is the force of the actuator
    behind the block (pushing it forward; 0 for block 0), ``fr`` that of the actuator
    in front of it (pushing it backward; 0 for the front block), ``F = fl - fr``.
    """

    t0: list = field(default_factory=list)
    t1: list = field(default_factory=list)
    x0: list = field(default_factory=list)
    v0: list = field(default_factory=list)
    x1: list = field(default_factory=list)
    v1: list = field(default_factory=list)
    a: list = field(default_factory=list)
    state: list = field(default_factory=list)
    edge: list = field(default_factory=list)
    fl: list = field(default_factory=list)
    fr: list = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.t0)

    def index(self, t: Number) -> int:
        """The piece containing ``t`` (the later one at a boundary; the last at the end)."""
        j = bisect.bisect_right(self.t0, t) - 1
        return min(max(j, 0), len(self.t0) - 1)

    def at(self, t: Number, j: int | None = None) -> tuple[Number, Number]:
        """``(x, v)`` at ``t`` (exact on rational data)."""
        j = self.index(t) if j is None else j
        if t == self.t1[j]:
            return self.x1[j], self.v1[j]
        s = t - self.t0[j]
        return self.x0[j] + self.v0[j] * s + self.a[j] * s * s / 2, self.v0[j] + self.a[j] * s


def _merge_segments(
    left: list[tuple] | None, right: list[tuple] | None, zero: Number
) -> Iterator[tuple[Number, Number, Number, Number]]:
    """``(a, b, fl, fr)`` on the union of the breaks of two actuators (either may be None)."""
    if left is None:
        for a, b, f in right:  # type: ignore[union-attr]
            yield a, b, zero, f
        return
    if right is None:
        for a, b, f in left:
            yield a, b, f, zero
        return
    i = j = 0
    t = left[0][0]
    while i < len(left) and j < len(right):
        la, lb, lf = left[i]
        ra, rb, rf = right[j]
        b = min(lb, rb)
        if b > t:
            yield t, b, lf, rf
            t = b
        if lb <= b:
            i += 1
        if rb <= b:
            j += 1


def _merge_segments_float(
    left: list[tuple] | None, right: list[tuple] | None, end: float
) -> Iterator[tuple[float, float, float, float]]:
    """:func:`_merge_segments` for floats, vectorised with numpy (the same intervals)."""
    import numpy as np

    parts = [s for s in (left, right) if s is not None]
    starts = [np.fromiter((seg[0] for seg in p), float, len(p)) for p in parts]
    grid = np.sort(np.concatenate([*starts, [end]]))  # np.unique, without importing
    grid = grid[np.concatenate(([True], grid[1:] != grid[:-1]))]  # numpy.ma (~12 ms)
    ga = grid[:-1]
    cols = []
    for p, st in zip(parts, starts, strict=True):
        vals = np.fromiter((seg[2] for seg in p), float, len(p))
        cols.append(vals[np.clip(np.searchsorted(st, ga, side="right") - 1, 0, len(p) - 1)])
    zero = np.zeros(len(ga))
    fl = cols[0] if left is not None else zero
    fr = cols[-1] if right is not None else zero
    return zip(ga.tolist(), grid[1:].tolist(), fl.tolist(), fr.tolist(), strict=True)


def _block_track(blk: Block, segs: Iterator[tuple], x: Number, v: Number, snap: bool) -> Track:
    """Integrate one block event to event (see the module docstring for the physics)."""
    m, ff, fb = blk.mass, blk.f_fw, blk.f_bw
    rows: list[tuple] = []
    push = rows.append
    zero = 0 * ff
    for a, b, fl, fr in segs:
        F = fl - fr
        t = a
        while True:
            if v == 0:
                # at rest: static friction holds the block unless F leaves [-f_bw, f_fw]
                if F > ff:
                    s, acc, edge = 1, (F - ff) / m, 0
                elif F < -fb:
                    s, acc, edge = -1, (F + fb) / m, 0
                else:
                    s, acc = 0, zero
                    edge = 1 if F == ff else (-1 if F == -fb else 0)
                te, stop = b, False  # from rest the velocity grows: no zero on [t, b]
            else:
                s = 1 if v > 0 else -1
                acc = (F - ff) / m if s > 0 else (F + fb) / m
                edge = 0
                te, stop = b, False
                if acc != 0 and (acc > 0) != (s > 0):  # decelerating: rest at t - v/acc
                    tz = t - v / acc
                    if snap and abs(tz - b) <= SNAP * max(1.0, abs(b)):
                        te, stop = b, True  # a zero at the break, up to round-off
                    elif tz <= b:
                        te, stop = max(tz, t), True
            dt = te - t
            x_end = x + v * dt + acc * dt * dt / 2
            v_end = zero if stop else v + acc * dt
            push((t, te, x, v, x_end, v_end, acc, s, edge, fl, fr))
            x, v, t = x_end, v_end, te
            if t >= b:
                break
    return Track(*map(list, zip(*rows, strict=True)))


def _positive_part_integral(p0: Number, p1: Number, dt: Number) -> Number:
    """``int max(p, 0)`` for ``p`` linear from ``p0`` to ``p1`` over ``dt`` (exact)."""
    if p0 >= 0 and p1 >= 0:
        return (p0 + p1) * dt / 2
    if p0 <= 0 and p1 <= 0:
        return 0 * dt
    pos, neg = (p0, p1) if p0 > 0 else (p1, p0)
    return pos * dt * pos / (pos - neg) / 2


def _absolute_integral(p0: Number, p1: Number, dt: Number) -> Number:
    """``int |p|`` for ``p`` linear from ``p0`` to ``p1`` over ``dt`` (exact).

    Where ``p`` changes sign it does so once, at ``dt p0 / (p0 - p1)``: the two
    triangles on either side give ``dt (p0^2 + p1^2) / (2 |p0 - p1|)``.
    """
    if (p0 >= 0 and p1 >= 0) or (p0 <= 0 and p1 <= 0):
        return abs(p0 + p1) * dt / 2
    return (p0 * p0 + p1 * p1) * dt / abs(p0 - p1) / 2


@dataclass
class ChainResult(ChainQuantities):
    """The exact motion of an N-block chain on ``[t0, t1]``.

    Attributes
    ----------
    blocks : tuple of wormsym.model.crawler.Block
        Rear to front.
    forces : tuple of PiecewiseConstant
        The ``N - 1`` actuator forces.
    tracks : list of Track
        Per block, its pieces of motion (see :class:`Track`).
    t_start, t_end : number
        The span.

    Notes
    -----
    Every quantity is computed from the tracks with the arithmetic of the inputs
    (exact Fractions on rational data). ``d_k = x_{k+1} - x_k``. ``X``, ``V``, the
    kinetic energy change, ``E_k`` and ``period_error`` come from
    ``wormsym.simulate.common.ChainQuantities`` (shared with the ODE route).
    """

    blocks: tuple[Block, ...]
    forces: tuple[PiecewiseConstant, ...]
    tracks: list[Track]
    t_start: Number
    t_end: Number

    # -- states ----------------------------------------------------------------------
    def state_at(self, t: Number) -> tuple[list, list]:
        """``(x, v)``: positions and velocities of all blocks at ``t``."""
        xv = [tr.at(t) for tr in self.tracks]
        return [p[0] for p in xv], [p[1] for p in xv]

    @property
    def initial_state(self) -> tuple[list, list]:
        """``(x, v)`` at ``t_start``."""
        return [tr.x0[0] for tr in self.tracks], [tr.v0[0] for tr in self.tracks]

    @property
    def final_state(self) -> tuple[list, list]:
        """``(x, v)`` at ``t_end``."""
        return [tr.x1[-1] for tr in self.tracks], [tr.v1[-1] for tr in self.tracks]

    # -- integrals -------------------------------------------------------------------
    @property
    def actuator_work(self) -> list:
        """Per actuator ``int f_k (x_{k+1}' - x_k') dt`` (signed, exact).

        Actuator ``k`` pushes block ``k+1`` with ``+f_k`` and block ``k`` with ``-f_k``,
        each constant on a piece, so its work is a sum of force times displacement.
        """
        W = []
        for k in range(self.n - 1):
            front, rear = self.tracks[k + 1], self.tracks[k]
            w = sum(f * (x1 - x0) for f, x0, x1 in zip(front.fl, front.x0, front.x1, strict=True))
            w -= sum(f * (x1 - x0) for f, x0, x1 in zip(rear.fr, rear.x0, rear.x1, strict=True))
            W.append(w)
        return W

    def _pair_pieces(self, k: int) -> Iterator[tuple]:
        """Pieces common to blocks ``k`` and ``k+1``: ``(ta, tb, j_rear, j_front)``."""
        A1, B1 = self.tracks[k].t1, self.tracks[k + 1].t1
        na, nb = len(A1), len(B1)
        i = j = 0
        t = self.t_start
        while i < na and j < nb:
            a1, b1 = A1[i], B1[j]
            b = a1 if a1 < b1 else b1
            if b > t:
                yield t, b, i, j
                t = b
            if a1 <= b:
                i += 1
            if b1 <= b:
                j += 1

    def _pair_states(self, k: int) -> Iterator[tuple]:
        """Per common piece of blocks ``k, k+1``: ``(ta, tb, j_front, xa, va, xb, vb, aa, ab)``.

        ``xa, va`` (``xb, vb``) are ``d_k`` and ``x_{k+1}' - x_k'`` at ``ta`` (``tb``);
        ``aa, ab`` the two accelerations.
        """
        A, B = self.tracks[k], self.tracks[k + 1]
        At0, At1, Ax0, Av0, Ax1, Av1, Aa = A.t0, A.t1, A.x0, A.v0, A.x1, A.v1, A.a
        Bt0, Bt1, Bx0, Bv0, Bx1, Bv1, Ba = B.t0, B.t1, B.x0, B.v0, B.x1, B.v1, B.a

        def xv(t0, t1, x0, v0, x1, v1, a, t):
            if t == t1:
                return x1, v1
            s = t - t0
            return x0 + v0 * s + a * s * s / 2, v0 + a * s

        for ta, tb, i, j in self._pair_pieces(k):
            ai = (At0[i], At1[i], Ax0[i], Av0[i], Ax1[i], Av1[i], Aa[i])
            bj = (Bt0[j], Bt1[j], Bx0[j], Bv0[j], Bx1[j], Bv1[j], Ba[j])
            xa1, va1 = xv(*ai, ta)
            xa2, va2 = xv(*bj, ta)
            xb1, vb1 = xv(*ai, tb)
            xb2, vb2 = xv(*bj, tb)
            yield ta, tb, j, xa2 - xa1, va2 - va1, xb2 - xb1, vb2 - vb1, Aa[i], Ba[j]

    @property
    def exact(self) -> bool:
        """Whether the run is in rational arithmetic."""
        return isinstance(self.t_start, Fraction)

    def _pair_arrays(self, k: int) -> tuple:
        """Float runs: :meth:`_pair_states` as numpy arrays.

        Vectorised, the same values to round-off: ``ta, tb, f, d_a, dv_a, d_b, dv_b, dacc``.
        """
        import numpy as np

        cache = self.__dict__.setdefault("_pairs", {})
        if k in cache:
            return cache[k]
        A, B = self.tracks[k], self.tracks[k + 1]
        grid = np.unique(np.concatenate([A.t0, B.t0, [float(self.t_end)]]))
        ta, tb = grid[:-1], grid[1:]
        cols = []
        for tr in (A, B):
            t0 = np.asarray(tr.t0, dtype=float)
            j = np.clip(np.searchsorted(t0, ta, side="right") - 1, 0, len(t0) - 1)
            x0, v0, a = (np.asarray(c, dtype=float)[j] for c in (tr.x0, tr.v0, tr.a))
            sa, sb = ta - t0[j], tb - t0[j]
            cols.append(
                (
                    x0 + v0 * sa + a * sa * sa / 2,
                    v0 + a * sa,
                    x0 + v0 * sb + a * sb * sb / 2,
                    v0 + a * sb,
                    a,
                    j,
                )
            )
        (xa1, va1, xb1, vb1, a1, _), (xa2, va2, xb2, vb2, a2, j2) = cols
        f = np.asarray(B.fl, dtype=float)[j2]
        cache[k] = (ta, tb, f, xa2 - xa1, va2 - va1, xb2 - xb1, vb2 - vb1, a2 - a1)
        return cache[k]

    @property
    def actuator_work_positive(self) -> list:
        """Per actuator, the positive part of its power ``f_k (x_{k+1}' - x_k')``, integrated."""
        if not self.exact:
            import numpy as np

            out = []
            for k in range(self.n - 1):
                ta, tb, f, _, dva, _, dvb, _ = self._pair_arrays(k)
                p0, p1, dt = f * dva, f * dvb, tb - ta
                both = (p0 >= 0) & (p1 >= 0)
                cross = (p0 > 0) != (p1 > 0)
                pos = np.where(p0 > 0, p0, p1)
                neg = np.where(p0 > 0, p1, p0)
                with np.errstate(divide="ignore", invalid="ignore"):
                    part = np.where(cross & ~both, pos * pos * dt / (pos - neg) / 2, 0.0)
                out.append(float(np.sum(np.where(both, (p0 + p1) * dt / 2, part))))
            return out
        out = []
        for k in range(self.n - 1):
            fl = self.tracks[k + 1].fl
            tot = 0 * self.blocks[0].f_fw
            for ta, tb, j, _, dva, _, dvb, _, _ in self._pair_states(k):
                f = fl[j]
                tot += _positive_part_integral(f * dva, f * dvb, tb - ta)
            out.append(tot)
        return out

    @property
    def actuator_work_absolute(self) -> list:
        """Per actuator ``int |f_k (x_{k+1}' - x_k')| dt``: the work charged both ways.

        On a common piece of blocks ``k, k + 1`` the force is constant and the relative
        velocity linear, so the power is linear in ``t``: it changes sign at most once, at
        a root found exactly (rational data) or to round-off (floats).
        """
        if not self.exact:
            import numpy as np

            out = []
            for k in range(self.n - 1):
                ta, tb, f, _, dva, _, dvb, _ = self._pair_arrays(k)
                p0, p1, dt = f * dva, f * dvb, tb - ta
                same = (p0 >= 0) == (p1 >= 0)
                same |= (p0 == 0) | (p1 == 0)
                with np.errstate(divide="ignore", invalid="ignore"):
                    cross = (p0 * p0 + p1 * p1) * dt / np.abs(p0 - p1) / 2
                out.append(float(np.sum(np.where(same, np.abs(p0 + p1) * dt / 2, cross))))
            return out
        out = []
        for k in range(self.n - 1):
            fl = self.tracks[k + 1].fl
            tot = 0 * self.blocks[0].f_fw
            for ta, tb, j, _, dva, _, dvb, _, _ in self._pair_states(k):
                f = fl[j]
                tot += _absolute_integral(f * dva, f * dvb, tb - ta)
            out.append(tot)
        return out

    @property
    def dissipation(self) -> list:
        """The energy friction dissipates, per block (``f_fw`` or ``f_bw`` times the path)."""
        out = []
        for blk, tr in zip(self.blocks, self.tracks, strict=True):
            d = 0 * blk.f_fw
            for s, x0, x1 in zip(tr.state, tr.x0, tr.x1, strict=True):
                if s > 0:
                    d += blk.f_fw * (x1 - x0)
                elif s < 0:
                    d += blk.f_bw * (x0 - x1)
            out.append(d)
        return out

    # -- excursions --------------------------------------------------------------------
    def excursion_extrema(self, k: int) -> dict:
        """Minimum and maximum of ``d_k`` on the span and where they occur.

        The candidates are the common piece boundaries of blocks ``k, k+1`` and the
        zeros of ``x_{k+1}' - x_k'`` inside a common piece (exact).
        Returns ``{"d_min", "t_min", "d_max", "t_max"}``.
        """
        cache = self.__dict__.setdefault("_extrema", {})
        if k in cache:
            return cache[k]
        if not self.exact:
            import numpy as np

            ta, tb, _, da_, dva, db_, _, dacc = self._pair_arrays(k)
            ts = [ta[:1], tb]
            ds = [da_[:1], db_]
            with np.errstate(divide="ignore", invalid="ignore"):
                sz = np.where(dacc != 0, -dva / np.where(dacc != 0, dacc, 1.0), -1.0)
            inside = (sz > 0) & (sz < tb - ta)
            if np.any(inside):
                s_ = sz[inside]
                ts.append(ta[inside] + s_)
                ds.append(da_[inside] + dva[inside] * s_ + dacc[inside] * s_ * s_ / 2)
            tt, dd = np.concatenate(ts), np.concatenate(ds)
            i, j = int(np.argmin(dd)), int(np.argmax(dd))
            cache[k] = {
                "d_min": float(dd[i]),
                "t_min": float(tt[i]),
                "d_max": float(dd[j]),
                "t_max": float(tt[j]),
            }
            return cache[k]
        lo = hi = None
        t_lo = t_hi = None
        for ta, tb, _, da_, dva, db_, _, aa, ab in self._pair_states(k):
            if lo is None:
                lo = hi = da_
                t_lo = t_hi = ta
            if db_ < lo:
                lo, t_lo = db_, tb
            if db_ > hi:
                hi, t_hi = db_, tb
            dacc = ab - aa
            if dacc != 0:
                s = -dva / dacc
                if 0 < s < tb - ta:  # d' = 0 inside: an extremum of d
                    dz = da_ + dva * s + dacc * s * s / 2
                    if dz < lo:
                        lo, t_lo = dz, ta + s
                    if dz > hi:
                        hi, t_hi = dz, ta + s
        cache[k] = {"d_min": lo, "t_min": t_lo, "d_max": hi, "t_max": t_hi}
        return cache[k]

    # -- modes -------------------------------------------------------------------------
    def modes(self, i: int) -> list[dict]:
        """Block ``i``'s modes: ``[{start, end, state}, ...]``, equal states merged.

        ``state`` is ``"forward"``, ``"backward"`` or ``"stuck"`` (a block stuck at a
        static threshold is ``"stuck"``: it is at rest). Zero-length pieces are dropped.
        """
        tr = self.tracks[i]
        out: list[dict] = []
        for t0, t1, s in zip(tr.t0, tr.t1, tr.state, strict=True):
            if t1 == t0:
                continue
            name = STATE_NAMES[s]
            if out and out[-1]["state"] == name:
                out[-1]["end"] = t1
            else:
                out.append({"start": t0, "end": t1, "state": name})
        return out

    def check_finite(self) -> None:
        """Raise :class:`~wormsym.simulate.SimulationError` if a float result overflowed."""
        vals = [*self.final_state[0], *self.final_state[1]]
        vals += [max(abs(v) for v in tr.v1) for tr in self.tracks]
        for v in vals:
            if isinstance(v, float) and not (math.isfinite(v) and abs(v) <= FLOAT_LIMIT):
                raise SimulationError(
                    f"the motion leaves the float range (a state reaches {v:.3g}; the energy "
                    f"balance would overflow beyond {FLOAT_LIMIT:.0e}): rescale forces or time, "
                    "or give rational inputs"
                )


def _as_blocks(blocks: Sequence[Block | Sequence[Number]]) -> tuple[Block, ...]:
    out = []
    for i, b in enumerate(blocks):
        if isinstance(b, Block):
            out.append(b)
            continue
        try:
            m, ff, fb = b  # type: ignore[misc]
        except (TypeError, ValueError):
            raise ParameterError(
                f"block {i} must be a Block or a tuple (mass, f_fw, f_bw), got {b!r}"
            ) from None
        try:
            out.append(Block(m, ff, fb))
        except ParameterError as exc:
            raise ParameterError(f"block {i}: {exc}") from None
    if len(out) < 2:
        raise ParameterError(f"a chain needs N >= 2 blocks, got {len(out)}")
    return tuple(out)


def _as_vector(name: str, values: Sequence[Number], n: int) -> list[Number]:
    try:
        vals = list(values)
    except TypeError:
        raise ParameterError(f"{name} must be a sequence of {n} numbers, got {values!r}") from None
    if len(vals) != n:
        raise ParameterError(f"{name} needs {n} values (one per block), got {len(vals)}")
    return [as_number(f"{name}[{i}]", v) for i, v in enumerate(vals)]


def _is_exact(x: object) -> bool:
    return isinstance(x, int | Fraction)


def simulate_chain(
    blocks: Sequence[Block | Sequence[Number]],
    forces: Sequence[PiecewiseConstant],
    x0: Sequence[Number],
    v0: Sequence[Number],
    t_span: tuple[Number, Number],
    exact: bool | None = None,
) -> ChainResult:
    """Simulate ``N`` blocks under ``N - 1`` piecewise-constant actuator forces, exactly.

    Parameters
    ----------
    blocks : sequence of wormsym.model.crawler.Block or (mass, f_fw, f_bw)
        Rear to front, ``N >= 2``.
    forces : sequence of PiecewiseConstant
        ``N - 1`` signed actuator forces; ``f_k > 0`` pushes block ``k+1`` forward and
        block ``k`` backward (the paper's sign for ``N = 2``, ``eqn_dyn``).
    x0, v0 : sequence of number
        Positions and velocities of the ``N`` blocks at ``t_span[0]``.
    t_span : (t0, t1)
        Time span, ``t1 > t0``.
    exact : bool, optional
        ``True``: rational arithmetic (every input must be an int, a Fraction or a
        fraction string; floats are refused so that nothing is silently rounded);
        ``False``: floats; default: exact iff every input is rational.

    Returns
    -------
    ChainResult
        The tracks of all blocks and what is computed from them.

    Raises
    ------
    ParameterError
        Bad input (the message names it), or more than
        :data:`wormsym.model.force.MAX_SEGMENTS` force segments in the span.
    SimulationError
        A float result overflows (the message says where).

    Notes
    -----
    Each block is integrated on its own (its applied force is known in advance; see
    the module docstring), so the cost is linear in the number of force segments:
    about ``2 (N - 1)`` segment lists are walked once each.
    """
    blks = _as_blocks(blocks)
    n = len(blks)
    fs = list(forces) if not isinstance(forces, PiecewiseConstant) else [forces]
    if len(fs) != n - 1:
        raise ParameterError(f"{n} blocks need N - 1 = {n - 1} actuator forces, got {len(fs)}")
    for k, f in enumerate(fs):
        if not isinstance(f, PiecewiseConstant):
            raise ParameterError(
                f"actuator {k}: the exact route needs a PiecewiseConstant force, got "
                f"{type(f).__name__} (use the ivp route for other forces)"
            )
    xs = _as_vector("x0", x0, n)
    vs = _as_vector("v0", v0, n)
    try:
        ta, tb = t_span
    except (TypeError, ValueError):
        raise ParameterError(f"t_span must be a pair (t0, t1), got {t_span!r}") from None
    ta, tb = as_number("t_span[0]", ta), as_number("t_span[1]", tb)
    if not tb > ta:
        raise ParameterError(f"the time span is empty: t1 = {tb} <= t0 = {ta}")
    numbers = [ta, tb, *xs, *vs]
    numbers += [getattr(b, a) for b in blks for a in ("mass", "f_fw", "f_bw")]
    numbers += [x for f in fs for x in (*f.breaks, *f.values)]
    if exact is None:
        exact = all(_is_exact(x) for x in numbers)
    if exact:
        bad = next((x for x in numbers if not _is_exact(x)), None)
        if bad is not None:
            raise ParameterError(
                f"exact=True needs rational inputs (ints, Fractions, 'p/q' strings); got {bad!r}"
            )

        def conv(x):
            return Fraction(x)
    else:

        def conv(x):
            return to_float("an input", x)

    blks = tuple(Block(conv(b.mass), conv(b.f_fw), conv(b.f_bw)) for b in blks)
    fs = [f.converted(conv) for f in fs]
    ta, tb = conv(ta), conv(tb)
    for k, f in enumerate(fs):
        f.check_segments(ta, tb, name=f"actuator {k}'s force")
    segs = [f.segments(ta, tb) for f in fs]
    zero = conv(0)
    tracks = []
    for i, blk in enumerate(blks):
        left = segs[i - 1] if i > 0 else None
        right = segs[i] if i < n - 1 else None
        if exact:
            merged = _merge_segments(left, right, zero)
        else:
            merged = _merge_segments_float(left, right, tb)
        tracks.append(_block_track(blk, merged, conv(xs[i]), conv(vs[i]), snap=not exact))
    res = ChainResult(blks, tuple(fs), tracks, ta, tb)
    if not exact:
        res.check_finite()
    return res
