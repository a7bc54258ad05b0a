//! The model's mechanical energy (kinetic, gravitational, torsion bars, stops, pads, belts, the
//! free top runs' vibration and their pads on the road wheels): a
//! diagnostic for the integration, constant with dampers and driving forces off.

use nalgebra::Vector3;

use super::model::Model;
use super::state::State;
use crate::hull::{heading, rotation};
use crate::params::{GRAVITY, MAX_STATIONS_PER_SIDE};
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
        for (i, w) in self.wheels.iter().enumerate() {
            let sp = &w.station;
            let m = w.unsprung_mass;
            e += 0.5 * m * st.wheel_vz[i].powi(2) + m * GRAVITY * st.wheel_z[i];
            e += sp.elastic_energy(arms.theta[i], w.theta_free);
            let l = sp.arm_length;
            let rw = r * Vector3::new(w.pivot.x - l * arms.cos[i], w.pivot.y, w.pivot.z - l * arms.sin[i]);
            let (zg, _) = self.wheel_ground(i, st.s + rw.x * ex + rw.y * ey);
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
        for (k, belt) in self.belts.sides.iter().enumerate() {
            let cos = &arms.cos[belt.first_wheel..belt.first_wheel + belt.wheels];
            let sin = &arms.sin[belt.first_wheel..belt.first_wheel + belt.wheels];
            let mut gradient = [0.0; MAX_STATIONS_PER_SIDE];
            let sags = belt.polygon.map_or([(0.0, 0.0); 2], |p| p.departure_sag(st.s));
            let mut stretch = belt.stretch(cos, sin, [sags[0].0, sags[1].0], &mut gradient).0;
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
