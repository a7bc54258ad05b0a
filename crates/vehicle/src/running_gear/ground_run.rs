//! The ground run's spans between neighbouring road wheels on the ground: the belt bent over what
//! stands between two wheels.
//!
//! **Geometry.** The shoe under a road wheel lies against the wheel's running surface, its pin half
//! a shoe above the shoe's underside: at `z − R + d` (z the wheel centre, R its rolling radius, d
//! the wheel's dip into a shoe joint, `shoes.rs`, which lowers the wheel but not the shoe) plus half
//! a shoe. The compliance between wheel and ground (the pad) is taken beneath the shoe, so a wheel
//! pressed into its pad takes its shoe down with it and a wheel in the air takes it up. Between two
//! wheels the span is a string from one such anchor to the other. Where the ground's pin line (the
//! ground's rolling envelope for half a shoe's thickness) between them stands above that chord the
//! taut track is bent over it: the string runs from the wheel ahead, A, over the peak P, to the
//! wheel behind, B, and the loop is longer by
//!
//! ```text
//! ΔL = |A − P| + |B − P| − |A − B|
//! ```
//!
//! which the belt's tension takes in with its stretch (`track_belt.rs`). P is the point of the pin
//! line farthest above the chord between the ground under the two wheels, precomputed per sample
//! for the span's length at rest ([`terrain::SpanPeaks`], half a shoe's pitch off either wheel:
//! the shoe under a wheel is one rigid link); the bend is then taken with the anchors where they
//! are.
//!
//! **Loads.** The anchors are functions of where the wheels are (their heights and their places
//! along the path), so the belt's energy V(L) = ∫T dL acts on each wheel as −T·∂ΔL/∂A, the string
//! statics: T·(â + ê) on the wheel ahead and T·(b̂ − ê) on the one behind, with â, b̂ the unit
//! directions from the wheels to P and ê the chord's from B to A. The vertical parts lift the two
//! wheels, on top of their pads' push (their sum, the ground's push up on the belt at P, carries
//! the vehicle over the bump; a wheel the belt lifts by more than its load leaves the ground). The
//! parts along the path (with the vertical part's share through the joint dip's slope) act on each
//! wheel's centre as the pad's own push along the path does (`road_wheels.rs`, the contact pass:
//! on the hull at the wheel's lever and through the arm's swing). So the forces are the gradient
//! of the energy the bends store (`simulation/energy.rs`). Moving along the path at v and
//! the wheels rising at their speeds lengthens the loop at ∂ΔL/∂A·Ȧ + ∂ΔL/∂B·Ḃ, which the belt's
//! damping sees.
//!
//! **Lanes.** The stepping loop runs the law on the road wheels' lanes ([`GroundRun::pass`]): each
//! lane is the span arriving at its wheel from the one ahead, its anchors loaded from arrays stored
//! one lane on, its entry in the peaks' tables found on the lanes (the tables end to end, so that
//! an entry's index is one lane-wise sum) and gathered wheel by wheel; every span is worked out and
//! those not bent are masked off, with no branch (on a rough course almost every lane group has a
//! bent span). [`GroundRun::bends`] takes the law a span at a time, for the energy; both take one
//! span's bend from the one generic statement of it, and the lanes' gathering and interpolation of
//! the peaks are held to the scalar look-up (`lanes_agree_with_the_scalar_law`, on and off the
//! tables' ends).
//!
//! **Continuity.** The peak is [`terrain::SpanPeaks`]'s between the samples either side of the
//! rear wheel (moving with it on cubics whose rates never step), faded out next to either wheel,
//! and the bend is faded in over a peak barely above the chord between the ground under the two
//! wheels (up to `full_rise`, a pad's give under a wheel's load: nearer, how the pads give decides
//! whether the belt meets it): so neither the added length nor its rate with the wheels' places
//! steps as the vehicle moves, and the pushes are continuous (a hull at rest over a sharp edge
//! finds a place where they balance); the peak's movement and the fade are in the rear wheel's
//! push.
//!
//! Left out: the ground under the spans to the sprocket and the idler, a span over two peaks
//! (the higher stands for both; where the higher passes from one bump to another, the peak crosses
//! the air between them within a sample's travel), and the string's wrap round the peak's curve
//! (it is bent at a point).

use std::sync::Arc;

use numerics::lanes::{Lane, LaneMask, Lanes, LANES};
use numerics::smooth_step::smooth_step;
use terrain::span_peaks::cubic;

