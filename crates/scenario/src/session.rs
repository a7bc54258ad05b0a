//! The one way a scenario is stepped: a [`Session`] owns the built model, advances it step by step
//! to the scenario's end and hands every output row (one at t = 0, then one every `decimation`
//! steps) to the sinks it is given: the CLI's timeseries writer and plots, the recorder behind
//! summary.json, the ride-limit search's criterion, the Python package's arrays.
//!
//! A step that fails, or a row with a non-finite value, ends the run with the time it happened and
//! what to change.

use serde_json::Value;

use crate::columns;
use crate::model::{self, Ride};
use crate::schema::{Loaded, Timing};
use crate::summary::{summary_json, SummaryRecorder};
use crate::{Error, Result};

/// Takes the rows of a run as they are produced.
pub trait SampleSink {
    /// One row in the order of [`Session::columns`]; an error (a full disk) ends the run.
    fn push_row(&mut self, row: &[f64]) -> std::result::Result<(), String>;
}

/// Steps between calls of the progress callback: reading a clock every step would cost more than
/// the step.
pub const PROGRESS_EVERY: u64 = 1024;

/// A built scenario, ready to step.
pub struct Session {
    loaded: Loaded,
    ride: Box<dyn Ride>,
    timing: Timing,
    columns: Vec<String>,
    row: Vec<f64>,
}

impl Session {
    /// Builds the model of a checked scenario (errors name the scenario's key or file line).
    pub fn new(loaded: Loaded) -> Result<Self> {
        let ride = model::build(&loaded)?;
        Ok(Self::with_ride(loaded, ride))
    }

    /// A session over a given ride (tests step synthetic ones).
    pub fn with_ride(loaded: Loaded, ride: Box<dyn Ride>) -> Self {
        let timing = loaded.scenario.timing();
        let columns = columns::columns(&ride.wheel_labels());
        let row = vec![0.0; columns.len()];
        Self { loaded, ride, timing, columns, row }
    }

    pub fn loaded(&self) -> &Loaded {
        &self.loaded
    }

    pub fn timing(&self) -> Timing {
        self.timing
    }

    /// The row's columns (see [`columns::columns`]).
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    pub fn ride(&self) -> &dyn Ride {
        self.ride.as_ref()
    }

    /// The newest row handed to the sinks.
    pub fn last_row(&self) -> &[f64] {
        &self.row
    }

    /// Steps the scenario to its end, handing every row to `sinks` and the step count to
    /// `progress` every [`PROGRESS_EVERY`] steps.
    pub fn run(&mut self, sinks: &mut [&mut dyn SampleSink], progress: &mut dyn FnMut(u64)) -> Result<()> {
        self.step_to_end(None, sinks, progress)
    }

    fn step_to_end(
        &mut self,
        mut recorder: Option<&mut SummaryRecorder>,
        sinks: &mut [&mut dyn SampleSink],
        progress: &mut dyn FnMut(u64),
    ) -> Result<()> {
        let dt = self.loaded.scenario.dt;
        self.ride.fill_row(&mut self.row);
        hand_out(recorder.as_deref_mut(), sinks, &self.row)?;
        for step in 1..=self.timing.steps {
            self.ride.step().map_err(|e| {
                // the model's own advice (a step size, an overturn's cause) stands; otherwise the step
                let advice = if e.contains("dt") || self.ride.overturned() {
                    String::new()
                } else {
                    format!("; try a smaller dt (now {dt} s)")
                };
                Error::failed(format!(
                    "simulation failed at t = {:.6} s (step {step}): {e}{advice}",
                    self.ride.time()
                ))
            })?;
            if step % self.timing.decimation == 0 {
                self.ride.fill_row(&mut self.row);
                if let Some(j) = self.row.iter().position(|v| !v.is_finite()) {
                    return Err(Error::failed(format!(
                        "simulation failed at t = {:.6} s (step {step}): {} is {}; try a smaller dt (now {dt} s)",
                        self.ride.time(),
                        self.columns[j],
                        self.row[j],
                    )));
                }
                hand_out(recorder.as_deref_mut(), sinks, &self.row)?;
            }
            if step % PROGRESS_EVERY == 0 {
                progress(step);
            }
        }
        Ok(())
    }

    /// [`Self::run`] with the recorder of summary.json fed too; returns the summary.
    pub fn run_with_summary(
        &mut self,
        sinks: &mut [&mut dyn SampleSink],
        progress: &mut dyn FnMut(u64),
    ) -> Result<Value> {
        let mut recorder =
            SummaryRecorder::new(self.columns.clone(), self.timing.output_rate, self.timing.rows);
        self.step_to_end(Some(&mut recorder), sinks, progress)?;
        summary_json(&self.loaded, self.ride.as_ref(), self.timing, &self.row, &recorder)
    }
}

fn hand_out(
    recorder: Option<&mut SummaryRecorder>,
    sinks: &mut [&mut dyn SampleSink],
    row: &[f64],
) -> Result<()> {
    if let Some(recorder) = recorder {
        recorder.push_row(row);
    }
    for sink in sinks.iter_mut() {
        sink.push_row(row).map_err(Error::failed)?;
    }
    Ok(())
}

/// Every row of a run kept in memory, column by column (the Python package's timeseries, the
/// rows a run's report is drawn from).
pub struct ColumnRecorder {
    pub columns: Vec<Vec<f64>>,
}

impl ColumnRecorder {
    /// Room for `rows` rows of `width` columns.
    pub fn new(width: usize, rows: usize) -> Self {
        Self { columns: (0..width).map(|_| Vec::with_capacity(rows)).collect() }
    }
}

impl SampleSink for ColumnRecorder {
    fn push_row(&mut self, row: &[f64]) -> std::result::Result<(), String> {
        for (column, value) in self.columns.iter_mut().zip(row) {
            column.push(*value);
        }
        Ok(())
    }
}
