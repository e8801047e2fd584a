"""``wormsym`` command line: thin wrappers around the package.

Every error the user can cause (a bad number, infeasible parameters) is reported
as one line on stderr with exit status 2, never as a traceback.
"""

from __future__ import annotations

import argparse
import json
import re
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
    if isinstance(x, float):
        return f"{x:.15g}"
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


def _numeric_values(p: GaitParameters, strict: bool) -> dict[str, object]:
    from . import numeric
    from .labels import unattainable_message

    values: dict[str, object] = numeric.evaluate_point(
        **{k: float(v) for k, v in p.as_dict().items()}
    )
    if strict and not values["L_attainable"]:
        raise ParameterError(
            unattainable_message(float(p.L), values["E_min"], values["E_max"])  # type: ignore[arg-type]
        )
    return values


def cmd_evaluate(ns: argparse.Namespace) -> int:
    """Evaluate every derived quantity at one parameter point."""
    p = _gait(ns)
    if ns.exact:
        from .exact import evaluate

        values = evaluate(p, check=not ns.no_check, strict=ns.strict)
    elif ns.no_check:
        raise ParameterError("--no-check needs --exact (the numeric evaluators always check)")
    else:
        values = _numeric_values(p, ns.strict)
    if ns.json:
        print(json.dumps({k: _json_value(v) for k, v in values.items()}, indent=2))
    else:
        width = max(map(len, values))
        for k, v in values.items():
            print(f"{k:{width}s}  {_fmt(v)}")
    return 0


def cmd_simulate(ns: argparse.Namespace) -> int:
    """Build the gait's force over one period from the derived values and simulate it."""
    from .design import half_period_arcs, period_force
    from .exact import evaluate
    from .simulate import simulate
    from .simulate.result import summary

    p = _gait(ns)
    values = evaluate(p, check=not ns.no_check, strict=ns.strict)
    arcs = half_period_arcs(values, p.as_dict(), kind=ns.design)
    meets_L = ns.design == "optimal" and bool(values["L_attainable"])
    if ns.design == "optimal" and not meets_L:
        print(
            f"wormsym simulate: note: L = {float(p.L):.12g} is not attainable "
            f"(E in [{float(values['E_min']):.12g}, {float(values['E_max']):.12g}]); "
            "H and I are constant, so E(T) != L",
            file=sys.stderr,
        )
    force = period_force(arcs, p.T)
    y0 = (0.0, 0.0, float(p.u1 - p.v1), float(p.u1 + p.v1))
    result = simulate((p.f_fw, p.f_bw), force, y0, periods=1, method=ns.method, rtol=ns.rtol)
    out = summary(result, float(p.T))
    out["force"] = [{"start": float(a), "end": float(b), "F": float(F)} for a, b, F in arcs]
    out["design"] = ns.design
    out["L_attainable"] = bool(values["L_attainable"])
    out["H_I"] = "meet E(T) = L" if meets_L else "constant"
    out["P_u"] = out["W"] / (float(p.T) * out["X"])
    if ns.json:
        print(json.dumps(out, indent=2))
    else:
        for k, v in out.items():
            if k in ("modes", "force"):
                continue
            print(f"{k:24s} {v}")
        print("modes (case, start, end):")
        for m in out["modes"]:
            print(f"  {m['case']!s:5s} {m['start']:.12g}  {m['end']:.12g}")
        print("force on [0, T/2) (F = |f|; f(t + T/2) = -f(t)):")
        for a in out["force"]:
            print(f"  [{a['start']:.12g}, {a['end']:.12g})  F = {a['F']:.12g}")
    return 0


def cmd_export(ns: argparse.Namespace) -> int:
    """Write the formulas as code in one language."""
    from .export import export

    for path in export(ns.lang, ns.out):
        print(path)
    return 0


def cmd_reproduce(ns: argparse.Namespace) -> int:
    """Reproduce the paper's Simulations section: figures and the results table."""
    from .reproduce import reproduce

    for path in reproduce(ns.out):
        print(path)
    return 0


def cmd_book(ns: argparse.Namespace) -> int:
    """Build the Jupyter Book and the reproduction report; print where to open them."""
    from .book import BuildError, build

    try:
        paths = build(pdf=ns.pdf, report=not ns.no_report)
    except BuildError as exc:
        print(f"wormsym book: error: {exc}", file=sys.stderr)
        return 1
    print(f"book: open {paths[0]}")
    for p in paths[1:]:
        print(f"also: {p}")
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
        "--exact",
        action="store_true",
        help="exact rational evaluation with SymPy (slower start); default: generated numpy",
    )
    e.add_argument(
        "--strict",
        action="store_true",
        help="an unattainable L (E(T) = L impossible) is an error",
    )
    e.add_argument(
        "--no-check",
        action="store_true",
        help="with --exact: skip the existence conditions of STEP 4 (results may be meaningless)",
    )
    e.set_defaults(func=cmd_evaluate)
    sm = sub.add_parser("simulate", help="simulate one period of the gait's force")
    _add_gait_options(sm)
    sm.add_argument("--json", action="store_true", help="print one JSON object")
    sm.add_argument(
        "--method",
        choices=("exact", "ivp"),
        default="exact",
        help="exact event-driven route (default) or solve_ivp",
    )
    sm.add_argument("--rtol", type=float, default=1e-10, help="solve_ivp tolerance")
    sm.add_argument(
        "--design",
        choices=("optimal", "constant"),
        default="optimal",
        help="optimal (default): bang-bang G, and H, I meeting E(T) = L when L is "
        "attainable; constant: constant pieces",
    )
    sm.add_argument(
        "--strict",
        action="store_true",
        help="an unattainable L (E(T) = L impossible) is an error",
    )
    sm.add_argument("--no-check", action="store_true", help="skip the STEP 4 conditions")
    sm.set_defaults(func=cmd_simulate)
    x = sub.add_parser("export", help="write the formulas as code (SymPy printers)")
    x.add_argument(
        "--lang",
        required=True,
        choices=("python", "c", "fortran", "julia", "octave", "javascript", "latex", "json"),
    )
    x.add_argument("--out", required=True, help="output folder (created)")
    x.set_defaults(func=cmd_export)
    r = sub.add_parser("reproduce", help="the paper's Simulations section: figures, results")
    r.add_argument("--out", default="build/reproduce", help="output folder (default %(default)s)")
    r.set_defaults(func=cmd_reproduce)
    bk = sub.add_parser("book", help="build the Jupyter Book (HTML; --pdf for the PDF)")
    bk.add_argument("--pdf", action="store_true", help="also build the PDF (needs TeX Live)")
    bk.add_argument(
        "--no-report",
        action="store_true",
        help="skip the standalone HTML report of the reproduction",
    )
    bk.set_defaults(func=cmd_book)
    from .optimize.command import add_parser as add_optimize

    add_optimize(sub)
    return p


def _join_negative_values(argv: Sequence[str]) -> list[str]:
    """``--v1 -7/2`` -> ``--v1=-7/2`` (argparse would take ``-7/2`` for an option)."""
    out: list[str] = []
    it = iter(range(len(argv)))
    for i in it:
        a = argv[i]
        nxt = argv[i + 1] if i + 1 < len(argv) else ""
        if a.startswith("--") and "=" not in a and re.match(r"^-[0-9.]", nxt):
            out.append(f"{a}={nxt}")
            next(it, None)
        else:
            out.append(a)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``wormsym`` console script."""
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    ns = parser.parse_args(_join_negative_values(argv))
    func: Callable[[argparse.Namespace], int] = ns.func
    try:
        return func(ns)
    except ParameterError as exc:
        print(f"wormsym {ns.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
