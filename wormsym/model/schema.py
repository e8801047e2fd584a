"""The JSON Schema of crawler model files (``wormsym models --schema``).

The model file format is the one :func:`wormsym.model.crawler.parse_model` reads (see
:mod:`wormsym.model.crawler`): TOML with ``name``, ``period``, ``description``, one
``[[block]]`` table per block (``mass``, ``f_fw``, ``f_bw``), one ``[[actuator]]`` per
pair of neighbours (``segments``: ``[duration, force]`` pairs) and an optional
``[initial]`` table (``x``, ``v``) and any number of ``[[link]]`` tables (``kind =
"spring"`` with ``blocks``, ``stiffness``, ``rest_length``; ``kind = "damper"`` with
``blocks``, ``damping``). An editor that validates TOML against a JSON Schema
(for example with a ``#:schema`` comment or a schema association) checks a model as it
is typed.

What a JSON Schema cannot say is listed in the schema's ``description`` and in
:data:`BEYOND_SCHEMA`: rules that relate two values (``f_fw <= f_bw``, the durations of
each actuator summing to the period, ``N - 1`` actuators for ``N`` blocks, one initial
value per block) and a TOML ``nan``. The loader checks those; everything the schema
accepts is then either a model or one of those messages.
"""

from __future__ import annotations

from fractions import Fraction
from typing import TYPE_CHECKING

from wormsym.model.crawler import (
    ACTUATOR_FORMS,
    ACTUATOR_KEYS,
    BLOCK_KEYS,
    INITIAL_KEYS,
    LINK_KEYS,
    TOP_KEYS,
)

if TYPE_CHECKING:
    from wormsym.model.crawler import Actuator, Crawler

#: the largest finite double (a TOML ``inf`` is beyond it)
_MAX = 1.7976931348623157e308
#: a number written as a string: an integer, a fraction ``p/q`` (``q != 0``) or a decimal
NUMBER_PATTERN = r"^\s*[+-]?([0-9]+/0*[1-9][0-9]*|([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)\s*$"
#: the same, positive (a non-zero digit before anything but zeros and the point)
POSITIVE_PATTERN = (
    r"^\s*\+?(?=[0.]*[1-9])"
    r"([0-9]+/0*[1-9][0-9]*|([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)\s*$"
)
#: the loader's rules that a JSON Schema cannot express
BEYOND_SCHEMA = (
    "f_fw <= f_bw in every block",
    "a block has f_fw > 0 or is frictionless (f_fw = f_bw = 0)",
    "a link's two blocks exist and differ",
    "each actuator's durations sum to the period",
    "a stroke's times run from 0 to the period, strictly increasing, with d(T) = d(0) "
    "(rates: r(T) = r(0) and zero mean)",
    "the actuators are all force or all length; length actuators take no links and an "
    "initial.x that fits every d(0)",
    "N - 1 actuator tables for N blocks",
    "initial.x and initial.v have one value per block",
    "a TOML nan is not a number",
    "a number string's value lies in the range of a double (zero or 2.2e-308 to 1.8e308)",
    "the file is a regular file of at most 64 MiB, nested at most 4 deep",
)


#: the same, zero or positive
NONNEGATIVE_PATTERN = (
    r"^\s*\+?([0-9]+/0*[1-9][0-9]*|([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)\s*$"
)


def _nonnegative() -> dict:
    return {
        "anyOf": [
            {"type": "number", "minimum": 0, "maximum": _MAX},
            {"type": "string", "pattern": NONNEGATIVE_PATTERN, "maxLength": 1000},
        ]
    }


def _number(positive: bool = False) -> dict:
    if positive:
        return {
            "anyOf": [
                {"type": "number", "exclusiveMinimum": 0, "maximum": _MAX},
                {"type": "string", "pattern": POSITIVE_PATTERN, "maxLength": 1000},
            ]
        }
    return {
        "anyOf": [
            {"type": "number", "minimum": -_MAX, "maximum": _MAX},
            {"type": "string", "pattern": NUMBER_PATTERN, "maxLength": 1000},
        ]
    }


