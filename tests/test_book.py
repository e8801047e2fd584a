"""The built book, checked in a real browser (headless Chromium via Selenium), and its PDF.

The book is built once per session (``wormsym.verbs.book.build``; the execution cache makes a
rebuild cheap) and served on 127.0.0.1 to a browser whose network is blocked (every host
but the loopback resolves to nothing, and a dead proxy catches the rest); every resource a
page loads must come from the local server. Every page must load without console errors,
every equation must be typeset by MathJax (no raw TeX left) and fit its container at 1280
and at 800 px, every image must load, no built page may name an external URL. The Explore
page is driven like a reader would (sliders, typed values) and its numbers are compared
with ``wormsym.numeric`` at the placed point (1e-9 relative). The PDF is built with
``wormsym book --pdf``'s route and read back: no word, text run, ink or LaTeX box crosses the
text block on any page (pdftotext, pypdf, pdftoppm, the LaTeX log). The reader's check walks
every page at 1280 and 800 px for raw TeX, Python literals in tables, overflowing tables,
shrunken images and tracker words. The chapters' sources are checked
for collapsed plumbing cells and their one-line headers; ``CITATION.cff`` against the CFF
1.2.0 rules and ``pyproject.toml``.

Needs the ``book`` extra and Debian's chromium and chromium-driver (``.ci/run`` installs
them) and, for the PDF, TeX Live (``.ci/run`` installs it); without them the tests are
skipped and say why.
"""

import functools
import http.server
import re
import shutil
import subprocess
import sys
import threading
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")
CHAPTERS = sorted((ROOT / "derivations").glob("*.md"))


def _need_book():
    pytest.importorskip("jupyter_book", reason="the book extra is not installed")


@pytest.fixture(scope="module")
def built():
    _need_book()
    from wormsym.verbs.book import build

    return build(report=True)


@pytest.fixture(scope="module")
def server(built):
    html = built[0].parent
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(html))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    t = threading.Thread(target=httpd.serve_forever, daemon=True)
    t.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}", html
    httpd.shutdown()


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    _need_book()
    pytest.importorskip("selenium", reason="selenium (book extra) is not installed")
    if not (CHROMIUM and DRIVER):
        pytest.skip("chromium and chromium-driver are not installed (.ci/run installs them)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for flag in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-dev-shm-usage",
        # the network is blocked: no name resolves but the loopback, and a dead proxy
        "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1",
        "--proxy-server=http://127.0.0.1:9",
        "--proxy-bypass-list=127.0.0.1",
        "--window-size=1280,900",
        f"--user-data-dir={tmp_path_factory.mktemp('chrome')}",
    ):
        opts.add_argument(flag)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    drv = webdriver.Chrome(service=Service(DRIVER), options=opts)
    yield drv
    drv.quit()


def pages(html: Path) -> list[str]:
    out = ["index.html"]
    for sub in ("book", "book/guide", "derivations"):
        out += sorted(f"{sub}/{p.name}" for p in (html / sub).glob("*.html"))
    return out


def _load(browser, url):
    from selenium.webdriver.support.ui import WebDriverWait

    browser.get(url)
    WebDriverWait(browser, 30).until(
        lambda d: d.execute_script("return document.readyState") == "complete"
    )
    # MathJax 3: wait until typesetting has finished
    WebDriverWait(browser, 60).until(
        lambda d: d.execute_script(
            "return !window.MathJax || (MathJax.startup && MathJax.startup.promise"
            " && (window.__wsdone = window.__wsdone || (MathJax.startup.promise.then("
            "() => window.__wsok = true), true)) && window.__wsok === true)"
        )
    )


@pytest.mark.slow
def test_book_outputs_exist(built):
    index, report = built[0], built[1]
    assert index.exists() and report.exists()
    assert report.stat().st_size > 100_000  # the executed report embeds its figures


#: the widths every page is read at (the first is the browser's own window)
WIDTHS = (1280, 800)

_PAGE_JS = {
    "untypeset": "return Array.from(document.querySelectorAll('.math')).filter("
    "e => !e.querySelector('mjx-container')).map(e => e.textContent.slice(0, 60))",
    "body": "const c = document.querySelector('main') || document.body;"
    "const k = c.cloneNode(true); k.querySelectorAll('pre, code, mjx-container, "
    "script, style, .highlight').forEach(e => e.remove()); return k.innerText",
    "broken": "return Array.from(document.images).filter(i => !(i.complete && "
    "i.naturalWidth > 0)).map(i => i.src)",
    "remote": "return performance.getEntriesByType('resource').map(e => e.name)"
    ".filter(u => !u.startsWith(location.origin) && !/^(data|blob):/.test(u))",
}


@pytest.fixture(scope="module")
def walk(server, browser):
    """Every built page loaded once per width in :data:`WIDTHS`, with what each check
    reads from it: ``{(width, page): {"page": {...}, "errors": [...], "overflow": [...],
    "reader": {...}}}``. One walk serves the page, fit and reader checks below (a walk of
    every page takes about 25 s)."""
    base, html = server
    names = pages(html)
    out = {}
    try:
        for width in WIDTHS:
            browser.set_window_size(width, 900)
            for name in names:
                _load(browser, f"{base}/{name}")
                out[width, name] = {
                    "page": {k: browser.execute_script(js) for k, js in _PAGE_JS.items()},
                    "errors": [  # Chromium may ask for /favicon.ico on its own
                        e
                        for e in browser.get_log("browser")
                        if e["level"] == "SEVERE"
                        and not e["message"].split()[0].endswith("/favicon.ico")
                    ],
                    "overflow": browser.execute_script(_OVERFLOW_JS),
                    "reader": browser.execute_script(_READER_JS),
                }
    finally:
        browser.set_window_size(1280, 900)
    return names, out


@pytest.mark.slow
def test_every_page_in_the_browser(server, browser, walk):
    """Every page at every width: typeset math, no raw TeX in the prose, every image
    loaded, no resource from another origin, no console error."""
    base, _ = server
    names, seen = walk
    assert len(names) >= 14
    for (width, name), rec in seen.items():
        page = rec["page"]
        assert page["untypeset"] == [], (width, name, page["untypeset"][:3])
        for raw in ("\\frac", "\\left", "\\begin{", "$$"):
            assert raw not in page["body"], (width, name, raw)
        assert page["broken"] == [], (width, name, page["broken"])
        assert page["remote"] == [], (width, name, page["remote"])
        assert rec["errors"] == [], (width, name, rec["errors"])
    browser.get(f"{base}/index.html")
    shots = ROOT / "_build" / "screenshots"
    shots.mkdir(parents=True, exist_ok=True)
    assert browser.save_screenshot(str(shots / "index.png"))


