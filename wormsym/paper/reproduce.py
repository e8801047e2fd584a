"""The paper's Simulations section, reproduced: figures 2-5 and a results table.

Parameters (the paper's): ``T = 10, f_bw = 1, f_fw = 0.1, f_u = 5, d1 = 40, t1 = 0,
L = 32.261, u_ratio = 0.2, v_ratio = 0.5``. Placement of the gait variables
(:mod:`wormsym.paper.second_problem`, ``bounds_kind="paper"``, i.e. the paper's own printed
intervals): ``T1 = T1r * T rho/(1+rho)``; ``u1 = u_lo + u_ratio (u_hi - u_lo)`` with
the bounds of ``eqn_bound_final_u``; ``v1 = v_lo + v_ratio (v_hi - v_lo)`` with the
printed bounds of ``eqn_bound_final_v`` (the printed ``K``; its lower bound is stricter
than the derived one, so every placed point is feasible); ``Tmin = Tmin_lo + Tminr
(Tmin_hi - Tmin_lo)`` with ``eqn_bound_final_Tmin``.

Everything numeric comes from the package (generated evaluators, the simulator); this
module only assembles it and returns data (``compute``); ``wormsym reproduce``
(``wormsym.app.reproduce``) draws the figures and writes the files.
"""

from __future__ import annotations

import sys
from dataclasses import asdict, dataclass, field
from fractions import Fraction

import numpy as np

from wormsym import numeric
from wormsym.design import period_force, simulate_design
from wormsym.model.params import Constants
from wormsym.model.symbols import T, f_bw, f_fw, to_primary
from wormsym.paper import printed
from wormsym.paper.examples import figure2_conditions
from wormsym.paper.second_problem import P_u_grid, place
from wormsym.simulate import PiecewiseConstant, simulate
from wormsym.simulate.result import summary

#: the Simulations section's constants (floats, as the paper prints them)
PAPER = Constants(T=10.0, f_bw=1.0, f_fw=0.1, f_u=5.0, L=32.261)
D1 = 40.0
U_RATIO, V_RATIO = 0.2, 0.5
PAPER_T1R, PAPER_TMINR = 0.363635, 0.563214
PAPER_T_DMIN, PAPER_T_DMAX = 2.24, 7.74
FIG2 = dict(F=5.0, u1=1.0, v1_paper=-3.0, d1=10.0, rho=0.5, f_bw=0.5)


