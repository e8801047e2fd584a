"""wormsym.verbs.book: the build log read as chapter progress, and the offline standalone report.

The built book is checked in tests/test_book.py; its browser set-up (network blocked) is
reused here for the report.
"""

import functools
import http.server
import json
import re
import threading
from html.parser import HTMLParser
from pathlib import Path

import pytest

from tests.test_book import CHROMIUM, DRIVER, _load, browser  # noqa: F401 (a fixture)

ROOT = Path(__file__).resolve().parents[2]


def test_chapter_progress_lines():
    from wormsym.verbs.book import chapter_progress

    p = ROOT / "derivations" / "01-model.md"
    assert chapter_progress(f"{p}: Executing notebook using local CWD [mystnb]", ROOT) == (
        "executing derivations/01-model ..."
    )
    assert chapter_progress(f"{p}: Executed notebook in 12.34 seconds [mystnb]", ROOT) == (
        "derivations/01-model: executed in 12.3 s"
    )
    assert "cached" in chapter_progress(f"{p}: Using cached notebook: ID=3 [mystnb]", ROOT)
    assert chapter_progress("reading sources... [ 50%] derivations/01-model", ROOT) is None


class _Resources(HTMLParser):
    """The ``src`` of every ``<script>`` and the ``href`` of every ``<link>``."""

    def __init__(self):
        super().__init__()
        self.urls: list[str] = []

    def handle_starttag(self, tag, attrs):
        want = {"script": "src", "link": "href"}.get(tag)
        for k, v in attrs:
            if k == want and v:
                self.urls.append(v)


def test_copied_mathjax_is_complete(tmp_path):
    pytest.importorskip("jupyter_book", reason="the book extra is not installed")
    from wormsym.verbs.book import copy_mathjax

    script = copy_mathjax(tmp_path / "mathjax")
    assert script == tmp_path / "mathjax" / "tex-chtml.js" and script.stat().st_size > 100_000
    assert list((tmp_path / "mathjax" / "output" / "chtml" / "fonts" / "woff-v2").glob("*.woff"))
    assert (tmp_path / "mathjax" / "input" / "tex" / "extensions" / "cancel.js").exists()


@pytest.fixture(scope="module")
def report():
    pytest.importorskip("jupyter_book", reason="the book extra is not installed")
    from wormsym.verbs.book import build

    return build(report=True)[1]  # as `wormsym book` makes it: from the book's execution


@pytest.mark.slow
def test_report_names_no_remote_script_or_stylesheet(report):
    html = report.read_text()
    parser = _Resources()
    parser.feed(html)
    assert "mathjax/tex-chtml.js" in parser.urls
    remote = [u for u in parser.urls if re.match(r"(https?:)?//", u)]
    assert remote == []
    for u in parser.urls:  # every local one is there
        assert (report.parent / u).exists(), u
    assert "cdnjs" not in html and "require.js" not in html


@pytest.mark.slow
def test_report_typesets_its_math_offline(report, browser):  # noqa: F811 (the fixture)
    """Headless Chromium, network blocked: MathJax runs from the copy, no raw TeX is left."""
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(report.parent))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    try:
        base = f"http://127.0.0.1:{httpd.server_address[1]}"
        _load(browser, f"{base}/{report.name}")
        assert browser.execute_script("return !!(window.MathJax && MathJax.version)")
        assert browser.execute_script("return MathJax.version").startswith("3.")
        n = browser.execute_script("return document.querySelectorAll('mjx-container').length")
        assert n > 10
        body = browser.execute_script(
            "const k = document.body.cloneNode(true); k.querySelectorAll('pre, code, "
            "mjx-container, script, style, .highlight').forEach(e => e.remove());"
            "return k.innerText"
        )
        assert "\\frac" not in body and "\\displaystyle" not in body
        assert re.search(r"\$[^$\n]+\$", body) is None, re.search(r"\$[^$\n]+\$", body)
        remote = browser.execute_script(
            "return performance.getEntriesByType('resource').map(e => e.name)"
            ".filter(u => !u.startsWith(location.origin) && !/^(data|blob):/.test(u))"
        )
        assert remote == []
        fonts = browser.execute_script(
            "return performance.getEntriesByType('resource').map(e => e.name)"
            ".filter(u => u.includes('/woff-v2/'))"
        )
        assert fonts, "MathJax's fonts were not loaded from the copy"
    finally:
        httpd.shutdown()


# -- the book's execution: the toc's notebooks, chapters executed ahead, the report's key --


