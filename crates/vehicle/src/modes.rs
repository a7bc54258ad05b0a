//! Modal analysis: the model linearised about its static equilibrium on flat ground, eigenvalues
//! and eigenvectors, and per mode the dominant motion, natural and damped frequency, damping ratio
//! and the paper's decrements.
//!
//! The Jacobian of the simulation's own force evaluation is taken by central differences in the
//! hull's position, a body-frame rotation vector, the wheel heights, the path distance and the free
//! top runs' string modes, and their velocities. Dampers with different bump and rebound
//! coefficients linearise to their mean (the central difference straddles zero velocity). The
//! driving and steering controllers are part of the model, so surge and yaw have (controller)
//! modes too; free rigid-body motions (zero eigenvalues) are not reported. On flat ground the
//! linear model does not depend on speed.
//!
//! The track is taken smooth (no shoe-joint dips, no polygon effect): the joints are an excitation
//! at the shoe-passing frequency, not a stiffness. Linearised about wheels resting in them, the
//! dips' flanks would hold the wheels along the path as a groove does, by an amount that depends
//! on where each wheel happens to sit within a shoe's pitch (the `m113`'s pitch came out 0.76 or
//! 0.95 Hz depending on it, the `mbt`'s 1.05 against 0.88); on the smooth track it is 0.88 Hz,
//! beside the 0.91 Hz the `m113`'s pitch swings at in a run after a half-round (shoes and all,
//! docs/scripts/chrono_m113/latest-table.md).
//!
//! Per complex pair λ = −n ± i·p: natural frequency |λ|/2π, damped frequency p/2π, damping ratio
//! n/|λ|, decrement e^{−nT1/2} (successive extremes on opposite sides), logarithmic decrement
//! n·T1 (T1 = 2π/p), as in the paper's underdamped case and ERRATA item 5. Real roots of the same
//! motion are paired into an overdamped mode with ω_n = √(λ1·λ2), ζ = −(λ1 + λ2)/(2ω_n); a single
//! real root is reported with ζ = 1 and ω_n = |λ|.

use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

use crate::error::VehicleError;
use crate::hull::rotate_by_body_vector;
use crate::manoeuvre::Manoeuvre;
use crate::simulation::{Rates, Simulation, StepSettings};
use crate::VehicleParams;

/// The dominant motion of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Motion {
    Surge,
    Sway,
    Bounce,
    Roll,
    Pitch,
    Yaw,
    WheelHop,
    /// A free top run's string mode (`running_gear/top_run.rs`).
    TopRun,
}

impl Motion {
    /// The name used in JSON and tables, e.g. `"wheel_hop"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Motion::Surge => "surge",
            Motion::Sway => "sway",
            Motion::Bounce => "bounce",
            Motion::Roll => "roll",
            Motion::Pitch => "pitch",
            Motion::Yaw => "yaw",
            Motion::WheelHop => "wheel_hop",
            Motion::TopRun => "top_run",
        }
    }
}

impl std::fmt::Display for Motion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The motions a mode's kinetic energy is shared among.
const MOTIONS: usize = 8;

/// One mode of the whole vehicle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    pub motion: Motion,
    /// Hz, undamped natural frequency |λ|/2π.
    pub natural_frequency_hz: f64,
    /// Hz, damped frequency; `None` when the mode does not oscillate.
    pub damped_frequency_hz: Option<f64>,
    /// 1, damping ratio ζ.
    pub damping_ratio: f64,
    /// 1, the paper's decrement e^{−n·T1/2}; `None` when not oscillating.
    pub decrement: Option<f64>,
    /// 1, logarithmic decrement n·T1; `None` when not oscillating.
    pub log_decrement: Option<f64>,
    /// Share of the mode's kinetic energy in each motion, in [`Motion`] order (surge, sway,
    /// bounce, roll, pitch, yaw, wheel hop, top run).
    pub participation: [f64; MOTIONS],
}

