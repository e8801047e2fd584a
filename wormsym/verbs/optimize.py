"""``wormsym optimize``: from typed arguments to typed results.

The two-block search (:func:`optimize_point`) and the N-block one
(:func:`optimize_crawler_point`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

from wormsym.model.crawler import Crawler, load_model
from wormsym.model.params import (
    GAIT_PARAMETERS,
    Constants,
    Cost,
    Excursion,
    Number,
    Objective,
    ParameterError,
)
from wormsym.optimize.chain_search import SETTING_RANGES as SETTING_RANGES
from wormsym.optimize.chain_search import (
    CrawlerOptimum,
    CrawlerSettings,
    solve_crawler,
)
from wormsym.optimize.core import OptimizeResult, optimize
from wormsym.optimize.problem import Problem
from wormsym.optimize.stroke_search import StrokeLimits, StrokeOptimum, solve_strokes

#: ``--fast`` on a model of length actuators: the most strokes simulated
FAST_STROKES = 1_000

#: the constants of the two-block search: the first five rows of the one parameter table,
#: :data:`wormsym.model.params.GAIT_PARAMETERS` (``T, f_bw, f_fw, f_u, L``)
CONSTANT_PARAMETERS = GAIT_PARAMETERS[:5]
#: their names, in the table's order
CONSTANTS: tuple[str, ...] = tuple(p.name for p in CONSTANT_PARAMETERS)
#: the constants that a model file gives instead (the period and the friction)
MODEL_REPLACES = ("T", "f_bw", "f_fw")


def optimize_point(problem: Problem, fast: bool = False, progress: bool = False) -> OptimizeResult:
    """The two-block search: the best gait found, beside its proved bound.

    Parameters
    ----------
    problem : Problem
        The objective, the excursion condition and the constants.
    fast : bool
        No local search (the bound is the same).
    progress : bool
        One line a step on stderr.

    Returns
    -------
    OptimizeResult
    """
    return optimize(problem, fast=fast, progress=progress)


def per_actuator(option: str, values: Sequence[Number], count: int) -> list[float]:
    """One value for all ``count`` actuators, or one each: positive finite floats.

    Parameters
    ----------
    option : str
        The option's name, for the message.
    values : sequence of numbers
        One value or ``count`` of them.
    count : int
        The number of actuators.

    Returns
    -------
    list of float
        ``count`` values.
    """
    if len(values) not in (1, count):
        raise ParameterError(
            f"{option} takes one value or {count} (one per actuator), got {len(values)}"
        )
    out = []
    for v in values:
        x = float(v)
        if not (math.isfinite(x) and x > 0):
            raise ParameterError(f"{option} must be > 0, got {v}")
        out.append(x)
    return out * count if len(out) == 1 else out


def optimize_crawler_point(
    model: Crawler,
    objective: Objective,
    L: Sequence[Number],
    f_u: Sequence[Number] | None = None,
    settings: CrawlerSettings | None = None,
    fast: bool = False,
    progress: bool = False,
    cost: Cost = "net",
) -> CrawlerOptimum:
    """``wormsym optimize --model``: the N-block search, re-simulated exactly.

    Parameters
    ----------
    model : Crawler
        The crawler (its blocks, friction and period).
    objective : {"energy", "speed"}
        Minimise ``P_u`` or maximise ``V``.
    L : sequence of numbers
        The excursion ``E_k = L_k``: one for all actuators or one each.
    f_u : sequence of numbers, optional
        The force bounds ``|f_k| <= f_u,k`` (default: each actuator's largest force in the
        file).
    settings : CrawlerSettings, optional
        The search's settings (default: ``CrawlerSettings()``).
    fast : bool
        The travelling-wave start only.
    progress : bool
        One line a step on stderr.
    cost : {"net", "positive", "absolute"}
        The energy problem's cost (:data:`~wormsym.model.params.Cost`).

    Returns
    -------
    CrawlerOptimum

    Raises
    ------
    ParameterError
        Bad input, or no admissible gait found. A model with springs, dampers or a
        frictionless block is searched on the closed-form route (doubles) and confirmed
        by ``solve_ivp`` (:func:`~wormsym.optimize.chain_search.cross_check`).
    """
    if model.prescribed:  # before the bounds are read from its (absent) force segments
        raise ParameterError(
            f"model {model.name!r} prescribes lengths (kind = 'length'): its strokes are "
            "searched by optimize_strokes_point"
        )
    nv = model.n - 1
    Ls = per_actuator("--L", L, nv)
    if f_u is None:
        bounds = [float(max(abs(f) for _, f in a.segments)) for a in model.actuators]
        zero = [k for k, x in enumerate(bounds) if not x > 0]
        if zero:
            raise ParameterError(
                f"actuator {zero[0]} of {model.name!r} has no force in the file to take its "
                "bound from; give --f-u X"
            )
    else:
        bounds = per_actuator("--f-u", f_u, nv)
    settings = CrawlerSettings() if settings is None else settings
    search = dataclasses.replace(settings, starts=0) if fast else settings
    return solve_crawler(model, objective, bounds, Ls, search, progress=progress, cost=cost)


def optimize_strokes_point(
    model: Crawler,
    objective: Objective,
    limits: StrokeLimits,
    settings: CrawlerSettings | None = None,
    fast: bool = False,
    progress: bool = False,
    cost: Cost = "net",
) -> StrokeOptimum:
    """``wormsym optimize --model`` on a model of length actuators: the stroke search.

    Parameters
    ----------
    model : Crawler
        Every actuator a length actuator (``model.prescribed``).
    objective : {"energy", "speed"}
        Least cost per distance, or greatest ``V``.
    limits : StrokeLimits
        ``E_k <= L_k`` and the optional rate (``--rate-max``, required for speed) and
        force (``--f-u``) limits.
    settings : CrawlerSettings, optional
        ``segments`` pieces per stroke, ``starts``, ``seed``, ``evaluations``.
    fast : bool
        One local search, at most :data:`FAST_STROKES` strokes simulated.
    progress : bool
        One line a step on stderr.
    cost : {"net", "positive", "absolute"}
        The energy problem's cost.

    Returns
    -------
    StrokeOptimum
        :func:`~wormsym.optimize.stroke_search.solve_strokes`.
    """
    settings = CrawlerSettings() if settings is None else settings
    if fast:
        ev = settings.evaluations
        ev = FAST_STROKES if ev is None else min(int(ev), FAST_STROKES)
        settings = dataclasses.replace(settings, starts=0, evaluations=ev)
    return solve_strokes(model, objective, limits, settings, progress, cost=cost)


def _float_constant(name: str, x: Number) -> float:
    try:
        y = float(x)
    except OverflowError:
        raise ParameterError(f"{name} must be finite, got {x}") from None
    if not math.isfinite(y):
        raise ParameterError(f"{name} must be finite, got {y}")
    return y


@dataclass(frozen=True)
class OptimizeRequest:
    """``wormsym optimize``'s typed arguments (both paths).

    A sweep's point is ``replace(request, L=x)``.

    ``model`` None is the two-block search over the constants ``T, f_bw, f_fw, f_u, L``;
    a model file's name is the N-block search (``f_u`` and ``L`` then tuples, one value or
    one per actuator; ``settings`` its
    :class:`~wormsym.optimize.chain_search.CrawlerSettings`, None: the defaults).
    ``cost`` is the work the energy problem charges (:data:`~wormsym.model.params.Cost`);
    ``rate_max`` the rate limit ``|d_k'| <= r_u,k`` of a model of length actuators (one
    value or one per actuator; there ``f_u`` is the optional force limit and ``L`` the
    most excursion).
    """

    problem: Objective
    excursion: Excursion = "equal"
    T: Number | None = None
    f_bw: Number | None = None
    f_fw: Number | None = None
    f_u: Number | tuple[Number, ...] | None = None
    L: Number | tuple[Number, ...] | None = None
    model: str | None = None
    settings: dict[str, Number] | None = None
    fast: bool = False
    cost: Cost = "net"
    rate_max: tuple[Number, ...] | None = None

    def run(self, progress: bool = False) -> OptimizeResult | CrawlerOptimum | StrokeOptimum:
        """The search of this request.

        :func:`optimize_point`, or :func:`optimize_crawler_point` with a model.
        """
        if self.model is not None:
            return self._crawler(progress)
        if self.rate_max is not None:
            raise ParameterError("--rate-max needs --model (a model of length actuators)")
        if self.settings:
            given = [f"--{k}" for k in self.settings]
            verb = "needs" if len(given) == 1 else "need"
            raise ParameterError(f"{' '.join(given)} {verb} --model (the N-block search)")
        missing = ["--" + k.replace("_", "-") for k in CONSTANTS if getattr(self, k) is None]
        if missing:
            raise ParameterError(
                f"the constants {' '.join(missing)} are required (or give --model FILE)"
            )
        vals = {k: _float_constant(k, getattr(self, k)) for k in CONSTANTS}
        problem = Problem(self.problem, self.excursion, Constants(**vals), self.cost)
        return optimize_point(problem, self.fast, progress)

    def _crawler(self, progress: bool) -> CrawlerOptimum | StrokeOptimum:
        wrong = ["--" + k.replace("_", "-") for k in MODEL_REPLACES if getattr(self, k) is not None]
        if wrong:
            raise ParameterError(
                f"--model gives the period and the friction; drop {' '.join(wrong)}"
            )
        if self.L is None:
            raise ParameterError("--model needs --L X (or one per actuator: --L X,Y,...)")
        model = load_model(self.model)  # type: ignore[arg-type]
        settings = CrawlerSettings(**(self.settings or {}))
        if model.prescribed:
            return self._strokes(model, settings, progress)
        if self.rate_max is not None:
            raise ParameterError(
                f"--rate-max needs a model of length actuators; {model.name!r} has force "
                "actuators (their bound is --f-u)"
            )
        if self.excursion != "equal":
            raise ParameterError("--model searches E_k = L_k only (drop --excursion at-most)")
        return optimize_crawler_point(
            model, self.problem, _tuple(self.L), None if self.f_u is None else _tuple(self.f_u),
            settings, self.fast, progress, self.cost,
        )  # fmt: skip

    def _strokes(self, model: Crawler, settings: CrawlerSettings, progress: bool):
        """The stroke search of a model of length actuators (``E_k <= L_k``)."""
        nv = model.n - 1
        L = tuple(per_actuator("--L", _tuple(self.L), nv))  # type: ignore[arg-type]
        rate = self.rate_max
        rate = None if rate is None else tuple(per_actuator("--rate-max", rate, nv))
        f_u = None if self.f_u is None else tuple(per_actuator("--f-u", _tuple(self.f_u), nv))
        limits = StrokeLimits(L, rate, f_u)
        return optimize_strokes_point(
            model, self.problem, limits, settings, self.fast, progress, self.cost
        )


def _tuple(x: Number | tuple[Number, ...]) -> tuple[Number, ...]:
    return x if isinstance(x, tuple) else (x,)


def optimize_json(request: OptimizeRequest) -> dict:
    """The object ``wormsym optimize --json`` prints, without progress (a sweep's point)."""
    return request.run().as_json()
