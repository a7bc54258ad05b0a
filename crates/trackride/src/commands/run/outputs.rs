//! What a run writes besides summary.json: the streamed timeseries.csv and the SVG plots, each a
//! sample sink of the scenario's session.
//!
//! Memory: the CSV is written row by row; plots keep a bounded min/max envelope per channel.

use std::io::Write;
use std::path::Path;
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::thread::JoinHandle;

use anyhow::{anyhow, Context, Result};
use scenario::columns::{PER_WHEEL, SEAT_CHANNELS, WHEEL_START};
use scenario::SampleSink;

use crate::number::write_number;
use crate::output::{write_atomic, AtomicFile};
use crate::plot::{render_svg, Chart, Envelope, Series};

/// Streams rows into timeseries.csv. Numbers are the shortest that read back to the exact `f64`
/// values ([`write_number`]), so the file is identical between runs.
///
/// Formatting and writing take a thread of their own, fed batches of rows through a bounded
/// queue, so the text is made on the other core while the model steps. The batches go round a
/// fixed set of buffers (the writer hands each back once written), so the stepping loop allocates
/// nothing, and a writer that falls behind holds the model back instead of filling memory.
pub struct TimeseriesWriter {
    width: usize,
    /// Rows not yet handed to the writer, row after row.
    batch: Vec<f64>,
    to_writer: Option<SyncSender<Vec<f64>>>,
    written: Receiver<Vec<f64>>,
    writer: Option<JoinHandle<Result<AtomicFile>>>,
}

/// Rows in one batch handed to the writer thread.
const BATCH_ROWS: usize = 512;

/// Batches in circulation: one being filled, one being written, one queued between.
const BATCHES: usize = 3;

impl TimeseriesWriter {
    pub fn create(path: &Path, columns: &[String]) -> Result<Self> {
        let mut file = AtomicFile::create(path)?;
        writeln!(file, "{}", columns.join(",")).context("writing timeseries.csv")?;
        let width = columns.len();
        let (to_writer, queued) = sync_channel::<Vec<f64>>(BATCHES);
        let (hand_back, written) = sync_channel::<Vec<f64>>(BATCHES);
        for _ in 1..BATCHES {
            hand_back.send(Vec::with_capacity(BATCH_ROWS * width)).expect("the receiver is alive");
        }
        let writer = std::thread::Builder::new()
            .name("timeseries.csv".into())
            .spawn(move || -> Result<AtomicFile> {
                let mut line = String::with_capacity(32 * width);
                for mut batch in queued {
                    for row in batch.chunks_exact(width) {
                        format_row(&mut line, row);
                        file.write_all(line.as_bytes()).context("writing timeseries.csv")?;
                    }
                    batch.clear();
                    // the run may have ended (an error) and stopped taking buffers back
                    let _ = hand_back.send(batch);
                }
                Ok(file)
            })
            .context("starting the timeseries.csv writer")?;
        Ok(Self {
            width,
            batch: Vec::with_capacity(BATCH_ROWS * width),
            to_writer: Some(to_writer),
            written,
            writer: Some(writer),
        })
    }

    /// Queues one row; an error the writer met (a full disk) comes back here or at commit.
    pub fn write_row(&mut self, row: &[f64]) -> Result<()> {
        debug_assert_eq!(row.len(), self.width);
        self.batch.extend_from_slice(row);
        if self.batch.len() >= BATCH_ROWS * self.width {
            self.hand_over()?;
        }
        Ok(())
    }

    fn hand_over(&mut self) -> Result<()> {
        let delivered = match (&self.to_writer, self.written.recv()) {
            (Some(to_writer), Ok(empty)) => {
                let full = std::mem::replace(&mut self.batch, empty);
                to_writer.send(full).is_ok()
            }
            _ => false,
        };
        if delivered {
            Ok(())
        } else {
            // the writer stopped: its error says why
            Err(self.finish().err().unwrap_or_else(|| anyhow!("the timeseries.csv writer stopped")))
        }
    }

    /// Hands over what is left and waits for the writer.
    fn finish(&mut self) -> Result<AtomicFile> {
        if let Some(to_writer) = self.to_writer.take() {
            if !self.batch.is_empty() {
                let _ = to_writer.send(std::mem::take(&mut self.batch));
            }
        }
        let writer =
            self.writer.take().ok_or_else(|| anyhow!("the timeseries.csv writer already stopped"))?;
        writer.join().map_err(|_| anyhow!("the timeseries.csv writer panicked"))?
    }

    pub fn commit(mut self) -> Result<()> {
        self.finish()?.commit()
    }
}

impl Drop for TimeseriesWriter {
    /// Uncommitted (a failed run), the writer is waited for so that its temporary file is gone
    /// before the process ends.
    fn drop(&mut self) {
        if self.writer.is_some() {
            let _ = self.finish();
        }
    }
}

/// One line of timeseries.csv; contact columns are written as 0/1.
fn format_row(line: &mut String, row: &[f64]) {
    line.clear();
    for (j, v) in row.iter().enumerate() {
        if j > 0 {
            line.push(',');
        }
        let is_contact = j >= WHEEL_START && (j - WHEEL_START) % PER_WHEEL == 2;
        if is_contact {
            line.push(if *v != 0.0 { '1' } else { '0' });
        } else {
            write_number(line, *v);
        }
    }
    line.push('\n');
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
    Parquet(Box<crate::parquet::ParquetTimeseriesWriter>),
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
