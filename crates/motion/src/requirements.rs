//! What a motion platform must be able to do to reproduce a set of runs, and whether a given
//! platform can.
//!
//! For each run the washout (without any platform limit) turns the seat signals into the pose
//! the cue needs; per degree of freedom we take the excursion, velocity and acceleration it
//! needs (max and 99th percentile of the magnitude, over all runs' samples), and the bandwidth
//! holding 90 % and 99 % of the power of the seat's acceleration (specific-force deviation for
//! surge, sway, heave; angular acceleration for roll, pitch, yaw; Welch PSD, DC excluded; the
//! largest over the runs). A platform meets a degree of freedom when its excursion, velocity and
//! acceleration limits cover the maxima; the margin is limit − need (positive = headroom).

use serde::Serialize;

use crate::limits::AxisLimits;
use crate::pose::{difference_points, Pose, DOF_NAMES};
use crate::presets::Platform;
use numerics::spectrum::welch;

/// The longest power-of-two segment giving at least two (50 %-overlapped: three) Welch averages.
fn bandwidth_segment_length(n: usize) -> usize {
    let mut len = 16;
    while len * 2 <= n / 2 {
        len *= 2;
    }
    len.min(n.max(2))
}
use crate::washout::{Washout, WashoutError, WashoutParams};

/// One run's seat signals: specific force (m/s², hull frame) and angular velocity (rad/s).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSignals {
    /// s, sample interval.
    pub dt: f64,
    pub specific_force: [Vec<f64>; 3],
    pub angular_velocity: [Vec<f64>; 3],
}

/// What one degree of freedom needs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DofNeed {
    pub dof: &'static str,
    /// m or rad, most positive and most negative excursion.
    pub excursion_max: f64,
    pub excursion_min: f64,
    /// 99th percentile of |excursion|.
    pub excursion_p99: f64,
    /// m/s or rad/s, largest |velocity| and its 99th percentile.
    pub velocity_max: f64,
    pub velocity_p99: f64,
    /// m/s² or rad/s², most positive and most negative acceleration, 99th percentile of |a|.
    pub acceleration_max: f64,
    pub acceleration_min: f64,
    pub acceleration_p99: f64,
    /// Hz, bandwidth holding 90 % and 99 % of the seat acceleration's power.
    pub bandwidth_90: f64,
    pub bandwidth_99: f64,
}

/// A platform's verdict on one degree of freedom.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DofVerdict {
    pub dof: &'static str,
    pub meets: bool,
    /// m or rad: min(limit_max − need_max, need_min − limit_min).
    pub excursion_margin: f64,
    /// m/s or rad/s: limit − need.
    pub velocity_margin: f64,
    /// m/s² or rad/s²: min over both signs of limit − need.
    pub acceleration_margin: f64,
}

/// Needs per degree of freedom plus, for a platform, the verdicts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Requirements {
    pub samples: usize,
    pub needs: Vec<DofNeed>,
    pub verdicts: Vec<DofVerdict>,
    /// Fraction of samples whose needed pose lies outside the platform's leg stroke or joint
    /// limits (the axes can each be within limits while their combination is not).
    pub outside_workspace_fraction: f64,
    pub meets_all: bool,
}

pub(crate) fn quantile_abs(values: &mut [f64], q: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.iter_mut().for_each(|v| *v = v.abs());
    numerics::stats::quantile_in_place(values, q)
}

/// The unlimited washout pose for one run.
pub fn needed_poses(run: &RunSignals, washout: WashoutParams) -> Result<Vec<Pose>, WashoutError> {
    let mut w = Washout::new(washout, run.dt)?;
    let n = run.specific_force[0].len();
    let mut poses = Vec::with_capacity(n);
    let mut attitude = [0.0; 3];
    for i in 0..n {
        let f = [run.specific_force[0][i], run.specific_force[1][i], run.specific_force[2][i]];
        let om = [run.angular_velocity[0][i], run.angular_velocity[1][i], run.angular_velocity[2][i]];
        let out = w.step(f, om, attitude);
        attitude = [out.pose.roll, out.pose.pitch, out.pose.yaw];
        poses.push(out.pose);
    }
    Ok(poses)
}

