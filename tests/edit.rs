//! Byte-preserving edits: an unchanged write and a full-range crop reproduce every corpus file
//! byte for byte; a sub-range crop holds exactly the original's raw frames.

use c3d::{C3dFile, Editor};

use crate::util::corpus_files;

#[test]
fn unchanged_write_is_byte_identical_for_every_corpus_file() {
    crate::util::require_corpus!();
    let mut n = 0;
    for path in corpus_files() {
        let data = std::fs::read(&path).expect("file");
        let Ok(f) = C3dFile::parse(&data) else {
            continue;
        };
        let out = Editor::new(&f).to_vec().expect("write");
        assert!(out == data, "{}: unchanged write differs", path.display());
        if f.frame_count() > 0 {
            let mut e = Editor::new(&f);
            e.crop(f.first_frame()..=f.last_frame())
                .expect("full range");
            let out = e.to_vec().expect("write");
            assert!(out == data, "{}: full-range crop differs", path.display());
        }
        n += 1;
    }
    assert!(n >= 58);
}

#[test]
fn sub_range_crop_holds_exactly_the_original_frames() {
    crate::util::require_corpus!();
    for path in corpus_files() {
        let data = std::fs::read(&path).expect("file");
        let Ok(f) = C3dFile::parse(&data) else {
            continue;
        };
        if f.frame_count() < 3 {
            continue;
        }
        let name = path.display();
        let n = f.frame_count() as i64;
        let a = f.first_frame() + n / 4;
        let b = f.first_frame() + n * 3 / 4;
        let mut e = Editor::new(&f);
        e.crop(a..=b).expect("range");
        let out = e.to_vec().expect("write");
        let g =
            C3dFile::parse(&out).unwrap_or_else(|err| panic!("{name}: crop does not parse: {err}"));
        assert_eq!(g.first_frame(), a, "{name}");
        assert_eq!(g.frame_count(), (b - a + 1) as usize, "{name}");
        assert_eq!(g.last_frame(), b, "{name}");
        assert_eq!(g.point_info().labels, f.point_info().labels, "{name}");
        assert_eq!(g.analog_info().channels, f.analog_info().channels, "{name}");
        assert_eq!(
            g.analog_info().samples_per_frame,
            f.analog_info().samples_per_frame,
            "{name}"
        );
        for (k, frame) in g.frames().enumerate() {
            let orig = f.frame((a - f.first_frame()) as usize + k).expect("frame");
            assert!(
                frame.raw() == orig.raw(),
                "{name}: frame {} differs",
                frame.number()
            );
        }
        // Events outside the range are gone; those inside are kept with their times.
        let inside = |e: &&c3d::Event| e.frame >= a && e.frame <= b;
        let want: Vec<&c3d::Event> = f.events().iter().filter(inside).collect();
        let got: Vec<&c3d::Event> = g.events().iter().collect();
        assert_eq!(got, want, "{name}: events");
        // Nothing else in the parameter section moved: the same records, in order.
        let names = |f: &C3dFile<'_>| {
            f.parameters()
                .parameters()
                .map(|p| (p.group_id, p.name_lossy()))
                .collect::<Vec<_>>()
        };
        assert_eq!(names(&g), names(&f), "{name}: parameter records");
    }
}

#[test]
fn dropping_and_renaming_points_keeps_the_rest_raw() {
    crate::util::require_corpus!();
    let path = crate::util::corpus_file("c3dorg-s01-Eb015pi.c3d");
    let data = std::fs::read(path).expect("file");
    let f = C3dFile::parse(&data).expect("parses");
    let mut e = Editor::new(&f);
    e.drop_points(&[0, 2])
        .and_then(|e| e.drop_analog(&[1]))
        .and_then(|e| e.rename_point(1, "RIGHT_FOOT_2"))
        .expect("edits");
    let out = e.to_vec().expect("write");
    let g = C3dFile::parse(&out).expect("parses");
    assert_eq!(g.point_info().count, 24);
    assert_eq!(g.point_info().labels[0], "RIGHT_FOOT_2");
    assert_eq!(g.point_info().labels[1..], f.point_info().labels[3..]);
    assert_eq!(g.analog_info().channels, 15);
    assert_eq!(g.analog_info().labels[1..], f.analog_info().labels[2..]);
    for (fa, fb) in f.frames().zip(g.frames()) {
        assert_eq!(fb.point(0), fa.point(1));
        assert_eq!(fb.point(1), fa.point(3));
        assert_eq!(fb.analog(3, 0), fa.analog(3, 0));
        assert_eq!(fb.analog(3, 1), fa.analog(3, 2));
    }
}

