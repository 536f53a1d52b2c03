//! Every value the writer derives agrees with itself, in each of the six encodings: header words
//! against the parameters that repeat them (POINT:USED / RATE / SCALE / FRAMES / DATA_START,
//! ANALOG:USED / RATE against words 3 and 10), and the data's size against DATA_START. These
//! are the checks py-c3d makes before it reads a frame (it refuses a file that fails one);
//! `tests/interop/` runs them through ezc3d and py-c3d themselves. Synthetic files only.

use c3d::write::{to_vec, WriteOptions};
use c3d::{C3d, C3dFile, Storage};

use crate::convert::ENCODINGS;

fn points_only(frames: usize, spf: usize) -> C3d {
    let mut m = C3d::new(50.0);
    let a: Vec<Option<[f32; 3]>> = (0..frames)
        .map(|i| Some([i as f32, -2.5, 1000.0 + i as f32 * 0.125]))
        .collect();
    m.add_point("C7", &a);
    m.add_point("CLAV", &a.iter().rev().copied().collect::<Vec<_>>());
    // A file may claim samples per frame with no channel to hold them.
    m.analog_samples_per_frame = spf;
    m
}

fn with_analog(frames: usize) -> C3d {
    let mut m = points_only(frames, 4);
    m.analog_labels = vec!["FZ".into(), "EMG".into()];
    m.analog_descriptions = vec![String::new(); 2];
    m.analog_scales = vec![0.25, -0.5];
    m.analog_offsets = vec![0, -12];
    m.analog_data = (0..frames * 4 * 2)
        .map(|i| (i % 300) as f32 - 150.0)
        .collect();
    m
}

/// The derived values of one written file, checked against each other.
fn assert_consistent(bytes: &[u8], m: &C3d, what: &str) {
    let f = C3dFile::parse(bytes).unwrap_or_else(|e| panic!("{what}: {e}"));
    // (Negative offsets without ANALOG:FORMAT draw an advisory, not a disagreement.)
    let warnings: Vec<_> = f
        .warnings()
        .iter()
        .filter(|w| !w.message.contains("ANALOG:FORMAT is missing"))
        .collect();
    assert!(warnings.is_empty(), "{what}: {warnings:?}");
    let h = f.header();
    let p = f.parameters();
    let num = |g: &str, n: &str| p.get(g, n).and_then(|v| v.first_number());
    let channels = m.analog_channels();
    let spf = if channels == 0 {
        0
    } else {
        m.analog_samples_per_frame
    };

    assert_eq!(
        usize::from(h.point_count),
        m.point_count(),
        "{what}: word 2"
    );
    assert_eq!(num("POINT", "USED"), Some(m.point_count() as f64), "{what}");
    assert_eq!(h.frame_rate, m.point_rate, "{what}: words 11-12");
    assert_eq!(
        num("POINT", "RATE"),
        Some(f64::from(h.frame_rate)),
        "{what}"
    );
    let scale = num("POINT", "SCALE").expect("POINT:SCALE");
    assert_eq!(scale, f64::from(h.scale), "{what}: POINT:SCALE = words 7-8");
    assert_eq!(
        scale < 0.0,
        f.storage() == Storage::Float32,
        "{what}: the scale's sign is the storage"
    );
    assert_eq!(
        num("POINT", "FRAMES"),
        Some(m.frame_count as f64),
        "{what}: POINT:FRAMES"
    );
    assert_eq!(
        usize::from(h.last_frame - h.first_frame) + 1,
        m.frame_count,
        "{what}: words 4-5"
    );
    assert_eq!(
        num("POINT", "DATA_START"),
        Some(f64::from(h.data_start)),
        "{what}: POINT:DATA_START = word 9"
    );
    assert_eq!(
        usize::from(h.data_start),
        2 + usize::from(p.block_count()),
        "{what}: the data follow the parameter blocks"
    );
    let word = f.storage().word_size();
    let frame_bytes = (4 * m.point_count() + channels * spf) * word;
    let data = (usize::from(h.data_start) - 1) * 512 + m.frame_count * frame_bytes;
    assert_eq!(bytes.len(), data.next_multiple_of(512), "{what}: file size");

    assert_eq!(
        usize::from(h.analog_samples_per_frame),
        spf,
        "{what}: word 10"
    );
    assert_eq!(
        usize::from(h.analog_per_frame),
        channels * spf,
        "{what}: word 3"
    );
    assert_eq!(num("ANALOG", "USED"), Some(channels as f64), "{what}");
    let rate = num("ANALOG", "RATE");
    if channels == 0 {
        assert_eq!(rate, None, "{what}: no channels, no ANALOG:RATE");
    } else {
        assert_eq!(
            rate,
            Some(f64::from(m.point_rate * spf as f32)),
            "{what}: ANALOG:RATE = POINT:RATE × word 10"
        );
    }
    assert_eq!(f.analog_info().channels, channels, "{what}");
    assert_eq!(f.analog_info().samples_per_frame, spf, "{what}");
    assert_eq!(f.frame_count(), m.frame_count, "{what}");
}

