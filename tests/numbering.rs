//! Frame numbering through every command: synthetic files numbered from 0 (as OptiTrack
//! numbers them) and from 10. Time is `(frame − origin) / rate`, the origin being frame 0 in a
//! file numbered from 0 and frame 1 otherwise ([`c3d::Clock`]); the writer keeps a first
//! frame of 0; events come in time order. Golden outputs for `info`, `params`, `export`,
//! `crop`; asserted numbers for `convert` (all six encodings) and `cut`.

use std::path::PathBuf;

use c3d::model::{Event, Value};
use c3d::write::{to_vec, WriteOptions};
use c3d::{C3d, C3dFile, Point, Processor, Storage};

use crate::golden::{golden, golden_head, s};
use crate::util::{run, run_json, TempDir};

const RATE: f32 = 50.0;
const FRAMES: usize = 500;

/// The six encodings.
const ENCODINGS: [(Processor, Storage); 6] = [
    (Processor::Intel, Storage::Int16),
    (Processor::Intel, Storage::Float32),
    (Processor::Dec, Storage::Int16),
    (Processor::Dec, Storage::Float32),
    (Processor::Mips, Storage::Int16),
    (Processor::Mips, Storage::Float32),
];

/// The frame at time 0 of a file whose first frame is `first`.
fn origin(first: u32) -> i64 {
    i64::from(first.min(1))
}

/// 500 frames at 50 Hz numbered from `first`: `HAND` rowing against a fixed `BASE` (a stroke
/// every 2 s; `HAND` missing in the file's 4th frame), two analog channels of two samples per
/// frame, and three Left Foot Strike events stored out of time order (at the file's frames
/// first + 300, first + 100, first + 200).
fn numbered(dir: &TempDir, first: u32) -> PathBuf {
    let mut m = C3d::new(RATE);
    m.first_frame = i64::from(first);
    let hand: Vec<Option<[f32; 3]>> = (0..FRAMES)
        .map(|f| {
            let t = f as f64 / f64::from(RATE);
            let x = 900.0 + 400.0 * (std::f64::consts::PI * t).cos();
            (f != 3).then_some([x as f32, 100.0, 800.0])
        })
        .collect();
    m.add_point("HAND", &hand);
    m.add_point("BASE", &vec![Some([0.0, 0.0, 600.0]); FRAMES]);
    for (k, p) in m.point_data.iter_mut().enumerate() {
        if p.is_valid() {
            *p = Point {
                residual: 0.5 + (k % 3) as f32,
                cameras: 0b11 << (k % 4),
                ..*p
            };
        }
    }
    m.set_parameter("POINT", "UNITS", Value::string("mm"));
    m.analog_labels = vec!["Fx1".into(), "Fz1".into()];
    m.analog_descriptions = vec![String::new(); 2];
    m.analog_samples_per_frame = 2;
    m.analog_scales = vec![1.0, 1.0];
    m.analog_offsets = vec![0, 0];
    m.analog_data = (0..FRAMES * 2)
        .flat_map(|i| [-6.094582 + i as f32 * 0.001, 700.0 - i as f32 * 0.25])
        .collect();
    let time = |frame: i64| ((frame - origin(first)) as f64 / f64::from(RATE)) as f32;
    m.events = [300, 100, 200]
        .into_iter()
        .map(|k| Event {
            label: "Foot Strike".into(),
            context: "Left".into(),
            description: String::new(),
            subject: String::new(),
            time_s: time(i64::from(first) + k),
        })
        .collect();
    let p = dir.path(&format!("from{first}.c3d"));
    let bytes = to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Float32)).expect("writes");
    std::fs::write(&p, bytes).expect("written");
    p
}

/// `info`, `params`, `export` and `crop` of each file: golden outputs.
#[test]
fn every_command_keeps_the_numbering_golden() {
    for first in [0u32, 10] {
        let dir = TempDir::new(&format!("numbering-{first}"));
        let file = numbered(&dir, first);
        let f = s(&file);
        let t = Some(&dir);
        let name = |case: &str| format!("numbered-{first}-{case}");
        golden(&name("info"), "txt", &["info", f], 0, t);
        golden(&name("info"), "json", &["info", f, "--json"], 0, t);
        golden(
            &name("params-frames"),
            "txt",
            &["params", f, "-p", "point:frames"],
            0,
            t,
        );
        golden_head(
            &name("export"),
            "csv",
            &["export", f, "--residuals"],
            0,
            t,
            6,
        );
        let (a, b) = (first.to_string(), (first + 1).to_string());
        let range = format!("{a}..{b}");
        golden(
            &name("export-analog"),
            "csv",
            &["export", f, "--analog", "--frames", &range],
            0,
            t,
        );
        golden(
            &name("export"),
            "jsonl",
            &["export", f, "--json", "--residuals", "--frames", &range],
            0,
            t,
        );
        let part = dir.path("part.c3d");
        let crop_range = format!("{first}..{}", first + 249);
        golden(
            &name("crop"),
            "txt",
            &["crop", f, "--frames", &crop_range, "-o", s(&part)],
            0,
            t,
        );
        golden(&name("crop-info"), "txt", &["info", s(&part)], 0, t);
    }
}

