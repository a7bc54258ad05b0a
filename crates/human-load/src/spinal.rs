//! ISO 2631-5:2004 (Annex A): spinal response of a seated person to vibration containing multiple
//! shocks, the acceleration dose per axis and the daily equivalent static compression dose S_ed.
//!
//! - Seat accelerations are brought to the standard's 160 Hz ([`resample_to_spinal_rate`]).
//! - x and y: a linear single-degree-of-freedom model of the lumbar response
//!   ([`lumbar_response_horizontal`]); z: the standard's recurrent neural network
//!   ([`lumbar_response_vertical`]), which is nonlinear, so its response is not a transfer
//!   function and depends on the input's magnitude.
//! - Peaks `A_i` of the response between zero crossings (z: compression peaks only), acceleration
//!   dose `D = (Σ A_i⁶)^(1/6)` ([`acceleration_dose`]), daily dose `D_d = D (t_d/t_m)^(1/6)` and
//!   `S_ed = (Σ_k (m_k D_kd)⁶)^(1/6)` with `m = 0.015, 0.035, 0.032 MPa/(m/s²)` ([`spinal_dose`]).
//!
//! Coefficients: the network weights and the x/y difference equation of ISO 2631-5:2004 Annex A
//! as transcribed in Project Chrono (`src/chrono/utils/ChFilters.cpp`, `ChISO2631_5_Wz`,
//! `ChISO2631_5_Wxy`, BSD-3); the standard's own table was not available to us. The five x/y
//! coefficients are checked independently: they are exactly the first-order-hold discretisation
//! at 160 Hz of a base-excited oscillator (f_n = 2.125 Hz, ζ = 0.22 from their poles;
//! tests/data/gen_spinal.py). The z weights are checked only for consistency (rest point,
//! resonance); see docs/human-load.md for what is verified and how.
//!
//! Not for: the risk factor R of the standard's Annex (not implemented: its constants could not be
//! sourced), ISO 2631-5:2018 (different, posture-dependent models), or single severe shocks
//! (the network is a fit to volunteer tests with repeated shocks, not an injury model for one
//! large impact).
//!
//! ```
//! use human_load::spinal::spinal_dose;
//! // 20 s at 500 Hz: one 0.1 s half-sine jolt of 10 m/s² in z every 2 s, nothing in x and y.
//! let rate = 500.0;
//! let az: Vec<f64> = (0..10_000)
//!     .map(|i| {
//!         let t = (i % 1000) as f64 / rate;
//!         if t < 0.1 { 10.0 * (std::f64::consts::PI * t / 0.1).sin() } else { 0.0 }
//!     })
//!     .collect();
//! let zero = vec![0.0; az.len()];
//! let one_hour = spinal_dose(&zero, &zero, &az, rate, 3600.0).unwrap();
//! let eight_hours = spinal_dose(&zero, &zero, &az, rate, 8.0 * 3600.0).unwrap();
//! // S_ed grows with the sixth root of the daily exposure.
//! assert!((eight_hours.sed_mpa / one_hour.sed_mpa - 8f64.powf(1.0 / 6.0)).abs() < 1e-12);
//! // Ten compression peaks from the jolts, plus smaller ones as the response rings out.
//! assert!(one_hour.peak_count.z >= 10);
//! ```

use numerics::sos::{Biquad, Cascade};
use serde::Serialize;

use crate::evaluate::check_samples;
use crate::shock::butterworth4_lowpass;
use crate::HumanLoadError;

/// Sample rate of the standard's response models (Hz).
pub const SPINAL_RATE_HZ: f64 = 160.0;
/// Corner of the anti-alias low pass applied before resampling to 160 Hz (Hz): 4th-order
/// Butterworth. The lumbar models respond little above 20 Hz, so what still aliases from above
/// 80 Hz lands where it hardly matters.
pub const ANTI_ALIAS_HZ: f64 = 75.0;
/// `m_x, m_y, m_z`: compressive stress per unit daily acceleration dose (MPa per m/s²),
/// ISO 2631-5:2004.
pub const STRESS_FACTORS_MPA: [f64; 3] = [0.015, 0.035, 0.032];
/// S_ed below this (MPa): low probability of an adverse health effect (ISO 2631-5:2004 guidance).
pub const SED_LOW_MPA: f64 = 0.5;
/// S_ed above this (MPa): high probability of an adverse health effect.
pub const SED_HIGH_MPA: f64 = 0.8;

