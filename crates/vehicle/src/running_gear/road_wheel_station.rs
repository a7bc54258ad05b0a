//! A road-wheel station: a trailing arm on a torsion bar, an optional hydraulic damper, progressive
//! bump and rebound stops, and the unsprung mass of arm and wheel.
//!
//! The arm angle θ is measured downwards from the hull's x axis, the arm trailing backwards: the
//! wheel centre sits at `pivot + arm_length·(−cos θ, 0, −sin θ)` in the hull frame, so a larger θ
//! lowers the wheel (rebound) and a smaller θ raises it (bump). Travel at the wheel is the arc
//! `arm_length·(θ_static − θ)`, positive in bump.

use serde::{Deserialize, Serialize};

use crate::error::{non_negative, positive, VehicleError};

/// A hydraulic damper acting on the wheel's travel, with separate bump and rebound coefficients
/// and a blow-off valve that softens it above a travel velocity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DamperParams {
    /// N·s/m at the wheel, in bump (compression).
    pub bump: f64,
    /// N·s/m at the wheel, in rebound (extension).
    pub rebound: f64,
    /// m/s, travel velocity above which the blow-off valve opens.
    pub blow_off_velocity: f64,
    /// 1, slope above blow-off as a fraction of the slope below it (0 = force clipped, 1 = no
    /// blow-off).
    pub blow_off_ratio: f64,
}

impl DamperParams {
    pub fn validate(&self, field: &str) -> Result<(), VehicleError> {
        non_negative(&format!("{field}.bump"), self.bump)?;
        non_negative(&format!("{field}.rebound"), self.rebound)?;
        positive(&format!("{field}.blow_off_velocity"), self.blow_off_velocity)?;
        if !(0.0..=1.0).contains(&self.blow_off_ratio) {
            return Err(VehicleError::param(
                format!("{field}.blow_off_ratio"),
                format!("must be in [0, 1], got {}", self.blow_off_ratio),
            ));
        }
        Ok(())
    }

    /// N, damper force resisting the travel velocity `rate` (m/s, positive in bump).
    #[inline]
    pub fn force(&self, rate: f64) -> f64 {
        let c = if rate >= 0.0 { self.bump } else { self.rebound };
        let v = rate.abs();
        // linear up to the blow-off velocity, `blow_off_ratio` times as steep above it
        let magnitude =
            c * (v.min(self.blow_off_velocity) + self.blow_off_ratio * (v - self.blow_off_velocity).max(0.0));
        magnitude.copysign(rate)
    }
}

/// A progressive elastic stop: `F = stiffness·e + progressive·e²` once the travel passes
/// `clearance` by `e`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StopParams {
    /// m of wheel travel from the static position before the stop touches.
    pub clearance: f64,
    /// N/m, initial stiffness.
    pub stiffness: f64,
    /// N/m², growth of the stiffness with penetration.
    pub progressive: f64,
}

impl StopParams {
    pub fn validate(&self, field: &str) -> Result<(), VehicleError> {
        positive(&format!("{field}.clearance"), self.clearance)?;
        positive(&format!("{field}.stiffness"), self.stiffness)?;
        non_negative(&format!("{field}.progressive"), self.progressive)?;
        Ok(())
    }

    /// N, stop force at penetration `e` (m, > 0).
    #[cfg(test)]
    fn force(&self, e: f64) -> f64 {
        e * (self.stiffness + self.progressive * e)
    }

    /// J, elastic energy stored at penetration `e`.
    #[inline]
    fn energy(&self, e: f64) -> f64 {
        e * e * (0.5 * self.stiffness + self.progressive * e / 3.0)
    }
}

/// One road-wheel station of the left track; the right track mirrors it (see
/// [`crate::VehicleParams::right_side_x_offset`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RoadWheelStationParams {
    /// m, x of the arm pivot in the hull frame.
    pub pivot_x: f64,
    /// m, z of the arm pivot in the hull frame.
    pub pivot_z: f64,
    /// m, pivot to wheel centre.
    pub arm_length: f64,
    /// rad, arm angle below the hull's x axis (trailing) at the design ride height.
    pub static_arm_angle: f64,
    /// N·m/rad, torsion bar stiffness.
    pub torsion_stiffness: f64,
    /// N·m·s/rad, internal damping of the torsion bar and arm bearing.
    pub torsion_damping: f64,
    /// N·m, torsion bar torque at `static_arm_angle` (pushing the wheel down). `None`: set from the
    /// static equilibrium so that the hull, at its nominal mass, sits level at design ride height.
    pub preload: Option<f64>,
    /// Hydraulic damper, if the station has one.
    pub damper: Option<DamperParams>,
    /// Bump (compression) stop.
    pub bump_stop: StopParams,
    /// Rebound (extension) stop.
    pub rebound_stop: StopParams,
    /// kg, the road wheel (both halves of a double wheel, with its hub).
    pub wheel_mass: f64,
    /// kg, the trailing arm. Taken as a uniform bar about its pivot: a third of it moves with the
    /// wheel centre, two thirds ride with the hull at the pivot.
    pub arm_mass: f64,
    /// m, road wheel radius (to the tyre's running surface; the track's shoe adds its thickness).
    pub wheel_radius: f64,
}