/// The time column starts at 0 s for a file numbered from 0 and runs to its duration; a file
/// numbered from 10 keeps the capture's clock (frame 1 at 0 s), as its events do.
#[test]
fn export_times_follow_the_clock() {
    for first in [0u32, 10] {
        let dir = TempDir::new(&format!("numbering-time-{first}"));
        let file = numbered(&dir, first);
        let o = run(&["export", s(&file)]);
        assert!(o.status.success());
        let text = String::from_utf8(o.stdout).expect("utf-8");
        let rows: Vec<(i64, f64)> = text
            .lines()
            .skip(1)
            .map(|l| {
                let mut cells = l.split(',');
                let frame = cells.next().and_then(|c| c.parse().ok()).expect("frame");
                let time = cells.next().and_then(|c| c.parse().ok()).expect("time");
                (frame, time)
            })
            .collect();
        assert_eq!(rows.len(), FRAMES);
        assert_eq!(rows[0].0, i64::from(first));
        for (frame, time) in &rows {
            let want = (frame - origin(first)) as f64 / f64::from(RATE);
            assert!(
                (time - want).abs() < 1e-12,
                "frame {frame}: {time} s, want {want}"
            );
        }
        if first == 0 {
            assert_eq!(rows[0].1, 0.0);
            let last = rows[FRAMES - 1].1;
            assert!((last - (FRAMES - 1) as f64 / f64::from(RATE)).abs() < 1e-12);
        }
        // The analog samples share the clock: sample k of frame f at (f − origin) × 2 + k.
        let o = run(&["export", s(&file), "--analog", "--channels", "Fz1"]);
        let text = String::from_utf8(o.stdout).expect("utf-8");
        let second: Vec<&str> = text
            .lines()
            .nth(2)
            .expect("a second sample")
            .split(',')
            .collect();
        assert_eq!(second[0], first.to_string());
        assert_eq!(second[1], "1");
        let want = ((i64::from(first) - origin(first)) * 2 + 1) as f64 / 100.0;
        assert_eq!(second[2].parse::<f64>().expect("time"), want);
    }
}

/// `info` lists the events in time order, with the frames they were stored at, in text and
/// JSON; the library's list is in time order too.
#[test]
fn events_are_listed_in_time_order() {
    for first in [0u32, 10] {
        let dir = TempDir::new(&format!("numbering-events-{first}"));
        let file = numbered(&dir, first);
        let info = run_json(&["info", s(&file), "--json"]);
        // The writer also fills the header's event slots from the EVENT group, so each event
        // is listed twice, the header's first.
        let listed: Vec<(i64, &str)> = info["events"]
            .as_array()
            .expect("events")
            .iter()
            .map(|e| {
                (
                    e["frame"].as_i64().expect("frame"),
                    e["source"].as_str().expect("source"),
                )
            })
            .collect();
        let f = i64::from(first);
        let want: Vec<(i64, &str)> = [f + 100, f + 200, f + 300]
            .into_iter()
            .flat_map(|k| [(k, "header"), (k, "parameters")])
            .collect();
        assert_eq!(listed, want);
        let data = std::fs::read(&file).expect("read");
        let lib = C3dFile::parse(&data).expect("parses");
        let times: Vec<f64> = lib.events().iter().map(|e| e.time_s).collect();
        assert!(times.windows(2).all(|w| w[0] <= w[1]), "{times:?}");
    }
}

