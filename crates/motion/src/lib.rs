//! Driving-simulator motion: classical washout cueing, Stewart–Gough hexapod kinematics, limits,
//! fidelity measures and platform requirements.
//!
//! The crate takes the vehicle's specific force and angular velocity at the driver's seat (any
//! source: the trackride vehicle model or a recording) and turns them into a platform pose and six
//! leg lengths that never leave the platform's workspace. It knows nothing of vehicles, files or
//! networks. It is not a platform controller: there is no actuator dynamics and no motion-base
//! protocol. Besides classical washout it has a model-predictive cueing ([`mpc`]), the OMCT
//! frequency-response test ([`omct`]) and a washout tuner ([`tuning`]).
//!
//! Conventions: x forward, y left, z up; roll, pitch, yaw Z-Y-X, R = Rz(yaw)·Ry(pitch)·Rx(roll);
//! SI units (m, rad, s). Algorithm, presets and sources: docs/motion.md.
//!
//! ```
//! use motion::{presets, Cueing, LimiterParams, WashoutParams};
//!
//! let platform = presets::default_platform();
//! let mut cueing = Cueing::new(&platform, WashoutParams::default(), LimiterParams::default(), 0.001).unwrap();
//! // One second of a 1 m/s² forward acceleration at 1 kHz.
//! for _ in 0..1000 {
//!     let command = cueing.step([1.0, 0.0, 9.80665], [0.0; 3]);
//!     assert!(command.legs.iter().all(|&l| l >= platform.hexapod.params().leg_min));
//! }
//! ```

// Axis indices mirror the equations (i = surge..yaw, k = leg): indexed loops read like the math.
#![allow(clippy::needless_range_loop)]

pub mod cueing;
pub mod fidelity;
pub mod hexapod;
pub mod limiting;
pub mod limits;
pub mod mpc;
pub mod omct;
pub mod pose;
pub mod presets;
pub mod requirements;
pub mod tuning;
pub mod vestibular;
pub mod washout;

pub use cueing::{Cueing, MotionCueing, PlatformCommand, SolverStats};
pub use hexapod::{Hexapod, HexapodError};
pub use limiting::{LimitCounts, LimitFlags, LimiterParams};
pub use limits::AxisLimits;
pub use pose::Pose;
pub use presets::Platform;
pub use washout::{WashoutFile, WashoutParams};
