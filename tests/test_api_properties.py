"""Property test of the Python API's error contract.

Every call of a public evaluator, of :class:`wormsym.model.params.GaitParameters` and of
:func:`wormsym.simulate.simulate` on drawn arguments -- feasible points across scales
and bad values (NaN, inf, huge ints and floats, subnormals, bools, None, complex,
strings, Unicode digits, arrays with one bad entry) -- either returns finite values or
raises :class:`~wormsym.model.params.ParameterError`: never another exception type, never a
warning (``warnings.simplefilter("error")``), never longer than :data:`TIMEOUT` seconds
of CPU time (``tests.guard.cpu_guard``: load does not trip it; hypothesis' deadline is off,
as in the suite's profile).

With ``invalid="nan"`` an evaluator returns NaN exactly where
:func:`wormsym.numeric.violations` flags the input, and finite values elsewhere.
"""

from __future__ import annotations

import contextlib
import math
import os
import subprocess
import sys
import warnings
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, event, example, given, settings
from hypothesis import strategies as st
from hypothesis.errors import InvalidArgument

from tests.guard import cpu_guard
from wormsym import numeric
from wormsym.model.params import GaitParameters, ParameterError
from wormsym.simulate import PiecewiseConstant, simulate

TIMEOUT = float(os.environ.get("WORMSYM_PROPERTY_TIMEOUT", "120"))
GAIT = ("T", "f_bw", "f_fw", "f_u", "L", "T1", "u1", "v1", "Tmin")


def fast(n: int) -> settings:
    """A fast property: also shrinks to a minimal failing example."""
    return settings(
        max_examples=n,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
        phases=[Phase.explicit, Phase.reuse, Phase.generate, Phase.shrink],
    )


@contextlib.contextmanager
def guarded():
    """Warnings are errors; a call over :data:`TIMEOUT` CPU seconds raises ``Hang``."""
    with cpu_guard(TIMEOUT, "an API call"), warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


def outcome(call):
    """``(value, None)`` or ``(None, ParameterError)``; any other exception propagates."""
    with guarded():
        try:
            return call(), None
        except ParameterError as exc:
            assert str(exc).strip() and "\n" not in str(exc).strip(), repr(exc)
            with contextlib.suppress(InvalidArgument):  # outside a hypothesis test
                event("ParameterError")
            return None, exc


def all_finite(x) -> bool:
    if isinstance(x, bool | np.bool_):
        return True
    if isinstance(x, int | Fraction):
        return True
    a = np.asarray(x)
    return a.dtype.kind in "biuf" and bool(np.all(np.isfinite(a)))


# -- values ---------------------------------------------------------------------------------

BAD_VALUES = [
    math.nan,
    math.inf,
    -math.inf,
    10**400,
    -(10**400),
    Fraction(1, 10**400),
    1e308,
    -1e308,
    5e-324,
    1e-320,
    0,
    0.0,
    -0.0,
    True,
    False,
    None,
    1 + 2j,
    complex(3, 0),
    "5",
    "9/4",
    "abc",
    "",
    "١٠",
    "1e400",
    "nan",
    [],
    [1.0, math.nan],
    [[1.0], [2.0, 3.0]],
    np.array([1.0, np.inf]),
    "1" * 5000,
    object(),
]


@st.composite
def point(draw) -> dict[str, float]:
    """A feasible point of the paper's class, placed by relative positions, then scaled."""
    f_bw = draw(st.sampled_from([1.0, 1.5, 2.0]))
    rho = draw(st.sampled_from([0.1, 0.25, 0.5, 0.75]))
    eta = draw(
        st.one_of(st.sampled_from([2.0, 3.0, 5.0]), st.integers(1, 6).map(lambda k: 1 + 10.0**-k))
    )
    p = dict(T=draw(st.sampled_from([4.0, 10.0, 12.0])), f_bw=f_bw, f_fw=rho * f_bw)
    p["f_u"] = eta * f_bw
    r = [draw(st.floats(0.05, 0.95)) for _ in range(4)]
    with guarded():
        p["T1"] = r[0] * float(numeric.T1_hi(**p))
        lo, hi = float(numeric.u1_lo(**p)), float(numeric.u1_hi(**p))
        p["u1"] = lo + r[1] * (hi - lo)
        lo, hi = float(numeric.v1_lo(**p)), float(numeric.v1_hi(**p))
        p["v1"] = lo + r[2] * (hi - lo)
        lo, hi = float(numeric.Tmin_lo(**p)), float(numeric.Tmin_hi(**p))
        p["Tmin"] = lo + r[3] * (hi - lo)
        e_lo, e_hi = float(numeric.E_min(**p, L=1.0)), float(numeric.E_max(**p, L=1.0))
    lam = draw(st.sampled_from([0.0, 0.3, 1.0, 1.5]))
    p["L"] = abs(e_lo + lam * (e_hi - e_lo)) or 1.0
    a = 10.0 ** draw(st.sampled_from([0, 0, -3, 3, -30, 30, -150, 150]))
    b = 10.0 ** draw(st.sampled_from([0, 0, -3, 3, -30, 30, -150, 150]))
    dim = dict(T=a, T1=a, Tmin=a, f_bw=b, f_fw=b, f_u=b, u1=a * b, v1=a * b, L=a * a * b)
    return {k: v * dim[k] for k, v in p.items()}


