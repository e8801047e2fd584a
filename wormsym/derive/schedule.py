"""The generic symbolic route: any dry-friction crawler under a piecewise-constant schedule.

A crawler is ``N`` blocks on a line, rear to front; block ``i`` has mass ``m_i`` and
its own friction pair ``(f_fw,i, f_bw,i)``. Actuator ``k`` (0-based) joins blocks
``k`` and ``k+1``: it pushes block ``k+1`` forward and block ``k`` backward with
``f_k(t)`` (the paper's sign for ``N = 2``). The actuators are force-controlled, so
block ``b`` feels the *known* force ``a_b = f_{b-1} - f_b``: the blocks are coupled
only through the schedule, and each block's motion is a sequence of the closed forms
of :func:`wormsym.model.modes.block_mode`.

Given a schedule with symbolic durations and levels and an *assumed* sequence of
states per block and piece, :func:`derive` computes with SymPy

* the event times (a sliding block's velocity reaching zero inside a piece),
* the constraints (equations) that the assumption imposes: a block that changes
  from sliding to another state at a piece boundary must be at rest there,
* the conditions (inequalities) under which the assumed sequence is the motion,
* the periodicity residuals of every velocity and every excursion ``d_k``,
* ``X`` (centre of mass, mass-weighted), ``V``, the work of every actuator, the
  dissipation of every block, and every excursion ``E_k = max d_k - min d_k`` with
  the conditions under which the assumed extrema are the global ones.

:func:`infer` finds the assumption that holds at a numeric (rational) point by
exact integration of each block; the symbolic results are then valid wherever
:meth:`Derivation.conditions_hold` is true.

This module does not use the paper's gait derivation (``gait``, ``boundary``,
``excursion``, ``performance``): it is an independent second route to its results
(``tests/derive/test_schedule.py``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from fractions import Fraction
from functools import cache

import sympy as sp

from wormsym.derive.calculus import fraction_polys, linear_coefficients, ring_of
from wormsym.model.modes import BACKWARD, FORWARD, STUCK, applied_force, block_mode
from wormsym.model.params import ParameterError

__all__ = [
    "SymbolicBlock",
    "Schedule",
    "Site",
    "Assumption",
    "Interval",
    "ExcursionExtremes",
    "Derivation",
    "derive",
    "infer",
    "solve_chain",
    "FORWARD",
    "BACKWARD",
    "STUCK",
]


@dataclass(frozen=True)
class SymbolicBlock:
    """One block: mass and friction pair (``0 < f_fw <= f_bw``, ``m > 0``)."""

    mass: sp.Expr
    f_fw: sp.Expr
    f_bw: sp.Expr

    def __post_init__(self) -> None:
        for name in ("mass", "f_fw", "f_bw"):
            object.__setattr__(self, name, sp.sympify(getattr(self, name)))


@dataclass(frozen=True)
class Schedule:
    """One period of piecewise-constant actuator forces on a common grid.

    Attributes
    ----------
    durations : tuple
        Durations of the pieces; the period is their sum.
    levels : tuple of tuple
        ``levels[k][j]``: the force of actuator ``k`` on piece ``j``.
    """

    durations: tuple[sp.Expr, ...]
    levels: tuple[tuple[sp.Expr, ...], ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "durations", tuple(sp.sympify(d) for d in self.durations))
        object.__setattr__(
            self, "levels", tuple(tuple(sp.sympify(v) for v in row) for row in self.levels)
        )
        for k, row in enumerate(self.levels):
            if len(row) != len(self.durations):
                raise ParameterError(
                    f"actuator {k} has {len(row)} levels for {len(self.durations)} pieces"
                )

    @property
    def period(self) -> sp.Expr:
        """``T``, the sum of the durations."""
        return sp.Add(*self.durations)

    @property
    def starts(self) -> tuple[sp.Expr, ...]:
        """Start time of every piece (the first is 0)."""
        out, acc = [], sp.Integer(0)
        for d in self.durations:
            out.append(acc)
            acc = acc + d
        return tuple(out)

    def applied(self, b: int, j: int, n_blocks: int) -> sp.Expr:
        """Force on block ``b`` in piece ``j``: ``f_{b-1} - f_b``."""
        a = sp.Integer(0)
        if b >= 1:
            a += self.levels[b - 1][j]
        if b <= n_blocks - 2:
            a -= self.levels[b][j]
        return a


@dataclass(frozen=True)
class Site:
    """Where an extremum of ``d_k = x_{k+1} - x_k`` lies: the zero of ``d_k'``.

    ``piece`` is the piece; ``rear`` and ``front`` index the sub-intervals (states)
    of blocks ``k`` and ``k+1`` in that piece.
    """

    piece: int
    rear: int = 0
    front: int = 0


@dataclass(frozen=True)
class Assumption:
    """The assumed motion.

    Attributes
    ----------
    modes : tuple
        ``modes[b][j]``: the states of block ``b`` in piece ``j``, one or two of
        ``FORWARD, BACKWARD, STUCK``; two means an event (the velocity reaches zero)
        inside the piece, after which the block sticks or reverses.
    extrema : tuple
        ``extrema[k] = (site of min d_k, site of max d_k)``.
    pins : tuple
        ``(block, piece, w)``: a design condition "the velocity of ``block`` at the
        start of ``piece`` is ``w``"; the route records ``v - w`` as a constraint and
        continues from ``w`` (so that later closed forms stay short).
    """

    modes: tuple[tuple[tuple[int, ...], ...], ...]
    extrema: tuple[tuple[Site, Site], ...] = ()
    pins: tuple[tuple[int, int, sp.Expr], ...] = ()


@dataclass(frozen=True)
class Interval:
    """A block in one state: ``[start, end]`` inside piece ``piece``."""

    piece: int
    start: sp.Expr
    end: sp.Expr
    state: int
    x0: sp.Expr
    v0: sp.Expr
    acceleration: sp.Expr

    def v(self, time: sp.Expr) -> sp.Expr:
        """Velocity at ``time``."""
        return self.v0 + self.acceleration * (time - self.start)

    def x(self, time: sp.Expr) -> sp.Expr:
        """Position at ``time``."""
        tau = time - self.start
        return self.x0 + self.v0 * tau + self.acceleration * tau**2 / 2


@dataclass(frozen=True)
class ExcursionExtremes:
    """``d_k`` at its assumed extrema: times, values and ``E_k = d_max - d_min``."""

    t_min: sp.Expr
    d_min: sp.Expr
    t_max: sp.Expr
    d_max: sp.Expr
    E: sp.Expr


@dataclass(frozen=True)
class Derivation:
    """What :func:`derive` returns (see the module docstring).

    ``constraints`` and ``periodicity`` are expressions that must vanish;
    ``conditions`` are ``(description, relation)`` pairs that must hold. Every
    result is valid where both are satisfied.
    """

    blocks: tuple[SymbolicBlock, ...]
    schedule: Schedule
    assumption: Assumption
    intervals: tuple[tuple[Interval, ...], ...]
    events: tuple[tuple[int, int, sp.Expr], ...]  #: (block, piece, time)
    constraints: tuple[tuple[str, sp.Expr], ...]
    conditions: tuple[tuple[str, sp.Basic], ...]
    periodicity: tuple[tuple[str, sp.Expr], ...]
    displacement: tuple[sp.Expr, ...]
    X: sp.Expr
    V: sp.Expr
    work: tuple[sp.Expr, ...]
    dissipation: tuple[sp.Expr, ...]
    excursions: tuple[ExcursionExtremes, ...]
    x0: tuple[sp.Expr, ...] = field(default=())
    v0: tuple[sp.Expr, ...] = field(default=())
    #: substitutions made by :meth:`subs`, applied to ``conditions`` only when they
    #: are evaluated (substituting into relations makes SymPy try to decide them)
    pending: tuple[tuple[tuple[sp.Symbol, sp.Expr], ...], ...] = field(default=())

    @property
    def work_total(self) -> sp.Expr:
        """Mechanical work of all actuators over the period."""
        return sp.Add(*self.work)

    def subs(self, mapping: Mapping) -> Derivation:
        """Every expression with ``mapping`` substituted (e.g. solved unknowns)."""
        simultaneous = _is_simultaneous(mapping)

        def sb(e):
            return substitute(e, mapping, simultaneous)

        return replace(
            self,
            schedule=Schedule(
                tuple(sb(e) for e in self.schedule.durations),
                tuple(tuple(sb(e) for e in row) for row in self.schedule.levels),
            ),
            intervals=tuple(
                tuple(
                    replace(
                        iv,
                        start=sb(iv.start),
                        end=sb(iv.end),
                        x0=sb(iv.x0),
                        v0=sb(iv.v0),
                        acceleration=sb(iv.acceleration),
                    )
                    for iv in row
                )
                for row in self.intervals
            ),
            events=tuple((b, j, sb(e)) for b, j, e in self.events),
            constraints=tuple((n, sb(e)) for n, e in self.constraints),
            pending=self.pending + (tuple(dict(mapping).items()),),
            periodicity=tuple((n, sb(e)) for n, e in self.periodicity),
            displacement=tuple(sb(e) for e in self.displacement),
            X=sb(self.X),
            V=sb(self.V),
            work=tuple(sb(e) for e in self.work),
            dissipation=tuple(sb(e) for e in self.dissipation),
            excursions=tuple(
                ExcursionExtremes(*(sb(getattr(e, f)) for f in _EXC)) for e in self.excursions
            ),
            x0=tuple(sb(e) for e in self.x0),
            v0=tuple(sb(e) for e in self.v0),
        )

    def simplified(self, simplify=sp.cancel) -> Derivation:
        """The same results rebuilt from simplified velocities (for short closed forms).

        Every interval's start velocity, end velocity and duration are simplified
        one by one (small expressions), and positions are rebuilt by the exact
        trapezoid rule ``dx = (v_start + v_end) tau / 2`` (constant acceleration);
        ``X``, the work, the dissipation and the excursions are then summed from these.
        """
        n = len(self.blocks)
        simplify = cache(simplify)  # the same velocity is met several times (pure)
        rows = []
        for b in range(n):
            x = sp.sympify(self.x0[b])
            row = []
            for iv in self.intervals[b]:
                start, end = simplify(iv.start), simplify(iv.end)
                v0 = simplify(iv.v0)
                acc = simplify(iv.acceleration)
                row.append(Interval(iv.piece, start, end, iv.state, x, v0, acc))
                x = simplify(x + (v0 + simplify(iv.v(iv.end))) * (end - start) / 2)
            rows.append(tuple(row))

        def x_end(b):
            iv = rows[b][-1]
            return iv.x0 + (iv.v0 + simplify(iv.v(iv.end))) * (iv.end - iv.start) / 2

        disp = tuple(simplify(x_end(b) - self.x0[b]) for b in range(n))
        M = sp.Add(*(blk.mass for blk in self.blocks))
        X = simplify(
            sp.Add(*(blk.mass * dx for blk, dx in zip(self.blocks, disp, strict=True))) / M
        )

        def dx(iv):
            return (iv.v0 + simplify(iv.v(iv.end))) * (iv.end - iv.start) / 2

        def piece_disp(b, j):
            return sp.Add(*(dx(iv) for iv in rows[b] if iv.piece == j))

        npc = len(self.schedule.durations)
        work = tuple(
            simplify(
                sp.Add(
                    *(
                        self.schedule.levels[k][j] * (piece_disp(k + 1, j) - piece_disp(k, j))
                        for j in range(npc)
                    )
                )
            )
            for k in range(n - 1)
        )
        diss = []
        for b, blk in enumerate(self.blocks):
            tot = sp.Integer(0)
            for iv in rows[b]:
                if iv.state == FORWARD:
                    tot += blk.f_fw * dx(iv)
                elif iv.state == BACKWARD:
                    tot -= blk.f_bw * dx(iv)
            diss.append(simplify(tot))
        exc = []
        for k, (smin, smax) in enumerate(self.assumption.extrema):
            vals = []
            for site in (smin, smax):
                r = [iv for iv in rows[k] if iv.piece == site.piece][site.rear]
                f = [iv for iv in rows[k + 1] if iv.piece == site.piece][site.front]
                tz, _, _ = _critical(r, f)
                tz = simplify(tz)

                def x_at(iv, time):
                    return iv.x0 + (iv.v0 + simplify(iv.v(time))) * (time - iv.start) / 2

                vals.append((tz, simplify(x_at(f, tz) - x_at(r, tz))))
            (tmn, dmn), (tmx, dmx) = vals
            exc.append(ExcursionExtremes(tmn, dmn, tmx, dmx, simplify(dmx - dmn)))
        return replace(
            self,
            intervals=tuple(rows),
            displacement=disp,
            X=X,
            V=simplify(X / self.schedule.period),
            work=work,
            dissipation=tuple(diss),
            excursions=tuple(exc),
        )

    def residuals_vanish(self, values: Mapping | None = None) -> bool:
        """All constraints and periodicity residuals are 0 (identically, or at ``values``)."""
        vals = values or {}
        return all(
            sp.cancel(sp.together(sp.sympify(e).subs(vals))) == 0
            for _, e in self.constraints + self.periodicity
        )

    def failed_conditions(self, values: Mapping) -> list[str]:
        """The descriptions of the conditions that fail at ``values`` (exact)."""
        vals = {sp.sympify(k): sp.sympify(v) for k, v in dict(values).items()}
        for mapping in reversed(self.pending):  # compose: later mappings act first
            now = _is_simultaneous(vals)
            vals = {**{k: substitute(sp.sympify(e), vals, now) for k, e in mapping}, **vals}
        simultaneous = _is_simultaneous(vals)
        bad = []
        for name, rel in self.conditions:
            val = substitute(sp.sympify(rel), vals, simultaneous)
            val = _decide(val)
            if val is not True:
                bad.append(name)
        return bad

    def conditions_hold(self, values: Mapping) -> bool:
        """Whether every condition holds at ``values``."""
        return not self.failed_conditions(values)

    def condition_evaluator(
        self, parameters: Sequence[sp.Symbol], slack: float = 1e-9
    ) -> Callable[..., list[str]]:
        """A float evaluator of the conditions: ``f(*values) -> failed descriptions``.

        Every relation ``a >= b`` (or ``>``, ``<=``, ``<``) is evaluated as
        ``a - b >= -slack`` (resp. ``b - a >= -slack``): several conditions of a design
        hold with equality, which round-off would flip, so strict and non-strict
        relations are not told apart here. Use :meth:`failed_conditions` for an exact
        decision. The pending substitutions of :meth:`subs` are applied first.

        Parameters
        ----------
        parameters : sequence of Symbol
            The order of the evaluator's arguments; every free symbol of the
            conditions (after the substitutions) must be among them.
        slack : float
            The absolute slack.

        Raises
        ------
        ParameterError
            If a condition is not a Boolean of inequalities, or has a free symbol not
            in ``parameters``.
        """
        exprs: list[sp.Expr] = []

        def tree(rel):
            if rel in (sp.true, True):
                return ("const", True)
            if rel in (sp.false, False):
                return ("const", False)
            if isinstance(rel, sp.GreaterThan | sp.StrictGreaterThan):
                exprs.append(rel.lhs - rel.rhs)
                return ("ge", len(exprs) - 1)
            if isinstance(rel, sp.LessThan | sp.StrictLessThan):
                exprs.append(rel.rhs - rel.lhs)
                return ("ge", len(exprs) - 1)
            if isinstance(rel, sp.And | sp.Or):
                return (type(rel).__name__.lower(), [tree(a) for a in rel.args])
            if isinstance(rel, sp.Not):
                return ("not", tree(rel.args[0]))
            raise ParameterError(f"condition {rel} is not a Boolean of inequalities")

        trees = [(name, tree(sp.sympify(rel))) for name, rel in self.conditions]
        for mapping in self.pending:
            m = dict(mapping)
            simultaneous = _is_simultaneous(m)
            exprs = [substitute(sp.sympify(e), m, simultaneous) for e in exprs]
        params = tuple(parameters)
        extra = set().union(*(e.free_symbols for e in exprs)) - set(params) if exprs else set()
        if extra:
            names = ", ".join(sorted(map(str, extra)))
            raise ParameterError(f"the conditions depend on {names}, not among the parameters")
        fn = sp.lambdify(params, exprs, cse=True)

        def holds(node, vals):
            kind, arg = node
            if kind == "const":
                return arg
            if kind == "ge":
                return bool(vals[arg] >= -slack)
            if kind == "and":
                return all(holds(a, vals) for a in arg)
            if kind == "or":
                return any(holds(a, vals) for a in arg)
            return not holds(arg, vals)

        def evaluate(*values: float) -> list[str]:
            vals = fn(*values) if exprs else []
            return [name for name, node in trees if not holds(node, vals)]

        return evaluate


_EXC = ("t_min", "d_min", "t_max", "d_max", "E")


def _decide(rel: sp.Basic) -> bool | sp.Basic:
    """Evaluate a relation (or a Boolean of relations) with numeric entries."""
    if rel in (sp.true, True):
        return True
    if rel in (sp.false, False):
        return False
    if isinstance(rel, sp.Relational):
        lhs = sp.nsimplify(sp.cancel(sp.together(rel.lhs - rel.rhs)))
        if lhs.free_symbols:
            return rel
        return bool(type(rel)(lhs, 0))
    if isinstance(rel, sp.And):
        vals = [_decide(a) for a in rel.args]
        return all(v is True for v in vals) if all(isinstance(v, bool) for v in vals) else rel
    if isinstance(rel, sp.Or):
        vals = [_decide(a) for a in rel.args]
        if any(v is True for v in vals):
            return True
        return False if all(v is False for v in vals) else rel
    if isinstance(rel, sp.Not):
        v = _decide(rel.args[0])
        return (not v) if isinstance(v, bool) else rel
    return rel


_NAME = {FORWARD: "forward", BACKWARD: "backward", STUCK: "stuck"}


@cache
def _block_mode(state: int, mass: sp.Expr, f_fw: sp.Expr, f_bw: sp.Expr):
    return block_mode(state, mass, f_fw, f_bw)  # pure: once per block and state


def _mode(b: SymbolicBlock, state: int, a: sp.Expr):
    bm = _block_mode(state, b.mass, b.f_fw, b.f_bw)
    return bm.acceleration.subs(applied_force, a), bm.start_condition.subs(applied_force, a)


def derive(
    blocks: Sequence[SymbolicBlock],
    schedule: Schedule,
    assumption: Assumption,
    x0: Sequence | None = None,
    v0: Sequence | None = None,
) -> Derivation:
    """Derive the motion of the crawler under ``schedule`` with the assumed states.

    Parameters
    ----------
    blocks : sequence of SymbolicBlock
        Rear to front, ``N >= 2``.
    schedule : Schedule
        ``N - 1`` actuators.
    assumption : Assumption
        States per block and piece, and the sites of the excursion extrema.
    x0, v0 : sequences, optional
        Initial positions (default ``x_i = i``) and velocities (default symbols
        ``v0_i``, to be fixed by the periodicity residuals).

    Raises
    ------
    ParameterError
        If the shapes disagree or an event is assumed where none can occur.
    """
    blocks = tuple(blocks)
    n = len(blocks)
    if n < 2:
        raise ParameterError(f"a crawler needs N >= 2 blocks, got {n}")
    if len(schedule.levels) != n - 1:
        raise ParameterError(f"N = {n} blocks need {n - 1} actuators, got {len(schedule.levels)}")
    if len(assumption.modes) != n:
        raise ParameterError(
            f"the assumption has modes for {len(assumption.modes)} blocks, not {n}"
        )
    npc = len(schedule.durations)
    x0 = tuple(sp.sympify(v) for v in (x0 if x0 is not None else range(n)))
    v0 = tuple(
        sp.sympify(v) for v in (v0 if v0 is not None else sp.symbols(f"v0_1:{n + 1}", real=True))
    )
    starts = schedule.starts
    T = schedule.period
    pins = {(b, j): sp.sympify(w) for b, j, w in assumption.pins}
    intervals, events, constraints, conditions, periodicity = [], [], [], [], []
    for b, blk in enumerate(blocks):
        rows = assumption.modes[b]
        if len(rows) != npc:
            raise ParameterError(f"block {b}: modes for {len(rows)} pieces, not {npc}")
        x, v = x0[b], v0[b]
        prev = rows[-1][-1]  # the state before t = 0 (periodic wrap)
        ivs = []
        for j, states in enumerate(rows):
            if not 1 <= len(states) <= 2:
                raise ParameterError(f"block {b}, piece {j}: one or two states, got {states}")
            a = schedule.applied(b, j, n)
            tc, end = starts[j], starts[j] + schedule.durations[j]
            if (b, j) in pins:
                w = pins[(b, j)]
                constraints.append((f"block {b}, piece {j}: pinned velocity", v - w))
                v = w
            for i, st in enumerate(states):
                if st not in (FORWARD, BACKWARD, STUCK):
                    raise ParameterError(f"block {b}, piece {j}: unknown state {st!r}")
                acc, start_cond = _mode(blk, st, a)
                tag = f"block {b}, piece {j}, {_NAME[st]}"
                at_rest = i > 0  # after an event the block is at rest
                if i == 0 and (prev == STUCK or st != prev):
                    # after a stuck interval, or a sliding block changing its state at a
                    # piece boundary: the block is at rest there
                    if v != 0:
                        constraints.append((f"{tag}: block at rest at t = {tc}", v))
                    v = sp.Integer(0)
                    at_rest = True
                if at_rest:
                    conditions.append((f"{tag}: starts from rest", start_cond))
                if i + 1 < len(states):  # an event: the velocity reaches zero
                    if st == STUCK:
                        raise ParameterError(f"{tag}: a stuck block cannot have an event")
                    te = tc - v / acc
                    events.append((b, j, te))
                    conditions.append((f"{tag}: event after the piece starts", te > tc))
                    conditions.append((f"{tag}: event before the piece ends", te < end))
                    if not at_rest:
                        conditions.append((f"{tag}: sliding at the start", st * v > 0))
                else:
                    te = end
                    if st != STUCK:
                        if not at_rest:
                            conditions.append((f"{tag}: sliding at the start", st * v >= 0))
                        conditions.append(
                            (f"{tag}: sliding at the end", st * (v + acc * (te - tc)) >= 0)
                        )
                iv = Interval(j, tc, te, st, x, v, acc)
                ivs.append(iv)
                x = iv.x(te)
                v = sp.Integer(0) if i + 1 < len(states) else iv.v(te)
                tc = te
                prev = st
        intervals.append(tuple(ivs))
        periodicity.append((f"block {b}: velocity after one period", v - v0[b]))
    intervals_t = tuple(intervals)
    disp = tuple(iv_row[-1].x(T) - x0[b] for b, iv_row in enumerate(intervals_t))
    M = sp.Add(*(blk.mass for blk in blocks))
    X = sp.Add(*(blk.mass * dx for blk, dx in zip(blocks, disp, strict=True))) / M
    for k in range(n - 1):
        periodicity.append((f"excursion {k}: d after one period", disp[k + 1] - disp[k]))

    # work of actuator k: sum over pieces of f_kj (dx_{k+1} - dx_k) on that piece
    def piece_disp(b: int, j: int) -> sp.Expr:
        row = [iv for iv in intervals_t[b] if iv.piece == j]
        return row[-1].x(row[-1].end) - row[0].x0

    work = tuple(
        sp.Add(
            *(schedule.levels[k][j] * (piece_disp(k + 1, j) - piece_disp(k, j)) for j in range(npc))
        )
        for k in range(n - 1)
    )
    dissipation = []
    for b, blk in enumerate(blocks):
        tot = sp.Integer(0)
        for iv in intervals_t[b]:
            dx = iv.x(iv.end) - iv.x0
            if iv.state == FORWARD:
                tot += blk.f_fw * dx
            elif iv.state == BACKWARD:
                tot += -blk.f_bw * dx
        dissipation.append(tot)
    excursions = []
    for k, (smin, smax) in enumerate(assumption.extrema):
        cands = []
        for j in range(npc):
            rear = [iv for iv in intervals_t[k] if iv.piece == j]
            front = [iv for iv in intervals_t[k + 1] if iv.piece == j]
            for i1, r in enumerate(rear):
                for i2, f in enumerate(front):
                    cands.append((Site(j, i1, i2), _critical(r, f)))
        by_site = dict(cands)
        out = []
        for which, site in (("min", smin), ("max", smax)):
            if site not in by_site:
                raise ParameterError(f"excursion {k}: no sub-interval {site}")
            tz, dz, local = by_site[site]
            tag = f"excursion {k}: {which} at {site}"
            conditions.extend((f"{tag}: {nm}", rel) for nm, rel in local)
            for other, (to, do, loc_o) in cands:
                if other == site or to is None:
                    continue
                inside = sp.And(*(rel for _, rel in loc_o))
                better = (do >= dz) if which == "min" else (do <= dz)
                conditions.append((f"{tag}: global against {other}", sp.Or(sp.Not(inside), better)))
            out.append((tz, dz))
        (tmn, dmn), (tmx, dmx) = out
        excursions.append(ExcursionExtremes(tmn, dmn, tmx, dmx, dmx - dmn))
    return Derivation(
        blocks=blocks,
        schedule=schedule,
        assumption=assumption,
        intervals=intervals_t,
        events=tuple(events),
        constraints=tuple(constraints),
        conditions=tuple(conditions),
        periodicity=tuple(periodicity),
        displacement=disp,
        X=X,
        V=X / T,
        work=work,
        dissipation=tuple(dissipation),
        excursions=tuple(excursions),
        x0=x0,
        v0=v0,
    )


def _critical(rear: Interval, front: Interval):
    """The zero of ``d' = v_front - v_rear`` on the overlap of two sub-intervals.

    Returns ``(t*, d(t*), local conditions)``; ``t* = None`` when ``d'`` is constant
    there (then the extremum is not at an isolated zero).
    """
    slope = sp.cancel(front.acceleration - rear.acceleration)
    if slope == 0:
        return None, None, ()
    # v_f(t) - v_r(t) = c + slope t = 0
    c = front.v0 - front.acceleration * front.start - rear.v0 + rear.acceleration * rear.start
    tstar = -c / slope
    d = front.x(tstar) - rear.x(tstar)
    local = (
        ("zero after both sub-intervals start", sp.And(tstar >= rear.start, tstar >= front.start)),
        ("zero before both sub-intervals end", sp.And(tstar <= rear.end, tstar <= front.end)),
    )
    return tstar, d, local


def _rest_state(a: Fraction, blk: SymbolicBlock) -> int:
    if a > blk.f_fw:
        return FORWARD
    if a < -blk.f_bw:
        return BACKWARD
    return STUCK


def infer(
    blocks: Sequence[SymbolicBlock],
    schedule: Schedule,
    v0: Sequence | None = None,
    max_periods: int = 50,
) -> tuple[Assumption, tuple[sp.Rational, ...]]:
    """The motion at a rational point: the assumption that holds there.

    Each block is integrated exactly (rational arithmetic) from ``v0`` (default at
    rest) period after period until its velocity at the period start repeats; the
    states of that last period and the global extrema of every ``d_k`` (at zeros of
    ``d_k'``) form the assumption.

    Returns
    -------
    assumption : Assumption
    v_periodic : tuple
        The block velocities at ``t = 0`` on the periodic orbit.

    Raises
    ------
    ParameterError
        If an entry is not a number, or the velocities do not repeat within
        ``max_periods`` periods.
    """
    blocks = tuple(blocks)
    n = len(blocks)
    for blk in blocks:
        for e in (blk.mass, blk.f_fw, blk.f_bw):
            if not e.is_number:
                raise ParameterError("infer needs numeric blocks")
    durs = [sp.Rational(d) for d in schedule.durations]
    vel = [sp.Rational(v) for v in (v0 or [0] * n)]
    for _ in range(max_periods):
        rows, vend = [], []
        for b, blk in enumerate(blocks):
            v, row = vel[b], []
            for j, D in enumerate(durs):
                a = sp.Rational(schedule.applied(b, j, n))
                st = (FORWARD if v > 0 else BACKWARD) if v != 0 else _rest_state(a, blk)
                acc = (
                    (a - blk.f_fw) / blk.mass
                    if st == FORWARD
                    else ((a + blk.f_bw) / blk.mass if st == BACKWARD else 0)
                )
                if st != STUCK and acc * st < 0 and -v / acc < D:
                    st2 = _rest_state(a, blk)
                    row.append((st, st2))
                    acc2 = (
                        (a - blk.f_fw) / blk.mass
                        if st2 == FORWARD
                        else ((a + blk.f_bw) / blk.mass if st2 == BACKWARD else 0)
                    )
                    v = acc2 * (D + v / acc)
                else:
                    row.append((st,))
                    v = v + acc * D
            rows.append(tuple(row))
            vend.append(v)
        if vend == vel:
            break
        vel = vend
    else:
        raise ParameterError(f"the velocities do not repeat within {max_periods} periods")
    base = Assumption(tuple(rows))
    d = derive(blocks, schedule, base, v0=vel)
    extrema = []
    for k in range(n - 1):
        cands = []
        for j in range(len(durs)):
            rear = [iv for iv in d.intervals[k] if iv.piece == j]
            front = [iv for iv in d.intervals[k + 1] if iv.piece == j]
            for i1, r in enumerate(rear):
                for i2, f in enumerate(front):
                    tz, dz, local = _critical(r, f)
                    if tz is not None and all(_decide(rel) is True for _, rel in local):
                        cands.append((sp.Rational(dz), Site(j, i1, i2)))
        if not cands:
            raise ParameterError(f"d_{k}' has no zero: the excursion {k} is not periodic")
        extrema.append((min(cands, key=lambda c: c[0])[1], max(cands, key=lambda c: c[0])[1]))
    return Assumption(tuple(rows), tuple(extrema)), tuple(vel)


def _is_simultaneous(mapping: Mapping) -> bool:
    """Symbols as keys and no key in a value: ``subs`` and ``xreplace`` then agree."""
    keys = set(mapping)
    return all(isinstance(k, sp.Symbol) for k in keys) and not any(
        sp.sympify(v).free_symbols & keys for v in mapping.values()
    )


def substitute(expr: sp.Expr, mapping: Mapping, simultaneous: bool | None = None) -> sp.Expr:
    """``expr.subs(mapping)``, as ``xreplace`` where that is the same substitution.

    With symbols as keys and no key in a value, the sequential ``subs`` and the
    simultaneous ``xreplace`` give the same expression (both rebuild each node with its
    new arguments), but ``subs`` compares every rebuilt node with the old one
    structurally (``Basic.is_same``), quadratic in the size of the expression: on the
    large closed forms of the extensions that was most of ``wormsym derive``'s time.

    Parameters
    ----------
    expr : sympy.Expr
        The expression (sympified).
    mapping : Mapping
        ``{old: new}``.
    simultaneous : bool, optional
        The result of :func:`_is_simultaneous` for ``mapping`` if known (computed once
        for many expressions).
    """
    e = sp.sympify(expr)
    if simultaneous is None:
        simultaneous = _is_simultaneous(mapping)
    if simultaneous:
        return e.xreplace({k: sp.sympify(v) for k, v in mapping.items()})
    return e.subs(mapping)


def solve_chain(steps: Sequence[tuple[sp.Expr, sp.Symbol]]) -> dict[sp.Symbol, sp.Expr]:
    """Solve equations one unknown at a time, each linear in its unknown.

    ``steps = [(expr, x), ...]``: ``expr = 0`` is solved for ``x`` after the earlier
    solutions are substituted (a triangular system, as the design conditions of a
    gait usually are: each fixes one level or one duration).

    Raises
    ------
    ParameterError
        If an equation is not linear in its unknown (after substitution).
    """
    sol: dict[sp.Symbol, sp.Expr] = {}
    R = ring_of([*(e for e, _ in steps), *(x for _, x in steps)])
    for expr, x in steps:
        # the substituted equation's reduced numerator, by polynomial arithmetic on the
        # tree (the substituted tree itself is never built); its root in the form
        # ``sp.cancel`` gives (the pair is reduced and normalised as there)
        pq = fraction_polys(expr, sol, R) if R is not None else None
        if pq is not None:
            try:
                c1, c0 = linear_coefficients(pq[0], x)
            except ValueError:
                raise ParameterError(
                    f"the equation for {x} is not linear in it: {pq[0].as_expr()}"
                ) from None
            p, q = (-c0).cancel(c1)
            sol[x] = p.as_expr() / q.as_expr()
            continue
        num = sp.numer(sp.together(substitute(expr, sol)))
        poly = sp.Poly(sp.expand(num), x)
        if poly.degree() != 1:
            raise ParameterError(f"the equation for {x} is not linear in it: {num}")
        c1, c0 = poly.all_coeffs()
        sol[x] = sp.cancel(-c0 / c1)
    return sol
