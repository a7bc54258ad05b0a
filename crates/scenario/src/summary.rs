//! What a run reports in summary.json: running statistics of every column, the wheels' lift-off,
//! and the ISO 2631 / absorbed-power evaluation of the driver's seat, kept whole for it.
//!
//! Memory: statistics are running sums; only the six seat channels are kept whole, as `f32` at the
//! output rate, because ISO 2631 evaluation needs the full signals (60 s at 1 kHz: 1.4 MB).

use numerics::lanes::{LaneBackend, LaneWork};
use serde_json::{json, Map, Value};

use crate::columns::{DISTANCE, HULL_ALPHA_COLUMNS, PER_WHEEL, SEAT_CHANNELS, SEAT_START, WHEEL_START};
use crate::schema::Scenario;
use crate::{Error, Result};

/// Running statistics of one channel.
#[derive(Debug, Clone, Copy)]
pub struct RunningStats {
    count: u64,
    sum: f64,
    sum_squares: f64,
    min: f64,
    max: f64,
}

impl Default for RunningStats {
    fn default() -> Self {
        Self { count: 0, sum: 0.0, sum_squares: 0.0, min: f64::INFINITY, max: f64::NEG_INFINITY }
    }
}

impl RunningStats {
    #[inline]
    pub fn push(&mut self, x: f64) {
        self.count += 1;
        take(x, &mut self.sum, &mut self.sum_squares, &mut self.min, &mut self.max);
    }

    pub fn mean(&self) -> f64 {
        self.sum / self.count.max(1) as f64
    }

    /// Root mean square (about zero, not about the mean).
    pub fn rms(&self) -> f64 {
        (self.sum_squares / self.count.max(1) as f64).sqrt()
    }

    /// Largest absolute value.
    pub fn peak(&self) -> f64 {
        self.min.abs().max(self.max.abs())
    }

    /// Standard deviation about the mean.
    pub fn std(&self) -> f64 {
        let m = self.mean();
        (self.sum_squares / self.count.max(1) as f64 - m * m).max(0.0).sqrt()
    }

    pub fn to_json(&self) -> Value {
        json!({
            "peak": self.peak(),
            "rms": self.rms(),
            "mean": self.mean(),
            "std": self.std(),
            "min": self.min,
            "max": self.max,
        })
    }
}

/// One value `x` into a channel's sums, least and largest value: the law [`RunningStats::push`]
/// and [`ColumnStats::push_row`] share.
#[inline(always)]
fn take(x: f64, sum: &mut f64, sum_squares: &mut f64, min: &mut f64, max: &mut f64) {
    *sum += x;
    *sum_squares += x * x;
    *min = min.min(x);
    *max = max.max(x);
}

/// [`RunningStats`] of every column of a row, each kept in an array of its own: a row's values
/// then go into their sums four columns at a time ([`numerics::lanes`], AVX where the processor
/// has it), each column's sums in the order [`RunningStats::push`] takes and by its law
/// ([`take`]: the lanes' least and largest keep the value they hold on a tie or a NaN, as
/// `f64::min` and `max` do there), so the same bits.
#[derive(Debug, Clone)]
struct ColumnStats {
    count: u64,
    sum: Vec<f64>,
    sum_squares: Vec<f64>,
    min: Vec<f64>,
    max: Vec<f64>,
    lanes: LaneBackend,
}

impl ColumnStats {
    fn new(columns: usize) -> Self {
        let empty = RunningStats::default();
        Self {
            count: 0,
            sum: vec![empty.sum; columns],
            sum_squares: vec![empty.sum_squares; columns],
            min: vec![empty.min; columns],
            max: vec![empty.max; columns],
            lanes: LaneBackend::fastest(),
        }
    }

    /// Each column's value of `row` (a row of the run: one value a column) into its statistics.
    #[inline]
    fn push_row(&mut self, row: &[f64]) {
        self.count += 1;
        self.lanes.run(RowIntoStats { stats: self, row });
    }
}

/// [`ColumnStats::push_row`] as [`LaneWork`].
struct RowIntoStats<'a> {
    stats: &'a mut ColumnStats,
    row: &'a [f64],
}

impl LaneWork for RowIntoStats<'_> {
    type Output = ();
    #[inline(always)]
    fn run<L: numerics::lanes::Lanes>(self, token: L::Token) {
        self.stats.push_row_on::<L>(token, self.row);
    }
}