/// Natural frequency of the x/y single-degree-of-freedom lumbar model (Hz), implied by the
/// standard's difference equation (poles at `e^{pT}`, T = 1/160 s).
pub const HORIZONTAL_NATURAL_FREQUENCY_HZ: f64 = 2.125;
/// Damping ratio of the x/y model (1), likewise.
pub const HORIZONTAL_DAMPING_RATIO: f64 = 0.22;

/// x/y lumbar model at 160 Hz: `a_l(t) = b0 a_s(t) + b1 a_s(t-1) + b2 a_s(t-2) - a1 a_l(t-1) -
/// a2 a_l(t-2)`.
pub const HORIZONTAL_SECTION: Biquad =
    Biquad { b0: 0.019_275_2, b1: 0.004_334_51, b2: -0.016_776_3, a1: -1.957_115, a2: 0.963_949 };

/// Hidden-layer weights `w_kj` of the z network (rows k = 1..13, columns j = 1..7): rows 1–4
/// multiply the past responses `a_lz(t-1..t-4)`, rows 5–12 the past seat accelerations
/// `a_sz(t-1..t-8)`, row 13 is the bias.
pub const VERTICAL_HIDDEN_WEIGHTS: [[f64; 7]; 13] = [
    [0.00130, 0.01841, -0.00336, 0.01471, 0.00174, 0.00137, 0.00145],
    [-0.00646, -0.00565, -0.00539, 0.01544, -0.00542, 0.00381, 0.00497],
    [-0.00091, -0.02073, 0.00708, -0.00091, 0.00255, -0.00216, 0.01001],
    [0.00898, -0.02626, 0.00438, -0.00595, -0.00774, -0.00034, 0.0128],
    [0.00201, 0.00579, 0.00330, -0.00065, -0.00459, -0.00417, -0.00468],
    [0.00158, 0.00859, 0.00166, 0.00490, -0.00546, 0.00057, -0.00797],
    [0.00361, 0.00490, 0.00452, 0.00079, -0.00604, -0.00638, -0.00529],
    [0.00167, -0.00098, 0.00743, 0.00795, -0.01095, 0.00627, -0.00341],
    [-0.00078, -0.00261, 0.00771, 0.00600, -0.00908, 0.00504, 0.00135],
    [-0.00405, -0.00210, 0.00520, 0.00176, -0.00465, -0.00198, 0.00451],
    [-0.00563, 0.00218, -0.00105, 0.00195, 0.00296, -0.00190, 0.00306],
    [-0.00372, 0.00037, -0.00045, -0.00197, 0.00289, -0.00448, 0.00216],
    [-0.31088, -0.95883, -0.67105, 0.14423, 0.04063, 0.07029, 1.03300],
];
/// Output weights `W_1..W_7` of the z network and the output bias `W_8` (m/s²).
pub const VERTICAL_OUTPUT_WEIGHTS: [f64; 8] =
    [57.96539, 52.32773, 49.78227, 53.16885, 56.02619, -27.79550, 72.34446, 21.51959];