_OVERFLOW_JS = """
const out = [];
const col = document.querySelector('article.bd-article') || document.querySelector('main');
const colBox = col.getBoundingClientRect();
const style = getComputedStyle(col);
const right = colBox.right - parseFloat(style.paddingRight) + 1;
for (const m of col.querySelectorAll('.math')) {  // the page's own text, not its menus
  const box = m.closest('td, th') || m.parentElement;
  const inner = m.querySelector('mjx-math') || m;
  const r = inner.getBoundingClientRect();
  const limit = Math.min(right, box.getBoundingClientRect().right + 1);
  if (r.width === 0) continue;
  const display = m.tagName === 'DIV';  // a display formula scrolls when too wide
  if (r.right > limit || (display && m.scrollWidth > m.clientWidth + 1)) {
    out.push([m.textContent.slice(0, 50), Math.round(r.width), Math.round(limit - r.left)]);
  }
}
for (const t of document.querySelectorAll('article table')) {
  const w = t.parentElement;
  if (t.getBoundingClientRect().right > right || w.scrollWidth > w.clientWidth + 1) {
    out.push(['table', Math.round(t.scrollWidth), Math.round(w.clientWidth)]);
  }
}
return out;
"""


@pytest.mark.slow
@pytest.mark.parametrize("width", WIDTHS)
def test_formulas_and_tables_fit(walk, width):
    """Every typeset formula and every table fits the text column (and its table cell)."""
    names, seen = walk
    bad = {n: seen[width, n]["overflow"][:4] for n in names if seen[width, n]["overflow"]}
    assert bad == {}, bad


@pytest.mark.slow
def test_figures_are_in_the_simulations_chapter(server, browser):
    base, _ = server
    browser.get(f"{base}/derivations/07-simulations.html")
    n = browser.execute_script("return document.images.length")
    assert n >= 4


_URL = re.compile(r"""(?:src|href|content|action|data-[\w-]+)\s*=\s*["']\s*(?:https?:)?//""", re.I)


@pytest.mark.slow
def test_no_external_url_in_built_pages(built):
    """No built page names an external URL in an attribute or an inline script/style."""
    html = built[0].parent
    found = {}
    for page in html.rglob("*.html"):
        text = page.read_text(encoding="utf-8")
        hits = [m.group(0) for m in _URL.finditer(text)]
        for block in re.findall(r"<(?:script|style)\b[^>]*>(.*?)</(?:script|style)>", text, re.S):
            hits += re.findall(r"https?://[^\s\"'<>)]+", block)
        if hits:
            found[str(page.relative_to(html))] = hits[:3]
    assert found == {}, found


def _explore_state(browser):
    vals = browser.execute_script(
        "const o = {}; for (const e of document.querySelectorAll('[id^=ws-out-]'))"
        " o[e.id.slice(7)] = e.textContent; const q = {};"
        " for (const e of document.querySelectorAll('[id^=ws-num-]')) q[e.id.slice(7)] ="
        " Number(e.value); const s = document.getElementById('ws-status');"
        " const f = document.getElementById('ws-force').getAttribute('data-arcs');"
        " const m = document.getElementById('ws-map').getAttribute('data-infeasible-cells');"
        " return {o, q, label: s.getAttribute('data-label'), status: s.textContent,"
        " arcs: f ? JSON.parse(f) : null, infeasible_cells: Number(m)}"
    )
    return vals


def _placed(q):
    from wormsym.model.params import Constants, ParameterError
    from wormsym.paper.second_problem import place

    point = dict(
        T=q["T"], f_bw=q["f_bw"], f_fw=q["rho"] * q["f_bw"], f_u=q["eta"] * q["f_bw"], L=q["L"]
    )
    try:
        c = Constants(**point)
    except ParameterError:  # constants no gait has (rho > 1): numeric refuses them first
        return {**point, "T1": q["T1r"], "u1": 0.0, "v1": 0.0, "Tmin": 0.0}
    pl = place(c, q["T1r"], q["Tminr"], q["u_ratio"], q["v_ratio"], "paper")
    point.update({k: float(pl[k]) for k in ("T1", "u1", "v1", "Tmin")})
    return point


def _check_feasible_display(st):
    import numpy as np

    from wormsym import numeric
    from wormsym.design import half_period_arcs

    p = _placed(st["q"])
    for k in ("T1", "u1", "v1", "Tmin"):
        np.testing.assert_allclose(float(st["o"][k]), p[k], rtol=1e-9, err_msg=k)
    v = numeric.evaluate_point(**p)
    for k in ("T2", "T3", "V", "X", "E_min", "E_max", "P_u", "P_u_floor", "P_u_over_floor"):
        np.testing.assert_allclose(float(st["o"][k]), v[k], rtol=1e-9, err_msg=k)
    assert st["o"]["L_attainable"] == ("yes" if v["L_attainable"] else "no")
    assert st["label"] == ""
    from fractions import Fraction

    fr = {k: (x if k == "L_attainable" else Fraction(x)) for k, x in v.items()}
    want = half_period_arcs(fr, p, kind="optimal", unattainable="nearest")
    assert len(st["arcs"]) == len(want)
    for got, (a, b, F) in zip(st["arcs"], want, strict=True):
        np.testing.assert_allclose(got, [float(a), float(b), float(F)], rtol=1e-9, atol=1e-9)
    return p


def _type(browser, key, value):
    from selenium.webdriver.common.keys import Keys

    box = browser.find_element("id", f"ws-num-{key}")
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys(str(value), Keys.TAB)  # typed over the old value; TAB: a change event
    browser.execute_script("return new Promise(r => requestAnimationFrame(() => r()))")


