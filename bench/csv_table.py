"""The bench scripts' one CSV writer (bench scripts, not the package: the package writes only
through ``wormsym.verbs.outdir``). The readers are in :mod:`wormsym.optimize.study`."""

from __future__ import annotations

import csv


def write_table(path, columns: list[str], rows: list[list]) -> None:
    """Write a bench's table: a CSV file with the header ``columns`` and one line per row.

    Parameters
    ----------
    path : str or os.PathLike
        The file (overwritten).
    columns : list of str
        The header.
    rows : list of list
        The rows, each as long as ``columns``; values are written with ``str``.
    """
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        w.writerows(rows)
