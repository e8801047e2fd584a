"""SLSQP from one or several starts, then a Newton polish: the local search of the searches.

Shared by the two-block searches (:func:`wormsym.optimize.search.improve`,
:func:`wormsym.optimize.search.symmetric_search`) and the N-block one
(:func:`wormsym.optimize.chain_search.optimize_crawler`). A search describes its gait
by a :class:`Layout` of one flat vector of unknowns,

``x = [durations (n_dur), forces (n_force), velocities (n_vel)]``,

and a :class:`LocalProblem`: a simulator ``run(durations, forces, velocities)`` returning
a mapping of measured quantities (it must hold ``"X"``, the distance travelled), the
objective and the equality residuals as functions of that mapping. The helpers do the
rest, the same way for every search:

* :class:`Evaluator` caches the simulations by the bytes of ``x``; a trial point with a
  duration ``<= 0``, or one the simulator refuses (any exception), is ``None``;
* :func:`minimize_slsqp` runs SLSQP (finite differences) with the bounds
  ``1e-6 <= duration <= total``, ``|force| <= f_u``, the equalities, the sum of the
  durations equal to ``total`` and an optional inequality; ``None`` (or ``X <= 0``)
  scores ``1e3`` and fills the residuals with ``1e3``; an evaluation :class:`Budget`
  (a count of simulations, never the clock: the same answer on any machine) stops it;
* :func:`polish` solves the (unscaled) equalities by ``scipy.optimize.root`` in a few
  chosen unknowns;
* :func:`multi_start` runs :func:`minimize_slsqp` from each start while the budget lasts.

Nothing here reads the clock: a search bounded by its starts, iterations and evaluation
count returns the same point on a loaded machine as on an idle one.

Floats only: no SymPy here (``tests/test_layout.py``).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np
from scipy.optimize import minimize, root

__all__ = [
    "Budget",
    "Layout",
    "SlsqpOptions",
    "PolishOptions",
    "LocalProblem",
    "Evaluator",
    "Trial",
    "minimize_slsqp",
    "polish",
    "multi_start",
]

#: what a simulator returns: measured quantities by name (``"X"`` at least)
Measured = Mapping[str, Any]
S = TypeVar("S")


@dataclass(frozen=True)
class Layout:
    """Where the unknowns of a piecewise-constant gait sit in one flat vector ``x``.

    ``x[:n_dur]`` are the segment durations, ``x[n_dur:n_dur + n_force]`` the forces
    (for several actuators, actuator by actuator: row-major ``(n_actuators, K)``), and
    ``x[n_dur + n_force:]`` the ``n_vel`` velocities at ``t = 0``.

    Attributes
    ----------
    n_dur, n_force, n_vel : int
        Numbers of durations, forces and velocities.
    total : float
        What the durations sum to (the period, or the half period).
    f_u : float
        Bound on every force, ``|f| <= f_u``.
    """

    n_dur: int
    n_force: int
    n_vel: int
    total: float
    f_u: float

    @property
    def force_start(self) -> int:
        """Index of the first force in ``x``."""
        return self.n_dur

    @property
    def vel_start(self) -> int:
        """Index of the first velocity in ``x``."""
        return self.n_dur + self.n_force

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Views ``(durations, forces, velocities)`` of ``x``.

        Their shapes are ``(n_dur,)``, ``(n_force,)`` and ``(n_vel,)``.
        """
        return x[: self.n_dur], x[self.n_dur : self.vel_start], x[self.vel_start :]

    def bounds(self) -> list[tuple[float | None, float | None]]:
        """SLSQP's box, one ``(low, high)`` pair per entry of ``x``.

        ``[1e-6, total]`` per duration, ``[-f_u, f_u]`` per force, unbounded velocities.
        """
        return (
            [(1e-6, self.total)] * self.n_dur
            + [(-self.f_u, self.f_u)] * self.n_force
            + [(None, None)] * self.n_vel
        )

    def project(self, x: np.ndarray) -> np.ndarray:
        """A copy of ``x``: forces clipped to ``[-f_u, f_u]``, durations summing to ``total``."""
        y = x.copy()
        y[self.n_dur : self.vel_start] = np.clip(
            y[self.n_dur : self.vel_start], -self.f_u, self.f_u
        )
        y[: self.n_dur] *= self.total / np.sum(y[: self.n_dur])
        return y

    def forces_within(self, x: np.ndarray) -> bool:
        """Every force of ``x`` satisfies ``|f| <= f_u``."""
        return bool(np.all(np.abs(x[self.n_dur : self.vel_start]) <= self.f_u))


