//! Reading speed of the `c3d` crate on real corpus files, in bytes per second.
//!
//! Throughput counts the bytes each benchmark decodes, so files with different point/analog
//! mixes compare fairly:
//!
//! - `parse_header_params`: [`C3dFile::parse`] (header, parameter section, layout); the bytes
//!   before the data section.
//! - `decode_points`: every frame's points into one reused buffer; the point bytes of all
//!   frames.
//! - `decode_analog`: every frame's analog samples, scaled, into one reused buffer; the analog
//!   bytes of all frames.
//! - `trajectory`: marker 0 across all frames into a reused vector; that marker's bytes in all
//!   frames (the rest of each frame is skipped, not read).
//!
//! - `decode_points_encodings`: one synthetic recording (80 markers, 2,000 frames, a few
//!   invalid points) written in each processor × storage by our writer, every frame's points
//!   decoded as in `decode_points`: the same work in every encoding, so DEC and MIPS compare
//!   with Intel directly.
//!
//! The files are read from `$C3D_CORPUS` (default `../shared/c3d-corpus` beside the checkout)
//! into memory first, so the numbers are decoding, not disk or page faults. Each input is
//! decoded and checked against known values once before it is timed.

use std::path::PathBuf;

use c3d::{C3d, C3dFile, Point, Processor, Storage, WriteOptions};
use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

/// A corpus file and what it is known to hold.
struct Input {
    name: &'static str,
    processor: Processor,
    storage: Storage,
    frames: usize,
    points: usize,
    channels: usize,
    /// Marker 0 in the first frame.
    first_point: [f32; 3],
    /// Analog channel 2, sample 0 of the first frame, scaled.
    first_analog: f64,
}

const INPUTS: &[Input] = &[
    // Big Intel float32: 124 markers, 24 channels × 10 samples.
    Input {
        name: "gaitalytics-treadmill_events.c3d",
        processor: Processor::Intel,
        storage: Storage::Float32,
        frames: 1206,
        points: 124,
        channels: 24,
        first_point: [127.203255, -150.70473, 975.47906],
        first_analog: -549.03925,
    },
    // DEC int16: 86 markers, 36 channels × 20 samples.
    Input {
        name: "c3dorg-s09-PlugInC3D.c3d",
        processor: Processor::Dec,
        storage: Storage::Int16,
        frames: 281,
        points: 86,
        channels: 36,
        first_point: [-1060.8224, 109.11702, 568.29767],
        first_analog: -1.477,
    },
    // MIPS (big-endian) float32.
    Input {
        name: "c3dorg-s01-Eb015sr.c3d",
        processor: Processor::Mips,
        storage: Storage::Float32,
        frames: 450,
        points: 26,
        channels: 16,
        first_point: [248.58334, 226.83334, 37.416668],
        first_analog: -20.832,
    },
    // Analog-heavy: 128 unsigned channels, 10 markers.
    Input {
        name: "c3dorg-s17-128analogchannels.c3d",
        processor: Processor::Intel,
        storage: Storage::Float32,
        frames: 4038,
        points: 10,
        channels: 128,
        first_point: [-2413.9102, -1435.8018, 34.611332],
        first_analog: -0.00820343,
    },
];

fn corpus_dir() -> PathBuf {
    std::env::var_os("C3D_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/c3d-corpus"))
}

/// Bytes of one point in one frame (four words).
fn point_bytes(f: &C3dFile<'_>) -> usize {
    4 * f.storage().word_size()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1.0)
}

/// Loads every input and checks that the reader decodes it as known.
fn load() -> Vec<(&'static Input, Vec<u8>)> {
    let dir = corpus_dir();
    INPUTS
        .iter()
        .map(|input| {
            let path = dir.join(input.name);
            let bytes = std::fs::read(&path).unwrap_or_else(|e| {
                panic!(
                    "{}: {e} (set C3D_CORPUS to the corpus folder)",
                    path.display()
                )
            });
            check(input, &bytes);
            (input, bytes)
        })
        .collect()
}

