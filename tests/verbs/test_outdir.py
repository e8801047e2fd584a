"""The one writer and output folders (wormsym.verbs.outdir): one rule set for every file."""

import ast
import os
from pathlib import Path

import pytest

from wormsym.app.cli import main
from wormsym.export import languages
from wormsym.model.params import ParameterError, shorten
from wormsym.verbs.outdir import (
    TEMP_PREFIX,
    OutputTransaction,
    _umask,
    check_target,
    output_folder,
)


def test_new_and_existing_folders_are_accepted(tmp_path):
    assert output_folder(tmp_path / "new") == tmp_path / "new"
    assert (tmp_path / "new").is_dir()
    assert output_folder(str(tmp_path / "new")) == tmp_path / "new"  # exists: fine


def test_parents_are_created_only_when_asked(tmp_path):
    with pytest.raises(ParameterError, match="parent folder .* does not exist"):
        output_folder(tmp_path / "a" / "b")
    assert not (tmp_path / "a").exists()
    assert output_folder(tmp_path / "a" / "b", parents=True).is_dir()


@pytest.mark.parametrize(
    "make, needle",
    [
        (lambda t: "", "empty path"),
        (lambda t: "   ", "empty path"),
        (lambda t: t / "f", "exists and is not a folder"),
        (lambda t: t / "f" / "sub", "is a file, not a folder"),
        (lambda t: t / "f" / "a" / "b", "is a file, not a folder"),
        (lambda t: "a\0b", "NUL"),
        (lambda t: 3, "must be a folder path"),
        (lambda t: None, "must be a folder path"),
        (lambda t: True, "must be a folder path"),
    ],
)
def test_bad_folders_name_the_path_and_the_rule(tmp_path, monkeypatch, make, needle):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "f").write_text("x")
    with pytest.raises(ParameterError, match=needle) as exc:
        output_folder(make(tmp_path), parents=True, what="--out")
    assert str(exc.value).startswith("--out")
    assert sorted(os.listdir(tmp_path)) == ["f"]  # nothing created


def test_unusable_paths_are_one_line(tmp_path):
    for path in ("a" * 5000, str(tmp_path / ("b" * 300) / "c")):
        with pytest.raises(ParameterError, match="File name too long") as exc:
            output_folder(path, what="--out")
        assert len(str(exc.value)) < 150  # the path is shortened


# -- all-or-nothing writes (OutputTransaction) ---------------------------------------------


def _snapshot(*folders):
    """Every entry under ``folders``: kind and content (links as their targets)."""
    out = {}
    for folder in folders:
        for p in sorted(Path(folder).rglob("*")):
            if p.is_symlink():
                out[str(p)] = ("link", os.readlink(p))
            elif p.is_dir():
                out[str(p)] = ("dir", oct(p.stat().st_mode))
            elif not p.is_file():  # a FIFO: reading it would block
                out[str(p)] = ("special", oct(p.stat().st_mode))
            else:
                out[str(p)] = ("file", p.read_bytes(), oct(p.stat().st_mode))
    return out


def test_transaction_renames_in_all_outputs_or_none(tmp_path):
    (tmp_path / "a.txt").write_text("old a")
    (tmp_path / "keep.txt").write_text("not an output")
    with OutputTransaction(tmp_path) as tx:
        tx.write_text("a.txt", "new a")
        tx.write_bytes("b.bin", b"\x00b")
        staged = tx.path("c.png")
        assert staged.parent == tmp_path and staged.suffix == ".png"
        staged.write_bytes(b"png")
        assert (tmp_path / "a.txt").read_text() == "old a"  # nothing in place yet
    assert tx.paths == [tmp_path / n for n in ("a.txt", "b.bin", "c.png")]
    assert (tmp_path / "a.txt").read_text() == "new a"
    assert (tmp_path / "c.png").read_bytes() == b"png"
    assert sorted(os.listdir(tmp_path)) == ["a.txt", "b.bin", "c.png", "keep.txt"]
    mode = (tmp_path / "b.bin").stat().st_mode & 0o777
    assert mode == 0o666 & ~_umask()  # as open() would create it, not mkstemp's 0600
    before = _snapshot(tmp_path)
    with pytest.raises(ZeroDivisionError):
        with OutputTransaction(tmp_path) as tx:
            tx.write_text("a.txt", "newer a")
            raise ZeroDivisionError("a later output failed")
    assert _snapshot(tmp_path) == before  # the old outputs, no temporary file
    with pytest.raises(ValueError, match="plain file name"):
        OutputTransaction(tmp_path).path("../escape")


