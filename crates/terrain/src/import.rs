//! Courses from CSV text: header `s,z` (the same elevation under both tracks) or
//! `s,z_left,z_right`, metres, `s` strictly increasing.
//!
//! Blank lines and lines starting with `#` are skipped; extra columns are ignored. When the `s`
//! values are evenly spaced (every step within 1e-6 relative of the mean step) the samples are used
//! as they are; otherwise the course is resampled by linear interpolation onto a uniform grid from
//! the first to the last `s` with the *smallest* step of the file (rounded so the grid ends on the
//! last `s`), so no measured detail is lost; the vehicle model needs a uniform grid for its O(1)
//! queries.

use crate::error::{require_positive, TerrainError};
use crate::profile::{Profile, TrackProfile, MAX_LENGTH, MAX_SAMPLES};

/// m, the largest elevation (either sign) a course may have: more than any ground on Earth.
pub const MAX_ELEVATION: f64 = 1e4;

/// Parses a course. `gauge` (m) is the lateral distance of the track lines. Errors carry the
/// 1-based line number (the header is line 1 when the file starts with it).
///
/// ```
/// let course = terrain::import::parse_csv("s,z\n0,0\n1,0.5\n2,0\n", 2.2).unwrap();
/// assert_eq!(course.right.elevation(1.0), 0.5);
/// ```
pub fn parse_csv(text: &str, gauge: f64) -> Result<Profile, TerrainError> {
    require_positive("gauge", gauge)?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines.next().ok_or_else(|| TerrainError::csv(1, "the file is empty"))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |name: &str| names.iter().position(|n| *n == name);
    let s_col = find("s").ok_or_else(|| {
        TerrainError::csv(
            header_line,
            format!("no column 's' in header '{header}' (expected s,z or s,z_left,z_right)"),
        )
    })?;
    let (left_col, right_col) = match (find("z_left"), find("z_right"), find("z")) {
        (Some(l), Some(r), _) => (l, r),
        (None, None, Some(z)) => (z, z),
        (Some(_), None, _) => {
            return Err(TerrainError::csv(header_line, "column 'z_left' without 'z_right'"))
        }
        (None, Some(_), _) => {
            return Err(TerrainError::csv(header_line, "column 'z_right' without 'z_left'"))
        }
        (None, None, None) => {
            return Err(TerrainError::csv(
                header_line,
                format!("no elevation column in header '{header}' (expected z, or z_left and z_right)"),
            ))
        }
    };
    let mut s = Vec::new();
    let mut left = Vec::new();
    let mut right = Vec::new();
    // the smallest step and the line it ends on: an uneven course is resampled at it
    let mut smallest: Option<(f64, usize)> = None;
    for (line, text) in lines {
        let cells: Vec<&str> = text.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            return Err(TerrainError::csv(
                line,
                format!("expected {} cells as in the header, found {}", names.len(), cells.len()),
            ));
        }
        let cell = |col: usize| -> Result<f64, TerrainError> {
            let value: f64 = cells[col].parse().map_err(|_| {
                TerrainError::csv(line, format!("column '{}': '{}' is not a number", names[col], cells[col]))
            })?;
            if !value.is_finite() {
                return Err(TerrainError::csv(
                    line,
                    format!("column '{}': '{}' is not finite", names[col], cells[col]),
                ));
            }
            // s is bounded by the course length below; an elevation beyond ±10 km is no ground
            // (a stray exponent) and would overflow every measure of the course to inf
            if col != s_col && value.abs() > MAX_ELEVATION {
                return Err(TerrainError::csv(
                    line,
                    format!("column '{}': {value:?} m is beyond ±{MAX_ELEVATION:?} m", names[col]),
                ));
            }
            Ok(value)
        };
        let position = cell(s_col)?;
        if let Some(&previous) = s.last() {
            if position == previous {
                return Err(TerrainError::csv(line, format!("duplicate s = {position} m")));
            }
            if position < previous {
                return Err(TerrainError::csv(
                    line,
                    format!("s = {position} m is not increasing (previous row has {previous} m)"),
                ));
            }
        }
        if let Some(&first) = s.first() {
            if position - first > MAX_LENGTH {
                return Err(TerrainError::csv(
                    line,
                    format!(
                        "s = {position:?} m is more than {MAX_LENGTH:?} m after the first row's {first:?} m, \
                         longer than a course may be"
                    ),
                ));
            }
            let step = position - s[s.len() - 1];
            if smallest.is_none_or(|(d, _)| step < d) {
                smallest = Some((step, line));
            }
        }
        s.push(position);
        left.push(cell(left_col)?);
        right.push(cell(right_col)?);
    }
    if s.len() < 2 {
        return Err(TerrainError::csv(
            header_line,
            format!("fewer than two rows of data ({} found)", s.len()),
        ));
    }
    let span = s[s.len() - 1] - s[0];
    if let Some((step, line)) = smallest.filter(|(step, _)| span / step + 1.0 > MAX_SAMPLES as f64) {
        if !is_even(&s) {
            return Err(TerrainError::csv(
                line,
                format!(
                    "a step of {step:?} m in uneven rows: resampling {span:?} m at it would be more than \
                     {MAX_SAMPLES:.0e} samples; space the rows evenly or further apart"
                ),
            ));
        }
    }
    let (ds, left, right) = to_uniform_grid(&s, left, right);
    Ok(Profile { gauge, left: TrackProfile::new(s[0], ds, left), right: TrackProfile::new(s[0], ds, right) })
}

