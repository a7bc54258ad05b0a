//! The belt's law ([`super::track_belt`]) on the road wheels' lanes, as the stepping loop runs
//! it: both sides' loops at once. The end spans, from each side's front hull wheel to its first
//! road wheel and from its last road wheel to its rear hull wheel, four in one lane group; then per
//! road wheel, the span arriving at it from the road wheel ahead, four wheels at a time. Then each
//! arm's ∂L/∂θ from the spans on either side of its wheel, the tension per side, and the arm
//! torques −T·∂L/∂θ, again lane-wise.
//!
//! The end spans run between pulleys of different radii: their common tangent and its turn take
//! two square roots and two divisions, the longest chain of dependent operations before the
//! tension. In a group of their own they are computed once and first, and the spans between road
//! wheels, of one radius on most tracks, need only their centre line. The polygon effect's sags
//! need only the track's travel and are worked out before the arm pass ([`BeltLanes::sags`]).
//!
//! The geometry and the law are those of [`BeltSide::stretch`] and [`BeltSide::tension`], which
//! state them a side at a time and serve the energy, the rest length and the preload; the two
//! agree to rounding (the sums run in another order), `lanes_agree_with_the_scalar_belt`.

use numerics::lanes::{LaneMask, Lanes, LANES};
use numerics::trig::{angle_of_half_tangent, HALF_ANGLE_SERIES_LIMIT};

use super::road_wheels::{ArmPass, Arms};
use super::track_belt::{BeltLoad, BeltSide};
use crate::params::MAX_WHEELS;

/// Both sides' belts in the road wheels' lane layout (left track front to rear, then right).
#[derive(Debug, Clone)]
pub(crate) struct BeltLanes {
    /// The two sides' loops, left and right.
    pub sides: [BeltSide; 2],
    count: usize,
    /// Per lane, 1 for a wheel of the left (right) track, else 0 (past the last wheel: both 0).
    left: [f64; MAX_WHEELS],
    right: [f64; MAX_WHEELS],
    /// 1 where the wheel is its side's first (its span arrives from the front hull wheel), else 0;
    /// past the last wheel 1, with a harmless span there (see [`Self::new`]).
    first: [f64; MAX_WHEELS],
    /// 1 for a wheel of the left (right) track whose arriving span comes from a road wheel.
    left_interior: [f64; MAX_WHEELS],
    right_interior: [f64; MAX_WHEELS],
    /// 1 where the wheel is its side's last (its leaving span goes to the rear hull wheel).
    last: [f64; MAX_WHEELS],
    /// m, hull x and z (relative to the COM) of the side's front hull wheel, per lane.
    front_x: [f64; MAX_WHEELS],
    front_z: [f64; MAX_WHEELS],
    /// m, pitch-line radii of the pulley ahead and of the wheel itself; arm lengths.
    ahead_radius: [f64; MAX_WHEELS],
    radius: [f64; MAX_WHEELS],
    arm: [f64; MAX_WHEELS],
    /// The arriving span at design: unit direction (x, z) and length (m).
    design_x: [f64; MAX_WHEELS],
    design_z: [f64; MAX_WHEELS],
    design_length: [f64; MAX_WHEELS],
    /// Per side, its first and last road wheel's lane.
    first_of: [usize; 2],
    last_of: [usize; 2],
    /// The end spans' lanes of what does not move with the wheels.
    ends: EndLanes,
    /// Per lane group, whether every span arriving in it from a road wheel runs between pulleys of
    /// one radius (the end spans and padding aside): there the common tangent is the line of
    /// centres and the wrap's turn adds (r_b − r_a)·turn = 0 to the length, so neither is
    /// computed.
    equal_radii: [bool; MAX_WHEELS / LANES],
}

/// The end spans' constants in their lanes, [left first, right first, left last, right last]
/// ([`BeltLanes::end_spans`]): the hull wheel each leaves from or arrives at (m, hull x and z
/// relative to the COM; a first span leaves its front one, a last span arrives at its rear one),
/// the pulleys' pitch-line radii ahead and behind (m, before the polygon's sag at the hull wheel),
/// and the span at design: unit direction (x, z) and length (m).
#[derive(Debug, Clone, Copy, PartialEq)]
struct EndLanes {
    hull_wheel_x: [f64; LANES],
    hull_wheel_z: [f64; LANES],
    radius_ahead: [f64; LANES],
    radius_behind: [f64; LANES],
    design_x: [f64; LANES],
    design_z: [f64; LANES],
    design_length: [f64; LANES],
}

