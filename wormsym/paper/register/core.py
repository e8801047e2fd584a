"""The register's core: record types, derived results, comparison logic.

A section module (one per paper section) holds only data: a tuple ``RECORDS`` of
:class:`Record` — label, title, status, note, evidence and the printed-vs-derived
pairs (:class:`Check`) as two small functions of :class:`Derived`. Everything that
decides agreement is here: :class:`Comparison` computes ``printed - derived`` in the
primary symbols and ``equal`` from it, never from the record.
"""

from __future__ import annotations

import os
import re
import textwrap
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import sympy as sp

from wormsym.derive import boundary, bounds, excursion, gait, optimal, performance
from wormsym.derive.calculus import cancel, fraction_polys
from wormsym.model import modes as model
from wormsym.model.symbols import T2, T3, f_bw, f_fw, f_u, to_primary

STATUSES = ("agrees", "erratum", "definition", "not a formula")


def as_primary(expr: sp.Expr) -> sp.Expr:
    """A printed formula in the primary symbols, with the derived ``T2, T3`` inserted."""
    dur = gait.durations()
    return sp.sympify(to_primary(sp.sympify(expr))).subs({T2: dur[T2], T3: dur[T3]})


@dataclass(frozen=True)
class Comparison:
    """One printed-vs-derived pair; ``equal`` is computed, never typed in."""

    what: str
    printed: sp.Expr
    derived: sp.Expr
    expect_equal: bool = True  #: the register's claim; a test checks it against ``equal``

    @property
    def difference(self) -> sp.Expr:
        """``printed - derived`` in the primary symbols, cancelled.

        The reduced fraction (``wormsym.derive.calculus.cancel``, the expression
        ``sympy.cancel`` gives), so that it is ``0`` exactly when the two are identical
        rational functions.
        """
        diff = as_primary(self.printed) - as_primary(self.derived)
        pq = fraction_polys(diff)
        if pq is None:  # not a rational function of symbols
            return sp.cancel(sp.together(diff))
        return pq[0].as_expr() / pq[1].as_expr()

    @property
    def equal(self) -> bool:
        """Whether the two agree identically."""
        return self.difference == 0


@dataclass(frozen=True)
class Entry:
    """One register entry (see :mod:`wormsym.paper.register` for the statuses)."""

    label: str
    title: str
    status: str
    note: str = ""
    evidence: str = ""
    comparisons: tuple[Comparison, ...] = field(default_factory=tuple)
    section: str = ""


@dataclass(frozen=True)
class Derived:
    """The derived results the records compare with (each derivation run once)."""

    gait: gait.GaitResult
    boundary: boundary.BoundaryResult
    excursion: excursion.ExcursionResult
    performance: performance.PerformanceResult
    optimal: optimal.OptimalResult
    bounds: bounds.BoundsResult
    problem2: optimal.Problem2Result
    modes: dict


@cache
def derived() -> Derived:
    """Run the derivations the register needs."""
    return Derived(
        gait=gait.derive(),
        boundary=boundary.derive(),
        excursion=excursion.derive(),
        performance=performance.derive(),
        optimal=optimal.derive(),
        bounds=bounds.derive(),
        problem2=optimal.problem2(),
        modes=model.modes(),
    )


Side = Callable[[Derived], sp.Expr]


@dataclass(frozen=True)
class Check:
    """A printed-vs-derived pair of a record: two functions of :class:`Derived`."""

    what: str
    printed: Side
    derived: Side
    expect_equal: bool = True

    def build(self, d: Derived) -> Comparison:
        """The :class:`Comparison` of the two sides, evaluated on ``d``."""
        return Comparison(
            self.what, sp.sympify(self.printed(d)), sp.sympify(self.derived(d)), self.expect_equal
        )


@dataclass(frozen=True)
class Record:
    """The declarative form of an entry (data and prose only)."""

    label: str
    title: str
    status: str
    note: str = ""
    evidence: str = ""
    checks: tuple[Check, ...] = ()
    #: checks that need a loop (one per case, per bound): a function returning Checks
    more_checks: Callable[[Derived], tuple[Check, ...]] | None = None

    def build(self, d: Derived, section: str) -> Entry:
        """The :class:`Entry` of this record, its comparisons evaluated on ``d``."""
        checks = self.checks + (self.more_checks(d) if self.more_checks else ())
        return Entry(
            self.label,
            self.title,
            self.status,
            self.note,
            self.evidence,
            tuple(c.build(d) for c in checks),
            section,
        )


def paper_labels(source: str) -> list[str]:
    """All label names of a LaTeX source, in order."""
    return re.findall(r"\\label\{([^}]*)\}", source)


def find_paper() -> Path | None:
    """The paper's LaTeX source: ``$WORMSYM_PAPER``, else ``../shared/paper/*.txt``."""
    env = os.environ.get("WORMSYM_PAPER")
    if env:
        return Path(env)
    here = Path(__file__).resolve().parent.parent.parent.parent
    for cand in sorted((here.parent / "shared" / "paper").glob("*.txt")):
        return cand
    return None


def table(entries: tuple[Entry, ...], width: int = 100) -> str:
    """Entries as a plain-text table: label, status, and the note (wrapped)."""
    head = f"{'label':32s} {'status':14s} "
    rows = [head + "title / what differs", "-" * width]
    for en in entries:
        text = en.title + (f" -- {en.note}" if en.note else "")
        wrapped = textwrap.wrap(text, width - len(head)) or [""]
        rows.append(f"{en.label:32s} {en.status:14s} {wrapped[0]}")
        rows.extend(" " * len(head) + w for w in wrapped[1:])
    return "\n".join(rows)


def force_degree(expr: sp.Expr) -> sp.Expr:
    """The degree of homogeneity of ``expr`` under scaling every force by ``k``.

    ``0`` for a dimensionless group, ``1`` for a force: computed from the definition
    (``expr(k f) / expr(f) = k**n``), not typed in.
    """
    k = sp.Symbol("k", positive=True)
    e = to_primary(expr)
    ratio = cancel(e.subs({f_fw: k * f_fw, f_bw: k * f_bw, f_u: k * f_u}, simultaneous=True) / e)
    # homogeneous of degree n: the cancelled ratio is k**n (1 for n = 0), nothing else
    base, n = ratio.as_base_exp()
    assert not ratio.free_symbols - {k} and (ratio == 1 or (base == k and n.is_Integer)), ratio
    return sp.Integer(0) if ratio == 1 else sp.Integer(n)
