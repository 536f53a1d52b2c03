//! Stage 3, local threshold: a midline and a hysteresis half-band for every
//! sample. It is seeded by sliding windows sized from the fundamental
//! period, then rebuilt from the neighbouring cycles (the extremes of the
//! cycle holding the sample and of the cycle on each side), so it follows
//! rate changes, drift, fading and rests with no global number.

use crate::config::RobustOptions;
use crate::stats;

/// The threshold in force at each sample, in the domain where boundaries
/// are minima: an excursion must go below `mid - band` and come back above
/// `mid + band`.
pub(super) struct Thresholds {
    /// Local midline.
    pub mid: Vec<f64>,
    /// Local range (high minus low extreme).
    pub range: Vec<f64>,
    /// Hysteresis half-band.
    pub band: Vec<f64>,
    /// Seed windows (0 once rebuilt from cycles).
    pub windows: usize,
    /// Seed windows judged to be rests.
    pub rest_windows: usize,
    /// Cycles the threshold was rebuilt from (0 for the seed).
    pub cycles: usize,
}

/// White-noise SD of the finite samples of `y`, from the median absolute
/// second difference (which a smooth wave barely has, so a clean signal is
/// not mistaken for a noisy one). `buf` is scratch space.
pub(super) fn noise_sd(y: &[f64], buf: &mut Vec<f64>) -> Option<f64> {
    buf.clear();
    buf.extend(
        y.windows(3)
            .filter_map(|w| match w {
                [a, b, c] => Some((a - 2.0 * b + c).abs()),
                _ => None,
            })
            .filter(|v| v.is_finite()),
    );
    // For white noise, second differences have SD sqrt(6) * sigma, and the
    // median absolute value of a normal is 0.6745 SD.
    stats::median(buf).map(|m| m / (0.6745 * 6f64.sqrt()))
}

/// The half-band: `hysteresis` of the range, and at least `noise_band`
/// noise SDs.
fn band(options: &RobustOptions, range: f64, sigma: f64) -> f64 {
    (options.hysteresis * range).max(options.noise_band * sigma)
}

/// The seed: robust extremes over windows of `window` samples every half
/// window, interpolated to every sample. Windows whose range is below
/// `rest_fraction` of the global robust range (rests), or that hold too few
/// valid samples, borrow their threshold from the nearest active windows.
pub(super) fn seed(
    y: &[f64],
    window: usize,
    options: &RobustOptions,
    glo: f64,
    ghi: f64,
) -> Thresholds {
    let n = y.len();
    let hop = (window / 2).max(1);
    let half = window / 2;
    let mut centers: Vec<usize> = (0..n).step_by(hop).collect();
    if centers.last() != Some(&(n - 1)) {
        centers.push(n - 1);
    }
    let rest_range = options.rest_fraction * (ghi - glo);
    let mut buf = Vec::with_capacity(window + 1);
    let blocks: Vec<Option<(f64, f64)>> = centers
        .iter()
        .map(|&c| {
            let (lo, hi) = (c.saturating_sub(half), (c + half).min(n - 1));
            buf.clear();
            buf.extend(
                y.get(lo..=hi)
                    .unwrap_or(&[])
                    .iter()
                    .filter(|v| v.is_finite()),
            );
            if buf.len() < 3.max((hi + 1 - lo) / 10) {
                return None;
            }
            let a = stats::percentile_in_place(&mut buf, options.percentile)?;
            let b = stats::percentile_in_place(&mut buf, 100.0 - options.percentile)?;
            (b - a >= rest_range && b > a).then_some(((a + b) / 2.0, b - a))
        })
        .collect();
    let rest_windows = blocks.iter().filter(|b| b.is_none()).count();
    let filled = borrow_from_active(&blocks, ((glo + ghi) / 2.0, ghi - glo));
    let (mid, range) = interpolate_centers(&centers, &filled, n);
    let sigma = noise_sd(y, &mut buf).unwrap_or(0.0);
    let band = range.iter().map(|&r| band(options, r, sigma)).collect();
    Thresholds {
        mid,
        range,
        band,
        windows: centers.len(),
        rest_windows,
        cycles: 0,
    }
}

