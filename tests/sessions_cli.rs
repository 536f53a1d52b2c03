//! Whole training sessions through `c3dcut cut` (issue 7): the same
//! generator as the crate's session tests writes C3D files with the c3d
//! crate's model writer, and the CLI must find every true catch (exactly on
//! clean files, within ±3 frames with noise), with no missed and no false
//! boundary. Also `--skip-flagged` and the per-phase `local` report.

#[path = "../crates/phases/tests/common/session.rs"]
mod session;

use c3d::write::{to_vec, WriteOptions};
use c3d::C3d;
use serde_json::Value;
use session::{Noise, Session};

use crate::util::{boundary_frames, run_json, TempDir};

/// Where the erg post is, mm.
const POST: [f32; 3] = [1200.0, 300.0, 900.0];

/// A C3D file of `s`: LFIN moves along x away from ERGO by the session's
/// distance; `extra` more markers stand still near the post. Every
/// coordinate of every marker gets white noise of SD `noise_mm`; `signal_noise`
/// (a fraction of the range) is added to LFIN's x only.
fn write(
    s: &Session,
    extra: usize,
    noise_mm: f64,
    signal_noise: f64,
    seed: u64,
    path: &std::path::Path,
) {
    let mut rng = Noise::new(seed);
    let mut jitter = |v: f32, sd: f64| {
        if sd > 0.0 {
            v + (sd * rng.normal()) as f32
        } else {
            v
        }
    };
    let mut m = C3d::new(s.rate_hz as f32);
    let hand: Vec<Option<[f32; 3]>> =
        s.d.iter()
            .map(|&d| {
                let x = POST[0] + d as f32;
                let x = jitter(x, signal_noise * session::RANGE);
                Some([
                    jitter(x, noise_mm),
                    jitter(POST[1], noise_mm),
                    jitter(POST[2], noise_mm),
                ])
            })
            .collect();
    let post: Vec<Option<[f32; 3]>> = (0..s.d.len())
        .map(|_| Some(POST.map(|c| jitter(c, noise_mm))))
        .collect();
    m.add_point("LFIN", &hand);
    m.add_point("ERGO", &post);
    for k in 0..extra {
        let at = [
            POST[0] - 100.0 * k as f32,
            POST[1] + 50.0,
            POST[2] + 10.0 * k as f32,
        ];
        let t: Vec<Option<[f32; 3]>> = (0..s.d.len())
            .map(|_| Some(at.map(|c| jitter(c, noise_mm))))
            .collect();
        m.add_point(&format!("M{k:02}"), &t);
    }
    let bytes = to_vec(&m, &WriteOptions::default()).expect("write");
    std::fs::write(path, bytes).expect("save");
}

/// `c3dcut cut FILE -m LFIN -r ERGO` plus `args`, as an argument list.
fn cut_args<'a>(path: &'a std::path::Path, args: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "cut",
        path.to_str().expect("utf-8"),
        "-m",
        "LFIN",
        "-r",
        "ERGO",
    ];
    a.extend_from_slice(args);
    a
}

/// `c3dcut cut FILE -m LFIN -r ERGO --json` plus `args`.
fn cut(path: &std::path::Path, args: &[&str]) -> Value {
    let mut a = vec!["--json"];
    a.extend_from_slice(args);
    run_json(&cut_args(path, &a))
}

/// Boundaries as 0-based samples (the file's first frame is 1).
fn boundaries(report: &Value) -> Vec<usize> {
    boundary_frames(report)
        .into_iter()
        .map(|b| b as usize - 1)
        .collect()
}

/// The session clean (exact) and with 1 % noise (±3 frames), through the CLI.
fn clean_and_noisy(name: &str, s: &Session) {
    let dir = TempDir::new("sessions");
    let clean = dir.path("clean.c3d");
    write(s, 0, 0.0, 0.0, 1, &clean);
    s.check(&boundaries(&cut(&clean, &["--no-files"])), 0, name);
    let noisy = dir.path("noisy.c3d");
    write(s, 0, 0.0, 0.01, 2, &noisy);
    let worst = s.check(&boundaries(&cut(&noisy, &["--no-files"])), 3, name);
    println!(
        "cli {name}: {} catches, clean exact, 1 % noise worst {worst} frames",
        s.catches.len()
    );
}