/// Requirements of `runs` under `washout`, judged against `platform`.
pub fn evaluate(
    runs: &[RunSignals],
    washout: WashoutParams,
    platform: &Platform,
) -> Result<Requirements, WashoutError> {
    let poses = runs.iter().map(|run| needed_poses(run, washout)).collect::<Result<Vec<_>, _>>()?;
    Ok(evaluate_poses(runs, &poses, platform))
}

/// Requirements of the poses another cueing needs for `runs` (`poses[r]` for `runs[r]`, sample
/// by sample), judged against `platform`.
pub fn evaluate_poses(runs: &[RunSignals], needed: &[Vec<Pose>], platform: &Platform) -> Requirements {
    let mut excursion: [Vec<f64>; 6] = Default::default();
    let mut velocity: [Vec<f64>; 6] = Default::default();
    let mut acceleration: [Vec<f64>; 6] = Default::default();
    let mut bandwidth = [[0.0f64; 2]; 6];
    let mut outside = 0usize;
    let mut samples = 0usize;
    for (run, poses) in runs.iter().zip(needed) {
        let n = poses.len();
        samples += n;
        let dt = run.dt;
        for p in poses {
            outside += !platform.hexapod.is_reachable(p, 0.0) as usize;
        }
        for i in 0..n {
            let q = poses[i].to_array();
            let (before, after, span) = difference_points(i, n, dt);
            let (qp, qn) = (poses[before].to_array(), poses[after].to_array());
            for k in 0..6 {
                excursion[k].push(q[k]);
                velocity[k].push((qn[k] - qp[k]) / span);
                if i > 0 && i + 1 < n {
                    acceleration[k].push((qn[k] - 2.0 * q[k] + qp[k]) / (dt * dt));
                }
            }
        }
        if n >= 32 {
            for k in 0..6 {
                let seat: Vec<f64> = if k < 3 {
                    run.specific_force[k].clone()
                } else {
                    let w = &run.angular_velocity[k - 3];
                    (0..n)
                        .map(|i| {
                            let (before, after, span) = difference_points(i, n, dt);
                            (w[after] - w[before]) / span
                        })
                        .collect()
                };
                // A bandwidth is a frequency read off the cumulative power, so resolution matters
                // more than variance here: the Hann main lobe (±2 bins) would otherwise push the
                // 90 % point up to two bins above a narrow-band peak. Two averages suffice.
                if let Ok(psd) = welch(&seat, dt, bandwidth_segment_length(n)) {
                    bandwidth[k][0] = bandwidth[k][0].max(psd.power_bandwidth(0.90));
                    bandwidth[k][1] = bandwidth[k][1].max(psd.power_bandwidth(0.99));
                }
            }
        }
    }
    let mut needs = Vec::with_capacity(6);
    for k in 0..6 {
        let max = |v: &[f64]| v.iter().cloned().fold(0.0, f64::max);
        let min = |v: &[f64]| v.iter().cloned().fold(0.0, f64::min);
        let vmax = velocity[k].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        needs.push(DofNeed {
            dof: DOF_NAMES[k],
            excursion_max: max(&excursion[k]),
            excursion_min: min(&excursion[k]),
            excursion_p99: quantile_abs(&mut excursion[k].clone(), 0.99),
            velocity_max: vmax,
            velocity_p99: quantile_abs(&mut velocity[k].clone(), 0.99),
            acceleration_max: max(&acceleration[k]),
            acceleration_min: min(&acceleration[k]),
            acceleration_p99: quantile_abs(&mut acceleration[k].clone(), 0.99),
            bandwidth_90: bandwidth[k][0],
            bandwidth_99: bandwidth[k][1],
        });
    }
    let verdicts: Vec<DofVerdict> =
        needs.iter().enumerate().map(|(k, n)| verdict(k, n, &platform.limits)).collect();
    let meets_all = verdicts.iter().all(|v| v.meets);
    Requirements {
        samples,
        needs,
        verdicts,
        outside_workspace_fraction: if samples > 0 { outside as f64 / samples as f64 } else { 0.0 },
        meets_all,
    }
}

