"""Relay-type gaits built lobe by lobe: unequal strokes in closed form (numeric, SymPy-free).

A *lobe* is a maximal stretch where ``v = (x2' - x1')/2`` keeps its sign; on it ``d`` moves
monotonically. The best gaits found are made of one kind of lobe (the stroke of the relay
gait, :mod:`wormsym.optimize.relay`), entered with both blocks sliding forward at ``u = u0``
and ``v = 0``. For a positive lobe (the rear block is block 1; a negative lobe is its mirror):

1. ``f = +F`` (a bang arc when ``F = f_u``): block 1 decelerates at ``F + f_fw`` until it
   stops, after ``t1 = u0/(F + f_fw)``; there ``u = v = v1 = F u0/(F + f_fw)``;
2. ``f = c <= f_bw`` for a time ``s``: static friction holds block 1 (at the edge of sticking
   when ``c = f_bw``), block 2 is pumped, ``u = v`` rise at ``(c - f_fw)/2`` to ``v2``;
3. ``f = -F`` for ``t3 = v2/F``: block 1 is pulled forward off rest, ``v`` falls to 0 while
   both blocks slide forward (``u' = -f_fw``);
4. a coast ``f = 0`` for a time ``t_c``: both blocks slide forward, ``v = 0``, ``u' = -f_fw``.

A *cut* lobe ends arc 1 before block 1 stops (after ``t1 = u0/(F + f_fw) - cut``); it has no
hold (``s = 0``), both blocks slide forward throughout, ``v`` rises at ``F`` and falls at ``F``
(``t3 = t1``). Small lobes that turn round early are cut lobes: at the paper's constants,
``L = 20``, two full lobes and two small ones (one cut) beat the relay gait.

Every quantity of a lobe is a closed form in ``(u0, s, t_c, cut)`` (:func:`lobe`); a gait is a
cyclic sequence of ``2 m`` lobes of alternating sign with ``u`` periodic, durations summing to
``T`` and ``d``'s partial sums spanning the excursion. The lobes need not be equal: this
family contains the relay gait (``m = 1``, equal lobes), its ``m``-fold tilings, and
unequal splits. :func:`search` maximises the mean speed over it (random splits and, with
:class:`SearchOptions`, every full/small pattern, :func:`patterns`); every answer is converted to
a piecewise-constant force (:func:`to_segments`) and measured by the exact simulator by the
caller. Unit masses throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Lobe",
    "lobe",
    "LobeGait",
    "evaluate",
    "patterns",
    "SearchOptions",
    "search",
    "to_segments",
]


@dataclass(frozen=True)
class Lobe:
    """One lobe in closed form (positive orientation).

    Attributes
    ----------
    u0, u_out : float
        ``u`` at entry and exit (``v = 0`` at both).
    durations : tuple
        ``(t1, s, t3, t_c)``: the four arcs.
    e : float
        ``|d|``'s monotone move over the lobe.
    area_u : float
        ``int u dt`` over the lobe (the centre of mass's advance).
    """

    u0: float
    u_out: float
    durations: tuple[float, float, float, float]
    e: float
    area_u: float

    @property
    def duration(self) -> float:
        """The lobe's length."""
        return float(sum(self.durations))


def _arcs(u0, s, tc, F: float, c: float, f_fw: float, cut=0.0):
    """``(t1, t3, u_out, e, area)`` of lobes entered at ``u0`` (floats or arrays alike).

    ``cut >= 0`` ends the first arc that much before block 1 stops (then ``s`` must be 0:
    a hold needs block 1 at rest); both blocks slide forward throughout such a lobe.
    """
    t1 = u0 / (F + f_fw) - cut
    v1 = F * t1  # v at the end of the first arc (= u there when block 1 stops)
    u1 = u0 - f_fw * t1
    a = (c - f_fw) / 2
    v2 = v1 + a * s
    u2 = u1 + a * s
    t3 = v2 / F
    u3 = u2 - f_fw * t3
    e = F * t1 * t1 + 2 * (v1 * s + a * s * s / 2) + v2 * v2 / F
    area = (
        u0 * t1 - f_fw * t1 * t1 / 2
        + u1 * s + a * s * s / 2
        + u2 * t3 - f_fw * t3 * t3 / 2
        + u3 * tc - f_fw * tc * tc / 2
    )  # fmt: skip
    return t1, t3, u3 - f_fw * tc, e, area


def lobe(u0: float, s: float, tc: float, F: float, c: float, f_fw: float, cut: float = 0.0) -> Lobe:
    """The lobe entered at ``u = u0, v = 0`` with hold ``s``, coast ``tc`` (module docstring).

    Parameters
    ----------
    u0 : float
        ``u`` at entry, ``> 0``.
    s, tc : float
        Hold and coast times, ``>= 0``.
    F, c : float
        Bang level and hold force, ``f_fw < c <= f_bw`` (the caller's constraint), ``F > f_fw``.
    f_fw : float
        Forward friction.
    cut : float
        ``0 <= cut <= u0/(F + f_fw)``: the first arc ends ``cut`` before block 1 stops (a
        *cut* lobe, ``s = 0``: both blocks slide forward throughout, ``v`` rises at ``F``
        and falls at ``F``).

    Returns
    -------
    Lobe
    """
    if cut > 0 and s > 0:
        raise ValueError("a cut lobe has no hold (block 1 never stops)")
    t1, t3, u_out, e, area = _arcs(u0, s, tc, F, c, f_fw, cut)
    return Lobe(u0, u_out, (t1, s, t3, tc), e, area)


@dataclass(frozen=True)
class LobeGait:
    """A cyclic sequence of lobes (alternating sign, the first positive) and its value.

    Attributes
    ----------
    lobes : tuple of Lobe
    V : float
        Mean speed ``sum(area_u) / T``.
    E : float
        Range of ``d`` over the period (from the partial sums of the signed moves).
    u_gap, d_gap, T_gap : float
        Residuals of the closure conditions: ``u`` periodic, ``d`` returns, durations sum to T.
    """

    lobes: tuple[Lobe, ...]
    V: float
    E: float
    u_gap: float
    d_gap: float
    T_gap: float


def evaluate(x: np.ndarray, m: int, T: float, F: float, c: float, f_fw: float) -> LobeGait:
    """The gait of ``2 m`` lobes with parameters ``x = (u0, p_1, tc_1, ..., p_2m, tc_2m)``.

    Each lobe is entered at the previous lobe's exit ``u``; ``p >= 0`` is its hold ``s``,
    ``p < 0`` cuts its first arc by ``-p`` (at most to nothing, :func:`lobe`). The residuals
    say how far the sequence is from closing (they are constraints of :func:`search`).
    """
    u = float(x[0])
    lobes = []
    for j in range(2 * m):
        p = float(x[1 + 2 * j])
        cut = min(max(-p, 0.0), u / (F + f_fw))
        lb = lobe(u, max(p, 0.0), float(x[2 + 2 * j]), F, c, f_fw, cut)
        lobes.append(lb)
        u = lb.u_out
    d = np.cumsum([(lb.e if j % 2 == 0 else -lb.e) for j, lb in enumerate(lobes)])
    pts = np.concatenate([[0.0], d])
    tot = sum(lb.duration for lb in lobes)
    return LobeGait(
        tuple(lobes),
        sum(lb.area_u for lb in lobes) / T,
        float(pts.max() - pts.min()),
        u - float(x[0]),
        float(d[-1]),
        tot - T,
    )


def to_segments(
    g: LobeGait, F: float, c: float, T: float | None = None
) -> tuple[list[list[float]], tuple[float, float]]:
    """``([[duration, force], ...], (x1', x2') at t = 0)`` of a lobe gait.

    Arcs shorter than ``1e-12`` of the period are merged into the one before, equal
    consecutive forces joined; the first lobe is positive (block 1 is the rear block). With
    ``T`` the durations are scaled to sum to ``T`` (the search closes the period to 1e-9
    only), the last one taking the rounding.
    """
    total = sum(lb.duration for lb in g.lobes)
    segs: list[list[float]] = []
    for j, lb in enumerate(g.lobes):
        sg = 1.0 if j % 2 == 0 else -1.0
        for dur, f in zip(lb.durations, (F, c, -F, 0.0), strict=True):
            if dur <= 1e-12 * total:  # an arc that vanished: its time joins the last one
                if segs:
                    segs[-1][0] += float(dur)
                continue
            if segs and segs[-1][1] == sg * f:
                segs[-1][0] += float(dur)
            else:
                segs.append([float(dur), sg * f])
    if T is not None:
        k = T / sum(d for d, _ in segs)
        for sg in segs:
            sg[0] *= k
        segs[-1][0] = T - sum(d for d, _ in segs[:-1])
    u0 = g.lobes[0].u0
    return segs, (u0, u0)


def _pairs(k: int) -> list[tuple[int, int]]:
    return [(i, j) for i in range(k) for j in range(i + 1, k)]


def _batch(X: np.ndarray, m: int, T: float, F: float, c: float, f_fw: float):
    """:func:`evaluate` on the rows of ``X`` at once.

    ``(V, u_gap, d_gap, T_gap, moves, entries)``; ``entries``: ``u`` entering each lobe.
    """
    u = X[:, 0].copy()
    area = np.zeros(len(X))
    tot = np.zeros(len(X))
    moves = np.empty((len(X), 2 * m))
    entries = np.empty((len(X), 2 * m))
    for j in range(2 * m):
        entries[:, j] = u
        p, tc = X[:, 1 + 2 * j], X[:, 2 + 2 * j]
        cut = np.minimum(np.maximum(-p, 0.0), u / (F + f_fw))
        s = np.maximum(p, 0.0)
        t1, t3, u_out, moves[:, j], a_j = _arcs(u, s, tc, F, c, f_fw, cut)
        area += a_j
        tot += t1 + s + t3 + tc
        u = u_out
    signs = np.where(np.arange(2 * m) % 2, -1.0, 1.0)
    return area / T, u - X[:, 0], moves @ signs, tot - T, moves, entries


def patterns(m: int) -> list[tuple[bool, ...]]:
    """The full/small patterns of ``2 m`` lobes, one per cyclic class, fewest full first.

    ``True`` marks a *full* lobe (its move is pinned to ``L``), ``False`` a small one (its
    move is free below ``L``). Rotating a cycle of lobes (and mirroring it, which swaps the
    blocks) changes neither ``V`` nor ``E``, so one pattern per rotation class is enough;
    the pattern with no full lobe is the ``E <= L`` formulation and is left out.
    """
    k = 2 * m
    seen: set[tuple[bool, ...]] = set()
    out = []
    for bits in range(1, 2**k):
        pat = tuple(bool(bits >> j & 1) for j in range(k))
        canon = max(pat[r:] + pat[:r] for r in range(k))
        if canon not in seen:
            seen.add(canon)
            out.append(canon)
    out.sort(key=lambda q: (sum(q), tuple(not b for b in q)))
    return out


@dataclass(frozen=True)
class SearchOptions:
    """The budgets of :func:`search` (starts and iterations: no clock, deterministic).

    Attributes
    ----------
    n_starts : int
        Starts per formulation (the first is the equal split, the others random splits).
    seed : int
        Random seed of those starts.
    maxiter : int
        SLSQP iterations per start.
    eq_lobes : tuple of int
        For ``E = L``: the lobes tried, one at a time, as the one whose move equals ``L``.
    cut : bool
        Also search lobes whose first arc may end before the block stops (``p < 0`` in
        :func:`evaluate`): the same formulations and starts, with the cut allowed.
    patterns : int
        At most this many full/small patterns (:func:`patterns`, fewest full lobes first),
        each from its own structured start (full lobes longer, small ones without hold), in
        both lobe kinds (with and without the cut).
    """

    n_starts: int = 4
    seed: int = 0
    maxiter: int = 200
    eq_lobes: tuple[int, ...] = (0, 1)
    cut: bool = False
    patterns: int = 0


def _pattern_start(pat: tuple[bool, ...], T: float, L: float, F: float, c: float, f_fw: float):
    """A start for a pattern ``pat`` (full lobes ``True``).

    No coast, small lobes without hold, full lobes with the hold that makes their move
    ``L`` (a quadratic), all entered at the ``u0`` (by bisection) that makes the durations
    sum to ``T``.
    """
    k = len(pat)
    a = (c - f_fw) / 2

    def lobes_at(u0):
        t1 = u0 / (F + f_fw)
        v1 = F * t1
        qa, qb, qc = a + a * a / F, 2 * v1 * (1 + a / F), F * t1 * t1 + v1 * v1 / F - L
        s = (-qb + math.sqrt(qb * qb - 4 * qa * qc)) / (2 * qa) if qc < 0 else 0.0
        full = 2 * t1 + s + a * s / F  # t1 + s + t3, t3 = (v1 + a s)/F
        return s, sum(full if f else 2 * t1 for f in pat)

    lo, hi = 1e-3 * math.sqrt(F * L), 4 * math.sqrt(F * L)
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if lobes_at(mid)[1] < T else (lo, mid)
    s_full = lobes_at(lo)[0]
    x0 = np.zeros(1 + 2 * k)
    x0[0] = lo
    for j in range(k):
        x0[1 + 2 * j] = s_full if pat[j] else 0.0
    return x0


def search(
    T: float,
    L: float,
    f_bw: float,
    f_fw: float,
    f_u: float,
    m: int,
    equal: bool,
    options: SearchOptions | None = None,
) -> list[LobeGait]:
    """Lobe gaits of ``2 m`` lobes maximising ``V`` with ``E = L`` (or ``E <= L``).

    SLSQP on the closed forms (``F = f_u``, ``c = f_bw``; gradients by forward differences
    of the vectorised closed forms). The excursion is written smoothly: every pair of the
    partial sums ``P_i`` of the signed moves differs by at most ``L``; for ``E = L`` one
    lobe's move equals ``L`` (tried for each lobe of ``options.eq_lobes``; the others follow
    by rotating the cycle), and the ``E <= L`` formulation with only its ``E = L`` results
    kept. Starts: the equal split, then random unequal splits; then, with
    ``options.patterns``, every full/small pattern (:func:`patterns`): its full lobes pinned
    to ``L`` (for ``E <= L`` too: a pattern is a face of the feasible set), from a start
    that gives full lobes the longer share. Returns the closed sequences found (residuals
    ``<= 1e-9`` relative), best first.

    Parameters
    ----------
    T, L, f_bw, f_fw, f_u : float
        Period, excursion, friction and actuator bound.
    m : int
        Lobe pairs per period.
    equal : bool
        ``E = L`` (else ``E <= L``).
    options : SearchOptions, optional
        Budgets (defaults: :class:`SearchOptions`).

    Returns
    -------
    list of LobeGait
    """
    from scipy.optimize import minimize

    opt = options or SearchOptions()
    F, c = f_u, f_bw
    rng = np.random.default_rng(opt.seed)
    k = 2 * m
    n = 1 + 2 * k
    scale_u = math.sqrt(f_u * L)
    pi, pj = (np.array(z, dtype=int) for z in zip(*_pairs(k), strict=True))  # k >= 2
    lower = np.tril(np.ones((k, k)), -1)  # P_i = sum of the signed moves before lobe i
    signs = np.where(np.arange(k) % 2, -1.0, 1.0)
    cache: dict[bytes, tuple] = {}

    def parts(x, pins, cut):
        key = x.tobytes()
        if key not in cache:
            if len(cache) > 64:
                cache.clear()
            h = 1e-7 * np.maximum(1.0, np.abs(x))
            X = np.vstack([x, x + np.diag(h)])
            V, ug, dg, tg, moves, entries = _batch(X, m, T, F, c, f_fw)
            P = (moves * signs) @ lower.T
            diff = P[:, pj] - P[:, pi]
            ineq = np.hstack([(L - diff) / L, (L + diff) / L])
            # a cut lobe's first arc cannot be cut by more than its length
            cut_room = (entries / (F + f_fw) + X[:, 1::2]) / T
            eq = np.column_stack([ug / scale_u, dg / L, tg / T])
            objv = -V / scale_u
            cache[key] = (objv, eq, ineq, moves, cut_room)
        objv, eq, ineq, moves, cut_room = cache[key]
        if cut:
            ineq = np.hstack([ineq, cut_room])
        h = 1e-7 * np.maximum(1.0, np.abs(x))
        if pins:
            eq = np.column_stack([eq, (moves[:, list(pins)] - L) / L])
        return (
            objv[0], (objv[1:] - objv[0]) / h,
            eq[0], ((eq[1:] - eq[0]) / h[:, None]).T,
            ineq[0], ((ineq[1:] - ineq[0]) / h[:, None]).T,
        )  # fmt: skip

    out = []

    def run(x0, pins, cut):
        cons = [
            {"type": "eq", "fun": lambda x: parts(x, pins, cut)[2],
             "jac": lambda x: parts(x, pins, cut)[3]},
            {"type": "ineq", "fun": lambda x: parts(x, pins, cut)[4],
             "jac": lambda x: parts(x, pins, cut)[5]},
        ]  # fmt: skip
        bnds = [(1e-6, 4 * scale_u + f_bw * T)] + [(-T if cut else 0.0, T), (0.0, T)] * k
        try:
            res = minimize(
                lambda x: parts(x, pins, cut)[0], x0, jac=lambda x: parts(x, pins, cut)[1],
                method="SLSQP", bounds=bnds, constraints=cons,
                options={"maxiter": opt.maxiter, "ftol": 1e-14},
            )  # fmt: skip
        except (ValueError, ArithmeticError):
            return
        g = evaluate(res.x, m, T, F, c, f_fw)
        ok = (
            abs(g.u_gap) <= 1e-9 * scale_u
            and abs(g.d_gap) <= 1e-9 * L
            and abs(g.T_gap) <= 1e-9 * T
            and (abs(g.E - L) <= 1e-9 * L if equal else g.E <= L * (1 + 1e-9))
            and all(lb.u_out > 0 and min(lb.durations) >= 0 for lb in g.lobes)
        )
        if ok:
            out.append(g)

    # E = L: one lobe's move pinned to L (each of ``eq_lobes``), and also the E <= L
    # formulation, whose optimum usually meets L (V grows with L) and which SLSQP reaches
    # from starts where the pinned one stalls; only sequences with E = L are kept
    starts = []
    for lob in (*opt.eq_lobes, None) if equal else (None,):
        for st in range(opt.n_starts):
            x0 = np.empty(n)
            w = np.ones(k) if st == 0 else rng.uniform(0.4, 1.6, k)
            x0[0] = 0.6 * scale_u * (1 if st == 0 else rng.uniform(0.6, 1.3))
            share = w / w.sum() * T
            for j in range(k):
                x0[1 + 2 * j] = 0.15 * share[j]
                x0[2 + 2 * j] = 0.25 * share[j]
            starts.append((x0, () if lob is None else (lob,)))
    for x0, pins in starts:
        run(x0, pins, False)
    if opt.cut:
        for x0, pins in starts:
            run(x0.copy(), pins, True)
    for pat in patterns(m)[: opt.patterns]:
        pins = tuple(j for j in range(k) if pat[j])
        for cut in (False, True):
            run(_pattern_start(pat, T, L, F, c, f_fw), pins, cut)
    out.sort(key=lambda g: -g.V)
    return out
