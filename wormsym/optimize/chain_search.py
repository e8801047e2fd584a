"""Stretch: the speed and energy searches on an N-block crawler (no certificate).

The crawler's blocks (masses, friction) and period come from a model
(:mod:`wormsym.model.crawler`); the ``N - 1`` actuators get ``K`` common segments of free
durations and free forces ``|f_k| <= f_u``, and the ``N`` initial velocities are free.
Constraints, evaluated by the exact chain simulator (:func:`wormsym.simulate.chain.simulate_chain`,
floats): periodic velocities, every ``d_k = x_{k+1} - x_k`` periodic, every actuator's
excursion ``E_k = L``. SLSQP from a few starts (a travelling wave and random forces). The
result is a feasible gait, measured. The energy floor generalises with the same proof
(block ``i`` slides forward ``a_i``, backward ``b_i``, ``a_i - b_i = X``):
``P_u = sum_k W_k / (2 T X) >= sum_i f_fw_i / (2 T)`` (:func:`energy_floor_chain`), with
equality iff no block slides backward; the speed bound is proved for two blocks only.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass

import numpy as np

from wormsym.model.force import PiecewiseConstant
from wormsym.optimize.slsqp import (
    Layout,
    LocalProblem,
    PolishOptions,
    SlsqpOptions,
    multi_start,
    polish,
)
from wormsym.simulate.chain import simulate_chain

__all__ = ["ChainGait", "energy_floor_chain", "optimize_crawler"]


def energy_floor_chain(model) -> float:
    """``sum_i f_fw_i / (2 T)``: no periodic gait of the crawler has a smaller ``P_u``."""
    return float(sum(b.f_fw for b in model.blocks)) / (2 * float(model.period))


@dataclass(frozen=True)
class ChainGait:
    """A measured N-block gait.

    Attributes
    ----------
    durations : list
        The ``K`` common segment durations.
    forces : list
        ``forces[k]`` the ``K`` values of actuator ``k``.
    v0 : list
        Initial velocities.
    V, P_u : float
        Speed of the centre of mass and ``sum_k W_k / (2 T X)`` (the two-block ``P_u``).
    excursions : list
        Per actuator ``E_k``.
    period_error, d_drift : float
        ``max |x_i'(T) - x_i'(0)|`` and ``max_k |d_k(T) - d_k(0)|``.
    """

    durations: list
    forces: list
    v0: list
    V: float
    P_u: float
    excursions: list
    period_error: float
    d_drift: float


def _run(blocks, durs, F, v0):
    br = tuple(np.concatenate([[0.0], np.cumsum(durs)]))
    forces = [PiecewiseConstant(br, tuple(float(x) for x in row), periodic=True) for row in F]
    x0 = [float(i) for i in range(len(blocks))]
    r = simulate_chain(blocks, forces, x0, [float(x) for x in v0], (0.0, br[-1]), exact=False)
    x1, v1 = r.final_state
    ext = [r.excursion_extrema(k) for k in range(len(blocks) - 1)]
    return {
        "dv": [b - a for a, b in zip(v0, v1, strict=True)],
        "dd": [(x1[k + 1] - x1[k]) - 1.0 for k in range(len(blocks) - 1)],
        "E": [e["d_max"] - e["d_min"] for e in ext],
        "X": float(r.com_distance),
        "W": float(sum(r.actuator_work)) / 2,
        "T": br[-1],
    }


def optimize_crawler(
    model,
    problem: str,
    f_u: float,
    L: float,
    K: int = 4,
    n_random: int = 3,
    seed: int = 0,
    budget: float = 60.0,
    progress: bool = True,
) -> ChainGait | None:
    """Search an N-block crawler's best periodic gait with every excursion ``E_k = L``.

    Parameters
    ----------
    model : wormsym.model.crawler.Crawler
        Blocks and period (its own actuator schedules are ignored).
    problem : {"speed", "energy"}
        Maximise ``V`` or minimise ``P_u``.
    f_u : float
        Actuator bound.
    L : float
        Excursion of every actuator.
    K : int
        Segments per period (shared breaks).
    n_random : int
        Random starts besides the travelling wave.
    seed : int
        Seed of the random starts.
    budget : float
        Wall-time budget, seconds.
    progress : bool
        Print progress to stderr.

    Returns
    -------
    ChainGait or None
        The best admissible gait found (periodic to 1e-9, excursions ``L`` to 1e-9 relative).
    """
    blocks = model.blocks
    N, T = len(blocks), float(model.period)
    rng = np.random.default_rng(seed)
    starts: list = []
    eg = None
    if problem == "speed":  # start from the energy search's admissible gait
        eg = optimize_crawler(model, "energy", f_u, L, K, n_random, seed, budget / 3, progress)
        if eg is not None:
            starts.append((np.asarray(eg.durations), np.asarray(eg.forces), np.asarray(eg.v0)))
    wave = np.zeros((N - 1, K))
    for k in range(N - 1):  # actuator k extends, then contracts, a quarter period later
        wave[k, (k) % K] = 0.8 * f_u
        wave[k, (k + K // 2) % K] = -0.8 * f_u
    starts.append((None, wave, None))
    for _ in range(n_random):
        starts.append((None, rng.uniform(-f_u, f_u, (N - 1, K)), None))
    t0 = time.perf_counter()
    best = eg if problem == "speed" else None  # an admissible gait is a speed candidate too
    nv = N - 1
    # x = [d_1 .. d_K, F[0, :], .., F[N - 2, :], v_1 .. v_N] (forces row-major (N - 1, K))
    layout = Layout(K, nv * K, N, T, f_u)
    lp = LocalProblem(
        layout=layout,
        run=lambda durs, forces, v0: _run(blocks, durs, forces.reshape(nv, K), v0),
        value=(
            (lambda r: -r["X"] / T)
            if problem == "speed"
            else (lambda r: 100 * r["W"] / (T * r["X"]))
        ),
        residuals=lambda r: r["dv"] + r["dd"] + [(e - L) / L for e in r["E"]],
        n_eq=N + 2 * nv,
        polish_residuals=lambda r: r["dv"] + r["dd"] + [e - L for e in r["E"]],
        slsqp=SlsqpOptions(150, ftol=1e-13, eps=1e-8),
        polish=PolishOptions("lm", xtol=1e-15, ftol=1e-15),
    )

    def setup(start):
        durs0, F0, v = start
        if durs0 is None:
            durs0 = np.full(K, T / K)
            v = np.zeros(N)
            for _ in range(30):  # let the velocities settle to the start's periodic orbit
                r = _run(blocks, durs0, F0, v)
                v = np.asarray(v) + np.asarray(r["dv"])
        return lp, np.concatenate([durs0, F0.ravel(), v])

    for trial in multi_start(starts, setup, t0, budget):
        ev, x = trial.ev, trial.x
        # Newton polish of the 3N - 2 equations in the velocities and 2 forces per actuator
        free = list(range(layout.vel_start, layout.vel_start + N))
        free += [K + k * K + j for k in range(nv) for j in range(2)][: 2 * N - 2]
        y = x.copy()
        y[free] = polish(ev, x, free)
        if layout.forces_within(y):
            x = y
        r = ev(x)
        if r is None:
            continue
        g = ChainGait(
            list(x[:K]),
            x[K : K + nv * K].reshape(nv, K).tolist(),
            list(x[K + nv * K :]),
            r["X"] / T,
            r["W"] / (T * r["X"]) if r["X"] > 0 else float("inf"),
            r["E"],
            max(abs(a) for a in r["dv"]),
            max(abs(a) for a in r["dd"]),
        )
        ok = (
            g.period_error < 1e-9 * max(1, max(map(abs, g.v0)))
            and g.d_drift < 1e-9 * L
            and all(abs(e - L) <= 1e-9 * L for e in g.excursions)
            and g.V > 0
        )
        if progress:
            print(
                f"wormsym optimize (crawler): start {trial.index + 1}/{len(starts)}: "
                f"V = {g.V:.6g}, P_u = {g.P_u:.6g}, admissible = {ok}, "
                f"{time.perf_counter() - t0:.1f} s",
                file=sys.stderr,
                flush=True,
            )
        if ok and (best is None or (g.V > best.V if problem == "speed" else g.P_u < best.P_u)):
            best = g
    return best
