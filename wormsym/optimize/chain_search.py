"""The speed and energy searches on an N-block crawler, and their exactly verified answer.

The crawler's blocks (masses, friction) and period come from a model
(:mod:`wormsym.model.crawler`); the ``N - 1`` actuators get ``K`` common segments of free
durations and free forces ``|f_k| <= f_u,k`` (one bound per actuator), and the ``N``
initial velocities are free. Constraints, evaluated by the float chain simulator
(:func:`wormsym.simulate.chain.simulate_chain`): periodic velocities, every
``d_k = x_{k+1} - x_k`` periodic, every actuator's excursion ``E_k = L_k``. SLSQP from a
few starts (a travelling wave and random forces), :func:`optimize_crawler`.

:func:`solve_crawler` is ``wormsym optimize --model``: it re-simulates the best gait found
in exact rational arithmetic (the float durations, forces and velocities taken as the
rationals they are), measures it there, and compares it with a proved bound: the energy
floor :func:`energy_floor_chain` (any crawler), and the N-block speed bound
:func:`wormsym.optimize.bounds.speed_bound_chain` (with, for a two-block crawler of unit
masses and common friction, the paper-kind speed bound that also uses the excursion).
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from fractions import Fraction

import numpy as np

from wormsym.model.crawler import Actuator, Crawler
from wormsym.model.force import PiecewiseConstant
from wormsym.model.params import (
    COSTS,
    OBJECTIVES,
    Constants,
    Cost,
    NoGaitFoundError,
    Number,
    Objective,
    ParameterError,
)
from wormsym.optimize import bounds, seeds
from wormsym.optimize.necessary import not_applicable
from wormsym.optimize.problem import Problem
from wormsym.optimize.slsqp import (
    Budget,
    Layout,
    LocalProblem,
    PolishOptions,
    SlsqpOptions,
    multi_start,
    polish,
)
from wormsym.optimize.verdict import Rated, Shown, Verdict, verdict
from wormsym.simulate.chain import ChainResult, simulate_chain
from wormsym.simulate.closed import simulate_chain_closed_form
from wormsym.simulate.common import SimulationError
from wormsym.simulate.crawler import CrawlerRun, simulate_model

__all__ = [
    "SETTING_RANGES",
    "LINKED_EVALUATIONS",
    "cross_check",
    "linked",
    "search_budget",
    "start_positions",
    "ChainGait",
    "CrawlerOptimum",
    "CrawlerSettings",
    "energy_floor_chain",
    "optimize_crawler",
    "solve_crawler",
]

#: the default budget of a search: the most float simulations its starts run together (a
#: count, not the clock: the same answer on every machine)
EVALUATIONS = 200_000
#: the default budget of a search on a linked crawler (springs, dampers, a frictionless
#: block: :func:`linked`), whose closed-form simulation costs some 100 times more per period
LINKED_EVALUATIONS = 4_000
#: the N-block search's settings: name -> (default, least, greatest, whether an integer)
SETTING_RANGES: dict[str, tuple[Number, float, float, bool]] = {
    "segments": (4, 2, 40, True),
    "starts": (3, 0, 100, True),
    "seed": (0, 0, 2**32 - 1, True),
    "evaluations": (EVALUATIONS, 1, 10**9, True),
}


@dataclass(frozen=True)
class CrawlerSettings:
    """The N-block search's settings, each checked against :data:`SETTING_RANGES`.

    ``segments``: common force segments per period (``K``); ``starts``: random starts
    besides the travelling wave; ``seed``: their seed; ``evaluations``: the most float
    simulations of the search, a count (not seconds: the same answer on every machine;
    None: every start runs to its iteration limit).
    """

    segments: Number = 4
    starts: Number = 3
    seed: Number = 0
    evaluations: Number | None = EVALUATIONS

    def __post_init__(self) -> None:
        for name, (_default, lo, hi, integer) in SETTING_RANGES.items():
            x = getattr(self, name)
            if x is None and name == "evaluations":
                continue
            if integer and int(x) != x:
                raise ParameterError(f"--{name} must be an integer, got {x}")
            if not lo <= x <= hi:
                raise ParameterError(f"--{name} must be in [{lo:g}, {hi:g}], got {x}")
            object.__setattr__(self, name, int(x) if integer else float(x))


#: admissible: periodic velocities and excursions, ``E_k = L_k``, to this relative tolerance
ADMISSIBLE_REL = 1e-9


def energy_floor_chain(model: Crawler) -> float:
    """``sum_i f_fw_i / (2 T)``: no periodic gait of the crawler has a smaller ``P_u``.

    Parameters
    ----------
    model : wormsym.model.crawler.Crawler
        Its blocks' forward friction and its period ``T``.

    Returns
    -------
    float
        The floor, ``sum_i f_fw_i / (2 T)``; for two blocks of one friction, the paper's
        ``f_fw / T``.

    Notes
    -----
    ``P_u = sum_k A_k / (2 T X)``, the two-block normalisation (``W = A / 2``,
    ``P_u = W / (T X)``), with ``A_k = int_0^T f_k d_k' dt`` actuator ``k``'s signed work
    and ``X > 0`` the distance the centre of mass travels in a period.

    Proof. Take any gait with periodic velocities, ``v_i(T) = v_i(0)``, and periodic
    excursions, ``d_k(T) = d_k(0)``.

    1. Every block travels the same distance: ``x_i(T) - x_i(0) = x_0(T) - x_0(0) +
       sum_{k < i} (d_k(T) - d_k(0)) = X``.
    2. Actuator ``k`` pushes block ``k + 1`` with ``+f_k`` and block ``k`` with ``-f_k``,
       so ``sum_k f_k d_k' = sum_i v_i (f_{i-1} - f_i) = sum_i v_i (m_i v_i' - phi_i)``
       (``f_{-1} = f_{N-1} = 0``; ``phi_i`` the friction force on block ``i``).
       Integrated over the period, ``sum_k A_k = Delta K - sum_i int v_i phi_i dt``, and
       the kinetic energy change ``Delta K`` is 0 (periodic velocities).
    3. Coulomb friction: ``phi_i = -f_fw_i`` while ``v_i > 0``, ``+f_bw_i`` while
       ``v_i < 0``; a block at rest does no work. So ``-int v_i phi_i dt = f_fw_i a_i +
       f_bw_i b_i`` with ``a_i, b_i >= 0`` the distances block ``i`` slides forward and
       backward, and ``a_i - b_i = X`` (step 1).
    4. Hence ``sum_k A_k = X sum_i f_fw_i + sum_i (f_fw_i + f_bw_i) b_i >= X sum_i f_fw_i``,
       and dividing by ``2 T X > 0``: ``P_u >= sum_i f_fw_i / (2 T)``, with equality iff
       no block slides backward (every ``b_i = 0``).

    The masses, the force bounds, the excursion condition and the number of segments play
    no part: the floor holds for every periodic gait that moves forward. With springs and
    dampers (``[[link]]``) step 2 gains ``- sum int v_i s_i dt`` for the links' forces
    ``s_i``: over a period that is ``Delta U`` (``= 0``, every ``d`` returns) plus the
    dampers' dissipation (``>= 0``), so the floor holds there too; a frictionless block
    adds nothing to it.
    """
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
    P_cost : float
        The cost per distance the search minimised (``P_u`` for the net cost; the positive
        or absolute work instead of the signed one otherwise); nan where not measured.
    """

    durations: list[float]
    forces: list[list[float]]
    v0: list[float]
    V: float
    P_u: float
    excursions: list[float]
    period_error: float
    d_drift: float
    P_cost: float = float("nan")


