//! Scoring a cueing on recorded runs, and tuning the classical washout against that score.
//!
//! Score: the perceived error, i.e. the vehicle's and the platform's specific force and angular
//! velocity at the driver (as [`crate::fidelity::delivered_signals`]) each through the
//! vestibular models of [`crate::vestibular`], differenced; reported as the RMS of the error
//! vector's magnitude (specific force, m/s²; angular velocity, rad/s), the mean correlation of the
//! perceived signals over the excited axes, the peak fraction of the leg stroke used, and the
//! samples on which the commanded legs left the stroke or the algorithm's own (pre-limiter) pose
//! left the workspace.
//!
//! Tuning: Nelder–Mead (argmin) on the logarithms of the washout's gains, break frequencies and
//! tilt limits (14 numbers, the damping ratios kept), minimising the mean over the runs of
//! (RMS(perceived f error)² + w·RMS(perceived ω error)²) divided by the same for a platform that
//! does not move, so that each run counts as a share of its own motion (pooled errors would let
//! a run of sustained braking or turning, with errors of metres per second squared that only tilt
//! can cue, outweigh every run of ride vibration), + a penalty on the unlimited washout's
//! excursion (every sample) and its velocity and acceleration needs (their 99th percentile) above
//! (1 − margin) of the platform's limits, and on its poses closer than `margin_m` to the stroke
//! ends. The start simplex is the start point plus
//! one step per coordinate, with step sizes drawn from a seeded generator, so a seed fixes the
//! result.

use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;

use crate::cueing::{Cueing, MotionCueing, PlatformCommand};
use crate::fidelity::delivered_signals;
use crate::hexapod::Hexapod;
use crate::limiting::LimiterParams;
use crate::pose::{difference_points, Pose};
use crate::presets::Platform;
use crate::requirements::{needed_poses, quantile_abs, RunSignals};
use crate::vestibular;
use crate::washout::{WashoutError, WashoutParams};

/// How well a cueing did on one or more runs.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct CueingScore {
    pub samples: usize,
    /// m/s², RMS of |perceived platform f − perceived vehicle f|.
    pub perceived_specific_force_rms: f64,
    /// rad/s, RMS of |perceived platform ω − perceived vehicle ω|.
    pub perceived_angular_velocity_rms: f64,
    /// The same two errors for a platform that does not move: the scale a cueing's errors are
    /// judged against (an error above it is a cue worse than none).
    pub still_specific_force_rms: f64,
    pub still_angular_velocity_rms: f64,
    /// Mean correlation of the perceived signals over the excited specific-force axes.
    pub specific_force_correlation: f64,
    /// The same over the excited angular-velocity axes.
    pub angular_velocity_correlation: f64,
    /// Largest leg excursion from neutral as a fraction of the stroke on that side (1 = an end).
    pub peak_stroke_fraction: f64,
    /// Samples whose commanded legs lie outside [leg_min, leg_max].
    pub stroke_violations: u64,
    /// Samples whose pre-limiter pose lies outside the stroke or joint limits.
    pub workspace_violations: u64,
    /// Samples on which a limiter stage acted.
    pub limited_samples: u64,
}

impl CueingScore {
    /// (E_f² + w·E_ω²) as a share of the same for a platform that does not move (the perceived
    /// errors' RMS; w in (m/s²)²/(rad/s)²): 0 for a perfect cue, 1 for one no better than none. A
    /// run the vehicle does not move in has nothing to lose; its share is its error itself.
    pub fn share_of_still(&self, angular_weight: f64) -> f64 {
        let own = self.perceived_specific_force_rms.powi(2)
            + angular_weight * self.perceived_angular_velocity_rms.powi(2);
        let still =
            self.still_specific_force_rms.powi(2) + angular_weight * self.still_angular_velocity_rms.powi(2);
        if still > 0.0 {
            own / still
        } else {
            own
        }
    }
}

/// Sums that combine over runs.
#[derive(Debug, Clone, Default)]
struct Accumulator {
    samples: usize,
    sf_square: f64,
    w_square: f64,
    still_sf_square: f64,
    still_w_square: f64,
    correlations: [Vec<f64>; 2],
    peak: f64,
    stroke: u64,
    workspace: u64,
    limited: u64,
}

