"""The command line: derive, evaluate, and clean errors (exit 2, no traceback)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from wormsym.app.cli import main
from wormsym.model import crawler
from wormsym.simulate import crawler as runner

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


@pytest.mark.slow
def test_derive_prints_results_and_register(capsys):
    assert main(["derive"]) == 0
    out = capsys.readouterr().out
    assert "T2 (eqn_T2): T*(f_bw - f_fw)/(2*(f_bw + f_fw))" in out
    assert "eqn_bound_final_v" in out and "erratum" in out
    assert "h(T1, u1, v1, Tmin)" in out
    # the bound on T1 that T3 > 0 gives, named as such (not "T1 < (T3 > 0)")
    assert "T1_max (T3 > 0 needs T1 < T1_max; eqn_bound_final_T1): T*f_fw/(f_bw + f_fw)" in out
    assert "T1 < (T3 > 0)" not in out
    _no_tracker_words(out)


def _no_tracker_words(text):
    """What the user reads names no tracker item ("issue 11") and no TODO."""
    import re

    assert not re.search(r"\bissues?\b|\btodo\b", text, re.I), re.findall(
        r".{0,40}(?:issue|todo).{0,40}", text, re.I
    )


def test_models_listing_has_no_tracker_text(capsys):
    assert main(["models"]) == 0
    out = capsys.readouterr().out
    assert "three-piece" in out and "paper" in out
    _no_tracker_words(out)


@pytest.mark.parametrize("command", ["evaluate", "simulate", "models", "export", "optimize"])
def test_help_has_no_tracker_text(capsys, command):
    assert main([command, "--help"]) == 0
    _no_tracker_words(capsys.readouterr().out)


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


#: the point of ARGS with u1, v1, Tmin moved so that L = 32.261 is attainable (E_min < L < E_max)
ARGS_ATTAINABLE = [
    *ARGS[:12],
    "--u1",
    "17/4",
    "--v1",
    "-11/2",
    "--Tmin",
    "9/4",
]
NO_GAIT_KEYS = ("W_T", "P_u", "p_H", "p_I", "lambda_L", "P_u_over_floor")
NO_GAIT = "(no gait: L outside [E_min, E_max])"


def _band(args):
    """``(L, E_min, E_max)`` at ``args`` by the exact route (not the float CLI path)."""
    from fractions import Fraction

    from wormsym.model.params import GaitParameters
    from wormsym.numeric import evaluate_exact

    kw = {args[i][2:].replace("-", "_"): Fraction(args[i + 1]) for i in range(0, len(args), 2)}
    v = evaluate_exact(GaitParameters(**kw).as_dict())
    return kw["L"], v["E_min"], v["E_max"]


@pytest.mark.parametrize("exact", [False, True])
def test_unattainable_L_is_marked_and_warned(capsys, exact):
    L, lo, hi = _band(ARGS)
    assert not lo <= L <= hi  # the paper's L = 32.261 is outside the band here
    assert main(["evaluate", *ARGS, *(["--exact"] if exact else [])]) == 0
    out, err = capsys.readouterr()
    assert err.count("\n") == 1 and err.startswith("wormsym evaluate: warning: L = 32.261 ")
    assert "[E_min, E_max]" in err and "--strict" in err
    for key in NO_GAIT_KEYS:
        assert key in err
    rows = {line.split()[0]: line for line in out.splitlines()}
    assert rows["L_attainable"].split()[1] == "False"
    for key, line in rows.items():
        assert line.endswith(NO_GAIT) == (key in NO_GAIT_KEYS), line
    # the marked value itself is unchanged: P_u as the formula gives it, below the floor
    assert float(rows["P_u"].split()[1]) == pytest.approx(0.00494179457720589, rel=1e-12)


def test_unattainable_L_json_has_warnings_and_the_same_values(capsys):
    from wormsym import numeric

    assert main(["evaluate", *ARGS, "--json"]) == 0
    out, err = capsys.readouterr()
    d = json.loads(out)
    assert err.startswith("wormsym evaluate: warning: ") and err.count("\n") == 1
    assert d.pop("warnings") == [err.removeprefix("wormsym evaluate: warning: ").strip()]
    kw = {ARGS[i][2:].replace("-", "_"): ARGS[i + 1] for i in range(0, len(ARGS), 2)}
    from fractions import Fraction

    want = numeric.evaluate_point(**{k: Fraction(v) for k, v in kw.items()})
    assert d == want  # every existing key and value as before


def test_attainable_L_has_no_warning_and_no_mark(capsys):
    L, lo, hi = _band(ARGS_ATTAINABLE)
    assert lo < L < hi
    assert main(["evaluate", *ARGS_ATTAINABLE]) == 0
    out, err = capsys.readouterr()
    assert err == "" and "no gait" not in out
    assert main(["evaluate", *ARGS_ATTAINABLE, "--json"]) == 0
    out, err = capsys.readouterr()
    d = json.loads(out)
    assert err == "" and d["warnings"] == [] and d["L_attainable"] is True
    # P_u of a gait is never below the friction floor f_fw / T = 0.01
    assert d["P_u"] >= 0.01


def test_strict_unattainable_is_still_an_error(capsys):
    assert main(["evaluate", *ARGS, "--strict"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and "cannot be met" in err


def test_evaluate_numeric_equals_exact(capsys):
    assert main(["evaluate", *ARGS, "--json", "--exact"]) == 0
    ex = json.loads(capsys.readouterr().out)
    assert main(["evaluate", *ARGS, "--json"]) == 0
    nu = json.loads(capsys.readouterr().out)
    assert ex.keys() == nu.keys()
    assert len(ex.pop("warnings")) == len(nu.pop("warnings")) == 1  # L = 32.261 unattainable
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


@pytest.mark.parametrize("route", ["double", "ivp"])
def test_simulate_json(capsys, route):
    assert main(["simulate", *SIM, "--json", "--route", route]) == 0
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


def test_simulate_piece_out_of_band_is_an_error(capsys):
    args = list(SIM)
    args[args.index("--f-u") + 1] = "2"
    rc = main(["simulate", *args])  # in-process: a subprocess re-runs the derivations
    err = capsys.readouterr().err
    assert rc == 2 and "Traceback" not in err and err.count("\n") == 1
    assert "eqn_bound" in err or "outside [f_bw, f_u]" in err


# -- the error contract on the reproducers of issue 10 (in-process; the property test in
# -- test_cli_properties.py draws many more)


def _run(argv, capsys):
    rc = main(argv)
    out, err = capsys.readouterr()
    return rc, out, err


def _one_line_error(rc, out, err, *needles):
    assert rc == 2, (rc, err)
    assert out == "" and err.count("\n") == 1 and err.endswith("\n"), err
    assert ": error: " in err and "Traceback" not in err and "internal error" not in err
    for n in needles:
        assert n in err, (n, err)


def _with(args, option, value):
    args = list(args)
    args[args.index(option) + 1] = value
    return args


@pytest.mark.parametrize(
    "argv, needles",
    [
        (["evaluate", *_with(ARGS, "--L", "1e400")], ("--L", "out of range")),
        (["evaluate", *_with(ARGS, "--L", "1e400"), "--exact"], ("--L", "out of range")),
        (["simulate", *_with(SIM, "--L", "1e400")], ("--L", "out of range")),
        (["evaluate", *_with(ARGS, "--T", "9" * 309)], ("--T", "out of range")),
        (["evaluate", *_with(ARGS, "--T", "1" * 309)], ("violated",)),
        (["evaluate", *_with(ARGS, "--u1", "-" + "9" * 400), "--exact"], ("--u1", "range")),
        (["simulate", *SIM, "--exact", "--route", "ivp"], ("contradicts --route rational",)),
        (["simulate", *SIM, "--route", "rational"], ("--route rational needs --model",)),
        (["simulate", *SIM, "--exact"], ("--route rational needs --model",)),
        (["simulate", *SIM, "--route", "float"], ("--route float was replaced by --route double",)),
        (["simulate", *SIM, "--route", "exact"], ("--route exact was replaced by --route double",)),
        (["simulate", *SIM, "--periods", "2"], ("--periods needs --model",)),
        (["evaluate", *_with(ARGS, "--f-u", "1e-400")], ("--f-u", "out of range")),
        (["evaluate", *_with(ARGS, "--L", "1e999999999")], ("--L", "out of range")),
        (["evaluate", *_with(ARGS, "--v1", "-inf")], ("--v1", "finite")),
        (["evaluate", *_with(ARGS, "--T", "١٠")], ("--T", "ASCII")),
        (["evaluate", *_with(ARGS, "--T", "1_0")], ("--T", "fraction like 9/4")),
        (["evaluate", *_with(ARGS, "--T", "10/0")], ("--T", "division by zero")),
        (["evaluate", "--T", "10"], ("required",)),
        (["evaluate", *ARGS, "--bogus"], ("unrecognized arguments: --bogus",)),
        (["evaluate", *ARGS[:-1]], ("--Tmin", "expected one argument")),
        (["evaluate", *ARGS, "--no-check"], ("--no-check needs --exact",)),
        (["simulate", *SIM, "--rtol", "0"], ("--rtol",)),
        (["book", "--jobs", "0"], ("--jobs must be an integer in [1, 16]",)),
        (["book", "--jobs", "2.5"], ("--jobs must be an integer",)),
        (["simulate", *SIM, "--rtol", "nan"], ("--rtol", "finite")),
        (["nonsense"], ("invalid choice",)),
        ([], ("required",)),
    ],
)
def test_bad_input_is_one_line(argv, needles, capsys):
    _one_line_error(*_run(argv, capsys), *needles)


def test_no_check_names_the_undefined_quantity(capsys):
    """u1 = 3/55 (outside its interval) makes X = 0, so P_u = W/(T X) has no value."""
    argv = ["evaluate", *_with(ARGS, "--u1", "3/55"), "--exact", "--no-check", "--json"]
    _one_line_error(*_run(argv, capsys), "P_u", "undefined")


def test_no_check_constant_design_at_Tmin_equal_T2(capsys):
    argv = ["simulate", *_with(SIM, "--Tmin", "45/11"), "--no-check", "--design", "constant"]
    _one_line_error(*_run(argv, capsys), "Tmin")


@pytest.mark.parametrize("command", ["export", "reproduce"])
@pytest.mark.parametrize("kind", ["file", "missing parent", "through a file", "empty", "blank"])
def test_bad_out_folder_is_one_line(command, kind, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "f").write_text("x")
    out = {
        "file": "f",
        "missing parent": "no/such/folder",
        "through a file": "f/sub",
        "empty": "",
        "blank": " ",
    }[kind]
    lang = ["--lang", "json"] if command == "export" else []
    rc, o, err = _run([command, *lang, "--out", out], capsys)
    _one_line_error(rc, o, err, "--out")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f"]  # nothing written anywhere


def test_json_never_prints_nan_or_infinity(capsys):
    """f_u = 1e300: a finite JSON object or one clean line, never NaN/Infinity."""
    argv = ["evaluate", *_with(ARGS, "--f-u", "1e300"), "--json"]
    rc, out, err = _run(argv, capsys)
    if rc == 0:
        d = json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in the JSON"))
        # nothing on stderr but the warning of an unattainable L
        assert err == "".join(f"wormsym evaluate: warning: {w}\n" for w in d["warnings"])
    else:
        _one_line_error(rc, out, err)


def test_an_internal_error_is_one_line_with_exit_1(capsys, monkeypatch):
    import wormsym.app.cli as cli

    def broken(ns):
        raise ZeroDivisionError("planted")

    monkeypatch.setattr(cli, "cmd_evaluate", broken)
    monkeypatch.delenv("WORMSYM_TRACEBACK", raising=False)
    rc, out, err = _run(["evaluate", *ARGS], capsys)
    assert rc == 1 and err.count("\n") == 1 and "internal error: ZeroDivisionError" in err
    assert "to reproduce it: wormsym evaluate --T 10 --f-bw 1 --f-fw 1/10" in err  # the command
    rc, out, err = _run(["evaluate", *ARGS[:-2], "--Tmin", "a b'c"], capsys)
    assert rc == 1 and "--Tmin 'a b'\"'\"'c'" in err  # quoted for a shell
    monkeypatch.setenv("WORMSYM_TRACEBACK", "1")
    with pytest.raises(ZeroDivisionError):
        main(["evaluate", *ARGS])


def test_a_runtime_warning_never_reaches_the_user(capsys, monkeypatch):
    import warnings

    import wormsym.app.cli as cli

    def warns(ns):
        warnings.warn("overflow encountered in multiply", RuntimeWarning, stacklevel=1)
        print("a result computed past the warning")
        return 0

    monkeypatch.setattr(cli, "cmd_evaluate", warns)
    monkeypatch.delenv("WORMSYM_TRACEBACK", raising=False)
    rc, out, err = _run(["evaluate", *ARGS], capsys)
    assert rc == 1 and "internal error: RuntimeWarning" in err and err.count("\n") == 1


def test_simulate_at_tiny_scales_is_a_result_or_one_line(capsys):
    """The README point with t -> 1e-100 t, f -> 1e-30 f (v ~ 1e-130, x ~ 1e-230)."""
    argv = [
        "simulate", "--T", "1e-99", "--f-bw", "1e-30", "--f-fw", "1e-31",
        "--f-u", "5.0000000000000004e-30", "--L", "1e-229", "--T1", "3.0303030303030305e-101",
        "--u1", "3.7500000000000005e-130", "--v1", "-4.962121212121213e-130",
        "--Tmin", "2.0863636363636364e-100", "--json",
    ]  # fmt: skip
    rc, out, err = _run(argv, capsys)
    if rc == 0:
        json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in the JSON"))
    else:
        _one_line_error(rc, out, err)


def _cli(args, capsys):
    rc = main(args)
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.parametrize(
    "args, msg",
    [
        (["--model", "no-such-model"], "no such file and no built-in model"),
        (["--model", "/nonexistent/x.toml"], "does not exist"),
        (["--model", "inchworm", "--periods", "0"], "--periods must be an integer"),
        (["--model", "inchworm", "--periods", "2.5"], "--periods must be an integer"),
        (["--model", "inchworm", "--T", "3"], "--model replaces the gait options"),
        (["--model", "inchworm", "--design", "constant"], "does not apply to --model"),
        (["--model", "inchworm", "--strict"], "does not apply to --model"),
        (["--T", "10", "--periods", "2"], "are required"),
        (["--model", "capsule", "--route", "verified", "--digits", "3"], "--digits must be"),
        (["--model", "capsule", "--route", "verified", "--digits", "1e9"], "--digits must be"),
        (["--model", "capsule", "--digits", "20"], "--digits applies to --route verified"),
        (["--T", "10", "--digits", "20"], "--digits needs --model and --route verified"),
    ],
)
def test_bad_model_options(args, msg, capsys):
    rc, out, err = _cli(["simulate", *args], capsys)
    assert rc == 2 and err.count("\n") == 1 and msg in err, err


def test_cli_model_route_verified(capsys):
    pytest.importorskip("flint", reason="python-flint (the verified extra) is not installed")
    argv = ["simulate", "--model", "spring-pair", "--route", "verified", "--digits", "12"]
    rc, out, err = _cli([*argv, "--json"], capsys)
    assert rc == 0, err
    rep = json.loads(out)
    assert rep["route"] == "verified" and rep["digits"] == 12
    assert list(rep) == [*runner.report_keys(links=True), "digits", "enclosure"]
    ball = rep["enclosure"]["X"]
    assert abs(float(ball["mid"]) - rep["X"]) <= 1e-15 and 0 < ball["rad"] < 1e-12
    rc, out, err = _cli(argv, capsys)
    assert rc == 0, err
    (line,) = [ln for ln in out.splitlines() if ln.startswith("X ")]
    assert "+/-" in line and ball["mid"][:12] in line  # the digits the ball guarantees
    # a mode the balls cannot decide: one line, exit 2 (the paper's push exactly at -f_bw)
    rc, out, err = _cli(["simulate", "--model", "paper", "--route", "verified"], capsys)
    assert rc == 2 and err.count("\n") == 1 and "does not decide whether it slides" in err


def test_cli_model_route_ivp(capsys):
    rc, out, err = _cli(["simulate", "--model", "inchworm", "--route", "ivp", "--json"], capsys)
    assert rc == 0, err
    rep = json.loads(out)
    assert rep["route"] == "ivp" and rep["N"] == 2
    assert list(rep) == list(runner.report_keys())
    # the inchworm's closed form: block 1 slides 4/5 push for 1 s against f_fw = 1/10 --
    # a = 7/10, then decelerates at 1/10: travel 7/20 + 49/20 = 2.8 per block per period
    assert rep["block_displacement"] == pytest.approx([2.8, 2.8], rel=1e-9)
    rc, out, err = _cli(
        ["simulate", "--model", "inchworm", "--route", "ivp", "--rtol", "1e-8"], capsys
    )
    assert rc == 0 and "route                    ivp" in out
    # the default route with --model: the event-driven one in doubles (--route double)
    rc, out, err = _cli(["simulate", "--model", "inchworm", "--json"], capsys)
    default = json.loads(out)
    assert default["route"] == "double"
    assert default["accuracy"].startswith("round-off")
    rc, out, err = _cli(["simulate", "--model", "inchworm", "--route", "double", "--json"], capsys)
    assert json.loads(out) == default
    rc, out, err = _cli(["simulate", "--model", "inchworm", "--exact", "--json"], capsys)
    exact = json.loads(out)
    rc, out, err = _cli(
        ["simulate", "--model", "inchworm", "--route", "rational", "--json"], capsys
    )
    assert json.loads(out) == exact  # --exact is --route rational
    assert exact["route"] == "rational"
    assert exact["accuracy"].startswith("exact") and exact["energy_balance_residual"] == 0
    assert exact["block_displacement"] == [2.8, 2.8]  # 14/5 per block, the closed form above
    assert default["block_displacement"] == pytest.approx([2.8, 2.8], rel=1e-14)


def test_cli_route_double_is_the_default_on_both_paths(capsys):
    """``--route`` means the same on the two-block and the ``--model`` path: default double."""
    rc, out, err = _cli(["simulate", *SIM, "--json"], capsys)
    rc2, out2, err2 = _cli(["simulate", *SIM, "--route", "double", "--json"], capsys)
    assert rc == rc2 == 0 and out == out2 and json.loads(out)["route"] == "double"
    for path, meant in ((SIM, "double"), (["--model", "inchworm"], "rational")):
        # the former spellings: one line naming the route they meant on this path, exit 2
        rc, out, err = _cli(["simulate", *path, "--route", "exact"], capsys)
        assert (rc, out) == (2, "") and err.count("\n") == 1, err
        assert f"--route exact was replaced by --route {meant} (" in err, err
        rc, out, err = _cli(["simulate", *path, "--route=float"], capsys)
        assert (rc, out) == (2, "") and err.count("\n") == 1, err
        assert "--route float was replaced by --route double (" in err, err


@pytest.mark.parametrize(
    "args, msg",
    [
        (["--route", "ivp", "--exact"], "--exact contradicts --route ivp"),
        (["--exact", "--route", "double"], "--route double contradicts --route rational"),
        (["--route", "ivp", "--route", "double"], "--route double contradicts --route ivp"),
        (["--route", "euler"], "--route: invalid choice: 'euler' (choose from rational, double"),
        (["--route", "ivp", "--rtol", "1e-2"], "--rtol must satisfy 1e-13 <= rtol <= 1e-3"),
        (["--route", "ivp", "--rtol", "0"], "--rtol must satisfy 1e-13 <= rtol <= 1e-3"),
        (["--route", "ivp", "--rtol", "abc"], "--rtol"),
        (["--route", "ivp", "--rtol", "nan"], "--rtol"),
        (["--rtol", "1"], "--rtol must satisfy"),  # checked on the event-driven route as well
        (["--route", "ivp", "--no-check"], "--no-check does not apply to --model"),
    ],
)
def test_cli_model_route_bad_options(args, msg, capsys):
    rc, out, err = _cli(["simulate", "--model", "inchworm", *args], capsys)
    assert rc == 2 and out == "" and err.count("\n") == 1, err
    assert err.startswith("wormsym simulate: error: ") and msg in err, err


def test_guide_evaluate_example_is_the_output(capsys):
    """The evaluate guide's example is attainable, and its printed lines are the output."""
    import re
    from pathlib import Path

    readme = (Path(__file__).parents[2] / "book" / "guide" / "evaluate.md").read_text()
    cmd = re.search(r"wormsym evaluate (--T .*?) \[--json\]", readme, re.S).group(1)
    argv = cmd.replace("\\\n", " ").split()
    assert argv == ARGS_ATTAINABLE
    shown = re.search(r"the gait exists, and `evaluate` prints\n\n```text\n(.*?)```", readme, re.S)
    assert main(["evaluate", *argv]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    lines = [x for x in shown.group(1).splitlines() if x != "..."]
    assert len(lines) >= 10 and all(x in out.splitlines() for x in lines), lines
    # and the unattainable variant's warning, as the guide shows it (one line there)
    warned = re.search(r"says so on stderr,\n\n```text\n(.*?)```", readme, re.S).group(1)
    assert main(["evaluate", *ARGS]) == 0
    assert capsys.readouterr().err.split() == warned.split()


# -- clean edges: interrupts, closed or full stdout, unusable paths (issue 18) ---------------


def _child(args, **kw):
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).parents[2])}
    env.pop("WORMSYM_TRACEBACK", None)
    kw = {"stdout": subprocess.PIPE, "stderr": subprocess.PIPE, **kw}
    return subprocess.run(
        [sys.executable, "-m", "wormsym", *args], text=True, env=env, timeout=120, **kw
    )


