//! How faithfully the platform delivers the vehicle's motion cues.
//!
//! Per channel (specific force x, y, z and angular velocity x, y, z, all in the driver's frame),
//! comparing the vehicle's signal with the one the platform delivers, which includes the
//! gravity component of tilt (f = Rᵀ·(a + g·ẑ)):
//! - correlation of the mean-removed signals,
//! - RMS of the difference,
//! - gain and delay of the platform relative to the vehicle at the vehicle signal's dominant
//!   frequencies (Welch cross-spectrum H = Sxy/Sxx; delay = −arg H / 2πf),
//! - the adequacy K = max(0, 1 − RMS(platform − vehicle) / RMS(still − vehicle)), where "still"
//!   is what a motionless platform delivers (f = (0, 0, g), ω = 0): K = 1 for a perfect cue, 0
//!   for one no better than no motion. Evaluated on the perceived signals (through the
//!   vestibular models of [`crate::vestibular`]) and on the raw signals.
//!
//! The coefficient of adequacy is the mean of the perceived K over the channels the vehicle
//! excites (RMS(still − vehicle) above 1e-6).

use serde::Serialize;

use crate::pose::{body_rate_from_euler_rates, difference_points, mat_t_vec, Pose};
use crate::vestibular;
use numerics::spectrum::welch_cross;

pub const CHANNEL_NAMES: [&str; 6] = ["fx", "fy", "fz", "wx", "wy", "wz"];

/// Gain and delay at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrequencyPoint {
    /// Hz
    pub frequency: f64,
    /// 1, |Sxy/Sxx|.
    pub gain: f64,
    /// s, positive when the platform lags.
    pub delay: f64,
    /// 1, magnitude-squared coherence.
    pub coherence: f64,
}

/// Fidelity of one channel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelFidelity {
    pub channel: &'static str,
    /// 1, correlation coefficient of the mean-removed signals (NaN when either is constant).
    pub correlation: f64,
    /// m/s² or rad/s, RMS of platform − vehicle.
    pub rms_error: f64,
    /// m/s² or rad/s, RMS of the vehicle signal relative to a still platform's.
    pub rms_vehicle: f64,
    /// Adequacy on the raw signals (None when the vehicle does not excite the channel).
    pub adequacy_raw: Option<f64>,
    /// Adequacy on the perceived (vestibular-filtered) signals.
    pub adequacy_perceived: Option<f64>,
    /// Up to three dominant frequencies of the vehicle signal.
    pub dominant: Vec<FrequencyPoint>,
}

/// Fidelity of a whole run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fidelity {
    pub channels: Vec<ChannelFidelity>,
    /// Mean perceived adequacy over the excited channels (0..1); NaN when none is excited.
    pub coefficient_of_adequacy: f64,
}

/// What the platform delivers at the driver: specific force (platform frame, m/s²) and angular
/// velocity (platform frame, rad/s), from the pose sequence by central differences.
pub fn delivered_signals(poses: &[Pose], dt: f64, gravity: f64) -> ([Vec<f64>; 3], [Vec<f64>; 3]) {
    let n = poses.len();
    let mut f: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; n]);
    let mut w: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; n]);
    let at = |i: usize| poses[i].to_array();
    for i in 0..n {
        let (prev, next, span) = difference_points(i, n, dt);
        let q = at(i);
        let qp = at(prev);
        let qn = at(next);
        let mut acc = [0.0; 3];
        if prev < i && next > i {
            for k in 0..3 {
                acc[k] = (qn[k] - 2.0 * q[k] + qp[k]) / (dt * dt);
            }
        }
        let rates = [(qn[3] - qp[3]) / span, (qn[4] - qp[4]) / span, (qn[5] - qp[5]) / span];
        let r = poses[i].rotation();
        let fi = mat_t_vec(&r, [acc[0], acc[1], acc[2] + gravity]);
        let wi = body_rate_from_euler_rates(q[3], q[4], rates);
        for k in 0..3 {
            f[k][i] = fi[k];
            w[k][i] = wi[k];
        }
    }
    (f, w)
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len().max(1) as f64
}

fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let (mx, my) = (mean(x), mean(y));
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    sxy / (sxx * syy).sqrt()
}

fn rms_diff(x: &[f64], y: &[f64]) -> f64 {
    (x.iter().zip(y).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / x.len().max(1) as f64).sqrt()
}

fn adequacy(vehicle: &[f64], platform: &[f64], still: &[f64]) -> Option<f64> {
    let reference = rms_diff(vehicle, still);
    if reference <= 1e-6 {
        return None;
    }
    Some((1.0 - rms_diff(platform, vehicle) / reference).max(0.0))
}

/// A Welch segment length for `n` samples at `fs` Hz: a power of two giving ≥ 8 averages for
/// long records, at most 20 s (finer resolution would only add variance at the washout's
/// frequencies) and no more than `n`.
fn segment_length(n: usize, fs: f64) -> usize {
    let quarter = (n / 4).max(16);
    let twenty_seconds = ((fs * 20.0) as usize).max(16);
    let wanted = quarter.min(twenty_seconds);
    let mut len = 16;
    while len * 2 <= wanted && len * 2 <= n {
        len *= 2;
    }
    len.min(n)
}