/// What a run's vehicle motion feels like, whatever the cueing: its specific force (x, y, z) and
/// angular velocity (roll, pitch, yaw) through the vestibular models, and what a platform that
/// does not move makes the z otolith feel (gravity). Filtered once per run; the models are causal,
/// so the first n samples of these are the filtered first n samples of the run.
#[derive(Debug, Clone)]
struct PerceivedVehicle {
    axes: [Vec<f64>; 6],
    still_z: Vec<f64>,
    gravity: f64,
}

impl PerceivedVehicle {
    fn of(run: &RunSignals, gravity: f64) -> Self {
        let signals = [&run.specific_force, &run.angular_velocity];
        let axes = std::array::from_fn(|k| {
            let model = if k < 3 { vestibular::otolith(run.dt) } else { vestibular::canal(run.dt) };
            vestibular::filtered(model, &signals[k / 3][k % 3])
        });
        let n = run.specific_force[2].len();
        let still_z = vestibular::filtered(vestibular::otolith(run.dt), &vec![gravity; n]);
        Self { axes, still_z, gravity }
    }
}

fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().max(1) as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    if sxx <= 0.0 || syy <= 0.0 {
        0.0
    } else {
        sxy / (sxx * syy).sqrt()
    }
}

impl Accumulator {
    fn add(&mut self, cueing: &mut dyn MotionCueing, run: &RunSignals, perceived: &PerceivedVehicle) {
        let n = run.specific_force[0].len();
        let before = cueing.limit_counts();
        let commands: Vec<PlatformCommand> = (0..n)
            .map(|i| {
                let f = [run.specific_force[0][i], run.specific_force[1][i], run.specific_force[2][i]];
                let w = [run.angular_velocity[0][i], run.angular_velocity[1][i], run.angular_velocity[2][i]];
                cueing.step(f, w)
            })
            .collect();
        let limited = cueing.limit_counts().limited - before.limited;
        let hexapod = *cueing.hexapod();
        self.add_commands(run, perceived, &commands, &hexapod, limited);
    }

    fn add_commands(
        &mut self,
        run: &RunSignals,
        perceived: &PerceivedVehicle,
        commands: &[PlatformCommand],
        hexapod: &Hexapod,
        limited: u64,
    ) {
        let gravity = perceived.gravity;
        let n = commands.len().min(run.specific_force[0].len());
        let hp = *hexapod.params();
        let neutral = hexapod.neutral_leg_lengths()[0];
        let mut poses: Vec<Pose> = Vec::with_capacity(n);
        for c in &commands[..n] {
            for &l in &c.legs {
                let used = if l >= neutral {
                    (l - neutral) / (hp.leg_max - neutral)
                } else {
                    (neutral - l) / (neutral - hp.leg_min)
                };
                self.peak = self.peak.max(used);
            }
            self.stroke += c.legs.iter().any(|&l| !(l >= hp.leg_min && l <= hp.leg_max)) as u64;
            self.workspace += !hexapod.is_reachable(&c.raw, 0.0) as u64;
            poses.push(c.pose);
        }
        self.limited += limited;
        let (pf, pw) = delivered_signals(&poses, run.dt, gravity);
        for (group, (vehicle, platform)) in
            [(&run.specific_force, &pf), (&run.angular_velocity, &pw)].into_iter().enumerate()
        {
            for axis in 0..3 {
                let model = if group == 0 { vestibular::otolith(run.dt) } else { vestibular::canal(run.dt) };
                let pv = &perceived.axes[3 * group + axis][..n];
                let pp = vestibular::filtered(model, &platform[axis]);
                let square: f64 = pv.iter().zip(&pp).map(|(a, b)| (a - b).powi(2)).sum();
                let still = if group == 0 && axis == 2 { gravity } else { 0.0 };
                // a still platform senses gravity on z and nothing else (a linear model at rest
                // on zero gives exact zeros, so those axes need no filtering)
                let still_square: f64 = if still == 0.0 {
                    pv.iter().map(|a| a.powi(2)).sum()
                } else {
                    pv.iter().zip(&perceived.still_z[..n]).map(|(a, b)| (a - b).powi(2)).sum()
                };
                if group == 0 {
                    self.sf_square += square;
                    self.still_sf_square += still_square;
                } else {
                    self.w_square += square;
                    self.still_w_square += still_square;
                }
                let excited = vehicle[axis][..n].iter().any(|v| (v - still).abs() > 1e-6);
                if excited {
                    self.correlations[group].push(correlation(pv, &pp));
                }
            }
        }
        self.samples += n;
    }