#: the key of ``_run``'s mapping that holds the work a cost charges (half of it, as ``W``)
_WORK = {"net": "W", "positive": "W_positive", "absolute": "W_absolute"}


def linked(model: Crawler) -> bool:
    """Whether the crawler has springs or dampers or a frictionless block.

    Its gaits are then searched on the closed-form route in doubles (from the model's
    initial positions: a spring's force depends on them) and re-simulated on that route and
    on the ``solve_ivp`` route, not in rationals (the event times are transcendental).
    """
    return bool(model.links) or any(b.frictionless for b in model.blocks)


def search_budget(model: Crawler, settings: CrawlerSettings) -> int | None:
    """The search's budget: ``settings.evaluations``, or less for a linked or long crawler.

    The default (``EVALUATIONS``) becomes :data:`LINKED_EVALUATIONS` on a linked crawler
    and ``EVALUATIONS (2 / N)^3`` on one of ``N > 2`` blocks: a simulation's events, the
    unknowns of a finite-difference gradient and the polish's equations each grow about
    like ``N``, and the cube keeps a full search of the built-in crawlers within a minute
    (``wave-5``: 12800 simulations, its speed answer bit-identical to 200000's,
    ``bench/bench_optimize.py --models``). Any other ``--evaluations`` is taken as given.
    """
    if settings.evaluations != EVALUATIONS:
        return settings.evaluations
    if linked(model):
        return LINKED_EVALUATIONS
    return EVALUATIONS if model.n <= 2 else round(EVALUATIONS * (2 / model.n) ** 3)


def start_positions(model: Crawler) -> list[Fraction]:
    """Where the search starts the blocks: the model's ``x0`` if linked, else ``x_i = i``."""
    if linked(model):
        return [Fraction(x) for x in model.x0]
    return [Fraction(i) for i in range(model.n)]


