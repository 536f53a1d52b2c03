//! Writes synthetic C3D files with the project's writer, for the interoperability check under
//! `tests/interop/` (which reads them with ezc3d and py-c3d).
//!
//! ```text
//! cargo run --example interop_files -- OUT_DIR
//! ```
//!
//! Writes into OUT_DIR:
//! - `long-70000.c3d`: 70000 frames (past the 16-bit header count), 2 points, 1 analog channel,
//!   Intel float32, long frame counts written the default (`LongFrames::Compatible`) way;
//! - `long-70000-{trial-only,long-frames-only,float-frames}.c3d`: the same model with the
//!   other three long-frame styles (the first in int16);
//! - `labels2-300.c3d`: 300 points and 300 analog channels, 20 frames, so that POINT:LABELS
//!   and ANALOG:LABELS continue in LABELS2;
//! - `small-{intel,dec,mips}-{int16,float32}.c3d`: one small model (first frame 10, gaps,
//!   4 analog channels × 4 samples per frame with offsets, scales and GEN_SCALE, events) in all
//!   six encodings;
//! - `rate-200.3x13-{intel-float32,dec-int16}.c3d`: 200.3 Hz with 13 analog samples per
//!   frame, a rate whose product is no float32 multiple of it;
//! - `points-only-{intel,dec,mips}-{int16,float32}.c3d`: the small model without analog
//!   channels (but with 4 samples per frame in the model) in all six encodings;
//! - `expected.json`: for each file (and for `long-70000-crop.c3d`, the crop to frames
//!   1000..69000 that the test script makes with `c3dcut crop`), what a reader must find: frame
//!   count, first frame, labels, and sampled point and analog values taken from the model, not
//!   read back.

use std::collections::BTreeMap;
use std::path::Path;

use c3d::write::LongFrames;
use c3d::{C3d, Processor, Storage, WriteOptions};
use serde_json::{json, Value};

fn main() {
    let out = std::env::args_os()
        .nth(1)
        .expect("usage: interop_files OUT_DIR");
    let out = Path::new(&out);
    std::fs::create_dir_all(out).expect("create OUT_DIR");
    let mut manifest = Vec::new();

    // (a) More than 65535 frames.
    let long = long_model();
    write(
        out,
        "long-70000.c3d",
        &long,
        Processor::Intel,
        Storage::Float32,
        &[0, 1, 65534, 65535, 65536, 69999],
        &mut manifest,
    );
    // The other ways to record more than 65535 frames.
    for (style, name, storage) in [
        (
            LongFrames::TrialOnly,
            "long-70000-trial-only.c3d",
            Storage::Int16,
        ),
        (
            LongFrames::LongFramesOnly,
            "long-70000-long-frames-only.c3d",
            Storage::Float32,
        ),
        (
            LongFrames::FloatFrames,
            "long-70000-float-frames.c3d",
            Storage::Float32,
        ),
    ] {
        let options = WriteOptions {
            processor: Processor::Intel,
            storage,
            long_frames: style,
        };
        write_with(out, name, &long, options, &[0, 65535, 69999], &mut manifest);
    }
    // The crop the script makes: frames 1000..69000 of the file (first frame 1).
    manifest.push(expected(
        "long-70000-crop.c3d",
        &long,
        Processor::Intel,
        Storage::Float32,
        999..69000,
        &[0, 1, 34000, 65534, 65535, 67999, 68000],
    ));

    // (b) LABELS2 for points and analog channels.
    write(
        out,
        "labels2-300.c3d",
        &labels2_model(),
        Processor::Intel,
        Storage::Float32,
        &[0, 7, 19],
        &mut manifest,
    );

    // (c) One model in all six encodings.
    let small = small_model();
    for p in Processor::ALL {
        for s in [Storage::Int16, Storage::Float32] {
            let name = format!("small-{}-{}.c3d", processor_name(p), storage_name(s));
            write(out, &name, &small, p, s, &[0, 3, 4, 25, 49], &mut manifest);
        }
    }

    // (d) A rate whose product with the samples per frame is not a float32 multiple of it:
    // 200.3 Hz × 13 (py-c3d divides ANALOG:RATE by POINT:RATE in float32 and wants 13).
    let odd = odd_rate_model();
    for (p, s) in [
        (Processor::Intel, Storage::Float32),
        (Processor::Dec, Storage::Int16),
    ] {
        let name = format!(
            "rate-200.3x13-{}-{}.c3d",
            processor_name(p),
            storage_name(s)
        );
        write(out, &name, &odd, p, s, &[0, 1, 20, 39], &mut manifest);
    }

    // (e) Points only: no analog channel, though the model claims samples per frame.
    let points = points_only_model();
    for p in Processor::ALL {
        for s in [Storage::Int16, Storage::Float32] {
            let name = format!("points-only-{}-{}.c3d", processor_name(p), storage_name(s));
            write(out, &name, &points, p, s, &[0, 3, 4, 25, 49], &mut manifest);
        }
    }

    // (f) No frames at all, numbered from 10.
    let mut empty = points_only_model();
    empty.point_data.clear();
    empty.frame_count = 0;
    empty.events.clear();
    write(
        out,
        "no-frames-first-10.c3d",
        &empty,
        Processor::Intel,
        Storage::Float32,
        &[],
        &mut manifest,
    );

    let text = serde_json::to_string_pretty(&json!({ "files": manifest })).expect("json");
    std::fs::write(out.join("expected.json"), text + "\n").expect("write expected.json");
    eprintln!(
        "interop_files: wrote {} files and expected.json to {}",
        manifest.len() - 1,
        out.display()
    );
}