/// The seat signal at 160 Hz: a 4th-order Butterworth low pass at [`ANTI_ALIAS_HZ`] (causal, from
/// rest), then linear interpolation at `t_j = j / 160 s` for every `t_j` inside the record. A record
/// already at 160 Hz is returned unchanged.
pub fn resample_to_spinal_rate(x: &[f64], rate_hz: f64) -> Result<Vec<f64>, HumanLoadError> {
    if (rate_hz - SPINAL_RATE_HZ).abs() < 1e-9 {
        return Ok(x.to_vec());
    }
    if !(rate_hz.is_finite() && rate_hz > SPINAL_RATE_HZ) {
        return Err(HumanLoadError::SampleRate { rate_hz, min_hz: SPINAL_RATE_HZ });
    }
    if x.len() < 2 {
        return Err(HumanLoadError::TooShort { field: "spinal input", len: x.len(), min: 2 });
    }
    let mut lowpass = butterworth4_lowpass(ANTI_ALIAS_HZ, rate_hz);
    let mut filtered = vec![0.0; x.len()];
    lowpass.process_slice(x, &mut filtered);
    let step = rate_hz / SPINAL_RATE_HZ; // input samples per output sample
    let count = (((x.len() - 1) as f64) / step).floor() as usize + 1;
    Ok((0..count)
        .map(|j| {
            let position = j as f64 * step;
            let i = (position.floor() as usize).min(x.len() - 1);
            let frac = position - i as f64;
            match filtered.get(i + 1) {
                Some(next) => filtered[i] + frac * (next - filtered[i]),
                None => filtered[i],
            }
        })
        .collect())
}

/// Lumbar acceleration along x or y (m/s²) from the seat acceleration at 160 Hz (m/s²), from rest.
pub fn lumbar_response_horizontal(seat: &[f64]) -> Vec<f64> {
    let mut model = Cascade::new(vec![HORIZONTAL_SECTION], 1.0);
    let mut out = vec![0.0; seat.len()];
    model.process_slice(seat, &mut out);
    out
}

/// Lumbar acceleration along z (m/s²) from the seat acceleration at 160 Hz (m/s², without
/// gravity), by the standard's recurrent network, past values taken as zero before the start:
///
/// `u_j(t) = tanh(Σ_{k=1..4} w_kj a_lz(t-k) + Σ_{k=5..12} w_kj a_sz(t-k+4) + w_13j)`,
/// `a_lz(t) = Σ_{j=1..7} W_j u_j(t) + W_8`.
pub fn lumbar_response_vertical(seat: &[f64]) -> Vec<f64> {
    let w = &VERTICAL_HIDDEN_WEIGHTS;
    let out_w = &VERTICAL_OUTPUT_WEIGHTS;
    let mut past_response = [0.0_f64; 4]; // a_lz(t-1), ..., a_lz(t-4)
    let mut past_seat = [0.0_f64; 8]; // a_sz(t-1), ..., a_sz(t-8)
    let mut out = Vec::with_capacity(seat.len());
    for &a in seat {
        let mut response = out_w[7];
        for j in 0..7 {
            let mut sum = w[12][j];
            for (k, y) in past_response.iter().enumerate() {
                sum += w[k][j] * y;
            }
            for (k, s) in past_seat.iter().enumerate() {
                sum += w[4 + k][j] * s;
            }
            response += out_w[j] * sum.tanh();
        }
        past_response.rotate_right(1);
        past_response[0] = response;
        past_seat.rotate_right(1);
        past_seat[0] = a;
        out.push(response);
    }
    out
}

/// Which peaks of a lumbar response count towards its dose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PeakSign {
    /// Both signs, by magnitude (x and y).
    Both,
    /// Positive peaks only (z: compression of the spine).
    Positive,
}

/// Peaks of `response`: the largest |value| of each run of samples of one sign between zero
/// crossings (exact zeros neither end a run nor start one); the run at the end of the record
/// counts too. With [`PeakSign::Positive`] only runs above zero count.
pub fn response_peaks(response: &[f64], sign: PeakSign) -> Vec<f64> {
    let mut peaks = Vec::new();
    let mut run: Option<(bool, f64)> = None; // (positive, largest magnitude so far)
    let close = |positive: bool, magnitude: f64, peaks: &mut Vec<f64>| {
        if positive || sign == PeakSign::Both {
            peaks.push(magnitude);
        }
    };
    for &v in response {
        if v == 0.0 {
            continue;
        }
        let positive = v > 0.0;
        run = match run {
            Some((p, m)) if p == positive => Some((p, m.max(v.abs()))),
            Some((p, m)) => {
                close(p, m, &mut peaks);
                Some((positive, v.abs()))
            }
            None => Some((positive, v.abs())),
        };
    }
    if let Some((p, m)) = run {
        close(p, m, &mut peaks);
    }
    peaks
}

