"""The optional extras of ``pyproject.toml``: which are installed, and one line when one is not.

A verb that needs an extra (``book`` for ``wormsym book``, ``cluster`` for Dask sweeps
and Parquet tables, ``peers`` for MuJoCo and CasADi) calls :func:`require` before any
work: a missing package is one line naming the extra to install, exit 2, instead of an
``ImportError`` deep in the work. The extras' packages are read from the installed
package's metadata (the one list, ``[project.optional-dependencies]``), never repeated
here.
"""

from __future__ import annotations

import importlib.metadata
import re

from wormsym.model.params import ParameterError

#: the start of a requirement: its distribution name (PEP 508)
_NAME = re.compile(r"\s*([A-Za-z0-9][A-Za-z0-9._-]*)")
#: the marker of an extra's requirement, ``extra == 'book'``
_EXTRA = re.compile(r"""extra\s*==\s*['"]([^'"]+)['"]""")


def requirements(extra: str) -> list[str]:
    """The distribution names the extra ``extra`` installs (empty if unknown or no metadata).

    Parameters
    ----------
    extra : str
        An extra of ``pyproject.toml`` (``book``, ``cluster``, ``peers``, ``test``).
    """
    try:
        reqs = importlib.metadata.requires("wormsym") or []
    except importlib.metadata.PackageNotFoundError:  # run from a source tree, not installed
        return []
    out = []
    for req in reqs:
        spec, _, marker = req.partition(";")
        m = _EXTRA.search(marker)
        name = _NAME.match(spec)
        if m and m.group(1) == extra and name:
            out.append(name.group(1))
    return out


def missing(extra: str) -> list[str]:
    """The requirements of ``extra`` that are not installed, in the metadata's order."""
    out = []
    for name in requirements(extra):
        try:
            importlib.metadata.distribution(name)
        except importlib.metadata.PackageNotFoundError:
            out.append(name)
    return out


def install_hint(extra: str) -> str:
    """How to install ``extra`` into the environment this Python runs in."""
    return f"pip install 'wormsym[{extra}]' (from a checkout: pip install -e '.[{extra}]')"


def require(extra: str, what: str) -> None:
    """Refuse, before any work, to run ``what`` without the extra ``extra``.

    Raises
    ------
    ParameterError
        One line: what needs the extra, the packages missing and how to install them.
    """
    gone = missing(extra)
    if gone:
        raise ParameterError(
            f"{what} needs the '{extra}' extra, and {', '.join(gone)} "
            f"{'is' if len(gone) == 1 else 'are'} not installed: {install_hint(extra)}"
        )


def missing_module(exc: ModuleNotFoundError, extra: str, what: str) -> Exception:
    """The one-line error for a module of ``extra`` that failed to import inside ``what``.

    A module of wormsym itself that is missing is a bug, not a missing extra: ``exc`` is
    returned as it is (and the command line reports an internal error).
    """
    if (exc.name or "").partition(".")[0] == "wormsym":
        return exc
    return ParameterError(
        f"{what} needs the '{extra}' extra, and the module {exc.name or '?'} is not installed: "
        f"{install_hint(extra)}"
    )
