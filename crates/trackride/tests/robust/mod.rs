//! Shared by the `robust_*` suites: property-based tests that mutate valid input files (scenario
//! files, vehicle files, CSV inputs) and drive the real binary on each mutant. Every case must
//! either run or be refused with exactly one line on stderr and exit code 2: never a panic, a
//! crash, a hang or a partial output file.
//!
//! A test file uses it with `mod robust;`. The mutations work on bytes, so a mutant may be invalid
//! UTF-8 too.

// Each suite is its own crate and uses only part of this module.
#![allow(dead_code)]

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, RngSeed, TestCaseError};

/// Wall time one child may take before it counts as a hang and is killed. Generous: the suites
/// run on two shared cores in the dev profile, where a `--check` takes well under a second.
pub const DEADLINE: Duration = Duration::from_secs(30);

/// Address space one child may map (bytes): an input that makes the binary allocate more is a
/// defect (an unbounded course or buffer), and this makes it fail fast as an allocation failure
/// instead of swapping the shared machine to death.
pub const MEMORY_LIMIT: u64 = 4 << 30;

/// The inputs' seed unless `PROPTEST_RNG_SEED` names another (a number, or `random`): a merge gate
/// must give the same verdict on the same commit, so the suites draw the same cases every time,
/// and the hunt for new defects is a local run with other seeds.
const SEED: u64 = 0x7472_6163_6b72_6964;

/// Proptest settings of a suite: `cases` unless `PROPTEST_CASES` says otherwise (a longer local
/// hunt: `PROPTEST_CASES=2000 PROPTEST_RNG_SEED=random cargo test -p trackride --test
/// robust_scenario`). Shrinking is bounded, since every step is a process or two; nothing is
/// persisted, so CI leaves no files (a failure prints the input, which then becomes a regular
/// regression test).
pub fn config(cases: u32) -> Config {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(cases);
    let rng_seed = match std::env::var("PROPTEST_RNG_SEED") {
        Ok(v) if v == "random" => RngSeed::Random,
        Ok(v) => RngSeed::Fixed(v.parse().expect("PROPTEST_RNG_SEED: a u64 or `random`")),
        Err(_) => RngSeed::Fixed(SEED),
    };
    Config {
        cases,
        rng_seed,
        max_shrink_iters: 64,
        max_shrink_time: 60_000,
        failure_persistence: None,
        ..Config::default()
    }
}

/// The files `names` of a 0.5 s `mbt` run over ISO class D ground at 200 rows a second: a valid
/// run folder's contents for the suites that mutate a run's outputs or read them.
pub fn short_run(names: &[&str]) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("s.toml"),
        "duration = 0.5\noutput_rate = 200\n[vehicle]\npreset = \"mbt\"\n[terrain]\ntype = \"iso8608\"\n\
         class = \"D\"\nlength = 60\n",
    )
    .unwrap();
    let out = trackride(dir.path(), &["run", "s.toml", "--out", "run", "--quiet"], "base run").unwrap();
    assert_eq!(out.code, Some(0), "{}", out.stderr);
    names.iter().map(|f| (PathBuf::from(f), std::fs::read(dir.path().join("run").join(f)).unwrap())).collect()
}

/// The repository's root (for `examples/`).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// What one run of the binary did.
#[derive(Debug)]
pub struct Outcome {
    /// The exit code; `None` when a signal ended it.
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
    pub elapsed: Duration,
}

/// How a case ended, once it is known to be one of the allowed ways.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Exit 0.
    Ran,
    /// Exit 2 with this one line on stderr.
    Refused(String),
    /// Exit 1 with this one line: a run that failed while stepping (divergence); allowed only
    /// where the caller says so, and it too must leave no output.
    Failed(String),
}

