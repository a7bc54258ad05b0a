//! Helpers shared by the CLI integration tests: every test drives the real `trackride` binary
//! (`CARGO_BIN_EXE_trackride`, built by Cargo for integration tests) through these, so how the
//! binary is found, run and read lives in one place.
//!
//! Use from a test file with `mod common;` and `use common::{...};`.

// Each file in tests/ is its own crate and compiles this module separately; a test binary that
// does not use every helper would otherwise warn about the rest.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// The `trackride` binary as a `Command` with nothing set yet, for tests that need stdin, stdout
/// piping, environment variables or `spawn()`.
pub fn command() -> Command {
    Command::new(env!("CARGO_BIN_EXE_trackride"))
}

/// Runs `trackride ARGS` in the test's working directory and waits for it; stdout and stderr are
/// captured. Panics only if the binary cannot be started.
pub fn trackride(args: &[&str]) -> Output {
    command().args(args).output().expect("run trackride")
}

/// Runs `trackride ARGS` with `dir` as its working directory, so relative paths in ARGS (and the
/// files the command writes by default) resolve inside `dir`.
pub fn trackride_in(dir: &Path, args: &[&str]) -> Output {
    command().args(args).current_dir(dir).output().expect("run trackride")
}

/// Panics, showing the exit status and stderr, unless the run succeeded.
#[track_caller]
pub fn assert_success(out: &Output) {
    assert!(out.status.success(), "trackride failed ({}): {}", out.status, stderr(out));
}

/// The captured stdout as text (invalid UTF-8 replaced, never a panic).
pub fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The captured stderr as text (invalid UTF-8 replaced, never a panic).
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}
