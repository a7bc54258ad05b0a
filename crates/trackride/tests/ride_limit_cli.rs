//! `trackride ride-limit` through the real binary.

mod common;
use common::{assert_success, stderr, trackride};

#[test]
fn bad_input_names_the_flag_and_creates_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("curve.csv");
    let csv = csv.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--vehicle", "tiger", "--rms", "1"], "--vehicle"),
        (&["--vehicle", "m113", "--rms", "1,x"], "--rms"),
        (&["--vehicle", "m113", "--rms", "-1"], "--rms"),
        (&["--vehicle", "m113", "--half-round", "0"], "--half-round"),
        (&["--vehicle", "m113", "--rms", "1", "--criterion", "jerk=2"], "--criterion"),
        (&["--vehicle", "m113", "--rms", "1", "--criterion", "peak=-2g"], "--criterion"),
        (&["--vehicle", "m113", "--rms", "1", "--seeds", "1.5"], "--seeds"),
        (&["--vehicle", "m113", "--rms", "1", "--distance", "0"], "--distance"),
        (&["--vehicle", "m113", "--rms", "1", "--min-speed", "30", "--max-speed", "20"], "--max-speed"),
        (&["--vehicle", "m113", "--rms", "1", "--tolerance", "-0.5"], "--tolerance"),
        (&["--vehicle", "m113", "--rms", "1", "--half-round", "5"], "--rms"),
        (&["--vehicle", "m113"], "--rms"),
    ];
    for (args, flag) in cases {
        let mut all = vec!["ride-limit"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--out", csv, "--quiet"]);
        let out = trackride(&all);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.starts_with("error: ") && err.contains(flag), "{args:?} should name {flag}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(!std::path::Path::new(csv).exists(), "{args:?} created the output");
    }
}

/// A coarse but real search: two roughness values far apart on the m113, one seed, 60 m runs.
/// Rougher ground must not allow a higher ride-limited speed (the NRMM curve falls).
#[test]
fn rougher_ground_gives_a_lower_ride_limited_speed() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("curve.csv");
    let svg = dir.path().join("curve.svg");
    let out = trackride(&[
        "ride-limit",
        "--vehicle",
        "m113",
        "--rms",
        "1,6",
        "--seeds",
        "1",
        "--distance",
        "60",
        "--min-speed",
        "5",
        "--max-speed",
        "60",
        "--tolerance",
        "7",
        "--dt",
        "0.002",
        "--out",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
        "--json",
        "--quiet",
    ]);
    assert_success(&out);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let points = doc["points"].as_array().unwrap();
    assert_eq!(points.len(), 2);
    assert_eq!(points[0]["rms_cm"].as_f64(), Some(1.0));
    assert_eq!(points[1]["rms_cm"].as_f64(), Some(6.0));
    let speeds: Vec<f64> = points.iter().map(|p| p["speed_kmh"].as_f64().unwrap()).collect();
    assert!(speeds.iter().all(|v| (5.0..=60.0).contains(v)), "{speeds:?}");
    assert!(speeds[1] <= speeds[0], "not monotonic: {speeds:?}");
    // 6 cm r.m.s. is very rough ground: the limit must lie inside the searched range, not at its top.
    assert!(speeds[1] < 60.0, "{speeds:?}");

    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("rms_cm,speed_kmh"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows, vec![vec![1.0, speeds[0]], vec![6.0, speeds[1]]]);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
}

#[test]
fn obstacle_json_uses_height_cm() {
    let out = trackride(&[
        "ride-limit",
        "--vehicle",
        "m113",
        "--half-round",
        "10",
        "--criterion",
        "peak=2.5g",
        "--min-speed",
        "5",
        "--max-speed",
        "40",
        "--tolerance",
        "10",
        "--dt",
        "0.002",
        "--json",
        "--quiet",
    ]);
    assert_success(&out);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let p = &doc["points"][0];
    assert_eq!(p["height_cm"].as_f64(), Some(10.0));
    assert!(p["speed_kmh"].as_f64().is_some() && p.get("rms_cm").is_none(), "{p}");
}
