//! The model's mechanical energy (kinetic, gravitational, torsion bars, stops, pads, belts, the
//! free top runs' vibration and their pads on the road wheels): a
//! diagnostic for the integration, constant with dampers and driving forces off.

use nalgebra::Vector3;

use super::model::Model;
use super::state::State;
use crate::hull::{heading, rotation};
use crate::params::{GRAVITY, MAX_STATIONS_PER_SIDE, MAX_WHEELS};
use crate::running_gear::ground_run::SpanEnd;
use crate::running_gear::road_wheels::Arms;

impl Model {
    /// J, mechanical energy: kinetic, gravitational, torsion bars, stops, pads.
    pub fn energy(&self, st: &State, arms: &Arms) -> f64 {
        let r = rotation(&st.quat);
        let mut e = 0.5 * self.horizontal_mass * (st.vel.x.powi(2) + st.vel.y.powi(2))
            + 0.5 * self.hull_mass * st.vel.z.powi(2)
            + 0.5 * st.omega.dot(&(self.inertia * st.omega))
            + self.hull_mass * GRAVITY * st.pos.z;
        let (ex, ey) = heading(&r);
        let mut ends = [SpanEnd { s: 0.0, z: 0.0, vz: 0.0, dip: 0.0, dip_slope: 0.0 }; MAX_WHEELS];
        for (i, w) in self.wheels.iter().enumerate() {
            let sp = &w.station;
            let m = w.unsprung_mass;
            e += 0.5 * m * st.wheel_vz[i].powi(2) + m * GRAVITY * st.wheel_z[i];
            e += sp.elastic_energy(arms.theta[i], w.theta_free);
            let l = sp.arm_length;
            let rw = r * Vector3::new(w.pivot.x - l * arms.cos[i], w.pivot.y, w.pivot.z - l * arms.sin[i]);
            let s = st.s + rw.x * ex + rw.y * ey;
            let ((zg, _), (dip, dip_slope)) = self.wheel_ground_and_dip(i, s);
            ends[i] = SpanEnd { s, z: st.wheel_z[i], vz: st.wheel_vz[i], dip, dip_slope };
            let pen = w.rolling_radius - (st.wheel_z[i] - zg);
            if pen > 0.0 {
                e += 0.5 * self.track.pad_stiffness * pen * pen;
            }
        }
        for hw in &self.hull_wheels {
            if let Some(pads) = hw.pad_energy(&r, st.pos.z, st.s, (ex, ey), &self.envelopes, &self.track) {
                e += pads;
            }
        }
        let v_fwd = st.vel.x * ex + st.vel.y * ey;
        let gravity = r.transpose() * Vector3::new(0.0, 0.0, -GRAVITY);
        let hull_velocity = r.transpose() * st.vel;
        let (top_ends, top_run_stretch) = self.top_run_shapes(st, v_fwd);
        let bent = self.ground_run.as_ref().map_or([0.0; 2], |run| run.stretch(&ends[..self.n()]));
        for (k, belt) in self.belts.sides.iter().enumerate() {
            let cos = &arms.cos[belt.first_wheel..belt.first_wheel + belt.wheels];
            let sin = &arms.sin[belt.first_wheel..belt.first_wheel + belt.wheels];
            let mut gradient = [0.0; MAX_STATIONS_PER_SIDE];
            let sags = belt.polygon.map_or([(0.0, 0.0); 2], |p| p.departure_sag(st.s));
            let mut stretch = belt.stretch(cos, sin, [sags[0].0, sags[1].0], &mut gradient).0 + bent[k];
            if let Some(run) = &self.top_runs[k] {
                let ends = top_ends[k];
                stretch += top_run_stretch[k].0;
                let n = Vector3::new(run.normal.0, 0.0, run.normal.1);
                let start = Vector3::new(run.start.0, run.y, run.start.1);
                let along = Vector3::new(run.direction.0, 0.0, run.direction.1);
                // the hull's velocity at a point of the run, against a direction
                let normal_velocity_of =
                    |d: &Vector3<f64>, p: Vector3<f64>| (hull_velocity + st.omega.cross(&p)).dot(d);
                let ends_velocity =
                    (normal_velocity_of(&n, start), normal_velocity_of(&n, start + along * run.length));
                let turning = st.omega.cross(&n);
                let frame_turning =
                    (normal_velocity_of(&turning, start), st.omega.cross(&along).dot(&turning));
                e += run.energy(
                    &st.top_q[k],
                    &st.top_qd[k],
                    &ends,
                    v_fwd,
                    ends_velocity,
                    gravity.dot(&n),
                    frame_turning,
                );
                for wheel in &run.wheels[..run.wheel_count] {
                    let arm = (arms.cos[wheel.index], arms.sin[wheel.index]);
                    e += run.wheel_energy(&st.top_q[k], &ends, wheel, arm, &self.track);
                }
            }
            e += belt.energy(stretch);
        }
        e
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::SVector;
    use numerics::ode::OdeSystem;

    use super::super::reference::Reference;
    use super::super::state::{State, STATE_LEN};
    use super::super::{Simulation, StepSettings};
    use crate::manoeuvre::Manoeuvre;
    use crate::presets;

    /// With every damper off and no grip, each force is the gradient of an energy, so along the
    /// model's own equations (the reference integrator's right-hand side, exact arm geometry) the
    /// mechanical energy does not change: dE/dt = ∇E·ẏ = 0 at every instant, whatever any
    /// integrator does with it. Checked by central differences of [`Model::energy`] along ẏ at
    /// every millisecond of each preset coasting over half-rounds under its left track, which load
    /// the wheels along the path at a lateral lever and pitch and roll the hull (belt, shoes, the
    /// hull wheels' pads, and the `m113`'s free top runs in play): |dE/dt| averages below 1e-7 of
    /// the largest rate at which the hull's and wheels' kinetic energy changes there (0.015 W
    /// against 0.6 to 1.4 MW), and stays below 1e-5 of it at the worst instant, where a difference
    /// straddles a kink of an envelope or a shoe joint's dip (1.3 W). A force no energy accounts
    /// for, or an energy no force follows, gives dE/dt of the order of the power it carries: a
    /// yaw moment of the slope loads, which no energy accounts for when the track lines turn with
    /// the heading, averaged 176 W here (2.6 kW at worst) on the `mbt`, and the top runs'
    /// displaced mass carried without its lever 0.9 W (24 W) on the `m113`. The ground run's bend
    /// over the half-rounds between the wheels is in play (`running_gear/ground_run.rs`); its
    /// shoes held on the ground under loaded wheels, a wheel lifted by the belt only as far as its
    /// pad lets go, and its push along the path taken at the centre of mass would give 2.2 kW
    /// averaged on the `mbt`.
    #[test]
    fn the_energy_does_not_change_along_the_equations_of_motion() {
        for preset in [presets::mbt(), presets::m113()] {
            energy_rate_over_one_sided_half_rounds(preset.without_dissipation());
        }
    }

    fn energy_rate_over_one_sided_half_rounds(v: crate::params::VehicleParams) {
        let mut course = terrain::ProfileBuilder::new(v.track.gauge, 40.0, 0.01);
        for at in [8.0, 11.0] {
            course =
                course.feature(terrain::Feature::HalfRound { radius: 0.1 }, terrain::Placement::left(at));
        }
        let dt = 1e-4;
        let name = v.name.clone();
        let settings = StepSettings::new(dt);
        let mut sim = Simulation::with_settings(
            v,
            course.build().unwrap(),
            Manoeuvre::constant(4.0),
            Vec::new(),
            settings,
        )
        .unwrap();
        let (mut worst_rate, mut kinetic_rate): (f64, f64) = (0.0, 0.0);
        let (steps, every) = (40_000, 10);
        let mut mean_abs = 0.0;
        for step in 1..=steps {
            sim.step().unwrap();
            if step % every != 0 {
                continue;
            }
            let t = sim.time();
            let system = Reference { model: &sim.model, step: (t, t), start: &sim.rates };
            let y = sim.state.as_vector();
            let rate = system.derivative(t, &y);
            let energy = |y: &SVector<f64, STATE_LEN>| {
                let st = State::from_vector(y);
                sim.model.energy(&st, &sim.model.exact_arms(&st))
            };
            // s along ẏ: short beside every motion here, long enough that the energy's rounding
            // over the difference stays below the averages above
            let eps = 1e-6;
            let de_dt = (energy(&(y + rate * eps)) - energy(&(y - rate * eps))) / (2.0 * eps);
            mean_abs += de_dt.abs() * every as f64 / steps as f64;
            worst_rate = worst_rate.max(de_dt.abs());
            // the power into the hull's and wheels' motion, the energy flow dE/dt must balance
            let st = &sim.state;
            let m = &sim.model;
            let hull = m.horizontal_mass * (st.vel.x * rate[7] + st.vel.y * rate[8])
                + m.hull_mass * st.vel.z * rate[9]
                + st.omega.dot(&(m.inertia * nalgebra::Vector3::new(rate[10], rate[11], rate[12])));
            let wheels: f64 = (0..m.n())
                .map(|i| {
                    m.wheels[i].unsprung_mass * st.wheel_vz[i] * rate[13 + crate::params::MAX_WHEELS + i]
                })
                .sum();
            kinetic_rate = kinetic_rate.max((hull + wheels).abs());
        }
        assert!(kinetic_rate > 1e3, "{name}: the half-rounds moved the hull little: {kinetic_rate} W");
        assert!(
            mean_abs < 1e-7 * kinetic_rate,
            "{name}: |dE/dt| averaged {mean_abs} W, with the kinetic energy changing at up to {kinetic_rate} W"
        );
        assert!(
            worst_rate < 1e-5 * kinetic_rate,
            "{name}: dE/dt reached {worst_rate} W, with the kinetic energy changing at up to {kinetic_rate} W"
        );
    }
}
