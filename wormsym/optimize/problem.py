"""The optimisation problem, a candidate gait and its exact measurement.

:class:`Problem` (energy or speed, the excursion variant and the constants),
:class:`Gait` (a piecewise-constant force and initial velocities), :func:`measure`
(one exactly simulated period) and :func:`admissible` (periodic, ``|f| <= f_u``,
the excursion condition). Shared by :mod:`wormsym.optimize.core` and
``wormsym.optimize.search`` (numeric, SymPy-free).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from wormsym.model.params import (
    COSTS,
    EXCURSIONS,
    OBJECTIVES,
    Constants,
    Cost,
    Excursion,
    Objective,
    ParameterError,
)
from wormsym.optimize import bounds, lobe_bound
from wormsym.simulate import PiecewiseConstant, simulate
from wormsym.simulate.result import summary

REL_E = 1e-9


@dataclass(frozen=True)
class Problem:
    """One instance: the problem, its excursion variant and the physical constants.

    Parameters
    ----------
    problem : {"energy", "speed"}
        :data:`~wormsym.model.params.Objective`: minimise ``P_u`` or maximise ``V``.
    excursion : {"equal", "at-most"}
        :data:`~wormsym.model.params.Excursion`: ``E(T) = L`` or ``E(T) <= L``.
    constants : Constants
        ``T, f_bw, f_fw, f_u, L`` (:class:`~wormsym.model.params.Constants`, which checks
        ``T > 0, f_bw > f_fw > 0, f_u >= f_bw, L > 0``: the rules of any gait); held as
        floats, the numbers of the search. Read them as ``prob.T``, ``prob.f_bw``, ...
    cost : {"net", "positive", "absolute"}
        :data:`~wormsym.model.params.Cost`: the work the energy problem charges per
        distance, ``W / (T X)`` with ``W`` half the actuator's net work (the paper's
        ``P_u``, ``eqn_P_U``), half its positive part, or half its absolute value. Only
        the energy problem has a cost other than ``net``.

    Raises
    ------
    ParameterError
        An unknown problem, excursion or cost, a cost other than ``net`` for the speed
        problem, constants beyond a double, or ``E = L`` asked beyond the largest
        excursion any gait reaches (:func:`wormsym.optimize.bounds.excursion_limit`).
    TypeError
        ``constants`` is not a :class:`~wormsym.model.params.Constants`.
    """

    problem: Objective
    excursion: Excursion
    constants: Constants
    cost: Cost = "net"

    def __post_init__(self) -> None:
        if self.problem not in OBJECTIVES:
            raise ParameterError(f"problem must be one of {OBJECTIVES}, got {self.problem!r}")
        if self.cost not in COSTS:
            raise ParameterError(f"cost must be one of {COSTS}, got {self.cost!r}")
        if self.problem == "speed" and self.cost != "net":
            raise ParameterError(
                f"--cost {self.cost} needs --problem energy (the speed problem maximises V)"
            )
        if self.excursion not in EXCURSIONS:
            raise ParameterError(f"excursion must be one of {EXCURSIONS}, got {self.excursion!r}")
        if not isinstance(self.constants, Constants):
            raise TypeError(
                "constants must be a wormsym.model.params.Constants, got "
                f"{type(self.constants).__name__}"
            )
        object.__setattr__(self, "constants", self.constants.as_floats())
        alpha = (self.f_fw + self.f_bw) / 2
        even = bounds.swing_area(self.T / 2, self.f_fw * self.T / 2, self.f_u, alpha)
        if self.excursion == "equal" and self.L > float(even):  # below it the limit is never hit
            Emax = bounds.excursion_limit(self.T, self.f_bw, self.f_fw, self.f_u)
            if self.L > Emax:
                raise ParameterError(
                    f"E(T) = L is infeasible: L = {self.L:.12g} exceeds {Emax:.12g}, the proved "
                    "largest excursion of any periodic gait with |f| <= f_u (at most kappa "
                    "T^2/4; bounds.excursion_limit)"
                )

    @property
    def T(self) -> float:
        """The period ``T`` (of ``constants``)."""
        return self.constants.T  # type: ignore[return-value]

    @property
    def f_bw(self) -> float:
        """The backward friction ``f_bw``."""
        return self.constants.f_bw  # type: ignore[return-value]

    @property
    def f_fw(self) -> float:
        """The forward friction ``f_fw``."""
        return self.constants.f_fw  # type: ignore[return-value]

    @property
    def f_u(self) -> float:
        """The actuator bound ``f_u``."""
        return self.constants.f_u  # type: ignore[return-value]

    @property
    def L(self) -> float:
        """The excursion limit ``L``."""
        return self.constants.L  # type: ignore[return-value]

    def replace(self, **changes: object) -> Problem:
        """A copy with ``problem``, ``excursion``, ``cost`` or constants (``T=``...) changed."""
        kw = {k: changes.pop(k) for k in ("problem", "excursion", "cost") if k in changes}
        c = self.constants.replace(**changes) if changes else self.constants
        return Problem(
            kw.get("problem", self.problem),
            kw.get("excursion", self.excursion),
            c,
            kw.get("cost", self.cost),
        )

    @property
    def floor(self) -> float:
        """``f_fw / T``: a lower bound on the cost per distance of every cost.

        ``eqn_P_U``'s floor bounds the net cost; the positive part of the power is at
        least the power and its absolute value at least its positive part, so the same
        floor bounds the positive and the absolute cost (chapter 10,
        :func:`wormsym.optimize.bounds.energy_floor`).
        """
        return bounds.energy_floor(self.T, self.f_fw)

    def bound(self) -> float:
        """The proved bound: lower on the cost per distance (energy), upper on ``V`` (speed).

        Speed: :func:`~wormsym.optimize.lobe_bound.speed_bound_problem` (the closed-form
        bounds and the per-lobe bound). Energy: the floor ``f_fw/T``, and with ``E = L`` also
        :func:`~wormsym.optimize.bounds.energy_bound_turns` at that speed bound (a gait that
        must stay slow pays for its excursion, and a fast one for its turns; never below
        :func:`~wormsym.optimize.bounds.energy_bound_speed`); both bound every cost.
        """
        if self.problem == "energy":
            if self.excursion != "equal":
                return self.floor
            T, L, fb, ff, fu = self.T, self.L, self.f_bw, self.f_fw, self.f_u
            v_max = lobe_bound.speed_bound_problem(T, L, fb, ff, fu)
            return max(self.floor, bounds.energy_bound_turns(T, L, fb, ff, fu, v_max))
        return lobe_bound.speed_bound_problem(
            self.T, self.L, self.f_bw, self.f_fw, self.f_u, self.excursion
        )


class GaitKind(Enum):
    """How a gait was made: what the searches branch on (never on its ``source`` text)."""

    #: given from elsewhere (a stored search, a test, a caller)
    GIVEN = "given"
    #: a relay gait (:mod:`wormsym.optimize.relay`)
    RELAY = "relay"
    #: the paper's class (the symmetric six-mode gait, :mod:`wormsym.design`)
    PAPER_CLASS = "paper_class"
    #: the search over forces with ``f(t + T/2) = -f(t)``: its first half period repeats,
    #: negated (so it can be refined by splitting the half-period segments)
    SYMMETRIC = "symmetric"
    #: local improvement by a general piecewise-constant force
    LOCAL = "local"
    #: relay-type lobe gaits (:mod:`wormsym.optimize.lobes`)
    LOBE = "lobe"


@dataclass
class Gait:
    """A candidate gait and its exactly simulated performance.

    Attributes
    ----------
    segments : list
        ``[[duration, force], ...]`` over one period from ``t = 0``.
    state0 : tuple
        ``(x1', x2')`` at ``t = 0`` (``x1 = x2 = 0``).
    source : str
        Where it comes from.
    strokes : int
        Strokes (swings of ``d`` out and back) per period: ``m`` for a gait of period
        ``T/m`` tiled ``m`` times (its segments repeat ``m`` times), ``m`` for a lobe gait
        of ``m`` lobe pairs (unequal lobes: its segments need not repeat), else 1.
    kind : GaitKind
        How it was made.
    E, X, V, P_u, period_error, d_drift, max_force : float
        Measured on one exactly simulated period.
    work, work_positive, work_absolute : float
        The actuator's mechanical work over that period (``int f (x2' - x1') dt``), the
        integral of its power's positive part and of its absolute value.
    P_positive, P_absolute : float
        ``(work_positive / 2) / (T X)`` and ``(work_absolute / 2) / (T X)``: the positive
        and the absolute cost per distance, normalised as ``P_u`` (the paper's
        ``W = work / 2``).
    """

    segments: list
    state0: tuple[float, float]
    source: str
    E: float = float("nan")
    X: float = float("nan")
    V: float = float("nan")
    P_u: float = float("nan")
    period_error: float = float("nan")
    d_drift: float = float("nan")
    max_force: float = float("nan")
    modes: list = field(default_factory=list)
    strokes: int = 1
    kind: GaitKind = GaitKind.GIVEN
    work: float = float("nan")
    work_positive: float = float("nan")
    work_absolute: float = float("nan")
    P_positive: float = float("nan")
    P_absolute: float = float("nan")

    def cost(self, cost: Cost) -> float:
        """The cost per distance of ``cost``: ``P_u``, ``P_positive`` or ``P_absolute``."""
        return {"net": self.P_u, "positive": self.P_positive, "absolute": self.P_absolute}[cost]

    def force(self) -> PiecewiseConstant:
        """The periodic force."""
        br = np.concatenate([[0.0], np.cumsum([s[0] for s in self.segments])])
        return PiecewiseConstant(tuple(br), tuple(float(s[1]) for s in self.segments), True)


def measure(gait: Gait, prob: Problem) -> Gait:
    """Simulate one period exactly from ``gait.state0`` and record what it achieves."""
    r = simulate(
        (prob.f_fw, prob.f_bw), gait.force(), (0.0, 0.0, *gait.state0), periods=1, route="double"
    )
    s = summary(r, prob.T)
    y0, y1 = r.pieces[0].y0, r.final_state
    gait.E, gait.X, gait.V = s["E"], s["X"], s["V"]
    TX = prob.T * s["X"]
    gait.P_u = s["W"] / TX if s["X"] > 0 else float("inf")
    gait.work = s["actuator_work"]
    gait.work_positive = s["actuator_work_positive"]
    gait.work_absolute = s["actuator_work_absolute"]
    gait.P_positive = s["actuator_work_positive"] / 2 / TX if s["X"] > 0 else float("inf")
    gait.P_absolute = s["actuator_work_absolute"] / 2 / TX if s["X"] > 0 else float("inf")
    gait.period_error = max(abs(y1[2] - y0[2]), abs(y1[3] - y0[3]))
    gait.d_drift = abs((y1[1] - y1[0]) - (y0[1] - y0[0]))
    gait.max_force = max(abs(v) for _, v in gait.segments)
    gait.modes = s["modes"]
    return gait


def anchored(g: Gait) -> bool:
    """Some block is not sliding forward for a positive time (``g`` measured).

    Necessary for periodic velocities: with both blocks sliding forward all period,
    ``u' = -f_fw`` and ``u`` drops by ``f_fw T`` (a gliding start, not a gait).
    """
    return any(m["regime"] != "++" and m["end"] > m["start"] for m in g.modes)


def admissible(g: Gait, prob: Problem, L: float | None = None) -> bool:
    """Periodic (velocities and ``d``, 1e-9), ``|f| <= f_u``, excursion condition met.

    Periodicity is judged on the scale the problem fixes, not the gait's own velocity:
    the start velocities must lie within the proved
    :func:`~wormsym.optimize.bounds.velocity_bound` and some block must be anchored
    (:func:`anchored`), so a gliding start that loses ``f_fw T`` per period is never
    accepted however fast it moves.
    """
    L = prob.L if L is None else L
    wmax = bounds.velocity_bound(prob.T, L * (1 + REL_E), prob.f_bw, prob.f_fw, prob.f_u)
    if not max(abs(g.state0[0]), abs(g.state0[1])) <= wmax:
        return False
    if g.modes and not anchored(g):
        return False
    scale = max(1.0, abs(g.state0[0]), abs(g.state0[1]))
    ok = g.period_error <= 1e-9 * scale and g.d_drift <= 1e-9 * max(1.0, g.E)
    ok = ok and g.max_force <= prob.f_u * (1 + 1e-12) and g.X > 0
    if prob.excursion == "equal":
        return ok and abs(g.E - L) <= REL_E * L
    return ok and g.E <= L * (1 + REL_E)


def verify(g: Gait, prob: Problem, periods: int = 3) -> float:
    """The largest state error after each of ``periods`` exactly simulated periods.

    ``max_k |(x1', x2', d)(k T) - (x1', x2', d)(0)|`` over ``k = 1 .. periods``; a
    periodic gait gives round-off.
    """
    r = simulate(
        (prob.f_fw, prob.f_bw), g.force(), (0.0, 0.0, *g.state0), periods=periods, route="double"
    )
    t = np.minimum(np.arange(periods + 1) * prob.T + r.t0, r.t1)
    s = r.sample(t)
    err = 0.0
    for k in ("d", "v", "u"):
        err = max(err, float(np.max(np.abs(s[k][1:] - s[k][0]))))
    return err
