//! Every scenario in examples/ parses, validates and builds (`trackride run FILE --check`), and
//! examples/default.toml is the built-in default.

use std::path::PathBuf;

mod common;
use common::{command, stderr};

fn examples_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

#[test]
fn every_example_checks() {
    let mut names: Vec<PathBuf> = std::fs::read_dir(examples_dir())
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    names.sort();
    for situation in ["bump", "ditch", "random_road", "firing_while_moving", "braking", "turn", "default"] {
        assert!(
            names.iter().any(|p| p.file_stem().is_some_and(|s| s == situation)),
            "examples/{situation}.toml is missing"
        );
    }
    for path in &names {
        let out = command().arg("run").arg(path).arg("--check").output().unwrap();
        assert!(out.status.success(), "{}: {}", path.display(), stderr(&out));
    }
}

#[test]
fn default_example_is_the_builtin_scenario() {
    let file = std::fs::read_to_string(examples_dir().join("default.toml")).unwrap();
    assert_eq!(file, scenario::schema::DEFAULT_SCENARIO);
}
