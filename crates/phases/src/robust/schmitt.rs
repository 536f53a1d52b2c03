//! Stage 5, runs: the excursions below `mid - band` that come back above
//! `mid + band` (a Schmitt trigger on the local threshold). Samples inside
//! the band keep the state, so noise near the midline cannot start a new
//! run. The trigger runs on each stretch of valid data separately (the
//! detection signal is invalid only at its ends and in gaps too long to
//! bridge), so a run never spans a long gap: a run touching the start or
//! end of a stretch is open on that side, and the edge rule (see `place`)
//! decides whether its extreme is a boundary.

use super::threshold::Thresholds;
use crate::runs::{runs_beyond, Run};

/// A run and the stretch of valid data holding it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Excursion {
    /// The run; `bounded` when a crossing closes it on both sides.
    pub run: Run,
    /// No crossing before it: it starts with its stretch.
    pub open_start: bool,
    /// No crossing after it: it ends with its stretch.
    pub open_end: bool,
    /// First sample of the stretch of valid data holding it.
    pub stretch_start: usize,
    /// Last sample of that stretch.
    pub stretch_end: usize,
}

/// The maximal stretches `start..=end` of finite samples of `y`.
pub(super) fn stretches(y: &[f64]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut open: Option<usize> = None;
    for (i, v) in y.iter().enumerate() {
        match (v.is_finite(), open) {
            (true, None) => open = Some(i),
            (false, Some(s)) => {
                out.push((s, i - 1));
                open = None;
            }
            _ => {}
        }
    }
    if let Some(s) = open {
        out.push((s, y.len() - 1));
    }
    out
}

/// Stage 5 on every stretch of valid data. A run without a crossing on one
/// side is not `bounded`, and says which side is open.
pub(super) fn excursions(y: &[f64], th: &Thresholds) -> Vec<Excursion> {
    let mut out = Vec::new();
    for (from, to) in stretches(y) {
        let side = |i: usize| {
            let (v, m, band) = (y.get(i)?, th.mid.get(i)?, th.band.get(i)?);
            if *v < m - band {
                Some(true)
            } else if *v > m + band {
                Some(false)
            } else {
                None
            }
        };
        let runs = runs_beyond(to + 1 - from, (from..=to).map(side));
        let first_decided = (from..=to).find_map(side);
        for (k, r) in runs.into_iter().enumerate() {
            let run = Run {
                start: r.start + from,
                end: r.end + from,
                bounded: r.bounded,
            };
            out.push(Excursion {
                run,
                // The first decided sample is beyond: nothing came down to it.
                open_start: k == 0 && first_decided == Some(true),
                // Only a run still beyond at the stretch's end reaches it (an
                // exit closes a run one sample before the exit).
                open_end: run.end == to,
                stretch_start: from,
                stretch_end: to,
            });
        }
    }
    out
}

/// The runs alone, for the threshold passes.
pub(super) fn runs(y: &[f64], th: &Thresholds) -> Vec<Run> {
    excursions(y, th).into_iter().map(|e| e.run).collect()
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
        let runs = runs(&y, &th);
        assert_eq!(runs.len(), 1);
        assert_eq!((runs[0].start, runs[0].end, runs[0].bounded), (1, 5, true));
    }

    #[test]
    fn a_long_gap_ends_a_run_and_each_open_side_is_named() {
        let nan = f64::NAN;
        let y = [-1.0, -1.0, 1.0, -1.0, nan, nan, -1.0, 1.0, -1.0, 1.0, -1.0];
        let th = Thresholds {
            mid: vec![0.0; y.len()],
            range: vec![2.0; y.len()],
            band: vec![0.1; y.len()],
            windows: 1,
            rest_windows: 0,
            cycles: 0,
        };
        let e = excursions(&y, &th);
        let got: Vec<_> = e
            .iter()
            .map(|e| (e.run.start, e.run.end, e.open_start, e.open_end))
            .collect();
        assert_eq!(
            got,
            [
                (0, 1, true, false),
                (3, 3, false, true),
                (6, 6, true, false),
                (8, 8, false, false),
                (10, 10, false, true)
            ]
        );
        assert!(e[3].run.bounded && !e[0].run.bounded);
        assert_eq!((e[2].stretch_start, e[2].stretch_end), (6, 10));
        assert_eq!(stretches(&y), [(0, 3), (6, 10)]);
    }
}
