"""``wormsym`` command line: thin wrappers around the package.

The error contract (tested by ``tests/app/test_cli_properties.py``):

- every error the user can cause (a bad number, infeasible parameters, a bad output
  folder, a usage error) is one line on stderr, ``wormsym <command>: error: ...``,
  naming the parameter or path and the rule, with exit status 2 -- never a traceback,
  a usage dump, a silent NaN or a hang;
- numbers are ASCII decimals or fractions (``9/4``, ``-7/2``, ``2.5e-3``) within the
  range of a double (zero, or ``2.2e-308 <= |x| <= 1.8e308``);
- ``--json`` prints finite numbers only (``allow_nan=False``); a value that is not
  finite is an error naming it;
- a closed pipe (``wormsym evaluate --json | head -3``) ends quietly, exit 141;
- a closed stdout (``>&-``, refused before any work) or a full one (``> /dev/full``) is
  one line, exit 2; Ctrl-C at any moment is one line ``interrupted``, exit 130, and
  SIGTERM one line ``terminated``, exit 143; valid input for which no admissible gait
  was found is one line, exit 3 (:data:`EXIT_NO_GAIT`);
- a RuntimeWarning is never shown: it is an internal error. An internal error (a bug,
  not a bad input) is one line ``internal error: ...`` naming the command to reproduce
  it, with exit 1 (``WORMSYM_TRACEBACK=1`` shows the traceback).
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import io
import json
import os
import re
import sys
import textwrap
import typing
import warnings
from collections.abc import Callable, Sequence
from fractions import Fraction

import wormsym
from wormsym.app import optimize_verb
from wormsym.app.interrupt import (
    EXIT_INTERRUPT,
    EXIT_TERMINATED,
    Terminated,
    interrupt_in,
    redelivered,
)
from wormsym.app.options import JsonSchemaAction
from wormsym.model import crawler
from wormsym.model.crawler import builtin_models, load_model
from wormsym.model.labels import NEED_ATTAINABLE_L, NO_GAIT, show_number
from wormsym.model.params import (
    ARITHMETICS,
    GAIT_NAMES,
    GAIT_PARAMETERS,
    ROUTE_WORDS,
    ROUTES,
    NoGaitFoundError,
    ParameterError,
    parse_number,
    shorten,
)
from wormsym.verbs.evaluate import EvaluateRequest, evaluate_json, finite
from wormsym.verbs.outdir import output_folder, write_file
from wormsym.verbs.processes import end_children

if typing.TYPE_CHECKING:
    from wormsym.verbs.simulate import CrawlerRun, SimulateRequest
    from wormsym.verbs.sweep import Plan

GAIT_OPTIONS = GAIT_NAMES  # the one parameter table, wormsym.model.params.GAIT_PARAMETERS
GAIT_HELP = {p.name: p.help for p in GAIT_PARAMETERS}


def _add_gait_options(p: argparse.ArgumentParser, required: bool = True) -> None:
    g = p.add_argument_group("gait parameters (numbers or fractions such as 9/4)")
    for name in GAIT_OPTIONS:
        g.add_argument(
            "--" + name.replace("_", "-"),
            dest=name,
            required=required,
            metavar="X",
            help=GAIT_HELP[name],
        )


def _option(name: str) -> str:
    return "--" + name.replace("_", "-")


def _numbers(ns: argparse.Namespace, names: Sequence[str] = GAIT_OPTIONS) -> dict:
    """The numbers given for ``names`` (parsed, :func:`parse_number`; None: not given)."""
    return {
        k: None if getattr(ns, k) is None else parse_number(_option(k), getattr(ns, k))
        for k in names
    }


def _fmt(x: object) -> str:
    if isinstance(x, float):
        return show_number(x, 15)
    if isinstance(x, Fraction):
        exact = f"{x}"
        suffix = "" if x.denominator == 1 or len(exact) > 60 else f"  (= {exact})"
        return show_number(x, 15) + suffix
    return str(x)


def _print_json(values: dict[str, object], hint: str = "") -> None:
    """One JSON object of finite numbers (``allow_nan=False``)."""
    print(json.dumps(finite("", values, hint), indent=2, allow_nan=False))


def _progress(ns: argparse.Namespace) -> Callable[[str], None] | None:
    """One line per step on stderr, ``wormsym VERB: [k/n] what``; None with ``--quiet``.

    Standard output is untouched (the results, or the ``--json`` object, stay alone there).
    """
    if ns.quiet:
        return None

    def say(what: str) -> None:
        _say(f"wormsym {ns.command}: {what}")

    return say


def cmd_derive(ns: argparse.Namespace) -> int:
    """Run every derivation and print the results and the equation register."""
    from wormsym.verbs import report

    if ns.json:
        _print_json(report.derivation_data(progress=_progress(ns)))
        return 0
    print(report.derivation_report(latex=ns.latex, progress=_progress(ns)))
    return 0


def evaluate_request(ns: argparse.Namespace) -> EvaluateRequest:
    """``wormsym evaluate``'s options as the typed request.

    A :class:`~wormsym.verbs.evaluate.EvaluateRequest`.
    """
    return EvaluateRequest(
        **_numbers(ns),
        arithmetic=ns.arithmetic or "float",
        check=not ns.no_check,
        strict=ns.strict,
        ranges=ns.ranges,
    )


def cmd_evaluate(ns: argparse.Namespace) -> int:
    """Evaluate every derived quantity at one parameter point (or, --ranges, the intervals)."""
    res = evaluate_request(ns).run()
    if ns.json:
        print(json.dumps(res.as_json(), indent=2, allow_nan=False))
    elif res.ranges is not None:
        print(ranges_table(res.ranges, res.violations))
    else:
        print(evaluate_table(res.values))
    if res.warnings:
        sys.stdout.flush()  # the output first; a closed pipe ends here, quietly
    for w in res.warnings:
        print(f"wormsym evaluate: warning: {w}", file=sys.stderr)
    return 0


def evaluate_table(values: dict[str, object]) -> str:
    """The human-readable table of ``wormsym evaluate``: one ``name  value`` per line.

    Where ``L`` is not attainable (``L_attainable`` false) the quantities of the gait with
    E(T) = L (:data:`wormsym.model.labels.NEED_ATTAINABLE_L`) are marked as values of no
    gait.
    """
    width = max(map(len, values))
    no_gait = values.get("L_attainable") is False
    lines = []
    for k, v in values.items():
        mark = f"  ({NO_GAIT})" if no_gait and k in NEED_ATTAINABLE_L else ""
        lines.append(f"{k:{width}s}  {_fmt(v)}{mark}")
    return "\n".join(lines)


def ranges_table(ranges: dict, violations: list[str]) -> str:
    """``wormsym evaluate --ranges``: each free parameter's interval, one line each.

    ``ranges`` maps a name to its :class:`wormsym.numeric.ParameterRange`; the intervals
    are exact (shown to 12 digits, and as fractions where they are short), each with the
    others fixed at their values; a parameter's ``given`` ones move its interval.
    """
    rows = [("name", "value", "admissible interval", "given", "status")]
    exact = []
    for k, r in ranges.items():
        iv = ("empty " if r.empty else "") + r.interval()
        if r.inside:
            status = "inside" if k != "L" else "attainable"
        else:
            which = r.lo_name or "0" if r.side == "lo" else r.hi_name
            status = ("beyond " if r.side == "hi" else "below ") + which
            if k == "L":
                status = f"not attainable ({status})"
        if r.assumes:
            status += f"; assumes {', '.join(r.assumes)} (outside)"
        rows.append((k, show_number(r.value), iv, ", ".join(r.given) or "-", status))
        lo, hi = str(r.lo), str(r.hi)
        if max(len(lo), len(hi)) <= 24 and (r.lo.denominator > 1 or r.hi.denominator > 1):
            exact.append(f"{k} {'(' if r.lo_open else '['}{lo}, {hi}{')' if r.hi_open else ']'}")
    widths = [max(len(row[i]) for row in rows) for i in range(4)]
    lines = ["  ".join(c.ljust(w) for c, w in zip(row[:4], widths, strict=True)) + "  " + row[4]
             for row in rows]  # fmt: skip
    if exact:
        lines.append("exact: " + "; ".join(exact))
    lines.append(
        "each interval holds with the others at their values (STEP 4; L: [E_min, E_max], "
        "eqn_excursion_compute_final_L); moving a parameter moves the intervals given it"
    )
    lines.append(
        f"{len(violations)} condition{'s are' if len(violations) != 1 else ' is'} violated"
        + (": " + "; ".join(violations) if violations else "")
        if violations
        else "feasible: every condition of STEP 4 holds"
    )
    return "\n".join(lines)


def simulate_request(ns: argparse.Namespace) -> SimulateRequest:
    """``wormsym simulate``'s two-block options as the typed request.

    A ``wormsym.verbs.simulate.SimulateRequest``.
    """
    from wormsym.verbs.simulate import DEFAULT_ROUTE, SimulateRequest  # the verb loads SciPy

    return SimulateRequest(
        **_numbers(ns),
        design=ns.design,
        route=ns.route or DEFAULT_ROUTE,
        rtol=parse_number("--rtol", ns.rtol),
        check=not ns.no_check,
        strict=ns.strict,
        periods=ns.periods,
    )


def simulate_model_request(ns: argparse.Namespace):
    """``wormsym simulate --model``'s options as the typed request (a sweep's).

    A ``wormsym.verbs.simulate.SimulateModelRequest``; the gait options are refused.
    """
    from wormsym.verbs.simulate import DEFAULT_ROUTE, SimulateModelRequest

    given = [_option(k) for k in GAIT_OPTIONS if getattr(ns, k) is not None]
    if given:
        raise ParameterError(f"--model replaces the gait options; drop {' '.join(given)}")
    load_model(ns.model)  # a bad file: one line before any point
    return SimulateModelRequest(
        model=ns.model,
        periods=ns.periods,
        route=ns.route or DEFAULT_ROUTE,
        rtol=parse_number("--rtol", ns.rtol),
        digits=ns.digits,
    )


def _simulate_model(ns: argparse.Namespace) -> CrawlerRun:
    from wormsym.verbs.simulate import DEFAULT_ROUTE, checked_periods, simulate_crawler

    given = [_option(k) for k in GAIT_OPTIONS if getattr(ns, k) is not None]
    if given:
        raise ParameterError(f"--model replaces the gait options; drop {' '.join(given)}")
    for flag, bad in (
        ("--design", ns.design != "optimal"),
        ("--strict", ns.strict),
        ("--no-check", ns.no_check),
    ):
        if bad:
            raise ParameterError(f"{flag} does not apply to --model (the N-block routes)")
    periods = checked_periods(ns.periods)
    rtol = parse_number("--rtol", ns.rtol)
    route = ns.route or DEFAULT_ROUTE
    return simulate_crawler(load_model(ns.model), periods, route, rtol, ns.digits)


def cmd_simulate(ns: argparse.Namespace) -> int:
    """Build the gait's force over one period from the derived values and simulate it."""
    from wormsym.app import outputs
    from wormsym.display import motion

    dt = outputs.check_motion_options(ns)  # --plot, --animate, --trajectory: before any work
    if ns.model is not None:
        from wormsym.verbs.simulate import render_run

        mrun = _simulate_model(ns)
        print(render_run(mrun, ns.json))
        for line in mrun.warnings():
            print(f"wormsym simulate: warning: {line}", file=sys.stderr)
        outputs.write_motion_outputs(ns, lambda: motion.from_crawler_run(mrun), dt)
        return 0
    if ns.digits is not None:
        raise ParameterError("--digits needs --model and --route verified")
    res = simulate_request(ns).run()
    out = res.summary
    if ns.json:
        _print_json(out)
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
    outputs.write_motion_outputs(ns, lambda: motion.from_gait_run(res.run), dt)
    note = res.unattainable_note
    if note is not None:  # after the output: an error stays one line
        print(f"wormsym simulate: note: {note}", file=sys.stderr)
    return 0


