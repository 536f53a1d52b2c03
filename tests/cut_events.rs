//! `cut` and the file's events: `--at-events "Left Foot Strike"` (a context in the label), a
//! label with several contexts refused, the events inside each phase (JSON, CSV, the text
//! table's percent columns), and the report's numbers on a file in metres, its flags in words
//! and its counts in the singular. Golden files on a synthetic walk (`golden_*`, re-blessed with
//! `C3DCUT_BLESS=1 cargo test --test integration golden`), and the real files of the corpus.
//!
//! See: issue 16, "Cutting and events" and "Reports".

use std::path::PathBuf;

use c3d::model::{self, Value};
use c3d::write::{to_vec, WriteOptions};
use c3d::{C3d, Processor, Storage};
use serde_json::Value as Json;

use crate::golden::{golden, s};
use crate::util::{corpus_file, run, run_json, TempDir};

/// Frames per gait cycle of the synthetic walk (1.1 s at 100 Hz).
const CYCLE: usize = 110;
/// The frame (0-based) of the first Left Foot Strike.
const FIRST_STRIKE: usize = 20;

/// A synthetic treadmill walk in metres at 100 Hz, 1000 frames: a left heel `LHEE` swinging
/// about a fixed pelvis `PELV` once per 1.1 s cycle (their distance runs from about 0.80 m to
/// 0.95 m), with five frames of the heel missing mid-cycle (frames 501–505). Its events, stored
/// out of time order (the right side first, the left strikes last to first): in each cycle a
/// Left Foot Strike at 0 %, Right Foot Off at about 12 %, Right Foot Strike at 50 %, Left Foot
/// Off at 62 %; and two `Trial` events without a context around the third cycle.
fn walk(dir: &TempDir) -> PathBuf {
    let mut m = C3d::new(100.0);
    let heel: Vec<Option<[f32; 3]>> = (0..1000)
        .map(|f| {
            let phase =
                2.0 * std::f64::consts::PI * (f as f64 - FIRST_STRIKE as f64) / CYCLE as f64;
            let x = 0.3 * phase.sin();
            let z = 0.05 + 0.04 * (1.0 - phase.cos());
            (!(500..505).contains(&f)).then_some([x as f32, 0.1, z as f32])
        })
        .collect();
    m.add_point("LHEE", &heel);
    m.add_point("PELV", &vec![Some([0.0, 0.0, 0.9]); 1000]);
    m.set_parameter("POINT", "UNITS", Value::string("m"));
    let event = |label: &str, context: &str, frame: usize| model::Event {
        label: label.into(),
        context: context.into(),
        description: String::new(),
        subject: String::new(),
        // Frame 1 (index 0) is at time 0.
        time_s: frame as f32 / 100.0,
    };
    let cycles: Vec<usize> = (0..9).map(|k| FIRST_STRIKE + k * CYCLE).collect();
    let mut events = Vec::new();
    for &c in &cycles {
        events.push(event("Foot Off", "Right", c + 13));
        events.push(event("Foot Strike", "Right", c + 55));
    }
    for &c in &cycles {
        events.push(event("Foot Off", "Left", c + 68));
    }
    for &c in cycles.iter().rev() {
        events.push(event("Foot Strike", "Left", c));
    }
    events.push(event("Trial", "", cycles[2]));
    events.push(event("Trial", "", cycles[3]));
    m.events = events;
    let p = dir.path("walk.c3d");
    let bytes = to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Float32)).expect("writes");
    std::fs::write(&p, bytes).expect("written");
    p
}

/// `cut walk.c3d --at-events "Left Foot Strike"`: the context read from the label, the
/// strikes in time order though stored last to first, the other events' percent columns and
/// their summary line, numbers in metres with four significant digits, the gap in words.
#[test]
fn golden_walk_cut_at_left_foot_strikes() {
    let dir = TempDir::new("golden-walk");
    let walk = walk(&dir);
    let args = [
        "cut",
        s(&walk),
        "--at-events",
        "Left Foot Strike",
        "-m",
        "LHEE",
        "-r",
        "PELV",
        "--no-files",
    ];
    golden("walk-left-strikes", "txt", &args, 0, Some(&dir));
    let json: Vec<&str> = args.iter().copied().chain(["--json"]).collect();
    golden("walk-left-strikes", "json", &json, 0, Some(&dir));
    let csv: Vec<&str> = args.iter().copied().chain(["--csv"]).collect();
    golden("walk-left-strikes", "csv", &csv, 0, Some(&dir));
}

