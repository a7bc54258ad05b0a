//! Shocks: the legacy NRMM obstacle-crossing criterion, peak vertical seat acceleration after a
//! 30 Hz low pass, limit 2.5 g.
//!
//! The low pass is a 4th-order Butterworth at 30 Hz (bilinear transform pre-warped at 30 Hz); NRMM
//! documents only "30 Hz low-pass filtered", the order follows the Chrono implementation of the
//! same criterion. The ISO 2631-5 spinal response and S_ed are in [`crate::spinal`].

use numerics::sos::{AnalogSection, Biquad, Cascade};

/// NRMM peak vertical acceleration limit (g).
pub const NRMM_PEAK_LIMIT_G: f64 = 2.5;
/// Low-pass corner of the peak criterion (Hz).
pub const NRMM_PEAK_LOWPASS_HZ: f64 = 30.0;
/// Standard gravity (m/s²), ISO 80000-3.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// 4th-order Butterworth low pass at `corner_hz` for `rate_hz`.
pub fn butterworth4_lowpass(corner_hz: f64, rate_hz: f64) -> Cascade {
    // Pole-pair quality factors of a 4th-order Butterworth: 1 / (2 cos(π/8)), 1 / (2 cos(3π/8)).
    let qs = [
        1.0 / (2.0 * (std::f64::consts::PI / 8.0).cos()),
        1.0 / (2.0 * (3.0 * std::f64::consts::PI / 8.0).cos()),
    ];
    let sections = qs
        .iter()
        .map(|&q| Biquad::bilinear(&AnalogSection::lowpass(corner_hz, q), rate_hz, corner_hz))
        .collect();
    Cascade::new(sections, 1.0)
}

/// Largest |a_z| (g) after the 30 Hz low pass; `az` is the seat's vertical acceleration without
/// gravity (m/s²).
pub fn nrmm_peak_vertical_g(az: &[f64], rate_hz: f64) -> f64 {
    let mut lp = butterworth4_lowpass(NRMM_PEAK_LOWPASS_HZ, rate_hz);
    az.iter().fold(0.0_f64, |m, &a| m.max(lp.process(a).abs())) / STANDARD_GRAVITY
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn butterworth_corner_and_passband() {
        let lp = butterworth4_lowpass(30.0, 1000.0);
        assert!((lp.response(30.0, 1000.0).norm() - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        // |H|² = 1 / (1 + (f/fc)^8) in the analog prototype; at 10 Hz the bilinear warp is tiny.
        let expected = 1.0 / (1.0 + (10.0f64 / 30.0).powi(8)).sqrt();
        assert!((lp.response(10.0, 1000.0).norm() - expected).abs() < 1e-4);
    }

    #[test]
    fn slow_sine_peak_passes_unchanged() {
        let rate = 500.0;
        let amp = 2.0 * STANDARD_GRAVITY;
        let az: Vec<f64> =
            (0..5000).map(|i| amp * (2.0 * std::f64::consts::PI * 2.0 * i as f64 / rate).sin()).collect();
        let g = nrmm_peak_vertical_g(&az, rate);
        assert!((g - 2.0).abs() < 0.02, "{g}");
    }
}
