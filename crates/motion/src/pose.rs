//! The platform pose and the rotation convention shared by every module.

use serde::{Deserialize, Serialize};

/// Names of the six degrees of freedom, in the order of [`Pose::to_array`].
pub const DOF_NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// Translation of the platform frame from its neutral position in the base frame (x forward,
/// y left, z up) and its attitude as Z-Y-X Euler angles, R = Rz(yaw)·Ry(pitch)·Rx(roll).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// m, along base x (forward).
    pub surge: f64,
    /// m, along base y (left).
    pub sway: f64,
    /// m, along base z (up).
    pub heave: f64,
    /// rad, about x.
    pub roll: f64,
    /// rad, about y (positive = nose down, by the right-hand rule with z up).
    pub pitch: f64,
    /// rad, about z.
    pub yaw: f64,
}

impl Pose {
    pub const NEUTRAL: Pose = Pose { surge: 0.0, sway: 0.0, heave: 0.0, roll: 0.0, pitch: 0.0, yaw: 0.0 };

    pub fn from_array(v: [f64; 6]) -> Self {
        Self { surge: v[0], sway: v[1], heave: v[2], roll: v[3], pitch: v[4], yaw: v[5] }
    }

    pub fn to_array(self) -> [f64; 6] {
        [self.surge, self.sway, self.heave, self.roll, self.pitch, self.yaw]
    }

    /// Rotation from the platform frame to the base frame.
    pub fn rotation(&self) -> Mat3 {
        rotation_zyx(self.roll, self.pitch, self.yaw)
    }

    /// The pose with every coordinate multiplied by `factor` (a point on the straight line
    /// from neutral to `self`).
    pub fn scaled(self, factor: f64) -> Self {
        let mut v = self.to_array();
        v.iter_mut().for_each(|x| *x *= factor);
        Self::from_array(v)
    }
}

/// Row-major 3×3 matrix.
pub type Mat3 = [[f64; 3]; 3];

/// R = Rz(yaw)·Ry(pitch)·Rx(roll).
pub fn rotation_zyx(roll: f64, pitch: f64, yaw: f64) -> Mat3 {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// Partial derivatives of [`rotation_zyx`] with respect to roll, pitch and yaw.
pub fn rotation_zyx_derivatives(roll: f64, pitch: f64, yaw: f64) -> [Mat3; 3] {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    let d_roll = [
        [0.0, cy * sp * cr + sy * sr, -cy * sp * sr + sy * cr],
        [0.0, sy * sp * cr - cy * sr, -sy * sp * sr - cy * cr],
        [0.0, cp * cr, -cp * sr],
    ];
    let d_pitch = [
        [-cy * sp, cy * cp * sr, cy * cp * cr],
        [-sy * sp, sy * cp * sr, sy * cp * cr],
        [-cp, -sp * sr, -sp * cr],
    ];
    let d_yaw = [
        [-sy * cp, -sy * sp * sr - cy * cr, -sy * sp * cr + cy * sr],
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [0.0, 0.0, 0.0],
    ];
    [d_roll, d_pitch, d_yaw]
}

pub fn mat_vec(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// Mᵀ·v.
pub fn mat_t_vec(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Body angular velocity (platform frame, rad/s) from Z-Y-X Euler angles and their rates.
pub fn body_rate_from_euler_rates(roll: f64, pitch: f64, rates: [f64; 3]) -> [f64; 3] {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let [dr, dp, dy] = rates;
    [dr - dy * sp, dp * cr + dy * cp * sr, -dp * sr + dy * cp * cr]
}

/// The samples a first difference at sample `i` of `n` uses and the time between them (s):
/// central inside, one-sided at the ends.
pub(crate) fn difference_points(i: usize, n: usize, dt: f64) -> (usize, usize, f64) {
    let (before, after) = (i.saturating_sub(1), (i + 1).min(n - 1));
    (before, after, (after - before).max(1) as f64 * dt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_is_the_product_of_elementary_rotations() {
        let (r, p, y): (f64, f64, f64) = (0.3, -0.2, 0.7);
        let rx = [[1.0, 0.0, 0.0], [0.0, r.cos(), -r.sin()], [0.0, r.sin(), r.cos()]];
        let ry = [[p.cos(), 0.0, p.sin()], [0.0, 1.0, 0.0], [-p.sin(), 0.0, p.cos()]];
        let rz = [[y.cos(), -y.sin(), 0.0], [y.sin(), y.cos(), 0.0], [0.0, 0.0, 1.0]];
        let mul = |a: Mat3, b: Mat3| {
            let mut c = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
                }
            }
            c
        };
        let expected = mul(mul(rz, ry), rx);
        let got = rotation_zyx(r, p, y);
        for i in 0..3 {
            for j in 0..3 {
                assert!((expected[i][j] - got[i][j]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let a = [0.3, -0.2, 0.7];
        let d = rotation_zyx_derivatives(a[0], a[1], a[2]);
        for k in 0..3 {
            let h = 1e-6;
            let mut plus = a;
            let mut minus = a;
            plus[k] += h;
            minus[k] -= h;
            let rp = rotation_zyx(plus[0], plus[1], plus[2]);
            let rm = rotation_zyx(minus[0], minus[1], minus[2]);
            for i in 0..3 {
                for j in 0..3 {
                    assert!(((rp[i][j] - rm[i][j]) / (2.0 * h) - d[k][i][j]).abs() < 1e-8);
                }
            }
        }
    }
}