def _run(model: Crawler, durs, F, v0) -> dict:
    blocks = model.blocks
    br = tuple(np.concatenate([[0.0], np.cumsum(durs)]))
    forces = [PiecewiseConstant(br, tuple(float(x) for x in row), periodic=True) for row in F]
    x0 = [float(x) for x in start_positions(model)]
    vs = [float(x) for x in v0]
    if linked(model):
        r = simulate_chain_closed_form(blocks, forces, model.links, (x0, vs), (0.0, br[-1]))
    else:
        r = simulate_chain(blocks, forces, x0, vs, (0.0, br[-1]), exact=False)
    x1, v1 = r.final_state
    ext = [r.excursion_extrema(k) for k in range(len(blocks) - 1)]
    return {
        "dv": [b - a for a, b in zip(v0, v1, strict=True)],
        "dd": [(x1[k + 1] - x1[k]) - (x0[k + 1] - x0[k]) for k in range(len(blocks) - 1)],
        "E": [e["d_max"] - e["d_min"] for e in ext],
        "X": float(r.com_distance),
        "W": float(sum(r.actuator_work)) / 2,
        "W_positive": float(sum(r.actuator_work_positive)) / 2,
        "W_absolute": float(sum(r.actuator_work_absolute)) / 2,
        "T": br[-1],
    }


def _per_actuator(name: str, value, count: int) -> np.ndarray:
    """One positive finite float per actuator: a number for all, or ``count`` of them."""
    vals = np.atleast_1d(np.asarray(value, dtype=float))
    if vals.size == 1:
        vals = np.full(count, float(vals[0]))
    if vals.shape != (count,):
        raise ValueError(f"{name} needs 1 or {count} values (one per actuator), got {vals.size}")
    if not np.all(np.isfinite(vals)) or not np.all(vals > 0):
        raise ValueError(f"{name} must be finite and > 0, got {vals.tolist()}")
    return vals


def _say(progress: bool, msg: str) -> None:
    if progress:
        print(f"wormsym optimize --model: {msg}", file=sys.stderr, flush=True)


