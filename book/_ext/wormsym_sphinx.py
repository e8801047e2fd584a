"""Sphinx glue for the wormsym book.

* In this Jupyter Book 1 stack (Sphinx 7.4, sphinx-thebe 0.3, sphinx-togglebutton) the
  inline configuration scripts of sphinx-thebe and sphinx-togglebutton are registered
  twice (once with ``filename=None``, once with ``filename=""``); the duplicates are
  dropped from each page's script list.
* The book is offline: sphinx-thebe's configuration script (it names a CDN URL) and its
  loader are dropped, and the theme's links to external sites are removed (see
  :func:`_offline`); ``tests/test_book.py`` greps every built page for external URLs.
* autodoc's source analysis finds the ``#:`` comments of every module it documents, and
  with them the place of every definition, by tokenizing the module in pure Python; the
  book never asks for those places (no ``viewcode``, no ``literalinclude :pyobject:``),
  so they are found only when asked for (:func:`definitions_on_demand`), the same way:
  about a third of the API pages' reading time.
* The Explore page's generated scripts (``wormsym.verbs.book.write_explore_static``) are
  written by a child process while Sphinx reads the pages, into a folder that is added to
  ``html_static_path`` with ``book/_static`` (the page's own script and the CSS).
* The PDF (and every builder that does not write HTML) leaves out the code that the HTML
  folds: a code cell tagged ``hide-input`` or ``hide-cell`` keeps its output and loses its
  source (:class:`DropFoldedCode`). myst-nb itself leaves out what ``remove-input``,
  ``remove-output`` and ``remove-cell`` remove, for every builder; sphinx-togglebutton's
  folding exists only in HTML, so without this the PDF printed every folded cell in full.
"""

import re
import subprocess
import sys
from pathlib import Path

from docutils import nodes
from sphinx.transforms.post_transforms import SphinxPostTransform

_EXTERNAL = re.compile(r"https?://", re.I)


def _dedupe_scripts(app, pagename, templatename, context, doctree):
    files = context.get("script_files")
    if not files:
        return
    seen, out = set(), []
    for js in files:
        attrs = getattr(js, "attributes", {}) or {}
        body = str(attrs.get("body", ""))
        name = getattr(js, "filename", None) or ""
        if "thebe" in name.lower() or "THEBE" in body or _EXTERNAL.search(name + body):
            continue  # sphinx-thebe: a kernel launcher from a CDN, not for an offline book
        key = (name, tuple(sorted((k, str(v)) for k, v in attrs.items())))
        if key in seen:
            continue
        seen.add(key)
        out.append(js)
    context["script_files"] = out
    css = context.get("css_files")
    if css:
        context["css_files"] = [
            c
            for c in css
            if not _EXTERNAL.search(getattr(c, "filename", "") or "")
            and "thebe" not in (getattr(c, "filename", "") or "").lower()
        ]


_ANCHOR = re.compile(r"<a\b[^>]*\bhref=\"https?://[^\"]*\"[^>]*>(.*?)</a>", re.S | re.I)


def _offline(app, exception):
    """Remove the theme's external links (footer credits, theme metadata) from the pages."""
    if exception is not None or app.builder.format != "html":
        return
    for page in Path(app.outdir).rglob("*.html"):
        text = page.read_text(encoding="utf-8")
        new = _ANCHOR.sub(r"<span>\1</span>", text)
        new = re.sub(r'\s(?:xmlns|content)="https?://[^"]*"', "", new)
        if new != text:
            page.write_text(new, encoding="utf-8")


_generator: dict = {}


def _config_inited(app, config):
    srcdir = Path(app.srcdir)
    gen = srcdir / "_build" / ".wormsym_static"
    gen.mkdir(parents=True, exist_ok=True)
    config.html_static_path = [
        *list(config.html_static_path or []),
        str(srcdir / "book" / "_static"),
        str(gen),
    ]


