//! The x86-64 backends: two SSE2 registers (every x86-64 processor), one AVX register (where
//! [`Avx::detect`] finds it).
//!
//! Each operation is the one instruction (or the fixed short sequence) whose lane-wise result is
//! the definition in [`super::Lanes`]: `max`/`min` take their operands in the order that returns
//! `self` on a tie or a NaN, comparisons are the ordered ones (false with a NaN).

use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

use super::{Lane, LaneMask, Lanes, LANES};

/// Four lanes in two SSE2 registers (lanes 0–1, 2–3).
#[derive(Debug, Clone, Copy)]
pub struct Sse2x2([__m128d; 2]);

/// A lane-wise condition of [`Sse2x2`]: all ones where it holds.
#[derive(Debug, Clone, Copy)]
pub struct Sse2Mask([__m128d; 2]);

/// Proof that this processor has AVX: the token an [`Avx4`] is made from.
#[derive(Debug, Clone, Copy)]
pub struct Avx(());

impl Avx {
    /// The token, when the processor has AVX.
    pub fn detect() -> Option<Avx> {
        std::arch::is_x86_feature_detected!("avx").then_some(Avx(()))
    }
}

/// Four lanes in one AVX register. Made only from an [`Avx`] token, so one exists only on a
/// processor with AVX; its operations are fast only inlined into code compiled with
/// `#[target_feature(enable = "avx")]`.
#[derive(Debug, Clone, Copy)]
pub struct Avx4(__m256d);

/// A lane-wise condition of [`Avx4`]: all ones where it holds.
#[derive(Debug, Clone, Copy)]
pub struct AvxMask(__m256d);

const SIGN: f64 = -0.0;

#[inline(always)]
fn four_at(values: &[f64], at: usize) -> &[f64; LANES] {
    values[at..at + LANES].try_into().expect("four lanes")
}

#[inline(always)]
fn four_at_mut(values: &mut [f64], at: usize) -> &mut [f64; LANES] {
    (&mut values[at..at + LANES]).try_into().expect("four lanes")
}

// ---- SSE2 ----
//
// SAFETY (every `unsafe` below that calls an SSE2 instruction): SSE2 is part of x86-64.

impl Sse2x2 {
    #[inline(always)]
    fn each(self, f: impl Fn(__m128d) -> __m128d) -> Self {
        Sse2x2([f(self.0[0]), f(self.0[1])])
    }

    #[inline(always)]
    fn pair(self, other: Self, f: impl Fn(__m128d, __m128d) -> __m128d) -> Self {
        Sse2x2([f(self.0[0], other.0[0]), f(self.0[1], other.0[1])])
    }
}

impl Lane for Sse2x2 {
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.each(|a| unsafe { _mm_sqrt_pd(a) })
    }

    #[inline(always)]
    fn recip(self) -> Self {
        self.each(|a| unsafe { _mm_div_pd(_mm_set1_pd(1.0), a) })
    }

    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        self.max(Self::splat((), lo)).min(Self::splat((), hi))
    }
}

impl Lanes for Sse2x2 {
    type Token = ();
    type Mask = Sse2Mask;

    #[inline(always)]
    fn splat(_: (), value: f64) -> Self {
        Sse2x2([unsafe { _mm_set1_pd(value) }; 2])
    }

    #[inline(always)]
    fn from_array(_: (), values: [f64; LANES]) -> Self {
        unsafe { Sse2x2([_mm_set_pd(values[1], values[0]), _mm_set_pd(values[3], values[2])]) }
    }

    #[inline(always)]
    fn load(_: (), values: &[f64], at: usize) -> Self {
        let v = four_at(values, at);
        // and `v` holds four f64, read unaligned
        unsafe { Sse2x2([_mm_loadu_pd(v.as_ptr()), _mm_loadu_pd(v.as_ptr().add(2))]) }
    }

    #[inline(always)]
    fn store(self, values: &mut [f64], at: usize) {
        let v = four_at_mut(values, at);
        // and `v` holds four f64, written unaligned
        unsafe {
            _mm_storeu_pd(v.as_mut_ptr(), self.0[0]);
            _mm_storeu_pd(v.as_mut_ptr().add(2), self.0[1]);
        }
    }

    #[inline(always)]
    fn to_array(self) -> [f64; LANES] {
        let mut out = [0.0; LANES];
        self.store(&mut out, 0);
        out
    }

