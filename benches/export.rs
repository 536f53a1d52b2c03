//! Number formatting for `c3dcut export`, in CSV bytes made per second.
//!
//! The export formats every coordinate of every frame; this bench formats the decoded points
//! of a 2,000-frame slice of the benchmark trial (`examples/make_trial.rs`, 90 markers) into
//! one reused buffer, one CSV row per frame, two ways:
//!
//! - `format_points/zmij`: the shortest round-trip formatter `export` uses (trailing `.0`
//!   trimmed, as it prints integers);
//! - `format_points/core_fmt`: `write!(buf, "{}", v)`, what it used before.
//!
//! Both make the same numbers (the same `f32` parsed back, checked once before timing). The
//! whole command, decoding and writing included, is timed by `benches/compare.sh`.

use std::io::Write;

use c3d::{C3dFile, Point, Processor, Storage, WriteOptions};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

#[path = "../examples/make_trial.rs"]
mod make_trial;

fn rows_zmij(points: &[Point], markers: usize, out: &mut Vec<u8>) {
    let mut f = zmij::Buffer::new();
    out.clear();
    for frame in points.chunks_exact(markers) {
        for (k, p) in frame.iter().enumerate() {
            for (i, v) in [p.x, p.y, p.z].into_iter().enumerate() {
                if k + i > 0 {
                    out.push(b',');
                }
                let s = f.format(v);
                out.extend_from_slice(s.strip_suffix(".0").unwrap_or(s).as_bytes());
            }
        }
        out.push(b'\n');
    }
}

fn rows_fmt(points: &[Point], markers: usize, out: &mut Vec<u8>) {
    out.clear();
    for frame in points.chunks_exact(markers) {
        for (k, p) in frame.iter().enumerate() {
            for (i, v) in [p.x, p.y, p.z].into_iter().enumerate() {
                if k + i > 0 {
                    out.push(b',');
                }
                write!(out, "{v}").expect("to a vector");
            }
        }
        out.push(b'\n');
    }
}

fn benches(c: &mut Criterion) {
    let bytes = c3d::write::to_vec(
        &make_trial::trial(2000),
        &WriteOptions::new(Processor::Intel, Storage::Float32),
    )
    .expect("the trial writes");
    let file = C3dFile::parse(&bytes).expect("parses");
    let markers = file.point_info().count;
    let mut points = Vec::with_capacity(file.frame_count() * markers);
    let mut buf = vec![Point::default(); markers];
    for frame in file.frames() {
        let n = frame.points_into(&mut buf);
        points.extend_from_slice(&buf[..n]);
    }
    let (mut a, mut b) = (Vec::new(), Vec::new());
    rows_zmij(&points, markers, &mut a);
    rows_fmt(&points, markers, &mut b);
    let parse = |v: &[u8]| -> Vec<f32> {
        std::str::from_utf8(v)
            .expect("utf-8")
            .split([',', '\n'])
            .filter(|s| !s.is_empty())
            .map(|s| s.parse().expect("a number"))
            .collect()
    };
    let (pa, pb) = (parse(&a), parse(&b));
    assert_eq!(pa.len(), points.len() * 3);
    assert!(pa == pb, "both formatters print the same f32 values");

    let mut g = c.benchmark_group("format_points");
    g.sample_size(20);
    g.throughput(Throughput::Bytes(a.len() as u64));
    g.bench_function("zmij", |bn| {
        bn.iter(|| rows_zmij(black_box(&points), markers, &mut a))
    });
    g.bench_function("core_fmt", |bn| {
        bn.iter(|| rows_fmt(black_box(&points), markers, &mut b))
    });
    g.finish();
}

criterion_group!(export, benches);
criterion_main!(export);
