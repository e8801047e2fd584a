"""First-order necessary conditions (KKT) of a returned gait, by finite differences.

The continuous-time conditions are Pontryagin's (:mod:`wormsym.optimize.pontryagin`, the
book chapter "How good is the paper's gait?"); this is their discrete analogue, rigorous
for a finite-dimensional problem: the gait's own parametrisation, *arc by arc*.

**The parametrised problem.** The gait's segments keep their order and their switching
structure; what moves is

* every segment's force level ``f_k`` (the derivative of the value with respect to it is
  the integral of Pontryagin's switching function over the segment), except on a *coast
  plateau* (``v = 0`` on the whole segment: a boundary arc of the state constraint, where
  the force is fixed by keeping ``d`` at its extreme);
* every segment's duration, except where the segment ends at an event of the motion that
  the nominal gait places exactly at the switch (a block stops, or ``v`` reaches 0 before a
  plateau): those durations are *anchored*, recomputed from the state by the same event
  (``t = -w/a`` in the segment's constant accelerations), so the structure is kept and
  every function below is differentiable;
* the velocities at ``t = 0`` (a block at rest there stays at rest).

The constraints are the periodic velocities and ``d``, the durations summing to ``T``, the
excursion as the pairs of ``d``'s extreme points that span it (``d_i - d_j <= L``, active
where they span ``E = L``; for ``E <= L`` only if active), ``|f| <= f_u`` and, on a hold
at the edge of sticking (a block at rest pushed exactly at a static threshold), the
threshold as a bound (beyond it the block slides and the structure changes).

**The condition.** At a local maximum of ``V`` (minimum of ``P_u``) of this problem that
satisfies a constraint qualification, there are multipliers with
``grad value = sum(lambda_i grad g_i) + sum(mu_j grad h_j) + bound terms``: the equality
multipliers free, the excursion multipliers ``>= 0`` for ``E <= L`` (free for ``E = L``, a
weaker but still necessary condition), the bound multipliers signed (a force at ``+f_u``
needs a non-negative reduced gradient, at ``-f_u`` a non-positive one, an interior one 0).
They are found by non-negative least squares; ``max_violation`` is the residual's largest
entry, each gradient scaled by its variable's unit (``f_u``, ``T``, ``f_bw T``) and by the
value. It is a necessary condition only: it can refute, never prove, optimality.

**Numerics.** Central differences with step ``STEP`` times the variable's unit, one-sided
into the feasible side at a bound; the values are those of the event-to-event stepping
``wormsym.optimize.search.lean_period`` (the exact simulator's rules, and the
nominal gait is checked against :func:`wormsym.optimize.problem.measure`). A variable whose
one-sided differences disagree by more than ``KINK_TOL`` is a switching coincidence the
check does not anchor: the check then reports ``checked: false`` with the reason, never a
pass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from wormsym.optimize.problem import Gait, Problem, measure
from wormsym.optimize.search import lean_period

__all__ = [
    "NecessaryConditions",
    "STEP",
    "TOL",
    "KINK_TOL",
    "check",
    "not_applicable",
    "perturbed",
]

#: finite-difference step, relative to the variable's unit
STEP = 1e-6
#: the largest scaled KKT residual accepted
TOL = 1e-4
#: one-sided differences that disagree by more than this (scaled): a kink
KINK_TOL = 1e-2
#: a velocity (relative to ``f_bw T``) or a ``d`` (relative to ``L``) this close is equal
_EVENT_REL = 1e-6


@dataclass(frozen=True)
class NecessaryConditions:
    """The first-order check of a gait (module docstring).

    Attributes
    ----------
    checked : bool
        The check applied (else ``reason`` says why).
    holds : bool or None
        Multipliers exist to ``max_violation <= tolerance``.
    max_violation : float or None
        The largest scaled KKT residual.
    excursion_multiplier : float or None
        ``d value / d L`` from the excursion multipliers (0 when ``E <= L`` is inactive;
        None where the check does not apply or fails).
    segments : int
        Segments of the gait.
    variables : int
        Parameters varied.
    method : str
        What was done.
    reason : str or None
        Why the check did not apply, or why it fails.
    """

    checked: bool
    holds: bool | None
    max_violation: float | None
    excursion_multiplier: float | None
    segments: int
    variables: int
    method: str
    reason: str | None

    def as_json(self) -> dict:
        """The ``necessary_conditions`` object of ``wormsym optimize --json``."""
        v, m = self.max_violation, self.excursion_multiplier
        return {  # the figures to the digits the finite differences support
            "checked": self.checked,
            "holds": self.holds,
            "max_violation": None if v is None else float(f"{v:.2g}"),
            "excursion_multiplier": None if m is None else float(f"{m:.6g}"),
            "segments": self.segments,
            "variables": self.variables,
            "step": STEP,
            "tolerance": TOL,
            "method": self.method,
            "reason": self.reason,
        }

    def scaled(self, per_L: float) -> NecessaryConditions:
        """The same check with ``excursion_multiplier`` multiplied by ``per_L``.

        The check is run in the search's units (:class:`wormsym.optimize.core.Scale`); every
        residual is dimensionless, the multiplier ``d value / d L`` is not.
        """
        m = self.excursion_multiplier
        return replace(self, excursion_multiplier=None if m is None else m * per_L)

    @property
    def words(self) -> str:
        """One line for the text output."""
        if not self.checked:
            return f"necessary conditions: not checked ({self.reason})"
        verdict = "hold" if self.holds else "FAIL"
        return (
            f"necessary conditions (KKT over {self.variables} arc parameters): {verdict}, "
            f"max violation {self.max_violation:.2g} (tolerance {TOL:g})"
        )


METHOD = (
    "first-order KKT of the arc-by-arc parametrisation (forces, free durations, start "
    "velocities; event-anchored durations), central differences, NNLS multipliers"
)


def not_applicable(reason: str, segments: int = 0) -> NecessaryConditions:
    """A check that does not apply, with its ``reason`` (never a silent pass)."""
    return NecessaryConditions(False, None, None, None, segments, 0, METHOD, reason)


@dataclass(frozen=True)
class _Structure:
    """The nominal gait's switching structure (module docstring)."""

    forces: np.ndarray
    durations: np.ndarray
    w0: tuple[float, float]
    anchor: list  # per segment: None, ("stop", i) or ("meet",)
    accel: np.ndarray  # (N, 2) nominal accelerations of anchored segments
    slides: np.ndarray  # (N, 2) d a_i / d f on anchored segments (-1, +1 or 0)
    plateau: list[bool]
    edge: list[int]  # +1: f <= f_k is a bound (static threshold), -1: f >= f_k, 0: none
    rest0: tuple[bool, bool]


