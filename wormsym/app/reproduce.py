"""``wormsym reproduce``: the paper's Simulations section written as figures and tables.

:func:`wormsym.paper.reproduce.compute` returns the data (the simulated orbits, the
``P_u`` grid, the paper-vs-wormsym rows); this module draws the figures
(:mod:`wormsym.app.plots`) and writes them with ``results.json`` and ``results.md``
into one folder, all or nothing (:func:`wormsym.app.outdir.staged_outputs`).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from wormsym.app import plots
from wormsym.app.outdir import output_folder, staged_outputs
from wormsym.app.present import cell
from wormsym.paper import reproduce as R  # noqa: N812


def write(rep: R.Reproduction, out: str | Path, what: str = "out") -> list[str]:
    """Write the figures (PNG and SVG), ``results.json`` and ``results.md``.

    All or nothing (:func:`wormsym.app.outdir.staged_outputs`): the files are renamed
    into ``out`` together once all are written; ``what`` names ``out`` in errors.
    """
    with staged_outputs(out, parents=True, what=what) as tx:
        paths = _write_all(rep, tx)
    return paths


def _write_all(rep: R.Reproduction, tx) -> list[str]:
    out = tx.folder
    paths: list[str] = []
    f2 = rep.fig2
    paths += plots.save(
        plots.figure2(
            f2["sample"],
            f2["modes"],
            f"Fig. 2: |f| = 5, rho = 0.5, f_bw = {R.FIG2['f_bw']}, u1 = 1, "
            f"v1 = {f2['family']['v1']:.4f}, T = {f2['family']['T']:.4f} (simulated)",
        ),
        "figure2",
        tx=tx,
    )
    f3 = rep.fig3
    paths += plots.save(
        plots.figure3(
            f3["T1r"],
            f3["Tminr"],
            f3["P_u"],
            f3["attainable"],
            f3["line_Tminr"],
            (R.PAPER_T1R, R.PAPER_TMINR),
            f3["feasible"],
            "Fig. 3: P_u, u_ratio = 0.2, v_ratio = 0.5 "
            + (
                "(L = 32.261 attainable nowhere)"
                if not f3["attainable"].any()
                else "(dotted: where L is attainable)"
            ),
            printed_T1r_max=float(f3["T1r_printed_max"]),
        ),
        "figure3",
        tx=tx,
    )
    f4 = rep.fig4
    T = f4["point"]["T"]
    tt = np.linspace(0, T, 4001)
    fvals = np.array([f4["force"](x) for x in tt])
    marks = {"t_dmin": f4["summary"]["t_dmin"], "t_dmax": f4["summary"]["t_dmax"]}
    paths += plots.save(
        plots.figure4(
            tt,
            fvals,
            marks,
            "Fig. 4: the optimal force (bang-bang G; H, I at the nearest attainable E)",
        ),
        "figure4",
        tx=tx,
    )
    paths += plots.save(
        plots.figure5(rep.fig5["sample"], "Fig. 5: x1, x2 and the centre of mass (simulated)"),
        "figure5",
        tx=tx,
    )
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
    (:func:`wormsym.app.outdir.output_folder`).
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
