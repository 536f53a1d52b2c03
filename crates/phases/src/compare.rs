//! Comparing phases with each other: time normalisation, mean and SD
//! curves, how typical each phase is, which phases are outliers, and the
//! spread of the per-phase statistics.
//!
//! The outlier rule: with at least [`MIN_PHASES_FOR_OUTLIERS`] compared
//! phases, a phase is an outlier when its RMS distance from the mean curve is
//! above `median + 3 × 1.4826 × MAD` of all the phases' distances (the MAD
//! scaled to estimate an SD, so this is about "3 SD above typical") **and**
//! above [`OUTLIER_FLOOR`] of the mean curve's range, so that a perfectly
//! steady movement, whose distances are all tiny, has no outlier at all.

use crate::config::Boundary;
use crate::error::Error;
use crate::gaps::{fill_all, find_gaps};
use crate::metrics::{build_phases, SampleInfo};
use crate::result::Phase;
use crate::stats::median;

/// The usual number of points of a time-normalised cycle (0 to 100 %).
pub const DEFAULT_POINTS: usize = 101;

/// Fewer compared phases than this never give an outlier: there is no
/// "typical" to stand out from.
pub const MIN_PHASES_FOR_OUTLIERS: usize = 4;

/// How many scaled MADs above the median distance an outlier lies.
pub const OUTLIER_MADS: f64 = 3.0;

/// The smallest distance that can be an outlier, as a fraction of the mean
/// curve's range (max − min).
pub const OUTLIER_FLOOR: f64 = 0.05;

/// The factor that scales a MAD to estimate an SD (for normal data).
pub const MAD_TO_SD: f64 = 1.4826;

/// The outlier rule in words, for reports (the `outlier_rule` of a [`Comparison`]).
pub const OUTLIER_RULE: &str = "rms_from_mean > median + 3 x 1.4826 x MAD of the phases' \
     rms_from_mean, and > 5% of the mean curve's range (needs at least 4 phases)";

/// Phases on a common time base, and how each deviates from their mean: the
/// one comparison schema of the workspace (the `comparison` of `c3dcut cut
/// --json` is this type serialised, field for field).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Comparison {
    /// Points per normalised phase (from 0 % to 100 % inclusive).
    pub points: usize,
    /// Mean curve over the phases, `points` long (empty without a signal,
    /// see [`Comparison::of_durations`]).
    pub mean: Vec<f64>,
    /// Sample standard deviation curve (0 with a single phase; empty without
    /// a signal).
    pub sd: Vec<f64>,
    /// One entry per compared phase, by phase number.
    pub phases: Vec<PhaseComparison>,
    /// The outliers' phase numbers, in order.
    pub outliers: Vec<usize>,
    /// The distance above which a phase is an outlier (see the module docs);
    /// `None` with too few phases to tell.
    pub outlier_threshold: Option<f64>,
    /// The outlier rule in words: [`OUTLIER_RULE`].
    pub outlier_rule: &'static str,
    /// Phase number (1-based) with the smallest RMS deviation from the mean.
    pub most_typical: Option<usize>,
    /// Phase number (1-based) with the largest RMS deviation from the mean.
    pub least_typical: Option<usize>,
    /// Mean, SD and CV of the durations and of max / min / mean across the
    /// phases.
    pub spread: PhaseSpread,
}

impl Comparison {
    /// A comparison of phases with no signal to compare (phases cut at a
    /// file's events, say): only the spread of their `durations` (seconds),
    /// no curves, no outliers.
    pub fn of_durations(points: usize, durations: &[f64]) -> Comparison {
        let none = Spread::of([]);
        Comparison {
            points,
            mean: Vec::new(),
            sd: Vec::new(),
            phases: Vec::new(),
            outliers: Vec::new(),
            outlier_threshold: None,
            outlier_rule: OUTLIER_RULE,
            most_typical: None,
            least_typical: None,
            spread: PhaseSpread {
                duration_s: Spread::of(durations.iter().copied()),
                max: none,
                min: none,
                mean: none,
            },
        }
    }

    /// The entry of phase number `phase`, if it was compared.
    pub fn phase(&self, phase: usize) -> Option<&PhaseComparison> {
        self.phases.iter().find(|p| p.phase == phase)
    }
}

