//! Engine vibration: a harmonic vertical force and rolling moment at the engine mount at the
//! firing frequency `rpm·cylinders/(60·strokes/2)` (rpm·cylinders/120 for a 4-stroke).
//!
//! It lies far above the ride modes (≈ 100–300 Hz against 1–10 Hz), so its contribution to the
//! seat signals can be separated by frequency, as the paper notes: a low-pass below the firing
//! frequency removes it, a band-pass around it isolates it.

use serde::{Deserialize, Serialize};

use crate::error::{finite, non_negative, positive, VehicleError};

/// The engine as a source of vibration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EngineParams {
    /// m, engine mount (point of application) in the hull frame.
    pub mount: [f64; 3],
    /// 1/min, crankshaft speed.
    pub rpm: f64,
    /// number of cylinders.
    pub cylinders: u32,
    /// 2 or 4, strokes per working cycle.
    pub strokes: u32,
    /// N, amplitude of the vertical (hull z) force.
    pub force_amplitude: f64,
    /// N·m, amplitude of the moment about the hull x axis (crankshaft torque fluctuation).
    pub moment_amplitude: f64,
}

impl EngineParams {
    pub fn validate(&self) -> Result<(), VehicleError> {
        finite("engine.mount", &self.mount)?;
        positive("engine.rpm", self.rpm)?;
        if self.cylinders == 0 {
            return Err(VehicleError::param("engine.cylinders", "must be at least 1"));
        }
        if self.strokes != 2 && self.strokes != 4 {
            return Err(VehicleError::param(
                "engine.strokes",
                format!("must be 2 or 4, got {}", self.strokes),
            ));
        }
        non_negative("engine.force_amplitude", self.force_amplitude)?;
        non_negative("engine.moment_amplitude", self.moment_amplitude)
    }

    /// Hz, firing frequency.
    pub fn firing_frequency(&self) -> f64 {
        self.rpm * self.cylinders as f64 / (60.0 * self.strokes as f64 / 2.0)
    }
}

/// Steps whose phase comes from the tables: [`PHASE_FINE`] × [`PHASE_COARSE`] (70 min at 1 ms);
/// beyond them the library sine.
const PHASE_FINE: usize = 4096;
const PHASE_COARSE: usize = 1024;

/// The firing harmonic's phase `sin ωt` averaged over an interval, for a run of fixed step `dt`.
///
/// Why tables: the run evaluates it once per step, where the library sine of a large argument
/// (ωt reaches 10⁶ rad in an hour) was ≈ 4 % of the step's time. Over step `k`
/// (`[k·dt, (k + 1)·dt]`) the mean is `sin(ω·dt·(k + ½))·sinc(ω·dt/2)`, and with
/// `k = q·F + r` the sine is `sin A_q cos B_r + cos A_q sin B_r` (`A_q = ω·dt·F·q`,
/// `B_r = ω·dt·(r + ½)`) from two small tables of (cos, sin), one product each. Its error is a few
/// ulps of the angle, against the library's rounding of the argument ω·t itself (≈ ωt·1e-16 rad);
/// test `tabled_phase_is_the_sine_of_the_step_midpoint`.
#[derive(Debug, Clone)]
pub(crate) struct StepPhase {
    /// rad/s.
    omega: f64,
    /// s, the run's step.
    dt: f64,
    /// 1/s.
    inv_dt: f64,
    /// sinc(ω·dt/2): the mean of a sine over one step relative to its midpoint value.
    step_sinc: f64,
    /// (cos, sin) of B_r.
    fine: Vec<(f64, f64)>,
    /// (cos, sin) of A_q.
    coarse: Vec<(f64, f64)>,
}

/// sin(x)/x.
fn sinc(x: f64) -> f64 {
    if x.abs() > 1e-4 {
        x.sin() / x
    } else {
        1.0 - x * x / 6.0
    }
}

