//! Stage 2, bridge gaps: interior gaps up to `max_gap_s` are interpolated
//! for detection (and flagged); longer ones stay invalid and hold the
//! detector's state. The optional zero-phase low-pass runs here too,
//! through gaps filled for the filter only.

use super::clean::Cleaned;
use crate::config::RobustOptions;
use crate::error::Error;
use crate::filter::Butterworth;
use crate::gaps::{fill_all, find_gaps, interpolate, Gap};
use crate::result::Warning;

/// The detection signal after stage 2.
pub(super) struct Bridged {
    /// What the detector looks at: cleaned, short gaps interpolated, maybe
    /// low-passed; NaN in the gaps too long to bridge.
    pub detection: Vec<f64>,
    /// Samples that were interpolated.
    pub interpolated: Vec<bool>,
    /// The longest gap interpolated, in samples.
    pub max_gap_frames: usize,
    /// The gaps left in `detection`.
    pub remaining: Vec<Gap>,
    /// Whether `detection` was low-passed.
    pub filtered: bool,
}

impl Bridged {
    /// `detection` with every remaining gap filled (for the period estimate).
    pub fn filled(&self) -> Vec<f64> {
        fill_all(&self.detection, &self.remaining)
    }
}

/// Stage 2.
pub(super) fn bridge(
    c: &Cleaned,
    rate_hz: f64,
    options: &RobustOptions,
    warnings: &mut Vec<Warning>,
) -> Result<Bridged, Error> {
    let n = c.signed.len();
    let max_gap_frames = (options.max_gap_s * rate_hz).round() as usize;
    let mut y: Vec<f64> = c
        .signed
        .iter()
        .zip(&c.valid)
        .map(|(&v, &ok)| if ok { v } else { f64::NAN })
        .collect();
    let mut interpolated = vec![false; n];
    let (mut short, mut short_samples, mut long, mut longest) = (0, 0, 0, 0);
    for g in find_gaps(&c.valid) {
        if g.interior && g.len() <= max_gap_frames {
            interpolate(&mut y, g);
            for m in interpolated.iter_mut().take(g.end + 1).skip(g.start) {
                *m = true;
            }
            short += 1;
            short_samples += g.len();
        } else if g.len() > max_gap_frames {
            long += 1;
            longest = longest.max(g.len());
        }
    }
    if short > 0 {
        warnings.push(Warning::GapsInterpolated {
            gaps: short,
            samples: short_samples,
        });
    }
    if long > 0 {
        warnings.push(Warning::LongGaps {
            gaps: long,
            longest,
        });
    }
    let y_valid: Vec<bool> = y.iter().map(|v| v.is_finite()).collect();
    let remaining = find_gaps(&y_valid);
    let filtered = if let Some(fc) = options.lowpass_hz {
        let f = Butterworth::lowpass(options.filter_order, fc, rate_hz).ok_or(
            Error::InvalidParameter {
                name: "lowpass_hz",
                value: fc,
                expected: "above 0 and below half the sample rate",
            },
        )?;
        let z = f.filtfilt(&fill_all(&y, &remaining));
        for ((v, f), &ok) in y.iter_mut().zip(z).zip(&y_valid) {
            *v = if ok { f } else { f64::NAN };
        }
        true
    } else {
        false
    };
    Ok(Bridged {
        detection: y,
        interpolated,
        max_gap_frames,
        remaining,
        filtered,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cleaned(x: Vec<f64>) -> Cleaned {
        let valid: Vec<bool> = x.iter().map(|v| v.is_finite()).collect();
        Cleaned {
            finite: valid.iter().filter(|&&v| v).count(),
            signed: x,
            valid,
            robust_low: 0.0,
            robust_high: 1.0,
        }
    }

    #[test]
    fn short_gaps_are_bridged_long_ones_stay() {
        let nan = f64::NAN;
        let c = cleaned(vec![0.0, nan, 2.0, nan, nan, nan, 6.0, nan]);
        let options = RobustOptions {
            max_gap_s: 0.02,
            ..RobustOptions::default()
        };
        let mut w = Vec::new();
        let b = bridge(&c, 100.0, &options, &mut w).unwrap();
        assert_eq!(b.detection[1], 1.0);
        assert!(b.detection[3].is_nan() && b.detection[7].is_nan());
        assert_eq!(
            b.interpolated,
            [false, true, false, false, false, false, false, false]
        );
        assert_eq!(b.filled()[4], 4.0);
        assert!(w.contains(&Warning::GapsInterpolated {
            gaps: 1,
            samples: 1
        }));
        assert!(w.contains(&Warning::LongGaps {
            gaps: 1,
            longest: 3
        }));
        assert!(!b.filtered);
    }
}
