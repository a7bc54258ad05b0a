//! A free top run resting on the road wheels below it.
//!
//! **Why.** Without support rollers the top run passes a few centimetres above the road wheels'
//! running surfaces (the `m113`'s third to fifth wheels 5.9–8.7 cm at design, less the run's
//! sag). Over an obstacle the wheels rise on their arms and the run swings down in its first
//! mode (the `m113`'s by 5.6 cm over a 0.2 m half-round), and the two meet: the run then rests on
//! the wheel, which lifts it, and they push each other through the wheel's tyre and the shoe's
//! pad. A run that the wheels pass through instead swings free against the hull.
//!
//! **Law.** Wheel i's centre c = pivot − ℓ(cos θ, sin θ) in the run's side plane lies at
//! ξ = (c − start)·d/L along the run (d its direction, L its length); the wheel's top, plus half a
//! shoe to the run's pin line, stands a = (c − start)·n + r + h/2 along the run's normal n. The run
//! is there at w(ξ) (`top_run.rs`), so the pad is pressed by δ = a − w(ξ) and pushes with the
//! road wheels' pad law on the ground, F = max(0, k·δ + c·δ̇) for δ > 0 (`TrackParams::pad_force`).
//! F is the gradient of ½kδ² (plus the damping), taken in the model's coordinates:
//!
//! ```text
//! on mode n:      F·sin nπξ                        (lifting the run)
//! on the arm:     −F·∂δ/∂θ,  ∂δ/∂θ = c_θ·n − w_x·(c_θ·d),  c_θ = ℓ(sin θ, −cos θ)
//! on the path s:  F·∂w/∂s                          (the ends' polygon shape)
//! ```
//!
//! with w_x = ∂w/∂x along the run. The arm's share reaches the hull as every arm torque does (the
//! wheel's height is the model's coordinate); the run's, through its ends. Friction between the
//! wheel and the run is left out: the wheel rolls under the run.

use super::top_run::{EndMotion, TopRun, TOP_RUN_MAX_MODES};
use super::track_contact::TrackParams;

/// A road wheel under a free top run, in the run's side plane.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct RunWheel {
    /// The wheel's index in the model's wheel order.
    pub index: usize,
    /// m, the arm's pivot (hull x, z relative to the centre of mass) and length; the radius the
    /// run's pin line rests on the wheel at (its running surface plus half a shoe).
    pub pivot: (f64, f64),
    pub arm_length: f64,
    pub pin_line_radius: f64,
}

/// A wheel's pad pressed into the run, and how that depends on the coordinates.
struct Gap {
    /// m, how far the pad is pressed (> 0 in contact), and m/rad, ∂δ/∂θ.
    depth: f64,
    per_arm: f64,
    /// m/s, δ's rate from the run's modes and the track's motion (the arm's part is ∂δ/∂θ·θ̇).
    rate_from_run: f64,
    /// ∂w/∂s at the wheel (1): the ends' polygon shape there.
    along_path: f64,
    /// sin nπξ per mode.
    shape: [f64; TOP_RUN_MAX_MODES],
}

/// What a run resting on a wheel does to the arm and the path (the modes' share goes into the
/// caller's array).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RunWheelLoad {
    /// N·m, the torque on the wheel's arm (along θ), and N, the force along the path.
    pub arm_torque: f64,
    pub along_path: f64,
}

/// A run's motion in one evaluation, as its pads on the wheels see it.
pub(crate) struct RunMotion<'a> {
    /// The modal coordinates (m) and their rates (m/s); the ends ([`TopRun::end_motion`]).
    pub q: &'a [f64; TOP_RUN_MAX_MODES],
    pub qd: &'a [f64; TOP_RUN_MAX_MODES],
    pub ends: &'a EndMotion,
    /// m/s, the track's speed round the loop.
    pub v: f64,
    /// m, a bound on the run's displacement anywhere ([`TopRun::displacement_bound`]): a wheel
    /// whose top stays below it is clear without a look at the modes.
    pub bound: f64,
}