/// How one phase compares with the mean curve.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PhaseComparison {
    /// Phase number (1-based).
    pub phase: usize,
    /// RMS difference from the mean curve, in signal units.
    pub rms_from_mean: f64,
    /// Pearson correlation with the mean curve; `None` when either curve is
    /// flat.
    pub correlation: Option<f64>,
    /// The normalised curve itself (not serialised: reports keep the mean
    /// and SD curves).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub curve: Vec<f64>,
    /// Whether `rms_from_mean` is beyond the outlier rule (see the module docs).
    pub outlier: bool,
}

/// Mean, sample standard deviation and coefficient of variation of one
/// per-phase statistic.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Spread {
    /// How many phases had a finite value.
    pub n: usize,
    /// Arithmetic mean (`NaN` when `n` is 0).
    pub mean: f64,
    /// Sample standard deviation (0 for a single value, `NaN` for none).
    pub sd: f64,
    /// `sd / |mean|`; `None` when the mean is 0 or undefined.
    pub cv: Option<f64>,
}

impl Spread {
    /// The spread of the finite `values`.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Spread {
        let v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        let n = v.len();
        if n == 0 {
            return Spread {
                n,
                mean: f64::NAN,
                sd: f64::NAN,
                cv: None,
            };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n < 2 {
            0.0
        } else {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        };
        let cv = sd / mean.abs();
        Spread {
            n,
            mean,
            sd,
            cv: cv.is_finite().then_some(cv),
        }
    }
}

/// How much the phases' durations and statistics vary.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PhaseSpread {
    /// Of [`Phase::duration_s`].
    pub duration_s: Spread,
    /// Of [`Phase::max`].
    pub max: Spread,
    /// Of [`Phase::min`].
    pub min: Spread,
    /// Of [`Phase::mean`].
    pub mean: Spread,
}

/// The spread of the durations and of max / min / mean across `phases`.
pub fn spread(phases: &[Phase]) -> PhaseSpread {
    PhaseSpread {
        duration_s: Spread::of(phases.iter().map(|p| p.duration_s)),
        max: Spread::of(phases.iter().map(|p| p.max)),
        min: Spread::of(phases.iter().map(|p| p.min)),
        mean: Spread::of(phases.iter().map(|p| p.mean)),
    }
}

/// Builds the phases between given boundaries (0-based sample indices, in
/// increasing order) with the same statistics and gap flags as
/// [`detect`](crate::detect), for boundaries found elsewhere (e.g. a file's
/// own foot-strike events). Phase `k` runs from `bounds[k - 1]` to
/// `bounds[k]` inclusive and is numbered `k`; a phase with no valid sample,
/// or whose boundaries are out of order or outside `d`, is left out (its
/// number is not reused). Gaps longer than `max_gap_frames` flag the phase.
pub fn phases_between(
    d: &[f64],
    rate_hz: f64,
    bounds: &[usize],
    boundary: Boundary,
    max_gap_frames: usize,
) -> Vec<Phase> {
    let valid: Vec<bool> = d.iter().map(|v| v.is_finite()).collect();
    let interpolated = vec![false; d.len()];
    let info = SampleInfo {
        signal: d,
        valid: &valid,
        interpolated: &interpolated,
        max_gap_frames,
    };
    let mut warnings = Vec::new();
    build_phases(&info, bounds, rate_hz, boundary, None, &mut warnings)
        .into_iter()
        .filter(|p| p.start < p.end)
        .collect()
}

