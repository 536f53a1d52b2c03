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

// Analog signals at their own rate, boundaries always reported, and `cut --frames` (issue 15,
// and `cut --frames` of issue 16).

/// A synthetic recording with no markers and one analog channel `label` at `per_frame` samples
/// per frame, frames at `frame_rate`: `value(t)` at each sample's time `t` (seconds from the
/// start of the capture), plus white noise of SD `noise`. Written as Intel float32 by the
/// project's writer; with `first_frame` 0 the header is set to frame 0 after writing.
#[allow(clippy::too_many_arguments)]
fn write_analog(
    path: &std::path::Path,
    frame_rate: f64,
    per_frame: usize,
    frames: usize,
    first_frame: u32,
    label: &str,
    units: &str,
    value: impl Fn(f64) -> f64,
    noise: f64,
    seed: u64,
) {
    let mut rng = Noise::new(seed);
    let mut m = C3d::new(frame_rate as f32);
    m.frame_count = frames;
    m.first_frame = i64::from(first_frame.max(1));
    m.analog_labels = vec![label.into()];
    m.analog_descriptions = vec![String::new()];
    m.analog_samples_per_frame = per_frame;
    m.analog_scales = vec![1.0];
    m.analog_offsets = vec![0];
    let rate = frame_rate * per_frame as f64;
    m.analog_data = (0..frames * per_frame)
        .map(|k| (value(k as f64 / rate) + noise * rng.normal()) as f32)
        .collect();
    m.set_parameter(
        "ANALOG",
        "UNITS",
        c3d::model::Value::strings(&[units], units.len()),
    );
    let mut bytes = to_vec(
        &m,
        &WriteOptions::new(c3d::Processor::Intel, c3d::Storage::Float32),
    )
    .expect("write");
    if first_frame == 0 {
        // Header words 4 and 5 (bytes 6..10, Intel: little-endian) are the first and last
        // frame numbers; the writer keeps a first frame of at least 1.
        let last = u16::try_from(frames - 1).expect("a short file");
        bytes[6..8].copy_from_slice(&0u16.to_le_bytes());
        bytes[8..10].copy_from_slice(&last.to_le_bytes());
    }
    std::fs::write(path, bytes).expect("save");
}

/// A periodic signal whose cycles run between the given minima times: `mid − amp ×
/// cos(2π u)`, where `u` is the fraction of the cycle since the last minimum (before the first
/// and after the last minimum, the neighbouring cycle's period continues).
fn cycles(minima: &[f64], mid: f64, amp: f64) -> impl Fn(f64) -> f64 + '_ {
    move |t| {
        let n = minima.len();
        let k = minima.partition_point(|&m| m <= t);
        let (a, b) = match k {
            0 => (minima[0] - (minima[1] - minima[0]), minima[0]),
            k if k == n => (minima[n - 1], 2.0 * minima[n - 1] - minima[n - 2]),
            k => (minima[k - 1], minima[k]),
        };
        let u = (t - a) / (b - a);
        mid - amp * (2.0 * std::f64::consts::PI * u).cos()
    }
}

/// Minima at `start` and after each period in turn.
fn minima_after(start: f64, periods: &[f64]) -> Vec<f64> {
    let mut t = vec![start];
    for p in periods {
        t.push(t[t.len() - 1] + p);
    }
    t
}

/// The `boundaries` of a `cut --json` report as (frame, time_s).
fn json_boundaries(report: &Value) -> Vec<(u64, f64)> {
    report["boundaries"]
        .as_array()
        .expect("boundaries")
        .iter()
        .map(|b| {
            (
                b["frame"].as_u64().expect("frame"),
                b["time_s"].as_f64().expect("time_s"),
            )
        })
        .collect()
}

