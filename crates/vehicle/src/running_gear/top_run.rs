//! The free top run: the track between the rear and front hull wheels as a taut string, where no
//! support rollers carry it.
//!
//! **Why.** A top run of length L under tension T, with the track's mass ρ per metre, has the
//! transverse modes of a string, f_n = n/(2L)·√(T/ρ): for the M113 (L ≈ 3.9 m, ρ = 117 kg/m, T ≈
//! 92 kN) every 3.5 Hz, the fifth at 17.7 Hz, where the shoes pass the sprocket at 10 km/h. The
//! sprocket's and idler's polygons move the run's ends by their chordal sag once per shoe and so
//! drive those modes, and the vibrating run shakes the hull at both ends. Chrono's M113 shows the
//! series in the forces of its sprockets and idlers on the chassis: peaks at 3.7, 7.1, 10.7, 14.2,
//! 17.6 Hz on the left track (183 kN tensioner force) and at 3.2, 6.1, 9.0, 12.0, 15.1 Hz on the
//! right (136 kN), as f_n with each track's tension (docs/scripts/chrono_m113/diagnostics).
//!
//! **Model.** In the hull's side plane the run's transverse displacement w along its line
//! (x ∈ [0, L] from the rear wheel, normal n pointing away from the wheels) is
//!
//! ```text
//! w(x) = e₀(s)·(1 − ξ) + e₁(s)·ξ + Σ qₙ sin(nπξ),    ξ = x/L,
//! ```
//!
//! with e₀, e₁ the ends' displacement by the polygon effect (−½δ(1 − cos 2π(s/p + ψ)), inward by
//! up to the chordal sag δ, `shoes.rs`) and qₙ the string's modal coordinates. The run's mass is
//! carried with the hull as a rigid part (`simulation/model.rs`); w adds the kinetic energy
//! ρ∫(v_h·n)ẇ + ½ρ∫ẇ² (v_h the hull's velocity at the run) and lengthens the loop by ½∫w'²,
//! whose tension does the work (the belt's potential V(L) with L that much longer), and the run's
//! weight acts on w. Lagrange's equations give, for each mode (ρL/2 its mass),
//!
//! ```text
//! ρ∫(a·n + ẅ) φₙ dx = −T (nπ)²/(2L) qₙ − 2ζωₙ (ρL/2) q̇ₙ,
//! ```
//!
//! with a the hull's specific force at the run (acceleration less gravity; linear along it) and
//! ẅ = ṡ²E' + s̈E + Σq̈ₙφₙ, E = ∂w/∂s the ends' shape; for the path distance s the generalised force
//! −ρ∫(a·n + ẅ)E dx − T(e₁ − e₀)(e₁' − e₀')/L; and the hull feels −ρ∫ẅ n dx along the run, with
//! the moment −ρ∫w·n × (a_p − g) dx of the displaced mass, a lever w·n off the line, carried with
//! the line's acceleration a_p and weighing (`simulation/top_runs.rs`). The
//! modal damping ζ is one ratio for every mode. The hull's acceleration in these equations is the
//! previous evaluation's (a lag of one step, 1 ms against a 30 Hz mode's 33 ms; the run's modal
//! masses are a few percent of the hull's, so the lag neither destabilises nor shows in the energy
//! beyond the integrator's own first-order error, test `energy_is_conserved_with_the_belt_and_the_shoes`).
//!
//! The run rests on the road wheels below it where they rise to it (`top_run_wheels.rs`). Left
//! out: its contact with support rollers (a vehicle with rollers has no `[top_run]`: the run then
//! moves with the hull), the ends' motion along the run
//! (the chain's speed fluctuation), and the string modes' effect on the tension beyond ½∫w'².
//!
//! Source: the taut string (e.g. Meirovitch, *Fundamentals of Vibrations*, ch. 8), with the ends'
//! motion split off as a quasi-static shape; checked against a chain of beads in the tests.

use serde::{Deserialize, Serialize};

use super::shoes::{chordal_sag, turned};
use super::top_run_wheels::RunWheel;
use crate::error::VehicleError;
use crate::params::{GRAVITY, MAX_STATIONS_PER_SIDE};

/// The integrals of linear shapes along the run: ∫ξ² dξ and ∫ξ(1 − ξ) dξ.
const THIRD: f64 = 1.0 / 3.0;
const SIXTH: f64 = 1.0 / 6.0;

