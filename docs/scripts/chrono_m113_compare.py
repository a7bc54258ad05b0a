#!/usr/bin/env python3
"""Compare trackride's `m113` preset with Project Chrono's multibody M113.

    python3 docs/scripts/chrono_m113_compare.py [REFERENCE_DIR] [--trackride BIN] [--out DIR]
        [--reuse] [--markdown FILE] [--json FILE]

REFERENCE_DIR (default ../shared/reference/chrono-m113 from the repository root) holds Chrono's
time series flat_10.csv, halfround_08.csv, random_10.csv, random_course.csv and their README.md.
The script runs `trackride run` on the three scenarios of docs/scripts/chrono_m113/ (binary from
--trackride, else $TRACKRIDE_BIN, else target/release/trackride), then computes every figure of
the reference README for Chrono and trackride with the same code, over the same distance windows:

- signals low-passed at 30 Hz (4th-order Butterworth, zero phase: butter(..., output='sos') +
  sosfiltfilt over the whole record, then cut to the window), except the spectral peak (raw);
- distance d: Chrono's x_ref (world x of the chassis reference point, the front sprocket centre,
  0 at the start) and trackride's s (path distance of the hull's centre of mass from its start),
  which are the same coordinate (a ground feature at Chrono world x sits at trackride s = x +
  2.006 m, and x_ref = s);
- windows the README gives in time (t >= 6 s, t >= 3 s; Chrono starts from rest, trackride at
  speed) become distance windows from Chrono's x_ref at that time; every window ends at Chrono's
  last x_ref, so both records are evaluated over the same stretch of ground;
- ISO 2631-1 Wk r.m.s. and absorbed power by `trackride comfort --json` on a CSV of the filtered,
  windowed fz - 9.81 (the same evaluation for both).

It first checks that its Chrono figures reproduce the README's table (to 1 %; exit 3 if not), then
prints a markdown table: figure | Chrono | trackride | ratio | within 25 %?  Python 3, numpy, scipy.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from scipy import signal

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SCENARIOS = HERE / "chrono_m113"
S_OFFSET = 2.006  # m: trackride s of a ground feature = Chrono world x + S_OFFSET
G = 9.81  # m/s², the README's "fz - 9.81"
LOWPASS_HZ = 30.0
PITCH_LOWPASS_HZ = 5.0
REPRODUCE_TOL = 0.01  # relative, Chrono figures vs the README
AGREE_TOL = 0.25  # relative, trackride vs Chrono

# (key, label, unit, README value). The README rounds to the digits shown.
FIGURES = [
    ("flat_speed", "flat_10: mean speed, t >= 6 s (Chrono) window", "km/h", 9.97),
    ("flat_rms", "flat_10: seat RMS of fz - mean, t >= 6 s (Chrono) window", "m/s²", 1.822),
    ("flat_welch", "flat_10: largest Welch peak of raw fz, 2-60 Hz", "Hz", 18.07),
    ("hr_peak", "halfround_08: peak abs(fz - 9.81), t >= 3 s (Chrono) window", "m/s²", 17.82),
    ("hr_pitch", "halfround_08: peak abs pitch change from cruise, x_ref >= 19 m", "deg", 8.89),
    ("hr_freq", "halfround_08: post-bump pitch frequency, x_ref >= 26.45 m", "Hz", 0.938),
    ("rnd_wk", "random_10: Wk-weighted RMS of fz - 9.81, x_ref 25-225 m", "m/s²", 1.419),
    ("rnd_power", "random_10: vertical absorbed power, x_ref 25-225 m", "W", 1.030),
]

CASES = ["flat_10", "halfround_08", "random_10"]


# ----------------------------------------------------------------------------- input


def read_columns(path, names):
    """Columns `names` (header fields) of a CSV file as float arrays."""
    with open(path) as f:
        header = [h.strip() for h in f.readline().split(",")]
    missing = [n for n in names if n not in header]
    if missing:
        sys.exit(f"error: {path}: no column(s) {', '.join(missing)} in the header")
    idx = [header.index(n) for n in names]
    data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=idx, ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}


def chrono_record(ref_dir, case):
    c = read_columns(ref_dir / f"{case}.csv", ["t", "x_ref", "speed", "pitch_rad", "fz_drv", "z_com", "roll_rad"])
    return {"t": c["t"], "d": c["x_ref"], "speed": c["speed"], "pitch": c["pitch_rad"], "fz": c["fz_drv"],
            "z": c["z_com"], "roll": c["roll_rad"]}


def trackride_record(out_dir):
    c = read_columns(out_dir / "timeseries.csv", ["t", "s", "speed", "pitch", "driver_az", "hull_z", "roll"])
    return {"t": c["t"], "d": c["s"], "speed": c["speed"], "pitch": c["pitch"], "fz": c["driver_az"],
            "z": c["hull_z"], "roll": c["roll"]}


def rate_of(rec):
    dt = np.diff(rec["t"])
    rate = 1.0 / np.mean(dt)
    if np.max(np.abs(dt - np.mean(dt))) > 1e-3 * np.mean(dt):
        sys.exit("error: unevenly sampled record")
    return rate


# ----------------------------------------------------------------------------- analysis


def lowpass(x, fc, rate):
    sos = signal.butter(4, fc, btype="low", fs=rate, output="sos")
    return signal.sosfiltfilt(sos, x)


def span(d, lo, hi=np.inf):
    """Index slice from the first sample with d >= lo to the last with d <= hi."""
    above = np.nonzero(d >= lo)[0]
    below = np.nonzero(d <= hi)[0]
    if above.size == 0 or below.size == 0 or below[-1] < above[0]:
        raise ValueError(f"record does not cover distance {lo:.3f}-{hi:.3f} m (covers {d[0]:.3f}-{d[-1]:.3f} m)")
    return slice(int(above[0]), int(below[-1]) + 1)


def zero_crossing_frequency(t, x):
    """Frequency from the zero crossings of x (crossing times interpolated linearly):
    (crossings - 1) half periods between the first and the last crossing."""
    neg = np.signbit(x)
    i = np.nonzero(neg[1:] != neg[:-1])[0]
    if i.size < 2:
        return float("nan"), int(i.size)
    tc = t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])
    return (i.size - 1) / (2.0 * (tc[-1] - tc[0])), int(i.size)


def comfort(binary, t, az, work_dir, name):
    """Wk r.m.s. of z and vertical absorbed power by `trackride comfort --json` (az without
    gravity; x and y are zero, they do not enter either figure)."""
    path = work_dir / f"comfort_{name}.csv"
    zeros = np.zeros_like(az)
    np.savetxt(path, np.column_stack([t - t[0], zeros, zeros, az]), delimiter=",",
               header="t,ax,ay,az", comments="", fmt="%.9g")
    rate = 1.0 / np.mean(np.diff(t))
    cmd = [str(binary), "comfort", str(path), "--rate", f"{rate:.6f}", "--columns", "ax,ay,az", "--json"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        sys.exit(f"error: {' '.join(cmd)} failed (exit {res.returncode}): {res.stderr.strip()}")
    report = json.loads(res.stdout)
    return report["axes"]["z"]["weighted_rms"], report["absorbed_power_w"]


SOURCE_BANDS = [(0.3, 2.0), (2.0, 10.0), (10.0, 30.0)]


def vibration_sources(rec, lo_d, hi_d):
    """Where the seat's vertical vibration comes from, per band: r.m.s. of the seat's fz, of the
    centre of mass's vertical acceleration, and of the hull's pitch and roll accelerations (each
    differentiated twice from the 1 kHz record, band-passed by a 4th-order Butterworth, zero
    phase), over the distance window. The seat sits 2 m ahead of and 0.5 m beside the centre of
    mass in both models, so fz ≈ heave − 2·pitch + 0.5·roll accelerations (pitch positive nose down).
    With them, the correlation coefficients of the band-passed heave with the pitch and with the
    roll: near ±1 where one tone in a fixed shape drives all three (they then add at the seat or
    cancel there, as that shape has it), near 0 where they come from sources of their own."""
    rate = rate_of(rec)
    w = span(rec["d"], lo_d, hi_d)
    second = {k: np.gradient(np.gradient(rec[k], rec["t"]), rec["t"]) for k in ("z", "pitch", "roll")}
    out = []
    for lo, hi in SOURCE_BANDS:
        sos = signal.butter(4, [lo, hi], btype="band", fs=rate, output="sos")
        passed = {k: signal.sosfiltfilt(sos, x)[w] for k, x in second.items()}
        band = lambda x: float(np.std(signal.sosfiltfilt(sos, x)[w]))
        corr = lambda k: float(np.corrcoef(passed["z"], passed[k])[0, 1])
        out.append({"band_hz": [lo, hi], "fz": band(rec["fz"]), "heave": band(second["z"]),
                    "pitch": band(second["pitch"]), "roll": band(second["roll"]),
                    "heave_pitch_corr": corr("pitch"), "heave_roll_corr": corr("roll")})
    return out


def windows_from_chrono(chrono):
    """Distance windows (m) of each case, from Chrono's records (time thresholds -> x_ref)."""
    def d_at(rec, t0):
        return float(rec["d"][np.nonzero(rec["t"] >= t0)[0][0]])

    f, h, r = chrono["flat_10"], chrono["halfround_08"], chrono["random_10"]
    return {
        "flat_10": {"from": d_at(f, 6.0), "to": float(f["d"][-1])},
        "halfround_08": {
            "seat_from": d_at(h, 3.0),
            "cruise": [14.0, 19.0],
            "pitch_from": 19.0,
            "freq_from": 26.45,
            "to": float(h["d"][-1]),
        },
        "random_10": {"from": 25.0, "to": 225.0},
    }


