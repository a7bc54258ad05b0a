//! Scenario files: the TOML schema, its validation with errors that name the key, and the
//! built-in default scenario.
//!
//! Parsing happens in two passes. Serde (with `deny_unknown_fields` on every table) checks the
//! structure: unknown keys, missing keys and wrong types, reported with the file line and the table
//! they occur in. [`Scenario::validate`] then checks values (ranges, classes, which keys belong to
//! which `type`), reported with the key path. Every key, its unit and its default are in
//! docs/scenarios.md.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// The built-in default scenario: the `mbt` over an ISO 8608 class D road at 30 km/h for 60 s with
/// one shot fired and a ditch. examples/default.toml is this very file.
pub const DEFAULT_SCENARIO: &str = include_str!("../../../examples/default.toml");

/// Label used in messages for the built-in scenario.
pub const DEFAULT_NAME: &str = "built-in default scenario";

/// s, integration step when `dt` is not given.
pub const DEFAULT_DT: f64 = 0.001;

/// A ride scenario as written in its TOML file (defaults not yet applied).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// s, simulated time.
    pub duration: f64,
    /// s, integration step.
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Hz, rate of the rows in timeseries.csv; default 1/dt (every step).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output_rate: Option<f64>,
    /// Seed of every random generator of the run (terrain synthesis).
    #[serde(default)]
    pub seed: u64,
    pub vehicle: VehicleSpec,
    #[serde(default)]
    pub terrain: TerrainSpec,
    #[serde(default)]
    pub motion: MotionSpec,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<EventSpec>,
    #[serde(default)]
    pub comfort: ComfortSpec,
}

/// `[comfort]`: what the daily figures of the comfort evaluation assume.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ComfortSpec {
    /// h, how long a day the driver is taken to ride this record over and over: A(8), the daily
    /// VDV and S_ed (default 8).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub daily_exposure_h: Option<f64>,
}

/// h, `daily_exposure_h` when not given.
pub const DEFAULT_DAILY_EXPOSURE_H: f64 = 8.0;

impl ComfortSpec {
    /// h.
    pub fn daily_exposure_h(&self) -> f64 {
        self.daily_exposure_h.unwrap_or(DEFAULT_DAILY_EXPOSURE_H)
    }
}

fn default_dt() -> f64 {
    DEFAULT_DT
}

/// `[vehicle]`: a preset or a vehicle file (exactly one), with optional overrides of some of its
/// parameters.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Preset name (`trackride modes --vehicle` lists the same names).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// Vehicle file (TOML, every parameter; `trackride vehicle show PRESET` prints one), relative
    /// to the scenario file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<PathBuf>,
    /// kg, hull (sprung) mass, replacing the preset's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// m, driver's seat point in the hull frame (x forward, y left, z up, from the preset's
    /// reference point), replacing the preset's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seat: Option<[f64; 3]>,
    /// Factor on every damper coefficient of the preset (0 = dampers off).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damper_scale: Option<f64>,
    /// The track shoes' pitch excitation (road wheels over the shoe joints, the sprocket's and
    /// idler's polygon effect); default on, `false` leaves a smooth belt.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shoe_excitation: Option<bool>,
    /// The ground run's spans bent over the ground that stands above them between road wheels;
    /// default on, `false` leaves them straight strings.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground_run_contact: Option<bool>,
}

impl VehicleSpec {
    /// The preset's name or the vehicle file as written, for messages.
    pub fn label(&self) -> String {
        match (&self.preset, &self.file) {
            (_, Some(file)) => file.display().to_string(),
            (Some(preset), None) => preset.clone(),
            (None, None) => "vehicle".to_string(),
        }
    }
}

/// `[terrain]`: the base profile and the obstacles added onto it.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TerrainSpec {
    /// `flat` | `iso8608` | `file` | `crg`.
    #[serde(rename = "type", default = "default_terrain_type")]
    pub kind: String,
    /// iso8608: ISO 8608 roughness class `A` .. `H`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub class: Option<String>,
    /// iso8608: m³, displacement PSD at n0 = 0.1 cycles/m, instead of `class`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gd0: Option<f64>,
    /// iso8608: PSD slope w (default 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waviness: Option<f64>,
    /// iso8608: m, target RMS elevation by `rms_definition`, instead of `class`/`gd0`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rms: Option<f64>,
    /// iso8608 with rms: `nrmm` (default: resampled at 1 ft, wavelengths over 10 ft removed) or
    /// `detrended` (about the least-squares line over the whole course).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rms_definition: Option<String>,
    /// flat/iso8608: m, length of the course; default: the distance the run covers plus 50 m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<f64>,
    /// flat/iso8608: m, sample spacing (default 0.05).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
    /// file: CSV with header `s,z` or `s,z_left,z_right`; crg: an ASAM OpenCRG road; relative to
    /// the scenario file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<PathBuf>,
    /// crg: m, lateral offset of the vehicle path from the CRG reference line, positive to the left
    /// (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track_offset: Option<f64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<ObstacleSpec>,
}

fn default_terrain_type() -> String {
    "flat".to_string()
}

impl Default for TerrainSpec {
    /// Flat ground.
    fn default() -> Self {
        Self {
            kind: default_terrain_type(),
            class: None,
            gd0: None,
            waviness: None,
            rms: None,
            rms_definition: None,
            length: None,
            spacing: None,
            path: None,
            track_offset: None,
            obstacles: Vec::new(),
        }
    }
}

/// `[[terrain.obstacles]]`: one discrete feature. Which keys apply depends on `type`; see
/// [`OBSTACLE_KEYS`].
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    #[serde(rename = "type")]
    pub kind: String,
    /// m, path distance where the feature starts.
    pub at: f64,
    /// `both` (default) | `left` | `right`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_slope: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub top_length: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp_length: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wavelength: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub percent: Option<f64>,
}

