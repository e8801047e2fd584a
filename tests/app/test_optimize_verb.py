"""wormsym.app.optimize_verb: ``wormsym optimize`` -- JSON output and one-line errors."""

from __future__ import annotations

import json

import pytest

from wormsym.app.cli import main
from wormsym.model.params import ParameterError
from wormsym.optimize import Constants, Problem, optimize

ENERGY = ["optimize", "--problem", "energy", "--T", "10", "--f-bw", "1", "--f-fw", "1/10"]
ENERGY += ["--f-u", "5", "--L", "45", "--fast", "--quiet"]


def test_forces_are_printed_at_the_solve_precision():
    from wormsym.app.optimize_verb import BANG_REL, PRINT_REL, force_text, segment_text

    assert BANG_REL <= 1e-4 and PRINT_REL <= BANG_REL
    # bang levels: within BANG_REL f_u of +-f_u the level itself, as given
    assert force_text(4.99999759148, 5.0) == "5"
    assert force_text(-4.9999999992, 5.0) == "-5"
    assert force_text(0.25 * (1 - 1e-7), 0.25) == "0.25"
    # not a bang level: 2e-5 f_u inside the bound
    assert force_text(4.9999, 5.0) == "4.9999"
    # other forces to 1e-6 f_u (5e-6 here: six decimals), no noise digits
    assert force_text(1.00000149375, 5.0) == "1.000001"
    assert force_text(0.000686598791664, 5.0) == "0.000687"
    assert force_text(-1.4e-7, 5.0) == "0"
    assert force_text(3e-9, 1e-3) == "0.000000003"  # the resolution scales with f_u
    assert segment_text(1.67353138877, 4.99999759148, T=10.0, f_u=5.0) == "1.67353  5"


def test_text_output_rows(capsys):
    """Forces at the solve's precision, bang levels exact, no empty paper_class_reason."""
    assert main(ENERGY) == 0
    out = capsys.readouterr().out.splitlines()
    assert not any(line.startswith("paper_class_reason") and not line.split()[1:] for line in out)
    rows = out[out.index("force over one period ([duration, force]):") + 1 :]
    forces = [r.split()[1] for r in rows]
    assert {f for f in forces if f.lstrip("-") == "5"}, forces  # the relay gait's hand-over
    for f in forces:
        assert f.lstrip("-") == "5" or len(f.split(".")[-1]) <= 6, f
    assert main([*ENERGY, "--json"]) == 0
    j = json.loads(capsys.readouterr().out)
    assert j["paper_class_reason"] is None or j["paper_class_reason"].strip()
    assert (j["paper_class_value"] is None) == (j["paper_class_reason"] is not None)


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
        ["--L", "64"],  # within the proved limit 64.528, beyond every gait found: exit 3
    ):
        args = {"--T": "10", "--f-bw": "1", "--f-fw": "1/10", "--f-u": "5", "--L": "30"}
        args[bad[0]] = bad[1]
        argv = ["optimize", "--problem", "speed", "--fast"] + [x for kv in args.items() for x in kv]
        found_none = bad == ["--L", "64"]
        assert main(argv) == (3 if found_none else 2)
        err = capsys.readouterr().err.strip().splitlines()
        word = "no gait:" if found_none else "error:"
        errors = [e for e in err if word in e]  # progress lines may precede a search failure
        assert len(errors) == 1 and errors[0] == err[-1] and "Traceback" not in "".join(err)
    with pytest.raises(ParameterError):
        optimize(Problem("speed", "equal", Constants(T=10, f_bw=1, f_fw=0.1, f_u=5, L=1e3)))


