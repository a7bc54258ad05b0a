//! The track tensioner: the idler on a spring-damper (or a hydraulic adjuster) along an axis in the
//! hull's side plane, set to a preload.
//!
//! Moving the idler a distance x along its axis lengthens the track loop by g·x, with
//! g = −(t_out − t_in)·a the geometric ratio of the idler's wrap (t_in, t_out the unit directions of
//! the spans arriving at and leaving the idler, a the axis; ≈ 2 for an idler pushed straight back
//! with the track wrapped half round it). A tension T in the loop pushes the idler in with g·T, so
//! the tensioner's force F and the tension balance at T = F/g, and a loop stretched by ΔL moves the
//! idler by ΔL/g against the spring: seen from the loop, the tensioner is a spring of k/g² in series
//! with the track's own stiffness, and its damper a damper of c/g². The idler's mass and motion are
//! left out (its spring-mass frequency, √(k/m)/2π ≈ 30 Hz for the M113's 1 MN/m and 26 kg, is above
//! the ride band).

use serde::{Deserialize, Serialize};

use crate::error::{non_negative, positive, VehicleError};

/// The idler's tensioner.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TensionerParams {
    /// N/m, spring rate along the axis.
    pub stiffness: f64,
    /// N·s/m, damping along the axis.
    pub damping: f64,
    /// N, the spring's force with the vehicle at rest on level ground (the track tension there is
    /// this over the wrap's geometric ratio).
    pub preload: f64,
    /// N, the right track's spring force at rest where it is not the left's `preload`: two tracks
    /// set up differently (Chrono's M113 has a shoe more in its right track, which rests at a
    /// lower tension). `None`: both tracks at `preload`.
    pub right_preload: Option<f64>,
    /// Direction (hull frame x, z; normalised when used) in which the tensioner pushes the idler
    /// to tighten the track.
    pub axis: [f64; 2],
}

impl TensionerParams {
    pub fn validate(&self) -> Result<(), VehicleError> {
        positive("tensioner.stiffness", self.stiffness)?;
        non_negative("tensioner.damping", self.damping)?;
        non_negative("tensioner.preload", self.preload)?;
        if let Some(right) = self.right_preload {
            non_negative("tensioner.right_preload", right)?;
        }
        crate::error::finite("tensioner.axis", &self.axis)?;
        if self.axis[0].hypot(self.axis[1]) < 1e-9 {
            return Err(VehicleError::param("tensioner.axis", "must not be zero"));
        }
        Ok(())
    }

    /// N, the spring's force at rest on the left track or the right.
    pub fn preload_on(&self, left: bool) -> f64 {
        match self.right_preload {
            Some(right) if !left => right,
            _ => self.preload,
        }
    }

    /// m (hull x, z): how much further along the axis the idler rests on the left track or the
    /// right than the vehicle's idler centre, which is where the left one rests, at `preload`. The
    /// same spring resting at a side's own force `F` is `(preload − F)/stiffness` longer; zero on
    /// the left and wherever both tracks rest at `preload`.
    pub fn rest_offset(&self, left: bool) -> (f64, f64) {
        let extension = (self.preload - self.preload_on(left)) / self.stiffness;
        let (ax, az) = self.unit_axis();
        (extension * ax, extension * az)
    }

    /// The unit axis.
    pub(crate) fn unit_axis(&self) -> (f64, f64) {
        let n = self.axis[0].hypot(self.axis[1]);
        (self.axis[0] / n, self.axis[1] / n)
    }
}
