//! Every road wheel of both tracks at once: the stations' constants in structure-of-arrays form,
//! four wheels to a lane group, and the per-wheel work of one evaluation (arm solve, torsion bar,
//! damper, stops, rolling envelope, pad, contact products) and of one step (the wheels' heights)
//! written lane-wise, once, against [`numerics::lanes::Lanes`].
//!
//! Why: that work is ≈ 150 floating-point operations per wheel with no data-dependent branch,
//! the bulk of a step; lane-wise it runs as SSE2 or, where the processor has it, AVX vector
//! instructions. Every backend gives the same bits as the scalar laws in
//! [`super::road_wheel_station`] and [`super::track_contact`], which stay the definitions (the
//! `lanes_match_the_scalar_laws` and `contact_lanes_match_the_scalar_pad_law_and_sums` tests
//! hold the two together).
//!
//! Lanes past the last wheel carry zero arm length, stiffness, radius and inverse mass, so they
//! compute finite values, and a presence of 0 keeps their pad force out of the sums and gravity
//! off them (they stay at rest) whatever ground they are given.

use nalgebra::Matrix3;
use numerics::lanes::{LaneMask, Lanes, LANES};

use super::grid_lanes::GridLanes;
use super::road_wheel_station::RoadWheelStationParams;
use super::track_contact::{ContactSums, TrackParams};
use crate::params::{GRAVITY, MAX_WHEELS};

/// rad, how far an arm may swing from its static angle before the run counts as diverged (the
/// stops end real travel well before).
pub(crate) const ARM_SWING_LIMIT: f64 = 1.2;

/// What [`RoadWheels::arm_pass`] found of every wheel at once.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ArmChecks {
    /// Every wheel is inside the range of its precomputed rolling envelope.
    pub on_grids: bool,
    /// Every arm is within [`ARM_SWING_LIMIT`] of its static angle (false on a NaN).
    pub within_swing_limit: bool,
}

/// Lane groups that hold [`MAX_WHEELS`].
const GROUPS: usize = MAX_WHEELS / LANES;
const _: () = assert!(GROUPS * LANES == MAX_WHEELS, "MAX_WHEELS must fill whole lane groups");

/// Shoe pitches added to a wheel's count of joints passed, so that the count stays positive (as
/// the lanes' whole-and-fraction split needs) from 2²⁰ pitches (≈ 160 km) before the course's start.
const JOINT_COUNT_OFFSET: f64 = 1_048_576.0;

/// |x| below which [`asin_series`] is exact to rounding (remainder < 63/2816·x¹¹ < 1e-16).
const ASIN_SERIES_LIMIT: f64 = 0.05;

/// asin(x) by its Maclaurin series through x⁹, for |x| < [`ASIN_SERIES_LIMIT`].
#[inline(always)]
fn asin_series<V: Lanes>(x: V) -> V {
    // x + x³·q(x²) with q in Estrin's form: a shorter chain of dependent operations than Horner's
    let x2 = x * x;
    let x4 = x2 * x2;
    let q = (x2 * (3.0 / 40.0) + 1.0 / 6.0) + x4 * (x2 * (35.0 / 1152.0) + 5.0 / 112.0);
    x * x2 * q + x
}

/// Arm angle θ with its cosine and sine, per wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Arms {
    pub theta: [f64; MAX_WHEELS],
    pub cos: [f64; MAX_WHEELS],
    pub sin: [f64; MAX_WHEELS],
}

