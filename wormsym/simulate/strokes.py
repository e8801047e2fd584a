"""N blocks under prescribed strokes: the exact event-driven route and its inertia-free limit.

The physics
-----------
Every actuator is a length actuator (:mod:`wormsym.model.stroke`): ``d_k(t) = x_{k+1} -
x_k`` is prescribed, so the shape is known and the motion has one free coordinate,
``w = x_0'``. With ``c_i(t) = sum_{k < i} d_k'(t)`` (``c_0 = 0``) every velocity is
``x_i' = w + c_i``. The actuator forces are internal (actuator ``k`` pushes block ``k+1``
with ``+f_k`` and block ``k`` with ``-f_k``, as in :mod:`wormsym.simulate.chain`), so the
sum of Newton's equations ``m_i x_i'' = f_{i-1} - f_i + R_i`` over the blocks is free of
them::

    M w' + sum_i m_i c_i'(t) = sum_i R_i,        M = sum_i m_i,

where ``R_i`` is block ``i``'s friction: ``-f_fw_i`` while it slides forward, ``+f_bw_i``
backward, and anything in ``[-f_fw_i, f_bw_i]`` at rest (``eqn_friction``). This is a
scalar Filippov problem with a monotone set-valued right-hand side.

**The sticking rule, from Newton's equations.** Let ``Z`` be the blocks at rest at time
``t`` and ``C_0`` the friction of the others. Just after ``t`` block ``i in Z`` moves
with the sign of its acceleration ``w' + c_i'``, so its friction is ``R_i(w' + c_i')``
(the set-valued law at 0). ``w'`` therefore solves

    M w' + sum_i m_i c_i' - C_0  in  sum_{i in Z} R_i(w' + c_i'),

whose left side increases strictly and right side decreases with ``w'``: exactly one
``w'`` solves it (:func:`acceleration`). The blocks of ``Z`` with ``w' + c_i' = 0`` stay
at rest (they *hold*); together they supply the friction ``M w' + sum m_i c_i' - C_0 -
(the other blocks of Z)``, which the rule guarantees lies in the sum of their bands. A
single holding block thus holds while the friction it must supply lies in its own band;
several blocks holding together (a rate-free stretch of the chain) share it, and how they
share it is statically indeterminate: the report takes each one's band at the same
fraction (``R_i = -f_fw_i + theta (f_fw_i + f_bw_i)``, one ``theta`` for the group). The
motion does not depend on that choice; the force of an actuator between two blocks that
hold together does (the total actuator work does not).

Within a piece of the strokes, ``c_i'`` is constant (``d_k`` quadratic) and so is the
solved ``w'`` until a sliding block stops: ``w`` is piecewise linear, every velocity linear,
every event (a block stops, a block starts, a stroke's break) the root of a linear equation.
On rational data the route is exact (Fractions, no tolerance).

**Rate jumps.** Where a stroke's rate jumps (a corner of a piecewise-linear stroke, and the
period's end) the velocities jump. The actuator impulses are internal and friction, being
bounded, gives none, so the momentum ``sum m_i x_i'`` is conserved: ``w`` jumps to
``(p - sum m_i c_i^+) / M``. Each actuator's impulse ``I_k`` follows from block by block
momentum (``m_i dv_i = I_{i-1} - I_i``), and it does the work ``I_k (u^- + u^+) / 2``
(``u = d_k'`` before and after), the limit of a constant force over a vanishing ramp of
the rate. So the energy balance ``sum W = sum D + dKE`` holds exactly, impulses included.

The inertia-free limit
----------------------
With every mass scaled by ``eps -> 0`` the equation above becomes ``0 in sum_i R_i(w +
c_i)``: a monotone step function of ``w``, zero where one group of blocks holds (``w =
-c_j``) and every other block slides at its kinetic friction
(:func:`simulate_strokes_quasistatic`). Its zero is unique unless the frictions balance
exactly (a sum of forward frictions equal to a sum of backward ones), which is refused.
There is no kinetic energy and no impulse; the actuator work equals the dissipation.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction

from wormsym.model.crawler import Block
from wormsym.model.params import Number, ParameterError, shorten
from wormsym.model.stroke import Stroke
from wormsym.simulate.chain import SNAP, ChainResult, Track, _positive_part_integral
from wormsym.simulate.common import SimulationError

#: At most this many block pieces (modes times blocks) in one call: a bound on the work
#: and the memory, far beyond a small model's need.
MAX_MODES = 4_000_000


@dataclass(frozen=True)
class Impulse:
    """The actuator impulses where the strokes' rates jump (velocities jump, momentum kept).

    Attributes
    ----------
    t : number
        The time.
    impulse : tuple
        Per actuator, ``I_k`` (pushing block ``k + 1`` forward, block ``k`` back).
    before, after : tuple
        Per actuator, ``d_k'`` just before and just after ``t``.
    """

    t: Number
    impulse: tuple
    before: tuple
    after: tuple

    @property
    def work(self) -> list:
        """Per actuator, ``I_k (u^- + u^+) / 2``."""
        return [
            i * (b + a) / 2 for i, b, a in zip(self.impulse, self.before, self.after, strict=True)
        ]


@dataclass
class StrokeResult(ChainResult):
    """The motion of a chain under prescribed strokes on ``[t_start, t_end]``.

    A :class:`~wormsym.simulate.chain.ChainResult` (the same tracks, modes, excursions and
    integrals; each track's ``fl``/``fr`` are the actuator forces, an output here), with
    the impulses where the rates jump and the state just before ``t_start``.

    Attributes
    ----------
    strokes : tuple of wormsym.model.stroke.Stroke
        The ``N - 1`` strokes.
    impulses : list of wormsym.simulate.strokes.Impulse
        In time order (one at ``t_start`` if the rates jump there, or if the initial
        velocities do not fit the stroke).
    start_state : tuple
        ``(x, v)`` just before ``t_start`` (the given state): ``initial_state``.
    quasistatic : bool
        The inertia-free route (no kinetic energy, no impulse).
    """

    strokes: tuple = ()
    impulses: list = field(default_factory=list)
    start_state: tuple = ((), ())
    quasistatic: bool = False

    @property
    def initial_state(self) -> tuple[list, list]:
        """``(x, v)`` just before ``t_start`` (before any rate jump there)."""
        x, v = self.start_state
        return list(x), list(v)

    @property
    def kinetic_energy_change(self) -> Number:
        """``KE(t_end^-) - KE(t_start^-)``; 0 on the inertia-free route."""
        if self.quasistatic:
            return 0 * self.t_start
        return super().kinetic_energy_change

    @property
    def actuator_work(self) -> list:
        """Per actuator ``int f_k d_k' dt`` over the modes plus its impulses' work (exact)."""
        W = super().actuator_work
        for imp in self.impulses:
            W = [w + iw for w, iw in zip(W, imp.work, strict=True)]
        return W

    @property
    def actuator_work_positive(self) -> list:
        """The positive part of each actuator's power, integrated, impulses included.

        An impulse counts as a constant force over a vanishing linear ramp of the rate
        from ``u^-`` to ``u^+`` (the limit its work ``I (u^- + u^+) / 2`` is of).
        """
        W = super().actuator_work_positive
        for imp in self.impulses:
            W = [
                w + _positive_part_integral(i * b, i * a, 1)
                for w, i, b, a in zip(W, imp.impulse, imp.before, imp.after, strict=True)
            ]
        return W

    @property
    def actuator_work_absolute(self) -> list:
        """``int |f_k d_k'| dt``, impulses included (as for the positive part)."""
        W = super().actuator_work_absolute
        for imp in self.impulses:
            W = [
                w
                + _positive_part_integral(i * b, i * a, 1)
                + _positive_part_integral(-i * b, -i * a, 1)
                for w, i, b, a in zip(W, imp.impulse, imp.before, imp.after, strict=True)
            ]
        return W

    def force_extrema(self, k: int) -> tuple[Number, Number]:
        """``(min f_k, max f_k)`` over the span's modes (impulses aside)."""
        fs = [
            f
            for f, t0, t1 in zip(
                self.tracks[k].fr, self.tracks[k].t0, self.tracks[k].t1, strict=True
            )
            if t1 > t0
        ]
        return min(fs), max(fs)


def _friction(blk: Block, s: int) -> Number:
    """``R`` of a block sliding with sign ``s``: ``-f_fw`` forward, ``+f_bw`` backward."""
    return -blk.f_fw if s > 0 else blk.f_bw


def acceleration(
    blocks: Sequence[Block], slide: Sequence[int], rest: Sequence[int], cdot: Sequence[Number]
) -> tuple[Number, list[int]]:
    """``w'`` of the massive route and the blocks that hold (see the module docstring).

    Parameters
    ----------
    blocks : sequence of Block
        Rear to front.
    slide : sequence of int
        Per block, the sign of its velocity (0: at rest).
    rest : sequence of int
        The blocks at rest (``slide[i] == 0``).
    cdot : sequence of number
        ``c_i'`` on the coming piece.

    Returns
    -------
    (w', holding)
        The unique solution of ``M w' + sum m_i c_i' - C_0 in sum_{i in Z} R_i(w' + c_i')``
        and the blocks of ``Z`` with ``w' + c_i' = 0``.
    """
    M = sum(b.mass for b in blocks)
    P = sum(b.mass * c for b, c in zip(blocks, cdot, strict=True))
    C0 = sum(_friction(b, s) for b, s in zip(blocks, slide, strict=True) if s != 0)
    C0 = C0 + 0 * M
    # the blocks at rest grouped by their breakpoint -c_i', in increasing order, with the
    # sums of their bands: O(|Z| log |Z|) in all
    groups: dict = {}
    for i in rest:
        groups.setdefault(-cdot[i], []).append(i)
    cands = sorted(groups)
    fw = [sum(blocks[i].f_fw for i in groups[b]) for b in cands]
    bw = [sum(blocks[i].f_bw for i in groups[b]) for b in cands]
    K = len(cands)
    below_fw = [0 * M]  # below_fw[l] = sum of fw over the first l groups
    for x in fw:
        below_fw.append(below_fw[-1] + x)
    above_bw = [0 * M] * (K + 1)  # above_bw[l] = sum of bw over the groups l, l+1, ...
    for l in range(K - 1, -1, -1):
        above_bw[l] = above_bw[l + 1] + bw[l]
    # w' strictly between breakpoints l - 1 and l: the first l groups slide forward, the
    # others backward
    for l in range(K + 1):
        a = (C0 - below_fw[l] + above_bw[l] - P) / M
        if (l == 0 or a > cands[l - 1]) and (l == K or a < cands[l]):
            return a, []
    best, best_gap = None, None
    for l, b in enumerate(cands):  # at a breakpoint: the group there holds
        need = M * b + P - C0 - (-below_fw[l] + above_bw[l + 1])
        if -fw[l] <= need <= bw[l]:
            return b, groups[b]
        gap = max(-fw[l] - need, need - bw[l])
        if best_gap is None or gap < best_gap:
            best, best_gap = (b, groups[b]), gap
    if isinstance(M, float) and best is not None:
        return best  # doubles: a breakpoint missed by round-off, the least violated one
    raise SimulationError("no acceleration solves the friction law (a bug: please report it)")


def _share(blocks: Sequence[Block], group: Sequence[int], need: Number) -> dict[int, Number]:
    """Split a holding group's friction ``need`` at one fraction of each band."""
    lo = -sum(blocks[i].f_fw for i in group)
    hi = sum(blocks[i].f_bw for i in group)
    if hi == lo:
        return {i: 0 * need for i in group}
    theta = (need - lo) / (hi - lo)
    return {i: -blocks[i].f_fw + theta * (blocks[i].f_fw + blocks[i].f_bw) for i in group}


def _pieces(strokes: Sequence[Stroke], ta: Number, tb: Number) -> list[tuple]:
    """The common pieces ``(a, b, [(d, r, q) per stroke])`` of all strokes on ``[ta, tb]``."""
    per = [list(s.pieces(ta, tb)) for s in strokes]
    cuts = sorted({p[0] for ps in per for p in ps} | {tb})
    out = []
    idx = [0] * len(per)
    for a, b in zip(cuts, cuts[1:], strict=False):
        row = []
        for k, ps in enumerate(per):
            while ps[idx[k]][1] <= a:
                idx[k] += 1
            lo, _, d, r, q = ps[idx[k]]
            s = a - lo
            row.append((d + r * s + q * s * s / 2, r + q * s, q))
        out.append((a, b, row))
    return out


def _check_inputs(blocks, strokes, x0, v0, t_span, exact):
    n = len(blocks)
    if n < 2:
        raise ParameterError(f"a chain needs N >= 2 blocks, got {n}")
    if len(strokes) != n - 1:
        raise ParameterError(f"{n} blocks need N - 1 = {n - 1} strokes, got {len(strokes)}")
    if len(x0) != n or len(v0) != n:
        raise ParameterError(f"x0 and v0 need {n} values (one per block)")
    ta, tb = t_span
    if not tb > ta:
        raise ParameterError(f"the time span is empty: t1 = {tb} <= t0 = {ta}")
    conv = Fraction if exact else float
    blks = tuple(Block(conv(b.mass), conv(b.f_fw), conv(b.f_bw)) for b in blocks)
    sts = tuple(s.converted(conv) for s in strokes) if not exact else tuple(strokes)
    return blks, sts, [conv(x) for x in x0], [conv(v) for v in v0], conv(ta), conv(tb)


def _tracks_row(tracks, i, t, te, x, v, acc, state, fl, fr):
    tr = tracks[i]
    s = te - t
    tr.t0.append(t)
    tr.t1.append(te)
    tr.x0.append(x)
    tr.v0.append(v)
    tr.x1.append(x + v * s + acc * s * s / 2)
    tr.v1.append(v + acc * s)
    tr.a.append(acc)
    tr.state.append(state)
    tr.edge.append(0)
    tr.fl.append(fl)
    tr.fr.append(fr)


def _forces(blocks, acc, R) -> list:
    """``f_i = f_{i-1} + R_i - m_i x_i''`` (``f_{-1} = 0``): the actuator forces."""
    f, out = 0 * acc[0], []
    for i in range(len(blocks) - 1):
        f = f + R[i] - blocks[i].mass * acc[i]
        out.append(f)
    return out


def simulate_strokes(
    blocks: Sequence[Block],
    strokes: Sequence[Stroke],
    x0: Sequence[Number],
    v0: Sequence[Number],
    t_span: tuple[Number, Number],
    exact: bool = True,
) -> StrokeResult:
    """Simulate ``N`` blocks under ``N - 1`` prescribed strokes, event to event.

    Parameters
    ----------
    blocks : sequence of Block
        Rear to front (masses ``> 0``; frictionless blocks allowed).
    strokes : sequence of Stroke
        ``d_k(t) = x_{k+1} - x_k`` (periodic, piecewise quadratic).
    x0, v0 : sequence of number
        The state just before ``t_span[0]``; ``x0`` must fit the strokes
        (``x0[k+1] - x0[k] = d_k(t0)``); the velocities give the momentum, and the
        strokes' rates at ``t0`` are imposed on it (a jump, as at every rate jump).
    t_span : (t0, t1)
        ``t1 > t0``.
    exact : bool
        Rational arithmetic (default; every input rational) or doubles.

    Returns
    -------
    StrokeResult
        Exact on rational data: every event time and state a Fraction.
    """
    blks, sts, xs, vs, ta, tb = _check_inputs(blocks, strokes, x0, v0, t_span, exact)
    n = len(blks)
    for k, st in enumerate(sts):
        d = next(iter(st.pieces(ta, tb)))[2]
        if exact and xs[k + 1] - xs[k] != d:
            raise ParameterError(
                f"x0[{k + 1}] - x0[{k}] = {shorten(xs[k + 1] - xs[k])} must equal the stroke's "
                f"d = {shorten(d)} at t0"
            )
    M = sum(b.mass for b in blks)
    zero = 0 * M
    tracks = [Track() for _ in range(n)]
    impulses: list[Impulse] = []
    x, v = list(xs), list(vs)
    prev_u = None  # the rates d_k' just before the cut (None: from v at the start)
    modes = 0
    for a, b, row in _pieces(sts, ta, tb):
        c, cd = [zero], [zero]
        for _, r, q in row:
            c.append(c[-1] + r)
            cd.append(cd[-1] + q)
        u_after = [r for _, r, _ in row]
        vscale = sum(abs(r) + abs(q) * (b - a) for _, r, q in row)
        u_before = [v[k + 1] - v[k] for k in range(n - 1)]
        if prev_u is None or any(p != q for p, q in zip(u_before, u_after, strict=True)):
            p = sum(m.mass * vi for m, vi in zip(blks, v, strict=True))
            w = (p - sum(m.mass * ci for m, ci in zip(blks, c, strict=True))) / M
            nv = [w + ci for ci in c]
            dv = [m.mass * (y - z) for m, y, z in zip(blks, nv, v, strict=True)]
            if any(d != 0 for d in dv):
                imp, acc_i = [], zero
                for i in range(n - 1):
                    acc_i = acc_i - dv[i]
                    imp.append(acc_i)
                impulses.append(Impulse(a, tuple(imp), tuple(u_before), tuple(u_after)))
            v = nv
        else:
            w = v[0]
        prev_u = u_after
        t = a
        while t < b:
            modes += n
            if modes > MAX_MODES:
                raise SimulationError(
                    f"more than {MAX_MODES} block pieces (modes times blocks) on "
                    f"[{float(ta):.6g}, {float(tb):.6g}] (shorten the span)"
                )
            cn = [ci + cdi * (t - a) for ci, cdi in zip(c, cd, strict=True)]
            vel = [w + ci for ci in cn]
            if not exact:  # a velocity zero up to round-off is a zero (every such block)
                # the scale of the velocities on this piece (not at this instant, where
                # they may all vanish): the strokes' rates and their change
                tol = SNAP * (abs(w) + vscale)
                near = [i for i in range(n) if abs(vel[i]) <= tol]
                if near:
                    w = -cn[near[0]]
                    near_set = set(near)
                    vel = [zero if i in near_set else w + ci for i, ci in enumerate(cn)]
            slide = [(vi > 0) - (vi < 0) for vi in vel]
            rest = [i for i in range(n) if slide[i] == 0]
            acc_w, hold_list = acceleration(blks, slide, rest, cd)
            hold = set(hold_list)
            accs = [acc_w + cdi for cdi in cd]
            states = [
                slide[i] if slide[i] else (0 if i in hold else ((accs[i] > 0) - (accs[i] < 0)))
                for i in range(n)
            ]
            te, stopper = b, []
            for i in range(n):
                if slide[i] and accs[i] != 0 and (accs[i] > 0) != (slide[i] > 0):
                    tz = t - vel[i] / accs[i]
                    if not exact and abs(tz - b) <= SNAP * max(1.0, abs(b)):
                        tz = b
                    if tz < te:
                        te, stopper = tz, [i]
                    elif tz == te:
                        stopper.append(i)
            R = [_friction(blks[i], states[i]) if states[i] else zero for i in range(n)]
            if hold:
                need = M * acc_w + sum(m.mass * q for m, q in zip(blks, cd, strict=True))
                need -= sum(R[i] for i in range(n) if i not in hold)
                for i, r in _share(blks, hold_list, need).items():
                    R[i] = r
            f = _forces(blks, accs, R)
            for i in range(n):
                fl = f[i - 1] if i > 0 else zero
                fr = f[i] if i < n - 1 else zero
                _tracks_row(tracks, i, t, te, x[i], vel[i], accs[i], states[i], fl, fr)
                x[i] = tracks[i].x1[-1]
            for i in stopper:
                tracks[i].v1[-1] = zero
            anchor = stopper[0] if stopper else (hold_list[0] if hold_list else None)
            if anchor is None:
                w = w + acc_w * (te - t)
            else:  # at rest: w = -c_anchor, computed as the next mode computes c
                w = zero - (c[anchor] + cd[anchor] * (te - a))
            t = te
        v = [tr.v1[-1] for tr in tracks]
    res = StrokeResult(blks, (), tracks, ta, tb, tuple(sts), impulses, (tuple(xs), tuple(vs)))
    if not exact:
        res.check_finite()
    return res


def _holder(blocks: Sequence[Block], c: Sequence[Number], cd: Sequence[Number]) -> list[int]:
    """The group of blocks that holds on the coming stretch (the inertia-free route).

    Blocks are ordered by ``(c_i, c_i')`` (their velocities just after the instant, up to
    the common ``w``); equal pairs move together. The holding group ``G`` is the one whose
    friction ``sum_{faster} f_fw - sum_{slower} f_bw`` lies in its band
    ``[-sum_G f_fw, sum_G f_bw]``; the monotone force balance has exactly one unless the
    frictions balance exactly (refused).
    """
    groups: dict = {}
    for i, key in enumerate(zip(c, cd, strict=True)):
        groups.setdefault(key, []).append(i)
    keys = sorted(groups)  # slowest first
    fw = [sum(blocks[i].f_fw for i in groups[k]) for k in keys]
    bw = [sum(blocks[i].f_bw for i in groups[k]) for k in keys]
    zero = 0 * fw[0]
    slower = [zero]  # slower[l]: sum of f_bw over the groups before l
    for x in bw:
        slower.append(slower[-1] + x)
    faster = [zero] * (len(keys) + 1)  # faster[l]: sum of f_fw over the groups after l - 1
    for l in range(len(keys) - 1, -1, -1):
        faster[l] = faster[l + 1] + fw[l]
    found = []
    for l, key in enumerate(keys):
        need = faster[l + 1] - slower[l]
        if -fw[l] <= need <= bw[l]:
            found.append(groups[key])
            if len(found) > 1:
                break
    if len(found) != 1:
        raise ParameterError(
            "the inertia-free force balance does not decide the motion (a sum of forward "
            "frictions equals a sum of backward ones, or every block is frictionless): "
            "give the blocks unequal frictions, or use a route with masses"
        )
    return found[0]


def simulate_strokes_quasistatic(
    blocks: Sequence[Block],
    strokes: Sequence[Stroke],
    x0: Sequence[Number],
    t_span: tuple[Number, Number],
    exact: bool = True,
) -> StrokeResult:
    """The inertia-free limit: at each instant ``0 in sum_i R_i(w + c_i)``.

    Parameters
    ----------
    blocks : sequence of Block
        The masses only weigh the centre of mass; they do not enter the motion.
    strokes : sequence of Stroke
        ``d_k(t)``, as for :func:`simulate_strokes`.
    x0 : sequence of number
        Positions at ``t_span[0]`` (fitting the strokes).
    t_span : (t0, t1)
        ``t1 > t0``.
    exact : bool
        Rational arithmetic (default) or doubles.

    Returns
    -------
    StrokeResult
        ``quasistatic = True``: no kinetic energy, no impulse; ``initial_state``'s
        velocities are the limit just before ``t0`` (the end of the previous period).

    Notes
    -----
    One group holds at a time (``w = -c_G``), every other block slides at its kinetic
    friction. The holder changes only where the ordering of the ``c_i`` changes: at the
    strokes' breaks, and where two ``c_i`` (linear within a piece) cross. Exact on
    rational data.
    """
    n = len(blocks)
    blks, sts, xs, _, ta, tb = _check_inputs(blocks, strokes, x0, [0] * n, t_span, exact)
    zero = 0 * ta
    tracks = [Track() for _ in range(n)]
    x = list(xs)
    pcs = _pieces(sts, ta, tb)
    modes = 0
    for a, b, row in pcs:
        c, cd = [zero], [zero]
        for _, r, q in row:
            c.append(c[-1] + r)
            cd.append(cd[-1] + q)
        t = a
        while t < b:
            modes += n
            if modes > MAX_MODES:
                raise SimulationError(
                    f"more than {MAX_MODES} block pieces (modes times blocks; shorten the span)"
                )
            cn = [ci + cdi * (t - a) for ci, cdi in zip(c, cd, strict=True)]
            g_list = _holder(blks, cn, cd)
            j = g_list[0]
            g = set(g_list)
            vel = [ci - cn[j] for ci in cn]
            accs = [cdi - cd[j] for cdi in cd]
            te = b
            for i in range(n):
                if i in g or accs[i] == 0:
                    continue
                s = -vel[i] / accs[i]
                if s > 0 and t + s < te:
                    te = t + s
            states = [
                0 if i in g else ((vel[i] > 0) - (vel[i] < 0)) or ((accs[i] > 0) - (accs[i] < 0))
                for i in range(n)
            ]
            R = [_friction(blks[i], states[i]) if states[i] else zero for i in range(n)]
            need = -sum(R[i] for i in range(n) if i not in g)
            for i, r in _share(blks, g_list, need).items():
                R[i] = r
            f = _forces(blks, [zero] * n, R)  # no mass: f_i = f_{i-1} + R_i
            for i in range(n):
                fl = f[i - 1] if i > 0 else zero
                fr = f[i] if i < n - 1 else zero
                _tracks_row(tracks, i, t, te, x[i], vel[i], accs[i], states[i], fl, fr)
                x[i] = tracks[i].x1[-1]
            t = te
    # the velocities just before t0: the end of the previous period (periodic strokes)
    a, b, row = _pieces(sts, ta - sts[0].period, ta)[-1]
    c, cd = [zero], [zero]
    for _, r, q in row:
        c.append(c[-1] + r)
        cd.append(cd[-1] + q)
    cn = [ci + cdi * (b - a) for ci, cdi in zip(c, cd, strict=True)]
    g = _holder(blks, cn, [-q for q in cd])  # ordered as just before the instant
    v_start = [ci - cn[g[0]] for ci in cn]
    res = StrokeResult(
        blks, (), tracks, ta, tb, tuple(sts), [], (tuple(xs), tuple(v_start)), quasistatic=True
    )
    if not exact:
        res.check_finite()
    return res
