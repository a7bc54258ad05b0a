//! `trackride requirements`: what a motion platform must do to cue one or more runs, and whether
//! a preset can (the "requirements for the modernisation of dynamic simulators").

use std::path::PathBuf;

use anyhow::Result;
use motion::presets::DEFAULT_PLATFORM;
use motion::requirements;
use serde_json::json;

use crate::commands::cue::{load_washout, read_seat_signals};
use crate::commands::cueing_choice::{make_cueing, CueingKind};
use crate::commands::platform::select;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Run directories, each holding timeseries.csv.
    #[arg(required = true)]
    pub run_dirs: Vec<PathBuf>,
    /// Platform preset to judge (see `trackride platform list`).
    #[arg(long, default_value = DEFAULT_PLATFORM)]
    pub platform: String,
    /// Platform file (TOML, docs/motion.md) instead of a preset.
    #[arg(long, conflicts_with = "platform")]
    pub platform_file: Option<PathBuf>,
    /// Washout parameters (TOML), as for `trackride cue`.
    #[arg(long)]
    pub washout: Option<PathBuf>,
    /// Cueing whose poses are judged: the unlimited classical washout, or the MPC's poses before
    /// the safety limiter.
    #[arg(long, value_enum, default_value_t = CueingKind::Classical)]
    pub cueing: CueingKind,
    /// Print JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> Result<()> {
    let preset = select(&args.platform, args.platform_file.as_deref())?;
    let washout = load_washout(args.washout.as_deref())?;
    let mut runs = Vec::with_capacity(args.run_dirs.len());
    for dir in &args.run_dirs {
        runs.push(read_seat_signals(dir)?.1);
    }
    let r = match args.cueing {
        CueingKind::Classical => requirements::evaluate(&runs, washout, &preset)
            .map_err(|e| crate::error::usage(format!("washout: {e}")))?,
        CueingKind::Mpc => {
            let mut poses = Vec::with_capacity(runs.len());
            for run in &runs {
                let mut cueing = make_cueing(args.cueing, &preset, washout, run.dt)?;
                let n = run.specific_force[0].len();
                poses.push(
                    (0..n)
                        .map(|i| {
                            let f = [
                                run.specific_force[0][i],
                                run.specific_force[1][i],
                                run.specific_force[2][i],
                            ];
                            let w = [
                                run.angular_velocity[0][i],
                                run.angular_velocity[1][i],
                                run.angular_velocity[2][i],
                            ];
                            cueing.step(f, w).raw
                        })
                        .collect(),
                );
            }
            requirements::evaluate_poses(&runs, &poses, &preset)
        }
    };
    if args.json {
        let value = json!({
            "platform": preset.name,
            "cueing": args.cueing,
            "runs": args.run_dirs,
            "requirements": r,
            "limits": preset.limits,
        });
        crate::output::print_json(&value)?;
        return Ok(());
    }
    println!("requirements from {} run(s), {} samples; platform {}", runs.len(), r.samples, preset.name);
    println!(
        "{:<6} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>8}  verdict (margins: excursion, velocity, acceleration)",
        "dof", "exc_min", "exc_max", "exc_p99", "vel_max", "vel_p99", "acc_max", "acc_p99", "bw90_Hz", "bw99_Hz"
    );
    for (n, v) in r.needs.iter().zip(&r.verdicts) {
        let acc_max = n.acceleration_max.max(-n.acceleration_min);
        println!(
            "{:<6} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>9.3} {:>9.3} {:>8.2} {:>8.2}  {} ({:+.4}, {:+.4}, {:+.3})",
            n.dof, n.excursion_min, n.excursion_max, n.excursion_p99, n.velocity_max, n.velocity_p99, acc_max,
            n.acceleration_p99, n.bandwidth_90, n.bandwidth_99,
            if v.meets { "meets" } else { "FAILS" },
            v.excursion_margin, v.velocity_margin, v.acceleration_margin
        );
    }
    println!("units: m, m/s, m/s² (surge, sway, heave); rad, rad/s, rad/s² (roll, pitch, yaw); bandwidth of the seat acceleration");
    println!(
        "{:.2} % of samples need a pose outside the leg stroke; overall: {}",
        100.0 * r.outside_workspace_fraction,
        if r.meets_all {
            "the platform meets every degree of freedom"
        } else {
            "the platform does NOT meet every degree of freedom"
        }
    );
    Ok(())
}
