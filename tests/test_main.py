"""wormsym.__main__: ``python -m wormsym`` is the CLI."""

import subprocess
import sys


def test_python_m_wormsym_help_exits_zero():
    r = subprocess.run(
        [sys.executable, "-m", "wormsym", "--help"], capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("usage: ") and "simulate" in r.stdout


def test_python_m_wormsym_usage_error_exits_two():
    r = subprocess.run(
        [sys.executable, "-m", "wormsym", "no-such-command"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2 and r.stdout == ""
    assert "no-such-command" in r.stderr
