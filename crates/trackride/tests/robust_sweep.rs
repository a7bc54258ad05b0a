//! Sweep specs that cannot crash the binary: small specs (a base scenario file or an inline
//! `[scenario]`, a `[grid]`, a `[random]` table), mutated like the other suites' inputs, are
//! either checked (`sweep SPEC --check`) and run, or refused with one line and exit code 2, and a
//! refused or failed sweep leaves its output folder empty.

mod robust;

use std::path::Path;

use proptest::prelude::*;
use proptest::sample::Index;
use robust::{
    apply, assert_no_files, config, describe, files_under, mutations, toml_mutation, trackride, verdict,
    Verdict,
};

/// The base scenario the file-based spec names: 0.05 s on flat ground.
const BASE: &str =
    "duration = 0.05\noutput_rate = 100\n[vehicle]\npreset = \"m113\"\n[terrain]\ntype = \"flat\"\n";

const SPECS: &[(&str, &str)] = &[
    (
        "file spec",
        "scenario = \"base.toml\"\nseed = 5\n[grid]\n\"motion.speed_kmh\" = [10, 20]\nseed = [1, 2]\n\
         [random]\nsamples = 2\n\"vehicle.damper_scale\" = { uniform = [0.5, 1.5] }\n",
    ),
    (
        "inline spec",
        "[scenario]\nduration = 0.05\noutput_rate = 50\n[scenario.vehicle]\npreset = \"mbt\"\n\
         [scenario.terrain]\ntype = \"iso8608\"\nclass = \"C\"\nlength = 40\n\
         [grid]\n\"terrain.class\" = [\"B\", \"D\"]\n\
         [random]\nsamples = 2\n\"vehicle.mass\" = { normal = [45000, 1000] }\n\
         \"motion.speed_kmh\" = { choice = [10, 15] }\n",
    ),
];

fn write_case(dir: &Path, spec: &[u8]) {
    std::fs::write(dir.join("base.toml"), BASE).unwrap();
    std::fs::write(dir.join("spec.toml"), spec).unwrap();
}

proptest! {
    #![proptest_config(config(160))]

    #[test]
    fn mutated_sweep_specs_run_or_are_refused_in_one_line(
        which in any::<Index>(),
        muts in mutations(toml_mutation()),
    ) {
        let (name, text) = SPECS[which.index(SPECS.len())];
        let bytes = apply(text.as_bytes(), &muts);
        let what = describe(name, &muts, &bytes);
        let dir = tempfile::tempdir().unwrap();
        write_case(dir.path(), &bytes);
        let check = trackride(dir.path(), &["sweep", "spec.toml", "--out", "out", "--check"], &what)?;
        match verdict(&check, false, &what)? {
            Verdict::Refused(line) => {
                assert_no_files(&dir.path().join("out"), &what)?;
                let out = trackride(dir.path(), &["sweep", "spec.toml", "--out", "out", "--quiet", "--jobs", "1"], &what)?;
                prop_assert_eq!(verdict(&out, false, &what)?, Verdict::Refused(line), "--check and a sweep disagree on {}", what);
                assert_no_files(&dir.path().join("out"), &what)?;
            }
            Verdict::Ran => {
                assert_no_files(&dir.path().join("out"), &what)?;
                let out = trackride(dir.path(), &["sweep", "spec.toml", "--out", "out", "--quiet", "--jobs", "1"], &what)?;
                match verdict(&out, true, &what)? {
                    Verdict::Ran => {
                        let files = files_under(&dir.path().join("out"));
                        prop_assert!(files.iter().any(|f| f == Path::new("results.csv")), "no results.csv on {}", what);
                    }
                    _ => assert_no_files(&dir.path().join("out"), &what)?,
                }
            }
            Verdict::Failed(_) => unreachable!("not allowed for --check"),
        }
    }
}

#[test]
fn the_unmutated_specs_sweep() {
    for (name, text) in SPECS {
        let dir = tempfile::tempdir().unwrap();
        write_case(dir.path(), text.as_bytes());
        let out =
            trackride(dir.path(), &["sweep", "spec.toml", "--out", "out", "--quiet", "--jobs", "1"], name)
                .unwrap();
        assert_eq!(verdict(&out, false, name).unwrap(), Verdict::Ran, "{name}: {}", out.stderr);
        assert!(dir.path().join("out/results.csv").exists(), "{name}");
    }
}
