"""wormsym.display.drawing: ``simulate --plot`` and ``simulate --animate`` on both paths."""

import re
import shutil

import numpy as np
import pytest

from wormsym.app.cli import main
from wormsym.display import drawing, motion
from wormsym.model import crawler
from wormsym.optimize.chain_search import CrawlerSettings
from wormsym.simulate import crawler as runner

TWO_BLOCK = [
    "--T", "10", "--f-bw", "1", "--f-fw", "1/10", "--f-u", "5", "--L", "28",
    "--T1", "1/3", "--u1", "5", "--v1", "-7", "--Tmin", "2",
]  # fmt: skip
MAGIC = {"png": b"\x89PNG\r\n\x1a\n", "pdf": b"%PDF-", "svg": b"<?xml"}


def _stick_from_artists(fig, n):
    """Per block, the (start, end) of every shaded stick rectangle in the figure."""
    out = {}
    for ax in fig.axes:
        for coll in ax.collections:
            gid = coll.get_gid() or ""
            if gid.startswith("stick-"):
                ivs = []
                for path in coll.get_paths():
                    xs = path.vertices[:, 0]
                    ivs.append((float(xs.min()), float(xs.max())))
                out[int(gid.split("-")[1])] = sorted(ivs)
    assert sorted(out) == list(range(n))
    return out


def _stated(fig, name):
    """The values every text of ``fig`` states as ``name = value``."""
    texts = [t.get_text() for t in fig.texts]
    texts += [t.get_text() for ax in fig.axes for t in (ax.title, *ax.texts)]
    return [v for t in texts for v in re.findall(rf"(?<![\w/]){re.escape(name)} = ([^,\s):]+)", t)]


def _simulators_stick(run, i):
    """Block i's stuck modes straight from the simulator, merged where they touch."""
    ivs = []
    for r in run.history:
        for m in r.modes(i):
            if m["state"] != "stuck":
                continue
            a, b = float(m["start"]), float(m["end"])
            if ivs and ivs[-1][1] == a:
                ivs[-1] = (ivs[-1][0], b)
            else:
                ivs.append((a, b))
    return ivs


@pytest.mark.parametrize("name, periods", [("three-piece", 3), ("wave-5", None), ("inchworm", 2)])
def test_stick_shading_is_the_simulators_stick_intervals(name, periods):
    run = runner.simulate_model(crawler.load_model(name), periods=periods)
    fig = drawing.plot_motion(motion.from_crawler_run(run))
    got = _stick_from_artists(fig, run.result.n)
    some = False
    for i in range(run.result.n):
        want = _simulators_stick(run, i)
        some |= bool(want)
        assert len(got[i]) == len(want)
        np.testing.assert_allclose(got[i], want, rtol=0, atol=1e-12)
    assert some  # the check saw stick intervals
    # the excursion marks: the report's extremes, at their times
    rep = run.report()
    for k in range(run.result.n - 1):
        (line,) = [a for ax in fig.axes for a in ax.lines if a.get_gid() == f"E-{k}"]
        e = run.result.excursion_extrema(k)
        np.testing.assert_allclose(line.get_xdata(), [float(e["t_min"]), float(e["t_max"])])
        np.testing.assert_allclose(
            line.get_ydata(), [rep["excursion_min"][k], rep["excursion_max"][k]]
        )
    for k in range(run.result.n - 1):  # each E_k stated once, in the column's heading
        assert _stated(fig, f"E_{k}") == [f"{rep['E'][k]:.6g}"]


