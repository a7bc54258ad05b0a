//! The three axes together: the paper's hull on three mutually perpendicular spring-dampers.

use serde::Serialize;

use crate::axis::{Axis, AxisParams};
use crate::error::{finite, non_negative, positive, ModelError};

/// How far cos²α + cos²β + cos²γ may stray from 1 for the angles to be accepted.
pub const ANGLE_TOLERANCE: f64 = 1e-6;

/// Three values, one per axis (x forward, y left, z up), and the axis names in order as used in
/// summaries and error messages: the workspace's shared per-axis type.
pub use numerics::per_axis::{PerAxis, AXIS_NAMES};

/// The paper's force Q forming the angles α, π − β, π − γ with the axes (radians): its components
/// are (Q cos α, −Q cos β, −Q cos γ), N. The angles must be direction angles: the squares of their
/// cosines sum to 1 within [`ANGLE_TOLERANCE`].
pub fn force_from_angles(magnitude: f64, alpha: f64, beta: f64, gamma: f64) -> Result<[f64; 3], ModelError> {
    finite("force", magnitude)?;
    finite("angles", alpha)?;
    finite("angles", beta)?;
    finite("angles", gamma)?;
    let (ca, cb, cg) = (alpha.cos(), beta.cos(), gamma.cos());
    let sum = ca * ca + cb * cb + cg * cg;
    if (sum - 1.0).abs() > ANGLE_TOLERANCE {
        return Err(ModelError::InconsistentAngles { field: "angles", sum, tolerance: ANGLE_TOLERANCE });
    }
    Ok([magnitude * ca, -magnitude * cb, -magnitude * cg])
}

/// The hull's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HullParams {
    /// Hull mass, kg (> 0).
    pub mass: f64,
    /// Spring stiffness c per axis, N/m (≥ 0; 0 makes that axis free).
    pub stiffness: [f64; 3],
    /// Damper coefficient μ per axis, N·s/m (≥ 0).
    pub damping: [f64; 3],
    /// Constant force components, N.
    pub force: [f64; 3],
    /// Initial position from the springs' free position, m.
    pub initial_position: [f64; 3],
    /// Initial velocity, m/s.
    pub initial_velocity: [f64; 3],
}

const STIFFNESS: [&str; 3] = ["stiffness.x", "stiffness.y", "stiffness.z"];
const DAMPING: [&str; 3] = ["damping.x", "damping.y", "damping.z"];
const FORCE: [&str; 3] = ["force.x", "force.y", "force.z"];
const POSITION: [&str; 3] = ["initial_position.x", "initial_position.y", "initial_position.z"];
const VELOCITY: [&str; 3] = ["initial_velocity.x", "initial_velocity.y", "initial_velocity.z"];

impl HullParams {
    /// Checks every field; the error names the first bad one (e.g. `damping.y`).
    pub fn validate(&self) -> Result<(), ModelError> {
        positive("mass", self.mass)?;
        for i in 0..3 {
            non_negative(STIFFNESS[i], self.stiffness[i])?;
            non_negative(DAMPING[i], self.damping[i])?;
            finite(FORCE[i], self.force[i])?;
            finite(POSITION[i], self.initial_position[i])?;
            finite(VELOCITY[i], self.initial_velocity[i])?;
        }
        Ok(())
    }

    /// The one-axis problem of axis `i` (0 = x, 1 = y, 2 = z).
    pub fn axis(&self, i: usize) -> AxisParams {
        AxisParams {
            mass: self.mass,
            stiffness: self.stiffness[i],
            damping: self.damping[i],
            force: self.force[i],
            initial_position: self.initial_position[i],
            initial_velocity: self.initial_velocity[i],
        }
    }
}

/// The hull's motion at one time, per axis x, y, z.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HullState {
    /// m
    pub position: [f64; 3],
    /// m/s
    pub velocity: [f64; 3],
    /// m/s²
    pub acceleration: [f64; 3],
}