class ProgressBar:
    """A one-line progress bar on a terminal; silent otherwise."""

    def __init__(self, steps: int, enabled: bool | None = None):
        self.n, self.k = steps, 0
        self.on = sys.stderr.isatty() if enabled is None else enabled

    def step(self, what: str) -> None:
        """Advance and show ``what``."""
        self.k += 1
        if self.on:
            bar = "#" * (20 * self.k // self.n)
            sys.stderr.write(f"\r[{bar:20s}] {self.k}/{self.n} {what:40s}")
            if self.k == self.n:
                sys.stderr.write("\n")
            sys.stderr.flush()


@dataclass
class Reproduction:
    """All data behind the figures and the results table."""

    fig2: dict = field(default_factory=dict)
    fig3: dict = field(default_factory=dict)
    fig4: dict = field(default_factory=dict)
    fig5: dict = field(default_factory=dict)
    rows: list = field(default_factory=list)


def _point(T1r: float, Tminr: float) -> dict[str, float]:
    pl = place(PAPER, T1r, Tminr, U_RATIO, V_RATIO, "paper")
    return {**asdict(PAPER), **{k: float(np.asarray(pl[k])) for k in ("T1", "u1", "v1", "Tmin")}}


def optimum_Tminr(T1r: float) -> float:
    """The ``Tminr`` of the vertex of ``P_u(Tmin)`` (STEP 5) at a given ``T1r``."""
    pl = place(PAPER, T1r, 0.0, U_RATIO, V_RATIO, "paper")
    kw = {**asdict(PAPER), "T1": float(pl["T1"]), "u1": float(pl["u1"])}
    lo, hi = float(numeric.Tmin_lo(**kw)), float(numeric.Tmin_hi(**kw))
    return (float(numeric.Tmin_opt(**kw)) - lo) / (hi - lo)


def compute(progress: ProgressBar | None = None) -> Reproduction:
    """Compute every figure's data and the results table."""
    prog = progress or ProgressBar(5, enabled=False)
    rep = Reproduction()
    # -- Figure 2 ---------------------------------------------------------------------
    f2 = figure2_conditions()
    import sympy as sp

    fb = sp.Rational(FIG2["f_bw"]).limit_denominator(1000)
    fam = {k: float(v.subs(sp.Symbol("f_bw", positive=True), fb)) for k, v in f2.family.items()}
    T2p = fam["T"]
    force2 = PiecewiseConstant((0.0, T2p / 2, T2p), (FIG2["F"], -FIG2["F"]), periodic=True)
    y0 = (0.0, FIG2["d1"], FIG2["u1"] - fam["v1"], FIG2["u1"] + fam["v1"])
    fr2 = (FIG2["rho"] * FIG2["f_bw"], FIG2["f_bw"])
    r2 = simulate(fr2, force2, y0, periods=1)
    ts = np.linspace(0, T2p, 1201)
    s2 = r2.sample(ts)
    rep.fig2 = {
        "sample": s2,
        "modes": _mode_at(r2, ts),
        "result": r2,
        "family": fam,
        "residual": str(f2.residual),
        "positive_roots": [str(x) for x in f2.positive_roots],
        "friction": fr2,
        "force": force2,
    }
    prog.step("figure 2: the constant-force orbit")
    # -- Figure 3 ---------------------------------------------------------------------
    c = PAPER
    T1r = np.linspace(0.0025, 0.9975, 200)
    Tminr = np.linspace(0.0, 1.0, 201)
    g = P_u_grid(c, T1r[:, None], Tminr[None, :], U_RATIO, V_RATIO, "paper")
    line = optimum_Tminr(PAPER_T1R)
    k = np.unravel_index(np.argmin(g["P_u"]), g["P_u"].shape)
    rep.fig3 = {
        "T1r": T1r,
        "Tminr": Tminr,
        "P_u": g["P_u"],
        "attainable": g["attainable"],
        "E_max": g["E_max"],
        "E_min": g["E_min"],
        "line_Tminr": line,
        "grid_min": (float(T1r[k[0]]), float(Tminr[k[1]]), float(g["P_u"][k])),
    }
    bad = numeric.violations(**asdict(PAPER), T1=g["T1"], u1=g["u1"], v1=g["v1"], Tmin=g["Tmin"])
    rep.fig3["feasible"] = np.broadcast_to(~np.asarray(bad), g["P_u"].shape)
    rep.fig3["v1_lo"], rep.fig3["v1_hi"] = g["v1_lo"], g["v1_hi"]
    T1_hi = float(numeric.T1_hi(T=PAPER.T, f_bw=PAPER.f_bw, f_fw=PAPER.f_fw, f_u=PAPER.f_u))
    T1_paper = float(place(c, 1.0, 0.0, U_RATIO, V_RATIO, "paper")["T1"])  # printed bound
    rep.fig3["T1r_feasible_max"] = T1_hi / T1_paper
    prog.step("figure 3: P_u over (T1r, Tminr)")
    # -- Figure 4 and 5: the optimal force at the optimum, and the motion -----------------
    pt = _point(PAPER_T1R, line)
    values = numeric.evaluate_point(**pt)
    arcs, r = simulate_design(pt, "optimal", unattainable="nearest", d0=D1)
    s = summary(r, pt["T"])
    tt = np.linspace(0, pt["T"], 2001)
    rep.fig4 = {
        "point": pt,
        "values": values,
        "arcs": [(float(a), float(b), float(F)) for a, b, F in arcs],
        "force": period_force(arcs, Fraction(pt["T"])),
        "summary": s,
    }
    prog.step("figure 4: the optimal force")
    rep.fig5 = {"sample": r.sample(tt), "result": r, "summary": s}
    prog.step("figure 5: the motion over one period")
    rep.rows = _rows(rep)
    prog.step("results table")
    return rep


def _mode_at(result, ts) -> np.ndarray:
    starts = np.array([p.t0 for p in result.pieces])
    idx = np.clip(np.searchsorted(starts, ts, side="right") - 1, 0, len(result.pieces) - 1)
    return np.array([result.pieces[i].case or 0 for i in idx])


def _printed_T2() -> float:
    """The paper's printed eqn_T2 at the simulation parameters (the transcription)."""
    vals = {T: PAPER.T, f_bw: PAPER.f_bw, f_fw: PAPER.f_fw}
    return float(to_primary(printed.T2_PRINTED).subs(vals))


#: the columns of the paper-vs-wormsym table
COLUMNS = ("quantity", "paper", "wormsym", "agrees", "explanation")


def _row(quantity, paper, ours, agrees, explanation) -> dict:
    return {
        "quantity": quantity,
        "paper": paper,
        "wormsym": ours,
        "agrees": agrees,
        "explanation": explanation,
    }


def _rows(rep: Reproduction) -> list[dict]:
    f4, f3 = rep.fig4, rep.fig3
    v, s = f4["values"], f4["summary"]
    pt = f4["point"]
    rows = []
    spread = float(np.ptp(f3["P_u"], axis=0).max())
    rows.append(
        _row(
            "T1r at the minimum of P_u",
            PAPER_T1R,
            "any T1r in (0, 1)",
            False,
            "Real disagreement. P_u depends on T1 and u1 only through u1 + beta T1 "
            "(dP_u/dT1 = 0 at fixed u1 + beta T1, symbolically), and the u_ratio placement "
            "keeps u1 + beta T1 fixed, so P_u is constant along T1r (largest spread over T1r "
            f"on the grid: {spread:.1e}). There is no minimiser in T1r; the paper's 0.363635 "
            "is one point of the minimising line.",
        )
    )
    rows.append(
        _row(
            "Tminr at the minimum of P_u",
            PAPER_TMINR,
            round(f3["line_Tminr"], 6),
            abs(f3["line_Tminr"] - PAPER_TMINR) < 1e-3,
            "P_u is a convex quadratic in Tmin (STEP 5) with vertex "
            f"Tmin = T (f_bw - f_fw)/(4 f_bw) = {v['Tmin_opt']:.6f}; placed in "
            f"[{v['Tmin_lo']:.6f}, {v['Tmin_hi']:.6f}] this is "
            f"Tminr = {f3['line_Tminr']:.6f}. Agrees to "
            f"{abs(f3['line_Tminr'] - PAPER_TMINR):.1e}, the resolution of a grid search.",
        )
    )
    rows.append(
        _row(
            "minimum excursion time t_dmin",
            PAPER_T_DMIN,
            round(s["t_dmin"], 6),
            abs(s["t_dmin"] - PAPER_T_DMIN) < 5e-3,
            f"d is minimal at t2 + Tmin = T1 + Tmin = {pt['T1']:.4f} + {pt['Tmin']:.4f} (derived "
            "and simulated). Not explained: the paper's 2.24 is within 0.01 of Tmin alone "
            f"({pt['Tmin']:.4f}), but then its maximum would be at Tmin + T/2 = "
            f"{pt['Tmin'] + PAPER.T / 2:.4f}, not at the printed 7.74.",
        )
    )
    rows.append(
        _row(
            "maximum excursion time t_dmax",
            PAPER_T_DMAX,
            round(s["t_dmax"], 6),
            abs(s["t_dmax"] - PAPER_T_DMAX) < 5e-3,
            "The symmetric design f(t) = -f(t - T/2) gives t_dmax = t_dmin + T/2 (Tmax = Tmin, as "
            "the paper states); the paper's two times differ by 5.5, not T/2 = 5: its own numbers "
            "are inconsistent with its symmetry.",
        )
    )
    rows.append(
        _row(
            "L = E(T) met at the optimum",
            PAPER.L,
            [round(v["E_min"], 6), round(v["E_max"], 6)],
            bool(v["L_attainable"]),
            "Infeasible setting: with u_ratio = 0.2 and v_ratio = 0.5, admissible H and I reach "
            f"only E in [{v['E_min']:.4f}, {v['E_max']:.4f}] at the optimum (and at most "
            f"{float(np.nanmax(f3['E_max'])):.4f} anywhere on the (T1r, Tminr) grid), so "
            "E(T) = 32.261 cannot be met; figures 4 and 5 use the H and I of the nearest "
            f"attainable excursion, E = {s['E']:.4f} (simulated).",
        )
    )
    rows.append(
        _row(
            "optimum P_u",
            None,
            round(v["P_u"], 9),
            None,
            "The paper prints no value. wormsym: P_u of the formula (optimal G, E(T) = L) at the "
            f"optimum; the friction floor is f_fw/T = {v['P_u_floor']:.4f} (ratio "
            f"{v['P_u_over_floor']:.4f}). Since L is not attainable this P_u is not realised; the "
            f"simulated gait of figure 5 has P_u = {s['W'] / (pt['T'] * s['X']):.6f} at "
            f"E = {s['E']:.4f}.",
        )
    )
    rows.append(
        _row(
            "T2 at the simulation parameters (eqn_T2)",
            _printed_T2(),
            round(float(numeric.T2(T=10, f_bw=1, f_fw=0.1)), 9),
            False,
            "Typo in eqn_T2 (fraction inverted): the printed value exceeds T/2 = 5, leaving no "
            "time for cases 1 and 3; the derived T2 = (T/2)(1-rho)/(1+rho) is what the paper's "
            "later formulas (c2) use.",
        )
    )
    lo_v = np.broadcast_to(f3["v1_lo"], f3["P_u"].shape)[:, 0]
    hi_v = np.broadcast_to(f3["v1_hi"], f3["P_u"].shape)[:, 0]
    empty = lo_v > hi_v  # the paper's v1 interval, along T1r
    empty_paper = float(f3["T1r"][np.argmax(empty)]) if empty.any() else float("nan")
    rows.append(
        _row(
            "T1 interval of Fig. 3 (eqn_bound_final_T1)",
            "0 < T1r < 1",
            f"feasible only for T1r < {f3['T1r_feasible_max']:.6f}",
            False,
            "The printed interval 0 < T1 < T rho/(1+rho) is necessary, not sufficient: the v1 "
            "interval of eqn_bound_final_v is empty for T1 > T rho/(1+rho) (eta-1)/(eta+1) "
            f"(derived; T1r > {f3['T1r_feasible_max']:.4f}), and with the printed K already "
            f"from T1r = {empty_paper:.4f} on the grid ((eta-1)/(eta+2) = 4/7). Figure 3 "
            "hatches the infeasible part; the paper's T1r = 0.363635 lies in the feasible part.",
        )
    )
    fam = rep.fig2["family"]
    rows.append(
        _row(
            "Fig. 2: periodic orbit with |f| = 5, (v, u, d)(t1) = (-3, 1, 10), rho = 0.5",
            "periodic",
            f"none for f_bw > 0; plotted f_bw = {FIG2['f_bw']}: v1 = {fam['v1']:.6f}",
            False,
            "Ambiguity/infeasible setting: the paper gives no f_bw or T. With constant |f| the "
            "mode sequence is forced to 1-6 and the three boundary conditions leave the residual "
            f"`{rep.fig2['residual']}` for v1 = -3, u1 = 1: zero only at f_bw = 0 (no friction). "
            "The orbits that exist have v1 = 3 (f_bw^2 - 50)/(f_bw^2 + 50) -> -3 as f_bw -> 0; "
            f"figure 2 shows f_bw = {FIG2['f_bw']} (T = {fam['T']:.6f}, T1 = {fam['T1']:.6f}).",
        )
    )
    return rows
