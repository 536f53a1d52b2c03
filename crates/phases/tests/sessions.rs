//! Whole training sessions (issue 7): rate steps, a continuous ramp,
//! intervals with long rests, alternating strong and weak strokes, a
//! super-period and one hour at 200 Hz. On each, the robust method finds
//! every true catch exactly on the clean signal (and agrees with the paper
//! method there) and within ±3 frames with 1 % noise, with no missed and no
//! false boundary.

#[path = "common/session.rs"]
mod session;

use motion_phases::{detect, Config, PhaseFlag, Segmentation};
use session::{Session, Stroke};

fn robust(s: &Session) -> Segmentation {
    detect(&s.d, s.rate_hz, &Config::robust()).expect("robust")
}

/// The clean session exactly (both methods), then with 1 % noise (three
/// seeds) within ±3 frames.
fn clean_and_noisy(name: &str, s: Session) -> Segmentation {
    let r = robust(&s);
    s.check(&r.boundary_indices(), 0, name);
    let paper = detect(&s.d, s.rate_hz, &Config::paper()).expect("paper");
    assert_eq!(r.boundary_indices(), paper.boundary_indices(), "{name}");
    let mut worst = 0;
    for seed in 1..=3 {
        let noisy = s.clone().with_noise(0.01, seed);
        let rn = robust(&noisy);
        worst = worst.max(noisy.check(&rn.boundary_indices(), 3, name));
    }
    println!(
        "{name}: {:.0} s at {} Hz, {} catches, clean exact, 1 % noise worst {worst} frames",
        s.seconds(),
        s.rate_hz,
        s.catches.len()
    );
    r
}

/// The rests flagged on `seg`'s phases: (start, frames, seconds).
fn rests_flagged(seg: &Segmentation) -> Vec<(usize, usize, f64)> {
    seg.phases
        .iter()
        .filter_map(|p| {
            p.flags.iter().find_map(|f| match f {
                PhaseFlag::Rest {
                    start,
                    frames,
                    seconds,
                } => Some((*start, *frames, *seconds)),
                _ => None,
            })
        })
        .collect()
}

/// Each flagged rest starts within 0.1 s of the generator's hold and lasts
/// its hold, `want` seconds (and the held samples), within 0.1 s.
fn assert_rests_match(s: &Session, flagged: &[(usize, usize, f64)], want: &[f64], what: &str) {
    let tol = (0.1 * s.rate_hz).round() as usize;
    assert_eq!(s.rests.len(), want.len(), "{what}: the generator's rests");
    for ((&(start, frames, seconds), &(true_start, true_frames)), want) in
        flagged.iter().zip(&s.rests).zip(want)
    {
        assert!(
            (seconds - want).abs() < 0.1,
            "{what}: rest {seconds} s for {want} s"
        );
        assert!(
            start.abs_diff(true_start) <= tol && frames.abs_diff(true_frames) <= tol,
            "{what}: rest at {start} for {frames} frames, held at {true_start} for {true_frames}"
        );
    }
}

#[test]
fn rate_steps_from_18_to_36() {
    let strokes = session::rate_steps(&[18.0, 22.0, 26.0, 30.0, 36.0, 18.0], 60.0);
    let r = clean_and_noisy("rate steps", session::sample(100.0, &strokes, 0.35));
    // The minimum phase follows the rate: far below the slow strokes'
    // half period at the fast end.
    let p = r.params.robust.expect("robust params");
    let (lo, hi) = p.local_period_s.expect("local periods");
    assert!(
        (lo - 60.0 / 36.0).abs() < 0.05 && (hi - 60.0 / 18.0).abs() < 0.05,
        "{lo} {hi}"
    );
    assert!(
        r.phases.iter().all(|p| p.flags.is_empty()),
        "no phase is long"
    );
}

#[test]
fn continuous_ramp_16_to_36_at_50_hz() {
    let strokes = session::ramp(16.0, 36.0, 600.0);
    clean_and_noisy("ramp", session::sample(50.0, &strokes, 0.35));
}

#[test]
fn intervals_with_rests_at_the_finish() {
    let rests = [30.0, 60.0, 120.0, 180.0];
    let strokes = session::intervals(26.0, 90.0, &rests, false);
    let s = session::sample(100.0, &strokes, 0.35);
    let r = clean_and_noisy("intervals", s.clone());
    for (clean, seg) in [(true, r), (false, robust(&s.clone().with_noise(0.01, 9)))] {
        let flagged = rests_flagged(&seg);
        assert_eq!(flagged.len(), rests.len(), "clean {clean}: {flagged:?}");
        assert_rests_match(&s, &flagged, &rests, &format!("intervals, clean {clean}"));
        println!("intervals (clean {clean}): rests flagged {flagged:?}");
    }
}

