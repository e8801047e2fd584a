"""Exported code is tested by running it against the numpy evaluators.

C (gcc) and Fortran (gfortran) are compiled and called through ctypes; Octave files are
run by octave-cli, the JavaScript module by Node.js (node). `.ci/run` installs gfortran
and octave from Debian's packages; where a toolchain is missing the test is skipped and
says so. Julia is not in the registries reachable here: its output is checked by
structure only (every function defined once, balanced `function`/`end`), which this file
states rather than claims more.
"""

import ctypes
import json
import re
import shutil
import subprocess

import numpy as np
import pytest
import sympy as sp
from sympy.functions.elementary.piecewise import ExprCondPair

from wormsym import numeric
from wormsym.app.outputs import write_export
from wormsym.export import catalog
from wormsym.export import languages as export

RNG = np.random.default_rng(20261213)


def feasible_points(n=12):
    """Random feasible parameter points (placed inside the derived intervals)."""
    pts = []
    for _ in range(n):
        kw = dict(T=RNG.uniform(4, 12), f_bw=RNG.uniform(0.5, 2), f_u=0.0, L=RNG.uniform(5, 30))
        kw["f_fw"] = kw["f_bw"] * RNG.uniform(0.05, 0.8)
        kw["f_u"] = kw["f_bw"] * RNG.uniform(1.5, 6)
        kw["T1"] = RNG.uniform(0.05, 0.95) * numeric.T1_hi(**kw)
        kw["u1"] = numeric.u1_lo(**kw) + RNG.uniform(0.05, 0.95) * (
            numeric.u1_hi(**kw) - numeric.u1_lo(**kw)
        )
        kw["v1"] = numeric.v1_lo(**kw) + RNG.uniform(0.05, 0.95) * (
            numeric.v1_hi(**kw) - numeric.v1_lo(**kw)
        )
        kw["Tmin"] = numeric.Tmin_lo(**kw) + RNG.uniform(0.05, 0.95) * (
            numeric.Tmin_hi(**kw) - numeric.Tmin_lo(**kw)
        )
        pts.append({k: float(v) for k, v in kw.items()})
    return pts


POINTS = feasible_points()


def _compare(name, got, want):
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * (1 + abs(want)), err_msg=name)


def _condition_table():
    """The label of each violation code 1, 2, ... as the exports document it, built here
    from the one declared source of the conditions (not from the exporter)."""
    from wormsym.model import labels

    return (
        [f"{k} must be finite" for k in numeric.PARAMS]
        + [name for *_, name in labels.CONSTANT_RULES]
        + [labels.BOUND_LABEL[v] for v, *_ in labels.GAIT_BOUNDS]
    )


def first_violation(err) -> str:
    """numeric's message from its first violated condition on (it lists every one,
    ``N conditions are violated: <first> ...``, where several are)."""
    import re

    return re.sub(r"^\d+ conditions are violated: ", "", str(err))


def expected(kw):
    """``(violation code, attainable)`` at ``kw`` by wormsym.numeric (exact decisions).

    The code is that of the first condition numeric raises for (its message starts with
    the condition's label, or lists every violated condition in order, ``N conditions are
    violated: <first label> ...``); attainable is ``numeric.L_attainable`` where feasible.
    """
    from wormsym.model.params import ParameterError

    try:
        numeric.evaluate_all(**kw)
    except ParameterError as err:
        table = _condition_table()
        first = first_violation(err)
        codes = [c for c, lab in enumerate(table, start=1) if first.startswith(lab)]
        assert len(codes) == 1, (str(err), codes)
        return codes[0], False
    return 0, bool(numeric.L_attainable(**kw))


def _with_L(kw, L):
    return {k: (L if k == "L" else v) for k, v in kw.items()}


