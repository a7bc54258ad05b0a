//! Platform presets: a hexapod geometry and the axis limits its maker publishes.
//! Sources and derivations: docs/motion.md, "Platform presets".

pub mod file;

use serde::{Deserialize, Serialize};

use crate::hexapod::{GeometryParams, Hexapod};
use crate::limits::AxisLimits;

/// A platform: geometry, actuators and the per-axis limits the limiter enforces.
#[derive(Debug, Clone, PartialEq)]
pub struct Platform {
    pub name: String,
    pub description: String,
    pub hexapod: Hexapod,
    pub actuator: ActuatorLimits,
    pub limits: AxisLimits,
}

/// What each leg's actuator can do.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorLimits {
    /// m/s, largest leg speed either way.
    pub velocity: f64,
    /// m/s², largest leg acceleration either way.
    pub acceleration: f64,
}

/// The preset used when `--platform` is not given.
pub const DEFAULT_PLATFORM: &str = "6dof2000e";

/// Names of the presets, default first.
pub const PLATFORM_NAMES: [&str; 1] = ["6dof2000e"];

/// The platform file of the default preset, as `trackride platform show` prints it.
pub const DEFAULT_PLATFORM_TOML: &str = include_str!("6dof2000e.toml");

/// The platform file of the preset named `name`.
pub fn platform_toml(name: &str) -> Option<&'static str> {
    match name {
        "6dof2000e" => Some(DEFAULT_PLATFORM_TOML),
        _ => None,
    }
}

/// The preset named `name`.
pub fn platform(name: &str) -> Option<Platform> {
    platform_toml(name).map(|text| file::parse(text).expect("built-in platform files are valid"))
}

pub fn default_platform() -> Platform {
    medium_6dof2000e()
}

/// A medium electric hexapod of the Moog 6DOF2000E class (250 kg payload): the built-in file
/// 6dof2000e.toml. Axis limits as the maker's datasheet lists them; the joints are those of
/// [`layout_6dof2000e`].
pub fn medium_6dof2000e() -> Platform {
    file::parse(DEFAULT_PLATFORM_TOML).expect("built-in platform file is valid")
}

/// The symmetric layout the 6dof2000e joints were derived from (crates/motion/scripts/
/// derive_6dof2000e_geometry.py) so that every single-axis limit is reachable inside the stroke.
pub fn layout_6dof2000e() -> GeometryParams {
    let deg = f64::to_radians;
    GeometryParams {
        base_radius: 0.858,
        platform_radius: 0.476,
        base_pair_separation: deg(19.4),
        platform_pair_separation: deg(22.0),
        neutral_height: 0.929,
        leg_min: 0.945,
        leg_max: 1.248,
        max_base_joint_angle: deg(45.0),
        max_platform_joint_angle: deg(60.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::Pose;

    #[test]
    fn the_preset_file_holds_the_joints_of_its_layout() {
        let from_file = default_platform().hexapod;
        let from_layout = Hexapod::new(layout_6dof2000e()).unwrap();
        for i in 0..6 {
            for k in 0..3 {
                assert!((from_file.base_joints()[i][k] - from_layout.base_joints()[i][k]).abs() < 1e-15);
                assert!(
                    (from_file.platform_joints()[i][k] - from_layout.platform_joints()[i][k]).abs() < 1e-15
                );
            }
        }
        assert_eq!(from_file.params().leg_max, layout_6dof2000e().leg_max);
    }

    /// The published single-axis limits are reachable inside the stroke and the joint limits,
    /// all the way from neutral (checked on a fine grid along each axis).
    #[test]
    fn published_single_axis_limits_are_reachable_within_the_stroke() {
        for name in PLATFORM_NAMES {
            let p = platform(name).unwrap();
            for axis in 0..6 {
                for limit in [p.limits.excursion_min[axis], p.limits.excursion_max[axis]] {
                    for k in 0..=200 {
                        let mut q = [0.0; 6];
                        q[axis] = limit * k as f64 / 200.0;
                        let check = p.hexapod.check_pose(&Pose::from_array(q), 0.0);
                        assert!(
                            check.violation.is_none(),
                            "{name} axis {axis} at {}: {:?}",
                            q[axis],
                            check.violation
                        );
                    }
                }
            }
        }
    }

    /// And the geometry is not grossly larger than the published workspace: pushing each
    /// translational axis 10 % beyond its published limit leaves the stroke for at least one
    /// direction of each axis, and heave is stroke-limited exactly.
    #[test]
    fn geometry_is_not_oversized() {
        let p = default_platform();
        for axis in 0..3 {
            let outside = [p.limits.excursion_min[axis], p.limits.excursion_max[axis]].iter().any(|&l| {
                let mut q = [0.0; 6];
                q[axis] = 1.1 * l;
                !p.hexapod.is_reachable(&Pose::from_array(q), 0.0)
            });
            assert!(outside, "axis {axis}");
        }
    }
}
