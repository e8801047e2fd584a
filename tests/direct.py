"""An independent, exact route: Newton's equations integrated in exact arithmetic.

This module knows only the physics of the paper (``eqn_dyn`` with unit masses and
the friction law ``eqn_friction`` with static friction at rest); it does not
import any wormsym derivation. Forces are piecewise polynomials in ``t`` with
rational coefficients, so velocities are polynomials between events and every
event (a velocity zero, a break-away) is an exact algebraic number.

Tests use it as the second derivation route: a force is built from the derived
formulas, this route integrates the original two-block equations, and what the
physics gives (mode durations, periodicity, E, X, work) is compared with the
derived formulas.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

t = sp.Symbol("t", real=True)


@dataclass
class Piece:
    """Motion on ``[ta, tb]`` with constant friction regime."""

    ta: sp.Expr
    tb: sp.Expr
    f: sp.Expr  # signed actuator force f(t)
    w1: sp.Expr  # x1'(t)
    w2: sp.Expr  # x2'(t)
    x1: sp.Expr
    x2: sp.Expr
    regime: tuple[str, str]  # per block: '+', '-' or '0' (stuck)
    edge: tuple[str, str] = ("0", "0")  # stuck exactly at a static threshold: its side


def _sign_right(expr: sp.Expr, t0: sp.Expr) -> int:
    """Sign of a polynomial in t just to the right of t0 (first nonzero derivative)."""
    e = sp.expand(expr)
    for _ in range(8):
        val = sp.simplify(e.subs(t, t0))
        if val != 0:
            return 1 if val > 0 else -1
        e = sp.diff(e, t)
    return 0


def _first_root(expr: sp.Expr, t0: sp.Expr, t1: sp.Expr) -> sp.Expr | None:
    """Earliest real root of a polynomial in (t0, t1], or None."""
    e = sp.expand(expr)
    if not e.has(t):
        return None
    best = None
    for r in sp.roots(sp.Poly(e, t)):
        if not r.is_real:
            continue
        if sp.simplify(r - t0) > 0 and sp.simplify(r - t1) <= 0:
            if best is None or sp.simplify(r - best) < 0:
                best = r
    return best


def simulate(
    segments: list[tuple[sp.Expr, sp.Expr, sp.Expr]],
    f_fw: sp.Expr,
    f_bw: sp.Expr,
    w0: tuple[sp.Expr, sp.Expr],
    x0: tuple[sp.Expr, sp.Expr] = (0, 0),
) -> list[Piece]:
    """Integrate the two-block equations exactly over consecutive force segments.

    Parameters
    ----------
    segments : list of (ta, tb, f(t))
        Consecutive intervals and the signed actuator force on each.
    f_fw, f_bw : rational
        Forward and backward Coulomb friction.
    w0, x0 : pairs
        Initial velocities and positions of blocks 1 and 2.
    """
    w = [sp.sympify(w0[0]), sp.sympify(w0[1])]
    x = [sp.sympify(x0[0]), sp.sympify(x0[1])]
    pieces: list[Piece] = []
    for ta, tb, f in segments:
        ta, tb, f = sp.sympify(ta), sp.sympify(tb), sp.expand(sp.sympify(f))
        tc = ta
        while sp.simplify(tc - tb) < 0:
            applied = (-f, f)  # block 1 gets -f, block 2 gets +f
            regime, acc, edge = [], [], []
            for i in (0, 1):
                if w[i] != 0:
                    s = 1 if w[i] > 0 else -1
                else:
                    if _sign_right(applied[i] - f_fw, tc) > 0:
                        s = 1
                    elif _sign_right(applied[i] + f_bw, tc) < 0:
                        s = -1
                    else:
                        s = 0
                fr = -f_fw if s > 0 else (f_bw if s < 0 else -applied[i])
                regime.append("+-0"[[1, -1, 0].index(s)])
                at_fw = s == 0 and sp.expand(applied[i] - f_fw) == 0
                at_bw = s == 0 and sp.expand(applied[i] + f_bw) == 0
                edge.append("+" if at_fw else ("-" if at_bw else "0"))
                acc.append(sp.expand(applied[i] + fr))
            tau = sp.Symbol("tau", real=True)
            wt = [sp.expand(w[i] + sp.integrate(acc[i].subs(t, tau), (tau, tc, t))) for i in (0, 1)]
            xt = [sp.expand(x[i] + sp.integrate(wt[i].subs(t, tau), (tau, tc, t))) for i in (0, 1)]
            # next event: a moving block's velocity reaches 0, or a stuck block breaks away
            events = []
            for i in (0, 1):
                if regime[i] == "0":
                    for thr in (applied[i] - f_fw, applied[i] + f_bw):
                        r = _first_root(thr, tc, tb)
                        if r is not None:
                            events.append(r)
                else:
                    r = _first_root(wt[i], tc, tb)
                    if r is not None:
                        events.append(r)
            te = tb
            for r in events:
                if sp.simplify(r - te) < 0:
                    te = r
            pieces.append(Piece(tc, te, f, wt[0], wt[1], xt[0], xt[1], tuple(regime), tuple(edge)))
            w = [sp.simplify(wt[i].subs(t, te)) for i in (0, 1)]
            x = [sp.simplify(xt[i].subs(t, te)) for i in (0, 1)]
            tc = te
    return pieces


def mode_of(piece: Piece) -> int | str:
    """The paper's case number of a piece (or a description of a stuck regime)."""
    sf = "+" if _sign_right(piece.f, piece.ta) > 0 else "-"
    table = {
        ("+", "+", "-"): 1,
        ("+", "+", "+"): 2,
        ("+", "-", "+"): 3,
        ("-", "-", "+"): 4,
        ("-", "+", "+"): 5,
        ("-", "+", "-"): 6,
        ("+", "-", "-"): 7,
        ("-", "-", "-"): 8,
    }
    # a block stuck exactly at a static threshold feels the kinetic friction of that
    # side: the motion is the boundary of the sliding case
    key = (
        sf,
        *(e if r == "0" and e != "0" else r for r, e in zip(piece.regime, piece.edge, strict=True)),
    )
    return table.get(key, f"f{sf} x1'{piece.regime[0]} x2'{piece.regime[1]}")


