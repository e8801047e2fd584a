"""wormsym.model.schema: the JSON Schema of model files against the loader."""

import json
import tomllib
from fractions import Fraction

import pytest

from tests.model.test_crawler import BAD_FILES, _toml
from wormsym.app.cli import main
from wormsym.model import crawler, schema
from wormsym.model.params import ParameterError

jsonschema = pytest.importorskip(
    "jsonschema", reason="jsonschema is not installed (the test extra)"
)

STROKE_RULE = (
    "a stroke's times run from 0 to the period, strictly increasing, with d(T) = d(0) "
    "(rates: r(T) = r(0) and zero mean)"
)
KIND_RULE = (
    "the actuators are all force or all length; length actuators take no links and an "
    "initial.x that fits every d(0)"
)
#: BAD_FILES cases the schema cannot reject (BEYOND_SCHEMA), and the TOML syntax error
#: (no document to validate)
LOADER_ONLY = {
    "wrong actuator count": "N - 1 actuator tables for N blocks",
    "durations": "each actuator's durations sum to the period",
    "f_fw > f_bw": "f_fw <= f_bw in every block",
    "one-sided frictionless": "a block has f_fw > 0 or is frictionless (f_fw = f_bw = 0)",
    "link to itself": "a link's two blocks exist and differ",
    "link to no block": "a link's two blocks exist and differ",
    "stroke times": STROKE_RULE,
    "stroke periodic": STROKE_RULE,
    "stroke period": STROKE_RULE,
    "stroke mean rate": STROKE_RULE,
    "mixed actuators": KIND_RULE,
    "stroke with link": KIND_RULE,
    "stroke initial x": KIND_RULE,
}


def _validator():
    s = schema.model_schema()
    jsonschema.Draft202012Validator.check_schema(s)
    return jsonschema.Draft202012Validator(s)


def test_models_schema_prints_the_schema(capsys):
    assert main(["models", "--schema"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == schema.model_schema()
    assert set(printed["properties"]) == set(crawler.TOP_KEYS)


def test_every_builtin_model_is_valid():
    v = _validator()
    names = list(crawler.builtin_models())
    assert names[0] == "paper" and len(names) >= 4
    for name in names:
        m = crawler.load_model(name)
        data = schema.as_mapping(m)
        assert list(v.iter_errors(data)) == [], name
        assert crawler.parse_model(data) == m  # the mapping is the model, exactly
    for path in sorted(crawler.MODEL_DIR.glob("*.toml")):  # the files as written
        with path.open("rb") as fh:
            assert list(v.iter_errors(tomllib.load(fh))) == [], path.name


@pytest.mark.parametrize("case, text, msg", BAD_FILES, ids=[c[0] for c in BAD_FILES])
def test_the_model_file_error_cases(case, text, msg):
    v = _validator()
    try:
        data = tomllib.loads(text())
    except tomllib.TOMLDecodeError:
        assert case == "toml syntax"
        return
    with pytest.raises(ParameterError):
        crawler.parse_model(data)  # the loader refuses every case
    errors = list(v.iter_errors(data))
    if case in LOADER_ONLY:
        assert errors == [], case  # valid for the schema, and the schema says so:
        assert LOADER_ONLY[case] in schema.BEYOND_SCHEMA
        assert LOADER_ONLY[case] in schema.model_schema()["description"]
    else:
        assert errors, f"{case}: the schema accepts what the loader refuses ({msg})"


@pytest.mark.parametrize(
    "text, ok, positive",
    [
        ("9/4", True, True),
        (" 2.5 ", True, True),
        ("1e-3", True, True),
        (".5", True, True),
        ("+3", True, True),
        ("-7/2", True, False),
        ("0", True, False),
        ("0.000", True, False),
        ("0/5", True, False),
        ("0e5", True, False),
        ("6/0", False, False),
        ("1.5/2", False, False),
        ("abc", False, False),
        ("inf", False, False),
        ("nan", False, False),
        ("", False, False),
        ("\u0661\u0662", False, False),  # Arabic-Indic digits: the loader takes ASCII only
        ("1_000", False, False),
        ("1" * 1001, False, False),  # longer than the loader's 1000 characters
    ],
)
def test_number_strings_agree_with_the_loader(text, ok, positive):
    v_any = jsonschema.Draft202012Validator(schema._number())
    v_pos = jsonschema.Draft202012Validator(schema._number(True))
    assert v_any.is_valid(text) is ok and v_pos.is_valid(text) is positive
    try:
        value = crawler._number("x", text)
    except ParameterError:
        value = None
    assert (value is not None) is ok
    assert (value is not None and value > 0) is positive


def test_numbers_and_structure():
    v = _validator()
    base = tomllib.loads(_toml(3))
    assert v.is_valid(base)
    for bad in (
        {**base, "period": True},  # a bool is not a number
        {**base, "period": float("inf")},
        {**base, "period": -1},
        {**base, "block": base["block"][:1]},
        {**base, "actuator": [{"segments": [[1, 2, 3]]}]},
        {**base, "actuator": [{"segments": [[0, 2]]}]},
        {**base, "initial": {"x": [0, 1, 2], "w": [0, 0, 0]}},
    ):
        assert not v.is_valid(bad)
    assert v.is_valid({**base, "period": "6", "initial": {"x": ["0", "1/2", 2.5]}})
    assert crawler.parse_model({**base, "period": "6"}).period == Fraction(6)
