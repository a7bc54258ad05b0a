//! `trackride`: the command-line tool. All I/O of the project lives in this crate: argument parsing,
//! scenario files, CSV/JSON outputs, SVG plots, reports and the live UDP mode. The library crates it
//! drives are pure and deterministic.
//!
//! The binary is a thin shell over [`main_with_args`]; the modules are public so that benchmarks and
//! integration tests can drive the same code.

pub mod args;
pub mod cli;
pub mod commands;
pub mod error;
pub mod number;
pub mod output;
pub mod parquet;
pub mod plot;
pub mod progress;
pub mod report;
pub mod table;
pub mod view;

use std::process::ExitCode;

use clap::Parser;

/// Parses the process arguments, runs the subcommand, and turns failure into an exit code
/// (2 for bad input, 1 for a failure while running).
pub fn main_with_args() -> ExitCode {
    let cli = match cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            // --help and --version are not errors; clap prints them as usual.
            if !err.use_stderr() {
                let _ = err.print();
                return ExitCode::SUCCESS;
            }
            return error::report_clap(&err);
        }
    };
    match commands::dispatch(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => error::report(&err),
    }
}
