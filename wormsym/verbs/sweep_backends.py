"""Where a sweep's points run: in this process, on local processes, on a Dask cluster.

Each backend takes the tasks ``(index, verb, inputs)`` as they are needed and yields
``(index, result)`` as points complete (:func:`run_serial`, :func:`run_processes`,
:func:`run_dask`). A process that dies takes no point with it: with local processes, the
points lost with a broken pool are run again one at a time; on Dask, a task is retried
twice. Ctrl-C and SIGTERM are the parent's alone: the workers ignore SIGINT and end with
their parent, and an interrupt kills them at once, unawaited
(:func:`wormsym.verbs.processes.end_children` for a cluster interrupted while it starts).
"""

from __future__ import annotations

import atexit
import concurrent.futures as cf
import contextlib
import ctypes
import ipaddress
import itertools
import logging
import multiprocessing.forkserver
import os
import re
import signal
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures.process import BrokenProcessPool
from multiprocessing import resource_tracker

from wormsym.model.params import ParameterError
from wormsym.verbs.processes import end_children
from wormsym.verbs.sweep_plan import ERROR, STATUS, Verb

#: at most this many points in one task of a pool (fast verbs; an ``optimize`` point takes
#: seconds, so one a task: Ctrl-C and a dead worker then cost one point)
CHUNK = {"evaluate": 16, "simulate": 16, "optimize": 1}
#: seconds a connection to ``--scheduler`` may take before the sweep gives up (exit 2)
CONNECT_TIMEOUT = 10.0
#: the schemes of a Dask scheduler's address (``HOST:PORT`` alone is ``tcp://``)
SCHEMES = ("tcp", "tls", "ws", "wss")
#: at most this many tasks in flight a worker (the rest are generated as they are needed)
IN_FLIGHT = 4
Task = tuple[int, Verb, tuple[tuple[str, str], ...]]
PointFn = Callable[[Verb, Sequence[tuple[str, str]]], dict]


def _died(what: str) -> dict[str, object]:
    return {STATUS: ERROR, ERROR: what}


def run_serial(tasks: Iterable[Task], fn: PointFn) -> Iterator[tuple[int, dict]]:
    """Each point in this process, in order."""
    for i, verb, argv in tasks:
        yield i, fn(verb, argv)


