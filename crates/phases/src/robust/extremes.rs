//! Stage 7, extremes: the minimum phase duration that keeps candidates
//! apart (and, for the threshold passes of stage 3, one quick candidate per
//! bounded run: its lowest sample). The minimum
//! follows the local period (the median of the neighbouring intervals), so
//! a rate change cannot merge strokes and chatter cannot split them.

use crate::config::RobustOptions;
use crate::runs::{first_extreme, Run};

/// How many intervals on each side of a boundary make its local period.
const NEIGHBOURS: usize = 4;

/// The first lowest valid sample of each bounded run (a quick candidate for
/// the threshold passes; the final boundaries are placed by refinement).
pub(super) fn run_minima(y: &[f64], runs: &[Run]) -> Vec<(usize, f64)> {
    runs.iter()
        .filter(|r| r.bounded)
        .filter_map(|r| {
            let part = y.get(r.start..=r.end)?;
            let (k, v) = part
                .iter()
                .enumerate()
                .filter(|(_, v)| v.is_finite())
                .min_by(|a, b| a.1.total_cmp(b.1))?;
            Some((r.start + k, *v))
        })
        .collect()
}

/// The local period at each of the sorted `indices`, in samples: the median
/// of up to [`NEIGHBOURS`] intervals on each side. `None` with fewer than
/// two indices.
pub(super) fn local_periods(indices: &[usize]) -> Option<Vec<f64>> {
    let gaps: Vec<f64> = indices.windows(2).map(|w| (w[1] - w[0]) as f64).collect();
    if gaps.is_empty() {
        return None;
    }
    let mut buf = Vec::with_capacity(2 * NEIGHBOURS);
    Some(
        (0..indices.len())
            .map(|k| {
                buf.clear();
                let lo = k.saturating_sub(NEIGHBOURS);
                let hi = (k + NEIGHBOURS).min(gaps.len());
                buf.extend_from_slice(gaps.get(lo..hi).unwrap_or(&[]));
                buf.sort_unstable_by(f64::total_cmp);
                match buf.len() {
                    0 => f64::NAN,
                    m if m % 2 == 1 => buf[m / 2],
                    m => (buf[m / 2 - 1] + buf[m / 2]) / 2.0,
                }
            })
            .collect(),
    )
}

/// The minimum phase duration at each candidate, in samples: `min_phase_s`
/// when given, otherwise `min_phase_periods` of the local period.
pub(super) fn min_frames(indices: &[usize], rate_hz: f64, options: &RobustOptions) -> Vec<usize> {
    if let Some(s) = options.min_phase_s {
        return vec![(s * rate_hz).round() as usize; indices.len()];
    }
    match local_periods(indices) {
        Some(p) => p
            .iter()
            .map(|&p| (options.min_phase_periods * p).round() as usize)
            .collect(),
        None => vec![0; indices.len()],
    }
}

/// A candidate dropped by [`keep_apart`].
pub(super) struct TooClose {
    /// Position of the dropped candidate in the input.
    pub dropped: usize,
    /// Position of the candidate kept instead.
    pub kept: usize,
    /// The minimum duration that was violated, in samples.
    pub min_frames: usize,
}

/// Of two consecutive candidates closer than the smaller of their minimum
/// durations, keeps the lower one. Returns the positions kept and the drops.
pub(super) fn keep_apart(values: &[(usize, f64)], min: &[usize]) -> (Vec<usize>, Vec<TooClose>) {
    let mut kept: Vec<usize> = Vec::with_capacity(values.len());
    let mut drops = Vec::new();
    for (k, &(index, value)) in values.iter().enumerate() {
        let last = kept.last().copied();
        let Some((j, (li, lv))) = last.and_then(|j| values.get(j).map(|v| (j, *v))) else {
            kept.push(k);
            continue;
        };
        let limit = min
            .get(k)
            .copied()
            .unwrap_or(0)
            .min(min.get(j).copied().unwrap_or(0));
        if index.saturating_sub(li) >= limit {
            kept.push(k);
        } else if value < lv {
            if let Some(slot) = kept.last_mut() {
                *slot = k;
            }
            drops.push(TooClose {
                dropped: j,
                kept: k,
                min_frames: limit,
            });
        } else {
            drops.push(TooClose {
                dropped: k,
                kept: j,
                min_frames: limit,
            });
        }
    }
    (kept, drops)
}

/// The candidates' sample indices after [`keep_apart`] with local minimum
/// durations: the cycles a threshold pass is rebuilt from.
pub(super) fn cycle_boundaries(
    y: &[f64],
    runs: &[Run],
    rate_hz: f64,
    options: &RobustOptions,
) -> Vec<usize> {
    let minima = run_minima(y, runs);
    let indices: Vec<usize> = minima.iter().map(|&(index, _)| index).collect();
    let (kept, _) = keep_apart(&minima, &min_frames(&indices, rate_hz, options));
    kept.iter()
        .filter_map(|&k| indices.get(k).copied())
        .collect()
}

/// The first lowest valid sample of `x` in `start..=end`.
pub(super) fn raw_extreme(x: &[f64], valid: &[bool], start: usize, end: usize) -> Option<usize> {
    first_extreme(x, valid, start, end, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_periods_follow_a_rate_step() {
        let idx: Vec<usize> = (0..6)
            .map(|k| k * 300)
            .chain((1..7).map(|k| 1500 + k * 150))
            .collect();
        let p = local_periods(&idx).unwrap();
        assert_eq!(p[0], 300.0);
        assert_eq!(*p.last().unwrap(), 150.0);
        // At the step the median mixes both, and half of it stays below the
        // fast strokes' period.
        assert!(p.iter().all(|&v| 0.5 * v < 150.0 || v == 300.0));
        assert!(local_periods(&[3]).is_none());
    }

    #[test]
    fn chatter_is_dropped_and_the_lower_candidate_kept() {
        let c = [
            (100, -1.0),
            (110, -0.2),
            (300, -0.9),
            (305, -1.1),
            (500, -1.0),
        ];
        let (kept, drops) = keep_apart(&c, &[100; 5]);
        assert_eq!(kept, vec![0, 3, 4]);
        assert_eq!(drops.len(), 2);
        assert_eq!((drops[0].dropped, drops[0].kept), (1, 0));
        assert_eq!((drops[1].dropped, drops[1].kept), (2, 3));
    }

    #[test]
    fn one_candidate_per_bounded_run() {
        let y = [3.0, 1.0, 0.0, 0.0, 2.0, 3.0, -1.0, 3.0];
        let runs = [
            Run {
                start: 1,
                end: 3,
                bounded: true,
            },
            Run {
                start: 6,
                end: 7,
                bounded: false,
            },
        ];
        assert_eq!(run_minima(&y, &runs), vec![(2, 0.0)]);
    }
}
