//! Keeping the commanded pose inside the platform's limits without jolts.
//!
//! Four stages, each counted when it acts:
//! 1. [`soft_saturate`] per axis: the identity up to a knee, then a tanh that approaches the
//!    excursion limit with matching slope (C¹), so a large cue is compressed, never clipped.
//! 2. Leg stroke: if the inverse kinematics puts a leg outside the stroke (shrunk by a margin)
//!    or a joint past its angle, the pose is scaled back towards neutral along its own direction
//!    onto the boundary (regula falsi on the scale factor), which keeps every axis in proportion.
//! 3. Velocity and acceleration: a second-order tracker follows the target exactly while it is
//!    feasible; otherwise it accelerates at no more than the limit, moves no faster than the
//!    velocity limit, and never faster than lets it brake to a stop before an excursion limit.
//! 4. Braking in the stroke: a new state is kept only if braking from it at the acceleration
//!    limits stays inside the stroke all the way to a stop (checked in closed form on boxes of
//!    the braking path, see [`MotionLimiter::step`]); otherwise the limiter brakes just enough.

use crate::hexapod::Hexapod;
use crate::limits::AxisLimits;
use crate::pose::Pose;

/// Compresses `x` into (`lo`, `hi`) (lo < 0 < hi): identity for `knee·lo ≤ x ≤ knee·hi`
/// (0 < knee < 1), then `edge + (limit − edge)·tanh((x − edge)/(limit − edge))`, which has the
/// slope 1 at the knee and never reaches the limit.
#[inline]
pub fn soft_saturate(x: f64, lo: f64, hi: f64, knee: f64) -> f64 {
    let limit = if x >= 0.0 { hi } else { lo };
    let edge = knee * limit;
    if x.abs() <= edge.abs() {
        return x;
    }
    let span = limit - edge;
    edge + span * ((x - edge) / span).tanh()
}

/// Which stages acted on one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LimitFlags {
    /// An axis was past its soft-saturation knee.
    pub excursion: bool,
    /// The pose was scaled back into the leg stroke / joint angles.
    pub stroke: bool,
    /// The velocity limit (or the braking distance to an excursion limit) was active.
    pub velocity: bool,
    /// The acceleration limit was active.
    pub acceleration: bool,
    /// Last resort: the pose was pulled back into the stroke even though that exceeds the
    /// acceleration limit (should not happen in normal use; counted so it shows).
    pub stroke_override: bool,
}

impl LimitFlags {
    pub fn any(&self) -> bool {
        self.excursion || self.stroke || self.velocity || self.acceleration || self.stroke_override
    }
}

/// Number of samples each stage acted on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct LimitCounts {
    pub samples: u64,
    /// Samples on which any stage acted.
    pub limited: u64,
    pub excursion: u64,
    pub stroke: u64,
    pub velocity: u64,
    pub acceleration: u64,
    pub stroke_override: u64,
}

impl LimitCounts {
    pub fn add(&mut self, flags: LimitFlags) {
        self.samples += 1;
        self.limited += flags.any() as u64;
        self.excursion += flags.excursion as u64;
        self.stroke += flags.stroke as u64;
        self.velocity += flags.velocity as u64;
        self.acceleration += flags.acceleration as u64;
        self.stroke_override += flags.stroke_override as u64;
    }
}

/// Settings of the limiter.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LimiterParams {
    /// Fraction (0..1) of each excursion limit below which the soft saturation is the identity.
    pub knee: f64,
    /// m, the target is kept this far inside both ends of the leg stroke, so that the
    /// rate-limited pose that trails it stays inside the true stroke.
    pub stroke_margin: f64,
}

impl Default for LimiterParams {
    fn default() -> Self {
        Self { knee: 0.7, stroke_margin: 0.006 }
    }
}

/// Stateful limiter (previous pose and velocity) for one platform, sample by sample, no
/// allocation.
#[derive(Debug, Clone, Copy)]
pub struct MotionLimiter {
    params: LimiterParams,
    hexapod: Hexapod,
    limits: AxisLimits,
    /// The target is scaled into the stroke shrunk by `params.stroke_margin`.
    target_margin: WorkspaceMargin,
    /// The last-resort pull back into the true stroke.
    override_margin: WorkspaceMargin,
    dt: f64,
    position: [f64; 6],
    velocity: [f64; 6],
    previous_target: [f64; 6],
}

/// Largest speed towards a limit `distance` away from which a discrete deceleration of
/// `decel` per step still stops in time: v·dt + v²/(2a) + v·dt/2 ≤ d.
#[inline]
fn braking_speed(distance: f64, decel: f64, dt: f64) -> f64 {
    let d = distance.max(0.0);
    decel * (-1.5 * dt + (2.25 * dt * dt + 2.0 * d / decel).sqrt())
}

