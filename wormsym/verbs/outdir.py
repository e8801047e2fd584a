"""Output folders, and the one writer every file of wormsym goes through.

It sits in the verbs layer, below the app, so that a verb run from Python (a sweep's
table, :mod:`wormsym.verbs.sweep`) writes by the same rules as the command line.

Folders (:func:`output_folder`): an empty name, an existing file, a path through a file, a
path the system cannot use (too long), or a missing parent folder (unless
``parents=True``) is a :class:`~wormsym.model.params.ParameterError` naming the path, so
the CLI reports it as one line (exit 2) instead of a traceback, and nothing is written
into the current folder by accident.

Files (:class:`OutputTransaction`, :func:`staged_outputs`, :func:`write_file`): every
file the package writes -- an export folder, ``reproduce``'s figures, a motion file of
``--plot``, ``--animate`` or ``--trajectory``, ``export-model``'s XML, a sweep's table and
its sidecar, the stored searches, the book's static scripts -- goes through one
transaction with one set of rules:

1. **Staged.** Each output is written to a temporary file ``.wormsym-tmp-*`` in its
   target's own folder (created exclusively, so never through a planted link; its name
   within :data:`NAME_MAX`, see :func:`temp_tail`). Nothing is in place yet: a writer
   that fails, or any error before the commit (Ctrl-C too), removes them all and leaves
   every target as it was.
2. **Checked.** Before anything is renamed, every target is checked
   (:func:`check_target`, also run by the verbs before any work): it may be missing or a
   regular file the user may write. A **symbolic link is refused, whatever it points
   to** -- never followed, never replaced -- and so are a folder, a special file (FIFO,
   device, socket) and a read-only file: one line naming the target, nothing written.
3. **Renamed, all or nothing.** Then each temporary file is flushed to disk and renamed
   onto its target (``os.replace``: a reader never sees half a file, an old file is
   replaced by a new one, never rewritten in place). Should a rename fail, the ones
   already done are undone: the old files come back from hard-link backups, new ones
   are removed, and the error is one line.
4. **Mode.** A written file gets the mode a new file gets, ``0o666 & ~umask`` (not the
   temporary file's ``0o600``; an old file's mode is not carried over).
5. **Nothing else.** Files that are not outputs are never touched.

``tests/verbs/test_outdir.py`` holds every kind of output to these rules and checks that no
module of wormsym writes a file any other way (its allow-list names the exceptions).
"""

from __future__ import annotations

import contextlib
import os
import secrets
import stat
from collections.abc import Callable, Iterator
from dataclasses import dataclass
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
    probe = folder / f"{TEMP_PREFIX}{secrets.token_hex(4)}-probe"
    try:  # named first: the probe is removed whatever interrupts it once it exists
        fd = os.open(probe, os.O_RDWR | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0))
    except OSError as exc:
        raise ParameterError(
            f"{what} {shown}: cannot create a file in the folder {shorten(repr(str(folder)))} "
            f"({exc.strerror or exc})"
        ) from None
    try:
        os.close(fd)
    finally:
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


def temp_tail(name: str, extra: int = 0) -> str:
    """The end of ``name`` that a temporary file's name keeps (its suffix included).

    Short enough that the temporary name (``TEMP_PREFIX``, 8 random characters, ``-``, and
    ``extra`` more characters) stays within :data:`NAME_MAX` for every name
    :func:`check_writable` accepts. The cut falls on a character boundary: a name in UTF-8
    is never cut inside a character (which would leave a lone surrogate in the path).
    """
    keep = NAME_MAX - len(TEMP_PREFIX) - 8 - 1 - extra
    data = os.fsencode(name)
    if len(data) <= keep:
        return name
    tail = os.fsdecode(data[-keep:])
    while tail and "\udc80" <= tail[0] <= "\udcbf":  # continuation bytes of a cut character
        tail = tail[1:]
    return tail


#: what an output is made of: a text (written as UTF-8), bytes, or a writer called with the
#: temporary file's path (for writers that take a path, such as ``savefig`` or pyarrow)
Content = str | bytes | Callable[[str], object]


def _refusal(target: Path) -> str | None:
    """Why ``target`` must not be replaced (the rules of the module), or None if it may be."""
    name = target.name
    try:
        st = os.lstat(target)
    except FileNotFoundError:
        return None
    except OSError as exc:  # ELOOP, ENAMETOOLONG, ENOTDIR (a path through a file)
        return f"{name}: {exc.strerror or exc} (the path cannot be used)"
    if stat.S_ISLNK(st.st_mode):
        return (
            f"{name} is a symbolic link to {shorten(repr(os.readlink(target)), 60)}: refused, "
            "nothing written (a link is never written through nor replaced; remove it)"
        )
    if stat.S_ISDIR(st.st_mode):
        return f"{name} is a folder, not a regular file: nothing written"
    if not stat.S_ISREG(st.st_mode):
        return f"{name} is a special file, not a regular file: nothing written"
    if not st.st_mode & 0o222 or not os.access(target, os.W_OK):  # (root ignores modes)
        return f"{name} is read-only: nothing written (it is kept as it is)"
    return None