#[test]
fn rests_at_the_catch_put_no_boundary_inside() {
    let rests = [5.0, 60.0, 300.0];
    let strokes = session::intervals(24.0, 60.0, &rests, true);
    let s = session::sample(100.0, &strokes, 0.35);
    let r = robust(&s);
    // Clean: the boundary is the arrival at the catch, the first frame of
    // the hold, as in the paper.
    s.check(&r.boundary_indices(), 0, "catch rests");
    assert_rests_match(&s, &rests_flagged(&r), &rests, "catch rests");
    // Noisy: one boundary per held catch, none inside the rest; it goes
    // where the descent meets the rest's level.
    let mut worst = 0;
    for seed in 4..=7 {
        let noisy = s.clone().with_noise(0.01, seed);
        let rn = robust(&noisy);
        worst = worst.max(noisy.check(&rn.boundary_indices(), 3, "catch rests, noisy"));
        let rest_phases = rn
            .phases
            .iter()
            .filter(|p| p.flags.iter().any(|f| matches!(f, PhaseFlag::Rest { .. })))
            .count();
        assert_eq!(rest_phases, rests.len());
        assert_rests_match(&noisy, &rests_flagged(&rn), &rests, "catch rests, noisy");
    }
    let rest_phases = rests.len();
    println!("catch rests: clean exact, 1 % noise worst {worst} frames, {rest_phases} rest phases");
}

#[test]
fn alternating_strong_and_weak_strokes() {
    let strokes = session::alternating(2.0, &[1.0, 0.7], 300.0);
    clean_and_noisy("alternating reach", session::sample(100.0, &strokes, 0.35));
}

#[test]
fn stroke_periods_with_a_super_period() {
    let strokes = session::super_period(&[1.8, 2.0, 2.6, 2.0, 1.6], 300.0);
    clean_and_noisy("super-period", session::sample(100.0, &strokes, 0.35));
}

#[test]
fn one_hour_at_200_hz_with_1_percent_noise() {
    let strokes = session::wandering(2.0, 2.6, 0.05, 3600.0, 11);
    let s = session::sample(200.0, &strokes, 0.35);
    let r = robust(&s);
    s.check(&r.boundary_indices(), 0, "hour, clean");
    let noisy = s.with_noise(0.01, 12);
    let worst = noisy.check(&robust(&noisy).boundary_indices(), 3, "hour, noisy");
    println!(
        "one hour: {} samples, {} catches, clean exact, 1 % noise worst {worst} frames",
        noisy.d.len(),
        noisy.catches.len()
    );
}

#[test]
fn ten_minutes_of_markers_with_1_5_mm_noise() {
    // The measurement: 100 Hz, strokes of 1.9 to 2.2 s, the hand
    // and the post each with 1.5 mm of noise on every coordinate.
    let s = session::sample(100.0, &session::wandering(1.9, 2.2, 0.04, 600.0, 21), 0.35);
    let mut rng = session::Noise::new(22);
    let mut p = |v: f64| {
        Some([
            v + 1.5 * rng.normal(),
            1.5 * rng.normal(),
            1.5 * rng.normal(),
        ])
    };
    let hand: Vec<_> = s.d.iter().map(|&d| p(d)).collect();
    let post: Vec<_> = s.d.iter().map(|_| p(0.0)).collect();
    let d = motion_phases::signal::distance(&hand, &post).expect("distance");
    let r = detect(&d, s.rate_hz, &Config::robust()).expect("robust");
    let worst = s.check(&r.boundary_indices(), 3, "40 markers");
    println!(
        "10 min with 1.5 mm marker noise: {} catches, worst {worst} frames",
        s.catches.len()
    );
}

#[test]
fn the_report_says_what_each_phase_used() {
    let strokes = session::rate_steps(&[20.0, 32.0], 30.0);
    let r = robust(&session::sample(100.0, &strokes, 0.35));
    let first = r
        .phases
        .first()
        .and_then(|p| p.local.clone())
        .expect("local");
    let last = r
        .phases
        .last()
        .and_then(|p| p.local.clone())
        .expect("local");
    assert!((first.period_s - 3.0).abs() < 0.02, "{first:?}");
    assert!((last.period_s - 60.0 / 32.0).abs() < 0.02, "{last:?}");
    assert!((first.min_phase_s - 1.5).abs() < 0.02, "{first:?}");
    assert!((first.midline - (session::FINISH + session::CATCH) / 2.0).abs() < 1.0);
    assert!(first.band > 0.0);
    // The JSON form needs the `serde` feature (the dev-dependency on the crate itself turns it
    // on here; a build from the published package without it has no JSON to check).
    #[cfg(feature = "serde")]
    {
        let json = serde_json::to_value(&r.phases[0]).expect("json");
        assert!(json["local"]["period_s"].is_number(), "{json}");
    }
    let _ = Stroke::new(1.0);
}

mod prop {
    use super::session;
    use motion_phases::{detect, Config};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// On clean stroke signals the robust method gives exactly the
        /// paper method's boundaries, which are the true catches.
        #[test]
        fn robust_equals_paper_on_clean_strokes(
            period in 0.8f64..6.0,
            rate in prop_oneof![Just(50.0), Just(100.0), Just(200.0)],
            drive in 0.3f64..0.5,
            strokes in prop::collection::vec((0.87f64..1.13, 0.6f64..1.0), 3..30),
        ) {
            let list: Vec<session::Stroke> = strokes
                .iter()
                .map(|&(f, reach)| session::Stroke { reach, ..session::Stroke::new(period * f) })
                .collect();
            let s = session::sample(rate, &list, drive);
            let robust = detect(&s.d, rate, &Config::robust()).unwrap().boundary_indices();
            let paper = detect(&s.d, rate, &Config::paper()).unwrap().boundary_indices();
            prop_assert_eq!(&paper, &s.catches);
            prop_assert_eq!(&robust, &paper);
        }
    }
}