fn verdict(k: usize, need: &DofNeed, limits: &AxisLimits) -> DofVerdict {
    let excursion_margin =
        (limits.excursion_max[k] - need.excursion_max).min(need.excursion_min - limits.excursion_min[k]);
    let velocity_margin = limits.velocity[k] - need.velocity_max;
    let acceleration_margin = (limits.acceleration_max[k] - need.acceleration_max)
        .min(need.acceleration_min - limits.acceleration_min[k]);
    DofVerdict {
        dof: DOF_NAMES[k],
        meets: excursion_margin >= 0.0 && velocity_margin >= 0.0 && acceleration_margin >= 0.0,
        excursion_margin,
        velocity_margin,
        acceleration_margin,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    /// Regression: the angular acceleration behind the rotational bandwidths divided the
    /// one-sided end differences by 2·dt, halving the first and last samples.
    #[test]
    fn end_differences_are_not_halved() {
        let (n, dt, rate) = (50, 0.01, 3.0);
        let ramp: Vec<f64> = (0..n).map(|i| rate * i as f64 * dt).collect();
        for i in 0..n {
            let (before, after, span) = difference_points(i, n, dt);
            let slope = (ramp[after] - ramp[before]) / span;
            assert!((slope - rate).abs() < 1e-12, "sample {i}: {slope}");
        }
    }

    #[test]
    fn a_still_vehicle_needs_nothing_and_any_platform_meets_it() {
        let n = 2000;
        let run = RunSignals {
            dt: 0.01,
            specific_force: [vec![0.0; n], vec![0.0; n], vec![9.80665; n]],
            angular_velocity: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
        };
        let r = evaluate(&[run], WashoutParams::default(), &presets::default_platform()).unwrap();
        assert!(r.meets_all);
        for n in &r.needs {
            assert!(n.excursion_max.abs() < 1e-12 && n.velocity_max < 1e-12, "{n:?}");
        }
    }

    #[test]
    fn a_heave_sine_needs_its_closed_form_amplitudes() {
        // Seat f_z = g + A·sin(ωt) at 2 Hz: the heave channel's steady-state excursion is
        // gain·A·|P(jω)| with P the washout's position transfer function (closed form below),
        // velocity ω times that, acceleration ω² times that; the bandwidth is 2 Hz.
        let (dt, n) = (0.005, 40_000);
        let (amp, f0) = (1.0, 2.0);
        let w = 2.0 * std::f64::consts::PI * f0;
        let fz: Vec<f64> = (0..n).map(|i| 9.80665 + amp * (w * i as f64 * dt).sin()).collect();
        let run = RunSignals {
            dt,
            specific_force: [vec![0.0; n], vec![0.0; n], fz],
            angular_velocity: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
        };
        let p = WashoutParams::default();
        let c = p.translational.heave;
        // |1/(−ω² + 2ζω_n·jω + ω_n²)| · |jω/(jω + ω_b)|
        let second = ((c.omega.powi(2) - w * w).powi(2) + (2.0 * c.zeta * c.omega * w).powi(2)).sqrt();
        let first = w / (w * w + c.omega_b.powi(2)).sqrt();
        let expected = c.gain * amp * first / second;
        let r = evaluate(&[run], p, &presets::default_platform()).unwrap();
        let heave = r.needs[2];
        assert!(
            (heave.excursion_p99 - expected).abs() < 0.02 * expected,
            "{} vs {expected}",
            heave.excursion_p99
        );
        assert!((heave.velocity_p99 - w * expected).abs() < 0.03 * w * expected);
        assert!((heave.acceleration_p99 - w * w * expected).abs() < 0.03 * w * w * expected);
        assert!((heave.bandwidth_90 - f0).abs() < 0.2, "{}", heave.bandwidth_90);
    }
}