#[test]
fn set_parameter_changes_one_record_only() {
    crate::util::require_corpus!();
    let path = crate::util::corpus_file("c3dorg-s01-Eb015vi.c3d");
    let data = std::fs::read(path).expect("file");
    let f = C3dFile::parse(&data).expect("parses");
    let mut e = Editor::new(&f);
    e.set_parameter("POINT", "UNITS", c3d::model::Value::string("m"))
        .and_then(|e| e.set_parameter("SUBJECT", "NAME", c3d::model::Value::string("rower01")))
        .and_then(|e| e.set_parameter("SESSION", "NOTE", c3d::model::Value::string("erg, 20 spm")))
        .expect("set");
    let out = e.to_vec().expect("write");
    let g = C3dFile::parse(&out).expect("parses");
    assert_eq!(g.point_info().units, "m");
    assert_eq!(
        g.parameters()
            .get("SUBJECT", "NAME")
            .and_then(|p| p.string())
            .as_deref(),
        Some("rower01")
    );
    assert_eq!(
        g.parameters()
            .get("SESSION", "NOTE")
            .and_then(|p| p.string())
            .as_deref(),
        Some("erg, 20 spm")
    );
    assert_eq!(g.frame_data(), f.frame_data());
    // One new group and one new parameter; every other record as it was.
    assert_eq!(
        g.parameters().records.len(),
        f.parameters().records.len() + 2
    );
    assert!(f.parameters().group("SESSION").is_none());
}

/// `write_to_file` (long runs written straight from the map) writes exactly what `to_vec`
/// does, for every corpus file opened as the CLI opens it: unchanged, cropped, and with
/// columns dropped.
#[test]
fn write_to_file_writes_what_to_vec_does() {
    crate::util::require_corpus!();
    let dir = crate::util::TempDir::new("write-to-file");
    let out_path = dir.0.join("out.c3d");
    let mut n = 0;
    for path in corpus_files() {
        let data = c3d::FileData::open(&path).expect("open");
        let Ok(f) = data.parse() else {
            continue;
        };
        let name = path.display();
        let mut edits = vec![Editor::new(&f)];
        if f.frame_count() >= 3 {
            let k = f.frame_count() as i64;
            let mut e = Editor::new(&f);
            e.crop(f.first_frame() + k / 4..=f.first_frame() + k * 3 / 4)
                .expect("range");
            edits.push(e.clone());
            if f.point_info().count > 1 {
                e.drop_points(&[0]).expect("drop");
                edits.push(e);
            }
        }
        for e in &edits {
            let want = e.to_vec().expect("write");
            let mut file = std::fs::File::create(&out_path).expect("create");
            e.write_to_file(&mut file).expect("write to file");
            drop(file);
            let got = std::fs::read(&out_path).expect("read back");
            assert!(got == want, "{name}: write_to_file differs from to_vec");
        }
        n += 1;
    }
    assert!(n >= 58);
}

/// PhaseSpace's sample has no parameter record at all (no POINT:FRAMES, no POINT:DATA_START):
/// the header alone tells the range and the data start, and a crop keeps it so.
#[test]
fn a_crop_of_the_phasespace_file_without_parameters_is_told_by_its_header() {
    crate::util::require_corpus!();
    let path = crate::util::corpus_file("c3dorg-s20-phasespace_sample.c3d");
    let data = std::fs::read(path).expect("file");
    let f = C3dFile::parse(&data).expect("parses");
    assert_eq!(f.parameters().records.len(), 0);
    assert_eq!((f.first_frame(), f.frame_count()), (1, 701));
    let mut e = Editor::new(&f);
    e.crop(100..=199).expect("range");
    let out = e.to_vec().expect("write");
    let word = |at: usize| u16::from_le_bytes([out[at], out[at + 1]]);
    // Header words 4, 5 and 9: the new range, the data where it was.
    assert_eq!((word(6), word(8), word(16)), (100, 199, 3));
    // The parameter block is copied as it was: nothing to change, nothing added.
    assert_eq!(out[512..1024], data[512..1024]);
    let g = C3dFile::parse(&out).expect("crop parses");
    assert_eq!(
        (g.first_frame(), g.last_frame(), g.frame_count()),
        (100, 199, 100)
    );
    assert_eq!(g.parameters().records.len(), 0);
    assert_eq!(g.point_info().count, 40);
    for (k, frame) in g.frames().enumerate() {
        assert!(frame.raw() == f.frame(99 + k).expect("frame").raw());
    }
    // `c3dcut crop` writes those bytes, and `info --json` reads them back so.
    let dir = crate::util::TempDir::new("phasespace-crop");
    let target = dir.0.join("crop.c3d");
    let source = crate::util::corpus_file("c3dorg-s20-phasespace_sample.c3d");
    let (src, dst) = (
        source.to_str().expect("path"),
        target.to_str().expect("path"),
    );
    let run = crate::util::run(&["crop", src, "--frames", "100..199", "-o", dst]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(std::fs::read(&target).expect("read") == out);
    let info = crate::util::run_json(&["info", "--json", dst]);
    assert_eq!(
        (
            &info["first_frame"],
            &info["last_frame"],
            &info["frame_count"]
        ),
        (&100.into(), &199.into(), &100.into())
    );
}