/// Acceleration dose `D = (Σ A_i⁶)^(1/6)` (m/s²) of a lumbar response.
pub fn acceleration_dose(response: &[f64], sign: PeakSign) -> f64 {
    dose_of_peaks(&response_peaks(response, sign))
}

/// `(Σ A_i⁶)^(1/6)` (m/s²) of response peaks `A_i`.
fn dose_of_peaks(peaks: &[f64]) -> f64 {
    peaks.iter().map(|a| a.powi(6)).sum::<f64>().powf(1.0 / 6.0)
}

/// Per-axis values keyed "x", "y", "z": the workspace's shared per-axis type.
pub use numerics::per_axis::PerAxis;

/// How S_ed compares with the standard's guidance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SedRisk {
    /// S_ed < 0.5 MPa: low probability of an adverse health effect.
    Low,
    /// 0.5 ≤ S_ed ≤ 0.8 MPa.
    Moderate,
    /// S_ed > 0.8 MPa: high probability of an adverse health effect.
    High,
}

impl SedRisk {
    pub fn of(sed_mpa: f64) -> Self {
        match crate::exposure::Zone::of(sed_mpa, (SED_LOW_MPA, SED_HIGH_MPA)) {
            crate::exposure::Zone::Below => SedRisk::Low,
            crate::exposure::Zone::Within => SedRisk::Moderate,
            crate::exposure::Zone::Above => SedRisk::High,
        }
    }
}

/// The ISO 2631-5:2004 evaluation of one record; the `spinal` object of a comfort report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpinalDose {
    /// Standard and edition the models come from.
    pub standard: &'static str,
    /// Peaks counted per axis (z: compression peaks only).
    pub peak_count: PerAxis<usize>,
    /// Largest counted peak of the lumbar response per axis (m/s²).
    pub max_peak: PerAxis<f64>,
    /// Acceleration dose `D_k = (Σ A_ik⁶)^(1/6)` over the record (m/s²).
    pub acceleration_dose: PerAxis<f64>,
    /// Record length t_m (s).
    pub measured_s: f64,
    /// Daily exposure t_d (s).
    pub exposure_s: f64,
    /// Daily dose `D_kd = D_k (t_d/t_m)^(1/6)` (m/s²).
    pub daily_dose: PerAxis<f64>,
    /// `S_ed = (Σ_k (m_k D_kd)⁶)^(1/6)` (MPa).
    pub sed_mpa: f64,
    /// Guidance limits (MPa): below the first a low, above the second a high probability of an
    /// adverse health effect.
    pub sed_low_mpa: f64,
    pub sed_high_mpa: f64,
    pub sed_risk: SedRisk,
}

/// Spinal response, doses and S_ed of a seated person's seat record (accelerations in m/s²
/// without gravity at `rate_hz` ≥ 160 Hz, all finite, ax and ay as long as az), the record
/// standing for `exposure_s` seconds of exposure a day.
pub fn spinal_dose(
    ax: &[f64],
    ay: &[f64],
    az: &[f64],
    rate_hz: f64,
    exposure_s: f64,
) -> Result<SpinalDose, HumanLoadError> {
    check_exposure(exposure_s)?;
    LumbarResponses::of(ax, ay, az, rate_hz)?.dose(exposure_s)
}

fn check_exposure(exposure_s: f64) -> Result<(), HumanLoadError> {
    if !(exposure_s.is_finite() && exposure_s > 0.0) {
        return Err(HumanLoadError::NotPositive { field: "exposure_s", value: exposure_s });
    }
    Ok(())
}

/// The lumbar responses of a seat record at [`SPINAL_RATE_HZ`]: x and y by
/// [`lumbar_response_horizontal`], z by [`lumbar_response_vertical`]. The record's dose
/// ([`LumbarResponses::dose`]) and each shock's ([`LumbarResponses::window_doses`]) are read off
/// the same responses, which are worth computing only once: the z network is most of the cost.
#[derive(Debug, Clone, PartialEq)]
pub struct LumbarResponses {
    /// x, y and z, each with the peaks that count towards its dose (z: compression only).
    axes: [(Vec<f64>, PeakSign); 3],
    /// Seat samples the responses come from.
    samples: usize,
    /// s, the record's length t_m.
    measured_s: f64,
}

