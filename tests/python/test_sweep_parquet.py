"""results.parquet of `trackride sweep` against its results.csv, read by pyarrow and the csv module.

The two files hold one table (docs/scaling.md): the same columns in the same order, `run` as
int64, the varied keys typed by their values, every metric as float64 with nulls where a run
failed, `error` as text. The CSV prints every number in its shortest round-trip form, so parsing it
gives back the exact doubles; empty cells are the Parquet file's nulls.
"""

import csv
import subprocess

import pytest

from conftest import REPO as ROOT
from conftest import trackride_binary as binary

pq = pytest.importorskip("pyarrow.parquet")


SPEC = """
[scenario]
duration = 0.5
output_rate = 250.0
[scenario.vehicle]
preset = "m113"
[scenario.terrain]
type = "iso8608"
class = "C"
[[scenario.events]]
type = "blast"
at = 0.1
impulse = 1000.0
point = [0.0, 1.5, 0.0]

[grid]
"motion.speed_kmh" = [10, 25.5]
"events.0.impulse" = [1000.0, 1e6]
seed = [1, 2]
"""


def test_the_parquet_table_is_the_csv_table(tmp_path):
    (tmp_path / "spec.toml").write_text(SPEC)
    out = subprocess.run(
        [binary(), "sweep", "spec.toml", "--out", "o", "--quiet"], cwd=tmp_path, capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    table = pq.read_table(tmp_path / "o/results.parquet")
    with open(tmp_path / "o/results.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    assert table.column_names == header
    assert table.num_rows == len(rows) == 8
    assert str(table.schema.field("run").type) == "int64"
    assert str(table.schema.field("seed").type) == "int64"
    assert str(table.schema.field("motion.speed_kmh").type) == "double"
    assert str(table.schema.field("error").type) == "string"
    for j, name in enumerate(header):
        values = table.column(name).to_pylist()
        for i, v in enumerate(values):
            cell = rows[i][j]
            if v is None:
                assert cell == "", (name, i, cell)
            elif isinstance(v, str):
                assert cell == v, (name, i)
            else:
                assert float(cell) == v, (name, i, cell, v)
    # the 1e6 N·s side blast throws the vehicle: those runs fail, with their errors, and no metrics
    errors = table.column("error").to_pylist()
    impulses = table.column("events.0.impulse").to_pylist()
    assert [e is not None for e in errors] == [x > 1e5 for x in impulses]
    assert all(e.startswith("simulation failed at t = 0.1") for e in errors if e)
    absorbed = table.column("comfort.absorbed_power_w").to_pylist() if "comfort.absorbed_power_w" in header else None
    rms = table.column("seat.driver_az.rms").to_pylist()
    assert [r is None for r in rms] == [e is not None for e in errors]
    assert absorbed is None or [a is None for a in absorbed] == [e is not None for e in errors]
