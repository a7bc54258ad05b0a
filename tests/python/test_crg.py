"""trackride's OpenCRG reader against an independent one: PyOpenCRG (PyPI `pyopencrg`, Apache-2.0,
a pure-Python reader of the ASAM OpenCRG formats, not affiliated with this project).

For each ASAM sample road under crates/terrain/tests/data/crg, `trackride terrain import-crg`
writes the two track lines; PyOpenCRG evaluates the same road at (u, v) = (u_start + s,
offset ± gauge/2). Both must agree to 1e-9 m. The binary is `$TRACKRIDE_BIN`
(scripts/test-all.sh sets it).
"""

import csv
import pathlib
import subprocess

import numpy as np
import pyopencrg  # scripts/requirements-test.txt installs it
import pytest

from conftest import trackride_binary as binary

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "crates" / "terrain" / "tests" / "data" / "crg"
SAMPLES = [
    "handmade_straight.crg",
    "handmade_straight_minimalist.crg",
    "handmade_curved.crg",
    "handmade_arc.crg",
    "handmade_circle.crg",
    "handmade_sloped.crg",
    "handmade_banked.crg",
    "handmade_curved_banked_sloped.crg",
    "belgian_block.crg",
]
# (gauge, track offset) in m: on long sections, and between them off-centre; all clear of the
# missing values some samples mark at v = ±1.5 m.
TRACKS = [(2.0, 0.0), (1.5, 0.2), (1.1, -0.4)]


@pytest.mark.parametrize("name", SAMPLES)
@pytest.mark.parametrize("gauge,offset", TRACKS)
def test_track_lines_match_pyopencrg(tmp_path, name, gauge, offset):
    out = tmp_path / "profile.csv"
    subprocess.run(
        [binary(), "terrain", "import-crg", str(DATA / name), "--gauge", str(gauge),
         "--track-offset", str(offset), "--out", str(out)],
        check=True,
    )
    with open(out, newline="") as f:
        rows = list(csv.DictReader(f))
    s = np.array([float(r["s"]) for r in rows])
    left = np.array([float(r["z_left"]) for r in rows])
    right = np.array([float(r["z_right"]) for r in rows])

    road = pyopencrg.read(str(DATA / name))
    assert len(rows) == road.nu
    u = road.u_start + s
    expected_left = road.uv_to_z(u, np.full_like(u, offset + gauge / 2))
    expected_right = road.uv_to_z(u, np.full_like(u, offset - gauge / 2))
    assert np.max(np.abs(left - expected_left)) <= 1e-9
    assert np.max(np.abs(right - expected_right)) <= 1e-9
    # The comparison is not vacuous: the roads are not flat where the tracks run.
    assert np.ptp(np.concatenate([left, right])) > 1e-3