    fn finish(&self) -> CueingScore {
        let n = self.samples.max(1) as f64;
        let mean = |v: &[f64]| if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 };
        CueingScore {
            samples: self.samples,
            perceived_specific_force_rms: (self.sf_square / n).sqrt(),
            perceived_angular_velocity_rms: (self.w_square / n).sqrt(),
            still_specific_force_rms: (self.still_sf_square / n).sqrt(),
            still_angular_velocity_rms: (self.still_w_square / n).sqrt(),
            specific_force_correlation: mean(&self.correlations[0]),
            angular_velocity_correlation: mean(&self.correlations[1]),
            peak_stroke_fraction: self.peak,
            stroke_violations: self.stroke,
            workspace_violations: self.workspace,
            limited_samples: self.limited,
        }
    }
}

/// Scores commands already computed for `run` (`limited`: the samples a limiter stage acted on).
pub fn score_commands(
    run: &RunSignals,
    commands: &[PlatformCommand],
    hexapod: &Hexapod,
    gravity: f64,
    limited: u64,
) -> CueingScore {
    let mut acc = Accumulator::default();
    acc.add_commands(run, &PerceivedVehicle::of(run, gravity), commands, hexapod, limited);
    acc.finish()
}

/// Scores the cueings `make(dt)` builds (one per run, at the run's sample interval) on `runs`.
pub fn score<E>(
    runs: &[RunSignals],
    gravity: f64,
    mut make: impl FnMut(f64) -> Result<Box<dyn MotionCueing>, E>,
) -> Result<CueingScore, E> {
    let mut acc = Accumulator::default();
    for run in runs {
        let mut cueing = make(run.dt)?;
        acc.add(cueing.as_mut(), run, &PerceivedVehicle::of(run, gravity));
    }
    Ok(acc.finish())
}

/// Settings of [`tune`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TuneOptions {
    pub seed: u64,
    /// Nelder–Mead iterations.
    pub max_iterations: u64,
    /// Fraction of each excursion, velocity and acceleration limit kept free.
    pub margin: f64,
    /// m, the unlimited washout's legs must stay this far inside the stroke.
    pub margin_m: f64,
    /// (m/s²)²/(rad/s)², weight of the angular-velocity error against the specific-force one.
    pub angular_weight: f64,
}

impl Default for TuneOptions {
    fn default() -> Self {
        Self { seed: 1, max_iterations: 150, margin: 0.1, margin_m: 0.01, angular_weight: 10.0 }
    }
}

/// What [`tune`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneResult {
    pub params: WashoutParams,
    /// Objective (error part + penalty) of the start and of the result.
    pub start_objective: f64,
    pub objective: f64,
    /// The penalty part of the result's objective (0: every limit met with the margin).
    pub penalty: f64,
    pub iterations: u64,
}

/// Number of tuned coordinates.
pub const DIMENSIONS: usize = 14;

/// The quantile of the unlimited washout's velocity and acceleration needs held to the limits'
/// margin. Excursion and stroke hold on every sample (a pose outside them is a cue lost for as
/// long as it lasts); a rare spike of velocity or acceleration, such as a wheel striking a bump,
/// is the safety limiter's to trim, and holding the washout to it on every sample would leave it
/// almost no gain.
pub const RATE_QUANTILE: f64 = 0.99;

/// The washout at log-offsets `x` from `start`.
pub fn params_at(start: &WashoutParams, x: &[f64]) -> WashoutParams {
    let mut p = *start;
    let e = |i: usize| x[i].clamp(-5.0, 5.0).exp();
    let t = &mut p.translational;
    t.surge.gain *= e(0);
    t.sway.gain *= e(1);
    t.heave.gain *= e(2);
    t.surge.omega *= e(5);
    t.sway.omega *= e(5);
    t.surge.omega_b *= e(6);
    t.sway.omega_b *= e(6);
    t.heave.omega *= e(7);
    t.heave.omega_b *= e(8);
    let r = &mut p.rotational;
    r.roll.gain *= e(3);
    r.pitch.gain *= e(3);
    r.yaw.gain *= e(4);
    r.roll.omega *= e(9);
    r.pitch.omega *= e(9);
    r.yaw.omega *= e(10);
    p.tilt.omega *= e(11);
    p.tilt.rate_limit *= e(12);
    p.tilt.max_angle = (p.tilt.max_angle * e(13)).min(1.4);
    p
}

