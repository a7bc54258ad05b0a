//! `trackride cue`: motion cueing of a run's driver's-seat signals onto a hexapod platform.
//!
//! Reads only `RUN_DIR/timeseries.csv` (columns t, driver_ax..driver_az, driver_wx..driver_wz),
//! so a recording made elsewhere can be cued too, and writes `platform.csv`, `cueing.json` and
//! `cueing.svg` next to it. [`cue_run_dir`] is the same thing as a function, for `trackride run`.
//! With `--tune` it instead tunes the classical washout on the given runs and writes the
//! parameters as a `--washout` TOML file.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use motion::fidelity::{self, Fidelity};
use motion::presets::DEFAULT_PLATFORM;
use motion::requirements::RunSignals;
use motion::{LimitCounts, Platform, Pose, WashoutFile, WashoutParams};
use serde_json::json;

use crate::commands::cueing_choice::{make_cueing, CueingKind};
use crate::commands::platform::select;
use crate::error::usage;
use crate::output::{check_output_path, write_atomic, write_json, AtomicFile};
use crate::plot::{render_svg, thin, Chart, Series, LINE_POINTS};
use crate::progress;
use crate::table::Table;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Run directories holding timeseries.csv (as written by `trackride run`); each is cued in turn.
    #[arg(required = true)]
    pub run_dirs: Vec<PathBuf>,
    /// Platform preset (see `trackride platform list`).
    #[arg(long, default_value = DEFAULT_PLATFORM)]
    pub platform: String,
    /// Platform file (TOML, docs/motion.md) instead of a preset.
    #[arg(long, conflicts_with = "platform")]
    pub platform_file: Option<PathBuf>,
    /// Washout parameters (TOML; keys in docs/motion.md). Defaults when omitted.
    #[arg(long)]
    pub washout: Option<PathBuf>,
    /// Cueing algorithm.
    #[arg(long, value_enum, default_value_t = CueingKind::Classical)]
    pub cueing: CueingKind,
    /// Tune the classical washout on the runs (starting from `--washout` or the defaults) and
    /// write it to `--out` instead of cueing.
    #[arg(long, requires = "out")]
    pub tune: bool,
    /// Where `--tune` writes the washout TOML.
    #[arg(long, requires = "tune")]
    pub out: Option<PathBuf>,
    /// Seed of the tuner's start simplex.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Nelder–Mead iterations of the tuner.
    #[arg(long, default_value_t = 150)]
    pub iterations: u64,
    /// No progress bar, no summary on stdout.
    #[arg(long)]
    pub quiet: bool,
}

/// What `cue` did, for the run report.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CueSummary {
    pub platform: String,
    pub samples: usize,
    /// s
    pub dt: f64,
    pub limit_counts: LimitCounts,
    pub tilt_limited_samples: u64,
    pub coefficient_of_adequacy: f64,
    pub fidelity: Fidelity,
    pub platform_csv: PathBuf,
    pub cueing_json: PathBuf,
    pub plot_svg: PathBuf,
    /// Every sample's pose and leg lengths (m), for the run's view.html.
    #[serde(skip)]
    pub poses: Vec<Pose>,
    #[serde(skip)]
    pub legs: Vec<[f64; 6]>,
    /// The kinematics cued on (a preset's or a platform file's).
    #[serde(skip)]
    pub hexapod: motion::Hexapod,
}

/// Seat signals of `RUN_DIR/timeseries.csv`: times (s) and the signals.
pub fn read_seat_signals(dir: &Path) -> Result<(Vec<f64>, RunSignals)> {
    if !dir.is_dir() {
        return Err(usage(format!("RUN_DIR: '{}' is not a folder", dir.display())));
    }
    let Some((table, name)) = Table::read_run_timeseries(dir)? else {
        return Err(usage(format!("RUN_DIR: '{}' has no timeseries.csv", dir.display())));
    };
    let rate = table.sample_rate(&name, "t")?;
    let col = |c: &str| table.column(&name, c).map(|v| v.to_vec());
    let signals = RunSignals {
        dt: 1.0 / rate,
        specific_force: [col("driver_ax")?, col("driver_ay")?, col("driver_az")?],
        angular_velocity: [col("driver_wx")?, col("driver_wy")?, col("driver_wz")?],
    };
    Ok((col("t")?, signals))
}

