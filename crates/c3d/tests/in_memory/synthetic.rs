//! Files built here cover what the corpus lacks: more than 65535 frames in each of the three
//! frame-count encodings, a float POINT:FRAMES, LABELS2, unsigned analog, a DEC reserved
//! operand, header events, and malformed input that must be refused with the right error at
//! the right offset.

use c3d::model::{self, Value};
use c3d::write::{to_vec, LongFrames, WriteOptions};
use c3d::{C3d, C3dFile, Editor, Malformed, Processor, ReadError, Storage};

/// A model with `frames` frames of two moving points and one analog channel.
pub fn moving_points(frames: usize) -> C3d {
    let mut m = C3d::new(100.0);
    let a: Vec<Option<[f32; 3]>> = (0..frames)
        .map(|i| Some([i as f32 * 0.5, 100.0, (i % 1000) as f32]))
        .collect();
    let b: Vec<Option<[f32; 3]>> = (0..frames)
        .map(|i| (i % 7 != 0).then_some([-10.0, i as f32 * 0.25, 3.0]))
        .collect();
    m.add_point("LFIN", &a);
    m.add_point("POST", &b);
    m.analog_labels = vec!["EMG".into()];
    m.analog_descriptions = vec![String::new()];
    m.analog_scales = vec![0.5];
    m.analog_offsets = vec![0];
    m.analog_samples_per_frame = 2;
    m.analog_data = (0..frames * 2)
        .map(|i| (i % 2000) as f32 - 1000.0)
        .collect();
    m
}

fn long_file(style: LongFrames, first: i64) -> Vec<u8> {
    let mut m = moving_points(70_000);
    m.first_frame = first;
    let opts = WriteOptions {
        processor: Processor::Intel,
        storage: Storage::Int16,
        long_frames: style,
    };
    to_vec(&m, &opts).expect("write")
}

#[test]
fn over_65535_frames_in_each_encoding() {
    for style in [
        LongFrames::TrialOnly,
        LongFrames::LongFramesOnly,
        LongFrames::FloatFrames,
        LongFrames::Compatible,
    ] {
        let bytes = long_file(style, 1);
        let f = C3dFile::parse(&bytes).expect("parses");
        assert_eq!(f.header().last_frame, 65535, "{style:?}: header capped");
        assert_eq!(f.frame_count(), 70_000, "{style:?}");
        assert_eq!((f.first_frame(), f.last_frame()), (1, 70_000), "{style:?}");
        let p = f.parameters();
        match style {
            LongFrames::TrialOnly => {
                assert!(p.get("POINT", "LONG_FRAMES").is_none());
                // Two 16-bit words of one 32-bit value: 70000 = 0x0001_1170.
                assert_eq!(
                    p.get("TRIAL", "ACTUAL_END_FIELD").and_then(|q| q.u16s()),
                    Some(vec![0x1170, 1])
                );
            }
            LongFrames::LongFramesOnly => {
                assert!(p.get("TRIAL", "ACTUAL_END_FIELD").is_none());
                assert_eq!(
                    p.get("POINT", "LONG_FRAMES").and_then(|q| q.first_number()),
                    Some(70_000.0)
                );
            }
            LongFrames::FloatFrames => {
                let q = p.get("POINT", "FRAMES").expect("FRAMES");
                assert_eq!(q.data_type, c3d::DataType::Float);
                assert_eq!(q.first_number(), Some(70_000.0));
            }
            LongFrames::Compatible => {
                assert_eq!(
                    p.get("POINT", "FRAMES").and_then(|q| q.first_count()),
                    Some(65535)
                );
                assert!(
                    p.get("POINT", "LONG_FRAMES").is_some()
                        && p.get("TRIAL", "ACTUAL_START_FIELD").is_some()
                );
            }
        }
        // The last frame is really there: its values are the model's.
        let last = f.frame(69_999).expect("last frame");
        let got = last.point(0).and_then(|p| p.position()).expect("valid");
        let half_step = f.point_info().scale / 2.0;
        for (g, want) in got.iter().zip([69_999.0 * 0.5, 100.0, 999.0]) {
            assert!((g - want).abs() <= half_step, "{style:?}: {got:?}");
        }
        assert_eq!(f.trajectory(1).len(), 70_000);
    }
}

