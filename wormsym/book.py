"""Build the Jupyter Book (HTML, optionally PDF) and the standalone reproduction report.

The book's sources are ``book/`` (configuration, front matter, API reference) and
``derivations/`` (one executed MyST notebook per chapter); it is built from the
repository root with Jupyter Book 1, ``-W -n --keep-going``, so that any cell error or
warning fails the build. Execution is cached (jupyter-cache): a rebuild with nothing
changed re-executes nothing.
"""

from __future__ import annotations

import hashlib
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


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


def build_html(root: Path = ROOT, builder: str = "html") -> Path:
    """Build the book; return the output folder (``_build/html`` or ``_build/latex``)."""
    invalidate_stale_cache(root)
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
    res = subprocess.run(cmd, cwd=root, capture_output=True, text=True)
    if res.returncode != 0:
        log = (res.stdout + res.stderr)[-6000:]
        raise BuildError(f"jupyter-book build failed (exit {res.returncode}):\n{log}")
    return root / "_build" / ("html" if builder == "html" else "latex")


def build_report(root: Path = ROOT) -> Path:
    """The reproduction chapter, executed, as one standalone HTML file (nbconvert)."""
    out = root / "_build" / "report"
    out.mkdir(parents=True, exist_ok=True)
    nb = out / "simulations.ipynb"
    subprocess.run(
        [
            _tool("jupytext"),
            "--to",
            "ipynb",
            "--output",
            str(nb),
            str(root / "derivations" / "07-simulations.md"),
        ],
        check=True,
        capture_output=True,
    )
    res = subprocess.run(
        [
            _tool("jupyter-nbconvert"),
            "--to",
            "html",
            "--execute",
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
    return out / "simulations.html"


def build(pdf: bool = False, report: bool = True, root: Path = ROOT) -> list[Path]:
    """Build HTML (and the report, and the PDF if asked); return the main outputs."""
    out = [build_html(root) / "index.html"]
    if report:
        out.append(build_report(root))
    if pdf:
        latex = build_html(root, builder="pdflatex")
        out.append(latex / "wormsym.pdf")
    return out
