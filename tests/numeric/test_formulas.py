"""Generated numeric evaluators: up to date, equal to exact evaluation, validated."""

import math
import re
import subprocess
import sys
import warnings
from fractions import Fraction as Fr
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from gaits import points, scaled_points
from hypothesis import HealthCheck, given, settings

from wormsym import numeric
from wormsym.export import catalog, exact
from wormsym.export import languages as export
from wormsym.model.params import GaitParameters, ParameterError
from wormsym.model.symbols import CODE_NAME
from wormsym.numeric import validate

SHIPPED = Path(numeric.__file__).parent / "formulas.py"
KW = dict(T=10, f_bw=1, f_fw=0.1, f_u=5, L=28, T1=10 / 33, u1=15 / 4, v1=-655 / 132, Tmin=459 / 220)


@pytest.mark.slow  # 15 s: regenerates every formula (CI runs it; so does `wormsym export`)
def test_generated_module_is_up_to_date():
    """Fails when the derivations changed and `wormsym export --lang python --out
    wormsym/numeric` was not re-run."""
    assert SHIPPED.read_text() == export.python_source()


def test_every_catalogue_formula_has_an_evaluator():
    assert set(numeric.NAMES) == {f.name for f in catalog.catalog()}


@pytest.mark.slow
@given(points)
def test_numeric_equals_exact_rational_evaluation(p):
    kw = {CODE_NAME[s]: float(v) for s, v in p.vals.items()}
    for f in catalog.catalog():
        exact = f.expr.subs(p.vals)
        got = getattr(numeric, f.name)(**kw)
        np.testing.assert_allclose(got, float(exact), rtol=1e-11, atol=1e-12, err_msg=f.name)


def test_broadcasting_matches_scalar_calls():
    T1 = np.linspace(0.1, 0.5, 7)[:, None]
    Tm = np.linspace(0.5, 1, 5)[None, :]
    kw = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=28.0, u1=7.0)
    tlo = numeric.Tmin_lo(**kw, T1=T1)
    thi = numeric.Tmin_hi(**kw, T1=T1)
    Tmin = tlo + Tm * (thi - tlo)
    grid = numeric.P_u(**kw, T1=T1, Tmin=Tmin)
    assert grid.shape == (7, 5)
    for i in range(7):
        for j in range(5):
            assert grid[i, j] == numeric.P_u(**kw, T1=T1[i, 0], Tmin=Tmin[i, j])


def test_validation_names_the_bound_and_nan_option():
    u1 = np.array([3.75, 1.0, 3.75])
    with pytest.raises(ParameterError, match=r"eqn_bound_final_u .* index \(1,\).*\[2\.11"):
        numeric.P_u(**{**KW, "u1": u1})
    out = numeric.P_u(**{**KW, "u1": u1}, invalid="nan")
    assert np.isnan(out[1]) and np.isfinite(out[[0, 2]]).all()
    with pytest.raises(ParameterError, match="T1 must be finite"):
        numeric.T3(T=10, f_bw=1, f_fw=0.1, T1=np.nan)
    with pytest.raises(ParameterError, match="f_bw >= f_fw"):
        numeric.T2(T=10, f_bw=1, f_fw=2)
    with pytest.raises(ParameterError, match="eta > 1"):
        numeric.tau1(**{**KW, "f_u": 1})
    with pytest.raises(TypeError, match="needs"):
        numeric.P_u(T=10)
    with pytest.raises(TypeError, match="unknown parameter"):
        numeric.T2(T=10, f_bw=1, f_fw=0.1, rho=0.1)
    with pytest.raises(ParameterError, match="eqn_bound_final_T1"):
        numeric.T3(T=10, f_bw=1, f_fw=0.1, f_u=5, T1=0.7)


def test_L_attainable():
    assert numeric.L_attainable(**KW)
    assert not numeric.L_attainable(**{**KW, "L": 25.0})


@pytest.mark.parametrize("module", ["wormsym.numeric", "wormsym.simulate", "wormsym.app.cli"])
def test_fast_layers_do_not_import_sympy(module):
    code = f"import sys, {module}; assert 'sympy' not in sys.modules, 'sympy imported'"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_numeric_uses_no_sympy_expression_at_call():
    assert all(not isinstance(v, sp.Basic) for v in numeric.evaluate_all(**KW).values())


# --- float = exact on every key, across scales, eta -> 1+ and the bounds (issue 10) ---

