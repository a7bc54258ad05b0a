//! `trackride ride-limit (--vehicle PRESET | --vehicle-file FILE) (--rms M,.. | --half-round M,..)
//! [--criterion ..]`: the ride-limited speed, NRMM style. For each terrain roughness (ISO 8608 random
//! road with a target r.m.s. elevation by `--rms-definition`, NRMM's by default) or half-round
//! obstacle height, the highest constant speed at which the driver's seat keeps the criterion:
//! vertical absorbed power ≤ W (default 6 W, for roughness) or peak vertical acceleration after a
//! 30 Hz low pass ≤ N g (default 2.5 g, for obstacles).
//!
//! Every evaluation is a full run of the ride model, built from a scenario exactly as `trackride run`
//! builds it (`scenario::Session`). Absorbed power is not monotonic in speed (a suspension mode is
//! crossed on the way up), so the search is [`numerics::threshold::lowest_failure`]: the criterion
//! on a `--grid` of speeds from `--min-speed` to `--max-speed`, then bisection of the first failing
//! grid interval down to `--tolerance`. On random roads the criterion at a speed is the mean over
//! `--seeds` terrain realisations (seeds 1..=N), and each seed's own limit is searched as well (the
//! spread); an obstacle run is deterministic and uses one. Runs are evaluated in parallel; each is
//! a pure function of (course, speed, seed), so the result does not depend on the thread count.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use anyhow::{anyhow, Result};
use numerics::threshold::{lowest_failure, Range, Threshold};
use rayon::prelude::*;
use serde_json::json;

use crate::args;
use crate::error::usage;
use crate::plot::{render_svg, Chart, Series};
use scenario::schema::{MotionSpec, ObstacleSpec, TerrainSpec, VehicleSpec};
use scenario::{Loaded, SampleSink, Scenario, Session};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle preset (`m113`, `mbt`).
    #[arg(long, conflicts_with = "vehicle_file", required_unless_present = "vehicle_file")]
    pub vehicle: Option<String>,
    /// Vehicle file (TOML), instead of a preset.
    #[arg(long = "vehicle-file")]
    pub vehicle_file: Option<PathBuf>,
    /// ISO 8608 roughness as target r.m.s. elevations, m, comma-separated (0.0254 = 1 in).
    #[arg(long, allow_hyphen_values = true)]
    pub rms: Option<String>,
    /// What --rms measures: `nrmm` (resampled at 1 ft, wavelengths over 10 ft removed) or
    /// `detrended` (about the least-squares line over the whole course).
    #[arg(long = "rms-definition", default_value = "nrmm")]
    pub rms_definition: String,
    /// Half-round obstacle heights (radii), m, comma-separated; the obstacle spans both tracks.
    #[arg(long = "half-round", allow_hyphen_values = true)]
    pub half_round: Option<String>,
    /// `absorbed-power=W` (watts, default 6 for --rms) or `peak=Ng` (g, default 2.5 for --half-round).
    #[arg(long)]
    pub criterion: Option<String>,
    /// Terrain seeds per speed on random roads.
    #[arg(long, default_value = "3", allow_hyphen_values = true)]
    pub seeds: String,
    /// m, evaluated length of each random-road run (after a 20 m lead-in that is not evaluated).
    #[arg(long, default_value = "300", allow_hyphen_values = true)]
    pub distance: String,
    /// km/h, lowest speed searched.
    #[arg(long = "min-speed", default_value = "2", allow_hyphen_values = true)]
    pub min_speed: String,
    /// km/h, highest speed searched.
    #[arg(long = "max-speed", default_value = "80", allow_hyphen_values = true)]
    pub max_speed: String,
    /// km/h, spacing of the speed grid every speed of which is evaluated.
    #[arg(long, default_value = "2", allow_hyphen_values = true)]
    pub grid: String,
    /// km/h, width of the final bracket.
    #[arg(long, default_value = "0.5", allow_hyphen_values = true)]
    pub tolerance: String,
    /// s, integration step of the runs.
    #[arg(long, default_value = "0.001", allow_hyphen_values = true)]
    pub dt: String,
    /// CSV of the limit curve: `rms_cm,speed_kmh` or `height_cm,speed_kmh`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// CSV of the criterion against speed, every run: `rms_cm,speed_kmh,value,seed` (or
    /// `height_cm,...`).
    #[arg(long)]
    pub curve: Option<PathBuf>,
    /// SVG of speed versus roughness (or obstacle height) and of the criterion versus speed.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print `{"points": [{"rms_cm": .., "speed_kmh": .., ..}, ..]}` instead of the table.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// What the driver's seat must keep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Criterion {
    /// W, vertical absorbed power limit.
    AbsorbedPower(f64),
    /// g, peak vertical acceleration limit after the 30 Hz low pass.
    Peak(f64),
}

