"""``wormsym optimize``: the parser and the command (:mod:`wormsym.app.cli` registers them)."""

from __future__ import annotations

import argparse
import json
import math
from typing import TYPE_CHECKING

from wormsym.app.schemas import GAP, JsonSchemaAction
from wormsym.model.params import (
    EXCURSIONS,
    GAIT_PARAMETERS,
    OBJECTIVES,
    ParameterError,
    as_number,
)

if TYPE_CHECKING:
    from wormsym.optimize.core import OptimizeResult

#: the constants of the two-block search: the first five rows of the one parameter table,
#: :data:`wormsym.model.params.GAIT_PARAMETERS` (``T, f_bw, f_fw, f_u, L``)
CONSTANT_PARAMETERS = GAIT_PARAMETERS[:5]
#: their names (the options' ``dest``), in the table's order
CONSTANTS: tuple[str, ...] = tuple(p.name for p in CONSTANT_PARAMETERS)


#: the options of the two-block path that a model file replaces
MODEL_REPLACES = ("T", "f_bw", "f_fw")
#: ``--model`` search settings: (option, default, text)
MODEL_SETTINGS = {
    "segments": ("4", "with --model: K common force segments per period (default 4)"),
    "starts": ("3", "with --model: random starts besides the travelling wave (default 3)"),
    "seed": ("0", "with --model: seed of the random starts (default 0)"),
    "evaluations": (
        "200000",
        "with --model: the most float simulations of the search, a count (not seconds: "
        "the same answer on every machine; default 200000)",
    ),
    "budget": (None, "retired (it was seconds): give --evaluations N, a count of simulations"),
}


#: the verb's line in ``wormsym --help`` and the first line of ``wormsym optimize --help``
SUMMARY = "search periodic forces for the best gait; report it beside a proved bound"
#: the rest of the verb's description
DETAILS = (
    "Search the T-periodic forces |f| <= f_u (m = 1, 2, ... strokes per period) for the "
    "gait of least P_u (energy) or greatest V (speed), simulate it exactly, and report it "
    "beside a bound proved for every admissible force. status is 'optimal' only where "
    "the gap to the bound is closed (<= 1e-9); otherwise 'best_found'. With --model "
    "FILE: an N-block crawler (its blocks, friction and period from the file), every "
    "excursion E_k = L_k, forces |f_k| <= f_u,k; the bound is the proved energy floor "
    "sum_i f_fw_i / (2 T), or null with the reason.\n\n"
    f"gap (--json, the text's 'within x %'): the {GAP}; null with --model where no bound "
    "is proved."
)
#: commands shown under ``example:`` in the verb's help (each runs as shown)
EXAMPLES = (
    "wormsym optimize --problem energy --T 10 --f-bw 1 --f-fw 1/10 --f-u 5 --L 45 --fast",
    "wormsym optimize --model inchworm --problem energy --L 1 --fast --json",
)