/// The most string modes a top run may have.
pub const TOP_RUN_MAX_MODES: usize = 16;

/// A free top run (no support rollers).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TopRunParams {
    /// String modes kept (1 to 16): enough to reach past the ride band, n/(2L)·√(T/ρ) > 30 Hz.
    pub modes: u32,
    /// 1, the modal damping ratio of every mode.
    pub damping_ratio: f64,
}

impl TopRunParams {
    pub fn validate(&self) -> Result<(), VehicleError> {
        if self.modes < 1 || self.modes as usize > TOP_RUN_MAX_MODES {
            return Err(VehicleError::param(
                "top_run.modes",
                format!("must be 1 to {TOP_RUN_MAX_MODES}, got {}", self.modes),
            ));
        }
        if !(self.damping_ratio.is_finite() && (0.0..1.0).contains(&self.damping_ratio)) {
            return Err(VehicleError::param(
                "top_run.damping_ratio",
                format!("must be in [0, 1), got {}", self.damping_ratio),
            ));
        }
        Ok(())
    }
}

/// The run's ends moved by the polygons of the wheels they leave and reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TopRunEnds {
    /// m, the chordal sag at the rear (x = 0) and front (x = L) end.
    pub sag: [f64; 2],
    /// The phase (in shoe pitches) of each end relative to the sprocket's lower span, as sine and
    /// cosine.
    pub phase: [(f64, f64); 2],
    /// rad/m, 2π/p.
    pub wavenumber: f64,
}

/// One side's top run as built for a run.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TopRun {
    pub modes: usize,
    /// m; 1/m; kg/m.
    pub length: f64,
    pub inv_length: f64,
    pub mass_per_length: f64,
    /// m, hull frame relative to the COM: where the run leaves the rear wheel (x, z) and its side.
    pub start: (f64, f64),
    pub y: f64,
    /// Unit vectors in the side plane (hull x, z): along the run, and its normal away from the
    /// wheels.
    pub direction: (f64, f64),
    pub normal: (f64, f64),
    /// Per mode: (nπ/L)²/ρ, the modal stiffness T(nπ)²/(2L) per newton of tension over the modal
    /// mass ρL/2; 2ζωₙ at the design tension; ∫φₙ dx (m) and ∫xφₙ dx (m²); ∫(1 − ξ)φₙ dx and
    /// ∫ξφₙ dx (m).
    pub per_tension: [f64; TOP_RUN_MAX_MODES],
    pub damping: [f64; TOP_RUN_MAX_MODES],
    pub integral: [f64; TOP_RUN_MAX_MODES],
    pub moment: [f64; TOP_RUN_MAX_MODES],
    pub to_rear: [f64; TOP_RUN_MAX_MODES],
    pub to_front: [f64; TOP_RUN_MAX_MODES],
    /// m² and m³, over the modes kept: Σ∫(1 − ξ)φₙ·∫φₙ, Σ∫ξφₙ·∫φₙ, Σ∫(1 − ξ)φₙ·∫xφₙ, Σ∫ξφₙ·∫xφₙ,
    /// Σ(∫(1 − ξ)φₙ)², Σ∫(1 − ξ)φₙ·∫ξφₙ, Σ(∫ξφₙ)² ([`Self::load`]).
    pub products: [f64; 7],
    /// The polygons at its ends, when the shoes' excitation is on.
    pub ends: Option<TopRunEnds>,
    /// m, ½∫w'² of the static sag at the design tension: what the loop's rest length includes.
    pub rest_stretch: f64,
    /// The static sag's modal coordinates at the design tension (level hull, at rest).
    pub rest: [f64; TOP_RUN_MAX_MODES],
    /// The road wheels below the run, which it rests on when they rise to it
    /// (`top_run_wheels.rs`).
    pub wheels: [RunWheel; MAX_STATIONS_PER_SIDE],
    pub wheel_count: usize,
}

/// The ends' displacement e (m) along the normal and its first and second derivatives along s.
pub(crate) type EndMotion = [(f64, f64, f64); 2];

/// A run's modal accelerations before the hull's load on them ([`TopRun::prepare`]): their sums
/// against ∫φₙ, ∫xφₙ, ∫(1 − ξ)φₙ and ∫ξφₙ.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct FreeModes([f64; 4]);

