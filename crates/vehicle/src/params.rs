//! The whole vehicle's parameters: hull, running gear, gun and engine.

use serde::{Deserialize, Serialize};

use crate::error::VehicleError;
use crate::hull::HullParams;
use crate::loads::{EngineParams, GunParams};
use crate::running_gear::{
    HullWheelParams, RoadWheelStationParams, SprocketParams, TensionerParams, TopRunParams, TrackEnd,
    TrackParams,
};

/// Most road-wheel stations per side the simulation supports (fixed-capacity arrays).
pub const MAX_STATIONS_PER_SIDE: usize = 8;
/// Most road wheels (both sides).
pub const MAX_WHEELS: usize = 2 * MAX_STATIONS_PER_SIDE;

/// m/s², gravitational acceleration (a hull at rest reads `driver_az` = 9.81).
pub const GRAVITY: f64 = 9.81;

/// A tracked vehicle. All points are in the hull frame (x forward, y left, z up, m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VehicleParams {
    /// Preset or user name, for reports.
    pub name: String,
    pub hull: HullParams,
    /// m, driver's seat reference point (where the seat signals are taken), hull frame.
    pub driver_seat: [f64; 3],
    pub track: TrackParams,
    /// Road-wheel stations of the left track, front to rear (at y = +gauge/2). The right track has
    /// the same stations at y = −gauge/2, shifted by `right_side_x_offset` in x.
    pub stations: Vec<RoadWheelStationParams>,
    /// m, x shift of the right track's stations relative to the left's (torsion bars side by side).
    pub right_side_x_offset: f64,
    /// The hull-fixed wheel at the front end of the track run (idler or sprocket); an idler's
    /// centre is where it rests on the left track, at `tensioner.preload` ([`Self::hull_wheels`]).
    pub front_wheel: HullWheelParams,
    /// The hull-fixed wheel at the rear end of the track run (idler or sprocket), as `front_wheel`.
    pub rear_wheel: HullWheelParams,
    /// The drive sprocket: which of the two it is, and its teeth.
    pub sprocket: SprocketParams,
    /// The idler's tensioner (the idler is the hull wheel at the other end).
    pub tensioner: TensionerParams,
    /// The track's top run as a vibrating string, where it runs free between the hull wheels (no
    /// support rollers); left out, it moves with the hull.
    pub top_run: Option<TopRunParams>,
    /// The main gun, if any (needed for `Event::Fire`).
    pub gun: Option<GunParams>,
    /// Engine vibration, if modelled.
    pub engine: Option<EngineParams>,
}

impl VehicleParams {
    /// Checks every parameter; the error names the first bad field.
    pub fn validate(&self) -> Result<(), VehicleError> {
        if self.name.trim().is_empty() {
            return Err(VehicleError::param("name", "must not be empty"));
        }
        self.hull.validate()?;
        crate::error::within_extent("driver_seat", &self.driver_seat)?;
        self.track.validate()?;
        if self.stations.len() < 2 || self.stations.len() > MAX_STATIONS_PER_SIDE {
            return Err(VehicleError::param(
                "stations",
                format!(
                    "needs 2 to {MAX_STATIONS_PER_SIDE} road-wheel stations per side, got {}",
                    self.stations.len()
                ),
            ));
        }
        for (i, s) in self.stations.iter().enumerate() {
            s.validate(&format!("stations[{i}]"))?;
        }
        crate::error::within_extent("right_side_x_offset", &[self.right_side_x_offset])?;
        self.front_wheel.validate("front_wheel")?;
        self.rear_wheel.validate("rear_wheel")?;
        self.sprocket.validate()?;
        // what rolls on the ground: the track's outer face round every wheel
        let half = 0.5 * self.track.shoe_thickness;
        let mut wheels = self
            .stations
            .iter()
            .map(|s| s.wheel_radius + self.track.shoe_thickness)
            .chain(self.hull_wheel_pitch_radii().map(|r| r + half));
        if let Some(r) = wheels.find(|r| *r > crate::error::MAX_ROLLING_RADIUS) {
            return Err(VehicleError::param(
                "track.shoe_thickness",
                format!(
                    "the track's outer face round a wheel is {r} m from its centre, over the largest rolling radius of {} m",
                    crate::error::MAX_ROLLING_RADIUS
                ),
            ));
        }
        self.tensioner.validate()?;
        // the sprocket is checked above, so a right hull wheel past the extent is its idler
        let right = self.hull_wheels(false);
        if let Some(idler) = right.iter().find(|w| crate::error::within_extent("", &[w.x, w.z]).is_err()) {
            return Err(VehicleError::param(
                "tensioner.right_preload",
                format!(
                    "rests the right idler at ({}, {}) m, (preload − right_preload)/stiffness along the axis from the left one's: past {} m of the centre of mass",
                    idler.x,
                    idler.z,
                    crate::error::MAX_EXTENT
                ),
            ));
        }
        if let Some(t) = &self.top_run {
            t.validate()?;
        }
        if let Some(g) = &self.gun {
            g.validate()?;
        }
        if let Some(e) = &self.engine {
            e.validate()?;
        }
        Ok(())
    }