def _step_segment(prob: Problem, h: float, f: float, w1: float, w2: float):
    return lean_period(prob.f_fw, prob.f_bw, [h], [f], w1, w2)


def _structure(g: Gait, prob: Problem) -> _Structure:
    N = len(g.segments)
    durs = np.array([s[0] for s in g.segments], float)
    fs = np.array([s[1] for s in g.segments], float)
    tol_w = _EVENT_REL * prob.f_bw * prob.T
    w1, w2 = g.state0
    starts, ends = [], []
    for h, f in zip(durs, fs, strict=True):
        starts.append((w1, w2))
        w1, w2, *_ = _step_segment(prob, h, f, w1, w2)
        ends.append((w1, w2))
    plateau = [
        abs(a[1] - a[0]) <= tol_w and abs(b[1] - b[0]) <= tol_w and a[0] > tol_w
        for a, b in zip(starts, ends, strict=True)
    ]
    anchor: list = [None] * N
    accel = np.zeros((N, 2))
    slides = np.zeros((N, 2))
    edge = [0] * N
    for k in range(N):
        (a1, a2), (b1, b2) = starts[k], ends[k]
        acc = ((b1 - a1) / durs[k], (b2 - a2) / durs[k])
        for i, (wa, wb) in enumerate(((a1, b1), (a2, b2))):
            if abs(wa) > tol_w and abs(wb) <= tol_w:
                anchor[k] = ("stop", i)
        if anchor[k] is None and plateau[(k + 1) % N] and not plateau[k]:
            if abs(a2 - a1) > tol_w:
                anchor[k] = ("meet",)
        accel[k] = acc
        moved = (abs(b1 - a1) > tol_w, abs(b2 - a2) > tol_w)
        slides[k] = [(-1.0 if i == 0 else 1.0) if moved[i] else 0.0 for i in range(2)]
        # a hold at the edge of sticking: a block at rest all segment, pushed at a threshold
        for i, (wa, wb) in enumerate(((a1, b1), (a2, b2))):
            if abs(wa) <= tol_w and abs(wb) <= tol_w:
                push = -fs[k] if i == 0 else fs[k]
                if math.isclose(push, -prob.f_bw, rel_tol=1e-9):
                    edge[k] = 1 if i == 0 else -1  # more |push| slides it backward
                elif math.isclose(push, prob.f_fw, rel_tol=1e-9):
                    edge[k] = -1 if i == 0 else 1
    rest0 = (abs(g.state0[0]) <= tol_w, abs(g.state0[1]) <= tol_w)
    return _Structure(fs, durs, g.state0, anchor, accel, slides, plateau, edge, rest0)


