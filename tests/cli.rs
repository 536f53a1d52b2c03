//! The command line as users run it, on real corpus files and the bundled sample, with
//! `--json` output parsed back and checked field by field, CSV checked cell by cell against
//! what the `c3d` library decodes, and exit codes, diagnostics and `-o` files checked the way a
//! script relying on them would.
//!
//! The commands run in-process, through the CLI's library ([`crate::util::run`]); what only the
//! real process shows is checked on the binary ([`crate::util::spawn`]): usage and help, a pipe
//! closed under it, and (`end_to_end`) that binary and library give the same bytes and codes.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde::Deserialize;
use serde_json::Value;

use crate::util::{close, corpus_file, corpus_files, dir_names, run, spawn, TempDir};

/// Intel int16, 450 frames at 50 Hz, 26 points, 16 analog channels × 4 samples, 3 header events.
const EB015PI: &str = "c3dorg-s01-Eb015pi.c3d";
/// The same trial as MIPS float32.
const EB015SR: &str = "c3dorg-s01-Eb015sr.c3d";
/// DEC int16, 86 points, 36 analog channels × 20 samples.
const PLUGIN: &str = "c3dorg-s09-PlugInC3D.c3d";

/// The bundled sample (`samples/rowing.c3d`): Intel int16, frames 1..2500 at 100 Hz, markers
/// LFIN RFIN ERGO SEAT, one analog channel × 10 samples. It is in every clone, so the tests of
/// generic behaviour (usage, diagnostics, `-o` files, pipes) use it and run without the corpus.
fn sample() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/rowing.c3d")
}

/// `info --json` for one file, as a script would read it.
#[derive(Debug, Deserialize, PartialEq)]
struct Info {
    file: String,
    processor: String,
    storage: String,
    first_frame: u32,
    last_frame: u32,
    frame_count: usize,
    point_count: usize,
    point_rate: f64,
    point_units: String,
    analog_channels: usize,
    analog_rate: f64,
    analog_samples_per_frame: usize,
    point_labels: Vec<String>,
    analog_labels: Vec<String>,
    events: Vec<EventInfo>,
    warnings: Vec<WarningInfo>,
}

#[derive(Debug, Deserialize, PartialEq)]
struct EventInfo {
    label: String,
    context: String,
    time_s: f64,
    frame: i64,
    source: String,
}

#[derive(Debug, Deserialize, PartialEq)]
struct WarningInfo {
    code: String,
    message: String,
    offset: Option<u64>,
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("stdout is UTF-8")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The `c3dcut:` diagnostic lines of stderr.
fn diagnostics(o: &Output) -> Vec<String> {
    stderr(o)
        .lines()
        .filter(|l| l.starts_with("c3dcut:"))
        .map(str::to_owned)
        .collect()
}

/// Asserts the exit code, showing stderr when it is not the expected one.
#[track_caller]
fn assert_exit(o: &Output, code: i32) {
    assert_eq!(
        o.status.code(),
        Some(code),
        "exit status {:?}, expected {code}; stderr:\n{}",
        o.status,
        stderr(o)
    );
}

/// Runs (in-process) and asserts success with no diagnostics at all.
#[track_caller]
fn run_ok(args: &[&str]) -> Output {
    checked_ok(args, run(args))
}

/// Runs the real binary and asserts success with no diagnostics at all.
#[track_caller]
fn spawn_ok(args: &[&str]) -> Output {
    checked_ok(args, spawn(args))
}

/// `o`, asserted a success with no diagnostics at all.
#[track_caller]
fn checked_ok(args: &[&str], o: Output) -> Output {
    assert_exit(&o, 0);
    assert!(
        o.stderr.is_empty(),
        "{args:?}: unexpected stderr:\n{}",
        stderr(&o)
    );
    o
}

/// The first 700 bytes of the bundled sample: the header and a cut parameter section.
fn truncated_copy(dir: &TempDir) -> PathBuf {
    let bytes = std::fs::read(sample()).expect("the bundled sample");
    let p = dir.path("truncated.c3d");
    std::fs::write(&p, &bytes[..700]).expect("write truncated copy");
    p
}

pub(crate) fn csv_rows(out: &[u8]) -> (Vec<String>, Vec<Vec<String>>) {
    let mut rdr = csv::Reader::from_reader(out);
    let header = rdr
        .headers()
        .expect("CSV header")
        .iter()
        .map(str::to_owned)
        .collect();
    let rows = rdr
        .records()
        .map(|r| r.expect("CSV row").iter().map(str::to_owned).collect())
        .collect();
    (header, rows)
}

fn json_lines(out: &[u8]) -> Vec<Value> {
    std::str::from_utf8(out)
        .expect("UTF-8")
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect()
}

/// The numbers of the array `"key":[…]` in a JSON line, parsed with Rust's correctly rounded
/// parser: serde_json's default float parsing can be one ulp off, which would hide or fake a
/// difference from the library's f64.
fn exact_numbers(line: &str, key: &str) -> Vec<f64> {
    let start = format!("\"{key}\":[");
    let at = line
        .find(&start)
        .unwrap_or_else(|| panic!("no {key} in {line}"))
        + start.len();
    let end = at + line[at..].find(']').expect("closing bracket");
    line[at..end]
        .split(',')
        .map(|n| n.parse().unwrap_or_else(|e| panic!("{n:?}: {e}")))
        .collect()
}

/// A CSV cell printed from an f32: it must read back as exactly that f32.
#[track_caller]
fn assert_cell_f32(cell: &str, want: f32, what: &str) {
    let got: f32 = cell
        .parse()
        .unwrap_or_else(|e| panic!("{what}: {cell:?} is not a number: {e}"));
    assert_eq!(
        got.to_bits(),
        want.to_bits(),
        "{what}: cell {cell} vs library {want}"
    );
}

/// Usage: help, version and clap's usage errors, from the real binary (which prints clap's
/// messages itself, coloured on a terminal; see `end_to_end` for the in-process runs agreeing).
mod usage {
    use super::*;

    /// `--help` and each subcommand's `--help` exit 0 on stdout and show examples.
    #[test]
    fn help_exits_0_and_shows_examples() {
        let o = spawn_ok(&["--help"]);
        let text = stdout(&o);
        assert!(text.contains("Examples:"), "{text}");
        for sub in ["c3dcut info", "c3dcut params", "c3dcut export"] {
            assert!(text.contains(sub), "top-level help lacks {sub:?}:\n{text}");
        }
        assert!(text.contains("Exit status"), "{text}");
        for sub in ["info", "params", "export"] {
            let o = spawn_ok(&[sub, "--help"]);
            let text = stdout(&o);
            assert!(text.contains("Examples:"), "{sub} --help:\n{text}");
            assert!(
                text.contains(&format!("c3dcut {sub} ")),
                "{sub} --help:\n{text}"
            );
        }
    }

