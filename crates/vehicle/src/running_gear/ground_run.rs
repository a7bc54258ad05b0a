//! The ground run's spans between neighbouring road wheels on the ground: the belt bent over what
//! stands between two wheels.
//!
//! **Geometry.** Under a loaded road wheel the shoe lies on the ground, its pin at the ground's pin
//! line (the ground's rolling envelope for half a shoe's thickness); under a wheel in the air, at
//! the wheel's own pin circle's lowest point. Between two wheels the span is a string from one
//! such anchor to the other. Where the ground's pin line between them stands above that chord the
//! taut track is bent over it: the string runs from the wheel ahead, A, over the peak P, to the
//! wheel behind, B, and the loop is longer by
//!
//! ```text
//! ΔL = |A − P| + |B − P| − |A − B|
//! ```
//!
//! which the belt's tension takes in with its stretch (`track_belt.rs`). P is the point of the pin
//! line farthest above the chord, precomputed per sample for the span's length at rest
//! ([`terrain::SpanPeaks`], half a shoe's pitch off either wheel: the shoe under a wheel is one
//! rigid link); the bend is then taken with the anchors where they are.
//!
//! **Loads.** V(L) = ∫T dL acts on each anchor as −T·∂ΔL/∂A, the string statics: T·(â + ê) on the
//! wheel ahead and T·(b̂ − ê) on the one behind, with â, b̂ the unit directions from the wheels to P
//! and ê the chord's from B to A. The vertical parts lift the two wheels: the shoe has no mass, so
//! a wheel stands on whichever holds its shoe up more, the ground through the pad or the belt
//! (`road_wheels.rs`, the contact pass, takes the larger); their sum, the ground's push up on the
//! belt at P, carries the vehicle over the bump. The horizontal
//! parts, T·(â + b̂)ₓ together, push the vehicle along its path (back, climbing onto the bump's
//! front). Moving along the path at v and the wheels rising at their speeds lengthens the loop at
//! ∂ΔL/∂A·Ȧ + ∂ΔL/∂B·Ḃ, which the belt's damping sees.
//!
//! **Lanes.** The stepping loop runs the law on the road wheels' lanes ([`GroundRun::pass`]): each
//! lane is the span arriving at its wheel from the one ahead, its anchors loaded from arrays stored
//! one lane on, the peaks gathered wheel by wheel; every span is worked out and those not bent are
//! masked off, with no branch (on a rough course almost every lane group has a bent span). [`GroundRun::bends`] states the law a span at a time, for the
//! energy, and the lanes are held to it (`lanes_agree_with_the_scalar_law`).
//!
//! Left out: the ground under the spans to the sprocket and the idler, a span over two peaks
//! (the higher stands for both), the string's wrap round the peak's curve (it is bent at a point),
//! the arms' swing in the horizontal parts (the wheels are taken to move along the path with the
//! hull, the push acting at the centre of mass), and the shoes' heights as unknowns of their own
//! (taken on the ground or at their wheel's pin circle, not solved for between pad, belt and
//! ground). So the forces are not exactly the gradient of the energy the bend stores, and the
//! energy tests run without it (docs/vehicle-model.md, "The ground run on the ground").

use numerics::lanes::{LaneMask, Lanes, LANES};

use crate::params::MAX_WHEELS;

/// The ground-run spans of both tracks that can meet the ground, and their peaks' tables.
#[derive(Debug, Clone)]
pub(crate) struct GroundRun {
    /// Per wheel, the index into `peaks` of the span arriving at it from the road wheel ahead on
    /// its track (the wheel is the span's rear end), if the span can meet the ground.
    span_behind: [Option<usize>; MAX_WHEELS],
    /// Per lane, 1 where its wheel has such a span, else 0.
    spanned: [f64; MAX_WHEELS],
    /// Per wheel, its side (0 left, 1 right); per lane, 1 for a wheel of the left (right) track.
    side: [usize; MAX_WHEELS],
    left: [f64; MAX_WHEELS],
    right: [f64; MAX_WHEELS],
    peaks: Vec<terrain::SpanPeaks>,
    /// m, per wheel: its rolling radius (wheel plus shoe).
    rolling_radius: [f64; MAX_WHEELS],
    /// m, half the shoe's thickness: the pins above the ground; half a pitch: the margin.
    half_shoe: f64,
    margin: f64,
    count: usize,
}

