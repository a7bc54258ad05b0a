//! `trackride run [SCENARIO.toml] [--out DIR] [--quiet] [--check]`: a ride over terrain, streamed to
//! DIR/timeseries.csv, with DIR/summary.json and SVG plots of the hull, the seat and the wheels.
//!
//! The scenario is read and checked completely (and the model built) before anything is written, so
//! bad input leaves no output. The rows are written as the simulation goes; a run that fails
//! numerically reports the time and leaves no timeseries.csv behind.

pub mod course;
pub mod model;
pub mod outputs;
pub mod scenario;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context, Result};
use serde_json::{json, Map, Value};

use crate::error::usage;
use outputs::{Recorder, TimeseriesWriter};
use scenario::{Loaded, Timing};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (TOML; keys in docs/scenarios.md). Without it, the built-in default:
    /// the `mbt` over an ISO 8608 class D road at 30 km/h for 60 s, one shot fired, a ditch.
    pub scenario: Option<PathBuf>,
    /// Output folder (created if missing).
    #[arg(long, default_value = "trackride-out")]
    pub out: PathBuf,
    /// No progress bar and no summary on stdout.
    #[arg(long)]
    pub quiet: bool,
    /// Only read, check and build the scenario; write nothing.
    #[arg(long)]
    pub check: bool,
    /// Also cue the run onto this motion-platform preset (see `trackride platform list`), writing
    /// platform.csv and cueing.json beside the timeseries, as `trackride cue` does.
    #[arg(long)]
    pub platform: Option<String>,
}

/// A simulation as the run loop sees it; [`model::VehicleRide`] drives the vehicle crate.
pub trait Ride {
    /// Wheel labels in row order (`L1` .. `Rn`, see [`outputs::wheel_label`]).
    fn wheel_labels(&self) -> Vec<String>;
    /// Advances one step; the error text says what went wrong (the caller adds the time).
    fn step(&mut self) -> std::result::Result<(), String>;
    /// s, simulated time.
    fn time(&self) -> f64;
    /// Fills a row in the column order of [`outputs::columns`].
    fn fill_row(&self, row: &mut [f64]);
    /// The vehicle's parameters for summary.json.
    fn vehicle_json(&self) -> Value;
}

pub fn run(args: Args) -> Result<()> {
    let loaded = match &args.scenario {
        Some(path) => Loaded::from_file(path)?,
        None => Loaded::builtin()?,
    };
    if let Some(name) = &args.platform {
        crate::commands::platform::platform_preset(name)?;
    }
    let mut ride = model::build(&loaded)?;
    let timing = loaded.scenario.timing();
    if args.check {
        println!(
            "{}: ok ({} steps of {} s, {} rows at {} Hz, {} road wheels)",
            loaded.name,
            timing.steps,
            loaded.scenario.dt,
            timing.rows,
            timing.output_rate,
            ride.wheel_labels().len()
        );
        return Ok(());
    }
    prepare_out_dir(&args.out)?;
    let started = Instant::now();
    let summary = simulate(&loaded, ride.as_mut(), timing, &args.out, args.quiet)?;
    if let Some(name) = &args.platform {
        let preset = crate::commands::platform::platform_preset(name)?;
        crate::commands::cue::cue_run_dir(&args.out, &preset, None, args.quiet)?;
    }
    if !args.quiet {
        let wall = started.elapsed().as_secs_f64();
        let seat = &summary["seat"];
        println!(
            "{}: {} s simulated in {:.2} s ({:.0}x real time); {} rows into {}",
            loaded.name,
            loaded.scenario.duration,
            wall,
            loaded.scenario.duration / wall.max(1e-9),
            timing.rows,
            args.out.display()
        );
        for name in outputs::SEAT_CHANNELS {
            let s = &seat[name];
            println!(
                "  {name:<10} peak {:>10.4}  rms {:>10.4}",
                s["peak"].as_f64().unwrap_or(f64::NAN),
                s["rms"].as_f64().unwrap_or(f64::NAN)
            );
        }
    }
    Ok(())
}

/// The output folder must be a folder (created, with its parents, if missing).
fn prepare_out_dir(out: &Path) -> Result<()> {
    if out.exists() && !out.is_dir() {
        return Err(usage(format!("--out: '{}' exists and is not a folder", out.display())));
    }
    std::fs::create_dir_all(out).map_err(|e| usage(format!("--out: cannot create '{}': {e}", out.display())))
}

