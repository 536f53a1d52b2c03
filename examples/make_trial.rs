//! Writes the big trial the performance numbers are measured on: 65,000 frames (650 s at
//! 100 Hz) of 90 markers plus 16 analog channels at 10 samples per frame, Intel float32,
//! about 135 MB, holding 318 rowing strokes.
//!
//! `cargo run --release --example make_trial [-- [--plates | --gait] OUT [FRAMES]]`; OUT defaults to
//! `target/trial.c3d`, FRAMES to 65000 (`benches/compare.sh` also writes a 1,000-frame one for
//! the `info` comparison). The file is generated, never committed.
//!
//! `--plates` describes 12 of the 16 channels (`CH01`…`CH12`) as two type-2 force plates
//! (FORCE_PLATFORM: two 464 × 508 mm plates side by side, corners as Vicon writes them), whose
//! channels then hold the rower's feet pushing on the stretcher through each drive, as a plate
//! measures it: Fx Fy Fz Mx My Mz about the sensor, 40 mm under the surface.
//!
//! `--gait` writes another trial instead ([`gait_trial`]): an hour of treadmill walking at
//! 200 Hz (FRAMES defaults to 720,000, past 65535: POINT:LONG_FRAMES), heel, toe and pelvis
//! markers, and the split-belt treadmill's two belts as type-2 plates at 1000 Hz, one per foot,
//! with the double-hump load of walking (`benches/compare.sh` times `events --json` on it).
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

/// A plate's six channels (Fx Fy Fz Mx My Mz about the sensor 40 mm below the surface, in
/// the plate frame of [`plate_corners`]: x, −y, −z) for `force` (lab frame, `z` the load
/// pressing on the plate) at `cop` (lab x, y from the plate's centre) with free moment `tz`.
fn six_channels(force: [f64; 3], cop: [f64; 2], tz: f64) -> [f64; 6] {
    let f = [force[0], -force[1], -force[2]];
    let r = [cop[0], -cop[1]];
    let mz = r[0] * f[1] - r[1] * f[0] + tz;
    [
        f[0],
        f[1],
        f[2],
        r[1] * f[2] + 40.0 * f[1],
        -r[0] * f[2] - 40.0 * f[0],
        mz,
    ]
}

/// Describes channels `CH01`…`CH12` of a [`trial`] as two type-2 force plates and fills them:
/// each foot pushes with the stroke's drive (400 N at rest, up to 900 N), its COP sliding
/// along the plate, with a little noise, written as the plate's six channels about a sensor
/// 40 mm below the surface (FORCE_PLATFORM:ORIGIN (0, 0, 40)).
pub fn add_plates(m: &mut C3d) {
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
            let m6 = six_channels(force, cop, 300.0 * drive);
            for (c, v) in m6.into_iter().enumerate() {
                let at = i * channels + PLATE_CHANNELS + 6 * k + c;
                m.analog_data[at] = (v + 2.0 * noise()) as f32;
            }
        }
    }
    let corners = [plate_corners(0), plate_corners(1)].concat();
    describe_plates(m, corners, PLATE_CHANNELS);
}