@pytest.mark.parametrize(
    "name, kw",
    [
        ("paper", {}),
        ("inchworm", {"route": "ivp"}),
        ("wave-5", {}),
        ("three-piece", {"periods": 3}),
    ],
)
def test_every_model_plot_holds_its_text_and_states_what_the_gait_achieves(name, kw):
    run = runner.simulate_model(crawler.load_model(name), **kw)
    m = motion.from_crawler_run(run)
    rep = run.report()
    for positions in ("relative", "absolute"):
        fig = drawing.plot_motion(m, positions)
        assert drawing.text_overlaps(fig) == [], (name, positions)
    # X, V and P_u stated as the simulator's report has them (its own sums of the pieces)
    T, X = rep["period"], rep["X"]
    P_u = sum(rep["actuator_work"]) / (2 * T * X)
    got = drawing.performance(m)
    assert got["X"] == pytest.approx(X, rel=1e-9, abs=1e-12)
    assert got["V"] == pytest.approx(rep["V"], rel=1e-9, abs=1e-12)
    assert got["P_u"] == pytest.approx(P_u, rel=1e-7)
    assert got["A_per_X"] == pytest.approx(sum(rep["actuator_work"]) / X, rel=1e-7)
    for key, want in (("X", X), ("V", rep["V"]), ("P_u", P_u)):
        assert _stated(fig, key) == [f"{want:.6g}"], key
    assert _stated(fig, "T") == [f"{T:g}"]


def test_the_two_block_plot_holds_its_text_and_names_every_constant():
    from wormsym.design import EXAMPLE_POINT, simulate_gait
    from wormsym.simulate.result import summary

    for kind in ("optimal", "constant"):
        run = simulate_gait(EXAMPLE_POINT, kind)
        fig = drawing.plot_motion(motion.from_gait_run(run))
        assert drawing.text_overlaps(fig) == [], kind
        p = EXAMPLE_POINT
        for c in ("T", "L", "f_fw", "f_bw", "f_u"):
            assert _stated(fig, c)[0] == f"{float(getattr(p, c)):g}", (kind, c)
        s = summary(run.result, float(p.T))  # the simulator's W = A / 2 over the period
        assert _stated(fig, "P_u") == [f"{s['W'] / (float(p.T) * s['X']):.6g}"]
        assert _stated(fig, "X") == [f"{s['X']:.6g}"]


def test_the_text_check_fails_on_a_planted_overlap():
    """Each rule of text_overlaps, broken once on a figure that holds."""
    run = runner.simulate_model(crawler.load_model("three-piece"), periods=3)
    m = motion.from_crawler_run(run)

    def planted(plant):
        fig = drawing.plot_motion(m)
        assert drawing.text_overlaps(fig) == []
        plant(fig)
        return drawing.text_overlaps(fig)

    def on_title(fig):  # a text moved onto another
        t = fig.axes[0].title
        fig.axes[0].text(*t.get_position(), t.get_text(), transform=t.get_transform())

    found = planted(on_title)
    assert any(v.startswith("axes 0 title") and "overlaps axes 0 text" in v for v in found)

    def off_edge(fig):
        fig.text(0.98, 0.5, "a note that runs off the edge", ha="left")

    assert any("is clipped" in v for v in planted(off_edge))

    def legend_inside(fig):  # the old place: upper left, over the data
        fig.axes[0].legend(loc="upper left", fontsize=7)

    assert any("axes 0 legend covers data line" in v for v in planted(legend_inside))

    def on_arrow(fig):  # the old E_k place: on the arrows at the right end
        ax = fig.axes[3]
        arrow = ax.texts[0].arrow_patch
        x, y = arrow.get_transform().transform_path(arrow.get_path()).vertices.mean(axis=0)
        ax.annotate("E_0 = 1.23", (x, y), xycoords="figure pixels", ha="center")

    assert any("lies on the arrow" in v for v in planted(on_arrow))


def test_the_figure_has_labels_and_says_units_once():
    run = runner.simulate_model(crawler.load_model("inchworm"))
    fig = drawing.plot_motion(motion.from_crawler_run(run), positions="absolute")
    assert all(ax.get_ylabel() for ax in fig.axes)
    assert fig.axes[-1].get_xlabel() == "time t"
    texts = [t.get_text() for t in fig.texts] + [t.get_text() for a in fig.axes for t in a.texts]
    assert sum("nondimensional units" in t for t in texts) == 1
    with pytest.raises(ValueError, match="positions"):
        drawing.plot_motion(motion.from_crawler_run(run), positions="polar")


