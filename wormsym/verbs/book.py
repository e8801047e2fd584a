"""Build the Jupyter Book (HTML, optionally PDF) and the standalone reproduction report.

The book's sources are ``book/`` (configuration, front matter, API reference) and
``derivations/`` (one executed MyST notebook per chapter); it is built from the
repository root with Jupyter Book 1, ``-W -n --keep-going``, so that any cell error or
warning fails the build. Execution is cached (jupyter-cache): a rebuild with nothing
changed re-executes nothing.

Jupyter Book 1 executes the chapters one after another, inside Sphinx's read phase. So
:func:`build_html` first executes the chapters that the cache lacks itself, ``jobs`` at a
time (read exactly as myst-nb reads them; each job's kernel runs one chapter after
another, its namespace reset between them, ``_execute_chapter``), and stores them in
the same cache; Jupyter Book then renders every chapter from the cache. A chapter that fails
there is left out of the cache, so the build executes it again and reports its error as
before. The standalone report (:func:`build_report`) is made again only when what it
reads changed: a hash of its inputs is stored as text beside it. :func:`build` makes it
from the book's own execution of its chapter (the cache), so the chapter runs once.
"""

from __future__ import annotations

import compileall
import hashlib
import importlib.util
import json
import multiprocessing
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from importlib import metadata
from multiprocessing import util
from pathlib import Path

from wormsym import __version__
from wormsym.verbs.outdir import OutputTransaction
from wormsym.verbs.processes import end_children

ROOT = Path(__file__).resolve().parent.parent.parent
#: chapters executed at once before Jupyter Book renders them (``wormsym book --jobs``)
JOBS = 2
#: the most ``--jobs`` takes (each job is a kernel)
MAX_JOBS = 16


class BuildError(RuntimeError):
    """The book did not build (a cell failed, or Sphinx warned)."""


def _tool(name: str) -> str:
    here = Path(sys.executable).parent / name
    found = str(here) if here.exists() else shutil.which(name)
    if not found:
        raise BuildError(f"{name} is not installed: pip install -e '.[book]'")
    return found


def _package_hash(root: Path) -> str:
    h = hashlib.sha256()
    for p in sorted((root / "wormsym").rglob("*.py")):
        h.update(p.relative_to(root).as_posix().encode())
        h.update(p.read_bytes())
    return h.hexdigest()


def compile_package(root: Path = ROOT) -> bool:
    """Byte-compile the package in place (``__pycache__``), once for every kernel.

    Each job's kernel imports ``wormsym`` from its source folder (as does each chapter
    that Jupyter Book executes itself); where ``PYTHONDONTWRITEBYTECODE`` is set (as on
    some machines) none of them writes what it compiled, and every kernel compiled the
    package again. Returns whether every module compiled (a read-only folder is no error:
    the kernels then compile).
    """
    return bool(compileall.compile_dir(str(root / "wormsym"), quiet=2))


def invalidate_stale_cache(root: Path = ROOT) -> bool:
    """Drop the execution cache when the package changed since it was filled.

    jupyter-cache keys on a notebook's code cells only, and Sphinx re-reads only changed
    sources; the chapters' results also depend on the package, so a changed package
    drops both the cache and Sphinx's environment. Returns whether it did.
    """
    stamp = root / "_build" / ".wormsym-package-hash"
    now = _package_hash(root)
    stale = not stamp.exists() or stamp.read_text() != now
    if stale:  # Sphinx's environment holds the executed outputs too
        for d in (root / "_build" / ".jupyter_cache", root / "_build" / ".doctrees"):
            if d.exists():
                shutil.rmtree(d)
    stamp.parent.mkdir(parents=True, exist_ok=True)
    stamp.write_text(now)
    return stale


