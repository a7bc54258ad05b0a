//! Sweeps: many runs of one base scenario with some of its keys varied, on all cores.
//!
//! A spec (TOML) names the base scenario (`scenario = "base.toml"`, relative to the spec, or an
//! inline `[scenario]` table) and what varies: `[grid]` with scenario key paths and their values
//! (`"motion.speed_kmh" = [10, 20, 30]`, `seed = [1, 2]`; the full product, the first key slowest)
//! and optionally `[random]` with `samples = N` and per-key distributions
//! (`{ uniform = [LOW, HIGH] }`, `{ normal = [MEAN, SD] }`, `{ choice = [A, B, ..] }`) drawn by
//! Latin hypercube from the spec's `seed`. With both, every grid point is run with every random
//! sample. Every run's scenario is built and checked before any run starts.
//!
//! A run's result is every numeric leaf of its summary.json, flattened with `.` (array elements by
//! index: `vehicle.stations.0.x`), exactly as [`crate::Session::run_with_summary`] reports it; a run that fails
//! keeps its error text and the others go on. Runs are pure functions of their scenario, so the
//! results do not depend on the thread count, and a shard (runs with `index % N == I - 1`) holds
//! exactly the rows the whole sweep has for those runs.

use std::cmp::Ordering;
use std::path::{Path, PathBuf};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Deserialize;
use serde_json::Value as Json;

use crate::schema::{at_line, describe_toml_error, Loaded, Scenario};
use crate::session::Session;
use crate::{Error, Result};

/// Runs a sweep may have: a million runs of even a second each is a cluster-year.
pub const MAX_RUNS: usize = 1_000_000;

/// A varied key's value in one run.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Integer(i64),
    Float(f64),
    Text(String),
    Bool(bool),
}

impl Value {
    fn from_toml(v: &toml::Value) -> Option<Self> {
        Some(match v {
            toml::Value::Integer(i) => Value::Integer(*i),
            toml::Value::Float(f) => Value::Float(*f),
            toml::Value::String(s) => Value::Text(s.clone()),
            toml::Value::Boolean(b) => Value::Bool(*b),
            _ => return None,
        })
    }

    fn to_toml(&self) -> toml::Value {
        match self {
            Value::Integer(i) => toml::Value::Integer(*i),
            Value::Float(f) => toml::Value::Float(*f),
            Value::Text(s) => toml::Value::String(s.clone()),
            Value::Bool(b) => toml::Value::Boolean(*b),
        }
    }

    /// As a number, for numeric columns.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Integer(i) => Some(*i as f64),
            Value::Float(f) => Some(*f),
            Value::Bool(_) | Value::Text(_) => None,
        }
    }

    /// As text, for text columns (`true`, `C`).
    pub fn text(&self) -> String {
        match self {
            Value::Text(s) => s.clone(),
            other => other.to_string(),
        }
    }
}

/// The type of a varied key's column, fixed by all the values the spec can give it (so every
/// shard of a sweep writes the same types).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Integer,
    Float,
    Text,
}

impl Kind {
    fn of(values: &[Value]) -> Self {
        if values.iter().all(|v| matches!(v, Value::Integer(_))) {
            Kind::Integer
        } else if values.iter().all(|v| v.as_f64().is_some()) {
            Kind::Float
        } else {
            Kind::Text
        }
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Integer(i) => write!(f, "{i}"),
            Value::Float(x) => write!(f, "{x:?}"),
            Value::Text(s) => write!(f, "{s:?}"),
            Value::Bool(b) => write!(f, "{b}"),
        }
    }
}

/// How a `[random]` key is drawn; `u` in (0, 1) is the key's Latin-hypercube coordinate.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    Uniform { low: f64, high: f64 },
    Normal { mean: f64, sd: f64 },
    Choice(Vec<Value>),
}

impl Distribution {
    fn sample(&self, u: f64) -> Value {
        match self {
            Distribution::Uniform { low, high } => Value::Float(low + u * (high - low)),
            Distribution::Normal { mean, sd } => {
                Value::Float(mean + sd * numerics::stats::normal_quantile(u))
            }
            Distribution::Choice(values) => {
                let k = ((u * values.len() as f64) as usize).min(values.len() - 1);
                values[k].clone()
            }
        }
    }
}

/// A parsed sweep spec.
#[derive(Debug, Clone)]
pub struct Spec {
    /// The spec as given, for messages.
    pub name: String,
    text: String,
    base: toml::Table,
    base_name: String,
    base_dir: PathBuf,
    grid: Vec<(String, Vec<Value>)>,
    random: Vec<(String, Distribution)>,
    samples: usize,
    seed: u64,
}

/// One run of a sweep: its index, the varied keys' values (in [`Spec::varied`] order) and its
/// checked scenario.
#[derive(Debug, Clone)]
pub struct Run {
    pub index: usize,
    pub values: Vec<Value>,
    pub loaded: Loaded,
}

