"""wormsym.optimize.study: sweep rows, gait traces and the benches' tables."""

import math

import numpy as np

from wormsym.model.params import Constants
from wormsym.optimize.problem import Gait
from wormsym.optimize.study import gait_trace, sweep


def test_an_infeasible_point_is_a_row_with_its_error():
    c = Constants(T=10, f_bw=1.0, f_fw=0.1, f_u=5.0, L=1e3)  # beyond kappa T^2/4 = 65.8
    rows = sweep([c], "energy")
    assert len(rows) == 1 and rows[0].result is None and rows[0].constants == c
    assert "E(T) = L is infeasible" in rows[0].error
    assert all(math.isnan(x) for x in (rows[0].value, rows[0].bound, rows[0].paper))


def test_gait_trace_is_one_simulated_period():
    """What the trace is: 801 times on [0, T], the sampled ``d``, modes covering [0, T]."""
    inch = Gait([[1.0, 0.8], [7.0, 0.0], [1.0, -0.8], [7.0, 0.0]], (0.0, 0.0), "inchworm")
    t, s, modes = gait_trace(inch, 0.1, 1.0, 16.0)
    assert len(t) == 801 and t[0] == 0.0 and t[-1] == 16.0
    assert len(s["d"]) == 801
    assert modes[0]["start"] == 0.0 and modes[-1]["end"] == 16.0
    assert all(a["end"] == b["start"] for a, b in zip(modes, modes[1:], strict=False))
    assert np.all(np.isfinite(s["d"])) and s["d"][0] == 0.0  # from x = (0, 0)


def test_bench_table_reads_the_first_table_and_drops_notes(tmp_path):
    from wormsym.optimize import study

    p = tmp_path / "t.md"
    p.write_text(
        "title\n\n| a | b | c |\n|---|---|---|\n| 1 | 5.08 (E = 15) | x |\n\ntext\n| z |\n"
    )
    assert study.bench_table(p) == (["a", "b", "c"], [["1", "5.08 (E = 15)", "x"]])
    assert study.bench_table(p, ["c", "b"]) == (["c", "b"], [["x", "5.08"]])


def test_the_gap_map_is_read_and_summarised(tmp_path):
    """A gap-map CSV of hand-made rows: read as typed rows; the summary counts the points
    with a gait and takes the largest and median gap of both variants (by hand)."""
    from wormsym.optimize.study import gap_map_summary, read_gap_map

    path = tmp_path / "m.csv"
    path.write_text(
        "ratio,problem,excursion,L,value,bound,gap,status,seconds\n"
        "0.5,speed,equal,1,1,2,0.5,best_found,1\n"
        "0.5,speed,at-most,1,1.5,2,0.25,best_found,1\n"
        "0.5,speed,equal,2,,,,none: no gait,1\n"
        "0.5,energy,equal,1,1,1,0,optimal,1\n"
    )
    rows = read_gap_map(path)
    assert len(rows) == 4 and rows[2].gap != rows[2].gap and rows[2].status.startswith("none")
    assert gap_map_summary(rows) == [
        ["0.5", "speed", "2/3", "50.0", "37.5"],
        ["0.5", "energy", "1/1", "0.0", "0.0"],
    ]
