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
        let (first, last) = (f.first_frame(), f.last_frame());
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

/// One side of a gait file: the heel, the pelvis marker it is taken against,
/// and the walking axis and direction when the pelvis does not travel (a
/// treadmill).
struct GaitSide {
    file: &'static str,
    side: &'static str,
    heel: &'static str,
    pelvis: &'static str,
    /// `(axis, direction)` for a treadmill; `None` takes the pelvis's
    /// travel.
    treadmill: Option<(usize, f64)>,
}

const GAIT: [GaitSide; 12] = {
    const fn s(
        file: &'static str,
        side: &'static str,
        heel: &'static str,
        pelvis: &'static str,
        treadmill: Option<(usize, f64)>,
    ) -> GaitSide {
        GaitSide {
            file,
            side,
            heel,
            pelvis,
            treadmill,
        }
    }
    // The treadmill walks towards -y (the research note, gait-events.md).
    let t = Some((1, -1.0));
    [
        s(
            "gaitalytics-treadmill_events.c3d",
            "Left",
            "LHEE",
            "LPSI",
            t,
        ),
        s(
            "gaitalytics-treadmill_events.c3d",
            "Right",
            "RHEE",
            "RPSI",
            t,
        ),
        s("c3dorg-s00-MAC-Walk1.c3d", "Left", "LHEE", "VSAC", None),
        s("c3dorg-s00-MAC-Walk1.c3d", "Right", "RHEE", "VSAC", None),
        s(
            "c3dorg-s00-Vicon-pyCGM2_CGM24_Walking01.c3d",
            "Left",
            "LHEE",
            "LPSI",
            None,
        ),
        s(
            "c3dorg-s00-Vicon-pyCGM2_CGM24_Walking01.c3d",
            "Right",
            "RHEE",
            "RPSI",
            None,
        ),
        s("c3dorg-s09-PlugInC3D.c3d", "Left", "LHEE", "SACR", None),
        s("c3dorg-s09-PlugInC3D.c3d", "Right", "RHEE", "SACR", None),
        s(
            "c3dorg-s32-vicon_zerowire.c3d",
            "Left",
            "LHEE",
            "LPSI",
            None,
        ),
        s(
            "c3dorg-s32-vicon_zerowire.c3d",
            "Right",
            "RHEE",
            "RPSI",
            None,
        ),
        s("ezc3d-Qualisys.c3d", "Left", "L_FCC", "L_IPS", None),
        s("ezc3d-Qualisys.c3d", "Right", "R_FCC", "R_IPS", None),
    ]
};

/// Whether `e` is a Foot Strike of `side`: `Foot Strike` in the side's
/// context (Vicon), or `LHS` / `RHS` as the label or the context (Cortex,
/// Qualisys).
fn is_strike(e: &c3d::Event, side: &str) -> bool {
    let code = if side == "Left" { "LHS" } else { "RHS" };
    (e.label == "Foot Strike" && e.context == side) || e.label == code || e.context == code
}

/// The heel minus the pelvis marker along the walking axis, signed so the
/// extreme in the walking direction is the maximum (Zeni's heel strike);
/// NaN where either marker is invalid.
fn zeni_signal(f: &c3d::C3dFile<'_>, g: &GaitSide) -> Vec<f64> {
    let track = |label: &str| {
        let j = f
            .point_index(label)
            .unwrap_or_else(|| panic!("{}: no marker {label}", g.file));
        f.trajectory(j)
    };
    let (heel, pelvis) = (track(g.heel), track(g.pelvis));
    let (axis, direction) = g.treadmill.unwrap_or_else(|| {
        // Over ground: the axis the pelvis travels furthest along, and the
        // direction it travels.
        let valid: Vec<[f32; 3]> = pelvis.iter().flatten().copied().collect();
        let (first, last) = (
            valid.first().expect("pelvis"),
            valid.last().expect("pelvis"),
        );
        let travel = |k: usize| f64::from(last[k] - first[k]);
        let axis = if travel(0).abs() >= travel(1).abs() {
            0
        } else {
            1
        };
        (axis, travel(axis).signum())
    });
    heel.iter()
        .zip(&pelvis)
        .map(|(h, p)| match (h, p) {
            (Some(h), Some(p)) => direction * f64::from(h[axis] - p[axis]),
            _ => f64::NAN,
        })
        .collect()
}

