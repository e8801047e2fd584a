"""Output folders of the verbs that write files, checked before any work, written safely.

One rule for all: the output is a folder. An empty name, an existing file, a path
through a file, a path the system cannot use (too long), or a missing parent folder
(unless ``parents=True``) is a :class:`~wormsym.model.params.ParameterError` naming the
path, so the CLI reports it as one line (exit 2) instead of a traceback, and nothing is
written into the current folder by accident (:func:`output_folder`).

Writing is all-or-nothing (:class:`OutputTransaction`, :func:`staged_outputs`): every
output is written to a temporary file in the target folder and renamed into place only
when all of them were written and every target was checked. A target that is a symbolic
link pointing outside the folder is refused (the link is never followed, and nothing is
written); a link pointing inside the folder is replaced by the file (what it points to
is untouched). A target that is a folder, another special file or a read-only file is
refused. A failed command leaves the old outputs as they were; files that are not
outputs are never touched.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

from wormsym.model.params import ParameterError, shorten

#: temporary files of an :class:`OutputTransaction` start with this (hidden, in the folder)
TEMP_PREFIX = ".wormsym-tmp-"
#: the longest file name, in bytes, that wormsym writes (POSIX ``NAME_MAX`` of Linux's
#: file systems); a temporary file's name is kept within it too
NAME_MAX = 255
#: the longest path, in bytes (Linux's ``PATH_MAX`` less the terminating NUL)
PATH_MAX = 4095


def check_name(name: str, what: str, shown: str) -> None:
    """Refuse a file name longer than :data:`NAME_MAX` bytes (one line naming the limit)."""
    size = len(os.fsencode(name))
    if size > NAME_MAX:
        raise ParameterError(f"{what} {shown}: the file name has {size} bytes; at most {NAME_MAX}")


def check_writable(folder: Path, what: str, shown: str, name: str = "") -> None:
    """Check, before any work, that the file ``name`` can be created in ``folder``.

    Tried, not inferred from permission bits (which say yes to root on a read-only file
    system or in ``/proc``): a temporary file is created in ``folder`` and removed again.

    Parameters
    ----------
    folder : pathlib.Path
        An existing folder.
    what, shown : str
        How messages name the option and the path.
    name : str, optional
        The file's name: at most :data:`NAME_MAX` bytes, and the whole path at most
        :data:`PATH_MAX`.

    Raises
    ------
    ParameterError
        A name or path too long, or a folder where no file can be created.
    """
    if name:
        check_name(name, what, shown)
        whole = len(os.fsencode(os.path.abspath(folder / name)))
        if whole > PATH_MAX:
            raise ParameterError(f"{what} {shown}: the path has {whole} bytes; at most {PATH_MAX}")
    try:
        fd, probe = tempfile.mkstemp(prefix=TEMP_PREFIX, suffix="-probe", dir=folder)
    except OSError as exc:
        raise ParameterError(
            f"{what} {shown}: cannot create a file in the folder {shorten(repr(str(folder)))} "
            f"({exc.strerror or exc})"
        ) from None
    os.close(fd)
    os.unlink(probe)


def output_folder(out: str | os.PathLike[str], parents: bool = False, what: str = "--out") -> Path:
    """Check ``out`` as an output folder and create it; return it as a :class:`pathlib.Path`.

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
        raise ParameterError(f"{what} must not contain a NUL character, got {shorten(repr(text))}")
    try:
        return _output_folder(text, parents, what)
    except OSError as exc:  # ENAMETOOLONG, ELOOP, EACCES from a stat on the way
        raise ParameterError(
            f"{what} {shorten(repr(text))}: {exc.strerror or exc} (the path cannot be used)"
        ) from None


def _output_folder(text: str, parents: bool, what: str) -> Path:
    shown = shorten(repr(text))
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise ParameterError(f"{what} {shown} exists and is not a folder")
    if not path.exists():
        for anc in path.parents:  # the nearest existing ancestor must be a folder
            if anc.exists():
                if not anc.is_dir():
                    raise ParameterError(
                        f"{what} {shown}: {shorten(repr(str(anc)))} is a file, not a folder"
                    )
                break
        if not parents and not path.parent.is_dir():
            raise ParameterError(
                f"{what} {shown}: the parent folder {shorten(repr(str(path.parent)))} does not "
                "exist (create it first)"
            )
    try:
        path.mkdir(parents=parents, exist_ok=True)
    except OSError as exc:
        raise ParameterError(
            f"{what} {shown}: cannot create the folder ({exc.strerror or exc})"
        ) from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise ParameterError(f"{what} {shown}: the folder is not writable")
    check_writable(path, what, shown)
    return path


