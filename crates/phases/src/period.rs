//! Period estimation by autocorrelation, for defaults that follow the
//! signal (minimum phase duration, threshold window).

/// A peak of the autocorrelation at least this fraction of the highest one
/// counts as "close to the best": the first such peak is the fundamental.
pub const FUNDAMENTAL: f64 = 0.6;

/// Estimates the fundamental period of `x` (all finite) in seconds.
///
/// The series is detrended (least-squares line), block-averaged so the work
/// stays near 4e7 multiply-adds even for hours of data, and its biased
/// autocorrelation is searched, after its first zero crossing and up to
/// `max_period_s` (and a third of the series), for the shortest lag whose
/// peak comes within [`FUNDAMENTAL`] of the highest peak: never a multiple
/// of the stroke, even where alternating strokes or a super-period make the
/// multiple's peak the highest. The peak is refined by a parabola. `None`
/// when no peak reaches 0.2, i.e. the signal is not periodic enough to
/// trust.
pub fn estimate_period(x: &[f64], rate_hz: f64, max_period_s: f64) -> Option<f64> {
    let n = x.len();
    if n < 8 || rate_hz.is_nan() || rate_hz <= 0.0 || x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let max_lag = ((max_period_s * rate_hz) as usize).min(n / 3);
    if max_lag < 4 {
        return None;
    }
    let work = n as f64 * max_lag as f64;
    let step = ((work / 4e7).sqrt().ceil() as usize).max(1);
    let detrended = detrend(x);
    let decimated: Vec<f64> = detrended
        .chunks(step)
        .map(|c| c.iter().sum::<f64>() / c.len() as f64)
        .collect();
    let max_lag = max_lag / step;
    if max_lag < 4 {
        return None;
    }
    let energy: f64 = decimated.iter().map(|v| v * v).sum();
    let scale = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    // A residue of rounding after detrending is no periodicity.
    if energy.is_nan() || energy <= (1e-9 * scale).powi(2) * decimated.len() as f64 {
        return None;
    }
    let acf: Vec<f64> = (0..=max_lag)
        .map(|lag| {
            decimated
                .iter()
                .zip(decimated.iter().skip(lag))
                .map(|(a, b)| a * b)
                .sum::<f64>()
                / energy
        })
        .collect();
    let first_neg = acf.iter().position(|&r| r < 0.0)?;
    let best_r = acf
        .iter()
        .skip(first_neg)
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    if best_r < 0.2 {
        return None;
    }
    // The fundamental: the first peak close to the best one, not the best
    // itself, which on a long session is often a multiple of the stroke
    // (alternating strokes, a super-period).
    let best = (first_neg.max(1)..acf.len().saturating_sub(1)).find(|&i| {
        let r = acf.get(i).copied().unwrap_or(f64::NAN);
        r >= FUNDAMENTAL * best_r
            && acf.get(i - 1).is_some_and(|&a| r >= a)
            && acf.get(i + 1).is_some_and(|&c| r >= c)
    })?;
    // Refine on the unbiased autocorrelation: the biased one's (1 - lag/n)
    // taper pulls the peak towards shorter lags.
    let len = decimated.len() as f64;
    let unbiased = |lag: usize| acf.get(lag).map(|&v| v * len / (len - lag as f64));
    let (Some(left), Some(peak), Some(right)) =
        (unbiased(best - 1), unbiased(best), unbiased(best + 1))
    else {
        return None;
    };
    let denom = left - 2.0 * peak + right;
    let shift = if denom < 0.0 {
        (0.5 * (left - right) / denom).clamp(-0.5, 0.5)
    } else {
        0.0
    };
    Some((best as f64 + shift) * step as f64 / rate_hz)
}

fn detrend(x: &[f64]) -> Vec<f64> {
    let n = x.len() as f64;
    let mean_t = (n - 1.0) / 2.0;
    let mean_x = x.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, v) in x.iter().enumerate() {
        let t = i as f64 - mean_t;
        sxy += t * (v - mean_x);
        sxx += t * t;
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    x.iter()
        .enumerate()
        .map(|(i, v)| v - mean_x - slope * (i as f64 - mean_t))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_sine_period_despite_drift() {
        let rate = 100.0;
        let x: Vec<f64> = (0..3000)
            .map(|i| {
                let t = i as f64 / rate;
                (2.0 * std::f64::consts::PI * t / 1.55).sin() + 0.1 * t
            })
            .collect();
        let p = estimate_period(&x, rate, 10.0).unwrap();
        assert!((p - 1.55).abs() < 0.02, "{p}");
    }

    #[test]
    fn long_series_are_decimated_but_still_right() {
        let rate = 200.0;
        let x: Vec<f64> = (0..720_000)
            .map(|i| (2.0 * std::f64::consts::PI * i as f64 / rate / 2.3).cos())
            .collect();
        let p = estimate_period(&x, rate, 20.0).unwrap();
        assert!((p - 2.3).abs() < 0.05, "{p}");
    }

    #[test]
    fn the_fundamental_wins_over_a_higher_multiple() {
        // Alternating strong and weak strokes of 2 s: the best peak is at
        // 4 s (the pattern), the fundamental at 2 s.
        let rate = 50.0;
        let x: Vec<f64> = (0..30_000)
            .map(|i| {
                let t = i as f64 / rate;
                let reach = if (t / 2.0) as usize % 2 == 0 {
                    1.0
                } else {
                    0.6
                };
                reach * (2.0 * std::f64::consts::PI * t / 2.0).cos()
            })
            .collect();
        let p = estimate_period(&x, rate, 20.0).unwrap();
        assert!((p - 2.0).abs() < 0.05, "{p}");
    }

    #[test]
    fn no_period_in_a_ramp_or_tiny_input() {
        let ramp: Vec<f64> = (0..1000).map(|i| i as f64).collect();
        assert_eq!(estimate_period(&ramp, 100.0, 10.0), None);
        assert_eq!(estimate_period(&[1.0, 2.0], 100.0, 10.0), None);
    }
}
