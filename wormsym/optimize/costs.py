"""What a gait costs: the positive and absolute work costs of the energy problem.

The paper's energy problem charges the net signed actuator work per distance,
``P_u = W / (T X)`` (``eqn_P_U``, ``W`` half the actuator's ``int f (x2' - x1') dt``): work
the actuator takes back while braking counts in its favour, as if every joule were
recovered. The costs ``positive`` (``int max(p, 0) dt``: nothing recovered) and
``absolute`` (``int |p| dt``: braking costs as much as driving) charge it otherwise, with
the same normalisation (:class:`wormsym.optimize.problem.Problem`'s ``cost``).

**The floor (proved in chapter 10).** For every periodic gait ``|p| >= max(p, 0) >= p``
pointwise, so ``P_absolute >= P_positive >= P_u >= f_fw / T``: the net floor bounds every
cost. Equality ``P_positive = f_fw / T`` holds exactly when the power is never negative
and no block slides backward; such a gait has ``E <= f_fw T^2 / 8`` (unit masses), and
for ``L <= (f_fw T^2 / 8)(1 - f_fw / f_bw)`` :func:`gentle_gait` attains the floor with
``E = L``: there it is optimal for all three costs.

:func:`improve_cost` is the local search of a cost (SLSQP on a general piecewise-constant
force, each trial simulated by the event-driven route in doubles), as
``wormsym.optimize.search``'s ``improve`` is for the net cost.
"""

from __future__ import annotations

import numpy as np

from wormsym.model.crawler import Block
from wormsym.optimize.problem import Gait, GaitKind, Problem, measure
from wormsym.optimize.search import polished_gait
from wormsym.optimize.slsqp import (
    Evaluator,
    Layout,
    LocalProblem,
    PolishOptions,
    SlsqpOptions,
    minimize_slsqp,
)
from wormsym.simulate import PiecewiseConstant, simulate_chain

__all__ = ["gentle_excursion", "gentle_gait", "improve_cost", "cost_run"]

#: the keys of the work each cost charges, in a run's mapping (:func:`cost_run`)
WORK_KEY = {"net": "work", "positive": "work_positive", "absolute": "work_absolute"}


def gentle_excursion(T: float, f_bw: float, f_fw: float) -> float:
    """``(f_fw T^2 / 8)(1 - f_fw / f_bw)``: the largest ``E`` of :func:`gentle_gait`.

    Parameters
    ----------
    T, f_bw, f_fw : float
        The period and the friction (unit masses).

    Returns
    -------
    float
    """
    return f_fw * T * T / 8 * (1 - f_fw / f_bw)


def gentle_gait(prob: Problem) -> Gait | None:
    """The four-segment gait of ``E = L`` whose power is never negative, or None.

    ``f = F`` for ``t1``, ``0`` for ``T/2 - t1``, ``-F`` for ``t1``, ``0`` for ``T/2 - t1``
    from rest, with ``F = f_fw / (1 - 8 L / (f_fw T^2))`` and ``t1 = (T/2) f_fw / F``. Block 1
    holds while block 2 is driven forward (``F <= f_bw``) and coasts to rest on its own
    friction (``f = 0``: no braking work), then the roles swap. No block slides backward
    and the power ``f (x2' - x1')`` is never negative, so its net, positive and absolute
    work all equal the dissipation ``2 f_fw X``: the cost is ``f_fw / T`` for all three
    costs, the proved floor. ``E = (f_fw T^2 / 8)(1 - f_fw / F) = L``. None where
    ``L > gentle_excursion`` (``F`` would exceed ``f_bw``).

    Parameters
    ----------
    prob : Problem
        The instance (its ``T, f_bw, f_fw, L``; ``f_u >= f_bw`` always).

    Returns
    -------
    Gait or None
        Measured at ``prob``.
    """
    T, fb, ff, L = prob.T, prob.f_bw, prob.f_fw, prob.L
    if not L <= gentle_excursion(T, fb, ff):
        return None
    F = min(ff / (1 - 8 * L / (ff * T * T)), fb)
    t1 = T / 2 * ff / F
    segs = [[t1, F], [T / 2 - t1, 0.0], [t1, -F], [T / 2 - t1, 0.0]]
    src = f"gentle gait (F = {F:.6g}: drive, coast, never a negative power)"
    return measure(Gait(segs, (0.0, 0.0), src, kind=GaitKind.GIVEN), prob)


