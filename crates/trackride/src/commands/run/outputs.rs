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

use crate::number::{put_number, NUMBER_ROOM};
use crate::output::{AtomicFile, Drawn};
use crate::plot::{render_svg, thin_columns, Chart, Envelope, Series};
use crate::table::Table;

/// A timeseries file as rows arrive: timeseries.csv or timeseries.parquet.
pub trait RowFile: Send + 'static {
    fn write_row(&mut self, row: &[f64]) -> Result<()>;
    /// Finishes the file and moves it into place (see [`AtomicFile`]).
    fn commit(self: Box<Self>) -> Result<()>;
    /// Appends rows already made text by [`RowText`], where the file is text.
    fn write_text(&mut self, _text: &[u8]) -> Result<()> {
        Err(anyhow!("the timeseries file is not text"))
    }
}

/// timeseries.csv. Numbers are the shortest that read back to the exact `f64` values
/// ([`crate::number::write_number`]), so the file is identical between runs.
pub struct CsvRows {
    file: AtomicFile,
    line: RowText,
}

impl CsvRows {
    pub fn create(path: &Path, columns: &[String]) -> Result<Self> {
        let mut file = AtomicFile::create(path)?;
        writeln!(file, "{}", columns.join(",")).context("writing timeseries.csv")?;
        Ok(Self { file, line: RowText::new(columns.len()) })
    }
}

impl RowFile for CsvRows {
    fn write_row(&mut self, row: &[f64]) -> Result<()> {
        let line = self.line.of(row);
        self.file.write_all(line).context("writing timeseries.csv")
    }

    fn commit(self: Box<Self>) -> Result<()> {
        self.file.commit()
    }

    fn write_text(&mut self, text: &[u8]) -> Result<()> {
        self.file.write_all(text).context("writing timeseries.csv")
    }
}

impl RowFile for crate::parquet::ParquetTimeseriesWriter {
    fn write_row(&mut self, row: &[f64]) -> Result<()> {
        crate::parquet::ParquetTimeseriesWriter::write_row(self, row)
    }

    fn commit(self: Box<Self>) -> Result<()> {
        crate::parquet::ParquetTimeseriesWriter::commit(*self)
    }
}

/// Sinks fed on the timeseries writer's thread rather than the stepping one: every row, in order
/// (whichever thread made its text), handed back by [`Timeseries::rows_done`]. What the plots, the
/// report and the view keep of the rows costs the stepping thread nothing then.
pub trait Riders: Send + 'static {
    fn push_row(&mut self, row: &[f64]);
}

impl Riders for () {
    fn push_row(&mut self, _row: &[f64]) {}
}

/// The timeseries file of a run, written on a thread of its own: the rows go over in batches
/// through a bounded queue, so the text (or the columns) are made on the other core while the
/// model steps, and the [`Riders`] take the rows there too. The batches go round a fixed set of
/// buffers (the writer hands each back once written), so the stepping loop allocates nothing,
/// and a writer that falls behind holds the model back instead of filling memory. A CSV writer
/// that falls behind has the text of the next batch made here instead (a batch's text costs
/// about what stepping it does), so neither core waits for the other, whichever of the two is
/// the faster; the file is the same bytes.
pub struct Timeseries<R: Riders = ()> {
    width: usize,
    /// Rows not yet handed to the writer, row after row.
    batch: Vec<f64>,
    to_writer: Option<SyncSender<ToWriter>>,
    written: Receiver<Vec<f64>>,
    writer: Option<JoinHandle<Result<()>>>,
    /// For a CSV file: the lines, and the text buffers the writer hands back once written, each
    /// with a batch buffer to go on with in place of the one whose text it holds.
    text_here: Option<(RowText, Receiver<TextAndRows>)>,
    riders_back: Receiver<R>,
    /// Batches whose text was made on this thread.
    batches_made_here: usize,
}

/// A batch's text and, beside it, a buffer of rows: what the stepping thread takes when it makes
/// a batch's text itself.
type TextAndRows = (Vec<u8>, Vec<f64>);

/// What the writer thread is handed.
enum ToWriter {
    Rows(Vec<f64>),
    /// Rows already made text, the lines end to end, and the rows themselves, for the riders.
    Text(Vec<u8>, Vec<f64>),
    /// Every row has been handed over: the riders come back.
    RowsDone,
    /// The run is complete: finish the file and move it into place. A writer whose queue closes
    /// without this drops its file, temporary and all.
    Commit,
}

/// Rows in one batch handed to the writer thread.
const BATCH_ROWS: usize = 512;

/// Batches in circulation: one being filled, one being written, one queued between.
const BATCHES: usize = 3;

/// Text buffers in circulation, each a batch's lines: one being filled, one queued or written.
const TEXTS: usize = 2;

