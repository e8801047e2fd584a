"""wormsym.display.plots: figures saved as PNG and SVG, byte-for-byte reproducible."""

import sys

import numpy as np
import pytest

plots = pytest.importorskip("wormsym.display.plots")


def _fig():
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    return plots.figure4(t, np.array([1.0, 2.0, -1.0, -2.0, -2.0]), {"t2": 1.0}, "force")


def _map3(g, P, attainable, feasible):
    """Fig. 3's data on the grid ``g x g``: the minimum at Tminr = 0.5, the paper's point."""
    return plots.Figure3Map(g, g, P, attainable, feasible, 0.5, (0.36, 0.56))


def test_figure3_data_comes_from_the_reproductions_dict():
    g = np.linspace(0.1, 0.9, 3)
    P = np.add.outer(g, g)
    fig3 = {"T1r": g, "Tminr": g, "P_u": P, "attainable": P > 1, "feasible": P < 2,
            "line_Tminr": 0.5, "E_max": P}  # fmt: skip
    m = plots.Figure3Map.of(fig3, (0.36, 0.56))
    assert m.P_u is P and m.line_Tminr == 0.5 and m.paper_point == (0.36, 0.56)
    assert m.feasible is fig3["feasible"] and m.attainable is fig3["attainable"]


def test_save_writes_both_formats_deterministically(tmp_path):
    a = plots.save(_fig(), tmp_path / "a")
    b = plots.save(_fig(), tmp_path / "b")
    assert [p.rsplit(".", 1)[1] for p in a] == ["png", "svg"]
    for pa, pb in zip(a, b, strict=True):
        da, db = open(pa, "rb").read(), open(pb, "rb").read()
        assert da == db and len(da) > 1000
    assert open(a[0], "rb").read(8) == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in open(a[1], "rb").read(2000)


def test_force_figure_is_labelled():
    fig = _fig()
    (ax,) = fig.axes
    assert ax.get_xlabel() == "t" and ax.get_title() == "force"
    assert [x.get_text() for x in ax.texts] == ["t2"]


def test_mass_ratio_figure_shows_closed_forms_only_where_valid():
    r = np.array([0.5, 1.0, 1.5, 2.0])
    X, W = np.array([4.0, 5.0, 6.0, 7.0]), np.array([1.0, 1.0, 1.5, 2.0])
    valid = [False, True, True, False]
    fig = plots.mass_ratio_figure(r, X, W, X + 0.1, W, valid, T=2.0)
    left, right = fig.axes
    closed, sim = left.lines
    y = closed.get_ydata()
    assert np.isnan(y[0]) and np.isnan(y[3]) and y[1] == 2.5 and y[2] == 3.0  # X / T
    np.testing.assert_allclose(sim.get_ydata(), (X + 0.1) / 2.0)
    np.testing.assert_allclose(right.lines[0].get_ydata()[1:3], [0.2, 0.25])  # W / X
    assert left.get_xlabel() == "m2/m1" and right.get_ylabel() == "work per distance W/X"


def test_wave_and_excursion_figures():
    n = np.array([2, 3, 4])
    fig = plots.wave_figure(
        n, [0.3, 0.2, 0.1], [0.3, 0.2, 0.1], [0.2, 0.3, 0.4], [0.2, 0.3, 0.4], [0.5, 0.7, 0.9]
    )
    assert [len(a.lines) for a in fig.axes] == [2, 3]
    assert list(fig.axes[0].get_xticks()) == [2, 3, 4]
    t = np.linspace(0, 1, 5)
    d = np.vstack([np.sin(t), np.cos(t)])
    fig = plots.excursions_figure(t, d, [0.0, 0.5], [0.9, 1.0])
    (ax,) = fig.axes
    assert len(ax.lines) == 2 + 4  # two excursions, a min and a max line each
    flat = [ln.get_ydata()[0] for ln in ax.lines if len(set(ln.get_ydata())) == 1]
    assert sorted(flat) == [0.0, 0.5, 0.9, 1.0]