    /// `--version` prints the package version and exits 0.
    #[test]
    fn version_exits_0() {
        let o = spawn_ok(&["--version"]);
        assert_eq!(
            stdout(&o).trim(),
            format!("c3dcut {}", env!("CARGO_PKG_VERSION"))
        );
    }

    /// An unknown subcommand, an unknown flag, a missing argument or no arguments at all exit 2
    /// with usage on stderr and nothing on stdout.
    #[test]
    fn usage_errors_exit_2_with_usage_on_stderr() {
        let f = sample();
        let cases: [(&[&str], &str); 5] = [
            (&["bogus"], "bogus"),
            (&["info", "--bogus", s(&f)], "--bogus"),
            (&["export", s(&f), "--frobnicate"], "--frobnicate"),
            (&["info"], "FILE"),
            (&[], "Usage:"),
        ];
        for (args, named) in cases {
            let o = spawn(args);
            assert_exit(&o, 2);
            let err = stderr(&o);
            assert!(
                err.contains("Usage:"),
                "{args:?}: no usage on stderr:\n{err}"
            );
            assert!(
                err.contains(named),
                "{args:?}: stderr does not name {named:?}:\n{err}"
            );
            assert!(o.stdout.is_empty(), "{args:?}: stdout:\n{}", stdout(&o));
        }
    }

    /// Conflicting export flags are usage errors: `--json --csv`, `--residuals --analog`.
    #[test]
    fn conflicting_export_flags_exit_2() {
        let f = sample();
        for flags in [["--json", "--csv"], ["--residuals", "--analog"]] {
            let o = spawn(&["export", s(&f), flags[0], flags[1]]);
            assert_exit(&o, 2);
            let err = stderr(&o);
            assert!(
                err.contains(flags[0]) && err.contains(flags[1]) && err.contains("Usage:"),
                "{flags:?}:\n{err}"
            );
            assert!(
                o.stdout.is_empty(),
                "{flags:?}: data was written despite the error"
            );
        }
    }

    /// A robust option with `--method paper` is refused by name before any file is read (the
    /// paper's method has no options to hold it), and no phase file is written.
    #[test]
    fn robust_options_with_the_paper_method_exit_2_naming_the_flag() {
        let f = sample();
        let dir = TempDir::new("paper-options");
        let out = dir.path("phases");
        for (flag, value) in [
            ("--lowpass", "6"),
            ("--min-phase", "0.5"),
            ("--hysteresis", "0.1"),
            ("--max-gap", "0.5"),
        ] {
            let o = run(&[
                "cut",
                s(&f),
                "-m",
                "LFIN",
                "-r",
                "ERGO",
                "--method",
                "paper",
                flag,
                value,
                "-o",
                s(&out),
            ]);
            assert_exit(&o, 2);
            let err = stderr(&o);
            assert!(
                err.contains(&format!(
                    "{flag} tunes the robust method; the paper's method has no options"
                )),
                "{flag}:\n{err}"
            );
            assert!(o.stdout.is_empty(), "{flag}: stdout:\n{}", stdout(&o));
            assert!(!out.exists(), "{flag}: phase files were written");
        }
        // The same flags with the robust method are accepted.
        run_ok(&[
            "cut",
            s(&f),
            "-m",
            "LFIN",
            "-r",
            "ERGO",
            "--lowpass",
            "6",
            "--max-gap",
            "0.5",
            "--no-files",
            "--json",
        ]);
    }
}

/// `c3dcut info`: text and JSON summaries, and how unreadable files are reported.
mod info {
    use super::*;

    fn info_json(args: &[&str]) -> Value {
        let o = run_ok(args);
        serde_json::from_slice(&o.stdout).expect("info --json parses")
    }

