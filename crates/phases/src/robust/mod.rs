//! The robust method, as a pipeline of small stages. Nothing global governs
//! detection: every guard against chatter follows the signal locally.
//!
//! 1. [`clean`]: work on `sign * signal` so boundaries are minima; take the
//!    robust extremes; spikes become invalid samples.
//! 2. [`bridge`]: interpolate short gaps (optionally low-pass); long gaps
//!    stay invalid and hold the state.
//! 3. [`threshold`]: a seed threshold from sliding windows sized by the
//!    fundamental period, then rebuilt from the neighbouring cycles
//!    ([`CYCLE_PASSES`] times): midline and band from the extremes and the
//!    noise of each cycle and the cycle on each side.
//! 4. [`rests`]: stretches where the signal stays still for `rest_min_s`
//!    or more, found before any boundary is placed so that refinement
//!    keeps boundaries out of them.
//! 5. [`schmitt`]: a Schmitt trigger on that threshold gives one run per
//!    excursion, on each stretch of valid data.
//! 6. [`refine`]: the boundary inside each run: the raw extreme on a clean
//!    signal, a two-sided parabola on a noisy one, the start of a rest;
//!    then [`edges`] decides when the boundary of a run open at the data's
//!    start or end (or at a long gap) stands.
//! 7. [`extremes`]: the candidates kept apart by a minimum phase duration
//!    of half the local period (the median of the neighbouring intervals).
//! 8. [`checks`]: phases spanning a rest, phases much longer than their
//!    neighbours, and the local threshold and period behind each phase.
//!
//! [`detect`] runs them in this order: stages 5 to 7 are [`place`].

mod bridge;
mod checks;
mod clean;
mod edges;
mod extremes;
mod refine;
mod rests;
mod schmitt;
mod threshold;

use crate::config::{Boundary, MethodKind, RobustOptions};
use crate::error::Error;
use crate::metrics::{build_phases, SampleInfo};
use crate::period::estimate_period;
use crate::result::{
    BoundaryInfo, LocalThreshold, Params, PeriodSource, Reason, RobustParams, Segmentation, Warning,
};
use crate::runs::near_gap;
use crate::stats;

use bridge::Bridged;
use clean::Cleaned;
use rests::Rest;
use threshold::Thresholds;

/// How many times the threshold is rebuilt from the cycles found with the
/// previous one (the first from the seed).
pub(crate) const CYCLE_PASSES: usize = 2;

/// The seed: the period (given, or the estimated fundamental) and the
/// threshold windows it sizes.
struct Seed {
    period_s: Option<f64>,
    source: PeriodSource,
    window_frames: usize,
}

/// The accepted boundaries and what the final guard used at each.
struct Placed {
    boundaries: Vec<BoundaryInfo>,
    rejected: Vec<BoundaryInfo>,
    /// Minimum phase duration at each accepted boundary, in samples.
    min_frames: Vec<usize>,
}

/// Runs the robust method on `signal` (NaN = invalid) at `rate_hz`.
pub(crate) fn detect(
    signal: &[f64],
    rate_hz: f64,
    boundary: Boundary,
    options: &RobustOptions,
) -> Result<Segmentation, Error> {
    options.validate(rate_hz)?;
    let sign = boundary.sign();
    let mut warnings = Vec::new();
    let cleaned = clean::clean(signal, sign, rate_hz, options, &mut warnings)?;
    let bridged = bridge::bridge(&cleaned, rate_hz, options, &mut warnings)?;
    let seed = seed(&bridged, rate_hz, options, &mut warnings);
    let thresholds = local_threshold(&bridged, &cleaned, &seed, rate_hz, options);
    let mut rests = rests::rests(&bridged.detection, &thresholds, rate_hz, options);
    rests::narrow_to_held(
        &mut rests,
        &cleaned.signed,
        &cleaned.valid,
        &thresholds.range,
        rate_hz,
    );
    let placed = place(
        signal,
        &cleaned,
        &bridged,
        &thresholds,
        &rests,
        sign,
        rate_hz,
        options,
    );
    warnings.extend(Warning::about_boundaries(&placed.boundaries));
    let info = SampleInfo {
        signal,
        valid: &cleaned.valid,
        interpolated: &bridged.interpolated,
        max_gap_frames: bridged.max_gap_frames,
    };
    let indices: Vec<usize> = placed
        .boundaries
        .iter()
        .map(|boundary| boundary.index)
        .collect();
    let mut phases = build_phases(&info, &indices, rate_hz, boundary, None, &mut warnings);
    checks::flag_rests(&mut phases, &rests, rate_hz, options, &mut warnings);
    checks::flag_long(&mut phases, options.long_phase_factor, &mut warnings);
    let periods = extremes::local_periods(&indices).unwrap_or_default();
    checks::annotate(
        &mut phases,
        &thresholds,
        sign,
        &periods,
        &placed.min_frames,
        rate_hz,
    );
    let params = params(
        options,
        &seed,
        &bridged,
        &placed.min_frames,
        &periods,
        rate_hz,
    );
    Ok(Segmentation {
        method: MethodKind::Robust,
        boundary,
        midline: sign * (cleaned.robust_low + cleaned.robust_high) / 2.0,
        threshold: Some(summary(&cleaned, &thresholds, sign)),
        samples: signal.len(),
        valid_samples: cleaned.finite,
        phases,
        boundaries: placed.boundaries,
        rejected: placed.rejected,
        warnings,
        params: Params {
            method: MethodKind::Robust,
            boundary,
            rate_hz,
            robust: Some(params),
        },
    })
}