/// Per-wheel constants, one array each, wheel `i` at index `i` (left track front to rear, then
/// right), padded with zeros to [`MAX_WHEELS`].
#[derive(Debug, Clone)]
pub(crate) struct RoadWheels {
    count: usize,
    /// m, arm pivot relative to the COM, hull frame.
    pivot_x: [f64; MAX_WHEELS],
    pivot_y: [f64; MAX_WHEELS],
    pivot_z: [f64; MAX_WHEELS],
    arm_length: [f64; MAX_WHEELS],
    inv_arm_length: [f64; MAX_WHEELS],
    static_arm_angle: [f64; MAX_WHEELS],
    /// rad, arm angle at which the torsion bar is untwisted.
    theta_free: [f64; MAX_WHEELS],
    torsion_stiffness: [f64; MAX_WHEELS],
    torsion_damping: [f64; MAX_WHEELS],
    bump_clearance: [f64; MAX_WHEELS],
    bump_stiffness: [f64; MAX_WHEELS],
    bump_progressive: [f64; MAX_WHEELS],
    rebound_clearance: [f64; MAX_WHEELS],
    rebound_stiffness: [f64; MAX_WHEELS],
    rebound_progressive: [f64; MAX_WHEELS],
    /// Damper coefficients; zero for a station without one, which then adds exact zeros.
    damper_bump: [f64; MAX_WHEELS],
    damper_rebound: [f64; MAX_WHEELS],
    blow_off_velocity: [f64; MAX_WHEELS],
    blow_off_ratio: [f64; MAX_WHEELS],
    /// m, the rolling radius: wheel plus shoe.
    wheel_radius: [f64; MAX_WHEELS],
    /// m, how deep the wheel dips into a shoe joint, 1/m, two over the joints' gap (both 0 without
    /// the shoes' excitation), m, the shoe pitch, and 1/pitch.
    joint_depth: [f64; MAX_WHEELS],
    joint_inv_half_gap: [f64; MAX_WHEELS],
    shoe_pitch: [f64; MAX_WHEELS],
    inv_shoe_pitch: [f64; MAX_WHEELS],
    inv_unsprung_mass: [f64; MAX_WHEELS],
    /// 1 for a wheel, 0 for a padding lane: keeps padding out of the sums, and gravity off it,
    /// whatever ground it is given.
    presence: [f64; MAX_WHEELS],
    /// rad, each arm's angle in the run's static equilibrium, from which travel and
    /// [`ARM_SWING_LIMIT`] count.
    equilibrium_angle: [f64; MAX_WHEELS],
    /// Each wheel's rolling envelope's cells; before it is set a wheel has an empty range, a
    /// padding lane a range that always holds it.
    grids: GridLanes,
    /// Each wheel's rolling envelope, an index into the model's envelopes.
    ground_of: [usize; MAX_WHEELS],
}

/// What the wheel passes need of the hull at this instant.
#[derive(Debug, Clone, Copy)]
pub(crate) struct HullPose {
    /// Rotation hull → world.
    pub r: Matrix3<f64>,
    /// m, m/s: COM height and vertical velocity.
    pub z: f64,
    pub vz: f64,
    /// rad/s, world-frame angular velocity (x and y).
    pub wx: f64,
    pub wy: f64,
    /// 1/ρ and (cos φ, sin φ) with ρ·(sin φ, cos φ) = (r31, r33), for the arm solve.
    pub inv_rho: f64,
    pub cos_phi: f64,
    pub sin_phi: f64,
    /// The heading (unit, world x and y), the path distance (m) and the forward speed (m/s).
    pub ex: f64,
    pub ey: f64,
    pub s: f64,
    pub v_fwd: f64,
}

/// The arm pass's results per wheel.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ArmPass {
    /// m, wheel centre relative to the COM, world x and y.
    pub rw_x: [f64; MAX_WHEELS],
    pub rw_y: [f64; MAX_WHEELS],
    /// m, path distance under the wheel centre.
    pub s_wheel: [f64; MAX_WHEELS],
    /// N, vertical suspension force on the wheel (the hull gets its opposite at the wheel centre).
    pub on_wheel: [f64; MAX_WHEELS],
    /// Each wheel's cell on its rolling envelope's grid, and its place in the cell (0..1).
    pub cell: [i32; MAX_WHEELS],
    pub cell_fraction: [f64; MAX_WHEELS],
    /// rad/s, the arm's rate, and rad/m, ∂θ/∂z_w (the arm's angle per metre of wheel height).
    pub theta_dot: [f64; MAX_WHEELS],
    pub dtheta_dz: [f64; MAX_WHEELS],
    /// m, at index i + 1 the wheel i's centre relative to the COM, hull x and z (so that lanes
    /// loaded at i give each wheel the centre of the wheel ahead; index 0 stays 0).
    pub centre_x: [f64; MAX_WHEELS + 1],
    pub centre_z: [f64; MAX_WHEELS + 1],
}

/// Sums over the road wheels of the contact pass, lane by lane (folded in a fixed order by
/// [`LaneSums::fold`], so the result does not depend on the instruction set).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneSums<V> {
    /// N, Σ of the suspension forces on the hull (vertical) and N·m, their moments about x, y.
    hull_force_z: V,
    hull_moment_x: V,
    hull_moment_y: V,
    contacts: ContactSums<V>,
}