def check_target(target: str | os.PathLike[str], what: str) -> None:
    """Refuse, before any work, a target the writer would refuse at its commit.

    Parameters
    ----------
    target : str or path-like
        The file to be written.
    what : str
        How the message names it (the CLI option).

    Raises
    ------
    ParameterError
        ``target`` is a symbolic link (whatever it points to), a folder, a special file or
        a read-only file (one line naming it; the rules of :mod:`wormsym.verbs.outdir`).
    """
    why = _refusal(Path(target))
    if why is not None:
        raise ParameterError(f"{what} {shorten(repr(os.fspath(target)))}: {why}")


@dataclass
class _Staged:
    target: Path
    tmp: Path
    what: str


class OutputTransaction:
    """The outputs of one command, staged beside their targets and renamed in all at once.

    Parameters
    ----------
    folder : str or path-like, optional
        An existing folder (see :func:`output_folder`): the outputs are then plain file
        names in it, and messages name the folder. Without it, each output is named by
        its path (in any folder) and messages name that path.
    what : str
        How messages name the folder or the files (the CLI option).

    Notes
    -----
    Use it as a context manager (or :func:`staged_outputs`, :func:`write_file`): the
    outputs are committed when the block ends normally and discarded when it raises
    (also on Ctrl-C)::

        with OutputTransaction(folder, "--out") as tx:
            tx.write_text("results.json", text)
            fig.savefig(tx.path("figure.png"), format="png")
        tx.paths  # the final paths, in order

        with OutputTransaction() as tx:  # files by path, in different folders
            tx.write(ns.trajectory, write_csv, "--trajectory")
            tx.write(ns.plot, lambda tmp: fig.savefig(tmp), "--plot")

    The rules (staging, the checks of :meth:`commit`, the rollback, the mode) are those of
    :mod:`wormsym.verbs.outdir`.
    """

    def __init__(self, folder: str | os.PathLike[str] | None = None, what: str = "--out") -> None:
        self.folder = None if folder is None else Path(folder)
        self.what = what
        self._staged: dict[str, _Staged] = {}
        self.paths: list[Path] = []
        self._done = False

    # -- staging --------------------------------------------------------------------

    def _target(self, name: str | os.PathLike[str]) -> Path:
        text = os.fspath(name)
        if self.folder is not None:
            if not text or text in (".", "..") or "/" in text or os.sep in text or "\0" in text:
                raise ValueError(f"an output name must be a plain file name, got {text!r}")
            return self.folder / text
        if not text or "\0" in text or Path(text).name in ("", ".", ".."):
            raise ValueError(f"an output must name a file, got {text!r}")
        return Path(text)

    def path(self, name: str | os.PathLike[str], what: str | None = None) -> Path:
        """A temporary file to write the output ``name`` to (it exists, empty).

        ``name`` is a file name in ``folder`` or, without a folder, a file's path;
        ``what`` names it in messages (default ``what``). Write the temporary file by
        path (for writers such as ``savefig``); its suffix is the one of ``name``, so that
        writers that infer a format from it still can.
        """
        if self._done:
            raise RuntimeError("the transaction is already committed or aborted")
        target = self._target(name)
        what = what or self.what
        key = os.path.abspath(target)
        if key in self._staged:
            raise ValueError(f"output {os.fspath(name)!r} is staged twice")
        # the name is registered before the file is created, so that a signal's exception at
        # any moment after the creation (another thread's signal runs its Python handler in
        # the main thread at any bytecode) leaves no file that abort() does not know of
        flags = os.O_RDWR | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0)
        for _ in range(100):
            tmp = target.parent / f"{TEMP_PREFIX}{secrets.token_hex(4)}-{temp_tail(target.name)}"
            self._staged[key] = _Staged(target, tmp, what)
            try:
                fd = os.open(tmp, flags, 0o600)  # O_EXCL: never follows a planted link
            except FileExistsError:
                del self._staged[key]
                continue
            except OSError as exc:
                del self._staged[key]
                raise self._error(
                    target, what, f"cannot create a temporary file ({exc.strerror or exc})"
                ) from None
            break
        else:
            del self._staged[key]
            raise self._error(target, what, "cannot create a temporary file (100 names taken)")
        os.close(fd)
        self.paths.append(target)
        return tmp

    def write(
        self, name: str | os.PathLike[str], content: Content, what: str | None = None
    ) -> Path:
        """Stage ``content`` as the output ``name`` (see :meth:`path`); return its final path.

        ``content`` is a text (UTF-8), bytes, or a writer ``content(tmp)`` that writes the
        temporary file ``tmp`` by path. An ``OSError`` of the writing is a
        :class:`~wormsym.model.params.ParameterError` naming the output.
        """
        tmp = self.path(name, what)
        target = self.paths[-1]
        try:
            if callable(content):
                content(str(tmp))
            else:
                tmp.write_bytes(content.encode("utf-8") if isinstance(content, str) else content)
        except OSError as exc:
            raise self._error(
                target, what, f"cannot write {target.name} ({exc.strerror or exc}): nothing written"
            ) from None
        return target

    def write_bytes(self, name: str, data: bytes) -> Path:
        """Stage ``data`` as the output ``name``; return its final path."""
        return self.write(name, data)

    def write_text(self, name: str, text: str, encoding: str = "utf-8") -> Path:
        """Stage ``text`` as the output ``name``; return its final path."""
        return self.write(name, text.encode(encoding))

    # -- commit and abort -------------------------------------------------------------

    def _error(self, target: Path, what: str | None, message: str) -> ParameterError:
        shown = self.folder if self.folder is not None else target
        return ParameterError(f"{what or self.what} {shorten(repr(str(shown)))}: {message}")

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
            for s in self._staged.values():
                why = _refusal(s.target)
                if why is not None:
                    raise self._error(s.target, s.what, why)
            self._rename_all()
        finally:
            self.abort()  # removes what is left (nothing after success)
        return self.paths

    def _rename_all(self) -> None:
        mode = 0o666 & ~_umask()
        backups: list[Path] = []
        done: list[tuple[_Staged, Path | None, bool]] = []
        try:
            for s in self._staged.values():
                fd = os.open(s.tmp, os.O_RDONLY)
                try:
                    os.fsync(fd)  # on disk before it replaces the old file
                finally:
                    os.close(fd)
                os.chmod(s.tmp, mode)
                existed = os.path.lexists(s.target)
                bak = _backup(s.target)
                if bak is not None:
                    backups.append(bak)
                os.replace(s.tmp, s.target)
                done.append((s, bak, existed))
        except BaseException as exc:  # an OSError, or Ctrl-C/SIGTERM mid-commit: undo
            kept = []
            for s, bak, existed in reversed(done):  # the old outputs come back
                with contextlib.suppress(OSError):
                    if bak is not None:
                        os.replace(bak, s.target)
                    elif not existed:
                        os.unlink(s.target)
                    else:  # no backup could be made (no hard links): never delete it
                        kept.append(s.target.name)
            if not isinstance(exc, OSError):
                raise
            failed = list(self._staged.values())[len(done)]
            what = (
                "nothing written"
                if not kept
                else f"{', '.join(sorted(kept))} already replaced (no backup could be made)"
            )
            raise self._error(
                failed.target,
                failed.what,
                f"cannot write {failed.target.name} ({exc.strerror or exc}): {what}",
            ) from None
        finally:
            for bak in backups:
                with contextlib.suppress(OSError):
                    os.unlink(bak)
        self._staged.clear()

    def abort(self) -> None:
        """Remove every staged temporary file; every target is as it was."""
        for s in self._staged.values():
            with contextlib.suppress(OSError):
                os.unlink(s.tmp)
        self._staged.clear()
        self._done = True

    def __enter__(self) -> OutputTransaction:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.abort()


