//! One module per subcommand: its flags (`Args`) and what it does (`run`).

pub mod comfort;
pub mod cue;
pub mod cueing_choice;
pub mod fmu;
pub mod live;
pub mod modes;
pub mod omct;
pub mod oscillator;
pub mod platform;
pub mod requirements;
pub mod ride_limit;
pub mod run;
pub mod sweep;
pub mod terrain;
pub mod tune;
pub mod vehicle;
pub mod view;

use anyhow::Result;

use crate::cli::Command;

pub fn dispatch(command: Command) -> Result<()> {
    match command {
        Command::Oscillator(args) => oscillator::run(args),
        Command::Terrain(cmd) => terrain::run(cmd),
        Command::Run(args) => run::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Modes(args) => modes::run(args),
        Command::Comfort(args) => comfort::run(args),
        Command::RideLimit(args) => ride_limit::run(args),
        Command::Cue(args) => cue::run(args),
        Command::Omct(args) => omct::run(args),
        Command::Platform(cmd) => platform::run(cmd),
        Command::Requirements(args) => requirements::run(args),
        Command::Live(args) => live::run(args),
        Command::Vehicle(cmd) => vehicle::run(cmd),
        Command::View(args) => view::run(args),
        Command::Fmu(cmd) => fmu::run(cmd),
    }
}
