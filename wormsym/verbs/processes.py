"""The processes below this one: find them, end them (a command's clean-up on an interrupt).

A sweep's process pool and Dask workers, the book's kernels and Sphinx are children or
grandchildren of the command; when it is interrupted (Ctrl-C, SIGTERM) none of them may
outlive it. :func:`end_children` ends the whole tree, read from ``/proc``. The command
line calls it on an interrupt (:mod:`wormsym.app.cli`), and so do the sweep's backends
(:mod:`wormsym.verbs.sweep_backends`) and the book build.
"""

from __future__ import annotations

import _signal
import os
import time


def descendants(pid: int | None = None) -> list[int]:
    """The process ids below ``pid`` (default: this process), children before grandchildren.

    Read from ``/proc`` (each process's parent in ``/proc/PID/stat``); empty where there is
    no ``/proc``.
    """
    root = os.getpid() if pid is None else pid
    parent: dict[int, int] = {}
    try:
        names = os.listdir("/proc")
    except OSError:
        return []
    for name in names:
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat", "rb") as fh:
                stat = fh.read()
        except OSError:  # gone meanwhile
            continue
        fields = stat[stat.rfind(b")") + 2 :].split()  # after "(comm)": state, ppid, ...
        if len(fields) > 1:
            parent[int(name)] = int(fields[1])
    out, frontier = [], [root]
    while frontier:
        kids = [p for p, pp in parent.items() if pp in frontier]
        out += kids
        frontier = kids
    return out


def end_children(grace: float = 0.5) -> list[int]:
    """End every process below this one: SIGTERM, then SIGKILL after ``grace`` seconds.

    Called when a command is interrupted, so that no worker (a sweep's or the book's
    process pool, a Jupyter kernel, Sphinx) outlives it: the whole tree is collected
    first (a kernel's parent is a pool worker, which dies first), then signalled.
    multiprocessing's resource tracker is left alone: it ends by itself when this process
    exits, and it removes the semaphores of the workers ended here. Returns the process
    ids that were signalled.
    """
    tree = [p for p in descendants() if not _tracker(p)]
    for pid in tree:
        try:
            os.kill(pid, _signal.SIGTERM)
        except OSError:
            pass
    deadline = time.monotonic() + grace
    alive = list(tree)
    while alive and time.monotonic() < deadline:
        _reap(tree)
        alive = [p for p in alive if _running(p)]
        if alive:
            time.sleep(0.02)
    for pid in alive:
        try:
            os.kill(pid, _signal.SIGKILL)
        except OSError:
            pass
    _reap(tree)
    return tree


def _tracker(pid: int) -> bool:
    """Whether ``pid`` is a multiprocessing resource tracker (by its command line)."""
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as fh:
            return b"multiprocessing.resource_tracker" in fh.read()
    except OSError:
        return False


def _running(pid: int) -> bool:
    """Whether ``pid`` exists and is not a zombie."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            stat = fh.read()
    except OSError:
        return False
    return stat[stat.rfind(b")") + 2 : stat.rfind(b")") + 3] != b"Z"


def _reap(pids: list[int]) -> None:
    """Collect those of ``pids`` that are this process's exited children, without blocking.

    Only these: a ``waitpid(-1)`` would take the exit status of a child someone else
    waits for.
    """
    for pid in pids:
        try:
            os.waitpid(pid, os.WNOHANG)
        except ChildProcessError:  # not ours, or already collected
            pass