@pytest.mark.slow
def test_explore_page(server, browser):
    """Sliders and typed values against wormsym.numeric at the placed point (1e-9)."""
    import numpy as np
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support.ui import WebDriverWait

    from wormsym import numeric
    from wormsym.model.params import ParameterError
    from wormsym.paper.reproduce import PAPER

    base, _ = server
    _load(browser, f"{base}/book/explore.html")
    WebDriverWait(browser, 30).until(
        lambda d: d.execute_script(
            "const r = document.getElementById('wormsym-explore');"
            "return r && Number(r.getAttribute('data-rendered')) >= 1"
        )
    )
    st = _explore_state(browser)
    assert st["q"]["T"] == PAPER.T and st["q"]["L"] == PAPER.L
    _check_feasible_display(st)
    # the map: the infeasible cells are those numeric rejects on the same grid
    n = 90
    g = (np.arange(n) + 0.5) / n
    q0 = dict(st["q"])
    bad = sum(
        bool(np.any(numeric.violations(**_placed(dict(q0, T1r=float(a), Tminr=float(b))))))
        for a in g
        for b in g[::15]
    )
    assert bad > 0
    assert abs(st["infeasible_cells"] - bad * 15) <= n, (st["infeasible_cells"], bad * 15)
    # a slider moved with the keyboard, as a reader would
    slider = browser.find_element("id", "ws-range-Tminr")
    slider.click()
    for _ in range(40):
        slider.send_keys(Keys.LEFT)
    browser.execute_script("return new Promise(r => requestAnimationFrame(() => r()))")
    st2 = _explore_state(browser)
    assert st2["q"]["Tminr"] != st["q"]["Tminr"]
    _check_feasible_display(st2)
    # typed values: an attainable L, then other friction and force ratios
    p = _placed(st2["q"])
    v = numeric.evaluate_point(**p)
    _type(browser, "L", round(0.5 * (v["E_min"] + v["E_max"]), 6))
    st3 = _explore_state(browser)
    assert st3["o"]["L_attainable"] == "yes"
    _check_feasible_display(st3)
    for key, value in (("eta", 3.5), ("rho", 0.25), ("T", 7.5), ("u_ratio", 0.6)):
        _type(browser, key, value)
        st4 = _explore_state(browser)
        assert st4["q"][key] == value
        _check_feasible_display(st4)
    # infeasible points show the condition numeric names, with its paper label
    for key, value in (("T1r", 0.97), ("rho", 1.5), ("eta", 1.0)):
        _type(browser, key, value)
        st5 = _explore_state(browser)
        with pytest.raises(ParameterError) as err:
            numeric.evaluate_all(**_placed(st5["q"]))
        assert st5["label"], (key, st5["status"])
        first = re.sub(r"^\d+ conditions are violated: ", "", str(err.value))  # the first
        assert first.startswith(st5["label"]), (first, st5["label"])
        assert st5["o"]["T2"] == "\u2014" and st5["arcs"] is None
        _type(browser, key, st4["q"][key])  # back to a feasible point


@pytest.mark.slow
def test_a_failing_cell_fails_the_build(tmp_path):
    """The book's own configuration turns a cell error into a failed build."""
    _need_book()
    from wormsym.verbs.book import BuildError, build_html

    shutil.copytree(ROOT / "book", tmp_path / "book")
    (tmp_path / "wormsym").mkdir()  # the package hash needs the folder
    (tmp_path / "book" / "_toc.yml").write_text("format: jb-book\nroot: book/broken\n")
    (tmp_path / "book" / "broken.md").write_text(
        "---\njupytext:\n  text_representation:\n    extension: .md\n    format_name: myst\n"
        "kernelspec:\n  display_name: Python 3\n  language: python\n  name: python3\n---\n"
        "# Broken\n\n```{code-cell} ipython3\nassert 1 == 2, 'a wrong formula'\n```\n"
    )
    with pytest.raises(BuildError, match="failed"):
        build_html(tmp_path, progress=lambda msg: None)


# -- the sources: collapsed plumbing, one-line headers -------------------------------------

_CELL = re.compile(r"```\{code-cell\} ipython3\n(.*?)```", re.S)
_OPEN_CHAPTERS = {"09-export"}  # how to call the package: the code is the point


@pytest.mark.parametrize("chapter", CHAPTERS, ids=[c.stem for c in CHAPTERS])
def test_chapter_header_and_collapsed_plumbing(chapter):
    text = chapter.read_text()
    title = re.search(r"^# .+\n\n(.+)\n", text, re.M)
    assert title, chapter
    assert title.group(1).startswith("**Derives**"), (chapter.name, title.group(1)[:60])
    head = text[title.start() : title.start() + 600]
    named = re.findall(r"tests/(?:\w+/)?test_\w+\.py", head)
    assert "**Checked by**" in head and named, chapter.name
    assert all((ROOT / ref).is_file() for ref in named), (chapter.name, named)
    for cell in _CELL.findall(text):
        if chapter.stem in _OPEN_CHAPTERS or "assert" in cell:
            continue  # checks stay open: they are the evidence
        assert cell.startswith(":tags:") and "hide-input" in cell.split("\n")[0], (
            chapter.name,
            cell[:80],
        )


def test_every_toc_chapter_is_checked():
    toc = (ROOT / "book" / "_toc.yml").read_text()
    for c in CHAPTERS:
        assert f"derivations/{c.stem}" in toc, c.name


#: API page of each package directory (``wormsym/<dir>``); root modules are named here
API_PAGES = {"design": "design", "__init__": None, "__main__": None}


