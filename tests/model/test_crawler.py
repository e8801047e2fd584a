"""wormsym.model.crawler: crawler models (TOML, built-ins) and their simulation."""

import json
import os
import subprocess
import sys
import time
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from wormsym.app.cli import main
from wormsym.model import crawler
from wormsym.model.force import as_profile
from wormsym.model.params import ParameterError
from wormsym.simulate import crawler as runner
from wormsym.simulate.ivp import integrate_chain

R = Fraction
KEYS = (
    "X",
    "V",
    "block_displacement",
    "actuator_work",
    "actuator_work_positive",
    "dissipation",
    "excursion_min",
    "excursion_max",
    "E",
    "period_error",
    "periodic",
    "modes",
)


def _toml(n, period=6, extra="", block=None, actuators=None):
    """A valid N-block model file (travelling pulses), with optional edits."""
    lines = [f'name = "chain-{n}"', f"period = {period}", extra]
    for i in range(n):
        b = block(i) if block else f'mass = {1 + i % 3}\nf_fw = "1/10"\nf_bw = "{3 + i % 2}/2"'
        lines += ["[[block]]", b]
    acts = actuators if actuators is not None else n - 1
    for k in range(acts):
        shift = k % 3
        segs = [[1, 3], [2, -2], [3, 0]]
        segs = segs[shift:] + segs[:shift]
        lines += ["[[actuator]]", f"segments = {json.dumps(segs)}"]
    return "\n".join(lines) + "\n"


def _cli(args, capsys):
    rc = main(args)
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.parametrize("n", range(2, 11))
def test_schema_files_for_N_2_to_10(n, tmp_path, capsys):
    f = tmp_path / f"chain{n}.toml"
    f.write_text(_toml(n))
    rc, out, err = _cli(["simulate", "--model", str(f), "--periods", "3", "--json"], capsys)
    assert rc == 0, err
    rep = json.loads(out)
    for k in KEYS:
        assert k in rep
    assert rep["N"] == n and rep["periods"] == 3
    assert rep["route"] == "double"  # the default route: the event-driven one in doubles
    for k in ("block_displacement", "dissipation", "modes"):
        assert len(rep[k]) == n
    for k in ("actuator_work", "actuator_work_positive", "excursion_min", "excursion_max", "E"):
        assert len(rep[k]) == n - 1
    assert all(m["state"] in ("forward", "backward", "stuck") for ms in rep["modes"] for m in ms)
    # the report is the third period: t in [12, 18]; each block's modes tile it
    for ms in rep["modes"]:
        assert ms[0]["start"] == 12 and ms[-1]["end"] == 18
        assert all(a["end"] == b["start"] for a, b in zip(ms, ms[1:], strict=False))
    # the ODE route on the same chain (independent: solve_ivp, coupled state)
    m = crawler.read_model(f)
    exact = runner.simulate_model(m, periods=1).result
    st_ = integrate_chain(
        m.blocks,
        [as_profile(fc) for fc in m.forces(exact=False)],
        [float(x) for x in m.x0],
        [float(v) for v in m.v0],
        (0.0, float(m.period)),
    )
    np.testing.assert_allclose(st_[-1].x1, [float(x) for x in exact.final_state[0]], atol=1e-8)
    np.testing.assert_allclose(st_[-1].v1, [float(v) for v in exact.final_state[1]], atol=1e-8)
    W = np.sum([s.work for s in st_], axis=0)
    np.testing.assert_allclose(W, [float(w) for w in exact.actuator_work], atol=1e-8)