@pytest.mark.slow
@pytest.mark.parametrize("fmt", ["png", "svg", "pdf"])
def test_plot_files_have_their_format_on_both_paths(fmt, tmp_path, capsys):
    for args in (["--model", "wave-5"], TWO_BLOCK, ["--model", "inchworm", "--route", "ivp"]):
        out = tmp_path / f"motion.{fmt}"
        assert main(["simulate", *args, "--plot", str(out)]) == 0, capsys.readouterr().err
        data = out.read_bytes()
        assert data.startswith(MAGIC[fmt]), data[:20]
        if fmt == "svg":
            assert b"<svg" in data and b'id="stick-0"' in data
        out.unlink()
    capsys.readouterr()


def test_the_two_block_plot_shades_the_pieces_stick_intervals():
    """The two-block route's pieces (the designs' gaits slide throughout; the inchworm
    force through the same two-block simulator makes each block stick in turn)."""
    from wormsym.design import EXAMPLE_POINT, GaitRun, simulate_gait
    from wormsym.simulate import PiecewiseConstant, simulate

    f = PiecewiseConstant((0, 1, 10, 11, 20), (0.8, 0, -0.8, 0), periodic=True)
    y0 = (0.0, 0.0, 0.0, 0.0)
    res = simulate((0.1, 1.0), f, y0, periods=1)
    p = EXAMPLE_POINT.__class__(**{**EXAMPLE_POINT.as_dict(), "T": 20})
    runs = [GaitRun(p, "inchworm force", {}, [], f, y0, res, False)]
    runs.append(simulate_gait(EXAMPLE_POINT, "optimal"))
    seen = 0
    for run in runs:
        fig = drawing.plot_motion(motion.from_gait_run(run))
        got = _stick_from_artists(fig, 2)
        for i in (0, 1):
            want = []
            for pc in run.result.pieces:
                if pc.regime[i] == 0 and pc.t1 > pc.t0:
                    if want and abs(want[-1][1] - pc.t0) < 1e-12:
                        want[-1] = (want[-1][0], pc.t1)
                    else:
                        want.append((pc.t0, pc.t1))
            np.testing.assert_allclose(got[i], want, rtol=0, atol=1e-12)
            seen += len(want)
    assert seen >= 2  # the inchworm force: each block sticks


@pytest.fixture
def few_frames(monkeypatch):
    monkeypatch.setattr(drawing, "FRAMES_PER_PERIOD", 6)


def test_html_animation_is_offline_and_has_frames(tmp_path, capsys, few_frames):
    out = tmp_path / "a.html"
    rc = main(["simulate", "--model", "three-piece", "--periods", "2", "--animate", str(out)])
    assert rc == 0, capsys.readouterr().err
    page = out.read_text()
    assert not re.search(r"https?://", page)  # no CDN, no script or stylesheet from the net
    assert "<script" in page and "fa fa-" not in page
    frames = re.findall(r"data:image/png;base64,", page)
    assert len(frames) == 12


@pytest.mark.slow
def test_gif_animation_has_frames_on_both_paths(tmp_path, capsys, few_frames):
    from PIL import Image

    for args in (TWO_BLOCK, ["--model", "inchworm"]):
        out = tmp_path / "a.gif"
        assert main(["simulate", *args, "--animate", str(out)]) == 0, capsys.readouterr().err
        with Image.open(out) as im:
            assert im.format == "GIF" and im.n_frames == 6
        out.unlink()


def test_mp4_without_ffmpeg_is_one_line(tmp_path, capsys, monkeypatch):

    monkeypatch.setattr(shutil, "which", lambda name, *a, **k: None)
    rc = main(["simulate", "--model", "inchworm", "--animate", str(tmp_path / "a.mp4")])
    out, err = capsys.readouterr()
    assert rc == 2 and out == "" and err.count("\n") == 1 and "ffmpeg" in err


