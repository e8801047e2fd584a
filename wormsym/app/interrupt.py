"""Ctrl-C and SIGTERM end a command at any moment; one that Python swallows comes again.

SIGTERM (``kill PID``, a scheduler's time limit) is raised in the main thread as
:class:`Terminated`, a :class:`KeyboardInterrupt`: every ``except KeyboardInterrupt`` and
``finally`` of the package (a sweep cancelling its running points and saving its rows, a
book build stopping its kernels, a transaction rolling back its files) runs for it as for
Ctrl-C, and the command line ends with one line ``terminated`` and
:data:`EXIT_TERMINATED` (143) instead of ``interrupted`` and :data:`EXIT_INTERRUPT` (130).
Without the handler Python dies on SIGTERM at once, without a word, leaving its child
processes and temporary files behind.

Python raises :class:`KeyboardInterrupt` in whatever Python code runs when SIGINT arrives.
When that code is a weakref callback (``importlib``'s module-lock callback runs on every
import), a ``__del__`` method or a garbage-collector callback, the exception cannot
propagate: Python prints ``Exception ignored in ...`` with a traceback through
``sys.unraisablehook`` and carries on, so the command ran to its end after the user
pressed Ctrl-C. :func:`redelivered` installs a hook that, for a swallowed
:class:`KeyboardInterrupt` (and only for it), prints nothing and interrupts the main
thread again 10 ms later from a helper thread, by when the main thread runs ordinary code
and the interrupt propagates to the command line's handler. Every other unraisable
exception still reaches the hook that was in place before.

The module imports only built-in modules (``_signal``, ``_thread``, ``sys``, ``time``) and
``os``, which the interpreter has loaded before any of wormsym: it loads before the
command line's guard is in place, so it must cost nothing at start-up, and it must import
nothing while an interrupt is being handled. Ending the processes below a command
(:func:`wormsym.verbs.processes.end_children`) is the verbs layer's, beside the sweep's
process pools.
"""

from __future__ import annotations

import _signal
import _thread
import os
import sys
import time

TYPE_CHECKING = False  # not ``typing.TYPE_CHECKING``: ``typing`` takes 15 ms to import
if TYPE_CHECKING:
    from collections.abc import Callable
    from types import TracebackType

#: exit status after Ctrl-C (128 + SIGINT, as a process killed by it): the command line's
#: and the entry point's (which cannot import the command line before its guard)
EXIT_INTERRUPT = 130
#: exit status after SIGTERM (128 + SIGTERM, as a process killed by it)
EXIT_TERMINATED = 143
#: seconds between a swallowed interrupt and its second delivery
DELAY = 0.01


class Terminated(KeyboardInterrupt):
    """SIGTERM arrived: raised in the main thread by the handler :func:`redelivered` installs.

    A :class:`KeyboardInterrupt`, so that every clean-up written for Ctrl-C runs for it.
    """


def _on_sigterm(signum: int, frame: object) -> None:
    raise Terminated()


def _interrupt_main_later(signum: int) -> None:
    def later() -> None:
        time.sleep(DELAY)
        _thread.interrupt_main(signum)

    _thread.start_new_thread(later, ())


class _Redeliver:
    """``sys.unraisablehook`` while a command runs (see the module's docstring)."""

    def __init__(self, previous: Callable[[object], object]) -> None:
        self.previous = previous

    def __call__(self, unraisable: object) -> None:
        try:
            kind = getattr(unraisable, "exc_type", None)
            if isinstance(kind, type) and issubclass(kind, KeyboardInterrupt):
                _interrupt_main_later(_signum(kind))
                return
            self.previous(unraisable)
        except KeyboardInterrupt as exc:  # a second signal inside this hook: lost too
            _interrupt_main_later(_signum(type(exc)))


def _signum(kind: type) -> int:
    return _signal.SIGTERM if issubclass(kind, Terminated) else _signal.SIGINT


def interrupt_in(exc: BaseException) -> KeyboardInterrupt | None:
    """The interrupt (Ctrl-C, or :class:`Terminated`) that ``exc`` wraps, if any.

    Python wraps an exception raised while a class is created in a ``RuntimeError``
    ("Error calling __set_name__ on ..."; a dataclass's fields run such code on import),
    so a Ctrl-C that lands there reaches the command line as that error, its cause the
    interrupt; an error raised while an interrupt is handled (a closed pipe in a clean-up)
    has it as its context. The chain is followed as a traceback shows it: the cause, else
    the context unless suppressed (``raise ... from None``).
    """
    seen: set[int] = set()
    cur: BaseException | None = exc
    while cur is not None and id(cur) not in seen:
        if isinstance(cur, KeyboardInterrupt):
            return cur
        seen.add(id(cur))
        # as a traceback shows the chain: the cause, else the context unless suppressed
        # (``raise ... from None``)
        cur = cur.__cause__ or (None if cur.__suppress_context__ else cur.__context__)
    return None


def settled(status: int) -> None:
    """The command has ended with ``status``: a later SIGINT or SIGTERM exits with it at once.

    Called by the entry point after the command line returned, for the interpreter's
    shutdown (atexit handlers, matplotlib's and multiprocessing's finalizers), which can
    take a moment: without it a signal then would kill the process with the signal's
    default action (or print a traceback from a finalizer), misreporting a command whose
    results are complete. Standard output and error are flushed first.
    """
    for stream in (sys.stdout, sys.stderr):
        try:
            if stream is not None:
                stream.flush()
        except (OSError, ValueError):
            pass

    def leave(signum: int, frame: object) -> None:
        os._exit(status)

    try:
        _signal.signal(_signal.SIGINT, leave)
        _signal.signal(_signal.SIGTERM, leave)
    except ValueError:  # not the main thread
        pass


class redelivered:  # noqa: N801 (used as a function: ``with redelivered():``)
    """Within the block SIGTERM raises :class:`Terminated`; a swallowed interrupt comes again.

    The previous ``sys.unraisablehook`` and SIGTERM handler are restored on leaving; the
    hook still receives every other unraisable exception. Outside the main thread (where
    no signal handler can be set) only the hook is installed. (A class, not
    ``contextlib.contextmanager``: ``contextlib`` is not loaded yet when the entry point
    needs this.)
    """

    def __enter__(self) -> None:
        self._previous = sys.unraisablehook
        sys.unraisablehook = _Redeliver(self._previous)
        self._sigterm: object = None
        try:
            self._sigterm = _signal.signal(_signal.SIGTERM, _on_sigterm)
        except ValueError:  # not the main thread
            pass

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        sys.unraisablehook = self._previous
        if self._sigterm is not None:
            _signal.signal(_signal.SIGTERM, self._sigterm)
