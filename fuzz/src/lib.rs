//! The properties the fuzz targets check: one function per target, shared by the cargo-fuzz
//! targets in `fuzz/fuzz_targets/` and by `crates/c3d/tests/in_memory/fuzz_replay.rs`.
//!
//! The replay test compiles this very file into the c3d crate's tests with `#[path]`, so that
//! every committed input is checked by plain `cargo test` on stable, without libFuzzer. That is
//! why it depends on nothing but `std` and `c3d`, is a single file with no crate-level
//! attributes, and never names `crate::`.
//!
//! Each function takes the fuzzer's bytes and panics (`assert!`) when its property fails;
//! otherwise it returns how far the input got ([`Outcome`]), so the replay test can insist
//! that the seeds exercise the whole property, not just the parser's rejection path.

use c3d::write::{to_vec, WriteOptions};
use c3d::{C3d, C3dFile, Editor, Frame, Limits, Point, Processor, Storage};

/// How far an input got through a target's property.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The reader refused the input with an error (or, for [`crop`], the input is too short
    /// to hold the range selector, or its frames cannot be numbered in 32 bits): only "no
    /// panic" was checked.
    Rejected,
    /// The file parsed, but the writer refused the model with an error (allowed: a
    /// [`c3d::WriteError`] is the documented way to refuse), so the write-dependent half of
    /// the property was not reached.
    Unwritable,
    /// The property was checked in full.
    Checked,
}

/// Limits tight enough that no small input makes a target allocate much: the fuzzer looks
/// for panics, hangs and huge allocations the file's length does not already bound.
pub const LIMITS: Limits = Limits {
    max_parameter_records: 1024,
    max_points: 256,
    max_analog_channels: 256,
    max_empty_frames: 4096,
};

/// Bytes in front of a [`crop`] input that choose the frame range (two little-endian `u16`s).
pub const CROP_SELECTOR_LEN: usize = 4;

/// The three processor encodings, in the order [`encodings_agree`] writes them.
pub const PROCESSORS: [Processor; 3] = [Processor::Intel, Processor::Dec, Processor::Mips];

/// `parse`: any bytes either make [`C3dFile::parse_with`] (under [`LIMITS`]) return an error,
/// or give a file on which every accessor works without panicking and the views agree:
///
/// - every parameter's data slice is the file's bytes at its `data_offset`, its typed
///   accessors answer exactly for its type with one value per stored element, and every group
///   and parameter with an ASCII name is found again by name;
/// - the frames fit the file, `frames()` yields exactly `frame_count()` frames of
///   `frame_size` bytes, the same as `frame(i)`, and each decodes every point and analog
///   sample, one value per call agreeing with the bulk calls;
/// - `trajectory(j)`, `trajectories(..)`, `analog_channel(c)` and `analog_frame_means(c)`
///   agree with the frame-by-frame values;
/// - every label is found again by `point_index` / `analog_index`;
/// - events, header events, warnings, the rotation info and the error text all format.
pub fn parse(data: &[u8]) -> Outcome {
    let f = match C3dFile::parse_with(data, &LIMITS) {
        Ok(f) => f,
        Err(e) => {
            // The message and the offset are part of the error's contract too.
            let _ = e.to_string();
            let _ = e.offset();
            return Outcome::Rejected;
        }
    };
    walk_parameters(&f);
    walk_frames(&f);
    for e in f.events() {
        let _ = format!("{e:?} {}", e.source.name());
    }
    let four = f.header().four_char_event_labels();
    let _ = f.header().has_label_range();
    for e in f.header().used_events() {
        let _ = e.label_lossy(four);
    }
    for w in f.warnings() {
        let _ = format!("{w} {}", w.code.as_str());
    }
    let _ = format!("{:?} {:?}", f.rotation(), f.header());
    walk_forces(&f);
    Outcome::Checked
}

