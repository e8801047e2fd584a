"""wormsym.app.present: LaTeX width estimates and displays that fit the column."""

import sympy as sp

from wormsym.app import present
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
