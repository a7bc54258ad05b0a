//! The free top runs in one evaluation: their modes and the hull accelerate each other, so the
//! two are found together ([`Model::couple_top_runs`]); the run's law is `running_gear::top_run`.
//!
//! The runs' pull on the hull is affine in the hull's accelerations (the COM's, world, and the
//! angular one, hull frame), with a slope of the runs' participating mass, below a tenth of the
//! hull's: from the previous evaluation's accelerations (off by one step's change), each round of
//! the runs on the hull's and the hull on the runs' shrinks the error by that ratio, and two
//! rounds leave it below a hundredth of that change. What does not depend on the hull's
//! accelerations (the string's own pull, the displaced mass's moments, the rotation's terms) is
//! worked out once before the rounds.

use nalgebra::{Matrix3, Vector3};

use super::model::Model;
use super::state::{Rates, State};
use crate::params::GRAVITY;
use crate::running_gear::top_run::{EndMotion, FreeModes};

/// Rounds of the top runs' and the hull's accelerations on each other in an evaluation.
const TOP_RUN_ROUNDS: usize = 2;

/// The hull's frame at an evaluation: its attitude, heading (world x, y), speed along it and
/// angular velocity (hull frame).
pub(super) struct HullFrame<'a> {
    pub r: &'a Matrix3<f64>,
    pub heading: (f64, f64),
    pub v_fwd: f64,
    pub omega: &'a Vector3<f64>,
}

/// One side's run in one evaluation, in the hull frame: what the rounds do not change.
#[derive(Clone, Copy, Default)]
struct Round {
    normal: Vector3<f64>,
    start: Vector3<f64>,
    along: Vector3<f64>,
    /// p × n at the run's two ends: (α × p)·n = α·(p × n).
    ends_lever: [Vector3<f64>; 2],
    /// m/s², the ends' load along n from gravity's reaction and the centripetal ω × (ω × p).
    ends_fixed: [f64; 2],
    free: FreeModes,
    /// −ρ∫w and −ρ∫x·w: the displaced mass and its moment along the run.
    mass: [f64; 2],
    /// N and N·m (hull frame): the displaced mass's pull from the rotation's terms that do not
    /// involve α (ω × (ω × w·n), Coriolis 2ω × ẇ·n), on the line and its moment along it, and its
    /// weight's moment.
    fixed_pull: Vector3<f64>,
    fixed_pull_moment: Vector3<f64>,
    weight_moment: Vector3<f64>,
}

impl Model {
    /// Per side, the free top run's ends (`TopRun::end_motion`) with the track moved `st.s` round,
    /// and what its shape adds to the loop's length and that length's rate (m, m/s) at `v_fwd`
    /// (m/s): what the belts' tension needs before the road wheels' pass.
    // out of line: a vehicle without free top runs steps as if the code were not there
    #[inline(never)]
    pub(super) fn top_run_shapes(&self, st: &State, v_fwd: f64) -> ([EndMotion; 2], [(f64, f64); 2]) {
        let mut ends = [[(0.0, 0.0, 0.0); 2]; 2];
        let mut stretch = [(0.0, 0.0); 2];
        for (k, run) in self.top_runs.iter().enumerate() {
            if let Some(run) = run {
                let wave = self.belts.sides[k].polygon.map_or((0.0, 1.0), |p| p.wave(st.s));
                ends[k] = run.end_motion(wave);
                stretch[k] = run.stretch(&st.top_q[k], &st.top_qd[k], &ends[k], v_fwd);
            }
        }
        (ends, stretch)
    }

