"""Output folders of ``wormsym export`` and ``wormsym reproduce``, checked before any work.

One rule for both: the output is a folder. An empty name, an existing file, a path
through a file, or a missing parent folder (unless ``parents=True``) is a
:class:`~wormsym.model.params.ParameterError` naming the path, so the CLI reports it as one
line (exit 2) instead of a traceback, and nothing is written into the current folder
by accident.
"""

from __future__ import annotations

import os
from pathlib import Path

from wormsym.model.params import ParameterError


def output_folder(out: str | os.PathLike[str], parents: bool = False, what: str = "--out") -> Path:
    """Check ``out`` as an output folder and create it; return it as a :class:`Path`.

    Parameters
    ----------
    out : str or path-like
        The folder. It may exist (files in it are overwritten) or be new.
    parents : bool, default False
        Also create missing parent folders (``mkdir -p``); by default the parent
        must exist, so that a mistyped path is reported instead of created.
    what : str
        How the messages name the path (the CLI option).

    Raises
    ------
    ParameterError
        If ``out`` is empty, is (or passes through) a file, its parent is missing
        (``parents=False``), or the folder cannot be created.
    """
    if isinstance(out, bool) or not isinstance(out, str | os.PathLike):
        raise ParameterError(f"{what} must be a folder path, got {type(out).__name__} {out!r}")
    text = os.fspath(out)
    if not isinstance(text, str) or not text.strip():
        raise ParameterError(f"{what} must name a folder, got an empty path {text!r}")
    if "\0" in text:
        raise ParameterError(f"{what} must not contain a NUL character, got {text!r}")
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise ParameterError(f"{what} {text!r} exists and is not a folder")
    if not path.exists():
        for anc in path.parents:  # the nearest existing ancestor must be a folder
            if anc.exists():
                if not anc.is_dir():
                    raise ParameterError(f"{what} {text!r}: {str(anc)!r} is a file, not a folder")
                break
        if not parents and not path.parent.is_dir():
            raise ParameterError(
                f"{what} {text!r}: the parent folder {str(path.parent)!r} does not exist "
                "(create it first)"
            )
    try:
        path.mkdir(parents=parents, exist_ok=True)
    except OSError as exc:
        raise ParameterError(
            f"{what} {text!r}: cannot create the folder ({exc.strerror or exc})"
        ) from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise ParameterError(f"{what} {text!r}: the folder is not writable")
    return path
