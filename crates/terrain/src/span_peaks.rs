//! The highest point of the ground under a string stretched between two points of it: where a
//! track's span between two road wheels meets the ground.
//!
//! A track's ground run is a string under tension between the shoes its road wheels hold to the
//! ground. Where the ground between two wheels stands above the straight line from one wheel's
//! shoe to the other's (a bump, a hump, a kerb between them), the taut track cannot pass through
//! it and is bent over it. [`SpanPeaks`] precomputes, for a span of one length whose rear end
//! stands at each sample of a line, the point of the line standing farthest above that chord,
//! what stands next to either end faded out:
//!
//! ```text
//! r(s, u) = {z(u) − [z(s) + (z(s + d) − z(s))·(u − s)/d]}·F(u − s)·F(s + d − u)
//! P(s) = argmax over s + m ≤ u ≤ s + d − m of r(s, u)
//! ```
//!
//! with d the span's length, m the margin next to either end held by the wheel there (half a shoe:
//! the shoe under a wheel is one rigid link) and F rising smoothly (3t² − 2t³) from 0 at m to 1 at
//! 2m, so that a point reaching the margin has faded out before it leaves. The line is the shoes'
//! pin line on the ground (the ground's rolling envelope for half a shoe's thickness), so a string
//! lying on level ground touches it everywhere and stands above nothing. Where nothing stands above
//! the chord the entry is empty (its height −∞), so one comparison rejects it; each entry keeps its
//! faded rise r. Between two samples the peak moves from one sample's to the next one's on a
//! monotone cubic (Hermite, with the samples' slopes the harmonic mean of the differences either
//! side, 0 where they differ in sign: Fritsch and Butland, SIAM J. Sci. Stat. Comput. 5, 1984), so
//! that its place and height change with the span's place with a rate that never steps: the bend
//! over it, and the push the bend gives the rear wheel with it, are then continuous. A peak held
//! at a corner and stepping to the neighbouring sample of the pin line has both slopes 0, for the
//! place and the height alike, so it moves on the straight line between the two; one passing
//! along a crest from sample to sample follows a cubic through the line's points, within the
//! chord's sag of the line. The faded rise moves on such a cubic too (the
//! bend is faded in by it, so its rate is in the push). The look-up gives the rates. Next to an
//! empty entry the other's peak stands still while its rise goes to 0 at the empty one, and the
//! line's first and last samples are empty (off the line there is nothing), so the rise never
//! steps.
//!
//! One point stands for the whole ground under the span: over two bumps between the same wheels
//! the string's length and pull are those over the higher one alone.

use numerics::lanes::Lane;

use crate::envelope::RollingEnvelope;
use crate::profile::CellGrid;

/// One [`SpanPeaks`] entry, for the rear end between a sample and the next: the peak's place along
/// the line, its height and its faded rise above the chord, each as the coefficients of a cubic in
/// how far the end is between the two (1, from 0 at the sample before; see [`cubic`]).
pub type PeakEntry = [[f64; 4]; 3];

/// The value of the cubic `c` (c₀ + c₁t + c₂t² + c₃t³) at `t`, and its rate with the span's place
/// (its rate with t times `per_metre`), on one value or on lanes: the one statement [`SpanPeaks::at`]
/// and the lanes both take.
#[inline(always)]
pub fn cubic<T: Lane>([c0, c1, c2, c3]: [T; 4], t: T, per_metre: T) -> (T, T) {
    // Horner's steps, whose rates with t follow them: (c₀ + t·b)' = b + t·b', b = c₁ + t·a,
    // b' = a + t·c₃
    let a = c2 + t * c3;
    let b = c1 + t * a;
    (c0 + t * b, (b + t * (a + t * c3)) * per_metre)
}

/// The Hermite cubic from `a` to `b` over one interval with slopes `ma` and `mb` (per interval) at
/// its ends, as [`cubic`]'s coefficients.
fn hermite(a: f64, b: f64, ma: f64, mb: f64) -> [f64; 4] {
    let rise = b - a;
    [a, ma, 3.0 * rise - 2.0 * ma - mb, ma + mb - 2.0 * rise]
}