@dataclass(frozen=True)
class SlsqpOptions:
    """Options of ``scipy.optimize.minimize(method="SLSQP")``.

    Attributes
    ----------
    maxiter : int
        Iterations.
    ftol : float
        Objective tolerance.
    eps : float
        Finite-difference step of the gradients.
    """

    maxiter: int
    ftol: float = 1e-12
    eps: float = 1e-7

    def options(self) -> dict[str, float]:
        """The ``options`` mapping for ``minimize``."""
        return {"maxiter": self.maxiter, "ftol": self.ftol, "eps": self.eps}


@dataclass(frozen=True)
class PolishOptions:
    """Options of the Newton polish, ``scipy.optimize.root``.

    Attributes
    ----------
    method : str
        ``"hybr"`` (square systems) or ``"lm"`` (least squares).
    xtol : float
        Step tolerance.
    ftol : float or None
        Residual tolerance (``"lm"`` only); None leaves SciPy's default.
    """

    method: str = "hybr"
    xtol: float = 1e-15
    ftol: float | None = None

    def options(self) -> dict[str, float]:
        """The ``options`` mapping for ``root``."""
        return {"xtol": self.xtol} | ({} if self.ftol is None else {"ftol": self.ftol})


@dataclass(frozen=True)
class LocalProblem:
    """One local search: the unknowns, the simulator, the objective and the constraints.

    Attributes
    ----------
    layout : Layout
        Where the unknowns sit in ``x``.
    run : callable
        ``run(durations, forces, velocities) -> Measured``, the three arrays as
        :meth:`Layout.split` gives them; may raise on a point it cannot simulate.
    value : callable
        ``value(m) -> float``, the objective (minimised) of a result with ``m["X"] > 0``.
    residuals : callable
        ``residuals(m) -> list of float``, the ``n_eq`` equalities for SLSQP (scaled).
    n_eq : int
        Their number.
    polish_residuals : callable
        ``polish_residuals(m) -> list of float``, the equalities the polish solves (as
        many as its free unknowns).
    slsqp : SlsqpOptions
    polish : PolishOptions
    slack : callable or None
        ``slack(m_or_None) -> float``, an inequality ``>= 0`` for SLSQP (it also gets the
        ``None`` of a refused point), or None.
    """

    layout: Layout
    run: Callable[[np.ndarray, np.ndarray, np.ndarray], Measured]
    value: Callable[[Measured], float]
    residuals: Callable[[Measured], list[float]]
    n_eq: int
    polish_residuals: Callable[[Measured], list[float]]
    slsqp: SlsqpOptions
    polish: PolishOptions
    slack: Callable[[Measured | None], float] | None = None


@dataclass
class Budget:
    """A count of simulations a search may run, shared by its starts.

    Attributes
    ----------
    limit : int or None
        The most simulations (None: no limit); SLSQP stops at its next objective call
        once ``used >= limit``, and no start begins after that.
    used : int
        The simulations run so far (distinct points, every start's :class:`Evaluator`).
    """

    limit: int | None = None
    used: int = 0

    @property
    def spent(self) -> bool:
        """The limit is reached."""
        return self.limit is not None and self.used >= self.limit


class _SpentError(Exception):
    """Raised inside SLSQP's objective once the :class:`Budget` is spent."""


class Evaluator:
    """``run`` of a :class:`LocalProblem` at ``x``, cached by ``x``'s bytes.

    Calling it returns the measured mapping, or None where a duration is ``<= 0`` or the
    simulator raised. ``len(evaluator)`` is the number of distinct points simulated; each
    is counted in ``budget`` too, if one is given.
    """

    def __init__(self, problem: LocalProblem, budget: Budget | None = None) -> None:
        self.problem = problem
        self.budget = budget
        self.cache: dict[bytes, Measured | None] = {}

    def __len__(self) -> int:
        return len(self.cache)

    def __call__(self, x: np.ndarray) -> Measured | None:
        """The measured mapping at ``x`` (shape as :class:`Layout`), or None."""
        key = x.tobytes()
        if key not in self.cache:
            if self.budget is not None:
                self.budget.used += 1
            durs, forces, vels = self.problem.layout.split(x)
            if np.any(durs <= 0):
                self.cache[key] = None
            else:
                try:
                    self.cache[key] = self.problem.run(durs, forces, vels)
                except Exception:  # noqa: BLE001 (an infeasible trial point)
                    self.cache[key] = None
        return self.cache[key]