impl EndLanes {
    fn new(sides: &[BeltSide; 2]) -> Self {
        // lane k: side k's first span; lane 2 + k: its last
        let lanes = |first: &dyn Fn(&BeltSide) -> f64, last: &dyn Fn(&BeltSide) -> f64| {
            [first(&sides[0]), first(&sides[1]), last(&sides[0]), last(&sides[1])]
        };
        EndLanes {
            hull_wheel_x: lanes(&|side| side.front.0, &|side| side.rear.0),
            hull_wheel_z: lanes(&|side| side.front.1, &|side| side.rear.1),
            radius_ahead: lanes(&|side| side.radius[0], &|side| side.radius[side.wheels]),
            radius_behind: lanes(&|side| side.radius[1], &|side| side.radius[side.wheels + 1]),
            design_x: lanes(&|side| side.design_direction[0].0, &|side| side.design_direction[side.wheels].0),
            design_z: lanes(&|side| side.design_direction[0].1, &|side| side.design_direction[side.wheels].1),
            design_length: lanes(&|side| side.design_length[0], &|side| side.design_length[side.wheels]),
        }
    }
}

/// One evaluation's intermediate results (kept with the rates, so no array is cleared on the
/// stack; every entry read is written first).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BeltPass {
    /// The arriving span's unit direction per wheel, one lane group longer, so that the lanes
    /// loaded one on give each wheel its leaving span.
    direction_x: [f64; MAX_WHEELS + LANES],
    direction_z: [f64; MAX_WHEELS + LANES],
    gradient: [f64; MAX_WHEELS],
}

impl Default for BeltPass {
    fn default() -> Self {
        BeltPass {
            direction_x: [0.0; MAX_WHEELS + LANES],
            direction_z: [0.0; MAX_WHEELS + LANES],
            gradient: [0.0; MAX_WHEELS],
        }
    }
}

impl BeltLanes {
    /// The lanes of the `left` and `right` loops, whose road wheels are the model's wheels
    /// `first_wheel..first_wheel + wheels` of each, together all of its `count` wheels.
    pub fn new(sides: [BeltSide; 2]) -> Self {
        let count = sides[0].wheels + sides[1].wheels;
        assert!(count <= MAX_WHEELS);
        let zeros = [0.0; MAX_WHEELS];
        let mut lanes = BeltLanes {
            count,
            left: zeros,
            right: zeros,
            // past the last wheel: a span from (1, 0) to the padding lanes' centre (0, 0), of
            // radius 0 and along its design direction, so every lane stays finite
            first: [1.0; MAX_WHEELS],
            left_interior: zeros,
            right_interior: zeros,
            last: zeros,
            front_x: [1.0; MAX_WHEELS],
            front_z: zeros,
            ahead_radius: zeros,
            radius: zeros,
            arm: zeros,
            design_x: [-1.0; MAX_WHEELS],
            design_z: zeros,
            design_length: [1.0; MAX_WHEELS],
            first_of: [0; 2],
            last_of: [0; 2],
            equal_radii: [true; MAX_WHEELS / LANES],
            ends: EndLanes::new(&sides),
            sides,
        };
        for k in 0..2 {
            let side = &lanes.sides[k];
            let (first, n) = (side.first_wheel, side.wheels);
            assert!(n > 0, "a track with no road wheels");
            lanes.first_of[k] = first;
            lanes.last_of[k] = first + n - 1;
            for j in 0..n {
                let i = first + j;
                let (side_lanes, interior_lanes) = if k == 0 {
                    (&mut lanes.left, &mut lanes.left_interior)
                } else {
                    (&mut lanes.right, &mut lanes.right_interior)
                };
                side_lanes[i] = 1.0;
                if j > 0 {
                    interior_lanes[i] = 1.0;
                }
                lanes.first[i] = if j == 0 { 1.0 } else { 0.0 };
                lanes.last[i] = if j == n - 1 { 1.0 } else { 0.0 };
                (lanes.front_x[i], lanes.front_z[i]) = side.front;
                lanes.ahead_radius[i] = side.radius[j];
                lanes.radius[i] = side.radius[j + 1];
                lanes.arm[i] = side.arm[j];
                (lanes.design_x[i], lanes.design_z[i]) = side.design_direction[j];
                lanes.design_length[i] = side.design_length[j];
                if j > 0 && lanes.ahead_radius[i] != lanes.radius[i] {
                    lanes.equal_radii[i / LANES] = false;
                }
            }
        }
        lanes
    }