/// The same cut as JSON: each phase holds its events in time order, the strikes it was cut at
/// at 0 and 100 %, Left Foot Off at 62 % (68 of 110 frames) in every cycle.
#[test]
fn each_phase_holds_its_events_with_their_percent() {
    let dir = TempDir::new("walk-json");
    let walk = walk(&dir);
    let r = run_json(&[
        "cut",
        s(&walk),
        "--at-events",
        "Left Foot Strike",
        "--no-files",
        "--json",
    ]);
    assert_eq!(r["at_events"]["label"], "Foot Strike");
    assert_eq!(r["at_events"]["context"], "Left");
    let strikes: Vec<u64> = (0..9)
        .map(|k| (FIRST_STRIKE + k * CYCLE + 1) as u64)
        .collect();
    assert_eq!(r["at_events"]["frames"], serde_json::json!(strikes));
    let phases = r["phases"].as_array().expect("phases");
    assert_eq!(phases.len(), 8);
    for p in phases {
        let events = p["events"].as_array().expect("events");
        let names: Vec<String> = events
            .iter()
            .map(|e| {
                let (c, l) = (e["context"].as_str().unwrap(), e["label"].as_str().unwrap());
                format!("{c} {l}").trim().to_string()
            })
            .collect();
        let frames: Vec<u64> = events
            .iter()
            .map(|e| e["frame"].as_u64().unwrap())
            .collect();
        assert!(
            frames.windows(2).all(|w| w[0] <= w[1]),
            "time order: {frames:?}"
        );
        assert_eq!(
            names.first().map(String::as_str),
            Some("Left Foot Strike"),
            "{names:?}"
        );
        let ends: Vec<&String> = names
            .iter()
            .zip(events)
            .filter(|(_, e)| e["percent"] == 100.0)
            .map(|(n, _)| n)
            .collect();
        assert!(ends.iter().any(|n| *n == "Left Foot Strike"), "{names:?}");
        let off = events
            .iter()
            .find(|e| e["label"] == "Foot Off" && e["context"] == "Left")
            .expect("a Left Foot Off in every cycle");
        let percent = off["percent"].as_f64().unwrap();
        assert!((percent - 100.0 * 68.0 / 110.0).abs() < 1e-9, "{percent}");
        let start = p["start_frame"].as_u64().unwrap();
        assert_eq!(off["frame"].as_u64().unwrap(), start + 68);
        assert!((off["time_s"].as_f64().unwrap() - (start + 68 - 1) as f64 / 100.0).abs() < 1e-6);
        assert!(events.first().unwrap()["percent"] == 0.0);
        assert!(events.last().unwrap()["percent"] == 100.0);
    }
}

/// `--at-events "Foot Strike"` on a file with Left and Right strikes would cut steps, not
/// cycles: exit 2, naming the contexts with their counts and how to choose.
#[test]
fn golden_walk_a_label_with_two_contexts_is_refused() {
    let dir = TempDir::new("golden-walk-sides");
    let walk = walk(&dir);
    let args = ["cut", s(&walk), "--at-events", "Foot Strike", "--no-files"];
    golden("walk-sides", "txt", &args, 2, Some(&dir));
    // `--context` chooses; the same cut as the context in the label.
    let by_flag = run_json(&[
        "cut",
        s(&walk),
        "--at-events",
        "foot strike",
        "--context",
        "left",
        "--no-files",
        "--json",
    ]);
    let by_label = run_json(&[
        "cut",
        s(&walk),
        "--at-events",
        "Left Foot Strike",
        "--no-files",
        "--json",
    ]);
    assert_eq!(
        by_flag["at_events"]["frames"],
        by_label["at_events"]["frames"]
    );
    assert_eq!(by_flag["phases"], by_label["phases"]);
    // A context in the label that --context contradicts is an error, not a guess.
    let both = [
        "cut",
        s(&walk),
        "--at-events",
        "Left Foot Strike",
        "--context",
        "Right",
        "--no-files",
    ];
    golden("walk-context-conflict", "txt", &both, 2, Some(&dir));
}

/// The detector on the same walk: the events' columns without `--at-events` too, the midline,
/// spread and threshold in metres with four significant digits, and `1 short gap`.
#[test]
fn golden_walk_detected_in_metres() {
    let dir = TempDir::new("golden-walk-detected");
    let walk = walk(&dir);
    let args = ["cut", s(&walk), "-m", "LHEE", "-r", "PELV", "--no-files"];
    golden("walk-detected", "txt", &args, 0, Some(&dir));
}

/// Two events make one phase: `1 phase`.
#[test]
fn golden_walk_one_phase_is_singular() {
    let dir = TempDir::new("golden-walk-one");
    let walk = walk(&dir);
    let args = [
        "cut",
        s(&walk),
        "--at-events",
        "Trial",
        "-m",
        "LHEE",
        "-r",
        "PELV",
        "--no-files",
    ];
    let o = golden("walk-one-phase", "txt", &args, 0, Some(&dir));
    let text = String::from_utf8(o.stdout).expect("utf-8");
    assert!(
        text.contains(": 1 phase between \"Trial\" events"),
        "{text}"
    );
}