/// The slope at a sample between differences `before` and `after` (per interval) that keeps a
/// Hermite cubic within the samples on either side (Fritsch and Butland): their harmonic mean, 0
/// where they differ in sign or one is 0.
fn monotone_slope(before: f64, after: f64) -> f64 {
    if before * after > 0.0 {
        2.0 * before * after / (before + after)
    } else {
        0.0
    }
}

/// m, how far above the chord a sample must stand to count: far below anything a track feels,
/// far above the rounding of a chord along a sloping line.
const NOT_ABOVE: f64 = 1e-9;

/// The samples strictly inside a span, the margin off either end, whose rear end stands on a
/// sample of height `z_rear` with the chord rising `per_metre` to the front end: their heights
/// `under`, their offsets from the rear end (m) and their fades.
struct Rises<'a> {
    under: &'a [f64],
    offset: &'a [f64],
    weight: &'a [f64],
    z_rear: f64,
    per_metre: f64,
}

impl Rises<'_> {
    /// Sample `i`'s faded rise above the chord.
    #[inline(always)]
    fn at(&self, i: usize) -> f64 {
        (self.under[i] - (self.z_rear + self.per_metre * self.offset[i])) * self.weight[i]
    }

    /// The first sample whose rise is highest and above [`NOT_ABOVE`], and that rise, or none:
    /// what a scan keeping the first strictly higher rise finds. Four samples at a time on
    /// [`numerics::lanes`] (AVX where the processor has it), every lane the scalar law's
    /// operations, so that their comparisons do not wait on one another; of equal rises the
    /// first sample wins, in each lane and among the four.
    fn first_highest(&self) -> Option<(usize, f64)> {
        numerics::lanes::LaneBackend::fastest().run(self)
    }

    /// [`Self::first_highest`] on the lanes `L`, the samples past the last four one by one.
    #[inline(always)]
    fn first_highest_on<L: numerics::lanes::Lanes>(&self, token: L::Token) -> Option<(usize, f64)> {
        use numerics::lanes::{LaneMask, LANES};
        let n = self.under.len();
        let whole = n - n % LANES;
        let (z_rear, per_metre) = (L::splat(token, self.z_rear), L::splat(token, self.per_metre));
        let (mut highest, mut highest_at) = (L::splat(token, NOT_ABOVE), L::splat(token, -1.0));
        let mut at = L::from_array(token, [0.0, 1.0, 2.0, 3.0]);
        for i in (0..whole).step_by(LANES) {
            let chord = z_rear + per_metre * L::load(token, self.offset, i);
            let rise = (L::load(token, self.under, i) - chord) * L::load(token, self.weight, i);
            let higher = highest.lt(rise);
            highest = higher.select(rise, highest);
            highest_at = higher.select(at, highest_at);
            at = at + LANES as f64;
        }
        let (highest, highest_at) = (highest.to_array(), highest_at.to_array());
        let mut best = numerics::lanes::first_highest_lane(highest, highest_at)
            .map(|lane| (highest_at[lane] as usize, highest[lane]));
        for i in whole..n {
            let v = self.at(i);
            if v > best.map_or(NOT_ABOVE, |(_, kept)| kept) {
                best = Some((i, v));
            }
        }
        best
    }
}

impl numerics::lanes::LaneWork for &Rises<'_> {
    type Output = Option<(usize, f64)>;
    #[inline(always)]
    fn run<L: numerics::lanes::Lanes>(self, token: L::Token) -> Self::Output {
        self.first_highest_on::<L>(token)
    }
}

/// Per sample of a line, the peak under a span of one length whose rear end stands there.
#[derive(Debug, Clone, PartialEq)]
pub struct SpanPeaks {
    s0: f64,
    inv_ds: f64,
    /// Per sample, for the rear end between it and the next sample ([`PeakEntry`]): the peak's
    /// place along the line, its height (−∞ where none) and how far it stands above the chord,
    /// faded next to the ends (0 where none).
    intervals: Vec<PeakEntry>,
}

impl SpanPeaks {
    /// An entry without a peak (its height −∞).
    pub const NONE: PeakEntry = [[0.0; 4], [f64::NEG_INFINITY, 0.0, 0.0, 0.0], [0.0; 4]];