def optimize_crawler(
    model: Crawler,
    problem: Objective,
    f_u: float | Sequence[float],
    L: float | Sequence[float],
    settings: CrawlerSettings = CrawlerSettings(),
    budget: Budget | None = None,
    progress: bool = True,
    *,
    cost: Cost = "net",
) -> ChainGait | None:
    """Search an N-block crawler's best periodic gait with every excursion ``E_k = L_k``.

    Parameters
    ----------
    model : wormsym.model.crawler.Crawler
        Blocks and period (its own actuator schedules are ignored).
    problem : {"speed", "energy"}
        Maximise ``V`` or minimise ``P_u``.
    f_u : float or sequence of float
        Actuator bound ``|f_k| <= f_u,k``: one for every actuator, or one per actuator.
    L : float or sequence of float
        Excursion of every actuator, or one per actuator.
    settings : CrawlerSettings
        ``segments``: the segments per period ``K`` (shared breaks); ``starts``: random
        starts besides the travelling wave; ``seed``: their seed.
    budget : Budget, optional
        The most float simulations of the search (default ``settings.evaluations``); it
        counts what the search spends (``budget.used``, ``budget.spent``). The speed
        search gives a third of it to the energy search it starts from.
    progress : bool
        Print one line per start to stderr: its value where it is admissible, else
        ``infeasible`` and why.
    cost : {"net", "positive", "absolute"}
        The energy problem's cost: the signed, positive or absolute actuator work per
        distance (:data:`~wormsym.model.params.Cost`).

    Returns
    -------
    ChainGait or None
        The best admissible gait found (periodic to 1e-9, excursions ``L_k`` to 1e-9
        relative), measured in floats; None if no start gave one.
    """
    blocks = model.blocks
    N, T = len(blocks), float(model.period)
    nv = N - 1
    fu = _per_actuator("f_u", f_u, nv)
    Ls = _per_actuator("L", L, nv)
    K, n_random = settings.segments, settings.starts
    budget = Budget(search_budget(model, settings)) if budget is None else budget
    rng = np.random.default_rng(settings.seed)
    starts: list = []
    eg = None
    if problem == "speed":  # start from the energy search's admissible gait
        inner = Budget(None if budget.limit is None else budget.limit // 3)
        eg = optimize_crawler(model, "energy", fu, Ls, settings, inner, progress)
        budget.used += inner.used
        if eg is not None:
            starts.append(
                (np.asarray(eg.durations), np.asarray(eg.forces) / fu[:, None], np.asarray(eg.v0))
            )
    # the forces are searched as fractions u of their bounds: f_k = f_u,k u_k, |u_k| <= 1
    wave = np.zeros((nv, K))
    for k in range(nv):  # actuator k extends, then contracts, a quarter period later
        wave[k, (k) % K] = 0.8
        wave[k, (k + K // 2) % K] = -0.8
    starts.append((None, wave, None))
    for _ in range(n_random):
        starts.append((None, rng.uniform(-1.0, 1.0, (nv, K)), None))
    # structured starts (wormsym.optimize.seeds): relay and time-asymmetric strokes of E = L,
    # after the others (which win a tie), each also a candidate as it is
    seeded = seeds.structured_starts(model, fu, Ls, K)
    starts += seeded
    if seeded:
        _say(progress, f"{problem}: {len(seeded)} structured start(s) (relay, asymmetric strokes)")
    t0 = time.perf_counter()
    best = eg if problem == "speed" else None  # an admissible gait is a speed candidate too

    def run(durs, u, v0):
        return _run(model, durs, u.reshape(nv, K) * fu[:, None], v0)

    # x = [d_1 .. d_K, u[0, :], .., u[N - 2, :], v_1 .. v_N] (fractions row-major (N - 1, K))
    layout = Layout(K, nv * K, N, T, 1.0)
    lp = LocalProblem(
        layout=layout,
        run=run,
        value=(
            (lambda r: -r["X"] / T)
            if problem == "speed"
            else (lambda r: 100 * r[_WORK[cost]] / (T * r["X"]))
        ),
        residuals=lambda r: (
            r["dv"] + r["dd"] + [(e - x) / x for e, x in zip(r["E"], Ls, strict=True)]
        ),
        n_eq=N + 2 * nv,
        polish_residuals=lambda r: (
            r["dv"] + r["dd"] + [e - x for e, x in zip(r["E"], Ls, strict=True)]
        ),
        slsqp=SlsqpOptions(150, ftol=1e-13, eps=1e-8),
        polish=PolishOptions("lm", xtol=1e-15, ftol=1e-15),
    )

    def setup(start):
        durs0, U0, v = start
        if durs0 is None:
            durs0 = np.full(K, T / K)
            v = np.zeros(N)
            for _ in range(30):  # let the velocities settle to the start's periodic orbit
                r = run(durs0, U0, v)
                v = np.asarray(v) + np.asarray(r["dv"])
        return lp, np.concatenate([durs0, U0.ravel(), v])

    done = 0
    for trial in multi_start(starts, setup, budget):
        done = trial.index + 1
        ev, x = trial.ev, trial.x
        # SLSQP meets sum(durations) = T only to its tolerance (about 1e-8): the gait is
        # measured over the period T itself, so scale the durations to it before the polish
        x = x.copy()
        x[:K] *= T / np.sum(x[:K])
        # Newton polish of the 3N - 2 equations in the velocities and 2 forces per actuator
        free = list(range(layout.vel_start, layout.vel_start + N))
        free += [K + k * K + j for k in range(nv) for j in range(2)][: 2 * N - 2]
        y = x.copy()
        y[free] = polish(ev, x, free)
        if layout.forces_within(y):
            x = y
        r = ev(x)
        head = f"{problem} start {trial.index + 1}/{len(starts)}"
        took = f"{time.perf_counter() - t0:.1f} s"
        if r is None:
            _say(progress, f"{head}: infeasible (the simulation failed), {took}")
            continue
        F = (x[K : K + nv * K].reshape(nv, K) * fu[:, None]).tolist()
        g = ChainGait(
            list(x[:K]),
            F,
            list(x[K + nv * K :]),
            r["X"] / T,
            r["W"] / (T * r["X"]) if r["X"] > 0 else float("inf"),
            r["E"],
            max(abs(a) for a in r["dv"]),
            max(abs(a) for a in r["dd"]),
            r[_WORK[cost]] / (T * r["X"]) if r["X"] > 0 else float("inf"),
        )
        why = _inadmissible(g, Ls)
        if why:
            _say(progress, f"{head}: infeasible ({why}), {took}")
            continue
        shown = "" if cost == "net" else f", {cost} cost {g.P_cost:.6g}"
        _say(progress, f"{head}: admissible, V = {g.V:.6g}, P_u = {g.P_u:.6g}{shown}, {took}")
        if best is None or (g.V > best.V if problem == "speed" else g.P_cost < best.P_cost):
            best = g
    if budget.spent:
        seeded = []  # no simulation beyond the budget
    for i, (durs0, U0, v) in enumerate(seeded):  # a structured start is a candidate itself
        r = run(durs0, U0.ravel(), v)
        budget.used += 1
        g = ChainGait(
            list(durs0), (U0 * fu[:, None]).tolist(), list(v), r["X"] / T,
            r["W"] / (T * r["X"]) if r["X"] > 0 else float("inf"), r["E"],
            max(abs(a) for a in r["dv"]), max(abs(a) for a in r["dd"]),
            r[_WORK[cost]] / (T * r["X"]) if r["X"] > 0 else float("inf"),
        )  # fmt: skip
        if not _inadmissible(g, Ls):
            _say(progress, f"{problem}: structured start {i + 1} as it is: V = {g.V:.6g}")
            if best is None or (g.V > best.V if problem == "speed" else g.P_cost < best.P_cost):
                best = g
    if budget.spent:
        _say(
            progress,
            f"{problem}: the evaluation budget ({budget.limit} simulations) ran out after "
            f"{done} of {len(starts)} starts",
        )
    return best


def _inadmissible(g: ChainGait, Ls) -> str:
    """Why ``g`` is not an admissible gait ("" if it is)."""
    why = []
    if not g.V > 0:
        why.append("does not move forward")
    if not g.period_error < ADMISSIBLE_REL * max(1, max(map(abs, g.v0))):
        why.append("velocities not periodic")
    if not g.d_drift < ADMISSIBLE_REL * min(Ls):
        why.append("excursions not periodic")
    if not all(abs(e - x) <= ADMISSIBLE_REL * x for e, x in zip(g.excursions, Ls, strict=True)):
        why.append("E_k != L_k")
    return ", ".join(why)


@dataclass(frozen=True)
class CrawlerOptimum(Rated):
    """The answer of :func:`solve_crawler`: the gait, measured exactly, beside its bound.

    A :class:`~wormsym.optimize.verdict.GaitAnswer`; ``value``, ``bound``, ``gap`` and
    ``status`` read the verdict.

    Attributes
    ----------
    model : wormsym.model.crawler.Crawler
        The crawler asked about.
    gait_model : wormsym.model.crawler.Crawler
        The same blocks driven by the gait found (rational segments, initial velocities).
    run : wormsym.simulate.crawler.CrawlerRun
        ``gait_model`` simulated exactly over ``periods`` periods.
    problem : {"energy", "speed"}
        The objective.
    f_u, L : tuple of float
        Per actuator, the force bound and the excursion asked.
    verdict : Verdict
        ``P_u`` (energy) or ``V`` (speed) of the first exactly simulated period beside a
        proved lower bound on ``P_u`` / upper bound on ``V`` (``bound`` None: none is
        proved; :func:`~wormsym.optimize.verdict.verdict`).
    bound_reason : str or None
        Why ``verdict.bound`` is None, if it is.
    segments : int
        ``K``, the segments per period searched.
    starts : int
        The starts asked for.
    seconds : float
        Wall time (reported only: nothing of the answer depends on it).
    budget_note : str or None
        Why the search stopped short of its starts' iteration limits (its evaluation
        budget spent), else None.
    cost : {"net", "positive", "absolute"}
        The energy problem's cost (``verdict.value`` is that cost per distance).
    confirmed : str or None
        A linked crawler's gait: how its closed-form run was confirmed
        (:func:`cross_check`); None when it was re-simulated exactly.
    """

    model: Crawler
    gait_model: Crawler
    run: CrawlerRun
    problem: Objective
    f_u: tuple[float, ...]
    L: tuple[float, ...]
    verdict: Verdict
    bound_reason: str | None
    segments: int
    starts: int
    seconds: float
    budget_note: str | None = None
    cost: Cost = "net"
    confirmed: str | None = None

    def shown(self, periods: int) -> list[Shown]:
        """The gait found, as its exact re-simulation ``run`` (``run.periods`` periods).

        ``periods`` is the re-simulation's, fixed by :func:`solve_crawler` (its
        ``periods``); the title is the start of the run's own description.
        """
        head = f"{self.problem} gait found for {self.model.name!r} ({self.status})"
        return [
            Shown(head, f"optimize --model {self.model.name}", self.run, float(self.model.period))
        ]

    def as_json(self) -> dict:
        """The keys of ``wormsym optimize --model FILE --json`` (floats)."""
        r = self.run.history[0]
        n = r.n
        T = self.gait_model.period
        ext = [r.excursion_extrema(k) for k in range(n - 1)]
        work = r.actuator_work
        pos, ab = r.actuator_work_positive, r.actuator_work_absolute
        (x0, v0), (x1, v1) = r.initial_state, r.final_state
        acts = []
        for k, a in enumerate(self.gait_model.actuators):
            acts.append(
                {
                    "actuator": k,
                    "blocks": [k, k + 1],
                    "f_u": self.f_u[k],
                    "L": self.L[k],
                    "E": float(ext[k]["d_max"] - ext[k]["d_min"]),
                    "W": float(work[k] / 2),
                    "W_positive": float(pos[k] / 2),
                    "W_absolute": float(ab[k] / 2),
                    "segments": [[float(d), float(f)] for d, f in a.segments],
                }
            )
        X = r.com_distance
        return {
            "model": self.model.name,
            "N": n,
            "problem": self.problem,
            "excursion": "equal",
            "cost": self.cost,
            **self.verdict_keys(),
            "T": float(T),
            "segments_per_period": self.segments,
            "actuators": acts,
            "x0": [float(x) for x in self.gait_model.x0],
            "v0": [float(v) for v in self.gait_model.v0],
            "X": float(X),
            "V": float(X / T),
            "P_u": float(sum(work) / (2 * T * X)),
            "P_positive": float(sum(pos) / (2 * T * X)),
            "P_absolute": float(sum(ab) / (2 * T * X)),
            "period_error": float(max(abs(b - a) for a, b in zip(v0, v1, strict=True))),
            "d_drift": float(
                max(abs((x1[k + 1] - x1[k]) - (x0[k + 1] - x0[k])) for k in range(n - 1))
            ),
            "crossing": list(self.run.crossing),
            "exact": not linked(self.model),
            "starts": self.starts,
            "method": (
                f"SLSQP from {self.starts} starts over {self.segments} common segments per "
                "period, Newton polish (floats); "
                + (
                    f"re-simulated on the closed-form route (doubles), {self.confirmed}, over "
                    if linked(self.model)
                    else "re-simulated exactly (rational arithmetic) over "
                )
                + f"{self.run.periods} periods"
                + ("" if self.budget_note is None else f"; {self.budget_note}")
            ),
            "necessary_conditions": not_applicable(
                "the first-order check covers the two-block worm only, not --model crawlers"
            ).as_json(),
            "seconds": self.seconds,
        }


def gait_as_model(model: Crawler, gait: ChainGait, name: str | None = None) -> Crawler:
    """The crawler ``model`` driven by ``gait``: rational segments and initial velocities.

    Every float is taken as the rational it is; the last duration is ``T`` minus the
    others (exactly), so that the durations sum to the period. Blocks start where the
    search started them (:func:`start_positions`; :func:`spaced` moves unlinked blocks
    apart); the model's springs and dampers are kept.
    """
    T = Fraction(model.period)
    durs = [Fraction(d) for d in gait.durations[:-1]]
    durs.append(T - sum(durs, Fraction(0)))
    if not durs[-1] > 0:
        raise ParameterError("the gait found has a last segment of no duration")
    acts = tuple(
        Actuator(tuple((d, Fraction(f)) for d, f in zip(durs, row, strict=True)))
        for row in gait.forces
    )
    return Crawler(
        name=name or f"{model.name} (optimised)",
        period=T,
        blocks=tuple(model.blocks),
        actuators=acts,
        x0=tuple(start_positions(model)),
        v0=tuple(Fraction(v) for v in gait.v0),
        description=f"the gait found for {model.name}",
        links=tuple(model.links),
    )


def least_spacing(model: Crawler) -> Fraction:
    """The least spacing kept between neighbours: the model's least initial one, else 1."""
    spacings = [Fraction(b) - Fraction(a) for a, b in zip(model.x0, model.x0[1:], strict=False)]
    least = min(spacings)
    return least if least > 0 else Fraction(1)


def spaced(gm: Crawler, period: ChainResult, spacing: Fraction) -> Crawler:
    """``gm`` with its blocks placed so that every ``d_k`` stays ``>= spacing`` over ``period``.

    The blocks are points on a line and their motion does not depend on where they start,
    only on their velocities: shifting the initial positions moves each ``d_k(t)`` by a
    constant. ``period`` is ``gm`` simulated (exactly) over one period; actuator ``k``'s
    least excursion there becomes ``spacing`` (so that no blocks pass through each other).
    """
    x0 = [gm.x0[0]]
    for k in range(gm.n - 1):
        d0 = gm.x0[k + 1] - gm.x0[k]
        d_min = period.excursion_extrema(k)["d_min"]
        x0.append(x0[-1] + d0 - d_min + spacing)
    return replace(gm, x0=tuple(x0))


def _speed_bound(model: Crawler, f_u: Sequence[float], L: float) -> tuple[float | None, str | None]:
    """The proved speed bound of a crawler, or (None, why).

    Every crawler of blocks on friction under force actuators:
    :func:`~wormsym.optimize.bounds.speed_bound_chain` (masses, friction, force bounds,
    period). Two unit-mass blocks of one friction: also the paper-kind bound
    (:meth:`~wormsym.optimize.problem.Problem.bound`, which uses the excursion); the least.
    """
    if model.links:
        return None, (
            "no upper bound on V is proved for a crawler with springs or dampers (the N-block "
            "bound needs each block's force to be the actuators' alone)"
        )
    b = model.blocks
    chain = bounds.speed_bound_chain(
        float(model.period),
        [float(x.mass) for x in b],
        [float(x.f_fw) for x in b],
        [float(x.f_bw) for x in b],
        [float(x) for x in f_u],
    )
    if not math.isfinite(chain):
        return None, "no upper bound on V: no block has friction, so momentum is conserved"
    paper_kind = (
        len(b) == 2
        and all(x.mass == 1 for x in b)
        and b[0].f_fw == b[1].f_fw
        and b[0].f_bw == b[1].f_bw
    )
    if not paper_kind:
        return chain, None
    try:
        c = Constants(float(model.period), float(b[0].f_bw), float(b[0].f_fw), float(f_u[0]), L)
        return min(chain, float(Problem("speed", "equal", c).bound())), None
    except ParameterError:
        return chain, None


#: how far the closed-form and ``solve_ivp`` re-simulations of a linked gait may differ
#: (relative to the largest velocity, the excursion and the distance)
CROSS_CHECK_REL = 1e-7
#: how far a linked gait's closed-form state may lie outside the verified route's
#: enclosures (relative to the largest velocity or the distance)
VERIFIED_REL = 1e-9


def cross_check(gm: Crawler, run: CrawlerRun, periods: int) -> str:
    """Confirm a linked gait's closed-form run by two other routes; say how.

    ``run`` is ``gm`` on the closed-form route (the search's simulator). (1) ``solve_ivp``
    (DOP853, ``rtol = 1e-12``), an independent integrator: the first period's final state
    and distance must agree to ``CROSS_CHECK_REL`` (1e-7). (2) Where python-flint is
    installed, the verified route (interval arithmetic, 15 digits): the first period's final
    state must lie within ``VERIFIED_REL`` (1e-9) of its enclosures, which hold the true
    state, so the reported one is within that of the truth. A disagreement refuses the gait
    (``NoGaitFoundError``); an enclosure the verified route cannot decide (a tangency)
    leaves (1) alone, and the returned text says so.

    Returns
    -------
    str
        How the gait was confirmed (for the JSON's ``method``).

    Raises
    ------
    wormsym.model.params.NoGaitFoundError
        The routes disagree.
    """
    other = simulate_model(gm, periods=periods, route="ivp", rtol=1e-12)
    a, b = run.history[0], other.history[0]
    (xa, va), (xb, vb) = a.final_state, b.final_state
    scale_v = max(1.0, *(abs(float(v)) for v in va))
    scale_x = max(1.0, abs(float(a.com_distance)))
    worst = max(
        max(abs(float(p) - float(q)) for p, q in zip(va, vb, strict=True)) / scale_v,
        max(abs(float(p) - float(q)) for p, q in zip(xa, xb, strict=True)) / scale_x,
        abs(float(a.com_distance) - float(b.com_distance)) / scale_x,
    )
    if not worst <= CROSS_CHECK_REL:
        raise NoGaitFoundError(
            f"the gait found is not confirmed by solve_ivp (the closed-form and ivp routes "
            f"differ by {worst:.2g} relative, more than {CROSS_CHECK_REL:g}): try another --seed"
        )
    how = f"confirmed by solve_ivp to {CROSS_CHECK_REL:g}"
    try:
        ver = simulate_model(gm, periods=1, route="verified", digits=15).history[0]
    except SimulationError as exc:  # undecided enclosures (UndecidedError)
        return f"{how}; the verified route could not decide ({str(exc).splitlines()[0]})"
    except ParameterError:  # python-flint not installed
        return f"{how} (the verified route needs python-flint)"
    balls = ver.balls
    for got, enc, scale in ((xa, balls.x1, scale_x), (va, balls.v1, scale_v)):
        for g, ball in zip(got, enc, strict=True):
            off = abs(float(g) - float(ball.mid())) - float(ball.rad())
            if off > VERIFIED_REL * scale:
                raise NoGaitFoundError(
                    f"the gait found is not confirmed by the verified route (a state lies "
                    f"{off:.2g} outside its enclosure): try another --seed"
                )
    return f"{how} and within {VERIFIED_REL:g} of the verified route's enclosures"


def solve_crawler(
    model: Crawler,
    problem: Objective,
    f_u: float | Sequence[float],
    L: float | Sequence[float],
    settings: CrawlerSettings = CrawlerSettings(),
    periods: int = 3,
    progress: bool = False,
    *,
    cost: Cost = "net",
) -> CrawlerOptimum:
    """``wormsym optimize --model``: search, re-simulate exactly, compare with the bound.

    Parameters
    ----------
    model : wormsym.model.crawler.Crawler
        Blocks and period.
    problem : {"energy", "speed"}
        Minimise ``P_u`` or maximise ``V``.
    f_u, L : float or sequence of float
        Per actuator (or one for all): the force bound and the excursion ``E_k = L_k``.
    settings : CrawlerSettings
        As :func:`optimize_crawler`; its ``evaluations`` are the most float simulations of
        the search (its :class:`~wormsym.optimize.slsqp.Budget`; None: every start runs to
        its iteration limit). A count, never the clock: the same inputs give the same gait
        on every machine; where it runs out, the JSON's ``method`` says so.
    periods : int
        Periods of the exact re-simulation (the value is the first's; the rest show the
        gait repeats).
    progress : bool
        As :func:`optimize_crawler`: one line per start on stderr.
    cost : {"net", "positive", "absolute"}
        The energy problem's cost; the floor ``energy_floor_chain`` bounds all three (the
        positive part of each actuator's power is at least the power, its absolute value
        at least the positive part).

    Returns
    -------
    CrawlerOptimum

    Raises
    ------
    ParameterError
        Bad bounds or excursions, or no admissible gait found (within the budget), or
        the gait found fails the admissibility checks when re-simulated exactly.
    RuntimeError
        An energy below the proved floor (a bug: never returned as a result).
    """
    if problem not in OBJECTIVES:
        raise ParameterError(f"problem must be 'energy' or 'speed', got {problem!r}")
    if cost not in COSTS:
        raise ParameterError(f"cost must be one of {COSTS}, got {cost!r}")
    if model.prescribed:  # strokes, not forces: wormsym.optimize.stroke_search
        raise ParameterError(
            f"model {model.name!r} prescribes lengths (kind = 'length'): its strokes are "
            "searched by wormsym.optimize.stroke_search.solve_strokes, not by the force search"
        )
    if problem == "speed" and cost != "net":
        raise ParameterError(
            f"--cost {cost} needs --problem energy (the speed problem maximises V)"
        )
    t0 = time.perf_counter()
    nv = model.n - 1
    try:
        fu = _per_actuator("f_u", f_u, nv)
        Ls = _per_actuator("L", L, nv)
    except ValueError as exc:
        raise ParameterError(str(exc)) from None
    starts = settings.starts + 1 + (1 if problem == "speed" else 0)
    K = settings.segments
    starts += len(seeds.structured_starts(model, fu, Ls, K)) * (2 if problem == "speed" else 1)
    evaluations = search_budget(model, settings)
    budget = Budget(evaluations)
    g = optimize_crawler(model, problem, fu, Ls, settings, budget, progress, cost=cost)
    note = None
    if budget.spent:
        note = f"the evaluation budget ({evaluations} simulations) ran out before every start ended"
    if g is None:
        raise NoGaitFoundError(
            f"no admissible gait found for {model.name!r} with L = {_list(Ls)} and f_u = "
            f"{_list(fu)} in {budget.used} simulations ({starts} start{'s' if starts > 1 else ''}"
            f", {settings.segments} segments per period): try more --starts, more --segments, more "
            "--evaluations, or another L"
        )
    gm = gait_as_model(model, g)
    if linked(model):  # a spring's force depends on the positions: they stay the search's
        run = simulate_model(gm, periods=periods, route="closed-form")
        confirmed = cross_check(gm, run, periods)
    else:
        confirmed = None
        first = simulate_model(gm, periods=1, route="rational").result
        gm = spaced(gm, first, least_spacing(model))
        run = simulate_model(gm, periods=periods, route="rational")
    r = run.history[0]
    T = gm.period
    (x0, v0), (x1, v1) = r.initial_state, r.final_state
    ext = [r.excursion_extrema(k) for k in range(nv)]
    X = r.com_distance
    exact = ChainGait(
        [float(d) for d, _ in gm.actuators[0].segments],
        [[float(f) for _, f in a.segments] for a in gm.actuators],
        [float(v) for v in gm.v0],
        float(X / T),
        float(sum(r.actuator_work) / (2 * T * X)) if X > 0 else float("inf"),
        [float(e["d_max"] - e["d_min"]) for e in ext],
        float(max(abs(b - a) for a, b in zip(v0, v1, strict=True))),
        float(max(abs((x1[k + 1] - x1[k]) - (x0[k + 1] - x0[k])) for k in range(nv))),
    )
    why = _inadmissible(exact, Ls)
    if why:
        raise NoGaitFoundError(
            f"the best gait found is not admissible when re-simulated exactly ({why}): try "
            "another --seed or more --starts"
        )
    if problem == "energy":  # exact: the value and the floor as rationals
        charged = {
            "net": r.actuator_work,
            "positive": r.actuator_work_positive,
            "absolute": r.actuator_work_absolute,
        }[cost]
        P = sum(charged) / (2 * T * X)
        floor = sum((Fraction(b.f_fw) for b in model.blocks), Fraction(0)) / (2 * T)
        if linked(model):
            P, floor = float(P), float(floor)
        v, reason = verdict(problem, P, floor, rtol=1e-6), None
    else:
        bound, reason = _speed_bound(model, [float(x) for x in fu], float(Ls[0]))
        v = verdict(problem, float(X / T), bound)
    return CrawlerOptimum(
        model,
        gm,
        run,
        problem,
        tuple(float(x) for x in fu),
        tuple(float(x) for x in Ls),
        v,
        reason,
        settings.segments,
        starts,
        time.perf_counter() - t0,
        note,
        cost,
        confirmed,
    )


def _list(vals) -> str:
    return ", ".join(f"{float(v):g}" for v in vals)
