"""The equation register: complete, every recorded status backed by a check, and the
evidence of the second audit (each test settles a finding by an independent route:
exact simulation with ``tests/direct.py``, or a derivation from first principles)."""

import functools
import re
from pathlib import Path

import pytest
import sympy as sp
from direct import d_extrema, integral, merged_modes, simulate
from gaits import make_point, simulated_gait
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from wormsym.derive import gait, optimal
from wormsym.model.symbols import (
    DEFINITIONS,
    T1,
    T,
    Tmin,
    alpha,
    beta,
    eta,
    f_bw,
    f_fw,
    f_u,
    rho,
    u1,
    v1,
)
from wormsym.model.symbols import t as t_sym
from wormsym.paper import printed, register

ROOT = Path(__file__).resolve().parents[2]
R = sp.Rational


def _paper_source() -> str:
    paper = register.find_paper()
    if paper is None or not paper.exists():
        pytest.skip("paper source not found (set WORMSYM_PAPER)")
    return paper.read_text()


# --- completeness and consistency ------------------------------------------------------


def test_labels_match_paper_source():
    assert register.paper_labels(_paper_source()) == register.PAPER_LABELS


def test_every_label_has_one_entry():
    labels = [e.label for e in register.entries()]
    assert len(labels) == len(set(labels))
    assert set(register.PAPER_LABELS) <= set(labels)
    extra = set(labels) - set(register.PAPER_LABELS)
    assert all(x.startswith("unlabelled:") for x in extra)


#: the register's labels, read from its records: collecting the tests derives nothing
#: (each pytest worker would otherwise run the whole derivation while collecting)
LABELS = [rec.label for mod in register.SECTIONS for rec in mod.RECORDS]


@functools.cache
def _entries() -> dict:
    return register.by_label()


def test_the_parametrised_labels_are_the_registers():
    assert LABELS == [e.label for e in register.entries()] and len(set(LABELS)) == len(LABELS)


@pytest.mark.parametrize("label", LABELS)
def test_entry_status_is_backed(label):
    entry = _entries()[label]
    assert entry.status in register.STATUSES
    for c in entry.comparisons:
        assert c.equal == c.expect_equal, (c.what, c.difference)
    if entry.status == "agrees":
        assert all(c.expect_equal for c in entry.comparisons)
        assert entry.comparisons or entry.evidence
    if entry.status == "erratum":
        assert entry.note and entry.evidence
        # an erratum with comparisons shows at least one printed form failing
        assert entry.comparisons == () or not all(c.expect_equal for c in entry.comparisons)
    for ref in entry.evidence.split(";") if entry.evidence else ():
        path, _, name = ref.strip().partition("::")
        text = (ROOT / path).read_text()
        assert re.search(rf"^def {name}\(", text, re.M), (label, ref)


def test_extensions_are_registered_apart_from_the_errata():
    """Results beyond the paper: status extension, a paper label or none, real evidence."""
    ext = register.extensions()
    labels = [e.label for e in ext]
    assert len(labels) == len(set(labels)) and all(lab.startswith("ext:") for lab in labels)
    assert not set(labels) & {e.label for e in register.entries()}
    assert {"ext:X_unequal", "ext:E_unequal", "ext:wave3_X", "ext:wave3_E0"} <= set(labels)
    for e in ext:
        assert e.status == "extension" and e.status not in register.STATUSES
        assert e.generalises == "" or e.generalises in register.PAPER_LABELS, e.label
        assert isinstance(e.formula, sp.Expr) and e.formula.free_symbols, e.label
        for ref in e.evidence.split(";"):
            path, _, name = ref.strip().partition("::")
            text = (ROOT / path).read_text()
            assert re.search(rf"^def {name}\(", text, re.M), (e.label, ref)


