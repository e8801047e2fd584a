"""wormsym.app.interrupt: a Ctrl-C Python swallows is delivered again.

Each case runs in a child interpreter: the interrupt is real (``_thread.interrupt_main``
from the hook's helper thread), and it must not reach this test process.
"""

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[2]

#: a KeyboardInterrupt raised where Python cannot propagate it (a ``__del__``), then
#: ordinary work for up to 0.5 s (the second delivery comes after 10 ms); prints how the
#: block ended
CHILD = textwrap.dedent(
    """
    import sys, time
    from wormsym.app.interrupt import redelivered

    class Swallowed:
        def __del__(self):
            raise {exc}

    def work():
        Swallowed()
        for _ in range(50):
            time.sleep(0.01)

    try:
        if {hooked}:
            with redelivered():
                work()
        else:
            work()
    except KeyboardInterrupt:
        print("delivered")
    else:
        print("lost")
    """
)


def _child(exc: str, hooked: bool) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", CHILD.format(exc=exc, hooked=hooked)],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
    )


def test_without_the_hook_python_swallows_the_interrupt():
    """The failure the module exists for (so the next test can fail)."""
    r = _child("KeyboardInterrupt", hooked=False)
    assert r.stdout == "lost\n", r
    assert "Exception ignored" in r.stderr and "KeyboardInterrupt" in r.stderr


def test_a_swallowed_interrupt_is_delivered_again_silently():
    r = _child("KeyboardInterrupt", hooked=True)
    assert (r.returncode, r.stdout, r.stderr) == (0, "delivered\n", ""), r


def test_other_unraisable_exceptions_still_reach_the_previous_hook():
    r = _child("ValueError('kept')", hooked=True)
    assert r.stdout == "lost\n", r
    assert "Exception ignored" in r.stderr and "ValueError: kept" in r.stderr


def test_the_previous_hook_is_restored_and_called():
    from wormsym.app.interrupt import redelivered

    before = sys.unraisablehook
    seen = []
    with redelivered():
        hook = sys.unraisablehook
        assert hook is not before
        hook.previous = seen.append  # type: ignore[attr-defined]

        class Args:
            exc_type = ValueError

        hook(Args())
    assert sys.unraisablehook is before
    assert len(seen) == 1


def test_the_command_line_runs_under_the_hook(monkeypatch, capsys):
    import wormsym.app.cli as cli
    from wormsym.app.interrupt import _Redeliver

    seen = []

    def parser():
        seen.append(type(sys.unraisablehook))
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "build_parser", parser)
    assert cli.main(["derive"]) == cli.EXIT_INTERRUPT
    assert seen == [_Redeliver]
    assert not isinstance(sys.unraisablehook, _Redeliver)


@pytest.mark.parametrize("entry", ["-m wormsym", "console script"])
def test_both_entry_points_run_the_guarded_entry(entry):
    """``python -m wormsym`` and the installed ``wormsym`` script both call ``run``."""
    import tomllib

    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts == {"wormsym": "wormsym.__main__:run"}
    if entry == "-m wormsym":
        r = subprocess.run(
            [sys.executable, "-m", "wormsym", "--help"],
            capture_output=True,
            text=True,
            timeout=60,
            cwd=ROOT,
        )
    else:
        r = subprocess.run(
            [
                sys.executable,
                "-c",
                "import sys; from wormsym.__main__ import run; "
                "sys.argv = ['wormsym', '--help']; sys.exit(run())",
            ],
            capture_output=True,
            text=True,
            timeout=60,
            cwd=ROOT,
        )
    assert r.returncode == 0 and r.stdout.startswith("usage: "), r