/// What the run does to the hull and the path in one evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct TopRunLoad {
    /// N, along the run's normal (hull frame), and N·m, its moment ∫x·f dx about the run's start.
    pub normal_force: f64,
    pub moment_about_start: f64,
    /// N, the generalised force on the path distance s.
    pub along_path: f64,
}

impl TopRun {
    /// The run from the rear wheel's pitch circle (`rear`: its centre, hull x, z relative to the
    /// COM, and radius) to the front one's, at side `y`, of `mass_per_length` (kg/m), at the
    /// design tension `tension` (N).
    pub fn new(
        params: &TopRunParams,
        (rear, rear_radius): ((f64, f64), f64),
        (front, front_radius): ((f64, f64), f64),
        y: f64,
        mass_per_length: f64,
        tension: f64,
    ) -> Self {
        let (direction, length) = super::track_belt::tangent(rear, rear_radius, front, front_radius);
        // the track lies on the left of its direction, outside the wheels
        let normal = (-direction.1, direction.0);
        let start = (rear.0 + rear_radius * normal.0, rear.1 + rear_radius * normal.1);
        let modes = params.modes as usize;
        let rho = mass_per_length;
        let mut run = TopRun {
            modes,
            length,
            inv_length: 1.0 / length,
            mass_per_length: rho,
            start,
            y,
            direction,
            normal,
            per_tension: [0.0; TOP_RUN_MAX_MODES],
            damping: [0.0; TOP_RUN_MAX_MODES],
            integral: [0.0; TOP_RUN_MAX_MODES],
            moment: [0.0; TOP_RUN_MAX_MODES],
            to_rear: [0.0; TOP_RUN_MAX_MODES],
            to_front: [0.0; TOP_RUN_MAX_MODES],
            products: [0.0; 7],
            ends: None,
            rest_stretch: 0.0,
            rest: [0.0; TOP_RUN_MAX_MODES],
            wheels: [RunWheel::default(); MAX_STATIONS_PER_SIDE],
            wheel_count: 0,
        };
        let wave_speed = (tension / rho).sqrt();
        for k in 0..modes {
            let n = (k + 1) as f64;
            let npi = n * std::f64::consts::PI;
            let sign = if (k + 1) % 2 == 0 { 1.0 } else { -1.0 }; // (−1)ⁿ
            run.per_tension[k] = (npi / length).powi(2) / rho;
            run.damping[k] = 2.0 * params.damping_ratio * npi / length * wave_speed;
            run.integral[k] = length * (1.0 - sign) / npi;
            run.moment[k] = -length * length * sign / npi;
            run.to_rear[k] = length / npi;
            run.to_front[k] = -length * sign / npi;
        }
        for k in 0..modes {
            let (r, f) = (run.to_rear[k], run.to_front[k]);
            let terms = [
                r * run.integral[k],
                f * run.integral[k],
                r * run.moment[k],
                f * run.moment[k],
                r * r,
                r * f,
                f * f,
            ];
            for (sum, term) in run.products.iter_mut().zip(terms) {
                *sum += term;
            }
        }
        run.rest = run.static_sag(tension, GRAVITY * normal.1);
        run.rest_stretch = run.string_stretch(&run.rest);
        run
    }

    /// The modal coordinates of the static sag at `tension` (N) with the hull's specific force
    /// `specific` (m/s²) along the normal (g·n_z on a level hull at rest):
    /// T·(nπ)²/(2L)·qₙ = −ρ·specific·∫φₙ.
    pub fn static_sag(&self, tension: f64, specific: f64) -> [f64; TOP_RUN_MAX_MODES] {
        let mut q = [0.0; TOP_RUN_MAX_MODES];
        for (k, qk) in q.iter_mut().enumerate().take(self.modes) {
            let stiffness = tension * self.per_tension[k] * 0.5 * self.mass_per_length * self.length;
            *qk = -self.mass_per_length * specific * self.integral[k] / stiffness;
        }
        q
    }

    /// m, ½∫(Σqₙφₙ')² dx = (π²/4L)·Σn²qₙ².
    fn string_stretch(&self, q: &[f64; TOP_RUN_MAX_MODES]) -> f64 {
        let mut sum = 0.0;
        for (k, &qk) in q.iter().enumerate().take(self.modes) {
            let n = (k + 1) as f64;
            sum += n * n * qk * qk;
        }
        sum * std::f64::consts::PI.powi(2) / (4.0 * self.length)
    }

