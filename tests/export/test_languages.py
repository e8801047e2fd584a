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


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    root = tmp_path_factory.mktemp("export")
    for lang in export.LANGUAGES:
        export.export(lang, root / lang)
    return root


def test_c_through_ctypes(exported):
    if not shutil.which("gcc"):
        pytest.skip("gcc not installed")
    d = exported / "c"
    lib = d / "libwormsym.so"
    subprocess.run(
        ["gcc", "-O2", "-shared", "-fPIC", "-o", str(lib), str(d / "wormsym.c"), "-lm"],
        check=True,
        cwd=d,
    )
    so = ctypes.CDLL(str(lib))
    assert "#ifndef" in (d / "wormsym.h").read_text()
    for f in catalog.catalog():
        fn = getattr(so, "wormsym_" + f.name)
        fn.restype = ctypes.c_double
        fn.argtypes = [ctypes.c_double] * len(numeric.ARGS[f.name])
        for kw in POINTS:
            args = [kw[a] for a in numeric.ARGS[f.name]]
            _compare(f.name, fn(*args), getattr(numeric, f.name)(**kw))


def test_fortran_through_ctypes(exported):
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
    so = ctypes.CDLL(str(lib))
    for f in catalog.catalog():
        fn = getattr(so, "wormsym_" + f.name.lower() + "_")  # gfortran name mangling
        fn.restype = ctypes.c_double
        fn.argtypes = [ctypes.POINTER(ctypes.c_double)] * len(numeric.ARGS[f.name])
        for kw in POINTS:
            args = [ctypes.byref(ctypes.c_double(kw[a])) for a in numeric.ARGS[f.name]]
            _compare(f.name, fn(*args), getattr(numeric, f.name)(**kw))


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


def _node(d, script):
    node = shutil.which("node")
    if not node:
        pytest.skip("node (Node.js) is not installed: the JavaScript export is not run")
    (d / "run_all.js").write_text(script)
    out = subprocess.run([node, "run_all.js"], cwd=d, capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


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
        assert str(err.value).startswith(got["label"]), (str(err.value), got["label"])


def test_julia_structure_only(exported):
    """Julia cannot be installed here (not in the reachable registries): structure only."""
    text = (exported / "julia" / "wormsym.jl").read_text()
    names = re.findall(r"^function (wormsym_\w+)\(([^)]*)\)", text, re.M)
    assert [n for n, _ in names] == ["wormsym_" + f.name for f in catalog.catalog()]
    for (_, args), f in zip(names, catalog.catalog(), strict=True):
        assert [a.strip() for a in args.split(",")] == list(numeric.ARGS[f.name])
    assert len(re.findall(r"^end$", text, re.M)) == len(names)


def test_latex_document(exported):
    text = (exported / "latex" / "wormsym_formulas.tex").read_text()
    assert text.count(r"\begin{dmath*}") == text.count(r"\end{dmath*}") == len(catalog.catalog())
    assert text.count("{") == text.count("}")
    for f in catalog.catalog():
        assert f.label.replace("_", r"\_") in text
    assert r"\begin{document}" in text and r"\end{document}" in text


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
            num = str(err)
        assert (num is not None) == violated, (var, kw, num)
        assert (got is not None) == violated, (var, kw, got)
        if violated:
            assert got["variable"] == var
            assert num.startswith(BOUND_LABEL[var]) and num.startswith(got["label"])