impl<V: Lanes> LaneSums<V> {
    #[inline(always)]
    fn zeros(zero: V) -> Self {
        LaneSums {
            hull_force_z: zero,
            hull_moment_x: zero,
            hull_moment_y: zero,
            contacts: ContactSums::zeros(zero),
        }
    }

    /// The lanes summed: the suspension's vertical force and its moments about x and y on the
    /// hull, and the contact sums. Inlined into the lane passes' caller, so that the sums run on the
    /// same backend's instructions.
    #[inline(always)]
    pub fn fold(&self) -> ([f64; 3], ContactSums<f64>) {
        let sums = |a, b, c, d| V::horizontal_sums(a, b, c, d).to_array();
        let c = &self.contacts;
        let [fz, mx, my, normal] = sums(self.hull_force_z, self.hull_moment_x, self.hull_moment_y, c.normal);
        let [weight, rise, rise_py, rise_px] =
            sums(c.traction_weight, c.traction_rise, c.traction_rise_point.0, c.traction_rise_point.1);
        let [tx, ty, tz, slope] =
            sums(c.traction_point[0], c.traction_point[1], c.traction_point[2], c.slope_load);
        let [sx, sy, sz, lx] =
            sums(c.slope_load_point[0], c.slope_load_point[1], c.slope_load_point[2], c.load_point[0]);
        // two sums wanted: the other two slots take any lanes at hand (no token here for a zero)
        // and are dropped
        let [ly, lz, _, _] = sums(c.load_point[1], c.load_point[2], c.normal, c.normal);
        let contacts = ContactSums {
            normal,
            traction_weight: weight,
            traction_rise: rise,
            traction_point: [tx, ty, tz],
            traction_rise_point: (rise_py, rise_px),
            slope_load: slope,
            slope_load_point: [sx, sy, sz],
            load_point: [lx, ly, lz],
        };
        ([fz, mx, my], contacts)
    }
}

impl RoadWheels {
    /// The lane layout of `stations` (wheel order) with their pivots relative to the COM, free arm
    /// angles and unsprung masses (kg: wheel, a third of the arm, the shoes under it), on `track`,
    /// with the shoes' joint dips when `shoe_joints`.
    pub fn new(
        stations: &[(RoadWheelStationParams, nalgebra::Vector3<f64>, f64, f64)],
        track: &TrackParams,
        shoe_joints: bool,
    ) -> Self {
        assert!(stations.len() <= MAX_WHEELS, "more road wheels than MAX_WHEELS");
        let z = [0.0; MAX_WHEELS];
        let mut w = RoadWheels {
            count: stations.len(),
            pivot_x: z,
            pivot_y: z,
            pivot_z: z,
            arm_length: z,
            inv_arm_length: z,
            static_arm_angle: z,
            theta_free: z,
            torsion_stiffness: z,
            torsion_damping: z,
            bump_clearance: z,
            bump_stiffness: z,
            bump_progressive: z,
            rebound_clearance: z,
            rebound_stiffness: z,
            rebound_progressive: z,
            damper_bump: z,
            damper_rebound: z,
            // padding and stations without a damper: any positive value (their coefficients are 0)
            blow_off_velocity: [1.0; MAX_WHEELS],
            blow_off_ratio: z,
            wheel_radius: z,
            // padding: no gap, one metre of pitch (dip exactly 0)
            joint_depth: z,
            joint_inv_half_gap: z,
            shoe_pitch: [1.0; MAX_WHEELS],
            inv_shoe_pitch: [1.0; MAX_WHEELS],
            inv_unsprung_mass: z,
            presence: z,
            equilibrium_angle: z,
            // padding lanes sit at cell 0 of a one-cell range (their s is the hull's, finite)
            grids: GridLanes::at_zero(1.0),
            ground_of: [0; MAX_WHEELS],
        };
        for (i, (s, pivot, theta_free, unsprung_mass)) in stations.iter().enumerate() {
            w.pivot_x[i] = pivot.x;
            w.pivot_y[i] = pivot.y;
            w.pivot_z[i] = pivot.z;
            w.arm_length[i] = s.arm_length;
            w.inv_arm_length[i] = 1.0 / s.arm_length;
            w.static_arm_angle[i] = s.static_arm_angle;
            w.theta_free[i] = *theta_free;
            w.torsion_stiffness[i] = s.torsion_stiffness;
            w.torsion_damping[i] = s.torsion_damping;
            w.bump_clearance[i] = s.bump_stop.clearance;
            w.bump_stiffness[i] = s.bump_stop.stiffness;
            w.bump_progressive[i] = s.bump_stop.progressive;
            w.rebound_clearance[i] = s.rebound_stop.clearance;
            w.rebound_stiffness[i] = s.rebound_stop.stiffness;
            w.rebound_progressive[i] = s.rebound_stop.progressive;
            if let Some(d) = &s.damper {
                w.damper_bump[i] = d.bump;
                w.damper_rebound[i] = d.rebound;
                w.blow_off_velocity[i] = d.blow_off_velocity;
                w.blow_off_ratio[i] = d.blow_off_ratio;
            }
            w.wheel_radius[i] = s.wheel_radius + track.shoe_thickness;
            if shoe_joints && track.shoe_joint_gap > 0.0 {
                w.joint_depth[i] = super::shoes::joint_depth(s.wheel_radius, track.shoe_joint_gap);
                w.joint_inv_half_gap[i] = 2.0 / track.shoe_joint_gap;
            }
            w.shoe_pitch[i] = track.shoe_pitch;
            w.inv_shoe_pitch[i] = 1.0 / track.shoe_pitch;
            w.inv_unsprung_mass[i] = 1.0 / unsprung_mass;
            w.presence[i] = 1.0;
            w.grids.set_empty(i);
        }
        w
    }

