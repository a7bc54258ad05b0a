//! `trackride modes --vehicle PRESET [--speed KMH] [--json]`: the vehicle's modes of vibration about
//! static equilibrium on flat ground: dominant motion, natural and damped frequency, damping ratio,
//! and the paper's decrement and logarithmic decrement.

use anyhow::Result;
use serde_json::{json, Value};
use vehicle::Mode;

use crate::args;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle preset (m113, mbt).
    #[arg(long)]
    pub vehicle: String,
    /// km/h, forward speed to linearise at (default 0: at rest).
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    pub speed: String,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// One mode as an element of `{"modes": [...]}` (issue #4 fixes these keys): the participation
/// shares are left out, and a non-oscillating mode has `null` damped frequency and decrements.
fn mode_json(m: &Mode) -> Value {
    json!({
        "motion": m.motion.as_str(),
        "natural_frequency_hz": m.natural_frequency_hz,
        "damped_frequency_hz": m.damped_frequency_hz,
        "damping_ratio": m.damping_ratio,
        "decrement": m.decrement,
        "log_decrement": m.log_decrement,
    })
}

pub fn run(args: Args) -> Result<()> {
    let speed_kmh = args::non_negative("--speed", &args.speed)?;
    let modes = analyse(&args.vehicle, speed_kmh)?;
    if args.json {
        let modes: Vec<Value> = modes.iter().map(mode_json).collect();
        crate::output::print_json(&json!({ "modes": modes }))?;
    } else {
        print!("{}", table(&args.vehicle, speed_kmh, &modes));
    }
    Ok(())
}

/// The aligned text table of `trackride modes`.
pub fn table(preset: &str, speed_kmh: f64, modes: &[Mode]) -> String {
    let mut out =
        format!("modes of '{preset}' about static equilibrium on flat ground at {speed_kmh} km/h\n");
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

/// The modes of a preset at `speed_kmh`.
pub fn analyse(preset_name: &str, speed_kmh: f64) -> Result<Vec<Mode>> {
    let params = crate::args::vehicle_preset("--vehicle", preset_name)?;
    vehicle::modes::analyse(&params, speed_kmh / 3.6)
        .map_err(|e| anyhow::anyhow!("modal analysis of '{preset_name}': {e}"))
}
