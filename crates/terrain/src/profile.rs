//! Uniformly sampled elevation along a track line, with O(1) point and footprint queries.

use numerics::lanes::Lane;

use crate::feature::Feature;

/// The most grid points a built, generated or imported profile may have per track line: 500 km
/// at the default 0.05 m spacing, about 320 MB per line with the segments. A course longer or
/// finer than this is a mistake in the input (a stray exponent), not a ride study, and would
/// otherwise take the memory of the machine.
pub const MAX_SAMPLES: usize = 10_000_000;

/// m, the longest course: 1000 km, more than a day's driving. Bounds the grids derived from a
/// course (the NRMM measure resamples at 1 ft) as [`MAX_SAMPLES`] bounds the course's own.
pub const MAX_LENGTH: f64 = 1e6;

/// `Ok` unless a course of `length` m sampled every `ds` m (both positive) is longer than
/// [`MAX_LENGTH`] or has more than [`MAX_SAMPLES`] points; the error names `length` or `ds`.
pub(crate) fn check_grid(length: f64, ds: f64) -> Result<(), crate::TerrainError> {
    if length > MAX_LENGTH {
        return Err(crate::TerrainError::Invalid {
            field: "length".into(),
            reason: format!("{length:?} m is longer than the {MAX_LENGTH:?} m a course may be"),
        });
    }
    let samples = length / ds + 1.0;
    if samples > MAX_SAMPLES as f64 {
        return Err(crate::TerrainError::Invalid {
            field: "ds".into(),
            reason: format!(
                "{ds:?} m over {length:?} m is {samples:.3e} samples, more than {MAX_SAMPLES:.0e}; use a coarser spacing or a shorter course"
            ),
        });
    }
    Ok(())
}

/// Which track line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Track {
    Left,
    Right,
}

/// Elevation z(s) of one track line, sampled every `ds` metres from `s0`, linear between samples.
///
/// Outside the sampled range the end elevations continue flat, so a vehicle may start before or
/// run past the end of a course without a cliff.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackProfile {
    /// m, path distance of the first sample.
    s0: f64,
    /// m, sample spacing.
    ds: f64,
    /// 1/m, `1/ds`: queries multiply rather than divide.
    inv_ds: f64,
    /// m, elevation at `s0 + i·ds`.
    z: Vec<f64>,
    /// Segment i (between samples i and i + 1) with what a query needs from it, side by side:
    /// one bounds check and one cache line per lookup.
    segments: Vec<Segment>,
    /// Number of segments, as a float for the range test.
    last: f64,
    /// m², `∫ z ds` over the whole sampled range.
    total_integral: f64,
    /// m, highest sample (so contact queries can skip points that cannot touch).
    max_z: f64,
    /// The features in these samples, in closed form, each with the path distance it starts at
    /// (m): what rolls over the line (the road wheels' envelope) uses their exact shape.
    features: Vec<(f64, Feature)>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    /// m, elevation at the segment's start.
    z: f64,
    /// m, rise over the segment.
    dz: f64,
    /// m², `∫ z ds` from `s0` to the segment's start (trapezoid rule, exact for the linear
    /// interpolant).
    integral: f64,
}

/// Where a path distance falls on the grid.
enum Position {
    Before,
    /// Segment index and fraction of the way through it, in [0, 1).
    Inside(usize, f64),
    After,
}

impl TrackProfile {
    /// A profile from uniformly spaced samples. Panics if `ds` is not positive and finite or if
    /// fewer than two samples are given (callers validate user input before this).
    pub fn new(s0: f64, ds: f64, z: Vec<f64>) -> Self {
        assert!(ds.is_finite() && ds > 0.0, "sample spacing must be positive");
        assert!(z.len() >= 2, "a profile needs at least two samples");
        let mut segments = Vec::with_capacity(z.len() - 1);
        let mut sum = 0.0;
        for pair in z.windows(2) {
            segments.push(Segment { z: pair[0], dz: pair[1] - pair[0], integral: sum });
            sum += 0.5 * (pair[0] + pair[1]) * ds;
        }
        let max_z = z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let last = segments.len() as f64;
        Self { s0, ds, inv_ds: 1.0 / ds, z, segments, last, total_integral: sum, max_z, features: Vec::new() }
    }