#[test]
fn trial_fields_carry_a_first_frame_past_65535() {
    let bytes = long_file(LongFrames::TrialOnly, 100_000);
    let f = C3dFile::parse(&bytes).expect("parses");
    assert_eq!(f.header().first_frame, 65535, "the header word is capped");
    assert_eq!((f.first_frame(), f.last_frame()), (100_000, 169_999));
    // A crop in the middle keeps the 32-bit numbering.
    let mut e = Editor::new(&f);
    e.crop(120_000..=150_000).expect("range");
    let g_bytes = e.to_vec().expect("crop");
    let g = C3dFile::parse(&g_bytes).expect("parses");
    assert_eq!(
        (g.first_frame(), g.last_frame(), g.frame_count()),
        (120_000, 150_000, 30_001)
    );
    assert_eq!(
        g.frame(0).expect("frame").raw(),
        f.frame(20_000).expect("frame").raw()
    );
}

#[test]
fn float_point_frames_is_read_as_a_count() {
    let m = moving_points(500);
    let bytes = to_vec(&m, &WriteOptions::new(Processor::Dec, Storage::Float32)).expect("write");
    let f = C3dFile::parse(&bytes).expect("parses");
    let mut e = Editor::new(&f);
    e.set_parameter("POINT", "FRAMES", Value::float(500.0))
        .expect("set");
    let bytes = e.to_vec().expect("edit");
    let g = C3dFile::parse(&bytes).expect("parses");
    assert_eq!(
        g.parameters().get("POINT", "FRAMES").map(|q| q.data_type),
        Some(c3d::DataType::Float)
    );
    assert_eq!(g.frame_count(), 500);
    assert!(g.warnings().is_empty(), "{:?}", g.warnings());
}

#[test]
fn labels2_continues_point_and_analog_labels() {
    let mut m = C3d::new(50.0);
    for j in 0..300 {
        m.add_point(&format!("M{j:03}"), &[Some([j as f32, 0.0, 0.0]); 4]);
    }
    m.analog_labels = (0..260).map(|c| format!("CH{c}")).collect();
    m.analog_descriptions = vec![String::new(); 260];
    m.analog_scales = vec![1.0; 260];
    m.analog_offsets = vec![0; 260];
    m.analog_data = (0..4 * 260).map(|i| (i % 260) as f32).collect();
    for (p, s) in [
        (Processor::Intel, Storage::Float32),
        (Processor::Mips, Storage::Int16),
    ] {
        let bytes = to_vec(&m, &WriteOptions::new(p, s)).expect("write");
        let f = C3dFile::parse(&bytes).expect("parses");
        let params = f.parameters();
        assert_eq!(
            params.get("POINT", "LABELS").map(|q| q.dimensions()),
            Some(vec![4, 255])
        );
        assert_eq!(
            params.get("POINT", "LABELS2").map(|q| q.dimensions()),
            Some(vec![4, 45])
        );
        assert!(params.get("ANALOG", "LABELS2").is_some());
        assert!(
            params.get("ANALOG", "SCALE2").is_some() && params.get("ANALOG", "OFFSET2").is_some()
        );
        assert_eq!(f.point_info().labels, m.point_labels);
        assert_eq!(f.analog_info().labels, m.analog_labels);
        assert_eq!(f.point_index("m299"), Some(299));
        let fr = f.frame(3).expect("frame");
        assert_eq!(
            fr.point(299).and_then(|p| p.position()),
            Some([299.0, 0.0, 0.0])
        );
        assert_eq!(fr.analog(0, 259), Some(259.0));
    }
}

