//! The signals that break a naive detector: the robust method must find
//! every true boundary within +-2 frames at 100 Hz and no false one; the
//! paper method's behaviour on the same inputs is recorded as known.

mod common;

use common::{assert_matches, max_error, rowing, Rng, HI, LO, RANGE, RATE};
use motion_phases::{detect, Config, PeriodSource, PhaseFlag, RobustOptions, Warning};

fn robust(d: &[f64]) -> motion_phases::Segmentation {
    detect(d, RATE, &Config::robust()).unwrap()
}

fn paper(d: &[f64]) -> motion_phases::Segmentation {
    detect(d, RATE, &Config::paper()).unwrap()
}

#[test]
fn clean_signal_both_methods_agree_exactly() {
    let (wave, n) = rowing(1, 20, None);
    let d = wave.sample(n);
    let truth = wave.catches(n);
    assert_eq!(paper(&d).boundary_indices(), truth);
    assert_eq!(robust(&d).boundary_indices(), truth);
}

#[test]
fn noise_2_percent_of_range() {
    for seed in 0..5 {
        let (wave, n) = rowing(10 + seed, 20, None);
        let mut rng = Rng::new(100 + seed);
        let d: Vec<f64> = wave
            .sample(n)
            .into_iter()
            .map(|v| v + 0.02 * RANGE * rng.normal())
            .collect();
        let truth = wave.catches(n);
        let r = robust(&d);
        println!(
            "seed {seed}: robust max error {}",
            max_error(&r.boundary_indices(), &truth)
        );
        assert_matches(&r.boundary_indices(), &truth, 2, "robust, noise");
        // Known: the paper's single midline re-crosses in noise and its raw
        // argmin wanders over the flat bottom.
        let p = paper(&d).boundary_indices();
        let wrong = p.len() != truth.len() || max_error(&p, &truth) > 2;
        println!(
            "seed {seed}: paper {} boundaries for {} true",
            p.len(),
            truth.len()
        );
        assert!(wrong, "paper unexpectedly exact on noise: {p:?}");
    }
}

#[test]
fn one_frame_spike_of_three_ranges() {
    let (wave, n) = rowing(2, 20, None);
    let mut d = wave.sample(n);
    let truth = wave.catches(n);
    d[1234] = LO + 3.0 * RANGE;
    let r = robust(&d);
    assert_matches(&r.boundary_indices(), &truth, 2, "robust, spike");
    assert!(r
        .warnings
        .iter()
        .any(|w| matches!(w, Warning::SpikesRemoved { first, .. } if first == &[1234])));
    assert!(
        (r.midline - (LO + HI) / 2.0).abs() < 0.05 * RANGE,
        "midline {}",
        r.midline
    );
    // Known: the spike moves the paper's midline above every other sample,
    // so nothing crosses and there are no phases at all.
    let p = paper(&d);
    assert!(p.phases.is_empty());
    assert!(p.warnings.contains(&Warning::FewBoundaries { found: 0 }));
}

#[test]
fn ten_frame_gaps() {
    let (wave, n) = rowing(3, 20, None);
    let mut d = wave.sample(n);
    let truth = wave.catches(n);
    // A gap in every drive and every recovery, away from the catches.
    for w in truth.windows(2) {
        for at in [w[0] + 25, w[0] + 100] {
            for v in &mut d[at..at + 10] {
                *v = f64::NAN;
            }
        }
    }
    let r = robust(&d);
    assert_matches(&r.boundary_indices(), &truth, 2, "robust, gaps");
    assert!(r
        .phases
        .iter()
        .all(|p| p.flags.contains(&PhaseFlag::InterpolatedGap { frames: 20 })));
    assert!(r
        .phases
        .iter()
        .all(|p| p.invalid_frames == 20 && p.valid_frames == p.frames - 20));
    // Known: with NaN keeping the state, the paper finds these too.
    assert_eq!(paper(&d).boundary_indices(), truth);
}

