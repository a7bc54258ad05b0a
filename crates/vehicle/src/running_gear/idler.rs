//! Idler and sprocket: wheels fixed to the hull at the ends of the track run. They carry no load
//! on level ground, and touch it (through the track) when the hull pitches into a ditch or climbs
//! a step. Their contact uses the track's pad stiffness and damping. This is the one place of
//! both hull wheels' ground contact law (`HullWheel::ground_contact`): the idler and the
//! sprocket meet the ground alike, through the track wrapped round them.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::road_wheels::HullPose;
use super::track_contact::TrackParams;
use crate::error::VehicleError;

/// A hull-fixed wheel (idler or sprocket) on both tracks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HullWheelParams {
    /// m, x of the wheel centre in the hull frame.
    pub x: f64,
    /// m, z of the wheel centre in the hull frame.
    pub z: f64,
    /// m, radius: an idler's running surface; a sprocket's pitch circle, where the shoes' pins
    /// sit (`teeth` shoe pitches around).
    pub radius: f64,
    /// kg, the wheel (carried by the hull).
    pub mass: f64,
}

impl HullWheelParams {
    pub fn validate(&self, field: &str) -> Result<(), VehicleError> {
        crate::error::within_extent(&format!("{field}.x"), &[self.x])?;
        crate::error::within_extent(&format!("{field}.z"), &[self.z])?;
        crate::error::positive_length(
            &format!("{field}.radius"),
            self.radius,
            crate::error::MAX_ROLLING_RADIUS,
        )?;
        crate::error::non_negative(&format!("{field}.mass"), self.mass)
    }
}

/// A hull wheel (idler or sprocket) on one track as the model carries it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct HullWheel {
    /// m, the wheel centre relative to the hull's centre of mass, hull frame.
    pub point: Vector3<f64>,
    /// m, the track's outer face round the wheel (`VehicleParams::hull_wheel_pitch_radii` plus half
    /// a shoe): the radius its envelope is rolled with.
    pub radius: f64,
    /// m, the centre height above which the wheel cannot reach its track line's highest ground.
    pub clear_above: f64,
    /// Index into the model's rolling envelopes of its own.
    pub envelope: usize,
}

/// A hull wheel pressing on the ground.
#[derive(Debug, Clone, Copy)]
pub(crate) struct HullWheelContact {
    /// N, the pad force, up.
    pub force: f64,
    /// 1, the envelope's slope under the wheel.
    pub slope: f64,
    /// m, where the force acts (the bottom of the wheel) relative to the centre of mass, world
    /// axes.
    pub point: Vector3<f64>,
    /// m, the wheel centre's height above the centre of mass.
    pub centre_z: f64,
}

impl HullWheel {
    /// The ground's push on this wheel through the track's pads with the hull at `hull`, the
    /// wheel on its rolling envelope (one of `envelopes`); `None` while it is clear of the ground.
    #[inline(always)]
    pub(crate) fn ground_contact(
        &self,
        hull: &HullPose,
        envelopes: &[terrain::RollingEnvelope],
        pad: &TrackParams,
    ) -> Option<HullWheelContact> {
        let r = &hull.r;
        let p = self.point;
        let rw_z = r[(2, 0)] * p.x + r[(2, 1)] * p.y + r[(2, 2)] * p.z;
        // a wheel that cannot reach the highest ground skips the envelope look-up
        if hull.z + rw_z > self.clear_above {
            return None;
        }
        let rw = r * p;
        let s_wheel = hull.s + rw.x * hull.ex + rw.y * hull.ey;
        let (height, slope) = envelopes[self.envelope].at(s_wheel);
        let penetration = height - (hull.z + rw.z);
        if penetration > 0.0 {
            let vz = hull.vz + hull.wx * rw.y - hull.wy * rw.x;
            let force = pad.pad_force(penetration, slope * hull.v_fwd - vz);
            if force > 0.0 {
                let point = Vector3::new(rw.x, rw.y, rw.z - self.radius);
                return Some(HullWheelContact { force, slope, point, centre_z: rw.z });
            }
        }
        None
    }

    /// J, the elastic energy in the pads under this wheel with the hull at attitude `r`, height
    /// `z` and path distance `s`, heading `(ex, ey)`; `None` while it is clear of the ground.
    pub(crate) fn pad_energy(
        &self,
        r: &nalgebra::Matrix3<f64>,
        z: f64,
        s: f64,
        (ex, ey): (f64, f64),
        envelopes: &[terrain::RollingEnvelope],
        pad: &TrackParams,
    ) -> Option<f64> {
        let rw = r * self.point;
        let (height, _) = envelopes[self.envelope].at(s + rw.x * ex + rw.y * ey);
        let pen = height - (z + rw.z);
        if pen > 0.0 {
            Some(0.5 * pad.pad_stiffness * pen * pen)
        } else {
            None
        }
    }
}
