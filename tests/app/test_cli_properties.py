"""Property test of the command line's error contract (README, "Errors").

Every run of ``wormsym`` on a drawn argument set must end in one of two ways:

- exit 0, stdout one parseable JSON object whose every number is finite (parsed with
  hooks that reject ``NaN``, ``Infinity`` and numbers beyond the float range), stderr
  empty or ``note:`` and ``warning:`` lines only;
- exit 2, stdout empty, stderr exactly one line ``wormsym <command>: error: ...``
  (naming the bad option when only one option was made bad);

never a traceback, an internal error (exit 1), a warning, or a run longer than
:data:`TIMEOUT` seconds of CPU time (``tests.guard.cpu_guard``: load does not trip it;
hypothesis' own deadline is off, as in the suite's profile, because the exact routes take
seconds per example on a loaded machine).
The CLI runs in-process through :func:`wormsym.app.cli.main` (fast); the closed pipe, which
needs a real file descriptor, runs in a subprocess.

Argument sets: feasible points of the gait drawn across time and force scales
(``T, T1, Tmin ~ a``; forces ``~ b``; velocities ``~ a b``; ``L ~ a^2 b``, the scaling of
``x'' = f`` with unit masses) and with ``eta = f_u/f_bw`` down to ``1 + 1e-6``, each value
written as a decimal, ``repr`` or an exact fraction; then, sometimes, one option replaced
by a bad text (huge, tiny, non-numeric, Unicode, inf/nan, malformed fractions, ...).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import re
import subprocess
import sys
import time
import warnings
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import HealthCheck, Phase, event, example, given, settings
from hypothesis import strategies as st

from tests.guard import cpu_guard
from wormsym import numeric
from wormsym.app.cli import main

#: CPU seconds one CLI run may take before it counts as a hang (the exact route takes a
#: few seconds per point; CPU time, so a loaded machine does not trip it)
TIMEOUT = float(os.environ.get("WORMSYM_PROPERTY_TIMEOUT", "120"))

GAIT = ("T", "f_bw", "f_fw", "f_u", "L", "T1", "u1", "v1", "Tmin")


def fast(n: int) -> settings:
    """Settings of a fast property (float routes, usage errors): it also shrinks."""
    return settings(
        max_examples=n,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
        phases=[Phase.explicit, Phase.reuse, Phase.generate, Phase.shrink],
    )


def slow(n: int) -> settings:
    """Settings of a slow property (exact routes): the suite's profile, no shrinking."""
    return settings(max_examples=n)


@pytest.fixture(scope="module", autouse=True)
def _warm():
    """Run the derivations once outside the per-run guard (cached per process)."""
    from wormsym.export import exact

    exact.formulas()


# -- the contract -------------------------------------------------------------------------


def _reject_constant(name):
    raise ValueError(f"non-finite JSON constant {name}")


def _finite_float(text):
    x = float(text)
    if not math.isfinite(x):
        raise ValueError(f"JSON number {text} is beyond the float range")
    return x


def run_cli(argv: list[str]):
    """``(status, stdout, stderr, warnings, seconds)`` of one in-process run."""
    out, err = io.StringIO(), io.StringIO()
    t0 = time.perf_counter()
    with (
        warnings.catch_warnings(record=True) as rec,
        contextlib.redirect_stdout(out),
        contextlib.redirect_stderr(err),
        cpu_guard(TIMEOUT, "a CLI run"),
    ):
        warnings.simplefilter("always")
        rc = main(argv)
    shown = [w for w in rec if not issubclass(w.category, DeprecationWarning)]
    return rc, out.getvalue(), err.getvalue(), shown, time.perf_counter() - t0


