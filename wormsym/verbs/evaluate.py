"""``wormsym evaluate``: every derived quantity at one gait point, as a typed result.

No SymPy and no SciPy here (a light start): the generated evaluators only.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING

from wormsym.design import evaluate_gait
from wormsym.model.labels import show_number, unattainable_warning
from wormsym.model.params import (
    DOUBLE_HUGE,
    GAIT_NAMES,
    Arithmetic,
    GaitParameters,
    Number,
    ParameterError,
)

if TYPE_CHECKING:
    from wormsym.numeric.validate import ParameterRange


def finite(key: str, x: object, hint: str = "") -> object:
    """``x`` as a JSON-safe value (finite numbers only), or a ``ParameterError``.

    Parameters
    ----------
    key : str
        The name of ``x`` in the output (``a.b[2]`` for nested values), for the message.
    x : object
        A number, bool, string, None, or a dict or list of them.
    hint : str
        Added to the message of a value that is not finite.

    Returns
    -------
    object
        ``x`` with Fractions as floats and numpy scalars as Python ones.
    """
    if isinstance(x, bool) or x is None or isinstance(x, str):
        return x
    if type(x).__name__ == "bool_":  # numpy's bool
        return bool(x)
    if isinstance(x, Fraction):
        if abs(x) > DOUBLE_HUGE:
            raise ParameterError(
                f"{key} = {show_number(x, 15)} is beyond the range of a double, so --json cannot "
                "print it; the table output (without --json) shows it"
            )
        return float(x)
    if isinstance(x, numbers.Integral):
        return int(x)
    if isinstance(x, numbers.Real):
        x = float(x)
        if not math.isfinite(x):
            raise ParameterError(
                f"{key} is not finite ({x}) at these parameters: the float computation "
                f"overflows or is undefined here{hint}"
            )
        return x
    if isinstance(x, dict):
        return {k: finite(f"{key}.{k}" if key else k, v, hint) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [finite(f"{key}[{i}]", v, hint) for i, v in enumerate(x)]
    raise TypeError(f"{key}: unexpected {type(x).__name__} in the output")  # a bug


@dataclass(frozen=True)
class EvaluateResult:
    """The values of ``wormsym evaluate`` at one point.

    ``values`` maps each derived quantity to its value (Fractions with ``rational``
    arithmetic, floats otherwise, and ``L_attainable``); ``warnings`` holds one line if
    ``L`` is not attainable; ``hint`` ends the message of a value that is not finite.
    With ``--ranges`` (:func:`evaluate_point` with ``show_ranges=True``) ``values`` is empty,
    ``ranges`` holds each free parameter's admissible interval and ``violations`` every
    violated condition (the point may be infeasible: that is what the ranges are for).
    """

    values: dict[str, object]
    warnings: list[str] = field(default_factory=list)
    hint: str = ""
    ranges: dict[str, ParameterRange] | None = None
    violations: list[str] = field(default_factory=list)

    def as_json(self) -> dict[str, object]:
        """The object ``wormsym evaluate --json`` prints (finite numbers only)."""
        if self.ranges is not None:
            return finite(  # type: ignore[return-value]
                "",
                {
                    "ranges": {k: range_json(r) for k, r in self.ranges.items()},
                    "violations": self.violations,
                    "feasible": not self.violations,
                },
            )
        return finite("", {**self.values, "warnings": self.warnings}, self.hint)  # type: ignore[return-value]


def range_json(r: ParameterRange) -> dict[str, object]:
    """One parameter's interval as ``wormsym evaluate --ranges --json`` prints it."""
    return {
        "value": r.value,
        "lo": r.lo,
        "hi": r.hi,
        "lo_open": r.lo_open,
        "hi_open": r.hi_open,
        "lo_exact": str(r.lo),
        "hi_exact": str(r.hi),
        "lo_bound": r.lo_name,
        "hi_bound": r.hi_name,
        "label": r.label,
        "given": list(r.given),
        "inside": r.inside,
        "empty": r.empty,
        "assumes": list(r.assumes),
    }


def point_violations(point: GaitParameters, arithmetic: Arithmetic = "float") -> list[str]:
    """Every violated bound of STEP 4 at ``point``, each as one clause (none: feasible).

    Decided exactly, from :func:`wormsym.numeric.ranges` (with ``float`` arithmetic a closed
    bound missed by at most ``FEAS_REL`` counts as met, as the float evaluators decide);
    ``L`` outside ``[E_min, E_max]`` is no violation (a warning, or ``--strict``'s error).
    """
    from wormsym.numeric.validate import ranges  # numpy: loaded by the verb only

    rs = ranges(point.as_dict(), band=arithmetic != "rational")
    return [r.violation() for k, r in rs.items() if k != "L" and not r.inside]


