//! The drivetrain as the ride model sees it: the speed and steering controllers that turn the
//! manoeuvre (or the driver's inputs) into the tracks' driving force and a yaw couple.
//!
//! Speed: the commanded speed `v_cmd` follows the speed profile through a first-order lag of
//! [`SPEED_COMMAND_TIME_CONSTANT`], rate-limited by the manoeuvre's acceleration and deceleration
//! (or follows the pedals, [`crate::driver`]); the driving force FT at the track-ground contact
//! tracks it, `FT = m·(v̇_cmd + k_v·(v_cmd − v) + k_s·(s_ref − s))` with `s_ref` the integral of
//! `v_cmd`, within the grip of the tracks. Steering: differential track thrust, a yaw couple
//! `I_zz·(k_r·(κ·v − ω_z) + k_ψ·heading error)` following the path's curvature κ(s) and heading,
//! bounded where it is applied by what the grip can put on the ground (half a gauge times it).

use crate::driver::DriverInput;
use crate::manoeuvre::{Manoeuvre, Path, SPEED_COMMAND_TIME_CONSTANT};

/// 1/s, speed-error gain of the driving-force controller.
pub const SPEED_GAIN: f64 = 2.0;
/// 1/s², position-error gain (the integral of the speed error; holds the vehicle on a grade).
pub const POSITION_GAIN: f64 = 1.0;
/// 1/s, yaw-rate gain of the steering (differential track thrust).
pub const YAW_RATE_GAIN: f64 = 4.0;
/// 1/s², heading gain of the steering.
pub const HEADING_GAIN: f64 = 4.0;

/// The speed and steering controllers, and what they follow: the manoeuvre's speed profile and
/// path, or the driver's inputs when those replace them.
#[derive(Debug, Clone)]
pub(crate) struct Drivetrain {
    pub manoeuvre: Manoeuvre,
    path: Path,
    straight: bool,
    /// The driver's inputs when they replace the manoeuvre's speed profile and path.
    pub driver: Option<DriverInput>,
    /// m/s, a speed target that replaces the speed profile's (a co-simulation's speed input);
    /// the profile is kept so that clearing it returns to the scenario's.
    pub speed_command: Option<f64>,
}

impl Drivetrain {
    /// The controllers following `manoeuvre`.
    pub fn new(manoeuvre: Manoeuvre) -> Self {
        let path = Path::new(&manoeuvre.curvature);
        let straight = path.is_straight();
        Drivetrain { manoeuvre, path, straight, driver: None, speed_command: None }
    }

    /// m/s², the commanded speed's rate at `v_cmd` (m/s), with the speed profile read at the
    /// step's start `t0` and the driver's pedals applied over the step [t0, t1] (s).
    #[inline(always)]
    pub fn commanded_speed_rate(&self, t0: f64, t1: f64, v_cmd: f64) -> f64 {
        let m = &self.manoeuvre;
        match &self.driver {
            None => {
                let v_target = self.speed_command.unwrap_or_else(|| m.speed.at(t0));
                ((v_target - v_cmd) / SPEED_COMMAND_TIME_CONSTANT)
                    .clamp(-m.max_deceleration, m.max_acceleration)
            }
            Some(d) => d.speed_rate(v_cmd, m.max_acceleration, m.max_deceleration, t1 - t0),
        }
    }

    /// N, the driving force along the track: what moves `horizontal_mass` (kg) at the commanded
    /// speed's rate `v_cmd_dot` (m/s²) while closing the gaps to the commanded speed (`v_cmd`
    /// against the forward speed `v_fwd`, m/s) and to the reference distance (`s_ref` against
    /// `s`, m), held within the tracks' `grip` (N).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn traction(
        horizontal_mass: f64,
        v_cmd_dot: f64,
        v_cmd: f64,
        v_fwd: f64,
        s_ref: f64,
        s: f64,
        grip: f64,
    ) -> f64 {
        let demand =
            horizontal_mass * (v_cmd_dot + SPEED_GAIN * (v_cmd - v_fwd) + POSITION_GAIN * (s_ref - s));
        // max/min, not clamp: a NaN grip (a diverging state) is for the divergence check to
        // report, where clamp would panic on its bounds
        demand.max(-grip).min(grip)
    }

    /// N·m, the yaw couple of differential thrust on a hull of yaw inertia `yaw_inertia` (kg·m²)
    /// at path distance `s` (m), forward speed `v_fwd` (m/s), heading `(ex, ey)` (unit, world)
    /// and yaw rate `yaw_rate` (rad/s, world): the path's curvature (or the driver's) sets the
    /// yaw rate wanted, the path's heading the heading held (the driver's inputs hold none).
    #[inline(always)]
    pub fn yaw_couple(
        &self,
        yaw_inertia: f64,
        s: f64,
        v_fwd: f64,
        (ex, ey): (f64, f64),
        yaw_rate: f64,
    ) -> f64 {
        let (kappa, heading_error) = match &self.driver {
            Some(d) => (d.curvature(), 0.0),
            None if self.straight => (0.0, -ey),
            None => {
                let (curvature, heading) = self.path.at(s);
                let (sr, cr) = heading.sin_cos();
                (curvature, sr * ex - cr * ey)
            }
        };
        yaw_inertia * (YAW_RATE_GAIN * (kappa * v_fwd - yaw_rate) + HEADING_GAIN * heading_error)
    }
}