    /// The belts' tension at the arm angles `arms` (wheel centres and arm rates from the arm pass
    /// `arm`), the track moved `s` (m) round at `v` (m/s), each loop lengthened by `extra` (m, and
    /// its rate in m/s: the free top run's shape and the ground run's bends); subtracts each arm's
    /// belt torque, as a vertical force on the wheel, from the arm pass's `on_wheel`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn load<V: Lanes>(
        &self,
        token: V::Token,
        arms: &Arms,
        arm: &mut ArmPass,
        sags: &Sags,
        v: f64,
        extra: &[(f64, f64); 2],
        pass: &mut BeltPass,
    ) -> [BeltLoad; 2] {
        let sags = &sags.0;
        // the left and right first spans, then the left and right last spans
        let ends = self.end_spans::<V>(token, arm, sags);

        let groups = self.count.div_ceil(LANES);
        let zero = V::splat(token, 0.0);
        let half = V::splat(token, 0.5);
        let mut stretch = [zero; 2];
        for g in 0..groups {
            let at = g * LANES;
            let ld = |a: &[f64; MAX_WHEELS]| V::load(token, a, at);
            let first = ld(&self.first).ge(half);
            let (bx, bz) = (V::load(token, &arm.centre_x, at + 1), V::load(token, &arm.centre_z, at + 1));
            let ax = first.select(ld(&self.front_x), V::load(token, &arm.centre_x, at));
            let az = first.select(ld(&self.front_z), V::load(token, &arm.centre_z, at));
            let (dx, dz) = (bx - ax, bz - az);
            let distance = (dx * dx + dz * dz).sqrt();
            let inv = distance.recip();
            let (ux, uz) = (dx * inv, dz * inv);
            // a first wheel's lane: a span from the front hull wheel, finite and unused
            let piece = if self.equal_radii[g] {
                ux.store(&mut pass.direction_x, at);
                uz.store(&mut pass.direction_z, at);
                distance - ld(&self.design_length)
            } else {
                let (ra, rb) = (ld(&self.ahead_radius), ld(&self.radius));
                let span = Span::between(
                    token,
                    (ux, uz),
                    distance,
                    inv,
                    ra,
                    rb,
                    (ld(&self.design_x), ld(&self.design_z)),
                );
                span.direction.0.store(&mut pass.direction_x, at);
                span.direction.1.store(&mut pass.direction_z, at);
                span.piece(ld(&self.design_length))
            };
            stretch[0] += ld(&self.left_interior).ge(half).select(piece, zero);
            stretch[1] += ld(&self.right_interior).ge(half).select(piece, zero);
        }
        let stretch = stretch.map(|lanes| lanes.to_array().iter().sum::<f64>());

        let mut loads = [BeltLoad::default(); 2];
        let mut per_sag = [[0.0; 2]; 2];
        for k in 0..2 {
            loads[k].stretch =
                stretch[k] + ends[k].piece + ends[2 + k].piece - self.sides[k].rest_offset + extra[k].0;
            per_sag[k] = [ends[k].turn, -ends[2 + k].turn];
        }

        // ∂L/∂θ per arm, and the loops' rates
        let mut rate = [zero; 2];
        for g in 0..groups {
            let at = g * LANES;
            let ld = |a: &[f64; MAX_WHEELS]| V::load(token, a, at);
            let left = ld(&self.left).ge(half);
            let last = ld(&self.last).ge(half);
            let per_side = |left_value: f64, right_value: f64| {
                left.select(V::splat(token, left_value), V::splat(token, right_value))
            };
            let rear_x = per_side(ends[2].direction.0, ends[3].direction.0);
            let rear_z = per_side(ends[2].direction.1, ends[3].direction.1);
            let out_x = last.select(rear_x, V::load(token, &pass.direction_x, at + 1));
            let out_z = last.select(rear_z, V::load(token, &pass.direction_z, at + 1));
            // a side's first wheel arrives on its end span (past the last wheel: a finite
            // direction, on an arm of length 0)
            let first = ld(&self.first).ge(half);
            let in_x = first.select(
                per_side(ends[0].direction.0, ends[1].direction.0),
                V::load(token, &pass.direction_x, at),
            );
            let in_z = first.select(
                per_side(ends[0].direction.1, ends[1].direction.1),
                V::load(token, &pass.direction_z, at),
            );
            let gx = in_x - out_x;
            let gz = in_z - out_z;
            // ∂c/∂θ = ℓ(sin θ, −cos θ); ∂L/∂c = t_in − t_out
            let gradient = ld(&self.arm) * (gx * ld(&arms.sin) - gz * ld(&arms.cos));
            gradient.store(&mut pass.gradient, at);
            let piece = gradient * ld(&arm.theta_dot);
            rate[0] += left.select(piece, zero);
            rate[1] += ld(&self.right).ge(half).select(piece, zero);
        }
        let mut tension = [0.0; 2];
        for k in 0..2 {
            let slope = per_sag[k][0] * sags[k][0].1 + per_sag[k][1] * sags[k][1].1;
            let rate = slope * v + rate[k].to_array().iter().sum::<f64>() + extra[k].1;
            tension[k] = self.sides[k].tension(loads[k].stretch, rate);
            loads[k].tension = tension[k];
            loads[k].along_path = -tension[k] * slope;
        }

        // −T·∂L/∂θ on each arm, as the force pair τ·∂θ/∂z_w every arm torque acts through
        for g in 0..groups {
            let at = g * LANES;
            let ld = |a: &[f64; MAX_WHEELS]| V::load(token, a, at);
            let t = ld(&self.left).ge(half).select(V::splat(token, tension[0]), V::splat(token, tension[1]));
            (ld(&arm.on_wheel) - t * ld(&pass.gradient) * ld(&arm.dtheta_dz)).store(&mut arm.on_wheel, at);
        }
        loads
    }

    /// The polygon effect's sags where each side's end spans leave its hull wheels, with the
    /// track moved `s` (m) round (one phase for tracks of one pitch): what [`Self::load`] takes.
    #[inline(always)]
    pub fn sags(&self, s: f64) -> Sags {
        let mut sags = [[(0.0, 0.0); 2]; 2];
        if let Some(p) = &self.sides[0].polygon {
            let wave = p.wave(s);
            sags[0] = p.departure_sag_at(wave);
            if let Some(q) = &self.sides[1].polygon {
                sags[1] = q.departure_sag_at(if q.same_pitch(p) { wave } else { q.wave(s) });
            }
        } else if let Some(q) = &self.sides[1].polygon {
            sags[1] = q.departure_sag(s);
        }
        Sags(sags)
    }

    /// The end spans: each side's first, from its front hull wheel (radius less the polygon's sag
    /// there) to its first road wheel, and its last, from its last road wheel to its rear hull
    /// wheel (radius less the sag there), in lanes [left first, right first, left last, right
    /// last].
    #[inline(always)]
    fn end_spans<V: Lanes>(
        &self,
        token: V::Token,
        arm: &ArmPass,
        sags: &[[(f64, f64); 2]; 2],
    ) -> [EndSpan; 4] {
        let e = &self.ends;
        let ld = |a: &[f64; LANES]| V::load(token, a, 0);
        // the arm pass keeps wheel i's centre at index i + 1
        let ([f0, f1], [l0, l1]) = (self.first_of.map(|i| i + 1), self.last_of.map(|i| i + 1));
        let (hx, hz) = (&e.hull_wheel_x, &e.hull_wheel_z);
        let ax = V::from_array(token, [hx[0], hx[1], arm.centre_x[l0], arm.centre_x[l1]]);
        let az = V::from_array(token, [hz[0], hz[1], arm.centre_z[l0], arm.centre_z[l1]]);
        let bx = V::from_array(token, [arm.centre_x[f0], arm.centre_x[f1], hx[2], hx[3]]);
        let bz = V::from_array(token, [arm.centre_z[f0], arm.centre_z[f1], hz[2], hz[3]]);
        // the polygon's sag at the hull wheel, none at the road wheel (r − 0 is r, to the bit)
        let ra = ld(&e.radius_ahead) - V::from_array(token, [sags[0][0].0, sags[1][0].0, 0.0, 0.0]);
        let rb = ld(&e.radius_behind) - V::from_array(token, [0.0, 0.0, sags[0][1].0, sags[1][1].0]);
        let design = (ld(&e.design_x), ld(&e.design_z));
        let design_length = ld(&e.design_length);
        let (dx, dz) = (bx - ax, bz - az);
        let distance = (dx * dx + dz * dz).sqrt();
        let inv = distance.recip();
        let span = Span::between(token, (dx * inv, dz * inv), distance, inv, ra, rb, design);
        let piece = span.piece(design_length).to_array();
        let (tx, tz, turn) = (span.direction.0.to_array(), span.direction.1.to_array(), span.turn.to_array());
        std::array::from_fn(|k| EndSpan { direction: (tx[k], tz[k]), turn: turn[k], piece: piece[k] })
    }
}

