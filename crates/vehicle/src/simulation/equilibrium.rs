//! The static equilibrium a run starts from (Newton on the model's own force evaluation, with
//! Levenberg–Marquardt where Newton stalls), the belts' rest length fitted so the tensioner holds
//! its preload at rest on level ground, and the static stability angles that equilibrium sets.

use nalgebra::Vector3;

use super::model::Model;
use super::settings::StepSettings;
use super::state::{Rates, State};
use crate::error::VehicleError;
use crate::hull::{euler_zyx, quaternion_from_euler, rotation};
use crate::manoeuvre::Manoeuvre;
use crate::params::{VehicleParams, GRAVITY, MAX_STATIONS_PER_SIDE, MAX_WHEELS};
use crate::running_gear::road_wheels::Arms;
use crate::running_gear::top_run::TOP_RUN_MAX_MODES;

/// Rounds of the static equilibrium and the top runs' sag on each other.
const TOP_RUN_SETTLING_ROUNDS: usize = 6;

/// Sweeps of the SVD that fits the plane under the wheels (a few wheels by three unknowns
/// converges in tens).
const SVD_ITERATIONS: usize = 1000;

/// Each belt's rest length (m, its offset from the loop's length) at rest on level ground with
/// smooth shoes, where the tensioner holds its preload: what a model of the vehicle on any course
/// takes as its belts' rest. It depends on the vehicle and the step settings alone, so it can be
/// found before the course is made, or beside it ([`crate::Simulation::with_settings_at_rest`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeltsAtRest {
    rest_offsets: [f64; 2],
}

impl BeltsAtRest {
    /// The level stance found, the loop measured, and again, until the loop stands still (the
    /// stance depends on the tension a little, through the pads).
    pub fn on_level_ground(vehicle: &VehicleParams, settings: &StepSettings) -> Result<Self, VehicleError> {
        let flat = terrain::Profile::flat(vehicle.track.gauge, 20.0);
        let smooth = StepSettings { shoe_excitation: false, ..*settings };
        let mut level = Model::new(vehicle, flat, Manoeuvre::constant(0.0), &[], &smooth)?;
        for _ in 0..6 {
            let (_, arms) = level.equilibrium()?;
            let mut moved: f64 = 0.0;
            for belt in &mut level.belts.sides {
                let wheels = belt.first_wheel..belt.first_wheel + belt.wheels;
                let mut gradient = [0.0; MAX_STATIONS_PER_SIDE];
                let (stretch, _) =
                    belt.stretch(&arms.cos[wheels.clone()], &arms.sin[wheels], [0.0; 2], &mut gradient);
                belt.rest_offset += stretch;
                moved = moved.max(stretch.abs());
            }
            if moved < 1e-12 {
                break;
            }
        }
        Ok(Self { rest_offsets: level.belts.sides.each_ref().map(|belt| belt.rest_offset) })
    }
}

impl Model {
    /// Sets the static stability angles from the equilibrium `st` (with `rates` evaluated there):
    /// the centre of mass `h` above the mean ground under the road wheels, tilted by atan(½ gauge / h)
    /// in roll or atan(lever / h) in pitch (lever: the centre of mass to the nearer of the front
    /// and rear hull wheels) it stands over the track's edge, beyond which the vehicle falls over.
    pub(super) fn set_stability_angles(&mut self, st: &State, rates: &Rates) {
        let n = self.n();
        let ground = rates.ground_z[..n].iter().sum::<f64>() / n as f64;
        let h = (st.pos.z - ground).max(1e-3);
        let (front, rear) = (self.hull_wheels[0].point.x, self.hull_wheels[2].point.x);
        let lever = front.abs().min(rear.abs()).max(1e-3);
        self.stability = [(0.5 * self.track.gauge / h).atan(), (lever / h).atan()];
        self.sin_stability = self.stability.map(f64::sin);
    }

    /// Sets each belt's rest length to the one it has at rest on level ground ([`BeltsAtRest`]).
    pub(super) fn set_belts_at_rest(&mut self, at_rest: &BeltsAtRest) {
        for (belt, rest_offset) in self.belts.sides.iter_mut().zip(at_rest.rest_offsets) {
            belt.rest_offset = rest_offset;
        }
    }

    /// Puts each free top run of `st` in its static sag under the hull's attitude and the belt's
    /// tension there (which the sag's own stretch moves a little: a few rounds).
    fn settle_top_runs(&self, st: &mut State, arms: &mut Arms) {
        if !self.has_top_runs {
            return;
        }
        let r = rotation(&st.quat);
        // at rest the hull's specific force is gravity's reaction
        let at_rest = r.transpose() * Vector3::new(0.0, 0.0, GRAVITY);
        for _ in 0..4 {
            let mut rates = Rates::default();
            self.evaluate_with(0.0, 0.0, st, arms, &mut rates, false);
            for (k, run) in self.top_runs.iter().enumerate() {
                if let Some(run) = run {
                    let specific = at_rest.x * run.normal.0 + at_rest.z * run.normal.1;
                    st.top_q[k] = run.static_sag(rates.belt[k].tension, specific);
                }
            }
        }
    }

