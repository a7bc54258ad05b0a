//! `trackride sweep` driven through the real binary: a 3 x 2 x 2 grid whose rows equal, bit for
//! bit, what `trackride run` reports for each run's scenario; shards merged equal to the whole
//! sweep; bad specs refused with one line and nothing written.

use std::path::Path;

mod common;
use common::{assert_success, stderr, trackride_in};

const BASE: &str = r#"
duration = 1.0
dt = 0.001
output_rate = 250.0
seed = 1

[vehicle]
preset = "m113"

[terrain]
type = "iso8608"
class = "C"

[motion]
speed_kmh = 20.0
"#;

const SPEC: &str = r#"scenario = "base.toml"

[grid]
"motion.speed_kmh" = [10, 20, 30]
"vehicle.damper_scale" = [0.8, 1.25]
seed = [3, 4]
"#;

fn setup(spec: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("base.toml"), BASE).unwrap();
    std::fs::write(dir.path().join("spec.toml"), spec).unwrap();
    dir
}

/// A CSV file as its header and rows of cells (no quoted fields in these tables).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    (header, lines.map(|l| l.split(',').map(String::from).collect()).collect())
}

/// Every numeric leaf of a JSON document by its dotted path (arrays by index): the definition
/// the issue gives for a sweep row.
fn leaves(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, f64)>) {
    let join = |k: &str| if prefix.is_empty() { k.to_string() } else { format!("{prefix}.{k}") };
    match v {
        serde_json::Value::Number(n) => out.push((prefix.to_string(), n.as_f64().unwrap())),
        serde_json::Value::Object(m) => m.iter().for_each(|(k, v)| leaves(&join(k), v, out)),
        serde_json::Value::Array(a) => {
            a.iter().enumerate().for_each(|(i, v)| leaves(&join(&i.to_string()), v, out))
        }
        _ => {}
    }
}

#[test]
fn a_grid_sweep_reports_what_run_reports_and_shards_merge_to_it() {
    let dir = setup(SPEC);
    let d = dir.path();
    let out = trackride_in(d, &["sweep", "spec.toml", "--out", "whole", "--quiet", "--jobs", "2"]);
    assert_success(&out);
    let (header, rows) = read_csv(&d.join("whole/results.csv"));
    assert_eq!(rows.len(), 12);
    assert_eq!(&header[..4], ["run", "motion.speed_kmh", "vehicle.damper_scale", "seed"]);
    assert_eq!(header.last().unwrap(), "error");
    let column =
        |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));

    // every run again by `trackride run` on its own scenario file
    let speeds = [10.0, 20.0, 30.0];
    let scales = [0.8, 1.25];
    let seeds = [3, 4];
    let mut k = 0;
    for speed in speeds {
        for scale in scales {
            for seed in seeds {
                let row = &rows[k];
                assert_eq!(row[0], k.to_string());
                assert_eq!(row[column("error")], "", "run {k} failed");
                let text = BASE
                    .replace("speed_kmh = 20.0", &format!("speed_kmh = {speed:?}"))
                    .replace("seed = 1", &format!("seed = {seed}"))
                    .replace("preset = \"m113\"", &format!("preset = \"m113\"\ndamper_scale = {scale:?}"));
                std::fs::write(d.join(format!("run{k}.toml")), text).unwrap();
                let run = trackride_in(
                    d,
                    &["run", &format!("run{k}.toml"), "--out", &format!("run{k}"), "--quiet"],
                );
                assert_success(&run);
                let summary: serde_json::Value = serde_json::from_str(
                    &std::fs::read_to_string(d.join(format!("run{k}/summary.json"))).unwrap(),
                )
                .unwrap();
                let mut expected = Vec::new();
                leaves("", &summary, &mut expected);
                assert!(expected.len() > 50, "a summary has many numbers");
                for (name, value) in &expected {
                    let cell: f64 = row[column(name)].parse().unwrap();
                    assert_eq!(cell.to_bits(), value.to_bits(), "run {k} {name}: {cell} vs {value}");
                }
                // and no metric the run does not report
                assert_eq!(header.len(), 1 + 3 + expected.len() + 1, "run {k}: same set of columns");
                k += 1;
            }
        }
    }

    // three shards, merged: the same files, byte for byte
    for i in 1..=3 {
        let shard = format!("{i}/3");
        assert_success(&trackride_in(
            d,
            &["sweep", "spec.toml", "--out", "parts", "--shard", &shard, "--quiet"],
        ));
    }
    let (_, part) = read_csv(&d.join("parts/results-2-of-3.csv"));
    assert_eq!(part.iter().map(|r| r[0].as_str()).collect::<Vec<_>>(), ["1", "4", "7", "10"]);
    assert_success(&trackride_in(d, &["sweep", "merge", "parts"]));
    for file in ["results.csv", "results.parquet", "results.json"] {
        let whole = std::fs::read(d.join("whole").join(file)).unwrap();
        let merged = std::fs::read(d.join("parts").join(file)).unwrap();
        assert!(whole == merged, "{file} differs after merging the shards");
    }

    // a missing shard is named
    std::fs::remove_file(d.join("parts/results-3-of-3.json")).unwrap();
    let out = trackride_in(d, &["sweep", "merge", "parts"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("shards missing") && stderr(&out).contains("3/3"), "{}", stderr(&out));
}

#[test]
fn bad_specs_name_the_line_and_key_and_write_nothing() {
    for (spec, expected) in [
        (
            SPEC.replace("\"motion.speed_kmh\"", "\"motion.speed_kph\""),
            "spec.toml:4: [grid] motion.speed_kph:",
        ),
        (SPEC.replace("[10, 20, 30]", "[10, -20, 30]"), "spec.toml:4: [grid] motion.speed_kmh: run 4"),
        (SPEC.replace("base.toml", "nowhere.toml"), "spec.toml:1: scenario: cannot read"),
        (format!("{SPEC}[random]\nsamples = 0\n"), "[random] samples:"),
    ] {
        let dir = setup(&spec);
        let out = trackride_in(dir.path(), &["sweep", "spec.toml", "--out", "o"]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(expected), "'{expected}' not in: {err}");
        assert!(!dir.path().join("o").exists(), "nothing written");
    }
    let dir = setup(SPEC);
    let out = trackride_in(dir.path(), &["sweep", "spec.toml", "--shard", "4/3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).starts_with("error: --shard:"), "{}", stderr(&out));
}

#[test]
fn a_failing_run_is_a_row_with_its_error_and_the_others_go_on() {
    // a side blast of 1e6 N·s throws the 11 t m113 at about 90 m/s: the step diverges
    let spec = r#"
[scenario]
duration = 0.5
output_rate = 100.0
[scenario.vehicle]
preset = "m113"
[[scenario.events]]
type = "blast"
at = 0.1
impulse = 1000.0
point = [0.0, 1.5, 0.0]

[grid]
"events.0.impulse" = [1000.0, 1e6]
"#;
    let dir = setup(spec);
    let out = trackride_in(dir.path(), &["sweep", "spec.toml", "--out", "o", "--quiet", "--keep-timeseries"]);
    assert_success(&out);
    let (header, rows) = read_csv(&dir.path().join("o/results.csv"));
    let error = header.iter().position(|h| h == "error").unwrap();
    assert_eq!(rows[0][error], "");
    let failed = rows[1].join(",");
    assert!(failed.contains("simulation failed at t = 0.1"), "{failed}");
    assert!(dir.path().join("o/runs/run-0.parquet").exists());
    assert!(!dir.path().join("o/runs/run-1.parquet").exists(), "a failed run keeps no timeseries");
}