#[test]
fn unsigned_analog_reads_samples_and_offsets_as_0_to_65535() {
    let mut m = moving_points(10);
    m.analog_unsigned = true;
    m.analog_offsets = vec![32768];
    m.analog_scales = vec![0.01];
    m.analog_data = (0..20)
        .map(|i| if i % 2 == 0 { 65535.0 } else { 0.0 })
        .collect();
    let bytes = to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Int16)).expect("write");
    let f = C3dFile::parse(&bytes).expect("parses");
    assert!(f.analog_info().unsigned);
    assert_eq!(f.analog_info().offsets, vec![32768.0]);
    // As signed words these would be −1 and −32768; unsigned they span the converter's range.
    let fr = f.frame(0).expect("frame");
    let v0 = fr.analog(0, 0).expect("sample");
    let v1 = fr.analog(1, 0).expect("sample");
    // 0.01 is stored as float32, hence the relative tolerance.
    assert!((v0 - 32767.0 * 0.01).abs() < 1e-6 * 327.67, "{v0}");
    assert!((v1 + 32768.0 * 0.01).abs() < 1e-6 * 327.68, "{v1}");
}

#[test]
fn dec_reserved_operand_is_never_a_number() {
    let m = moving_points(3);
    let mut bytes =
        to_vec(&m, &WriteOptions::new(Processor::Dec, Storage::Float32)).expect("write");
    let f = C3dFile::parse(&bytes).expect("parses");
    let at = f.layout().data_offset + f.layout().frame_size; // frame 1, point 0, x
                                                             // VAX reserved operand: sign set, exponent 0 (word 0x8000 first, little-endian).
    bytes[at..at + 4].copy_from_slice(&[0x00, 0x80, 0x12, 0x34]);
    let g = C3dFile::parse(&bytes).expect("parses");
    let p = g.frame(1).and_then(|fr| fr.point(0)).expect("point");
    assert!(!p.is_valid(), "a reserved operand makes the point invalid");
    assert!(p.x.is_nan());
    assert_eq!(
        c3d::encoding::dec_to_ieee([0x00, 0x80, 0x12, 0x34]),
        Err(c3d::encoding::ReservedOperand)
    );
    // Neighbouring points are untouched.
    assert!(g
        .frame(1)
        .and_then(|fr| fr.point(1))
        .is_some_and(|p| p.x == -10.0));
}

#[test]
fn header_events_and_event_group_are_read_as_one_list() {
    let mut m = moving_points(300);
    m.events = vec![
        model::Event {
            label: "Foot Strike".into(),
            context: "Left".into(),
            description: String::new(),
            subject: "S1".into(),
            time_s: 0.5,
        },
        model::Event {
            label: "Foot Off".into(),
            context: "Right".into(),
            description: "toe off".into(),
            subject: "S1".into(),
            time_s: 1.25,
        },
    ];
    let bytes = to_vec(&m, &WriteOptions::new(Processor::Mips, Storage::Float32)).expect("write");
    let f = C3dFile::parse(&bytes).expect("parses");
    let ev = f.events();
    assert_eq!(ev.len(), 4);
    let header: Vec<_> = ev
        .iter()
        .filter(|e| e.source == c3d::EventSource::Header)
        .collect();
    assert_eq!(header.len(), 2);
    assert!(f.header().four_char_event_labels());
    assert_eq!(header[0].label, "Foot");
    assert_eq!(header[1].frame, 126);
    assert_eq!(header[1].display, Some(true));
    let group: Vec<_> = ev
        .iter()
        .filter(|e| e.source == c3d::EventSource::Parameters)
        .collect();
    assert_eq!(
        (
            group[0].label.as_str(),
            group[0].context.as_str(),
            group[0].frame
        ),
        ("Foot Strike", "Left", 51)
    );
    assert_eq!(
        (group[1].description.as_str(), group[1].subject.as_str()),
        ("toe off", "S1")
    );

    // Two-character labels when header word 150 is not 12345.
    let mut two = bytes.clone();
    two[298..300].copy_from_slice(&[0, 0]);
    let g = C3dFile::parse(&two).expect("parses");
    assert_eq!(g.events()[0].label, "Fo");
}