def explore_sources() -> dict[str, str]:
    """The generated scripts of the Explore page: ``{file name: text}``.

    ``wormsym.js`` is ``wormsym export --lang javascript``; ``wormsym_explore_data.js``
    holds the paper's parameters (:mod:`wormsym.paper.reproduce`) as the sliders' start and the
    bounds of the paper's placement (:func:`wormsym.paper.second_problem.paper_bound_exprs`),
    printed by the same JavaScript printer.
    """
    from wormsym.export.languages import javascript_function, javascript_sources
    from wormsym.paper import reproduce, second_problem

    t1_hi, v_lo = second_problem.paper_bound_exprs()
    P = reproduce.PAPER
    defaults = {
        "T": P.T,
        "f_bw": P.f_bw,
        "rho": P.rho,
        "eta": P.eta,
        "L": P.L,
        "T1r": reproduce.PAPER_T1R,
        "Tminr": reproduce.PAPER_TMINR,
        "u_ratio": reproduce.U_RATIO,
        "v_ratio": reproduce.V_RATIO,
    }
    lines = [
        "// Generated by wormsym.verbs.book.explore_sources from the derivations. Do not edit.",
        "(function (root) {",
        '  "use strict";',
    ]
    args = {}
    for name, expr, doc in (
        ("T1_hi_paper", t1_hi, "printed upper bound of T1 (eqn_bound_final_T1)"),
        ("v1_lo_paper", v_lo, "printed lower bound of v1 with the printed K (eqn_bound_final_v)"),
    ):
        fn, args[name] = javascript_function(name, expr, doc)
        lines += fn
    lines += [
        f"  const ARGS = {json.dumps(args)};",
        "  const FORMULAS = {" + ", ".join(args) + "};",
        "  root.wormsymExplore = {",
        f"    DEFAULTS: {json.dumps(defaults)},",
        "    ARGS,",
        "    FORMULAS,",
        "    evaluate: (name, p) => FORMULAS[name](...ARGS[name].map((k) => p[k])),",
        "  };",
        '})(typeof globalThis !== "undefined" ? globalThis : this);',
    ]
    return {**javascript_sources(), "wormsym_explore_data.js": "\n".join(lines) + "\n"}


def write_explore_static(root: Path = ROOT) -> Path:
    """Write :func:`explore_sources` to ``_build/.wormsym_static`` unless up to date.

    The folder is one of the book's ``html_static_path`` entries (``book/_ext``); it is
    regenerated when the package changed (the same hash as the execution cache). The
    scripts and the stamp are renamed in together (:class:`wormsym.verbs.outdir.OutputTransaction`).
    """
    out = root / "_build" / ".wormsym_static"
    stamp = out / ".package-hash"
    now = _package_hash(ROOT)
    if stamp.exists() and stamp.read_text() == now:
        return out
    out.mkdir(parents=True, exist_ok=True)
    with OutputTransaction(out, "the book's static folder") as tx:  # all or nothing
        for name, text in explore_sources().items():
            tx.write_text(name, text)
        tx.write_text(stamp.name, now)
    return out


def _book_config(root: Path) -> dict:
    import yaml

    return yaml.safe_load((root / "book" / "_config.yml").read_text()) or {}


def _myst_extensions(conf: dict) -> list[str]:
    """The MyST extensions the book enables (``parse.myst_enable_extensions``)."""
    return list((conf.get("parse") or {}).get("myst_enable_extensions") or ())


def notebook_sources(root: Path = ROOT) -> list[Path]:
    """The documents of the table of contents that are MyST notebooks, in its order.

    A document is a notebook when it starts with a jupytext header (myst-nb's own test,
    ``myst_nb.core.read.is_myst_markdown_notebook``); the others are plain pages.
    """
    import yaml
    from myst_nb.core.read import is_myst_markdown_notebook

    toc = yaml.safe_load((root / "book" / "_toc.yml").read_text()) or {}
    files = [toc.get("root")]

    def walk(entries: Sequence) -> None:
        for e in entries or ():
            if isinstance(e, dict):
                files.append(e.get("file"))
                for key in ("chapters", "sections", "parts"):
                    walk(e.get(key, ()))

    walk(toc.get("parts", ()))
    walk(toc.get("chapters", ()))
    out = []
    for f in files:
        if not f:
            continue
        p = root / (f if f.endswith((".md", ".ipynb")) else f + ".md")
        if p.suffix == ".md" and p.is_file() and is_myst_markdown_notebook(p.read_text()):
            out.append(p)
    return out


