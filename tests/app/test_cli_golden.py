"""Every verb's output at fixed inputs, compared with the committed record.

A refactor of the command line (where options are declared, how the constants travel,
which route flag selects what) must leave what a user reads unchanged. Each case runs
``wormsym VERB ...`` in this process and compares its standard output with
``tests/app/golden/NAME.out``. JSON outputs are compared as data: floats to 12
significant digits (the last bits of solver round-off are not the contract) and the
wall-time keys (``seconds``) dropped. Text outputs are compared line by line.

To re-record after a deliberate change of output: ``WORMSYM_GOLDEN_WRITE=1 pytest
tests/app/test_cli_golden.py`` and review the diff of ``tests/app/golden/`` like code.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from pathlib import Path

import pytest

from wormsym.app.cli import main

GOLDEN = Path(__file__).with_name("golden")
PAPER = ["--T", "10", "--f-bw", "1", "--f-fw", "1/10", "--f-u", "5"]
POINT = [*PAPER, "--L", "32.261", "--T1", "1/3", "--u1", "17/4", "--v1", "-11/2", "--Tmin", "9/4"]
SIM = [
    *PAPER,
    "--L",
    "28",
    "--T1",
    "10/33",
    "--u1",
    "15/4",
    "--v1",
    "-655/132",
    "--Tmin",
    "459/220",
]
#: the evaluate guide's point of one's own (f_fw = 0.2, f_u = 4): u1, v1 and Tmin violated
OWN = ["--T", "10", "--f-bw", "1", "--f-fw", "0.2", "--f-u", "4", "--L", "30", "--T1", "1/3"]
OWN += ["--u1", "9", "--v1", "-6", "--Tmin", "9/4"]
WALL_TIME_KEYS = {"seconds"}

#: name -> (argv, is the output JSON)
CASES: dict[str, tuple[list[str], bool]] = {
    "evaluate": (["evaluate", *POINT], False),
    "evaluate_json": (["evaluate", *POINT, "--json"], True),
    "evaluate_exact_json": (["evaluate", *POINT, "--exact", "--json"], True),
    "evaluate_ranges": (["evaluate", *OWN, "--ranges"], False),
    "evaluate_ranges_json": (["evaluate", *OWN, "--ranges", "--json"], True),
    "simulate": (["simulate", *SIM], False),
    "simulate_json": (["simulate", *SIM, "--json"], True),
    "simulate_constant_json": (["simulate", *SIM, "--design", "constant", "--json"], True),
    "simulate_ivp_json": (["simulate", *SIM, "--route", "ivp", "--json"], True),
    "simulate_model_inchworm_json": (["simulate", "--model", "inchworm", "--json"], True),
    "simulate_model_paper_exact_json": (
        ["simulate", "--model", "paper", "--exact", "--json"],
        True,
    ),
    "simulate_model_wave5_json": (["simulate", "--model", "wave-5", "--json"], True),
    "simulate_model_three_ivp_json": (
        ["simulate", "--model", "three-piece", "--route", "ivp", "--periods", "2", "--json"],
        True,
    ),
    "simulate_model_two_anchor_json": (
        ["simulate", "--model", "two-anchor", "--route", "rational", "--json"],
        True,
    ),
    "simulate_model_capsule_ivp_json": (
        ["simulate", "--model", "capsule", "--route", "ivp", "--periods", "2", "--json"],
        True,
    ),
    "models": (["models"], False),
    "models_schema": (["models", "--schema"], True),
    "models_json": (["models", "--json"], True),
    "models_show_inchworm": (["models", "--show", "inchworm"], False),
    "export_model_inchworm_json": (
        ["export-model", "--model", "inchworm", "--mjcf", "inchworm.xml", "--json"],
        True,
    ),
    "optimize_energy_json": (
        ["optimize", "--problem", "energy", *PAPER, "--L", "45", "--fast", "--quiet", "--json"],
        True,
    ),
    "optimize_speed_json": (
        ["optimize", "--problem", "speed", *PAPER, "--L", "20", "--fast", "--quiet", "--json"],
        True,
    ),
    "optimize_speed_at_most_json": (
        ["optimize", "--problem", "speed", "--excursion", "at-most", *PAPER, "--L", "7.5"]
        + ["--fast", "--quiet", "--json"],
        True,
    ),
    "optimize_model_inchworm_json": (
        ["optimize", "--model", "inchworm", "--problem", "energy", "--L", "1", "--fast"]
        + ["--quiet", "--json"],
        True,
    ),
}


#: a round-off figure quoted inside a text (``4.9e-17``): its digits are the machine's
_ROUND_OFF = re.compile(r"\b\d(?:\.\d+)?e-(?:1[3-9]|[2-9]\d)\b")


def _round(x: object) -> object:
    if isinstance(x, str):
        return _ROUND_OFF.sub("<round-off>", x)
    if isinstance(x, float):
        return float(f"{x:.12g}")
    if isinstance(x, list):
        return [_round(v) for v in x]
    if isinstance(x, dict):
        return {k: _round(v) for k, v in x.items() if k not in WALL_TIME_KEYS}
    return x


def _normal(text: str, is_json: bool) -> str:
    if not is_json:
        return text
    return json.dumps(_round(json.loads(text)), indent=1, sort_keys=False) + "\n"


def _check(name: str, got: str) -> None:
    path = GOLDEN / f"{name}.out"
    if os.environ.get("WORMSYM_GOLDEN_WRITE"):
        path.write_text(got)
        return
    assert path.exists(), f"no record {path}; run with WORMSYM_GOLDEN_WRITE=1 to make it"
    want = path.read_text()
    assert got == want, f"wormsym output changed for {name!r} (record {path})"


#: records whose command takes seconds: in the full suite only (``-m slow``)
SLOW_CASES = {"optimize_speed_at_most_json"}


@pytest.mark.parametrize(
    "name",
    [pytest.param(n, marks=pytest.mark.slow) if n in SLOW_CASES else n for n in sorted(CASES)],
)
def test_verb_output_matches_the_record(name, capsys, tmp_path, monkeypatch):
    argv, is_json = CASES[name]
    monkeypatch.chdir(tmp_path)  # a verb that writes a file writes it here (relative paths)
    assert main(argv) == 0
    _check(name, _normal(capsys.readouterr().out, is_json))


@pytest.mark.slow
def test_export_files_match_the_record(tmp_path, capsys):
    """``export --lang json`` and ``--lang python``: the written files' SHA-256."""
    lines = []
    for lang in ("json", "python"):
        out = tmp_path / lang
        assert main(["export", "--lang", lang, "--out", str(out)]) == 0
        for f in sorted(p for p in out.rglob("*") if p.is_file()):
            digest = hashlib.sha256(f.read_bytes()).hexdigest()
            lines.append(f"{lang}/{f.relative_to(out).as_posix()} {digest}")
    capsys.readouterr()
    _check("export_files", "\n".join(lines) + "\n")


@pytest.mark.slow
def test_derive_output_matches_the_record(capsys):
    """``derive``: every derived result and the register, as text."""
    assert main(["derive"]) == 0
    _check("derive", capsys.readouterr().out)


@pytest.mark.slow
def test_export_json_output_matches_the_record(tmp_path, monkeypatch, capsys):
    """``export --lang json --json``: the files written, as data (relative paths)."""
    monkeypatch.chdir(tmp_path)
    assert main(["export", "--lang", "json", "--out", "out", "--json", "--quiet"]) == 0
    _check("export_json", _normal(capsys.readouterr().out, True))


@pytest.mark.slow
def test_derive_json_output_matches_the_record(capsys):
    """``derive --json``: every derived result (SymPy and LaTeX text) and the register."""
    assert main(["derive", "--json", "--quiet"]) == 0
    _check("derive_json", _normal(capsys.readouterr().out, True))


@pytest.mark.slow
def test_reproduce_json_output_matches_the_record(tmp_path, monkeypatch, capsys):
    """``reproduce --json``: the files written and the results table (relative paths)."""
    monkeypatch.chdir(tmp_path)
    assert main(["reproduce", "--out", "out", "--json"]) == 0
    _check("reproduce_json", _normal(capsys.readouterr().out, True))
