"""wormsym.numeric.validate: input validation and the error-bounded value behind numeric."""

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wormsym import numeric
from wormsym.model.labels import BOUND_LABEL, FEAS_REL
from wormsym.model.params import ParameterError
from wormsym.numeric import validate

#: the README's example point (T1 = 10/33, u1 = 15/4, Tmin = 459/220)
KW = dict(T=10, f_bw=1, f_fw=Fraction(1, 10), f_u=5, L=28, T1=Fraction(10, 33))


def test_call_bounds_the_value_of_a_simple_formula():
    # X = T u1 + T T1 d / 2 - T^2 f_fw d / (4 s) with d = f_bw - f_fw, s = f_bw + f_fw
    u1 = Fraction(15, 4)
    d, s = 1 - Fraction(1, 10), 1 + Fraction(1, 10)
    want = 10 * u1 + 10 * Fraction(10, 33) * d / 2 - 100 * Fraction(1, 10) * d / (4 * s)
    kw = {k: KW[k] for k in ("T", "f_bw", "f_fw", "T1")}
    got = validate.call("X", "raise", {**kw, "u1": u1})
    assert abs(got - float(want)) <= 1e-10 * abs(float(want))


def test_call_names_missing_parameters_and_ignores_the_placeholder():
    with pytest.raises(TypeError, match=r"X\(\) needs u1"):
        kw = {"T": 10, "f_bw": 1, "f_fw": 0.1, "T1": 0.3, "u1": validate.NEEDED}
        validate.call("X", "raise", kw)


def test_violations_and_the_nan_mode():
    bad = dict(T=10, f_bw=1, f_fw=2, T1=0.3, u1=1.0)  # f_fw > f_bw: violated
    assert bool(validate.violations(**bad))
    assert math.isnan(validate.call("X", "nan", bad))
    with pytest.raises(ParameterError, match="f_bw >= f_fw is violated"):
        validate.call("X", "raise", bad)
    arr = validate.violations(T=10, f_bw=1, f_fw=np.array([0.1, 2.0]))
    assert arr.tolist() == [False, True]
    with pytest.raises(ValueError, match="invalid must be"):
        validate.call("X", "skip", bad)


def test_the_band_is_the_one_declared_value():
    assert validate.FEAS_REL == FEAS_REL == 1e-12


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_non_finite_entry_of_a_large_grid_is_found(bad):
    """Above the coarse tier's size finiteness is read off min and max: one NaN or
    infinite entry among 10^4 still raises, or is the only NaN with ``invalid="nan"``."""
    T1 = np.linspace(0.1, 0.5, 10_000)
    T1[1234] = bad
    kw = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0)
    with pytest.raises(ParameterError, match="T1 must be finite"):
        validate.call("T3", "raise", {**kw, "T1": T1})
    out = validate.call("T3", "nan", {**kw, "T1": T1})
    assert np.flatnonzero(np.isnan(out)).tolist() == [1234]


# -- every violated condition at once; the admissible intervals ------------------------------

#: a point of one's own (f_fw = 1/5, f_u = 4) with u1, v1 and Tmin out of their intervals
OWN = dict(T=10, f_bw=1, f_fw=Fraction(1, 5), f_u=4, L=30, T1=Fraction(1, 3), u1=9, v1=-6)


def test_the_error_names_every_violated_condition():
    # by hand: T1_hi = min(T f_fw/(f_bw+f_fw), T f_fw/(f_bw+f_fw) (f_u-f_bw)/(f_bw+f_u)) = 1,
    # u1_hi = (T (f_bw-f_fw)(f_fw+f_u) - 2 T1 (f_bw+f_fw)(f_bw-f_fw)) / (4 (f_bw+f_fw)) = 103/15
    with pytest.raises(ParameterError) as e:
        validate.call("X", "raise", dict(OWN, Tmin=Fraction(9, 4)))
    msg = str(e.value)
    assert msg.startswith("3 conditions are violated: ") and "\n" not in msg
    for var in ("u1", "v1", "Tmin"):
        assert f"{BOUND_LABEL[var]} is violated" in msg, var
    assert BOUND_LABEL["T1"] not in msg
    assert "6.86666666667" in msg  # 103/15
    # one violated condition: its message alone, as before
    with pytest.raises(ParameterError, match=r"^eqn_bound_final_u is violated: u1 = 9 "):
        validate.call("X", "raise", {k: OWN[k] for k in ("T", "f_bw", "f_fw", "f_u", "T1", "u1")})
    # the constants' rules all at once, and only they (the bounds presuppose them)
    with pytest.raises(ParameterError) as e:
        validate.call("X", "raise", dict(OWN, T=-1, f_fw=2))
    assert str(e.value).startswith("2 conditions are violated: f_bw >= f_fw is violated")
    assert "T > 0 is violated" in str(e.value) and "eqn_bound" not in str(e.value)