def test_register_table_lists_every_label_of_the_paper():
    """The table's label column, against the labels parsed from the paper's source."""
    source_labels = register.paper_labels(_paper_source())
    column = [ln.split()[0] for ln in register.table().splitlines()[2:] if not ln.startswith(" ")]
    assert column == [e.label for e in register.entries()]
    assert [lb for lb in column if not lb.startswith("unlabelled:")] == source_labels


def _guide_findings() -> str:
    """The Findings section of the reference guide (``book/guide/reference.md``)."""
    text = (ROOT / "book" / "guide" / "reference.md").read_text()
    start = text.index("## Findings")
    end = text.find("\n## ", start + 1)
    return text[start : end if end >= 0 else len(text)]


def test_guide_findings_table_is_the_registers_errata():
    """Every erratum of the register, and nothing else, is a row of the reference guide's
    table; the counts the guide states are the register's."""
    sec = _guide_findings()
    rows = [ln for ln in sec.splitlines() if ln.startswith("| `")]
    labels = [lb for ln in rows for lb in re.findall(r"`([^`]+)`", ln.split("|")[1])]
    errata = [e.label for e in register.entries() if e.status == "erratum"]
    assert labels == errata
    n = register.counts()
    stated = re.search(r"(\d+) entries: (\d+) agree, (\d+) errata, (\d+) definitions", sec)
    assert stated, "the guide's Findings section states the register's counts"
    assert tuple(int(x) for x in stated.groups()) == (
        len(register.entries()),
        n["agrees"],
        n["erratum"],
        n["definition"],
    )


def test_errata_chapter_counts_come_from_the_register():
    """The chapter computes its counts and tables from the register and states none by hand."""
    text = (ROOT / "derivations" / "08-errata.md").read_text()
    cells = re.findall(r"```\{code-cell\}[^\n]*\n(.*?)```", text, re.S)
    code = "\n".join(cells)
    assert "register.counts()" in code and "register.entries()" in code
    prose = re.sub(r"```.*?```", "", text, flags=re.S)
    assert not re.search(r"\b\d+\s+(errata|agree|entries|definitions)\b", prose)


# --- evidence of the second audit -----------------------------------------------------

POINTS = (
    make_point(R(1), R(1, 2), R(3), R(4), R(1, 2), R(1, 2), R(1, 2), R(1, 2)),
    make_point(R(3, 2), R(1, 2), R(5), R(4), R(1, 4), R(3, 4), R(1, 4), R(3, 4)),
)


def _dissipation(p, pcs):
    """Energy friction takes from the blocks: f_fw w (forward), -f_bw w (backward)."""

    def power(q):
        out = 0
        for w, reg in ((q.w1, q.regime[0]), (q.w2, q.regime[1])):
            out += p[f_fw] * w if reg == "+" else (-p[f_bw] * w if reg == "-" else 0)
        return out

    return integral(pcs, power)


def test_alpha_beta_are_forces():
    """Scaling every force by k scales alpha and beta by k (forces), rho and eta not."""
    k = sp.Rational(7, 3)
    scale = {f_fw: k * f_fw, f_bw: k * f_bw, f_u: k * f_u}
    for sym, factor in ((alpha, k), (beta, k), (rho, 1), (eta, 1)):
        e = DEFINITIONS[sym]
        assert sp.cancel(e.subs(scale, simultaneous=True) - factor * e) == 0, sym
    # and the physics is homogeneous: forces x k (time fixed) gives velocities x k, so
    # beta T1 (added to the velocity u1 in eqn_V_final) is a velocity only if beta is a force
    segs = [(0, 1, R(3)), (1, 2, R(-3))]
    a = simulate(segs, R(1, 10), R(1), (R(1, 2), R(-1, 4)))
    b = simulate([(x, y, k * f) for x, y, f in segs], k / 10, k, (k / 2, -k / 4))
    assert [(q.ta, q.tb) for q in a] == [(q.ta, q.tb) for q in b]
    assert all(sp.expand(qb.w1 - k * qa.w1) == 0 for qa, qb in zip(a, b, strict=True))


