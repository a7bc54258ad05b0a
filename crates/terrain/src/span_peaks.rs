//! The highest point of the ground under a string stretched between two points of it: where a
//! track's span between two road wheels meets the ground.
//!
//! A track's ground run is a string under tension between the shoes its road wheels hold to the
//! ground. Where the ground between two wheels stands above the straight line from one wheel's
//! shoe to the other's (a bump, a hump, a kerb between them), the taut track cannot pass through
//! it and is bent over it. [`SpanPeaks`] precomputes, for a span of one length whose rear end
//! stands at each sample of a line, the point of the line standing farthest above that chord:
//!
//! ```text
//! P(s) = argmax over s + m ≤ u ≤ s + d − m of  z(u) − [z(s) + (z(s + d) − z(s))·(u − s)/d]
//! ```
//!
//! with d the span's length and m the margin next to either end held by the wheel there (half a
//! shoe: the shoe under a wheel is one rigid link). The line is the shoes' pin line on the ground
//! (the ground's rolling envelope for half a shoe's thickness), so a string lying on level ground
//! touches it everywhere and stands above nothing. Where nothing stands above the chord the entry
//! is empty (its height −∞), so one comparison rejects it. A look-up is one array read; the
//! stepping code then takes the string's bend over P with the span's actual ends, which sit on or
//! above the ground.
//!
//! One point stands for the whole ground under the span: over two bumps between the same wheels
//! the string's length and pull are those over the higher one alone.

use crate::envelope::RollingEnvelope;

/// m, how far above the chord a sample must stand to count: far below anything a track feels,
/// far above the rounding of a chord along a sloping line.
const NOT_ABOVE: f64 = 1e-9;

/// Per sample of a line, the peak under a span of one length whose rear end stands there.
#[derive(Debug, Clone, PartialEq)]
pub struct SpanPeaks {
    s0: f64,
    inv_ds: f64,
    /// m, the span's length.
    span: f64,
    /// Per sample: the peak's place along the line and its height (−∞ where none).
    peaks: Vec<(f64, f64)>,
}

impl SpanPeaks {
    /// The peaks of `line` (a pin line, on its own samples) under spans `span` long (m, positive)
    /// with `margin` (m, under half the span) held at each end.
    pub fn new(line: &RollingEnvelope, span: f64, margin: f64) -> Self {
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
        let peaks = (0..nodes)
            .map(|k| {
                let s = s0 + k as f64 * ds;
                let (z_rear, z_front) = (height[k], line.at(s + span).0);
                let per_metre = (z_front - z_rear) / span;
                let mut best = (s, f64::NEG_INFINITY);
                let mut highest = NOT_ABOVE;
                let inside = height.iter().enumerate().take((k + reach).min(nodes)).skip(k + first);
                for (j, &z) in inside {
                    let u = s0 + j as f64 * ds;
                    if u < s + margin || u > s + span - margin {
                        continue;
                    }
                    let rise = z - (z_rear + per_metre * (u - s));
                    if rise > highest {
                        highest = rise;
                        best = (u, z);
                    }
                }
                best
            })
            .collect();
        SpanPeaks { s0, inv_ds: 1.0 / ds, span, peaks }
    }

    /// m, the span's length the peaks were found for.
    pub fn span(&self) -> f64 {
        self.span
    }

    /// The peak (its place along the line and its height, m; the height −∞ where none) under the
    /// span whose rear end stands at the sample at or before `s`; none off the line's samples.
    #[inline(always)]
    pub fn at(&self, s: f64) -> (f64, f64) {
        let u = (s - self.s0) * self.inv_ds;
        // through u32, whose saturating conversion is a clamp (NaN to 0)
        let k = u as u32 as usize;
        if u >= 0.0 && k < self.peaks.len() {
            self.peaks[k]
        } else {
            (s, f64::NEG_INFINITY)
        }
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

    /// On level ground, and on a constant slope, a chord lies on the line: no peak anywhere.
    #[test]
    fn a_straight_line_has_no_peak() {
        for slope in [0.0, 0.05, -0.2] {
            let peaks = SpanPeaks::new(&line(|s| slope * s, 20.0, 0.05), 0.7, 0.08);
            for k in 0..300 {
                let (_, z) = peaks.at(1.0 + 0.05 * k as f64);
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
        let (u, z) = peaks.at(9.7);
        assert!((u - 10.0).abs() < 1e-9, "peak at {u}");
        // the pin line of a 1 mm circle stands 1 mm above the bump's top
        assert!((z - 0.101).abs() < 1e-6, "peak height {z}");
        // the span from the top to 0.7 m on: the far flank falls away below the chord
        assert_eq!(peaks.at(10.01).1, f64::NEG_INFINITY);
        // the span from 10.5, past the bump
        assert_eq!(peaks.at(10.5).1, f64::NEG_INFINITY);
    }

    /// Off the samples, and at NaN, the look-up finds nothing.
    #[test]
    fn off_the_line_there_is_no_peak() {
        let peaks = SpanPeaks::new(&line(|s| (s * 3.0).sin() * 0.05, 10.0, 0.05), 0.7, 0.08);
        for s in [-100.0, 1e9, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(peaks.at(s).1, f64::NEG_INFINITY, "at {s}");
        }
    }
}
