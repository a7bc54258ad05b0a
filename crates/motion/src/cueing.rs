//! The whole chain for one sample: washout, limiting, inverse kinematics. Built for live use:
//! everything is on the stack, one [`Cueing::step`] allocates nothing.

use crate::hexapod::Hexapod;
use crate::limiting::{LimitCounts, LimitFlags, LimiterParams, MotionLimiter};
use crate::limits::AxisLimits;
use crate::pose::Pose;
use crate::presets::Platform;
use crate::washout::{Washout, WashoutError, WashoutParams};

/// What the platform is told to do on one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatformCommand {
    /// The limited pose (m, rad), inside every limit.
    pub pose: Pose,
    /// m, the six leg lengths of `pose`.
    pub legs: [f64; 6],
    /// Which limiting stages acted on this sample (tilt-rate limiting is not counted here: it is
    /// part of the washout's normal operation, see [`Cueing::tilt_limited_samples`]).
    pub limited: LimitFlags,
    /// The raw washout pose before limiting.
    pub raw: Pose,
}

/// Washout + limiter + hexapod for one platform at one sample rate.
#[derive(Debug, Clone, Copy)]
pub struct Cueing {
    washout: Washout,
    limiter: MotionLimiter,
    counts: LimitCounts,
    tilt_limited: u64,
}

impl Cueing {
    /// `dt` is the sample interval (s).
    pub fn new(
        platform: &Platform,
        washout: WashoutParams,
        limiter: LimiterParams,
        dt: f64,
    ) -> Result<Self, WashoutError> {
        let washout = Washout::new(washout, dt)?;
        Ok(Self {
            washout,
            limiter: MotionLimiter::new(limiter, platform.hexapod, platform.limits, dt),
            counts: LimitCounts::default(),
            tilt_limited: 0,
        })
    }

    /// One sample: the vehicle's specific force (m/s², hull frame, +9.81 on z at rest) and
    /// angular velocity (rad/s, hull frame) at the driver's seat.
    #[inline]
    pub fn step(&mut self, specific_force: [f64; 3], angular_velocity: [f64; 3]) -> PlatformCommand {
        // the attitude the platform has now: the limiter's last output
        let position = self.limiter.state().0;
        let attitude = [position[3], position[4], position[5]];
        let out = self.washout.step(specific_force, angular_velocity, attitude);
        let (pose, legs, limited) = self.limiter.step(out.pose);
        self.counts.add(limited);
        self.tilt_limited += out.tilt_limited as u64;
        PlatformCommand { pose, legs, limited, raw: out.pose }
    }

    pub fn hexapod(&self) -> &Hexapod {
        self.limiter.hexapod()
    }

    pub fn limits(&self) -> &AxisLimits {
        self.limiter.limits()
    }

    pub fn dt(&self) -> f64 {
        self.washout.dt()
    }

    /// Samples so far on which each limiting stage acted.
    pub fn limit_counts(&self) -> LimitCounts {
        self.counts
    }

    /// Samples so far on which the tilt rate or tilt angle limit acted.
    pub fn tilt_limited_samples(&self) -> u64 {
        self.tilt_limited
    }

    /// Back to neutral, filters at rest, counts kept.
    pub fn reset(&mut self) {
        self.washout.reset();
        self.limiter.reset();
    }
}

/// A cueing algorithm driven sample by sample: what the OMCT, the tuner and the commands run,
/// whichever algorithm (classical washout, MPC, the OMCT's 1:1 reference) sits behind it.
pub trait MotionCueing {
    /// One sample, as [`Cueing::step`].
    fn step(&mut self, specific_force: [f64; 3], angular_velocity: [f64; 3]) -> PlatformCommand;
    /// s, the sample interval.
    fn dt(&self) -> f64;
    fn hexapod(&self) -> &Hexapod;
    /// Samples so far on which each limiting stage acted.
    fn limit_counts(&self) -> LimitCounts;
    /// Samples so far on which the algorithm's own tilt limits acted.
    fn tilt_limited_samples(&self) -> u64 {
        0
    }
    /// The optimiser's counts so far, for a cueing that solves a problem each update (the MPC).
    fn solver_stats(&self) -> Option<SolverStats> {
        None
    }
}

/// Statistics of an optimising cueing's solutions so far.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct SolverStats {
    pub solves: u64,
    /// Solutions that did not reach Solved or AlmostSolved (the previous plan is used then).
    pub failures: u64,
    /// Solutions with a positive slack (a soft constraint had to give).
    pub slack_active: u64,
    pub iterations: u64,
}

impl MotionCueing for Cueing {
    fn step(&mut self, specific_force: [f64; 3], angular_velocity: [f64; 3]) -> PlatformCommand {
        Cueing::step(self, specific_force, angular_velocity)
    }
    fn dt(&self) -> f64 {
        Cueing::dt(self)
    }
    fn hexapod(&self) -> &Hexapod {
        Cueing::hexapod(self)
    }
    fn limit_counts(&self) -> LimitCounts {
        Cueing::limit_counts(self)
    }
    fn tilt_limited_samples(&self) -> u64 {
        Cueing::tilt_limited_samples(self)
    }
}
