//! Four `f64` lanes computed together, with the same bits on every processor.
//!
//! Code written once against [`Lanes`] runs on one of three backends:
//!
//! - [`F64x4`]: a plain `[f64; 4]` worked lane by lane, for any target (the compiler may or may
//!   not turn it into vector instructions);
//! - `Sse2x2` (x86-64): two 2-wide SSE2 registers, which every x86-64 processor has;
//! - `Avx4` (x86-64): one 4-wide AVX register, for code compiled with
//!   `#[target_feature(enable = "avx")]` on a processor [`Avx::detect`] found it on.
//!
//! Every operation is the IEEE operation a scalar loop would do on each lane (no fused
//! multiply-add, no reassociation), and the few whose scalar forms leave a choice (which operand a
//! maximum returns on a tie, a NaN) are defined here, once, for all three; so results are
//! bit-identical between backends, machines, and scalar code written in the same order (the tests
//! below hold the backends together on NaN, signed zeros, infinities and subnormals; a NaN's sign
//! and payload, which IEEE leaves to the operand order, aside).
//!
//! Why explicit backends: the compiler's own vectorisation of array code is a heuristic that
//! pairs whatever operations look alike, and on branch-free physics (the road-wheel passes) it
//! mixed 2-wide, 4-wide and scalar code in one loop; written against a register type, each line
//! is one instruction per register.
//!
//! Use it for short, branch-free per-element work over a few structure-of-arrays records (the road
//! wheels of a vehicle). It is not a SIMD library: besides arithmetic there is one gather (four
//! 4-value records into lanes, [`Lanes::transpose`]) and no transcendental function; where a lane
//! needs a library call, do that lane in scalar code.
//!
//! A backend's values are made from its [`Lanes::Token`], which proves the processor runs its
//! instructions: `()` for the portable and SSE2 backends, an [`Avx`] from [`Avx::detect`] for AVX.
//!
//! ```
//! use numerics::lanes::{F64x4, Lane, Lanes};
//! let x = F64x4::new([1.0, 4.0, 9.0, 16.0]);
//! let y = x.sqrt() * 2.0 - 1.0;
//! assert_eq!(y.to_array(), [1.0, 3.0, 5.0, 7.0]);
//! assert_eq!(x.max(F64x4::splat(5.0)).to_array(), [5.0, 5.0, 9.0, 16.0]);
//! ```

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// `+=` and `-=` of a backend from its `+` and `-`: the same operations, written once.
macro_rules! assign_ops_from_binary {
    ($lanes:ty) => {
        impl std::ops::AddAssign for $lanes {
            #[inline(always)]
            fn add_assign(&mut self, rhs: $lanes) {
                *self = *self + rhs;
            }
        }
        impl std::ops::SubAssign for $lanes {
            #[inline(always)]
            fn sub_assign(&mut self, rhs: $lanes) {
                *self = *self - rhs;
            }
        }
    };
}

mod backend;
mod portable;
#[cfg(target_arch = "x86_64")]
mod x86;

pub use backend::{first_highest_lane, LaneBackend, LaneWork};
pub use portable::{F64x4, Mask4};
#[cfg(target_arch = "x86_64")]
pub use x86::{Avx, Avx4, AvxMask, Sse2Mask, Sse2x2};

/// Lanes in one value of a [`Lanes`] backend.
pub const LANES: usize = 4;

/// What code generic over its number type needs of it, so one definition runs on one value
/// (`f64`) or on four lanes (a [`Lanes`] backend) with the same operations.
pub trait Lane:
    Copy
    + Neg<Output = Self>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + AddAssign
    + Add<f64, Output = Self>
    + Mul<f64, Output = Self>
{
    fn sqrt(self) -> Self;
    /// 1/self.
    fn recip(self) -> Self;
    /// `self.max(lo).min(hi)`: [`f64::clamp`] for `lo ≤ hi` (NaN stays NaN).
    fn clamp(self, lo: f64, hi: f64) -> Self;
}

impl Lane for f64 {
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn recip(self) -> Self {
        1.0 / self
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        f64::clamp(self, lo, hi)
    }
}

/// Four lanes, operated on lane by lane. Operations with an `f64` take it as every lane's; write
/// `a − x` as `-x + a` (the same IEEE operation).
pub trait Lanes: Lane + SubAssign + Sub<f64, Output = Self> + Div<f64, Output = Self> {
    /// Proof that the processor runs this backend's instructions.
    type Token: Copy;
    /// A lane-wise condition.
    type Mask: LaneMask<Self>;

