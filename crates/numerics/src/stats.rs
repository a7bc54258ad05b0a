//! Descriptive statistics over sampled signals.

/// Arithmetic mean; `NaN` for an empty slice.
pub fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

/// Root mean square; `NaN` for an empty slice.
pub fn rms(values: &[f64]) -> f64 {
    (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt()
}

/// Largest absolute value; 0 for an empty slice.
pub fn max_abs(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// The `q`-quantile (0 ≤ q ≤ 1) with linear interpolation between order statistics
/// (the definition numpy and MATLAB's `quantile` default to for `q` in [0, 1]: index `q·(n-1)`).
/// `NaN` for an empty slice. Works on a copy; NaNs order last.
pub fn quantile(values: &[f64], q: f64) -> f64 {
    quantile_in_place(&mut values.to_vec(), q)
}

/// [`quantile`] of `values`, reordering them in place: the one or two order statistics it needs
/// are selected (O(n)) instead of the whole slice sorted, with the same result bit for bit.
pub fn quantile_in_place(values: &mut [f64], q: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let (lower, upper, fraction) = order_statistics(values.len(), q);
    let (_, &mut low, above) = values.select_nth_unstable_by(lower, f64::total_cmp);
    // the next order statistic is the least of those above the lower one
    let high = if upper == lower { low } else { above.iter().copied().min_by(f64::total_cmp).unwrap_or(low) };
    low + (high - low) * fraction
}

/// [`quantile`] on an already sorted slice.
pub fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let (lower, upper, fraction) = order_statistics(sorted.len(), q);
    sorted[lower] + (sorted[upper] - sorted[lower]) * fraction
}

/// The two order statistics (0-based) the `q`-quantile of `len` values lies between, and its
/// fraction of the way from the first to the second.
fn order_statistics(len: usize, q: f64) -> (usize, usize, f64) {
    let position = q.clamp(0.0, 1.0) * (len - 1) as f64;
    let lower = position.floor() as usize;
    (lower, position.ceil() as usize, position - lower as f64)
}

/// The standard normal distribution's quantile Φ⁻¹(p) for p in (0, 1), by Acklam's rational
/// approximation (relative error below 1.2e-9 over the whole range); ±∞ at 0 and 1, NaN outside.
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.38357751867269e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e1,
        1.615858368580409e2,
        -1.556989798598866e2,
        6.680131188771972e1,
        -1.328068155288572e1,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [7.784695709041462e-3, 3.224671290700398e-1, 2.445134137142996, 3.754408661907416];
    const LOW: f64 = 0.02425;
    if !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if p == 0.0 {
        return f64::NEG_INFINITY;
    }
    if p == 1.0 {
        return f64::INFINITY;
    }
    let tail = |q: f64| {
        let r = (-2.0 * q.ln()).sqrt();
        (((((C[0] * r + C[1]) * r + C[2]) * r + C[3]) * r + C[4]) * r + C[5])
            / ((((D[0] * r + D[1]) * r + D[2]) * r + D[3]) * r + 1.0)
    };
    if p < LOW {
        tail(p)
    } else if p > 1.0 - LOW {
        -tail(1.0 - p)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_quantiles_match_the_tables() {
        // Φ⁻¹ of the standard normal tables (Abramowitz & Stegun 26.2.2 / Table 26.5), 7 digits
        for (p, z) in [
            (0.5, 0.0),
            (0.975, 1.959964),
            (0.1, -1.281552),
            (0.99, 2.326348),
            (1e-6, -4.753424),
            (0.02, -2.053749),
        ] {
            let got = normal_quantile(p);
            assert!((got - z).abs() <= 6e-7, "p {p}: {got} vs {z}");
            // and the quantile is the inverse of its own symmetric partner
            assert!((normal_quantile(1.0 - p) + got).abs() <= 1e-9 * got.abs().max(1.0), "p {p}");
        }
        assert_eq!(normal_quantile(0.0), f64::NEG_INFINITY);
        assert!(normal_quantile(1.5).is_nan());
    }

    #[test]
    fn quantile_matches_linear_interpolation_definition() {
        // numpy.quantile([1, 2, 3, 4], 0.25) = 1.75
        assert!((quantile(&[4.0, 1.0, 3.0, 2.0], 0.25) - 1.75).abs() < 1e-15);
        assert_eq!(quantile(&[5.0], 0.9), 5.0);
    }

    proptest::proptest! {
        #[test]
        fn selecting_gives_the_sorted_quantile_bit_for_bit(
            values in proptest::collection::vec(proptest::num::f64::ANY, 0..60),
            q in 0.0f64..=1.0,
        ) {
            let mut sorted = values.clone();
            sorted.sort_by(f64::total_cmp);
            let expected = if values.is_empty() { f64::NAN } else { quantile_sorted(&sorted, q) };
            let got = quantile_in_place(&mut values.clone(), q);
            // a NaN's payload after arithmetic is the compiler's choice of operand order
            if expected.is_nan() {
                proptest::prop_assert!(got.is_nan());
            } else {
                proptest::prop_assert_eq!(got.to_bits(), expected.to_bits());
            }
        }
    }

    #[test]
    fn rms_of_sine_is_amplitude_over_root_two() {
        let n = 1000;
        let x: Vec<f64> =
            (0..n).map(|i| 3.0 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).sin()).collect();
        assert!((rms(&x) - 3.0 / 2f64.sqrt()).abs() < 1e-12);
    }
}
