"""Presentation helpers for the book: equations from SymPy, tables as Markdown.

No mathematics here: these only format results computed elsewhere. Long results are set
in a readable form chosen by code, never retyped: a formula wider than the text column
(:data:`DISPLAY_WIDTH`, estimated by :func:`width` from the LaTeX) is split over aligned
lines at its top-level sums, and a product or quotient whose factors are too wide gets
named sub-expressions (``A_1, A_2, ...``) set on lines of their own ("where ...").
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

import sympy as sp

#: widths (in em of the rendered formula) that fit the text column at 800 px, the
#: narrowest the book is checked at (``tests/test_book.py``), and a table cell
DISPLAY_WIDTH = 26.0
CELL_WIDTH = 11.0

_GLYPH = {  # approximate advance widths in em (Computer Modern / MathJax TeX fonts)
    "default": 0.52,
    "op": 1.0,  # binary operators and relations with their spacing
    "narrow": 0.3,
}
_OPS = set("+-=<>")
_NARROW = set("(),.;:|[]!'")


def _group(s: str, i: int) -> tuple[str, int]:
    """The braced group starting at ``s[i] == "{"`` and the index after it."""
    depth, j = 0, i
    while j < len(s):
        if s[j] == "{":
            depth += 1
        elif s[j] == "}":
            depth -= 1
            if depth == 0:
                return s[i + 1 : j], j + 1
        j += 1
    return s[i + 1 :], len(s)


def _arg(s: str, i: int) -> tuple[str, int]:
    while i < len(s) and s[i] == " ":
        i += 1
    if i < len(s) and s[i] == "{":
        return _group(s, i)
    if i < len(s) and s[i] == "\\":
        m = re.match(r"\\[A-Za-z]+|\\.", s[i:])
        return (m.group(0), i + len(m.group(0))) if m else (s[i], i + 1)
    return (s[i], i + 1) if i < len(s) else ("", i)


_SPACES = {r"\quad": 1.0, r"\qquad": 2.0, r"\,": 0.17, r"\;": 0.28, r"\:": 0.22, r"\!": -0.17}
_ZERO = {r"\left", r"\right", r"\displaystyle", r"\limits", r"\big", r"\Big", r"\bigg"}
_TEXTLIKE = {r"\text", r"\mathrm", r"\mathtt", r"\operatorname", r"\mathbf", r"\mathit"}


def width(tex: str) -> float:
    r"""Estimated rendered width (em) of a LaTeX math string, one line.

    A small recursive reading of the markup: ``\frac`` is as wide as its wider part,
    scripts are set smaller, ``\left``/``\right`` delimiters are narrow. Only a guide
    for choosing a layout; ``tests/test_book.py`` measures the real widths.
    """
    w, i = 0.0, 0
    while i < len(tex):
        c = tex[i]
        if c == "\\":
            m = re.match(r"\\[A-Za-z]+|\\.", tex[i:])
            cmd = m.group(0) if m else "\\"
            i += len(cmd)
            if cmd in (r"\frac", r"\dfrac", r"\tfrac"):
                a, i = _arg(tex, i)
                b, i = _arg(tex, i)
                w += max(width(a), width(b)) * (0.8 if cmd == r"\tfrac" else 1.0) + 0.3
            elif cmd == r"\sqrt":
                a, i = _arg(tex, i)
                w += width(a) + 0.9
            elif cmd in _TEXTLIKE:
                a, i = _arg(tex, i)
                w += 0.5 * len(a.replace("\\", ""))
            elif cmd in _SPACES:
                w += _SPACES[cmd]
            elif cmd in _ZERO:
                if cmd in (r"\left", r"\right"):
                    _, i = _arg(tex, i)
                    w += 0.4
            elif cmd == r"\\":
                w += 0.0
            elif cmd in (r"\cdot", r"\leq", r"\geq", r"\neq", r"\times", r"\pm", r"\to"):
                w += _GLYPH["op"]
            elif cmd in (r"\min", r"\max", r"\log", r"\exp"):
                w += 1.8
            else:  # a symbol: greek letters and the like
                w += 0.6
        elif c in "^_":
            a, i = _arg(tex, i + 1)
            w += 0.72 * width(a)
        elif c == "{":
            a, i = _group(tex, i)
            w += width(a)
        elif c in " }&~":
            i += 1
        elif c in _OPS:
            w += _GLYPH["op"]
            i += 1
        elif c in _NARROW:
            w += _GLYPH["narrow"]
            i += 1
        else:
            w += _GLYPH["default"]
            i += 1
    return w


def _latex(expr: sp.Expr) -> str:
    return sp.latex(expr)


def _sum_lines(expr: sp.Expr, first: float, budget: float) -> list[str] | None:
    """Top-level terms of a sum packed greedily into lines (``None`` if one is too wide)."""
    terms = expr.as_ordered_terms() if isinstance(expr, sp.Add) else [expr]
    lines: list[str] = []
    cur, cur_w, room = "", 0.0, budget - first
    for k, t in enumerate(terms):
        tex = _latex(t)
        if k == 0:
            piece = tex
        elif tex.startswith("-"):
            piece = " - " + tex[1:]
        else:
            piece = " + " + tex
        pw = width(piece)
        if pw > budget - first - 1.0:  # continuation rows start at the "=" column
            return None
        if cur and cur_w + pw > room:
            lines.append(cur)
            cur, cur_w, room = piece, pw, budget - first - 1.0
        else:
            cur, cur_w = cur + piece, cur_w + pw
    lines.append(cur)
    return lines


def _factors(expr: sp.Expr) -> list[sp.Expr]:
    """The parts of an expression that could be named: factors, bases of divisors, args."""
    out = []
    args = expr.args if isinstance(expr, sp.Mul | sp.Min | sp.Max | sp.Pow) else ()
    if isinstance(expr, sp.Add):
        args = expr.args
    for a in args:
        if isinstance(a, sp.Pow) and a.exp.is_negative:
            a = a.base
        if isinstance(a, sp.Pow) and a.exp.is_Integer:
            a = a.base
        if not a.is_Atom:
            out.append(a)
    return out


#: the order in which long polynomials are collected: the gait variables, then T
_COLLECT = ("L", "T_min", "T1", "u1", "v1", "T")


def _collected(expr: sp.Expr) -> sp.Expr:
    """A long sum collected in the gait variables (the same expression, regrouped)."""
    if not isinstance(expr, sp.Add) or len(expr.args) <= 6:
        return expr
    by_name = {s.name: s for s in expr.free_symbols}
    gens = [by_name[n] for n in _COLLECT if n in by_name]
    if not gens:
        return expr
    parts = sp.collect(sp.expand(expr), gens[:2], evaluate=False)
    out = sp.Add(*(sp.factor(c) * k for k, c in parts.items()), evaluate=False)
    assert sp.expand(out - expr) == 0
    return out


def _shared(expr: sp.Expr) -> sp.Expr | None:
    """The widest sum that occurs in two or more terms of a sum (or None)."""
    if not isinstance(expr, sp.Add):
        return None
    seen: dict[sp.Expr, int] = {}
    for t in expr.args:
        for sub in {a for a in sp.preorder_traversal(t) if isinstance(a, sp.Add)}:
            seen[sub] = seen.get(sub, 0) + 1
    many = [a for a, n in seen.items() if n >= 2 and width(_latex(a)) > 4.0]
    return max(many, key=lambda a: width(_latex(a))) if many else None


def layout(
    lhs: str,
    expr: sp.Expr,
    budget: float = DISPLAY_WIDTH,
    _names: list | None = None,
    _col: float = 0.0,
    where: bool = True,
    first: int = 1,
) -> list[tuple[str, str]]:
    """Rows ``(left, right)`` of an aligned display of ``lhs = expr`` that fit ``budget``.

    Each row is set as ``left &= right`` (continuation rows have an empty ``left``).
    The first row is ``lhs`` itself; rows of named sub-expressions follow, numbered
    ``A_{first}, A_{first + 1}, ...`` in the order they are listed.
    """
    named: list[tuple[sp.Symbol, sp.Expr]] = []
    taken = [] if _names is None else _names  # names used anywhere in this display
    top = sp.sympify(expr)
    rows: list[tuple[str, str]] = []
    # the aligned left column is as wide as its widest entry ("where A_k" included)
    label = r"\text{where } A_{9}" if where else "A_{9}"
    lw = max(width(lhs), width(label), _col) + 1.0
    for _ in range(8):
        tex = _latex(top)
        if lw + width(tex) <= budget:
            rows = [(lhs, tex)]
            break
        shared = _shared(top)
        if shared is not None:  # a part repeated in several terms: name it first
            sym = sp.Symbol(f"A_{{{len(taken) + 1}}}")
            taken.append(sym)
            named.append((sym, _collected(shared)))
            top = top.xreplace({shared: sym})
            continue
        lines = _sum_lines(top, lw, budget) if isinstance(top, sp.Add) else None
        if lines:
            rows = [(lhs, lines[0])] + [("", r"\quad " + x) for x in lines[1:]]
            break
        cands = _factors(top) if not isinstance(top, sp.Add) else []
        if isinstance(top, sp.Add):  # a term that is too wide on its own: name its widest part
            for t in top.args:
                cands += [t] if not _factors(t) else _factors(t)
        cands = [c for c in cands if width(_latex(c)) > 3.0]
        if not cands:
            rows = [(lhs, tex)]
            break
        widest = max(cands, key=lambda c: width(_latex(c)))
        sym = sp.Symbol(f"A_{{{len(taken) + 1}}}")
        taken.append(sym)
        named.append((sym, _collected(widest)))
        top = top.xreplace({widest: sym})
    else:
        rows = [(lhs, _latex(top))]
    for sym, sub in named:
        sub_rows = layout(_latex(sym), sub, budget, taken, lw - 1.0, where)
        rows += sub_rows
    return _renumber(rows, first) if _names is None else rows


_NAME = re.compile(r"A_\{(\d+)\}")


def _renumber(rows: list[tuple[str, str]], first: int = 1) -> list[tuple[str, str]]:
    """Rows whose names ``A_k`` run ``first, first + 1, ...`` in the order they are defined."""
    order = [int(m[1]) for left, _ in rows if (m := _NAME.fullmatch(left))]
    new = {old: first + k for k, old in enumerate(order)}

    def sub(text: str) -> str:
        return _NAME.sub(lambda m: f"A_{{{new.get(int(m[1]), int(m[1]))}}}", text)

    return [(sub(left), sub(right)) for left, right in rows]


def names_used(tex: str) -> int:
    """How many sub-expression names ``A_k`` a display defines (or uses)."""
    return len(set(_NAME.findall(tex)))


_RELATION = re.compile(r"(<|>|\\geq|\\leq|\\ge\b|\\le\b)")


def display_latex(
    lhs: str,
    rhs: sp.Expr,
    label: str | None = None,
    budget: float = DISPLAY_WIDTH,
    first: int = 1,
):
    """The LaTeX of ``lhs = rhs`` (with the paper label as a tag), fitted to ``budget``.

    Named sub-expressions are ``A_{first}, A_{first + 1}, ...`` (:func:`layout`).
    """
    # \mathtt with escaped underscores and explicit spaces: valid in MathJax and in LaTeX
    lab = (label or "").replace("_", r"\_").replace(" ", r"\ ")
    tag = rf"\mathtt{{({lab})}}" if label else ""
    # a left side that ends in a relation (``u_1 \geq``) takes no "="
    rel = "" if _RELATION.search(lhs) else "="
    one = f"{lhs} {rel} {_latex(rhs)}"
    if width(one) + (width(tag) + 2 if tag else 0) <= budget:
        return one + (rf"\qquad {tag}" if tag else "")
    rows = layout(lhs, rhs, budget, first=first)
    body = []
    for k, (left, right) in enumerate(rows):
        where = r"\text{where } " if left and k > 0 and "where" not in " ".join(body) else ""
        r = rel if k == 0 else "="
        body.append(f"{where}{left} &{r} {right}" if left else f"&\\phantom{{=}}{right}")
    if tag:
        body.append(rf"&\phantom{{=}}\qquad {tag}")
    return r"\begin{aligned}" + r" \\ ".join(body) + r"\end{aligned}"


#: the next sub-expression name of :func:`eq`: names are not reused within a session (a
#: chapter), so ``A_k`` means one thing on a whole page
_NEXT = [1]


def eq(lhs: str | sp.Expr, rhs: sp.Expr, label: str | None = None):
    """Display ``lhs = rhs`` as typeset math, split to fit the text column if needed.

    Sub-expression names continue from the previous display (``A_1, A_2`` here, ``A_3``
    next), so that no name means two things in one chapter.
    """
    from IPython.display import Math, display

    left = lhs if isinstance(lhs, str) else sp.latex(lhs)
    tex = display_latex(left, rhs, label, first=_NEXT[0])
    _NEXT[0] += names_used(tex)
    display(Math(tex))


#: significant digits of a float in a table
TABLE_DIGITS = 6


def cell(value: object) -> str:
    """One table cell as text a reader expects, not a Python literal.

    Parameters
    ----------
    value : object
        ``True``/``False`` (also NumPy's) become ``yes``/``no``; ``None`` and NaN ``—``;
        other floats keep :data:`TABLE_DIGITS` significant digits (``6.11111``, ``1e-12``),
        infinities are ``∞`` and ``-∞`` (a true minus sign, U+2212); a SymPy expression is
        set as math (:func:`math`); a list or tuple is ``[a, b]`` of its formatted items;
        anything else is ``str``.

    Returns
    -------
    str
        The cell's Markdown (``|`` escaped).
    """
    import numpy as np

    if value is None:
        text = "—"
    elif isinstance(value, bool | np.bool_):
        text = "yes" if value else "no"
    elif isinstance(value, int | np.integer):
        text = str(int(value))
    elif isinstance(value, float | np.floating):
        x = float(value)
        if x != x:
            text = "—"
        elif x in (float("inf"), float("-inf")):
            text = "∞" if x > 0 else "−∞"
        else:
            text = f"{x:.{TABLE_DIGITS}g}"
    elif isinstance(value, sp.Expr):
        text = math(value)
    elif isinstance(value, list | tuple):
        text = "[" + ", ".join(cell(v) for v in value) + "]"
    else:
        text = str(value)
    return text.replace("|", "\\|")


def markdown_table_text(header: Sequence[str], rows: Iterable[Sequence[object]]) -> str:
    """A Markdown table; every cell formatted by :func:`cell`.

    Parameters
    ----------
    header : sequence of str
        The column titles.
    rows : iterable of sequences
        The rows, one value per column.

    Returns
    -------
    str
        The table's Markdown.
    """
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        lines.append("| " + " | ".join(cell(c) for c in r) + " |")
    return "\n".join(lines)


def markdown_table(header: Sequence[str], rows: Iterable[Sequence[object]]) -> None:
    """Display :func:`markdown_table_text` (in a notebook)."""
    from IPython.display import Markdown, display

    display(Markdown(markdown_table_text(header, rows)))


def math(expr: sp.Expr, budget: float = CELL_WIDTH) -> str:
    """``$...$`` inline LaTeX of an expression, for tables; stacked lines if it is wide."""
    tex = _latex(expr)
    if width(tex) <= budget:
        return f"${tex}$"
    rows = layout("", expr, budget, where=False)
    body = []
    for left, right in rows:
        right = right.replace(r"\quad ", "", 1)
        body.append(f"{left} &= {right}" if left else f"&{right}")
    return "$\\begin{aligned}" + r" \\ ".join(body) + "\\end{aligned}$"


def math_brief(expr: sp.Expr, max_ops: int = 60) -> str:
    """:func:`math` of ``expr`` if it has at most ``max_ops`` operations, else its size.

    For tables that list formulas of very different lengths: a closed form of thousands
    of operations is named by its size (``sympy.count_ops``) instead of being set.
    """
    ops = sp.count_ops(expr)
    if ops <= max_ops:
        return math(expr)
    return f"({ops} operations; too long to set here)"
