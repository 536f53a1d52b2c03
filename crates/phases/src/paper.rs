//! The paper's method, exactly: global midline, crossings, one extreme per
//! run bounded by crossings. It is the reference, so it has no options.

use crate::config::{Boundary, MethodKind};
use crate::error::Error;
use crate::metrics::{build_phases, SampleInfo};
use crate::result::{BoundaryInfo, Params, Reason, Segmentation, Warning};
use crate::runs::{first_extreme, near_gap, runs_beyond, Run};
use crate::stats;

/// Runs the paper's method on `signal` (NaN = invalid) at `rate_hz`.
pub(crate) fn detect(
    signal: &[f64],
    rate_hz: f64,
    boundary: Boundary,
) -> Result<Segmentation, Error> {
    let n = signal.len();
    let valid: Vec<bool> = signal.iter().map(|v| v.is_finite()).collect();
    let n_valid = valid.iter().filter(|&&v| v).count();
    let (min, max) = stats::min_max(signal).ok_or(Error::NoValidSamples { len: n })?;
    if min >= max {
        return Err(Error::Constant { value: min });
    }
    let midline = (max + min) / 2.0;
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
    let sides = signal.iter().map(|&v| {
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

    let (boundaries, rejected) = run_extremes(signal, &valid, runs, midline, boundary);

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
        signal,
        valid: &valid,
        interpolated: &no_interp,
        max_gap_frames: 0,
    };
    let idx: Vec<usize> = boundaries.iter().map(|b| b.index).collect();
    let phases = build_phases(&info, &idx, rate_hz, boundary, None, &mut warnings);
    Ok(Segmentation {
        method: MethodKind::Paper,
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
            method: MethodKind::Paper,
            boundary,
            rate_hz,
            robust: None,
        },
    })
}

/// Each run's extreme: a boundary where the run is bounded by crossings on both sides, a
/// rejected candidate where it touches an end of the signal.
fn run_extremes(
    signal: &[f64],
    valid: &[bool],
    runs: Vec<Run>,
    midline: f64,
    boundary: Boundary,
) -> (Vec<BoundaryInfo>, Vec<BoundaryInfo>) {
    let sign = boundary.sign();
    let mut boundaries = Vec::new();
    let mut rejected = Vec::new();
    for run in runs {
        let Some(index) = first_extreme(signal, valid, run.start, run.end, sign) else {
            continue;
        };
        let (run_start, run_end) = (run.start, run.end);
        let (reason, list) = if run.bounded {
            (Reason::RunExtreme { run_start, run_end }, &mut boundaries)
        } else {
            (Reason::EdgeRun { run_start, run_end }, &mut rejected)
        };
        list.push(BoundaryInfo {
            index,
            value: signal.get(index).copied().unwrap_or(f64::NAN),
            threshold: midline,
            near_gap: near_gap(valid, index),
            reason,
        });
    }
    (boundaries, rejected)
}
