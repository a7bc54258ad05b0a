//! Model-predictive motion cueing: each update solves one small quadratic programme over a
//! horizon of [`MpcParams::steps`] × [`MpcParams::step`] seconds (1.5 s by default) whose model is
//! the platform's six degrees of freedom plus the otolith and canal models ([`model`]).
//!
//! Cost: Σ over the horizon of the perceived specific-force and angular-velocity errors squared
//! (platform against vehicle, both through the vestibular models), plus terms pulling the pose
//! and its rate back to neutral, plus a small penalty on the accelerations. The vehicle's future
//! is not known in live use: its signal is assumed to decay from its current value over the
//! horizon ([`MpcParams::reference_decay`]), and what a prediction like that cannot follow, the
//! ride vibration, reaches the platform through a high-pass [`feedthrough`] whose motion the MPC
//! keeps inside the workspace.
//!
//! Keeping it small, as is common practice for real-time MPC cueing:
//! - move blocking: the accelerations are held over blocks of 1, 1, 2, 4 and 7 steps, so the QP
//!   has 6 × 5 accelerations (plus one slack), however long the horizon;
//! - the state constraints are checked at the ends of the blocks only (5 points), not at
//!   every step;
//! - one coupled QP for all six degrees of freedom (not decoupled per axis), because the leg
//!   stroke couples them.
//!
//! Constraints: per-axis excursion and velocity (a fraction of the platform's limits), the six
//! leg lengths inside the stroke shrunk by a margin, linearised about the current pose each
//! update (l ≈ l(q₀) + J(q₀)·(q − q₀)), all softened by one slack variable with a heavy penalty
//! so the QP is always feasible; accelerations are hard bounds. Solved by Clarabel (an
//! interior-point solver: it has no warm start of its iterates, so the warm start is the reuse
//! of the solver object, its symbolic factorisation and its P, with only q, A and b rewritten each
//! update). The same safety limiter as the classical washout sits after it.

pub mod feedthrough;
pub mod model;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector};

use crate::cueing::{MotionCueing, PlatformCommand, SolverStats};
use crate::hexapod::Hexapod;
use crate::limiting::{LimitCounts, LimiterParams, MotionLimiter};
use crate::pose::Pose;
use crate::presets::Platform;
use feedthrough::Feedthrough;
use model::{ND, NU, NX, NY};

/// Tunable settings of the MPC.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MpcParams {
    /// s, prediction step.
    pub step: f64,
    /// Blocks of the move blocking, in prediction steps (their sum is the horizon).
    pub blocks: Vec<usize>,
    /// s, time between two solutions (the pose is integrated at the sample interval between).
    pub update_interval: f64,
    /// 1/(m/s²)², weight of the perceived specific-force error per axis.
    pub weight_specific_force: [f64; 3],
    /// 1/(rad/s)², weight of the perceived angular-velocity error per axis.
    pub weight_angular_velocity: [f64; 3],
    /// Weights pulling the pose (1/m², 1/rad²) and its rate (s²/m², s²/rad²) to neutral.
    pub weight_position: [f64; 6],
    pub weight_velocity: [f64; 6],
    /// Weight of the accelerations (s⁴/m², s⁴/rad²).
    pub weight_acceleration: [f64; 6],
    /// Fractions of the platform's excursion, velocity and acceleration limits the MPC plans for.
    pub excursion_fraction: f64,
    pub velocity_fraction: f64,
    pub acceleration_fraction: f64,
    /// m, the legs are kept this far inside both ends of the stroke.
    pub stroke_margin: f64,
    /// Quadratic and linear penalties on the constraint slack.
    pub slack_quadratic: f64,
    pub slack_linear: f64,
    /// s, time constant with which the signal the MPC cues (what the feed-through leaves of the
    /// vehicle's) is assumed to decay over the horizon
    /// (∞: held). A held signal makes every transient look sustained, which only tilt can
    /// cue; a decay lets the MPC use translation for the onsets.
    pub reference_decay: f64,
    /// rad/s, break frequencies of the [`feedthrough`] per degree of freedom (surge, sway, heave,
    /// roll, pitch, yaw; 0: off): a high-pass at gain 1, s³/((s² + 2ωs + ω²)(s + ω_b)) from the
    /// specific force to the acceleration, s²/(s² + 2ωs + ω²) from the angular velocity to the
    /// rate; the MPC cues what it leaves and keeps the sum inside the workspace.
    pub feedthrough_omega: [f64; 6],
    /// rad/s, the translational channels' third pole (0: second order).
    pub feedthrough_omega_b: [f64; 3],
    /// m/s²
    pub gravity: f64,
}

