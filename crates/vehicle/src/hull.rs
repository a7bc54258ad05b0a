//! The hull: a rigid body with six degrees of freedom, its mass properties and the driver's seat.
//!
//! Frames (ISO 8855 / ISO 2631): x forward, y left, z up. The hull frame has its origin at a
//! reference point of the vehicle's drawing (for the presets: as documented in
//! docs/vehicle-presets.md); all hull-frame points of a [`crate::VehicleParams`] are given in it.
//! Attitude is kept as a unit quaternion (no small-angle shortcut); it is reported as roll, pitch,
//! yaw (Z-Y-X): R = Rz(yaw)·Ry(pitch)·Rx(roll), so a positive pitch puts the nose down.

use nalgebra::{Matrix3, Quaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{finite, positive, VehicleError};

/// Mass properties of the sprung hull (everything the road-wheel stations carry).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HullParams {
    /// kg, sprung mass (hull, turret, and the running-gear parts carried by the hull).
    pub mass: f64,
    /// kg·m², inertia tensor about the centre of mass in hull axes (symmetric, positive definite).
    pub inertia: [[f64; 3]; 3],
    /// m, centre of mass in the hull frame.
    pub com: [f64; 3],
}

impl HullParams {
    pub fn validate(&self) -> Result<(), VehicleError> {
        positive("hull.mass", self.mass)?;
        let flat: Vec<f64> = self.inertia.iter().flatten().copied().collect();
        finite("hull.inertia", &flat)?;
        crate::error::within_extent("hull.com", &self.com)?;
        let i = inertia_matrix(&self.inertia);
        if (i - i.transpose()).abs().max() > 1e-9 * i.abs().max() {
            return Err(VehicleError::param("hull.inertia", "must be symmetric"));
        }
        if i.cholesky().is_none() {
            return Err(VehicleError::param("hull.inertia", "must be positive definite"));
        }
        for (a, b, c) in [(0, 1, 2), (1, 2, 0), (2, 0, 1)] {
            if i[(a, a)] > i[(b, b)] + i[(c, c)] + 1e-9 * i.abs().max() {
                return Err(VehicleError::param(
                    "hull.inertia",
                    "principal moments violate the triangle inequality (Ixx <= Iyy + Izz, ...)",
                ));
            }
        }
        Ok(())
    }
}

/// The hull with point masses riding on it (arms, idlers, sprockets, the track's hull-carried
/// part): total mass (kg), centre of mass (m, hull frame) and inertia about it (kg·m², hull axes),
/// by the parallel-axis theorem.
pub(crate) fn with_point_masses(
    hull: &HullParams,
    points: &[(f64, Vector3<f64>)],
) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let com0 = Vector3::from(hull.com);
    let mass = hull.mass + points.iter().map(|p| p.0).sum::<f64>();
    let com = (com0 * hull.mass + points.iter().fold(Vector3::zeros(), |a, (m, r)| a + r * *m)) / mass;
    // m(|d|²·1 − d·dᵀ) of a point mass m at d from the new centre
    let shifted = |m: f64, d: Vector3<f64>| (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m;
    let inertia =
        points.iter().fold(inertia_matrix(&hull.inertia) + shifted(hull.mass, com0 - com), |a, &(m, r)| {
            a + shifted(m, r - com)
        });
    (mass, com, inertia)
}

pub(crate) fn inertia_matrix(i: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::new(i[0][0], i[0][1], i[0][2], i[1][0], i[1][1], i[1][2], i[2][0], i[2][1], i[2][2])
}

/// Rotation matrix (hull to world) of a unit quaternion, without trigonometry.
#[inline]
pub(crate) fn rotation(q: &Quaternion<f64>) -> Matrix3<f64> {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let (xx, yy, zz) = (x * x, y * y, z * z);
    let (xy, xz, yz) = (x * y, x * z, y * z);
    let (wx, wy, wz) = (w * x, w * y, w * z);
    Matrix3::new(
        1.0 - 2.0 * (yy + zz),
        2.0 * (xy - wz),
        2.0 * (xz + wy),
        2.0 * (xy + wz),
        1.0 - 2.0 * (xx + zz),
        2.0 * (yz - wx),
        2.0 * (xz - wy),
        2.0 * (yz + wx),
        1.0 - 2.0 * (xx + yy),
    )
}

/// The hull's heading in the ground plane (unit, world x and y) from its rotation matrix: the
/// horizontal part of its x axis.
#[inline]
pub(crate) fn heading(r: &Matrix3<f64>) -> (f64, f64) {
    heading_and_pitch_tangent(r).0
}

/// [`heading`], and the tangent of the pitch (positive nose down): the x axis's fall over its
/// horizontal part, which the heading's normalisation has at hand.
#[inline]
pub(crate) fn heading_and_pitch_tangent(r: &Matrix3<f64>) -> ((f64, f64), f64) {
    let (hx, hy) = (r[(0, 0)], r[(1, 0)]);
    let horizontal = (hx * hx + hy * hy).sqrt();
    let inv_n = 1.0 / horizontal;
    ((hx * inv_n, hy * inv_n), -r[(2, 0)] / horizontal)
}