def check_contract(argv: list[str], json_out: bool = True, bad_option: str | None = None):
    """Run ``argv`` and assert the contract; return ``(status, JSON or None, seconds)``."""
    rc, out, err, warned, seconds = run_cli(argv)
    event(f"exit {rc}")
    where = f"\nwormsym {' '.join(argv)}\nexit {rc}\nstderr: {err!r}\nstdout: {out[:300]!r}"
    assert not warned, f"warnings reached the user: {[str(w.message) for w in warned]}{where}"
    assert "Traceback" not in err, where
    command = next((a for a in argv if not a.startswith("-")), "")
    if rc == 0:
        for line in err.splitlines():  # notes, warnings and progress lines ([k/n] step)
            assert line.startswith(
                (f"wormsym {command}: note: ", f"wormsym {command}: warning: ")
            ) or re.match(rf"wormsym {command}: \[\d+/\d+\] \S", line), where
        if not json_out:
            return rc, None, seconds
        data = json.loads(out, parse_constant=_reject_constant, parse_float=_finite_float)
        assert isinstance(data, dict) and data, where
        return rc, data, seconds
    assert rc == 2, f"exit {rc} is neither success (0) nor a clean error (2){where}"
    assert out == "", f"output before an error{where}"
    assert err.endswith("\n") and err.count("\n") == 1, f"not exactly one line{where}"
    assert err.startswith("wormsym"), where
    assert ": error: " in err and "internal error" not in err, where
    if bad_option is not None:
        names = (bad_option, "--" + bad_option.replace("_", "-"))
        assert any(n in err for n in names), f"the line does not name {bad_option}{where}"
    return rc, None, seconds


# -- strategies -----------------------------------------------------------------------------

BAD_TEXTS = [
    "",
    " ",
    "abc",
    "1/0",
    "0x10",
    "1_000",
    "9/4/2",
    "3/-4",
    "1e",
    "e5",
    "1.2.3",
    "--",
    "١٠",
    "-١٠",
    "١/٢",
    "²",
    "½",
    "５",
    "1e400",
    "-1e400",
    "1e-400",
    "-1e-400",
    "1e-320",
    "1" * 309,
    "-" + "9" * 400,
    "1/" + "1" * 400,
    "1e999999999",
    "-1e-999999999",
    "1" * 1200,
    "inf",
    "-inf",
    "+inf",
    "nan",
    "NaN",
    "Infinity",
    "-Infinity",
    "1e308",
    "-1e308",
    "1.8e308",
    "0",
    "-0",
    "0/7",
    "1e-300",
]

bad_text = st.one_of(
    st.sampled_from(BAD_TEXTS),
    st.text(max_size=6),
    st.integers(-(10**400), 10**400).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.fractions().map(str),
)


def _write(x: float, style: int) -> str:
    if style == 0:
        return repr(x)
    if style == 1:
        return f"{x:.6g}"
    f = Fraction(x)  # the float's exact value, as n/d
    g = f.limit_denominator(10**9)
    return str(g if g and abs(g - f) <= 1e-15 * abs(f) else f)


