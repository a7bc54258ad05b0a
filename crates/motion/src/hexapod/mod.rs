//! Stewart–Gough hexapod: joint layout, inverse and forward kinematics, Jacobian, workspace.
//!
//! Joint layout (see docs/motion.md): base joints in three pairs centred at 180°, 300° and 60°
//! (measured from +x towards +y), each pair spread by `base_pair_separation`; platform joints in
//! three pairs centred at 120°, 240° and 0°, spread by `platform_pair_separation`. Leg 2k runs
//! from the first joint of base pair k to the platform joint 60° before it, leg 2k+1 from the
//! second joint to the platform joint 60° after it, so the legs form the usual zig-zag.

mod forward;
mod inverse;
mod jacobian;
mod workspace;

pub use forward::ForwardOptions;
pub use workspace::{WorkspaceCheck, WorkspaceViolation};

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Errors in a geometry or in the kinematics.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum HexapodError {
    #[error("hexapod geometry: {field} must be {requirement}, got {value}")]
    InvalidGeometry { field: &'static str, requirement: &'static str, value: f64 },
    #[error(
        "forward kinematics did not converge in {iterations} iterations (leg residual {residual:.3e} m); \
         the leg lengths may be outside the workspace or near a singularity: check them against the stroke \
         or start from a closer pose"
    )]
    NotConverged { iterations: usize, residual: f64 },
    #[error("forward kinematics: the Jacobian is singular at the iterate (pose {pose:?}); the legs are near a singular configuration")]
    Singular { pose: [f64; 6] },
    #[error("forward kinematics: leg {leg} length {value} m is not positive and finite")]
    InvalidLegLength { leg: usize, value: f64 },
}

/// The parameters that define a hexapod (all lengths m, angles rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryParams {
    /// m, radius of the circle through the base joints.
    pub base_radius: f64,
    /// m, radius of the circle through the platform joints.
    pub platform_radius: f64,
    /// rad, angle between the two joints of a base pair, seen from the base centre.
    pub base_pair_separation: f64,
    /// rad, angle between the two joints of a platform pair, seen from the platform centre.
    pub platform_pair_separation: f64,
    /// m, height of the platform-joint plane above the base-joint plane at the neutral pose.
    pub neutral_height: f64,
    /// m, shortest leg (joint centre to joint centre).
    pub leg_min: f64,
    /// m, longest leg.
    pub leg_max: f64,
    /// rad, largest angle between a leg and its base joint's axis (the base normal, +z).
    pub max_base_joint_angle: f64,
    /// rad, largest angle between a leg and its platform joint's axis (the platform normal).
    pub max_platform_joint_angle: f64,
}

fn positive(field: &'static str, value: f64) -> Result<(), HexapodError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(HexapodError::InvalidGeometry { field, requirement: "positive and finite", value })
    }
}

/// The checks both ways of giving a hexapod share: its joints' angle limits in (0, π/2] and a leg
/// range that is one.
fn joint_angles_and_leg_range(
    max_base_joint_angle: f64,
    max_platform_joint_angle: f64,
    leg_min: f64,
    leg_max: f64,
) -> Result<(), HexapodError> {
    for (field, value) in [
        ("max_base_joint_angle", max_base_joint_angle),
        ("max_platform_joint_angle", max_platform_joint_angle),
    ] {
        if !(value.is_finite() && value > 0.0 && value <= std::f64::consts::FRAC_PI_2) {
            return Err(HexapodError::InvalidGeometry { field, requirement: "in (0, π/2] rad", value });
        }
    }
    if leg_max <= leg_min {
        return Err(HexapodError::InvalidGeometry {
            field: "leg_max",
            requirement: "greater than leg_min",
            value: leg_max,
        });
    }
    Ok(())
}

impl GeometryParams {
    pub fn validate(&self) -> Result<(), HexapodError> {
        positive("base_radius", self.base_radius)?;
        positive("platform_radius", self.platform_radius)?;
        positive("neutral_height", self.neutral_height)?;
        positive("leg_min", self.leg_min)?;
        positive("leg_max", self.leg_max)?;
        let below_120 = |field, value: f64| {
            if value.is_finite() && value > 0.0 && value < 120f64.to_radians() {
                Ok(())
            } else {
                Err(HexapodError::InvalidGeometry {
                    field,
                    requirement: "between 0 and 120° (2.094 rad)",
                    value,
                })
            }
        };
        below_120("base_pair_separation", self.base_pair_separation)?;
        below_120("platform_pair_separation", self.platform_pair_separation)?;
        joint_angles_and_leg_range(
            self.max_base_joint_angle,
            self.max_platform_joint_angle,
            self.leg_min,
            self.leg_max,
        )?;
        let hexapod = Hexapod::from_params_unchecked(*self);
        let neutral = hexapod.neutral_leg_lengths();
        for &l in &neutral {
            if l <= self.leg_min || l >= self.leg_max {
                return Err(HexapodError::InvalidGeometry {
                    field: "neutral_height",
                    requirement: "such that the neutral leg length lies strictly inside [leg_min, leg_max]",
                    value: self.neutral_height,
                });
            }
        }
        Ok(())
    }
}