def test_ranges_at_a_hand_computed_point():
    r = validate.ranges(dict(OWN, Tmin=Fraction(9, 4)))
    assert list(r) == ["T1", "u1", "v1", "Tmin", "L"]
    # by hand (see above): T1 in (0, 1); u1_lo = T (f_bw - f_fw)/4 - T1 (f_bw - f_fw)/2 = 28/15
    assert (r["T1"].lo, r["T1"].hi, r["T1"].lo_open, r["T1"].hi_open) == (0, 1, True, True)
    assert (r["u1"].lo, r["u1"].hi, r["u1"].lo_open) == (Fraction(28, 15), Fraction(103, 15), False)
    # v1_hi = -2 T1 f_bw - u1 = -29/3
    assert r["v1"].hi == Fraction(-29, 3) and r["v1"].given == ("T1", "u1")
    assert [k for k, x in r.items() if not x.inside] == ["u1", "v1", "Tmin", "L"]
    assert r["v1"].assumes == ("u1",) and r["T1"].assumes == ()
    assert r["Tmin"].empty and not r["u1"].empty
    assert r["u1"].side == "hi" and r["Tmin"].side == "lo"


def _point(data) -> dict:
    """A feasible point (small-denominator rationals) drawn inside the intervals in order."""
    frac = st.integers(1, 99).map(lambda k: Fraction(k, 100))
    c = dict(
        T=data.draw(st.integers(1, 20)),
        f_bw=1,
        f_fw=data.draw(st.integers(1, 9)) * Fraction(1, 10),
        f_u=1 + data.draw(st.integers(1, 90)) * Fraction(1, 10),
    )
    p = dict(c, L=1, T1=0, u1=0, v1=0, Tmin=0)
    for var in ("T1", "u1", "v1", "Tmin"):
        iv = validate.ranges(p, band=False)[var]
        p[var] = iv.lo + data.draw(frac) * (iv.hi - iv.lo)
    L = validate.ranges(p, band=False)["L"]
    p["L"] = L.lo + data.draw(frac) * (L.hi - L.lo)
    return p


def _first_violation(p: dict) -> str | None:
    """The label of the first violated condition by the exact check of ``evaluate_exact``."""
    try:
        numeric.evaluate_exact(p)
    except ParameterError as e:
        return str(e).split(" is violated")[0]
    return None


def _holds(var: str, p: dict) -> bool:
    """``var``'s own condition (and those before it) by the float path: only the parameters
    its bounds need are given, so the later bounds are not checked."""
    keys = ["T", "f_bw", "f_fw", "f_u", "T1"]
    keys += {"T1": [], "u1": ["u1"], "v1": ["u1", "v1"], "Tmin": ["u1", "Tmin"]}[var]
    return not bool(validate.violations(**{k: p[k] for k in keys}))


def test_ranges_agree_with_evaluate_at_random_points():
    """Inside each interval the parameter's condition holds (L: attainable); a relative step
    of 1e-9 beyond a closed end, or the end itself for an open one, is the named violation.
    The verdicts are evaluate's (``evaluate_exact``'s check, ``violations``, ``L_attainable``),
    never the ranges' own."""

    @settings(max_examples=40, deadline=None)
    @given(st.data())
    def check(data):
        p = _point(data)
        assert _first_violation(p) is None  # the drawn point is feasible
        rs = validate.ranges(p, band=False)
        assert all(r.inside for r in rs.values())
        t = data.draw(st.integers(0, 100)).__truediv__(100)
        for var, r in rs.items():
            x = r.lo + Fraction(t) * (r.hi - r.lo)
            if (x == r.lo and r.lo_open) or (x == r.hi and r.hi_open):
                x = (r.lo + r.hi) / 2
            q = dict(p, **{var: x})
            if var == "L":
                assert numeric.evaluate_exact(q)["L_attainable"]
            else:
                assert _holds(var, q), (var, x)
                if var in ("v1", "Tmin"):  # nothing after them depends on them
                    assert _first_violation(q) is None
            for end, sign in ((r.lo, -1), (r.hi, 1)):
                is_open = r.lo_open if sign < 0 else r.hi_open
                out = end if is_open else end + sign * abs(end) * Fraction(1, 10**9)
                if out == end and not is_open:  # an end at 0: step by 1e-9 absolute
                    out = end + sign * Fraction(1, 10**9)
                q = dict(p, **{var: out})
                if var == "L":
                    if out > 0:
                        assert not numeric.evaluate_exact(q)["L_attainable"], (var, out)
                    continue
                assert _first_violation(q) == BOUND_LABEL[var], (var, out)
                r_out = validate.ranges(q, band=False)[var]
                assert not r_out.inside and r_out.side == ("lo" if sign < 0 else "hi")

    check()


def test_the_float_band_decides_as_the_float_path():
    """Within FEAS_REL beyond a closed end the float path accepts, and so does band=True."""

    @settings(max_examples=20, deadline=None)
    @given(st.data())
    def check(data):
        p = _point(data)
        hi = validate.ranges(p)["Tmin"].hi
        for step, ok in ((Fraction(FEAS_REL) / 2, True), (Fraction(FEAS_REL) * 2, False)):
            q = dict(p, Tmin=hi + abs(hi) * step)
            assert validate.ranges(q)["Tmin"].inside is ok
            keys = ("T", "f_bw", "f_fw", "f_u", "T1", "u1", "Tmin")
            assert (not validate.violations(**{k: q[k] for k in keys})) is ok
        assert not validate.ranges(dict(p, Tmin=hi + abs(hi) * Fraction(FEAS_REL) / 2), band=False)[
            "Tmin"
        ].inside

    check()
