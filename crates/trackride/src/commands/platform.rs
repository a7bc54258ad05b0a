//! `trackride platform`: hexapod presets, platform files and kinematics.

use std::path::{Path, PathBuf};

use anyhow::Result;
use motion::presets::{self, Platform, DEFAULT_PLATFORM, PLATFORM_NAMES};
use motion::Pose;
use serde_json::json;

use crate::args;
use crate::error::usage;

#[derive(Debug, clap::Subcommand)]
pub enum PlatformCommand {
    /// List the platform presets (the default first).
    List,
    /// Print a preset as a platform file (TOML), a start for `--platform-file`.
    Show {
        /// Platform preset (see `trackride platform list`).
        #[arg(default_value = DEFAULT_PLATFORM)]
        preset: String,
    },
    /// Joint coordinates and leg stroke of a preset.
    Geometry {
        /// Platform preset (see `trackride platform list`).
        #[arg(long, default_value = DEFAULT_PLATFORM)]
        platform: String,
        /// Platform file (TOML, docs/motion.md) instead of a preset.
        #[arg(long, conflicts_with = "platform")]
        platform_file: Option<PathBuf>,
        /// Print JSON: base_joints, platform_joints (m), leg_min, leg_max, neutral_height (m).
        #[arg(long)]
        json: bool,
    },
    /// Inverse kinematics: the six leg lengths (m) of a pose.
    Ik {
        #[arg(long, default_value = DEFAULT_PLATFORM)]
        platform: String,
        /// Platform file (TOML, docs/motion.md) instead of a preset.
        #[arg(long, conflicts_with = "platform")]
        platform_file: Option<PathBuf>,
        /// SURGE,SWAY,HEAVE,ROLL,PITCH,YAW in m and rad, from neutral.
        #[arg(long, allow_hyphen_values = true)]
        pose: String,
        /// Print JSON {"legs": [...]}.
        #[arg(long)]
        json: bool,
    },
    /// Forward kinematics: the pose of six leg lengths (m).
    Fk {
        #[arg(long, default_value = DEFAULT_PLATFORM)]
        platform: String,
        /// Platform file (TOML, docs/motion.md) instead of a preset.
        #[arg(long, conflicts_with = "platform")]
        platform_file: Option<PathBuf>,
        /// L1,...,L6 in m.
        #[arg(long, allow_hyphen_values = true)]
        legs: String,
        /// Print JSON {"pose": [surge, sway, heave, roll, pitch, yaw]}.
        #[arg(long)]
        json: bool,
    },
}

/// The preset named by `--platform`, or a usage error listing the presets.
pub fn platform_preset(name: &str) -> Result<Platform> {
    presets::platform(name).ok_or_else(|| {
        usage(format!("--platform: unknown preset '{name}' (presets: {})", PLATFORM_NAMES.join(", ")))
    })
}

/// The platform of `--platform-file FILE` when given, else the preset `--platform` names.
pub fn select(preset: &str, file: Option<&Path>) -> Result<Platform> {
    match file {
        Some(path) => load_platform_file(path),
        None => platform_preset(preset),
    }
}

/// Reads and checks a platform file: unknown, missing or mistyped keys and bad values come as one
/// line naming the file, the line and the key (exit 2).
pub fn load_platform_file(path: &Path) -> Result<Platform> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| usage(format!("--platform-file: cannot read '{name}': {e}")))?;
    match presets::file::parse(&text) {
        Ok(p) => Ok(p),
        Err(presets::file::ParseError::Toml(e)) => {
            Err(usage(scenario::schema::describe_toml_error(&name, &text, &e)))
        }
        Err(presets::file::ParseError::Value(e)) => {
            let line =
                vehicle::vehicle_file::key_line(&text, &e.key).map(|l| format!(":{l}")).unwrap_or_default();
            Err(usage(format!("{name}{line}: {}", e)))
        }
    }
}

fn fmt6(values: &[f64; 6]) -> String {
    values.iter().map(|v| format!("{v:.6}")).collect::<Vec<_>>().join(",")
}