/// The force plates: each listed, and computed (with the baseline too) to values for every
/// sample read, or a one-line error.
fn walk_forces(f: &C3dFile<'_>) {
    for p in f.force_plates() {
        let _ = format!("{p:?}");
    }
    let samples = f.frame_count() * f.analog_info().samples_per_frame;
    for baseline in [false, true] {
        let options = c3d::forces::ForceOptions {
            baseline,
            ..c3d::forces::ForceOptions::default()
        };
        match c3d::forces::compute(f, &options) {
            Ok(out) => {
                for p in &out.plates {
                    assert_eq!(p.force.len(), samples, "one force per sample");
                }
            }
            Err(e) => assert!(!e.to_string().contains('\n'), "one line: {e}"),
        }
    }
}

/// Every group and parameter accessor, with the invariants of the borrowed records.
fn walk_parameters(f: &C3dFile<'_>) {
    let bytes = f.bytes();
    let ps = f.parameters();
    let _ = ps.block_count();
    for r in &ps.records {
        let span = r.span();
        assert!(
            span.start < span.end && span.start < bytes.len(),
            "record span {span:?} in a {}-byte file",
            bytes.len()
        );
    }
    for g in ps.groups() {
        let name = g.name_lossy();
        let _ = g.description_lossy();
        assert!(
            ps.group_name(g.id).is_some(),
            "group {name:?} (id {}) is not found by its id",
            g.id
        );
        if name.is_ascii() {
            let found = ps.group(&name);
            assert!(
                found.is_some_and(|h| h.name_lossy().eq_ignore_ascii_case(&name)),
                "group {name:?} is not found by its name"
            );
        }
        let _ = ps.parameters_of(g.id).count();
    }
    for p in ps.parameters() {
        let name = p.name_lossy();
        let _ = p.description_lossy();
        let _ = p.processor();
        let _ = p.dimensions();
        assert!(
            bytes.get(p.data_offset..p.data_offset + p.data.len()) == Some(p.data),
            "parameter {name:?}: its data is not the file's bytes at offset {}",
            p.data_offset
        );
        let n = p.element_count();
        assert_eq!(
            n,
            p.data.len() / p.data_type.size(),
            "parameter {name:?}: element count"
        );
        let is = |t: c3d::DataType| p.data_type == t;
        assert_eq!(
            p.i16s().map(|v| v.len()),
            is(c3d::DataType::Int16).then_some(n)
        );
        assert_eq!(
            p.u16s().map(|v| v.len()),
            is(c3d::DataType::Int16).then_some(n)
        );
        assert_eq!(
            p.f32s().map(|v| v.len()),
            is(c3d::DataType::Float).then_some(n)
        );
        let numbers = p.numbers();
        assert_eq!(
            numbers.as_ref().map(Vec::len),
            (!is(c3d::DataType::Char)).then_some(n),
            "parameter {name:?}: numbers()"
        );
        assert_eq!(
            p.first_number().map(f64::to_bits),
            numbers.and_then(|v| v.first().map(|x| x.to_bits())),
            "parameter {name:?}: first_number()"
        );
        let _ = p.first_count();
        assert_eq!(p.strings().is_some(), is(c3d::DataType::Char));
        assert_eq!(p.string().is_some(), is(c3d::DataType::Char));
        if let Some(group) = ps.groups().find(|g| g.id == p.group_id) {
            let group = group.name_lossy();
            if group.is_ascii() && name.is_ascii() {
                assert!(
                    ps.get(&group, &name).is_some(),
                    "parameter {group}:{name} is not found by its name"
                );
                let _ = ps.strings_continued(&group, &name);
                let _ = ps.numbers_continued(&group, &name);
            }
        }
    }
}