impl Criterion {
    fn limit(self) -> f64 {
        match self {
            Criterion::AbsorbedPower(w) => w,
            Criterion::Peak(g) => g,
        }
    }

    fn describe(self) -> String {
        match self {
            Criterion::AbsorbedPower(w) => format!("absorbed power <= {w} W"),
            Criterion::Peak(g) => format!("peak vertical acceleration (30 Hz low pass) <= {g} g"),
        }
    }

    /// The criterion's value (W or g) of a vertical seat acceleration record.
    fn value(self, az: &[f64], rate_hz: f64) -> f64 {
        match self {
            Criterion::AbsorbedPower(_) => human_load::absorbed_power::absorbed_power(az, rate_hz),
            Criterion::Peak(_) => human_load::shock::nrmm_peak_vertical_g(az, rate_hz),
        }
    }
}

/// Parses `--criterion`: `absorbed-power=6`, `absorbed-power=6W`, `peak=2.5g`, `peak=2.5`.
pub fn parse_criterion(text: &str) -> Result<Criterion> {
    const FLAG: &str = "--criterion";
    let (name, value) = text.split_once('=').ok_or_else(|| {
        usage(format!("{FLAG}: '{text}' is not NAME=VALUE (absorbed-power=6 or peak=2.5g)"))
    })?;
    match name.trim() {
        "absorbed-power" => {
            let v = value.trim();
            let v = v.strip_suffix('W').or_else(|| v.strip_suffix('w')).unwrap_or(v);
            Ok(Criterion::AbsorbedPower(args::positive(FLAG, v)?))
        }
        "peak" => {
            let v = value.trim();
            let v = v.strip_suffix('g').unwrap_or(v);
            Ok(Criterion::Peak(args::positive(FLAG, v)?))
        }
        other => Err(usage(format!("{FLAG}: unknown criterion '{other}'; use absorbed-power=W or peak=Ng"))),
    }
}

/// The terrain of one curve point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Course {
    /// m, r.m.s. elevation (by the search's definition) of an ISO 8608 road (waviness 2).
    Rough { rms: f64 },
    /// m, radius of a half-round obstacle across both tracks on flat ground.
    HalfRound { height: f64 },
}

impl Course {
    /// cm, the roughness or height as the outputs give it, rounded to 1e-9 cm so that 0.0254 m
    /// reads 2.54 rather than its binary neighbour.
    fn cm(self) -> f64 {
        let m = match self {
            Course::Rough { rms } => rms,
            Course::HalfRound { height } => height,
        };
        (m * 1e11).round() / 1e9
    }
}

/// m, flat or random ground driven before the evaluated part, so the start does not count.
const LEAD_IN: f64 = 20.0;
/// m, where the half-round's centre lies.
const OBSTACLE_AT: f64 = 15.0;
/// m, run distance beyond the obstacle: the whole vehicle crosses it and the hull settles.
const OBSTACLE_RUN_OUT: f64 = 20.0;
/// m, largest --rms or --half-round taken: the values are metres, and 0.5 m of r.m.s. roughness
/// or a 0.5 m half-round is beyond any ride course (a value in cm by mistake lands above it).
const LARGEST_SIZE: f64 = 0.5;

/// The search settings shared by every point.
#[derive(Debug, Clone)]
pub struct Search {
    pub vehicle: VehicleSpec,
    pub criterion: Criterion,
    pub rms_definition: terrain::RmsDefinition,
    pub seeds: u64,
    /// m, evaluated distance of a random-road run.
    pub distance: f64,
    /// km/h: the grid and the final bracket.
    pub range: Range,
    /// s.
    pub dt: f64,
}