fn check(input: &Input, bytes: &[u8]) {
    let name = input.name;
    let f = C3dFile::parse(bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(f.processor(), input.processor, "{name}");
    assert_eq!(f.storage(), input.storage, "{name}");
    assert_eq!(f.frame_count(), input.frames, "{name}");
    assert_eq!(f.point_info().count, input.points, "{name}");
    assert_eq!(f.analog_info().channels, input.channels, "{name}");

    let (frames, valid) = decode_points(&f, &mut vec![Point::default(); input.points]);
    assert_eq!(frames, input.frames, "{name}: frames decoded");
    assert!(valid > 0, "{name}: no valid point");
    let first = f
        .frame(0)
        .and_then(|fr| fr.point(0))
        .and_then(|p| p.position());
    assert_eq!(
        first,
        Some(input.first_point),
        "{name}: marker 0, first frame"
    );

    let per_frame = input.channels * f.analog_info().samples_per_frame;
    // The throughputs below split each frame into its point and analog bytes.
    assert_eq!(
        f.layout().frame_size,
        (input.points * point_bytes(&f)) + per_frame * f.storage().word_size(),
        "{name}: frame size"
    );
    let (values, _) = decode_analog(&f, &mut vec![0.0; per_frame]);
    assert_eq!(
        values,
        input.frames * per_frame,
        "{name}: analog values decoded"
    );
    let a = f
        .frame(0)
        .and_then(|fr| fr.analog(0, 2))
        .expect("analog value");
    assert!(
        close(f64::from(a as f32), input.first_analog),
        "{name}: analog channel 2 is {a}, expected {}",
        input.first_analog
    );

    let mut t = Vec::new();
    f.trajectory_into(0, &mut t);
    assert_eq!(t.len(), input.frames, "{name}: trajectory length");
    assert_eq!(t[0], Some(input.first_point), "{name}: trajectory start");
    for (i, p) in t.iter().enumerate().step_by(97) {
        let q = f
            .frame(i)
            .and_then(|fr| fr.point(0))
            .and_then(|p| p.position());
        assert_eq!(*p, q, "{name}: trajectory vs frame {i}");
    }
}

const SYN_MARKERS: usize = 80;
const SYN_FRAMES: usize = 2000;

/// A recording every encoding can hold: markers moving within ±2 m, 0.1 mm steps for int16,
/// one invalid point in every tenth frame.
fn synthetic() -> C3d {
    let mut m = C3d::new(100.0);
    m.frame_count = SYN_FRAMES;
    m.point_scale = 0.1;
    m.point_labels = (0..SYN_MARKERS).map(|k| format!("M{k:02}")).collect();
    m.point_descriptions = vec![String::new(); SYN_MARKERS];
    for i in 0..SYN_FRAMES {
        for k in 0..SYN_MARKERS {
            let t = i as f32 * 0.01 + k as f32;
            m.point_data.push(if k == 5 && i % 10 == 0 {
                Point {
                    residual: -1.0,
                    ..Point::default()
                }
            } else {
                Point {
                    x: (1500.0 * t.sin() * 10.0).round() / 10.0,
                    y: (900.0 * t.cos() * 10.0).round() / 10.0,
                    z: ((800.0 + 100.0 * (2.0 * t).sin()) * 10.0).round() / 10.0,
                    residual: 0.1 * (1 + (i + k) % 7) as f32,
                    cameras: 0b0011_0111,
                }
            });
        }
    }
    m
}

/// Decodes every frame's points; returns the frames decoded and the valid points seen.
fn decode_points(f: &C3dFile<'_>, buf: &mut [Point]) -> (usize, usize) {
    let mut frames = 0;
    let mut valid = 0;
    for frame in f.frames() {
        let n = frame.points_into(buf);
        valid += buf[..n].iter().filter(|p| p.is_valid()).count();
        frames += 1;
    }
    (frames, valid)
}

/// Decodes every frame's analog samples; returns the values decoded and their sum.
fn decode_analog(f: &C3dFile<'_>, buf: &mut [f64]) -> (usize, f64) {
    let mut n = 0;
    let mut sum = 0.0;
    for frame in f.frames() {
        let k = frame.analog_into(buf);
        sum += buf[..k].iter().sum::<f64>();
        n += k;
    }
    (n, sum)
}

fn benches(c: &mut Criterion) {
    let inputs = load();

    let mut g = c.benchmark_group("parse_header_params");
    g.sample_size(20);
    for (input, bytes) in &inputs {
        let header_and_params = C3dFile::parse(bytes).expect("parses").layout().data_offset;
        g.throughput(Throughput::Bytes(header_and_params as u64));
        g.bench_with_input(
            BenchmarkId::from_parameter(input.name),
            bytes,
            |b, bytes| b.iter(|| C3dFile::parse(black_box(bytes)).expect("parses")),
        );
    }
    g.finish();

    let parsed: Vec<(&Input, C3dFile<'_>)> = inputs
        .iter()
        .map(|(input, bytes)| (*input, C3dFile::parse(bytes).expect("parses")))
        .collect();

    let mut g = c.benchmark_group("decode_points");
    g.sample_size(20);
    for (input, f) in &parsed {
        let bytes = f.frame_count() * f.point_info().count * point_bytes(f);
        g.throughput(Throughput::Bytes(bytes as u64));
        let mut buf = vec![Point::default(); f.point_info().count];
        g.bench_function(BenchmarkId::from_parameter(input.name), |b| {
            b.iter(|| decode_points(black_box(f), black_box(&mut buf)))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("decode_analog");
    g.sample_size(20);
    for (input, f) in &parsed {
        let a = f.analog_info();
        let bytes = f.frame_count() * a.channels * a.samples_per_frame * f.storage().word_size();
        g.throughput(Throughput::Bytes(bytes as u64));
        let mut buf = vec![0.0; f.analog_info().channels * f.analog_info().samples_per_frame];
        g.bench_function(BenchmarkId::from_parameter(input.name), |b| {
            b.iter(|| decode_analog(black_box(f), black_box(&mut buf)))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("decode_points_encodings");
    g.sample_size(20);
    let model = synthetic();
    for storage in [Storage::Int16, Storage::Float32] {
        for processor in Processor::ALL {
            let bytes = c3d::write::to_vec(&model, &WriteOptions::new(processor, storage))
                .expect("the synthetic model writes");
            let f = C3dFile::parse(&bytes).expect("parses");
            let mut buf = vec![Point::default(); f.point_info().count];
            let (frames, valid) = decode_points(&f, &mut buf);
            assert_eq!(
                (frames, valid),
                (SYN_FRAMES, SYN_FRAMES * SYN_MARKERS - SYN_FRAMES / 10)
            );
            let p = f
                .frame(7)
                .and_then(|fr| fr.point(3))
                .and_then(|p| p.position());
            let want = model.point_data[7 * SYN_MARKERS + 3];
            let tol = if storage == Storage::Int16 { 0.05 } else { 0.0 };
            let [x, y, z] = p.expect("valid point");
            assert!(
                (x - want.x).abs() <= tol && (y - want.y).abs() <= tol && (z - want.z).abs() <= tol
            );
            let n = f.frame_count() * f.point_info().count * point_bytes(&f);
            g.throughput(Throughput::Bytes(n as u64));
            let id = format!("{}-{}", processor.name(), storage.name());
            g.bench_function(BenchmarkId::from_parameter(id), |b| {
                b.iter(|| decode_points(black_box(&f), black_box(&mut buf)))
            });
        }
    }
    g.finish();

    let mut g = c.benchmark_group("trajectory");
    g.sample_size(20);
    for (input, f) in &parsed {
        g.throughput(Throughput::Bytes((f.frame_count() * point_bytes(f)) as u64));
        let mut out = Vec::with_capacity(f.frame_count());
        g.bench_function(BenchmarkId::from_parameter(input.name), |b| {
            b.iter(|| {
                f.trajectory_into(black_box(0), &mut out);
                black_box(out.len())
            })
        });
    }
    g.finish();
}

criterion_group!(read, benches);
criterion_main!(read);