    /// The text summary names the file, encoding, frame range, rate, counts, labels and events.
    #[test]
    fn text_summary_of_a_corpus_file() {
        crate::util::require_corpus!();
        let f = corpus_file(EB015PI);
        let text = stdout(&run_ok(&["info", s(&f)]));
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], s(&f));
        let field = |name: &str| {
            lines
                .iter()
                .find(|l| l.trim_start().starts_with(name))
                .unwrap_or_else(|| panic!("no {name:?} line in:\n{text}"))
                .trim_start()[name.len()..]
                .trim()
                .to_string()
        };
        assert_eq!(field("encoding"), "intel int16");
        assert!(field("frames").starts_with("1..450 (450 frames"), "{text}");
        assert!(field("frames").contains("50 Hz"), "{text}");
        assert!(field("points").starts_with("26 (mm)"), "{text}");
        assert!(field("analog").starts_with("16 channels"), "{text}");
        assert!(field("analog").contains("200 Hz"), "{text}");
        assert!(
            field("markers").starts_with("RFT1 RFT2 RFT3 LFT1"),
            "{text}"
        );
        assert!(field("markers").ends_with("PV3 pv4"), "{text}");
        assert!(field("channels").starts_with("FX1 FY1 FZ1"), "{text}");
        assert_eq!(field("events"), "3");
        for (label, frame) in [("RIC", "137"), ("RHS", "271"), ("RTO", "367")] {
            assert!(
                lines.iter().any(|l| l.contains(label) && l.contains(frame)),
                "no event line for {label} at frame {frame}:\n{text}"
            );
        }
    }

    /// `info --json` on one file is one object with the known values of the file, agreeing with
    /// what the library reads.
    #[test]
    fn json_for_one_file_is_an_object_with_exact_values() {
        crate::util::require_corpus!();
        let f = corpus_file(EB015PI);
        let v = info_json(&["info", s(&f), "--json"]);
        assert!(v.is_object(), "one file gives an object: {v}");
        let i: Info = serde_json::from_value(v).expect("info JSON has every field");
        assert_eq!(i.file, s(&f));
        assert_eq!(i.processor, "intel");
        assert_eq!(i.storage, "int16");
        assert_eq!((i.first_frame, i.last_frame, i.frame_count), (1, 450, 450));
        assert_eq!(i.point_count, 26);
        assert_eq!(i.point_rate, 50.0);
        assert_eq!(i.point_units, "mm");
        assert_eq!(i.analog_channels, 16);
        assert_eq!(i.analog_rate, 200.0);
        assert_eq!(i.analog_samples_per_frame, 4);
        assert_eq!(i.point_labels.len(), 26);
        assert_eq!(i.point_labels[..4], ["RFT1", "RFT2", "RFT3", "LFT1"]);
        assert_eq!(i.point_labels[25], "pv4");
        assert_eq!(i.analog_labels.len(), 16);
        assert_eq!(i.analog_labels[..3], ["FX1", "FY1", "FZ1"]);
        assert_eq!(i.analog_labels[15], "CH16");
        let events: Vec<(&str, i64, &str)> = i
            .events
            .iter()
            .map(|e| (e.label.as_str(), e.frame, e.source.as_str()))
            .collect();
        assert_eq!(
            events,
            [
                ("RIC", 137, "header"),
                ("RHS", 271, "header"),
                ("RTO", 367, "header")
            ]
        );
        for (e, t) in i.events.iter().zip([2.72, 5.4, 7.32]) {
            assert!(
                close(e.time_s, t),
                "{} at {} s, expected {t}",
                e.label,
                e.time_s
            );
            assert_eq!(e.context, "");
        }
        assert!(i.warnings.is_empty(), "{:?}", i.warnings);

        // The same numbers as the library.
        let data = c3d::FileData::open(&f).expect("open");
        let lib = data.parse().expect("parse");
        assert_eq!(i.frame_count, lib.frame_count());
        assert_eq!(i64::from(i.first_frame), lib.first_frame());
        assert_eq!(i.point_labels, lib.point_info().labels);
        assert_eq!(i.analog_labels, lib.analog_info().labels);
    }

    /// `info --json` on several files is an array in argument order; each element is what
    /// `info --json` prints for that file alone.
    #[test]
    fn json_for_several_files_is_an_array_in_order() {
        crate::util::require_corpus!();
        let files = [
            corpus_file(EB015PI),
            corpus_file(EB015SR),
            corpus_file(PLUGIN),
        ];
        let mut args = vec!["info"];
        args.extend(files.iter().map(|f| s(f)));
        args.push("--json");
        let v = info_json(&args);
        let arr = v
            .as_array()
            .unwrap_or_else(|| panic!("several files give an array: {v}"));
        assert_eq!(arr.len(), 3);
        let infos: Vec<Info> = serde_json::from_value(v.clone()).expect("array of info objects");
        let enc: Vec<(&str, &str)> = infos
            .iter()
            .map(|i| (i.processor.as_str(), i.storage.as_str()))
            .collect();
        assert_eq!(
            enc,
            [("intel", "int16"), ("mips", "float32"), ("dec", "int16")]
        );
        assert_eq!(infos[2].point_count, 86);
        assert_eq!(infos[2].analog_samples_per_frame, 20);
        for (f, elem) in files.iter().zip(arr) {
            assert_eq!(elem["file"], s(f));
            let alone = info_json(&["info", s(f), "--json"]);
            assert_eq!(
                elem,
                &alone,
                "{}: array element differs from the single-file object",
                s(f)
            );
        }
    }

    /// A missing file exits 2 with a diagnostic naming it, and prints no data.
    #[test]
    fn missing_file_exits_2_naming_it() {
        let dir = TempDir::new("missing");
        let p = dir.path("no-such-file.c3d");
        for json in [false, true] {
            let mut args = vec!["info", s(&p)];
            if json {
                args.push("--json");
            }
            let o = run(&args);
            assert_exit(&o, 2);
            let d = diagnostics(&o);
            assert!(
                d.iter().any(|l| l.contains(s(&p))),
                "no diagnostic names the file: {d:?}"
            );
            assert!(o.stdout.is_empty(), "stdout: {}", stdout(&o));
        }
    }

    /// A truncated file exits 2 with a diagnostic naming the file and the byte offset.
    #[test]
    fn truncated_file_exits_2_naming_path_and_offset() {
        let dir = TempDir::new("trunc-info");
        let p = truncated_copy(&dir);
        let o = run(&["info", s(&p)]);
        assert_exit(&o, 2);
        let d = diagnostics(&o);
        assert!(
            d.iter().any(|l| l.contains(s(&p)) && l.contains("at byte")),
            "no diagnostic names the file and the byte: {d:?}"
        );
        assert!(o.stdout.is_empty(), "stdout: {}", stdout(&o));
    }

    /// One unreadable file given alone gives exactly one `c3dcut:` line, the reason, as the other
    /// subcommands do; a "1 of 1 file(s)" summary repeats it.
    #[test]
    fn one_unreadable_file_gives_one_diagnostic_line() {
        let dir = TempDir::new("one-line");
        let truncated = truncated_copy(&dir);
        let missing = dir.path("missing.c3d");
        for p in [&truncated, &missing] {
            let o = run(&["info", s(p)]);
            assert_exit(&o, 2);
            let d = diagnostics(&o);
            assert_eq!(
                d.len(),
                1,
                "info {}: expected one diagnostic line, got {d:#?}",
                s(p)
            );
            assert!(d[0].contains(s(p)), "{d:?}");
        }
    }

    /// `info good bad` prints the good file, reports the bad one, and exits 2; with `--json` the
    /// array holds the good file only.
    #[test]
    fn good_and_bad_files_print_the_good_and_exit_2() {
        let dir = TempDir::new("good-bad");
        let good = sample();
        let bad = truncated_copy(&dir);
        let o = run(&["info", s(&good), s(&bad)]);
        assert_exit(&o, 2);
        let text = stdout(&o);
        assert_eq!(text.lines().next(), Some(s(&good)), "{text}");
        assert!(text.contains("1..2500"), "{text}");
        assert!(
            !text.contains(s(&bad)),
            "the bad file is summarised on stdout:\n{text}"
        );
        let d = diagnostics(&o);
        assert!(
            d.iter()
                .any(|l| l.contains(s(&bad)) && l.contains("at byte")),
            "{d:?}"
        );
        assert!(
            !d.iter().any(|l| l.contains(s(&good))),
            "the good file is blamed: {d:?}"
        );

        let o = run(&["info", s(&good), s(&bad), "--json"]);
        assert_exit(&o, 2);
        let infos: Vec<Info> = serde_json::from_slice(&o.stdout).expect("an array");
        assert_eq!(infos.len(), 1);
        assert_eq!(infos[0].file, s(&good));
        assert_eq!(infos[0].frame_count, 2500);
    }

    /// `info --json` over the whole corpus parses, one element per file read, each with the
    /// library's frame count and labels.
    #[test]
    fn json_over_the_corpus_agrees_with_the_library() {
        crate::util::require_corpus!();
        let files = corpus_files();
        let mut args = vec!["info", "--json"];
        args.extend(files.iter().map(|f| s(f)));
        let o = run(&args);
        let v: Vec<Info> = serde_json::from_slice(&o.stdout).expect("an array of info objects");
        let readable: Vec<&PathBuf> = files
            .iter()
            .filter(|f| c3d::FileData::open(f).expect("open").parse().is_ok())
            .collect();
        assert_exit(&o, if readable.len() == files.len() { 0 } else { 2 });
        assert_eq!(v.len(), readable.len());
        for (i, f) in v.iter().zip(readable) {
            assert_eq!(i.file, s(f));
            let data = c3d::FileData::open(f).expect("open");
            let lib = data.parse().expect("parse");
            assert_eq!(i.frame_count, lib.frame_count(), "{}", i.file);
            assert_eq!(i.point_labels, lib.point_info().labels, "{}", i.file);
            assert_eq!(i.analog_channels, lib.analog_info().channels, "{}", i.file);
            assert_eq!(i.warnings.len(), lib.warnings().len(), "{}", i.file);
        }
    }
}