def test_every_public_module_is_on_its_layers_api_page():
    """Each module of ``wormsym`` is documented once, on the API page of its layer."""
    pages = {
        p.stem: set(re.findall(r"^\.\. automodule:: (\S+)$", p.read_text(), re.M))
        for p in (ROOT / "book" / "api").glob("*.md")
        if p.stem != "index"
    }
    index = (ROOT / "book" / "api" / "index.md").read_text()
    toc = (ROOT / "book" / "_toc.yml").read_text()
    for stem in pages:
        assert f"{{doc}}`{stem}`" in index, f"book/api/index.md does not link {stem}"
        assert f"- file: book/api/{stem}\n" in toc, f"book/api/{stem}.md is not in the toc"
    seen: dict[str, str] = {}
    for page, mods in pages.items():
        for m in mods:
            assert m not in seen, f"{m} is on two API pages: {seen[m]} and {page}"
            seen[m] = page
    for path in sorted((ROOT / "wormsym").rglob("*.py")):
        rel = path.relative_to(ROOT / "wormsym").with_suffix("")
        if rel.parts[0] in API_PAGES:  # a root module
            page = API_PAGES[rel.parts[0]]
            if page is None:
                continue
        else:
            page = rel.parts[0]
        parts = ["wormsym", *rel.parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if any(x.startswith("_") for x in parts):
            continue
        name = ".".join(parts)
        assert name in seen, f"{name} is on no API page (book/api/{page}.md)"
        assert seen[name] == page, f"{name} is on book/api/{seen[name]}.md, not {page}.md"


#: import name -> distribution, where they differ (the rest are their own distribution)
_DIST_OF = {"IPython": "ipykernel", "flint": "python-flint"}


#: run in a child: Sphinx's source analysis of every wormsym module, before and after
#: ``definitions_on_demand`` (book/_ext/wormsym_sphinx.py)
_ON_DEMAND = """
import sys
from pathlib import Path
sys.path.insert(0, str(Path('book/_ext').resolve()))
from sphinx.pycode import ModuleAnalyzer
import wormsym_sphinx
sources = sorted(Path('wormsym').rglob('*.py'))
def analyse():
    out = []
    for p in sources:
        a = ModuleAnalyzer.for_string(p.read_text(), p.stem, str(p))
        a.analyze()
        lazy = a.tags is None
        out.append((a.find_attr_docs(), a.annotations, a.finals, a.tagorder, lazy,
                    a.find_tags()))
    return out
before = analyse()
assert wormsym_sphinx.definitions_on_demand() and wormsym_sphinx.definitions_on_demand()
after = analyse()
assert not any(b[4] for b in before) and all(a[4] for a in after)
assert [b[:4] + b[5:] for b in before] == [a[:4] + a[5:] for a in after]
assert sum(len(b[5]) for b in before) > 500 and sum(len(b[0]) for b in before) > 100
print('same', len(sources))
"""


@pytest.mark.slow
def test_definitions_on_demand_keep_sphinxs_analysis():
    """The book's Sphinx extension defers the definitions' places: every wormsym module's
    comments, annotations, order and (when asked) definitions are the same as before."""
    pytest.importorskip("sphinx", reason="the book extra is not installed")
    r = subprocess.run([sys.executable, "-c", _ON_DEMAND], capture_output=True, text=True,
                       timeout=300, cwd=ROOT)  # fmt: skip
    assert r.returncode == 0 and r.stdout.startswith("same "), r.stderr[-3000:]


def _extension():
    import importlib.util

    pytest.importorskip("sphinx", reason="the book extra is not installed")  # its base class

    spec = importlib.util.spec_from_file_location(
        "wormsym_sphinx_under_test", ROOT / "book" / "_ext" / "wormsym_sphinx.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_explore_generators_failure_is_one_error_with_its_last_line():
    """The Explore page's scripts come from a child process (not a thread beside autodoc's
    imports); its failure stops the build with the child's last line and status."""
    ext = _extension()
    ext._generator["process"] = subprocess.Popen(
        [sys.executable, "-c", "import sys; print('a traceback', file=sys.stderr); "
         "sys.exit('ValueError: no exported scripts')"],
        stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    with pytest.raises(RuntimeError, match=r"not generated \(exit 1\): ValueError: no export"):
        ext._join_generator(None)
    ext._generator["process"] = subprocess.Popen([sys.executable, "-c", "pass"],
                                                 stderr=subprocess.PIPE, text=True)  # fmt: skip
    assert ext._join_generator(None) == [] and "process" not in ext._generator


def _cell(tags, source="x = 1", output="1"):
    """A code cell as myst-nb renders it: the cell, its source and (if any) its output."""
    from docutils import nodes

    cell = nodes.container(nb_element="cell_code", cell_metadata={"tags": list(tags)})
    cell += nodes.container("", nodes.literal_block(source, source),
                            nb_element="cell_code_source", classes=["cell_input"])  # fmt: skip
    if output is not None:
        cell += nodes.container("", nodes.literal_block(output, output),
                                nb_element="cell_code_output", classes=["cell_output"])  # fmt: skip
    return cell


def test_the_pdf_leaves_out_the_code_the_html_folds():
    """``hide-input`` and ``hide-cell`` (folded in the HTML): the source goes, the output
    stays; a folded cell without output goes whole; other cells are left as they are."""
    pytest.importorskip("sphinx", reason="the book extra is not installed")
    from docutils import nodes

    ext = _extension()
    doc = nodes.section()
    cells = {
        "hide-input": _cell(["hide-input"], "plumbing_a()", "table A"),
        "hide-cell": _cell(["hide-cell", "other"], "plumbing_b()", "table B"),
        "silent": _cell(["hide-input"], "plumbing_c()", None),
        "open": _cell([], "shown_d()", "table D"),
        "hide-output": _cell(["hide-output"], "shown_e()", "table E"),
    }
    for c in cells.values():
        doc += c
    assert ext.drop_folded_code(doc) == 3
    text = doc.astext()
    for word in ("plumbing_a", "plumbing_b", "plumbing_c"):
        assert word not in text
    for word in ("table A", "table B", "shown_d()", "table D", "shown_e()", "table E"):
        assert word in text
    assert cells["silent"] not in doc.children and len(doc.children) == 4
    assert ext.folded_tags(nodes.container(cell_metadata={"tags": ["hide-input"]})) == set()
    # the HTML keeps the code (sphinx-togglebutton folds it); LaTeX and text drop it
    from types import SimpleNamespace

    for fmt, drops in (("html", False), ("latex", True), ("text", True)):
        stub = SimpleNamespace(app=SimpleNamespace(builder=SimpleNamespace(format=fmt)))
        assert ext.DropFoldedCode.is_supported(stub) is drops, fmt


def test_no_extension_adds_source_listings_to_the_pdf():
    """The API reference is autodoc alone: no extension that adds pages of module source
    (``viewcode``, ``linkcode``) is configured; Jupyter Book adds neither itself (the
    built PDF is checked for their pages too, :func:`test_pdf_leaves_out_folded_code`)."""
    import yaml

    conf = yaml.safe_load((ROOT / "book" / "_config.yml").read_text())
    sphinx = conf.get("sphinx") or {}
    named = [*(sphinx.get("extra_extensions") or ()), *(sphinx.get("local_extensions") or {})]
    assert not [e for e in named if re.search(r"viewcode|linkcode", e)], named


def test_every_module_the_book_imports_is_installed_by_its_extra():
    """The Quickstart's first line installs ``.[book]`` and executes every page: each module
    a page's code imports is the standard library's, wormsym's, a core dependency or the
    book extra's (a page importing a peer the extra lacks fails on a fresh machine)."""
    import sys

    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    reqs = meta["dependencies"] + meta["optional-dependencies"]["book"]
    have = {re.match(r"[A-Za-z0-9_.-]+", r).group(0).lower() for r in reqs}
    toc = (ROOT / "book" / "_toc.yml").read_text()
    names = re.findall(r"^\s*(?:root|- file):\s*(\S+)\s*$", toc, re.M)
    missing = {}
    for n in names:
        text = (ROOT / f"{n}.md").read_text()
        for cell in re.findall(r"^```\{code-cell\}[^\n]*\n(.*?)^```", text, re.M | re.S):
            for mod in re.findall(r"^\s*(?:import|from)\s+([A-Za-z_]\w*)", cell, re.M):
                if mod in sys.stdlib_module_names or mod == "wormsym":
                    continue
                if _DIST_OF.get(mod, mod).lower() not in have:
                    missing.setdefault(n, set()).add(mod)
    assert missing == {}, missing


# -- LICENSE, CITATION.cff, the version ------------------------------------------------

_PERSON = {"type": "object", "anyOf": [{"required": ["family-names"]}, {"required": ["name"]}]}
CFF_SCHEMA = {  # the CFF 1.2.0 rules this file uses (required keys, types, enumerations)
    "type": "object",
    "required": ["cff-version", "message", "title", "authors"],
    "properties": {
        "cff-version": {"const": "1.2.0"},
        "message": {"type": "string", "minLength": 1},
        "title": {"type": "string", "minLength": 1},
        "type": {"enum": ["software", "dataset"]},
        "abstract": {"type": "string"},
        "license": {"type": "string", "pattern": "^[A-Za-z0-9.+-]+$"},
        "version": {"type": ["string", "number"]},
        "keywords": {"type": "array", "items": {"type": "string"}},
        "authors": {"type": "array", "minItems": 1, "items": _PERSON},
        "references": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["type", "title", "authors"],
                "properties": {
                    "type": {
                        "enum": ["article", "book", "conference-paper", "generic", "software"]
                    },
                    "authors": {"type": "array", "minItems": 1, "items": _PERSON},
                },
            },
        },
    },
    "additionalProperties": False,
}


def test_citation_file():
    yaml = pytest.importorskip("yaml", reason="PyYAML (book extra) is not installed")
    jsonschema = pytest.importorskip("jsonschema", reason="jsonschema (book extra) missing")
    from importlib.metadata import version

    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    jsonschema.validate(cff, CFF_SCHEMA)
    with pytest.raises(jsonschema.ValidationError):  # the check can fail
        jsonschema.validate({**cff, "cff-version": "1.1.0"}, CFF_SCHEMA)
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert cff["license"] == project["license"]["text"] == "MIT"
    assert (ROOT / "LICENSE").read_text().startswith("MIT License\n")
    assert "version" not in cff  # the version lives in pyproject.toml alone
    import wormsym

    assert wormsym.__version__ == version("wormsym") == project["version"]
    from wormsym.verbs.book import cite_markdown

    text = cite_markdown()
    assert cff["title"] in text and f"version {project['version']}" in text
    for ref in cff["references"]:
        assert ref["authors"][0]["family-names"] in text


def test_changelog_names_this_release():
    text = (ROOT / "CHANGELOG.md").read_text()
    assert "## 0.1.0" in text and "### The book for its readers" in text
    assert "## Unreleased (0.2.0)" in text
    assert not re.search(r"\bissues? \d", text, re.I)  # no tracker wording


@pytest.mark.slow
def test_cite_page_is_generated(built):
    page = (built[0].parent / "book" / "cite.html").read_text()
    from wormsym.verbs.book import citation

    text = re.sub(r"<[^>]+>", "", page)
    assert citation()["title"] in text and "@software{wormsym," in text


# -- the PDF ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def pdf(built):
    if not (shutil.which("latexmk") and shutil.which("pdflatex")):
        pytest.skip("TeX Live is not installed (README: apt-get install texlive-...; .ci/run)")
    pypdf = pytest.importorskip("pypdf", reason="pypdf (test extra) is not installed")
    from wormsym.verbs.book import build_html

    out = build_html(builder="pdflatex") / "wormsym.pdf"
    return pypdf.PdfReader(str(out))


@pytest.fixture(scope="module")
def pdf_pages(pdf):
    """Each page's text (pypdf's extraction, a few seconds a pass: done once)."""
    return [page.extract_text() or "" for page in pdf.pages]


@pytest.mark.slow
def test_pdf(pdf, pdf_pages):
    pages = pdf_pages
    text = "\n".join(pages)
    assert len(pdf.pages) >= 30, len(pdf.pages)

    def norm(s):  # letters and digits only: PDF text has typographic quotes and hyphens
        return re.sub(r"[^a-z0-9]", "", s.lower())

    flat = norm(text)
    for chapter in CHAPTERS:
        title = re.search(r"^# (.+)$", chapter.read_text(), re.M).group(1)
        title = re.sub(r"\$[^$]*\$", "", title).split(":")[0].strip()
        assert norm(title) in flat, title
    # raw TeX outside code: the collapsed cells' code is printed in the PDF, and its TeX
    # sits inside Python string literals (a quote on the same line). The API reference
    # comes last and quotes TeX in its docstrings' inline code (the table printer reads
    # ``\\frac``), printed without quotes: the check stops where the reference starts.
    mark = norm("One page per layer of the package")  # the API reference's first words
    api = next((i for i, pg in enumerate(pages) if mark in norm(pg)), None)
    assert api is not None, "the PDF has the API reference"
    prose = [ln for ln in "\n".join(pages[:api]).splitlines() if '"' not in ln and "'" not in ln]
    for raw in ("\\frac", "\\left", "\\begin{", "\\mathtt", "$$"):
        assert not [ln for ln in prose if raw in ln], raw
    leftover = [ln for ln in prose if re.search(r"\$[^$]{1,80}\$", ln)]
    assert leftover == [], leftover[:3]


#: the tags whose code the HTML does not show: folded (a button unfolds it) or removed
_HIDDEN_CODE_TAGS = {"hide-input", "hide-cell", "remove-input", "remove-cell"}
_TAGGED_CELL = re.compile(r"^```\{code-cell\}[^\n]*\n(.*?)^```", re.M | re.S)


def _flat(s: str) -> str:
    """Letters and digits only, compatibility forms unfolded (ligatures: "\ufb01" -> "fi"):
    PDF text has typographic quotes, hyphenation and wrapped code lines."""
    import unicodedata

    return re.sub(r"[^a-z0-9]", "", unicodedata.normalize("NFKC", s).lower())


def toc_documents() -> list[Path]:
    toc = (ROOT / "book" / "_toc.yml").read_text()
    names = re.findall(r"^\s*(?:root|- file):\s*(\S+)\s*$", toc, re.M)
    return [ROOT / f"{n}.md" for n in names]


def hidden_code_lines() -> dict[tuple[str, int], str]:
    """``{(document, cell number): line}``: for each code cell of the book whose code the
    HTML hides (:data:`_HIDDEN_CODE_TAGS`), the longest piece of a line between string
    literals (whose text may be printed as the output), of 20 letters and digits or
    more, that occurs nowhere else in the book's sources, as :func:`_flat` text."""
    docs = {d: d.read_text() for d in toc_documents()}
    hidden, shown = {}, []
    for d, text in docs.items():
        rest = text
        for k, m in enumerate(_TAGGED_CELL.finditer(text)):
            head = m.group(1).split("\n", 1)[0]
            tags = set(re.findall(r"[\w-]+", head)) if head.startswith(":tags:") else set()
            if tags & _HIDDEN_CODE_TAGS:
                hidden[d.relative_to(ROOT).as_posix(), k] = m.group(1).split("\n")[1:]
                rest = rest.replace(m.group(0), "")
        shown.append(rest)
    elsewhere = _flat("\n".join(shown))
    out = {}
    for key, lines in hidden.items():
        other = elsewhere + _flat("\n".join(ln for k, ls in hidden.items() if k != key
                                             for ln in ls))  # fmt: skip
        # a string literal's text may be the cell's output: only the code around it counts
        cands = [_flat(piece) for ln in lines for piece in re.split(r"\"[^\"]*\"|'[^']*'", ln)]
        cands = [c for c in cands if len(c) >= 20 and c not in other]
        if cands:
            out[key] = max(cands, key=len)
    return out


def folded_outputs() -> dict[tuple[str, int], str]:
    """``{(chapter, cell index): line}``: for each executed cell of the book's cache whose
    code is folded (``hide-input``, ``hide-cell``) and whose output is text (a stream, or
    Markdown, or plain text where no picture or LaTeX is offered), one line of it (20
    letters and digits or more, no math, link, table or markup), as :func:`_flat` text."""
    from wormsym.verbs.book import executed_chapter, notebook_sources

    out = {}
    for path in notebook_sources(ROOT):
        nb = executed_chapter(path.relative_to(ROOT), ROOT)
        assert nb is not None, f"{path.name} is not in the book's cache"
        for k, cell in enumerate(nb.cells):
            tags = set(cell.get("metadata", {}).get("tags", ()))
            if cell.cell_type != "code" or not tags & {"hide-input", "hide-cell"}:
                continue
            texts = []
            for o in cell.get("outputs", ()):
                if o.output_type == "stream":
                    texts.append(o.text)
                elif o.output_type in ("display_data", "execute_result"):
                    data = o.get("data", {})
                    if "text/markdown" in data:
                        texts.append(data["text/markdown"])
                    elif "text/plain" in data and not any(
                        m.startswith("image/") or m == "text/latex" for m in data
                    ):
                        texts.append(data["text/plain"])
            lines = [ln for t in texts for ln in t.splitlines()  # MyST targets: "(name)="
                     if not re.search(r"[$\\|<>`]|\]\(|^\(.*\)=\s*$", ln)]  # fmt: skip
            lines = [_flat(ln) for ln in lines if len(_flat(ln)) >= 20]
            if lines:
                out[path.relative_to(ROOT).as_posix(), k] = lines[0]
    return out


@pytest.mark.slow
def test_pdf_leaves_out_folded_code(pdf, pdf_pages):
    """The PDF shows what the HTML shows: no distinctive line of a code cell that the HTML
    folds or removes (:func:`hidden_code_lines`) is in its text, while a line of each
    folded cell's text output (:func:`folded_outputs`) is; and it has no pages of module
    source (viewcode's "Source code for" pages). The chapters are read up to the API
    reference, which names the package's functions that the cells call."""
    mark = _flat("One page per layer of the package")  # the API reference's first words
    api = next(i for i, pg in enumerate(pdf_pages) if mark in _flat(pg))
    flat = _flat("\n".join(pdf_pages[:api]))
    code = hidden_code_lines()
    assert len(code) >= 50, len(code)  # nearly every hidden cell of the book
    printed = {k: v for k, v in code.items() if v in flat}
    assert printed == {}, list(printed.items())[:5]
    outputs = folded_outputs()
    assert len(outputs) >= 10, len(outputs)
    lost = {k: v for k, v in outputs.items() if v not in flat}
    assert lost == {}, list(lost.items())[:5]
    assert "sourcecodefor" not in _flat("\n".join(pdf_pages))


@pytest.mark.slow
def test_pdf_page_report(pdf, pdf_pages):
    """The build's page report (``wormsym.pages.json`` beside the PDF) counts pypdf's pages,
    its chapters are the book's top-level entries in order and fill the PDF, and each
    chapter's first page carries its title (the page's own text, not the outline)."""
    import json

    from wormsym.verbs.book import PAGE_REPORT

    report = json.loads((ROOT / "_build" / "latex" / PAGE_REPORT).read_text())
    assert report["pages"] == len(pdf.pages) == len(pdf_pages)
    chapters = report["chapters"]
    assert report["front_matter"] + sum(c["pages"] for c in chapters) == len(pdf.pages)
    assert all(c["pages"] >= 1 for c in chapters)
    for c in chapters:
        assert _flat(c["title"]) in _flat(pdf_pages[c["first_page"] - 1]), c
    import yaml

    toc = yaml.safe_load((ROOT / "book" / "_toc.yml").read_text())
    files = [c["file"] for part in toc["parts"] for c in part["chapters"]]  # not sections
    heads = [re.search(r"^# (.+)$", (ROOT / f"{f}.md").read_text(), re.M).group(1)
             for f in files]  # fmt: skip
    # the book's chapters in order, then the indices
    assert [_flat(c["title"]) for c in chapters[: len(files)]] == [
        _flat(re.sub(r"\$([^$]*)\$", r"\1", h)) for h in heads
    ]
    assert len(chapters) == len(files) + 2, [c["title"] for c in chapters[len(files) :]]


# -- the PDF's pages: nothing past the text block ------------------------------------------

_PAPER_PT = {"a4paper": (595.276, 841.89), "letterpaper": (612.0, 792.0)}
_UNIT_PT = {"cm": 72 / 2.54, "mm": 72 / 25.4, "in": 72.0, "pt": 72 / 72.27, "bp": 1.0}


def pdf_geometry() -> tuple[float, float, float]:
    """Page width and the text block's left and right edges (pt), from ``book/_config.yml``
    (``latex_elements``: ``papersize`` and ``sphinxsetup``'s ``hmargin``)."""
    yaml = pytest.importorskip("yaml", reason="PyYAML (book extra) is not installed")
    cfg = yaml.safe_load((ROOT / "book" / "_config.yml").read_text())
    le = cfg["sphinx"]["config"]["latex_elements"]
    width = _PAPER_PT[le["papersize"]][0]
    unit = r"([\d.]+)(cm|mm|in|pt|bp)"
    m = re.search(rf"hmargin=\{{{unit},{unit}\}}", le["sphinxsetup"])
    left = float(m[1]) * _UNIT_PT[m[2]]
    right = width - float(m[3]) * _UNIT_PT[m[4]]
    return width, left, right


_WORD = re.compile(
    r'<word xMin="([\d.]+)" yMin="[\d.]+" xMax="([\d.]+)" yMax="[\d.]+">(.*?)</word>'
)


def words_outside(pdf_path: Path, left: float, right: float, tol: float = 1.0) -> list:
    """``(page, word, xMin, xMax)`` of every word (``pdftotext -bbox``) that starts left of
    ``left`` or ends right of ``right`` (pt, with ``tol``). pdftotext drops words wholly off
    the page: :func:`runs_outside` finds those."""
    import subprocess

    out = subprocess.run(
        ["pdftotext", "-bbox", str(pdf_path), "-"], capture_output=True, text=True, check=True
    ).stdout
    bad = []
    for k, page in enumerate(out.split("<page ")[1:], start=1):
        for m in _WORD.finditer(page):
            x0, x1 = float(m[1]), float(m[2])
            if x0 < left - tol or x1 > right + tol:
                bad.append((k, m[3][:40], round(x0, 1), round(x1, 1)))
    return bad


def runs_outside(pdf_path: Path, left: float, right: float, tol: float = 1.0) -> list:
    """``(page, text, x)`` of every text run (pypdf, on or off the page) that starts left of
    ``left`` or right of ``right`` (pt, with ``tol``)."""
    import pypdf

    bad = []
    for k, page in enumerate(pypdf.PdfReader(str(pdf_path)).pages, start=1):

        def visit(text, cm, tm, font, size, k=k):
            x = tm[4] * cm[0] + tm[5] * cm[2] + cm[4]
            if text.strip() and (x < left - tol or x > right + tol):
                bad.append((k, text.strip()[:40], round(x, 1)))

        page.extract_text(visitor_text=visit)
    return bad


def inked_margins(pdf_path: Path, width: float, left: float, right: float, dpi: int = 40) -> list:
    """Pages (``pdftoppm``, grey) with a dark pixel in a side margin, 3 pt clear of the
    text block: ``(page, column in pt)`` of the first one found on each such page."""
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        subprocess.run(
            ["pdftoppm", "-gray", "-r", str(dpi), str(pdf_path), f"{d}/p"],
            check=True,
            capture_output=True,
        )
        bad = []
        for f in sorted(Path(d).glob("p-*.pgm")):
            data = f.read_bytes()
            head = re.match(rb"P5\s+(\d+)\s+(\d+)\s+(\d+)\s", data)
            w, h = int(head[1]), int(head[2])
            px = data[head.end() :]
            scale = w / width
            cols = [c for c in range(w) if (c + 1) / scale < left - 3 or c / scale > right + 3]
            for c in cols:
                if min(px[r * w + c] for r in range(h)) < 128:
                    bad.append((int(f.stem.split("-")[1]), round(c / scale, 1)))
                    break
        return bad


def overfull_boxes(log: Path, limit: float = 1.0) -> list[str]:
    """The LaTeX log's ``Overfull \\hbox`` reports wider than ``limit`` pt (a line, or a
    table cell, that runs into its neighbour or the margin)."""
    text = log.read_text(errors="replace")
    return [
        m[0]
        for m in re.finditer(r"Overfull \\hbox \(([\d.]+)pt too wide\)[^\n]*\n[^\n]*", text)
        if float(m[1]) > limit
    ]


def _need_pdf_tools():
    for tool in ("pdftotext", "pdftoppm", "pdflatex"):
        if not shutil.which(tool):
            pytest.skip(f"{tool} is not installed (poppler-utils, TeX Live; .ci/run)")


@pytest.mark.slow
def test_the_page_checks_can_fail(tmp_path):
    """A table wider than the text block (its last column off the page) is flagged by
    every check; a page that fits is not."""
    import subprocess

    _need_pdf_tools()
    width, left, right = pdf_geometry()
    margin = (width - right) / _UNIT_PT["pt"]
    body = {
        "fits": r"A short table: \begin{tabular}{ll} a & b \\ \end{tabular}",
        "wide": r"\noindent\begin{tabular}{lllll} evidence & "
        + r"\texttt{tests/paper/test\_register.py::test\_fig2\_parameters\_give\_no\_orbit} & "
        + r"\texttt{tests/derive/test\_optimal.py::test\_attainable\_interval} & "
        + r"cut & off \\ \end{tabular}",
    }
    found = {}
    for name, text in body.items():
        (tmp_path / f"{name}.tex").write_text(
            "\\documentclass[a4paper,10pt]{article}\n"
            f"\\usepackage[hmargin={{{left / _UNIT_PT['pt']:.2f}pt,{margin:.2f}pt}}]{{geometry}}\n"
            "\\pagestyle{empty}\\begin{document}\n" + text + "\n\\end{document}\n"
        )
        subprocess.run(
            ["pdflatex", "-interaction=nonstopmode", f"{name}.tex"],
            cwd=tmp_path,
            capture_output=True,
            check=False,
        )
        pdf_path = tmp_path / f"{name}.pdf"
        found[name] = (
            words_outside(pdf_path, left, right),
            runs_outside(pdf_path, left, right),
            inked_margins(pdf_path, width, left, right),
            overfull_boxes(tmp_path / f"{name}.log"),
        )
    assert found["fits"] == ([], [], [], []), found["fits"]
    words, runs, ink, boxes = found["wide"]
    assert words and ink and boxes, (words, ink, boxes)  # the column that crosses the edge
    assert "cut off" in " ".join(r[1] for r in runs), runs  # the text beyond the page


@pytest.mark.slow
def test_pdf_stays_in_the_text_block(pdf):
    """Every page of the built PDF: no word starts or ends outside the text block
    (``pdftotext -bbox``), no text run starts outside it, on the page or off it (pypdf),
    no ink in the side margins (``pdftoppm``), and the LaTeX log
    reports no line or table cell wider than its box. The paper size is the configured one."""
    _need_pdf_tools()
    path = ROOT / "_build" / "latex" / "wormsym.pdf"  # the fixture's file
    width, left, right = pdf_geometry()
    assert abs(float(pdf.pages[0].mediabox.width) - width) < 0.5
    assert words_outside(path, left, right) == []
    assert runs_outside(path, left, right) == []
    assert inked_margins(path, width, left, right) == []
    assert overfull_boxes(path.with_suffix(".log")) == []


@pytest.mark.slow
def test_pdf_explore_chapter_points_to_the_html_book(pdf_pages):
    text = " ".join(" ".join(pdf_pages).split())
    assert "the sliders, the live values and the plots of this page run in a web browser" in (
        text.lower()
    )
    assert "Move a slider" not in text


# -- the reader's check: every page as a reader sees it --------------------------------

_READER_JS = r"""
const out = {tex: [], literals: [], overflow: [], images: [], words: []};
const main = document.querySelector('article.bd-article') || document.querySelector('main')
  || document.body;
const visible = (root) => {
  const k = root.cloneNode(true);
  k.querySelectorAll('pre, code, mjx-container, script, style, .highlight, kbd, samp')
    .forEach(e => e.remove());
  return k;
};
// raw TeX left in the prose (outside code and typeset math)
document.body.appendChild(Object.assign(document.createElement('div'), {id: '__ws_probe'}));
const probe = document.getElementById('__ws_probe');
probe.style.cssText = 'position:absolute;left:-99999px;top:0;width:800px';
probe.appendChild(visible(main));
const prose = probe.innerText;
probe.remove();
for (const raw of ['\\frac', '\\left', '\\right', '\\begin{', '\\end{', '\\mathrm',
                   '\\displaystyle', '\\text{', '$$']) {
  if (prose.includes(raw)) out.tex.push(raw);
}
const dollars = prose.match(/\$[^$\n]{1,80}\$/g);
if (dollars) out.tex.push(...dollars.slice(0, 3));
// Python literals in table cells (code in a cell is code, not a value)
const sig = (s) => s.replace(/e.*$/i, '').replace(/[-.]/g, '').replace(/^0+/, '').length;
for (const cell of main.querySelectorAll('td, th')) {
  const k = cell.cloneNode(true);
  k.querySelectorAll('code, pre, mjx-container, script').forEach(e => e.remove());
  const t = k.textContent.trim();
  if (/^(True|False|None|nan|inf|-inf)$/.test(t)) out.literals.push(t);
  for (const num of t.match(/-?\d+\.\d+(?:e[-+]?\d+)?/gi) || []) {
    if (sig(num) > 10) out.literals.push(num);
  }
}
// tables and their cells: content wider than the box, unless a scrolling container
// (overflow-x auto or scroll) holds the table
const col = main.getBoundingClientRect();
const scrolls = (e) => {
  for (let p = e.parentElement; p && p !== document.body; p = p.parentElement) {
    const o = getComputedStyle(p).overflowX;
    if (o === 'auto' || o === 'scroll') return true;
  }
  return false;
};
for (const t of main.querySelectorAll('table')) {
  if (scrolls(t)) continue;
  const box = t.parentElement;
  const r = t.getBoundingClientRect();
  if (r.right > col.right + 1 || box.scrollWidth > box.clientWidth + 1) {
    out.overflow.push(['table', Math.round(r.width), Math.round(box.clientWidth)]);
  }
  for (const c of t.querySelectorAll('td, th')) {
    if (c.scrollWidth > c.clientWidth + 1) {
      out.overflow.push(['cell', c.textContent.trim().slice(0, 40), c.scrollWidth, c.clientWidth]);
    }
  }
}
// images shown below 60 % of their natural width
for (const img of main.querySelectorAll('img')) {
  const w = img.getBoundingClientRect().width;
  if (img.naturalWidth > 0 && w > 0 && w < 0.6 * img.naturalWidth) {
    out.images.push([img.getAttribute('src').split('/').pop().slice(0, 30), Math.round(w),
                     img.naturalWidth]);
  }
}
// tracker words anywhere a reader sees (menus and headers included)
const all = document.body.innerText;
for (const m of all.match(/\b(issues?|TODO)\b/gi) || []) out.words.push(m);
return out;
"""


@pytest.mark.slow
@pytest.mark.parametrize("width", WIDTHS)
def test_readers_check(walk, width):
    """Every built page at ``width`` px, as a reader sees it: no raw TeX in the prose,
    no Python literal (``True``, ``None``, a float of more than 10 significant digits) in
    a table cell, no table or cell whose content overflows its box (a table inside a
    scrolling container is allowed), no image shown below 60 % of its natural width, and
    no "issue" or "TODO" anywhere in the visible text."""
    names, seen = walk
    bad = {}
    for name in names:
        found = {k: v[:4] for k, v in seen[width, name]["reader"].items() if v}
        if found:
            bad[name] = found
    assert bad == {}, bad


_DEFECTS = """<!DOCTYPE html><html><body><main><article class="bd-article" style="width:600px">
<p>Raw TeX: $T_{1r} = 0.36$ and \\frac{a}{b} left in the prose; the issue tracker.</p>
<table><tr><td>True</td><td>6.111111111111112</td><td>0.25</td></tr></table>
<div style="width:200px"><table><tr><td>a_very_long_identifier_without_any_break_in_it_at_all_x
</td></tr></table></div>
<div style="width:200px;overflow-x:auto"><table><tr><td>a_very_long_identifier_without_any_
break_in_it_at_all_but_scrolling</td></tr></table></div>
<img style="width:300px" src="data:image/svg+xml,%3Csvg xmlns='http://www.w3.org/2000/svg'
 width='1000' height='10'%3E%3C/svg%3E">
</article></main></body></html>"""


@pytest.mark.slow
def test_readers_check_can_fail(browser, tmp_path):
    """The reader's check on a page with one defect of each kind finds each of them, and
    passes over the table in a scrolling container and the 0.25 cell."""
    (tmp_path / "defects.html").write_text(_DEFECTS)
    browser.get((tmp_path / "defects.html").as_uri())
    found = browser.execute_script(_READER_JS)
    assert set(found["tex"]) >= {"\\frac", "$T_{1r} = 0.36$"}, found["tex"]
    assert found["literals"] == ["True", "6.111111111111112"], found["literals"]
    # the narrow box's table, not the one in the scrolling container
    assert [o[0] for o in found["overflow"]].count("table") == 1, found["overflow"]
    assert "scrolling" not in str(found["overflow"])
    assert found["images"] and found["images"][0][1:] == [300, 1000], found["images"]
    assert found["words"] == ["issue"], found["words"]


@pytest.mark.slow
def test_using_page_animations_play_offline(server, browser):
    """The "Using wormsym" page as built: five pictures, no error or stderr output, and two
    embedded animations (the paper's optimal gait, the best speed gait) whose frames all
    decode and advance with the network blocked, nothing fetched but the local site."""
    import time

    base, html = server
    assert (html / "book" / "using.html").exists()
    _load(browser, f"{base}/book/using.html")
    n_img = browser.execute_script(
        "return [...document.querySelectorAll('main img')].filter(i => i.naturalWidth > 0).length"
    )
    assert n_img >= 5  # simulate --plot, optimize --plot, the sweep map, MuJoCo, --model
    assert (
        browser.execute_script(
            "return document.querySelectorAll('.output.stderr, .output.traceback').length"
        )
        == 0
    )
    names = browser.execute_script(
        "return Object.keys(window).filter(k => /^anim[0-9a-f]{32}$/.test(k))"
    )
    assert len(names) == 2, names
    for name in names:
        n = browser.execute_script(f"return {name}.frames.length")
        assert n >= 20
        loaded = browser.execute_script(
            f"return {name}.frames.filter(f => f.complete && f.naturalWidth > 0).length"
        )
        assert loaded == n  # every frame decodes (embedded data, nothing fetched)
        browser.execute_script(f"{name}.play_animation()")
        seen = set()
        for _ in range(12):
            seen.add(browser.execute_script(f"return {name}.current_frame"))
            time.sleep(0.15)
        browser.execute_script(f"{name}.pause_animation()")
        assert len(seen) >= 4, seen  # the frames advance
        src = browser.execute_script(
            f"return document.getElementById({name}.img_id).src.slice(0, 22)"
        )
        assert src == "data:image/png;base64,"
    urls = browser.execute_script(
        "return performance.getEntriesByType('resource').map(e => e.name)"
    )
    assert all(u.startswith((base, "data:")) for u in urls), [
        u for u in urls if not u.startswith((base, "data:"))
    ]