@st.composite
def kwargs(draw, arrays: bool = True) -> dict:
    """A point with, sometimes, some values replaced by bad ones or by arrays."""
    p: dict = dict(draw(point()))
    for k in draw(st.lists(st.sampled_from(GAIT), max_size=2, unique=True)):
        p[k] = draw(st.sampled_from(BAD_VALUES))
    if arrays and draw(st.booleans()):
        k = draw(st.sampled_from(GAIT))
        if isinstance(p[k], float):
            p[k] = np.array([p[k], p[k] * draw(st.sampled_from([1.0, 0.5, 2.0, -1.0, math.nan]))])
    return p


# -- numeric --------------------------------------------------------------------------------

EVALUATORS = [*numeric.NAMES, "evaluate_all", "L_attainable"]


@fast(120)
@given(st.sampled_from(EVALUATORS), kwargs(), st.sampled_from(["raise", "nan"]), st.booleans())
@example("T2", dict(T=10**400, f_bw=1.0, f_fw=0.1), "raise", False)
@example(
    "p_H",
    dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=1e300, L=10.0, T1=0.1, u1=1.0, v1=-1.0, Tmin=2.0),
    "raise",
    False,
)
@example("T2", dict(T=np.array([10.0, np.nan]), f_bw=1.0, f_fw=0.1), "nan", False)
@example("T2", dict(T=None, f_bw=1.0, f_fw=0.1), "raise", False)
@example("T2", dict(T=True, f_bw=1.0, f_fw=0.1), "raise", False)
@example("T2", dict(T=10 + 0j, f_bw=1.0, f_fw=0.1), "raise", False)
def test_numeric_finite_or_parameter_error(name, kw, invalid, only_needed):
    fn = getattr(numeric, name)
    if only_needed and name in numeric.ARGS:  # else every parameter: the extra are checked too
        kw = {k: v for k, v in kw.items() if k in numeric.ARGS[name]}
    value, err = outcome(lambda: fn(invalid=invalid, **kw))
    if err is not None:
        return
    values = value if isinstance(value, dict) else {name: value}
    if invalid == "raise":
        for k, v in values.items():
            assert all_finite(v), f"{name}: {k} = {v!r} is not finite at {kw!r}"
        return
    bad, verr = outcome(lambda: numeric.violations(**kw))
    assert verr is None, f"{name} returned, violations() raised {verr!r} at {kw!r}"
    for k, v in values.items():
        if k == "L_attainable":
            continue
        a = np.asarray(v, dtype=float)
        m = np.broadcast_to(np.asarray(bad), np.broadcast_shapes(a.shape, np.shape(bad)))
        a = np.broadcast_to(a, m.shape)
        assert np.all(np.isnan(a[m])), f"{name}: {k} not NaN where flagged, at {kw!r}"
        assert np.all(np.isfinite(a[~m])), f"{name}: {k} = {a!r} not finite where valid {kw!r}"


# -- params ---------------------------------------------------------------------------------


@fast(80)
@given(kwargs(arrays=False))
@example(dict(T="١٠", f_bw=1, f_fw="1/10", f_u=5, L=32, T1="1/3", u1=5, v1=-7, Tmin=2))
@example(dict(T=10**400, f_bw=1, f_fw="1/10", f_u=5, L=32, T1="1/3", u1=5, v1=-7, Tmin=2))
def test_gait_parameters_finite_or_parameter_error(kw):
    value, err = outcome(lambda: GaitParameters(**kw))
    if err is None:
        for k, v in value.as_dict().items():
            assert not isinstance(v, bool) and isinstance(v, int | float | Fraction), (k, v)
            assert isinstance(v, int | Fraction) or math.isfinite(v), (k, v)


def test_gait_parameters_huge_exponent_is_refused_quickly():
    """``"1e999999999"`` must not build the integer ``10**999999999`` (minutes, ~400 MB)."""
    code = (
        "from wormsym.model.params import GaitParameters, ParameterError\n"
        "try:\n"
        "    GaitParameters(T=10, f_bw=1, f_fw=0.1, f_u=5, L='1e999999999', T1=0.3, u1=5,"
        " v1=-7, Tmin=2)\n"
        "except ParameterError as e:\n"
        "    print('ParameterError', e)\n"
    )
    try:
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=20)
    except subprocess.TimeoutExpired:
        pytest.fail("GaitParameters(L='1e999999999') did not return within 20 s")
    assert r.returncode == 0 and r.stdout.startswith("ParameterError"), (r.stdout, r.stderr)


# -- simulate -------------------------------------------------------------------------------

moderate = st.floats(-10, 10)
extreme = st.sampled_from([0.0, 1e-300, 1e300, -1e300, 1e-8, math.nan, math.inf, 10**400])
number = st.one_of(moderate, extreme)