def test_force_degree_is_the_degree_of_homogeneity():
    from wormsym.paper.register.core import force_degree

    # by hand: a ratio of forces, a force, a force squared over a force, a force x time
    cases = ((f_fw / f_bw, 0), (f_u, 1), (f_u**2 / (f_bw - f_fw), 1), (f_fw**2 * T1, 2))
    for e, n in cases:
        assert force_degree(e) == n, e
    assert force_degree(alpha) == force_degree(beta) == 1
    with pytest.raises(AssertionError):
        force_degree(f_fw + 1)  # not homogeneous


@pytest.mark.parametrize("p", POINTS, ids=["p1", "p2"])
def test_gait_moves_forward_and_closes(p):
    """u > 0 over the whole period, and (x1', x2', d) return after T (exact simulation)."""
    _, pcs = simulated_gait(p)
    for q in pcs:  # u is linear on each piece (u' = (f1 + f2)/2, constant friction)
        for tt in (q.ta, q.tb):
            assert sp.expand(((q.w1 + q.w2) / 2).subs(t_sym, tt)) > 0
    first, last = pcs[0], pcs[-1]
    for w in ("w1", "w2"):
        assert (
            sp.simplify(getattr(last, w).subs(t_sym, last.tb) - getattr(first, w).subs(t_sym, 0))
            == 0
        )
    d0 = (first.x2 - first.x1).subs(t_sym, 0)
    assert sp.simplify((last.x2 - last.x1).subs(t_sym, last.tb) - d0) == 0


@pytest.mark.slow
@pytest.mark.parametrize("p", POINTS, ids=["p1", "p2"])
def test_P_with_abs_f_vanishes_over_a_period(p):
    """int |f| v over a period of the paper's gait is exactly 0; int f v is half the
    dissipated energy (half the actuator's work) and positive."""
    _, pcs = simulated_gait(p)

    def abs_f_v(q):  # f keeps its sign on each piece (|f| >= f_bw > 0)
        sign = sp.sign(q.f.subs(t_sym, (q.ta + q.tb) / 2))
        return sign * q.f * (q.w2 - q.w1) / 2

    assert integral(pcs, abs_f_v) == 0
    W = integral(pcs, lambda q: q.f * (q.w2 - q.w1) / 2)
    assert W > 0 and sp.simplify(2 * W - _dissipation(p, pcs)) == 0


def test_substitution_limits():
    """int_{t2}^{t3} F G = G(t3)^2/2 (limits G(t2)..G(t3)); the printed limits G(0)..G(t1+T1),
    with G the running integral of F from t2, give -H(t1+T1)^2/2 instead."""
    p = POINTS[0]
    segs, _ = simulated_gait(p)
    t2, t3 = p[T1], p[T1] + p["T2"]
    tau = sp.Symbol("tau", real=True)

    def G_at(x):  # running integral of F from t2 (F = f on the first half)
        lo, hi, sgn = (t2, x, 1) if x >= t2 else (x, t2, -1)
        return sgn * sum(
            sp.integrate(f, (t_sym, max(a, lo), min(b, hi)))
            for a, b, f in segs
            if max(a, lo) < min(b, hi)
        )

    FG = 0
    for a, b, f in segs:
        lo, hi = max(a, t2), min(b, t3)
        if lo < hi:
            G = G_at(lo) + sp.integrate(f.subs(t_sym, tau), (tau, lo, t_sym))
            FG += sp.integrate(f * G, (t_sym, lo, hi))
    assert sp.simplify(FG - G_at(t3) ** 2 / 2) == 0
    lo_t, hi_t = (sp.sympify(x).subs(p.vals) for x in printed.SUBSTITUTION_LIMITS["G"])
    printed_value = (G_at(hi_t) ** 2 - G_at(lo_t) ** 2) / 2
    assert G_at(hi_t) == 0 and sp.simplify(printed_value - FG) != 0


