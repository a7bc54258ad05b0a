//! How a run is stepped: the time step, the integration scheme and the switches that change what
//! a step computes, in one struct ([`StepSettings`]) as the simulation's builders take it.

use crate::error::VehicleError;

/// s, the largest time step the model takes: above it the wheel-hop modes (≈ 20–30 Hz) are not
/// resolved.
pub const MAX_STEP: f64 = 5e-3;

/// s, the smallest time step the model takes: ten times below the finest step of the step-size
/// study (docs/step-size-study.md); a shorter one adds no accuracy and only makes a run endless.
pub const MIN_STEP: f64 = 1e-5;

/// Time-stepping scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Semi-implicit Euler: one force evaluation per step (the default; ≈ 2200× real time on the
    /// default scenario, docs/vehicle-model.md "Performance").
    #[default]
    SemiImplicitEuler,
    /// Classic Runge-Kutta 4 with exact arm geometry: four evaluations per step, the reference.
    Rk4,
}

/// How a run is stepped: the one set of stepping settings, as the simulation's builders take them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSettings {
    /// s, the fixed time step (1e-3 is what the accuracy study supports).
    pub dt: f64,
    /// The time-stepping scheme.
    pub integrator: Integrator,
    /// The track shoes' pitch excitation (road wheels over the shoe joints, the sprocket's and
    /// idler's polygon effect); off leaves a smooth belt.
    pub shoe_excitation: bool,
    /// The ground run's spans between road wheels bent over the ground that stands above them
    /// (`running_gear/ground_run.rs`); off leaves them straight strings.
    pub ground_run_contact: bool,
}

impl StepSettings {
    /// Steps of `dt` (s), semi-implicit Euler, shoe excitation and the ground run's contact on.
    pub fn new(dt: f64) -> Self {
        StepSettings {
            dt,
            integrator: Integrator::default(),
            shoe_excitation: true,
            ground_run_contact: true,
        }
    }

    /// The step the simulation's builders refuse, and why: not positive and finite, above
    /// [`MAX_STEP`] or below [`MIN_STEP`].
    pub fn check_step(&self) -> Result<(), VehicleError> {
        let dt = self.dt;
        if !dt.is_finite() || dt <= 0.0 {
            return Err(VehicleError::InvalidStep { dt, reason: "must be positive and finite".into() });
        }
        if dt > MAX_STEP {
            return Err(VehicleError::InvalidStep {
                dt,
                reason: "above 5 ms the wheel-hop modes (≈ 20–30 Hz) are not resolved; use 1e-3".into(),
            });
        }
        if dt < MIN_STEP {
            return Err(VehicleError::InvalidStep {
                dt,
                reason: "below 1e-5 s (10 µs) a step resolves nothing more (the step-size study's \
                         reference is 1e-4 s) and a second of ride takes over 100 000 steps; use 1e-3"
                    .into(),
            });
        }
        Ok(())
    }
}
