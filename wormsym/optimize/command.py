"""``wormsym optimize``: the parser and the command (``wormsym.app.cli`` registers them)."""

from __future__ import annotations

import argparse
import json
import math

from wormsym.model.params import ParameterError, as_number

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


def run(ns: argparse.Namespace) -> int:
    """Run ``wormsym optimize``; ParameterError propagates (the CLI prints one line, exit 2)."""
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
    out = res.as_json()
    if ns.json:
        print(json.dumps(out, indent=2))
        return 0
    print(res.words)
    for k, v in out.items():
        if k == "segments":
            continue
        print(f"{k:20s} {v}")
    print("force over one period ([duration, force]):")
    for d, f in out["segments"]:
        print(f"  {d:.12g}  {f:.12g}")
    return 0
