"""The reproduction of the Simulations section: figure data checked against the simulator."""

from fractions import Fraction

import numpy as np
import pytest

from wormsym import numeric
from wormsym.design import simulate_design
from wormsym.paper import reproduce
from wormsym.simulate.result import summary


@pytest.fixture(scope="module")
def rep():
    return reproduce.compute()


def test_figure2_orbit_is_periodic(rep):
    r = rep.fig2["result"]
    y0, y1 = r.pieces[0].y0, r.final_state
    np.testing.assert_allclose(y1[2:], y0[2:], atol=1e-12)  # velocities return
    np.testing.assert_allclose(y1[1] - y1[0], y0[1] - y0[0], atol=1e-12)  # d returns
    assert [m["case"] for m in r.modes()] == [1, 2, 3, 4, 5, 6]
    assert rep.fig2["positive_roots"] == []
    assert rep.fig2["family"]["v1"] == pytest.approx(-199 / 67, rel=1e-15)
    # the plotted data are the simulator's
    np.testing.assert_allclose(rep.fig2["sample"]["v"][0], -199 / 67, rtol=1e-15)


def _simulated_P_u(pt, L=None, unattainable="nearest"):
    kw = dict(pt)
    if L is not None:
        kw["L"] = L
    _, r = simulate_design(kw, "optimal", unattainable=unattainable, d0=40.0)
    s = summary(r, kw["T"])
    return s, s["W"] / (kw["T"] * s["X"])


@pytest.mark.parametrize("ij", [(10, 30), (70, 112), (110, 170)])
def test_figure3_values_against_simulation(rep, ij):
    """The plotted P_u(L) is affine in L; the simulated gait with the nearest attainable
    E has P_u = P_u(L = E_simulated)."""
    i, j = ij
    f3 = rep.fig3
    pt = reproduce._point(float(f3["T1r"][i]), float(f3["Tminr"][j]))
    s, pu_sim = _simulated_P_u(pt)
    pu_formula_at_E = float(numeric.P_u(**{**pt, "L": s["E"]}))
    np.testing.assert_allclose(pu_sim, pu_formula_at_E, rtol=1e-9)
    np.testing.assert_allclose(f3["P_u"][i, j], float(numeric.P_u(**pt)), rtol=1e-12)
    assert not f3["attainable"][i, j] and f3["feasible"][i, j]


def test_figure3_P_u_independent_of_T1r_by_simulation(rep):
    """Two T1r on the line of minima, one attainable L: the simulated P_u is the same."""
    line = rep.fig3["line_Tminr"]
    pts = [reproduce._point(t1r, line) for t1r in (0.2, 0.5)]
    lo = max(float(numeric.E_min(**p)) for p in pts)
    hi = min(float(numeric.E_max(**p)) for p in pts)
    assert lo < hi
    L = 0.5 * (lo + hi)
    res = [_simulated_P_u(p, L=L, unattainable="constant") for p in pts]
    for s, _ in res:
        np.testing.assert_allclose(s["E"], L, rtol=1e-9)
    np.testing.assert_allclose(res[0][1], res[1][1], rtol=1e-9)
    np.testing.assert_allclose(res[0][1], float(numeric.P_u(**{**pts[0], "L": L})), rtol=1e-9)


def test_figure4_and_5_against_the_simulator(rep):
    f4, s = rep.fig4, rep.fig4["summary"]
    pt = f4["point"]
    assert [m["case"] for m in s["modes"]] == [1, 2, 3, 4, 5, 6]
    np.testing.assert_allclose(s["t_dmin"], pt["T1"] + pt["Tmin"], rtol=1e-9)
    np.testing.assert_allclose(s["t_dmax"], s["t_dmin"] + pt["T"] / 2, rtol=1e-9)
    np.testing.assert_allclose(s["E"], f4["values"]["E_max"], rtol=1e-9)  # nearest end
    np.testing.assert_allclose(s["X"], f4["values"]["X"], rtol=1e-9)
    levels = {F for _, _, F in f4["arcs"]}
    assert levels <= {pt["f_bw"], pt["f_u"]}  # bang-bang everywhere
    smp = rep.fig5["sample"]
    assert smp["x2"][0] - smp["x1"][0] == pytest.approx(40.0)
    com = (smp["x1"] + smp["x2"]) / 2
    np.testing.assert_allclose(com[-1] - com[0], f4["values"]["X"], rtol=1e-9)


