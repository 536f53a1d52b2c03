//! The detector on synthetic gait: a walk over ground there and back, a treadmill walk and a
//! treadmill run (each foot at rest on the ground or the belt in stance, swinging forward in a
//! half-sine in swing), a force plate with an offset, and the errors. The accuracy on real
//! recordings is the corpus test's (tests/gait_events.rs).

use c3d::model::Value;
use c3d::{C3d, C3dFile, Processor, Storage, WriteOptions};

use super::{gait, Detector, GaitOptions, Source, FOOT_OFF, FOOT_STRIKE};
use crate::error::CutError;

/// The frame rate of the synthetic files.
const RATE: f64 = 100.0;

/// How the synthetic subject moves.
#[derive(Clone, Copy)]
struct Gait {
    /// Stride time (s) and stance as a fraction of it.
    stride: f64,
    duty: f64,
    /// Speed (m/s).
    speed: f64,
    /// On a treadmill: the pelvis stays, the stance foot moves back with the belt.
    treadmill: bool,
    /// Over ground: turn back after this many seconds.
    turn_at: Option<f64>,
    /// Over ground: stand still until the first time (s), walk, and stand still again from the
    /// second (both feet on the ground then).
    walk: Option<(f64, f64)>,
    /// The pelvis marker is tracked only from the first time (s) to the second.
    pelvis_seen: Option<(f64, f64)>,
    /// Whether the file has toe markers.
    toes: bool,
    /// Seconds.
    duration: f64,
}

/// One true event: (time, strike, side).
type Truth = (f64, bool, usize);

/// The forward position and height (m) of one foot at time `t`, with its true events: stance
/// from phase 0 to `duty` (at rest over ground, moving back at the belt's speed on a
/// treadmill), then a half-sine swing forward (`1 − cos` in position, `sin` in height).
fn foot(g: &Gait, t: f64, offset: f64) -> (f64, f64) {
    let u = (t / g.stride + offset).rem_euclid(1.0);
    let k = (t / g.stride + offset).floor();
    let step = g.speed * g.stride;
    if g.treadmill {
        // Stance: from +step·duty/2 back to −step·duty/2; swing: forward again.
        let back = step * g.duty;
        if u < g.duty {
            (back / 2.0 - back * u / g.duty, 0.0)
        } else {
            let s = (u - g.duty) / (1.0 - g.duty);
            let x = -back / 2.0 + back * (1.0 - (std::f64::consts::PI * s).cos()) / 2.0;
            (x, 0.08 * (std::f64::consts::PI * s).sin())
        }
    } else if u < g.duty {
        (k * step, 0.0)
    } else {
        let s = (u - g.duty) / (1.0 - g.duty);
        let x = k * step + step * (1.0 - (std::f64::consts::PI * s).cos()) / 2.0;
        (x, 0.08 * (std::f64::consts::PI * s).sin())
    }
}