#[test]
fn gap_over_a_catch_puts_the_boundary_at_its_edge_and_says_so() {
    let (wave, n) = rowing(4, 10, None);
    let mut d = wave.sample(n);
    let truth = wave.catches(n);
    let c = truth[4];
    for v in &mut d[c - 4..c + 6] {
        *v = f64::NAN;
    }
    let r = robust(&d);
    let found = r.boundary_indices();
    assert_eq!(found.len(), truth.len());
    let b = found[4];
    assert!(
        b == c - 5 || b == c + 6,
        "boundary {b} must be a valid sample at the gap's edge"
    );
    assert!(r.boundaries[4].near_gap);
    assert!(r
        .warnings
        .iter()
        .any(|w| matches!(w, Warning::BoundariesNearGap { indices } if indices == &[b])));
}

#[test]
fn long_gap_hiding_a_catch_flags_the_phase() {
    let (wave, n) = rowing(5, 10, None);
    let mut d = wave.sample(n);
    let truth = wave.catches(n);
    let c = truth[5];
    for v in &mut d[c - 40..c + 40] {
        *v = f64::NAN;
    }
    let r = robust(&d);
    let mut expected = truth.clone();
    expected.remove(5);
    assert_matches(&r.boundary_indices(), &expected, 2, "robust, long gap");
    let p = r.phases.iter().find(|p| p.start < c && p.end > c).unwrap();
    assert!(
        p.flags.contains(&PhaseFlag::LongGap { frames: 80 }),
        "{:?}",
        p.flags
    );
    assert!(p.flags.iter().any(|f| matches!(f, PhaseFlag::Long { .. })));
    assert!(r
        .warnings
        .iter()
        .any(|w| matches!(w, Warning::LongGaps { longest: 80, .. })));
}

#[test]
fn five_second_rest() {
    let (wave, n) = rowing(6, 20, Some((10, 500)));
    let d = wave.sample(n);
    let truth = wave.catches(n);
    let r = robust(&d);
    assert_matches(&r.boundary_indices(), &truth, 2, "robust, rest");
    let long: Vec<_> = r
        .phases
        .iter()
        .filter(|p| p.flags.iter().any(|f| matches!(f, PhaseFlag::Long { .. })))
        .collect();
    assert_eq!(long.len(), 1);
    assert!(long[0].frames > 600);
    // Known: the paper keeps the boundaries; the rest is one long phase.
    let p = paper(&d);
    assert_eq!(p.boundary_indices(), truth);
    assert!(p.phases.iter().any(|p| p.frames > 600));
}

#[test]
fn rest_with_noise_adds_no_phase() {
    let (wave, n) = rowing(7, 20, Some((10, 500)));
    let mut rng = Rng::new(7);
    let d: Vec<f64> = wave
        .sample(n)
        .into_iter()
        .map(|v| v + 0.02 * RANGE * rng.normal())
        .collect();
    assert_matches(
        &robust(&d).boundary_indices(),
        &wave.catches(n),
        2,
        "robust, noisy rest",
    );
}

#[test]
fn amplitude_fading_by_30_percent() {
    let (mut wave, n) = rowing(8, 20, None);
    for s in &mut wave.strokes {
        let t = (s.catch.max(0) as f64 / n as f64).min(1.0);
        s.finish_value = LO + RANGE * (1.0 - 0.3 * t);
    }
    let d = wave.sample(n);
    let truth = wave.catches(n);
    assert_matches(&robust(&d).boundary_indices(), &truth, 2, "robust, fading");
    // Known: 30 % fading keeps every stroke above the paper's midline.
    assert_eq!(paper(&d).boundary_indices(), truth);
}

fn drifted(seed: u64, drift: f64) -> (Vec<f64>, Vec<usize>) {
    let (wave, n) = rowing(seed, 20, None);
    let d = wave
        .sample(n)
        .into_iter()
        .enumerate()
        .map(|(i, v)| v + drift * RANGE * i as f64 / n as f64)
        .collect();
    (d, wave.catches(n))
}