def _builder_inited(app):
    app.add_css_file("wormsym.css")
    toc = Path(getattr(app.config, "external_toc_path", "") or "")
    wants = app.builder.format == "html" and toc.is_file() and "book/explore" in toc.read_text()
    if not wants:
        return

    # a child process, not a thread: a thread importing SymPy and wormsym beside the
    # build's own imports (autodoc) was seen to fail ("SymPy now depends on mpmath"), as
    # two threads importing one package can see it half initialised
    code = (
        "import sys; from pathlib import Path; "
        "from wormsym.verbs.book import write_explore_static; "
        "write_explore_static(Path(sys.argv[1]))"
    )
    _generator["process"] = subprocess.Popen(
        [sys.executable, "-c", code, str(app.srcdir)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )


def _join_generator(app, env=None):
    """Wait for the Explore page's scripts (before Sphinx copies the static files)."""
    proc = _generator.pop("process", None)
    if proc is not None:
        _, err = proc.communicate()
        if proc.returncode != 0:
            last = (err.strip().splitlines() or ["no message"])[-1]
            raise RuntimeError(
                f"the Explore page's scripts were not generated (exit {proc.returncode}): {last}"
            )
    return []


def _no_type_in_data_comments(app, what, name, obj, options, lines):
    """``#: words, more words: text`` is prose: keep napoleon from reading a type in it."""
    if what in ("data", "attribute") and lines and ": " in lines[0]:
        lines[0] = lines[0].replace(": ", " \u2014 ", 1)


def definitions_on_demand() -> bool:
    """Find definitions' places in a module's source only when ``find_tags`` asks.

    ``sphinx.pycode.ModuleAnalyzer.analyze`` runs ``Parser.parse``: the ``#:`` comments
    and annotations (from the AST), then every definition's lines (``DefinitionFinder``,
    a pure-Python pass over the module's tokens), which only ``find_tags`` returns. After
    this, ``parse`` leaves the definitions out and ``find_tags`` makes them, with Sphinx's
    own ``Parser.parse_definition``, the first time it is called. Returns whether the
    change is in place (False where this Sphinx lacks the methods it relies on).
    """
    try:
        from sphinx.pycode import ModuleAnalyzer
        from sphinx.pycode.parser import Parser
    except ImportError:
        return False
    if getattr(Parser, "_wormsym_on_demand", False):
        return True
    needed = {Parser: ("parse_comments", "parse_definition"), ModuleAnalyzer: ("analyze",)}
    if not all(callable(getattr(cls, n, None)) for cls, names in needed.items() for n in names):
        return False

    def parse(self) -> None:
        self.parse_comments()
        self.definitions = None  # made by find_tags when asked

    def find_tags(self):
        self.analyze()
        if self.tags is None:
            parser = Parser(self.code)
            parser.parse_definition()
            self.tags = parser.definitions
        return self.tags

    Parser.parse = parse
    ModuleAnalyzer.find_tags = find_tags
    Parser._wormsym_on_demand = True
    return True


#: the tags of a code cell whose source the HTML folds behind a button (sphinx-togglebutton,
#: myst-nb's ``hide_mode``): the other builders leave that source out, keep the output
FOLDED_CODE_TAGS = frozenset({"hide-input", "hide-cell"})


def folded_tags(cell: nodes.Element) -> set[str]:
    """The tags of :data:`FOLDED_CODE_TAGS` that a myst-nb code cell carries (else empty).

    A code cell is myst-nb's ``container`` with ``nb_element="cell_code"``; its tags are
    the cell's ``metadata.tags`` (``cell_metadata``).
    """
    if not isinstance(cell, nodes.container) or cell.get("nb_element") != "cell_code":
        return set()
    tags = (cell.get("cell_metadata") or {}).get("tags") or ()
    return FOLDED_CODE_TAGS.intersection(tags)


def drop_folded_code(doctree: nodes.Node) -> int:
    """Remove the source of every folded code cell (:func:`folded_tags`) from ``doctree``.

    The cell's ``cell_code_source`` container goes; its outputs stay where they were. A
    cell left with nothing (no output) goes as a whole. Returns how many sources went.
    """
    removed = 0
    for cell in list(doctree.findall(nodes.container)):
        if not folded_tags(cell):
            continue
        for child in list(cell.children):
            if isinstance(child, nodes.container) and (
                child.get("nb_element") == "cell_code_source"
            ):
                cell.remove(child)
                removed += 1
        if not cell.children and cell.parent is not None:
            cell.parent.remove(cell)
    return removed


class DropFoldedCode(SphinxPostTransform):
    """Leave out the code the HTML folds (:func:`drop_folded_code`).

    For every builder that does not write HTML (the PDF's LaTeX, text, man pages).
    """

    default_priority = 200  # before the LaTeX builder's own post-transforms

    def is_supported(self) -> bool:
        """Whether the builder writes no HTML (where sphinx-togglebutton folds the code)."""
        return self.app.builder.format != "html"

    def run(self, **kwargs) -> None:
        """Drop the folded cells' sources from the document being written."""
        drop_folded_code(self.document)


def setup(app):
    """Register the hooks (the page hook runs after the extensions that add scripts)."""
    definitions_on_demand()
    app.connect("config-inited", _config_inited)
    app.connect("autodoc-process-docstring", _no_type_in_data_comments, priority=100)
    app.connect("builder-inited", _builder_inited)
    app.connect("env-updated", _join_generator)
    app.connect("html-page-context", _dedupe_scripts, priority=900)
    app.connect("build-finished", _offline)
    app.add_post_transform(DropFoldedCode)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
