"""The command line: derive, evaluate, and clean errors (exit 2, no traceback)."""

import json
import subprocess
import sys

import pytest

from wormsym.cli import main

ARGS = [
    "--T",
    "10",
    "--f-bw",
    "1",
    "--f-fw",
    "1/10",
    "--f-u",
    "5",
    "--L",
    "32.261",
    "--T1",
    "1/3",
    "--u1",
    "5",
    "--v1",
    "-7",
    "--Tmin",
    "2",
]


def test_derive_prints_results_and_register(capsys):
    assert main(["derive"]) == 0
    out = capsys.readouterr().out
    assert "T2 (eqn_T2): T*(f_bw - f_fw)/(2*(f_bw + f_fw))" in out
    assert "eqn_bound_final_v" in out and "erratum" in out
    assert "h(T1, u1, v1, Tmin)" in out


def test_evaluate_json_keys(capsys):
    assert main(["evaluate", *ARGS, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    for k in ("T2", "T3", "c1", "c2", "c3", "h", "X", "V", "W_const"):
        assert isinstance(d[k], float)
    # T2 = T (f_bw - f_fw) / (2 (f_bw + f_fw)) at these numbers, by hand: 10*0.9/2.2
    assert d["T2"] == pytest.approx(10 * 0.9 / 2.2, rel=1e-15)
    assert d["c1"] == pytest.approx(2.0, rel=1e-15)  # -(u1 + v1)


def test_evaluate_table(capsys):
    assert main(["evaluate", *ARGS, "--exact"]) == 0
    out = capsys.readouterr().out
    assert "T2" in out and "(= 45/11)" in out
    assert main(["evaluate", *ARGS]) == 0
    out = capsys.readouterr().out
    assert "4.09090909090909" in out


def test_evaluate_numeric_equals_exact(capsys):
    assert main(["evaluate", *ARGS, "--json", "--exact"]) == 0
    ex = json.loads(capsys.readouterr().out)
    assert main(["evaluate", *ARGS, "--json"]) == 0
    nu = json.loads(capsys.readouterr().out)
    assert ex.keys() == nu.keys()
    for k in ex:
        assert nu[k] == pytest.approx(ex[k], rel=1e-12, abs=1e-12), k


@pytest.mark.parametrize(
    "change, needle",
    [
        (["--T1", "abc"], "T1 must be a number"),
        (["--v1", "-1"], "eqn_bound_final_v"),
        (["--f-fw", "3"], "f_bw >= f_fw"),
        (["--T", "nan"], "T must be finite"),
    ],
)
def test_evaluate_errors_are_one_line(change, needle):
    args = list(ARGS)
    i = args.index(change[0])
    args[i + 1] = change[1]
    r = subprocess.run(
        [sys.executable, "-m", "wormsym", "evaluate", *args], capture_output=True, text=True
    )
    assert r.returncode == 2
    assert needle in r.stderr
    assert "Traceback" not in r.stderr


SIM = [
    "--T",
    "10",
    "--f-bw",
    "1",
    "--f-fw",
    "1/10",
    "--f-u",
    "5",
    "--L",
    "10",
    "--T1",
    "10/33",
    "--u1",
    "15/4",
    "--v1",
    "-655/132",
    "--Tmin",
    "459/220",
]


@pytest.mark.parametrize("method", ["exact", "ivp"])
def test_simulate_json(capsys, method):
    assert main(["simulate", *SIM, "--json", "--method", method]) == 0
    d = json.loads(capsys.readouterr().out)
    for k in (
        "E",
        "X",
        "V",
        "W",
        "actuator_work",
        "dissipation",
        "period_error",
        "t_dmin",
        "t_dmax",
        "modes",
    ):
        assert k in d
    assert [m["case"] for m in d["modes"]] == [1, 2, 3, 4, 5, 6]
    assert d["W"] == pytest.approx(d["actuator_work"] / 2, rel=1e-12)
    assert d["period_error"] < 1e-8
    # t_dmin = T1 + Tmin = 10/33 + 459/220
    assert d["t_dmin"] == pytest.approx(10 / 33 + 459 / 220, rel=1e-9)


def test_simulate_piece_out_of_band_is_an_error():
    args = list(SIM)
    args[args.index("--f-u") + 1] = "2"
    r = subprocess.run(
        [sys.executable, "-m", "wormsym", "simulate", *args], capture_output=True, text=True
    )
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "eqn_bound" in r.stderr or "outside [f_bw, f_u]" in r.stderr