    /// The static equilibrium at s = 0 (hull height, roll, pitch, wheel heights), moving at the
    /// profile's initial speed. With the shoes' joint dips (whose V at each joint is a kink Newton's
    /// method can stall on) it is found first on the smooth track, then from there with the dips;
    /// where that second solve stalls (a wheel on the edge of lift-off over a joint), the run
    /// starts from the smooth track's equilibrium, off by at most a dip's depth (< 1 mm) at a wheel.
    ///
    /// A free top run hangs in its static sag, which its stretch of the loop and so the tension
    /// depend on: the equilibrium is found again with the sag of the one before until they agree.
    pub fn equilibrium(&self) -> Result<(State, Arms), VehicleError> {
        let mut sag = self.top_runs_at_rest();
        let mut found = self.equilibrium_sagged(&sag)?;
        if !self.has_top_runs {
            return Ok(found);
        }
        for _ in 0..TOP_RUN_SETTLING_ROUNDS {
            let (mut st, mut arms) = found;
            self.settle_top_runs(&mut st, &mut arms);
            let moved = (0..2)
                .flat_map(|k| (0..TOP_RUN_MAX_MODES).map(move |m| (k, m)))
                .map(|(k, m)| (st.top_q[k][m] - sag[k][m]).abs())
                .fold(0.0, f64::max);
            sag = st.top_q;
            found = self.equilibrium_sagged(&sag)?;
            if moved < 1e-12 {
                break;
            }
        }
        Ok(found)
    }

    /// [`Self::equilibrium`] with the top runs hanging in the sag `sag`. At a standing start the
    /// drive holds the vehicle where it was placed (on a step, a slope, its wheels in shoe joints),
    /// where its grip can; moving off it does not: what pushes the hull along the path at s = 0
    /// (the ground's slope under each wheel, the shoe joints, the belt bent over the ground)
    /// changes within a few milliseconds' travel, and holding that instant's value would leave the
    /// speed controller a lead to work off over its first seconds, as much a start transient as
    /// the push it balanced.
    fn equilibrium_sagged(&self, sag: &[[f64; TOP_RUN_MAX_MODES]; 2]) -> Result<(State, Arms), VehicleError> {
        let standing = self.drivetrain.manoeuvre.speed.at(0.0) == 0.0;
        if standing {
            if let Ok(held) = self.equilibrium_sagged_held(sag, true) {
                return Ok(held);
            }
        }
        self.equilibrium_sagged_held(sag, false)
    }

    /// [`Self::equilibrium_sagged`], with the drive holding the balance along the path (`held`)
    /// or not.
    fn equilibrium_sagged_held(
        &self,
        sag: &[[f64; TOP_RUN_MAX_MODES]; 2],
        held: bool,
    ) -> Result<(State, Arms), VehicleError> {
        if !self.road_wheels.has_joint_dips() {
            return self.equilibrium_from(None, sag, held);
        }
        let mut smooth = self.clone();
        smooth.road_wheels.drop_joint_dips();
        let (start, arms) = smooth.equilibrium_from(None, sag, held)?;
        Ok(self.equilibrium_from(Some(&start), sag, held).unwrap_or((start, arms)))
    }

