"""``wormsym VERB --json-schema`` (:mod:`wormsym.verbs.schemas`): the schemas hold the outputs.

* every schema is a valid draft 2020-12 schema, every key in it has a description, and
  ``--json-schema`` prints it (exit 0) without the verb's other, required, options;
* every golden record of ``--json`` (``tests/app/golden/*_json.out``, made by
  ``tests/app/test_cli_golden.py``) validates against its verb's schema, and so do the
  live outputs at the golden test's points (the slow verbs only as records);
* planted wrong outputs (an extra key, a missing key, a string for a number) fail: the
  validation can fail;
* evaluate's descriptions are the catalogue's (the generated ``wormsym.numeric.formulas``),
  and ``gap`` means the same in the schema and in ``wormsym optimize --help``.
"""

from __future__ import annotations

import argparse
import copy
import json
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest

from tests.app.test_cli_golden import CASES, GOLDEN, SLOW_CASES, WALL_TIME_KEYS
from wormsym.app.cli import build_parser, main
from wormsym.verbs import schemas

ROOT = Path(__file__).resolve().parents[2]

#: the record's name (``NAME_json.out``) -> the verb whose schema it follows
RECORDS = {
    "derive": "derive",
    "evaluate": "evaluate",
    "evaluate_exact": "evaluate",
    "evaluate_ranges": "evaluate",
    "export": "export",
    "export_model_inchworm": "export-model",
    "models": "models",
    "optimize_energy": "optimize",
    "optimize_model_inchworm": "optimize",
    "optimize_speed": "optimize",
    "optimize_speed_at_most": "optimize",
    "reproduce": "reproduce",
    "simulate": "simulate",
    "simulate_constant": "simulate",
    "simulate_ivp": "simulate",
    "simulate_model_inchworm": "simulate",
    "simulate_model_paper_exact": "simulate",
    "simulate_model_three_ivp": "simulate",
    "simulate_model_capsule_ivp": "simulate",
    "simulate_model_two_anchor": "simulate",
    "simulate_model_wave5": "simulate",
}
#: the verbs whose output prints a wall time (the records drop it: ``WALL_TIME_KEYS``)
TIMED = {"optimize"}
#: the golden cases run live here: the JSON ones of ``--json`` (not ``models --schema``,
#: the model files' schema) but the record's slow ones (derive and reproduce are records
#: only: they take minutes)
LIVE = sorted(
    name
    for name, (argv, is_json) in CASES.items()
    if is_json and "--json" in argv and name not in SLOW_CASES
)


def _validator(verb: str) -> jsonschema.Draft202012Validator:
    return jsonschema.Draft202012Validator(schemas.schema(verb))


def _errors(verb: str, data: object) -> list[str]:
    return [e.message for e in _validator(verb).iter_errors(data)]


def _record(name: str) -> dict:
    data = json.loads((GOLDEN / f"{name}_json.out").read_text())
    if RECORDS[name] in TIMED:  # the record drops the wall time the verb prints
        for key in WALL_TIME_KEYS:
            data[key] = 0.0
    return data


def _verbs() -> dict[str, argparse.ArgumentParser]:
    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(sub.choices)


def _options(parser: argparse.ArgumentParser) -> set[str]:
    return {o for a in parser._actions for o in a.option_strings}


def _subschemas(node: object):
    """Every schema object inside ``node`` (properties, items, oneOf, ...), ``node`` first."""
    if isinstance(node, dict):
        yield node
        for key, value in node.items():
            if key == "properties":
                for sub in value.values():
                    yield from _subschemas(sub)
            elif key in ("items", "additionalProperties") and isinstance(value, dict):
                yield from _subschemas(value)
            elif key in ("oneOf", "prefixItems"):
                for sub in value:
                    yield from _subschemas(sub)


# -- the schemas ---------------------------------------------------------------------------


def test_every_verb_with_json_has_a_schema_and_the_option():
    with_json = {name for name, p in _verbs().items() if "--json" in _options(p)}
    assert with_json == set(schemas.SCHEMAS)
    with_schema = {name for name, p in _verbs().items() if "--json-schema" in _options(p)}
    assert with_schema == with_json  # not book, not sweep