    /// Every lane `value`.
    fn splat(token: Self::Token, value: f64) -> Self;
    fn from_array(token: Self::Token, values: [f64; LANES]) -> Self;
    /// Lanes `values[at..at + 4]`.
    ///
    /// # Panics
    /// If the slice is shorter than `at + 4`.
    fn load(token: Self::Token, values: &[f64], at: usize) -> Self;
    /// Writes the lanes to `values[at..at + 4]`.
    ///
    /// # Panics
    /// If the slice is shorter than `at + 4`.
    fn store(self, values: &mut [f64], at: usize);
    fn to_array(self) -> [f64; LANES];
    fn abs(self) -> Self;
    /// `other` where it is greater, else `self` (so a NaN in `self` stays, and a tie gives `self`).
    fn max(self, other: Self) -> Self;
    /// `other` where it is less, else `self`.
    fn min(self, other: Self) -> Self;
    /// The magnitude of `self` with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
    /// Where `self >= other` (false with a NaN).
    fn ge(self, other: Self) -> Self::Mask;
    /// Where `self < other` (false with a NaN).
    fn lt(self, other: Self) -> Self::Mask;
    /// Where `self <= other` (false with a NaN).
    #[inline(always)]
    fn le(self, other: Self) -> Self::Mask {
        other.ge(self)
    }
    /// The lane sums of `a`, `b`, `c`, `d`, each as `(l0 + l1) + (l2 + l3)`: four horizontal sums
    /// for the price of about one.
    fn horizontal_sums(a: Self, b: Self, c: Self, d: Self) -> Self;
    /// For lanes in `[0, 2³¹)`: their whole parts and fractions `x − ⌊x⌋` (exact). Other lanes
    /// give unspecified values (which differ between backends).
    fn whole_and_fraction(self) -> ([i32; LANES], Self);
    /// The columns of the 4×4 matrix whose rows are `rows`: lane k of column j is `rows[k][j]`
    /// (four records gathered into lanes, one field to a column).
    fn transpose(token: Self::Token, rows: [&[f64; LANES]; LANES]) -> [Self; LANES];
}

/// A lane-wise condition of a [`Lanes`] backend `V`.
pub trait LaneMask<V>: Copy {
    /// `if_true` where the mask holds, `if_false` elsewhere.
    fn select(self, if_true: V, if_false: V) -> V;
    /// Where both hold.
    fn and(self, other: Self) -> Self;
    /// Whether every lane holds.
    fn all(self) -> bool;
    fn to_array(self) -> [bool; LANES];
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Inputs that tell implementations apart: signed zeros, NaN, infinities, subnormals, ties.
    const AWKWARD: [f64; 12] =
        [0.0, -0.0, f64::NAN, f64::INFINITY, -f64::INFINITY, 5e-324, -2.5, 1.0, 3.0e-300, 7.0, -1.0, 0.3];

    /// The lanes' bits, every NaN as one (x86 makes a fresh NaN negative and passes on an
    /// operand's, so a NaN's sign depends on operand order, which IEEE leaves open).
    fn bits(x: [f64; LANES]) -> [u64; LANES] {
        x.map(|x| if x.is_nan() { f64::NAN.to_bits() } else { x.to_bits() })
    }

    /// Lanes whose sum depends on the order of addition: (1 + 1e-16) + (−1 + 1e-16) is 2e-16,
    /// ((1 + 1e-16) − 1) + 1e-16 is 1e-16.
    const ORDER: [f64; LANES] = [1.0, 1e-16, -1.0, 1e-16];

    /// `x` made a valid input of `whole_and_fraction`.
    fn in_range(x: [f64; LANES]) -> [f64; LANES] {
        x.map(|x| if x.is_nan() { 0.5 } else { x.abs().min(1e9) + 0.25 })
    }

    /// Every operation of backend `V` on every pair of awkward inputs, as bits.
    fn results<V: Lanes>(token: V::Token) -> Vec<[u64; LANES]> {
        let mut out = Vec::new();
        for i in 0..AWKWARD.len() {
            let a: [f64; LANES] = std::array::from_fn(|k| AWKWARD[(i + k) % AWKWARD.len()]);
            for j in 0..AWKWARD.len() {
                let b: [f64; LANES] = std::array::from_fn(|k| AWKWARD[(j + 3 * k) % AWKWARD.len()]);
                let (x, y) = (V::from_array(token, a), V::from_array(token, b));
                let order = V::from_array(token, ORDER);
                let mask = |m: V::Mask| m.to_array().map(u64::from);
                out.extend([
                    bits((x + y).to_array()),
                    bits((x - y).to_array()),
                    bits((x * y).to_array()),
                    bits((x / y).to_array()),
                    bits((x + b[0]).to_array()),
                    bits((x - b[0]).to_array()),
                    bits((x * b[0]).to_array()),
                    bits((x / b[0]).to_array()),
                    bits((-x).to_array()),
                    bits(x.sqrt().to_array()),
                    bits(x.recip().to_array()),
                    bits(x.abs().to_array()),
                    bits(x.max(y).to_array()),
                    bits(x.min(y).to_array()),
                    bits(x.clamp(-1.0, 2.0).to_array()),
                    bits(x.copysign(y).to_array()),
                    mask(x.ge(y)),
                    mask(x.lt(y)),
                    mask(x.le(y)),
                    mask(x.ge(y).and(x.le(y))),
                    [u64::from(x.ge(y).all()), u64::from(x.abs().ge(V::splat(token, 0.0)).all()), 0, 0],
                    bits(x.ge(y).select(x, y).to_array()),
                    bits(V::horizontal_sums(x, y, x * y, order).to_array()),
                ]);
                let (whole, fraction) = V::from_array(token, in_range(a)).whole_and_fraction();
                out.push(whole.map(|w| w as u64));
                out.push(bits(fraction.to_array()));
                let rows = [&a, &b, &[1.0, 2.0, 3.0, 4.0], &[-5.0, -6.0, -7.0, -8.0]];
                out.extend(V::transpose(token, rows).map(|column| bits(column.to_array())));
                let mut stored = [0.0; LANES + 2];
                x.store(&mut stored, 1);
                out.push(bits(V::load(token, &stored, 1).to_array()));
            }
        }
        out
    }

