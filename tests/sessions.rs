//! `cut` for whole sessions (issue 8): cutting at the file's own events, the phase comparison
//! and its outliers, batches of files in parallel with a summary, the plot, `export --frames`,
//! and bare marker names that two subjects share.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

use crate::util::{boundary_frames, corpus_file, run, TempDir};

// The sample's generator, also compiled into `sample.rs`: a second copy keeps the two test
// modules independent.
#[allow(dead_code, clippy::duplicate_mod)]
#[path = "../examples/make_sample.rs"]
mod make_sample;

const SAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/samples/rowing.c3d");
const TREADMILL: &str = "gaitalytics-treadmill_events.c3d";

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// `cut INPUTS... -m LFIN -r ERGO` (the sample's hand and erg post) then `args`, as an
/// argument list.
fn rowing_args<'a>(inputs: &[&'a str], args: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec!["cut"];
    a.extend_from_slice(inputs);
    a.extend_from_slice(&["-m", "LFIN", "-r", "ERGO"]);
    a.extend_from_slice(args);
    a
}

/// Runs `cut INPUTS... -m LFIN -r ERGO` then `args`.
fn cut_rowing(inputs: &[&str], args: &[&str]) -> Output {
    run(&rowing_args(inputs, args))
}

/// Runs `cut INPUT -m LFIN -r ERGO --at-events Catch` then `args`.
fn cut_at_catches(input: &str, args: &[&str]) -> Output {
    let mut a = vec!["--at-events", "Catch"];
    a.extend_from_slice(args);
    cut_rowing(&[input], &a)
}

/// Runs `cut INPUTS...` then `args`.
fn cut(inputs: &[&str], args: &[&str]) -> Output {
    let mut a = vec!["cut"];
    a.extend_from_slice(inputs);
    a.extend_from_slice(args);
    run(&a)
}

/// Runs `cut INPUT --at-events "Foot Strike" --context CONTEXT` then `args`.
fn cut_at_strikes(input: &str, context: &str, args: &[&str]) -> Output {
    let mut a = vec!["--at-events", "Foot Strike", "--context", context];
    a.extend_from_slice(args);
    cut(&[input], &a)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[track_caller]
fn assert_exit(o: &Output, code: i32) {
    assert_eq!(
        o.status.code(),
        Some(code),
        "exit {:?}, expected {code}; stderr:\n{}",
        o.status,
        stderr(o)
    );
}

fn json(o: &Output) -> Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!(
            "{e}: stdout {:?}",
            String::from_utf8_lossy(&o.stdout)
                .chars()
                .take(400)
                .collect::<String>()
        )
    })
}

fn outliers(report: &Value) -> Vec<u64> {
    report["comparison"]["outliers"]
        .as_array()
        .expect("comparison.outliers")
        .iter()
        .map(|v| v.as_u64().expect("phase number"))
        .collect()
}

/// The sample session with every catch marked as an event, and optionally one stroke (the
/// `odd`-th, 1-based) rowed at half the reach: the hand travels half as far from the catch.
fn session(odd: Option<usize>) -> Vec<u8> {
    session_with_travel(odd, 0.5)
}

/// The sample session with stroke `odd` rowed at `travel` of the others' travel beyond the
/// catch, and a Catch event at every catch.
fn session_with_travel(odd: Option<usize>, travel: f32) -> Vec<u8> {
    let mut m = make_sample::rowing();
    let labels = m.point_labels.len();
    let lfin = m
        .point_labels
        .iter()
        .position(|l| l == "LFIN")
        .expect("LFIN");
    if let Some(k) = odd {
        let (a, b) = (make_sample::CATCHES[k - 1], make_sample::CATCHES[k]);
        for i in a..=b {
            let p = &mut m.point_data[i * labels + lfin];
            if p.residual >= 0.0 {
                // At the catch the hand is 380 mm from the post; scale the travel beyond it.
                p.x = 380.0 + travel * (p.x - 380.0);
            }
        }
    }
    m.events = make_sample::CATCHES
        .iter()
        .map(|&c| c3d::model::Event {
            label: "Catch".into(),
            context: "General".into(),
            description: String::new(),
            subject: String::new(),
            time_s: c as f32 / m.point_rate,
        })
        .collect();
    c3d::write::to_vec(
        &m,
        &c3d::WriteOptions::new(c3d::Processor::Intel, c3d::Storage::Float32),
    )
    .expect("the session writes")
}