def cmd_optimize(ns: argparse.Namespace) -> int:
    """``wormsym optimize``: the search (``wormsym.app.optimize_verb``), then its pictures."""
    from wormsym.app import outputs

    dt = outputs.check_motion_options(ns)  # --plot, --animate, --trajectory: before any work
    res = optimize_verb.compute(ns)
    optimize_verb.show(ns, res)
    outputs.write_optimize_outputs(ns, res, dt)
    return 0


def cmd_models(ns: argparse.Namespace) -> int:
    """List the built-in crawler models.

    ``--schema``: the model files' JSON Schema; ``--show NAME``: one model's TOML file, as
    it is; ``--json``: :func:`models_json`.
    """
    if ns.schema:
        from wormsym.model.schema import model_schema

        print(json.dumps(model_schema(), indent=2))
        return 0

    if ns.show is not None:
        path = crawler.builtin_path(ns.show)
        if path is None:
            raise ParameterError(
                f"--show {shorten(repr(ns.show))} is not a built-in model; the built-in models "
                f"are {', '.join(crawler.builtin_models())}"
            )
        sys.stdout.write(path.read_text(encoding="utf-8"))
        return 0
    if ns.json:
        _print_json({"models": models_json()})
        return 0
    print(crawler.models_listing())
    return 0


