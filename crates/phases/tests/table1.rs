//! The paper's Table 1, rebuilt as a signal and read back by both methods.

mod common;

use common::{Stroke, Wave};
use motion_phases::{detect, Config, Method};

/// First frame number of the file (the table's frames are 1-based).
const F0: usize = 1;
/// Table 1: boundary frames (starts 143..757, ends 302..912).
const MINIMA: [usize; 6] = [143, 302, 455, 610, 757, 912];
/// Table 1: inclusive lengths.
const LENGTHS: [usize; 5] = [160, 154, 156, 148, 156];
/// Table 1: per-phase minimum (mm).
const MIN: [f64; 5] = [363.42, 335.43, 335.43, 330.73, 330.73];
/// The research note does not give Table 1's max and mean columns; these
/// maxima are chosen, and the means follow from the construction below.
const MAX: [f64; 5] = [1501.20, 1488.60, 1495.30, 1479.90, 1490.40];

/// Values at the six minima, consistent with the table: d(143) = 363.42 is
/// phase 1's min, d(455) = 335.43 and d(757) = 330.73 are shared by their two
/// phases, and d(302), d(610), d(912) are above their neighbours' minima.
const AT_MINIMA: [f64; 6] = [363.42, 370.00, 335.43, 341.00, 330.73, 352.00];

fn finish(k: usize) -> usize {
    // The finish (maximum) at 35 % of each stroke, in frame numbers.
    MINIMA[k] + ((MINIMA[k + 1] - MINIMA[k]) as f64 * 0.35).round() as usize
}

fn table1_signal() -> Vec<f64> {
    let idx = |frame: usize| (frame - F0) as i64;
    let mut strokes = vec![Stroke {
        catch: idx(MINIMA[0]) - 155,
        catch_value: 380.0,
        finish: idx(MINIMA[0]) - 100,
        finish_value: 1490.0,
        hold: 0,
    }];
    for k in 0..5 {
        strokes.push(Stroke {
            catch: idx(MINIMA[k]),
            catch_value: AT_MINIMA[k],
            finish: idx(finish(k)),
            finish_value: MAX[k],
            hold: 0,
        });
    }
    strokes.push(Stroke {
        catch: idx(MINIMA[5]),
        catch_value: AT_MINIMA[5],
        finish: idx(MINIMA[5]) + 54,
        finish_value: 1485.0,
        hold: 0,
    });
    let wave = Wave {
        strokes,
        end_catch: (idx(MINIMA[5]) + 155, 345.0),
    };
    wave.sample(1000)
}

/// The mean of a half-cosine ramp sampled at both ends is the mean of its
/// ends (the cosines cancel), so a phase's mean has a closed form.
fn expected_mean(k: usize) -> f64 {
    let (s, f, e) = (MINIMA[k], finish(k), MINIMA[k + 1]);
    let (a, b, c) = (AT_MINIMA[k], MAX[k], AT_MINIMA[k + 1]);
    let rise = (f - s + 1) as f64 * (a + b) / 2.0;
    let fall = (e - f + 1) as f64 * (b + c) / 2.0;
    (rise + fall - b) / (e - s + 1) as f64
}

fn check(method: Method) {
    let d = table1_signal();
    let config = Config {
        method,
        ..Config::default()
    };
    let method = config.method.kind();
    let seg = detect(&d, 100.0, &config).unwrap();
    assert_eq!(
        seg.phases.len(),
        5,
        "{method:?}: {:?}",
        seg.boundary_indices()
    );
    let mut total = 0;
    for (k, p) in seg.phases.iter().enumerate() {
        println!(
            "{method:?} phase {} frames {} max {:.2} min {:.2} mean {:.2} start {} end {}",
            p.phase,
            p.frames,
            p.max,
            p.min,
            p.mean,
            p.start + F0,
            p.end + F0
        );
        assert_eq!(p.phase, k + 1);
        assert_eq!(p.start + F0, MINIMA[k], "start of phase {}", k + 1);
        assert_eq!(p.end + F0, MINIMA[k + 1], "end of phase {}", k + 1);
        assert_eq!(p.frames, LENGTHS[k]);
        assert!(
            (p.min - MIN[k]).abs() < 0.005,
            "min {} vs {}",
            p.min,
            MIN[k]
        );
        assert!(
            (p.max - MAX[k]).abs() < 0.005,
            "max {} vs {}",
            p.max,
            MAX[k]
        );
        assert!(
            (p.mean - expected_mean(k)).abs() < 0.005,
            "mean {} vs {}",
            p.mean,
            expected_mean(k)
        );
        assert_eq!(p.opposite + F0, finish(k));
        total += p.frames;
    }
    // Shared boundaries are counted twice: 774 frames over 770 distinct ones.
    assert_eq!(total, 774);
    assert_eq!(seg.phases[1].min, seg.phases[2].min);
    assert_eq!(seg.phases[3].min, seg.phases[4].min);
}

#[test]
fn paper_method_reproduces_table_1() {
    check(Method::Paper);
}

#[test]
fn robust_method_reproduces_table_1() {
    check(Method::default());
    assert_eq!(Method::default().kind(), motion_phases::MethodKind::Robust);
}

#[test]
fn table_1_edge_run_is_dropped_by_both() {
    // The signal starts just after a catch, below the midline: that run has
    // no crossing before it, so it is a rejected edge run, not a boundary.
    let d = table1_signal();
    for config in [Config::paper(), Config::robust()] {
        let seg = detect(&d, 100.0, &config).unwrap();
        assert!(
            seg.rejected.iter().any(|b| matches!(
                b.reason,
                motion_phases::Reason::EdgeRun { run_start: 0, .. }
            )),
            "{:?}",
            seg.rejected
        );
    }
}