fn dominant_points(vehicle: &[f64], platform: &[f64], fs: f64) -> Vec<FrequencyPoint> {
    if vehicle.len() < 32 {
        return Vec::new();
    }
    let Ok(s) = welch_cross(vehicle, platform, 1.0 / fs, segment_length(vehicle.len(), fs)) else {
        return Vec::new();
    };
    let total: f64 = s.pxx.iter().skip(1).sum();
    if total <= 0.0 {
        return Vec::new();
    }
    let transfer = s.transfer();
    let coherence = s.coherence();
    // Local maxima of Pxx (DC excluded), strongest first, holding ≥ 1 % of the power.
    let mut peaks: Vec<usize> = (1..s.pxx.len().saturating_sub(1))
        .filter(|&k| s.pxx[k] >= s.pxx[k - 1] && s.pxx[k] > s.pxx[k + 1] && s.pxx[k] >= 0.01 * total)
        .collect();
    peaks.sort_by(|&a, &b| s.pxx[b].total_cmp(&s.pxx[a]));
    peaks
        .into_iter()
        .take(3)
        .map(|k| {
            let frequency = s.frequencies[k];
            FrequencyPoint {
                frequency,
                gain: transfer[k].norm(),
                delay: -transfer[k].arg() / (2.0 * std::f64::consts::PI * frequency),
                coherence: coherence[k],
            }
        })
        .collect()
}

/// Fidelity of the platform poses `poses` against the vehicle's `specific_force` and
/// `angular_velocity` (hull frame), all sampled every `dt` s.
pub fn evaluate(
    specific_force: &[Vec<f64>; 3],
    angular_velocity: &[Vec<f64>; 3],
    poses: &[Pose],
    dt: f64,
    gravity: f64,
) -> Fidelity {
    let n = poses.len();
    let (pf, pw) = delivered_signals(poses, dt, gravity);
    let fs = 1.0 / dt;
    let mut channels = Vec::with_capacity(6);
    for c in 0..6 {
        let (vehicle, platform, still_value) = if c < 3 {
            (&specific_force[c][..n], &pf[c][..], if c == 2 { gravity } else { 0.0 })
        } else {
            (&angular_velocity[c - 3][..n], &pw[c - 3][..], 0.0)
        };
        let still = vec![still_value; n];
        let model = || if c < 3 { vestibular::otolith(dt) } else { vestibular::canal(dt) };
        let perceived_vehicle = vestibular::filtered(model(), vehicle);
        let perceived_platform = vestibular::filtered(model(), platform);
        let perceived_still = vestibular::filtered(model(), &still);
        channels.push(ChannelFidelity {
            channel: CHANNEL_NAMES[c],
            correlation: correlation(vehicle, platform),
            rms_error: rms_diff(platform, vehicle),
            rms_vehicle: rms_diff(vehicle, &still),
            adequacy_raw: adequacy(vehicle, platform, &still),
            adequacy_perceived: adequacy(&perceived_vehicle, &perceived_platform, &perceived_still),
            dominant: dominant_points(vehicle, platform, fs),
        });
    }
    let excited: Vec<f64> = channels.iter().filter_map(|c| c.adequacy_perceived).collect();
    let coefficient_of_adequacy =
        if excited.is_empty() { f64::NAN } else { excited.iter().sum::<f64>() / excited.len() as f64 };
    Fidelity { channels, coefficient_of_adequacy }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_static_tilt_delivers_g_sin_theta() {
        // Independent: a platform held at pitch −θ delivers f_x = g·sin θ, f_z = g·cos θ.
        let theta: f64 = 0.1;
        let poses = vec![Pose { pitch: -theta, ..Pose::NEUTRAL }; 10];
        let (f, w) = delivered_signals(&poses, 0.01, 9.81);
        assert!((f[0][5] - 9.81 * theta.sin()).abs() < 1e-12);
        assert!((f[2][5] - 9.81 * theta.cos()).abs() < 1e-12);
        assert!(w[1][5].abs() < 1e-12);
    }

    #[test]
    fn a_perfect_platform_scores_one_and_a_still_one_zero() {
        let dt = 0.01;
        let n = 4000;
        // Vehicle: 1 Hz heave oscillation of amplitude 0.01 m; the platform reproduces it exactly.
        let w = 2.0 * std::f64::consts::PI;
        let poses: Vec<Pose> =
            (0..n).map(|i| Pose { heave: 0.01 * (w * i as f64 * dt).sin(), ..Pose::NEUTRAL }).collect();
        let (f, rates) = delivered_signals(&poses, dt, 9.81);
        let perfect = evaluate(&f, &rates, &poses, dt, 9.81);
        assert!((perfect.coefficient_of_adequacy - 1.0).abs() < 1e-9, "{perfect:?}");
        let fz = &perfect.channels[2];
        assert!((fz.dominant[0].frequency - 1.0).abs() < 0.1);
        assert!((fz.dominant[0].gain - 1.0).abs() < 1e-6 && fz.dominant[0].delay.abs() < 1e-6);
        let still = vec![Pose::NEUTRAL; n];
        let none = evaluate(&f, &rates, &still, dt, 9.81);
        assert!(none.coefficient_of_adequacy.abs() < 1e-9);
        // Independent of how the delivered signals are computed: a platform moving half the
        // heave delivers half the vertical acceleration (the second derivative is linear), in
        // phase, so the measured gain is 0.5 with no delay.
        let half: Vec<Pose> = poses.iter().map(|p| Pose { heave: 0.5 * p.heave, ..*p }).collect();
        let halved = evaluate(&f, &rates, &half, dt, 9.81);
        let fz = &halved.channels[2].dominant[0];
        assert!((fz.gain - 0.5).abs() < 1e-6 && fz.delay.abs() < 1e-6, "{fz:?}");
    }
}