/// Modes of `vehicle` on flat ground at `speed_mps`, sorted by natural frequency.
/// QR sweeps the eigenvalue solver may take: a few per eigenvalue converge a well-scaled matrix.
const SCHUR_SWEEPS: usize = 100_000;

pub fn analyse(vehicle: &VehicleParams, speed_mps: f64) -> Result<Vec<Mode>, VehicleError> {
    if !speed_mps.is_finite() || speed_mps < 0.0 {
        return Err(VehicleError::InvalidManoeuvre {
            field: "speed".into(),
            reason: format!("must be >= 0 m/s, got {speed_mps}"),
        });
    }
    let mut quiet = vehicle.clone();
    quiet.engine = None;
    let terrain = terrain::Profile::flat(vehicle.track.gauge, 200.0);
    let smooth = StepSettings { shoe_excitation: false, ..StepSettings::new(1e-3) };
    let sim = Simulation::with_settings(quiet, terrain, Manoeuvre::constant(speed_mps), Vec::new(), smooth)?;
    let a = jacobian(&sim);
    let n = sim.wheel_count();
    let model = sim.model();
    let top_runs = model.top_run_modes();
    let strings = top_runs[0].0 + top_runs[1].0;
    let dofs = 7 + n + strings; // x y z φx φy φz, wheels, s, top runs' modes

    // nalgebra's plain `complex_eigenvalues` iterates until the Schur form converges, which for
    // parts of wildly different scale (an arm of 1e9 kg on an 11 t hull) is never: cap the sweeps
    let eigenvalues = nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, SCHUR_SWEEPS)
        .ok_or_else(|| VehicleError::Modes {
            reason: format!(
                "the eigenvalues did not converge in {SCHUR_SWEEPS} QR sweeps: are the masses and \
                 stiffnesses of the parts in scale with the hull's?"
            ),
        })?
        .complex_eigenvalues();
    let scale = eigenvalues.iter().map(|l| l.norm()).fold(0.0, f64::max);
    let mut weights = vec![0.0; dofs];
    weights[0] = model.horizontal_mass;
    weights[1] = model.horizontal_mass;
    weights[2] = model.hull_mass;
    weights[3] = model.inertia[(0, 0)];
    weights[4] = model.inertia[(1, 1)];
    weights[5] = model.inertia[(2, 2)];
    for i in 0..n {
        weights[6 + i] = model.wheels[i].unsprung_mass;
    }
    let mut at = 7 + n;
    for &(modes, mass) in &top_runs {
        weights[at..at + modes].fill(mass);
        at += modes;
    }
    let mut complex = Vec::new();
    let mut real: Vec<(Motion, f64, [f64; MOTIONS])> = Vec::new();
    for lambda in eigenvalues.iter() {
        // a repeated real root (a critically damped controller) splits under finite differences
        // into a pair with a small imaginary part (the `m113`'s surge by 4e-3 of |λ|): treat
        // |Im λ| < 1e-2·|λ| as real. A true pair that close to the axis has ζ > 0.99995 and a
        // decrement below e^-300: it does not swing either
        let is_real = lambda.im.abs() < 1e-2 * lambda.norm();
        if lambda.norm() < 1e-7 * scale.max(1.0) || lambda.im < 0.0 {
            continue;
        }
        let v = eigenvector(&a, *lambda)
            .ok_or_else(|| VehicleError::Modes { reason: format!("no eigenvector for λ = {lambda:e}") })?;
        let participation = participation(&v, &weights, n);
        let motion = dominant(&participation);
        if is_real {
            real.push((motion, lambda.re, participation));
        } else {
            complex.push((motion, *lambda, participation));
        }
    }
    let mut modes = Vec::new();
    for (motion, l, participation) in complex {
        let wn = l.norm();
        let nd = -l.re;
        let p = l.im;
        let period = 2.0 * std::f64::consts::PI / p;
        modes.push(Mode {
            motion,
            natural_frequency_hz: wn / (2.0 * std::f64::consts::PI),
            damped_frequency_hz: Some(p / (2.0 * std::f64::consts::PI)),
            damping_ratio: nd / wn,
            decrement: Some((-nd * period / 2.0).exp()),
            log_decrement: Some(nd * period),
            participation,
        });
    }
    // pair real roots of the same motion, slowest with fastest in turn
    real.sort_by(|a, b| (a.0 as u8).cmp(&(b.0 as u8)).then(a.1.abs().total_cmp(&b.1.abs())));
    let mut i = 0;
    while i < real.len() {
        let j = (i..real.len()).take_while(|&k| real[k].0 == real[i].0).last().unwrap_or(i);
        let (mut lo, mut hi) = (i, j);
        while lo <= hi {
            let (motion, l1, p) = real[lo];
            if lo < hi {
                let l2 = real[hi].1;
                let wn = (l1 * l2).abs().sqrt();
                modes.push(Mode {
                    motion,
                    natural_frequency_hz: wn / (2.0 * std::f64::consts::PI),
                    damped_frequency_hz: None,
                    damping_ratio: -(l1 + l2) / (2.0 * wn),
                    decrement: None,
                    log_decrement: None,
                    participation: p,
                });
            } else {
                modes.push(Mode {
                    motion,
                    natural_frequency_hz: l1.abs() / (2.0 * std::f64::consts::PI),
                    damped_frequency_hz: None,
                    damping_ratio: 1.0,
                    decrement: None,
                    log_decrement: None,
                    participation: p,
                });
            }
            lo += 1;
            if hi == 0 {
                break;
            }
            hi -= 1;
        }
        i = j + 1;
    }
    modes.sort_by(|a, b| a.natural_frequency_hz.total_cmp(&b.natural_frequency_hz));
    Ok(modes)
}