/// 70000 frames at 100 Hz: a marker on a slow circle, a second one with a gap every 1000
/// frames, and one analog channel.
fn long_model() -> C3d {
    let frames = 70_000;
    let mut m = C3d::new(100.0);
    let a: Vec<Option<[f32; 3]>> = (0..frames)
        .map(|f| {
            let t = f as f32 * 0.01;
            Some([1000.0 * t.cos(), 1000.0 * t.sin(), 0.01 * f as f32])
        })
        .collect();
    let b: Vec<Option<[f32; 3]>> = (0..frames)
        .map(|f| (f % 1000 >= 10).then(|| [f as f32 * 0.001, -250.5, 900.25]))
        .collect();
    m.add_point("CIRC", &a);
    m.add_point("GAPS", &b);
    m.analog_labels = vec!["TRIG".into()];
    m.analog_descriptions = vec![String::new()];
    m.analog_samples_per_frame = 1;
    m.analog_scales = vec![0.5];
    m.analog_offsets = vec![0];
    m.analog_data = (0..frames).map(|f| (f % 2000) as f32 - 1000.0).collect();
    m
}

/// 300 points (P001..P300) and 300 analog channels (A001..A300), 20 frames.
fn labels2_model() -> C3d {
    let frames = 20;
    let n = 300;
    let mut m = C3d::new(50.0);
    for j in 0..n {
        let traj: Vec<Option<[f32; 3]>> = (0..frames)
            .map(|f| {
                ((f + j) % 17 != 0).then(|| {
                    [
                        j as f32 * 10.0 + f as f32,
                        -(j as f32) * 2.5,
                        f as f32 * 0.5 + 1.0,
                    ]
                })
            })
            .collect();
        m.add_point(&format!("P{:03}", j + 1), &traj);
    }
    m.analog_labels = (1..=n).map(|j| format!("A{j:03}")).collect();
    m.analog_descriptions = vec![String::new(); n];
    m.analog_samples_per_frame = 1;
    m.analog_scales = (0..n).map(|j| 0.25 * (1 + j % 4) as f32).collect();
    m.analog_offsets = (0..n).map(|j| (j % 3) as i32 * 10).collect();
    m.analog_data = (0..frames)
        .flat_map(|f| (0..n).map(move |j| (j as i32 * 7 - f as i32 * 13) as f32))
        .collect();
    m
}

/// The model written in all six encodings: first frame 10, 50 frames at 100 Hz, three points
/// (one with a gap, one starting late), four analog channels × 4 samples per frame, events.
fn small_model() -> C3d {
    let frames = 50;
    let mut m = C3d::new(100.0);
    m.first_frame = 10;
    let pt = |f: usize, k: f32| {
        let t = f as f32 * 0.02;
        [
            k * 100.0 + 250.0 * t.sin(),
            -k * 50.0 + 125.5 * t.cos(),
            900.0 + k * 3.25 - 40.0 * t,
        ]
    };
    let lfin: Vec<_> = (0..frames).map(|f| Some(pt(f, 1.0))).collect();
    let rfin: Vec<_> = (0..frames)
        .map(|f| (!(20..25).contains(&f)).then(|| pt(f, -2.0)))
        .collect();
    let head: Vec<_> = (0..frames).map(|f| (f >= 4).then(|| pt(f, 7.5))).collect();
    m.add_point("LFIN", &lfin);
    m.add_point("RFIN", &rfin);
    m.add_point("HEAD", &head);
    m.point_scale = 0.1;
    m.analog_labels = ["FX1", "FY1", "FZ1", "EMG1"].map(String::from).to_vec();
    m.analog_descriptions = vec![String::new(); 4];
    m.analog_samples_per_frame = 4;
    m.analog_scales = vec![0.5, 1.0, 0.01, 2.0];
    m.analog_offsets = vec![0, 100, 2048, 7];
    m.analog_gen_scale = 0.8;
    let spf = m.analog_samples_per_frame;
    m.analog_data = (0..frames * spf)
        .flat_map(|s| {
            let s = s as f32;
            [
                (s * 0.1).sin() * 1000.0,
                s * 3.0 - 200.0,
                2048.0 + (s * 0.05).cos() * 20000.0,
                (s % 50.0) - 25.0,
            ]
            .map(f32::round)
        })
        .collect();
    m.events = vec![
        c3d::model::Event {
            label: "Foot Strike".into(),
            context: "Left".into(),
            description: "heel".into(),
            subject: "synthetic".into(),
            time_s: 0.12,
        },
        c3d::model::Event {
            label: "Foot Off".into(),
            context: "Right".into(),
            description: "toe".into(),
            subject: "synthetic".into(),
            time_s: 0.4,
        },
    ];
    m
}