    /// [`Self::equilibrium_sagged_held`] from the hull pose and wheel heights of `start`, or from
    /// the ground's plane under the wheels.
    ///
    /// Held, the drive's force balances what pushes the hull along the path (a slope, the belt
    /// bent over an obstacle, the shoe joints under the wheels): its one more unknown is the lead
    /// of the reference distance over the hull's, `s_ref − s`, at which the speed controller's
    /// position term gives that force, at the tracks' contacts as any drive force, so its moment
    /// about the pitch axis is in the balance too. The run starts with that lead (none, not
    /// held).
    fn equilibrium_from(
        &self,
        start: Option<&State>,
        sag: &[[f64; TOP_RUN_MAX_MODES]; 2],
        held: bool,
    ) -> Result<(State, Arms), VehicleError> {
        let n = self.n();
        // the unknowns: hull height, roll, pitch, the wheels' heights and, held, the lead
        let unknowns = 3 + n + usize::from(held);
        let v0 = self.drivetrain.manoeuvre.speed.at(0.0);
        // guess: hull on the least-squares plane through the ground under the nominal wheels
        let mut rows = Vec::with_capacity(n);
        let mut pen = Vec::with_capacity(n);
        for (i, w) in self.wheels.iter().enumerate() {
            let c = w.static_centre();
            let (zg, _) = self.wheel_ground(i, c.x);
            rows.push((c, zg));
            let load = self.hull_mass * GRAVITY / n as f64 + w.unsprung_mass * GRAVITY;
            pen.push(load / self.track.pad_stiffness);
        }
        let a = nalgebra::DMatrix::from_fn(n, 3, |i, j| [1.0, rows[i].0.x, rows[i].0.y][j]);
        let b = nalgebra::DVector::from_fn(n, |i, _| rows[i].1);
        if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
            return Err(VehicleError::NoEquilibrium {
                reason: "the wheels' positions or the ground under them are not finite".into(),
            });
        }
        // nalgebra's SVD without an iteration cap never returns on some ill-scaled matrices
        let plane = a
            .clone()
            .try_svd(true, true, f64::EPSILON, SVD_ITERATIONS)
            .ok_or_else(|| VehicleError::NoEquilibrium {
                reason: "the plane under the wheels did not converge (an ill-scaled geometry)".into(),
            })?
            .solve(&b, 1e-12)
            .map_err(|e| VehicleError::NoEquilibrium { reason: e.to_string() })?;
        let (roll0, pitch0) = (plane[2].atan(), -plane[1].atan());
        let mut u = nalgebra::DVector::<f64>::zeros(unknowns);
        let mut z0 = 0.0;
        for i in 0..n {
            let radius = self.wheels[i].rolling_radius;
            z0 += (rows[i].1 + radius - pen[i] - rows[i].0.z) / n as f64;
            u[3 + i] = rows[i].1 + radius - pen[i];
        }
        u[0] = z0;
        u[1] = roll0;
        u[2] = pitch0;
        if let Some(start) = start {
            let (roll, pitch, _) = euler_zyx(&rotation(&start.quat));
            u[0] = start.pos.z;
            u[1] = roll;
            u[2] = pitch;
            for i in 0..n {
                u[3 + i] = start.wheel_z[i];
            }
            if held {
                u[3 + n] = start.s_ref - start.s;
            }
        }
        let build = |u: &nalgebra::DVector<f64>| {
            let mut st = State {
                pos: Vector3::new(0.0, 0.0, u[0]),
                quat: quaternion_from_euler(u[1], u[2], 0.0),
                vel: Vector3::new(v0, 0.0, 0.0),
                omega: Vector3::zeros(),
                wheel_z: [0.0; MAX_WHEELS],
                wheel_vz: [0.0; MAX_WHEELS],
                s: 0.0,
                s_ref: if held { u[3 + n] } else { 0.0 },
                v_cmd: v0,
                top_q: *sag,
                top_qd: [[0.0; TOP_RUN_MAX_MODES]; 2],
            };
            for i in 0..n {
                st.wheel_z[i] = u[3 + i];
            }
            st
        };
        let residual = |u: &nalgebra::DVector<f64>| {
            let st = build(u);
            let mut arms = self.exact_arms(&st);
            let mut rates = Rates::default();
            self.evaluate_with(0.0, 0.0, &st, &mut arms, &mut rates, false);
            let mut f = nalgebra::DVector::<f64>::zeros(unknowns);
            f[0] = rates.accel.z;
            f[1] = rates.alpha.x;
            f[2] = rates.alpha.y;
            for i in 0..n {
                f[3 + i] = rates.wheel_az[i];
            }
            if held {
                // the hull's heading is the world's x at zero yaw
                f[3 + n] = rates.accel.x;
            }
            f
        };
        let mut f = residual(&u);
        for _ in 0..100 {
            if f.amax() < 1e-10 {
                break;
            }
            let h = 1e-7;
            let mut jac = nalgebra::DMatrix::<f64>::zeros(unknowns, unknowns);
            for j in 0..unknowns {
                let mut up = u.clone();
                up[j] += h;
                let mut um = u.clone();
                um[j] -= h;
                let col = (residual(&up) - residual(&um)) / (2.0 * h);
                jac.set_column(j, &col);
            }
            let norm = f.norm();
            // Newton's step, backtracked: contact kinks (lift-off) can make the full step overshoot
            let mut improved = false;
            if let Some(step) = jac.clone().lu().solve(&(-&f)) {
                let mut scale = (0.05 / step.amax()).min(1.0);
                while scale >= 1e-6 {
                    let trial = &u + &step * scale;
                    let ft = residual(&trial);
                    if ft.norm() < norm {
                        (u, f, improved) = (trial, ft, true);
                        break;
                    }
                    scale *= 0.5;
                }
            }
            if !improved {
                // where Newton's direction does not descend (a wheel on the edge of lift-off, the
                // kink at a shoe joint), Levenberg–Marquardt's damped steps do
                let jt = jac.transpose();
                let normal = &jt * &jac;
                let gradient = &jt * &f;
                let mut damping = 1e-6 * normal.diagonal().amax();
                for _ in 0..40 {
                    let mut damped = normal.clone();
                    for k in 0..damped.nrows() {
                        damped[(k, k)] += damping * (1.0 + normal[(k, k)]);
                    }
                    if let Some(step) = damped.lu().solve(&(-&gradient)) {
                        let trial = &u + &step;
                        let ft = residual(&trial);
                        if ft.norm() < norm {
                            (u, f, improved) = (trial, ft, true);
                            break;
                        }
                    }
                    damping *= 10.0;
                }
            }
            if !improved {
                break;
            }
        }
        if f.amax() > 1e-6 {
            return Err(VehicleError::NoEquilibrium {
                reason: format!("Newton iteration did not converge (residual {:.3e} m/s²)", f.amax()),
            });
        }
        let st = build(&u);
        let arms = self.exact_arms(&st);
        Ok((st, arms))
    }
}