/// Whether every step is within 1e-6 relative of the mean step.
fn is_even(s: &[f64]) -> bool {
    let mean_step = (s[s.len() - 1] - s[0]) / (s.len() - 1) as f64;
    s.windows(2).all(|w| ((w[1] - w[0]) - mean_step).abs() <= 1e-6 * mean_step)
}

/// The samples on a uniform grid (spacing, left, right): unchanged when already evenly spaced.
fn to_uniform_grid(s: &[f64], left: Vec<f64>, right: Vec<f64>) -> (f64, Vec<f64>, Vec<f64>) {
    let span = s[s.len() - 1] - s[0];
    let mean_step = span / (s.len() - 1) as f64;
    let min_step = s.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
    if is_even(s) {
        return (mean_step, left, right);
    }
    let intervals = (span / min_step).ceil() as usize;
    let ds = span / intervals as f64;
    let resample = |z: &[f64]| -> Vec<f64> {
        let mut out = Vec::with_capacity(intervals + 1);
        let mut j = 0;
        for i in 0..=intervals {
            let x = s[0] + i as f64 * ds;
            while j + 2 < s.len() && s[j + 1] < x {
                j += 1;
            }
            let f = ((x - s[j]) / (s[j + 1] - s[j])).clamp(0.0, 1.0);
            out.push(z[j] + (z[j + 1] - z[j]) * f);
        }
        out
    };
    let (l, r) = (resample(&left), resample(&right));
    (ds, l, r)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        parse_csv(text, 2.0).unwrap_err().to_string()
    }

    #[test]
    fn both_header_forms_load() {
        let p = parse_csv("s,z_left,z_right\n10,0,1\n10.5,2,3\n11,4,5\n", 2.5).unwrap();
        assert_eq!((p.left.start(), p.left.spacing(), p.left.end()), (10.0, 0.5, 11.0));
        assert_eq!(p.right.samples(), &[1.0, 3.0, 5.0]);
        assert_eq!(p.gauge, 2.5);
        let p = parse_csv("# measured\nz,s\n1,0\n2,1\n", 2.0).unwrap();
        assert_eq!(p.left.samples(), p.right.samples());
    }

    #[test]
    fn uneven_spacing_is_resampled_at_the_smallest_step() {
        let p = parse_csv("s,z\n0,0\n0.5,0.5\n2,2\n", 2.0).unwrap();
        assert_eq!(p.left.spacing(), 0.5);
        assert_eq!(p.left.samples(), &[0.0, 0.5, 1.0, 1.5, 2.0]);
    }

    #[test]
    fn errors_name_the_line() {
        assert_eq!(err("s,z\n0,1\n1,x\n"), "line 3: column 'z': 'x' is not a number");
        assert_eq!(err("s,z\n0,1\n1,NaN\n"), "line 3: column 'z': 'NaN' is not finite");
        assert_eq!(err("s,z\n0,1\n0,2\n"), "line 3: duplicate s = 0 m");
        assert!(err("s,z\n0,1\n2,1\n1,2\n").starts_with("line 4: s = 1 m is not increasing"));
        assert!(err("s,z\n0,1\n1\n").starts_with("line 3: expected 2 cells"));
        assert!(err("s,height\n0,1\n").starts_with("line 1: no elevation column"));
        assert!(err("x,z\n0,1\n").starts_with("line 1: no column 's'"));
        assert!(err("s,z_left\n0,1\n").starts_with("line 1: column 'z_left' without"));
        assert!(err("s,z\n0,1\n").starts_with("line 1: fewer than two rows"));
        assert_eq!(err(""), "line 1: the file is empty");
    }

    #[test]
    fn a_course_too_long_or_too_fine_to_hold_is_refused_at_its_line() {
        // -1e308 to 1e308 spans more than f64 holds; an even course with the step 1e308 m
        assert!(err("s,z\n-1e308,0\n1e308,0\n").starts_with("line 3: s = 1e308 m is more than"));
        assert!(err("s,z\n0,0\n1e308,0\n2e308,0\n").starts_with("line 3: s = "));
        // uneven, resampled at the 1 µm step: 1e13 samples
        let e = err("s,z\n0,0\n0.000001,0\n# gap\n1e7,0\n");
        assert!(e.starts_with("line 5: s = 10000000.0 m is more than 1000000.0 m"), "{e}");
        let e = err("s,z\n0,0\n0.000001,0\n1e3,0\n");
        assert!(e.starts_with("line 3: a step of 1e-6 m in uneven rows"), "{e}");
        assert_eq!(err("s,z\n0,0\n1,1e308\n"), "line 3: column 'z': 1e308 m is beyond ±10000.0 m");
        // an even course of tiny steps is kept as it is
        assert_eq!(parse_csv("s,z\n0,0\n1e-300,0\n2e-300,0\n", 2.0).unwrap().left.samples().len(), 3);
    }
}