impl ColumnStats {
    /// [`Self::push_row`] on the lanes `L`, the columns past the last four one by one.
    #[inline(always)]
    fn push_row_on<L: numerics::lanes::Lanes>(&mut self, token: L::Token, row: &[f64]) {
        let n = row.len().min(self.sum.len());
        let whole = n - n % numerics::lanes::LANES;
        for at in (0..whole).step_by(numerics::lanes::LANES) {
            let x = L::load(token, row, at);
            (L::load(token, &self.sum, at) + x).store(&mut self.sum, at);
            (L::load(token, &self.sum_squares, at) + x * x).store(&mut self.sum_squares, at);
            L::load(token, &self.min, at).min(x).store(&mut self.min, at);
            L::load(token, &self.max, at).max(x).store(&mut self.max, at);
        }
        for (j, &x) in row.iter().enumerate().take(n).skip(whole) {
            take(x, &mut self.sum[j], &mut self.sum_squares[j], &mut self.min[j], &mut self.max[j]);
        }
    }

    fn column(&self, j: usize) -> RunningStats {
        RunningStats {
            count: self.count,
            sum: self.sum[j],
            sum_squares: self.sum_squares[j],
            min: self.min[j],
            max: self.max[j],
        }
    }
}

/// The driver's-seat channels of a run at the output rate, kept whole for the comfort evaluation.
#[derive(Debug, Clone, Default)]
pub struct SeatRecord {
    /// Hz, sample rate of the channels.
    pub rate: f64,
    /// m/s², specific force at the seat in the hull frame, x, y, z (z reads +9.81 at rest).
    pub accel: [Vec<f32>; 3],
    /// rad/s, hull angular velocity in the hull frame, x, y, z.
    pub angular_velocity: [Vec<f32>; 3],
    /// m, path distance `s` of each row (where the shocks of obstacles are).
    pub distance: Vec<f64>,
}

impl SeatRecord {
    pub fn with_capacity(rate: f64, rows: usize) -> Self {
        let v = || Vec::with_capacity(rows);
        Self {
            rate,
            accel: [v(), v(), v()],
            angular_velocity: [v(), v(), v()],
            distance: Vec::with_capacity(rows),
        }
    }

    /// Appends the seat channels of a full row (see [`SEAT_START`]).
    pub fn push_row(&mut self, row: &[f64]) {
        let seat = &row[SEAT_START..SEAT_START + 6];
        for (channel, value) in self.accel.iter_mut().chain(self.angular_velocity.iter_mut()).zip(seat) {
            channel.push(*value as f32);
        }
        self.distance.push(row[DISTANCE]);
    }

    /// A channel as `f64`: 0..3 accelerations x, y, z; 3..6 angular velocities x, y, z.
    pub fn channel_f64(&self, index: usize) -> Vec<f64> {
        let source = if index < 3 { &self.accel[index] } else { &self.angular_velocity[index - 3] };
        source.iter().map(|&x| f64::from(x)).collect()
    }

