//! Comparing phases with each other: time normalisation, mean and SD
//! curves, and how typical each phase is.

use serde::Serialize;

use crate::gaps::{fill_all, find_gaps};
use crate::result::Phase;
use crate::Error;

/// The usual number of points of a time-normalised cycle (0 to 100 %).
pub const DEFAULT_POINTS: usize = 101;

/// Phases on a common time base, and how each deviates from their mean.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Points per normalised phase (from 0 % to 100 % inclusive).
    pub points: usize,
    /// Mean curve over the phases, `points` long.
    pub mean: Vec<f64>,
    /// Sample standard deviation curve (0 with a single phase).
    pub sd: Vec<f64>,
    /// One entry per compared phase.
    pub phases: Vec<PhaseComparison>,
    /// Phase number (1-based) with the smallest RMS deviation from the mean.
    pub most_typical: Option<usize>,
    /// Phase number (1-based) with the largest RMS deviation from the mean.
    pub least_typical: Option<usize>,
}

/// How one phase compares with the mean curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseComparison {
    /// Phase number (1-based).
    pub phase: usize,
    /// RMS difference from the mean curve, in signal units.
    pub rms: f64,
    /// Pearson correlation with the mean curve; `None` when either curve is
    /// flat.
    pub correlation: Option<f64>,
    /// The normalised curve itself.
    pub curve: Vec<f64>,
}

/// Resamples `d[start..=end]` to `points` evenly spaced points by linear
/// interpolation; invalid samples are bridged linearly first. `None` when the
/// range is outside `d` or holds no valid sample.
pub fn normalize(d: &[f64], start: usize, end: usize, points: usize) -> Option<Vec<f64>> {
    let slice = d.get(start..=end)?;
    let valid: Vec<bool> = slice.iter().map(|v| v.is_finite()).collect();
    if !valid.iter().any(|&v| v) || points < 2 {
        return None;
    }
    let y = fill_all(slice, &find_gaps(&valid));
    let last = y.len() - 1;
    Some(
        (0..points)
            .map(|k| {
                let s = k as f64 * last as f64 / (points - 1) as f64;
                let i = (s.floor() as usize).min(last);
                let frac = s - i as f64;
                let a = y.get(i).copied().unwrap_or(f64::NAN);
                let b = y.get(i + 1).copied().unwrap_or(a);
                a + (b - a) * frac
            })
            .collect(),
    )
}

/// Normalises every phase of `d` to `points` points and compares each with
/// the mean curve.
///
/// # Errors
/// [`Error::InvalidParameter`] when `points < 2`, [`Error::PhaseOutOfBounds`]
/// when a phase does not fit `d`.
pub fn compare(d: &[f64], phases: &[Phase], points: usize) -> Result<Comparison, Error> {
    if points < 2 {
        return Err(Error::InvalidParameter {
            name: "points",
            value: points as f64,
            expected: ">= 2",
        });
    }
    let mut curves = Vec::new();
    for p in phases {
        if p.end >= d.len() || p.start > p.end {
            return Err(Error::PhaseOutOfBounds {
                end: p.end,
                len: d.len(),
            });
        }
        if let Some(c) = normalize(d, p.start, p.end, points) {
            curves.push((p.phase, c));
        }
    }
    let m = curves.len() as f64;
    let mean: Vec<f64> = (0..points)
        .map(|k| curves.iter().filter_map(|(_, c)| c.get(k)).sum::<f64>() / m)
        .collect();
    let sd: Vec<f64> = (0..points)
        .map(|k| {
            if curves.len() < 2 {
                return 0.0;
            }
            let mu = mean.get(k).copied().unwrap_or(0.0);
            let ss: f64 = curves
                .iter()
                .filter_map(|(_, c)| c.get(k))
                .map(|v| (v - mu).powi(2))
                .sum();
            (ss / (m - 1.0)).sqrt()
        })
        .collect();
    let mut out: Vec<PhaseComparison> = curves
        .into_iter()
        .map(|(phase, curve)| {
            let rms = (curve
                .iter()
                .zip(&mean)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                / points as f64)
                .sqrt();
            PhaseComparison {
                phase,
                rms,
                correlation: pearson(&curve, &mean),
                curve,
            }
        })
        .collect();
    out.sort_by_key(|c| c.phase);
    let most_typical = out
        .iter()
        .min_by(|a, b| a.rms.total_cmp(&b.rms))
        .map(|c| c.phase);
    let least_typical = out
        .iter()
        .max_by(|a, b| a.rms.total_cmp(&b.rms))
        .map(|c| c.phase);
    Ok(Comparison {
        points,
        mean,
        sd,
        phases: out,
        most_typical,
        least_typical,
    })
}

fn pearson(a: &[f64], b: &[f64]) -> Option<f64> {
    let n = a.len() as f64;
    let ma = a.iter().sum::<f64>() / n;
    let mb = b.iter().sum::<f64>() / n;
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma).powi(2);
        sbb += (y - mb).powi(2);
    }
    let r = sab / (saa * sbb).sqrt();
    r.is_finite().then_some(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_keeps_the_ends_and_bridges_gaps() {
        let d = [0.0, 1.0, f64::NAN, 3.0, 4.0];
        let c = normalize(&d, 0, 4, 9).unwrap();
        assert_eq!(c.first(), Some(&0.0));
        assert_eq!(c.last(), Some(&4.0));
        assert!(c
            .iter()
            .zip(0..)
            .all(|(v, k)| (v - k as f64 * 0.5).abs() < 1e-12));
        assert_eq!(normalize(&d, 3, 9, 9), None);
        assert_eq!(normalize(&[f64::NAN; 3], 0, 2, 9), None);
    }
}