/// Each boundary lies within `tol_s` of its true minimum (one boundary per minimum), its
/// frame is the frame holding its sample, and the phases start and end on the boundaries,
/// neighbours sharing theirs. Returns the worst error in seconds.
fn check_at_the_sample(report: &Value, truth: &[f64], tol_s: f64, frame_rate: f64) -> f64 {
    let b = json_boundaries(report);
    let first = report["first_frame"].as_u64().expect("first_frame");
    assert_eq!(b.len(), truth.len(), "one boundary per minimum: {b:?}");
    let mut worst = 0.0f64;
    for ((frame, time), want) in b.iter().zip(truth) {
        worst = worst.max((time - want).abs());
        assert!(
            (time - want).abs() <= tol_s,
            "boundary at {time} s, the minimum at {want} s"
        );
        // The sample's frame: time × frame rate, whole frames, numbered as in the file.
        let holding = first + (time * frame_rate + 1e-9).floor() as u64;
        assert_eq!(*frame, holding, "the frame holding the sample at {time} s");
    }
    let phases = report["phases"].as_array().expect("phases");
    assert_eq!(phases.len(), truth.len() - 1);
    for (k, p) in phases.iter().enumerate() {
        assert_eq!(p["start_frame"].as_u64(), Some(b[k].0));
        assert_eq!(p["end_frame"].as_u64(), Some(b[k + 1].0));
        assert_eq!(p["start_time_s"].as_f64(), Some(b[k].1));
        assert_eq!(p["end_time_s"].as_f64(), Some(b[k + 1].1));
        let frames = b[k + 1].0 - b[k].0 + 1;
        assert_eq!(p["frames"].as_u64(), Some(frames), "whole frames");
        let d = p["duration_s"].as_f64().expect("duration");
        assert!(
            (d - (b[k + 1].1 - b[k].1)).abs() < 1e-9,
            "duration at the sample"
        );
    }
    worst
}

/// The isokinetic shape (`c3dorg-s35-MegaElectronics_Isokinetic.c3d`): frames at 1 Hz, a knee
/// angle at 1250 Hz, 8 cycles of 3.1–3.4 s with 1 % noise. `--signal analog:Angle` with the
/// defaults cuts on the samples: 8 phases, every boundary within 0.1 s of the true minimum,
/// the statistics of the samples, the phase files in whole frames.
#[test]
fn cli_analog_knee_angle_at_1250_hz_with_frames_at_1_hz() {
    let periods = [3.2, 3.1, 3.3, 3.4, 3.2, 3.1, 3.3, 3.2];
    let truth = minima_after(2.0, &periods);
    let dir = TempDir::new("isokinetic");
    let file = dir.path("knee.c3d");
    // 30 frames, 30 s: from 2 s before the first minimum to 2.2 s after the last. Angle
    // 10–90 deg, noise SD 0.8 deg (1 % of the range).
    let angle = cycles(&truth, 50.0, 40.0);
    write_analog(&file, 1.0, 1250, 30, 1, "Angle", "deg", &angle, 0.8, 35);
    let f = file.to_str().expect("utf-8");
    let out_dir = dir.path("phases");
    let report = run_json(&[
        "cut",
        f,
        "--signal",
        "analog:Angle",
        "--json",
        "-o",
        out_dir.to_str().expect("utf-8"),
    ]);
    assert_eq!(report["sample_rate_hz"].as_f64(), Some(1250.0));
    assert_eq!(report["samples_per_frame"].as_u64(), Some(1250));
    assert_eq!(
        report["sampling"].as_str(),
        Some(
            "analog Angle at 1250 Hz, frames at 1 Hz: boundaries at the sample, phase files \
             in whole frames"
        )
    );
    let worst = check_at_the_sample(&report, &truth, 0.1, 1.0);
    // The statistics are the samples': each phase's minimum is a noisy 10 deg at a boundary
    // (a mean per frame would be far above it).
    for p in report["phases"].as_array().expect("phases") {
        let min = p["min"].as_f64().expect("min");
        let max = p["max"].as_f64().expect("max");
        assert!((5.0..10.0).contains(&min), "min {min}");
        assert!((90.0..95.0).contains(&max), "max {max}");
        // Each phase file holds the whole frames from the start to the end boundary.
        let phase_file = p["file"].as_str().expect("phase file");
        let info = run_json(&["info", phase_file, "--json"]);
        assert_eq!(info["first_frame"].as_u64(), p["start_frame"].as_u64());
        assert_eq!(info["frame_count"].as_u64(), p["frames"].as_u64(), "{info}");
    }
    // The text report says so too.
    let text = crate::util::run(&["cut", f, "--signal", "analog:Angle", "--no-files"]);
    let text = String::from_utf8_lossy(&text.stdout).into_owned();
    assert!(
        text.lines().nth(1).is_some_and(|l| l
            .trim()
            .starts_with("analog Angle at 1250 Hz, frames at 1 Hz")),
        "{text}"
    );
    println!("cli isokinetic shape: 8 phases, worst boundary {worst:.4} s from the minimum");
}