impl Default for MpcParams {
    fn default() -> Self {
        Self {
            step: 0.1,
            blocks: vec![1, 1, 2, 4, 7],
            update_interval: 0.01,
            weight_specific_force: [1.0, 1.0, 1.0],
            weight_angular_velocity: [20.0, 20.0, 20.0],
            weight_position: [2.0, 2.0, 4.0, 0.5, 0.5, 0.5],
            weight_velocity: [0.2, 0.2, 0.2, 0.1, 0.1, 0.1],
            weight_acceleration: [1e-3, 1e-3, 1e-3, 1e-2, 1e-2, 1e-2],
            excursion_fraction: 0.95,
            velocity_fraction: 0.9,
            acceleration_fraction: 0.9,
            stroke_margin: 0.01,
            slack_quadratic: 1e6,
            slack_linear: 1e5,
            reference_decay: 0.5,
            // surge and sway are left to the MPC's tilt, which needs their workspace; the values
            // are the best of a grid on the tuning runs (docs/motion.md, "Model-predictive cueing")
            feedthrough_omega: [0.0, 0.0, 0.2, 1.0, 1.0, 1.0],
            feedthrough_omega_b: [0.0, 0.0, 0.07],
            gravity: 9.80665,
        }
    }
}

#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum MpcError {
    #[error("mpc: {key} must be {requirement}")]
    Invalid { key: &'static str, requirement: &'static str },
    #[error("mpc: the solver could not be set up: {0}")]
    Solver(String),
}

/// The condensed prediction: for each checkpoint, the pose and rate as affine functions of
/// (x₀, U, d); and the cost's Hessian and linear-term maps.
struct Prediction {
    /// Rows of the pose (6) and its rate (6) at each checkpoint: X_k = Sx·x₀ + Su·U + Sd·d.
    sx: Vec<DMatrix<f64>>,
    su: Vec<DMatrix<f64>>,
    sd: Vec<DMatrix<f64>>,
    /// Cost ½UᵀHU + (Fx·x₀ + Fd·d)ᵀU.
    hessian: DMatrix<f64>,
    fx: DMatrix<f64>,
    fd: DMatrix<f64>,
}

