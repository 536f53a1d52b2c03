//! Stage 4, rests: where the signal stays still for at least `rest_min_s`,
//! found on the final threshold before any boundary is placed, so that
//! refinement (stage 6) keeps boundaries out of them and the checks
//! (stage 8) flag the phases that span them.
//!
//! A rest is found on blocks of [`STILL_BLOCK_S`], and a block counts as
//! still while it spans less than [`STILL_FRACTION`] of the range, so the
//! slow end of the approach onto the rest and of the departure from it
//! (the top quarter of a half-cosine flank) counts as still too: about
//! half a second at 26 strokes per minute. Boundaries follow the blocks
//! (see `refine`), but the rest a phase reports is the held part: from
//! where a parabola coming onto the rest's level meets it to where one
//! leaving it departs (see [`narrow_to_held`]).

use super::threshold::Thresholds;
use crate::config::RobustOptions;
use crate::stats::arrival_sse;

/// Block length for judging stillness, in seconds.
const STILL_BLOCK_S: f64 = 0.25;

/// A block is still when it spans less than this fraction of the local range.
const STILL_FRACTION: f64 = 0.15;

/// The held part's edges are fitted from this fraction of the local range
/// off the rest's level, where a parabola still matches a flank.
const EDGE_LEVEL: f64 = 0.1;

/// The edge fit reaches at most this far from a block edge, in seconds.
const EDGE_FIT_S: f64 = 1.0;

/// A rest: samples `start..=end` of still blocks, of which `first..=last`
/// are held at the rest's level.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Rest {
    /// First sample of the still blocks.
    pub start: usize,
    /// Last sample of the still blocks.
    pub end: usize,
    /// First sample held at the rest's level (`start` until [`narrow_to_held`]).
    pub first: usize,
    /// Last sample held at the rest's level (`end` until [`narrow_to_held`]).
    pub last: usize,
}

impl Rest {
    /// A rest of still blocks over `start..=end`, held over all of it.
    pub(super) fn blocks(start: usize, end: usize) -> Rest {
        Rest {
            start,
            end,
            first: start,
            last: end,
        }
    }
}

/// The rests of `y`: runs of still blocks lasting at least `rest_min_s`. A
/// block with fewer than half its samples valid is not still (a gap is no
/// rest).
pub(super) fn rests(
    y: &[f64],
    th: &Thresholds,
    rate_hz: f64,
    options: &RobustOptions,
) -> Vec<Rest> {
    let w = ((STILL_BLOCK_S * rate_hz).round() as usize).max(2);
    let min_len = (options.rest_min_s * rate_hz).round() as usize;
    let mut out = Vec::new();
    let mut open: Option<usize> = None;
    let close = |start: Option<usize>, end: usize, out: &mut Vec<Rest>| {
        if let Some(s) = start {
            if end + 1 - s >= min_len.max(1) {
                out.push(Rest::blocks(s, end));
            }
        }
    };
    for (b, block) in y.chunks(w).enumerate() {
        let start = b * w;
        let (mut lo, mut hi, mut m) = (f64::INFINITY, f64::NEG_INFINITY, 0usize);
        for v in block.iter().filter(|v| v.is_finite()) {
            lo = lo.min(*v);
            hi = hi.max(*v);
            m += 1;
        }
        let range = th
            .range
            .get(start + block.len() / 2)
            .copied()
            .unwrap_or(f64::NAN);
        let still = 2 * m >= block.len() && hi - lo < STILL_FRACTION * range;
        match (still, open) {
            (true, None) => open = Some(start),
            (false, Some(_)) => {
                close(open, start - 1, &mut out);
                open = None;
            }
            _ => {}
        }
    }
    close(open, y.len().saturating_sub(1), &mut out);
    out
}

