//! Four `f64` lanes computed together: portable code the compiler turns into vector instructions.
//!
//! [`F64x4`] is a plain `[f64; 4]` whose arithmetic works lane by lane. Every operation is
//! `#[inline(always)]` and branch-free, so a loop body written with it becomes a handful of
//! 2-wide SSE2 instructions on baseline x86-64, or 4-wide AVX ones when it is inlined into a
//! function compiled with `#[target_feature(enable = "avx")]`. Either way each lane undergoes
//! exactly the IEEE operations a scalar loop would (no fused multiply-add, no reassociation), so
//! results are bit-identical on every machine and to the scalar code written in the same order.
//!
//! Use it for short, branch-free per-element work over a few structure-of-arrays records (the road
//! wheels of a vehicle). It is not a SIMD library: there are no gathers, shuffles or
//! transcendental functions; where a lane needs a library call, do that lane in scalar code.
//!
//! ```
//! use numerics::lanes::F64x4;
//! let x = F64x4::new([1.0, 4.0, 9.0, 16.0]);
//! let y = x.sqrt() * F64x4::splat(2.0) - F64x4::splat(1.0);
//! assert_eq!(y.to_array(), [1.0, 3.0, 5.0, 7.0]);
//! ```

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// What code generic over its number type needs of it, so one definition runs on one value
/// (`f64`) or on four lanes ([`F64x4`]) with the same operations.
pub trait Lane:
    Copy + Default + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + AddAssign
{
    /// `value` in every lane.
    fn splat(value: f64) -> Self;
    fn sqrt(self) -> Self;
}

impl Lane for f64 {
    #[inline(always)]
    fn splat(value: f64) -> Self {
        value
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
}

impl Lane for F64x4 {
    #[inline(always)]
    fn splat(value: f64) -> Self {
        F64x4::splat(value)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F64x4::sqrt(self)
    }
}

/// Lanes in one [`F64x4`].
pub const LANES: usize = 4;

/// Four `f64` values operated on lane by lane.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(32))]
pub struct F64x4([f64; LANES]);

/// A lane-wise condition, the result of a comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mask4([bool; LANES]);

#[inline(always)]
fn map(a: [f64; LANES], f: impl Fn(f64) -> f64) -> [f64; LANES] {
    let mut out = [0.0; LANES];
    for k in 0..LANES {
        out[k] = f(a[k]);
    }
    out
}

#[inline(always)]
fn zip(a: [f64; LANES], b: [f64; LANES], f: impl Fn(f64, f64) -> f64) -> [f64; LANES] {
    let mut out = [0.0; LANES];
    for k in 0..LANES {
        out[k] = f(a[k], b[k]);
    }
    out
}

#[inline(always)]
fn compare(a: [f64; LANES], b: [f64; LANES], f: impl Fn(f64, f64) -> bool) -> [bool; LANES] {
    let mut out = [false; LANES];
    for k in 0..LANES {
        out[k] = f(a[k], b[k]);
    }
    out
}

impl F64x4 {
    #[inline(always)]
    pub const fn new(values: [f64; LANES]) -> Self {
        F64x4(values)
    }

    /// Every lane `value`.
    #[inline(always)]
    pub const fn splat(value: f64) -> Self {
        F64x4([value; LANES])
    }

    /// Lanes `values[at..at + 4]`.
    ///
    /// # Panics
    /// If the slice is shorter than `at + 4`.
    #[inline(always)]
    pub fn load(values: &[f64], at: usize) -> Self {
        let mut out = [0.0; LANES];
        out.copy_from_slice(&values[at..at + LANES]);
        F64x4(out)
    }

    /// Writes the lanes to `values[at..at + 4]`.
    #[inline(always)]
    pub fn store(self, values: &mut [f64], at: usize) {
        values[at..at + LANES].copy_from_slice(&self.0);
    }

    #[inline(always)]
    pub const fn to_array(self) -> [f64; LANES] {
        self.0
    }

    #[inline(always)]
    pub fn sqrt(self) -> Self {
        F64x4(map(self.0, f64::sqrt))
    }

    #[inline(always)]
    pub fn abs(self) -> Self {
        F64x4(map(self.0, f64::abs))
    }

    /// Lane-wise [`f64::max`].
    #[inline(always)]
    pub fn max(self, other: Self) -> Self {
        F64x4(zip(self.0, other.0, f64::max))
    }

    /// Lane-wise [`f64::min`].
    #[inline(always)]
    pub fn min(self, other: Self) -> Self {
        F64x4(zip(self.0, other.0, f64::min))
    }

    /// Lane-wise [`f64::clamp`] to `[lo, hi]` (NaN stays NaN).
    #[inline(always)]
    pub fn clamp(self, lo: f64, hi: f64) -> Self {
        F64x4(map(self.0, |x| x.clamp(lo, hi)))
    }

    /// The magnitude of `self` with the sign of `sign`, lane-wise.
    #[inline(always)]
    pub fn copysign(self, sign: Self) -> Self {
        F64x4(zip(self.0, sign.0, f64::copysign))
    }

