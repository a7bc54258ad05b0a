//! `trackride vehicle show PRESET`: a preset as a vehicle file (TOML, every parameter, units in
//! comments), the starting point for modelling one's own vehicle; `[vehicle] file = "..."` in a
//! scenario and `trackride modes --vehicle-file` read such files. The format is in
//! docs/vehicle-presets.md.

use std::path::Path;

use anyhow::Result;
use vehicle::VehicleParams;

#[derive(Debug, clap::Subcommand)]
pub enum VehicleCommand {
    /// Print a preset as a vehicle file (loading it gives the preset bit for bit).
    Show(ShowArgs),
}

#[derive(Debug, clap::Args)]
pub struct ShowArgs {
    /// Vehicle preset (m113, mbt).
    pub preset: String,
}

pub fn run(command: VehicleCommand) -> Result<()> {
    match command {
        VehicleCommand::Show(args) => {
            let params = crate::args::vehicle_preset("vehicle show", &args.preset)?;
            print!("{}", vehicle::vehicle_file::to_toml(&params));
            Ok(())
        }
    }
}

/// Reads and checks a vehicle file; every problem is a usage error (exit 2) of one line naming
/// the file, the line and the key.
pub fn read_file(path: &Path) -> Result<VehicleParams> {
    Ok(scenario::model::read_vehicle_file(path)?)
}
