//! The cubic smooth step, 3t² − 2t³ of t clamped to [0, 1]: a weight that rises from 0 to 1 with
//! no step in it or in its slope at either end, for fading a term in where a hard switch would make
//! an energy (and the force that is its gradient) jump.

use crate::lanes::Lane;

/// 3t² − 2t³ of `t` clamped to [0, 1], and its slope 6t(1 − t) times `per` (what t is per unit of
/// the variable the caller differentiates by; 0 outside [0, 1]); on one value (`f64`) or on lanes.
#[inline(always)]
pub fn smooth_step<T: Lane>(t: T, per: T) -> (T, T) {
    let t = t.clamp(0.0, 1.0);
    // −t + 3 is 3 − t, one rounding either way
    (t * t * ((-t + 3.0) - t), t * 6.0 * (-t + 1.0) * per)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::{F64x4, Lanes};

    /// 0 and 1 at the ends with a level slope there, ½ in the middle, the slope the derivative of
    /// the value (central differences), and the lanes the same bits.
    #[test]
    fn rises_from_0_to_1_with_level_ends() {
        assert_eq!(smooth_step(-0.3, 1.0), (0.0, 0.0));
        assert_eq!(smooth_step(1.7, 1.0), (1.0, 0.0));
        assert_eq!(smooth_step(0.5, 1.0).0, 0.5);
        let h = 1e-6;
        for k in 1..20 {
            let t = k as f64 / 20.0;
            let numeric = (smooth_step(t + h, 1.0).0 - smooth_step(t - h, 1.0).0) / (2.0 * h);
            assert!((smooth_step(t, 2.0).1 - 2.0 * numeric).abs() < 1e-8, "at {t}");
        }
        let ts = [-0.1, 0.2, 0.75, 1.3];
        let (w, dw) = smooth_step(F64x4::new(ts), F64x4::splat(3.0));
        for (k, &t) in ts.iter().enumerate() {
            assert_eq!((w.to_array()[k], dw.to_array()[k]), smooth_step(t, 3.0));
        }
    }
}