/// Obstacle types with their required and optional keys (besides `type`, `at`, `track`).
pub const OBSTACLE_KEYS: &[(&str, &[&str], &[&str])] = &[
    ("half_round", &["radius"], &[]),
    ("trapezoid", &["height", "top_length", "ramp_length"], &[]),
    ("ditch", &["width", "depth"], &["wall_slope"]),
    ("step", &["height"], &[]),
    ("sine", &["amplitude", "wavelength", "count"], &[]),
    ("grade", &["percent"], &[]),
];

/// `[motion]`: how fast and where the vehicle drives.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MotionSpec {
    /// km/h, constant commanded speed (default 30 unless `speed_points` is given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_kmh: Option<f64>,
    /// Commanded speed over time as `[t (s), speed (km/h)]` pairs, t increasing; linear between
    /// points, held after the last.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_points: Option<Vec<[f64; 2]>>,
    /// m/s², highest forward acceleration the drive delivers (default 1.5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_acceleration: Option<f64>,
    /// m/s², highest braking deceleration, positive (default 5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_deceleration: Option<f64>,
    /// Path curvature as `[s (m), kappa (1/m)]` pairs, s increasing; kappa > 0 turns left; linear
    /// between points, held after the last. Default: straight.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curvature: Option<Vec<[f64; 2]>>,
}

/// km/h, speed when `[motion]` gives none.
pub const DEFAULT_SPEED_KMH: f64 = 30.0;
/// m/s², default `max_acceleration`.
pub const DEFAULT_MAX_ACCELERATION: f64 = 1.5;
/// m/s², default `max_deceleration`.
pub const DEFAULT_MAX_DECELERATION: f64 = 5.0;
/// m, default terrain sample spacing.
pub const DEFAULT_SPACING: f64 = 0.05;
/// Rise over run of a ditch's walls when `wall_slope` is not given (about 63°).
pub const DEFAULT_DITCH_WALL_SLOPE: f64 = 2.0;
/// m, course length beyond the distance the run covers.
pub const COURSE_MARGIN: f64 = 50.0;
/// s, the longest run: a day. Longer exposures are the daily figures' (`[comfort]
/// daily_exposure_h`), not a longer record; a bigger `duration` is a mistake (a stray exponent).
pub const MAX_DURATION: f64 = 86_400.0;
/// Rows of timeseries.csv a run may write: a day at about 115 Hz, an hour at 2.5 kHz, some 4 GB
/// of CSV; the comfort record holds them all in memory.
pub const MAX_ROWS: f64 = 1e7;
/// km/h, the highest commanded speed: well above any tracked vehicle's top speed (about 70-80).
pub const MAX_SPEED_KMH: f64 = 150.0;

/// `[[events]]`: a shot or a blast at a time.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EventSpec {
    /// `fire` | `blast`.
    #[serde(rename = "type")]
    pub kind: String,
    /// s, time of the event.
    pub at: f64,
    /// fire: degrees, turret azimuth from the hull's x axis, positive to the left (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turret_azimuth_deg: Option<f64>,
    /// fire: degrees, gun elevation above the turret ring plane (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gun_elevation_deg: Option<f64>,
    /// blast: N·s, impulse magnitude.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impulse: Option<f64>,
    /// blast: m, point of application in the hull frame (default the centre of mass).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point: Option<[f64; 3]>,
    /// blast: direction of the impulse in the hull frame, normalised (default up, [0, 0, 1]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<[f64; 3]>,
}

/// A parsed scenario and where it came from.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub scenario: Scenario,
    /// Name used in messages: the file as given, or [`DEFAULT_NAME`].
    pub name: String,
    /// Folder that relative paths in the file are resolved against.
    pub base_dir: PathBuf,
}

impl Loaded {
    /// Reads and checks a scenario file (exit-2 errors naming the key on failure).
    pub fn from_file(path: &Path) -> Result<Self> {
        let name = path.display().to_string();
        let text =
            std::fs::read_to_string(path).map_err(|e| Error::invalid(format!("{name}: cannot read: {e}")))?;
        let base_dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        Self::from_text(&name, &text, base_dir)
    }

    /// The built-in default scenario.
    pub fn builtin() -> Result<Self> {
        Self::from_text(DEFAULT_NAME, DEFAULT_SCENARIO, PathBuf::from("."))
    }

    pub fn from_text(name: &str, text: &str, base_dir: PathBuf) -> Result<Self> {
        let scenario: Scenario =
            toml::from_str(text).map_err(|e| Error::invalid(describe_toml_error(name, text, &e)))?;
        scenario.check().map_err(|e| {
            let line = vehicle::vehicle_file::key_line(text, e.key_path());
            at_line(name, line, &e.message)
        })?;
        Ok(Self { scenario, name: name.to_string(), base_dir })
    }
}

/// Bad input in file `name`: `name:LINE: message`, or `name: message` when no line is known.
pub(crate) fn at_line(name: &str, line: Option<usize>, message: &str) -> Error {
    match line {
        Some(line) => Error::invalid(format!("{name}:{line}: {message}")),
        None => Error::invalid(format!("{name}: {message}")),
    }
}

/// Run lengths derived from a validated scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Integration steps in the run.
    pub steps: u64,
    /// Steps between output rows.
    pub decimation: u64,
    /// Hz.
    pub output_rate: f64,
    /// Rows in timeseries.csv: one at t = 0, then one every `decimation` steps.
    pub rows: u64,
}

/// How close a ratio must be to an integer to count as one.
const INTEGER_TOLERANCE: f64 = 1e-9;

fn as_integer(x: f64) -> Option<u64> {
    let r = x.round();
    ((x - r).abs() <= INTEGER_TOLERANCE * r.max(1.0) && r >= 0.0).then_some(r as u64)
}

/// A value the scenario cannot run with: the message (the value's name first) and the key path of
/// the value at fault (`motion.speed_kmh`, `terrain.obstacles[0].radius`), by which the file's
/// line is found.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    pub key: String,
    pub message: String,
}