/// Evaluations of the forces per Jacobian column with free top runs.
const COUPLED_EVALUATIONS: usize = 4;

/// d(state)/dt linearised: rows/columns are [x, y, z, φ, wheel z, s, top-run q | v, ω, wheel vz,
/// top-run q̇], the top runs' modes left then right.
fn jacobian(sim: &Simulation) -> DMatrix<f64> {
    let model = sim.model();
    let base = *sim.state();
    let n = model.n();
    let strings = model.top_run_modes().map(|(modes, _)| modes);
    let m = strings[0] + strings[1];
    // (side, mode) of each string coordinate, in order
    let string = |j: usize| if j < strings[0] { (0, j) } else { (1, j - strings[0]) };
    let p = 7 + n + m;
    let size = p + 6 + n + m;
    let f = |x: &DVector<f64>| -> DVector<f64> {
        let mut st = base;
        st.pos.x += x[0];
        st.pos.y += x[1];
        st.pos.z += x[2];
        st.quat = rotate_by_body_vector(&base.quat, &nalgebra::Vector3::new(x[3], x[4], x[5]));
        for i in 0..n {
            st.wheel_z[i] += x[6 + i];
        }
        st.s += x[6 + n];
        for j in 0..m {
            let (side, k) = string(j);
            st.top_q[side][k] += x[7 + n + j];
            st.top_qd[side][k] += x[p + 6 + n + j];
        }
        st.vel.x += x[p];
        st.vel.y += x[p + 1];
        st.vel.z += x[p + 2];
        st.omega.x += x[p + 3];
        st.omega.y += x[p + 4];
        st.omega.z += x[p + 5];
        for i in 0..n {
            st.wheel_vz[i] += x[p + 6 + i];
        }
        let mut arms = model.exact_arms(&st);
        let mut r = Rates::default();
        // with loads: the model has no engine and no events, so they only set the free top runs
        // moving with the hull, by a fixed point that starts from the previous evaluation's
        // accelerations; evaluating again converges it (each round takes off about the runs'
        // share of the mass, a few percent), as a time step does across steps
        for _ in 0..if m > 0 { COUPLED_EVALUATIONS } else { 1 } {
            model.evaluate_with(0.0, 0.0, &st, &mut arms, &mut r, true);
        }
        let mut d = DVector::zeros(size);
        d[0] = st.vel.x;
        d[1] = st.vel.y;
        d[2] = st.vel.z;
        // φ' = ω to first order about φ = 0
        d[3] = st.omega.x;
        d[4] = st.omega.y;
        d[5] = st.omega.z;
        for i in 0..n {
            d[6 + i] = st.wheel_vz[i];
        }
        d[6 + n] = r.s_dot;
        for j in 0..m {
            let (side, k) = string(j);
            d[7 + n + j] = st.top_qd[side][k];
            d[p + 6 + n + j] = r.top_qdd[side][k];
        }
        d[p] = r.accel.x;
        d[p + 1] = r.accel.y;
        d[p + 2] = r.accel.z;
        d[p + 3] = r.alpha.x;
        d[p + 4] = r.alpha.y;
        d[p + 5] = r.alpha.z;
        for i in 0..n {
            d[p + 6 + i] = r.wheel_az[i];
        }
        d
    };
    let mut a = DMatrix::zeros(size, size);
    for j in 0..size {
        let h = 1e-6;
        let mut xp = DVector::zeros(size);
        xp[j] = h;
        let xm = -xp.clone();
        let col = (f(&xp) - f(&xm)) / (2.0 * h);
        a.set_column(j, &col);
    }
    a
}