    /// The peaks of `line` (a pin line, on its own samples) under spans `span` long (m, positive)
    /// with `margin` (m, under half the span) held at each end.
    pub fn new(line: &RollingEnvelope, span: f64, margin: f64) -> Self {
        let mut intervals = Vec::new();
        let CellGrid { s0, inv_ds, .. } = Self::append(line, span, margin, &mut intervals);
        SpanPeaks { s0, inv_ds, intervals }
    }

    /// [`Self::new`]'s entries, appended to `out` (for tables kept end to end), and the grid they
    /// lie on from where they start there.
    pub fn append(line: &RollingEnvelope, span: f64, margin: f64, out: &mut Vec<PeakEntry>) -> CellGrid {
        assert!(span.is_finite() && span > 0.0, "span must be positive");
        assert!(margin >= 0.0 && 2.0 * margin < span, "margin must be under half the span");
        let grid = line.grid();
        let ds = line.spacing();
        let s0 = grid.s0;
        let nodes = grid.last as usize + 1;
        let height: Vec<f64> = (0..nodes).map(|k| line.at(s0 + k as f64 * ds).0).collect();
        // the samples strictly inside the span, the margin off either end
        let first = (margin / ds).floor() as usize + 1;
        let reach = ((span - margin) / ds).ceil() as usize;
        // faded in from the margin to twice it off either end (the shoe under a wheel takes what
        // stands next to it), by the samples' offset from the rear end
        let fade = |d: f64| {
            if margin == 0.0 {
                return 1.0;
            }
            numerics::smooth_step::smooth_step((d - margin) / margin, 0.0).0
        };
        let weight: Vec<f64> = (0..reach.max(first))
            .map(|offset| {
                let d = offset as f64 * ds;
                let inside = offset >= first && d >= margin && d <= span - margin;
                if inside {
                    fade(d) * fade(span - d)
                } else {
                    0.0
                }
            })
            .collect();
        let offset: Vec<f64> = (0..weight.len()).map(|offset| offset as f64 * ds).collect();
        let mut peaks: Vec<(f64, f64, f64)> = (0..nodes)
            .map(|k| {
                let s = s0 + k as f64 * ds;
                let (z_rear, z_front) = (height[k], line.at(s + span).0);
                let per_metre = (z_front - z_rear) / span;
                let end = nodes.min(k + weight.len());
                let under = &height[(k + first).min(end)..end];
                let (offset, weight) =
                    (&offset[first..first + under.len()], &weight[first..first + under.len()]);
                match (Rises { under, offset, weight, z_rear, per_metre }).first_highest() {
                    Some((i, rise)) => (s + offset[i], under[i], rise),
                    None => (s, f64::NEG_INFINITY, 0.0),
                }
            })
            .collect();
        // off the line there is no peak, so none at its first and last samples either: a span
        // coming onto the line fades its peak in
        let empty = |s: f64| (s, f64::NEG_INFINITY, 0.0);
        if let Some(first) = peaks.first_mut() {
            *first = empty(s0);
        }
        if let Some(last) = peaks.last_mut() {
            *last = empty(s0 + (nodes - 1) as f64 * ds);
        }
        // next to a sample without a peak, the other's stands still while its rise goes to 0 at
        // the empty one: each interval's place, height and rise at its two ends
        let ends = |k: usize| -> Option<[(f64, f64); 3]> {
            let ((u0, z0, r0), (u1, z1, r1)) = (peaks[k], peaks[k + 1]);
            match (z0 == f64::NEG_INFINITY, z1 == f64::NEG_INFINITY) {
                (false, false) => Some([(u0, u1), (z0, z1), (r0, r1)]),
                (false, true) => Some([(u0, u0), (z0, z0), (r0, 0.0)]),
                (true, false) => Some([(u1, u1), (z1, z1), (0.0, r1)]),
                (true, true) => None,
            }
        };
        // the place's, the height's and the rise's slope at the sample between two intervals,
        // shared by both where they meet there (not across an empty sample between two peaks,
        // where the rise is 0 and the peak moves from one to the other at once)
        let slope = |before: Option<[(f64, f64); 3]>, after: Option<[(f64, f64); 3]>| -> [f64; 3] {
            let (Some(before), Some(after)) = (before, after) else { return [0.0; 3] };
            std::array::from_fn(|q| {
                let ((a0, a1), (b0, b1)) = (before[q], after[q]);
                if a1 == b0 {
                    monotone_slope(a1 - a0, b1 - b0)
                } else {
                    0.0
                }
            })
        };
        let count = nodes - 1;
        out.reserve(count);
        let start = out.len();
        let (mut this, mut slope_before) = (if count > 0 { ends(0) } else { None }, [0.0; 3]);
        for k in 0..count {
            let next = if k + 1 < count { ends(k + 1) } else { None };
            let slope_after = slope(this, next);
            out.push(match this {
                Some([(u0, u1), (z0, z1), (r0, r1)]) => [
                    hermite(u0, u1, slope_before[0], slope_after[0]),
                    hermite(z0, z1, slope_before[1], slope_after[1]),
                    hermite(r0, r1, slope_before[2], slope_after[2]),
                ],
                None => Self::NONE,
            });
            (this, slope_before) = (next, slope_after);
        }
        CellGrid { s0, inv_ds: 1.0 / ds, last: (out.len() - start) as f64 }
    }

