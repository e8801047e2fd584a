"""The speed and energy searches over the strokes of a crawler of length actuators.

A model whose actuators are all length actuators (``kind = "length"``,
:mod:`wormsym.model.stroke`) prescribes the shape ``d_k(t)``; the motion follows from it
(:func:`wormsym.simulate.strokes.simulate_strokes`). ``wormsym optimize --model`` on such
a model searches over the strokes themselves.

The admissible set
------------------
Per actuator ``k``, a stroke of the model's own form with ``K`` pieces (``--segments``;
default the model's own count, at least 4):

- ``points`` (piecewise linear ``d``): the ``K - 1`` inner breakpoints in time and the
  ``K`` values ``d_k(t_j)`` (``d(T) = d(0)``) are free;
- ``rates`` (continuous, piecewise-linear rate, ``d`` piecewise quadratic): the ``K - 1``
  inner breakpoints and the rates there are free, ``r(T) = r(0)`` and the rate's mean is 0
  (``d(T) = d(0)``).

The period ``T`` is the model's; every excursion ``E_k = max d_k - min d_k <= L_k``
(``--L``, one for all or one per actuator; the least distance the model's own stroke
keeps is kept as the least ``d_k``). Two further limits are options: ``|d_k'| <= r_u,k``
(``--rate-max``) and ``|f_k| <= f_u,k`` on the actuator force the exact route reports
(``--f-u``; only for ``rates`` strokes, whose forces are finite: a corner of a ``points``
stroke is an impulse, an unbounded force). A prescribed shape has no springs or dampers
(a model refuses links with length actuators), so the work balance is the actuator work
against friction and the kinetic energy alone.

The search and its verification
-------------------------------
Seeds: the model's own stroke, structured strokes (time-asymmetric triangles, square
strokes, their smooth versions), and ``--starts`` random strokes; each is simulated in
doubles over periods until its velocities repeat (the periodic orbit of the prescribed
shape), then Nelder-Mead from the best seeds within a deterministic evaluation budget
(``--evaluations``, a count of simulated strokes; never the clock). The best stroke is
made rational and re-simulated on the exact route (Fractions), period after period from
rest until it repeats; its admissibility (periodic to ``1e-9``, every ``E_k <= L_k``, the
limits) is checked there, and a value that disagrees with the search's by more than
``AGREE_REL`` refuses the gait.

The bounds: the energy floor ``sum_i f_fw_i / (2 T)``
(:func:`~wormsym.optimize.chain_search.energy_floor_chain`) holds for every cost (its
proof needs only the work balance, and the impulses' work is the kinetic energy they
change: :mod:`wormsym.simulate.strokes`). Under ``positive`` or ``absolute`` costs a
corner's impulse loses work growing like ``E^2`` against a distance like ``E``: on
``points`` strokes the floor is then the infimum, approached by vanishing strokes (which
the admissible set ``E_k <= L_k`` contains). The speed problem is unbounded without a
rate limit (``n`` triangle teeth of excursion ``E`` move two-anchor ``n E`` per period), so
it needs ``limits.rate``; under it :func:`speed_bound_strokes` is proved.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from scipy.optimize import minimize

from wormsym.model.crawler import Actuator, Block, Crawler
from wormsym.model.params import (
    COSTS,
    OBJECTIVES,
    Cost,
    NoGaitFoundError,
    Number,
    Objective,
    ParameterError,
)
from wormsym.model.stroke import Stroke
from wormsym.optimize.chain_search import EVALUATIONS, CrawlerSettings
from wormsym.optimize.necessary import not_applicable
from wormsym.optimize.verdict import Rated, Shown, Verdict, verdict
from wormsym.simulate.crawler import CrawlerRun, simulate_model
from wormsym.simulate.strokes import StrokeResult, simulate_strokes

__all__ = [
    "STROKE_EVALUATIONS",
    "AGREE_REL",
    "StrokeLimits",
    "StrokeShape",
    "StrokeGait",
    "StrokeOptimum",
    "stroke_excursion",
    "rate_extreme",
    "measure",
    "end_velocities",
    "seed_strokes",
    "speed_bound_strokes",
    "strokes_as_model",
    "verify_strokes",
    "float_orbit",
    "optimize_strokes",
    "solve_strokes",
]

#: the default budget of the stroke search: the most strokes simulated (each over the
#: periods its orbit needs to repeat); a count, the same answer on every machine
STROKE_EVALUATIONS = 6_000
#: the float search's value and the exact route's may differ by this much (relative)
#: before the gait is refused
AGREE_REL = 1e-6
#: the float orbit repeats when ``max |v(T) - v(0)| <= ORBIT_REL * (1 + max |v|)``
ORBIT_REL = 1e-12
#: periods simulated at most to reach the orbit (float search and exact re-simulation)
ORBIT_PERIODS = 30
#: periods of the exact re-simulation at most (from the search's periodic momentum)
EXACT_PERIODS = 3
#: a stroke piece lasts at least this fraction of the period
MIN_PIECE = 1e-3
#: the search keeps its limits this much (relative) inside the asked ones, so that the
#: rational stroke meets them exactly
MARGIN = 1e-12
#: an impulse smaller than this is round-off of a continuous rate (the float route), not
#: an unbounded force
IMPULSE_FLOOR = 1e-12
#: a float scoring an inadmissible stroke (plus how far it misses)
PENALTY = 1e3


@dataclass(frozen=True)
class StrokeLimits:
    """The limits of the admissible strokes, one value per actuator.

    Attributes
    ----------
    L : tuple of float
        ``E_k <= L_k``.
    rate : tuple of float or None
        ``|d_k'| <= r_u,k`` (None: no rate limit).
    f_u : tuple of float or None
        ``|f_k| <= f_u,k`` on the actuator force (None: no force limit).
    """

    L: tuple[float, ...]
    rate: tuple[float, ...] | None = None
    f_u: tuple[float, ...] | None = None


@dataclass(frozen=True)
class StrokeShape:
    """How one flat parameter vector describes the ``N - 1`` strokes.

    Per actuator, ``2 K`` numbers: ``K`` log-durations (the durations are ``T`` times
    their softmax, each at least ``MIN_PIECE T``) and ``K`` shape numbers: for ``points``,
    ``y_j`` with ``d_j = base_k + L_k sin^2 y_j``; for ``rates``, the rates at the ``K``
    breakpoints in units of ``L_k / T`` (the last is then set for zero mean, and the whole
    scaled to the excursion ``L_k sin^2 a``, ``a`` one more number per actuator).
    """

    form: str
    pieces: int
    period: float
    base: tuple[float, ...]
    L: tuple[float, ...]

    @property
    def per_actuator(self) -> int:
        """Numbers per actuator."""
        return 2 * self.pieces + (1 if self.form == "rates" else 0)

    def durations(self, z: np.ndarray) -> np.ndarray:
        """The ``K`` durations of one actuator's log-durations ``z`` (sum ``T``)."""
        e = np.exp(z - np.max(z))
        w = e / np.sum(e)
        w = MIN_PIECE + (1 - self.pieces * MIN_PIECE) * w
        return self.period * w

    def strokes(self, p: np.ndarray) -> list[Stroke]:
        """The float strokes of parameters ``p``."""
        K, n = self.pieces, self.per_actuator
        out = []
        for k in range(len(self.L)):
            q = p[k * n : (k + 1) * n]
            h = self.durations(q[:K])
            ts = np.concatenate([[0.0], np.cumsum(h)])
            ts[-1] = self.period
            if self.form == "points":
                d = self.base[k] + self.L[k] * np.sin(q[K : 2 * K]) ** 2
                vals = [*map(float, d), float(d[0])]
                out.append(_float_points(list(map(float, ts)), vals))
            else:
                r = _zero_mean(list(map(float, q[K : 2 * K])), list(map(float, h)))
                s = _float_rates(list(map(float, ts)), r, 0.0)
                E, lo = stroke_excursion(s)
                amp = self.L[k] * math.sin(float(q[2 * K])) ** 2
                c = amp / E if E > 0 else 0.0
                out.append(_float_rates(list(map(float, ts)), [x * c for x in r],
                                        self.base[k] - c * lo))  # fmt: skip
        return out


