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
