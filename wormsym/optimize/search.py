"""Local improvement of a gait by a general piecewise-constant force (no structure assumed).

The unknowns are the durations and forces of the gait's ``N`` segments and the velocities
at ``t = 0``; the constraints (sum of durations ``T``, velocities periodic, ``d``
periodic, ``E = L`` or ``E <= L``, ``|f| <= f_u``) and the objective are evaluated by the
exact simulator. SLSQP (finite differences) moves the gait; a Newton polish
(``scipy.optimize.root`` on the periodicity and excursion equations in the velocities,
the first segment's force and one duration) restores the constraints to round-off. The
result is a feasible gait (a *restriction*: its value is an achieved value, not a bound).
"""

from __future__ import annotations

import sys
import time

import numpy as np

from wormsym.optimize.problem import Gait, GaitKind, Problem, admissible, measure
from wormsym.optimize.slsqp import (
    Evaluator,
    Layout,
    LocalProblem,
    PolishOptions,
    SlsqpOptions,
    minimize_slsqp,
    multi_start,
    polish,
)
from wormsym.simulate import PiecewiseConstant, periodic_orbit

__all__ = ["improve", "symmetric_search", "default_starts", "lean_period"]


def _lean(prob, durs, vals, w0):
    w1, w2, x1, x2, dmin, dmax, work = lean_period(prob.f_fw, prob.f_bw, durs, vals, *w0)
    return {
        "w": (w1 - w0[0], w2 - w0[1]),
        "drift": x2 - x1,
        "E": dmax - dmin,
        "X": (x1 + x2) / 2,
        "W": work / 2,
    }


def _run(prob, durs, vals, w0):
    return _lean(prob, [float(x) for x in durs], [float(x) for x in vals], w0)


def _objective(prob):
    """The SLSQP objective of a two-block result ``r`` (``r["X"] > 0``).

    ``P_u / floor`` (energy) or ``-V`` (speed).
    """
    T = prob.T

    def value(r):
        return r["W"] / (T * r["X"]) / prob.floor if prob.problem == "energy" else -r["X"] / T

    return value


def _local_problem(prob, layout: Layout, run, drift: bool, maxiter: int, xtol: float):
    """The two-block :class:`~wormsym.optimize.slsqp.LocalProblem` of ``prob``.

    The equalities are the periodic velocities ``r["w"]`` (two), the periodic ``d``
    (``r["drift"]``, if ``drift``: a symmetric force has it by construction) and, for
    ``E = L``, the excursion (scaled by ``L`` for SLSQP); for ``E <= L`` an inequality.
    """
    L = prob.L
    equal = prob.excursion == "equal"

    def equations(r, scale):
        out = [r["w"][0], r["w"][1]] + ([r["drift"]] if drift else [])
        if equal:
            out.append((r["E"] - L) / L if scale else r["E"] - L)
        return out

    return LocalProblem(
        layout=layout,
        run=run,
        value=_objective(prob),
        residuals=lambda r: equations(r, True),
        n_eq=2 + drift + equal,
        polish_residuals=lambda r: equations(r, False),
        slsqp=SlsqpOptions(maxiter),
        polish=PolishOptions("hybr", xtol),
        slack=None if equal else (lambda r: (L - (r or {"E": 2 * L})["E"]) / L),
    )


def improve(gait, prob, progress: bool = False, maxiter: int = 60):
    """A better admissible gait near ``gait``, or None.

    The unknowns are ``x = [d_1 .. d_N, f_1 .. f_N, x1'(0), x2'(0)]`` (the ``N``
    segments' durations and forces, then the velocities); see :mod:`wormsym.optimize.slsqp`.

    Parameters
    ----------
    gait : wormsym.optimize.core.Gait
        The starting gait (admissible).
    prob : wormsym.optimize.core.Problem
        The instance.
    progress : bool
        Print progress to stderr.
    maxiter : int
        SLSQP iterations (the search's budget: no clock).
    """
    t0 = time.perf_counter()
    N = len(gait.segments)
    x0 = np.array([s[0] for s in gait.segments] + [s[1] for s in gait.segments] + list(gait.state0))
    layout = Layout(N, N, 2, prob.T, prob.f_u)
    ev = Evaluator(
        _local_problem(
            prob,
            layout,
            lambda durs, vals, w0: _run(prob, durs, vals, w0),
            drift=True,
            maxiter=maxiter,
            xtol=1e-14,
        )
    )
    x = minimize_slsqp(ev, x0)
    if progress:
        print(
            f"wormsym optimize: local search {time.perf_counter() - t0:.1f} s, "
            f"{len(ev)} simulations",
            file=sys.stderr,
            flush=True,
        )
    source = gait.source if gait.kind is GaitKind.LOCAL else f"local improvement of: {gait.source}"
    return polished_gait(ev, layout, x, prob, source)