def test_every_record_is_named_here():
    on_disk = {p.name[: -len("_json.out")] for p in GOLDEN.glob("*_json.out")}
    assert on_disk == set(RECORDS)


@pytest.mark.parametrize("verb", sorted(schemas.SCHEMAS))
def test_the_schema_is_valid_and_described(verb):
    s = schemas.schema(verb)
    jsonschema.Draft202012Validator.check_schema(s)
    assert s["$schema"] == schemas.DIALECT
    nodes = list(_subschemas(s))
    assert len(nodes) > 3
    undescribed = [n for n in nodes if not str(n.get("description", "")).strip()]
    assert not undescribed, undescribed[:3]
    for node in nodes:
        props = node.get("properties")
        if props is None:
            continue
        assert all(
            isinstance(p.get("description"), str) and p["description"] for p in props.values()
        )
        assert node["required"] == list(props)  # every key printed is required
        assert node["additionalProperties"] is False  # the key set is fixed


def test_the_description_walk_can_fail():
    """Positive control: a property without a description is found."""
    bad = {"type": "object", "description": "x", "properties": {"a": {"type": "number"}}}
    assert [n for n in _subschemas(bad) if "description" not in n] == [{"type": "number"}]


@pytest.mark.parametrize("verb", sorted(schemas.SCHEMAS))
def test_json_schema_prints_it_without_the_other_options(verb, capsys):
    assert main([verb, "--json-schema"]) == 0
    out = capsys.readouterr().out
    assert json.loads(out) == schemas.schema(verb)