def minimize_slsqp(ev: Evaluator, x0: np.ndarray) -> np.ndarray | None:
    """SLSQP on ``ev.problem`` from ``x0``; its end point (a copy), or None out of budget.

    Parameters
    ----------
    ev : Evaluator
        The problem's cached simulator (its cache is kept for the polish); its
        ``budget``, if any, stops SLSQP at the first objective call once it is spent.
    x0 : numpy.ndarray
        The start, shape ``(n_dur + n_force + n_vel,)`` as :class:`Layout`.

    Returns
    -------
    numpy.ndarray or None
        The end point, shape of ``x0`` (not necessarily feasible: polish it); None where
        the budget ran out first.
    """
    p = ev.problem
    lay = p.layout

    def obj(x):
        if ev.budget is not None and ev.budget.spent:
            raise _SpentError
        r = ev(x)
        if r is None or r["X"] <= 0:
            return 1e3
        return p.value(r)

    def eqs(x):
        r = ev(x)
        if r is None:
            return np.full(p.n_eq, 1e3)
        return np.array(p.residuals(r))

    cons = [
        {"type": "eq", "fun": eqs},
        {"type": "eq", "fun": lambda x: np.sum(x[: lay.n_dur]) - lay.total},
    ]
    if p.slack is not None:
        slack = p.slack
        cons.append({"type": "ineq", "fun": lambda x: slack(ev(x))})
    try:
        res = minimize(
            obj,
            x0,
            method="SLSQP",
            bounds=lay.bounds(),
            constraints=cons,
            options=p.slsqp.options(),
        )
    except _SpentError:
        return None
    return res.x.copy()


def polish(ev: Evaluator, x: np.ndarray, free: Sequence[int]) -> np.ndarray:
    """Newton polish: solve ``ev.problem.polish_residuals`` in the unknowns ``x[free]``.

    Parameters
    ----------
    ev : Evaluator
        The problem's cached simulator.
    x : numpy.ndarray
        The point, shape ``(n_dur + n_force + n_vel,)``; the other entries stay fixed.
    free : sequence of int
        Indices into ``x`` of the unknowns solved for (as many as the residuals).

    Returns
    -------
    numpy.ndarray
        ``root``'s solution, shape ``(len(free),)``, in the order of ``free`` (whether or
        not it converged: the caller checks the point).
    """
    p = ev.problem

    def fun(z):
        y = x.copy()
        y[free] = z
        r = ev(y)
        if r is None:
            return np.full(len(free), 1e3)
        return np.array(p.polish_residuals(r))

    return root(fun, x[free], method=p.polish.method, options=p.polish.options()).x


@dataclass(frozen=True)
class Trial:
    """SLSQP's end point from one start of :func:`multi_start`.

    Attributes
    ----------
    index : int
        The start's position in ``starts``.
    ev : Evaluator
        The start's problem (``ev.problem``) and its simulations.
    x : numpy.ndarray
        SLSQP's end point, shape ``(n_dur + n_force + n_vel,)``.
    """

    index: int
    ev: Evaluator
    x: np.ndarray


def multi_start(
    starts: Iterable[S],
    setup: Callable[[S], tuple[LocalProblem, np.ndarray]],
    budget: Budget | None = None,
) -> Iterator[Trial]:
    """SLSQP from each start in turn while the evaluation budget lasts.

    Parameters
    ----------
    starts : iterable
        The starts, in the caller's own form.
    setup : callable
        ``setup(start) -> (problem, x0)``, called only when the start is run.
    budget : Budget, optional
        The simulations all starts may run: no start begins once it is spent, and one it
        interrupts ends the iteration. None: every start runs to its iteration limit.

    Yields
    ------
    Trial
        One per completed start, in order (polish and judge it in the loop's body).
    """
    for i, s in enumerate(starts):
        if budget is not None and budget.spent:
            return
        problem, x0 = setup(s)
        ev = Evaluator(problem, budget)
        x = minimize_slsqp(ev, x0)
        if x is None:
            return
        yield Trial(i, ev, x)
