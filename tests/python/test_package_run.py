"""`trackride.run` reports what `trackride run` writes (summary.json and timeseries.csv, bit for
bit) for a scenario given as a path, TOML text or a dict; bad input raises the CLI's message;
scenarios and results pickle; the GIL is released while the model runs, and Ctrl-C stops it."""

import csv
import json
import os
import pickle
import re
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import trackride
from conftest import REPO

SCENARIO = """\
duration = 4.0
dt = 0.001
output_rate = 100.0
seed = 7

[vehicle]
preset = "m113"

[terrain]
type = "iso8608"
class = "C"

[[terrain.obstacles]]
type = "half_round"
at = 15.0
radius = 0.15

[motion]
speed_kmh = 25.0
"""


def cli_run(cli, scenario_path, out_dir):
    out = cli("run", scenario_path, "--out", out_dir)
    assert out.returncode == 0, out.stderr
    summary = json.loads((Path(out_dir) / "summary.json").read_text())
    with open(Path(out_dir) / "timeseries.csv") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = {name: np.array([float(r[j]) for r in body]) for j, name in enumerate(header)}
    return summary, columns


@pytest.fixture(scope="module")
def scenario_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("scenario") / "bump.toml"
    path.write_text(SCENARIO)
    return path


def test_run_equals_the_cli_bit_for_bit(cli, tmp_path, scenario_file):
    summary, columns = cli_run(cli, scenario_file, tmp_path / "out")
    result = trackride.run(scenario_file)
    assert result.summary == summary
    assert list(result.timeseries) == list(columns)
    for name, values in columns.items():
        got = result.timeseries[name]
        assert got.dtype == np.float64 and got.shape == values.shape, name
        assert np.array_equal(got, values), name
    assert len(result.timeseries["t"]) == 401  # 4 s at 100 rows a second, and t = 0


# SCENARIO as the dict of tables the TOML holds
SCENARIO_DICT = {
    "duration": 4.0,
    "dt": 0.001,
    "output_rate": 100.0,
    "seed": 7,
    "vehicle": {"preset": "m113"},
    "terrain": {
        "type": "iso8608",
        "class": "C",
        "obstacles": [{"type": "half_round", "at": 15.0, "radius": 0.15}],
    },
    "motion": {"speed_kmh": 25.0},
}


def test_a_path_text_and_dict_give_the_same_run(scenario_file):
    from_file = trackride.run(str(scenario_file), timeseries=False)
    assert from_file.timeseries == {}
    from_text = trackride.run(SCENARIO, timeseries=False)
    from_dict = trackride.run(SCENARIO_DICT, timeseries=False)
    # summary.json names its scenario file; everything else is the same
    assert from_file.summary.pop("scenario_file") == str(scenario_file)
    assert from_text.summary.pop("scenario_file") == "<string>"
    assert from_dict.summary.pop("scenario_file") == "<dict>"
    assert from_text.summary == from_file.summary
    assert from_dict.summary == from_file.summary
    # numpy numbers are the numbers they hold: an integer seed, float times
    numpy_values = {**SCENARIO_DICT, "seed": np.int64(7), "duration": np.float32(4.0), "dt": np.float64(0.001)}
    assert trackride.run(numpy_values, timeseries=False).summary == {**from_dict.summary, "scenario_file": "<dict>"}
    # and another scenario gives another summary, so equality means something
    faster = dict(SCENARIO_DICT, motion={"speed_kmh": 35.0})
    faster = trackride.run(faster, timeseries=False).summary
    assert faster.pop("scenario_file") == "<dict>" and faster != from_file.summary


def test_a_path_in_a_dict_is_its_text():
    crg = REPO / "crates/terrain/tests/data/crg/handmade_circle.crg"
    road = {"duration": 2.0, "output_rate": 50.0, "vehicle": {"preset": "m113"}, "motion": {"speed_kmh": 18.0}}
    on = [{**road, "terrain": {"type": "crg", "path": path}} for path in (crg, str(crg))]
    from_path, from_text = (trackride.run(scenario, timeseries=False).summary for scenario in on)
    assert from_path == from_text and from_path["seat"]["driver_ay"]["std"] > 0.0  # it steers round the circle