/// `c3dcut params`: the parameter section, one group at a time.
mod params {
    use super::*;

    fn param<'v>(group: &'v Value, name: &str) -> &'v Value {
        group["parameters"]
            .as_array()
            .expect("parameters array")
            .iter()
            .find(|p| p["name"] == name)
            .unwrap_or_else(|| panic!("no parameter {name} in {}", group["name"]))
    }

    /// `--group POINT --json` gives only the POINT group, with the values the file holds.
    #[test]
    fn point_group_json() {
        crate::util::require_corpus!();
        let f = corpus_file(EB015PI);
        let o = run_ok(&["params", s(&f), "--group", "POINT", "--json"]);
        let v: Value = serde_json::from_slice(&o.stdout).expect("params --json parses");
        assert_eq!(v["file"], s(&f));
        assert_eq!(v["processor"], "intel");
        let groups = v["groups"].as_array().expect("groups");
        assert_eq!(groups.len(), 1, "{v}");
        let g = &groups[0];
        assert_eq!(g["name"], "POINT");
        assert_eq!(param(g, "USED")["values"], serde_json::json!([26]));
        assert_eq!(param(g, "USED")["type"], "int16");
        assert_eq!(param(g, "FRAMES")["values"], serde_json::json!([450]));
        assert_eq!(param(g, "DATA_START")["values"], serde_json::json!([11]));
        assert_eq!(param(g, "UNITS")["values"], "mm");
        assert_eq!(param(g, "RATE")["values"], serde_json::json!([50.0]));
        let scale = &param(g, "SCALE")["values"][0];
        assert_eq!(param(g, "SCALE")["type"], "float");
        assert!(
            close(scale.as_f64().expect("number"), 1.0 / 12.0),
            "{scale}"
        );
        let labels = param(g, "LABELS");
        assert_eq!(labels["dims"], serde_json::json!([4, 48]));
        let labels: Vec<&str> = labels["values"]
            .as_array()
            .expect("label strings")
            .iter()
            .map(|l| l.as_str().expect("string"))
            .collect();
        let data = c3d::FileData::open(&f).expect("open");
        let lib = data.parse().expect("parse");
        assert_eq!(labels[..26], lib.point_info().labels[..]);
        assert_eq!(lib.layout().data_start_block, 11);
    }

    /// The group name is matched ignoring case; without `--group`, every group is listed.
    #[test]
    fn group_is_case_insensitive_and_all_groups_are_listed() {
        crate::util::require_corpus!();
        let f = corpus_file(EB015PI);
        let upper = run_ok(&["params", s(&f), "--group", "POINT", "--json"]).stdout;
        let lower = run_ok(&["params", s(&f), "-g", "point", "--json"]).stdout;
        assert_eq!(upper, lower);
        let all: Value =
            serde_json::from_slice(&run_ok(&["params", s(&f), "--json"]).stdout).expect("parses");
        let names: Vec<&str> = all["groups"]
            .as_array()
            .expect("groups")
            .iter()
            .map(|g| g["name"].as_str().expect("name"))
            .collect();
        assert_eq!(
            names,
            ["POINT", "ANALOG", "FORCE_PLATFORM", "FPLOC", "SUBJECT"]
        );
        let text = stdout(&run_ok(&["params", s(&f), "--group", "ANALOG"]));
        assert!(text.starts_with("ANALOG"), "{text}");
        assert!(text.contains("ANALOG:USED int16"), "{text}");
        assert!(!text.contains("POINT:"), "{text}");
    }

    /// An unknown group exits 2 naming the group and the groups there are.
    #[test]
    fn unknown_group_exits_2() {
        let f = sample();
        let o = run(&["params", s(&f), "--group", "NOPE", "--json"]);
        assert_exit(&o, 2);
        let d = diagnostics(&o);
        assert_eq!(d.len(), 1, "{d:?}");
        assert!(d[0].contains("NOPE") && d[0].contains("POINT"), "{d:?}");
        assert!(o.stdout.is_empty(), "stdout: {}", stdout(&o));
    }

    /// A truncated file exits 2 with one diagnostic naming the file and the byte offset.
    #[test]
    fn truncated_file_exits_2() {
        let dir = TempDir::new("trunc-params");
        let p = truncated_copy(&dir);
        let o = run(&["params", s(&p)]);
        assert_exit(&o, 2);
        let d = diagnostics(&o);
        assert_eq!(d.len(), 1, "{d:?}");
        assert!(d[0].contains(s(&p)) && d[0].contains("at byte"), "{d:?}");
        assert!(o.stdout.is_empty());
    }
}

/// `c3dcut export`: points and analog channels as CSV and JSON Lines, checked against the
/// library's decoding.
mod export {
    use super::*;

