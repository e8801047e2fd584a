"""The built book, checked in a real browser (headless Chromium via Selenium).

The book is built once per session (``wormsym.book.build``; the execution cache makes a
rebuild cheap) and served on 127.0.0.1. Every page must load without console errors,
every equation must be typeset by MathJax (no raw TeX left), every image must load. A
screenshot of the index page is saved to ``_build/screenshots/index.png``.

Needs the ``book`` extra and Debian's chromium and chromium-driver (``.ci/run`` installs
them); without them the tests are skipped and say why.
"""

import functools
import http.server
import shutil
import threading
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")

pytest.importorskip("jupyter_book", reason="the book extra is not installed")
selenium = pytest.importorskip("selenium", reason="selenium (book extra) is not installed")


@pytest.fixture(scope="module")
def built():
    from wormsym.book import build

    paths = build(report=True)
    return paths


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
    for sub in ("book", "derivations"):
        out += sorted(f"{sub}/{p.name}" for p in (html / sub).glob("*.html"))
    return out


def test_book_outputs_exist(built):
    index, report = built[0], built[1]
    assert index.exists() and report.exists()
    assert report.stat().st_size > 100_000  # the executed report embeds its figures


def test_every_page_in_the_browser(server, browser):
    from selenium.webdriver.support.ui import WebDriverWait

    base, html = server
    names = pages(html)
    assert len(names) >= 13
    for name in names:
        browser.get(f"{base}/{name}")
        WebDriverWait(browser, 30).until(
            lambda d: d.execute_script("return document.readyState") == "complete"
        )
        # MathJax 3: wait until typesetting has finished
        WebDriverWait(browser, 30).until(
            lambda d: d.execute_script(
                "return !window.MathJax || (MathJax.startup && MathJax.startup.promise"
                " && (window.__wsdone = window.__wsdone || (MathJax.startup.promise.then("
                "() => window.__wsok = true), true)) && window.__wsok === true)"
            )
        )
        untypeset = browser.execute_script(
            "return Array.from(document.querySelectorAll('.math')).filter("
            "e => !e.querySelector('mjx-container')).map(e => e.textContent.slice(0, 60))"
        )
        assert untypeset == [], (name, untypeset[:3])
        body = browser.execute_script(
            "const c = document.querySelector('main') || document.body;"
            "const k = c.cloneNode(true); k.querySelectorAll('pre, code, mjx-container, "
            "script, style, .highlight').forEach(e => e.remove()); return k.innerText"
        )
        for raw in ("\\frac", "\\left", "\\begin{", "$$"):
            assert raw not in body, (name, raw)
        broken = browser.execute_script(
            "return Array.from(document.images).filter(i => !(i.complete && "
            "i.naturalWidth > 0)).map(i => i.src)"
        )
        assert broken == [], (name, broken)
        errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
        assert errors == [], (name, errors)
    browser.get(f"{base}/index.html")
    shots = ROOT / "_build" / "screenshots"
    shots.mkdir(parents=True, exist_ok=True)
    assert browser.save_screenshot(str(shots / "index.png"))


def test_figures_are_in_the_simulations_chapter(server, browser):
    base, _ = server
    browser.get(f"{base}/derivations/07-simulations.html")
    n = browser.execute_script("return document.images.length")
    assert n >= 4


def test_a_failing_cell_fails_the_build(tmp_path):
    """The book's own configuration turns a cell error into a failed build."""
    from wormsym.book import BuildError, build_html

    shutil.copytree(ROOT / "book", tmp_path / "book")
    (tmp_path / "wormsym").mkdir()  # the package hash needs the folder
    (tmp_path / "book" / "_toc.yml").write_text("format: jb-book\nroot: book/broken\n")
    (tmp_path / "book" / "broken.md").write_text(
        "---\njupytext:\n  text_representation:\n    extension: .md\n    format_name: myst\n"
        "kernelspec:\n  display_name: Python 3\n  language: python\n  name: python3\n---\n"
        "# Broken\n\n```{code-cell} ipython3\nassert 1 == 2, 'a wrong formula'\n```\n"
    )
    with pytest.raises(BuildError, match="failed"):
        build_html(tmp_path)
