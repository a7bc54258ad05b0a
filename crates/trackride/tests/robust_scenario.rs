//! Scenario files that cannot crash the binary: the examples and a few tiny scenarios, mutated
//! (lines deleted, duplicated, cut; values replaced by huge, tiny, non-finite or wrongly typed
//! ones; unknown keys; deep nesting; invalid UTF-8), are either run or refused with one line and
//! exit code 2, quickly, and a refused or failed run leaves no file in its output folder.

mod robust;

use std::path::Path;
use std::sync::OnceLock;

use proptest::prelude::*;
use proptest::sample::Index;
use robust::{
    apply, assert_no_files, check_then_out, config, describe, files_under, mutations, toml_mutation,
    trackride, verdict, Verdict,
};

/// The scenario files of examples/, by name.
fn examples() -> &'static [(String, Vec<u8>)] {
    static EXAMPLES: OnceLock<Vec<(String, Vec<u8>)>> = OnceLock::new();
    EXAMPLES.get_or_init(|| {
        let dir = robust::repo_root().join("examples");
        let mut found: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
            .expect("examples/")
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
            // The tests copy an example elsewhere: its files (`path = "../..."`, relative to
            // examples/) are named from the repository's root instead.
            .map(|(name, bytes)| {
                let root = format!("path = \"{}/", robust::repo_root().display());
                let text = String::from_utf8(bytes).expect("examples are UTF-8");
                (name, text.replace("path = \"../", &root).into_bytes())
            })
            .collect();
        found.sort();
        assert!(found.len() >= 5, "the examples are there");
        found
    })
}

/// Short scenarios that use every table and most keys, cheap enough to run in full.
const TINY: &[(&str, &str)] = &[
    (
        "tiny-rough.toml",
        "duration = 0.2\ndt = 0.001\noutput_rate = 100\nseed = 3\n\
         [vehicle]\npreset = \"m113\"\ndamper_scale = 0.8\nseat = [1.0, 0.5, 1.2]\nshoe_excitation = false\nground_run_contact = false\n\
         [terrain]\ntype = \"iso8608\"\nclass = \"C\"\nlength = 60\nspacing = 0.05\n\
         [[terrain.obstacles]]\ntype = \"half_round\"\nat = 2.0\nradius = 0.2\ntrack = \"left\"\n\
         [[terrain.obstacles]]\ntype = \"sine\"\nat = 10\namplitude = 0.05\nwavelength = 2\ncount = 3\n\
         [motion]\nspeed_points = [\n  [0, 20],\n  [0.1, 25],\n]\ncurvature = [[0, 0], [5, 0.01]]\n\
         max_acceleration = 1.5\nmax_deceleration = 4\n\
         [[events]]\ntype = \"blast\"\nat = 0.1\nimpulse = 1000\npoint = [0, 0, 0.5]\ndirection = [0, 0, 1]\n\
         [comfort]\ndaily_exposure_h = 4\n",
    ),
    (
        "tiny-obstacles.toml",
        "duration = 0.2\noutput_rate = 50\n\
         [vehicle]\npreset = \"mbt\"\nmass = 45000\n\
         [terrain]\ntype = \"flat\"\n\
         [[terrain.obstacles]]\ntype = \"ditch\"\nat = 3\nwidth = 1.5\ndepth = 0.4\nwall_slope = 1.5\n\
         [[terrain.obstacles]]\ntype = \"trapezoid\"\nat = 8\nheight = 0.2\ntop_length = 1\nramp_length = 0.5\n\
         [[terrain.obstacles]]\ntype = \"step\"\nat = 15\nheight = -0.1\ntrack = \"right\"\n\
         [[terrain.obstacles]]\ntype = \"grade\"\nat = 20\npercent = 5\n\
         [motion]\nspeed_kmh = 30\n\
         [[events]]\ntype = \"fire\"\nat = 0.05\nturret_azimuth_deg = 30\ngun_elevation_deg = 5\n",
    ),
    (
        "tiny-rms.toml",
        "duration = 0.1\ndt = 0.0005\noutput_rate = 200\n\
         [vehicle]\npreset = \"mbt\"\n\
         [terrain]\ntype = \"iso8608\"\nrms = 0.02\nrms_definition = \"detrended\"\nwaviness = 2.5\n\
         [motion]\nspeed_kmh = 10\n",
    ),
];

/// Steps above which an accepted mutant is not run in full (it would only test the model's speed).
const RUN_STEPS: u64 = 2_000;

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn mutated_examples_are_checked_or_refused_in_one_line(
        which in any::<Index>(),
        muts in mutations(toml_mutation()),
    ) {
        let (name, text) = &examples()[which.index(examples().len())];
        let bytes = apply(text, &muts);
        let what = describe(name, &muts, &bytes);
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("s.toml"), &bytes).unwrap();
        check_then_out(dir.path(), &what)?;
    }

    #[test]
    fn mutated_tiny_scenarios_run_or_write_nothing(
        which in any::<Index>(),
        muts in mutations(toml_mutation()),
    ) {
        let (name, text) = TINY[which.index(TINY.len())];
        let bytes = apply(text.as_bytes(), &muts);
        let what = describe(name, &muts, &bytes);
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("s.toml"), &bytes).unwrap();
        let (v, steps) = check_then_out(dir.path(), &what)?;
        if v == Verdict::Ran && steps.is_some_and(|s| s <= RUN_STEPS) {
            let out = trackride(dir.path(), &["run", "s.toml", "--out", "out", "--quiet"], &what)?;
            match verdict(&out, true, &what)? {
                Verdict::Ran => {
                    let files = files_under(&dir.path().join("out"));
                    for f in ["timeseries.csv", "summary.json"] {
                        prop_assert!(files.iter().any(|p| p == Path::new(f)), "no {} after a run on {}", f, what);
                    }
                }
                Verdict::Refused(_) | Verdict::Failed(_) => assert_no_files(&dir.path().join("out"), &what)?,
            }
        }
    }
}

