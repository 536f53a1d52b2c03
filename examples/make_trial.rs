//! Writes the big trial the performance numbers are measured on: 65,000 frames (650 s at
//! 100 Hz) of 90 markers plus 16 analog channels at 10 samples per frame, Intel float32,
//! about 135 MB, holding 318 rowing strokes.
//!
//! `cargo run --release --example make_trial [-- [--plates] OUT [FRAMES]]`; OUT defaults to
//! `target/trial.c3d`, FRAMES to 65000 (`benches/compare.sh` also writes a 1,000-frame one for
//! the `info` comparison). The file is generated, never committed.
//!
//! `--plates` describes 12 of the 16 channels (`CH01`…`CH12`) as two type-2 force plates
//! (FORCE_PLATFORM: two 464 × 508 mm plates side by side, corners as Vicon writes them), whose
//! channels then hold the rower's feet pushing on the stretcher through each drive, as a plate
//! measures it: Fx Fy Fz Mx My Mz about the sensor, 40 mm under the surface.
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

/// Uniform noise in [−0.5, 0.5) from a xorshift generator seeded with `seed`: the same trial
/// every run.
fn noise(seed: u64) -> impl FnMut() -> f64 {
    let mut rng = seed;
    move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// Builds the trial model with `frames` frames (the benches use it too, through `#[path]`).
pub fn trial(frames: usize) -> C3d {
    let rate = 100.0f32;
    // 319 catches, so 318 strokes from catch to catch, in 65,000 frames: the first catch at
    // index 102, the last at 64,910, with the hand away from the post before the first and
    // after the last (the paper's method needs a crossing on each side of a catch).
    let period = 203.8;
    let drive = 0.38;
    let mut noise = noise(0x9e37_79b9_7f4a_7c15);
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

/// The first analog channel (0-based) of the plates' 12.
const PLATE_CHANNELS: usize = 1;

/// The 12 corners (x, y, z per corner) of plate `k` (0 or 1): 464 × 508 mm, side by side
/// along x, numbered as Vicon numbers them (corner 1 at +x, y 0), so that the plate frame is
/// the lab's turned over: x along x, y along −y, z down.
fn plate_corners(k: usize) -> [f32; 12] {
    let x0 = 500.0 * k as f32;
    [
        x0 + 464.0,
        0.0,
        0.0,
        x0,
        0.0,
        0.0,
        x0,
        508.0,
        0.0,
        x0 + 464.0,
        508.0,
        0.0,
    ]
}

/// Describes channels `CH01`…`CH12` of a [`trial`] as two type-2 force plates and fills them:
/// each foot pushes with the stroke's drive (400 N at rest, up to 900 N), its COP sliding
/// along the plate, with a little noise, written as the plate's six channels about a sensor
/// 40 mm below the surface (FORCE_PLATFORM:ORIGIN (0, 0, 40)).
pub fn add_plates(m: &mut C3d) {
    use c3d::model::Value;
    let channels = m.analog_labels.len();
    let mut noise = noise(0x2545_f491_4f6c_dd1d);
    let samples = m.analog_data.len() / channels;
    for i in 0..samples {
        // The drive's phase, from FORCE (channel 0): 0 at rest, 1 at its 900 N peak.
        let drive = (f64::from(m.analog_data[i * channels]) / 900.0).clamp(0.0, 1.0);
        for k in 0..2 {
            let push = 400.0 + 500.0 * drive;
            // Lab frame: forward and down on the plate; the COP from heel towards toe.
            let force = [-60.0 * drive, 8.0 * (k as f64 - 0.5), push];
            let cop = [-120.0 + 240.0 * drive, 30.0 * (k as f64 - 0.5)];
            // Plate frame (x, −y, −z), then the moment about the sensor 40 mm below.
            let f = [force[0], -force[1], -force[2]];
            let r = [cop[0], -cop[1]];
            let mz = r[0] * f[1] - r[1] * f[0] + 300.0 * drive;
            let m6 = [
                f[0],
                f[1],
                f[2],
                r[1] * f[2] + 40.0 * f[1],
                -r[0] * f[2] - 40.0 * f[0],
                mz,
            ];
            for (c, v) in m6.into_iter().enumerate() {
                let at = i * channels + PLATE_CHANNELS + 6 * k + c;
                m.analog_data[at] = (v + 2.0 * noise()) as f32;
            }
        }
    }
    let set = |m: &mut C3d, name: &str, v: Value| m.set_parameter("FORCE_PLATFORM", name, v);
    set(m, "USED", Value::int16(2));
    set(m, "TYPE", Value::int16s(vec![2, 2]));
    let channel = (PLATE_CHANNELS as i16 + 1..PLATE_CHANNELS as i16 + 13).collect();
    set(
        m,
        "CHANNEL",
        Value::Int16 {
            dims: vec![6, 2],
            data: channel,
        },
    );
    let corners = [plate_corners(0), plate_corners(1)].concat();
    set(
        m,
        "CORNERS",
        Value::Float {
            dims: vec![3, 4, 2],
            data: corners,
        },
    );
    let origin = vec![0.0, 0.0, 40.0, 0.0, 0.0, 40.0];
    set(
        m,
        "ORIGIN",
        Value::Float {
            dims: vec![3, 2],
            data: origin,
        },
    );
    set(m, "ZERO", Value::int16s(vec![1, 10]));
}

#[allow(dead_code)]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let all: Vec<String> = std::env::args().skip(1).collect();
    let plates = all.iter().any(|a| a == "--plates");
    let mut args = all.into_iter().filter(|a| a != "--plates");
    let out = args.next().unwrap_or_else(|| "target/trial.c3d".into());
    let frames = match args.next() {
        Some(n) => n.parse()?,
        None => 65_000,
    };
    let mut model = trial(frames);
    if plates {
        add_plates(&mut model);
    }
    let file = std::fs::File::create(&out)?;
    let mut w = std::io::BufWriter::new(file);
    c3d::write::to_writer(
        &mut w,
        &model,
        &WriteOptions::new(Processor::Intel, Storage::Float32),
    )?;
    std::io::Write::flush(&mut w)?;
    let described = if plates { ", 2 force plates" } else { "" };
    eprintln!("wrote {out} ({frames} frames{described})");
    Ok(())
}