/// The synthetic file (mm, z up) and its true events.
fn trial(g: &Gait) -> (Vec<u8>, Vec<Truth>) {
    let n = (g.duration * RATE) as usize;
    let turn = g.turn_at.unwrap_or(f64::INFINITY);
    // Walking back: positions mirror about the turn's forward position.
    let forward = |x: f64, t: f64, at_turn: f64| if t < turn { x } else { 2.0 * at_turn - x };
    // The walker's own clock: frozen while standing.
    let (from, to) = g.walk.unwrap_or((0.0, f64::INFINITY));
    let tau = |t: f64| (t - from).clamp(0.0, to - from);
    let mut tracks: Vec<Vec<Option<[f32; 3]>>> = (0..5).map(|_| Vec::with_capacity(n)).collect();
    for i in 0..n {
        let t = tau(i as f64 / RATE);
        for (side, offset) in [(0usize, 0.0), (1, 0.5)] {
            let (x, h) = foot(g, t, offset);
            let (xt, _) = foot(g, turn.min(g.duration), offset);
            let (x, y) = (forward(x, t, xt), 0.1 - 0.2 * side as f64);
            let toe_x = x + if t < turn { 0.2 } else { -0.2 };
            tracks[2 * side].push(Some(mm([x, y, 0.05 + h])));
            tracks[2 * side + 1].push(Some(mm([toe_x, y, 0.03 + h])));
        }
        let pelvis = if g.treadmill {
            0.1
        } else {
            g.speed * t.min(turn) - g.speed * (t - turn).max(0.0)
        };
        let (seen, lost) = g.pelvis_seen.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
        let clock = i as f64 / RATE;
        tracks[4].push(
            (seen..lost)
                .contains(&clock)
                .then(|| mm([pelvis, 0.0, 0.95])),
        );
    }
    let mut m = C3d::new(RATE as f32);
    for (name, track) in ["LHEE", "LTOE", "RHEE", "RTOE", "SACR"].iter().zip(&tracks) {
        if g.toes || !name.ends_with("TOE") {
            m.add_point(name, track);
        }
    }
    m.set_parameter("POINT", "UNITS", Value::string("mm"));
    let mut truth = Vec::new();
    for (side, offset) in [(0usize, 0.0f64), (1, 0.5)] {
        let mut k = -offset.ceil();
        while (k - offset) * g.stride < g.duration {
            let strike = (k - offset) * g.stride;
            truth.push((strike, true, side));
            truth.push((strike + g.duty * g.stride, false, side));
            k += 1.0;
        }
    }
    // Standing before and after the walk: only the events while walking, on the file's clock
    // (the walker's clock starts at a left strike onto a foot already at rest).
    truth.retain(|t| t.0 > 1e-9 && t.0 < to - from);
    for t in &mut truth {
        t.0 += from;
    }
    let bytes = c3d::write::to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Float32))
        .expect("writes");
    (bytes, truth)
}

fn mm(p: [f64; 3]) -> [f32; 3] {
    p.map(|v| (v * 1000.0) as f32)
}

/// Every detected event is within `tolerance` (s) of a true one of its side and label, and at
/// least `share` of the true events inside `span` (s) are found; events within 0.6 s of
/// `turn` (where the synthetic walker turns on the spot, its toes jumping to the other side of
/// its heels) are not judged.
fn check(bytes: &[u8], truth: &[Truth], tolerance: f64, share: f64, span: (f64, f64), turn: f64) {
    let file = C3dFile::parse(bytes).expect("parses");
    let options = GaitOptions {
        source: Source::Markers,
        ..GaitOptions::default()
    };
    let detection = gait(&file, &options).expect("detects");
    assert!(detection.warnings.is_empty(), "{:?}", detection.warnings);
    let found = detection.events;
    let clock = file.clock();
    let t0 = clock.time(file.first_frame());
    let near = |e: &super::DetectedEvent, t: &Truth| {
        let label = if t.1 { FOOT_STRIKE } else { FOOT_OFF };
        e.label == label
            && e.context == ["Left", "Right"][t.2]
            && (e.time_s - t0 - t.0).abs() <= tolerance
    };
    let judged = |t: f64| (t - turn).abs() > 0.6;
    for e in found.iter().filter(|e| judged(e.time_s - t0)) {
        assert_eq!(e.detector, Detector::Markers);
        assert!(truth.iter().any(|t| near(e, t)), "{e:?} is no true event");
    }
    let inside: Vec<&Truth> = truth
        .iter()
        .filter(|t| t.0 > span.0 && t.0 < span.1)
        .collect();
    let hit = inside
        .iter()
        .filter(|t| found.iter().any(|e| near(e, t)))
        .count();
    assert!(
        hit as f64 >= share * inside.len() as f64,
        "{hit} of {} true events found",
        inside.len()
    );
    assert!(
        found.windows(2).all(|w| w[0].time_s <= w[1].time_s),
        "time order"
    );
}