#[test]
fn the_unmutated_bases_pass_the_check() {
    for (name, text) in examples()
        .iter()
        .map(|(n, t)| (n.as_str(), t.as_slice()))
        .chain(TINY.iter().map(|(n, t)| (*n, t.as_bytes())))
    {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("s.toml"), text).unwrap();
        let out = trackride(dir.path(), &["run", "s.toml", "--check"], name).unwrap();
        assert_eq!(verdict(&out, false, name).unwrap(), Verdict::Ran, "{name}: {}", out.stderr);
    }
}

/// Nesting far deeper than any scenario has: refused in one line, no stack overflow.
#[test]
fn deep_nesting_is_refused_in_one_line() {
    let base = "duration = 1\n[vehicle]\npreset = \"mbt\"\n";
    let deep_tables = format!("{base}[{}]\n", vec!["a"; 200].join("."));
    let deep_dotted = format!("{}{} = 1\n", base, vec!["a"; 200].join("."));
    let deep_array = format!("deep = {}{}\n{base}", "[".repeat(10_000), "]".repeat(10_000));
    let deep_inline = format!("deep = {}1{}\n{base}", "{a = ".repeat(10_000), "}".repeat(10_000));
    let deep_value =
        format!("duration = {}1{}\n[vehicle]\npreset = \"mbt\"\n", "[".repeat(10_000), "]".repeat(10_000));
    for (label, text) in [
        ("200-level table header", deep_tables),
        ("200-level dotted key", deep_dotted),
        ("10k-deep array", deep_array),
        ("10k-deep inline table", deep_inline),
        ("10k-deep array as a value", deep_value),
    ] {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("s.toml"), &text).unwrap();
        let out = trackride(dir.path(), &["run", "s.toml", "--check"], label).unwrap();
        let v = verdict(&out, false, label).unwrap();
        assert!(matches!(v, Verdict::Refused(_)), "{label}: {v:?}");
    }
}

#[test]
fn invalid_utf8_is_refused_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), b"duration = 1\n[vehicle]\npreset = \"mb\xfft\"\n").unwrap();
    let out = trackride(dir.path(), &["run", "s.toml", "--out", "out"], "invalid UTF-8").unwrap();
    let v = verdict(&out, false, "invalid UTF-8").unwrap();
    assert!(matches!(&v, Verdict::Refused(line) if line.contains("s.toml")), "{v:?}");
    assert_no_files(&dir.path().join("out"), "invalid UTF-8").unwrap();
}

/// Inputs at the edges the suites above probe, each refused in one line that names the key.
#[test]
fn regressions_found_by_the_suites_are_refused_in_one_line() {
    let cases: &[(&str, &str)] = &[
        // a quoted value with a line break must not spread the message over two lines
        ("duration = 1\n[vehicle]\npreset = '''\nmulti\nline'''\n", "[vehicle] preset: unknown vehicle preset 'multi\\nline'"),
        // a derived course of 1e9 s at 30 km/h took all memory (allocation abort)
        ("duration = 1e9\n[vehicle]\npreset = \"mbt\"\n", "s.toml:1: duration:"),
        // the course length overflowed (panic)
        ("duration = 2\n[vehicle]\npreset = \"mbt\"\n[terrain]\nlength = 1e308\n", "s.toml:5: [terrain] length:"),
        ("duration = 2\n[vehicle]\npreset = \"mbt\"\n[motion]\nspeed_kmh = 1e308\n", "s.toml:5: [motion] speed_kmh:"),
        // passed the checks, then overflowed the step count (panic) or ran for ever
        ("duration = 2\ndt = 1e-300\n[vehicle]\npreset = \"mbt\"\n", "s.toml:2: dt:"),
        // a bad row of a multi-line array named no key
        (
            "duration = 2\n[vehicle]\npreset = \"mbt\"\n[motion]\nspeed_points = [\n  [0, 10],\n  [1, \"x\"],\n]\n",
            "s.toml:7: [motion] speed_points: invalid type",
        ),
    ];
    for (text, expected) in cases {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("s.toml"), text).unwrap();
        let (v, _) = check_then_out(dir.path(), text).unwrap();
        match v {
            Verdict::Refused(line) => assert!(line.contains(expected), "{text}: {line}"),
            other => panic!("{text}: {other:?}"),
        }
    }
}

/// A vehicle of 1e-300 kg passes the checks and is thrown off the course; the 3D view's terrain
/// strip over that span once overflowed its sample count (panic). The run ends normally or in one
/// line.
#[test]
fn a_feather_weight_vehicle_runs_or_fails_in_one_line() {
    let (_, base) = TINY.iter().find(|(name, _)| *name == "tiny-obstacles.toml").unwrap();
    let text = base.replace("mass = 45000", "mass = 1e-300");
    assert_ne!(&text, base);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), &text).unwrap();
    let out = trackride(dir.path(), &["run", "s.toml", "--out", "out", "--quiet"], "mass 1e-300").unwrap();
    match verdict(&out, true, "mass 1e-300").unwrap() {
        Verdict::Ran => {}
        _ => assert_no_files(&dir.path().join("out"), "mass 1e-300").unwrap(),
    }
}