/// The scenario of one run, as `trackride run` would read it from a file.
fn scenario(search: &Search, course: Course, speed_kmh: f64, seed: u64) -> Scenario {
    let (terrain, total) = match course {
        Course::Rough { rms } => (
            TerrainSpec {
                kind: "iso8608".into(),
                rms: Some(rms),
                rms_definition: Some(search.rms_definition.name().into()),
                ..TerrainSpec::default()
            },
            LEAD_IN + search.distance,
        ),
        Course::HalfRound { height } => (
            TerrainSpec {
                obstacles: vec![ObstacleSpec {
                    kind: "half_round".into(),
                    at: OBSTACLE_AT,
                    track: None,
                    radius: Some(height),
                    width: None,
                    depth: None,
                    wall_slope: None,
                    height: None,
                    top_length: None,
                    ramp_length: None,
                    amplitude: None,
                    wavelength: None,
                    count: None,
                    percent: None,
                }],
                ..TerrainSpec::default()
            },
            OBSTACLE_AT + OBSTACLE_RUN_OUT,
        ),
    };
    let steps = (total / (speed_kmh / 3.6) / search.dt).ceil().max(1.0);
    Scenario {
        duration: steps * search.dt,
        dt: search.dt,
        output_rate: None,
        seed,
        vehicle: search.vehicle.clone(),
        terrain,
        motion: MotionSpec { speed_kmh: Some(speed_kmh), ..MotionSpec::default() },
        events: Vec::new(),
        comfort: Default::default(),
    }
}

/// The criterion's value (W or g) of one full run.
pub fn run_value(search: &Search, course: Course, speed_kmh: f64, seed: u64) -> Result<f64> {
    let sc = scenario(search, course, speed_kmh, seed);
    sc.validate().map_err(|e| usage(format!("ride-limit: {e}")))?;
    let loaded = Loaded { scenario: sc, name: "ride-limit".into(), base_dir: PathBuf::from(".") };
    let mut session = Session::new(loaded)?;
    let az_column = session
        .columns()
        .iter()
        .position(|c| c == "driver_az")
        .expect("every run has the seat's vertical specific force");
    let skip_distance = match course {
        Course::Rough { .. } => LEAD_IN,
        Course::HalfRound { .. } => 0.0,
    };
    let steps = session.timing().steps;
    let skip_rows = (skip_distance / (speed_kmh / 3.6) / search.dt).round() as u64;
    let mut seat = SeatVertical {
        column: az_column,
        skip_rows,
        rows: 0,
        reference: 0.0,
        az: Vec::with_capacity((steps - skip_rows.min(steps)) as usize + 1),
    };
    if let Err(e) = session.run(&mut [&mut seat], &mut |_| {}) {
        if session.ride().overturned() {
            // thrown over by the ground at this speed: above the ride limit whatever the criterion
            return Ok(f64::INFINITY);
        }
        return Err(anyhow!("{} at {speed_kmh} km/h (seed {seed}): {e}", describe_course(course)));
    }
    // The seat reads +g at rest: the filters start from zero, so remove the value the evaluated part
    // starts from (gravity in static equilibrium) rather than let it ring as a step.
    let reference = seat.reference;
    for a in &mut seat.az {
        *a -= reference;
    }
    Ok(search.criterion.value(&seat.az, 1.0 / search.dt))
}

/// The seat's vertical specific force of a run with a row every step: the rows after the lead-in,
/// and the value at its end.
struct SeatVertical {
    column: usize,
    skip_rows: u64,
    rows: u64,
    reference: f64,
    az: Vec<f64>,
}

impl SampleSink for SeatVertical {
    fn push_row(&mut self, row: &[f64]) -> std::result::Result<(), String> {
        let a = row[self.column];
        if self.rows == self.skip_rows {
            self.reference = a;
        }
        if self.rows > self.skip_rows {
            self.az.push(a);
        }
        self.rows += 1;
        Ok(())
    }
}

fn describe_course(course: Course) -> String {
    match course {
        Course::Rough { rms } => format!("rms {rms} m"),
        Course::HalfRound { height } => format!("half-round {height} m"),
    }
}

/// The runs of one course, each evaluated once: (speed bits, seed) → value.
struct Runs<'a> {
    search: &'a Search,
    course: Course,
    values: Mutex<BTreeMap<(u64, u64), f64>>,
    count: &'a AtomicU64,
}