/// One evaluation's ground-run spans (kept with the rates; every entry read is written first).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GroundRunPass {
    /// Per side: m, what the bends add to the loop's length, and m/s, its rate.
    pub stretch: [(f64, f64); 2],
    /// Per wheel, stored one lane on (so that the lanes loaded at a group give each span its wheel
    /// ahead, and one on its own): path distance (m), anchor height (m) and its speed (m/s).
    s: [f64; MAX_WHEELS + LANES],
    anchor: [f64; MAX_WHEELS + LANES],
    anchor_vz: [f64; MAX_WHEELS + LANES],
    /// Per wheel, the peak under the span behind it: place (m) and height (m, −∞ where none).
    peak_u: [f64; MAX_WHEELS],
    peak_z: [f64; MAX_WHEELS],
    /// Per span (the lane of its rear wheel): ∂ΔL/∂z of its front anchor, and of its rear one (1).
    ahead_per_height: [f64; MAX_WHEELS + LANES],
    behind_per_height: [f64; MAX_WHEELS],
    /// Per side: ∂ΔL/∂s with every anchor moved along the path (1).
    per_travel: [f64; 2],
    /// N, per wheel: the belt's lift on it from the ground beneath its spans.
    pub lift: [f64; MAX_WHEELS],
}

impl Default for GroundRunPass {
    fn default() -> Self {
        GroundRunPass {
            stretch: [(0.0, 0.0); 2],
            s: [0.0; MAX_WHEELS + LANES],
            anchor: [0.0; MAX_WHEELS + LANES],
            anchor_vz: [0.0; MAX_WHEELS + LANES],
            peak_u: [0.0; MAX_WHEELS],
            peak_z: [f64::NEG_INFINITY; MAX_WHEELS],
            ahead_per_height: [0.0; MAX_WHEELS + LANES],
            behind_per_height: [0.0; MAX_WHEELS],
            per_travel: [0.0; 2],
            lift: [0.0; MAX_WHEELS],
        }
    }
}

/// One road wheel as a span's end: where it stands along its line, its height and vertical
/// speed, and the ground beneath it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SpanEnd {
    /// m, path distance of the wheel centre.
    pub s: f64,
    /// m and m/s, the wheel centre's height and vertical speed, world frame.
    pub z: f64,
    pub vz: f64,
    /// m, the ground beneath it as its pad sees it, less the shoe-joint dip (which is in the
    /// wheel's running surface, not under the shoe): the rolling envelope less the rolling radius.
    pub ground: f64,
    /// 1, its slope along the path.
    pub ground_slope: f64,
}

/// Where the wheels stand, as the lanes take them (the model's wheel order).
pub(crate) struct Wheels<'a> {
    /// m, path distance, height and (m/s) vertical speed of each wheel centre.
    pub s: &'a [f64; MAX_WHEELS],
    pub z: &'a [f64; MAX_WHEELS],
    pub vz: &'a [f64; MAX_WHEELS],
    /// m and 1, the ground beneath each as its pad sees it (with the shoe-joint dip) and its slope,
    /// and the dip's height and slope.
    pub ground: (&'a [f64; MAX_WHEELS], &'a [f64; MAX_WHEELS]),
    pub dip: &'a [[f64; MAX_WHEELS]; 2],
}