struct Problem<'a> {
    runs: &'a [RunSignals],
    /// The runs' vehicle motion as felt, at the start's gravity (the tuner leaves gravity alone).
    perceived: Vec<PerceivedVehicle>,
    platform: &'a Platform,
    start: WashoutParams,
    options: TuneOptions,
}

impl<'a> Problem<'a> {
    fn new(
        runs: &'a [RunSignals],
        platform: &'a Platform,
        start: WashoutParams,
        options: TuneOptions,
    ) -> Self {
        let perceived = runs.iter().map(|run| PerceivedVehicle::of(run, start.gravity)).collect();
        Problem { runs, perceived, platform, start, options }
    }

    /// (error part, penalty part) of the objective at `p`.
    fn parts(&self, p: &WashoutParams) -> Result<(f64, f64), WashoutError> {
        let platform = self.platform;
        let mut error = 0.0;
        // `params_at` keeps the start's gravity, which the runs were filtered at
        debug_assert_eq!(p.gravity, self.start.gravity);
        for (run, perceived) in self.runs.iter().zip(&self.perceived) {
            let mut cueing = Cueing::new(platform, *p, LimiterParams::default(), run.dt)?;
            let mut acc = Accumulator::default();
            acc.add(&mut cueing, run, perceived);
            error += acc.finish().share_of_still(self.options.angular_weight);
        }
        error /= self.runs.len() as f64;
        let mut penalty = 0.0;
        let lim = &platform.limits;
        let keep = 1.0 - self.options.margin;
        // a NaN need is no need met
        let excess = |w: f64| if w.is_nan() { f64::INFINITY } else { (w - keep).max(0.0) };
        for run in self.runs {
            let poses = needed_poses(run, *p)?;
            let n = poses.len();
            let mut outside = 0usize;
            let mut excursion = [0.0f64; 6];
            let mut rates: [Vec<f64>; 12] = std::array::from_fn(|_| Vec::with_capacity(n));
            for i in 0..n {
                outside += !platform.hexapod.is_reachable(&poses[i], self.options.margin_m) as usize;
                let (before, after, span) = difference_points(i, n, run.dt);
                let (q, qp, qn) = (poses[i].to_array(), poses[before].to_array(), poses[after].to_array());
                for k in 0..6 {
                    let exc =
                        if q[k] >= 0.0 { q[k] / lim.excursion_max[k] } else { q[k] / lim.excursion_min[k] };
                    excursion[k] = excursion[k].max(exc);
                    rates[k].push((qn[k] - qp[k]) / span / lim.velocity[k]);
                    if i > 0 && i + 1 < n {
                        let a = (qn[k] - 2.0 * q[k] + qp[k]) / (run.dt * run.dt);
                        rates[6 + k].push(if a >= 0.0 {
                            a / lim.acceleration_max[k]
                        } else {
                            a / lim.acceleration_min[k]
                        });
                    }
                }
            }
            penalty += 10.0 * outside as f64 / n.max(1) as f64;
            penalty += excursion.iter().map(|&w| excess(w)).sum::<f64>();
            penalty += rates.iter_mut().map(|r| excess(quantile_abs(r, RATE_QUANTILE))).sum::<f64>();
        }
        Ok((error, 100.0 * penalty))
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, argmin::core::Error> {
        let p = params_at(&self.start, x);
        // An invalid point (e.g. a zero rate limit) is simply bad, not an error of the search.
        Ok(match self.parts(&p) {
            Ok((e, pen)) if (e + pen).is_finite() => e + pen,
            _ => 1e12,
        })
    }
}

/// SplitMix64: a small seeded generator for the start simplex (no dependency for 14 numbers).
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) as f64 / u64::MAX as f64
}

#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    #[error("tune: no run to tune on")]
    NoRuns,
    #[error(transparent)]
    Washout(#[from] WashoutError),
    #[error("tune: the optimiser failed: {0}")]
    Optimiser(String),
}