def figures(recs, win, binary, work_dir, tag):
    """All figures of one model (Chrono or trackride) over the windows `win`."""
    out, info = {}, {}

    # flat_10
    rec = recs["flat_10"]
    rate = rate_of(rec)
    w = span(rec["d"], win["flat_10"]["from"], win["flat_10"]["to"])
    fzl = lowpass(rec["fz"], LOWPASS_HZ, rate)[w]
    out["flat_speed"] = float(np.mean(rec["speed"][w]) * 3.6)
    out["flat_rms"] = float(np.std(fzl))
    freq, psd = signal.welch(rec["fz"][w], fs=rate, nperseg=2048)
    band = (freq >= 2.0) & (freq <= 60.0)
    out["flat_welch"] = float(freq[band][np.argmax(psd[band])])
    info["flat_10"] = {
        "sources": vibration_sources(rec, win["flat_10"]["from"], win["flat_10"]["to"]),
        "t_window_s": [float(rec["t"][w][0]), float(rec["t"][w][-1])],
        # how much there is in the band the peak is searched in (r.m.s. from the Welch PSD)
        "raw_fz_rms_2_60_hz": float(np.sqrt(np.sum(psd[band]) * (freq[1] - freq[0]))),
    }
    # how much of 10-30 Hz is the spectral peak's line (the shoes passing) and how much lies
    # beside it
    tens = (freq >= 10.0) & (freq <= 30.0)
    line = tens & (np.abs(freq - out["flat_welch"]) <= 0.6)
    info["flat_10"]["raw_fz_rms_10_30_hz"] = float(np.sqrt(np.sum(psd[tens]) * (freq[1] - freq[0])))
    info["flat_10"]["raw_fz_rms_peak_line"] = float(np.sqrt(np.sum(psd[line]) * (freq[1] - freq[0])))

    # halfround_08
    rec = recs["halfround_08"]
    rate = rate_of(rec)
    hw = win["halfround_08"]
    w = span(rec["d"], hw["seat_from"], hw["to"])
    fzl = lowpass(rec["fz"], LOWPASS_HZ, rate)
    out["hr_peak"] = float(np.max(np.abs(fzl[w] - G)))
    pl = lowpass(rec["pitch"], LOWPASS_HZ, rate)
    cw = span(rec["d"], *hw["cruise"])
    pw = span(rec["d"], hw["pitch_from"], hw["to"])
    change = pl[pw] - np.mean(pl[cw])
    k = int(np.argmax(np.abs(change)))
    out["hr_pitch"] = float(np.degrees(abs(change[k])))
    # sign check: the first large excursion after the bump (nose up = negative with pitch
    # positive nose down, both models)
    big = np.nonzero(np.abs(change) > 0.3 * abs(change[k]))[0]
    first_sign = "nose up (negative)" if change[big[0]] < 0 else "nose down (positive)"
    p5 = lowpass(rec["pitch"], PITCH_LOWPASS_HZ, rate)
    fw = span(rec["d"], hw["freq_from"], hw["to"])
    out["hr_freq"], crossings = zero_crossing_frequency(rec["t"][fw], p5[fw] - np.mean(p5[cw]))
    info["halfround_08"] = {
        "t_seat_window_s": [float(rec["t"][w][0]), float(rec["t"][w][-1])],
        "t_cruise_window_s": [float(rec["t"][cw][0]), float(rec["t"][cw][-1])],
        "cruise_pitch_deg": float(np.degrees(np.mean(pl[cw]))),
        "peak_pitch_change_deg_signed": float(np.degrees(change[k])),
        "peak_pitch_change_at_d_m": float(rec["d"][pw][k]),
        "pitch_change_range_deg": [float(np.degrees(change.min())), float(np.degrees(change.max()))],
        "first_pitch_excursion": first_sign,
        "zero_crossings": crossings,
    }

    # random_10
    rec = recs["random_10"]
    rate = rate_of(rec)
    w = span(rec["d"], win["random_10"]["from"], win["random_10"]["to"])
    fzl = lowpass(rec["fz"], LOWPASS_HZ, rate)
    out["rnd_wk"], out["rnd_power"] = comfort(binary, rec["t"][w], fzl[w] - G, work_dir, f"{tag}_random_10")
    info["random_10"] = {
        "sources": vibration_sources(rec, win["random_10"]["from"], win["random_10"]["to"]),
        "t_window_s": [float(rec["t"][w][0]), float(rec["t"][w][-1])],
        "d_window_m": [float(rec["d"][w][0]), float(rec["d"][w][-1])],
        "speed_range_mps": [float(np.min(rec["speed"][w])), float(np.max(rec["speed"][w]))],
    }
    return out, info