def cost_run(prob: Problem, durs, vals, w0) -> dict:
    """One period of the force ``(durs, vals)`` from velocities ``w0``, event to event in doubles.

    Returns the mapping the local search reads: ``w`` (the velocities' change), ``drift``
    (of ``d``), ``E``, ``X``, ``work``, ``work_positive``, ``work_absolute`` (the actuator's,
    by :class:`wormsym.simulate.chain.ChainResult`).
    """
    br = np.concatenate([[0.0], np.cumsum([float(d) for d in durs])])
    force = PiecewiseConstant(tuple(br), tuple(float(v) for v in vals), periodic=False)
    blocks = [Block(1.0, prob.f_fw, prob.f_bw)] * 2
    r = simulate_chain(
        blocks, [force], [0.0, 0.0], [float(w0[0]), float(w0[1])], (0.0, float(br[-1])),
        exact=False,
    )  # fmt: skip
    (x1, x2), (w1, w2) = r.final_state
    e = r.excursion_extrema(0)
    return {
        "w": (w1 - float(w0[0]), w2 - float(w0[1])),
        "drift": x2 - x1,
        "E": e["d_max"] - e["d_min"],
        "X": (x1 + x2) / 2,
        "work": r.actuator_work[0],
        "work_positive": r.actuator_work_positive[0],
        "work_absolute": r.actuator_work_absolute[0],
    }


def _local_problem(prob: Problem, layout: Layout, maxiter: int) -> LocalProblem:
    """The local problem of ``prob.cost``: periodic velocities and ``d``, the excursion."""
    L, T, key = prob.L, prob.T, WORK_KEY[prob.cost]
    equal = prob.excursion == "equal"

    def equations(r, scale):
        out = [r["w"][0], r["w"][1], r["drift"]]
        if equal:
            out.append((r["E"] - L) / L if scale else r["E"] - L)
        return out

    return LocalProblem(
        layout=layout,
        run=lambda durs, vals, w0: cost_run(prob, durs, vals, w0),
        value=lambda r: r[key] / 2 / (T * r["X"]) / prob.floor,
        residuals=lambda r: equations(r, True),
        n_eq=3 + equal,
        polish_residuals=lambda r: equations(r, False),
        slsqp=SlsqpOptions(maxiter),
        polish=PolishOptions("hybr", 1e-14),
        slack=None if equal else (lambda r: (L - (r or {"E": 2 * L})["E"]) / L),
    )


def improve_cost(gait: Gait, prob: Problem, maxiter: int = 60, split: bool = True) -> Gait | None:
    """A gait of lower ``prob.cost`` near ``gait`` (admissible, measured), or None.

    The unknowns are every segment's duration and force and the start velocities; with
    ``split`` every segment is first cut in two, so the search can place the coasting
    segments the positive cost asks for. SLSQP (finite differences, ``maxiter``
    iterations: a count, no clock) on the cost per distance, then a Newton polish of the
    periodicity and excursion equations; a restriction (an achieved value, not a bound).

    Parameters
    ----------
    gait : Gait
        The start (admissible at ``prob``).
    prob : Problem
        The instance; its ``cost`` is the objective.
    maxiter : int
        SLSQP iterations.
    split : bool
        Cut each segment in two first.

    Returns
    -------
    Gait or None
    """
    segs = [list(s) for s in gait.segments]
    if split:
        segs = [[d / 2, f] for d, f in segs for _ in (0, 1)]
    N = len(segs)
    x0 = np.array([d for d, _ in segs] + [f for _, f in segs] + list(gait.state0), dtype=float)
    layout = Layout(N, N, 2, prob.T, prob.f_u)
    ev = Evaluator(_local_problem(prob, layout, maxiter))
    x = minimize_slsqp(ev, x0)
    if x is None:
        return None
    source = f"local search of the {prob.cost} cost from: {gait.source}"
    return polished_gait(ev, layout, x, prob, source, strokes=gait.strokes)