impl TopRun {
    /// The pad between the run moving as `run` and wheel `wheel` at arm angle cos θ, sin θ;
    /// `None` where the wheel is not under the run or clear of it.
    #[inline]
    fn gap(&self, run: &RunMotion, wheel: &RunWheel, (cos, sin): (f64, f64)) -> Option<Gap> {
        let RunMotion { q, qd, ends: e, v, bound } = *run;
        let l = wheel.arm_length;
        let rel = (wheel.pivot.0 - l * cos - self.start.0, wheel.pivot.1 - l * sin - self.start.1);
        let (d, n) = (self.direction, self.normal);
        let height = rel.0 * n.0 + rel.1 * n.1 + wheel.pin_line_radius;
        if height <= -bound {
            return None;
        }
        let xi = (rel.0 * d.0 + rel.1 * d.1) * self.inv_length;
        if !(0.0..1.0).contains(&xi) {
            return None;
        }
        // sin nπξ and cos nπξ by the angle sum, mode by mode
        let (s1, c1) = (std::f64::consts::PI * xi).sin_cos();
        let (mut s, mut c) = (s1, c1);
        let mut shape = [0.0; TOP_RUN_MAX_MODES];
        let (mut w, mut slope, mut rate) = (e[0].0 * (1.0 - xi) + e[1].0 * xi, e[1].0 - e[0].0, 0.0);
        for k in 0..self.modes {
            shape[k] = s;
            w += q[k] * s;
            rate += qd[k] * s;
            slope += q[k] * (k + 1) as f64 * std::f64::consts::PI * c;
            (s, c) = (s * c1 + c * s1, c * c1 - s * s1);
        }
        let depth = height - w;
        if depth <= 0.0 {
            return None;
        }
        let w_x = slope * self.inv_length;
        let arm = (l * sin, -l * cos);
        let along_path = e[0].1 * (1.0 - xi) + e[1].1 * xi;
        Some(Gap {
            depth,
            per_arm: (arm.0 * n.0 + arm.1 * n.1) - w_x * (arm.0 * d.0 + arm.1 * d.1),
            rate_from_run: -rate - along_path * v,
            along_path,
            shape,
        })
    }

    /// m, a bound on the run's displacement |w| anywhere along it: the ends' largest and every
    /// mode's amplitude.
    pub fn displacement_bound(&self, q: &[f64; TOP_RUN_MAX_MODES], e: &EndMotion) -> f64 {
        q.iter().take(self.modes).fold(e[0].0.abs().max(e[1].0.abs()), |sum, qk| sum + qk.abs())
    }

    /// The run moving as `run`, resting on `wheel` (arm at cos θ, sin θ, turning at `theta_dot`
    /// rad/s) with the pads' law `pad`: what it does to the arm and the path, its lift on the
    /// modes added into `modal` (m/s², the modal force over the modal mass ρL/2). `None` while
    /// clear.
    #[inline]
    pub fn wheel_load(
        &self,
        run: &RunMotion,
        wheel: &RunWheel,
        arm: (f64, f64),
        theta_dot: f64,
        pad: &TrackParams,
        modal: &mut [f64; TOP_RUN_MAX_MODES],
    ) -> Option<RunWheelLoad> {
        let gap = self.gap(run, wheel, arm)?;
        let force = pad.pad_force(gap.depth, gap.per_arm * theta_dot + gap.rate_from_run);
        if force <= 0.0 {
            return None;
        }
        let per_mass = force * 2.0 * self.inv_length / self.mass_per_length;
        for (a, s) in modal.iter_mut().zip(&gap.shape).take(self.modes) {
            *a += per_mass * s;
        }
        Some(RunWheelLoad { arm_torque: -force * gap.per_arm, along_path: force * gap.along_path })
    }

