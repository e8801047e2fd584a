"""The table of a sweep: its rows as CSV or Parquet, and its identity.

A table (``.csv``, or ``.parquet`` with pyarrow) holds one row a point: its inputs, every
``--json`` key of the verb, ``status`` and ``error`` (:func:`write_table`, all or nothing
through the one writer, :class:`wormsym.verbs.outdir.OutputTransaction`). Its identity
(:func:`identity`: the verb, the wormsym version, the route, the constants and every other
option) is the CSV table's sidecar ``FILE.csv.sweep.json`` or the Parquet table's schema
metadata; a sweep resumes only a table of the same identity (:func:`identity_difference`
says what differs).
"""

from __future__ import annotations

import csv
import dataclasses
import json
import os
from collections.abc import Sequence
from fractions import Fraction

import wormsym
from wormsym.model.params import CONSTANT_NAMES
from wormsym.verbs.outdir import OutputTransaction
from wormsym.verbs.sweep_plan import ERROR, NUMERIC, STATUS, Plan, Verb, _open_regular, input_key

#: the sidecar of a CSV table: its identity (a Parquet table keeps it in its schema metadata)
SIDECAR = ".sweep.json"
#: the key of a Parquet table's identity in its schema metadata
META_KEY = b"wormsym.sweep"
#: the identity format (a table of another format is refused). 2: the routes renamed
#: (``--route rational|double|ivp``; the two-block default ``exact`` is ``double``)
IDENTITY_FORMAT = "wormsym-sweep/2"


def _version() -> str:
    return str(wormsym.__version__)


def _norm(dest: str, value: object, numeric: Sequence[str]) -> object:
    """A namespace value in canonical, JSON-able form (numbers as the nearest double)."""
    if value is None or isinstance(value, bool):
        return value
    if isinstance(value, int | float | Fraction):
        return repr(float(value))
    if isinstance(value, str):
        return input_key(dest, value) if dest in numeric else value
    if isinstance(value, list | tuple):
        return [_norm(dest, v, numeric) for v in value]
    return str(value)


def identity(plan_: Plan) -> dict[str, object]:
    """What makes the table: verb, route, constants, the other options, grid, version.

    The verb's request at the first point, without the options the grid varies (their
    values may change from one run to the next: the rows of both grids are kept), in
    canonical form: ``1/10`` and ``0.1`` one number, and an option left at its default is
    that default.
    """
    verb = plan_.verb
    numeric = NUMERIC[verb.name]
    constants: dict[str, object] = {}
    options: dict[str, object] = {}
    route = None
    if len(plan_.points):
        first = dict(plan_.points[0].inputs)
        for f in dataclasses.fields(verb.request):  # type: ignore[arg-type]
            d = f.name
            if d in plan_.grid:
                continue
            v = first[d] if d in first else getattr(verb.request, d)
            v = _norm(d, v, numeric)
            if d == "route":
                route = v
            elif d in CONSTANT_NAMES:
                constants[d] = v
            else:
                options[d] = v
    return {
        "format": IDENTITY_FORMAT,
        "verb": verb.name,
        "wormsym": _version(),
        "route": route,
        "constants": constants,
        "options": options,
        "grid": list(plan_.grid),
        "columns": list(plan_.columns),
    }


def read_identity(path: str, fmt: str) -> dict | None:
    """The identity of an existing table (None: it has none, an older version made it)."""
    if fmt == "parquet":
        import pyarrow.parquet as pq

        meta = pq.read_schema(path).metadata or {}
        text = meta.get(META_KEY)
        if text is None:
            return None
    else:
        side = path + SIDECAR
        if not os.path.exists(side):
            return None
        with _open_regular(side, "--out") as fh:
            text = fh.read(1 << 20)
    try:
        ident = json.loads(text)
    except (ValueError, UnicodeDecodeError):
        return {}
    return ident if isinstance(ident, dict) else {}


def _option_text(verb: Verb, dest: str, value: object) -> str:
    opt = verb.option(dest)
    if value is True:
        return opt
    if value is False or value is None:
        return f"no {opt}"
    if isinstance(value, list):
        return f"{opt} {' '.join(map(str, value))}"
    return f"{opt} {value}"