REL = 1e-9  # the promised agreement (the float path guarantees numeric.TOL = 1e-10)
CLOSED = [(v, f"{v}_{e}") for v in ("u1", "v1", "Tmin") for e in ("lo", "hi")]


def _rel_distance(x, b):
    x, b = Fr(x), Fr(b)
    scale = max(abs(x), abs(b))
    return abs(x - b) / scale if scale else Fr(0)


def _in_band(kw, pairs):
    """Some ``x`` within ``numeric.FEAS_REL`` (relative) of its closed bound ``b``."""
    ex = {k: Fr(v) for k, v in kw.items()}
    return any(_rel_distance(ex[x], exact.value(b, ex)) <= Fr(numeric.FEAS_REL) for x, b in pairs)


def _exact_or_none(kw, check=True):
    try:
        return exact.evaluate(GaitParameters(**kw), check=check)
    except ParameterError:
        return None


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scaled_points())
def test_float_path_equals_exact_path_everywhere(kw):
    """Every key within 1e-9 (relative; exact zeros exactly), the same feasibility, the
    same L_attainable — except within FEAS_REL of a closed bound, which the float path
    counts as on it (and then its values still match the exact formulas there)."""
    want = _exact_or_none(kw)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            got = numeric.evaluate_point(**kw)
    except ParameterError:
        got = None
    if (want is None) != (got is None):
        assert got is not None and _in_band(kw, CLOSED), ("feasibility differs", kw)
        want = _exact_or_none(kw, check=False)
        if want is None:
            return
    if want is None:
        return
    for k, w in want.items():
        if k == "L_attainable":
            if got[k] != w:
                assert got[k] and _in_band(kw, [("L", "E_min"), ("L", "E_max")]), kw
            continue
        g, w = got[k], float(w)
        assert math.isfinite(g), (k, g, kw)
        assert abs(g - w) <= REL * abs(w), (k, g, w, kw)


def test_issue_reproducers():
    """The points of issue 10 where the float path was wrong, or accepted too much."""
    kw = dict(
        T=10,
        f_bw=1,
        f_fw=Fr(1, 10),
        f_u=Fr(1001, 1000),
        L=Fr(3778222158017519, 310224794880000),
        T1=Fr(5, 22011),
        u1=Fr(13212003, 5869600),
        v1=Fr(-3604001, 1600800),
        Tmin=Fr(39637791, 17617600),
    )
    for inputs in (kw, {k: float(v) for k, v in kw.items()}):  # both at their own inputs
        want = exact.evaluate(GaitParameters(**inputs))
        got = numeric.evaluate_point(**inputs)
        for key in ("p_H", "p_I", "lambda_L"):  # p_H was 2.346e-5 for 5.679e-5
            assert abs(got[key] - float(want[key])) <= 1e-9 * abs(float(want[key])), key
    small = dict(T=1e-12, f_bw=1, f_fw=0.1, f_u=5, L=2.8e-25, T1=3.0303e-14, u1=3.75e-13)
    with pytest.raises(ParameterError, match="eqn_bound_final_v"):
        numeric.evaluate_point(**small, v1=0.0, Tmin=2.0864e-13)
    with pytest.raises(ParameterError, match="eqn_bound_final_v"):
        numeric.evaluate_exact(GaitParameters(**small, v1=0.0, Tmin=2.0864e-13).as_dict())


def test_points_exactly_on_a_bound_agree():
    """L exactly E_max, Tmin exactly Tmin_hi, v1 exactly v1_hi: both paths accept."""
    kw = {k: Fr(v).limit_denominator(10**6) for k, v in KW.items()}
    kw["v1"] = exact.value("v1_hi", kw)  # sigma_H = 0 there
    kw["Tmin"] = exact.value("Tmin_hi", kw)
    kw["L"] = exact.value("E_max", kw)
    want = exact.evaluate(GaitParameters(**kw))
    got = numeric.evaluate_point(**kw)
    assert want["L_attainable"] is True and got["L_attainable"] is True
    assert want["sigma_H"] == 0 and got["sigma_H"] == 0
    assert numeric.L_attainable(**{**kw, "L": kw["L"] * (1 + Fr(1, 10**9))}) is np.False_


