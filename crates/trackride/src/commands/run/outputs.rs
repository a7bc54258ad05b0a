//! What a run writes besides summary.json: the streamed timeseries.csv and the SVG plots, each a
//! sample sink of the scenario's session.
//!
//! Memory: the CSV is written row by row; plots keep a bounded min/max envelope per channel.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};
use scenario::columns::{PER_WHEEL, SEAT_CHANNELS, WHEEL_START};
use scenario::SampleSink;

use crate::output::{write_atomic, AtomicFile};
use crate::plot::{render_svg, Chart, Envelope, Series};

/// Streams rows into timeseries.csv. Numbers are written with Rust's shortest round-trip
/// formatting, so the file reads back to the exact `f64` values and is identical between runs.
pub struct TimeseriesWriter {
    file: AtomicFile,
    width: usize,
    line: String,
}

impl TimeseriesWriter {
    pub fn create(path: &Path, columns: &[String]) -> Result<Self> {
        let mut file = AtomicFile::create(path)?;
        writeln!(file, "{}", columns.join(",")).context("writing timeseries.csv")?;
        Ok(Self { file, width: columns.len(), line: String::with_capacity(32 * columns.len()) })
    }

    /// Writes one row; contact columns are written as 0/1.
    pub fn write_row(&mut self, row: &[f64]) -> Result<()> {
        debug_assert_eq!(row.len(), self.width);
        self.line.clear();
        for (j, v) in row.iter().enumerate() {
            if j > 0 {
                self.line.push(',');
            }
            let is_contact = j >= WHEEL_START && (j - WHEEL_START) % PER_WHEEL == 2;
            if is_contact {
                self.line.push(if *v != 0.0 { '1' } else { '0' });
            } else {
                write_number(&mut self.line, *v);
            }
        }
        self.line.push('\n');
        self.file.write_all(self.line.as_bytes()).context("writing timeseries.csv")
    }

    pub fn commit(self) -> Result<()> {
        self.file.commit()
    }
}

/// The timeseries file of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Csv,
    Parquet,
}

/// The timeseries writer of a run in its format.
pub enum Timeseries {
    Csv(TimeseriesWriter),
    Parquet(crate::parquet::ParquetTimeseriesWriter),
}

impl Timeseries {
    pub fn commit(self) -> Result<()> {
        match self {
            Timeseries::Csv(w) => w.commit(),
            Timeseries::Parquet(w) => w.commit(),
        }
    }
}

impl SampleSink for Timeseries {
    fn push_row(&mut self, row: &[f64]) -> std::result::Result<(), String> {
        match self {
            Timeseries::Csv(w) => w.write_row(row),
            Timeseries::Parquet(w) => w.write_row(row),
        }
        .map_err(|e| format!("{e:#}"))
    }
}

impl SampleSink for TimeseriesWriter {
    fn push_row(&mut self, row: &[f64]) -> std::result::Result<(), String> {
        self.write_row(row).map_err(|e| format!("{e:#}"))
    }
}

impl SampleSink for PlotRecorder {
    fn push_row(&mut self, row: &[f64]) -> std::result::Result<(), String> {
        let t = row[0];
        for (j, env) in &mut self.plotted {
            env.push(t, row[*j]);
        }
        Ok(())
    }
}

/// Appends `v` in the shortest form that reads back to the same `f64`: plain decimals for
/// magnitudes from 1e-4 to 1e15, exponent form (`1.5e-7`) outside, so tiny values do not spell
/// out dozens of zeros.
pub fn write_number(out: &mut String, v: f64) {
    use std::fmt::Write as _;
    let magnitude = v.abs();
    if v == 0.0 {
        out.push('0');
    } else if (1e-4..1e15).contains(&magnitude) {
        let _ = write!(out, "{v}");
    } else {
        let _ = write!(out, "{v:e}");
    }
}

/// Points per plotted channel; each channel streams into a [`crate::plot::Envelope`], so memory
/// does not grow with the run and the peaks survive.
const PLOT_POINTS: usize = 3000;

/// The plotted channels of a run, each streamed into a bounded envelope.
pub struct PlotRecorder {
    columns: Vec<String>,
    /// Envelopes of the plotted columns, by column index.
    plotted: Vec<(usize, Envelope)>,
}

