//! `trackride fmu export` through the real binary: bad input is one line, exit 2, and writes
//! nothing; with the library built (cargo builds it beside the binary as a dependency), the FMU
//! holds the description, the library and the resources. The FMU's behaviour under an importer
//! is tests/python/test_fmu.py's (FMPy).

mod common;
use std::path::Path;

use common::{command, stderr, stdout};

fn export(dir: &Path, args: &[&str], library: Option<&str>) -> std::process::Output {
    let mut cmd = command();
    cmd.arg("fmu").arg("export").args(args).current_dir(dir);
    match library {
        Some(lib) => cmd.env("TRACKRIDE_FMU_LIB", lib),
        None => cmd.env_remove("TRACKRIDE_FMU_LIB"),
    };
    cmd.output().expect("run trackride")
}

/// A one-line error, exit 2, and no file in `dir` besides `keep`.
#[track_caller]
fn assert_refused(out: &std::process::Output, dir: &Path, keep: &[&str], expected: &str) {
    assert_eq!(out.status.code(), Some(2), "{}", stderr(out));
    let err = stderr(out);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains(expected), "{err}");
    let mut left: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, keep, "files left behind");
}

#[test]
fn bad_scenario_or_out_is_one_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // a stand-in library, so that only the argument under test is wrong
    std::fs::write(d.join("lib.so"), b"\x7fELF").unwrap();
    let lib = d.join("lib.so").display().to_string();
    let out = export(d, &["missing.toml", "--out", "a.fmu"], Some(&lib));
    assert_refused(&out, d, &["lib.so"], "missing.toml: cannot read");

    std::fs::write(d.join("bad.toml"), "duration = 2\n[vehicle]\npreset = \"tiger\"\n").unwrap();
    let out = export(d, &["bad.toml", "--out", "a.fmu"], Some(&lib));
    assert_refused(&out, d, &["bad.toml", "lib.so"], "unknown vehicle preset 'tiger'");

    std::fs::write(d.join("file.toml"), "duration = 2\n[vehicle]\nfile = \"nowhere.toml\"\n").unwrap();
    let out = export(d, &["file.toml", "--out", "a.fmu"], Some(&lib));
    assert_refused(&out, d, &["bad.toml", "file.toml", "lib.so"], "nowhere.toml");

    let keep = ["bad.toml", "file.toml", "lib.so"];
    let out = export(d, &["--out", "a.zip"], Some(&lib));
    assert_refused(&out, d, &keep, "--out: 'a.zip' must end in .fmu");
    let out = export(d, &["--out", "no/such/folder/a.fmu"], Some(&lib));
    assert_refused(&out, d, &keep, "--out: folder 'no/such/folder' does not exist");
    std::fs::create_dir(d.join("x.fmu")).unwrap();
    let out = export(d, &["--out", "x.fmu"], Some(&lib));
    assert_refused(&out, d, &["bad.toml", "file.toml", "lib.so", "x.fmu"], "--out: 'x.fmu' is a folder");
}

#[test]
fn a_missing_library_is_one_line_naming_the_override() {
    let dir = tempfile::tempdir().unwrap();
    let out = export(dir.path(), &["--out", "a.fmu"], Some("/nonexistent/libtrackride_fmu.so"));
    assert_refused(
        &out,
        dir.path(),
        &[],
        "TRACKRIDE_FMU_LIB: '/nonexistent/libtrackride_fmu.so' is not a file",
    );
}

/// The built-in default scenario, packed: the entries an importer looks for, the scenario
/// rewritten (a vehicle file copied under resources/).
#[test]
fn an_export_holds_the_description_library_and_resources() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let vehicle = command().args(["vehicle", "show", "m113"]).output().unwrap();
    std::fs::create_dir(d.join("cases")).unwrap();
    std::fs::write(d.join("cases/tank.toml"), &vehicle.stdout).unwrap();
    std::fs::write(
        d.join("cases/s.toml"),
        "duration = 1\noutput_rate = 100\n[vehicle]\nfile = \"tank.toml\"\n[motion]\nspeed_kmh = 10\n",
    )
    .unwrap();
    std::fs::write(d.join("lib.so"), b"\x7fELF stand-in").unwrap();
    let out = export(d, &["cases/s.toml", "--out", "s.fmu"], Some(&d.join("lib.so").display().to_string()));
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("s.fmu: "), "{}", stdout(&out));
    let zip = std::fs::read(d.join("s.fmu")).unwrap();
    let text = String::from_utf8_lossy(&zip);
    for name in [
        "modelDescription.xml",
        "binaries/linux64/trackride.so",
        "resources/scenario.toml",
        "resources/vehicle/tank.toml",
    ] {
        assert!(text.contains(name), "no {name} in the FMU");
    }
    assert!(text.contains("file = \"vehicle/tank.toml\""), "the scenario names the copy");
    assert!(text.contains(r#"name="wR5_contact" valueReference="47""#), "outputs by column index");
    assert!(text.contains("\x7fELF stand-in"), "the library as given");
    // nothing else beside it: the temporary file is gone
    assert_eq!(std::fs::read_dir(d).unwrap().count(), 3);
}
