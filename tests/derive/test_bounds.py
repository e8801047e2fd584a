"""STEP 4: the existence conditions, and the two erratum findings, by direct checks."""

from fractions import Fraction

import pytest
import sympy as sp
from direct import merged_modes, simulate, t
from gaits import Point, R, initial_velocities
from hypothesis import given
from hypothesis import strategies as st

from wormsym.derive import bounds
from wormsym.export import exact
from wormsym.model.params import GaitParameters, ParameterError
from wormsym.model.symbols import T1, K, L, T, Tmin, f_bw, f_fw, f_u, u1, v1
from wormsym.paper import printed
from wormsym.paper.register import as_primary

BASE = {f_bw: R(1), f_fw: R(1, 10), f_u: R(5), T: R(10), L: R(10)}


def _point(vals):
    # numbers for symbols: xreplace is subs in one pass (subs re-compares every node)
    nums = {k: sp.sympify(e).xreplace(vals) for k, e in exact.formulas().items()}
    return Point(vals, nums)


def _piece_means(p):
    """Mean force each piece needs: (H_end/T1, G_mid/Tmin, (G_end-G_mid)/(T2-Tmin), I_end/T3)."""
    return (
        p["H_end"] / p[T1],
        p["G_mid"] / p[Tmin],
        (p["G_end"] - p["G_mid"]) / (p["T2"] - p[Tmin]),
        p["I_end"] / p["T3"],
    )


def _constant_gait(p):
    means = _piece_means(p)
    t2, tm, t3, Th = p[T1], p[T1] + p[Tmin], p[T1] + p["T2"], p[T] / 2
    half = [(0, t2, means[0]), (t2, tm, means[1]), (tm, t3, means[2]), (t3, Th, means[3])]
    return half + [(a + Th, b + Th, -c) for a, b, c in half]


def _assert_periodic_six_mode_gait(vals):
    """The gait at ``vals`` (the paper's design, constant forces): admissible force levels,
    the six modes of the paper with the derived durations, periodic velocities, by the
    independent exact simulator of ``tests/direct.py``."""
    p = _point(vals)
    assert all(BASE[f_bw] <= m <= BASE[f_u] for m in _piece_means(p))
    pcs = simulate(_constant_gait(p), p[f_fw], p[f_bw], initial_velocities(p))
    modes = merged_modes(pcs)
    assert [m for m, _ in modes] == [1, 2, 3, 4, 5, 6]
    assert [d for _, d in modes] == [p[T1], p["T2"], p["T3"]] * 2
    end = pcs[-1]
    assert (end.w1.subs(t, end.tb), end.w2.subs(t, end.tb)) == initial_velocities(p)


fr = st.integers(-4, 20).map(lambda k: R(k, 16))


@pytest.mark.slow
@given(fr, fr, fr, fr)
def test_bounds_by_sampling(r1, ru, rv, rt):
    """Over a box that reaches outside the feasible set: check_feasible accepts a point
    iff every piece's needed mean force lies in [f_bw, f_u] (and T3 > 0)."""
    vals = dict(BASE)
    T1max = BASE[T] * BASE[f_fw] / (BASE[f_bw] + BASE[f_fw])
    vals[T1] = T1max * (R(1, 32) + r1 * R(31, 32))
    vals[u1] = R(1) + ru * 10
    vals[v1] = -vals[u1] - R(1, 2) - rv * 10
    vals[Tmin] = R(1, 16) + rt * 4
    p = _point(vals)
    if not (0 < p["T3"] and 0 < vals[Tmin] < p["T2"]):
        return
    direct_ok = all(BASE[f_bw] <= m <= BASE[f_u] for m in _piece_means(p))
    try:
        bounds.check_feasible(vals)
        derived_ok = True
    except ParameterError:
        derived_ok = False
    assert derived_ok == direct_ok


@pytest.mark.slow
def test_feasible_constant_gait_closes():
    """A point inside the derived bounds: constant forces give the gait exactly."""
    vals = dict(BASE)
    vals[T1] = R(1, 3)
    iv = bounds.feasible_intervals(vals)
    vals[u1] = sum(iv["u1"]) / 2
    iv = bounds.feasible_intervals(vals)
    vals[v1] = sum(iv["v1"]) / 2
    vals[Tmin] = sum(iv["Tmin"]) / 2
    p = _point(vals)
    pcs = simulate(_constant_gait(p), p[f_fw], p[f_bw], initial_velocities(p))
    assert [m for m, _ in merged_modes(pcs)] == [1, 2, 3, 4, 5, 6]