    /// Whether any wheel dips into the shoes' joints.
    pub fn has_joint_dips(&self) -> bool {
        self.joint_depth.iter().any(|&d| d > 0.0)
    }

    /// No wheel dips into the shoes' joints from now on.
    pub fn drop_joint_dips(&mut self) {
        self.joint_depth = [0.0; MAX_WHEELS];
        self.joint_inv_half_gap = [0.0; MAX_WHEELS];
    }

    /// Sets the arm angles of the run's static equilibrium.
    pub fn set_equilibrium_angles(&mut self, theta: &[f64; MAX_WHEELS]) {
        self.equilibrium_angle[..self.count].copy_from_slice(&theta[..self.count]);
    }

    /// rad, the arm angles of the run's static equilibrium (0 past the last wheel).
    pub fn equilibrium_angles(&self) -> &[f64; MAX_WHEELS] {
        &self.equilibrium_angle
    }

    /// Sets wheel `i`'s rolling envelope: the model's envelope `ground`, on grid `grid`.
    pub fn set_envelope(&mut self, i: usize, ground: usize, grid: terrain::CellGrid) {
        assert!(i < self.count, "no road wheel {i}");
        self.ground_of[i] = ground;
        // the lanes find cells as i32: beyond, the scalar look-up
        self.grids.set(i, grid);
    }

    /// Lane groups holding the wheels.
    #[inline(always)]
    fn groups(&self) -> usize {
        self.count.div_ceil(LANES).min(GROUPS)
    }

    /// Generalised arm torque (N·m, positive pushes the wheel down) of lanes `at..at + 4`: the
    /// scalar `RoadWheelStationParams::arm_torque` (kept for tests) lane-wise, operation for
    /// operation.
    #[inline(always)]
    fn arm_torque<V: Lanes>(&self, token: V::Token, at: usize, theta: V, theta_dot: V) -> V {
        let ld = |a: &[f64; MAX_WHEELS]| V::load(token, a, at);
        let l = ld(&self.arm_length);
        let travel = l * (ld(&self.static_arm_angle) - theta);
        let travel_rate = -l * theta_dot;
        let zero = V::splat(token, 0.0);
        let into_bump = (travel - ld(&self.bump_clearance)).max(zero);
        let into_rebound = (-travel - ld(&self.rebound_clearance)).max(zero);
        let mut resisting = into_bump * (ld(&self.bump_stiffness) + ld(&self.bump_progressive) * into_bump)
            - into_rebound * (ld(&self.rebound_stiffness) + ld(&self.rebound_progressive) * into_rebound);
        let c = travel_rate.ge(zero).select(ld(&self.damper_bump), ld(&self.damper_rebound));
        let v = travel_rate.abs();
        let blow_off = ld(&self.blow_off_velocity);
        let magnitude = c * (v.min(blow_off) + ld(&self.blow_off_ratio) * (v - blow_off).max(zero));
        resisting += magnitude.copysign(travel_rate);
        ld(&self.torsion_stiffness) * (ld(&self.theta_free) - theta) - ld(&self.torsion_damping) * theta_dot
            + resisting * l
    }