@st.composite
def gait_point(draw, scales: bool = True) -> dict[str, float]:
    """A point inside the derived intervals (relative positions), then scaled."""
    f_bw = draw(st.sampled_from([1.0, 1.5, 2.0]))
    rho = draw(st.sampled_from([0.1, 0.25, 0.5, 0.75]))
    eta = draw(
        st.one_of(
            st.sampled_from([2.0, 3.0, 5.0]),
            st.integers(1, 6).map(lambda k: 1.0 + 10.0**-k),
        )
    )
    p = dict(T=draw(st.sampled_from([4.0, 10.0, 12.0])), f_bw=f_bw, f_fw=rho * f_bw)
    p["f_u"] = eta * f_bw
    r = [draw(st.floats(0.05, 0.95)) for _ in range(4)]
    p["T1"] = r[0] * float(numeric.T1_hi(**p))
    lo, hi = float(numeric.u1_lo(**p)), float(numeric.u1_hi(**p))
    p["u1"] = lo + r[1] * (hi - lo)
    lo, hi = float(numeric.v1_lo(**p)), float(numeric.v1_hi(**p))
    p["v1"] = lo + r[2] * (hi - lo)
    lo, hi = float(numeric.Tmin_lo(**p)), float(numeric.Tmin_hi(**p))
    p["Tmin"] = lo + r[3] * (hi - lo)
    e_lo, e_hi = float(numeric.E_min(**p, L=1.0)), float(numeric.E_max(**p, L=1.0))
    lam = draw(st.sampled_from([-0.5, 0.0, 0.3, 0.7, 1.0, 1.5]))
    p["L"] = abs(e_lo + lam * (e_hi - e_lo)) or 1.0
    if scales:  # t -> a t, f -> b f: x'' = f keeps its form with v ~ a b, x ~ a^2 b
        a = 10.0 ** draw(st.sampled_from([0, 0, -3, 3, -30, 30, -100, 100]))
        b = 10.0 ** draw(st.sampled_from([0, 0, -3, 3, -30, 30, -100, 100]))
        dim = dict(T=a, T1=a, Tmin=a, f_bw=b, f_fw=b, f_u=b, u1=a * b, v1=a * b, L=a * a * b)
        p = {k: v * dim[k] for k, v in p.items()}
    return p


@st.composite
def gait_args(draw, scales: bool = True, bad_rate: int = 2):
    """``(argv tail, bad option or None)``: a written point, maybe one option made bad."""
    p = draw(gait_point(scales))
    texts = {k: _write(v, draw(st.integers(0, 2))) for k, v in p.items()}
    bad = None
    if draw(st.sampled_from([True] + [False] * bad_rate)):
        bad = draw(st.sampled_from(GAIT))
        texts[bad] = draw(bad_text)
    argv = []
    for k in GAIT:
        argv += ["--" + k.replace("_", "-"), texts[k]]
    return argv, bad


# -- evaluate -----------------------------------------------------------------------------


@pytest.mark.slow
@fast(100)
@given(gait_args(), st.booleans(), st.booleans())
@example(
    (
        [
            "--T",
            "10",
            "--f-bw",
            "1",
            "--f-fw",
            "1/10",
            "--f-u",
            "5",
            "--L",
            "1e400",
            "--T1",
            "1/3",
            "--u1",
            "5",
            "--v1",
            "-7",
            "--Tmin",
            "2",
        ],
        "L",
    ),
    True,
    False,
)
@example(
    (
        [
            "--T",
            "10",
            "--f-bw",
            "1",
            "--f-fw",
            "1/10",
            "--f-u",
            "5",
            "--L",
            "32",
            "--T1",
            "1/3",
            "--u1",
            "5",
            "--v1",
            "-inf",
            "--Tmin",
            "2",
        ],
        "v1",
    ),
    True,
    False,
)
@example(
    (
        [
            "--T",
            "١٠",
            "--f-bw",
            "1",
            "--f-fw",
            "1/10",
            "--f-u",
            "5",
            "--L",
            "32",
            "--T1",
            "1/3",
            "--u1",
            "5",
            "--v1",
            "-7",
            "--Tmin",
            "2",
        ],
        "T",
    ),
    False,
    True,
)
def test_evaluate_float_route(args, as_json, strict):
    argv, bad = args
    extra = (["--json"] if as_json else []) + (["--strict"] if strict else [])
    check_contract(["evaluate", *argv, *extra], json_out=as_json, bad_option=_bad(bad, argv))


def _bad(bad, argv):
    """The option a message must name: the bad one, if its text cannot be a valid number."""
    if bad is None:
        return None
    text = argv[argv.index("--" + bad.replace("_", "-")) + 1]
    try:
        x = Fraction(text) if text.isascii() else None
    except (ValueError, ZeroDivisionError):
        x = None
    if x is not None and (x == 0 or Fraction(2.3e-308) < abs(x) < Fraction(1.7e308)):
        return None  # a number in range: it may be infeasible, named by another rule
    return bad