/// Heel strikes the lab left unmarked, each one stride from a marked one on
/// the same side: in `c3dorg-s09-PlugInC3D.c3d` the left heel's valid data
/// starts at frame 26 at 108 mm, rises to a peak of 334 mm at frame 36 and
/// falls to 4 mm by frame 60 (the left strikes are marked at 109 and 182,
/// 73 frames apart); the right heel rises from -270 mm at frame 190 to a
/// peak of 412 mm at frame 210 and falls to -61 mm by its last valid frame,
/// 239 (right strikes marked at 68 and 140, 72 apart). Both are clear
/// extremes of the same shape as every marked strike; the lab marked only
/// the strikes between frames 68 and 182.
const UNMARKED: [(&str, &str, i64); 2] = [
    ("c3dorg-s09-PlugInC3D.c3d", "Left", 36),
    ("c3dorg-s09-PlugInC3D.c3d", "Right", 210),
];

#[test]
fn every_lab_foot_strike_has_a_boundary_on_the_heel_forward_extreme() {
    crate::util::require_corpus!();
    let config = motion_phases::Config::robust().with_boundary(motion_phases::Boundary::Max);
    let (mut strikes_total, mut found_total) = (0, 0);
    let mut errors_ms: Vec<f64> = Vec::new();
    let mut problems = Vec::new();
    let mut unmarked_seen = Vec::new();
    for g in &GAIT {
        let data = std::fs::read(corpus_file(g.file)).expect("file");
        let f = c3d::C3dFile::parse(&data).expect("parses");
        let rate = f.point_info().rate;
        let first = f.first_frame();
        let mut strikes: Vec<i64> = f
            .events()
            .iter()
            .filter(|e| is_strike(e, g.side))
            .map(|e| e.frame - first)
            .collect();
        strikes.sort_unstable();
        assert!(
            strikes.len() >= 2,
            "{} {}: strikes {strikes:?}",
            g.file,
            g.side
        );
        let mut intervals: Vec<i64> = strikes.windows(2).map(|w| w[1] - w[0]).collect();
        intervals.sort_unstable();
        let stride = intervals[intervals.len() / 2];
        let quarter = stride / 4;
        let d = zeni_signal(&f, g);
        let seg = motion_phases::detect(&d, rate, &config).expect("detects");
        let b: Vec<i64> = seg.boundary_indices().iter().map(|&i| i as i64).collect();
        // The boundary is the signal's extreme: the largest valid sample
        // within a quarter stride of it.
        let is_extreme = |x: i64| {
            let lo = (x - quarter).max(0) as usize;
            let hi = ((x + quarter) as usize).min(d.len() - 1);
            d[lo..=hi]
                .iter()
                .all(|v| !v.is_finite() || *v <= d[x as usize])
        };
        let mut found = 0;
        let mut side_ms = Vec::new();
        for &s in &strikes {
            match b.iter().copied().min_by_key(|x| (x - s).abs()) {
                Some(x) if (x - s).abs() <= quarter && is_extreme(x) => {
                    found += 1;
                    let ms = 1000.0 * (s - x) as f64 / rate;
                    side_ms.push(ms);
                }
                near => problems.push(format!(
                    "{} {}: strike at frame {} has no boundary on the extreme (nearest {:?}; boundaries {:?})",
                    g.file,
                    g.side,
                    s + first,
                    near.map(|x| x + first),
                    b.iter().map(|x| x + first).collect::<Vec<_>>()
                )),
            }
        }
        for &x in &b {
            let unmarked = UNMARKED.contains(&(g.file, g.side, x + first));
            if unmarked {
                unmarked_seen.push((g.file, g.side, x + first));
            }
            if !unmarked && !strikes.iter().any(|s| (x - s).abs() <= quarter) {
                problems.push(format!(
                    "{} {}: boundary at frame {} where the lab marked no strike ({:?})",
                    g.file,
                    g.side,
                    x + first,
                    strikes.iter().map(|s| s + first).collect::<Vec<_>>()
                ));
            }
        }
        println!(
            "{} {}: {found} of {} strikes, {} boundaries, {} phases; lab frame minus boundary (ms): {:?}",
            g.file,
            g.side,
            strikes.len(),
            b.len(),
            seg.phases.len(),
            side_ms
        );
        strikes_total += strikes.len();
        found_total += found;
        errors_ms.extend(side_ms);
    }
    let mean = errors_ms.iter().sum::<f64>() / errors_ms.len().max(1) as f64;
    let (lo, hi) = errors_ms
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    println!(
        "found {found_total} of {strikes_total} lab Foot Strikes; the heel's forward extreme comes {lo:.0} to {hi:.0} ms (mean {mean:.1} ms) before the lab's frame"
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    assert_eq!(found_total, strikes_total);
    // The strikes the lab left unmarked are found too.
    assert_eq!(unmarked_seen, UNMARKED);
}

/// The hand–post distance of the bundled sample and its rate.
fn sample_distance() -> (Vec<f64>, f64) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/rowing.c3d");
    let data = std::fs::read(path).expect("sample");
    let f = c3d::C3dFile::parse(&data).expect("parses");
    let track = |label: &str| f.trajectory(f.point_index(label).expect("marker"));
    let d = motion_phases::signal::distance(&track("LFIN"), &track("ERGO")).expect("distance");
    (d, f.point_info().rate)
}