def test_paper_model_reproduces_wormsym_simulate(capsys):
    """The built-in paper model and today's `wormsym simulate` at the README's point."""
    from wormsym.design import EXAMPLE_POINT
    from wormsym.paper import reproduce

    # the example point uses the paper's constants (one reference: reproduce.PAPER)
    for k in ("T", "f_bw", "f_fw", "f_u"):
        assert float(getattr(EXAMPLE_POINT, k)) == getattr(reproduce.PAPER, k)
    flags = []
    for k in ("T", "f_bw", "f_fw", "f_u", "L", "T1", "u1", "v1", "Tmin"):
        flags += ["--" + k.replace("_", "-"), str(getattr(EXAMPLE_POINT, k))]
    rc, out, err = _cli(["simulate", *flags, "--json"], capsys)
    assert rc == 0, err
    old = json.loads(out)
    rc, out, err = _cli(["simulate", "--model", "paper", "--exact", "--json"], capsys)
    assert rc == 0, err
    new = json.loads(out)
    assert new["N"] == 2 and new["periods"] == 1 and new["periodic"] is True
    assert new["period_error"] == 0  # exact: the optimal gait closes exactly
    for k_new, k_old in (("X", "X"), ("V", "V"), ("kinetic_energy_change", None)):
        if k_old:
            assert new[k_new] == pytest.approx(old[k_old], rel=1e-12)
    assert new["E"][0] == pytest.approx(old["E"], rel=1e-12)
    assert new["E"][0] == 28  # E(T) = L exactly, rational arithmetic
    assert new["actuator_work"][0] == pytest.approx(old["actuator_work"], rel=1e-12)
    assert new["actuator_work_positive"][0] == pytest.approx(
        old["actuator_work_positive"], rel=1e-12
    )
    assert sum(new["dissipation"]) == pytest.approx(old["dissipation"], rel=1e-12)
    assert new["excursion_min"][0] == pytest.approx(old["d_min"], rel=1e-12)
    assert new["excursion_max"][0] == pytest.approx(old["d_max"], rel=1e-12)
    # each block's modes switch where the (independent) ODE route's regimes do
    from wormsym.design import simulate_gait

    ivp = simulate_gait(EXAMPLE_POINT, "optimal", route="ivp").result
    for i in range(2):
        names = {1: "forward", -1: "backward", 0: "stuck"}
        ref = []
        for p in ivp.pieces:
            if p.t1 > p.t0 and (not ref or ref[-1][1] != names[p.regime[i]]):
                ref.append((p.t0, names[p.regime[i]]))
        got = [(m["start"], m["state"]) for m in new["modes"][i]]
        assert [g[1] for g in got] == [r[1] for r in ref]
        np.testing.assert_allclose([g[0] for g in got], [r[0] for r in ref], atol=1e-7)


def _write(tmp_path, text):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    return str(p)


def _stroke_toml(*acts, n=2, period=4, extra=""):
    """A model of length actuators (each ``acts`` entry: the lines of one table)."""
    lines = [f"period = {period}"]
    for _ in range(n):
        lines += ["[[block]]", 'mass = 1\nf_fw = "1/10"\nf_bw = 1']
    for a in acts:
        lines += ["[[actuator]]", a]
    return "\n".join(lines) + "\n" + extra


LENGTH = 'kind = "length"\npoints = [[0, 1], [3, 2], [4, 1]]'