/// The small model at 200.3 Hz with 13 analog samples per frame, 40 frames.
fn odd_rate_model() -> C3d {
    let mut m = small_model();
    let frames = 40;
    let keep: Vec<_> = m.point_data[..frames * m.point_count()].to_vec();
    m.point_data = keep;
    m.frame_count = frames;
    m.point_rate = 200.3;
    m.analog_samples_per_frame = 13;
    m.analog_data = (0..frames * 13 * 4)
        .map(|i| ((i * 37) % 4001) as f32 - 2000.0)
        .collect();
    m
}

/// The small model without its analog channels; it still says 4 samples per frame.
fn points_only_model() -> C3d {
    let mut m = small_model();
    m.analog_labels.clear();
    m.analog_descriptions.clear();
    m.analog_scales.clear();
    m.analog_offsets.clear();
    m.analog_data.clear();
    m
}

fn processor_name(p: Processor) -> &'static str {
    match p {
        Processor::Intel => "intel",
        Processor::Dec => "dec",
        Processor::Mips => "mips",
    }
}

fn storage_name(s: Storage) -> &'static str {
    match s {
        Storage::Int16 => "int16",
        Storage::Float32 => "float32",
    }
}

/// Writes the model, checks that our own reader gets its frame count back, and adds its
/// expectations to the manifest.
fn write(
    out: &Path,
    name: &str,
    m: &C3d,
    p: Processor,
    s: Storage,
    sample: &[usize],
    manifest: &mut Vec<Value>,
) {
    write_with(out, name, m, WriteOptions::new(p, s), sample, manifest);
}

/// As [`write`], with every write option (the long-frame styles).
fn write_with(
    out: &Path,
    name: &str,
    m: &C3d,
    options: WriteOptions,
    sample: &[usize],
    manifest: &mut Vec<Value>,
) {
    let (p, s) = (options.processor, options.storage);
    let bytes = c3d::write::to_vec(m, &options).unwrap_or_else(|e| panic!("writing {name}: {e}"));
    let file = c3d::C3dFile::parse(&bytes).unwrap_or_else(|e| panic!("reading {name}: {e}"));
    assert_eq!(file.frame_count(), m.frame_count, "{name}: frame count");
    assert_eq!(file.first_frame(), m.first_frame, "{name}: first frame");
    std::fs::write(out.join(name), &bytes).unwrap_or_else(|e| panic!("writing {name}: {e}"));
    manifest.push(expected(name, m, p, s, 0..m.frame_count, sample));
}

/// What a reader must find in the file holding frames `range` (0-based indices into the
/// model) of the model; `sample` indexes frames of that file.
fn expected(
    name: &str,
    m: &C3d,
    p: Processor,
    s: Storage,
    range: std::ops::Range<usize>,
    sample: &[usize],
) -> Value {
    let mut points = BTreeMap::new();
    let mut analog = BTreeMap::new();
    let spf = m.analog_samples_per_frame;
    for &i in sample {
        let f = range.start + i;
        assert!(f < range.end, "{name}: sample {i} outside the file");
        let mut frame = serde_json::Map::new();
        for (j, label) in m.point_labels.iter().enumerate() {
            let pt = m.point(f, j).expect("point");
            let v = if pt.residual < 0.0 {
                Value::Null
            } else {
                json!([pt.x, pt.y, pt.z])
            };
            frame.insert(label.clone(), v);
        }
        points.insert(i.to_string(), Value::Object(frame));
        if m.analog_channels() > 0 {
            let mut ch = serde_json::Map::new();
            for (c, label) in m.analog_labels.iter().enumerate() {
                let v: Vec<f64> = (0..spf)
                    .map(|k| m.analog_value(f, k, c).expect("analog"))
                    .collect();
                ch.insert(label.clone(), json!(v));
            }
            analog.insert(i.to_string(), Value::Object(ch));
        }
    }
    json!({
        "file": name,
        "processor": processor_name(p),
        "storage": storage_name(s),
        "point_scale": m.point_scale,
        "first_frame": m.first_frame as usize + range.start,
        "frame_count": range.len(),
        "point_rate": m.point_rate,
        "analog_samples_per_frame": spf,
        "point_labels": m.point_labels,
        "analog_labels": m.analog_labels,
        "points_at": points,
        "analog_at": analog,
        "events": m.events.iter().map(|e| json!({"label": e.label, "context": e.context, "time_s": e.time_s})).collect::<Vec<_>>(),
    })
}