    /// The ends' displacement and its derivatives along s with the shoes' phase `wave` (the sine
    /// and cosine of 2πs/p, `PolygonEffect::wave`); zero without the polygons.
    #[inline]
    pub fn end_motion(&self, wave: (f64, f64)) -> EndMotion {
        let Some(ends) = &self.ends else { return [(0.0, 0.0, 0.0); 2] };
        std::array::from_fn(|j| {
            let (sag, slope, curvature) =
                chordal_sag(ends.sag[j], ends.wavenumber, turned(wave, ends.phase[j]));
            // inward is against the normal
            (-sag, -slope, -curvature)
        })
    }

    /// m and m/s: the loop's extra length from the run's shape, less its rest value, and its rate,
    /// at modal coordinates `q`, `qd`, ends `e`, the track moving at `v` (m/s).
    #[inline]
    pub fn stretch(
        &self,
        q: &[f64; TOP_RUN_MAX_MODES],
        qd: &[f64; TOP_RUN_MAX_MODES],
        e: &EndMotion,
        v: f64,
    ) -> (f64, f64) {
        let chord = e[1].0 - e[0].0;
        let chord_rate = (e[1].1 - e[0].1) * v;
        let mut sum = 0.0;
        let mut rate = 0.0;
        for k in 0..self.modes {
            let n = (k + 1) as f64;
            sum += n * n * q[k] * q[k];
            rate += n * n * q[k] * qd[k];
        }
        let c = 0.25 * std::f64::consts::PI * std::f64::consts::PI * self.inv_length;
        (
            0.5 * chord * chord * self.inv_length + c * sum - self.rest_stretch,
            chord * chord_rate * self.inv_length + 2.0 * c * rate,
        )
    }

    /// The modal accelerations (into `qdd`) and what the run does to the hull and the path, at
    /// tension `tension` (N), the ends `e` with the track moving at `v` (m/s) and accelerating at
    /// `v_dot` (m/s²), the hull's specific force along the normal at the rear and front end
    /// `specific` (m/s²): [`Self::prepare`], [`Self::load`] and [`Self::finish`] in one, as the
    /// tests check it (the evaluation runs the three apart, the load once per round with the hull).
    #[cfg(test)]
    #[allow(clippy::too_many_arguments)]
    pub fn accelerations(
        &self,
        q: &[f64; TOP_RUN_MAX_MODES],
        qd: &[f64; TOP_RUN_MAX_MODES],
        tension: f64,
        e: &EndMotion,
        v: f64,
        v_dot: f64,
        specific: (f64, f64),
        qdd: &mut [f64; TOP_RUN_MAX_MODES],
    ) -> TopRunLoad {
        let free = self.prepare(q, qd, tension, &[0.0; TOP_RUN_MAX_MODES], qdd);
        let (load, ends) = self.load(&free, tension, e, v, v_dot, specific);
        self.finish(ends, qdd);
        load
    }

    /// What the modal accelerations are before the hull's: the string's own pull and damping,
    /// −T(nπ/L)²/ρ·qₙ − 2ζωₙq̇ₙ, and the road wheels' lift `lift` (m/s²,
    /// [`Self::wheel_load`]), into `qdd` (which [`Self::finish`] completes), and their sums against
    /// the integrals [`Self::load`] takes.
    #[inline]
    pub fn prepare(
        &self,
        q: &[f64; TOP_RUN_MAX_MODES],
        qd: &[f64; TOP_RUN_MAX_MODES],
        tension: f64,
        lift: &[f64; TOP_RUN_MAX_MODES],
        qdd: &mut [f64; TOP_RUN_MAX_MODES],
    ) -> FreeModes {
        let mut sums = [0.0; 4];
        for k in 0..self.modes {
            let a = -tension * self.per_tension[k] * q[k] - self.damping[k] * qd[k] + lift[k];
            qdd[k] = a;
            sums[0] += a * self.integral[k];
            sums[1] += a * self.moment[k];
            sums[2] += a * self.to_rear[k];
            sums[3] += a * self.to_front[k];
        }
        FreeModes(sums)
    }