/// Tunes `start` on `runs` for `platform`.
pub fn tune(
    runs: &[RunSignals],
    platform: &Platform,
    start: WashoutParams,
    options: TuneOptions,
) -> Result<TuneResult, TuneError> {
    if runs.is_empty() {
        return Err(TuneError::NoRuns);
    }
    let problem = Problem::new(runs, platform, start, options);
    let (e0, p0) = problem.parts(&start)?;
    let mut state = options.seed;
    let origin = vec![0.0; DIMENSIONS];
    let mut simplex = vec![origin.clone()];
    for i in 0..DIMENSIONS {
        let mut v = origin.clone();
        // a step of ±(0.2 … 0.5) in the logarithm: 20–65 % of the parameter
        let size = 0.2 + 0.3 * splitmix(&mut state);
        v[i] = if splitmix(&mut state) < 0.5 { -size } else { size };
        simplex.push(v);
    }
    let solver =
        NelderMead::new(simplex).with_sd_tolerance(1e-6).map_err(|e| TuneError::Optimiser(e.to_string()))?;
    let mut result = Executor::new(problem, solver)
        .configure(|s| s.max_iters(options.max_iterations))
        .run()
        .map_err(|e| TuneError::Optimiser(e.to_string()))?;
    let state = result.state();
    let best = state.best_param.clone().unwrap_or(origin);
    let iterations = state.iter;
    let params = params_at(&start, &best);
    // the executor hands the problem back, its runs already filtered
    let problem = result.problem.take_problem().expect("the executor keeps its problem");
    let (e, pen) = problem.parts(&params)?;
    // Nelder–Mead only ever keeps better points, but the start is a vertex it may have left.
    if e + pen > e0 + p0 {
        return Ok(TuneResult {
            params: start,
            start_objective: e0 + p0,
            objective: e0 + p0,
            penalty: p0,
            iterations,
        });
    }
    Ok(TuneResult { params, start_objective: e0 + p0, objective: e + pen, penalty: pen, iterations })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    const G: f64 = 9.80665;

    /// 20 s at 100 Hz of a gentle 0.5 Hz surge, and pitch rate from `pitch_rate(i)`.
    fn run(pitch_rate: impl Fn(usize) -> f64) -> RunSignals {
        let (n, dt) = (2000, 0.01);
        let surge = (0..n).map(|i| 0.5 * (std::f64::consts::PI * i as f64 * dt).sin()).collect();
        RunSignals {
            dt,
            specific_force: [surge, vec![0.0; n], vec![G; n]],
            angular_velocity: [vec![0.0; n], (0..n).map(pitch_rate).collect(), vec![0.0; n]],
        }
    }

    /// (error part, penalty part) of the default washout's objective on `runs`.
    fn default_parts(runs: &[RunSignals]) -> (f64, f64) {
        let platform = presets::default_platform();
        let problem = Problem::new(runs, &platform, WashoutParams::default(), TuneOptions::default());
        problem.parts(&WashoutParams::default()).unwrap()
    }

    fn penalty(runs: &[RunSignals]) -> f64 {
        default_parts(runs).1
    }

    #[test]
    fn a_rare_spike_is_the_limiters_and_a_sustained_need_is_the_washouts() {
        assert_eq!(penalty(&[run(|_| 0.0)]), 0.0);
        // one sample of 0.8 rad/s: the washout's pitch acceleration need is 0.6·0.8/0.01 = 48 rad/s²
        // there, five times the limit, on 0.05 % of the samples
        assert_eq!(penalty(&[run(|i| if i == 1000 { 0.8 } else { 0.0 })]), 0.0);
        // 0.8 rad/s at 3 Hz throughout: 0.6·0.8·2π·3 ≈ 9 rad/s², above 90 % of the 8.7 rad/s² limit
        let sustained = penalty(&[run(|i| 0.8 * (2.0 * std::f64::consts::PI * 3.0 * i as f64 * 0.01).sin())]);
        assert!(sustained > 0.0, "{sustained}");
    }

    /// A platform that never moves.
    struct Still(Hexapod, f64);

    impl MotionCueing for Still {
        fn step(&mut self, _: [f64; 3], _: [f64; 3]) -> PlatformCommand {
            let pose = Pose::default();
            PlatformCommand { pose, legs: self.0.inverse(&pose), limited: Default::default(), raw: pose }
        }
        fn dt(&self) -> f64 {
            self.1
        }
        fn hexapod(&self) -> &Hexapod {
            &self.0
        }
        fn limit_counts(&self) -> crate::limiting::LimitCounts {
            Default::default()
        }
    }

    #[test]
    fn the_still_errors_are_what_a_platform_that_does_not_move_scores() {
        let runs = [run(|i| 0.3 * (0.02 * i as f64).sin())];
        let platform = presets::default_platform();
        let still =
            score(&runs, G, |dt| Ok::<_, ()>(Box::new(Still(platform.hexapod, dt)) as Box<dyn MotionCueing>))
                .unwrap();
        assert!(still.perceived_specific_force_rms > 0.05 && still.perceived_angular_velocity_rms > 0.05);
        assert!((still.still_specific_force_rms - still.perceived_specific_force_rms).abs() < 1e-12);
        assert!((still.still_angular_velocity_rms - still.perceived_angular_velocity_rms).abs() < 1e-12);
        // and a washout's score carries the same reference
        let washout = score(&runs, G, |dt| {
            Cueing::new(&platform, WashoutParams::default(), LimiterParams::default(), dt)
                .map(|c| Box::new(c) as Box<dyn MotionCueing>)
        })
        .unwrap();
        assert_eq!(washout.still_specific_force_rms, still.still_specific_force_rms);
        assert_eq!(washout.still_angular_velocity_rms, still.still_angular_velocity_rms);
    }

    #[test]
    fn each_run_counts_as_a_share_of_its_own_motion() {
        // the objective's error part of two runs is the mean of each run's alone, however
        // different their magnitudes
        let gentle = run(|i| 0.05 * (0.02 * i as f64).sin());
        let violent = run(|i| 0.6 * (0.05 * i as f64).sin());
        let part = |runs: &[RunSignals]| default_parts(runs).0;
        let (a, b) = (part(std::slice::from_ref(&gentle)), part(std::slice::from_ref(&violent)));
        let both = part(&[gentle, violent]);
        assert!((both - 0.5 * (a + b)).abs() < 1e-12 * both, "{both} vs {a}, {b}");
    }

    #[test]
    fn the_tuner_opens_a_channel_its_start_keeps_shut() {
        // 20 s of a 1.5 Hz heave vibration of 0.5 m/s² (±6 mm): a washout whose heave gain is
        // 0.05 cues almost none of it, and there is room for all of it
        let (n, dt) = (2000, 0.01);
        let heave =
            (0..n).map(|i| G + 0.5 * (2.0 * std::f64::consts::PI * 1.5 * i as f64 * dt).sin()).collect();
        let zeros = vec![0.0; n];
        let runs = [RunSignals {
            dt,
            specific_force: [zeros.clone(), zeros.clone(), heave],
            angular_velocity: [zeros.clone(), zeros.clone(), zeros],
        }];
        let mut start = WashoutParams::default();
        start.translational.heave.gain = 0.05;
        let platform = presets::default_platform();
        let options = TuneOptions { max_iterations: 60, ..TuneOptions::default() };
        let result = tune(&runs, &platform, start, options).unwrap();
        assert_eq!(result.penalty, 0.0);
        assert!(result.params.translational.heave.gain > 0.5, "{:?}", result.params.translational.heave);
        assert!(result.objective < 0.2 * result.start_objective, "{result:?}");
    }

    #[test]
    fn the_tuned_washout_scores_what_it_reports_and_better_than_its_start() {
        let runs = [run(|i| 0.2 * (2.0 * std::f64::consts::PI * 0.3 * i as f64 * 0.01).sin())];
        let platform = presets::default_platform();
        let options = TuneOptions { max_iterations: 30, ..TuneOptions::default() };
        let start = WashoutParams::default();
        let result = tune(&runs, &platform, start, options).unwrap();
        // the reported figures are those of the returned washout and of the start, scored afresh
        let problem = Problem::new(&runs, &platform, start, options);
        let (e, p) = problem.parts(&result.params).unwrap();
        let (e0, p0) = problem.parts(&start).unwrap();
        assert_eq!((result.objective, result.penalty), (e + p, p));
        assert_eq!(result.start_objective, e0 + p0);
        assert!(result.objective < result.start_objective, "{result:?}");
        assert_eq!(result.penalty, 0.0);
        let again = tune(&runs, &platform, WashoutParams::default(), options).unwrap();
        assert_eq!(result, again, "a seed fixes the result");
    }
}
