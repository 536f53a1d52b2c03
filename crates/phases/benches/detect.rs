//! Detection on one hour of a 200 Hz signal (720 000 samples).

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use motion_phases::{detect, Config, RobustOptions};

/// A rowing-like distance signal: strokes of about 2.3 s (the period drifts
/// slowly), noise, a short gap every minute.
fn hour_at_200_hz() -> Vec<f64> {
    let rate = 200.0;
    let n = 3600 * 200;
    let mut state = 0x1234_5678_9abc_def0u64;
    let mut phase = 0.0f64;
    (0..n)
        .map(|i| {
            let t = i as f64 / rate;
            let period = 2.3 + 0.2 * (t / 600.0).sin();
            phase += 1.0 / (period * rate);
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let noise = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            if i % 12_000 < 8 {
                f64::NAN
            } else {
                900.0 - 550.0 * (2.0 * std::f64::consts::PI * phase).cos() + 20.0 * noise
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let d = hour_at_200_hz();
    let mut group = c.benchmark_group("detect_1h_200hz");
    group.sample_size(10);
    group.throughput(Throughput::Elements(d.len() as u64));
    for (name, config) in [("paper", Config::paper()), ("robust", Config::robust())] {
        // Check once that the bench measures a real segmentation.
        let seg = detect(&d, 200.0, &config).unwrap();
        assert!(
            seg.phases.len() > 1400,
            "{name}: {} phases",
            seg.phases.len()
        );
        group.bench_with_input(BenchmarkId::from_parameter(name), &config, |b, config| {
            b.iter(|| detect(black_box(&d), 200.0, config))
        });
    }
    let filtered = Config::robust_with(RobustOptions {
        lowpass_hz: Some(6.0),
        ..RobustOptions::default()
    });
    group.bench_with_input(
        BenchmarkId::from_parameter("robust_lowpass_6hz"),
        &filtered,
        |b, config| b.iter(|| detect(black_box(&d), 200.0, config)),
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
