//! Ride scenarios, shared by the CLI, the Python package and the FMU: the TOML schema and its
//! validation (errors name the file line and key), the defaults, building the model of a checked
//! scenario, and the [`Session`] that steps it and hands every row to sample sinks.
//!
//! Input files (the scenario, a vehicle file, a terrain file) are read here; nothing is written
//! and nothing is printed. Not for writing outputs or plotting: that is the caller's (the CLI's
//! `run`, the Python package).

pub mod columns;
pub mod course;
pub mod error;
pub mod model;
pub mod reports;
pub mod schema;
pub mod session;
pub mod summary;
pub mod sweep;

pub use error::{Error, Result};
pub use model::{Ride, StepFailure};
pub use schema::{Loaded, Scenario, Timing};
pub use session::{ColumnRecorder, SampleSink, Session};
