//! `--platform-file`: a hexapod of its own geometry, checked against vector algebra done here; the
//! preset printed by `platform show` loads back bit for bit; bad files name file, line and key.

use std::path::Path;

mod common;
use common::{assert_success, stderr, stdout, trackride};

/// An irregular hexapod: no symmetry the preset's layout would assume.
const OWN: &str = r#"
name = "bench rig"
description = "an irregular test hexapod"

[geometry]
base_joints = [
    [-0.70, 0.25, 0.02],
    [-0.72, -0.21, 0.0],
    [0.15, -0.74, 0.01],
    [0.52, -0.50, 0.0],
    [0.55, 0.47, -0.01],
    [0.10, 0.76, 0.0],
]
platform_joints = [
    [-0.35, 0.30, 0.0],
    [-0.33, -0.28, 0.01],
    [-0.10, -0.42, 0.0],
    [0.41, -0.12, 0.0],
    [0.43, 0.10, -0.02],
    [-0.08, 0.45, 0.0],
]
neutral_height = 0.85
leg_min = 0.70
leg_max = 1.30
max_base_joint_angle = 1.2
max_platform_joint_angle = 1.4

[actuator]
velocity = 0.4
acceleration = 8.0

[limits]
excursion_min = [-0.2, -0.2, -0.15, -0.3, -0.3, -0.3]
excursion_max = [0.2, 0.2, 0.15, 0.3, 0.3, 0.3]
velocity = [0.4, 0.4, 0.3, 0.5, 0.5, 0.5]
acceleration_min = [-5.0, -5.0, -5.0, -8.0, -8.0, -8.0]
acceleration_max = [5.0, 5.0, 5.0, 8.0, 8.0, 8.0]
"#;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

/// Rz(yaw)·Ry(pitch)·Rx(roll), written out.
fn rotation(roll: f64, pitch: f64, yaw: f64) -> [[f64; 3]; 3] {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

#[test]
fn inverse_kinematics_of_an_own_geometry_matches_vector_algebra() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "rig.toml", OWN);
    let pose = [0.03, -0.02, 0.05, 0.04, -0.06, 0.08];
    let pose_text: Vec<String> = pose.iter().map(|v| v.to_string()).collect();
    let out =
        trackride(&["platform", "ik", "--platform-file", &file, "--pose", &pose_text.join(","), "--json"]);
    assert_success(&out);
    let json: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    let legs: Vec<f64> = json["legs"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();

    let base: Vec<[f64; 3]> = vec![
        [-0.70, 0.25, 0.02],
        [-0.72, -0.21, 0.0],
        [0.15, -0.74, 0.01],
        [0.52, -0.50, 0.0],
        [0.55, 0.47, -0.01],
        [0.10, 0.76, 0.0],
    ];
    let top: Vec<[f64; 3]> = vec![
        [-0.35, 0.30, 0.0],
        [-0.33, -0.28, 0.01],
        [-0.10, -0.42, 0.0],
        [0.41, -0.12, 0.0],
        [0.43, 0.10, -0.02],
        [-0.08, 0.45, 0.0],
    ];
    let r = rotation(pose[3], pose[4], pose[5]);
    let origin = [pose[0], pose[1], 0.85 + pose[2]];
    for i in 0..6 {
        let p = top[i];
        let rp: Vec<f64> = (0..3).map(|row| r[row][0] * p[0] + r[row][1] * p[1] + r[row][2] * p[2]).collect();
        let d: Vec<f64> = (0..3).map(|k| origin[k] + rp[k] - base[i][k]).collect();
        let expected = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        assert!((legs[i] - expected).abs() < 1e-9, "leg {}: {} vs {expected}", i + 1, legs[i]);
    }
    // And forward kinematics takes those legs back to the pose.
    let legs_text: Vec<String> = legs.iter().map(|v| v.to_string()).collect();
    let out =
        trackride(&["platform", "fk", "--platform-file", &file, "--legs", &legs_text.join(","), "--json"]);
    assert_success(&out);
    let json: serde_json::Value = serde_json::from_str(&stdout(&out)).unwrap();
    for (i, v) in json["pose"].as_array().unwrap().iter().enumerate() {
        assert!((v.as_f64().unwrap() - pose[i]).abs() < 1e-9, "axis {i}");
    }
}

