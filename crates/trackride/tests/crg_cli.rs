//! OpenCRG roads through the real binary: `terrain import-crg`, bad files (exit 2, one line naming
//! file and line, no output), and a scenario on a curved CRG road driving along its reference line.

use std::path::{Path, PathBuf};

mod common;
use common::{assert_success, stderr, trackride};

fn sample(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../terrain/tests/data/crg").join(name)
}

fn read_csv(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("s,z_left,z_right"));
    lines.map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect()
}

#[test]
fn import_writes_both_track_lines() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.csv");
    let o = trackride(&[
        "terrain",
        "import-crg",
        sample("handmade_straight.crg").to_str().unwrap(),
        "--gauge",
        "1.5",
        "--track-offset",
        "0.25",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_success(&o);
    let rows = read_csv(&out);
    assert_eq!(rows.len(), 23);
    // Row 3 of the file (u = 2 m): long sections 0.0 0.0 0.0111111 0.0111111 0.0111111 0.0 0.0 at
    // v = -1.5 .. 1.5 step 0.5. Left track at v = 1.0: 0; right track at v = -0.5: 0.0111111.
    assert_eq!(rows[2][0], 2.0);
    assert_eq!(rows[2][1], 0.0);
    assert!((rows[2][2] - 0.0111111).abs() < 1e-12, "{:?}", rows[2]);
}

fn bad_file(text: &str, expected: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let crg = dir.path().join("bad.crg");
    std::fs::write(&crg, text).unwrap();
    let out = dir.path().join("p.csv");
    let o = trackride(&[
        "terrain",
        "import-crg",
        crg.to_str().unwrap(),
        "--gauge",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    for part in expected {
        assert!(err.contains(part), "'{part}' missing from {err}");
    }
    assert!(!out.exists(), "no output for a bad file");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "no temporary file left");
}

#[test]
fn bad_files_name_file_and_line() {
    let good = std::fs::read_to_string(sample("handmade_straight.crg")).unwrap();
    let line_of = |needle: &str| good.lines().position(|l| l.starts_with(needle)).unwrap() + 1;

    // Truncated data: the last record cut in half.
    let cut = &good[..good.trim_end().len() - 40];
    let last_line = cut.lines().count();
    bad_file(cut, &["bad.crg:", &format!(":{last_line}:"), "truncated"]);

    // No $ROAD_CRG block.
    let start = good.find("$ROAD_CRG").unwrap();
    let end = good.find("$KD_Definition").unwrap();
    let no_block = format!("{}{}", &good[..start], &good[end..]);
    let marker = no_block.lines().position(|l| l.starts_with("$$$$")).unwrap() + 1;
    bad_file(&no_block, &[&format!("bad.crg:{marker}:"), "no $ROAD_CRG block"]);

    // Inconsistent increments: 7 long sections cannot span -1.5..1.5 at 0.4 m.
    let bad_inc = good.replace("LONG_SECTION_V_INCREMENT = 0.50", "LONG_SECTION_V_INCREMENT = 0.40");
    assert_ne!(bad_inc, good);
    bad_file(
        &bad_inc,
        &[&format!("bad.crg:{}:", line_of("LONG_SECTION_V_INCREMENT")), "inconsistent increments"],
    );

    // A NaN marker under the right track (v = -1 m, long section 2) on the record of u = 5 m.
    let data = line_of("$$$$");
    let target = data + 6;
    let lines: Vec<&str> = good.lines().collect();
    let holed_line = format!("{}**********{}", &lines[target - 1][..10], &lines[target - 1][20..]);
    let mut holed: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    holed[target - 1] = holed_line;
    bad_file(&holed.join("\n"), &[&format!("bad.crg:{target}:"), "NaN", "right track"]);
}

/// The CRG circle's heading (its phi channel, read here from the file's first data column) at
/// the path distance s: the polygon's segment headings, unwrapped, between segment midpoints.
fn circle_heading(s: f64) -> f64 {
    let text = std::fs::read_to_string(sample("handmade_circle.crg")).unwrap();
    let data = text.split_once("$$$$").unwrap().1;
    let mut phi: Vec<f64> = data
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .skip(1)
        .map(|l| l[..10].trim().parse().unwrap())
        .collect();
    for i in 1..phi.len() {
        while phi[i] - phi[i - 1] > std::f64::consts::PI {
            phi[i] -= std::f64::consts::TAU;
        }
        while phi[i] - phi[i - 1] < -std::f64::consts::PI {
            phi[i] += std::f64::consts::TAU;
        }
    }
    let inc = 10.0;
    let x = (s / inc - 0.5).clamp(0.0, (phi.len() - 1) as f64);
    let i = (x.floor() as usize).min(phi.len() - 2);
    let f = x - i as f64;
    phi[i] + f * (phi[i + 1] - phi[i]) - phi[0]
}

#[test]
fn a_curved_crg_road_steers_the_vehicle_along_its_reference_line() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("crg.toml");
    let text = format!(
        "duration = 24.0\ndt = 0.001\noutput_rate = 50.0\n[vehicle]\npreset = \"mbt\"\n[terrain]\ntype = \"crg\"\n\
         path = \"{}\"\n[motion]\nspeed_kmh = 18.0\n",
        sample("handmade_circle.crg").display()
    );
    std::fs::write(&scenario, text).unwrap();
    let out_dir = dir.path().join("out");
    let o = trackride(&["run", scenario.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    assert_success(&o);
    let csv = std::fs::read_to_string(out_dir.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (s_col, yaw_col) = (col("s"), col("yaw"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect();
    let mut checked = 0;
    for row in rows.iter().step_by(50) {
        let (s, yaw) = (row[s_col], row[yaw_col]);
        if s < 15.0 {
            continue;
        }
        let expected = circle_heading(s);
        let diff =
            (yaw - expected + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        assert!(diff.abs() < 0.05, "s = {s} m: yaw {yaw} rad, reference line {expected} rad");
        checked += 1;
    }
    let last = rows.last().unwrap();
    assert!(last[s_col] > 100.0, "the run covered {} m", last[s_col]);
    assert!(checked > 10);
}

#[test]
fn a_crg_road_with_motion_curvature_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("crg.toml");
    let text = format!(
        "duration = 1.0\n[vehicle]\npreset = \"mbt\"\n[terrain]\ntype = \"crg\"\npath = \"{}\"\n[motion]\n\
         curvature = [[0, 0.01]]\n",
        sample("handmade_circle.crg").display()
    );
    std::fs::write(&scenario, text).unwrap();
    let o = trackride(&["run", scenario.to_str().unwrap(), "--out", dir.path().join("o").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("[motion] curvature"), "{}", stderr(&o));
}

#[test]
fn a_bad_crg_file_in_a_scenario_names_file_and_line_and_writes_nothing() {
    let good = std::fs::read_to_string(sample("handmade_straight.crg")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let crg = dir.path().join("bad.crg");
    let cut = &good[..good.trim_end().len() - 40];
    std::fs::write(&crg, cut).unwrap();
    let scenario = dir.path().join("crg.toml");
    let text = "duration = 1.0\n[vehicle]\npreset = \"mbt\"\n[terrain]\ntype = \"crg\"\npath = \"bad.crg\"\n";
    std::fs::write(&scenario, text).unwrap();
    let out_dir = dir.path().join("out");
    let o = trackride(&["run", scenario.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    let last_line = cut.lines().count();
    assert!(err.contains(&format!("bad.crg:{last_line}:")) && err.contains("truncated"), "{err}");
    assert!(!out_dir.exists(), "no output folder for a bad road");
}

#[test]
fn a_crg_key_error_names_the_scenario_line() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("crg.toml");
    let text = format!(
        "duration = 1.0\n[vehicle]\npreset = \"mbt\"\n[terrain]\ntype = \"crg\"\npath = \"{}\"\n[motion]\n\
         speed_kmh = 10.0\ncurvature = [[0, 0.01]]\n",
        sample("handmade_circle.crg").display()
    );
    std::fs::write(&scenario, text).unwrap();
    let o = trackride(&["run", scenario.to_str().unwrap(), "--check"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("crg.toml:9: [motion] curvature"), "{err}");
    let terrain =
        "duration = 1.0\n[vehicle]\npreset = \"mbt\"\n[terrain]\ntype = \"crg\"\npath = \"x.crg\"\ntrack_offset = nan\n";
    std::fs::write(&scenario, terrain).unwrap();
    let o = trackride(&["run", scenario.to_str().unwrap(), "--check"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("crg.toml:7: [terrain] track_offset"), "{err}");
}
