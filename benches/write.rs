//! Writing speed of the `c3d` crate, in bytes written per second.
//!
//! - `write_model`: an owned model (a large synthetic capture: 60 markers × 6000 frames,
//!   16 analog channels × 10 samples) serialised in each of the six encodings.
//! - `crop`: the byte-preserving [`Editor`] keeping the middle half of the frames, and an
//!   unchanged rewrite (the whole file copied through the editor).
//! - `from_file`: copying a parsed file into an owned model (all points and raw analog).
//!
//! Inputs are made in memory by the crate's own writer; each is checked once before timing.

use c3d::write::{to_vec, WriteOptions};
use c3d::{C3d, C3dFile, Editor, Point, Processor, Storage};
use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

fn capture() -> C3d {
    let (frames, markers, channels, spf) = (6000, 60, 16, 10);
    let mut m = C3d::new(200.0);
    m.frame_count = frames;
    m.point_labels = (0..markers).map(|j| format!("M{j:02}")).collect();
    m.point_descriptions = vec![String::new(); markers];
    m.point_data = (0..frames * markers)
        .map(|i| {
            let (f, j) = ((i / markers) as f32, (i % markers) as f32);
            if (i * 7919) % 53 == 0 {
                Point {
                    residual: -1.0,
                    ..Point::default()
                }
            } else {
                Point {
                    x: 1000.0 * (f * 0.01 + j).sin(),
                    y: 500.0 + j,
                    z: 900.0 * (f * 0.013).cos(),
                    residual: 0.5,
                    cameras: 0x3f,
                }
            }
        })
        .collect();
    m.analog_labels = (0..channels).map(|c| format!("A{c}")).collect();
    m.analog_descriptions = vec![String::new(); channels];
    m.analog_samples_per_frame = spf;
    m.analog_scales = vec![0.01; channels];
    m.analog_offsets = vec![0; channels];
    m.analog_data = (0..frames * spf * channels)
        .map(|i| ((i * 31) % 20000) as f32 - 10000.0)
        .collect();
    m
}

// The six encodings, as the round-trip tests list them.
#[path = "../crates/c3d/tests/in_memory/convert.rs"]
#[allow(dead_code)] // the tests' comparison helper is not used here
mod convert;
use convert::ENCODINGS;

fn write_model(c: &mut Criterion) {
    let model = capture();
    let mut group = c.benchmark_group("write_model");
    group.sample_size(10);
    for (p, s) in ENCODINGS {
        let opts = WriteOptions::new(p, s);
        let bytes = to_vec(&model, &opts).expect("writes");
        let f = C3dFile::parse(&bytes).expect("parses");
        assert_eq!((f.processor(), f.storage(), f.frame_count()), (p, s, 6000));
        group.throughput(Throughput::Bytes(bytes.len() as u64));
        group.bench_with_input(
            BenchmarkId::from_parameter(format!("{p}-{s}")),
            &opts,
            |b, opts| b.iter(|| to_vec(black_box(&model), opts).expect("writes")),
        );
    }
    group.finish();
}

fn crop(c: &mut Criterion) {
    let bytes = to_vec(
        &capture(),
        &WriteOptions::new(Processor::Intel, Storage::Float32),
    )
    .expect("writes");
    let file = C3dFile::parse(&bytes).expect("parses");
    let mut group = c.benchmark_group("crop");
    group.sample_size(20);
    let mut half = Editor::new(&file);
    half.crop(1501..=4500).expect("range");
    let out = half.to_vec().expect("crops");
    assert_eq!(C3dFile::parse(&out).expect("parses").frame_count(), 3000);
    group.throughput(Throughput::Bytes(out.len() as u64));
    group.bench_function("middle_half", |b| {
        b.iter(|| black_box(&half).to_vec().expect("crops"))
    });
    let same = Editor::new(&file);
    assert!(same.to_vec().expect("writes") == bytes);
    group.throughput(Throughput::Bytes(bytes.len() as u64));
    group.bench_function("unchanged", |b| {
        b.iter(|| black_box(&same).to_vec().expect("writes"))
    });
    group.finish();
}

fn from_file(c: &mut Criterion) {
    let bytes = to_vec(
        &capture(),
        &WriteOptions::new(Processor::Dec, Storage::Int16),
    )
    .expect("writes");
    let file = C3dFile::parse(&bytes).expect("parses");
    assert_eq!(C3d::from_file(&file).point_data.len(), 6000 * 60);
    let mut group = c.benchmark_group("from_file");
    group.sample_size(10);
    group.throughput(Throughput::Bytes(bytes.len() as u64));
    group.bench_function("dec-int16", |b| b.iter(|| C3d::from_file(black_box(&file))));
    group.finish();
}

criterion_group!(benches, write_model, crop, from_file);
criterion_main!(benches);