def test_notebook_sources_are_the_toc_documents_with_a_jupytext_header():
    pytest.importorskip("myst_nb", reason="the book extra is not installed")
    from wormsym.verbs.book import notebook_sources

    toc = (ROOT / "book" / "_toc.yml").read_text()
    names = re.findall(r"^\s*(?:root|- file):\s*(\S+)\s*$", toc, re.M)
    want = [
        ROOT / f"{n}.md"
        for n in names
        if (ROOT / f"{n}.md").read_text().startswith("---\njupytext:")
    ]
    got = notebook_sources()
    assert got == want
    assert ROOT / "derivations" / "10-optimality.md" in got
    assert ROOT / "book" / "api" / "index.md" not in got  # a plain page: nothing to execute


def _fake_report_root(tmp_path):
    root = tmp_path / "repo"
    (root / "wormsym" / "sub").mkdir(parents=True)
    (root / "wormsym" / "a.py").write_text("A = 1\n")
    (root / "wormsym" / "sub" / "data.toml").write_text("x = 1\n")
    (root / "derivations").mkdir()
    (root / "derivations" / "07-simulations.md").write_text("# chapter\n")
    return root


def _fake_tools(monkeypatch, fail=None):
    """Record the report's tool runs; write their outputs as the tools would."""
    from wormsym.verbs import book

    calls = []

    class Done:
        def __init__(self, rc):
            self.returncode, self.stderr = rc, "boom" if rc else ""

    def run(cmd, **kw):
        calls.append(Path(cmd[0]).name)
        if Path(cmd[0]).name == "jupyter-nbconvert":
            if fail and fail():
                return Done(1)
            nb = Path(cmd[-1])
            executes = "--execute" in cmd
            (nb.parent / "simulations.html").write_text(f"<html>{len(calls)}{executes}</html>")
        return Done(0)

    def mathjax(dest):
        dest.mkdir(parents=True, exist_ok=True)
        (dest / "tex-chtml.js").write_text("//")
        return dest / "tex-chtml.js"

    monkeypatch.setattr(book.subprocess, "run", run)
    monkeypatch.setattr(book, "_tool", lambda name: f"/bin/{name}")
    monkeypatch.setattr(book, "copy_mathjax", mathjax)
    return calls


def test_report_is_executed_again_only_when_an_input_changed(tmp_path, monkeypatch):
    from wormsym.verbs import book

    root = _fake_report_root(tmp_path)
    calls = _fake_tools(monkeypatch)
    out = book.build_report(root)
    assert calls == ["jupytext", "jupyter-nbconvert"] and out.read_text() == "<html>2True</html>"
    stamp = root / "_build" / "report" / "simulations.inputs-sha256"
    assert re.fullmatch(r"[0-9a-f]{64}\n", stamp.read_text())  # text, beside the report
    assert book.report_is_current(root)
    book.build_report(root)
    assert len(calls) == 2  # nothing changed: not executed again
    for change in (
        lambda: (root / "derivations" / "07-simulations.md").write_text("# changed\n"),
        lambda: (root / "wormsym" / "a.py").write_text("A = 2\n"),
        lambda: (root / "wormsym" / "sub" / "data.toml").write_text("x = 2\n"),
        lambda: (root / "wormsym" / "b.py").write_text(""),  # a new module
        lambda: (root / "_build" / "report" / "simulations.html").unlink(),
        lambda: (root / "_build" / "report" / "mathjax" / "tex-chtml.js").unlink(),
    ):
        change()
        assert not book.report_is_current(root)
        n = len(calls)
        book.build_report(root)
        assert len(calls) == n + 2 and book.report_is_current(root)
    # caches of the package do not count
    (root / "wormsym" / "__pycache__").mkdir()
    (root / "wormsym" / "__pycache__" / "a.cpython-311.pyc").write_bytes(b"\0")
    assert book.report_is_current(root)
    # force executes anyway
    n = len(calls)
    book.build_report(root, force=True)
    assert len(calls) == n + 2