/// A minimal valid file to break in the malformed-input tests.
fn small() -> Vec<u8> {
    to_vec(
        &moving_points(4),
        &WriteOptions::new(Processor::Intel, Storage::Int16),
    )
    .expect("write")
}

fn malformed(bytes: &[u8]) -> (u64, Malformed) {
    match C3dFile::parse(bytes) {
        Err(ReadError::Malformed { offset, kind }) => (offset, kind),
        other => panic!("expected a malformed-input error, got {other:?}"),
    }
}

#[test]
fn malformed_input_is_refused_at_the_right_offset() {
    let good = small();
    assert!(C3dFile::parse(&good).is_ok());

    assert_eq!(
        malformed(&good[..100]).1,
        Malformed::UnexpectedEof {
            what: "the 512-byte header",
            needed: 512
        }
    );

    let mut b = good.clone();
    b[1] = 0x51;
    assert_eq!(malformed(&b), (1, Malformed::BadKey { found: 0x51 }));

    let mut b = good.clone();
    b[0] = 0;
    assert_eq!(malformed(&b).0, 0);

    let mut b = good.clone();
    b[512 + 3] = 0x57;
    assert_eq!(
        malformed(&b),
        (515, Malformed::UnknownProcessor { found: 0x57 })
    );

    // The first record's next-record offset pointing backwards: an error, never a loop.
    let mut b = good.clone();
    let name_len = usize::from(b[516]);
    let off = 516 + 2 + name_len;
    b[off..off + 2].copy_from_slice(&(-20i16).to_le_bytes());
    assert_eq!(
        malformed(&b),
        (off as u64, Malformed::OffsetNotForward { next: -20 })
    );

    // A header claiming 65535 points: no frame fits in the file, so it is refused rather than
    // sized; nothing is allocated for it.
    let mut b = good.clone();
    b[2..4].copy_from_slice(&65535u16.to_le_bytes());
    let (_, kind) = malformed(&b);
    assert!(
        matches!(kind, Malformed::NoFrames { frame_size, .. } if frame_size == (65535 * 4 + 2) * 2),
        "{kind:?}"
    );

    // A parameter with dimensions 255 × 255 × 255 in a small file.
    let mut b = good.clone();
    let f = C3dFile::parse(&good).expect("parses");
    let p = f.parameters().parameters().next().expect("a parameter");
    let dims_at = p.data_offset - p.dims.len() - 1;
    b[dims_at] = 3;
    b[dims_at + 1..dims_at + 4].copy_from_slice(&[255, 255, 255]);
    let (offset, kind) = malformed(&b);
    assert!(
        matches!(kind, Malformed::RecordTruncated { .. }),
        "{kind:?}"
    );
    assert_eq!(offset as usize, p.span.start);

    // Every error message names its offset.
    let msg = C3dFile::parse(&b).expect_err("error").to_string();
    assert!(msg.contains(&format!("at byte {}", p.span.start)), "{msg}");
}

/// A file with ROTATION data (its own block after the frames, floats whatever the storage),
/// built by appending the rotation block to a written file and describing it with the Editor.
fn with_rotations(frames: usize, ratio: usize, used: usize) -> Vec<u8> {
    let m = moving_points(frames);
    let mut bytes =
        to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Int16)).expect("write");
    let block = bytes.len() / 512 + 1;
    for fr in 0..frames {
        for s in 0..ratio {
            for r in 0..used {
                for k in 0..17 {
                    let v = (fr * 1000 + s * 100 + r * 20 + k) as f32;
                    bytes.extend(v.to_le_bytes());
                }
            }
        }
    }
    bytes.resize(bytes.len().next_multiple_of(512), 0);
    let f = C3dFile::parse(&bytes).expect("parses");
    let mut e = Editor::new(&f);
    let set = [
        ("DATA_START", Value::int16(block as i16)),
        ("USED", Value::int16(used as i16)),
        ("RATIO", Value::int16(ratio as i16)),
        ("RATE", Value::float(100.0 * ratio as f32)),
        ("FRAMES", Value::int16(frames as i16)),
        ("LABELS", Value::strings(&["PELVIS", "THIGH"][..used], 6)),
    ];
    for (name, value) in set {
        e.set_parameter("ROTATION", name, value).expect(name);
    }
    e.to_vec().expect("edit")
}

