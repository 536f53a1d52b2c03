//! The edge rule: when the extreme of a run that touches the start or end of
//! the valid data (or a gap too long to bridge) is a boundary. Such a run
//! has no crossing on its open side, but a recording that starts or ends
//! mid-stroke still holds clear extremes there: the signal came down to the
//! extreme and left it, only not far enough to cross the band before the
//! data ends.
//!
//! On the side where data exists the run already passed the Schmitt
//! trigger's band (it came in past `mid - band` and left past `mid + band`
//! on its closed side). On the open side the data may end a few samples
//! after the extreme, so only a turn is asked for: the extreme must not be
//! the stretch's first or last valid sample, and the signal must rise from
//! it towards the edge by more than its noise can: the noise part of the
//! band's full width, `2 * noise_band` (10) local noise SDs (the lowest of
//! a few noisy samples and the highest of a few others already lie about
//! 5 SDs apart), and at least [`EDGE_MIN_RISE`] of the local range. A slope
//! still running into the edge has its extreme on the edge sample, or rises
//! behind it by no more than its noise, so it gives no boundary. A run open on both
//! sides (a stretch that never leaves the band's far side) must also rise by
//! the band's full width (`2 * band`) on one of them. No frame count is
//! involved.

use super::schmitt::Excursion;

/// The least rise towards an open edge, as a fraction of the local range:
/// the noise SDs alone would accept a flat edge of a noiseless signal, whose
/// rounding differences are no turn.
pub(super) const EDGE_MIN_RISE: f64 = 0.01;

/// What the rule needs at one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Need {
    /// The rise towards each open side.
    pub edge: f64,
    /// The rise needed on one side of a run open on both: the band's full
    /// width.
    pub excursion: f64,
}

/// The verdict on an open run's extreme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Edge {
    /// A clear extreme.
    Clear {
        /// How far the signal rises from the extreme towards the open
        /// side(s), in the detection domain (the smaller of the two when
        /// both are open).
        rise: f64,
        /// The rise that was needed towards an open side.
        needed: f64,
    },
    /// Not clear: the extreme is the stretch's first or last valid sample,
    /// or the signal does not turn away from it clearly enough.
    Unclear,
}

/// Judges the raw extreme `at` of the open run `e` of `x` (`valid` marks
/// its usable samples).
pub(super) fn judge(x: &[f64], valid: &[bool], e: &Excursion, at: usize, need: Need) -> Edge {
    let usable = |i: usize| match (x.get(i), valid.get(i)) {
        (Some(&v), Some(true)) if v.is_finite() => Some(v),
        _ => None,
    };
    let Some(value) = usable(at) else {
        return Edge::Unclear;
    };
    let rise_over = |side: std::ops::Range<usize>| {
        side.filter_map(usable).fold(f64::NEG_INFINITY, f64::max) - value
    };
    let mut rises = Vec::with_capacity(2);
    if e.open_start {
        rises.push(rise_over(e.stretch_start..at));
    }
    if e.open_end {
        rises.push(rise_over(at + 1..e.stretch_end + 1));
    }
    let rise = rises.iter().copied().fold(f64::INFINITY, f64::min);
    let widest = rises.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let turned = rise.is_finite() && rise > 0.0 && rise >= need.edge;
    let excursion = rises.len() < 2 || widest >= need.excursion;
    if turned && excursion {
        Edge::Clear {
            rise,
            needed: need.edge,
        }
    } else {
        Edge::Unclear
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runs::Run;

    fn open(start: usize, end: usize, sides: (bool, bool), n: usize) -> Excursion {
        Excursion {
            run: Run {
                start,
                end,
                bounded: false,
            },
            open_start: sides.0,
            open_end: sides.1,
            stretch_start: 0,
            stretch_end: n - 1,
        }
    }

    fn need(edge: f64) -> Need {
        Need {
            edge,
            excursion: 1.0,
        }
    }

    #[test]
    fn a_clear_extreme_near_the_start_is_kept_a_slope_into_it_is_not() {
        // Comes down from 0.25 to 0 at sample 5, then rises out of the run.
        let x: Vec<f64> = (0..20).map(|i| 0.01 * (i as f64 - 5.0).powi(2)).collect();
        let valid = vec![true; x.len()];
        let e = open(0, 9, (true, false), x.len());
        assert_eq!(
            judge(&x, &valid, &e, 5, need(0.2)),
            Edge::Clear {
                rise: 0.25,
                needed: 0.2
            }
        );
        // Not far enough above it towards the edge.
        assert_eq!(judge(&x, &valid, &e, 5, need(0.3)), Edge::Unclear);
        // A slope into the start: its extreme is the first sample.
        assert_eq!(judge(&x, &valid, &e, 0, need(0.0)), Edge::Unclear);
        // A flat start rises by nothing, whatever is needed.
        let flat = vec![0.0; 20];
        assert_eq!(judge(&flat, &valid, &e, 3, need(0.0)), Edge::Unclear);
    }

    #[test]
    fn at_the_end_the_rise_after_the_extreme_counts() {
        let x: Vec<f64> = (0..20).map(|i| 0.01 * (i as f64 - 15.0).powi(2)).collect();
        let mut valid = vec![true; x.len()];
        let e = open(10, 19, (false, true), x.len());
        // It rises by 0.16 after it.
        assert!(matches!(
            judge(&x, &valid, &e, 15, need(0.1)),
            Edge::Clear { .. }
        ));
        assert_eq!(judge(&x, &valid, &e, 15, need(0.2)), Edge::Unclear);
        // The samples after it are invalid: nothing rises.
        for v in &mut valid[16..] {
            *v = false;
        }
        assert_eq!(judge(&x, &valid, &e, 15, need(0.1)), Edge::Unclear);
        assert_eq!(judge(&x, &valid, &e, 19, need(0.0)), Edge::Unclear);
    }

    #[test]
    fn a_run_open_on_both_sides_needs_one_full_excursion() {
        let x: Vec<f64> = (0..20).map(|i| 0.01 * (i as f64 - 8.0).powi(2)).collect();
        let valid = vec![true; x.len()];
        let e = open(0, 19, (true, true), x.len());
        // 0.64 before, 1.21 after.
        let n = |excursion| Need {
            edge: 0.1,
            excursion,
        };
        assert!(matches!(
            judge(&x, &valid, &e, 8, n(1.0)),
            Edge::Clear { rise, .. } if (rise - 0.64).abs() < 1e-12
        ));
        assert_eq!(judge(&x, &valid, &e, 8, n(1.3)), Edge::Unclear);
    }
}
