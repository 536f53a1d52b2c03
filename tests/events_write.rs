//! Writing events with the Editor (issue 23): on every corpus file, the written file reads
//! back with the file's own events and the new ones, and every byte outside the EVENT group,
//! the header's event block, the parameter block count, header word 9 and POINT:DATA_START is
//! the input's.

use c3d::edit::NewEvent;
use c3d::params::Parameters;
use c3d::{spec, C3dFile, Editor, EventSource};

use crate::util::corpus_files;

/// The header bytes an event edit may change: word 9 (data start) and the event block from
/// word 151 (the count) to the end of the labels.
fn header_may_change(at: usize) -> bool {
    let h = spec::header::DATA_START..spec::header::DATA_START + 2;
    let ev = spec::header::EVENT_COUNT..spec::header::EVENT_LABELS + 4 * spec::HEADER_EVENTS;
    h.contains(&at) || ev.contains(&at)
}

/// Every parameter but the EVENT group's and POINT:DATA_START, as (group, name, type, dims,
/// data, description, locked), in order.
type Row = (String, String, i8, Vec<u8>, Vec<u8>, Vec<u8>, bool);

fn kept_parameters(p: &Parameters<'_>) -> Vec<Row> {
    p.parameters()
        .filter_map(|q| {
            let group = p.group_name(q.group_id).map(c3d_text).unwrap_or_default();
            let name = q.name_lossy();
            let skip = group == "EVENT" || (group == "POINT" && name == "DATA_START");
            (!skip).then(|| {
                (
                    group,
                    name,
                    q.data_type.code(),
                    q.dims.to_vec(),
                    q.data.to_vec(),
                    q.description.to_vec(),
                    q.locked,
                )
            })
        })
        .collect()
}

fn c3d_text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).trim().to_ascii_uppercase()
}

/// Three events inside the file's frames: a Left Foot Strike, a Right Foot Off and a Catch.
fn three_events(f: &C3dFile<'_>) -> Vec<NewEvent> {
    let clock = f.clock();
    let n = f.frame_count() as i64;
    let at = |k: i64| clock.time(f.first_frame() + n * k / 4) + 0.25 / clock.rate().max(1.0);
    vec![
        NewEvent::new("Foot Strike", "Left", at(1)),
        NewEvent::new("Foot Off", "Right", at(2)),
        NewEvent::new("Catch", "General", at(3)),
    ]
}

/// Checks the bytes `out` keeps of `data` (see the module's doc).
pub(crate) fn check_unchanged(
    name: &str,
    data: &[u8],
    f: &C3dFile<'_>,
    out: &[u8],
    g: &C3dFile<'_>,
) {
    for at in 0..spec::HEADER_SIZE {
        if !header_may_change(at) {
            assert_eq!(out[at], data[at], "{name}: header byte {at} changed");
        }
    }
    let (p0, q0) = (f.parameters().offset, g.parameters().offset);
    assert_eq!(p0, q0, "{name}: parameter section moved");
    assert_eq!(
        data[spec::HEADER_SIZE..p0],
        out[spec::HEADER_SIZE..q0],
        "{name}"
    );
    for k in [0, 1, 3] {
        assert_eq!(
            data[p0 + k],
            out[q0 + k],
            "{name}: parameter prefix byte {k}"
        );
    }
    assert_eq!(
        kept_parameters(f.parameters()),
        kept_parameters(g.parameters()),
        "{name}: a parameter outside EVENT changed"
    );
    let (a, b) = (f.layout().data_offset, g.layout().data_offset);
    let len = f.frame_count() * f.layout().frame_size;
    assert!(
        data[a..a + len] == out[b..b + len],
        "{name}: frame bytes changed"
    );
    assert!(
        data[a + len..] == out[b + len..],
        "{name}: bytes after the frames changed"
    );
}

/// `--replace` of Foot Strike on a corpus file: the new strike is the only one left, every
/// other event is kept, and the bytes outside the events are the input's.
fn check_replace(name: &str, data: &[u8], f: &C3dFile<'_>, new: &[NewEvent]) {
    let mut e = Editor::new(f);
    e.replace_event_labels(&["FOOT STRIKE"]).unwrap();
    e.add_events(&new[..1]).unwrap();
    let out = e.to_vec().unwrap();
    let g = C3dFile::parse(&out).unwrap_or_else(|err| panic!("{name}: {err}"));
    check_unchanged(name, data, f, &out, &g);
    let strike = |x: &C3dFile<'_>| {
        x.events()
            .iter()
            .filter(|e| e.source == EventSource::Parameters)
            .filter(|e| e.label.eq_ignore_ascii_case("foot strike"))
            .count()
    };
    let others = |x: &C3dFile<'_>| x.events().len() - strike(x);
    assert_eq!(strike(&g), 1, "{name}");
    let header_gone = f
        .header()
        .used_events()
        .iter()
        .filter(|h| {
            h.label_lossy(f.header().four_char_event_labels())
                .eq_ignore_ascii_case("foot")
        })
        .count();
    assert_eq!(others(&g), others(f) - header_gone, "{name}");
}

