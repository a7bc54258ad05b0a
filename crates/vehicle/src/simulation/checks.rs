//! The checks after every step that end a run: a hull tipped past its static stability angles
//! ([`VehicleError::Overturned`]), and a state gone NaN or running away
//! ([`VehicleError::Diverged`]), named so the message says what went wrong.

use nalgebra::Matrix3;

use super::model::Model;
use super::state::{Rates, State};
use crate::error::VehicleError;
use crate::hull::{euler_zyx, rotation};
use crate::running_gear::road_wheels::{Arms, ARM_SWING_LIMIT};

impl Model {
    /// Whether the hull at attitude `r` is tilted past a static stability angle (or upside down):
    /// with ZYX angles, r31 = −sin θ and r32 = sin φ·cos θ.
    #[inline]
    pub(super) fn overturned(&self, r: &Matrix3<f64>) -> bool {
        let (r31, r32, r33) = (r[(2, 0)], r[(2, 1)], r[(2, 2)]);
        r33 <= 0.0
            || r31.abs() > self.sin_stability[1]
            || r32.abs() > self.sin_stability[0] * (1.0 - r31 * r31).max(0.0).sqrt()
    }
}

/// Whether the run may go on after the step that ended at `t` (s) in state `st` (with its arm
/// angles `arms` and the rates evaluated there), stepped at `dt` (s).
#[inline]
pub(super) fn after_step(
    model: &Model,
    st: &State,
    arms: &Arms,
    rates: &Rates,
    dt: f64,
    t: f64,
) -> Result<(), VehicleError> {
    // a hull past its stability angle is overturning: checked first, since on its side the
    // wheel heights no longer fix the arms (∂θ/∂z_w grows as the hull's x-z plane turns
    // horizontal) and the stiff running gear then blows up the step
    if rates.overturned {
        let (roll, pitch, _) = euler_zyx(&rotation(&st.quat));
        let [roll_limit, pitch_limit] = model.stability;
        return Err(VehicleError::Overturned { time: t, roll, pitch, roll_limit, pitch_limit });
    }
    let (accel, alpha) = (&rates.accel, &rates.alpha);
    // a NaN anywhere in a wheel's state reaches the hull's accelerations through its
    // suspension force in the same evaluation
    let finite = st.pos.z.is_finite() && accel.z.is_finite() && alpha.x.is_finite() && alpha.y.is_finite();
    let spin = st.omega.norm_squared() > 30.0 * 30.0;
    let vertical = st.vel.z.abs() > 30.0;
    // the road-wheel lanes checked the arms all at once; wheel by wheel only to say which
    if finite && !spin && !vertical && rates.arms_within_swing_limit {
        return Ok(());
    }
    let what = if !finite {
        Some("the state became NaN or infinite".to_string())
    } else if spin {
        Some(format!("hull angular velocity {:.1} rad/s", st.omega.norm()))
    } else if vertical {
        Some(format!("hull vertical velocity {:.1} m/s", st.vel.z))
    } else {
        let n = model.n();
        let static_theta = model.road_wheels.equilibrium_angles();
        let worst_arm = (arms.theta[..n].iter().zip(&static_theta[..n]))
            .map(|(theta, static_theta)| (theta - static_theta).abs())
            .fold(0.0, f64::max);
        // (the lanes' test also trips when a padding lane, which follows the hull's pitch,
        // passes the limit: then no arm did)
        (worst_arm > ARM_SWING_LIMIT)
            .then(|| format!("a road-wheel arm swung {worst_arm:.2} rad from its static angle"))
    };
    match what {
        None => Ok(()),
        Some(what) => Err(VehicleError::Diverged { time: t, what, dt, suggested_dt: dt / 4.0 }),
    }
}

#[cfg(test)]
mod tests {
    use crate::error::VehicleError;
    use crate::simulation::test_runs::rough_run;
    use numerics::lanes::LaneBackend;

    /// A road wheel thrown 0.55 m up (its arm, 0.45 m long and 0.45 rad below the hull's x axis
    /// at rest, then points 0.9 rad above it: a swing of ≈ 1.35 rad) is reported as an arm swung
    /// past the divergence limit, with the time, on every backend (the lanes' swing test trips,
    /// the wheel-by-wheel check names it).
    #[test]
    fn an_arm_swung_past_its_limit_is_reported() {
        for lanes in LaneBackend::all() {
            let mut sim = rough_run(crate::presets::mbt(), lanes);
            for _ in 0..100 {
                sim.step().unwrap();
            }
            sim.state.wheel_z[2] += 0.55;
            let error = sim.step().unwrap_err();
            let text = error.to_string();
            assert!(
                matches!(&error, VehicleError::Diverged { what, .. } if what.contains("arm swung")),
                "{lanes:?}: {text}"
            );
            assert!(text.contains("0.101"), "{text}");
        }
    }
}
