//! Writes the big trial the performance numbers are measured on: 65,000 frames (650 s at
//! 100 Hz) of 90 markers plus 16 analog channels at 10 samples per frame, Intel float32,
//! about 135 MB, holding 318 rowing strokes.
//!
//! `cargo run --release --example make_trial [-- OUT [FRAMES]]`; OUT defaults to
//! `target/trial.c3d`, FRAMES to 65000 (`benches/compare.sh` also writes a 1,000-frame one for
//! the `info` comparison). The file is generated, never committed.
//!
//! Marker `HAND` moves towards the static `POST` at each catch and away at each finish, once
//! every 2.038 s (318 strokes in 65,000 frames); the other 88 markers (`M02`…`M89`) wander
//! around it, and channel `FORCE` peaks during each drive.

use c3d::{C3d, Point, Processor, Storage, WriteOptions};

/// Markers in the trial.
const MARKERS: usize = 90;
/// Analog channels.
const CHANNELS: usize = 16;
/// Analog samples per frame.
const SAMPLES: usize = 10;

/// Builds the trial model with `frames` frames (the benches use it too, through `#[path]`).
pub fn trial(frames: usize) -> C3d {
    let rate = 100.0f32;
    // 319 catches, so 318 strokes from catch to catch, in 65,000 frames: the first catch at
    // index 102, the last at 64,910, with the hand away from the post before the first and
    // after the last (the paper's method needs a crossing on each side of a catch).
    let period = 203.8;
    let drive = 0.38;
    let mut rng = 0x9e37_79b9_7f4a_7c15u64;
    let mut noise = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut m = C3d::new(rate);
    m.frame_count = frames;
    m.point_scale = 0.1;
    m.point_labels = ["HAND", "POST"]
        .into_iter()
        .map(String::from)
        .chain((2..MARKERS).map(|k| format!("M{k:02}")))
        .collect();
    m.point_descriptions = vec![String::new(); MARKERS];
    m.analog_labels = std::iter::once("FORCE".to_string())
        .chain((1..CHANNELS).map(|c| format!("CH{c:02}")))
        .collect();
    m.analog_descriptions = vec![String::new(); CHANNELS];
    m.analog_samples_per_frame = SAMPLES;
    m.analog_scales = vec![1.0; CHANNELS];
    m.analog_offsets = vec![0; CHANNELS];
    let mut points = Vec::with_capacity(frames * MARKERS);
    let mut analog = Vec::with_capacity(frames * CHANNELS * SAMPLES);
    let post = [0.0f64, 0.0, 900.0];
    for i in 0..frames {
        let t = (i as f64 - 102.0).rem_euclid(period) / period;
        let s = if t < drive {
            0.5 - 0.5 * (std::f64::consts::PI * t / drive).cos()
        } else {
            0.5 + 0.5 * (std::f64::consts::PI * (t - drive) / (1.0 - drive)).cos()
        };
        let reach = 380.0 + 1100.0 * s;
        let hand = [
            post[0] + reach + 2.0 * noise(),
            180.0 + 3.0 * noise(),
            post[2] + 60.0 * s + 2.0 * noise(),
        ];
        for k in 0..MARKERS {
            let p = match k {
                0 => hand,
                1 => post,
                _ => [
                    hand[0] + 10.0 * k as f64 + noise(),
                    hand[1] - 4.0 * k as f64 + noise(),
                    hand[2] + 2.0 * k as f64 + noise(),
                ],
            };
            points.push(Point {
                x: p[0] as f32,
                y: p[1] as f32,
                z: p[2] as f32,
                residual: 0.1 * (1 + (i + k) % 7) as f32,
                cameras: 0b0011_1111,
            });
        }
        for sub in 0..SAMPLES {
            let ts = t + sub as f64 / (SAMPLES as f64 * period);
            for c in 0..CHANNELS {
                let v = if c == 0 && ts < drive {
                    900.0 * (std::f64::consts::PI * ts / drive).sin()
                } else {
                    0.0
                };
                analog.push((v + 4.0 * noise()) as f32);
            }
        }
    }
    m.point_data = points;
    m.analog_data = analog;
    m.set_parameter("POINT", "UNITS", c3d::model::Value::string("mm"));
    m
}

#[allow(dead_code)]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = args.next().unwrap_or_else(|| "target/trial.c3d".into());
    let frames = match args.next() {
        Some(n) => n.parse()?,
        None => 65_000,
    };
    let model = trial(frames);
    let file = std::fs::File::create(&out)?;
    let mut w = std::io::BufWriter::new(file);
    c3d::write::to_writer(
        &mut w,
        &model,
        &WriteOptions::new(Processor::Intel, Storage::Float32),
    )?;
    std::io::Write::flush(&mut w)?;
    eprintln!("wrote {out} ({frames} frames)");
    Ok(())
}
