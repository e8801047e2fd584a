"""A sweep's table and its identity (wormsym.verbs.sweep_table)."""

import json
from pathlib import Path

import pytest

from tests.sweeps import FIXED, GRID, SIM_ARGV, run_sweep, table_name
from wormsym.app.cli import main, sweep_plan
from wormsym.verbs import sweep, sweep_table


def test_parquet_table_resumes(tmp_path):
    pytest.importorskip("pyarrow", reason="pyarrow is not installed (pip install pyarrow)")
    import pyarrow.parquet as pq

    out = run_sweep(tmp_path, "s.parquet", "--workers", "1")
    t = pq.read_table(out)
    assert t.num_rows == 20 and str(t.schema.field("L").type) == "double"
    assert t.column("status").to_pylist() == ["ok"] * 20
    counts = sweep.sweep(sweep_plan("evaluate", [*FIXED, *GRID]), str(out), backend="serial")
    assert counts["skipped"] == 20 and pq.read_table(out).equals(t)


@pytest.mark.parametrize("fmt", ["csv", "parquet"])
def test_a_table_of_another_version_or_without_identity_is_refused(
    tmp_path, capsys, monkeypatch, fmt
):
    out = tmp_path / table_name(fmt)
    argv = ["sweep", "evaluate", *SIM_ARGV, "--workers", "1", "--quiet", "--out", str(out)]
    assert main(argv) == 0
    monkeypatch.setattr(sweep_table, "_version", lambda: "0.0.0+other")
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "was made by wormsym " in err and "not 0.0.0+other" in err, err
    monkeypatch.undo()
    # the table alone (an older wormsym's): no identity, refused
    if fmt == "csv":
        Path(str(out) + sweep_table.SIDECAR).unlink()
    else:
        import pyarrow.parquet as pq

        pq.write_table(pq.read_table(out).replace_schema_metadata(None), out)
    assert main(argv) == 2
    assert "an older wormsym (it has no sweep identity)" in capsys.readouterr().err


def test_a_table_made_before_the_route_renames_is_refused(tmp_path, capsys):
    """Format 1 tables said --route exact for what is --route double now: not resumed."""
    assert sweep_table.IDENTITY_FORMAT == "wormsym-sweep/2"
    out = tmp_path / "t.csv"
    argv = ["sweep", "simulate", *SIM_ARGV, "--workers", "1", "--quiet", "--out", str(out)]
    assert main(argv) == 0
    side = Path(str(out) + sweep_table.SIDECAR)
    ident = json.loads(side.read_text())
    assert ident["format"] == "wormsym-sweep/2" and ident["route"] == "double"
    side.write_text(json.dumps({**ident, "format": "wormsym-sweep/1", "route": "exact"}))
    before = out.read_bytes()
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is not a wormsym-sweep/2 table" in err, err
    assert "'wormsym-sweep/1'" in err and out.read_bytes() == before


def test_the_identity_is_canonical(tmp_path):
    """--exact is --arithmetic rational, 1/10 is 0.1, an option at its default is that default."""
    a = sweep_table.identity(sweep_plan("evaluate", [*SIM_ARGV, "--exact"]))
    b = sweep_table.identity(sweep_plan("evaluate", [*SIM_ARGV[:4], "--f-fw", "0.1", *SIM_ARGV[6:],
                                             "--arithmetic", "rational"]))  # fmt: skip
    assert a == b and a["verb"] == "evaluate" and a["options"]["arithmetic"] == "rational"
    assert a["constants"]["f_fw"] == "0.1" and "L" not in a["constants"]
    assert a["grid"] == ["L"] and "Tmin" in a["options"]
    out = tmp_path / "t.csv"
    p = sweep_plan("evaluate", SIM_ARGV)
    sweep.sweep(p, str(out), backend="serial")
    assert json.loads(Path(str(out) + sweep_table.SIDECAR).read_text()) == sweep_table.identity(p)