def _read_notebook(path: Path, extensions: Sequence[str]):
    """``path`` as myst-nb reads a MyST notebook (so that the cache keys agree)."""
    from myst_nb.core.read import read_myst_markdown_notebook
    from myst_parser.config.main import MdParserConfig

    config = MdParserConfig(enable_extensions=set(extensions))
    return read_myst_markdown_notebook(
        path.read_text(), config=config, add_source_map=True, path=path
    )


#: this worker process's notebook client: its kernel runs one chapter after another
#: (:func:`_execute_chapter`); shut down when the worker exits (:func:`_worker_start`)
_CLIENT = None

#: run in the kernel before each chapter after its first: a fresh namespace and history
#: (execution counts from 1, as in a new kernel), the chapter's folder, no open figure and
#: the kernel's own matplotlib backend (``MPLBACKEND``, the inline one) if pyplot is loaded
_PRELUDE = (
    "get_ipython().reset(new_session=True, aggressive=False)\n"
    "import os as _os, sys as _sys\n"
    "_os.chdir({cwd!r})\n"
    "if 'matplotlib.pyplot' in _sys.modules:\n"
    "    _plt = _sys.modules['matplotlib.pyplot']\n"
    "    _plt.close('all')\n"
    "    _backend = _os.environ.get('MPLBACKEND')\n"
    "    if _backend and _plt.get_backend() != _backend:\n"
    "        _plt.switch_backend(_backend)\n"
    "    del _plt, _backend\n"
    "del _os, _sys\n"
)


def _drop_client() -> None:
    """Shut this worker's kernel down (after a failed chapter, and at the worker's exit)."""
    global _CLIENT
    client, _CLIENT = _CLIENT, None
    if client is not None:
        try:
            client._cleanup_kernel()  # nbclient's own shutdown: the kernel and its channels
        except Exception:  # noqa: BLE001 (a dead kernel is already gone)
            pass


def _worker_start() -> None:
    """Initializer of :func:`pre_execute`'s workers: their kernel is shut down at exit.

    A multiprocessing worker runs ``multiprocessing.util``'s finalizers when it exits (not
    ``atexit``), so the kernel is registered there.
    """
    util.Finalize(None, _drop_client, exitpriority=10)


def _execute_chapter(
    path: str, extensions: Sequence[str], timeout: int
) -> tuple[str, str | None, float, str]:
    """Execute one chapter in its folder: ``(path, notebook JSON or None, seconds, error)``.

    Run in a worker process of :func:`pre_execute`, as myst-nb runs it
    (``jupyter_cache.executors.utils.single_nb_execution``: nbclient, errors not allowed,
    the notebook's own ``execution`` metadata honoured), except that the worker's kernel
    is kept from one chapter to the next: before each later chapter, ``_PRELUDE``
    resets its namespace and history, moves it to the chapter's folder, closes every
    figure and restores the kernel's matplotlib backend, so a chapter sees none of
    another's names and its execution counts start at 1. What stays is what a chapter
    cannot see but through the package: imported modules and the package's memoised
    derivations, which are the same in every chapter. A chapter that fails takes its
    kernel down with it; the next one starts a new kernel.
    """
    global _CLIENT
    import nbformat
    from nbclient import NotebookClient

    nb = _read_notebook(Path(path), extensions)
    meta = nb.metadata.get("execution", {})
    timeout = meta.get("timeout", timeout)
    allow_errors = meta.get("allow_errors", False)
    cwd = str(Path(path).resolve().parent)
    t0 = time.perf_counter()
    # the kernel's own stderr (start-up warnings) goes to a log, as in Jupyter Book's build
    with tempfile.TemporaryFile() as log:
        saved = os.dup(2)
        os.dup2(log.fileno(), 2)
        try:
            if _CLIENT is None:
                _CLIENT = NotebookClient(
                    nb, timeout=timeout, allow_errors=allow_errors, record_timing=False
                )
                _CLIENT.execute(cwd=cwd, cleanup_kc=False)
            else:
                _CLIENT.timeout, _CLIENT.allow_errors = timeout, allow_errors
                # the prelude runs as the only cell of a notebook of its own (nbclient puts
                # an executed cell back into its client's notebook at its index)
                prelude = nbformat.v4.new_code_cell(_PRELUDE.format(cwd=cwd))
                _CLIENT.nb = nbformat.v4.new_notebook(cells=[prelude])
                _CLIENT.execute_cell(prelude, 0, store_history=False)
                _CLIENT.nb = nb
                _CLIENT.execute(cleanup_kc=False)
        except Exception as err:  # noqa: BLE001 (reported as the chapter's failure)
            _drop_client()
            return path, None, time.perf_counter() - t0, f"{type(err).__name__}"
        finally:
            os.dup2(saved, 2)
            os.close(saved)
    return path, nbformat.writes(nb), time.perf_counter() - t0, ""