    /// The CSV header is `frame,time` then `LABEL_x,_y,_z` per marker, and every cell of every
    /// row is the library's value (empty where the point is invalid).
    #[test]
    fn points_csv_matches_the_library() {
        crate::util::require_corpus!();
        let f = corpus_file(EB015PI);
        let o = run_ok(&["export", s(&f)]);
        let (header, rows) = csv_rows(&o.stdout);
        let data = c3d::FileData::open(&f).expect("open");
        let lib = data.parse().expect("parse");
        let labels = &lib.point_info().labels;
        let mut want = vec!["frame".to_string(), "time".to_string()];
        for l in labels {
            want.extend([format!("{l}_x"), format!("{l}_y"), format!("{l}_z")]);
        }
        assert_eq!(header, want);
        assert_eq!(
            &header[..5],
            ["frame", "time", "RFT1_x", "RFT1_y", "RFT1_z"]
        );
        assert_eq!(rows.len(), lib.frame_count());
        let mut invalid = 0;
        for (row, frame) in rows.iter().zip(lib.frames()) {
            assert_eq!(row.len(), header.len());
            assert_eq!(row[0], frame.number().to_string());
            let t: f64 = row[1].parse().expect("time");
            assert!(close(t, (frame.number() - 1) as f64 / 50.0), "time {t}");
            for (j, p) in frame.points().iter().enumerate() {
                let cells = &row[2 + 3 * j..5 + 3 * j];
                match p.position() {
                    Some(xyz) => {
                        for k in 0..3 {
                            assert_cell_f32(&cells[k], xyz[k], &header[2 + 3 * j + k]);
                        }
                    }
                    None => {
                        invalid += 1;
                        assert_eq!(cells, ["", "", ""], "frame {} point {j}", frame.number());
                    }
                }
            }
        }
        // The file has gaps (LFT1 in frame 1, for one), so the empty-cell path is exercised.
        assert!(invalid > 0);
        assert_eq!(rows[0][11..14], ["", "", ""], "LFT1 is invalid in frame 1");
    }

    /// Frames are numbered as the file numbers them, and time runs from frame 1 at 0 s.
    #[test]
    fn frames_are_numbered_as_in_the_file() {
        crate::util::require_corpus!();
        let f = corpus_file("c3dorg-s03-gait-pig-nz.c3d");
        let o = run_ok(&["export", s(&f), "--markers", "RKNE"]);
        let (header, rows) = csv_rows(&o.stdout);
        assert_eq!(header, ["frame", "time", "RKNE_x", "RKNE_y", "RKNE_z"]);
        assert_eq!(rows.len(), 301);
        assert_eq!(rows[0][0], "300");
        assert_eq!(rows[300][0], "600");
        let t: f64 = rows[0][1].parse().expect("time");
        assert!(close(t, 299.0 / 120.0), "first time {t}");
    }

    /// `--markers` picks columns in the order asked, forgiving case, and prints the file's own
    /// labels in the header.
    #[test]
    fn markers_are_selected_in_order_ignoring_case() {
        crate::util::require_corpus!();
        let f = corpus_file(EB015PI);
        let o = run_ok(&["export", s(&f), "--markers", "pv4,Rft2", "-m", "PV2"]);
        let (header, rows) = csv_rows(&o.stdout);
        assert_eq!(
            header,
            [
                "frame", "time", "pv4_x", "pv4_y", "pv4_z", "RFT2_x", "RFT2_y", "RFT2_z", "PV2_x",
                "PV2_y", "PV2_z"
            ]
        );
        let data = c3d::FileData::open(&f).expect("open");
        let lib = data.parse().expect("parse");
        assert_eq!(rows.len(), 450);
        for (row, frame) in rows.iter().zip(lib.frames()) {
            for (k, l) in ["pv4", "RFT2", "PV2"].into_iter().enumerate() {
                let j = lib
                    .point_info()
                    .labels
                    .iter()
                    .position(|x| x == l)
                    .expect("label");
                let p = frame.point(j).expect("point");
                for (a, cell) in row[2 + 3 * k..5 + 3 * k].iter().enumerate() {
                    match p.position() {
                        Some(xyz) => assert_cell_f32(cell, xyz[a], &header[2 + 3 * k + a]),
                        None => assert_eq!(cell, ""),
                    }
                }
            }
        }
    }