/// The distance above which a phase is an outlier, from all the phases'
/// distances and the mean curve (see the module docs); `None` with fewer
/// than [`MIN_PHASES_FOR_OUTLIERS`] distances.
pub fn outlier_threshold(rms: &[f64], mean_curve: &[f64]) -> Option<f64> {
    let mut v: Vec<f64> = rms.iter().copied().filter(|x| x.is_finite()).collect();
    if v.len() < MIN_PHASES_FOR_OUTLIERS {
        return None;
    }
    let med = median(&mut v)?;
    let mut dev: Vec<f64> = v.iter().map(|x| (x - med).abs()).collect();
    let mad = median(&mut dev)?;
    let (lo, hi) = mean_curve
        .iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let floor = if hi >= lo {
        OUTLIER_FLOOR * (hi - lo)
    } else {
        0.0
    };
    Some((med + OUTLIER_MADS * MAD_TO_SD * mad).max(floor))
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
/// the mean curve; the spread is that of the `phases`' statistics
/// ([`spread`]).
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
    for phase in phases {
        if phase.end >= d.len() || phase.start > phase.end {
            return Err(Error::PhaseOutOfBounds {
                end: phase.end,
                len: d.len(),
            });
        }
        if let Some(curve) = normalize(d, phase.start, phase.end, points) {
            curves.push((phase.phase, curve));
        }
    }
    let count = curves.len() as f64;
    let mean: Vec<f64> = (0..points)
        .map(|k| curves.iter().filter_map(|(_, c)| c.get(k)).sum::<f64>() / count)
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
            (ss / (count - 1.0)).sqrt()
        })
        .collect();
    let mut compared: Vec<PhaseComparison> = curves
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
                rms_from_mean: rms,
                correlation: pearson(&curve, &mean),
                curve,
                outlier: false,
            }
        })
        .collect();
    compared.sort_by_key(|c| c.phase);
    let rms: Vec<f64> = compared.iter().map(|c| c.rms_from_mean).collect();
    let outlier_threshold = outlier_threshold(&rms, &mean);
    if let Some(t) = outlier_threshold {
        for c in &mut compared {
            c.outlier = c.rms_from_mean > t;
        }
    }
    let most_typical = compared
        .iter()
        .min_by(|a, b| a.rms_from_mean.total_cmp(&b.rms_from_mean))
        .map(|c| c.phase);
    let least_typical = compared
        .iter()
        .max_by(|a, b| a.rms_from_mean.total_cmp(&b.rms_from_mean))
        .map(|c| c.phase);
    let outliers = compared
        .iter()
        .filter(|c| c.outlier)
        .map(|c| c.phase)
        .collect();
    Ok(Comparison {
        points,
        mean,
        sd,
        phases: compared,
        outliers,
        outlier_threshold,
        outlier_rule: OUTLIER_RULE,
        most_typical,
        least_typical,
        spread: spread(phases),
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

    #[test]
    fn spread_is_mean_sd_and_cv() {
        let s = Spread::of([1.0, 2.0, 3.0, f64::NAN]);
        assert_eq!(s.n, 3);
        assert_eq!(s.mean, 2.0);
        assert_eq!(s.sd, 1.0);
        assert_eq!(s.cv, Some(0.5));
        assert_eq!(Spread::of([0.0, 0.0]).cv, None);
        assert_eq!(Spread::of([4.0]).sd, 0.0);
        assert!(Spread::of([]).mean.is_nan());
    }

    #[test]
    fn one_far_distance_is_the_only_outlier() {
        let curve: Vec<f64> = (0..101).map(f64::from).collect();
        // Typical distances 1.0 ± 0.1, one at 20: the range is 100, the floor 5.
        let rms = [1.0, 1.1, 0.9, 1.05, 20.0, 0.95];
        let t = outlier_threshold(&rms, &curve).unwrap();
        assert!(t > 1.1 && t < 20.0, "{t}");
        // Identical phases: MAD 0, and the floor keeps tiny differences from counting.
        let t = outlier_threshold(&[1e-9, 2e-9, 1e-9, 3e-9], &curve).unwrap();
        assert_eq!(t, 5.0);
        assert_eq!(outlier_threshold(&[1.0, 9.0, 1.0], &curve), None);
    }

    #[test]
    fn phases_between_given_boundaries_have_the_detector_statistics() {
        let d: Vec<f64> = (0..31).map(|i| f64::from(i % 10)).collect();
        let p = phases_between(&d, 10.0, &[0, 10, 20, 30], Boundary::Min, 0);
        assert_eq!(p.len(), 3);
        assert_eq!(
            (p[1].phase, p[1].start, p[1].end, p[1].frames),
            (2, 10, 20, 11)
        );
        assert_eq!((p[1].max, p[1].min), (9.0, 0.0));
        assert_eq!(p[1].duration_s, 1.0);
        // Out of order or out of range boundaries give no phase.
        assert!(phases_between(&d, 10.0, &[20, 10, 40], Boundary::Min, 0).is_empty());
    }
}