/// FORCE_PLATFORM for two type-2 plates with these `corners` (3 × 4 × 2) on channels
/// `first + 1 …` (1-based, six each), the sensor 40 mm below the surface, the baseline over
/// frames 1–10.
fn describe_plates(m: &mut C3d, corners: Vec<f32>, first: usize) {
    use c3d::model::Value;
    let set = |m: &mut C3d, name: &str, v: Value| m.set_parameter("FORCE_PLATFORM", name, v);
    set(m, "USED", Value::int16(2));
    set(m, "TYPE", Value::int16s(vec![2, 2]));
    let channel = (first as i16 + 1..first as i16 + 13).collect();
    set(
        m,
        "CHANNEL",
        Value::Int16 {
            dims: vec![6, 2],
            data: channel,
        },
    );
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

/// The frames of the gait trial: an hour at 200 Hz, past 65535 (POINT:LONG_FRAMES).
pub const GAIT_FRAMES: usize = 720_000;
/// The gait trial's frame rate.
const GAIT_RATE: f64 = 200.0;
/// Its analog samples per frame (the plates at 1000 Hz).
const GAIT_SAMPLES: usize = 5;
/// The treadmill's belt speed (mm/s), the stride's duration (s) and the stance's share of it.
const BELT: f64 = 1200.0;
const STRIDE: f64 = 1.1;
const STANCE: f64 = 0.6;
/// The walker's weight (N).
const WEIGHT: f64 = 750.0;

/// The heel and toe of a foot `phase` (0–1) into its stride, from its strike, on a treadmill
/// moving at [`BELT`] towards −x: in stance the foot goes back with the belt, the heel
/// lifting in the second half; in swing it comes forward and up. Lab mm, `y` the foot's side.
fn foot(phase: f64, y: f64) -> ([f64; 3], [f64; 3]) {
    use std::f64::consts::PI;
    let back = BELT * STANCE * STRIDE;
    let strike_x = 0.45 * back;
    if phase < STANCE {
        let s = phase / STANCE;
        let x = strike_x - back * s;
        let lift = if s > 0.55 {
            90.0 * ((s - 0.55) / 0.45).powi(2)
        } else {
            0.0
        };
        let toe_z = 25.0 + if s > 0.9 { 30.0 * (s - 0.9) / 0.1 } else { 0.0 };
        ([x, y, 45.0 + lift], [x + 190.0, y, toe_z])
    } else {
        let s = (phase - STANCE) / (1.0 - STANCE);
        let x = strike_x - back + back * (0.5 - 0.5 * (PI * s).cos());
        // From where the stance left them (heel 135 mm, toe 55 mm) up and down to the strike.
        let z = 45.0 + 90.0 * (1.0 - s).powi(2) + 60.0 * (PI * s).sin();
        let toe_z = 25.0 + 30.0 * (1.0 - s) + 80.0 * (PI * s).sin();
        ([x, y, z], [x + 190.0, y, toe_z])
    }
}

/// The load of a foot `phase` into its stride on its plate: the force (lab frame, `z` pressing
/// down: the double hump of walking, braking then pushing off), the COP (lab x, y from the
/// plate's centre, heel to toe) and the free moment; `None` in swing.
fn load(
    phase: f64,
    heel: [f64; 3],
    toe: [f64; 3],
    centre_y: f64,
) -> Option<([f64; 3], [f64; 2], f64)> {
    use std::f64::consts::PI;
    if phase >= STANCE {
        return None;
    }
    let s = phase / STANCE;
    let fz = WEIGHT * (1.05 * (PI * s).sin() + 0.25 * (3.0 * PI * s).sin());
    let fx = -0.18 * WEIGHT * (2.0 * PI * s).sin();
    let fy = 0.04 * WEIGHT * (PI * s).sin() * centre_y.signum();
    let cop_x = heel[0] + (toe[0] + 40.0 - heel[0]) * s;
    Some((
        [fx, fy, fz.max(0.0)],
        [cop_x, heel[1] - centre_y],
        2000.0 * (2.0 * PI * s).sin(),
    ))
}

/// The treadmill's two belts as plates, 1800 × 250 mm, left at +y and right at −y, corners
/// in the order of [`plate_corners`].
fn belt_corners(k: usize) -> [f32; 12] {
    let (y0, y1) = if k == 0 {
        (20.0, 270.0)
    } else {
        (-270.0, -20.0)
    };
    [
        900.0, y0, 0.0, -900.0, y0, 0.0, -900.0, y1, 0.0, 900.0, y1, 0.0,
    ]
}

/// An hour of treadmill walking at 200 Hz ([`GAIT_FRAMES`] frames, or `frames`): heels
/// (`LHEE`, `RHEE`), toes (`LTOE`, `RTOE`) and pelvis (`SACR`, `LPSI`, `RPSI`), and an
/// instrumented split-belt treadmill, each belt a type-2 plate (channels `Fx1`…`Mz2` at
/// 1000 Hz) that one foot strikes every [`STRIDE`] s, with the double-hump load of walking, a
/// 3 N unloaded offset and a little noise. The right foot strikes half a stride after the left.
pub fn gait_trial(frames: usize) -> C3d {
    let mut m = C3d::new(GAIT_RATE as f32);
    m.frame_count = frames;
    m.point_labels = ["LHEE", "LTOE", "RHEE", "RTOE", "SACR", "LPSI", "RPSI"]
        .map(String::from)
        .to_vec();
    m.point_descriptions = vec![String::new(); 7];
    m.analog_labels = (1..=2)
        .flat_map(|k| ["Fx", "Fy", "Fz", "Mx", "My", "Mz"].map(|c| format!("{c}{k}")))
        .collect();
    m.analog_descriptions = vec![String::new(); 12];
    m.analog_samples_per_frame = GAIT_SAMPLES;
    m.analog_scales = vec![1.0; 12];
    m.analog_offsets = vec![0; 12];
    let mut noise = noise(0x5851_f42d_4c95_7f2d);
    let mut points = Vec::with_capacity(frames * 7);
    let mut analog = Vec::with_capacity(frames * 12 * GAIT_SAMPLES);
    let side = [(0.0, 120.0, 145.0), (0.5, -120.0, -145.0)];
    let mark = |p: [f64; 3], n: &mut dyn FnMut() -> f64| Point {
        x: (p[0] + 0.5 * n()) as f32,
        y: (p[1] + 0.5 * n()) as f32,
        z: (p[2] + 0.5 * n()) as f32,
        residual: 0.4,
        cameras: 0b0111,
    };
    for i in 0..frames {
        let t = i as f64 / GAIT_RATE;
        for &(lag, y, _) in &side {
            let (heel, toe) = foot((t / STRIDE + 1.0 - lag).fract(), y);
            points.push(mark(heel, &mut noise));
            points.push(mark(toe, &mut noise));
        }
        let sway = 10.0 * (2.0 * std::f64::consts::PI * 2.0 * t / STRIDE).sin();
        for (dy, dz) in [(0.0, 0.0), (60.0, 20.0), (-60.0, 20.0)] {
            points.push(mark([-120.0, dy, 1000.0 + dz + sway], &mut noise));
        }
        for sub in 0..GAIT_SAMPLES {
            let ts = t + sub as f64 / (GAIT_RATE * GAIT_SAMPLES as f64);
            for &(lag, y, centre_y) in &side {
                let phase = (ts / STRIDE + 1.0 - lag).fract();
                let (heel, toe) = foot(phase, y);
                let six = load(phase, heel, toe, centre_y)
                    .map_or([0.0; 6], |(f, cop, tz)| six_channels(f, cop, tz));
                analog.extend(six.map(|v| (v + 3.0 + noise()) as f32));
            }
        }
    }
    m.point_data = points;
    m.analog_data = analog;
    m.set_parameter("POINT", "UNITS", c3d::model::Value::string("mm"));
    m.set_parameter(
        "ANALOG",
        "UNITS",
        c3d::model::Value::strings(&[["N"; 3], ["Nmm"; 3]].concat().repeat(2), 0),
    );
    describe_plates(&mut m, [belt_corners(0), belt_corners(1)].concat(), 0);
    m
}

#[allow(dead_code)]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let all: Vec<String> = std::env::args().skip(1).collect();
    let plates = all.iter().any(|a| a == "--plates");
    let gait = all.iter().any(|a| a == "--gait");
    let mut args = all.into_iter().filter(|a| a != "--plates" && a != "--gait");
    let out = args.next().unwrap_or_else(|| "target/trial.c3d".into());
    let frames = match args.next() {
        Some(n) => n.parse()?,
        None if gait => GAIT_FRAMES,
        None => 65_000,
    };
    if gait {
        return write_gait(&out, frames);
    }
    let mut model = trial(frames);
    if plates {
        add_plates(&mut model);
    }
    save(&out, &model)?;
    let described = if plates { ", 2 force plates" } else { "" };
    eprintln!("wrote {out} ({frames} frames{described})");
    Ok(())
}

/// Writes `model` to `out` as Intel float32.
fn save(out: &str, model: &C3d) -> Result<(), Box<dyn std::error::Error>> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(out)?);
    c3d::write::to_writer(
        &mut w,
        model,
        &WriteOptions::new(Processor::Intel, Storage::Float32),
    )?;
    std::io::Write::flush(&mut w)?;
    Ok(())
}

/// `--gait`: writes [`gait_trial`] to `out`.
fn write_gait(out: &str, frames: usize) -> Result<(), Box<dyn std::error::Error>> {
    save(out, &gait_trial(frames))?;
    eprintln!("wrote {out} ({frames} frames of treadmill walking at 200 Hz, 2 force plates)");
    Ok(())
}