BAD_FILES = [
    ("wrong actuator count", lambda: _toml(3, actuators=1), "3 blocks need N - 1 = 2 actuator"),
    (
        "durations",
        lambda: _toml(2).replace("[[1, 3], [2, -2], [3, 0]]", "[[1, 3], [2, -2], [2, 0]]"),
        "actuator[0].segments: the durations sum to 5, not to the period 6",
    ),
    (
        "f_fw > f_bw",
        lambda: _toml(2, block=lambda i: 'mass = 1\nf_fw = 2\nf_bw = "3/2"'),
        "block[0]: f_fw <= f_bw is violated",
    ),
    (
        "mass",
        lambda: _toml(2, block=lambda i: f"mass = {-i}\nf_fw = 1\nf_bw = 2"),
        "block[0].mass must be > 0",
    ),
    ("non-finite", lambda: _toml(2, period="inf"), "period must be a finite number"),
    ("non-finite string", lambda: _toml(2, period='"nan"'), "period must be a finite number"),
    ("unknown top key", lambda: _toml(2, extra="colour = 3"), "unknown key 'colour'"),
    (
        "unknown block key",
        lambda: _toml(2, block=lambda i: "mass = 1\nf_fw = 1\nf_bw = 2\nradius = 1"),
        "unknown key block[0].radius",
    ),
    ("bool", lambda: _toml(2, period="true"), "period must be a number, got a bool"),
    ("fraction", lambda: _toml(2, period='"6/0"'), "period = 6/0: division by zero"),
    ("toml syntax", lambda: "period = = 3\n", "is not valid TOML"),
    ("missing key", lambda: 'name = "x"\nperiod = 1\n', "missing key 'block'"),
    ("one block", lambda: _toml(1, actuators=1), "a crawler needs N >= 2 blocks, got 1"),
    (
        "one-sided frictionless",
        lambda: _toml(2, block=lambda i: "mass = 1\nf_fw = 0\nf_bw = 1"),
        "block[0].f_fw must be > 0, got 0 (or f_fw = f_bw = 0: a frictionless block)",
    ),
    (
        "link to itself",
        lambda: _toml(2) + _link("spring", "[1, 1]"),
        "link[0].blocks = [1, 1] joins a block to itself",
    ),
    (
        "link to no block",
        lambda: _toml(2) + _link("spring", "[0, 2]"),
        "link[0].blocks[1] = 2: no such block (the blocks are 0 to 1)",
    ),
    (
        "stroke times",
        lambda: _stroke_toml('kind = "length"\npoints = [[0, 1], [3, 2], [2, 1], [4, 1]]'),
        "actuator[0].points: a stroke's times must increase strictly",
    ),
    (
        "stroke periodic",
        lambda: _stroke_toml('kind = "length"\npoints = [[0, 1], [3, 2], [4, 2]]'),
        "actuator[0].points: a stroke is periodic: d(T) = 2 must equal d(0) = 1",
    ),
    (
        "stroke period",
        lambda: _stroke_toml('kind = "length"\npoints = [[0, 1], [3, 2], [5, 1]]'),
        "actuator[0]: the stroke's last time is 5, not the period 4",
    ),
    (
        "stroke mean rate",
        lambda: _stroke_toml('kind = "length"\nd0 = 1\nrates = [[0, 1], [4, 1]]'),
        "actuator[0].rates: a stroke's rate must have zero mean",
    ),
    (
        "stroke form",
        lambda: _stroke_toml('kind = "length"\nsegments = [[4, 1]]'),
        "actuator[0]: a length actuator has points or d0 and rates, got segments",
    ),
    (
        "actuator kind",
        lambda: _stroke_toml('kind = "angle"\npoints = [[0, 1], [4, 1]]'),
        "actuator[0].kind must be one of 'force', 'length', got 'angle'",
    ),
    (
        "actuator kind list",
        lambda: _stroke_toml("kind = [1]\npoints = [[0, 1], [4, 1]]"),
        "actuator[0].kind must be one of 'force', 'length', got [1]",
    ),
    (
        "link kind list",
        lambda: _toml(2) + _link("[1]", "[0, 1]").replace('kind = "[1]"', "kind = [1]"),
        "link[0].kind must be one of 'spring', 'damper', got [1]",
    ),
    (
        "stroke point",
        lambda: _stroke_toml('kind = "length"\npoints = [[0, 1, 2], [4, 1]]'),
        "actuator[0].points[0] must be a pair [t, d]",
    ),
    (
        "mixed actuators",
        lambda: _stroke_toml(LENGTH, "segments = [[4, 1]]", n=3),
        "kind = 'length' mixed with kind = 'force' actuators",
    ),
    (
        "stroke with link",
        lambda: _stroke_toml(LENGTH) + _link("spring", "[0, 1]"),
        "springs and dampers with length actuators are not supported",
    ),
    (
        "stroke initial x",
        lambda: _stroke_toml(LENGTH, extra="[initial]\nx = [0, 2]\n"),
        "initial.x: x[1] - x[0] = 2 must equal the stroke's d(0) = 1 of actuator[0]",
    ),
    (
        "link kind",
        lambda: _toml(2) + _link("rope", "[0, 1]"),
        "link[0].kind must be one of 'spring', 'damper', got 'rope'",
    ),
    (
        "link stiffness",
        lambda: _toml(2) + _link("spring", "[0, 1]", stiffness="0"),
        "link[0].stiffness must be > 0, got 0",
    ),
    (
        "link damping",
        lambda: _toml(2) + _link("damper", "[0, 1]", damping='"-1/2"'),
        "link[0].damping must be > 0, got -1/2",
    ),
    (
        "link missing key",
        lambda: _toml(2) + '[[link]]\nkind = "spring"\nblocks = [0, 1]\nstiffness = 1\n',
        "link[0].rest_length is missing (a spring needs blocks, stiffness, rest_length)",
    ),
    (
        "link foreign key",
        lambda: _toml(2) + _link("damper", "[0, 1]") + "stiffness = 1\n",
        "unknown key link[0].stiffness (allowed: kind, blocks, damping)",
    ),
    (
        "link pair",
        lambda: _toml(2) + _link("damper", "[0]"),
        "link[0].blocks must be a pair [i, j] of block indices",
    ),
    (
        "link index",
        lambda: _toml(2) + _link("damper", '[0, "1"]'),
        "link[0].blocks[1] must be a block index (an integer), got '1'",
    ),
    (
        "link not a table",
        lambda: _toml(2, extra="link = [1]"),
        "link[0] must be a table, got int",
    ),
]