def mostly(good, bad, k: int = 4):
    """``good`` about ``k`` times as often as ``bad``."""
    return st.sampled_from([True] * k + [False]).flatmap(lambda g: good if g else bad)


@st.composite
def force(draw):
    n = draw(st.integers(1, 4))
    steps = draw(st.lists(st.floats(1e-3, 3.0), min_size=n, max_size=n))
    if draw(st.integers(0, 7)) == 0:
        steps[draw(st.integers(0, n - 1))] = draw(st.sampled_from([0.0, -1.0, math.nan, 1e-300]))
    breaks = [0.0]
    for s in steps:
        breaks.append(breaks[-1] + s)
    values = draw(st.lists(mostly(moderate, extreme, 6), min_size=n, max_size=n))
    return breaks, values, draw(st.booleans())


@fast(150)
@given(
    friction=mostly(
        st.tuples(st.sampled_from([0.1, 0.5, 1.0]), st.sampled_from([1.0, 2.0])),
        st.tuples(number, number),
    ),
    fdata=force(),
    y0=mostly(
        st.tuples(*[st.floats(-3, 3)] * 4),
        st.lists(number, min_size=3, max_size=5).map(tuple),
    ),
    span=mostly(
        st.tuples(st.just(0.0), st.floats(0.01, 20.0)).map(lambda s: ("t_span", s)),
        st.sampled_from(
            [
                ("t_span", (0.0, 1e9)),
                ("t_span", (1.0, 0.0)),
                ("t_span", (0.0, math.inf)),
                ("periods", 1),
                ("periods", 3),
                ("periods", 0),
                ("periods", True),
                ("periods", 10**7),
                ("periods", 2.5),
            ]
        ),
    ),
    route=st.sampled_from(["double", "double", "double", "ivp", "ivp", "bogus"]),
)
@example(
    friction=(0.1, 1.0),
    fdata=([0.0, 1.0], [1.0], False),
    y0=(0.0, 0.0, 0.0, 0.0),
    span=("t_span", (0.0, 1.0)),
    route="ivp",
)
@example(
    friction=(0.1, 1.0),
    fdata=([0.0, 0.5, 1.0], [1e300, -1e300], True),
    y0=(0.0, 0.0, 0.0, 0.0),
    span=("periods", 1),
    route="double",
)
@example(
    friction=(0.1, 1.0),
    fdata=([0.0, 0.5, 1.0], [3.0, -3.0], True),
    y0=(0.0, 0.0, 0.0, 0.0),
    span=("t_span", (0.0, 1e9)),
    route="double",
)
def test_simulate_finite_or_parameter_error(friction, fdata, y0, span, route):
    breaks, values, periodic = fdata

    def call():
        f = PiecewiseConstant(tuple(breaks), tuple(values), periodic=periodic)
        kind, arg = span
        return simulate(friction, f, y0, route=route, **{kind: arg})

    result, err = outcome(call)
    if err is not None:
        return
    event(f"ok {route}")
    assert result.pieces, "a result without pieces"
    totals = (result.actuator_work, result.dissipation, result.kinetic_energy_change)
    assert all(map(math.isfinite, totals)), totals
    assert all(map(math.isfinite, result.final_state)), result.final_state
    for pc in result.pieces:
        assert all(map(math.isfinite, (pc.t0, pc.t1, pc.work, pc.dissipation, *pc.y0, *pc.y1)))


# -- reproducers found by the properties above (owner: wormsym.numeric / wormsym.model.params) ---

PAPER = dict(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=32.261, T1=1 / 3, u1=5.0, v1=-7.0, Tmin=2.0)
NEEDED = {k: PAPER[k] for k in numeric.ARGS["X"]}  # X needs T, f_bw, f_fw, T1, u1 (no f_u)

REPRODUCERS = {
    "X with only its parameters": (lambda: numeric.X(**NEEDED), "raise"),
    "G_end with only its parameters": (
        lambda: numeric.G_end(**{k: PAPER[k] for k in numeric.ARGS["G_end"]}),
        "raise",
    ),
    "arrays that do not broadcast": (
        lambda: numeric.T2(T=[10.0, 5.0], f_bw=1.0, f_fw=[0.1, 0.2, 0.3]),
        "raise",
    ),
    "an empty array next to a required one": (
        lambda: numeric.p_I(**{**PAPER, "Tmin": []}),
        "raise",
    ),
    "overflow in c2 with invalid='nan' is NaN although violations() flags nothing": (
        lambda: numeric.c2(T=12.0, f_bw=1e-30, f_fw=2.5e-31, u1=1e308, invalid="nan"),
        "nan",
    ),
}


#: still failing at helper C's deadline (owner: wormsym.numeric); strict, so a fix shows
OPEN: dict[str, str] = {}


@pytest.mark.parametrize(
    "case",
    [
        pytest.param(c, marks=pytest.mark.xfail(strict=True, reason=OPEN[c])) if c in OPEN else c
        for c in REPRODUCERS
    ],
)
def test_numeric_reproducers(case):
    call, invalid = REPRODUCERS[case]
    value, err = outcome(call)
    if err is None:
        assert all_finite(value), f"{case}: {value!r}"
