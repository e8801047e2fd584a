"""wormsym.app.plots: figures saved as PNG and SVG, byte-for-byte reproducible."""

import numpy as np
import pytest

plots = pytest.importorskip("wormsym.app.plots")


def _fig():
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    return plots.figure4(t, np.array([1.0, 2.0, -1.0, -2.0, -2.0]), {"t2": 1.0}, "force")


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