def condition_points():
    """Feasible points with L inside, at the edge of and outside [E_min, E_max], and
    points that break each input condition (non-finite inputs, each rule, each bound,
    and points within +-1e-13 and +-1e-11 relative of every bound)."""
    pts = []
    for kw in POINTS[:6]:
        lo, hi = float(numeric.E_min(**kw)), float(numeric.E_max(**kw))
        for L in (
            (lo + hi) / 2,
            hi * (1 + 1e-13),  # within the band: attainable
            hi * (1 + 1e-6) + 1e-9,
            lo * (1 - 1e-6) - 1e-9,
            hi + 5.0,
        ):
            if L > 0:
                pts.append(_with_L(kw, L))
    base = POINTS[0]
    for k in numeric.PARAMS:
        for bad in (float("nan"), float("inf"), -float("inf")):
            pts.append(dict(base, **{k: bad}))
    pts += [
        dict(base, f_fw=-0.1),
        dict(base, f_fw=0.0),
        dict(base, f_bw=-1.0),
        dict(base, f_bw=base["f_fw"] / 2),
        dict(base, f_bw=base["f_fw"]),
        dict(base, T=-1.0),
        dict(base, T=0.0),
        dict(base, L=0.0),
        dict(base, L=-3.0),
        dict(base, f_u=base["f_bw"]),
        dict(base, f_u=0.5 * base["f_bw"]),
        dict(base, T1=0.0),
        dict(base, T1=-0.1),
        dict(base, T1=1.5 * float(numeric.T1_hi(**base))),
    ]
    for var, lo, hi in (("u1", "u1_lo", "u1_hi"), ("v1", "v1_lo", "v1_hi")):
        lo_v, hi_v = getattr(numeric, lo)(**base), getattr(numeric, hi)(**base)
        pts += [
            dict(base, **{var: float(hi_v + 0.5 * (hi_v - lo_v) + 1e-3)}),
            dict(base, **{var: float(lo_v - 0.5 * (hi_v - lo_v) - 1e-3)}),
        ]
    tl, th = numeric.Tmin_lo(**base), numeric.Tmin_hi(**base)
    pts += [dict(base, Tmin=float(th + 0.5 * (th - tl) + 1e-3)), dict(base, Tmin=float(tl) / 2)]
    for T in ("10", "1/1000"):
        pts += [kw for kw, _, _ in _placed_points(T)]
    pts = [{k: float(p[k]) for k in numeric.PARAMS} for p in pts]  # the CLI order
    return pts, [expected(p) for p in pts]


@pytest.fixture(scope="module")
def conditions():
    pts, want = condition_points()
    codes = {c for c, _ in want}
    assert codes == set(range(len(_condition_table()) + 1)), "every code is exercised"
    assert sum(a for _, a in want) >= 6 and sum(c == 0 and not a for c, a in want) >= 6
    return pts, want


def _check_conditions(lang, pts, want, codes, attainable, labels=None):
    """Compare an export's violation codes and attainable flags with numeric's."""
    table = ["feasible: no condition is violated", *_condition_table()]
    for i, (kw, (code, att)) in enumerate(zip(pts, want, strict=True)):
        assert codes[i] == code, (lang, kw, codes[i], code)
        assert bool(attainable[i]) == att, (lang, kw, attainable[i], att)
        if labels is not None:
            assert labels[i] == table[code], (lang, labels[i], table[code])


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    root = tmp_path_factory.mktemp("export")
    for lang in export.LANGUAGES:
        write_export(lang, root / lang)
    return root


@pytest.fixture(scope="module")
def c_lib(exported):
    if not shutil.which("gcc"):
        pytest.skip("gcc not installed")
    d = exported / "c"
    lib = d / "libwormsym.so"
    subprocess.run(
        ["gcc", "-std=c99", "-Wall", "-Werror", "-O2", "-shared", "-fPIC", "-o", str(lib)]
        + [str(d / "wormsym.c"), "-lm"],
        check=True,
        cwd=d,
    )
    return ctypes.CDLL(str(lib))


@pytest.mark.slow
def test_c_through_ctypes(exported, c_lib):
    so = c_lib
    d = exported / "c"
    assert "#ifndef" in (d / "wormsym.h").read_text()
    for f in catalog.catalog():
        fn = getattr(so, "wormsym_" + f.name)
        fn.restype = ctypes.c_double
        fn.argtypes = [ctypes.c_double] * len(numeric.ARGS[f.name])
        for kw in POINTS:
            args = [kw[a] for a in numeric.ARGS[f.name]]
            _compare(f.name, fn(*args), getattr(numeric, f.name)(**kw))


def _nine(kw, conv=float):
    return [conv(kw[k]) for k in numeric.PARAMS]


