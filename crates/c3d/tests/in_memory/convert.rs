//! What the conversion tests share: the six encodings, and a comparison of a model with the
//! one read back from what was written from it.
//!
//! The root integration tests (`tests/roundtrip.rs`, on the corpus) include this file too.

use c3d::{C3d, Processor, Storage};

pub const ENCODINGS: [(Processor, Storage); 6] = [
    (Processor::Intel, Storage::Int16),
    (Processor::Intel, Storage::Float32),
    (Processor::Dec, Storage::Int16),
    (Processor::Dec, Storage::Float32),
    (Processor::Mips, Storage::Int16),
    (Processor::Mips, Storage::Float32),
];

/// Compares a model `a` with `b`, read back from what was written from it: points (validity,
/// cameras, residuals, coordinates within `tol`, residuals within `res_tol`), analog raw
/// samples, labels, events, first frame.
pub fn assert_same_data(a: &C3d, b: &C3d, tol: f32, res_tol: f32, what: &str) {
    assert_eq!(a.first_frame, b.first_frame, "{what}: first frame");
    assert_eq!(a.frame_count, b.frame_count, "{what}: frame count");
    assert_eq!(a.point_labels, b.point_labels, "{what}: point labels");
    assert_eq!(a.analog_labels, b.analog_labels, "{what}: analog labels");
    assert_eq!(a.point_rate, b.point_rate, "{what}: rate");
    // `b` is what was written from `a`; without channels the writer writes no samples per
    // frame (header word 10 = 0), whatever `a` claimed.
    let written_spf = if a.analog_channels() == 0 {
        0
    } else {
        a.analog_samples_per_frame
    };
    assert_eq!(written_spf, b.analog_samples_per_frame, "{what}: spf");
    if tol == 0.0 {
        assert_eq!(a.analog_scales, b.analog_scales, "{what}: analog scales");
        assert_eq!(a.analog_offsets, b.analog_offsets, "{what}: analog offsets");
    }
    assert_eq!(
        a.analog_unsigned, b.analog_unsigned,
        "{what}: analog format"
    );
    assert_eq!(a.events, b.events, "{what}: events");
    assert_eq!(a.point_data.len(), b.point_data.len(), "{what}: points");
    for (i, (p, q)) in a.point_data.iter().zip(&b.point_data).enumerate() {
        assert_eq!(p.is_valid(), q.is_valid(), "{what}: validity of point {i}");
        if p.is_valid() {
            assert_eq!(p.cameras, q.cameras, "{what}: cameras of point {i}");
            assert!(
                (p.residual - q.residual).abs() <= res_tol,
                "{what}: residual {i}: {} vs {}",
                p.residual,
                q.residual
            );
            for (x, y) in [(p.x, q.x), (p.y, q.y), (p.z, q.z)] {
                // Half the int16 step, plus the rounding of the float32 multiply that scales it.
                let t = tol
                    + if tol > 0.0 {
                        4.0 * f32::EPSILON * x.abs().max(y.abs())
                    } else {
                        0.0
                    };
                assert!(
                    (x - y).abs() <= t,
                    "{what}: point {i}: {x} vs {y} (tolerance {t})"
                );
            }
        }
    }
    assert_eq!(
        a.analog_data.len(),
        b.analog_data.len(),
        "{what}: analog count"
    );
    // Raw samples may be re-coded to fit int16 (a new offset, and a coarser step where the
    // values span more than 16 bits), so compare the scaled values:
    // (raw − OFFSET) × SCALE × GEN_SCALE, within half the coarser step.
    let ch = a.analog_channels();
    let spf = a.analog_samples_per_frame;
    for f in 0..a.frame_count {
        for s in 0..spf {
            for c in 0..ch {
                let (x, y) = (a.analog_value(f, s, c), b.analog_value(f, s, c));
                let (x, y) = (x.expect("value"), y.expect("value"));
                let unit_of =
                    |m: &C3d| (f64::from(m.analog_scales[c]) * f64::from(m.analog_gen_scale)).abs();
                let unit = unit_of(a).max(unit_of(b));
                // int16 storage rounds float raw samples to whole counts.
                let t = if tol > 0.0 {
                    unit * 0.5 + 1e-6 * x.abs()
                } else {
                    1e-9 * x.abs().max(1.0)
                };
                assert!(
                    (x - y).abs() <= t,
                    "{what}: analog frame {f} sample {s} channel {c}: {x} vs {y}"
                );
            }
        }
    }
}
