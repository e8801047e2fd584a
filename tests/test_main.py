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


def test_ctrl_c_while_the_entry_module_itself_runs_is_one_line_exit_130():
    """An interrupt during ``wormsym/__main__.py``'s own first statements (its imports,
    before ``run`` installs the command line's answer): one line, exit 130, no traceback.
    The interrupt is raised by an import hook when the module imports ``atexit`` (where a
    loaded machine once delivered a real Ctrl-C)."""
    import subprocess
    import sys

    child = (
        "import runpy, sys\n"
        "class Boom:\n"
        "    def find_spec(self, name, path, target=None):\n"
        "        if name == 'atexit':\n"
        "            raise KeyboardInterrupt\n"
        "sys.modules.pop('atexit', None)\n"
        "sys.meta_path.insert(0, Boom())\n"
        "runpy.run_module('wormsym', run_name='__main__', alter_sys=True)\n"
    )
    r = subprocess.run([sys.executable, "-c", child], capture_output=True, text=True, timeout=60)
    assert (r.returncode, r.stdout, r.stderr) == (130, "", "wormsym: interrupted\n"), r