impl LumbarResponses {
    /// The responses to a seat record (accelerations in m/s² without gravity at `rate_hz` ≥ 160
    /// Hz, all finite, ax and ay as long as az).
    pub fn of(ax: &[f64], ay: &[f64], az: &[f64], rate_hz: f64) -> Result<Self, HumanLoadError> {
        // A non-finite sample must not get through: the responses are NaN from there on, and the
        // z peak search (compression only) drops a NaN run like a tension run, so S_ed would come
        // out finite but cover only the record before it.
        for (field, x) in [("az", az), ("ax", ax), ("ay", ay)] {
            check_samples(field, x, az.len())?;
        }
        let axes = [
            (lumbar_response_horizontal(&resample_to_spinal_rate(ax, rate_hz)?), PeakSign::Both),
            (lumbar_response_horizontal(&resample_to_spinal_rate(ay, rate_hz)?), PeakSign::Both),
            (lumbar_response_vertical(&resample_to_spinal_rate(az, rate_hz)?), PeakSign::Positive),
        ];
        Ok(Self { axes, samples: az.len(), measured_s: az.len() as f64 / rate_hz })
    }

    /// Seat samples the responses come from.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The record's doses and S_ed, the record standing for `exposure_s` seconds a day.
    pub fn dose(&self, exposure_s: f64) -> Result<SpinalDose, HumanLoadError> {
        check_exposure(exposure_s)?;
        let peaks: Vec<Vec<f64>> = self.axes.iter().map(|(r, s)| response_peaks(r, *s)).collect();
        let dose = dose_of_peaks;
        let max = numerics::stats::max_abs;
        let measured_s = self.measured_s;
        let scale = (exposure_s / measured_s).powf(1.0 / 6.0);
        let d = [dose(&peaks[0]), dose(&peaks[1]), dose(&peaks[2])];
        let dd = d.map(|v| v * scale);
        let sed_mpa = compression_dose_mpa(dd);
        if !sed_mpa.is_finite() {
            return Err(HumanLoadError::Diverged { field: "sed_mpa", time_s: measured_s });
        }
        Ok(SpinalDose {
            standard: "ISO 2631-5:2004",
            peak_count: PerAxis { x: peaks[0].len(), y: peaks[1].len(), z: peaks[2].len() },
            max_peak: PerAxis { x: max(&peaks[0]), y: max(&peaks[1]), z: max(&peaks[2]) },
            acceleration_dose: PerAxis { x: d[0], y: d[1], z: d[2] },
            measured_s,
            exposure_s,
            daily_dose: PerAxis { x: dd[0], y: dd[1], z: dd[2] },
            sed_mpa,
            sed_low_mpa: SED_LOW_MPA,
            sed_high_mpa: SED_HIGH_MPA,
            sed_risk: SedRisk::of(sed_mpa),
        })
    }

    /// Acceleration doses (x, y, z; m/s²) of the responses' samples from `start_s` to `end_s`:
    /// the peaks inside the window, carrying what came before it.
    pub fn window_doses(&self, start_s: f64, end_s: f64) -> [f64; 3] {
        self.axes.each_ref().map(|(response, sign)| {
            let j0 = ((start_s * SPINAL_RATE_HZ).ceil() as usize).min(response.len());
            let j1 = ((end_s * SPINAL_RATE_HZ).floor() as usize + 1).min(response.len());
            acceleration_dose(&response[j0..j1], *sign)
        })
    }
}

