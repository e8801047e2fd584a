"""``wormsym`` command line: thin wrappers around the package.

Every error the user can cause (a bad number, infeasible parameters) is reported
as one line on stderr with exit status 2, never as a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from fractions import Fraction

from .params import GaitParameters, ParameterError

GAIT_OPTIONS = ("T", "f_bw", "f_fw", "f_u", "L", "T1", "u1", "v1", "Tmin")
GAIT_HELP = {
    "T": "period T > 0",
    "f_bw": "backward friction f_bw >= f_fw",
    "f_fw": "forward friction f_fw > 0",
    "f_u": "upper bound of the actuator force, f_u > f_bw",
    "L": "excursion limit L = E(T) > 0",
    "T1": "duration of case 1",
    "u1": "centre-of-mass velocity u(t1)",
    "v1": "half relative velocity v(t1)",
    "Tmin": "time after t2 at which d is minimal",
}


def _add_gait_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("gait parameters (numbers or fractions such as 9/4)")
    for name in GAIT_OPTIONS:
        g.add_argument(
            "--" + name.replace("_", "-"),
            dest=name,
            required=True,
            metavar="X",
            help=GAIT_HELP[name],
        )


def _gait(ns: argparse.Namespace) -> GaitParameters:
    return GaitParameters(**{k: getattr(ns, k) for k in GAIT_OPTIONS})


def _fmt(x: object) -> str:
    if isinstance(x, Fraction):
        return f"{float(x):.15g}" + ("" if x.denominator == 1 else f"  (= {x})")
    return str(x)


def _json_value(x: object) -> object:
    if isinstance(x, Fraction):
        return float(x)
    return x


def cmd_derive(ns: argparse.Namespace) -> int:
    """Run every derivation and print the results and the equation register."""
    from .report import derivation_report

    print(derivation_report(latex=ns.latex))
    return 0


def cmd_evaluate(ns: argparse.Namespace) -> int:
    """Evaluate every derived quantity at one parameter point."""
    from .exact import evaluate

    values = evaluate(_gait(ns), check=not ns.no_check)
    if ns.json:
        print(json.dumps({k: _json_value(v) for k, v in values.items()}, indent=2))
    else:
        width = max(map(len, values))
        for k, v in values.items():
            print(f"{k:{width}s}  {_fmt(v)}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``wormsym`` command."""
    p = argparse.ArgumentParser(
        prog="wormsym",
        description="Verified, executable analysis of Hyun & Verriest's two-piece worm.",
    )
    sub = p.add_subparsers(dest="command", required=True)
    d = sub.add_parser("derive", help="run the derivations; print results and the register")
    d.add_argument("--latex", action="store_true", help="print formulas as LaTeX")
    d.set_defaults(func=cmd_derive)
    e = sub.add_parser("evaluate", help="evaluate every derived quantity at one point")
    _add_gait_options(e)
    e.add_argument("--json", action="store_true", help="print one JSON object")
    e.add_argument(
        "--no-check",
        action="store_true",
        help="skip the existence conditions of STEP 4 (results may be meaningless)",
    )
    e.set_defaults(func=cmd_evaluate)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``wormsym`` console script."""
    parser = build_parser()
    ns = parser.parse_args(argv)
    func: Callable[[argparse.Namespace], int] = ns.func
    try:
        return func(ns)
    except ParameterError as exc:
        print(f"wormsym {ns.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
