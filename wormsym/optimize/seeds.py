"""Structured starts for the N-block search: strokes the two-block analysis found.

``optimize --model`` is a local method (SLSQP from a few starts,
:mod:`wormsym.optimize.chain_search`); from a travelling wave or random forces it misses
gaits that exist. On a two-block crawler this module builds starts of a known kind, each
already periodic and with ``E = L``:

* **time-asymmetric strokes** (:func:`asymmetric_strokes`), which move a crawler even with
  isotropic friction: a slow swing at the static threshold of one block (that block holds,
  the other is driven), a coast to rest (``f = 0``), then a quick swing back at ``f_u`` (both
  blocks slide, the lighter or less gripping one further), a coast to rest and a rest. Each
  swing's duration is fitted (bisection on the exact float simulation) so that it moves
  ``d`` by exactly ``L``;
* **relay gaits** (:func:`relay_strokes`) where the crawler is the paper's worm (two unit
  masses of one friction): the closed-form relay strokes of :mod:`wormsym.optimize.relay`
  of ``E = L``, the gaits the energy problem proves optimal and the speed search starts from.

Each start is ``(durations, u, v0)`` in the layout of
:func:`~wormsym.optimize.chain_search.optimize_crawler` (``u`` the forces as fractions of
their bounds, one row per actuator), with ``K`` common segments: a stroke of four segments
is repeated ``m`` times where ``4 m <= K`` and its longest segments are split to fill ``K``.
"""

from __future__ import annotations

import numpy as np

from wormsym.model.crawler import Block, Crawler
from wormsym.model.force import PiecewiseConstant
from wormsym.model.params import Constants, ParameterError
from wormsym.optimize.problem import Problem
from wormsym.simulate.chain import simulate_chain

__all__ = ["Start", "asymmetric_strokes", "relay_strokes", "structured_starts"]

#: a start of the N-block search: durations (K), forces as fractions of f_u (N - 1, K), v0 (N)
Start = tuple[np.ndarray, np.ndarray, np.ndarray]


def _swing(blocks: list[Block], F: float, a: float, span: float) -> tuple[float, float, float]:
    """From rest, ``f = F`` for ``a`` then ``f = 0``: ``(|change of d|, rest time, X)``.

    The rest time is when both blocks are at rest for good (``inf`` if not within ``span``).
    """
    force = PiecewiseConstant((0.0, a, span), (F, 0.0), periodic=False)
    r = simulate_chain(blocks, [force], [0.0, 0.0], [0.0, 0.0], (0.0, span), exact=False)
    stop = 0.0
    for tr in r.tracks:
        moving = [t1 for t1, s in zip(tr.t1, tr.state, strict=True) if s != 0]
        if moving:
            stop = max(stop, moving[-1])
    (x0, x1), (w0, w1) = r.final_state
    if w0 != 0 or w1 != 0:
        return abs(x1 - x0), float("inf"), 0.0
    return abs(x1 - x0), stop, (x0 + x1) / 2


def _fit(blocks: list[Block], F: float, L: float, T: float) -> tuple[float, float, float] | None:
    """The duration ``a`` of ``f = F`` from rest whose swing moves ``d`` by ``L``, its rest time, X.

    Bisection (60 halvings) on ``a`` in ``(0, T)``; None where no ``a`` reaches ``L`` or the
    blocks are not at rest within ``T``.
    """
    lo, hi = 0.0, T
    e_hi, _, _ = _swing(blocks, F, hi, 4 * T)
    if not e_hi >= L:
        return None
    for _ in range(60):
        mid = (lo + hi) / 2
        e, _, _ = _swing(blocks, F, mid, 4 * T)
        if e < L:
            lo = mid
        else:
            hi = mid
    e, stop, X = _swing(blocks, F, hi, 4 * T)
    if not (stop < T and abs(e - L) <= 1e-9 * L):
        return None
    return hi, stop, X


def _fill(durs: list[float], vals: list[float], K: int) -> tuple[list[float], list[float]]:
    """Split the longest segments in two (same force) until there are ``K``."""
    durs, vals = list(durs), list(vals)
    while len(durs) < K:
        j = int(np.argmax(durs))
        durs[j : j + 1] = [durs[j] / 2, durs[j] / 2]
        vals[j : j + 1] = [vals[j], vals[j]]
    return durs, vals