def _zero_mean(r: list, h: list) -> list:
    """The ``K`` rates with the last changed for a zero mean (exact on Fractions).

    The periodic piecewise-linear rate through ``r_0, ..., r_{K-1}, r_0`` then has zero
    integral over the durations ``h``.
    """
    K = len(h)
    if K == 1:
        return [r[0] * 0]
    area = sum((r[j] + r[(j + 1) % K]) * h[j] / 2 for j in range(K))
    # r_{K-1} enters pieces K - 2 and K - 1, each with weight h / 2
    w = (h[K - 2] + h[K - 1]) / 2
    out = list(r)
    out[K - 1] = r[K - 1] - area / w
    return out


def _float_points(ts: list[float], ds: list[float]) -> Stroke:
    rates = tuple((ds[j + 1] - ds[j]) / (ts[j + 1] - ts[j]) for j in range(len(ts) - 1))
    return Stroke(tuple(ts), tuple(ds), rates, (0.0,) * len(rates), "points")


def _float_rates(ts: list[float], r: list[float], d0: float) -> Stroke:
    K = len(ts) - 1
    rs = [*r, r[0]]
    ds, qs = [d0], []
    for j in range(K):
        h = ts[j + 1] - ts[j]
        qs.append((rs[j + 1] - rs[j]) / h)
        ds.append(ds[-1] + (rs[j] + rs[j + 1]) * h / 2)
    ds[-1] = d0
    return Stroke(tuple(ts), tuple(ds), tuple(rs[:-1]), tuple(qs), "rates")


def stroke_excursion(s: Stroke) -> tuple[Number, Number]:
    """``(max d - min d, min d)`` of one period of a stroke (exact on Fractions).

    The candidates are the breakpoints and, on a quadratic piece, the zero of its rate.
    """
    vals = list(s.values)
    for j in range(len(s.rates)):
        r, q = s.rates[j], s.curvatures[j]
        h = s.times[j + 1] - s.times[j]
        if q != 0:
            u = -r / q
            if 0 < u < h:
                vals.append(s.values[j] + r * u + q * u * u / 2)
    return max(vals) - min(vals), min(vals)