pub fn run(cmd: PlatformCommand) -> Result<()> {
    match cmd {
        PlatformCommand::List => {
            for name in PLATFORM_NAMES {
                let p = platform_preset(name)?;
                let default = if name == DEFAULT_PLATFORM { " (default)" } else { "" };
                println!("{name}{default}: {}", p.description);
            }
            Ok(())
        }
        PlatformCommand::Show { preset } => {
            let text = presets::platform_toml(&preset).ok_or_else(|| {
                usage(format!("PRESET: unknown preset '{preset}' (presets: {})", PLATFORM_NAMES.join(", ")))
            })?;
            print!("{text}");
            Ok(())
        }
        PlatformCommand::Geometry { platform, platform_file, json } => {
            let p = select(&platform, platform_file.as_deref())?;
            let h = &p.hexapod;
            if json {
                let value = json!({
                    "platform": p.name,
                    "base_joints": h.base_joints(),
                    "platform_joints": h.platform_joints(),
                    "leg_min": h.params().leg_min,
                    "leg_max": h.params().leg_max,
                    "neutral_height": h.params().neutral_height,
                    "neutral_leg_lengths": h.neutral_leg_lengths(),
                    "max_base_joint_angle": h.params().max_base_joint_angle,
                    "max_platform_joint_angle": h.params().max_platform_joint_angle,
                    "actuator": p.actuator,
                    "limits": p.limits,
                });
                crate::output::print_json(&value)?;
            } else {
                println!("platform {}: {}", p.name, p.description);
                println!(
                    "neutral height {:.4} m, legs {:.4}..{:.4} m (neutral {:.4} m)",
                    h.params().neutral_height,
                    h.params().leg_min,
                    h.params().leg_max,
                    h.neutral_leg_lengths()[0]
                );
                println!("leg  base_x   base_y   base_z   plat_x   plat_y   plat_z  (m)");
                for i in 0..6 {
                    let b = h.base_joints()[i];
                    let q = h.platform_joints()[i];
                    println!(
                        "{:>3} {:8.4} {:8.4} {:8.4} {:8.4} {:8.4} {:8.4}",
                        i + 1,
                        b[0],
                        b[1],
                        b[2],
                        q[0],
                        q[1],
                        q[2]
                    );
                }
            }
            Ok(())
        }
        PlatformCommand::Ik { platform, platform_file, pose, json } => {
            let values = args::list_of("--pose", &pose, 6)?;
            let p = select(&platform, platform_file.as_deref())?;
            let pose = Pose::from_array(std::array::from_fn(|i| values[i]));
            let check = p.hexapod.check_pose(&pose, 0.0);
            if json {
                let value = json!({
                    "legs": check.legs,
                    "reachable": check.violation.is_none(),
                    "violation": check.violation.map(|v| format!("{v:?}")),
                });
                crate::output::print_json(&value)?;
            } else {
                println!("{}", fmt6(&check.legs));
                if let Some(v) = check.violation {
                    eprintln!("warning: pose outside the workspace: {v:?}");
                }
            }
            Ok(())
        }
        PlatformCommand::Fk { platform, platform_file, legs, json } => {
            let values = args::list_of("--legs", &legs, 6)?;
            for (i, v) in values.iter().enumerate() {
                if *v <= 0.0 {
                    return Err(usage(format!("--legs: item {} ({v}) must be positive", i + 1)));
                }
            }
            let p = select(&platform, platform_file.as_deref())?;
            let legs: [f64; 6] = std::array::from_fn(|i| values[i]);
            let pose = p.hexapod.forward(&legs).map_err(|e| usage(format!("--legs: {e}")))?;
            let q = pose.to_array();
            let reachable = p.hexapod.is_reachable(&pose, 0.0);
            if json {
                crate::output::print_json(&json!({ "pose": q, "reachable": reachable }))?;
            } else {
                println!("{}", fmt6(&q));
                if !reachable {
                    eprintln!("warning: the legs are outside the stroke or joint limits");
                }
            }
            Ok(())
        }
    }
}