/// The text table's numbers keep four significant digits in metres: no `0.79`, `0.02`.
#[test]
fn metres_keep_four_significant_digits_in_the_table() {
    let dir = TempDir::new("walk-digits");
    let walk = walk(&dir);
    let o = run(&["cut", s(&walk), "-m", "LHEE", "-r", "PELV", "--no-files"]);
    let text = String::from_utf8(o.stdout).expect("utf-8");
    let r = run_json(&[
        "cut",
        s(&walk),
        "-m",
        "LHEE",
        "-r",
        "PELV",
        "--no-files",
        "--json",
    ]);
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with("1 "))
        .expect("the first phase's row");
    let cells: Vec<&str> = row.split_whitespace().collect();
    for (k, key) in [(2, "max"), (3, "min"), (4, "mean")] {
        let cell = cells[k];
        let digits = cell.trim_start_matches(['0', '.', '-']).replace('.', "");
        assert!(digits.len() >= 4, "{key} {cell} in {row}");
        let v: f64 = cell.parse().expect("a number");
        let want = r["phases"][0][key].as_f64().expect("in the JSON");
        assert!((v - want).abs() <= 0.0005, "{key}: {v} vs {want}");
    }
}

fn corpus_path(name: &str) -> String {
    corpus_file(name).to_str().expect("utf-8").to_owned()
}

/// gait-pig: Left and Right Foot Strikes. Without a context the cut is refused (exit 2), naming
/// both contexts with their counts; `--at-events "Left Foot Strike"` finds the left ones.
#[test]
fn gait_pig_foot_strikes_need_a_side() {
    crate::util::require_corpus!();
    let file = corpus_path("c3dorg-s03-gait-pig-nz.c3d");
    let o = run(&["cut", &file, "--at-events", "Foot Strike", "--no-files"]);
    let err = String::from_utf8(o.stderr).expect("utf-8");
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(o.stdout.is_empty());
    assert!(
        err.contains("Right ×2") && err.contains("Left ×2") && err.contains("--context"),
        "{err}"
    );
    let data = std::fs::read(&file).expect("file");
    let f = c3d::C3dFile::parse(&data).expect("parses");
    let mut left: Vec<u64> = f
        .events()
        .iter()
        .filter(|e| e.label == "Foot Strike" && e.context == "Left")
        .map(|e| e.frame as u64)
        .collect();
    left.sort_unstable();
    let r = run_json(&[
        "cut",
        &file,
        "--at-events",
        "Left Foot Strike",
        "--no-files",
        "--json",
    ]);
    assert_eq!(r["at_events"]["frames"], serde_json::json!(left));
    assert_eq!(
        r["phases"].as_array().expect("phases").len(),
        left.len() - 1
    );
}

/// The treadmill walk cut at Left Foot Strikes: Left Foot Off falls at 50–75 % of every cycle
/// (stance is about 60 % of gait), in the JSON and in the text table's column.
#[test]
fn treadmill_left_foot_off_falls_at_50_to_75_percent_of_every_cycle() {
    crate::util::require_corpus!();
    let file = corpus_path("gaitalytics-treadmill_events.c3d");
    let args = [
        "cut",
        &file,
        "--at-events",
        "Left Foot Strike",
        "--no-files",
    ];
    let json: Vec<&str> = args.iter().copied().chain(["--json"]).collect();
    let r: Json = run_json(&json);
    let phases = r["phases"].as_array().expect("phases");
    assert!(phases.len() >= 9, "{} cycles", phases.len());
    for p in phases {
        let offs: Vec<f64> = p["events"]
            .as_array()
            .expect("events")
            .iter()
            .filter(|e| e["label"] == "Foot Off" && e["context"] == "Left")
            .map(|e| e["percent"].as_f64().expect("percent"))
            .collect();
        assert_eq!(offs.len(), 1, "phase {}: {offs:?}", p["phase"]);
        assert!(
            (50.0..=75.0).contains(&offs[0]),
            "phase {}: {offs:?}",
            p["phase"]
        );
    }
    let o = run(&args);
    assert_eq!(o.status.code(), Some(0));
    let text = String::from_utf8(o.stdout).expect("utf-8");
    let mut lines = text.lines().skip(1);
    let head: Vec<&str> = lines.next().expect("column header").split("  ").collect();
    assert!(text.contains("Left Foot Off %"), "{text}");
    assert!(
        !text.contains("Left Foot Strike %"),
        "the cut's own events get no column: {head:?}"
    );
    let header = text.lines().nth(1).expect("column header");
    let at = header.find("Left Foot Off %").expect("column") + "Left Foot Off %".len();
    for row in text.lines().skip(2).take(phases.len()) {
        let cell = row
            .get(..at)
            .and_then(|r| r.split_whitespace().last())
            .expect("cell");
        let v: f64 = cell.parse().unwrap_or_else(|_| panic!("{cell:?} in {row}"));
        assert!((50.0..=75.0).contains(&v), "{row}");
    }
}