#[test]
fn rotation_data_is_located_and_follows_edits() {
    let bytes = with_rotations(40, 2, 2);
    let f = C3dFile::parse(&bytes).expect("parses");
    let r = *f.rotation().expect("ROTATION group");
    assert_eq!((r.used, r.ratio, r.frame_size()), (2, 2, 2 * 2 * 68));
    assert_eq!(
        f.rotation_at(7, 1, 1).map(|m| m[3]),
        Some((7000 + 100 + 20 + 3) as f32)
    );
    assert_eq!(f.rotation_at(40, 0, 0), None);

    // A crop moves the kept frames' rotations to the block after the kept frames.
    let mut e = Editor::new(&f);
    e.crop(11..=30).expect("range");
    let g_bytes = e.to_vec().expect("crop");
    let g = C3dFile::parse(&g_bytes).expect("parses");
    let gr = g.rotation().expect("ROTATION group");
    assert!(gr.data_offset >= g.layout().data_offset + g.frame_count() * g.layout().frame_size);
    for fr in 0..20 {
        assert_eq!(
            g.rotation_at(fr, 1, 0),
            f.rotation_at(fr + 10, 1, 0),
            "frame {fr}"
        );
    }
    assert_eq!(
        g.parameters()
            .get("ROTATION", "FRAMES")
            .and_then(|q| q.first_count()),
        Some(20)
    );

    // Growing the parameter section moves the data, and the rotation data with it.
    let mut e = Editor::new(&f);
    let long_note = "x".repeat(200);
    for k in 0..6 {
        e.set_parameter("NOTES", &format!("N{k}"), Value::string(&long_note))
            .expect("set");
    }
    let h_bytes = e.to_vec().expect("edit");
    let h = C3dFile::parse(&h_bytes).expect("parses");
    assert!(h.layout().data_offset > f.layout().data_offset);
    assert_eq!(h.frame_data(), f.frame_data());
    for fr in [0, 17, 39] {
        assert_eq!(h.rotation_at(fr, 0, 1), f.rotation_at(fr, 0, 1));
    }
}

/// `Editor::write_to_file` (one vectored write for whole frames, a buffered stream when
/// columns are dropped) writes the bytes `Editor::to_vec` makes, in every encoding: unchanged,
/// cropped, cropped with a point dropped, and with a parameter section that grows.
#[test]
fn write_to_file_writes_what_to_vec_does() {
    let path = std::env::temp_dir().join(format!("c3d-write-to-file-{}.c3d", std::process::id()));
    let model = moving_points(1500);
    for (processor, storage) in crate::convert::ENCODINGS {
        let bytes = to_vec(&model, &WriteOptions::new(processor, storage)).expect("write");
        let file = C3dFile::parse(&bytes).expect("parse");
        let mut crop = Editor::new(&file);
        crop.crop(file.first_frame() + 100..=file.first_frame() + 1099)
            .expect("range");
        let mut dropped = crop.clone();
        dropped.drop_points(&[0]).expect("drop");
        let mut grown = Editor::new(&file);
        let labels: Vec<String> = (0..200).map(|k| format!("LABEL{k:03}")).collect();
        grown
            .set_parameter("POINT", "EXTRA", Value::strings(&labels, 32))
            .expect("set");
        for (what, edit) in [
            ("unchanged", Editor::new(&file)),
            ("cropped", crop),
            ("point dropped", dropped),
            ("grown", grown),
        ] {
            let want = edit.to_vec().expect("to_vec");
            let mut out = std::fs::File::create(&path).expect("create");
            edit.write_to_file(&mut out).expect("write_to_file");
            drop(out);
            let got = std::fs::read(&path).expect("read back");
            assert!(
                got == want,
                "{processor:?} {storage:?} {what}: write_to_file differs"
            );
        }
    }
    let _ = std::fs::remove_file(&path);
}