/// Runs `trackride ARGS` in `dir` under [`MEMORY_LIMIT`], killing it after [`DEADLINE`] (a
/// hang is a test failure naming `what`, not a stalled CI job).
pub fn trackride(dir: &Path, args: &[&str], what: &str) -> Result<Outcome, TestCaseError> {
    let bin = env!("CARGO_BIN_EXE_trackride");
    let mut command = if cfg!(target_os = "linux") && Path::new("/bin/sh").exists() {
        let mut c = Command::new("/bin/sh");
        c.arg("-c")
            .arg(format!("ulimit -v {} && exec \"$0\" \"$@\"", MEMORY_LIMIT / 1024))
            .arg(bin)
            .args(args);
        c
    } else {
        let mut c = Command::new(bin);
        c.args(args);
        c
    };
    command.current_dir(dir).stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped());
    let started = Instant::now();
    let mut child =
        command.spawn().map_err(|e| TestCaseError::fail(format!("cannot start trackride: {e}")))?;
    let drain = |pipe: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            if let Some(mut p) = pipe {
                let _ = p.read_to_end(&mut bytes);
            }
            String::from_utf8_lossy(&bytes).into_owned()
        })
    };
    let out = drain(child.stdout.take().map(|p| Box::new(p) as Box<dyn Read + Send>));
    let err = drain(child.stderr.take().map(|p| Box::new(p) as Box<dyn Read + Send>));
    let status = loop {
        if let Some(status) = child.try_wait().map_err(|e| TestCaseError::fail(e.to_string()))? {
            break status;
        }
        if started.elapsed() > DEADLINE {
            let _ = child.kill();
            let _ = child.wait();
            return Err(TestCaseError::fail(format!(
                "hang: `trackride {}` still running after {DEADLINE:?} on {what}",
                args.join(" ")
            )));
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Ok(Outcome {
        code: status.code(),
        stdout: out.join().unwrap_or_default(),
        stderr: err.join().unwrap_or_default(),
        elapsed: started.elapsed(),
    })
}

/// The verdict of `outcome`, or a failure when it ended in a way no input may cause: a panic, a
/// crash or signal, an exit code other than 0 and 2 (and 1 when `may_fail`), or an error that is
/// not exactly one line `error: ...`.
pub fn verdict(outcome: &Outcome, may_fail: bool, what: &str) -> Result<Verdict, TestCaseError> {
    let fail = |why: &str| {
        TestCaseError::fail(format!(
            "{why} (exit {:?}) on {what}\n--- stderr ---\n{}",
            outcome.code,
            clip(&outcome.stderr, 3000)
        ))
    };
    if outcome.stderr.contains("panicked") {
        return Err(fail("panic"));
    }
    let one_line = || -> Result<String, TestCaseError> {
        let lines: Vec<&str> = outcome.stderr.lines().collect();
        match lines.as_slice() {
            [line] if line.starts_with("error: ") && line.len() > "error: ".len() => Ok(line.to_string()),
            _ => Err(fail("the error is not one line `error: ...`")),
        }
    };
    match outcome.code {
        Some(0) => Ok(Verdict::Ran),
        Some(2) => Ok(Verdict::Refused(one_line()?)),
        Some(1) if may_fail => Ok(Verdict::Failed(one_line()?)),
        Some(101) => Err(fail("panic")),
        None => Err(fail("killed by a signal (a crash, an abort on a failed allocation)")),
        Some(_) => Err(fail("unexpected exit code")),
    }
}

/// `run s.toml --check`; when refused, `run s.toml --out out` must be refused the same way and
/// leave nothing in `out`. Returns the verdict of the check and the steps it reported.
pub fn check_then_out(dir: &Path, what: &str) -> Result<(Verdict, Option<u64>), TestCaseError> {
    let check = trackride(dir, &["run", "s.toml", "--check"], what)?;
    let v = verdict(&check, false, what)?;
    match &v {
        Verdict::Ran => {
            prop_assert!(
                check.stdout.contains(": ok ("),
                "--check printed no ok line on {what}: {}",
                check.stdout
            );
            let steps = check
                .stdout
                .split(": ok (")
                .nth(1)
                .and_then(|rest| rest.split(' ').next())
                .and_then(|n| n.parse().ok());
            Ok((v, steps))
        }
        Verdict::Refused(line) => {
            let out = trackride(dir, &["run", "s.toml", "--out", "out", "--quiet"], what)?;
            let again = verdict(&out, false, what)?;
            prop_assert_eq!(
                &again,
                &Verdict::Refused(line.clone()),
                "--out and --check disagree on {}",
                what
            );
            assert_no_files(&dir.join("out"), what)?;
            Ok((v, None))
        }
        Verdict::Failed(_) => unreachable!("--check cannot fail while stepping"),
    }
}

/// Files (not folders) under `dir`, recursively, as paths relative to it; none when `dir` does
/// not exist.
pub fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else { continue };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
            } else {
                found.push(path.strip_prefix(dir).unwrap_or(&path).to_path_buf());
            }
        }
    }
    found.sort();
    found
}