#[test]
fn cli_rate_steps_from_18_to_36() {
    let strokes = session::rate_steps(&[18.0, 22.0, 26.0, 30.0, 36.0, 18.0], 60.0);
    clean_and_noisy("rate steps", &session::sample(100.0, &strokes, 0.35));
}

#[test]
fn cli_continuous_ramp_16_to_36_at_50_hz() {
    let strokes = session::ramp(16.0, 36.0, 600.0);
    clean_and_noisy("ramp", &session::sample(50.0, &strokes, 0.35));
}

#[test]
fn cli_alternating_strong_and_weak_strokes() {
    let strokes = session::alternating(2.0, &[1.0, 0.7], 300.0);
    clean_and_noisy("alternating reach", &session::sample(100.0, &strokes, 0.35));
}

#[test]
fn cli_stroke_periods_with_a_super_period() {
    let strokes = session::super_period(&[1.8, 2.0, 2.6, 2.0, 1.6], 300.0);
    clean_and_noisy("super-period", &session::sample(100.0, &strokes, 0.35));
}

#[test]
fn cli_intervals_with_rests_skip_flagged_phases() {
    let rests = [30.0, 60.0, 120.0, 180.0];
    let s = session::sample(100.0, &session::intervals(26.0, 90.0, &rests, false), 0.35);
    clean_and_noisy("intervals", &s);
    let dir = TempDir::new("skip-flagged");
    let file = dir.path("intervals.c3d");
    write(&s, 0, 0.0, 0.01, 3, &file);
    let out = dir.path("phases");
    let report = cut(
        &file,
        &["--skip-flagged", "-o", out.to_str().expect("utf-8")],
    );
    let phases = report["phases"].as_array().expect("phases");
    assert_eq!(
        phases.len() + 1,
        s.catches.len(),
        "every phase stays in the report"
    );
    let rest: Vec<&Value> = phases
        .iter()
        .filter(|p| {
            p["flags"]
                .as_array()
                .is_some_and(|f| f.iter().any(|f| f["kind"] == "rest"))
        })
        .collect();
    assert_eq!(rest.len(), rests.len());
    for (p, want) in rest.iter().zip(rests) {
        let flag = p["flags"]
            .as_array()
            .and_then(|f| f.iter().find(|f| f["kind"] == "rest"))
            .expect("rest");
        let got = flag["seconds"].as_f64().expect("seconds");
        assert!((got - want).abs() < 0.1, "rest of {got} s for {want} s");
        assert!(p["file"].is_null(), "a flagged phase gets no file");
    }
    let flagged = phases
        .iter()
        .filter(|p| !p["flags"].as_array().expect("flags").is_empty())
        .count();
    let written = std::fs::read_dir(&out).expect("out dir").count();
    assert_eq!(written, phases.len() - flagged);
    // A file under a flagged phase's name does not block a cut that will not write it.
    std::fs::remove_dir_all(&out).expect("clear the phases");
    std::fs::create_dir_all(&out).expect("phases folder");
    let width = phases.len().to_string().len().max(2);
    let stale = out.join(format!("intervals_phase{:0width$}.c3d", rest[0]["phase"]));
    std::fs::write(&stale, b"stale").expect("stale file");
    let again = cut(
        &file,
        &["--skip-flagged", "-o", out.to_str().expect("utf-8")],
    );
    assert_eq!(again["phases"], report["phases"], "the same cut again");
    assert_eq!(std::fs::read(&stale).expect("stale file"), b"stale");
    assert_eq!(
        std::fs::read_dir(&out).expect("out dir").count(),
        written + 1
    );
    assert!(phases.iter().all(|p| p["local"]["period_s"]
        .as_f64()
        .is_some_and(|v| (v - 60.0 / 26.0).abs() < 0.1)));
    assert!(phases
        .iter()
        .all(|p| p["local"]["band"].as_f64().is_some_and(|v| v > 0.0)));
    println!(
        "cli intervals: {} phases, {flagged} flagged, {written} files written",
        phases.len()
    );
}

