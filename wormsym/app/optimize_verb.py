"""``wormsym optimize``: the parser and the command (:mod:`wormsym.app.cli` registers them)."""

from __future__ import annotations

import argparse
import json
import math
from fractions import Fraction
from typing import TYPE_CHECKING

from wormsym.app.options import JsonSchemaAction
from wormsym.model.labels import show_number
from wormsym.model.params import (
    COSTS,
    EXCURSIONS,
    GAIT_PARAMETERS,
    OBJECTIVES,
    ParameterError,
    as_number,
    parse_number,
)
from wormsym.verbs.schemas import GAP

if TYPE_CHECKING:
    from wormsym.verbs.optimize import OptimizeRequest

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
        "the same answer on every machine; default 200000, times (2/N)^3 for N > 2 blocks, "
        "4000 with springs or dampers, 6000 strokes for length actuators)",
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
    "sum_i f_fw_i / (2 T) or the N-block speed bound, or null with the reason (speed with "
    "springs or dampers). A crawler with springs, dampers or a frictionless block is "
    "searched on the closed-form route and its answer confirmed by solve_ivp (exact: "
    "false). A model of length actuators (kind = 'length') has its strokes searched "
    "instead: E_k <= L_k, --rate-max required for speed (bound: the proved rate-limit "
    "bound), --f-u an optional force limit.\n\n"
    f"gap (--json, the text's 'within x %'): the {GAP}; null with --model where no bound "
    "is proved."
)
#: commands shown under ``example:`` in the verb's help (each runs as shown)
EXAMPLES = (
    "wormsym optimize --problem energy --T 10 --f-bw 1 --f-fw 1/10 --f-u 5 --L 45 --fast",
    "wormsym optimize --model inchworm --problem energy --L 1 --fast --json",
    "wormsym optimize --model two-anchor --problem speed --L 1/2 --rate-max 1 --fast --json",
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
    o.add_argument(
        "--cost",
        choices=COSTS,
        default="net",
        help="the work the energy problem charges per distance, W / (T X) with W half of: "
        "the actuator's net signed work (default, the paper's P_u), its positive part "
        "(nothing recovered while braking) or its absolute value; the floor f_fw / T "
        "bounds all three",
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
    o.add_argument(
        "--rate-max",
        metavar="X",
        help="with --model of length actuators: the rate limit |d_k'| <= X (one or X,Y,... "
        "per actuator; required for --problem speed, whose V is unbounded without it); "
        "there --L is the most excursion E_k <= L_k and --f-u an optional limit on the "
        "actuator force (strokes of the rates form only)",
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


def _number_list(option: str, text: str) -> tuple[Fraction, ...]:
    """``X`` or ``X,Y,...`` as numbers (:func:`parse_number`)."""
    return tuple(parse_number(option, t.strip()) for t in str(text).split(","))


def optimize_request(ns: argparse.Namespace) -> OptimizeRequest:
    """``wormsym optimize``'s options as the typed request (both paths).

    A :class:`~wormsym.verbs.optimize.OptimizeRequest`.
    """
    from wormsym.verbs.optimize import OptimizeRequest  # SciPy: loaded by the verb only

    model = getattr(ns, "model", None)
    # the constants: exact numbers (wider than a double: checked by the verb)
    numbers = {k: None if getattr(ns, k) is None else as_number(k, getattr(ns, k))
               for k in CONSTANTS if model is None or k in MODEL_REPLACES}  # fmt: skip
    if model is not None:  # f_u and L: one value or one per actuator
        for k in ("f_u", "L"):
            text = getattr(ns, k)
            numbers[k] = None if text is None else _number_list(f"--{k.replace('_', '-')}", text)
    rate = getattr(ns, "rate_max", None)
    rate_max = None if rate is None else _number_list("--rate-max", rate)
    if getattr(ns, "budget", None) is not None:
        raise ParameterError(f"--budget {MODEL_SETTINGS['budget'][1]}")
    given = {k: getattr(ns, k, None) for k in MODEL_SETTINGS if k != "budget"}
    settings = {k: parse_number("--" + k, str(v)) for k, v in given.items() if v is not None}
    return OptimizeRequest(
        ns.problem, ns.excursion, **numbers, model=model, settings=settings or None,
        fast=ns.fast, cost=getattr(ns, "cost", "net"), rate_max=rate_max,
    )  # fmt: skip


def optimize_json(ns: argparse.Namespace) -> dict:
    """The object ``wormsym optimize --json`` prints, without progress."""
    return optimize_request(ns).run().as_json()


def compute(ns: argparse.Namespace):
    """The result of ``wormsym optimize`` (``--model``: the N-block search's).

    An ``OptimizeResult``, or with ``--model`` a ``CrawlerOptimum``.
    """
    return optimize_request(ns).run(progress=not ns.quiet)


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
            print(f"{k:22s} {show_number(v)}")
        print(f"necessary conditions: not checked ({out['necessary_conditions']['reason']})")
        T = out["T"]
        if "stroke_pieces" in out:  # a model of length actuators: the strokes found
            for a in out["actuators"]:
                print(
                    f"actuator {a['actuator']} (blocks {a['blocks'][0]}, {a['blocks'][1]}): "
                    f"{a['form']} stroke, E = {a['E']:.12g} <= L = {a['L']:.12g}, max |rate| = "
                    f"{a['rate_max']:.12g}, force in [{a['force_min']:.6g}, "
                    f"{a['force_max']:.6g}] and {a['impulses']} impulse(s), W = {a['W']:.12g}"
                )
                rows = a["points"] if a["form"] == "points" else a["rates"]
                print(f"  [t, {'d' if a['form'] == 'points' else 'rate'}]:")
                for t, y in rows:
                    print(f"  {_fixed(t, PRINT_REL * T)}  {y:.12g}")
            return
        for a in out["actuators"]:
            print(
                f"actuator {a['actuator']} (blocks {a['blocks'][0]}, {a['blocks'][1]}): "
                f"E = {a['E']:.12g}, L = {a['L']:.12g}, f_u = {a['f_u']:.12g}, W = {a['W']:.12g}, "
                f"W_positive = {a['W_positive']:.12g}, W_absolute = {a['W_absolute']:.12g}"
            )
            for d, f in a["segments"]:
                print(f"  {segment_text(d, f, T=T, f_u=a['f_u'])}")
        return
    print(res.words)
    for k, v in out.items():
        if k in ("segments", "necessary_conditions") or (k == "paper_class_reason" and v is None):
            continue
        print(f"{k:22s} {show_number(v)}")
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
