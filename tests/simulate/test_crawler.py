"""wormsym.simulate.crawler: a crawler model simulated period by period, its report."""

from fractions import Fraction

import numpy as np
import pytest

from wormsym.model import crawler
from wormsym.model.params import ParameterError
from wormsym.simulate import crawler as runner

R = Fraction


def test_model_defaults_and_float_mode():
    m = crawler.parse_model(
        {
            "period": "3/2",
            "block": [{"mass": 1, "f_fw": 0.1, "f_bw": 1}] * 3,
            "actuator": [{"segments": [[0.5, 2], [1, -2]]}] * 2,
        }
    )
    assert m.x0 == (0, 1, 2) and m.v0 == (0, 0, 0)
    assert m.blocks[0].f_fw == R(1, 10)  # a TOML float is the decimal it is written as
    a = runner.simulate_model(m, periods=2)
    b = runner.simulate_model(m, periods=2, route="double")
    ra, rb = a.report(), b.report()
    assert (ra["route"], rb["route"]) == ("rational", "double")  # the default: rational
    assert isinstance(a.result.t_start, R) and isinstance(b.result.t_start, float)
    for k in ("X", "V", "period_error"):
        assert rb[k] == pytest.approx(ra[k], rel=1e-12, abs=1e-12)
    # the float route (vectorised pair quantities) against the rational one, N = 5
    m = crawler.load_model("wave-5")
    ra = runner.simulate_model(m, periods=3).report()
    rb = runner.simulate_model(m, periods=3, route="double").report()
    for k in (
        "block_displacement",
        "actuator_work",
        "actuator_work_positive",
        "actuator_work_absolute",
        "dissipation",
        "excursion_min",
        "excursion_max",
        "E",
    ):
        np.testing.assert_allclose(rb[k], ra[k], rtol=1e-11, atol=1e-11)
    assert [[m_["state"] for m_ in ms] for ms in ra["modes"]] == [
        [m_["state"] for m_ in ms] for ms in rb["modes"]
    ]
    with pytest.raises(ParameterError, match="periods must be an integer"):
        runner.simulate_model(m, periods=0)


# -- the ODE route (`simulate --model --route ivp`) against the exact route --------------

#: ivp (rtol 1e-10) vs exact: |ivp - exact| <= IVP_TOL (1 + |exact|) on every reported number
IVP_TOL = 1e-7
IVP_KEYS = (
    "X",
    "V",
    "block_displacement",
    "actuator_work",
    "actuator_work_positive",
    "actuator_work_absolute",
    "dissipation",
    "excursion_min",
    "excursion_max",
    "E",
)


def _n4_unequal():
    """N = 4, unequal masses and friction, three actuators with unrelated schedules
    with zero-mean forces (drawn once from a fixed seed, as rationals)."""
    rng = np.random.default_rng(20261214)
    blocks = []
    for _ in range(4):
        ff = R(int(rng.integers(1, 5)), 10)
        blocks.append(
            {
                "mass": str(R(int(rng.integers(2, 12)), 4)),
                "f_fw": str(ff),
                "f_bw": str(ff + R(int(rng.integers(0, 9)), 10)),
            }
        )
    acts = []
    for _ in range(3):
        cuts = sorted(rng.choice(np.arange(1, 24), size=3, replace=False).tolist())
        ds = [b - a for a, b in zip([0, *cuts], [*cuts, 24], strict=True)]
        fs = [R(int(rng.integers(-8, 9)), 5) for _ in ds]
        mean = sum(f * d for f, d in zip(fs, ds, strict=True)) / 24
        fs = [f - mean for f in fs]  # no net push: the excursions stay bounded
        segs = [[str(R(d, 4)), str(f)] for d, f in zip(ds, fs, strict=True)]
        acts.append({"segments": segs})
    return crawler.parse_model(
        {"name": "n4", "period": 6, "block": blocks, "actuator": acts}, source="n4"
    )


def _close(a, b, what):
    np.testing.assert_allclose(
        np.asarray(a, float), np.asarray(b, float), rtol=IVP_TOL, atol=IVP_TOL, err_msg=what
    )


@pytest.mark.parametrize("name", ["paper", "inchworm", "three-piece", "wave-5", "n4"])
def test_ivp_route_reports_what_the_exact_route_reports(name):
    m = _n4_unequal() if name == "n4" else crawler.load_model(name)
    periods = None if name in ("paper", "inchworm") else 4
    ex = runner.simulate_model(m, periods=periods)
    iv = runner.simulate_model(m, periods=periods, route="ivp", rtol=1e-10)
    a, b = ex.report(), iv.report()
    assert tuple(b) == tuple(a) == runner.report_keys()
    assert a["route"] == "rational" and isinstance(ex.result.t_start, R)
    assert b["route"] == "ivp" and isinstance(iv.result.t_start, float)
    assert b["periods"] == a["periods"] and b["periodic"] == a["periodic"]
    assert b["t_start"] == a["t_start"] and b["t_end"] == a["t_end"]
    for k in IVP_KEYS:
        _close(b[k], a[k], k)
    # the energy balance of the ODE route on its own (its integrals are separate states)
    assert sum(b["actuator_work"]) == pytest.approx(
        sum(b["dissipation"]) + b["kinetic_energy_change"], rel=IVP_TOL, abs=IVP_TOL
    )
    # each block: the same sequence of states, switching at the same times
    for i, (ma, mb) in enumerate(zip(a["modes"], b["modes"], strict=True)):
        assert [x["state"] for x in mb] == [x["state"] for x in ma], f"block {i}"
        _close([x["start"] for x in mb], [x["start"] for x in ma], f"block {i} starts")
        _close([x["end"] for x in mb], [x["end"] for x in ma], f"block {i} ends")
    if name == "n4":  # the model is no trivial one: several switches per block, all states
        assert len({x["state"] for ms in a["modes"] for x in ms}) == 3
        assert sum(len(ms) for ms in a["modes"]) >= 12
    # where the extrema are: the same times
    for k in range(m.n - 1):
        ea, eb = ex.result.excursion_extrema(k), iv.result.excursion_extrema(k)
        for key in ("d_min", "d_max"):
            assert eb[key] == pytest.approx(float(ea[key]), rel=IVP_TOL, abs=IVP_TOL)


def test_ivp_route_periodicity_band_and_bad_arguments():
    m = crawler.load_model("inchworm")
    # a loose tolerance still closes the orbit after one period: the band is 100 rtol
    run = runner.simulate_model(m, route="ivp", rtol=1e-6)
    assert run.periodic and run.periods == 1 and run.route == "ivp"
    assert 0 < run.result.period_error  # not exactly periodic (the integrator's error)
    assert runner.simulate_model(m, route="double").route == "double"
    for bad in ("rk4", "exact", "float"):  # the former spellings are no routes
        with pytest.raises(ParameterError, match="route must be one of rational, double, ivp"):
            runner.simulate_model(m, route=bad)
    for bad in (0, -1e-8, float("nan"), True, "1e-8"):
        with pytest.raises(ParameterError, match="rtol must be a positive number"):
            runner.simulate_model(m, route="ivp", rtol=bad)
    # the ODE route's own budget (about 2 ms per segment): refused before any work
    long = crawler.parse_model(
        {
            "period": 1,
            "block": [{"mass": 1, "f_fw": 1, "f_bw": 2}] * 2,
            "actuator": [{"segments": [[R(1, 500), (-1) ** j] for j in range(500)]}],
        }
    )
    with pytest.raises(ParameterError, match="the ODE route simulates at most 20000"):
        runner.simulate_model(long, periods=41, route="ivp")
