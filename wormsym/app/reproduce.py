"""``wormsym reproduce``: the paper's Simulations section written as figures and tables.

:func:`wormsym.paper.reproduce.compute` returns the data (the simulated orbits, the
``P_u`` grid, the paper-vs-wormsym rows); this module draws the figures
(:mod:`wormsym.display.plots`) and writes them with ``results.json`` and ``results.md``
into one folder, all or nothing (:func:`wormsym.verbs.outdir.staged_outputs`).
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from wormsym.display import plots
from wormsym.display.present import cell
from wormsym.paper import reproduce as R  # noqa: N812
from wormsym.verbs.outdir import output_folder, staged_outputs


def write(rep: R.Reproduction, out: str | Path, what: str = "out") -> list[str]:
    """Write the figures (PNG and SVG), ``results.json`` and ``results.md``.

    All or nothing (:func:`wormsym.verbs.outdir.staged_outputs`): the files are renamed
    into ``out`` together once all are written; ``what`` names ``out`` in errors.
    """
    with staged_outputs(out, parents=True, what=what) as tx:
        paths = _write_all(rep, tx)
    return paths


def figures(rep: R.Reproduction) -> dict[str, object]:
    """The reproduction's figures, by file stem: ``figure2`` ... ``figure5``.

    Parameters
    ----------
    rep : Reproduction
        The data (:func:`wormsym.paper.reproduce.compute`).

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Every title names its constants; the texts hold (tested with
        :func:`wormsym.display.drawing.text_overlaps`).
    """
    f2 = rep.fig2
    fr, fb = f2["friction"]
    out = {
        "figure2": plots.figure2(
            f2["sample"],
            f2["modes"],
            f"Fig. 2: |f| = {R.FIG2['F']:g}, rho = {R.FIG2['rho']:g}, f_fw = {fr:g}, "
            f"f_bw = {fb:g}, u1 = {R.FIG2['u1']:g}, v1 = {f2['family']['v1']:.4f}, "
            f"T = {f2['family']['T']:.4f} (simulated)",
        )
    }
    f3 = rep.fig3
    out["figure3"] = plots.figure3(
        plots.Figure3Map.of(f3, (R.PAPER_T1R, R.PAPER_TMINR)),
        f"Fig. 3: P_u, u_ratio = {R.U_RATIO:g}, v_ratio = {R.V_RATIO:g} "
        + (
            "(L attainable nowhere)"
            if not f3["attainable"].any()
            else "(dotted: where L is attainable)"
        )
        + "\n"
        + ", ".join(f"{k} = {getattr(R.PAPER, k):g}" for k in _CONSTANTS[:5]),
        printed_T1r_max=float(f3["T1r_printed_max"]),
    )
    f4 = rep.fig4
    p4 = f4["point"]
    T = p4["T"]
    tt = np.linspace(0, T, 4001)
    fvals = np.array([f4["force"](x) for x in tt])
    marks = {"t_dmin": f4["summary"]["t_dmin"], "t_dmax": f4["summary"]["t_dmax"]}
    out["figure4"] = plots.figure4(
        tt,
        fvals,
        marks,
        "Fig. 4: the optimal force (bang-bang G; H, I at the nearest attainable E)\n"
        + _point_lines(p4),
    )
    out["figure5"] = plots.figure5(
        rep.fig5["sample"],
        "Fig. 5: x1, x2 and the centre of mass (simulated)\n" + _point_lines(p4),
    )
    return out


#: the constants a figure's title states, in this order
_CONSTANTS = ("T", "f_fw", "f_bw", "f_u", "L", "T1", "u1", "v1", "Tmin")


def _point_lines(point: dict) -> str:
    """A point's constants, then its gait parameters: two lines of a title."""
    return "\n".join(
        ", ".join(f"{k} = {float(point[k]):.6g}" for k in keys if k in point)
        for keys in (_CONSTANTS[:5], _CONSTANTS[5:])
    )


def _write_all(rep: R.Reproduction, tx) -> list[str]:
    out = tx.folder
    paths: list[str] = []
    # the four figures are open together until each is saved (and closed): pyplot's
    # "more than 20 figures" RuntimeWarning would count the caller's open figures too (an
    # in-process caller, a notebook), which the command line raises as an error
    with plt.rc_context({"figure.max_open_warning": 0}):
        for stem, fig in figures(rep).items():
            paths += plots.save(fig, stem, tx=tx)
    tx.write_text("results.json", json.dumps(rep.rows, indent=2) + "\n")
    md = [
        "# Paper vs wormsym: the Simulations section",
        "",
        "| " + " | ".join(R.COLUMNS) + " |",
        "|" + "---|" * len(R.COLUMNS),
    ]
    for r in rep.rows:
        md.append("| " + " | ".join(cell(r[k]) for k in R.COLUMNS) + " |")
    tx.write_text("results.md", "\n".join(md) + "\n")
    paths += [str(out / "results.json"), str(out / "results.md")]
    return paths


#: where ``wormsym reproduce`` writes by default
DEFAULT_OUT = "build/reproduce"


def run(
    out: str | Path = DEFAULT_OUT, progress: bool | None = None, what: str = "out"
) -> tuple[R.Reproduction, list[str]]:
    """Compute and write everything; return the data and the written paths.

    ``out`` is checked (and created, with its parents) before the computation starts:
    an empty path or a file is a :class:`~wormsym.model.params.ParameterError`
    (:func:`wormsym.verbs.outdir.output_folder`).
    """
    out = output_folder(out, parents=True, what=what)
    prog = R.ProgressBar(6, enabled=progress)
    rep = R.compute(prog)
    paths = write(rep, out, what)
    prog.step("figures written")
    return rep, paths


def reproduce(
    out: str | Path = DEFAULT_OUT, progress: bool | None = None, what: str = "out"
) -> list[str]:
    """:func:`run`, returning the written paths only."""
    return run(out, progress, what)[1]