def identity_difference(verb: Verb, old: dict | None, new: dict) -> str | None:
    """The first difference between two identities, as ``was made X, not Y``; None: equal."""
    if old is None:
        return "was made by an older wormsym (it has no sweep identity)"
    if old.get("format") != new["format"]:
        return f"is not a {new['format']} table (its identity is {old.get('format')!r})"
    if old.get("verb") != new["verb"]:
        return f"was made by {old.get('verb')!r}, not {new['verb']!r}"
    if old.get("wormsym") != new["wormsym"]:
        return f"was made by wormsym {old.get('wormsym')}, not {new['wormsym']}"
    if old.get("route") != new["route"]:
        return (
            f"was made with {_option_text(verb, 'route', old.get('route'))}, "
            f"not {_option_text(verb, 'route', new['route'])}"
        )
    if list(old.get("grid") or []) != new["grid"]:
        return (
            f"was made with a grid over ({', '.join(map(str, old.get('grid') or []))}), "
            f"not ({', '.join(new['grid'])})"
        )
    for field in ("constants", "options"):
        a, b = old.get(field) or {}, new[field]
        for d in dict.fromkeys([*b, *a]):  # type: ignore[list-item]
            if a.get(d) != b.get(d):  # type: ignore[union-attr]
                return (
                    f"was made with {_option_text(verb, d, a.get(d))}, "  # type: ignore[union-attr]
                    f"not {_option_text(verb, d, b.get(d))}"
                )
    for field, what in (("columns", "the inputs"),):
        if list(old.get(field) or []) != new[field]:
            return (
                f"was made with {what} ({', '.join(map(str, old.get(field) or []))}), "
                f"not ({', '.join(new[field])})"
            )
    return None


def _cell(v: object) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _decode(text: str) -> object:
    if text == "":
        return None
    if text in ("true", "false"):
        return text == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def read_table(path: str, fmt: str, inputs: Sequence[str]) -> tuple[list[str], list[dict]]:
    """The columns and rows of an existing sweep table (inputs kept as text)."""
    if fmt == "parquet":
        import pyarrow.parquet as pq

        table = pq.read_table(path)
        cols = list(table.column_names)
        rows = []
        for r in table.to_pylist():
            row = {}
            for k, v in r.items():
                if k in inputs:
                    row[k] = None if v is None else (repr(v) if isinstance(v, float) else _cell(v))
                else:
                    row[k] = v
            rows.append(row)
        return cols, rows
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.reader(fh)
        header = next(reader, None)
        if header is None:
            return [], []
        rows = []
        for r in reader:
            if len(r) != len(header):
                raise ValueError(f"a row of {len(r)} cells under {len(header)} columns")
            rows.append(
                {
                    k: (c if k in inputs or k in (STATUS, ERROR) else _decode(c))
                    for k, c in zip(header, r, strict=True)
                }
            )
        return header, rows


def _columns(inputs: Sequence[str], rows: Sequence[dict]) -> list[str]:
    """Inputs, then every other key in order of first appearance, then status, error."""
    seen: dict[str, None] = {}
    for r in rows:
        for k in r:
            if k not in inputs and k not in (STATUS, ERROR):
                seen.setdefault(k)
    return [*inputs, *seen, STATUS, ERROR]


def _arrow_column(values: list[object], numeric_input: bool):
    import pyarrow as pa

    if numeric_input:
        return pa.array(
            [None if v is None else float(Fraction(str(v))) for v in values], pa.float64()
        )
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return pa.array(values, pa.bool_())
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return pa.array(values, pa.int64())
    if present and all(isinstance(v, int | float) and not isinstance(v, bool) for v in present):
        return pa.array([None if v is None else float(v) for v in values], pa.float64())
    return pa.array([None if v is None else _cell(v) for v in values], pa.string())


def write_table(
    path: str, fmt: str, plan_: Plan, rows: Sequence[dict], ident: dict | None = None
) -> None:
    """Write the rows and the identity, all or nothing (the one writer).

    The identity (:func:`identity`) is the Parquet table's schema metadata, or the CSV
    table's sidecar ``FILE.csv.sweep.json``, renamed into place before the table in one
    :class:`~wormsym.verbs.outdir.OutputTransaction`.
    """
    ident = identity(plan_) if ident is None else ident
    meta = json.dumps(ident, sort_keys=True)
    cols = _columns(plan_.columns, rows)
    numeric = set(NUMERIC[plan_.verb.name])

    def write(tmp: str) -> None:
        if fmt == "parquet":
            import pyarrow as pa
            import pyarrow.parquet as pq

            arrays = [
                _arrow_column([r.get(c) for r in rows], c in plan_.columns and c in numeric)
                for c in cols
            ]
            table = pa.Table.from_arrays(arrays, names=cols)
            pq.write_table(table.replace_schema_metadata({META_KEY: meta.encode()}), tmp)
            return
        with open(tmp, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(cols)
            for r in rows:
                w.writerow([_cell(r.get(c)) for c in cols])

    with OutputTransaction(what="--out") as tx:
        if fmt != "parquet":
            tx.write(path + SIDECAR, meta + "\n")
        tx.write(path, write)