/// `convert` to each of the six encodings keeps the first frame, the frame count and the
/// event frames; `crop` keeps the numbering it is given.
#[test]
fn convert_in_every_encoding_keeps_the_numbering() {
    for first in [0u32, 10] {
        let dir = TempDir::new(&format!("numbering-convert-{first}"));
        let file = numbered(&dir, first);
        let source = std::fs::read(&file).expect("read");
        let source = C3dFile::parse(&source).expect("parses");
        let event_frames = |f: &C3dFile<'_>| f.events().iter().map(|e| e.frame).collect::<Vec<_>>();
        for (processor, storage) in ENCODINGS {
            let out = dir.path(&format!("{processor}-{storage}.c3d"));
            let o = run(&[
                "convert",
                s(&file),
                "--processor",
                &processor.to_string().to_lowercase(),
                "--storage",
                &storage.to_string().to_lowercase(),
                "-o",
                s(&out),
            ]);
            let what = format!("from {first}, {processor} {storage}");
            assert!(
                o.status.success(),
                "{what}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            // The one note is what was written; no warning.
            let note = String::from_utf8_lossy(&o.stderr);
            assert!(!note.contains("warning"), "{what}: {note}");
            let bytes = std::fs::read(&out).expect("written");
            let back = C3dFile::parse(&bytes).expect("parses");
            assert_eq!(
                (back.processor(), back.storage()),
                (processor, storage),
                "{what}"
            );
            assert!(back.warnings().is_empty(), "{what}: {:?}", back.warnings());
            assert_eq!(back.first_frame(), i64::from(first), "{what}");
            assert_eq!(back.frame_count(), FRAMES, "{what}");
            assert_eq!(
                back.header().first_frame,
                first as u16,
                "{what}: header word 4"
            );
            assert_eq!(event_frames(&back), event_frames(&source), "{what}: events");
            assert_eq!(back.clock(), source.clock(), "{what}");
        }
    }
}

/// `cut --json` of the file numbered from `first`, without phase files.
fn cut_json(first: u32) -> serde_json::Value {
    let dir = TempDir::new(&format!("numbering-cut-{first}"));
    let file = numbered(&dir, first);
    run_json(&[
        "cut",
        s(&file),
        "-m",
        "HAND",
        "-r",
        "BASE",
        "--no-files",
        "--json",
    ])
}

/// `cut` numbers its phases as the file does: the same signal numbered from 0 and from 10
/// gives the same phases, 10 frames apart.
#[test]
fn cut_reports_frames_as_numbered() {
    let phases = |first: u32| -> Vec<(i64, i64)> {
        let report = cut_json(first);
        report["phases"]
            .as_array()
            .expect("phases")
            .iter()
            .map(|p| {
                (
                    p["start_frame"].as_i64().expect("start"),
                    p["end_frame"].as_i64().expect("end"),
                )
            })
            .collect()
    };
    let (zero, ten) = (phases(0), phases(10));
    assert!(zero.len() >= 4, "{zero:?}");
    // Its times are on the clock export and the events use: (frame − origin) / rate, for the
    // boundaries and for every phase's start and end.
    for first in [0u32, 10] {
        let report = cut_json(first);
        let clock = |frame: i64| (frame - origin(first)) as f64 / f64::from(RATE);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
        let boundaries = report["boundaries"].as_array().expect("boundaries");
        assert!(boundaries.len() >= 5, "{boundaries:?}");
        for b in boundaries {
            let frame = b["frame"].as_i64().expect("frame");
            assert!(
                close(b["time_s"].as_f64().expect("time"), clock(frame)),
                "{b}"
            );
        }
        for p in report["phases"].as_array().expect("phases") {
            for (frame, time) in [("start_frame", "start_time_s"), ("end_frame", "end_time_s")] {
                let frame = p[frame].as_i64().expect("frame");
                assert!(close(p[time].as_f64().expect("time"), clock(frame)), "{p}");
            }
        }
    }
    assert!(zero[0].0 >= 0 && zero.last().expect("a phase").1 < FRAMES as i64);
    let shifted: Vec<(i64, i64)> = zero.iter().map(|&(a, b)| (a + 10, b + 10)).collect();
    assert_eq!(ten, shifted);
}

/// `params --param GROUP:NAME` prints the whole value, and `-g GROUP:NAME` means the same.
#[test]
fn one_parameter_in_full() {
    let dir = TempDir::new("numbering-param");
    let mut m = C3d::new(50.0);
    let labels: Vec<String> = (0..60).map(|k| format!("MARKER{k:02}")).collect();
    for l in &labels {
        m.add_point(l, &[Some([1.0, 2.0, 3.0])]);
    }
    let p = dir.path("wide.c3d");
    let bytes = to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Float32)).expect("writes");
    std::fs::write(&p, bytes).expect("written");
    let t = Some(&dir);
    let o = golden(
        "param-labels",
        "txt",
        &["params", s(&p), "--param", "POINT:LABELS"],
        0,
        t,
    );
    let text = String::from_utf8(o.stdout.clone()).expect("utf-8");
    assert!(
        text.contains("\"MARKER59\"") && !text.contains('…'),
        "{text}"
    );
    let g = run(&["params", s(&p), "-g", "point:labels"]);
    assert_eq!(g.stdout, o.stdout, "-g GROUP:NAME is --param");
    golden(
        "param-labels",
        "json",
        &["params", s(&p), "--param", "POINT:LABELS", "--json"],
        0,
        t,
    );
    let whole = run(&["params", s(&p), "-g", "POINT"]);
    assert!(
        String::from_utf8_lossy(&whole.stdout).contains('…'),
        "the group listing still cuts"
    );
    golden(
        "param-unknown",
        "txt",
        &["params", s(&p), "--param", "POINT:LABEL"],
        2,
        t,
    );
}