/// The same with the detector instead of the events: a stroke rowed at 70% of the travel
/// still crosses the midline, so the default method finds every catch, and that stroke, and
/// only that one, is the outlier.
#[test]
fn a_short_stroke_the_detector_finds_is_the_only_outlier() {
    let dir = TempDir::new("odd-detected");
    let path = dir.path("short.c3d");
    std::fs::write(&path, session_with_travel(Some(5), 0.7)).expect("write session");
    let o = cut_rowing(&[s(&path)], &["--no-files", "--json"]);
    assert_exit(&o, 0);
    let r = json(&o);
    // The detector's boundaries are the true catches (frame numbers from 1), within ±3 frames.
    let found = boundary_frames(&r);
    let truth: Vec<u64> = make_sample::CATCHES.iter().map(|&c| c as u64 + 1).collect();
    assert_eq!(found.len(), truth.len(), "found {found:?}, truth {truth:?}");
    for (b, t) in found.iter().zip(&truth) {
        assert!(b.abs_diff(*t) <= 3, "found {found:?}, truth {truth:?}");
    }
    assert_eq!(outliers(&r), [5], "{}", r["comparison"]);
}

/// The treadmill walk: `--at-events "Foot Strike" --context Left` puts the boundaries exactly
/// on the Left Foot Strike frames (as `info --json` reports them, and as the library reads
/// them); each phase file holds exactly those frames and the events inside them; and the
/// comparison of this steady walk flags no outlier, for knee flexion, heel height and the
/// heel-to-heel distance.
#[test]
fn treadmill_cut_at_left_foot_strikes() {
    crate::util::require_corpus!();
    let path = corpus_file(TREADMILL);
    let bytes = std::fs::read(&path).expect("corpus file");
    let f = c3d::C3dFile::parse(&bytes).expect("parses");
    let info = json(&run(&["info", s(&path), "--json"]));
    let mut strikes: Vec<u64> = info["events"]
        .as_array()
        .expect("events")
        .iter()
        .filter(|e| e["label"] == "Foot Strike" && e["context"] == "Left")
        .map(|e| e["frame"].as_u64().expect("frame"))
        .collect();
    strikes.sort_unstable();
    let mut lib: Vec<u64> = f
        .events()
        .iter()
        .filter(|e| e.label == "Foot Strike" && e.context == "Left")
        .map(|e| e.frame as u64)
        .collect();
    lib.sort_unstable();
    assert_eq!(strikes, lib);
    assert_eq!(strikes.len(), 11);

    let dir = TempDir::new("treadmill-events");
    let out_dir = dir.path("cycles");
    let o = cut_at_strikes(
        s(&path),
        "Left",
        &[
            "-m",
            "LKneeAngles",
            "--signal",
            "x",
            "-o",
            s(&out_dir),
            "--json",
        ],
    );
    assert_exit(&o, 0);
    let r = json(&o);
    assert_eq!(r["method"], "events");
    // The knee angle is a modelled output: its units are POINT:ANGLE_UNITS, not mm.
    assert_eq!(r["units"], "deg");
    assert_eq!(
        boundary_frames(&r),
        strikes,
        "boundaries are the Left Foot Strikes"
    );
    assert_eq!(r["at_events"]["frames"], serde_json::json!(strikes));
    assert_eq!(outliers(&r), Vec::<u64>::new(), "{}", r["comparison"]);
    assert_eq!(r["comparison"]["points"], 101);
    assert_eq!(r["comparison"]["mean"].as_array().expect("mean").len(), 101);
    assert_eq!(r["comparison"]["sd"].as_array().expect("sd").len(), 101);
    assert_eq!(r["totals"]["phases"], 10);
    assert_eq!(r["totals"]["outliers"], 0);

    let first = f.first_frame().unsigned_abs();
    for p in r["phases"].as_array().expect("phases") {
        let (a, b) = (
            p["start_frame"].as_u64().expect("start"),
            p["end_frame"].as_u64().expect("end"),
        );
        assert_eq!(p["frames"].as_u64(), Some(b - a + 1));
        assert!(p["rms_from_mean"].as_f64().is_some() && p["outlier"] == false);
        let g_bytes = std::fs::read(p["file"].as_str().expect("phase file")).expect("written");
        let g = c3d::C3dFile::parse(&g_bytes).expect("phase file parses");
        assert_eq!(
            (
                g.first_frame().unsigned_abs(),
                g.last_frame().unsigned_abs()
            ),
            (a, b)
        );
        for (i, frame) in g.frames().enumerate() {
            let orig = f.frame((a - first) as usize + i).expect("frame");
            assert!(frame.raw() == orig.raw(), "phase frame {}", a + i as u64);
        }
        // Exactly the original's events inside a..=b, both boundary strikes among them.
        let key = |e: &c3d::Event| (e.frame, e.label.clone(), e.context.clone());
        let mut want: Vec<_> = f
            .events()
            .iter()
            .filter(|e| (a as i64..=b as i64).contains(&e.frame))
            .map(key)
            .collect();
        let mut got: Vec<_> = g.events().iter().map(key).collect();
        want.sort();
        got.sort();
        assert_eq!(got, want, "events of phase {a}..{b}");
        for edge in [a, b] {
            assert!(got
                .iter()
                .any(|(fr, l, c)| *fr == edge as i64 && l == "Foot Strike" && c == "Left"));
        }
    }

    // Other signals of the same steady walk: no outlier either.
    for signal in [
        &["-m", "LHEE", "--signal", "z"][..],
        &["-m", "LHEE", "-r", "RHEE"][..],
    ] {
        let mut a = vec![
            "cut",
            s(&path),
            "--at-events",
            "foot strike",
            "--context",
            "left",
            "--no-files",
            "--json",
        ];
        a.extend_from_slice(signal);
        let o = run(&a);
        assert_exit(&o, 0);
        let r = json(&o);
        assert_eq!(boundary_frames(&r), strikes, "{signal:?}");
        assert_eq!(outliers(&r), Vec::<u64>::new(), "{signal:?}");
    }

    // Without a signal: the same phases, durations only.
    let o = cut_at_strikes(s(&path), "Left", &["--no-files", "--json"]);
    assert_exit(&o, 0);
    let r = json(&o);
    assert_eq!(boundary_frames(&r), strikes);
    assert!(r["signal"].is_null() && r["phases"][0]["max"].is_null());
    let d = &r["comparison"]["spread"]["duration_s"];
    assert!(d["mean"].as_f64().expect("mean") > 1.0 && d["cv"].as_f64().expect("cv") < 0.05);
}