/// Fails unless `dir` holds no files (a refused or failed case must write nothing).
pub fn assert_no_files(dir: &Path, what: &str) -> Result<(), TestCaseError> {
    let files = files_under(dir);
    if files.is_empty() {
        Ok(())
    } else {
        Err(TestCaseError::fail(format!("partial output {files:?} left in {} on {what}", dir.display())))
    }
}

/// At most `n` bytes of `text` (on a char boundary), for messages.
pub fn clip(text: &str, n: usize) -> String {
    if text.len() <= n {
        return text.to_string();
    }
    let mut end = n;
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}... ({} bytes in all)", &text[..end], text.len())
}

/// The input of a case, shown in a failure: the mutations and the mutant itself.
pub fn describe(base: &str, mutations: &[impl std::fmt::Debug], bytes: &[u8]) -> String {
    format!(
        "{base} mutated by {mutations:?}:\n--- input ---\n{}",
        clip(&String::from_utf8_lossy(bytes), 4000)
    )
}

/// Values that replace a value in a TOML file: out of range, non-finite, the wrong type, empty.
pub const TOML_TOKENS: &[&str] = &[
    "1e308",
    "-1e308",
    "1e-300",
    "-1e-300",
    "nan",
    "inf",
    "-inf",
    "-0",
    "0",
    "-1",
    "1e999",
    "1e9",
    "0.5",
    "18446744073709551616",
    "-9223372036854775808",
    "\"string\"",
    "\"\"",
    "[1, 2]",
    "[]",
    "[[0, 1], [1, nan]]",
    "{inline = 1}",
    "true",
    "1979-05-27T07:32:00Z",
    "'''\nmulti\nline'''",
    "[\n  1,\n  \"x\",\n]",
];

/// Keys no table of ours has.
pub const UNKNOWN_KEYS: &[&str] = &["bogus", "speed_kph", "Duration", "\"quoted key\"", "a.b.c", "type"];

/// Whole lines inserted anywhere: headers (known, unknown, repeated), broken syntax.
pub const TOML_LINES: &[&str] = &[
    "[vehicle]",
    "[terrain]",
    "[motion]",
    "[comfort]",
    "[[events]]",
    "[[terrain.obstacles]]",
    "[[stations]]",
    "[hull]",
    "[unknown_table]",
    "[vehicle.extra]",
    "[[motion]]",
    "[",
    "]]",
    "= 3",
    "key =",
    "x = \"unterminated",
    "x = [1, 2",
    "\u{0}",
    "\t\r",
    "\u{feff}",
];

