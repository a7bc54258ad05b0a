//! The path of a wheel's centre rolling over a track line: the rolling-circle envelope.
//!
//! A road wheel of radius r on a track of shoe thickness h touches the ground through the shoe, so
//! its centre rides on the envelope of the track line traced by a circle of radius R = r + h:
//!
//! ```text
//! e(s) = max over |u| ≤ R of  z(s + u) + √(R² − u²)
//! ```
//!
//! the lowest height at which a circle centred above s clears the ground. Unlike a mean over a
//! footprint, it climbs the whole height of an obstacle, starting as soon as the circle's rim meets
//! the obstacle's edge: a wheel of radius 0.305 m meets a 0.2 m half-round 0.43 m ahead of its
//! crest, and a step as a quarter circle about its corner.
//!
//! [`RollingEnvelope`] precomputes e and its slope at every sample of the line (exactly: on the
//! linear pieces between samples and kinks by the closed-form maximum of a line plus a circle, on
//! the curved features — half-rounds, washboards — by golden-section search on their closed form,
//! so obstacles given as [`crate::Feature`]s are exact, not their samples), and answers a look-up
//! by the cubic Hermite interpolant of those values and slopes: one cell, four coefficients, the
//! same cost as a point look-up. Its slope is the derivative of what it returns, so a contact
//! force `k·(e(s) − z_c)` along the normal `(−e′, 1)` is the gradient of `½k(e − z_c)²`:
//! conservative.

use numerics::lanes::Lane;

use crate::profile::{CellGrid, TrackProfile};

/// 1, the largest envelope slope kept (≈ 84°): a wheel pressed against a wall steeper than that
/// (a step higher than its radius) is held back by the slope's limit instead of an infinite one.
const MAX_SLOPE: f64 = 10.0;

/// Golden-section iterations on a curved piece: the bracket shrinks to 0.618⁶⁰ ≈ 3·10⁻¹³ of it.
const GOLDEN_ITERATIONS: usize = 60;

/// The rolling-circle envelope of one track line for one radius, precomputed (see the module
/// docs). Beyond its cells the line is flat (the profile continues flat), and so is the envelope.
#[derive(Debug, Clone, PartialEq)]
pub struct RollingEnvelope {
    s0: f64,
    ds: f64,
    inv_ds: f64,
    /// Number of cells, as a float for the range test.
    last: f64,
    /// Per cell (a, b, c, d): the centre height `a + b·f + c·f² + d·f³` at fraction f of the cell.
    cells: Vec<[f64; 4]>,
    /// m, the rolling radius.
    radius: f64,
    /// m, the centre height before and after the cells.
    flat_before: f64,
    flat_after: f64,
}

impl RollingEnvelope {
    /// The envelope of `track` for a circle of `radius` (m, positive), on the track's own grid
    /// extended by the radius at both ends.
    pub fn new(track: &TrackProfile, radius: f64) -> Self {
        assert!(radius.is_finite() && radius > 0.0, "rolling radius must be positive");
        let ground = Ground::new(track);
        let ds = track.spacing();
        let margin = (radius / ds).ceil() as usize + 1;
        let s0 = track.start() - margin as f64 * ds;
        let nodes = track.samples().len() + 2 * margin;
        let pieces = Pieces::new(track, radius);
        let mut scratch = Vec::new();
        let values: Vec<(f64, f64)> =
            (0..nodes).map(|k| ground.envelope(s0 + k as f64 * ds, radius, &pieces, &mut scratch)).collect();
        let cells = values
            .windows(2)
            .map(|pair| {
                let ((e0, g0), (e1, g1)) = (pair[0], pair[1]);
                let (m0, m1) = (g0 * ds, g1 * ds);
                [e0, m0, 3.0 * (e1 - e0) - 2.0 * m0 - m1, 2.0 * (e0 - e1) + m0 + m1]
            })
            .collect::<Vec<_>>();
        let last = cells.len() as f64;
        RollingEnvelope {
            s0,
            ds,
            inv_ds: 1.0 / ds,
            last,
            cells,
            radius,
            flat_before: values[0].0,
            flat_after: values[nodes - 1].0,
        }
    }

    /// m, the rolling radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// m, the grid spacing.
    pub fn spacing(&self) -> f64 {
        self.ds
    }

