//! What a run reports at an instant: the hull's motion and the driver's-seat signals
//! ([`Sample`]), and each road wheel's travel, forces and contact ([`WheelSample`]).

use nalgebra::Vector3;

use super::model::Model;
use super::state::{Rates, State};
use crate::hull::{euler_zyx, rotation};
use crate::params::GRAVITY;
use crate::running_gear::road_wheels::Arms;

/// Seat signals and hull motion at one instant. Angles in rad, hull-frame quantities in hull axes.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Sample {
    /// s, time.
    pub t: f64,
    /// m, path distance travelled by the centre of mass.
    pub s: f64,
    /// m/s, forward speed (along the hull's heading).
    pub speed: f64,
    /// m, centre of mass, world frame.
    pub hull_x: f64,
    pub hull_y: f64,
    pub hull_z: f64,
    /// m/s, centre-of-mass velocity, world frame.
    pub hull_vx: f64,
    pub hull_vy: f64,
    pub hull_vz: f64,
    /// rad, Z-Y-X attitude (positive pitch = nose down, positive roll = left side up).
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
    /// m/s², specific force at the driver's seat in the hull frame (at rest: 0, 0, +9.81).
    pub driver_ax: f64,
    pub driver_ay: f64,
    pub driver_az: f64,
    /// rad/s, hull angular velocity in the hull frame.
    pub driver_wx: f64,
    pub driver_wy: f64,
    pub driver_wz: f64,
    /// rad/s², hull angular acceleration in the hull frame.
    pub hull_alpha_x: f64,
    pub hull_alpha_y: f64,
    pub hull_alpha_z: f64,
    /// N, driving (+) or braking (−) force of the tracks on the ground.
    pub traction: f64,
}

/// One road wheel at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct WheelSample {
    /// m, wheel travel from the static position (arc at the wheel), positive in bump.
    pub travel: f64,
    /// N, vertical suspension force on the hull at the wheel (torsion bar, damper, stops),
    /// positive holding the hull up.
    pub force: f64,
    /// N, vertical force of the ground on the wheel through the pad and the shoe beneath it (0 in
    /// lift-off); the belt bent over the ground beside it lifts the wheel on top of it
    /// (`belt_lift`).
    pub ground_force: f64,
    /// Whether the wheel presses on the ground.
    pub in_contact: bool,
    /// m, the wheel centre's height, world frame.
    pub height: f64,
    /// m, the wheel centre's place along its track line (the path distance its ground is read
    /// at).
    pub path_distance: f64,
    /// N, the belt's lift on the wheel from the ground it is bent over between this wheel and a
    /// neighbour (0 where neither span beside it is bent; see `running_gear/ground_run.rs`).
    pub belt_lift: f64,
}

impl Sample {
    /// Hull motion and seat signals at state `st` with the rates evaluated there, at time `t` (s).
    pub(super) fn of(model: &Model, st: &State, rates: &Rates, t: f64) -> Sample {
        let r = rotation(&st.quat);
        let (roll, pitch, yaw) = euler_zyx(&r);
        let rt = r.transpose();
        let seat = model.seat;
        let w = st.omega;
        let alpha = rates.alpha;
        let f = rt * (rates.accel + Vector3::new(0.0, 0.0, GRAVITY))
            + alpha.cross(&seat)
            + w.cross(&w.cross(&seat));
        Sample {
            t,
            s: st.s,
            speed: rates.s_dot,
            hull_x: st.pos.x,
            hull_y: st.pos.y,
            hull_z: st.pos.z,
            hull_vx: st.vel.x,
            hull_vy: st.vel.y,
            hull_vz: st.vel.z,
            roll,
            pitch,
            yaw,
            driver_ax: f.x,
            driver_ay: f.y,
            driver_az: f.z,
            driver_wx: w.x,
            driver_wy: w.y,
            driver_wz: w.z,
            hull_alpha_x: alpha.x,
            hull_alpha_y: alpha.y,
            hull_alpha_z: alpha.z,
            traction: rates.traction,
        }
    }
}

impl WheelSample {
    /// Every road wheel at state `st` (with its arm angles `arms` and the rates evaluated there),
    /// left track front to rear, then right.
    pub(super) fn each<'a>(
        model: &'a Model,
        st: &'a State,
        arms: &'a Arms,
        rates: &'a Rates,
    ) -> impl ExactSizeIterator<Item = WheelSample> + 'a {
        let n = model.n();
        model.wheels.iter().zip(&model.road_wheels.equilibrium_angles()[..n]).enumerate().map(
            |(i, (w, static_theta))| {
                let ground_force = rates.ground_force[i];
                WheelSample {
                    travel: w.station.arm_length * (static_theta - arms.theta[i]),
                    force: -rates.wheel_pass.on_wheel[i],
                    ground_force,
                    in_contact: ground_force > 0.0,
                    height: st.wheel_z[i],
                    path_distance: rates.wheel_pass.s_wheel[i],
                    belt_lift: rates.ground_run.lift[i],
                }
            },
        )
    }
}
