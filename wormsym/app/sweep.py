"""``wormsym sweep VERB [VERB's options] --out FILE``: the options of a sweep, its map.

Any numeric option of ``evaluate``, ``simulate`` (the two-block designs) or ``optimize``
takes a range ``START:STOP:STEP`` (the stop included, within a relative tolerance) or a
list ``A,B,C``; the sweep runs the grid of them (the first option outermost), or the rows
of ``--points FILE.csv``. The command line (:func:`wormsym.app.cli.sweep_plan`) parses
the verb's options once into its typed request; this module checks the sweep's own
options (:func:`run`: the outputs, the counts, the scheduler), hands the plan to the
engine below the app, :func:`wormsym.verbs.sweep.sweep`, prints, and draws the map
(:func:`plot_map`). The points, the table and the backends are the engine's
(:mod:`wormsym.verbs.sweep_plan`, :mod:`wormsym.verbs.sweep_table`,
:mod:`wormsym.verbs.sweep_backends`).
"""

from __future__ import annotations

import importlib.util
import math
import os
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from wormsym.app.outputs import check_output
from wormsym.model.params import ParameterError, parse_number
from wormsym.verbs.outdir import check_name, check_target, write_file
from wormsym.verbs.sweep import Plan, input_key, max_workers, sweep
from wormsym.verbs.sweep_backends import check_scheduler
from wormsym.verbs.sweep_table import SIDECAR, read_table

PROG = "wormsym sweep"
#: options of the verb that a sweep does not take (the verb's own outputs, the N-block path)
REFUSED: dict[str, tuple[str, ...]] = {
    "evaluate": (),
    "simulate": (
        "--model",
        "--periods",
        "--animate",
        "--trajectory",
        "--dt",
        "--positions",
    ),
    "optimize": (
        "--model",
        "--segments",
        "--starts",
        "--seed",
        "--budget",
        "--evaluations",
        "--animate",
        "--trajectory",
        "--dt",
        "--positions",
    ),
}
#: options of ``simulate --model`` that a sweep does not take (the verb's own outputs and
#: the two-block options)
MODEL_REFUSED: tuple[str, ...] = (
    "--animate", "--trajectory", "--dt", "--positions", "--design", "--strict", "--no-check",
)  # fmt: skip
#: the ``--json`` key drawn by ``--plot`` unless ``--plot-value`` names another
PLOT_VALUE = {"evaluate": "P_u", "simulate": "V", "simulate-model": "V", "optimize": "value"}
#: how ``--plot`` names a ``--json`` key on its axis (others: the key itself)
QUANTITIES = {
    "P_u": "P_u (energy per distance)",
    "V": "V (speed)",
    "X": "X (distance per period)",
    "E": "E (excursion)",
    "E_min": "E_min (least attainable excursion)",
    "E_max": "E_max (greatest attainable excursion)",
    "gap": "gap to the proved bound",
    "seconds": "seconds",
}


