"""Stored searches: the optimizer's search kept as text, keyed by the source and the inputs.

:func:`wormsym.optimize.core.optimize` is a search (seconds per point) followed by a
conclusion (milliseconds): the gait found is re-simulated exactly, measured at the
caller's scale, compared with the proved bound and checked for first-order optimality
(:func:`~wormsym.optimize.core.conclude`). A :class:`Store` keeps the search's outcome only:
the gaits' forces and start velocities, in the search's units, with the notes on how they
were found. Every number of an answer read from a store is computed again on the spot by
``conclude``, so it is the answer a live run gives, bit for bit; the store also keeps
the value the live run measured and refuses an entry that no longer reproduces it.

An entry is keyed by its inputs (the problem, its constants as exact floats, ``fast``,
``paper``; the search is bounded by counts, never the clock, so nothing else changes
its outcome) and the whole file by :func:`source_hash`, a SHA-256 of every file
of the packages the search runs (``wormsym.model``, ``simulate``, ``numeric`` and
``optimize``). A file written by other sources is not read: its entries are searched again
and the file rewritten for the current sources, so a change to the search can never be
answered by an old result. The file is JSON (no pickle), rewritten atomically after each
new search, and read only up to :data:`MAX_BYTES`.

The book's chapter "How good is the paper's gait?" reads its searches from the committed
``derivations/stored-searches.json``; ``tests/verbs/test_stored.py`` checks that the
committed file belongs to the current sources (``wormsym book`` refreshes it).
"""

from __future__ import annotations

import hashlib
import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from wormsym.model.params import ParameterError
from wormsym.optimize.core import OptimizeResult, Scale, Searched, conclude, search
from wormsym.optimize.problem import Gait, GaitKind, Problem, measure
from wormsym.verbs.outdir import write_file

__all__ = [
    "FORMAT",
    "MAX_BYTES",
    "PACKAGES",
    "VALUE_RTOL",
    "Store",
    "StoreError",
    "source_hash",
]

#: the first key of a store file
FORMAT = "wormsym stored searches 1"
#: the largest store file read (bytes)
MAX_BYTES = 16 * 2**20
#: the subpackages of ``wormsym`` whose files key a store (what the search runs)
PACKAGES = ("model", "simulate", "numeric", "optimize")
_PKG = Path(__file__).resolve().parents[1]
#: relative tolerance between a stored entry's value and the value concluded from it
VALUE_RTOL = 1e-12


class StoreError(ValueError):
    """A store file that cannot be read (too large, not JSON, not a store)."""


def source_hash(root: Path = _PKG) -> str:
    """SHA-256 of every file of :data:`PACKAGES` under ``root`` (the ``wormsym`` folder).

    Paths and contents, in sorted order; compiled files (``__pycache__``) are left out.
    """
    h = hashlib.sha256()
    for pkg in PACKAGES:
        for p in sorted((root / pkg).rglob("*")):
            if p.is_file() and "__pycache__" not in p.parts:
                h.update(p.relative_to(root).as_posix().encode() + b"\0")
                h.update(p.read_bytes() + b"\0")
    return h.hexdigest()


def _key(problem: Problem, fast: bool, paper: bool) -> str:
    c = problem.constants
    return json.dumps(
        {
            "problem": problem.problem,
            "excursion": problem.excursion,
            "constants": {k: float(getattr(c, k)).hex() for k in ("T", "f_bw", "f_fw", "f_u", "L")},
            "fast": bool(fast),
            "paper": bool(paper),
            # the cost only where it is not the net one: the keys stored before it stay valid
            **({} if problem.cost == "net" else {"cost": problem.cost}),
        },
        sort_keys=True,
    )


def _gait_out(g: Gait | None) -> dict | None:
    if g is None:
        return None
    return {
        "segments": [[float(a), float(b)] for a, b in g.segments],
        "state0": [float(g.state0[0]), float(g.state0[1])],
        "source": g.source,
        "strokes": int(g.strokes),
        "kind": g.kind.value,
    }


def _gait_in(d: dict | None, sp: Problem) -> Gait | None:
    if d is None:
        return None
    g = Gait(
        [[float(a), float(b)] for a, b in d["segments"]],
        (float(d["state0"][0]), float(d["state0"][1])),
        str(d["source"]),
        strokes=int(d["strokes"]),
        kind=GaitKind(d.get("kind", GaitKind.GIVEN.value)),
    )
    return measure(g, sp)  # as the search measured it, in its units


