"""Presentation helpers for the book: equations from SymPy, tables as Markdown.

No mathematics here: these only format results computed elsewhere.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import sympy as sp


def eq(lhs: str | sp.Expr, rhs: sp.Expr, label: str | None = None):
    """Display ``lhs = rhs`` as typeset math (``rhs`` rendered by ``sympy.latex``)."""
    from IPython.display import Math, display

    left = lhs if isinstance(lhs, str) else sp.latex(lhs)
    # \mathtt with escaped underscores and explicit spaces: valid in MathJax and in LaTeX
    lab = (label or "").replace("_", r"\_").replace(" ", r"\ ")
    tag = rf"\qquad \mathtt{{({lab})}}" if label else ""
    display(Math(f"{left} = {sp.latex(rhs)}{tag}"))


def markdown_table(header: Sequence[str], rows: Iterable[Sequence[object]]):
    """Display a Markdown table (cells are converted with ``str``)."""
    from IPython.display import Markdown, display

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        lines.append("| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |")
    display(Markdown("\n".join(lines)))


def math(expr: sp.Expr) -> str:
    """``$...$`` inline LaTeX of an expression, for tables."""
    return f"${sp.latex(expr)}$"