fn build_prediction(params: &MpcParams, cont: &model::Continuous) -> Prediction {
    let (ad, bd, ed) = model::discretise(cont, params.step);
    let rho =
        if params.reference_decay.is_finite() { (-params.step / params.reference_decay).exp() } else { 1.0 };
    let nb = params.blocks.len();
    let nvar = NU * nb;
    let steps: usize = params.blocks.iter().sum();
    let mut block_of = Vec::with_capacity(steps);
    for (b, &len) in params.blocks.iter().enumerate() {
        block_of.extend(std::iter::repeat_n(b, len));
    }
    let mut checkpoints = Vec::new();
    let mut acc = 0;
    for &len in &params.blocks {
        acc += len;
        checkpoints.push(acc);
    }
    let mut q = DMatrix::zeros(NY, NY);
    for i in 0..3 {
        q[(i, i)] = params.weight_specific_force[i];
        q[(3 + i, 3 + i)] = params.weight_angular_velocity[i];
    }
    for i in 0..6 {
        q[(6 + i, 6 + i)] = params.weight_position[i];
        q[(12 + i, 12 + i)] = params.weight_velocity[i];
    }
    let ctqc = cont.c.transpose() * &q * &cont.c;
    let ctq = cont.c.transpose() * &q;
    let mut hessian = DMatrix::zeros(nvar, nvar);
    let mut fx = DMatrix::zeros(nvar, NX);
    let mut fd = DMatrix::zeros(nvar, ND);
    let mut sx = DMatrix::<f64>::identity(NX, NX);
    let mut su = DMatrix::<f64>::zeros(NX, nvar);
    let mut sd = DMatrix::<f64>::zeros(NX, ND);
    let (mut out_sx, mut out_su, mut out_sd) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..steps {
        sx = &ad * &sx;
        su = &ad * &su;
        let b = block_of[k];
        for j in 0..NU {
            for r in 0..NX {
                su[(r, b * NU + j)] += bd[(r, j)];
            }
        }
        // the vehicle signal over step k is ρᵏ·d
        sd = &ad * &sd + &ed * rho.powi(k as i32);
        // stage cost on y_k = C·x_k + D_d·d_k, d_k = ρᵏ⁺¹·d at the step's end
        let sut = su.transpose();
        hessian += &sut * &ctqc * &su * 2.0;
        fx += &sut * &ctqc * &sx * 2.0;
        fd += (&sut * &ctqc * &sd + &sut * &ctq * &cont.dd * rho.powi(k as i32 + 1)) * 2.0;
        for j in 0..NU {
            hessian[(b * NU + j, b * NU + j)] += 2.0 * params.weight_acceleration[j];
        }
        if checkpoints.contains(&(k + 1)) {
            out_sx.push(sx.rows(0, CHECKPOINT_ROWS).into_owned());
            out_su.push(su.rows(0, CHECKPOINT_ROWS).into_owned());
            out_sd.push(sd.rows(0, CHECKPOINT_ROWS).into_owned());
        }
    }
    Prediction { sx: out_sx, su: out_su, sd: out_sd, hessian, fx, fd }
}

/// MPC cueing + the safety limiter + inverse kinematics, for one platform at one sample rate.
pub struct MpcCueing {
    params: MpcParams,
    dt: f64,
    prediction: Prediction,
    /// Exact one-sample propagation of the model.
    ad_dt: DMatrix<f64>,
    bd_dt: DMatrix<f64>,
    ed_dt: DMatrix<f64>,
    /// Set up on the first update, so its equilibration is computed from real data.
    solver: Option<DefaultSolver<f64>>,
    p: CscMatrix<f64>,
    a_pattern: CscMatrix<f64>,
    settings: DefaultSettings<f64>,
    /// The constraint matrix, dense and column by column, rewritten each update.
    a_dense: Vec<f64>,
    /// For each stored entry of A, its index in `a_dense`.
    a_gather: Vec<usize>,
    /// The stored entries of A (its sparse pattern), gathered from `a_dense` each update.
    a_values: Vec<f64>,
    b_values: Vec<f64>,
    q_values: Vec<f64>,
    rows: usize,
    nvar: usize,
    state: DVector<f64>,
    input: [f64; 6],
    work: Work,
    feedthrough: Feedthrough,
    since_update: f64,
    limiter: MotionLimiter,
    hexapod: Hexapod,
    platform: Platform,
    counts: LimitCounts,
    stats: SolverStats,
}

impl std::fmt::Debug for MpcCueing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MpcCueing").field("params", &self.params).field("dt", &self.dt).finish()
    }
}

/// The vectors a sample's products are formed in, made once so that a sample allocates nothing.
struct Work {
    /// The vehicle's signal (ND) and the inputs held over the sample (NU).
    signal: DVector<f64>,
    input: DVector<f64>,
    /// A state-sized product and a second one to add to it (NX).
    state_sum: DVector<f64>,
    state_term: DVector<f64>,
    /// The cost's linear part and a second product to add to it (one per variable but the slack).
    linear_sum: DVector<f64>,
    linear_term: DVector<f64>,
    /// A checkpoint's free response (its pose and rate) and a second product to add to it.
    free_sum: DVector<f64>,
    free_term: DVector<f64>,
}