use super::grid_lanes::GridLanes;
use crate::params::MAX_WHEELS;

/// The ground-run spans of both tracks that can meet the ground, and their peaks' tables.
#[derive(Debug, Clone)]
pub(crate) struct GroundRun {
    /// Per wheel, the index into `peaks` of the span arriving at it from the road wheel ahead on
    /// its track (the wheel is the span's rear end), if the span can meet the ground.
    span_behind: [Option<usize>; MAX_WHEELS],
    /// Per wheel, its side (0 left, 1 right); per lane, 1 for a wheel of the left (right) track.
    side: [usize; MAX_WHEELS],
    left: [f64; MAX_WHEELS],
    right: [f64; MAX_WHEELS],
    /// Per span length and side, its peaks' table ([`terrain::SpanPeaks`]): the grid of its
    /// entries and where they start among `entries`.
    tables: Vec<(terrain::CellGrid, usize)>,
    /// Every table's entries end to end after one without a peak, for the lanes' gather; per
    /// wheel, where its span's table starts among them. Shared: a model's copies (the static
    /// equilibrium's without the shoes' joints) read the same tables.
    entries: Arc<Vec<terrain::span_peaks::PeakEntry>>,
    entries_base: [f64; MAX_WHEELS],
    /// m, per wheel: its rolling radius (wheel plus shoe).
    rolling_radius: [f64; MAX_WHEELS],
    /// m, half the shoe's thickness: the pins above the shoe's underside.
    half_shoe: f64,
    /// 1/m, over how far a peak's rise above the chord between the ground under its wheels.
    inv_full_rise: f64,
    /// Per wheel, its span's peaks' grid ([`terrain::SpanPeaks::grid`], in entries; an empty
    /// range without a span, so that no place falls in it).
    grids: GridLanes,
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
    /// Per span (the lane of its rear wheel): ∂ΔL/∂z and ∂ΔL/∂s of its front anchor, and of its
    /// rear one (1).
    ahead_per_height: [f64; MAX_WHEELS + LANES],
    ahead_per_travel: [f64; MAX_WHEELS + LANES],
    behind_per_height: [f64; MAX_WHEELS],
    behind_per_travel: [f64; MAX_WHEELS],
    /// N, per wheel: the belt's lift on it from the ground beneath its spans.
    pub lift: [f64; MAX_WHEELS],
    /// N, per wheel: the belt's push on it along the path from the same (at its centre).
    pub push: [f64; MAX_WHEELS],
}

impl Default for GroundRunPass {
    fn default() -> Self {
        GroundRunPass {
            stretch: [(0.0, 0.0); 2],
            s: [0.0; MAX_WHEELS + LANES],
            anchor: [0.0; MAX_WHEELS + LANES],
            anchor_vz: [0.0; MAX_WHEELS + LANES],
            ahead_per_height: [0.0; MAX_WHEELS + LANES],
            ahead_per_travel: [0.0; MAX_WHEELS + LANES],
            behind_per_height: [0.0; MAX_WHEELS],
            behind_per_travel: [0.0; MAX_WHEELS],
            lift: [0.0; MAX_WHEELS],
            push: [0.0; MAX_WHEELS],
        }
    }
}

/// One road wheel as a span's end: where it stands along its line, its height and vertical
/// speed, and its dip into a shoe joint.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SpanEnd {
    /// m, path distance of the wheel centre.
    pub s: f64,
    /// m and m/s, the wheel centre's height and vertical speed, world frame.
    pub z: f64,
    pub vz: f64,
    /// m and 1, the wheel's dip into a shoe joint (`shoes.rs`) and its slope along the path.
    pub dip: f64,
    pub dip_slope: f64,
}

/// What the bends give a side's loop and each wheel (the model's wheel order), span by span.
pub(crate) struct Bends {
    /// Per side: m, the added length, and m/s, its rate.
    pub stretch: [(f64, f64); 2],
    /// Per wheel: ∂ΔL/∂z of its anchor, and ∂ΔL/∂s with the anchor riding on the wheel (1).
    pub per_height: [f64; MAX_WHEELS],
    pub per_travel: [f64; MAX_WHEELS],
}

