"""``wormsym optimize``: the parser and the command (``wormsym.app.cli`` registers them)."""

from __future__ import annotations

import argparse
import json
import math
from typing import TYPE_CHECKING

from wormsym.model.params import ParameterError, as_number

if TYPE_CHECKING:
    from wormsym.optimize.core import OptimizeResult

CONSTANTS = {
    "T": "period T > 0",
    "f_bw": "backward friction f_bw > f_fw",
    "f_fw": "forward friction f_fw > 0",
    "f_u": "actuator bound f_u >= f_bw",
    "L": "excursion L > 0",
}


def add_parser(sub) -> argparse.ArgumentParser:
    """Add the ``optimize`` subcommand to ``sub`` (an argparse subparsers object)."""
    o = sub.add_parser(
        "optimize",
        help="search periodic forces for the best gait; report it beside a proved bound",
        description=(
            "Search the T-periodic forces |f| <= f_u (m = 1, 2, ... strokes per period) for the "
            "gait of least P_u (energy) or greatest V (speed), simulate it exactly, and report it "
            "beside a bound proved for every admissible force. status is 'optimal' only where "
            "the gap to the bound is closed (<= 1e-9); otherwise 'best_found'."
        ),
    )
    o.add_argument(
        "--problem",
        choices=("energy", "speed"),
        required=True,
        help="energy: minimise P_u; speed: maximise V",
    )
    o.add_argument(
        "--excursion",
        choices=("equal", "at-most"),
        default="equal",
        help="E(T) = L (default) or E(T) <= L",
    )
    for name, text in CONSTANTS.items():
        o.add_argument(
            "--" + name.replace("_", "-"), dest=name, required=True, metavar="X", help=text
        )
    o.add_argument(
        "--fast", action="store_true", help="no local search (< 5 s; the bound is the same)"
    )
    o.add_argument("--json", action="store_true", help="print one JSON object")
    o.add_argument("--quiet", action="store_true", help="no progress on stderr")
    o.set_defaults(func=run)
    return o


def optimize_result(ns: argparse.Namespace) -> tuple[OptimizeResult, dict[str, float]]:
    """``wormsym optimize``'s computation: the result and the constants as floats.

    The one code path of :func:`run` and ``wormsym sweep optimize``.
    """
    from wormsym.optimize.core import optimize

    vals = {}
    for k in CONSTANTS:
        try:
            vals[k] = float(as_number(k, getattr(ns, k)))
        except OverflowError:
            raise ParameterError(f"{k} must be finite, got {getattr(ns, k)}") from None
    for k, x in vals.items():
        if not math.isfinite(x):
            raise ParameterError(f"{k} must be finite, got {x}")
    res = optimize(
        ns.problem,
        excursion=ns.excursion,
        fast=ns.fast,
        progress=not ns.quiet and not ns.json,
        **vals,
    )
    return res, vals


def optimize_json(ns: argparse.Namespace) -> dict:
    """The object ``wormsym optimize --json`` prints."""
    return optimize_result(ns)[0].as_json()


def run(ns: argparse.Namespace) -> int:
    """Run ``wormsym optimize``; ParameterError propagates (the CLI prints one line, exit 2)."""
    res, vals = optimize_result(ns)
    out = res.as_json()
    if ns.json:
        print(json.dumps(out, indent=2))
        return 0
    print(res.words)
    for k, v in out.items():
        if k == "segments" or (k == "paper_class_reason" and v is None):
            continue
        print(f"{k:20s} {show_value(v)}")
    print("force over one period ([duration, force]):")
    for d, f in out["segments"]:
        print(f"  {segment_text(d, f, T=vals['T'], f_u=vals['f_u'])}")
    return 0


#: a force within ``BANG_REL * f_u`` of ``+-f_u`` is a bang level and is printed as ``+-f_u``
#: exactly: the local search (SLSQP: objective tolerance 1e-12, gradient step 1e-7) stops a
#: force that belongs on its bound a few ``1e-7 f_u`` inside it (``--json`` keeps the numbers
#: the simulation used)
BANG_REL = 1e-5
#: the resolution of a printed force (relative to ``f_u``) and duration (relative to ``T``):
#: about the square root of SLSQP's objective tolerance, what a flat optimum fixes them to
PRINT_REL = 1e-6


def _fixed(x: float, resolution: float) -> str:
    """``x`` in fixed point to the decimals that ``resolution`` supports, no trailing zeros."""
    decimals = max(0, math.ceil(-math.log10(resolution)))
    text = f"{x:.{decimals}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def force_text(f: float, f_u: float) -> str:
    """A force of the printed gait, as text.

    ``+-f_u`` exactly on a bang level (:data:`BANG_REL`), else to the resolution
    :data:`PRINT_REL` ``* f_u``.
    """
    if abs(abs(f) - f_u) <= BANG_REL * f_u:
        return f"{math.copysign(f_u, f):.15g}"
    return _fixed(f, PRINT_REL * f_u)


def segment_text(duration: float, force: float, T: float, f_u: float) -> str:
    """One ``[duration, force]`` row of the text output (:func:`force_text`)."""
    return f"{_fixed(duration, PRINT_REL * T)}  {force_text(force, f_u)}"


def show_value(v: object) -> str:
    """A scalar of the text output: floats to 12 significant digits, None as ``none``."""
    if v is None:
        return "none"
    if isinstance(v, float):
        return f"{v:.12g}"
    return str(v)