/// A common lab shape: frames at 100 Hz, a force plate at 1000 Hz, numbered from frame 0
/// (OptiTrack does this). The boundaries are at the sample, their frames numbered as in the
/// file, their times from the start of the capture.
#[test]
fn cli_analog_force_at_1000_hz_with_frames_at_100_hz_from_frame_0() {
    let periods = [1.10, 1.05, 1.12, 1.08, 1.15, 1.10, 1.04, 1.09, 1.11, 1.07];
    let truth = minima_after(0.73, &periods);
    let dir = TempDir::new("force");
    let file = dir.path("force.c3d");
    // 12.2 s: 1220 frames, ending half a cycle after the last minimum. Force 100–1100 N,
    // noise SD 10 N (1 % of the range).
    let frames = 1220;
    let force = cycles(&truth, 600.0, 500.0);
    write_analog(&file, 100.0, 10, frames, 0, "Fz", "N", &force, 10.0, 36);
    let f = file.to_str().expect("utf-8");
    let report = run_json(&["cut", f, "--signal", "analog:Fz", "--json", "--no-files"]);
    assert_eq!(report["first_frame"].as_u64(), Some(0));
    assert_eq!(report["sample_rate_hz"].as_f64(), Some(1000.0));
    let worst = check_at_the_sample(&report, &truth, 0.1, 100.0);
    // The CSV carries the two times.
    let csv = crate::util::run(&["cut", f, "--signal", "analog:Fz", "--csv", "--no-files"]);
    let (header, rows) = crate::cli::csv_rows(&csv.stdout);
    let col = |name: &str| header.iter().position(|h| h == name).expect(name);
    let (start, end) = (col("start_time_s"), col("end_time_s"));
    for (row, p) in rows
        .iter()
        .zip(report["phases"].as_array().expect("phases"))
    {
        let cell = |i: usize| row[i].parse::<f64>().expect("a time");
        assert_eq!(Some(cell(start)), p["start_time_s"].as_f64());
        assert_eq!(Some(cell(end)), p["end_time_s"].as_f64());
    }
    println!("cli force at 1000 Hz from frame 0: worst boundary {worst:.4} s from the minimum");
}

/// On a marker signal the boundaries are the phases' frames, at `(frame − first) / rate`; on
/// a file numbered from frame 0 too.
#[test]
fn cli_boundaries_of_a_marker_signal_from_frame_0_and_1() {
    let s = session::sample(100.0, &session::steady(24.0, 30.0), 0.35);
    let dir = TempDir::new("boundaries");
    let file = dir.path("row.c3d");
    write(&s, 0, 0.0, 0.0, 1, &file);
    let zero = dir.path("row0.c3d");
    let mut bytes = std::fs::read(&file).expect("read");
    let last = u16::try_from(s.d.len() - 1).expect("short");
    bytes[6..8].copy_from_slice(&0u16.to_le_bytes());
    bytes[8..10].copy_from_slice(&last.to_le_bytes());
    std::fs::write(&zero, bytes).expect("save");
    for (path, first) in [(&file, 1u64), (&zero, 0)] {
        let report = cut(path, &["--no-files"]);
        assert_eq!(report["first_frame"].as_u64(), Some(first));
        let b = json_boundaries(&report);
        let frames: Vec<u64> = b.iter().map(|(f, _)| *f).collect();
        assert_eq!(frames, boundary_frames(&report));
        let want: Vec<u64> = s.catches.iter().map(|&c| c as u64 + first).collect();
        assert_eq!(frames, want, "first frame {first}");
        for (frame, time) in b {
            assert!(((frame - first) as f64 / 100.0 - time).abs() < 1e-12);
        }
    }
}

/// A window holding one catch: one boundary and no phase, exit 1; the JSON lists the
/// boundary, and the text report names it.
#[test]
fn cli_one_boundary_is_reported_and_exits_1() {
    let periods = [3.2, 3.1, 3.3, 3.4];
    let truth = minima_after(2.0, &periods);
    let dir = TempDir::new("one-boundary");
    let file = dir.path("knee.c3d");
    let angle = cycles(&truth, 50.0, 40.0);
    write_analog(&file, 10.0, 125, 160, 1, "Angle", "deg", &angle, 0.0, 1);
    let f = file.to_str().expect("utf-8");
    // Frames 71..101 are 7.0–10.0 s: the minimum at 8.3 s and most of a cycle around it.
    let args = [
        "cut",
        f,
        "--signal",
        "analog:Angle",
        "--frames",
        "71..101",
        "--method",
        "paper",
        "--no-files",
    ];
    let json_args: Vec<&str> = args.iter().copied().chain(["--json"]).collect();
    let o = crate::util::run(&json_args);
    assert_eq!(o.status.code(), Some(1), "{o:?}");
    let report: Value = serde_json::from_slice(&o.stdout).expect("json");
    let b = json_boundaries(&report);
    assert_eq!(b.len(), 1, "{b:?}");
    let (frame, time) = b[0];
    assert!((time - 8.3).abs() < 0.01, "{time}");
    assert_eq!(frame, 84, "frame 84 holds 8.3 s at 10 Hz");
    assert!(report["phases"].as_array().expect("phases").is_empty());
    let o = crate::util::run(&args);
    assert_eq!(o.status.code(), Some(1), "{o:?}");
    let text = String::from_utf8_lossy(&o.stdout);
    let named = format!("1 boundary, at frame 84 ({time:.3} s)");
    assert!(text.contains(&named), "{text}");
}

