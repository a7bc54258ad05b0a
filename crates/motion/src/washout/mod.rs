//! Classical washout (Reid & Nahon 1985; Conrad & Schmidt 1970 structure).
//!
//! ```text
//!  f (hull frame) ─► scale, soft-limit ─┬─► R(β_prev)·f − g ─► translational HP (3rd order) ─► ∫∫ ─► x
//!                                       └─► low-pass ─► asin(f/g) ─► rate limit ─► tilt ─┐
//!  ω (hull frame) ─► scale, soft-limit ─► rotational HP (2nd order) ─► ∫ ──────────────────┴─(+)─► β
//! ```
//! The high-pass and the integrations are folded into one transfer function per axis (e.g.
//! s³/((s²+2ζωs+ω²)(s+ω_b)) · 1/s² = s/((s²+2ζωs+ω²)(s+ω_b))), so position comes out of a
//! stable filter instead of an open integrator that would drift.

mod params;

pub use params::{
    ChannelFile, ChannelParams, RotationalChannels, RotationalFile, TiltFile, TiltParams,
    TranslationalChannels, TranslationalFile, TranslationalOrder, WashoutError, WashoutFile, WashoutParams,
};

use crate::limiting::soft_saturate;
use crate::pose::{mat_vec, rotation_zyx, Pose};
use numerics::sos::{AnalogSection, FixedCascade};

/// The washout filters' state, one step per sample. Its output is the raw (unlimited) pose.
#[derive(Debug, Clone, Copy)]
pub struct Washout {
    params: WashoutParams,
    dt: f64,
    /// Second order: one section; third order: two.
    translational: [FixedCascade<2>; 3],
    tilt_low_pass: [FixedCascade<1>; 2],
    rotational: [FixedCascade<1>; 3],
    /// rad, tilt angles (roll, pitch) after the rate limit.
    tilt: [f64; 2],
    /// sin of the largest tilt angle, and the largest tilt change per step (rad): constants of
    /// the parameters, out of the per-sample path.
    max_tilt_sin: f64,
    max_tilt_step: f64,
}

/// What one washout step produces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WashoutOutput {
    /// The raw pose (translation from the high-pass channel, attitude = tilt + rotational).
    pub pose: Pose,
    /// rad, the tilt-coordination part of roll and pitch.
    pub tilt: [f64; 2],
    /// True when the tilt rate limit or the tilt-angle limit acted on this sample.
    pub tilt_limited: bool,
}