def _tiled(stroke: list[tuple[float, float]], T: float, fu: float, K: int) -> list[Start]:
    """``stroke`` (segments of a period ``T``) and its ``m``-fold repetitions, as starts."""
    out = []
    total = sum(d for d, _ in stroke)
    for m in range(1, K // len(stroke) + 1):
        if total > T / m:
            break
        segs = [(d, f) for d, f in stroke]
        segs[-1] = (segs[-1][0] + T / m - total, segs[-1][1])  # the rest to the end
        durs, vals = [d for d, _ in segs] * m, [f for _, f in segs] * m
        durs, vals = _fill(durs, vals, K)
        out.append((np.array(durs), np.array([vals]) / fu, np.zeros(2)))
    return out


def asymmetric_strokes(model: Crawler, f_u: float, L: float, K: int) -> list[Start]:
    """The time-asymmetric strokes of a two-block crawler with ``E = L`` that move forward.

    Four kinds: the slow swing extends or contracts, holding the rear or the front block at
    its static threshold (``f`` equal to that threshold, capped at ``f_u``); the quick swing
    back is at ``f_u``. Each is kept if both swings reach ``L`` and end at rest within the
    period, and the stroke moves the centre of mass forward. Fastest first.

    Parameters
    ----------
    model : Crawler
        Two blocks (any masses and friction) and the period.
    f_u, L : float
        The force bound and the excursion.
    K : int
        The segments per period of the search (at least 4, else no start).

    Returns
    -------
    list of Start
    """
    if model.n != 2 or K < 4:
        return []
    T = float(model.period)
    blocks = [Block(float(b.mass), float(b.f_fw), float(b.f_bw)) for b in model.blocks]
    rear, front = blocks
    # (slow force, quick force): extension holding the rear (its f_bw) or the front (f_fw);
    # contraction holding the rear (its f_fw) or the front (its f_bw)
    kinds = [
        (min(rear.f_bw, f_u), -f_u),
        (min(front.f_fw, f_u), -f_u),
        (-min(rear.f_fw, f_u), f_u),
        (-min(front.f_bw, f_u), f_u),
    ]
    found = []
    for slow, quick in kinds:
        first, second = _fit(blocks, slow, L, T), _fit(blocks, quick, L, T)
        if first is None or second is None:
            continue
        (a, stop_a, xa), (c, stop_c, xc) = first, second
        if not xa + xc > 0 or stop_a + stop_c >= T:
            continue
        stroke = [(a, slow), (stop_a - a, 0.0), (c, quick), (stop_c - c, 0.0)]
        found.append((xa + xc, _tiled(stroke, T, f_u, K)))
    found.sort(key=lambda s: -s[0])
    return [s for _, starts in found for s in starts]


def relay_strokes(model: Crawler, f_u: float, L: float, K: int) -> list[Start]:
    """The relay gaits of ``E = L`` (:mod:`wormsym.optimize.relay`) of the paper's worm.

    Only where the crawler is that worm: two unit masses of one friction, ``f_u >= f_bw``.

    Parameters
    ----------
    model : Crawler
        The crawler.
    f_u, L : float
        The force bound and the excursion.
    K : int
        The segments per period of the search (at least 4, else no start).

    Returns
    -------
    list of Start
        With their periodic start velocities; full relay force first.
    """
    from wormsym.optimize.core import relay_on_curve

    b = model.blocks
    if model.n != 2 or K < 4 or any(x.mass != 1 for x in b) or b[0] != b[1]:
        return []
    try:
        prob = Problem(
            "speed", "equal", Constants(float(model.period), float(b[0].f_bw),
                                        float(b[0].f_fw), f_u, L),
        )  # fmt: skip
    except ParameterError:
        return []
    out = []
    for F in (f_u, (f_u + float(b[0].f_fw)) / 2):
        rg = relay_on_curve(prob, L, F)
        if rg is None:
            continue
        durs, vals = _fill([d for d, _ in rg.segments], [f for _, f in rg.segments], K)
        out.append((np.array(durs), np.array([vals]) / f_u, np.array(rg.state0, dtype=float)))
    return out


def structured_starts(model: Crawler, f_u, L, K: int) -> list[Start]:
    """Every structured start of ``model`` (two blocks: relay and asymmetric strokes).

    Parameters
    ----------
    model : Crawler
        The crawler.
    f_u, L : sequence of float
        Per actuator, the force bound and the excursion (one actuator here).
    K : int
        The segments per period.

    Returns
    -------
    list of Start
    """
    if model.n != 2:
        return []
    fu, Lk = float(f_u[0]), float(L[0])
    return relay_strokes(model, fu, Lk, K) + asymmetric_strokes(model, fu, Lk, K)
