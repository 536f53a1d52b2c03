//! The edge rule: when the extreme of a run that touches the start or end of
//! the valid data (or a gap too long to bridge) is a boundary. Such a run
//! has no crossing on its open side, but a recording that starts or ends
//! mid-stroke still holds clear extremes there: the signal came down to the
//! extreme and left it, only not far enough to cross the band before the
//! data ends.
//!
//! The rule is the Schmitt trigger's own, shortened: on each open side the
//! signal must rise from the extreme by at least the full width of the
//! hysteresis band (`2 * band`: 10 % of the local range, or 10 local noise
//! SDs, whichever is wider), and the extreme must not be the stretch's first
//! or last sample. A slope still running into the edge has its extreme on
//! the edge sample, or rises behind it by no more than its noise, so it gives
//! no boundary; no frame count is involved.

use super::runs::Excursion;

/// The verdict on an open run's extreme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Edge {
    /// A clear extreme: the smallest rise towards an open side, and the
    /// rise that was needed.
    Clear {
        /// How far the signal rises from the extreme towards the open
        /// side(s), in the detection domain (the smaller of the two when
        /// both are open).
        rise: f64,
        /// The full hysteresis band width there.
        needed: f64,
    },
    /// Not clear: the extreme is the stretch's first or last valid sample,
    /// or the signal does not leave it by the band's width on an open side.
    Unclear,
}

/// Judges the raw extreme `at` of the open run `e` of `x` (`valid` marks
/// its usable samples), with the hysteresis half-band `band` there.
pub(super) fn judge(x: &[f64], valid: &[bool], e: &Excursion, at: usize, band: f64) -> Edge {
    let usable = |i: usize| match (x.get(i), valid.get(i)) {
        (Some(&v), Some(true)) if v.is_finite() => Some(v),
        _ => None,
    };
    let Some(value) = usable(at) else {
        return Edge::Unclear;
    };
    let needed = 2.0 * band;
    let mut rise = f64::INFINITY;
    let mut sides = Vec::with_capacity(2);
    if e.open_start {
        sides.push(e.stretch_start..at);
    }
    if e.open_end {
        sides.push(at + 1..e.stretch_end + 1);
    }
    for side in sides {
        // The extreme must have valid samples towards the edge, and the
        // signal must rise from it there.
        let top = side.filter_map(usable).fold(f64::NEG_INFINITY, f64::max);
        rise = rise.min(top - value);
    }
    if rise.is_finite() && rise >= needed && needed.is_finite() {
        Edge::Clear { rise, needed }
    } else {
        Edge::Unclear
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runs::Run;

    fn open(start: usize, end: usize, open_start: bool, n: usize) -> Excursion {
        Excursion {
            run: Run {
                start,
                end,
                bounded: false,
            },
            open_start,
            open_end: !open_start,
            stretch_start: 0,
            stretch_end: n - 1,
        }
    }

    #[test]
    fn a_clear_extreme_near_the_start_is_kept_a_slope_into_it_is_not() {
        // Comes down from 0.3 to 0 at sample 5, then rises out of the run.
        let x: Vec<f64> = (0..20).map(|i| 0.01 * (i as f64 - 5.0).powi(2)).collect();
        let valid = vec![true; x.len()];
        let e = open(0, 9, true, x.len());
        assert_eq!(
            judge(&x, &valid, &e, 5, 0.1),
            Edge::Clear {
                rise: 0.25,
                needed: 0.2
            }
        );
        // Not far enough above it towards the edge.
        assert_eq!(judge(&x, &valid, &e, 5, 0.2), Edge::Unclear);
        // A slope into the start: its extreme is the first sample.
        assert_eq!(judge(&x, &valid, &e, 0, 0.01), Edge::Unclear);
    }

    #[test]
    fn at_the_end_the_rise_after_the_extreme_counts() {
        let x: Vec<f64> = (0..20).map(|i| 0.01 * (i as f64 - 15.0).powi(2)).collect();
        let mut valid = vec![true; x.len()];
        let e = open(10, 19, false, x.len());
        // It rises by 0.16 after it, against 0.1 needed, not 0.2.
        assert!(matches!(
            judge(&x, &valid, &e, 15, 0.05),
            Edge::Clear { .. }
        ));
        assert_eq!(judge(&x, &valid, &e, 15, 0.1), Edge::Unclear);
        // The samples after it are invalid: nothing rises.
        for v in &mut valid[16..] {
            *v = false;
        }
        assert_eq!(judge(&x, &valid, &e, 15, 0.05), Edge::Unclear);
        assert_eq!(judge(&x, &valid, &e, 19, 0.0), Edge::Unclear);
    }
}