def _backup(target: Path) -> Path | None:
    """A hard link, beside it, to the old regular file at ``target`` (None if there is none)."""
    try:
        st = os.lstat(target)
    except FileNotFoundError:
        return None
    if not stat.S_ISREG(st.st_mode):
        return None
    for _ in range(100):
        tail = temp_tail(target.name, extra=len("old-") + 12 - 8)
        bak = target.parent / f"{TEMP_PREFIX}old-{os.urandom(6).hex()}-{tail}"
        try:
            os.link(target, bak, follow_symlinks=False)
            return bak
        except FileExistsError:
            continue
        except OSError:
            return None  # no hard links here: the rename is still atomic per file
    return None


def write_file(path: str | os.PathLike[str], content: Content, what: str) -> Path:
    """Write one file through the one writer: an :class:`OutputTransaction` of one output.

    Parameters
    ----------
    path : str or path-like
        The file (its folder must exist).
    content : str, bytes or callable
        What :meth:`OutputTransaction.write` takes.
    what : str
        How messages name the file (the CLI option, or what the file is).

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ParameterError
        The target is refused or cannot be written (one line; nothing written).
    """
    with OutputTransaction(what=what) as tx:
        tx.write(path, content)
    return tx.paths[0]


@contextlib.contextmanager
def staged_outputs(
    out: str | os.PathLike[str], parents: bool = False, what: str = "--out"
) -> Iterator[OutputTransaction]:
    """:func:`output_folder`, then an :class:`OutputTransaction` on it (a context manager).

    The way a verb writes the files of one output folder (``export``, ``reproduce``)::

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
