//! Inverse kinematics: pose to leg vectors and lengths (closed form).

use super::Hexapod;
use crate::pose::{mat_vec, norm, Mat3, Pose};

impl Hexapod {
    /// Leg vectors (base joint to platform joint, base frame, m) at `pose`.
    #[inline]
    pub fn leg_vectors(&self, pose: &Pose) -> [[f64; 3]; 6] {
        self.leg_vectors_rotated(pose, &pose.rotation())
    }

    /// [`Hexapod::leg_vectors`] with `pose.rotation()` already computed as `r`.
    #[inline]
    pub(crate) fn leg_vectors_rotated(&self, pose: &Pose, r: &Mat3) -> [[f64; 3]; 6] {
        let origin = [pose.surge, pose.sway, self.params.neutral_height + pose.heave];
        let mut out = [[0.0; 3]; 6];
        for (i, leg) in out.iter_mut().enumerate() {
            let p = mat_vec(r, self.platform_joints[i]);
            let b = self.base_joints[i];
            *leg = [origin[0] + p[0] - b[0], origin[1] + p[1] - b[1], origin[2] + p[2] - b[2]];
        }
        out
    }

    /// The six leg lengths (m) at `pose`.
    #[inline]
    pub fn inverse(&self, pose: &Pose) -> [f64; 6] {
        let legs = self.leg_vectors(pose);
        let mut out = [0.0; 6];
        for (l, v) in out.iter_mut().zip(&legs) {
            *l = norm(*v);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use crate::pose::Pose;
    use crate::presets;

    #[test]
    fn neutral_leg_length_is_pythagoras_of_the_joint_offsets() {
        let p = presets::layout_6dof2000e();
        let h = crate::Hexapod::new(p).unwrap();
        let legs = h.inverse(&Pose::NEUTRAL);
        // Independent: the horizontal distance between a base joint and its platform joint from
        // the law of cosines on the two circles, then Pythagoras with the neutral height.
        let sixty = 60f64.to_radians();
        let angle_between = sixty - p.platform_pair_separation / 2.0 - p.base_pair_separation / 2.0;
        let horizontal2 = p.base_radius.powi(2) + p.platform_radius.powi(2)
            - 2.0 * p.base_radius * p.platform_radius * angle_between.cos();
        let expected = (horizontal2 + p.neutral_height.powi(2)).sqrt();
        for l in legs {
            assert!((l - expected).abs() < 1e-12, "{l} vs {expected}");
        }
    }

    #[test]
    fn pure_heave_lengthens_every_leg_equally() {
        let h = presets::default_platform().hexapod;
        let l0 = h.inverse(&Pose::NEUTRAL)[0];
        let legs = h.inverse(&Pose { heave: 0.1, ..Pose::NEUTRAL });
        let horizontal2 = l0 * l0 - h.params.neutral_height.powi(2);
        let expected = (horizontal2 + (h.params.neutral_height + 0.1).powi(2)).sqrt();
        for l in legs {
            assert!((l - expected).abs() < 1e-12);
        }
    }
}
