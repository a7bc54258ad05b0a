//! Shocks: the legacy NRMM obstacle-crossing criterion, peak vertical seat acceleration after a
//! 30 Hz low pass, limit 2.5 g.
//!
//! The low pass is a 4th-order Butterworth at 30 Hz (bilinear transform pre-warped at 30 Hz); NRMM
//! documents only "30 Hz low-pass filtered", the order follows the Chrono implementation of the
//! same criterion. The ISO 2631-5 spinal response and S_ed are in [`crate::spinal`]; [`shock_events`]
//! gives both per shock, as they are, without scaling them to a day.

use numerics::per_axis::PerAxis;
use numerics::sos::{AnalogSection, Biquad, Cascade};
use serde::Serialize;

use crate::evaluate::check_samples;
use crate::spinal::{compression_dose_mpa, LumbarResponses};
use crate::HumanLoadError;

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

/// Where a shock is expected in a record: a labelled time window (s from the record's start).
#[derive(Debug, Clone, PartialEq)]
pub struct ShockWindow {
    /// What happens there, e.g. "fire at 20 s" or "ditch at 300 m".
    pub label: String,
    pub start_s: f64,
    pub end_s: f64,
}

/// One shock as it is, not scaled to a day: the NRMM peak and the ISO 2631-5:2004 dose of the
/// seat record inside its window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShockEvent {
    pub label: String,
    /// s, the window evaluated (clipped to the record).
    pub start_s: f64,
    pub end_s: f64,
    /// s, when the largest |a_z| after the 30 Hz low pass occurs.
    pub time_s: f64,
    /// g, that largest |a_z| (the NRMM obstacle criterion, limit [`NRMM_PEAK_LIMIT_G`]).
    pub peak_vertical_g: f64,
    pub peak_vertical_limit_g: f64,
    /// m/s², ISO 2631-5 acceleration dose `D_k = (Σ A_i⁶)^(1/6)` of the lumbar-response peaks
    /// inside the window (the responses are computed over the whole record, so the window's
    /// peaks carry what came before them).
    pub acceleration_dose: PerAxis<f64>,
    /// MPa, `(Σ_k (m_k D_k)⁶)^(1/6)` of this event alone: the compression dose it adds, before
    /// any daily scaling.
    pub compression_dose_mpa: f64,
}

/// The shocks of a seat record, one per window; a window outside the record gives none. `az` is
/// the record's vertical acceleration without gravity (m/s², at `rate_hz` ≥ 160 Hz, finite) and
/// `responses` its lumbar responses ([`LumbarResponses::of`] of the same record).
pub fn shock_events(
    az: &[f64],
    rate_hz: f64,
    responses: &LumbarResponses,
    windows: &[ShockWindow],
) -> Result<Vec<ShockEvent>, HumanLoadError> {
    check_samples("az", az, responses.samples())?;
    let duration = az.len() as f64 / rate_hz;
    let mut lp = butterworth4_lowpass(NRMM_PEAK_LOWPASS_HZ, rate_hz);
    let filtered: Vec<f64> = az.iter().map(|&a| lp.process(a)).collect();
    let mut events = Vec::new();
    for w in windows {
        let (start, end) = (w.start_s.max(0.0), w.end_s.min(duration));
        if end <= start {
            continue;
        }
        let (i0, i1) =
            ((start * rate_hz).ceil() as usize, ((end * rate_hz).floor() as usize).min(az.len() - 1));
        let (peak_index, peak) =
            (i0..=i1)
                .map(|i| (i, filtered[i].abs()))
                .fold((i0, 0.0), |best, c| if c.1 > best.1 { c } else { best });
        let d = responses.window_doses(start, end);
        events.push(ShockEvent {
            label: w.label.clone(),
            start_s: start,
            end_s: end,
            time_s: peak_index as f64 / rate_hz,
            peak_vertical_g: peak / STANDARD_GRAVITY,
            peak_vertical_limit_g: NRMM_PEAK_LIMIT_G,
            acceleration_dose: PerAxis { x: d[0], y: d[1], z: d[2] },
            compression_dose_mpa: compression_dose_mpa(d),
        });
    }
    Ok(events)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spinal::STRESS_FACTORS_MPA;

    #[test]
    fn each_window_reports_its_own_shock() {
        // two half-sine jolts in z, 1 g at 3 s and 3 g at 7 s, in 10 s of stillness
        let rate = 500.0;
        let jolt = |t: f64, at: f64, g: f64| {
            let u = (t - at) / 0.1;
            if (0.0..1.0).contains(&u) {
                g * STANDARD_GRAVITY * (std::f64::consts::PI * u).sin()
            } else {
                0.0
            }
        };
        let az: Vec<f64> =
            (0..5000).map(|i| i as f64 / rate).map(|t| jolt(t, 3.0, 1.0) + jolt(t, 7.0, 3.0)).collect();
        let zero = vec![0.0; az.len()];
        let window =
            |label: &str, start_s: f64| ShockWindow { label: label.into(), start_s, end_s: start_s + 2.0 };
        let responses = LumbarResponses::of(&zero, &zero, &az, rate).unwrap();
        let events = shock_events(
            &az,
            rate,
            &responses,
            &[window("small", 2.5), window("big", 6.5), window("late", 20.0)],
        )
        .unwrap();
        assert_eq!(events.len(), 2, "the window past the record's end gives none");
        let (small, big) = (&events[0], &events[1]);
        // a 0.1 s half sine is mostly below 30 Hz: its peak passes the low pass nearly whole,
        // at the jolt's crest (0.05 s in) plus the filter's short delay
        assert!((small.peak_vertical_g - 1.0).abs() < 0.05 && (big.peak_vertical_g - 3.0).abs() < 0.15);
        assert!(small.time_s > 3.04 && small.time_s < 3.07, "{}", small.time_s);
        assert!(big.acceleration_dose.z > 2.0 * small.acceleration_dose.z);
        assert_eq!(small.acceleration_dose.x, 0.0);
        assert!((big.compression_dose_mpa - STRESS_FACTORS_MPA[2] * big.acceleration_dose.z).abs() < 1e-12);
    }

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