def test_offline_html_replaces_the_cdn_icons():
    page = (
        '<link rel="stylesheet"\nhref="https://maxcdn.bootstrapcdn.com/font-awesome/4.4.0/'
        'css/font-awesome.min.css">\n<button><i class="fa fa-play"></i></button>'
        '<button><i class="fa fa-play fa-flip-horizontal"></i></button>'
    )
    out = drawing.offline_html(page)
    assert "http" not in out and "&#x25B6;" in out and "&#x25C0;" in out


# -- optimize --plot / --animate ------------------------------------------------------------

OPT_ENERGY = ["optimize", "--problem", "energy", "--T", "10", "--f-bw", "1", "--f-fw", "1/10"]
OPT_ENERGY += ["--f-u", "5", "--L", "45", "--fast", "--quiet"]


def _columns_stick(fig, prefix, n):
    """Per block, the stick rectangles of one column (gid ``<prefix>stick-<i>``)."""
    out = {}
    for ax in fig.axes:
        for coll in ax.collections:
            gid = coll.get_gid() or ""
            if gid.startswith(prefix + "stick-"):
                i = int(gid.rsplit("-", 1)[1])
                out[i] = sorted(
                    (float(p.vertices[:, 0].min()), float(p.vertices[:, 0].max()))
                    for p in coll.get_paths()
                )
    assert sorted(out) == list(range(n)), out
    return out


def _two_block_stick(segments, state0, f_fw, f_bw, periods):
    """Each block's stuck pieces of a gait, simulated here from its segments alone."""
    from wormsym.simulate import PiecewiseConstant, simulate

    br = np.concatenate([[0.0], np.cumsum([d for d, _ in segments])])
    f = PiecewiseConstant(tuple(br), tuple(float(v) for _, v in segments), True)
    res = simulate((f_fw, f_bw), f, (0.0, 0.0, *state0), periods=periods)
    assert res.t1 == pytest.approx(periods * br[-1])
    want = {0: [], 1: []}
    for pc in res.pieces:
        for i in (0, 1):
            if pc.regime[i] == 0 and pc.t1 > pc.t0:
                w = want[i]
                if w and abs(w[-1][1] - pc.t0) < 1e-12:
                    w[-1] = (w[-1][0], pc.t1)
                else:
                    w.append((pc.t0, pc.t1))
    return want


def test_optimize_plot_puts_the_paper_class_beside_and_shades_the_simulators_sticks():
    from wormsym.optimize import Constants, Problem, optimize

    c = Constants(T=10, f_bw=1, f_fw=0.1, f_u=5, L=45)
    res = optimize(Problem("energy", "equal", c), fast=True)
    assert res.paper_class is not None  # this point has a paper's class gait
    heads = motion.optimize_motions(res)
    assert [h.split(":")[0] for h, _ in heads] == ["returned gait (optimal)", "paper's class gait"]
    fig = drawing.plot_motions(heads, optimum=res)
    assert fig.get_size_inches()[0] <= 10.4  # two columns and the legends
    assert drawing.text_overlaps(fig) == []
    # the top panel: each gait's value (bars) beside the proved bound, status and gap
    top = fig.axes[-1]
    (bound,) = [ln for ln in top.lines if ln.get_gid() == "bound"]
    assert set(bound.get_xdata()) == {res.bound}
    bars = sorted((p.get_y(), p.get_width()) for p in top.patches)
    assert [w for _, w in bars] == [res.paper_class.P_u, res.value]  # paper's below
    title = top.get_title()
    assert f"status {res.status}" in title and f"gap {100 * res.gap:.3g} %" in title
    assert f"proved lower bound {res.bound:.6g}" in title
    assert top.get_xlabel() == "P_u (energy per distance)"
    # the returned gait's P_u as the optimizer measured it (one period from its start)
    assert drawing.performance(heads[0][1])["P_u"] == pytest.approx(res.value, rel=1e-6)
    seen = 0
    for prefix, g in (("", res.gait), ("c1-", res.paper_class)):
        got = _columns_stick(fig, prefix, 2)
        want = _two_block_stick(g.segments, g.state0, 0.1, 1.0, motion.OPTIMIZE_PERIODS)
        for i in (0, 1):
            assert len(got[i]) == len(want[i])
            np.testing.assert_allclose(got[i], want[i], rtol=0, atol=1e-9)
            seen += len(want[i])
    assert seen >= 4
    # the returned gait's excursion marks: E = L on the reported (last) period
    assert _stated(fig, "E_0") == ["45", "45"]


