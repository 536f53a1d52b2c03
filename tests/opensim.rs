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

/// What a synthetic plate file holds besides its two plates' defaults.
struct PlateSpec<'a> {
    /// POINT:UNITS.
    units: &'a str,
    /// FORCE_PLATFORM:CHANNEL of each plate (6 each); the file has 12 channels.
    channels: [[i16; 6]; 2],
}

impl Default for PlateSpec<'_> {
    fn default() -> Self {
        PlateSpec {
            units: "mm",
            channels: [[1, 2, 3, 4, 5, 6], [7, 8, 9, 10, 11, 12]],
        }
    }
}

/// Frames in the synthetic plate trial (at 100 Hz, 4 analog samples per frame).
const PLATE_FRAMES: usize = 400;

/// A 4 s trial numbered from 1 with two type-2 plates side by side (600 × 400 units) and a
/// hand rowing against a post every second (so `cut -m HAND -r POST` finds phases): each
/// plate is loaded for 0.6 s of every second, plate 2 a quarter second after plate 1, with
/// Fz up to 700 N and small shear forces and moments.
fn plate_trial(dir: &TempDir, name: &str, spec: &PlateSpec<'_>) -> PathBuf {
    let mut m = C3d::new(100.0);
    let hand: Vec<Option<[f32; 3]>> = (0..PLATE_FRAMES)
        .map(|f| {
            let t = f as f64 / 100.0;
            let x = 900.0 + 400.0 * (2.0 * std::f64::consts::PI * t).cos();
            Some([x as f32, 100.0, 800.0])
        })
        .collect();
    m.add_point("HAND", &hand);
    m.add_point("POST", &vec![Some([0.0, 0.0, 600.0]); PLATE_FRAMES]);
    m.set_parameter("POINT", "UNITS", Value::string(spec.units));
    m.analog_labels = (1..=12).map(|c| format!("CH{c}")).collect();
    m.analog_descriptions = vec![String::new(); 12];
    m.analog_samples_per_frame = 4;
    m.analog_scales = vec![1.0; 12];
    m.analog_offsets = vec![0; 12];
    m.analog_data = Vec::with_capacity(PLATE_FRAMES * 4 * 12);
    for i in 0..PLATE_FRAMES * 4 {
        let t = i as f64 / 400.0;
        for plate in 0..2 {
            let phase = (t - 0.25 * plate as f64).rem_euclid(1.0);
            let load = if phase < 0.6 {
                (std::f64::consts::PI * phase / 0.6).sin()
            } else {
                0.0
            };
            let fz = 700.0 * load + 0.5;
            let values = [
                30.0 * load,
                -20.0 * load + 0.25,
                fz,
                fz * (40.0 + 30.0 * phase),
                -fz * (60.0 - 50.0 * phase),
                5000.0 * load,
            ];
            m.analog_data.extend(values.map(|v| v as f32));
        }
    }
    let corners: [f32; 24] = [
        600.0, 400.0, 0.0, 0.0, 400.0, 0.0, 0.0, 0.0, 0.0, 600.0, 0.0, 0.0, //
        1200.0, 400.0, 0.0, 600.0, 400.0, 0.0, 600.0, 0.0, 0.0, 1200.0, 0.0, 0.0,
    ];
    m.set_parameter("FORCE_PLATFORM", "USED", Value::int16(2));
    m.set_parameter("FORCE_PLATFORM", "TYPE", Value::int16s(vec![2, 2]));
    m.set_parameter(
        "FORCE_PLATFORM",
        "CHANNEL",
        Value::Int16 {
            dims: vec![6, 2],
            data: spec.channels.concat(),
        },
    );
    m.set_parameter(
        "FORCE_PLATFORM",
        "CORNERS",
        Value::Float {
            dims: vec![3, 4, 2],
            data: corners.to_vec(),
        },
    );
    m.set_parameter(
        "FORCE_PLATFORM",
        "ORIGIN",
        Value::Float {
            dims: vec![3, 2],
            data: vec![0.0, 0.0, -40.0, 0.0, 0.0, -40.0],
        },
    );
    m.set_parameter("FORCE_PLATFORM", "ZERO", Value::int16s(vec![1, 10]));
    let p = dir.path(name);
    let bytes = to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Float32)).expect("writes");
    std::fs::write(&p, bytes).expect("written");
    p
}