impl Work {
    fn new(variables: usize) -> Self {
        Work {
            signal: DVector::zeros(ND),
            input: DVector::zeros(NU),
            state_sum: DVector::zeros(NX),
            state_term: DVector::zeros(NX),
            linear_sum: DVector::zeros(variables),
            linear_term: DVector::zeros(variables),
            free_sum: DVector::zeros(CHECKPOINT_ROWS),
            free_term: DVector::zeros(CHECKPOINT_ROWS),
        }
    }
}

/// m or rad: a platform this close to the MPC's pose is following the plan (the limiter's
/// position differs from its target by rounding when it does not act).
const FOLLOWING_TOLERANCE: f64 = 1e-9;

/// The states a checkpoint bounds: the pose and its rate, the model's first 12.
const CHECKPOINT_ROWS: usize = 12;

/// Rows of the constraint matrix: per checkpoint, pose (2×6), rate (2×6), legs (2×6); then the
/// accelerations' bounds (2 per variable) and the slack's sign.
const ROWS_PER_CHECKPOINT: usize = 36;

/// Below this fraction of a checkpoint's largest entry, an entry of the prediction's input map is
/// a structural zero that the matrix exponential left as rounding (a pose moved by another axis'
/// acceleration).
const STRUCTURAL_ZERO: f64 = 1e-12;