impl Invalid {
    /// A finding at the line of `key`, whose message names another key (the one to change).
    fn at(key: &str, message: String) -> Self {
        Self { key: key.to_string(), message }
    }

    /// The key path of the value at fault.
    pub fn key_path(&self) -> &str {
        &self.key
    }
}

/// A value's place in a scenario: its key path, by which the file's line is found
/// (`motion.speed_kmh`, `terrain.obstacles[0].radius`), and the name a check's message gives it
/// (`[motion] speed_kmh`, `[[terrain.obstacles]] #1 (ditch) radius`).
#[derive(Debug, Clone)]
struct Key {
    path: String,
    name: String,
}

impl Key {
    /// A top-level key: `duration`.
    fn top(key: &str) -> Self {
        Self { path: key.to_string(), name: key.to_string() }
    }

    /// A key of a table: `[table] key`.
    fn of(table: &str, key: &str) -> Self {
        Self { path: format!("{table}.{key}"), name: format!("[{table}] {key}") }
    }

    /// A table itself: `[table]`.
    fn table(table: &str) -> Self {
        Self { path: table.to_string(), name: format!("[{table}]") }
    }

    /// The `index`th table (from 0) of an array of tables, with its type where it has a known one:
    /// `[[array]] #N (type)`.
    fn entry(array: &str, index: usize, kind: Option<&str>) -> Self {
        let name = match kind {
            Some(kind) => format!("[[{array}]] #{} ({kind})", index + 1),
            None => format!("[[{array}]] #{}", index + 1),
        };
        Self { path: format!("{array}[{index}]"), name }
    }

    /// A key of an array's table: `[[array]] #N (type) key`.
    fn key(&self, key: &str) -> Self {
        Self { path: format!("{}.{key}", self.path), name: format!("{} {key}", self.name) }
    }

    /// The check's finding about this value, `name: what`, at this key's line.
    fn says(&self, what: impl std::fmt::Display) -> Invalid {
        Invalid { key: self.path.clone(), message: format!("{}: {what}", self.name) }
    }
}

/// `x` as Rust writes it (`2`, `0.001`), but `1e-300` rather than three hundred digits.
fn short(x: f64) -> String {
    let debug = format!("{x:?}");
    if debug.contains('e') {
        debug
    } else {
        format!("{x}")
    }
}

impl Scenario {
    /// Checks every value; the error names the key path (no file name).
    pub fn validate(&self) -> std::result::Result<(), String> {
        self.check().map_err(|e| e.message)
    }

    /// [`Self::validate`], with the top-level key the error is about where it names one.
    pub fn check(&self) -> std::result::Result<(), Invalid> {
        self.validate_timing()?;
        self.validate_vehicle()?;
        self.validate_terrain()?;
        self.validate_crg()?;
        self.validate_motion()?;
        self.validate_course()?;
        for (i, event) in self.events.iter().enumerate() {
            validate_event(i, event, self.duration)?;
        }
        if let Some(h) = self.comfort.daily_exposure_h {
            let key = Key::of("comfort", "daily_exposure_h");
            positive(&key, h)?;
            if h > 24.0 {
                return Err(key.says(format!("{h} h is more than a day")));
            }
        }
        Ok(())
    }

    /// `duration`, `dt` and `output_rate`. The run needs at least one step and at least two rows
    /// (the one at t = 0 and one more: timeseries.csv, comfort and the plots need two), so
    /// `duration` >= `dt`, `duration` >= 1/`output_rate` and `output_rate` <= 1/`dt`; the bounds
    /// are checked before the whole-number ones, which cannot tell a tiny ratio from zero steps or
    /// a huge one from an integer.
    fn validate_timing(&self) -> std::result::Result<(), Invalid> {
        let (duration, dt, output_rate) = (Key::top("duration"), Key::top("dt"), Key::top("output_rate"));
        positive(&duration, self.duration)?;
        positive(&dt, self.dt)?;
        if self.dt > vehicle::MAX_STEP {
            return Err(dt.says(format!(
                "{} s is too coarse: above {} s the wheel-hop modes (≈ 20–30 Hz) are not resolved; use 0.001 s",
                self.dt,
                vehicle::MAX_STEP
            )));
        }
        if self.dt < vehicle::MIN_STEP {
            return Err(dt.says(format!(
                "{} s is below {} s, the shortest step the ride model takes; use 0.001 s",
                short(self.dt),
                short(vehicle::MIN_STEP)
            )));
        }
        if self.duration > MAX_DURATION {
            return Err(duration.says(format!(
                "{} s is more than a day ({MAX_DURATION} s); for a longer exposure set [comfort] daily_exposure_h",
                short(self.duration)
            )));
        }
        if self.duration / self.dt < 1.0 - INTEGER_TOLERANCE {
            return Err(duration.says(format!(
                "{} s is shorter than one step of dt = {} s",
                short(self.duration),
                short(self.dt)
            )));
        }
        if as_integer(self.duration / self.dt).is_none() {
            return Err(duration
                .says(format!("{} s is not a whole number of steps of dt = {} s", self.duration, self.dt)));
        }
        if let Some(rate) = self.output_rate {
            positive(&output_rate, rate)?;
            if self.duration * rate < 1.0 - INTEGER_TOLERANCE {
                return Err(output_rate.says(format!(
                    "{} Hz gives fewer than two rows in duration = {} s; it must be at least 1/duration = {} Hz",
                    short(rate),
                    short(self.duration),
                    short(1.0 / self.duration)
                )));
            }
            let ratio = 1.0 / (self.dt * rate);
            if ratio < 1.0 - INTEGER_TOLERANCE || as_integer(ratio).is_none() {
                return Err(output_rate.says(format!(
                    "{rate} Hz must divide the step rate 1/dt = {} Hz evenly",
                    1.0 / self.dt
                )));
            }
        }
        let rate = self.output_rate.unwrap_or(1.0 / self.dt);
        let rows = self.duration * rate + 1.0;
        if rows > MAX_ROWS {
            return Err(output_rate.says(format!(
                "{} Hz over duration = {} s is {rows:.3e} rows, more than {MAX_ROWS:.0e}; give a lower output_rate",
                short(rate),
                short(self.duration)
            )));
        }
        Ok(())
    }