    /// Centre height (m) and its slope along s (1) at `s`, anywhere.
    #[inline]
    pub fn at(&self, s: f64) -> (f64, f64) {
        let u = self.grid().cell_coordinate(s);
        if u >= 0.0 && u < self.last {
            self.at_cell_coordinate(u)
        } else if u >= self.last {
            (self.flat_after, 0.0)
        } else {
            // before the cells, and NaN
            (self.flat_before, 0.0)
        }
    }

    /// Where `s` falls on the cells; the cells answer for `0 ≤ u < last`.
    #[inline]
    pub fn grid(&self) -> CellGrid {
        CellGrid { s0: self.s0, inv_ds: self.inv_ds, last: self.last }
    }

    /// [`Self::at`] at a cell coordinate `u` of [`Self::grid`] inside `[0, last)`.
    ///
    /// # Panics
    /// When `u` is beyond the last cell.
    #[inline(always)]
    pub fn at_cell_coordinate(&self, u: f64) -> (f64, f64) {
        // through u32, whose saturating conversion is a clamp and one instruction
        let i = u as u32 as usize;
        Self::height_and_slope(*self.cell(i), u - i as f64, self.inv_ds)
    }

    /// Cell `i`'s coefficients (a, b, c, d), 32 bytes, so that four cells load as the rows of a
    /// 4×4 block for [`Self::height_and_slope`] on lanes.
    ///
    /// # Panics
    /// When there is no cell `i`.
    #[inline(always)]
    pub fn cell(&self, i: usize) -> &[f64; 4] {
        &self.cells[i]
    }

    /// Centre height (m) and slope (1) from a cell's coefficients at `fraction` of the cell, with
    /// `inv_ds` cells per metre: on one value (`f64`) or on several lanes.
    #[inline(always)]
    pub fn height_and_slope<T: Lane>([a, b, c, d]: [T; 4], fraction: T, inv_ds: T) -> (T, T) {
        let f = fraction;
        let height = a + (b + (c + d * f) * f) * f;
        let slope = (b + (c * 2.0 + d * 3.0 * f) * f) * inv_ds;
        (height, slope)
    }
}

/// The centre height (m) and its slope (1) of a circle of `radius` resting on `track` above `s`,
/// by the exact maximum (see the module docs): the reference the precomputed cells are built from.
pub fn exact_centre_height(track: &TrackProfile, radius: f64, s: f64) -> (f64, f64) {
    Ground::new(track).envelope(s, radius, &Pieces::under(track, radius, s), &mut Vec::new())
}

/// Per pair of neighbouring samples of a line, the piece of ground between them: its slope m (1)
/// and where a circle of one radius on it rests, mR/√(1 + m²) (m) ahead of the circle's centre;
/// and the samples' places (m). For the samples from `offset` on.
struct Pieces {
    offset: usize,
    x: Vec<f64>,
    slope: Vec<f64>,
    shift: Vec<f64>,
}

impl Pieces {
    /// Every piece of `track`, for a circle of `radius`.
    fn new(track: &TrackProfile, radius: f64) -> Self {
        Self::over(track, radius, 0..track.samples().len())
    }

    /// The pieces under a circle of `radius` centred above `s`, and one sample more either side.
    fn under(track: &TrackProfile, radius: f64, s: f64) -> Self {
        let (s0, ds, len) = (track.start(), track.spacing(), track.samples().len());
        let index = |x: f64| ((x - s0) / ds).clamp(0.0, len as f64);
        let from = (index(s - radius).floor() as usize).saturating_sub(1);
        let to = (index(s + radius).ceil() as usize + 2).min(len);
        Self::over(track, radius, from..to.max(from))
    }

    fn over(track: &TrackProfile, radius: f64, samples: std::ops::Range<usize>) -> Self {
        let (s0, ds) = (track.start(), track.spacing());
        let x: Vec<f64> = samples.clone().map(|k| s0 + k as f64 * ds).collect();
        let slope: Vec<f64> = track.samples()[samples.clone()]
            .windows(2)
            .zip(x.windows(2))
            .map(|(z, x)| (z[1] - z[0]) / (x[1] - x[0]))
            .collect();
        let shift = slope.iter().map(|&m| resting_offset(m, radius)).collect();
        Pieces { offset: samples.start, x, slope, shift }
    }
}

