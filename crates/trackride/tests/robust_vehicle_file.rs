//! Vehicle files that cannot crash the binary: `trackride vehicle show PRESET`'s output, mutated
//! (lines deleted, duplicated, cut; values replaced by huge, tiny, non-finite or wrongly typed
//! ones; unknown keys and tables; deep nesting; invalid UTF-8), read by a scenario's
//! `[vehicle] file` (`run --check`, then a short run) and by `modes --vehicle-file`: each either
//! works or is refused with one line and exit code 2, and a refused or failed run writes nothing.

mod robust;

use std::path::Path;
use std::sync::OnceLock;

use proptest::prelude::*;
use proptest::sample::Index;
use robust::{
    apply, assert_no_files, check_then_out, config, describe, mutations, toml_mutation, trackride, verdict,
    Verdict,
};

/// `trackride vehicle show` of each preset.
fn shown() -> &'static [(String, Vec<u8>)] {
    static SHOWN: OnceLock<Vec<(String, Vec<u8>)>> = OnceLock::new();
    SHOWN.get_or_init(|| {
        ["mbt", "m113"]
            .iter()
            .map(|preset| {
                let dir = std::env::temp_dir();
                let out = trackride(&dir, &["vehicle", "show", preset], preset).unwrap();
                assert_eq!(out.code, Some(0), "{}", out.stderr);
                (format!("vehicle show {preset}"), out.stdout.into_bytes())
            })
            .collect()
    })
}

/// A 0.05 s ride on flat ground with the vehicle file `v.toml`.
const SCENARIO: &str =
    "duration = 0.05\noutput_rate = 100\n[vehicle]\nfile = \"v.toml\"\n[terrain]\ntype = \"flat\"\n";

fn write_case(dir: &Path, vehicle: &[u8]) {
    std::fs::write(dir.join("v.toml"), vehicle).unwrap();
    std::fs::write(dir.join("s.toml"), SCENARIO).unwrap();
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn mutated_vehicle_files_run_or_are_refused_in_one_line(
        which in any::<Index>(),
        muts in mutations(toml_mutation()),
    ) {
        let (name, text) = &shown()[which.index(shown().len())];
        let bytes = apply(text, &muts);
        let what = describe(name, &muts, &bytes);
        let dir = tempfile::tempdir().unwrap();
        write_case(dir.path(), &bytes);
        let (check, _) = check_then_out(dir.path(), &what)?;
        if check == Verdict::Ran {
            let out = trackride(dir.path(), &["run", "s.toml", "--out", "out", "--quiet"], &what)?;
            if verdict(&out, true, &what)? != Verdict::Ran {
                assert_no_files(&dir.path().join("out"), &what)?;
            }
        }
        let modes = trackride(dir.path(), &["modes", "--vehicle-file", "v.toml"], &what)?;
        verdict(&modes, false, &what)?;
    }
}

#[test]
fn the_shown_presets_pass_the_check() {
    for (name, text) in shown() {
        let dir = tempfile::tempdir().unwrap();
        write_case(dir.path(), text);
        let out = trackride(dir.path(), &["run", "s.toml", "--check"], name).unwrap();
        assert_eq!(verdict(&out, false, name).unwrap(), Verdict::Ran, "{name}: {}", out.stderr);
    }
}

#[test]
fn deep_nesting_in_a_vehicle_file_is_refused_in_one_line() {
    let base = String::from_utf8(shown()[0].1.clone()).unwrap();
    for (label, extra) in [
        ("200-level table", format!("[{}]\n", vec!["hull"; 200].join("."))),
        ("10k-deep array", format!("[hull]\ninertia = {}{}\n", "[".repeat(10_000), "]".repeat(10_000))),
        ("10k-deep inline table", format!("deep = {}1{}\n", "{a = ".repeat(10_000), "}".repeat(10_000))),
    ] {
        let dir = tempfile::tempdir().unwrap();
        write_case(dir.path(), format!("{base}{extra}").as_bytes());
        let out = trackride(dir.path(), &["run", "s.toml", "--check"], label).unwrap();
        assert!(matches!(verdict(&out, false, label).unwrap(), Verdict::Refused(_)), "{label}");
    }
}

