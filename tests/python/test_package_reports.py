"""`trackride.comfort` and `trackride.modes` give the dicts `trackride comfort --json` and
`trackride modes --json` print for the same input, and bad input raises the CLI's message."""

import json
import pickle

import numpy as np
import pytest

import trackride

RATE = 400.0


def seat_record(seconds=20.0, rate=RATE):
    """x 0.8 sin(2π·2t), y 0.3 sin(2π·7t), z 1.2 sin(2π·5t) + 9.81 (specific force), roll rate
    0.05 sin(2π t), pitch rate 0.02 sin(2π·3t), yaw rate 0."""
    t = np.arange(int(seconds * rate)) / rate
    return {
        "t": t,
        "ax": 0.8 * np.sin(2 * np.pi * 2 * t),
        "ay": 0.3 * np.sin(2 * np.pi * 7 * t),
        "az": 1.2 * np.sin(2 * np.pi * 5 * t) + 9.81,
        "p": 0.05 * np.sin(2 * np.pi * t),
        "q": 0.02 * np.sin(2 * np.pi * 3 * t),
        "r": np.zeros_like(t),
    }


def write_csv(path, columns):
    names = list(columns)
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for row in zip(*(columns[n] for n in names)):
            f.write(",".join(repr(float(v)) for v in row) + "\n")  # repr: the exact double


def cli_json(cli, *args):
    out = cli(*args)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def cli_error(cli, *args):
    out = cli(*args)
    assert out.returncode == 2, (out.returncode, out.stdout, out.stderr)
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), out.stderr
    return lines[0][len("error: ") :]


@pytest.fixture(scope="module")
def record():
    return seat_record()


def test_comfort_equals_the_cli_on_the_same_csv(cli, tmp_path, record):
    path = tmp_path / "seat.csv"
    write_csv(path, record)
    expected = cli_json(cli, "comfort", path, "--columns", "ax,ay,az", "--json")
    got = trackride.comfort(record["t"], record["ax"], record["ay"], record["az"])
    assert got == expected
    # sanity against the ISO 2631-1 table, so equality is not two copies of nothing:
    # Wk(5 Hz) = 1.039, a sine's r.m.s. is its amplitude / sqrt(2)
    # (gravity removed: the record's z is specific force)
    about_rest = trackride.comfort(record["t"], record["ax"], record["ay"], record["az"], subtract_first_sample=True)
    assert about_rest["axes"]["z"]["weighted_rms"] == pytest.approx(1.2 * 1.039 / np.sqrt(2), rel=0.01)
    assert got["axes"]["z"]["weighting"] == "Wk" and got["posture"] == "seated"


def test_comfort_options_match_the_cli_flags(cli, tmp_path, record):
    path = tmp_path / "seat.csv"
    write_csv(path, record)
    expected = cli_json(
        cli, "comfort", path, "--columns", "ax,ay,az,p,q,r", "--posture", "standing",
        "--exposure-h", "2.5", "--subtract-first-sample", "--json",
    )
    got = trackride.comfort(
        record["t"], record["ax"], record["ay"], record["az"], "standing",
        wx=record["p"], wy=record["q"], wz=record["r"], exposure_h=2.5, subtract_first_sample=True,
    )
    assert got == expected
    assert got["posture"] == "standing" and got["spinal"] is None

    seated = cli_json(cli, "comfort", path, "--columns", "ax,ay,az,p,q,r", "--json")
    got = trackride.comfort(
        list(record["t"]), list(record["ax"]), record["ay"], record["az"],
        wx=record["p"], wy=record["q"], wz=record["r"],
    )
    assert got == seated and got["rotation"]["x"]["weighting"] == "We"


def test_modes_equal_the_cli(cli, tmp_path):
    for preset in trackride.vehicle_presets():
        assert trackride.modes(preset) == cli_json(cli, "modes", "--vehicle", preset, "--json")
        at_speed = trackride.modes(preset, speed_kmh=25)
        assert at_speed == cli_json(cli, "modes", "--vehicle", preset, "--speed", "25", "--json")
        assert any(m["motion"] == "bounce" for m in at_speed["modes"])
    # a vehicle file, as a path object and as a string
    show = cli("vehicle", "show", "mbt")
    assert show.returncode == 0, show.stderr
    path = tmp_path / "mbt.toml"
    path.write_text(show.stdout)
    expected = cli_json(cli, "modes", "--vehicle-file", path, "--json")
    assert expected == trackride.modes("mbt")
    assert trackride.modes(path) == expected
    assert trackride.modes(str(path)) == expected


def test_bad_input_raises_the_cli_message(cli, tmp_path, record):
    message = cli_error(cli, "modes", "--vehicle", "tiger")
    with pytest.raises(trackride.ScenarioError) as err:
        trackride.modes("tiger")
    assert isinstance(err.value, ValueError)
    assert str(err.value) == message.replace("--vehicle", "vehicle")
    assert "m113" in str(err.value) and "mbt" in str(err.value)

    message = cli_error(cli, "modes", "--vehicle", "mbt", "--speed", "-3")
    with pytest.raises(ValueError) as err:
        trackride.modes("mbt", speed_kmh=-3)
    assert str(err.value) == message.replace("--speed", "speed_kmh")

    bad = tmp_path / "bad.toml"
    bad.write_text("[vehicle]\nmass = -5\n")
    message = cli_error(cli, "modes", "--vehicle-file", bad)
    with pytest.raises(trackride.ScenarioError) as err:
        trackride.modes(bad)
    assert str(err.value) == message

    path = tmp_path / "seat.csv"
    write_csv(path, record)
    message = cli_error(cli, "comfort", path, "--columns", "ax,ay,az", "--posture", "lying")
    with pytest.raises(trackride.ScenarioError) as err:
        trackride.comfort(record["t"], record["ax"], record["ay"], record["az"], "lying")
    assert str(err.value) == message.replace("--posture", "posture")

    slow = {k: v[::4] for k, v in record.items()}  # 100 Hz
    write_csv(path, slow)
    message = cli_error(cli, "comfort", path, "--columns", "ax,ay,az")
    with pytest.raises(trackride.ScenarioError) as err:
        trackride.comfort(slow["t"], slow["ax"], slow["ay"], slow["az"])
    assert str(err.value) == message.replace("--rate", "t")

    uneven = dict(record, t=record["t"].copy())
    uneven["t"][5] += 0.5 / RATE
    write_csv(path, uneven)
    message = cli_error(cli, "comfort", path, "--columns", "ax,ay,az")
    with pytest.raises(trackride.ScenarioError) as err:
        trackride.comfort(uneven["t"], uneven["ax"], uneven["ay"], uneven["az"])
    assert str(err.value) == message.replace(str(path), "comfort")
    assert "row 6" in str(err.value)

    with pytest.raises(trackride.ScenarioError, match="differ in length"):
        trackride.comfort(record["t"], record["ax"][:-1], record["ay"], record["az"])
    with pytest.raises(trackride.ScenarioError, match="all three"):
        trackride.comfort(record["t"], record["ax"], record["ay"], record["az"], wx=record["p"])


def test_errors_pickle_with_their_message():
    try:
        trackride.modes("tiger")
    except trackride.ScenarioError as e:
        back = pickle.loads(pickle.dumps(e))
        assert type(back) is trackride.ScenarioError and str(back) == str(e)
    error = pickle.loads(pickle.dumps(trackride.RunError("simulation failed at t = 1 s")))
    assert isinstance(error, RuntimeError) and str(error) == "simulation failed at t = 1 s"
