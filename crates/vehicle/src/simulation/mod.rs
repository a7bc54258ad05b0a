//! The simulation loop: a run built, started in static equilibrium, and stepped.
//!
//! Generalised coordinates: the hull's centre of mass (world frame), its attitude (unit
//! quaternion), the world height of each road-wheel centre, and the path distance `s`. The wheel's
//! horizontal position follows its trailing arm; the arm angle θ is the one that puts the wheel
//! centre at its height, `z_w = z_hull + [R·(pivot + ℓ(−cos θ, 0, −sin θ))]_z`, so the
//! suspension acts as a vertical force pair `τ(θ, θ')/(∂z_w/∂θ)` between wheel and hull at the
//! wheel centre, exactly the virtual work of the arm torque τ. The kinetic energy
//! `½(m_h + Σm_u)(vx² + vy²) + ½m_h·vz² + ½ωᵀIω + ½Σm_u·z_w'²` has a constant mass matrix, and
//! all elastic forces derive from potentials, so with dampers off the model conserves energy
//! exactly (see `tests/physics.rs`). Unsprung masses ride horizontally with the hull.
//!
//! Integration: semi-implicit (symplectic) Euler, one force evaluation per step: velocities from
//! the accelerations at the start of the step, then positions from the new velocities, the
//! attitude by the exact exponential of ω·dt. Arm angles are tracked incrementally (Newton on the
//! arm constraint from the previous angle, no trigonometry), and loads are averaged over each step
//! so impulses are exact. The road wheels' share of an evaluation runs lane-wise on all wheels at
//! once (`running_gear::road_wheels`) on a `numerics::lanes` backend: AVX where the processor has
//! it, SSE2 on any other x86-64, plain arrays elsewhere, all with the same bits.
//! [`Integrator::Rk4`] (four evaluations, exact arm geometry) is the reference of the step-size
//! study (docs/step-size-study.md).
//!
//! The parts, each in its file: `settings` (how a run is stepped, [`StepSettings`]), `state` (what
//! a step advances and what an evaluation produces), `model` (the immutable physics of a run and
//! its building), `forces` (one force evaluation), `lanes` (the instruction sets the road-wheel
//! passes run on), `equilibrium` (the static start, the belts' rest length, the stability
//! angles), `reference` (the model as an ODE for [`Integrator::Rk4`]), `checks` (what ends a
//! run), `energy`, `sample` (what a run reports), `top_runs` (the free top runs and the hull
//! accelerating each other). The force laws live with the physical parts:
//! `crate::running_gear` (stations, pads, belt, tensioner, shoes, the idler's and sprocket's
//! contact), `crate::drivetrain` (the speed and steering controllers), `crate::loads`.

mod checks;
mod energy;
mod equilibrium;
mod forces;
mod lanes;
mod model;
mod reference;
mod sample;
mod settings;
mod state;
#[cfg(test)]
mod test_runs;
mod top_runs;

use crate::driver::{DriverInput, RELOAD_TIME};
use crate::error::VehicleError;
use crate::hull::{rotate_by_body_vector, rotation};
use crate::manoeuvre::{Event, Manoeuvre};
use crate::params::VehicleParams;
use crate::running_gear::road_wheels::Arms;
use lanes::AdvanceWheels;
pub(crate) use model::Model;
use reference::Reference;
pub(crate) use state::{Rates, State};

pub use crate::drivetrain::{HEADING_GAIN, POSITION_GAIN, SPEED_GAIN, YAW_RATE_GAIN};
pub use equilibrium::BeltsAtRest;
pub use sample::{Sample, WheelSample};
pub use settings::{Integrator, StepSettings, MAX_STEP, MIN_STEP};

/// A ride simulation: a vehicle driving a manoeuvre over a terrain, stepped at a fixed `dt`.
///
/// Starts in static equilibrium at s = 0 (moving at the speed profile's initial speed; from rest,
/// held along the path by the drive, so a vehicle placed on a slope or a step stays there). Each
/// [`step`](Self::step) advances `dt`; [`sample`](Self::sample) and [`wheel`](Self::wheel) read the
/// state after it. Memory is fixed at construction: stepping allocates nothing.
#[derive(Debug, Clone)]
pub struct Simulation {
    model: Model,
    state: State,
    arms: Arms,
    rates: Rates,
    steps: u64,
    /// How it is stepped ([`Self::with_integrator`] may change the scheme mid-run).
    settings: StepSettings,
    /// s, time of the last shot [`Self::fire`] fired.
    last_shot: Option<f64>,
}

impl Simulation {
    /// Builds the run and finds the static equilibrium at s = 0, stepped at `dt` (s; 1e-3 is the
    /// default the accuracy study supports) with the other [`StepSettings`] at their defaults.
    pub fn new(
        vehicle: VehicleParams,
        terrain: terrain::Profile,
        manoeuvre: Manoeuvre,
        events: Vec<Event>,
        dt: f64,
    ) -> Result<Simulation, VehicleError> {
        Self::with_settings(vehicle, terrain, manoeuvre, events, StepSettings::new(dt))
    }

