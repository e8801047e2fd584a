"""The energy and speed problems searched over periodic forces, beside proved bounds.

Every answer is a pair: a gait (piecewise-constant force over one period and the
velocities at ``t = 0``) whose value is *measured* by the exact simulator, and a bound
that holds for every admissible periodic force (:mod:`wormsym.optimize.bounds`); the word
"optimal" (``status``) is used only where the two meet. The search runs in fixed units
(:class:`Scale`) over ``m = 1, 2, ...`` strokes per period (a gait of period ``T/m`` tiled ``m``
times, then improved with the strokes free to differ); each stroke is the best of these
candidates, each simulated exactly:

* relay gaits (:mod:`wormsym.optimize.relay`; no backward sliding, so ``P_u`` equals the
  floor), on the curve ``E = L`` of their two parameters;
* the paper's class (the symmetric six-mode gait, :mod:`wormsym.design`), sampled over
  its four relative parameters where ``E(T) = L`` is attainable;
* local improvement of the best one by a general piecewise-constant force
  (``wormsym.optimize.search``), unless ``fast``.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from scipy.optimize import brentq

from wormsym import numeric
from wormsym.design import half_period_arcs, period_force
from wormsym.model.params import NoGaitFoundError, ParameterError
from wormsym.numeric import formulas
from wormsym.optimize import bounds, costs, lobes, necessary
from wormsym.optimize.necessary import NecessaryConditions
from wormsym.optimize.problem import Gait, GaitKind, Problem, admissible, measure, verify
from wormsym.optimize.relay import RelayGait, relay
from wormsym.optimize.search import default_starts, improve, symmetric_search
from wormsym.optimize.verdict import Shown, Verdict, verdict
from wormsym.simulate import PiecewiseConstant, periodic_orbit, simulate
from wormsym.simulate.result import summary

__all__ = [
    "Problem",
    "Gait",
    "OptimizeResult",
    "Scale",
    "backward_sliding",
    "check_scales",
    "optimize",
    "search",
    "conclude",
    "Searched",
    "measure",
    "paper_class",
    "stroke_counts",
    "lobe_counts",
    "tile",
]


def _value(g: Gait, prob: Problem) -> float:
    """The objective of ``prob`` at ``g``: its cost per distance (energy) or ``V``."""
    return g.cost(prob.cost) if prob.problem == "energy" else g.V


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


def orbit_excursion(prob: Problem, force: PiecewiseConstant) -> float | None:
    """``E`` of the periodic orbit of ``force`` (period ``prob.T``), or None without one.

    The orbit by the exact-event simulator; None where none is found or ``d`` does not
    return (drift above ``1e-9`` of ``E``).
    """
    try:
        orb = periodic_orbit((prob.f_fw, prob.f_bw), force, tol=1e-12)
    except (RuntimeError, ParameterError):
        return None
    E = summary(orb.result, prob.T)["E"]
    return E if abs(orb.d_drift) <= 1e-9 * max(1.0, E) else None


def square_wave_excursion(prob: Problem) -> float | None:
    """``E`` of the square wave ``f = +-f_u`` (half a period each), or None without an orbit.

    ``d`` returns by the half-wave symmetry. At the paper's constants it reaches 62.434,
    beyond the relay gaits' 60.45; a search over half-wave-symmetric forces of 2-4 levels
    per half period (``bench/max_excursion.py``, Nelder-Mead, 12 starts) found nothing
    further (chapter 10).
    """
    T, fu = prob.T, prob.f_u
    return orbit_excursion(prob, PiecewiseConstant((0.0, T / 2, T), (fu, -fu), periodic=True))


def relay_on_curve(prob: Problem, L: float, F: float):
    """The relay gait with relay force ``F`` and ``E = L`` (``c`` by a root), or None."""
    T, fb, ff = prob.T, prob.f_bw, prob.f_fw

    def g(c):
        return relay(T, fb, ff, F, c).E - L

    lo = ff * (1 + 1e-12)
    if g(fb) < 0 or g(lo) > 0:
        return None
    c = fb if g(fb) == 0 else brentq(g, lo, fb, xtol=1e-15 * ff, rtol=1e-15, maxiter=200)
    return relay(T, fb, ff, F, c)


def _relay_gait(rg: RelayGait, prob: Problem) -> Gait:
    """The relay gait ``rg`` as a :class:`Gait`, measured at ``prob``."""
    src = f"relay gait (c = {rg.c:.6g}, F = {rg.F:.6g})"
    return measure(Gait(rg.segments, rg.state0, src, kind=GaitKind.RELAY), prob)


def relay_candidates(prob: Problem, L: float, n: int = 24) -> list[Gait]:
    """Relay gaits with ``E = L`` over a grid of relay forces ``F`` in ``(f_fw, f_u]``."""
    grid = (relay_on_curve(prob, L, float(F)) for F in np.linspace(prob.f_fw, prob.f_u, n + 1)[1:])
    return [_relay_gait(rg, prob) for rg in grid if rg is not None]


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
        src = "paper's class (symmetric six-mode gait)"
        gt = measure(Gait(segs, w0, src, kind=GaitKind.PAPER_CLASS), prob)
        sub = prob.replace(excursion="equal", L=L)
        if admissible(gt, sub) and _better(gt, best, prob):
            best = gt
    return best


# -- scales -------------------------------------------------------------------------------
#: f_fw / f_bw below this: a gliding start (both blocks forward all period) loses less
#: velocity per period than double precision resolves
MIN_RHO = 1e-9
#: L / (kappa T^2 / 4) below this: the excursion is below the resolution of the search
MIN_L_FRACTION = 1e-12
#: the magnitudes of a reported gait (durations, forces, velocities, positions) stay in this
#: range; the gait is re-simulated at the caller's scale where they stay in _VERIFY_RANGE
_REPORT_RANGE = (1e-290, 1e290)
_VERIFY_RANGE = (1e-100, 1e100)


#: the period of the search's units: its tolerances and starts were tuned at T = 10,
#: f_bw = 1 (the paper's constants), so every instance is mapped there
SEARCH_T = 10.0


@dataclass(frozen=True)
class Scale:
    """The search's units: time in units of ``T / SEARCH_T``, force in units of ``f_bw``.

    With unit masses the dynamics are invariant under ``t -> a s``, ``f -> b phi``,
    ``x -> b a^2 xi`` (velocities scale by ``b a``): the search runs at ``T = SEARCH_T``,
    ``f_bw = 1``, ``f_fw = rho``, ``f_u = eta``, ``L / (b a^2)`` and the answer is scaled
    back (``V`` by ``b a``, ``P_u`` by ``b / a``). At the paper's constants it is the
    identity.

    Attributes
    ----------
    a : float
        The time unit, ``T / SEARCH_T``.
    b : float
        The force unit, ``f_bw``.
    """

    a: float
    b: float

    @classmethod
    def of(cls, prob: Problem) -> Scale:
        """The units of ``prob``."""
        return cls(prob.T / SEARCH_T, prob.f_bw)

    def problem(self, prob: Problem) -> Problem:
        """``prob`` in the search's units."""
        return prob.replace(
            T=prob.T / self.a,
            f_bw=prob.f_bw / self.b,
            f_fw=prob.f_fw / self.b,
            f_u=prob.f_u / self.b,
            L=prob.L / (self.b * self.a * self.a),
        )

    def gait_back(self, g: Gait) -> Gait:
        """A gait in the search's units at the caller's scale (not yet measured)."""
        w = self.b * self.a
        return Gait(
            [[d * self.a, v * self.b] for d, v in g.segments],
            (g.state0[0] * w, g.state0[1] * w),
            g.source,
            strokes=g.strokes,
        )

    def value(self, prob: Problem, x: float) -> float:
        """A ``P_u`` or ``V`` in the search's units at the caller's scale."""
        return x * self.b / self.a if prob.problem == "energy" else x * self.b * self.a