    #[inline(always)]
    fn abs(self) -> Self {
        self.each(|a| unsafe { _mm_andnot_pd(_mm_set1_pd(SIGN), a) })
    }

    #[inline(always)]
    fn max(self, other: Self) -> Self {
        // MAXPD returns its second operand unless the first is greater
        other.pair(self, |o, s| unsafe { _mm_max_pd(o, s) })
    }

    #[inline(always)]
    fn min(self, other: Self) -> Self {
        other.pair(self, |o, s| unsafe { _mm_min_pd(o, s) })
    }

    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        self.pair(sign, |m, s| unsafe {
            let sign_bit = _mm_set1_pd(SIGN);
            _mm_or_pd(_mm_andnot_pd(sign_bit, m), _mm_and_pd(sign_bit, s))
        })
    }

    #[inline(always)]
    fn ge(self, other: Self) -> Sse2Mask {
        Sse2Mask(self.pair(other, |a, b| unsafe { _mm_cmpge_pd(a, b) }).0)
    }

    #[inline(always)]
    fn lt(self, other: Self) -> Sse2Mask {
        Sse2Mask(self.pair(other, |a, b| unsafe { _mm_cmplt_pd(a, b) }).0)
    }

    #[inline(always)]
    fn horizontal_sums(a: Self, b: Self, c: Self, d: Self) -> Self {
        // [x0 + x1, y0 + y1] from the low halves, the same from the high ones, then their sum
        let pair_sums =
            |x: __m128d, y: __m128d| unsafe { _mm_add_pd(_mm_unpacklo_pd(x, y), _mm_unpackhi_pd(x, y)) };
        let sums =
            |x: Self, y: Self| unsafe { _mm_add_pd(pair_sums(x.0[0], y.0[0]), pair_sums(x.0[1], y.0[1])) };
        Sse2x2([sums(a, b), sums(c, d)])
    }

    #[inline(always)]
    fn transpose(_: (), rows: [&[f64; LANES]; LANES]) -> [Self; LANES] {
        // lanes 0–1 of each column from rows 0 and 1, lanes 2–3 from rows 2 and 3
        unsafe {
            // and each row holds four f64, read unaligned
            let pair = |row: &[f64; LANES]| (_mm_loadu_pd(row.as_ptr()), _mm_loadu_pd(row.as_ptr().add(2)));
            let ((r0a, r0b), (r1a, r1b)) = (pair(rows[0]), pair(rows[1]));
            let ((r2a, r2b), (r3a, r3b)) = (pair(rows[2]), pair(rows[3]));
            [
                Sse2x2([_mm_unpacklo_pd(r0a, r1a), _mm_unpacklo_pd(r2a, r3a)]),
                Sse2x2([_mm_unpackhi_pd(r0a, r1a), _mm_unpackhi_pd(r2a, r3a)]),
                Sse2x2([_mm_unpacklo_pd(r0b, r1b), _mm_unpacklo_pd(r2b, r3b)]),
                Sse2x2([_mm_unpackhi_pd(r0b, r1b), _mm_unpackhi_pd(r2b, r3b)]),
            ]
        }
    }

    #[inline(always)]
    fn whole_and_fraction(self) -> ([i32; LANES], Self) {
        let mut whole = [0; LANES];
        let fraction = unsafe {
            let (low, high) = (_mm_cvttpd_epi32(self.0[0]), _mm_cvttpd_epi32(self.0[1]));
            // and `whole` holds four i32, written unaligned
            _mm_storeu_si128(whole.as_mut_ptr().cast(), _mm_unpacklo_epi64(low, high));
            Sse2x2([
                _mm_sub_pd(self.0[0], _mm_cvtepi32_pd(low)),
                _mm_sub_pd(self.0[1], _mm_cvtepi32_pd(high)),
            ])
        };
        (whole, fraction)
    }
}

impl LaneMask<Sse2x2> for Sse2Mask {
    #[inline(always)]
    fn select(self, if_true: Sse2x2, if_false: Sse2x2) -> Sse2x2 {
        let pick =
            |m: __m128d, t: __m128d, f: __m128d| unsafe { _mm_or_pd(_mm_and_pd(m, t), _mm_andnot_pd(m, f)) };
        Sse2x2([pick(self.0[0], if_true.0[0], if_false.0[0]), pick(self.0[1], if_true.0[1], if_false.0[1])])
    }

    #[inline(always)]
    fn and(self, other: Self) -> Self {
        unsafe { Sse2Mask([_mm_and_pd(self.0[0], other.0[0]), _mm_and_pd(self.0[1], other.0[1])]) }
    }