def pre_execute(
    root: Path = ROOT, jobs: int = JOBS, progress: Callable[[str], None] | None = None
) -> dict[str, float]:
    """Execute the chapters missing from the execution cache, ``jobs`` at a time.

    Each executed chapter is stored in ``_build/.jupyter_cache`` as myst-nb stores the
    chapters it executes, so that Jupyter Book then uses the cached outputs. A chapter
    that fails is not stored (the build executes it again and reports the error).

    Returns
    -------
    dict
        ``{chapter: seconds}`` of the chapters executed here (failed ones included).
    """
    import nbformat
    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    say = progress or _stderr
    conf = _book_config(root)
    ext = _myst_extensions(conf)
    timeout = int((conf.get("execute") or {}).get("timeout", 30))
    cache = get_cache(str(root / "_build" / ".jupyter_cache"))
    todo = []
    for p in notebook_sources(root):
        try:
            cache.match_cache_notebook(_read_notebook(p, ext))
        except KeyError:
            todo.append(p)
    if not todo:
        return {}
    name = {str(p): p.relative_to(root).with_suffix("").as_posix() for p in todo}
    # the longest first (the last build's times, else the longest source)
    timings = _read_timings(root)
    todo.sort(key=lambda p: (-timings.get(name[str(p)], 0.0), -p.stat().st_size))
    t0 = time.perf_counter()
    say(f"executing {len(todo)} chapter(s), {jobs} at a time ...")
    done: dict[str, float] = {}
    ctx = multiprocessing.get_context("spawn")  # no database handle or thread is forked
    pool = ProcessPoolExecutor(
        max_workers=min(jobs, len(todo)), mp_context=ctx, initializer=_worker_start
    )
    try:
        futures = [pool.submit(_execute_chapter, str(p), ext, timeout) for p in todo]
        for fut in as_completed(futures):
            path, text, secs, err = fut.result()
            done[name[path]] = secs
            if text is None:
                say(f"{name[path]}: failed ({err}) after {secs:.1f} s; the build runs it again")
                continue
            stage = cache.add_nb_to_project(
                path, read_data={"type": "plugin", "name": "myst_nb_md"}
            )
            cache.cache_notebook_bundle(
                CacheBundleIn(
                    nbformat.reads(text, as_version=4),
                    stage.uri,
                    data={"execution_seconds": secs},
                ),
                check_validity=False,
                overwrite=True,
            )
            say(f"{name[path]}: executed in {secs:.1f} s")
    except BaseException:  # Ctrl-C, SIGTERM: end the running chapters, do not await them
        end_children()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()
    wall = time.perf_counter() - t0
    say(
        f"chapters executed in {wall:.1f} s ({sum(done.values()):.1f} s of execution, "
        f"{jobs} at a time)"
    )
    _write_timings(root, {**timings, **done})
    return done


