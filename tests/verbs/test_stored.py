"""Stored searches (``wormsym.verbs.stored``): answers read back are the live answers.

The expected values come from ``wormsym.optimize.core.optimize`` run live at the same
inputs, never from the store; a store written by other sources, an entry whose gait no
longer gives its value, and a stored failure are each checked; bad files give one error
naming the file and the condition.
"""

import json
from pathlib import Path

import pytest

from wormsym.model.params import ParameterError
from wormsym.optimize import Problem
from wormsym.optimize.core import optimize
from wormsym.paper.reproduce import PAPER
from wormsym.verbs import stored
from wormsym.verbs.stored import Store, StoreError, source_hash

ROOT = Path(__file__).resolve().parents[2]
COMMITTED = ROOT / "derivations" / "stored-searches.json"
ENERGY = Problem("energy", "equal", PAPER.replace(L=45.0))  # the relay's closed form: ms
SPEED = Problem("speed", "equal", PAPER.replace(L=45.0))


def _answer(res) -> dict:
    d = res.as_json()
    d.pop("seconds")
    return d


@pytest.mark.parametrize("problem", [ENERGY, SPEED], ids=["energy", "speed"])
def test_stored_answer_is_the_live_answer(tmp_path, problem):
    live = _answer(optimize(problem, fast=True, paper=False))
    path = tmp_path / "s.json"
    first = Store(path)
    assert _answer(first.optimize(problem, fast=True, paper=False)) == live
    assert (first.searched, first.reused) == (1, 0)
    again = Store(path)  # read back from the file
    assert len(again) == 1
    assert _answer(again.optimize(problem, fast=True, paper=False)) == live
    assert (again.searched, again.reused) == (0, 1)
    # other inputs are other entries
    again.optimize(problem.replace(L=44.0), fast=True, paper=False)
    assert (again.searched, len(again)) == (1, 2)
    if problem.problem == "energy":  # another cost is another entry too
        again.optimize(problem.replace(cost="positive", L=1.0), fast=True, paper=False)
        again.optimize(problem.replace(L=1.0), fast=True, paper=False)
        assert (again.searched, len(again)) == (3, 4)
    assert [p.name for p in tmp_path.iterdir()] == ["s.json"]  # no temporary file left


def test_a_file_of_other_sources_is_searched_again(tmp_path):
    path = tmp_path / "s.json"
    Store(path).optimize(ENERGY, fast=True, paper=False)
    data = json.loads(path.read_text())
    assert data["source"] == source_hash()
    data["source"] = "0" * 64
    path.write_text(json.dumps(data))
    old = Store(path)
    assert len(old) == 0 and not old.current
    old.optimize(ENERGY, fast=True, paper=False)
    assert old.searched == 1 and old.current
    assert json.loads(path.read_text())["source"] == source_hash()


def test_an_entry_that_no_longer_gives_its_value_is_searched_again(tmp_path, capsys):
    path = tmp_path / "s.json"
    live = _answer(optimize(ENERGY, fast=True, paper=False))
    Store(path).optimize(ENERGY, fast=True, paper=False)
    data = json.loads(path.read_text())
    (e,) = data["entries"]
    good = json.dumps(data)
    e["best"]["segments"][0][1] *= 0.999  # a gait that is not the one the search found
    path.write_text(json.dumps(data))
    st = Store(path)
    assert _answer(st.optimize(ENERGY, fast=True, paper=False)) == live
    assert (st.searched, st.reused) == (1, 0)
    assert "not periodic" in capsys.readouterr().err  # the tampered gait, re-simulated
    data = json.loads(good)
    data["entries"][0]["value"] *= 1 + 1e-9  # a value its gait does not give
    path.write_text(json.dumps(data))
    st = Store(path)
    assert _answer(st.optimize(ENERGY, fast=True, paper=False)) == live
    assert st.searched == 1
    assert "stored; searching again" in capsys.readouterr().err


def test_a_stored_failure_raises_the_live_error(tmp_path):
    beyond = Problem("energy", "equal", PAPER.replace(L=64.0))  # past the relay's reach
    with pytest.raises(ParameterError) as live:
        optimize(beyond, fast=True, paper=False)
    path = tmp_path / "s.json"
    with pytest.raises(ParameterError):
        Store(path).optimize(beyond, fast=True, paper=False)
    st = Store(path)
    with pytest.raises(ParameterError) as back:
        st.optimize(beyond, fast=True, paper=False)
    assert str(back.value) == str(live.value) and st.searched == 0


@pytest.mark.parametrize(
    "text, words",
    [
        ("{not json", "not a JSON store"),
        ('{"format": "something else"}', "not a store of searches"),
        (None, "a list"),  # a current store whose entries are not a list
    ],
)
def test_a_bad_file_is_one_clear_error(tmp_path, text, words):
    if text is None:  # the source hash of the package as it is now, not at collection
        text = json.dumps({"format": stored.FORMAT, "source": source_hash(), "entries": 3})
    path = tmp_path / "s.json"
    path.write_text(text)
    with pytest.raises(StoreError, match=words) as e:
        Store(path)
    assert str(path) in str(e.value)


def test_a_file_beyond_the_size_limit_is_not_read(tmp_path, monkeypatch):
    path = tmp_path / "s.json"
    path.write_text(" " * 100)
    monkeypatch.setattr(stored, "MAX_BYTES", 99)
    with pytest.raises(StoreError, match="more than a store's 99"):
        Store(path)


def test_source_hash_follows_every_file_of_the_searched_packages(tmp_path):
    for pkg in stored.PACKAGES:
        (tmp_path / pkg).mkdir()
        (tmp_path / pkg / "a.py").write_text("x = 1\n")
    (tmp_path / "app").mkdir()
    h0 = source_hash(tmp_path)
    (tmp_path / "app" / "b.py").write_text("y = 2\n")  # not a package the search runs
    (tmp_path / "optimize" / "__pycache__").mkdir()
    (tmp_path / "optimize" / "__pycache__" / "a.pyc").write_bytes(b"\0")
    assert source_hash(tmp_path) == h0
    (tmp_path / "optimize" / "a.py").write_text("x = 2\n")
    assert source_hash(tmp_path) != h0


def test_the_committed_store_belongs_to_the_current_sources():
    st = Store(COMMITTED)
    assert st.current, (
        f"{COMMITTED.relative_to(ROOT)} was written by other sources of the search: "
        "`wormsym book` runs its searches again and rewrites it (commit the file)"
    )
    assert len(st) >= 40  # every search of the optimality chapter
