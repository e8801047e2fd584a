"""wormsym.optimize.command: ``wormsym optimize`` -- JSON output and one-line errors."""

from __future__ import annotations

import json

import pytest

from wormsym.app.cli import main
from wormsym.model.params import ParameterError
from wormsym.optimize import optimize


def test_cli_json_and_errors(capsys):
    rc = main(
        [
            "optimize",
            "--problem",
            "energy",
            "--T",
            "10",
            "--f-bw",
            "1",
            "--f-fw",
            "1/10",
            "--f-u",
            "5",
            "--L",
            "30",
            "--json",
            "--fast",
        ]
    )
    assert rc == 0
    j = json.loads(capsys.readouterr().out)
    for k in (
        "problem",
        "value",
        "bound",
        "gap",
        "segments",
        "x1_dot0",
        "x2_dot0",
        "E",
        "X",
        "V",
        "P_u",
        "paper_class_value",
        "method",
    ):
        assert k in j
    for bad in (
        ["--L", "100"],
        ["--L", "-1"],
        ["--f-fw", "2"],
        ["--f-u", "1/2"],
        ["--L", "1e400"],
        ["--T", "abc"],
        ["--L", "64"],
    ):
        args = {"--T": "10", "--f-bw": "1", "--f-fw": "1/10", "--f-u": "5", "--L": "30"}
        args[bad[0]] = bad[1]
        argv = ["optimize", "--problem", "speed", "--fast"] + [x for kv in args.items() for x in kv]
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        errors = [e for e in err if "error" in e]  # progress lines may precede a search failure
        assert len(errors) == 1 and errors[0] == err[-1] and "Traceback" not in "".join(err)
    with pytest.raises(ParameterError):
        optimize("speed", T=10, f_bw=1, f_fw=0.1, f_u=5, L=1e3)
