//! The whole evaluation of a driver's seat record in one call: [`evaluate`].

use numerics::per_axis::PerAxis;
use serde::Serialize;

use crate::absorbed_power::{absorbed_power, NRMM_LIMIT_W};
use crate::exposure::{
    caution_zone_rms, comfort_reaction, daily_assumption, Zone, EIGHT_HOURS_S, EU_ACTION_A8, EU_ACTION_VDV,
    EU_LIMIT_A8, EU_LIMIT_VDV, HGCZ_VDV,
};
use crate::metrics::AxisMetrics;
use crate::shock::{nrmm_peak_vertical_g, shock_events, ShockEvent, ShockWindow, NRMM_PEAK_LIMIT_G};
use crate::spinal::{LumbarResponses, SpinalDose};
use crate::weighting::Weighting;
use crate::HumanLoadError;

/// Seat signals sampled at a common rate, ISO 2631 axes (x forward, y left, z up).
#[derive(Debug, Clone, Copy)]
pub struct SeatSignals<'a> {
    /// Sample rate (Hz), at least 200.
    pub rate_hz: f64,
    /// Seat-surface acceleration along x, without gravity (m/s²).
    pub ax: &'a [f64],
    /// Seat-surface acceleration along y, without gravity (m/s²).
    pub ay: &'a [f64],
    /// Seat-surface acceleration along z, without gravity (m/s²).
    pub az: &'a [f64],
    /// Angular velocity about x, roll (rad/s), if measured.
    pub wx: Option<&'a [f64]>,
    /// Angular velocity about y, pitch (rad/s), if measured.
    pub wy: Option<&'a [f64]>,
    /// Angular velocity about z, yaw (rad/s), if measured.
    pub wz: Option<&'a [f64]>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Posture {
    #[default]
    Seated,
    Standing,
}

/// How to judge the record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    pub posture: Posture,
    /// Daily exposure the record stands for (s), for A(8), the exposure VDV and the caution zone.
    pub exposure_s: f64,
}

impl Default for Evaluation {
    fn default() -> Self {
        Self { posture: Posture::Seated, exposure_s: EIGHT_HOURS_S }
    }
}

impl Evaluation {
    pub fn validate(&self) -> Result<(), HumanLoadError> {
        if !(self.exposure_s.is_finite() && self.exposure_s > 0.0) {
            return Err(HumanLoadError::NotPositive { field: "exposure_s", value: self.exposure_s });
        }
        Ok(())
    }
}

/// Per-axis metrics keyed "x", "y", "z".
pub type Axes = PerAxis<AxisMetrics>;

/// `sqrt(Σ (k a_w)²)` over the three axes.
fn total_value(axes: &Axes) -> f64 {
    axes.named().into_iter().map(|(_, m)| (m.axis_factor * m.weighted_rms).powi(2)).sum::<f64>().sqrt()
}

/// 2002/44/EC classification of a daily exposure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EuLevel {
    BelowActionValue,
    AboveActionValue,
    AboveLimitValue,
}

impl EuLevel {
    fn of(value: f64, action: f64, limit: f64) -> Self {
        if value > limit {
            EuLevel::AboveLimitValue
        } else if value > action {
            EuLevel::AboveActionValue
        } else {
            EuLevel::BelowActionValue
        }
    }
}