def test_closed_stdout_is_one_line_before_any_work(capsys, monkeypatch):
    # >&- : fd 1 closed in the child, so Python starts with sys.stdout = None
    r = _child(["models"], preexec_fn=lambda: os.close(1))
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and r.stderr.startswith("wormsym models: error: ")
    assert "standard output is closed" in r.stderr
    monkeypatch.setattr(sys, "stdout", None)
    calls = []
    monkeypatch.setattr(crawler, "models_listing", lambda: calls.append(1) or "x")
    assert main(["models"]) == 2
    assert calls == []  # refused before the command ran


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="no /dev/full here")
def test_full_stdout_is_one_line_exit_2():
    with open("/dev/full", "w") as full:
        r = _child(["models"], stdout=full, stderr=subprocess.PIPE)
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1, r.stderr  # no "Exception ignored" at exit
    assert r.stderr.startswith("wormsym models: error: cannot write to standard output")
    assert "No space left on device" in r.stderr


def test_unusable_paths_are_one_line(tmp_path, capsys):
    for argv in (
        ["export", "--lang", "json", "--out", "a" * 5000],
        ["export", "--lang", "json", "--out", str(tmp_path / ("b" * 300))],
        ["reproduce", "--out", str(tmp_path / ("c" * 300) / "d")],
        ["simulate", "--model", "m" * 5000],
        ["simulate", "--model", str(tmp_path / ("m" * 300) / "x.toml")],
    ):
        rc, out, err = _run(argv, capsys)
        assert rc == 2 and out == "" and err.count("\n") == 1, err
        assert "File name too long" in err and len(err) < 200, err
    assert os.listdir(tmp_path) == []