#[test]
fn a_walk_there_and_back_over_ground() {
    let g = Gait {
        stride: 1.1,
        duty: 0.62,
        speed: 1.3,
        treadmill: false,
        turn_at: Some(6.05),
        walk: None,
        pelvis_seen: None,
        toes: true,
        duration: 12.0,
    };
    let (bytes, truth) = trial(&g);
    // The half-sine swing lands softly: the strike comes up to ~15 ms early, the walking off
    // up to ~35 ms late. Both ways along the lab's x are found.
    check(&bytes, &truth, 0.040, 0.9, (0.5, 11.5), 6.05);
}

#[test]
fn a_treadmill_walk_and_run() {
    let walk = Gait {
        stride: 1.1,
        duty: 0.62,
        speed: 1.2,
        treadmill: true,
        turn_at: None,
        walk: None,
        pelvis_seen: None,
        toes: true,
        duration: 10.0,
    };
    let (bytes, truth) = trial(&walk);
    check(&bytes, &truth, 0.040, 0.9, (0.5, 9.5), f64::INFINITY);
    // --frames 301..700: only events inside those frames (3.0 s to 7.0 s), the same ones.
    let file = C3dFile::parse(&bytes).expect("parses");
    let auto = gait(&file, &GaitOptions::default()).expect("detects");
    // No FORCE_PLATFORM: auto is the markers, with nothing to say about plates.
    assert!(auto.warnings.is_empty(), "{:?}", auto.warnings);
    let all = auto.events;
    let part = GaitOptions {
        frames: Some(301..=700),
        ..GaitOptions::default()
    };
    let some = gait(&file, &part).expect("detects").events;
    assert!(
        !some.is_empty() && some.iter().all(|e| (301..=700).contains(&e.frame)),
        "{some:?}"
    );
    for e in &some {
        let same = all.iter().any(|a| {
            a.label == e.label && a.context == e.context && (a.time_s - e.time_s).abs() < 0.01
        });
        assert!(same, "{e:?} is not found in the whole file");
    }
    let run = Gait {
        stride: 0.7,
        duty: 0.35,
        speed: 3.5,
        ..walk
    };
    let (bytes, truth) = trial(&run);
    // Running: the off's threshold is the low one, so it comes within ~15 ms.
    check(&bytes, &truth, 0.025, 0.9, (0.5, 9.5), f64::INFINITY);
}

#[test]
fn a_walk_from_standing_to_standing() {
    // Stand 1 s, walk 4.6 strides, stand again: the first off (the right foot leaves its rest
    // 0.13 s into the walk) and the last strikes (the right foot comes to rest 0.11 s before
    // the walker stops) are found with all the others, none while standing. With the pelvis
    // tracked only in the middle of the walk (as in gaitwands, whose PSIS are lost 1 s before
    // the subject stops), Zeni's extremes find no stride at the ends: the feet's own swings
    // give their events.
    let cases = [
        (1.1, 1.3, None),
        (1.25, 0.9, None),
        (1.1, 1.3, Some((2.0, 4.2))),
    ];
    for (stride, speed, pelvis_seen) in cases {
        let g = Gait {
            pelvis_seen,
            toes: true,
            stride,
            duty: 0.62,
            speed,
            treadmill: false,
            turn_at: None,
            walk: Some((1.0, 1.0 + 4.6 * stride)),
            duration: 1.0 + 4.6 * stride + 1.5,
        };
        let (bytes, truth) = trial(&g);
        let first_off = truth
            .iter()
            .filter(|t| !t.1)
            .map(|t| t.0)
            .fold(9.0, f64::min);
        assert!(
            (first_off - (1.0 + 0.12 * stride)).abs() < 1e-9,
            "{truth:?}"
        );
        check(&bytes, &truth, 0.040, 1.0, (0.0, g.duration), f64::INFINITY);
    }
}