    pub fn len(&self) -> usize {
        self.accel[0].len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The `comfort` section of summary.json, computed from the whole seat record: the same shape as
/// `trackride comfort --json`, with the scenario's daily exposure and its shocks (the events and
/// the obstacles crossed, [`shock_windows`]) one by one. `None` leaves the section out.
pub fn comfort_section(seat: &SeatRecord, scenario: &Scenario) -> Result<Option<Value>> {
    if seat.len() < 2 {
        return Ok(None);
    }
    let accel = [seat.channel_f64(0), seat.channel_f64(1), seat.channel_f64(2)];
    let angular = [seat.channel_f64(3), seat.channel_f64(4), seat.channel_f64(5)];
    let evaluation = human_load::Evaluation {
        exposure_s: scenario.comfort.daily_exposure_h() * 3600.0,
        ..Default::default()
    };
    let windows = shock_windows(scenario, &seat.distance, seat.rate);
    seat_comfort(seat.rate, &accel, Some(&angular), &evaluation, &windows)
}

/// s, how long after a shot or a blast its shock is looked for: the hull's pitch and heave
/// response to the impulse has rung down by then.
const EVENT_WINDOW_S: f64 = 2.0;
/// m, how far before an obstacle and past its end the hull's reference point may be while the
/// obstacle is under the tracks or the hull still rebounds from it: the running gear of the
/// presets lies within 5 m of the reference point, plus 5 m of travel to settle.
const OBSTACLE_REACH_M: f64 = 10.0;

/// Where the scenario's shocks lie in the record: each `[[events]]` for [`EVENT_WINDOW_S`] from its
/// time, and each obstacle (except a grade) while the hull's reference point, at path distance
/// `distance[row]`, is within [`OBSTACLE_REACH_M`] of it.
pub fn shock_windows(scenario: &Scenario, distance: &[f64], rate: f64) -> Vec<human_load::ShockWindow> {
    let mut windows: Vec<human_load::ShockWindow> = scenario
        .events
        .iter()
        .map(|e| human_load::ShockWindow {
            label: format!("{} at {} s", e.kind, e.at),
            start_s: e.at,
            end_s: e.at + EVENT_WINDOW_S,
        })
        .collect();
    let v = |x: Option<f64>| x.unwrap_or(0.0);
    for o in &scenario.terrain.obstacles {
        let extent = match o.kind.as_str() {
            "half_round" => 2.0 * v(o.radius),
            "trapezoid" => 2.0 * v(o.ramp_length) + v(o.top_length),
            "ditch" => v(o.width),
            "sine" => f64::from(o.count.unwrap_or(1)) * v(o.wavelength),
            "step" => 0.0,
            _ => continue,
        };
        let (from, to) = (o.at - OBSTACLE_REACH_M, o.at + extent + OBSTACLE_REACH_M);
        let first = distance.iter().position(|&s| s >= from);
        let last = distance.iter().rposition(|&s| s <= to);
        if let (Some(first), Some(last)) = (first, last) {
            if last > first {
                windows.push(human_load::ShockWindow {
                    label: format!("{} at {} m", o.kind, o.at),
                    start_s: first as f64 / rate,
                    end_s: last as f64 / rate,
                });
            }
        }
    }
    windows
}

/// ISO 2631-1 / absorbed-power evaluation of the driver's-seat channels (hull frame: specific force
/// in m/s², angular velocity in rad/s) by [`human_load::evaluate_seat_record`], as the `comfort`
/// JSON object of `trackride comfort --json`.
///
/// `None` when the record cannot be evaluated at all: sampled below the weightings' minimum rate
/// (raise `output_rate`) or too short.
pub fn seat_comfort(
    rate_hz: f64,
    accel: &[Vec<f64>; 3],
    angular: Option<&[Vec<f64>; 3]>,
    evaluation: &human_load::Evaluation,
    shock_windows: &[human_load::ShockWindow],
) -> Result<Option<Value>> {
    let accel = [accel[0].as_slice(), accel[1].as_slice(), accel[2].as_slice()];
    let angular = angular.map(|w| [w[0].as_slice(), w[1].as_slice(), w[2].as_slice()]);
    match human_load::evaluate_seat_record(rate_hz, accel, angular, evaluation, shock_windows) {
        Ok(report) => {
            Ok(Some(serde_json::to_value(report).map_err(|e| Error::failed(format!("comfort report: {e}")))?))
        }
        Err(human_load::HumanLoadError::SampleRate { .. } | human_load::HumanLoadError::TooShort { .. }) => {
            Ok(None)
        }
        Err(e) => Err(Error::failed(format!("comfort evaluation of the seat signals: {e}"))),
    }
}

/// Everything summary.json is computed from, accumulated row by row: a [`crate::SampleSink`] that
/// a [`crate::Session`] always feeds when a summary is asked for.
pub struct SummaryRecorder {
    columns: Vec<String>,
    stats: ColumnStats,
    pub seat: SeatRecord,
    /// Per wheel: rows with the wheel off the ground.
    lift_off_rows: Vec<u64>,
    rows: u64,
}

impl SummaryRecorder {
    pub fn new(columns: Vec<String>, rate: f64, total_rows: u64) -> Self {
        let wheels = (columns.len() - WHEEL_START) / PER_WHEEL;
        Self {
            stats: ColumnStats::new(columns.len()),
            columns,
            seat: SeatRecord::with_capacity(rate, total_rows as usize),
            lift_off_rows: vec![0; wheels],
            rows: 0,
        }
    }

    pub fn push_row(&mut self, row: &[f64]) {
        self.stats.push_row(row);
        self.seat.push_row(row);
        for (w, count) in self.lift_off_rows.iter_mut().enumerate() {
            if row[WHEEL_START + w * PER_WHEEL + 2] == 0.0 {
                *count += 1;
            }
        }
        self.rows += 1;
    }

    fn stats_of(&self, name: &str) -> Option<RunningStats> {
        self.columns.iter().position(|c| c == name).map(|j| self.stats.column(j))
    }

    /// `seat`, `hull` and `wheels` sections of summary.json.
    pub fn summary_sections(&self) -> Map<String, Value> {
        let mut out = Map::new();
        let section = |names: &[&str]| -> Value {
            let mut m = Map::new();
            for name in names {
                if let Some(s) = self.stats_of(name) {
                    m.insert(name.to_string(), s.to_json());
                }
            }
            Value::Object(m)
        };
        out.insert("seat".into(), section(&SEAT_CHANNELS));
        let hull: Vec<&str> =
            ["hull_z", "roll", "pitch", "yaw", "hull_y"].into_iter().chain(HULL_ALPHA_COLUMNS).collect();
        out.insert("hull".into(), section(&hull));
        let mut wheels = Map::new();
        for (w, lift) in self.lift_off_rows.iter().enumerate() {
            let j = WHEEL_START + w * PER_WHEEL;
            let label = self.columns[j].trim_end_matches("_travel").trim_start_matches('w').to_string();
            let travel = self.stats.column(j);
            let force = self.stats.column(j + 1);
            wheels.insert(
                label,
                json!({
                    "travel_min": travel.min,
                    "travel_max": travel.max,
                    "force_max": force.max,
                    "lift_off_fraction": *lift as f64 / self.rows.max(1) as f64,
                }),
            );
        }
        out.insert("wheels".into(), Value::Object(wheels));
        out
    }
}

/// summary.json of a finished run: the scenario as read, the run's lengths, the vehicle's
/// parameters, the statistics sections and the comfort evaluation.
pub fn summary_json(
    loaded: &crate::Loaded,
    ride: &dyn crate::model::Ride,
    timing: crate::Timing,
    last_row: &[f64],
    recorder: &SummaryRecorder,
) -> Result<Value> {
    let mut summary = Map::new();
    summary.insert("scenario_file".into(), json!(loaded.name));
    let scenario =
        serde_json::to_value(&loaded.scenario).map_err(|e| Error::failed(format!("summary: {e}")))?;
    summary.insert("scenario".into(), scenario);
    summary.insert(
        "run".into(),
        json!({
            "dt": loaded.scenario.dt,
            "steps": timing.steps,
            "output_rate": timing.output_rate,
            "rows": timing.rows,
            "duration": loaded.scenario.duration,
            "distance": last_row[DISTANCE],
            "final_speed": last_row[2],
        }),
    );
    summary.insert("vehicle".into(), ride.vehicle_json());
    summary.extend(recorder.summary_sections());
    if let Some(comfort) = comfort_section(&recorder.seat, &loaded.scenario)? {
        summary.insert("comfort".into(), comfort);
    }
    Ok(Value::Object(summary))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn running_stats_match_direct_sums() {
        let xs = [1.0, -3.0, 2.0, 0.5];
        let mut s = RunningStats::default();
        xs.iter().for_each(|x| s.push(*x));
        assert_eq!(s.peak(), 3.0);
        let rms = (xs.iter().map(|x| x * x).sum::<f64>() / 4.0).sqrt();
        assert!((s.rms() - rms).abs() < 1e-15);
        assert!((s.mean() - 0.125).abs() < 1e-15);
    }

    /// The columns' arrays give each column the bits of its own [`RunningStats`], on every lane
    /// backend, whole groups of four columns and the rest, with signed zeros (ties), infinities,
    /// subnormals and NaN among the values.
    #[test]
    fn column_stats_are_each_columns_running_stats() {
        let specials = [0.0, -0.0, f64::INFINITY, f64::NEG_INFINITY, 5e-324, -5e-324, f64::NAN, 1e308];
        for width in [1, 4, 7, 54] {
            let rows: Vec<Vec<f64>> = (0..37)
                .map(|i| {
                    (0..width)
                        .map(|j| match (i * 7 + j) % 11 {
                            k if k < specials.len() && i % 3 == 0 => specials[k],
                            _ => ((i * 7 + j) as f64 * 0.731).sin() * 10f64.powi(j as i32 % 7 - 3),
                        })
                        .collect()
                })
                .collect();
            let mut each = vec![RunningStats::default(); width];
            for row in &rows {
                row.iter().zip(&mut each).for_each(|(x, s)| s.push(*x));
            }
            let check = |columns: &ColumnStats, backend: &str| {
                for (j, s) in each.iter().enumerate() {
                    let c = columns.column(j);
                    // a NaN's sign and payload aside (numerics::lanes); summary.json has null for any
                    let bits = |s: &RunningStats| {
                        [s.sum, s.sum_squares, s.min, s.max].map(|v| {
                            if v.is_nan() {
                                u64::MAX
                            } else {
                                v.to_bits()
                            }
                        })
                    };
                    assert_eq!((bits(&c), c.count), (bits(s), s.count), "{backend}: column {j} of {width}");
                }
            };
            for lanes in LaneBackend::all() {
                let mut columns = ColumnStats { lanes, ..ColumnStats::new(width) };
                rows.iter().for_each(|row| columns.push_row(row));
                check(&columns, &format!("{lanes:?}"));
            }
        }
    }
}
