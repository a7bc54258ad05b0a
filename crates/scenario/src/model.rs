//! Building the model of a checked scenario: the vehicle (preset or file) with its overrides, the terrain
//! profile, the manoeuvre and the events, and the [`Ride`] over `vehicle::Simulation` that the run
//! loop drives.

use std::sync::Arc;

use serde_json::Value;
use vehicle::{
    BeltsAtRest, DriverInput, Event, Manoeuvre, Simulation, SpeedProfile, StepSettings, VehicleError,
    VehicleParams,
};

use crate::columns::{self, PER_WHEEL, WHEEL_START};
use crate::schema::{
    Loaded, Scenario, DEFAULT_MAX_ACCELERATION, DEFAULT_MAX_DECELERATION, DEFAULT_SPEED_KMH,
};
use crate::{Error, Result};

/// Builds the simulation of a checked scenario. Everything the scenario asks for that the model
/// refuses (a parameter, a step, a terrain file line) is a usage error naming the key.
pub fn build(loaded: &Loaded) -> Result<Box<dyn Ride>> {
    let params = vehicle_params(loaded)?;
    let (course, at_rest) = course_and_belts_at_rest(loaded, &params)?;
    let profile = course.profile.clone();
    let sim = simulation_on(loaded, &params, course, at_rest)?;
    let aim = aim(&loaded.scenario, params.hull.com);
    Ok(Box::new(VehicleRide::new(sim, params, profile).with_aim(aim)))
}

/// rad, turret azimuth and gun elevation a trigger fires at (the live mode's control packet, the
/// FMU's `fire` input): the scenario's first `fire` event's, else straight ahead and level.
pub fn aim(sc: &Scenario, com: [f64; 3]) -> (f64, f64) {
    events(sc, com)
        .iter()
        .find_map(|e| match *e {
            Event::Fire { turret_azimuth, gun_elevation, .. } => Some((turret_azimuth, gun_elevation)),
            _ => None,
        })
        .unwrap_or((0.0, 0.0))
}

/// The vehicle simulation of a checked scenario, with the vehicle parameters it was built from
/// (the live mode drives the same model).
pub fn simulation(loaded: &Loaded) -> Result<(Simulation, VehicleParams)> {
    let params = vehicle_params(loaded)?;
    let (course, at_rest) = course_and_belts_at_rest(loaded, &params)?;
    Ok((simulation_on(loaded, &params, course, at_rest)?, params))
}

/// The step settings a scenario asks for.
fn step_settings(sc: &Scenario) -> StepSettings {
    StepSettings {
        shoe_excitation: sc.vehicle.shoe_excitation.unwrap_or(true),
        ground_run_contact: sc.vehicle.ground_run_contact.unwrap_or(true),
        ..StepSettings::new(sc.dt)
    }
}

/// The scenario's course, and the belts of `params` at rest on level ground found beside it on a
/// thread of its own where the machine has another core: the two share nothing, and both come
/// before the model's own build can start (about 10 M instructions each for the default run, the
/// course's on this thread). `None` where it is left to the simulation's build: one core, or a
/// step the build refuses before it would look for it.
fn course_and_belts_at_rest(
    loaded: &Loaded,
    params: &VehicleParams,
) -> Result<(crate::course::Course, Option<std::result::Result<BeltsAtRest, VehicleError>>)> {
    let settings = step_settings(&loaded.scenario);
    if settings.check_step().is_err() || std::thread::available_parallelism().map_or(1, |n| n.get()) < 2 {
        return Ok((crate::course::course(loaded, params.track.gauge)?, None));
    }
    std::thread::scope(|scope| {
        let level = scope.spawn(|| BeltsAtRest::on_level_ground(params, &settings));
        let course = crate::course::course(loaded, params.track.gauge);
        let at_rest = level.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        Ok((course?, Some(at_rest)))
    })
}

