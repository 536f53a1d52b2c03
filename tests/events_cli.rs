//! `c3dcut events` (issue 23): the any-movement mode on the sample, the gait mode on the
//! corpus, where the output goes, the exit codes, and EVENT groups that are not as they should
//! be.

use std::path::{Path, PathBuf};

use c3d::edit::NewEvent;
use c3d::model::Value;
use c3d::{C3dFile, Editor};
use serde_json::Value as Json;

use crate::util::{boundary_frames, run, run_json, sample_path, TempDir};

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn stderr(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// `info --json`'s events of a file: (label, context, source, frame).
fn info_events(path: &Path) -> Vec<(String, String, String, i64)> {
    let info = run_json(&["info", s(path), "--json"]);
    info["events"]
        .as_array()
        .expect("events")
        .iter()
        .map(|e| {
            (
                e["label"].as_str().unwrap().to_string(),
                e["context"].as_str().unwrap().to_string(),
                e["source"].as_str().unwrap().to_string(),
                e["frame"].as_i64().unwrap(),
            )
        })
        .collect()
}

/// The sample with its strokes' catches and finishes written by `events -m LFIN -r ERGO
/// --label Catch --finish Finish --replace`, into `out`; the run's output.
fn write_catches(out: &Path) -> std::process::Output {
    let sample = sample_path();
    let r = run(&[
        "events",
        s(&sample),
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--label",
        "Catch",
        "--finish",
        "Finish",
        "--replace",
        "-o",
        s(out),
    ]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    r
}

#[test]
fn the_written_catches_cut_the_same_frames() {
    let dir = TempDir::new("events-catch");
    let out = dir.path("row.c3d");
    let sample = sample_path();
    let r = write_catches(&out);
    let err = stderr(&r);
    assert!(
        err.contains(&format!(
            "{}: 19 events written (10 Catch, 9 Finish; 19 from the signal)",
            out.display()
        )),
        "{err}"
    );
    let cut = run_json(&[
        "cut",
        s(&sample),
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--no-files",
        "--json",
    ]);
    let at = run_json(&[
        "cut",
        s(&out),
        "--at-events",
        "Catch",
        "--context",
        "General",
        "--no-files",
        "--json",
    ]);
    assert_eq!(boundary_frames(&at), boundary_frames(&cut));
    assert_eq!(boundary_frames(&cut).len(), 10);
    // Each finish is the phase's opposite extreme, inside it.
    let finishes: Vec<i64> = cut["phases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["finish_frame"].as_i64().unwrap())
        .collect();
    let written: Vec<i64> = info_events(&out)
        .into_iter()
        .filter(|e| e.0 == "Finish")
        .map(|e| e.3)
        .collect();
    assert_eq!(written, finishes);
}

#[test]
fn replace_leaves_no_stale_header_event() {
    let dir = TempDir::new("events-replace");
    let out = dir.path("row.c3d");
    let sample = sample_path();
    assert!(info_events(&sample)
        .iter()
        .any(|e| e.0 == "Catc" && e.2 == "header"));
    let r = run(&[
        "events",
        s(&sample),
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--label",
        "Catch",
        "--replace",
        "-o",
        s(&out),
    ]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let events = info_events(&out);
    assert_eq!(events.len(), 10);
    assert!(events
        .iter()
        .all(|e| e.0 == "Catch" && e.1 == "General" && e.2 == "parameters"));
    // Without --replace the file's own are kept: the 3 header and 3 parameter events, and the
    // detected catch within 20 ms of a parameter one is left out with a warning.
    let kept = dir.path("kept.c3d");
    let r = run(&[
        "events",
        s(&sample),
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--label",
        "Catch",
        "--json",
        "-o",
        s(&kept),
    ]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let doc: Json = serde_json::from_slice(&r.stdout).unwrap();
    let codes: Vec<&str> = doc["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["code"].as_str().unwrap())
        .collect();
    let dup = codes.iter().filter(|c| **c == "kept-existing").count();
    assert!(dup >= 1, "{codes:?}");
    assert_eq!(info_events(&kept).len(), 6 + 10 - dup);
}

#[test]
fn the_json_has_the_documented_fields() {
    let sample = sample_path();
    let doc = run_json(&[
        "events",
        s(&sample),
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--label",
        "Catch",
        "--json",
    ]);
    assert_eq!(doc["file"].as_str(), Some(s(&sample)));
    let e = &doc["events"][0];
    let mut keys: Vec<&str> = e.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        ["context", "detector", "frame", "label", "plate", "time_s"]
    );
    assert_eq!(
        (e["detector"].as_str(), e["plate"].is_null()),
        (Some("signal"), true)
    );
    assert_eq!(e["frame"].as_i64(), Some(105));
    assert!(doc["warnings"].is_array());
}

#[test]
fn outputs_are_refused_as_other_commands_refuse_them() {
    let dir = TempDir::new("events-out");
    let copy = dir.path("row.c3d");
    std::fs::copy(sample_path(), &copy).unwrap();
    let catch = ["-m", "LFIN", "-r", "ERGO", "--label", "Catch"];
    let with = |extra: &[&str]| {
        let mut a = vec!["events", s(&copy)];
        a.extend_from_slice(&catch);
        a.extend_from_slice(extra);
        run(&a)
    };
    // OUT = FILE, even with --force.
    let r = with(&["-o", s(&copy), "--force"]);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr(&r).contains("--in-place"), "{}", stderr(&r));
    // An existing OUT needs --force.
    let other = dir.path("other.c3d");
    std::fs::write(&other, b"x").unwrap();
    let r = with(&["-o", s(&other)]);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr(&r).contains("--force"), "{}", stderr(&r));
    assert!(std::fs::read(&other).unwrap() == b"x");
    assert_eq!(with(&["-o", s(&other), "--force"]).status.code(), Some(0));
    // --in-place writes the file itself, through a rename.
    let before = std::fs::read(&copy).unwrap();
    let r = with(&["--in-place", "--replace"]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let after = std::fs::read(&copy).unwrap();
    assert!(before != after);
    let events = info_events(&copy);
    assert_eq!(events.len(), 10);
    assert!(events.iter().all(|e| e.0 == "Catch" && e.2 == "parameters"));
    assert!(
        std::fs::read_dir(&dir.0).unwrap().count() == 2,
        "no temporary file is left"
    );
    // --replace alone writes nothing, and says so.
    let r = run(&[
        "events",
        s(&copy),
        "-m",
        "LFIN",
        "--label",
        "Catch",
        "--replace",
    ]);
    assert_eq!(r.status.code(), Some(2));
    // --label is required with -m; gait options do not mix with -m.
    assert_eq!(
        run(&["events", s(&copy), "-m", "LFIN"]).status.code(),
        Some(2)
    );
    let r = run(&[
        "events",
        s(&copy),
        "-m",
        "LFIN",
        "--label",
        "C",
        "--from",
        "plates",
    ]);
    assert_eq!(r.status.code(), Some(2));
}

/// The sample with `n` extra events in its EVENT group, written with the Editor.
fn with_events(dir: &TempDir, n: usize) -> PathBuf {
    let data = std::fs::read(sample_path()).unwrap();
    let f = C3dFile::parse(&data).unwrap();
    let extra: Vec<NewEvent> = (0..n)
        .map(|k| NewEvent::new("Mark", "", k as f64 * 0.09))
        .collect();
    let mut e = Editor::new(&f);
    e.add_events(&extra).unwrap();
    let path = dir.path(&format!("with-{n}.c3d"));
    std::fs::write(&path, e.to_vec().unwrap()).unwrap();
    path
}

#[test]
fn more_than_255_events_are_refused_suggesting_frames() {
    let dir = TempDir::new("events-255");
    let full = with_events(&dir, 245);
    let out = dir.path("out.c3d");
    let r = run(&[
        "events",
        s(&full),
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--label",
        "Catch",
        "--finish",
        "Finish",
        "-o",
        s(&out),
    ]);
    assert_eq!(r.status.code(), Some(2), "{}", stderr(&r));
    let err = stderr(&r);
    assert!(err.contains("--frames") && err.contains("255"), "{err}");
    assert!(!out.exists());
    // The table is still printed.
    assert!(String::from_utf8_lossy(&r.stdout).contains("Finish"));
}

/// EVENT groups that are not as they should be, made with the Editor from the file at `path`.
fn mutants(path: &Path) -> Vec<(String, Vec<u8>)> {
    let data = std::fs::read(path).unwrap();
    let f = C3dFile::parse(&data).unwrap();
    let cases: Vec<(&str, &str, Value)> = vec![
        ("USED", "used-huge", Value::int16(i16::MAX)),
        ("USED", "used-negative", Value::int16(-3)),
        ("USED", "used-float", Value::float(1e9)),
        ("TIMES", "times-1d", Value::floats(vec![1.0, 2.0])),
        (
            "TIMES",
            "times-nan",
            Value::floats(vec![f32::NAN, f32::INFINITY, 0.0, 1.0]),
        ),
        (
            "TIMES",
            "times-empty",
            Value::Float {
                dims: vec![2, 0],
                data: vec![],
            },
        ),
        (
            "TIMES",
            "times-3xn",
            Value::Float {
                dims: vec![3, 2],
                data: vec![0.0; 6],
            },
        ),
        ("TIMES", "times-char", Value::string("12")),
        ("LABELS", "labels-int", Value::int16s(vec![1, 2, 3])),
        ("LABELS", "labels-short", Value::strings(&["A"], 0)),
        (
            "CONTEXTS",
            "contexts-long",
            Value::strings(&["x".repeat(255)], 0),
        ),
        ("ICON_IDS", "icons-char", Value::string("zz")),
        (
            "GENERIC_FLAGS",
            "flags-3d",
            Value::Byte {
                dims: vec![1, 1, 3],
                data: vec![9; 3],
            },
        ),
    ];
    let mut out = Vec::new();
    for (name, tag, value) in cases {
        let mut e = Editor::new(&f);
        // A value the file's encoding cannot hold (a NaN in a DEC file) makes no mutant.
        if e.set_parameter("EVENT", name, value).is_ok() {
            out.push((tag.to_string(), e.to_vec().unwrap()));
        }
    }
    assert!(out.len() >= 10, "{} mutants", out.len());
    out
}

#[test]
fn event_mutants_give_no_panic_and_no_hang() {
    let dir = TempDir::new("events-mutants");
    let started = std::time::Instant::now();
    for (tag, bytes) in mutants(&sample_path()) {
        let path = dir.path(&format!("{tag}.c3d"));
        std::fs::write(&path, &bytes).unwrap();
        let out = dir.path(&format!("{tag}-out.c3d"));
        for replace in [false, true] {
            let mut a = vec![
                "events",
                s(&path),
                "-m",
                "LFIN",
                "-r",
                "ERGO",
                "--label",
                "Catch",
            ];
            a.extend(["-o", s(&out), "--force"]);
            if replace {
                a.push("--replace");
            }
            let r = run(&a);
            let code = r.status.code();
            assert!(
                matches!(code, Some(0 | 2)),
                "{tag}: {code:?} {}",
                stderr(&r)
            );
            if code == Some(0) {
                let back = std::fs::read(&out).unwrap();
                C3dFile::parse(&back).unwrap_or_else(|e| panic!("{tag}: {e}"));
                let cut = run(&[
                    "cut",
                    s(&out),
                    "--at-events",
                    "Catch",
                    "--context",
                    "General",
                    "--no-files",
                ]);
                assert!(matches!(cut.status.code(), Some(0..=2)), "{tag}");
            }
            // The gait mode, which needs foot markers the sample lacks.
            let r = run(&["events", s(&path)]);
            assert!(
                matches!(r.status.code(), Some(1 | 2)),
                "{tag}: {}",
                stderr(&r)
            );
        }
    }
    assert!(
        started.elapsed().as_secs() < 60,
        "took {:?}",
        started.elapsed()
    );
}

/// The same mutants of a gait file with plates and foot markers: detection, kept-existing
/// against the damaged group, and writing over it.
#[test]
fn event_mutants_of_a_gait_file_give_no_panic() {
    crate::util::require_corpus!();
    let dir = TempDir::new("events-gait-mutants");
    let source = crate::util::corpus_file("btkdata-MAC_Gait.c3d");
    let mut written = 0;
    for (tag, bytes) in mutants(&source) {
        let path = dir.path(&format!("{tag}.c3d"));
        std::fs::write(&path, &bytes).unwrap();
        let out = dir.path("out.c3d");
        for extra in [&[][..], &["--replace"][..]] {
            let mut a = vec!["events", s(&path), "-o", s(&out), "--force"];
            a.extend_from_slice(extra);
            let r = run(&a);
            assert!(
                matches!(r.status.code(), Some(0 | 2)),
                "{tag}: {}",
                stderr(&r)
            );
            if r.status.code() == Some(0) {
                let back = std::fs::read(&out).unwrap();
                C3dFile::parse(&back).unwrap_or_else(|e| panic!("{tag}: {e}"));
                written += 1;
            }
        }
    }
    assert!(written > 0);
}

/// The texts of an SVG document, trimmed.
fn svg_texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("valid SVG");
    doc.root_element()
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or_default().trim().to_string())
        .collect()
}

#[test]
fn the_plot_marks_each_event_where_the_report_says() {
    let dir = TempDir::new("events-plot");
    let written = dir.path("row.c3d");
    write_catches(&written);
    let plot = dir.path("row.svg");
    let r = run(&[
        "cut",
        s(&written),
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--no-files",
        "--plot",
        s(&plot),
    ]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let report = String::from_utf8_lossy(&r.stdout).into_owned();
    // `  events: … General Finish at 38.6% (37.6–39.0%, 9 of 9 phases)`
    let line = report
        .lines()
        .find(|l| l.trim_start().starts_with("events:"))
        .expect("events line");
    let after = line.split("General Finish at ").nth(1).expect("the finish");
    let median: f64 = after.split('%').next().unwrap().parse().unwrap();
    assert!((30.0..45.0).contains(&median), "{line}");
    let range = after
        .split('(')
        .nth(1)
        .unwrap()
        .split('%')
        .next()
        .unwrap()
        .to_string();
    let texts = svg_texts(&std::fs::read_to_string(&plot).unwrap());
    assert!(
        texts.contains(&format!("General Finish {median:.1} %")),
        "{texts:?}"
    );
    assert!(
        texts.contains(&format!("range {range} %, 9 of 9")),
        "{texts:?}"
    );
}

/// The written Vicon walking trial (lab events replaced by ours) is cut at its Left strikes:
/// the boundaries are those strikes' frames.
#[test]
fn the_cut_at_the_written_left_strikes_has_them_as_boundaries() {
    crate::util::require_corpus!();
    let dir = TempDir::new("events-gait");
    let input = crate::util::corpus_file("c3dorg-s00-Vicon-pyCGM2_CGM24_Walking01.c3d");
    let out = dir.path("walk.c3d");
    let r = run(&["events", s(&input), "--replace", "--json", "-o", s(&out)]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let doc: Json = serde_json::from_slice(&r.stdout).unwrap();
    let events = doc["events"].as_array().unwrap();
    let count = |f: &dyn Fn(&Json) -> bool| events.iter().filter(|e| f(e)).count();
    let (strikes, offs) = (
        count(&|e| e["label"] == "Foot Strike"),
        count(&|e| e["label"] == "Foot Off"),
    );
    let (plates, markers) = (
        count(&|e| e["detector"] == "plate"),
        count(&|e| e["detector"] == "markers"),
    );
    assert!(plates > 0 && markers > 0, "{events:?}");
    let line = format!(
        "{}: {} events written ({strikes} Foot Strike, {offs} Foot Off; {plates} from plates, {markers} from markers)",
        out.display(),
        events.len()
    );
    assert!(stderr(&r).contains(&line), "{}\nwanted {line}", stderr(&r));
    let mut left: Vec<u64> = events
        .iter()
        .filter(|e| e["label"] == "Foot Strike" && e["context"] == "Left")
        .map(|e| e["frame"].as_u64().unwrap())
        .collect();
    left.dedup();
    assert!(left.len() >= 3, "{left:?}");
    let cut = run_json(&[
        "cut",
        s(&out),
        "--at-events",
        "Left Foot Strike",
        "--no-files",
        "--json",
    ]);
    assert_eq!(boundary_frames(&cut), left);
    // Every lab Foot Strike / Foot Off went (--replace), ours read back; the lab's other
    // events (its General Left-FP) stay.
    let back = info_events(&out);
    let gait: Vec<_> = back.iter().filter(|e| e.0.starts_with("Foot ")).collect();
    assert_eq!(gait.len(), events.len());
    assert!(gait.iter().all(|e| e.2 == "parameters"));
    assert!(back.iter().any(|e| e.0 == "Left-FP"), "{back:?}");
}

/// On every corpus file where detection finds events, the written file keeps every byte
/// outside the EVENT group, the header's event block, the block count, header word 9 and
/// POINT:DATA_START.
#[test]
fn written_corpus_files_keep_their_other_bytes() {
    crate::util::require_corpus!();
    let dir = TempDir::new("events-corpus");
    let mut written = 0;
    for path in crate::util::corpus_files() {
        let out = dir.path("out.c3d");
        let r = run(&["events", s(&path), "-o", s(&out), "--force"]);
        let name = path.display().to_string();
        match r.status.code() {
            Some(0) => {}
            // Nothing found, or no foot markers / no plates: one line, nothing written.
            Some(1 | 2) => {
                let err = stderr(&r);
                assert!(!err.contains("written"), "{name}: {err}");
                continue;
            }
            other => panic!("{name}: exit {other:?}"),
        }
        let data = std::fs::read(&path).unwrap();
        let bytes = std::fs::read(&out).unwrap();
        let (f, g) = (
            C3dFile::parse(&data).unwrap(),
            C3dFile::parse(&bytes).unwrap(),
        );
        crate::events_write::check_unchanged(&name, &data, &f, &bytes, &g);
        assert!(g.events().len() > f.events().len(), "{name}");
        written += 1;
    }
    eprintln!("events written into {written} corpus files");
    assert!(written >= 30, "{written}");
}

#[test]
fn missing_markers_or_plates_are_one_line_and_exit_2() {
    let sample = sample_path();
    let r = run(&["events", s(&sample)]);
    assert_eq!(r.status.code(), Some(2));
    let err = stderr(&r);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("--heel"), "{err}");
    let r = run(&["events", s(&sample), "--from", "plates"]);
    assert_eq!(r.status.code(), Some(2));
    let err = stderr(&r);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("--from markers"), "{err}");
}

#[test]
fn nothing_found_is_exit_1_and_writes_nothing() {
    crate::util::require_corpus!();
    let dir = TempDir::new("events-none");
    let input = crate::util::corpus_file("biobuddy-right_knee_functional.c3d");
    let out = dir.path("out.c3d");
    let r = run(&["events", s(&input), "-o", s(&out)]);
    assert_eq!(r.status.code(), Some(1), "{}", stderr(&r));
    assert!(stderr(&r).contains("no events found"));
    assert!(!out.exists());
}
