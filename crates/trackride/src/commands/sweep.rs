//! `trackride sweep SPEC.toml --out DIR [--jobs N] [--shard I/N] [--keep-timeseries] [--check]
//! [--quiet]` and `trackride sweep merge DIR`: many runs of one scenario with keys varied (the
//! spec's grid and Latin-hypercube samples, see [`scenario::sweep`]), on all cores, into
//! DIR/results.csv and DIR/results.parquet, one row per run, with DIR/results.json naming the spec,
//! the run count and the varied keys.
//!
//! Every run's scenario is checked before any run starts; bad input writes nothing. A run that
//! fails is a row with its error text; the others go on. A shard writes results-I-of-N.*; `merge`
//! combines a complete set of shards into results.*, equal bit for bit to the unsharded sweep.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{Context, Result};
use scenario::sweep::{self, Column, Kind, Outcome, Run, RunSink, Spec};
use serde_json::{json, Value};

use crate::error::usage;
use crate::output::{write_atomic, AtomicFile};

#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// Sweep spec (TOML): the base scenario and the keys varied (docs/scaling.md).
    #[arg(required = true)]
    pub spec: Option<PathBuf>,
    /// Output folder (created if missing).
    #[arg(long, default_value = "trackride-sweep")]
    pub out: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long, allow_hyphen_values = true)]
    pub jobs: Option<String>,
    /// Run only shard I of N (1-based): the runs with index % N == I - 1, into results-I-of-N.*.
    #[arg(long, allow_hyphen_values = true)]
    pub shard: Option<String>,
    /// Also write each run's timeseries as DIR/runs/run-INDEX.parquet (the columns of
    /// timeseries.csv).
    #[arg(long)]
    pub keep_timeseries: bool,
    /// Only read and check the spec and every run's scenario; write nothing.
    #[arg(long)]
    pub check: bool,
    /// No progress bar and no summary on stdout.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Debug, clap::Subcommand)]
pub enum SweepCommand {
    /// Combine the shards results-I-of-N.* in DIR into DIR/results.*.
    Merge {
        /// Folder holding every shard's results-I-of-N.parquet and .json.
        dir: PathBuf,
    },
}

pub fn run(args: Args) -> Result<()> {
    if let Some(SweepCommand::Merge { dir }) = &args.command {
        return merge(dir);
    }
    let spec_path = args.spec.as_ref().expect("clap requires the spec without a subcommand");
    let jobs = match &args.jobs {
        Some(text) => Some(crate::args::count("--jobs", text, 1, 4096)?),
        None => None,
    };
    let shard = match &args.shard {
        Some(text) => Some(parse_shard(text)?),
        None => None,
    };
    let spec = Spec::from_file(spec_path)?;
    let runs = spec.runs()?;
    let total = runs.len();
    let runs = match shard {
        Some((i, n)) => sweep::shard(runs, i, n),
        None => runs,
    };
    if args.check {
        println!(
            "{}: ok ({total} runs, {} in this shard; varied: {})",
            spec.name,
            runs.len(),
            spec.varied().join(", ")
        );
        return Ok(());
    }
    if args.out.exists() && !args.out.is_dir() {
        return Err(usage(format!("--out: '{}' exists and is not a folder", args.out.display())));
    }
    let runs_dir = args.out.join("runs");
    std::fs::create_dir_all(if args.keep_timeseries { &runs_dir } else { &args.out })
        .map_err(|e| usage(format!("--out: cannot create '{}': {e}", args.out.display())))?;

    let started = std::time::Instant::now();
    let bar = crate::progress::bar(runs.len() as u64, args.quiet, "sweep");
    let failed = AtomicUsize::new(0);
    let done = |o: &Outcome| {
        if o.result.is_err() {
            failed.fetch_add(1, Ordering::Relaxed);
        }
        bar.inc(1);
    };
    let keep = |run: &Run, columns: &[String]| -> std::result::Result<Box<dyn RunSink>, String> {
        let path = runs_dir.join(format!("run-{:0width$}.parquet", run.index, width = digits(total)));
        let writer =
            crate::parquet::ParquetTimeseriesWriter::create(&path, columns).map_err(|e| format!("{e:#}"))?;
        Ok(Box::new(KeptTimeseries(writer)))
    };
    let keep: Option<&sweep::SinkFactory> = if args.keep_timeseries { Some(&keep) } else { None };
    let outcomes = sweep::run_all_on(&runs, jobs, keep, &done).map_err(anyhow::Error::msg)?;
    bar.finish_and_clear();

    let stem = match shard {
        Some((i, n)) => format!("results-{i}-of-{n}"),
        None => "results".to_string(),
    };
    let manifest = manifest(&spec, total, shard);
    let table = sweep::table(&spec.varied(), &spec.varied_kinds(), &outcomes);
    write_results(&args.out, &stem, &manifest, &table)?;
    if !args.quiet {
        let wall = started.elapsed().as_secs_f64();
        println!(
            "{}: {} runs in {wall:.2} s ({} failed) into {}",
            spec.name,
            outcomes.len(),
            failed.load(Ordering::Relaxed),
            args.out.join(format!("{stem}.csv")).display()
        );
    }
    Ok(())
}