def check_scales(prob: Problem) -> None:
    """Refuse the instances where the search is numerically meaningless.

    Raises
    ------
    ParameterError
        ``f_fw / f_bw < MIN_RHO``; ``L`` below ``MIN_L_FRACTION`` of the largest excursion;
        ``f_u / f_bw > 1e9``; a reported magnitude outside ``_REPORT_RANGE``.
    """
    rho = prob.f_fw / prob.f_bw
    if not rho >= MIN_RHO:
        raise ParameterError(
            f"f_fw/f_bw >= {MIN_RHO:g} is violated (f_fw/f_bw = {rho:.3g}): a gliding start "
            "loses less velocity per period than double precision resolves"
        )
    eta = prob.f_u / prob.f_bw
    if not eta <= 1e9:
        raise ParameterError(f"f_u/f_bw <= 1e9 is violated (f_u/f_bw = {eta:.3g})")
    frac = prob.L / bounds.max_excursion(prob.T, prob.f_bw, prob.f_fw, prob.f_u)
    if not frac >= MIN_L_FRACTION:
        raise ParameterError(
            f"L >= {MIN_L_FRACTION:g} kappa T^2/4 is violated (L/(kappa T^2/4) = {frac:.3g}): "
            "the excursion is below the resolution of the search"
        )
    lo, hi = _REPORT_RANGE
    for name, x in (
        ("T", prob.T),
        ("f_bw", prob.f_bw),
        ("f_u", prob.f_u),
        ("f_bw T (velocities)", prob.f_bw * prob.T),
        ("f_bw T^2 (positions)", prob.f_bw * prob.T * prob.T),
        ("f_fw/T (P_u)", prob.f_fw / prob.T),
    ):
        if not lo <= x <= hi:
            raise ParameterError(
                f"{name} = {x:.3g} is outside [{lo:g}, {hi:g}]: the gait's numbers would not "
                "fit in a double; solve the nondimensional problem (T = 1, f_bw = 1, "
                "f_fw = f_fw/f_bw, f_u = f_u/f_bw, L = L/(f_bw T^2)) and scale back"
            )


