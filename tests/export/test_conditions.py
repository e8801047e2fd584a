"""wormsym.export.conditions: one table of templates, one function, every language.

The expected codes come from the declared conditions (wormsym.model.labels), not from the
module under test; the compiled and interpreted runs of each language are in
tests/export/test_languages.py.
"""

import re

import numpy as np
import pytest

from wormsym.export import conditions as cond
from wormsym.model import labels

N_CODES = len(cond.PARAMS) + len(labels.CONSTANT_RULES) + len(labels.GAIT_BOUNDS)

#: how each language fails with a code (not 0: "no condition violated")
FAILS = {
    "c": r"return ([1-9]\d*);",
    "fortran": r"wormsym_violation = ([1-9]\d*)",
    "octave": r"\) = ([1-9]\d*);",
    "julia": r"return ([1-9]\d*)$",
    "python": r"^ {12}return ([1-9]\d*)$",
}


def test_violation_codes_follow_the_declared_conditions():
    codes = cond.violation_codes()
    assert [c for c, _ in codes] == list(range(N_CODES + 1))
    assert codes[1][1] == "T must be finite"
    assert codes[len(cond.PARAMS) + 1][1] == labels.CONSTANT_RULES[0][3]
    assert codes[-1][1] == labels.BOUND_LABEL[labels.GAIT_BOUNDS[-1][0]]


@pytest.mark.parametrize("lang", sorted(cond.SYNTAX))
def test_every_language_checks_every_code_once_in_order(lang):
    text = cond.conditions(lang)["violation"]
    got = [int(m) for m in re.findall(FAILS[lang], text, flags=re.M)]
    assert got == list(range(1, N_CODES + 1)), lang
    assert "$" not in "".join(cond.conditions(lang).values())  # every field filled


def _python_namespace():
    """The Python conditions with stub bound formulas: every interval is (0, 10)."""
    ns = {"numpy": np}
    for _, _, lo, hi, _ in labels.GAIT_BOUNDS:
        for name, v in ((lo, 0.0), (hi, 10.0)):
            if name:
                ns[name] = lambda *a, v=v: v
    ns["E_min"], ns["E_max"] = (lambda *a: 4.0), (lambda *a: 6.0)
    exec(cond.conditions("python")["functions"], ns)
    return ns


def _code_of(label):
    return next(c for c, lab in cond.violation_codes() if lab == label)


def test_python_conditions_decide_the_declared_rules():
    ns = _python_namespace()
    ok = dict(T=1.0, f_bw=2.0, f_fw=1.0, f_u=3.0, L=5.0, T1=1.0, u1=1.0, v1=1.0, Tmin=1.0)

    def violation(**kw):
        return ns["violation"](*(ok | kw).values())

    assert violation() == 0 and ns["feasible"](*ok.values())
    assert violation(T=float("nan")) == _code_of("T must be finite")
    assert violation(f_fw=0.0) == _code_of("f_fw > 0")
    assert violation(f_bw=1.0) == _code_of("f_bw > f_fw (beta > 0)")
    assert violation(T1=10.0) == _code_of(labels.BOUND_LABEL["T1"])  # open: T1 < T1_hi
    assert violation(u1=10.0 * (1 + 1e-13)) == 0  # closed: within the band FEAS_REL
    assert violation(u1=10.0 * (1 + 1e-9)) == _code_of(labels.BOUND_LABEL["u1"])
    assert ns["attainable"](*ok.values())
    assert not ns["attainable"](*(ok | {"L": 7.0}).values())


def test_the_domain_text_states_the_band_and_every_code():
    text = cond.domain_text()
    assert f"FEAS_REL = {float(labels.FEAS_REL)!r}" in " ".join(text)
    starts = [int(line.split()[0]) for line in text if re.match(r"^ +\d+  ", line)]
    assert starts == list(range(N_CODES + 1))
    rst = cond.domain_text(rst=True)
    first = rst.index("   0  feasible: no condition is violated")
    assert rst[first - 1] == "" and rst[first - 2].endswith("(0: none)::")


def test_the_javascript_header_says_what_violation_returns():
    """JavaScript's violation(p) returns null or an object, not a code (0: none)."""
    from wormsym.export.languages import javascript_sources

    header = javascript_sources()["wormsym.js"].split("(function (root, factory)")[0]
    flat = " ".join(line.lstrip("/ ") for line in header.splitlines())
    assert "violation(p) returns null where no condition is violated, else an object" in flat
    assert "violation(p) is null (feasible(p))" in flat
    assert "(0: none)" not in flat and "violation(...) = 0" not in flat
    other = " ".join(cond.domain_text())
    assert "returns the code of the first violated condition (0: none)" in other