/// Fewer than two matching events: exit 1, and the message lists the labels and contexts the
/// file has.
#[test]
fn too_few_events_lists_what_the_file_has() {
    crate::util::require_corpus!();
    let path = corpus_file(TREADMILL);
    let o = cut_at_strikes(s(&path), "Middle", &["--no-files"]);
    assert_exit(&o, 1);
    let e = stderr(&o);
    for want in [
        "\"Foot Strike\" (Left) ×11",
        "\"Foot Strike\" (Right) ×11",
        "\"Foot Off\" (Left) ×11",
        "\"Foot Off\" (Right) ×10",
    ] {
        assert!(e.contains(want), "{want} in {e}");
    }
    assert_eq!(e.lines().count(), 1, "{e}");
}

/// The bundled sample has three Catch events: two phases. A label it lacks: exit 1, naming
/// what it has.
#[test]
fn the_sample_is_cut_at_its_catch_events() {
    let o = cut(&[SAMPLE], &["--at-events", "Catch", "--no-files", "--json"]);
    assert_exit(&o, 0);
    assert_eq!(boundary_frames(&json(&o)), [106, 356, 606]);
    let o = cut(&[SAMPLE], &["--at-events", "Finish", "--no-files"]);
    assert_exit(&o, 1);
    assert!(
        stderr(&o).contains("\"Catch\" (General) ×3"),
        "{}",
        stderr(&o)
    );
}