def polished_gait(
    ev: Evaluator, layout: Layout, x: np.ndarray, prob: Problem, source: str, strokes: int = 1
) -> Gait | None:
    """The local searches' last step: project ``x``, Newton-polish it, measure the gait.

    The polish frees the velocities, the first force and (``E = L``) the second; the gait
    is returned only if its forces stay within ``f_u``, its durations positive, and it is
    admissible when measured.
    """
    N = layout.n_dur
    x = layout.project(x)
    free = [2 * N, 2 * N + 1, N]
    if prob.excursion == "equal":
        free.append(N + 1)
    x[free] = polish(ev, x, free)
    if np.any(np.abs(x[N : 2 * N]) > prob.f_u) or np.any(x[:N] <= 0):
        return None
    g = Gait(
        [[float(a), float(b)] for a, b in zip(x[:N], x[N : 2 * N], strict=True)],
        (float(x[2 * N]), float(x[2 * N + 1])),
        source,
        kind=GaitKind.LOCAL,
        strokes=strokes,
    )
    g = measure(g, prob)
    return g if admissible(g, prob) else None


def lean_period(f_fw, f_bw, durs, vals, w1, w2):
    """One period of piecewise-constant force, event to event, floats only (for the search).

    The same rules as :func:`wormsym.simulate.simulate` (``route="double"``): a moving
    block feels kinetic friction, a block at rest moves only if its push leaves
    ``[-f_bw, f_fw]``. Returns ``(w1, w2, x1, x2, d_min, d_max, work)`` at the end, with
    ``x1 = x2 = 0`` at the start; ``work`` is the actuator's ``int f (x2' - x1') dt``.
    Tests check it against the exact simulator; every reported gait is re-measured there.
    """
    x1 = x2 = 0.0
    dmin = dmax = 0.0
    work = 0.0
    snap = 64 * 2.220446049250313e-16
    t = 0.0
    for h, f in zip(durs, vals, strict=True):
        b = t + h
        n = 0
        while t < b:
            n += 1
            if n > 64:
                raise RuntimeError("too many events in one segment")
            r = []
            for w, push in ((w1, -f), (w2, f)):
                if w > 0:
                    r.append(1)
                elif w < 0:
                    r.append(-1)
                else:
                    r.append(1 if push > f_fw else (-1 if push < -f_bw else 0))
            a1 = (-f - f_fw) if r[0] > 0 else ((-f + f_bw) if r[0] < 0 else 0.0)
            a2 = (f - f_fw) if r[1] > 0 else ((f + f_bw) if r[1] < 0 else 0.0)
            te, hits = b, []
            for i, (w, a) in enumerate(((w1, a1), (w2, a2))):
                if w != 0 and a != 0 and (a > 0) != (w > 0):
                    tz = t - w / a
                    if tz < te:
                        te, hits = tz, [i]
                    elif tz == te:
                        hits.append(i)
            te = max(te, t)
            if hits and b - te <= snap * max(1.0, abs(b)):
                te = b
            dt = te - t
            dv, da = w2 - w1, a2 - a1
            d0 = x2 - x1
            if da != 0:
                tz = -dv / da
                if 0 < tz < dt:
                    dz = d0 + dv * tz + 0.5 * da * tz * tz
                    dmin, dmax = min(dmin, dz), max(dmax, dz)
            nx1 = x1 + w1 * dt + 0.5 * a1 * dt * dt
            nx2 = x2 + w2 * dt + 0.5 * a2 * dt * dt
            work += f * ((nx2 - x2) - (nx1 - x1))
            x1, x2 = nx1, nx2
            w1, w2 = w1 + a1 * dt, w2 + a2 * dt
            if 0 in hits:
                w1 = 0.0
            if 1 in hits:
                w2 = 0.0
            d1 = x2 - x1
            dmin, dmax = min(dmin, d1), max(dmax, d1)
            t = te
    return w1, w2, x1, x2, dmin, dmax, work


def _sym_force(durs, vals):
    """The force with ``f(t + T/2) = -f(t)`` from half-period durations and values."""
    d = np.asarray(durs, float)
    br = np.concatenate([[0.0], np.cumsum(d), np.sum(d) + np.cumsum(d)])
    return PiecewiseConstant(tuple(br), tuple(vals) + tuple(-v for v in vals), periodic=True)


def _sym_run(prob, durs, vals, w0):
    d = [float(x) for x in durs] * 2
    v = [float(x) for x in vals] + [-float(x) for x in vals]
    return _lean(prob, d, v, w0)


