//! Writing phase files, the part of `c3dcut cut` that is not segmentation, in bytes written per
//! second.
//!
//! A 6,500-frame slice of the benchmark trial (`examples/make_trial.rs`: 90 markers, 16 analog
//! channels × 10 samples, Intel float32, 13.5 MB) is written to `target/bench-cut/` and opened
//! as the CLI opens it (memory-mapped). Its 31 strokes are cut at the generator's catch frames:
//!
//! - `write_phases/write_to_file`: [`c3d::Editor::write_to_file`] into fresh files, what `cut`
//!   does (the header and parameters from a small buffer, the frames in one write from the
//!   map, no sync);
//! - `write_phases/to_vec_then_write`: the edit into a vector, then written out (the old way,
//!   without its sync per file);
//! - `signal/one_pass`: the two markers `cut` reads for its signal, across all frames, in one
//!   pass ([`c3d::C3dFile::trajectories`], what `cut` does);
//! - `signal/pass_per_marker`: the same with a [`c3d::C3dFile::trajectory_into`] per marker.
//!
//! Each phase file is checked once against `Editor::to_vec` before timing.

use std::path::PathBuf;

use c3d::{Editor, FileData, Processor, Storage, WriteOptions};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

#[path = "../examples/make_trial.rs"]
mod make_trial;

const FRAMES: usize = 6500;

fn dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/bench-cut");
    std::fs::create_dir_all(&d).expect("bench folder");
    d
}

/// Catch frames (file numbering, from 1) of the trial's strokes within `FRAMES`.
fn catches() -> Vec<u32> {
    (0..)
        .map(|k| 102.0 + 203.8 * f64::from(k))
        .take_while(|&c| c < FRAMES as f64)
        .map(|c| c.round() as u32 + 1)
        .collect()
}

fn benches(c: &mut Criterion) {
    let d = dir();
    let input = d.join("trial.c3d");
    let bytes = c3d::write::to_vec(
        &make_trial::trial(FRAMES),
        &WriteOptions::new(Processor::Intel, Storage::Float32),
    )
    .expect("the trial writes");
    std::fs::write(&input, &bytes).expect("write the input");
    let data = FileData::open(&input).expect("open");
    let file = data.parse().expect("parses");
    let catches = catches();
    let phases: Vec<(u32, u32)> = catches.windows(2).map(|w| (w[0], w[1])).collect();
    assert_eq!(phases.len(), 31);
    let edits: Vec<Editor<'_, '_>> = phases
        .iter()
        .map(|&(a, b)| {
            let mut e = Editor::new(&file);
            e.crop(i64::from(a)..=i64::from(b)).expect("range");
            e
        })
        .collect();
    let targets: Vec<PathBuf> = (1..=edits.len())
        .map(|k| d.join(format!("phase{k:02}.c3d")))
        .collect();
    let total: usize = edits.iter().map(|e| e.to_vec().expect("edit").len()).sum();

    let write_all = |direct: bool| {
        for (e, t) in edits.iter().zip(&targets) {
            let mut f = std::fs::File::create(t).expect("create");
            if direct {
                e.write_to_file(&mut f).expect("write");
            } else {
                let v = e.to_vec().expect("edit");
                std::io::Write::write_all(&mut f, &v).expect("write");
            }
        }
    };
    write_all(true);
    for (e, t) in edits.iter().zip(&targets) {
        assert!(std::fs::read(t).expect("read back") == e.to_vec().expect("edit"));
    }

    let mut g = c.benchmark_group("write_phases");
    g.sample_size(20);
    g.throughput(Throughput::Bytes(total as u64));
    g.bench_function("write_to_file", |b| b.iter(|| write_all(black_box(true))));
    g.bench_function("to_vec_then_write", |b| {
        b.iter(|| write_all(black_box(false)))
    });
    g.finish();

    let mut g = c.benchmark_group("signal");
    g.sample_size(20);
    g.throughput(Throughput::Bytes(bytes.len() as u64));
    let (m, r) = (
        file.point_index("HAND").expect("HAND"),
        file.point_index("POST").expect("POST"),
    );
    let (mut a, mut b2) = (Vec::new(), Vec::new());
    g.bench_function("one_pass", |b| {
        b.iter(|| black_box(file.trajectories(black_box(&[m, r]))))
    });
    g.bench_function("pass_per_marker", |b| {
        b.iter(|| {
            file.trajectory_into(black_box(m), &mut a);
            file.trajectory_into(black_box(r), &mut b2);
            black_box(a.len() + b2.len())
        })
    });
    g.finish();
}

criterion_group!(cut, benches);
criterion_main!(cut);