    /// Step counts; call on a validated scenario.
    pub fn timing(&self) -> Timing {
        let steps = as_integer(self.duration / self.dt).unwrap_or(0);
        let output_rate = self.output_rate.unwrap_or(1.0 / self.dt);
        let decimation = as_integer(1.0 / (self.dt * output_rate)).unwrap_or(1).max(1);
        Timing { steps, decimation, output_rate, rows: steps / decimation + 1 }
    }

    fn validate_vehicle(&self) -> std::result::Result<(), Invalid> {
        let v = &self.vehicle;
        match (&v.preset, &v.file) {
            (Some(_), Some(_)) => return Err(Key::table("vehicle").says("give preset or file, not both")),
            (None, None) => {
                return Err(Key::table("vehicle").says(format!(
                    "needs preset ({}) or file (a vehicle file)",
                    vehicle::presets::NAMES.join(", ")
                )))
            }
            _ => {}
        }
        if let Some(m) = v.mass {
            positive(&Key::of("vehicle", "mass"), m)?;
        }
        if let Some(seat) = v.seat {
            finite_all(&Key::of("vehicle", "seat"), &seat)?;
        }
        if let Some(k) = v.damper_scale {
            non_negative(&Key::of("vehicle", "damper_scale"), k)?;
        }
        Ok(())
    }

    fn validate_terrain(&self) -> std::result::Result<(), Invalid> {
        let t = &self.terrain;
        let keys_of = |kind: &str| -> &'static [&'static str] {
            match kind {
                "flat" => &["length", "spacing"],
                "iso8608" => &["class", "gd0", "waviness", "rms", "rms_definition", "length", "spacing"],
                "crg" => &["path", "track_offset"],
                _ => &["path"],
            }
        };
        let given: [(&str, bool); 9] = [
            ("class", t.class.is_some()),
            ("gd0", t.gd0.is_some()),
            ("waviness", t.waviness.is_some()),
            ("rms", t.rms.is_some()),
            ("rms_definition", t.rms_definition.is_some()),
            ("length", t.length.is_some()),
            ("spacing", t.spacing.is_some()),
            ("path", t.path.is_some()),
            ("track_offset", t.track_offset.is_some()),
        ];
        match t.kind.as_str() {
            "flat" | "iso8608" | "file" | "crg" => {}
            other => {
                return Err(Key::of("terrain", "type")
                    .says(format!("expected one of flat, iso8608, file, crg, got '{other}'")))
            }
        }
        let allowed = keys_of(&t.kind);
        if let Some((key, _)) = given.iter().find(|(k, present)| *present && !allowed.contains(k)) {
            return Err(Key::of("terrain", key).says(format!("does not apply to type = '{}'", t.kind)));
        }
        if let Some(length) = t.length {
            positive(&Key::of("terrain", "length"), length)?;
        }
        if let Some(spacing) = t.spacing {
            positive(&Key::of("terrain", "spacing"), spacing)?;
        }
        if t.kind == "iso8608" {
            let ways = [t.class.is_some(), t.gd0.is_some(), t.rms.is_some()].iter().filter(|b| **b).count();
            if ways > 1 {
                return Err(Key::table("terrain").says("give only one of class, gd0, rms"));
            }
            if ways == 0 {
                return Err(
                    Key::table("terrain").says("type = 'iso8608' needs one of class (A..H), gd0 or rms")
                );
            }
            if let Some(class) = &t.class {
                iso_class(class).map_err(|message| Invalid::at("terrain.class", message))?;
            }
            if let Some(gd0) = t.gd0 {
                positive(&Key::of("terrain", "gd0"), gd0)?;
            }
            if let Some(w) = t.waviness {
                positive(&Key::of("terrain", "waviness"), w)?;
            }
            if let Some(rms) = t.rms {
                positive(&Key::of("terrain", "rms"), rms)?;
            }
            if t.rms_definition.is_some() && t.rms.is_none() {
                return Err(Key::of("terrain", "rms_definition").says("applies only with rms"));
            }
            rms_definition(t.rms_definition.as_deref())
                .map_err(|message| Invalid::at("terrain.rms_definition", message))?;
        }
        if (t.kind == "file" || t.kind == "crg") && t.path.is_none() {
            return Err(Key::table("terrain").says(format!("type = '{}' needs path", t.kind)));
        }
        for (i, o) in t.obstacles.iter().enumerate() {
            validate_obstacle(i, o)?;
        }
        Ok(())
    }

    /// The keys an OpenCRG road adds or takes over, each error at its own line.
    fn validate_crg(&self) -> std::result::Result<(), Invalid> {
        let t = &self.terrain;
        if let Some(offset) = t.track_offset {
            finite(&Key::of("terrain", "track_offset"), offset)?;
        }
        if t.kind == "crg" && self.motion.curvature.is_some() {
            return Err(Key::of("motion", "curvature")
                .says("the CRG road's reference line gives the path's curvature"));
        }
        Ok(())
    }

    fn validate_motion(&self) -> std::result::Result<(), Invalid> {
        let m = &self.motion;
        if m.speed_kmh.is_some() && m.speed_points.is_some() {
            return Err(Key::table("motion").says("give speed_kmh or speed_points, not both"));
        }
        if let Some(v) = m.speed_kmh {
            let key = Key::of("motion", "speed_kmh");
            non_negative(&key, v)?;
            if v > MAX_SPEED_KMH {
                return Err(key.says(format!("{} km/h is above {MAX_SPEED_KMH} km/h", short(v))));
            }
        }
        if let Some(points) = &m.speed_points {
            let key = Key::of("motion", "speed_points");
            increasing_points(&key, points, "t")?;
            for (i, p) in points.iter().enumerate() {
                if p[1] < 0.0 {
                    return Err(key.says(format!("point {} has a negative speed {} km/h", i + 1, p[1])));
                }
                if p[0] < 0.0 {
                    return Err(key.says(format!("point {} has a negative time {} s", i + 1, p[0])));
                }
                if p[1] > MAX_SPEED_KMH {
                    return Err(key.says(format!(
                        "point {} has a speed of {} km/h, above {MAX_SPEED_KMH} km/h",
                        i + 1,
                        short(p[1])
                    )));
                }
            }
        }
        if let Some(a) = m.max_acceleration {
            positive(&Key::of("motion", "max_acceleration"), a)?;
        }
        if let Some(a) = m.max_deceleration {
            positive(&Key::of("motion", "max_deceleration"), a)?;
        }
        if let Some(points) = &m.curvature {
            increasing_points(&Key::of("motion", "curvature"), points, "s")?;
        }
        Ok(())
    }

    /// The course the run builds fits [`terrain::MAX_LENGTH`] and [`terrain::MAX_SAMPLES`]: the
    /// error names the key that makes it too long (`[terrain] length`, an obstacle's `at`, or
    /// `duration` when the length is the distance covered) or too fine (`[terrain] spacing`), so
    /// `--check` refuses it instead of building a course of terabytes. Call after the terrain and
    /// motion checks. A `file` or `crg` course is bounded by the file it is read from.
    fn validate_course(&self) -> std::result::Result<(), Invalid> {
        let t = &self.terrain;
        let longest = terrain::MAX_LENGTH;
        let far = t.obstacles.iter().enumerate().max_by(|a, b| a.1.at.total_cmp(&b.1.at));
        let obstacle_end = far.map_or(0.0, |(_, o)| o.at);
        if let Some((i, o)) = far.filter(|_| obstacle_end + COURSE_MARGIN > longest) {
            return Err(Key::entry("terrain.obstacles", i, Some(&o.kind)).key("at").says(format!(
                "{} m is beyond the longest course, {} m",
                short(o.at),
                short(longest - COURSE_MARGIN)
            )));
        }
        if t.kind == "file" || t.kind == "crg" {
            return Ok(());
        }
        let covered = self.distance_bound() + COURSE_MARGIN;
        let (length, key, what) = match t.length {
            Some(length) => (length, "terrain.length", format!("[terrain] length: {} m", short(length))),
            None => (
                covered.max(obstacle_end + COURSE_MARGIN),
                "duration",
                format!(
                    "duration: {} s at up to {} km/h needs a course of {} m",
                    short(self.duration),
                    // km/h as written, not the m/s round trip's 120.00000000000001
                    short((self.motion.top_speed() * 3.6 * 1e9).round() / 1e9),
                    short(covered)
                ),
            ),
        };
        if length > longest {
            return Err(Invalid::at(key, format!("{what}, longer than the longest course, {longest} m")));
        }
        let spacing = t.spacing.unwrap_or(DEFAULT_SPACING);
        let samples = length / spacing + 1.0;
        if samples > terrain::MAX_SAMPLES as f64 {
            let key = if t.spacing.is_some() { "terrain.spacing" } else { key };
            return Err(Invalid::at(
                key,
                format!(
                    "[terrain] spacing: {} m over a course of {} m is {samples:.3e} samples per track, more \
                     than {:.0e}; use a coarser spacing or a shorter course",
                    short(spacing),
                    short(length),
                    terrain::MAX_SAMPLES as f64
                ),
            ));
        }
        Ok(())
    }

    /// m, an upper bound of the distance the run covers: the highest commanded speed for the
    /// whole duration.
    pub fn distance_bound(&self) -> f64 {
        self.duration * self.motion.top_speed()
    }
}

