"""The equation register: every display and condition of the paper, printed vs derived.

Each :class:`Entry` records the paper's printed formula (from :mod:`wormsym.paper.printed`),
the derived one, and a status:

``agrees``
    the printed form equals the derived form (a symbolic identity, checked by
    ``cancel`` in the primary symbols);
``erratum``
    the printed form differs, or a printed statement is false or incomplete; ``note``
    says what differs and ``evidence`` names the independent check (a test) that
    settles which one is right;
``definition``
    the display defines a quantity or states the model (nothing to derive);
``not a formula``
    a figure or a table label.

Printed formulas that use ``T2, T3`` as symbols are compared with the derived
durations inserted (the paper's later formulas use the correct ``T2``; its printed
``eqn_T2`` is a separate erratum). Displays and conditions without a label in the
source are registered under ``unlabelled:...`` keys.

Extensions. Results beyond the paper (two unequal blocks, the block wave of N blocks)
are not entries of the paper's register: :func:`extensions` lists them with status
``extension`` (each with the paper label it reduces to, if any, and its evidence), so that
nothing derived beyond the paper is mistaken for an erratum.

Layout: one module per paper section holds the records (data and prose only:
:mod:`~wormsym.paper.register.notation`, :mod:`~wormsym.paper.register.modeling`,
:mod:`~wormsym.paper.register.indices`, :mod:`~wormsym.paper.register.step1` ...
:mod:`~wormsym.paper.register.step5`, :mod:`~wormsym.paper.register.simulations`);
:mod:`~wormsym.paper.register.core` holds the record types and the comparison logic.
"""

from __future__ import annotations

from collections import Counter
from functools import cache

from wormsym.derive import extensions as ext
from wormsym.derive import wave
from wormsym.paper.register import (
    indices,
    modeling,
    notation,
    simulations,
    step1,
    step2,
    step3,
    step4,
    step5,
)
from wormsym.paper.register.core import (
    STATUSES,
    Check,
    Comparison,
    Entry,
    Record,
    as_primary,
    derived,
    find_paper,
    paper_labels,
)
from wormsym.paper.register.core import table as _table

#: the section modules, in the paper's order
SECTIONS = (notation, modeling, indices, step1, step2, step3, step4, step5, simulations)

#: every label of the paper's source, in order (the test suite checks this list against
#: the source itself, ``../shared/paper/*.txt`` or ``$WORMSYM_PAPER``)
PAPER_LABELS = (
    "fig_model eqn_dyn eqn_friction table_example tbl_cases eqn_cases_v eqn_cases_u "
    "eqn_cases_d fig_first_case fig_second_case fig_sim eqn_actuator eqn_T2 eqn_T3 eqn_X_P "
    "eqn_V_T eqn_P_U eqn_H eqn_G eqn_I eqn_H_bound eqn_G_bound eqn_I_bound eqn_H_bound_final "
    "eqn_G_bound_final eqn_I_bound_final eqn_excursion_compute eqn_excursion_compute_final "
    "eqn_excursion_compute_final_L eqn_G_internal eqn_V_final eqn_work eqn_work_final_L "
    "eqn_G_ham eqn_optimal_G eqn_bound_final_u eqn_bound_final_v eqn_bound_final_Tmin "
    "eqn_bound_final_T1 eqn_bound_final_eta fig_sim_P_U fig_opt_f fig_sim_x"
).split()


@cache
def entries() -> tuple[Entry, ...]:
    """Build the register (runs the derivations once), section by section."""
    d = derived()
    return tuple(rec.build(d, mod.SECTION) for mod in SECTIONS for rec in mod.RECORDS)


def by_label() -> dict[str, Entry]:
    """The register as ``{label: entry}``."""
    return {en.label: en for en in entries()}


@cache
def extensions() -> tuple:
    """The extension records (status ``extension``): unequal blocks, then the block wave.

    Returns
    -------
    tuple of wormsym.derive.extensions.Extension
        From :func:`wormsym.derive.extensions.entries` and
        :func:`wormsym.derive.wave.entries`.
    """
    return ext.entries() + wave.entries()


def counts() -> dict[str, int]:
    """``{status: number of entries}`` for every status, in :data:`STATUSES` order."""
    c = Counter(e.status for e in entries())
    return {s: c[s] for s in STATUSES}


def table(width: int = 100) -> str:
    """The register as a plain-text table: label, status, and the note (wrapped)."""
    return _table(entries(), width)


__all__ = [
    "extensions",
    "PAPER_LABELS",
    "SECTIONS",
    "STATUSES",
    "Check",
    "Comparison",
    "Entry",
    "Record",
    "as_primary",
    "by_label",
    "counts",
    "entries",
    "find_paper",
    "paper_labels",
    "table",
]
