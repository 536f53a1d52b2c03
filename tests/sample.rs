//! The bundled sample and the headline job: `samples/rowing.c3d` is what
//! `examples/make_sample.rs` writes, and `c3dcut cut` finds its strokes, writes each to a valid
//! C3D file holding exactly those frames, and reports the paper's table.

use serde_json::Value;

use crate::util::{run, TempDir};

#[allow(dead_code)]
#[path = "../examples/make_sample.rs"]
mod make_sample;

const SAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/samples/rowing.c3d");

#[test]
fn committed_sample_is_what_the_generator_writes() {
    let committed = std::fs::read(SAMPLE).expect("samples/rowing.c3d is committed");
    assert!(
        committed == make_sample::bytes(),
        "samples/rowing.c3d is stale: run `cargo run --example make_sample`"
    );
}

fn cut_json(extra: &[&str]) -> (Value, std::process::Output) {
    let mut args = vec![
        "cut",
        SAMPLE,
        "--marker",
        "LFIN",
        "--reference",
        "ERGO",
        "--json",
    ];
    args.extend_from_slice(extra);
    let out = run(&args);
    let v = serde_json::from_slice(&out.stdout).unwrap_or(Value::Null);
    (v, out)
}

#[test]
fn cut_finds_every_stroke_and_writes_each_phase() {
    let dir = TempDir::new("cut");
    let out_dir = dir.path("phases");
    let (report, out) = cut_json(&["-o", out_dir.to_str().expect("utf-8")]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let phases = report["phases"].as_array().expect("phases");
    // Ten catches make nine strokes.
    assert_eq!(phases.len(), make_sample::CATCHES.len() - 1);
    let original = std::fs::read(SAMPLE).expect("sample");
    let f = c3d::C3dFile::parse(&original).expect("parses");
    for (k, p) in phases.iter().enumerate() {
        let start = p["start_frame"].as_u64().expect("start");
        let end = p["end_frame"].as_u64().expect("end");
        // Frame numbers as in the file (which starts at 1); the true catch ± 2 frames of noise.
        let truth = make_sample::CATCHES[k] as u64 + 1;
        assert!(
            start.abs_diff(truth) <= 2,
            "phase {}: start {start}, catch {truth}",
            k + 1
        );
        assert_eq!(p["frames"].as_u64(), Some(end - start + 1));
        if k > 0 {
            assert_eq!(
                phases[k - 1]["end_frame"].as_u64(),
                Some(start),
                "neighbours share a boundary"
            );
        }
        // The per-phase statistics are those of the distance over the inclusive range.
        let lfin = f.trajectory(0);
        let ergo = f.trajectory(2);
        let d: Vec<f64> = (start..=end)
            .filter_map(|fr| {
                let i = (fr - 1) as usize;
                match (lfin[i], ergo[i]) {
                    (Some(a), Some(b)) => Some(
                        (0..3)
                            .map(|c| (f64::from(a[c]) - f64::from(b[c])).powi(2))
                            .sum::<f64>()
                            .sqrt(),
                    ),
                    _ => None,
                }
            })
            .collect();
        let max = d.iter().copied().fold(f64::MIN, f64::max);
        let min = d.iter().copied().fold(f64::MAX, f64::min);
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        assert!((p["max"].as_f64().expect("max") - max).abs() < 1e-6);
        assert!((p["min"].as_f64().expect("min") - min).abs() < 1e-6);
        assert!((p["mean"].as_f64().expect("mean") - mean).abs() < 1e-6);
        // The phase file: a valid C3D holding exactly the original's frames start..=end.
        let path = p["file"].as_str().expect("phase file");
        let bytes = std::fs::read(path).expect("phase file written");
        let g = c3d::C3dFile::parse(&bytes).expect("phase file parses");
        assert_eq!(g.first_frame(), start as i64);
        assert_eq!(g.last_frame(), end as i64);
        assert_eq!(g.analog_info().samples_per_frame, 10);
        for (i, frame) in g.frames().enumerate() {
            let orig = f.frame((start - 1) as usize + i).expect("frame");
            assert!(frame.raw() == orig.raw());
        }
    }
    // The stroke with the marker gap is flagged, not dropped.
    assert!(phases
        .iter()
        .any(|p| !p["flags"].as_array().expect("flags").is_empty()));
    // A second run does not overwrite without --force, and leaves the files as they were.
    let (_, again) = cut_json(&["-o", out_dir.to_str().expect("utf-8")]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    let (_, forced) = cut_json(&["-o", out_dir.to_str().expect("utf-8"), "--force"]);
    assert!(forced.status.success());
}

#[test]
fn paper_method_agrees_on_the_clean_sample() {
    let (robust, _) = cut_json(&["--no-files"]);
    let (paper, out) = cut_json(&["--no-files", "--method", "paper"]);
    assert!(out.status.success());
    let bounds = |v: &Value| -> Vec<u64> {
        v["phases"]
            .as_array()
            .expect("phases")
            .iter()
            .map(|p| p["start_frame"].as_u64().expect("start"))
            .collect()
    };
    assert_eq!(bounds(&paper), bounds(&robust));
    assert_eq!(paper["method"], "paper");
    // The paper's midline is (max + min) / 2 of the whole signal.
    let mid = paper["midline"].as_f64().expect("midline");
    assert!(mid > 900.0 && mid < 1000.0, "{mid}");
}

#[test]
fn cut_errors_and_empty_results() {
    let missing = run(&["cut", SAMPLE, "-m", "NOPE", "-r", "ERGO", "--no-files"]);
    assert_eq!(missing.status.code(), Some(2));
    let err = String::from_utf8_lossy(&missing.stderr);
    assert!(
        err.starts_with("c3dcut: ")
            && err.contains("\"NOPE\"")
            && err.contains("of 4 markers")
            && err.contains("c3dcut info"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");

    let no_reference = run(&["cut", SAMPLE, "-m", "LFIN", "--no-files"]);
    assert_eq!(no_reference.status.code(), Some(2));

    // A static marker against itself has no phases to find.
    let constant = run(&["cut", SAMPLE, "-m", "ERGO", "-r", "ERGO", "--no-files"]);
    assert_eq!(constant.status.code(), Some(2));

    // Less than two strokes: the command ran, the answer is "none", exit 1.
    let dir = TempDir::new("cut-short");
    let short = dir.path("short.c3d");
    let crop = run(&[
        "crop",
        SAMPLE,
        "--frames",
        "1..300",
        "-o",
        short.to_str().expect("utf-8"),
    ]);
    assert!(crop.status.success());
    let none = run(&[
        "cut",
        short.to_str().expect("utf-8"),
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--no-files",
    ]);
    assert_eq!(
        none.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&none.stderr)
    );

    // The paper's method has no tuning knobs.
    let knob = run(&[
        "cut",
        SAMPLE,
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--method",
        "paper",
        "--lowpass",
        "6",
    ]);
    assert_eq!(knob.status.code(), Some(2));
}

#[test]
fn csv_report_and_plot() {
    let dir = TempDir::new("cut-csv");
    let svg = dir.path("signal.svg");
    let out = run(&[
        "cut",
        SAMPLE,
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--no-files",
        "--csv",
        "--plot",
        svg.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success());
    let mut rdr = csv::Reader::from_reader(&out.stdout[..]);
    let headers = rdr.headers().expect("headers").clone();
    assert_eq!(&headers[1], "phase");
    assert_eq!(rdr.records().count(), 9);
    let plot = std::fs::read_to_string(&svg).expect("plot written");
    assert!(
        plot.starts_with("<svg") && plot.matches("stroke=\"#D62728\"").count() == 10,
        "one line per boundary"
    );
}

#[test]
fn cut_json_warnings_are_objects_like_info_gives() {
    let dir = TempDir::new("cut-warnings");
    let short = dir.path("short.c3d");
    let short = short.to_str().expect("utf-8");
    assert!(run(&["crop", SAMPLE, "--frames", "1..300", "-o", short])
        .status
        .success());
    let out = run(&[
        "cut",
        short,
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--no-files",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let warnings = v["warnings"].as_array().expect("warnings");
    let few = warnings
        .iter()
        .find(|w| w["code"] == "few-boundaries")
        .unwrap_or_else(|| panic!("{warnings:?}"));
    assert!(few["message"]
        .as_str()
        .is_some_and(|m| m.contains("found 1 boundary; at least 2 are needed")));
    assert!(few["offset"].is_null(), "{few}");
    // The text report keeps the message on stderr, as before.
    let text = run(&["cut", short, "-m", "LFIN", "-r", "ERGO", "--no-files"]);
    let err = String::from_utf8_lossy(&text.stderr);
    assert!(
        err.contains("no phases found (") && err.contains("at least 2 are needed"),
        "{err}"
    );
}

#[test]
fn a_bad_signal_is_a_usage_error() {
    let out = run(&["cut", SAMPLE, "-m", "LFIN", "--signal", "planar:xx"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("invalid value 'planar:xx' for '--signal <SIGNAL>'") && err.contains("--help"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}
