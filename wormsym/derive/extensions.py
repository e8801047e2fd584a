"""Extensions: the paper's six-mode gait for two *unequal* blocks, in closed form.

The paper has ``m_1 = m_2 = 1`` and one friction pair. Here block ``i`` has mass
``m_i`` and its own pair ``(f_fw,i, f_bw,i)``; everything is derived by the generic
route :mod:`wormsym.derive.schedule` (not by the paper-specific modules). These are results
the paper does not have: they are registered as *extensions*, not errata.

The gait (stated, and reducing to the paper's at equal unit blocks)
-------------------------------------------------------------------
The six cases in the paper's order, ``f > 0`` on ``[0, T/2)`` (cases 1-3) and
``f < 0`` on ``[T/2, T)`` (cases 4-6), with constant pieces as in the paper's
constant design: ``F1`` on case 1, ``F2a, F2b`` on case 2 split at ``T_min``, ``F3``
on case 3, and ``F4, F5a, F5b, F6`` on cases 4-6 split at ``T_max``.
With unequal blocks the second half is no longer the mirror of the first, so it has
its own case-4 duration ``T4`` and its own ``T_max`` (the paper: ``T4 = T1``,
``T_max = T_min``). The design conditions are the paper's, block by block:

* ``x2'(t2) = 0``, ``x1'(t3) = 0`` (the mode changes at the piece ends),
  ``x1'(t5) = 0``, ``x2'(t6) = 0``;
* ``d'(t2 + T_min) = 0`` and ``d'(t5 + T_max) = 0`` (the excursion's extremes);
* the centre-of-mass velocity ``u = (m1 x1' + m2 x2')/(m1 + m2)`` returns at the
  force reversal, ``u(T/2) = u1``, and the half relative velocity reverses,
  ``v(T/2) = -v1`` (``v = (x2' - x1')/2``; the paper's ``eqn_I_bound_final``);
* periodicity of both velocities at ``T``.

The initial velocities are ``x1' = u1 - 2 m2 v1/M``, ``x2' = u1 + 2 m1 v1/M``
(``M = m1 + m2``), so that ``u(0) = u1`` and ``v(0) = v1``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from wormsym.derive import schedule as S  # noqa: N812
from wormsym.derive.calculus import cancel
from wormsym.model.params import ParameterError
from wormsym.model.symbols import T1, T, Tmax, Tmin, u1, v1

#: the masses and friction pairs of the two blocks
m1, m2 = sp.symbols("m1 m2", positive=True)
f_fw1, f_bw1, f_fw2, f_bw2 = sp.symbols("f_fw1 f_bw1 f_fw2 f_bw2", positive=True)
T4 = sp.Symbol("T4", positive=True)
#: the constant levels of the design (magnitudes; f = -F on cases 4-6)
LEVELS = sp.symbols("F1 F2a F2b F3 F4 F5a F5b F6", real=True)
#: the durations solved from the design conditions
D2b, D3, D5b, D6 = sp.symbols("D2b D3 D5b D6", positive=True)

#: the parameters of the extension, in order
PARAMETERS = (m1, m2, f_fw1, f_bw1, f_fw2, f_bw2, T, T1, T4, Tmin, Tmax, u1, v1)


def _assumption(pins=()) -> S.Assumption:
    Fw, Bw = S.FORWARD, S.BACKWARD
    # block 1: forward in cases 1, 2, backward in 3, 4, forward in 5, 6
    b1 = ((Fw,),) * 3 + ((Bw,),) * 2 + ((Fw,),) * 3
    # block 2: backward in case 1, forward in 2-5, backward in 6
    b2 = ((Bw,),) + ((Fw,),) * 6 + ((Bw,),)
    return S.Assumption((b1, b2), ((S.Site(2), S.Site(6)),), pins)


@dataclass(frozen=True)
class UnequalGait:
    """The six-mode gait of two unequal blocks, derived (see the module docstring).

    Attributes
    ----------
    T2, T3, T5, T6 : sympy.Expr
        Durations of cases 2, 3, 5, 6 (``eqn_T2``, ``eqn_T3`` generalised).
    levels : dict
        ``F1 ... F6`` solved from the design conditions.
    c1, c2, c3 : sympy.Expr
        ``H(t1+T1) + f_bw2 T1``, ``G(t2+T2) - (f_bw2 - f_fw1) T1`` and
        ``I(t3+T3) + f_bw... `` as in the paper: the integrals of ``F`` over cases
        1, 2, 3 minus the paper's ``T1`` terms (with unit blocks: ``eqn_*_bound_final``).
    X, V : sympy.Expr
        Distance of the centre of mass per period and average velocity.
    W : sympy.Expr
        The actuator's mechanical work per period (twice the paper's normalisation).
    W_paper : sympy.Expr
        ``W / 2``, the paper's ``W_{T,T1}``.
    dissipation : tuple
        Energy dissipated by each block per period (their sum is ``W``).
    E : sympy.Expr
        The excursion ``d(t5 + T_max) - d(t2 + T_min)``.
    P_u : sympy.Expr
        ``W_paper / (T X)`` (``eqn_P_U``).
    derivation : wormsym.derive.schedule.Derivation
        The full generic derivation with the solution inserted (conditions included).
    """

    T2: sp.Expr
    T3: sp.Expr
    T5: sp.Expr
    T6: sp.Expr
    levels: dict
    c1: sp.Expr
    c2: sp.Expr
    c3: sp.Expr
    X: sp.Expr
    V: sp.Expr
    W: sp.Expr
    W_paper: sp.Expr
    dissipation: tuple
    E: sp.Expr
    P_u: sp.Expr
    derivation: S.Derivation


def initial_velocities(mass1=m1, mass2=m2, u=u1, v=v1) -> tuple[sp.Expr, sp.Expr]:
    """``(x1', x2')`` with centre-of-mass velocity ``u`` and ``(x2' - x1')/2 = v``."""
    M = mass1 + mass2
    return u - 2 * mass2 * v / M, u + 2 * mass1 * v / M


@cache
def derive() -> UnequalGait:
    """Derive the unequal-block gait through :func:`wormsym.derive.schedule.derive`."""
    F1, F2a, F2b, F3, F4, F5a, F5b, F6 = LEVELS
    blocks = (S.SymbolicBlock(m1, f_fw1, f_bw1), S.SymbolicBlock(m2, f_fw2, f_bw2))
    durs = (T1, Tmin, D2b, D3, T4, Tmax, D5b, D6)
    lev = (F1, F2a, F2b, F3, -F4, -F5a, -F5b, -F6)
    w0 = initial_velocities()
    wh = initial_velocities(u=u1, v=-v1)  # the design's velocities at T/2
    pins = ((0, 4, wh[0]), (1, 4, wh[1]))
    d = S.derive(blocks, S.Schedule(durs, (lev,)), _assumption(pins), x0=(0, 0), v0=w0)
    iv1, iv2 = d.intervals
    cons = {name.split(":")[0]: e for name, e in d.constraints}
    per = {name.split(":")[0]: e for name, e in d.periodicity}
    sub = {D6: T / 2 - T4 - Tmax - D5b, D3: T / 2 - T1 - Tmin - D2b}

    def eq(e):
        return sp.sympify(e).subs(sub)

    def dprime(j):  # d' at the start of piece j
        return iv2[j].v0 - iv1[j].v0

    pin1, pin2 = cons["block 0, piece 4"], cons["block 1, piece 4"]
    c2, c3 = cons["block 1, piece 1, forward"], cons["block 0, piece 3, backward"]
    c5, c6 = cons["block 0, piece 5, forward"], cons["block 1, piece 7, backward"]
    w1e, w2e = iv1[-1].v(T), iv2[-1].v(T)  # at T (before periodicity)
    sol = S.solve_chain(
        [
            (eq(c2), F1),  # x2'(t2) = 0
            (eq(dprime(2)), F2a),  # d'(t2 + Tmin) = 0
            # u(T/2) = u1: momentum, with the rests at t2, t3 added back (F-free)
            (eq(m1 * pin1 + m2 * pin2 + m1 * c3 + m2 * c2), D2b),
            (eq(c3), F2b),  # x1'(t3) = 0
            (eq(pin1), F3),  # v(T/2) = -v1
            (eq(c5), F4),  # x1'(t5) = 0
            (eq(dprime(6)), F5a),  # d'(t5 + Tmax) = 0
            # momentum periodic, with the rests at t5, t6 added back
            (eq(m1 * (w1e - w0[0]) + m2 * (w2e - w0[1]) + m1 * c5 + m2 * c6), D5b),
            (eq(c6), F5b),  # x2'(t6) = 0
            (eq(per["block 0"]), F6),  # x1'(T) = x1'(0)
        ]
    )
    full = {**sol, **{k: cancel(v, sol) for k, v in sub.items()}}
    dd = d.subs(full)  # X, W, E as sums of the route's closed forms (not cancelled)
    T2e = sp.factor(Tmin + full[D2b])
    T3e = full[D3]
    T5e = sp.factor(Tmax + full[D5b])
    T6e = full[D6]
    H_end = full[F1] * T1
    G_end = cancel(full[F2a] * Tmin + full[F2b] * full[D2b])
    I_end = cancel(full[F3] * T3e)
    X = dd.X
    W = dd.work_total
    E = dd.excursions[0].E
    return UnequalGait(
        T2=T2e,
        T3=T3e,
        T5=T5e,
        T6=T6e,
        levels={str(k): v for k, v in sol.items() if k in LEVELS},
        c1=sp.factor(H_end + f_bw2 * T1),
        c2=sp.factor(G_end - (f_bw2 - f_fw1) * T1),
        c3=sp.factor(I_end + f_bw2 * T1),
        X=X,
        V=X / T,
        W=W,
        W_paper=W / 2,
        dissipation=dd.dissipation,
        E=E,
        P_u=W / 2 / (T * X),
        derivation=dd,
    )


def design(values: dict) -> tuple[list[tuple], tuple]:
    """The force and initial velocities of the gait at a numeric point.

    Parameters
    ----------
    values : dict
        ``{symbol: number}`` for every symbol of :data:`PARAMETERS`.

    Returns
    -------
    segments : list
        ``[(duration, f), ...]`` over one period (signed force, exact).
    w0 : tuple
        ``(x1', x2')`` at ``t = 0``.
    """
    g = derive()
    sub = {k: sp.nsimplify(v) for k, v in values.items()}
    durs = [sp.sympify(e).subs(sub) for e in g.derivation.schedule.durations]
    levels = [sp.sympify(e).subs(sub) for e in g.derivation.schedule.levels[0]]
    w0 = tuple(sp.sympify(e).subs(sub) for e in initial_velocities())
    return list(zip(durs, levels, strict=True)), w0


@dataclass(frozen=True)
class Extension:
    """One registered extension: a derived formula beyond the paper.

    Attributes
    ----------
    label : str
        ``ext:...``; the paper label it generalises is ``generalises``.
    title : str
    formula : sympy.Expr
    generalises : str
        The paper's label it reduces to (here at ``m1 = m2 = 1``, equal friction), or
        ``""`` for a result with no counterpart in the paper.
    evidence : str
        The tests that check it (exact simulation, reduction to the paper).
    """

    label: str
    title: str
    formula: sp.Expr
    generalises: str
    evidence: str
    status: str = "extension"


_EVIDENCE = (
    "tests/derive/test_extensions.py::test_unequal_gait_against_exact_simulation; "
    "tests/derive/test_extensions.py::test_reduces_to_the_paper"
)


def entries() -> tuple[Extension, ...]:
    """The extension records (status ``extension``, not errata)."""
    g = derive()
    rows = [
        ("ext:T2_unequal", "duration of case 2, unequal blocks", g.T2, "eqn_T2"),
        ("ext:T3_unequal", "duration of case 3, unequal blocks", g.T3, "eqn_T3"),
        ("ext:T5_unequal", "duration of case 5 (second half)", g.T5, "eqn_T2"),
        ("ext:T6_unequal", "duration of case 6 (second half)", g.T6, "eqn_T3"),
        ("ext:c1_unequal", "constant of H(t1+T1)", g.c1, "eqn_H_bound_final"),
        ("ext:c2_unequal", "constant of G(t2+T2)", g.c2, "eqn_G_bound_final"),
        ("ext:c3_unequal", "constant of I(t3+T3)", g.c3, "eqn_I_bound_final"),
        ("ext:X_unequal", "centre-of-mass distance per period", g.X, "eqn_X_P"),
        ("ext:V_unequal", "average velocity", g.V, "eqn_V_final"),
        ("ext:W_unequal", "work per period (paper's normalisation)", g.W_paper, "eqn_work"),
        ("ext:E_unequal", "excursion E(T)", g.E, "eqn_excursion_compute_final"),
        ("ext:P_u_unequal", "power per distance P_u", g.P_u, "eqn_P_U"),
    ]
    return tuple(Extension(lab, ti, fo, gen, _EVIDENCE) for lab, ti, fo, gen in rows)


# -- the mass-ratio sweep (book chapter "Beyond two pieces") -------------------------

#: the sweep's point: m1 = 1, both blocks with the paper's friction, T = 10,
#: T1 = T4 = 1/3, Tmin = Tmax = 2, u1 = 3, v1 = -4 (m2 varies); in PARAMETERS order
SWEEP_POINT = (1, None, "1/10", 1, "1/10", 1, 10, "1/3", "1/3", 2, 2, 3, -4)


@cache
def _evaluators(slack: float):
    """Float evaluators of the gait: closed forms, force, conditions, drift of ``d``."""
    g = derive()
    dv = g.derivation
    closed = sp.lambdify(PARAMETERS, [g.X, g.W, g.E], cse=True)
    force = sp.lambdify(
        PARAMETERS,
        [*dv.schedule.durations, *dv.schedule.levels[0], *initial_velocities()],
        cse=True,
    )
    drift = sp.lambdify(PARAMETERS, dv.displacement[1] - dv.displacement[0], cse=True)
    return closed, force, dv.condition_evaluator(PARAMETERS, slack), drift


_TMAX = PARAMETERS.index(Tmax)


def periodic_tmax(
    values, bracket: tuple[float, float] = (0.25, 6.0), grid: int = 96, slack: float = 1e-9
) -> float:
    """The ``T_max`` at which both blocks advance equally, so that ``d`` is periodic.

    The design conditions repeat both velocities after a period, but with unequal
    blocks they move unequal distances and ``d`` drifts by ``x2(T) - x1(T)`` (the
    closed form of the route, ``displacement[1] - displacement[0]``). Here the second
    half's extremum time ``T_max`` is traded for the condition "no drift": a sign change
    of the drift on a grid of ``bracket`` where the derivation's conditions hold, then
    bisection to the float resolution.

    Parameters
    ----------
    values : sequence of float
        Values of :data:`PARAMETERS` (the entry of ``T_max`` is ignored).
    bracket : (float, float)
        The search interval for ``T_max``.
    grid : int
        Grid points for the sign change.
    slack : float
        Slack of the condition check.

    Raises
    ------
    ParameterError
        If the drift has no sign change on the grid where the conditions hold.
    """
    _, _, failed, drift = _evaluators(slack)
    pt = [float(v) for v in values]

    def f(tm: float) -> float:
        pt[_TMAX] = tm
        return float(drift(*pt))

    def ok(tm: float) -> bool:
        pt[_TMAX] = tm
        return not failed(*pt)

    lo, hi = bracket
    xs = [lo + (hi - lo) * k / (grid - 1) for k in range(grid)]
    for a, b in zip(xs, xs[1:], strict=False):
        fa, fb = f(a), f(b)
        if fa * fb <= 0 and ok(a) and ok(b):
            for _ in range(200):
                mid = 0.5 * (a + b)
                if mid in (a, b):
                    break
                fm = f(mid)
                if fa * fm <= 0:
                    b, fb = mid, fm
                else:
                    a, fa = mid, fm
            return a if abs(fa) <= abs(fb) else b
    raise ParameterError(
        f"no T_max in [{lo}, {hi}] makes d periodic where the gait's conditions hold"
    )


def periodic_tmax_exact(values) -> sp.Rational:
    """The exact ``T_max`` of :func:`periodic_tmax` at a rational point.

    With every other parameter rational, the drift ``x2(T) - x1(T)`` of the route is a
    polynomial of degree one in ``T_max`` (checked here, not assumed), so its root is
    rational and the design's force is rational: an exact simulation then repeats ``d``
    exactly (``period_error == 0``).

    Parameters
    ----------
    values : sequence
        Rational values of :data:`PARAMETERS` (numbers or ``"p/q"`` strings); the entry
        of ``T_max`` is ignored.

    Raises
    ------
    ParameterError
        If the drift is not of degree one in ``T_max`` at this point.
    """
    vals = {k: sp.Rational(str(v)) for k, v in zip(PARAMETERS, values, strict=True) if k != Tmax}
    drift = derive().derivation.displacement
    num, den = sp.fraction(sp.cancel(sp.together((drift[1] - drift[0]).subs(vals))))
    poly = sp.Poly(num, Tmax)
    if poly.degree() != 1 or den.has(Tmax):
        raise ParameterError(
            f"the drift of d is not of degree one in T_max at this point (degree "
            f"{poly.degree()}): no closed-form periodic T_max"
        )
    c1, c0 = poly.all_coeffs()
    return sp.Rational(-c0 / c1)
