"""``wormsym.app._jupyter_book``: Jupyter Book's command line, run with Sphinx's jobs.

The real build (parallel read and write, ``-W``) is ``tests/test_book.py``'s fixture; here
the plumbing: the jobs reach ``build_sphinx``, the arguments reach the command line, and
the command line still looks ``build_sphinx`` up when it runs (else the jobs are lost).
"""

import inspect
import sys

import pytest

jb_sphinx = pytest.importorskip("jupyter_book.sphinx", reason="the book extra is not installed")
jb_cli = pytest.importorskip("jupyter_book.cli.main", reason="the book extra is not installed")


def test_the_jobs_reach_build_sphinx(monkeypatch):
    from wormsym.app import _jupyter_book

    seen = {}

    def fake_build_sphinx(*args, **kw):
        seen["kw"] = kw

    def fake_command_line():
        from jupyter_book.sphinx import build_sphinx  # as its build command does

        seen["argv"] = list(sys.argv)
        build_sphinx("src", "out", builder="html")

    monkeypatch.setattr(jb_sphinx, "build_sphinx", fake_build_sphinx)
    monkeypatch.setattr(jb_cli, "main", fake_command_line)
    monkeypatch.setattr(sys, "argv", list(sys.argv))
    _jupyter_book.main(["3", "build", ".", "-W"])
    assert seen["argv"] == ["jupyter-book", "build", ".", "-W"]
    assert seen["kw"] == {"builder": "html", "jobs": 3}


def test_the_build_command_looks_build_sphinx_up_when_it_runs():
    src = inspect.getsource(jb_cli.build.callback)  # a click command
    assert "from jupyter_book.sphinx import build_sphinx" in src
    assert "build_sphinx" not in vars(jb_cli)  # not bound at import: the patch is seen
