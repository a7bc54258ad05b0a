//! Vestibular (otolith and semicircular canal) models, used to compare what the driver
//! perceives in the vehicle and on the platform.
//!
//! - Otolith, Young & Meiry (1968): f̂/f = (τa·s + 1)/((τL·s + 1)(τS·s + 1)), τa = 13.2 s,
//!   τL = 5.33 s, τS = 0.66 s, with the gain normalised to 1 at DC (the comparison is relative).
//! - Semicircular canal, Young & Oman (1969) form as tabulated by Telban & Cardullo (2005):
//!   ω̂/ω = τa·τL·s² / ((τa·s + 1)(τL·s + 1)(τS·s + 1)), τL = 5.73 s, τS = 0.005 s, τa = 80 s
//!   (adaptation), unity gain in the mid band.

use numerics::sos::{AnalogSection, FixedCascade};

pub const OTOLITH_TAU_A: f64 = 13.2;
pub const OTOLITH_TAU_L: f64 = 5.33;
pub const OTOLITH_TAU_S: f64 = 0.66;
pub const CANAL_TAU_L: f64 = 5.73;
pub const CANAL_TAU_S: f64 = 0.005;
pub const CANAL_TAU_A: f64 = 80.0;

/// A vestibular model for one axis: at most two sections (the canal needs two).
pub type Vestibular = FixedCascade<2>;

/// The otolith filter for one axis at sample interval `dt`.
pub fn otolith(dt: f64) -> Vestibular {
    FixedCascade::from_analog(
        &[AnalogSection::lead_lag(OTOLITH_TAU_A, OTOLITH_TAU_L, OTOLITH_TAU_S)],
        1.0 / dt,
    )
}

/// The semicircular-canal filter for one axis at sample interval `dt`.
pub fn canal(dt: f64) -> Vestibular {
    let adaptation = AnalogSection::high_pass1(1.0 / CANAL_TAU_A);
    let torsion = AnalogSection {
        num: [0.0, CANAL_TAU_L, 0.0],
        den: [CANAL_TAU_L * CANAL_TAU_S, CANAL_TAU_L + CANAL_TAU_S, 1.0],
    };
    FixedCascade::from_analog(&[adaptation, torsion], 1.0 / dt)
}

/// The signal through `filter`, started in the steady state of its first sample.
pub fn filtered(mut filter: Vestibular, signal: &[f64]) -> Vec<f64> {
    if let Some(&first) = signal.first() {
        filter.settle(first);
    }
    signal.iter().map(|&x| filter.process(x)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn canal_passes_the_mid_band_and_rejects_sustained_rotation() {
        let dt = 0.01;
        // A sustained rate decays (adaptation): the canal output for a step goes to zero.
        let step: Vec<f64> = vec![1.0; 200_000];
        let mut c = canal(dt);
        let out: Vec<f64> = step.iter().map(|&x| c.process(x)).collect();
        // Closed-form step response with τS → 0 (τS = 5 ms is negligible after 1 s):
        // y(t) = (e^(−t/τL)/τL − e^(−t/τa)/τa) / (1/τL − 1/τa).
        for t in [1.0, 5.0, 20.0] {
            let (a, l) = (1.0 / CANAL_TAU_A, 1.0 / CANAL_TAU_L);
            let expected = (l * (-t * l).exp() - a * (-t * a).exp()) / (l - a);
            let got = out[(t / dt) as usize];
            assert!((got - expected).abs() < 0.01 * expected.abs() + 1e-3, "t = {t}: {got} vs {expected}");
        }
        assert!(out.last().unwrap().abs() < 0.01);
        // 1 Hz: the digital filter's gain equals |H(j2π)| of the transfer function.
        let w = 2.0 * std::f64::consts::PI;
        let mag = |tau: f64| (1.0 + (tau * w).powi(2)).sqrt();
        let expected =
            CANAL_TAU_A * CANAL_TAU_L * w * w / (mag(CANAL_TAU_A) * mag(CANAL_TAU_L) * mag(CANAL_TAU_S));
        let mut c = canal(0.001);
        let mut peak: f64 = 0.0;
        for i in 0..700_000 {
            let y = c.process((w * i as f64 * 0.001).sin());
            if i > 650_000 {
                peak = peak.max(y.abs());
            }
        }
        assert!((peak - expected).abs() < 2e-3, "{peak} vs {expected}");
    }
}
