//! Stage 6, refinement: where inside each run the boundary goes. The
//! extreme is searched on a smoothed copy (the low-passed signal, or a
//! short moving average sized from the run), a two-sided parabola is fitted
//! to the raw samples up to `fit_level` of the local range above it, and
//! the fit's residual decides: a clean signal keeps the raw extreme (the
//! paper's choice, first frame of a flat bottom), a noisy one takes the
//! fit's vertex. A run that holds a rest is cut where the rest begins.

use super::bridge::Bridged;
use super::clean::Cleaned;
use super::extremes::raw_extreme;
use super::rests::Rest;
use super::threshold::{noise_sd, Thresholds};
use crate::result::Located;
use crate::runs::Run;
use crate::stats::arrival_sse;

/// Noise SD (from third differences near an extreme, second differences
/// in a rest), as a fraction of the local range, below which a signal
/// counts as clean.
const CLEAN_NOISE: f64 = 0.005;

/// Where the noise is between [`NOISE_FLOOR`] and [`CLEAN_NOISE`], the raw
/// extreme is kept (the paper's choice) while it lies within this many
/// samples of the fitted vertex; further away, noise has pulled it off and
/// the vertex is used.
const MAX_RAW_OFFSET: f64 = 2.0;

/// Noise SD, as a fraction of the local range, below which the raw extreme
/// is always kept: what a smooth extreme's own third differences reach.
const NOISE_FLOOR: f64 = 0.001;

/// The descent onto a rest is fitted from this fraction of the local range
/// above the rest's level, where a parabola still matches it.
const ARRIVAL_LEVEL: f64 = 0.1;

/// The fit never reaches further than this from the coarse extreme, in
/// seconds, so a long flat excursion costs no more than a stroke.
const MAX_FIT_S: f64 = 2.0;

/// What refinement reads.
pub(super) struct Locator<'a> {
    /// The raw samples turned so boundaries are minima (NaN = invalid).
    signed: &'a [f64],
    /// Samples that are neither invalid nor spikes.
    valid: &'a [bool],
    /// The detection signal.
    detection: &'a [f64],
    /// The local range.
    range: &'a [f64],
    /// Whether `detection` is low-passed.
    filtered: bool,
    /// Search radius on the raw signal around a filtered extreme.
    refine: usize,
    /// Fit up to this fraction of the local range above the extreme.
    fit_level: f64,
    /// Longest fit half-width, in samples.
    max_fit: usize,
    /// The rests, sorted.
    rests: &'a [Rest],
    /// Prefix sums of the finite samples of `detection` and their count, for
    /// moving averages in O(1).
    prefix: Vec<(f64, usize)>,
}

impl<'a> Locator<'a> {
    /// A locator over the stages' outputs.
    pub fn new(
        cleaned: &'a Cleaned,
        bridged: &'a Bridged,
        thresholds: &'a Thresholds,
        rests: &'a [Rest],
        rate_hz: f64,
        options: &crate::config::RobustOptions,
    ) -> Self {
        Locator {
            signed: &cleaned.signed,
            valid: &cleaned.valid,
            detection: &bridged.detection,
            range: &thresholds.range,
            filtered: bridged.filtered,
            refine: (options.refine_s * rate_hz).round() as usize,
            fit_level: options.fit_level,
            max_fit: (MAX_FIT_S * rate_hz).round().max(8.0) as usize,
            rests,
            prefix: prefix_sums(&bridged.detection),
        }
    }