def rate_extreme(s: Stroke) -> Number:
    """``max |d'|`` over a period (the rate is linear on each piece)."""
    out = 0 * s.times[0]
    for j in range(len(s.rates)):
        h = s.times[j + 1] - s.times[j]
        out = max(out, abs(s.rates[j]), abs(s.rates[j] + s.curvatures[j] * h))
    return out


def _x0(strokes: Sequence[Stroke]) -> list:
    x = [0 * strokes[0].start]
    for s in strokes:
        x.append(x[-1] + s.start)
    return x


def end_velocities(
    blocks: Sequence[Block], strokes: Sequence[Stroke], momentum: Number
) -> list[Number]:
    """The velocities just before ``t = 0`` of a periodic orbit of momentum ``momentum``.

    They are the period's end, ``w + c_i(T^-)`` with ``c_i = sum_{k < i} d_k'`` at the
    strokes' last instant, so that the rate jump at ``t = 0`` (and its impulses' work) is
    the orbit's own; ``w = (momentum - sum_i m_i c_i) / M``. Exact on Fractions.
    """
    c = [0 * momentum]
    for s in strokes:
        h = s.times[-1] - s.times[-2]
        c.append(c[-1] + s.rates[-1] + s.curvatures[-1] * h)
    M = sum(b.mass for b in blocks)
    w = (momentum - sum(b.mass * ci for b, ci in zip(blocks, c, strict=True))) / M
    return [w + ci for ci in c]


def float_orbit(blocks: Sequence[Block], strokes: Sequence[Stroke]) -> StrokeResult | None:
    """The strokes' periodic orbit in doubles, found on the momentum at ``t = 0``.

    The strokes fix every velocity up to the common ``w``, and a rate jump keeps the
    momentum ``p``: one period is a map ``p(0) -> p(T)``. From rest, a period, then
    secant steps on ``p(T) - p(0) = 0`` (a fixed-point step where the secant does not
    shrink it); at most ``ORBIT_PERIODS`` periods.

    Returns the period whose ``|p(T) - p(0)| <= ORBIT_REL M (1 + max |v|)``, or None.
    """
    T = float(strokes[0].period)
    x0 = _x0(strokes)
    M = float(sum(float(b.mass) for b in blocks))

    def period(p):
        v0 = [float(v) for v in end_velocities(blocks, strokes, float(p))]
        r = simulate_strokes(blocks, strokes, x0, v0, (0.0, T), exact=False)
        v1 = r.final_state[1]
        return r, sum(float(b.mass) * v for b, v in zip(blocks, v1, strict=True)) - p, v1

    p_old, (r, g_old, v1) = 0.0, period(0.0)
    p = p_old + g_old
    for _ in range(ORBIT_PERIODS - 1):
        r, g, v1 = period(p)
        if abs(g) <= ORBIT_REL * M * (1 + max(map(abs, v1))):
            return r
        step = g  # the fixed-point step
        if g != g_old:
            sec = -g * (p - p_old) / (g - g_old)
            if abs(sec) < 10 * abs(g) + 10 * abs(p - p_old):
                step = sec
        p_old, g_old, p = p, g, p + step
    return None


_WORK = {"net": "actuator_work", "positive": "actuator_work_positive",
         "absolute": "actuator_work_absolute"}  # fmt: skip


def measure(r: StrokeResult, cost: Cost = "net") -> tuple[float, float]:
    """``(V, cost per distance)`` of one period.

    The cost is ``sum W / (2 T X)`` of the asked work; inf if ``X <= 0``.
    """
    T = r.t_end - r.t_start
    X = r.com_distance
    P = sum(getattr(r, _WORK[cost])) / (2 * T * X) if X > 0 else math.inf
    return X / T, P


def _violation(r: StrokeResult, strokes: Sequence[Stroke], limits: StrokeLimits, shrink: float):
    """How far (relative, ``>= 0``) a period misses the rate and force limits."""
    worst = 0.0
    for k, s in enumerate(strokes):
        if limits.rate is not None:
            worst = max(worst, float(rate_extreme(s)) / (limits.rate[k] * shrink) - 1)
        if limits.f_u is not None:
            lo, hi = r.force_extrema(k)
            worst = max(worst, float(max(-lo, hi)) / (limits.f_u[k] * shrink) - 1)
            if any(abs(float(imp.impulse[k])) > IMPULSE_FLOOR for imp in r.impulses):
                worst = max(worst, 1.0)
    return max(worst, 0.0)


@dataclass(frozen=True)
class StrokeGait:
    """A stroke gait measured in doubles by the search.

    Attributes
    ----------
    params : numpy.ndarray
        The parameters (:class:`StrokeShape`).
    strokes : list of Stroke
        The float strokes.
    V, P_cost : float
        Speed and the cost per distance of the asked cost.
    momentum : float
        The orbit's momentum at ``t = 0`` (before the rate jump there).
    score : float
        What the search minimised (``-V`` or ``P_cost``; a penalty where inadmissible).
    """

    params: np.ndarray
    strokes: list
    V: float
    P_cost: float
    momentum: float
    score: float


class _StrokesSpentError(Exception):
    pass