impl GroundRun {
    /// The spans between neighbouring road wheels `wheels` (each: its side, 0 left or 1 right, its
    /// rolling radius, and its hull-frame x at rest; each side's front to rear), over the pin lines
    /// `pin_lines` (left, right), shoes of thickness `shoe_thickness` and pitch `shoe_pitch`.
    pub fn new(
        wheels: &[(usize, f64, f64)],
        pin_lines: [&terrain::RollingEnvelope; 2],
        shoe_thickness: f64,
        shoe_pitch: f64,
    ) -> Self {
        assert!(wheels.len() <= MAX_WHEELS);
        let margin = 0.5 * shoe_pitch;
        let mut run = GroundRun {
            span_behind: [None; MAX_WHEELS],
            spanned: [0.0; MAX_WHEELS],
            side: [0; MAX_WHEELS],
            left: [0.0; MAX_WHEELS],
            right: [0.0; MAX_WHEELS],
            peaks: Vec::new(),
            rolling_radius: [0.0; MAX_WHEELS],
            half_shoe: 0.5 * shoe_thickness,
            margin,
            count: wheels.len(),
        };
        let mut tables: Vec<(usize, f64)> = Vec::new();
        for (i, &(side, radius, x)) in wheels.iter().enumerate() {
            run.side[i] = side;
            (run.left[i], run.right[i]) = if side == 0 { (1.0, 0.0) } else { (0.0, 1.0) };
            run.rolling_radius[i] = radius;
            let Some(&(ahead_side, _, ahead_x)) = i.checked_sub(1).map(|k| &wheels[k]) else { continue };
            let span = ahead_x - x;
            if ahead_side != side || span <= 2.0 * margin {
                continue;
            }
            let k = tables.iter().position(|&(l, d)| l == side && d == span).unwrap_or_else(|| {
                run.peaks.push(terrain::SpanPeaks::new(pin_lines[side], span, margin));
                tables.push((side, span));
                tables.len() - 1
            });
            run.span_behind[i] = Some(k);
            run.spanned[i] = 1.0;
        }
        run
    }

    /// Whether any span can meet the ground.
    pub fn any(&self) -> bool {
        self.span_behind[..self.count].iter().any(Option::is_some)
    }

    /// The anchor (m, height of the shoe's pin under the wheel) and its vertical speed (m/s), the
    /// track moving along its path at `v` (m/s).
    fn anchor(&self, i: usize, end: &SpanEnd, v: f64) -> (f64, f64) {
        let bottom = end.z - self.rolling_radius[i];
        // pressed into its pad, the wheel's shoe lies on the ground; lifted, it hangs under it
        if bottom > end.ground {
            (bottom + self.half_shoe, end.vz)
        } else {
            (end.ground + self.half_shoe, end.ground_slope * v)
        }
    }

    /// The law a span at a time: per side, what the bends add to the loop's length and its rate,
    /// per wheel ∂ΔL/∂z of its anchor, and per side ∂ΔL/∂s, the track moving along its path at `v`
    /// (m/s) with the wheels where `ends` says (the model's wheel order).
    pub fn bends(&self, ends: &[SpanEnd], v: f64) -> ([(f64, f64); 2], [f64; MAX_WHEELS], [f64; 2]) {
        let (mut stretch, mut per_height, mut per_travel) = ([(0.0, 0.0); 2], [0.0; MAX_WHEELS], [0.0; 2]);
        for i in 1..self.count {
            let Some(k) = self.span_behind[i] else { continue };
            let (behind, ahead) = (&ends[i], &ends[i - 1]);
            let (u, z) = self.peaks[k].at(behind.s);
            let (zb, vb) = self.anchor(i, behind, v);
            let (za, va) = self.anchor(i - 1, ahead, v);
            let chord = zb + (za - zb) * (u - behind.s) / (ahead.s - behind.s);
            // a table entry without a peak is −∞ high: below every chord
            let inside = u >= behind.s + self.margin && u <= ahead.s - self.margin;
            if !(inside && chord < z) {
                continue;
            }
            let (pa_x, pa_z) = (ahead.s - u, za - z);
            let (pb_x, pb_z) = (behind.s - u, zb - z);
            let (ab_x, ab_z) = (ahead.s - behind.s, za - zb);
            let pa = (pa_x * pa_x + pa_z * pa_z).sqrt();
            let pb = (pb_x * pb_x + pb_z * pb_z).sqrt();
            let ab = (ab_x * ab_x + ab_z * ab_z).sqrt();
            let (inv_pa, inv_pb, inv_ab) = (1.0 / pa, 1.0 / pb, 1.0 / ab);
            let (da_x, da_z) = (pa_x * inv_pa - ab_x * inv_ab, pa_z * inv_pa - ab_z * inv_ab);
            let (db_x, db_z) = (pb_x * inv_pb + ab_x * inv_ab, pb_z * inv_pb + ab_z * inv_ab);
            let side = self.side[i];
            stretch[side].0 += pa + pb - ab;
            stretch[side].1 += (da_x + db_x) * v + da_z * va + db_z * vb;
            per_height[i - 1] += da_z;
            per_height[i] += db_z;
            per_travel[side] += da_x + db_x;
        }
        (stretch, per_height, per_travel)
    }