def models_json() -> list[dict[str, object]]:
    """The list ``models`` of ``wormsym models --json``.

    One object per built-in model: its name, description, numbers of blocks and
    actuators, and period.
    """
    out: list[dict[str, object]] = []
    for name, description in builtin_models().items():
        m = load_model(name)
        out.append(
            {
                "name": name,
                "description": description,
                "blocks": len(m.blocks),
                "actuators": len(m.actuators),
                "period": float(m.period),
            }
        )
    return out


def cmd_export_model(ns: argparse.Namespace) -> int:
    """Write a crawler model for another tool (``--mjcf``: MuJoCo's XML)."""
    from wormsym.app.outputs import check_output
    from wormsym.peers import mujoco_worm

    check_output(ns.mjcf, "--mjcf", ("xml",))
    setting = {"default": mujoco_worm.DEFAULT, "tight": mujoco_worm.TIGHT}[ns.setting]
    xml = mujoco_worm.crawler_xml(load_model(ns.model), setting)

    path = write_file(ns.mjcf, xml, "--mjcf")
    if ns.json:
        _print_json({"model": ns.model, "setting": ns.setting, "mjcf": str(path)})
    else:
        print(path)
    return 0


def cmd_export(ns: argparse.Namespace) -> int:
    """Write the formulas as code in one language."""
    from wormsym.app.outputs import write_export

    out = output_folder(ns.out)
    try:
        paths = write_export(ns.lang, out, what="--out", progress=_progress(ns))
    except OSError as exc:
        raise ParameterError(
            f"--out {ns.out!r}: cannot write {exc.filename or 'a file'} ({exc.strerror or exc})"
        ) from None
    if ns.json:
        _print_json({"lang": ns.lang, "out": str(out), "files": [str(p) for p in paths]})
        return 0
    for path in paths:
        print(path)
    return 0


def cmd_reproduce(ns: argparse.Namespace) -> int:
    """Reproduce the paper's Simulations section: figures and the results table."""
    from wormsym.app.reproduce import DEFAULT_OUT, run

    # checked before the computation; only the default's parents are created
    out = output_folder(DEFAULT_OUT if ns.out is None else ns.out, parents=ns.out is None)
    try:
        rep, paths = run(out, what="--out")
    except OSError as exc:
        raise ParameterError(
            f"--out {str(out)!r}: cannot write {exc.filename or 'a file'} ({exc.strerror or exc})"
        ) from None
    if ns.json:  # the files, and the table they hold (results.json)
        _print_json({"out": str(out), "files": list(paths), "results": rep.rows})
        return 0
    for path in paths:
        print(path)
    return 0


def cmd_book(ns: argparse.Namespace) -> int:
    """Build the Jupyter Book and the reproduction report; print where to open them."""
    from wormsym.app import extras

    extras.require("book", "wormsym book")
    try:
        from wormsym.verbs.book import MAX_JOBS, BuildError, build
    except ModuleNotFoundError as exc:  # a package the extra brings in, removed since
        raise extras.missing_module(exc, "book", "wormsym book") from exc

    text = str(ns.jobs).strip()
    if not (text.isascii() and text.isdigit() and 1 <= int(text) <= MAX_JOBS):
        raise ParameterError(
            f"--jobs must be an integer in [1, {MAX_JOBS}], got {shorten(repr(ns.jobs))}"
        )
    try:
        paths = build(pdf=ns.pdf, report=not ns.no_report, jobs=int(text))
    except ModuleNotFoundError as exc:
        raise extras.missing_module(exc, "book", "wormsym book") from exc
    except BuildError as exc:
        print(f"wormsym book: error: {exc}", file=sys.stderr)
        return 1
    print(f"book: open {paths[0]}")
    for p in paths[1:]:
        print(f"also: {p}")
    return 0


def _sweep_verb_ns(
    name: str, args: Sequence[str], numeric: Sequence[str]
) -> tuple[argparse.Namespace, argparse.ArgumentParser]:
    """The verb's namespace of a sweep's arguments (parsed once), and its parser.

    An option the verb does not have is named first (with every numeric option given,
    so that a missing one does not hide it).
    """
    parser = build_parser().verbs[name]
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err):
            _, extra = parser.parse_known_args([*(f"{_option(d)}=1" for d in numeric), *args])
            if extra:
                raise ParameterError(
                    f"{name} has no option {extra[0]!r} (see wormsym {name} --help)"
                )
            return parser.parse_args(list(args)), parser
    except SystemExit:
        msg = err.getvalue().strip().split("error: ", 1)[-1]
        raise ParameterError(msg.split(" (see ")[0] or f"bad options for {name}") from None