    /// Arm angles from the wheel heights (updating `theta`, `cos`, `sin` from their previous
    /// values; see `Model::evaluate`), wheel positions, the suspension force on each wheel, and
    /// each wheel's cell on its rolling envelope, and checks of all wheels at once.
    #[inline(always)]
    pub fn arm_pass<V: Lanes>(
        &self,
        token: V::Token,
        hull: &HullPose,
        wheel_z: &[f64; MAX_WHEELS],
        wheel_vz: &[f64; MAX_WHEELS],
        arms: &mut Arms,
        out: &mut ArmPass,
    ) -> ArmChecks {
        let r = &hull.r;
        let mut checks = ArmChecks { on_grids: true, within_swing_limit: true };
        let (r31, r32, r33) = (r[(2, 0)], r[(2, 1)], r[(2, 2)]);
        for g in 0..self.groups() {
            let at = g * LANES;
            let ld = |a: &[f64; MAX_WHEELS]| V::load(token, a, at);
            let (px, py, pz) = (ld(&self.pivot_x), ld(&self.pivot_y), ld(&self.pivot_z));
            let l = ld(&self.arm_length);
            let inv_l = ld(&self.inv_arm_length);
            // the wheel centre's height above the pivot fixes the arm angle
            let h = ld(wheel_z) - hull.z - (px * r31 + py * r32 + pz * r33);
            let sin_u = (-h * inv_l * hull.inv_rho).clamp(-1.0, 1.0);
            let cos_u = (-(sin_u * sin_u) + 1.0).sqrt();
            let c = cos_u * hull.cos_phi + sin_u * hull.sin_phi;
            let sn = sin_u * hull.cos_phi - cos_u * hull.sin_phi;
            let (theta_in, cos_in, sin_in) = (ld(&arms.theta), ld(&arms.cos), ld(&arms.sin));
            let step = sn * cos_in - c * sin_in;
            let mut th = theta_in + asin_series(step);
            if !step.abs().lt(V::splat(token, ASIN_SERIES_LIMIT)).all() {
                // a large change in one step (a start far from the last angle): the library asin
                let (mut t, s, t0) = (th.to_array(), step.to_array(), theta_in.to_array());
                for k in 0..LANES {
                    if s[k].abs() >= ASIN_SERIES_LIMIT {
                        t[k] = t0[k] + s[k].asin();
                    }
                }
                th = V::from_array(token, t);
            }
            th.store(&mut arms.theta, at);
            let swing = (th - ld(&self.equilibrium_angle)).abs();
            checks.within_swing_limit &= swing.lt(V::splat(token, ARM_SWING_LIMIT)).all();
            c.store(&mut arms.cos, at);
            sn.store(&mut arms.sin, at);
            // wheel centre relative to the COM, hull axes, then world axes (z: wheel_z − z)
            let (ax, az) = (px - l * c, pz - l * sn);
            ax.store(&mut out.centre_x, at + 1);
            az.store(&mut out.centre_z, at + 1);
            let x = ax * r[(0, 0)] + py * r[(0, 1)] + az * r[(0, 2)];
            let y = ax * r[(1, 0)] + py * r[(1, 1)] + az * r[(1, 2)];
            x.store(&mut out.rw_x, at);
            y.store(&mut out.rw_y, at);
            let s_wheel = x * hull.ex + hull.s + y * hull.ey;
            s_wheel.store(&mut out.s_wheel, at);
            let (u, on_grid) = self.grids.locate(token, at, s_wheel);
            checks.on_grids &= on_grid.all();
            let (cell, fraction) = u.whole_and_fraction();
            out.cell[at..at + LANES].copy_from_slice(&cell);
            fraction.store(&mut out.cell_fraction, at);
            // ∂z_w/∂θ = ℓ(r31 sin θ − r33 cos θ) = −ℓρ·cos(θ + φ)
            let dtheta_dz = -inv_l * hull.inv_rho / cos_u;
            let hull_point_vz = y * hull.wx + hull.vz - x * hull.wy;
            let theta_dot = (ld(wheel_vz) - hull_point_vz) * dtheta_dz;
            theta_dot.store(&mut out.theta_dot, at);
            dtheta_dz.store(&mut out.dtheta_dz, at);
            (self.arm_torque(token, at, th, theta_dot) * dtheta_dz).store(&mut out.on_wheel, at);
        }
        checks
    }