/// The braking trajectory from one state in closed form: [`MotionLimiter::braking_step`]
/// iterated k times, every axis decelerating at its limit until it stands still.
///
/// Axis i moves on the first `moving[i]` = ⌊|v|/(a·dt)⌋ samples, with speeds |v| − m·a·dt
/// (m = 1, 2, …), so after k samples it is at p + sign(v)·dt·(k′|v| − a·dt·k′(k′+1)/2),
/// k′ = min(k, moving[i]). Each axis moves monotonically, so the samples k0..=k1 all lie in the
/// box spanned by samples k0 and k1: that is what makes the check of the whole path cheap.
#[derive(Debug, Clone, Copy)]
struct BrakingPath {
    start: [f64; 6],
    /// |v| (m/s or rad/s)
    speed: [f64; 6],
    /// a·dt (m/s or rad/s per sample), the speed lost per sample
    speed_step: [f64; 6],
    /// ±1, the direction of motion
    direction: [f64; 6],
    moving: [u64; 6],
    dt: f64,
    /// samples until every axis stands still
    samples: u64,
}

impl BrakingPath {
    fn new(position: [f64; 6], velocity: [f64; 6], limits: &AxisLimits, dt: f64) -> Self {
        let mut path = Self {
            start: position,
            speed: [0.0; 6],
            speed_step: [0.0; 6],
            direction: [0.0; 6],
            moving: [0; 6],
            dt,
            samples: 0,
        };
        for i in 0..6 {
            let v = velocity[i];
            let decel = if v >= 0.0 { -limits.acceleration_min[i] } else { limits.acceleration_max[i] };
            path.speed[i] = v.abs();
            path.speed_step[i] = decel * dt;
            path.direction[i] = if v >= 0.0 { 1.0 } else { -1.0 };
            // `as` saturates (and maps NaN to 0; a NaN state fails the excursion test anyway).
            path.moving[i] = (v.abs() / path.speed_step[i]).floor() as u64;
            path.samples = path.samples.max(path.moving[i]);
        }
        path
    }

    /// The pose after `k` braking samples.
    #[inline]
    fn at(&self, k: u64) -> [f64; 6] {
        std::array::from_fn(|i| {
            let m = k.min(self.moving[i]) as f64;
            let travelled = self.dt * m * (self.speed[i] - 0.5 * self.speed_step[i] * (m + 1.0));
            self.start[i] + self.direction[i] * travelled
        })
    }
}

/// Most workspace evaluations the braking-path checks of one sample may spend between them;
/// a check that runs out answers "not safe", which is always safe (the limiter then brakes a
/// little harder than needed). Bounds the worst-case step time.
const PATH_EVALUATIONS_PER_STEP: usize = 64;

/// Bisection steps on how much of the new state to keep when its braking path is not safe
/// (resolution 1/2⁴ of the way between braking and the tracker's wish).
const BLEND_STEPS: usize = 4;

/// A range of at most this many samples whose box is not certified is tested sample by sample
/// (splitting it further would cost more evaluations than it saves).
const EXACT_RANGE: u64 = 3;

/// Rounding slack (m, rad) added to every box: the closed form and the iterated braking
/// samples differ in the last bits.
const ROUNDING_SLACK: f64 = 1e-12;

/// The largest s in [0, 1] (to ~1e-12) with `inside(s)` ≥ 0, by the Illinois variant of regula
/// falsi on a bracket [inside, outside], given inside(0) ≥ 0 > inside(1). Converges
/// superlinearly on the smooth pieces of the clearance, so it needs far fewer evaluations than
/// bisection for the same precision (and the precision matters: a target that jitters by the
/// bisection's resolution from sample to sample would show as acceleration noise).
fn largest_inside_scale(g0: f64, g1: f64, mut inside: impl FnMut(f64) -> f64) -> f64 {
    let (mut a, mut ga, mut b, mut gb) = (0.0, g0, 1.0, g1);
    let mut last_kept = 0i8;
    // Bounds the worst-case step time; 2000 random targets need at most 14 (see the tests),
    // and stopping early still returns a scale that is inside.
    for _ in 0..24 {
        if b - a <= 1e-12 {
            break;
        }
        let secant = (a * gb - b * ga) / (gb - ga);
        let s = if secant > a && secant < b { secant } else { 0.5 * (a + b) };
        let gs = inside(s);
        if gs >= 0.0 {
            (a, ga) = (s, gs);
            if gs < 1e-13 {
                break;
            }
            if last_kept == 1 {
                gb *= 0.5;
            }
            last_kept = 1;
        } else {
            // NaN included: treated as outside.
            (b, gb) = (s, if gs.is_nan() { -1.0 } else { gs });
            if last_kept == -1 {
                ga *= 0.5;
            }
            last_kept = -1;
        }
    }
    a
}

/// A workspace margin with the neutral pose's clearance under it, which depends only on the
/// hexapod and the margin and so is computed once, when the limiter is built.
#[derive(Debug, Clone, Copy)]
struct WorkspaceMargin {
    /// m, how far inside both ends of the leg stroke.
    metres: f64,
    /// [`Hexapod::clearance`] of [`Pose::NEUTRAL`] with this margin.
    neutral_clearance: f64,
}

impl WorkspaceMargin {
    fn new(hexapod: &Hexapod, metres: f64) -> Self {
        Self { metres, neutral_clearance: hexapod.clearance(&Pose::NEUTRAL, metres) }
    }
}