    /// What each operation must give, lane by lane, written with scalar `f64` operations.
    fn reference() -> Vec<[u64; LANES]> {
        let lanes = |f: &dyn Fn(usize) -> f64| bits(std::array::from_fn(f));
        let mut out = Vec::new();
        for i in 0..AWKWARD.len() {
            let a: [f64; LANES] = std::array::from_fn(|k| AWKWARD[(i + k) % AWKWARD.len()]);
            for j in 0..AWKWARD.len() {
                let b: [f64; LANES] = std::array::from_fn(|k| AWKWARD[(j + 3 * k) % AWKWARD.len()]);
                let max = |x: f64, y: f64| if y > x { y } else { x };
                let min = |x: f64, y: f64| if y < x { y } else { x };
                let flags = |f: &dyn Fn(usize) -> bool| std::array::from_fn(|k| u64::from(f(k)));
                let sums = |v: [f64; LANES]| (v[0] + v[1]) + (v[2] + v[3]);
                let prod: [f64; LANES] = std::array::from_fn(|k| a[k] * b[k]);
                out.extend([
                    lanes(&|k| a[k] + b[k]),
                    lanes(&|k| a[k] - b[k]),
                    lanes(&|k| a[k] * b[k]),
                    lanes(&|k| a[k] / b[k]),
                    lanes(&|k| a[k] + b[0]),
                    lanes(&|k| a[k] - b[0]),
                    lanes(&|k| a[k] * b[0]),
                    lanes(&|k| a[k] / b[0]),
                    lanes(&|k| -a[k]),
                    lanes(&|k| a[k].sqrt()),
                    lanes(&|k| 1.0 / a[k]),
                    lanes(&|k| a[k].abs()),
                    lanes(&|k| max(a[k], b[k])),
                    lanes(&|k| min(a[k], b[k])),
                    lanes(&|k| a[k].clamp(-1.0, 2.0)),
                    lanes(&|k| a[k].copysign(b[k])),
                    flags(&|k| a[k] >= b[k]),
                    flags(&|k| a[k] < b[k]),
                    flags(&|k| a[k] <= b[k]),
                    flags(&|k| a[k] == b[k]),
                    [
                        u64::from((0..LANES).all(|k| a[k] >= b[k])),
                        u64::from(a.iter().all(|x| x.abs() >= 0.0)),
                        0,
                        0,
                    ],
                    lanes(&|k| if a[k] >= b[k] { a[k] } else { b[k] }),
                    bits([sums(a), sums(b), sums(prod), sums(ORDER)]),
                ]);
                let x = in_range(a);
                out.extend([x.map(|x| x.trunc() as i32 as u64), lanes(&|k| x[k] - x[k].trunc())]);
                let rows = [&a, &b, &[1.0, 2.0, 3.0, 4.0], &[-5.0, -6.0, -7.0, -8.0]];
                out.extend((0..LANES).map(|j| lanes(&|k| rows[k][j])));
                out.extend([bits(a)]);
            }
        }
        out
    }

    #[test]
    fn portable_lanes_are_the_scalar_operations_bit_for_bit() {
        assert_eq!(results::<F64x4>(()), reference());
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn sse2_lanes_are_the_scalar_operations_bit_for_bit() {
        assert_eq!(results::<Sse2x2>(()), reference());
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx_lanes_are_the_scalar_operations_bit_for_bit() {
        #[target_feature(enable = "avx")]
        fn avx_results(token: Avx) -> Vec<[u64; LANES]> {
            results::<Avx4>(token)
        }
        // on a processor without AVX there is nothing to hold together
        if let Some(token) = Avx::detect() {
            // SAFETY: the token shows the processor has AVX
            assert_eq!(unsafe { avx_results(token) }, reference());
        }
    }
}