    /// The lane sums of `a`, `b`, `c`, `d`, each as `(l0 + l1) + (l2 + l3)`: four horizontal
    /// sums for the price of about one (a transpose-and-add the compiler emits as `haddpd`).
    #[inline(always)]
    pub fn horizontal_sums(a: Self, b: Self, c: Self, d: Self) -> Self {
        let pairs = |x: [f64; LANES]| ([x[0], x[2]], [x[1], x[3]]);
        let ((a02, a13), (b02, b13)) = (pairs(a.0), pairs(b.0));
        let ((c02, c13), (d02, d13)) = (pairs(c.0), pairs(d.0));
        // first level: l0 + l1 and l2 + l3 of each
        let low = F64x4([a02[0], b02[0], c02[0], d02[0]]) + F64x4([a13[0], b13[0], c13[0], d13[0]]);
        let high = F64x4([a02[1], b02[1], c02[1], d02[1]]) + F64x4([a13[1], b13[1], c13[1], d13[1]]);
        low + high
    }

    /// Where `self >= other`.
    #[inline(always)]
    pub fn ge(self, other: Self) -> Mask4 {
        Mask4(compare(self.0, other.0, |a, b| a >= b))
    }

    /// Where `self <= other`.
    #[inline(always)]
    pub fn le(self, other: Self) -> Mask4 {
        other.ge(self)
    }

    /// Where `self < other`.
    #[inline(always)]
    pub fn lt(self, other: Self) -> Mask4 {
        Mask4(compare(self.0, other.0, |a, b| a < b))
    }
}

impl Mask4 {
    /// `if_true` where the mask holds, `if_false` elsewhere.
    #[inline(always)]
    pub fn select(self, if_true: F64x4, if_false: F64x4) -> F64x4 {
        let (m, a, b) = (self.0, if_true.0, if_false.0);
        let mut out = [0.0; LANES];
        for k in 0..LANES {
            out[k] = if m[k] { a[k] } else { b[k] };
        }
        F64x4(out)
    }

    /// Whether every lane holds.
    #[inline(always)]
    pub fn all(self) -> bool {
        self.0.iter().all(|&m| m)
    }

    #[inline(always)]
    pub const fn to_array(self) -> [bool; LANES] {
        self.0
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, rhs: F64x4) -> F64x4 {
                F64x4(zip(self.0, rhs.0, |a, b| a $op b))
            }
        }
        impl $trait<f64> for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, rhs: f64) -> F64x4 {
                F64x4(map(self.0, |a| a $op rhs))
            }
        }
        impl $trait<F64x4> for f64 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, rhs: F64x4) -> F64x4 {
                F64x4(map(rhs.0, |b| self $op b))
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        F64x4(map(self.0, |a| -a))
    }
}

impl AddAssign for F64x4 {
    #[inline(always)]
    fn add_assign(&mut self, rhs: F64x4) {
        *self = *self + rhs;
    }
}

impl SubAssign for F64x4 {
    #[inline(always)]
    fn sub_assign(&mut self, rhs: F64x4) {
        *self = *self - rhs;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_match_scalar_arithmetic_bit_for_bit() {
        let a = [0.1, -2.5, 3.0e-300, 7.0];
        let b = [0.3, 0.7, -1.0e10, -0.0];
        let (x, y) = (F64x4::new(a), F64x4::new(b));
        for k in 0..LANES {
            assert_eq!((x + y).to_array()[k].to_bits(), (a[k] + b[k]).to_bits());
            assert_eq!((x - y).to_array()[k].to_bits(), (a[k] - b[k]).to_bits());
            assert_eq!((x * y).to_array()[k].to_bits(), (a[k] * b[k]).to_bits());
            assert_eq!((x / y).to_array()[k].to_bits(), (a[k] / b[k]).to_bits());
            assert_eq!(x.abs().sqrt().to_array()[k].to_bits(), a[k].abs().sqrt().to_bits());
            assert_eq!(x.max(y).to_array()[k], a[k].max(b[k]));
            assert_eq!(x.min(y).to_array()[k], a[k].min(b[k]));
            assert_eq!(x.copysign(y).to_array()[k].to_bits(), a[k].copysign(b[k]).to_bits());
            assert_eq!(x.ge(y).to_array()[k], a[k] >= b[k]);
            assert_eq!(x.lt(y).to_array()[k], a[k] < b[k]);
        }
    }

    #[test]
    fn select_takes_each_lane_from_the_side_its_mask_names() {
        let x = F64x4::new([1.0, 2.0, 3.0, 4.0]);
        let y = F64x4::splat(2.5);
        assert_eq!(x.ge(y).select(x, y).to_array(), [2.5, 2.5, 3.0, 4.0]);
        assert!(!x.ge(y).all());
        assert!(x.ge(F64x4::splat(0.0)).all());
    }

    #[test]
    fn horizontal_sums_add_each_vector_in_pairs() {
        let v = |k: f64| F64x4::new([k, 1e-16 * k, -k, 1e-16 * k]);
        let sums = F64x4::horizontal_sums(v(1.0), v(2.0), v(3.0), v(-1.0)).to_array();
        for (sum, k) in sums.iter().zip([1.0, 2.0, 3.0, -1.0]) {
            let l = v(k).to_array();
            assert_eq!(sum.to_bits(), ((l[0] + l[1]) + (l[2] + l[3])).to_bits());
        }
    }

    #[test]
    fn clamp_keeps_nan() {
        let x = F64x4::new([f64::NAN, -3.0, 0.5, 3.0]).clamp(-1.0, 1.0).to_array();
        assert!(x[0].is_nan());
        assert_eq!(&x[1..], &[-1.0, 0.5, 1.0]);
    }
}