    /// Number of road wheels on both sides.
    pub fn wheel_count(&self) -> usize {
        2 * self.stations.len()
    }

    /// The front and rear hull wheels of the left track or the right. The idler (the one that is
    /// not the sprocket) rests where its own side's tensioner force puts it: `front_wheel` and
    /// `rear_wheel` are the left track's, and a right track resting at another force
    /// (`tensioner.right_preload`) has its idler [`TensionerParams::rest_offset`] from there.
    pub fn hull_wheels(&self, left: bool) -> [HullWheelParams; 2] {
        let (dx, dz) = self.tensioner.rest_offset(left);
        let rested = |w: &HullWheelParams| HullWheelParams { x: w.x + dx, z: w.z + dz, ..*w };
        if self.sprocket.end == TrackEnd::Front {
            [self.front_wheel, rested(&self.rear_wheel)]
        } else {
            [rested(&self.front_wheel), self.rear_wheel]
        }
    }

    /// m, the radius of the track's pin line round the front and rear hull wheel: round a
    /// sprocket its pitch circle, where its teeth hold the pins; round an idler its running
    /// surface plus half a shoe, the pins sitting at the shoe's mid-thickness as they do round the
    /// road wheels. The track's outer face, what meets the ground, is half a shoe further out.
    pub fn hull_wheel_pitch_radii(&self) -> [f64; 2] {
        let front_is_sprocket = self.sprocket.end == TrackEnd::Front;
        let pitch_line = |hw: &HullWheelParams, is_sprocket: bool| {
            if is_sprocket {
                hw.radius
            } else {
                self.track.pin_line_radius(hw.radius)
            }
        };
        [pitch_line(&self.front_wheel, front_is_sprocket), pitch_line(&self.rear_wheel, !front_is_sprocket)]
    }

    /// The same vehicle with nothing that takes energy out or puts it in: every damper off (the
    /// stations', the torsion arms', the pads', the tensioner's, the top runs'), no grip (so
    /// neither the speed nor the steering controller does work) and no engine. Its mechanical
    /// energy ([`crate::Simulation::energy`]) is then constant but for the integrator's error.
    pub fn without_dissipation(&self) -> Self {
        let mut v = self.clone();
        for s in &mut v.stations {
            s.damper = None;
            s.torsion_damping = 0.0;
        }
        v.track.pad_damping = 0.0;
        v.track.traction_coefficient = 0.0;
        v.tensioner.damping = 0.0;
        if let Some(top_run) = &mut v.top_run {
            top_run.damping_ratio = 0.0;
        }
        v.engine = None;
        v
    }

    /// kg, everything that moves: hull, road wheels and arms, idlers and sprockets, both tracks.
    pub fn total_mass(&self) -> f64 {
        let stations: f64 = self.stations.iter().map(|s| s.wheel_mass + s.arm_mass).sum();
        self.hull.mass
            + 2.0 * (stations + self.front_wheel.mass + self.rear_wheel.mass)
            + 2.0 * self.track.shoe_count as f64 * self.track.shoe_mass
    }

    /// N/m, sum of the design wheel rates of all torsion bars.
    pub fn summed_wheel_rate(&self) -> f64 {
        2.0 * self.stations.iter().map(|s| s.wheel_rate()).sum::<f64>()
    }
}
