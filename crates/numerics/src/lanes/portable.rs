//! The portable backend: a plain `[f64; 4]` worked lane by lane.

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::{Lane, LaneMask, Lanes, LANES};

/// Four `f64` values operated on lane by lane, on any target.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(32))]
pub struct F64x4([f64; LANES]);

/// A lane-wise condition of [`F64x4`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mask4([bool; LANES]);

#[inline(always)]
fn map(a: [f64; LANES], f: impl Fn(f64) -> f64) -> [f64; LANES] {
    std::array::from_fn(|k| f(a[k]))
}

#[inline(always)]
fn zip(a: [f64; LANES], b: [f64; LANES], f: impl Fn(f64, f64) -> f64) -> [f64; LANES] {
    std::array::from_fn(|k| f(a[k], b[k]))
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
}

impl Lane for F64x4 {
    #[inline(always)]
    fn sqrt(self) -> Self {
        F64x4(map(self.0, f64::sqrt))
    }

    #[inline(always)]
    fn recip(self) -> Self {
        F64x4(map(self.0, |x| 1.0 / x))
    }

    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        self.max(F64x4::splat(lo)).min(F64x4::splat(hi))
    }
}

impl Lanes for F64x4 {
    type Token = ();
    type Mask = Mask4;

    #[inline(always)]
    fn splat(_: (), value: f64) -> Self {
        F64x4::splat(value)
    }

    #[inline(always)]
    fn from_array(_: (), values: [f64; LANES]) -> Self {
        F64x4(values)
    }

    #[inline(always)]
    fn load(_: (), values: &[f64], at: usize) -> Self {
        let mut out = [0.0; LANES];
        out.copy_from_slice(&values[at..at + LANES]);
        F64x4(out)
    }

    #[inline(always)]
    fn store(self, values: &mut [f64], at: usize) {
        values[at..at + LANES].copy_from_slice(&self.0);
    }

    #[inline(always)]
    fn to_array(self) -> [f64; LANES] {
        self.0
    }

    #[inline(always)]
    fn abs(self) -> Self {
        F64x4(map(self.0, f64::abs))
    }

    #[inline(always)]
    fn max(self, other: Self) -> Self {
        F64x4(zip(self.0, other.0, |a, b| if b > a { b } else { a }))
    }

    #[inline(always)]
    fn min(self, other: Self) -> Self {
        F64x4(zip(self.0, other.0, |a, b| if b < a { b } else { a }))
    }

    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        F64x4(zip(self.0, sign.0, f64::copysign))
    }

    #[inline(always)]
    fn ge(self, other: Self) -> Mask4 {
        Mask4(std::array::from_fn(|k| self.0[k] >= other.0[k]))
    }

    #[inline(always)]
    fn lt(self, other: Self) -> Mask4 {
        Mask4(std::array::from_fn(|k| self.0[k] < other.0[k]))
    }

    #[inline(always)]
    fn horizontal_sums(a: Self, b: Self, c: Self, d: Self) -> Self {
        let sum = |x: [f64; LANES]| (x[0] + x[1]) + (x[2] + x[3]);
        F64x4([sum(a.0), sum(b.0), sum(c.0), sum(d.0)])
    }

    #[inline(always)]
    fn transpose(_: (), rows: [&[f64; LANES]; LANES]) -> [Self; LANES] {
        std::array::from_fn(|j| F64x4(std::array::from_fn(|k| rows[k][j])))
    }

    #[inline(always)]
    fn whole_and_fraction(self) -> ([i32; LANES], Self) {
        let whole = self.0.map(|x| x as i32);
        (whole, F64x4(std::array::from_fn(|k| self.0[k] - whole[k] as f64)))
    }
}

impl LaneMask<F64x4> for Mask4 {
    #[inline(always)]
    fn select(self, if_true: F64x4, if_false: F64x4) -> F64x4 {
        F64x4(std::array::from_fn(|k| if self.0[k] { if_true.0[k] } else { if_false.0[k] }))
    }

    #[inline(always)]
    fn and(self, other: Mask4) -> Mask4 {
        Mask4(std::array::from_fn(|k| self.0[k] & other.0[k]))
    }

    #[inline(always)]
    fn all(self) -> bool {
        self.0.iter().all(|&m| m)
    }

    #[inline(always)]
    fn to_array(self) -> [bool; LANES] {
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

assign_ops_from_binary!(F64x4);