/// A session with one stroke rowed at half the reach, cut at its Catch events: that stroke,
/// and only that one, is the outlier. (The detector cannot be used here: a half-reach stroke
/// never crosses the midline, so it merges with its neighbour, as it should.)
#[test]
fn the_half_reach_stroke_is_the_only_outlier() {
    let dir = TempDir::new("odd-stroke");
    let path = dir.path("odd.c3d");
    std::fs::write(&path, session(Some(5))).expect("write session");
    let catches: Vec<u64> = make_sample::CATCHES.iter().map(|&c| c as u64 + 1).collect();
    let o = cut_at_catches(s(&path), &["--no-files", "--json"]);
    assert_exit(&o, 0);
    let r = json(&o);
    assert_eq!(boundary_frames(&r), catches);
    assert_eq!(outliers(&r), [5], "{}", r["comparison"]);
    let phases = r["phases"].as_array().expect("phases");
    for p in phases {
        assert_eq!(p["outlier"] == true, p["phase"] == 5, "{p}");
    }
    let rms = |k: usize| phases[k - 1]["rms_from_mean"].as_f64().expect("rms");
    let t = r["comparison"]["outlier_threshold"]
        .as_f64()
        .expect("threshold");
    assert!(rms(5) > t && (1..=9).filter(|&k| k != 5).all(|k| rms(k) < t));

    // The same session without the odd stroke has no outlier.
    let even = dir.path("even.c3d");
    std::fs::write(&even, session(None)).expect("write session");
    let o = cut_at_catches(s(&even), &["--no-files", "--json"]);
    assert_exit(&o, 0);
    assert_eq!(outliers(&json(&o)), Vec::<u64>::new());

    // The text table shows it in its outlier column and in the summary line.
    let o = cut_at_catches(s(&path), &["--no-files"]);
    let text = String::from_utf8(o.stdout).expect("utf-8");
    let header = text.lines().nth(1).expect("table header");
    assert!(
        header.contains("rms_mean") && header.contains("outlier"),
        "{text}"
    );
    let yes: Vec<&str> = text.lines().filter(|l| l.contains(" yes ")).collect();
    assert_eq!(yes.len(), 1, "{text}");
    assert!(yes[0].trim_start().starts_with("5 "), "{text}");
    assert!(text.contains("outliers: phase 5"), "{text}");
    assert!(text.contains("spread: duration"), "{text}");

    // --curves: one row per phase and percent.
    let curves = dir.path("curves.csv");
    let o = cut_at_catches(s(&path), &["--no-files", "--curves", s(&curves)]);
    assert_exit(&o, 0);
    let mut rdr = csv::Reader::from_path(&curves).expect("curves written");
    assert_eq!(
        rdr.headers().expect("header"),
        vec!["file", "phase", "percent", "value", "mean", "sd", "outlier"]
    );
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.expect("row")).collect();
    assert_eq!(rows.len(), 9 * 101);
    assert_eq!((&rows[0][1], &rows[0][2]), ("1", "0"));
    assert_eq!((&rows[100][1], &rows[100][2]), ("1", "100"));
    let odd: Vec<&csv::StringRecord> = rows.iter().filter(|r| &r[6] == "true").collect();
    assert!(odd.len() == 101 && odd.iter().all(|r| &r[1] == "5"));
    // Refused without --force.
    let again = cut_at_catches(s(&path), &["--no-files", "--curves", s(&curves)]);
    assert_exit(&again, 2);
}

