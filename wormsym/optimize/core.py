"""Global optima of the energy and speed problems over all periodic forces, with bounds.

Every answer is a pair: a gait (piecewise-constant force over one period and the
velocities at ``t = 0``) whose value is *measured* by the exact simulator, and a bound
that holds for every admissible periodic force (:mod:`wormsym.optimize.bounds`). The
gait is the best of these candidates, each simulated exactly:

* relay gaits (:mod:`wormsym.optimize.relay`; no backward sliding, so ``P_u`` equals the
  floor), on the curve ``E = L`` of their two parameters;
* the paper's class (the symmetric six-mode gait, :mod:`wormsym.design`), sampled over
  its four relative parameters where ``E(T) = L`` is attainable;
* local improvement of the best one by a general piecewise-constant force
  (:mod:`wormsym.optimize.search`), unless ``fast``.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from wormsym.model.params import ParameterError
from wormsym.optimize import bounds
from wormsym.optimize.problem import Gait, Problem, admissible, measure
from wormsym.optimize.relay import relay

__all__ = ["Problem", "Gait", "OptimizeResult", "optimize", "measure", "paper_class"]


def _value(g: Gait, prob: Problem) -> float:
    return g.P_u if prob.problem == "energy" else g.V


def _better(a: Gait, b: Gait | None, prob: Problem) -> bool:
    if b is None:
        return True
    return (
        _value(a, prob) < _value(b, prob)
        if prob.problem == "energy"
        else _value(a, prob) > _value(b, prob)
    )


# -- relay gaits ------------------------------------------------------------------------
def relay_max_excursion(prob: Problem) -> float:
    """The largest ``E`` of a relay gait (pump ``c = f_bw``, relay ``F = f_u``)."""
    return relay(prob.T, prob.f_bw, prob.f_fw, prob.f_u, prob.f_bw).E


def relay_on_curve(prob: Problem, L: float, F: float):
    """The relay gait with relay force ``F`` and ``E = L`` (``c`` by a root), or None."""
    T, fb, ff = prob.T, prob.f_bw, prob.f_fw

    def g(c):
        return relay(T, fb, ff, F, c).E - L

    lo = ff * (1 + 1e-12)
    if g(fb) < 0 or g(lo) > 0:
        return None
    c = fb if g(fb) == 0 else brentq(g, lo, fb, xtol=1e-15, rtol=1e-15, maxiter=200)
    return relay(T, fb, ff, F, c)


def relay_candidates(prob: Problem, L: float, n: int = 24) -> list[Gait]:
    """Relay gaits with ``E = L`` over a grid of relay forces ``F`` in ``(f_fw, f_u]``."""
    out = []
    for F in np.linspace(prob.f_fw, prob.f_u, n + 1)[1:]:
        rg = relay_on_curve(prob, L, float(F))
        if rg is not None:
            g = Gait(rg.segments, rg.state0, f"relay gait (c = {rg.c:.6g}, F = {rg.F:.6g})")
            out.append(measure(g, prob))
    return out


# -- the paper's class --------------------------------------------------------------------
def paper_class(
    prob: Problem, L: float | None = None, n_sample: int = 4000, n_sim: int = 12, seed: int = 0
) -> Gait | None:
    """The best gait of the paper's class at ``prob`` (``E(T) = L``), measured, or None.

    Samples the class's four relative parameters ``(T1r, u_ratio, v_ratio, Tminr)``
    (placed as in :func:`wormsym.paper.second_problem.place`, with the generated evaluators of
    :mod:`wormsym.numeric`), keeps the points where ``E(T) = L`` is
    attainable and the existence conditions hold, and simulates the ``n_sim`` best by the
    derived formula (:mod:`wormsym.design`, bang-bang ``G``, ``H``, ``I`` placed so that
    ``E = L``). The best *measured* admissible gait is returned. A sampled optimum: a
    lower (speed) or upper (energy) estimate of the class's optimum.
    """
    from wormsym import numeric
    from wormsym.design import half_period_arcs, period_force
    from wormsym.numeric import formulas

    def fn(name):  # a generated evaluator (no validation) called with all nine parameters
        idx = [numeric.PARAMS.index(a) for a in numeric.ARGS[name]]
        f = getattr(formulas, name)
        return lambda *a: f(*(a[i] for i in idx))

    L = prob.L if L is None else L

    def args(T1v, u1v=0.0, v1v=0.0, Tminv=0.0):
        return (prob.T, prob.f_bw, prob.f_fw, prob.f_u, L, T1v, u1v, v1v, Tminv)

    rng = np.random.default_rng(seed)
    T1r, Tr, ur, vr = rng.random((4, n_sample)) * (1 - 2e-6) + 1e-6
    with np.errstate(all="ignore"):
        T1v = T1r * fn("T1_hi")(*args(0.0))
        ulo, uhi = fn("u1_lo")(*args(T1v)), fn("u1_hi")(*args(T1v))
        u1 = ulo + ur * (uhi - ulo)
        vlo, vhi = fn("v1_lo")(*args(T1v, u1)), fn("v1_hi")(*args(T1v, u1))
        v1 = vlo + vr * (vhi - vlo)
        tlo, thi = fn("Tmin_lo")(*args(T1v, u1, v1)), fn("Tmin_hi")(*args(T1v, u1, v1))
        Tm = tlo + Tr * (thi - tlo)
        a = args(T1v, u1, v1, Tm)
        El, Eh = fn("E_min")(*a), fn("E_max")(*a)
        key = fn("V")(*a) if prob.problem == "speed" else -fn("P_u")(*a)
        bad = numeric.violations(
            T=prob.T,
            f_bw=prob.f_bw,
            f_fw=prob.f_fw,
            f_u=prob.f_u,
            L=L,
            T1=T1v,
            u1=u1,
            v1=v1,
            Tmin=Tm,
        )
        ok = ~bad & (El <= L) & (L <= Eh) & np.isfinite(key) & (thi > tlo)
        if prob.problem == "energy":  # the formula can undercut the floor where it is invalid
            ok &= -key >= prob.floor * (1 - 1e-9)
    idx = np.where(ok)[0]
    if idx.size == 0:
        return None
    best = None
    for j in idx[np.argsort(-key[idx])][:n_sim]:
        kw = dict(
            T=prob.T,
            f_bw=prob.f_bw,
            f_fw=prob.f_fw,
            f_u=prob.f_u,
            L=L,
            T1=T1v[j],
            u1=u1[j],
            v1=v1[j],
            Tmin=Tm[j],
        )
        try:
            vals = numeric.evaluate_point(**{k: float(x) for k, x in kw.items()})
            from fractions import Fraction

            values = {k: (v if k == "L_attainable" else Fraction(v)) for k, v in vals.items()}
            prm = {k: Fraction(float(kw[k])) for k in ("T", "T1", "Tmin", "f_bw", "f_u")}
            arcs = half_period_arcs(values, prm, "optimal")
        except (ParameterError, ValueError, ZeroDivisionError):
            continue
        force = period_force(arcs, prm["T"])
        segs = [
            [b - a_, v]
            for a_, b, v in zip(force.breaks, force.breaks[1:], force.values, strict=False)
        ]
        w0 = (float(u1[j] - v1[j]), float(u1[j] + v1[j]))
        gt = measure(Gait(segs, w0, "paper's class (symmetric six-mode gait)"), prob)
        sub = Problem(prob.problem, "equal", prob.T, prob.f_bw, prob.f_fw, prob.f_u, L)
        if admissible(gt, sub) and _better(gt, best, prob):
            best = gt
    return best


# -- the driver ----------------------------------------------------------------------------
@dataclass
class OptimizeResult:
    """An answer: the best measured gait, the certified bound and their gap.

    Attributes
    ----------
    problem : Problem
    gait : Gait
        Its ``segments``/``state0`` simulate exactly to ``value``.
    value : float
        ``P_u`` (energy) or ``V`` (speed) of ``gait``, measured.
    bound : float
        Lower bound on ``P_u`` / upper bound on ``V`` over every admissible force.
    gap : float
        ``|value - bound| / |bound|``.
    paper_class : Gait or None
        The best sampled gait of the paper's class at the same parameters.
    paper_class_reason : str
        Why ``paper_class`` is None, if it is.
    method : str
        How the gait and the bound were obtained.
    seconds : float
        Wall time.
    """

    problem: Problem
    gait: Gait
    value: float
    bound: float
    gap: float
    paper_class: Gait | None
    paper_class_reason: str
    method: str
    seconds: float

    def as_json(self) -> dict:
        """The keys of ``wormsym optimize --json``."""
        g = self.gait
        pc = self.paper_class
        return {
            "problem": self.problem.problem,
            "excursion": self.problem.excursion,
            "value": self.value,
            "bound": self.bound,
            "gap": self.gap,
            "segments": [[float(a), float(b)] for a, b in g.segments],
            "x1_dot0": g.state0[0],
            "x2_dot0": g.state0[1],
            "E": g.E,
            "X": g.X,
            "V": g.V,
            "P_u": g.P_u,
            "paper_class_value": None if pc is None else _value(pc, self.problem),
            "paper_class_reason": self.paper_class_reason or None,  # a reason, or null
            "source": g.source,
            "method": self.method,
            "seconds": self.seconds,
        }


def _progress(on: bool, msg: str) -> None:
    if on:
        print(f"wormsym optimize: {msg}", file=sys.stderr, flush=True)


def optimize(
    problem: str,
    T: float,
    f_bw: float,
    f_fw: float,
    f_u: float,
    L: float,
    excursion: str = "equal",
    fast: bool = False,
    progress: bool = False,
    paper: bool = True,
    budget: float = 50.0,
) -> OptimizeResult:
    """Solve the energy or speed problem over all ``T``-periodic forces ``|f| <= f_u``.

    Parameters
    ----------
    problem : {"energy", "speed"}
        Minimise ``P_u`` or maximise ``V``.
    T, f_bw, f_fw, f_u, L : float
        Period, friction, actuator bound, excursion.
    excursion : {"equal", "at-most"}
        ``E(T) = L`` or ``E(T) <= L``.
    fast : bool
        Skip the local improvement (still certified: the bound does not depend on it).
    progress : bool
        Print progress to stderr.
    paper : bool
        Also compute the paper's class optimum (``paper_class``).
    budget : float
        Wall-time budget of the local search, seconds.

    Returns
    -------
    OptimizeResult

    Raises
    ------
    ParameterError
        Bad constants, ``L`` beyond every gait's reach, or no admissible gait found.
    """
    t0 = time.perf_counter()
    prob = Problem(problem, excursion, T, f_bw, f_fw, f_u, L)
    bound = prob.bound()
    Lr = relay_max_excursion(prob)
    cands: list[Gait] = []
    method = []
    # relay gaits: E = L directly, or E = min(L, their reach) for the variant E <= L
    targets = [L] if excursion == "equal" else sorted({min(L, Lr)})
    for Lt in targets:
        if Lt <= Lr * (1 + 1e-12):
            n = 1 if problem == "energy" else (8 if fast else 24)
            Fs = [f_u] if problem == "energy" else None
            if Fs:
                rg = relay_on_curve(prob, Lt, f_u)
                if rg is not None:
                    cands.append(
                        measure(
                            Gait(
                                rg.segments,
                                rg.state0,
                                f"relay gait (c = {rg.c:.6g}, F = {rg.F:.6g})",
                            ),
                            prob,
                        )
                    )
            else:
                cands += relay_candidates(prob, Lt, n)
    _progress(progress, f"{len(cands)} relay gait(s) simulated ({time.perf_counter() - t0:.2f} s)")
    method.append("relay gaits (no backward sliding, closed form)")
    pc, reason = None, ""
    if paper or not cands or problem == "speed":
        try:
            pc = paper_class(prob, n_sample=1500 if fast else 6000, n_sim=4 if fast else 16)
        except Exception as exc:  # noqa: BLE001 (the class's evaluators may refuse a point)
            pc, reason = None, f"the paper's class could not be evaluated: {exc}"
        reason = reason or (
            ""
            if pc is not None
            else (
                "no sampled point of the paper's class reaches E(T) = L "
                "(L outside its attainable band)"
            )
        )
        if pc is not None:
            cands.append(pc)
        _progress(progress, f"paper's class sampled ({time.perf_counter() - t0:.2f} s)")
        method.append("the paper's class (sampled, simulated)")
    if excursion == "at-most" and problem == "speed":
        # E = L is one of the admissible excursions: its answer is a candidate too
        try:
            eq = optimize(
                problem, T, f_bw, f_fw, f_u, L, "equal", fast, progress, False, budget=0.6 * budget
            )
            cands.append(eq.gait)
            method.append("the answer of E = L")
        except ParameterError:
            pass
    good = [g for g in cands if admissible(g, prob)]
    best = None
    for g in good:
        if _better(g, best, prob):
            best = g
    done = problem == "energy" and best is not None and best.P_u <= bound * (1 + 1e-12)
    if not done:
        from wormsym.optimize.search import default_starts, improve, symmetric_search

        rel = [relay_on_curve(prob, Lt, F) for Lt in targets for F in (prob.f_u, 0.5 * prob.f_u)]
        starts = default_starts(prob, 0 if fast else 8, relay_gaits=[r for r in rel if r])
        if fast:
            starts = starts[:4]
        left = budget - (time.perf_counter() - t0)
        found = symmetric_search(
            prob,
            starts,
            progress=progress,
            budget=min(2.5, left) if fast else 0.6 * left,
            maxiter=30 if fast else 80,
        )
        for g in found:
            if _better(g, best, prob):
                best = g
        method.append("multi-start search over forces with f(t + T/2) = -f(t) (exact events)")
        for _ in range(0 if fast else 2):  # refine: split every half-period segment in two
            left = budget - (time.perf_counter() - t0)
            if left < 8 or best is None or not best.source.startswith("symmetric"):
                break
            half = best.segments[: len(best.segments) // 2]
            durs = [x for d, _ in half for x in (d / 2, d / 2)]
            vals = [x for _, v in half for x in (v, v)]
            ref = symmetric_search(
                prob,
                [(durs, vals, list(best.state0))],
                progress=progress,
                budget=0.5 * left,
                maxiter=150,
            )
            if not ref or not _better(ref[0], best, prob):
                break
            best = ref[0]
            best.source = f"symmetric search, refined to {len(durs)} half-period segments"
    if not fast and best is not None and not done:
        cur = best
        for _ in range(3):  # general (asymmetric) rounds while they improve, within the budget
            left = budget - (time.perf_counter() - t0)
            if left < 3:
                break
            imp = improve(cur, prob, progress=progress, budget=min(15.0, left - 1))
            if imp is None or not admissible(imp, prob) or not _better(imp, cur, prob):
                break
            cur = imp
        if _better(cur, best, prob):
            best = cur
        method.append("local improvement without symmetry (general piecewise-constant force)")
    if best is None:
        raise ParameterError(
            f"no admissible gait found for L = {L:.12g} (the relay gaits reach E <= {Lr:.12g}; "
            f"no gait reaches more than kappa T^2/4 = "
            f"{bounds.max_excursion(T, f_bw, f_fw, f_u):.12g})"
        )
    value = _value(best, prob)
    gap = abs(value - bound) / abs(bound)
    method.append(
        "bound: energy floor f_fw/T (eqn_P_U)"
        if problem == "energy"
        else "bound: min(layer-cake V_B(L), period bound) (wormsym.optimize.bounds)"
    )
    return OptimizeResult(
        prob, best, value, bound, gap, pc, reason, "; ".join(method), time.perf_counter() - t0
    )