# a point with the paper's constants: beta T1 + u1 = 3, so gamma = 3/5, gamma eta = 3,
# T2 (1 + rho) - gamma eta = 3/2; H(t1+T1) = 3 T1 is admissible
_C = {T: R(10), f_bw: R(1), f_fw: R(1, 10), f_u: R(5), T1: R(1, 10)}
_C[u1] = 3 - (_C[f_bw] - _C[f_fw]) / 2 * _C[T1]
_C[v1] = R(-2, 5) - _C[u1]


def _state_at(pcs, tt):
    q = next(q for q in pcs if q.ta <= tt <= q.tb)
    return q.w1.subs(t_sym, tt), q.w2.subs(t_sym, tt)


def _case1_segment():
    # case 1 by Newton: x2'' = F + f_bw, so x2'(t2) = 0 needs F = -(u1+v1)/T1 - f_bw
    F1 = -(_C[u1] + _C[v1]) / _C[T1] - _C[f_bw]
    assert _C[f_bw] <= F1 <= _C[f_u]
    return (0, _C[T1], F1)


def test_tau1_condition_needs_its_lower_side():
    """Tmin = 3/10 satisfies the printed condition Tmin <= (beta T1 + u1)/f_bw but lies below
    gamma: even F = f_u on all of [t2, t2+Tmin] leaves v(t2+Tmin) < 0."""
    vals = dict(_C)
    vals[Tmin] = R(3, 10)
    assert vals[Tmin] <= printed.TAU1_CONDITION_UPPER.subs(DEFINITIONS).subs(vals)
    assert optimal.derive().tau1.subs(vals) < 0
    t2 = vals[T1]
    segs = [_case1_segment(), (t2, t2 + 1, vals[f_u])]  # the largest admissible force
    pcs = simulate(segs, vals[f_fw], vals[f_bw], (vals[u1] - vals[v1], vals[u1] + vals[v1]))
    assert merged_modes(pcs)[0] == (1, t2)
    w1, w2 = _state_at(pcs, t2 + vals[Tmin])
    assert (w2 - w1) / 2 < 0  # d is still decreasing: no admissible G has G(t2+Tmin) = G_mid


def test_tau2_condition_needs_its_lower_side():
    """Tmin = 1 satisfies the printed tau2 condition (and gamma <= Tmin <= gamma eta) but lies
    below T2(1+rho) - gamma eta: with v(t2+Tmin) = 0 reached, even F = f_bw (the smallest
    force, the slowest deceleration of block 1) stops block 1 before t2 + T2."""
    vals = dict(_C)
    vals[Tmin] = R(1)
    T2v = gait.derive().T2.subs(vals)
    up = printed.TAU2_CONDITION_UPPER.subs(DEFINITIONS).subs({printed.T2: T2v}).subs(vals)
    assert vals[Tmin] <= up
    assert optimal.derive().tau2.subs(vals) < 0
    t2 = vals[T1]
    w0 = (vals[u1] - vals[v1], vals[u1] + vals[v1])
    pre = simulate([_case1_segment()], vals[f_fw], vals[f_bw], w0)
    w1, w2 = _state_at(pre, t2)
    assert w2 == 0  # case 1 ended at t2
    F2a = -((w2 - w1) / 2) / vals[Tmin]  # v' = F on case 2: v(t2 + Tmin) = 0
    assert vals[f_bw] <= F2a <= vals[f_u]
    segs = [_case1_segment(), (t2, t2 + vals[Tmin], F2a), (t2 + vals[Tmin], t2 + T2v, vals[f_bw])]
    pcs = simulate(segs, vals[f_fw], vals[f_bw], w0)
    assert _state_at(pcs, t2 + vals[Tmin]) == (_state_at(pcs, t2 + vals[Tmin])[0],) * 2  # v = 0
    stop = next(q.ta for q in pcs if q.ta > t2 and q.regime[0] != "+")
    assert stop < t2 + T2v