/// The library's values for `file` with `options`: what every CLI cell must be.
fn library(path: &std::path::Path, options: &c3d::forces::ForceOptions) -> c3d::forces::Forces {
    let data = c3d::FileData::open(path).expect("opens");
    let file = data.parse().expect("parses");
    c3d::forces::compute(&file, options).expect("computes")
}

/// A CSV cell of a plate value: the library's value as float32 digits, empty when undefined.
#[track_caller]
fn assert_cells(cells: &[&str], want: Option<[f64; 3]>, what: &str) {
    match want {
        Some(v) => {
            for (c, w) in cells.iter().zip(v) {
                let got: f32 = c.parse().unwrap_or_else(|e| panic!("{what}: {c:?}: {e}"));
                assert_eq!(got.to_bits(), (w as f32).to_bits(), "{what}: {c} vs {w}");
            }
        }
        None => assert_eq!(cells, ["", "", ""], "{what}"),
    }
}

/// Checks every row of a `--forces` CSV against the library and the `--analog` export's
/// `frame,sample,time` cells; returns the number of rows.
fn check_forces_csv(csv: &str, analog: &str, forces: &c3d::forces::Forces) -> usize {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let mut want = vec!["frame".to_string(), "sample".into(), "time".into()];
    for p in &forces.plates {
        for q in [
            "Fx", "Fy", "Fz", "Mx", "My", "Mz", "COPx", "COPy", "COPz", "Tx", "Ty", "Tz",
        ] {
            want.push(format!("FP{}_{q}", p.plate.number));
        }
    }
    assert_eq!(header, want);
    let mut rows = 0;
    for (i, (line, a)) in lines.zip(analog.lines().skip(1)).enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), header.len(), "row {i}");
        assert_eq!(
            cells[..3],
            a.split(',').take(3).collect::<Vec<_>>()[..],
            "row {i}"
        );
        for (k, p) in forces.plates.iter().enumerate() {
            let c = &cells[3 + 12 * k..15 + 12 * k];
            assert_cells(&c[0..3], Some(p.force[i]), "force");
            assert_cells(&c[3..6], Some(p.moment[i]), "moment");
            assert_cells(&c[6..9], p.cop[i], "cop");
            assert_cells(&c[9..12], p.free_moment[i], "free moment");
        }
        rows += 1;
    }
    rows
}

/// On OpenSim's walking trial (two type-2 plates, 9992 analog samples), every `--forces`
/// cell is the library's value, the first three columns are `--analog`'s, and the COP is
/// empty exactly where the library leaves it undefined.
#[test]
fn forces_csv_cells_are_the_librarys_on_a_corpus_file() {
    require_corpus!();
    let f = corpus_file("opensim-walking2.c3d");
    let csv = text(&run_code(&["export", s(&f), "--forces"], 0).stdout);
    let analog = text(&run_code(&["export", s(&f), "--analog"], 0).stdout);
    let forces = library(&f, &c3d::forces::ForceOptions::default());
    assert_eq!(forces.plates.len(), 2);
    assert_eq!(check_forces_csv(&csv, &analog, &forces), 9992);
    assert!(csv.lines().any(|l| l.contains(",,,")), "unloaded samples");
}

