//! Stage 1, clean and despike: work on `sign * signal` (so boundaries are
//! always minima), take the robust extremes, and mark as invalid every
//! sample far from the median of its 5-sample neighbourhood, when such a
//! sample is short against the signal's own period.

use crate::config::RobustOptions;
use crate::error::Error;
use crate::gaps::{fill_all, find_gaps};
use crate::period::estimate_period;
use crate::result::Warning;
use crate::stats;

/// A spike lasts at most this many samples: what the median of five
/// samples removes.
const SPIKE_SAMPLES: f64 = 2.0;

/// A deviation of [`SPIKE_SAMPLES`] is short only while it spans at most
/// this fraction of the signal's period: with fewer than 20 samples per
/// period (1 Hz frames of a 3 s movement), a real extreme stands as far
/// from its neighbours' median as a spike would, so nothing is removed.
const SPIKE_PERIOD_FRACTION: f64 = 0.1;

/// The signal after stage 1.
pub(super) struct Cleaned {
    /// The input turned so that boundaries are minima (`sign * signal`), NaN
    /// where the input is not finite (spikes keep their value here).
    pub signed: Vec<f64>,
    /// Finite and not a spike.
    pub valid: Vec<bool>,
    /// Number of finite input samples.
    pub finite: usize,
    /// Robust low extreme (percentile `p`) of the valid samples of `signed`.
    pub robust_low: f64,
    /// Robust high extreme (percentile `100 - p`) of the valid samples of
    /// `signed`.
    pub robust_high: f64,
}

/// Stage 1. Errors when nothing is valid or the signal is constant.
pub(super) fn clean(
    signal: &[f64],
    sign: f64,
    rate_hz: f64,
    options: &RobustOptions,
    warnings: &mut Vec<Warning>,
) -> Result<Cleaned, Error> {
    let n = signal.len();
    let signed: Vec<f64> = signal
        .iter()
        .map(|v| if v.is_finite() { sign * v } else { f64::NAN })
        .collect();
    let mut valid: Vec<bool> = signed.iter().map(|v| v.is_finite()).collect();
    let finite = valid.iter().filter(|&&v| v).count();
    let (raw_low, raw_high) = stats::min_max(&signed).ok_or(Error::NoValidSamples { len: n })?;
    if raw_low >= raw_high {
        return Err(Error::Constant {
            value: sign * raw_low,
        });
    }
    if finite < n {
        warnings.push(Warning::InvalidSamples { count: n - finite });
    }
    let (mut robust_low, mut robust_high) =
        robust_extremes(&signed, &valid, options.percentile).unwrap_or((raw_low, raw_high));
    if let Some(f) = options.spike_fraction {
        let mut spikes = find_spikes(&signed, &valid, f * (robust_high - robust_low));
        if !spikes.is_empty() && !short_against_period(&signed, &valid, rate_hz, options) {
            spikes.clear();
        }
        if !spikes.is_empty() {
            for &s in &spikes {
                if let Some(v) = valid.get_mut(s) {
                    *v = false;
                }
            }
            warnings.push(Warning::SpikesRemoved {
                count: spikes.len(),
                first: spikes.iter().copied().take(10).collect(),
            });
            let kept: Vec<f64> = signed
                .iter()
                .zip(&valid)
                .map(|(&v, &ok)| if ok { v } else { f64::NAN })
                .collect();
            let (a, b) = stats::min_max(&kept).ok_or(Error::NoValidSamples { len: n })?;
            if a >= b {
                return Err(Error::Constant { value: sign * a });
            }
            (robust_low, robust_high) =
                robust_extremes(&signed, &valid, options.percentile).unwrap_or((a, b));
        }
    }
    Ok(Cleaned {
        signed,
        valid,
        finite,
        robust_low,
        robust_high,
    })
}

/// Whether a deviation of [`SPIKE_SAMPLES`] is short against the signal's
/// period (given, or estimated on the finite samples, gaps filled): at most
/// [`SPIKE_PERIOD_FRACTION`] of it. Without a period, as short as a spike
/// can be judged.
fn short_against_period(x: &[f64], valid: &[bool], rate_hz: f64, options: &RobustOptions) -> bool {
    let period_s = options.period_s.or_else(|| {
        let filled = fill_all(x, &find_gaps(valid));
        estimate_period(&filled, rate_hz, options.max_period_s)
    });
    period_s.is_none_or(|p| SPIKE_SAMPLES <= SPIKE_PERIOD_FRACTION * p * rate_hz)
}

