//! Per-phase statistics: the paper's table columns and the rowing extras.

use crate::config::Boundary;
use crate::result::{Phase, PhaseFlag, Warning};

/// What the phase builder needs to know about each sample.
pub(crate) struct SampleInfo<'a> {
    /// The signal as given (statistics are taken on it).
    pub signal: &'a [f64],
    /// Samples the statistics may use.
    pub valid: &'a [bool],
    /// Samples that were interpolated for detection.
    pub interpolated: &'a [bool],
    /// Gaps up to this long were interpolated; longer ones flag the phase.
    pub max_gap_frames: usize,
}

/// Builds one [`Phase`] per pair of consecutive boundaries. `long_factor`
/// flags phases longer than that many times the median (robust only).
pub(crate) fn build_phases(
    info: &SampleInfo<'_>,
    bounds: &[usize],
    rate_hz: f64,
    boundary: Boundary,
    long_factor: Option<f64>,
    warnings: &mut Vec<Warning>,
) -> Vec<Phase> {
    let mut phases: Vec<Phase> = bounds
        .windows(2)
        .enumerate()
        .filter_map(|(k, w)| match w {
            [s, e] => phase(info, k + 1, *s, *e, rate_hz, boundary),
            _ => None,
        })
        .collect();
    if let Some(factor) = long_factor {
        let mut lens: Vec<usize> = phases.iter().map(|p| p.frames).collect();
        lens.sort_unstable();
        if let Some(&median) = lens.get(lens.len() / 2) {
            let mut long = Vec::new();
            for p in phases.iter_mut() {
                if lens.len() >= 3 && p.frames as f64 > factor * median as f64 {
                    p.flags.push(PhaseFlag::Long {
                        median_frames: median,
                    });
                    long.push(p.phase);
                }
            }
            if !long.is_empty() {
                warnings.push(Warning::LongPhases { phases: long });
            }
        }
    }
    phases
}

fn phase(
    info: &SampleInfo<'_>,
    number: usize,
    start: usize,
    end: usize,
    rate_hz: f64,
    boundary: Boundary,
) -> Option<Phase> {
    let samples = info.signal.get(start..=end)?;
    let valid = info.valid.get(start..=end)?;
    let interp = info.interpolated.get(start..=end)?;
    let mut max = f64::NEG_INFINITY;
    let mut min = f64::INFINITY;
    let (mut arg_max, mut arg_min) = (start, start);
    let mut sum = 0.0;
    let mut n_valid = 0usize;
    let mut longest = 0usize;
    let mut run = 0usize;
    for (k, (&v, &ok)) in samples.iter().zip(valid).enumerate() {
        if ok && v.is_finite() {
            n_valid += 1;
            sum += v;
            if v > max {
                max = v;
                arg_max = start + k;
            }
            if v < min {
                min = v;
                arg_min = start + k;
            }
            run = 0;
        } else {
            run += 1;
            longest = longest.max(run);
        }
    }
    if n_valid == 0 {
        return None;
    }
    let frames = end - start + 1;
    let opposite = match boundary {
        Boundary::Min => arg_max,
        Boundary::Max => arg_min,
    };
    let drive_s = (opposite - start) as f64 / rate_hz;
    let recovery_s = (end - opposite) as f64 / rate_hz;
    let duration_s = (end - start) as f64 / rate_hz;
    let mut flags = Vec::new();
    if longest > info.max_gap_frames {
        flags.push(PhaseFlag::LongGap { frames: longest });
    }
    let n_interp = interp.iter().filter(|&&b| b).count();
    if n_interp > 0 {
        flags.push(PhaseFlag::InterpolatedGap { frames: n_interp });
    }
    Some(Phase {
        phase: number,
        start,
        end,
        frames,
        duration_s,
        max,
        min,
        mean: sum / n_valid as f64,
        range: max - min,
        opposite,
        drive_s,
        recovery_s,
        drive_recovery_ratio: (recovery_s > 0.0).then(|| drive_s / recovery_s),
        rate_per_min: (duration_s > 0.0).then(|| 60.0 / duration_s),
        valid_frames: n_valid,
        invalid_frames: frames - n_valid,
        longest_gap_frames: longest,
        flags,
        local: None,
    })
}
