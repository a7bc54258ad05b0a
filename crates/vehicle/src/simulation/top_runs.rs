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
use crate::params::{GRAVITY, MAX_WHEELS};
use crate::running_gear::road_wheels::{ArmPass, Arms};
use crate::running_gear::top_run::{EndMotion, FreeModes, TOP_RUN_MAX_MODES};
use crate::running_gear::top_run_wheels::RunMotion;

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
    /// −ρ∫w·p (m, hull frame; p the run's line from the COM) and its centripetal acceleration
    /// ω × (ω × ·): where the displaced mass is carried.
    mass_point: Vector3<f64>,
    mass_point_turning: Vector3<f64>,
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
    #[allow(clippy::too_many_arguments)]
    pub(super) fn couple_top_runs(
        &self,
        st: &State,
        hull: &HullFrame,
        lagged: (Vector3<f64>, Vector3<f64>),
        (force, moment, gyroscopic): (&Vector3<f64>, &Vector3<f64>, &Vector3<f64>),
        ends: &[EndMotion; 2],
        lift: &[[f64; TOP_RUN_MAX_MODES]; 2],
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
            let mass_point = start * (-rho * w) + along * (-rho * xw);
            rounds[k] = Round {
                normal,
                start,
                along,
                mass_point,
                mass_point_turning: omega.cross(&omega.cross(&mass_point)),
                ends_lever: [start.cross(&normal), end.cross(&normal)],
                ends_fixed: [
                    centripetal(&start) - gravity.dot(&normal),
                    centripetal(&end) - gravity.dot(&normal),
                ],
                free: run.prepare(q, qd, out.belt[k].tension, &lift[k], &mut out.top_qdd[k]),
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
                // and the displaced mass, a lever w·n off the line, is carried along with the
                // line's own acceleration there, a + α × p + ω × (ω × p)
                let carried = body_accel * c.mass[0] + alpha.cross(&c.mass_point) + c.mass_point_turning;
                pull_moment += c.start.cross(&on_hull)
                    + c.along.cross(&(n * load.moment_about_start + on_line_moment))
                    + c.weight_moment
                    + n.cross(&carried);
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

    /// The free top runs resting on the road wheels that rise to them (`top_run_wheels.rs`), with
    /// the runs' ends at `ends` and the track moving at `v_fwd` (m/s), the arms at `arms` as the
    /// arm pass `pass` left them: the wheels' accelerations in `wheel_az` take the push, the runs'
    /// modes take the lift into `lift` (m/s²); returns what reaches the hull through the arms
    /// (vertical force and moments about x and y, world, as the road wheels' pass sums them) and
    /// the force along the path.
    // out of line: a vehicle without free top runs steps as if the code were not there
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn top_runs_on_wheels(
        &self,
        st: &State,
        arms: &Arms,
        pass: &ArmPass,
        ends: &[EndMotion; 2],
        v_fwd: f64,
        wheel_az: &mut [f64; MAX_WHEELS],
        lift: &mut [[f64; TOP_RUN_MAX_MODES]; 2],
    ) -> ([f64; 3], f64) {
        let mut hull = [0.0; 3];
        let mut along_path = 0.0;
        for (k, run) in self.top_runs.iter().enumerate() {
            let Some(run) = run else { continue };
            let (q, ends) = (&st.top_q[k], &ends[k]);
            let motion =
                RunMotion { q, qd: &st.top_qd[k], ends, v: v_fwd, bound: run.displacement_bound(q, ends) };
            for wheel in &run.wheels[..run.wheel_count] {
                let i = wheel.index;
                let arm = (arms.cos[i], arms.sin[i]);
                let Some(load) =
                    run.wheel_load(&motion, wheel, arm, pass.theta_dot[i], &self.track, &mut lift[k])
                else {
                    continue;
                };
                // the arm's torque on the wheel's height, and its reaction on the hull at the wheel
                let on_wheel = load.arm_torque * pass.dtheta_dz[i];
                wheel_az[i] += on_wheel / self.wheels[i].unsprung_mass;
                hull[0] -= on_wheel;
                hull[1] -= pass.rw_y[i] * on_wheel;
                hull[2] += pass.rw_x[i] * on_wheel;
                along_path += load.along_path;
            }
        }
        (hull, along_path)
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

#[cfg(test)]
mod tests {
    use crate::manoeuvre::Manoeuvre;
    use crate::simulation::Simulation;

    /// Over a 0.2 m half-round under both tracks at 8 km/h the `m113`'s top runs swing down in
    /// their first mode (7 and 8 cm below their rest sag, the right run slacker) onto the road
    /// wheels rising under them, and rest on them: the pads stop them within what the first
    /// mode's kinetic energy at its fastest can press one pad, ½·m₁q̇₁² = ½·kδ² (m₁ = ρL/2, its
    /// modal mass: 231 kg at up to 1.8 m/s on the pads' 1.5 MN/m, 23 mm), where a run passing
    /// through the wheels would go on by its whole swing. At rest the runs hang clear of them.
    #[test]
    fn the_top_run_rests_on_the_road_wheels_it_meets() {
        let mut v = crate::presets::m113();
        v.engine = None;
        let ground = terrain::ProfileBuilder::new(v.track.gauge, 60.0, 0.01)
            .feature(terrain::Feature::HalfRound { radius: 0.2 }, terrain::Placement::both(20.0))
            .build()
            .unwrap();
        let pad = v.track;
        let mut sim = Simulation::new(v, ground, Manoeuvre::constant(8.0 / 3.6), Vec::new(), 1e-3).unwrap();
        let depth = |energy: f64| (2.0 * energy / pad.pad_stiffness).sqrt();
        let (mut deepest, mut at_rest, mut steps_resting): (f64, f64, usize) = (0.0, 0.0, 0);
        let mut stopping_depth: f64 = 0.0;
        {
            let (model, st, arms) = (&sim.model, &sim.state, &sim.arms);
            let (ends, _) = model.top_run_shapes(st, st.vel.x);
            for (k, run) in model.top_runs.iter().enumerate() {
                let Some(run) = run else { continue };
                for wheel in &run.wheels[..run.wheel_count] {
                    let arm = (arms.cos[wheel.index], arms.sin[wheel.index]);
                    at_rest = at_rest.max(depth(run.wheel_energy(&run.rest, &ends[k], wheel, arm, &pad)));
                }
            }
        }
        for _ in 0..20_000 {
            sim.step().unwrap();
            let (model, st, arms) = (&sim.model, &sim.state, &sim.arms);
            let (ends, _) = model.top_run_shapes(st, st.vel.x);
            let mut resting = false;
            for (k, run) in model.top_runs.iter().enumerate() {
                let Some(run) = run else { continue };
                let modal_mass = 0.5 * run.mass_per_length * run.length;
                let speed = st.top_qd[k][0].abs();
                stopping_depth = stopping_depth.max(speed * (modal_mass / pad.pad_stiffness).sqrt());
                for wheel in &run.wheels[..run.wheel_count] {
                    let arm = (arms.cos[wheel.index], arms.sin[wheel.index]);
                    let pressed = depth(run.wheel_energy(&st.top_q[k], &ends[k], wheel, arm, &pad));
                    deepest = deepest.max(pressed);
                    resting |= pressed > 0.0;
                }
            }
            steps_resting += resting as usize;
        }
        assert!(steps_resting > 20, "the runs met the wheels in {steps_resting} steps only");
        assert!(
            deepest < stopping_depth,
            "a wheel pressed {deepest} m into the run, past {stopping_depth} m"
        );
        assert_eq!(at_rest, 0.0, "the wheels reach the run hanging at rest");
    }
}