def temp_tail(name: str) -> str:
    """The end of ``name`` that a temporary file's name keeps (its suffix included).

    Short enough that the temporary name (``TEMP_PREFIX``, 8 random characters, ``-``)
    stays within :data:`NAME_MAX` for every name :func:`check_writable` accepts.
    """
    keep = NAME_MAX - len(TEMP_PREFIX) - 8 - 1
    data = os.fsencode(name)
    return name if len(data) <= keep else os.fsdecode(data[-keep:]).lstrip("\ufffd")


class OutputTransaction:
    """The outputs of one command, staged in their folder and renamed in all at once.

    Parameters
    ----------
    folder : str or path-like
        An existing folder (see :func:`output_folder`).
    what : str
        How messages name the folder (the CLI option).

    Notes
    -----
    Use it as a context manager (or :func:`staged_outputs`): the outputs are committed
    when the block ends normally and discarded when it raises (also on Ctrl-C)::

        with OutputTransaction(folder, "--out") as tx:
            tx.write_text("results.json", text)
            fig.savefig(tx.path("figure.png"), format="png")
        tx.paths  # the final paths, in order

    Each output is a temporary file ``.wormsym-tmp-*`` in ``folder``; :meth:`commit`
    checks every target first (a symbolic link pointing outside the folder, a folder, a
    special file or a read-only file is refused with one line and nothing is renamed),
    then renames each temporary file onto its name; should a rename still fail, the
    ones done are undone from hard-link backups of the old files. Files of the folder
    that are not outputs are never touched.
    """

    def __init__(self, folder: str | os.PathLike[str], what: str = "--out") -> None:
        self.folder = Path(folder)
        self.what = what
        self._staged: dict[str, Path] = {}
        self.paths: list[Path] = []
        self._done = False

    # -- staging --------------------------------------------------------------------

    def path(self, name: str) -> Path:
        """A temporary file to write the output ``name`` to (it exists, empty).

        Write it by path (for writers such as ``savefig``); its suffix is the one of
        ``name``, so that writers that infer a format from it still can.
        """
        if self._done:
            raise RuntimeError("the transaction is already committed or aborted")
        if not name or name in (".", "..") or "/" in name or os.sep in name or "\0" in name:
            raise ValueError(f"an output name must be a plain file name, got {name!r}")
        if name in self._staged:
            raise ValueError(f"output {name!r} is staged twice")
        try:
            fd, tmp = tempfile.mkstemp(
                prefix=TEMP_PREFIX, suffix="-" + temp_tail(name), dir=self.folder
            )  # O_EXCL: never follows a planted link
        except OSError as exc:
            raise self._error(f"cannot create a temporary file ({exc.strerror or exc})") from None
        os.close(fd)
        self._staged[name] = Path(tmp)
        self.paths.append(self.folder / name)
        return Path(tmp)

    def write_bytes(self, name: str, data: bytes) -> Path:
        """Stage ``data`` as the output ``name``; return its final path."""
        tmp = self.path(name)
        try:
            with open(tmp, "wb") as fh:
                fh.write(data)
                fh.flush()
                os.fsync(fh.fileno())
        except OSError as exc:
            raise self._error(f"cannot write {name} ({exc.strerror or exc})") from None
        return self.folder / name

    def write_text(self, name: str, text: str, encoding: str = "utf-8") -> Path:
        """Stage ``text`` as the output ``name``; return its final path."""
        return self.write_bytes(name, text.encode(encoding))

    # -- commit and abort -------------------------------------------------------------

    def _error(self, message: str) -> ParameterError:
        return ParameterError(f"{self.what} {shorten(repr(str(self.folder)))}: {message}")

    def _check(self, name: str) -> None:
        """Refuse a target that must not be replaced (before anything is renamed)."""
        target = self.folder / name
        try:
            st = os.lstat(target)
        except FileNotFoundError:
            return
        if stat.S_ISLNK(st.st_mode):
            dest = os.path.realpath(target)
            inside = os.path.commonpath([dest, os.path.realpath(self.folder)])
            if inside != os.path.realpath(self.folder):
                raise self._error(
                    f"{name} is a symbolic link to {shorten(repr(dest), 60)}, outside the "
                    "folder: refused, nothing written (the link is not followed; remove it)"
                )
            return  # a link within the folder: replaced by the file
        if stat.S_ISDIR(st.st_mode):
            raise self._error(f"{name} is a folder where a file must go: nothing written")
        if not stat.S_ISREG(st.st_mode):
            raise self._error(f"{name} is a special file, not a regular file: nothing written")
        if not st.st_mode & 0o222 or not os.access(target, os.W_OK):  # (root ignores modes)
            raise self._error(f"{name} is read-only: nothing written (it is kept as it is)")

    def commit(self) -> list[Path]:
        """Check every target, then rename every staged file into place; return the paths.

        Raises
        ------
        ParameterError
            A target is refused (nothing renamed) or a rename failed (the ones done are
            undone); the temporary files are removed either way.
        """
        if self._done:
            return self.paths
        try:
            for name in self._staged:
                self._check(name)
            self._rename_all()
        finally:
            self.abort()  # removes what is left (nothing after success)
        return self.paths

    def _rename_all(self) -> None:
        mode = 0o666 & ~_umask()
        backups: dict[str, Path | None] = {}
        done: list[str] = []
        try:
            for name, tmp in self._staged.items():
                target = self.folder / name
                os.chmod(tmp, mode)
                backups[name] = self._backup(target)
                os.replace(tmp, target)
                done.append(name)
        except OSError as exc:
            for name in reversed(done):  # undo: the old outputs come back
                target, bak = self.folder / name, backups.get(name)
                with contextlib.suppress(OSError):
                    if bak is not None:
                        os.replace(bak, target)
                    else:
                        os.unlink(target)
            failed = next((n for n in self._staged if n not in done), "a file")
            raise self._error(
                f"cannot write {failed} ({exc.strerror or exc}): nothing written"
            ) from None
        finally:
            for bak in backups.values():
                if bak is not None:
                    with contextlib.suppress(OSError):
                        os.unlink(bak)
        self._staged.clear()

    def _backup(self, target: Path) -> Path | None:
        """A hard link to the old regular file at ``target`` (None if there is none)."""
        try:
            st = os.lstat(target)
        except FileNotFoundError:
            return None
        if not stat.S_ISREG(st.st_mode):
            return None
        for _ in range(100):
            bak = self.folder / f"{TEMP_PREFIX}old-{os.urandom(6).hex()}-{target.name}"
            try:
                os.link(target, bak, follow_symlinks=False)
                return bak
            except FileExistsError:
                continue
            except OSError:
                return None  # no hard links here: the rename is still atomic per file
        return None

    def abort(self) -> None:
        """Remove every staged temporary file; the folder is as it was."""
        for tmp in self._staged.values():
            with contextlib.suppress(OSError):
                os.unlink(tmp)
        self._staged.clear()
        self._done = True

    def __enter__(self) -> OutputTransaction:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.abort()