/// What one run gave: the flattened numeric leaves of its summary.json, or its error text.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub index: usize,
    pub values: Vec<Value>,
    pub result: std::result::Result<Vec<(String, f64)>, String>,
}

impl Spec {
    /// Reads a spec file; the base scenario named in it is read relative to the spec's folder.
    pub fn from_file(path: &Path) -> Result<Self> {
        let name = path.display().to_string();
        let text =
            std::fs::read_to_string(path).map_err(|e| Error::invalid(format!("{name}: cannot read: {e}")))?;
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        Self::from_text(&name, &text, dir)
    }

    /// Parses a spec; `dir` is where a relative `scenario` path is looked for.
    pub fn from_text(name: &str, text: &str, dir: PathBuf) -> Result<Self> {
        let at =
            |key: &str, message: String| at_line(name, vehicle::vehicle_file::key_line(text, key), &message);
        let table: toml::Table =
            toml::from_str(text).map_err(|e| Error::invalid(describe_toml_error(name, text, &e)))?;
        for key in table.keys() {
            if !["scenario", "seed", "grid", "random"].contains(&key.as_str()) {
                return Err(at(
                    key,
                    format!("unknown key '{key}', expected one of 'scenario', 'seed', 'grid', 'random'"),
                ));
            }
        }
        let (base, base_name, base_dir) = match table.get("scenario") {
            Some(toml::Value::String(file)) => {
                let path = dir.join(file);
                let shown = path.display().to_string();
                let text = std::fs::read_to_string(&path)
                    .map_err(|e| at("scenario", format!("scenario: cannot read '{shown}': {e}")))?;
                let base: toml::Table = toml::from_str(&text)
                    .map_err(|e| Error::invalid(describe_toml_error(&shown, &text, &e)))?;
                let base_dir = match path.parent() {
                    Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                    _ => PathBuf::from("."),
                };
                // the base must be a scenario by itself: its own errors name its own lines
                Loaded::from_text(&shown, &text, base_dir.clone())?;
                (base, shown, base_dir)
            }
            Some(toml::Value::Table(inline)) => (inline.clone(), format!("{name} [scenario]"), dir.clone()),
            Some(_) => {
                return Err(at("scenario", "scenario: expected a file name or a [scenario] table".into()))
            }
            None => {
                return Err(Error::invalid(format!(
                    "{name}: missing key 'scenario' (a file name or a [scenario] table)"
                )))
            }
        };
        let seed = match table.get("seed") {
            None => 0,
            Some(toml::Value::Integer(s)) if *s >= 0 => *s as u64,
            Some(_) => return Err(at("seed", "seed: expected a whole number >= 0".into())),
        };
        let mut grid = Vec::new();
        match table.get("grid") {
            None => {}
            Some(toml::Value::Table(g)) => {
                for (key, values) in g {
                    let where_ = format!("grid.{key}");
                    let list = match values {
                        toml::Value::Array(list) if !list.is_empty() => list,
                        _ => {
                            return Err(at(
                                &where_,
                                format!("[grid] {key}: expected a non-empty list of values"),
                            ))
                        }
                    };
                    let values: Option<Vec<Value>> = list.iter().map(Value::from_toml).collect();
                    let values = values.ok_or_else(|| {
                        at(&where_, format!("[grid] {key}: values must be numbers, strings or booleans"))
                    })?;
                    grid.push((key.clone(), values));
                }
            }
            Some(_) => return Err(at("grid", "grid: expected a table of key paths and lists".into())),
        }
        // the file's order, not the table's (sorted) one: the first key written varies slowest
        let line_of =
            |section: &str, key: &str| vehicle::vehicle_file::key_line(text, &format!("{section}.{key}"));
        grid.sort_by_key(|(key, _)| line_of("grid", key));
        let mut random = Vec::new();
        let mut samples = 0;
        match table.get("random") {
            None => {}
            Some(toml::Value::Table(r)) => {
                samples = match r.get("samples") {
                    Some(toml::Value::Integer(n)) if (1..=MAX_RUNS as i64).contains(n) => *n as usize,
                    _ => {
                        return Err(at(
                            "random.samples",
                            format!("[random] samples: expected a whole number from 1 to {MAX_RUNS}"),
                        ))
                    }
                };
                for (key, spec) in r.iter().filter(|(k, _)| k.as_str() != "samples") {
                    let where_ = format!("random.{key}");
                    let d = distribution(spec).map_err(|m| at(&where_, format!("[random] {key}: {m}")))?;
                    random.push((key.clone(), d));
                }
            }
            Some(_) => {
                return Err(at("random", "random: expected a table with samples and distributions".into()))
            }
        }
        random.sort_by_key(|(key, _)| line_of("random", key));
        let spec = Self {
            name: name.to_string(),
            text: text.to_string(),
            base,
            base_name,
            base_dir,
            grid,
            random,
            samples,
            seed,
        };
        let total = spec.run_count();
        if total > MAX_RUNS {
            return Err(Error::invalid(format!(
                "{name}: {total} runs is more than {MAX_RUNS}; split the study"
            )));
        }
        for (key, _) in &spec.grid {
            if spec.random.iter().any(|(r, _)| r == key) {
                return Err(at(&format!("random.{key}"), format!("[random] {key}: also varied in [grid]")));
            }
        }
        Ok(spec)
    }