/// A file laid out as a MotionMonitor file from another lab is: 16 channels at 7 samples per
/// frame (header word 10), 980 / 140 Hz, 840 frames, but header word 3 says 16 analog words
/// per frame (ANALOG:USED, not 16 × 7). `rate` is ANALOG:RATE, `frames_written` the frames in
/// the data section.
fn motion_monitor(rate: f32, frames_written: usize) -> (Vec<u8>, c3d::C3d) {
    let mut m = c3d::C3d::new(140.0);
    m.add_point("M", &vec![Some([1.0, 2.0, 3.0]); frames_written]);
    m.analog_labels = (1..=16).map(|c| format!("A{c}")).collect();
    m.analog_descriptions = vec![String::new(); 16];
    m.analog_samples_per_frame = 7;
    m.analog_scales = vec![1.0; 16];
    m.analog_offsets = vec![0; 16];
    m.analog_data = (0..frames_written * 7 * 16)
        .map(|k| (k % 1000) as f32)
        .collect();
    let mut bytes = c3d::write::to_vec(&m, &c3d::WriteOptions::default()).expect("writes");
    // POINT:FRAMES and the header's last frame claim 840 frames whatever was written.
    bytes[8..10].copy_from_slice(&840u16.to_le_bytes());
    bytes[4..6].copy_from_slice(&16u16.to_le_bytes());
    let file = c3d::C3dFile::parse(&bytes).expect("parses");
    let mut edit = c3d::Editor::new(&file);
    edit.set_parameter("ANALOG", "RATE", c3d::model::Value::float(rate))
        .expect("RATE");
    edit.set_parameter("POINT", "FRAMES", c3d::model::Value::int16(840))
        .expect("FRAMES");
    (edit.to_vec().expect("edits"), m)
}

#[test]
fn header_word_3_that_counts_only_the_channels_gives_way_to_word_10() {
    let (bytes, model) = motion_monitor(980.0, 840);
    let file = c3d::C3dFile::parse(&bytes).expect("parses");
    assert_eq!(file.header().analog_per_frame, 16);
    let a = file.analog_info();
    assert_eq!((a.channels, a.samples_per_frame, a.rate), (16, 7, 980.0));
    assert_eq!(file.frame_count(), 840);
    let w: Vec<_> = file
        .warnings()
        .iter()
        .filter(|w| w.code == c3d::WarningCode::HeaderMismatch)
        .collect();
    assert_eq!(w.len(), 1, "{:?}", file.warnings());
    assert!(
        w[0].message.contains("reading 7 samples per frame"),
        "{}",
        w[0]
    );
    // Every frame comes out right, not only every third.
    for frame in [0, 1, 2, 419, 839] {
        for sample in 0..7 {
            for channel in [0, 15] {
                assert_eq!(
                    file.frame(frame).and_then(|f| f.analog(sample, channel)),
                    model.analog_value(frame, sample, channel),
                    "frame {frame} sample {sample} channel {channel}"
                );
            }
        }
    }
}

#[test]
fn word_3_stands_where_the_rates_or_the_data_disagree_with_word_10() {
    // The rates say 6 samples per frame, or the data holds more frames than claimed: the
    // header's word 3 is read as before (1 sample per frame), with its old warning.
    for (rate, written) in [(840.0, 840), (980.0, 900)] {
        let (bytes, _) = motion_monitor(rate, written);
        let file = c3d::C3dFile::parse(&bytes).expect("parses");
        assert_eq!(file.analog_info().samples_per_frame, 1, "{rate} {written}");
        assert!(file
            .warnings()
            .iter()
            .any(|w| w.message.contains("header word 10 says 7")));
    }
}