def model_schema() -> dict:
    """The JSON Schema (draft 2020-12) of a model file, as a dict."""
    block = {
        "type": "object",
        "description": "one block, rear to front: its mass and its asymmetric Coulomb "
        "friction (kinetic f_fw against forward sliding, f_bw against backward; "
        "0 < f_fw <= f_bw, or f_fw = f_bw = 0 for a frictionless block)",
        "properties": {
            "mass": {**_number(True), "description": "m > 0"},
            "f_fw": {
                **_nonnegative(),
                "description": "friction against forward sliding, > 0 (0: frictionless)",
            },
            "f_bw": {
                **_nonnegative(),
                "description": "friction against backward sliding, >= f_fw",
            },
        },
        "required": list(BLOCK_KEYS),
        "additionalProperties": False,
    }
    segment = {
        "type": "array",
        "description": "[duration > 0, signed force] (force > 0 pushes the two blocks apart)",
        "prefixItems": [_number(True), _number()],
        "minItems": 2,
        "maxItems": 2,
    }
    point = {
        "type": "array",
        "description": "[t, value]: a time from 0 to the period and the stroke's d (points) "
        "or rate (rates) there",
        "prefixItems": [_nonnegative(), _number()],
        "minItems": 2,
        "maxItems": 2,
    }
    points = {"type": "array", "items": point, "minItems": 2}
    forms = {
        ("force", ("segments",)): (
            "actuator k joins blocks k and k + 1: one period of a piecewise-constant force "
            "from t = 0; the durations sum to the period (kind = 'force' may be left out)",
            {"segments": {"type": "array", "items": segment, "minItems": 1}},
        ),
        ("length", ("points",)): (
            "a length actuator: d_k = x_{k+1} - x_k prescribed, piecewise linear through "
            "[t, d] points from t = 0 to the period, d(T) = d(0)",
            {"points": points},
        ),
        ("length", ("d0", "rates")): (
            "a length actuator: d_k prescribed, piecewise quadratic: d(0) = d0 and a "
            "continuous piecewise-linear rate through [t, rate] points from t = 0 to the "
            "period, r(T) = r(0), zero mean",
            {"d0": {**_number(), "description": "d_k(0)"}, "rates": points},
        ),
    }
    assert {k for k, _ in forms} == set(ACTUATOR_FORMS)
    actuator = {
        "description": "actuator k joins blocks k and k + 1: a force, or a prescribed length",
        "oneOf": [
            {
                "type": "object",
                "description": words,
                "properties": {"kind": {"const": kind}, **extra},
                "required": list(keys) if kind == "force" else ["kind", *keys],
                "additionalProperties": False,
            }
            for (kind, keys), (words, extra) in forms.items()
        ],
    }
    assert {k for f in forms for k in f[1]} | {"kind"} == set(ACTUATOR_KEYS)
    vector = {"type": "array", "items": _number(), "minItems": 2}
    pair = {
        "type": "array",
        "description": "[i, j]: two different blocks (0 is the rear); d = x_j - x_i",
        "items": {"type": "integer", "minimum": 0},
        "minItems": 2,
        "maxItems": 2,
    }
    kinds = {
        "spring": (
            "a linear spring: force stiffness * (x_j - x_i - rest_length) on block i, "
            "the opposite on block j",
            {
                "stiffness": {**_number(True), "description": "k > 0"},
                "rest_length": {**_number(), "description": "the rest value of x_j - x_i"},
            },
        ),
        "damper": (
            "a linear damper: force damping * (x_j' - x_i') on block i, the opposite on j",
            {"damping": {**_number(True), "description": "c > 0"}},
        ),
    }
    link = {
        "description": "a passive link between two blocks (any number, any two blocks)",
        "oneOf": [
            {
                "type": "object",
                "description": words,
                "properties": {"kind": {"const": kind}, "blocks": pair, **extra},
                "required": list(LINK_KEYS[kind]),
                "additionalProperties": False,
            }
            for kind, (words, extra) in kinds.items()
        ],
    }
    props = {
        "name": {"type": "string", "description": "a short name (default: the file's stem)"},
        "period": {**_number(True), "description": "the period T > 0"},
        "description": {"type": "string"},
        "block": {"type": "array", "items": block, "minItems": 2},
        "actuator": {"type": "array", "items": actuator, "minItems": 1},
        "initial": {
            "type": "object",
            "description": "the state at t = 0 (default: x_i = i, every block at rest)",
            "properties": {"x": vector, "v": vector},
            "additionalProperties": False,
        },
        "link": {"type": "array", "items": link},
    }
    assert tuple(props) == TOP_KEYS and tuple(props["initial"]["properties"]) == INITIAL_KEYS
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "wormsym crawler model",
        "description": "A dry-friction crawler of N >= 2 blocks on a line (TOML, read by "
        "wormsym.model.crawler). Numbers are integers, decimals, or strings holding an "
        'integer, a decimal or a fraction ("9/4"); they are read exactly. Checked by the '
        "loader, not by this schema: " + "; ".join(BEYOND_SCHEMA) + ".",
        "type": "object",
        "properties": props,
        "required": ["period", "block", "actuator"],
        "additionalProperties": False,
    }


def _text(x: Fraction) -> int | str:
    return int(x) if x.denominator == 1 else str(x)


def _actuator_mapping(a: Actuator) -> dict:
    st = a.stroke
    if st is None:
        return {"segments": [[_text(d), _text(f)] for d, f in a.segments]}
    if st.form == "points":
        return {
            "kind": "length",
            "points": [[_text(t), _text(d)] for t, d in zip(st.times, st.values, strict=True)],
        }
    rates = [*st.rates, st.rates[0]]
    return {
        "kind": "length",
        "d0": _text(st.start),
        "rates": [[_text(t), _text(r)] for t, r in zip(st.times, rates, strict=True)],
    }


def as_mapping(model: Crawler) -> dict:
    """A model as the contents of its model file (exact: fractions as strings).

    ``parse_model(as_mapping(m))`` is ``m`` again.
    """
    out = {
        "name": model.name,
        "period": _text(Fraction(model.period)),
        "description": model.description,
        "block": [{k: _text(Fraction(getattr(b, k))) for k in BLOCK_KEYS} for b in model.blocks],
        "actuator": [_actuator_mapping(a) for a in model.actuators],
        "initial": {
            "x": [_text(Fraction(c)) for c in model.x0],
            "v": [_text(Fraction(c)) for c in model.v0],
        },
    }
    if model.links:
        out["link"] = [
            {
                "kind": lk.kind,
                "blocks": list(lk.blocks),
                **{k: _text(Fraction(getattr(lk, k))) for k in LINK_KEYS[lk.kind][2:]},
            }
            for lk in model.links
        ]
    return out