def evaluate_point(
    point: GaitParameters,
    arithmetic: Arithmetic = "float",
    check: bool = True,
    strict: bool = False,
    show_ranges: bool = False,
) -> EvaluateResult:
    """Every derived quantity at ``point`` (:func:`wormsym.design.evaluate_gait`).

    Parameters
    ----------
    point : GaitParameters
        The nine parameters of the gait.
    arithmetic : {"float", "rational"}
        ``float``: the numpy evaluators, checked against an error bound; ``rational``:
        exact rational arithmetic (the generated Fraction evaluators).
    check : bool
        ``False`` skips the existence conditions of STEP 4 (``rational`` only).
    strict : bool
        An unattainable ``L`` is an error.
    show_ranges : bool
        Instead of the values, the admissible interval of each free parameter (``T1, u1,
        v1, Tmin`` by ``eqn_bound_final_T1``, ``eqn_bound_final_u``, ``eqn_bound_final_v``,
        ``eqn_bound_final_Tmin``; ``L`` by ``eqn_excursion_compute_final_L``) with the
        others at their values, exact (:func:`wormsym.numeric.ranges`), and every violated
        condition; an infeasible point is no error then.

    Returns
    -------
    EvaluateResult
        The values (every one finite: a value that is not is an error naming it).

    Raises
    ------
    ParameterError
        One line naming every violated condition of STEP 4 (without ``show_ranges``).
    """
    if not check and arithmetic != "rational":
        raise ParameterError(
            "--no-check needs --exact (--arithmetic rational; the float evaluators always check)"
        )
    from wormsym.numeric.validate import joined, ranges  # numpy: loaded by the verb only

    if show_ranges:
        rs = ranges(point.as_dict(), band=arithmetic != "rational")
        bad = [r.violation() for k, r in rs.items() if k != "L" and not r.inside]
        return EvaluateResult({}, ranges=rs, violations=bad)
    if check:
        bad = point_violations(point, arithmetic)
        if bad:
            raise ParameterError(joined(bad))
    values = evaluate_gait(point, arithmetic, check=check, strict=strict)
    hint = "" if arithmetic == "rational" else "; --exact evaluates it exactly"
    finite("", values, hint)  # also in the table: no silent NaN or inf
    warned = (
        []
        if values.get("L_attainable", True)
        else [unattainable_warning(point.L, values["E_min"], values["E_max"])]
    )
    return EvaluateResult(values, warned, hint)


def gait_point(numbers: dict[str, Number | None], hint: str = "") -> GaitParameters:
    """The ``GaitParameters`` of ``numbers``; a missing one is an error naming it.

    Parameters
    ----------
    numbers : dict
        Parameter name -> number (None: not given).
    hint : str
        Added to the message (e.g. ``" (or give --model FILE)"``).

    Returns
    -------
    GaitParameters
    """
    missing = ["--" + k.replace("_", "-") for k in GAIT_NAMES if numbers.get(k) is None]
    if missing:
        raise ParameterError(f"the gait options {' '.join(missing)} are required{hint}")
    exact = {k: numbers[k] for k in GAIT_NAMES}
    if all(isinstance(x, Fraction | int) for x in exact.values()):  # every rule at once
        from wormsym.numeric.validate import constant_violations, joined  # numpy: lazily

        bad = constant_violations({k: Fraction(x) for k, x in exact.items()})  # type: ignore[arg-type]
        if len(bad) > 1:
            raise ParameterError(joined(bad))
    return GaitParameters(**exact)


@dataclass(frozen=True)
class GaitRequest:
    """The nine numbers of a gait point, as a verb's request holds them (None: not given).

    The base of :class:`EvaluateRequest` and ``wormsym.verbs.simulate.SimulateRequest``;
    the names are :data:`wormsym.model.params.GAIT_NAMES`, in their order.
    """

    T: Number | None = None
    f_bw: Number | None = None
    f_fw: Number | None = None
    f_u: Number | None = None
    L: Number | None = None
    T1: Number | None = None
    u1: Number | None = None
    v1: Number | None = None
    Tmin: Number | None = None

    def numbers(self) -> dict[str, Number | None]:
        """``name -> number`` of the nine, in :data:`~wormsym.model.params.GAIT_NAMES`."""
        return {k: getattr(self, k) for k in GAIT_NAMES}

    def gait(self, hint: str = "") -> GaitParameters:
        """The checked ``GaitParameters`` of the nine numbers.

        ``hint`` ends the message naming a missing one.
        """
        return gait_point(self.numbers(), hint)


@dataclass(frozen=True)
class EvaluateRequest(GaitRequest):
    """``wormsym evaluate``'s typed arguments; a sweep's point is ``replace(request, L=x)``."""

    arithmetic: Arithmetic = "float"
    check: bool = True
    strict: bool = False
    ranges: bool = False

    def run(self) -> EvaluateResult:
        """:func:`evaluate_point` at this request's point."""
        return evaluate_point(self.gait(), self.arithmetic, self.check, self.strict, self.ranges)


def evaluate_json(request: EvaluateRequest) -> dict[str, object]:
    """The object ``wormsym evaluate --json`` prints for ``request`` (a sweep's point)."""
    return request.run().as_json()
