"""``jupyter-book`` with Sphinx's parallel jobs: ``python -m wormsym.app._jupyter_book N ...``.

Jupyter Book 1's command line has no ``--jobs``, but the function it builds with,
``jupyter_book.sphinx.build_sphinx``, takes ``jobs`` (Sphinx's ``-j``). This runs the
command line (the arguments after ``N``) with that function given ``jobs=N``. Sphinx reads
and writes in parallel only if every extension says it may
(``book/_ext/wormsym_sphinx.py`` declares the two that say nothing); otherwise it warns
and works serially, and the book's ``-W`` turns the warning into a failure.
"""

from __future__ import annotations

import functools
import sys


def main(argv: list[str] | None = None) -> None:
    """Run ``jupyter-book ARGS`` with ``jobs = N`` (``argv``: ``[N, *ARGS]``)."""
    argv = sys.argv[1:] if argv is None else argv
    jobs, rest = int(argv[0]), list(argv[1:])
    import jupyter_book.sphinx as jb_sphinx
    from jupyter_book.cli.main import main as jupyter_book

    # the build command imports the function when it runs, so it gets this one
    jb_sphinx.build_sphinx = functools.partial(jb_sphinx.build_sphinx, jobs=jobs)
    sys.argv = ["jupyter-book", *rest]
    jupyter_book()


if __name__ == "__main__":
    main()