/// Narrows each rest's held part (`first..=last`) to where the raw signal
/// `x` (`valid` marks its usable samples) sits at the rest's level, the
/// median of its still blocks: at each end, the least-squares fit of a
/// parabola onto the level (see [`fit_edge`]) to the samples within
/// [`EDGE_LEVEL`] of the local range off the level, from up to
/// [`EDGE_FIT_S`] outside the blocks to as far inside (at most half the
/// rest). An end with no usable sample outside the blocks (a gap, the
/// signal's edge) keeps the block edge.
pub(super) fn narrow_to_held(
    rests: &mut [Rest],
    x: &[f64],
    valid: &[bool],
    range: &[f64],
    rate_hz: f64,
) {
    let reach = ((EDGE_FIT_S * rate_hz).round() as usize).max(4);
    let usable = |i: usize| match (x.get(i), valid.get(i)) {
        (Some(&v), Some(true)) if v.is_finite() => Some(v),
        _ => None,
    };
    for rest in rests.iter_mut() {
        let mut still: Vec<f64> = (rest.start..=rest.end).filter_map(usable).collect();
        let Some(level) = crate::stats::median(&mut still) else {
            continue;
        };
        let tol = EDGE_LEVEL * range.get(rest.start).copied().unwrap_or(f64::NAN);
        if !tol.is_finite() {
            continue;
        }
        let inner = reach.min((rest.end - rest.start) / 2);
        // Seen from outside: `order` runs from `outer` to the block edge and
        // `inner` samples into the rest; the fit's positions ascend along it.
        let edge = |order: &mut dyn Iterator<Item = usize>, outside: usize| {
            let part: Vec<(usize, f64)> = order
                .filter_map(|i| usable(i).map(|v| (i, v - level)))
                .collect();
            let flank: f64 = part.iter().take(outside).map(|(_, r)| r).sum();
            if outside == 0 || flank == 0.0 || !flank.is_finite() {
                return None;
            }
            // The samples near the level, from the last one outside the
            // blocks that is not on.
            let from = part
                .iter()
                .take(outside)
                .rposition(|(_, r)| r.abs() > tol)
                .map_or(0, |k| k + 1);
            let pts: Vec<(f64, f64)> = part[from..]
                .iter()
                .enumerate()
                .filter(|(_, (_, r))| r.abs() <= tol)
                .map(|(k, (_, r))| (k as f64, flank.signum() * r))
                .collect();
            let t = fit_edge(&pts)?;
            part.get(from + t as usize).map(|(i, _)| *i)
        };
        let outer = rest.start.saturating_sub(reach);
        let outside = (outer..rest.start).filter(|&i| usable(i).is_some()).count();
        if let Some(i) = edge(&mut (outer..=rest.start + inner), outside) {
            rest.first = i;
        }
        let outer = (rest.end + reach).min(x.len().saturating_sub(1));
        let outside = (rest.end + 1..=outer)
            .filter(|&i| usable(i).is_some())
            .count();
        if let Some(i) = edge(&mut (rest.end - inner..=outer).rev(), outside) {
            rest.last = i;
        }
        if rest.first > rest.last {
            (rest.first, rest.last) = (rest.start, rest.end);
        }
    }
}

/// Where a flank onto a flat level meets it: the point `t0` of the
/// least-squares fit of `c (t0 - t)^2` before `t0` and 0 from `t0` on
/// (`c` at least 0) to the residuals `pts` (position `t` ascending, value
/// minus the level, positive on the flank's side). `None` with fewer than 5
/// points.
fn fit_edge(pts: &[(f64, f64)]) -> Option<f64> {
    if pts.len() < 5 {
        return None;
    }
    pts.iter()
        .map(|&(t, _)| (t, arrival_sse(pts, t)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(t, _)| t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_stretch_is_a_rest_and_motion_is_not() {
        // 2 s of motion, 5 s held, 2 s of motion at 100 Hz.
        let y: Vec<f64> = (0..900)
            .map(|i| {
                if (200..700).contains(&i) {
                    1.0
                } else {
                    (i as f64 * 0.2).sin()
                }
            })
            .collect();
        let r = rests(
            &y,
            &Thresholds::flat(900, 2.0),
            100.0,
            &RobustOptions::default(),
        );
        assert_eq!(r.len(), 1);
        assert!(
            r[0].start >= 200 && r[0].start <= 225 && r[0].end >= 675 && r[0].end < 700,
            "{r:?}"
        );
        let gap = vec![f64::NAN; 900];
        assert!(rests(
            &gap,
            &Thresholds::flat(900, 2.0),
            100.0,
            &RobustOptions::default()
        )
        .is_empty());
    }

    #[test]
    fn the_held_part_leaves_out_the_slow_flanks() {
        // Half-cosine flanks of 1 s onto a level held over 400..=799 at
        // 100 Hz: the still blocks take in the flanks' slow ends, the held
        // part does not.
        let flank = |j: usize| 1.0 - (std::f64::consts::PI * j as f64 / 100.0).cos();
        let x: Vec<f64> = (0..1200)
            .map(|i| match i {
                0..300 => 2.0,
                300..400 => 2.0 - flank(i - 300),
                400..800 => 0.0,
                800..900 => flank(i - 800),
                _ => 2.0,
            })
            .collect();
        let th = Thresholds::flat(1200, 2.0);
        // The finishes at 2.0 before and after are rests too.
        let mut r = rests(&x, &th, 100.0, &RobustOptions::default());
        assert_eq!(r.len(), 3, "{r:?}");
        assert!(r[1].start < 400 && r[1].end > 800, "{r:?}");
        narrow_to_held(&mut r, &x, &[true; 1200], &th.range, 100.0);
        assert!(
            r[1].first.abs_diff(400) <= 1 && r[1].last.abs_diff(800) <= 1,
            "{r:?}"
        );
        assert_eq!(
            (r[0].first, r[2].last),
            (0, 1199),
            "the signal's edges stay"
        );
        // Without a usable flank outside (a gap), the block edge stays.
        let valid: Vec<bool> = (0..1200).map(|i| !(200..400).contains(&i)).collect();
        let mut r = rests(&x, &th, 100.0, &RobustOptions::default());
        let start = r[1].start;
        narrow_to_held(&mut r, &x, &valid, &th.range, 100.0);
        assert_eq!(r[1].first, start, "{r:?}");
    }
}
