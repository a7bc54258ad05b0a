//! `trackride run [SCENARIO.toml] [--out DIR] [--quiet] [--check]`: a ride over terrain, streamed to
//! DIR/timeseries.csv, with DIR/summary.json, SVG plots of the hull, the seat and the wheels, and the
//! 3D replay DIR/view.html (with DIR/view-meta.json, for `trackride view`).
//!
//! The scenario is read and checked completely (and the model built) before anything is written, so
//! bad input leaves no output. The rows are written as the simulation goes; a run that fails
//! numerically reports the time and leaves no timeseries.csv behind.

pub mod outputs;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use scenario::columns::SEAT_CHANNELS;
use scenario::{ColumnRecorder, Loaded, SampleSink, Session};
use serde_json::Value;

use crate::error::usage;
use outputs::{Format, PlotRecorder, Timeseries};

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
    /// Timeseries file format: csv (timeseries.csv) or parquet (timeseries.parquet, the same
    /// columns; pandas, pyarrow and MATLAB's parquetread read it).
    #[arg(long, default_value = "csv")]
    pub format: String,
    /// Also cue the run onto this motion-platform preset (see `trackride platform list`), writing
    /// platform.csv and cueing.json beside the timeseries, as `trackride cue` does.
    #[arg(long)]
    pub platform: Option<String>,
}