impl MotionSpec {
    /// m/s, the highest commanded speed.
    pub fn top_speed(&self) -> f64 {
        let kmh = match &self.speed_points {
            Some(points) => points.iter().map(|p| p[1]).fold(0.0, f64::max),
            None => self.speed_kmh.unwrap_or(DEFAULT_SPEED_KMH),
        };
        kmh / 3.6
    }
}

/// The ISO 8608 class a `[terrain] class` letter names (A..H, either case).
pub fn iso_class(class: &str) -> std::result::Result<terrain::IsoClass, String> {
    class.parse().map_err(|_| format!("[terrain] class: expected one of A..H, got '{class}'"))
}

/// The RMS definition `[terrain] rms_definition` names; NRMM's when it is not given.
pub fn rms_definition(name: Option<&str>) -> std::result::Result<terrain::RmsDefinition, String> {
    let name = name.unwrap_or("nrmm");
    terrain::RmsDefinition::from_name(name)
        .ok_or_else(|| format!("[terrain] rms_definition: expected one of nrmm, detrended, got '{name}'"))
}

fn validate_obstacle(i: usize, o: &ObstacleSpec) -> std::result::Result<(), Invalid> {
    let Some((_, required, optional)) = OBSTACLE_KEYS.iter().find(|(k, _, _)| *k == o.kind) else {
        let names: Vec<&str> = OBSTACLE_KEYS.iter().map(|(k, _, _)| *k).collect();
        return Err(Key::entry("terrain.obstacles", i, None).key("type").says(format!(
            "expected one of {}, got '{}'",
            names.join(", "),
            o.kind
        )));
    };
    let here = Key::entry("terrain.obstacles", i, Some(&o.kind));
    finite(&here.key("at"), o.at)?;
    if let Some(track) = &o.track {
        if !matches!(track.as_str(), "both" | "left" | "right") {
            return Err(here.key("track").says(format!("expected one of both, left, right, got '{track}'")));
        }
    }
    let values: [(&str, Option<f64>); 11] = [
        ("radius", o.radius),
        ("width", o.width),
        ("depth", o.depth),
        ("wall_slope", o.wall_slope),
        ("height", o.height),
        ("top_length", o.top_length),
        ("ramp_length", o.ramp_length),
        ("amplitude", o.amplitude),
        ("wavelength", o.wavelength),
        ("count", o.count.map(f64::from)),
        ("percent", o.percent),
    ];
    for (key, value) in values {
        let applies = required.contains(&key) || optional.contains(&key);
        match value {
            Some(_) if !applies => {
                return Err(here.key(key).says(format!("does not apply to type = '{}'", o.kind)))
            }
            None if required.contains(&key) => return Err(here.says(format!("missing key '{key}'"))),
            Some(v) => {
                // A step may go down and a grade may fall; every other size is positive.
                let signed = matches!((o.kind.as_str(), key), ("step", "height") | ("grade", "percent"));
                if signed {
                    finite(&here.key(key), v)?;
                    if v == 0.0 {
                        return Err(here.key(key).says("must not be zero"));
                    }
                } else {
                    positive(&here.key(key), v)?;
                }
            }
            None => {}
        }
    }
    Ok(())
}