def _timings_path(root: Path) -> Path:
    return root / "_build" / ".wormsym-chapter-seconds.json"


def _read_timings(root: Path) -> dict[str, float]:

    try:
        data = json.loads(_timings_path(root).read_text())
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict):
        return {}
    return {str(k): float(v) for k, v in data.items() if isinstance(v, int | float)}


def _write_timings(root: Path, timings: dict[str, float]) -> None:

    p = _timings_path(root)
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(json.dumps({k: round(v, 2) for k, v in sorted(timings.items())}, indent=1))


def build_html(
    root: Path = ROOT,
    builder: str = "html",
    progress: Callable[[str], None] | None = None,
    jobs: int = JOBS,
) -> Path:
    """Build the book; return the output folder (``_build/html`` or ``_build/latex``).

    ``progress`` receives one line per event: each chapter as it starts executing and
    how long it took (or that its cached outputs were used), and the total time; by
    default these go to stderr. With ``jobs > 1`` the chapters missing from the cache
    are executed first, ``jobs`` at a time (:func:`pre_execute`); ``jobs = 1`` leaves
    the execution to Jupyter Book (one after another). Sphinx then reads and writes the
    pages in one process: its parallel mode forks the multi-threaded build process, and
    a forked reader was seen to hang for good.
    """
    invalidate_stale_cache(root)
    compile_package(root)
    say = progress or _stderr
    t0 = time.perf_counter()
    if jobs > 1:
        pre_execute(root, jobs, say)
    cmd = [
        _tool("jupyter-book"),
        "build",
        str(root),
        "--config",
        str(root / "book/_config.yml"),
        "--toc",
        str(root / "book/_toc.yml"),
        "-W",
        "-n",
        "--keep-going",
        "--builder",
        builder,
    ]
    say(f"building the book ({builder}) from {root}")
    proc = subprocess.Popen(
        cmd, cwd=root, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1
    )
    log: list[str] = []
    assert proc.stdout is not None
    for line in proc.stdout:
        log.append(line)
        note = chapter_progress(line, root)
        if note:
            say(note)
    rc = proc.wait()
    if rc != 0:
        tail = "".join(log)[-6000:]
        raise BuildError(f"jupyter-book build failed (exit {rc}):\n{tail}")
    say(f"{builder} build finished in {time.perf_counter() - t0:.1f} s")
    out = root / "_build" / ("html" if builder == "html" else "latex")
    if builder == "pdflatex":
        say(format_page_report(write_page_report(out / "wormsym.pdf")))
    return out


#: the PDF's page report beside it (:func:`write_page_report`)
PAGE_REPORT = "wormsym.pages.json"


def pdf_page_report(pdf: Path) -> dict:
    """The PDF's page count and each chapter's pages, from its outline (bookmarks).

    The chapters are the outline's top-level entries (hyperref makes one for each chapter
    of the LaTeX build, and one for each index at the end), in their order; a chapter runs
    from the page its bookmark points to up to the next one's, the last one to the end.
    The pages before the first bookmark are the front matter (title page, contents).

    Parameters
    ----------
    pdf : Path
        The built PDF (``_build/latex/wormsym.pdf``).

    Returns
    -------
    dict
        ``{"pages": N, "front_matter": n, "chapters": [{"title", "first_page",
        "pages"}, ...]}``; pages are counted from 1, as a PDF viewer shows them.

    Raises
    ------
    BuildError
        If pypdf (the ``book`` extra) is missing or the file is no readable PDF.
    """
    try:
        import pypdf
    except ImportError as err:
        raise BuildError("pypdf is not installed: pip install -e '.[book]'") from err
    try:
        reader = pypdf.PdfReader(str(pdf))
        total = len(reader.pages)
        starts = [
            (" ".join(str(entry.title).split()), reader.get_destination_page_number(entry) + 1)
            for entry in reader.outline
            if not isinstance(entry, list)  # a list holds the children of the entry before it
        ]
    except (OSError, pypdf.errors.PyPdfError) as err:
        raise BuildError(f"{pdf}: not a readable PDF ({err})") from err
    ends = [page for _, page in starts[1:]] + [total + 1] if starts else []
    chapters = [
        {"title": title, "first_page": first, "pages": end - first}
        for (title, first), end in zip(starts, ends, strict=True)
    ]
    front = starts[0][1] - 1 if starts else total
    return {"pages": total, "front_matter": front, "chapters": chapters}


