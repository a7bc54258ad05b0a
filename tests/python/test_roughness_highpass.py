"""The NRMM roughness of `trackride terrain psd` against an independent implementation in SciPy.

The definition (crates/terrain/src/roughness.rs, docs/terrain.md): resample the track every 1 ft
(0.3048 m) by linear interpolation, remove wavelengths longer than 10 ft (3.048 m) with a 4th-order
Butterworth high pass run forward and backward (scipy.signal.butter + sosfiltfilt with its default
odd padding), RMS of the rest. Here SciPy computes it from the course file trackride wrote, and
trackride's figure must agree to rounding.
"""

import json
import subprocess

import numpy as np
import pytest
from scipy import signal

from conftest import trackride_binary as binary

FOOT = 0.3048
TEN_FEET = 3.048


def trackride(*args):
    out = subprocess.run([binary(), *args], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout


def nrmm_rms(s, z):
    """The NRMM measure, written from its definition with NumPy and SciPy only."""
    count = int(np.floor((s[-1] - s[0]) / FOOT + 1e-9)) + 1
    at = s[0] + np.arange(count) * FOOT
    resampled = np.interp(at, s, z)
    sos = signal.butter(4, 1.0 / TEN_FEET, btype="highpass", fs=1.0 / FOOT, output="sos")
    filtered = signal.sosfiltfilt(sos, resampled)
    return float(np.sqrt(np.mean(filtered**2)))


def detrended_rms(z):
    i = np.arange(len(z))
    slope, intercept = np.polyfit(i, z, 1)
    return float(np.sqrt(np.mean((z - (slope * i + intercept)) ** 2)))


def read_course(path):
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return data[:, 0], data[:, 1:]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_one_inch_course_measures_one_inch_by_scipy(tmp_path, seed):
    course = tmp_path / "course.csv"
    trackride("terrain", "generate", "--rms", "0.0254", "--length", "800", "--dx", "0.05",
              "--seed", str(seed), "--out", str(course))
    report = json.loads(trackride("terrain", "psd", str(course), "--json"))
    s, z = read_course(course)
    for column, side in enumerate(["left", "right"]):
        reference = nrmm_rms(s, z[:, column])
        assert abs(reference / 0.0254 - 1) < 0.03, (side, reference)
        assert report[side]["rms_nrmm"] == pytest.approx(reference, rel=1e-9)
        # the course holds only the band the measure sees (docs/terrain.md), so its whole-course
        # detrended figure is just above the measure's: what the high pass's skirt takes off
        detrended = detrended_rms(z[:, column])
        assert report[side]["rms_detrended"] == pytest.approx(detrended, rel=1e-9)
        assert 1.0 < detrended / reference < 1.15


def test_a_measured_style_course_with_long_and_short_waves(tmp_path):
    # 40 m and 1.5 m waves on a 0.1 m grid: the high pass keeps the short one nearly whole and
    # leaves almost nothing of the long one, whatever the implementation; SciPy and trackride must
    # agree on the exact figure.
    s = np.arange(0, 400.0 + 1e-9, 0.1)
    z = 0.1 * np.sin(2 * np.pi * s / 40.0) + 0.02 * np.sin(2 * np.pi * s / 1.5 + 0.3)
    course = tmp_path / "waves.csv"
    with open(course, "w") as f:
        f.write("s,z\n")
        for si, zi in zip(s, z):
            f.write(f"{float(si)!r},{float(zi)!r}\n")
    report = json.loads(trackride("terrain", "psd", str(course), "--json"))
    s_read, z_read = read_course(course)
    reference = nrmm_rms(s_read, z_read[:, 0])
    assert report["left"]["rms_nrmm"] == pytest.approx(reference, rel=1e-9)
    assert reference == pytest.approx(0.02 / np.sqrt(2), rel=0.03)