/// Eight files, copies and variants of the sample, one truncated, given as a folder (walked
/// recursively, `.c3d` in any case) and a file: seven results in input order, each the same as
/// a lone run of that file; one error line; exit 2; a summary CSV with every phase; and the
/// same output, byte for byte, with `--jobs 1`.
#[test]
fn batch_of_eight_with_one_truncated() {
    let dir = TempDir::new("batch");
    let session = dir.path("session");
    std::fs::create_dir_all(session.join("day2")).expect("mkdir");
    let sample = std::fs::read(SAMPLE).expect("sample");
    std::fs::write(session.join("a.c3d"), &sample).expect("write");
    std::fs::write(session.join("B.C3D"), &sample).expect("write");
    std::fs::write(session.join("c_events.c3d"), self::session(None)).expect("write");
    std::fs::write(session.join("broken.c3d"), &sample[..700]).expect("write");
    std::fs::write(session.join("notes.txt"), "not a c3d file").expect("write");
    let variant = |args: &[&str], out: &Path| {
        let mut a = vec![args[0], SAMPLE];
        a.extend_from_slice(&args[1..]);
        a.extend_from_slice(&["-o", s(out)]);
        assert_exit(&run(&a), 0);
    };
    variant(
        &["crop", "--frames", "1..1700"],
        &session.join("day2/d_crop.c3d"),
    );
    variant(
        &["convert", "--processor", "dec"],
        &session.join("day2/e_dec.c3d"),
    );
    variant(
        &["convert", "--processor", "mips", "--storage", "float32"],
        &session.join("day2/f_mips.c3d"),
    );
    let extra = dir.path("g_tail.c3d");
    variant(&["crop", "--frames", "300.."], &extra);

    // Name order, byte-wise: capitals first.
    let expected: Vec<PathBuf> = [
        "B.C3D",
        "a.c3d",
        "broken.c3d",
        "c_events.c3d",
        "day2/d_crop.c3d",
        "day2/e_dec.c3d",
        "day2/f_mips.c3d",
    ]
    .iter()
    .map(|n| session.join(n))
    .chain([extra.clone()])
    .collect();
    let good: Vec<&PathBuf> = expected
        .iter()
        .filter(|p| !s(p).contains("broken"))
        .collect();

    let batch = |jobs: &str, fmt: &[&str], summary: &Path| -> Output {
        let mut a = rowing_args(
            &[s(&session), s(&extra)],
            &["--no-files", "--jobs", jobs, "--summary", s(summary)],
        );
        a.extend_from_slice(fmt);
        run(&a)
    };
    let summary = dir.path("summary.csv");
    let o = batch("4", &["--json"], &summary);
    assert_exit(&o, 2);
    let reports = json(&o);
    let reports = reports.as_array().expect("an array for several files");
    assert_eq!(reports.len(), 7);
    for (r, path) in reports.iter().zip(&good) {
        assert_eq!(r["file"], s(path), "input order");
        let lone = cut_rowing(&[s(path)], &["--no-files", "--json"]);
        assert_exit(&lone, 0);
        assert_eq!(*r, json(&lone), "{} alone", s(path));
        let t = &r["totals"];
        assert_eq!(t["phases"], r["phases"].as_array().expect("phases").len());
        assert!(t["duration_s"].as_f64().expect("duration") > 0.0);
    }
    let e = stderr(&o);
    let errors: Vec<&str> = e.lines().filter(|l| l.contains("broken.c3d")).collect();
    assert_eq!(errors.len(), 1, "{e}");
    assert!(
        errors[0].starts_with("c3dcut: ") && errors[0].contains("at byte"),
        "{e}"
    );
    assert!(e.contains("1 of 8 files could not be cut"), "{e}");
    assert_eq!(e.lines().count(), 2, "{e}");

    // The summary: one row per phase of every file, in order.
    let mut rdr = csv::Reader::from_path(&summary).expect("summary written");
    assert_eq!(
        rdr.headers().expect("header"),
        vec![
            "file",
            "phase",
            "start_frame",
            "end_frame",
            "frames",
            "duration_s",
            "max",
            "min",
            "mean",
            "rate_per_min",
            "rms_from_mean",
            "outlier",
            "flags",
            "events"
        ]
    );
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.expect("row")).collect();
    let want: Vec<(String, String, String, String)> = reports
        .iter()
        .flat_map(|r| {
            r["phases"]
                .as_array()
                .expect("phases")
                .iter()
                .map(move |p| {
                    (
                        r["file"].as_str().expect("file").to_string(),
                        p["phase"].to_string(),
                        p["start_frame"].to_string(),
                        p["end_frame"].to_string(),
                    )
                })
        })
        .collect();
    let got: Vec<(String, String, String, String)> = rows
        .iter()
        .map(|r| (r[0].into(), r[1].into(), r[2].into(), r[3].into()))
        .collect();
    assert_eq!(got, want);
    assert!(rows.len() >= 7 * 5, "{} rows", rows.len());
    for (row, (r, p)) in rows.iter().zip(reports.iter().flat_map(|r| {
        r["phases"]
            .as_array()
            .expect("phases")
            .iter()
            .map(move |p| (r, p))
    })) {
        assert_eq!(row[4], p["frames"].to_string(), "{}", r["file"]);
        assert_eq!(row[11], p["outlier"].to_string());
        let rms: f64 = row[10].parse().expect("rms_from_mean");
        assert!((rms - p["rms_from_mean"].as_f64().expect("rms")).abs() < 1e-9);
    }

    // One thread: the same bytes everywhere; text output too.
    let summary1 = dir.path("summary1.csv");
    let one = batch("1", &["--json"], &summary1);
    assert_exit(&one, 2);
    assert_eq!(one.stdout, o.stdout);
    assert_eq!(one.stderr, o.stderr);
    assert_eq!(
        std::fs::read(&summary1).expect("summary"),
        std::fs::read(&summary).expect("summary")
    );
    let text4 = batch("4", &[], &dir.path("s4.csv"));
    let text1 = batch("1", &[], &dir.path("s1.csv"));
    assert_exit(&text4, 2);
    assert_eq!(text4.stdout, text1.stdout);
    let mut lone_text = Vec::new();
    for p in &good {
        let lone = cut_rowing(&[s(p)], &["--no-files"]);
        lone_text.extend_from_slice(&lone.stdout);
    }
    assert_eq!(
        String::from_utf8_lossy(&text4.stdout),
        String::from_utf8_lossy(&lone_text)
    );
    // An existing summary is not overwritten without --force.
    let refused = batch("2", &[], &summary);
    assert_exit(&refused, 2);
    assert!(stderr(&refused).contains("--force"));
}