def format_page_report(report: dict) -> str:
    """One progress line for :func:`pdf_page_report`: ``pdf: N pages (chapter: pages, ...)``."""
    parts = [f"front matter: {report['front_matter']}"] if report["front_matter"] else []
    parts += [f"{c['title']}: {c['pages']}" for c in report["chapters"]]
    return f"pdf: {report['pages']} pages ({', '.join(parts)})"


def write_page_report(pdf: Path) -> dict:
    """:func:`pdf_page_report` of ``pdf``, also written beside it as :data:`PAGE_REPORT`."""
    report = pdf_page_report(pdf)
    (pdf.parent / PAGE_REPORT).write_text(json.dumps(report, indent=1) + "\n")
    return report


_NB_LOG = re.compile(
    r"(?P<path>\S+?\.(?:md|ipynb)): (?:(?P<start>Executing notebook)"
    r"|Executed notebook in (?P<secs>[\d.]+) seconds|(?P<cached>Using cached notebook))"
)


def chapter_progress(line: str, root: Path = ROOT) -> str | None:
    """A progress note for one line of the build log (myst-nb's execution messages)."""
    m = _NB_LOG.search(line)
    if not m:
        return None
    path = Path(m["path"])
    name = path.relative_to(root).with_suffix("").as_posix() if path.is_absolute() else m["path"]
    if m["start"]:
        return f"executing {name} ..."
    if m["cached"]:
        return f"{name}: cached, not re-executed"
    return f"{name}: executed in {float(m['secs']):.1f} s"


def _stderr(msg: str) -> None:
    print(f"wormsym book: {msg}", file=sys.stderr, flush=True)


#: the nbconvert template of the standalone report (offline MathJax, no require.js)
REPORT_TEMPLATE = Path(__file__).resolve().parent / "templates" / "report.html.j2"
# what the report's MathJax needs: the component, its fonts, the TeX packages it autoloads
MATHJAX_FILES = ("tex-chtml.js", "output/chtml", "input/tex/extensions")


def mathjax_source() -> Path:
    """The MathJax 3 distribution bundled by ``sphinx-mathjax-offline`` (a book dependency).

    Raises
    ------
    BuildError
        If the package is not installed.
    """
    spec = importlib.util.find_spec("sphinx-mathjax-offline")
    if spec is None or not spec.submodule_search_locations:
        raise BuildError("sphinx-mathjax-offline is not installed: pip install -e '.[book]'")
    src = Path(next(iter(spec.submodule_search_locations))) / "static" / "mathjax"
    if not (src / MATHJAX_FILES[0]).exists():
        raise BuildError(f"no {MATHJAX_FILES[0]} in {src}")
    return src


def copy_mathjax(dest: Path) -> Path:
    """Copy the parts of the bundled MathJax that the report uses into ``dest``.

    Parameters
    ----------
    dest : Path
        The folder to fill (replaced if it exists).

    Returns
    -------
    Path
        ``dest / "tex-chtml.js"``, the script the report loads.
    """
    src = mathjax_source()
    if dest.exists():
        shutil.rmtree(dest)
    for rel in MATHJAX_FILES:
        (dest / rel).parent.mkdir(parents=True, exist_ok=True)
        if (src / rel).is_dir():
            shutil.copytree(src / rel, dest / rel)
        else:
            shutil.copy2(src / rel, dest / rel)
    return dest / MATHJAX_FILES[0]