    /// Subject-prefixed labels (`Daphnee:ASISr`, `Derrick:LFIN`) are found with or without the
    /// prefix and in any case; a prefix the file does not name as a subject (`Subject:RFT1`
    /// where the labels are bare) is an unknown name, with the bare label as the closest.
    #[test]
    fn markers_forgive_a_subject_prefix() {
        crate::util::require_corpus!();
        let made_up = corpus_file(EB015PI);
        let o = run(&["export", s(&made_up), "--markers", "Subject:RFT1"]);
        assert_eq!(o.status.code(), Some(2));
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            e.contains("no marker \"Subject:RFT1\"; closest: RFT1"),
            "{e}"
        );
        let cases: [(&str, &str, &[&str]); 2] = [
            (
                "ezc3d-Vicon.c3d",
                "asisr,Daphnee:XIPH,BOITE:GAUCHE_EXT,T1",
                &[
                    "Daphnee:ASISr",
                    "Daphnee:XIPH",
                    "boite:gauche_ext",
                    "Daphnee:T1",
                ],
            ),
            (
                "kinetics-tennis_serve.c3d",
                "lfin,Derrick:RFIN,c7",
                &["Derrick:LFIN", "Derrick:RFIN", "Derrick:C7"],
            ),
        ];
        for (name, ask, labels) in cases {
            let f = corpus_file(name);
            let o = run_ok(&["export", s(&f), "--markers", ask]);
            let (header, rows) = csv_rows(&o.stdout);
            let want: Vec<String> = ["frame".to_string(), "time".to_string()]
                .into_iter()
                .chain(
                    labels
                        .iter()
                        .flat_map(|l| [format!("{l}_x"), format!("{l}_y"), format!("{l}_z")]),
                )
                .collect();
            assert_eq!(header, want, "{name} --markers {ask}");
            let data = c3d::FileData::open(&f).expect("open");
            let lib = data.parse().expect("parse");
            assert_eq!(rows.len(), lib.frame_count());
            // The first frame where every selected marker is valid matches the library.
            let idx: Vec<usize> = labels
                .iter()
                .map(|l| {
                    lib.point_info()
                        .labels
                        .iter()
                        .position(|x| x == l)
                        .expect("label in file")
                })
                .collect();
            let (i, frame) = lib
                .frames()
                .enumerate()
                .find(|(_, fr)| {
                    idx.iter()
                        .all(|&j| fr.point(j).is_some_and(|p| p.is_valid()))
                })
                .expect("a frame with every marker valid");
            for (k, &j) in idx.iter().enumerate() {
                let xyz = frame.point(j).and_then(|p| p.position()).expect("valid");
                for a in 0..3 {
                    assert_cell_f32(&rows[i][2 + 3 * k + a], xyz[a], &header[2 + 3 * k + a]);
                }
            }
        }
    }

    /// A marker the file lacks exits 2 with one diagnostic naming it, and writes no data.
    #[test]
    fn missing_marker_exits_2_naming_it() {
        let f = sample();
        let o = run(&["export", s(&f), "--markers", "LFIN,NOSUCH"]);
        assert_exit(&o, 2);
        let d = diagnostics(&o);
        assert_eq!(d.len(), 1, "{d:?}");
        assert!(d[0].contains("NOSUCH") && d[0].contains(s(&f)), "{d:?}");
        assert!(o.stdout.is_empty(), "stdout: {}", stdout(&o));
    }

    /// `--residuals` adds `_residual` and `_cameras` after each marker's xyz, with the library's
    /// values; the residual is empty where the point is invalid.
    #[test]
    fn residual_columns() {
        crate::util::require_corpus!();
        let f = corpus_file(EB015PI);
        let o = run_ok(&["export", s(&f), "--markers", "RFT1,LFT1", "--residuals"]);
        let (header, rows) = csv_rows(&o.stdout);
        assert_eq!(
            header,
            [
                "frame",
                "time",
                "RFT1_x",
                "RFT1_y",
                "RFT1_z",
                "RFT1_residual",
                "RFT1_cameras",
                "LFT1_x",
                "LFT1_y",
                "LFT1_z",
                "LFT1_residual",
                "LFT1_cameras"
            ]
        );
        let data = c3d::FileData::open(&f).expect("open");
        let lib = data.parse().expect("parse");
        assert_eq!(rows.len(), 450);
        let (mut valid, mut invalid) = (0, 0);
        for (row, frame) in rows.iter().zip(lib.frames()) {
            for (k, j) in [0usize, 3].into_iter().enumerate() {
                let p = frame.point(j).expect("point");
                let b = 2 + 5 * k;
                if p.is_valid() {
                    valid += 1;
                    assert_cell_f32(&row[b + 3], p.residual, &header[b + 3]);
                    assert_eq!(
                        row[b + 4],
                        p.cameras.to_string(),
                        "frame {} {}",
                        frame.number(),
                        header[b + 4]
                    );
                } else {
                    // An invalid sample has no residual and no camera mask (the stored byte,
                    // often 127, means nothing): both cells are empty, as the coordinates are.
                    invalid += 1;
                    assert_eq!(row[b + 3], "", "frame {} {}", frame.number(), header[b + 3]);
                    assert_eq!(row[b + 4], "", "frame {} {}", frame.number(), header[b + 4]);
                    assert_eq!(row[b..b + 3], ["", "", ""]);
                }
            }
        }
        assert!(valid > 0 && invalid > 0, "valid {valid} invalid {invalid}");
        // Residuals are in file units: a multiple of |POINT:SCALE|, not a raw byte.
        let r: f32 = rows[0][5].parse().expect("residual");
        assert!(
            r > 0.0 && r < 255.0 * (1.0 / 12.0) + 1e-3,
            "RFT1 residual {r}"
        );
    }

    /// `--analog` gives `frame,sample,time,CHANNEL…`, one row per sample (frames × samples per
    /// frame), with the library's scaled values.
    #[test]
    fn analog_csv_rows_and_values() {
        crate::util::require_corpus!();
        for name in [EB015PI, PLUGIN, "c3dorg-s17-128analogchannels.c3d"] {
            let f = corpus_file(name);
            let o = run_ok(&["export", s(&f), "--analog"]);
            let (header, rows) = csv_rows(&o.stdout);
            let data = c3d::FileData::open(&f).expect("open");
            let lib = data.parse().expect("parse");
            let a = lib.analog_info();
            assert_eq!(header[..3], ["frame", "sample", "time"], "{name}");
            assert_eq!(header[3..], a.labels[..], "{name}");
            assert_eq!(
                rows.len(),
                lib.frame_count() * a.samples_per_frame,
                "{name}"
            );
            let mut rows = rows.iter();
            for frame in lib.frames() {
                for sample in 0..a.samples_per_frame {
                    let row = rows.next().expect("a row per sample");
                    assert_eq!(row[0], frame.number().to_string(), "{name}");
                    assert_eq!(row[1], sample.to_string(), "{name}");
                    let t: f64 = row[2].parse().expect("time");
                    let want_t = ((frame.number() - 1) as f64 * a.samples_per_frame as f64
                        + sample as f64)
                        / a.rate;
                    assert!(close(t, want_t), "{name}: time {t}, expected {want_t}");
                    for c in 0..a.channels {
                        let v = frame.analog(sample, c).expect("value");
                        assert_cell_f32(&row[3 + c], v as f32, &header[3 + c]);
                    }
                }
            }
        }
        let f = corpus_file(EB015PI);
        let (_, rows) = csv_rows(&run_ok(&["export", s(&f), "--analog"]).stdout);
        assert_eq!(rows.len(), 450 * 4);
    }

    /// `--json` prints JSON Lines: a `header` then one `frame` line per frame with the
    /// library's points (`null` where invalid).
    #[test]
    fn points_json_lines() {
        crate::util::require_corpus!();
        let f = corpus_file(EB015PI);
        let lines = json_lines(&run_ok(&["export", s(&f), "--json"]).stdout);
        let data = c3d::FileData::open(&f).expect("open");
        let lib = data.parse().expect("parse");
        assert_eq!(lines.len(), 1 + lib.frame_count());
        let h = &lines[0];
        assert_eq!(h["type"], "header");
        assert_eq!(h["rate"], 50.0);
        assert_eq!(h["units"], "mm");
        let labels: Vec<String> = serde_json::from_value(h["labels"].clone()).expect("labels");
        assert_eq!(labels, lib.point_info().labels);
        let mut nulls = 0;
        for (line, frame) in lines[1..].iter().zip(lib.frames()) {
            assert_eq!(line["type"], "frame");
            assert_eq!(line["frame"], frame.number());
            assert!(close(
                line["time"].as_f64().expect("time"),
                (frame.number() - 1) as f64 / 50.0
            ));
            let pts = line["points"].as_array().expect("points");
            assert_eq!(pts.len(), 26);
            assert!(
                line.get("residuals").is_none(),
                "residuals without --residuals"
            );
            for (p, q) in pts.iter().zip(frame.points()) {
                match q.position() {
                    None => {
                        nulls += 1;
                        assert!(p.is_null(), "frame {}: {p}", frame.number());
                    }
                    Some(xyz) => {
                        let got: [f32; 3] = serde_json::from_value(p.clone()).expect("[x,y,z]");
                        assert_eq!(got, xyz, "frame {}", frame.number());
                    }
                }
            }
        }
        assert!(nulls > 0);
    }

    /// `--json --markers … --residuals` selects markers in the header and adds per-frame
    /// residuals (`null` where invalid) and camera masks.
    #[test]
    fn points_json_with_markers_and_residuals() {
        crate::util::require_corpus!();
        let f = corpus_file(EB015PI);
        let lines = json_lines(
            &run_ok(&[
                "export",
                s(&f),
                "--json",
                "--residuals",
                "--markers",
                "lft1,RFT1",
            ])
            .stdout,
        );
        assert_eq!(lines.len(), 451);
        assert_eq!(lines[0]["labels"], serde_json::json!(["LFT1", "RFT1"]));
        let data = c3d::FileData::open(&f).expect("open");
        let lib = data.parse().expect("parse");
        for (line, frame) in lines[1..].iter().zip(lib.frames()) {
            assert_eq!(line["points"].as_array().expect("points").len(), 2);
            for (k, j) in [3usize, 0].into_iter().enumerate() {
                let p = frame.point(j).expect("point");
                let r = &line["residuals"][k];
                match p.is_valid() {
                    true => {
                        assert_eq!(r.as_f64().map(|v| v as f32), Some(p.residual));
                        assert_eq!(line["cameras"][k], p.cameras);
                    }
                    false => {
                        assert!(r.is_null(), "{r}");
                        assert!(line["cameras"][k].is_null(), "{}", line["cameras"][k]);
                    }
                }
            }
        }
        assert!(
            lines[1]["points"][0].is_null(),
            "LFT1 is invalid in frame 1"
        );
    }

    /// `--analog --json` prints an `analog_header` then one `sample` line per sample, with the
    /// library's values exactly.
    #[test]
    fn analog_json_lines() {
        crate::util::require_corpus!();
        let f = corpus_file(EB015PI);
        let out = run_ok(&["export", s(&f), "--analog", "--json"]).stdout;
        let lines = json_lines(&out);
        let data = c3d::FileData::open(&f).expect("open");
        let lib = data.parse().expect("parse");
        let a = lib.analog_info();
        assert_eq!(lines.len(), 1 + 450 * 4);
        let h = &lines[0];
        assert_eq!(h["type"], "analog_header");
        assert_eq!(h["rate"], 200.0);
        assert_eq!(h["samples_per_frame"], 4);
        let labels: Vec<String> = serde_json::from_value(h["labels"].clone()).expect("labels");
        assert_eq!(labels, a.labels);
        assert_eq!(h["units"].as_array().expect("units").len(), 16);
        let text = String::from_utf8(out).expect("UTF-8");
        let mut raw = text.lines().skip(1);
        let mut lines = lines[1..].iter();
        for frame in lib.frames() {
            for sample in 0..4 {
                let l = lines.next().expect("sample line");
                assert_eq!(l["type"], "sample");
                assert_eq!(l["frame"], frame.number());
                assert_eq!(l["sample"], sample);
                assert_eq!(l["values"].as_array().expect("values").len(), 16);
                let values = exact_numbers(raw.next().expect("raw line"), "values");
                let want: Vec<f64> = (0..16)
                    .map(|c| frame.analog(sample, c).expect("value"))
                    .collect();
                assert_eq!(values, want, "frame {} sample {sample}", frame.number());
            }
        }
    }

    /// A truncated file exits 2 with one diagnostic naming it and the byte offset.
    #[test]
    fn truncated_file_exits_2() {
        let dir = TempDir::new("trunc-export");
        let p = truncated_copy(&dir);
        let o = run(&["export", s(&p)]);
        assert_exit(&o, 2);
        let d = diagnostics(&o);
        assert_eq!(d.len(), 1, "{d:?}");
        assert!(d[0].contains(s(&p)) && d[0].contains("at byte"), "{d:?}");
        assert!(o.stdout.is_empty());
    }
}