@pytest.mark.slow
def test_v1_bound_printed_excludes_feasible_gait():
    """A v1 below the paper's lower bound (with K = (eta-1)T3/T1 - 1) but above the
    derived one gives an admissible force and an exact periodic gait."""
    vals = dict(BASE)
    vals[T1] = R(1, 3)
    iv = bounds.feasible_intervals(vals)
    vals[u1] = iv["u1"][0] + (iv["u1"][1] - iv["u1"][0]) / 5
    K_val = as_primary(printed.K_PRINTED).subs(vals)
    v_lo_printed = as_primary(printed.V1_BOUNDS[0].subs(K, K_val)).subs(vals)
    v_lo_derived = bounds.feasible_intervals(vals)["v1"][0]
    assert v_lo_derived < v_lo_printed  # the printed bound is stricter here
    vals[v1] = (v_lo_derived + v_lo_printed) / 2
    iv = bounds.feasible_intervals(vals)
    vals[Tmin] = sum(iv["Tmin"]) / 2
    bounds.check_feasible(vals)
    _assert_periodic_six_mode_gait(vals)


@pytest.mark.slow
def test_printed_K_empties_the_v1_interval_of_feasible_gaits():
    """Figure 3's T1r = 3/5 (T1 = 3/5 T rho/(1+rho), between the printed K's 4/7 and the
    derived 2/3), u1 at u_ratio = 1/5: the paper's printed v1 interval is empty, yet the v1
    that makes both H(t1+T1)/T1 and I(t3+T3)/T3 admissible (solved here from the boundary
    values, not from the bounds) gives an admissible force and an exact periodic gait."""
    vals = dict(BASE)
    T1max = BASE[T] * BASE[f_fw] / (BASE[f_bw] + BASE[f_fw])
    vals[T1] = R(3, 5) * T1max
    iv = bounds.feasible_intervals(vals)
    vals[u1] = iv["u1"][0] + (iv["u1"][1] - iv["u1"][0]) / 5
    K_val = as_primary(printed.K_PRINTED).subs(vals)
    lo_p, hi_p = (as_primary(b.subs(K, K_val)).subs(vals) for b in printed.V1_BOUNDS)
    assert lo_p > hi_p  # the printed eqn_bound_final_v admits no v1 at all
    x = sp.Symbol("x", real=True)
    b = exact.formulas()
    ok = sp.Reals
    for mean in ((b["H_end"] / T1).subs(vals), b["I_end"].subs(vals) / b["T3"].subs(vals)):
        mean = mean.subs(v1, x)
        ok = ok.intersect(sp.solve_univariate_inequality(mean >= BASE[f_bw], x, relational=False))
        ok = ok.intersect(sp.solve_univariate_inequality(mean <= BASE[f_u], x, relational=False))
    assert isinstance(ok, sp.Interval) and ok.measure > 0
    vals[v1] = (ok.inf + ok.sup) / 2
    vals[Tmin] = sum(bounds.feasible_intervals(vals)["Tmin"]) / 2
    bounds.check_feasible(vals)  # the derived conditions accept it
    _assert_periodic_six_mode_gait(vals)


def test_T1_printed_interval_not_sufficient():
    """For T1 inside the paper's interval but above T rho/(1+rho) (eta-1)/(eta+1), no v1
    makes both H(t1+T1)/T1 and I(t3+T3)/T3 admissible."""
    vals = dict(BASE)
    T1max = BASE[T] * BASE[f_fw] / (BASE[f_bw] + BASE[f_fw])
    eta_v = BASE[f_u] / BASE[f_bw]
    vals[T1] = T1max * ((eta_v - 1) / (eta_v + 1) + 1) / 2
    vals[u1] = R(3)
    x = sp.Symbol("x", real=True)
    b = exact.formulas()
    T3v = b["T3"].subs(vals)
    H_mean = (b["H_end"] / T1).subs(vals).subs(v1, x)
    I_mean = b["I_end"].subs(vals).subs(v1, x) / T3v

    def admissible(mean):
        return sp.Intersection(
            sp.solve_univariate_inequality(mean >= BASE[f_bw], x, relational=False),
            sp.solve_univariate_inequality(mean <= BASE[f_u], x, relational=False),
        )

    ok_H, ok_I = admissible(H_mean), admissible(I_mean)
    assert ok_H != sp.EmptySet and ok_I != sp.EmptySet
    assert ok_H.intersect(ok_I) == sp.EmptySet
    assert 0 < vals[T1] < T1max