def test_an_interrupt_before_the_parser_is_built_is_one_line(capsys, monkeypatch):
    import wormsym.app.cli as cli

    def interrupted():
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "build_parser", interrupted)
    rc, out, err = _run(["derive"], capsys)
    assert (rc, out, err) == (130, "", "wormsym: interrupted\n")


@pytest.mark.slow
def test_ctrl_c_at_any_moment_is_one_line_exit_130():
    """SIGINT from the start of the child to well into the command: never a traceback.

    The status is 130, or death by SIGINT (-2 here; a shell shows 130 too), which CPython
    chooses at exit when an interrupt hit an extension module's import: then the one
    line is printed all the same. Before the interpreter runs any wormsym code (its own
    start-up, ``site``) Python itself reports the interrupt; that case has no wormsym
    frame and is allowed.
    """
    import re
    import signal
    import time

    env = {**os.environ, "PYTHONPATH": str(Path(__file__).parents[2])}
    seen = set()
    for delay in (0.0, 0.02, 0.05, 0.08, 0.12, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0, 1.5):
        child = subprocess.Popen(
            [sys.executable, "-m", "wormsym", "derive"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=env,
        )
        time.sleep(delay)
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=120)
        rc = child.returncode
        if "Traceback" in err:
            assert "wormsym" not in err, (delay, err)  # Python's start-up, not ours
            continue
        assert rc in (130, -signal.SIGINT), (delay, rc, err)
        progress = re.compile(r"wormsym derive: \[\d+/\d+\] .*\n")  # one line a step
        err = progress.sub("", err)
        assert err in ("", "wormsym: interrupted\n", "wormsym derive: interrupted\n"), err
        if err:
            seen.add(err)
    assert seen  # the handler did answer (not every delay fell before Python's start)