def plot_map(path: str, plan_: Plan, out: str, value: str):
    """Draw ``value`` over the swept options: lines for one, a heat map for two.

    The axis names the quantity (:data:`QUANTITIES`; ``optimize``'s ``value`` as the
    problem's ``P_u`` or ``V``), the title the verb, its problem and every option held
    fixed; with one swept option and a ``bound`` column (``optimize``), the proved bound is
    drawn beside the value (gid ``bound``).

    Parameters
    ----------
    path : str
        The figure's file (its suffix picks the format).
    plan_ : Plan
        The sweep.
    out : str
        The table written by the sweep.
    value : str
        The ``--json`` key drawn.

    Returns
    -------
    matplotlib.figure.Figure
        The figure written.
    """
    fmt = out.rsplit(".", 1)[-1].lower()
    _, rows = read_table(out, fmt, plan_.columns)
    keys = {p.key for p in plan_.points}
    rows = [r for r in rows if tuple(input_key(c, r[c]) for c in plan_.columns) in keys]
    if rows and value not in rows[0]:
        raise ParameterError(
            f"--plot-value {value!r} is not a key of {plan_.verb.name} --json (the table "
            "is written; draw another key with --plot-value)"
        )

    def num(v: object) -> float:
        if isinstance(v, bool) or not isinstance(v, int | float):
            return math.nan
        return float(v)

    # a Figure on the Agg canvas, not pyplot: the caller's backend (a notebook's inline
    # one) is left as it is
    import numpy as np
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    problems = sorted({str(r["problem"]) for r in rows if r.get("problem") is not None})
    quantity = QUANTITIES.get(value, value)
    if value in ("value", "bound") and len(problems) == 1:
        quantity = f"{value}: " + QUANTITIES["P_u" if problems[0] == "energy" else "V"]
    fixed = [c for c in plan_.columns if c not in plan_.swept and c != "problem"]
    held = [
        f"{c} = {rows[0][c]:g}" if isinstance(rows[0][c], float) else f"{c} = {rows[0][c]}"
        for c in fixed
        if rows and rows[0].get(c) is not None
    ]
    head = f"wormsym sweep {plan_.verb.name}" + (
        f" --problem {'/'.join(problems)}" if problems else ""
    )
    fig = Figure(figsize=(6.4, 4.8), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    if len(plan_.swept) == 1:
        x = plan_.swept[0]
        xs = [float(parse_number(x, r[x])) for r in rows]
        order = np.argsort(xs)
        ys = np.array([num(r[value]) for r in rows])[order]
        ax.plot(np.array(xs)[order], ys, "o-", ms=3, label=f"{value} (measured)")
        if value == "value" and rows and "bound" in rows[0]:
            bs = np.array([num(r["bound"]) for r in rows])[order]
            side = {"energy": "lower ", "speed": "upper "}.get(problems[0] if problems else "", "")
            (bl,) = ax.plot(np.array(xs)[order], bs, "k--", lw=1.2, label=f"proved {side}bound")
            bl.set_gid("bound")
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), borderaxespad=0, fontsize=8)
        ax.set_xlabel(f"{x} (nondimensional)")
        ax.set_ylabel(quantity)
    else:
        xn, yn = plan_.swept
        xv = sorted({float(parse_number(xn, r[xn])) for r in rows})
        yv = sorted({float(parse_number(yn, r[yn])) for r in rows})
        grid = np.full((len(yv), len(xv)), np.nan)
        for r in rows:
            i = yv.index(float(parse_number(yn, r[yn])))
            j = xv.index(float(parse_number(xn, r[xn])))
            grid[i, j] = num(r[value])
        mesh = ax.pcolormesh(xv, yv, np.ma.masked_invalid(grid), shading="nearest")
        fig.colorbar(mesh, ax=ax, label=quantity)
        ax.set_xlabel(f"{xn} (nondimensional)")
        ax.set_ylabel(f"{yn} (nondimensional)")
    title = f"{head}: {value} over {' and '.join(plan_.swept)}"
    lines: list[str] = []
    for part in held:  # the held options, lines of at most about 80 characters
        if lines and len(lines[-1]) + len(part) < 80:
            lines[-1] += f", {part}"
        else:
            lines.append(part)
    title = "\n".join([title, *lines])
    ax.set_title(title + "\n(blank: no value at that point)", fontsize=9)

    def write(tmp: str) -> None:
        fig.savefig(tmp, format=path.rsplit(".", 1)[-1].lower())

    write_file(path, write, "--plot")
    return fig


def check_out_path(path: str, option: str, formats: Sequence[str]) -> str:
    """An output file checked before any work; its format.

    :func:`wormsym.app.outputs.check_output` (the suffix, the name's length, the folder
    and its permissions, a target the writer refuses), then: an existing file that can
    be read (it is resumed), and for a CSV table its sidecar ``FILE.csv.sweep.json``: a
    name the file system takes and a target the writer accepts
    (:func:`wormsym.verbs.outdir.check_target`).

    Raises
    ------
    ParameterError
        The first condition violated.
    """
    fmt = check_output(path, option, formats)
    if os.path.exists(path) and not os.access(path, os.R_OK):
        raise ParameterError(f"{option} {path!r} exists but cannot be read (permissions)")
    if fmt == "csv" and option == "--out":
        side = path + SIDECAR
        check_name(os.path.basename(side), option, repr(side))
        check_target(side, option)
    return fmt