# ----------------------------------------------------------------------------- trackride


def prepare_scenarios(ref_dir, scen_dir):
    """Copies the scenarios into scen_dir and writes the shifted course next to them."""
    scen_dir.mkdir(parents=True, exist_ok=True)
    for case in CASES:
        shutil.copyfile(SCENARIOS / f"{case}.toml", scen_dir / f"{case}.toml")
    c = read_columns(ref_dir / "random_course.csv", ["s", "z_left", "z_right"])
    np.savetxt(scen_dir / "random_course_trackride.csv",
               np.column_stack([c["s"] + S_OFFSET, c["z_left"], c["z_right"]]),
               delimiter=",", header="s,z_left,z_right", comments="", fmt="%.5f,%.7f,%.7f")


def run_trackride(binary, scen_dir, out_dir, reuse):
    recs = {}
    for case in CASES:
        run_dir = out_dir / case
        if not (reuse and (run_dir / "timeseries.csv").exists()):
            print(f"running trackride on {case} ...", file=sys.stderr, flush=True)
            subprocess.run([str(binary), "run", str(scen_dir / f"{case}.toml"), "--out", str(run_dir), "--quiet"],
                           check=True)
        recs[case] = trackride_record(run_dir)
    return recs


def modes(binary):
    try:
        out = subprocess.run([str(binary), "modes", "--vehicle", "m113", "--json"], check=True,
                             capture_output=True, text=True).stdout
        return json.loads(out)["modes"]
    except (subprocess.CalledProcessError, KeyError, json.JSONDecodeError) as e:
        print(f"warning: trackride modes failed: {e}", file=sys.stderr)
        return []


