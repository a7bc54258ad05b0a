//! `trackride platform`: hexapod presets and kinematics.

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
    /// Joint coordinates and leg stroke of a preset.
    Geometry {
        /// Platform preset (see `trackride platform list`).
        #[arg(long, default_value = DEFAULT_PLATFORM)]
        platform: String,
        /// Print JSON: base_joints, platform_joints (m), leg_min, leg_max, neutral_height (m).
        #[arg(long)]
        json: bool,
    },
    /// Inverse kinematics: the six leg lengths (m) of a pose.
    Ik {
        #[arg(long, default_value = DEFAULT_PLATFORM)]
        platform: String,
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
        PlatformCommand::Geometry { platform, json } => {
            let p = platform_preset(&platform)?;
            let h = &p.hexapod;
            if json {
                let value = json!({
                    "platform": p.name,
                    "base_joints": h.base_joints(),
                    "platform_joints": h.platform_joints(),
                    "leg_min": h.params().leg_min,
                    "leg_max": h.params().leg_max,
                    "neutral_height": h.params().neutral_height,
                    "neutral_leg_length": h.neutral_leg_lengths()[0],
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
        PlatformCommand::Ik { platform, pose, json } => {
            let values = args::list_of("--pose", &pose, 6)?;
            let p = platform_preset(&platform)?;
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
        PlatformCommand::Fk { platform, legs, json } => {
            let values = args::list_of("--legs", &legs, 6)?;
            for (i, v) in values.iter().enumerate() {
                if *v <= 0.0 {
                    return Err(usage(format!("--legs: item {} ({v}) must be positive", i + 1)));
                }
            }
            let p = platform_preset(&platform)?;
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
