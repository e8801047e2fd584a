"""wormsym.optimize.study: sweep rows and the chapter's figures."""

import math

import matplotlib

matplotlib.use("Agg")

from wormsym.optimize.problem import Gait  # noqa: E402
from wormsym.optimize.study import Row, figure_gaits, figure_sweep, sweep  # noqa: E402


def test_an_infeasible_point_is_a_row_with_its_error():
    rows = sweep([dict(T=10, f_bw=1.0, f_fw=2.0, f_u=5.0, L=20)], "energy")
    assert len(rows) == 1 and rows[0].result is None
    assert "f_bw > f_fw" in rows[0].error
    assert all(math.isnan(x) for x in (rows[0].value, rows[0].bound, rows[0].paper))


def test_figures_have_one_panel_per_problem_and_gait():
    rows = [Row({}, "energy", None, "x"), Row({}, "energy", None, "y")]
    fig = figure_sweep([1, 2], {"energy": rows, "speed": rows}, "L")
    assert len(fig.axes) == 2
    assert [ax.get_title() for ax in fig.axes] == ["energy", "speed"]
    inch = Gait([[1.0, 0.8], [7.0, 0.0], [1.0, -0.8], [7.0, 0.0]], (0.0, 0.0), "inchworm")
    fig = figure_gaits([("a", inch), ("b", inch)], 0.1, 1.0, 16.0)
    assert len(fig.axes) >= 2


def test_bench_table_reads_the_first_table_and_drops_notes(tmp_path):
    from wormsym.optimize import study

    p = tmp_path / "t.md"
    p.write_text(
        "title\n\n| a | b | c |\n|---|---|---|\n| 1 | 5.08 (E = 15) | x |\n\ntext\n| z |\n"
    )
    assert study.bench_table(p) == (["a", "b", "c"], [["1", "5.08 (E = 15)", "x"]])
    assert study.bench_table(p, ["c", "b"]) == (["c", "b"], [["x", "5.08"]])