/// The pieces between the samples strictly inside a circle's window, each with its slope and its
/// resting offset ([`Pieces`]): the circle of `radius` centred above `s`.
struct InnerPieces<'a> {
    s: f64,
    radius: f64,
    /// The samples' places: piece i runs from `x[i]` to `x[i + 1]`.
    x: &'a [f64],
    z: &'a [f64],
    slope: &'a [f64],
    shift: &'a [f64],
}

impl InnerPieces<'_> {
    /// The highest of the pieces' maxima of ground plus circle, and where it is: of equal maxima
    /// the first piece's, as one scan keeping the first strictly higher value finds (pieces of
    /// no length give none). Four pieces at a time on [`numerics::lanes`] (AVX where the
    /// processor has it), every lane the scalar law's operations, so the same bits.
    fn highest(&self) -> Option<(f64, f64)> {
        numerics::lanes::LaneBackend::fastest().run(self)
    }

    #[inline(always)]
    fn piece_max(&self, i: usize) -> Option<(f64, f64)> {
        let (a, b) = (self.x[i], self.x[i + 1]);
        (b - a > 1e-12)
            .then(|| piece_top(self.s, self.radius, (a, b), self.z[i], self.slope[i], self.shift[i]))
    }

    /// [`Self::highest`] on the lanes `L`, the pieces past the last four one by one.
    #[inline(always)]
    fn highest_on<L: numerics::lanes::Lanes>(&self, token: L::Token) -> Option<(f64, f64)> {
        use numerics::lanes::{LaneMask, LANES};
        let n = self.z.len();
        let whole = n - n % LANES;
        let (s, r2) = (L::splat(token, self.s), self.radius * self.radius);
        let (mut best, mut best_x, mut best_at) =
            (L::splat(token, f64::NEG_INFINITY), L::splat(token, 0.0), L::splat(token, -1.0));
        let mut at = L::from_array(token, [0.0, 1.0, 2.0, 3.0]);
        for i in (0..whole).step_by(LANES) {
            let (a, b) = (L::load(token, self.x, i), L::load(token, self.x, i + 1));
            let x = (s + L::load(token, self.shift, i)).max(a).min(b);
            let u = x - s;
            let rim = (-(u * u) + r2).max(L::splat(token, 0.0)).sqrt();
            let value = L::load(token, self.z, i) + L::load(token, self.slope, i) * (x - a) + rim;
            let higher = best.lt(value).and(L::splat(token, 1e-12).lt(b - a));
            best = higher.select(value, best);
            best_x = higher.select(x, best_x);
            best_at = higher.select(at, best_at);
            at = at + LANES as f64;
        }
        let (best, best_x, best_at) = (best.to_array(), best_x.to_array(), best_at.to_array());
        let mut found = numerics::lanes::first_highest_lane(best, best_at)
            .map(|lane| (best[lane], best_x[lane], best_at[lane] as usize));
        for i in whole..n {
            if let Some((v, x)) = self.piece_max(i) {
                if found.is_none_or(|(kept, _, _)| v > kept) {
                    found = Some((v, x, i));
                }
            }
        }
        found.map(|(v, x, _)| (v, x))
    }
}

impl numerics::lanes::LaneWork for &InnerPieces<'_> {
    type Output = Option<(f64, f64)>;
    #[inline(always)]
    fn run<L: numerics::lanes::Lanes>(self, token: L::Token) -> Self::Output {
        self.highest_on::<L>(token)
    }
}

/// The highest of ground plus circle on the linear piece from `a` to `b` (height `za` at `a`, slope
/// `m`, the circle of `radius` centred above `s` resting `shift` ahead of its centre on it): the
/// height and where it is. The law the lanes of [`InnerPieces::highest_on`] take too.
#[inline(always)]
fn piece_top(s: f64, radius: f64, (a, b): (f64, f64), za: f64, m: f64, shift: f64) -> (f64, f64) {
    let x = (s + shift).clamp(a, b);
    let u = x - s;
    (za + m * (x - a) + (radius * radius - u * u).max(0.0).sqrt(), x)
}

/// m, how far ahead of its centre a circle of `radius` rests on a line of slope `m` (1): where the
/// circle's own slope is −m, mR/√(1 + m²).
#[inline(always)]
fn resting_offset(m: f64, radius: f64) -> f64 {
    m * radius / (1.0 + m * m).sqrt()
}