impl Runs<'_> {
    fn seeds(&self) -> Vec<u64> {
        match self.course {
            Course::Rough { .. } => (1..=self.search.seeds).collect(),
            Course::HalfRound { .. } => vec![1],
        }
    }

    /// The values at every (speed, seed) pair, evaluating in parallel those not yet known.
    fn values(&self, speeds: &[f64], seeds: &[u64]) -> Result<Vec<Vec<f64>>> {
        let missing: Vec<(f64, u64)> = {
            let known = self.values.lock().expect("no run panics while holding the lock");
            speeds
                .iter()
                .flat_map(|&v| seeds.iter().map(move |&seed| (v, seed)))
                .filter(|(v, seed)| !known.contains_key(&(v.to_bits(), *seed)))
                .collect()
        };
        let fresh: Vec<((u64, u64), f64)> = missing
            .par_iter()
            .map(|&(v, seed)| Ok(((v.to_bits(), seed), run_value(self.search, self.course, v, seed)?)))
            .collect::<Result<_>>()?;
        self.count.fetch_add(fresh.len() as u64, Ordering::Relaxed);
        let mut known = self.values.lock().expect("no run panics while holding the lock");
        known.extend(fresh);
        Ok(speeds.iter().map(|v| seeds.iter().map(|seed| known[&(v.to_bits(), *seed)]).collect()).collect())
    }
}

/// The result of one point of the curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Limit {
    /// The search on the mean over the seeds.
    pub mean: Threshold,
    /// Each seed's own search, in seed order.
    pub per_seed: Vec<Threshold>,
    /// Every run: (speed km/h, seed, value), sorted.
    pub runs: Vec<(f64, u64, f64)>,
}

/// The ride-limited speed of one course: the search on the seed mean, and on each seed.
pub fn ride_limited_speed(search: &Search, course: Course, count: &AtomicU64) -> Result<Limit> {
    let runs = Runs { search, course, values: Mutex::new(BTreeMap::new()), count };
    let seeds = runs.seeds();
    let allowed = search.criterion.limit();
    let mean = lowest_failure(&search.range, allowed, |speeds| {
        Ok::<_, anyhow::Error>(
            runs.values(speeds, &seeds)?.iter().map(|v| numerics::stats::mean(v)).collect(),
        )
    })?;
    let per_seed = if seeds.len() > 1 {
        seeds
            .par_iter()
            .map(|&seed| {
                lowest_failure(&search.range, allowed, |speeds| {
                    Ok::<_, anyhow::Error>(runs.values(speeds, &[seed])?.into_iter().map(|v| v[0]).collect())
                })
            })
            .collect::<Result<Vec<_>>>()?
    } else {
        vec![mean.clone()]
    };
    let values = runs.values.into_inner().expect("no run panicked while holding the lock");
    let runs = values.into_iter().map(|((bits, seed), value)| (f64::from_bits(bits), seed, value)).collect();
    Ok(Limit { mean, per_seed, runs })
}

/// The vehicle's name for reports: the preset's, or the vehicle file's.
fn vehicle_label(spec: &VehicleSpec) -> String {
    match (&spec.preset, &spec.file) {
        (Some(preset), _) => preset.clone(),
        (None, Some(file)) => file.display().to_string(),
        (None, None) => String::new(),
    }
}

/// The vehicle of the runs: a preset, or a vehicle file.
fn vehicle_spec(args: &Args) -> Result<VehicleSpec> {
    let spec = |preset, file| VehicleSpec {
        preset,
        file,
        mass: None,
        seat: None,
        damper_scale: None,
        shoe_excitation: None,
        ground_run_contact: None,
    };
    if let Some(path) = &args.vehicle_file {
        // absolute, so that the runs' scenarios find it wherever they are based
        let absolute = std::path::absolute(path)
            .map_err(|e| usage(format!("--vehicle-file: '{}': {e}", path.display())))?;
        if !absolute.is_file() {
            return Err(usage(format!("--vehicle-file: '{}': no such file", path.display())));
        }
        return Ok(spec(None, Some(absolute)));
    }
    let preset = args.vehicle.clone().expect("clap requires --vehicle or --vehicle-file");
    args::vehicle_preset("--vehicle", &preset)?;
    Ok(spec(Some(preset), None))
}

