//! `trackride oscillator` driven through the real binary: a good run, and every kind of bad input
//! (exit code 2, one stderr line naming the flag, no output file created or touched).

use std::path::Path;
use std::process::Output;

mod common;
use common::{assert_success, stderr, trackride};

/// `trackride oscillator ARGS`.
fn oscillator(args: &[&str]) -> Output {
    trackride(&[&["oscillator"], args].concat())
}

#[test]
fn good_run_writes_csv_summary_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("osc.csv");
    let json = dir.path().join("osc.json");
    let svg = dir.path().join("osc.svg");
    let out = oscillator(&[
        "--duration",
        "2",
        "--dt",
        "0.01",
        "--x0",
        "-0.01,0,0",
        "--v0",
        "0,0.1,0",
        "--out",
        csv.to_str().unwrap(),
        "--summary",
        json.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
        "--monte-carlo",
        "50",
        "--damping-noise",
        "0.1",
        "--seed",
        "3",
    ]);
    assert_success(&out);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,x,y,z,vx,vy,vz,ax,ay,az"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 201);
    assert_eq!(rows[0][..7], [0.0, -0.01, 0.0, 0.0, 0.0, 0.1, 0.0]);
    assert!((rows[200][0] - 2.0).abs() < 1e-12);

    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let expected = [("x", "underdamped"), ("y", "critically_damped"), ("z", "underdamped")];
    for (axis, regime) in expected {
        let a = &summary["axes"][axis];
        assert_eq!(a["regime"], regime, "{axis}");
        for key in [
            "n",
            "k",
            "damping_ratio",
            "static_offset",
            "period",
            "decrement",
            "log_decrement",
            "settling_time",
        ] {
            assert!(a.get(key).is_some(), "axes.{axis}.{key} missing");
        }
    }
    assert!(summary["axes"]["y"]["period"].is_null());
    assert!(summary["axes"]["x"]["decrement"].as_f64().unwrap() > 0.0);
    // The static offset of x: Q cos 60° / c = 50 kN / 4 MN/m.
    assert!((summary["axes"]["x"]["static_offset"].as_f64().unwrap() - 0.0125).abs() < 1e-12);
    assert_eq!(summary["monte_carlo"]["runs"], 50);
    assert!(summary["monte_carlo"]["axes"]["z"]["settling_time"]["p95"].is_number());
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(plot.starts_with("<svg") && plot.contains("t (s)") && plot.contains("x (mm)"));
}

#[test]
fn demo_runs_with_no_flags_and_prints_the_summary() {
    let out = oscillator(&[]);
    assert_success(&out);
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["axes"]["y"]["regime"], "critically_damped");
}

#[test]
fn free_axis_and_force_vector() {
    let out = oscillator(&["--stiffness", "4e6,0,4e6", "--force-vector", "0,100,0", "--summary", "-"]);
    assert_success(&out);
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["axes"]["y"]["regime"], "free");
    assert!(summary["axes"]["y"]["static_offset"].is_null());
}

/// Runs with `args` plus `--out FILE` in a temp dir, twice: once where FILE does not exist (it must
/// not be created) and once where it holds old content (it must be untouched).
fn assert_rejected(args: &[&str], flag: &str) {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("out.csv");
    for existing in [false, true] {
        if existing {
            std::fs::write(&csv, "old").unwrap();
        }
        let mut all: Vec<&str> = args.to_vec();
        let csv_arg = csv.to_str().unwrap().to_string();
        all.extend(["--out", &csv_arg]);
        let out = oscillator(&all);
        let stderr = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.contains(flag), "{args:?} should name {flag}: {stderr}");
        if existing {
            assert_eq!(std::fs::read_to_string(&csv).unwrap(), "old", "{args:?} touched the file");
        } else {
            assert!(!csv.exists(), "{args:?} created the file");
        }
        let leftovers = std::fs::read_dir(dir.path()).unwrap().count();
        assert_eq!(leftovers, usize::from(existing), "{args:?} left files behind");
    }
}

#[test]
fn bad_inputs_exit_2_naming_the_flag_without_output() {
    let cases: &[(&[&str], &str)] = &[
        (&["--mass", "0"], "--mass"),
        (&["--mass", "-5"], "--mass"),
        (&["--mass", "nan"], "--mass"),
        (&["--mass", "inf"], "--mass"),
        (&["--stiffness", "-1"], "--stiffness"),
        (&["--stiffness", "1,2"], "--stiffness"),
        (&["--stiffness", "1,,2"], "--stiffness"),
        (&["--damping", "1,-2,3"], "--damping"),
        (&["--damping", "abc"], "--damping"),
        (&["--x0", "1,2,3,4"], "--x0"),
        (&["--v0", "0,NaN,0"], "--v0"),
        (&["--dt", "0"], "--dt"),
        (&["--dt", "-0.1"], "--dt"),
        (&["--dt", "5", "--duration", "1"], "--dt"),
        (&["--duration", "0"], "--duration"),
        (&["--force", "100"], "--force"),
        (&["--angles", "60,45,60"], "--angles"),
        (&["--force", "100", "--angles", "10,20,30"], "--angles"),
        (&["--force", "100", "--angles", "60,45"], "--angles"),
        (&["--force", "100", "--angles", "60,45,60", "--force-vector", "1,2,3"], "--force-vector"),
        (&["--force-vector", "1,2"], "--force-vector"),
        (&["--monte-carlo", "0"], "--monte-carlo"),
        (&["--monte-carlo", "10", "--damping-noise", "-0.1"], "--damping-noise"),
        (&["--seed", "3"], "--seed"),
        (&["--summary", "/nonexistent-folder/s.json"], "--summary"),
        (&["--plot", "/nonexistent-folder/p.svg"], "--plot"),
    ];
    for (args, flag) in cases {
        assert_rejected(args, flag);
    }
}

#[test]
fn output_in_a_missing_folder_is_rejected() {
    let out = oscillator(&["--out", "/nonexistent-folder/out.csv"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = stderr(&out);
    assert!(stderr.contains("--out") && stderr.lines().count() == 1, "{stderr}");
    assert!(!Path::new("/nonexistent-folder").exists());
}