/// Phase files from a batch go beside each input, and a second walk of the folder does not
/// take them for inputs.
#[test]
fn batch_writes_phase_files_beside_each_input_and_skips_them_later() {
    let dir = TempDir::new("batch-files");
    let session = dir.path("s");
    std::fs::create_dir_all(&session).expect("mkdir");
    for n in ["one.c3d", "two.c3d"] {
        std::fs::copy(SAMPLE, session.join(n)).expect("copy");
    }
    let args = rowing_args(&[s(&session)], &["--json"]);
    let o = run(&args);
    assert_exit(&o, 0);
    assert_eq!(json(&o).as_array().expect("array").len(), 2);
    for stem in ["one", "two"] {
        let d = session.join(format!("{stem}_phases"));
        assert_eq!(std::fs::read_dir(&d).expect("phase folder").count(), 9);
    }
    let mut forced = args.to_vec();
    forced.push("--force");
    let again = run(&forced);
    assert_exit(&again, 0);
    assert_eq!(json(&again).as_array().expect("array").len(), 2);
    // Two inputs with the same stem into one -o folder would overwrite each other.
    std::fs::create_dir_all(dir.path("other")).expect("mkdir");
    std::fs::copy(SAMPLE, dir.path("other/one.c3d")).expect("copy");
    let clash = cut_rowing(
        &[s(&session.join("one.c3d")), s(&dir.path("other/one.c3d"))],
        &["-o", s(&dir.path("out"))],
    );
    assert_exit(&clash, 2);
    assert!(
        stderr(&clash).contains("would both write"),
        "{}",
        stderr(&clash)
    );
}

/// The SVG elements of a plot, parsed.
fn svg_doc(text: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(text).expect("the plot is valid XML")
}

