//! The one way a scenario is stepped: a [`Session`] owns the built model, advances it step by step
//! to the scenario's end and hands every output row (one at t = 0, then one every `decimation`
//! steps) to the sinks it is given: the CLI's timeseries writer and plots, the recorder behind
//! summary.json, the ride-limit search's criterion, the Python package's arrays. The FMU steps
//! the same session a communication step at a time ([`Session::advance`]), with the same
//! per-step body ([`Session::step_once`]).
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
    /// Steps taken so far (the step number failures name).
    steps_done: u64,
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
        Self { loaded, ride, timing, columns, row, steps_done: 0 }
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
        self.fill_row();
        hand_out(recorder.as_deref_mut(), sinks, &self.row)?;
        // a count down to the next row, not `step % decimation`: a 64-bit division every step
        let mut until_row = self.timing.decimation;
        for step in 1..=self.timing.steps {
            until_row -= 1;
            let row_due = until_row == 0;
            if row_due {
                until_row = self.timing.decimation;
            }
            self.step_once(row_due)?;
            if row_due {
                hand_out(recorder.as_deref_mut(), sinks, &self.row)?;
            }
            if step % PROGRESS_EVERY == 0 {
                progress(step);
            }
        }
        Ok(())
    }

    /// One step: the ride stepped, a failure reported with the time, the step number and what to
    /// change; with `fill_row`, the row of the new state filled and checked (a non-finite value
    /// fails the same way). The body of every run's loop and of the FMU's communication steps.
    pub fn step_once(&mut self, fill_row: bool) -> Result<()> {
        let dt = self.loaded.scenario.dt;
        let step = self.steps_done + 1;
        self.ride.step().map_err(|e| {
            // the model's own advice (a step size, an overturn's cause) stands; otherwise the step
            let advice = if e.advised { String::new() } else { format!("; try a smaller dt (now {dt} s)") };
            Error::failed(format!(
                "simulation failed at t = {:.6} s (step {step}): {}{advice}",
                self.ride.time(),
                e.message
            ))
        })?;
        self.steps_done = step;
        if fill_row {
            self.ride.fill_row(&mut self.row);
            if let Some(j) = first_non_finite(&self.row) {
                return Err(Error::failed(format!(
                    "simulation failed at t = {:.6} s (step {step}): {} is {}; try a smaller dt (now {dt} s)",
                    self.ride.time(),
                    self.columns[j],
                    self.row[j],
                )));
            }
        }
        Ok(())
    }

    /// `n` steps (at least one), the row filled and checked after the last: a co-simulation's
    /// communication step of `n`·dt. Returns the row.
    pub fn advance(&mut self, n: u64) -> Result<&[f64]> {
        for i in 1..=n {
            self.step_once(i == n)?;
        }
        Ok(&self.row)
    }

    /// Fills the row from the ride's current state (the row at t = 0 before the first step).
    pub fn fill_row(&mut self) -> &[f64] {
        self.ride.fill_row(&mut self.row);
        &self.row
    }

    /// Steps taken so far.
    pub fn steps_done(&self) -> u64 {
        self.steps_done
    }

    /// The ride, to set its run-time inputs (driver, speed command, trigger) between steps.
    pub fn ride_mut(&mut self) -> &mut dyn Ride {
        self.ride.as_mut()
    }

    /// A copy of the session in its current state, when its ride can be copied
    /// ([`Ride::boxed_clone`]).
    pub fn try_clone(&self) -> Option<Session> {
        Some(Session {
            loaded: self.loaded.clone(),
            ride: self.ride.boxed_clone()?,
            timing: self.timing,
            columns: self.columns.clone(),
            row: self.row.clone(),
            steps_done: self.steps_done,
        })
    }

    /// [`Self::run`] with the recorder of summary.json fed too; returns the summary.
    pub fn run_with_summary(
        &mut self,
        sinks: &mut [&mut dyn SampleSink],
        progress: &mut dyn FnMut(u64),
    ) -> Result<Value> {
        let recorder = self.run_recorded(sinks, progress)?;
        self.summary(&recorder)
    }

    /// [`Self::run`] with the recorder of summary.json fed too; returns the recorder, for
    /// [`Self::summary`] (a caller may do other work with the sinks first).
    pub fn run_recorded(
        &mut self,
        sinks: &mut [&mut dyn SampleSink],
        progress: &mut dyn FnMut(u64),
    ) -> Result<SummaryRecorder> {
        let mut recorder =
            SummaryRecorder::new(self.columns.clone(), self.timing.output_rate, self.timing.rows);
        self.step_to_end(Some(&mut recorder), sinks, progress)?;
        Ok(recorder)
    }

    /// summary.json of the run so far, from what `recorder` took of its rows.
    pub fn summary(&self, recorder: &SummaryRecorder) -> Result<Value> {
        summary_json(&self.loaded, self.ride.as_ref(), self.timing, &self.row, recorder)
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

/// The index of the first NaN or infinite value. Every row passes this test, so it is written to
/// run four values to an instruction: `v * 0` is zero for a finite `v` and NaN otherwise, and a
/// NaN survives any sum; only a failing row is searched value by value.
fn first_non_finite(values: &[f64]) -> Option<usize> {
    let mut sums = [0.0; 4];
    let chunks = values.chunks_exact(4);
    let rest = chunks.remainder();
    for chunk in chunks {
        for (sum, &v) in sums.iter_mut().zip(chunk) {
            *sum += v * 0.0;
        }
    }
    for (sum, &v) in sums.iter_mut().zip(rest) {
        *sum += v * 0.0;
    }
    let all_finite = sums.iter().all(|&sum| sum == 0.0);
    if all_finite {
        None
    } else {
        values.iter().position(|v| !v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;

    /// The fast test finds what a search value by value finds, wherever the bad value sits (in
    /// the groups of four or in the remainder) and whatever it is, and passes extreme finite values.
    #[test]
    fn the_first_non_finite_value_is_found_wherever_it_is() {
        for len in [0, 1, 3, 4, 5, 8, 54, 55] {
            let row: Vec<f64> =
                (0..len).map(|i| if i % 3 == 0 { f64::MAX } else { -(i as f64) * 1e-310 }).collect();
            assert_eq!(first_non_finite(&row), None, "len {len}");
            for at in 0..len {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut with_bad = row.clone();
                    with_bad[at] = bad;
                    if at + 1 < len {
                        with_bad[len - 1] = f64::NAN;
                    }
                    assert_eq!(first_non_finite(&with_bad), Some(at), "len {len} at {at} {bad}");
                }
            }
        }
    }

    const BUMP: &str = "duration = 2.0\ndt = 0.001\noutput_rate = 500\n[vehicle]\npreset = \"m113\"\n\
        [terrain]\ntype = \"flat\"\n[[terrain.obstacles]]\ntype = \"half_round\"\nat = 1.0\nradius = 0.15\n\
        [motion]\nspeed_kmh = 15\n";

    fn session() -> Session {
        Session::new(Loaded::from_text("bump.toml", BUMP, PathBuf::from(".")).unwrap()).unwrap()
    }

    fn run_rows() -> Vec<Vec<f64>> {
        struct Rows(Vec<Vec<f64>>);
        impl SampleSink for Rows {
            fn push_row(&mut self, row: &[f64]) -> std::result::Result<(), String> {
                self.0.push(row.to_vec());
                Ok(())
            }
        }
        let mut rows = Rows(Vec::new());
        session().run(&mut [&mut rows], &mut |_| {}).unwrap();
        rows.0
    }

    /// A co-simulation stepping by communication steps sees the very rows the run writes.
    #[test]
    fn advancing_by_chunks_gives_the_run_rows_bit_for_bit() {
        let rows = run_rows();
        let mut s = session();
        let decimation = s.timing().decimation;
        assert_eq!(s.fill_row(), rows[0].as_slice());
        for (k, row) in rows.iter().enumerate().skip(1) {
            assert_eq!(s.advance(decimation).unwrap(), row.as_slice(), "row {k}");
        }
        assert_eq!(s.steps_done(), s.timing().steps);
        // ten rows' worth of steps at once lands on the same row too
        let mut s = session();
        assert_eq!(s.advance(10 * decimation).unwrap(), rows[10].as_slice());
    }

    /// A copy taken mid-run continues exactly as the original does.
    #[test]
    fn a_cloned_session_continues_identically() {
        let mut s = session();
        s.advance(50).unwrap();
        let mut copy = s.try_clone().unwrap();
        assert_eq!(s.advance(100).unwrap(), copy.advance(100).unwrap());
        assert_eq!(copy.steps_done(), 150);
    }

    /// The run-time inputs reach the vehicle: the pedals speed it up, a speed command slows it
    /// down, and releasing the driver returns to the scenario's speed.
    #[test]
    fn driver_inputs_and_speed_command_drive_the_ride() {
        let speed = columns::BASE_COLUMNS.iter().position(|c| *c == "speed").unwrap();
        let mut s = session();
        let v0 = s.fill_row()[speed];
        let full = vehicle::DriverInput { throttle: 1.0, brake: 0.0, steering: 0.0 };
        s.ride_mut().set_driver(Some(full)).unwrap();
        let v1 = s.advance(1000).unwrap()[speed];
        assert!(v1 > v0 + 0.5, "{v0} -> {v1}");
        s.ride_mut().set_driver(None).unwrap();
        s.ride_mut().set_speed_command(Some(0.0)).unwrap();
        let v2 = s.advance(500).unwrap()[speed];
        assert!(v2 < v1 - 0.5, "{v1} -> {v2}");
        assert!(s.ride_mut().set_speed_command(Some(-1.0)).unwrap_err().contains("speed_command"));
        let bad = vehicle::DriverInput { throttle: 2.0, ..full };
        assert!(s.ride_mut().set_driver(Some(bad)).unwrap_err().contains("driver.throttle"));
        assert!(!s.ride().has_gun(), "the m113 has no gun");
        assert!(s.ride_mut().fire().is_err());
    }
}