def perturbed(st: _Structure, prob: Problem, fs: np.ndarray, durs: np.ndarray, w0) -> dict:
    """The functions of the check at forces ``fs``, free durations ``durs``, start ``w0``.

    Anchored durations are recomputed (``durs`` is ignored there). Returns the objective
    (``V``, or ``-P_u``), the residuals (velocities, ``d``, the period) and the ``d``
    extremes of every segment.
    """
    w1, w2 = w0
    x1 = x2 = 0.0
    dlo, dhi, used = [], [], []
    work = 0.0
    for k in range(len(fs)):
        h = durs[k]
        an = st.anchor[k]
        if an is not None:
            df = fs[k] - st.forces[k]
            a = st.accel[k] + st.slides[k] * df
            if an[0] == "stop":
                i = an[1]
                h = -(w1, w2)[i] / a[i]
            else:
                h = -(w2 - w1) / (a[1] - a[0])
            if not h > 0:
                raise ValueError("an anchored event left its segment")
        y1, y2, dx1, dx2, mn, mx, wk = _step_segment(prob, h, fs[k], w1, w2)
        d = x2 - x1
        dlo.append(d + mn)
        dhi.append(d + mx)
        x1, x2, w1, w2 = x1 + dx1, x2 + dx2, y1, y2
        work += wk
        used.append(h)
    X = (x1 + x2) / 2
    T = prob.T
    value = X / T if prob.problem == "speed" else -(work / 2) / (T * X)
    return {
        "value": value,
        "eq": np.array([w1 - w0[0], w2 - w0[1], x2 - x1, sum(used) - T]),
        "dlo": np.array(dlo),
        "dhi": np.array(dhi),
    }