def test_words_follow_the_status(capsys):
    """'global optimum' and 'certified' are never said of a search (issue: the words).

    The CLI's help, every Markdown file of the repository (README, CHANGELOG, ARCHITECTURE,
    the chapters, the book's pages) and the optimize modules' docstrings may say "optimal"
    only of a status or of a closed gap; the speed answers are best gaits found, and no page
    says that nothing beats them.
    """
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    assert main(["optimize", "--help"]) == 0
    texts = {"optimize --help": capsys.readouterr().out}
    skip = {".venv", "_build", "build", "node_modules", ".git"}
    pages = [
        f
        for f in sorted(root.rglob("*.md"))
        if not skip & set(f.relative_to(root).parts) and "golden" not in f.parts
    ]
    for f in pages:
        texts[f.relative_to(root).as_posix()] = f.read_text()
    for must in ("README.md", "CHANGELOG.md", "ARCHITECTURE.md", "book/guide/optimize.md"):
        assert must in texts, must
    assert "derivations/10-optimality.md" in texts
    for f in sorted((root / "wormsym" / "optimize").glob("*.py")):
        texts[f.name] = f.read_text()
    texts["optimize_verb.py"] = (root / "wormsym" / "app" / "optimize_verb.py").read_text()
    bad = re.compile(
        r"global optim|certified (bound|answer|optim|gait)|global (gait|answer)|nothing beats",
        re.I,
    )
    for name, text in texts.items():
        hits = [m.group(0) for m in bad.finditer(text)]
        assert not hits, f"{name}: {hits}"
    assert "best_found" in texts["optimize --help"] and "optimal" in texts["optimize --help"]


def test_text_output_says_best_found_with_the_gap(capsys):
    rc = main(
        [
            "optimize",
            "--problem",
            "speed",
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
            "--fast",
            "--quiet",
        ]
    )
    assert rc == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("best gait found, within ") and first.endswith("% of a proved bound")


MODEL = ["optimize", "--model", "three-piece", "--problem", "energy", "--L", "4", "--fast"]


def test_model_json_per_actuator_and_status(capsys):
    assert main([*MODEL, "--json", "--f-u", "3,2.5"]) == 0
    cap = capsys.readouterr()
    # --json: progress still on stderr (standard output holds the object alone)
    assert cap.err and all(e.startswith("wormsym optimize") for e in cap.err.splitlines())
    j = json.loads(cap.out)
    assert main([*MODEL, "--json", "--f-u", "3,2.5", "--quiet"]) == 0
    quiet = capsys.readouterr()
    again = json.loads(quiet.out)
    assert quiet.err == "" and {**again, "seconds": 0} == {**j, "seconds": 0}
    assert j["model"] == "three-piece" and j["N"] == 3 and j["exact"] is True
    assert j["status"] == "optimal" and j["bound"] == 1 / 30 and j["bound_reason"] is None
    assert [a["f_u"] for a in j["actuators"]] == [3.0, 2.5]
    assert [a["L"] for a in j["actuators"]] == [4.0, 4.0]
    for a in j["actuators"]:
        assert abs(a["E"] - 4) <= 4e-9
    # the bounds default to each actuator's largest |force| in the file (3 and 3)
    assert main([*MODEL, "--json"]) == 0
    assert [a["f_u"] for a in json.loads(capsys.readouterr().out)["actuators"]] == [3.0, 3.0]


def test_model_progress_on_stderr_and_quiet(capsys):
    assert main(MODEL) == 0
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert lines and all(
        ln.startswith("wormsym optimize --model: energy start 1/1: ") for ln in lines
    )
    assert "admissible" in lines[-1]
    assert cap.out.startswith("optimal: ")
    assert "actuator 1 (blocks 1, 2): E = 4" in cap.out
    assert main([*MODEL, "--quiet"]) == 0
    assert capsys.readouterr().err == ""