impl MpcCueing {
    /// `dt` is the sample interval (s).
    pub fn new(
        platform: &Platform,
        params: MpcParams,
        limiter: LimiterParams,
        dt: f64,
    ) -> Result<Self, MpcError> {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !positive(dt) {
            return Err(MpcError::Invalid { key: "dt", requirement: "positive and finite" });
        }
        if !positive(params.step) {
            return Err(MpcError::Invalid { key: "step", requirement: "positive and finite" });
        }
        if params.blocks.is_empty() || params.blocks.contains(&0) {
            return Err(MpcError::Invalid {
                key: "blocks",
                requirement: "a non-empty list of positive lengths",
            });
        }
        if params.reference_decay.is_nan() || params.reference_decay <= 0.0 {
            return Err(MpcError::Invalid {
                key: "reference_decay",
                requirement: "positive (s) or infinite",
            });
        }
        if !(params.update_interval.is_finite() && params.update_interval >= 0.0) {
            return Err(MpcError::Invalid { key: "update_interval", requirement: "non-negative and finite" });
        }
        let weights = params
            .weight_specific_force
            .iter()
            .chain(&params.weight_angular_velocity)
            .chain(&params.weight_position)
            .chain(&params.weight_velocity)
            .chain(&params.weight_acceleration);
        if !weights.clone().all(|w| w.is_finite() && *w >= 0.0) {
            return Err(MpcError::Invalid { key: "weights", requirement: "non-negative and finite" });
        }
        if !params
            .feedthrough_omega
            .iter()
            .chain(&params.feedthrough_omega_b)
            .all(|w| w.is_finite() && *w >= 0.0)
        {
            return Err(MpcError::Invalid {
                key: "feedthrough",
                requirement: "non-negative and finite (rad/s)",
            });
        }
        if !params.weight_acceleration.iter().all(|w| *w > 0.0) {
            return Err(MpcError::Invalid { key: "weight_acceleration", requirement: "positive" });
        }
        for (key, v) in [
            ("excursion_fraction", params.excursion_fraction),
            ("velocity_fraction", params.velocity_fraction),
            ("acceleration_fraction", params.acceleration_fraction),
        ] {
            if !(v > 0.0 && v <= 1.0) {
                return Err(MpcError::Invalid { key, requirement: "in (0, 1]" });
            }
        }
        let cont = model::continuous(params.gravity);
        let prediction = build_prediction(&params, &cont);
        let (ad_dt, bd_dt, ed_dt) = model::discretise(&cont, dt);
        let nb = params.blocks.len();
        let nvar = NU * nb + 1;
        let checkpoints = prediction.sx.len();
        let state_rows = ROWS_PER_CHECKPOINT * checkpoints;
        let rows = state_rows + 2 * NU * nb + 1;
        // P: the Hessian (upper triangle) and the slack's quadratic penalty.
        let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
        for c in 0..nvar {
            for r in 0..=c {
                let v = if c == nvar - 1 {
                    if r == c {
                        2.0 * params.slack_quadratic
                    } else {
                        0.0
                    }
                } else {
                    prediction.hessian[(r, c)]
                };
                rowval.push(r);
                nzval.push(v);
            }
            colptr.push(rowval.len());
        }
        let p = CscMatrix::new(nvar, nvar, colptr, rowval, nzval);
        // A: each state row holds the variables that move it (a pose or rate row its own axis'
        // accelerations up to its checkpoint, a leg row those of every axis), each variable its two
        // bound rows, the slack −1 in every state row and in its own sign row. Leaving out the
        // structural zeros keeps the KKT factorisation to the leg rows' dense part.
        let scales: Vec<f64> = prediction.su.iter().map(|su| su.amax()).collect();
        let moves = |r: usize, c: usize| -> bool {
            let (k, within) = (r / ROWS_PER_CHECKPOINT, r % ROWS_PER_CHECKPOINT);
            let su = &prediction.su[k];
            let moved = |s: usize| su[(s, c)].abs() > STRUCTURAL_ZERO * scales[k];
            match within {
                0..=11 => moved(within / 2),
                12..=23 => moved(6 + (within - 12) / 2),
                _ => (0..6).any(moved),
            }
        };
        let (mut colptr, mut rowval) = (vec![0], Vec::new());
        for c in 0..nvar {
            if c < nvar - 1 {
                rowval.extend((0..state_rows).filter(|&r| moves(r, c)));
                rowval.push(state_rows + 2 * c);
                rowval.push(state_rows + 2 * c + 1);
            } else {
                rowval.extend(0..state_rows);
                rowval.push(rows - 1);
            }
            colptr.push(rowval.len());
        }
        let a_gather: Vec<usize> = (0..nvar)
            .flat_map(|c| rowval[colptr[c]..colptr[c + 1]].iter().map(move |&r| c * rows + r))
            .collect();
        let a_values = vec![0.0; rowval.len()];
        let a = CscMatrix::new(rows, nvar, colptr, rowval, a_values.clone());
        let a_dense = vec![0.0; rows * nvar];
        let settings = DefaultSettings::<f64> {
            verbose: false,
            presolve_enable: false,
            input_sparse_dropzeros: false,
            max_iter: 50,
            tol_gap_abs: 1e-6,
            tol_gap_rel: 1e-6,
            tol_feas: 1e-6,
            iterative_refinement_reltol: 1e-9,
            iterative_refinement_abstol: 1e-9,
            ..DefaultSettings::default()
        };
        let b_values = vec![1.0; rows];
        let q_values = vec![0.0; nvar];
        let feedthrough =
            Feedthrough::new(params.feedthrough_omega, params.feedthrough_omega_b, params.gravity, dt);
        let mut mpc = Self {
            limiter: MotionLimiter::new(limiter, platform.hexapod, platform.limits, dt),
            hexapod: platform.hexapod,
            platform: platform.clone(),
            params,
            dt,
            prediction,
            ad_dt,
            bd_dt,
            ed_dt,
            solver: None,
            p,
            a_pattern: a,
            settings,
            a_dense,
            a_gather,
            a_values,
            b_values,
            q_values,
            rows,
            nvar,
            state: DVector::zeros(NX),
            input: [0.0; 6],
            work: Work::new(nvar - 1),
            feedthrough,
            // solve on the first sample
            since_update: f64::INFINITY,
            counts: LimitCounts::default(),
            stats: SolverStats::default(),
        };
        mpc.fill_constant_rows();
        // Set up now (not on the first sample) so a bad setting fails here.
        mpc.solve();
        mpc.stats = SolverStats::default();
        mpc.input = [0.0; 6];
        if mpc.solver.is_none() {
            return Err(MpcError::Solver("setup failed".into()));
        }
        Ok(mpc)
    }

    pub fn params(&self) -> &MpcParams {
        &self.params
    }