/// Runs `ride` for the scenario's steps, writing timeseries.csv, summary.json and the plots into
/// `out`. Returns the summary.
pub fn simulate(
    loaded: &Loaded,
    ride: &mut dyn Ride,
    timing: Timing,
    out: &Path,
    quiet: bool,
) -> Result<Value> {
    let columns = outputs::columns(&ride.wheel_labels());
    let mut writer = TimeseriesWriter::create(&out.join("timeseries.csv"), &columns)?;
    let mut recorder = Recorder::new(columns.clone(), timing.output_rate, timing.rows);
    let mut row = vec![0.0; columns.len()];

    let started = Instant::now();
    let mut bar: Option<indicatif::ProgressBar> = None;
    // Checking the clock every step would cost more than the step; every 1024 steps is plenty.
    const CLOCK_EVERY: u64 = 1024;

    ride.fill_row(&mut row);
    writer.write_row(&row)?;
    recorder.push_row(&row);
    for step in 1..=timing.steps {
        ride.step().map_err(|e| {
            anyhow!(
                "simulation failed at t = {:.6} s (step {step}): {e}; try a smaller dt (now {} s)",
                ride.time(),
                loaded.scenario.dt
            )
        })?;
        if step % timing.decimation == 0 {
            ride.fill_row(&mut row);
            if let Some(j) = row.iter().position(|v| !v.is_finite()) {
                return Err(anyhow!(
                    "simulation failed at t = {:.6} s (step {step}): {} is {}; try a smaller dt (now {} s)",
                    ride.time(),
                    columns[j],
                    row[j],
                    loaded.scenario.dt
                ));
            }
            writer.write_row(&row)?;
            recorder.push_row(&row);
        }
        if step % CLOCK_EVERY == 0 {
            match &bar {
                Some(b) => b.set_position(step),
                None if started.elapsed() > Duration::from_secs(1) => {
                    let b = crate::progress::bar(timing.steps, quiet, "run");
                    b.set_position(step);
                    bar = Some(b);
                }
                None => {}
            }
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }

    let summary = summary_json(loaded, ride, timing, &row, &recorder)?;
    crate::output::write_json(&out.join("summary.json"), &summary)?;
    recorder.write_plots(out).context("writing plots")?;
    writer.commit()?;
    crate::report::write_run_report(out).context("writing report.html")?;
    Ok(summary)
}

fn summary_json(
    loaded: &Loaded,
    ride: &dyn Ride,
    timing: Timing,
    last_row: &[f64],
    recorder: &Recorder,
) -> Result<Value> {
    let mut summary = Map::new();
    summary.insert("scenario_file".into(), json!(loaded.name));
    summary.insert("scenario".into(), serde_json::to_value(&loaded.scenario)?);
    summary.insert(
        "run".into(),
        json!({
            "dt": loaded.scenario.dt,
            "steps": timing.steps,
            "output_rate": timing.output_rate,
            "rows": timing.rows,
            "duration": loaded.scenario.duration,
            "distance": last_row[1],
            "final_speed": last_row[2],
        }),
    );
    summary.insert("vehicle".into(), ride.vehicle_json());
    summary.extend(recorder.summary_sections());
    if let Some(comfort) = outputs::comfort_section(&recorder.seat)? {
        summary.insert("comfort".into(), comfort);
    }
    Ok(Value::Object(summary))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ride whose every channel is a known function of time, failing at a chosen step.
    struct Synthetic {
        step: u64,
        dt: f64,
        fail_at: Option<u64>,
    }

    impl Ride for Synthetic {
        fn wheel_labels(&self) -> Vec<String> {
            vec![outputs::wheel_label(true, 0), outputs::wheel_label(false, 0)]
        }
        fn step(&mut self) -> std::result::Result<(), String> {
            self.step += 1;
            if Some(self.step) == self.fail_at {
                return Err("hull energy ran away".into());
            }
            Ok(())
        }
        fn time(&self) -> f64 {
            self.step as f64 * self.dt
        }
        fn fill_row(&self, row: &mut [f64]) {
            let t = self.time();
            for (j, v) in row.iter_mut().enumerate() {
                *v = (t * (j + 1) as f64).sin();
            }
            row[0] = t;
            row[outputs::WHEEL_START + 2] = 1.0;
            row[outputs::WHEEL_START + 5] = if t > 0.5 { 0.0 } else { 1.0 };
        }
        fn vehicle_json(&self) -> Value {
            json!({"name": "synthetic"})
        }
    }

    fn loaded() -> Loaded {
        let text = "duration = 1.0\ndt = 0.001\noutput_rate = 250\n[vehicle]\npreset = \"mbt\"\n";
        Loaded::from_text("synthetic.toml", text, PathBuf::from(".")).unwrap()
    }

    #[test]
    fn rows_are_decimated_steps_and_summary_matches_the_file() {
        let loaded = loaded();
        let timing = loaded.scenario.timing();
        let dir = tempfile::tempdir().unwrap();
        let mut ride = Synthetic { step: 0, dt: 0.001, fail_at: None };
        let summary = simulate(&loaded, &mut ride, timing, dir.path(), true).unwrap();
        let table = crate::table::Table::read(&dir.path().join("timeseries.csv")).unwrap();
        let t = table.column("timeseries.csv", "t").unwrap();
        assert_eq!(t.len(), 251);
        assert!(t.iter().enumerate().all(|(k, t)| (t - k as f64 * 0.004).abs() < 1e-12));
        let az = table.column("timeseries.csv", "driver_az").unwrap();
        let rms = numerics::stats::rms(az);
        assert!((summary["seat"]["driver_az"]["rms"].as_f64().unwrap() - rms).abs() < 1e-12);
        // wR1 is off the ground for t > 0.5 s: rows 126..=250 of 251.
        let lift = summary["wheels"]["R1"]["lift_off_fraction"].as_f64().unwrap();
        assert!((lift - 125.0 / 251.0).abs() < 1e-12, "{lift}");
    }

    #[test]
    fn a_failing_step_names_the_time_and_leaves_no_timeseries() {
        let loaded = loaded();
        let dir = tempfile::tempdir().unwrap();
        let mut ride = Synthetic { step: 0, dt: 0.001, fail_at: Some(321) };
        let err =
            simulate(&loaded, &mut ride, loaded.scenario.timing(), dir.path(), true).unwrap_err().to_string();
        assert!(
            err.contains("t = 0.321") && err.contains("hull energy ran away") && err.contains("smaller dt"),
            "{err}"
        );
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "nothing left in the output folder");
    }
}