def _link(kind, blocks, stiffness="2", damping="3"):
    """A ``[[link]]`` table (appended after the last table of a model file)."""
    if kind == "damper":
        extra = f"damping = {damping}"
    elif kind == "spring":
        extra = f"stiffness = {stiffness}\nrest_length = 1"
    else:
        extra = "stiffness = 1"
    return f'[[link]]\nkind = "{kind}"\nblocks = {blocks}\n{extra}\n'


@pytest.mark.parametrize("case, text, msg", BAD_FILES, ids=[c[0] for c in BAD_FILES])
def test_bad_model_files_get_one_line(case, text, msg, tmp_path, capsys):
    path = _write(tmp_path, text())
    rc, out, err = _cli(["simulate", "--model", path, "--json"], capsys)
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("wormsym simulate: error: ")
    assert msg in err, err


def test_builtin_models(capsys):
    rc, out, err = _cli(["models"], capsys)
    assert rc == 0
    names = [line.split()[0] for line in out.splitlines()]
    assert names[0] == "paper" and {"three-piece", "inchworm", "wave-5"} <= set(names)
    for name in names[1:]:
        m = crawler.load_model(name)
        assert m.n >= 2 and len(m.actuators) == m.n - 1
    # the inchworm: neither block ever slides backward, D/X = 2 f_fw exactly (the floor)
    run = runner.simulate_model(crawler.load_model("inchworm"))
    r = run.result
    assert run.periodic and run.periods == 1
    assert all(m["state"] != "backward" for i in range(2) for m in r.modes(i))
    assert sum(r.dissipation) / r.com_distance == 2 * r.blocks[0].f_fw


def test_model_layer_and_simulator_import_no_sympy():
    import subprocess
    import sys

    code = (
        "import sys, wormsym.model.crawler, wormsym.simulate.crawler; "
        "wormsym.simulate.crawler.simulate_model(wormsym.model.crawler.load_model('three-piece'), "
        "periods=2); "
        "sys.exit('sympy' in sys.modules)"
    )
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0


def test_work_and_range_are_bounded(tmp_path, capsys):
    # a huge state: refused with one line (exact: cannot be reported; float: overflow)
    p = tmp_path / "huge.toml"
    p.write_text(
        'period = 1\n[[block]]\nmass = "1/1' + "0" * 300 + '"\nf_fw = 1\nf_bw = 2\n'
        '[[block]]\nmass = 1\nf_fw = 1\nf_bw = 2\n[[actuator]]\nsegments = [[1, "1e200"]]\n'
    )
    for extra in ([], ["--route", "rational"], ["--route", "ivp"]):
        rc, out, err = _cli(["simulate", "--model", str(p), "--periods", "1", *extra], capsys)
        assert rc == 2 and err.count("\n") == 1 and "float range" in err, err
    # more segment-periods than the simulator takes: refused before any work
    m = crawler.parse_model(
        {
            "period": 1,
            "block": [{"mass": 1, "f_fw": 1, "f_bw": 2}] * 2,
            "actuator": [{"segments": [[R(1, 2000), 1]] * 2000}],
        }
    )
    with pytest.raises(ParameterError, match="at most 1000000"):
        runner.simulate_model(m, periods=1000)
    rc, out, err = _cli(["simulate", "--model", "inchworm", "--periods", "1001"], capsys)
    assert rc == 2 and "[1, 1000]" in err


