//! Writes `samples/rowing.c3d`, the small recording the README's first command cuts: 25 s of
//! ergometer rowing at 100 Hz, made by this project's own writer.
//!
//! `cargo run --example make_sample [-- OUT]`. A test (`tests/sample.rs`) checks that the
//! committed file is exactly what this program writes.
//!
//! The left hand (LFIN) moves towards the erg post (ERGO, a static marker) at each catch and
//! away at each finish, at about 24 strokes per minute with the drive shorter than the
//! recovery. The right hand (RFIN) follows it, a seat marker (SEAT) slides, and a handle-force
//! analog channel peaks during each drive. A little noise, a 0.12 s marker gap and a slow
//! drift of the stroke length make it a real-looking test for the detector.

use c3d::{C3d, Point, Processor, Storage, WriteOptions};

/// Catch frames of the generated strokes as 0-based indices (frame numbers are one more, the
/// file starting at frame 1); noise moves each measured minimum by a frame or two.
pub const CATCHES: [usize; 10] = [105, 355, 605, 855, 1105, 1355, 1605, 1855, 2105, 2355];

/// Builds the sample model.
pub fn rowing() -> C3d {
    let rate = 100.0f32;
    let frames = 2500usize;
    let period = 250.0f64; // 2.5 s: 24 strokes per minute
    let drive = 0.38; // fraction of the stroke spent driving
    let mut rng = 0x2545_f491_4f6c_dd1du64;
    let mut noise = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let post = [0.0f64, 0.0, 900.0];
    let mut m = C3d::new(rate);
    m.frame_count = frames;
    m.point_scale = 0.1;
    m.point_labels = ["LFIN", "RFIN", "ERGO", "SEAT"].map(String::from).to_vec();
    m.point_descriptions = [
        "left hand, proximal to the middle knuckle",
        "right hand",
        "erg post, static",
        "seat",
    ]
    .map(String::from)
    .to_vec();
    m.analog_labels = vec!["FORCE".into()];
    m.analog_descriptions = vec!["handle force".into()];
    m.analog_samples_per_frame = 10;
    m.analog_scales = vec![0.05];
    m.analog_offsets = vec![0];
    let mut points = Vec::with_capacity(frames * 4);
    let mut analog = Vec::with_capacity(frames * 10);
    for i in 0..frames {
        // Stroke phase in [0, 1): 0 at the catch. The first catch is at frame 105.
        let t = (i as f64 - 105.0).rem_euclid(period) / period;
        // Handle travel: a fast drive (catch → finish) and a slow recovery.
        let s = if t < drive {
            0.5 - 0.5 * (std::f64::consts::PI * t / drive).cos()
        } else {
            0.5 + 0.5 * (std::f64::consts::PI * (t - drive) / (1.0 - drive)).cos()
        };
        let stroke_len = 1100.0 + 60.0 * (i as f64 / frames as f64); // a slow drift
        let reach = 380.0 + stroke_len * s;
        let lfin = [
            post[0] + reach + 2.0 * noise(),
            180.0 + 3.0 * noise(),
            post[2] + 60.0 * s + 2.0 * noise(),
        ];
        let rfin = [lfin[0] + 5.0, -180.0 + 3.0 * noise(), lfin[2] + 4.0];
        let seat = [post[0] + 300.0 + 500.0 * s, 0.0, 400.0];
        let gap = (1240..1252).contains(&i); // a 0.12 s occlusion of the left hand mid-drive
        for (k, p) in [lfin, rfin, post, seat].into_iter().enumerate() {
            points.push(if k == 0 && gap {
                Point {
                    residual: -1.0,
                    ..Point::default()
                }
            } else {
                // The int16 codes the file stores (steps of POINT:SCALE = 0.1 mm), so the
                // writer keeps that scale.
                let code =
                    |v: f64| ((f64::from(v as f32) / f64::from(0.1f32)).round() as f32) * 0.1;
                Point {
                    x: code(p[0]),
                    y: code(p[1]),
                    z: code(p[2]),
                    residual: 0.1 * (3 + (i + k) % 5) as f32,
                    cameras: 0b0111_1011,
                }
            });
        }
        for sub in 0..10 {
            let ts = t + sub as f64 / (10.0 * period);
            let force = if ts < drive {
                900.0 * (std::f64::consts::PI * ts / drive).sin()
            } else {
                0.0
            };
            analog.push(((force + 4.0 * noise()) / 0.05).round() as f32);
        }
    }
    m.point_data = points;
    m.analog_data = analog;
    m.set_parameter("POINT", "UNITS", c3d::model::Value::string("mm"));
    m.set_parameter("ANALOG", "UNITS", c3d::model::Value::strings(&["N"], 4));
    m.set_parameter(
        "SUBJECTS",
        "NAMES",
        c3d::model::Value::strings(&["Rower"], 8),
    );
    m.events = CATCHES
        .iter()
        .take(3)
        .map(|&c| c3d::model::Event {
            label: "Catch".into(),
            context: "General".into(),
            description: "handle nearest the post".into(),
            subject: String::new(),
            time_s: c as f32 / rate,
        })
        .collect();
    m
}

/// The sample's bytes: Intel, int16 storage (the most common kind of file labs exchange).
pub fn bytes() -> Vec<u8> {
    c3d::write::to_vec(
        &rowing(),
        &WriteOptions::new(Processor::Intel, Storage::Int16),
    )
    .expect("the sample model is valid")
}

#[allow(dead_code)]
fn main() -> std::io::Result<()> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "samples/rowing.c3d".into());
    std::fs::write(&out, bytes())?;
    eprintln!("wrote {out}");
    Ok(())
}
