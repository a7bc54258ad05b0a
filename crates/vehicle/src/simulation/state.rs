//! The state a step advances ([`State`]: hull pose and velocities, road-wheel heights, path
//! distance, commanded speed), its packing into one vector for the reference integrator, and
//! everything one force evaluation produces ([`Rates`]).

use nalgebra::{Quaternion, SVector, Vector3};

use crate::params::MAX_WHEELS;
use crate::running_gear::belt_lanes::BeltPass;
use crate::running_gear::ground_run::GroundRunPass;
use crate::running_gear::road_wheels::ArmPass;
use crate::running_gear::top_run::TOP_RUN_MAX_MODES;
use crate::running_gear::track_belt::BeltLoad;

/// Length of the packed state vector: position, attitude quaternion, velocity, angular
/// velocity, the wheels' heights and vertical velocities, path distance, reference distance,
/// commanded speed, the top runs' modal coordinates and their rates.
pub(crate) const STATE_LEN: usize = 3 + 4 + 3 + 3 + 2 * MAX_WHEELS + 3 + 4 * TOP_RUN_MAX_MODES;

/// Where the top runs' modal coordinates start in the packed state (their rates follow).
pub(super) const TOP_RUN_AT: usize = 16 + 2 * MAX_WHEELS;

/// What a step advances. The arm angles are not in it: they follow from the wheel heights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct State {
    pub pos: Vector3<f64>,
    pub quat: Quaternion<f64>,
    pub vel: Vector3<f64>,
    pub omega: Vector3<f64>,
    pub wheel_z: [f64; MAX_WHEELS],
    pub wheel_vz: [f64; MAX_WHEELS],
    pub s: f64,
    pub s_ref: f64,
    pub v_cmd: f64,
    /// m and m/s, the top runs' modal coordinates (left, right; zero without a free top run).
    pub top_q: [[f64; TOP_RUN_MAX_MODES]; 2],
    pub top_qd: [[f64; TOP_RUN_MAX_MODES]; 2],
}

impl State {
    pub(super) fn as_vector(&self) -> SVector<f64, STATE_LEN> {
        let mut y = SVector::<f64, STATE_LEN>::zeros();
        y.fixed_rows_mut::<3>(0).copy_from(&self.pos);
        y[3] = self.quat.w;
        y[4] = self.quat.i;
        y[5] = self.quat.j;
        y[6] = self.quat.k;
        y.fixed_rows_mut::<3>(7).copy_from(&self.vel);
        y.fixed_rows_mut::<3>(10).copy_from(&self.omega);
        for i in 0..MAX_WHEELS {
            y[13 + i] = self.wheel_z[i];
            y[13 + MAX_WHEELS + i] = self.wheel_vz[i];
        }
        y[13 + 2 * MAX_WHEELS] = self.s;
        y[14 + 2 * MAX_WHEELS] = self.s_ref;
        y[15 + 2 * MAX_WHEELS] = self.v_cmd;
        for k in 0..2 {
            for m in 0..TOP_RUN_MAX_MODES {
                y[TOP_RUN_AT + k * TOP_RUN_MAX_MODES + m] = self.top_q[k][m];
                y[TOP_RUN_AT + (2 + k) * TOP_RUN_MAX_MODES + m] = self.top_qd[k][m];
            }
        }
        y
    }

