"""`trackride.sweep`: one row per run whose metrics equal, bit for bit, what `trackride run`
reports for that run's scenario; the same rows on all cores, through multiprocessing and on a
`dask.distributed.LocalCluster` with two workers; the rows of `trackride sweep`; errors naming
the spec's line and key; spec, runs and outcomes pickle."""

import itertools
import json
import multiprocessing
import pickle
import tomllib

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import trackride

BASE = {
    "duration": 1.5,
    "dt": 0.001,
    "output_rate": 200.0,
    "vehicle": {"preset": "m113"},
    "terrain": {"type": "iso8608", "class": "C"},
    "motion": {"speed_kmh": 10.0},
}
GRID = {"motion.speed_kmh": [10.0, 20.0, 30.0], "terrain.class": ["C", "D"], "seed": [1, 2]}

SPEC = """\
[grid]
"motion.speed_kmh" = [10.0, 20.0, 30.0]
"terrain.class" = ["C", "D"]
seed = [1, 2]

[scenario]
duration = 1.5
dt = 0.001
output_rate = 200.0

[scenario.vehicle]
preset = "m113"

[scenario.terrain]
type = "iso8608"
class = "C"

[scenario.motion]
speed_kmh = 10.0
"""


def flatten(value, prefix=""):
    """Every numeric leaf of a summary.json, named by its path joined with `.` (list items by
    index); booleans and strings are not metrics."""
    join = (lambda k: f"{prefix}.{k}") if prefix else str
    if isinstance(value, dict):
        return {k: v for key, item in value.items() for k, v in flatten(item, join(key)).items()}
    if isinstance(value, list):
        return {k: v for i, item in enumerate(value) for k, v in flatten(item, join(i)).items()}
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return {prefix: float(value)}
    return {}


def with_values(base, values):
    scenario = json.loads(json.dumps(base))
    for path, value in values.items():
        *tables, key = path.split(".")
        table = scenario
        for name in tables:
            table = table.setdefault(name, {})
        table[key] = value
    return scenario


@pytest.fixture(scope="module")
def cli_rows(cli, tmp_path_factory):
    """The grid's 12 scenarios run one by one with `trackride run` (first key slowest)."""
    rows = []
    folder = tmp_path_factory.mktemp("runs")
    for index, combo in enumerate(itertools.product(*GRID.values())):
        values = dict(zip(GRID, combo))
        path = folder / f"run{index}.toml"
        path.write_text(trackride.Scenario(with_values(BASE, values)).payload)
        out = cli("run", path, "--out", folder / f"out{index}")
        assert out.returncode == 0, out.stderr
        summary = json.loads((folder / f"out{index}" / "summary.json").read_text())
        rows.append({"run": index, **values, **flatten(summary), "error": None})
    return rows


@pytest.fixture(scope="module")
def local_table():
    return trackride.sweep(SPEC)


def assert_rows_equal(rows, expected):
    assert len(rows) == len(expected) == 12
    for got, want in zip(rows, expected):
        assert set(got) == set(want), set(got) ^ set(want)
        mismatched = [k for k in want if got[k] != want[k]]
        assert not mismatched, [(k, got[k], want[k]) for k in mismatched[:5]]


def test_rows_equal_trackride_run_on_each_scenario(local_table, cli_rows):
    assert isinstance(local_table, pa.Table)
    assert local_table.column_names[:4] == ["run", "motion.speed_kmh", "terrain.class", "seed"]
    assert local_table.column_names[-1] == "error"
    assert local_table.schema.field("seed").type == pa.int64()
    assert local_table.schema.field("terrain.class").type == pa.string()
    assert local_table.schema.field("comfort.absorbed_power_w").type == pa.float64()
    assert_rows_equal(local_table.to_pylist(), cli_rows)
    # the varied keys make a difference, so the equality is not of twelve copies of one run
    assert len({row["comfort.absorbed_power_w"] for row in cli_rows}) == 12


def test_rows_without_pyarrow_and_on_one_thread(local_table):
    rows = trackride.sweep(SPEC, table=False, jobs=1)
    assert isinstance(rows, list) and rows == local_table.to_pylist()


def test_a_dask_local_cluster_with_two_workers_gives_the_same_rows(local_table, cli_rows):
    distributed = pytest.importorskip("distributed")
    placed = {}
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2

        def on_the_cluster(f, runs):
            futures = client.map(f, runs)
            outcomes = client.gather(futures)
            placed.update(client.who_has(futures))
            return outcomes

        table = trackride.sweep(SPEC, map=on_the_cluster)
    # the runs were shipped to, and run on, both workers
    assert len(placed) == 12
    assert len({worker for workers in placed.values() for worker in workers}) == 2, placed
    assert table.equals(local_table)
    assert_rows_equal(table.to_pylist(), cli_rows)


