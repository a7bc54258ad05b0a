//! `trackride comfort FILE.csv --rate HZ --columns AX,AY,AZ[,WX,WY,WZ] [--posture seated|standing]
//! [--exposure-h H] [--subtract-first-sample] [--json]`: the ISO 2631 / absorbed-power
//! evaluation of a recorded seat signal, the same one `trackride run` puts under `comfort` in
//! summary.json.
//!
//! Columns name CSV header fields: seat accelerations along x, y, z (m/s², without gravity) and,
//! optionally, angular velocities about x, y, z (rad/s). Without `--rate`, the rate comes from an
//! evenly spaced time column `t` (s).

use std::path::PathBuf;

use anyhow::Result;
use human_load::{AxisMetrics, ComfortReport, Posture};
use scenario::reports::{self, ComfortOptions, SeatRecord};

use crate::args;
use crate::error::usage;
use crate::table::Table;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// CSV file with a header row (one column per signal, one row per sample).
    pub file: PathBuf,
    /// Sample rate (Hz), at least 200. Default: from the evenly spaced time column `t`.
    #[arg(long, allow_hyphen_values = true)]
    pub rate: Option<String>,
    /// Header names of the x, y, z seat accelerations (m/s²), optionally followed by the x, y, z
    /// angular velocities (rad/s): AX,AY,AZ[,WX,WY,WZ].
    #[arg(long)]
    pub columns: String,
    /// Posture: seated (health and rotational factors apply) or standing.
    #[arg(long, default_value = "seated")]
    pub posture: String,
    /// h, daily exposure the record stands for: A(8), the daily VDV, the caution zone and S_ed
    /// assume the record repeats for this long a day.
    #[arg(long = "exposure-h", alias = "exposure-hours", default_value = "8", allow_hyphen_values = true)]
    pub exposure_h: String,
    /// Subtract each acceleration column's first sample (a static offset: gravity in a
    /// specific-force record) before evaluating; the angular velocities are used as given. This is
    /// what `trackride run` does for the `comfort` section of summary.json (its seat channels are
    /// specific force, so at rest z reads +9.81 m/s²). Use it to evaluate a run's timeseries.csv
    /// the way the run did.
    #[arg(long)]
    pub subtract_first_sample: bool,
    /// Print the report as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> Result<()> {
    let posture = reports::posture("--posture", &args.posture)?;
    let exposure_h = args::positive("--exposure-h", &args.exposure_h)?;
    let exposure_h = reports::exposure_h("--exposure-h", exposure_h)?;
    let names: Vec<&str> = args.columns.split(',').map(str::trim).collect();
    if !(names.len() == 3 || names.len() == 6) || names.iter().any(|n| n.is_empty()) {
        return Err(usage(format!(
            "--columns: expected AX,AY,AZ or AX,AY,AZ,WX,WY,WZ (3 or 6 header names), got '{}'",
            args.columns
        )));
    }
    let rate_given = args.rate.as_deref().map(|r| args::positive("--rate", r)).transpose()?;

    let name = args.file.display().to_string();
    // the signal columns are checked before any row; a missing `t` is the --rate message below
    let table = Table::read_requiring(&args.file, &names)?;
    let rate = match rate_given {
        Some(r) => r,
        None if table.has("t") => table.sample_rate(&name, "t")?,
        None => return Err(usage(format!("--rate: not given and {name} has no time column 't'"))),
    };
    let rate = reports::rate("--rate", rate)?;
    let columns: Vec<&[f64]> = names.iter().map(|c| table.column(&name, c)).collect::<Result<_>>()?;
    let record = SeatRecord {
        name: &name,
        rate_hz: rate,
        accelerations: [columns[0], columns[1], columns[2]],
        angular_velocities: (columns.len() == 6).then(|| [columns[3], columns[4], columns[5]]),
    };
    let options = ComfortOptions { posture, exposure_h, subtract_first_sample: args.subtract_first_sample };
    if args.json {
        crate::output::print_json(&reports::comfort_json(&record, &options)?)?;
    } else {
        print!("{}", render_table(&reports::comfort(&record, &options)?));
    }
    Ok(())
}