def add_options(o: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """Add the options of ``wormsym optimize`` to its parser ``o``.

    :mod:`wormsym.app.cli` registers the verb; the constants' options are the first rows of
    :data:`wormsym.model.params.GAIT_PARAMETERS` (:data:`CONSTANT_PARAMETERS`).
    """
    o.add_argument(
        "--problem",
        choices=OBJECTIVES,
        required=True,
        help="energy: minimise P_u; speed: maximise V",
    )
    o.add_argument(
        "--excursion",
        choices=EXCURSIONS,
        default="equal",
        help="E(T) = L (default) or E(T) <= L",
    )
    for param in CONSTANT_PARAMETERS:
        name, text = param.name, param.help
        extra = ""
        if name == "f_u":
            extra = (
                "; with --model one for all actuators or a list X,Y,... (default: each "
                "actuator's largest |force| in the file)"
            )
        elif name == "L":
            extra = "; with --model one for all actuators or a list X,Y,..."
        elif name in MODEL_REPLACES:
            extra = " (with --model: from the file instead)"
        o.add_argument(param.option, dest=name, metavar="X", help=text + extra)
    o.add_argument(
        "--model",
        metavar="FILE",
        help="optimise an N-block crawler instead: a TOML model file or a built-in name "
        "(wormsym models lists them); its own forces are ignored",
    )
    for name, (_default, text) in MODEL_SETTINGS.items():
        o.add_argument("--" + name, metavar="N", default=None, help=text)
    o.add_argument(
        "--fast",
        action="store_true",
        help="no local search (< 5 s; the bound is the same); with --model: one start only",
    )
    o.add_argument(
        "--json",
        action="store_true",
        help="print one JSON object (progress still goes to stderr; --quiet silences it). "
        "status: 'optimal' or 'best_found'; value: the gait's P_u or V; bound: the proved "
        "bound (null with bound_reason where none is proved); gap: relative to the bound, "
        "|value - bound| / |bound| (0 when optimal); wormsym optimize --json-schema "
        "describes every key",
    )
    o.add_argument("--json-schema", action=JsonSchemaAction)
    o.add_argument("--quiet", action="store_true", help="no progress on stderr")
    o.set_defaults(func=run)
    return o


def _missing(ns: argparse.Namespace, names) -> list[str]:
    return ["--" + k.replace("_", "-") for k in names if getattr(ns, k, None) is None]


def optimize_result(
    ns: argparse.Namespace, progress: bool = True
) -> tuple[OptimizeResult, dict[str, float]]:
    """``wormsym optimize``'s two-block computation: the result and the constants as floats.

    The one code path of :func:`run` and ``wormsym sweep optimize``. Progress goes to
    stderr unless ``--quiet`` or ``progress=False`` (a sweep's point).
    """
    from wormsym.model.params import Constants
    from wormsym.optimize.core import optimize
    from wormsym.optimize.problem import Problem

    if getattr(ns, "model", None) is not None:
        raise ParameterError("--model is the N-block path (optimize_model)")
    given = ["--" + k for k in MODEL_SETTINGS if getattr(ns, k, None) is not None]
    if given:
        verb = "needs" if len(given) == 1 else "need"
        raise ParameterError(f"{' '.join(given)} {verb} --model (the N-block search)")
    missing = _missing(ns, CONSTANTS)
    if missing:
        raise ParameterError(
            f"the constants {' '.join(missing)} are required (or give --model FILE)"
        )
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
        Problem(ns.problem, ns.excursion, Constants(**vals)),
        fast=ns.fast,
        progress=progress and not ns.quiet,
    )
    return res, vals


def _floats(option: str, text: str, count: int) -> list[float]:
    """``X`` or ``X,Y,...`` (``count`` of them): positive finite numbers."""
    from wormsym.model.params import parse_number

    parts = [t.strip() for t in str(text).split(",")]
    if len(parts) not in (1, count):
        raise ParameterError(
            f"{option} takes one value or {count} (one per actuator), got {len(parts)}"
        )
    out = []
    for t in parts:
        x = float(parse_number(option, t))
        if not (math.isfinite(x) and x > 0):
            raise ParameterError(f"{option} must be > 0, got {t}")
        out.append(x)
    return out * count if len(out) == 1 else out


def _setting(ns: argparse.Namespace, name: str, lo: float, hi: float, integer: bool) -> float:
    from wormsym.model.params import parse_number

    text = getattr(ns, name)
    if text is None:
        text = MODEL_SETTINGS[name][0]
    x = parse_number("--" + name, str(text))
    if integer and x.denominator != 1:
        raise ParameterError(f"--{name} must be an integer, got {text}")
    if not lo <= x <= hi:
        raise ParameterError(f"--{name} must be in [{lo:g}, {hi:g}], got {text}")
    return int(x) if integer else float(x)