def test_G_end_display_integrates_the_second_phase():
    """On the simulated gait, G(t2+T2) = int_{t2+Tmin}^{t3} F + G(t2+Tmin), not
    int_{t2}^{t2+Tmin} F + G(t2+Tmin) (printed line 1)."""
    p = POINTS[1]
    segs, pcs = simulated_gait(p)
    t2, tm, t3 = p[T1], p[T1] + p[Tmin], p[T1] + p["T2"]
    assert [m for m, _ in merged_modes(pcs)][:3] == [1, 2, 3]
    assert merged_modes(pcs)[1][1] == p["T2"]  # case 2 is [t2, t3] in the physics

    def integ(a, b):
        return sum(
            sp.integrate(f, (t_sym, max(x, a), min(y, b)))
            for x, y, f in segs
            if max(x, a) < min(y, b)
        )

    G_end, G_mid = integ(t2, t3), integ(t2, tm)
    assert G_end == integ(tm, t3) + G_mid
    assert G_end != integ(t2, tm) + G_mid


@pytest.mark.parametrize("T1v", [R(1, 2), R(1), R(3, 2)])
def test_eta_1_admits_no_gait(T1v):
    """With f_u = f_bw the only admissible force is F = f_bw. Newton fixes (x1', x2')(t1)
    from x2'(t2) = 0 and x1'(t3) = 0; the exact simulation then misses the half-period
    mirror (x1', x2')(T/2) = (x2', x1')(0) that the symmetric gait needs."""
    Tv, fbw, ffw = R(10), R(1), R(1, 4)
    T2v = Tv / 2 * (fbw - ffw) / (fbw + ffw)  # u(t1+T) = u1 (eqn_T2, derived)
    w2_0 = -2 * fbw * T1v  # case 1: x2'' = F + f_bw = 2 f_bw
    w1_0 = (fbw + ffw) * (T1v + T2v)  # cases 1, 2: x1'' = -F - f_fw
    pcs = simulate([(0, Tv / 2, fbw)], ffw, fbw, (w1_0, w2_0))
    modes = merged_modes(pcs)
    assert modes[:2] == [(1, T1v), (2, T2v)]
    w1, w2 = _state_at(pcs, Tv / 2)
    assert (w1, w2) != (w2_0, w1_0)


@pytest.mark.parametrize("c, closes", [(R(4, 3), True), (R(2), False), (R(3), False)])
def test_not_every_F_closes_the_gait(c, closes):
    """A constant F = c on the half period, with (x1', x2')(t1) fixed by Newton from
    x2'(t2) = 0 and x1'(t3) = 0: the exact simulation runs cases 1, 2, 3 with durations
    T1, T2, T3, and the half-period mirror (x1', x2')(T/2) = (x2', x1')(0) holds only for
    c (T3 - T1) = T f_fw/(1+rho) (here c = 4/3)."""
    Tv, fbw, ffw, T1v = R(10), R(1), R(1, 4), R(1, 4)
    T2v = Tv / 2 * (fbw - ffw) / (fbw + ffw)
    T3v = Tv / 2 - T1v - T2v
    assert (c * (T3v - T1v) == Tv * (ffw / fbw) / (1 + ffw / fbw)) == closes
    w2_0 = -(c + fbw) * T1v  # case 1: x2'' = F + f_bw
    w1_0 = (c + ffw) * (T1v + T2v)  # cases 1, 2: x1'' = -F - f_fw
    pcs = simulate([(0, Tv / 2, c)], ffw, fbw, (w1_0, w2_0))
    assert merged_modes(pcs) == [(1, T1v), (2, T2v), (3, T3v)]
    assert (_state_at(pcs, Tv / 2) == (w2_0, w1_0)) == closes