/// The polygon effect's sags per side, at the hull wheel the end span leaves from (front, rear):
/// m, how far the span's departure drops, and 1, its rate along the track ([`BeltLanes::sags`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sags([[(f64, f64); 2]; 2]);

/// An end span: its unit direction (hull x, z), its turn from the design direction (rad), and its
/// share of the loop's stretch (m).
#[derive(Debug, Clone, Copy)]
struct EndSpan {
    direction: (f64, f64),
    turn: f64,
    piece: f64,
}

/// A span between pulleys of radii `ra` (ahead) and `rb`, lane-wise: the outer common tangent, as
/// `track_belt::tangent` has it, and its turn from the design direction.
struct Span<V> {
    direction: (V, V),
    turn: V,
    /// |centre line|·cos of the tangent's angle to it, the rb − ra it takes up.
    length: V,
    radius_change: V,
}

impl<V: Lanes> Span<V> {
    /// From the unit centre line `u` (length `distance`, `inv` its inverse) and the design
    /// direction `design`.
    #[inline(always)]
    fn between(token: V::Token, (ux, uz): (V, V), distance: V, inv: V, ra: V, rb: V, design: (V, V)) -> Self {
        let sin = (rb - ra) * inv;
        let cos = (-(sin * sin) + 1.0).sqrt();
        let (tx, tz) = (cos * ux - sin * uz, sin * ux + cos * uz);
        let (d0x, d0z) = design;
        let (cross, dot) = (d0x * tz - d0z * tx, d0x * tx + d0z * tz);
        let t = cross / (dot + 1.0);
        let mut turn = angle_of_half_tangent(t);
        if !t.abs().le(V::splat(token, HALF_ANGLE_SERIES_LIMIT)).all() {
            let (mut a, c, d) = (turn.to_array(), cross.to_array(), dot.to_array());
            for k in 0..LANES {
                a[k] = numerics::trig::angle_of_unit(d[k], c[k]);
            }
            turn = V::from_array(token, a);
        }
        Span { direction: (tx, tz), turn, length: distance * cos, radius_change: rb - ra }
    }

