//! Generated models round-trip through every encoding: the values come back (float32 exactly,
//! int16 within half the scale), every extra parameter comes back with its type, dimensions,
//! value and locked flag, and writing what was read gives the same bytes.

use c3d::model::{self, Value};
use c3d::write::{to_vec, WriteOptions};
use c3d::{C3d, C3dFile, Point, Storage};
use proptest::prelude::*;

use crate::convert::{assert_same_data, ENCODINGS};

fn arb_value() -> impl Strategy<Value = Value> {
    let dims = prop::collection::vec(1u8..4, 0..=3);
    dims.prop_flat_map(|dims| {
        let n: usize = dims.iter().map(|&d| usize::from(d)).product();
        let d1 = dims.clone();
        let d2 = dims.clone();
        let d3 = dims.clone();
        let d4 = dims.clone();
        prop_oneof![
            prop::collection::vec(b' '..=b'~', n).prop_map(move |data| Value::Char {
                dims: d1.clone(),
                data
            }),
            prop::collection::vec(any::<u8>(), n).prop_map(move |data| Value::Byte {
                dims: d2.clone(),
                data
            }),
            prop::collection::vec(any::<i16>(), n).prop_map(move |data| Value::Int16 {
                dims: d3.clone(),
                data
            }),
            prop::collection::vec(-1.0e6f32..1.0e6, n).prop_map(move |data| Value::Float {
                dims: d4.clone(),
                data
            }),
        ]
    })
}

fn arb_extra_records() -> impl Strategy<Value = Vec<model::Record>> {
    prop::collection::vec(
        (
            any::<bool>(),
            prop::collection::vec((any::<bool>(), arb_value()), 0..4),
        ),
        0..3,
    )
    .prop_map(|groups| {
        let mut out = Vec::new();
        for (g, (locked, params)) in groups.into_iter().enumerate() {
            let id = 100 + g as u8;
            out.push(model::Record::Group {
                id,
                name: format!("EXTRA{g}"),
                locked,
                description: format!("generated group {g}"),
            });
            for (k, (locked, value)) in params.into_iter().enumerate() {
                out.push(model::Record::Parameter {
                    group_id: id,
                    name: format!("P{k}"),
                    locked,
                    description: if k % 2 == 0 {
                        String::new()
                    } else {
                        "a parameter".into()
                    },
                    value,
                });
            }
        }
        out
    })
}

prop_compose! {
    fn arb_model()(
        frames in prop_oneof![20 => 1usize..40, 1 => 65_536usize..65_600],
        wide in prop::bool::weighted(0.05),
    )(
        frames in Just(frames),
        n_points in if wide { 256usize..300 } else { 0usize..6 },
        channels in if frames > 1000 || wide { 0usize..1 } else { 0usize..8 },
        spf in 1usize..4,
        unsigned in any::<bool>(),
        scale in prop_oneof![Just(0.1f32), Just(0.05f32), Just(1.0f32)],
        first in prop_oneof![Just(1i64), Just(0i64), 0i64..70_000],
        rate in prop_oneof![Just(100.0f32), Just(60.0), Just(250.0)],
        // C3D strings are space-padded, so a trailing space cannot be stored.
        events in prop::collection::vec(("[ A-Za-z]{0,6}[A-Za-z]", "(Left|Right|General)", 0u32..1000), 0..5),
        extra in arb_extra_records(),
        seed in any::<u64>(),
    ) -> C3d {
        let frames = if n_points >= 256 { 1 } else { frames };
        let mut m = C3d::new(rate);
        m.first_frame = first;
        m.frame_count = frames;
        m.point_scale = scale;
        m.point_labels = (0..n_points).map(|j| format!("M{j}")).collect();
        m.point_descriptions = (0..n_points).map(|j| if j % 2 == 0 { String::new() } else { format!("marker {j}") }).collect();
        // Residuals are whole multiples of |POINT:SCALE|, the unit the format stores them in.
        // Points from a cheap deterministic generator seeded by proptest (big models would
        // otherwise cost too much to shrink).
        let mut state = seed | 1;
        let mut next = move || { state ^= state << 13; state ^= state >> 7; state ^= state << 17; state };
        m.point_data = (0..frames * n_points).map(|_| {
            let r = next();
            if r % 9 == 0 {
                Point { residual: -1.0, ..Point::default() }
            } else {
                let c = |k: u32| ((r >> k) % 60_000) as f32 * 0.1 - 3000.0;
                Point { x: c(0), y: c(16), z: c(32), residual: ((r >> 48) % 256) as f32 * scale, cameras: ((r >> 56) & 0x7f) as u8 }
            }
        }).collect();
        m.analog_labels = (0..channels).map(|c| format!("CH{c}")).collect();
        m.analog_descriptions = vec![String::new(); channels];
        m.analog_samples_per_frame = spf;
        m.analog_unsigned = unsigned;
        m.analog_scales = (0..channels).map(|c| 0.001 * (c + 1) as f32).collect();
        m.analog_offsets = (0..channels).map(|c| if unsigned { 32768 } else { c as i32 * 10 - 20 }).collect();
        m.analog_data = (0..frames * spf * channels).map(|_| {
            let r = next();
            if unsigned { (r % 65536) as f32 } else { (r % 65536) as f32 - 32768.0 }
        }).collect();
        m.events = events.into_iter().map(|(label, context, frame)| model::Event {
            label, context, description: String::new(), subject: String::new(), time_s: frame as f32 / rate,
        }).collect();
        m.records = extra;
        m
    }
}

fn extra_records(m: &C3d) -> Vec<model::Record> {
    m.records
        .iter()
        .filter(|r| match r {
            model::Record::Group { id, .. } => *id >= 100,
            model::Record::Parameter { group_id, .. } => *group_id >= 100,
        })
        .cloned()
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn write_parse_write_is_byte_stable_and_lossless(m in arb_model()) {
        for (processor, storage) in ENCODINGS {
            let what = format!("{processor} {storage}");
            let opts = WriteOptions::new(processor, storage);
            let bytes = to_vec(&m, &opts).map_err(|e| TestCaseError::fail(format!("{what}: {e}")))?;
            let file = C3dFile::parse(&bytes).map_err(|e| TestCaseError::fail(format!("{what}: {e}")))?;
            prop_assert_eq!(file.processor(), processor);
            prop_assert_eq!(file.storage(), storage);
            let back = C3d::from_file(&file);
            prop_assert!(to_vec(&back, &opts).expect("rewrite") == bytes, "{}: not byte-stable", what);
            let (tol, res_tol) = match storage {
                Storage::Float32 => (0.0, 0.0),
                Storage::Int16 => {
                    let s = file.point_info().scale.abs();
                    (s / 2.0 * 1.0001, s / 2.0 + m.point_scale)
                }
            };
            assert_same_data(&m, &back, tol, res_tol, &what);
            // Every generated parameter survives with its type, dimensions, value and lock.
            prop_assert_eq!(extra_records(&back), extra_records(&m), "{}", what);
        }
    }
}