def _text(v: object) -> str:
    return ("true" if v else "false") if isinstance(v, bool) else str(v)


def sweep_plan(name: str, args: Sequence[str], points_file: str | None = None) -> Plan:
    """The plan of ``wormsym sweep NAME ARGS``: the verb's options parsed once.

    The numeric options (ranges, lists, or columns of ``points_file``) become the grid;
    the others the verb's typed request (:mod:`wormsym.verbs`), of which every point is a
    ``dataclasses.replace``.
    """
    from wormsym.app.sweep import MODEL_REFUSED, REFUSED
    from wormsym.verbs import optimize, simulate
    from wormsym.verbs.sweep import NUMERIC, Verb, plan, read_points_file

    args = [a for a in args if a not in ("-h", "--help")]
    on_model = name == "simulate" and any(a.partition("=")[0] == "--model" for a in args)
    key = "simulate-model" if on_model else name  # the sweep's verb (its table's name)
    numeric = NUMERIC[key]
    refused = MODEL_REFUSED if on_model else REFUSED[name]
    seen: set[str] = set()
    for a in args:
        opt = a.partition("=")[0]
        if opt == "--exact":  # its shorthand: one option
            opt = "--arithmetic" if name == "evaluate" else "--route"
        if opt in refused:
            path = "a model's simulation" if on_model else "the two-block path"
            raise ParameterError(f"{opt} is not swept (sweep {name} runs {path})")
        if opt.startswith("--") and opt in seen:
            raise ParameterError(f"{opt} is given twice")
        seen.add(opt)
    columns = [] if points_file is None else read_points_file(points_file, key)[0]
    holders = [f"{_option(d)}=1" for d in columns]  # the file's columns: given at each point
    ns, parser = _sweep_verb_ns(name, [*args, *holders], numeric)
    given = {}
    for d in numeric:
        default = parser.get_default(d)
        if getattr(ns, d) != default and d not in columns:
            given[d] = getattr(ns, d)
        setattr(ns, d, default)
    make, json_of = {
        "evaluate": (evaluate_request, evaluate_json),
        "simulate": (simulate_request, simulate.simulate_json),
        "optimize": (optimize_verb.optimize_request, optimize.optimize_json),
    }[name]
    if on_model:
        make, json_of = simulate_model_request, simulate.simulate_model_json
    request = make(ns)
    fields = dataclasses.fields(request)
    flags = {
        f.name: _text(getattr(request, f.name))
        for f in fields
        if f.name not in numeric and getattr(request, f.name) != f.default
    }
    return plan(Verb.of(key, request, json_of), given, flags, points_file)


def cmd_sweep(ns: argparse.Namespace) -> int:
    """Run a verb over a grid or a list of points (:mod:`wormsym.app.sweep`, loaded here).

    The sweep's own options may follow the verb: they are parsed out of its arguments here,
    and the rest are the verb's.
    """
    from wormsym.app.sweep import SweepOptions, run

    inner = _Parser(prog="wormsym sweep", allow_abbrev=False)
    add_sweep_options(inner)
    ns, rest = inner.parse_known_args(ns.verb_args, namespace=ns)
    opts = SweepOptions(**{f.name: getattr(ns, f.name) for f in dataclasses.fields(SweepOptions)})
    return run(opts, lambda points: sweep_plan(ns.verb, rest, points))


#: the verbs ``wormsym sweep`` runs
SWEEP_VERBS = ("evaluate", "simulate", "optimize")


def add_sweep_options(p: argparse.ArgumentParser) -> None:
    """The options of ``wormsym sweep`` itself (the verb's options follow the verb)."""
    p.add_argument("--out", metavar="FILE", help="the table: FILE.csv, or FILE.parquet (pyarrow)")
    p.add_argument(
        "--points",
        metavar="FILE.csv",
        help="run these points (one a row; columns = option names, such as L or f_bw) "
        "instead of the grid of the ranges and lists",
    )
    p.add_argument(
        "--workers",
        metavar="N",
        help="local processes (default: the number of cores; 1 runs in this process)",
    )
    p.add_argument(
        "--dask", action="store_true", help="with --workers N: a Dask LocalCluster of N workers"
    )
    p.add_argument(
        "--dask-local",
        metavar="N",
        help="a Dask LocalCluster of N workers (N and --workers at most the cores: capped, "
        "one line)",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="an existing Dask cluster's scheduler, [tcp|tls|ws|wss://]HOST:PORT (checked "
        "first; one that does not answer within 10 s is an error, exit 2)",
    )
    p.add_argument(
        "--plot",
        metavar="FILE",
        help="draw the map (.png, .svg, .pdf): a heat map for two swept options, lines for one",
    )
    p.add_argument(
        "--plot-value",
        metavar="KEY",
        help="the --json key drawn (default: P_u for evaluate, V for simulate, value for optimize)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar on stderr")


class _Parser(argparse.ArgumentParser):
    """argparse, with usage errors as one line (exit 2) instead of the usage text.

    An unknown option is reported by the verb it was given to (``wormsym simulate: error:
    unrecognized arguments: --x``), not by the top-level parser that collects it.
    """

    def error(self, message: str) -> typing.NoReturn:
        """Report a usage error as one line and exit 2."""
        message = " ".join(message.split())
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")

    #: verb name -> its parser (set by :func:`build_parser`)
    verbs: dict = {}

    def parse_args(self, args=None, namespace=None):  # noqa: D102
        ns, extra = self.parse_known_args(args, namespace)
        if extra:
            parser = self.verbs.get(getattr(ns, "command", None), self)
            parser.error(f"unrecognized arguments: {' '.join(extra)}")
        return ns