/// Washout parameters from `--washout FILE.toml` (defaults overlaid), or the defaults.
pub fn load_washout(path: Option<&Path>) -> Result<WashoutParams> {
    let Some(path) = path else { return Ok(WashoutParams::default()) };
    let name = path.display();
    let text =
        std::fs::read_to_string(path).map_err(|e| usage(format!("--washout: cannot read '{name}': {e}")))?;
    let file: WashoutFile = toml::from_str(&text)
        .map_err(|e| usage(scenario::schema::describe_toml_error(&name.to_string(), &text, &e)))?;
    file.to_params().map_err(|e| usage(format!("{name}: {e}")))
}

/// Cues `dir/timeseries.csv` on `preset` and writes platform.csv, cueing.json and
/// cueing.svg into `dir`. `trackride run --platform` calls this after writing the timeseries.
pub fn cue_run_dir(dir: &Path, preset: &Platform, washout: Option<&Path>, quiet: bool) -> Result<CueSummary> {
    cue_run_dir_with(dir, preset, washout, CueingKind::Classical, quiet)
}

/// [`cue_run_dir`] with the cueing algorithm chosen.
#[allow(clippy::needless_range_loop)] // i walks the samples of several parallel columns
pub fn cue_run_dir_with(
    dir: &Path,
    preset: &Platform,
    washout: Option<&Path>,
    kind: CueingKind,
    quiet: bool,
) -> Result<CueSummary> {
    let washout_params = load_washout(washout)?;
    let outputs = [dir.join("platform.csv"), dir.join("cueing.json"), dir.join("cueing.svg")];
    let (t, signals) = read_seat_signals(dir)?;
    for path in &outputs {
        check_output_path(path, "RUN_DIR")?;
    }
    let dt = signals.dt;
    let mut cueing = make_cueing(kind, preset, washout_params, dt)?;
    let n = t.len();
    let bar = progress::bar(n as u64, quiet, "cueing");
    let mut poses: Vec<Pose> = Vec::with_capacity(n);
    let mut legs: Vec<[f64; 6]> = Vec::with_capacity(n);
    let mut limited: Vec<bool> = Vec::with_capacity(n);
    let mut commands = Vec::with_capacity(n);
    for i in 0..n {
        let f = [signals.specific_force[0][i], signals.specific_force[1][i], signals.specific_force[2][i]];
        let w =
            [signals.angular_velocity[0][i], signals.angular_velocity[1][i], signals.angular_velocity[2][i]];
        let cmd = cueing.step(f, w);
        if !cmd.legs.iter().all(|l| l.is_finite()) {
            anyhow::bail!(
                "cueing: non-finite leg length at t = {} s; check the seat signals and the washout gains",
                t[i]
            );
        }
        poses.push(cmd.pose);
        legs.push(cmd.legs);
        limited.push(cmd.limited.any());
        commands.push(cmd);
        if i % 4096 == 0 {
            bar.set_position(i as u64);
        }
    }
    bar.finish_and_clear();
    let fidelity = fidelity::evaluate(
        &signals.specific_force,
        &signals.angular_velocity,
        &poses,
        dt,
        washout_params.gravity,
    );

    let mut csv = AtomicFile::create(&outputs[0])?;
    writeln!(csv, "t,surge,sway,heave,roll,pitch,yaw,l1,l2,l3,l4,l5,l6,limited")?;
    let mut line = String::with_capacity(256);
    for i in 0..n {
        line.clear();
        write!(line, "{}", t[i])?;
        for v in poses[i].to_array().iter().chain(legs[i].iter()) {
            write!(line, ",{v}")?;
        }
        writeln!(line, ",{}", limited[i] as u8)?;
        csv.write_all(line.as_bytes())?;
    }

    let counts = cueing.limit_counts();
    let score = motion::tuning::score_commands(
        &signals,
        &commands,
        cueing.hexapod(),
        washout_params.gravity,
        counts.limited,
    );
    let summary = CueSummary {
        platform: preset.name.to_string(),
        samples: n,
        dt,
        limit_counts: counts,
        tilt_limited_samples: cueing.tilt_limited_samples(),
        coefficient_of_adequacy: fidelity.coefficient_of_adequacy,
        fidelity,
        platform_csv: outputs[0].clone(),
        cueing_json: outputs[1].clone(),
        plot_svg: outputs[2].clone(),
        poses: Vec::new(),
        legs: Vec::new(),
        hexapod: preset.hexapod,
    };
    let svg = plot(&t, &poses, &legs, &signals, washout_params.gravity, dt)?;
    let report = json!({
        "platform": summary.platform,
        "cueing": kind,
        "samples": n,
        "dt": dt,
        "washout": washout_params,
        "limits": preset.limits,
        "geometry": preset.hexapod.params(),
        "limited_samples": counts,
        "tilt_limited_samples": summary.tilt_limited_samples,
        "coefficient_of_adequacy": finite_or_null(summary.coefficient_of_adequacy),
        "fidelity": summary.fidelity,
        "score": score,
    });
    csv.commit().context("writing platform.csv")?;
    write_json(&outputs[1], &report)?;
    write_atomic(&outputs[2], svg.as_bytes())?;
    Ok(CueSummary { poses, legs, ..summary })
}