# -- model files: bounded work before any arithmetic (issue 18) ---------------------------


def _one_line_error(rc, out, err, needle=""):
    assert rc == 2 and out == "", err
    assert err.count("\n") == 1 and err.startswith("wormsym simulate: error: "), err
    assert len(err) <= 200, err  # the offending value (and the path) shortened
    assert needle in err, err


NUMBER_CASES = [
    ('"1e-400"', "period = 1e-400 is out of range (underflow"),
    ("1e-400", "period = 1e-400 is out of range (underflow"),  # a TOML float: not 0
    ("5e-324", "period = 5e-324 is out of range (underflow"),  # subnormal, as the CLI
    ('"1e999999999"', "(overflow"),
    ("1e999999999", "(overflow"),  # a TOML float: its text decides, not inf
    ('"1_000"', "got '1_000'"),  # no _ in number strings (TOML's own 1_000 is TOML)
    ('"\u0661\u0662"', "ASCII digits"),  # Arabic-Indic digits
    ('"\uff11"', "ASCII digits"),  # a fullwidth 1
    ("9" * 400, "is out of range (overflow"),  # an int beyond a double
    ("9" * 5000, "an integer is too long to convert"),  # beyond Python's int-string limit
    ('"' + "9" * 5000 + '"', "(5002 characters)"),
    ("[" + "9, " * 3000 + "]", "period must be a number, got list"),
    ("nan", "period must be a finite number"),
]


@pytest.mark.parametrize("text, needle", NUMBER_CASES, ids=[c[1][:30] for c in NUMBER_CASES])
def test_model_numbers_follow_the_cli_rules(text, needle, tmp_path, capsys):
    path = _write(tmp_path, _toml(2, period=text))
    t0 = time.process_time()
    rc, out, err = _cli(["simulate", "--model", path], capsys)
    assert time.process_time() - t0 < 5
    _one_line_error(rc, out, err, needle)


def test_model_numbers_in_range_are_exact():
    m = crawler.parse_model(
        {
            "period": "3e-300",  # tiny but a double: accepted, exact
            "block": [{"mass": 1, "f_fw": "1e300", "f_bw": 2e300}] * 2,
            "actuator": [{"segments": [["1e-300", 1], ["2e-300", 0]]}],
        }
    )
    assert m.period == R(3, 10**300) and m.blocks[0].f_bw == R(2 * 10**300)
    with pytest.raises(
        ParameterError,
        match=r"initial\.x\[0\] = 1/10.*\(312 characters\) is out of range \(underflow",
    ):
        crawler.parse_model(
            {
                "period": 1,
                "block": [{"mass": 1, "f_fw": 1, "f_bw": 1}] * 2,
                "actuator": [{"segments": [[1, 1]]}],
                "initial": {"x": [R(1, 10**309), 0]},
            }
        )


def _run_model(path, timeout=60):
    """``wormsym simulate --model path`` in a child process (a hang fails, not blocks)."""
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).parents[2])}
    p = subprocess.run(
        [sys.executable, "-m", "wormsym", "simulate", "--model", str(path)],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
    )
    return p.returncode, p.stdout, p.stderr


@pytest.mark.parametrize(
    "make, needle",
    [
        (lambda t: (os.mkfifo(t / "fifo.toml"), t / "fifo.toml")[1], "is a FIFO (named pipe)"),
        (lambda t: Path("/dev/zero"), "is a character device, not a regular file"),
        (lambda t: t, "is a directory, not a regular file"),
        (lambda t: t / "missing.toml", "does not exist"),
    ],
    ids=["fifo", "dev-zero", "directory", "missing"],
)
def test_special_files_are_refused_without_blocking(make, needle, tmp_path):
    path = make(tmp_path)
    if not path.exists() and needle != "does not exist":
        pytest.skip(f"{path} is not available here")
    rc, out, err = _run_model(path)
    _one_line_error(rc, out, err, needle)