#[test]
fn written_events_read_back_and_leave_every_other_byte() {
    crate::util::require_corpus!();
    let mut n = 0;
    for path in corpus_files() {
        let data = std::fs::read(&path).expect("file");
        let Ok(f) = C3dFile::parse(&data) else {
            continue;
        };
        if f.frame_count() == 0 || f.clock().rate() <= 0.0 {
            continue;
        }
        let name = path.display().to_string();
        let new = three_events(&f);
        let own = f
            .events()
            .iter()
            .filter(|e| e.source == EventSource::Parameters)
            .count();
        let mut e = Editor::new(&f);
        match e.add_events(&new) {
            Ok(_) => {}
            Err(c3d::WriteError::TooManyEvents { events }) => {
                assert!(events > c3d::edit::MAX_EVENTS, "{name}");
                continue;
            }
            Err(err) => panic!("{name}: {err}"),
        }
        let out = e.to_vec().unwrap_or_else(|err| panic!("{name}: {err}"));
        let g = C3dFile::parse(&out).unwrap_or_else(|err| panic!("{name}: {err}"));
        check_unchanged(&name, &data, &f, &out, &g);
        let back: Vec<_> = g
            .events()
            .iter()
            .filter(|e| e.source == EventSource::Parameters)
            .cloned()
            .collect();
        assert_eq!(back.len(), own + 3, "{name}");
        for want in &new {
            // Within 0.1 ms: the seconds are a float32 under a minute.
            let found = back.iter().any(|e| {
                e.label == want.label
                    && e.context == want.context
                    && (e.time_s - want.time_s).abs() < 1e-4
            });
            assert!(found, "{name}: {want:?} not read back");
        }
        // The header's events are the input's.
        let he = |x: &C3dFile<'_>| x.header().used_events().to_vec();
        assert_eq!(he(&f), he(&g), "{name}");
        check_replace(&name, &data, &f, &new);
        n += 1;
    }
    eprintln!("events written into {n} corpus files");
    assert!(n >= 50, "{n} files");
}

#[test]
fn replace_removes_the_label_everywhere_and_only_it() {
    let data = std::fs::read(crate::util::sample_path()).expect("sample");
    let f = C3dFile::parse(&data).unwrap();
    let catches = f.events().iter().filter(|e| e.label == "Catch").count();
    assert!(catches > 0 && f.header().used_events().len() == catches);
    let mut e = Editor::new(&f);
    e.replace_event_labels(&["catch"]).unwrap();
    e.add_events(&[NewEvent::new("Catch", "General", 2.0)])
        .unwrap();
    let out = e.to_vec().unwrap();
    let g = C3dFile::parse(&out).unwrap();
    let labels: Vec<(String, String, i64)> = g
        .events()
        .iter()
        .map(|e| (e.label.clone(), e.source.name().to_string(), e.frame))
        .collect();
    assert_eq!(labels, [("Catch".into(), "parameters".into(), 201)]);
    assert_eq!(g.header().event_count, 0);
    assert!(!out[spec::header::EVENT_LABELS..][..72]
        .windows(4)
        .any(|w| w == b"Catc"));
    check_unchanged("sample", &data, &f, &out, &g);
}

#[test]
fn the_group_is_written_as_vicon_writes_it() {
    let data = std::fs::read(crate::util::sample_path()).expect("sample");
    let f = C3dFile::parse(&data).unwrap();
    let mut e = Editor::new(&f);
    let mut off = NewEvent::new("Foot Off", "Right", 61.5);
    off.description = "The instant the toe leaves the ground".into();
    e.add_events(&[NewEvent::new("Foot Strike", "Left", 0.5), off])
        .unwrap();
    let out = e.to_vec().unwrap();
    let g = C3dFile::parse(&out).unwrap();
    let p = g.parameters();
    let get = |n: &str| p.get("EVENT", n).unwrap_or_else(|| panic!("EVENT:{n}"));
    assert_eq!(get("USED").data_type, c3d::DataType::Int16);
    assert_eq!(get("USED").first_count(), Some(5));
    assert_eq!(get("TIMES").dims, [2, 5]);
    let times = get("TIMES").f32s().unwrap();
    assert_eq!(times[6..], [0.0, 0.5, 1.0, 1.5]);
    assert_eq!(get("ICON_IDS").i16s().unwrap(), [0, 0, 0, 1, 2]);
    assert_eq!(get("GENERIC_FLAGS").i16s().unwrap(), [0; 5]);
    // Character arrays as wide as their longest entry.
    assert_eq!(get("LABELS").dims, [11, 5]);
    assert_eq!(get("CONTEXTS").dims, [7, 5]);
    assert_eq!(get("DESCRIPTIONS").dims[0] as usize, 37);
    let subjects = get("SUBJECTS").strings().unwrap();
    assert_eq!(subjects.len(), 5);
    let e = g.events().iter().find(|e| e.label == "Foot Off").unwrap();
    assert_eq!((e.context.as_str(), e.time_s), ("Right", 61.5));
}

#[test]
fn more_than_255_events_are_refused_and_not_kept() {
    let data = std::fs::read(crate::util::sample_path()).expect("sample");
    let f = C3dFile::parse(&data).unwrap();
    let many: Vec<NewEvent> = (0..253)
        .map(|k| NewEvent::new("X", "", f64::from(k) * 0.05))
        .collect();
    let mut e = Editor::new(&f);
    let err = e.add_events(&many).unwrap_err();
    assert!(matches!(
        err,
        c3d::WriteError::TooManyEvents { events: 256 }
    ));
    assert_eq!(e.to_vec().unwrap(), data, "the refused edit is undone");
    e.add_events(&many[..252]).unwrap();
    let g = e.to_vec().unwrap();
    assert_eq!(C3dFile::parse(&g).unwrap().events().len(), 3 + 255);
    assert!(e.add_events(&[NewEvent::new("Y", "", f64::NAN)]).is_err());
}
