//! Ride scenarios, shared by the CLI, the Python package and the FMU: the TOML schema and its
//! validation (errors name the file line and key), the defaults, building the model of a checked
//! scenario, and the session that steps it and hands every sample to sinks.
//!
//! Input files (the scenario, a vehicle file, a terrain file) are read here; nothing is written
//! and nothing is printed. Not for writing outputs or plotting: that is the caller's (the CLI's
//! `run`, the Python package).

pub mod error;
pub mod reports;

pub use error::{Error, Result};
