"""The paper's Simulations section, reproduced: figures 2-5 and a results table.

Parameters (the paper's): ``T = 10, f_bw = 1, f_fw = 0.1, f_u = 5, d1 = 40, t1 = 0,
L = 32.261, u_ratio = 0.2, v_ratio = 0.5``. Placement of the gait variables
(``place``): ``T1 = T1r * T rho/(1+rho)``, the paper's axis (its printed
``eqn_bound_final_T1``); ``u1 = u_lo + u_ratio (u_hi - u_lo)`` with the bounds of
``eqn_bound_final_u``; ``v1 = v_lo + v_ratio (v_hi - v_lo)`` with the *derived* bounds of
``eqn_bound_final_v`` (the printed ``K`` has a spurious ``-1``, an erratum of the register:
its interval is narrower, and empty from ``T1r = 4/7`` on, where feasible gaits exist);
``Tmin = Tmin_lo + Tminr (Tmin_hi - Tmin_lo)`` with ``eqn_bound_final_Tmin``. So a point of
figure 3 is feasible exactly where a feasible gait with its ``T1`` exists: for ``T1r`` below
``(eta-1)/(eta+1) = 2/3`` (``T1r_limits``), which the figure hatches beyond. At the
paper's ``T1r = 0.363635`` both ``K`` agree, so the printed placement gives the same point.

Everything numeric comes from the package (generated evaluators, the simulator); this
module only assembles it and returns data (``compute``); ``wormsym reproduce``
(``wormsym.app.reproduce``) draws the figures and writes the files.
"""

from __future__ import annotations

import sys
from dataclasses import asdict, dataclass, field
from fractions import Fraction
from functools import cache

import numpy as np
import sympy as sp

from wormsym import numeric
from wormsym.derive import bounds
from wormsym.derive.schedule import substitute
from wormsym.design import period_force, simulate_design
from wormsym.model.params import Constants
from wormsym.model.symbols import T1, T, f_bw, f_fw, f_u, to_primary
from wormsym.paper import printed, second_problem
from wormsym.paper.examples import figure2_conditions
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


@cache
def T1r_limits() -> tuple[sp.Rational, sp.Rational]:
    """The largest ``T1r`` of figure 3's axis with a non-empty ``v1`` interval, exactly.

    The axis is ``T1r = T1 / (T rho/(1+rho))`` (the printed ``eqn_bound_final_T1``). The
    ``v1`` interval of ``eqn_bound_final_v`` is ``[v1_lo, v1_hi]``; its width is linear in
    ``T1`` on each branch of ``K`` and free of ``u1``, and it vanishes at one ``T1``.

    Returns
    -------
    tuple of sympy.Rational
        ``(derived, printed)``: with the derived ``v1_lo`` (``T1_hi`` of
        :func:`wormsym.derive.bounds.bound_exprs`; ``(eta-1)/(eta+1)`` in general) and with
        the paper's printed ``K`` (the root of the printed interval's width), at the
        paper's constants :data:`PAPER`.
    """
    consts = zip((T, f_bw, f_fw, f_u), PAPER.astuple()[:4], strict=True)
    vals = {s: sp.Rational(str(x)) for s, x in consts}
    t1_axis, v_lo_printed = second_problem.paper_bound_exprs()
    ex = bounds.bound_exprs()
    axis = substitute(t1_axis, vals)
    derived = sp.cancel(substitute(ex["T1_hi"], vals) / axis)
    width = substitute(ex["v1_hi"] - v_lo_printed, vals)  # the printed interval's width
    (root,) = sp.solveset(width, T1, sp.Interval.open(0, axis))
    return derived, sp.cancel(root / axis)


def place(T1r: np.ndarray | float, Tminr: np.ndarray | float) -> dict[str, np.ndarray]:
    """The gait variables of figure 3's point ``(T1r, Tminr)`` (see the module docstring).

    :func:`wormsym.paper.second_problem.place` with the derived bounds, ``T1r`` rescaled
    from the paper's axis ``T1 / (T rho/(1+rho))`` to the derived interval of ``T1``
    (``eqn_bound_final_T1`` with the ``v1`` interval non-empty): ``T1r`` above
    ``T1r_limits()[0]`` places ``T1`` beyond it, where no gait exists.
    """
    scale = float(1 / T1r_limits()[0])
    T1d = np.asarray(T1r, float) * scale
    return second_problem.place(PAPER, T1d, Tminr, U_RATIO, V_RATIO, "derived")