    /// One semi-implicit Euler step of the wheels' heights: velocities from the accelerations,
    /// heights from the new velocities.
    #[inline(always)]
    pub fn advance<V: Lanes>(
        &self,
        token: V::Token,
        dt: f64,
        wheel_az: &[f64; MAX_WHEELS],
        wheel_z: &mut [f64; MAX_WHEELS],
        wheel_vz: &mut [f64; MAX_WHEELS],
    ) {
        for g in 0..self.groups() {
            let at = g * LANES;
            let vz = V::load(token, wheel_vz, at) + V::load(token, wheel_az, at) * dt;
            vz.store(wheel_vz, at);
            (V::load(token, wheel_z, at) + vz * dt).store(wheel_z, at);
        }
    }

    /// The ground under each wheel as its rolling envelope less its rolling radius (so that the
    /// pad's penetration is the envelope's height above the wheel centre) and the envelope's slope,
    /// from its cell on its envelope in `grounds` (after [`Self::arm_pass`] found every wheel on its
    /// grid): four cells' coefficients gathered into lanes at a time, straight from the tables.
    #[inline(always)]
    pub fn envelope_pass<V: Lanes>(
        &self,
        token: V::Token,
        grounds: &[terrain::RollingEnvelope],
        arm: &ArmPass,
        ground_z: &mut [f64; MAX_WHEELS],
        ground_slope: &mut [f64; MAX_WHEELS],
        ground_dip: &mut [[f64; MAX_WHEELS]; 2],
    ) {
        for g in 0..self.groups() {
            let at = g * LANES;
            let ld = |a: &[f64; MAX_WHEELS]| V::load(token, a, at);
            // a padding lane reads cell 0 of ground 0, which exists: `arm_pass` finds every wheel on
            // its ground, so there is one, and puts a padding lane at cell coordinate 0; its
            // presence of 0 keeps what it reads out of the forces
            let cell = |k: usize| grounds[self.ground_of[at + k]].cell(arm.cell[at + k] as usize);
            let coefficients = V::transpose(token, [cell(0), cell(1), cell(2), cell(3)]);
            let (height, slope) = terrain::RollingEnvelope::height_and_slope(
                coefficients,
                ld(&arm.cell_fraction),
                ld(self.grids.per_metre()),
            );
            let (dip, dip_slope) = self.joint_dip(token, at, ld(&arm.s_wheel));
            (height - ld(&self.wheel_radius) - dip).store(ground_z, at);
            dip.store(&mut ground_dip[0], at);
            dip_slope.store(&mut ground_dip[1], at);
            (slope - dip_slope).store(ground_slope, at);
        }
    }

    /// The shoe-joint dip (m) and its slope (1) of lanes `at..at + 4` at path distances `s_wheel`
    /// (`running_gear::shoes::joint_dip`, the joints at whole pitches of s).
    #[inline(always)]
    pub fn joint_dip<V: Lanes>(&self, token: V::Token, at: usize, s_wheel: V) -> (V, V) {
        let ld = |a: &[f64; MAX_WHEELS]| V::load(token, a, at);
        let (_, fraction) = (s_wheel * ld(&self.inv_shoe_pitch) + JOINT_COUNT_OFFSET).whole_and_fraction();
        super::shoes::joint_dip_lanes(
            token,
            fraction,
            ld(&self.joint_depth),
            ld(&self.joint_inv_half_gap),
            ld(&self.shoe_pitch),
        )
    }

    /// [`Self::joint_dip`] of wheel `i` alone, the same operations.
    pub fn joint_dip_of(&self, i: usize, s_wheel: f64) -> (f64, f64) {
        let u = s_wheel * self.inv_shoe_pitch[i] + JOINT_COUNT_OFFSET;
        let fraction = u - (u as i32) as f64;
        super::shoes::joint_dip(fraction, self.joint_depth[i], self.joint_inv_half_gap[i], self.shoe_pitch[i])
    }