@pytest.mark.slow
def test_c_conditions(conditions, c_lib):
    """wormsym_violation, _violation_label, _feasible, _attainable against numeric."""
    pts, want = conditions
    fns = {}
    for name, res in (("violation", ctypes.c_int), ("feasible", ctypes.c_int)):
        fns[name] = getattr(c_lib, "wormsym_" + name)
        fns[name].restype, fns[name].argtypes = res, [ctypes.c_double] * 9
    fns["attainable"] = c_lib.wormsym_attainable
    fns["attainable"].restype, fns["attainable"].argtypes = ctypes.c_int, [ctypes.c_double] * 9
    label = c_lib.wormsym_violation_label
    label.restype, label.argtypes = ctypes.c_char_p, [ctypes.c_int]
    codes = [fns["violation"](*_nine(kw)) for kw in pts]
    feas = [fns["feasible"](*_nine(kw)) for kw in pts]
    att = [fns["attainable"](*_nine(kw)) for kw in pts]
    labels = [label(c).decode() for c in codes]
    _check_conditions("c", pts, want, codes, att, labels)
    assert feas == [int(c == 0) for c in codes]
    assert label(-1) == label(len(_condition_table()) + 1) == b"unknown code"


@pytest.fixture(scope="module")
def fortran_lib(exported):
    if not shutil.which("gfortran"):
        pytest.skip("gfortran not installed (.ci/run installs it)")
    d = exported / "fortran"
    lib = d / "libwormsym_f.so"
    subprocess.run(
        [
            "gfortran",
            "-O2",
            "-shared",
            "-fPIC",
            "-ffree-line-length-none",
            "-o",
            str(lib),
            str(d / "wormsym.f90"),
        ],
        check=True,
        cwd=d,
    )
    return ctypes.CDLL(str(lib))


@pytest.mark.slow
def test_fortran_interfaces_compile(exported, fortran_lib):
    """A program that includes wormsym.h (the interfaces) and calls the new functions."""
    d = exported / "fortran"
    (d / "prog.f90").write_text(
        "program p\nimplicit none\ninclude 'wormsym.h'\n"
        "print *, wormsym_violation(10d0, 1d0, 0.1d0, 5d0, 28d0, 0.3d0, 3.75d0, -5d0, 2d0)\n"
        "print *, wormsym_feasible(10d0, 1d0, 0.1d0, 5d0, 28d0, 0.3d0, 3.75d0, -5d0, 2d0)\n"
        "print *, wormsym_attainable(10d0, 1d0, 0.1d0, 5d0, 28d0, 0.3d0, 3.75d0, -5d0, 2d0)\n"
        "end program\n"
    )
    subprocess.run(
        ["gfortran", "-fsyntax-only", "-ffree-line-length-none", "prog.f90"], check=True, cwd=d
    )


@pytest.mark.slow
def test_fortran_conditions(conditions, fortran_lib):
    """wormsym_violation, _feasible, _attainable (integer functions) against numeric."""
    pts, want = conditions
    fns = {}
    for name in ("violation", "feasible", "attainable"):
        fns[name] = getattr(fortran_lib, f"wormsym_{name}_")
        fns[name].restype = ctypes.c_int
        fns[name].argtypes = [ctypes.POINTER(ctypes.c_double)] * 9

    def call(name, kw):
        return fns[name](*(ctypes.byref(ctypes.c_double(x)) for x in _nine(kw)))

    codes = [call("violation", kw) for kw in pts]
    att = [call("attainable", kw) for kw in pts]
    _check_conditions("fortran", pts, want, codes, att)
    assert [call("feasible", kw) for kw in pts] == [int(c == 0) for c in codes]


@pytest.mark.slow
def test_fortran_through_ctypes(exported, fortran_lib):
    so = fortran_lib
    for f in catalog.catalog():
        fn = getattr(so, "wormsym_" + f.name.lower() + "_")  # gfortran name mangling
        fn.restype = ctypes.c_double
        fn.argtypes = [ctypes.POINTER(ctypes.c_double)] * len(numeric.ARGS[f.name])
        for kw in POINTS:
            args = [ctypes.byref(ctypes.c_double(kw[a])) for a in numeric.ARGS[f.name]]
            _compare(f.name, fn(*args), getattr(numeric, f.name)(**kw))