def test_bench_style_sweep_endpoints_are_feasible():
    """``lo + r (hi - lo)`` at r = 0 and 1 in float lands within rounding of the bounds."""
    kw = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=28.0, T1=np.linspace(0.05, 0.55, 9))
    u_lo, u_hi = numeric.u1_lo(**kw), numeric.u1_hi(**kw)
    for ru in (0.0, 0.3, 1.0):
        kw["u1"] = u_lo + ru * (u_hi - u_lo)
        v_lo, v_hi = numeric.v1_lo(**kw), numeric.v1_hi(**kw)
        lo, hi = numeric.Tmin_lo(**kw), numeric.Tmin_hi(**kw)
        for r in (0.0, 1.0):
            v1, Tmin = v_lo + r * (v_hi - v_lo), lo + r * (hi - lo)
            assert not np.any(numeric.violations(**kw, v1=v1, Tmin=Tmin))


# --- bad inputs: a ParameterError naming why, never a NaN, an OverflowError or a warning ---


@pytest.mark.parametrize(
    "value, message",
    [
        (10**400, "T = 1e\\+400 overflows floating point"),
        (None, "T must be a number, got None"),
        (True, "T must be a real number, got a bool"),
        (np.bool_(True), "T must be a real number, got a bool"),
        (10 + 0j, "T must be a real number, got a complex number"),
        (np.array([1 + 2j]), "complex"),
        (np.array([True]), "bools"),
        ("10", "T must be a number"),
        (Fr(1, 10**400), "underflows"),
        (math.inf, "T must be finite"),
    ],
)
def test_bad_api_inputs(value, message):
    with pytest.raises(ParameterError, match=message):
        numeric.T2(T=value, f_bw=1, f_fw=0.1)


def test_nan_entry_gives_nan_at_that_entry_only():
    T1 = np.array([0.3, np.nan, 0.2])
    out = numeric.T3(T=10, f_bw=1, f_fw=0.1, f_u=5, T1=T1, invalid="nan")
    assert np.isnan(out[1]) and np.isfinite(out[[0, 2]]).all()
    assert out[0] == numeric.T3(T=10, f_bw=1, f_fw=0.1, f_u=5, T1=0.3)
    with pytest.raises(ParameterError, match="T1 must be finite"):
        numeric.T3(T=10, f_bw=1, f_fw=0.1, f_u=5, T1=T1)


def test_huge_scales_give_finite_values_or_name_the_overflow():
    """f_u = 1e300: exact fallback, finite values, no RuntimeWarning."""
    kw = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=1e300)
    kw["T1"] = 0.5 * float(numeric.T1_hi(**kw))
    kw["u1"] = float(numeric.u1_lo(**kw) + numeric.u1_hi(**kw)) / 2
    kw["v1"] = float(numeric.v1_lo(**kw) + numeric.v1_hi(**kw)) / 2
    kw["Tmin"] = float(numeric.Tmin_lo(**kw) + numeric.Tmin_hi(**kw)) / 2
    kw["L"] = float(numeric.E_max(**{**kw, "L": 1.0}))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            vals = numeric.evaluate_point(**kw)
        except ParameterError as exc:
            assert "overflows floating point" in str(exc) or "undefined" in str(exc)
        else:
            assert all(math.isfinite(v) for k, v in vals.items() if k != "L_attainable")
            want = exact.evaluate(GaitParameters(**kw))
            for k in ("p_H", "p_I", "E_min", "E_max"):
                assert abs(vals[k] - float(want[k])) <= REL * abs(float(want[k])), k
    big = dict(T=1e10, f_bw=1, f_fw=0.1, f_u=1e300)  # V_max = T f_u beta / (4 alpha)
    with pytest.raises(ParameterError, match=r"V_max = 2\.04545e\+309 overflows floating point"):
        numeric.V_max(**big)
    # invalid="nan" too: NaN marks only what violations() flags, and an overflow is not that
    assert not numeric.violations(**big)
    with pytest.raises(ParameterError, match=r"V_max = 2\.04545e\+309 overflows floating point"):
        numeric.V_max(**big, invalid="nan")


def test_guide_json_key_list_is_the_output():
    """The evaluate guide's list of `evaluate --json` keys is exactly what the output has."""
    readme = (Path(__file__).parents[2] / "book" / "guide" / "evaluate.md").read_text()
    intro = r"`--json`\s+prints\s+one\s+JSON\s+object\s+with\s+the\s+keys\s"
    m = re.search(intro + r"(.*?)\.\s", readme, re.S)
    assert m, "book/guide/evaluate.md: the evaluate --json key list is missing"
    listed = re.findall(r"`([A-Za-z_0-9]+)`", m.group(1))
    assert listed == list(numeric.evaluate_point(**KW))