    /// The varied keys, as the results' column names: the grid's, then the random ones.
    pub fn varied(&self) -> Vec<String> {
        self.grid.iter().map(|(k, _)| k.clone()).chain(self.random.iter().map(|(k, _)| k.clone())).collect()
    }

    /// The column type of each varied key, in [`Self::varied`] order.
    pub fn varied_kinds(&self) -> Vec<Kind> {
        let grid = self.grid.iter().map(|(_, values)| Kind::of(values));
        let random = self.random.iter().map(|(_, d)| match d {
            Distribution::Choice(values) => Kind::of(values),
            _ => Kind::Float,
        });
        grid.chain(random).collect()
    }

    /// Runs in the sweep.
    pub fn run_count(&self) -> usize {
        let grid =
            self.grid.iter().try_fold(1usize, |n, (_, v)| n.checked_mul(v.len())).unwrap_or(usize::MAX);
        grid.saturating_mul(if self.random.is_empty() { 1 } else { self.samples.max(1) })
    }

    /// The values of every run, in run order: the grid's product (first key slowest), each point
    /// with every random sample.
    fn value_sets(&self) -> Vec<Vec<Value>> {
        let random = self.random_samples();
        let mut sets = vec![Vec::new()];
        for (_, values) in &self.grid {
            sets = sets
                .into_iter()
                .flat_map(|set| {
                    values.iter().map(move |v| {
                        let mut s = set.clone();
                        s.push(v.clone());
                        s
                    })
                })
                .collect();
        }
        if random.is_empty() {
            return sets;
        }
        sets.into_iter()
            .flat_map(|set| {
                random.iter().map(move |sample| {
                    let mut s = set.clone();
                    s.extend(sample.iter().cloned());
                    s
                })
            })
            .collect()
    }

    /// Latin-hypercube samples of the `[random]` keys: per key, the `samples` strata of (0, 1) in
    /// an order shuffled by ChaCha8 from the spec's seed, a uniform point within each.
    fn random_samples(&self) -> Vec<Vec<Value>> {
        if self.random.is_empty() {
            return Vec::new();
        }
        let n = self.samples;
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let mut columns = Vec::with_capacity(self.random.len());
        for (_, d) in &self.random {
            let mut strata: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                strata.swap(i, rng.random_range(0..=i));
            }
            let column: Vec<Value> = strata
                .into_iter()
                .map(|k| {
                    let jitter: f64 = rng.random();
                    // strictly inside the stratum, so a normal's quantile stays finite
                    let u = ((k as f64 + jitter) / n as f64).clamp(f64::EPSILON, 1.0 - f64::EPSILON);
                    d.sample(u)
                })
                .collect();
            columns.push(column);
        }
        (0..n).map(|i| columns.iter().map(|c| c[i].clone()).collect()).collect()
    }

    /// Every run with its scenario built from the base and checked; the first run a value breaks
    /// is reported with the spec's line of the key and the scenario's own message.
    pub fn runs(&self) -> Result<Vec<Run>> {
        let keys = self.varied();
        let mut runs = Vec::with_capacity(self.run_count());
        for (index, values) in self.value_sets().into_iter().enumerate() {
            let mut table = self.base.clone();
            for (key, value) in keys.iter().zip(&values) {
                set_path(&mut table, key, value.to_toml()).map_err(|m| self.key_error(key, &m))?;
            }
            let scenario = Scenario::deserialize(toml::Value::Table(table)).map_err(|e| {
                let message = e.to_string().replace('\n', " ");
                self.run_error(index, &keys, &values, blamed_key(&keys, &message), message.trim())
            })?;
            scenario.check().map_err(|e| {
                self.run_error(index, &keys, &values, blamed_key(&keys, &e.message), &e.message)
            })?;
            let loaded = Loaded { scenario, name: self.base_name.clone(), base_dir: self.base_dir.clone() };
            // the vehicle with its overrides (cheap); the whole model of the first run below
            crate::model::vehicle_params(&loaded).map_err(|e| {
                let message = e.to_string();
                self.run_error(index, &keys, &values, blamed_key(&keys, &message), &message)
            })?;
            runs.push(Run { index, values, loaded });
        }
        // what only building finds (a terrain file's line, the model's own limits) is found
        // before any run starts, for the values all runs share
        if let Some(first) = runs.first() {
            if let Err(Error::Invalid(message)) = Session::new(first.loaded.clone()) {
                return Err(self.run_error(0, &keys, &first.values, None, &message));
            }
        }
        Ok(runs)
    }

    fn section_of(&self, key: &str) -> &'static str {
        if self.grid.iter().any(|(k, _)| k == key) {
            "grid"
        } else {
            "random"
        }
    }

    fn key_error(&self, key: &str, message: &str) -> Error {
        let section = self.section_of(key);
        let line = vehicle::vehicle_file::key_line(&self.text, &format!("{section}.{key}"));
        at_line(&self.name, line, &format!("[{section}] {key}: {message}"))
    }

    fn run_error(
        &self,
        index: usize,
        keys: &[String],
        values: &[Value],
        blamed: Option<&String>,
        message: &str,
    ) -> Error {
        let assignments: Vec<String> = keys.iter().zip(values).map(|(k, v)| format!("{k} = {v}")).collect();
        let detail = format!("run {index} ({}): {message}", assignments.join(", "));
        match blamed {
            Some(key) => self.key_error(key, &detail),
            None => Error::invalid(format!("{}: {detail}", self.name)),
        }
    }
}