def test_F_equal_f_bw_does_not_reverse():
    """Block 1 at rest, block 2 moving forward: f = f_bw leaves block 1 at rest (static
    friction holds it), f = f_bw + 1/10 reverses it backward (exact simulation)."""
    ffw, fbw = R(1, 10), R(1)
    for f, reverses in ((fbw, False), (fbw + R(1, 10), True)):
        pcs = simulate([(0, 1, f)], ffw, fbw, (0, R(1)))
        assert all(q.regime[0] == ("-" if reverses else "0") for q in pcs)
        assert (pcs[-1].w1.subs(t_sym, 1) < 0) == reverses


@pytest.mark.parametrize(
    "fbw, v1v, closes",
    [(R(1, 2), R(-3), False), (R(1), R(-3), False), (R(1, 2), R(-199, 67), True)],
)
def test_fig2_parameters_give_no_orbit(fbw, v1v, closes):
    """|f| = 5, u1 = 1, rho = 1/2: T1 and T from Newton (x2'(t2) = 0, x1'(t3) = 0, u periodic);
    the exact simulation of one period of the symmetric design returns to its start only
    for the family's v1 (-199/67 at f_bw = 1/2), not for the printed v1 = -3."""
    F, u1v, ffw = R(5), R(1), fbw / 2
    w1_0, w2_0 = u1v - v1v, u1v + v1v
    T1v = -w2_0 / (F + fbw)  # case 1: x2'' = F + f_bw
    T2v = (w1_0 - (F + ffw) * T1v) / (F + ffw)  # cases 1, 2: x1'' = -F - f_fw
    rho = ffw / fbw
    Tv = 2 * T2v * (1 + rho) / (1 - rho)  # u(t1 + T) = u1 (eqn_T2, derived)
    pcs = simulate([(0, Tv / 2, F), (Tv / 2, Tv, -F)], ffw, fbw, (w1_0, w2_0))
    assert merged_modes(pcs)[:2] == [(1, T1v), (2, T2v)]
    assert (_state_at(pcs, Tv) == (w1_0, w2_0)) == closes


def test_unattainable_L_work_is_no_gaits_work():
    """unlabelled:STEP5_attainability: at a STEP 4 feasible point with L below E_min the
    formula's W_{T,T1} (under E(T) = L) is negative and its P_u below 0, hence below the
    friction floor f_fw/T: the work of a period of any gait is half its dissipation
    (>= 0). An admissible gait of the class at that point (H, I, G linear, each with the
    boundary values the derivation demands) simulated exactly: it closes, runs modes
    1-6, dissipates, its P_u is above the floor and its excursion is not L.
    (E_min, E_max bound the excursion with the optimal G; this G is not optimal.)"""
    from gaits import Point, _Formulas, _interval, gait_segments, initial_velocities

    from wormsym.derive import bounds
    from wormsym.model.symbols import L as L_SYM

    vals = {T: R(10), f_bw: R(1), f_fw: R(1, 10), f_u: R(5), L_SYM: R(20)}
    vals.update({T1: R(1, 3), u1: R(5), v1: R(-6), Tmin: R(2)})
    b = bounds.derive()  # the point is inside every STEP 4 interval
    for var, lower, upper in (
        (T1, (), b.T1_upper),
        (u1, b.u1_lower, b.u1_upper),
        (v1, b.v1_lower, b.v1_upper),
        (Tmin, b.Tmin_lower, b.Tmin_upper),
    ):
        lo, hi = _interval(lower, upper, vals)
        assert lo <= vals[var] <= hi and (var != T1 or lo < vals[var] < hi), var
    p = Point(vals, _Formulas(vals))
    floor = vals[f_fw] / vals[T]
    assert p["E_min"] > vals[L_SYM] and p["W_T"] < 0 and p["P_u"] < 0 < floor
    segs = gait_segments(p)
    pcs = simulate(segs, p[f_fw], p[f_bw], initial_velocities(p))
    assert [m for m, _ in merged_modes(pcs)] == [1, 2, 3, 4, 5, 6]
    last = pcs[-1]
    assert sp.simplify(last.w1.subs(t_sym, last.tb) - (vals[u1] - vals[v1])) == 0
    W = integral(pcs, lambda q: q.f * (q.w2 - q.w1) / 2)
    X = integral(pcs, lambda q: (q.w1 + q.w2) / 2)
    assert sp.simplify(2 * W - _dissipation(p, pcs)) == 0 and W > 0
    assert W / (vals[T] * X) >= floor
    (_, dlo), (_, dhi) = d_extrema(pcs)
    assert dhi - dlo != vals[L_SYM]  # and no H, I with the optimal G reach L (E_min > L)