def _chunk(count: int, verb: str, workers: int) -> int:
    """Points a task: at least 8 tasks a worker, at most :data:`CHUNK` of the verb."""
    if count <= 0:
        return 1
    return max(1, min(CHUNK.get(verb, 1), count // (8 * workers)))


def run_chunk(fn: PointFn, verb: Verb, points: Sequence[Sequence[tuple[str, str]]]) -> list:
    """Several points in one task (fewer round trips to the pool for fast points)."""
    return [fn(verb, inputs) for inputs in points]


def _watch_parent(ppid: int) -> None:
    while True:
        time.sleep(0.25)
        if os.getppid() != ppid:
            os._exit(1)


def worker_init() -> None:
    """Set up a worker process: the parent alone handles Ctrl-C, and its death ends it.

    SIGINT is ignored (a terminal's Ctrl-C reaches the whole process group: the parent
    stops the workers), SIGTERM is the default again (not the parent's handler, inherited
    by fork), and the worker exits when its parent dies: ``PR_SET_PDEATHSIG`` on Linux,
    and on every system a thread that sees the parent change.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    ppid = os.getppid()
    if sys.platform.startswith("linux"):
        with contextlib.suppress(Exception):
            ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL))  # PR_SET_PDEATHSIG
    if os.getppid() != ppid:  # pragma: no cover (the parent died meanwhile)
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(ppid,), daemon=True).start()


def _kill_pool(ex) -> None:
    """Stop a process pool now: its processes killed, not awaited, and reaped."""
    procs = list((getattr(ex, "_processes", None) or {}).values())
    for p in procs:
        with contextlib.suppress(Exception):
            p.kill()
    with contextlib.suppress(Exception):
        ex.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(Exception):
            p.join(5)


def _pool(n: int):

    return cf.ProcessPoolExecutor(max_workers=n, initializer=worker_init)


def _pool_pass(
    it: Iterator[Task], fn: PointFn, n: int, chunk: int, lost: list[Task]
) -> Iterator[tuple[int, dict]]:
    """Run tasks from ``it`` on a pool of ``n`` until ``it`` is empty or the pool breaks.

    The tasks a broken pool held are appended to ``lost``. Returns whether it broke.
    """
    ex = _pool(n)
    clean = False
    try:
        pending: dict = {}
        broken = False

        def fill() -> bool:
            while len(pending) < IN_FLIGHT * n:
                part = list(itertools.islice(it, chunk))
                if not part:
                    return True
                try:
                    f = ex.submit(run_chunk, fn, part[0][1], [t[2] for t in part])
                except BrokenProcessPool:
                    lost.extend(part)
                    return False
                pending[f] = part
            return True

        broken = not fill()
        while pending and not broken:
            done, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            for f in done:
                part = pending.pop(f)
                try:
                    rs = f.result()
                except BrokenProcessPool:
                    lost.extend(part)
                    broken = True
                    continue
                for t, r in zip(part, rs, strict=True):
                    yield t[0], r
            if not broken:
                broken = not fill()
        for part in pending.values():
            lost.extend(part)
        clean = not broken
        return broken
    finally:
        if clean:
            ex.shutdown(wait=True)
        else:  # broken, Ctrl-C, SIGTERM, or the caller stopped: nothing is awaited
            _kill_pool(ex)


def run_processes(
    tasks: Iterable[Task], fn: PointFn, n: int, chunk: int | None = None, count: int = 0
) -> Iterator[tuple[int, dict]]:
    """The points on ``n`` local processes, ``chunk`` points a task.

    At most :data:`IN_FLIGHT` tasks a process are submitted at a time (the tasks are
    taken from ``tasks`` as they are needed). The points lost with a broken pool run
    again, one at a time in a fresh process (a point that kills its process also then
    gets an error row), and the rest on a fresh pool. The default ``chunk`` gives each
    process at least 8 tasks (of ``count``), of at most :data:`CHUNK` points. On Ctrl-C,
    SIGTERM (:class:`KeyboardInterrupt`) or when the caller stops, the processes are
    killed at once: their running points are not awaited.
    """
    it = iter(tasks)
    first = next(it, None)
    if first is None:
        return
    it = itertools.chain([first], it)
    chunk = chunk or _chunk(count, first[1].name, n)
    while True:
        lost: list[Task] = []
        broke = yield from _pool_pass(it, fn, n, chunk, lost)
        ex = None
        try:
            for i, verb, argv in sorted(lost, key=lambda t: t[0]):
                if ex is None:
                    ex = _pool(1)
                try:
                    r = ex.submit(fn, verb, argv).result()
                except BrokenProcessPool:
                    _kill_pool(ex)
                    ex = None
                    r = _died("the worker process died on this point (also when run alone)")
                yield i, r
            if ex is not None:
                ex.shutdown(wait=True)
                ex = None
        finally:
            if ex is not None:
                _kill_pool(ex)
        if not broke:
            return


def check_scheduler(address: str) -> str:
    """A Dask scheduler's address, checked: ``[SCHEME://]HOST:PORT``.

    Raises
    ------
    ParameterError
        Empty, an unknown scheme (:data:`SCHEMES`), a malformed host (an IPv6 address in
        brackets, ``[::1]``), a port that is not a whole number 1..65535.
    """
    text = address.strip()
    what = f"--scheduler {address!r}"
    if not text:
        raise ParameterError(f"{what}: give an address such as tcp://HOST:8786")
    if len(text) > 300 or any(c.isspace() or not c.isprintable() for c in text):
        raise ParameterError(f"{what}: not an address (tcp://HOST:PORT)")
    scheme, sep, rest = text.partition("://")
    if not sep:
        scheme, rest = "tcp", text
    if scheme.lower() not in SCHEMES:
        raise ParameterError(f"{what}: unknown scheme {scheme!r} (one of {', '.join(SCHEMES)})")
    if rest.startswith("["):
        end = rest.find("]")
        if end < 0:
            raise ParameterError(f"{what}: an IPv6 address without its closing ']'")
        host, after = rest[1:end], rest[end + 1 :]
        try:
            ipaddress.IPv6Address(host)
        except ValueError:
            raise ParameterError(f"{what}: {host!r} is not an IPv6 address") from None
        if not after.startswith(":"):
            raise ParameterError(f"{what}: no port (tcp://[HOST]:PORT)")
        port = after[1:]
        shown = f"[{host}]"
    else:
        host, sep, port = rest.rpartition(":")
        if not sep or not host:
            raise ParameterError(f"{what}: no port (tcp://HOST:PORT)")
        label = r"(?!-)[A-Za-z0-9-]{1,63}(?<!-)"
        if len(host) > 253 or not re.fullmatch(rf"{label}(\.{label})*\.?", host):
            raise ParameterError(f"{what}: {host!r} is not a host name or an IPv4 address")
        shown = host
    if not (port.isascii() and port.isdigit() and len(port) <= 5 and 1 <= int(port) <= 65535):
        raise ParameterError(f"{what}: the port must be a whole number 1..65535, got {port!r}")
    return f"{scheme.lower()}://{shown}:{int(port)}"


@contextlib.contextmanager
def _children_ignore_sigint() -> Iterator[None]:
    """SIGINT ignored while the block starts processes: they inherit it through exec.

    (A blocked signal would not do: a spawned process starts with none blocked.) A Ctrl-C
    meanwhile is not seen; SIGTERM is, and the command line then ends every process
    below it.
    """
    try:
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # pragma: no cover (not the main thread)
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _quiet_resource_tracker() -> None:
    """Start multiprocessing's resource tracker with its stderr on /dev/null.

    It only warns (semaphores "leaked" by workers killed on Ctrl-C, names unregistered
    twice when the workers are killed while they start): tracebacks that are no error of
    the sweep. Nothing is done if it runs already.
    """
    try:
        saved = os.dup(2)
    except OSError:  # pragma: no cover (no stderr)
        resource_tracker.ensure_running()
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        resource_tracker.ensure_running()
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


@contextlib.contextmanager
def _forkserver_workers() -> Iterator[None]:
    """Dask's local workers forked from a server that ignores SIGINT, from their birth.

    The server is started here with SIGINT ignored, which its children keep: a terminal's
    Ctrl-C, which reaches the whole process group, is then the parent's alone, at any
    moment, also while the cluster starts (spawned workers would take it while they import
    and print a traceback). Where the server already runs (a second cluster in one
    process) its children take the handlers it was started with.
    """
    import dask

    with dask.config.set({"distributed.worker.multiprocessing-method": "forkserver"}):
        from distributed.utils import get_mp_context

        get_mp_context()  # the server's preload (distributed and its packages)
        with _children_ignore_sigint():
            _quiet_resource_tracker()
            multiprocessing.forkserver.ensure_running()
        yield


@contextlib.contextmanager
def _stderr_held() -> Iterator[None]:
    """File descriptor 2 into a temporary file while a LocalCluster starts.

    Interrupted there (Ctrl-C, SIGTERM), the cluster's event-loop thread prints the
    tracebacks of nannies that could not finish starting ("Nanny failed to start"): no
    error of the sweep, and the command's one line must stay alone. So the start's output
    is held: on an interrupt the workers are ended (:func:`wormsym.verbs.processes.end_children`)
    and the held output dropped; otherwise (a start that succeeded or failed) it is
    written to the real stderr as it would have been.
    """
    with contextlib.suppress(OSError, ValueError, AttributeError):
        sys.stderr.flush()
    try:
        saved = os.dup(2)
    except OSError:  # pragma: no cover (no stderr)
        yield
        return
    interrupted = False
    with tempfile.TemporaryFile() as held:
        os.dup2(held.fileno(), 2)
        try:
            yield
        except KeyboardInterrupt:
            interrupted = True
            end_children(grace=0.2)
            _settle(held.fileno())  # the loop thread's last words about the ended nannies
            raise
        finally:
            with contextlib.suppress(OSError, ValueError, AttributeError):
                sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
            if not interrupted:
                held.seek(0)
                text = held.read()
                if text:
                    with contextlib.suppress(OSError):
                        os.write(2, text)


#: seconds without a new byte after which the held output of an interrupted start counts
#: as complete, and the most ``_settle`` waits for that
SETTLE_QUIET, SETTLE_MOST = 0.3, 2.0


def _settle(fd: int) -> None:
    """Wait until nothing more is written to ``fd``.

    :data:`SETTLE_QUIET` s without a new byte, :data:`SETTLE_MOST` s at most (a fixed
    0.1 s let a loaded machine's late tracebacks through after the command's line).
    """
    size, quiet_since = -1, time.monotonic()
    end = quiet_since + SETTLE_MOST
    while (now := time.monotonic()) < end:
        try:
            new = os.fstat(fd).st_size
        except OSError:  # pragma: no cover
            return
        if new != size:
            size, quiet_since = new, now
        elif now - quiet_since >= SETTLE_QUIET:
            return
        time.sleep(0.05)


#: the loggers a Dask run writes through (their handlers are held by ``_hold_logs``)
DASK_LOGGERS = ("distributed", "tornado", "bokeh")


def _hold_logs() -> Callable[[], None]:
    """Only CRITICAL records through the Dask loggers' handlers; returns the release.

    ``LocalCluster(silence_logs=...)`` quiets them only until the cluster closes; a cluster
    closed on Ctrl-C or SIGTERM then logs, from its event-loop thread, the comms its killed
    workers left ("Batched Comm Closed" with a traceback) after the command's one line.
    :func:`run_dask` releases the hold when its points are all done and keeps it when it
    ends early (an interrupt, an error, an abandoned iterator): the loop thread may still
    speak after the cluster's ``close`` returned.
    """

    class _Critical(logging.Filter):
        def filter(self, record: logging.LogRecord) -> bool:
            return record.levelno >= logging.CRITICAL

    held = _Critical()
    # the Dask loggers' own handlers, and the asyncio logger itself (it has no handler of
    # its own: "Task exception was never retrieved" from a nanny that could not start
    # reaches stderr through logging's last resort)
    handlers = [h for name in DASK_LOGGERS for h in logging.getLogger(name).handlers]
    filtered = [*handlers, logging.getLogger("asyncio")]
    for h in filtered:
        h.addFilter(held)

    def release() -> None:
        for h in filtered:
            h.removeFilter(held)

    return release


def _kill_cluster(cluster) -> None:
    """Close a LocalCluster now: its worker processes killed, not awaited."""
    pids = []
    for w in list(getattr(cluster, "workers", {}).values()):
        with contextlib.suppress(Exception):
            pids.append(w.process.process.pid)

    for pid in pids:
        if pid:
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
    with contextlib.suppress(Exception):
        cluster.close(timeout=2)


def _drop_unfinished_clusters() -> None:
    """After an interrupt or an error: every local cluster distributed still holds, killed.

    A cluster whose start was interrupted was never returned to us, but distributed keeps
    it and, at exit, closes it again from an ``atexit`` hook that can fail on its half-started
    workers and print a traceback after the command's one line. The workers are ended
    here, so the hook is removed.
    """
    with contextlib.suppress(Exception):
        from distributed.deploy import spec

        for c in list(getattr(spec.SpecCluster, "_instances", ())):
            _kill_cluster(c)
        atexit.unregister(spec.close_clusters)


def run_dask(
    tasks: Iterable[Task],
    fn: PointFn,
    address: str | None = None,
    n: int | None = None,
    count: int = 0,
) -> Iterator[tuple[int, dict]]:
    """The points on a Dask cluster (``address``), or on a LocalCluster of ``n`` workers.

    Each task (up to :data:`CHUNK` points, at least 8 tasks a worker) is retried twice if its
    worker dies; at most :data:`IN_FLIGHT` tasks a worker are submitted at a time. The
    local workers start with SIGINT ignored (a terminal's Ctrl-C is the parent's: it
    cancels the running tasks and kills the workers at once; while the cluster starts, a
    second or two, Ctrl-C is not seen, SIGTERM is). An address is given
    :data:`CONNECT_TIMEOUT` seconds to answer.
    """
    it = iter(tasks)
    first = next(it, None)
    if first is None:
        return
    it = itertools.chain([first], it)
    if address is None:
        _quiet_resource_tracker()  # before dask is imported: it may start it
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = client = None
    pending: dict = {}
    finished = False
    stack = contextlib.ExitStack()
    release_logs = _hold_logs()
    try:
        if address is None:
            stack.enter_context(_forkserver_workers())
            with _stderr_held():
                cluster = LocalCluster(
                    n_workers=n,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                    # the scheduler's HTTP server (health checks) on a free loopback port:
                    # its default, 8787, warns "Port 8787 is already in use" on stderr
                    # wherever another cluster runs (two sweeps, two test processes)
                    scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
                    silence_logs=logging.CRITICAL,
                )
        try:
            client = Client(
                cluster if cluster is not None else address, timeout=f"{CONNECT_TIMEOUT}s"
            )
        except (OSError, TimeoutError) as exc:
            raise ParameterError(
                f"--scheduler {address!r}: cannot connect within {CONNECT_TIMEOUT:g} s "
                f"({' '.join(str(exc).split())[:200]})"
            ) from None
        workers = n or len(client.scheduler_info().get("workers", {})) or 1
        chunk = _chunk(count, first[1].name, workers)
        ac = as_completed()

        def fill() -> None:
            while len(pending) < IN_FLIGHT * workers:
                part = list(itertools.islice(it, chunk))
                if not part:
                    return
                args = (fn, part[0][1], [list(t[2]) for t in part])
                f = client.submit(run_chunk, *args, retries=2, pure=False)
                pending[f] = part
                ac.add(f)

        fill()
        for f in ac:
            part = pending.pop(f)
            try:
                rs = f.result()
            except Exception as exc:  # the worker died more often than retried
                rs = [_died(f"the Dask task failed: {type(exc).__name__}: {exc}"[:300])] * len(part)
            for t, r in zip(part, rs, strict=True):
                yield t[0], r
            fill()
        finished = True
    finally:
        if not finished and client is not None and pending:
            with contextlib.suppress(Exception):
                client.cancel(list(pending), force=True)
        if client is not None:
            with contextlib.suppress(Exception):
                client.close(timeout=2 if not finished else 10)
        if cluster is not None:
            if finished:
                with contextlib.suppress(Exception):
                    cluster.close()
            else:
                _kill_cluster(cluster)
        if not finished and address is None:
            _drop_unfinished_clusters()
        stack.close()
        if finished:
            release_logs()


def max_workers() -> int:
    """The most local processes or Dask workers a sweep starts: the cores it may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover (not Linux)
        return max(1, os.cpu_count() or 1)