class _Search:
    """The float objective of the stroke search, counting its simulations."""

    def __init__(self, model, shape, problem, cost, limits, budget):
        self.model, self.shape, self.problem, self.cost = model, shape, problem, cost
        self.limits, self.budget, self.used = limits, budget, 0
        self.best: StrokeGait | None = None

    def gait(self, p: np.ndarray) -> StrokeGait:
        if self.budget is not None and self.used >= self.budget:
            raise _StrokesSpentError
        self.used += 1
        p = np.asarray(p, dtype=float)
        try:
            sts = self.shape.strokes(p)
            r = float_orbit(self.model.blocks, sts)
        except (ArithmeticError, ValueError, ParameterError):
            r = None
        if r is None:
            return StrokeGait(p, [], -math.inf, math.inf, 0.0, PENALTY * 10)
        V, P = measure(r, self.cost)
        miss = _violation(r, sts, self.limits, 1 - MARGIN)
        if self.problem == "speed":
            score = -V
        else:
            score = P if V > 0 else PENALTY * (1 - V)
        if miss > 0:
            score = PENALTY * (1 + miss)
        v_start = r.initial_state[1]
        mom = sum(float(b.mass) * v for b, v in zip(self.model.blocks, v_start, strict=True))
        g = StrokeGait(p, sts, float(V), float(P), mom, float(score))
        if miss == 0 and V > 0 and _better(g, self.best):
            self.best = g
        return g

    def __call__(self, p: np.ndarray) -> float:
        return self.gait(p).score


#: scores within this (relative) tie; the faster gait wins a tie (the energy problem's
#: floor is met by every gait without backward sliding, of any amplitude)
TIE = 1e-12


def _better(g: StrokeGait, best: StrokeGait | None) -> bool:
    if best is None:
        return True
    tol = TIE * max(abs(best.score), 1e-300)
    return g.score < best.score - tol or (abs(g.score - best.score) <= tol and g.V > best.V)


def speed_bound_strokes(masses: Sequence[Number], rates: Sequence[Number]) -> Number:
    """``V <= max_i sum_j (m_j / M) sum_{k between i and j} r_u,k`` under ``|d_k'| <= r_u,k``.

    Parameters
    ----------
    masses : sequence of number
        The blocks' masses, rear to front (at least one block has friction).
    rates : sequence of number
        Per actuator the rate limit ``r_u,k``.

    Returns
    -------
    number
        The bound (exact on Fractions); for two blocks of equal mass ``r_u / 2``.

    Notes
    -----
    Proof. Let ``p = sum_i m_i x_i' = M V_c`` be the momentum (``V_c`` the centre of
    mass's velocity) and ``c_i = sum_{k < i} d_k'``, so ``x_i' = w + c_i`` and ``V_c = w +
    cbar``, ``cbar = sum_j m_j c_j / M``.

    1. ``p`` is continuous: a rate jump keeps it (the actuator impulses are internal,
       friction gives none), and between jumps ``p' = sum_i R_i`` is bounded.
    2. With ``B`` the claimed bound, ``cbar - c_i = sum_j (m_j / M) (c_j - c_i) <= B``
       for every ``i`` and ``t`` (``|c_j - c_i| <= sum_{k between} |d_k'|``). So where
       ``V_c > B`` every ``x_i' = V_c - (cbar - c_i) > 0``: every block slides forward and
       ``p' = -sum_i f_fw_i < 0``.
    3. On a periodic orbit ``V_c > B`` cannot hold throughout the period (``p`` would
       fall). If ``V_c(t*) > B``, let ``s`` be the last time before ``t*`` with ``V_c(s)
       <= B`` (periodic extension); on ``(s, t*]`` ``p`` falls, so ``p(t*) < p(s) <= M B``:
       a contradiction. Hence ``V_c <= B`` throughout, and ``V = (1 / T) int V_c dt <= B``.

    Neither the excursion nor the period enters. For two blocks the ``n``-tooth triangle
    stroke of rate ``r_u`` meets it on the two-anchor crawler (chapter 11).
    """
    n = len(masses)
    M = sum(masses)
    best = 0 * M
    for i in range(n):
        tot = 0 * M
        for j in range(n):
            lo, hi = min(i, j), max(i, j)
            tot += masses[j] * sum(rates[lo:hi], 0 * M) / M
        best = max(best, tot)
    return best


def _say(progress: bool, msg: str) -> None:
    if progress:
        print(f"wormsym optimize --model (strokes): {msg}", file=sys.stderr, flush=True)


def _refine(ts: list, ys: list, K: int) -> tuple[list, list]:
    """Split the longest pieces at their midpoints until there are ``K``.

    ``ys`` is linear on each piece: the values of ``d`` or of its rate.
    """
    ts, ys = list(map(float, ts)), list(map(float, ys))
    while len(ts) - 1 < K:
        j = max(range(len(ts) - 1), key=lambda i: ts[i + 1] - ts[i])
        ts.insert(j + 1, (ts[j] + ts[j + 1]) / 2)
        ys.insert(j + 1, (ys[j] + ys[j + 1]) / 2)
    return ts, ys