fn validate_event(i: usize, e: &EventSpec, duration: f64) -> std::result::Result<(), Invalid> {
    let fire_keys = [
        ("turret_azimuth_deg", e.turret_azimuth_deg.is_some()),
        ("gun_elevation_deg", e.gun_elevation_deg.is_some()),
    ];
    let blast_keys = [
        ("impulse", e.impulse.is_some()),
        ("point", e.point.is_some()),
        ("direction", e.direction.is_some()),
    ];
    let foreign = match e.kind.as_str() {
        "fire" => blast_keys,
        "blast" => [fire_keys[0], fire_keys[1], ("", false)],
        other => {
            return Err(Key::entry("events", i, None)
                .key("type")
                .says(format!("expected one of fire, blast, got '{other}'")))
        }
    };
    let here = Key::entry("events", i, Some(&e.kind));
    if let Some((key, _)) = foreign.iter().find(|(_, present)| *present) {
        return Err(here.key(key).says(format!("does not apply to type = '{}'", e.kind)));
    }
    non_negative(&here.key("at"), e.at)?;
    if e.at > duration {
        return Err(here
            .key("at")
            .says(format!("{} s is after the end of the run (duration = {duration} s)", e.at)));
    }
    if let Some(az) = e.turret_azimuth_deg {
        finite(&here.key("turret_azimuth_deg"), az)?;
    }
    if let Some(el) = e.gun_elevation_deg {
        let key = here.key("gun_elevation_deg");
        finite(&key, el)?;
        if !(-30.0..=80.0).contains(&el) {
            return Err(key.says(format!("{el} is outside -30..80 degrees")));
        }
    }
    if e.kind == "blast" {
        let impulse = e.impulse.ok_or_else(|| here.says("missing key 'impulse'"))?;
        positive(&here.key("impulse"), impulse)?;
        if let Some(p) = e.point {
            finite_all(&here.key("point"), &p)?;
        }
        if let Some(d) = e.direction {
            let key = here.key("direction");
            finite_all(&key, &d)?;
            if d.iter().map(|x| x * x).sum::<f64>().sqrt() < 1e-9 {
                return Err(key.says("must not be the zero vector"));
            }
        }
    }
    Ok(())
}

fn finite(key: &Key, v: f64) -> std::result::Result<(), Invalid> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(key.says(format!("must be a finite number, got {v}")))
    }
}

fn finite_all(key: &Key, values: &[f64]) -> std::result::Result<(), Invalid> {
    values.iter().try_for_each(|v| finite(key, *v))
}

fn positive(key: &Key, v: f64) -> std::result::Result<(), Invalid> {
    finite(key, v)?;
    if v <= 0.0 {
        return Err(key.says(format!("must be positive, got {v}")));
    }
    Ok(())
}

fn non_negative(key: &Key, v: f64) -> std::result::Result<(), Invalid> {
    finite(key, v)?;
    if v < 0.0 {
        return Err(key.says(format!("must not be negative, got {v}")));
    }
    Ok(())
}

fn increasing_points(key: &Key, points: &[[f64; 2]], abscissa: &str) -> std::result::Result<(), Invalid> {
    if points.is_empty() {
        return Err(key.says("needs at least one point"));
    }
    for (i, p) in points.iter().enumerate() {
        finite_all(key, p)?;
        if i > 0 && p[0] <= points[i - 1][0] {
            return Err(key.says(format!(
                "point {} has {abscissa} = {} not after the previous {}",
                i + 1,
                p[0],
                points[i - 1][0]
            )));
        }
    }
    Ok(())
}

/// Turns a TOML/serde error into one line `FILE:LINE: [table] message` (shared with vehicle files).
pub use vehicle::vehicle_file::describe_toml_error;

#[cfg(test)]
mod tests {
    use super::*;

    fn load(text: &str) -> std::result::Result<Loaded, String> {
        Loaded::from_text("s.toml", text, PathBuf::from(".")).map_err(|e| e.to_string())
    }

    const MINIMAL: &str = "duration = 2\n[vehicle]\npreset = \"mbt\"\n";

    #[test]
    fn the_builtin_default_parses_and_has_the_issue_s_content() {
        let d = Loaded::builtin().unwrap().scenario;
        assert_eq!(d.duration, 60.0);
        assert_eq!(d.vehicle.preset.as_deref(), Some("mbt"));
        assert_eq!(d.terrain.kind, "iso8608");
        assert_eq!(d.terrain.class.as_deref(), Some("D"));
        assert_eq!(d.motion.speed_kmh, Some(30.0));
        assert_eq!(d.events.iter().filter(|e| e.kind == "fire").count(), 1);
        assert!(d.terrain.obstacles.iter().any(|o| o.kind == "ditch"));
    }