/// `export -o`: written atomically beside the target, never over an existing file without
/// `--force`, never over the input, and no temporary files left behind.
mod output_file {
    use super::*;

    /// `-o` writes exactly what stdout would get; a second run without `--force` exits 2 and
    /// leaves the file as it was; `--force` replaces it. Only the output is ever in the folder.
    #[test]
    fn writes_refuses_to_overwrite_then_forces() {
        let dir = TempDir::new("out");
        let f = sample();
        let out = dir.path("points.csv");
        let full = run_ok(&["export", s(&f)]).stdout;
        let one = run_ok(&["export", s(&f), "--markers", "LFIN"]).stdout;
        assert_ne!(full, one);

        let o = run_ok(&["export", s(&f), "-o", s(&out)]);
        assert!(o.stdout.is_empty(), "data on stdout with -o");
        assert_eq!(std::fs::read(&out).expect("output written"), full);
        assert_eq!(dir_names(&dir.0), ["points.csv"]);

        let o = run(&["export", s(&f), "--markers", "LFIN", "-o", s(&out)]);
        assert_exit(&o, 2);
        let d = diagnostics(&o);
        assert_eq!(d.len(), 1, "{d:?}");
        assert!(d[0].contains(s(&out)) && d[0].contains("--force"), "{d:?}");
        assert_eq!(
            std::fs::read(&out).expect("still there"),
            full,
            "refused, yet changed"
        );
        assert_eq!(dir_names(&dir.0), ["points.csv"]);

        let o = run_ok(&[
            "export",
            s(&f),
            "--markers",
            "LFIN",
            "-o",
            s(&out),
            "--force",
        ]);
        assert!(o.stdout.is_empty());
        assert_eq!(std::fs::read(&out).expect("replaced"), one);
        assert_eq!(dir_names(&dir.0), ["points.csv"]);
    }

    /// JSON and analog output go to `-o` as well, and `-o -` means stdout.
    #[test]
    fn json_to_a_file_and_dash_is_stdout() {
        let dir = TempDir::new("out-json");
        let f = sample();
        let out = dir.path("analog.jsonl");
        let direct = run_ok(&["export", s(&f), "--analog", "--json"]).stdout;
        run_ok(&["export", s(&f), "--analog", "--json", "-o", s(&out)]);
        assert_eq!(std::fs::read(&out).expect("written"), direct);
        assert_eq!(json_lines(&direct).len(), 1 + 2500 * 10);
        let dash = run_ok(&["export", s(&f), "--analog", "--json", "-o", "-"]).stdout;
        assert_eq!(dash, direct);
        assert_eq!(dir_names(&dir.0), ["analog.jsonl"]);
    }