    /// A flat profile at elevation 0 covering [s0, s0 + length].
    pub fn flat(s0: f64, length: f64) -> Self {
        Self::new(s0, length.max(1.0), vec![0.0, 0.0])
    }

    pub fn start(&self) -> f64 {
        self.s0
    }

    pub fn spacing(&self) -> f64 {
        self.ds
    }

    pub fn end(&self) -> f64 {
        self.s0 + (self.z.len() - 1) as f64 * self.ds
    }

    pub fn samples(&self) -> &[f64] {
        &self.z
    }

    /// The same samples, declared to hold `features` (each with the path distance it starts at,
    /// m) added onto a base that is linear between samples.
    pub fn with_features(mut self, features: Vec<(f64, Feature)>) -> Self {
        self.features = features;
        self
    }

    /// The features in the samples, in closed form, with the path distance each starts at (m).
    pub fn features(&self) -> &[(f64, Feature)] {
        &self.features
    }

    /// m, the highest elevation anywhere on the line (the linear interpolant never exceeds it).
    pub fn max_elevation(&self) -> f64 {
        self.max_z
    }

    #[inline(always)]
    fn locate(&self, s: f64) -> Position {
        let u = (s - self.s0) * self.inv_ds;
        // NaN lands at the start rather than indexing
        if u <= 0.0 || u.is_nan() {
            return Position::Before;
        }
        if u >= self.last {
            return Position::After;
        }
        // 0 < u < last, so the conversion is exact and in range
        let i = u as i64;
        Position::Inside(i as usize, u - i as f64)
    }

    /// Elevation at `s` (m).
    #[inline]
    pub fn elevation(&self, s: f64) -> f64 {
        self.elevation_and_slope(s).0
    }

    /// dz/ds at `s` (slope of the segment containing `s`; 0 outside the sampled range).
    #[inline]
    pub fn slope(&self, s: f64) -> f64 {
        self.elevation_and_slope(s).1
    }

    /// Elevation (m) and dz/ds (1) at `s` from one lookup; the slope is 0 outside the sampled range.
    #[inline]
    pub fn elevation_and_slope(&self, s: f64) -> (f64, f64) {
        match self.locate(s) {
            Position::Before => (self.z[0], 0.0),
            Position::After => (self.z[self.z.len() - 1], 0.0),
            Position::Inside(i, f) => {
                let seg = &self.segments[i];
                (seg.z + seg.dz * f, seg.dz * self.inv_ds)
            }
        }
    }

    /// Elevation at `s` (m) and `∫ z ds` from `s0` to `s` (m²), extended flat beyond both ends,
    /// from one lookup.
    #[inline(always)]
    fn elevation_and_integral(&self, s: f64) -> (f64, f64) {
        match self.locate(s) {
            Position::Before => {
                let z0 = self.z[0];
                (z0, (s - self.s0) * z0)
            }
            Position::After => {
                let z1 = self.z[self.z.len() - 1];
                (z1, self.total_integral + (s - self.end()) * z1)
            }
            Position::Inside(i, f) => {
                let seg = &self.segments[i];
                let half_rise = 0.5 * seg.dz * f;
                (seg.z + 2.0 * half_rise, seg.integral + (seg.z + half_rise) * f * self.ds)
            }
        }
    }

    /// Mean elevation over the footprint [s - length/2, s + length/2] (m); the point elevation
    /// when `length` is zero. O(1): a difference of the running integral.
    #[inline]
    pub fn footprint_mean(&self, s: f64, length: f64) -> f64 {
        self.footprint(s, length).0
    }

    /// The footprint mean (m) and its derivative along s, `(z(s + ℓ/2) − z(s − ℓ/2))/ℓ` (1), from
    /// two lookups: the ground a track run of length `ℓ` bridges, and its slope. For `ℓ` = 0 the
    /// point elevation and slope.
    #[inline]
    pub fn footprint(&self, s: f64, length: f64) -> (f64, f64) {
        if length <= 1e-12 {
            return self.elevation_and_slope(s);
        }
        let half = 0.5 * length;
        let inv = 1.0 / length;
        let (z_front, i_front) = self.elevation_and_integral(s + half);
        let (z_rear, i_rear) = self.elevation_and_integral(s - half);
        ((i_front - i_rear) * inv, (z_front - z_rear) * inv)
    }
}