/// Where the wheels stand, as the lanes take them (the model's wheel order).
pub(crate) struct Wheels<'a> {
    /// m, path distance, height and (m/s) vertical speed of each wheel centre.
    pub s: &'a [f64; MAX_WHEELS],
    pub z: &'a [f64; MAX_WHEELS],
    pub vz: &'a [f64; MAX_WHEELS],
    /// m and 1, each wheel's dip into a shoe joint and its slope.
    pub dip: &'a [[f64; MAX_WHEELS]; 2],
}

/// One span's bend over its peak, on one value or on lanes: the one statement of the law that
/// [`GroundRun::bends`] and [`GroundRun::pass`] both take.
struct SpanBend<T> {
    /// m, the chord from the rear anchor to the front one at the peak's place: the span is bent
    /// where the peak stands above it, strictly between the wheels.
    chord: T,
    /// m and m/s, the faded length the bend adds, and its rate.
    piece: T,
    growth: T,
    /// 1, the added length's change with the front anchor's place and height, and the rear's
    /// (whose place the peak moves with).
    ahead: (T, T),
    behind: (T, T),
}

/// [`SpanBend`] of the span from the anchor `ahead` to the anchor `behind` (each: place along the
/// path, height, vertical speed) over the peak `peak` (place and height, each with its change per
/// metre of the rear end's travel), faded in by `w` (with its change `dw` per metre of the peak's
/// rise and the rise's `d_rise` per metre of travel), the track moving along its path at `v`.
#[inline(always)]
fn span_bend<T: Lane>(
    ahead: [T; 3],
    behind: [T; 3],
    peak: [T; 4],
    (w, dw, d_rise): (T, T, T),
    v: T,
) -> SpanBend<T> {
    let ([sa, za, va], [sb, zb, vb], [u, du, z, dz]) = (ahead, behind, peak);
    let (ab_x, ab_z) = (sa - sb, za - zb);
    let chord = zb + ab_z * (u - sb) / ab_x;
    let (pa_x, pa_z) = (sa - u, za - z);
    let (pb_x, pb_z) = (sb - u, zb - z);
    let pa = (pa_x * pa_x + pa_z * pa_z).sqrt();
    let pb = (pb_x * pb_x + pb_z * pb_z).sqrt();
    let ab = (ab_x * ab_x + ab_z * ab_z).sqrt();
    let (inv_pa, inv_pb, inv_ab) = (pa.recip(), pb.recip(), ab.recip());
    let (ahat_x, ahat_z, bhat_x, bhat_z) = (pa_x * inv_pa, pa_z * inv_pa, pb_x * inv_pb, pb_z * inv_pb);
    let (da_x, da_z) = (ahat_x - ab_x * inv_ab, ahat_z - ab_z * inv_ab);
    // the peak moves with the rear end: ∂ΔL/∂P = −(â + b̂)
    let peak_moving = (ahat_x + bhat_x) * du + (ahat_z + bhat_z) * dz;
    let (db_x, db_z) = (bhat_x + ab_x * inv_ab - peak_moving, bhat_z + ab_z * inv_ab);
    // faded in over a peak barely above the ground's chord, which the pads' give decides
    let piece = pa + pb - ab;
    let (da_x, da_z) = (w * da_x, w * da_z);
    let (db_x, db_z) = (w * db_x + piece * dw * d_rise, w * db_z);
    SpanBend {
        chord,
        piece: w * piece,
        growth: (da_x + db_x) * v + da_z * va + db_z * vb,
        ahead: (da_x, da_z),
        behind: (db_x, db_z),
    }
}