/// The characteristics of one axis, as reported in summaries. Fields that do not exist for the
/// axis's regime are `None` (null in JSON).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxisSummary {
    pub regime: crate::Regime,
    /// Damping factor n = μ/(2m), 1/s.
    pub n: f64,
    /// Natural frequency k = √(c/m), rad/s.
    pub k: f64,
    /// p = √|n² − k²|, 1/s (None for a free axis).
    pub p: Option<f64>,
    /// ζ = n/k.
    pub damping_ratio: Option<f64>,
    /// A = F/c, m.
    pub static_offset: Option<f64>,
    /// Damped period T1 = 2π/p, s.
    pub period: Option<f64>,
    /// The paper's decrement e^{−n·T1/2} (opposite-side extremes).
    pub decrement: Option<f64>,
    /// e^{−n·T1} (same-side extremes).
    pub same_side_ratio: Option<f64>,
    /// Λ = n·T1.
    pub log_decrement: Option<f64>,
    /// R in the envelope A ± R·e^{−nt}, m.
    pub envelope_amplitude: Option<f64>,
    /// max over t ≥ 0 of |x − A|, m.
    pub peak_deviation: Option<f64>,
    /// Last time |x − A| exceeds 2 % of the peak deviation, s.
    pub settling_time: Option<f64>,
}

impl AxisSummary {
    pub fn of(axis: &Axis) -> Self {
        Self {
            regime: axis.regime(),
            n: axis.n(),
            k: axis.k(),
            p: axis.p(),
            damping_ratio: axis.damping_ratio(),
            static_offset: axis.static_offset(),
            period: axis.period(),
            decrement: axis.decrement(),
            same_side_ratio: axis.same_side_ratio(),
            log_decrement: axis.log_decrement(),
            envelope_amplitude: axis.envelope_amplitude(),
            peak_deviation: axis.peak_deviation(),
            settling_time: axis.settling_time(),
        }
    }
}

/// The hull, solved on all three axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullOscillator {
    params: HullParams,
    axes: [Axis; 3],
}

impl HullOscillator {
    pub fn new(params: HullParams) -> Result<Self, ModelError> {
        params.validate()?;
        let axes = [Axis::new(params.axis(0))?, Axis::new(params.axis(1))?, Axis::new(params.axis(2))?];
        Ok(Self { params, axes })
    }

    pub fn params(&self) -> &HullParams {
        &self.params
    }

    /// The axes x, y, z.
    pub fn axes(&self) -> &[Axis; 3] {
        &self.axes
    }

    /// Position, velocity and acceleration of all axes at time `t`, s.
    pub fn state(&self, t: f64) -> HullState {
        let [x, y, z] = self.axes.map(|a| a.state(t));
        HullState {
            position: [x.position, y.position, z.position],
            velocity: [x.velocity, y.velocity, z.velocity],
            acceleration: [x.acceleration, y.acceleration, z.acceleration],
        }
    }

    /// Every axis's characteristics.
    pub fn summary(&self) -> PerAxis<AxisSummary> {
        PerAxis::from_array(self.axes.each_ref().map(AxisSummary::of))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_3;

    #[test]
    fn force_components_follow_the_papers_angle_convention() {
        // α = 60°, π − β and π − γ with β = 45°, γ = 60°: cos² sum = 1/4 + 1/2 + 1/4.
        let f = force_from_angles(100.0, FRAC_PI_3, std::f64::consts::FRAC_PI_4, FRAC_PI_3).unwrap();
        assert!((f[0] - 50.0).abs() < 1e-12);
        assert!((f[1] + 100.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!((f[2] + 50.0).abs() < 1e-12);
    }

    #[test]
    fn inconsistent_angles_are_rejected() {
        let err = force_from_angles(1.0, 0.1, 0.2, 0.3).unwrap_err();
        assert!(matches!(err, ModelError::InconsistentAngles { field: "angles", .. }), "{err}");
    }

    #[test]
    fn validation_names_the_axis() {
        let mut p = HullParams {
            mass: 1.0,
            stiffness: [1.0; 3],
            damping: [0.1; 3],
            force: [0.0; 3],
            initial_position: [0.0; 3],
            initial_velocity: [0.0; 3],
        };
        p.damping[1] = -1.0;
        assert_eq!(
            HullOscillator::new(p).unwrap_err(),
            ModelError::Negative { field: "damping.y", value: -1.0 }
        );
    }
}