/// Columns drawn in hull.svg and seat.svg.
const HULL_PLOTTED: [&str; 3] = ["hull_z", "roll", "pitch"];

impl PlotRecorder {
    pub fn new(columns: &[String], total_rows: u64) -> Self {
        let plotted = columns
            .iter()
            .enumerate()
            .filter(|(j, name)| {
                HULL_PLOTTED.contains(&name.as_str())
                    || SEAT_CHANNELS.contains(&name.as_str())
                    || (*j >= WHEEL_START && (j - WHEEL_START) % PER_WHEEL == 0)
            })
            .map(|(j, _)| (j, Envelope::new(total_rows as usize, PLOT_POINTS)))
            .collect();
        Self { columns: columns.to_vec(), plotted }
    }

    /// Writes hull.svg, seat.svg and wheels.svg into `dir`.
    pub fn write_plots(self, dir: &Path) -> Result<()> {
        let mut by_name: std::collections::HashMap<String, Vec<(f64, f64)>> =
            std::collections::HashMap::new();
        for (j, env) in self.plotted {
            by_name.insert(self.columns[j].clone(), env.finish());
        }
        let mut take = |name: &str| by_name.remove(name).unwrap_or_default();
        let chart = |title: &str, y_label: &str, series: Vec<Series>| Chart {
            title: title.into(),
            x_label: "t (s)".into(),
            y_label: y_label.into(),
            series,
            ..Default::default()
        };
        let deg = |points: Vec<(f64, f64)>| {
            points.into_iter().map(|(t, a)| (t, a.to_degrees())).collect::<Vec<_>>()
        };
        let hull = vec![
            chart("Hull heave", "hull_z (m)", vec![Series::line("hull_z", take("hull_z"), 0)]),
            chart(
                "Hull attitude",
                "angle (deg)",
                vec![
                    Series::line("roll", deg(take("roll")), 1),
                    Series::line("pitch", deg(take("pitch")), 2),
                ],
            ),
        ];
        write_atomic(&dir.join("hull.svg"), render_svg(&hull, 1000, 320)?.as_bytes())?;
        let seat = vec![
            chart(
                "Driver's seat specific force (hull frame)",
                "m/s²",
                vec![
                    Series::line("driver_ax", take("driver_ax"), 0),
                    Series::line("driver_ay", take("driver_ay"), 1),
                    Series::line("driver_az", take("driver_az"), 2),
                ],
            ),
            chart(
                "Hull angular velocity at the seat",
                "rad/s",
                vec![
                    Series::line("driver_wx", take("driver_wx"), 0),
                    Series::line("driver_wy", take("driver_wy"), 1),
                    Series::line("driver_wz", take("driver_wz"), 2),
                ],
            ),
        ];
        write_atomic(&dir.join("seat.svg"), render_svg(&seat, 1000, 320)?.as_bytes())?;
        let mut left = Vec::new();
        let mut right = Vec::new();
        let wheel_names: Vec<String> = self
            .columns
            .iter()
            .skip(WHEEL_START)
            .step_by(PER_WHEEL)
            .map(|c| c.trim_end_matches("_travel").trim_start_matches('w').to_string())
            .collect();
        for (i, label) in wheel_names.iter().enumerate() {
            let series = Series::line(label.clone(), take(&format!("w{label}_travel")), i % 8);
            if label.starts_with('L') {
                left.push(series);
            } else {
                right.push(series);
            }
        }
        let wheels = vec![
            chart("Left road wheels: suspension travel (+ = bump)", "travel (m)", left),
            chart("Right road wheels: suspension travel (+ = bump)", "travel (m)", right),
        ];
        write_atomic(&dir.join("wheels.svg"), render_svg(&wheels, 1000, 320)?.as_bytes())?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_and_stay_short() {
        for v in [0.0, -0.0, 1.0, -2.5e-7, 9.81, 1e-4, 123456.789, 3e20, f64::MIN_POSITIVE, 1.0 / 3.0] {
            let mut s = String::new();
            write_number(&mut s, v);
            assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
            assert!(s.len() <= 24, "{s}");
        }
    }
}
