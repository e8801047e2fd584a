"""wormsym.app.extras: a missing extra is one line naming it, before any work."""

import importlib.metadata
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from wormsym.app import extras
from wormsym.model.params import ParameterError

ROOT = Path(__file__).parents[2]


def _pyproject_extra(extra):
    """The extra's distribution names as pyproject.toml writes them (read independently)."""
    import re
    import tomllib

    data = tomllib.loads((ROOT / "pyproject.toml").read_text())
    reqs = data["project"]["optional-dependencies"][extra]
    return sorted(re.match(r"[A-Za-z0-9._-]+", r).group(0) for r in reqs)


@pytest.mark.parametrize("extra", ["book", "cluster", "peers", "test"])
def test_requirements_are_pyprojects(extra):
    try:
        importlib.metadata.distribution("wormsym")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("wormsym is not installed (no metadata to read)")
    assert sorted(extras.requirements(extra)) == _pyproject_extra(extra)


def test_unknown_extra_has_no_requirements():
    assert extras.requirements("no-such-extra") == []
    extras.require("no-such-extra", "x")  # nothing to miss


def test_require_names_the_extra_and_the_missing_packages(monkeypatch):
    monkeypatch.setattr(extras, "requirements", lambda extra: ["numpy", "no-such-dist-xyz"])
    assert extras.missing("book") == ["no-such-dist-xyz"]
    with pytest.raises(ParameterError) as e:
        extras.require("book", "wormsym book")
    msg = str(e.value)
    assert "wormsym book needs the 'book' extra" in msg and "no-such-dist-xyz is not" in msg
    assert "pip install -e '.[book]'" in msg and "\n" not in msg


def test_a_missing_module_of_wormsym_is_a_bug_not_an_extra():
    own = ModuleNotFoundError("No module named 'wormsym.nothing'", name="wormsym.nothing")
    assert extras.missing_module(own, "book", "x") is own
    other = ModuleNotFoundError("No module named 'nbformat'", name="nbformat")
    err = extras.missing_module(other, "book", "wormsym book")
    assert isinstance(err, ParameterError) and "module nbformat" in str(err)


def test_book_without_its_extra_is_one_line_exit_2(tmp_path):
    """The reproducer: ``wormsym book`` where nbformat cannot be imported."""
    code = textwrap.dedent(
        """
        import importlib.metadata, sys
        real = importlib.metadata.distribution
        def gone(name):
            if name == "nbconvert":
                raise importlib.metadata.PackageNotFoundError(name)
            return real(name)
        importlib.metadata.distribution = gone
        from wormsym.app.cli import main
        sys.exit(main(["book"]))
        """
    )
    r = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=600
    )
    try:
        importlib.metadata.distribution("wormsym")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("wormsym is not installed (no metadata to read)")
    assert r.returncode == 2, r
    (line,) = r.stderr.splitlines()
    assert line.startswith("wormsym book: error: wormsym book needs the 'book' extra"), line
    assert "nbconvert" in line


def test_book_whose_import_fails_is_one_line_exit_2(tmp_path):
    """A package of the extra removed after install: the import inside the verb fails."""
    code = textwrap.dedent(
        """
        import sys
        sys.modules["nbformat"] = None  # import nbformat raises ModuleNotFoundError
        from wormsym.app import extras
        extras.require = lambda extra, what: None
        from wormsym.app.cli import main
        sys.exit(main(["book", "--no-report"]))
        """
    )
    r = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=600
    )
    assert r.returncode == 2, r
    (line,) = r.stderr.splitlines()[-1:]
    assert "needs the 'book' extra, and the module nbformat is not installed" in line, r.stderr