impl StepPhase {
    /// The phase of a harmonic of `omega` (rad/s) for steps of `dt` (s).
    pub fn new(omega: f64, dt: f64) -> Self {
        let angle = omega * dt;
        let cos_sin = |x: f64| {
            let (s, c) = x.sin_cos();
            (c, s)
        };
        StepPhase {
            omega,
            dt,
            inv_dt: 1.0 / dt,
            step_sinc: sinc(0.5 * angle),
            fine: (0..PHASE_FINE).map(|r| cos_sin(angle * (r as f64 + 0.5))).collect(),
            coarse: (0..PHASE_COARSE).map(|q| cos_sin(angle * (q * PHASE_FINE) as f64)).collect(),
        }
    }

    /// The mean of sin ωt over [t0, t1]; sin ωt0 when t1 == t0.
    #[inline]
    pub fn mean(&self, t0: f64, t1: f64) -> f64 {
        let span = t1 - t0;
        // one of the run's steps: its span is dt but for the rounding of t1 (≤ 1e-12 s in an hour;
        // the nominal dt within 1e-6 of it is then used)
        if (span - self.dt).abs() <= 1e-6 * self.dt {
            let midpoint = self.tabled_step_sine(t0).unwrap_or_else(|| (0.5 * self.omega * (t0 + t1)).sin());
            return midpoint * self.step_sinc;
        }
        (0.5 * self.omega * (t0 + t1)).sin() * sinc(0.5 * self.omega * span)
    }

    /// sin(ω·dt·(k + ½)) from the tables when `t0` is the start `k·dt` of step `k` (computed as
    /// the run computes it) within their range.
    #[inline]
    fn tabled_step_sine(&self, t0: f64) -> Option<f64> {
        // through u32: a clamp and one instruction; a step beyond the tables fails the test below
        let k = (t0 * self.inv_dt + 0.5) as u32 as usize;
        if k < PHASE_FINE * PHASE_COARSE && k as f64 * self.dt == t0 {
            let (cos_a, sin_a) = self.coarse[k / PHASE_FINE];
            let (cos_b, sin_b) = self.fine[k % PHASE_FINE];
            return Some(sin_a * cos_b + cos_a * sin_b);
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tabled step means against the library sine at the step midpoints, over the tables'
    /// whole range, within the library's own argument rounding (ω·t·ε) and a few ulps.
    #[test]
    fn tabled_phase_is_the_sine_of_the_step_midpoint() {
        let omega = 2.0 * std::f64::consts::PI * 173.3;
        let dt = 1e-3;
        let phase = StepPhase::new(omega, dt);
        let steps = PHASE_FINE * PHASE_COARSE;
        for k in (0..steps).step_by(997).chain(0..5000).chain([steps - 1]) {
            let t0 = k as f64 * dt;
            let mid = omega * dt * (k as f64 + 0.5);
            let tabled = phase.tabled_step_sine(t0).expect("a step start within the tables");
            let allowed = 4.0 * f64::EPSILON * (1.0 + mid);
            assert!((tabled - mid.sin()).abs() <= allowed, "step {k}: {tabled} against {}", mid.sin());
            assert_eq!(phase.mean(t0, t0 + dt), tabled * phase.step_sinc);
        }
        // past the tables, and at a time that is no step's start: the library sine
        for t0 in [steps as f64 * dt, 2.5e-4, 0.1234567] {
            assert_eq!(phase.tabled_step_sine(t0), None, "{t0}");
            let expected = (0.5 * omega * (2.0 * t0 + dt)).sin() * phase.step_sinc;
            assert_eq!(phase.mean(t0, t0 + dt), expected);
        }
        // the exact mean of sin over a step, against the midpoint form
        let (t0, t1) = (123.0 * dt, 124.0 * dt);
        let exact = ((omega * t0).cos() - (omega * t1).cos()) / (omega * dt);
        assert!((phase.mean(t0, t1) - exact).abs() < 1e-12);
        // an interval that is not a step, and a point
        let exact = ((omega * 0.2).cos() - (omega * 0.2004).cos()) / (omega * 4e-4);
        assert!((phase.mean(0.2, 0.2004) - exact).abs() < 1e-12);
        assert_eq!(phase.mean(0.3, 0.3), (omega * 0.3).sin());
    }
}
