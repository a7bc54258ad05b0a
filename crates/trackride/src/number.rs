//! Numbers in the text files a run writes (timeseries.csv, a sweep's results.csv): the shortest
//! decimal that reads back to the same `f64`, laid out as Rust's `Display` does (plain decimals for
//! magnitudes from 1e-4 to 1e15, `LowerExp` outside), so a file is identical between runs and
//! reads back exactly.
//!
//! The digits come from Żmij (the `zmij` crate, a Schubfach descendant), which finds the same
//! shortest, closest digit string as the standard library's Grisu-with-Dragon fallback (but for
//! exact ties, see the tests) at a fraction of its cost: the formatting machinery of `core::fmt`
//! spent about 800 instructions a value, most of a default run's time, and Ryū about 250.

/// Appends `v` in the shortest form that reads back to the same `f64` (see the module docs);
/// zero of either sign is `0`.
#[inline]
pub fn write_number(out: &mut String, v: f64) {
    // most values: Żmij lays them out as wanted but for an integer's `.0`
    if (1e-4..1e15).contains(&v.abs()) {
        let mut buffer = zmij::Buffer::new();
        let shortest = buffer.format_finite(v);
        out.push_str(shortest.strip_suffix(".0").unwrap_or(shortest));
    } else {
        write_number_outside_plain(out, v);
    }
}

/// Bytes [`put_number`] may write from where it starts: the longest number (24 bytes) and the slack
/// its fixed-size copies reach past it.
pub const NUMBER_ROOM: usize = 32;

/// [`write_number`] into `line` from `at`, which has [`NUMBER_ROOM`] bytes from there; returns
/// where the number ends. `scratch` holds the rare number not written plain (see
/// [`write_number`]'s range) on its way. Where a `String` grows by a call to `memcpy` a number,
/// this copies the text in two fixed-size moves that overlap, as a timeseries row of 54 numbers is
/// written 30 000 times in a default run.
#[inline]
pub fn put_number(line: &mut [u8], at: usize, v: f64, scratch: &mut String) -> usize {
    let room = &mut line[at..at + NUMBER_ROOM];
    let length = if (1e-4..1e15).contains(&v.abs()) {
        let mut buffer = zmij::Buffer::new();
        let shortest = buffer.format_finite(v);
        put_short(room, shortest.strip_suffix(".0").unwrap_or(shortest).as_bytes())
    } else {
        scratch.clear();
        write_number_outside_plain(scratch, v);
        put_short(room, scratch.as_bytes())
    };
    at + length
}

/// Copies `text` (at most 24 bytes) to the start of `room`: its first and last eight or sixteen
/// bytes, which overlap, or byte by byte under eight. Returns its length.
#[inline(always)]
fn put_short(room: &mut [u8], text: &[u8]) -> usize {
    let n = text.len();
    if n >= 16 {
        room[..16].copy_from_slice(&text[..16]);
        room[n - 16..n].copy_from_slice(&text[n - 16..]);
    } else if n >= 8 {
        room[..8].copy_from_slice(&text[..8]);
        room[n - 8..n].copy_from_slice(&text[n - 8..]);
    } else {
        room[..n].copy_from_slice(text);
    }
    n
}