#: the chapter the standalone report executes
REPORT_CHAPTER = Path("derivations") / "07-simulations.md"
#: distributions whose version can change the report's outputs
REPORT_DISTRIBUTIONS = (
    "numpy",
    "scipy",
    "sympy",
    "matplotlib",
    "nbconvert",
    "nbformat",
    "jupytext",
    "ipykernel",
    "sphinx-mathjax-offline",
)


def report_inputs_hash(root: Path = ROOT) -> str:
    """SHA-256 of everything the standalone report reads.

    The chapter's source, every file of the package (sources and data, not caches), the
    report's template, the Python version and the versions of
    :data:`REPORT_DISTRIBUTIONS`. Nothing else enters the chapter: it imports the
    package and writes nothing it reads back.
    """
    h = hashlib.sha256()

    def put(label: str, data: bytes) -> None:
        h.update(f"{label}\0{len(data)}\0".encode())
        h.update(data)

    put(REPORT_CHAPTER.as_posix(), (root / REPORT_CHAPTER).read_bytes())
    put("template", REPORT_TEMPLATE.read_bytes())
    for p in sorted((root / "wormsym").rglob("*")):
        if p.is_file() and "__pycache__" not in p.parts and p.suffix not in (".pyc", ".pyo"):
            put(p.relative_to(root).as_posix(), p.read_bytes())
    put("python", sys.version.encode())
    for dist in REPORT_DISTRIBUTIONS:
        try:
            version = metadata.version(dist)
        except metadata.PackageNotFoundError:
            version = "-"
        put(dist, version.encode())
    return h.hexdigest()


def report_is_current(root: Path = ROOT) -> bool:
    """Whether ``_build/report`` holds the report of today's inputs (:func:`report_inputs_hash`)."""
    out = root / "_build" / "report"
    stamp = out / "simulations.inputs-sha256"
    if not (
        stamp.is_file()
        and (out / "simulations.html").is_file()
        and (out / "mathjax" / MATHJAX_FILES[0]).is_file()
    ):
        return False
    return stamp.read_text().strip() == report_inputs_hash(root)


def executed_chapter(chapter: Path, root: Path = ROOT):
    """``chapter`` with the outputs of its execution in the book's cache, or None.

    The notebook as myst-nb reads it (``_read_notebook``), merged with the cached
    outputs of the same code (``_build/.jupyter_cache``, as :func:`build_html` leaves it);
    None if the cache has no execution of that code.
    """
    from jupyter_cache import get_cache

    ext = _myst_extensions(_book_config(root))
    folder = root / "_build" / ".jupyter_cache"
    if not folder.is_dir():
        return None
    try:
        _, nb = get_cache(str(folder)).merge_match_into_notebook(
            _read_notebook(root / chapter, ext)
        )
    except KeyError:
        return None
    return nb


def build_report(root: Path = ROOT, force: bool = False, executed=None) -> Path:
    """The reproduction chapter, executed, as one standalone HTML file (nbconvert).

    The report works offline: it loads MathJax 3 from a copy in ``mathjax/`` beside it
    (from ``sphinx-mathjax-offline``) and no require.js (:data:`REPORT_TEMPLATE`); it
    names no remote script or stylesheet. It is made again only when its inputs
    changed (or ``force``): ``simulations.inputs-sha256`` beside it holds
    :func:`report_inputs_hash` of the inputs it was made from, written last.

    ``executed``: the chapter already executed (an ``nbformat`` notebook, e.g. from
    :func:`executed_chapter`), converted as it is; without it the chapter is converted
    (jupytext) and executed by nbconvert.
    """
    out = root / "_build" / "report"
    if not force and report_is_current(root):
        return out / "simulations.html"
    digest = report_inputs_hash(root)
    out.mkdir(parents=True, exist_ok=True)
    stamp = out / "simulations.inputs-sha256"
    stamp.unlink(missing_ok=True)  # a failed run below leaves no stale stamp
    copy_mathjax(out / "mathjax")
    nb = out / "simulations.ipynb"
    if executed is None:
        subprocess.run(
            [
                _tool("jupytext"),
                "--to",
                "ipynb",
                "--output",
                str(nb),
                str(root / REPORT_CHAPTER),
            ],
            check=True,
            capture_output=True,
        )
    else:
        import nbformat

        nb.write_text(nbformat.writes(executed), encoding="utf-8")
    res = subprocess.run(
        [
            _tool("jupyter-nbconvert"),
            "--to",
            "html",
            *(["--execute"] if executed is None else []),
            f"--template-file={REPORT_TEMPLATE}",
            "--HTMLExporter.mathjax_url=mathjax/tex-chtml.js",
            "--output",
            "simulations.html",
            str(nb),
        ],
        cwd=root,
        capture_output=True,
        text=True,
    )
    if res.returncode != 0:
        raise BuildError(f"nbconvert failed:\n{res.stderr[-4000:]}")
    stamp.write_text(digest + "\n")
    return out / "simulations.html"


