"""Output folders: one rule for export and reproduce, checked before any work."""

import os

import pytest

from wormsym.app.outdir import output_folder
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