def _build_figures():
    """One figure of every plotting function of wormsym.display.plots."""
    from wormsym.display.plots import figure_gaits, figure_gap_map, figure_gaps, figure_sweep
    from wormsym.optimize.problem import Gait
    from wormsym.optimize.study import GapRow, MapRow, Row

    t = np.linspace(0.0, 4.0, 9)
    sample = {"t": t, "v": np.sin(t), "u": np.cos(t), "d": 2 + np.sin(t)}
    sample |= {"x1": t, "x2": t + 2 + np.sin(t)}
    modes = np.array([1, 1, 2, 3, 4, 5, 6, 6, 6])
    g = np.linspace(0.1, 0.9, 5)
    P = np.outer(g, g)
    feasible = P < 0.5
    rho = np.linspace(0.1, 0.8, 8)
    u = np.linspace(1.0, 2.0, 11)
    inch = Gait([[1.0, 0.8], [7.0, 0.0], [1.0, -0.8], [7.0, 0.0]], (0.0, 0.0), "inchworm")
    rows = [Row({}, "energy", None, "x"), Row({}, "energy", None, "y")]
    gaps = [
        GapRow(L, e, 0.3, 0.35, 0.1, "ok", 4, L) for L in (10, 20) for e in ("equal", "at-most")
    ]
    n = np.array([2, 3, 4])
    return {
        "figure2": plots.figure2(sample, modes, "Fig. 2"),
        "figure3": plots.figure3(_map3(g, P, P > 0.2, feasible), "Fig. 3"),
        "figure4": _fig(),
        "figure5": plots.figure5(sample, "Fig. 5"),
        "mass_ratio": plots.mass_ratio_figure(u, u + 3, u, u + 3, u, u < 1.5, T=2.0),
        "wave": plots.wave_figure(n, n * 0.1, n * 0.1, n * 0.2, n * 0.2, n * 0.3),
        "excursions": plots.excursions_figure(t, np.vstack([np.sin(t)]), [-1.0], [1.0]),
        "t2": plots.t2_figure(
            rho,
            5 * (1 - rho) / (1 + rho),
            5 * (1 - rho) / (1 + rho),
            5 * (1 + rho) / (1 - rho),
            T=10.0,
        ),
        "energy": plots.energy_figure(t, t**2, t, ends=t[::2]),
        "v1_bounds": plots.v1_bounds_figure(u, -u, u, -0.5 * u, (1.5, -0.6)),
        "gaits": figure_gaits([("a", inch), ("b", inch), ("c", inch)], 0.1, 1.0, 16.0),
        "sweep": figure_sweep([1, 2], {"energy": rows, "speed": rows}, "L"),
        "gaps": figure_gaps(gaps),
        "gap_map": figure_gap_map(
            [
                MapRow(r, pb, e, L, 0.3, 0.35, 0.1 * L, "best_found")
                for r in (0.1, 0.9)
                for pb in ("speed", "energy")
                for e in ("equal", "at-most")
                for L in (1.0, 2.0)
            ]
        ),  # fmt: skip
    }


@pytest.mark.slow
def test_every_figure_explains_itself_and_fits_the_column():
    """Labelled axes, the nondimensional note once, at most MAX_WIDTH wide, no legend on data."""
    import matplotlib.pyplot as plt

    for name, fig in _all_figures().items():
        axes = [a for a in fig.axes if not hasattr(a, "_colorbar")]  # colour bars: their label
        assert axes, name
        for ax in axes:
            assert ax.get_xlabel() or ax.get_shared_x_axes().get_siblings(ax) != [ax], name
            assert ax.get_ylabel(), (name, ax.get_title())
        # x labels may be shared down a column; every column's bottom axes has one
        assert all(a.get_xlabel() for a in axes if a.get_subplotspec().is_last_row()), name
        notes = [x.get_text() for x in fig.texts if x.get_text() == plots.NOTE]
        assert notes == [plots.NOTE], name
        assert fig.get_figwidth() <= plots.MAX_WIDTH + 1e-9, name
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        for ax in axes:
            leg = ax.get_legend()
            if leg is not None:  # a legend beside or below its axes, not over the data
                box, area = leg.get_window_extent(renderer), ax.get_window_extent(renderer)
                assert not box.overlaps(area), (name, "legend over the data")
        plt.close(fig)


def test_regime_codes_are_explained_and_legible():
    from wormsym.display.plots import REGIME_KEY

    fig = _all_figures()["gaits"]
    (leg,) = fig.legends
    assert leg.get_title().get_text() == REGIME_KEY
    assert "+ forward" in REGIME_KEY and "- backward" in REGIME_KEY and "0 stuck" in REGIME_KEY
    assert min(t.get_fontsize() for t in leg.get_texts()) >= 8  # ~11 px at 100 dpi, not 5
    assert fig.get_figwidth() * fig.dpi <= 760  # shown at >= 90 % in a ~700 px column