/// The plot is valid SVG with both panels (time in seconds above, % of phase below), one
/// boundary line per boundary, each numbered; outliers are named in the legend; several files
/// give one SVG each in the --plot folder.
#[test]
fn plot_is_valid_svg_with_both_panels_and_every_boundary() {
    let dir = TempDir::new("plot");
    let odd = dir.path("odd.c3d");
    std::fs::write(&odd, session(Some(5))).expect("write");
    let svg = dir.path("odd.svg");
    let o = cut_at_catches(s(&odd), &["--no-files", "--json", "--plot", s(&svg)]);
    assert_exit(&o, 0);
    let report = json(&o);
    let bounds = boundary_frames(&report);
    assert_eq!(bounds.len(), 10);
    let text = std::fs::read_to_string(&svg).expect("plot written");
    let doc = svg_doc(&text);
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(
        root.tag_name().namespace(),
        Some("http://www.w3.org/2000/svg")
    );
    let boundary_marks = root
        .descendants()
        .filter(|n| n.attribute("stroke") == Some("#D62728"))
        .count();
    assert_eq!(boundary_marks, bounds.len(), "one mark per boundary");
    let texts: Vec<String> = root
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or_default().trim().to_string())
        .collect();
    for want in [
        "time (s)",
        "% of phase",
        "value (mm)",
        "mean ± SD",
        "phase 5 (outlier)",
    ] {
        assert!(texts.iter().any(|t| t == want), "{want:?} in {texts:?}");
    }
    assert!(texts.iter().any(|t| t.contains("outliers: phase 5")));
    for k in 1..=bounds.len() {
        assert!(texts.iter().any(|t| *t == k.to_string()), "boundary {k}");
    }
    // The gap in stroke 5 is shaded, and its legend entry is there.
    assert!(texts.iter().any(|t| t == "gap (no data)"));
    // Two panels: two chart captions.
    assert!(texts
        .iter()
        .any(|t| t.contains("(9 phases, 10 boundaries)")));
    assert!(texts
        .iter()
        .any(|t| t.contains("phases normalised to 0–100 %")));

    // Several files and --plot DIR: one SVG per file, each with its own boundaries (the
    // detector's on the sample, with its midline).
    let plots = dir.path("plots");
    let o = cut_rowing(
        &[s(&odd), SAMPLE],
        &["--no-files", "--json", "--plot", s(&plots)],
    );
    assert_exit(&o, 0);
    let reports = json(&o);
    let mut names: Vec<String> = std::fs::read_dir(&plots)
        .expect("plot folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["odd.svg", "rowing.svg"]);
    for (name, report) in names.iter().zip(reports.as_array().expect("array")) {
        let t = std::fs::read_to_string(plots.join(name)).expect("svg");
        let doc = svg_doc(&t);
        let marks = doc
            .root_element()
            .descendants()
            .filter(|n| n.attribute("stroke") == Some("#D62728"))
            .count();
        assert_eq!(marks, boundary_frames(report).len(), "{name}");
        let has = |want: &str| {
            doc.root_element()
                .descendants()
                .any(|n| n.has_tag_name("text") && n.text().is_some_and(|t| t.trim() == want))
        };
        assert!(
            has("midline") && has("time (s)") && has("% of phase"),
            "{name}"
        );
        // The robust method's own threshold, per phase.
        assert!(has("local midline") && has("hysteresis band"), "{name}");
    }
    // --plot needs a signal.
    let o = cut(
        &[SAMPLE],
        &[
            "--at-events",
            "Catch",
            "--no-files",
            "--plot",
            s(&dir.path("x.svg")),
        ],
    );
    assert_exit(&o, 2);
}

/// `export --frames A..B` exports exactly those frames, numbered as in the file, the same
/// rows a full export has; an out-of-range end is an error.
#[test]
fn export_frames_is_the_rows_of_the_range() {
    let full = run(&["export", SAMPLE, "--markers", "LFIN,ERGO"]);
    assert_exit(&full, 0);
    let part = run(&[
        "export",
        SAMPLE,
        "--markers",
        "LFIN,ERGO",
        "--frames",
        "100..199",
    ]);
    assert_exit(&part, 0);
    let lines: Vec<&str> = std::str::from_utf8(&full.stdout)
        .expect("utf-8")
        .lines()
        .collect();
    let got: Vec<&str> = std::str::from_utf8(&part.stdout)
        .expect("utf-8")
        .lines()
        .collect();
    assert_eq!(got.len(), 101);
    assert_eq!(got[0], lines[0], "the header");
    assert_eq!(got[1..], lines[100..200], "frames 100..=199");
    assert!(got[1].starts_with("100,"));
    // Open ends, analog rows, JSON Lines.
    let tail = run(&["export", SAMPLE, "--frames", "2490..", "--analog"]);
    assert_exit(&tail, 0);
    assert_eq!(
        tail.stdout.iter().filter(|&&b| b == b'\n').count(),
        1 + 11 * 10
    );
    let head = run(&["export", SAMPLE, "-f", "..3", "--json"]);
    assert_exit(&head, 0);
    let frames: Vec<u64> = std::str::from_utf8(&head.stdout)
        .expect("utf-8")
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter_map(|v| v["frame"].as_u64())
        .collect();
    assert_eq!(frames, [1, 2, 3]);
    let bad = run(&["export", SAMPLE, "--frames", "2400..2600"]);
    assert_exit(&bad, 2);
    assert!(stderr(&bad).contains("2400..2600"), "{}", stderr(&bad));
}

