//! Properties that hold for any input.

use motion_phases::{detect, Config, Error, RobustOptions, Segmentation};
use proptest::prelude::*;

fn wave(period: usize, n: usize, amp: f64, offset: f64, noise: &[f64]) -> Vec<f64> {
    (0..n)
        .map(|i| {
            // A fractional phase, so no two samples are exact mirror-image
            // ties that rounding alone would break.
            let t = ((i % period) as f64 + 0.37) / period as f64;
            let v = offset - amp * (2.0 * std::f64::consts::PI * t).cos();
            v + amp * noise.get(i % noise.len().max(1)).copied().unwrap_or(0.0)
        })
        .collect()
}

fn configs() -> [Config; 2] {
    [Config::paper(), Config::robust()]
}

fn check_invariants(seg: &Segmentation, n: usize) {
    let min_frames = seg.params.robust.as_ref().map_or(0, |p| p.min_phase_frames);
    for w in seg.boundaries.windows(2) {
        assert!(w[0].index < w[1].index, "sorted");
    }
    for (k, p) in seg.phases.iter().enumerate() {
        assert!(p.start < p.end && p.end < n, "in bounds");
        assert_eq!(p.frames, p.end - p.start + 1);
        assert_eq!(p.phase, k + 1);
        assert!(p.frames > min_frames, "meets the minimum duration");
        assert!(p.min <= p.mean && p.mean <= p.max);
        assert!(p.opposite >= p.start && p.opposite <= p.end);
        assert_eq!(p.valid_frames + p.invalid_frames, p.frames);
    }
    for w in seg.phases.windows(2) {
        assert_eq!(w[0].end, w[1].start, "neighbours share their boundary");
    }
    assert_eq!(seg.phases.len(), seg.boundaries.len().saturating_sub(1));
}

proptest! {
    #[test]
    fn any_input_gives_a_result_or_a_clear_error(
        v in prop::collection::vec(
            prop_oneof![
                4 => -1e6f64..1e6,
                1 => Just(f64::NAN),
                1 => Just(f64::INFINITY),
                1 => any::<f64>(),
                1 => Just(0.0),
            ],
            0..400,
        ),
        rate in prop_oneof![Just(100.0), Just(0.0), Just(-5.0), Just(f64::NAN), 1.0f64..2000.0],
    ) {
        for config in configs() {
            match detect(&v, rate, &config) {
                Ok(seg) => check_invariants(&seg, v.len()),
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
        }
    }

    #[test]
    fn periodic_signals_keep_the_invariants(
        period in 20usize..200,
        cycles in 1usize..12,
        amp in 0.1f64..1e4,
        offset in -1e4f64..1e4,
        noise in prop::collection::vec(-0.05f64..0.05, 1..64),
    ) {
        let d = wave(period, period * cycles + period / 3, amp, offset, &noise);
        for config in configs() {
            let seg = detect(&d, 100.0, &config).unwrap();
            check_invariants(&seg, d.len());
        }
    }

    #[test]
    fn scaling_or_offsetting_moves_no_boundary(
        period in 30usize..200,
        cycles in 3usize..10,
        noise in prop::collection::vec(-0.05f64..0.05, 7..64),
        scale in 0.001f64..1000.0,
        offset in -1e4f64..1e4,
    ) {
        let d = wave(period, period * cycles + period / 2, 1.0, 0.0, &noise);
        let e: Vec<f64> = d.iter().map(|v| v * scale + offset).collect();
        for config in configs() {
            let a = detect(&d, 100.0, &config).unwrap().boundary_indices();
            let b = detect(&e, 100.0, &config).unwrap().boundary_indices();
            prop_assert_eq!(a, b);
        }
    }

    #[test]
    fn shifting_in_time_shifts_the_boundaries(
        period in 30usize..200,
        cycles in 3usize..10,
        noise in prop::collection::vec(-0.05f64..0.05, 1..2),
    ) {
        // Prepending one whole period of an exactly periodic signal shifts
        // every boundary by that period; the new first period may add one.
        let d = wave(period, period * cycles + period / 2, 1.0, 0.0, &noise);
        let shifted = wave(period, period * (cycles + 1) + period / 2, 1.0, 0.0, &noise);
        for config in configs() {
            let a = detect(&d, 100.0, &config).unwrap().boundary_indices();
            let b = detect(&shifted, 100.0, &config).unwrap().boundary_indices();
            let moved: Vec<usize> = a.iter().map(|i| i + period).collect();
            let tail: Vec<usize> = b.iter().copied().filter(|&i| i >= period + a.first().copied().unwrap_or(0)).collect();
            prop_assert_eq!(&tail, &moved, "{:?}", config.method);
        }
    }
}

#[test]
fn degenerate_inputs_give_clear_errors() {
    for config in configs() {
        assert_eq!(detect(&[], 100.0, &config), Err(Error::Empty));
        assert_eq!(
            detect(&[1.0], 100.0, &config),
            Err(Error::Constant { value: 1.0 })
        );
        assert_eq!(
            detect(&[2.5; 50], 100.0, &config),
            Err(Error::Constant { value: 2.5 })
        );
        assert_eq!(
            detect(&[f64::NAN; 10], 100.0, &config),
            Err(Error::NoValidSamples { len: 10 })
        );
        assert_eq!(
            detect(&[1.0, 2.0], f64::NAN, &config)
                .unwrap_err()
                .to_string(),
            "sample rate must be finite and above 0 Hz, got NaN"
        );
        // Two samples: a range, but no run with crossings on both sides.
        let seg = detect(&[1.0, 2.0], 100.0, &config).unwrap();
        assert!(seg.phases.is_empty());
        assert!(seg
            .warnings
            .contains(&motion_phases::Warning::FewBoundaries { found: 0 }));
    }
}

#[test]
fn invalid_options_are_named() {
    let config = Config::robust_with(RobustOptions {
        lowpass_hz: Some(80.0),
        ..RobustOptions::default()
    });
    let err = detect(&[1.0, 2.0, 1.0], 100.0, &config).unwrap_err();
    assert!(
        matches!(
            err,
            Error::InvalidParameter {
                name: "lowpass_hz",
                ..
            }
        ),
        "{err}"
    );
    let config = Config::robust_with(RobustOptions {
        hysteresis: 0.7,
        ..RobustOptions::default()
    });
    assert!(detect(&[1.0, 2.0, 1.0], 100.0, &config).is_err());
}