/// `(Σ_k (m_k D_k)⁶)^(1/6)` (MPa) of the doses `D_k` (m/s²) of x, y and z.
pub fn compression_dose_mpa(doses: [f64; 3]) -> f64 {
    doses.iter().zip(STRESS_FACTORS_MPA).map(|(v, m)| (m * v).powi(6)).sum::<f64>().powf(1.0 / 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn peaks_between_zero_crossings_by_sign() {
        let r = [0.0, 1.0, 0.5, -2.0, -1.0, 0.0, -0.5, 3.0, 2.0];
        assert_eq!(response_peaks(&r, PeakSign::Both), vec![1.0, 2.0, 3.0]);
        assert_eq!(response_peaks(&r, PeakSign::Positive), vec![1.0, 3.0]);
        // D = (1 + 3⁶)^(1/6) for z; (1 + 2⁶ + 3⁶)^(1/6) for x, y.
        assert!((acceleration_dose(&r, PeakSign::Positive) - 730f64.powf(1.0 / 6.0)).abs() < 1e-12);
        assert!((acceleration_dose(&r, PeakSign::Both) - 794f64.powf(1.0 / 6.0)).abs() < 1e-12);
        assert!(response_peaks(&[0.0; 4], PeakSign::Both).is_empty());
    }

    #[test]
    fn horizontal_model_is_the_oscillator_it_claims() {
        // Poles e^{pT} of s² + 2ζω s + ω²: |z|² = a2 = e^{-2ζωT}, a1 = -2 e^{-ζωT} cos(ω_d T).
        let (w, zeta, t) =
            (2.0 * PI * HORIZONTAL_NATURAL_FREQUENCY_HZ, HORIZONTAL_DAMPING_RATIO, 1.0 / 160.0);
        let s = HORIZONTAL_SECTION;
        assert!((s.a2 - (-2.0 * zeta * w * t).exp()).abs() < 2e-5, "{}", s.a2);
        let wd = w * (1.0 - zeta * zeta).sqrt();
        assert!((s.a1 + 2.0 * (-zeta * w * t).exp() * (wd * t).cos()).abs() < 2e-5, "{}", s.a1);
        // Transmissibility 1 at DC: the lumbar spine follows the seat slowly.
        assert!((s.response(0.0, 160.0).norm() - 1.0).abs() < 2e-4);
    }

    #[test]
    fn vertical_network_rests_near_zero_without_input() {
        let y = lumbar_response_vertical(&[0.0; 800]);
        // The published weights balance to a fixed point within 0.03 m/s² of zero: a typo in
        // the bias row or the output weights would move it by metres per second squared.
        assert!(y[799].abs() < 0.03, "{}", y[799]);
        assert!((y[799] - y[798]).abs() < 1e-12);
    }

    #[test]
    fn vertical_network_resonates_where_the_seated_spine_does() {
        // Seated-human vertical seat-to-spine transmissibility peaks at 4–6 Hz (the principal
        // whole-body resonance; Griffin, Handbook of Human Vibration, 1990); the network must too.
        let amplitude = |f: f64| {
            let seat: Vec<f64> = (0..3200).map(|i| (2.0 * PI * f * i as f64 / 160.0).sin()).collect();
            let y = lumbar_response_vertical(&seat);
            let tail = &y[1600..];
            let (lo, hi) = tail.iter().fold((f64::MAX, f64::MIN), |(l, h), &v| (l.min(v), h.max(v)));
            0.5 * (hi - lo)
        };
        let freqs = [1.0, 2.0, 3.0, 4.0, 4.5, 5.0, 5.5, 6.0, 8.0, 12.0];
        let amps: Vec<f64> = freqs.iter().map(|&f| amplitude(f)).collect();
        let (i_max, a_max) =
            amps.iter().enumerate().fold((0, 0.0), |b, (i, &a)| if a > b.1 { (i, a) } else { b });
        assert!((4.0..=6.0).contains(&freqs[i_max]), "peak at {} Hz: {amps:?}", freqs[i_max]);
        assert!(a_max > 1.3 * amps[0], "{amps:?}");
    }

    #[test]
    fn resampling_keeps_a_slow_sine_and_the_160_hz_rate_is_passed_through() {
        let rate = 1000.0;
        let f = 2.0;
        let x: Vec<f64> = (0..5000).map(|i| (2.0 * PI * f * i as f64 / rate).sin()).collect();
        let y = resample_to_spinal_rate(&x, rate).unwrap();
        assert_eq!(y.len(), 800); // t = 0 .. 4.99375 s
                                  // The 75 Hz Butterworth delays 2 Hz by its group delay ≈ 2.6131/(2π·75) s.
                                  // Group delay at DC of ω²/(s² + ω s/Q + ω²) is 1/(Q ω); 1/Q = 2 cos(π/8), 2 cos(3π/8).
        let delay = 2.0 * ((PI / 8.0).cos() + (3.0 * PI / 8.0).cos()) / (2.0 * PI * 75.0);
        for (j, v) in y.iter().enumerate().skip(160) {
            let expected = (2.0 * PI * f * (j as f64 / 160.0 - delay)).sin();
            assert!((v - expected).abs() < 2e-3, "{j}: {v} vs {expected}");
        }
        assert_eq!(resample_to_spinal_rate(&x, 160.0).unwrap(), x);
        assert!(resample_to_spinal_rate(&x, 100.0).is_err());
    }

    #[test]
    fn daily_dose_scales_with_the_sixth_root_of_time() {
        let rate = 400.0;
        let n = 4000;
        let bump = |i: usize| {
            let t = (i % 400) as f64 / rate; // one 0.1 s half-sine bump a second
            if t < 0.1 {
                15.0 * (PI * t / 0.1).sin()
            } else {
                0.0
            }
        };
        let az: Vec<f64> = (0..n).map(bump).collect();
        let ax: Vec<f64> = az.iter().map(|v| 0.3 * v).collect();
        let zero = vec![0.0; n];
        let record = n as f64 / rate;
        let a = spinal_dose(&ax, &zero, &az, rate, record).unwrap();
        let b = spinal_dose(&ax, &zero, &az, rate, 64.0 * record).unwrap();
        assert!((b.daily_dose.z - 2.0 * a.daily_dose.z).abs() < 1e-9 * a.daily_dose.z);
        assert!((b.sed_mpa - 2.0 * a.sed_mpa).abs() < 1e-9 * a.sed_mpa);
        // Each bump gives one large compression peak and smaller ones as the response rings out.
        assert!(a.peak_count.z >= 10, "{}", a.peak_count.z);
        assert_eq!(a.acceleration_dose.y, 0.0);
        let expected = ((0.015 * a.daily_dose.x).powi(6) + (0.032 * a.daily_dose.z).powi(6)).powf(1.0 / 6.0);
        assert!((a.sed_mpa - expected).abs() < 1e-12);
    }

    /// Called directly (not through `evaluate`), a non-finite sample is refused with its axis and
    /// index, as `evaluate` refuses it, instead of being dropped by the peak search.
    #[test]
    fn a_non_finite_sample_is_refused_naming_axis_and_index() {
        let rate = 400.0;
        let az: Vec<f64> = (0..2000).map(|i| (2.0 * PI * 4.0 * i as f64 / rate).sin()).collect();
        let zero = vec![0.0; az.len()];
        let mut ay = zero.clone();
        ay[700] = f64::NAN;
        assert_eq!(
            spinal_dose(&zero, &ay, &az, rate, 3600.0),
            Err(HumanLoadError::NonFinite { field: "ay", index: 700 })
        );
        let mut az_inf = az.clone();
        az_inf[3] = f64::INFINITY;
        assert_eq!(
            spinal_dose(&zero, &zero, &az_inf, rate, 3600.0),
            Err(HumanLoadError::NonFinite { field: "az", index: 3 })
        );
        let mut ax = zero.clone();
        ax[1999] = f64::NEG_INFINITY;
        assert_eq!(
            spinal_dose(&ax, &zero, &az, rate, 3600.0),
            Err(HumanLoadError::NonFinite { field: "ax", index: 1999 })
        );
        assert!(spinal_dose(&zero, &zero, &az, rate, 3600.0).is_ok());
    }

    #[test]
    fn risk_levels() {
        assert_eq!(SedRisk::of(0.49), SedRisk::Low);
        assert_eq!(SedRisk::of(0.5), SedRisk::Moderate);
        assert_eq!(SedRisk::of(0.8), SedRisk::Moderate);
        assert_eq!(SedRisk::of(0.81), SedRisk::High);
    }
}