/// Health evaluation (ISO 2631-1 §7 and Annex B; 2002/44/EC): axis factors 1.4, 1.4, 1 on Wd, Wd,
/// Wk; the dominant axis is the one with the largest `k a_w`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Health {
    /// Axis with the largest k·a_w ("x", "y" or "z").
    pub dominant_axis: &'static str,
    /// k·a_w of the dominant axis (m/s²).
    pub weighted_rms: f64,
    /// k·VDV of the dominant-VDV axis over the record (m/s^1.75).
    pub vdv: f64,
    /// Vibration total value with the health factors (m/s²).
    pub vibration_total_value: f64,
    /// Daily exposure duration (s).
    pub exposure_s: f64,
    /// The same in hours: what A(8), the daily VDV and S_ed assume.
    pub daily_exposure_h: f64,
    /// The sentence that goes with every daily figure: the record is taken to repeat for
    /// `daily_exposure_h` a day.
    pub daily_assumption: String,
    /// Daily exposure A(8) = k·a_w sqrt(T/8 h) of the dominant axis (m/s²).
    pub a8: f64,
    /// k·VDV scaled to the daily exposure, VDV (T/T_record)^¼ (m/s^1.75).
    pub vdv_exposure: f64,
    /// Annex B eq. (B.1) caution zone for the exposure duration (seated only; null standing).
    pub caution_zone_rms: Option<Zone>,
    /// Annex B caution zone in VDV, 8.5–17 m/s^1.75 (seated only; null standing).
    pub caution_zone_vdv: Option<Zone>,
    /// A(8) against 0.5 (action) and 1.15 m/s² (limit).
    pub eu_a8: EuLevel,
    /// Exposure VDV against 9.1 (action) and 21 m/s^1.75 (limit).
    pub eu_vdv: EuLevel,
}

/// Everything [`evaluate`] finds; serialises to the `comfort` object of `summary.json` and to
/// `trackride comfort --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComfortReport {
    pub posture: Posture,
    /// Sample rate (Hz).
    pub rate_hz: f64,
    /// Record length (s).
    pub duration_s: f64,
    /// Translational axes, comfort factors (1, 1, 1): Wd, Wd, Wk.
    pub axes: Axes,
    /// Rotational axes (We on angular acceleration; factors 0.63, 0.4, 0.2 m/rad), seated and only
    /// when all three angular velocities are given; otherwise null.
    pub rotation: Option<Axes>,
    /// Comfort vibration total value over translational and (if present) rotational axes (m/s²).
    pub vibration_total_value: f64,
    /// ISO 2631-1 Annex C reaction to `vibration_total_value`.
    pub comfort: String,
    pub health: Health,
    /// Motion sickness dose value of z, Wf, `(∫ a_wf² dt)^½` (m/s^1.5) over the record.
    pub motion_sickness_dose_value: f64,
    /// Vertical absorbed power (W), Pradko & Lee.
    pub absorbed_power_w: f64,
    /// NRMM absorbed power limit (W).
    pub absorbed_power_limit_w: f64,
    /// Largest |a_z| after a 30 Hz low pass (g).
    pub peak_vertical_g: f64,
    /// NRMM peak limit (g).
    pub peak_vertical_limit_g: f64,
    /// ISO 2631-5:2004 spinal response to multiple shocks: doses per axis and S_ed for the daily
    /// exposure `health.exposure_s` (seated only, as the standard's models are; null standing).
    pub spinal: Option<SpinalDose>,
    /// The shocks of the record one by one, not scaled to a day ([`crate::shock::shock_events`]);
    /// empty unless the caller names where they are ([`evaluate_seat_record`]).
    pub shocks: Vec<ShockEvent>,
}

const COMFORT_ROTATION_FACTORS: [f64; 3] = [0.63, 0.4, 0.2];
const HEALTH_FACTORS: [f64; 3] = [1.4, 1.4, 1.0];

/// `x` has `expected` samples, all finite; the error names `field` (and the first bad index).
pub(crate) fn check_samples(field: &'static str, x: &[f64], expected: usize) -> Result<(), HumanLoadError> {
    if x.len() != expected {
        return Err(HumanLoadError::LengthMismatch { field, len: x.len(), expected });
    }
    if let Some(index) = x.iter().position(|v| !v.is_finite()) {
        return Err(HumanLoadError::NonFinite { field, index });
    }
    Ok(())
}

/// Angular acceleration from angular velocity by central differences (one-sided at the ends).
/// The magnitude error is `1 - sin(ωT)/(ωT) ≈ (ωT)²/6`: 0.07 % at 2 Hz and 1.6 % at 10 Hz for a
/// 200 Hz rate, where We has already fallen to 0.1.
pub fn differentiate(w: &[f64], rate_hz: f64) -> Vec<f64> {
    let n = w.len();
    (0..n)
        .map(|i| match i {
            0 => (w[1] - w[0]) * rate_hz,
            _ if i == n - 1 => (w[n - 1] - w[n - 2]) * rate_hz,
            _ => (w[i + 1] - w[i - 1]) * 0.5 * rate_hz,
        })
        .collect()
}