/// Fills the `None` blocks linearly between the nearest active ones (the
/// nearest one at the ends; `global` when none is active).
fn borrow_from_active(blocks: &[Option<(f64, f64)>], global: (f64, f64)) -> Vec<(f64, f64)> {
    let active: Vec<usize> = (0..blocks.len())
        .filter(|&b| matches!(blocks.get(b), Some(Some(_))))
        .collect();
    let value = |k: usize| blocks.get(k).copied().flatten().unwrap_or(global);
    let mut next = 0usize; // index into `active` of the first active block >= b
    (0..blocks.len())
        .map(|b| {
            while active.get(next).is_some_and(|&a| a < b) {
                next += 1;
            }
            let after = active.get(next).copied();
            let before = next.checked_sub(1).and_then(|k| active.get(k)).copied();
            match (before, after) {
                (_, Some(a)) if a == b => value(a),
                (Some(p0), Some(a)) => {
                    let t = (b - p0) as f64 / (a - p0) as f64;
                    let ((m0, r0), (m1, r1)) = (value(p0), value(a));
                    (m0 + (m1 - m0) * t, r0 + (r1 - r0) * t)
                }
                (Some(p0), None) => value(p0),
                (None, Some(a)) => value(a),
                (None, None) => global,
            }
        })
        .collect()
}

/// Linear interpolation of per-centre `(mid, range)` to every sample.
fn interpolate_centers(centers: &[usize], values: &[(f64, f64)], n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut mid = Vec::with_capacity(n);
    let mut range = Vec::with_capacity(n);
    for (w, pair) in centers.windows(2).zip(values.windows(2)) {
        if let ([c0, c1], [(m0, r0), (m1, r1)]) = (w, pair) {
            let span = (c1 - c0) as f64;
            for i in *c0..*c1 {
                let t = (i - c0) as f64 / span;
                mid.push(m0 + (m1 - m0) * t);
                range.push(r0 + (r1 - r0) * t);
            }
        }
    }
    let last = values.last().copied().unwrap_or((f64::NAN, f64::NAN));
    mid.resize(n, last.0);
    range.resize(n, last.1);
    (mid, range)
}

/// Extremes and noise of one cycle.
#[derive(Clone, Copy)]
struct CycleStats {
    lo: f64,
    hi: f64,
    sigma: f64,
}

/// The threshold rebuilt from the cycles between consecutive `bounds`: each
/// sample takes the lowest low, the highest high and the largest noise of
/// its own cycle and the one on each side. Samples before the first bound
/// or after the last use the nearest cycle; a cycle with no valid sample
/// keeps `fallback`'s threshold. `None` with fewer than two bounds.
pub(super) fn from_cycles(
    y: &[f64],
    bounds: &[usize],
    options: &RobustOptions,
    fallback: &Thresholds,
) -> Option<Thresholds> {
    if bounds.len() < 2 {
        return None;
    }
    let mut buf = Vec::new();
    let stats: Vec<Option<CycleStats>> = bounds
        .windows(2)
        .map(|w| {
            let part = y.get(*w.first()?..=*w.last()?)?;
            let (lo, hi) = stats::min_max(part)?;
            let sigma = noise_sd(part, &mut buf).unwrap_or(0.0);
            Some(CycleStats { lo, hi, sigma })
        })
        .collect();
    let cycles = stats.len();
    let n = y.len();
    let (mut mid, mut range, mut band_v) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for k in 0..cycles {
        let near = stats
            .get(k.saturating_sub(1)..(k + 2).min(cycles))
            .unwrap_or(&[]);
        let to = if k + 1 == cycles {
            n
        } else {
            bounds.get(k + 1).copied().unwrap_or(n).min(n)
        }
        .max(mid.len());
        let from = mid.len().min(to);
        match near.iter().flatten().copied().reduce(|a, b| CycleStats {
            lo: a.lo.min(b.lo),
            hi: a.hi.max(b.hi),
            sigma: a.sigma.max(b.sigma),
        }) {
            Some(merged) => {
                let merged_range = merged.hi - merged.lo;
                mid.resize(to, (merged.lo + merged.hi) / 2.0);
                range.resize(to, merged_range);
                band_v.resize(to, band(options, merged_range, merged.sigma));
            }
            None => {
                let part = |v: &[f64]| v.get(from..to).unwrap_or(&[]).to_vec();
                mid.extend(part(&fallback.mid));
                range.extend(part(&fallback.range));
                band_v.extend(part(&fallback.band));
            }
        }
    }
    Some(Thresholds {
        mid,
        range,
        band: band_v,
        windows: 0,
        rest_windows: 0,
        cycles,
    })
}