impl GroundRun {
    /// The spans between neighbouring road wheels `wheels` (each: its side, 0 left or 1 right, its
    /// rolling radius, and its hull-frame x at rest; each side's front to rear), over the pin lines
    /// `pin_lines` (left, right), shoes of thickness `shoe_thickness` and pitch `shoe_pitch`, the
    /// bends counting in full over peaks `full_rise` (m, positive) above the ground's chord.
    pub fn new(
        wheels: &[(usize, f64, f64)],
        pin_lines: [&terrain::RollingEnvelope; 2],
        (shoe_thickness, shoe_pitch): (f64, f64),
        full_rise: f64,
    ) -> Self {
        assert!(wheels.len() <= MAX_WHEELS);
        let margin = 0.5 * shoe_pitch;
        let mut run = GroundRun {
            span_behind: [None; MAX_WHEELS],
            side: [0; MAX_WHEELS],
            left: [0.0; MAX_WHEELS],
            right: [0.0; MAX_WHEELS],
            tables: Vec::new(),
            entries: Arc::default(),
            entries_base: [0.0; MAX_WHEELS],
            rolling_radius: [0.0; MAX_WHEELS],
            half_shoe: 0.5 * shoe_thickness,
            inv_full_rise: 1.0 / full_rise,
            grids: GridLanes::at_zero(0.0),
            count: wheels.len(),
        };
        // each wheel's span behind the one ahead of it on its side, as an index into the distinct
        // spans (side, length), whose tables are built end to end into one array reserved at once
        let mut spans: Vec<(usize, f64)> = Vec::new();
        for (i, &(side, radius, x)) in wheels.iter().enumerate() {
            run.side[i] = side;
            (run.left[i], run.right[i]) = if side == 0 { (1.0, 0.0) } else { (0.0, 1.0) };
            run.rolling_radius[i] = radius;
            let Some(&(ahead_side, _, ahead_x)) = i.checked_sub(1).map(|k| &wheels[k]) else { continue };
            let span = ahead_x - x;
            if ahead_side != side || span <= 2.0 * margin {
                continue;
            }
            let k = spans.iter().position(|&made| made == (side, span)).unwrap_or_else(|| {
                spans.push((side, span));
                spans.len() - 1
            });
            run.span_behind[i] = Some(k);
        }
        let mut entries = Vec::with_capacity(
            1 + spans.iter().map(|&(side, _)| pin_lines[side].grid().last as usize).sum::<usize>(),
        );
        entries.push(terrain::SpanPeaks::NONE);
        for &(side, span) in &spans {
            let base = entries.len();
            let grid = terrain::SpanPeaks::append(pin_lines[side], span, margin, &mut entries);
            run.tables.push((grid, base));
        }
        // the lanes find entries as i32; a course's samples are bounded well below
        assert!(entries.len() <= i32::MAX as usize, "too many span peaks for the lanes");
        run.entries = Arc::new(entries);
        for (i, k) in run.span_behind.into_iter().enumerate() {
            if let Some(k) = k {
                run.grids.set(i, run.tables[k].0);
                run.entries_base[i] = run.tables[k].1 as f64;
            }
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
        (end.z - self.rolling_radius[i] + end.dip + self.half_shoe, end.vz + end.dip_slope * v)
    }

    /// The law a span at a time, the track moving along its path at `v` (m/s) with the wheels where
    /// `ends` says (the model's wheel order).
    pub fn bends(&self, ends: &[SpanEnd], v: f64) -> Bends {
        let mut out =
            Bends { stretch: [(0.0, 0.0); 2], per_height: [0.0; MAX_WHEELS], per_travel: [0.0; MAX_WHEELS] };
        for i in 1..self.count {
            let Some(k) = self.span_behind[i] else { continue };
            let (behind, ahead) = (&ends[i], &ends[i - 1]);
            let (grid, base) = self.tables[k];
            let entries = &self.entries[base..base + grid.last as usize];
            let [u, du, z, dz, rise, d_rise] = terrain::SpanPeaks::peak_in(grid, entries, behind.s);
            let (zb, vb) = self.anchor(i, behind, v);
            let (za, va) = self.anchor(i - 1, ahead, v);
            let (w, dw) = smooth_step(rise * self.inv_full_rise, self.inv_full_rise);
            let bend = span_bend([ahead.s, za, va], [behind.s, zb, vb], [u, du, z, dz], (w, dw, d_rise), v);
            // a table entry without a peak is −∞ high: below every chord
            if !(u > behind.s && u < ahead.s && bend.chord < z) {
                continue;
            }
            let ((da_x, da_z), (db_x, db_z)) = (bend.ahead, bend.behind);
            let side = self.side[i];
            out.stretch[side].0 += bend.piece;
            out.stretch[side].1 += bend.growth;
            // the anchor rides on its wheel: along the path it rises with the dip's slope
            out.per_height[i - 1] += da_z;
            out.per_height[i] += db_z;
            out.per_travel[i - 1] += da_x + da_z * ahead.dip_slope;
            out.per_travel[i] += db_x + db_z * behind.dip_slope;
        }
        out
    }

    /// m, what the bends add to each side's loop with the wheels where `ends` says (for the
    /// energy).
    pub fn stretch(&self, ends: &[SpanEnd]) -> [f64; 2] {
        self.bends(ends, 0.0).stretch.map(|(length, _)| length)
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
        let inv_full_rise = V::splat(token, self.inv_full_rise);
        for g in 0..groups {
            let at = g * LANES;
            let ld = |a: &[f64; MAX_WHEELS]| V::load(token, a, at);
            let dip = V::load(token, &wheels.dip[0], at);
            let dip_slope = V::load(token, &wheels.dip[1], at);
            (ld(wheels.z) - ld(&self.rolling_radius) + dip + half_shoe).store(&mut out.anchor, at + 1);
            (ld(wheels.vz) + dip_slope * v_lanes).store(&mut out.anchor_vz, at + 1);
            ld(wheels.s).store(&mut out.s, at + 1);
        }
        let (mut stretch, mut rate) = ([zero; 2], [zero; 2]);
        for g in 0..groups {
            let at = g * LANES;
            let ld = |a: &[f64; MAX_WHEELS]| V::load(token, a, at);
            let on = |a: &[f64; MAX_WHEELS + LANES]| V::load(token, a, at + 1);
            let ahead = |a: &[f64; MAX_WHEELS + LANES]| V::load(token, a, at);
            let (sb, zb, vb) = (on(&out.s), on(&out.anchor), on(&out.anchor_vz));
            let (sa, za, va) = (ahead(&out.s), ahead(&out.anchor), ahead(&out.anchor_vz));
            // each span's entry found on the lanes as `SpanPeaks::peak_in` finds it, gathered
            // wheel by wheel and interpolated on the lanes as it does; a lane without
            // a span (a padding lane too) gets none, −∞ high
            let per_metre = ld(self.grids.per_metre());
            let (x, on_entries) = self.grids.locate(token, at, ld(wheels.s));
            let (_, fraction) = x.whole_and_fraction();
            let between = on_entries.select(fraction, zero);
            // its index among all tables' entries, 0 (none) off them: x − (x − ⌊x⌋) is ⌊x⌋ exactly
            let index = on_entries.select(ld(&self.entries_base) + (x - fraction), zero);
            let (index, _) = index.whole_and_fraction();
            let entries = index.map(|i| &self.entries[i as usize]);
            // each of the place's, the height's and the rise's cubic by one transpose
            let field = |q: usize| {
                V::transpose(token, [&entries[0][q], &entries[1][q], &entries[2][q], &entries[3][q]])
            };
            let (u, du) = cubic(field(0), between, per_metre);
            let (z, dz) = cubic(field(1), between, per_metre);
            let (rise, d_rise) = cubic(field(2), between, per_metre);
            let (w, dw) = smooth_step(rise * inv_full_rise, inv_full_rise);
            let bend = span_bend([sa, za, va], [sb, zb, vb], [u, du, z, dz], (w, dw, d_rise), v_lanes);
            // a lane without a span, or a table entry without a peak (−∞ high), is masked off
            let bent = sb.lt(u).and(u.lt(sa)).and(bend.chord.lt(z));
            let ((da_x, da_z), (db_x, db_z)) = (bend.ahead, bend.behind);
            bent.select(da_z, zero).store(&mut out.ahead_per_height, at);
            bent.select(db_z, zero).store(&mut out.behind_per_height, at);
            bent.select(da_x, zero).store(&mut out.ahead_per_travel, at);
            bent.select(db_x, zero).store(&mut out.behind_per_travel, at);
            let piece = bent.select(bend.piece, zero);
            let growth = bent.select(bend.growth, zero);
            let (left, right) = (ld(&self.left).ge(half), ld(&self.right).ge(half));
            stretch[0] += left.select(piece, zero);
            stretch[1] += right.select(piece, zero);
            rate[0] += left.select(growth, zero);
            rate[1] += right.select(growth, zero);
        }
        let sum = |x: V| x.to_array().iter().sum::<f64>();
        for k in 0..2 {
            out.stretch[k] = (sum(stretch[k]), sum(rate[k]));
        }
    }

    /// The belt's lift on each wheel and its push along the path (into `pass.lift` and
    /// `pass.push`, N) at the sides' tensions `tension` (N), the wheels' joint dips' slopes
    /// `dip_slope` (1).
    #[inline(always)]
    pub fn loads<V: Lanes>(
        &self,
        token: V::Token,
        tension: [f64; 2],
        dip_slope: &[f64; MAX_WHEELS],
        pass: &mut GroundRunPass,
    ) {
        let half = V::splat(token, 0.5);
        for g in 0..self.count.div_ceil(LANES) {
            let at = g * LANES;
            let left = V::load(token, &self.left, at).ge(half);
            let t = left.select(V::splat(token, tension[0]), V::splat(token, tension[1]));
            // a wheel is the rear end of the span behind it and the front end of the one behind the
            // wheel after it
            let per_height =
                V::load(token, &pass.behind_per_height, at) + V::load(token, &pass.ahead_per_height, at + 1);
            let per_travel =
                V::load(token, &pass.behind_per_travel, at) + V::load(token, &pass.ahead_per_travel, at + 1);
            let lift = -(t * per_height);
            lift.store(&mut pass.lift, at);
            (lift * V::load(token, dip_slope, at) - t * per_travel).store(&mut pass.push, at);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use numerics::lanes::F64x4;
    use terrain::{RollingEnvelope, TrackProfile};

    /// The lanes' inputs for `ends`.
    struct LaneInputs {
        fields: [[f64; MAX_WHEELS]; 3],
        dip: [[f64; MAX_WHEELS]; 2],
    }

    impl LaneInputs {
        fn of(ends: &[SpanEnd]) -> Self {
            let (mut fields, mut dip) = ([[0.0; MAX_WHEELS]; 3], [[0.0; MAX_WHEELS]; 2]);
            for (i, e) in ends.iter().enumerate() {
                [fields[0][i], fields[1][i], fields[2][i]] = [e.s, e.z, e.vz];
                [dip[0][i], dip[1][i]] = [e.dip, e.dip_slope];
            }
            LaneInputs { fields, dip }
        }

        fn wheels(&self) -> Wheels<'_> {
            let [s, z, vz] = &self.fields;
            Wheels { s, z, vz, dip: &self.dip }
        }
    }

    /// A pass over `ends` on the portable lanes.
    fn on_lanes(run: &GroundRun, ends: &[SpanEnd], v: f64, tension: [f64; 2]) -> GroundRunPass {
        let inputs = LaneInputs::of(ends);
        let mut pass = GroundRunPass::default();
        run.pass::<F64x4>((), &inputs.wheels(), v, &mut pass);
        run.loads::<F64x4>((), tension, &inputs.dip[1], &mut pass);
        pass
    }

    fn at_rest(s: f64, z: f64) -> SpanEnd {
        SpanEnd { s, z, vz: 0.0, dip: 0.0, dip_slope: 0.0 }
    }

    /// Two wheels 0.7 m apart on level ground with a 0.1 m triangular bump's top (a sample)
    /// 0.3 m ahead of the rear one; the belt under tension T bent over it. The string statics,
    /// worked out here from the three points alone: the vertical pulls on the wheels are
    /// T·sin α_a and T·sin α_b, α the bent spans' angles from the level chord, together the
    /// bend's push T·(sin α_a + sin α_b); along the path T·(1 − cos α_a) forward on the wheel
    /// ahead and T·(1 − cos α_b) back on the one behind; the loop longer by the two sides of the
    /// triangle less its base.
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
        let run = GroundRun::new(&[(0, radius, 0.7), (0, radius, 0.0)], [&pin, &other], (shoe, pitch), 0.01);
        assert!(run.any());
        // wheels pressed 5 mm into their pads on the level ground either side of the bump's base,
        // their shoes with them
        let (s_rear, s_front, pressed) = (10.0, 10.7, 0.005);
        let ends = [at_rest(s_front, radius - pressed), at_rest(s_rear, radius - pressed)];
        let tension = 50e3;
        let pass = on_lanes(&run, &ends, 0.0, [tension, 0.0]);
        // the pins: half a shoe above the shoe's underside under each wheel, and at the peak half
        // a shoe above the bump's top (the pin line's envelope round the top's corner)
        let (rise, a, b) = (height + pressed, s_front - top, top - s_rear);
        let (la, lb) = (a.hypot(rise), b.hypot(rise));
        let close = |x: f64, y: f64, what: &str| {
            assert!((x - y).abs() < 1e-9 * y.abs().max(1.0), "{what}: {x} against {y}")
        };
        close(pass.stretch[0].0, la + lb - (a + b), "added length");
        close(pass.lift[0], tension * rise / la, "lift on the front wheel");
        close(pass.lift[1], tension * rise / lb, "lift on the rear wheel");
        close(pass.push[0], tension * (1.0 - a / la), "push on the front wheel");
        close(pass.push[1], -tension * (1.0 - b / lb), "push on the rear wheel");
        assert_eq!(pass.stretch[1], (0.0, 0.0));
        assert!(pass.lift[2..].iter().chain(&pass.push[2..]).all(|&f| f == 0.0));
        // the rate: moving forward at v shortens the front part and lengthens the rear one
        let v = 2.0;
        let pass = on_lanes(&run, &ends, v, [tension, 0.0]);
        close(pass.stretch[0].1, v * (a / la - b / lb), "rate at speed");
    }

    /// The same wheels on level ground, pressed into their pads or in the air, stand over nothing:
    /// the belt adds no length and lifts no wheel.
    #[test]
    fn on_level_ground_the_belt_meets_nothing_between_wheels() {
        let (shoe, pitch, radius) = (0.04, 0.16, 0.33);
        let flat = RollingEnvelope::new(&TrackProfile::flat(0.0, 20.0), 0.5 * shoe);
        let run = GroundRun::new(&[(0, radius, 0.7), (0, radius, 0.0)], [&flat, &flat], (shoe, pitch), 0.01);
        let heights =
            [(radius - 0.01, radius - 0.01), (radius + 0.05, radius - 0.01), (radius + 0.02, radius + 0.03)];
        for (za, zb) in heights {
            let pass = on_lanes(&run, &[at_rest(5.7, za), at_rest(5.0, zb)], 1.0, [1e5, 1e5]);
            assert_eq!(pass.stretch, [(0.0, 0.0); 2]);
            assert!(pass.lift.iter().chain(&pass.push).all(|&f| f == 0.0));
        }
    }

    /// The loads are the gradient of the length the bends add: per wheel, −T times the change of
    /// the loop's length with the wheel's height, and with its place along the path (its joint
    /// dip, and the peak of the span behind it, moving with it), by central differences of the
    /// added length on a rough line, each place a hundred-millionth of a sample past a table's
    /// sample, so that the differences straddle it: where the peak's rate stepped at a sample, the
    /// push would be neither side's.
    #[test]
    fn the_lift_and_the_push_are_the_gradient_of_the_added_length() {
        let ds = 0.01;
        let z = (0..2001)
            .map(|k| {
                let s = k as f64 * ds;
                0.05 * (1.9 * s).sin() + 0.03 * (4.7 * s).cos()
            })
            .collect();
        let line = TrackProfile::new(0.0, ds, z);
        let (shoe, pitch, radius) = (0.06, 0.15, 0.37);
        let pin = RollingEnvelope::new(&line, 0.5 * shoe);
        let wheels: Vec<_> = (0..5).map(|j| (0, radius, 1.4 - 0.7 * j as f64)).collect();
        let run = GroundRun::new(&wheels, [&pin, &pin], (shoe, pitch), 0.01);
        let dip = |s: f64| (0.004 * (41.0 * s).sin(), 0.164 * (41.0 * s).cos());
        let mut bent = 0;
        for trial in 0..40 {
            let hull_s = 3.005 + 0.37 * trial as f64;
            let ends: Vec<SpanEnd> = wheels
                .iter()
                .enumerate()
                .map(|(i, &(_, r, x))| {
                    let s = (((hull_s + x) / ds).floor() + 1e-8) * ds;
                    let ground = pin.at(s).0 - 0.5 * shoe;
                    let z = ground + r + 0.01 * ((trial * 7 + i * 3) as f64).sin();
                    let (d, d_slope) = dip(s);
                    SpanEnd { s, z, vz: 0.0, dip: d, dip_slope: d_slope }
                })
                .collect();
            let tension = 8e4;
            let pass = on_lanes(&run, &ends, 0.0, [tension, tension]);
            let eps = 1e-7;
            for i in 0..wheels.len() {
                let moved = |dz: f64, ds: f64| {
                    let mut e = ends.clone();
                    e[i].z += dz;
                    e[i].s += ds;
                    (e[i].dip, e[i].dip_slope) = dip(e[i].s);
                    run.stretch(&e)[0]
                };
                let per_height = (moved(eps, 0.0) - moved(-eps, 0.0)) / (2.0 * eps);
                let per_travel = (moved(0.0, eps) - moved(0.0, -eps)) / (2.0 * eps);
                let near = |x: f64, y: f64, what: &str| {
                    assert!(
                        (x - y).abs() < 1e-6 * tension,
                        "trial {trial}, wheel {i}: {what}: {x} against {y}"
                    )
                };
                near(pass.lift[i], -tension * per_height, "lift");
                near(pass.push[i], -tension * per_travel, "push");
                bent += usize::from(pass.lift[i] != 0.0);
            }
        }
        assert!(bent > 40, "only {bent} wheels beside a bent span");
    }

    /// The lanes give the scalar law's lengths, rates, lifts and pushes, to rounding (the lanes
    /// sum in another order), over sides of 5 + 5 and 6 + 7 wheels on rough lines, the wheels
    /// pressed into their pads and in the air, dipping into shoe joints, at speed; and on every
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
            let run = GroundRun::new(&wheels, [&pins[0], &pins[1]], (shoe, pitch), 0.01);
            let mut bent_spans = 0;
            // the last trials put the wheels partly or wholly off either end of the 40 m lines
            let off_the_ends = [-9.0, -0.3, 1.2, 2.6, 37.9, 39.4, 40.8, 50.0];
            for trial in 0..60 + off_the_ends.len() {
                let wobble = |i: usize, k: f64| ((trial * 31 + i * 17) as f64 * k).sin();
                let hull_s =
                    off_the_ends.get(trial.wrapping_sub(60)).copied().unwrap_or(5.0 + 0.173 * trial as f64);
                let ends: Vec<SpanEnd> = wheels
                    .iter()
                    .enumerate()
                    .map(|(i, &(side, r, x))| {
                        let s = hull_s + x + 0.01 * wobble(i, 0.3);
                        let ground = pins[side].at(s).0 - 0.5 * shoe;
                        // pressed up to 1 cm into the pad, or up to 2 cm in the air, dipping
                        // into a shoe joint by up to 3 mm
                        let z = ground + r + 0.015 * wobble(i, 1.9) - 0.005;
                        let (dip, dip_slope) = (0.0015 * (1.0 + wobble(i, 2.3)), 0.06 * wobble(i, 1.3));
                        SpanEnd { s, z, vz: 0.3 * wobble(i, 0.7), dip, dip_slope }
                    })
                    .collect();
                let (v, tension) = (4.0, [1.2e5, 0.9e5]);
                let bends = run.bends(&ends, v);
                let pass = on_lanes(&run, &ends, v, tension);
                let close = |x: f64, y: f64, what: &str| {
                    assert!(
                        (x - y).abs() <= 1e-12 * y.abs().max(1.0),
                        "{nl}+{nr}, trial {trial}: {what}: {x} against {y}"
                    )
                };
                for k in 0..2 {
                    close(pass.stretch[k].0, bends.stretch[k].0, "added length");
                    close(pass.stretch[k].1, bends.stretch[k].1, "its rate");
                }
                for i in 0..nl + nr {
                    let t = tension[wheels[i].0];
                    close(pass.lift[i], -t * bends.per_height[i], "lift");
                    close(pass.push[i], -t * bends.per_travel[i], "push along the path");
                    bent_spans += usize::from(bends.per_height[i] != 0.0);
                }
                #[cfg(target_arch = "x86_64")]
                {
                    use numerics::lanes::{Avx, Avx4, Sse2x2};
                    let inputs = LaneInputs::of(&ends);
                    let wheels = inputs.wheels();
                    let mut sse = GroundRunPass::default();
                    run.pass::<Sse2x2>((), &wheels, v, &mut sse);
                    run.loads::<Sse2x2>((), tension, &inputs.dip[1], &mut sse);
                    assert_eq!(sse, pass);
                    if let Some(token) = Avx::detect() {
                        // SAFETY: the token shows the processor has AVX
                        let avx = unsafe { pass_avx(&run, token, &wheels, v, tension) };
                        assert_eq!(avx, pass);
                    }
                    #[target_feature(enable = "avx")]
                    unsafe fn pass_avx(
                        run: &GroundRun,
                        token: Avx,
                        wheels: &Wheels,
                        v: f64,
                        tension: [f64; 2],
                    ) -> GroundRunPass {
                        let mut pass = GroundRunPass::default();
                        run.pass::<Avx4>(token, wheels, v, &mut pass);
                        run.loads::<Avx4>(token, tension, &wheels.dip[1], &mut pass);
                        pass
                    }
                }
            }
            assert!(bent_spans > 50, "{nl}+{nr}: only {bent_spans} wheels beside a bent span");
        }
    }
}