/// Inputs the suite found defects with: a damping of 1e308 passed the checks, then the run
/// panicked on a NaN clamp bound and `modes` failed with exit code 1.
#[test]
fn regressions_found_by_the_suite_end_in_one_line() {
    let base = String::from_utf8(shown()[1].1.clone()).unwrap();
    let at = base.find("torsion_damping = ").unwrap();
    let end = at + base[at..].find('\n').unwrap();
    let text = format!("{}torsion_damping = 1e308{}", &base[..at], &base[end..]);
    let dir = tempfile::tempdir().unwrap();
    write_case(dir.path(), text.as_bytes());
    let out = trackride(dir.path(), &["run", "s.toml", "--out", "out", "--quiet"], "damping 1e308").unwrap();
    match verdict(&out, true, "damping 1e308").unwrap() {
        Verdict::Ran => {}
        _ => assert_no_files(&dir.path().join("out"), "damping 1e308").unwrap(),
    }
    let out = trackride(dir.path(), &["modes", "--vehicle-file", "v.toml"], "damping 1e308").unwrap();
    let v = verdict(&out, false, "damping 1e308").unwrap();
    assert!(matches!(v, Verdict::Ran | Verdict::Refused(_)), "{v:?}");
}

/// Sizes the suite found to crash or hang the binary: a wheel of radius 1e308 (an overflow sizing
/// the ground's envelope) and a gauge of 1e308 (the equilibrium's SVD never returning). Each is
/// refused in one line, exit 2, nothing written.
#[test]
fn sizes_found_by_the_suite_are_refused_in_one_line() {
    for (key, value) in [("wheel_radius = ", "1e308"), ("gauge = ", "1e308"), ("shoe_pitch = ", "1e308")] {
        let base = String::from_utf8(shown()[0].1.clone()).unwrap();
        let at = base.find(key).unwrap();
        let end = at + base[at..].find('\n').unwrap();
        let text = format!("{}{key}{value}{}", &base[..at], &base[end..]);
        let dir = tempfile::tempdir().unwrap();
        write_case(dir.path(), text.as_bytes());
        let what = format!("{key}{value}");
        let out = trackride(dir.path(), &["run", "s.toml", "--out", "out", "--quiet"], &what).unwrap();
        assert_eq!(out.code, Some(2), "{what}: {}", out.stderr);
        assert!(matches!(verdict(&out, true, &what).unwrap(), Verdict::Refused(_)), "{what}");
        assert_no_files(&dir.path().join("out"), &what).unwrap();
        let out = trackride(dir.path(), &["modes", "--vehicle-file", "v.toml"], &what).unwrap();
        assert_eq!(out.code, Some(2), "{what}: {}", out.stderr);
    }
}

/// A station's `arm_mass = 1e9` passes the vehicle file's checks; the eigen solver on a matrix
/// spanning 1e9 kg and 100 kg does not converge, and `modes` must say so rather than run for ever.
#[test]
fn modes_of_an_arm_of_1e9_kg_ends() {
    // the mbt's fourth station
    let base = String::from_utf8(shown()[0].1.clone()).unwrap();
    let at = base.match_indices("arm_mass = ").nth(3).unwrap().0;
    let end = at + base[at..].find('\n').unwrap();
    let text = format!("{}arm_mass = 1e9{}", &base[..at], &base[end..]);
    let dir = tempfile::tempdir().unwrap();
    write_case(dir.path(), text.as_bytes());
    let out = trackride(dir.path(), &["modes", "--vehicle-file", "v.toml"], "arm_mass 1e9").unwrap();
    verdict(&out, false, "arm_mass 1e9").unwrap();
}