def test_study_figures_have_one_panel_per_problem_and_gait():
    from wormsym.display.plots import figure_gaits, figure_sweep
    from wormsym.optimize.problem import Gait
    from wormsym.optimize.study import Row

    rows = [Row({}, "energy", None, "x"), Row({}, "energy", None, "y")]
    fig = figure_sweep([1, 2], {"energy": rows, "speed": rows}, "L")
    assert len(fig.axes) == 2
    assert [ax.get_title() for ax in fig.axes] == ["energy", "speed"]
    inch = Gait([[1.0, 0.8], [7.0, 0.0], [1.0, -0.8], [7.0, 0.0]], (0.0, 0.0), "inchworm")
    fig = figure_gaits([("a", inch), ("b", inch)], 0.1, 1.0, 16.0)
    assert len(fig.axes) >= 2


def _all_figures():
    """:func:`_build_figures` with pyplot's open-figure warning off: they are open together
    on purpose (more than its 20); :func:`_closed` closes them after each test."""
    import matplotlib.pyplot as plt

    with plt.rc_context({"figure.max_open_warning": 0}):
        return _build_figures()


@pytest.fixture(autouse=True)
def _closed():
    """Every test's figures closed after it: none accumulates toward pyplot's warning."""
    yield
    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")


def test_every_figure_holds_its_text():
    """Every figure of the book and of reproduce (the functions they call): each text inside
    the figure, none on another, no legend on a data line (wormsym.display.drawing's check)."""
    import matplotlib.pyplot as plt

    from wormsym.display.drawing import text_overlaps

    for name, fig in _all_figures().items():
        assert text_overlaps(fig) == [], name
        plt.close(fig)


def test_the_text_check_fails_on_a_figure_that_does_not_hold():
    import matplotlib.pyplot as plt

    from wormsym.display.drawing import text_overlaps

    figures = _all_figures()
    for name, other in figures.items():
        if name != "energy":
            plt.close(other)
    fig = figures["energy"]
    (ax,) = fig.axes
    ax.legend(loc="center")  # over the curves
    assert any("legend covers data line" in v for v in text_overlaps(fig))
    ax.set_title("a title far too long for its figure: " * 4)
    assert any("title" in v and "is clipped" in v for v in text_overlaps(fig))
    plt.close(fig)


def test_figure3_hatches_where_no_gait_and_dashes_the_printed_limit():
    """The hatched region is the ``feasible``-false part, labelled as derived; the printed
    K's limit, when given, is a dashed vertical line with a legend entry saying so."""
    import matplotlib.pyplot as plt

    g = np.linspace(0.05, 0.95, 10)
    P = np.add.outer(g, g)
    feasible = np.broadcast_to((g < 0.6)[:, None], P.shape)
    fig = plots.figure3(_map3(g, P, P > 9, feasible), "P_u", printed_T1r_max=0.4)
    (ax,) = [a for a in fig.axes if not hasattr(a, "_colorbar")]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "hatched: no feasible gait (STEP 4, as derived)" in labels
    assert any("printed K (erratum)" in t and "0.4000" in t for t in labels), labels
    dashed = [ln for ln in ax.lines if ln.get_linestyle() == "--" and len(ln.get_xdata()) == 2]
    assert [list(ln.get_xdata()) for ln in dashed if ln.get_label()[0] == "_"] == [[0.4, 0.4]]
    hatch = [c for c in ax.collections if list(getattr(c, "hatches", None) or []) == ["//"]]
    assert len(hatch) == 1
    # the hatched level set starts past the last feasible column
    (path,) = [p for p in hatch[0].get_paths() if len(p.vertices)]
    assert path.vertices[:, 0].min() >= g[g < 0.6].max() - 1e-12
    fig.canvas.draw()
    box = ax.get_legend().get_window_extent(fig.canvas.get_renderer())
    assert not box.overlaps(ax.get_window_extent(fig.canvas.get_renderer()))
    no_limit = plots.figure3(_map3(g, P, P > 9, feasible), "P_u")
    (ax2,) = [a for a in no_limit.axes if not hasattr(a, "_colorbar")]
    assert not any("printed K" in t.get_text() for t in ax2.get_legend().get_texts())
    plt.close(fig)
    plt.close(no_limit)


def test_held_raises_on_a_figure_that_does_not_hold_its_text():
    """The check the book's inline figures call before they are shown."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot([0, 1], [0, 1], label="a line")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1))
    assert plots.held(plots.nondimensional(fig)) is fig
    ax.legend(loc="center")  # over the line
    with pytest.raises(ValueError, match="legend covers data line"):
        plots.held(fig)
    plt.close(fig)


def test_held_takes_a_bare_figure():
    """``matplotlib.figure.Figure()`` (no pyplot, the Using page's way) has no renderer."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4, 3))
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1], label="a line")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1))
    assert plots.held(plots.nondimensional(fig)) is fig