    #[inline(always)]
    fn all(self) -> bool {
        unsafe { _mm_movemask_pd(_mm_and_pd(self.0[0], self.0[1])) == 0b11 }
    }

    #[inline(always)]
    fn to_array(self) -> [bool; LANES] {
        let (low, high) = unsafe { (_mm_movemask_pd(self.0[0]), _mm_movemask_pd(self.0[1])) };
        [low & 1 != 0, low & 2 != 0, high & 1 != 0, high & 2 != 0]
    }
}

macro_rules! sse2_op {
    ($trait:ident, $method:ident, $instruction:ident) => {
        impl $trait for Sse2x2 {
            type Output = Sse2x2;
            #[inline(always)]
            fn $method(self, rhs: Sse2x2) -> Sse2x2 {
                self.pair(rhs, |a, b| unsafe { $instruction(a, b) })
            }
        }
        impl $trait<f64> for Sse2x2 {
            type Output = Sse2x2;
            #[inline(always)]
            fn $method(self, rhs: f64) -> Sse2x2 {
                self.each(|a| unsafe { $instruction(a, _mm_set1_pd(rhs)) })
            }
        }
    };
}

sse2_op!(Add, add, _mm_add_pd);
sse2_op!(Sub, sub, _mm_sub_pd);
sse2_op!(Mul, mul, _mm_mul_pd);
sse2_op!(Div, div, _mm_div_pd);

impl Neg for Sse2x2 {
    type Output = Sse2x2;
    #[inline(always)]
    fn neg(self) -> Sse2x2 {
        self.each(|a| unsafe { _mm_xor_pd(a, _mm_set1_pd(SIGN)) })
    }
}

assign_ops_from_binary!(Sse2x2);

// ---- AVX ----
//
// SAFETY (every `unsafe` below that calls an AVX instruction): an `Avx4` or `AvxMask` exists only
// made from an `Avx` token or from another one, and a token only where `Avx::detect` found AVX.

impl Lane for Avx4 {
    #[inline(always)]
    fn sqrt(self) -> Self {
        Avx4(unsafe { _mm256_sqrt_pd(self.0) })
    }

    #[inline(always)]
    fn recip(self) -> Self {
        Avx4(unsafe { _mm256_div_pd(_mm256_set1_pd(1.0), self.0) })
    }

    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        Avx4(unsafe { _mm256_min_pd(_mm256_set1_pd(hi), _mm256_max_pd(_mm256_set1_pd(lo), self.0)) })
    }
}

impl Lanes for Avx4 {
    type Token = Avx;
    type Mask = AvxMask;

    #[inline(always)]
    fn splat(_: Avx, value: f64) -> Self {
        Avx4(unsafe { _mm256_set1_pd(value) })
    }

    #[inline(always)]
    fn from_array(_: Avx, values: [f64; LANES]) -> Self {
        Avx4(unsafe { _mm256_loadu_pd(values.as_ptr()) })
    }

    #[inline(always)]
    fn load(_: Avx, values: &[f64], at: usize) -> Self {
        let v = four_at(values, at);
        // and `v` holds four f64, read unaligned
        Avx4(unsafe { _mm256_loadu_pd(v.as_ptr()) })
    }

    #[inline(always)]
    fn store(self, values: &mut [f64], at: usize) {
        let v = four_at_mut(values, at);
        // and `v` holds four f64, written unaligned
        unsafe { _mm256_storeu_pd(v.as_mut_ptr(), self.0) }
    }

    #[inline(always)]
    fn to_array(self) -> [f64; LANES] {
        let mut out = [0.0; LANES];
        self.store(&mut out, 0);
        out
    }