#[test]
fn heels_without_toes_give_the_strikes() {
    let g = Gait {
        stride: 1.1,
        duty: 0.62,
        speed: 1.3,
        treadmill: false,
        turn_at: None,
        walk: Some((1.0, 6.06)),
        pelvis_seen: None,
        toes: false,
        duration: 7.5,
    };
    let (bytes, truth) = trial(&g);
    let file = C3dFile::parse(&bytes).expect("parses");
    let found = gait(&file, &GaitOptions::default()).expect("heels are enough for strikes");
    assert!(
        found.warnings.iter().any(|w| w.code == "no-toe"
            && w.message.contains("foot offs need toe markers")
            && w.message.contains("--toe")),
        "{:?}",
        found.warnings
    );
    assert!(
        found.events.iter().all(|e| e.label == FOOT_STRIKE),
        "{found:?}"
    );
    let strikes: Vec<&Truth> = truth.iter().filter(|t| t.1).collect();
    let t0 = file.clock().time(file.first_frame());
    for t in &strikes {
        let hit = found
            .events
            .iter()
            .any(|e| e.context == ["Left", "Right"][t.2] && (e.time_s - t0 - t.0).abs() <= 0.040);
        assert!(hit, "strike {t:?} not found in {:?}", found.events);
    }
    assert_eq!(found.events.len(), strikes.len(), "{:?}", found.events);
    // Named toes must exist.
    let named = GaitOptions {
        toe: Some(["LTOE".into(), "RTOE".into()]),
        ..GaitOptions::default()
    };
    assert!(matches!(
        gait(&file, &named),
        Err(CutError::NoFootMarkers { .. })
    ));
}

/// A file of `frames` frames at 100 Hz with one type-2 plate (464 × 508 mm, corners as Vicon
/// numbers them) at 1000 Hz whose Fz reads `offset` N unloaded and `offset + 700` N loaded
/// over the samples `on..off`, no markers.
fn plate_file(frames: usize, on: usize, off: usize, offset: f64) -> Vec<u8> {
    let mut m = C3d::new(100.0);
    m.add_point("NONE", &vec![None; frames]);
    m.analog_samples_per_frame = 10;
    for c in ["FX", "FY", "FZ", "MX", "MY", "MZ"] {
        m.analog_labels.push(c.into());
        m.analog_descriptions.push(String::new());
        m.analog_scales.push(1.0);
        m.analog_offsets.push(0);
    }
    for i in 0..frames * 10 {
        // A trapezoid: 20 ms ramps, so the crossings fall between samples.
        let rise = ((i as f64 - on as f64) / 20.0).clamp(0.0, 1.0);
        let fall = ((off as f64 - i as f64) / 20.0).clamp(0.0, 1.0);
        let fz = offset + 700.0 * rise.min(fall);
        // Plate frame: z down, so the reaction reads −Fz; the COP at the centre.
        m.analog_data.extend([0.0, 0.0, -fz as f32, 0.0, 0.0, 0.0]);
    }
    let set = |m: &mut C3d, name: &str, v: Value| m.set_parameter("FORCE_PLATFORM", name, v);
    set(&mut m, "USED", Value::int16(1));
    set(&mut m, "TYPE", Value::int16s(vec![2]));
    set(
        &mut m,
        "CHANNEL",
        Value::Int16 {
            dims: vec![6, 1],
            data: (1..=6).collect(),
        },
    );
    let corners = vec![
        464.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 508.0, 0.0, 464.0, 508.0, 0.0,
    ];
    set(
        &mut m,
        "CORNERS",
        Value::Float {
            dims: vec![3, 4, 1],
            data: corners,
        },
    );
    set(
        &mut m,
        "ORIGIN",
        Value::Float {
            dims: vec![3, 1],
            data: vec![0.0, 0.0, 40.0],
        },
    );
    c3d::write::to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Float32)).expect("writes")
}