#[test]
fn the_shown_preset_loads_to_the_identical_platform() {
    let dir = tempfile::tempdir().unwrap();
    let out = trackride(&["platform", "show", "6dof2000e"]);
    assert_success(&out);
    let file = write(dir.path(), "preset.toml", &stdout(&out));
    let from_file = trackride(&["platform", "geometry", "--platform-file", &file, "--json"]);
    let preset = trackride(&["platform", "geometry", "--platform", "6dof2000e", "--json"]);
    assert_success(&from_file);
    assert_success(&preset);
    // serde_json writes each f64 in its shortest exact form: equal text is equal bits.
    assert_eq!(stdout(&from_file), stdout(&preset));
    let out = trackride(&["platform", "show", "nope"]);
    assert_eq!(out.status.code(), Some(2));
}

fn bad(text: &str, expected: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "rig.toml", text);
    let out = trackride(&["platform", "geometry", "--platform-file", &file]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    for part in expected {
        assert!(err.contains(part), "'{part}' missing from {err}");
    }
}

#[test]
fn bad_platform_files_name_file_line_and_key() {
    let line_of = |needle: &str| OWN.lines().position(|l| l.starts_with(needle)).unwrap() + 1;
    bad(
        &OWN.replace("leg_min = 0.70", "leg_min = 0.70\nstroke = 0.6"),
        &[&format!("rig.toml:{}:", line_of("leg_min") + 1), "[geometry]", "unknown key 'stroke'"],
    );
    bad(&OWN.replace("acceleration = 8.0\n", ""), &["rig.toml:", "missing key 'acceleration'"]);
    bad(
        &OWN.replace("leg_max = 1.30", "leg_max = 0.5"),
        &[&format!("rig.toml:{}:", line_of("leg_max")), "geometry.leg_max", "greater than leg_min"],
    );
    bad(
        &OWN.replace("velocity = 0.4\n", "velocity = -0.4\n"),
        &[&format!("rig.toml:{}:", line_of("velocity = 0.4")), "actuator.velocity"],
    );
    bad(
        &OWN.replace("neutral_height = 0.85", "neutral_height = \"high\""),
        &[&format!("rig.toml:{}:", line_of("neutral_height")), "neutral_height"],
    );
}

#[test]
fn a_run_cued_on_a_platform_file_replays_with_that_hexapod() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = write(dir.path(), "s.toml", "duration = 1.0\n[vehicle]\npreset = \"mbt\"\n");
    let run_dir = dir.path().join("run");
    let run_dir = run_dir.to_str().unwrap();
    assert_success(&trackride(&["run", &scenario, "--out", run_dir, "--quiet"]));
    let file = write(dir.path(), "own.toml", OWN);
    assert_success(&trackride(&["cue", run_dir, "--platform-file", &file, "--quiet"]));
    let cueing: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(Path::new(run_dir).join("cueing.json")).unwrap())
            .unwrap();
    assert_eq!(cueing["platform"], "bench rig");
    assert_eq!(cueing["geometry"]["base_joints"][0], serde_json::json!([-0.70, 0.25, 0.02]));
    assert_eq!(cueing["geometry"]["neutral_height"], 0.85);
    // `view` draws the file's hexapod from cueing.json (the name is no preset).
    let out = trackride(&["view", run_dir, "--quiet"]);
    assert_success(&out);
    let html = std::fs::read_to_string(Path::new(run_dir).join("view.html")).unwrap();
    assert!(html.contains("bench rig"));
}