    #[test]
    fn unknown_key_names_key_table_and_line() {
        let err = load("duration = 2\n[vehicle]\npreset = \"mbt\"\n[motion]\nspeed_kph = 30\n").unwrap_err();
        assert!(err.starts_with("s.toml:5: [motion] unknown key 'speed_kph'"), "{err}");
        assert!(err.contains("speed_kmh"), "lists the valid keys: {err}");
        assert!(!err.contains('\n'));
    }

    #[test]
    fn unknown_key_in_the_second_event_names_it() {
        let text = format!("{MINIMAL}[[events]]\ntype = \"fire\"\nat = 1\n[[events]]\ntype = \"blast\"\nat = 1\nimpuls = 3\n");
        let err = load(&text).unwrap_err();
        assert!(err.contains("[[events]] #2 unknown key 'impuls'"), "{err}");
    }

    /// A key missing from the top level is on no line and in no table: not blamed on the table
    /// that opens the file, nor on the key on its first line.
    #[test]
    fn a_missing_top_level_key_is_not_blamed_on_the_first_table() {
        assert_eq!(load("[motion]\nspeed_kmh = 5\n").unwrap_err(), "s.toml: missing key 'duration'");
        assert_eq!(load("[vehicle]\npreset = \"mbt\"\n").unwrap_err(), "s.toml: missing key 'duration'");
        assert_eq!(load("# a run\nduration = 5.0\n[motion]\n").unwrap_err(), "s.toml: missing key 'vehicle'");
        // a key missing from a table still names the table and its header's line
        let err =
            load("duration = 5.0\n[vehicle]\npreset = \"mbt\"\n[[events]]\ntype = \"fire\"\n").unwrap_err();
        assert_eq!(err, "s.toml:4: [[events]] #1 missing key 'at'");
        let err = load("[[events]]\ntype = \"fire\"\n").unwrap_err();
        assert_eq!(err, "s.toml:1: [[events]] #1 missing key 'at'");
    }

    #[test]
    fn wrong_type_names_the_key() {
        let err = load("duration = \"long\"\n[vehicle]\npreset = \"mbt\"\n").unwrap_err();
        assert!(err.starts_with("s.toml:1: top level duration:"), "{err}");
    }

    #[test]
    fn bad_class_is_reported_as_the_issue_says() {
        let text = format!("{MINIMAL}[terrain]\ntype = \"iso8608\"\nclass = \"Z\"\n");
        assert_eq!(load(&text).unwrap_err(), "s.toml:6: [terrain] class: expected one of A..H, got 'Z'");
    }

    #[test]
    fn output_rate_must_divide_the_step_rate() {
        let err = load(&format!("output_rate = 300\n{MINIMAL}")).unwrap_err();
        assert!(err.starts_with("s.toml:1: output_rate:"), "{err}");
        let ok = load(&format!("output_rate = 250\n{MINIMAL}")).unwrap();
        let timing = ok.scenario.timing();
        assert_eq!((timing.steps, timing.decimation, timing.rows), (2000, 4, 501));
    }

    #[test]
    fn keys_that_belong_to_another_type_are_rejected() {
        let text = format!(
            "{MINIMAL}[[terrain.obstacles]]\ntype = \"ditch\"\nat = 5\nwidth = 1\ndepth = 0.5\nradius = 2\n"
        );
        let err = load(&text).unwrap_err();
        assert!(err.contains("[[terrain.obstacles]] #1 (ditch) radius: does not apply"), "{err}");
        let text = format!("{MINIMAL}[[terrain.obstacles]]\ntype = \"ditch\"\nat = 5\nwidth = 1\n");
        assert!(load(&text).unwrap_err().contains("missing key 'depth'"));
        let text = format!("{MINIMAL}[[terrain.obstacles]]\ntype = \"pothole\"\nat = 5\n");
        assert!(load(&text).unwrap_err().contains("type: expected one of half_round"));
    }

    #[test]
    fn events_after_the_end_and_unsorted_points_are_rejected() {
        let text = format!("{MINIMAL}[[events]]\ntype = \"fire\"\nat = 3\n");
        assert!(load(&text).unwrap_err().contains("[[events]] #1 (fire) at:"));
        let text = format!("{MINIMAL}[motion]\nspeed_points = [[0, 10], [0, 20]]\n");
        assert!(load(&text).unwrap_err().contains("[motion] speed_points: point 2"));
        let text = format!("{MINIMAL}[motion]\nspeed_kmh = 10\nspeed_points = [[0, 10]]\n");
        assert!(load(&text).unwrap_err().contains("not both"));
    }

    #[test]
    fn vehicle_needs_exactly_one_of_preset_and_file() {
        let both = load("duration = 2\n[vehicle]\npreset = \"mbt\"\nfile = \"t.toml\"\n").unwrap_err();
        assert_eq!(both, "s.toml:2: [vehicle]: give preset or file, not both");
        let neither = load("duration = 2\n[vehicle]\nmass = 3\n").unwrap_err();
        assert!(neither.starts_with("s.toml:2: [vehicle]: needs preset (m113, mbt) or file"), "{neither}");
        let file = load("duration = 2\n[vehicle]\nfile = \"t.toml\"\nmass = 3\n").unwrap();
        assert_eq!(file.scenario.vehicle.label(), "t.toml");
    }

    #[test]
    fn the_run_needs_one_step_and_two_rows() {
        let one_step = load("duration = 0.001\n[vehicle]\npreset = \"mbt\"\n").unwrap().scenario.timing();
        assert_eq!((one_step.steps, one_step.rows), (1, 2));
        let one_period = load(&format!("output_rate = 0.5\n{MINIMAL}")).unwrap().scenario.timing();
        assert_eq!((one_period.steps, one_period.decimation, one_period.rows), (2000, 2000, 2));
        let err = load("duration = 0.0005\n[vehicle]\npreset = \"mbt\"\n").unwrap_err();
        assert_eq!(err, "s.toml:1: duration: 0.0005 s is shorter than one step of dt = 0.001 s");
        let err = load(&format!("output_rate = 0.25\n{MINIMAL}")).unwrap_err();
        assert!(err.starts_with("s.toml:1: output_rate: 0.25 Hz gives fewer than two rows"), "{err}");
        // too fast a rate keeps its message
        let err = load(&format!("output_rate = 2000\n{MINIMAL}")).unwrap_err();
        assert!(err.starts_with("s.toml:1: output_rate: 2000 Hz must divide"), "{err}");
    }

