"""The processes below this one (wormsym.verbs.processes): found from /proc, all ended."""

import os
import subprocess
import sys
import time

import pytest

from wormsym.verbs.processes import _running, descendants, end_children

pytestmark = pytest.mark.skipif(not os.path.isdir("/proc"), reason="needs /proc (Linux)")

#: a child that starts a grandchild (which ignores SIGTERM) and waits for it
TREE = (
    "import signal, subprocess, sys, time\n"
    "g = subprocess.Popen([sys.executable, '-c', "
    "'import signal, time; signal.signal(signal.SIGTERM, signal.SIG_IGN); "
    "print(1, flush=True); time.sleep(600)'], stdout=sys.stdout)\n"
    "time.sleep(600)\n"
)


def _tree():
    child = subprocess.Popen([sys.executable, "-c", TREE], stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "1"  # the grandchild runs (its SIGTERM ignored)
    return child


def test_the_whole_tree_is_found_and_ended_also_a_process_ignoring_sigterm():
    before = set(descendants())  # whatever an earlier test left (none, normally)
    child = _tree()
    try:
        below = [p for p in descendants() if p not in before]
        assert below[0] == child.pid and len(below) == 2  # children before grandchildren
        grandchild = below[1]
        assert descendants(child.pid) == [grandchild]
        assert os.getppid() not in below and os.getpid() not in below  # only what is below
        ended = end_children(grace=0.2)
        assert set(below) <= set(ended)
        for _ in range(100):  # the grandchild, reparented, is reaped by init: not at once
            if not _running(grandchild):
                break
            time.sleep(0.02)
        assert not _running(child.pid) and not _running(grandchild)
        assert child.poll() is not None  # this process's child was reaped by end_children
        assert not set(descendants()) & set(below)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()


def test_a_process_without_children_has_nothing_below():
    lone = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(600)"])
    try:
        assert descendants(lone.pid) == []
        assert descendants(2**22 + 12345) == []  # no such process: nothing below it
    finally:
        lone.kill()
        lone.wait()