# -- one stroke per period: the candidates of the earlier rounds ---------------------------
def _single(
    prob: Problem, fast: bool, progress: bool, paper: bool, tag: str = ""
) -> tuple[Gait | None, Gait | None, str | None, list[str]]:
    """The best gait of period ``prob.T`` found (one stroke), the paper's class, notes.

    Candidates: relay gaits, the paper's class, the multi-start search over forces with
    ``f(t + T/2) = -f(t)``, and local improvement without symmetry (unless ``fast``).
    Bounded by counts alone (starts, SLSQP iterations, rounds): the same on any machine.
    """
    t0 = time.perf_counter()
    f_u, L, excursion, problem = prob.f_u, prob.L, prob.excursion, prob.problem
    Lr = relay_max_excursion(prob)
    cands: list[Gait] = []
    method = []
    targets = [L] if excursion == "equal" else sorted({min(L, Lr)})
    for Lt in targets:
        if Lt <= Lr * (1 + 1e-12):
            if problem == "energy" and prob.cost == "net":
                rg = relay_on_curve(prob, Lt, f_u)
                if rg is not None:
                    cands.append(_relay_gait(rg, prob))
            else:
                cands += relay_candidates(prob, Lt, 8 if fast else 24)
    _progress(progress, f"{tag}{len(cands)} relay gait(s) ({time.perf_counter() - t0:.2f} s)")
    method.append("relay gaits (no backward sliding, closed form)")
    if problem == "energy" and prob.cost != "net":
        gentle = costs.gentle_gait(prob)
        if gentle is not None:
            cands.append(gentle)
        method.append(
            "the gentle gait where L <= (f_fw T^2/8)(1 - f_fw/f_bw) (drive, coast: no negative "
            "power, no backward sliding)"
        )
    pc, reason = None, None
    if paper:
        try:
            pc = paper_class(prob, n_sample=1500 if fast else 6000, n_sim=4 if fast else 16)
        except Exception as exc:  # noqa: BLE001 (the class's evaluators may refuse a point)
            pc, reason = None, f"the paper's class could not be evaluated: {exc}"
        if pc is None and reason is None:
            reason = (
                "no sampled point of the paper's class reaches E(T) = L "
                "(L outside its attainable band)"
            )
        if pc is not None:
            cands.append(pc)
        _progress(progress, f"{tag}paper's class sampled ({time.perf_counter() - t0:.2f} s)")
        method.append("the paper's class (sampled, simulated)")
    best = None
    for g in cands:
        if admissible(g, prob) and _better(g, best, prob):
            best = g
    done = (
        problem == "energy" and best is not None and _value(best, prob) <= prob.floor * (1 + 1e-12)
    )
    if not done:
        rel = [relay_on_curve(prob, Lt, F) for Lt in targets for F in (f_u, 0.5 * f_u)]
        starts = default_starts(prob, 0 if fast else 8, relay_gaits=[r for r in rel if r])
        if fast:
            starts = starts[:4]
        found = symmetric_search(prob, starts, progress=progress, maxiter=30 if fast else 80)
        for g in found:
            if _better(g, best, prob):
                best = g
        method.append("multi-start search over forces with f(t + T/2) = -f(t) (exact events)")
        for _ in range(0 if fast else 2):  # refine: split every half-period segment in two
            if best is None or best.kind is not GaitKind.SYMMETRIC:
                break
            half = best.segments[: len(best.segments) // 2]
            durs = [x for d, _ in half for x in (d / 2, d / 2)]
            vals = [x for _, v in half for x in (v, v)]
            ref = symmetric_search(
                prob, [(durs, vals, list(best.state0))], progress=progress, maxiter=150
            )
            if not ref or not _better(ref[0], best, prob):
                break
            best = ref[0]
            best.source = f"symmetric search, refined to {len(durs)} half-period segments"
        if not fast and best is not None:
            cur = best
            for _ in range(3):  # general (asymmetric) rounds while they improve
                imp = improve(cur, prob, progress=progress)
                if imp is None or not admissible(imp, prob) or not _better(imp, cur, prob):
                    break
                cur = imp
            if _better(cur, best, prob):
                best = cur
            method.append("local improvement without symmetry (general piecewise-constant force)")
    return best, pc, reason, method


def _improve_cost(best: Gait, prob: Problem, fast: bool, progress: bool) -> Gait:
    """``best`` or a gait of lower ``prob.cost`` from :func:`wormsym.optimize.costs.improve_cost`.

    Started from ``best`` and (unless ``fast``) the relay gait of ``E = L`` cheapest in
    the cost (a grid of relay forces).
    """
    t0 = time.perf_counter()
    starts = [best]
    if not fast and prob.L <= relay_max_excursion(prob) * (1 + 1e-12):
        ok = [g for g in relay_candidates(prob, prob.L, 12) if admissible(g, prob)]
        if ok:
            starts.append(min(ok, key=lambda g: _value(g, prob)))
    for g0 in starts:
        imp = costs.improve_cost(g0, prob, maxiter=20 if fast else 60)
        if imp is not None and _better(imp, best, prob):
            best = imp
    _progress(
        progress,
        f"{prob.cost} cost search: best {_value(best, prob):.10g} "
        f"({time.perf_counter() - t0:.1f} s)",
    )
    return best


def tile(g: Gait, m: int) -> Gait:
    """The gait of period ``m T'`` that repeats ``g`` (period ``T'``) ``m`` times."""
    return Gait(
        [list(s) for s in g.segments] * m,
        g.state0,
        g.source if m == 1 else f"{m} strokes per period, each: {g.source}",
        strokes=m * g.strokes,
        kind=g.kind,
    )


def stroke_counts(prob: Problem, limit: int = 12) -> list[int]:
    """The stroke counts ``m`` searched: ``1 .. m_max``.

    ``E = L``: every ``m`` with ``kappa (T/m)^2 / 4 >= L`` (a gait of period ``T/m`` can
    reach ``L`` only then, :func:`wormsym.optimize.bounds.max_excursion`). ``E <= L``:
    those and two more (strokes with a smaller excursion), at most ``limit``.
    """
    E1 = bounds.max_excursion(prob.T, prob.f_bw, prob.f_fw, prob.f_u)
    m_eq = max(1, int(math.floor(math.sqrt(E1 / prob.L))))
    while m_eq > 1 and E1 / (m_eq * m_eq) < prob.L:  # floor of a rounded root
        m_eq -= 1
    m_max = m_eq if prob.excursion == "equal" else m_eq + 2
    return list(range(1, min(m_max, limit) + 1))


def _search(
    prob: Problem,
    fast: bool,
    progress: bool,
    paper: bool,
    beyond_equal: bool = False,
) -> tuple[Gait | None, Gait | None, str | None, list[str]]:
    """The best gait over every stroke count (``prob`` in search units), class, notes.

    ``beyond_equal`` (``E <= L`` after ``E = L`` was searched): only ``m = 1`` and the
    counts from the last one that ``E = L`` admits, whose strokes may need ``E < L``.
    """
    t0 = time.perf_counter()
    ms = stroke_counts(prob)
    if beyond_equal:
        m_eq = len(stroke_counts(prob.replace(excursion="equal")))
        ms = [m for m in ms if m == 1 or m >= m_eq]
    if prob.problem == "energy" and (prob.cost == "net" or fast):
        ms = ms[:1] if prob.L <= relay_max_excursion(prob) * (1 + 1e-12) else ms
    best, pc, reason, method = None, None, None, []
    for m in ms:
        tag = f"{m} stroke(s): " if len(ms) > 1 else ""
        try:
            # a stroke of period T/m may be refused (its L above the proved limit of T/m,
            # which is below kappa (T/m)^2/4): that count is skipped, not the problem
            sub = prob.replace(T=prob.T / m) if m > 1 else prob
            g, pc_m, reason_m, meth = _single(sub, fast, progress, paper and m == 1, tag)
        except ParameterError:
            continue
        if m == 1:
            pc, reason, method = pc_m, reason_m, meth
        if g is None:
            continue
        g = measure(tile(g, m), prob)
        if admissible(g, prob) and _better(g, best, prob):
            best = g
        _progress(progress, f"{tag}best {_value(g, prob):.10g} ({time.perf_counter() - t0:.1f} s)")
        if prob.problem == "energy" and prob.cost != "net" and best is not None:
            if _value(best, prob) <= prob.floor * (1 + 1e-12):
                break  # the proved floor is met: no stroke count can do better
    if len(ms) > 1:
        method.append(
            f"gaits of period T/m tiled m times, m = 1..{ms[-1]} (kappa (T/m)^2/4 >= L for E = L)"
        )
    if prob.problem == "speed":
        best = _lobe_candidates(prob, fast, progress, best, t0)
        method.append(
            "relay-type lobe gaits with unequal lobes (closed forms, wormsym.optimize.lobes)"
        )
    if not fast and best is not None and best.strokes > 1:
        imp = improve(best, prob, progress=progress)
        if imp is not None and admissible(imp, prob) and _better(imp, best, prob):
            imp.strokes = best.strokes
            imp.source = f"local improvement (strokes free to differ) of: {best.source}"
            best = imp
        method.append("local improvement of the tiled gait without symmetry")
    meets = best is not None and _value(best, prob) <= prob.floor * (1 + 1e-12)
    if prob.problem == "energy" and prob.cost != "net" and best is not None and not meets:
        best = _improve_cost(best, prob, fast, progress)
        method.append(f"local search of the {prob.cost} cost (SLSQP, each segment split)")
    return best, pc, reason, method


def lobe_counts(prob: Problem) -> list[int]:
    """Lobe pairs per period searched by ``_lobe_candidates``.

    Around the largest count ``m_eq`` of equal strokes that reach ``L``: ``m_eq - 1 .. m_eq + 1``
    (``+ 2`` for ``E <= L``); unequal lobes can reach ``L`` with one pair more than equal ones.
    """
    E1 = bounds.max_excursion(prob.T, prob.f_bw, prob.f_fw, prob.f_u)
    m_eq = max(1, int(math.floor(math.sqrt(E1 / prob.L))))
    top = m_eq + (2 if prob.excursion == "at-most" else 1)
    return list(range(max(1, m_eq - 1), min(top, 12) + 1))


def _lobe_candidates(
    prob: Problem, fast: bool, progress: bool, best: Gait | None, t0: float
) -> Gait | None:
    """The best of ``best`` and the lobe gaits (:mod:`wormsym.optimize.lobes`), measured."""
    counts = lobe_counts(prob)
    if fast:  # the counts that won on the paper's grid: m_eq and m_eq + 1
        counts = counts[-3:-1] if prob.excursion == "at-most" else counts[-2:]
    for m in counts:
        # cut lobes and patterns up to three pairs (a 6-lobe SLSQP run costs about 0.5 s, a
        # 12-lobe one seconds: at L = 2.5 they took the full search from 96 s to 487 s):
        # the full search every pattern of one and two pairs and eight of the thirteen of
        # three, with the cut; --fast the two patterns with fewest full lobes (each with and
        # without the cut) up to two pairs
        opts = (
            lobes.SearchOptions(n_starts=2, maxiter=120, eq_lobes=(0,),
                                patterns=2 if m <= 2 else 0)
            if fast
            else lobes.SearchOptions(n_starts=6, maxiter=200, eq_lobes=(0, 1), cut=m <= 3,
                                     patterns=8 if m <= 3 else 0)
        )  # fmt: skip
        found = lobes.search(
            prob.T, prob.L, prob.f_bw, prob.f_fw, prob.f_u, m, prob.excursion == "equal", opts
        )  # fmt: skip
        for lg in found[:3]:
            segs, st = lobes.to_segments(lg, prob.f_u, prob.f_bw, prob.T)
            durs = sorted(round(lb.duration / prob.T, 4) for lb in lg.lobes)
            g = Gait(
                segs, st,
                f"lobe gait: {2 * m} relay-type lobes (lengths/T {durs}), f = +-f_u and f_bw",
                strokes=m, kind=GaitKind.LOBE,
            )  # fmt: skip
            try:
                g = measure(g, prob)
            except ParameterError:
                continue
            # a lobe gait replaces the best only by more than round-off (a relay gait with
            # vanishing extra lobes is no better, and its arcs' coincidences defeat the
            # first-order check)
            if admissible(g, prob) and (best is None or g.V > best.V * (1 + 1e-9)):
                best = g
        _progress(
            progress,
            f"{m} lobe pair(s): best {_value(best, prob) if best else float('nan'):.10g} "
            f"({time.perf_counter() - t0:.1f} s)",
        )
    return best


# -- the driver ----------------------------------------------------------------------------
@dataclass
class OptimizeResult:
    """An answer: the best measured gait and its verdict against the proved bound.

    A :class:`~wormsym.optimize.verdict.GaitAnswer`; ``value``, ``bound``, ``gap`` and
    ``status`` read the verdict.

    Attributes
    ----------
    problem : Problem
        As asked (the caller's units).
    gait : Gait
        Its ``segments``/``state0`` simulate exactly to ``verdict.value``.
    verdict : Verdict
        ``P_u`` (energy) or ``V`` (speed) of ``gait``, measured, beside the proved lower
        bound on ``P_u`` / upper bound on ``V`` over every admissible force
        (:func:`~wormsym.optimize.verdict.verdict`).
    paper_class : Gait or None
        The best sampled gait of the paper's class at the same parameters.
    paper_class_reason : str or None
        Why ``paper_class`` is None, if it is.
    method : str
        How the gait and the bound were obtained.
    seconds : float
        Wall time.
    necessary : NecessaryConditions or None
        The first-order check of the gait (:mod:`wormsym.optimize.necessary`).
    """

    problem: Problem
    gait: Gait
    verdict: Verdict
    paper_class: Gait | None
    paper_class_reason: str | None
    method: str
    seconds: float
    necessary: NecessaryConditions | None = None

    @property
    def objective(self) -> str:
        """``"energy"`` or ``"speed"``."""
        return self.problem.problem

    @property
    def value(self) -> float:
        """``P_u`` (energy) or ``V`` (speed) of ``gait``, measured (``verdict.value``)."""
        return self.verdict.value

    @property
    def bound(self) -> float:
        """The proved bound (``verdict.bound``)."""
        return self.verdict.bound  # type: ignore[return-value]  # always proved here

    @property
    def gap(self) -> float:
        """The relative gap to the bound, ``>= 0`` (``verdict.gap``)."""
        return self.verdict.gap  # type: ignore[return-value]

    @property
    def status(self) -> str:
        """``"optimal"`` or ``"best_found"`` (``verdict.status``)."""
        return self.verdict.status

    @property
    def words(self) -> str:
        """The verdict in words (optimal, or the best found within the gap)."""
        return self.verdict.words

    def shown(self, periods: int) -> list[Shown]:
        """The returned gait, then the paper's class gait if any, simulated exactly."""
        p = self.problem
        what = {"net": "P_u", "positive": "P_positive", "absolute": "P_absolute"}[p.cost]
        what = what if p.problem == "energy" else "V"
        point = f"T = {p.T:g}, L = {p.L:g}, f_fw = {p.f_fw:g}, f_bw = {p.f_bw:g}, f_u = {p.f_u:g}"
        rows = [
            (
                f"returned gait ({self.status}): {what} = {self.value:.6g}",
                f"optimize --problem {p.problem}: {point}",
                self.gait,
            )
        ]
        if self.paper_class is not None:
            pcv = _value(self.paper_class, p)
            rows.append(
                (
                    f"paper's class gait: {what} = {pcv:.6g}",
                    "the paper's class (symmetric six-mode gait)",
                    self.paper_class,
                )
            )
        return [
            Shown(
                head,
                title,
                simulate((p.f_fw, p.f_bw), g.force(), (0.0, 0.0, *g.state0), periods=periods),
                float(p.T),
            )
            for head, title, g in rows
        ]

    def as_json(self) -> dict:
        """The keys of ``wormsym optimize --json``."""
        g = self.gait
        pc = self.paper_class
        return {
            "problem": self.problem.problem,
            "excursion": self.problem.excursion,
            "cost": self.problem.cost,
            "status": self.verdict.status,
            "value": self.verdict.value,
            "bound": self.verdict.bound,
            "gap": self.verdict.gap,
            "strokes": g.strokes,
            "segments": [[float(a), float(b)] for a, b in g.segments],
            "x1_dot0": g.state0[0],
            "x2_dot0": g.state0[1],
            "E": g.E,
            "X": g.X,
            "V": g.V,
            "P_u": g.P_u,
            "P_positive": g.P_positive,
            "P_absolute": g.P_absolute,
            "actuator_work": g.work,
            "actuator_work_positive": g.work_positive,
            "actuator_work_absolute": g.work_absolute,
            "paper_class_value": None if pc is None else _value(pc, self.problem),
            "paper_class_reason": self.paper_class_reason,
            "source": g.source,
            "method": self.method,
            "necessary_conditions": None if self.necessary is None else self.necessary.as_json(),
            "seconds": self.seconds,
        }


def _progress(on: bool, msg: str) -> None:
    if on:
        print(f"wormsym optimize: {msg}", file=sys.stderr, flush=True)


def backward_sliding(g: Gait) -> bool:
    """Some block slides backward for a positive time (``g`` measured)."""
    return any("-" in m["regime"] and m["end"] > m["start"] for m in g.modes)


def _back(sc: Scale, gs: Gait, prob: Problem, at_scale: bool) -> Gait:
    """``gs`` (measured in the search's units) at the caller's scale, measured there.

    Where the caller's magnitudes leave ``_VERIFY_RANGE`` the measured values are scaled
    instead (the motion scales exactly).
    """
    g = sc.gait_back(gs)
    if at_scale:
        return measure(g, prob)
    w = sc.b * sc.a
    g.E, g.X = gs.E * w * sc.a, gs.X * w * sc.a
    g.V, g.P_u = gs.V * w, gs.P_u * sc.b / sc.a
    g.period_error, g.d_drift = gs.period_error * w, gs.d_drift * w * sc.a
    g.max_force, g.modes = gs.max_force * sc.b, gs.modes
    g.P_positive, g.P_absolute = gs.P_positive * sc.b / sc.a, gs.P_absolute * sc.b / sc.a
    wk = sc.b * w * sc.a  # force x distance
    g.work, g.work_positive, g.work_absolute = (
        gs.work * wk, gs.work_positive * wk, gs.work_absolute * wk,
    )  # fmt: skip
    return g


@dataclass(frozen=True)
class Searched:
    """What :func:`search` found, in the search's units (:class:`Scale`).

    :func:`conclude` turns it into the answer: it measures the gait again, at the caller's
    scale too, computes the proved bound and the first-order check. So a ``Searched``
    kept from an earlier run (``wormsym.verbs.stored``) gives the answer a live run gives.

    Attributes
    ----------
    best : Gait or None
        The best admissible gait found (measured in the search's units), None if none.
    paper_class : Gait or None
        The best sampled gait of the paper's class (search units), if asked and found.
    paper_class_reason : str or None
        Why ``paper_class`` is None, if it is.
    method : tuple of str
        How the gait was found (the start of ``OptimizeResult.method``).
    """

    best: Gait | None
    paper_class: Gait | None
    paper_class_reason: str | None
    method: tuple[str, ...]


def _checked(problem: Problem) -> Problem:
    if not isinstance(problem, Problem):
        raise TypeError(
            "optimize takes a wormsym.optimize.problem.Problem (the objective, the excursion "
            f"and the Constants), got {type(problem).__name__}"
        )
    check_scales(problem)
    return problem


def search(
    problem: Problem,
    *,
    fast: bool = False,
    progress: bool = False,
    paper: bool = True,
) -> Searched:
    """The search of :func:`optimize` alone (its arguments): the gaits, not yet the answer.

    Raises
    ------
    TypeError, ParameterError
        As :func:`optimize` (``check_scales``; ``L`` beyond every gait's reach).
    """
    prob = _checked(problem)
    excursion, objective = prob.excursion, prob.problem
    sc = Scale.of(prob)
    sp = sc.problem(prob)
    if (
        excursion == "at-most"
        and objective == "speed"
        and sp.L <= bounds.excursion_limit(sp.T, sp.f_bw, sp.f_fw, sp.f_u)
    ):
        # E = L is admissible too: the answer is never worse than that of E = L (the same
        # computation as for ``excursion="equal"``)
        eq = sp.replace(excursion="equal")
        b_eq, pc, reason, method = _search(eq, fast, progress, paper)
        best, _, _, m_am = _search(sp, fast, progress, False, beyond_equal=True)
        if b_eq is not None:  # measured at the same units; E = L satisfies E <= L
            if best is None or (admissible(b_eq, sp) and _better(b_eq, best, sp)):
                best = b_eq
        method = method + [x for x in m_am if x not in method] + ["the answer of E = L"]
    else:
        best, pc, reason, method = _search(sp, fast, progress, paper)
    return Searched(best, pc, reason, tuple(method))


def optimize(
    problem: Problem,
    *,
    fast: bool = False,
    progress: bool = False,
    paper: bool = True,
) -> OptimizeResult:
    """Search the energy or speed problem over ``T``-periodic forces ``|f| <= f_u``.

    The search runs in fixed units (:class:`Scale`) over gaits with ``m`` strokes
    per period for every admissible ``m`` (:func:`stroke_counts`), each stroke from the
    candidates of ``_single``; the answer is re-simulated exactly over three periods
    at the caller's scale and compared with the proved bound (its
    :class:`~wormsym.optimize.verdict.Verdict`: ``status`` is ``"optimal"`` only where the
    gap is closed). The search is bounded by counts (starts, SLSQP iterations, rounds),
    never by the clock: the same problem gives the same gait on any machine.

    Parameters
    ----------
    problem : Problem
        The objective (minimise ``P_u`` or maximise ``V``), the excursion condition
        (``E(T) = L`` or ``E(T) <= L``) and the constants ``T, f_bw, f_fw, f_u, L``
        (:class:`~wormsym.model.params.Constants`), e.g.
        ``Problem("speed", "equal", Constants(T=10, f_bw=1, f_fw=0.1, f_u=5, L=35))``.
    fast : bool
        Skip the local improvement (the bound does not depend on it).
    progress : bool
        Print progress to stderr.
    paper : bool
        Also compute the paper's class optimum (``paper_class``).

    Returns
    -------
    OptimizeResult

    Raises
    ------
    TypeError
        ``problem`` is not a :class:`~wormsym.optimize.problem.Problem`.
    ParameterError
        Scales where the search is meaningless (``check_scales``),
        ``L`` beyond every gait's reach, or no admissible gait found.
    RuntimeError
        A gait beyond its own proved bound, or one that is not periodic when re-simulated
        (a bug: never returned as a result).
    """
    t0 = time.perf_counter()
    found = search(problem, fast=fast, progress=progress, paper=paper)
    return conclude(problem, found, started=t0)


def conclude(problem: Problem, found: Searched, *, started: float | None = None) -> OptimizeResult:
    """The answer of :func:`optimize` from its search's outcome ``found``.

    The gait is re-simulated exactly over three periods and measured at the caller's
    scale, its value compared with the proved bound (``status``), and its first-order
    conditions checked; nothing of the answer is taken from ``found`` but the gaits'
    forces and start velocities and the notes on how they were found.

    Parameters
    ----------
    problem : Problem
        As given to :func:`search`.
    found : Searched
        Its outcome.
    started : float, optional
        ``time.perf_counter()`` when the search started (``seconds`` counts from it).

    Raises
    ------
    ParameterError
        No admissible gait was found.
    RuntimeError
        A gait beyond its own proved bound, or one that is not periodic when re-simulated.
    """
    t0 = time.perf_counter() if started is None else started
    lo, hi = _VERIFY_RANGE
    prob = _checked(problem)
    T, f_bw, f_fw, f_u, L = prob.constants.astuple()
    objective = prob.problem
    sc = Scale.of(prob)
    sp = sc.problem(prob)
    best, pc, reason = found.best, found.paper_class, found.paper_class_reason
    method = list(found.method)
    if best is None:
        Lr = relay_max_excursion(prob)
        Es = square_wave_excursion(prob)
        sq = f"the square wave f = +-f_u reaches E = {Es:.12g}, " if Es else ""
        raise NoGaitFoundError(
            f"no admissible gait found for L = {L:.12g} ({sq}the relay gaits reach E <= "
            f"{Lr:.12g}; "
            f"no gait reaches more than {bounds.excursion_limit(T, f_bw, f_fw, f_u):.12g}, "
            "proved)"
        )
    err = verify(best, sp, periods=3)
    tol = 1e-9 * max(1.0, bounds.velocity_bound(sp.T, sp.L, sp.f_bw, sp.f_fw, sp.f_u))
    if not err <= tol:
        raise RuntimeError(
            f"the gait found is not periodic over 3 periods (state error {err:.3g} > {tol:.3g} "
            f"in the search's units T = {SEARCH_T:g}, f_bw = 1)"
        )
    value = sc.value(prob, _value(best, sp))
    at_scale = all(lo <= x <= hi for x in (prob.T, prob.f_bw, prob.f_bw * prob.T**2))
    if pc is not None:
        pc = _back(sc, pc, prob, at_scale)
    g = _back(sc, best, prob, at_scale)
    # P_u's W is a small difference of large work terms: measured to about
    # eps (f_u / f_fw) (1 + E/X) relative; V to round-off
    rtol = 1e-8
    if objective == "energy":
        rtol += 64 * 2.220446049250313e-16 * (f_u / f_fw) * (1 + best.E / best.X)
    if at_scale:
        if not math.isclose(_value(g, prob), value, rel_tol=rtol):
            raise RuntimeError(
                f"the gait's value {_value(g, prob):.12g} at the caller's scale differs from "
                f"{value:.12g} in the search's units"
            )
        method.append("re-simulated exactly over 3 periods (search units) and at scale")
    else:
        method.append(
            f"measured in the search's units (T = {SEARCH_T:g}, f_bw = 1; the motion scales "
            "exactly), re-simulated over 3 periods"
        )
    bound = sc.value(prob, sp.bound())  # the bounds scale exactly (and never underflow)
    v = verdict(objective, value, bound, rtol if objective == "energy" else 1e-9)
    if objective == "energy" and prob.cost == "net" and not backward_sliding(best):
        # eqn_P_U: P_u = f_fw/T exactly when no block slides backward
        v = verdict(objective, bound, bound)
        method.append("P_u = f_fw/T exactly: no block slides backward (eqn_P_U, equality)")
    if objective == "speed":
        method.append(
            "bound: the least of the closed-form bounds (layer-cake V_B, whole-swing V_S, "
            "slow centre of mass V_U, period V_T, anisotropy V_A, turns V_R, impulse windows "
            "V_W and the windows bound with the excursion) and the per-lobe bound "
            "(wormsym.optimize.lobe_bound)"
        )
    else:  # Problem.bound: with E = L the bound from the turns, for every cost
        what = ("the energy bound from the turns at the speed bound, never below the floor "
                "f_fw/T" if prob.excursion == "equal" else "energy floor f_fw/T")  # fmt: skip
        why = (
            ""
            if prob.cost == "net"
            else f"; the {prob.cost} work is at least the net work, chapter 10"
        )
        method.append(f"bound: {what} (eqn_P_U{why})")
    # the first-order check in the search's units (d value / d L scaled back); it is
    # written for the net cost (P_u's derivatives), so other costs are not checked
    nc = None
    if prob.cost == "net":
        nc = necessary.check(best, sp).scaled(sc.value(prob, 1.0) / (sc.b * sc.a * sc.a))
    return OptimizeResult(
        prob, g, v, pc, reason, "; ".join(method), time.perf_counter() - t0, nc,
    )  # fmt: skip