#[cfg(test)]
impl Thresholds {
    /// A flat threshold: midline 0, `range` everywhere, the band 5 % of it.
    pub(super) fn flat(n: usize, range: f64) -> Thresholds {
        Thresholds {
            mid: vec![0.0; n],
            range: vec![range; n],
            band: vec![0.05 * range; n],
            windows: 1,
            rest_windows: 0,
            cycles: 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wave(n: usize, period: f64) -> Vec<f64> {
        (0..n)
            .map(|i| -(2.0 * std::f64::consts::PI * i as f64 / period).cos())
            .collect()
    }

    #[test]
    fn the_seed_follows_a_drift() {
        let y: Vec<f64> = wave(2000, 100.0)
            .into_iter()
            .enumerate()
            .map(|(i, v)| v + i as f64 / 1000.0)
            .collect();
        let th = seed(&y, 200, &RobustOptions::default(), -1.0, 3.0);
        assert!((th.mid[300] - 0.3).abs() < 0.15, "{}", th.mid[300]);
        assert!((th.mid[1700] - 1.7).abs() < 0.15, "{}", th.mid[1700]);
        assert!(th.band.iter().all(|&b| (b - 0.1).abs() < 0.02));
    }

    #[test]
    fn cycles_give_each_stroke_its_neighbours_extremes() {
        // Three cycles of rising amplitude: each sample sees its own and the
        // neighbouring cycles' extremes.
        let y: Vec<f64> = (0..300)
            .map(|i| {
                -(1.0 + (i / 100) as f64) * (2.0 * std::f64::consts::PI * i as f64 / 100.0).cos()
            })
            .collect();
        let fallback = seed(&y, 300, &RobustOptions::default(), -3.0, 3.0);
        let th = from_cycles(
            &y,
            &[0, 100, 200, 299],
            &RobustOptions::default(),
            &fallback,
        )
        .unwrap();
        assert_eq!(th.cycles, 3);
        // Cycle 1 ends on sample 200, the first low of amplitude 3.
        assert!((th.range[50] - 5.0).abs() < 0.1, "{}", th.range[50]);
        assert!((th.range[250] - 6.0).abs() < 0.1, "{}", th.range[250]);
        assert!((th.band[150] - 0.05 * th.range[150]).abs() < 1e-9);
        assert!(from_cycles(&y, &[5], &RobustOptions::default(), &fallback).is_none());
    }

    #[test]
    fn noise_sd_ignores_a_smooth_wave() {
        let mut buf = Vec::new();
        assert!(noise_sd(&wave(1000, 100.0), &mut buf).unwrap() < 0.005);
        let alt: Vec<f64> = (0..1000)
            .map(|i| if i % 2 == 0 { 0.1 } else { -0.1 })
            .collect();
        assert!(noise_sd(&alt, &mut buf).unwrap() > 0.1);
    }
}