# -- u >= 0 on every periodic motion (the register's unlabelled:u_nonnegative) ----------


def _u_pieces(res):
    """Momentum ``p = sum m_i x_i'`` at every piece end of every track (p is linear
    between them: each block's acceleration is constant on its pieces)."""
    times = sorted({t for tr in res.tracks for t in (*tr.t0, *tr.t1)})
    out = []
    for t in times:
        _, v = res.state_at(t)
        out.append((t, sum(b.mass * w for b, w in zip(res.blocks, v, strict=True))))
    return out


@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_momentum_below_zero_always_rises_so_every_periodic_motion_has_u_nonnegative(data):
    """Proof check of the register's note (exact, random forces and starts).

    If ``p = sum m_i x_i' < 0`` some block i slides backward (friction ``+f_bw,i``) and
    every other block's friction is at least ``-f_fw,j``, so ``p' >= margin =
    min_i (f_bw,i - sum_{j != i} f_fw,j) > 0``. Hence ``p >= 0`` is never left once
    reached, and a motion that starts with ``p < 0`` reaches it by ``-p(0) / margin``: on
    a periodic motion ``p`` (and ``u``) is never negative.
    """
    from fractions import Fraction as Fr

    from wormsym.model.crawler import Block
    from wormsym.model.force import PiecewiseConstant
    from wormsym.simulate.chain import simulate_chain

    q = st.fractions(min_value=Fr(1, 10), max_value=3, max_denominator=20)
    n = data.draw(st.sampled_from([2, 3]))
    blocks = []
    for _ in range(n):
        mass, fw = data.draw(q), data.draw(q) / (4 * n)
        blocks.append(Block(mass=mass, f_fw=fw, f_bw=fw + data.draw(q)))
    margin = min(
        b.f_bw - sum(o.f_fw for k, o in enumerate(blocks) if k != i) for i, b in enumerate(blocks)
    )
    assume(margin > 0)
    forces = []
    for _ in range(n - 1):
        k = data.draw(st.integers(1, 6))
        steps = data.draw(st.lists(q, min_size=k, max_size=k))
        values = data.draw(st.lists(st.fractions(-5, 5, max_denominator=8), min_size=k, max_size=k))
        breaks = [Fr(0)]
        for s in steps:
            breaks.append(breaks[-1] + s)
        forces.append(PiecewiseConstant(breaks, values, periodic=True))
    v0 = data.draw(st.lists(st.fractions(-4, 2, max_denominator=8), min_size=n, max_size=n))
    res = simulate_chain(blocks, forces, [3 * k for k in range(n)], v0, (0, 12))
    pts = _u_pieces(res)
    reached = None
    for (ta, pa), (tb, pb) in zip(pts, pts[1:], strict=False):
        if reached is not None:
            assert pb >= 0, (ta, pa, tb, pb)  # never left
        if pa < 0 or pb < 0:  # below zero on part of [ta, tb]: p is linear there
            assert pb - pa >= margin * (tb - ta), (ta, pa, tb, pb)
        if reached is None and pb >= 0:  # the zero crossing (p linear on [ta, tb])
            reached = ta if pa >= 0 else ta + (tb - ta) * -pa / (pb - pa)
    p0 = pts[0][1]
    if p0 < 0 and -p0 / margin <= 12:  # reached within the span: by -p(0) / margin
        assert reached is not None and reached <= -p0 / margin
