//! `trackride cue RUN_DIR... --tune --out washout.toml`: the classical washout tuned on the runs
//! (motion::tuning), written as a `--washout` file.

use std::fmt::Write as _;

use anyhow::Result;
use motion::tuning::{self, CueingScore, TuneOptions};
use motion::{Cueing, LimiterParams, MotionCueing, WashoutParams};

use crate::commands::cue::{load_washout, read_seat_signals, Args};
use crate::commands::cueing_choice::CueingKind;
use crate::commands::platform::select;
use crate::error::usage;
use crate::output::{check_output_path, write_atomic};

/// `params` as a washout TOML file that [`load_washout`] reads back to the same values.
pub fn washout_toml(params: &WashoutParams) -> String {
    let mut s = String::new();
    let order = match params.translational_order {
        motion::washout::TranslationalOrder::Second => "second",
        motion::washout::TranslationalOrder::Third => "third",
    };
    // {:?} prints the shortest representation that parses back to the same f64
    let _ = writeln!(s, "gravity = {:?}\ntranslational_order = \"{order}\"", params.gravity);
    let channels = [
        ("translational.surge", params.translational.surge),
        ("translational.sway", params.translational.sway),
        ("translational.heave", params.translational.heave),
        ("rotational.roll", params.rotational.roll),
        ("rotational.pitch", params.rotational.pitch),
        ("rotational.yaw", params.rotational.yaw),
    ];
    for (name, c) in channels {
        let _ = writeln!(
            s,
            "\n[{name}]\ngain = {:?}\ninput_limit = {:?}\ninput_knee = {:?}\nomega = {:?}\nzeta = {:?}\nomega_b = {:?}",
            c.gain, c.input_limit, c.input_knee, c.omega, c.zeta, c.omega_b
        );
    }
    let t = &params.tilt;
    let _ = writeln!(
        s,
        "\n[tilt]\nomega = {:?}\nzeta = {:?}\nrate_limit_deg_s = {:?}\nmax_angle_deg = {:?}",
        t.omega,
        t.zeta,
        t.rate_limit.to_degrees(),
        t.max_angle.to_degrees()
    );
    s
}

fn describe(label: &str, s: &CueingScore) -> String {
    format!(
        "{label}: perceived specific-force error RMS {:.4} m/s², angular-velocity error RMS {:.5} rad/s, correlation {:.3} / {:.3}, peak stroke {:.1} %, stroke violations {}, workspace violations {}",
        s.perceived_specific_force_rms,
        s.perceived_angular_velocity_rms,
        s.specific_force_correlation,
        s.angular_velocity_correlation,
        100.0 * s.peak_stroke_fraction,
        s.stroke_violations,
        s.workspace_violations
    )
}

pub fn run(args: &Args) -> Result<()> {
    if args.cueing != CueingKind::Classical {
        return Err(usage("--tune: only the classical washout is tuned; drop --cueing mpc"));
    }
    let out = args.out.as_ref().expect("clap requires --out with --tune");
    check_output_path(out, "--out")?;
    let preset = select(&args.platform, args.platform_file.as_deref())?;
    let start = load_washout(args.washout.as_deref())?;
    if args.iterations == 0 {
        return Err(usage("--iterations: must be at least 1"));
    }
    let mut runs = Vec::with_capacity(args.run_dirs.len());
    for dir in &args.run_dirs {
        runs.push(read_seat_signals(dir)?.1);
    }
    let options = TuneOptions { seed: args.seed, max_iterations: args.iterations, ..TuneOptions::default() };
    let result = tuning::tune(&runs, &preset, start, options).map_err(|e| usage(e.to_string()))?;
    // Checked the way `--washout` will read it.
    let text = washout_toml(&result.params);
    let score = |p: WashoutParams| {
        tuning::score(&runs, p.gravity, |dt| {
            Cueing::new(&preset, p, LimiterParams::default(), dt)
                .map(|c| Box::new(c) as Box<dyn MotionCueing>)
        })
    };
    let before = score(start).map_err(|e| usage(e.to_string()))?;
    let after = score(result.params).map_err(|e| usage(e.to_string()))?;
    write_atomic(out, text.as_bytes())?;
    if !args.quiet {
        println!(
            "tuned on {} run(s) in {} iterations: objective {:.5} → {:.5} (limit penalty {:.5})",
            runs.len(),
            result.iterations,
            result.start_objective,
            result.objective,
            result.penalty
        );
        println!("{}", describe("start", &before));
        println!("{}", describe("tuned", &after));
        println!("wrote {}", out.display());
    }
    Ok(())
}