pub fn run(args: Args) -> Result<()> {
    let loaded = match &args.scenario {
        Some(path) => Loaded::from_file(path)?,
        None => Loaded::builtin()?,
    };
    let preset = args.platform.as_deref().map(crate::commands::platform::platform_preset).transpose()?;
    let format = match args.format.as_str() {
        "csv" => Format::Csv,
        "parquet" => Format::Parquet,
        other => return Err(usage(format!("--format: '{other}' is not one of csv, parquet"))),
    };
    let mut session = Session::new(loaded)?;
    let timing = session.timing();
    let loaded = session.loaded().clone();
    if args.check {
        println!(
            "{}: ok ({} steps of {} s, {} rows at {} Hz, {} road wheels)",
            loaded.name,
            timing.steps,
            loaded.scenario.dt,
            timing.rows,
            timing.output_rate,
            session.ride().wheel_labels().len()
        );
        return Ok(());
    }
    prepare_out_dir(&args.out)?;
    let started = Instant::now();
    let mut frames = crate::view::Frames::new(session.columns(), timing.output_rate)?;
    let summary = match &preset {
        None => simulate(&mut session, &args.out, format, args.quiet, View::Draw(&mut frames))?,
        Some(preset) => {
            // the view shows the platform's cued motion, which needs the finished timeseries
            let summary = simulate(&mut session, &args.out, format, args.quiet, View::Record(&mut frames))?;
            let cued = crate::commands::cue::cue_run_dir(&args.out, preset, None, args.quiet)?;
            crate::view::write_run_view(&args.out, &loaded, session.ride().built(), &frames, Some(&cued))?;
            summary
        }
    };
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
        for name in SEAT_CHANNELS {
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

/// What [`simulate`] does with the 3D view of the run.
pub enum View<'a> {
    /// No view.
    Skip,
    /// Every row goes into the frames; the caller draws the view.
    Record(&'a mut crate::view::Frames),
    /// Every row goes into the frames, and the view is drawn with the other outputs.
    Draw(&'a mut crate::view::Frames),
}

/// Steps the session to its end, writing timeseries.csv, summary.json, the plots and the report
/// into `out`, and the 3D view as `view` says. Returns the summary.
pub fn simulate(
    session: &mut Session,
    out: &Path,
    format: Format,
    quiet: bool,
    view: View<'_>,
) -> Result<Value> {
    simulate_keeping(session, out, format, quiet, view, KEPT_VALUES)
}

/// [`simulate`], keeping the rows in memory for the plots and the report when they hold at most
/// `kept_values` values.
fn simulate_keeping(
    session: &mut Session,
    out: &Path,
    format: Format,
    quiet: bool,
    mut view: View<'_>,
    kept_values: u64,
) -> Result<Value> {
    let timing = session.timing();
    let kept = KeptRows::new(session.columns(), timing.rows, kept_values);
    let plots = PlotRecorder::new(session.columns(), timing.rows, kept.0.is_some());
    let frames = match &mut view {
        View::Record(frames) | View::Draw(frames) => Some(std::mem::take(&mut **frames)),
        View::Skip => None,
    };
    let mut writer = Timeseries::create(out, format, session.columns(), OnWriter { kept, plots, frames })?;

    let started = Instant::now();
    let mut bar: Option<indicatif::ProgressBar> = None;
    let mut progress = |step: u64| match &bar {
        Some(b) => b.set_position(step),
        None if started.elapsed() > Duration::from_secs(1) => {
            let b = crate::progress::bar(timing.steps, quiet, "run");
            b.set_position(step);
            bar = Some(b);
        }
        None => {}
    };
    let recorded = session.run_recorded(&mut [&mut writer as &mut dyn SampleSink], &mut progress)?;
    let OnWriter { kept, plots, frames } = writer.rows_done()?;
    if let (Some(frames), View::Record(slot) | View::Draw(slot)) = (frames, &mut view) {
        **slot = frames;
    }
    let drawn = match view {
        View::Draw(frames) => Some(&*frames),
        View::Record(_) | View::Skip => None,
    };
    let (loaded, built) = (session.loaded(), session.ride().built());
    if let Some(b) = bar {
        b.finish_and_clear();
    }

    // The plots, the view and the report's figures are drawn on the other core while this one
    // evaluates the summary, and written once it has succeeded (the report's page around its
    // figures shows the summary). A report of a run too long to keep in memory reads the file
    // back, so it waits for the file.
    let table = kept.into_table(session.columns())?;
    std::thread::scope(|scope| -> Result<Value> {
        let plotting = drawn_then_written(scope, || plots.draw(out, table.as_ref()).context("writing plots"));
        let viewing = drawn.map(|frames| {
            drawn_then_written(scope, move || crate::view::draw_run_view(out, loaded, built, frames, None))
        });
        let figures = table.as_ref().map(|table| scope.spawn(move || crate::report::figures_html(table)));
        let summary = session.summary(&recorded)?;
        let (go_plots, plotting) = plotting;
        go_plots.send(()).ok();
        let viewing = viewing.map(|(go_view, viewing)| {
            go_view.send(()).ok();
            viewing
        });
        crate::output::write_json(&out.join("summary.json"), &summary)?;
        writer.commit()?;
        match (&table, figures) {
            (Some(table), Some(job)) => joined(job)
                .and_then(|figures| crate::report::write_run_report_with(out, table, &summary, &figures)),
            _ => crate::report::write_run_report(out),
        }
        .context("writing report.html")?;
        if let Some(job) = viewing {
            joined(job)?;
        }
        joined(plotting)?;
        Ok(summary)
    })
}

/// Runs `draw` on a thread of `scope` and writes what it drew once the returned sender says so;
/// dropping the sender unsent (an error on this thread first) leaves nothing written.
fn drawn_then_written<'scope, 'env, F>(
    scope: &'scope std::thread::Scope<'scope, 'env>,
    draw: F,
) -> (std::sync::mpsc::Sender<()>, std::thread::ScopedJoinHandle<'scope, Result<()>>)
where
    F: FnOnce() -> Result<crate::output::Drawn> + Send + 'scope,
{
    let (go, gate) = std::sync::mpsc::channel();
    let job = scope.spawn(move || {
        let drawn = draw()?;
        match gate.recv() {
            Ok(()) => drawn.write(),
            Err(_) => Ok(()),
        }
    });
    (go, job)
}

/// The result of a scoped job; its panic goes on as this thread's.
fn joined<T>(job: std::thread::ScopedJoinHandle<'_, T>) -> T {
    job.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))
}

/// Values of a run kept in memory for its plots and report, so they are drawn without streaming
/// every row into the plots' envelopes or reading the timeseries back; a run longer than this does
/// both instead (8 bytes a value: 128 MB).
const KEPT_VALUES: u64 = 1 << 24;

/// The columns of a run its report reads ([`crate::report::reads_column`]) and its plots draw, every
/// row, when the run is short enough.
struct KeptRows(Option<(Vec<usize>, ColumnRecorder)>);

impl KeptRows {
    fn new(columns: &[String], rows: u64, kept_values: u64) -> Self {
        let read: Vec<usize> = (0..columns.len())
            .filter(|&j| crate::report::reads_column(&columns[j]) || PlotRecorder::plots(columns, j))
            .collect();
        let keep = rows.saturating_mul(read.len() as u64) <= kept_values;
        Self(keep.then(|| {
            let recorder = ColumnRecorder::new(read.len(), rows as usize);
            (read, recorder)
        }))
    }

    fn push_row(&mut self, row: &[f64]) {
        if let Some((read, kept)) = &mut self.0 {
            for (&j, column) in read.iter().zip(&mut kept.columns) {
                column.push(row[j]);
            }
        }
    }

    fn into_table(self, headers: &[String]) -> Result<Option<crate::table::Table>> {
        self.0
            .map(|(read, kept)| {
                let headers = read.iter().map(|&j| headers[j].clone()).collect();
                crate::table::Table::from_columns("timeseries", headers, kept.columns)
            })
            .transpose()
    }
}

/// What takes the rows on the timeseries writer's thread ([`outputs::Riders`]): the rows kept for
/// the plots and the report, the plots' own envelopes when the rows are not kept, the view's
/// frames.
struct OnWriter {
    kept: KeptRows,
    plots: PlotRecorder,
    frames: Option<crate::view::Frames>,
}

impl outputs::Riders for OnWriter {
    fn push_row(&mut self, row: &[f64]) {
        self.kept.push_row(row);
        self.plots.push_row(row);
        if let Some(frames) = &mut self.frames {
            frames.push_row(row);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scenario::columns::{wheel_label, WHEEL_START};
    use scenario::{Ride, StepFailure};
    use serde_json::json;

    /// A ride whose every channel is a known function of time, failing at a chosen step.
    struct Synthetic {
        step: u64,
        dt: f64,
        fail_at: Option<u64>,
    }

    impl Ride for Synthetic {
        fn wheel_labels(&self) -> Vec<String> {
            vec![wheel_label(true, 0), wheel_label(false, 0)]
        }
        fn step(&mut self) -> std::result::Result<(), StepFailure> {
            self.step += 1;
            if Some(self.step) == self.fail_at {
                return Err(StepFailure::unadvised("hull energy ran away"));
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
            row[WHEEL_START + 2] = 1.0;
            row[WHEEL_START + 5] = if t > 0.5 { 0.0 } else { 1.0 };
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
        let dir = tempfile::tempdir().unwrap();
        let ride = Synthetic { step: 0, dt: 0.001, fail_at: None };
        let mut session = Session::with_ride(loaded, Box::new(ride));
        let summary = simulate(&mut session, dir.path(), Format::Csv, true, View::Skip).unwrap();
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

    /// A run too long to keep in memory streams its plots and reads its report back from the
    /// files: the same pictures and the same page as the run kept in memory (5 001 rows, more
    /// than the plots' and the report's points, so both thin).
    #[test]
    fn a_run_too_long_to_keep_draws_the_same_plots_and_report() {
        let text = "duration = 20.0\ndt = 0.001\noutput_rate = 250\n[vehicle]\npreset = \"mbt\"\n";
        let drawn = |kept_values: u64| {
            let dir = tempfile::tempdir().unwrap();
            let ride = Synthetic { step: 0, dt: 0.001, fail_at: None };
            let loaded = Loaded::from_text("synthetic.toml", text, PathBuf::from(".")).unwrap();
            let mut session = Session::with_ride(loaded, Box::new(ride));
            simulate_keeping(&mut session, dir.path(), Format::Csv, true, View::Skip, kept_values).unwrap();
            ["hull.svg", "seat.svg", "wheels.svg", "report.html"]
                .map(|name| std::fs::read_to_string(dir.path().join(name)).unwrap())
        };
        let (kept, streamed) = (drawn(KEPT_VALUES), drawn(0));
        for (name, (kept, streamed)) in
            ["hull.svg", "seat.svg", "wheels.svg", "report.html"].iter().zip(kept.iter().zip(&streamed))
        {
            assert!(kept.contains("<polyline") || kept.contains("<path"), "{name} draws lines");
            assert!(kept == streamed, "{name} differs between the kept and the streamed run");
        }
    }

    #[test]
    fn a_failing_step_names_the_time_and_leaves_no_timeseries() {
        let loaded = loaded();
        let dir = tempfile::tempdir().unwrap();
        let ride = Synthetic { step: 0, dt: 0.001, fail_at: Some(321) };
        let mut session = Session::with_ride(loaded, Box::new(ride));
        let err = simulate(&mut session, dir.path(), Format::Csv, true, View::Skip).unwrap_err().to_string();
        assert!(
            err.contains("t = 0.321") && err.contains("hull energy ran away") && err.contains("smaller dt"),
            "{err}"
        );
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "nothing left in the output folder");
    }
}