/// One change to a text file.
#[derive(Debug, Clone)]
pub enum Mutation {
    DeleteLine(Index),
    DuplicateLine(Index),
    SwapLines(Index, Index),
    /// Cut the file at a byte.
    Truncate(Index),
    /// The value of a `key = value` line (or, for CSV, a cell) becomes the token.
    ReplaceValue(Index, &'static str),
    /// One number inside a line (an array element, a cell) becomes the token.
    ReplaceNumber(Index, Index, &'static str),
    /// `key = 1` inserted before a line.
    InsertKey(Index, &'static str),
    InsertLine(Index, &'static str),
    /// A table header `[a.a.a...]` of this many levels.
    DeepTable(Index, usize),
    /// `deep = [[[...]]]` nested this deep.
    DeepArray(Index, usize),
    /// `deep = {a = {a = ...}}` nested this deep.
    DeepInline(Index, usize),
    /// One byte replaced (invalid UTF-8, control characters, quotes).
    SetByte(Index, u8),
    /// Bytes inserted at a position.
    InsertBytes(Index, Vec<u8>),
}

/// Bytes that break things when inserted: invalid UTF-8, NUL, quotes, separators, brackets.
const NASTY_BYTES: &[&[u8]] = &[
    b"\xff",
    b"\xc3",
    b"\xed\xa0\x80",
    b"\x00",
    b"\"",
    b"'",
    b",",
    b"[",
    b"]",
    b"{",
    b"=",
    b"\r",
    b"#",
    b"\n",
];

/// Mutations of TOML text.
pub fn toml_mutation() -> impl Strategy<Value = Mutation> {
    let token = proptest::sample::select(TOML_TOKENS);
    prop_oneof![
        2 => any::<Index>().prop_map(Mutation::DeleteLine),
        1 => any::<Index>().prop_map(Mutation::DuplicateLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        2 => any::<Index>().prop_map(Mutation::Truncate),
        6 => (any::<Index>(), token.clone()).prop_map(|(i, t)| Mutation::ReplaceValue(i, t)),
        3 => (any::<Index>(), any::<Index>(), token).prop_map(|(i, j, t)| Mutation::ReplaceNumber(i, j, t)),
        2 => (any::<Index>(), proptest::sample::select(UNKNOWN_KEYS)).prop_map(|(i, k)| Mutation::InsertKey(i, k)),
        2 => (any::<Index>(), proptest::sample::select(TOML_LINES)).prop_map(|(i, l)| Mutation::InsertLine(i, l)),
        1 => (any::<Index>(), prop_oneof![Just(200usize), 1usize..300]).prop_map(|(i, d)| Mutation::DeepTable(i, d)),
        1 => (any::<Index>(), prop_oneof![Just(10_000usize), 1usize..200]).prop_map(|(i, d)| Mutation::DeepArray(i, d)),
        1 => (any::<Index>(), prop_oneof![Just(10_000usize), 1usize..200]).prop_map(|(i, d)| Mutation::DeepInline(i, d)),
        2 => (any::<Index>(), any::<u8>()).prop_map(|(i, b)| Mutation::SetByte(i, b)),
        1 => (any::<Index>(), proptest::sample::select(NASTY_BYTES)).prop_map(|(i, b)| Mutation::InsertBytes(i, b.to_vec())),
    ]
}

/// Cells that replace a cell of a numeric CSV file.
pub const CSV_TOKENS: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "1e308",
    "-1e308",
    "1e-300",
    "1e999",
    "-0",
    "0",
    "-1",
    "1e9",
    "",
    " ",
    "x",
    "0x10",
    "1,5",
    "\"1\"",
    "1_000",
    "+1",
    ".5",
    "5.",
    "1e",
    "--1",
    "\u{feff}0",
    "\u{0}",
];

/// Lines inserted into a CSV file.
pub const CSV_LINES: &[&str] =
    &["", "#", "# comment", ",", ",,,,,,,,", "t,t", "s,z", "1,2,3,4,5,6,7,8,9", "\u{feff}"];

/// Mutations of CSV text.
pub fn csv_mutation() -> impl Strategy<Value = Mutation> {
    let token = proptest::sample::select(CSV_TOKENS);
    prop_oneof![
        2 => any::<Index>().prop_map(Mutation::DeleteLine),
        2 => any::<Index>().prop_map(Mutation::DuplicateLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        2 => any::<Index>().prop_map(Mutation::Truncate),
        6 => (any::<Index>(), any::<Index>(), token).prop_map(|(i, j, t)| Mutation::ReplaceNumber(i, j, t)),
        2 => (any::<Index>(), proptest::sample::select(CSV_LINES)).prop_map(|(i, l)| Mutation::InsertLine(i, l)),
        2 => (any::<Index>(), any::<u8>()).prop_map(|(i, b)| Mutation::SetByte(i, b)),
        1 => (any::<Index>(), proptest::sample::select(NASTY_BYTES)).prop_map(|(i, b)| Mutation::InsertBytes(i, b.to_vec())),
    ]
}

/// Lines of `bytes`, each without its `\n`.
fn lines(bytes: &[u8]) -> Vec<Vec<u8>> {
    bytes.split(|b| *b == b'\n').map(<[u8]>::to_vec).collect()
}

fn unlines(lines: &[Vec<u8>]) -> Vec<u8> {
    lines.join(&b'\n')
}

/// Byte ranges of the numbers in a line (runs of digits, signs, `.`, `e`), and of the cells
/// between commas when there are none, so a token can replace one.
fn number_spans(line: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut start = None;
    for (i, &b) in line.iter().enumerate() {
        let part = b.is_ascii_digit() || (start.is_some() && matches!(b, b'.' | b'e' | b'E' | b'-' | b'+'));
        let begins = b.is_ascii_digit() || b == b'-' || b == b'.';
        match (start, part || (start.is_none() && begins)) {
            (None, true) => start = Some(i),
            (Some(s), false) => {
                spans.push((s, i));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        spans.push((s, line.len()));
    }
    if spans.is_empty() {
        let mut s = 0;
        for (i, &b) in line.iter().enumerate() {
            if b == b',' {
                spans.push((s, i));
                s = i + 1;
            }
        }
        spans.push((s, line.len()));
    }
    spans
}

/// `text` with the mutations applied in order.
pub fn apply(text: &[u8], mutations: &[Mutation]) -> Vec<u8> {
    let mut bytes = text.to_vec();
    for m in mutations {
        bytes = apply_one(bytes, m);
    }
    bytes
}

fn apply_one(bytes: Vec<u8>, m: &Mutation) -> Vec<u8> {
    let mut ls = lines(&bytes);
    let n = ls.len();
    match m {
        Mutation::DeleteLine(i) => {
            ls.remove(i.index(n));
            unlines(&ls)
        }
        Mutation::DuplicateLine(i) => {
            let k = i.index(n);
            let line = ls[k].clone();
            ls.insert(k, line);
            unlines(&ls)
        }
        Mutation::SwapLines(a, b) => {
            ls.swap(a.index(n), b.index(n));
            unlines(&ls)
        }
        Mutation::Truncate(i) => {
            let mut b = bytes;
            b.truncate(i.index(b.len() + 1));
            b
        }
        Mutation::ReplaceValue(i, token) => {
            // the i-th line that has a value
            let with_value: Vec<usize> = (0..n).filter(|k| ls[*k].contains(&b'=')).collect();
            if with_value.is_empty() {
                return unlines(&ls);
            }
            let k = with_value[i.index(with_value.len())];
            let eq = ls[k].iter().position(|b| *b == b'=').unwrap_or(0);
            let mut line = ls[k][..=eq].to_vec();
            line.push(b' ');
            line.extend_from_slice(token.as_bytes());
            ls[k] = line;
            unlines(&ls)
        }
        Mutation::ReplaceNumber(i, j, token) => {
            let k = i.index(n);
            let spans = number_spans(&ls[k]);
            let (s, e) = spans[j.index(spans.len())];
            let mut line = ls[k][..s].to_vec();
            line.extend_from_slice(token.as_bytes());
            line.extend_from_slice(&ls[k][e..]);
            ls[k] = line;
            unlines(&ls)
        }
        Mutation::InsertKey(i, key) => {
            ls.insert(i.index(n + 1), format!("{key} = 1").into_bytes());
            unlines(&ls)
        }
        Mutation::InsertLine(i, line) => {
            ls.insert(i.index(n + 1), line.as_bytes().to_vec());
            unlines(&ls)
        }
        Mutation::DeepTable(i, depth) => {
            let header = format!("[{}]", vec!["a"; *depth].join("."));
            ls.insert(i.index(n + 1), header.into_bytes());
            unlines(&ls)
        }
        Mutation::DeepArray(i, depth) => {
            let line = format!("deep = {}{}", "[".repeat(*depth), "]".repeat(*depth));
            ls.insert(i.index(n + 1), line.into_bytes());
            unlines(&ls)
        }
        Mutation::DeepInline(i, depth) => {
            let line = format!("deep = {}1{}", "{a = ".repeat(*depth), "}".repeat(*depth));
            ls.insert(i.index(n + 1), line.into_bytes());
            unlines(&ls)
        }
        Mutation::SetByte(i, b) => {
            let mut bytes = bytes;
            if !bytes.is_empty() {
                let k = i.index(bytes.len());
                bytes[k] = *b;
            }
            bytes
        }
        Mutation::InsertBytes(i, new) => {
            let mut bytes = bytes;
            let k = i.index(bytes.len() + 1);
            bytes.splice(k..k, new.iter().copied());
            bytes
        }
    }
}

/// One to four mutations.
pub fn mutations(one: impl Strategy<Value = Mutation>) -> impl Strategy<Value = Vec<Mutation>> {
    proptest::collection::vec(one, 1..=4)
}