def test_files_over_the_size_limit_are_refused_unread(tmp_path, capsys):
    big = tmp_path / "big.toml"
    with big.open("wb") as fh:  # sparse: nothing is written or read
        fh.truncate(crawler.MAX_FILE_BYTES + 1)
    rc, out, err = _cli(["simulate", "--model", str(big)], capsys)
    _one_line_error(rc, out, err, f"a model file has at most {crawler.MAX_FILE_BYTES}")
    bad = tmp_path / "latin1.toml"
    bad.write_bytes(b'name = "\xe9"\n')
    rc, out, err = _cli(["simulate", "--model", str(bad)], capsys)
    _one_line_error(rc, out, err, "not UTF-8")


def test_nesting_and_counts_are_bounded_before_parsing(tmp_path, capsys):
    deep = "[" * 500 + "1" + "]" * 500
    for text in (_toml(2, period=deep), "x = " + "{a = " * 500 + "1" + "}" * 500 + "\n"):
        t0 = time.process_time()
        rc, out, err = _cli(["simulate", "--model", _write(tmp_path, text)], capsys)
        assert time.process_time() - t0 < 5
        _one_line_error(rc, out, err, "nested more than 4 deep (line ")
    # the schema's own depth (4) and brackets inside strings and comments are fine
    text = (
        'name = "[[[[[{{{{"\ndescription = """]]]]\n[[[["""\nperiod = 6  # [[[[[[\n'
        "block = [{mass = 1, f_fw = 1, f_bw = 2}, {mass = 1, f_fw = 1, f_bw = 2}]\n"
        "actuator = [{segments = [[1, 3], [2, -2], [3, 0]]}]\n"
    )
    rc, out, err = _cli(["simulate", "--model", _write(tmp_path, text), "--json"], capsys)
    assert rc == 0, err
    assert json.loads(out)["model"] == "[[[[[{{{{"
    # a huge segment count: refused by the prescan, before tomllib builds the lists
    n = crawler.MAX_BRACKETS + 1
    text = _toml(2).replace("[[1, 3], [2, -2], [3, 0]]", "[" + "[1, 1], " * n + "]")
    t0 = time.process_time()
    rc, out, err = _cli(["simulate", "--model", _write(tmp_path, text)], capsys)
    assert time.process_time() - t0 < 5
    _one_line_error(rc, out, err, f"more than {crawler.MAX_BRACKETS} arrays and tables")
    # many keys or one long array: refused by the same count
    for text in (
        "".join(f"k{i} = 1\n" for i in range(crawler.MAX_VALUES + 1)),
        "x = [" + "1, " * (crawler.MAX_VALUES + 1) + "]\n",
    ):
        t0 = time.process_time()
        rc, out, err = _cli(["simulate", "--model", _write(tmp_path, text)], capsys)
        assert time.process_time() - t0 < 5
        _one_line_error(rc, out, err, f"more than {crawler.MAX_VALUES} keys and values")
    # and counted before any number is read (the segments here are not even numbers)
    segs = [["x", "y"]] * (crawler.MAX_SEGMENTS + 1)
    with pytest.raises(ParameterError, match=f"at most {crawler.MAX_SEGMENTS} segments in all"):
        crawler.parse_model(
            {
                "period": 1,
                "block": [{"mass": 1, "f_fw": 1, "f_bw": 1}] * 2,
                "actuator": [{"segments": segs}],
            }
        )
    with pytest.raises(ParameterError, match=f"at most {crawler.MAX_BLOCKS} blocks"):
        crawler.parse_model(
            {"period": 1, "block": [{}] * (crawler.MAX_BLOCKS + 1), "actuator": [{}]}
        )


def test_long_model_paths_and_names_get_one_short_line(tmp_path, capsys):
    rc, out, err = _cli(["simulate", "--model", "a" * 5000], capsys)
    _one_line_error(rc, out, err, "File name too long")
    rc, out, err = _cli(["simulate", "--model", str(tmp_path / ("b" * 5000 + ".toml"))], capsys)
    _one_line_error(rc, out, err, "File name too long")
    long_key = "k" * 3000
    rc, out, err = _cli(
        ["simulate", "--model", _write(tmp_path, _toml(2, extra=f"{long_key} = 1"))], capsys
    )
    _one_line_error(rc, out, err, "unknown key 'kkkk")
    rc, out, err = _cli(["simulate", "--model", "inchworm", "--periods", "9" * 5000], capsys)
    _one_line_error(rc, out, err, "--periods must be an integer in [1, 1000]")