/// `pose` scaled towards neutral along its own direction until it is just inside the
/// workspace with `margin` (unchanged when already inside; neutral when not even neutral is).
fn scale_into_workspace(pose: Pose, hexapod: &Hexapod, margin: WorkspaceMargin) -> Pose {
    let g1 = hexapod.clearance(&pose, margin.metres);
    if g1 >= 0.0 {
        return pose;
    }
    let g0 = margin.neutral_clearance;
    // NaN clearance = a non-finite pose, which no scale brings back.
    if g0.is_nan() || g0 < 0.0 || g1.is_nan() {
        return Pose::NEUTRAL;
    }
    pose.scaled(largest_inside_scale(g0, g1, |s| hexapod.clearance(&pose.scaled(s), margin.metres)))
}

impl MotionLimiter {
    /// One sample of braking: every axis decelerates at its limit towards zero speed.
    #[inline]
    fn braking_step(&self, position: [f64; 6], velocity: [f64; 6]) -> ([f64; 6], [f64; 6]) {
        let lim = &self.limits;
        let dt = self.dt;
        let mut p = position;
        let mut v = velocity;
        for i in 0..6 {
            let v_old = velocity[i];
            let braked = if v_old >= 0.0 {
                (v_old + lim.acceleration_min[i] * dt).max(0.0)
            } else {
                (v_old + lim.acceleration_max[i] * dt).min(0.0)
            };
            v[i] = braked;
            p[i] = position[i] + braked * dt;
        }
        (p, v)
    }

    /// Whether `position` and every sample of the braking trajectory from (`position`,
    /// `velocity`) are inside the excursion limits and the stroke (shrunk by `margin`).
    ///
    /// Never says yes wrongly; may say no near the boundary (then the limiter brakes a little
    /// early). The excursion limits are tested in closed form (each axis is monotone, so its
    /// extremes are the start and the stop). The stroke: the samples k0..=k1 lie in the box
    /// spanned by samples k0 and k1, so a box whose neighbourhood the hexapod certifies
    /// ([`Hexapod::neighbourhood_is_reachable`]) needs no further look; a box that is not
    /// certified is split in two, down to single samples, which are tested exactly. Far from the
    /// limits the whole path is one box and costs one evaluation; near them it spends at most
    /// `budget` evaluations (and takes them off it).
    fn braking_trajectory_is_safe(
        &self,
        position: [f64; 6],
        velocity: [f64; 6],
        margin: f64,
        budget: &mut usize,
    ) -> bool {
        let lim = &self.limits;
        let hexapod = &self.hexapod;
        let path = BrakingPath::new(position, velocity, lim, self.dt);
        let stop = path.at(path.samples);
        for i in 0..6 {
            let within = |x: f64| x >= lim.excursion_min[i] && x <= lim.excursion_max[i];
            if !(within(position[i]) && within(stop[i])) {
                return false;
            }
        }
        // One sample, with room for the rounding between the closed form and the iterated
        // samples (the clearance moves by at most ~4× the leg vectors' displacement).
        let sample_is_inside =
            |q: [f64; 6]| hexapod.clearance(&Pose::from_array(q), margin) >= 10.0 * ROUNDING_SLACK;
        // Depth-first over sample ranges. Each evaluation pushes at most two ranges and pops
        // one, so the budget bounds the stack.
        let mut stack = [(0u64, 0u64); PATH_EVALUATIONS_PER_STEP + 2];
        stack[0] = (0, path.samples);
        let mut depth = 1;
        while depth > 0 {
            if *budget == 0 {
                return false;
            }
            depth -= 1;
            let (k0, k1) = stack[depth];
            let (a, b) = (path.at(k0), path.at(k1));
            *budget -= 1;
            let centre = Pose::from_array(std::array::from_fn(|i| 0.5 * (a[i] + b[i])));
            let half: [f64; 6] = std::array::from_fn(|i| 0.5 * (b[i] - a[i]).abs() + ROUNDING_SLACK);
            let translation = (half[0] * half[0] + half[1] * half[1] + half[2] * half[2]).sqrt();
            let rotation = half[3] + half[4] + half[5];
            if hexapod.neighbourhood_is_reachable(&centre, translation, rotation, margin) {
                continue;
            }
            if k0 == 0 && k1 == path.samples && k1 > EXACT_RANGE {
                // The whole path is near the boundary. Where it ends is where a path that
                // leaves the workspace usually is outside: one evaluation may settle it.
                if *budget == 0 || !sample_is_inside(stop) {
                    return false;
                }
                *budget -= 1;
            }
            if k1 - k0 <= EXACT_RANGE {
                // Few samples: test them one by one (sample k0 belongs to the range before,
                // except the first).
                let first = if k0 == 0 { 0 } else { k0 + 1 };
                for k in first..=k1 {
                    if *budget == 0 {
                        return false;
                    }
                    *budget -= 1;
                    if !sample_is_inside(path.at(k)) {
                        return false;
                    }
                }
                continue;
            }
            let mid = k0 + (k1 - k0) / 2;
            stack[depth] = (mid, k1);
            stack[depth + 1] = (k0, mid);
            depth += 2;
        }
        true
    }