/// The seed period: given, or the estimated fundamental; it sizes the seed
/// threshold windows (the whole signal without one).
fn seed(
    bridged: &Bridged,
    rate_hz: f64,
    options: &RobustOptions,
    warnings: &mut Vec<Warning>,
) -> Seed {
    let n = bridged.detection.len();
    let (period_s, source) = match options.period_s {
        Some(p) => (Some(p), PeriodSource::Given),
        None => match estimate_period(&bridged.filled(), rate_hz, options.max_period_s) {
            Some(p) => (Some(p), PeriodSource::Estimated),
            None => (None, PeriodSource::None),
        },
    };
    if period_s.is_none() {
        warnings.push(Warning::NoPeriod);
    }
    let window_frames = options
        .window_s
        .or(period_s.map(|p| p * options.window_periods))
        .map(|w| (w * rate_hz).round() as usize)
        .unwrap_or(n)
        .clamp(3, n.max(3));
    Seed {
        period_s,
        source,
        window_frames,
    }
}

/// Stage 3 in full: the seed threshold, then [`CYCLE_PASSES`] rebuilds
/// from the cycles between the candidates the previous one gives (kept
/// apart as in stage 7).
fn local_threshold(
    bridged: &Bridged,
    cleaned: &Cleaned,
    seed: &Seed,
    rate_hz: f64,
    options: &RobustOptions,
) -> Thresholds {
    let mut thresholds = threshold::seed(
        &bridged.detection,
        seed.window_frames,
        options,
        cleaned.robust_low,
        cleaned.robust_high,
    );
    let (windows, rest_windows) = (thresholds.windows, thresholds.rest_windows);
    for _ in 0..CYCLE_PASSES {
        let cuts = extremes::cycle_boundaries(
            &bridged.detection,
            &schmitt::runs(&bridged.detection, &thresholds),
            rate_hz,
            options,
        );
        match threshold::from_cycles(&bridged.detection, &cuts, options, &thresholds) {
            Some(next) => thresholds = next,
            None => break,
        }
    }
    thresholds.windows = windows;
    thresholds.rest_windows = rest_windows;
    thresholds
}

/// Stages 5 to 7 on the final threshold: runs, the boundary refined inside
/// each (and the edge rule on open ones), and the candidates kept apart by
/// the local minimum phase duration.
#[allow(clippy::too_many_arguments)]
fn place(
    signal: &[f64],
    cleaned: &Cleaned,
    bridged: &Bridged,
    thresholds: &Thresholds,
    rests: &[Rest],
    sign: f64,
    rate_hz: f64,
    options: &RobustOptions,
) -> Placed {
    let locator = refine::Locator::new(cleaned, bridged, thresholds, rests, rate_hz, options);
    let info = |index: usize, reason: Reason| BoundaryInfo {
        index,
        value: signal.get(index).copied().unwrap_or(f64::NAN),
        threshold: sign * thresholds.mid.get(index).copied().unwrap_or(f64::NAN),
        near_gap: near_gap(&cleaned.valid, index),
        reason,
    };
    let mut candidates = Vec::new();
    let mut rejected = Vec::new();
    for excursion in schmitt::excursions(&bridged.detection, thresholds) {
        let run = excursion.run;
        let (run_start, run_end) = (run.start, run.end);
        let Some((i, located)) = locator.locate(run) else {
            rejected.push(info(run_start, Reason::AllInvalid { run_start, run_end }));
            continue;
        };
        if run.bounded {
            candidates.push(info(
                i,
                Reason::Excursion {
                    run_start,
                    run_end,
                    located,
                },
            ));
            continue;
        }
        match open_run(
            cleaned,
            &bridged.detection,
            thresholds,
            options.noise_band,
            &excursion,
            i,
        ) {
            edges::Edge::Clear { rise, needed } => candidates.push(info(
                i,
                Reason::EdgeExtreme {
                    run_start,
                    run_end,
                    located,
                    rise,
                    needed,
                },
            )),
            edges::Edge::Unclear if gap_side(&excursion, &bridged.detection) => {
                rejected.push(info(i, Reason::HiddenInGap { run_start, run_end }))
            }
            edges::Edge::Unclear => rejected.push(info(i, Reason::EdgeRun { run_start, run_end })),
        }
    }
    let indices: Vec<usize> = candidates.iter().map(|boundary| boundary.index).collect();
    let values: Vec<(usize, f64)> = candidates
        .iter()
        .map(|boundary| (boundary.index, sign * boundary.value))
        .collect();
    let min = extremes::min_frames(&indices, rate_hz, options);
    let (kept, drops) = extremes::keep_apart(&values, &min);
    for drop in &drops {
        if let (Some(loser), Some(winner)) = (candidates.get(drop.dropped), indices.get(drop.kept))
        {
            let mut loser = loser.clone();
            loser.reason = Reason::TooClose {
                kept: *winner,
                min_frames: drop.min_frames,
            };
            rejected.push(loser);
        }
    }
    rejected.sort_by_key(|boundary| boundary.index);
    Placed {
        min_frames: kept.iter().filter_map(|&k| min.get(k).copied()).collect(),
        boundaries: kept
            .iter()
            .filter_map(|&k| candidates.get(k).cloned())
            .collect(),
        rejected,
    }
}

