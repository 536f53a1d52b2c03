//! The robust method: spikes and gaps handled, a local threshold with
//! hysteresis, a minimum phase duration from the signal's own period, and
//! boundaries located so that noise does not move them.

use crate::config::{Boundary, Method, RobustOptions};
use crate::filter::Butterworth;
use crate::gaps::{fill_all, find_gaps, interpolate};
use crate::metrics::{build_phases, SampleInfo};
use crate::paper::{first_extreme, near_gap, runs_beyond, Run};
use crate::period::estimate_period;
use crate::result::{
    BoundaryInfo, LocalThreshold, Located, Params, Reason, RobustParams, Segmentation, Warning,
};
use crate::{stats, Error};

/// The threshold in force at each sample (in the sign-adjusted domain where
/// boundaries are minima).
struct Thresholds {
    mid: Vec<f64>,
    range: Vec<f64>,
    windows: usize,
    rest_windows: usize,
}

/// Runs the robust method on `d` (NaN = invalid) at `rate_hz`.
pub(crate) fn detect(
    d: &[f64],
    rate_hz: f64,
    boundary: Boundary,
    o: &RobustOptions,
) -> Result<Segmentation, Error> {
    o.validate(rate_hz)?;
    let n = d.len();
    let sign = boundary.sign();
    let finite: Vec<bool> = d.iter().map(|v| v.is_finite()).collect();
    let n_valid = finite.iter().filter(|&&v| v).count();
    // Work on x = sign * d, so boundaries are always minima.
    let x: Vec<f64> = d
        .iter()
        .map(|v| if v.is_finite() { sign * v } else { f64::NAN })
        .collect();
    let (raw_lo, raw_hi) = stats::min_max(&x).ok_or(Error::NoValidSamples { len: n })?;
    if raw_lo >= raw_hi {
        return Err(Error::Constant {
            value: sign * raw_lo,
        });
    }
    let mut warnings = Vec::new();
    if n_valid < n {
        warnings.push(Warning::InvalidSamples { count: n - n_valid });
    }

    // 1. Spikes: far from the median of their 5-sample neighbourhood.
    let (mut glo, mut ghi) = robust_extremes(&x, &finite, o.percentile).unwrap_or((raw_lo, raw_hi));
    let mut valid = finite.clone();
    if let Some(f) = o.spike_fraction {
        let spikes = find_spikes(&x, &finite, f * (ghi - glo));
        for &s in &spikes {
            if let Some(v) = valid.get_mut(s) {
                *v = false;
            }
        }
        if !spikes.is_empty() {
            warnings.push(Warning::SpikesRemoved {
                count: spikes.len(),
                first: spikes.iter().copied().take(10).collect(),
            });
            let clean: Vec<f64> = x
                .iter()
                .zip(&valid)
                .map(|(&v, &ok)| if ok { v } else { f64::NAN })
                .collect();
            let (lo, hi) = stats::min_max(&clean).ok_or(Error::NoValidSamples { len: n })?;
            if lo >= hi {
                return Err(Error::Constant { value: sign * lo });
            }
            (glo, ghi) = robust_extremes(&x, &valid, o.percentile).unwrap_or((lo, hi));
        }
    }
    let grange = ghi - glo;

    // 2. Gaps: short interior ones interpolated, the rest stay NaN.
    let max_gap_frames = (o.max_gap_s * rate_hz).round() as usize;
    let mut y: Vec<f64> = x
        .iter()
        .zip(&valid)
        .map(|(&v, &ok)| if ok { v } else { f64::NAN })
        .collect();
    let mut interpolated = vec![false; n];
    let (mut short, mut short_samples, mut long, mut longest) = (0, 0, 0, 0);
    for g in find_gaps(&valid) {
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

    // 3. Optional zero-phase low-pass, through gaps filled for the filter only.
    let filtered = if let Some(fc) = o.lowpass_hz {
        let f =
            Butterworth::lowpass(o.filter_order, fc, rate_hz).ok_or(Error::InvalidParameter {
                name: "lowpass_hz",
                value: fc,
                expected: "above 0 and below half the sample rate",
            })?;
        let z = f.filtfilt(&fill_all(&y, &remaining));
        y = z
            .into_iter()
            .zip(&y_valid)
            .map(|(v, &ok)| if ok { v } else { f64::NAN })
            .collect();
        true
    } else {
        false
    };

    // 4. Period: given, or estimated; it sets the defaults below.
    let (period_s, period_source) = match o.period_s {
        Some(p) => (Some(p), "given"),
        None => match estimate_period(&fill_all(&y, &remaining), rate_hz, o.max_period_s) {
            Some(p) => (Some(p), "estimated"),
            None => (None, "none"),
        },
    };
    if period_s.is_none() {
        warnings.push(Warning::NoPeriod);
    }
    let min_phase_s = o
        .min_phase_s
        .or(period_s.map(|p| p * o.min_phase_periods))
        .unwrap_or(0.0);
    let min_phase_frames = (min_phase_s * rate_hz).round() as usize;
    let window_frames = o
        .window_s
        .or(period_s.map(|p| p * o.window_periods))
        .map(|w| (w * rate_hz).round() as usize)
        .unwrap_or(n)
        .clamp(3, n.max(3));
    let refine_frames = (o.refine_s * rate_hz).round() as usize;

    // 5. Local threshold with hysteresis.
    let th = local_thresholds(
        &y,
        window_frames,
        o.percentile,
        o.rest_fraction * grange,
        glo,
        ghi,
    );
    let runs = schmitt_runs(&y, &th, o.hysteresis);

    // 6. One candidate per excursion.
    let smooth = period_s
        .map_or(0.02 * rate_hz, |p| p * rate_hz / 40.0)
        .round()
        .max(1.0) as usize;
    let locator = Locator {
        x: &x,
        valid: &valid,
        y: &y,
        range: &th.range,
        filtered,
        refine: refine_frames,
        fit_level: o.fit_level,
        smooth,
    };
    let mut candidates = Vec::new();
    let mut rejected = Vec::new();
    for run in runs {
        let info = |index: usize, reason: Reason| BoundaryInfo {
            index,
            value: d.get(index).copied().unwrap_or(f64::NAN),
            threshold: sign * th.mid.get(index).copied().unwrap_or(f64::NAN),
            near_gap: near_gap(&valid, index),
            reason,
        };
        let located = locator.locate(run);
        match (located, run.bounded) {
            (None, _) => {
                let i = run.start;
                rejected.push(info(
                    i,
                    Reason::AllInvalid {
                        run_start: run.start,
                        run_end: run.end,
                    },
                ));
            }
            (Some((i, _)), false) => rejected.push(info(
                i,
                Reason::EdgeRun {
                    run_start: run.start,
                    run_end: run.end,
                },
            )),
            (Some((i, located)), true) => candidates.push(info(
                i,
                Reason::Excursion {
                    run_start: run.start,
                    run_end: run.end,
                    located,
                },
            )),
        }
    }

    // 7. Minimum phase duration: of two boundaries too close, keep the more
    // extreme one.
    let mut boundaries: Vec<BoundaryInfo> = Vec::new();
    for c in candidates {
        match boundaries.last_mut() {
            Some(last) if c.index.saturating_sub(last.index) < min_phase_frames => {
                let (winner, mut loser) = if sign * c.value < sign * last.value {
                    let old = std::mem::replace(last, c);
                    (last.index, old)
                } else {
                    (last.index, c)
                };
                loser.reason = Reason::TooClose {
                    kept: winner,
                    min_frames: min_phase_frames,
                };
                rejected.push(loser);
            }
            _ => boundaries.push(c),
        }
    }
    rejected.sort_by_key(|b| b.index);

    warnings.extend(Warning::about_boundaries(&boundaries));
    let sample_info = SampleInfo {
        d,
        valid: &valid,
        interpolated: &interpolated,
        max_gap_frames,
    };
    let idx: Vec<usize> = boundaries.iter().map(|b| b.index).collect();
    let phases = build_phases(
        &sample_info,
        &idx,
        rate_hz,
        boundary,
        Some(o.long_phase_factor),
        &mut warnings,
    );

    let mids = stats::min_max(&th.mid).unwrap_or((f64::NAN, f64::NAN));
    let (mid_lo, mid_hi) = if sign > 0.0 { mids } else { (-mids.1, -mids.0) };
    let bands = stats::min_max(&th.range).unwrap_or((f64::NAN, f64::NAN));
    let (global_low, global_high) = if sign > 0.0 { (glo, ghi) } else { (-ghi, -glo) };
    Ok(Segmentation {
        method: Method::Robust,
        boundary,
        midline: (global_low + global_high) / 2.0,
        threshold: Some(LocalThreshold {
            global_low,
            global_high,
            midline_min: mid_lo,
            midline_max: mid_hi,
            band_min: o.hysteresis * bands.0,
            band_max: o.hysteresis * bands.1,
            windows: th.windows,
            rest_windows: th.rest_windows,
        }),
        samples: n,
        valid_samples: n_valid,
        phases,
        boundaries,
        rejected,
        warnings,
        params: Params {
            method: Method::Robust,
            boundary,
            rate_hz,
            robust: Some(RobustParams {
                options: o.clone(),
                period_s,
                period_source,
                min_phase_s,
                min_phase_frames,
                window_frames,
                max_gap_frames,
                refine_frames,
            }),
        },
    })
}

/// Percentiles `p` and `100 - p` of the samples marked valid.
fn robust_extremes(x: &[f64], valid: &[bool], p: f64) -> Option<(f64, f64)> {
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
fn find_spikes(x: &[f64], valid: &[bool], limit: f64) -> Vec<usize> {
    let mut out = Vec::new();
    let mut buf = [0.0f64; 5];
    for (i, (&v, &ok)) in x.iter().zip(valid).enumerate() {
        if !ok {
            continue;
        }
        let lo = i.saturating_sub(2);
        let mut m = 0;
        for (&w, &wok) in x.iter().zip(valid).skip(lo).take(i + 3 - lo) {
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
        if let Some(med) = buf.get_mut(..m).and_then(stats::small_median) {
            if (v - med).abs() > limit {
                out.push(i);
            }
        }
    }
    out
}

/// Local robust extremes over windows of `window` samples every quarter
/// window, interpolated to every sample. Windows whose range is below
/// `rest_range` (rests) or that hold too few valid samples borrow their
/// threshold from the nearest active windows.
fn local_thresholds(
    y: &[f64],
    window: usize,
    p: f64,
    rest_range: f64,
    glo: f64,
    ghi: f64,
) -> Thresholds {
    let n = y.len();
    let hop = (window / 4).max(1);
    let half = window / 2;
    let mut centers: Vec<usize> = (0..n).step_by(hop).collect();
    if centers.last() != Some(&(n - 1)) {
        centers.push(n - 1);
    }
    let mut buf = Vec::with_capacity(window + 1);
    let mut blocks: Vec<Option<(f64, f64)>> = Vec::with_capacity(centers.len());
    for &c in &centers {
        buf.clear();
        let lo = c.saturating_sub(half);
        let hi = (c + half).min(n - 1);
        buf.extend(
            y.iter()
                .take(hi + 1)
                .skip(lo)
                .copied()
                .filter(|v| v.is_finite()),
        );
        let enough = buf.len() >= 3.max((hi + 1 - lo) / 10);
        let block = if enough {
            let a = stats::percentile_in_place(&mut buf, p);
            let b = stats::percentile_in_place(&mut buf, 100.0 - p);
            match (a, b) {
                (Some(a), Some(b)) if b - a >= rest_range && b > a => Some(((a + b) / 2.0, b - a)),
                _ => None,
            }
        } else {
            None
        };
        blocks.push(block);
    }
    let rest_windows = blocks.iter().filter(|b| b.is_none()).count();
    let global = ((glo + ghi) / 2.0, ghi - glo);
    // Fill rests from the nearest active windows (linear between them).
    let active: Vec<usize> = (0..blocks.len())
        .filter(|&b| matches!(blocks.get(b), Some(Some(_))))
        .collect();
    let filled: Vec<(f64, f64)> = if active.is_empty() {
        vec![global; blocks.len()]
    } else {
        let mut out = Vec::with_capacity(blocks.len());
        let mut next = 0usize; // index into `active` of the first active block >= b
        for b in 0..blocks.len() {
            while active.get(next).is_some_and(|&a| a < b) {
                next += 1;
            }
            let after = active.get(next).copied();
            let before = next.checked_sub(1).and_then(|k| active.get(k)).copied();
            let value = |k: usize| blocks.get(k).copied().flatten().unwrap_or(global);
            let v = match (before, after) {
                (_, Some(a)) if a == b => value(a),
                (Some(p0), Some(a)) => {
                    let t = (b - p0) as f64 / (a - p0) as f64;
                    let (m0, r0) = value(p0);
                    let (m1, r1) = value(a);
                    (m0 + (m1 - m0) * t, r0 + (r1 - r0) * t)
                }
                (Some(p0), None) => value(p0),
                (None, Some(a)) => value(a),
                (None, None) => global,
            };
            out.push(v);
        }
        out
    };
    let mut mid = Vec::with_capacity(n);
    let mut range = Vec::with_capacity(n);
    for (w, pair) in centers.windows(2).zip(filled.windows(2)) {
        if let ([c0, c1], [(m0, r0), (m1, r1)]) = (w, pair) {
            let span = (c1 - c0) as f64;
            for i in *c0..*c1 {
                let t = (i - c0) as f64 / span;
                mid.push(m0 + (m1 - m0) * t);
                range.push(r0 + (r1 - r0) * t);
            }
        }
    }
    let last = filled.last().copied().unwrap_or(global);
    mid.push(last.0);
    range.push(last.1);
    mid.truncate(n);
    range.truncate(n);
    Thresholds {
        mid,
        range,
        windows: centers.len(),
        rest_windows,
    }
}

/// Excursions below `mid - h*range` that come back above `mid + h*range`
/// (a Schmitt trigger). Invalid samples and samples inside the band keep
/// the state. A run without a crossing on one side is not `bounded`.
fn schmitt_runs(y: &[f64], th: &Thresholds, h: f64) -> Vec<Run> {
    let sides = y.iter().zip(&th.mid).zip(&th.range).map(|((&v, &m), &r)| {
        let band = h * r;
        if !v.is_finite() {
            None
        } else if v < m - band {
            Some(true)
        } else if v > m + band {
            Some(false)
        } else {
            None
        }
    });
    runs_beyond(y.len(), sides)
}

/// How [`locate`] works: the extreme is searched on a smoothed copy (the
/// filtered signal, or a short moving average), a two-sided parabola is fitted
/// to the raw samples up to `fit_level` of the local range above it, and the
/// fit's residual decides: a clean signal keeps the raw extreme (the paper's
/// choice, first frame of a flat bottom), a noisy one takes the fit's vertex.
struct Locator<'a> {
    x: &'a [f64],
    valid: &'a [bool],
    y: &'a [f64],
    range: &'a [f64],
    filtered: bool,
    refine: usize,
    fit_level: f64,
    smooth: usize,
}

/// Noise SD (from second differences), as a fraction of the local range, below
/// which a signal counts as clean.
const CLEAN_NOISE: f64 = 0.005;

impl Locator<'_> {
    fn smoothed(&self, i: usize) -> f64 {
        if self.filtered {
            return self.y.get(i).copied().unwrap_or(f64::NAN);
        }
        let lo = i.saturating_sub(self.smooth);
        let (mut sum, mut m) = (0.0, 0usize);
        for v in self.y.iter().take(i + self.smooth + 1).skip(lo) {
            if v.is_finite() {
                sum += v;
                m += 1;
            }
        }
        if m == 0 {
            f64::NAN
        } else {
            sum / m as f64
        }
    }

    /// True while the fit window may grow over `i`: not above `level` (an
    /// invalid sample does not stop it).
    fn within(&self, i: usize, level: f64) -> bool {
        let v = self.smoothed(i);
        v.is_nan() || v <= level
    }

    /// White-noise SD of the raw samples in `lo..=hi`, from the median
    /// absolute second difference (which a smooth extreme barely has, so a
    /// clean signal is not mistaken for a noisy one).
    fn noise(&self, lo: usize, hi: usize) -> Option<f64> {
        let mut diffs: Vec<f64> = (lo + 1..hi)
            .filter_map(|i| {
                let (a, b, c) = (self.x.get(i - 1)?, self.x.get(i)?, self.x.get(i + 1)?);
                let ok = (i - 1..=i + 1).all(|k| self.valid.get(k) == Some(&true));
                ok.then(|| (a - 2.0 * b + c).abs())
            })
            .collect();
        // For white noise, second differences have SD sqrt(6) * sigma, and
        // the median absolute value of a normal is 0.6745 SD.
        stats::small_median(&mut diffs).map(|m| m / (0.6745 * 6f64.sqrt()))
    }

    /// Where inside `run` the boundary goes; `None` when the run holds no
    /// valid sample (it lies in a gap).
    fn locate(&self, run: Run) -> Option<(usize, Located)> {
        let raw = first_extreme(self.x, self.valid, run.start, run.end, 1.0)?;
        // Coarse extreme on the smoothed signal, at a valid sample.
        let mut coarse: Option<(usize, f64)> = None;
        for i in run.start..=run.end {
            let v = self.smoothed(i);
            if self.valid.get(i) == Some(&true)
                && v.is_finite()
                && coarse.is_none_or(|(_, b)| v < b)
            {
                coarse = Some((i, v));
            }
        }
        let (c, cv) = coarse.unwrap_or((raw, self.x.get(raw).copied().unwrap_or(f64::NAN)));
        let level = cv + self.fit_level * self.range.get(c).copied().unwrap_or(0.0);
        let n = self.x.len();
        let (mut lo, mut hi) = (c, c);
        while lo > 0 && self.within(lo - 1, level) {
            lo -= 1;
        }
        while hi + 1 < n && self.within(hi + 1, level) {
            hi += 1;
        }
        let fit = fit_two_sided(self.x, self.valid, lo, hi);
        let range = self.range.get(c).copied().unwrap_or(0.0);
        let noise = fit
            .and_then(|_| self.noise(lo, hi))
            .map(|sigma| sigma / range)
            .filter(|s| s.is_finite());
        let noisy = noise.is_some_and(|s| s > CLEAN_NOISE);
        let raw_near = |at: usize| {
            let a = at.saturating_sub(self.refine).max(run.start);
            let b = (at + self.refine).min(run.end);
            first_extreme(self.x, self.valid, a, b, 1.0).unwrap_or(at)
        };
        match (fit, noisy) {
            (Some((vertex, _)), true) => {
                let index = nearest_valid(self.valid, vertex, lo.max(run.start), hi.min(run.end))
                    .unwrap_or(raw);
                let located = if self.filtered {
                    Located::Refined {
                        filtered: c,
                        vertex: Some(vertex),
                    }
                } else {
                    Located::ParabolaFit {
                        vertex,
                        raw,
                        noise: noise.unwrap_or(0.0),
                    }
                };
                Some((index, located))
            }
            _ if self.filtered => Some((
                raw_near(c),
                Located::Refined {
                    filtered: c,
                    vertex: None,
                },
            )),
            _ => Some((raw, Located::RawExtreme { noise })),
        }
    }
}

fn nearest_valid(valid: &[bool], at: f64, lo: usize, hi: usize) -> Option<usize> {
    if lo > hi || !at.is_finite() {
        return None;
    }
    let target = at.round().clamp(lo as f64, hi as f64) as usize;
    (0..=hi - lo).find_map(|k| {
        [target.checked_sub(k), target.checked_add(k)]
            .into_iter()
            .flatten()
            .find(|&i| i >= lo && i <= hi && valid.get(i) == Some(&true))
    })
}

/// Least-squares vertex of `a + cl*(t-t0)^2` left of `t0` and
/// `a + cr*(t-t0)^2` right of it (both curvatures positive), over the valid
/// samples of `lo..=hi`. Two curvatures because a catch is rarely symmetric
/// (a slow recovery, a fast drive); one parabola would be pulled to the
/// flatter side.
fn fit_two_sided(x: &[f64], valid: &[bool], lo: usize, hi: usize) -> Option<(f64, f64)> {
    let pts: Vec<(f64, f64)> = (lo..=hi)
        .filter(|&i| valid.get(i) == Some(&true))
        .filter_map(|i| x.get(i).map(|&v| ((i - lo) as f64, v)))
        .collect();
    if pts.len() < 7 {
        return None;
    }
    let base = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let sse = |t0: f64| -> Option<f64> {
        let (mut n, mut su, mut sw, mut suu, mut sww) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let (mut sy, mut suy, mut swy, mut syy) = (0.0, 0.0, 0.0, 0.0);
        let (mut nl, mut nr) = (0, 0);
        for &(t, v) in &pts {
            let yv = v - base;
            let q = (t - t0) * (t - t0);
            n += 1.0;
            sy += yv;
            syy += yv * yv;
            if t < t0 {
                nl += 1;
                su += q;
                suu += q * q;
                suy += q * yv;
            } else {
                nr += 1;
                sw += q;
                sww += q * q;
                swy += q * yv;
            }
        }
        if nl < 3 || nr < 3 || suu <= 0.0 || sww <= 0.0 {
            return None;
        }
        let denom = n - su * su / suu - sw * sw / sww;
        if denom.abs() < 1e-12 {
            return None;
        }
        let a = (sy - su * suy / suu - sw * swy / sww) / denom;
        let cl = (suy - su * a) / suu;
        let cr = (swy - sw * a) / sww;
        if cl <= 0.0 || cr <= 0.0 {
            return None;
        }
        Some(syy - a * sy - cl * suy - cr * swy)
    };
    let span = (hi - lo) as f64;
    let consider = |best: &mut Option<(f64, f64)>, t0: f64| {
        if let Some(e) = sse(t0) {
            if best.is_none_or(|(_, b)| e < b) {
                *best = Some((t0, e));
            }
        }
    };
    let mut best: Option<(f64, f64)> = None;
    let mut t = 0.0;
    while t <= span {
        consider(&mut best, t);
        t += 1.0;
    }
    let (coarse, _) = best?;
    for k in -20..=20 {
        consider(&mut best, coarse + k as f64 * 0.05);
    }
    let dof = pts.len().saturating_sub(4).max(1) as f64;
    best.map(|(t0, e)| (t0 + lo as f64, (e.max(0.0) / dof).sqrt()))
}
