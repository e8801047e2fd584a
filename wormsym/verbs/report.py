"""Text report of all derivations and of the equation register (``wormsym derive``)."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable

import sympy as sp

from wormsym.derive import boundary, bounds, excursion, gait, optimal, performance
from wormsym.model import modes as model
from wormsym.paper import register


def _fmt(expr: object, latex: bool) -> str:
    if isinstance(expr, tuple):
        return "(" + ", ".join(_fmt(e, latex) for e in expr) + ")"
    return sp.latex(expr) if latex else sp.sstr(expr)


#: the derivation steps of ``wormsym derive``, in order: (what, function)
STEPS: tuple[tuple[str, Callable[[], object]], ...] = (
    ("the modes (eqn_friction, eqn_dyn)", model.modes),
    ("the periodic gait (eqn_T2, eqn_T3)", gait.derive),
    ("STEP 1: boundary conditions", boundary.derive),
    ("STEP 1: the excursion E(T) and h", excursion.derive),
    ("STEP 2: performance and work", performance.derive),
    ("STEP 3 and 5: the optimal G", optimal.derive),
    ("STEP 4: existence conditions", bounds.derive),
    ("the attainable excursion [E_min, E_max]", optimal.attainable),
    ("problem 2 and the friction floor", optimal.problem2),
)


#: what ``wormsym derive`` does after :data:`STEPS` (the last steps of its progress)
REGISTER_STEPS = ("the equation register (printed vs derived)", "extensions (beyond the paper)")


def run_derivations(progress: Callable[[str], None] | None = None, total: int = 0) -> list:
    """Run :data:`STEPS` in order and return their results.

    ``progress``, if given, is called with ``"[k/n] what"`` before each step, ``n`` being
    ``total`` (the steps of a longer task, these first) or ``len(STEPS)``. Each step is
    cached, so a later caller of the derivations (the catalogue, the register) reuses them.
    """
    n = total or len(STEPS)
    done = []
    for k, (what, fn) in enumerate(STEPS, 1):
        if progress:
            progress(f"[{k}/{n}] {what}")
        done.append(fn())
    return done


def derived_results(
    progress: Callable[[str], None] | None = None, total: int = 0
) -> list[tuple[str, list[tuple[str, object]]]]:
    """``[(section, [(name, expression), ...]), ...]`` in the paper's order.

    ``progress`` and ``total`` as in :func:`run_derivations`.
    """
    m, g, b, e, pf, op, bd, at, p2 = run_derivations(progress, total)
    modes_rows = [
        (
            f"case {c}  (f {'+-'[md.sign_f < 0]}, x1' {'+-'[md.sign_x1 < 0]}, "
            f"x2' {'+-'[md.sign_x2 < 0]})",
            (model.in_paper_terms(md.udot), model.in_paper_terms(md.vdot)),
        )
        for c, md in m.items()
    ]
    imp = [
        (f"case {ic.case}: u = {ic.u_expr}, u < 0 is {ic.u_is_negative}", ic.udot)
        for ic in model.impossible_cases()
    ]
    return [
        ("Modes (u', v') from eqn_friction and eqn_dyn, F = |f|", modes_rows),
        ("Cases 7 and 8 cannot occur in a forward gait (u' shown)", imp),
        (
            "Periodic gait",
            [
                ("mode k+3 mirrors mode k", g.mirror_ok),
                ("T2/(T1+T3)", g.T2_over_T1_plus_T3),
                ("T2 (eqn_T2)", g.T2),
                ("T3 (eqn_T3)", g.T3),
                ("T1_max (T3 > 0 needs T1 < T1_max; eqn_bound_final_T1)", g.T1_max),
            ],
        ),
        (
            "STEP 1: boundary conditions",
            [
                ("H(t1+T1)", b.H_end),
                ("G(t2+T2)", b.G_end),
                ("I(t3+T3)", b.I_end),
                ("c1", b.c1),
                ("c2", b.c2),
                ("c3", b.c3),
                ("G(t2+Tmin) (eqn_G_internal)", b.G_mid),
                ("u(t4) - u1", b.u_t4_minus_u1),
            ],
        ),
        (
            "STEP 1: excursion",
            [
                ("E(T)", e.E),
                ("h(T1, u1, v1, Tmin)", e.h),
                ("J_I - J_H under E(T) = L", e.D_IH),
            ],
        ),
        (
            "STEP 2: performance (W in the paper's normalisation: half the actuator's work)",
            [
                ("X", pf.X),
                ("V", pf.V),
                ("W1_const", pf.W1_const),
                ("W2_const", pf.W2_const),
                ("W3_const", pf.W3_const),
                ("W_const(T1, T, u1, v1)", pf.W_const),
                ("W_{T,T1}", pf.W_T),
                ("W_{T,T1} with E(T) = L", pf.W_T_L),
                ("2 W_{T/2} - dissipation on [t1, t4]", pf.energy_balance),
            ],
        ),
        (
            "STEP 3 and 5: optimal G",
            [
                ("tau1", op.tau1),
                ("tau2 (measured from t2 + Tmin)", op.tau2),
                ("Tmin range for 0 <= tau1 <= Tmin", op.tau1_Tmin_range),
                ("Tmin range for 0 <= tau2 <= T2 - Tmin", op.tau2_Tmin_range),
                ("int_{t2}^{t2+Tmin} G", op.J_Ga),
                ("int_{t2+Tmin}^{t3} G", op.J_Gb),
                ("W_{T,T1} (optimal G, E = L)", op.W_T),
                ("P_u = a Tmin^2 + b Tmin + c: a", op.P_u_coeffs[0]),
                ("b", op.P_u_coeffs[1]),
                ("c", op.P_u_coeffs[2]),
                ("vertex Tmin = -b/(2a)", op.Tmin_vertex),
            ],
        ),
        (
            "E(T) = L: the excursion admissible H and I reach (optimal G)",
            [
                ("sigma_H (f_u arc of H)", at.sigma_H),
                ("sigma_I (f_u arc of I)", at.sigma_I),
                ("E_min", at.E_min),
                ("E_max", at.E_max),
            ],
        ),
        (
            "Problem 2 and the friction floor",
            [
                ("dV/dT1 at fixed u1", p2.dV_dT1),
                ("V at the upper bound of u1 (= V_max, for every T1)", p2.V_max),
                ("actuator work per distance >=", p2.dissipation_floor_per_distance),
                ("P_u >=", p2.P_u_floor),
            ],
        ),
        (
            "STEP 4: existence conditions (max of lower <= x <= min of upper)",
            [
                ("T1 upper", bd.T1_upper),
                ("u1 lower", bd.u1_lower),
                ("u1 upper", bd.u1_upper),
                ("v1 lower", bd.v1_lower),
                ("v1 upper", bd.v1_upper),
                ("Tmin lower", bd.Tmin_lower),
                ("Tmin upper", bd.Tmin_upper),
            ],
        ),
    ]


def _everything(progress: Callable[[str], None] | None) -> tuple[list, tuple, tuple]:
    """The derived results, the register's entries and the extensions, with progress.

    ``progress`` hears ``"[k/n] what"`` before each of the ``n`` steps (:data:`STEPS`, then
    :data:`REGISTER_STEPS`).
    """
    n = len(STEPS) + len(REGISTER_STEPS)
    results = derived_results(progress, n)
    done = []
    steps = zip(REGISTER_STEPS, (register.entries, register.extensions), strict=True)
    for k, (what, fn) in enumerate(steps, len(STEPS) + 1):
        if progress:
            progress(f"[{k}/{n}] {what}")
        done.append(fn())
    return results, done[0], done[1]


def derivation_data(progress: Callable[[str], None] | None = None) -> dict[str, object]:
    """What ``wormsym derive --json`` prints: the report's content as data.

    Returns
    -------
    dict
        ``results``: ``{section: {name: {"sympy": text, "latex": text}}}`` in the paper's
        order (the texts of ``wormsym derive`` and ``wormsym derive --latex``);
        ``register``: one object per entry (``label, title, status, section, note,
        evidence``); ``register_counts``: ``{status: number}``; ``extensions``: one object
        per extension (``label, title, generalises, sympy, latex``).
    """
    results, entries, ext = _everything(progress)
    counts = Counter(en.status for en in entries)
    return {
        "results": {
            section: {name: {"sympy": _fmt(x, False), "latex": _fmt(x, True)} for name, x in rows}
            for section, rows in results
        },
        "register": [
            {
                "label": en.label,
                "title": en.title,
                "status": en.status,
                "section": en.section,
                "note": en.note,
                "evidence": en.evidence,
            }
            for en in entries
        ],
        "register_counts": {s: counts[s] for s in register.STATUSES},
        "extensions": [
            {
                "label": x.label,
                "title": x.title,
                "generalises": x.generalises,
                "sympy": _fmt(x.formula, False),
                "latex": _fmt(x.formula, True),
            }
            for x in ext
        ],
    }


def derivation_report(latex: bool = False, progress: Callable[[str], None] | None = None) -> str:
    """All derived results, then the register as a table with a status count.

    ``progress`` (e.g. a stderr writer) hears ``"[k/n] what"`` before each step.
    """
    results, entries, ext = _everything(progress)
    lines = ["wormsym: derived results", "=" * 24, ""]
    for section, rows in results:
        lines.append(section)
        lines.append("-" * len(section))
        for name, expr in rows:
            lines.append(f"  {name}: {_fmt(expr, latex)}")
        lines.append("")
    counts = Counter(en.status for en in entries)
    lines.append("Equation register (printed vs derived)")
    lines.append("-" * 38)
    lines.append(register.table())
    lines.append("")
    lines.append(", ".join(f"{counts[s]} {s}" for s in register.STATUSES))
    lines.append("")
    lines.append("Extensions (beyond the paper; status extension, not errata)")
    lines.append("-" * 59)
    for e in ext:
        gen = f" (reduces to {e.generalises})" if e.generalises else ""
        lines.append(f"  {e.label}: {e.title}{gen}")
    lines.append(f"{len(ext)} extensions")
    return "\n".join(lines)