    pub fn stats(&self) -> SolverStats {
        self.stats
    }

    /// The input-bound rows and the slack column never change.
    fn fill_constant_rows(&mut self) {
        let (rows, nu) = (self.rows, self.nvar - 1);
        let state_rows = rows - 2 * nu - 1;
        for c in 0..nu {
            self.a_dense[c * rows + state_rows + 2 * c] = 1.0;
            self.a_dense[c * rows + state_rows + 2 * c + 1] = -1.0;
        }
        let slack = &mut self.a_dense[nu * rows..];
        slack[..state_rows].fill(-1.0);
        slack[rows - 1] = -1.0;
        let lim = &self.platform.limits;
        let frac = self.params.acceleration_fraction;
        for c in 0..self.nvar - 1 {
            let j = c % NU;
            self.b_values[state_rows + 2 * c] = frac * lim.acceleration_max[j];
            self.b_values[state_rows + 2 * c + 1] = -frac * lim.acceleration_min[j];
        }
        self.b_values[self.rows - 1] = 0.0;
    }

    /// Rewrites q, A and b for the current state and the vehicle signal in `work.signal`, and
    /// solves.
    fn solve(&mut self) {
        let pr = &self.prediction;
        let nu = self.nvar - 1;
        let work = &mut self.work;
        let d = &work.signal;
        // each product as `a * x` forms it (gemv with β = 0), summed as `+` sums
        work.linear_sum.gemv(1.0, &pr.fx, &self.state, 0.0);
        work.linear_term.gemv(1.0, &pr.fd, d, 0.0);
        work.linear_sum += &work.linear_term;
        self.q_values[..nu].copy_from_slice(work.linear_sum.as_slice());
        self.q_values[nu] = self.params.slack_linear;
        // The platform is where the MPC's part and the feed-through put it; the feed-through's
        // part is held over the horizon (a vibration of millimetres to centimetres about it).
        let q0 = Pose::from_array(std::array::from_fn(|i| self.state[i] + self.feedthrough.pose(i)));
        let legs0 = self.hexapod.inverse(&q0);
        let jac = self.hexapod.jacobian(&q0);
        let hp = self.hexapod.params();
        let m = self.params.stroke_margin;
        let lim = self.platform.limits;
        let stride = self.rows;
        for (k, ((sx, su), sd)) in pr.sx.iter().zip(&pr.su).zip(&pr.sd).enumerate() {
            // the free response (U = 0) of pose and rate at this checkpoint
            work.free_sum.gemv(1.0, sx, &self.state, 0.0);
            work.free_term.gemv(1.0, sd, d, 0.0);
            work.free_sum += &work.free_term;
            let free = &work.free_sum;
            let row0 = k * ROWS_PER_CHECKPOINT;
            for i in 0..6 {
                let hi = self.params.excursion_fraction * lim.excursion_max[i];
                let lo = self.params.excursion_fraction * lim.excursion_min[i];
                let vmax = self.params.velocity_fraction * lim.velocity[i];
                let rows = [
                    (row0 + 2 * i, i, hi, lo, self.feedthrough.pose(i)),
                    (row0 + 12 + 2 * i, 6 + i, vmax, -vmax, self.feedthrough.rate(i)),
                ];
                for (r, s, hi, lo, held) in rows {
                    self.b_values[r] = hi - held - free[s];
                    self.b_values[r + 1] = free[s] + held - lo;
                    for c in 0..nu {
                        self.a_dense[c * stride + r] = su[(s, c)];
                        self.a_dense[c * stride + r + 1] = -su[(s, c)];
                    }
                }
            }
            for leg in 0..6 {
                // l ≈ l₀ + J·(p − q₀): bounds on J·p_k
                let jq0: f64 = (0..6).map(|j| jac[leg][j] * self.state[j]).sum();
                let jfree: f64 = (0..6).map(|j| jac[leg][j] * free[j]).sum();
                let hi = hp.leg_max - m - legs0[leg] + jq0 - jfree;
                let lo = hp.leg_min + m - legs0[leg] + jq0 - jfree;
                let r = row0 + 24 + 2 * leg;
                self.b_values[r] = hi;
                self.b_values[r + 1] = -lo;
                for c in 0..nu {
                    let v: f64 = (0..6).map(|j| jac[leg][j] * su[(j, c)]).sum();
                    self.a_dense[c * stride + r] = v;
                    self.a_dense[c * stride + r + 1] = -v;
                }
            }
        }
        for (value, &at) in self.a_values.iter_mut().zip(&self.a_gather) {
            *value = self.a_dense[at];
        }
        self.stats.solves += 1;
        let updated = match &mut self.solver {
            Some(solver) => {
                solver.update_q(&self.q_values).is_ok()
                    && solver.update_A(&self.a_values).is_ok()
                    && solver.update_b(&self.b_values).is_ok()
            }
            None => {
                self.a_pattern.nzval.copy_from_slice(&self.a_values);
                let cones = [SupportedConeT::NonnegativeConeT(self.rows)];
                self.solver = DefaultSolver::new(
                    &self.p,
                    &self.q_values,
                    &self.a_pattern,
                    &self.b_values,
                    &cones,
                    self.settings.clone(),
                )
                .ok();
                self.solver.is_some()
            }
        };
        let Some(solver) = self.solver.as_mut() else { return };
        if updated {
            solver.solve();
        }
        let sol = &solver.solution;
        self.stats.iterations += sol.iterations as u64;
        if updated && matches!(sol.status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
            self.input.copy_from_slice(&sol.x[..NU]);
            if sol.x[nu] > 1e-6 {
                self.stats.slack_active += 1;
            }
        } else {
            // Keep to the safe side: brake every axis (the limiter bounds the deceleration).
            self.stats.failures += 1;
            for i in 0..6 {
                self.input[i] = -self.state[6 + i] / self.params.step;
            }
        }
    }