def test_a_report_from_an_executed_chapter_is_converted_not_executed(tmp_path, monkeypatch):
    import nbformat

    from wormsym.verbs import book

    root = _fake_report_root(tmp_path)
    calls = _fake_tools(monkeypatch)
    nb = nbformat.v4.new_notebook(
        cells=[
            nbformat.v4.new_code_cell(
                "1 + 1",
                outputs=[
                    nbformat.v4.new_output("execute_result", {"text/plain": "2"}, execution_count=1)
                ],
            )
        ]
    )
    out = book.build_report(root, executed=nb)
    assert calls == ["jupyter-nbconvert"] and out.read_text() == "<html>1False</html>"
    written = nbformat.reads(
        (root / "_build" / "report" / "simulations.ipynb").read_text(), as_version=4
    )
    assert written.cells[0].outputs[0]["data"]["text/plain"] == "2"
    assert book.report_is_current(root)


def test_executed_chapter_is_none_without_the_books_execution(tmp_path):
    pytest.importorskip("jupyter_cache", reason="the book extra is not installed")
    from wormsym.verbs import book

    root = _fake_report_root(tmp_path)
    (root / "book").mkdir(exist_ok=True)
    (root / "book" / "_config.yml").write_text("parse:\n  myst_enable_extensions: []\n")
    assert book.executed_chapter(book.REPORT_CHAPTER, root) is None  # no cache at all
    from jupyter_cache import get_cache

    get_cache(str(root / "_build" / ".jupyter_cache"))  # an empty cache
    assert book.executed_chapter(book.REPORT_CHAPTER, root) is None


def test_a_failed_report_leaves_no_stamp(tmp_path, monkeypatch):
    from wormsym.verbs import book

    root = _fake_report_root(tmp_path)
    failing = [True]
    calls = _fake_tools(monkeypatch, fail=lambda: failing[0])
    with pytest.raises(book.BuildError, match="nbconvert failed"):
        book.build_report(root)
    assert not (root / "_build" / "report" / "simulations.inputs-sha256").exists()
    assert not book.report_is_current(root)
    failing[0] = False
    book.build_report(root)
    assert book.report_is_current(root) and calls.count("jupyter-nbconvert") == 2
    # a later failure removes the stamp first: the old report is not taken for current
    (root / "wormsym" / "a.py").write_text("A = 3\n")
    failing[0] = True
    with pytest.raises(book.BuildError):
        book.build_report(root)
    assert not book.report_is_current(root)


CHAPTER = (
    "---\njupytext:\n  text_representation:\n    extension: .md\n    format_name: myst\n"
    "kernelspec:\n  display_name: Python 3\n  language: python\n  name: python3\n---\n"
    "# {title}\n\nSome $x$ math.\n\n```{{code-cell}} ipython3\n{code}\n```\n"
)


@pytest.mark.slow
def test_chapters_are_executed_ahead_into_the_books_cache(tmp_path):
    pytest.importorskip("jupyter_cache", reason="the book extra is not installed")
    from jupyter_cache import get_cache
    from myst_nb.core.read import read_myst_markdown_notebook
    from myst_parser.config.main import MdParserConfig

    from wormsym.verbs.book import pre_execute

    root = tmp_path
    (root / "book").mkdir()
    (root / "book" / "_config.yml").write_text(
        "parse:\n  myst_enable_extensions: [dollarmath, amsmath, colon_fence]\n"
        "execute:\n  timeout: 60\n"
    )
    (root / "book" / "_toc.yml").write_text(
        "format: jb-book\nroot: book/intro\nparts:\n  - caption: c\n    chapters:\n"
        "      - file: book/a\n      - file: book/b\n"
        "      - file: book/bad\n      - file: book/plain\n"
    )
    (root / "book" / "intro.md").write_text("# intro\n")
    (root / "book" / "plain.md").write_text("# plain\n")
    texts = {
        "a": CHAPTER.format(title="A", code="print(6 * 7)"),
        "b": CHAPTER.format(title="B", code="import os\nprint(os.path.basename(os.getcwd()))"),
        "bad": CHAPTER.format(title="Bad", code="assert 1 == 2, 'a wrong formula'"),
    }
    for name, text in texts.items():
        (root / "book" / f"{name}.md").write_text(text)
    seen = []
    done = pre_execute(root, jobs=2, progress=seen.append)
    assert sorted(done) == ["book/a", "book/b", "book/bad"]
    assert any("book/bad: failed" in line for line in seen), seen
    cache = get_cache(str(root / "_build" / ".jupyter_cache"))
    config = MdParserConfig(enable_extensions={"dollarmath", "amsmath", "colon_fence"})

    def outputs(name):
        path = root / "book" / f"{name}.md"
        nb = read_myst_markdown_notebook(
            path.read_text(), config=config, add_source_map=True, path=path
        )
        _, merged = cache.merge_match_into_notebook(nb)  # myst-nb's lookup: KeyError if absent
        return "".join(o.get("text", "") for c in merged.cells for o in c.get("outputs", []))

    assert outputs("a") == "42\n"
    assert outputs("b") == "book\n"  # executed in the chapter's folder, as myst-nb does
    with pytest.raises(KeyError):
        outputs("bad")  # left out: the build executes it again and reports the error
    # cached chapters are not executed again; the failed one is
    assert sorted(pre_execute(root, jobs=2, progress=seen.append)) == ["book/bad"]