def test_optimize_model_plot_shades_the_exact_runs_sticks():
    from wormsym.model.crawler import load_model
    from wormsym.optimize.chain_search import solve_crawler

    res = solve_crawler(
        load_model("three-piece"), "energy", 3, 4, settings=CrawlerSettings(starts=0)
    )
    [(head, m)] = motion.optimize_motions(res)
    assert "three-piece" in head and res.run.periods == motion.OPTIMIZE_PERIODS
    fig = drawing.plot_motions([(head, m)], optimum=res)
    assert drawing.text_overlaps(fig) == []
    assert f"status {res.status}" in fig.axes[-1].get_title()
    assert drawing.performance(m)["P_u"] == pytest.approx(res.value, rel=1e-6)
    got = _stick_from_artists(fig, 3)
    for i in range(3):
        want = _simulators_stick(res.run, i)
        assert len(got[i]) == len(want)
        np.testing.assert_allclose(got[i], want, rtol=0, atol=1e-12)
    assert any(got.values())


@pytest.mark.slow
def test_optimize_writes_plot_and_animation_files(tmp_path, capsys, few_frames):
    from PIL import Image

    svg, html = tmp_path / "o.svg", tmp_path / "o.html"
    assert main([*OPT_ENERGY, "--plot", str(svg), "--animate", str(html)]) == 0
    capsys.readouterr()
    data = svg.read_bytes()
    assert data.startswith(MAGIC["svg"]) and b'id="stick-0"' in data and b'id="c1-stick-1"' in data
    page = html.read_text()
    assert not re.search(r"https?://", page) and len(re.findall(r"data:image/png;base64,", page))
    png, gif = tmp_path / "m.png", tmp_path / "m.gif"
    argv = ["optimize", "--model", "three-piece", "--problem", "energy", "--L", "4", "--fast"]
    assert main([*argv, "--quiet", "--plot", str(png), "--animate", str(gif)]) == 0
    assert png.read_bytes().startswith(MAGIC["png"])
    with Image.open(gif) as im:
        assert im.format == "GIF" and im.n_frames == 6 * motion.OPTIMIZE_PERIODS
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.gif", "m.png", "o.html", "o.svg"]


def test_optimize_output_errors_come_before_the_search(tmp_path, capsys):
    rc = main([*OPT_ENERGY, "--plot", str(tmp_path / "no-such-dir" / "o.png")])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "does not exist" in err
    rc = main([*OPT_ENERGY, "--animate", str(tmp_path / "o.txt")])
    assert rc == 2 and "suffix picks the format" in capsys.readouterr().err


# -- the book's two animations: tests/test_book.py::test_using_page_animations_play_offline
#    plays them in the built book (the build executes the page once)


def test_blitted_frames_hold_the_moving_artists_in_every_frame_format():
    import io

    import pytest
    from PIL import Image

    from wormsym.display.drawing import _BlittedFrames, _new_figure

    fig = _new_figure((2.0, 1.0), 50)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    (moving,) = ax.plot([0, 1], [0.5, 0.5], color="red", lw=8)
    frames = _BlittedFrames(fig, [moving])
    frames.render()
    for fmt in ("png", "jpeg", "tiff"):
        buf = io.BytesIO()
        frames.savefig(buf, format=fmt)
        im = Image.open(io.BytesIO(buf.getvalue())).convert("RGB")
        r, g, b = im.getpixel((50, 25))  # the moving line, drawn over the background
        assert r > 200 and g < 80 and b < 80, (fmt, (r, g, b))
    raw = io.BytesIO()
    frames.savefig(raw, format="rgba")
    assert len(raw.getvalue()) == 100 * 50 * 4
    with pytest.raises(ValueError, match="not 'svg'"):
        frames.savefig(io.BytesIO(), format="svg")