/// The varied key a scenario message is about. The scenario names keys as `[motion] speed_kmh`, so
/// a key whose table and name both appear wins over one whose name alone does (`terrain.rms` and
/// `vehicle.rms` are told apart by their tables); the name must stand as a whole word.
fn blamed_key<'k>(keys: &'k [String], message: &str) -> Option<&'k String> {
    fn named(k: &str) -> (&str, &str) {
        k.rsplit_once('.').unwrap_or(("", k))
    }
    keys.iter()
        .find(|k| {
            let (table, leaf) = named(k);
            !table.is_empty() && contains_word(message, &format!("[{table}] {leaf}"))
        })
        .or_else(|| keys.iter().find(|k| contains_word(message, named(k).1)))
}

fn contains_word(text: &str, word: &str) -> bool {
    let is_name = |c: char| c.is_alphanumeric() || c == '_';
    text.match_indices(word).any(|(at, _)| {
        let before = text[..at].chars().next_back();
        let after = text[at + word.len()..].chars().next();
        !before.is_some_and(is_name) && !after.is_some_and(is_name)
    })
}

fn distribution(spec: &toml::Value) -> std::result::Result<Distribution, String> {
    let table = match spec {
        toml::Value::Table(t) if t.len() == 1 => t,
        _ => {
            return Err(
                "expected one of { uniform = [LOW, HIGH] }, { normal = [MEAN, SD] }, { choice = [..] }"
                    .into(),
            )
        }
    };
    let (kind, args) = table.iter().next().expect("one entry");
    let list = match args {
        toml::Value::Array(list) => list,
        _ => return Err(format!("{kind}: expected a list")),
    };
    let numbers = || -> std::result::Result<[f64; 2], String> {
        let n: Option<Vec<f64>> = list
            .iter()
            .map(|v| match v {
                toml::Value::Integer(i) => Some(*i as f64),
                toml::Value::Float(f) => Some(*f),
                _ => None,
            })
            .collect();
        match n.as_deref() {
            Some([a, b]) if a.is_finite() && b.is_finite() => Ok([*a, *b]),
            _ => Err(format!("{kind}: expected two finite numbers")),
        }
    };
    match kind.as_str() {
        "uniform" => {
            let [low, high] = numbers()?;
            if high <= low {
                return Err(format!("uniform: {high} must exceed {low}"));
            }
            Ok(Distribution::Uniform { low, high })
        }
        "normal" => {
            let [mean, sd] = numbers()?;
            if sd <= 0.0 {
                return Err(format!("normal: the standard deviation {sd} must be positive"));
            }
            Ok(Distribution::Normal { mean, sd })
        }
        "choice" => {
            let values: Option<Vec<Value>> = list.iter().map(Value::from_toml).collect();
            match values {
                Some(v) if !v.is_empty() => Ok(Distribution::Choice(v)),
                _ => Err("choice: expected a non-empty list of numbers, strings or booleans".into()),
            }
        }
        other => Err(format!("unknown distribution '{other}', expected uniform, normal or choice")),
    }
}

