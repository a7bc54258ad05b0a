//! The track between road wheels and ground: a unilateral pad spring-damper under each wheel on
//! the wheel's rolling envelope, and the track's grip.
//!
//! A road wheel rides on its shoe, and the shoe on the ground, so the wheel centre can sink no
//! lower than the rolling-circle envelope `e(s)` of its track line for the radius wheel + shoe
//! (`terrain::RollingEnvelope`): it climbs an obstacle's whole height, meeting it as soon as its
//! rim does. Penetration is `δ = e(s_w) − z_wheel` (less the shoe-joint dip, `shoes.rs`); the pad
//! pushes (never pulls) with `max(0, k·δ + c·δ')` along the envelope's normal, `(−σ, 1)·F`
//! (σ = e′), the gradient of the pad's elastic energy, so contact is conservative when undamped.
//! When δ ≤ 0 the wheel has lifted off.

use nalgebra::Vector3;
use numerics::lanes::Lane;
use serde::{Deserialize, Serialize};

use crate::error::{non_negative, positive, VehicleError, MAX_EXTENT};

/// m, the longest shoe pitch accepted: four times that of the heaviest tanks' shoes (about 0.2 m).
const MAX_SHOE_PITCH: f64 = 1.0;

/// m, the longest track loop accepted: once round a vehicle spanning twice [`MAX_EXTENT`].
const MAX_LOOP_LENGTH: f64 = 4.0 * MAX_EXTENT;

/// The track: geometry, pad compliance under each wheel, and grip on the ground.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrackParams {
    /// m, lateral distance between the left and right track centre lines.
    pub gauge: f64,
    /// N/m, vertical stiffness of track pad plus road-wheel tyre under one wheel.
    pub pad_stiffness: f64,
    /// N·s/m, damping of the same.
    pub pad_damping: f64,
    /// 1, traction coefficient: the driving/braking force is limited to this times the normal
    /// load.
    pub traction_coefficient: f64,
    /// N·s/m, lateral resistance of the tracks to side slip (skid steering), whole vehicle.
    pub side_slip_damping: f64,
    /// m, shoe pitch: pin to pin along the track.
    pub shoe_pitch: f64,
    /// kg, one shoe with its pins.
    pub shoe_mass: f64,
    /// Shoes in one track loop.
    pub shoe_count: u32,
    /// m, shoe thickness under the road wheel: the wheel rolls on the envelope for its radius plus
    /// this.
    pub shoe_thickness: f64,
    /// m, length of the gap in the road wheels' running surface at each shoe joint (between the
    /// ends of neighbouring shoes' wheel paths); 0 for a continuous path.
    pub shoe_joint_gap: f64,
    /// N/m, longitudinal stiffness of one whole track loop (EA over the loop length); the tensioner
    /// acts in series with it.
    pub longitudinal_stiffness: f64,
}

impl TrackParams {
    pub fn validate(&self) -> Result<(), VehicleError> {
        crate::error::positive_length("track.gauge", self.gauge, MAX_EXTENT)?;
        positive("track.pad_stiffness", self.pad_stiffness)?;
        non_negative("track.pad_damping", self.pad_damping)?;
        non_negative("track.traction_coefficient", self.traction_coefficient)?;
        non_negative("track.side_slip_damping", self.side_slip_damping)?;
        crate::error::positive_length("track.shoe_pitch", self.shoe_pitch, MAX_SHOE_PITCH)?;
        non_negative("track.shoe_mass", self.shoe_mass)?;
        if self.shoe_count < 4 {
            return Err(VehicleError::param(
                "track.shoe_count",
                format!("needs at least 4, got {}", self.shoe_count),
            ));
        }
        non_negative("track.shoe_thickness", self.shoe_thickness)?;
        if self.loop_length() > MAX_LOOP_LENGTH {
            return Err(VehicleError::param(
                "track.shoe_count",
                format!(
                    "{} shoes of {} m make a loop of {} m, longer than {MAX_LOOP_LENGTH} m",
                    self.shoe_count,
                    self.shoe_pitch,
                    self.loop_length()
                ),
            ));
        }
        non_negative("track.shoe_joint_gap", self.shoe_joint_gap)?;
        if self.shoe_joint_gap >= self.shoe_pitch {
            return Err(VehicleError::param("track.shoe_joint_gap", "must be shorter than the shoe pitch"));
        }
        positive("track.longitudinal_stiffness", self.longitudinal_stiffness)?;
        Ok(())
    }

    /// m, the loop's length: shoes times pitch.
    pub fn loop_length(&self) -> f64 {
        self.shoe_count as f64 * self.shoe_pitch
    }

    /// m, the radius of the track's pin line round a wheel whose running surface has radius
    /// `running_radius`: the pins sit at the shoe's mid-thickness.
    pub fn pin_line_radius(&self, running_radius: f64) -> f64 {
        running_radius + 0.5 * self.shoe_thickness
    }