    /// The hull's accelerations (COM, world; angular, hull frame) with the free top runs pulling
    /// on it, and the runs' force along the path: the hull's force `force` (world) and moment
    /// `moment` (hull frame) from everything else and its gyroscopic term ω × Iω, the runs' ends
    /// at `ends`, the previous evaluation's accelerations `lagged` to start from. The runs' modal
    /// accelerations and loads go into `out`.
    // out of line: a vehicle without free top runs steps as if the code were not there
    #[inline(never)]
    pub(super) fn couple_top_runs(
        &self,
        st: &State,
        hull: &HullFrame,
        lagged: (Vector3<f64>, Vector3<f64>),
        (force, moment, gyroscopic): (&Vector3<f64>, &Vector3<f64>, &Vector3<f64>),
        ends: &[EndMotion; 2],
        out: &mut Rates,
    ) -> (Vector3<f64>, Vector3<f64>, f64) {
        let rt = hull.r.transpose();
        let gravity = rt * Vector3::new(0.0, 0.0, -GRAVITY);
        let omega = hull.omega;
        let mut rounds = [Round::default(); 2];
        for (k, run) in self.top_runs.iter().enumerate() {
            let Some(run) = run else { continue };
            let (q, qd) = (&st.top_q[k], &st.top_qd[k]);
            let normal = Vector3::new(run.normal.0, 0.0, run.normal.1);
            let start = Vector3::new(run.start.0, run.y, run.start.1);
            let along = Vector3::new(run.direction.0, 0.0, run.direction.1);
            let end = start + along * run.length;
            let centripetal = |p: &Vector3<f64>| omega.cross(&omega.cross(p)).dot(&normal);
            let [w, w_rate, xw, xw_rate] = run.displacement_moments(q, qd, &ends[k], hull.v_fwd);
            let rho = run.mass_per_length;
            let turning = omega.cross(&omega.cross(&normal));
            let coriolis = omega.cross(&normal) * 2.0;
            rounds[k] = Round {
                normal,
                start,
                along,
                ends_lever: [start.cross(&normal), end.cross(&normal)],
                ends_fixed: [
                    centripetal(&start) - gravity.dot(&normal),
                    centripetal(&end) - gravity.dot(&normal),
                ],
                free: run.prepare(q, qd, out.belt[k].tension, &mut out.top_qdd[k]),
                mass: [-rho * w, -rho * xw],
                fixed_pull: (turning * w + coriolis * w_rate) * -rho,
                fixed_pull_moment: (turning * xw + coriolis * xw_rate) * -rho,
                weight_moment: normal.cross(&gravity) * (rho * w),
            };
        }
        let (ex, ey) = hull.heading;
        let (mut accel, mut alpha) = lagged;
        let mut along_path = 0.0;
        let mut end_loads = [(0.0, 0.0); 2];
        for _ in 0..TOP_RUN_ROUNDS {
            let body_accel = rt * accel;
            let v_dot = accel.x * ex + accel.y * ey;
            let (mut pull, mut pull_moment) = (Vector3::zeros(), Vector3::zeros());
            along_path = 0.0;
            for (k, (run, c)) in self.top_runs.iter().zip(&rounds).enumerate() {
                let Some(run) = run else { continue };
                let n = &c.normal;
                let base = body_accel.dot(n);
                let at = |j: usize| base + alpha.dot(&c.ends_lever[j]) + c.ends_fixed[j];
                let (load, end_load) =
                    run.load(&c.free, out.belt[k].tension, &ends[k], hull.v_fwd, v_dot, (at(0), at(1)));
                end_loads[k] = end_load;
                // the normal force acts on the run's line; the displaced mass, off the line where
                // the hull carries the run's mass, also pulls with the hull frame's rotation and
                // weighs with a moment
                let spin = alpha.cross(n);
                let on_line = spin * c.mass[0] + c.fixed_pull;
                let on_line_moment = spin * c.mass[1] + c.fixed_pull_moment;
                let on_hull = n * load.normal_force + on_line;
                pull += on_hull;
                pull_moment += c.start.cross(&on_hull)
                    + c.along.cross(&(n * load.moment_about_start + on_line_moment))
                    + c.weight_moment;
                along_path += load.along_path;
            }
            let path_pull = Vector3::new(along_path * ex, along_path * ey, 0.0);
            accel = (force + hull.r * pull + path_pull).component_mul(&self.inv_masses);
            alpha = self.inertia_inv * (moment + pull_moment - gyroscopic);
        }
        for (k, run) in self.top_runs.iter().enumerate() {
            if let Some(run) = run {
                run.finish(end_loads[k], &mut out.top_qdd[k]);
            }
        }
        (accel, alpha, along_path)
    }

    /// The free top runs' weights' moment on the hull (hull frame) as they hang in `st`: what
    /// reaches the hull from them at rest, in the static equilibrium and the modal analysis.
    // out of line: a vehicle without free top runs steps as if the code were not there
    #[inline(never)]
    pub(super) fn top_runs_weight_moment(
        &self,
        st: &State,
        hull: &HullFrame,
        ends: &[EndMotion; 2],
    ) -> Vector3<f64> {
        let gravity = hull.r.transpose() * Vector3::new(0.0, 0.0, -GRAVITY);
        let mut weight = Vector3::zeros();
        for (k, run) in self.top_runs.iter().enumerate() {
            if let Some(run) = run {
                let [w, ..] = run.displacement_moments(&st.top_q[k], &st.top_qd[k], &ends[k], hull.v_fwd);
                let n = Vector3::new(run.normal.0, 0.0, run.normal.1);
                weight += n.cross(&gravity) * (run.mass_per_length * w);
            }
        }
        weight
    }
}