/// A track line as its base (linear between samples) plus its features in closed form.
struct Ground<'a> {
    track: &'a TrackProfile,
    /// m, the samples less the features' share: linear between samples.
    base: Vec<f64>,
    /// Sorted points (m) where the ground's slope or elevation may jump: samples are implied, these
    /// are the features' kinks.
    kinks: Vec<f64>,
    /// The curved features' spans (m), on which the ground is not linear between kinks.
    curved: Vec<(f64, f64)>,
}

impl<'a> Ground<'a> {
    fn new(track: &'a TrackProfile) -> Self {
        let (s0, ds) = (track.start(), track.spacing());
        let features = track.features();
        let base = track
            .samples()
            .iter()
            .enumerate()
            .map(|(k, &z)| {
                let x = s0 + k as f64 * ds;
                z - features.iter().map(|(at, f)| f.elevation(x - at)).sum::<f64>()
            })
            .collect();
        let mut kinks: Vec<f64> =
            features.iter().flat_map(|(at, f)| f.kinks().into_iter().map(move |u| at + u)).collect();
        kinks.sort_by(f64::total_cmp);
        let curved = features
            .iter()
            .filter(|(_, f)| !f.is_piecewise_linear())
            .map(|(at, f)| (*at, at + f.extent()))
            .collect();
        Ground { track, base, kinks, curved }
    }

    /// m, the ground at `x`: flat beyond the samples, base plus features inside.
    fn z(&self, x: f64) -> f64 {
        let t = self.track;
        let samples = t.samples();
        let u = (x - t.start()) / t.spacing();
        if u <= 0.0 {
            return samples[0];
        }
        let last = samples.len() - 1;
        if u >= last as f64 {
            return samples[last];
        }
        let i = (u as usize).min(last - 1);
        let f = u - i as f64;
        let base = self.base[i] + (self.base[i + 1] - self.base[i]) * f;
        base + t.features().iter().map(|(at, feature)| feature.elevation(x - at)).sum::<f64>()
    }

    /// The highest of the ground just left and just right of `x` (a step's edge counts with its top).
    fn z_upper(&self, x: f64) -> f64 {
        let eps = 1e-9 * (1.0 + x.abs());
        self.z(x - eps).max(self.z(x + eps)).max(self.z(x))
    }

    fn is_curved(&self, a: f64, b: f64) -> bool {
        self.curved.iter().any(|&(lo, hi)| a < hi && b > lo)
    }

    /// The envelope's height and slope above `s` for `radius`; `points` is scratch.
    fn envelope(&self, s: f64, radius: f64, pieces: &Pieces, points: &mut Vec<f64>) -> (f64, f64) {
        if self.is_plain(s - radius, s + radius) {
            self.plain_envelope(s, radius, pieces)
        } else {
            self.general_envelope(s, radius, points)
        }
    }

    /// Whether the ground on `[lo, hi]` is the samples' linear interpolant: no feature's kink on
    /// it (ends included) and no curved feature over it. A feature whose kinks all lie outside is
    /// linear there, and so is its sum with the linear base: the samples hold that sum.
    fn is_plain(&self, lo: f64, hi: f64) -> bool {
        let from = self.kinks.partition_point(|&x| x < lo);
        self.kinks.get(from).is_none_or(|&x| x > hi) && !self.is_curved(lo, hi)
    }

