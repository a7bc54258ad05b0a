//! Scores MPC settings on recorded runs: the source of `MpcParams`' feed-through defaults, chosen
//! on the tuning runs of docs/motion.md ("Which cueing is better, measured") only.
//!
//!     cargo run --release -p trackride --example mpc_grid -- RUN/timeseries.csv... "SETTING" ...
//!
//! A setting is space-separated `key=value[,value...]` overrides of the defaults: `step`,
//! `blocks`, `decay` (reference_decay), `wf`, `ww` (3 weights), `wp`, `wv`, `wa` (6), `upd`,
//! `ftw` (6 feed-through break frequencies), `ftb` (3). Per setting it prints each run's perceived
//! specific-force and angular-velocity error RMS, peak stroke fraction and pre-limiter workspace
//! violations, then the pooled errors and the tuner's measure (the mean over the runs of
//! (E_f² + 10·E_ω²) over the same for a still platform, `motion::tuning`). With `SINE=1` it prints instead the heave acceleration's
//! gain and phase (degrees) against a 0.5 m/s² heave sine at 0.2–5 Hz (no runs needed).

use motion::mpc::{MpcCueing, MpcParams};
use motion::requirements::RunSignals;
use motion::tuning::TuneOptions;
use motion::{presets, LimiterParams, MotionCueing, Platform};
use trackride::commands::cue::read_seat_signals;

const G: f64 = 9.80665;

/// The seat signals of `RUN/timeseries.csv`, read as `trackride cue` reads them.
fn read_run(path: &str) -> Result<RunSignals, String> {
    let dir = std::path::Path::new(path).parent().unwrap_or(std::path::Path::new("."));
    let (_, signals) = read_seat_signals(dir).map_err(|e| format!("{path}: {e}"))?;
    Ok(signals)
}

fn parse_setting(setting: &str) -> Result<MpcParams, String> {
    let mut p = MpcParams::default();
    for pair in setting.split_whitespace() {
        let (key, value) = pair.split_once('=').ok_or(format!("'{pair}': expected key=value"))?;
        let nums: Vec<f64> = value
            .split(',')
            .map(|x| x.parse().map_err(|_| format!("{key}: '{x}' is not a number")))
            .collect::<Result<_, _>>()?;
        let fixed = |n: usize| -> Result<Vec<f64>, String> {
            if nums.len() == n {
                Ok(nums.clone())
            } else {
                Err(format!("{key}: {n} values expected"))
            }
        };
        let three = |v: Vec<f64>| [v[0], v[1], v[2]];
        let six = |v: Vec<f64>| [v[0], v[1], v[2], v[3], v[4], v[5]];
        match key {
            "step" => p.step = fixed(1)?[0],
            "blocks" => p.blocks = nums.iter().map(|x| *x as usize).collect(),
            "decay" => p.reference_decay = fixed(1)?[0],
            "upd" => p.update_interval = fixed(1)?[0],
            "wf" => p.weight_specific_force = three(fixed(3)?),
            "ww" => p.weight_angular_velocity = three(fixed(3)?),
            "wp" => p.weight_position = six(fixed(6)?),
            "wv" => p.weight_velocity = six(fixed(6)?),
            "wa" => p.weight_acceleration = six(fixed(6)?),
            "ftw" => p.feedthrough_omega = six(fixed(6)?),
            "ftb" => p.feedthrough_omega_b = three(fixed(3)?),
            _ => return Err(format!("unknown key '{key}'")),
        }
    }
    Ok(p)
}

/// Heave acceleration against a 0.5 m/s² heave sine: gain and phase (degrees) per frequency.
fn heave_response(platform: &Platform, p: &MpcParams) -> Result<String, String> {
    let dt = 0.002;
    let mut line = String::new();
    for hz in [0.2, 0.5, 1.0, 1.5, 2.0, 3.0, 5.0] {
        let mut mpc =
            MpcCueing::new(platform, p.clone(), LimiterParams::default(), dt).map_err(|e| e.to_string())?;
        let w = 2.0 * std::f64::consts::PI * hz;
        // 10 s of settling, then 10 s (whole periods of every frequency here) analysed
        let n = 10_002;
        let heave: Vec<f64> = (0..n)
            .map(|k| mpc.step([0.0, 0.0, G + 0.5 * (w * k as f64 * dt).sin()], [0.0; 3]).pose.heave)
            .collect();
        // the acceleration (second difference of the pose)
        let window = 5_000..10_000;
        let t: Vec<f64> = window.clone().map(|k| k as f64 * dt).collect();
        let input: Vec<f64> = t.iter().map(|t| 0.5 * (w * t).sin()).collect();
        let accel: Vec<f64> =
            window.map(|k| (heave[k + 1] - 2.0 * heave[k] + heave[k - 1]) / (dt * dt)).collect();
        let (gain, phase) = motion::omct::response_at(&input, &accel, &t, w);
        line += &format!(" {hz} Hz {gain:.2}/{phase:.0}");
    }
    Ok(line)
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (paths, settings): (Vec<&String>, Vec<&String>) = args.iter().partition(|a| a.ends_with(".csv"));
    let runs = paths.iter().map(|p| Ok((p.to_string(), read_run(p)?))).collect::<Result<Vec<_>, String>>()?;
    let platform = presets::default_platform();
    for setting in settings {
        let p = parse_setting(setting)?;
        if std::env::var_os("SINE").is_some() {
            println!("{setting:50}{}", heave_response(&platform, &p)?);
            continue;
        }
        let mut line = format!("{setting:50}");
        let (mut sf, mut w, mut n, mut share) = (0.0, 0.0, 0.0, 0.0);
        for (path, run) in &runs {
            let s = motion::tuning::score(std::slice::from_ref(run), G, |dt| {
                MpcCueing::new(&platform, p.clone(), LimiterParams::default(), dt)
                    .map(|c| Box::new(c) as Box<dyn MotionCueing>)
            })
            .map_err(|e| e.to_string())?;
            let m = s.samples as f64;
            sf += m * s.perceived_specific_force_rms.powi(2);
            w += m * s.perceived_angular_velocity_rms.powi(2);
            n += m;
            share += s.share_of_still(TuneOptions::default().angular_weight);
            let name = path.rsplit('/').nth(1).unwrap_or(path);
            line += &format!(
                " | {name} f {:.3} ω {:.4} stroke {:.2} outside {}",
                s.perceived_specific_force_rms,
                s.perceived_angular_velocity_rms,
                s.peak_stroke_fraction,
                s.workspace_violations
            );
        }
        let shares = share / runs.len() as f64;
        println!("{line} | all f {:.4} ω {:.5} share {shares:.4}", (sf / n).sqrt(), (w / n).sqrt());
    }
    Ok(())
}