    #[test]
    fn every_check_names_the_line_of_the_key_at_fault() {
        let cases = [
            (format!("{MINIMAL}mass = -3\n"), 4, "[vehicle] mass:"),
            (format!("output_rate = 300\n{MINIMAL}"), 1, "output_rate:"),
            (format!("dt = 0.5\n{MINIMAL}"), 1, "dt:"),
            (format!("{MINIMAL}[motion]\nspeed_kmh = -15\n"), 5, "[motion] speed_kmh:"),
            (format!("{MINIMAL}[terrain]\ntype = \"iso8608\"\nclass = \"D\"\ngd0 = 1e-6\n"), 4, "[terrain]:"),
            (
                format!("{MINIMAL}[[terrain.obstacles]]\ntype = \"step\"\nat = 5\nheight = 0.1\n[[terrain.obstacles]]\ntype = \"half_round\"\nat = 9\nradius = -0.15\n"),
                11,
                "[[terrain.obstacles]] #2 (half_round) radius:",
            ),
            (format!("{MINIMAL}[[events]]\ntype = \"fire\"\nat = 1\n[[events]]\ntype = \"fire\"\nat = 9\n"), 9, "[[events]] #2 (fire) at:"),
            (format!("{MINIMAL}[comfort]\ndaily_exposure_h = 30\n"), 5, "[comfort] daily_exposure_h:"),
        ];
        for (text, line, message) in cases {
            let err = load(&text).unwrap_err();
            assert!(err.starts_with(&format!("s.toml:{line}: {message}")), "{err}, for\n{text}");
        }
    }

    #[test]
    fn an_unknown_header_names_its_parent_table() {
        let err = load(&format!("{MINIMAL}[comfrot]\n")).unwrap_err();
        assert!(err.starts_with("s.toml:4: top level unknown key 'comfrot'"), "{err}");
        let text = format!("{MINIMAL}[[events]]\ntype = \"fire\"\nat = 1\n[[events.extra]]\n");
        assert!(load(&text).unwrap_err().starts_with("s.toml:7: [[events]] #1 unknown key 'extra'"));
        // A row of a multi-line array is no header.
        let text = format!("{MINIMAL}[motion]\nspeed_points = [\n  [0, 10],\n  [1, 20]\n]\nspeed_kph = 3\n");
        assert!(load(&text).unwrap_err().starts_with("s.toml:9: [motion] unknown key 'speed_kph'"));
    }

    #[test]
    fn steps_rows_speeds_and_courses_are_bounded_naming_the_key_and_line() {
        let err = load("duration = 2\ndt = 1e-300\n[vehicle]\npreset = \"mbt\"\n").unwrap_err();
        assert!(err.starts_with("s.toml:2: dt: 1e-300 s is below 1e-5 s"), "{err}");
        let err = load("duration = 1e9\n[vehicle]\npreset = \"mbt\"\n").unwrap_err();
        assert!(err.starts_with("s.toml:1: duration: 1000000000 s is more than a day"), "{err}");
        let err = load("duration = 86400\n[vehicle]\npreset = \"mbt\"\n").unwrap_err();
        assert!(
            err.starts_with("s.toml: output_rate: 1000 Hz over duration = 86400 s is 8.640e7 rows"),
            "{err}"
        );
        let err = load(&format!("{MINIMAL}[motion]\nspeed_kmh = 1e308\n")).unwrap_err();
        assert!(err.starts_with("s.toml:5: [motion] speed_kmh: 1e308 km/h is above 150 km/h"), "{err}");
        let err =
            load(&format!("{MINIMAL}[motion]\nspeed_points = [\n  [0, 10],\n  [1, 1e9],\n]\n")).unwrap_err();
        assert!(
            err.starts_with("s.toml:5: [motion] speed_points: point 2 has a speed of 1000000000 km/h"),
            "{err}"
        );
        let err = load(&format!("{MINIMAL}[terrain]\nlength = 1e308\n")).unwrap_err();
        assert!(
            err.starts_with("s.toml:5: [terrain] length: 1e308 m, longer than the longest course"),
            "{err}"
        );
        let err = load(&format!("{MINIMAL}[terrain]\nspacing = 1e-6\n")).unwrap_err();
        assert!(err.starts_with("s.toml:5: [terrain] spacing: 1e-6 m over a course of"), "{err}");
        let err = load(
            "duration = 36000\noutput_rate = 10\n[vehicle]\npreset = \"mbt\"\n[motion]\nspeed_kmh = 120\n",
        )
        .unwrap_err();
        assert!(err.starts_with("s.toml:1: duration: 36000 s at up to 120 km/h needs a course of"), "{err}");
        let err = load(&format!("{MINIMAL}[[terrain.obstacles]]\ntype = \"step\"\nat = 1e300\nheight = 1\n"))
            .unwrap_err();
        assert!(err.starts_with("s.toml:6: [[terrain.obstacles]] #1 (step) at: 1e300 m is beyond"), "{err}");
        // the bounds themselves are fine
        assert!(load("duration = 2\ndt = 1e-5\noutput_rate = 100\n[vehicle]\npreset = \"mbt\"\n[motion]\nspeed_kmh = 150\n").is_ok());
    }

    #[test]
    fn duration_must_be_whole_steps() {
        assert!(load("duration = 1.001\ndt = 0.001\n[vehicle]\npreset = \"mbt\"\n").is_ok());
        let err = load("duration = 1.0005\ndt = 0.001\n[vehicle]\npreset = \"mbt\"\n").unwrap_err();
        assert!(err.contains("duration:"), "{err}");
    }
}
