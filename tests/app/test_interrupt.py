"""wormsym.app.interrupt: a Ctrl-C Python swallows is delivered again; SIGTERM and
SIGINT end every verb cleanly, at any moment, leaving no process behind.

Each case runs in a child interpreter: the interrupt is real (``_thread.interrupt_main``
from the hook's helper thread, or a signal sent by a harness), and it must not reach this
test process.
"""

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[2]

#: a KeyboardInterrupt raised where Python cannot propagate it (a ``__del__``), then
#: ordinary work for up to 3 s (the second delivery comes after 10 ms, and ends the work at
#: once; the 3 s leave room for a loaded machine, and only the unhooked case waits them out);
#: prints how the block ended
CHILD = textwrap.dedent(
    """
    import sys, time
    from wormsym.app.interrupt import redelivered

    class Swallowed:
        def __del__(self):
            raise {exc}

    def work():
        Swallowed()
        for _ in range(300):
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
    """``python -m wormsym`` and the installed ``wormsym`` script both call ``console``
    (``run``, then the guarded exit)."""
    import tomllib

    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts == {"wormsym": "wormsym.__main__:console"}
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
                "import sys; from wormsym.__main__ import console; "
                "sys.argv = ['wormsym', '--help']; console()",
            ],
            capture_output=True,
            text=True,
            timeout=60,
            cwd=ROOT,
        )
    assert r.returncode == 0 and r.stdout.startswith("usage: "), r


# -- SIGINT and SIGTERM at any moment, in every verb (issue 28) ---------------------------

#: runs one command as a child subreaper (every process the command leaves behind is
#: reparented to it), signals it after a delay, waits for it, counts the processes still
#: alive after it ended for up to 20 s (then ends them), and prints a JSON report
HARNESS = textwrap.dedent(
    """
    import ctypes, json, os, signal, subprocess, sys, time

    argv, delay, signame, cwd = json.loads(sys.argv[1])
    ctypes.CDLL(None, use_errno=True).prctl(36, 1, 0, 0, 0)  # PR_SET_CHILD_SUBREAPER
    out = open(os.path.join(cwd, ".stdout"), "w")
    err = open(os.path.join(cwd, ".stderr"), "w")
    p = subprocess.Popen(argv, stdout=out, stderr=err, cwd=cwd)
    time.sleep(delay)
    sent = p.poll() is None
    if sent:
        os.kill(p.pid, getattr(signal, signame))
    t0 = time.monotonic()
    rc = p.wait()
    ended = time.monotonic() - t0

    def alive():
        kids = []
        for name in os.listdir("/proc"):
            if not name.isdigit():
                continue
            try:
                with open(f"/proc/{name}/stat", "rb") as fh:
                    stat = fh.read()
            except OSError:
                continue
            fields = stat[stat.rfind(b")") + 2 :].split()
            if int(fields[1]) == os.getpid():
                if fields[0] == b"Z":
                    os.waitpid(int(name), os.WNOHANG)
                else:
                    kids.append(int(name))
        return kids

    gone, t1 = None, time.monotonic()
    while time.monotonic() - t1 < 20:
        if not alive():
            gone = time.monotonic() - t1
            break
        time.sleep(0.02)
    left = alive()
    for k in left:
        os.kill(k, signal.SIGKILL)
    out.close()
    err.close()
    with open(os.path.join(cwd, ".stderr")) as fh:
        stderr = fh.read()
    print(json.dumps({"rc": rc, "sent": sent, "ended": ended, "gone": gone,
                      "left": len(left), "stderr": stderr[-4000:]}))
    """
)

#: the exit status and the word of each signal
SIGNALS = {"SIGINT": (130, "interrupted"), "SIGTERM": (143, "terminated")}
_PAPER = "--T 10 --f-bw 1 --f-fw 1/10 --f-u 5".split()
_SIM = [*_PAPER, *"--L 28 --T1 10/33 --u1 15/4 --v1 -655/132".split()]
#: verb -> (arguments, the longest delay drawn (about the verb's run time), output files)
VERB_RUNS = {
    "evaluate": (["evaluate", *_SIM, "--Tmin", "459/220", "--exact"], 0.6, ()),
    "simulate": (
        ["simulate", *_SIM, "--Tmin", "459/220", "--plot", "s.png", "--trajectory", "s.csv"],
        2.5,
        ("s.png", "s.csv"),
    ),
    "simulate --model": (
        [
            "simulate",
            "--model",
            "wave-5",
            "--periods",
            "3",
            "--plot",
            "m.svg",
            "--trajectory",
            "m.csv",
            "--animate",
            "m.html",
        ],
        4.0,
        ("m.svg", "m.csv", "m.html"),
    ),  # fmt: skip
    "optimize": (
        [
            "optimize",
            "--problem",
            "speed",
            *_PAPER,
            *"--L 30 --plot o.png --trajectory o.csv".split(),
            "--json",
        ],
        6.0,
        ("o.png", "o.csv"),
    ),  # fmt: skip
    "derive": (["derive", "--quiet"], 6.0, ()),
    "export": (["export", "--lang", "c", "--out", "code"], 5.0, ("code",)),
    "reproduce": (["reproduce", "--out", "rep"], 5.0, ("rep",)),
}


def _signalled(argv, delay, signame, cwd):
    r = subprocess.run(
        [sys.executable, "-c", HARNESS, json.dumps([argv, delay, signame, str(cwd)])],
        capture_output=True,
        text=True,
        timeout=600,  # a hang guard only: the harness itself bounds every wait
        cwd=ROOT,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def _complete(path: Path) -> bool:
    """An output file that is whole: a PNG to its IEND, an SVG or HTML to its last tag,
    a CSV whose every row has the header's columns and ends with a newline."""
    data = path.read_bytes()
    if path.suffix == ".png":
        return data.startswith(b"\x89PNG") and data.endswith(b"IEND\xaeB`\x82")
    if path.suffix == ".svg":
        return data.rstrip().endswith(b"</svg>")
    if path.suffix == ".html":  # matplotlib's JavaScript animation: a fragment
        return data.lstrip().startswith(b"<") and data.rstrip().endswith(b"</script>")
    if path.suffix == ".csv":
        rows = data.decode().split("\n")
        width = rows[0].count(",")
        return rows[-1] == "" and len(rows) > 2 and all(r.count(",") == width for r in rows[:-1])
    raise AssertionError(path)


@pytest.fixture(scope="module")
def whole_folders(tmp_path_factory):
    """The files of ``export`` and ``reproduce`` run to their end (what "complete" means)."""
    out = {}
    for verb in ("export", "reproduce"):
        argv, _, (folder,) = VERB_RUNS[verb]
        cwd = tmp_path_factory.mktemp(verb)
        env = {**os.environ, "PYTHONPATH": str(ROOT)}
        cmd = [sys.executable, "-m", "wormsym", *argv]
        subprocess.run(cmd, cwd=cwd, check=True, capture_output=True, timeout=600, env=env)
        out[folder] = sorted(p.name for p in (cwd / folder).iterdir())
    return out


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux's /proc")
@pytest.mark.parametrize("signame", list(SIGNALS))
@pytest.mark.parametrize("verb", list(VERB_RUNS))
def test_a_signal_at_a_random_moment_ends_every_verb_cleanly(
    verb, signame, tmp_path, whole_folders
):
    """One line, the signal's exit status, no child process left, outputs whole or absent.

    The moment is drawn (seeded per verb and signal) between 0.05 s and about the verb's
    run time, so that over the parametrisation the signal lands in start-up, in the
    computation and in the writing of the outputs.
    """
    import random

    argv, longest, outputs = VERB_RUNS[verb]
    rng = random.Random(f"{verb}/{signame}/20261224")
    delay = rng.uniform(0.05, longest)
    rep = _signalled([sys.executable, "-m", "wormsym", *argv], delay, signame, tmp_path)
    status, word = SIGNALS[signame]
    lines = rep["stderr"].splitlines()
    where = f"{verb} after {delay:.2f} s: {rep}"
    assert "Traceback" not in rep["stderr"] and "Exception ignored" not in rep["stderr"], where
    signum = -getattr(__import__("signal"), signame)
    if rep["rc"] != 0 or rep["sent"]:
        # 0: it ended between the poll and the kill; -N: the signal came while the
        # interpreter started, before any code of wormsym ran (nothing was done or written)
        assert rep["rc"] in (status, 0, signum), where
    if rep["rc"] == signum:
        assert rep["stderr"] == "" and not (tmp_path / ".stdout").read_text(), where
    if rep["rc"] == status:
        # "wormsym: ..." when the signal came while the command line itself was imported
        assert lines[-1] in (f"wormsym {argv[0]}: {word}", f"wormsym: {word}"), where
        assert all(line.startswith("wormsym") for line in lines), where  # progress lines
        assert rep["ended"] < 30, where  # within 1 s when quiet; 30x for a loaded machine
    assert rep["left"] == 0 and rep["gone"] is not None, where  # no child outlives it
    names = {p.name for p in tmp_path.iterdir()} - {".stdout", ".stderr"}
    assert not [n for n in names if n.startswith(".wormsym-tmp-")], (names, where)
    for name in outputs:
        path = tmp_path / name
        if not path.exists():
            assert rep["rc"] != 0, where  # absent only when interrupted
        elif path.is_dir():
            got = sorted(p.name for p in path.iterdir())
            assert got in ([], whole_folders[name]), (got, where)  # all or nothing
            assert got or rep["rc"] != 0, where
        else:
            assert _complete(path), (name, where)


BOOK_CHAPTER = (
    "---\njupytext:\n  text_representation:\n    format_name: myst\nkernelspec:\n"
    "  name: python3\n  display_name: Python 3\n---\n# {title}\n\n```{{code-cell}} python\n"
    "import time\ntime.sleep(60)\n```\n"
)

#: the book's chapter execution (``wormsym.verbs.book.pre_execute``, two kernels at once,
#: each in a pool worker) under the command line's signal handling
BOOK_CHILD = textwrap.dedent(
    """
    import sys
    from pathlib import Path
    from wormsym.app.interrupt import Terminated, redelivered
    from wormsym.verbs.processes import end_children
    from wormsym.verbs.book import pre_execute

    with redelivered():
        try:
            pre_execute(Path(sys.argv[1]), jobs=2, progress=lambda m: None)
        except KeyboardInterrupt as exc:
            end_children()
            print("wormsym book:", "terminated" if isinstance(exc, Terminated)
                  else "interrupted", file=sys.stderr)
            sys.exit(143 if isinstance(exc, Terminated) else 130)
    """
)


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux's /proc")
@pytest.mark.parametrize("signame", list(SIGNALS))
def test_a_signal_ends_the_books_kernels_without_awaiting_them(signame, tmp_path):
    """Chapters that would run a minute each: the signal ends the pool's workers and their
    Jupyter kernels at once (the pool is not awaited), and no process is left."""
    pytest.importorskip("jupyter_cache", reason="the book extra is not installed")
    root = tmp_path / "root"
    (root / "book").mkdir(parents=True)
    (root / "book" / "_config.yml").write_text("execute:\n  timeout: 120\n")
    (root / "book" / "_toc.yml").write_text(
        "format: jb-book\nroot: book/intro\nparts:\n  - caption: c\n    chapters:\n"
        "      - file: book/a\n      - file: book/b\n"
    )
    (root / "book" / "intro.md").write_text("# intro\n")
    for name in "ab":
        (root / "book" / f"{name}.md").write_text(BOOK_CHAPTER.format(title=name))
    import random

    delay = random.Random(f"book/{signame}").uniform(4.0, 10.0)  # the kernels are running
    rep = _signalled([sys.executable, "-c", BOOK_CHILD, str(root)], delay, signame, tmp_path)
    status, word = SIGNALS[signame]
    assert rep["sent"] and rep["rc"] == status, rep
    assert rep["stderr"].splitlines()[-1] == f"wormsym book: {word}", rep
    assert "Traceback" not in rep["stderr"], rep
    assert rep["ended"] < 30, rep  # not the minute the chapters would take
    assert rep["left"] == 0 and rep["gone"] is not None, rep


def test_an_interrupt_python_wraps_is_found_in_the_chain():
    """Python 3.11 wraps an exception of ``__set_name__`` (a dataclass being created) in
    RuntimeError; a Ctrl-C that lands there is still an interrupt."""
    from wormsym.app.interrupt import Terminated, interrupt_in

    class Field:
        def __set_name__(self, owner, name):
            raise KeyboardInterrupt

    with pytest.raises(RuntimeError) as err:
        type("Made", (), {"edge": Field()})
    assert isinstance(interrupt_in(err.value), KeyboardInterrupt)
    assert interrupt_in(ValueError("plain")) is None
    try:
        try:
            raise Terminated
        except Terminated as t:
            raise RuntimeError("wrapped") from t
    except RuntimeError as exc:
        assert isinstance(interrupt_in(exc), Terminated)


@pytest.mark.parametrize("inner, status, word", [
    (KeyboardInterrupt, 130, "interrupted"), ("Terminated", 143, "terminated"),
])  # fmt: skip
def test_the_command_line_reports_a_wrapped_interrupt_as_one(
    monkeypatch, capsys, inner, status, word
):
    """Not an internal error: the one line of the interrupt, its status."""
    import wormsym.app.cli as cli
    from wormsym.app import interrupt

    kind = interrupt.Terminated if inner == "Terminated" else inner

    def parser():
        try:
            raise kind
        except KeyboardInterrupt as exc:
            raise RuntimeError("Error calling __set_name__ on 'Field' instance") from exc

    monkeypatch.setattr(cli, "build_parser", parser)
    assert cli.main(["derive"]) == status
    assert capsys.readouterr().err == f"wormsym: {word}\n"


@pytest.mark.parametrize("during", ["BrokenPipeError", "ParameterError"])
def test_an_error_while_an_interrupt_is_handled_is_the_interrupt(monkeypatch, capsys, during):
    """Ctrl-C in ``sweep ... | head``: the group's SIGINT also ends ``head``, so a clean-up
    print meets a closed pipe (or a save is refused): the status is still the interrupt's."""
    import wormsym.app.cli as cli
    from wormsym.model.params import ParameterError

    kind = BrokenPipeError if during == "BrokenPipeError" else ParameterError

    def parser():
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt:
            raise kind("while cleaning up") from None

    def parser_with_context():
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt:
            raise kind("while cleaning up")  # noqa: B904 (the context is the point)

    monkeypatch.setattr(cli, "build_parser", parser_with_context)
    assert cli.main(["derive"]) == cli.EXIT_INTERRUPT
    assert capsys.readouterr().err.endswith("wormsym: interrupted\n")
    monkeypatch.setattr(cli, "build_parser", parser)  # "from None": not an interrupt's
    assert cli.main(["derive"]) == (cli.EXIT_PIPE if during == "BrokenPipeError" else 2)