/// Percentiles `p` and `100 - p` of the samples marked valid.
pub(super) fn robust_extremes(x: &[f64], valid: &[bool], p: f64) -> Option<(f64, f64)> {
    let mut v: Vec<f64> = x
        .iter()
        .zip(valid)
        .filter(|(v, &ok)| ok && v.is_finite())
        .map(|(&v, _)| v)
        .collect();
    let lo = stats::percentile_in_place(&mut v, p)?;
    let hi = stats::percentile_in_place(&mut v, 100.0 - p)?;
    (hi > lo).then_some((lo, hi))
}

/// Samples further than `limit` from the median of the valid samples in
/// their 5-sample neighbourhood (themselves included).
pub(super) fn find_spikes(x: &[f64], valid: &[bool], limit: f64) -> Vec<usize> {
    let mut out = Vec::new();
    let mut buf = [0.0f64; 5];
    for (i, (&v, &ok)) in x.iter().zip(valid).enumerate() {
        if !ok {
            continue;
        }
        let from = i.saturating_sub(2);
        let mut m = 0;
        for (&w, &wok) in x.iter().zip(valid).skip(from).take(i + 3 - from) {
            if wok {
                if let Some(slot) = buf.get_mut(m) {
                    *slot = w;
                    m += 1;
                }
            }
        }
        if m < 3 {
            continue;
        }
        if let Some(med) = buf.get_mut(..m).and_then(stats::median) {
            if (v - med).abs() > limit {
                out.push(i);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spike_becomes_invalid_and_leaves_the_extremes_alone() {
        let mut d: Vec<f64> = (0..200).map(|i| (i as f64 * 0.1).sin()).collect();
        d[50] = 30.0;
        d[60] = f64::NAN;
        let mut w = Vec::new();
        let c = clean(&d, 1.0, 100.0, &RobustOptions::default(), &mut w).unwrap();
        assert!(!c.valid[50] && !c.valid[60] && c.valid[51]);
        assert_eq!(c.finite, 199);
        assert!(c.robust_high < 1.0 && c.robust_low > -1.0);
        assert!(w.contains(&Warning::InvalidSamples { count: 1 }));
        assert!(w
            .iter()
            .any(|w| matches!(w, Warning::SpikesRemoved { first, .. } if first == &[50])));
    }

    #[test]
    fn at_a_few_samples_per_period_real_extremes_are_no_spikes() {
        // 1 Hz samples of a 3.2 s movement: each extreme stands far from the
        // median of its five neighbours, yet it is real.
        let d: Vec<f64> = (0..30)
            .map(|i| (2.0 * std::f64::consts::PI * i as f64 / 3.2).cos())
            .collect();
        let mut w = Vec::new();
        let c = clean(&d, 1.0, 1.0, &RobustOptions::default(), &mut w).unwrap();
        assert!(c.valid.iter().all(|&v| v), "{w:?}");
        assert!(!w.iter().any(|w| matches!(w, Warning::SpikesRemoved { .. })));
        // The same samples taken as 100 Hz (32 samples per period, as if
        // every sample were a jump) still lose their lone outliers.
        let mut e: Vec<f64> = (0..400)
            .map(|i| (2.0 * std::f64::consts::PI * i as f64 / 32.0).cos())
            .collect();
        e[100] = 5.0;
        let c = clean(&e, 1.0, 100.0, &RobustOptions::default(), &mut Vec::new()).unwrap();
        assert!(!c.valid[100] && c.valid[99] && c.valid[101]);
    }

    #[test]
    fn maxima_are_minima_of_the_negated_signal() {
        let d = [1.0, 3.0, 2.0];
        let options = RobustOptions {
            spike_fraction: None,
            ..RobustOptions::default()
        };
        let c = clean(&d, -1.0, 100.0, &options, &mut Vec::new()).unwrap();
        assert_eq!(c.signed, vec![-1.0, -3.0, -2.0]);
        assert!(matches!(
            clean(&[2.0; 4], 1.0, 100.0, &RobustOptions::default(), &mut Vec::new()),
            Err(Error::Constant { value }) if value == 2.0
        ));
    }
}