    /// kg/m, the track's mass per metre of loop.
    pub fn mass_per_length(&self) -> f64 {
        self.shoe_mass / self.shoe_pitch
    }

    /// N, pad force at penetration `penetration` (m) growing at `rate` (m/s); zero in lift-off.
    #[inline]
    pub(crate) fn pad_force(&self, penetration: f64, rate: f64) -> f64 {
        if penetration <= 0.0 {
            return 0.0;
        }
        (self.pad_stiffness * penetration + self.pad_damping * rate).max(0.0)
    }
}

/// Sums over the ground contacts of one evaluation, from which the tangential forces follow
/// without a second pass. Contact k (normal load n_k, ground slope σ_k, point p_k relative to the
/// COM) carries traction `T·n_k/N` along the track, `(ex, ey, σ_k)/√(1 + σ_k²)`, a slope term
/// `−σ_k·n_k` along the heading `h = (ex, ey, 0)`, and side force `S·n_k/N` along
/// `l = (−ey, ex, 0)`.
///
/// The slope terms are the gradient of the pads' energy, read on each track line at `s + p_k·h`:
/// the lines run along the hull's heading, so yawing the hull moves no wheel along its line and
/// the slope terms turn it by no yaw. Their moment is `p_k × (−σ_k·n_k·h)` less what that gives
/// about the yaw's axis, `−σ_k·n_k·(p_k·l)·(tan θ·h + ẑ)` (θ the pitch; the heading turns by
/// tan θ·δ when the hull turns by δ about h). A real track holds the hull against such moments by
/// its lateral friction, the turning resistance μ_t·W·L/4 of skid steering (Wong, Theory of
/// Ground Vehicles, "Steering of tracked vehicles"): tens of kN·m, against a few from a step
/// under one track. With `a_k = n_k/√(1 + σ_k²)`, the traction's force is
/// `(T/N)·(Σa·h + Σaσ·ẑ)` and its moment `(T/N)·(Σa·p × h + Σaσ·(p_y, −p_x, 0))`, so a handful
/// of scalar and vector sums carry every contact.
///
/// `T` is `f64` for contacts one at a time (the hull wheels, the folded total) or
/// a [`numerics::lanes::Lanes`] backend for four road wheels at once: one definition of the sums
/// for both.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ContactSums<T> {
    /// N, Σ n_k.
    pub normal: T,
    /// Σ a_k.
    pub traction_weight: T,
    /// Σ a_k·σ_k.
    pub traction_rise: T,
    /// Σ a_k·p_k.
    pub traction_point: [T; 3],
    /// Σ a_k·σ_k·(p_y, p_x).
    pub traction_rise_point: (T, T),
    /// Σ σ_k·n_k.
    pub slope_load: T,
    /// Σ σ_k·n_k·p_k.
    pub slope_load_point: [T; 3],
    /// Σ n_k·p_k.
    pub load_point: [T; 3],
}

impl<T: Lane> ContactSums<T> {
    /// No contacts yet (`zero` is T's zero).
    #[inline(always)]
    pub fn zeros(zero: T) -> Self {
        ContactSums {
            normal: zero,
            traction_weight: zero,
            traction_rise: zero,
            traction_point: [zero; 3],
            traction_rise_point: (zero, zero),
            slope_load: zero,
            slope_load_point: [zero; 3],
            load_point: [zero; 3],
        }
    }

    /// Adds a contact of normal load `normal` (N; 0 adds exact zeros) on ground of slope `slope`
    /// at `point` (m, relative to the COM, world axes), of a wheel whose centre is `centre_z` (m)
    /// above the COM. The pad's push along the path, −σN, acts at the wheel's centre, as the
    /// gradient of its energy ½k(e(s_w) − z_w)² (the envelope read where the centre is) says; the
    /// traction and the side force act at the ground.
    #[inline(always)]
    pub fn add(&mut self, normal: T, slope: T, point: [T; 3], centre_z: T) {
        // the secant from the slope alone, ahead of the load
        let a = normal * (slope * slope + 1.0).sqrt().recip();
        let a_slope = a * slope;
        let slope_load = slope * normal;
        self.normal += normal;
        self.traction_weight += a;
        self.traction_rise += a_slope;
        self.traction_rise_point.0 += a_slope * point[1];
        self.traction_rise_point.1 += a_slope * point[0];
        self.slope_load += slope_load;
        for (k, &p) in point.iter().enumerate() {
            self.traction_point[k] += p * a;
            self.load_point[k] += p * normal;
        }
        for (k, p) in [point[0], point[1], centre_z].into_iter().enumerate() {
            self.slope_load_point[k] += p * slope_load;
        }
    }

    /// Adds a push `push` (N) along the path on a wheel whose centre is at `centre` (m, relative
    /// to the COM, world axes), the gradient of an energy read on the wheel's track line where its
    /// centre is, as the pad's −σN (the belt's, bent over the ground between the wheels).
    #[inline(always)]
    pub fn push_along(&mut self, push: T, centre: [T; 3]) {
        self.slope_load = self.slope_load - push;
        for (k, p) in centre.into_iter().enumerate() {
            self.slope_load_point[k] = self.slope_load_point[k] - p * push;
        }
    }
}