    /// `-o` naming the input, however spelled, is refused even with `--force`, and the input
    /// stays byte-identical.
    #[test]
    fn refuses_to_write_over_the_input() {
        let dir = TempDir::new("out-input");
        let input = dir.path("trial.c3d");
        let original = std::fs::read(sample()).expect("the bundled sample");
        std::fs::write(&input, &original).expect("copy");
        let dotted = dir.0.join(".").join("trial.c3d");
        for target in [&input, &dotted] {
            for force in [false, true] {
                let mut args = vec!["export", s(&input), "-o", s(target)];
                if force {
                    args.push("--force");
                }
                let o = run(&args);
                assert_exit(&o, 2);
                let d = diagnostics(&o);
                assert_eq!(d.len(), 1, "{args:?}: {d:?}");
                assert!(d[0].contains("input"), "{args:?}: {d:?}");
                assert!(o.stdout.is_empty());
                assert_eq!(
                    std::fs::read(&input).expect("input"),
                    original,
                    "{args:?} changed the input"
                );
                assert_eq!(dir_names(&dir.0), ["trial.c3d"], "{args:?}");
            }
        }
    }

    /// A failed export (a missing marker) creates neither the output nor a temporary file.
    #[test]
    fn failure_leaves_nothing_behind() {
        let dir = TempDir::new("out-fail");
        let f = sample();
        let out = dir.path("x.csv");
        let o = run(&["export", s(&f), "--markers", "NOSUCH", "-o", s(&out)]);
        assert_exit(&o, 2);
        assert!(
            dir_names(&dir.0).is_empty(),
            "left behind: {:?}",
            dir_names(&dir.0)
        );
    }

    /// `-o` into a folder that does not exist exits 2 naming the path the user gave, not an
    /// internal temporary name.
    #[test]
    fn missing_output_folder_names_the_target() {
        let dir = TempDir::new("out-nodir");
        let f = sample();
        let out = dir.path("no-such-folder").join("x.csv");
        let o = run(&["export", s(&f), "-o", s(&out)]);
        assert_exit(&o, 2);
        let d = diagnostics(&o);
        assert_eq!(d.len(), 1, "{d:?}");
        assert!(
            d[0].contains(s(&out)),
            "diagnostic does not name {}: {d:?}",
            s(&out)
        );
        assert!(
            !d[0].contains(".tmp"),
            "diagnostic names the temporary file: {d:?}"
        );
    }
}

/// A reader closing stdout early (`| head`) is not an error.
mod pipe {
    use super::*;
    use std::io::Read;
    use std::process::{Command, Stdio};

    /// Reads 100 bytes of a big export, closes the pipe: the process exits 0, silently.
    #[test]
    fn closed_stdout_exits_0() {
        let f = sample();
        for extra in [
            &[][..],
            &["--json"][..],
            &["--analog"][..],
            &["--residuals"][..],
        ] {
            let mut child = Command::new(env!("CARGO_BIN_EXE_c3dcut"))
                .arg("export")
                .arg(&f)
                .args(extra)
                .stdin(Stdio::null())
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .expect("c3dcut starts");
            let mut so = child.stdout.take().expect("stdout pipe");
            let mut buf = [0u8; 100];
            so.read_exact(&mut buf).expect("100 bytes of output");
            drop(so);
            let o = child.wait_with_output().expect("c3dcut ends");
            assert_exit(&o, 0);
            assert!(o.stderr.is_empty(), "{extra:?}: stderr:\n{}", stderr(&o));
            let start = if extra.contains(&"--json") {
                "{\"type\":\"header\""
            } else {
                "frame,"
            };
            assert!(
                buf.starts_with(start.as_bytes()),
                "{}",
                String::from_utf8_lossy(&buf)
            );
        }
    }
}

/// The binary is the library behind a thin `main`: the same arguments give the same exit code
/// and the same bytes on stdout and stderr, run in-process or spawned, for successes, "found
/// nothing" and errors, usage errors and help.
mod end_to_end {
    use super::*;

    #[test]
    fn binary_and_library_agree() {
        let dir = TempDir::new("e2e");
        let f = sample();
        let truncated = truncated_copy(&dir);
        let missing = dir.path("missing.c3d");
        let short = dir.path("short.c3d");
        assert_exit(
            &run(&["crop", s(&f), "--frames", "1..300", "-o", s(&short)]),
            0,
        );
        let exists = dir.path("exists.csv");
        std::fs::write(&exists, "kept").expect("write");
        let cut = ["-m", "LFIN", "-r", "ERGO", "--no-files"];
        let with_cut = |file: &Path, extra: &[&'static str]| -> Vec<String> {
            let mut v = vec!["cut".to_string(), s(file).to_string()];
            v.extend(cut.iter().chain(extra).map(|a| a.to_string()));
            v
        };
        let owned = |args: &[&str]| -> Vec<String> { args.iter().map(|a| a.to_string()).collect() };
        let cases: Vec<(Vec<String>, i32)> = vec![
            (owned(&["--help"]), 0),
            (owned(&["cut", "--help"]), 0),
            (owned(&["--version"]), 0),
            (owned(&["info", "--bogus", s(&f)]), 2),
            (owned(&[]), 2),
            (owned(&["info", s(&f)]), 0),
            (owned(&["info", s(&f), s(&truncated), "--json"]), 2),
            (owned(&["info", s(&missing)]), 2),
            (owned(&["params", s(&f), "--group", "POINT"]), 0),
            (owned(&["export", s(&f), "--frames", "..3", "--json"]), 0),
            (owned(&["export", s(&f), "--markers", "NOSUCH"]), 2),
            (owned(&["export", s(&f), "-o", s(&exists)]), 2),
            (with_cut(&f, &[]), 0),
            (with_cut(&f, &["--json"]), 0),
            (with_cut(&short, &[]), 1),
            (with_cut(&truncated, &[]), 2),
        ];
        for (args, code) in cases {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let spawned = spawn(&args);
            let in_process = run(&args);
            assert_exit(&spawned, code);
            assert_eq!(spawned.status.code(), in_process.status.code(), "{args:?}");
            assert_eq!(
                stdout(&spawned),
                stdout(&in_process),
                "{args:?}: stdout differs"
            );
            assert_eq!(
                stderr(&spawned),
                stderr(&in_process),
                "{args:?}: stderr differs"
            );
        }
        assert_eq!(std::fs::read(&exists).expect("kept"), b"kept");
    }
}