    /// [`Self::new`] stepped as `settings` say.
    pub fn with_settings(
        vehicle: VehicleParams,
        terrain: terrain::Profile,
        manoeuvre: Manoeuvre,
        events: Vec<Event>,
        settings: StepSettings,
    ) -> Result<Simulation, VehicleError> {
        Self::with_settings_at_rest(vehicle, terrain, manoeuvre, events, settings, None)
    }

    /// [`Self::with_settings`] with the belts' rest on level ground already found, when `at_rest`
    /// is given: [`BeltsAtRest::on_level_ground`] of the same vehicle and settings, found while the
    /// course was being made (its error, if it had one, comes where finding it here would have).
    pub fn with_settings_at_rest(
        vehicle: VehicleParams,
        terrain: terrain::Profile,
        manoeuvre: Manoeuvre,
        events: Vec<Event>,
        settings: StepSettings,
        at_rest: Option<Result<BeltsAtRest, VehicleError>>,
    ) -> Result<Simulation, VehicleError> {
        settings.check_step()?;
        let dt = settings.dt;
        let mut model = Model::new(&vehicle, terrain, manoeuvre, &events, &settings)?;
        let at_rest = match at_rest {
            Some(found) => found?,
            None => BeltsAtRest::on_level_ground(&vehicle, &settings)?,
        };
        model.set_belts_at_rest(&at_rest);
        let (state, mut arms) = model.equilibrium()?;
        model.road_wheels.set_equilibrium_angles(&arms.theta);
        let mut rates = Rates::default();
        model.evaluate(0.0, dt, &state, &mut arms, &mut rates);
        model.set_stability_angles(&state, &rates);
        Ok(Simulation { model, state, arms, rates, steps: 0, settings, last_shot: None })
    }

    /// Drives by `input` from now on, in place of the manoeuvre's speed profile and path (the
    /// manoeuvre's acceleration and deceleration limits still apply; see [`crate::driver`]).
    /// Takes effect on the next step.
    pub fn set_driver(&mut self, input: DriverInput) -> Result<(), VehicleError> {
        input.validate()?;
        if self.model.drivetrain.driver != Some(input) {
            self.model.drivetrain.driver = Some(input);
            self.reevaluate();
        }
        Ok(())
    }

    /// Hands the driving back to the manoeuvre's speed profile and path (or the speed command of
    /// [`Self::set_speed_command`]). Takes effect on the next step.
    pub fn release_driver(&mut self) {
        if self.model.drivetrain.driver.take().is_some() {
            self.reevaluate();
        }
    }

    /// Drives at `speed` (m/s, finite and >= 0) in place of the manoeuvre's speed profile, through
    /// the same lag and acceleration limits; `None` returns to the profile. The path still steers,
    /// and the driver's inputs ([`Self::set_driver`]) override both. Takes effect on the next step.
    pub fn set_speed_command(&mut self, speed: Option<f64>) -> Result<(), VehicleError> {
        if let Some(v) = speed {
            if !(v.is_finite() && v >= 0.0) {
                return Err(VehicleError::param(
                    "speed_command",
                    format!("must be finite and >= 0 m/s, got {v}"),
                ));
            }
        }
        if self.model.drivetrain.speed_command != speed {
            self.model.drivetrain.speed_command = speed;
            self.reevaluate();
        }
        Ok(())
    }

    /// The driver's inputs in force, `None` while the manoeuvre drives.
    pub fn driver(&self) -> Option<DriverInput> {
        self.model.drivetrain.driver
    }

    /// Fires the gun now (turret azimuth and gun elevation in rad): its recoil pulse starts at
    /// [`Self::time`], exactly as an [`Event::Fire`] scheduled for this instant. Returns
    /// `Ok(false)`, firing nothing, while the gun is still reloading ([`RELOAD_TIME`] after the
    /// last shot fired this way); an error if the vehicle has no gun. Does not allocate.
    pub fn fire(&mut self, turret_azimuth: f64, gun_elevation: f64) -> Result<bool, VehicleError> {
        let gun = self.model.gun.ok_or_else(|| VehicleError::param("gun", "this vehicle has no gun"))?;
        if !(turret_azimuth.is_finite() && gun_elevation.is_finite()) {
            return Err(VehicleError::param("fire", "turret azimuth and gun elevation must be finite"));
        }
        let now = self.time();
        if self.last_shot.is_some_and(|t| now - t < RELOAD_TIME) {
            return Ok(false);
        }
        // finished pulses make room: with the reload longer than a recoil, the capacity reserved
        // for live shots is never reached, so the push does not allocate
        let pulses = &mut self.model.pulses;
        pulses.retain(|p| p.start + p.duration > now);
        pulses.push(gun.pulse(now, turret_azimuth, gun_elevation, &self.model.com));
        self.last_shot = Some(now);
        self.reevaluate();
        Ok(true)
    }