    #[inline(always)]
    fn abs(self) -> Self {
        Avx4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(SIGN), self.0) })
    }

    #[inline(always)]
    fn max(self, other: Self) -> Self {
        // VMAXPD returns its second operand unless the first is greater
        Avx4(unsafe { _mm256_max_pd(other.0, self.0) })
    }

    #[inline(always)]
    fn min(self, other: Self) -> Self {
        Avx4(unsafe { _mm256_min_pd(other.0, self.0) })
    }

    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        Avx4(unsafe {
            let sign_bit = _mm256_set1_pd(SIGN);
            _mm256_or_pd(_mm256_andnot_pd(sign_bit, self.0), _mm256_and_pd(sign_bit, sign.0))
        })
    }

    #[inline(always)]
    fn ge(self, other: Self) -> AvxMask {
        AvxMask(unsafe { _mm256_cmp_pd::<_CMP_GE_OQ>(self.0, other.0) })
    }

    #[inline(always)]
    fn lt(self, other: Self) -> AvxMask {
        AvxMask(unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, other.0) })
    }

    #[inline(always)]
    fn horizontal_sums(a: Self, b: Self, c: Self, d: Self) -> Self {
        Avx4(unsafe {
            // [a0+a1, b0+b1, a2+a3, b2+b3] and the same of c, d; then low halves plus high halves
            let (ab, cd) = (_mm256_hadd_pd(a.0, b.0), _mm256_hadd_pd(c.0, d.0));
            let low = _mm256_permute2f128_pd::<0x20>(ab, cd);
            let high = _mm256_permute2f128_pd::<0x31>(ab, cd);
            _mm256_add_pd(low, high)
        })
    }

    #[inline(always)]
    fn transpose(_: Avx, rows: [&[f64; LANES]; LANES]) -> [Self; LANES] {
        unsafe {
            // and each row holds four f64, read unaligned
            let [r0, r1, r2, r3] = rows.map(|row| _mm256_loadu_pd(row.as_ptr()));
            // [r0[0], r1[0], r0[2], r1[2]] and so on, then the 128-bit halves recombined
            let (low01, high01) = (_mm256_unpacklo_pd(r0, r1), _mm256_unpackhi_pd(r0, r1));
            let (low23, high23) = (_mm256_unpacklo_pd(r2, r3), _mm256_unpackhi_pd(r2, r3));
            [
                Avx4(_mm256_permute2f128_pd::<0x20>(low01, low23)),
                Avx4(_mm256_permute2f128_pd::<0x20>(high01, high23)),
                Avx4(_mm256_permute2f128_pd::<0x31>(low01, low23)),
                Avx4(_mm256_permute2f128_pd::<0x31>(high01, high23)),
            ]
        }
    }

    #[inline(always)]
    fn whole_and_fraction(self) -> ([i32; LANES], Self) {
        let mut whole = [0; LANES];
        let fraction = unsafe {
            let cells = _mm256_cvttpd_epi32(self.0);
            // and `whole` holds four i32, written unaligned
            _mm_storeu_si128(whole.as_mut_ptr().cast(), cells);
            Avx4(_mm256_sub_pd(self.0, _mm256_cvtepi32_pd(cells)))
        };
        (whole, fraction)
    }
}

impl LaneMask<Avx4> for AvxMask {
    #[inline(always)]
    fn select(self, if_true: Avx4, if_false: Avx4) -> Avx4 {
        Avx4(unsafe { _mm256_blendv_pd(if_false.0, if_true.0, self.0) })
    }

    #[inline(always)]
    fn and(self, other: Self) -> Self {
        AvxMask(unsafe { _mm256_and_pd(self.0, other.0) })
    }

    #[inline(always)]
    fn all(self) -> bool {
        unsafe { _mm256_movemask_pd(self.0) == 0b1111 }
    }

    #[inline(always)]
    fn to_array(self) -> [bool; LANES] {
        let bits = unsafe { _mm256_movemask_pd(self.0) };
        std::array::from_fn(|k| bits & (1 << k) != 0)
    }
}

macro_rules! avx_op {
    ($trait:ident, $method:ident, $instruction:ident) => {
        impl $trait for Avx4 {
            type Output = Avx4;
            #[inline(always)]
            fn $method(self, rhs: Avx4) -> Avx4 {
                Avx4(unsafe { $instruction(self.0, rhs.0) })
            }
        }
        impl $trait<f64> for Avx4 {
            type Output = Avx4;
            #[inline(always)]
            fn $method(self, rhs: f64) -> Avx4 {
                Avx4(unsafe { $instruction(self.0, _mm256_set1_pd(rhs)) })
            }
        }
    };
}

avx_op!(Add, add, _mm256_add_pd);
avx_op!(Sub, sub, _mm256_sub_pd);
avx_op!(Mul, mul, _mm256_mul_pd);
avx_op!(Div, div, _mm256_div_pd);

impl Neg for Avx4 {
    type Output = Avx4;
    #[inline(always)]
    fn neg(self) -> Avx4 {
        Avx4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(SIGN)) })
    }
}

assign_ops_from_binary!(Avx4);