/// [`write_number`] of zero, a value not finite, or one whose magnitude is outside 1e-4..1e15.
#[inline(never)]
fn write_number_outside_plain(out: &mut String, v: f64) {
    if v == 0.0 {
        out.push('0');
        return;
    }
    if !v.is_finite() {
        use std::fmt::Write as _;
        let _ = write!(out, "{v}");
        return;
    }
    // `Display` writes these with an exponent; so does Żmij but for the bands 1e-5..1e-4 and
    // 1e15..1e16, which it writes plain: only those are taken apart and laid out again. Żmij
    // writes plain exactly when its shortest digits d have 1e-5 ≤ d < 1e16, which is when
    // 1e-5 ≤ |v| < 1e16: 1e16 is a double, and 1e-5 lies inside the nearest double's rounding
    // interval, so no other double's shortest digits reach either bound from the other side
    let mut buffer = zmij::Buffer::new();
    let shortest = buffer.format_finite(v);
    if (1e-5..1e16).contains(&v.abs()) {
        let (digits, point) = Digits::parse(shortest);
        if v < 0.0 {
            out.push('-');
        }
        digits.write_exponent(out, point);
    } else if v.abs() >= 1e16 {
        // `d.ddde+N`: the exponent's sign is the one byte dropped
        let plus = shortest.bytes().position(|b| b == b'+').unwrap_or(shortest.len());
        out.push_str(&shortest[..plus]);
        out.push_str(shortest.get(plus + 1..).unwrap_or(""));
    } else {
        out.push_str(shortest);
    }
}

/// The significant digits of a shortest representation, without leading or trailing zeros.
struct Digits {
    bytes: [u8; 24],
    len: usize,
}