/// Eigenvector of `a` for `lambda` by inverse iteration with a slightly shifted λ.
fn eigenvector(a: &DMatrix<f64>, lambda: Complex<f64>) -> Option<DVector<Complex<f64>>> {
    let size = a.nrows();
    let shift = lambda + Complex::new(1e-9, 1e-9) * lambda.norm().max(1.0);
    let m = DMatrix::from_fn(size, size, |i, j| {
        let v = Complex::new(a[(i, j)], 0.0);
        if i == j {
            v - shift
        } else {
            v
        }
    });
    let lu = m.lu();
    let mut v = DVector::from_fn(size, |i, _| {
        Complex::new(1.0 + (i as f64 * 0.37).sin(), 0.5 * (i as f64 * 0.91).cos())
    });
    for _ in 0..3 {
        v = lu.solve(&v)?;
        let norm = v.norm();
        if !norm.is_finite() || norm == 0.0 {
            return None;
        }
        v /= Complex::new(norm, 0.0);
    }
    Some(v)
}

/// Kinetic-energy share of each motion in a mode: the velocity part of the eigenvector is λ times
/// its position part, so the position part weighted by mass gives the same shares.
fn participation(v: &DVector<Complex<f64>>, weights: &[f64], n: usize) -> [f64; MOTIONS] {
    let mut e = [0.0; MOTIONS];
    for k in 0..6 {
        e[k] = weights[k] * v[k].norm_sqr();
    }
    for i in 0..n {
        e[6] += weights[6 + i] * v[6 + i].norm_sqr();
    }
    // the path distance (6 + n) has no mass of its own
    for j in 7 + n..weights.len() {
        e[7] += weights[j] * v[j].norm_sqr();
    }
    let total: f64 = e.iter().sum();
    if total > 0.0 {
        for x in &mut e {
            *x /= total;
        }
    }
    e
}

fn dominant(p: &[f64; MOTIONS]) -> Motion {
    const ORDER: [Motion; MOTIONS] = [
        Motion::Surge,
        Motion::Sway,
        Motion::Bounce,
        Motion::Roll,
        Motion::Pitch,
        Motion::Yaw,
        Motion::WheelHop,
        Motion::TopRun,
    ];
    let k = (0..MOTIONS).max_by(|&a, &b| p[a].total_cmp(&p[b])).unwrap_or(0);
    ORDER[k]
}