/// A run's timeseries kept by `--keep-timeseries`: committed when the run succeeds.
struct KeptTimeseries(crate::parquet::ParquetTimeseriesWriter);

impl scenario::SampleSink for KeptTimeseries {
    fn push_row(&mut self, row: &[f64]) -> std::result::Result<(), String> {
        self.0.write_row(row).map_err(|e| format!("{e:#}"))
    }
}

impl RunSink for KeptTimeseries {
    fn finish(self: Box<Self>) -> std::result::Result<(), String> {
        self.0.commit().map_err(|e| format!("{e:#}"))
    }
}

fn digits(n: usize) -> usize {
    n.saturating_sub(1).max(1).to_string().len()
}

/// `I/N` with 1 <= I <= N.
fn parse_shard(text: &str) -> Result<(usize, usize)> {
    let bad = || usage(format!("--shard: '{text}' is not I/N with 1 <= I <= N (for example 2/8)"));
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if i == 0 || i > n || n > sweep::MAX_RUNS {
        return Err(bad());
    }
    Ok((i, n))
}

/// results.json: what the table is of. A shard's names its place; the merged one equals the
/// unsharded sweep's.
fn manifest(spec: &Spec, total: usize, shard: Option<(usize, usize)>) -> Value {
    let mut m = json!({
        "spec": spec.name,
        "runs": total,
        "varied": spec.varied(),
    });
    if let Some((i, n)) = shard {
        m["shard"] = json!({"index": i, "count": n});
    }
    m
}

/// Writes STEM.csv, STEM.parquet and STEM.json into `dir` (each atomically).
fn write_results(dir: &Path, stem: &str, manifest: &Value, table: &[(String, Column)]) -> Result<()> {
    let csv_path = dir.join(format!("{stem}.csv"));
    let mut out = AtomicFile::create(&csv_path)?;
    std::io::Write::write_all(&mut out, results_csv(table).as_bytes())
        .with_context(|| format!("writing {}", csv_path.display()))?;
    crate::parquet::write_table(&dir.join(format!("{stem}.parquet")), &parquet_columns(table))?;
    let mut text = serde_json::to_string_pretty(manifest)?;
    text.push('\n');
    write_atomic(&dir.join(format!("{stem}.json")), text.as_bytes())?;
    out.commit()
}

/// The table as CSV: numbers in the shortest form that reads back to the same value, empty cells
/// for nulls, text quoted where it must be.
fn results_csv(table: &[(String, Column)]) -> String {
    let rows = table.first().map_or(0, |(_, c)| column_len(c));
    let mut out = String::new();
    let header: Vec<String> = table.iter().map(|(n, _)| csv_field(n)).collect();
    out.push_str(&header.join(","));
    out.push('\n');
    for i in 0..rows {
        for (j, (_, column)) in table.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            match column {
                Column::Integer(v) => out.push_str(&v[i].to_string()),
                Column::Float(v) => {
                    if let Some(x) = v[i] {
                        crate::number::write_number(&mut out, x);
                    }
                }
                Column::Text(v) => {
                    if let Some(t) = &v[i] {
                        out.push_str(&csv_field(t));
                    }
                }
            }
        }
        out.push('\n');
    }
    out
}

fn column_len(c: &Column) -> usize {
    match c {
        Column::Integer(v) => v.len(),
        Column::Float(v) => v.len(),
        Column::Text(v) => v.len(),
    }
}

/// A CSV field, quoted (RFC 4180) when it holds a comma, a quote or a line break.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

fn parquet_columns(table: &[(String, Column)]) -> Vec<crate::parquet::Column> {
    use crate::parquet::ColumnData;
    table
        .iter()
        .map(|(name, column)| crate::parquet::Column {
            name: name.clone(),
            data: match column {
                Column::Integer(v) => ColumnData::I64(v.clone()),
                Column::Float(v) => ColumnData::OptF64(v.clone()),
                Column::Text(v) => ColumnData::Str(v.clone()),
            },
        })
        .collect()
}

