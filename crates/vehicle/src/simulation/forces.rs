//! One force evaluation: everything acting on the hull and the road wheels at a state, and the
//! rates that follow ([`Model::evaluate`]). The parts' laws live with the parts (the road wheels'
//! stations, pads and belt on their lanes in `running_gear`, the hull wheels' contact in
//! `running_gear::idler`, the controllers in `drivetrain`, the loads in `loads`); here they are
//! gathered onto the hull's equations of motion.

use nalgebra::Vector3;
use numerics::lanes::Lanes;

use super::lanes::LaneWork;
use super::model::Model;
use super::state::{Rates, State};
use super::top_runs::HullFrame;
use crate::drivetrain::Drivetrain;
use crate::hull::{heading_and_pitch_tangent, rotation};
use crate::params::GRAVITY;
use crate::running_gear::ground_run::Wheels;
use crate::running_gear::road_wheels::{Arms, HullPose};
use crate::running_gear::top_run::TOP_RUN_MAX_MODES;
use crate::running_gear::track_contact::ContactSums;

/// No free top run: nothing added to the loops' length.
const NO_TOP_RUN_STRETCH: [(f64, f64); 2] = [(0.0, 0.0); 2];

/// [`Model::road_wheel_forces_lanes`] as [`LaneWork`].
pub(super) struct RoadWheelForces<'a> {
    model: &'a Model,
    hull: &'a HullPose,
    st: &'a State,
    arms: &'a mut Arms,
    /// m and m/s, what the top runs' shapes add to each loop's length, and its rate.
    top_run_stretch: &'a [(f64, f64); 2],
    out: &'a mut Rates,
}

impl LaneWork for RoadWheelForces<'_> {
    type Output = ([f64; 3], ContactSums<f64>);
    #[inline(always)]
    fn run<V: Lanes>(self, token: V::Token) -> Self::Output {
        self.model.road_wheel_forces_lanes::<V>(
            token,
            self.hull,
            self.st,
            self.arms,
            self.top_run_stretch,
            self.out,
        )
    }
}

impl Model {
    /// The road wheels' share of an evaluation: arm angles (into `arms`), wheel accelerations,
    /// suspension and pad forces (into `out`); returns the suspension's vertical force and moments
    /// about x and y on the hull, and the contact sums, summed over the wheels.
    #[inline(always)]
    pub(super) fn road_wheel_forces_lanes<V: Lanes>(
        &self,
        token: V::Token,
        hull: &HullPose,
        st: &State,
        arms: &mut Arms,
        top_run_stretch: &[(f64, f64); 2],
        out: &mut Rates,
    ) -> ([f64; 3], ContactSums<f64>) {
        let rw = &self.road_wheels;
        let pass = &mut out.wheel_pass;
        // first: it needs only the track's travel, and the belt waits for it
        let sags = self.belts.sags(hull.s);
        let checks = rw.arm_pass::<V>(token, hull, &st.wheel_z, &st.wheel_vz, arms, pass);
        out.arms_within_swing_limit = checks.within_swing_limit;
        if checks.on_grids {
            // every wheel on its envelope's cells, its cell found in the lanes
            rw.envelope_pass::<V>(
                token,
                &self.envelopes,
                pass,
                &mut out.ground_z,
                &mut out.ground_slope,
                &mut out.ground_dip,
            );
        } else {
            for (i, &s) in pass.s_wheel.iter().take(self.n()).enumerate() {
                ((out.ground_z[i], out.ground_slope[i]), (out.ground_dip[0][i], out.ground_dip[1][i])) =
                    self.wheel_ground_and_dip(i, s);
            }
        }
        let mut extra = *top_run_stretch;
        if let Some(run) = &self.ground_run {
            let wheels = Wheels { s: &pass.s_wheel, z: &st.wheel_z, vz: &st.wheel_vz, dip: &out.ground_dip };
            run.pass::<V>(token, &wheels, hull.v_fwd, &mut out.ground_run);
            for (e, bent) in extra.iter_mut().zip(out.ground_run.stretch) {
                *e = (e.0 + bent.0, e.1 + bent.1);
            }
        }
        // after the envelope look-ups, which do not need it: their loads wait on memory while the
        // belt's square roots and divisions run
        out.belt = self.belts.load::<V>(token, arms, pass, &sags, hull.v_fwd, &extra, &mut out.belt_pass);
        if let Some(run) = &self.ground_run {
            let tension = [out.belt[0].tension, out.belt[1].tension];
            run.loads::<V>(token, tension, &out.ground_dip[1], &mut out.ground_run);
        }
        rw.contact_pass::<V>(
            token,
            hull,
            &self.track,
            &st.wheel_z,
            &st.wheel_vz,
            &out.ground_z,
            &out.ground_slope,
            arms,
            &out.wheel_pass,
            (&out.ground_run.lift, &out.ground_run.push),
            &mut out.wheel_az,
            &mut out.ground_force,
        )
        .fold()
    }