/// The bug py-c3d found: with no analog channels the writer kept the model's samples per frame
/// (1, or whatever the source's header claimed) and wrote ANALOG:RATE from it; py-c3d refused
/// the files whose rate and word 10 disagreed, and a DEC ANALOG:RATE of 0.0 it decodes as
/// −1.7e38. Now word 10 is 0 and ANALOG:RATE is left out.
#[test]
fn no_channels_no_samples_and_no_analog_rate() {
    for spf in [0, 1, 10, 32767] {
        let m = points_only(30, spf);
        for (p, s) in ENCODINGS {
            let what = format!("{spf} samples per frame, {p:?} {s:?}");
            let bytes = to_vec(&m, &WriteOptions::new(p, s)).expect("write");
            assert_consistent(&bytes, &m, &what);
            // And what is read back writes the same bytes.
            let back = C3d::from_file(&C3dFile::parse(&bytes).expect("parse"));
            assert_eq!(back.analog_samples_per_frame, 0, "{what}");
            let again = to_vec(&back, &WriteOptions::new(p, s)).expect("write");
            assert_eq!(again, bytes, "{what}: stable");
        }
    }
}

#[test]
fn derived_values_agree_in_every_encoding() {
    for frames in [0, 1, 40] {
        for m in [points_only(frames, 1), with_analog(frames)] {
            for (p, s) in ENCODINGS {
                let what = format!(
                    "{frames} frames, {} channels, {p:?} {s:?}",
                    m.analog_channels()
                );
                let bytes = to_vec(&m, &WriteOptions::new(p, s)).expect("write");
                if frames == 0 {
                    // No frames: the header's range is empty; the rest still agrees.
                    let f = C3dFile::parse(&bytes).expect("parse");
                    assert_eq!(f.frame_count(), 0, "{what}");
                    continue;
                }
                assert_consistent(&bytes, &m, &what);
            }
        }
    }
}

/// No frames, numbered from 10: the header's range is empty, last = first − 1 = 9. The writer
/// wrote last = 0, which py-c3d (last − first + 1, as a 16-bit count) took for 65527 frames.
#[test]
fn no_frames_is_an_empty_header_range_from_the_first_frame() {
    for first in [1i64, 10, 65534] {
        let mut m = points_only(0, 1);
        m.first_frame = first;
        for (p, s) in ENCODINGS {
            let what = format!("first frame {first}, {p:?} {s:?}");
            let bytes = to_vec(&m, &WriteOptions::new(p, s)).expect("write");
            let f = C3dFile::parse(&bytes).unwrap_or_else(|e| panic!("{what}: {e}"));
            let h = f.header();
            assert_eq!(i64::from(h.first_frame), first, "{what}: word 4");
            assert_eq!(i64::from(h.last_frame), first - 1, "{what}: word 5");
            assert_eq!(f.frame_count(), 0, "{what}");
            assert_eq!(f.first_frame(), first, "{what}");
            let frames = f.parameters().get("POINT", "FRAMES");
            assert_eq!(frames.and_then(|v| v.first_number()), Some(0.0), "{what}");
        }
    }
}