    /// [`Self::general_envelope`] where [`Self::is_plain`] holds, straight from the samples: on
    /// each linear piece z_a + m(x − a) plus the circle is concave, so the piece's maximum is at
    /// the circle's slope −m, x = s + mR/√(1 + m²), clamped to the piece (which covers its ends),
    /// and the envelope is the largest of the pieces'. The pieces between two samples take their
    /// m and mR/√(1 + m²) from `pieces`, the same numbers for every window they fall in.
    fn plain_envelope(&self, s: f64, radius: f64, pieces: &Pieces) -> (f64, f64) {
        let t = self.track;
        let samples = t.samples();
        let (s0, ds) = (t.start(), t.spacing());
        let linear = |x: f64| t.elevation(x);
        let (lo, hi) = (s - radius, s + radius);
        let piece = |best: &mut (f64, f64), a: f64, za: f64, b: f64, zb: f64| {
            if b - a <= 1e-12 {
                return;
            }
            let m = (zb - za) / (b - a);
            let (value, x) = piece_top(s, radius, (a, b), za, m, resting_offset(m, radius));
            if value > best.0 {
                *best = (value, x);
            }
        };
        let mut best = (f64::NEG_INFINITY, s);
        // the samples strictly inside the window: from the first whose index is not below lo's
        // (indices into `pieces`, which hold the samples from `pieces.offset` on)
        let (xs, zs) = (&pieces.x, &samples[pieces.offset..pieces.offset + pieces.x.len()]);
        let first_sample = ((lo - s0) / ds).ceil().max(0.0) as usize;
        let mut first = first_sample.saturating_sub(pieces.offset).min(xs.len());
        while first < xs.len() && xs[first] <= lo {
            first += 1;
        }
        let mut end = (first + (2.0 * radius / ds) as usize).min(xs.len());
        while end > first && xs[end - 1] >= hi {
            end -= 1;
        }
        while end < xs.len() && xs[end] < hi {
            end += 1;
        }
        if first == end {
            piece(&mut best, lo, linear(lo), hi, linear(hi));
        } else {
            piece(&mut best, lo, linear(lo), xs[first], zs[first]);
            let inner = InnerPieces {
                s,
                radius,
                x: &xs[first..end],
                z: &zs[first..end - 1],
                slope: &pieces.slope[first..end - 1],
                shift: &pieces.shift[first..end - 1],
            };
            if let Some(inner_best) = inner.highest() {
                if inner_best.0 > best.0 {
                    best = inner_best;
                }
            }
            piece(&mut best, xs[end - 1], zs[end - 1], hi, linear(hi));
        }
        if best.0 == f64::NEG_INFINITY {
            // a window narrower than the pieces' resolution: the circle's top on the ground below
            best = (linear(s) + radius, s);
        }
        Self::height_and_slope_at(best, s, radius)
    }

    /// The envelope's height and slope from its maximum `(value, x)` over the circle above `s`:
    /// d/ds of z(x) + √(R² − (x − s)²) at the maximiser (envelope theorem).
    fn height_and_slope_at((value, x): (f64, f64), s: f64, radius: f64) -> (f64, f64) {
        let u = x - s;
        let rim = (radius * radius - u * u).max(0.0).sqrt();
        let slope = if rim > 0.0 { u / rim } else { MAX_SLOPE.copysign(u) };
        (value, slope.clamp(-MAX_SLOPE, MAX_SLOPE))
    }

    /// The envelope's height and slope above `s` for `radius` on any ground: the best of the
    /// ground's values at the samples and kinks (a step's edge with its top), of the closed-form
    /// maxima on its linear pieces and of golden-section searches on its curved ones.
    fn general_envelope(&self, s: f64, radius: f64, points: &mut Vec<f64>) -> (f64, f64) {
        let t = self.track;
        let (lo, hi) = (s - radius, s + radius);
        points.clear();
        points.push(lo);
        let (s0, ds) = (t.start(), t.spacing());
        let last = t.samples().len() - 1;
        let first_k = ((lo - s0) / ds).ceil().max(0.0) as usize;
        for k in first_k..=last {
            let x = s0 + k as f64 * ds;
            if x >= hi {
                break;
            }
            if x > lo {
                points.push(x);
            }
        }
        let from = self.kinks.partition_point(|&x| x <= lo);
        points.extend(self.kinks[from..].iter().take_while(|&&x| x < hi));
        points.push(hi);
        points.sort_by(f64::total_cmp);
        // φ(x) = z(x) + √(R² − (x − s)²), maximised over [lo, hi]; the best value and its x
        let circle = |x: f64| (radius * radius - (x - s) * (x - s)).max(0.0).sqrt();
        let mut best = (f64::NEG_INFINITY, s);
        let mut consider = |value: f64, x: f64| {
            if value > best.0 {
                best = (value, x);
            }
        };
        // the ground may jump at a kink (a step's edge counts with its top) and at the window's
        // ends; at the samples it is continuous, and the pieces' clamped maxima cover them
        let kinks = self.kinks[from..].iter().take_while(|&&x| x < hi);
        for &x in [lo, hi].iter().chain(kinks) {
            consider(self.z_upper(x) + circle(x), x);
        }
        for pair in points.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            if b - a <= 1e-12 {
                continue;
            }
            if self.is_curved(a, b) {
                let (x, value) = golden_maximum(|x| self.z(x) + circle(x), a, b);
                consider(value, x);
            } else {
                // a line z_a + m(x − a) plus the circle: its maximum is where the circle's slope
                // is −m, at x = s + mR/√(1 + m²), or at the nearer end
                let eps = 1e-9 * (b - a);
                let (za, zb) = (self.z(a + eps), self.z(b - eps));
                let m = (zb - za) / (b - a - 2.0 * eps);
                let x = (s + resting_offset(m, radius)).clamp(a, b);
                consider(za + m * (x - a - eps) + circle(x), x);
            }
        }
        Self::height_and_slope_at(best, s, radius)
    }
}