EXACT_GOOD = dict(T=10, f_bw=1, f_fw=Fr(1, 10), f_u=5, L=10, T1=Fr(1, 3), u1=5, v1=-7, Tmin=2)


@pytest.mark.parametrize(
    "change",
    [{"T1": 1}, {"u1": 1}, {"v1": -1}, {"Tmin": Fr(1, 2)}, {"f_u": 1}, {"f_fw": 0}, {"L": -1}],
)
def test_evaluate_exact_checks_as_the_derivation(change):
    """``numeric.evaluate_exact`` (no SymPy: the generated bound evaluators) rejects an
    infeasible point with the message of :func:`wormsym.derive.bounds.check_feasible`
    substituting into the derived bound expressions."""
    from wormsym.derive import bounds

    kw = {**EXACT_GOOD, **change}
    vals = {
        exact.SYMBOL_OF[k]: sp.Rational(Fr(v).numerator, Fr(v).denominator) for k, v in kw.items()
    }
    with pytest.raises(ParameterError) as want:
        bounds.check_feasible(vals)
    with pytest.raises(ParameterError) as got:
        numeric.evaluate_exact(kw)
    assert str(got.value) == str(want.value)


def test_evaluate_exact_is_exact_and_near_the_float_path():
    """Fractions (a float input taken at its binary value), within TOL of the error-bounded
    float path, the same keys; ``strict`` raises for an unattainable L."""
    got = numeric.evaluate_exact(KW)
    flt = numeric.evaluate_point(**KW)
    assert list(got) == list(flt)
    for k, v in got.items():
        if k == "L_attainable":
            assert v is flt[k]
            continue
        assert isinstance(v, Fr)
        assert abs(float(v) - flt[k]) <= numeric.TOL * abs(float(v)), k
    assert got["P_u"] == exact.value("P_u", {k: Fr(v) for k, v in KW.items()})
    with pytest.raises(ParameterError, match="eqn_excursion_compute_final_L"):
        numeric.evaluate_exact({**KW, "L": 25.0}, strict=True)


def test_two_tiers_agree_with_the_entries_on_large_grids():
    """On grids above ``_COARSE_MIN`` entries (the coarse first tier runs), values are
    within TOL of the exact formula also where the coarse bound cannot guarantee (near
    ``eta = 1``: second tier and exact fallback), and the bound checks decide as the
    per-entry path does on small slices, including entries exactly on and just beyond a
    bound."""
    assert validate._COARSE_MIN <= 64 * 64
    base = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=28.0)
    for c in (base, {**base, "f_u": 1.0 + 1e-7}):
        n = 64
        T1 = (np.linspace(0.05, 0.95, n) * numeric.T1_hi(**c))[:, None]
        u1 = 0.5 * (numeric.u1_lo(**c, T1=T1) + numeric.u1_hi(**c, T1=T1))
        lo, hi = numeric.Tmin_lo(**c, T1=T1, u1=u1), numeric.Tmin_hi(**c, T1=T1, u1=u1)
        r = np.linspace(-0.01, 1.01, n)[None, :]
        r[0, 1], r[0, -2] = 0.0, 1.0  # exactly on the bounds (within rounding)
        Tmin = lo + r * (hi - lo)
        kw = dict(**c, T1=T1, u1=u1, Tmin=Tmin)
        bad = numeric.violations(**kw)
        assert bad.any() and not bad.all()
        for i in range(0, n, 9):  # small slices: the per-entry path
            assert np.array_equal(
                bad[i], numeric.violations(**{**kw, "T1": T1[i], "u1": u1[i], "Tmin": Tmin[i]})
            )
        got = numeric.P_u(**kw, invalid="nan")
        assert np.array_equal(np.isnan(got), bad)
        for i, j in [(0, 1), (5, 30), (63, 62), (31, 2), (17, 47)]:
            if bad[i, j]:
                continue
            point = {
                **{k: Fr(v) for k, v in c.items()},
                "T1": Fr(T1[i, 0]),
                "u1": Fr(u1[i, 0]),
                "Tmin": Fr(Tmin[i, j]),
            }
            want = exact.value("P_u", {**point, "v1": 0})
            assert abs(Fr(got[i, j]) - want) <= Fr(numeric.TOL) * abs(want), (c, i, j)


