//! Stage 7, checks: what a user should double-check about the phases, all
//! judged locally. Rests (the signal still for at least `rest_min_s`) are
//! found here (refinement keeps boundaries out of them); a phase much
//! longer than its neighbours is flagged `long`, one spanning a rest is
//! flagged `rest` with the rest's length, and every phase records the local
//! threshold and period it was detected with.
//!
//! A rest is found on blocks of [`STILL_BLOCK_S`], and a block counts as
//! still while it spans less than [`STILL_FRACTION`] of the range, so the
//! slow end of the approach onto the rest and of the departure from it
//! (the top quarter of a half-cosine flank) counts as still too: about
//! half a second at 26 strokes per minute. Boundaries follow the blocks
//! (see `refine`), but the rest a phase reports is the held part: from
//! where a parabola coming onto the rest's level meets it to where one
//! leaving it departs (see [`held`]).

use super::threshold::Thresholds;
use crate::config::RobustOptions;
use crate::result::{Phase, PhaseFlag, PhaseLocal, Warning};
use crate::stats::arrival_sse;

/// Block length for judging stillness, in seconds.
const STILL_BLOCK_S: f64 = 0.25;

/// A block is still when it spans less than this fraction of the local range.
const STILL_FRACTION: f64 = 0.15;

/// How many phases on each side a phase is compared with.
const LONG_NEIGHBOURS: usize = 3;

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
    /// First sample held at the rest's level (`start` until [`held`]).
    pub first: usize,
    /// Last sample held at the rest's level (`end` until [`held`]).
    pub last: usize,
}