# ----------------------------------------------------------------------------- output


def fmt(x):
    if x is None or not np.isfinite(x):
        return "n/a"
    return f"{x:.4g}" if abs(x) < 100 else f"{x:.1f}"


def default_reference():
    candidates = [ROOT / ".." / "shared" / "reference" / "chrono-m113"]
    try:  # in a git worktree: also next to the main working tree
        common = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--path-format=absolute", "--git-common-dir"],
                                check=True, capture_output=True, text=True).stdout.strip()
        candidates.append(Path(common).parent / ".." / "shared" / "reference" / "chrono-m113")
    except (OSError, subprocess.CalledProcessError):
        pass
    for c in candidates:
        if (c / "flat_10.csv").exists():
            return c.resolve()
    return candidates[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("reference", nargs="?", type=Path, default=None,
                    help="folder of the Chrono reference runs (default ../shared/reference/chrono-m113 "
                         "from the repository root)")
    ap.add_argument("--trackride", type=Path, default=None,
                    help="trackride binary (default $TRACKRIDE_BIN, else target/release/trackride)")
    ap.add_argument("--out", type=Path, default=None,
                    help="folder for the scenarios, runs and temporary CSVs (default: a new temporary folder)")
    ap.add_argument("--reuse", action="store_true", help="reuse OUT/CASE/timeseries.csv where present")
    ap.add_argument("--markdown", type=Path, help="also write the markdown tables to this file")
    ap.add_argument("--json", type=Path, help="write all figures, windows and modes as JSON to this file")
    args = ap.parse_args()

    ref_dir = (args.reference or default_reference()).resolve()
    binary = args.trackride or Path(os.environ.get("TRACKRIDE_BIN", ROOT / "target" / "release" / "trackride"))
    if not binary.is_absolute() and not binary.exists() and (ROOT / binary).exists():
        binary = ROOT / binary
    if not Path(binary).exists():
        sys.exit(f"error: no trackride binary at {binary} (build with cargo build --release -p trackride, "
                 f"or give --trackride / TRACKRIDE_BIN)")
    binary = Path(binary).resolve()
    for f in [f"{c}.csv" for c in CASES] + ["random_course.csv"]:
        if not (ref_dir / f).exists():
            sys.exit(f"error: {ref_dir / f} not found (give the reference folder as the first argument)")
    out_dir = (args.out or Path(tempfile.mkdtemp(prefix="chrono_m113_"))).resolve()
    out_dir.mkdir(parents=True, exist_ok=True)
    print(f"reference {ref_dir}\ntrackride {binary}\nout       {out_dir}", file=sys.stderr)

    chrono = {c: chrono_record(ref_dir, c) for c in CASES}
    win = windows_from_chrono(chrono)
    ch, ch_info = figures(chrono, win, binary, out_dir, "chrono")

    # 1. Chrono figures against the README
    lines = ["## Chrono figures: this script vs the reference README", "",
             "| figure | README | this script | difference |", "|---|---|---|---|"]
    reproduced = True
    for key, label, unit, ref in FIGURES:
        rel = ch[key] / ref - 1.0
        ok = abs(rel) <= REPRODUCE_TOL
        reproduced = reproduced and bool(ok)
        lines.append(f"| {label} ({unit}) | {ref:g} | {ch[key]:.4g} | {100 * rel:+.2f} %{'' if ok else ' **> 1 %**'} |")
    lines.append("")

    scen_dir = out_dir / "scenarios"
    prepare_scenarios(ref_dir, scen_dir)
    tr_recs = run_trackride(binary, scen_dir, out_dir, args.reuse)
    tr, tr_info = figures(tr_recs, win, binary, out_dir, "trackride")

    # 2. the comparison
    lines += ["## trackride `m113` vs Chrono M113", "",
              "| figure | Chrono | trackride | ratio | within 25 %? |", "|---|---|---|---|---|"]
    rows = []
    for key, label, unit, _ in FIGURES:
        ratio = tr[key] / ch[key] if ch[key] else float("nan")
        within = bool(np.isfinite(ratio) and abs(ratio - 1.0) <= AGREE_TOL)
        rows.append({"figure": key, "label": label, "unit": unit, "chrono": ch[key], "trackride": tr[key],
                     "ratio": ratio, "within_25_percent": within})
        lines.append(f"| {label} ({unit}) | {fmt(ch[key])} | {fmt(tr[key])} | {fmt(ratio)} | {'yes' if within else 'no'} |")
    lines.append("")
    h = win["halfround_08"]
    lines += [
        "Windows (distance d: Chrono x_ref = trackride s): "
        f"flat_10 d {win['flat_10']['from']:.3f}-{win['flat_10']['to']:.3f} m; "
        f"halfround_08 seat d {h['seat_from']:.3f}-{h['to']:.3f} m, cruise {h['cruise'][0]:g}-{h['cruise'][1]:g} m, "
        f"pitch {h['pitch_from']:g}-{h['to']:.3f} m, frequency {h['freq_from']:g}-{h['to']:.3f} m; "
        f"random_10 d {win['random_10']['from']:g}-{win['random_10']['to']:g} m.",
        "",
        "flat_10 raw fz r.m.s. in 2-60 Hz (from the Welch PSD, the band of the spectral peak): "
        f"Chrono {fmt(ch_info['flat_10']['raw_fz_rms_2_60_hz'])}, "
        f"trackride {fmt(tr_info['flat_10']['raw_fz_rms_2_60_hz'])} m/s² "
        "(a spectral peak means little where the band holds almost nothing).",
        "",
        "flat_10 raw fz r.m.s. in 10-30 Hz (Welch PSD), and of it within ±0.6 Hz of the spectral peak "
        "(the shoes passing): Chrono "
        f"{fmt(ch_info['flat_10']['raw_fz_rms_10_30_hz'])} and {fmt(ch_info['flat_10']['raw_fz_rms_peak_line'])}, "
        f"trackride {fmt(tr_info['flat_10']['raw_fz_rms_10_30_hz'])} and "
        f"{fmt(tr_info['flat_10']['raw_fz_rms_peak_line'])} m/s².",
        "",
        "Largest pitch change over the bump: Chrono "
        f"{ch_info['halfround_08']['peak_pitch_change_deg_signed']:+.3g} deg at d "
        f"{ch_info['halfround_08']['peak_pitch_change_at_d_m']:.2f} m, trackride "
        f"{tr_info['halfround_08']['peak_pitch_change_deg_signed']:+.3g} deg at d "
        f"{tr_info['halfround_08']['peak_pitch_change_at_d_m']:.2f} m; range (nose up .. nose down): Chrono "
        "{:+.3g} .. {:+.3g} deg, trackride {:+.3g} .. {:+.3g} deg. ".format(
            *ch_info["halfround_08"]["pitch_change_range_deg"], *tr_info["halfround_08"]["pitch_change_range_deg"]) +
        f"First pitch excursion after the bump: Chrono {ch_info['halfround_08']['first_pitch_excursion']}, "
        f"trackride {tr_info['halfround_08']['first_pitch_excursion']} (both: pitch positive nose down). "
        f"Zero crossings counted: Chrono {ch_info['halfround_08']['zero_crossings']}, "
        f"trackride {tr_info['halfround_08']['zero_crossings']}.",
        "",
    ]
    lines += ["Where the seat's vertical vibration comes from (r.m.s. per band: seat fz, the centre of mass's "
              "vertical acceleration, the hull's pitch and roll accelerations; m/s², rad/s²; and the "
              "correlation coefficients of the band's heave with its pitch and with its roll):", "",
              "| case | band (Hz) | fz Chrono / trackride | heave | pitch | roll | corr. heave, pitch | "
              "corr. heave, roll |", "|---|---|---|---|---|---|---|---|"]
    for case in ("flat_10", "random_10"):
        for c, t in zip(ch_info[case]["sources"], tr_info[case]["sources"]):
            lo, hi = c["band_hz"]
            lines.append(f"| {case} | {lo:g}-{hi:g} | " + " | ".join(
                f"{fmt(c[k])} / {fmt(t[k])}" for k in ("fz", "heave", "pitch", "roll")) + " | " + " | ".join(
                f"{c[k]:+.2f} / {t[k]:+.2f}" for k in ("heave_pitch_corr", "heave_roll_corr")) + " |")
    lines.append("")
    m = modes(binary)
    if m:
        ctx = [f"{x['motion']} {x['natural_frequency_hz']:.3g} Hz (ζ {x['damping_ratio']:.3g}"
               + (f", damped {x['damped_frequency_hz']:.3g} Hz)" if x.get("damped_frequency_hz") else ")")
               for x in m if x["motion"] in ("bounce", "pitch")]
        lines += ["Context, `trackride modes --vehicle m113` (linearised, at rest): " + "; ".join(ctx) + ".", ""]

    text = "\n".join(lines)
    print(text)
    if args.markdown:
        args.markdown.write_text(text + "\n")
    if args.json:
        args.json.write_text(json.dumps({
            "reference_dir": str(ref_dir),
            "trackride": str(binary),
            "chrono_reproduces_readme": reproduced,
            "readme": {k: v for k, _, _, v in FIGURES},
            "figures": rows,
            "windows_m": win,
            "chrono_details": ch_info,
            "trackride_details": tr_info,
            "modes": m,
        }, indent=2) + "\n")
    if not reproduced:
        print(f"error: the Chrono figures differ from the README by more than {100 * REPRODUCE_TOL:g} %",
              file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