    /// The span's share of the loop's stretch: its length less the design's, and the wrap's
    /// (rb − ra)·turn.
    #[inline(always)]
    fn piece(&self, design_length: V) -> V {
        self.length - design_length + self.radius_change * self.turn
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::running_gear::shoes::PolygonEffect;
    use crate::running_gear::track_belt::BeltGeometry;
    use numerics::lanes::F64x4;

    /// A side of `n` road wheels (the m113's layout, radii differing from the hull wheels') from
    /// model wheel `first_wheel`, with the polygon effect on.
    fn side(first_wheel: usize, n: usize, radius_step: f64) -> BeltSide {
        let geometry = BeltGeometry {
            first_wheel,
            front: (0.0, 0.0),
            front_radius: 0.28,
            rear: (-0.7 * n as f64 - 0.6, -0.12),
            rear_radius: 0.285,
            road_wheels: (0..n)
                .map(|i| {
                    ((-0.655 - 0.667 * i as f64, -0.215), 0.3185, 0.35, 0.335 - radius_step * (i % 2) as f64)
                })
                .collect(),
        };
        let mut belt = BeltSide::new(&geometry, true, (2e4, 1e6, 3e3, (-1.0, 0.0)), 1e8);
        belt.rest_offset = 0.004;
        belt.polygon = Some(PolygonEffect::new(0.154, [0.28, 0.285], [10.0, 11.6], 3.9));
        belt
    }

    /// Both sides on the lanes against [`BeltSide::load`] a side at a time: the same tension,
    /// stretch and pull along the path, and the same force on every wheel, to rounding (the
    /// lanes sum in another order), over arm angles and rates spread round the design, on sides
    /// of 5 + 5 and 6 + 7 wheels (lane groups shared by both sides), and on road wheels of
    /// alternating radii (spans between them need the common tangent).
    #[test]
    fn lanes_agree_with_the_scalar_belt() {
        for (nl, nr, radius_step) in [(5, 5, 0.0), (6, 7, 0.0), (5, 5, 0.02)] {
            let lanes = BeltLanes::new([side(0, nl, radius_step), side(nl, nr, radius_step)]);
            assert_eq!(lanes.equal_radii.iter().all(|&equal| equal), radius_step == 0.0);
            let count = nl + nr;
            for trial in 0..50 {
                let wobble = |i: usize, k: f64| (((trial * 31 + i * 17) as f64 * k).sin()) * 0.3;
                let mut arms =
                    Arms { theta: [0.0; MAX_WHEELS], cos: [1.0; MAX_WHEELS], sin: [0.0; MAX_WHEELS] };
                let mut arm = ArmPass::default();
                for i in 0..count {
                    let theta = 0.35 + wobble(i, 1.3);
                    arms.theta[i] = theta;
                    (arms.sin[i], arms.cos[i]) = theta.sin_cos();
                    arm.theta_dot[i] = 4.0 * wobble(i, 0.7);
                    arm.dtheta_dz[i] = -3.0 - wobble(i, 2.1);
                    arm.on_wheel[i] = 1e3 * wobble(i, 0.9);
                }
                for belt in &lanes.sides {
                    for j in 0..belt.wheels {
                        let i = belt.first_wheel + j;
                        arm.centre_x[i + 1] = belt.pivot[j].0 - belt.arm[j] * arms.cos[i];
                        arm.centre_z[i + 1] = belt.pivot[j].1 - belt.arm[j] * arms.sin[i];
                    }
                }
                let (s, v) = (0.037 * trial as f64, 4.0);
                let mut lanes_arm = arm;
                let loads = lanes.load::<F64x4>(
                    (),
                    &arms,
                    &mut lanes_arm,
                    &lanes.sags(s),
                    v,
                    &[(0.0, 0.0); 2],
                    &mut BeltPass::default(),
                );
                let on_lanes = lanes_arm.on_wheel;
                // the instruction sets give the same bits
                #[cfg(target_arch = "x86_64")]
                {
                    use numerics::lanes::{Avx, Avx4, Sse2x2};
                    let mut sse_arm = arm;
                    let sse = lanes.load::<Sse2x2>(
                        (),
                        &arms,
                        &mut sse_arm,
                        &lanes.sags(s),
                        v,
                        &[(0.0, 0.0); 2],
                        &mut BeltPass::default(),
                    );
                    assert_eq!((sse, sse_arm.on_wheel), (loads, on_lanes));
                    if let Some(token) = Avx::detect() {
                        let mut avx_arm = arm;
                        // SAFETY: the token shows the processor has AVX
                        let avx = unsafe { load_avx(&lanes, token, &arms, &mut avx_arm, s, v) };
                        assert_eq!((avx, avx_arm.on_wheel), (loads, on_lanes));
                    }
                    #[target_feature(enable = "avx")]
                    unsafe fn load_avx(
                        lanes: &BeltLanes,
                        token: Avx,
                        arms: &Arms,
                        arm: &mut ArmPass,
                        s: f64,
                        v: f64,
                    ) -> [BeltLoad; 2] {
                        lanes.load::<Avx4>(
                            token,
                            arms,
                            arm,
                            &lanes.sags(s),
                            v,
                            &[(0.0, 0.0); 2],
                            &mut BeltPass::default(),
                        )
                    }
                }
                let mut on_scalar = arm.on_wheel;
                for (k, belt) in lanes.sides.iter().enumerate() {
                    let w = belt.first_wheel..belt.first_wheel + belt.wheels;
                    let load = belt.load(
                        &arms.cos[w.clone()],
                        &arms.sin[w.clone()],
                        &arm.theta_dot[w.clone()],
                        &arm.dtheta_dz[w.clone()],
                        &mut on_scalar[w],
                        s,
                        v,
                    );
                    let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-12 * scale;
                    assert!(
                        close(loads[k].stretch, load.stretch, 1.0),
                        "{} vs {}",
                        loads[k].stretch,
                        load.stretch
                    );
                    assert!(close(loads[k].tension, load.tension, load.tension.abs().max(1.0)));
                    assert!(close(loads[k].along_path, load.along_path, load.tension.abs().max(1.0)));
                    assert!(load.tension > 0.0);
                }
                for i in 0..MAX_WHEELS {
                    let scale = 1e-11 * (1.0 + on_scalar[i].abs());
                    assert!(
                        (on_lanes[i] - on_scalar[i]).abs() <= scale,
                        "wheel {i}: {} vs {}",
                        on_lanes[i],
                        on_scalar[i]
                    );
                }
            }
        }
    }
}