def _count(text: str | None, option: str) -> int | None:
    if text is None:
        return None
    try:
        n = int(text)
    except ValueError:
        raise ParameterError(f"{option} must be a whole number >= 1, got {text!r}") from None
    if n < 1:
        raise ParameterError(f"{option} must be a whole number >= 1, got {text!r}")
    return n


def _capped(n: int | None, option: str, quiet: bool) -> int | None:
    cap = max_workers()
    if n is None or n <= cap:
        return n
    print(f"{PROG}: {option} {n} capped at {cap} (the cores this process may use)", file=sys.stderr)
    return cap


@dataclass(frozen=True)
class SweepOptions:
    """The options of ``wormsym sweep`` itself (the CLI parses them; the verb's follow it)."""

    out: str | None = None
    points: str | None = None
    workers: str | None = None
    dask: bool = False
    dask_local: str | None = None
    scheduler: str | None = None
    plot: str | None = None
    plot_value: str | None = None
    quiet: bool = False


def run(ns: SweepOptions, make_plan: Callable[[str | None], Plan]) -> int:
    """Run ``wormsym sweep``; ParameterError propagates (one line, exit 2).

    ``ns`` holds the sweep's own options, ``make_plan(points_file)`` makes the plan of the
    verb's typed points (the CLI parses the verb's options once into its request).
    Everything is checked before any work: the outputs, the counts (capped at
    :func:`~wormsym.verbs.sweep_backends.max_workers`, one line), the scheduler's
    address, ``--points`` (a regular file), the points and an existing table's identity.
    """
    if ns.out is None:
        raise ParameterError("--out FILE is required (.csv or .parquet)")
    check_out_path(ns.out, "--out", ("csv", "parquet"))
    workers = _count(ns.workers, "--workers")
    dask_local = _count(ns.dask_local, "--dask-local")
    scheduler = None if ns.scheduler is None else check_scheduler(ns.scheduler)
    if ns.dask and workers is None:
        raise ParameterError("--dask needs --workers N (or give --dask-local N)")
    if ns.scheduler is not None and (dask_local or ns.dask or workers):
        raise ParameterError("--scheduler runs on that cluster: not with --workers/--dask-local")
    if dask_local and workers:
        raise ParameterError("give --dask-local N or --workers N --dask, not both")
    if ns.plot is not None:
        check_out_path(ns.plot, "--plot", ("png", "svg", "pdf"))
        if os.path.realpath(ns.plot) == os.path.realpath(ns.out):
            raise ParameterError("--plot and --out name the same file")
    elif ns.plot_value is not None:
        raise ParameterError("--plot-value needs --plot")
    backend = "processes"
    if ns.scheduler is not None or dask_local or ns.dask:
        if importlib.util.find_spec("distributed") is None:
            raise ParameterError(
                "Dask needs dask.distributed, which is not installed "
                "(pip install 'wormsym[cluster]', or run on local processes)"
            )
        backend = "dask"
        workers = dask_local or workers
    workers = _capped(workers, "--dask-local" if dask_local else "--workers", ns.quiet)
    p = make_plan(ns.points)
    value = ns.plot_value or PLOT_VALUE[p.verb.name]
    if ns.plot is not None and len(p.swept) not in (1, 2):
        raise ParameterError(
            f"--plot draws one or two swept options, this sweep varies {len(p.swept)}"
            + (f" ({', '.join(p.swept)})" if p.swept else "")
        )
    counts = sweep(p, ns.out, backend=backend, workers=workers, scheduler=scheduler, quiet=ns.quiet)
    print(ns.out)
    if ns.plot is not None:
        plot_map(ns.plot, p, ns.out, value)
        print(ns.plot)
    if not ns.quiet:
        print(
            f"{PROG}: {counts['points']} points: {counts['run']} run ({counts['ok']} ok, "
            f"{counts['error']} error), {counts['skipped']} already in {ns.out}",
            file=sys.stderr,
        )
    return 0
