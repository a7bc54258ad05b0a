//! `trackride modes (--vehicle PRESET | --vehicle-file FILE) [--speed KMH] [--json]`: the vehicle's
//! modes of vibration about static equilibrium on flat ground: dominant motion, natural and damped
//! frequency, damping ratio, and the paper's decrement and logarithmic decrement.

use std::path::PathBuf;

use anyhow::Result;
use vehicle::Mode;

use crate::args;

#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("which_vehicle").required(true).args(["vehicle", "vehicle_file"])))]
pub struct Args {
    /// Vehicle preset (m113, mbt).
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Vehicle file (TOML; `trackride vehicle show PRESET` prints one), instead of --vehicle.
    #[arg(long, value_name = "FILE")]
    pub vehicle_file: Option<PathBuf>,
    /// km/h, forward speed to linearise at (default 0: at rest).
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    pub speed: String,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> Result<()> {
    let speed_kmh = args::non_negative("--speed", &args.speed)?;
    let (label, params) = match (&args.vehicle, &args.vehicle_file) {
        (Some(preset), None) => (preset.clone(), args::vehicle_preset("--vehicle", preset)?),
        (None, Some(file)) => (file.display().to_string(), crate::commands::vehicle::read_file(file)?),
        _ => {
            return Err(crate::error::usage("modes: give --vehicle PRESET or --vehicle-file FILE, not both"))
        }
    };
    let modes = analyse(&label, &params, speed_kmh).map_err(|e| match &args.vehicle_file {
        // the values of a vehicle file that passed its checks but leave no modes (a stiffness
        // of 1e308) are bad input; a preset that fails is a defect of ours (exit 1)
        Some(_) => crate::error::usage(format!("{e}; check the vehicle file's values")),
        None => e,
    })?;
    if args.json {
        crate::output::print_json(&scenario::reports::modes_json(&modes))?;
    } else {
        print!("{}", table(&label, speed_kmh, &modes));
    }
    Ok(())
}

/// The aligned text table of `trackride modes`.
pub fn table(label: &str, speed_kmh: f64, modes: &[Mode]) -> String {
    let mut out = format!("modes of '{label}' about static equilibrium on flat ground at {speed_kmh} km/h\n");
    out.push_str(&format!(
        "{:<4} {:<18} {:>10} {:>10} {:>8} {:>10} {:>10}\n",
        "#", "motion", "f_n (Hz)", "f_d (Hz)", "zeta", "decrement", "log dec"
    ));
    for (i, m) in modes.iter().enumerate() {
        out.push_str(&table_row(i + 1, m));
    }
    out
}

/// One line of the table, numbered from 1; `-` where a mode does not oscillate.
fn table_row(number: usize, m: &Mode) -> String {
    let opt = |v: Option<f64>| v.map_or_else(|| "-".to_string(), |x| format!("{x:.3}"));
    format!(
        "{:<4} {:<18} {:>10.3} {:>10} {:>8.3} {:>10} {:>10}\n",
        number,
        m.motion.as_str(),
        m.natural_frequency_hz,
        opt(m.damped_frequency_hz),
        m.damping_ratio,
        opt(m.decrement),
        opt(m.log_decrement)
    )
}

/// The modes of a vehicle (called `label` in messages) at `speed_kmh`.
pub fn analyse(label: &str, params: &vehicle::VehicleParams, speed_kmh: f64) -> Result<Vec<Mode>> {
    Ok(scenario::reports::modes(label, params, speed_kmh)?)
}