    /// The peak under the span whose rear end stands at `s`, between the peaks of the samples
    /// either side: its place along the line, its height (m; −∞ where none) and how far it stands
    /// above the chord (m), each followed by its rate with `s` (1). Next to a sample without a
    /// peak, the other's peak stands still while its rise goes to 0 at the empty sample, so the
    /// rise never steps; none between two empty samples, and off the line's samples.
    #[inline(always)]
    pub fn at(&self, s: f64) -> [f64; 6] {
        Self::peak_in(self.grid(), &self.intervals, s)
    }

    /// [`Self::at`] on a table's entries `entries` (what [`Self::append`] appended) on their grid
    /// `grid`.
    #[inline(always)]
    pub fn peak_in(grid: CellGrid, entries: &[PeakEntry], s: f64) -> [f64; 6] {
        let ([place, height, rise], t) = Self::entry_in(grid, entries, s);
        let g = grid.inv_ds;
        let (u, du) = cubic(*place, t, g);
        let (z, dz) = cubic(*height, t, g);
        let (r, dr) = cubic(*rise, t, g);
        [u, du, z, dz, r, dr]
    }

    /// The entry of the samples either side of `s` among `entries` on their grid `grid` (an
    /// entry without a peak off the line's samples), and how far `s` is between them (1, from 0
    /// at the one before).
    #[inline(always)]
    fn entry_in(grid: CellGrid, entries: &[PeakEntry], s: f64) -> (&PeakEntry, f64) {
        let x = grid.cell_coordinate(s);
        // through u32, whose saturating conversion is a clamp (NaN to 0)
        let k = x as u32 as usize;
        match entries.get(k) {
            Some(entry) if x >= 0.0 => (entry, x - k as f64),
            _ => (&Self::NONE, 0.0),
        }
    }