fn axis(weighting: Weighting, factor: f64, x: &[f64], rate_hz: f64) -> Result<AxisMetrics, HumanLoadError> {
    let weighted = weighting.filter(rate_hz)?.apply(x);
    Ok(AxisMetrics::of_weighted(weighting, factor, &weighted, rate_hz))
}

/// Evaluates a seat record: ISO 2631-1 metrics per axis, comfort, health, motion sickness,
/// absorbed power, the NRMM peak and the ISO 2631-5 spinal dose S_ed.
pub fn evaluate(signals: &SeatSignals, evaluation: &Evaluation) -> Result<ComfortReport, HumanLoadError> {
    evaluate_with_responses(signals, evaluation).map(|(report, _)| report)
}

/// [`evaluate`], with the lumbar responses behind the spinal dose (seated only), which the
/// shocks' doses are read off too.
fn evaluate_with_responses(
    signals: &SeatSignals,
    evaluation: &Evaluation,
) -> Result<(ComfortReport, Option<LumbarResponses>), HumanLoadError> {
    evaluation.validate()?;
    let rate = signals.rate_hz;
    if !(rate.is_finite() && rate >= Weighting::Wk.min_rate_hz()) {
        return Err(HumanLoadError::SampleRate { rate_hz: rate, min_hz: Weighting::Wk.min_rate_hz() });
    }
    let n = signals.az.len();
    if n < 2 {
        return Err(HumanLoadError::TooShort { field: "az", len: n, min: 2 });
    }
    check_samples("az", signals.az, n)?;
    check_samples("ax", signals.ax, n)?;
    check_samples("ay", signals.ay, n)?;
    for (field, w) in [("wx", signals.wx), ("wy", signals.wy), ("wz", signals.wz)] {
        if let Some(w) = w {
            check_samples(field, w, n)?;
        }
    }

    let axes = Axes {
        x: axis(Weighting::Wd, 1.0, signals.ax, rate)?,
        y: axis(Weighting::Wd, 1.0, signals.ay, rate)?,
        z: axis(Weighting::Wk, 1.0, signals.az, rate)?,
    };
    let rotation = match (evaluation.posture, signals.wx, signals.wy, signals.wz) {
        (Posture::Seated, Some(wx), Some(wy), Some(wz)) => {
            let [kx, ky, kz] = COMFORT_ROTATION_FACTORS;
            Some(Axes {
                x: axis(Weighting::We, kx, &differentiate(wx, rate), rate)?,
                y: axis(Weighting::We, ky, &differentiate(wy, rate), rate)?,
                z: axis(Weighting::We, kz, &differentiate(wz, rate), rate)?,
            })
        }
        _ => None,
    };
    let rotational_sq = rotation.as_ref().map_or(0.0, |r| total_value(r).powi(2));
    let vibration_total_value = (total_value(&axes).powi(2) + rotational_sq).sqrt();

    let duration_s = n as f64 / rate;
    let health = health(&axes, duration_s, evaluation);

    let responses = match evaluation.posture {
        Posture::Seated => Some(LumbarResponses::of(signals.ax, signals.ay, signals.az, rate)?),
        Posture::Standing => None,
    };
    let wf = Weighting::Wf.filter(rate)?.apply(signals.az);
    let motion_sickness_dose_value = (wf.iter().map(|v| v * v).sum::<f64>() / rate).sqrt();

    let report = ComfortReport {
        posture: evaluation.posture,
        rate_hz: rate,
        duration_s,
        comfort: comfort_reaction(vibration_total_value),
        vibration_total_value,
        axes,
        rotation,
        health,
        motion_sickness_dose_value,
        absorbed_power_w: absorbed_power(signals.az, rate),
        absorbed_power_limit_w: NRMM_LIMIT_W,
        peak_vertical_g: nrmm_peak_vertical_g(signals.az, rate),
        peak_vertical_limit_g: NRMM_PEAK_LIMIT_G,
        spinal: match &responses {
            Some(responses) => Some(responses.dose(evaluation.exposure_s)?),
            None => None,
        },
        shocks: Vec::new(),
    };
    for (field, v) in [
        ("vibration_total_value", report.vibration_total_value),
        ("absorbed_power_w", report.absorbed_power_w),
        ("peak_vertical_g", report.peak_vertical_g),
    ] {
        if !v.is_finite() {
            return Err(HumanLoadError::Diverged { field, time_s: duration_s });
        }
    }
    Ok((report, responses))
}