impl ContactSums<f64> {
    /// Force and moment (about the COM) of traction `traction` and side force `side` (N),
    /// shared in proportion to the normal loads (none without a load), and of the slope terms and
    /// pushes along the path, on a hull heading `(ex, ey)` pitched to `pitch_tangent` (tan θ,
    /// positive nose down).
    #[inline]
    pub fn tangential(
        &self,
        traction: f64,
        side: f64,
        (ex, ey): (f64, f64),
        pitch_tangent: f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        // the cross products with h = (ex, ey, 0) and l = (−ey, ex, 0) written out: their zero
        // components cost nothing
        // no load, no traction or side force: the pushes along the path alone
        let per_load = if self.normal > 0.0 { 1.0 / self.normal } else { 0.0 };
        let k = traction * per_load;
        let side_per_load = side * per_load;
        let along = k * self.traction_weight - self.slope_load;
        let force = Vector3::new(along * ex - side * ey, along * ey + side * ex, k * self.traction_rise);
        let [tx, ty, tz] = self.traction_point;
        let [sx, sy, sz] = self.slope_load_point;
        let [lx, ly, lz] = self.load_point;
        let (rise_py, rise_px) = self.traction_rise_point;
        // k·(p_a × h + Σaσ·(p_y, −p_x, 0)) − p_s × h + (S/N)·(p_n × l) − (p_s·l)·(tan θ·h + ẑ),
        // where −p_s × h about ẑ is +p_s·l: the slope terms' yaw drops out
        let z_lever = k * tz - sz;
        let slope_lever = (sy * ex - sx * ey) * pitch_tangent;
        let moment = Vector3::new(
            k * rise_py - z_lever * ey - side_per_load * lz * ex - slope_lever * ex,
            z_lever * ex - k * rise_px - side_per_load * lz * ey - slope_lever * ey,
            k * (tx * ey - ty * ex) + side_per_load * (lx * ex + ly * ey),
        );
        (force, moment)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sums carry exactly the per-contact forces their definition gives: traction T·n_k/N
    /// along the track (ex, ey, σ_k)/√(1 + σ_k²) and side force S·n_k/N along the lateral at the
    /// contact point, and −σ_k·n_k along the heading at the wheel's centre (0.3 m above it here),
    /// with a push P_k along the heading there too (the belt's, even on a wheel in the air), less
    /// their moment about the yaw's axis (tan θ·h + ẑ).
    #[test]
    fn contact_sums_give_the_per_contact_forces() {
        let contacts = [
            (3.0e4, 0.1, Vector3::new(2.0, 1.2, -1.1), 2.0e3),
            (5.0e4, -0.2, Vector3::new(-1.5, 1.2, -1.0), -4.0e3),
            (1.0e4, 0.0, Vector3::new(0.5, -1.2, -1.2), 0.0),
            (0.0, 0.3, Vector3::new(-2.5, -1.2, -0.9), 7.0e3),
        ];
        let (ex, ey) = (0.8, 0.6);
        let (traction, side) = (2.0e4, -5.0e3);
        let mut sums = ContactSums::default();
        for &(n, sigma, p, push) in &contacts {
            sums.add(n, sigma, [p.x, p.y, p.z], p.z + 0.3);
            sums.push_along(push, [p.x, p.y, p.z + 0.3]);
        }
        let pitch_tangent = 0.15;
        let (force, moment) = sums.tangential(traction, side, (ex, ey), pitch_tangent);
        let total: f64 = contacts.iter().map(|c| c.0).sum();
        let (mut force_ref, mut moment_ref) = (Vector3::zeros(), Vector3::zeros());
        for &(n, sigma, p, push) in &contacts {
            let along_track = Vector3::new(ex, ey, sigma) / (1.0 + sigma * sigma).sqrt();
            let at_ground =
                along_track * (traction * n / total) + Vector3::new(-ey, ex, 0.0) * (side * n / total);
            let at_centre = Vector3::new(ex, ey, 0.0) * (push - sigma * n);
            let centre = p + Vector3::new(0.0, 0.0, 0.3);
            // less its moment about the yaw's axis: the lines turn with the heading
            let lateral = centre.dot(&Vector3::new(-ey, ex, 0.0));
            let yaw_axis = Vector3::new(pitch_tangent * ex, pitch_tangent * ey, 1.0);
            force_ref += at_ground + at_centre;
            moment_ref +=
                p.cross(&at_ground) + centre.cross(&at_centre) + yaw_axis * ((push - sigma * n) * lateral);
        }
        assert!((force - force_ref).norm() < 1e-9 * force_ref.norm(), "{force} vs {force_ref}");
        assert!((moment - moment_ref).norm() < 1e-9 * moment_ref.norm(), "{moment} vs {moment_ref}");
    }
}
