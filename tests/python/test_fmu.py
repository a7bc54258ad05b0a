"""The FMU of `trackride fmu export` under an importer (FMPy): it validates, its outputs are
`trackride run`'s timeseries rows at the same times, its driver inputs drive, and a bad
communication step is an fmi2Error through the logger, not a crash.

The library comes from beside the binary (scripts/test-all.sh builds both in release)."""

import csv
from pathlib import Path

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
from fmpy import extract, read_model_description, simulate_fmu  # noqa: E402
from fmpy.fmi2 import (  # noqa: E402
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.validation import validate_fmu  # noqa: E402

from conftest import REPO

BUMP = REPO / "examples/bump.toml"
# The FMU must reproduce the run to 1e-9 relative; values near zero (a wheel's travel at rest, the
# lateral signals of a straight run) get an absolute floor of 1e-12 in their units (m, m/s, rad,
# m/s², N), far below any physical resolution.
RTOL = 1e-9
ATOL = 1e-12
STOP = 10.0
STEP = 0.01


@pytest.fixture(scope="module")
def bump_fmu(tmp_path_factory, cli):
    out = tmp_path_factory.mktemp("fmu") / "bump.fmu"
    done = cli("fmu", "export", BUMP, "--out", out)
    assert done.returncode == 0, done.stderr
    return out


@pytest.fixture(scope="module")
def bump_run(tmp_path_factory, cli):
    out = tmp_path_factory.mktemp("run")
    done = cli("run", BUMP, "--out", out, "--quiet")
    assert done.returncode == 0, done.stderr
    with open(out / "timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, values = rows[0], np.array(rows[1:], dtype=float)
    return {name: values[:, j] for j, name in enumerate(header)}


def test_the_fmu_validates(bump_fmu):
    assert validate_fmu(str(bump_fmu)) == []
    md = read_model_description(str(bump_fmu), validate=True)
    assert md.fmiVersion == "2.0"
    assert md.coSimulation.modelIdentifier == "trackride"
    names = {v.name: v for v in md.modelVariables}
    for name in ["speed_command_kmh", "throttle", "brake", "steering"]:
        assert names[name].causality == "input" and names[name].type == "Real"
    assert names["fire"].type == "Boolean" and names["fire"].causality == "input"
    assert names["use_driver_inputs"].causality == "parameter"


def test_outputs_equal_the_run_rows(bump_fmu, bump_run):
    md = read_model_description(str(bump_fmu))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    # the run's columns, t aside, in the same order
    assert outputs == [c for c in bump_run if c != "t"]
    result = simulate_fmu(str(bump_fmu), stop_time=STOP, output_interval=STEP, output=outputs)
    times = result["time"]
    assert len(times) == round(STOP / STEP) + 1
    t_run = bump_run["t"]
    index = np.searchsorted(t_run, times - 1e-9)
    np.testing.assert_allclose(t_run[index], times, rtol=0, atol=1e-9)
    worst = 0.0
    for name in outputs:
        fmu, run = result[name], bump_run[name][index]
        np.testing.assert_allclose(fmu, run, rtol=RTOL, atol=ATOL, err_msg=name)
        scale = np.maximum(np.abs(run), 1e-300)
        worst = max(worst, float(np.max(np.abs(fmu - run) / scale)))
    print(f"max relative difference FMU vs run over {len(outputs)} outputs and {len(times)} points: {worst:.3g}")
    # the bump is in the window: the ride is not trivially at rest
    assert np.ptp(result["pitch"]) > 1e-3


def test_driver_inputs_speed_up_then_brake(bump_fmu):
    # full throttle for 4 s, then full brake
    signals = np.array(
        [(0.0, 1.0, 0.0), (3.99, 1.0, 0.0), (4.0, 0.0, 1.0), (STOP, 0.0, 1.0)],
        dtype=[("time", np.float64), ("throttle", np.float64), ("brake", np.float64)],
    )
    result = simulate_fmu(
        str(bump_fmu),
        stop_time=STOP,
        output_interval=STEP,
        start_values={"use_driver_inputs": True},
        input=signals,
        output=["speed"],
    )
    t, v = result["time"], result["speed"]
    v0, peak, end = v[0], v[np.argmin(np.abs(t - 4.0))], v[-1]
    assert peak > v0 + 2.0, (v0, peak)
    assert end < peak - 2.0, (peak, end)
    # (the bump at 20 m shakes the speed for a moment: compare seconds apart, not steps)
    at = lambda time: v[np.argmin(np.abs(t - time))]  # noqa: E731
    assert v0 < at(1.0) < at(2.0) < at(3.0) < peak, "speed rises under throttle"
    assert peak > at(5.0) > at(6.0), "and falls under the brake"


def _slave(fmu_path, messages):
    md = read_model_description(str(fmu_path))
    unzipped = extract(str(fmu_path))
    slave = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipped,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="test",
    )

    def logger(env, name, status, category, message):
        messages.append((status, message.decode()))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
    slave.instantiate(callbacks=callbacks)
    slave._test_callbacks = callbacks  # kept alive as long as the instance
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    return md, slave


def test_a_bad_communication_step_is_an_error_not_a_crash(bump_fmu):
    messages = []
    md, slave = _slave(bump_fmu, messages)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    with pytest.raises(Exception):
        slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.0015)
    assert any(
        status == 3 and "not a whole number of the scenario's dt = 0.001 s" in text for status, text in messages
    ), messages
    # the instance goes on, and reset replays the same ride
    slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.5)
    s_first = slave.getReal([vr["s"]])[0]
    assert s_first > 0.5
    slave.reset()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    assert slave.getReal([vr["s"]])[0] == 0.0
    slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.5)
    assert slave.getReal([vr["s"]])[0] == s_first
    # an input out of its range is refused the same way
    messages.clear()
    with pytest.raises(Exception):
        slave.setReal([vr["throttle"]], [2.0])
    assert any("throttle = 2: must be in [0, 1]" in text for _, text in messages), messages
    slave.terminate()
    slave.freeInstance()


def test_a_bad_guid_is_refused_at_instantiate(bump_fmu):
    messages = []
    md = read_model_description(str(bump_fmu))
    unzipped = extract(str(bump_fmu))
    slave = FMU2Slave(guid="{wrong}", unzipDirectory=unzipped, modelIdentifier="trackride", instanceName="x")
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: messages.append(msg.decode()))
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
    with pytest.raises(Exception):
        slave.instantiate(callbacks=callbacks)
    assert any("GUID {wrong}" in m for m in messages), messages
    assert md.guid in " ".join(messages)
    # the scenario itself broken inside the FMU: a logger message, no instance
    (Path(unzipped) / "resources/scenario.toml").write_text("duration = -1\n[vehicle]\npreset = 'm113'\n")
    messages.clear()
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="trackride", instanceName="y")
    with pytest.raises(Exception):
        slave.instantiate(callbacks=callbacks)
    assert any("duration" in m for m in messages), messages


def test_the_built_in_default_exports_without_a_scenario(tmp_path, cli):
    out = tmp_path / "default.fmu"
    done = cli("fmu", "export", "--out", out)
    assert done.returncode == 0, done.stderr
    assert validate_fmu(str(out)) == []
    md = read_model_description(str(out))
    assert float(md.defaultExperiment.stopTime) == 60.0
    # the mbt: 6 road wheels a side
    assert sum(v.causality == "output" and v.name.endswith("_contact") for v in md.modelVariables) == 12
