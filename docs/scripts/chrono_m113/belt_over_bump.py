#!/usr/bin/env python3
"""How the `m113` crosses the 0.2 m half-round, against Chrono's M113, and what its belt leaves out.

    cargo run --release -p scenario --example wheel_paths -- \\
        docs/scripts/chrono_m113/halfround_08.toml > paths.csv
    python3 docs/scripts/chrono_m113/belt_over_bump.py paths.csv [REFERENCE_DIR] [--trackride BIN]

REFERENCE_DIR defaults to ../shared/reference/chrono-m113 from the repository root; BIN (for
`trackride vehicle show m113`, the preset's radii and shoe) to $TRACKRIDE_BIN, else
target/release/trackride. Prints, every 0.2 m of the centre of mass's distance d past the bump's
leading edge, both models' pitch and centre-of-mass height (change from their level run before the
bump), then trackride's belt over the bump:

trackride's ground run bends its spans between road wheels over the ground's pin line where that
stands above the span (running_gear/ground_run.rs): over the peak farthest above the chord
between the two wheels' shoes, a point of the pin line. Independently of that, the script takes
the belt as a taut string wrapped over the bump's pin circle (radius + half a shoe): it would
leave the wheel ahead of the bump along the crossed common tangent of that wheel's pin circle
(belt below) and the bump's pin circle (belt above), and arrive at the wheel behind likewise. On
trackride's own recorded wheel centres and tensions it finds every span the bump's pin circle
stands above, and the vertical force T·(t_ab − t_cb)_z the belt so bent puts on the two wheels
(t_ab the direction leaving the wheel ahead, t_cb the one arriving at the wheel behind; the
straight span's own directions cancel), and prints it beside the lift trackride's ground run put
on the same side's wheels (the `wN_lift` columns). Quasi-static: the tension is the recorded one,
the wheels stay where trackride put them, and the spans to the sprocket and idler are left out.
Python 3.11 (tomllib), numpy.
"""

import argparse
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[3]
BUMP_AT = 23.806  # m, halfround_08.toml: trackride path distance of the leading edge
BUMP_RADIUS = 0.2  # m


def unit(v):
    return v / np.hypot(v[0], v[1])


def crossed_tangent(a, ra, b, rb):
    """Unit direction, pointing rearwards (−x), of the line below circle a and above circle b.

    Where the two circles overlap (the wheel presses on the bump through its pad) the belt leaves
    at their contact, perpendicular to the centre line."""
    d = a - b
    dist = np.hypot(d[0], d[1])
    phi = np.arccos(min(1.0, (ra + rb) / dist))
    for sign in (1.0, -1.0):
        c, s = np.cos(sign * phi), np.sin(sign * phi)
        n = np.array([c * d[0] - s * d[1], s * d[0] + c * d[1]]) / dist
        if n[1] > 0.0:
            t = np.array([n[1], -n[0]])
            return t if t[0] < 0.0 else -t
    raise ValueError("no upward normal")


def belt_lift(centres, pin_radius, bump_centre, bump_pin_radius, tension):
    """N, vertical force of the belt bent over the bump on one side's road wheels, and the spans."""
    total, spans = 0.0, []
    for i in range(len(centres) - 1):
        a, c = centres[i], centres[i + 1]
        if not (c[0] < bump_centre[0] < a[0]):
            continue
        t_ac = unit(c - a)
        n0 = np.array([-t_ac[1], t_ac[0]])
        n0 = n0 if n0[1] > 0.0 else -n0
        # the straight span runs pin_radius below both centres: is the bump's pin circle above it?
        if n0 @ (bump_centre - a) + pin_radius + bump_pin_radius <= 0.0:
            continue
        t_ab = crossed_tangent(a, pin_radius, bump_centre, bump_pin_radius)
        t_cb = crossed_tangent(c, pin_radius, bump_centre, bump_pin_radius)
        total += tension * ((t_ab - t_ac)[1] + (t_ac - t_cb)[1])
        spans.append(f"{i + 1}-{i + 2}")
    return total, spans


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("paths", help="CSV of the wheel_paths example on halfround_08.toml")
    ap.add_argument("reference", nargs="?", default=str(ROOT.parent / "shared/reference/chrono-m113"))
    ap.add_argument("--trackride", default=os.environ.get("TRACKRIDE_BIN", str(ROOT / "target/release/trackride")))
    args = ap.parse_args()

    shown = subprocess.run([args.trackride, "vehicle", "show", "m113"], capture_output=True, text=True, check=True)
    vehicle = tomllib.loads(shown.stdout)
    half_shoe = 0.5 * vehicle["track"]["shoe_thickness"]
    pin_radius = vehicle["stations"][0]["wheel_radius"] + half_shoe
    if any(st["wheel_radius"] + half_shoe != pin_radius for st in vehicle["stations"]):
        sys.exit("the stations' wheel radii differ: this script takes one")
    bump_centre = np.array([BUMP_AT + BUMP_RADIUS, 0.0])
    bump_pin_radius = BUMP_RADIUS + half_shoe

    tr = np.genfromtxt(args.paths, delimiter=",", names=True)
    ch = np.genfromtxt(Path(args.reference) / "halfround_08.csv", delimiter=",", names=True)
    d_tr, d_ch = tr["s"] - BUMP_AT, ch["x_ref"] - BUMP_AT
    level_tr, level_ch = (d_tr > -4) & (d_tr < -3), (d_ch > -4) & (d_ch < -3)
    n_side = sum(1 for name in tr.dtype.names if name.endswith("_s")) // 2

    print("d (m) | Chrono pitch (mrad), z (mm) | trackride pitch (mrad), z (mm) | belt's lift, left / right (kN): "
          "wrapped over the bump's circle (spans) / trackride's ground run")
    for d in np.arange(-1.8, 4.01, 0.2):
        i, j = np.argmin(abs(d_ch - d)), np.argmin(abs(d_tr - d))
        row = [f"{d:+5.1f}"]
        for rec, k, level, z in ((ch, i, level_ch, "z_com"), (tr, j, level_tr, "hull_z")):
            pitch = 1e3 * (rec["pitch_rad" if z == "z_com" else "pitch"][k] - rec["pitch_rad" if z == "z_com" else "pitch"][level].mean())
            row.append(f"{pitch:+7.1f} {1e3 * (rec[z][k] - rec[z][level].mean()):+6.1f}")
        lifts = []
        for side, tension in ((0, tr["tension_left"][j]), (1, tr["tension_right"][j])):
            wheels = range(side * n_side + 1, side * n_side + n_side + 1)
            centres = [np.array([tr[f"w{w}_s"][j], tr[f"w{w}_z"][j]]) for w in wheels]
            lift, spans = belt_lift(centres, pin_radius, bump_centre, bump_pin_radius, tension)
            model = sum(tr[f"w{w}_lift"][j] for w in wheels)
            lifts.append(f"{lift / 1e3:6.1f} ({','.join(spans) or '-'}) / {model / 1e3:6.1f}")
        row.append(" / ".join(lifts))
        print(" | ".join(row))


if __name__ == "__main__":
    main()