fn render_table(r: &ComfortReport) -> String {
    let mut out = String::new();
    let posture = match r.posture {
        Posture::Seated => "seated",
        Posture::Standing => "standing",
    };
    out.push_str(&format!("ISO 2631-1 evaluation, {posture}, {:.1} s at {} Hz\n\n", r.duration_s, r.rate_hz));
    out.push_str(&format!(
        "{:<6} {:<4} {:>5} {:>10} {:>10} {:>10} {:>10} {:>7} {:>9}\n",
        "axis", "W", "k", "a_w m/s²", "MTVV", "MTVV exp", "VDV", "crest", "add.meth."
    ));
    let mut row = |label: &str, m: &AxisMetrics| {
        out.push_str(&format!(
            "{:<6} {:<4} {:>5.2} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>7.2} {:>9}\n",
            label,
            m.weighting.name(),
            m.axis_factor,
            m.weighted_rms,
            m.mtvv,
            m.mtvv_exponential,
            m.vdv,
            m.crest_factor,
            if m.additional_methods_advised { "yes" } else { "no" }
        ));
    };
    row("x", &r.axes.x);
    row("y", &r.axes.y);
    row("z", &r.axes.z);
    if let Some(rot) = &r.rotation {
        row("roll", &rot.x);
        row("pitch", &rot.y);
        row("yaw", &rot.z);
    }
    let h = &r.health;
    let zone = |z: Option<human_load::exposure::Zone>| match z {
        Some(human_load::exposure::Zone::Below) => "below",
        Some(human_load::exposure::Zone::Within) => "within",
        Some(human_load::exposure::Zone::Above) => "above",
        None => "n/a (standing)",
    };
    let eu = |l: human_load::EuLevel| match l {
        human_load::EuLevel::BelowActionValue => "below the action value",
        human_load::EuLevel::AboveActionValue => "above the action value",
        human_load::EuLevel::AboveLimitValue => "ABOVE THE LIMIT VALUE",
    };
    out.push_str(&format!(
        "\nvibration total value (comfort)  {:.4} m/s²  -> {}\n",
        r.vibration_total_value, r.comfort
    ));
    out.push_str(&format!(
        "health (k 1.4/1.4/1, dominant {}) k·a_w {:.4} m/s², VTV {:.4} m/s², exposure {:.2} h\n",
        h.dominant_axis,
        h.weighted_rms,
        h.vibration_total_value,
        h.exposure_s / 3600.0
    ));
    out.push_str(&format!(
        "  caution zone: r.m.s. {}, VDV {}\n",
        zone(h.caution_zone_rms),
        zone(h.caution_zone_vdv)
    ));
    out.push_str(&format!("  A(8) {:.4} m/s² (0.5 / 1.15): {}; {}\n", h.a8, eu(h.eu_a8), h.daily_assumption));
    out.push_str(&format!(
        "  VDV  {:.3} m/s^1.75 (9.1 / 21): {}; {}\n",
        h.vdv_exposure,
        eu(h.eu_vdv),
        h.daily_assumption
    ));
    out.push_str(&format!(
        "motion sickness dose value (z, Wf)  {:.4} m/s^1.5\n",
        r.motion_sickness_dose_value
    ));
    out.push_str(&format!(
        "absorbed power (vertical)  {:.3} W (limit {} W)\n",
        r.absorbed_power_w, r.absorbed_power_limit_w
    ));
    out.push_str(&format!(
        "peak vertical (30 Hz low pass)  {:.3} g (limit {} g)\n",
        r.peak_vertical_g, r.peak_vertical_limit_g
    ));
    match &r.spinal {
        Some(s) => {
            let risk = match s.sed_risk {
                human_load::SedRisk::Low => "low risk",
                human_load::SedRisk::Moderate => "moderate risk",
                human_load::SedRisk::High => "HIGH RISK",
            };
            out.push_str(&format!(
                "spinal dose S_ed (ISO 2631-5:2004)  {:.3} MPa (low < {}, high > {}): {risk}; D_z {:.2} m/s², {} peaks; {}\n",
                s.sed_mpa, s.sed_low_mpa, s.sed_high_mpa, s.acceleration_dose.z, s.peak_count.z, h.daily_assumption
            ));
        }
        None => out.push_str(
            "spinal dose S_ed (ISO 2631-5:2004)  n/a (standing; its models are for seated persons)\n",
        ),
    }
    out
}