impl Digits {
    /// Splits Żmij's text (`1.25e-7`, `0.001`, `12.5`, `3.0`, `1e+16`, with or without a sign) into
    /// its digits and the decimal point's position: the value is `0.d₁d₂… × 10^point`.
    fn parse(text: &str) -> (Self, i32) {
        let text = text.trim_start_matches('-');
        let (mantissa, exponent) = match text.split_once('e') {
            Some((m, e)) => (m, e.trim_start_matches('+').parse::<i32>().unwrap_or(0)),
            None => (text, 0),
        };
        let (whole, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
        let mut point = whole.len() as i32 + exponent;
        let mut digits = Digits { bytes: [0; 24], len: 0 };
        let mut leading = true;
        for &b in whole.as_bytes().iter().chain(fraction.as_bytes()) {
            if leading && b == b'0' {
                point -= 1;
                continue;
            }
            leading = false;
            if digits.len < digits.bytes.len() {
                digits.bytes[digits.len] = b;
                digits.len += 1;
            }
        }
        while digits.len > 1 && digits.bytes[digits.len - 1] == b'0' {
            digits.len -= 1;
        }
        (digits, point)
    }

    fn as_str(&self) -> &str {
        std::str::from_utf8(&self.bytes[..self.len]).unwrap_or("0")
    }

    /// `d.ddde-7` or `de16`.
    fn write_exponent(&self, out: &mut String, point: i32) {
        let digits = self.as_str();
        out.push_str(&digits[..1]);
        if digits.len() > 1 {
            out.push('.');
            out.push_str(&digits[1..]);
        }
        let exponent = point - 1;
        out.push('e');
        if exponent < 0 {
            out.push('-');
        }
        // a double's decimal exponent has at most three digits
        let magnitude = exponent.unsigned_abs();
        for (place, always) in [(100, false), (10, false), (1, true)] {
            if always || magnitude >= place {
                out.push(char::from(b'0' + (magnitude / place % 10) as u8));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The layout the files have always had, by the standard library's own formatting.
    fn by_std(v: f64) -> String {
        if v == 0.0 {
            "0".to_string()
        } else if (1e-4..1e15).contains(&v.abs()) {
            format!("{v}")
        } else {
            format!("{v:e}")
        }
    }

    fn ours(v: f64) -> String {
        let mut s = String::new();
        write_number(&mut s, v);
        s
    }

    /// What [`put_number`] writes, and that it wrote nothing past the room it was given.
    fn put(v: f64) -> String {
        let mut line = vec![b'#'; 3 + NUMBER_ROOM + 5];
        let mut scratch = String::new();
        let end = put_number(&mut line, 3, v, &mut scratch);
        assert!(line[..3].iter().chain(&line[3 + NUMBER_ROOM..]).all(|&b| b == b'#'), "{v:?}");
        String::from_utf8(line[3..end].to_vec()).unwrap()
    }

    /// Every length a number takes (1 to 24 bytes) and every layout: the same text as
    /// [`write_number`], which the tests below hold to the standard library's.
    #[test]
    fn put_number_writes_what_write_number_writes() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut lengths = std::collections::BTreeSet::new();
        let fixed = [0.0, -0.0, 1.0, -7.0, 0.5, 1e-4, 1.5e-5, -2.5e-7, 1e15, 3e20, f64::MAX, 5e-324];
        let drawn = (0..100_000).map(|_| {
            let digits = 10f64.powi(rng.random_range(0..17));
            let v = (rng.random_range(-1.0..1.0) * digits).round() / digits
                * 10f64.powi(rng.random_range(-9..18));
            if rng.random_bool(0.1) {
                f64::from_bits(rng.random::<u64>())
            } else {
                v
            }
        });
        for v in fixed.into_iter().chain([f64::NAN, f64::INFINITY, f64::NEG_INFINITY]).chain(drawn) {
            let text = put(v);
            assert_eq!(text, ours(v), "{v:?}");
            lengths.insert(text.len());
        }
        assert_eq!(lengths, (1..=24).collect(), "every length from 1 to 24 bytes");
    }

    #[test]
    fn numbers_round_trip_and_stay_short() {
        for v in [0.0, -0.0, 1.0, -2.5e-7, 9.81, 1e-4, 123456.789, 3e20, f64::MIN_POSITIVE, 1.0 / 3.0] {
            let s = ours(v);
            assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
            assert!(s.len() <= 24, "{s}");
        }
    }

    #[test]
    fn edges_of_the_layout_match_the_standard_library() {
        let edges = [
            1e-4,
            0.99999999999999e-4,
            1e15,
            999999999999999.9,
            1e16,
            f64::from_bits(1e16f64.to_bits() - 1),
            1e-5,
            f64::from_bits(1e-5f64.to_bits() - 1),
            f64::from_bits(1e-5f64.to_bits() + 1),
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            0.1,
            0.3,
            100.0,
            1e14,
            123.0,
            1.5e-7,
            2.0f64.powi(60),
            f64::EPSILON,
            -7.0e22,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for v in edges {
            assert_eq!(ours(v), by_std(v), "{v:?}");
            assert_eq!(ours(-v), by_std(-v), "{:?}", -v);
        }
    }

    /// `v` written as the standard library writes it, or, where the exact value lies half way
    /// between two shortest decimals (755400863784801.25: .2 or .3), the other one of them: Żmij
    /// (like Python's `repr`) takes the even digit, the standard library rounds half up. Either
    /// reads back to `v`.
    fn assert_same_or_tie(v: f64) {
        let (ours, std) = (ours(v), by_std(v));
        if ours == std {
            return;
        }
        let what = format!("{:?}: {ours} against {std}", v.to_bits());
        assert_eq!(ours.parse::<f64>().unwrap(), v, "{what}");
        assert_eq!(ours.len(), std.len(), "{what}");
        let differing: Vec<usize> =
            ours.bytes().zip(std.bytes()).enumerate().filter(|(_, (a, b))| a != b).map(|(i, _)| i).collect();
        let last_digit = ours.find('e').unwrap_or(ours.len()) - 1;
        assert_eq!(differing, [last_digit], "{what}");
        let (a, b) = (ours.as_bytes()[last_digit], std.as_bytes()[last_digit]);
        assert!(a % 2 == 0 && b == a + 1, "{what}");
    }

    /// Every bit pattern class: uniform bits cover all exponents, the scaled draws the values a
    /// run writes (metres, radians, m/s², N); each must equal the standard library's text.
    #[test]
    fn random_values_match_the_standard_library() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for _ in 0..200_000 {
            let bits = f64::from_bits(rng.random::<u64>());
            let scaled = rng.random_range(-1.0..1.0) * 10f64.powi(rng.random_range(-8..9));
            let rounded = (scaled * 1e3).round() / 1e3;
            for v in [bits, scaled, rounded] {
                if v.is_finite() {
                    assert_same_or_tie(v);
                }
            }
        }
    }
}
