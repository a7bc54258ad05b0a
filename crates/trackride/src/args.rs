//! Parsing of flag values the way the CLI documents them, with errors that name the flag.
//!
//! Flags that take numbers are declared as strings (with `allow_hyphen_values`, so `--x0 -0.01,0,0`
//! works as typed) and parsed here, so every bad value gets the same one-line message.

use anyhow::Result;

use crate::error::usage;

/// The vehicle preset a flag (or scenario key) names, with the list of presets when unknown.
pub fn vehicle_preset(flag: &str, name: &str) -> Result<vehicle::VehicleParams> {
    Ok(scenario::model::vehicle_preset(flag, name)?)
}

/// A whole number from `low` to `high`.
pub fn count(flag: &str, text: &str, low: usize, high: usize) -> Result<usize> {
    match text.trim().parse::<usize>() {
        Ok(n) if (low..=high).contains(&n) => Ok(n),
        _ => Err(usage(format!("{flag}: expected a whole number from {low} to {high}, got '{text}'"))),
    }
}

/// A finite number.
pub fn number(flag: &str, text: &str) -> Result<f64> {
    let value: f64 = text.trim().parse().map_err(|_| usage(format!("{flag}: '{text}' is not a number")))?;
    if !value.is_finite() {
        return Err(usage(format!("{flag}: '{text}' is not finite")));
    }
    Ok(value)
}

/// A finite number > 0.
pub fn positive(flag: &str, text: &str) -> Result<f64> {
    let value = number(flag, text)?;
    if value <= 0.0 {
        return Err(usage(format!("{flag}: must be positive, got {text}")));
    }
    Ok(value)
}

/// A finite number ≥ 0.
pub fn non_negative(flag: &str, text: &str) -> Result<f64> {
    let value = number(flag, text)?;
    if value < 0.0 {
        return Err(usage(format!("{flag}: must not be negative, got {text}")));
    }
    Ok(value)
}

/// A comma-separated list of finite numbers, e.g. `0.1,-2,3e-3`.
pub fn list(flag: &str, text: &str) -> Result<Vec<f64>> {
    if text.trim().is_empty() {
        return Err(usage(format!("{flag}: empty list")));
    }
    text.split(',')
        .enumerate()
        .map(|(i, item)| {
            if item.trim().is_empty() {
                return Err(usage(format!("{flag}: item {} of '{text}' is empty", i + 1)));
            }
            number(flag, item).map_err(|_| {
                usage(format!("{flag}: item {} of '{text}' ('{item}') is not a finite number", i + 1))
            })
        })
        .collect()
}

/// Exactly `n` comma-separated numbers.
pub fn list_of(flag: &str, text: &str, n: usize) -> Result<Vec<f64>> {
    let values = list(flag, text)?;
    if values.len() != n {
        return Err(usage(format!(
            "{flag}: expected {n} comma-separated values, got {} in '{text}'",
            values.len()
        )));
    }
    Ok(values)
}

/// One value for all three axes, or three values `X,Y,Z`.
pub fn per_axis(flag: &str, text: &str) -> Result<[f64; 3]> {
    let values = list(flag, text)?;
    match values.as_slice() {
        [v] => Ok([*v; 3]),
        [x, y, z] => Ok([*x, *y, *z]),
        _ => Err(usage(format!(
            "{flag}: expected one value or three (X,Y,Z), got {} in '{text}'",
            values.len()
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_lists_parse() {
        assert_eq!(per_axis("--x0", "-0.01,0,0").unwrap(), [-0.01, 0.0, 0.0]);
        assert_eq!(per_axis("--k", "5").unwrap(), [5.0; 3]);
    }

    #[test]
    fn errors_name_the_flag() {
        for bad in ["1,,2", "a", "nan", "1,2", "inf"] {
            let err = per_axis("--x0", bad).unwrap_err().to_string();
            assert!(err.starts_with("--x0:"), "{err}");
        }
    }
}