    /// Where a span's rear end falls among the entries: entry `⌊u⌋` at cell coordinate `u`, for
    /// `0 ≤ u < last` (elsewhere [`Self::NONE`]), as [`Self::peak_in`] finds it.
    #[inline]
    pub fn grid(&self) -> CellGrid {
        CellGrid { s0: self.s0, inv_ds: self.inv_ds, last: self.intervals.len() as f64 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::TrackProfile;

    fn line(z: impl Fn(f64) -> f64, length: f64, ds: f64) -> RollingEnvelope {
        let n = (length / ds).round() as usize + 1;
        let samples = (0..n).map(|k| z(k as f64 * ds)).collect();
        RollingEnvelope::new(&TrackProfile::new(0.0, ds, samples), 1e-3)
    }

    /// The rises' first highest on every lane backend is what one scan keeping the first strictly
    /// higher rise finds, to the bit, at every length (whole groups of four and remainders), with
    /// ties, NaN, values at or below the threshold, and a sloping chord with fades.
    #[test]
    fn the_rises_first_highest_is_the_scans() {
        let scan = |rises: &Rises| {
            let mut best = None;
            let mut highest = NOT_ABOVE;
            for i in 0..rises.under.len() {
                let v = rises.at(i);
                if v > highest {
                    (highest, best) = (v, Some((i, v)));
                }
            }
            best
        };
        let bits = |found: Option<(usize, f64)>| found.map(|(i, v)| (i, v.to_bits()));
        let pool = [f64::NAN, NOT_ABOVE, 0.0, -1.0, 0.5, 0.5, 2.0, 2.0, 3.0, f64::INFINITY];
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0x2545_f491_4f6c_dd1du64);
        let mut next = || rand::Rng::random::<u64>(&mut rng);
        for len in 0..40 {
            for case in 0..200 {
                let under: Vec<f64> = (0..len).map(|_| pool[(next() % pool.len() as u64) as usize]).collect();
                let offset: Vec<f64> = (0..len).map(|i| i as f64 * 0.05).collect();
                let (weight, z_rear, per_metre): (Vec<f64>, f64, f64) = if case % 2 == 0 {
                    (vec![1.0; len], 0.0, 0.0)
                } else {
                    ((0..len).map(|i| (i as f64 / len as f64).min(1.0)).collect(), 0.25, -0.3)
                };
                let rises = Rises { under: &under, offset: &offset, weight: &weight, z_rear, per_metre };
                let expected = bits(scan(&rises));
                assert_eq!(bits(rises.first_highest()), expected, "{under:?}");
                for lanes in numerics::lanes::LaneBackend::all() {
                    assert_eq!(bits(lanes.run(&rises)), expected, "{lanes:?}: {under:?}");
                }
            }
        }
    }

    /// On level ground, and on a constant slope, a chord lies on the line: no peak anywhere.
    #[test]
    fn a_straight_line_has_no_peak() {
        for slope in [0.0, 0.05, -0.2] {
            let peaks = SpanPeaks::new(&line(|s| slope * s, 20.0, 0.05), 0.7, 0.08);
            for k in 0..300 {
                let z = peaks.at(1.0 + 0.05 * k as f64)[2];
                assert_eq!(z, f64::NEG_INFINITY, "slope {slope}: a peak at sample {k}");
            }
        }
    }

    /// A triangular bump of height 0.1 m with its top at s = 10 m: under a 0.7 m span whose rear
    /// end stands 0.3 m behind the top, the peak is the top itself (the chord lies on the flat
    /// ground either side of the bump's 0.2 m base, and the top is the only sample that high);
    /// a span that does not reach past the margins of the top has none.
    #[test]
    fn the_peak_under_a_span_is_the_bumps_top() {
        let bump = |s: f64| (0.1 - 0.5 * (s - 10.0).abs()).max(0.0);
        let peaks = SpanPeaks::new(&line(bump, 20.0, 0.05), 0.7, 0.08);
        // between samples, and the samples either side agree
        let [u, du, z, dz, ..] = peaks.at(9.72);
        assert!((u - 10.0).abs() < 1e-9, "peak at {u}");
        // the pin line of a 1 mm circle stands 1 mm above the bump's top
        assert!((z - 0.101).abs() < 1e-6, "peak height {z}");
        assert!(du.abs() < 1e-6 && dz.abs() < 1e-6, "the peak moves at {du}, {dz}");
        // the span from the top to 0.7 m on: the far flank falls away below the chord
        assert_eq!(peaks.at(10.01)[2], f64::NEG_INFINITY);
        // the span from 10.5, past the bump
        assert_eq!(peaks.at(10.5)[2], f64::NEG_INFINITY);
    }

    /// Off the samples, and at NaN, the look-up finds nothing.
    #[test]
    fn off_the_line_there_is_no_peak() {
        let peaks = SpanPeaks::new(&line(|s| (s * 3.0).sin() * 0.05, 10.0, 0.05), 0.7, 0.08);
        for s in [-100.0, 1e9, 10.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(peaks.at(s)[2], f64::NEG_INFINITY, "at {s}");
        }
    }

    /// Between two samples the peak moves from one sample's peak to the next one's: at a sample
    /// it is that sample's, between two it stays between theirs (a monotone cubic does not
    /// overshoot), on a smooth bump's cap, where the two are neighbouring points of the line, it
    /// stays on the line to within its chord's sag between two samples, its rates are the change
    /// of its place and height (central differences), and they never step across a sample, nor
    /// does the rise.
    #[test]
    fn between_samples_the_peak_moves_from_one_samples_to_the_next() {
        let ds = 0.05;
        let cap = |s: f64| 0.2 * (1.0 - ((s - 10.0) / 0.6).powi(2)).max(0.0);
        let pin = line(cap, 20.0, ds);
        let peaks = SpanPeaks::new(&pin, 1.0, 0.08);
        let (mut moved, mut checked) = (0, 0);
        for k in 180..200 {
            let s = k as f64 * ds;
            let [u0, _, z0, ..] = peaks.at(s);
            let [u1, _, z1, ..] = peaks.at(s + ds);
            if z0 == f64::NEG_INFINITY || z1 == f64::NEG_INFINITY {
                continue;
            }
            assert!((u1 - u0).abs() <= ds + 1e-12, "the peak jumped from {u0} to {u1}");
            moved += usize::from(u1 != u0);
            for t in [0.1, 0.25, 0.5, 0.8] {
                let [u, du, z, dz, ..] = peaks.at(s + t * ds);
                let within = |x: f64, a: f64, b: f64| x >= a.min(b) - 1e-12 && x <= a.max(b) + 1e-12;
                assert!(within(u, u0, u1) && within(z, z0, z1), "at sample {k} + {t}: ({u}, {z})");
                // on the pin line, to within the sag of its chord between two samples
                // (ds²/8 times the cap's curvature 2·0.2/0.6², and 1 % for the pin line's)
                let off = z - pin.at(u).0;
                assert!(
                    off.abs() < 1.01 * ds * ds / 8.0 * 0.4 / 0.36,
                    "at sample {k} + {t}: {off} off the line"
                );
                let h = 1e-6 * ds;
                let [u_ahead, _, z_ahead, ..] = peaks.at(s + t * ds + h);
                let [u_behind, _, z_behind, ..] = peaks.at(s + t * ds - h);
                let close = |x: f64, y: f64| (x - y).abs() < 1e-5;
                assert!(
                    close(du, (u_ahead - u_behind) / (2.0 * h))
                        && close(dz, (z_ahead - z_behind) / (2.0 * h)),
                    "rates at sample {k} + {t}: {du}, {dz}"
                );
                checked += 1;
            }
        }
        assert!(moved > 5 && checked > 40, "the peak moved at only {moved} samples, {checked} checked");
        // across every sample, into and out of the stretch with peaks, the rates and the rise do
        // not step
        let mut rising = 0;
        for k in 150..250 {
            let s = k as f64 * ds;
            let (before, after) = (peaks.at(s - 1e-9), peaks.at(s + 1e-9));
            for (j, what) in [(1, "the place's rate"), (3, "the height's rate"), (4, "the rise")] {
                let (x, y) = (before[j], after[j]);
                assert!((x - y).abs() < 1e-6, "{what} steps at sample {k}: {x} to {y}");
            }
            rising += usize::from(before[4] > 0.0);
        }
        assert!(rising > 10, "a peak under only {rising} samples");
    }

    /// On a line falling away from its start ever more steeply (every chord from its first sample
    /// has ground above it), a span coming onto the line finds its peak rising from nothing at the
    /// line's first sample, not standing at its full height: from off the line onto it the rise
    /// never steps.
    #[test]
    fn a_span_coming_onto_the_line_fades_its_peak_in() {
        let ds = 0.05;
        let cap = |s: f64| -0.5 * s * s;
        let peaks = SpanPeaks::new(&line(cap, 20.0, ds), 0.7, 0.08);
        let rises: Vec<f64> = (0..30_000).map(|k| peaks.at(-1.0 + k as f64 * 1e-4)[4]).collect();
        assert_eq!(rises[0], 0.0);
        let highest = rises.iter().cloned().fold(0.0, f64::max);
        assert!(highest > 1e-4, "no peak under the cap: {highest}");
        for (k, pair) in rises.windows(2).enumerate() {
            assert!(
                (pair[1] - pair[0]).abs() < 0.01 * highest,
                "the rise steps at s = {}",
                -1.0 + k as f64 * 1e-4
            );
        }
    }
}