/// The edge rule on an open run whose boundary was located at `located`:
/// its raw extreme must be clear ([`edges::judge`]: towards the open side a
/// rise of the noise part of the band's full width, `2 * noise_band` noise
/// SDs of the run (from `y`), and [`edges::EDGE_MIN_RISE`] of the local
/// range), and the boundary must not be the first or last sample of its
/// stretch of valid data either.
fn open_run(
    cleaned: &Cleaned,
    y: &[f64],
    thresholds: &Thresholds,
    noise_band: f64,
    e: &schmitt::Excursion,
    located: usize,
) -> edges::Edge {
    let run = e.run;
    let Some(raw) = extremes::raw_extreme(&cleaned.signed, &cleaned.valid, run.start, run.end)
    else {
        return edges::Edge::Unclear;
    };
    let at_edge =
        (e.open_start && located <= e.stretch_start) || (e.open_end && located >= e.stretch_end);
    if at_edge {
        return edges::Edge::Unclear;
    }
    let band = thresholds.band.get(raw).copied().unwrap_or(f64::NAN);
    let range = thresholds.range.get(raw).copied().unwrap_or(f64::NAN);
    let sigma = y
        .get(run.start..=run.end)
        .and_then(|part| threshold::noise_sd(part, &mut Vec::new()))
        .unwrap_or(0.0);
    let need = edges::Need {
        edge: (2.0 * noise_band * sigma).max(edges::EDGE_MIN_RISE * range),
        excursion: 2.0 * band,
    };
    edges::judge(&cleaned.signed, &cleaned.valid, e, raw, need)
}

/// True when an open side of `e` is a gap too long to bridge (valid data
/// lies beyond it), not the start or end of the valid data.
fn gap_side(e: &schmitt::Excursion, y: &[f64]) -> bool {
    let any = |part: Option<&[f64]>| part.is_some_and(|p| p.iter().any(|v| v.is_finite()));
    (e.open_start && any(y.get(..e.stretch_start)))
        || (e.open_end && any(y.get(e.stretch_end + 1..)))
}

/// The summary of the threshold actually used, in the signal's own sign.
fn summary(cleaned: &Cleaned, thresholds: &Thresholds, sign: f64) -> LocalThreshold {
    let (mid_low, mid_high) = stats::min_max(&thresholds.mid).unwrap_or((f64::NAN, f64::NAN));
    let (midline_min, midline_max) = if sign > 0.0 {
        (mid_low, mid_high)
    } else {
        (-mid_high, -mid_low)
    };
    let (band_min, band_max) = stats::min_max(&thresholds.band).unwrap_or((f64::NAN, f64::NAN));
    let (global_low, global_high) = if sign > 0.0 {
        (cleaned.robust_low, cleaned.robust_high)
    } else {
        (-cleaned.robust_high, -cleaned.robust_low)
    };
    LocalThreshold {
        global_low,
        global_high,
        midline_min,
        midline_max,
        band_min,
        band_max,
        windows: thresholds.windows,
        rest_windows: thresholds.rest_windows,
        cycles: thresholds.cycles,
    }
}

/// The options and the values derived from them.
fn params(
    options: &RobustOptions,
    seed: &Seed,
    bridged: &Bridged,
    min_frames: &[usize],
    periods: &[f64],
    rate_hz: f64,
) -> RobustParams {
    let min_phase_frames = min_frames.iter().copied().min().unwrap_or_else(|| {
        options
            .min_phase_s
            .map_or(0, |s| (s * rate_hz).round() as usize)
    });
    let (plo, phi) = stats::min_max(periods).unwrap_or((f64::NAN, f64::NAN));
    RobustParams {
        options: options.clone(),
        period_s: seed.period_s,
        period_source: seed.source,
        min_phase_s: min_phase_frames as f64 / rate_hz,
        min_phase_frames,
        local_period_s: plo.is_finite().then_some((plo / rate_hz, phi / rate_hz)),
        window_frames: seed.window_frames,
        max_gap_frames: bridged.max_gap_frames,
        refine_frames: (options.refine_s * rate_hz).round() as usize,
    }
}
