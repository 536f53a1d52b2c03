//! `c3d::forces::compute` on a 6,500-frame slice of the benchmark trial with its two type-2
//! plates (`examples/make_trial.rs --plates`: 65,000 analog samples per plate), against the
//! analog decoding it starts from:
//!
//! - `forces/decode_analog`: every frame's analog samples, scaled (`Frame::analog_into`), the
//!   floor under any computation from the channels;
//! - `forces/compute`: both plates' force, moment, COP and free moment at every sample, with
//!   the default 5 % threshold;
//! - `forces/compute_window`: the same for 100 frames (the whole file is still read for the
//!   threshold's peak).
//!
//! The whole `export --forces` command, CSV included, is timed by `benches/compare.sh`.

use c3d::forces::{self, ForceOptions};
use c3d::{C3dFile, Processor, Storage, WriteOptions};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

#[path = "../examples/make_trial.rs"]
mod make_trial;

/// Frames in the slice.
const FRAMES: usize = 6500;

fn benches(c: &mut Criterion) {
    let mut model = make_trial::trial(FRAMES);
    make_trial::add_plates(&mut model);
    let bytes = c3d::write::to_vec(
        &model,
        &WriteOptions::new(Processor::Intel, Storage::Float32),
    )
    .expect("the trial writes");
    let file = C3dFile::parse(&bytes).expect("parses");
    let samples = file.frame_count() * file.analog_info().samples_per_frame;
    let all = forces::compute(&file, &ForceOptions::default()).expect("two good plates");
    assert_eq!((all.plates.len(), all.plates[0].force.len()), (2, samples));
    let mut group = c.benchmark_group("forces");
    group.throughput(Throughput::Elements(samples as u64));
    let mut values = vec![0.0; file.analog_info().channels * file.analog_info().samples_per_frame];
    group.bench_function("decode_analog", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for frame in file.frames() {
                frame.analog_into(&mut values);
                sum += values[1];
            }
            black_box(sum)
        })
    });
    group.bench_function("compute", |b| {
        b.iter(|| black_box(forces::compute(&file, &ForceOptions::default())))
    });
    let window = ForceOptions {
        frames: Some(1000..=1099),
        ..ForceOptions::default()
    };
    group.bench_function("compute_window", |b| {
        b.iter(|| black_box(forces::compute(&file, &window)))
    });
    group.finish();
}

criterion_group!(forces_benches, benches);
criterion_main!(forces_benches);