def build(
    pdf: bool = False,
    report: bool = True,
    root: Path = ROOT,
    progress: Callable[[str], None] | None = None,
    jobs: int = JOBS,
) -> list[Path]:
    """Build HTML (and the report, and the PDF if asked); return the main outputs.

    ``jobs``: chapters executed at once (:func:`build_html`). A report that must be made
    again is made after the book, from the book's execution of its chapter
    (:func:`executed_chapter`), so the chapter is executed once; only if the cache does
    not have it is the report executed on its own.
    """
    say = progress or _stderr
    current = report and report_is_current(root)
    if current:
        say("report: its inputs are unchanged, not made again")
    out = [build_html(root, progress=say, jobs=jobs) / "index.html"]
    if report:
        if current:
            out.append(root / "_build" / "report" / "simulations.html")
        else:
            t_report = time.perf_counter()
            nb = executed_chapter(REPORT_CHAPTER, root)
            out.append(build_report(root, force=True, executed=nb))
            how = "from the book's execution of its chapter" if nb is not None else "executed"
            say(f"report: made {how} in {time.perf_counter() - t_report:.1f} s")
    if pdf:
        latex = build_html(root, builder="pdflatex", progress=say)
        out.append(latex / "wormsym.pdf")
    return out


def citation(root: Path = ROOT) -> dict:
    """``CITATION.cff`` parsed (YAML), with ``version`` from the installed package."""
    import yaml

    data = yaml.safe_load((root / "CITATION.cff").read_text())
    return {**data, "version": __version__}


def _names(authors: list[dict]) -> list[str]:
    return [
        a["name"] if "name" in a else f"{a['given-names']} {a['family-names']}" for a in authors
    ]


def cite_markdown(root: Path = ROOT) -> str:
    """The book's "How to cite" text, generated from ``CITATION.cff``."""
    c = citation(root)
    lines = [" ".join(c["message"].split()), ""]
    refs = c.get("references", [])
    for r in refs:
        who = " and ".join(_names(r["authors"]))
        lines += [f"* {who}, *{' '.join(r['title'].split())}*."]
    lines += [f"* {', '.join(_names(c['authors']))}, *{c['title']}*, version {c['version']}."]
    lines += ["", "BibTeX:", "", "```bibtex"]
    for r in refs:
        key = r["authors"][0].get("family-names", "ref").lower()
        lines += [
            f"@inproceedings{{{key},",
            f"  author = {{{' and '.join(_names(r['authors']))}}},",
            f"  title = {{{' '.join(r['title'].split())}}},",
            "}",
        ]
    lines += [
        "@software{wormsym,",
        f"  author = {{{{{', '.join(_names(c['authors']))}}}}},",
        f"  title = {{{c['title']}}},",
        f"  version = {{{c['version']}}},",
        f"  license = {{{c['license']}}},",
        "}",
        "```",
    ]
    return "\n".join(lines) + "\n"