/// Sets `path` (`motion.speed_kmh`, `terrain.obstacles.0.radius`, `seed`) in a scenario table,
/// creating missing tables; only a scalar (or a missing key) may be replaced.
fn set_path(table: &mut toml::Table, path: &str, value: toml::Value) -> std::result::Result<(), String> {
    let segments: Vec<&str> = path.split('.').collect();
    if segments.iter().any(|s| s.is_empty()) {
        return Err("not a key path (names joined by '.')".into());
    }
    let (first, rest) = segments.split_first().expect("split gives a segment");
    match rest.is_empty() {
        true => set_leaf(table.get(*first)).map(|()| {
            table.insert(first.to_string(), value);
        }),
        false => {
            let child =
                table.entry(first.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
            set_in(child, rest, value)
        }
    }
}

fn set_in(node: &mut toml::Value, segments: &[&str], value: toml::Value) -> std::result::Result<(), String> {
    let (segment, rest) = segments.split_first().expect("a path has a segment");
    match node {
        toml::Value::Table(t) if rest.is_empty() => {
            set_leaf(t.get(*segment))?;
            t.insert(segment.to_string(), value);
            Ok(())
        }
        toml::Value::Table(t) => {
            let child =
                t.entry(segment.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
            set_in(child, rest, value)
        }
        toml::Value::Array(items) => {
            let count = items.len();
            let item = segment
                .parse::<usize>()
                .ok()
                .and_then(|i| items.get_mut(i))
                .ok_or_else(|| format!("'{segment}' is not an index of the {count} entries there"))?;
            if rest.is_empty() {
                set_leaf(Some(item))?;
                *item = value;
                Ok(())
            } else {
                set_in(item, rest, value)
            }
        }
        _ => Err(format!("'{segment}' is inside a value, not a table")),
    }
}

/// Only one value (or a key not yet given) may be varied, not a whole table or list.
fn set_leaf(existing: Option<&toml::Value>) -> std::result::Result<(), String> {
    match existing {
        Some(toml::Value::Table(_) | toml::Value::Array(_)) => {
            Err("names a table or a list, not one value".into())
        }
        _ => Ok(()),
    }
}

/// Every numeric leaf of a summary, flattened with `.` (arrays by index), in the summary's order.
pub fn flatten(summary: &Json) -> Vec<(String, f64)> {
    fn walk(prefix: &str, v: &Json, out: &mut Vec<(String, f64)>) {
        let join = |k: &str| if prefix.is_empty() { k.to_string() } else { format!("{prefix}.{k}") };
        match v {
            Json::Number(n) => {
                if let Some(x) = n.as_f64() {
                    out.push((prefix.to_string(), x));
                }
            }
            Json::Object(m) => m.iter().for_each(|(k, v)| walk(&join(k), v, out)),
            Json::Array(items) => {
                items.iter().enumerate().for_each(|(i, v)| walk(&join(&i.to_string()), v, out))
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk("", summary, &mut out);
    out
}

/// Orders flattened names segment by segment, index segments by number: a single summary's own
/// order, so the union of many runs' leaves sorts the same whichever runs it came from.
pub fn compare_leaf_names(a: &str, b: &str) -> Ordering {
    let mut left = a.split('.');
    let mut right = b.split('.');
    loop {
        match (left.next(), right.next()) {
            (None, None) => return Ordering::Equal,
            (None, Some(_)) => return Ordering::Less,
            (Some(_), None) => return Ordering::Greater,
            (Some(x), Some(y)) => {
                let order = match (x.parse::<u64>(), y.parse::<u64>()) {
                    (Ok(i), Ok(j)) => i.cmp(&j),
                    _ => x.cmp(y),
                };
                if order != Ordering::Equal {
                    return order;
                }
            }
        }
    }
}

/// A sink of one run's rows that is finished (a file committed) when the run succeeds and
/// dropped (nothing left) when it fails.
pub trait RunSink: crate::SampleSink + Send {
    fn finish(self: Box<Self>) -> std::result::Result<(), String>;
}

/// Makes the sink of a run from the run and its columns (`--keep-timeseries`).
pub type SinkFactory<'a> =
    dyn Fn(&Run, &[String]) -> std::result::Result<Box<dyn RunSink>, String> + Sync + 'a;

/// Runs one run to its outcome, its rows fed to the sink `keep` makes, if given.
pub fn run_one(run: &Run, keep: Option<&SinkFactory>) -> Outcome {
    let result = (|| -> std::result::Result<Vec<(String, f64)>, String> {
        let mut session = Session::new(run.loaded.clone()).map_err(|e| e.to_string())?;
        let summary = match keep {
            Some(make) => {
                let mut sink = make(run, session.columns())?;
                let summary =
                    session.run_with_summary(&mut [sink.as_mut()], &mut |_| {}).map_err(|e| e.to_string())?;
                sink.finish()?;
                summary
            }
            None => session.run_with_summary(&mut [], &mut |_| {}).map_err(|e| e.to_string())?,
        };
        Ok(flatten(&summary))
    })();
    Outcome { index: run.index, values: run.values.clone(), result }
}

/// Runs `runs` on the current rayon pool, calling `done` after each; outcomes in the order given.
pub fn run_all(runs: &[Run], keep: Option<&SinkFactory>, done: &(dyn Fn(&Outcome) + Sync)) -> Vec<Outcome> {
    runs.par_iter()
        .map(|run| {
            let outcome = run_one(run, keep);
            done(&outcome);
            outcome
        })
        .collect()
}

/// [`run_all`] on `jobs` threads of its own, or on the current pool (all cores) without `jobs`.
pub fn run_all_on(
    runs: &[Run],
    jobs: Option<usize>,
    keep: Option<&SinkFactory>,
    done: &(dyn Fn(&Outcome) + Sync),
) -> std::result::Result<Vec<Outcome>, String> {
    match jobs {
        None => Ok(run_all(runs, keep, done)),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| format!("starting {n} worker threads: {e}"))?;
            Ok(pool.install(|| run_all(runs, keep, done)))
        }
    }
}

/// The runs of shard `shard` of `shards` (1-based): those with `index % shards == shard - 1`.
pub fn shard(runs: Vec<Run>, shard: usize, shards: usize) -> Vec<Run> {
    runs.into_iter().filter(|r| r.index % shards == shard - 1).collect()
}

/// A column of a results table.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    Integer(Vec<i64>),
    Float(Vec<Option<f64>>),
    Text(Vec<Option<String>>),
}

/// The results of a sweep (or a shard of one) as columns: `run`, the varied keys (typed by
/// `kinds`), every metric (the union over the runs, in [`compare_leaf_names`] order; null where a
/// run lacks it or failed), then `error` (null where the run succeeded).
pub fn table(varied: &[String], kinds: &[Kind], outcomes: &[Outcome]) -> Vec<(String, Column)> {
    let mut metrics: Vec<String> = Vec::new();
    {
        let mut seen = std::collections::HashSet::new();
        for o in outcomes {
            if let Ok(leaves) = &o.result {
                for (name, _) in leaves {
                    if seen.insert(name.as_str()) {
                        metrics.push(name.clone());
                    }
                }
            }
        }
    }
    metrics.sort_by(|a, b| compare_leaf_names(a, b));
    let mut columns = Vec::with_capacity(metrics.len() + varied.len() + 2);
    columns.push(("run".to_string(), Column::Integer(outcomes.iter().map(|o| o.index as i64).collect())));
    for (k, (key, kind)) in varied.iter().zip(kinds).enumerate() {
        let values = outcomes.iter().map(|o| &o.values[k]);
        let column = match kind {
            Kind::Integer => {
                Column::Integer(values.map(|v| if let Value::Integer(i) = v { *i } else { 0 }).collect())
            }
            Kind::Float => Column::Float(values.map(Value::as_f64).collect()),
            Kind::Text => Column::Text(values.map(|v| Some(v.text())).collect()),
        };
        columns.push((key.clone(), column));
    }
    let index: std::collections::HashMap<&str, usize> =
        metrics.iter().enumerate().map(|(j, m)| (m.as_str(), j)).collect();
    let mut data = vec![vec![None; outcomes.len()]; metrics.len()];
    for (i, o) in outcomes.iter().enumerate() {
        if let Ok(leaves) = &o.result {
            for (name, v) in leaves {
                data[index[name.as_str()]][i] = Some(*v);
            }
        }
    }
    for (name, values) in metrics.into_iter().zip(data) {
        columns.push((name, Column::Float(values)));
    }
    columns.push((
        "error".to_string(),
        Column::Text(outcomes.iter().map(|o| o.result.as_ref().err().cloned()).collect()),
    ));
    columns
}

/// The rows of results tables (shards of one sweep, each as [`table`] made it) as outcomes again,
/// in run order: what [`table`] turns into the whole sweep's table.
pub fn outcomes_of_tables(
    varied: &[String],
    tables: &[Vec<(String, Column)>],
) -> std::result::Result<(Vec<Kind>, Vec<Outcome>), String> {
    let mut outcomes = Vec::new();
    let mut kinds: Option<Vec<Kind>> = None;
    for columns in tables {
        let find = |name: &str| columns.iter().find(|(n, _)| n == name).map(|(_, c)| c);
        let runs = match find("run") {
            Some(Column::Integer(r)) => r,
            _ => return Err("no integer column 'run'".into()),
        };
        let errors = match find("error") {
            Some(Column::Text(e)) if e.len() == runs.len() => e,
            _ => return Err("no text column 'error' as long as 'run'".into()),
        };
        let mut these = Vec::with_capacity(varied.len());
        let mut varied_columns = Vec::with_capacity(varied.len());
        for key in varied {
            let column = find(key).ok_or_else(|| format!("no column '{key}'"))?;
            these.push(match column {
                Column::Integer(_) => Kind::Integer,
                Column::Float(_) => Kind::Float,
                Column::Text(_) => Kind::Text,
            });
            varied_columns.push(column);
        }
        match &kinds {
            Some(k) if *k != these => return Err("the shards give the varied keys different types".into()),
            _ => kinds = Some(these),
        }
        let metrics: Vec<(&str, &Vec<Option<f64>>)> = columns
            .iter()
            .filter(|(n, _)| n != "run" && n != "error" && !varied.contains(n))
            .map(|(n, c)| match c {
                Column::Float(v) if v.len() == runs.len() => Ok((n.as_str(), v)),
                _ => Err(format!("column '{n}' is not a number column as long as 'run'")),
            })
            .collect::<std::result::Result<_, _>>()?;
        for (i, &run) in runs.iter().enumerate() {
            let values = varied_columns
                .iter()
                .map(|c| match c {
                    Column::Integer(v) => v.get(i).map(|x| Value::Integer(*x)),
                    Column::Float(v) => v.get(i).copied().flatten().map(Value::Float),
                    Column::Text(v) => v.get(i).cloned().flatten().map(Value::Text),
                })
                .collect::<Option<Vec<Value>>>()
                .ok_or_else(|| format!("run {run}: a varied key has no value"))?;
            let result = match &errors[i] {
                Some(e) => Err(e.clone()),
                None => Ok(metrics.iter().filter_map(|(n, v)| v[i].map(|x| (n.to_string(), x))).collect()),
            };
            let index = usize::try_from(run).map_err(|_| format!("run index {run} is negative"))?;
            outcomes.push(Outcome { index, values, result });
        }
    }
    outcomes.sort_by_key(|o| o.index);
    if let Some(w) = outcomes.windows(2).find(|w| w[0].index == w[1].index) {
        return Err(format!("run {} is in two shards", w[0].index));
    }
    Ok((kinds.unwrap_or_default(), outcomes))
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "duration = 1\n[vehicle]\npreset = \"mbt\"\n[terrain]\ntype = \"flat\"\n";

    fn spec(text: &str) -> Result<Spec> {
        Spec::from_text("s.toml", text, PathBuf::from("."))
    }

    fn runs_of(text: &str) -> Result<Vec<Run>> {
        spec(text)?.runs()
    }

    fn inline(body: &str) -> String {
        let base: String =
            BASE.lines().map(|l| l.replace("[", "[scenario.")).map(|l| format!("{l}\n")).collect();
        let base = base.replacen("duration", "[scenario]\nduration", 1);
        format!("{body}\n{base}")
    }

    #[test]
    fn the_grid_is_the_full_product_first_key_slowest() {
        let s = spec(&inline("[grid]\n\"motion.speed_kmh\" = [10, 20, 30]\nseed = [1, 2]\n")).unwrap();
        let runs = s.runs().unwrap();
        assert_eq!(runs.len(), 6);
        let pairs: Vec<(Option<f64>, u64)> =
            runs.iter().map(|r| (r.loaded.scenario.motion.speed_kmh, r.loaded.scenario.seed)).collect();
        assert_eq!(
            pairs,
            [
                (Some(10.0), 1),
                (Some(10.0), 2),
                (Some(20.0), 1),
                (Some(20.0), 2),
                (Some(30.0), 1),
                (Some(30.0), 2)
            ]
        );
        assert_eq!(s.varied(), ["motion.speed_kmh", "seed"]);
    }

    #[test]
    fn latin_hypercube_puts_one_sample_in_every_stratum() {
        let text = inline(
            "seed = 7\n[random]\nsamples = 10\n\"vehicle.damper_scale\" = { uniform = [0.5, 1.5] }\n\"vehicle.mass\" = { normal = [50000, 1000] }\n",
        );
        let runs = spec(&text).unwrap().runs().unwrap();
        assert_eq!(runs.len(), 10);
        let mut strata: Vec<usize> = runs
            .iter()
            .map(|r| ((r.loaded.scenario.vehicle.damper_scale.unwrap() - 0.5) * 10.0) as usize)
            .collect();
        strata.sort();
        assert_eq!(strata, (0..10).collect::<Vec<_>>());
        // normal strata: the quantiles of (k, k+1)/10 bracket each draw
        let mut z: Vec<f64> =
            runs.iter().map(|r| (r.loaded.scenario.vehicle.mass.unwrap() - 50000.0) / 1000.0).collect();
        z.sort_by(f64::total_cmp);
        // Phi^-1(0.1) = -1.2815515655, Phi^-1(0.9) = 1.2815515655 (standard normal tables)
        assert!(
            z[0] < -1.2815515655 && z[1] > -1.2815515655 && z[8] < 1.2815515655 && z[9] > 1.2815515655,
            "{z:?}"
        );
        // the same seed, the same draws; another seed, others
        let again = spec(&text).unwrap().runs().unwrap();
        assert!(runs.iter().zip(&again).all(|(a, b)| a.values == b.values));
        let other = spec(&text.replace("seed = 7", "seed = 8")).unwrap().runs().unwrap();
        assert!(runs.iter().zip(&other).any(|(a, b)| a.values != b.values));
    }

    #[test]
    fn a_bad_key_path_or_value_names_the_spec_line_and_key() {
        let err = runs_of(&inline("[grid]\n\"motion.speed_kph\" = [10]\n")).unwrap_err().to_string();
        assert!(err.starts_with("s.toml:2: [grid] motion.speed_kph: run 0"), "{err}");
        assert!(err.contains("speed_kph"), "{err}");
        let err = runs_of(&inline("[grid]\n\"motion.speed_kmh\" = [10, -5]\n")).unwrap_err().to_string();
        assert!(err.starts_with("s.toml:2: [grid] motion.speed_kmh: run 1 (motion.speed_kmh = -5)"), "{err}");
        let err = runs_of(&inline("[grid]\nvehicle = [1]\n")).unwrap_err().to_string();
        assert!(err.starts_with("s.toml:2: [grid] vehicle: names a table"), "{err}");
        let err =
            spec(&inline("[random]\nsamples = 3\nseed = { gaussian = [1, 2] }\n")).unwrap_err().to_string();
        assert!(err.starts_with("s.toml:3: [random] seed: unknown distribution 'gaussian'"), "{err}");
        let err = spec(&inline("[grids]\nseed = [1]\n")).unwrap_err().to_string();
        assert!(err.starts_with("s.toml:1: unknown key 'grids'"), "{err}");
        assert!(!err.contains('\n'));
    }

    #[test]
    fn the_blamed_key_is_the_one_whose_table_and_whole_name_the_message_gives() {
        let body = "[grid]\n\"terrain.type\" = [\"iso8608\"]\n\"terrain.rms\" = [0.01]\n\
                    \"terrain.rms_definition\" = [\"bogus\"]\n";
        let err = runs_of(&inline(body)).unwrap_err().to_string();
        assert!(err.starts_with("s.toml:4: [grid] terrain.rms_definition: run 0"), "{err}");
        let keys = ["vehicle.mass".to_string(), "terrain.length".to_string(), "motion.length".to_string()];
        assert_eq!(blamed_key(&keys, "[motion] length: must be positive"), Some(&keys[2]));
        assert_eq!(blamed_key(&keys, "length must be positive"), Some(&keys[1]));
        assert_eq!(blamed_key(&keys, "masses disagree"), None);
    }

    #[test]
    fn indices_reach_into_lists_of_tables() {
        let text = format!(
            "{}\n[[scenario.terrain.obstacles]]\ntype = \"half_round\"\nat = 5\nradius = 0.1\n",
            inline("[grid]\n\"terrain.obstacles.0.radius\" = [0.1, 0.2]\n")
        );
        let runs = spec(&text).unwrap().runs().unwrap();
        assert_eq!(runs[1].loaded.scenario.terrain.obstacles[0].radius, Some(0.2));
        let err = runs_of(&text.replace("obstacles.0", "obstacles.3")).unwrap_err().to_string();
        assert!(err.contains("'3' is not an index of the 1 entries"), "{err}");
    }

    #[test]
    fn shards_merged_give_the_whole_table() {
        let spec = spec(&inline("[grid]\nseed = [1, 2, 3]\n\"motion.speed_kmh\" = [10, 20.5]\n")).unwrap();
        let varied = spec.varied();
        let kinds = spec.varied_kinds();
        assert_eq!(kinds, [Kind::Integer, Kind::Float]);
        // synthetic outcomes (no model runs): run 4 failed, run 1 lacks a leaf the others have
        let outcome = |run: &Run| Outcome {
            index: run.index,
            values: run.values.clone(),
            result: match run.index {
                4 => Err("diverged at t = 1 s".into()),
                1 => Ok(vec![("a.b".into(), run.index as f64)]),
                _ => {
                    Ok(vec![("a.b".into(), run.index as f64), ("a.10".into(), -0.0), ("a.9".into(), 1e-300)])
                }
            },
        };
        let runs = spec.runs().unwrap();
        let whole = table(&varied, &kinds, &runs.iter().map(outcome).collect::<Vec<_>>());
        let names: Vec<&str> = whole.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["run", "seed", "motion.speed_kmh", "a.9", "a.10", "a.b", "error"]);
        let shards: Vec<Vec<(String, Column)>> = (1..=4)
            .map(|i| {
                let part: Vec<Outcome> = shard(runs.clone(), i, 4).iter().map(outcome).collect();
                table(&varied, &kinds, &part)
            })
            .collect();
        let (merged_kinds, merged) = outcomes_of_tables(&varied, &shards).unwrap();
        assert_eq!(merged_kinds, kinds);
        assert_eq!(table(&varied, &kinds, &merged), whole);
        let twice = [shards[0].clone(), shards[0].clone()];
        assert!(outcomes_of_tables(&varied, &twice).unwrap_err().contains("in two shards"));
    }

    #[test]
    fn flattening_keeps_every_number_by_its_path() {
        let v: Json =
            serde_json::json!({"a": {"b": 1.5, "c": [2, {"d": 3}], "s": "x", "t": true}, "e": -0.0});
        let leaves = flatten(&v);
        assert_eq!(
            leaves,
            [("a.b".to_string(), 1.5), ("a.c.0".into(), 2.0), ("a.c.1.d".into(), 3.0), ("e".into(), -0.0)]
        );
        let mut names = vec!["a.10", "a.9", "a.b", "a", "b.0"];
        names.sort_by(|x, y| compare_leaf_names(x, y));
        assert_eq!(names, ["a", "a.9", "a.10", "a.b", "b.0"]);
    }
}
