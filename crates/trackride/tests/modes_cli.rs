//! `trackride modes` driven through the real binary.

mod common;
use common::{assert_success, stderr, stdout, trackride};

#[test]
fn json_has_the_documented_keys_and_consistent_decrements() {
    for preset in ["m113", "mbt"] {
        let out = trackride(&["modes", "--vehicle", preset, "--json"]);
        assert_success(&out);
        let value: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let modes = value["modes"].as_array().expect("modes array");
        assert!(modes.iter().any(|m| m["motion"] == "bounce"), "{preset} has a bounce mode");
        assert!(modes.iter().any(|m| m["motion"] == "pitch"), "{preset} has a pitch mode");
        for m in modes {
            for key in [
                "motion",
                "natural_frequency_hz",
                "damped_frequency_hz",
                "damping_ratio",
                "decrement",
                "log_decrement",
            ] {
                assert!(m.get(key).is_some(), "{preset}: mode lacks '{key}': {m}");
            }
            let zeta = m["damping_ratio"].as_f64().unwrap();
            let fn_hz = m["natural_frequency_hz"].as_f64().unwrap();
            match m["damped_frequency_hz"].as_f64() {
                // Underdamped: f_d = f_n·sqrt(1 − ζ²) and the logarithmic decrement 2πζ/sqrt(1 − ζ²).
                Some(fd) => {
                    assert!(zeta < 1.0);
                    assert!((fd - fn_hz * (1.0 - zeta * zeta).sqrt()).abs() <= 1e-6 * fn_hz.max(1.0), "{m}");
                    let log_dec = m["log_decrement"].as_f64().unwrap();
                    let expected = 2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt();
                    assert!((log_dec - expected).abs() <= 1e-6 * expected.max(1.0), "{m}");
                }
                None => {
                    assert!(m["decrement"].is_null() && m["log_decrement"].is_null(), "{m}");
                }
            }
        }
    }
}

#[test]
fn table_lists_the_modes() {
    let out = trackride(&["modes", "--vehicle", "mbt", "--speed", "20"]);
    assert_success(&out);
    let text = stdout(&out);
    assert!(text.contains("bounce") && text.contains("f_n (Hz)"), "{text}");
}

#[test]
fn unknown_preset_names_the_flag_and_lists_presets() {
    let out = trackride(&["modes", "--vehicle", "tiger"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert_eq!(err.trim_end().lines().count(), 1);
    assert!(err.contains("--vehicle") && err.contains("m113") && err.contains("mbt"), "{err}");
    let out = trackride(&["modes", "--vehicle", "mbt", "--speed", "-3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--speed"));
}
