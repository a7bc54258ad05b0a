//! Where each lane stands on its own grid of precomputed cells along a track line
//! ([`terrain::CellGrid`]): a road wheel on its rolling envelope, a span of the ground run among
//! its peaks. Found lane-wise, with the range test, as the scalar look-ups find it.

use numerics::lanes::{LaneMask, Lanes};

use crate::params::MAX_WHEELS;

/// A [`terrain::CellGrid`] per lane: where its cells start (m), their number per metre (1/m), and
/// the end of the range they cover (in cells; at most `i32::MAX`, as the lanes find cells as i32).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GridLanes {
    s0: [f64; MAX_WHEELS],
    inv_ds: [f64; MAX_WHEELS],
    last: [f64; MAX_WHEELS],
}

impl GridLanes {
    /// Every lane at cell coordinate 0 whatever its place, on a range of `last` cells (0: none).
    pub fn at_zero(last: f64) -> Self {
        Self { s0: [0.0; MAX_WHEELS], inv_ds: [0.0; MAX_WHEELS], last: [last; MAX_WHEELS] }
    }

    /// Lane `i` on `grid`.
    pub fn set(&mut self, i: usize, grid: terrain::CellGrid) {
        self.s0[i] = grid.s0;
        self.inv_ds[i] = grid.inv_ds;
        self.last[i] = grid.last.min(i32::MAX as f64);
    }

    /// Lane `i` on a range holding no place.
    pub fn set_empty(&mut self, i: usize) {
        self.last[i] = 0.0;
    }

    /// 1/m, the cells per metre of each lane.
    pub fn per_metre(&self) -> &[f64; MAX_WHEELS] {
        &self.inv_ds
    }

    /// The cell coordinates of places `s` in lanes `at..at + 4`, and which of them fall in their
    /// range (`0 ≤ u < last`).
    #[inline(always)]
    pub fn locate<V: Lanes>(&self, token: V::Token, at: usize, s: V) -> (V, V::Mask) {
        let ld = |a: &[f64; MAX_WHEELS]| V::load(token, a, at);
        let u = terrain::CellGrid::coordinate_of(s, ld(&self.s0), ld(&self.inv_ds));
        (u, u.ge(V::splat(token, 0.0)).and(u.lt(ld(&self.last))))
    }
}