impl<R: Riders> Timeseries<R> {
    /// The run's timeseries in `format` under `out`, with a header of `columns`, and `riders` fed
    /// every row beside it.
    pub fn create(out: &Path, format: Format, columns: &[String], riders: R) -> Result<Self> {
        let file: Box<dyn RowFile> = match format {
            Format::Csv => Box::new(CsvRows::create(&out.join("timeseries.csv"), columns)?),
            Format::Parquet => Box::new(crate::parquet::ParquetTimeseriesWriter::create(
                &out.join("timeseries.parquet"),
                columns,
            )?),
        };
        Self::on_thread(file, columns.len(), format == Format::Csv, riders)
    }

    fn on_thread(mut file: Box<dyn RowFile>, width: usize, is_text: bool, riders: R) -> Result<Self> {
        let batch = || Vec::with_capacity(BATCH_ROWS * width);
        let (to_writer, queued) = sync_channel::<ToWriter>(BATCHES + TEXTS + 2);
        let (hand_back, written) = sync_channel::<Vec<f64>>(BATCHES);
        for _ in 1..BATCHES {
            hand_back.send(batch()).expect("the receiver is alive");
        }
        let (text_back, texts_written) = sync_channel::<TextAndRows>(TEXTS);
        let text_here = is_text.then(|| {
            for _ in 0..TEXTS {
                let room = BATCH_ROWS * RowText::longest_line(width);
                text_back.send((Vec::with_capacity(room), batch())).expect("the receiver is alive");
            }
            (RowText::new(width), texts_written)
        });
        let (riders_done, riders_back) = sync_channel::<R>(1);
        let mut riders = Some(riders);
        let writer = std::thread::Builder::new()
            .name("timeseries".into())
            .spawn(move || -> Result<()> {
                for message in queued {
                    match message {
                        ToWriter::Rows(mut batch) => {
                            for row in batch.chunks_exact(width) {
                                file.write_row(row)?;
                                if let Some(riders) = &mut riders {
                                    riders.push_row(row);
                                }
                            }
                            batch.clear();
                            // the run may have ended (an error) and stopped taking buffers back
                            let _ = hand_back.send(batch);
                        }
                        ToWriter::Text(mut text, mut rows) => {
                            file.write_text(&text)?;
                            if let Some(riders) = &mut riders {
                                rows.chunks_exact(width).for_each(|row| riders.push_row(row));
                            }
                            text.clear();
                            rows.clear();
                            let _ = text_back.send((text, rows));
                        }
                        ToWriter::RowsDone => {
                            if let Some(riders) = riders.take() {
                                let _ = riders_done.send(riders);
                            }
                        }
                        ToWriter::Commit => return file.commit(),
                    }
                }
                Ok(())
            })
            .context("starting the timeseries writer")?;
        Ok(Self {
            width,
            batch: batch(),
            to_writer: Some(to_writer),
            written,
            writer: Some(writer),
            text_here,
            riders_back,
            batches_made_here: 0,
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
        // no batch free means the writer has one in hand and one queued: it is behind
        let free = self.written.try_recv().ok();
        let text = match (&free, &self.text_here) {
            (None, Some((_, texts))) => texts.try_recv().ok(),
            _ => None,
        };
        let delivered = match (&self.to_writer, free, text, &mut self.text_here) {
            (Some(to_writer), None, Some((mut text, spare)), Some((lines, _))) => {
                for row in self.batch.chunks_exact(self.width) {
                    text.extend_from_slice(lines.of(row));
                }
                let rows = std::mem::replace(&mut self.batch, spare);
                self.batches_made_here += 1;
                to_writer.send(ToWriter::Text(text, rows)).is_ok()
            }
            (Some(to_writer), free, _, _) => match free.map_or_else(|| self.written.recv(), Ok) {
                Ok(empty) => {
                    let full = std::mem::replace(&mut self.batch, empty);
                    to_writer.send(ToWriter::Rows(full)).is_ok()
                }
                Err(_) => false,
            },
            _ => false,
        };
        if delivered {
            Ok(())
        } else {
            Err(self.stopped())
        }
    }

    /// The writer's error, once it has stopped (it says why).
    fn stopped(&mut self) -> anyhow::Error {
        self.finish(false).err().unwrap_or_else(|| anyhow!("the timeseries writer stopped"))
    }

    /// Hands over the rows left and waits for the writer to have taken every row: the riders,
    /// back. The file is not yet in place ([`Self::commit`]).
    pub fn rows_done(&mut self) -> Result<R> {
        let handed = match &self.to_writer {
            Some(to_writer) => {
                let last = std::mem::take(&mut self.batch);
                (last.is_empty() || to_writer.send(ToWriter::Rows(last)).is_ok())
                    && to_writer.send(ToWriter::RowsDone).is_ok()
            }
            None => false,
        };
        match (handed, self.riders_back.recv()) {
            (true, Ok(riders)) => Ok(riders),
            _ => Err(self.stopped()),
        }
    }

    /// Hands over what is left, with the word to commit when `commit`, and waits for the writer.
    fn finish(&mut self, commit: bool) -> Result<()> {
        if let Some(to_writer) = self.to_writer.take() {
            if commit {
                if !self.batch.is_empty() {
                    let _ = to_writer.send(ToWriter::Rows(std::mem::take(&mut self.batch)));
                }
                let _ = to_writer.send(ToWriter::Commit);
            }
        }
        let writer = self.writer.take().ok_or_else(|| anyhow!("the timeseries writer already stopped"))?;
        writer.join().map_err(|_| anyhow!("the timeseries writer panicked"))?
    }

    /// Writes the last rows, finishes the file and moves it into place, on the writer's thread.
    pub fn commit(mut self) -> Result<()> {
        self.finish(true)
    }
}

impl<R: Riders> Drop for Timeseries<R> {
    /// Uncommitted (a failed run), the writer is waited for so that its temporary file is gone
    /// before the process ends.
    fn drop(&mut self) {
        if self.writer.is_some() {
            let _ = self.finish(false);
        }
    }
}

/// The lines of timeseries.csv, each made in one buffer with room for its longest.
struct RowText {
    /// Room for a row of numbers ([`put_number`]), each with its comma, and the newline.
    line: Vec<u8>,
    /// Per column: whether it is a wheel's contact, written as 0/1.
    is_contact: Vec<bool>,
    scratch: String,
}

impl RowText {
    /// Bytes in the longest line of `width` columns: numbers of 24 bytes, the commas and the
    /// newline.
    fn longest_line(width: usize) -> usize {
        25 * width
    }

    fn new(width: usize) -> Self {
        Self {
            line: vec![0; width * (NUMBER_ROOM + 1) + 1],
            is_contact: (0..width).map(|j| j >= WHEEL_START && (j - WHEEL_START) % PER_WHEEL == 2).collect(),
            // room for any number, so that a line made on the stepping thread allocates nothing
            scratch: String::with_capacity(NUMBER_ROOM),
        }
    }

    /// The line of `row` (as many values as the columns), newline and all.
    fn of(&mut self, row: &[f64]) -> &[u8] {
        let mut at = 0;
        for (j, (&v, &is_contact)) in row.iter().zip(&self.is_contact).enumerate() {
            if j > 0 {
                self.line[at] = b',';
                at += 1;
            }
            if is_contact {
                self.line[at] = if v != 0.0 { b'1' } else { b'0' };
                at += 1;
            } else {
                at = put_number(&mut self.line, at, v, &mut self.scratch);
            }
        }
        self.line[at] = b'\n';
        &self.line[..at + 1]
    }
}

/// The timeseries file of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Csv,
    Parquet,
}

impl<R: Riders> SampleSink for Timeseries<R> {
    fn push_row(&mut self, row: &[f64]) -> std::result::Result<(), String> {
        self.write_row(row).map_err(|e| format!("{e:#}"))
    }
}

impl PlotRecorder {
    pub fn push_row(&mut self, row: &[f64]) {
        if let Some(streamed) = &mut self.streamed {
            let t = row[0];
            for (&j, env) in self.plotted.iter().zip(streamed) {
                env.push(t, row[j]);
            }
        }
    }
}

/// Points per plotted channel; each channel streams into a [`crate::plot::Envelope`], so memory
/// does not grow with the run and the peaks survive.
const PLOT_POINTS: usize = 3000;

/// The plotted channels of a run: thinned at the end from the rows kept in memory, or, for a run
/// too long to keep, each streamed into a bounded envelope (the same points).
pub struct PlotRecorder {
    columns: Vec<String>,
    /// The plotted columns' indices.
    plotted: Vec<usize>,
    /// Their envelopes, when streamed.
    streamed: Option<Vec<Envelope>>,
}

/// Columns drawn in hull.svg and seat.svg.
const HULL_PLOTTED: [&str; 3] = ["hull_z", "roll", "pitch"];

impl PlotRecorder {
    /// For a run of `total_rows` rows of `columns`, streamed unless the rows are `kept` in memory.
    pub fn new(columns: &[String], total_rows: u64, kept: bool) -> Self {
        let plotted: Vec<usize> = (0..columns.len()).filter(|&j| Self::plots(columns, j)).collect();
        let streamed = (!kept)
            .then(|| plotted.iter().map(|_| Envelope::new(total_rows as usize, PLOT_POINTS)).collect());
        Self { columns: columns.to_vec(), plotted, streamed }
    }