class _Help(argparse.HelpFormatter):
    """Help text: paragraphs wrapped to the terminal, indented lines (examples) as written."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:

        out: list[str] = []
        para: list[str] = []

        def flush() -> None:
            if para:
                out.append(textwrap.fill(" ".join(para), width, initial_indent=indent,
                                         subsequent_indent=indent))  # fmt: skip
                para.clear()

        for line in text.splitlines():
            if not line.strip():
                flush()
                out.append("")
            elif line.startswith("  "):
                flush()
                out.append(indent + line)
            else:
                para.append(line.strip())
        flush()
        return "\n".join(out)


class _Version(argparse.Action):
    """``--version``: the installed package's version, read only when asked for."""

    def __init__(self, option_strings: list[str], dest: str, **kwargs) -> None:
        super().__init__(option_strings, dest, nargs=0, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None) -> None:  # noqa: D102

        print(f"wormsym {wormsym.__version__}")
        parser.exit(0)


class _Route(argparse.Action):
    """``--route R`` (or ``--arithmetic A``) and its shorthand ``--exact``: one ``dest``.

    Both write it; a second, different value on one command line is a usage error, so the
    command line holds one, as one flag would.
    """

    def __call__(self, parser, namespace, values, option_string=None) -> None:  # noqa: D102
        value = self.const if self.nargs == 0 else values
        before = getattr(namespace, self.dest, None)
        if before is not None and before != value:
            given = option_string if self.nargs == 0 else f"{option_string} {value}"
            parser.error(
                f"{given} contradicts --{self.dest} {before} (--exact is its shorthand; give one)"
            )
        setattr(namespace, self.dest, value)


class _Replaced(argparse.Action):
    """A removed option: using it is one line naming its replacement, exit 2.

    Hidden from ``--help``; it stores nothing.
    """

    def __init__(self, option_strings: list[str], dest: str, replacement: str, **kwargs) -> None:
        kwargs.setdefault("nargs", 0)
        super().__init__(
            option_strings, argparse.SUPPRESS, default=argparse.SUPPRESS,
            help=argparse.SUPPRESS, **kwargs,
        )  # fmt: skip
        self.replacement = replacement

    def __call__(self, parser, namespace, values, option_string=None) -> None:  # noqa: D102
        parser.exit(
            2, f"{parser.prog}: error: {option_string} was replaced by {self.replacement}\n"
        )


def _verb(sub, name: str, summary: str, examples: Sequence[str], details: str = ""):
    """Add the verb ``name`` to ``sub``, with the help that explains it.

    ``summary`` is one line (the verb's line in ``wormsym --help`` and the first of
    ``wormsym NAME --help``), ``details`` the rest of the description, and ``examples``
    real commands shown under ``example:`` (each runs as shown; ``tests/app/test_cli.py``
    runs them).
    """
    description = summary[0].upper() + summary[1:] + "." + (f"\n\n{details}" if details else "")
    epilog = "example:\n" + "\n".join(f"  {e}" for e in examples) + "\n\n" + _EXIT_LINE
    return sub.add_parser(
        name, help=summary, description=description, epilog=epilog, formatter_class=_Help
    )


#: the exit statuses in one line, under every verb's example (``wormsym --help`` explains them)
_EXIT_LINE = (
    "exit status: 0 done, 1 a bug, 2 bad input, 3 no admissible gait found, 130 interrupted, "
    "141 output closed, 143 terminated (wormsym --help)"
)