/// The simulation of `params` on `course` as the scenario drives it; `at_rest`: see
/// [`Simulation::with_settings_at_rest`].
fn simulation_on(
    loaded: &Loaded,
    params: &VehicleParams,
    course: crate::course::Course,
    at_rest: Option<std::result::Result<BeltsAtRest, VehicleError>>,
) -> Result<Simulation> {
    let name = &loaded.name;
    let sc = &loaded.scenario;
    let settings = step_settings(sc);
    let mut drive = manoeuvre(sc);
    // On an OpenCRG road the vehicle follows the road's reference line.
    if let Some(curvature) = course.curvature {
        drive.curvature = curvature;
    }
    let sim = Simulation::with_settings_at_rest(
        params.clone(),
        course.profile,
        drive,
        events(sc, params.hull.com),
        settings,
        at_rest,
    )
    .map_err(|e| Error::invalid(describe_build_error(name, &e)))?;
    Ok(sim)
}

/// The preset or vehicle file (read relative to the scenario file) with the `[vehicle]`
/// overrides applied, validated; usage errors naming the scenario's key or the vehicle file's.
pub fn vehicle_params(loaded: &Loaded) -> Result<VehicleParams> {
    let name = &loaded.name;
    let spec = &loaded.scenario.vehicle;
    let mut params = match (&spec.preset, &spec.file) {
        (_, Some(file)) if loaded.base_dir == std::path::Path::new(".") => read_vehicle_file(file)?,
        (_, Some(file)) => read_vehicle_file(&loaded.base_dir.join(file))?,
        (Some(preset), None) => {
            vehicle_preset("[vehicle] preset", preset).map_err(|e| Error::invalid(format!("{name}: {e}")))?
        }
        (None, None) => return Err(Error::invalid(format!("{name}: [vehicle]: needs preset or file"))),
    };
    if let Some(mass) = spec.mass {
        params.hull.mass = mass;
    }
    if let Some(seat) = spec.seat {
        params.driver_seat = seat;
    }
    if let Some(k) = spec.damper_scale {
        for station in &mut params.stations {
            if let Some(d) = &mut station.damper {
                d.bump *= k;
                d.rebound *= k;
            }
        }
    }
    params.validate().map_err(|e| Error::invalid(format!("{name}: [vehicle]: {e}")))?;
    Ok(params)
}

/// A vehicle preset by name; the error names `what` (the flag or key) and lists the presets.
pub fn vehicle_preset(what: &str, name: &str) -> Result<VehicleParams> {
    vehicle::presets::by_name(name).ok_or_else(|| {
        Error::invalid(format!(
            "{what}: unknown vehicle preset '{name}'; presets: {}",
            vehicle::presets::NAMES.join(", ")
        ))
    })
}

/// Reads and checks a vehicle file; every problem is one line naming the file, the line and the
/// key.
pub fn read_vehicle_file(path: &std::path::Path) -> Result<VehicleParams> {
    let name = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| Error::invalid(format!("{name}: cannot read: {e}")))?;
    vehicle::vehicle_file::from_toml(&name, &text).map_err(|e| Error::invalid(e.to_string()))
}

/// The `[motion]` table as the vehicle model's manoeuvre (km/h → m/s).
pub fn manoeuvre(sc: &Scenario) -> Manoeuvre {
    let m = &sc.motion;
    let speed = match &m.speed_points {
        Some(points) => SpeedProfile::Points(points.iter().map(|p| (p[0], p[1] / 3.6)).collect()),
        None => SpeedProfile::Constant(m.speed_kmh.unwrap_or(DEFAULT_SPEED_KMH) / 3.6),
    };
    Manoeuvre {
        speed,
        max_acceleration: m.max_acceleration.unwrap_or(DEFAULT_MAX_ACCELERATION),
        max_deceleration: m.max_deceleration.unwrap_or(DEFAULT_MAX_DECELERATION),
        curvature: m.curvature.as_ref().map(|c| c.iter().map(|p| (p[0], p[1])).collect()).unwrap_or_default(),
    }
}

