//! The cutter on real recordings with ground truth: the treadmill trial's 43 EVENT entries mark
//! each foot strike, and the robust method's boundaries (the heel marker's forward extreme)
//! must fall on them; the wheelchair trial's pushes are counted.

use serde_json::Value;

use crate::util::{boundary_frames, corpus_file, run_json};

fn cut(file: &str, args: &[&str]) -> Value {
    let path = corpus_file(file);
    let mut a = vec!["cut", path.to_str().expect("utf-8"), "--no-files", "--json"];
    a.extend_from_slice(args);
    run_json(&a)
}

fn boundaries(report: &Value) -> Vec<i64> {
    boundary_frames(report)
        .into_iter()
        .map(|b| b as i64)
        .collect()
}

#[test]
fn treadmill_heel_extremes_fall_on_the_recorded_foot_strikes() {
    crate::util::require_corpus!();
    let path = corpus_file("gaitalytics-treadmill_events.c3d");
    let data = std::fs::read(&path).expect("file");
    let f = c3d::C3dFile::parse(&data).expect("parses");
    for (side, heel) in [("Left", "LHEE"), ("Right", "RHEE")] {
        let strikes: Vec<i64> = f
            .events()
            .iter()
            .filter(|e| e.context == side && e.label == "Foot Strike")
            .map(|e| e.frame)
            .collect();
        assert!(strikes.len() >= 10, "{side}: {strikes:?}");
        // In this lab's frame the heel is most forward at its smallest y.
        let b = boundaries(&cut(
            "gaitalytics-treadmill_events.c3d",
            &["-m", heel, "--signal", "y"],
        ));
        // No false boundary: each is within 5 frames (50 ms) of a recorded strike …
        for x in &b {
            let near = strikes
                .iter()
                .map(|s| (s - x).abs())
                .min()
                .expect("strikes");
            assert!(
                near <= 5,
                "{side}: boundary {x} is {near} frames from a strike {strikes:?}"
            );
        }
        // … and none is missed, except strikes too near the ends of the trial to be bounded
        // by a full cycle on both sides (the paper drops edge runs).
        let (first, last) = (i64::from(f.first_frame()), i64::from(f.last_frame()));
        for s in strikes.iter().filter(|&&s| s - first > 60 && last - s > 60) {
            assert!(
                b.iter().any(|x| (x - s).abs() <= 5),
                "{side}: strike {s} missed; boundaries {b:?}"
            );
        }
    }
}

#[test]
fn wheelchair_pushes_are_counted() {
    crate::util::require_corpus!();
    // ~18 pushes in 10 s (corpus manifest); the glove's forward coordinate.
    let report = cut(
        "kinetics-racing_propulsion.c3d",
        &["-m", "GloveL1", "--signal", "x"],
    );
    let n = report["phases"].as_array().expect("phases").len();
    assert!((16..=18).contains(&n), "{n} phases");
    let rates: Vec<f64> = report["phases"]
        .as_array()
        .expect("phases")
        .iter()
        .filter_map(|p| p["rate_per_min"].as_f64())
        .collect();
    let mean = rates.iter().sum::<f64>() / rates.len() as f64;
    // 1.8 Hz pushing is 108 per minute.
    assert!((95.0..125.0).contains(&mean), "{mean}");
}