def symmetric_search(prob, starts: list, progress: bool = False, maxiter: int = 80):
    """Multi-start search over forces with ``f(t + T/2) = -f(t)`` (``K`` free half segments).

    Per start the unknowns are ``x = [d_1 .. d_K, f_1 .. f_K, x1'(0), x2'(0)]`` on the
    half period (durations summing to ``T / 2``); see :mod:`wormsym.optimize.slsqp`.

    Parameters
    ----------
    prob : wormsym.optimize.core.Problem
        The instance.
    starts : list
        Initial guesses ``(durations, values, (x1', x2'))`` on the half period.
    progress : bool
        Print progress to stderr.
    maxiter : int
        SLSQP iterations per start (with the starts, the search's budget: no clock).

    Returns
    -------
    list of Gait
        The admissible gaits found (measured), best first is not guaranteed.
    """
    t0 = time.perf_counter()
    T = prob.T

    def setup(start):
        durs0, vals0, w00 = start
        K = len(durs0)
        x0 = np.concatenate([np.asarray(durs0, float) * (T / 2) / np.sum(durs0), vals0, w00])
        return (
            _local_problem(
                prob,
                Layout(K, K, 2, T / 2, prob.f_u),
                lambda durs, vals, w0: _sym_run(prob, durs, vals, w0),
                drift=False,
                maxiter=maxiter,
                xtol=1e-15,
            ),
            x0,
        )

    found = []
    for trial in multi_start(starts, setup):
        n_start, layout = trial.index, trial.ev.problem.layout
        K = layout.n_dur
        x = layout.project(trial.x)
        free = [2 * K, 2 * K + 1] + (
            [K + int(np.argmin(np.abs(x[K : 2 * K])))] if prob.excursion == "equal" else []
        )
        x[free] = polish(trial.ev, x, free)
        if np.all(np.abs(x[K : 2 * K]) <= prob.f_u) and np.all(x[:K] > 0):
            segs = [[float(a), float(b)] for a, b in zip(x[:K], x[K : 2 * K], strict=True)]
            segs = segs + [[a, -b] for a, b in segs]
            g = measure(
                Gait(
                    segs,
                    (float(x[2 * K]), float(x[2 * K + 1])),
                    f"symmetric search (K = {K}, start {n_start})",
                    kind=GaitKind.SYMMETRIC,
                ),
                prob,
            )
            if admissible(g, prob):
                found.append(g)
        if progress:
            v = [(gg.P_u if prob.problem == "energy" else gg.V) for gg in found]
            best = (max(v) if prob.problem == "speed" else min(v)) if v else None
            shown = "no admissible gait yet" if best is None else f"best {best:.10g}"
            print(
                f"wormsym optimize: symmetric search start {n_start + 1}/{len(starts)}, "
                f"{time.perf_counter() - t0:.1f} s, {shown}",
                file=sys.stderr,
                flush=True,
            )
    return found


def default_starts(prob, n_random: int, seed: int = 0, relay_gaits=()):
    """Initial guesses for :func:`symmetric_search`: structured patterns and random forces.

    The patterns are bang-bang half periods ``[f_u, f_bw, -f_u, -f_bw]``-like (what direct
    transcription finds) at a few duration splits, the half periods of relay gaits, and
    ``n_random`` random forces; each gets its periodic orbit (fixed point of the period map)
    as the initial velocities.
    """
    rng = np.random.default_rng(seed)
    fu, fb = prob.f_u, prob.f_bw
    guesses = []
    for rg in relay_gaits:
        guesses.append(
            ([rg.segments[0][0], rg.segments[1][0]], [rg.segments[0][1], rg.segments[1][1]])
        )
    for a in (0.25, 0.35, 0.45):
        guesses.append(([a, 0.15, a, 1 - 2 * a - 0.15 + 0.05], [fu, fb, -fu, -0.1 * fb]))
        guesses.append(([a, 0.1, 0.9 - a], [fu, fb, -fu]))
    for _ in range(n_random):
        K = int(rng.integers(3, 6))
        guesses.append((list(rng.uniform(0.1, 1, K)), list(rng.uniform(-fu, fu, K))))
    out = []
    for durs, vals in guesses:
        durs = np.asarray(durs, float)
        durs = durs / durs.sum() * prob.T / 2
        try:
            orb = periodic_orbit((prob.f_fw, prob.f_bw), _sym_force(durs, vals), tol=1e-10)
            w0 = orb.velocities
        except (RuntimeError, ValueError):
            continue
        out.append((list(durs), list(vals), list(w0)))
    return out
