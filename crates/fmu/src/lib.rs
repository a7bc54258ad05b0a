//! The ride scenario as an FMI 2.0 co-simulation FMU for Linux 64-bit: built as a cdylib, this
//! crate is the `binaries/linux64/trackride.so` of the FMU `trackride fmu export` writes; the
//! model description it needs comes from [`description`] (the CLI uses the same function).
//!
//! The FMU steps the scenario's own [`scenario::Session`] (the loop `trackride run` runs), a
//! communication step of n·dt at a time, with the inputs (speed command, or pedals and
//! steering, and the trigger) handed to its ride before each step. Variables, value references
//! and limits: docs/fmu.md.
//!
//! Reads the FMU's `resources/` folder at instantiation (the scenario and the files it names);
//! writes nothing and prints nothing: messages go to the importer's logger.

pub mod description;
pub mod ffi;
pub mod instance;

pub use instance::Instance;
