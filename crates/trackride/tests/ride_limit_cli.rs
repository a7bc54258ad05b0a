//! `trackride ride-limit` through the real binary.

mod common;
use common::{assert_success, stderr, trackride};

#[test]
fn bad_input_names_the_flag_and_creates_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("curve.csv");
    let csv = csv.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--vehicle", "tiger", "--rms", "0.01"], "--vehicle"),
        (&["--vehicle", "m113", "--rms", "0.01,x"], "--rms"),
        (&["--vehicle", "m113", "--rms", "-0.01"], "--rms"),
        (&["--vehicle", "m113", "--rms", "2.54"], "--rms"),
        (&["--vehicle", "m113", "--half-round", "0"], "--half-round"),
        (&["--vehicle", "m113", "--rms", "0.01", "--rms-definition", "raw"], "--rms-definition"),
        (&["--vehicle", "m113", "--rms", "0.01", "--criterion", "jerk=2"], "--criterion"),
        (&["--vehicle", "m113", "--rms", "0.01", "--criterion", "peak=-2g"], "--criterion"),
        (&["--vehicle", "m113", "--rms", "0.01", "--seeds", "1.5"], "--seeds"),
        (&["--vehicle", "m113", "--rms", "0.01", "--distance", "0"], "--distance"),
        (&["--vehicle", "m113", "--rms", "0.01", "--min-speed", "30", "--max-speed", "20"], "--max-speed"),
        (&["--vehicle", "m113", "--rms", "0.01", "--tolerance", "-0.5"], "--tolerance"),
        (&["--vehicle", "m113", "--rms", "0.01", "--grid", "0"], "--grid"),
        (&["--vehicle", "m113", "--rms", "0.01", "--half-round", "0.05"], "--rms"),
        (&["--vehicle-file", "tank.toml", "--rms", "0.01"], "--vehicle-file"),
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

/// A coarse but real search over 0.5 to 3 in of NRMM roughness on both presets, one seed, 60 m
/// runs at 1 ms: rougher ground must not allow a higher ride-limited speed (the NRMM curve falls),
/// and 3 in must not be above the range. The range starts at the command's default 2 km/h: the
/// m113 preset's limit on 2 and 3 in lies at 7 and 3.5 km/h (docs/ride-limit.md). The curve file
/// holds every run of the search, the plot both panels.
#[test]
fn rougher_ground_gives_a_lower_ride_limited_speed_on_both_presets() {
    for preset in ["m113", "mbt"] {
        let dir = tempfile::tempdir().unwrap();
        let (csv, curve, svg) =
            (dir.path().join("limit.csv"), dir.path().join("curve.csv"), dir.path().join("p.svg"));
        let out = trackride(&[
            "ride-limit",
            "--vehicle",
            preset,
            "--rms",
            "0.0127,0.0254,0.0508,0.0762",
            "--seeds",
            "1",
            "--distance",
            "60",
            "--min-speed",
            "2",
            "--max-speed",
            "60",
            "--grid",
            "4",
            "--tolerance",
            "2",
            "--dt",
            "0.001",
            "--out",
            csv.to_str().unwrap(),
            "--curve",
            curve.to_str().unwrap(),
            "--plot",
            svg.to_str().unwrap(),
            "--json",
            "--quiet",
        ]);
        assert_success(&out);
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
        assert_eq!(doc["rms_definition"], "nrmm");
        let points = doc["points"].as_array().unwrap();
        assert_eq!(points.len(), 4);
        assert_eq!(points[1]["rms_cm"].as_f64(), Some(2.54));
        let speeds: Vec<f64> = points.iter().map(|p| p["speed_kmh"].as_f64().unwrap()).collect();
        assert!(speeds.iter().all(|v| (2.0..=60.0).contains(v)), "{preset}: {speeds:?}");
        assert!(speeds.windows(2).all(|w| w[1] <= w[0]), "{preset}: not falling: {speeds:?}");
        assert!(speeds[3] < speeds[0] && points[3]["above_range"] == false, "{preset}: {speeds:?}");
        for p in points.iter().filter(|p| p["above_range"] == false && p["below_range"] == false) {
            // the value at the limit keeps the 6 W criterion; one seed is its own spread
            assert!(p["value_at_limit"].as_f64().unwrap() <= 6.0, "{p}");
            assert_eq!(p["seed_limits_kmh"][0], p["speed_kmh"]);
        }

        let text = std::fs::read_to_string(&csv).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("rms_cm,speed_kmh"));
        assert_eq!(lines.count(), 4);

        let text = std::fs::read_to_string(&curve).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("rms_cm,speed_kmh,value,seed"));
        let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
        // the whole grid 2, 6, .., 58 and 60 km/h for every roughness, plus the bisection points
        for cm in [1.27, 2.54, 5.08, 7.62] {
            let on_grid = |v: f64| v == 60.0 || (v - 2.0) % 4.0 == 0.0;
            let grid = rows.iter().filter(|r| r[0] == cm && on_grid(r[1])).count();
            assert_eq!(grid, 16, "{preset} {cm} cm");
        }
        // every speed at or below a limit found in range passes (below the range none does: the
        // slowest speed fails), and the criterion is larger on rougher ground at the same speed
        // (absorbed power grows with the square of the roughness)
        for ((cm, limit), p) in [1.27, 2.54, 5.08, 7.62].iter().zip(&speeds).zip(points) {
            let tried = rows.iter().filter(|r| r[0] == *cm && r[1] <= *limit);
            if p["below_range"] == true {
                assert!(tried.clone().all(|r| r[2] > 6.0), "{preset} {cm} cm: {p}");
            } else {
                assert!(tried.clone().all(|r| r[2] <= 6.0), "{preset} {cm} cm: {p}");
            }
        }
        let at = |cm: f64, v: f64| rows.iter().find(|r| r[0] == cm && r[1] == v).unwrap()[2];
        assert!(at(7.62, 18.0) > at(1.27, 18.0));

        let svg = std::fs::read_to_string(&svg).unwrap();
        assert!(svg.contains("<svg") && svg.contains("Criterion against speed"), "{preset}");
    }
}

#[test]
fn obstacle_json_uses_height_cm() {
    let out = trackride(&[
        "ride-limit",
        "--vehicle",
        "m113",
        "--half-round",
        "0.1",
        "--criterion",
        "peak=2.5g",
        "--min-speed",
        "5",
        "--max-speed",
        "40",
        "--grid",
        "10",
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
    assert_eq!(doc["seeds"], 1);
}