/// Every frame, point, sample, trajectory and channel, checked against each other.
fn walk_frames(f: &C3dFile<'_>) {
    let layout = *f.layout();
    let pc = f.point_info().count;
    let (ch, spf) = (f.analog_info().channels, f.analog_info().samples_per_frame);
    let words = ch * spf;
    let end = layout
        .frame_size
        .checked_mul(layout.frame_count)
        .and_then(|n| n.checked_add(layout.data_offset));
    assert!(
        layout.frame_size == 0 || end.is_some_and(|e| e <= f.bytes().len()),
        "{} frames of {} bytes from offset {} do not fit {} bytes",
        layout.frame_count,
        layout.frame_size,
        layout.data_offset,
        f.bytes().len()
    );
    assert!(f.last_frame() >= f.first_frame());

    let frames = f.frames();
    assert_eq!(frames.len(), f.frame_count(), "frames().len()");
    let mut points: Vec<Point> = Vec::with_capacity(f.frame_count() * pc);
    let mut analog: Vec<f64> = Vec::with_capacity(f.frame_count() * words);
    let mut buf = vec![Point::default(); pc];
    let mut values = vec![0f64; words];
    let mut raw = vec![0f32; words];
    let mut n = 0;
    for (i, frame) in frames.enumerate() {
        assert_eq!(frame.index(), i);
        assert_eq!(frame.raw().len(), layout.frame_size, "frame {i}: size");
        let again = f.frame(i).map(|g: Frame<'_>| g.raw());
        assert!(again == Some(frame.raw()), "frame {i}: frame(i) differs");
        assert_eq!(frame.points_into(&mut buf), pc, "frame {i}: points_into");
        for (j, p) in buf.iter().enumerate() {
            assert!(
                frame.point(j).is_some_and(|q| same_point(&q, p)),
                "frame {i}: point({j}) differs from points_into"
            );
        }
        assert!(frame.point(pc).is_none());
        assert_eq!(
            frame.analog_into(&mut values),
            words,
            "frame {i}: analog_into"
        );
        assert_eq!(
            frame.analog_raw_into(&mut raw),
            words,
            "frame {i}: analog_raw_into"
        );
        for s in 0..spf {
            for c in 0..ch {
                let one = frame.analog(s, c).map(f64::to_bits);
                assert_eq!(
                    one,
                    Some(values[s * ch + c].to_bits()),
                    "frame {i}: analog({s}, {c})"
                );
            }
        }
        assert!(frame.analog(spf, 0).is_none() && frame.analog(0, ch).is_none());
        let _ = frame.number();
        points.extend_from_slice(&buf);
        analog.extend_from_slice(&values);
        n += 1;
    }
    assert_eq!(n, f.frame_count(), "frames yielded");
    assert!(f.frame(n).is_none());

    for j in 0..pc {
        let t = f.trajectory(j);
        assert_eq!(t.len(), n, "trajectory({j}) length");
        for (i, pos) in t.iter().enumerate() {
            assert_eq!(
                *pos,
                points[i * pc + j].position(),
                "trajectory({j}) at frame {i}"
            );
        }
    }
    assert!(f.trajectory(pc).is_empty());
    // Several points in one pass, in any order, repeated or out of range.
    let picks = [
        pc.saturating_sub(1),
        0,
        pc,
        pc.saturating_sub(1),
        usize::MAX,
    ];
    for (k, t) in f.trajectories(&picks).iter().enumerate() {
        assert!(*t == f.trajectory(picks[k]), "trajectories({picks:?})[{k}]");
    }
    for c in 0..ch {
        let means = f.analog_frame_means(c);
        assert_eq!(means.len(), n, "analog_frame_means({c}) length");
        for (i, m) in means.iter().enumerate() {
            let finite: Vec<f64> = (0..spf)
                .map(|s| analog[(i * spf + s) * ch + c])
                .filter(|v| v.is_finite())
                .collect();
            if finite.is_empty() {
                assert!(m.is_nan(), "analog_frame_means({c})[{i}]: no finite sample");
            } else {
                let want = finite.iter().sum::<f64>() / finite.len() as f64;
                assert!(
                    m.to_bits() == want.to_bits() || (m - want).abs() <= 1e-9 * want.abs(),
                    "analog_frame_means({c})[{i}]: {m} vs {want}"
                );
            }
        }
    }
    assert!(f.analog_frame_means(ch).is_empty());
    for c in 0..ch {
        let v = f.analog_channel(c);
        assert_eq!(v.len(), n * spf, "analog_channel({c}) length");
        for (k, x) in v.iter().enumerate() {
            let (i, s) = (k / spf, k % spf);
            let want = analog[(i * spf + s) * ch + c];
            assert_eq!(x.to_bits(), want.to_bits(), "analog_channel({c})[{k}]");
        }
    }
    assert!(f.analog_channel(ch).is_empty());

    let labels = &f.point_info().labels;
    assert_eq!(labels.len(), pc, "point labels");
    for l in labels {
        let k = f.point_index(l);
        assert!(
            k.is_some_and(|k| labels[k] == *l),
            "point label {l:?} is not found"
        );
    }
    let labels = &f.analog_info().labels;
    assert_eq!(labels.len(), ch, "analog labels");
    for l in labels {
        let k = f.analog_index(l);
        assert!(
            k.is_some_and(|k| labels[k] == *l),
            "analog label {l:?} is not found"
        );
    }
}

/// Two decoded points are the same sample (bitwise, so that NaN equals NaN).
fn same_point(a: &Point, b: &Point) -> bool {
    let bits = |p: &Point| {
        (
            p.x.to_bits(),
            p.y.to_bits(),
            p.z.to_bits(),
            p.residual.to_bits(),
            p.cameras,
        )
    };
    bits(a) == bits(b)
}

/// Every point of every frame, frame by frame.
fn all_points(f: &C3dFile<'_>) -> Vec<Point> {
    let pc = f.point_info().count;
    let mut out = Vec::with_capacity(f.frame_count() * pc);
    let mut buf = vec![Point::default(); pc];
    for frame in f.frames() {
        let n = frame.points_into(&mut buf);
        out.extend_from_slice(&buf[..n]);
    }
    out
}

/// `roundtrip`: for any file the reader accepts,
///
/// - an [`Editor`] with no edits writes the input back byte for byte;
/// - the owned model ([`C3d::from_file`]) written in the file's own processor and storage
///   either fails with a [`c3d::WriteError`] or gives a file that parses with the same frame
///   count, point and analog labels, and, point by point, the same validity; valid points keep
///   their camera masks and coordinates (exactly in float32, within half the written scale in
///   int16).
pub fn roundtrip(data: &[u8]) -> Outcome {
    let Ok(f) = C3dFile::parse_with(data, &LIMITS) else {
        return Outcome::Rejected;
    };
    let same = Editor::new(&f)
        .to_vec()
        .unwrap_or_else(|e| panic!("an unedited write fails: {e}"));
    assert!(
        same == data,
        "an unedited write changes the file: {} bytes in, {} out, first difference at {:?}",
        data.len(),
        same.len(),
        data.iter().zip(&same).position(|(a, b)| a != b)
    );

    let model = C3d::from_file(&f);
    let options = WriteOptions::new(f.processor(), f.storage());
    let Ok(bytes) = to_vec(&model, &options) else {
        return Outcome::Unwritable;
    };
    let g = C3dFile::parse(&bytes)
        .unwrap_or_else(|e| panic!("the model written as {options:?} does not parse: {e}"));
    assert_eq!(g.processor(), f.processor(), "processor");
    assert_eq!(g.storage(), f.storage(), "storage");
    assert_eq!(g.frame_count(), f.frame_count(), "frame count");
    assert_eq!(g.point_info().labels, f.point_info().labels, "point labels");
    assert_eq!(
        g.analog_info().labels,
        f.analog_info().labels,
        "analog labels"
    );
    let (a, b) = (all_points(&f), all_points(&g));
    assert_eq!(a.len(), b.len(), "points");
    let pc = f.point_info().count.max(1);
    let step = g.point_info().scale.abs();
    for (k, (p, q)) in a.iter().zip(&b).enumerate() {
        let at = format!("frame {}, point {}", k / pc, k % pc);
        assert_eq!(
            p.is_valid(),
            q.is_valid(),
            "{at}: validity ({p:?} vs {q:?})"
        );
        if !p.is_valid() {
            continue;
        }
        assert_eq!(p.cameras, q.cameras, "{at}: cameras");
        for (x, y) in [(p.x, q.x), (p.y, q.y), (p.z, q.z)] {
            let ok = match f.storage() {
                Storage::Float32 => x == y,
                // Half the int16 step, plus the rounding of the float multiply that scales it.
                Storage::Int16 => {
                    (x - y).abs() <= step / 2.0 + 4.0 * f32::EPSILON * x.abs().max(y.abs())
                }
            };
            assert!(ok, "{at}: coordinate {x} became {y} (int16 step {step})");
        }
    }
    Outcome::Checked
}

/// What a float32 coordinate becomes through DEC: VAX F-float holds nothing smaller in
/// magnitude than 2^-128, which the writer documents it writes as zero.
fn through_dec(x: f32) -> f32 {
    if x.abs() < f32::from_bits(1 << 21) {
        0.0
    } else {
        x
    }
}

/// `encodings_agree`: for any file the reader accepts, when its model writes as Intel, DEC and
/// MIPS float32 without error, the three files parse to the same frame count, labels and
/// points: the same validity, and for valid points the same camera masks, residuals and
/// coordinates (DEC's holding zero where VAX F-float cannot go below 2^-128).
pub fn encodings_agree(data: &[u8]) -> Outcome {
    let Ok(f) = C3dFile::parse_with(data, &LIMITS) else {
        return Outcome::Rejected;
    };
    let model = C3d::from_file(&f);
    let mut written = Vec::with_capacity(PROCESSORS.len());
    for p in PROCESSORS {
        match to_vec(&model, &WriteOptions::new(p, Storage::Float32)) {
            Ok(bytes) => written.push((p, bytes)),
            Err(_) => return Outcome::Unwritable,
        }
    }
    let files: Vec<(Processor, C3dFile<'_>)> = written
        .iter()
        .map(|(p, bytes)| {
            let g = C3dFile::parse(bytes)
                .unwrap_or_else(|e| panic!("the model written as {p} float32 does not parse: {e}"));
            (*p, g)
        })
        .collect();
    let (_, intel) = &files[0];
    let reference = all_points(intel);
    for (p, g) in &files {
        assert_eq!(g.processor(), *p, "{p}: processor");
        assert_eq!(g.storage(), Storage::Float32, "{p}: storage");
        assert_eq!(g.frame_count(), intel.frame_count(), "{p}: frame count");
        assert_eq!(
            g.point_info().labels,
            intel.point_info().labels,
            "{p}: point labels"
        );
        assert_eq!(
            g.analog_info().labels,
            intel.analog_info().labels,
            "{p}: analog labels"
        );
        let points = all_points(g);
        assert_eq!(points.len(), reference.len(), "{p}: points");
        let pc = intel.point_info().count.max(1);
        for (k, (a, b)) in reference.iter().zip(&points).enumerate() {
            let at = format!("{p}: frame {}, point {}", k / pc, k % pc);
            assert_eq!(
                a.is_valid(),
                b.is_valid(),
                "{at}: validity ({a:?} vs {b:?})"
            );
            if !a.is_valid() {
                continue;
            }
            assert_eq!(a.cameras, b.cameras, "{at}: cameras");
            let want = |x: f32| {
                if *p == Processor::Dec {
                    through_dec(x)
                } else {
                    x
                }
            };
            assert_eq!(b.residual, want(a.residual), "{at}: residual");
            for (x, y) in [(a.x, b.x), (a.y, b.y), (a.z, b.z)] {
                assert_eq!(y, want(x), "{at}: coordinate (Intel has {x})");
            }
        }
    }
    Outcome::Checked
}

/// The frame range a [`crop`] selector picks among `n > 0` frames: 0-based first index and
/// length, both in range.
pub fn crop_range(selector: [u8; CROP_SELECTOR_LEN], n: usize) -> (usize, usize) {
    let a = usize::from(u16::from_le_bytes([selector[0], selector[1]]));
    let b = usize::from(u16::from_le_bytes([selector[2], selector[3]]));
    let i0 = a % n;
    (i0, 1 + b % (n - i0))
}

/// `crop`: the input is a range selector ([`CROP_SELECTOR_LEN`] bytes, see [`crop_range`])
/// followed by a file. When the file parses, cropping it with [`Editor::frames`] to the chosen
/// frames either fails with a [`c3d::WriteError`] or writes a file that parses, numbers its
/// first frame as chosen, and holds exactly the chosen frames, raw byte for byte, with the
/// same point labels and analog layout. A file with no frames refuses every range.
pub fn crop(data: &[u8]) -> Outcome {
    let Some((selector, file)) = data.split_first_chunk::<CROP_SELECTOR_LEN>() else {
        return Outcome::Rejected;
    };
    let Ok(f) = C3dFile::parse_with(file, &LIMITS) else {
        return Outcome::Rejected;
    };
    let n = f.frame_count();
    if n == 0 {
        let first = i64::from(u16::from_le_bytes([selector[0], selector[1]]));
        let last = first + i64::from(u16::from_le_bytes([selector[2], selector[3]]));
        assert!(
            Editor::new(&f).crop(first..=last).is_err(),
            "a file without frames accepts the range {first}..{last}"
        );
        return Outcome::Checked;
    }
    let (i0, len) = crop_range(*selector, n);
    let base = f.first_frame();
    let (first, last) = (base + i0 as i64, base + (i0 + len - 1) as i64);
    if f.first_frame() + n as i64 - 1 > i64::from(u32::MAX) {
        // Frame numbers past u32::MAX cannot be written (the header's and TRIAL's fields are
        // unsigned 32-bit): the Editor refuses such a crop.
        return Outcome::Rejected;
    }
    let mut e = Editor::new(&f);
    if let Err(err) = e.crop(first..=last) {
        panic!(
            "the range {first}..{last} of frames {}..{} is refused: {err}",
            f.first_frame(),
            f.last_frame()
        );
    }
    let Ok(out) = e.to_vec() else {
        return Outcome::Unwritable;
    };
    // Under the limits the input was read with: a full-range crop is the input itself, whose
    // claimed count (of empty frames, say) may pass a limit that read fewer frames.
    let g = C3dFile::parse_with(&out, &LIMITS)
        .unwrap_or_else(|err| panic!("the crop to {first}..{last} does not parse: {err}"));
    assert_eq!(g.first_frame(), first, "first frame of the crop");
    assert_eq!(
        g.frame_count(),
        len,
        "frames in the crop to {first}..{last}"
    );
    assert_eq!(g.last_frame(), last, "last frame of the crop");
    assert_eq!(g.point_info().labels, f.point_info().labels, "point labels");
    assert_eq!(
        g.analog_info().channels,
        f.analog_info().channels,
        "analog channels"
    );
    assert_eq!(
        g.analog_info().samples_per_frame,
        f.analog_info().samples_per_frame,
        "analog samples per frame"
    );
    assert_eq!(g.layout().frame_size, f.layout().frame_size, "frame size");
    for (k, frame) in g.frames().enumerate() {
        let orig = f.frame(i0 + k).map(|o| o.raw());
        assert!(
            orig == Some(frame.raw()),
            "frame {} of the crop differs from the original's",
            frame.number()
        );
    }
    Outcome::Checked
}

/// A target's property: the fuzzer's bytes in, how far they got out; panics when it fails.
pub type Target = fn(&[u8]) -> Outcome;

/// Every target by name, as `fuzz_targets/<name>.rs` calls it.
pub const TARGETS: [(&str, Target); 4] = [
    ("parse", parse),
    ("roundtrip", roundtrip),
    ("encodings_agree", encodings_agree),
    ("crop", crop),
];
