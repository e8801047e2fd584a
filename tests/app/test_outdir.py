"""Output folders: one rule for export and reproduce, checked before any work."""

import os
from pathlib import Path

import pytest

from wormsym.app.cli import main
from wormsym.app.outdir import OutputTransaction, _umask, output_folder
from wormsym.export import languages
from wormsym.model.params import ParameterError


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