def test_results_table(rep):
    keys = {"quantity", "paper", "wormsym", "agrees", "explanation"}
    assert all(set(r) == keys for r in rep.rows)
    q = {r["quantity"]: r for r in rep.rows}
    assert q["Tminr at the minimum of P_u"]["agrees"] is True
    assert q["L = E(T) met at the optimum"]["agrees"] is False
    assert q["maximum excursion time t_dmax"]["agrees"] is False
    for r in rep.rows:
        assert r["explanation"]


def test_paper_constants_are_one_constants_value():
    """The Simulations section's constants (T = 10, f_bw = 1, f_fw = 0.1, f_u = 5,
    L = 32.261, as printed) as one :class:`~wormsym.model.params.Constants`."""
    from wormsym.model.params import Constants

    assert isinstance(reproduce.PAPER, Constants)
    assert reproduce.PAPER.astuple() == (10.0, 1.0, 0.1, 5.0, 32.261)
    assert reproduce.PAPER.rho == 0.1 and reproduce.PAPER.eta == 5.0


def test_figure3_T1r_limits_are_the_derived_and_printed_ones():
    """On figure 3's axis T1 / (T rho/(1+rho)): the derived v1 interval ends at
    (eta-1)/(eta+1), the printed K's at (eta-1)/(eta+2) (the two forms of STEP 4, here
    with eta = f_u/f_bw of the paper's constants, exact)."""
    c = reproduce.PAPER
    eta = Fraction(str(c.f_u)) / Fraction(str(c.f_bw))
    derived, printed_k = reproduce.T1r_limits()
    assert (Fraction(str(derived)), Fraction(str(printed_k))) == (
        (eta - 1) / (eta + 1),
        (eta - 1) / (eta + 2),
    )


def test_figure3_hatches_exactly_the_T1r_without_gaits(rep):
    """Every column of the grid is hatched whole or not at all, from (eta-1)/(eta+1) on."""
    f3 = rep.fig3
    eta = reproduce.PAPER.f_u / reproduce.PAPER.f_bw
    hatched = ~f3["feasible"]
    expected = f3["T1r"] >= (eta - 1) / (eta + 1)
    np.testing.assert_array_equal(hatched, np.broadcast_to(expected[:, None], hatched.shape))
    c = reproduce.PAPER  # the axis: T1r of the printed 0 < T1 < T rho/(1+rho)
    axis = c.T * (c.f_fw / c.f_bw) / (1 + c.f_fw / c.f_bw)
    np.testing.assert_allclose(f3["point"]["T1"][:, 0], f3["T1r"] * axis, rtol=1e-14)


@pytest.mark.parametrize("T1r", [0.6, 0.65])
def test_figure3_feasible_part_by_simulation(rep, T1r):
    """Between the printed K's limit (4/7, where the paper's v1 interval is empty) and the
    derived 2/3: figure 3's point on its line of minima, with an attainable L, simulated
    exactly, is a periodic six-mode gait with E = L, its force in [f_bw, f_u]."""
    f3 = rep.fig3
    i = int(np.argmin(np.abs(f3["T1r"] - T1r)))
    j = int(np.argmin(np.abs(f3["Tminr"] - f3["line_Tminr"])))
    assert f3["feasible"][i, j]
    pt = reproduce._point(float(f3["T1r"][i]), float(f3["Tminr"][j]))
    L = 0.5 * (float(numeric.E_min(**pt)) + float(numeric.E_max(**pt)))
    arcs, r = simulate_design({**pt, "L": L}, "optimal", unattainable="constant", d0=40.0)
    s = summary(r, pt["T"])
    assert [m["case"] for m in s["modes"]] == [1, 2, 3, 4, 5, 6]
    assert s["period_error"] < 1e-9
    np.testing.assert_allclose(s["E"], L, rtol=1e-9)
    assert all(pt["f_bw"] - 1e-12 <= F <= pt["f_u"] + 1e-12 for _, _, F in arcs)