impl Rest {
    /// A rest of still blocks over `start..=end`, held over all of it.
    fn blocks(start: usize, end: usize) -> Rest {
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
pub(super) fn held(rests: &mut [Rest], x: &[f64], valid: &[bool], range: &[f64], rate_hz: f64) {
    let reach = ((EDGE_FIT_S * rate_hz).round() as usize).max(4);
    let usable = |i: usize| match (x.get(i), valid.get(i)) {
        (Some(&v), Some(true)) if v.is_finite() => Some(v),
        _ => None,
    };
    for rest in rests.iter_mut() {
        let mut still: Vec<f64> = (rest.start..=rest.end).filter_map(usable).collect();
        let Some(level) = crate::stats::small_median(&mut still) else {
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

/// Flags each phase longer than `factor` times its neighbours: the larger
/// of the median lengths of up to [`LONG_NEIGHBOURS`] phases before it and
/// of as many after it, so the last slow stroke before a rate step is not
/// long, while a rest or a lost boundary between strokes of one rate is.
/// It needs two neighbours.
pub(super) fn flag_long(phases: &mut [Phase], factor: f64, warnings: &mut Vec<Warning>) {
    let lens: Vec<usize> = phases.iter().map(|p| p.frames).collect();
    let median = |part: &[usize]| {
        let mut v = part.to_vec();
        v.sort_unstable();
        v.get(v.len() / 2).copied()
    };
    let mut long = Vec::new();
    for (k, p) in phases.iter_mut().enumerate() {
        let before = lens
            .get(k.saturating_sub(LONG_NEIGHBOURS)..k)
            .unwrap_or(&[]);
        let after = lens
            .get(k + 1..(k + 1 + LONG_NEIGHBOURS).min(lens.len()))
            .unwrap_or(&[]);
        if before.len() + after.len() < 2 {
            continue;
        }
        let Some(reference) = median(before).max(median(after)) else {
            continue;
        };
        if p.frames as f64 > factor * reference as f64 {
            p.flags.push(PhaseFlag::Long {
                median_frames: reference,
            });
            long.push(p.phase);
        }
    }
    if !long.is_empty() {
        warnings.push(Warning::LongPhases { phases: long });
    }
}

/// Flags each phase holding (part of) a rest, judged on the still blocks
/// (at least `rest_min_s` of them inside the phase), with the longest such
/// part of a rest's held samples.
pub(super) fn flag_rests(
    phases: &mut [Phase],
    rests: &[Rest],
    rate_hz: f64,
    options: &RobustOptions,
    warnings: &mut Vec<Warning>,
) {
    let min_len = (options.rest_min_s * rate_hz).round() as usize;
    let mut flagged = Vec::new();
    for p in phases.iter_mut() {
        let longest = rests
            .iter()
            .filter(|r| r.start <= p.end && r.end >= p.start)
            .map(|r| (r.start.max(p.start), r.end.min(p.end), r))
            .filter(|(s, e, _)| e + 1 - s >= min_len.max(1))
            .max_by_key(|(s, e, _)| e - s);
        if let Some((s, e, r)) = longest {
            let (start, end) = match (r.first.max(p.start), r.last.min(p.end)) {
                (a, b) if a <= b => (a, b),
                _ => (s, e),
            };
            let frames = end + 1 - start;
            p.flags.push(PhaseFlag::Rest {
                start,
                frames,
                seconds: frames as f64 / rate_hz,
            });
            flagged.push(p.phase);
        }
    }
    if !flagged.is_empty() {
        warnings.push(Warning::Rests { phases: flagged });
    }
}

/// Records in each phase the threshold at its opposite extreme and the
/// local period and minimum duration at its boundaries (`periods` and
/// `min_frames` are per boundary, in samples).
pub(super) fn annotate(
    phases: &mut [Phase],
    th: &Thresholds,
    sign: f64,
    periods: &[f64],
    min_frames: &[usize],
    rate_hz: f64,
) {
    for (k, p) in phases.iter_mut().enumerate() {
        let at = |v: &[f64]| v.get(p.opposite).copied().unwrap_or(f64::NAN);
        let guard = match (min_frames.get(k), min_frames.get(k + 1)) {
            (Some(a), Some(b)) => (*a).min(*b),
            (Some(a), None) | (None, Some(a)) => *a,
            (None, None) => 0,
        };
        p.local = Some(PhaseLocal {
            midline: sign * at(&th.mid),
            band: at(&th.band),
            period_s: periods.get(k).copied().unwrap_or(f64::NAN) / rate_hz,
            min_phase_s: guard as f64 / rate_hz,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat_th(n: usize, range: f64) -> Thresholds {
        Thresholds {
            mid: vec![0.0; n],
            range: vec![range; n],
            band: vec![0.05 * range; n],
            windows: 1,
            rest_windows: 0,
            cycles: 0,
        }
    }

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
        let r = rests(&y, &flat_th(900, 2.0), 100.0, &RobustOptions::default());
        assert_eq!(r.len(), 1);
        assert!(
            r[0].start >= 200 && r[0].start <= 225 && r[0].end >= 675 && r[0].end < 700,
            "{r:?}"
        );
        let gap = vec![f64::NAN; 900];
        assert!(rests(&gap, &flat_th(900, 2.0), 100.0, &RobustOptions::default()).is_empty());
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
        let th = flat_th(1200, 2.0);
        // The finishes at 2.0 before and after are rests too.
        let mut r = rests(&x, &th, 100.0, &RobustOptions::default());
        assert_eq!(r.len(), 3, "{r:?}");
        assert!(r[1].start < 400 && r[1].end > 800, "{r:?}");
        held(&mut r, &x, &[true; 1200], &th.range, 100.0);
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
        held(&mut r, &x, &valid, &th.range, 100.0);
        assert_eq!(r[1].first, start, "{r:?}");
    }

    fn phase(k: usize, start: usize, end: usize) -> Phase {
        Phase {
            phase: k,
            start,
            end,
            frames: end - start + 1,
            duration_s: 0.0,
            max: 1.0,
            min: 0.0,
            mean: 0.5,
            range: 1.0,
            opposite: start,
            drive_s: 0.0,
            recovery_s: 0.0,
            drive_recovery_ratio: None,
            rate_per_min: None,
            valid_frames: end - start + 1,
            invalid_frames: 0,
            longest_gap_frames: 0,
            flags: Vec::new(),
            local: None,
        }
    }

    #[test]
    fn long_is_judged_against_the_neighbours() {
        // Slow strokes then fast ones: none is long; the rest phase is.
        let bounds = [0, 300, 600, 900, 1050, 1200, 1350, 2500, 2650, 2800];
        let mut phases: Vec<Phase> = bounds
            .windows(2)
            .enumerate()
            .map(|(k, w)| phase(k + 1, w[0], w[1]))
            .collect();
        let mut w = Vec::new();
        flag_long(&mut phases, 1.5, &mut w);
        assert_eq!(w, vec![Warning::LongPhases { phases: vec![7] }]);
        flag_rests(
            &mut phases,
            &[Rest::blocks(1400, 2300)],
            100.0,
            &RobustOptions::default(),
            &mut w,
        );
        assert!(phases[6].flags.contains(&PhaseFlag::Rest {
            start: 1400,
            frames: 901,
            seconds: 9.01
        }));
        annotate(
            &mut phases,
            &flat_th(2801, 2.0),
            -1.0,
            &[300.0; 10],
            &[150; 10],
            100.0,
        );
        let l = phases[0].local.as_ref().unwrap();
        assert_eq!((l.band, l.period_s, l.min_phase_s), (0.1, 3.0, 1.5));
    }
}