#[test]
fn linear_drift_of_half_the_range() {
    let (d, truth) = drifted(9, 0.5);
    let r = robust(&d);
    assert_matches(&r.boundary_indices(), &truth, 2, "robust, drift");
    let th = r.threshold.unwrap();
    assert!(
        th.midline_max - th.midline_min > 0.3 * RANGE,
        "the threshold follows the drift: {th:?}"
    );
    // Known: half a range of drift still crosses the paper's midline, but
    // the drifted minima move (the trend tilts the flat bottom).
    let p = paper(&d).boundary_indices();
    assert_eq!(p.len(), truth.len());
}

#[test]
fn drift_of_one_range_loses_paper_strokes_but_not_robust() {
    let (d, truth) = drifted(11, 1.2);
    assert_matches(
        &robust(&d).boundary_indices(),
        &truth,
        2,
        "robust, strong drift",
    );
    let p = paper(&d).boundary_indices();
    assert!(
        p.len() < truth.len(),
        "paper {} vs {}",
        p.len(),
        truth.len()
    );
}

#[test]
fn everything_at_once() {
    let (mut wave, n) = rowing(12, 24, Some((12, 500)));
    for s in &mut wave.strokes {
        let t = (s.catch.max(0) as f64 / n as f64).min(1.0);
        s.finish_value = LO + RANGE * (1.0 - 0.3 * t);
    }
    let truth = wave.catches(n);
    let mut rng = Rng::new(12);
    let mut d: Vec<f64> = wave
        .sample(n)
        .into_iter()
        .enumerate()
        .map(|(i, v)| v + 0.5 * RANGE * i as f64 / n as f64 + 0.02 * RANGE * rng.normal())
        .collect();
    d[700] = LO + 3.0 * RANGE;
    for w in truth.windows(2).step_by(3) {
        for v in &mut d[w[0] + 30..w[0] + 40] {
            *v = f64::NAN;
        }
    }
    assert_matches(
        &robust(&d).boundary_indices(),
        &truth,
        2,
        "robust, everything",
    );
}

#[test]
fn low_pass_option_refines_on_the_raw_signal() {
    let (wave, n) = rowing(13, 20, None);
    let mut rng = Rng::new(13);
    let d: Vec<f64> = wave
        .sample(n)
        .into_iter()
        .map(|v| v + 0.02 * RANGE * rng.normal())
        .collect();
    let config = Config::robust_with(RobustOptions {
        lowpass_hz: Some(4.0),
        refine_s: 0.0,
        ..RobustOptions::default()
    });
    let seg = detect(&d, RATE, &config).unwrap();
    assert_matches(
        &seg.boundary_indices(),
        &wave.catches(n),
        2,
        "robust, low-pass",
    );
    assert!(seg.boundaries.iter().all(|b| matches!(
        b.reason,
        motion_phases::Reason::Excursion {
            located: motion_phases::Located::Refined { .. },
            ..
        }
    )));
    assert_eq!(
        seg.params.robust.as_ref().unwrap().options.lowpass_hz,
        Some(4.0)
    );
}

#[test]
fn parameters_in_seconds_survive_a_rate_change() {
    // T12: the same motion at 60 Hz keeps every stroke.
    let (wave, n) = rowing(14, 12, None);
    let d100 = wave.sample(n);
    let d60: Vec<f64> = (0..n * 6 / 10)
        .map(|i| wave.value((i as f64 * 100.0 / 60.0).round() as i64))
        .collect();
    let a = robust(&d100);
    let b = detect(&d60, 60.0, &Config::robust()).unwrap();
    assert_eq!(a.phases.len(), b.phases.len());
    let p = b.params.robust.unwrap();
    assert_eq!(p.period_source, PeriodSource::Estimated);
    assert!((p.period_s.unwrap() - 1.55).abs() < 0.1, "{:?}", p.period_s);
}
