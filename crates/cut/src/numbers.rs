//! How reports write numbers and counts for people (the text report of `c3dcut cut`, the
//! plot): every measured value with at least
//! [`MIN_SIGNIFICANT`] significant digits whatever its unit, a mean with the decimals its spread
//! needs, and counts with the right noun (`1 phase`, `2 phases`).
//!
//! The text reports, the plot's labels and the words of a flag all go through here, so a file
//! in metres (`0.7912`) reads as precisely as one in millimetres (`791.2`). JSON never does: it
//! keeps every digit of the `f64`, and so do CSV cells (the shortest text that reads back to
//! the same number), which are for programs.
//!
//! ```text
//! fmt(1496.938)  -> "1497"        fmt(0.791_23) -> "0.7912"
//! fmt(16.4839)   -> "16.48"       fmt(0.0)      -> "0"
//! mean_sd(419.85, 0.1985) -> ("419.85", "0.1985")
//! count(1, "phase", "phases") -> "1 phase"
//! ```

/// The fewest significant digits a reported number keeps.
pub const MIN_SIGNIFICANT: i32 = 4;

/// The SD, relative to its mean, below which [`mean_sd`] writes 0: the rounding of equal values
/// (`1.1 ± 2.4e-16`).
const NOISE: f64 = 1e-9;

/// The most decimals a number is given; below `10^-(MAX_DECIMALS - MIN_SIGNIFICANT + 1)` the
/// number is written in scientific notation instead.
const MAX_DECIMALS: i32 = 9;

/// The decimals that give `v` at least [`MIN_SIGNIFICANT`] significant digits (0 for zero, for
/// a value of 1000 or more, and for a value that is not finite), at most 9.
pub fn decimals(v: f64) -> usize {
    decimals_for(v, MIN_SIGNIFICANT)
}

/// The decimals that give `v` at least `digits` significant digits, at most 9.
fn decimals_for(v: f64, digits: i32) -> usize {
    if !v.is_finite() || v == 0.0 {
        return 0;
    }
    (digits - 1 - magnitude(v, digits)).clamp(0, MAX_DECIMALS) as usize
}

/// The power of ten of `v`'s first digit once rounded to `digits` significant digits
/// (`0.0099999` rounds to `0.01000`: −2, not −3). `v` is finite and not zero.
fn magnitude(v: f64, digits: i32) -> i32 {
    let m = v.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits - 1 - m);
    if (v.abs() * scale).round() >= 10f64.powi(digits) {
        m + 1
    } else {
        m
    }
}

/// Whether `v` is too small or too large for plain decimals: scientific notation then.
fn scientific(v: f64) -> bool {
    let a = v.abs();
    v.is_finite() && a != 0.0 && (a >= 1e15 || a < 10f64.powi(MIN_SIGNIFICANT - 1 - MAX_DECIMALS))
}

/// `v` with at least [`MIN_SIGNIFICANT`] significant digits: `1497`, `16.48`, `0.7912`,
/// `0.00001234`; `0` for zero; `1.234e-12` for what plain decimals cannot hold; `NaN`, `inf`.
pub fn fmt(v: f64) -> String {
    with_decimals(v, decimals(v))
}

/// `v` with `decimals` decimals, or in scientific notation with [`MIN_SIGNIFICANT`] digits when
/// plain decimals cannot hold it (see [`fmt`]). Negative zero is written `0`.
pub fn with_decimals(v: f64, decimals: usize) -> String {
    if scientific(v) {
        return format!("{:.*e}", (MIN_SIGNIFICANT - 1) as usize, v);
    }
    let text = format!("{v:.decimals$}");
    // `-0.00` (a tiny negative rounded away) reads as a sign that is not there.
    if text.starts_with('-') && text[1..].chars().all(|c| c == '0' || c == '.') {
        return text[1..].to_string();
    }
    text
}

/// A mean and its SD, as `(mean, sd)`: the SD with at least [`MIN_SIGNIFICANT`] significant
/// digits, the mean with as many decimals as it needs itself and at least down to the SD's
/// second significant digit, so that the spread can be read against it (`419.85 ± 0.1985`,
/// `0.51230 ± 0.0004000`).
pub fn mean_sd(mean: f64, sd: f64) -> (String, String) {
    // An SD below a billionth of the mean is the rounding of equal values, not a spread.
    let sd = if sd.abs() <= mean.abs() * NOISE {
        0.0
    } else {
        sd
    };
    let sd_decimals = if sd > 0.0 { decimals_for(sd, 2) } else { 0 };
    let sd_text = fmt(sd);
    let d = decimals(mean).max(sd_decimals);
    (with_decimals(mean, d), sd_text)
}

/// `n` and the noun: `1 phase`, `0 phases`, `3 phases`.
pub fn count(n: usize, singular: &str, plural: &str) -> String {
    format!("{n} {}", noun(n, singular, plural))
}

/// The noun for `n` of them: `singular` for exactly one, `plural` otherwise.
pub fn noun<'a>(n: usize, singular: &'a str, plural: &'a str) -> &'a str {
    if n == 1 {
        singular
    } else {
        plural
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_magnitude_keeps_four_significant_digits() {
        let cases = [
            (1496.938, "1497"),
            (420.0769, "420.1"),
            (16.4839, "16.48"),
            (2.3612, "2.361"),
            (0.791_23, "0.7912"),
            (0.020_04, "0.02004"),
            (0.000_123_46, "0.0001235"),
            (-0.5234, "-0.5234"),
            (123_456.7, "123457"),
            (0.0, "0"),
            (0.009_999_99, "0.01000"),
            (999.96, "1000"),
            (1.234e-12, "1.234e-12"),
            (2.5e20, "2.500e20"),
        ];
        for (v, want) in cases {
            assert_eq!(fmt(v), want, "{v}");
        }
        assert_eq!(fmt(f64::NAN), "NaN");
        assert_eq!(fmt(f64::INFINITY), "inf");
    }

    #[test]
    fn a_tiny_negative_rounds_to_an_unsigned_zero() {
        assert_eq!(with_decimals(-0.000_01, 2), "0.00");
        assert_eq!(with_decimals(-0.0, 0), "0");
    }

    #[test]
    fn a_mean_gets_the_decimals_of_its_spread() {
        assert_eq!(mean_sd(419.85, 0.1985), ("419.85".into(), "0.1985".into()));
        assert_eq!(
            mean_sd(0.5123, 0.0004),
            ("0.51230".into(), "0.0004000".into())
        );
        assert_eq!(mean_sd(2.5, 0.0), ("2.500".into(), "0".into()));
        assert_eq!(mean_sd(1.1, 2.4e-16), ("1.100".into(), "0".into()));
        assert_eq!(mean_sd(1521.13, 16.53), ("1521".into(), "16.53".into()));
    }

    #[test]
    fn counts_of_one_are_singular() {
        assert_eq!(count(1, "phase", "phases"), "1 phase");
        assert_eq!(count(0, "phase", "phases"), "0 phases");
        assert_eq!(count(2, "boundary", "boundaries"), "2 boundaries");
    }
}