def _point(T1r: float, Tminr: float) -> dict[str, float]:
    pl = place(T1r, Tminr)
    return {**asdict(PAPER), **{k: float(np.asarray(pl[k])) for k in ("T1", "u1", "v1", "Tmin")}}


def optimum_Tminr(T1r: float) -> float:
    """The ``Tminr`` of the vertex of ``P_u(Tmin)`` (STEP 5) at a given ``T1r``."""
    pl = place(T1r, 0.0)
    kw = {**asdict(PAPER), "T1": float(pl["T1"]), "u1": float(pl["u1"])}
    lo, hi = float(numeric.Tmin_lo(**kw)), float(numeric.Tmin_hi(**kw))
    return (float(numeric.Tmin_opt(**kw)) - lo) / (hi - lo)


def compute(progress: ProgressBar | None = None) -> Reproduction:
    """Compute every figure's data and the results table."""
    prog = progress or ProgressBar(5, enabled=False)
    rep = Reproduction()
    # -- Figure 2 ---------------------------------------------------------------------
    f2 = figure2_conditions()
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
    T1r = np.linspace(0.0025, 0.9975, 200)
    Tminr = np.linspace(0.0, 1.0, 201)
    scale = float(1 / T1r_limits()[0])
    g = second_problem.P_u_grid(
        PAPER, T1r[:, None] * scale, Tminr[None, :], U_RATIO, V_RATIO, "derived"
    )
    bad = numeric.violations(**asdict(PAPER), T1=g["T1"], u1=g["u1"], v1=g["v1"], Tmin=g["Tmin"])
    feasible = np.broadcast_to(~np.asarray(bad), g["P_u"].shape)
    line = optimum_Tminr(PAPER_T1R)
    k = np.unravel_index(np.argmin(np.where(feasible, g["P_u"], np.inf)), g["P_u"].shape)
    derived_max, printed_max = T1r_limits()
    rep.fig3 = {
        "T1r": T1r,
        "Tminr": Tminr,
        "P_u": g["P_u"],
        "attainable": g["attainable"] & feasible,  # where a gait exists and meets E(T) = L
        "E_max": g["E_max"],
        "E_min": g["E_min"],
        "line_Tminr": line,
        "grid_min": (float(T1r[k[0]]), float(Tminr[k[1]]), float(g["P_u"][k])),
        "feasible": feasible,  # the figure's unhatched region (numeric.violations)
        "point": {k: np.broadcast_to(g[k], feasible.shape) for k in ("T1", "u1", "v1", "Tmin")},
        "v1_lo": g["v1_lo"],
        "v1_hi": g["v1_hi"],
        "T1r_feasible_max": derived_max,  # exact: the derived T1_hi on the paper's axis
        "T1r_printed_max": printed_max,  # exact: where the printed K empties the v1 interval
    }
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
            f"{float(np.nanmax(np.where(f3['feasible'], f3['E_max'], np.nan))):.4f} anywhere "
            "feasible on the (T1r, Tminr) grid), so "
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
    hi_d, hi_p = f3["T1r_feasible_max"], f3["T1r_printed_max"]
    rows.append(
        _row(
            "T1 interval of Fig. 3 (eqn_bound_final_T1)",
            "0 < T1r < 1",
            f"feasible only for T1r < {float(hi_d):.6f}",
            False,
            "The printed interval 0 < T1 < T rho/(1+rho) is necessary, not sufficient: the v1 "
            "interval of eqn_bound_final_v is empty for T1 > T rho/(1+rho) (eta-1)/(eta+1) "
            f"(derived: T1r > {hi_d}). With the paper's printed K it would be empty already "
            f"for T1r > {hi_p} ((eta-1)/(eta+2)), but that K is an erratum (a spurious -1; "
            "register eqn_bound_final_v): between the two, exact simulation finds periodic "
            "six-mode gaits with an admissible force. Figure 3 places v1 in the derived "
            f"interval and hatches T1r >= {hi_d}, where no gait exists; a dashed line marks the "
            f"printed K's T1r = {hi_p}. The paper's T1r = 0.363635 lies in the feasible part, "
            "where both K agree.",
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