/// An unknown marker or channel gets one short line: the closest names, the count, and how to
/// list them all.
#[test]
fn unknown_names_get_the_closest() {
    let dir = TempDir::new("numbering-names");
    let mut m = C3d::new(50.0);
    for k in 0..300 {
        m.add_point(&format!("M{k:03}"), &[Some([1.0, 2.0, 3.0])]);
    }
    m.analog_labels = (1..=3)
        .flat_map(|k| {
            [
                format!("Force.Fx{k}"),
                format!("Force.Fy{k}"),
                format!("Force.Fz{k}"),
            ]
        })
        .chain(["Moment.Mz1".to_string(), "EMG1".into()])
        .collect();
    m.analog_descriptions = vec![String::new(); m.analog_labels.len()];
    m.analog_scales = vec![1.0; m.analog_labels.len()];
    m.analog_offsets = vec![0; m.analog_labels.len()];
    m.analog_data = vec![0.0; m.analog_labels.len()];
    let p = dir.path("many.c3d");
    let bytes = to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Float32)).expect("writes");
    std::fs::write(&p, bytes).expect("written");
    let f = s(&p);
    let t = Some(&dir);
    golden("unknown-marker", "txt", &["export", f, "-m", "M30"], 2, t);
    golden(
        "unknown-channel",
        "txt",
        &["export", f, "--analog", "--channels", "Force.Fz4"],
        2,
        t,
    );
    golden(
        "unknown-analog-marker",
        "txt",
        &["export", f, "--analog", "-m", "Force.Fz1"],
        2,
        t,
    );
    golden(
        "unknown-cut-marker",
        "txt",
        &["cut", f, "-m", "m0001", "-r", "M001", "--no-files"],
        2,
        t,
    );
    let ok = golden(
        "export-channels",
        "csv",
        &["export", f, "--analog", "--channels", "force.fz2,EMG1"],
        0,
        t,
    );
    assert_eq!(
        String::from_utf8_lossy(&ok.stdout).lines().next(),
        Some("frame,sample,time,Force.Fz2,EMG1")
    );
    for o in ["unknown-marker", "unknown-channel"] {
        let text = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join(format!("tests/golden/{o}.stderr.txt")),
        )
        .unwrap_or_default();
        assert_eq!(text.lines().count(), 1, "{o}: one line: {text}");
        assert!(text.len() < 300, "{o}: short: {text}");
    }
}

/// A float channel converted to int16 keeps its fractions: Fx1 = −6.094582 is no longer −6,
/// and the result reads back without a warning.
#[test]
fn int16_conversion_keeps_fractional_analog_values() {
    let dir = TempDir::new("numbering-int16");
    let file = numbered(&dir, 0);
    let out = dir.path("int16.c3d");
    let o = run(&["convert", s(&file), "--storage", "int16", "-o", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(&out).expect("written");
    let back = C3dFile::parse(&bytes).expect("parses");
    assert!(back.warnings().is_empty(), "{:?}", back.warnings());
    // Fractional signed samples get an OFFSET of 0 (read alike by every reader).
    let offsets = back
        .parameters()
        .get("ANALOG", "OFFSET")
        .and_then(|p| p.i16s());
    assert_eq!(offsets, Some(vec![0, 0]));
    let first = back.frame(0).expect("a frame");
    let mut values = vec![0.0; 4];
    first.analog_into(&mut values);
    // Fx1 spans −6.09 … −5.09 (with 0: a range of 6.09), Fz1 450 … 700.
    let (fx_step, fz_step) = (6.094582 / 65532.0, 700.0 / 65532.0);
    assert!((values[0] - -6.094582).abs() <= fx_step, "{}", values[0]);
    assert!((values[1] - 700.0).abs() <= fz_step, "{}", values[1]);
    // The points: the largest coordinate is 1300 mm, so the step is 1300 / 32766.
    let p = first.point(0).and_then(|p| p.position()).expect("HAND");
    assert!((p[0] - 1300.0).abs() <= 1300.0 / 32766.0, "{}", p[0]);
}