    /// Where inside `run` the boundary goes; `None` when the run holds no
    /// valid sample (it lies in a gap).
    pub fn locate(&self, run: Run) -> Option<(usize, Located)> {
        let raw = raw_extreme(self.signed, self.valid, run.start, run.end)?;
        if let Some(found) = self.at_rest(run, raw) {
            return Some(found);
        }
        let smooth = ((run.end - run.start + 1) / 16).clamp(1, self.max_fit / 8);
        let (smoothed_min, smoothed_min_value) = self
            .smoothed_minimum(run, smooth)
            .unwrap_or((raw, self.signed.get(raw).copied().unwrap_or(f64::NAN)));
        let range = self.range.get(smoothed_min).copied().unwrap_or(0.0);
        let level = smoothed_min_value + self.fit_level * range;
        let (mut fit_start, mut fit_end) = (smoothed_min, smoothed_min);
        let (reach_start, reach_end) = (
            smoothed_min.saturating_sub(self.max_fit),
            (smoothed_min + self.max_fit).min(self.signed.len() - 1),
        );
        while fit_start > reach_start && self.within(fit_start - 1, level, smooth) {
            fit_start -= 1;
        }
        while fit_end < reach_end && self.within(fit_end + 1, level, smooth) {
            fit_end += 1;
        }
        let fit = fit_two_sided(self.signed, self.valid, fit_start, fit_end);
        let sigma = fit.and_then(|_| self.noise(fit_start, fit_end));
        let noise = sigma.map(|s| s / range).filter(|s| s.is_finite());
        let pulled = fit.is_some_and(|f| (f.vertex - raw as f64).abs() > MAX_RAW_OFFSET);
        let noisy = noise.is_some_and(|s| s > CLEAN_NOISE || (s > NOISE_FLOOR && pulled));
        match (fit.map(|f| f.vertex), noisy) {
            (Some(vertex), true) => {
                let index = nearest_valid(
                    self.valid,
                    vertex,
                    fit_start.max(run.start),
                    fit_end.min(run.end),
                )
                .unwrap_or(raw);
                let located = if self.filtered {
                    Located::Refined {
                        filtered: smoothed_min,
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
            _ if self.filtered => {
                let from = smoothed_min.saturating_sub(self.refine).max(run.start);
                let to = (smoothed_min + self.refine).min(run.end);
                let index = raw_extreme(self.signed, self.valid, from, to).unwrap_or(smoothed_min);
                Some((
                    index,
                    Located::Refined {
                        filtered: smoothed_min,
                        vertex: None,
                    },
                ))
            }
            _ => Some((raw, Located::RawExtreme { noise })),
        }
    }

    /// A run holding a rest is cut where the rest begins: at the raw extreme
    /// when it lies before the rest's end and the signal is clean there;
    /// otherwise where a parabola coming down onto the rest's level meets
    /// it (see [`fit_arrival`]), or at the rest's first still sample.
    fn at_rest(&self, run: Run, raw: usize) -> Option<(usize, Located)> {
        let rest = self
            .rests
            .iter()
            .find(|r| r.start >= run.start && r.end <= run.end)?;
        let part = self.signed.get(rest.start..=rest.end)?;
        let range = self.range.get(rest.start).copied().unwrap_or(0.0);
        let clean = noise_sd(part, &mut Vec::new()).is_some_and(|s| s <= CLEAN_NOISE * range);
        let first_still = (rest.start..=rest.end)
            .find(|&i| self.valid.get(i) == Some(&true))
            .unwrap_or(raw);
        let index = if clean && raw <= rest.end {
            raw
        } else {
            let mut still: Vec<f64> = part.iter().copied().filter(|v| v.is_finite()).collect();
            let level = crate::stats::median(&mut still).unwrap_or(f64::NAN);
            let top = level + ARRIVAL_LEVEL * range;
            let mut approach_start = rest.start;
            while approach_start > run.start.max(rest.start.saturating_sub(self.max_fit))
                && self
                    .signed
                    .get(approach_start - 1)
                    .is_none_or(|v| v.is_nan() || *v <= top)
            {
                approach_start -= 1;
            }
            let approach_end = (rest.start + self.max_fit / 4).min(rest.end);
            fit_arrival(self.signed, self.valid, approach_start, approach_end, level)
                .and_then(|t| nearest_valid(self.valid, t, approach_start, approach_end))
                .unwrap_or(first_still)
        };
        let rest_frames = rest.last + 1 - rest.first;
        Some((index, Located::RestStart { rest_frames }))
    }

    /// The lowest smoothed value of `run` at a valid sample.
    fn smoothed_minimum(&self, run: Run, smooth: usize) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for i in run.start..=run.end {
            if self.valid.get(i) != Some(&true) {
                continue;
            }
            let v = self.smoothed(i, smooth);
            if v.is_finite() && best.is_none_or(|(_, b)| v < b) {
                best = Some((i, v));
            }
        }
        best
    }

    /// The detection signal at `i`, or its moving average over `i ± smooth`.
    fn smoothed(&self, i: usize, smooth: usize) -> f64 {
        if self.filtered {
            return self.detection.get(i).copied().unwrap_or(f64::NAN);
        }
        let lo = i.saturating_sub(smooth);
        let hi = (i + smooth + 1).min(self.detection.len());
        match (self.prefix.get(lo), self.prefix.get(hi)) {
            (Some(&(a, m)), Some(&(b, k))) if k > m => (b - a) / (k - m) as f64,
            _ => f64::NAN,
        }
    }

    /// True while the fit window may grow over `i`: not above `level` (an
    /// invalid sample does not stop it).
    fn within(&self, i: usize, level: f64, smooth: usize) -> bool {
        let v = self.smoothed(i, smooth);
        v.is_nan() || v <= level
    }

    /// White-noise SD of the valid raw samples in `lo..=hi`, from the
    /// median absolute third difference (SD `sqrt(20) * sigma` for white
    /// noise; a smooth extreme has almost none).
    fn noise(&self, lo: usize, hi: usize) -> Option<f64> {
        let part: Vec<f64> = (lo..=hi)
            .map(|i| match (self.signed.get(i), self.valid.get(i)) {
                (Some(&v), Some(true)) => v,
                _ => f64::NAN,
            })
            .collect();
        let mut d3: Vec<f64> = part
            .windows(4)
            .map(|w| match w {
                [a, b, c, d] => (d - 3.0 * c + 3.0 * b - a).abs(),
                _ => f64::NAN,
            })
            .filter(|v| v.is_finite())
            .collect();
        crate::stats::median(&mut d3).map(|m| m / (0.6745 * 20f64.sqrt()))
    }
}

/// Where a descent onto a flat level ends: the `t0` of the least-squares
/// fit of `level + c (t0 - t)^2` before `t0` and `level` from `t0` on, over
/// the valid samples of `lo..=hi` (`c` free, at least 0). `None` with too
/// few samples.
fn fit_arrival(x: &[f64], valid: &[bool], lo: usize, hi: usize, level: f64) -> Option<f64> {
    let pts: Vec<(f64, f64)> = (lo..=hi)
        .filter(|&i| valid.get(i) == Some(&true))
        .filter_map(|i| x.get(i).map(|&v| (i as f64, v - level)))
        .collect();
    if pts.len() < 5 || !level.is_finite() {
        return None;
    }
    (lo..=hi)
        .map(|t| (t as f64, arrival_sse(&pts, t as f64)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(t, _)| t)
}

/// `out[j]` = (sum, count) of the finite values among `y[..j]`. A moving
/// average from two of them carries a rounding error near 1e-16 of the
/// running sum, far below any signal's resolution; it only places the
/// coarse extreme, never a clean boundary.
fn prefix_sums(y: &[f64]) -> Vec<(f64, usize)> {
    let mut out = Vec::with_capacity(y.len() + 1);
    let (mut sum, mut m) = (0.0, 0usize);
    out.push((sum, m));
    for v in y {
        if v.is_finite() {
            sum += v;
            m += 1;
        }
        out.push((sum, m));
    }
    out
}

/// The valid sample of `lo..=hi` nearest to `at`.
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
fn fit_two_sided(x: &[f64], valid: &[bool], lo: usize, hi: usize) -> Option<Fit> {
    let pts: Vec<(f64, f64)> = (lo..=hi)
        .filter(|&i| valid.get(i) == Some(&true))
        .filter_map(|i| x.get(i).map(|&v| ((i - lo) as f64, v)))
        .collect();
    if pts.len() < 7 {
        return None;
    }
    let base = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let sums = Sums::new(&pts, base);
    let span = (hi - lo) as f64;
    let consider = |best: &mut Option<(f64, f64, f64)>, t0: f64| {
        if let Some((e, c)) = sums.sse(&pts, t0) {
            if best.is_none_or(|(_, b, _)| e < b) {
                *best = Some((t0, e, c));
            }
        }
    };
    let mut best: Option<(f64, f64, f64)> = None;
    let mut t = 0.0;
    while t <= span {
        consider(&mut best, t);
        t += 1.0;
    }
    let (coarse, _, _) = best?;
    for k in -20..=20 {
        consider(&mut best, coarse + k as f64 * 0.05);
    }
    best.map(|(t0, _, _)| Fit {
        vertex: t0 + lo as f64,
    })
}

/// Prefix sums of `t^k` (k = 0..4) and `y t^k` (k = 0..2) over the fit's
/// points, so the least-squares fit for any vertex `t0` costs O(1) (plus a
/// binary search) instead of a pass over the points.
struct Sums {
    /// `p[j][k]`: sum of `t^k` over the first `j` points.
    p: Vec<[f64; 5]>,
    /// `q[j][k]`: sum of `y t^k` over the first `j` points.
    q: Vec<[f64; 3]>,
    /// Sum of `y^2` over all points.
    yy: f64,
}

impl Sums {
    fn new(pts: &[(f64, f64)], base: f64) -> Sums {
        let mut p = Vec::with_capacity(pts.len() + 1);
        let mut q = Vec::with_capacity(pts.len() + 1);
        let (mut a, mut b, mut yy) = ([0.0; 5], [0.0; 3], 0.0);
        p.push(a);
        q.push(b);
        for &(t, v) in pts {
            let y = v - base;
            let mut tk = 1.0;
            for slot in a.iter_mut() {
                *slot += tk;
                tk *= t;
            }
            (b[0], b[1], b[2]) = (b[0] + y, b[1] + y * t, b[2] + y * t * t);
            yy += y * y;
            p.push(a);
            q.push(b);
        }
        Sums { p, q, yy }
    }

    /// Sums of `(t - t0)^2`, `(t - t0)^4`, `(t - t0)^2 y` and the count over
    /// points `from..to`.
    fn side(&self, from: usize, to: usize, t0: f64) -> Option<(f64, f64, f64, f64)> {
        let (pa, pb) = (self.p.get(from)?, self.p.get(to)?);
        let (qa, qb) = (self.q.get(from)?, self.q.get(to)?);
        let s = |k: usize| pb.get(k).zip(pa.get(k)).map_or(0.0, |(b, a)| b - a);
        let r = |k: usize| qb.get(k).zip(qa.get(k)).map_or(0.0, |(b, a)| b - a);
        let (t2, t3, t4) = (t0 * t0, t0 * t0 * t0, t0 * t0 * t0 * t0);
        let q2 = s(2) - 2.0 * t0 * s(1) + t2 * s(0);
        let q4 = s(4) - 4.0 * t0 * s(3) + 6.0 * t2 * s(2) - 4.0 * t3 * s(1) + t4 * s(0);
        let qy = r(2) - 2.0 * t0 * r(1) + t2 * r(0);
        Some((q2, q4, qy, s(0)))
    }

    /// The residual sum of squares of the best fit with its vertex at `t0`,
    /// and the smaller curvature; `None` when either side has fewer than
    /// three points or a curvature is not positive.
    fn sse(&self, pts: &[(f64, f64)], t0: f64) -> Option<(f64, f64)> {
        let m = pts.len();
        let j = pts.partition_point(|p| p.0 < t0);
        let (su, suu, suy, nl) = self.side(0, j, t0)?;
        let (sw, sww, swy, nr) = self.side(j, m, t0)?;
        if nl < 3.0 || nr < 3.0 || suu <= 0.0 || sww <= 0.0 {
            return None;
        }
        let n = m as f64;
        let sy = self.q.get(m).map_or(0.0, |q| q[0]);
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
        Some((self.yy - a * sy - cl * suy - cr * swy, cl.min(cr)))
    }
}

/// A two-sided parabola fitted to an extreme.
#[derive(Debug, Clone, Copy)]
struct Fit {
    /// The vertex, in fractional samples.
    vertex: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_arrival_on_a_rest_is_where_the_descent_ends() {
        let x: Vec<f64> = (0..80)
            .map(|i| {
                if i < 30 {
                    0.02 * (30 - i) as f64 * (30 - i) as f64
                } else {
                    0.0
                }
            })
            .collect();
        let valid = vec![true; x.len()];
        assert_eq!(fit_arrival(&x, &valid, 0, 60, 0.0), Some(30.0));
        assert_eq!(fit_arrival(&x, &valid, 0, 2, 0.0), None);
    }

    #[test]
    fn the_two_sided_fit_finds_an_asymmetric_vertex() {
        // Steep on the left, flat on the right, vertex at 20.3.
        let x: Vec<f64> = (0..60)
            .map(|i| {
                let t = i as f64 - 20.3;
                if t < 0.0 {
                    4.0 * t * t
                } else {
                    0.5 * t * t
                }
            })
            .collect();
        let valid = vec![true; x.len()];
        let f = fit_two_sided(&x, &valid, 5, 50).unwrap();
        let v = f.vertex;
        assert!((v - 20.3).abs() < 0.06, "{v}");
        assert_eq!(nearest_valid(&valid, v, 0, 59), Some(20));
        assert!(fit_two_sided(&x, &valid, 0, 4).is_none());
    }
}
