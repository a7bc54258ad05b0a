//! The command line: one subcommand per pipeline stage. Each subcommand's flags live with its
//! implementation in `commands/`.

use clap::{Parser, Subcommand};

use crate::commands;

#[derive(Debug, Parser)]
#[command(
    name = "trackride",
    version,
    about = "Ride dynamics of tracked combat vehicles: terrain, hull, driver's seat, motion platform."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// The paper's model: the hull on three perpendicular spring-dampers under a constant force.
    Oscillator(commands::oscillator::Args),
    /// Terrain profiles: generate ISO 8608 roads, analyse a course's PSD.
    #[command(subcommand)]
    Terrain(commands::terrain::TerrainCommand),
    /// Run a ride scenario (the built-in default when no file is given).
    Run(commands::run::Args),
    /// Many runs of one scenario with keys varied (grid, Latin hypercube), on all cores or shards.
    Sweep(commands::sweep::Args),
    /// Modal analysis of a vehicle (preset or vehicle file) about static equilibrium.
    Modes(commands::modes::Args),
    /// ISO 2631 / absorbed-power evaluation of a recorded seat signal.
    Comfort(commands::comfort::Args),
    /// Highest speed that keeps a ride criterion, versus roughness or obstacle height.
    RideLimit(commands::ride_limit::Args),
    /// Motion cueing of a run's driver's-seat signals onto a hexapod platform.
    Cue(commands::cue::Args),
    /// Objective Motion Cueing Test: gain and phase of a cueing on a platform preset.
    Omct(commands::omct::Args),
    /// Hexapod platform presets and kinematics.
    #[command(subcommand)]
    Platform(commands::platform::PlatformCommand),
    /// Motion-platform requirements from one or more runs.
    Requirements(commands::requirements::Args),
    /// Real-time mode: drive a motion platform over UDP.
    Live(commands::live::Args),
    /// Vehicle files: print a preset as one to start your own vehicle from.
    #[command(subcommand)]
    Vehicle(commands::vehicle::VehicleCommand),
    /// Write RUN_DIR/view.html, the 3D replay of a run made earlier.
    View(commands::view::Args),
    /// FMI 2.0 co-simulation FMUs of a scenario, for Simulink, OpenModelica, FMPy.
    #[command(subcommand)]
    Fmu(commands::fmu::FmuCommand),
}