    /// J, the elastic energy ½kδ² of the pad between the run and `wheel` (arm at cos θ, sin θ).
    pub fn wheel_energy(
        &self,
        q: &[f64; TOP_RUN_MAX_MODES],
        e: &EndMotion,
        wheel: &RunWheel,
        arm: (f64, f64),
        pad: &TrackParams,
    ) -> f64 {
        let still = [0.0; TOP_RUN_MAX_MODES];
        let run = RunMotion { q, qd: &still, ends: e, v: 0.0, bound: self.displacement_bound(q, e) };
        self.gap(&run, wheel, arm).map_or(0.0, |g| 0.5 * pad.pad_stiffness * g.depth * g.depth)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::running_gear::top_run::{TopRunEnds, TopRunParams};

    /// A run like the `m113`'s (3.95 m, 117 kg/m, 92 kN, its ends on polygons of 0.154 m pitch)
    /// and a wheel on a 0.33 m arm under its middle, and the pads' law without damping.
    fn run_and_wheel() -> (TopRun, RunWheel, TrackParams) {
        let params = TopRunParams { modes: 9, damping_ratio: 0.0 };
        let mut run = TopRun::new(&params, ((-3.95, -0.12), 0.285), ((0.0, 0.0), 0.249), 1.08, 117.0, 9.2e4);
        let wavenumber = 2.0 * std::f64::consts::PI / 0.154;
        run.ends = Some(TopRunEnds {
            sag: [0.012, 0.011],
            phase: [(0.6f64.sin(), 0.6f64.cos()), (0.0, 1.0)],
            wavenumber,
        });
        let wheel = RunWheel { index: 0, pivot: (-1.7, -0.081), arm_length: 0.33, pin_line_radius: 0.335 };
        let mut pad = crate::presets::m113().track;
        pad.pad_damping = 0.0;
        (run, wheel, pad)
    }

    /// The pad's push on the run's modes, on the arm and along the path is the gradient of its
    /// energy ½kδ² in each coordinate (central differences), with the wheel pressed into the run.
    #[test]
    fn the_run_s_pad_on_a_wheel_pushes_down_its_energy_s_gradient() {
        let (run, wheel, pad) = run_and_wheel();
        let pitch = 0.154;
        let ends_at = |s: f64| run.end_motion(numerics::trig::sin_cos_turns(s / pitch));
        let mut q = [0.0; TOP_RUN_MAX_MODES];
        for (k, qk) in q.iter_mut().enumerate().take(run.modes) {
            *qk = 0.004 * (0.7 * k as f64).cos() / (k + 1) as f64;
        }
        let still = [0.0; TOP_RUN_MAX_MODES];
        // an arm angle that presses the wheel a few millimetres into the run
        let (theta, s) = (0.05, 0.031);
        let arm = |t: f64| (t.cos(), t.sin());
        let energy = |q: &[f64; TOP_RUN_MAX_MODES], t: f64, s: f64| {
            run.wheel_energy(q, &ends_at(s), &wheel, arm(t), &pad)
        };
        let e0 = energy(&q, theta, s);
        assert!(e0 > 10.0, "the wheel is not pressed into the run: {e0} J");
        let mut lift = [0.0; TOP_RUN_MAX_MODES];
        let ends = ends_at(s);
        let motion =
            RunMotion { q: &q, qd: &still, ends: &ends, v: 0.0, bound: run.displacement_bound(&q, &ends) };
        let load = run.wheel_load(&motion, &wheel, arm(theta), 0.0, &pad, &mut lift).unwrap();
        let h = 1e-7;
        let modal_mass = 0.5 * run.mass_per_length * run.length;
        for k in 0..run.modes {
            let (mut up, mut down) = (q, q);
            up[k] += h;
            down[k] -= h;
            let numeric = -(energy(&up, theta, s) - energy(&down, theta, s)) / (2.0 * h);
            let force = lift[k] * modal_mass;
            assert!(
                (force - numeric).abs() < 1e-5 * numeric.abs().max(1.0),
                "mode {k}: {force} vs {numeric} N"
            );
        }
        let numeric = -(energy(&q, theta + h, s) - energy(&q, theta - h, s)) / (2.0 * h);
        assert!(
            (load.arm_torque - numeric).abs() < 1e-5 * numeric.abs(),
            "arm: {} vs {numeric} N·m",
            load.arm_torque
        );
        let numeric = -(energy(&q, theta, s + h) - energy(&q, theta, s - h)) / (2.0 * h);
        assert!(
            (load.along_path - numeric).abs() < 1e-5 * numeric.abs().max(1.0),
            "path: {} vs {numeric} N",
            load.along_path
        );
        // the run pushes the wheel down (away from it) and is lifted
        assert!(lift[0] > 0.0);
    }

    /// A wheel below the run's reach, or beyond its ends, neither pushes nor stores energy.
    #[test]
    fn a_wheel_clear_of_the_run_does_nothing() {
        let (run, mut wheel, pad) = run_and_wheel();
        let q = [0.0; TOP_RUN_MAX_MODES];
        let ends = run.end_motion((0.0, 1.0));
        let mut lift = [0.0; TOP_RUN_MAX_MODES];
        let low = (0.6f64.cos(), 0.6f64.sin());
        let motion =
            RunMotion { q: &q, qd: &q, ends: &ends, v: 1.0, bound: run.displacement_bound(&q, &ends) };
        assert!(run.wheel_load(&motion, &wheel, low, 0.0, &pad, &mut lift).is_none());
        assert_eq!(run.wheel_energy(&q, &ends, &wheel, low, &pad), 0.0);
        wheel.pivot.0 = 0.8;
        assert!(run.wheel_load(&motion, &wheel, (1.0, 0.0), 0.0, &pad, &mut lift).is_none());
        assert_eq!(lift, [0.0; TOP_RUN_MAX_MODES]);
    }
}
