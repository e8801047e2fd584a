"""The block wave of N identical blocks, derived by the generic schedule route.

The gait is :func:`wormsym.model.waves.block_wave` (its docstring states and justifies
it): on slot ``s`` of length ``tau`` block ``s`` is pushed with ``A`` and the others are
held with ``A / (N - 1)``; the actuator levels come from
:func:`wormsym.model.waves.block_wave_levels`, called here with SymPy symbols, so the
model and the derivation share one definition of the gait.

Route. :func:`wormsym.derive.schedule.infer` finds, at a rational point, the sequence
of modes per block and slot and the sites of every excursion's extremes;
:func:`wormsym.derive.schedule.derive` then derives, with symbolic ``m, f_fw, f_bw, A,
tau``, the event times, the closed forms of ``X``, ``V``, the work of every actuator and
every excursion ``E_k``, and the conditions under which that mode sequence is the
motion. The periodic initial velocities are solved from the periodicity residuals
(each is linear in its own unknown, since every block comes to rest once per period).
Nothing here uses the two-block derivation or the simulator;
``wormsym.paper.beyond.compare_wave`` checks the closed forms against the exact
simulation of the same model.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import cache

import sympy as sp

from wormsym.derive import schedule as S  # noqa: N812
from wormsym.derive.calculus import cancel
from wormsym.derive.extensions import Extension
from wormsym.model.params import ParameterError
from wormsym.model.waves import PAPER_FRICTION, block_wave_levels

__all__ = [
    "PARAMETERS",
    "WavePoint",
    "WaveDerivation",
    "derive",
    "entries",
]

m, f_fw, f_bw, A, tau = sp.symbols("m f_fw f_bw A tau", positive=True)
#: block mass, friction pair, push ``A`` and slot length ``tau`` (period ``N tau``)
PARAMETERS = (m, f_fw, f_bw, A, tau)


@dataclass(frozen=True)
class WavePoint:
    """A rational point of the block wave (the defaults: the paper's unit blocks)."""

    mass: Fraction = Fraction(1)
    f_fw: Fraction = PAPER_FRICTION[0]
    f_bw: Fraction = PAPER_FRICTION[1]
    push: Fraction = Fraction(7, 10)
    slot: Fraction = Fraction(1)

    def values(self) -> dict[sp.Symbol, sp.Rational]:
        """``{symbol: Rational}`` for :data:`PARAMETERS`."""
        vals = (self.mass, self.f_fw, self.f_bw, self.push, self.slot)
        return {s: sp.Rational(Fraction(v)) for s, v in zip(PARAMETERS, vals, strict=True)}


@dataclass(frozen=True)
class WaveDerivation:
    """The block wave of ``n`` blocks in closed form (valid where ``conditions`` hold).

    Attributes
    ----------
    n : int
        ``N``.
    point : WavePoint
        Where the mode sequence was inferred (the closed forms hold on the region of
        parameters where the same sequence occurs).
    derivation : wormsym.derive.schedule.Derivation
        The generic derivation, periodic velocities substituted, simplified.
    X, V : sympy.Expr
        Centre-of-mass distance per period and average velocity ``X / (N tau)``.
    work : tuple of sympy.Expr
        The work of each of the ``N - 1`` actuators per period (signed).
    W : sympy.Expr
        Their sum.
    work_per_distance : sympy.Expr
        ``W / X``, cancelled.
    E : tuple of sympy.Expr
        ``E_k = max d_k - min d_k`` per actuator.
    """

    n: int
    point: WavePoint
    derivation: S.Derivation
    X: sp.Expr
    V: sp.Expr
    work: tuple[sp.Expr, ...]
    W: sp.Expr
    work_per_distance: sp.Expr
    E: tuple[sp.Expr, ...]

    def failed_conditions(self, point: WavePoint | None = None) -> list[str]:
        """The conditions of the mode sequence that fail at ``point`` (exact)."""
        return self.derivation.failed_conditions((point or self.point).values())

    def at(self, point: WavePoint | None = None) -> dict[str, object]:
        """Exact values at ``point``: ``X, V, W, work_per_distance, work, E`` (Rationals).

        Raises
        ------
        ParameterError
            If the derivation's conditions fail there (the closed forms are then not
            the motion's values).
        """
        pt = point or self.point
        bad = self.failed_conditions(pt)
        if bad:
            raise ParameterError(
                f"the block wave's mode sequence of N = {self.n} does not occur at {pt}: {bad[0]}"
            )
        vals = pt.values()

        def ev(e):
            return sp.nsimplify(sp.cancel(sp.sympify(e).subs(vals)))

        return {
            "X": ev(self.X),
            "V": ev(self.V),
            "W": ev(self.W),
            "work_per_distance": ev(self.work_per_distance),
            "work": tuple(ev(w) for w in self.work),
            "E": tuple(ev(e) for e in self.E),
        }


def _numeric(n: int, pt: WavePoint):
    vals = pt.values()
    blocks = tuple(S.SymbolicBlock(vals[m], vals[f_fw], vals[f_bw]) for _ in range(n))
    sched = S.Schedule((vals[tau],) * n, block_wave_levels(n, vals[A]))
    return blocks, sched


@cache
def derive(n: int, point: WavePoint | None = None) -> WaveDerivation:
    """Derive the block wave of ``n`` identical blocks (module docstring).

    Parameters
    ----------
    n : int
        ``N >= 2``.
    point : WavePoint, optional
        Where the mode sequence is inferred (default :class:`WavePoint()`).

    Raises
    ------
    ParameterError
        If ``n`` is not an integer ``>= 2``, or the motion at ``point`` is not periodic.
    """
    pt = point or WavePoint()
    assumption, _ = S.infer(*_numeric(n, pt))
    blocks = tuple(S.SymbolicBlock(m, f_fw, f_bw) for _ in range(n))
    sched = S.Schedule((tau,) * n, block_wave_levels(n, A))
    d = S.derive(blocks, sched, assumption, x0=range(n))
    per = dict(d.periodicity)
    sol = S.solve_chain([(per[f"block {b}: velocity after one period"], d.v0[b]) for b in range(n)])
    dd = d.subs(sol).simplified(sp.factor)
    for name, e in dd.constraints + dd.periodicity:
        if cancel(e) != 0:  # the reduced fraction: zero iff identically zero
            # it vanishes at the point (infer found the motion there) but not identically:
            # e.g. a block comes to rest exactly at a slot boundary
            raise ParameterError(
                f"the block wave of N = {n} is degenerate at {pt} ({name} holds only on a "
                "surface through this point): derive at a nearby point"
            )
    X = sp.factor(dd.X)
    W = sp.factor(dd.work_total)
    return WaveDerivation(
        n=n,
        point=pt,
        derivation=dd,
        X=X,
        V=sp.factor(X / (n * tau)),
        work=tuple(sp.factor(w) for w in dd.work),
        W=W,
        work_per_distance=sp.factor(cancel(W / X)),
        E=tuple(sp.factor(e.E) for e in dd.excursions),
    )


_EVIDENCE = (
    "tests/paper/test_beyond.py::test_wave_closed_forms_against_exact_simulation; "
    "tests/paper/test_beyond.py::test_three_blocks_at_random_points_in_the_region"
)


def entries(n: int = 3) -> tuple[Extension, ...]:
    """The extension records of the block wave of ``n`` blocks (status ``extension``).

    No paper counterpart (``generalises = ""``): the paper has two blocks and no wave.
    """
    d = derive(n)
    rows = [
        (f"ext:wave{n}_X", f"block wave, N = {n}: centre-of-mass distance per period", d.X),
        (f"ext:wave{n}_V", f"block wave, N = {n}: average velocity", d.V),
        (f"ext:wave{n}_W", f"block wave, N = {n}: work of the actuators per period", d.W),
        (f"ext:wave{n}_W_per_X", f"block wave, N = {n}: work per distance", d.work_per_distance),
        *(
            (f"ext:wave{n}_E{k}", f"block wave, N = {n}: excursion E_{k}", e)
            for k, e in enumerate(d.E)
        ),
    ]
    return tuple(Extension(lab, ti, fo, "", _EVIDENCE) for lab, ti, fo in rows)