impl Washout {
    /// Filters for the sample interval `dt` (s). Fails when a parameter is out of range.
    pub fn new(params: WashoutParams, dt: f64) -> Result<Self, WashoutError> {
        params.validate()?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(WashoutError::Invalid {
                key: "dt".into(),
                requirement: "positive and finite",
                value: dt,
            });
        }
        let t = &params.translational;
        let rate_hz = 1.0 / dt;
        let translational = [0, 1, 2].map(|i| {
            let c = t.get(i);
            match params.translational_order {
                TranslationalOrder::Second => FixedCascade::from_analog(
                    &[AnalogSection::double_integrated_high_pass2(c.omega, c.zeta)],
                    rate_hz,
                ),
                TranslationalOrder::Third => FixedCascade::from_analog(
                    &[
                        AnalogSection::double_integrated_high_pass2(c.omega, c.zeta),
                        AnalogSection::high_pass1(c.omega_b),
                    ],
                    rate_hz,
                ),
            }
        });
        let tilt_low_pass = [0, 1].map(|_| {
            FixedCascade::from_analog(
                &[AnalogSection::low_pass2(params.tilt.omega, params.tilt.zeta)],
                rate_hz,
            )
        });
        let rotational = [0, 1, 2].map(|i| {
            let c = params.rotational.get(i);
            FixedCascade::from_analog(&[AnalogSection::band_pass2(c.omega, c.zeta)], rate_hz)
        });
        let max_tilt_sin = params.tilt.max_angle.sin();
        let max_tilt_step = params.tilt.rate_limit * dt;
        Ok(Self {
            params,
            dt,
            translational,
            tilt_low_pass,
            rotational,
            tilt: [0.0; 2],
            max_tilt_sin,
            max_tilt_step,
        })
    }

    pub fn params(&self) -> &WashoutParams {
        &self.params
    }

    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Back to neutral with the filters at rest.
    pub fn reset(&mut self) {
        self.translational.iter_mut().for_each(FixedCascade::reset);
        self.tilt_low_pass.iter_mut().for_each(FixedCascade::reset);
        self.rotational.iter_mut().for_each(FixedCascade::reset);
        self.tilt = [0.0; 2];
    }

    /// One sample. `specific_force` (m/s², hull frame, +9.81 on z at rest) and
    /// `angular_velocity` (rad/s, hull frame) of the vehicle at the driver's seat;
    /// `platform_attitude` = the attitude (roll, pitch, yaw) the platform actually has now,
    /// which turns the specific force into the simulator's inertial frame.
    #[inline]
    pub fn step(
        &mut self,
        specific_force: [f64; 3],
        angular_velocity: [f64; 3],
        platform_attitude: [f64; 3],
    ) -> WashoutOutput {
        let p = &self.params;
        let g = p.gravity;
        // Scale and soft-limit the deviation from 1 g, not 1 g itself (a gain of 0.5 on
        // f_z would otherwise halve gravity).
        let mut f = [0.0; 3];
        for i in 0..3 {
            let c = p.translational.get(i);
            let dev = specific_force[i] - if i == 2 { g } else { 0.0 };
            let scaled = c.gain * soft_saturate(dev, -c.input_limit, c.input_limit, c.input_knee);
            f[i] = scaled + if i == 2 { g } else { 0.0 };
        }
        // Translational channel: acceleration demand in the simulator's inertial frame, gravity removed.
        let r = rotation_zyx(platform_attitude[0], platform_attitude[1], platform_attitude[2]);
        let a = mat_vec(&r, f);
        let demand = [a[0], a[1], a[2] - g];
        let mut translation = [0.0; 3];
        for i in 0..3 {
            translation[i] = self.translational[i].process(demand[i]);
        }
        // Tilt coordination: the sustained part of f_x, f_y through gravity.
        let max_sin = self.max_tilt_sin;
        let fx = self.tilt_low_pass[1].process(f[0]);
        let fy = self.tilt_low_pass[0].process(f[1]);
        // Roll φ gives f_y = g·sin φ; pitch θ gives f_x = −g·sin θ (θ > 0 is nose down).
        let wanted = [(fy / g).clamp(-max_sin, max_sin).asin(), -(fx / g).clamp(-max_sin, max_sin).asin()];
        let mut tilt_limited = (fy / g).abs() > max_sin || (fx / g).abs() > max_sin;
        let max_step = self.max_tilt_step;
        for k in 0..2 {
            let step = (wanted[k] - self.tilt[k]).clamp(-max_step, max_step);
            tilt_limited |= step != wanted[k] - self.tilt[k];
            self.tilt[k] += step;
        }
        // Rotational channel: high-passed rates integrated to angles (small-angle Euler rates).
        let mut rotation = [0.0; 3];
        for i in 0..3 {
            let c = p.rotational.get(i);
            let w = c.gain * soft_saturate(angular_velocity[i], -c.input_limit, c.input_limit, c.input_knee);
            rotation[i] = self.rotational[i].process(w);
        }
        let pose = Pose {
            surge: translation[0],
            sway: translation[1],
            heave: translation[2],
            roll: self.tilt[0] + rotation[0],
            pitch: self.tilt[1] + rotation[1],
            yaw: rotation[2],
        };
        WashoutOutput { pose, tilt: self.tilt, tilt_limited }
    }
}
