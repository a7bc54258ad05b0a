//! Motion inputs that cannot crash the binary: a washout file with every key and `trackride
//! platform show`'s platform file, mutated (lines deleted, duplicated, cut; values replaced by huge,
//! tiny, non-finite or wrongly typed ones; unknown keys and tables; deep nesting; invalid UTF-8),
//! read by `cue RUN_DIR --washout ... --platform-file ...` and `requirements RUN_DIR ... --json`.
//! Each case either works or is refused with one line and exit code 2, and a refused case writes
//! nothing into the run folder.

mod robust;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use proptest::prelude::*;
use robust::{
    apply, config, describe, files_under, mutations, short_run, toml_mutation, trackride, verdict, Verdict,
};

/// Every key of docs/motion.md's washout file, each table given once.
const WASHOUT: &str = "gravity = 9.80665\ntranslational_order = \"third\"\n\
[translational.surge]\ngain = 0.5\ninput_limit = 10.0\ninput_knee = 0.7\nomega = 2.5\nzeta = 1.0\nomega_b = 0.5\n\
[translational.sway]\ngain = 0.5\ninput_limit = 10.0\ninput_knee = 0.7\nomega = 2.5\nzeta = 1.0\nomega_b = 0.5\n\
[translational.heave]\ngain = 0.5\ninput_limit = 15.0\ninput_knee = 0.7\nomega = 4.0\nzeta = 1.0\nomega_b = 1.0\n\
[rotational.roll]\ngain = 0.6\ninput_limit = 1.0\nomega = 1.0\nzeta = 1.0\n\
[rotational.pitch]\ngain = 0.6\ninput_limit = 1.0\nomega = 1.0\nzeta = 1.0\n\
[rotational.yaw]\ngain = 0.6\ninput_limit = 1.0\nomega = 0.8\nzeta = 1.0\n\
[tilt]\nomega = 5.0\nzeta = 1.0\nrate_limit_deg_s = 3.0\nmax_angle_deg = 15.0\n";

/// `trackride platform show` of the default preset.
fn platform_file() -> &'static [u8] {
    static SHOWN: OnceLock<Vec<u8>> = OnceLock::new();
    SHOWN.get_or_init(|| {
        let out =
            trackride(&std::env::temp_dir(), &["platform", "show", "6dof2000e"], "platform show").unwrap();
        assert_eq!(out.code, Some(0), "{}", out.stderr);
        out.stdout.into_bytes()
    })
}

/// timeseries.csv of a short run over rough ground, written once.
fn timeseries() -> &'static [u8] {
    static RUN: OnceLock<Vec<u8>> = OnceLock::new();
    RUN.get_or_init(|| short_run(&["timeseries.csv"]).remove(0).1)
}

/// A case folder: the run folder `run`, the washout file `w.toml` and the platform file `p.toml`.
fn case(dir: &Path, washout: &[u8], platform: &[u8]) -> PathBuf {
    let run = dir.join("run");
    std::fs::create_dir_all(&run).unwrap();
    std::fs::write(run.join("timeseries.csv"), timeseries()).unwrap();
    std::fs::write(dir.join("w.toml"), washout).unwrap();
    std::fs::write(dir.join("p.toml"), platform).unwrap();
    run
}

const FILES: [&str; 4] = ["--washout", "w.toml", "--platform-file", "p.toml"];

/// `cue` then `requirements` on the case: each runs or is refused in one line, a refused `cue`
/// leaves the run folder as it was, and `requirements --json` that ran printed JSON.
fn cue_and_judge(dir: &Path, run: &Path, what: &str) -> Result<(Verdict, Verdict), TestCaseError> {
    let before = files_under(run);
    let cue: Vec<&str> = ["cue", "run", "--quiet"].into_iter().chain(FILES).collect();
    let cued = verdict(&trackride(dir, &cue, what)?, false, what)?;
    if cued != Verdict::Ran {
        prop_assert_eq!(
            &files_under(run),
            &before,
            "`cue` refused but wrote into the run folder on {}",
            what
        );
    }
    let judge: Vec<&str> = ["requirements", "run", "--json"].into_iter().chain(FILES).collect();
    let out = trackride(dir, &judge, what)?;
    let judged = verdict(&out, false, what)?;
    if judged == Verdict::Ran {
        prop_assert!(
            serde_json::from_str::<serde_json::Value>(&out.stdout).is_ok(),
            "requirements --json printed no JSON on {}",
            what
        );
    }
    Ok((cued, judged))
}

proptest! {
    #![proptest_config(config(96))]

    #[test]
    fn mutated_washout_files_are_cued_and_judged_or_refused(muts in mutations(toml_mutation())) {
        let bytes = apply(WASHOUT.as_bytes(), &muts);
        let what = describe("washout file", &muts, &bytes);
        let dir = tempfile::tempdir().unwrap();
        let run = case(dir.path(), &bytes, platform_file());
        cue_and_judge(dir.path(), &run, &what)?;
    }

    #[test]
    fn mutated_platform_files_are_cued_and_judged_or_refused(muts in mutations(toml_mutation())) {
        let bytes = apply(platform_file(), &muts);
        let what = describe("platform show 6dof2000e", &muts, &bytes);
        let dir = tempfile::tempdir().unwrap();
        let run = case(dir.path(), WASHOUT.as_bytes(), &bytes);
        cue_and_judge(dir.path(), &run, &what)?;
    }
}

#[test]
fn the_unmutated_motion_files_work() {
    let dir = tempfile::tempdir().unwrap();
    let run = case(dir.path(), WASHOUT.as_bytes(), platform_file());
    let (cued, judged) = cue_and_judge(dir.path(), &run, "unmutated").unwrap();
    assert_eq!((cued, judged), (Verdict::Ran, Verdict::Ran));
    assert!(run.join("platform.csv").exists());
}

#[test]
fn a_washout_file_naming_an_unknown_key_is_refused_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let text = WASHOUT.replace("omega_b = 1.0", "omega_bb = 1.0");
    let line = 1 + text.lines().position(|l| l == "omega_bb = 1.0").unwrap();
    let run = case(dir.path(), text.as_bytes(), platform_file());
    let (cued, judged) = cue_and_judge(dir.path(), &run, "omega_bb").unwrap();
    for v in [cued, judged] {
        match v {
            Verdict::Refused(message) => {
                assert!(message.contains(&format!("w.toml:{line}")), "{message}");
                assert!(message.contains("omega_bb"), "{message}");
            }
            other => panic!("{other:?}"),
        }
    }
}