def _inverse(shape: StrokeShape, per: list[tuple[list, list]]) -> np.ndarray:
    """Parameters of strokes given per actuator as ``(times, ys)`` with ``K`` pieces.

    ``ys``: the values of ``d`` (``points``, ``K + 1``) or its rate (``rates``).
    """
    out = []
    for k, (ts, ys) in enumerate(per):
        h = np.maximum(np.diff(ts) / shape.period - MIN_PIECE, 1e-9)
        out += list(np.log(h))
        if shape.form == "points":
            lo = min(ys)
            out += [math.asin(math.sqrt(min(max((y - lo) / shape.L[k], 0.0), 1.0)))
                    for y in ys[:-1]]  # fmt: skip
        else:
            scale = shape.L[k] / shape.period
            out += [y / scale for y in ys[:-1]]
            s = _float_rates(list(ts), list(ys[:-1]), 0.0)
            E, _ = stroke_excursion(s)
            out.append(math.asin(math.sqrt(min(E / shape.L[k], 1.0))))
    return np.asarray(out, dtype=float)


def seed_strokes(
    model: Crawler, shape: StrokeShape, rate: Sequence[float] | None = None
) -> list[tuple[str, np.ndarray]]:
    """The structured seeds: the model's own strokes, then time-asymmetric and square ones.

    Each is ``(name, parameters)``; every actuator gets the same shape (the model's own
    seed keeps each actuator's stroke).
    """
    K, T = shape.pieces, shape.period
    n = len(shape.L)
    seeds = []
    own = []
    for s in model.strokes:
        ys = s.values if shape.form == "points" else (*s.rates, s.rates[0])
        own.append(_refine(s.times, ys, K))
    seeds.append(("the model's own stroke", _inverse(shape, own)))
    for a in (0.1, 0.25, 0.5, 0.75, 0.9):
        if shape.form == "points":  # up over a T, down over (1 - a) T
            per = [_refine([0, a * T, T], [0.0, shape.L[k], 0.0], K) for k in range(n)]
        else:  # rate +: a T, rate -: (1 - a) T (zero mean: the search's rate fix)
            per = [_refine([0, a * T / 2, a * T, (1 + a) * T / 2, T],
                           [0.0, 1.0 / a, 0.0, -1.0 / (1 - a), 0.0], K)
                   for _ in range(n)]  # fmt: skip
        seeds.append((f"asymmetric stroke (extension {a:g} T)", _inverse(shape, per)))
    if rate is not None:  # triangle teeth at the rate limit: n = K / 2 of them, E <= L
        nt = max(K // 2, 1)
        per = []
        for k in range(n):
            E = min(shape.L[k], rate[k] * (1 - 2 * MARGIN) * T / (2 * nt))
            ts = [T * j / (2 * nt) for j in range(2 * nt + 1)]
            per.append(_refine(ts, [E * (j % 2) for j in range(2 * nt + 1)], K))
        if shape.form == "points":
            seeds.append((f"{nt} triangle teeth at the rate limit", _inverse(shape, per)))
    if K >= 4:
        for a in (0.05, 0.2):  # square: fast extension, hold, fast contraction, hold
            if shape.form == "points":
                per = [_refine([0, a * T, T / 2, (0.5 + a) * T, T],
                               [0.0, shape.L[k], shape.L[k], 0.0, 0.0], K)
                       for k in range(n)]  # fmt: skip
            else:
                per = [_refine([0, a * T / 2, a * T, T / 2, (0.5 + a / 2) * T, (0.5 + a) * T, T],
                               [0.0, 1 / a, 0.0, 0.0, -1 / a, 0.0, 0.0], K)
                       for _ in range(n)]  # fmt: skip
            if all(len(ts) - 1 == K for ts, _ in per):
                seeds.append((f"square stroke (ramps {a:g} T)", _inverse(shape, per)))
    return seeds


def _shape(model: Crawler, limits: StrokeLimits, pieces: int | None) -> StrokeShape:
    forms = {s.form for s in model.strokes}
    form = "rates" if forms == {"rates"} else "points"
    own = max(len(s.rates) for s in model.strokes)
    K = max(own, 4) if pieces is None else int(pieces)
    base = []
    for s in model.strokes:
        _, lo = stroke_excursion(s)
        base.append(float(lo))
    return StrokeShape(form, K, float(model.period), tuple(base), tuple(limits.L))


def optimize_strokes(
    model: Crawler,
    problem: Objective,
    limits: StrokeLimits,
    settings: CrawlerSettings | None = None,
    progress: bool = True,
    *,
    cost: Cost = "net",
) -> tuple[StrokeGait | None, int, int]:
    """Search the strokes of a length-actuator model for the best gait (in doubles).

    Parameters
    ----------
    model : wormsym.model.crawler.Crawler
        Blocks, period and the strokes' form and least distance.
    problem : {"speed", "energy"}
        Maximise ``V`` or minimise the cost per distance.
    limits : StrokeLimits
        Excursions and the optional rate and force limits.
    settings : wormsym.optimize.chain_search.CrawlerSettings, optional
        ``segments``: pieces per stroke (default: the model's own, at least 4, when
        ``segments`` is its default 4); ``starts``: random seeds and the local searches
        beyond the best structured seed; ``seed``; ``evaluations``: the budget (its
        default becomes :data:`STROKE_EVALUATIONS`).
    progress : bool
        One line per start on stderr.
    cost : {"net", "positive", "absolute"}
        The energy problem's cost.

    Returns
    -------
    (StrokeGait or None, int, int)
        The best admissible gait (None: none found), the strokes simulated and the starts.
    """
    settings = CrawlerSettings() if settings is None else settings
    pieces = None if settings.segments == 4 else settings.segments
    shape = _shape(model, limits, pieces)
    budget = settings.evaluations
    if budget == EVALUATIONS:
        budget = STROKE_EVALUATIONS
    search = _Search(model, shape, problem, cost, limits, budget)
    rng = np.random.default_rng(settings.seed)
    starts = seed_strokes(model, shape, limits.rate)
    n = shape.per_actuator * len(shape.L)
    for i in range(settings.starts):
        starts.append((f"random stroke {i + 1}", rng.uniform(-1.5, 1.5, n)))
    t0 = time.perf_counter()
    scored = []
    try:
        for name, p in starts:
            g = search.gait(p)
            scored.append((g.score, len(scored), name, p))
            said = "outside the limits" if g.score >= PENALTY else f"score {g.score:.6g}"
            _say(progress, f"{problem} seed {name}: V = {g.V:.6g}, {said}")
        scored.sort(key=lambda t: (t[0], t[1]))
        local = scored[: 1 + settings.starts] if settings.starts else scored[:1]
        left = None if budget is None else budget - search.used
        share = None if left is None else max(left // (len(local) + 1), 1)
        x_best = None
        for i, (_, _, name, p) in enumerate(local):
            x_best = _nelder_mead(search, p, share)
            b = search.best
            shown = "none admissible" if b is None else f"best V = {b.V:.6g}, cost {b.P_cost:.6g}"
            _say(progress, f"{problem} local search {i + 1}/{len(local)} from {name}: {shown}, "
                 f"{search.used} strokes, {time.perf_counter() - t0:.1f} s")  # fmt: skip
        if search.best is not None:  # a last local search from the best
            x_best = search.best.params
            _nelder_mead(search, x_best, None if budget is None else budget - search.used)
    except _StrokesSpentError:
        _say(progress, f"{problem}: the evaluation budget ({budget} strokes) ran out")
    return search.best, search.used, len(starts)


def _nelder_mead(search: _Search, p: np.ndarray, maxfev: int | None) -> np.ndarray:
    if maxfev is not None and maxfev < 2 * len(p) + 2:
        return p
    step = np.full(len(p), 0.3)
    simplex = np.vstack([p] + [p + np.eye(len(p))[i] * step[i] for i in range(len(p))])
    opts = {"xatol": 1e-10, "fatol": 1e-14, "initial_simplex": simplex,
            "maxfev": maxfev if maxfev is not None else 200 * len(p), "maxiter": 10**9}  # fmt: skip
    try:
        res = minimize(search, p, method="Nelder-Mead", options=opts)
    except _StrokesSpentError:
        raise
    return np.asarray(res.x)


def _rational(shape: StrokeShape, s: Stroke, L: float, base: float) -> Stroke:
    """The float stroke ``s`` as rationals, its excursion ``<= L`` and period ``T`` exact."""
    T = Fraction(s.period)
    ts = [Fraction(t) for t in s.times[:-1]] + [T]
    Lf, bf = Fraction(L), Fraction(base)
    if s.form == "points":
        ds = [min(max(Fraction(d), bf), bf + Lf) for d in s.values[:-1]]
        return Stroke.from_points(list(zip(ts, [*ds, ds[0]], strict=True)))
    h = [b - a for a, b in zip(ts, ts[1:], strict=False)]
    r = _zero_mean([Fraction(x) for x in s.rates], h)
    st = Stroke.from_rates(Fraction(s.start), list(zip(ts, [*r, r[0]], strict=True)))
    E, lo = stroke_excursion(st)
    if E > Lf:
        r = [x * Lf / E for x in r]
        st = Stroke.from_rates(Fraction(s.start), list(zip(ts, [*r, r[0]], strict=True)))
        E, lo = stroke_excursion(st)
    if lo < bf:  # shift to keep the least distance
        st = Stroke.from_rates(st.start + bf - lo, list(zip(ts, [*r, r[0]], strict=True)))
    return st


def strokes_as_model(
    model: Crawler, strokes: Sequence[Stroke], momentum: Fraction = Fraction(0)
) -> Crawler:
    """The model ``model`` with its strokes replaced.

    Positions from the strokes' ``d(0)``; every initial velocity ``momentum / M`` (the
    rate jump at ``t = 0`` imposes the strokes' rates and keeps the momentum).
    """
    acts = tuple(Actuator((), "length", s) for s in strokes)
    return Crawler(
        name=f"{model.name} (optimised stroke)",
        period=Fraction(model.period),
        blocks=tuple(model.blocks),
        actuators=acts,
        x0=tuple(_x0(strokes)),
        v0=tuple(end_velocities(model.blocks, strokes, Fraction(momentum))),
        description=f"the stroke found for {model.name}",
    )


@dataclass(frozen=True)
class StrokeOptimum(Rated):
    """The answer of :func:`solve_strokes`: the strokes found, measured exactly.

    A :class:`~wormsym.optimize.verdict.GaitAnswer`.

    Attributes
    ----------
    model, gait_model : Crawler
        The model asked about, and the same blocks under the strokes found (rational).
    run : wormsym.simulate.crawler.CrawlerRun
        ``gait_model`` on the rational route from rest until periodic; ``run.result`` is
        the reported (periodic) period.
    problem : str
        ``"energy"`` or ``"speed"``.
    limits : StrokeLimits
    verdict : Verdict
        ``V`` or the cost per distance of the reported period beside the floor (energy)
        or no bound (speed).
    bound_reason : str or None
    pieces, starts, evaluations : int
        Pieces per stroke, starts, strokes simulated by the search.
    seconds : float
        Wall time (reported only).
    cost : str
        ``"net"``, ``"positive"`` or ``"absolute"``.
    """

    model: Crawler
    gait_model: Crawler
    run: CrawlerRun
    problem: Objective
    limits: StrokeLimits
    verdict: Verdict
    bound_reason: str | None
    pieces: int
    starts: int
    evaluations: int
    seconds: float
    cost: Cost = "net"

    def shown(self, periods: int) -> list[Shown]:
        """The strokes found, as their exact run (``periods`` fixed by the search)."""
        head = f"{self.problem} stroke found for {self.model.name!r} ({self.status})"
        return [
            Shown(head, f"optimize --model {self.model.name}", self.run, float(self.model.period))
        ]

    def as_json(self) -> dict:
        """The keys of ``wormsym optimize --model FILE --json`` for a length-actuator model."""
        r = self.run.result
        n = r.n
        T = r.t_end - r.t_start
        X = r.com_distance
        (_, v0), (_, v1) = r.initial_state, r.final_state
        acts = []
        for k, s in enumerate(self.gait_model.strokes):
            lo, hi = r.force_extrema(k)
            E, _ = stroke_excursion(s)
            a = {
                "actuator": k,
                "blocks": [k, k + 1],
                "L": self.limits.L[k],
                "E": float(E),
                "form": s.form,
                "points": [[float(t), float(d)] for t, d in zip(s.times, s.values, strict=True)],
                "rates": [
                    [float(t), float(x)]
                    for t, x in zip(s.times, (*s.rates, s.rates[0]), strict=True)
                ],  # fmt: skip
                "rate_max": float(rate_extreme(s)),
                "force_min": float(lo),
                "force_max": float(hi),
                "impulses": sum(1 for imp in r.impulses if abs(imp.impulse[k]) > IMPULSE_FLOOR),
                "W": float(r.actuator_work[k] / 2),
                "W_positive": float(r.actuator_work_positive[k] / 2),
                "W_absolute": float(r.actuator_work_absolute[k] / 2),
            }
            acts.append(a)
        lim = self.limits
        return {
            "model": self.model.name,
            "N": n,
            "problem": self.problem,
            "excursion": "at-most",
            "cost": self.cost,
            **self.verdict_keys(),
            "T": float(T),
            "stroke_pieces": self.pieces,
            "rate_limit": None if lim.rate is None else list(lim.rate),
            "force_limit": None if lim.f_u is None else list(lim.f_u),
            "actuators": acts,
            "X": float(X),
            "V": float(X / T),
            "P_u": float(sum(r.actuator_work) / (2 * T * X)),
            "P_positive": float(sum(r.actuator_work_positive) / (2 * T * X)),
            "P_absolute": float(sum(r.actuator_work_absolute) / (2 * T * X)),
            "period_error": float(max(abs(b - a) for a, b in zip(v0, v1, strict=True))),
            "periods_to_orbit": self.run.periods,
            "exact": True,
            "starts": self.starts,
            "evaluations": self.evaluations,
            "method": (
                f"Nelder-Mead over {self.pieces}-piece {self.gait_model.strokes[0].form} strokes "
                f"from {self.starts} seeds ({self.evaluations} strokes simulated in doubles); "
                f"re-simulated exactly (rational arithmetic) from the orbit's momentum, "
                f"{self.run.periods} period(s)"
            ),
            "necessary_conditions": not_applicable(
                "the first-order check covers the two-block worm's forces, not strokes"
            ).as_json(),
            "seconds": self.seconds,
        }


def _check_limits(model: Crawler, limits: StrokeLimits, problem: Objective) -> None:
    if problem == "speed" and limits.rate is None:
        raise ParameterError(
            "the speed problem over strokes needs --rate-max X: without a rate limit V is "
            "unbounded (n triangle teeth of excursion L give V = n L / T on two-anchor)"
        )
    if limits.f_u is not None and any(s.form == "points" for s in model.strokes):
        raise ParameterError(
            f"--f-u needs strokes of the rates form: {model.name!r} has piecewise-linear "
            "strokes, whose corners are impulses (no finite force limit holds); give "
            "--rate-max X instead, or a model with d0 and rates"
        )


def solve_strokes(
    model: Crawler,
    problem: Objective,
    limits: StrokeLimits,
    settings: CrawlerSettings | None = None,
    progress: bool = False,
    *,
    cost: Cost = "net",
) -> StrokeOptimum:
    """``wormsym optimize --model`` on a length-actuator model: search, verify exactly.

    Parameters
    ----------
    model : wormsym.model.crawler.Crawler
        A model whose actuators are all length actuators (``model.prescribed``).
    problem : {"energy", "speed"}
        Least cost per distance, or greatest ``V``.
    limits : StrokeLimits
        ``E_k <= L_k``, and optionally ``|d_k'| <= r_u,k`` and ``|f_k| <= f_u,k``
        (the latter for ``rates`` strokes only).
    settings : wormsym.optimize.chain_search.CrawlerSettings, optional
        As :func:`optimize_strokes`.
    progress : bool
        Lines on stderr.
    cost : {"net", "positive", "absolute"}
        The energy problem's cost.

    Returns
    -------
    StrokeOptimum

    Raises
    ------
    ParameterError
        Bad limits, no admissible stroke found, or the stroke found fails its exact
        verification (not periodic to 1e-9, an excursion or a limit exceeded, or a value
        that disagrees with the search's by more than ``AGREE_REL``).
    """
    if problem not in OBJECTIVES:
        raise ParameterError(f"problem must be 'energy' or 'speed', got {problem!r}")
    if cost not in COSTS:
        raise ParameterError(f"cost must be one of {COSTS}, got {cost!r}")
    if problem == "speed" and cost != "net":
        raise ParameterError(
            f"--cost {cost} needs --problem energy (the speed problem maximises V)"
        )
    if not model.prescribed:
        raise ParameterError(f"model {model.name!r} has force actuators (not strokes)")
    _check_limits(model, limits, problem)
    t0 = time.perf_counter()
    g, used, starts = optimize_strokes(model, problem, limits, settings, progress, cost=cost)
    if g is None:
        raise NoGaitFoundError(
            f"no admissible stroke found for {model.name!r} that moves forward within "
            f"{used} simulated strokes: try more --starts, --segments or --evaluations, or a "
            "larger --L (or limit)"
        )
    shape = _shape(model, limits, None)
    sts = [_rational(shape, s, limits.L[k], shape.base[k]) for k, s in enumerate(g.strokes)]
    gm = strokes_as_model(model, sts, Fraction(g.momentum))
    return verify_strokes(model, gm, problem, limits, g, (used, starts, t0), cost=cost)


def verify_strokes(
    model: Crawler,
    gm: Crawler,
    problem: Objective,
    limits: StrokeLimits,
    g: StrokeGait,
    tally: tuple[int, int, float],
    *,
    cost: Cost = "net",
) -> StrokeOptimum:
    """Re-simulate the rational strokes ``gm`` exactly; check them; the verdict.

    ``g`` is the float search's measurement of the same strokes (its value must agree);
    ``tally`` the search's ``(strokes simulated, starts, perf_counter at its start)``.

    Raises
    ------
    NoGaitFoundError
        Not periodic to 1e-9 within ``ORBIT_PERIODS`` periods, an excursion or a limit
        exceeded, no forward motion, or a disagreement with the search's value.
    """
    run = simulate_model(gm, route="rational", max_periods=EXACT_PERIODS)
    r = run.result
    (_, va), (_, vb) = r.initial_state, r.final_state
    err = max(abs(b - a) for a, b in zip(va, vb, strict=True))
    why = []
    if not float(err) <= 1e-9 * (1 + max(abs(float(v)) for v in vb)):
        why.append(f"not periodic (period error {float(err):.2g})")
    for k, s in enumerate(gm.strokes):
        E, _ = stroke_excursion(s)
        if E > Fraction(limits.L[k]):
            why.append(f"E_{k} = {float(E):.12g} > L = {limits.L[k]:g}")
    miss = _violation(r, gm.strokes, limits, 1.0)
    if miss > 0:
        why.append(f"a rate or force limit exceeded by {miss:.2g} (relative)")
    V, P = measure(r, cost)
    if not V > 0:
        why.append("does not move forward")
    found, exact = (g.V, V) if problem == "speed" else (g.P_cost, P)
    if not why and not abs(float(exact) - found) <= AGREE_REL * max(abs(float(exact)), 1e-300):
        why.append(
            f"the exact route's value {float(exact):.12g} disagrees with the search's {found:.12g}"
        )
    if why:
        raise NoGaitFoundError(
            f"the stroke found for {model.name!r} fails its exact verification ({'; '.join(why)}):"
            " try another --seed or more --starts"
        )
    T = Fraction(model.period)
    if problem == "energy":
        floor = sum((Fraction(b.f_fw) for b in model.blocks), Fraction(0)) / (2 * T)
        v, reason = verdict(problem, P, floor, rtol=1e-12), None
    elif any(b.f_fw > 0 for b in model.blocks):
        assert limits.rate is not None
        bound = speed_bound_strokes(
            [Fraction(b.mass) for b in model.blocks], [Fraction(x) for x in limits.rate]
        )
        v, reason = verdict(problem, V, bound), None
    else:
        v = verdict(problem, V, None)
        reason = "no upper bound on V: no block has forward friction"
    used, starts, t0 = tally
    return StrokeOptimum(
        model, gm, run, problem, limits, v, reason, len(gm.strokes[0].rates), starts, used,
        time.perf_counter() - t0, cost,
    )  # fmt: skip