/// The cells of a ground precomputed along a track line (`crate::RollingEnvelope`): `s` falls at
/// cell coordinate `u = (s − s0)/ds` (cell `⌊u⌋`, fraction `u − ⌊u⌋`), and the precomputed
/// ground answers for `0 ≤ u < last`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellGrid {
    /// m, where cell 0 starts.
    pub s0: f64,
    /// 1/m, cells per metre.
    pub inv_ds: f64,
    /// The end of the range covered, in cells.
    pub last: f64,
}

impl CellGrid {
    /// The cell coordinate of `s`.
    #[inline(always)]
    pub fn cell_coordinate(&self, s: f64) -> f64 {
        Self::coordinate_of(s, self.s0, self.inv_ds)
    }

    /// The cell coordinate of `s` on a grid starting at `s0` with `inv_ds` cells per metre: on one
    /// value (`f64`) or on several lanes (each its own grid).
    #[inline(always)]
    pub fn coordinate_of<T: Lane>(s: T, s0: T, inv_ds: T) -> T {
        (s - s0) * inv_ds
    }
}

/// Two track lines, `gauge` metres apart (left at +gauge/2, right at -gauge/2 in y).
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// m, lateral distance between the track centre lines.
    pub gauge: f64,
    pub left: TrackProfile,
    pub right: TrackProfile,
}

impl Profile {
    /// Flat ground at elevation 0.
    pub fn flat(gauge: f64, length: f64) -> Self {
        Self { gauge, left: TrackProfile::flat(0.0, length), right: TrackProfile::flat(0.0, length) }
    }

    pub fn track(&self, track: Track) -> &TrackProfile {
        match track {
            Track::Left => &self.left,
            Track::Right => &self.right,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn footprint_mean_of_a_ramp_is_the_elevation_at_its_centre() {
        // z = 0.1 s: the mean over any window of a linear function is its value at the centre.
        let z: Vec<f64> = (0..101).map(|i| 0.1 * i as f64 * 0.5).collect();
        let p = TrackProfile::new(0.0, 0.5, z);
        for &s in &[3.3, 10.0, 24.9] {
            assert!((p.footprint_mean(s, 2.0) - 0.1 * s).abs() < 1e-12);
        }
    }

    #[test]
    fn footprint_agrees_with_the_separate_queries() {
        let z: Vec<f64> = (0..200).map(|i| (i as f64 * 0.37).sin() * 0.1 + 0.002 * i as f64).collect();
        let p = TrackProfile::new(-3.0, 0.05, z);
        for k in 0..400 {
            let s = -4.0 + k as f64 * 0.0371;
            for length in [0.0, 0.3, 1.1] {
                let (mean, slope) = p.footprint(s, length);
                // independent: the mean of the interpolant by a fine midpoint rule
                let want_mean = if length == 0.0 {
                    p.elevation(s)
                } else {
                    let k = 20_000;
                    (0..k)
                        .map(|j| p.elevation(s - 0.5 * length + (j as f64 + 0.5) * length / k as f64))
                        .sum::<f64>()
                        / k as f64
                };
                assert!((mean - want_mean).abs() < 1e-7, "mean at {s}, {length}: {mean} vs {want_mean}");
                let want = if length == 0.0 {
                    p.slope(s)
                } else {
                    (p.elevation(s + 0.5 * length) - p.elevation(s - 0.5 * length)) / length
                };
                assert!((slope - want).abs() < 1e-9, "slope at {s}, {length}");
            }
            assert!(p.elevation(s) <= p.max_elevation());
        }
    }

    #[test]
    fn outside_the_range_elevation_continues_flat() {
        let p = TrackProfile::new(0.0, 1.0, vec![1.0, 2.0, 3.0]);
        assert_eq!(p.elevation(-5.0), 1.0);
        assert_eq!(p.elevation(9.0), 3.0);
        // window half before the start: mean of 1 (flat) over [-1,0] and 1..1.5 ramp over [0,1]
        assert!((p.footprint_mean(0.0, 2.0) - (1.0 + 1.5) / 2.0).abs() < 1e-12);
    }
}