/// A bare marker name that two subjects' labels share is an error listing both; naming the
/// subject, or a label that matches exactly, works.
#[test]
fn a_bare_name_two_subjects_share_is_ambiguous() {
    let mut m = make_sample::rowing();
    m.point_labels = ["Anna:LFIN", "Ben:LFIN", "ERGO", "SEAT"]
        .map(String::from)
        .to_vec();
    let bytes = c3d::write::to_vec(
        &m,
        &c3d::WriteOptions::new(c3d::Processor::Intel, c3d::Storage::Int16),
    )
    .expect("writes");
    let dir = TempDir::new("two-subjects");
    let path = dir.path("pair.c3d");
    std::fs::write(&path, bytes).expect("write");
    for args in [
        &["cut", s(&path), "-m", "LFIN", "-r", "ERGO", "--no-files"][..],
        &["cut", s(&path), "-m", "lfin", "-r", "ERGO", "--no-files"][..],
        &["export", s(&path), "--markers", "LFIN"][..],
    ] {
        let o = run(args);
        assert_exit(&o, 2);
        let e = stderr(&o);
        assert!(
            e.contains("Anna:LFIN") && e.contains("Ben:LFIN") && e.contains("ambiguous"),
            "{args:?}: {e}"
        );
        assert!(o.stdout.is_empty());
    }
    let o = cut(
        &[s(&path)],
        &["-m", "Ben:LFIN", "-r", "ERGO", "--no-files", "--json"],
    );
    assert_exit(&o, 0);
    assert!(json(&o)["signal"]
        .as_str()
        .expect("signal")
        .contains("Ben:LFIN"));
    let o = run(&["export", s(&path), "--markers", "anna:lfin,ERGO"]);
    assert_exit(&o, 0);
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("frame,time,Anna:LFIN_x"));
}

/// With a terminal on stderr a batch draws its progress bar and still finishes, with the same
/// stdout as when stderr is piped (the bar once deadlocked against the stderr lock `main`
/// holds). Nothing but the bar reaches the terminal for a clean batch.
#[cfg(unix)]
#[test]
fn batch_with_a_terminal_on_stderr_draws_a_bar_and_finishes() {
    use std::io::Read;
    use std::os::fd::FromRawFd;
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};

    let dir = TempDir::new("tty");
    let folder = dir.path("s");
    std::fs::create_dir_all(&folder).expect("mkdir");
    for k in 0..4 {
        std::fs::copy(SAMPLE, folder.join(format!("r{k}.c3d"))).expect("copy");
    }
    let args = rowing_args(&[s(&folder)], &["--no-files", "--jobs", "2"]);
    // The real process, with stderr a pipe: no bar.
    let piped = crate::util::spawn(&args);
    assert_exit(&piped, 0);
    assert!(
        piped.stderr.is_empty(),
        "no bar when piped: {}",
        stderr(&piped)
    );

    let (mut master, mut slave) = (0, 0);
    // SAFETY: openpty writes two new descriptors into the integers it is given; the null
    // name, termios and window size pointers are allowed.
    let rc = unsafe {
        libc::openpty(
            &mut master,
            &mut slave,
            std::ptr::null_mut(),
            std::ptr::null(),
            std::ptr::null(),
        )
    };
    assert_eq!(rc, 0, "openpty");
    // SAFETY: both descriptors were just opened and are owned by nothing else.
    let (mut master, slave) = unsafe {
        (
            std::fs::File::from_raw_fd(master),
            std::fs::File::from_raw_fd(slave),
        )
    };
    let mut child = Command::new(env!("CARGO_BIN_EXE_c3dcut"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::from(slave))
        .spawn()
        .expect("c3dcut starts");
    let mut out = child.stdout.take().expect("stdout");
    let reader = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = out.read_to_end(&mut v);
        v
    });
    let tty = std::thread::spawn(move || {
        let mut v = Vec::new();
        let mut buf = [0u8; 4096];
        // Ends with EIO once the child, the last holder of the terminal's other end, exits.
        while let Ok(n) = master.read(&mut buf) {
            if n == 0 {
                break;
            }
            v.extend_from_slice(&buf[..n]);
        }
        v
    });
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("the batch did not finish with a terminal on stderr");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(status.success(), "{status:?}");
    assert_eq!(reader.join().expect("stdout"), piped.stdout);
    let bar = String::from_utf8_lossy(&tty.join().expect("terminal")).into_owned();
    assert!(
        bar.contains("c3dcut: cutting") && bar.contains("4/4 files"),
        "{bar:?}"
    );
}