/// `cut --frames A..B` is the cut of the file cropped to A..B: the same report (frames,
/// times, statistics) and the same phase files, byte for byte; open ends as for `crop`.
#[test]
fn cli_cut_frames_equals_crop_then_cut() {
    let s = session::sample(100.0, &session::rate_steps(&[20.0, 30.0], 40.0), 0.35);
    let dir = TempDir::new("cut-frames");
    let file = dir.path("row.c3d");
    write(&s, 2, 0.5, 0.01, 7, &file);
    let f = file.to_str().expect("utf-8");
    for range in ["500..3000", "1234..", "..2500"] {
        let cropped_dir = dir.path(&format!("crop-{range}"));
        std::fs::create_dir_all(&cropped_dir).expect("dir");
        let cropped = cropped_dir.join("row.c3d");
        let c = cropped.to_str().expect("utf-8");
        let o = crate::util::run(&["crop", f, "--frames", range, "-o", c]);
        assert_eq!(o.status.code(), Some(0), "{o:?}");
        let (a, b) = (
            dir.path(&format!("a-{range}")),
            dir.path(&format!("b-{range}")),
        );
        let (a_s, b_s) = (a.to_str().expect("utf-8"), b.to_str().expect("utf-8"));
        let mut windowed = run_json(&cut_args(&file, &["--json", "--frames", range, "-o", a_s]));
        let mut whole = run_json(&cut_args(&cropped, &["--json", "-o", b_s]));
        assert!(!json_boundaries(&windowed).is_empty(), "{range}");
        // The window is numbered as in the file, and its times are from the start of the
        // capture; so are the cropped file's, whose clock (`c3d::Clock`: frame 1 at 0 s) puts
        // its first frame, `start`, at (start − 1) / rate: the times are the same.
        let start = windowed["window"][0].as_u64().expect("window");
        assert_eq!(windowed["first_frame"].as_u64(), Some(1));
        assert_eq!(whole["first_frame"].as_u64(), Some(start));
        let times = |r: &mut Value| -> Vec<f64> {
            let mut t = Vec::new();
            let mut take = |v: &mut Value| t.push(v.take().as_f64().expect("a time"));
            for b in r["boundaries"].as_array_mut().expect("boundaries") {
                take(&mut b["time_s"]);
            }
            for p in r["phases"].as_array_mut().expect("phases") {
                take(&mut p["start_time_s"]);
                take(&mut p["end_time_s"]);
            }
            t
        };
        let (tw, tc) = (times(&mut windowed), times(&mut whole));
        assert_eq!(tw.len(), tc.len());
        for (w, c) in tw.iter().zip(&tc) {
            assert!(
                (w - c).abs() < 1e-9,
                "--frames {range}: {w} s, cropped {c} s"
            );
        }
        // Everything else but the file's own name, its frames and the paths written agrees.
        for r in [&mut windowed, &mut whole] {
            for key in ["file", "out_dir", "first_frame", "frame_count", "window"] {
                r[key] = Value::Null;
            }
            for p in r["phases"].as_array_mut().expect("phases") {
                p["file"] = Value::Null;
            }
        }
        assert_eq!(windowed, whole, "--frames {range}");
        let names = |d: &std::path::Path| {
            let mut v: Vec<String> = std::fs::read_dir(d)
                .expect("phase folder")
                .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
                .collect();
            v.sort();
            v
        };
        assert_eq!(names(&a), names(&b));
        for name in names(&a) {
            let same = std::fs::read(a.join(&name)).expect("a")
                == std::fs::read(b.join(&name)).expect("b");
            assert!(same, "{name} differs for --frames {range}");
        }
    }
    // A range outside the file is an error naming it, as for crop.
    let o = crate::util::run(&cut_args(&file, &["--frames", "10..99999", "--no-files"]));
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--frames 10..99999"),
        "{o:?}"
    );
}
