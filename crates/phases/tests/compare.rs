//! Comparison across phases, and cutting at maxima.

mod common;

use common::{rowing, LO, RANGE, RATE};
use motion_phases::{compare, detect, Boundary, Config};

#[test]
fn the_odd_stroke_is_least_typical() {
    let (mut wave, n) = rowing(21, 8, None);
    // Stroke 5 (the 4th full phase) is short of the finish by 30 %.
    wave.strokes[4].finish_value = LO + 0.7 * RANGE;
    let d = wave.sample(n);
    let seg = detect(&d, RATE, &Config::robust()).unwrap();
    let odd = seg
        .phases
        .iter()
        .find(|p| p.start == wave.strokes[4].catch as usize)
        .unwrap();
    let cmp = seg.compare(&d).unwrap();
    assert_eq!(cmp.points, 101);
    assert_eq!(cmp.mean.len(), 101);
    assert_eq!(cmp.sd.len(), 101);
    assert_eq!(cmp.least_typical, Some(odd.phase));
    assert_ne!(cmp.most_typical, Some(odd.phase));
    for c in &cmp.phases {
        assert!(c.correlation.unwrap() > 0.95, "{c:?}");
    }
    let worst = cmp.phases.iter().find(|c| c.phase == odd.phase).unwrap();
    let others = cmp.phases.iter().filter(|c| c.phase != odd.phase);
    assert!(others
        .into_iter()
        .all(|c| c.rms_from_mean < worst.rms_from_mean / 3.0));
    assert!(compare(&d[..10], &seg.phases, 101).is_err());
}

#[test]
fn cutting_at_maxima_of_the_negated_signal_gives_the_same_boundaries() {
    let (wave, n) = rowing(22, 10, None);
    let d = wave.sample(n);
    let neg: Vec<f64> = d.iter().map(|v| -v).collect();
    for config in [Config::paper(), Config::robust()] {
        let a = detect(&d, RATE, &config).unwrap();
        let b = detect(&neg, RATE, &config.clone().with_boundary(Boundary::Max)).unwrap();
        assert_eq!(a.boundary_indices(), b.boundary_indices());
        assert_eq!(a.boundary_indices(), wave.catches(n));
        for (p, q) in a.phases.iter().zip(&b.phases) {
            assert_eq!(p.opposite, q.opposite);
            assert_eq!(p.max, -q.min);
        }
    }
}