    /// The rates for the coming step again, after an input changed (the step uses the rates
    /// evaluated at its start).
    fn reevaluate(&mut self) {
        let t = self.time();
        self.model.evaluate(t, t + self.settings.dt, &self.state, &mut self.arms, &mut self.rates);
    }

    /// Uses `integrator` from now on.
    pub fn with_integrator(mut self, integrator: Integrator) -> Self {
        self.settings.integrator = integrator;
        self
    }

    /// s, the fixed time step.
    pub fn dt(&self) -> f64 {
        self.settings.dt
    }

    /// s, simulated time (step count × dt, so long runs do not drift).
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.settings.dt
    }

    /// Number of road wheels: left track front to rear, then right track front to rear.
    pub fn wheel_count(&self) -> usize {
        self.model.n()
    }

    /// Advances one step. On NaN or runaway motion returns [`VehicleError::Diverged`] naming the
    /// time; the state is then garbage and the run should stop.
    pub fn step(&mut self) -> Result<(), VehicleError> {
        let dt = self.settings.dt;
        let t1 = (self.steps + 1) as f64 * dt;
        match self.settings.integrator {
            Integrator::SemiImplicitEuler => {
                let st = &mut self.state;
                let ra = &self.rates;
                st.vel += ra.accel * dt;
                st.omega += ra.alpha * dt;
                st.v_cmd += ra.v_cmd_dot * dt;
                let wheels = &self.model.road_wheels;
                self.model.lanes.run(AdvanceWheels {
                    wheels,
                    dt,
                    az: &ra.wheel_az,
                    z: &mut st.wheel_z,
                    vz: &mut st.wheel_vz,
                });
                let (hx, hy) = ra.heading;
                st.s += (st.vel.x * hx + st.vel.y * hy) * dt;
                st.s_ref += st.v_cmd * dt;
                st.pos += st.vel * dt;
                st.quat = rotate_by_body_vector(&st.quat, &(st.omega * dt));
                if self.model.has_top_runs {
                    for (k, run) in self.model.top_runs.iter().enumerate() {
                        if let Some(run) = run {
                            for m in 0..run.modes {
                                st.top_qd[k][m] += ra.top_qdd[k][m] * dt;
                                st.top_q[k][m] += st.top_qd[k][m] * dt;
                            }
                        }
                    }
                }
            }
            Integrator::Rk4 => {
                let t0 = self.time();
                let system = Reference { model: &self.model, step: (t0, t1), start: &self.rates };
                let mut y = self.state.as_vector();
                <numerics::ode::Rk4 as numerics::ode::FixedStepIntegrator>::step(&system, t0, &mut y, dt);
                self.state = State::from_vector(&y);
                self.arms = self.model.exact_arms(&self.state);
            }
        }
        self.steps += 1;
        self.model.evaluate(t1, t1 + dt, &self.state, &mut self.arms, &mut self.rates);
        checks::after_step(&self.model, &self.state, &self.arms, &self.rates, dt, t1)
    }

    /// Hull motion and seat signals now.
    pub fn sample(&self) -> Sample {
        Sample::of(&self.model, &self.state, &self.rates, self.time())
    }

    /// Road wheel `i` now (0-based; left track front to rear, then right). Panics if
    /// `i >= wheel_count()`.
    pub fn wheel(&self, i: usize) -> WheelSample {
        assert!(i < self.model.n(), "wheel index {i} out of range (0..{})", self.model.n());
        self.wheels().nth(i).expect("checked above")
    }

    /// Every road wheel now, in [`Self::wheel`]'s order.
    pub fn wheels(&self) -> impl ExactSizeIterator<Item = WheelSample> + '_ {
        WheelSample::each(&self.model, &self.state, &self.arms, &self.rates)
    }

    /// J, mechanical energy (kinetic + gravitational + elastic in torsion bars, stops and pads).
    /// Constant when dampers and driving forces are off; a diagnostic for the integration.
    pub fn energy(&self) -> f64 {
        self.model.energy(&self.state, &self.arms)
    }

    /// Whether the hull is now tilted past its static stability angle in roll or pitch (what
    /// [`Self::step`] reports as [`VehicleError::Overturned`]).
    pub fn overturned(&self) -> bool {
        self.model.overturned(&rotation(&self.state.quat))
    }

    /// rad, the hull's static stability angles in roll and pitch.
    pub fn stability_angles(&self) -> [f64; 2] {
        self.model.stability
    }

    /// N, the tracks' tension now, left and right.
    pub fn track_tension(&self) -> [f64; 2] {
        self.rates.belt.map(|b| b.tension)
    }

    /// N, total force of the ground on the vehicle (pads, traction, side forces), world frame.
    pub fn ground_force(&self) -> [f64; 3] {
        self.rates.ground_total.into()
    }

    pub(crate) fn model(&self) -> &Model {
        &self.model
    }

    pub(crate) fn state(&self) -> &State {
        &self.state
    }
}