impl RoadWheelStationParams {
    pub fn validate(&self, field: &str) -> Result<(), VehicleError> {
        crate::error::within_extent(&format!("{field}.pivot_x"), &[self.pivot_x])?;
        crate::error::within_extent(&format!("{field}.pivot_z"), &[self.pivot_z])?;
        crate::error::positive_length(
            &format!("{field}.arm_length"),
            self.arm_length,
            crate::error::MAX_EXTENT,
        )?;
        if !self.static_arm_angle.is_finite() || self.static_arm_angle.abs() >= 1.2 {
            return Err(VehicleError::param(
                format!("{field}.static_arm_angle"),
                format!("must be within ±1.2 rad of the hull x axis, got {}", self.static_arm_angle),
            ));
        }
        positive(&format!("{field}.torsion_stiffness"), self.torsion_stiffness)?;
        non_negative(&format!("{field}.torsion_damping"), self.torsion_damping)?;
        if let Some(p) = self.preload {
            crate::error::finite(&format!("{field}.preload"), &[p])?;
        }
        if let Some(d) = &self.damper {
            d.validate(&format!("{field}.damper"))?;
        }
        self.bump_stop.validate(&format!("{field}.bump_stop"))?;
        self.rebound_stop.validate(&format!("{field}.rebound_stop"))?;
        positive(&format!("{field}.wheel_mass"), self.wheel_mass)?;
        non_negative(&format!("{field}.arm_mass"), self.arm_mass)?;
        crate::error::positive_length(
            &format!("{field}.wheel_radius"),
            self.wheel_radius,
            crate::error::MAX_ROLLING_RADIUS,
        )?;
        Ok(())
    }

    /// kg, what moves with the wheel centre of the station itself: the wheel and a third of the
    /// arm (the track shoes under it come on top, see `TrackParams::ground_run_mass_per_wheel`).
    pub fn unsprung_mass(&self) -> f64 {
        self.wheel_mass + self.arm_mass / 3.0
    }

    /// N/m, vertical wheel rate of the torsion bar at the design position on a level hull.
    pub fn wheel_rate(&self) -> f64 {
        let lever = self.arm_length * self.static_arm_angle.cos();
        self.torsion_stiffness / (lever * lever)
    }

    /// Generalised force on the arm angle θ (N·m; positive pushes the wheel down) from torsion
    /// bar, its damping, damper and stops, at arm rate `theta_dot` (rad/s).
    ///
    /// The scalar statement of the law; the simulation evaluates it lane-wise
    /// (`running_gear::road_wheels`), and a test holds the two to the same bits.
    #[cfg(test)]
    pub(crate) fn arm_torque(&self, theta: f64, theta_dot: f64, theta_free: f64) -> f64 {
        let l = self.arm_length;
        let travel = l * (self.static_arm_angle - theta);
        let travel_rate = -l * theta_dot;
        // wheel-end force resisting bump (N): stops and damper, written without branches (a stop
        // out of contact contributes exactly 0) because their engagement is data-dependent
        let into_bump = (travel - self.bump_stop.clearance).max(0.0);
        let into_rebound = (-travel - self.rebound_stop.clearance).max(0.0);
        let mut resisting = self.bump_stop.force(into_bump) - self.rebound_stop.force(into_rebound);
        if let Some(d) = &self.damper {
            resisting += d.force(travel_rate);
        }
        self.torsion_stiffness * (theta_free - theta) - self.torsion_damping * theta_dot + resisting * l
    }

    /// J, elastic energy in torsion bar and stops at arm angle θ.
    pub(crate) fn elastic_energy(&self, theta: f64, theta_free: f64) -> f64 {
        let l = self.arm_length;
        let travel = l * (self.static_arm_angle - theta);
        let mut e = 0.5 * self.torsion_stiffness * (theta_free - theta).powi(2);
        let into_bump = travel - self.bump_stop.clearance;
        if into_bump > 0.0 {
            e += self.bump_stop.energy(into_bump);
        }
        let into_rebound = -travel - self.rebound_stop.clearance;
        if into_rebound > 0.0 {
            e += self.rebound_stop.energy(into_rebound);
        }
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damper_blows_off_above_its_velocity() {
        let d = DamperParams { bump: 1000.0, rebound: 3000.0, blow_off_velocity: 0.2, blow_off_ratio: 0.5 };
        assert_eq!(d.force(0.1), 100.0);
        assert_eq!(d.force(-0.1), -300.0);
        assert!((d.force(0.4) - (200.0 + 100.0)).abs() < 1e-12);
    }

    #[test]
    fn stop_force_is_the_derivative_of_its_energy() {
        let s = StopParams { clearance: 0.1, stiffness: 1e6, progressive: 3e7 };
        let h = 1e-7;
        let e = 0.02;
        let numeric = (s.energy(e + h) - s.energy(e - h)) / (2.0 * h);
        assert!((numeric - s.force(e)).abs() < 1e-3 * s.force(e));
    }
}