    /// m, what the bends add to each side's loop with the wheels where `ends` says (for the
    /// energy).
    pub fn stretch(&self, ends: &[SpanEnd]) -> [f64; 2] {
        self.bends(ends, 0.0).0.map(|(length, _)| length)
    }

    /// [`Self::bends`] on lanes, into `out`: the wheels where `wheels` says, the track moving along
    /// its path at `v` (m/s).
    #[inline(always)]
    pub fn pass<V: Lanes>(&self, token: V::Token, wheels: &Wheels, v: f64, out: &mut GroundRunPass) {
        let groups = self.count.div_ceil(LANES);
        let zero = V::splat(token, 0.0);
        let half = V::splat(token, 0.5);
        let half_shoe = V::splat(token, self.half_shoe);
        let v_lanes = V::splat(token, v);
        for g in 0..groups {
            let at = g * LANES;
            let ld = |a: &[f64; MAX_WHEELS]| V::load(token, a, at);
            let bottom = ld(wheels.z) - ld(&self.rolling_radius);
            let ground = ld(wheels.ground.0) + V::load(token, &wheels.dip[0], at);
            let slope = ld(wheels.ground.1) + V::load(token, &wheels.dip[1], at);
            // pressed into its pad, the wheel's shoe lies on the ground; lifted, it hangs under it
            let lifted = ground.lt(bottom);
            (lifted.select(bottom, ground) + half_shoe).store(&mut out.anchor, at + 1);
            lifted.select(ld(wheels.vz), slope * v_lanes).store(&mut out.anchor_vz, at + 1);
            ld(wheels.s).store(&mut out.s, at + 1);
        }
        for i in 0..self.count {
            (out.peak_u[i], out.peak_z[i]) = match self.span_behind[i] {
                Some(k) => self.peaks[k].at(wheels.s[i]),
                None => (0.0, f64::NEG_INFINITY),
            };
        }
        let margin = V::splat(token, self.margin);
        let (mut stretch, mut rate, mut travel) = ([zero; 2], [zero; 2], [zero; 2]);
        for g in 0..groups {
            let at = g * LANES;
            let ld = |a: &[f64; MAX_WHEELS]| V::load(token, a, at);
            let on = |a: &[f64; MAX_WHEELS + LANES]| V::load(token, a, at + 1);
            let ahead = |a: &[f64; MAX_WHEELS + LANES]| V::load(token, a, at);
            let (sb, zb, vb) = (on(&out.s), on(&out.anchor), on(&out.anchor_vz));
            let (sa, za, va) = (ahead(&out.s), ahead(&out.anchor), ahead(&out.anchor_vz));
            let (u, z) = (ld(&out.peak_u), ld(&out.peak_z));
            let (ab_x, ab_z) = (sa - sb, za - zb);
            let chord = zb + ab_z * (u - sb) / ab_x;
            // a lane without a span, or a table entry without a peak (−∞ high), is masked off
            let bent =
                ld(&self.spanned).ge(half).and((sb + margin).le(u)).and(u.le(sa - margin)).and(chord.lt(z));
            let (pa_x, pa_z) = (sa - u, za - z);
            let (pb_x, pb_z) = (sb - u, zb - z);
            let pa = (pa_x * pa_x + pa_z * pa_z).sqrt();
            let pb = (pb_x * pb_x + pb_z * pb_z).sqrt();
            let ab = (ab_x * ab_x + ab_z * ab_z).sqrt();
            let (inv_pa, inv_pb, inv_ab) = (pa.recip(), pb.recip(), ab.recip());
            let (da_x, da_z) = (pa_x * inv_pa - ab_x * inv_ab, pa_z * inv_pa - ab_z * inv_ab);
            let (db_x, db_z) = (pb_x * inv_pb + ab_x * inv_ab, pb_z * inv_pb + ab_z * inv_ab);
            bent.select(da_z, zero).store(&mut out.ahead_per_height, at);
            bent.select(db_z, zero).store(&mut out.behind_per_height, at);
            let piece = bent.select(pa + pb - ab, zero);
            let along = bent.select(da_x + db_x, zero);
            let growth = bent.select(along * v_lanes + da_z * va + db_z * vb, zero);
            let (left, right) = (ld(&self.left).ge(half), ld(&self.right).ge(half));
            stretch[0] += left.select(piece, zero);
            stretch[1] += right.select(piece, zero);
            rate[0] += left.select(growth, zero);
            rate[1] += right.select(growth, zero);
            travel[0] += left.select(along, zero);
            travel[1] += right.select(along, zero);
        }
        let sum = |x: V| x.to_array().iter().sum::<f64>();
        for k in 0..2 {
            out.stretch[k] = (sum(stretch[k]), sum(rate[k]));
            out.per_travel[k] = sum(travel[k]);
        }
    }