@pytest.mark.slow
def test_octave_files_run(exported):
    octave = shutil.which("octave-cli") or shutil.which("octave")
    if not octave:
        pytest.skip("octave not installed (.ci/run installs it)")
    d = exported / "octave"
    lines = ["format long;"]
    for f in catalog.catalog():
        for i, kw in enumerate(POINTS):
            args = ", ".join(repr(kw[a]) for a in numeric.ARGS[f.name])
            lines.append(f'printf("%s %d %.17g\\n", "{f.name}", {i}, wormsym_{f.name}({args}));')
    (d / "run_all.m").write_text("\n".join(lines) + "\n")
    out = subprocess.run(
        [octave, "--no-gui", "--quiet", "--no-window-system", "run_all.m"],
        cwd=d,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    seen = 0
    for line in out.splitlines():
        name, i, val = line.split()
        _compare(name, float(val), getattr(numeric, name)(**POINTS[int(i)]))
        seen += 1
    assert seen == len(catalog.catalog()) * len(POINTS)


def _octave_number(x):
    return {"nan": "NaN", "inf": "Inf", "-inf": "-Inf"}.get(repr(x), repr(x))


@pytest.mark.slow
def test_octave_conditions(exported, conditions):
    """wormsym_violation ([code, label]), _feasible, _attainable against numeric, point by
    point and once element-wise on arrays of all the points."""
    octave = shutil.which("octave-cli") or shutil.which("octave")
    if not octave:
        pytest.skip("octave not installed (.ci/run installs it)")
    pts, want = conditions
    d = exported / "octave"
    lines = []
    for i, kw in enumerate(pts):
        args = ", ".join(_octave_number(x) for x in _nine(kw))
        lines += [
            f"[c, lab] = wormsym_violation({args});",
            f'printf("%d %d %d %d %s\\n", {i}, c, wormsym_feasible({args}), '
            f"wormsym_attainable({args}), lab);",
        ]
    cols = {k: "[" + " ".join(_octave_number(kw[k]) for kw in pts) + "]" for k in numeric.PARAMS}
    arr = ", ".join(cols[k] for k in numeric.PARAMS)
    lines += [
        f"[c, lab] = wormsym_violation({arr});",
        f"a = wormsym_attainable({arr});",
        'printf("array %s\\n", num2str([c; a](:)\'));',
    ]
    (d / "run_conditions.m").write_text("\n".join(lines) + "\n")
    out = subprocess.run(
        [octave, "--no-gui", "--quiet", "--no-window-system", "run_conditions.m"],
        cwd=d,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.splitlines()
    rows = [line.split(" ", 4) for line in out if not line.startswith("array ")]
    assert [int(r[0]) for r in rows] == list(range(len(pts)))
    codes = [int(r[1]) for r in rows]
    _check_conditions("octave", pts, want, codes, [int(r[3]) for r in rows], [r[4] for r in rows])
    assert [int(r[2]) for r in rows] == [int(c == 0) for c in codes]
    (array,) = [line.split()[1:] for line in out if line.startswith("array ")]
    assert [int(x) for x in array] == [v for c, a in want for v in (c, int(a))]


def test_python_conditions(conditions):
    """violation, feasible, attainable of the generated module (wormsym/numeric/formulas.py,
    the Python export) against numeric's exact decisions."""
    from wormsym.numeric import formulas as gen

    pts, want = conditions
    codes = [gen.violation(*_nine(kw)) for kw in pts]
    att = [gen.attainable(*_nine(kw)) for kw in pts]
    labels = [gen.VIOLATION_LABELS[c] for c in codes]
    _check_conditions("python", pts, want, codes, att, labels)
    assert [gen.feasible(*_nine(kw)) for kw in pts] == [c == 0 for c in codes]
    assert gen.FEAS_REL == numeric.FEAS_REL


@pytest.mark.slow
def test_headers_state_the_domain(exported):
    """Each export's header states the validity domain and the code table; each formula
    has a comment or docstring with its meaning, paper label and inputs."""
    files = {
        "c": ["wormsym.h", "wormsym.c"],
        "fortran": ["wormsym.f90", "wormsym.h"],
        "julia": ["wormsym.jl"],
        "javascript": ["wormsym.js"],
        "octave": ["wormsym_violation.m"],
        "python": ["formulas.py"],
    }
    for lang, names in files.items():
        for name in names:
            text = (exported / lang / name).read_text()
            assert "Validity domain" in text and "eqn_excursion_compute_final_L" in text, name
            flat = " ".join(text.split())
            for code, label in enumerate(_condition_table(), start=1):
                assert f"{code} {label[:30]}" in flat, (lang, name, code)
    for f in catalog.catalog():
        args = ", ".join(numeric.ARGS[f.name])
        doc = f"{f.name}: {f.doc} (paper: {f.label}). Inputs: {args}. Valid where"
        for lang, name in (
            ("c", "wormsym.h"),
            ("julia", "wormsym.jl"),
            ("javascript", "wormsym.js"),
        ):
            flat = " ".join(
                re.sub(r"^\s*(//|\*)", "", x)
                for x in (exported / lang / name).read_text().splitlines()
            )
            assert doc in " ".join(flat.split()), (lang, f.name)
        m = (exported / "octave" / f"wormsym_{f.name}.m").read_text().splitlines()
        assert m[1].startswith("  % ")  # the help text follows the function line
        assert doc in " ".join(" ".join(re.sub(r"^\s*%", "", x) for x in m).split()), f.name


def _node(d, script):
    node = shutil.which("node")
    if not node:
        pytest.skip("node (Node.js) is not installed: the JavaScript export is not run")
    (d / "run_all.js").write_text(script)
    out = subprocess.run([node, "run_all.js"], cwd=d, capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


@pytest.mark.slow
def test_javascript_under_node(exported):
    d = exported / "javascript"
    pts = json.dumps(POINTS)
    res = _node(
        d,
        'const w = require("./wormsym.js");\n'
        f"const pts = {pts};\n"
        "const out = {};\n"
        "for (const n of w.NAMES) out[n] = pts.map((p) => w.evaluate(n, p));\n"
        "out.__violations = pts.map((p) => w.violation(p));\n"
        "console.log(JSON.stringify(out));\n",
    )
    assert [n for n in res if n != "__violations"] == [f.name for f in catalog.catalog()]
    for f in catalog.catalog():
        assert len(res[f.name]) == len(POINTS)
        for kw, got in zip(POINTS, res[f.name], strict=True):
            _compare(f.name, got, getattr(numeric, f.name)(**kw))
    assert res["__violations"] == [None] * len(POINTS)


@pytest.mark.slow
def test_javascript_feasible_and_attainable(exported, conditions):
    """violation (its code and label), feasible and attainable against numeric."""
    pts, want = conditions
    res = _node(
        exported / "javascript",
        'const w = require("./wormsym.js");\n'
        f"const pts = {json.dumps(pts)};\n"  # NaN, Infinity: JavaScript literals
        "console.log(JSON.stringify(pts.map((p) => {\n"
        "  const v = w.violation(p);\n"
        "  return [v === null ? 0 : v.code, v === null ? null : v.label, w.feasible(p),"
        " w.attainable(p)];\n"
        "})));\n",
    )
    codes = [r[0] for r in res]
    table = ["feasible: no condition is violated", *_condition_table()]
    labels = [table[0] if r[1] is None else r[1] for r in res]
    _check_conditions("javascript", pts, want, codes, [r[3] for r in res], labels)
    assert [r[2] for r in res] == [c == 0 for c in codes]


@pytest.mark.slow
def test_javascript_conditions_match_numeric(exported):
    """Each input condition, broken on purpose: JS names the condition numeric raises."""
    from wormsym.model.params import ParameterError

    base = POINTS[0]
    cases = [
        dict(base, f_fw=-0.1),
        dict(base, f_bw=base["f_fw"] / 2),
        dict(base, f_bw=base["f_fw"]),
        dict(base, T=-1.0),
        dict(base, L=0.0),
        dict(base, f_u=base["f_bw"]),
        dict(base, T1=1.5 * numeric.T1_hi(**base)),
    ]
    for var, lo, hi in (("u1", "u1_lo", "u1_hi"), ("v1", "v1_lo", "v1_hi")):
        lo_v, hi_v = getattr(numeric, lo)(**base), getattr(numeric, hi)(**base)
        cases += [
            dict(base, **{var: float(hi_v + 0.5 * (hi_v - lo_v) + 1e-3)}),
            dict(base, **{var: float(lo_v - 0.5 * (hi_v - lo_v) - 1e-3)}),
        ]
    tl, th = numeric.Tmin_lo(**base), numeric.Tmin_hi(**base)
    cases.append(dict(base, Tmin=float(th + 0.5 * (th - tl) + 1e-3)))
    cases = [{k: float(v) for k, v in c.items()} for c in cases]
    res = _node(
        exported / "javascript",
        'const w = require("./wormsym.js");\n'
        f"console.log(JSON.stringify({json.dumps(cases)}.map((p) => w.violation(p))));\n",
    )
    for kw, got in zip(cases, res, strict=True):
        with pytest.raises(ParameterError) as err:
            numeric.evaluate_all(**kw)
        assert got is not None, kw
        first = first_violation(err.value)
        assert first.startswith(got["label"]), (first, got["label"])


@pytest.mark.slow
def test_julia_structure_only(exported):
    """Julia cannot be installed here (not in the reachable registries): structure only."""
    text = (exported / "julia" / "wormsym.jl").read_text()
    names = re.findall(r"^function (wormsym_\w+)\(([^)]*)\)", text, re.M)
    extra = ["violation", "violation_label", "feasible", "attainable"]
    assert [n for n, _ in names] == ["wormsym_" + n for n in [*numeric.NAMES, *extra]]
    for (_, args), f in zip(names, catalog.catalog(), strict=False):
        assert [a.strip() for a in args.split(",")] == list(numeric.ARGS[f.name])
    assert len(re.findall(r"^end$", text, re.M)) == len(names)


@pytest.mark.slow
def test_latex_document(exported):
    text = (exported / "latex" / "wormsym_formulas.tex").read_text()
    assert text.count(r"\begin{dmath*}") == text.count(r"\end{dmath*}") == len(catalog.catalog())
    assert text.count("{") == text.count("}")
    for f in catalog.catalog():
        assert f.label.replace("_", r"\_") in text
    assert r"\begin{document}" in text and r"\end{document}" in text


@pytest.mark.slow
def test_json_records_round_trip(exported):
    recs = json.loads((exported / "json" / "wormsym_formulas.json").read_text())
    assert [r["name"] for r in recs] == [f.name for f in catalog.catalog()]
    from wormsym.paper.register import STATUSES

    for r, f in zip(recs, catalog.catalog(), strict=True):
        # ExprCondPair: the pieces of a Piecewise (the band guard of p_H, p_I, lambda_L)
        ns = dict(sp.__dict__, ExprCondPair=ExprCondPair)
        expr = sp.sympify(eval(r["srepr"], ns))  # noqa: S307 (our own srepr)
        assert sp.srepr(expr) == r["srepr"]
        assert [str(s) for s in sorted(expr.free_symbols, key=str)] == sorted(r["arguments"])
        assert r["status"] in STATUSES
        assert r["label"] == f.label


def test_unknown_language():
    with pytest.raises(ValueError, match="unknown language"):
        export.sources("cobol")


def _placed_points(T):
    """Points on each STEP 4 bound moved by relative offsets +-1e-13, +-1e-11 (exact).

    The base is rational (``T``, f_bw = 2, f_fw = 1, f_u = 4, L = 20); the variables
    before the one placed are at exact midpoints of their intervals, the bound's value
    ``b`` is the exact rational (generated ``NAME_exact``), the variable is ``b + s d |b|``
    with ``d = 10**-13`` or ``10**-11`` as a Fraction and ``s = +-1``, and the later
    variables are at the exact midpoints of their intervals there. Each point comes with
    what the rule of :mod:`wormsym.numeric` says (closed bound: met within ``FEAS_REL =
    1e-12`` relative; open ``T1 < T1_hi``: exact): ``(point, variable, violated)``.
    """
    from fractions import Fraction

    from wormsym.model.labels import GAIT_BOUNDS
    from wormsym.numeric import formulas as gen

    def ex(name, q):
        return Fraction(getattr(gen, name + "_exact")(*(q[a] for a in gen.ARGS[name])))

    def mid(var, q):
        lo_name, hi_name = {v: (lo, hi) for v, _, lo, hi, _ in GAIT_BOUNDS}[var]
        lo = Fraction(0) if lo_name is None else ex(lo_name, q)
        return (lo + ex(hi_name, q)) / 2

    base = dict(T=Fraction(T), f_bw=Fraction(2), f_fw=Fraction(1), f_u=Fraction(4), L=Fraction(20))
    order = [v for v, *_ in GAIT_BOUNDS]
    out = []
    for var, _, lo_name, hi_name, open_ in GAIT_BOUNDS:
        for end, name in (("lo", lo_name), ("hi", hi_name)):
            if name is None:  # T1 > 0: a bound at 0 has no relative offset
                continue
            for d in (Fraction(1, 10**13), Fraction(1, 10**11)):
                for outside in (False, True):
                    q = dict(base)
                    for v in order[: order.index(var)]:
                        q[v] = mid(v, q)
                    b = ex(name, q)
                    s = (1 if outside else -1) * (1 if end == "hi" else -1)
                    q[var] = b + s * d * abs(b)
                    for v in order[order.index(var) + 1 :]:
                        q[v] = mid(v, q)
                    violated = outside and (open_ or d > Fraction(numeric.FEAS_REL))
                    out.append(({k: float(x) for k, x in q.items()}, var, violated))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("T", ["10", "1/1000"])
def test_javascript_violation_band_is_numerics(exported, T):
    """violation(p) of the export and numeric agree at +-1e-13 and +-1e-11 (relative) of
    every bound: the same band (FEAS_REL, closed bounds), the open T1 bound exact, the
    same first violated label; both agree with the rule itself. At T = 1/1000 the bounds
    are about 1e-3: the former slack 1e-12 (|lo| + |hi| + 1) accepted 1e-11 outside."""
    from wormsym.model.labels import BOUND_LABEL
    from wormsym.model.params import ParameterError

    cases = _placed_points(T)
    assert len(cases) == 7 * 4  # six closed ends and T1_hi, two offsets, in and out
    res = _node(
        exported / "javascript",
        'const w = require("./wormsym.js");\n'
        f"const pts = {json.dumps([c for c, _, _ in cases])};\n"
        "console.log(JSON.stringify({feas: w.FEAS_REL, slack: w.SLACK,"
        " v: pts.map((p) => w.violation(p))}));\n",
    )
    assert res["feas"] == res["slack"] == numeric.FEAS_REL == 1e-12
    for (kw, var, violated), got in zip(cases, res["v"], strict=True):
        try:
            numeric.evaluate_all(**kw)
            num = None
        except ParameterError as err:
            num = first_violation(err)
        assert (num is not None) == violated, (var, kw, num)
        assert (got is not None) == violated, (var, kw, got)
        if violated:
            assert got["variable"] == var
            assert num.startswith(BOUND_LABEL[var]) and num.startswith(got["label"])


#: a point where the attainable band is one value (E_min = E_max; README): the guarded
#: p_H, p_I, lambda_L are 0 there (catalog.band_guard), their unguarded formulas 0/0
DEGENERATE = dict(T=10.0, f_bw=2.0, f_fw=1.0, f_u=4.0, L=5627 / 144, T1=5 / 6, u1=3.0, v1=-8.0)
DEGENERATE["Tmin"] = 1.0
GUARDED = ("p_H", "p_I", "lambda_L")


@pytest.mark.slow
def test_guarded_formulas_at_a_degenerate_band(exported, c_lib):
    """C and Octave return numeric's values (0) where the band is one value, not NaN."""
    from fractions import Fraction

    exact = {k: Fraction(v).limit_denominator(1000) for k, v in DEGENERATE.items()}
    want = {n: float(getattr(numeric, n)(**exact)) for n in GUARDED}
    assert want == {n: 0.0 for n in GUARDED}
    for n in GUARDED:
        fn = getattr(c_lib, "wormsym_" + n)
        fn.restype, fn.argtypes = ctypes.c_double, [ctypes.c_double] * 9
        assert fn(*_nine(exact)) == want[n], n
    octave = shutil.which("octave-cli") or shutil.which("octave")
    if not octave:
        pytest.skip("octave not installed (.ci/run installs it): C checked, Octave not")
    d = exported / "octave"
    args = ", ".join(repr(float(x)) for x in _nine(exact))
    (d / "run_degenerate.m").write_text(
        "".join(f'printf("%s %.17g\\n", "{n}", wormsym_{n}({args}));\n' for n in GUARDED)
    )
    out = subprocess.run(
        [octave, "--no-gui", "--quiet", "--no-window-system", "run_degenerate.m"],
        cwd=d,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    got = {name: float(v) for name, v in (line.split() for line in out.splitlines())}
    assert got == want


@pytest.mark.slow
def test_c_sources_of_some_formulas_are_the_whole_files_functions(exported):
    whole = (exported / "c" / "wormsym.c").read_text()
    some = export.c_sources(["T2", "P_u"])["wormsym.c"]

    def function(src, head):
        start = src.index(head)
        return src[start : src.index("\n}", start) + 2]

    for head in ("double wormsym_T2(", "double wormsym_P_u(", "int wormsym_attainable("):
        assert function(some, head) == function(whole, head), head
    assert "double wormsym_T3(" in whole and "double wormsym_T3(" not in some


def test_c_sources_refuses_a_name_that_is_no_formula():
    with pytest.raises(ValueError, match="no formula named 'T9'"):
        export.c_sources(["T2", "T9"])