def test_bad_input_names_the_key(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(SCENARIO.replace("speed_kmh = 25.0", "speed_kmh = 25.0\nsped = 3"))
    out = cli("run", bad, "--out", tmp_path / "o", "--check")
    assert out.returncode == 2
    message = out.stderr.strip().removeprefix("error: ")
    with pytest.raises(trackride.ScenarioError) as err:
        trackride.run(bad)
    assert str(err.value) == message
    assert "sped" in str(err.value) and "[motion]" in str(err.value)
    # the same scenario as text and as a dict: named <string> / <dict>, the key still named
    with pytest.raises(trackride.ScenarioError) as err:
        trackride.run(bad.read_text())
    assert str(err.value).startswith("<string>:") and "sped" in str(err.value)
    # a dict has no lines: the message is the file's without its line number
    with pytest.raises(trackride.ScenarioError) as err:
        trackride.run({"duration": 2.0, "motion": {"speed_kmh": 10.0, "sped": 3}})
    assert str(err.value) == re.sub(r"^.*?:\d+: ", "<dict>: ", message)
    with pytest.raises(trackride.ScenarioError) as err:
        trackride.run({**SCENARIO_DICT, "motion": {"speed_kmh": -15.0}})
    assert str(err.value) == "<dict>: [motion] speed_kmh: must not be negative, got -15"
    with pytest.raises(ValueError, match="cannot read"):
        trackride.run(tmp_path / "missing.toml")
    with pytest.raises(trackride.ScenarioError, match="motion.speed_kmh: None"):
        trackride.run({"motion": {"speed_kmh": None}})
    with pytest.raises(TypeError):
        trackride.run(3.5)


def test_scenarios_and_results_pickle(scenario_file):
    scenario = trackride.Scenario(scenario_file)
    back = pickle.loads(pickle.dumps(scenario))
    assert back == scenario
    result = back.run()
    copy = pickle.loads(pickle.dumps(result))
    assert copy.summary == result.summary
    assert all(np.array_equal(copy.timeseries[k], v) for k, v in result.timeseries.items())
    text = trackride.Scenario(SCENARIO)
    again = pickle.loads(pickle.dumps(text)).run(timeseries=False).summary
    assert again.pop("scenario_file") == "<string>" and result.summary.pop("scenario_file") == str(scenario_file)
    assert again == result.summary


def test_the_gil_is_released_while_the_model_runs(scenario_file):
    long = trackride.Scenario(SCENARIO.replace("duration = 4.0", "duration = 120.0"))
    done = {}

    def work():
        start = time.perf_counter()
        long.run(timeseries=False)
        done["seconds"] = time.perf_counter() - start

    thread = threading.Thread(target=work)
    thread.start()
    # While the run goes on, this thread keeps running Python: the longest pause between two of
    # its iterations stays far below the run's length (with the GIL held it would be all of it).
    last, longest = time.perf_counter(), 0.0
    while thread.is_alive():
        now = time.perf_counter()
        longest, last = max(longest, now - last), now
        time.sleep(0.001)
    thread.join()
    assert done["seconds"] > 0.05, done
    assert longest < 0.5 * done["seconds"], (longest, done)


LONG_IDLE = """\
duration = 36000.0
output_rate = 10.0

[vehicle]
preset = "mbt"

[terrain]
type = "flat"

[motion]
speed_kmh = 0.0
"""


def test_ctrl_c_stops_a_run_with_keyboard_interrupt():
    # Ten simulated hours take far longer than the second the test waits; Python's SIGINT
    # handler must reach the run while it steps, not only after it returns. The handler is
    # Python's own, whatever an earlier test of the session left in its place.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            trackride.run(LONG_IDLE)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    assert time.perf_counter() - start < 5.0
    # the interpreter and the package go on as before
    assert trackride.run(SCENARIO).timeseries["t"][-1] == pytest.approx(4.0)
