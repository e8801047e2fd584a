"""wormsym.app.options: ``--json-schema`` acts while the command line is parsed."""

import argparse
import json

import pytest

from wormsym.app.options import JsonSchemaAction
from wormsym.verbs.schemas import schema


def _parser(prog: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=prog)
    p.add_argument("--needed", required=True)
    p.add_argument("--json-schema", action=JsonSchemaAction)
    return p


@pytest.mark.parametrize("verb", ["evaluate", "models"])
def test_it_prints_the_verb_schema_and_exits_0_without_the_required_options(verb, capsys):
    with pytest.raises(SystemExit) as exc:
        _parser(f"wormsym {verb}").parse_args(["--json-schema"])
    assert exc.value.code == 0
    assert json.loads(capsys.readouterr().out) == schema(verb)


def test_it_is_not_a_value_and_has_a_help_line():
    p = _parser("wormsym evaluate")
    ns = p.parse_args(["--needed", "x"])
    assert not hasattr(ns, "json_schema")
    assert "JSON Schema" in p.format_help()
