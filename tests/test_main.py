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


def test_ctrl_c_while_the_command_line_loads_is_the_command_lines_status(monkeypatch, capsys):
    """``run``: an interrupt during the import of ``wormsym.app.cli`` is one line and the
    command line's own exit status."""
    import wormsym.__main__ as entry
    from wormsym.app.interrupt import EXIT_INTERRUPT

    class Interrupting:
        def find_spec(self, name, path=None, target=None):
            if name == "wormsym.app.cli":
                raise KeyboardInterrupt
            return None

    monkeypatch.delitem(sys.modules, "wormsym.app.cli", raising=False)
    monkeypatch.setattr(sys, "meta_path", [Interrupting(), *sys.meta_path])
    assert entry.run() == EXIT_INTERRUPT
    assert capsys.readouterr().err == "wormsym: interrupted\n"