def test_multiprocessing_ships_the_runs(local_table):
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        assert trackride.sweep(SPEC, map=pool.map).equals(local_table)


def test_outcomes_gathered_elsewhere_make_the_table(local_table):
    runs = trackride.sweep_runs(SPEC)
    assert [r.index for r in runs] == list(range(12))
    assert runs[5].values == {"motion.speed_kmh": 20.0, "terrain.class": "C", "seed": 2}
    outcomes = [pickle.loads(pickle.dumps(r)).run() for r in reversed(runs)]
    outcomes = [pickle.loads(pickle.dumps(o)) for o in outcomes]
    assert all(o.error is None and o.metrics for o in outcomes)
    assert trackride.sweep(SPEC, outcomes=outcomes).equals(local_table)
    spec = trackride.SweepSpec(SPEC)
    assert pickle.loads(pickle.dumps(spec)) == spec and len(spec) == 12
    assert spec.varied == list(GRID)


def test_a_spec_as_dicts_varies_its_keys_in_the_dicts_order():
    # GRID's keys are not in alphabetical order: the dict's order is the file's
    as_dicts = tomllib.loads(SPEC)
    assert list(as_dicts["grid"]) == list(GRID) != sorted(GRID)
    assert trackride.SweepSpec(as_dicts).varied == list(GRID)
    from_text = [r.values for r in trackride.sweep_runs(SPEC)]
    assert [r.values for r in trackride.sweep_runs(as_dicts)] == from_text
    # numpy arrays are the lists they hold, numpy integers integers
    grid = {"motion.speed_kmh": np.linspace(10.0, 30.0, 3), "terrain.class": np.array(["C", "D"]), "seed": np.arange(1, 3)}
    assert [r.values for r in trackride.sweep_runs({**as_dicts, "grid": grid})] == from_text


def test_the_rows_of_trackride_sweep(cli, tmp_path, local_table):
    if cli("sweep", "--help").returncode != 0:
        pytest.skip("this trackride has no sweep subcommand")
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    out = cli("sweep", spec, "--out", tmp_path / "out", "--quiet")
    assert out.returncode == 0, out.stderr
    cli_table = pq.read_table(tmp_path / "out" / "results.parquet")
    assert cli_table.column_names == local_table.column_names
    assert cli_table.to_pylist() == local_table.to_pylist()


def test_shards_together_are_the_whole_sweep_and_match_the_cli_shards(cli, tmp_path, local_table):
    whole = local_table.to_pylist()
    shards = [trackride.sweep(SPEC, shard=(i, 3), table=False) for i in (1, 2, 3)]
    assert [row["run"] for row in shards[1]] == [1, 4, 7, 10]
    assert sorted((row for rows in shards for row in rows), key=lambda r: r["run"]) == whole
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        assert trackride.sweep(SPEC, shard=(2, 3), map=pool.map, table=False) == shards[1]
    assert [r.index for r in trackride.sweep_runs(SPEC, shard=(3, 3))] == [2, 5, 8, 11]
    for bad in [(0, 3), (4, 3), (1, 0), "2/3"]:
        with pytest.raises(trackride.ScenarioError, match="shard"):
            trackride.sweep(SPEC, shard=bad)
    if cli("sweep", "--help").returncode == 0:
        spec = tmp_path / "spec.toml"
        spec.write_text(SPEC)
        out = cli("sweep", spec, "--out", tmp_path / "out", "--shard", "2/3", "--quiet")
        assert out.returncode == 0, out.stderr
        assert pq.read_table(tmp_path / "out" / "results-2-of-3.parquet").to_pylist() == shards[1]


def test_a_bad_key_path_names_the_spec_line_and_key(cli, tmp_path):
    bad = SPEC.replace('"motion.speed_kmh" =', '"motion.speed_kph" =')
    with pytest.raises(trackride.ScenarioError) as err:
        trackride.sweep(bad)
    assert str(err.value).startswith("<string>:2: [grid] motion.speed_kph"), str(err.value)
    # the same spec as dicts: the same message, without the line of TOML the user never wrote
    with pytest.raises(trackride.ScenarioError) as from_dict:
        trackride.sweep(tomllib.loads(bad))
    assert str(from_dict.value) == str(err.value).replace("<string>:2:", "<dict>:")
    if cli("sweep", "--help").returncode == 0:
        spec = tmp_path / "bad.toml"
        spec.write_text(bad)
        out = cli("sweep", spec, "--out", tmp_path / "out")
        assert out.returncode == 2
        assert out.stderr.strip() == "error: " + str(err.value).replace("<string>", str(spec))
    with pytest.raises(ValueError, match="seed"):
        trackride.sweep(SPEC.replace("seed = [1, 2]", "seed = [1, -2]"))