fn finite_or_null(x: f64) -> serde_json::Value {
    if x.is_finite() {
        json!(x)
    } else {
        serde_json::Value::Null
    }
}

/// Sample `i` of a signal against `t[i]`, thinned for plotting with the peaks kept.
fn against_time(t: &[f64], y: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
    thin((0..t.len()).map(|i| (t[i], y(i))), LINE_POINTS)
}

fn plot(
    t: &[f64],
    poses: &[Pose],
    legs: &[[f64; 6]],
    s: &RunSignals,
    gravity: f64,
    dt: f64,
) -> Result<String> {
    let (pf, _) = fidelity::delivered_signals(poses, dt, gravity);
    let names = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
    let translation =
        (0..3).map(|k| Series::line(names[k], against_time(t, |i| poses[i].to_array()[k]), k)).collect();
    let rotation = (3..6)
        .map(|k| Series::line(names[k], against_time(t, |i| poses[i].to_array()[k].to_degrees()), k))
        .collect();
    let leg_series =
        (0..6).map(|k| Series::line(format!("l{}", k + 1), against_time(t, |i| legs[i][k]), k)).collect();
    let compare = |k: usize, label: &str| Chart {
        title: format!("specific force {label}: vehicle vs platform"),
        x_label: "t (s)".into(),
        y_label: format!("{label} (m/s²)"),
        series: vec![
            Series::line("vehicle", against_time(t, |i| s.specific_force[k][i]), 0),
            Series::line("platform", against_time(t, |i| pf[k][i]), 1),
        ],
        ..Default::default()
    };
    let charts = vec![
        Chart {
            title: "platform translation".into(),
            x_label: "t (s)".into(),
            y_label: "m".into(),
            series: translation,
            ..Default::default()
        },
        Chart {
            title: "platform attitude".into(),
            x_label: "t (s)".into(),
            y_label: "deg".into(),
            series: rotation,
            ..Default::default()
        },
        Chart {
            title: "leg lengths".into(),
            x_label: "t (s)".into(),
            y_label: "m".into(),
            series: leg_series,
            ..Default::default()
        },
        compare(0, "fx"),
        compare(2, "fz"),
    ];
    render_svg(&charts, 1000, 260)
}

pub fn run(args: Args) -> Result<()> {
    if args.tune {
        return super::tune::run(&args);
    }
    let preset = select(&args.platform, args.platform_file.as_deref())?;
    for dir in &args.run_dirs {
        cue_one(&args, &preset, dir)?;
    }
    Ok(())
}

fn cue_one(args: &Args, preset: &Platform, dir: &Path) -> Result<()> {
    let summary = cue_run_dir_with(dir, preset, args.washout.as_deref(), args.cueing, args.quiet)?;
    if !args.quiet {
        let c = summary.limit_counts;
        println!(
            "cued {} samples on {}: coefficient of adequacy {:.3}; limited samples {} (excursion {}, stroke {}, velocity {}, acceleration {}), tilt-rate limited {}",
            summary.samples, summary.platform, summary.coefficient_of_adequacy, c.limited, c.excursion, c.stroke,
            c.velocity, c.acceleration, summary.tilt_limited_samples
        );
        println!(
            "wrote {}, {}, {}",
            summary.platform_csv.display(),
            summary.cueing_json.display(),
            summary.plot_svg.display()
        );
    }
    Ok(())
}