/// Quaternion of R = Rz(yaw)·Ry(pitch)·Rx(roll).
pub(crate) fn quaternion_from_euler(roll: f64, pitch: f64, yaw: f64) -> Quaternion<f64> {
    let (sr, cr) = (0.5 * roll).sin_cos();
    let (sp, cp) = (0.5 * pitch).sin_cos();
    let (sy, cy) = (0.5 * yaw).sin_cos();
    Quaternion::new(
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    )
}

/// Roll, pitch, yaw (Z-Y-X) of a rotation matrix (rad).
pub(crate) fn euler_zyx(r: &Matrix3<f64>) -> (f64, f64, f64) {
    let pitch = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
    let roll = angle_of(r[(2, 1)], r[(2, 2)]);
    let yaw = angle_of(r[(1, 0)], r[(0, 0)]);
    (roll, pitch, yaw)
}

/// atan2(y, x), by the cheaper atan(y/x) where x > 0 (the hull upright, heading within ±90°),
/// where the two agree to an ulp.
#[inline]
fn angle_of(y: f64, x: f64) -> f64 {
    if x > 0.0 {
        (y / x).atan()
    } else {
        y.atan2(x)
    }
}

/// q ⊗ exp(ω·dt/2): advances the attitude by a body-frame rotation vector `phi` = ω·dt.
/// Uses a Taylor series for the small angles of a time step (no trigonometry), exact to rounding.
#[inline]
pub(crate) fn rotate_by_body_vector(q: &Quaternion<f64>, phi: &Vector3<f64>) -> Quaternion<f64> {
    let angle2 = phi.norm_squared();
    let h2 = 0.25 * angle2; // (angle/2)²
    let (c, s_over_angle) = if h2 < 1e-4 {
        // cos h and sin(h)/(2h) to O(h⁸): below 1e-19 for h < 0.01; Horner with the factorials'
        // reciprocals, since a division sits on the step's critical path for ≈ 15 cycles
        (
            1.0 + h2 * (-0.5 + h2 * (1.0 / 24.0 - h2 * (1.0 / 720.0))),
            0.5 * (1.0 + h2 * (-1.0 / 6.0 + h2 * (1.0 / 120.0 - h2 * (1.0 / 5040.0)))),
        )
    } else {
        let angle = angle2.sqrt();
        let (s, c) = (0.5 * angle).sin_cos();
        (c, s / angle)
    };
    let dq = Quaternion::new(c, phi.x * s_over_angle, phi.y * s_over_angle, phi.z * s_over_angle);
    let out = q * dq;
    // one Newton step towards unit norm keeps rounding drift from accumulating over long runs
    let n2 = out.norm_squared();
    out * (1.5 - 0.5 * n2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angle_of_is_atan2_in_every_quadrant() {
        for i in 0..720 {
            let a = -std::f64::consts::PI + (i as f64 + 0.5) * std::f64::consts::PI / 360.0;
            for radius in [1e-3, 0.7, 1.0, 25.0] {
                let (y, x) = (radius * a.sin(), radius * a.cos());
                let (ours, reference) = (angle_of(y, x), y.atan2(x));
                assert!((ours - reference).abs() <= 4.0 * f64::EPSILON * reference.abs().max(1.0), "{a}");
            }
        }
        // a turned-round, rolled-over hull still reads back
        let q = quaternion_from_euler(2.8, 0.4, -2.5);
        let (r, p, y) = euler_zyx(&rotation(&q));
        assert!((r - 2.8).abs() < 1e-12 && (p - 0.4).abs() < 1e-12 && (y + 2.5).abs() < 1e-12);
    }

    #[test]
    fn euler_round_trip_and_pitch_sign() {
        let q = quaternion_from_euler(0.1, -0.2, 0.3);
        let (r, p, y) = euler_zyx(&rotation(&q));
        assert!((r - 0.1).abs() < 1e-12 && (p + 0.2).abs() < 1e-12 && (y - 0.3).abs() < 1e-12);
        // positive pitch: the x axis (nose) points down
        let r = rotation(&quaternion_from_euler(0.0, 0.1, 0.0));
        assert!(r[(2, 0)] < 0.0);
    }

    #[test]
    fn body_rotation_update_matches_the_exponential() {
        let q = quaternion_from_euler(0.2, 0.1, -0.4);
        let phi = Vector3::new(1e-3, -2e-3, 5e-4);
        let a = rotate_by_body_vector(&q, &phi);
        let axis = nalgebra::Unit::new_normalize(phi);
        let dq = nalgebra::UnitQuaternion::from_axis_angle(&axis, phi.norm());
        let b = q * dq.into_inner();
        assert!((a - b).norm() < 1e-15);
    }
}
