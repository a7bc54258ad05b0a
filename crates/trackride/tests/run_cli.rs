//! `trackride run` driven through the real binary: bad scenarios (exit 2, one line naming the key,
//! nothing written), the columns and row count of a short run, summary.json's keys, bit-for-bit
//! reproduction.

use std::path::PathBuf;

mod common;
use common::{assert_success, stderr, stdout, trackride_in};

/// Writes `text` as `name` in a fresh temporary folder.
fn scenario(text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scenario.toml");
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

const SHORT: &str = r#"
duration = 2.0
dt = 0.001
output_rate = 100.0
seed = 5

[vehicle]
preset = "mbt"

[terrain]
type = "flat"

[motion]
speed_kmh = 20.0

[[events]]
type = "fire"
at = 1.0
"#;

fn assert_bad_input(text: &str, expected: &[&str]) {
    let (dir, path) = scenario(text);
    let out_dir = dir.path().join("out");
    let out = trackride_in(dir.path(), &["run", path.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    for part in expected {
        assert!(err.contains(part), "'{part}' missing from: {err}");
    }
    assert!(!out_dir.exists(), "no output folder for bad input");
}

#[test]
fn unknown_key_is_named_with_its_table_and_nothing_is_written() {
    let text = SHORT.replace("speed_kmh = 20.0", "speed_kph = 20.0");
    assert_bad_input(&text, &["scenario.toml:", "[motion]", "unknown key 'speed_kph'", "speed_kmh"]);
}

#[test]
fn bad_values_are_named() {
    let class = SHORT.replace("type = \"flat\"", "type = \"iso8608\"\nclass = \"Z\"");
    assert_bad_input(&class, &["[terrain] class: expected one of A..H, got 'Z'"]);
    assert_bad_input(&SHORT.replace("output_rate = 100.0", "output_rate = 300.0"), &["output_rate"]);
    assert_bad_input(
        &SHORT.replace("preset = \"mbt\"", "preset = \"tiger\""),
        &["[vehicle] preset", "m113", "mbt"],
    );
    assert_bad_input(&SHORT.replace("duration = 2.0", "duration = -1"), &["duration: must be positive"]);
    assert_bad_input(&SHORT.replace("at = 1.0", "at = 5.0"), &["[[events]] #1 (fire) at:"]);
    assert_bad_input(&SHORT.replace("type = \"fire\"", "type = \"nuke\""), &["[[events]] #1 type"]);
    assert_bad_input(&SHORT.replace("duration = 2.0", "duration = \"2 s\""), &["duration", "invalid type"]);
    assert_bad_input(
        &format!("{SHORT}\n[[terrain.obstacles]]\ntype = \"ditch\"\nat = 3\nwidth = 1\n"),
        &["missing key 'depth'"],
    );
}

/// The 1-based line of the first line of `text` that starts with `start`.
fn line_of(text: &str, start: &str) -> usize {
    text.lines().position(|l| l.starts_with(start)).expect("the line is in the text") + 1
}

/// `run --check` and `run --out` both reject `text` with exactly `error: scenario.toml:LINE: ...`
/// and exit 2, and the run writes nothing.
/// [`assert_rejected_with`] the message `scenario.toml:N: message`, N the line starting `at`.
fn assert_rejected_at(text: &str, at: &str, message: &str) {
    assert_rejected_with(text, &format!("scenario.toml:{}: {message}", line_of(text, at)));
}

fn assert_rejected_with(text: &str, expected: &str) {
    let (dir, _) = scenario(text);
    let check = trackride_in(dir.path(), &["run", "scenario.toml", "--check"]);
    assert_eq!(check.status.code(), Some(2), "--check: {}", stderr(&check));
    assert_eq!(stderr(&check), format!("error: {expected}\n"), "--check");
    assert!(check.stdout.is_empty(), "--check says nothing is ok: {}", stdout(&check));
    let out_dir = dir.path().join("out");
    let run = trackride_in(dir.path(), &["run", "scenario.toml", "--out", "out"]);
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    assert_eq!(stderr(&run), format!("error: {expected}\n"));
    assert!(!out_dir.exists(), "no output folder for bad input");
    let written: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(written, ["scenario.toml"], "nothing written beside the scenario either");
}

const TOP_LEVEL_KEYS: &str =
    "'duration', 'dt', 'output_rate', 'seed', 'vehicle', 'terrain', 'motion', 'events', 'comfort'";

#[test]
fn an_unknown_table_after_another_is_named_as_the_top_level_s_at_its_own_line() {
    for (text, header, name) in [
        (format!("{SHORT}\n[comfrot]\ndaily_exposure_h = 4\n"), "[comfrot]", "comfrot"),
        // right after [vehicle]: the unknown table, not the one before it, is named
        (SHORT.replace("[terrain]", "[comfrot]\n[terrain]"), "[comfrot]", "comfrot"),
        (format!("{SHORT}\n[[evnts]]\ntype = \"fire\"\n"), "[[evnts]]", "evnts"),
    ] {
        let message = format!("top level unknown key '{name}', expected one of {TOP_LEVEL_KEYS}");
        assert_rejected_at(&text, header, &message);
    }
    // A sub-table's unknown name is its parent's key, even after another table.
    let text = format!("{SHORT}\n[motion.extra]\nx = 1\n");
    assert_rejected_at(
        &text,
        "[motion.extra]",
        "[motion] unknown key 'extra', expected one of 'speed_kmh', 'speed_points', \
             'max_acceleration', 'max_deceleration', 'curvature'",
    );
    // A key missing from an array table is that table's, not the one before it.
    let text = SHORT.replace("type = \"fire\"\n", "");
    assert_rejected_at(&text, "[[events]]", "[[events]] #1 missing key 'type'");
}

#[test]
fn a_run_too_short_for_one_step_or_two_rows_is_rejected_before_anything_is_written() {
    let text = SHORT.replace("duration = 2.0", "duration = 1e-300").replace("at = 1.0", "at = 0");
    assert_rejected_at(&text, "duration", "duration: 1e-300 s is shorter than one step of dt = 0.001 s");
    let text = SHORT.replace("output_rate = 100.0", "output_rate = 1e-300");
    assert_rejected_at(
        &text,
        "output_rate",
        "output_rate: 1e-300 Hz gives fewer than two rows in duration = 2 s; \
             it must be at least 1/duration = 0.5 Hz",
    );
    // Without output_rate every step is a row: the default's first line is duration's.
    let text = "duration = 1e-300\n[vehicle]\npreset = \"mbt\"\n";
    assert_rejected_with(
        text,
        "scenario.toml:1: duration: 1e-300 s is shorter than one step of dt = 0.001 s",
    );
    // A duration of whole steps but shorter than one output period.
    let text = SHORT.replace("duration = 2.0", "duration = 0.005").replace("at = 1.0", "at = 0");
    assert_rejected_at(
        &text,
        "output_rate",
        "output_rate: 100 Hz gives fewer than two rows in duration = 0.005 s; \
             it must be at least 1/duration = 200 Hz",
    );
}

#[test]
fn the_shortest_runs_the_bounds_allow_write_two_rows() {
    // One step of dt, every step a row; one output period at 100 Hz.
    for (duration, rate) in [("0.001", None), ("0.01", Some("100.0"))] {
        let text =
            SHORT.replace("duration = 2.0", &format!("duration = {duration}")).replace("at = 1.0", "at = 0");
        let text = match rate {
            Some(r) => text.replace("output_rate = 100.0", &format!("output_rate = {r}")),
            None => text.replace("output_rate = 100.0\n", ""),
        };
        let (_dir, out) = run_short(&text);
        let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
        assert_eq!(csv.lines().count(), 3, "a header and two rows: {csv}");
        assert!(out.join("summary.json").exists() && out.join("report.html").exists());
    }
}

#[test]
fn out_must_not_be_a_file() {
    let (dir, path) = scenario(SHORT);
    let file = dir.path().join("taken");
    std::fs::write(&file, "x").unwrap();
    let out = trackride_in(
        dir.path(),
        &["run", path.to_str().unwrap(), "--out", file.to_str().unwrap(), "--quiet"],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--out"));
}

fn run_short(text: &str) -> (tempfile::TempDir, PathBuf) {
    let (dir, path) = scenario(text);
    let out_dir = dir.path().join("out");
    let out = trackride_in(
        dir.path(),
        &["run", path.to_str().unwrap(), "--out", out_dir.to_str().unwrap(), "--quiet"],
    );
    assert_success(&out);
    assert!(out.stdout.is_empty(), "--quiet prints nothing");
    (dir, out_dir)
}

#[test]
fn a_short_run_writes_the_documented_columns_rows_and_summary() {
    let (_dir, out) = run_short(SHORT);
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let fixed = [
        "t",
        "s",
        "speed",
        "hull_x",
        "hull_y",
        "hull_z",
        "roll",
        "pitch",
        "yaw",
        "driver_ax",
        "driver_ay",
        "driver_az",
        "driver_wx",
        "driver_wy",
        "driver_wz",
        "hull_alpha_x",
        "hull_alpha_y",
        "hull_alpha_z",
    ];
    assert_eq!(&header[..fixed.len()], &fixed);
    // The mbt has 6 road wheels a side: L1..L6 then R1..R6, three columns each.
    assert_eq!(header.len(), fixed.len() + 12 * 3);
    assert_eq!(&header[fixed.len()..fixed.len() + 3], &["wL1_travel", "wL1_force", "wL1_contact"]);
    assert_eq!(header.last(), Some(&"wR6_contact"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect();
    // duration · output_rate + 1 rows: t = 0, 0.01, ..., 2.
    assert_eq!(rows.len(), 201);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), header.len());
        assert!((row[0] - k as f64 * 0.01).abs() < 1e-9, "row {k} at t = {}", row[0]);
    }
    // At a steady 20 km/h on flat ground before the shot the seat feels gravity only.
    let az_col = header.iter().position(|c| *c == "driver_az").unwrap();
    assert!((rows[50][az_col] - 9.81).abs() < 0.05, "driver_az = {}", rows[50][az_col]);
    // Before the shot at 1 s the distance is speed × time.
    assert!((rows[90][1] - 0.9 * 20.0 / 3.6).abs() < 0.02, "distance {}", rows[90][1]);

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in ["scenario_file", "scenario", "run", "vehicle", "seat", "hull", "wheels"] {
        assert!(summary.get(key).is_some(), "summary.json lacks '{key}'");
    }
    for channel in ["driver_ax", "driver_ay", "driver_az", "driver_wx", "driver_wy", "driver_wz"] {
        for stat in ["peak", "rms", "mean", "std", "min", "max"] {
            assert!(summary["seat"][channel][stat].is_number(), "seat.{channel}.{stat}");
        }
    }
    assert_eq!(summary["run"]["rows"], 201);
    assert_eq!(summary["scenario"]["motion"]["speed_kmh"], 20.0);
    // The peak of the summary is the largest |value| of the column in the file.
    let peak = rows.iter().map(|r| r[az_col].abs()).fold(0.0, f64::max);
    // (serde_json's default float parsing may be off by an ulp, hence the tolerance.)
    let summary_peak = summary["seat"]["driver_az"]["peak"].as_f64().unwrap();
    assert!((summary_peak - peak).abs() <= 1e-12 * peak, "{summary_peak} vs {peak}");
    for plot in ["hull.svg", "seat.svg", "wheels.svg"] {
        let svg = std::fs::read_to_string(out.join(plot)).unwrap();
        assert!(svg.starts_with("<svg"), "{plot}");
    }
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn a_run_reproduces_bit_for_bit() {
    // On a random road, so that the seed matters: same seed, same bytes; another seed, others.
    let road = SHORT.replace("type = \"flat\"", "type = \"iso8608\"\nclass = \"C\"");
    let (_a, out_a) = run_short(&road);
    let (_b, out_b) = run_short(&road);
    let (_c, out_c) = run_short(&road.replace("seed = 5", "seed = 6"));
    let a = std::fs::read(out_a.join("timeseries.csv")).unwrap();
    let b = std::fs::read(out_b.join("timeseries.csv")).unwrap();
    let c = std::fs::read(out_c.join("timeseries.csv")).unwrap();
    assert!(a == b, "timeseries.csv differs between two runs of the same scenario");
    assert!(a != c, "another seed gives another road");
}

#[test]
fn check_validates_without_writing() {
    let (dir, path) = scenario(SHORT);
    let out = trackride_in(dir.path(), &["run", path.to_str().unwrap(), "--check"]);
    assert_success(&out);
    assert!(stdout(&out).contains("ok"));
    assert!(!dir.path().join("trackride-out").exists());
}

#[test]
fn the_builtin_default_checks() {
    let dir = tempfile::tempdir().unwrap();
    let out = trackride_in(dir.path(), &["run", "--check"]);
    assert_success(&out);
    assert!(!dir.path().join("trackride-out").exists());
}

/// The default run's comfort section says what its daily figures assume and lists its shocks one
/// by one: the shot at 20 s and the ditch at 300 m (reached at 30 km/h after 36 s).
#[test]
fn the_default_run_reports_its_shocks_and_its_daily_exposure() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("out");
    let out = trackride_in(dir.path(), &["run", "--out", out_dir.to_str().unwrap(), "--quiet"]);
    assert_success(&out);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap()).unwrap();
    let comfort = &summary["comfort"];
    assert_eq!(comfort["health"]["daily_exposure_h"].as_f64(), Some(8.0));
    assert!(comfort["health"]["daily_assumption"].as_str().unwrap().contains("repeats for 8 h a day"));
    let shocks = comfort["shocks"].as_array().expect("comfort.shocks");
    let label = |e: &serde_json::Value| e["label"].as_str().unwrap().to_string();
    let fire = shocks.iter().find(|e| label(e).starts_with("fire")).expect("the shot");
    let ditch = shocks.iter().find(|e| label(e).starts_with("ditch")).expect("the ditch");
    let t = |e: &serde_json::Value| e["time_s"].as_f64().unwrap();
    assert!((20.0..22.0).contains(&t(fire)), "{fire}");
    // the front of the hull meets the ditch a few metres before the reference point does
    let reference_at_ditch = 300.0 / (30.0 / 3.6);
    assert!((t(ditch) - reference_at_ditch).abs() < 2.0, "{ditch}");
    for e in [fire, ditch] {
        assert!(e["peak_vertical_g"].as_f64().unwrap() > 0.0, "{e}");
        assert!(e["acceleration_dose"]["z"].as_f64().unwrap() > 0.0, "{e}");
        assert!(e["compression_dose_mpa"].as_f64().unwrap() > 0.0, "{e}");
    }
    // the ditch's shock is the record's largest: the whole-record NRMM peak is found in its window
    let whole = comfort["peak_vertical_g"].as_f64().unwrap();
    assert_eq!(ditch["peak_vertical_g"].as_f64().unwrap(), whole, "{ditch}");
}

#[test]
fn the_comfort_table_sets_the_daily_exposure() {
    // the seat record must reach the weightings' 200 Hz
    let text = format!(
        "{}\n[comfort]\ndaily_exposure_h = 2\n",
        SHORT.replace("output_rate = 100.0", "output_rate = 500.0")
    );
    let (_dir, out) = run_short(&text);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let h = &summary["comfort"]["health"];
    assert_eq!(h["daily_exposure_h"].as_f64(), Some(2.0));
    let (a8, kaw) = (h["a8"].as_f64().unwrap(), h["weighted_rms"].as_f64().unwrap());
    assert!((a8 - kaw * 0.5).abs() < 1e-12, "A(2 h) = k·a_w·(2/8)^½: {a8} vs {kaw}");
    assert_bad_input(
        &format!("{SHORT}\n[comfort]\ndaily_exposure_h = 30\n"),
        &["[comfort] daily_exposure_h"],
    );
}