def merged_modes(pieces: list[Piece]) -> list[tuple[int | str, sp.Expr]]:
    """Consecutive pieces of the same mode merged: ``[(mode, duration), ...]``."""
    out: list[list] = []
    for p in pieces:
        m = mode_of(p)
        if out and out[-1][0] == m:
            out[-1][1] += p.tb - p.ta
        else:
            out.append([m, p.tb - p.ta])
    return [(m, sp.simplify(d)) for m, d in out]


def integral(pieces: list[Piece], fn) -> sp.Expr:
    """``sum int_{ta}^{tb} fn(piece) dt`` exactly."""
    return sp.simplify(sum(sp.integrate(fn(p), (t, p.ta, p.tb)) for p in pieces))


def d_extrema(pieces: list[Piece]) -> tuple[tuple[sp.Expr, sp.Expr], tuple[sp.Expr, sp.Expr]]:
    """``((t_min, d_min), (t_max, d_max))`` of ``d = x2 - x1`` over the pieces."""
    cands = []
    for p in pieces:
        d = sp.expand(p.x2 - p.x1)
        ts = [p.ta, p.tb]
        for r in sp.roots(sp.Poly(sp.expand(p.w2 - p.w1), t)) if (p.w2 - p.w1).has(t) else []:
            if r.is_real and sp.simplify(r - p.ta) >= 0 and sp.simplify(r - p.tb) <= 0:
                ts.append(r)
        cands += [(tt, sp.simplify(d.subs(t, tt))) for tt in ts]
    lo = min(cands, key=lambda c: c[1])
    hi = max(cands, key=lambda c: c[1])
    return lo, hi
