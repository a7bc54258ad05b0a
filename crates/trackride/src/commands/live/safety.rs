//! The last guard before the wire: the motion crate's per-axis limiter
//! ([`motion::limiting::guard`], next to the cueing limiter it shares its braking law with),
//! the start-up ramp and the workspace pull-in, under the names the live loop uses.

pub use motion::limiting::guard::{pull_inside, ramp, AxisLimits, Effort, Limiter, Limits};