/// The `[[events]]` tables as the model's events (degrees → radians); a blast without `point`
/// acts at `com`, the vehicle's hull centre of mass.
pub fn events(sc: &Scenario, com: [f64; 3]) -> Vec<Event> {
    sc.events
        .iter()
        .map(|e| match e.kind.as_str() {
            "fire" => Event::Fire {
                at: e.at,
                turret_azimuth: e.turret_azimuth_deg.unwrap_or(0.0).to_radians(),
                gun_elevation: e.gun_elevation_deg.unwrap_or(0.0).to_radians(),
            },
            _ => Event::Blast {
                at: e.at,
                impulse: e.impulse.unwrap_or(0.0),
                point: e.point.unwrap_or(com),
                direction: e.direction.unwrap_or([0.0, 0.0, 1.0]),
            },
        })
        .collect()
}

/// One line for a model that refuses what the scenario asks, with the scenario's key where the
/// model's field maps to one.
fn describe_build_error(name: &str, err: &VehicleError) -> String {
    match err {
        VehicleError::InvalidStep { .. } => format!("{name}: dt: {err}"),
        VehicleError::InvalidManoeuvre { .. } => format!("{name}: [motion]: {err}"),
        VehicleError::InvalidEvent { index, .. } => format!("{name}: [[events]] #{}: {err}", index + 1),
        VehicleError::InvalidParameter { .. } => format!("{name}: [vehicle]: {err}"),
        _ => format!("{name}: {err}"),
    }
}

/// Why a step of a [`Ride`] failed.
#[derive(Debug, Clone, PartialEq)]
pub struct StepFailure {
    /// What went wrong.
    pub message: String,
    /// Whether the message already says what to change (the model's own step-size advice, an
    /// overturn's cause); otherwise the session suggests a smaller step.
    pub advised: bool,
}

impl StepFailure {
    /// A failure whose message gives no advice.
    pub fn unadvised(message: impl Into<String>) -> Self {
        Self { message: message.into(), advised: false }
    }
}

/// A simulation as a [`crate::Session`] steps it; [`VehicleRide`] drives the vehicle crate (tests
/// drive synthetic ones).
pub trait Ride: Send {
    /// Wheel labels in row order (`L1` .. `Rn`, see [`columns::wheel_label`]).
    fn wheel_labels(&self) -> Vec<String>;
    /// Advances one step; the error says what went wrong (the caller adds the time).
    fn step(&mut self) -> std::result::Result<(), StepFailure>;
    /// Whether the vehicle is overturning (tilted past its static stability angle), as a failed
    /// step reports it.
    fn overturned(&self) -> bool {
        false
    }
    /// s, simulated time.
    fn time(&self) -> f64;
    /// Fills a row in the column order of [`columns::columns`].
    fn fill_row(&self, row: &mut [f64]);
    /// The vehicle's parameters for summary.json.
    fn vehicle_json(&self) -> Value;
    /// The vehicle and the course it drives, as built (the 3D view draws them); `None` for a
    /// ride of no vehicle of the vehicle crate.
    fn built(&self) -> Option<(&VehicleParams, &terrain::Profile)> {
        None
    }

    /// Drives by the driver's pedals and steering from the next step on (`Some`, in the ranges
    /// of [`DriverInput`]), or hands the driving back to the scenario's manoeuvre (`None`).
    fn set_driver(&mut self, _input: Option<DriverInput>) -> std::result::Result<(), String> {
        Err("this model takes no driver inputs".to_string())
    }
    /// Replaces the manoeuvre's speed profile by a constant target (m/s, >= 0) from the next step
    /// on; `None` returns to the profile.
    fn set_speed_command(&mut self, _speed: Option<f64>) -> std::result::Result<(), String> {
        Err("this model takes no speed command".to_string())
    }
    /// Whether the vehicle has a gun for [`Self::fire`].
    fn has_gun(&self) -> bool {
        false
    }
    /// Fires the gun now at the scenario's aim ([`aim`]), as a `fire` event at this instant does;
    /// `Ok(false)` while it reloads. An error if the vehicle has no gun.
    fn fire(&mut self) -> std::result::Result<bool, String> {
        Err("this vehicle has no gun".to_string())
    }
    /// A copy of the ride in its current state (a co-simulation's saved state), when copying is
    /// supported.
    fn boxed_clone(&self) -> Option<Box<dyn Ride>> {
        None
    }
}

