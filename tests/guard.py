"""A hang guard that a busy machine cannot trip: CPU time, with a wall-clock backstop.

A test that guards against a hang must not fail because the machine is loaded: the
guard counts this process's CPU time (``ITIMER_PROF``, user and system time of every
thread), which load does not inflate, and keeps a wall-clock backstop ten times longer
(``ITIMER_REAL``) only for a hang that blocks without computing (a read that never
returns).
"""

from __future__ import annotations

import contextlib
import signal

#: the wall-clock backstop, as a multiple of the CPU budget
WALL_FACTOR = 10


class Hang(BaseException):
    """A guarded call ran too long (a BaseException: no code under test may catch it)."""


@contextlib.contextmanager
def cpu_guard(cpu_seconds: float, what: str = "the call", wall_factor: float = WALL_FACTOR):
    """Raise :class:`Hang` after ``cpu_seconds`` of CPU time, or ``wall_factor`` (ten)
    times that of wall time."""

    def cpu(signum, frame):
        raise Hang(f"{what} used more than {cpu_seconds:g} s of CPU time")

    def wall(signum, frame):
        raise Hang(f"{what} gave no result after {wall_factor * cpu_seconds:g} s (blocked?)")

    old_prof = signal.signal(signal.SIGPROF, cpu)
    old_alrm = signal.signal(signal.SIGALRM, wall)
    signal.setitimer(signal.ITIMER_PROF, cpu_seconds)
    signal.setitimer(signal.ITIMER_REAL, wall_factor * cpu_seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGPROF, old_prof)
        signal.signal(signal.SIGALRM, old_alrm)