# -- a property: any model file is a result or one line, exit 2, within a time budget --------


def _toml_value(v):
    """A TOML value's text (inline): ints, floats kept as written, strings, lists, tables."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, _Raw):
        return v.text
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)  # a TOML basic string (JSON escapes are TOML's)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(v)


class _Raw:
    """Text written into the file as it is (a TOML float such as ``1e-400``)."""

    def __init__(self, text):
        self.text = text

    def __repr__(self):
        return self.text


def _nested(depth, inner):
    return inner if depth == 0 else [_nested(depth - 1, inner)]


def _model_values():
    from hypothesis import strategies as st

    exps = st.sampled_from([-100000, -400, -324, -308, -1, 0, 1, 300, 308, 309, 400, 99999])
    floats = st.builds(lambda m, e: _Raw(f"{m}e{e}"), st.integers(1, 99), exps)
    huge_ints = st.integers(0, 4400).map(lambda n: _Raw("9" * max(n, 1)))
    words = st.sampled_from(["inf", "-inf", "nan"]).map(_Raw)
    texts = st.one_of(
        st.sampled_from(["9/4", "-7/2", "1/0", "1_000", "\u0661", "1e-400", "1e99999", " 2 "]),
        st.text(max_size=30),
        st.integers(0, 3000).map(lambda n: "1" * n),
    )
    scalars = st.one_of(
        st.integers(-(10**20), 10**20), floats, huge_ints, words, texts, st.booleans()
    )
    good = st.sampled_from([1, 2, 3, _Raw("0.5"), "1/2", "3/2", _Raw("1e-3"), "2.5e1"])
    # mostly valid numbers, so that later keys are reached too
    return st.one_of(good, good, good, good, scalars, scalars, st.lists(scalars, max_size=5))


def _model_file(draw):
    from hypothesis import strategies as st

    val = _model_values()
    n = draw(st.sampled_from([2, 3, 2, 1]))  # (hypothesis favours the first choices)
    period = draw(st.one_of(st.just(6), st.just(6), val))
    if draw(st.sampled_from([False] * 9 + [True])):  # deep nesting, now and then
        period = _nested(draw(st.integers(1, 600)), period)
    blocks = [
        {
            k: draw(st.one_of(st.just(d), val))
            for k, d in (("mass", 1), ("f_fw", _Raw("0.1")), ("f_bw", 1))
            if draw(st.sampled_from([True] * 9 + [False]))  # sometimes a key is missing
        }
        for _ in range(n)
    ]
    segs = draw(
        st.one_of(
            st.just([[1, 3], [2, -2], [3, 0]]),
            st.just([[6, 1]]),
            st.lists(st.lists(val, max_size=3), max_size=4),
            val,
        )
    )
    lines = [f"period = {_toml_value(period)}"]
    for b in blocks:
        lines += ["[[block]]", *(f"{k} = {_toml_value(x)}" for k, x in b.items())]
    for _ in range(max(n - 1 + draw(st.sampled_from([0, 0, 0, 1, -1])), 0)):
        lines += ["[[actuator]]", f"segments = {_toml_value(segs)}"]
    if draw(st.booleans()):
        lines += ["[initial]", f"x = {_toml_value(draw(st.lists(val, max_size=3)))}"]
    return "\n".join(lines) + "\n"


@pytest.mark.slow
def test_any_model_file_is_a_result_or_one_line(tmp_path_factory, capsys):
    from hypothesis import given, settings
    from hypothesis import strategies as st

    @settings(max_examples=150, deadline=None)
    @given(st.data())
    def check(data):
        text = _model_file(data.draw)
        path = tmp_path_factory.mktemp("m") / "drawn.toml"
        path.write_text(text)
        t0 = time.process_time()
        rc, out, err = _cli(["simulate", "--model", str(path), "--periods", "1"], capsys)
        assert time.process_time() - t0 < 10, text[:300]
        if rc == 0:  # a result; perhaps with warnings, one line each
            assert out and all(
                line.startswith(("wormsym simulate: warning: ", "wormsym simulate: note: "))
                for line in err.splitlines()
            ), err
        else:
            _one_line_error(rc, out, err)

    check()
    import resource

    # the memory budget: the peak of this whole process stays far below a runaway parse
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss < 3 * 2**20  # KiB


def _long_model_text(n: int = 4, segments: int = 300, seed: int = 3) -> str:
    """``n`` blocks, ``n - 1`` actuators of ``segments`` fraction-written segments each."""
    import random

    rnd = random.Random(seed)
    lines = ["period = 3"]
    for i in range(n):
        lines += ["[[block]]", f'mass = "{1 + R(i % 3, 2)}"', 'f_fw = "1/10"', "f_bw = 1"]
    unit = R(3, segments)
    for _ in range(n - 1):
        segs = []
        for _ in range(segments // 2):
            pair = rnd.choice([(unit / 2, 3 * unit / 2), (3 * unit / 2, unit / 2), (unit, unit)])
            segs += [f'["{d}", "{R(rnd.randint(-12, 12), 4)}"]' for d in pair]
        lines += ["[[actuator]]", "segments = [" + ", ".join(segs) + "]"]
    return "\n".join(lines) + "\n"


def test_exact_route_balances_energy_exactly_and_float_default_agrees(tmp_path, capsys):
    path = tmp_path / "long.toml"
    path.write_text(_long_model_text())
    m = crawler.read_model(path)
    # the breaks are the exact partial sums of the durations (rounded once for floats)
    for act in m.actuators:
        sums = [R(0)]
        for d, _ in act.segments:
            sums.append(sums[-1] + d)
        assert act.force(exact=True).breaks == tuple(sums)
        assert act.force(exact=False).breaks == tuple(float(s) for s in sums)
        assert sums[-1] == 3
    r = runner.simulate_model(m, periods=1, route="rational").result
    W, D, dKE = sum(r.actuator_work), sum(r.dissipation), r.kinetic_energy_change
    assert all(isinstance(x, Fraction) for x in (W, D, dKE))
    assert W == D + dKE and W != 0  # exactly, in rational arithmetic
    rc, out, err = _cli(
        ["simulate", "--model", str(path), "--periods", "1", "--exact", "--json"], capsys
    )
    assert rc == 0, err
    ex = json.loads(out)
    assert ex["route"] == "rational" and ex["energy_balance_residual"] == 0
    assert ex["actuator_work"] == [float(w) for w in r.actuator_work]
    rc, out, err = _cli(["simulate", "--model", str(path), "--periods", "1", "--json"], capsys)
    assert rc == 0, err
    fl = json.loads(out)
    assert fl["route"] == "double"
    scale = float(sum(abs(w) for w in r.actuator_work) + D)
    assert abs(fl["energy_balance_residual"]) <= 1e-12 * scale
    assert f"{abs(fl['energy_balance_residual']):.1e}" in fl["accuracy"]
    for k in ("block_displacement", "actuator_work", "dissipation", "excursion_min", "E"):
        np.testing.assert_allclose(fl[k], ex[k], rtol=1e-10, atol=1e-10)
    assert [[x["state"] for x in ms] for ms in fl["modes"]] == [
        [x["state"] for x in ms] for ms in ex["modes"]
    ]


def test_repeated_numbers_are_checked_where_they_first_occur():
    # a number written many times is parsed once; a bad one still names its first place
    segs = [["1/4", 1]] * 3 + [["1/4", "1e400"]] + [["1/4", "1e400"]]
    data = {
        "period": 1,
        "block": [{"mass": 1, "f_fw": 1, "f_bw": 2}] * 2,
        "actuator": [{"segments": segs[:4]}],
    }
    with pytest.raises(ParameterError, match=r"actuator\[0\]\.segments\[3\]\[1\] = 1e400"):
        crawler.parse_model(data)
    data["actuator"] = [{"segments": [["1/4", 1], ["1/4", [1]], ["1/4", 1], ["1/4", 1]]}]
    with pytest.raises(ParameterError, match=r"segments\[1\]\[1\] must be a number"):
        crawler.parse_model(data)
    data["actuator"] = [{"segments": [["1/4", 1], [0.25, True], ["1/4", 1], ["1/4", 1]]}]
    with pytest.raises(ParameterError, match=r"segments\[1\]\[1\] must be a number, got a bool"):
        crawler.parse_model(data)