def optimize_model(ns: argparse.Namespace, progress: bool = True):
    """``wormsym optimize --model FILE``: the N-block search, re-simulated exactly.

    Progress goes to stderr unless ``--quiet`` or ``progress=False``.

    Returns
    -------
    wormsym.optimize.chain_search.CrawlerOptimum
    """
    from wormsym.model.crawler import load_model
    from wormsym.optimize.chain_search import solve_crawler

    wrong = ["--" + k.replace("_", "-") for k in MODEL_REPLACES if getattr(ns, k) is not None]
    if wrong:
        raise ParameterError(f"--model gives the period and the friction; drop {' '.join(wrong)}")
    if ns.excursion != "equal":
        raise ParameterError("--model searches E_k = L_k only (drop --excursion at-most)")
    if ns.L is None:
        raise ParameterError("--model needs --L X (or one per actuator: --L X,Y,...)")
    model = load_model(ns.model)
    nv = model.n - 1
    L = _floats("--L", ns.L, nv)
    if ns.f_u is None:
        f_u = [float(max(abs(f) for _, f in a.segments)) for a in model.actuators]
        zero = [k for k, x in enumerate(f_u) if not x > 0]
        if zero:
            raise ParameterError(
                f"actuator {zero[0]} of {model.name!r} has no force in the file to take its "
                "bound from; give --f-u X"
            )
    else:
        f_u = _floats("--f-u", ns.f_u, nv)
    K = _setting(ns, "segments", 2, 40, True)
    starts = _setting(ns, "starts", 0, 100, True)
    seed = _setting(ns, "seed", 0, 2**32 - 1, True)
    if ns.budget is not None:
        raise ParameterError(f"--budget {MODEL_SETTINGS['budget'][1]}")
    evaluations = _setting(ns, "evaluations", 1, 10**9, True)
    if ns.fast:
        starts = 0
    return solve_crawler(
        model,
        ns.problem,
        f_u,
        L,
        K=K,
        n_random=starts,
        seed=seed,
        evaluations=evaluations,
        progress=progress and not ns.quiet,
    )


def optimize_json(ns: argparse.Namespace) -> dict:
    """The object ``wormsym optimize --json`` prints, without progress (a sweep's point)."""
    if getattr(ns, "model", None) is not None:
        return optimize_model(ns, progress=False).as_json()
    return optimize_result(ns, progress=False)[0].as_json()


def compute(ns: argparse.Namespace):
    """The result of ``wormsym optimize`` (``--model``: the N-block search's).

    An ``OptimizeResult``, or with ``--model`` a ``CrawlerOptimum``.
    """
    if ns.model is not None:
        return optimize_model(ns)
    return optimize_result(ns)[0]


def show(ns: argparse.Namespace, res) -> None:
    """Print the result of :func:`compute` (text, or ``--json``)."""
    out = res.as_json()
    if ns.json:
        print(json.dumps(out, indent=2))
        return
    if ns.model is not None:
        if res.status == "optimal":
            print("optimal: the value meets the proved bound (gap <= 1e-9)")
        elif res.bound is None:
            print(f"best gait found (no proved bound: {res.bound_reason})")
        else:
            print(f"best gait found, within {100 * res.gap:.3g} % of a proved bound")
        for k, v in out.items():
            if k in ("actuators", "necessary_conditions") or (k == "bound_reason" and v is None):
                continue
            print(f"{k:20s} {show_value(v)}")
        print(f"necessary conditions: not checked ({out['necessary_conditions']['reason']})")
        T = out["T"]
        for a in out["actuators"]:
            print(
                f"actuator {a['actuator']} (blocks {a['blocks'][0]}, {a['blocks'][1]}): "
                f"E = {a['E']:.12g}, L = {a['L']:.12g}, f_u = {a['f_u']:.12g}, W = {a['W']:.12g}"
            )
            for d, f in a["segments"]:
                print(f"  {segment_text(d, f, T=T, f_u=a['f_u'])}")
        return
    print(res.words)
    for k, v in out.items():
        if k in ("segments", "necessary_conditions") or (k == "paper_class_reason" and v is None):
            continue
        print(f"{k:20s} {show_value(v)}")
    if res.necessary is not None:
        print(res.necessary.words)
    print("force over one period ([duration, force]):")
    p = res.problem
    for d, f in out["segments"]:
        print(f"  {segment_text(d, f, T=p.T, f_u=p.f_u)}")


def run(ns: argparse.Namespace) -> int:
    """Run ``wormsym optimize``; ParameterError propagates (the CLI prints one line, exit 2)."""
    show(ns, compute(ns))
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