@slow(15)
@given(gait_args(bad_rate=3), st.booleans(), st.booleans())
@example(
    (
        [
            "--T",
            "10",
            "--f-bw",
            "1",
            "--f-fw",
            "1/10",
            "--f-u",
            "5",
            "--L",
            "1e400",
            "--T1",
            "1/3",
            "--u1",
            "5",
            "--v1",
            "-7",
            "--Tmin",
            "2",
        ],
        "L",
    ),
    False,
    False,
)
def test_evaluate_exact_route(args, no_check, as_json):
    argv, bad = args
    extra = ["--exact"] + (["--no-check"] if no_check else []) + (["--json"] if as_json else [])
    check_contract(["evaluate", *argv, *extra], json_out=as_json, bad_option=_bad(bad, argv))


@st.composite
def infeasible_args(draw):
    """A paper-class point with one gait variable moved outside its interval or to 0."""
    p = draw(gait_point(scales=False))
    var = draw(st.sampled_from(["T1", "u1", "v1", "Tmin"]))
    p[var] = draw(st.sampled_from([0.0, -1.0, 0.5, 2.0, 5.0])) * (p[var] or 1.0) + draw(
        st.sampled_from([0.0, p["T"] / 2, -p["T"] / 2])
    )
    argv = []
    for k in GAIT:
        argv += ["--" + k.replace("_", "-"), _write(p[k], 2)]
    return argv


@slow(6)
@given(infeasible_args(), st.sampled_from(["evaluate", "simulate"]))
@example(
    [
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
        "45/11",
    ],
    "simulate",
)
def test_no_check_outside_the_conditions(argv, command):
    """``--no-check`` past the STEP 4 conditions: a result or one line naming what fails."""
    extra = (
        ["--exact", "--no-check", "--json"]
        if command == "evaluate"
        else ["--no-check", "--design", "constant", "--json"]
    )
    check_contract([command, *argv, *extra])


# -- simulate -----------------------------------------------------------------------------


@slow(12)
@given(
    gait_args(bad_rate=3),
    st.sampled_from(["double", "ivp"]),
    st.sampled_from(["optimal", "constant"]),
    st.sampled_from([None] * 6 + ["1e-6", "0", "-1", "nan", "1e400", "abc"]),
)
def test_simulate(args, route, design, rtol):
    argv, bad = args
    extra = ["--json", "--route", route, "--design", design]
    if rtol is not None:
        extra += ["--rtol", rtol]
    check_contract(["simulate", *argv, *extra], bad_option=_bad(bad, argv))


# -- export and reproduce: output folders --------------------------------------------------

OUT_KINDS = ("new", "existing folder", "file", "missing parent", "through a file", "", "blank")


def _out(tmp: Path, kind: str) -> str:
    (tmp / "a_file").write_text("x")
    (tmp / "a_folder").mkdir(exist_ok=True)
    return {
        "new": str(tmp / "out"),
        "existing folder": str(tmp / "a_folder"),
        "file": str(tmp / "a_file"),
        "missing parent": str(tmp / "no" / "such" / "out"),
        "through a file": str(tmp / "a_file" / "out"),
        "": "",
        "blank": "  ",
    }[kind]


LANGS = ("python", "c", "fortran", "julia", "octave", "javascript", "latex", "json")
BAD_OUT = [k for k in OUT_KINDS if k not in ("new", "existing folder")]


@fast(12)
@given(st.sampled_from(LANGS), st.sampled_from(BAD_OUT))
def test_export_bad_out_is_one_line_before_any_work(tmp_path_factory, lang, kind):
    tmp = tmp_path_factory.mktemp("export")
    cwd_before = sorted(os.listdir())
    rc, _, seconds = check_contract(["export", "--lang", lang, "--out", _out(tmp, kind)], False)
    assert rc == 2 and seconds < 5, "the folder must be checked before the code generation"
    assert sorted(os.listdir()) == cwd_before, "export wrote into the current folder"