#: modules that only the verbs needing them may load (issue 19: a 0.3 s cold start)
HEAVY = ("sympy", "scipy.optimize", "matplotlib", "casadi", "mujoco")


@pytest.mark.parametrize(
    "argv",
    [
        ["evaluate", *ARGS],
        ["evaluate", "--json", *ARGS],
        ["evaluate", "--exact", *ARGS],
        ["simulate", *ARGS],
        ["simulate", "--model", "inchworm", "--json"],
        ["simulate", "--model", "three-piece", "--route", "double"],
        ["simulate", "--model", "three-piece", "--exact"],
        ["models"],
        ["--help"],
    ],
    ids=lambda a: " ".join(a[:3]) if a[0] != "evaluate" else " ".join(a[:2]),
)
def test_light_verbs_import_no_heavy_module(argv):
    """The light verbs run in a fresh interpreter without SymPy, scipy.optimize,
    matplotlib, CasADi or MuJoCo in ``sys.modules`` (each is imported by the verbs that
    use it); the verb succeeds, so the check is of a real run."""
    code = (
        "import contextlib, io, json, sys\n"
        "from wormsym.app.cli import main\n"
        "out, err = io.StringIO(), io.StringIO()\n"
        "with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):\n"
        "    try:\n"
        "        rc = main(json.loads(sys.argv[1]))\n"
        "    except SystemExit as exc:\n"
        "        rc = exc.code\n"
        f"print(json.dumps([rc, [m for m in {HEAVY!r} if m in sys.modules]]))\n"
    )
    r = subprocess.run(
        [sys.executable, "-c", code, json.dumps(argv)], capture_output=True, text=True
    )
    assert r.returncode == 0, r.stderr
    rc, loaded = json.loads(r.stdout.splitlines()[-1])
    assert rc == 0
    assert loaded == [], f"{' '.join(argv[:3])} imported {loaded}"