/// `--plates`, `--frames`, `--baseline` and `--cop-threshold` reach the library: the rows of
/// a window are the full export's rows (the threshold is the whole file's), one plate gives
/// its twelve columns only, and a 20 N threshold defines the COP at more samples than 5 %.
#[test]
fn forces_options_on_a_synthetic_trial() {
    let dir = TempDir::new("forces-options");
    let f = plate_trial(&dir, "plates.c3d", &PlateSpec::default());
    let full = text(&run_code(&["export", s(&f), "--forces"], 0).stdout);
    let window = text(&run_code(&["export", s(&f), "--forces", "--frames", "101..150"], 0).stdout);
    let lines: Vec<&str> = full.lines().collect();
    let w: Vec<&str> = window.lines().collect();
    assert_eq!(w.len(), 1 + 50 * 4);
    assert_eq!(w[0], lines[0]);
    assert_eq!(w[1..], lines[1 + 400..1 + 600]);
    let analog = text(&run_code(&["export", s(&f), "--analog"], 0).stdout);
    for (args, options) in [
        (
            &["--plates", "2"][..],
            c3d::forces::ForceOptions {
                plates: Some(vec![2]),
                ..Default::default()
            },
        ),
        (
            &["--baseline", "--cop-threshold", "20"],
            c3d::forces::ForceOptions {
                baseline: true,
                cop_threshold: c3d::forces::CopThreshold::Newtons(20.0),
                ..Default::default()
            },
        ),
    ] {
        let mut argv = vec!["export", s(&f), "--forces"];
        argv.extend(args);
        let csv = text(&run_code(&argv, 0).stdout);
        assert_eq!(
            check_forces_csv(&csv, &analog, &library(&f, &options)),
            1600,
            "{args:?}"
        );
    }
    let empty = |csv: &str| csv.lines().filter(|l| l.ends_with(",,,,,,")).count();
    let at_20n = text(&run_code(&["export", s(&f), "--forces", "--cop-threshold", "20"], 0).stdout);
    assert!(
        empty(&at_20n) < empty(&full),
        "{} {}",
        empty(&at_20n),
        empty(&full)
    );
    assert!(full.lines().nth(1).expect("row").starts_with("1,0,0,"));
    let o = run_code(&["export", s(&f), "--forces", "--cop-threshold", "five"], 2);
    assert!(
        text(&o.stderr).contains("--cop-threshold"),
        "{}",
        text(&o.stderr)
    );
}

/// A JSON `[x, y, z]` (or `null`) as the library's value: to the ulp serde_json's default
/// float parsing may be off by (the text is the shortest that reads back exactly).
#[track_caller]
fn assert_triple(got: &serde_json::Value, want: Option<[f64; 3]>) {
    match want {
        None => assert!(got.is_null(), "{got} for null"),
        Some(w) => {
            let g: Vec<f64> = (0..3).map(|k| got[k].as_f64().expect("a number")).collect();
            for (g, w) in g.iter().zip(w) {
                assert!(
                    (g - w).abs() <= 2.0 * f64::EPSILON * w.abs(),
                    "{got} vs {w:?}"
                );
            }
        }
    }
}

/// `--json`: a header line (plates, rate, units), then one line per sample with each plate's
/// four vectors, `null` where undefined, the numbers the library's f64s exactly.
#[test]
fn forces_json_lines() {
    let dir = TempDir::new("forces-json");
    let f = plate_trial(&dir, "plates.c3d", &PlateSpec::default());
    let out = text(
        &run_code(
            &["export", s(&f), "--forces", "--json", "--frames", "..20"],
            0,
        )
        .stdout,
    );
    let forces = library(
        &f,
        &c3d::forces::ForceOptions {
            frames: Some(1..=20),
            ..Default::default()
        },
    );
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).expect("JSON"))
        .collect();
    assert_eq!(
        lines[0],
        serde_json::json!({"type": "forces_header", "plates": [1, 2], "rate": 400.0,
            "samples_per_frame": 4, "units": "mm", "warnings": []})
    );
    assert_eq!(lines.len(), 1 + 80);
    let mut nulls = 0;
    for (i, line) in lines[1..].iter().enumerate() {
        assert_eq!(line["type"], "sample");
        assert_eq!(line["frame"], 1 + i / 4);
        assert_eq!(line["sample"], i % 4);
        for (k, p) in forces.plates.iter().enumerate() {
            let got = &line["plates"][k];
            assert_eq!(got["number"], p.plate.number);
            assert_triple(&got["force"], Some(p.force[i]));
            assert_triple(&got["moment"], Some(p.moment[i]));
            assert_triple(&got["cop"], p.cop[i]);
            assert_triple(&got["free_moment"], p.free_moment[i]);
            nulls += usize::from(got["cop"].is_null());
        }
    }
    assert!(nulls > 0 && nulls < 160, "{nulls}");
}

