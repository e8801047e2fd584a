"""wormsym.app.book: the build log read as chapter progress, and the offline standalone report.

The built book is checked in tests/test_book.py; its browser set-up (network blocked) is
reused here for the report.
"""

import functools
import http.server
import re
import threading
from html.parser import HTMLParser
from pathlib import Path

import pytest

from tests.test_book import CHROMIUM, DRIVER, _load, browser  # noqa: F401 (a fixture)

ROOT = Path(__file__).resolve().parents[2]


def test_chapter_progress_lines():
    from wormsym.app.book import chapter_progress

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
    from wormsym.app.book import copy_mathjax

    script = copy_mathjax(tmp_path / "mathjax")
    assert script == tmp_path / "mathjax" / "tex-chtml.js" and script.stat().st_size > 100_000
    assert list((tmp_path / "mathjax" / "output" / "chtml" / "fonts" / "woff-v2").glob("*.woff"))
    assert (tmp_path / "mathjax" / "input" / "tex" / "extensions" / "cancel.js").exists()


@pytest.fixture(scope="module")
def report():
    pytest.importorskip("jupyter_book", reason="the book extra is not installed")
    from wormsym.app.book import build_report

    return build_report()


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