def test_a_failed_rename_restores_the_outputs_done(tmp_path, monkeypatch):
    for name in ("a", "b", "c"):
        (tmp_path / name).write_text(f"old {name}")
    before = _snapshot(tmp_path)
    real = os.replace
    calls = []

    def flaky(src, dst):
        calls.append(dst)
        if len(calls) == 3 and Path(dst).name == "c":
            raise OSError(28, "No space left on device")
        return real(src, dst)

    monkeypatch.setattr(os, "replace", flaky)
    tx = OutputTransaction(tmp_path, "--out")
    for name in ("a", "b", "c"):
        tx.write_text(name, f"new {name}")
    with pytest.raises(ParameterError, match=r"cannot write c \(No space left on device\)"):
        tx.commit()
    monkeypatch.setattr(os, "replace", real)
    assert _snapshot(tmp_path) == before


@pytest.mark.parametrize(
    "plant, needle",
    [
        (
            lambda out, outside: (out / "wormsym.h").symlink_to(outside / "victim.h"),
            "wormsym.h is a symbolic link to",
        ),
        (
            lambda out, outside: (out / "wormsym.h").symlink_to("../outside/victim.h"),
            "wormsym.h is a symbolic link to '../outside/victim.h': refused, nothing written",
        ),
        (
            lambda out, outside: (out / "wormsym.h").symlink_to("wormsym.c"),
            "wormsym.h is a symbolic link to 'wormsym.c': refused, nothing written",
        ),
        (lambda out, outside: (out / "wormsym.h").mkdir(), "is a folder, not a regular file"),
        (
            lambda out, outside: (out / "wormsym.h").chmod(0o444),
            "wormsym.h is read-only: nothing written",
        ),
        (lambda out, outside: os.mkfifo(out / "wormsym.h"), "is a special file"),
    ],
    ids=["absolute link", "relative link", "link inside", "folder", "read-only", "fifo"],
)
def test_export_never_writes_outside_out_and_keeps_old_outputs(
    plant, needle, tmp_path, capsys, monkeypatch
):
    # the real sources take half a minute (SymPy); the writing is what is tested here
    files = {"wormsym.c": "c", "wormsym.h": "h"}
    monkeypatch.setattr(languages, "sources", lambda lang, status=None: files)
    out, outside = tmp_path / "out", tmp_path / "outside"
    outside.mkdir()
    (outside / "victim.h").write_text("precious")
    assert main(["export", "--lang", "c", "--out", str(out), "--quiet"]) == 0
    capsys.readouterr()
    (out / "wormsym.c").write_text("old c output")  # the old outputs, to be kept
    (out / "notes.txt").write_text("unrelated")
    if (out / "wormsym.h").exists() and "read-only" not in needle:
        (out / "wormsym.h").unlink()
    plant(out, outside)
    before = _snapshot(out, outside)
    assert main(["export", "--lang", "c", "--out", str(out), "--quiet"]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1, captured.err
    assert captured.err.startswith("wormsym export: error: --out ") and needle in captured.err
    assert _snapshot(out, outside) == before  # nothing changed, inside or outside
    assert (out / "wormsym.c").read_text() == "old c output"


def test_a_link_within_out_is_refused_too(tmp_path, capsys, monkeypatch):
    """One rule for links: refused whatever they point to (never followed, never replaced)."""
    files = {"wormsym_formulas.json": "{}"}
    monkeypatch.setattr(languages, "sources", lambda lang, status=None: files)
    out = tmp_path / "out"
    out.mkdir()
    (out / "mine.json").write_text("mine")
    (out / "wormsym_formulas.json").symlink_to("mine.json")
    before = _snapshot(out)
    assert main(["export", "--lang", "json", "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "wormsym_formulas.json is a symbolic link" in err, err
    assert _snapshot(out) == before


# -- one writer, one rule set, for every kind of output ------------------------------------

#: the README's point, two values of L: a two-row sweep table and its sidecar
SWEEP = [
    "sweep", "evaluate", "--T", "10", "--f-bw", "1", "--f-fw", "1/10", "--f-u", "5",
    "--T1", "1/3", "--u1", "17/4", "--v1=-11/2", "--Tmin", "2", "--L", "31,32",
    "--workers", "1", "--quiet",
]  # fmt: skip


def _runner(capsys, argv):
    """Run a verb; a refusal (exit 2) is raised as the ParameterError it printed."""

    def run():
        rc = main(argv)
        err = capsys.readouterr().err
        if rc == 2:
            assert err.count("\n") == 1, err  # one line
            raise ParameterError(err)
        assert rc == 0, err

    return run


def _motion_kind(tmp, capsys):
    """``simulate --trajectory A/t.csv --plot B/p.png``: two files in two folders."""
    (tmp / "a").mkdir()
    (tmp / "b").mkdir()
    targets = [tmp / "a" / "t.csv", tmp / "b" / "p.png"]
    argv = ["simulate", "--model", "inchworm", "--trajectory", str(targets[0])]
    return targets, _runner(capsys, [*argv, "--plot", str(targets[1])])


def _sweep_kind(tmp, capsys):
    """``sweep --out s.csv``: the table and its sidecar ``s.csv.sweep.json``."""
    from wormsym.verbs.sweep_table import SIDECAR

    out = tmp / "s.csv"
    return [Path(str(out) + SIDECAR), out], _runner(capsys, [*SWEEP, "--out", str(out)])


def _mjcf_kind(tmp, capsys):
    """``export-model --mjcf m.xml``: MuJoCo's XML."""
    out = tmp / "m.xml"
    return [out], _runner(capsys, ["export-model", "--model", "inchworm", "--mjcf", str(out)])


def _stored_kind(tmp, capsys):
    """The stored searches file (``wormsym.verbs.stored.Store``), one entry added."""
    from wormsym.verbs.stored import Store

    store = Store(tmp / "stored.json")  # read before anything is planted (a FIFO would block)
    return [store.path], lambda: store._add("k", {"value": 1.0})


def _export_kind(tmp, capsys):
    """``export --out folder``: the files of one language (sources stubbed: no SymPy)."""
    out = tmp / "out"
    return [out / "wormsym.c", out / "wormsym.h"], _runner(
        capsys, ["export", "--lang", "c", "--out", str(out), "--quiet"]
    )


KINDS = {
    "motion files": _motion_kind,
    "sweep table": _sweep_kind,
    "export-model": _mjcf_kind,
    "stored searches": _stored_kind,
    "export folder": _export_kind,
}
#: a second run leaves a finished sweep's table as it is (nothing to add): not rewritten
ONCE = ("sweep table",)


@pytest.fixture
def kind(request, tmp_path, capsys, monkeypatch):
    files = {"wormsym.c": "c", "wormsym.h": "h"}
    monkeypatch.setattr(languages, "sources", lambda lang, status=None: files)
    (tmp_path / "w").mkdir()
    (tmp_path / "outside").mkdir()
    (tmp_path / "outside" / "victim").write_text("precious")
    targets, run = KINDS[request.param](tmp_path / "w", capsys)
    return tmp_path, targets, run, request.param not in ONCE


def _temporaries(root):
    return [p for p in Path(root).rglob("*") if p.name.startswith(TEMP_PREFIX)]


PLANTS = {
    "link outside": (lambda t, root: t.symlink_to(root / "outside" / "victim"), "symbolic link"),
    "link inside": (lambda t, root: t.symlink_to(t.parent / "mine"), "symbolic link"),
    "dangling link": (lambda t, root: t.symlink_to("nowhere"), "symbolic link"),
    "folder": (lambda t, root: t.mkdir(), "is a folder, not a regular file"),
    "fifo": (lambda t, root: os.mkfifo(t), "is a special file"),
    "read-only": (lambda t, root: t.chmod(0o444), "is read-only"),
}


@pytest.mark.parametrize("kind", KINDS, indirect=True)
@pytest.mark.parametrize("plant", PLANTS)
@pytest.mark.parametrize("where", ["first", "last"])
def test_every_output_refuses_the_same_targets(kind, plant, where):
    """Links (whatever they point to), folders, special and read-only files: refused,
    one line naming the target, and nothing changes anywhere -- for every kind of output."""
    root, targets, run, _ = kind
    run()  # the old outputs
    target = targets[0] if where == "first" else targets[-1]
    (target.parent / "mine").write_text("mine")
    make, needle = PLANTS[plant]
    if plant != "read-only":
        target.unlink()
    make(target, root)
    before = _snapshot(root)
    with pytest.raises(ParameterError, match=needle) as exc:
        run()
    assert target.name in str(exc.value)
    assert _snapshot(root) == before  # the other outputs too: all or nothing


@pytest.mark.parametrize("kind", KINDS, indirect=True)
def test_every_output_is_a_new_file_with_the_umasks_mode(kind):
    """Written, rewritten: a new inode each time (never in place), mode 0o666 & ~umask, no
    temporary file left."""
    root, targets, run, rewrites = kind
    old = os.umask(0o027)
    try:
        run()
        assert all((t.stat().st_mode & 0o777) == 0o640 for t in targets)
        if rewrites:
            inodes = [t.stat().st_ino for t in targets]
            for t in targets:
                t.chmod(0o600)  # an old file's mode is not carried over
            run()
            assert all((t.stat().st_mode & 0o777) == 0o640 for t in targets)
            assert all(t.stat().st_ino != i for t, i in zip(targets, inodes, strict=True))
    finally:
        os.umask(old)
    assert _temporaries(root) == []


@pytest.mark.parametrize("kind", KINDS, indirect=True)
def test_a_failure_in_the_middle_of_a_commit_rolls_back(kind, monkeypatch):
    """The last rename fails: the ones done are undone (the old outputs back, or none where
    there were none), nothing is written, no temporary."""
    root, targets, run, rewrites = kind
    if rewrites:
        run()  # the old outputs, to be restored
    real = os.replace
    renamed = []

    def flaky(src, dst):
        if Path(dst) == targets[-1]:
            raise OSError(28, "No space left on device")
        renamed.append(Path(dst))
        return real(src, dst)

    before = _snapshot(root)
    monkeypatch.setattr(os, "replace", flaky)
    with pytest.raises(ParameterError, match=r"No space left on device\): nothing written"):
        run()
    monkeypatch.setattr(os, "replace", real)
    assert renamed[: len(targets) - 1] == targets[:-1]  # done, then undone
    assert _snapshot(root) == before and _temporaries(root) == []


def test_files_in_different_folders_are_committed_together(tmp_path, monkeypatch):
    """An OutputTransaction over paths: old files restored in every folder on a failure."""
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    (a / "x.txt").write_text("old x")
    (b / "y.txt").write_text("old y")
    before = _snapshot(tmp_path)
    real = os.replace
    monkeypatch.setattr(
        os, "replace", lambda s, d: _raise(OSError(5, "I/O")) if Path(d).name == "z" else real(s, d)
    )
    with pytest.raises(
        ParameterError,
        match=r"^--z '.*z'( \(\d+ characters\))?: cannot write z \(I/O\): nothing written$",
    ):
        with OutputTransaction() as tx:
            tx.write(a / "x.txt", "new x", "--x")
            tx.write(b / "y.txt", b"new y", "--y")
            tx.write(b / "z", lambda tmp: Path(tmp).write_text("z"), "--z")
    monkeypatch.setattr(os, "replace", real)
    assert _snapshot(tmp_path) == before
    # the checks of the commit hold for targets given by path too (a link planted late)
    with pytest.raises(
        ParameterError, match=r"^--y '.*y.txt'( \(\d+ characters\))?: y.txt is a symbolic link"
    ):
        with OutputTransaction() as tx:
            tx.write(a / "x.txt", "new x", "--x")
            tx.write(b / "y.txt", "new y", "--y")
            (b / "y.txt").unlink()
            (b / "y.txt").symlink_to(a / "x.txt")
    assert (a / "x.txt").read_text() == "old x" and _temporaries(tmp_path) == []
    tx = OutputTransaction()
    tx.write(a / "x.txt", "1")
    with pytest.raises(ValueError, match="staged twice"):
        tx.write(str(a / "." / "x.txt"), "2")
    tx.abort()
    assert _temporaries(tmp_path) == []


def _raise(exc):
    raise exc


def test_check_target_is_the_commits_rule_before_any_work(tmp_path):
    """check_target (run by the verbs before the work) refuses what the commit refuses."""
    (tmp_path / "f").write_text("f")
    check_target(tmp_path / "f", "--x")  # a writable file: fine
    check_target(tmp_path / "new", "--x")  # nothing there: fine
    for plant, needle in PLANTS.items():
        target = tmp_path / plant.replace(" ", "-")
        if plant == "read-only":
            target.write_text("r")
        PLANTS[plant][0](target, tmp_path)
        with pytest.raises(ParameterError, match=needle[1]) as exc:
            check_target(target, "--x")
        assert str(exc.value).startswith(f"--x {shorten(repr(str(target)))}: {target.name} ")


# -- no module writes a file but through the one writer -------------------------------------

PACKAGE = Path(__file__).resolve().parents[2] / "wormsym"
#: methods that write a file whatever their receiver, and module functions that do
WRITE_METHODS = {"write_text", "write_bytes", "savefig", "write_table", "to_csv", "to_parquet"}
WRITE_FUNCTIONS = {
    ("os", "replace"), ("os", "rename"), ("os", "link"), ("os", "symlink"), ("os", "mkfifo"),
    ("shutil", "copy"), ("shutil", "copy2"), ("shutil", "copyfile"), ("shutil", "copytree"),
    ("shutil", "move"), ("tempfile", "mkstemp"), ("tempfile", "NamedTemporaryFile"),
}  # fmt: skip
#: the writers that do not go through the transaction, and why (module, function or None)
ALLOWED = {
    ("wormsym/verbs/outdir.py", None): "the one writer itself",
    ("wormsym/verbs/book.py", None): "the book build's own folder (book/_build: its stamps, "
    "timings, notebooks and MathJax copy), rebuilt by every `wormsym book`",
    ("wormsym/design.py", "write_paper_model"): "the developer's generator of the committed "
    "model file; the pipeline layer cannot import the app",
    ("wormsym/display/drawing.py", "save_figure"): "writes the path it is given: the staged "
    "temporary file of outputs.write_motion_outputs",
    ("wormsym/display/drawing.py", "animate_motion"): "writes the path it is given, as save_figure",
}


def _writes(source: str, module: str = "<test>") -> list[str]:
    """Each call in ``source`` that writes a file other than through the transaction.

    Allowed: the :data:`ALLOWED` modules and functions; the transaction's own methods
    (``tx.write_text``, ...); a writer handed a staged temporary file, i.e. a call whose
    destination is the parameter ``tmp`` of an enclosing function or ``tx.path(...)``;
    the null device (``os.open(os.devnull, ...)``).
    """
    found: list[str] = []

    def staged(arg: ast.expr, params: set[str]) -> bool:
        if isinstance(arg, ast.Name):
            return arg.id == "tmp" and "tmp" in params
        return (
            isinstance(arg, ast.Call)
            and isinstance(arg.func, ast.Attribute)
            and arg.func.attr == "path"
            and isinstance(arg.func.value, ast.Name)
            and arg.func.value.id == "tx"
        )

    def writes(call: ast.Call) -> bool:
        f = call.func
        if isinstance(f, ast.Name) and f.id == "open":
            mode = call.args[1] if len(call.args) > 1 else None
            mode = next((k.value for k in call.keywords if k.arg == "mode"), mode)
            return isinstance(mode, ast.Constant) and any(c in str(mode.value) for c in "wax+")
        if not isinstance(f, ast.Attribute):
            return False
        if isinstance(f.value, ast.Name) and (f.value.id, f.attr) in WRITE_FUNCTIONS:
            return True
        if isinstance(f.value, ast.Name) and f.value.id == "os" and f.attr == "open":
            flags = ast.dump(call.args[1]) if len(call.args) > 1 else ""
            to_null = ast.dump(call.args[0]) == ast.dump(ast.parse("os.devnull").body[0].value)
            return any(w in flags for w in ("O_WRONLY", "O_RDWR", "O_CREAT")) and not to_null
        return f.attr in WRITE_METHODS and not (
            isinstance(f.value, ast.Name) and f.value.id == "tx"
        )

    def visit(node: ast.AST, func: str | None, params: set[str]) -> None:
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda):
            args = node.args
            params = params | {a.arg for a in [*args.posonlyargs, *args.args, *args.kwonlyargs]}
            if not isinstance(node, ast.Lambda) and func is None:
                func = node.name
        if isinstance(node, ast.Call) and writes(node):
            if (module, None) not in ALLOWED and (module, func) not in ALLOWED:
                if not any(staged(a, params) for a in node.args):
                    found.append(f"{module}:{node.lineno}: {ast.unparse(node)[:80]}")
        for child in ast.iter_child_nodes(node):
            visit(child, func, params)

    visit(ast.parse(source), None, set())
    return found


def test_no_module_writes_a_file_but_through_the_one_writer():
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        module = path.relative_to(PACKAGE.parent).as_posix()
        found += _writes(path.read_text(encoding="utf-8"), module)
    assert found == [], "write through wormsym.verbs.outdir (OutputTransaction, write_file):\n" + (
        "\n".join(found)
    )
    for (module, func), why in ALLOWED.items():  # the allow-list names what exists
        text = (PACKAGE.parent / module).read_text(encoding="utf-8")
        assert why and (func is None or f"def {func}(" in text), (module, func)


def test_the_scan_sees_every_way_of_writing():
    """The scan is not blind: each way of writing is found, the allowed ones are not."""
    bad = """
import os, shutil
def f(p, q, fig, tx):
    Path(p).write_text("x")
    p.write_bytes(b"x")
    open(p, "w")
    open(p, mode="ab")
    fig.savefig(p)
    os.replace(p, q)
    shutil.copy2(p, q)
    os.open(p, os.O_WRONLY | os.O_CREAT)
    pq.write_table(t, p)
"""
    assert len(_writes(bad)) == 9
    good = """
def w(fig, tx, tmp):
    open(tmp, "w")
    fig.savefig(tmp)
    pq.write_table(t, tmp)
    fig.savefig(tx.path("a.png"))
    tx.write_text("a", "x")
    open(p)
    open(p, "rb")
    os.open(os.devnull, os.O_WRONLY)
    tmp_dir.replace("a", "b")
g = lambda tmp: open(tmp, "w")
"""
    assert _writes(good) == []
    assert len(_writes("def w(p):\n    open(tmp, 'w')\n")) == 1  # ``tmp`` must be a parameter


# -- the rollback keeps every old file (review findings) -----------------------------------


def _two_outputs(tmp_path, first_name):
    (tmp_path / first_name).write_text("USER DATA")
    (tmp_path / "b.txt").write_text("old b")
    tx = OutputTransaction(tmp_path, "--out")
    tx.write_text(first_name, "new first")
    tx.write_text("b.txt", "new b")
    return tx


def _fail_second_replace(monkeypatch, exc):
    real = os.replace
    calls = []

    def replace(src, dst, *a, **k):
        if ".wormsym-tmp-" in os.fspath(src) and "-old-" not in os.fspath(src):
            calls.append(dst)
            if len(calls) == 2:
                raise exc
        return real(src, dst, *a, **k)

    monkeypatch.setattr(os, "replace", replace)


@pytest.mark.parametrize("name", ["a.txt", "a" * 240 + ".txt"], ids=["short", "240 bytes"])
def test_a_failed_commit_restores_an_old_file_with_a_long_name(tmp_path, monkeypatch, name):
    tx = _two_outputs(tmp_path, name)
    _fail_second_replace(monkeypatch, OSError(28, "No space left on device"))
    with pytest.raises(ParameterError, match="nothing written"):
        tx.commit()
    assert (tmp_path / name).read_text() == "USER DATA"
    assert (tmp_path / "b.txt").read_text() == "old b"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([name, "b.txt"])


def test_without_hard_links_a_failed_commit_never_deletes_an_old_file(tmp_path, monkeypatch):
    tx = _two_outputs(tmp_path, "a.txt")
    monkeypatch.setattr(os, "link", lambda *a, **k: (_ for _ in ()).throw(OSError(1, "no")))
    _fail_second_replace(monkeypatch, OSError(28, "No space left on device"))
    with pytest.raises(ParameterError, match=r"a\.txt already replaced \(no backup"):
        tx.commit()
    assert (tmp_path / "a.txt").read_text() == "new first"  # replaced, not deleted
    assert (tmp_path / "b.txt").read_text() == "old b"


def test_an_interrupt_during_the_commit_undoes_the_renames(tmp_path, monkeypatch):
    tx = _two_outputs(tmp_path, "a.txt")
    _fail_second_replace(monkeypatch, KeyboardInterrupt())
    with pytest.raises(KeyboardInterrupt):
        tx.commit()
    assert (tmp_path / "a.txt").read_text() == "USER DATA"
    assert (tmp_path / "b.txt").read_text() == "old b"


def test_a_temporary_name_never_cuts_a_character():
    from wormsym.verbs.outdir import NAME_MAX, TEMP_PREFIX, temp_tail

    for name in ("é" * 121 + ".parquet", "€" * 90 + ".csv", "a" * 250 + ".png"):
        for extra in (0, 8):
            tail = temp_tail(name, extra)
            tail.encode("utf-8")  # no lone surrogate
            assert name.endswith(tail)
            assert len(os.fsencode(TEMP_PREFIX)) + 9 + extra + len(os.fsencode(tail)) <= NAME_MAX


def test_a_signal_while_a_temporary_file_is_made_leaves_none(tmp_path, monkeypatch):
    """A SIGTERM whose handler raises right after the temporary file is created (here sent
    from inside ``os.close``, the step after the creation; another thread's signal runs the
    handler in the main thread at any bytecode) leaves no ``.wormsym-tmp-*``: the file is
    registered before it is created, so the transaction's abort removes it (a signalled
    ``sweep`` once left one on a loaded machine)."""
    import signal

    from wormsym.verbs import outdir

    class TermError(Exception):
        pass

    def on_term(signum, frame):
        raise TermError

    real_close = os.close

    def close_and_signal(fd):
        real_close(fd)
        os.kill(os.getpid(), signal.SIGTERM)
        for _ in range(1000):  # the handler runs here
            pass

    old = signal.signal(signal.SIGTERM, on_term)
    try:
        monkeypatch.setattr(outdir.os, "close", close_and_signal)
        with pytest.raises(TermError), OutputTransaction(tmp_path) as tx:
            tx.path("table.csv")
    finally:
        monkeypatch.undo()
        signal.signal(signal.SIGTERM, old)
    assert sorted(p.name for p in tmp_path.iterdir()) == []