/// The maximum of `f` on `[a, b]` by golden-section search (assumes one peak there), as
/// (maximiser, value); the ends count.
fn golden_maximum(f: impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (a, b);
    let mut x1 = hi - ratio * (hi - lo);
    let mut x2 = lo + ratio * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..GOLDEN_ITERATIONS {
        if f1 < f2 {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + ratio * (hi - lo);
            f2 = f(x2);
        } else {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - ratio * (hi - lo);
            f1 = f(x1);
        }
    }
    let x = 0.5 * (lo + hi);
    [(x, f(x)), (a, f(a)), (b, f(b))].into_iter().fold((x, f64::NEG_INFINITY), |best, c| {
        if c.1 > best.1 {
            c
        } else {
            best
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every piece of the window solved from its own ends, left to right: what
    /// [`Ground::plain_envelope`] does with each window's pieces taken from [`Pieces`].
    fn full_scan(track: &TrackProfile, s: f64, radius: f64) -> (f64, f64) {
        let samples = track.samples();
        let (s0, ds) = (track.start(), track.spacing());
        let (lo, hi) = (s - radius, s + radius);
        let circle = |x: f64| (radius * radius - (x - s) * (x - s)).max(0.0).sqrt();
        let mut corners = vec![(lo, track.elevation(lo))];
        // from the first sample whose index is not below lo's: one just past lo by rounding is left out
        let first_k = ((lo - s0) / ds).ceil().max(0.0) as usize;
        for (k, &z) in samples.iter().enumerate().skip(first_k) {
            let x = s0 + k as f64 * ds;
            if x > lo && x < hi {
                corners.push((x, z));
            }
        }
        corners.push((hi, track.elevation(hi)));
        let mut best = (f64::NEG_INFINITY, s);
        for pair in corners.windows(2) {
            let ((a, za), (b, zb)) = (pair[0], pair[1]);
            if b - a <= 1e-12 {
                continue;
            }
            let m = (zb - za) / (b - a);
            let x = (s + m * radius / (1.0 + m * m).sqrt()).clamp(a, b);
            let value = za + m * (x - a) + circle(x);
            if value > best.0 {
                best = (value, x);
            }
        }
        if best.0 == f64::NEG_INFINITY {
            best = (track.elevation(s) + radius, s);
        }
        Ground::height_and_slope_at(best, s, radius)
    }

    /// The pieces shared between windows give each window's envelope bit for bit as solved from
    /// its own ends: on rough ground, on level ground (equal maxima either side of the top), on
    /// steps between samples and past both ends of the line.
    #[test]
    fn the_shared_pieces_give_each_windows_own_bits() {
        let rough: Vec<f64> = (0..400)
            .map(|i| {
                0.01 * (i as f64 * 0.37).sin()
                    + 0.004 * (i as f64 * 1.9).cos()
                    + 0.002 * (i as f64 * 5.3).sin()
            })
            .collect();
        let steps: Vec<f64> = (0..400).map(|i| if (i / 40) % 2 == 0 { 0.0 } else { 0.15 }).collect();
        let level = vec![0.25; 400];
        let symmetric: Vec<f64> = (0..400).map(|i| 0.02 * (((i % 20) as f64) - 10.0).abs()).collect();
        for z in [rough, steps, level, symmetric] {
            let track = TrackProfile::new(-2.0, 0.02, z);
            let ground = Ground::new(&track);
            for radius in [0.005, 0.02, 0.3185, 0.61] {
                let pieces = Pieces::new(&track, radius);
                for k in 0..2000 {
                    let s = -3.0 + k as f64 * 0.005;
                    let (shared, own) =
                        (ground.plain_envelope(s, radius, &pieces), full_scan(&track, s, radius));
                    assert_eq!(
                        (shared.0.to_bits(), shared.1.to_bits()),
                        (own.0.to_bits(), own.1.to_bits()),
                        "R {radius}, s {s}: {shared:?} vs {own:?}"
                    );
                    // and with only the pieces under the window, as a single look-up takes them
                    let under = ground.plain_envelope(s, radius, &Pieces::under(&track, radius, s));
                    assert_eq!((under.0.to_bits(), under.1.to_bits()), (own.0.to_bits(), own.1.to_bits()));
                }
            }
        }
    }

    /// The inner pieces' highest maximum on every lane backend is what one scan keeping the first
    /// strictly higher value finds, to the bit, over windows of every length against the four
    /// lanes, with pieces of no length, repeated samples (ties between pieces) and flat ground.
    #[test]
    fn the_inner_pieces_highest_is_the_scans() {
        let scan = |inner: &InnerPieces| {
            let mut best: Option<(f64, f64)> = None;
            for i in 0..inner.z.len() {
                if let Some((v, x)) = inner.piece_max(i) {
                    if best.is_none_or(|(kept, _)| v > kept) {
                        best = Some((v, x));
                    }
                }
            }
            best
        };
        let bits = |found: Option<(f64, f64)>| found.map(|(v, x)| (v.to_bits(), x.to_bits()));
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0x853c_49e6_748f_ea9bu64);
        let mut next = || rand::Rng::random::<u64>(&mut rng);
        for len in 0..19 {
            for case in 0..60 {
                let x: Vec<f64> = (0..=len)
                    .scan(0.0, |at, _| {
                        // a piece of no length now and then
                        *at += if next() % 7 == 0 { 0.0 } else { 0.05 };
                        Some(*at)
                    })
                    .collect();
                let z: Vec<f64> = (0..len.max(1))
                    .map(|_| match case % 3 {
                        0 => 0.1,
                        1 => [0.0, 0.02, 0.02][(next() % 3) as usize],
                        _ => (next() % 1000) as f64 * 1e-4,
                    })
                    .take(len)
                    .collect();
                let slope: Vec<f64> = (0..len).map(|_| [0.0, 0.1, -0.1][(next() % 3) as usize]).collect();
                let radius = 0.3;
                let shift: Vec<f64> = slope.iter().map(|&m| resting_offset(m, radius)).collect();
                let s = x.last().copied().unwrap_or(0.0) * 0.5;
                let inner = InnerPieces { s, radius, x: &x, z: &z, slope: &slope, shift: &shift };
                let expected = bits(scan(&inner));
                assert_eq!(bits(inner.highest()), expected, "len {len}, case {case}");
                for lanes in numerics::lanes::LaneBackend::all() {
                    assert_eq!(bits(lanes.run(&inner)), expected, "{lanes:?}: len {len}, case {case}");
                }
            }
        }
    }

    /// Where the ground is the samples' interpolant, the maximum straight from the samples is the
    /// general one (pieces, features, step edges) to rounding, beyond the samples too, and the
    /// slope of both is the heights' derivative.
    #[test]
    fn plain_windows_give_the_general_maximum() {
        let z: Vec<f64> =
            (0..300).map(|i| 0.08 * (i as f64 * 0.41).sin() + 0.02 * (i as f64 * 2.3).cos()).collect();
        let track = TrackProfile::new(-1.0, 0.05, z);
        let ground = Ground::new(&track);
        let mut points = Vec::new();
        for radius in [0.02, 0.3185, 0.61] {
            let pieces = Pieces::new(&track, radius);
            for k in 0..1700 {
                let s = -3.0 + k as f64 * 0.0113;
                assert!(ground.is_plain(s - radius, s + radius));
                let (plain, general) = (
                    ground.plain_envelope(s, radius, &pieces),
                    ground.general_envelope(s, radius, &mut points),
                );
                assert!((plain.0 - general.0).abs() < 1e-14, "R {radius}, s {s}: {plain:?} vs {general:?}");
                assert!(
                    (plain.1 - general.1).abs() < 1e-9 * (1.0 + general.1.abs()),
                    "R {radius}, s {s}: {plain:?} vs {general:?}"
                );
                // the slope: the derivative of the heights
                let h = 1e-6;
                let numeric = (ground.plain_envelope(s + h, radius, &pieces).0
                    - ground.plain_envelope(s - h, radius, &pieces).0)
                    / (2.0 * h);
                assert!(
                    (numeric - plain.1).abs() < 1e-4 * (1.0 + plain.1.abs()),
                    "slope at {s}: {plain:?} vs {numeric}"
                );
            }
        }
    }
}