#: the README's point where L = 32.261 is attainable (the evaluate guide's example)
_EXAMPLE_POINT = (
    "--T 10 --f-bw 1 --f-fw 1/10 --f-u 5 --L 32.261 --T1 1/3 --u1 17/4 --v1 -11/2 --Tmin 9/4"
)
#: the README's simulate point
_EXAMPLE_SIM = (
    "--T 10 --f-bw 1 --f-fw 1/10 --f-u 5 --L 28 --T1 10/33 --u1 15/4 --v1 -655/132 --Tmin 459/220"
)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``wormsym`` command."""
    p = _Parser(
        prog="wormsym",
        description="Verified, executable analysis of Hyun & Verriest's two-piece worm.",
        epilog="wormsym VERB --help explains a verb, with an example.\n\nexit status:\n"
        + "\n".join(f"  {code:<4d}{meaning}" for code, meaning in EXIT_CODES),
        formatter_class=_Help,
    )
    p.add_argument("--version", action=_Version, help="print the version and exit")
    sub = p.add_subparsers(dest="command", required=True, metavar="VERB", help="one of:")
    p.verbs = sub.choices
    d = _verb(
        sub,
        "derive",
        "run the derivations; print results and the register",
        ["wormsym derive --latex --quiet", "wormsym derive --json"],
        "Every derived result of the paper (SymPy), then the equation register: each labelled "
        "result with its status (agrees, erratum, ...). Progress on stderr, one line a step.",
    )
    d.add_argument("--latex", action="store_true", help="print formulas as LaTeX")
    d.add_argument(
        "--json",
        action="store_true",
        help="print one JSON object: results (section -> name -> sympy and latex text), "
        "register, register_counts, extensions",
    )
    d.add_argument("--quiet", action="store_true", help="no progress on stderr")
    d.add_argument("--json-schema", action=JsonSchemaAction)
    d.set_defaults(func=cmd_derive)
    e = _verb(
        sub,
        "evaluate",
        "evaluate every derived quantity at one point",
        [
            f"wormsym evaluate {_EXAMPLE_POINT}",
            f"wormsym evaluate {_EXAMPLE_POINT} --exact",
            f"wormsym evaluate {_EXAMPLE_POINT} --ranges",
        ],
        "The generated evaluators (no SymPy: a light start) at one gait point, in floats with "
        "an error bound or in exact rational arithmetic. An infeasible point is one error "
        "naming every violated condition; --ranges gives each parameter's interval.",
    )
    _add_gait_options(e)
    e.add_argument("--json", action="store_true", help="print one JSON object")
    e.add_argument("--json-schema", action=JsonSchemaAction)
    e.add_argument(
        "--arithmetic",
        action=_Route,
        choices=ARITHMETICS,
        help="float (default): the numpy evaluators, checked against an error bound; "
        "rational: exact rational arithmetic (the generated Fraction evaluators)",
    )
    e.add_argument(
        "--exact",
        action=_Route,
        nargs=0,
        const="rational",
        dest="arithmetic",
        help="shorthand for --arithmetic rational",
    )
    e.add_argument(
        "--route", action=_Replaced, replacement="--arithmetic (e.g. --arithmetic rational)",
        nargs="?",
    )  # fmt: skip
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
    e.add_argument(
        "--ranges",
        action="store_true",
        help="print instead the admissible interval of T1, u1, v1, Tmin and L, each with the "
        "others at their values (exact), and every violated condition; exit 0 also at an "
        "infeasible point",
    )
    e.set_defaults(func=cmd_evaluate)
    sm = _verb(
        sub,
        "simulate",
        "simulate one period of the gait's force",
        [
            f"wormsym simulate {_EXAMPLE_SIM}",
            f"wormsym simulate {_EXAMPLE_SIM} --route ivp --json",
            "wormsym simulate --model inchworm --route rational",
        ],
        "The two-block gait: its force built from the derived values, simulated over one "
        "period and compared with them. With --model: an N-block crawler model, period by "
        "period until its motion repeats.",
    )
    _add_gait_options(sm, required=False)  # required unless --model (checked in cmd_simulate)
    sm.add_argument(
        "--model",
        metavar="FILE",
        help="simulate a crawler model instead: a TOML file or a built-in name "
        "(wormsym models lists them); N blocks, on the same routes (the JSON states the "
        "route, its accuracy and the energy balance residual)",
    )
    sm.add_argument(
        "--periods",
        metavar="K",
        help="with --model: simulate K periods and report the last (default: until the "
        "motion repeats, at most 50)",
    )
    sm.add_argument(
        "--route",
        action=_Route,
        metavar="{" + ",".join(ROUTES) + "}",  # the former exact and float: one line each
        help=f"double (default): {ROUTE_WORDS['double']} (round-off accuracy); rational: "
        f"{ROUTE_WORDS['rational']}, the same algorithm (with --model only: work, "
        "dissipation and kinetic energy balance exactly, slower for long schedules); ivp: "
        f"{ROUTE_WORDS['ivp']} (the same report keys, for comparing the routes; --rtol); "
        f"with --model also closed-form: {ROUTE_WORDS['closed-form']}, verified: "
        f"{ROUTE_WORDS['verified']} (--digits; needs python-flint, the verified extra), and "
        f"quasistatic: {ROUTE_WORDS['quasistatic']} (models of length actuators)",
    )
    sm.add_argument(
        "--digits",
        metavar="D",
        help="with --model --route verified: every reported enclosure's radius at most "
        "10^-D x max(1, |value|), 6 <= D <= 100 (default 30)",
    )
    sm.add_argument(
        "--exact",
        action=_Route,
        nargs=0,
        const="rational",
        dest="route",
        help="shorthand for --route rational",
    )
    sm.add_argument("--float", action=_Replaced, replacement="--route (e.g. --route double)")
    sm.add_argument(
        "--method", action=_Replaced, replacement="--route (e.g. --route ivp)", nargs="?"
    )
    sm.add_argument("--json", action="store_true", help="print one JSON object")
    sm.add_argument("--json-schema", action=JsonSchemaAction)
    sm.add_argument(
        "--rtol",
        default="1e-10",
        metavar="X",
        help="solve_ivp tolerance, 1e-13 <= rtol <= 1e-3 (default %(default)s); with "
        "--model --route ivp, periodic means period_error <= max(1e-10, 100 rtol) x scale",
    )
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
    from wormsym.app.outputs import add_motion_options

    add_motion_options(sm)  # --plot, --positions, --animate, --trajectory, --dt
    sm.set_defaults(func=cmd_simulate)
    mo = _verb(
        sub,
        "models",
        "list the built-in crawler models (for simulate --model)",
        ["wormsym models", "wormsym models --show inchworm"],
        "One line per model: its name (for --model) and description. A model file of your own "
        "starts from a copy of one (--show) and is checked against the schema (--schema).",
    )
    what = mo.add_mutually_exclusive_group()
    what.add_argument(
        "--schema",
        action="store_true",
        help="print the JSON Schema of the model file format instead (for editors)",
    )
    what.add_argument(
        "--show",
        metavar="NAME",
        help="print the TOML file of the built-in model NAME (a start for a model of your own)",
    )
    what.add_argument(
        "--json",
        action="store_true",
        help="print one JSON object: models, a list of {name, description, blocks, "
        "actuators, period}",
    )
    mo.add_argument("--json-schema", action=JsonSchemaAction)
    mo.set_defaults(func=cmd_models)
    x = _verb(
        sub,
        "export",
        "write the formulas as code (SymPy printers)",
        ["wormsym export --lang c --out build/c", "wormsym export --lang python --out build/py"],
        "Every formula of the catalogue, printed into one language's files in the folder "
        "--out (all or nothing). Progress on stderr, one line a step.",
    )
    x.add_argument(
        "--lang",
        required=True,
        choices=("python", "c", "fortran", "julia", "octave", "javascript", "latex", "json"),
        help="the language of the files (latex and json: documents with each formula's "
        "paper label and register status)",
    )
    x.add_argument("--out", required=True, help="output folder (created; its parent must exist)")
    x.add_argument(
        "--json", action="store_true", help="print one JSON object: lang, out, files (written)"
    )
    x.add_argument("--quiet", action="store_true", help="no progress on stderr")
    x.add_argument("--json-schema", action=JsonSchemaAction)
    x.set_defaults(func=cmd_export)
    xm = _verb(
        sub,
        "export-model",
        "write a crawler model for MuJoCo (--mjcf), as chapter 11 builds it",
        ["wormsym export-model --model inchworm --mjcf inchworm.xml"],
        "The model's blocks on slide joints, its friction as frictionloss; prints the path "
        "written.",
    )
    xm.add_argument("--model", required=True, metavar="FILE", help="a model file or built-in name")
    xm.add_argument("--mjcf", required=True, metavar="OUT.xml", help="write MuJoCo's MJCF here")
    xm.add_argument(
        "--setting",
        choices=("default", "tight"),
        default="default",
        help="MuJoCo options of chapter 11: default (timestep 0.002) or tight (1e-5, stiff "
        "friction constraint)",
    )
    xm.add_argument(
        "--json", action="store_true", help="print one JSON object: model, setting, mjcf"
    )
    xm.add_argument("--json-schema", action=JsonSchemaAction)
    xm.set_defaults(func=cmd_export_model)
    r = _verb(
        sub,
        "reproduce",
        "the paper's Simulations section: figures, results",
        ["wormsym reproduce --out build/reproduce"],
        "Figures 2-5 (PNG and SVG) and the paper-vs-wormsym table (results.json, results.md) "
        "in one folder; prints the paths written.",
    )
    r.add_argument(
        "--out",
        default=None,
        help="output folder; its parent must exist (default build/reproduce, created)",
    )
    r.add_argument(
        "--json",
        action="store_true",
        help="print one JSON object: out, files (written), results (the rows of results.json)",
    )
    r.add_argument("--json-schema", action=JsonSchemaAction)
    r.set_defaults(func=cmd_reproduce)
    bk = _verb(
        sub,
        "book",
        "build the Jupyter Book (HTML; --pdf for the PDF)",
        ["wormsym book --jobs 2"],
        "Executes every chapter (derivations/*.md) and renders the book into _build/html; "
        "prints where to open it.",
    )
    bk.add_argument("--pdf", action="store_true", help="also build the PDF (needs TeX Live)")
    bk.add_argument(
        "--no-report",
        action="store_true",
        help="skip the standalone HTML report of the reproduction (it is executed again only "
        "when the chapter, the package or the tools changed)",
    )
    bk.add_argument(
        "--jobs",
        default="2",
        metavar="N",
        help="chapters executed at once, one kernel each running chapter after chapter "
        "(its namespace reset between them), before Jupyter Book renders them from its "
        "cache (default %(default)s; 1: one after another, inside the build)",
    )
    bk.set_defaults(func=cmd_book)

    op = _verb(
        sub, "optimize", optimize_verb.SUMMARY, optimize_verb.EXAMPLES, optimize_verb.DETAILS
    )
    optimize_verb.add_options(op)
    add_motion_options(  # the returned gait's pictures and table (the paper's beside it)
        op,
        plot_help="; the returned gait over its 3 verified periods, the best gait of the "
        "paper's class beside it where there is one",
    )
    op.set_defaults(func=cmd_optimize)
    sw = _verb(
        sub,
        "sweep",
        "run evaluate, simulate or optimize over a grid of points, into a table",
        [
            "wormsym sweep evaluate --T 10 --f-bw 1 --f-fw 1/10 --f-u 5 --L 31:33:0.5 "
            "--T1 1/3 --u1 17/4 --v1 -11/2 --Tmin 2,2.1,2.2 --out map.csv"
        ],
        "wormsym sweep VERB [VERB's options] --out FILE: any numeric option of the "
        "verb takes a range (--L 5:65:2.5, stop included) or a list (--L 10,15,28), and the "
        "sweep runs their grid (or --points FILE.csv), one row per point: its inputs, every "
        "--json key (lists and objects as JSON text), status (ok or error) and error. Points "
        "already in --out are skipped (resumable; the file is rewritten atomically after "
        "each batch).",
    )
    sw.add_argument("verb", choices=SWEEP_VERBS, help="the verb to run at every point")
    sw.add_argument("verb_args", nargs=argparse.REMAINDER, help="the verb's options")
    add_sweep_options(sw)
    sw.set_defaults(func=cmd_sweep)
    return p


def _join_negative_values(argv: Sequence[str]) -> list[str]:
    """``--v1 -7/2`` -> ``--v1=-7/2`` (argparse would take ``-7/2`` for an option).

    Any value after a long option that starts with one ``-`` (``-7/2``, ``-inf``, ``-1e5``)
    is joined, so that it reaches the number check and its one-line message; ``-h`` and
    ``--option`` are left alone.
    """
    out: list[str] = []
    it = iter(range(len(argv)))
    for i in it:
        a = argv[i]
        nxt = argv[i + 1] if i + 1 < len(argv) else ""
        if (
            a.startswith("--")
            and len(a) > 2
            and "=" not in a
            and re.match(r"^-(?!-)", nxt)
            and nxt not in ("-", "-h")
        ):
            out.append(f"{a}={nxt}")
            next(it, None)
        else:
            out.append(a)
    return out


#: exit status after a closed pipe (128 + SIGPIPE, as a process killed by it)
EXIT_PIPE = 141
#: exit status of a bad input: an argument that violates a stated condition
EXIT_USAGE = 2
#: exit status when the input is valid but no admissible gait was found (``optimize``)
EXIT_NO_GAIT = 3
#: every exit status of the command line, with its meaning (``wormsym --help`` lists them)
EXIT_CODES = (
    (0, "the result was printed"),
    (1, "an internal error: a bug in wormsym (the line names the command to report)"),
    (EXIT_USAGE, "bad input: an argument violates a condition, named in the one line"),
    (EXIT_NO_GAIT, "valid input, but optimize found no admissible gait"),
    (EXIT_INTERRUPT, "interrupted (Ctrl-C, SIGINT)"),
    (EXIT_PIPE, "standard output was closed by its reader (| head)"),
    (EXIT_TERMINATED, "terminated (SIGTERM)"),
)


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


class _OutputError(Exception):
    """Standard output is closed or cannot take the output (a full disk): one line, exit 2."""


class _Stdout:
    """``sys.stdout`` while a command runs.

    A failed write (a full disk, ``/dev/full``) becomes :class:`_OutputError`; a closed
    pipe stays :class:`BrokenPipeError`.
    """

    def __init__(self, raw: typing.TextIO) -> None:
        self._raw = raw

    def _guard(self, call: Callable[[], object]) -> object:
        try:
            return call()
        except BrokenPipeError:
            raise
        except OSError as exc:
            raise _OutputError(
                f"cannot write to standard output ({exc.strerror or exc}); the output is incomplete"
            ) from None

    def write(self, text: str) -> object:
        return self._guard(lambda: self._raw.write(text))

    def flush(self) -> object:
        return self._guard(self._raw.flush)

    def __getattr__(self, attr: str) -> object:
        return getattr(self._raw, attr)


def _say(line: str) -> None:
    """One line on stderr (nothing if stderr is closed or broken)."""
    err = sys.stderr
    if err is None:
        return
    try:
        print(line, file=err, flush=True)
    except (OSError, ValueError):
        pass


def _silence_stdout() -> None:
    """Point file descriptor 1 at ``/dev/null`` (Python's flush at exit adds no error)."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass  # stdout is not a file descriptor (in-process callers)


def _run(func: Callable[[argparse.Namespace], int], ns: argparse.Namespace) -> int:
    """Run a command; a RuntimeWarning is raised, not shown (numerics must not warn).

    A closed stdout (``>&-``) is refused before any work; a write to stdout that fails
    (``> /dev/full``) is :class:`_OutputError`.
    """
    raw = sys.stdout
    if raw is None:
        raise _OutputError(
            "standard output is closed (>&-), so nothing could be printed; redirect it "
            "to a file or to /dev/null instead"
        )
    sys.stdout = _Stdout(raw)  # type: ignore[assignment]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            rc = func(ns)
        sys.stdout.flush()  # a closed pipe or a full disk shows here, inside main's handlers
    finally:
        sys.stdout = raw
    return rc


def _command_line(argv: Sequence[str] | None) -> str:
    """The command as typed (quoted for a shell, shortened), for the internal-error line."""
    import shlex

    return shorten(shlex.join(["wormsym", *(argv or [])]), 200)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``wormsym`` console script.

    Returns the exit status: 0; 2 for any error the user can cause (one line on stderr;
    also a closed or full standard output); 1 for an internal error (one line naming the
    command to reproduce it; ``WORMSYM_TRACEBACK=1`` re-raises it); :data:`EXIT_PIPE`
    quietly when stdout is closed early by its reader;
    :data:`~wormsym.app.interrupt.EXIT_INTERRUPT` after Ctrl-C at any moment (the handler
    is in place before the parser is built; an interrupt Python would swallow is
    delivered again, :mod:`wormsym.app.interrupt`).
    """
    with redelivered():
        return _main(argv)


def _interrupted(name: str, exc: KeyboardInterrupt) -> int:
    """The one line and the status of an interrupt (Ctrl-C, or SIGTERM as Terminated).

    Every child process of the command is ended first (in the command line's own process
    only: a caller that runs :func:`main` in-process keeps its children).
    """
    if OWN_PROCESS:
        end_children()  # no worker, kernel or tool outlives the command
    if isinstance(exc, Terminated):
        _say(f"{name}: terminated")
        return EXIT_TERMINATED
    _say(f"{name}: interrupted")
    return EXIT_INTERRUPT


#: set by the console script (``wormsym.__main__.console``): the process is the command's
#: own, so an interrupt ends every process below it
OWN_PROCESS = False


def _main(argv: Sequence[str] | None) -> int:
    name = "wormsym"
    args: list[str] | None = None
    try:
        args = sys.argv[1:] if argv is None else list(argv)
        parser = build_parser()
        try:
            ns = parser.parse_args(_join_negative_values(args))
        except SystemExit as exc:  # --help (0) or a usage error (2, one line already shown)
            return exc.code if isinstance(exc.code, int) else 0 if exc.code is None else 2
        func: Callable[[argparse.Namespace], int] = ns.func
        name = f"wormsym {ns.command}"
        return _run(func, ns)
    except Exception as exc:
        # an error raised while an interrupt was handled (a closed pipe, a refused write
        # during a sweep's save), or an interrupt Python wrapped (a class being created):
        # the interrupt is what happened
        wrapped = interrupt_in(exc)
        if wrapped is not None:
            if isinstance(exc, BrokenPipeError | _OutputError):
                _silence_stdout()
            return _interrupted(name, wrapped)
        if isinstance(exc, NoGaitFoundError):
            _say(f"{name}: no gait: {_one_line(str(exc))}")
            return EXIT_NO_GAIT
        if isinstance(exc, ParameterError):
            _say(f"{name}: error: {_one_line(str(exc))}")
            return EXIT_USAGE
        if isinstance(exc, _OutputError):
            _silence_stdout()
            _say(f"{name}: error: {exc}")
            return EXIT_USAGE
        if isinstance(exc, BrokenPipeError):
            # the reader left (``| head``): no traceback, and no second error when Python
            # flushes stdout at exit (the recipe of the ``signal`` module's documentation)
            _silence_stdout()
            return EXIT_PIPE
        if os.environ.get("WORMSYM_TRACEBACK"):
            raise
        # last resort: a bug, not a bad input -- say so, exit 1
        _say(
            f"{name}: internal error: {type(exc).__name__}: {_one_line(str(exc))[:300]} "
            f"(a bug in wormsym; to reproduce it: {_command_line(args)}; please report it "
            "with that command; WORMSYM_TRACEBACK=1 shows the traceback)"
        )
        return 1
    except KeyboardInterrupt as exc:  # Ctrl-C, or SIGTERM (Terminated)
        return _interrupted(name, exc)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
