//! CSV inputs that cannot crash the binary, mutated (rows deleted, duplicated, swapped, cut;
//! cells replaced by non-finite, huge, tiny, empty or non-numeric text; stray lines; invalid
//! UTF-8): terrain courses (`[terrain] type = "file"` of a scenario, `terrain psd`), seat records
//! (`comfort FILE.csv`) and a run's timeseries.csv (`cue RUN_DIR`, `view RUN_DIR`). Each case
//! either works or is refused with one line and exit code 2, and a refused case writes nothing.

mod robust;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use proptest::prelude::*;
use proptest::sample::Index;
use robust::{
    apply, assert_no_files, check_then_out, config, csv_mutation, describe, files_under, mutations,
    short_run, trackride, verdict, Verdict,
};

/// Courses: evenly spaced `s,z`; uneven `s,z_left,z_right` with an extra column, a comment and a
/// blank line (resampled on reading).
fn courses() -> &'static [(String, Vec<u8>)] {
    static COURSES: OnceLock<Vec<(String, Vec<u8>)>> = OnceLock::new();
    COURSES.get_or_init(|| {
        let mut even = String::from("s,z\n");
        for i in 0..=300 {
            let s = i as f64 * 0.1;
            even.push_str(&format!("{s},{}\n", 0.02 * (s * 1.3).sin()));
        }
        let mut uneven = String::from("# measured\nid,s,z_left,z_right\n\n");
        let mut s = 0.0f64;
        for i in 0..200 {
            uneven.push_str(&format!("{i},{s},{},{}\n", 0.01 * (s * 0.7).cos(), 0.01 * (s * 0.9).sin()));
            s += if i % 7 == 3 { 0.25 } else { 0.1 };
        }
        vec![
            ("even s,z course".into(), even.into_bytes()),
            ("uneven s,z_left,z_right course".into(), uneven.into_bytes()),
        ]
    })
}

/// Scenarios over the course `c.csv`: on its own, and with obstacles added (the course is then
/// resampled onto the obstacles' grid).
const COURSE_SCENARIOS: &[&str] = &[
    "duration = 0.05\noutput_rate = 100\n[vehicle]\npreset = \"m113\"\n[terrain]\ntype = \"file\"\npath = \"c.csv\"\n",
    "duration = 0.05\noutput_rate = 100\n[vehicle]\npreset = \"mbt\"\n[terrain]\ntype = \"file\"\npath = \"c.csv\"\n\
     [[terrain.obstacles]]\ntype = \"step\"\nat = 5\nheight = 0.05\n",
];

proptest! {
    #![proptest_config(config(192))]

    #[test]
    fn mutated_terrain_courses_are_checked_or_refused(
        which in any::<Index>(),
        scenario in any::<Index>(),
        muts in mutations(csv_mutation()),
    ) {
        let (name, text) = &courses()[which.index(courses().len())];
        let bytes = apply(text, &muts);
        let what = describe(name, &muts, &bytes);
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("c.csv"), &bytes).unwrap();
        std::fs::write(dir.path().join("s.toml"), COURSE_SCENARIOS[scenario.index(COURSE_SCENARIOS.len())]).unwrap();
        check_then_out(dir.path(), &what)?;
        // `terrain psd` reads the same format; refused, it writes neither output
        std::fs::create_dir_all(dir.path().join("psd")).unwrap();
        let psd = trackride(dir.path(), &["terrain", "psd", "c.csv", "--out", "psd/n.csv", "--plot", "psd/p.svg", "--json"], &what)?;
        if verdict(&psd, false, &what)? != Verdict::Ran {
            assert_no_files(&dir.path().join("psd"), &what)?;
        }
    }
}

/// A seat record: t and the six seat signals at 500 Hz for 1.2 s.
fn seat_record() -> &'static [u8] {
    static RECORD: OnceLock<Vec<u8>> = OnceLock::new();
    RECORD.get_or_init(|| {
        let mut text = String::from("t,ax,ay,az,wx,wy,wz\n");
        for i in 0..600 {
            let t = i as f64 / 500.0;
            let w = 2.0 * std::f64::consts::PI * 4.0 * t;
            text.push_str(&format!(
                "{t},{},{},{},{},{},{}\n",
                0.3 * w.sin(),
                0.2 * (1.3 * w).cos(),
                1.0 * (0.7 * w).sin(),
                0.01 * w.cos(),
                0.02 * w.sin(),
                0.005 * (2.0 * w).sin()
            ));
        }
        text.into_bytes()
    })
}

proptest! {
    #![proptest_config(config(192))]

    #[test]
    fn mutated_seat_records_are_evaluated_or_refused(
        muts in mutations(csv_mutation()),
        given_rate in any::<bool>(),
        six in any::<bool>(),
    ) {
        let bytes = apply(seat_record(), &muts);
        let what = describe("seat record", &muts, &bytes);
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("f.csv"), &bytes).unwrap();
        let columns = if six { "ax,ay,az,wx,wy,wz" } else { "ax,ay,az" };
        let mut args = vec!["comfort", "f.csv", "--columns", columns, "--json"];
        if given_rate {
            args.extend(["--rate", "500"]);
        }
        let out = trackride(dir.path(), &args, &what)?;
        if verdict(&out, false, &what)? == Verdict::Ran {
            prop_assert!(
                serde_json::from_str::<serde_json::Value>(&out.stdout).is_ok(),
                "comfort --json printed no JSON on {}",
                what
            );
        }
    }
}