/// [`Ride`] over the vehicle crate's simulation.
#[derive(Clone)]
pub struct VehicleRide {
    sim: Simulation,
    params: VehicleParams,
    /// Shared by the ride's copies (a co-simulation's saved states): it does not change.
    course: Arc<terrain::Profile>,
    labels: Vec<String>,
    /// rad, turret azimuth and gun elevation [`Ride::fire`] fires at.
    aim: (f64, f64),
}

impl VehicleRide {
    /// The ride of `sim`, built from `params` on `course`.
    pub fn new(sim: Simulation, params: VehicleParams, course: terrain::Profile) -> Self {
        let per_side = sim.wheel_count() / 2;
        let labels =
            (0..sim.wheel_count()).map(|i| columns::wheel_label(i < per_side, i % per_side)).collect();
        Self { sim, params, course: Arc::new(course), labels, aim: (0.0, 0.0) }
    }

    /// Fires at `aim` (rad, turret azimuth and gun elevation) on [`Ride::fire`].
    pub fn with_aim(mut self, aim: (f64, f64)) -> Self {
        self.aim = aim;
        self
    }
}

impl Ride for VehicleRide {
    fn wheel_labels(&self) -> Vec<String> {
        self.labels.clone()
    }

    fn step(&mut self) -> std::result::Result<(), StepFailure> {
        self.sim.step().map_err(|e| StepFailure {
            advised: matches!(
                e,
                VehicleError::Diverged { .. }
                    | VehicleError::Overturned { .. }
                    | VehicleError::InvalidStep { .. }
            ),
            message: e.to_string(),
        })
    }

    fn overturned(&self) -> bool {
        self.sim.overturned()
    }

    fn time(&self) -> f64 {
        self.sim.time()
    }

    fn fill_row(&self, row: &mut [f64]) {
        let s = self.sim.sample();
        let base = [
            s.t,
            s.s,
            s.speed,
            s.hull_x,
            s.hull_y,
            s.hull_z,
            s.roll,
            s.pitch,
            s.yaw,
            s.driver_ax,
            s.driver_ay,
            s.driver_az,
            s.driver_wx,
            s.driver_wy,
            s.driver_wz,
            s.hull_alpha_x,
            s.hull_alpha_y,
            s.hull_alpha_z,
        ];
        row[..WHEEL_START].copy_from_slice(&base);
        for (columns, w) in row[WHEEL_START..].chunks_exact_mut(PER_WHEEL).zip(self.sim.wheels()) {
            columns.copy_from_slice(&[w.travel, w.force, if w.in_contact { 1.0 } else { 0.0 }]);
        }
    }

    fn vehicle_json(&self) -> Value {
        serde_json::to_value(&self.params).unwrap_or(Value::Null)
    }

    fn built(&self) -> Option<(&VehicleParams, &terrain::Profile)> {
        Some((&self.params, &self.course))
    }

    fn set_driver(&mut self, input: Option<DriverInput>) -> std::result::Result<(), String> {
        match input {
            Some(input) => self.sim.set_driver(input).map_err(|e| e.to_string()),
            None => {
                self.sim.release_driver();
                Ok(())
            }
        }
    }

    fn set_speed_command(&mut self, speed: Option<f64>) -> std::result::Result<(), String> {
        self.sim.set_speed_command(speed).map_err(|e| e.to_string())
    }

    fn has_gun(&self) -> bool {
        self.params.gun.is_some()
    }

    fn fire(&mut self) -> std::result::Result<bool, String> {
        self.sim.fire(self.aim.0, self.aim.1).map_err(|e| e.to_string())
    }

    fn boxed_clone(&self) -> Option<Box<dyn Ride>> {
        Some(Box::new(self.clone()))
    }
}