pub fn run(args: Args) -> Result<()> {
    let vehicle = vehicle_spec(&args)?;
    let (values_m, obstacles) = match (&args.rms, &args.half_round) {
        (Some(r), None) => (args::list("--rms", r)?, false),
        (None, Some(h)) => (args::list("--half-round", h)?, true),
        (Some(_), Some(_)) => return Err(usage("--rms and --half-round: give one of them, not both")),
        (None, None) => {
            return Err(usage("--rms or --half-round: give the roughness values (m) to evaluate"))
        }
    };
    let flag = if obstacles { "--half-round" } else { "--rms" };
    if let Some(v) = values_m.iter().find(|v| **v <= 0.0) {
        return Err(usage(format!("{flag}: values must be positive metres, got {v}")));
    }
    if let Some(v) = values_m.iter().find(|v| **v > LARGEST_SIZE) {
        return Err(usage(format!(
            "{flag}: {v} m is beyond any ride course (values are metres: 1 in = 0.0254)"
        )));
    }
    let rms_definition = super::terrain::rms_definition("--rms-definition", &args.rms_definition)?;
    let criterion = match &args.criterion {
        Some(text) => parse_criterion(text)?,
        None if obstacles => Criterion::Peak(human_load::shock::NRMM_PEAK_LIMIT_G),
        None => Criterion::AbsorbedPower(human_load::absorbed_power::NRMM_LIMIT_W),
    };
    let seeds = args::positive("--seeds", &args.seeds)?;
    if seeds.fract() != 0.0 || seeds > 1000.0 {
        return Err(usage(format!("--seeds: expected a whole number from 1 to 1000, got {}", args.seeds)));
    }
    let min_speed = args::positive("--min-speed", &args.min_speed)?;
    let max_speed = args::positive("--max-speed", &args.max_speed)?;
    if max_speed <= min_speed {
        return Err(usage(format!("--max-speed: {max_speed} km/h must exceed --min-speed {min_speed} km/h")));
    }
    let grid = args::positive("--grid", &args.grid)?;
    if (max_speed - min_speed) / grid > 10_000.0 {
        return Err(usage(format!("--grid: {grid} km/h makes more than 10000 speeds; use a coarser grid")));
    }
    let dt = args::positive("--dt", &args.dt)?;
    if dt > 0.01 {
        return Err(usage(format!("--dt: {dt} s is too coarse for the ride model; use 0.01 s or less")));
    }
    let search = Search {
        vehicle,
        criterion,
        rms_definition,
        seeds: seeds as u64,
        distance: args::positive("--distance", &args.distance)?,
        range: Range {
            min: min_speed,
            max: max_speed,
            step: grid,
            tolerance: args::positive("--tolerance", &args.tolerance)?,
        },
        dt,
    };
    for (path, flag) in [(&args.out, "--out"), (&args.curve, "--curve"), (&args.plot, "--plot")] {
        if let Some(path) = path {
            crate::output::check_output_path(path, flag)?;
        }
    }
    let courses: Vec<Course> = values_m
        .iter()
        .map(|&m| if obstacles { Course::HalfRound { height: m } } else { Course::Rough { rms: m } })
        .collect();
    let bar = crate::progress::bar(courses.len() as u64, args.quiet, "ride-limit");
    let count = AtomicU64::new(0);
    let limits: Result<Vec<Limit>> = courses
        .par_iter()
        .map(|&course| {
            let limit = ride_limited_speed(&search, course, &count);
            bar.inc(1);
            limit
        })
        .collect();
    bar.finish_and_clear();
    let limits = limits?;

    let key = if obstacles { "height_cm" } else { "rms_cm" };
    let mut files = Vec::new();
    if let Some(path) = &args.out {
        let mut csv = format!("{key},speed_kmh\n");
        for (c, l) in courses.iter().zip(&limits) {
            csv.push_str(&format!("{},{}\n", c.cm(), l.mean.limit));
        }
        files.push((path, csv));
    }
    if let Some(path) = &args.curve {
        let mut csv = format!("{key},speed_kmh,value,seed\n");
        for (c, l) in courses.iter().zip(&limits) {
            for (v, seed, value) in &l.runs {
                csv.push_str(&format!("{},{v},{value},{seed}\n", c.cm()));
            }
        }
        files.push((path, csv));
    }
    if let Some(path) = &args.plot {
        files.push((path, plot(&search, obstacles, &courses, &limits)?));
    }
    // every output is rendered before the first is written
    for (path, text) in files {
        crate::output::write_atomic(path, text.as_bytes())?;
    }
    let vehicle_name = vehicle_label(&search.vehicle);
    let runs = count.load(Ordering::Relaxed);
    if args.json {
        let points: Vec<_> = courses
            .iter()
            .zip(&limits)
            .map(|(c, l)| {
                let seed_limits: Vec<f64> = l.per_seed.iter().map(|t| t.limit).collect();
                let spread = seed_limits
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
                json!({
                    key: c.cm(),
                    "speed_kmh": l.mean.limit,
                    "below_range": l.mean.below_range,
                    "above_range": l.mean.above_range,
                    "value_at_limit": l.mean.value_at_limit,
                    "seed_limits_kmh": seed_limits,
                    "seed_spread_kmh": [spread.0, spread.1],
                })
            })
            .collect();
        let doc = json!({
            "vehicle": vehicle_name,
            "criterion": search.criterion.describe(),
            "limit": search.criterion.limit(),
            "rms_definition": if obstacles { None } else { Some(search.rms_definition.name()) },
            "seeds": if obstacles { 1 } else { search.seeds },
            "grid_kmh": search.range.step,
            "tolerance_kmh": search.range.tolerance,
            "runs": runs,
            "points": points,
        });
        crate::output::print_json(&doc)?;
    } else {
        let measure =
            if obstacles { String::new() } else { format!(", {} r.m.s.", search.rms_definition.name()) };
        println!(
            "{vehicle_name}: ride-limited speed, {}{measure} ({runs} runs, grid {} km/h)",
            search.criterion.describe(),
            search.range.step
        );
        println!("{key:>10}  {:>10}  {:>12}  seeds' limits (km/h)", "speed_kmh", "value");
        for (c, l) in courses.iter().zip(&limits) {
            let note = if l.mean.above_range {
                "  (keeps the criterion at every speed up to --max-speed)"
            } else if l.mean.below_range {
                "  (breaks the criterion even at --min-speed)"
            } else {
                ""
            };
            let seeds: Vec<String> = l.per_seed.iter().map(|t| format!("{:.2}", t.limit)).collect();
            println!(
                "{:>10}  {:>10.2}  {:>12.4}  {}{note}",
                c.cm(),
                l.mean.limit,
                l.mean.value_at_limit,
                seeds.join(" ")
            );
        }
    }
    Ok(())
}