impl GeometryParams {
    /// The joint coordinates and stroke of this symmetric layout.
    pub fn joints(&self) -> JointGeometry {
        Hexapod::from_params_unchecked(*self).params
    }
}

/// A hexapod by its joint coordinates: any layout, not only the symmetric one of
/// [`GeometryParams`]. Lengths m, angles rad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointGeometry {
    /// m, base joint centres in the base frame (x forward, y left, z up), legs 1 to 6.
    pub base_joints: [[f64; 3]; 6],
    /// m, platform joint centres in the platform frame, legs 1 to 6.
    pub platform_joints: [[f64; 3]; 6],
    /// m, height of the platform frame's origin above the base frame's origin at neutral.
    pub neutral_height: f64,
    /// m, shortest leg (joint centre to joint centre).
    pub leg_min: f64,
    /// m, longest leg.
    pub leg_max: f64,
    /// rad, largest angle between a leg and its base joint's axis (the base normal, +z).
    pub max_base_joint_angle: f64,
    /// rad, largest angle between a leg and its platform joint's axis (the platform normal).
    pub max_platform_joint_angle: f64,
}

impl JointGeometry {
    /// Checks values one by one; the error names the field as the platform file spells it.
    pub fn validate(&self) -> Result<(), HexapodError> {
        for (field, joints) in
            [("base_joints", &self.base_joints), ("platform_joints", &self.platform_joints)]
        {
            if let Some(&value) = joints.iter().flatten().find(|v| !v.is_finite()) {
                return Err(HexapodError::InvalidGeometry { field, requirement: "finite", value });
            }
        }
        positive("neutral_height", self.neutral_height)?;
        positive("leg_min", self.leg_min)?;
        positive("leg_max", self.leg_max)?;
        joint_angles_and_leg_range(
            self.max_base_joint_angle,
            self.max_platform_joint_angle,
            self.leg_min,
            self.leg_max,
        )?;
        let hexapod = Hexapod::from_joints_unchecked(*self);
        for l in hexapod.neutral_leg_lengths() {
            if l <= self.leg_min || l >= self.leg_max {
                return Err(HexapodError::InvalidGeometry {
                    field: "neutral_height",
                    requirement: "such that every neutral leg length lies strictly inside [leg_min, leg_max]",
                    value: self.neutral_height,
                });
            }
        }
        // Six legs fix the platform only if their lines are independent at neutral.
        let j = hexapod.jacobian(&crate::pose::Pose::NEUTRAL);
        let m = nalgebra::Matrix6::from_fn(|r, c| j[r][c]);
        let scale = self.leg_max.max(self.neutral_height);
        if m.determinant().abs() < 1e-9 * scale.powi(3) {
            return Err(HexapodError::InvalidGeometry {
                field: "platform_joints",
                requirement: "placed so that the six legs are not singular at neutral",
                value: m.determinant(),
            });
        }
        Ok(())
    }
}

/// A hexapod ready for kinematics: joint coordinates computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hexapod {
    // private, with getters: the joints and the cached constants below derive from `params`
    params: JointGeometry,
    base_joints: [[f64; 3]; 6],
    platform_joints: [[f64; 3]; 6],
    /// (sin, cos) of `params.max_base_joint_angle` and `params.max_platform_joint_angle`, so
    /// the workspace checks compare cosines instead of taking twelve arc cosines per pose.
    max_joint_angle_sin_cos: [(f64, f64); 2],
    /// m, largest distance of a platform joint from the platform origin (how far a rotation
    /// by one radian can move a joint).
    joint_reach: f64,
}

impl Hexapod {
    /// The joint geometry it was built from.
    pub fn params(&self) -> &JointGeometry {
        &self.params
    }

    /// m, base joints in the base frame (z = 0).
    pub fn base_joints(&self) -> &[[f64; 3]; 6] {
        &self.base_joints
    }

    /// m, platform joints in the platform frame (z = 0), whose origin sits at
    /// (0, 0, neutral_height) in the base frame at the neutral pose.
    pub fn platform_joints(&self) -> &[[f64; 3]; 6] {
        &self.platform_joints
    }

    pub fn new(params: GeometryParams) -> Result<Self, HexapodError> {
        params.validate()?;
        Ok(Self::from_params_unchecked(params))
    }