def test_json_schema_from_the_command_line():
    """The console entry point: exit 0, valid JSON, even where options are required."""
    r = subprocess.run(
        [sys.executable, "-m", "wormsym", "export", "--json-schema"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert r.returncode == 0 and r.stderr == "", r.stderr
    assert json.loads(r.stdout)["title"] == "wormsym export --json"


def test_the_module_loads_nothing_heavy():
    """``wormsym.app.cli`` imports this module to build its parser: no numpy, no SymPy."""
    code = (
        "import sys; import wormsym.verbs.schemas as s; s.GAP; "
        "print(sorted(m for m in ('numpy', 'sympy', 'wormsym.numeric', 'jsonschema') "
        "if m in sys.modules))"
    )
    r = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "[]"


# -- one source of truth -------------------------------------------------------------------


def test_evaluate_keys_are_the_catalogue_and_its_descriptions():
    from wormsym.model.labels import NEED_ATTAINABLE_L
    from wormsym.numeric.formulas import ARGS, DOCS, LABELS

    values, ranges = schemas.schema("evaluate")["oneOf"]
    assert list(ranges["properties"]) == ["ranges", "violations", "feasible"]
    props = values["properties"]
    assert list(props) == [*ARGS, "L_attainable", "warnings"]
    for name in ARGS:
        text = props[name]["description"]
        assert text.startswith(f"{DOCS[name]} (paper: {LABELS[name]})"), name
        assert ("no gait" in text) == (name in NEED_ATTAINABLE_L), name


def test_gap_is_described_once_in_the_schema_and_the_help(capsys):
    s = schemas.schema("optimize")
    two_block, model, strokes = s["oneOf"]
    assert two_block["properties"]["gap"]["description"] == schemas.GAP
    for crawler in (model, strokes):
        assert crawler["properties"]["gap"]["description"].startswith(schemas.GAP + "; null: ")
    assert "(value - bound) / bound" in schemas.GAP and "(bound - value) / bound" in schemas.GAP
    assert main(["optimize", "--help"]) == 0
    assert schemas.GAP in " ".join(capsys.readouterr().out.split())


# -- the outputs ---------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(RECORDS))
def test_every_golden_record_validates(name):
    verb = RECORDS[name]
    assert _errors(verb, _record(name)) == []


def _live(name: str, capsys, tmp_path, monkeypatch) -> tuple[str, dict]:
    argv, _ = CASES[name]
    monkeypatch.chdir(tmp_path)  # export-model writes its file here
    assert main(argv) == 0
    return argv[0], json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("name", LIVE)
def test_live_output_validates(name, capsys, tmp_path, monkeypatch):
    verb, data = _live(name, capsys, tmp_path, monkeypatch)
    assert _errors(verb, data) == []
    if verb in TIMED:
        assert set(WALL_TIME_KEYS) <= set(data)  # the live output has what records drop


def test_the_live_cases_cover_the_fast_verbs():
    verbs = {CASES[n][0][0] for n in LIVE}
    assert verbs == {"evaluate", "simulate", "models", "export-model", "optimize"}
    both = {"simulate_json", "simulate_model_inchworm_json", "optimize_energy_json"}
    assert both | {"optimize_model_inchworm_json"} <= set(LIVE)  # both shapes of each


# -- planted failures ----------------------------------------------------------------------


def _planted() -> list[tuple[str, str, dict]]:
    """(what, verb, a wrong output) made from good records."""
    out = []

    def plant(what: str, name: str, change) -> None:
        data = copy.deepcopy(_record(name))
        change(data)
        out.append((f"{name}: {what}", RECORDS[name], data))

    plant("an extra key", "evaluate", lambda d: d.update(P_v=1.0))
    plant("a missing key", "evaluate", lambda d: d.pop("P_u"))
    plant("a string for a number", "evaluate", lambda d: d.update(V="4.19"))
    plant("a null for a number", "evaluate", lambda d: d.update(T2=None))
    plant("a missing interval", "evaluate_ranges", lambda d: d["ranges"].pop("u1"))
    plant("a string for an end", "evaluate_ranges", lambda d: d["ranges"]["L"].update(lo="0"))
    plant("values beside ranges", "evaluate_ranges", lambda d: d.update(P_u=1.0))
    plant("an extra key", "simulate", lambda d: d.update(model="paper"))
    plant("a missing key", "simulate_model_inchworm", lambda d: d.pop("periodic"))
    plant("a string in a mode", "simulate", lambda d: d["modes"][0].update(case="1"))
    plant("a wrong state", "simulate_model_inchworm", lambda d: d["modes"][0][0].update(state="x"))
    plant("a missing gap", "optimize_energy", lambda d: d.pop("gap"))
    plant("a string gap", "optimize_model_inchworm", lambda d: d.update(gap="0"))
    plant("a negative gap", "optimize_speed", lambda d: d.update(gap=-0.1))
    plant("a wrong status", "optimize_speed", lambda d: d.update(status="good"))
    plant(
        "an extra key in a nested object",
        "optimize_energy",
        lambda d: d["necessary_conditions"].update(extra=1),
    )
    plant("a segment of three", "optimize_energy", lambda d: d["segments"][0].append(1.0))
    plant("a missing key in a row", "models", lambda d: d["models"][0].pop("period"))
    plant("a number for a path", "export", lambda d: d["files"].append(3))
    plant("a wrong setting", "export_model_inchworm", lambda d: d.update(setting="fast"))
    plant("a row without agrees", "reproduce", lambda d: d["results"][0].pop("agrees"))
    plant("an unknown status", "derive", lambda d: d["register"][0].update(status="maybe"))
    plant("a number for a formula", "derive", lambda d: next(iter(
        next(iter(d["results"].values())).values())).update(sympy=1))  # fmt: skip
    return out


PLANTED = _planted()


@pytest.mark.parametrize("what, verb, data", PLANTED, ids=[p[0] for p in PLANTED])
def test_a_planted_wrong_output_fails(what, verb, data):
    assert _errors(verb, data), what


@pytest.mark.parametrize("name", ["capsule", "inchworm"])
def test_the_verified_route_validates_and_a_wrong_ball_fails(name, capsys):
    pytest.importorskip("flint", reason="python-flint (the verified extra) is not installed")
    argv = ["simulate", "--model", name, "--route", "verified", "--digits", "8", "--json"]
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert _errors("simulate", data) == []
    for change in (
        lambda d: d["enclosure"]["X"].pop("rad"),
        lambda d: d["enclosure"]["X"].update(rad=-1.0),
        lambda d: d["enclosure"]["X"].update(mid=1.0),
        lambda d: d.pop("enclosure"),
        lambda d: d.update(route="closed-form"),
    ):
        wrong = copy.deepcopy(data)
        change(wrong)
        assert _errors("simulate", wrong)
