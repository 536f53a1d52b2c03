//! The paper's method, exactly: global midline, crossings, one extreme per
//! run bounded by crossings. It is the reference, so it has no options.

use crate::config::{Boundary, Method};
use crate::metrics::{build_phases, SampleInfo};
use crate::result::{BoundaryInfo, Params, Reason, Segmentation, Warning};
use crate::{stats, Error};

/// A run of samples beyond the midline (or threshold), `start..=end`, and
/// whether a crossing bounds it on each side.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Run {
    pub start: usize,
    pub end: usize,
    pub bounded: bool,
}

/// The maximal runs of samples beyond the threshold, from each sample's side: `Some(true)`
/// beyond, `Some(false)` within, `None` keeps the previous state. A run opened and closed by a
/// crossing is `bounded`; one touching either end of the signal is not.
pub(crate) fn runs_beyond(len: usize, sides: impl IntoIterator<Item = Option<bool>>) -> Vec<Run> {
    let mut runs = Vec::new();
    // None until the first sample that decides a side.
    let mut state: Option<bool> = None;
    let (mut start, mut bounded) = (0usize, false);
    for (i, side) in sides.into_iter().enumerate() {
        let Some(new) = side else { continue };
        match (state, new) {
            (None, true) => {
                start = i;
                bounded = false;
            }
            (Some(false), true) => {
                start = i;
                bounded = true;
            }
            (Some(true), false) => runs.push(Run {
                start,
                end: i - 1,
                bounded,
            }),
            _ => {}
        }
        state = Some(new);
    }
    if state == Some(true) {
        runs.push(Run {
            start,
            end: len.saturating_sub(1),
            bounded: false,
        });
    }
    runs
}

/// Runs the paper's method on `d` (NaN = invalid) at `rate_hz`.
pub(crate) fn detect(d: &[f64], rate_hz: f64, boundary: Boundary) -> Result<Segmentation, Error> {
    let n = d.len();
    let valid: Vec<bool> = d.iter().map(|v| v.is_finite()).collect();
    let n_valid = valid.iter().filter(|&&v| v).count();
    let (lo, hi) = stats::min_max(d).ok_or(Error::NoValidSamples { len: n })?;
    if lo >= hi {
        return Err(Error::Constant { value: lo });
    }
    let midline = (hi + lo) / 2.0;
    // "beyond" = below the midline for minima, above it for maxima.
    let beyond = |v: f64| match boundary {
        Boundary::Min => v < midline,
        Boundary::Max => v > midline,
    };
    let within = |v: f64| match boundary {
        Boundary::Min => v > midline,
        Boundary::Max => v < midline,
    };

    let mut on_midline = 0usize;
    // An invalid sample, or one on the midline, keeps the previous state.
    let sides = d.iter().map(|&v| {
        if !v.is_finite() {
            None
        } else if beyond(v) {
            Some(true)
        } else if within(v) {
            Some(false)
        } else {
            on_midline += 1;
            None
        }
    });
    let runs = runs_beyond(n, sides);

    let sign = boundary.sign();
    let mut boundaries = Vec::new();
    let mut rejected = Vec::new();
    for run in runs {
        let Some(index) = first_extreme(d, &valid, run.start, run.end, sign) else {
            continue;
        };
        let value = d.get(index).copied().unwrap_or(f64::NAN);
        let near_gap = near_gap(&valid, index);
        if run.bounded {
            boundaries.push(BoundaryInfo {
                index,
                value,
                threshold: midline,
                near_gap,
                reason: Reason::RunExtreme {
                    run_start: run.start,
                    run_end: run.end,
                },
            });
        } else {
            rejected.push(BoundaryInfo {
                index,
                value,
                threshold: midline,
                near_gap,
                reason: Reason::EdgeRun {
                    run_start: run.start,
                    run_end: run.end,
                },
            });
        }
    }

    let mut warnings = Vec::new();
    if n_valid < n {
        warnings.push(Warning::InvalidSamples { count: n - n_valid });
    }
    if on_midline > 0 {
        warnings.push(Warning::OnMidline { count: on_midline });
    }
    warnings.extend(Warning::about_boundaries(&boundaries));
    let no_interp = vec![false; n];
    let info = SampleInfo {
        d,
        valid: &valid,
        interpolated: &no_interp,
        max_gap_frames: 0,
    };
    let idx: Vec<usize> = boundaries.iter().map(|b| b.index).collect();
    let phases = build_phases(&info, &idx, rate_hz, boundary, None, &mut warnings);
    Ok(Segmentation {
        method: Method::Paper,
        boundary,
        midline,
        threshold: None,
        samples: n,
        valid_samples: n_valid,
        phases,
        boundaries,
        rejected,
        warnings,
        params: Params {
            method: Method::Paper,
            boundary,
            rate_hz,
            robust: None,
        },
    })
}

/// First sample of the most extreme value (`sign * d` smallest) among the
/// valid samples of `start..=end`: the first frame of a flat bottom.
pub(crate) fn first_extreme(
    d: &[f64],
    valid: &[bool],
    start: usize,
    end: usize,
    sign: f64,
) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (k, (&v, &ok)) in d
        .get(start..=end)?
        .iter()
        .zip(valid.get(start..=end)?)
        .enumerate()
    {
        if !ok || !v.is_finite() {
            continue;
        }
        let x = sign * v;
        if best.is_none_or(|(_, b)| x < b) {
            best = Some((start + k, x));
        }
    }
    best.map(|(i, _)| i)
}

/// True when a neighbour of `index` is invalid.
pub(crate) fn near_gap(valid: &[bool], index: usize) -> bool {
    let left = index.checked_sub(1).and_then(|i| valid.get(i)) == Some(&false);
    let right = valid.get(index + 1) == Some(&false);
    left || right
}