    /// All forces and the resulting rates at `st`, with loads averaged over [t0, t1] (pointwise
    /// when t1 == t0). `arms` comes in with angles near the state's (the previous step's) and
    /// leaves with the state's own, solved from the arm constraint. No allocation.
    ///
    /// The arm solve needs no trigonometry: with ρ·(sin φ, cos φ) = (r31, r33), the constraint
    /// `−ℓ(r31 cos θ + r33 sin θ) = h` reads `sin(θ + φ) = −h/(ℓρ)`, whose root with
    /// cos(θ + φ) > 0 (the arm within ±1.2 rad of the hull's x axis) gives (cos θ, sin θ) by the
    /// angle-difference formulas and one square root. θ advances from the incoming angle by the
    /// small angle between the two (cos θ, sin θ), through a series for asin. Exact to rounding,
    /// as the inverse in [`Self::exact_arms`] (`tracked_arm_angles_match_the_exact_geometry`).
    #[inline]
    pub fn evaluate(&self, t0: f64, t1: f64, st: &State, arms: &mut Arms, out: &mut Rates) {
        self.evaluate_with(t0, t1, st, arms, out, true)
    }

    /// [`Self::evaluate`], optionally without the external loads (recoil, blast, engine), as for
    /// the static equilibrium and the modal analysis.
    pub fn evaluate_with(&self, t0: f64, t1: f64, st: &State, arms: &mut Arms, out: &mut Rates, loads: bool) {
        let r = rotation(&st.quat);
        out.overturned = self.overturned(&r);
        let w = r * st.omega;
        let ((ex, ey), pitch_tangent) = heading_and_pitch_tangent(&r);
        let v_fwd = st.vel.x * ex + st.vel.y * ey;
        let v_lat = st.vel.y * ex - st.vel.x * ey;
        let (r31, r33) = (r[(2, 0)], r[(2, 2)]);
        let inv_rho = 1.0 / (r31 * r31 + r33 * r33).sqrt();
        let hull = HullPose {
            r,
            z: st.pos.z,
            vz: st.vel.z,
            wx: w.x,
            wy: w.y,
            inv_rho,
            cos_phi: r33 * inv_rho,
            sin_phi: r31 * inv_rho,
            ex,
            ey,
            s: st.s,
            v_fwd,
        };
        // the free top runs' shapes, and the hull's accelerations they start from: the previous
        // evaluation's (none of it where there are none)
        let top_runs = self.has_top_runs.then(|| (self.top_run_shapes(st, v_fwd), (out.accel, out.alpha)));
        let top_run_stretch = top_runs.as_ref().map_or(&NO_TOP_RUN_STRETCH, |((_, stretch), _)| stretch);
        let (hull_force, mut contacts) =
            self.lanes.run(RoadWheelForces { model: self, hull: &hull, st, arms, top_run_stretch, out });
        let mut force = Vector3::new(0.0, 0.0, -self.hull_mass * GRAVITY + hull_force[0]);
        let mut moment = Vector3::new(hull_force[1], hull_force[2], 0.0);
        let pad = &self.track;

        for hw in &self.hull_wheels {
            if let Some(c) = hw.ground_contact(&hull, &self.envelopes, pad) {
                let (fc, p) = (c.force, c.point);
                force.z += fc;
                moment.x += p.y * fc;
                moment.y -= p.x * fc;
                contacts.add(fc, c.slope, [p.x, p.y, p.z], c.centre_z);
            }
        }

        // driving force FT tracking the commanded speed, within the grip of the tracks
        let drivetrain = &self.drivetrain;
        let v_cmd_dot = drivetrain.commanded_speed_rate(t0, t1, st.v_cmd);
        let normal_sum = contacts.normal;
        let grip = pad.traction_coefficient * normal_sum;
        let traction =
            Drivetrain::traction(self.horizontal_mass, v_cmd_dot, st.v_cmd, v_fwd, st.s_ref, st.s, grip);
        // max/min, not clamp: a NaN grip (a state already blowing up) must reach the divergence
        // check after the step, where clamp would panic on its bounds
        let side = (-pad.side_slip_damping * v_lat).max(-grip).min(grip);
        let mut ground = Vector3::new(0.0, 0.0, normal_sum);
        if self.ground_run.is_some() {
            // the ground's push up on the belt where it bends over it
            ground.z += out.ground_run.lift[..self.n()].iter().sum::<f64>();
        }
        // the belt's pushes along the path where it bends over the ground can act with no wheel
        // on it
        if normal_sum > 0.0 || self.ground_run.is_some() {
            let (f, m) = contacts.tangential(traction, side, (ex, ey), pitch_tangent);
            force += f;
            moment += m;
            ground += f;
            // steering: a yaw couple from differential thrust, which the tracks' grip bounds as it
            // does the thrust (one track pushing, the other pulling, half a gauge out)
            let couple = drivetrain.yaw_couple(self.inertia[(2, 2)], st.s, v_fwd, (ex, ey), w.z);
            let couple_grip = 0.5 * pad.gauge * grip;
            moment.z += couple.max(-couple_grip).min(couple_grip);
        }

        // hull-frame loads: their moments stay in the hull frame, where the moment is wanted
        let mut moment_hull = Vector3::zeros();
        // recoil, blast: pulses averaged over the step
        for p in self.pulses.iter().filter(|_| loads) {
            let weight = p.weight(t0, t1);
            if weight > 0.0 {
                force += r * (p.force * weight);
                moment_hull += p.moment * weight;
            }
        }
        if let Some(e) = self.engine.as_ref().filter(|_| loads) {
            let phase = e.phase.mean(t0, t1);
            // the force along the hull's z axis
            force += r.column(2) * (e.force * phase);
            moment_hull += e.moment_per_phase * phase;
        }

        // the polygon effect's pull along the path, which the ground run takes to the ground
        let along = out.belt[0].along_path + out.belt[1].along_path;
        force.x += along * ex;
        force.y += along * ey;
        ground.x += along * ex;
        ground.y += along * ey;

        let moment_body = r.transpose() * moment + moment_hull;
        let spin = self.inertia * st.omega;
        let gyroscopic = st.omega.cross(&spin);
        out.accel = force.component_mul(&self.inv_masses);
        out.alpha = self.inertia_inv * (moment_body - gyroscopic);
        if let Some(((top_ends, _), lagged)) = &top_runs {
            let hull = HullFrame { r: &r, heading: (ex, ey), v_fwd, omega: &st.omega };
            if loads {
                // the runs on the road wheels that rise to them (not in the static problems,
                // where the runs hang in their sag): through the arms on the hull, and along the
                // path, which the ground run takes to the ground
                let mut lift = [[0.0; TOP_RUN_MAX_MODES]; 2];
                let (on_hull, along) = self.top_runs_on_wheels(
                    st,
                    arms,
                    &out.wheel_pass,
                    top_ends,
                    v_fwd,
                    &mut out.wheel_az,
                    &mut lift,
                );
                let force = force + Vector3::new(along * ex, along * ey, on_hull[0]);
                let moment_body = moment_body + r.transpose() * Vector3::new(on_hull[1], on_hull[2], 0.0);
                // the top runs and the hull accelerate each other
                let solved = self.couple_top_runs(
                    st,
                    &hull,
                    *lagged,
                    (&force, &moment_body, &gyroscopic),
                    top_ends,
                    &lift,
                    out,
                );
                (out.accel, out.alpha) = (solved.0, solved.1);
                ground.x += (solved.2 + along) * ex;
                ground.y += (solved.2 + along) * ey;
            } else {
                // the static equilibrium and the modal analysis, without loads, leave the top
                // runs in their sag, where their weight's moment alone reaches the hull
                let weight = self.top_runs_weight_moment(st, &hull, top_ends);
                out.alpha = self.inertia_inv * (moment_body + weight - gyroscopic);
            }
        }
        out.ground_total = ground;
        out.s_dot = v_fwd;
        out.heading = (ex, ey);
        out.v_cmd_dot = v_cmd_dot;
        out.traction = traction;
    }
}