/// timeseries.csv and view-meta.json of a short run, written once.
fn base_run() -> &'static [(PathBuf, Vec<u8>)] {
    static RUN: OnceLock<Vec<(PathBuf, Vec<u8>)>> = OnceLock::new();
    RUN.get_or_init(|| short_run(&["timeseries.csv", "view-meta.json"]))
}

/// A run folder with the base run's files, its timeseries.csv replaced by `timeseries`.
fn run_dir(dir: &Path, timeseries: &[u8]) -> PathBuf {
    let run = dir.join("run");
    std::fs::create_dir_all(&run).unwrap();
    for (name, bytes) in base_run() {
        std::fs::write(run.join(name), bytes).unwrap();
    }
    std::fs::write(run.join("timeseries.csv"), timeseries).unwrap();
    run
}

proptest! {
    #![proptest_config(config(96))]

    #[test]
    fn mutated_timeseries_are_cued_and_viewed_or_refused(muts in mutations(csv_mutation())) {
        let bytes = apply(&base_run()[0].1, &muts);
        let what = describe("a run's timeseries.csv", &muts, &bytes);
        let dir = tempfile::tempdir().unwrap();
        let run = run_dir(dir.path(), &bytes);
        for args in [&["cue", "run", "--quiet"][..], &["view", "run"][..]] {
            let before = files_under(&run);
            let out = trackride(dir.path(), args, &what)?;
            if verdict(&out, false, &what)? != Verdict::Ran {
                prop_assert_eq!(&files_under(&run), &before, "`{}` refused but wrote into the run folder on {}", args.join(" "), what);
            }
        }
    }
}

#[test]
fn the_unmutated_csv_inputs_work() {
    for (name, text) in courses() {
        for scenario in COURSE_SCENARIOS {
            let dir = tempfile::tempdir().unwrap();
            std::fs::write(dir.path().join("c.csv"), text).unwrap();
            std::fs::write(dir.path().join("s.toml"), scenario).unwrap();
            let out = trackride(dir.path(), &["run", "s.toml", "--check"], name).unwrap();
            assert_eq!(verdict(&out, false, name).unwrap(), Verdict::Ran, "{name}: {}", out.stderr);
        }
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("f.csv"), seat_record()).unwrap();
    let out = trackride(dir.path(), &["comfort", "f.csv", "--columns", "ax,ay,az,wx,wy,wz"], "seat").unwrap();
    assert_eq!(verdict(&out, false, "seat").unwrap(), Verdict::Ran, "{}", out.stderr);
    let run = run_dir(dir.path(), &base_run()[0].1);
    let out = trackride(dir.path(), &["cue", "run", "--quiet"], "cue").unwrap();
    assert_eq!(verdict(&out, false, "cue").unwrap(), Verdict::Ran, "{}", out.stderr);
    assert!(run.join("platform.csv").exists());
}

#[test]
fn a_course_with_a_huge_span_is_refused_in_one_line() {
    // uneven, so resampled at the smallest step: 1e308 m in steps of 1 µm
    for course in ["s,z\n0,0\n0.000001,0\n1e308,0\n", "s,z\n0,0\n1e-300,0\n1,0\n", "s,z\n-1e308,0\n1e308,0\n"]
    {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("c.csv"), course).unwrap();
        std::fs::write(dir.path().join("s.toml"), COURSE_SCENARIOS[0]).unwrap();
        let (v, _) = check_then_out(dir.path(), course).unwrap();
        assert!(matches!(v, Verdict::Refused(_)), "{course}: {v:?}");
        let out = trackride(dir.path(), &["terrain", "psd", "c.csv"], course).unwrap();
        assert!(matches!(verdict(&out, false, course).unwrap(), Verdict::Refused(_)), "psd {course}");
    }
}

/// A course elevation of 1e308 m passed the import, and `terrain psd --plot` then drew a log
/// axis up to infinity (plotters listed ticks until the allocation failed).
#[test]
fn an_elevation_beyond_any_ground_is_refused_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let mut course = String::from("s,z\n");
    for i in 0..400 {
        course.push_str(&format!(
            "{},{}\n",
            i as f64 * 0.1,
            if i == 15 { 1e308 } else { 0.01 * (i as f64).sin() }
        ));
    }
    std::fs::write(dir.path().join("c.csv"), &course).unwrap();
    let out = trackride(dir.path(), &["terrain", "psd", "c.csv", "--plot", "p.svg"], "z = 1e308").unwrap();
    match verdict(&out, false, "z = 1e308").unwrap() {
        Verdict::Refused(line) => assert!(line.contains("c.csv:17: column 'z': 1e308 m is beyond"), "{line}"),
        other => panic!("{other:?}"),
    }
    assert!(!dir.path().join("p.svg").exists());
}
