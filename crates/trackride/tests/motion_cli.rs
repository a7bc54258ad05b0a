//! The motion commands driven through the real binary.

use std::path::Path;

mod common;
use common::{stderr, stdout, trackride};

/// A synthetic run: 20 s at 100 Hz of a 1 m/s² forward acceleration from t = 2 s plus a 2 Hz
/// heave vibration of 1.5 m/s² and a small roll oscillation.
fn write_run(dir: &Path) {
    let mut text = String::from(
        "t,s,speed,hull_x,hull_y,hull_z,roll,pitch,yaw,driver_ax,driver_ay,driver_az,driver_wx,driver_wy,driver_wz,extra\n",
    );
    for i in 0..2000 {
        let t = i as f64 * 0.01;
        let ax = if t >= 2.0 { 1.0 } else { 0.0 };
        let az = 9.80665 + 1.5 * (2.0 * std::f64::consts::PI * 2.0 * t).sin();
        let wx = 0.05 * (2.0 * std::f64::consts::PI * 0.8 * t).sin();
        text.push_str(&format!("{t},0,0,0,0,0,0,0,0,{ax},0,{az},{wx},0,0,7\n"));
    }
    std::fs::write(dir.join("timeseries.csv"), text).unwrap();
}

#[test]
fn cue_writes_platform_csv_json_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    write_run(dir.path());
    let out = trackride(&["cue", dir.path().to_str().unwrap(), "--quiet"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let csv = std::fs::read_to_string(dir.path().join("platform.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().starts_with("t,surge,sway,heave,roll,pitch,yaw,l1,l2,l3,l4,l5,l6"));
    assert_eq!(lines.count(), 2000);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("cueing.json")).unwrap()).unwrap();
    let k = json["coefficient_of_adequacy"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&k), "{k}");
    assert!(json["limited_samples"]["samples"].as_u64().unwrap() == 2000);
    assert!(json["fidelity"]["channels"].as_array().unwrap().len() == 6);
    assert!(std::fs::read_to_string(dir.path().join("cueing.svg")).unwrap().starts_with("<svg"));
}

#[test]
fn cue_errors_are_one_line_exit_2_and_create_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = trackride(&["cue", dir.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("timeseries.csv"), "{}", stderr(&out));
    write_run(dir.path());
    let bad = dir.path().join("w.toml");
    std::fs::write(&bad, "[translational.surge]\ngain = 0.4\n\n[tilt]\nrate_limit = 3\n").unwrap();
    let out = trackride(&["cue", dir.path().to_str().unwrap(), "--washout", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("w.toml:5") && err.contains("rate_limit"), "{err}");
    // a wrong type names its table and key, as scenario errors do
    std::fs::write(&bad, "[translational.surge]\ngain = \"fast\"\n").unwrap();
    let out = trackride(&["cue", dir.path().to_str().unwrap(), "--washout", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.contains("w.toml:2") && err.contains("[translational.surge] gain:"), "{err}");
    std::fs::write(&bad, "[translational.heave]\nzeta = -1\n").unwrap();
    let out = trackride(&["cue", dir.path().to_str().unwrap(), "--washout", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("translational.heave.zeta"), "{}", stderr(&out));
    let out = trackride(&["cue", dir.path().to_str().unwrap(), "--platform", "nope"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--platform"));
    assert!(!dir.path().join("platform.csv").exists());
}

#[test]
fn platform_geometry_ik_and_fk_agree_through_the_cli() {
    let out = trackride(&["platform", "geometry", "--json"]);
    assert!(out.status.success());
    let g: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let h = g["neutral_height"].as_f64().unwrap();
    let base = g["base_joints"].as_array().unwrap();
    let plat = g["platform_joints"].as_array().unwrap();
    assert_eq!(base.len(), 6);
    // Leg i from base joint i to platform joint i: recompute the neutral length from the JSON.
    let xyz = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array().unwrap().iter().map(|c| c.as_f64().unwrap()).collect()
    };
    let neutral: Vec<f64> = (0..6)
        .map(|i| {
            let (b, p) = (xyz(&base[i]), xyz(&plat[i]));
            ((p[0] - b[0]).powi(2) + (p[1] - b[1]).powi(2) + (p[2] + h - b[2]).powi(2)).sqrt()
        })
        .collect();
    let out = trackride(&["platform", "ik", "--pose", "0,0,0,0,0,0", "--json"]);
    let legs: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    for i in 0..6 {
        assert!((legs["legs"][i].as_f64().unwrap() - neutral[i]).abs() < 1e-12);
    }
    let pose = "0.1,-0.05,-0.04,0.05,-0.1,0.2";
    let out = trackride(&["platform", "ik", "--pose", pose, "--json"]);
    let legs: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let list: Vec<String> = (0..6).map(|i| format!("{}", legs["legs"][i].as_f64().unwrap())).collect();
    let out = trackride(&["platform", "fk", "--legs", &list.join(","), "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let back: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let expected: Vec<f64> = pose.split(',').map(|v| v.parse().unwrap()).collect();
    for i in 0..6 {
        assert!((back["pose"][i].as_f64().unwrap() - expected[i]).abs() < 1e-9);
    }
    let out = trackride(&["platform", "ik", "--pose", "0.1,0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--pose"));
    let out = trackride(&["platform", "fk", "--legs", "0.1,5,0.1,5,0.1,5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--legs"));
    let out = trackride(&["platform", "list"]);
    assert!(stdout(&out).contains("6dof2000e (default)"));
}

#[test]
fn requirements_over_two_runs() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    write_run(a.path());
    write_run(b.path());
    let out = trackride(&["requirements", a.path().to_str().unwrap(), b.path().to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let r: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    assert_eq!(r["requirements"]["samples"].as_u64().unwrap(), 4000);
    let heave = &r["requirements"]["needs"][2];
    // The 2 Hz vibration holds nearly all the heave power.
    assert!((heave["bandwidth_90"].as_f64().unwrap() - 2.0).abs() < 0.3, "{heave}");
    let out = trackride(&["requirements", a.path().to_str().unwrap()]);
    assert!(out.status.success());
    assert!(stdout(&out).contains("heave"));
}