    /// A limiter at rest at neutral for `hexapod` with the per-axis `limits`, run every `dt`
    /// seconds.
    pub fn new(params: LimiterParams, hexapod: Hexapod, limits: AxisLimits, dt: f64) -> Self {
        Self {
            params,
            hexapod,
            limits,
            target_margin: WorkspaceMargin::new(&hexapod, params.stroke_margin),
            override_margin: WorkspaceMargin::new(&hexapod, 0.0),
            dt,
            position: [0.0; 6],
            velocity: [0.0; 6],
            previous_target: [0.0; 6],
        }
    }

    pub fn params(&self) -> &LimiterParams {
        &self.params
    }

    /// The platform it limits for.
    pub fn hexapod(&self) -> &Hexapod {
        &self.hexapod
    }

    pub fn limits(&self) -> &AxisLimits {
        &self.limits
    }

    /// The last output pose and its velocity.
    pub fn state(&self) -> ([f64; 6], [f64; 6]) {
        (self.position, self.velocity)
    }

    pub fn reset(&mut self) {
        self.position = [0.0; 6];
        self.velocity = [0.0; 6];
        self.previous_target = [0.0; 6];
    }

    /// Limits the raw washout pose `raw` to a pose the platform can follow; also returns its
    /// six leg lengths (m), which the final workspace test computes anyway.
    pub fn step(&mut self, raw: Pose) -> (Pose, [f64; 6], LimitFlags) {
        let mut flags = LimitFlags::default();
        let lim = &self.limits;
        let hexapod = &self.hexapod;
        let raw = raw.to_array();
        let mut target = [0.0; 6];
        for i in 0..6 {
            target[i] = soft_saturate(raw[i], lim.excursion_min[i], lim.excursion_max[i], self.params.knee);
            let edge =
                if raw[i] >= 0.0 { lim.excursion_max[i] } else { lim.excursion_min[i] } * self.params.knee;
            flags.excursion |= raw[i].abs() > edge.abs();
        }
        let target_pose = Pose::from_array(target);
        let scaled = scale_into_workspace(target_pose, hexapod, self.target_margin);
        if scaled != target_pose {
            flags.stroke = true;
            target = scaled.to_array();
        }
        let dt = self.dt;
        let position_before = self.position;
        let velocity_before = self.velocity;
        for i in 0..6 {
            let x = self.position[i];
            let v = self.velocity[i];
            let target_velocity = (target[i] - self.previous_target[i]) / dt;
            // Lag behind the previous target; zero while tracking, so the output follows the
            // target exactly (v = target velocity) whenever no limit acts.
            let error = self.previous_target[i] - x;
            let decel = if error >= 0.0 { -lim.acceleration_min[i] } else { lim.acceleration_max[i] };
            let closing = braking_speed(error.abs(), decel, dt).min(error.abs() / dt);
            let wanted = target_velocity + error.signum() * closing;
            let v_hi =
                lim.velocity[i].min(braking_speed(lim.excursion_max[i] - x, -lim.acceleration_min[i], dt));
            let v_lo =
                (-lim.velocity[i]).max(-braking_speed(x - lim.excursion_min[i], lim.acceleration_max[i], dt));
            let a_lo = v + lim.acceleration_min[i] * dt;
            let a_hi = v + lim.acceleration_max[i] * dt;
            let speed_limited = wanted.clamp(v_lo.min(v_hi), v_hi.max(v_lo));
            let new_v = speed_limited.clamp(a_lo, a_hi);
            flags.velocity |= (speed_limited - wanted).abs() > 1e-12;
            flags.acceleration |= (new_v - speed_limited).abs() > 1e-12;
            self.velocity[i] = new_v;
            self.position[i] = x + new_v * dt;
        }
        self.previous_target = target;
        // Leg stroke with braking in mind. Invariant: from the current state, the discrete
        // braking trajectory (every axis decelerating at its limit, sample by sample, exactly as
        // [`Self::braking_step`] computes it) stays inside the stroke and the excursion limits
        // at every sample. A new state is accepted only if its braking trajectory is shown safe;
        // the first braking step from the previous state always is (its trajectory is the tail
        // of one already shown safe), so when the tracker's state is not, the limiter keeps the
        // largest blend of the two it can show safe. Velocity and acceleration limits are boxes
        // per axis, so the blend of two states within them is within them too: the invariant
        // holds and no correction beyond the acceleration limit is ever needed. Blending
        // rather than braking outright makes the platform slide along the stroke boundary
        // instead of alternating between full braking and the tracker's wish.
        let mut budget = PATH_EVALUATIONS_PER_STEP;
        let margin = self.params.stroke_margin / 2.0;
        if !self.braking_trajectory_is_safe(self.position, self.velocity, margin, &mut budget) {
            flags.stroke = true;
            let wished = self.velocity;
            // Braking from the previous state: one end of the blend, and the state kept when no
            // blend can be shown safe.
            let braking = self.braking_step(position_before, velocity_before);
            let braked = braking.1;
            let blend = |keep: f64| -> ([f64; 6], [f64; 6]) {
                let v: [f64; 6] = std::array::from_fn(|i| braked[i] + keep * (wished[i] - braked[i]));
                (std::array::from_fn(|i| position_before[i] + v[i] * dt), v)
            };
            let (mut safe, mut unsafe_) = (0.0, 1.0);
            for _ in 0..BLEND_STEPS {
                let keep = 0.5 * (safe + unsafe_);
                let (p, v) = blend(keep);
                if self.braking_trajectory_is_safe(p, v, margin, &mut budget) {
                    safe = keep;
                } else {
                    unsafe_ = keep;
                }
            }
            (self.position, self.velocity) = if safe == 0.0 { braking } else { blend(safe) };
        }
        // Last resort, should the invariant ever be broken (it is not in the property tests):
        // pull the pose back into the stroke towards neutral, which may exceed the acceleration
        // limit, and count it.
        let output = Pose::from_array(self.position);
        let (clearance, mut legs) = hexapod.clearance_and_legs(&output, self.override_margin.metres);
        if clearance.is_nan() || clearance < 0.0 {
            flags.stroke_override = true;
            let previous: [f64; 6] = std::array::from_fn(|i| self.position[i] - self.velocity[i] * dt);
            self.position = scale_into_workspace(output, hexapod, self.override_margin).to_array();
            for i in 0..6 {
                self.velocity[i] = (self.position[i] - previous[i]) / dt;
            }
            legs = hexapod.inverse(&Pose::from_array(self.position));
        }
        (Pose::from_array(self.position), legs, flags)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn soft_saturation_is_identity_below_the_knee_and_never_reaches_the_limit() {
        assert_eq!(soft_saturate(0.1, -0.2, 0.3, 0.7), 0.1);
        assert!(soft_saturate(100.0, -0.2, 0.3, 0.7) <= 0.3);
        assert!(soft_saturate(-100.0, -0.2, 0.3, 0.7) >= -0.2);
        // C¹ at the knee: slope 1 on both sides.
        let edge = 0.7 * 0.3;
        let h = 1e-7;
        let slope = (soft_saturate(edge + h, -0.2, 0.3, 0.7) - soft_saturate(edge, -0.2, 0.3, 0.7)) / h;
        assert!((slope - 1.0).abs() < 1e-6);
    }

    #[test]
    fn braking_speed_stops_within_the_distance() {
        // Simulate the discrete stop: decelerate by a·dt per step from the allowed speed.
        let (d, a, dt) = (0.05, 3.0, 0.01);
        let mut v = braking_speed(d, a, dt);
        let mut x = 0.0;
        while v > 0.0 {
            x += v * dt;
            v -= a * dt;
        }
        assert!(x <= d + 1e-12, "{x}");
    }
}

/// The braking-path check against the obvious algorithm it replaced: iterate
/// [`MotionLimiter::braking_step`] to a stop and test every sample with the full workspace check.
#[cfg(test)]
mod braking_path_tests {
    use super::*;
    use crate::presets;
    use proptest::prelude::*;