#[test]
fn a_window_of_the_sample_holding_one_stroke_gives_that_phase() {
    // Issue 15: a crop holding one stroke between two catches and a quarter
    // of a stroke on each side. The sample's strokes last 2.51 s, so that
    // window is 1.5 strokes (3.8 s).
    let (d, rate) = sample_distance();
    let whole = motion_phases::detect(&d, rate, &motion_phases::Config::robust()).expect("robust");
    let catches = whole.boundary_indices();
    let (a, b) = (catches[2], catches[3]);
    let quarter = (b - a) / 4;
    let (from, to) = (a - quarter, b + quarter);
    let w = &d[from..=to];
    let robust = motion_phases::detect(w, rate, &motion_phases::Config::robust()).expect("robust");
    assert_eq!(robust.boundary_indices(), [a - from, b - from]);
    assert_eq!(robust.phases.len(), 1);
    let paper = motion_phases::detect(w, rate, &motion_phases::Config::paper()).expect("paper");
    // The published method drops every run touching an end: the first catch
    // has no crossing before it, so it gives one boundary and no phase.
    println!(
        "window {}..={} ({:.2} s): robust boundaries {:?}, {} phase; paper boundaries {:?}, {} phases",
        from,
        to,
        (to - from) as f64 / rate,
        robust.boundary_indices(),
        robust.phases.len(),
        paper.boundary_indices(),
        paper.phases.len()
    );
    assert!(paper
        .boundary_indices()
        .iter()
        .all(|i| [a - from, b - from].contains(i)));
    // A 2.3 s window (the length) holds only one of these catches,
    // with room on both sides: that boundary is listed, with no phase.
    let short = &d[a - quarter..=a - quarter + (2.3 * rate) as usize];
    let one = motion_phases::detect(short, rate, &motion_phases::Config::robust()).expect("robust");
    println!(
        "2.3 s window: robust boundaries {:?}",
        one.boundary_indices()
    );
    assert_eq!(one.boundary_indices(), [quarter]);
    assert!(one.phases.is_empty());
}