    /// The belt's lift on each wheel (into `pass.lift`) at the sides' tensions `tension` (N), and
    /// the push along the path on each side (N).
    #[inline(always)]
    pub fn loads<V: Lanes>(&self, token: V::Token, tension: [f64; 2], pass: &mut GroundRunPass) -> [f64; 2] {
        let half = V::splat(token, 0.5);
        for g in 0..self.count.div_ceil(LANES) {
            let at = g * LANES;
            let left = V::load(token, &self.left, at).ge(half);
            let t = left.select(V::splat(token, tension[0]), V::splat(token, tension[1]));
            // a wheel is the rear end of the span behind it and the front end of the one behind the
            // wheel after it
            let per_height =
                V::load(token, &pass.behind_per_height, at) + V::load(token, &pass.ahead_per_height, at + 1);
            (-(t * per_height)).store(&mut pass.lift, at);
        }
        [0, 1].map(|k| -tension[k] * pass.per_travel[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use numerics::lanes::F64x4;
    use terrain::{RollingEnvelope, TrackProfile};

    /// The lanes' inputs for `ends` (no shoe-joint dip).
    struct LaneInputs {
        fields: [[f64; MAX_WHEELS]; 5],
        dip: [[f64; MAX_WHEELS]; 2],
    }

    impl LaneInputs {
        fn of(ends: &[SpanEnd]) -> Self {
            let mut fields = [[0.0; MAX_WHEELS]; 5];
            for (i, e) in ends.iter().enumerate() {
                for (field, value) in fields.iter_mut().zip([e.s, e.z, e.vz, e.ground, e.ground_slope]) {
                    field[i] = value;
                }
            }
            LaneInputs { fields, dip: [[0.0; MAX_WHEELS]; 2] }
        }

        fn wheels(&self) -> Wheels<'_> {
            let [s, z, vz, ground, slope] = &self.fields;
            Wheels { s, z, vz, ground: (ground, slope), dip: &self.dip }
        }
    }

    /// A pass over `ends` on the portable lanes.
    fn on_lanes(run: &GroundRun, ends: &[SpanEnd], v: f64, tension: [f64; 2]) -> (GroundRunPass, [f64; 2]) {
        let inputs = LaneInputs::of(ends);
        let mut pass = GroundRunPass::default();
        run.pass::<F64x4>((), &inputs.wheels(), v, &mut pass);
        let along = run.loads::<F64x4>((), tension, &mut pass);
        (pass, along)
    }

    /// Two wheels 0.7 m apart on level ground with a 0.1 m triangular bump's top (a sample)
    /// 0.3 m ahead of the rear one; the belt under tension T bent over it. The string statics,
    /// worked out here from the three points alone: the vertical pulls on the wheels are
    /// T·sin α_a and T·sin α_b, α the bent spans' angles from the level chord, together the
    /// bend's push T·(sin α_a + sin α_b); along the path T·(cos α_b − cos α_a); the loop longer by
    /// the two sides of the triangle less its base.
    #[test]
    fn a_bump_between_two_wheels_lifts_them_by_the_tension_times_the_span_angles() {
        let ds = 0.01;
        let (height, top) = (0.1, 10.3);
        let n = 2001;
        let samples = (0..n).map(|k| (height - 0.5 * (k as f64 * ds - top).abs()).max(0.0)).collect();
        let line = TrackProfile::new(0.0, ds, samples);
        let (shoe, pitch, radius) = (0.04, 0.16, 0.33);
        let pin = RollingEnvelope::new(&line, 0.5 * shoe);
        let other = RollingEnvelope::new(&TrackProfile::flat(0.0, 20.0), 0.5 * shoe);
        let run = GroundRun::new(&[(0, radius, 0.7), (0, radius, 0.0)], [&pin, &other], shoe, pitch);
        assert!(run.any());
        // wheels pressed 5 mm into their pads on the level ground either side of the bump's base
        let (s_rear, s_front) = (10.0, 10.7);
        let end = |s: f64| SpanEnd { s, z: radius - 0.005, vz: 0.0, ground: 0.0, ground_slope: 0.0 };
        let ends = [end(s_front), end(s_rear)];
        let tension = 50e3;
        let (pass, along) = on_lanes(&run, &ends, 0.0, [tension, 0.0]);
        // the pins: half a shoe above the ground under each wheel, and at the peak half a shoe
        // above the bump's top (the pin line's envelope round the top's corner)
        let (rise, a, b) = (height, s_front - top, top - s_rear);
        let (la, lb) = (a.hypot(rise), b.hypot(rise));
        let close = |x: f64, y: f64, what: &str| {
            assert!((x - y).abs() < 1e-9 * y.abs().max(1.0), "{what}: {x} against {y}")
        };
        close(pass.stretch[0].0, la + lb - (a + b), "added length");
        close(pass.lift[0], tension * rise / la, "lift on the front wheel");
        close(pass.lift[1], tension * rise / lb, "lift on the rear wheel");
        close(along[0], tension * (b / lb - a / la), "along the path");
        assert_eq!(pass.stretch[1], (0.0, 0.0));
        assert!(pass.lift[2..].iter().all(|&f| f == 0.0));
        // the rate: moving forward at v shortens the front part and lengthens the rear one
        let v = 2.0;
        let (pass, _) = on_lanes(&run, &ends, v, [tension, 0.0]);
        close(pass.stretch[0].1, v * (a / la - b / lb), "rate at speed");
    }

    /// The same wheels on level ground, pressed into their pads or in the air, stand over nothing:
    /// the belt adds no length and lifts no wheel.
    #[test]
    fn on_level_ground_the_belt_meets_nothing_between_wheels() {
        let (shoe, pitch, radius) = (0.04, 0.16, 0.33);
        let flat = RollingEnvelope::new(&TrackProfile::flat(0.0, 20.0), 0.5 * shoe);
        let run = GroundRun::new(&[(0, radius, 0.7), (0, radius, 0.0)], [&flat, &flat], shoe, pitch);
        let heights =
            [(radius - 0.01, radius - 0.01), (radius + 0.05, radius - 0.01), (radius + 0.02, radius + 0.03)];
        for (za, zb) in heights {
            let end = |s: f64, z: f64| SpanEnd { s, z, vz: 0.0, ground: 0.0, ground_slope: 0.0 };
            let (pass, along) = on_lanes(&run, &[end(5.7, za), end(5.0, zb)], 1.0, [1e5, 1e5]);
            assert_eq!(pass.stretch, [(0.0, 0.0); 2]);
            assert_eq!(along, [0.0; 2]);
            assert!(pass.lift.iter().all(|&f| f == 0.0));
        }
    }

    /// The lanes give the scalar law's lengths, rates, lifts and pushes, to rounding (the lanes
    /// sum in another order), over sides of 5 + 5 and 6 + 7 wheels on rough lines, the wheels
    /// pressed into their pads and in the air, on the ground's slopes, at speed; and on every
    /// instruction set the same bits.
    #[test]
    fn lanes_agree_with_the_scalar_law() {
        let ds = 0.05;
        let rough = |phase: f64| {
            let z = (0..801)
                .map(|k| {
                    let s = k as f64 * ds;
                    0.04 * (1.7 * s + phase).sin()
                        + 0.02 * (5.3 * s).cos()
                        + 0.01 * (11.0 * s + 2.0 * phase).sin()
                })
                .collect();
            TrackProfile::new(0.0, ds, z)
        };
        let (shoe, pitch, radius) = (0.06, 0.15, 0.37);
        let pins =
            [RollingEnvelope::new(&rough(0.0), 0.5 * shoe), RollingEnvelope::new(&rough(1.1), 0.5 * shoe)];
        for (nl, nr) in [(5, 5), (6, 7)] {
            let wheels: Vec<_> = (0..nl + nr)
                .map(|i| {
                    let (side, j) = if i < nl { (0, i) } else { (1, i - nl) };
                    (side, radius, 2.0 - 0.68 * j as f64)
                })
                .collect();
            let run = GroundRun::new(&wheels, [&pins[0], &pins[1]], shoe, pitch);
            let mut bent_spans = 0;
            for trial in 0..60 {
                let wobble = |i: usize, k: f64| ((trial * 31 + i * 17) as f64 * k).sin();
                let hull_s = 5.0 + 0.173 * trial as f64;
                let ends: Vec<SpanEnd> = wheels
                    .iter()
                    .enumerate()
                    .map(|(i, &(side, r, x))| {
                        let s = hull_s + x + 0.01 * wobble(i, 0.3);
                        let (g, slope) = pins[side].at(s);
                        let ground = g - 0.5 * shoe;
                        // pressed up to 1 cm into the pad, or up to 2 cm in the air
                        let z = ground + r + 0.015 * wobble(i, 1.9) - 0.005;
                        SpanEnd { s, z, vz: 0.3 * wobble(i, 0.7), ground, ground_slope: slope }
                    })
                    .collect();
                let (v, tension) = (4.0, [1.2e5, 0.9e5]);
                let (stretch, per_height, per_travel) = run.bends(&ends, v);
                let (pass, along) = on_lanes(&run, &ends, v, tension);
                let close = |x: f64, y: f64, what: &str| {
                    assert!(
                        (x - y).abs() <= 1e-12 * y.abs().max(1.0),
                        "{nl}+{nr}, trial {trial}: {what}: {x} against {y}"
                    )
                };
                for k in 0..2 {
                    close(pass.stretch[k].0, stretch[k].0, "added length");
                    close(pass.stretch[k].1, stretch[k].1, "its rate");
                    close(along[k], -tension[k] * per_travel[k], "push along the path");
                }
                for i in 0..nl + nr {
                    close(pass.lift[i], -tension[wheels[i].0] * per_height[i], "lift");
                    bent_spans += usize::from(per_height[i] != 0.0);
                }
                #[cfg(target_arch = "x86_64")]
                {
                    use numerics::lanes::{Avx, Avx4, Sse2x2};
                    let inputs = LaneInputs::of(&ends);
                    let wheels = inputs.wheels();
                    let mut sse = GroundRunPass::default();
                    run.pass::<Sse2x2>((), &wheels, v, &mut sse);
                    let sse_along = run.loads::<Sse2x2>((), tension, &mut sse);
                    assert_eq!((sse, sse_along), (pass, along));
                    if let Some(token) = Avx::detect() {
                        // SAFETY: the token shows the processor has AVX
                        let avx = unsafe { pass_avx(&run, token, &wheels, v, tension) };
                        assert_eq!(avx, (pass, along));
                    }
                    #[target_feature(enable = "avx")]
                    unsafe fn pass_avx(
                        run: &GroundRun,
                        token: Avx,
                        wheels: &Wheels,
                        v: f64,
                        tension: [f64; 2],
                    ) -> (GroundRunPass, [f64; 2]) {
                        let mut pass = GroundRunPass::default();
                        run.pass::<Avx4>(token, wheels, v, &mut pass);
                        let along = run.loads::<Avx4>(token, tension, &mut pass);
                        (pass, along)
                    }
                }
            }
            assert!(bent_spans > 50, "{nl}+{nr}: only {bent_spans} wheels beside a bent span");
        }
    }
}
