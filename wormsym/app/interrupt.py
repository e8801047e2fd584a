"""Ctrl-C that Python would swallow is delivered again.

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

The module imports only built-in modules (``_thread``, ``sys``, ``time``): it loads before
the command line's guard is in place, so it must cost nothing at start-up, and it must
import nothing while an interrupt is being handled.
"""

from __future__ import annotations

import _thread
import sys
import time

TYPE_CHECKING = False  # not ``typing.TYPE_CHECKING``: ``typing`` takes 15 ms to import
if TYPE_CHECKING:
    from collections.abc import Callable
    from types import TracebackType

#: exit status after Ctrl-C (128 + SIGINT, as a process killed by it): the command line's
#: and the entry point's (which cannot import the command line before its guard)
EXIT_INTERRUPT = 130
#: seconds between a swallowed interrupt and its second delivery
DELAY = 0.01


def _interrupt_main_later() -> None:
    def later() -> None:
        time.sleep(DELAY)
        _thread.interrupt_main()  # SIGINT

    _thread.start_new_thread(later, ())


class _Redeliver:
    """``sys.unraisablehook`` while a command runs (see the module's docstring)."""

    def __init__(self, previous: Callable[[object], object]) -> None:
        self.previous = previous

    def __call__(self, unraisable: object) -> None:
        try:
            kind = getattr(unraisable, "exc_type", None)
            if isinstance(kind, type) and issubclass(kind, KeyboardInterrupt):
                _interrupt_main_later()
                return
            self.previous(unraisable)
        except KeyboardInterrupt:  # a second Ctrl-C inside this hook: it would be lost too
            _interrupt_main_later()


class redelivered:  # noqa: N801 (used as a function: ``with redelivered():``)
    """Within the block, a :class:`KeyboardInterrupt` Python swallows is delivered again.

    The previous ``sys.unraisablehook`` is restored on leaving; it still receives every
    other unraisable exception. (A class, not ``contextlib.contextmanager``: ``contextlib``
    is not loaded yet when the entry point needs this.)
    """

    def __enter__(self) -> None:
        self._previous = sys.unraisablehook
        sys.unraisablehook = _Redeliver(self._previous)

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        sys.unraisablehook = self._previous