fn plot(search: &Search, obstacles: bool, courses: &[Course], limits: &[Limit]) -> Result<String> {
    let mut points: Vec<(f64, f64)> =
        courses.iter().zip(limits).map(|(c, l)| (c.cm(), l.mean.limit)).collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let size = if obstacles { "half-round height" } else { "r.m.s. roughness" };
    let limit_chart = Chart {
        title: format!(
            "{}: ride-limited speed, {}",
            vehicle_label(&search.vehicle),
            search.criterion.describe()
        ),
        x_label: if obstacles {
            "half-round obstacle height (cm)".to_string()
        } else {
            format!("r.m.s. roughness, {} (cm)", search.rms_definition.name())
        },
        y_label: "speed (km/h)".into(),
        series: vec![Series::line("ride-limited speed", points, 0)],
        y_range: Some((0.0, search.range.max * 1.05)),
        ..Chart::default()
    };
    let mut series: Vec<Series> = courses
        .iter()
        .zip(limits)
        .enumerate()
        .map(|(i, (c, l))| {
            let curve = l.mean.evaluated.clone();
            Series::line(format!("{size} {} cm", c.cm()), curve, i)
        })
        .collect();
    let allowed = search.criterion.limit();
    series.push(Series::dashed(
        format!("limit {allowed}"),
        vec![(search.range.min, allowed), (search.range.max, allowed)],
        courses.len(),
    ));
    let unit = match search.criterion {
        Criterion::AbsorbedPower(_) => "absorbed power (W)",
        Criterion::Peak(_) => "peak vertical acceleration (g)",
    };
    let value_chart = Chart {
        title: "Criterion against speed (mean over the seeds)".into(),
        x_label: "speed (km/h)".into(),
        y_label: unit.into(),
        series,
        ..Chart::default()
    };
    render_svg(&[limit_chart, value_chart], 800, 420)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn criteria_parse_with_and_without_units() {
        assert_eq!(parse_criterion("absorbed-power=6").unwrap(), Criterion::AbsorbedPower(6.0));
        assert_eq!(parse_criterion("absorbed-power=10W").unwrap(), Criterion::AbsorbedPower(10.0));
        assert_eq!(parse_criterion("peak=2.5g").unwrap(), Criterion::Peak(2.5));
        for bad in ["peak", "peak=-1g", "jerk=3", "absorbed-power=x"] {
            let err = parse_criterion(bad).unwrap_err().to_string();
            assert!(err.starts_with("--criterion"), "{bad}: {err}");
        }
    }
}