/// An acceleration channel about rest: its first sample (the static specific force, gravity for
/// z) subtracted from every sample. Only for accelerations: angular velocities are evaluated as
/// they are.
pub fn about_rest(acceleration: &[f64]) -> Vec<f64> {
    let rest = acceleration.first().copied().unwrap_or(0.0);
    acceleration.iter().map(|x| x - rest).collect()
}

/// A driver's-seat record as a ride simulation gives it, evaluated: accelerations as specific
/// force in the seat's axes (m/s², z reads +9.81 at rest) and optionally angular velocities
/// (rad/s), all at `rate_hz`, starting at rest.
///
/// The static specific force (each acceleration's first sample, [`about_rest`]) is removed first:
/// human-load evaluates vibration about rest, and a weighting's high pass would otherwise ring on
/// the switch-on step. Then [`evaluate`], and the shocks in `shock_windows` one by one (seated
/// only, as ISO 2631-5's models are).
pub fn evaluate_seat_record(
    rate_hz: f64,
    specific_force: [&[f64]; 3],
    angular_velocity: Option<[&[f64]; 3]>,
    evaluation: &Evaluation,
    shock_windows: &[ShockWindow],
) -> Result<ComfortReport, HumanLoadError> {
    let [ax, ay, az] = specific_force.map(about_rest);
    let signals = SeatSignals {
        rate_hz,
        ax: &ax,
        ay: &ay,
        az: &az,
        wx: angular_velocity.map(|w| w[0]),
        wy: angular_velocity.map(|w| w[1]),
        wz: angular_velocity.map(|w| w[2]),
    };
    let (mut report, responses) = evaluate_with_responses(&signals, evaluation)?;
    if let Some(responses) = &responses {
        report.shocks = shock_events(&az, rate_hz, responses, shock_windows)?;
    }
    Ok(report)
}

fn health(axes: &Axes, duration_s: f64, evaluation: &Evaluation) -> Health {
    let scaled: Vec<(&'static str, f64, f64)> = axes
        .named()
        .into_iter()
        .zip(HEALTH_FACTORS)
        .map(|((name, m), k)| (name, k * m.weighted_rms, k * m.vdv))
        .collect();
    let (dominant_axis, weighted_rms, _) =
        scaled.iter().copied().fold(("x", -1.0, 0.0), |best, c| if c.1 > best.1 { c } else { best });
    let vdv = scaled.iter().fold(0.0_f64, |m, c| m.max(c.2));
    let vibration_total_value = scaled.iter().map(|c| c.1 * c.1).sum::<f64>().sqrt();
    let exposure_s = evaluation.exposure_s;
    let a8 = weighted_rms * (exposure_s / EIGHT_HOURS_S).sqrt();
    let vdv_exposure = vdv * (exposure_s / duration_s).powf(0.25);
    let seated = evaluation.posture == Posture::Seated;
    Health {
        dominant_axis,
        weighted_rms,
        vdv,
        vibration_total_value,
        exposure_s,
        daily_exposure_h: exposure_s / 3600.0,
        daily_assumption: daily_assumption(duration_s, exposure_s),
        a8,
        vdv_exposure,
        caution_zone_rms: seated.then(|| Zone::of(weighted_rms, caution_zone_rms(exposure_s))),
        caution_zone_vdv: seated.then(|| Zone::of(vdv_exposure, HGCZ_VDV)),
        eu_a8: EuLevel::of(a8, EU_ACTION_A8, EU_LIMIT_A8),
        eu_vdv: EuLevel::of(vdv_exposure, EU_ACTION_VDV, EU_LIMIT_VDV),
    }
}