fn sweep_columns(
    path: &Path,
    data: Vec<(String, crate::parquet::ColumnData)>,
) -> Result<Vec<(String, Column)>> {
    use crate::parquet::ColumnData;
    data.into_iter()
        .map(|(name, d)| {
            let column = match d {
                ColumnData::I64(v) => Column::Integer(v),
                ColumnData::OptF64(v) => Column::Float(v),
                ColumnData::F64(v) => Column::Float(v.into_iter().map(Some).collect()),
                ColumnData::Str(v) => Column::Text(v),
            };
            Ok((name, column))
        })
        .collect::<Result<_>>()
        .with_context(|| format!("reading {}", path.display()))
}

/// `sweep merge DIR`: every shard results-I-of-N of one sweep, combined into results.*.
fn merge(dir: &Path) -> Result<()> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| usage(format!("sweep merge: cannot read '{}': {e}", dir.display())))?;
    let mut shards: Vec<(usize, usize)> = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().to_string();
        if let Some(rest) = name.strip_prefix("results-").and_then(|r| r.strip_suffix(".json")) {
            if let Some((i, n)) = rest.split_once("-of-") {
                if let (Ok(i), Ok(n)) = (i.parse(), n.parse()) {
                    shards.push((i, n));
                }
            }
        }
    }
    shards.sort();
    let Some(&(_, count)) = shards.first() else {
        return Err(usage(format!("sweep merge: no shard results-I-of-N.json in '{}'", dir.display())));
    };
    if shards.iter().any(|&(_, n)| n != count) {
        return Err(usage(format!("sweep merge: '{}' holds shards of different counts", dir.display())));
    }
    let missing: Vec<String> =
        (1..=count).filter(|i| !shards.contains(&(*i, count))).map(|i| format!("{i}/{count}")).collect();
    if !missing.is_empty() {
        return Err(usage(format!(
            "sweep merge: shards missing in '{}': {}",
            dir.display(),
            missing.join(", ")
        )));
    }
    let mut merged_manifest: Option<Value> = None;
    let mut tables = Vec::with_capacity(count);
    for i in 1..=count {
        let stem = format!("results-{i}-of-{count}");
        let manifest_path = dir.join(format!("{stem}.json"));
        let text = std::fs::read_to_string(&manifest_path)
            .map_err(|e| usage(format!("{}: cannot read: {e}", manifest_path.display())))?;
        let mut manifest: Value = serde_json::from_str(&text)
            .map_err(|e| usage(format!("{}: not a sweep manifest: {e}", manifest_path.display())))?;
        if manifest.get("shard") != Some(&json!({"index": i, "count": count})) {
            return Err(usage(format!("{}: does not say it is shard {i}/{count}", manifest_path.display())));
        }
        if let Some(m) = manifest.as_object_mut() {
            m.remove("shard");
        }
        match &merged_manifest {
            Some(first) if *first != manifest => {
                return Err(usage(format!(
                    "{}: another sweep than shard 1/{count} (spec, runs or varied keys differ)",
                    manifest_path.display()
                )))
            }
            _ => merged_manifest = Some(manifest),
        }
        let parquet_path = dir.join(format!("{stem}.parquet"));
        let data = crate::parquet::read_table(&parquet_path).map_err(|e| usage(format!("{e:#}")))?;
        tables.push(sweep_columns(&parquet_path, data)?);
    }
    let manifest = merged_manifest.expect("at least one shard");
    let varied: Vec<String> = manifest["varied"]
        .as_array()
        .map(|a| a.iter().filter_map(|v| v.as_str().map(String::from)).collect())
        .unwrap_or_default();
    let (kinds, outcomes) =
        sweep::outcomes_of_tables(&varied, &tables).map_err(|e| usage(format!("sweep merge: {e}")))?;
    let total = manifest["runs"].as_u64().unwrap_or(0) as usize;
    if outcomes.len() != total || outcomes.iter().enumerate().any(|(k, o)| o.index != k) {
        return Err(usage(format!(
            "sweep merge: the shards hold {} of the sweep's {total} runs",
            outcomes.len()
        )));
    }
    let kinds: Vec<Kind> = kinds;
    write_results(dir, "results", &manifest, &sweep::table(&varied, &kinds, &outcomes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_are_one_based_fractions() {
        assert_eq!(parse_shard("2/3").unwrap(), (2, 3));
        for bad in ["0/3", "4/3", "1", "a/b", "1/0", "-1/3"] {
            let err = parse_shard(bad).unwrap_err().to_string();
            assert!(err.starts_with("--shard:"), "{bad}: {err}");
        }
    }

    #[test]
    fn csv_fields_are_quoted_only_when_they_must_be() {
        assert_eq!(csv_field("plain"), "plain");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
    }
}