def test_heavy_verbs_still_reach_their_modules():
    """The check above can fail: ``wormsym optimize``'s module, imported as the verb
    does, brings in scipy.optimize (so the lazy package import is what keeps the others
    light, not a missing dependency)."""
    code = (
        "import sys\n"
        "import wormsym.optimize\n"
        "assert 'scipy.optimize' not in sys.modules\n"
        "wormsym.optimize.optimize\n"
        "print('scipy.optimize' in sys.modules)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "True"


def test_version_is_the_installed_metadata(capsys):
    from importlib.metadata import version

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"wormsym {version('wormsym')}"


# -- help that explains itself ---------------------------------------------------------------


def _verbs():
    """``{name: sub-parser}`` of every verb."""
    import argparse

    from wormsym.app.cli import build_parser

    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(sub.choices)


def _examples(parser):
    """The commands under ``example:`` in a verb's help (as argv lists, without ``wormsym``)."""
    import shlex

    lines = (parser.epilog or "").splitlines()
    assert lines and lines[0] == "example:", parser.prog
    from wormsym.app.cli import _join_negative_values

    cmds = [shlex.split(line) for line in lines[1:] if line.startswith("  ")]
    assert cmds and all(c[0] == "wormsym" for c in cmds), lines
    assert lines[-1].startswith("exit status: 0 done, 1 a bug, 2 bad input, 3 no"), lines
    return [_join_negative_values(c[1:]) for c in cmds]  # as main reads them (--v1 -11/2)


VERBS = (
    "derive", "evaluate", "simulate", "models", "export", "export-model", "reproduce", "book",
    "optimize", "sweep",
)  # fmt: skip


def test_the_verbs_are_these():
    assert tuple(_verbs()) == VERBS


def test_every_option_of_every_verb_has_help():
    """Every action but -h has help text; the removed flags are hidden (and only they)."""
    import argparse

    from wormsym.app.cli import build_parser

    parsers = {"wormsym": build_parser(), **_verbs()}
    hidden = []
    for name, parser in parsers.items():
        for a in parser._actions:
            if isinstance(a, argparse._HelpAction):
                continue
            if a.help == argparse.SUPPRESS:
                hidden.append(f"{name} {a.option_strings[0]}")
                continue
            assert isinstance(a.help, str) and a.help.strip(), (
                f"{name}: {a.option_strings or a.dest}"
            )
    assert hidden == ["evaluate --route", "simulate --float", "simulate --method"]


@pytest.mark.parametrize("verb", VERBS)
def test_every_verb_has_a_description_and_an_example(verb, capsys):
    assert main([verb, "--help"]) == 0
    out = capsys.readouterr().out
    parser = _verbs()[verb]
    first = parser.description.split("\n")[0]
    assert "\n" not in first and first.endswith(".") and len(first) <= 100
    assert first in out.replace("\n", " ") or first in out
    assert "\nexample:\n  wormsym " + verb in out  # the examples as written, not re-wrapped
    for argv in _examples(parser):
        assert argv[0] == verb
        parser.parse_args(argv[1:])  # every example parses (the slow verbs are run elsewhere)


#: examples that run in a second or two (derive, export, reproduce and book take minutes)
FAST_EXAMPLES = ("evaluate", "simulate", "models", "export-model", "optimize", "sweep")


@pytest.mark.parametrize("verb", FAST_EXAMPLES)
def test_the_examples_run(verb, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    for argv in _examples(_verbs()[verb]):
        if verb == "sweep":
            argv = [*argv, "--workers", "1", "--quiet"]  # in this process (the same table)
        if verb == "optimize":
            argv = [*argv, "--quiet"]
        assert main(argv) == 0, capsys.readouterr().err
        out = capsys.readouterr().out
        assert out.strip(), argv


def test_models_help_describes_the_verb(capsys):
    assert main(["models", "--help"]) == 0
    out = capsys.readouterr().out
    assert "List the built-in crawler models (for simulate --model)." in out
    assert "--show NAME" in out and "--schema" in out and "--json" in out


# -- models --show and --json ------------------------------------------------------------------


@pytest.mark.parametrize("name", ["paper", "inchworm", "three-piece", "wave-5"])
def test_models_show_prints_the_file_as_it_is(name, capsys):
    root = Path(__file__).parents[2] / "wormsym" / "model" / "crawlers"
    assert main(["models", "--show", name]) == 0
    assert capsys.readouterr().out == (root / f"{name}.toml").read_text()


@pytest.mark.parametrize("name", ["nope", "inchworm.toml", "../paper", "", "paper.toml"])
def test_models_show_of_an_unknown_name_is_one_line(name, capsys):
    rc, out, err = _run(["models", "--show", name], capsys)
    _one_line_error(rc, out, err, "wormsym models: error: --show")
    builtins = (
        "paper, capsule, inchworm, isotropic-pair, smooth-anchor, spring-pair, three-piece, "
        "two-anchor, wave-5"
    )
    assert builtins in err


def test_models_json_lists_every_builtin_model(capsys):
    assert main(["models", "--json"]) == 0
    models = json.loads(capsys.readouterr().out)["models"]
    listed = [ln.split()[0] for ln in crawler.models_listing().splitlines()]
    assert [m["name"] for m in models] == listed
    by_name = {m["name"]: m for m in models}
    # from the files, read here by hand: the inchworm has 2 blocks, wave-5 five
    assert by_name["inchworm"]["blocks"] == 2 and by_name["inchworm"]["actuators"] == 1
    assert by_name["wave-5"]["blocks"] == 5 and by_name["wave-5"]["actuators"] == 4
    assert by_name["three-piece"]["blocks"] == 3 and by_name["three-piece"]["period"] == 6
    assert all(m["description"] for m in models)


def test_models_options_exclude_each_other(capsys):
    _one_line_error(*_run(["models", "--show", "inchworm", "--json"], capsys), "not allowed")


# -- one route flag ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "argv, flag, example",
    [
        (["simulate", *SIM, "--method", "ivp"], "--method", "--route ivp"),
        (["simulate", *SIM, "--method=exact"], "--method", "--route ivp"),
        (["simulate", *SIM, "--method"], "--method", "--route ivp"),
        (["simulate", "--model", "inchworm", "--float"], "--float", "--route double"),
        (
            ["sweep", "simulate", *SIM, "--method", "ivp", "--out", "x.csv"],
            "--method",
            "--route ivp",
        ),
    ],
)
def test_removed_route_flags_name_their_replacement(argv, flag, example, capsys):
    rc, out, err = _run(argv, capsys)
    verb = argv[0]
    assert (rc, out) == (2, "")
    assert err == f"wormsym {verb}: error: {flag} was replaced by --route (e.g. {example})\n"


def test_evaluate_arithmetic_float_is_the_default_and_exact_its_shorthand(capsys):
    assert main(["evaluate", *ARGS, "--json"]) == 0
    default = capsys.readouterr().out
    assert main(["evaluate", *ARGS, "--json", "--arithmetic", "float"]) == 0
    assert capsys.readouterr().out == default
    assert main(["evaluate", *ARGS, "--json", "--exact"]) == 0
    exact = capsys.readouterr().out
    assert main(["evaluate", *ARGS, "--json", "--arithmetic", "rational"]) == 0
    assert capsys.readouterr().out == exact != default
    _one_line_error(
        *_run(["evaluate", *ARGS, "--arithmetic", "float", "--exact"], capsys),
        "--exact contradicts --arithmetic float",
    )
    _one_line_error(*_run(["evaluate", *ARGS, "--arithmetic", "ivp"], capsys), "invalid choice")
    _one_line_error(
        *_run(["evaluate", *ARGS, "--route", "exact"], capsys),
        "--route was replaced by --arithmetic",
    )
    _one_line_error(*_run(["evaluate", *ARGS, "--method", "ivp"], capsys), "--method")


def test_sweep_takes_the_arithmetic_as_one_column(tmp_path, monkeypatch, capsys):
    """``--exact`` and ``--arithmetic rational`` are one input (the column ``arithmetic``)."""
    point = ["--T", "10", "--f-bw", "1", "--f-fw", "1/10", "--f-u", "5", "--L", "32.261"]
    point += ["--T1", "1/3", "--u1", "17/4", "--v1=-11/2", "--Tmin", "2,9/4"]
    tables = []
    for route in (["--exact"], ["--arithmetic", "rational"]):
        out = tmp_path / f"{len(route)}.csv"
        argv = ["sweep", "evaluate", *point, *route, "--workers", "1", "--quiet", "--out", str(out)]
        assert main(argv) == 0, capsys.readouterr().err
        assert capsys.readouterr().out == f"{out}\n"
        tables.append(out.read_text())
    assert tables[0] == tables[1]
    header = tables[0].splitlines()[0].split(",")
    assert "arithmetic" in header and "exact" not in header
    assert {row.split(",")[header.index("arithmetic")] for row in tables[0].splitlines()[1:]} == {
        "rational"
    }
    monkeypatch.chdir(tmp_path)
    argv = ["sweep", "evaluate", *point, "--exact", "--arithmetic", "rational", "--out", "x.csv"]
    _one_line_error(*_run(argv, capsys), "given twice")
    argv = ["sweep", "simulate", *SIM, "--route", "float", "--out", "x.csv"]
    _one_line_error(*_run(argv, capsys), "--route float was replaced by --route double")
    argv = ["sweep", "simulate", *SIM, "--route", "rational", "--out", "x.csv"]
    _one_line_error(*_run(argv, capsys), "--route rational needs --model")  # before any point


# -- every verb: an unknown flag is one line ---------------------------------------------------


@pytest.mark.parametrize("verb", VERBS)
def test_an_unknown_flag_is_one_line_for_every_verb(verb, capsys):
    """With the verb's own example (all its required options), plus a flag it lacks."""
    argv = _examples(_verbs()[verb])[0]
    if verb == "sweep":  # the sweep hands the verb's options to the verb
        rc, out, err = _run([*argv, "--no-such-flag"], capsys)
        _one_line_error(rc, out, err, "wormsym sweep: error: ", "--no-such-flag")
        return
    rc, out, err = _run([*argv, "--no-such-flag"], capsys)
    _one_line_error(rc, out, err, f"wormsym {verb}: error: ", "unrecognized arguments")


@pytest.mark.parametrize(
    "argv",
    [
        ["export", "--lang", "cobol", "--out", "x"],
        ["simulate", "--model", "inchworm", "--route", "rk4"],
        ["optimize", "--problem", "fun"],
        ["export-model", "--model", "inchworm", "--mjcf", "x.xml", "--setting", "loose"],
        ["sweep", "derive"],
    ],
)
def test_a_bad_choice_is_one_line(argv, capsys):
    _one_line_error(*_run(argv, capsys), f"wormsym {argv[0]}: error: ", "invalid choice")


# -- progress on stderr (derive, export) -------------------------------------------------------


def test_export_progress_is_one_line_a_step_and_quiet_silences_it(tmp_path, capsys, monkeypatch):
    """Stubbed derivations (the real export takes tens of seconds: the golden test runs it)."""
    from wormsym.export import catalog, languages
    from wormsym.verbs import report

    calls = []
    monkeypatch.setattr(report, "STEPS", (("step a", lambda: calls.append("a")),
                                          ("step b", lambda: calls.append("b"))))  # fmt: skip
    monkeypatch.setattr(catalog, "catalog", lambda: calls.append("catalog"))
    monkeypatch.setattr(languages, "sources", lambda lang, status: {"f.txt": "x\n"})
    out = tmp_path / "out"
    assert main(["export", "--lang", "c", "--out", str(out)]) == 0
    cap = capsys.readouterr()
    assert cap.out == f"{out / 'f.txt'}\n"  # stdout as without progress
    assert cap.err.splitlines() == [
        "wormsym export: [1/5] step a",
        "wormsym export: [2/5] step b",
        "wormsym export: [3/5] the catalogue of formulas",
        "wormsym export: [4/5] printing the formulas as c",
        f"wormsym export: [5/5] writing 1 file into {out}",
    ]
    assert calls == ["a", "b", "catalog"]
    assert main(["export", "--lang", "c", "--out", str(out), "--quiet"]) == 0
    cap = capsys.readouterr()
    assert cap.err == "" and cap.out == f"{out / 'f.txt'}\n"
    assert main(["export", "--lang", "c", "--out", str(out), "--json", "--quiet"]) == 0
    cap = capsys.readouterr()
    assert json.loads(cap.out) == {"lang": "c", "out": str(out), "files": [str(out / "f.txt")]}
    # an error while writing: the steps so far, then the one error line (exit 2)
    (out / "f.txt").chmod(0o444)
    assert main(["export", "--lang", "c", "--out", str(out)]) == 2
    cap = capsys.readouterr()
    *steps, error = cap.err.splitlines()
    assert cap.out == "" and len(steps) == 5 and all(" [" in s for s in steps)
    assert error.startswith("wormsym export: error: --out ") and "read-only" in error
    assert main(["export", "--lang", "c", "--out", str(out), "--quiet"]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_export_model_json(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["export-model", "--model", "inchworm", "--mjcf", "w.xml", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d == {"model": "inchworm", "setting": "default", "mjcf": "w.xml"}
    assert "<mujoco" in (tmp_path / "w.xml").read_text()
    assert main(["export-model", "--model", "inchworm", "--mjcf", "v.xml"]) == 0
    assert capsys.readouterr().out == "v.xml\n"


@pytest.mark.slow
def test_derive_json_is_the_report_as_data(capsys):
    """Every row of the text report is in the JSON, with its SymPy and its LaTeX text."""
    assert main(["derive", "--quiet"]) == 0
    text = capsys.readouterr()
    assert text.err == ""
    assert main(["derive", "--latex", "--quiet"]) == 0
    latex = capsys.readouterr().out
    assert main(["derive", "--json"]) == 0
    cap = capsys.readouterr()
    d = json.loads(cap.out)
    assert list(d) == ["results", "register", "register_counts", "extensions"]
    for section, rows in d["results"].items():
        assert f"\n{section}\n{'-' * len(section)}\n" in text.out
        for name, forms in rows.items():
            assert f"\n  {name}: {forms['sympy']}\n" in text.out
            assert f"\n  {name}: {forms['latex']}\n" in latex
    assert (
        d["results"]["Periodic gait"]["T2 (eqn_T2)"]["sympy"] == "T*(f_bw - f_fw)/(2*(f_bw + f_fw))"
    )
    counts = ", ".join(f"{n} {s}" for s, n in d["register_counts"].items())
    assert f"\n{counts}\n" in text.out
    assert sum(d["register_counts"].values()) == len(d["register"])
    assert {e["label"] for e in d["register"]} >= {"eqn_T2", "eqn_bound_final_v"}
    assert f"\n{len(d['extensions'])} extensions" in text.out
    # progress: one line a step on stderr, the register and the extensions last
    lines = cap.err.splitlines()
    n = len(lines)
    assert n >= 3 and all(ln.startswith(f"wormsym derive: [{k}/{n}] ") for k, ln in
                          enumerate(lines, 1))  # fmt: skip
    assert lines[-2].endswith("the equation register (printed vs derived)")


# -- bounded before it starts: output paths and model paths (issue 28) --------------------


def _bad_output(argv, capsys, needle):
    """One line naming the condition, exit 2, and nothing computed or printed first."""
    rc = main(argv)
    cap = capsys.readouterr()
    assert rc == 2 and cap.out == "", (rc, cap)
    (line,) = cap.err.splitlines()
    assert needle in line, line
    return line


def test_an_unwritable_plot_folder_is_refused_before_the_simulation(capsys, monkeypatch):
    """``/proc`` passes a permission check as root but takes no file: tried, not inferred."""
    import wormsym.design as design

    monkeypatch.setattr(design, "simulate_gait", lambda *a, **k: pytest.fail("simulated"))
    if not Path("/proc").is_dir():
        pytest.skip("no /proc here")
    line = _bad_output(["simulate", *SIM, "--plot", "/proc/p.png"], capsys, "--plot")
    assert "cannot create a file in the folder '/proc'" in line


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", *SIM, "--plot", "NAME.png"],
        ["export-model", "--model", "inchworm", "--mjcf", "NAME.xml"],
    ],
    ids=["simulate --plot", "export-model --mjcf"],
)
def test_a_file_name_over_255_bytes_is_one_line(argv, tmp_path, capsys):
    name = "a" * 300
    argv = [str(tmp_path / a.replace("NAME", name)) if "NAME" in a else a for a in argv]
    line = _bad_output(argv, capsys, "the file name has 304 bytes; at most 255")
    assert "internal error" not in line


def test_a_long_name_within_the_limit_is_written(tmp_path, capsys):
    """255 bytes exactly: the temporary file beside it keeps a bounded name."""
    path = tmp_path / ("b" * 251 + ".xml")
    assert main(["export-model", "--model", "inchworm", "--mjcf", str(path)]) == 0
    assert path.is_file() and [p.name for p in tmp_path.iterdir()] == [path.name]


def test_a_model_path_with_a_trailing_slash_is_refused(capsys):
    from wormsym.model.crawler import MODEL_DIR

    path = str(MODEL_DIR / "inchworm.toml") + "/"
    _bad_output(["simulate", "--model", path], capsys, "ends with '/', which names a folder")


#: the evaluate guide's point of one's own: u1, v1 and Tmin out of their intervals
OWN_POINT = "--T 10 --f-bw 1 --f-fw 0.2 --f-u 4 --L 30 --T1 1/3 --u1 9 --v1 -6 --Tmin 9/4".split()


@pytest.mark.parametrize("extra", [[], ["--json"], ["--exact"]])
def test_evaluate_lists_every_violation_in_one_error_line(extra, capsys):
    rc, out, err = _cli(["evaluate", *OWN_POINT, *extra], capsys)
    assert rc == 2 and out == "" and err.count("\n") == 1, err
    assert err.startswith("wormsym evaluate: error: 3 conditions are violated: ")
    for label in ("eqn_bound_final_u", "eqn_bound_final_v", "eqn_bound_final_Tmin"):
        assert f"{label}" in err, label


def test_evaluate_ranges_at_an_infeasible_point_exits_0(capsys):
    rc, out, err = _cli(["evaluate", *OWN_POINT, "--ranges"], capsys)
    assert rc == 0 and err == ""
    rows = {ln.split()[0]: ln for ln in out.splitlines()}
    assert "beyond u1_hi" in rows["u1"] and "inside" in rows["T1"]
    assert "[1.86666666667, 6.86666666667]" in rows["u1"]  # 28/15, 103/15 by hand
    assert "exact: " in out and "u1 [28/15, 103/15]" in out
    assert out.splitlines()[-1].startswith("3 conditions are violated: ")
    rc, out, err = _cli(["evaluate", *OWN_POINT, "--ranges", "--json"], capsys)
    data = json.loads(out)
    assert rc == 0 and data["feasible"] is False and len(data["violations"]) == 3
    assert list(data["ranges"]) == ["T1", "u1", "v1", "Tmin", "L"]


def test_guide_own_point_example_is_the_output(capsys):
    """The evaluate guide's point of one's own: its error line, its table, its next steps."""
    import re

    guide = (Path(__file__).parents[2] / "book" / "guide" / "evaluate.md").read_text()
    sec = guide[guide.index("## Your own point") : guide.index("## What `evaluate` checks")]
    cmd = re.search(r"```bash\nwormsym evaluate (.*?)\n```", sec, re.S).group(1)
    argv = cmd.replace("\\\n", " ").split()
    assert argv == OWN_POINT
    err_shown, table = re.findall(r"```text\n(.*?)```", sec, re.S)
    rc, out, err = _cli(["evaluate", *argv], capsys)
    assert rc == 2 and err.startswith(err_shown.strip().removesuffix(" ..."))
    rc, out, err = _cli(["evaluate", *argv, "--ranges"], capsys)
    lines = [x for x in table.splitlines() if x != "..."]
    assert rc == 0 and len(lines) >= 5 and all(x in out.splitlines() for x in lines), lines
    # the next steps as the guide tells them
    step = dict(zip(argv[::2], argv[1::2], strict=True)) | {"--u1": "5"}
    rc, out, _ = _cli(["evaluate", *sum(step.items(), ()), "--ranges"], capsys)
    assert "[-6.66666666667, -5.66666666667]" in out and "[1.28333333333, 2.21666666667]" in out
    step |= {"--v1": "-6", "--Tmin": "2"}
    rc, out, _ = _cli(["evaluate", *sum(step.items(), ()), "--ranges"], capsys)
    assert "[36.7140740741, 38.8622222222]" in out and "[36.7140740741" in sec
    step |= {"--L": "37"}
    rc, out, _ = _cli(["evaluate", *sum(step.items(), ())], capsys)
    assert rc == 0 and out.splitlines()[-1].split() == ["L_attainable", "True"]