@pytest.mark.slow
def test_three_blocks_get_the_n_block_speed_bound(capsys):
    argv = ["optimize", "--model", "three-piece", "--problem", "speed", "--L", "4", "--fast"]
    assert main([*argv, "--json"]) == 0  # --fast: two starts, bounded by their count
    j = json.loads(capsys.readouterr().out)
    assert j["bound"] > j["V"] > 0 and j["bound_reason"] is None
    assert j["status"] == "best_found" and 0 < j["gap"] < 1


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--T", "3"], "drop --T"),
        (["--f-fw", "1/10", "--f-bw", "1"], "drop --f-bw --f-fw"),
        (["--L", "4,5,6"], "one value or 2 (one per actuator)"),
        (["--f-u", "-1"], "--f-u must be > 0"),
        (["--segments", "1"], "--segments must be in [2, 40]"),
        (["--starts", "2.5"], "--starts must be an integer"),
        (["--excursion", "at-most"], "E_k = L_k only"),
        (["--model", "no-such-model"], "no such file"),
    ],
)
def test_model_bad_input_is_one_line(extra, needle, capsys):
    assert main([*MODEL, *extra]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and needle in err, err
    assert err.startswith("wormsym optimize: error: ")


def test_model_options_need_model_and_constants_need_no_model(capsys):
    assert main([*ENERGY, "--segments", "3"]) == 2
    assert "--segments needs --model" in capsys.readouterr().err
    assert main(["optimize", "--problem", "energy", "--L", "4"]) == 2
    err = capsys.readouterr().err
    assert "--T --f-bw --f-fw --f-u are required (or give --model FILE)" in err
    assert main(["optimize", "--model", "three-piece", "--problem", "energy"]) == 2
    assert "--model needs --L" in capsys.readouterr().err


def test_model_budget_is_a_count_of_evaluations_and_the_old_seconds_option_is_retired(capsys):
    from wormsym.app.cli import main

    assert main([*MODEL, "--budget", "60"]) == 2
    err = capsys.readouterr().err
    assert "--budget" in err and "--evaluations N" in err and len(err.strip().splitlines()) == 1
    assert main([*MODEL, "--evaluations", "0.5"]) == 2
    assert "--evaluations must be an integer" in capsys.readouterr().err
    assert main([*MODEL, "--evaluations", "1", "--json", "--quiet"]) == 3  # spent at once
    assert "no admissible gait found" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, needle",
    [
        ([*ENERGY, "--cost", "gross"], "argument --cost: invalid choice: 'gross'"),
        ([*ENERGY[:2], "speed", *ENERGY[3:], "--cost", "positive"], "needs --problem energy"),
        (["optimize", "--model", "inchworm", "--problem", "speed", "--L", "1", "--cost",
          "absolute"], "--cost absolute needs --problem energy"),
    ],
)  # fmt: skip
def test_bad_costs_are_one_line(argv, needle, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and needle in err, err


def test_the_cost_is_in_the_json_and_the_text(capsys):
    """--cost positive at L = 1 (the gentle gait exists): optimal, the value is P_positive,
    and the text names the cost and the three works."""
    argv = [*ENERGY[:-4], "--L", "1", "--fast", "--quiet", "--cost", "positive"]
    assert main([*argv, "--json"]) == 0
    j = json.loads(capsys.readouterr().out)
    assert j["cost"] == "positive" and j["status"] == "optimal"
    assert j["value"] == j["P_positive"] and j["P_positive"] <= j["P_absolute"] * (1 + 1e-12)
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "cost                   positive" in out and "actuator_work_absolute" in out


def test_text_output_of_a_length_model_prints_its_stroke(capsys):
    argv = ["optimize", "--model", "two-anchor", "--problem", "energy", "--L", "1/2", "--fast",
            "--quiet", "--evaluations", "300"]  # fmt: skip
    assert main(argv) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("optimal: the value meets the proved bound")
    head = next(i for i, line in enumerate(out) if line.startswith("actuator 0 (blocks 0, 1)"))
    assert "points stroke" in out[head] and out[head + 1].strip() == "[t, d]:"
    t_first = float(out[head + 2].split()[0])
    t_last = float(out[-1].split()[0])
    assert (t_first, t_last) == (0.0, 2.0)  # from t = 0 to the period


@pytest.mark.slow
def test_excursion_beyond_reach_refused_above_the_proved_limit_and_not_found_below(capsys):
    """At the paper's constants the proved limit is 64.528 (``bounds.excursion_limit``):
    ``--L 65`` is refused in one line naming it (exit 2); at ``--L 64`` (between the gaits
    found and the limit) the search runs and says no admissible gait was found, with the
    square wave's and the relay gaits' reach and the limit (exit 3)."""
    base = ["optimize", "--problem", "speed", "--T", "10", "--f-bw", "1", "--f-fw", "1/10",
            "--f-u", "5", "--fast", "--quiet"]  # fmt: skip
    assert main([*base, "--L", "65"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "infeasible" in err and "64.528" in err and "proved largest excursion" in err
    assert main([*base, "--L", "64"]) == 3
    err = capsys.readouterr().err.strip()
    assert "no admissible gait found for L = 64" in err
    assert "60.45" in err and "64.528" in err and "proved" in err
    assert "the square wave f = +-f_u reaches E = 62.434" in err  # the furthest gait known