    fn sample_by_sample(limiter: &MotionLimiter, p: [f64; 6], v: [f64; 6], h: &Hexapod, margin: f64) -> bool {
        let lim = &limiter.limits;
        let inside = |q: &[f64; 6]| {
            (0..6).all(|i| q[i] >= lim.excursion_min[i] && q[i] <= lim.excursion_max[i])
                && h.check_pose(&Pose::from_array(*q), margin).violation.is_none()
        };
        let (mut p, mut v) = (p, v);
        if !inside(&p) {
            return false;
        }
        while v.iter().any(|&x| x != 0.0) {
            (p, v) = limiter.braking_step(p, v);
            if !inside(&p) {
                return false;
            }
        }
        true
    }

    fn state(platform: &presets::Platform, u: [f64; 6], w: [f64; 6]) -> ([f64; 6], [f64; 6]) {
        let lim = &platform.limits;
        let p = std::array::from_fn(|i| {
            if u[i] >= 0.0 {
                u[i] * lim.excursion_max[i]
            } else {
                -u[i] * lim.excursion_min[i]
            }
        });
        let v = std::array::from_fn(|i| w[i] * lim.velocity[i]);
        (p, v)
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 512, .. ProptestConfig::default() })]

        /// Whatever the state, a "safe" from the closed-form check means every iterated braking
        /// sample is inside (the property the limiter's guarantee rests on).
        #[test]
        fn closed_form_check_never_passes_an_unsafe_path(
            u in proptest::array::uniform6(-0.9f64..0.9),
            w in proptest::array::uniform6(-1.0f64..1.0),
            rate in prop_oneof![Just(100.0), Just(500.0), Just(1000.0)],
        ) {
            for name in presets::PLATFORM_NAMES {
                let platform = presets::platform(name).unwrap();
                let limiter =
                    MotionLimiter::new(LimiterParams::default(), platform.hexapod, platform.limits, 1.0 / rate);
                let (p, v) = state(&platform, u, w);
                if limiter.braking_trajectory_is_safe(p, v, 0.003, &mut { PATH_EVALUATIONS_PER_STEP }) {
                    prop_assert!(sample_by_sample(&limiter, p, v, &platform.hexapod, 0.003), "{name} {p:?} {v:?}");
                }
            }
        }
    }

    /// And it is not uselessly cautious: over many random states it agrees with the exact
    /// answer on nearly all of them (it may only say "unsafe" to a path that grazes the
    /// boundary more closely than its evaluation budget resolves).
    #[test]
    fn closed_form_check_rarely_refuses_a_safe_path() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
        let platform = presets::default_platform();
        let limiter = MotionLimiter::new(LimiterParams::default(), platform.hexapod, platform.limits, 0.001);
        let (mut safe, mut refused) = (0, 0);
        for _ in 0..4000 {
            let u = std::array::from_fn(|_| rng.random_range(-0.6..0.6));
            let w = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
            let (p, v) = state(&platform, u, w);
            if sample_by_sample(&limiter, p, v, &platform.hexapod, 0.003) {
                safe += 1;
                refused += !limiter
                    .braking_trajectory_is_safe(p, v, 0.003, &mut { PATH_EVALUATIONS_PER_STEP })
                    as usize;
            }
        }
        assert!(safe > 1000, "{safe}");
        assert!(refused * 100 <= safe, "refused {refused} of {safe} safe paths");
    }

    /// The root finder that scales a target onto the boundary is both precise and quick.
    #[test]
    fn scaling_onto_the_boundary_is_precise_in_few_evaluations() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let platform = presets::default_platform();
        let h = platform.hexapod;
        let mut worst = 0;
        for _ in 0..2000 {
            let u: [f64; 6] = std::array::from_fn(|_| rng.random_range(-2.0..2.0));
            let (pose, _) = state(&platform, u, [0.0; 6]);
            let pose = Pose::from_array(pose);
            let g1 = h.clearance(&pose, 0.006);
            if g1 >= 0.0 {
                continue;
            }
            let mut evaluations = 0;
            let s = largest_inside_scale(h.clearance(&Pose::NEUTRAL, 0.006), g1, |s| {
                evaluations += 1;
                h.clearance(&pose.scaled(s), 0.006)
            });
            worst = worst.max(evaluations);
            assert!(h.is_reachable(&pose.scaled(s), 0.006));
            // Just outside a hair further out (the boundary found, not some point inside).
            assert!(!h.is_reachable(&pose.scaled(s + 1e-9), 0.006), "{pose:?} {s}");
        }
        assert!(worst <= 16, "{worst} evaluations");
    }
}