    /// What the run does to the hull and the path with its modes `free` ([`Self::prepare`]), and
    /// the load along the normal at its two ends (m/s², the hull's specific force plus the ends'
    /// own acceleration) that [`Self::finish`] takes. Each mode's acceleration is
    /// `own − (2/L)(g₀·∫(1 − ξ)φₙ + g₁·∫ξφₙ)`, linear in the ends' load g, so its sums are those
    /// of [`Self::prepare`] less the load's against the sums of the integrals' products, which the
    /// run keeps: no loop over the modes.
    #[inline]
    pub fn load(
        &self,
        free: &FreeModes,
        tension: f64,
        e: &EndMotion,
        v: f64,
        v_dot: f64,
        (f0, f1): (f64, f64),
    ) -> (TopRunLoad, (f64, f64)) {
        let (l, rho) = (self.length, self.mass_per_length);
        // the ends' acceleration ẅ at x = 0 and x = L
        let end_acc = [v * v * e[0].2 + v_dot * e[0].1, v * v * e[1].2 + v_dot * e[1].1];
        // a·n + the ends' quasi-static ẅ, linear along the run: its value at each end
        let (g0, g1) = (f0 + end_acc[0], f1 + end_acc[1]);
        let c = 2.0 * self.inv_length;
        let p = &self.products;
        let integral = free.0[0] - c * (g0 * p[0] + g1 * p[1]);
        let moment = free.0[1] - c * (g0 * p[2] + g1 * p[3]);
        let (d0, d1) = (e[0].1, e[1].1);
        let to_rear = free.0[2] - c * (g0 * p[4] + g1 * p[5]);
        let to_front = free.0[3] - c * (g0 * p[5] + g1 * p[6]);
        let shape = d0 * to_rear + d1 * to_front;
        // ∫ẅ and ∫xẅ of the ends' shape: (1 − ξ) and ξ integrate to L/2, and x·(1 − ξ), x·ξ to L²/6, L²/3
        let quasi = 0.5 * l * (end_acc[0] + end_acc[1]);
        let quasi_moment = l * l * (end_acc[0] * SIXTH + end_acc[1] * THIRD);
        // ∫(a·n + ẅ)·E dx: the linear parts against E = e₀'(1 − ξ) + e₁'ξ, then the modes
        let linear = l * ((g0 * d0 + g1 * d1) * THIRD + (g0 * d1 + g1 * d0) * SIXTH);
        let chord = (e[1].0 - e[0].0) * (e[1].1 - e[0].1) * self.inv_length;
        let load = TopRunLoad {
            normal_force: -rho * (integral + quasi),
            moment_about_start: -rho * (moment + quasi_moment),
            along_path: -rho * (linear + shape) - tension * chord,
        };
        (load, (g0, g1))
    }

    /// The modal accelerations `qdd` that [`Self::prepare`] began, under the ends' load
    /// `(g₀, g₁)` (m/s²) that [`Self::load`] gave.
    #[inline]
    pub fn finish(&self, (g0, g1): (f64, f64), qdd: &mut [f64; TOP_RUN_MAX_MODES]) {
        let c = 2.0 * self.inv_length;
        let shapes = self.to_rear.iter().zip(&self.to_front);
        for (a, (rear, front)) in qdd.iter_mut().zip(shapes).take(self.modes) {
            *a -= c * (g0 * rear + g1 * front);
        }
    }

    /// ∫w dx and ∫ẇ dx (m², m²/s), and ∫x·w dx and ∫x·ẇ dx (m³, m³/s): the displaced mass's
    /// first moments, for its weight's and its motion's share in the hull frame's rotation.
    pub fn displacement_moments(
        &self,
        q: &[f64; TOP_RUN_MAX_MODES],
        qd: &[f64; TOP_RUN_MAX_MODES],
        e: &EndMotion,
        v: f64,
    ) -> [f64; 4] {
        let l = self.length;
        let (u0, u1) = (e[0].1 * v, e[1].1 * v);
        let mut m = [
            0.5 * l * (e[0].0 + e[1].0),
            0.5 * l * (u0 + u1),
            l * l * (e[0].0 * SIXTH + e[1].0 * THIRD),
            l * l * (u0 * SIXTH + u1 * THIRD),
        ];
        for k in 0..self.modes {
            m[0] += q[k] * self.integral[k];
            m[1] += qd[k] * self.integral[k];
            m[2] += q[k] * self.moment[k];
            m[3] += qd[k] * self.moment[k];
        }
        m
    }

