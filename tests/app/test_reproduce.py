"""wormsym.app.reproduce: the reproduction written as figures and tables, all or nothing."""

import json
import os

import numpy as np
import pytest

from wormsym.app import reproduce as app_reproduce
from wormsym.app.cli import main
from wormsym.paper import reproduce


@pytest.fixture(scope="module")
def rep():
    return reproduce.compute()


@pytest.mark.slow
def test_cli_reproduce_is_deterministic(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    assert main(["reproduce", "--out", str(a)]) == 0
    assert main(["reproduce", "--out", str(b)]) == 0
    assert (a / "results.json").read_bytes() == (b / "results.json").read_bytes()
    for name in ("figure2", "figure3", "figure4", "figure5"):
        assert (a / f"{name}.png").stat().st_size > 10_000
        assert (a / f"{name}.svg").read_text().startswith("<?xml")
    assert (a / "results.md").read_text().startswith("# Paper vs wormsym")


@pytest.mark.slow
def test_write_is_all_or_nothing_and_stays_in_out(rep, tmp_path):
    from wormsym.model.params import ParameterError

    out, outside = tmp_path / "out", tmp_path / "outside"
    outside.mkdir()
    (outside / "victim").write_text("precious")
    first = app_reproduce.write(rep, out)
    assert [p.rsplit("/", 1)[1] for p in first][-2:] == ["results.json", "results.md"]
    assert sorted(os.listdir(out)) == sorted(p.rsplit("/", 1)[1] for p in first)
    (out / "results.md").write_text("old table")
    (out / "figure5.svg").unlink()
    (out / "figure5.svg").symlink_to(outside / "victim")  # a later output: planted link
    with pytest.raises(ParameterError, match="figure5.svg is a symbolic link .* refused"):
        app_reproduce.write(rep, out, what="--out")
    assert (outside / "victim").read_text() == "precious"
    assert (out / "results.md").read_text() == "old table"  # the earlier outputs are kept
    assert sorted(os.listdir(out)) == sorted(p.rsplit("/", 1)[1] for p in first)


def test_every_figure_holds_its_text_and_names_its_constants(rep):
    import matplotlib.pyplot as plt

    from wormsym.display.drawing import text_overlaps

    figs = app_reproduce.figures(rep)
    assert list(figs) == ["figure2", "figure3", "figure4", "figure5"]
    for name, fig in figs.items():
        assert text_overlaps(fig) == [], name
        title = " ".join([fig.axes[0].get_title(), *(t.get_text() for t in fig.texts)])
        for c in ("T", "f_fw", "f_bw") if name != "figure2" else ("f_fw", "f_bw", "u1"):
            assert f"{c} = " in title, (name, c, title)
        plt.close(fig)
    for name in ("figure3", "figure4", "figure5"):
        assert f"f_u = {reproduce.PAPER.f_u:g}" in figs[name].axes[0].get_title()


def _rows_near(T1r, *marks, width=0.06):
    """Every 7th row of the grid and every row within ``width`` of a mark."""
    near = np.zeros(len(T1r), bool)
    for m in marks:
        near |= np.abs(T1r - m) < width
    return sorted(set(range(0, len(T1r), 7)) | set(np.flatnonzero(near).tolist()))


def test_figure3_hatching_agrees_with_evaluate(rep, capsys):
    """On a grid of figure 3's axes, the hatched region (the data the figure is drawn
    from: ``feasible`` false) is exactly where ``wormsym evaluate`` rejects the figure's
    point, and there it names the T1 condition (no v1 at all: no gait with that T1);
    elsewhere ``evaluate`` accepts the point and reports the figure's attainability of L.
    The rows near the printed K's limit (4/7) and the derived one (2/3) are all checked."""
    f3 = rep.fig3
    pt = f3["point"]
    eta = reproduce.PAPER.f_u / reproduce.PAPER.f_bw
    rows = _rows_near(f3["T1r"], (eta - 1) / (eta + 2), (eta - 1) / (eta + 1))
    cols = range(0, len(f3["Tminr"]), 25)
    c = reproduce.PAPER
    seen = set()
    for i in rows:
        for j in cols:
            args = ["evaluate", "--T", repr(c.T), "--f-bw", repr(c.f_bw), "--f-fw", repr(c.f_fw)]
            args += ["--f-u", repr(c.f_u), "--L", repr(c.L), "--json"]
            for k in ("T1", "u1", "v1", "Tmin"):
                args += [f"--{k}", repr(float(pt[k][i, j]))]
            code = main(args)
            out, err = capsys.readouterr()
            hatched = not f3["feasible"][i, j]
            assert (code != 0) == hatched, (f3["T1r"][i], f3["Tminr"][j], err)
            if hatched:
                assert code == 2 and "eqn_bound_final_T1" in err, err
            else:
                assert json.loads(out)["L_attainable"] == bool(f3["attainable"][i, j])
            seen.add(hatched)
    assert seen == {True, False}


def test_reproduce_beside_many_open_figures(tmp_path):
    """A caller with 18 figures open (a notebook, a test process): reproduce's four reach
    pyplot's warning count (it warns when the 21st opens), yet no RuntimeWarning, which the
    command line would raise as an internal error."""
    import matplotlib.pyplot as plt

    from wormsym.app.cli import main

    plt.close("all")
    figs = [plt.figure() for _ in range(18)]
    try:
        assert main(["reproduce", "--out", str(tmp_path / "r")]) == 0
    finally:
        for f in figs:
            plt.close(f)