@pytest.mark.slow
def test_one_kernel_runs_chapter_after_chapter_and_each_starts_clean(tmp_path):
    """One job: one kernel for every chapter (its process id is the same), yet a chapter
    sees no name of the one before, runs in its own folder with no figure open and the
    kernel's own matplotlib backend, and its execution counts start at 1; after a failed
    chapter the next one gets a new kernel."""
    pytest.importorskip("jupyter_cache", reason="the book extra is not installed")
    from jupyter_cache import get_cache
    from myst_nb.core.read import read_myst_markdown_notebook
    from myst_parser.config.main import MdParserConfig

    from wormsym.verbs.book import pre_execute

    root = tmp_path
    for d in ("book", "derivations", "_build"):
        (root / d).mkdir()
    (root / "book" / "_config.yml").write_text(
        "parse:\n  myst_enable_extensions: [dollarmath]\nexecute:\n  timeout: 60\n"
    )
    chapters = ["derivations/a", "book/b", "derivations/bad", "book/c"]
    (root / "book" / "_toc.yml").write_text(
        "format: jb-book\nroot: book/intro\nparts:\n  - caption: c\n    chapters:\n"
        + "".join(f"      - file: {c}\n" for c in chapters)
    )
    (root / "book" / "intro.md").write_text("# intro\n")
    report = (
        "import os, sys, matplotlib\n"
        "plt = sys.modules.get('matplotlib.pyplot')\n"
        "print(os.getpid(), 'secret' in globals(), os.path.basename(os.getcwd()), "
        "len(plt.get_fignums()) if plt else 0, matplotlib.get_backend())\n"
    )
    texts = {
        "derivations/a": report + "secret = 42",
        "derivations/bad": "secret = 1\nassert 1 == 2, 'a wrong formula'",
        # c leaves a name, a figure, another backend and another folder behind
        "book/c": report + "import matplotlib.pyplot as plt\nplt.figure()\n"
        "matplotlib.use('agg')\nplt.figure()\nsecret = 42\nos.chdir('/')",
        "book/b": report,
    }
    for name, code in texts.items():
        (root / f"{name}.md").write_text(CHAPTER.format(title=name, code=code))
    # the order a, bad, c, b: the last build's times, longest first
    (root / "_build" / ".wormsym-chapter-seconds.json").write_text(
        '{"derivations/a": 4, "derivations/bad": 3, "book/c": 2, "book/b": 1}'
    )
    seen = []
    done = pre_execute(root, jobs=1, progress=seen.append)
    order = [line.split(":")[0] for line in seen if ": executed in" in line or ": failed" in line]
    assert order == ["derivations/a", "derivations/bad", "book/c", "book/b"], seen
    assert sorted(done) == sorted(chapters)
    cache = get_cache(str(root / "_build" / ".jupyter_cache"))
    config = MdParserConfig(enable_extensions={"dollarmath"})

    def cell(name):
        path = root / f"{name}.md"
        nb = read_myst_markdown_notebook(
            path.read_text(), config=config, add_source_map=True, path=path
        )
        _, merged = cache.merge_match_into_notebook(nb)
        assert [c.source for c in merged.cells] == [c.source for c in nb.cells]  # no prelude
        (code,) = [c for c in merged.cells if c.cell_type == "code"]
        out = "".join(o.get("text", "") for o in code.outputs if o.get("name") == "stdout")
        return code.execution_count, out.split()

    count_a, (pid_a, *seen_a) = cell("derivations/a")
    count_c, (pid_c, *seen_c) = cell("book/c")
    count_b, (pid_b, *seen_b) = cell("book/b")
    backend = seen_a[-1]
    assert "inline" in backend  # the kernel's own
    assert seen_a == ["False", "derivations", "0", backend]
    assert seen_c == ["False", "book", "0", backend]  # a new kernel after the failure
    assert seen_b == ["False", "book", "0", backend]  # c's kernel, c's traces gone
    assert count_a == count_b == count_c == 1
    assert pid_c == pid_b != pid_a  # the failure took its kernel down; c and b share one


