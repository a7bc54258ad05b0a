//! Numerical building blocks shared by the trackride crates.
//!
//! - [`lanes`]: four `f64` lanes computed together, portably or in SSE2 / AVX registers
//!   (bit-identical to scalar code on every machine).
//! - [`ode`]: fixed-step integrators for small, fixed-size state vectors (no allocation per step).
//! - [`per_axis`]: `PerAxis<T>`, one value per body axis x, y, z, serialised keyed "x", "y", "z".
//! - [`sos`]: second-order-section (biquad) digital filters designed from analog sections, run sample
//!   by sample: `Cascade` (any length) and `FixedCascade` (inline, `Copy`, for real-time state).
//! - [`spectrum`]: Welch power spectral density estimates.
//! - [`stats`]: descriptive statistics (RMS, percentiles) over sampled signals.
//! - [`threshold`]: the lowest failing point of a criterion that need not be monotonic (grid, then
//!   bisection).
//!
//! This crate is for fixed-size, real-time-friendly numerics. It is not a general ODE suite: there is
//! no adaptive step-size control and no implicit solver for stiff systems; use a dedicated library
//! (e.g. `diffsol`) when you need those.

pub mod lanes;
pub mod ode;
pub mod per_axis;
pub mod smooth_step;
pub mod sos;
pub mod spectrum;
pub mod stats;
pub mod threshold;
pub mod trig;