    /// One sample: the vehicle's specific force (m/s², hull frame) and angular velocity (rad/s).
    pub fn step(&mut self, specific_force: [f64; 3], angular_velocity: [f64; 3]) -> PlatformCommand {
        let g = self.params.gravity;
        let mut d = [
            specific_force[0],
            specific_force[1],
            specific_force[2] - g,
            angular_velocity[0],
            angular_velocity[1],
            angular_velocity[2],
        ];
        self.feedthrough.step(&mut d);
        self.work.signal.copy_from_slice(&d);
        if self.since_update + 1e-9 * self.dt >= self.params.update_interval {
            self.solve();
            self.since_update = 0.0;
        }
        self.since_update += self.dt;
        let work = &mut self.work;
        work.input.copy_from_slice(&self.input);
        // x ← A x + B u + E d, summed in that order
        work.state_sum.gemv(1.0, &self.ad_dt, &self.state, 0.0);
        work.state_term.gemv(1.0, &self.bd_dt, &work.input, 0.0);
        work.state_sum += &work.state_term;
        work.state_term.gemv(1.0, &self.ed_dt, &work.signal, 0.0);
        work.state_sum += &work.state_term;
        std::mem::swap(&mut self.state, &mut work.state_sum);
        let raw = Pose::from_array(std::array::from_fn(|i| self.state[i] + self.feedthrough.pose(i)));
        let (pose, legs, limited) = self.limiter.step(raw);
        self.counts.add(limited);
        // The plan continues from where the platform is, not from where the MPC wished it. The
        // limiter's velocity is its last sample's mean, not the end-of-sample velocity of the
        // model's exact hold (they differ by half a sample's acceleration, which, taken in every
        // sample, would halve every acceleration the MPC commands); so while the platform follows
        // the plan the model keeps its own velocity.
        let (position, velocity) = self.limiter.state();
        let wished = raw.to_array();
        let following = (0..6).all(|i| (position[i] - wished[i]).abs() <= FOLLOWING_TOLERANCE);
        for i in 0..6 {
            self.state[i] = position[i] - self.feedthrough.pose(i);
            if !following {
                self.state[6 + i] = velocity[i] - self.feedthrough.rate(i);
            }
        }
        PlatformCommand { pose, legs, limited, raw }
    }
}