pub mod guard {
    //! The live loop's last guard before the wire (`trackride live`), sharing the stopping-speed
    //! law `braking_speed` with [`super::MotionLimiter`].
    //!
    //! The last guard before the wire: whatever the cueing asks for, the commanded pose stays inside the
    //! platform's per-axis excursion limits, and its velocity and acceleration stay within the preset's.
    //!
    //! Each of the six axes (surge, sway, heave, roll, pitch, yaw) is a discrete double integrator
    //! stepped once per output period `T`: the limiter picks the next velocity `v'` and moves
    //! `p' = p + v'·T`. `v'` must satisfy
    //! - `|v'| ≤ v_max` and `|v' − v| ≤ a_max·T` (velocity and acceleration limits), and
    //! - toward each excursion bound at distance `d`, `v'·T + D(v') ≤ d`, with
    //!   `D(u) = u²/(2·a_max) + u·T/2` an upper bound of the discrete stopping distance from speed `u`
    //!   at full deceleration.
    //!
    //! The last condition is what keeps the pose inside without a hard clip: since
    //! `D(v) − D(v − a_max·T) = v·T`, braking at full deceleration always satisfies it again at the next
    //! step, so the set of allowed velocities is never empty (proof in docs/live.md) and the bound is
    //! approached along a smooth, acceleration-limited path.
    //!
    //! Within those hard limits the limiter tracks its target dead-beat when it can, and otherwise
    //! approaches it with "soft" limits (the full ones in normal running, a fraction of them when
    //! parking), so that a parked platform eases to neutral gently.

