//! Stage 4, runs: the excursions below `mid - band` that come back above
//! `mid + band` (a Schmitt trigger on the local threshold). Invalid samples
//! and samples inside the band keep the state, so noise near the midline
//! and gaps cannot start a new run.

use super::threshold::Thresholds;
use crate::runs::{runs_beyond, Run};

/// Stage 4. A run without a crossing on one side is not `bounded`.
pub(super) fn schmitt(y: &[f64], th: &Thresholds) -> Vec<Run> {
    let sides = y
        .iter()
        .zip(&th.mid)
        .zip(&th.band)
        .map(|((&v, &m), &band)| {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chatter_inside_the_band_starts_no_run() {
        let y = [1.0, -1.0, 0.05, -0.05, 0.05, -1.0, 1.0, -0.04, 0.03, 1.0];
        let th = Thresholds {
            mid: vec![0.0; y.len()],
            range: vec![2.0; y.len()],
            band: vec![0.1; y.len()],
            windows: 1,
            rest_windows: 0,
            cycles: 0,
        };
        let runs = schmitt(&y, &th);
        assert_eq!(runs.len(), 1);
        assert_eq!((runs[0].start, runs[0].end, runs[0].bounded), (1, 5, true));
    }
}
