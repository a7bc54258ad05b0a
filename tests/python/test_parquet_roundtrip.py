"""timeseries.parquet against timeseries.csv of the same scenario, read by pyarrow and NumPy alone.

`trackride run --format parquet` writes the same rows as the CSV (docs/outputs.md). The CSV prints
every number in its shortest round-trip form, so NumPy's parser gives back the exact doubles the run
produced; the Parquet file stores those doubles as they are. So the two must agree value for value,
column by column, with no tolerance. The one spelling the CSV merges is the sign of zero (it
prints -0.0 as `0`), which `==` also treats as equal.

Skipped while the binary has no `run --format` flag.
"""

import subprocess

import numpy as np
import pytest

from conftest import REPO as ROOT
from conftest import trackride_binary as binary

pq = pytest.importorskip("pyarrow.parquet")
pa = pytest.importorskip("pyarrow")


def trackride(*args):
    out = subprocess.run([binary(), *args], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout


@pytest.fixture(scope="module")
def parquet_format():
    """Skips unless `trackride run` takes `--format csv|parquet`."""
    if "--format" not in trackride("run", "--help"):
        pytest.skip("this trackride has no `run --format` yet")


def read_csv(path):
    with open(path, encoding="utf-8") as f:
        header = f.readline().rstrip("\n").split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, dtype=np.float64, ndmin=2)
    return header, data


@pytest.mark.usefixtures("parquet_format")
def test_bump_timeseries_parquet_equals_csv(tmp_path):
    scenario = str(ROOT / "examples/bump.toml")
    parquet_dir, csv_dir = tmp_path / "parquet", tmp_path / "csv"
    trackride("run", scenario, "--quiet", "--format", "parquet", "--out", str(parquet_dir))
    trackride("run", scenario, "--quiet", "--format", "csv", "--out", str(csv_dir))

    table = pq.read_table(parquet_dir / "timeseries.parquet")
    header, data = read_csv(csv_dir / "timeseries.csv")

    assert table.column_names == header
    assert table.num_rows == data.shape[0]
    # 15 s at 500 rows a second, plus the row at t = 0.
    assert table.num_rows == 15 * 500 + 1
    for j, name in enumerate(header):
        column = table.column(name)
        assert column.type == pa.float64(), name
        assert column.null_count == 0, name
        values = column.to_numpy()
        assert not np.isnan(values).any(), name
        mismatch = np.flatnonzero(values != data[:, j])
        assert mismatch.size == 0, (
            f"{name}: row {mismatch[0]} is {values[mismatch[0]]!r} in Parquet, {data[mismatch[0], j]!r} in CSV"
            if mismatch.size
            else name
        )


@pytest.mark.usefixtures("parquet_format")
def test_parquet_run_leaves_no_temporary_files(tmp_path):
    out = tmp_path / "run"
    trackride("run", str(ROOT / "examples/bump.toml"), "--quiet", "--format", "parquet", "--out", str(out))
    assert (out / "timeseries.parquet").is_file()
    assert not [p.name for p in out.iterdir() if p.name.endswith(".tmp")]