#[test]
fn cli_one_hour_at_200_hz_with_1_percent_noise() {
    let s = session::sample(200.0, &session::wandering(2.0, 2.6, 0.05, 3600.0, 11), 0.35);
    let dir = TempDir::new("hour");
    let file = dir.path("hour.c3d");
    write(&s, 0, 0.0, 0.01, 12, &file);
    let worst = s.check(&boundaries(&cut(&file, &["--no-files"])), 3, "hour");
    println!(
        "cli one hour: {} frames, {} catches, 1 % noise worst {worst} frames",
        s.d.len(),
        s.catches.len()
    );
}

#[test]
fn cli_ten_minutes_40_markers_with_1_5_mm_noise() {
    // The issue's measurement: 100 Hz, stroke periods between 1.9 and 2.2 s.
    let s = session::sample(100.0, &session::wandering(1.9, 2.2, 0.04, 600.0, 21), 0.35);
    let dir = TempDir::new("forty");
    let file = dir.path("row.c3d");
    write(&s, 38, 1.5, 0.0, 22, &file);
    let report = cut(&file, &["--no-files"]);
    let worst = s.check(&boundaries(&report), 3, "40 markers");
    let paper = boundaries(&cut(&file, &["--no-files", "--method", "paper"]));
    println!(
        "cli 10 min, 40 markers: {} catches, robust worst {worst} frames; paper finds {} boundaries",
        s.catches.len(),
        paper.len()
    );
}

/// `cut --csv` ends each row with the phase's local threshold, the same
/// numbers as the JSON's `local`; with the paper method those cells are
/// empty.
#[test]
fn cli_csv_carries_the_local_threshold() {
    let s = session::sample(100.0, &session::rate_steps(&[20.0, 30.0], 60.0), 0.35);
    let dir = TempDir::new("csv-local");
    let file = dir.path("steps.c3d");
    write(&s, 0, 0.0, 0.01, 5, &file);
    let csv = |method: &str| {
        let o = crate::util::run(&cut_args(
            &file,
            &["--no-files", "--csv", "--method", method],
        ));
        assert_eq!(o.status.code(), Some(0), "{o:?}");
        crate::cli::csv_rows(&o.stdout)
    };
    let fields = ["midline", "band", "period_s", "min_phase_s"];
    let (header, rows) = csv("robust");
    // The local threshold's columns come last but the phase's events.
    assert_eq!(header.last().map(String::as_str), Some("events"));
    let at = header.len() - 1 - fields.len();
    let local = at..at + fields.len();
    let want: Vec<String> = fields.iter().map(|f| format!("local_{f}")).collect();
    assert_eq!(
        header[local.clone()],
        want[..],
        "the local columns come last"
    );
    let report = cut(&file, &["--no-files"]);
    let phases = report["phases"].as_array().expect("phases");
    assert_eq!(rows.len(), phases.len());
    for (row, phase) in rows.iter().zip(phases) {
        for (cell, field) in row[local.clone()].iter().zip(fields) {
            let want = phase["local"][field].as_f64().expect("local field");
            let got: f64 = cell.parse().expect("a number");
            // serde_json's parsing may be one unit in the last place off.
            assert!(
                (got - want).abs() <= 1e-12 * want.abs(),
                "phase {} {field}: {got} in the CSV, {want} in the JSON",
                phase["phase"]
            );
        }
    }
    let (paper_header, paper_rows) = csv("paper");
    assert_eq!(paper_header, header);
    assert!(!paper_rows.is_empty());
    assert!(paper_rows
        .iter()
        .all(|row| row[local.clone()].iter().all(String::is_empty)));
}
