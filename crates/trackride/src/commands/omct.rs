//! `trackride omct`: the Objective Motion Cueing Test of a cueing on a platform preset
//! (motion::omct): gain and phase of the ten tests at the twelve OMCT frequencies.

use std::path::PathBuf;

use anyhow::Result;
use motion::omct::{self, OmctOptions, TestResult};
use motion::presets::DEFAULT_PLATFORM;
use motion::Platform;
use serde_json::json;

use crate::commands::cue::load_washout;
use crate::commands::cueing_choice::{make_cueing, CueingKind};
use crate::commands::platform::select;
use crate::output::{check_output_path, print_json, write_atomic};
use crate::plot::{render_svg, Chart, Series};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Platform preset (see `trackride platform list`).
    #[arg(long, default_value = DEFAULT_PLATFORM)]
    pub platform: String,
    /// Platform file (TOML, docs/motion.md) instead of a preset.
    #[arg(long, conflicts_with = "platform")]
    pub platform_file: Option<PathBuf>,
    /// Cueing algorithm under test.
    #[arg(long, value_enum, default_value_t = CueingKind::Classical)]
    pub cueing: CueingKind,
    /// Washout parameters (TOML) for the classical cueing.
    #[arg(long)]
    pub washout: Option<PathBuf>,
    /// Print the curves as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write Bode plots of the ten tests to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// The ten tests' points as the JSON `omct --json` prints (frequencies in Hz, as the keys say).
pub fn tests_json(results: &[TestResult]) -> serde_json::Value {
    let tests: Vec<serde_json::Value> = results
        .iter()
        .map(|t| {
            let points: Vec<serde_json::Value> = t
                .points
                .iter()
                .map(|p| {
                    json!({
                        "frequency_hz": p.omega / (2.0 * std::f64::consts::PI),
                        "gain": p.gain,
                        "phase_deg": p.phase_deg,
                    })
                })
                .collect();
            json!({"name": t.name, "input": t.input, "output": t.output, "points": points})
        })
        .collect();
    json!({ "tests": tests })
}

/// Runs the OMCT for `kind` on `preset`.
pub fn run_omct(
    preset: &Platform,
    kind: CueingKind,
    washout: Option<&std::path::Path>,
) -> Result<Vec<TestResult>> {
    let washout = load_washout(washout)?;
    let options = OmctOptions { gravity: washout.gravity, ..OmctOptions::default() };
    let mut make = |dt: f64| make_cueing(kind, preset, washout, dt).map_err(|e| e.to_string());
    Ok(omct::run(&mut make, &options)?)
}

/// Bode charts: per test a gain and a phase panel, one series per labelled result set.
pub fn bode_charts(sets: &[(&str, &[TestResult])]) -> Vec<Chart> {
    let mut charts = Vec::new();
    let Some((_, first)) = sets.first() else { return charts };
    for (i, test) in first.iter().enumerate() {
        let mut gain = Chart {
            title: format!("OMCT {}: {} → {} (gain)", test.name, test.input, test.output),
            x_label: "ω (rad/s)".into(),
            y_label: "gain (1)".into(),
            log_x: true,
            log_y: true,
            ..Default::default()
        };
        let mut phase = Chart {
            title: format!("OMCT {} (phase)", test.name),
            x_label: "ω (rad/s)".into(),
            y_label: "phase (deg)".into(),
            log_x: true,
            ..Default::default()
        };
        for (k, (label, results)) in sets.iter().enumerate() {
            let t = &results[i];
            // a log axis cannot show a zero gain
            let g: Vec<(f64, f64)> =
                t.points.iter().filter(|p| p.gain > 0.0).map(|p| (p.omega, p.gain)).collect();
            let ph: Vec<(f64, f64)> = t.points.iter().map(|p| (p.omega, p.phase_deg)).collect();
            gain.series.push(Series::line(*label, g, k));
            phase.series.push(Series::line(*label, ph, k));
        }
        charts.push(gain);
        charts.push(phase);
    }
    charts
}

pub fn run(args: Args) -> Result<()> {
    if let Some(path) = &args.plot {
        check_output_path(path, "--plot")?;
    }
    let preset = select(&args.platform, args.platform_file.as_deref())?;
    let results = run_omct(&preset, args.cueing, args.washout.as_deref())?;
    let svg = match &args.plot {
        Some(_) => {
            let label = match args.cueing {
                CueingKind::Classical => "classical",
                CueingKind::Mpc => "mpc",
            };
            Some(render_svg(&bode_charts(&[(label, &results)]), 900, 240)?)
        }
        None => None,
    };
    if let (Some(path), Some(svg)) = (&args.plot, svg) {
        write_atomic(path, svg.as_bytes())?;
    }
    if args.json {
        print_json(&tests_json(&results))?;
        return Ok(());
    }
    println!(
        "OMCT on {} ({:?} cueing); ω in rad/s, phase in degrees; * = a limit acted",
        args.platform, args.cueing
    );
    for t in &results {
        println!("{} ({} → {})", t.name, t.input, t.output);
        for p in &t.points {
            println!(
                "  {:>7.3}  gain {:>9.4}  phase {:>8.2}{}",
                p.omega,
                p.gain,
                p.phase_deg,
                if p.limited { " *" } else { "" }
            );
        }
    }
    Ok(())
}
