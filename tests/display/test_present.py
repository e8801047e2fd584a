"""wormsym.display.present: LaTeX width estimates and displays that fit the column."""

import sympy as sp

from wormsym.display import present
from wormsym.model.symbols import T1, L, Tmin, f_bw, f_fw, f_u, u1, v1


def test_width_rules():
    assert present.width("ab") > present.width("a") > 0
    # a fraction is as wide as its wider part: the narrower one does not count
    w = present.width(r"\frac{abc}{d}")
    assert w == present.width(r"\frac{d}{abc}") == present.width(r"\frac{abc}{de}")
    assert w >= present.width("abc") and w < present.width(r"\frac{abcd}{e}")
    assert present.width(r"\left(a\right)") < present.width("(a)") + 1


def test_short_display_is_one_line_with_its_tag():
    tex = present.display_latex("V", u1 + v1, label="eqn_V_final")
    assert tex == r"V = u_{1} + v_{1}\qquad \mathtt{(eqn\_V\_final)}"
    assert present.display_latex(r"u_1 \geq", f_fw) == r"u_1 \geq  f_{fw}"


def test_long_display_is_split_to_fit():
    expr = sum((k + 1) * s for k, s in enumerate((T1, L, Tmin, f_bw, f_fw, f_u, u1, v1))) ** 3
    expr = sp.expand(expr)
    tex = present.display_latex("E", expr, label="x")
    assert tex.startswith(r"\begin{aligned}") and tex.endswith(r"\end{aligned}")
    rows = tex[len(r"\begin{aligned}") : -len(r"\end{aligned}")].split(r" \\ ")
    assert len(rows) > 1
    cell = present.math(expr)
    assert cell.startswith("$") and cell.endswith("$")
    assert present.math(u1) == "$u_{1}$"


def test_table_cells_are_formatted_not_python_literals():
    import numpy as np

    assert [present.cell(v) for v in (True, False, np.bool_(True), None)] == [
        "yes",
        "no",
        "yes",
        "—",
    ]
    assert present.cell(6.111111111111112) == "6.11111"
    assert present.cell(np.float64(0.000123456789)) == "0.000123457"
    assert present.cell(1e-12) == "1e-12" and present.cell(32.261) == "32.261"
    assert present.cell(float("nan")) == "—" and present.cell(-float("inf")) == "−∞"
    assert present.cell(3) == "3" and present.cell("a|b") == "a\\|b"
    assert present.cell([0.1234567, None]) == "[0.123457, —]"
    # a formula is math, so Markdown does not eat its asterisks
    formula = present.cell(12 * f_bw**2 / ((f_bw + 5) * (f_bw + 10)))
    assert formula.startswith("$") and formula.endswith("$") and "*" not in formula


def test_markdown_table_text_formats_every_cell():
    text = present.markdown_table_text(["a", "b"], [[True, None], [6.111111111111112, "x"]])
    assert text.splitlines() == ["| a | b |", "|---|---|", "| yes | — |", "| 6.11111 | x |"]
    for literal in ("True", "None", "6.111111111111112"):
        assert literal not in text


def _defined(tex):
    import re

    return re.findall(r"(?:\\text\{where \} )?A_\{(\d+)\} &", tex)


def test_sub_expression_names_run_in_order_and_are_not_reused(monkeypatch):
    from wormsym.derive import optimal

    c = sp.factor(optimal.derive().P_u_coeffs[2])  # chapter 5: a name inside a name
    tex = present.display_latex("c", c)
    assert _defined(tex) == ["1", "2", "3"]  # listed in order, not A_1, A_3, A_2
    assert _defined(present.display_latex("c", c, first=4)) == ["4", "5", "6"]
    shown = []
    monkeypatch.setattr("IPython.display.display", lambda m: shown.append(m.data))
    monkeypatch.setattr(present, "_NEXT", [1])
    present.eq("c", c)
    present.eq("c", c)  # the next display continues: A_1 is not redefined
    assert _defined(shown[0]) == ["1", "2", "3"] and _defined(shown[1]) == ["4", "5", "6"]