impl MotionCueing for MpcCueing {
    fn step(&mut self, specific_force: [f64; 3], angular_velocity: [f64; 3]) -> PlatformCommand {
        MpcCueing::step(self, specific_force, angular_velocity)
    }
    fn dt(&self) -> f64 {
        self.dt
    }
    fn hexapod(&self) -> &Hexapod {
        &self.hexapod
    }
    fn limit_counts(&self) -> LimitCounts {
        self.counts
    }
    fn solver_stats(&self) -> Option<SolverStats> {
        Some(self.stats)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    #[test]
    fn the_constraint_pattern_leaves_out_only_zeros() {
        let platform = presets::default_platform();
        let mut mpc =
            MpcCueing::new(&platform, MpcParams::default(), LimiterParams::default(), 0.01).unwrap();
        for i in 0..60 {
            let t = i as f64 * 0.01;
            mpc.step([3.0 * (2.0 * t).sin(), 1.5, 9.80665 + (5.0 * t).cos()], [0.2 * t.sin(), 0.1, -0.05]);
        }
        let mut stored = vec![false; mpc.a_dense.len()];
        for &at in &mpc.a_gather {
            stored[at] = true;
        }
        let largest = mpc.a_dense.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (at, v) in mpc.a_dense.iter().enumerate() {
            let (c, r) = (at / mpc.rows, at % mpc.rows);
            assert!(stored[at] || v.abs() <= 1e-12 * largest, "row {r}, column {c}: {v} left out");
        }
        // Counted by hand: at checkpoint k (blocks 0..=k) a pose or rate row holds its axis'
        // k + 1 accelerations, a leg row all six axes' 6(k + 1); the slack is in every state row and
        // its sign row; each acceleration has two bound rows.
        let nb = mpc.params.blocks.len();
        let triangle = nb * (nb + 1) / 2;
        let state_rows = ROWS_PER_CHECKPOINT * nb;
        let expected = 24 * triangle + 12 * 6 * triangle + (state_rows + 1) + 2 * NU * nb;
        assert_eq!(mpc.a_gather.len(), expected);
        assert_eq!(expected, 1681);
    }

    /// The platform receives exactly the accelerations the MPC commands: each held over its
    /// sample, the pose's second difference is the mean of the last two (x_k = x_{k−1} +
    /// v_{k−1}·dt + u_k·dt²/2, v_k = v_{k−1} + u_k·dt).
    #[test]
    fn while_the_platform_follows_it_gets_the_commanded_accelerations() {
        let platform = presets::default_platform();
        let params = MpcParams { feedthrough_omega: [0.0; 6], ..MpcParams::default() };
        let dt = 0.002;
        let mut mpc = MpcCueing::new(&platform, params, LimiterParams::default(), dt).unwrap();
        let (mut poses, mut inputs) = (Vec::new(), Vec::new());
        for k in 0..1500 {
            let t = k as f64 * dt;
            let heave = 0.6 * (2.0 * std::f64::consts::PI * 1.5 * t).sin();
            let c = mpc.step([0.3 * t.sin(), 0.0, 9.80665 + heave], [0.0, 0.05 * (3.0 * t).sin(), 0.0]);
            assert!(!c.limited.any(), "sample {k} limited");
            poses.push(c.pose.to_array());
            inputs.push(mpc.input);
        }
        let largest = inputs.iter().flatten().fold(0.0f64, |m, u| m.max(u.abs()));
        assert!(largest > 0.1, "the MPC commanded nothing: {largest}");
        for k in 2..poses.len() {
            for i in 0..6 {
                let second = (poses[k][i] - 2.0 * poses[k - 1][i] + poses[k - 2][i]) / (dt * dt);
                let held = 0.5 * (inputs[k][i] + inputs[k - 1][i]);
                assert!(
                    (second - held).abs() < 1e-5 + 1e-5 * held.abs(),
                    "sample {k}, axis {i}: {second} vs {held}"
                );
            }
        }
    }
}