# -- the Explore page's own JavaScript under Node.js ---------------------------------------

EXPLORE_JS = ROOT / "book" / "_static" / "wormsym_explore.js"


def _explore_under_node(tmp_path, points):
    """Run the page's core (place, firstViolation, arcs) under Node.js at ``points``."""
    import json
    import shutil
    import subprocess

    node = shutil.which("node")
    if not node:
        pytest.skip("node (Node.js) is not installed: the Explore page's script is not run")
    from wormsym.verbs.book import explore_sources

    for name, text in explore_sources().items():
        (tmp_path / name).write_text(text)
    shutil.copy(EXPLORE_JS, tmp_path / EXPLORE_JS.name)
    (tmp_path / "run.js").write_text(
        'const W = require("./wormsym.js");\n'
        'require("./wormsym_explore_data.js");\n'
        "const D = globalThis.wormsymExplore;\n"
        'const C = require("./wormsym_explore.js");\n'
        f"const pts = {json.dumps(points)};\n"
        "console.log(JSON.stringify(pts.map((r) => {\n"
        "  const p = C.place(W, D, r);\n"
        "  const bad = C.firstViolation(W, p);\n"
        "  const v = bad ? null : W.evaluateAll(p);\n"
        "  return {p, label: bad ? bad.label : null, arcs: v ? C.arcs(p, v) : null};\n"
        "})));\n"
    )
    out = subprocess.run(
        [node, "run.js"], cwd=tmp_path, capture_output=True, text=True, check=True, timeout=120
    )
    return json.loads(out.stdout)


def _random_sliders(n, seed=21):
    import numpy as np

    rng = np.random.default_rng(seed)
    pts = []
    for _ in range(n):
        pts.append(
            {
                "T": float(rng.uniform(1, 20)),
                "f_bw": float(rng.uniform(0.2, 3)),
                "rho": float(rng.uniform(0.05, 0.9)),
                "eta": float(rng.uniform(1.5, 10)),
                "L": float(rng.uniform(1, 60)),
                **{k: float(rng.uniform(0.02, 0.98)) for k in ("T1r", "Tminr", "u_ratio")},
                "v_ratio": float(rng.uniform(0.02, 0.98)),
            }
        )
    return pts


@pytest.mark.slow
def test_explore_placement_and_force_match_python_under_node(tmp_path):
    """The page's hand-written placement and force construction against
    ``second_problem.place`` (the paper's bounds) and ``design.half_period_arcs``
    (``kind="optimal"``, ``unattainable="nearest"``) at random slider positions."""
    from fractions import Fraction

    import numpy as np

    from wormsym import numeric
    from wormsym.design import half_period_arcs
    from wormsym.model.params import Constants, ParameterError
    from wormsym.paper.second_problem import place

    pts = _random_sliders(200)
    res = _explore_under_node(tmp_path, pts)
    assert len(res) == len(pts)
    compared = placed = rejected = 0
    for r, got in zip(pts, res, strict=True):
        c = Constants(
            T=r["T"], f_bw=r["f_bw"], f_fw=r["rho"] * r["f_bw"], f_u=r["eta"] * r["f_bw"], L=r["L"]
        )
        pl = place(c, r["T1r"], r["Tminr"], r["u_ratio"], r["v_ratio"], "paper")
        p = dict(T=c.T, f_bw=c.f_bw, f_fw=c.f_fw, f_u=c.f_u, L=c.L)
        p.update({k: float(pl[k]) for k in ("T1", "u1", "v1", "Tmin")})
        for k in ("T1", "u1", "v1", "Tmin"):
            np.testing.assert_allclose(got["p"][k], p[k], rtol=1e-12, atol=1e-14, err_msg=k)
        placed += 1
        if bool(numeric.violations(**p)):
            assert got["label"] is not None and got["arcs"] is None, (r, got)
            rejected += 1
            continue
        assert got["label"] is None, (r, got["label"])
        v = numeric.evaluate_point(**p)
        fr = {k: (x if k == "L_attainable" else Fraction(x)) for k, x in v.items()}
        try:
            want = half_period_arcs(fr, p, kind="optimal", unattainable="nearest")
        except ParameterError as err:
            if "negative length" in str(err):
                assert got["arcs"] is None, (r, str(err))
            continue  # a force outside [f_bw, f_u]: the page draws it, Python refuses
        assert got["arcs"] is not None and len(got["arcs"]) == len(want), (r, got["arcs"])
        for a, (s, e, F) in zip(got["arcs"], want, strict=True):
            np.testing.assert_allclose(a, [float(s), float(e), float(F)], rtol=1e-9, atol=1e-9)
        compared += 1
    assert placed == len(pts) and rejected > 0 and compared >= 20, (compared, rejected)


