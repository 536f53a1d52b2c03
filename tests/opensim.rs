//! `export --trc`, `--mot`, `--forces` and their options as users run them: OpenSim's layouts
//! line by line on synthetic files, values against the CSV export and the library on corpus
//! files, units, exit codes and flag conflicts. (OpenSim itself reads the files back in the
//! Python tests, `crates/python/tests/test_opensim.py`.)

use std::path::PathBuf;
use std::process::Output;

use c3d::model::Value;
use c3d::write::{to_vec, WriteOptions};
use c3d::{C3d, Processor, Storage};

use crate::util::{corpus_file, require_corpus, run, TempDir};

fn s(p: &std::path::Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn text(b: &[u8]) -> String {
    String::from_utf8(b.to_vec()).expect("UTF-8")
}

/// Runs in-process and asserts the exit code, showing stderr otherwise.
#[track_caller]
fn run_code(args: &[&str], code: i32) -> Output {
    let o = run(args);
    assert_eq!(
        o.status.code(),
        Some(code),
        "{args:?}: stderr:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// Three frames numbered from 10 at 50 Hz: `HAND` (missing in frame 11) and `BASE` (missing
/// in frame 12, so the row ends in empty cells), with `units` and `y_screen` as POINT:UNITS
/// and POINT:Y_SCREEN.
fn markers_file(dir: &TempDir, units: &str, y_screen: &str) -> PathBuf {
    let mut m = C3d::new(50.0);
    m.first_frame = 10;
    m.add_point(
        "HAND",
        &[Some([1.5, -2.0, 800.0]), None, Some([3.25, 0.0, 801.0])],
    );
    m.add_point(
        "BASE",
        &[Some([0.0, 10.0, -0.5]), Some([0.125, 10.0, -0.5]), None],
    );
    m.set_parameter("POINT", "UNITS", Value::string(units));
    m.set_parameter("POINT", "Y_SCREEN", Value::string(y_screen));
    let p = dir.path(&format!("markers-{units}.c3d"));
    let bytes = to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Float32)).expect("writes");
    std::fs::write(&p, bytes).expect("written");
    p
}

/// The whole TRC of the synthetic file, byte for byte: OpenSim's header lines, tabs where
/// OpenSim's writer puts them, frames numbered as in the file, times on the file's clock
/// (frame 10 is 0.18 s: the clock counts from frame 1), invalid samples as empty cells.
#[test]
fn trc_layout_line_by_line() {
    let dir = TempDir::new("trc-layout");
    let f = markers_file(&dir, "mm", "+Z");
    let out = dir.path("walk.trc");
    let o = run_code(&["export", s(&f), "--trc", "-o", s(&out)], 0);
    assert!(o.stderr.is_empty() && o.stdout.is_empty());
    let want = "PathFileType\t4\t(X/Y/Z)\twalk.trc\n\
        DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n\
        50\t50\t3\t2\tmm\t50\t10\t3\n\
        Frame#\tTime\tHAND\t\t\tBASE\t\t\t\n\
        \t\tX1\tY1\tZ1\tX2\tY2\tZ2\t\n\
        \n\
        10\t0.18\t1.5\t-2\t800\t0\t10\t-0.5\t\n\
        11\t0.2\t\t\t\t0.125\t10\t-0.5\t\n\
        12\t0.22\t3.25\t0\t801\t\t\t\t\n";
    assert_eq!(text(&std::fs::read(&out).expect("written")), want);
}

/// `--markers` and `--frames` choose the columns and rows; the `Orig…` fields still describe
/// the whole file; to stdout the name is the input's stem.
#[test]
fn trc_markers_and_frames() {
    let dir = TempDir::new("trc-select");
    let f = markers_file(&dir, "mm", "+Z");
    let o = run_code(
        &["export", s(&f), "--trc", "-m", "base", "--frames", "11..12"],
        0,
    );
    let lines: Vec<String> = text(&o.stdout).lines().map(str::to_owned).collect();
    assert_eq!(lines[0], "PathFileType\t4\t(X/Y/Z)\tmarkers-mm.trc");
    assert_eq!(lines[2], "50\t50\t2\t1\tmm\t50\t10\t3");
    assert_eq!(lines[3], "Frame#\tTime\tBASE\t\t\t");
    assert_eq!(lines[4], "\t\tX1\tY1\tZ1\t");
    assert_eq!(lines[5], "");
    assert_eq!(
        lines[6..],
        ["11\t0.2\t0.125\t10\t-0.5\t", "12\t0.22\t\t\t\t"]
    );
}

/// `--y-up` turns (x, y, z) into (x, z, −y); units are POINT:UNITS as stored (`m` here); a
/// file whose Y_SCREEN says it is Y-up already gets a warning, and is still rotated.
#[test]
fn trc_y_up_and_units() {
    let dir = TempDir::new("trc-y-up");
    let z_up = markers_file(&dir, "m", "+Z");
    let o = run_code(&["export", s(&z_up), "--trc", "--y-up"], 0);
    assert!(o.stderr.is_empty(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[2], "50\t50\t3\t2\tm\t50\t10\t3");
    assert_eq!(lines[6], "10\t0.18\t1.5\t800\t2\t0\t-0.5\t-10\t");
    let y_up = markers_file(&dir, "mm", "+Y");
    let o = run_code(&["export", s(&y_up), "--trc", "--y-up"], 0);
    let err = text(&o.stderr);
    assert!(
        err.starts_with("c3dcut: ") && err.contains("warning: POINT:Y_SCREEN is \"+Y\""),
        "{err}"
    );
    assert_eq!(text(&o.stdout).lines().nth(6), Some(lines[6]));
    assert!(run_code(&["export", s(&y_up), "--trc"], 0)
        .stderr
        .is_empty());
}

/// The format flags exclude each other and the options that do not apply to them; the
/// extension of `-o` never chooses the format.
#[test]
fn format_flags_conflict_and_the_extension_does_not_choose() {
    let dir = TempDir::new("trc-flags");
    let f = markers_file(&dir, "mm", "+Z");
    for flags in [
        &["--trc", "--json"][..],
        &["--trc", "--csv"],
        &["--trc", "--mot"],
        &["--mot", "--json"],
        &["--trc", "--analog"],
        &["--trc", "--residuals"],
        &["--trc", "--forces"],
        &["--y-up"],
        &["--y-up", "--forces"],
        &["--plates", "1"],
        &["--baseline"],
        &["--cop-threshold", "20"],
        &["--forces", "--analog"],
        &["--forces", "--channels", "Fz1"],
        &["--forces", "-m", "HAND"],
        &["--forces", "--residuals"],
        &["--mot", "-m", "HAND"],
        &["--mot", "--analog"],
    ] {
        let mut args = vec!["export", s(&f)];
        args.extend(flags);
        let o = run_code(&args, 2);
        assert!(o.stdout.is_empty(), "{flags:?}");
        let err = text(&o.stderr);
        assert!(err.contains("Usage:"), "{flags:?}: {err}");
    }
    let out = dir.path("points.trc");
    run_code(&["export", s(&f), "-o", s(&out)], 0);
    let csv = text(&std::fs::read(&out).expect("written"));
    assert!(csv.starts_with("frame,time,HAND_x,"), "{csv}");
}

/// On a real walking trial (44 markers, many occluded), every TRC cell is the CSV export's
/// cell: the same frames, times and coordinates, tab- instead of comma-separated.
#[test]
fn trc_cells_are_the_csv_cells_on_a_corpus_file() {
    require_corpus!();
    let f = corpus_file("opensim-walking2.c3d");
    let trc = text(&run_code(&["export", s(&f), "--trc"], 0).stdout);
    let csv = text(&run_code(&["export", s(&f)], 0).stdout);
    let mut trc_lines = trc.lines();
    let header: Vec<&str> = trc_lines.by_ref().take(6).collect();
    assert_eq!(header[2], "250\t250\t1249\t44\tmm\t250\t1\t1249");
    let mut csv_lines = csv.lines();
    let names: Vec<&str> = csv_lines.next().expect("header").split(',').collect();
    let labels: Vec<&str> = names[2..]
        .chunks(3)
        .map(|c| c[0].strip_suffix("_x").expect("x column"))
        .collect();
    let trc_labels: Vec<&str> = header[3].split('\t').filter(|c| !c.is_empty()).collect();
    assert_eq!(trc_labels[2..], labels[..]);
    let mut rows = 0;
    for (t, c) in trc_lines.zip(csv_lines) {
        let t = t.strip_suffix('\t').expect("a row ends with a tab");
        assert_eq!(
            t.split('\t').collect::<Vec<_>>(),
            c.split(',').collect::<Vec<_>>()
        );
        rows += 1;
    }
    assert_eq!(rows, 1249);
}