def _grid(c: dict, n: int = 64) -> dict:
    """A feasible ``n x n`` grid of (T1, Tmin) at constants ``c``, ``u1`` and ``v1`` mid-range."""
    T1 = (np.linspace(0.05, 0.95, n) * numeric.T1_hi(**c))[:, None]
    u1 = 0.5 * (numeric.u1_lo(**c, T1=T1) + numeric.u1_hi(**c, T1=T1))
    v1 = 0.5 * (numeric.v1_lo(**c, T1=T1, u1=u1) + numeric.v1_hi(**c, T1=T1, u1=u1))
    lo, hi = numeric.Tmin_lo(**c, T1=T1, u1=u1), numeric.Tmin_hi(**c, T1=T1, u1=u1)
    Tmin = lo + np.linspace(0, 1, n)[None, :] * (hi - lo)
    return dict(**c, T1=T1, u1=u1, v1=v1, Tmin=Tmin)


BASE = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=28.0)


@pytest.mark.parametrize("c", [BASE, {**BASE, "f_u": 1.0 + 1e-7}], ids=["eta5", "eta1"])
def test_coarse_ratio_bounds_every_entry_and_keeps_the_value(c):
    """``NAME_coarse``'s one scalar ``R`` is at least every entry's ``e_i / |v_i|`` of
    ``NAME_bound`` with the same ``A`` (so ``R <= TOL`` guarantees what the per-entry
    bound guarantees), its value has the same bits, and the tier runs: at ``eta = 5``
    it settles ``P_u``, near ``eta = 1`` (cancellation) it must not."""
    kw = {k: np.broadcast_to(v, (64, 64)) for k, v in _grid(c).items()}  # every formula
    names = [n for n in numeric.NAMES if hasattr(numeric.formulas, n + "_coarse")]
    assert {"P_u", "W_T", "E_min", "tau1", "Tmin_lo", "Tmin_hi", "p_H", "lambda_L"} <= set(names)
    settled = set()
    for name in names:
        inp = validate._Inputs({k: kw[k] for k in numeric.ARGS[name]}, nan_ok=False)
        A = inp.coarse(name)
        assert A is not None, name
        args = [inp.a[k] for k in numeric.ARGS[name]]
        with np.errstate(all="ignore"):
            v0, R = getattr(numeric.formulas, name + "_coarse")(*args, A=A)
            v1, e = getattr(numeric.formulas, name + "_bound")(*args, A=A)
            v0, v1, e = np.broadcast_arrays(v0, v1, e)
            assert np.array_equal(v0, v1, equal_nan=True), name
            if math.isfinite(R):
                assert np.all(e <= R * np.abs(v0) * (1 + 1e-12)), name
        if R <= validate._R_MAX:
            settled.add(name)
    if c is BASE:
        assert {"P_u", "W_T", "Tmin_lo", "Tmin_hi", "p_H", "p_I", "lambda_L"} <= settled
    else:
        assert "P_u" not in settled


def test_the_scalar_tier_values_are_within_tol_of_the_exact_formulas():
    """Every formula on a 64 x 64 grid (the tiers for large grids) against its exact value
    from the derivation (:func:`wormsym.export.exact.value`) at a few entries."""
    kw = _grid(BASE)
    full = {k: np.broadcast_to(v, (64, 64)) for k, v in kw.items()}
    for name in numeric.NAMES:
        got = np.broadcast_to(getattr(numeric, name)(**kw), (64, 64))
        for i, j in [(0, 0), (5, 63), (63, 62), (31, 2), (17, 47)]:
            want = exact.value(name, {k: Fr(float(v[i, j])) for k, v in full.items()})
            assert abs(Fr(float(got[i, j])) - want) <= Fr(numeric.TOL) * abs(want), (name, i, j)


def test_a_guard_on_a_large_grid_takes_its_branch_as_at_one_point():
    """Where the band ``[E_min, E_max]`` is one value the guard gives ``p_H = p_I =
    lambda_L = 0`` (the guide's example point); on a grid of 4096 copies of it (large
    enough for the scalar tier, which must not take the main branch there) every entry is
    what the point gives."""
    point = dict(T=10, f_bw=2, f_fw=1, f_u=4, L=Fr(5627, 144), T1=Fr(5, 6), u1=3, v1=-8)
    grid = {**point, "Tmin": np.full(4096, 1.0)}
    for name in ("p_H", "p_I", "lambda_L"):
        one = getattr(numeric, name)(**point, Tmin=1)
        assert one == 0, name
        assert np.array_equal(getattr(numeric, name)(**grid), np.full(4096, one)), name