#[test]
fn a_plate_with_an_offset_and_no_markers() {
    // 25 N unloaded: without the baseline the plate would never fall below 20 N.
    let bytes = plate_file(300, 1000, 1600, 25.0);
    let file = C3dFile::parse(&bytes).expect("parses");
    let found = gait(&file, &GaitOptions::default()).expect("plates alone are enough");
    let times: Vec<(String, String, f64)> = found
        .events
        .iter()
        .map(|e| (e.label.clone(), e.context.clone(), e.time_s))
        .collect();
    assert_eq!(times.len(), 2, "{times:?}");
    // Sample 1000 is at 1.0 s; 20 N of 700 over a 20-sample ramp is 0.57 samples in.
    let on = 1.0 + (20.0 / 700.0 * 20.0) / 1000.0;
    let off = 1.6 - (20.0 / 700.0 * 20.0) / 1000.0;
    assert_eq!(times[0].0, FOOT_STRIKE);
    assert!((times[0].2 - on).abs() < 1e-6, "{times:?}");
    assert_eq!(times[1].0, FOOT_OFF);
    assert!((times[1].2 - off).abs() < 1e-6, "{times:?}");
    assert!(times.iter().all(|t| t.1.is_empty()));
    assert_eq!(found.events[0].plate, Some(1));
    assert_eq!(found.events[0].frame, 101);
    assert!(
        found.warnings.iter().any(|w| w.code == "no-side"),
        "{:?}",
        found.warnings
    );
    // A tap shorter than 80 ms is no contact.
    let tap = plate_file(300, 1000, 1070, 0.0);
    let file = C3dFile::parse(&tap).expect("parses");
    assert!(gait(&file, &GaitOptions::default())
        .expect("detects")
        .events
        .is_empty());
}

#[test]
fn missing_markers_and_plates_are_one_line_errors() {
    let g = Gait {
        stride: 1.1,
        duty: 0.62,
        speed: 1.2,
        treadmill: true,
        turn_at: None,
        walk: None,
        pelvis_seen: None,
        toes: true,
        duration: 3.0,
    };
    let (bytes, _) = trial(&g);
    let file = C3dFile::parse(&bytes).expect("parses");
    let plates = GaitOptions {
        source: Source::Plates,
        ..GaitOptions::default()
    };
    let e = gait(&file, &plates).expect_err("no plates");
    assert!(matches!(e, CutError::NoPlates { .. }), "{e}");
    assert!(
        e.to_string().contains("--from markers") && !e.to_string().contains('\n'),
        "{e}"
    );
    // Frames outside the file are named as such, whatever the source.
    for source in [Source::Plates, Source::Auto, Source::Markers] {
        let outside = GaitOptions {
            source,
            frames: Some(5000..=6000),
            ..GaitOptions::default()
        };
        let e = gait(&file, &outside).expect_err("frames outside");
        assert!(
            matches!(e, CutError::Window { .. })
                && e.to_string()
                    .contains("not within the file's frames 1..300"),
            "{e}"
        );
    }
    let named = GaitOptions {
        heel: Some(["LHEEL".into(), "RHEE".into()]),
        ..GaitOptions::default()
    };
    let e = gait(&file, &named).expect_err("no LHEEL");
    assert!(
        e.to_string().contains("\"LHEEL\"") && e.to_string().contains("--heel"),
        "{e}"
    );
    let bare = plate_file(100, 2000, 2001, 0.0);
    let file = C3dFile::parse(&bare).expect("parses");
    let markers = GaitOptions {
        source: Source::Markers,
        ..GaitOptions::default()
    };
    let e = gait(&file, &markers).expect_err("no markers");
    assert!(matches!(e, CutError::NoFootMarkers { .. }), "{e}");
    assert!(
        e.to_string().contains("LHEE") && e.to_string().contains("--heel L="),
        "{e}"
    );
}
