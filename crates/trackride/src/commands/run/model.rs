//! Building the model of a checked scenario: the vehicle preset with its overrides, the terrain
//! profile, the manoeuvre and the events, and the [`Ride`] over `vehicle::Simulation` that the run
//! loop drives.

use anyhow::Result;
use serde_json::Value;
use vehicle::{Event, Manoeuvre, Simulation, SpeedProfile, VehicleError, VehicleParams};

use super::outputs::{self, PER_WHEEL, WHEEL_START};
use super::scenario::{
    Loaded, Scenario, DEFAULT_MAX_ACCELERATION, DEFAULT_MAX_DECELERATION, DEFAULT_SPEED_KMH,
};
use super::Ride;
use crate::error::usage;

/// Builds the simulation of a checked scenario. Everything the scenario asks for that the model
/// refuses (a parameter, a step, a terrain file line) is a usage error naming the key.
pub fn build(loaded: &Loaded) -> Result<Box<dyn Ride>> {
    let (sim, params) = simulation(loaded)?;
    Ok(Box::new(VehicleRide::new(sim, params)))
}

/// The vehicle simulation of a checked scenario, with the vehicle parameters it was built from
/// (the live mode drives the same model).
pub fn simulation(loaded: &Loaded) -> Result<(Simulation, VehicleParams)> {
    let name = &loaded.name;
    let sc = &loaded.scenario;
    let params = vehicle_params(sc).map_err(|e| usage(format!("{name}: {e}")))?;
    let ground = super::course::build(loaded, params.track.gauge)?;
    let mut drive = manoeuvre(sc);
    // On an OpenCRG road the vehicle follows the road's reference line.
    if let Some((road, _)) = super::course::crg_road(loaded)? {
        drive.curvature = road.curvature_points();
    }
    let sim = Simulation::new(params.clone(), ground, drive, events(sc), sc.dt)
        .map_err(|e| usage(describe_build_error(name, &e)))?;
    Ok((sim, params))
}

/// The preset with the `[vehicle]` overrides applied, validated.
pub fn vehicle_params(sc: &Scenario) -> std::result::Result<VehicleParams, String> {
    let spec = &sc.vehicle;
    let mut params =
        crate::args::vehicle_preset("[vehicle] preset", &spec.preset).map_err(|e| e.to_string())?;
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
    params.validate().map_err(|e| format!("[vehicle]: {e}"))?;
    Ok(params)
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
/// acts at the preset's hull centre of mass.
pub fn events(sc: &Scenario) -> Vec<Event> {
    let com = vehicle::presets::by_name(&sc.vehicle.preset).map_or([0.0; 3], |p| p.hull.com);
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

/// [`Ride`] over the vehicle crate's simulation.
pub struct VehicleRide {
    sim: Simulation,
    params: VehicleParams,
    labels: Vec<String>,
}

impl VehicleRide {
    pub fn new(sim: Simulation, params: VehicleParams) -> Self {
        let per_side = sim.wheel_count() / 2;
        let labels =
            (0..sim.wheel_count()).map(|i| outputs::wheel_label(i < per_side, i % per_side)).collect();
        Self { sim, params, labels }
    }
}

impl Ride for VehicleRide {
    fn wheel_labels(&self) -> Vec<String> {
        self.labels.clone()
    }

    fn step(&mut self) -> std::result::Result<(), String> {
        self.sim.step().map_err(|e| e.to_string())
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
}