@pytest.mark.parametrize("var", ["T1", "u1", "v1", "Tmin"])
@pytest.mark.parametrize("side", ["lo", "hi"])
def test_check_feasible_enforces_every_bound(var, side):
    """Each row of labels.GAIT_BOUNDS is checked: just past either end of each interval
    (computed here by exact substitution, not by check_feasible) is an error naming it;
    exactly on a closed end is not."""

    from wormsym.model.labels import BOUND_LABEL, GAIT_BOUNDS
    from wormsym.model.symbols import CODE_NAME

    sym = {n: s for s, n in CODE_NAME.items()}
    vals = {
        sym[k]: sp.Rational(Fraction(v).limit_denominator(10**6))
        for k, v in dict(
            T=10,
            f_bw=1,
            f_fw=0.1,
            f_u=5,
            L=28,
            T1=10 / 33,
            u1=15 / 4,
            v1=-655 / 132,
            Tmin=459 / 220,
        ).items()
    }
    row = next(r for r in GAIT_BOUNDS if r[0] == var)
    _, _, lo_name, hi_name, open_ = row
    name = lo_name if side == "lo" else hi_name
    ex = bounds.bound_exprs()
    end = sp.Integer(0) if name is None else sp.sympify(ex[name]).subs(vals)
    step = sp.Rational(1, 10**9) * (1 if side == "hi" else -1)
    with pytest.raises(ParameterError, match=BOUND_LABEL[var].split(" ")[0]):
        bounds.check_feasible({**vals, sym[var]: end + step})
    if not open_:
        on = {**vals, sym[var]: end}
        later = [r[0] for r in GAIT_BOUNDS][[r[0] for r in GAIT_BOUNDS].index(var) + 1 :]
        try:
            bounds.check_feasible(on)
        except ParameterError as exc:  # only a later variable's interval may move
            assert any(BOUND_LABEL[v].split(" ")[0] in str(exc) for v in later), exc


@pytest.mark.slow
def test_T1_open_end_is_rejected():
    """``T1 < T1_hi`` is strict (eqn_bound_final_T1), and must be: at ``T1 = T1_hi`` the
    v1 interval is one point, and there the mean forces that cases 1 and 4 need are
    exactly ``f_bw`` and ``f_u`` (exact substitution, ``_piece_means``), the ends of the
    admissible band: the only admissible force on those pieces is that constant, so no
    profile is left to optimise (the design's ``p_H`` divides by zero there). Killed
    mutation: ``lo < x <= hi`` for the open bound (bench/mutation.py T1-closed)."""
    ex = bounds.bound_exprs()

    def at(name, vals):
        return sp.sympify(ex[name]).subs(vals)

    vals = dict(BASE)
    vals[T1] = at("T1_hi", vals)
    vals[u1] = (at("u1_lo", vals) + at("u1_hi", vals)) / 2
    assert at("v1_lo", vals) == at("v1_hi", vals)
    vals[v1] = at("v1_lo", vals)
    vals[Tmin] = (at("Tmin_lo", vals) + at("Tmin_hi", vals)) / 2
    p = _point(vals)
    means = _piece_means(p)
    assert (means[0], means[3]) == (BASE[f_bw], BASE[f_u])
    assert p["T3"] > 0  # not a T3 = 0 degeneracy: the force band is what closes
    with pytest.raises(ParameterError, match="eqn_bound_final_T1"):
        bounds.check_feasible(vals)
    vals[T1] = vals[T1] - R(1, 10**9)  # just inside, the same point is feasible
    bounds.check_feasible(vals)


GOOD = dict(T=10, f_bw=1, f_fw="1/10", f_u=5, L=10, T1="1/3", u1=5, v1=-7, Tmin=2)


def test_feasible_point_passes():
    vals = exact.exact_values(GaitParameters(**GOOD))
    iv = bounds.check_feasible(vals)
    assert set(iv) == {"T1", "u1", "v1", "Tmin"}