    /// A hexapod of any joint layout.
    pub fn from_joints(geometry: JointGeometry) -> Result<Self, HexapodError> {
        geometry.validate()?;
        Ok(Self::from_joints_unchecked(geometry))
    }

    fn from_joints_unchecked(params: JointGeometry) -> Self {
        let joint_reach = params.platform_joints.iter().map(|p| crate::pose::norm(*p)).fold(0.0, f64::max);
        Self {
            params,
            base_joints: params.base_joints,
            platform_joints: params.platform_joints,
            max_joint_angle_sin_cos: [
                params.max_base_joint_angle.sin_cos(),
                params.max_platform_joint_angle.sin_cos(),
            ],
            joint_reach,
        }
    }

    fn from_params_unchecked(params: GeometryParams) -> Self {
        let mut base_joints = [[0.0; 3]; 6];
        let mut platform_joints = [[0.0; 3]; 6];
        let sixty = 60f64.to_radians();
        for k in 0..3 {
            let centre = (180.0 + 120.0 * k as f64).to_radians();
            for (j, side) in [-1.0, 1.0].into_iter().enumerate() {
                let i = 2 * k + j;
                let ab = centre + side * params.base_pair_separation / 2.0;
                let ap = centre + side * (sixty - params.platform_pair_separation / 2.0);
                base_joints[i] = [params.base_radius * ab.cos(), params.base_radius * ab.sin(), 0.0];
                platform_joints[i] =
                    [params.platform_radius * ap.cos(), params.platform_radius * ap.sin(), 0.0];
            }
        }
        Self::from_joints_unchecked(JointGeometry {
            base_joints,
            platform_joints,
            neutral_height: params.neutral_height,
            leg_min: params.leg_min,
            leg_max: params.leg_max,
            max_base_joint_angle: params.max_base_joint_angle,
            max_platform_joint_angle: params.max_platform_joint_angle,
        })
    }

    /// Leg lengths at the neutral pose (all six equal by symmetry).
    pub fn neutral_leg_lengths(&self) -> [f64; 6] {
        let mut out = [0.0; 6];
        for (i, l) in out.iter_mut().enumerate() {
            let b = self.base_joints[i];
            let p = self.platform_joints[i];
            let d = [p[0] - b[0], p[1] - b[1], self.params.neutral_height + p[2] - b[2]];
            *l = crate::pose::norm(d);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    #[test]
    fn joints_lie_on_their_circles_and_pairs_are_separated_as_specified() {
        let layout = presets::layout_6dof2000e();
        let h = Hexapod::new(layout).unwrap();
        for i in 0..6 {
            let b = h.base_joints[i];
            let p = h.platform_joints[i];
            assert!(((b[0].hypot(b[1])) - layout.base_radius).abs() < 1e-12);
            assert!(((p[0].hypot(p[1])) - layout.platform_radius).abs() < 1e-12);
        }
        // Chord between the two joints of base pair 0: 2 r sin(sep/2).
        let b0 = h.base_joints[0];
        let b1 = h.base_joints[1];
        let chord = (b0[0] - b1[0]).hypot(b0[1] - b1[1]);
        let expected = 2.0 * layout.base_radius * (layout.base_pair_separation / 2.0).sin();
        assert!((chord - expected).abs() < 1e-12);
        // Platform joints of legs 1 and 2 form a pair (centred at 240°... legs from different base pairs).
        let p1 = h.platform_joints[1];
        let p2 = h.platform_joints[2];
        let chord = (p1[0] - p2[0]).hypot(p1[1] - p2[1]);
        let expected = 2.0 * layout.platform_radius * (layout.platform_pair_separation / 2.0).sin();
        assert!((chord - expected).abs() < 1e-12);
    }

    #[test]
    fn invalid_geometry_names_the_field() {
        let mut p = presets::layout_6dof2000e();
        p.leg_max = p.leg_min * 0.5;
        let err = Hexapod::new(p).unwrap_err().to_string();
        assert!(err.contains("leg_max"), "{err}");
        let mut p = presets::layout_6dof2000e();
        p.neutral_height = 3.0;
        assert!(Hexapod::new(p).unwrap_err().to_string().contains("neutral_height"));
        // Each platform joint halfway towards the axis above its base joint: all six legs meet on
        // the axis (at twice the neutral height), so they are singular, while every neutral leg
        // still lies inside the stroke.
        let mut j = presets::default_platform().hexapod.params;
        j.platform_joints = j.base_joints.map(|b| [b[0] / 2.0, b[1] / 2.0, 0.0]);
        let e = Hexapod::from_joints(j).unwrap_err().to_string();
        assert!(e.contains("platform_joints") && e.contains("singular"), "{e}");
    }
}