@pytest.mark.slow
@slow(1)  # one sampled language per run: a valid export takes seconds (all: export/test_languages)
@given(st.sampled_from(LANGS), st.sampled_from(["new", "existing folder"]))
def test_export_writes_a_sampled_language(tmp_path_factory, lang, kind):
    tmp = tmp_path_factory.mktemp("export")
    out = _out(tmp, kind)
    rc, _, _ = check_contract(["export", "--lang", lang, "--out", out], json_out=False)
    assert rc == 0 and any(Path(out).iterdir())


@fast(10)
@given(st.sampled_from(BAD_OUT))
def test_reproduce_bad_out_is_one_line_before_any_work(tmp_path_factory, kind):
    """Bad folders fail at once (the valid runs are in paper/test_reproduce.py)."""
    tmp = tmp_path_factory.mktemp("reproduce")
    rc, _, seconds = check_contract(["reproduce", "--out", _out(tmp, kind)], json_out=False)
    assert rc == 2 and seconds < 5, "the folder must be checked before the computation"


# -- usage errors -------------------------------------------------------------------------

TOKENS = [
    "evaluate",
    "simulate",
    "--json",
    "--exact",
    "--no-check",
    "--strict",
    "--T",
    "--f-bw",
    "--L",
    "--v1",
    "--route",
    "ivp",
    "--method",
    "--design",
    "--rtol",
    "--out",
    "--lang",
    "--bogus",
    "-x",
    "-",
    "--",
    "5",
    "-5",
    "-inf",
    "1/3",
    "١",
    "--T=",
    "--json=1",
]


@fast(40)
@given(st.lists(st.sampled_from(TOKENS), max_size=8))
@example([])
@example(["nonsense"])
@example(["evaluate", "--T"])
def test_usage_errors_are_one_line(tokens):
    argv = [t for t in tokens if t not in ("evaluate", "simulate")]
    command = next((t for t in tokens if t in ("evaluate", "simulate")), None)
    if command is not None:
        argv = [command, *argv]
    elif tokens:
        argv = tokens
    check_contract(argv, json_out=False)


def test_help_exits_zero(capsys):
    assert main(["--help"]) == 0
    assert main(["evaluate", "--help"]) == 0
    assert "usage:" in capsys.readouterr().out


# -- closed pipes (real file descriptors: a subprocess) --------------------------------------

#: an attainable point (no warning on stderr)
POINT = "--T 10 --f-bw 1 --f-fw 1/10 --f-u 5 --L 32.261 --T1 1/3 --u1 17/4 --v1 -11/2 --Tmin 9/4"
POINT = POINT.split()


def test_closed_pipe_ends_quietly():
    """The reader is gone before the first write: EPIPE for certain, and no traceback."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "wormsym", "evaluate", *POINT, "--json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    proc.stdout.close()
    err = proc.stderr.read().decode()
    rc = proc.wait(timeout=10 * TIMEOUT)  # a hang guard only
    assert err == "" and rc == 141, (rc, err)


def test_pipe_into_head_ends_quietly():
    cmd = " ".join([sys.executable, "-m", "wormsym", "evaluate", *POINT, "--json"])
    r = subprocess.run(f"{cmd} | head -3", shell=True, capture_output=True, text=True)
    assert r.stderr == "" and len(r.stdout.splitlines()) == 3, r.stderr


def test_the_hang_guard_counts_cpu_time_not_the_wall_clock():
    """A loaded machine stretches the wall clock, not the CPU time a run uses."""
    from tests.guard import Hang

    with cpu_guard(0.5, "a sleep"):
        time.sleep(1.0)  # wall time passes; no CPU time is used
    # the backstop far off: on a machine loaded past ten processes a core, a busy loop
    # gets less than a tenth of one, and the default backstop (2 s) would come first
    with pytest.raises(Hang, match="more than 0.2 s of CPU time"):
        with cpu_guard(0.2, "a busy loop", wall_factor=1000):
            while True:
                pass