    /// J, the run's share of the kinetic and gravitational energy (the belt's potential takes its
    /// stretch): ρ∫(v_h·n)ẇ + ½ρ∫ẇ² + ρ∫v_h·(ω × n)·w − ρ∫(g·n)w, with the hull's velocity along
    /// the normal at the ends `hull_normal_velocity` (m/s), gravity along it `gravity_normal`
    /// (m/s²), and the hull's velocity against the normal's turning ω × n, linear along the run:
    /// `frame_turning` its value at the start and its rate along the run (m/s², 1/s²).
    #[allow(clippy::too_many_arguments)]
    pub fn energy(
        &self,
        q: &[f64; TOP_RUN_MAX_MODES],
        qd: &[f64; TOP_RUN_MAX_MODES],
        e: &EndMotion,
        v: f64,
        hull_normal_velocity: (f64, f64),
        gravity_normal: f64,
        frame_turning: (f64, f64),
    ) -> f64 {
        let (l, rho) = (self.length, self.mass_per_length);
        let (u0, u1) = (e[0].1 * v, e[1].1 * v);
        let (h0, h1) = hull_normal_velocity;
        // linear × linear: ∫(1 − ξ)² = ∫ξ² = L/3, ∫ξ(1 − ξ) = L/6
        let lin = |a0: f64, a1: f64, b0: f64, b1: f64| {
            l * (a0 * b0 / 3.0 + (a0 * b1 + a1 * b0) / 6.0 + a1 * b1 / 3.0)
        };
        let mut e_kin = lin(h0, h1, u0, u1) + 0.5 * lin(u0, u1, u0, u1);
        for ((&rate, &ar), &af) in qd.iter().zip(&self.to_rear).zip(&self.to_front).take(self.modes) {
            e_kin += rate * (h0 * ar + h1 * af) + rate * (u0 * ar + u1 * af) + 0.25 * l * rate * rate;
        }
        let [w, _, xw, _] = self.displacement_moments(q, qd, e, v);
        let (turning, turning_rate) = frame_turning;
        rho * (e_kin + turning * w + turning_rate * xw - gravity_normal * w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m113_like(modes: u32, damping_ratio: f64) -> TopRun {
        let params = TopRunParams { modes, damping_ratio };
        TopRun::new(&params, ((-3.95, -0.12), 0.285), ((0.0, 0.0), 0.279), 1.08, 117.0, 9.2e4)
    }

    /// The static sag of the modes is the string's parabola ρgL²/(8T) at mid-span (to the modes'
    /// truncation), and the run ends on the front wheel's pitch circle.
    #[test]
    fn the_rest_sag_is_the_taut_string_s_parabola() {
        let run = m113_like(16, 0.0);
        let mid: f64 =
            (0..16).map(|k| run.rest[k] * ((k + 1) as f64 * std::f64::consts::FRAC_PI_2).sin()).sum();
        let parabola = 117.0 * GRAVITY * run.normal.1 * run.length.powi(2) / (8.0 * 9.2e4);
        // the parabola's sine series at mid-span, (32/π³)·Σ ±1/n³ over odd n, is alternating: the
        // 16 modes are off by less than its first term left out, n = 17
        let tail = 32.0 / std::f64::consts::PI.powi(3) / 17f64.powi(3);
        assert!((mid + parabola).abs() < tail * parabola, "{mid} vs {parabola}");
        let end = (run.start.0 + run.length * run.direction.0, run.start.1 + run.length * run.direction.1);
        let to_front = (end.0.hypot(end.1) - 0.279).abs();
        assert!(to_front < 1e-12, "the run's end is {to_front} m off the front pitch circle");
    }

    /// A chain of beads (a finite-difference string, 400 segments, ends moved as the polygons move
    /// them) against the modal run, hull at rest: the modal coordinates (the chain's projection on
    /// sin nπξ after taking off the ends' line) and the force on the hull agree.
    #[test]
    fn the_modes_follow_a_chain_of_beads_with_moving_ends() {
        let mut run = m113_like(12, 0.0);
        run.ends = Some(TopRunEnds {
            sag: [0.0122, 0.0124],
            phase: [(0.3f64.sin(), 0.3f64.cos()), (2.1f64.sin(), 2.1f64.cos())],
            wavenumber: 2.0 * std::f64::consts::PI / 0.154,
        });
        let (l, rho, tension) = (run.length, run.mass_per_length, 9.2e4);
        let v = 2.2; // m/s: 14.3 Hz, between the fourth and fifth mode
        let segments = 400;
        let h = l / segments as f64;
        let bead = rho * h;
        let gravity = -GRAVITY * run.normal.1;
        // both start at the rest sag with the ends at s = 0
        let wave = |s: f64| {
            let a = 2.0 * std::f64::consts::PI * s / 0.154;
            (a.sin(), a.cos())
        };
        let mut q = run.rest;
        let mut qd = [0.0; TOP_RUN_MAX_MODES];
        let mut qdd = [0.0; TOP_RUN_MAX_MODES];
        let e0 = run.end_motion(wave(0.0));
        let shape = |q: &[f64; TOP_RUN_MAX_MODES], e: &EndMotion, xi: f64| {
            let mut w = e[0].0 * (1.0 - xi) + e[1].0 * xi;
            for (k, qk) in q.iter().enumerate().take(run.modes) {
                w += qk * ((k + 1) as f64 * std::f64::consts::PI * xi).sin();
            }
            w
        };
        let mut w: Vec<f64> = (0..=segments).map(|i| shape(&q, &e0, i as f64 / segments as f64)).collect();
        // the chain starts moving as the ends' line does, as the modal run's quasi-static part
        let mut wd: Vec<f64> = (0..=segments)
            .map(|i| {
                let xi = i as f64 / segments as f64;
                v * (e0[0].1 * (1.0 - xi) + e0[1].1 * xi)
            })
            .collect();
        let dt = 1e-5;
        let steps = (0.6 / dt) as usize;
        let mut acc = vec![0.0; segments + 1];
        let (mut worst_q, mut worst_force, mut largest_force, mut largest_q): (f64, f64, f64, f64) =
            (0.0, 0.0, 0.0, 0.0);
        for step in 0..steps {
            let s = step as f64 * dt * v;
            let e = run.end_motion(wave(s));
            let load = run.accelerations(&q, &qd, tension, &e, v, 0.0, (-gravity, -gravity), &mut qdd);
            // the chain: its end beads moved, the inner ones pulled by the tension
            w[0] = e[0].0;
            w[segments] = e[1].0;
            let mut chain_force = 0.0;
            for i in 1..segments {
                acc[i] = tension * (w[i + 1] - 2.0 * w[i] + w[i - 1]) / (h * h) / rho + gravity;
                chain_force -= bead * acc[i];
            }
            // the half beads at the ends follow their path
            let end_acc = [v * v * e[0].2, v * v * e[1].2];
            chain_force -= 0.5 * bead * (end_acc[0] + end_acc[1]);
            if step % 400 == 0 && step > 0 {
                let chord = |xi: f64| e[0].0 * (1.0 - xi) + e[1].0 * xi;
                for (k, (qk, rest)) in q.iter().zip(&run.rest).take(5).enumerate() {
                    let n = (k + 1) as f64 * std::f64::consts::PI;
                    let projected: f64 = (1..segments)
                        .map(|i| {
                            let xi = i as f64 / segments as f64;
                            (w[i] - chord(xi)) * (n * xi).sin()
                        })
                        .sum::<f64>()
                        * 2.0
                        / segments as f64;
                    worst_q = worst_q.max((projected - qk).abs());
                    largest_q = largest_q.max((qk - rest).abs());
                }
                worst_force = worst_force.max((chain_force - load.normal_force).abs());
                largest_force = largest_force.max(load.normal_force.abs());
            }
            for i in 1..segments {
                wd[i] += acc[i] * dt;
                w[i] += wd[i] * dt;
            }
            for k in 0..run.modes {
                qd[k] += qdd[k] * dt;
                q[k] += qd[k] * dt;
            }
        }
        assert!(largest_q > 1e-3, "the modes hardly moved: {largest_q} m");
        assert!(worst_q < 0.02 * largest_q, "modal coordinates off by {worst_q} m of {largest_q} m");
        assert!(largest_force > 1e3, "the hull felt only {largest_force} N");
        assert!(worst_force < 0.05 * largest_force, "force off by {worst_force} N of {largest_force} N");
    }
}
