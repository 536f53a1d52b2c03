//! Stage 8, checks: what a user should double-check about the phases, all
//! judged locally. A phase much longer than its neighbours is flagged
//! `long`, one spanning a rest (stage 4) is flagged `rest` with the rest's
//! held length, and every phase records the local threshold and period it
//! was detected with.

use super::rests::Rest;
use super::threshold::Thresholds;
use crate::config::RobustOptions;
use crate::result::{Phase, PhaseFlag, PhaseLocal, Warning};

/// How many phases on each side a phase is compared with.
const LONG_NEIGHBOURS: usize = 3;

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
            &Thresholds::flat(2801, 2.0),
            -1.0,
            &[300.0; 10],
            &[150; 10],
            100.0,
        );
        let l = phases[0].local.as_ref().unwrap();
        assert_eq!((l.band, l.period_s, l.min_phase_s), (0.1, 3.0, 1.5));
    }
}