@pytest.mark.slow
def test_explore_names_the_violated_constant_before_the_placement(tmp_path):
    """At T = 0 (or eta = 1) the placement has no finite value; the page names the
    violated condition on the constants (the generated table: ``T > 0``, ``f_u > f_bw``)."""
    base = _random_sliders(1)[0]
    res = _explore_under_node(tmp_path, [dict(base, T=0.0), dict(base, eta=1.0), base])
    assert res[0]["label"] == "T > 0", res[0]
    assert res[1]["label"].startswith("f_u > f_bw"), res[1]
    assert res[0]["arcs"] is None and res[1]["arcs"] is None


def test_compile_package_writes_the_bytecode_once_for_every_kernel(tmp_path, monkeypatch):
    from wormsym.verbs import book

    monkeypatch.setenv("PYTHONDONTWRITEBYTECODE", "1")  # the kernels would write nothing
    (tmp_path / "wormsym" / "sub").mkdir(parents=True)
    (tmp_path / "wormsym" / "sub" / "a.py").write_text("A = 1\n")
    assert book.compile_package(tmp_path)
    assert list((tmp_path / "wormsym" / "sub" / "__pycache__").glob("a.*.pyc"))
    (tmp_path / "wormsym" / "bad.py").write_text("def (:\n")
    assert not book.compile_package(tmp_path)  # reported, not raised


# -- the PDF's page report -------------------------------------------------------------


def _outlined_pdf(path: Path, pages: int, chapters: list[tuple[str, int]]) -> Path:
    """A PDF of ``pages`` blank pages with one top-level bookmark per ``(title, page)``
    (pages from 1) and a nested section bookmark under each (which is no chapter)."""
    pypdf = pytest.importorskip("pypdf")
    w = pypdf.PdfWriter()
    for _ in range(pages):
        w.add_blank_page(width=595, height=842)
    for title, page in chapters:
        parent = w.add_outline_item(title=title, page_number=page - 1)
        w.add_outline_item(
            title=f"{title}, a section", page_number=min(page, pages - 1), parent=parent
        )
    with path.open("wb") as f:
        w.write(f)
    return path


def test_the_page_report_counts_each_chapter_from_the_bookmarks(tmp_path):
    from wormsym.verbs.book import PAGE_REPORT, format_page_report, write_page_report

    pdf = _outlined_pdf(tmp_path / "b.pdf", 20, [("One", 3), ("Two  words", 7), ("Index", 18)])
    report = write_page_report(pdf)
    # by hand: pages 1-2 before the first bookmark; 3-6, 7-17, 18-20
    assert report == {
        "pages": 20,
        "front_matter": 2,
        "chapters": [
            {"title": "One", "first_page": 3, "pages": 4},
            {"title": "Two words", "first_page": 7, "pages": 11},
            {"title": "Index", "first_page": 18, "pages": 3},
        ],
    }
    assert json.loads((tmp_path / PAGE_REPORT).read_text()) == report
    assert format_page_report(report) == (
        "pdf: 20 pages (front matter: 2, One: 4, Two words: 11, Index: 3)"
    )


def test_the_page_report_of_a_pdf_without_bookmarks_or_front_matter(tmp_path):
    from wormsym.verbs.book import format_page_report, pdf_page_report

    bare = pdf_page_report(_outlined_pdf(tmp_path / "bare.pdf", 3, []))
    assert bare == {"pages": 3, "front_matter": 3, "chapters": []}
    first = pdf_page_report(_outlined_pdf(tmp_path / "first.pdf", 2, [("A", 1)]))
    assert format_page_report(first) == "pdf: 2 pages (A: 2)"


def test_the_page_report_of_no_pdf_is_one_build_error(tmp_path):
    from wormsym.verbs.book import BuildError, pdf_page_report

    (tmp_path / "x.pdf").write_text("not a PDF")
    with pytest.raises(BuildError, match=r"x\.pdf: not a readable PDF"):
        pdf_page_report(tmp_path / "x.pdf")
    with pytest.raises(BuildError, match="not a readable PDF"):
        pdf_page_report(tmp_path / "missing.pdf")