/// A file with no plates: the header row and a warning, exit 0 (JSON: the header line);
/// `--plates` naming a plate it lacks, and `--mot`, are errors of one line.
#[test]
fn forces_of_a_file_without_plates() {
    let dir = TempDir::new("forces-none");
    let f = markers_file(&dir, "mm", "+Z");
    let o = run_code(&["export", s(&f), "--forces"], 0);
    assert_eq!(text(&o.stdout), "frame,sample,time\n");
    let err = text(&o.stderr);
    assert!(
        err.contains("warning: the file has no force plates"),
        "{err}"
    );
    let o = run_code(&["export", s(&f), "--forces", "--json"], 0);
    assert!(text(&o.stdout).starts_with(r#"{"type":"forces_header","plates":[],"#));
    for args in [&["--forces", "--plates", "1"][..], &["--mot"]] {
        let mut argv = vec!["export", s(&f)];
        argv.extend(args);
        let out = dir.path("out.mot");
        argv.extend(["-o", s(&out)]);
        let o = run_code(&argv, 2);
        let err = text(&o.stderr);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains("force plate"), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?}: an output was left");
    }
}

/// A bad plate (a CHANNEL past ANALOG:USED) is a `force-plate` warning and the good plate is
/// written, exit 0; naming the bad plate, or having no good one, is exit 2 with one line.
#[test]
fn a_bad_plate_is_a_warning_and_the_others_are_written() {
    let dir = TempDir::new("forces-bad");
    let spec = PlateSpec {
        channels: [[1, 2, 3, 4, 5, 6], [7, 8, 9, 10, 11, 13]],
        ..PlateSpec::default()
    };
    let f = plate_trial(&dir, "bad.c3d", &spec);
    let o = run_code(&["export", s(&f), "--forces"], 0);
    let err = text(&o.stderr);
    assert!(err.contains("warning:") && err.contains("plate 2"), "{err}");
    let out = text(&o.stdout);
    assert!(out.starts_with("frame,sample,time,FP1_Fx,") && !out.contains("FP2"));
    let info = text(&run_code(&["info", s(&f), "--json"], 0).stdout);
    let info: serde_json::Value = serde_json::from_str(&info).expect("JSON");
    assert!(info["force_plates"][1]["error"].is_string(), "{info}");
    assert!(info["force_plates"][0]["error"].is_null(), "{info}");
    let listing = text(&run_code(&["info", s(&f)], 0).stdout);
    assert!(
        listing.contains(
            "channels 7,8,9,10,11,13  600.0 × 400.0 mm  centre (900.0, 200.0, 0)  error: "
        ),
        "{listing}"
    );
    let o = run_code(&["export", s(&f), "--forces", "--json"], 0);
    let header: serde_json::Value =
        serde_json::from_str(text(&o.stdout).lines().next().expect("header")).expect("JSON");
    assert_eq!(header["plates"], serde_json::json!([1]));
    assert_eq!(header["warnings"][0]["code"], "force-plate", "{header}");
    assert!(
        header["warnings"][0]["message"]
            .as_str()
            .is_some_and(|m| m.contains("CHANNEL")),
        "{header}"
    );
    let o = run_code(&["export", s(&f), "--forces", "--plates", "1,2"], 2);
    assert_eq!(text(&o.stderr).lines().count(), 1, "{}", text(&o.stderr));
    let all_bad = PlateSpec {
        channels: [[1, 2, 3, 4, 5, 99], [7, 8, 9, 10, 11, 13]],
        ..PlateSpec::default()
    };
    let f = plate_trial(&dir, "all-bad.c3d", &all_bad);
    let o = run_code(&["export", s(&f), "--forces"], 2);
    let err = text(&o.stderr);
    assert!(o.stdout.is_empty());
    assert_eq!(
        err.lines().filter(|l| !l.contains("warning:")).count(),
        1,
        "{err}"
    );
}

/// `info` lists the plates: one text line each (number, type, channels, size, centre), and
/// JSON `force_plates` with the library's geometry, channels 1-based as stored.
#[test]
fn info_lists_the_plates() {
    let dir = TempDir::new("info-plates");
    let f = plate_trial(&dir, "plates.c3d", &PlateSpec::default());
    let o = run_code(&["info", s(&f)], 0);
    let out = text(&o.stdout);
    let plates: Vec<&str> = out
        .lines()
        .skip_while(|l| !l.starts_with("  plates"))
        .take(3)
        .collect();
    assert_eq!(
        plates,
        [
            "  plates     2",
            "    1  type 2  channels 1,2,3,4,5,6  600.0 × 400.0 mm  centre (300.0, 200.0, 0)",
            "    2  type 2  channels 7,8,9,10,11,12  600.0 × 400.0 mm  centre (900.0, 200.0, 0)",
        ],
        "{out}"
    );
    let json: serde_json::Value =
        serde_json::from_slice(&run_code(&["info", s(&f), "--json"], 0).stdout).expect("JSON");
    assert_eq!(
        json["force_plates"][1],
        serde_json::json!({
            "number": 2, "type": 2, "channels": [7, 8, 9, 10, 11, 12],
            "corners": [[1200.0, 400.0, 0.0], [600.0, 400.0, 0.0], [600.0, 0.0, 0.0],
                        [1200.0, 0.0, 0.0]],
            "origin": [0.0, 0.0, -40.0], "size": [600.0, 400.0],
            "centre": [900.0, 200.0, 0.0], "error": null
        })
    );
}

/// The commands of the README's "Force plates and OpenSim" block.
fn readme_commands() -> Vec<String> {
    let readme = include_str!("../README.md");
    let section = readme
        .split_once("## Force plates and OpenSim")
        .map(|(_, rest)| rest)
        .expect("the README has the section");
    let block = section
        .split_once("```sh\n")
        .and_then(|(_, rest)| rest.split_once("```"))
        .map(|(block, _)| block)
        .expect("a sh block");
    block
        .lines()
        .filter(|l| l.starts_with("c3dcut "))
        .map(str::to_string)
        .collect()
}

/// The README's force-plate commands run as written on OpenSim's walking trial (as
/// `walk.c3d`) and leave the files they name; the JSON header it shows is the real one.
#[test]
fn readme_force_plate_commands_run() {
    require_corpus!();
    let commands = readme_commands();
    assert!(commands.len() >= 6, "{commands:?}");
    let dir = TempDir::new("readme-plates");
    std::fs::copy(corpus_file("opensim-walking2.c3d"), dir.path("walk.c3d")).expect("copy");
    for line in &commands {
        let words: Vec<&str> = line.split_whitespace().collect();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_c3dcut"))
            .args(&words[1..])
            .current_dir(&dir.0)
            .output()
            .expect("c3dcut runs");
        assert_eq!(o.status.code(), Some(0), "{line}: {}", text(&o.stderr));
        if let Some(k) = words.iter().position(|w| *w == "-o") {
            assert!(
                dir.path(words[k + 1]).exists(),
                "{line}: no {}",
                words[k + 1]
            );
        }
        if words[1] == "info" {
            assert!(
                text(&o.stdout).contains("  plates     2\n"),
                "{}",
                text(&o.stdout)
            );
        }
    }
    for name in ["walk_phase01.c3d", "walk_phase01.trc", "walk_phase01.mot"] {
        assert!(
            dir.0.join("cycles").join(name).is_file(),
            "no cycles/{name}"
        );
    }
    let o = run_code(
        &["export", s(&dir.path("walk.c3d")), "--forces", "--json"],
        0,
    );
    let header = text(&o.stdout).lines().next().expect("header").to_string();
    assert!(
        include_str!("../README.md").contains(&format!("`{header}`")),
        "{header}"
    );
}

/// The MOT of the synthetic trial: OpenSim's header lines, then tab-separated `time` and nine
/// columns per plate at every analog sample; each value is the `--forces` CSV's, the COP
/// and torque converted to metres for each of POINT:UNITS mm, cm and m, and all nine 0 where
/// the COP is undefined. `--y-up` maps each vector (x, y, z) to (x, z, −y).
#[test]
fn mot_layout_units_and_y_up() {
    let dir = TempDir::new("mot-units");
    for (units, to_m) in [("mm", 1e-3), ("cm", 1e-2), ("m", 1.0)] {
        let spec = PlateSpec {
            units,
            ..PlateSpec::default()
        };
        let f = plate_trial(&dir, &format!("{units}.c3d"), &spec);
        let out = dir.path(&format!("{units}.mot"));
        run_code(&["export", s(&f), "--mot", "-o", s(&out)], 0);
        let mot = text(&std::fs::read(&out).expect("written"));
        let csv = text(&run_code(&["export", s(&f), "--forces"], 0).stdout);
        let lines: Vec<&str> = mot.lines().collect();
        assert_eq!(
            lines[..6],
            [
                &format!("{units}.mot")[..],
                "version=1",
                "nRows=1600",
                "nColumns=19",
                "inDegrees=no",
                "endheader"
            ]
        );
        let mut columns = vec!["time".to_string()];
        for n in 1..=2 {
            for q in ["force_{n}_v", "force_{n}_p", "torque_{n}_"] {
                for a in ["x", "y", "z"] {
                    columns.push(format!("ground_{}{a}", q.replace("{n}", &n.to_string())));
                }
            }
        }
        assert_eq!(lines[6].split('\t').collect::<Vec<_>>(), columns);
        assert_eq!(lines.len(), 7 + 1600);
        let y_up = text(&run_code(&["export", s(&f), "--mot", "--y-up"], 0).stdout);
        let (mut loaded, mut unloaded) = (0, 0);
        for ((row, c), up) in lines[7..]
            .iter()
            .zip(csv.lines().skip(1))
            .zip(y_up.lines().skip(7))
        {
            let m: Vec<f64> = row
                .split('\t')
                .map(|v| v.parse().expect("number"))
                .collect();
            let u: Vec<f64> = up.split('\t').map(|v| v.parse().expect("number")).collect();
            let c: Vec<&str> = c.split(',').collect();
            assert_eq!(m[0], c[2].parse::<f64>().expect("time"));
            for p in 0..2 {
                let (mot, csv, up) = (
                    &m[1 + 9 * p..10 + 9 * p],
                    &c[3 + 12 * p..15 + 12 * p],
                    &u[1 + 9 * p..10 + 9 * p],
                );
                if csv[6].is_empty() {
                    assert!(mot.iter().chain(up).all(|&v| v == 0.0), "{row}");
                    unloaded += 1;
                    continue;
                }
                loaded += 1;
                let cell = |k: usize| csv[k].parse::<f64>().expect("number");
                for a in 0..3 {
                    assert_eq!(mot[a] as f32, cell(a) as f32, "force");
                    for (j, k) in [(3, 6), (6, 9)] {
                        let want = cell(k + a) * to_m;
                        assert!(
                            (mot[j + a] - want).abs() <= 1e-6 * want.abs() + 1e-12,
                            "{units} {row}"
                        );
                    }
                }
                for j in [0, 3, 6] {
                    assert_eq!(
                        [up[j], up[j + 1], up[j + 2]],
                        [mot[j], mot[j + 2], -mot[j + 1]]
                    );
                }
            }
        }
        assert!(loaded > 500 && unloaded > 500, "{loaded} {unloaded}");
    }
}

/// Units that are not a length OpenSim's metres can be had from: exit 2 naming them, no file.
#[test]
fn mot_refuses_other_units() {
    let dir = TempDir::new("mot-inches");
    for units in ["in", "", "deg"] {
        let spec = PlateSpec {
            units,
            ..PlateSpec::default()
        };
        let f = plate_trial(&dir, "odd.c3d", &spec);
        let out = dir.path("odd.mot");
        let o = run_code(&["export", s(&f), "--mot", "-o", s(&out)], 2);
        let err = text(&o.stderr);
        assert!(err.contains(&format!("POINT:UNITS is {units:?}")), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(!out.exists());
        // The CSV export has no conversion to make: it works.
        run_code(&["export", s(&f), "--forces"], 0);
    }
}

/// A unit spelt out and cut to UNITS' 4 characters (`mete`, as c3d.org's FP1 sample stores
/// metres) is that unit: the MOT of a trial in `mete` equals the one in `m`.
#[test]
fn mot_reads_a_unit_cut_short() {
    let dir = TempDir::new("mot-mete");
    let mot_of = |units: &'static str| {
        let spec = PlateSpec {
            units,
            ..PlateSpec::default()
        };
        let f = plate_trial(&dir, &format!("{units}.c3d"), &spec);
        let out = dir.path(&format!("{units}.mot"));
        run_code(&["export", s(&f), "--mot", "-o", s(&out)], 0);
        let text = std::fs::read_to_string(&out).expect("the MOT");
        // Past the first line (the file's name) the two files are the same.
        text.lines().skip(1).map(str::to_string).collect::<Vec<_>>()
    };
    assert_eq!(mot_of("mete"), mot_of("m"));
}

/// `cut --trc --mot`: beside each phase file its TRC and MOT, equal to `export --trc` /
/// `--mot` of the original over the phase's frames but for the name they carry; refused
/// without `--force` when there, replaced with it; `--mot` on a file without plates is exit 2
/// before any file is written.
#[test]
fn cut_writes_trc_and_mot_beside_each_phase() {
    let dir = TempDir::new("cut-opensim");
    let f = plate_trial(&dir, "row.c3d", &PlateSpec::default());
    let out = dir.path("phases");
    let args = [
        "cut",
        s(&f),
        "-m",
        "HAND",
        "-r",
        "POST",
        "--trc",
        "--mot",
        "-o",
        s(&out),
        "--json",
    ];
    let o = run_code(&args, 0);
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let phases = report["phases"].as_array().expect("phases");
    assert!(phases.len() >= 2, "{report}");
    for p in phases {
        let c3d = PathBuf::from(p["file"].as_str().expect("a phase file"));
        let frames = format!("{}..{}", p["start_frame"], p["end_frame"]);
        for ext in ["trc", "mot"] {
            let written = text(&std::fs::read(c3d.with_extension(ext)).expect("beside the phase"));
            let flag = format!("--{ext}");
            let want = text(&run_code(&["export", s(&f), &flag, "--frames", &frames], 0).stdout);
            let (w1, rest) = written.split_once('\n').expect("lines");
            let (_, want_rest) = want.split_once('\n').expect("lines");
            assert_eq!(rest, want_rest, "{ext} of {frames}");
            let name = c3d.with_extension(ext);
            assert!(
                w1.ends_with(name.file_name().and_then(|n| n.to_str()).expect("name")),
                "{w1}"
            );
        }
    }
    let o = run_code(&args, 2);
    assert!(
        text(&o.stderr).contains("already exists"),
        "{}",
        text(&o.stderr)
    );
    let mut forced = args.to_vec();
    forced.push("--force");
    run_code(&forced, 0);
    // A .trc in the way (the phase files gone) is refused too: before any TRC or MOT is
    // written, and it is kept.
    for p in phases {
        std::fs::remove_file(p["file"].as_str().expect("file")).expect("rm");
    }
    let first = PathBuf::from(phases[0]["file"].as_str().expect("file"));
    std::fs::write(first.with_extension("trc"), "mine").expect("write");
    let last = PathBuf::from(phases[phases.len() - 1]["file"].as_str().expect("file"));
    let before = std::fs::read(last.with_extension("mot")).expect("a MOT");
    let o = run_code(&args, 2);
    let err = text(&o.stderr);
    assert!(err.contains("row_phase01.trc: already exists"), "{err}");
    assert_eq!(
        std::fs::read_to_string(first.with_extension("trc")).expect("kept"),
        "mine"
    );
    assert_eq!(
        std::fs::read(last.with_extension("mot")).expect("kept"),
        before
    );
    let none = markers_file(&dir, "mm", "+Z");
    let empty = dir.path("none");
    let o = run_code(
        &[
            "cut",
            s(&none),
            "-m",
            "HAND",
            "-r",
            "BASE",
            "--mot",
            "-o",
            s(&empty),
        ],
        2,
    );
    assert!(
        text(&o.stderr).contains("no force plates"),
        "{}",
        text(&o.stderr)
    );
    assert!(!empty.exists());
    let o = run_code(
        &[
            "cut",
            s(&f),
            "-m",
            "HAND",
            "-r",
            "POST",
            "--trc",
            "--no-files",
        ],
        2,
    );
    assert!(
        text(&o.stderr).contains("--no-files"),
        "{}",
        text(&o.stderr)
    );
}