@dataclass
class Store:
    """A file of stored searches (see the module's text).

    Parameters
    ----------
    path : path-like
        The JSON file; need not exist (it is written on the first new search).
    progress : bool
        One line on stderr for each search run (not read from the file).

    Attributes
    ----------
    reused, searched : int
        Answers concluded from stored searches, and searches run, so far.
    """

    path: Path
    progress: bool = False
    reused: int = 0
    searched: int = 0
    _entries: dict = field(default_factory=dict, repr=False)
    _source: str = field(default="", repr=False)

    def __post_init__(self) -> None:
        self.path = Path(self.path)
        self._source = source_hash()
        self._entries = self._read()

    def _read(self) -> dict:
        try:
            size = self.path.stat().st_size
        except FileNotFoundError:
            return {}
        if size > MAX_BYTES:
            raise StoreError(f"{self.path}: {size} bytes, more than a store's {MAX_BYTES}")
        try:
            data = json.loads(self.path.read_text(encoding="utf-8"))
        except (UnicodeDecodeError, ValueError) as exc:
            raise StoreError(f"{self.path}: not a JSON store of searches ({exc})") from None
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise StoreError(f"{self.path}: not a store of searches (format {FORMAT!r})")
        if data.get("source") != self._source:
            return {}  # written by other sources: searched again
        entries = data.get("entries")
        if not isinstance(entries, list):
            raise StoreError(f"{self.path}: 'entries' is not a list")
        return {e["key"]: e for e in entries if isinstance(e, dict) and "key" in e}

    @property
    def current(self) -> bool:
        """The file exists and belongs to the current sources (:func:`source_hash`)."""
        try:
            data = json.loads(self.path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return False
        return isinstance(data, dict) and data.get("source") == self._source

    def __len__(self) -> int:
        return len(self._entries)

    def optimize(
        self,
        problem: Problem,
        *,
        fast: bool = False,
        paper: bool = True,
    ) -> OptimizeResult:
        """:func:`wormsym.optimize.core.optimize`, with its search read from the store.

        A stored search is concluded again (exact re-simulation, bound, check); if that
        fails or no longer gives the stored value (relative :data:`VALUE_RTOL`), or the
        entry is missing, the search runs (saying so on stderr where an entry was refused)
        and the file is rewritten. A stored failure (no
        admissible gait) raises the same :class:`~wormsym.model.params.ParameterError`.
        """
        key = _key(problem, fast, paper)
        e = self._entries.get(key)
        if e is not None:
            res = self._conclude(problem, e)
            if res is not None:
                self.reused += 1
                return res
        t0 = time.perf_counter()
        try:  # a failure (no admissible gait, L out of reach) is stored too
            found = search(problem, fast=fast, paper=paper)
            res = conclude(problem, found, started=t0)
        except ParameterError as exc:
            self._add(key, {"error": str(exc)})
            self.searched += 1
            raise
        self._add(
            key,
            {
                "best": _gait_out(found.best),
                "paper_class": _gait_out(found.paper_class),
                "paper_class_reason": found.paper_class_reason,
                "method": list(found.method),
                "value": res.value,
            },
        )
        self.searched += 1
        if self.progress:
            print(
                f"stored search: {problem.problem} {problem.excursion} at "
                f"{problem.constants} searched in {time.perf_counter() - t0:.1f} s",
                file=sys.stderr,
            )
        return res

    def _conclude(self, problem: Problem, e: dict) -> OptimizeResult | None:
        if "error" in e:
            raise ParameterError(str(e["error"]))
        sp = Scale.of(problem).problem(problem)
        t0 = time.perf_counter()
        found = Searched(
            _gait_in(e["best"], sp),
            _gait_in(e["paper_class"], sp),
            e["paper_class_reason"],
            tuple(str(m) for m in e["method"]),
        )
        try:
            res = conclude(problem, found, started=t0)
        except (RuntimeError, ParameterError) as exc:  # e.g. a gait that is not periodic
            why = str(exc)
        else:
            if math.isclose(res.value, float(e["value"]), rel_tol=VALUE_RTOL, abs_tol=0.0):
                return res
            why = f"value {res.value!r} concluded, {e['value']!r} stored"
        print(f"stored search: {self.path.name}: {why}; searching again", file=sys.stderr)
        return None

    def _add(self, key: str, entry: dict) -> None:
        self._entries[key] = {"key": key, **entry}
        data = {
            "format": FORMAT,
            "source": self._source,
            "entries": [self._entries[k] for k in sorted(self._entries)],
        }
        text = json.dumps(data, indent=1, sort_keys=True) + "\n"
        self.path.parent.mkdir(parents=True, exist_ok=True)
        write_file(self.path, text, "the stored searches")