    use super::braking_speed;
    /// Limits of one axis: m, m/s, m/s² for translations; rad, rad/s, rad/s² for rotations.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct AxisLimits {
        pub min: f64,
        pub max: f64,
        pub velocity: f64,
        pub acceleration: f64,
    }

    /// Limits of the six axes in pose order: surge, sway, heave, roll, pitch, yaw.
    pub type Limits = [AxisLimits; 6];

    /// How hard the limiter may drive toward its target, as fractions (0, 1] of the hard limits.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Effort {
        pub velocity: f64,
        pub acceleration: f64,
    }

    impl Effort {
        pub const FULL: Self = Self { velocity: 1.0, acceleration: 1.0 };
    }

    #[derive(Debug, Clone)]
    pub struct Limiter {
        limits: Limits,
        period: f64,
        position: [f64; 6],
        velocity: [f64; 6],
        previous_goal: [f64; 6],
    }

    /// Smooth 0 → 1 over `duration` seconds (C¹ cubic), for the start-up ramp of the cue.
    pub fn ramp(t: f64, duration: f64) -> f64 {
        if duration <= 0.0 || t >= duration {
            return 1.0;
        }
        let x = (t / duration).max(0.0);
        x * x * (3.0 - 2.0 * x)
    }

    /// Scales `target` toward neutral (by bisection on the factor) until `inside` accepts it: the
    /// per-axis limits are a box, but a hexapod's legs cannot reach all of the box's corners at once.
    /// `inside` must accept the neutral pose. Returns the pose and whether it had to be scaled.
    pub fn pull_inside(target: &[f64; 6], inside: impl Fn(&[f64; 6]) -> bool) -> ([f64; 6], bool) {
        if inside(target) {
            return (*target, false);
        }
        let scaled = |s: f64| -> [f64; 6] { std::array::from_fn(|i| s * target[i]) };
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..20 {
            let mid = 0.5 * (lo + hi);
            if inside(&scaled(mid)) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        (scaled(lo), true)
    }

    /// The fastest speed toward a bound `distance` away from which full braking still stops in time:
    /// the cueing limiter's [`braking_speed`], exactly zero at or beyond the bound.
    fn braking_cap(distance: f64, acceleration: f64, period: f64) -> f64 {
        if distance <= 0.0 {
            return 0.0;
        }
        braking_speed(distance, acceleration, period)
    }

    impl Limiter {
        /// A limiter at rest at the neutral pose (all zeros), which must lie inside the limits.
        pub fn new(limits: Limits, period: f64) -> Self {
            Self { limits, period, position: [0.0; 6], velocity: [0.0; 6], previous_goal: [0.0; 6] }
        }

        pub fn position(&self) -> &[f64; 6] {
            &self.position
        }

        pub fn velocity(&self) -> &[f64; 6] {
            &self.velocity
        }

        pub fn limits(&self) -> &Limits {
            &self.limits
        }

        /// Replaces the last output by `pose` (the workspace's last resort), keeping the velocity
        /// consistent with the move actually made this step.
        pub fn replace_last(&mut self, pose: &[f64; 6]) {
            for ((position, velocity), new) in
                self.position.iter_mut().zip(self.velocity.iter_mut()).zip(pose)
            {
                *velocity += (new - *position) / self.period;
                *position = *new;
            }
        }

        /// At neutral and at rest, to within `tolerance` (m or rad, and per second).
        pub fn is_parked(&self, tolerance: f64) -> bool {
            self.position.iter().chain(self.velocity.iter()).all(|v| v.abs() <= tolerance)
        }

        /// Advances one period toward `target`, returns the commanded pose and whether it differs from
        /// the target (the target was out of reach this step).
        #[allow(clippy::needless_range_loop)] // six axes indexed in four parallel arrays
        pub fn step(&mut self, target: &[f64; 6], effort: Effort) -> ([f64; 6], bool) {
            let t = self.period;
            let mut limited = false;
            for axis in 0..6 {
                let lim = self.limits[axis];
                let (p, v) = (self.position[axis], self.velocity[axis]);
                let goal = if target[axis].is_finite() { target[axis].clamp(lim.min, lim.max) } else { 0.0 };
                let (soft_v, soft_a) =
                    (lim.velocity * effort.velocity, lim.acceleration * effort.acceleration);

                // Wanted: arrive this step if the soft acceleration allows it (a smooth cue inside the
                // limits passes unchanged); otherwise close in on the target, matching its velocity,
                // as fast as braking at the soft deceleration still meets it without overshoot.
                let error = goal - p;
                let target_velocity = ((goal - self.previous_goal[axis]) / t).clamp(-soft_v, soft_v);
                self.previous_goal[axis] = goal;
                let dead_beat = error / t;
                let wanted = if (dead_beat - v).abs() <= soft_a * t && dead_beat.abs() <= soft_v {
                    dead_beat
                } else {
                    let closing = (2.0 * soft_a * error.abs()).sqrt().min(error.abs() / t).copysign(error);
                    (target_velocity + closing).clamp(-soft_v, soft_v).clamp(v - soft_a * t, v + soft_a * t)
                };

                // Allowed: the hard limits, which keep the axis inside its excursion range.
                let upper = lim
                    .velocity
                    .min(braking_cap(lim.max - p, lim.acceleration, t))
                    .min(v + lim.acceleration * t);
                let lower = (-lim.velocity)
                    .max(-braking_cap(p - lim.min, lim.acceleration, t))
                    .max(v - lim.acceleration * t);
                // The proof says lower ≤ upper; should rounding ever disagree, brake.
                let next_v = if lower <= upper {
                    wanted.clamp(lower, upper)
                } else {
                    v - lim.acceleration * t * v.signum()
                };
                // Rounding can put p + v'·T a hair beyond the bound; the clamp is at the ulp level.
                let next_p = (p + next_v * t).clamp(lim.min, lim.max);

                self.velocity[axis] = (next_p - p) / t;
                self.position[axis] = next_p;
                if (next_p - target[axis]).abs() > 1e-9 {
                    limited = true;
                }
            }
            (self.position, limited)
        }
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        /// xorshift64*: enough randomness for test targets without another dependency.
        struct Rng(u64);
        impl Rng {
            fn uniform(&mut self) -> f64 {
                self.0 ^= self.0 >> 12;
                self.0 ^= self.0 << 25;
                self.0 ^= self.0 >> 27;
                (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
            }
            fn chance(&mut self, p: f64) -> bool {
                self.uniform() < p
            }
        }

        fn limits() -> Limits {
            let axis = |min, max, velocity, acceleration| AxisLimits { min, max, velocity, acceleration };
            [
                axis(-0.241, 0.259, 0.5, 6.0),
                axis(-0.259, 0.259, 0.5, 6.0),
                axis(-0.178, 0.178, 0.3, 8.0),
                axis(-0.366, 0.366, 0.5, 3.0),
                axis(-0.384, 0.384, 0.5, 3.0),
                axis(-0.384, 0.384, 0.6, 4.0),
            ]
        }

        /// Checks every limit on every step; returns the number of steps the target was not met.
        fn drive(limiter: &mut Limiter, targets: impl Iterator<Item = [f64; 6]>, effort: Effort) -> usize {
            let lims = *limiter.limits();
            let t = limiter.period;
            let mut limited_steps = 0;
            for target in targets {
                let before = *limiter.velocity();
                let (pose, limited) = limiter.step(&target, effort);
                limited_steps += limited as usize;
                for axis in 0..6 {
                    let l = lims[axis];
                    let (p, v) = (pose[axis], limiter.velocity()[axis]);
                    assert!(p >= l.min && p <= l.max, "axis {axis} at {p} outside [{}, {}]", l.min, l.max);
                    assert!(v.abs() <= l.velocity * (1.0 + 1e-9), "axis {axis} speed {v}");
                    let a = (v - before[axis]) / t;
                    assert!(a.abs() <= l.acceleration * (1.0 + 1e-6), "axis {axis} acceleration {a}");
                }
            }
            limited_steps
        }

        #[test]
        fn wild_targets_never_break_a_limit() {
            let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
            for period in [1e-3, 1e-2] {
                let mut limiter = Limiter::new(limits(), period);
                // Random steps far outside the workspace, held for random durations, plus NaN.
                let mut target = [0.0; 6];
                let targets = (0..20_000).map(|_| {
                    if rng.chance(0.01) {
                        target = std::array::from_fn(|_| 4.0 * rng.uniform() - 2.0);
                    }
                    if rng.chance(0.001) {
                        [f64::NAN; 6]
                    } else {
                        target
                    }
                });
                assert!(drive(&mut limiter, targets, Effort::FULL) > 0);
            }
        }

        #[test]
        fn a_slow_cue_inside_the_limits_passes_through_unchanged() {
            let mut limiter = Limiter::new(limits(), 1e-2);
            let targets = (0..1000).map(|k| {
                let t = k as f64 * 1e-2;
                let s = 0.05 * (1.0 - (std::f64::consts::TAU * 0.5 * t).cos());
                [s, -s, 0.5 * s, 0.2 * s, s, -0.3 * s]
            });
            assert_eq!(drive(&mut limiter, targets, Effort::FULL), 0);
        }

        #[test]
        fn a_bound_is_approached_and_held_without_overshoot_or_clip() {
            // Heave full speed into its top bound, from rest at neutral.
            let mut limiter = Limiter::new(limits(), 1e-3);
            drive(&mut limiter, std::iter::repeat_n([0.0, 0.0, 5.0, 0.0, 0.0, 0.0], 3000), Effort::FULL);
            let heave = limiter.position()[2];
            assert!((heave - 0.178).abs() < 1e-4, "settled at {heave}");
            assert!(limiter.velocity()[2].abs() < 1e-3);
        }

        #[test]
        fn parking_eases_to_neutral_gently_and_arrives() {
            let mut limiter = Limiter::new(limits(), 1e-2);
            let far = [0.25, -0.25, 0.17, 0.3, -0.3, 0.35];
            drive(&mut limiter, std::iter::repeat_n(far, 500), Effort::FULL);
            let park = Effort { velocity: 0.5, acceleration: 0.25 };
            let mut steps = 0;
            let mut peak_speed: f64 = 0.0;
            while !limiter.is_parked(1e-9) {
                drive(&mut limiter, std::iter::once([0.0; 6]), park);
                peak_speed = peak_speed.max(limiter.velocity()[2].abs());
                steps += 1;
                assert!(steps < 1000, "not parked after 10 s: {:?}", limiter.position());
            }
            assert!(peak_speed <= 0.5 * 0.3 + 1e-9, "heave parked at {peak_speed} m/s");
            assert_eq!(limiter.position(), &[0.0; 6]);
        }

        #[test]
        fn pulling_inside_a_ball_lands_on_its_surface() {
            let inside = |p: &[f64; 6]| p.iter().map(|v| v * v).sum::<f64>() <= 1.0;
            let (p, scaled) = pull_inside(&[3.0, 4.0, 0.0, 0.0, 0.0, 0.0], inside);
            assert!(scaled);
            assert!((p[0] - 0.6).abs() < 1e-5 && (p[1] - 0.8).abs() < 1e-5, "{p:?}");
            assert!(inside(&p));
            assert_eq!(pull_inside(&[0.1; 6], inside), ([0.1; 6], false));
        }

        #[test]
        fn ramp_is_smooth_from_zero_to_one() {
            assert_eq!(ramp(0.0, 1.0), 0.0);
            assert_eq!(ramp(0.5, 1.0), 0.5);
            assert_eq!(ramp(1.0, 1.0), 1.0);
            assert_eq!(ramp(3.0, 0.0), 1.0);
            assert!(ramp(0.01, 1.0) < 1e-3);
        }
    }
}