    pub(super) fn from_vector(y: &SVector<f64, STATE_LEN>) -> Self {
        let mut st = State {
            pos: y.fixed_rows::<3>(0).into_owned(),
            quat: Quaternion::new(y[3], y[4], y[5], y[6]).normalize(),
            vel: y.fixed_rows::<3>(7).into_owned(),
            omega: y.fixed_rows::<3>(10).into_owned(),
            wheel_z: [0.0; MAX_WHEELS],
            wheel_vz: [0.0; MAX_WHEELS],
            s: y[13 + 2 * MAX_WHEELS],
            s_ref: y[14 + 2 * MAX_WHEELS],
            v_cmd: y[15 + 2 * MAX_WHEELS],
            top_q: [[0.0; TOP_RUN_MAX_MODES]; 2],
            top_qd: [[0.0; TOP_RUN_MAX_MODES]; 2],
        };
        for k in 0..2 {
            for m in 0..TOP_RUN_MAX_MODES {
                st.top_q[k][m] = y[TOP_RUN_AT + k * TOP_RUN_MAX_MODES + m];
                st.top_qd[k][m] = y[TOP_RUN_AT + (2 + k) * TOP_RUN_MAX_MODES + m];
            }
        }
        for i in 0..MAX_WHEELS {
            st.wheel_z[i] = y[13 + i];
            st.wheel_vz[i] = y[13 + MAX_WHEELS + i];
        }
        st
    }
}

/// Everything one force evaluation produces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rates {
    /// m/s², COM acceleration, world.
    pub accel: Vector3<f64>,
    /// rad/s², angular acceleration, hull frame.
    pub alpha: Vector3<f64>,
    pub wheel_az: [f64; MAX_WHEELS],
    pub s_dot: f64,
    /// The hull's heading (unit, world x and y).
    pub heading: (f64, f64),
    pub v_cmd_dot: f64,
    pub ground_force: [f64; MAX_WHEELS],
    /// N, total force of the ground on the vehicle, world frame.
    pub ground_total: Vector3<f64>,
    /// N, driving force along the track.
    pub traction: f64,
    /// Every road-wheel arm is within [`ARM_SWING_LIMIT`](crate::running_gear::road_wheels::ARM_SWING_LIMIT)
    /// of its static angle (false on a NaN).
    pub arms_within_swing_limit: bool,
    /// The evaluated state's hull is tilted past a static stability angle (`Model::overturned`),
    /// found where the attitude matrix is at hand.
    pub overturned: bool,
    /// The belts' tension and stretch, left and right.
    pub belt: [BeltLoad; 2],
    pub(super) belt_pass: BeltPass,
    /// The road-wheel passes' intermediate results (kept here so an evaluation does not clear
    /// fresh arrays on the stack; every entry read is written first).
    pub(super) wheel_pass: ArmPass,
    pub(super) ground_z: [f64; MAX_WHEELS],
    pub(super) ground_slope: [f64; MAX_WHEELS],
    /// m and 1, the shoe-joint dip in each wheel's ground and its slope (in the wheel's running
    /// surface, not under its shoe).
    pub(super) ground_dip: [[f64; MAX_WHEELS]; 2],
    /// The ground run's spans over the ground between the wheels, and their lift on the wheels.
    pub(super) ground_run: GroundRunPass,
    /// The top runs' modal accelerations, left and right (last: a vehicle without free top runs
    /// never reads them).
    pub top_qdd: [[f64; TOP_RUN_MAX_MODES]; 2],
}

impl Default for Rates {
    fn default() -> Self {
        Rates {
            accel: Vector3::zeros(),
            alpha: Vector3::zeros(),
            wheel_az: [0.0; MAX_WHEELS],
            s_dot: 0.0,
            heading: (1.0, 0.0),
            v_cmd_dot: 0.0,
            ground_force: [0.0; MAX_WHEELS],
            ground_total: Vector3::zeros(),
            traction: 0.0,
            arms_within_swing_limit: true,
            overturned: false,
            belt: [BeltLoad::default(); 2],
            top_qdd: [[0.0; TOP_RUN_MAX_MODES]; 2],
            belt_pass: BeltPass::default(),
            wheel_pass: ArmPass::default(),
            ground_z: [0.0; MAX_WHEELS],
            ground_slope: [0.0; MAX_WHEELS],
            ground_dip: [[0.0; MAX_WHEELS]; 2],
            ground_run: GroundRunPass::default(),
        }
    }
}