def check(gait: Gait, prob: Problem) -> NecessaryConditions:
    """The first-order KKT check of ``gait`` (measured) at ``prob`` (module docstring)."""
    from scipy.optimize import nnls

    N = len(gait.segments)

    def refuse(reason: str, nv: int = 0) -> NecessaryConditions:
        return replace(not_applicable(reason, N), variables=nv)

    st = _structure(gait, prob)
    # the variables: (kind, index, unit, bound side: +1 upper, -1 lower, 0 free)
    var = []
    for k in range(N):
        if not st.plateau[k]:
            side = st.edge[k]
            if math.isclose(abs(st.forces[k]), prob.f_u, rel_tol=1e-9):
                side = 1 if st.forces[k] > 0 else -1
            var.append(("f", k, prob.f_u, side))
        if st.anchor[k] is None:
            var.append(("t", k, prob.T, 0))
    for i in range(2):
        if not st.rest0[i]:
            var.append(("w", i, prob.f_bw * prob.T, 0))

    def run(j=None, s=0.0):
        fs, durs, w0 = st.forces.copy(), st.durations.copy(), list(st.w0)
        if j is not None:
            kind, i, unit, _ = var[j]
            dx = s * STEP * unit
            if kind == "f":
                fs[i] += dx
            elif kind == "t":
                durs[i] += dx
            else:
                w0[i] += dx
        return perturbed(st, prob, fs, durs, w0)

    try:
        r0 = run()
    except (ValueError, RuntimeError, ZeroDivisionError) as exc:
        return refuse(f"the gait's structure could not be re-stepped: {exc}")
    ref = measure(Gait(gait.segments, gait.state0, gait.source), prob)
    val_ref = ref.V if prob.problem == "speed" else -ref.P_u
    if not math.isclose(r0["value"], val_ref, rel_tol=1e-7):
        return refuse(f"the re-stepped value {r0['value']:.12g} differs from {val_ref:.12g}")
    dmax, dmin = float(r0["dhi"].max()), float(r0["dlo"].min())
    E = dmax - dmin
    tol_d = _EVENT_REL * prob.L
    active = prob.excursion == "equal" or E >= prob.L * (1 - 1e-7)
    tops = np.where(r0["dhi"] >= dmax - tol_d)[0]
    bots = np.where(r0["dlo"] <= dmin + tol_d)[0]
    pairs = [(a, b) for a in tops for b in bots] if active else []
    scale_v = abs(r0["value"])

    def funcs(r):  # objective, equalities, excursion pairs
        exc = np.array([r["dhi"][a] - r["dlo"][b] for a, b in pairs])
        return np.concatenate([[r["value"]], r["eq"], exc])

    f0 = funcs(r0)
    grads = np.zeros((len(var), len(f0)))
    kinks = []
    try:
        for j, (_, _, _, side) in enumerate(var):
            up = funcs(run(j, 1.0)) if side <= 0 else None
            dn = funcs(run(j, -1.0)) if side >= 0 else None
            if up is not None and dn is not None:
                dp, dm = (up - f0) / STEP, (f0 - dn) / STEP
                if abs(dp[0] - dm[0]) > KINK_TOL * scale_v:
                    kinks.append(var[j][:2])
                grads[j] = (up - dn) / (2 * STEP)
            else:
                grads[j] = (up - f0) / STEP if up is not None else (f0 - dn) / STEP
    except (ValueError, RuntimeError, ZeroDivisionError) as exc:
        return refuse(f"a perturbed gait left the structure: {exc}", len(var))
    if kinks:
        return refuse(
            f"not differentiable in {len(kinks)} parameter(s) (a switching coincidence "
            f"the arc parametrisation does not anchor, first {kinks[0]})",
            len(var),
        )
    gv = grads[:, 0] / scale_v
    G = grads[:, 1:]
    cols, signs = [], []  # columns of the multiplier system; sign: 0 free, 1 non-negative
    n_eq = 4
    scale_c = []
    for c in range(G.shape[1]):
        nrm = float(np.linalg.norm(G[:, c])) or 1.0
        scale_c.append(nrm)
        cols.append(G[:, c] / nrm)
        free = c < n_eq or prob.excursion == "equal"
        signs.append(0 if free else 1)  # the objective is maximised: mu >= 0
    for j, (_, _, _, side) in enumerate(var):
        if side != 0:
            e = np.zeros(len(var))
            e[j] = 1.0
            cols.append(side * e)
            signs.append(1)
            scale_c.append(1.0)
    # non-negative least squares: free columns split in two
    A, owner = [], []  # (column, sign) of every NNLS unknown
    for c, (col, sg) in enumerate(zip(cols, signs, strict=True)):
        if sg == 0:
            A += [col, -col]
            owner += [(c, 1.0), (c, -1.0)]
        else:
            A.append(sg * col)
            owner.append((c, float(sg)))
    A = np.array(A).T
    z, _ = nnls(A, gv, maxiter=50 * A.shape[1])
    resid = gv - A @ z
    viol = float(np.max(np.abs(resid))) if resid.size else 0.0
    mult = np.zeros(len(cols))
    for zz, (c, sg) in zip(z, owner, strict=True):
        mult[c] += sg * zz * scale_v / scale_c[c]
    exc_mult = float(sum(mult[n_eq : n_eq + len(pairs)]))  # d value / d L
    if prob.problem == "energy":
        exc_mult = -exc_mult  # the objective was -P_u
    if abs(exc_mult) * prob.L <= TOL * scale_v:  # an elasticity below the tolerance: 0
        exc_mult = 0.0
    holds = viol <= TOL
    reason = None if holds else f"no multipliers fit: scaled residual {viol:.3g} > {TOL:g}"
    if not holds:  # no multipliers: the best fit's would mean nothing
        exc_mult = None
    elif not active:
        exc_mult = 0.0
    return NecessaryConditions(True, holds, viol, exc_mult, N, len(var), METHOD, reason)