@contextlib.contextmanager
def staged_outputs(
    out: str | os.PathLike[str], parents: bool = False, what: str = "--out"
) -> Iterator[OutputTransaction]:
    """:func:`output_folder`, then an :class:`OutputTransaction` on it (a context manager).

    The one way a verb writes its files (``export``, ``reproduce``, the book's generated
    scripts; ``--plot``, ``--animate`` and ``sweep`` outputs to come)::

        with staged_outputs(ns.out) as tx:
            for name, text in files.items():
                tx.write_text(name, text)
        for path in tx.paths:
            print(path)
    """
    with OutputTransaction(output_folder(out, parents=parents, what=what), what) as tx:
        yield tx


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def register_status(label: str) -> str:
    """The status of a paper label in the register (``"not registered"`` if absent)."""
    from wormsym.paper.register import by_label

    e = by_label().get(label)
    return e.status if e else "not registered"


def write_export(
    lang: str, out: str | Path, what: str = "out", progress: Callable[[str], None] | None = None
) -> list[Path]:
    """Write the files of ``wormsym export --lang LANG`` into the folder ``out``.

    The texts are :func:`wormsym.export.languages.sources` (the LaTeX and JSON documents
    with each formula's :func:`register_status`); ``out`` is created. All or nothing
    (:class:`OutputTransaction`): the files are written next to their targets and
    renamed into place together; a target that is a symbolic link pointing outside
    ``out``, a folder or a read-only file is a
    :class:`~wormsym.model.params.ParameterError` (``what`` names ``out`` in it) and
    nothing is written. Returns the written paths.

    ``progress``, if given, hears ``"[k/n] what"`` before each step: the derivations
    (:data:`wormsym.app.report.STEPS`, cached for the catalogue), the catalogue, the
    printing, the writing.
    """
    from wormsym.app.report import STEPS, run_derivations
    from wormsym.export.catalog import catalog
    from wormsym.export.languages import sources

    n = len(STEPS) + 3

    def step(k: int, text: str) -> None:
        if progress:
            progress(f"[{k}/{n}] {text}")

    if progress:  # the steps one by one; without progress ``sources`` runs them (cached)
        run_derivations(progress, n)
        step(n - 2, "the catalogue of formulas")
        catalog()
    step(n - 1, f"printing the formulas as {lang}")
    files = sources(lang, status=register_status)
    step(n, f"writing {len(files)} file{'s' * (len(files) != 1)} into {out}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with OutputTransaction(out, what) as tx:
        for name, text in files.items():
            tx.write_text(name, text)
    return tx.paths