#[cfg(test)]
mod tests {
    use crate::manoeuvre::Manoeuvre;
    use crate::simulation::lanes::LaneBackend;
    use crate::simulation::test_runs::rough_run;
    use crate::simulation::Simulation;

    /// The incremental (trigonometry-free) arm tracking stays on the exact inverse of the arm
    /// geometry over rough ground.
    #[test]
    fn tracked_arm_angles_match_the_exact_geometry() {
        let mut sim = rough_run(crate::presets::mbt(), LaneBackend::fastest());
        let mut worst: f64 = 0.0;
        for _ in 0..3000 {
            sim.step().unwrap();
            let exact = sim.model.exact_arms(&sim.state);
            for i in 0..sim.wheel_count() {
                worst = worst.max((exact.theta[i] - sim.arms.theta[i]).abs());
                worst = worst.max((exact.cos[i] - sim.arms.cos[i]).abs());
            }
        }
        assert!(worst < 1e-12, "arm angle error {worst} rad");
    }

    /// The ground (rolling envelope and shoe-joint dip) the lanes gather and evaluate is the scalar
    /// look-up's, bit for bit,
    /// wheel by wheel, on two different track lines (so a wheel reading the other line's ground,
    /// or another wheel's cell, shows), on every backend; at the start, where the rear wheels stand
    /// before the profile's first sample, the scalar path serves the whole evaluation.
    #[test]
    fn lane_envelope_ground_is_the_scalar_look_up() {
        let vehicle = crate::presets::mbt();
        let line = |phase: f64| {
            let z =
                (0..4000).map(|i| 0.08 * (i as f64 * 0.085 + phase).sin() + 0.01 * (i as f64 * 0.9).cos());
            terrain::TrackProfile::new(0.0, 0.05, z.collect())
        };
        let ground = terrain::Profile { gauge: vehicle.track.gauge, left: line(0.0), right: line(1.3) };
        for lanes in LaneBackend::all() {
            let mut sim =
                Simulation::new(vehicle.clone(), ground.clone(), Manoeuvre::constant(10.0), Vec::new(), 1e-3)
                    .unwrap();
            sim.model.lanes = lanes;
            let n = sim.wheel_count();
            let mut on_grids = 0;
            for step in 0..1500 {
                sim.step().unwrap();
                let s_wheel = &sim.rates.wheel_pass.s_wheel;
                on_grids += usize::from(s_wheel[..n].iter().all(|&s| s >= 0.0));
                for (i, &s) in s_wheel[..n].iter().enumerate() {
                    let (z, slope) = sim.model.wheel_ground(i, s);
                    let lane = (sim.rates.ground_z[i], sim.rates.ground_slope[i]);
                    assert_eq!(lane.0.to_bits(), z.to_bits(), "{lanes:?} step {step} wheel {i}");
                    assert_eq!(lane.1.to_bits(), slope.to_bits(), "{lanes:?} step {step} wheel {i}");
                }
            }
            assert!(on_grids > 1000 && on_grids < 1500, "{on_grids} evaluations on the grids");
        }
    }
}