    /// Whether column `j` of `columns` is drawn.
    pub fn plots(columns: &[String], j: usize) -> bool {
        let name = columns[j].as_str();
        HULL_PLOTTED.contains(&name)
            || SEAT_CHANNELS.contains(&name)
            || (j >= WHEEL_START && (j - WHEEL_START) % PER_WHEEL == 0)
    }

    /// hull.svg, seat.svg and wheels.svg, to go into `dir`, from the streamed envelopes or else the
    /// rows kept in `kept` (which has `t` and every plotted column).
    pub fn draw(self, dir: &Path, kept: Option<&Table>) -> Result<Drawn> {
        const NAME: &str = "timeseries";
        let mut drawn = Drawn::default();
        let mut by_name: std::collections::HashMap<String, Vec<(f64, f64)>> =
            std::collections::HashMap::new();
        match (self.streamed, kept) {
            (Some(streamed), _) => {
                for (&j, env) in self.plotted.iter().zip(streamed) {
                    by_name.insert(self.columns[j].clone(), env.finish());
                }
            }
            (None, Some(kept)) => {
                let t = kept.column(NAME, "t")?;
                for &j in &self.plotted {
                    let name = &self.columns[j];
                    by_name.insert(name.clone(), thin_columns(t, kept.column(NAME, name)?, PLOT_POINTS));
                }
            }
            (None, None) => return Err(anyhow!("plots: the rows were neither streamed nor kept")),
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
        drawn.add(dir.join("hull.svg"), render_svg(&hull, 1000, 320)?);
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
        drawn.add(dir.join("seat.svg"), render_svg(&seat, 1000, 320)?);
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
        drawn.add(dir.join("wheels.svg"), render_svg(&wheels, 1000, 320)?);
        Ok(drawn)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use std::sync::mpsc::{channel, Receiver};

    /// timeseries.csv whose writer holds its first row until the test opens the gate: the writer
    /// is then behind by as many batches as the test hands over meanwhile.
    struct Gated {
        csv: CsvRows,
        gate: Option<Receiver<()>>,
    }

    impl RowFile for Gated {
        fn write_row(&mut self, row: &[f64]) -> Result<()> {
            if let Some(gate) = self.gate.take() {
                gate.recv().ok();
            }
            self.csv.write_row(row)
        }
        fn commit(self: Box<Self>) -> Result<()> {
            Box::new(self.csv).commit()
        }
        fn write_text(&mut self, text: &[u8]) -> Result<()> {
            self.csv.write_text(text)
        }
    }

    /// Every row a rider is given, in order.
    #[derive(Default)]
    struct Taken(Vec<Vec<f64>>);

    impl Riders for Taken {
        fn push_row(&mut self, row: &[f64]) {
            self.0.push(row.to_vec());
        }
    }

    /// With the writer held on its first batch, the second goes to its queue and this thread makes
    /// the text of the third and fourth (both text buffers); the file is the header and every
    /// row's line in order, as one thread writing them all makes it (the lines' own text is held
    /// to the standard library's by `number`'s tests), and the riders took every row in order.
    #[test]
    fn a_writer_behind_has_batches_made_text_here_and_the_file_keeps_its_rows_in_order() {
        let dir = tempfile::tempdir().unwrap();
        let width = WHEEL_START + 2 * PER_WHEEL;
        let columns: Vec<String> = (0..width).map(|j| format!("c{j}")).collect();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let rows: Vec<Vec<f64>> = (0..12 * BATCH_ROWS + 17)
            .map(|_| {
                (0..width)
                    .map(|_| rng.random_range(-1.0..1.0) * 10f64.powi(rng.random_range(-6..7)))
                    .collect()
            })
            .collect();
        let path = dir.path().join("timeseries.csv");
        let (open, gate) = channel();
        let csv = CsvRows::create(&path, &columns).unwrap();
        let gated = Box::new(Gated { csv, gate: Some(gate) });
        let mut timeseries = Timeseries::on_thread(gated, width, true, Taken::default()).unwrap();
        let held = 4 * BATCH_ROWS;
        for row in &rows[..held] {
            timeseries.write_row(row).unwrap();
        }
        assert_eq!(timeseries.batches_made_here, 2, "the third and fourth batches were made here");
        open.send(()).unwrap();
        for row in &rows[held..] {
            timeseries.write_row(row).unwrap();
        }
        let taken = timeseries.rows_done().unwrap();
        assert!(!path.exists(), "the file is in place only once committed");
        timeseries.commit().unwrap();
        assert!(taken.0 == rows, "the riders took {} rows, not every row in order", taken.0.len());

        let mut expected = columns.join(",") + "\n";
        let mut lines = RowText::new(width);
        for row in &rows {
            expected.push_str(std::str::from_utf8(lines.of(row)).unwrap());
        }
        let written = std::fs::read_to_string(&path).unwrap();
        assert!(written == expected, "the file differs from its rows' lines in order");
    }
}