    /// Pad forces on the ground `(z_ground, slope)` under each wheel, the wheels' vertical
    /// accelerations (each held by its pad's push and the belt's `lift` on its shoe from the
    /// ground between the wheels, N), and the lane sums of suspension and contact forces (with the
    /// belt's `push` along the path on each wheel's centre, N).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn contact_pass<V: Lanes>(
        &self,
        token: V::Token,
        hull: &HullPose,
        pad: &TrackParams,
        wheel_z: &[f64; MAX_WHEELS],
        wheel_vz: &[f64; MAX_WHEELS],
        ground_z: &[f64; MAX_WHEELS],
        ground_slope: &[f64; MAX_WHEELS],
        arms: &Arms,
        arm: &ArmPass,
        (lift, push): (&[f64; MAX_WHEELS], &[f64; MAX_WHEELS]),
        wheel_az: &mut [f64; MAX_WHEELS],
        ground_force: &mut [f64; MAX_WHEELS],
    ) -> LaneSums<V> {
        let zero = V::splat(token, 0.0);
        let mut sums = LaneSums::zeros(zero);
        let r = &hull.r;
        // the heading's components of the hull's x and z axes
        let x_along = r[(0, 0)] * hull.ex + r[(1, 0)] * hull.ey;
        let z_along = r[(0, 2)] * hull.ex + r[(1, 2)] * hull.ey;
        for g in 0..self.groups() {
            let at = g * LANES;
            let ld = |a: &[f64; MAX_WHEELS]| V::load(token, a, at);
            let (wz, sigma) = (ld(wheel_z), ld(ground_slope));
            let (x, y) = (ld(&arm.rw_x), ld(&arm.rw_y));
            let radius = ld(&self.wheel_radius);
            let penetration = radius - (wz - ld(ground_z));
            let rate = sigma * hull.v_fwd - ld(wheel_vz);
            let pushing = (penetration * pad.pad_stiffness + rate * pad.pad_damping).max(zero);
            let presence = ld(&self.presence);
            let fc = penetration.le(zero).select(zero, pushing) * presence;
            // the pad's push along the path, −σN, and the belt's also work through the wheel's
            // swing on its arc: the arm torque F·∂(along)/∂θ, with ∂c/∂θ = ℓ(sin θ, 0, −cos θ) in
            // the hull frame
            let swing = ld(&self.arm_length) * (ld(&arms.sin) * x_along - ld(&arms.cos) * z_along);
            let push = ld(push);
            let on_wheel = ld(&arm.on_wheel) + (push - sigma * fc) * swing * ld(&arm.dtheta_dz);
            sums.hull_force_z -= on_wheel;
            sums.hull_moment_x -= y * on_wheel;
            sums.hull_moment_y += x * on_wheel;
            // gravity only where there is a wheel, so a padding lane stays at rest
            let gravity = presence * GRAVITY;
            // the shoe under the wheel rides on it, the pad beneath: the belt's lift on the shoe
            // lifts the wheel, and unloads the pad as the wheel rises
            ((fc + ld(lift) + on_wheel) * ld(&self.inv_unsprung_mass) - gravity).store(wheel_az, at);
            fc.store(ground_force, at);
            // at the contact point relative to the COM; a wheel in the air adds exact zeros
            let centre_z = wz - hull.z;
            sums.contacts.add(fc, sigma, [x, y, centre_z - radius], centre_z);
            sums.contacts.push_along(push, [x, y, centre_z]);
        }
        sums
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use numerics::lanes::F64x4;

    #[test]
    fn lanes_match_the_scalar_laws() {
        let preset = crate::presets::mbt();
        let pivot = nalgebra::Vector3::new(1.0, 1.2, -0.3);
        let stations: Vec<_> = preset
            .stations
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let mut s = *s;
                if i == 2 {
                    s.damper = None;
                }
                (s, pivot, s.static_arm_angle + 0.05, s.unsprung_mass())
            })
            .collect();
        let wheels = RoadWheels::new(&stations, &preset.track, true);
        // angles and rates through bump, rebound, both stops and the damper's blow-off
        for (theta_offset, theta_dot) in
            [(0.0, 0.0), (-0.5, 3.0), (0.4, -2.5), (-0.05, 0.3), (0.05, -0.3), (0.2, 9.0), (-0.3, -9.0)]
        {
            for g in 0..wheels.groups() {
                let at = g * LANES;
                let theta: [f64; LANES] = std::array::from_fn(|k| {
                    stations.get(at + k).map_or(0.0, |s| s.0.static_arm_angle) + theta_offset
                });
                let lanes =
                    wheels.arm_torque::<F64x4>((), at, F64x4::new(theta), F64x4::splat(theta_dot)).to_array();
                for k in 0..LANES {
                    let expected = match stations.get(at + k) {
                        Some((s, _, free, _)) => s.arm_torque(theta[k], theta_dot, *free),
                        None => 0.0,
                    };
                    assert_eq!(lanes[k], expected, "wheel {} at θ offset {theta_offset}", at + k);
                }
            }
        }
    }

    /// The contact pass's pad forces are the scalar pad law's, and its sums those of the scalar
    /// [`ContactSums::add`] over the same contacts (folded in another order: to rounding).
    #[test]
    fn contact_lanes_match_the_scalar_pad_law_and_sums() {
        let preset = crate::presets::mbt();
        let stations: Vec<_> = (0..6)
            .map(|i| (preset.stations[i % preset.stations.len()], nalgebra::Vector3::zeros(), 0.0, 100.0))
            .collect();
        let wheels = RoadWheels::new(&stations, &preset.track, true);
        let pad = preset.track;
        let hull = HullPose {
            r: Matrix3::identity(),
            z: 1.0,
            vz: 0.0,
            wx: 0.0,
            wy: 0.0,
            inv_rho: 1.0,
            cos_phi: 1.0,
            sin_phi: 0.0,
            ex: 1.0,
            ey: 0.0,
            s: 0.0,
            v_fwd: 3.0,
        };
        let mut wheel_z = [0.0; MAX_WHEELS];
        let mut wheel_vz = [0.0; MAX_WHEELS];
        let mut ground_z = [0.0; MAX_WHEELS];
        let mut ground_slope = [0.0; MAX_WHEELS];
        let mut arm = ArmPass::default();
        // pressing, lifted off, pressing but pulling back fast enough to let go, on slopes
        for (i, (gap, vz, slope)) in [
            (-0.01, 0.0, 0.1),
            (0.02, 0.0, 0.0),
            (-0.002, 5.0, -0.2),
            (-0.03, -0.5, 0.05),
            (-0.005, 0.2, 0.3),
            (0.0, 0.0, 0.0),
        ]
        .into_iter()
        .enumerate()
        {
            let radius = stations[i].0.wheel_radius + pad.shoe_thickness;
            ground_z[i] = 0.1 * i as f64;
            wheel_z[i] = ground_z[i] + radius + gap;
            wheel_vz[i] = vz;
            ground_slope[i] = slope;
            arm.rw_x[i] = 1.5 - 0.7 * i as f64;
            arm.rw_y[i] = if i < 3 { 1.2 } else { -1.2 };
        }
        let mut wheel_az = [0.0; MAX_WHEELS];
        let mut ground_force = [0.0; MAX_WHEELS];
        let sums = wheels.contact_pass::<F64x4>(
            (),
            &hull,
            &pad,
            &wheel_z,
            &wheel_vz,
            &ground_z,
            &ground_slope,
            &Arms { theta: [0.0; MAX_WHEELS], cos: [1.0; MAX_WHEELS], sin: [0.0; MAX_WHEELS] },
            &arm,
            (&[0.0; MAX_WHEELS], &[0.0; MAX_WHEELS]),
            &mut wheel_az,
            &mut ground_force,
        );
        let mut scalar = ContactSums::<f64>::default();
        for i in 0..stations.len() {
            let radius = stations[i].0.wheel_radius + pad.shoe_thickness;
            let penetration = radius - (wheel_z[i] - ground_z[i]);
            let fc = pad.pad_force(penetration, ground_slope[i] * hull.v_fwd - wheel_vz[i]);
            assert_eq!(ground_force[i].to_bits(), fc.to_bits(), "wheel {i}");
            scalar.add(
                fc,
                ground_slope[i],
                [arm.rw_x[i], arm.rw_y[i], wheel_z[i] - hull.z - radius],
                wheel_z[i] - hull.z,
            );
        }
        assert!(ground_force[..6].iter().filter(|&&f| f > 0.0).count() >= 3, "{ground_force:?}");
        assert!(ground_force[6..].iter().all(|&f| f == 0.0));
        let (_, folded) = sums.fold();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        assert!(close(folded.normal, scalar.normal) && close(folded.traction_rise, scalar.traction_rise));
        for k in 0..3 {
            assert!(close(folded.traction_point[k], scalar.traction_point[k]));
            assert!(close(folded.slope_load_point[k], scalar.slope_load_point[k]));
            assert!(close(folded.load_point[k], scalar.load_point[k]));
        }
    }
}
