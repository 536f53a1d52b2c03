//! Golden outputs: the main commands run in-process (through the CLI's library) on the bundled
//! sample and on small synthetic files, their stdout and stderr compared byte for byte with the
//! files in `tests/golden/`.
//!
//! `<case>.<ext>` holds a case's stdout (`txt`, `json`, `jsonl` or `csv`), `<case>.stderr.txt`
//! its stderr when there is any; a case with no stderr file must print nothing on stderr. The
//! exit code is asserted by the test itself. Paths are normalised so the files hold no machine's
//! folders: the checkout is `<repo>`, the test's temporary folder `<tmp>`.
//!
//! A change of output that is meant is recorded by running the tests with `C3DCUT_BLESS=1`,
//! which rewrites the golden files that differ (and removes stderr files that became empty);
//! review the result with `git diff tests/golden`. Without it a mismatch fails with a line diff.

use std::path::{Path, PathBuf};
use std::process::Output;

use c3d::model::Value;
use c3d::write::{to_vec, WriteOptions};
use c3d::{C3d, Processor, Storage};

use crate::util::{run, TempDir};

/// The folder of the golden files.
fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// The bundled sample, by its absolute path (normalised to `<repo>/samples/rowing.c3d`).
pub(crate) fn sample() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("samples/rowing.c3d")
        .to_str()
        .expect("utf-8 checkout path")
        .to_owned()
}

pub(crate) fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// Whether the run rewrites the golden files instead of comparing with them.
fn blessing() -> bool {
    std::env::var_os("C3DCUT_BLESS").is_some_and(|v| !v.is_empty() && v != "0")
}

/// `bytes` as text with the machine's folders replaced: `tmp` (when given) by `<tmp>`, the
/// checkout by `<repo>`.
pub(crate) fn normalise(bytes: &[u8], tmp: Option<&Path>) -> String {
    let mut text = String::from_utf8(bytes.to_vec()).expect("the output is UTF-8");
    if let Some(tmp) = tmp {
        text = text.replace(s(tmp), "<tmp>");
    }
    text.replace(env!("CARGO_MANIFEST_DIR"), "<repo>")
}

/// Compares `got` with the golden file `name`, or (blessing) writes it. `None` means the output
/// must be empty and there must be no golden file.
#[track_caller]
pub(crate) fn compare(name: &str, got: Option<&str>) {
    let path = golden_dir().join(name);
    let want = std::fs::read_to_string(&path).ok();
    if want.as_deref() == got {
        return;
    }
    if blessing() {
        match got {
            Some(text) => {
                std::fs::create_dir_all(golden_dir()).expect("golden folder");
                std::fs::write(&path, text).expect("golden file written");
            }
            None => std::fs::remove_file(&path).expect("golden file removed"),
        }
        eprintln!("blessed {}", path.display());
        return;
    }
    match (want, got) {
        (None, Some(got)) => panic!(
            "no golden file tests/golden/{name}; the output was:\n{got}\n\
             (run the tests with C3DCUT_BLESS=1 to record it)"
        ),
        (Some(want), None) => panic!(
            "tests/golden/{name} holds output, but there was none:\n{want}\n\
             (run the tests with C3DCUT_BLESS=1 to remove it)"
        ),
        (Some(want), Some(got)) => panic!(
            "the output differs from tests/golden/{name} (- golden, + now):\n{}\n\
             (if the change is meant, run the tests with C3DCUT_BLESS=1 and review git diff)",
            diff(&want, got)
        ),
        (None, None) => unreachable!("equal, returned above"),
    }
}

/// A line diff of `want` and `got`: `-` lines only in `want`, `+` only in `got`, two lines
/// of context around each change, `…` where equal lines are left out.
fn diff(want: &str, got: &str) -> String {
    let a: Vec<&str> = want.split_inclusive('\n').collect();
    let b: Vec<&str> = got.split_inclusive('\n').collect();
    // Longest common subsequence, by dynamic programming from the end; the goldens are small
    // (a few thousand lines at most), so the table is too.
    if a.len().saturating_mul(b.len()) > 16_000_000 {
        let at = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
        return format!(
            "first difference at line {}:\n-{}+{}",
            at + 1,
            a.get(at).unwrap_or(&"<end>\n"),
            b.get(at).unwrap_or(&"<end>\n")
        );
    }
    let width = b.len() + 1;
    let mut lcs = vec![0u32; (a.len() + 1) * width];
    for i in (0..a.len()).rev() {
        for j in (0..b.len()).rev() {
            lcs[i * width + j] = if a[i] == b[j] {
                lcs[(i + 1) * width + j + 1] + 1
            } else {
                lcs[(i + 1) * width + j].max(lcs[i * width + j + 1])
            };
        }
    }
    // The edit script: (' ', line), ('-', line) or ('+', line).
    let mut script = Vec::new();
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        if i < a.len() && j < b.len() && a[i] == b[j] {
            script.push((' ', a[i]));
            i += 1;
            j += 1;
        } else if i < a.len()
            && (j == b.len() || lcs[(i + 1) * width + j] >= lcs[i * width + j + 1])
        {
            script.push(('-', a[i]));
            i += 1;
        } else {
            script.push(('+', b[j]));
            j += 1;
        }
    }
    let near_change = |k: usize| {
        script[k.saturating_sub(2)..(k + 3).min(script.len())]
            .iter()
            .any(|(tag, _)| *tag != ' ')
    };
    let mut text = String::new();
    let mut skipped = false;
    for (k, (tag, line)) in script.iter().enumerate() {
        if near_change(k) {
            text.push(*tag);
            text.push_str(line);
            if !line.ends_with('\n') {
                text.push_str("\n\\ no newline at the end\n");
            }
            skipped = false;
        } else if !skipped {
            text.push_str("…\n");
            skipped = true;
        }
    }
    text
}

/// A golden case: the command's stdout must be `<name>.<ext>` and its stderr
/// `<name>.stderr.txt` (or empty), after normalising the paths, and its exit code `code`.
/// `head` keeps only the first lines of stdout (for the long exports). Returns the run.
#[track_caller]
pub(crate) fn golden(
    name: &str,
    ext: &str,
    args: &[&str],
    code: i32,
    tmp: Option<&TempDir>,
) -> Output {
    golden_head(name, ext, args, code, tmp, usize::MAX)
}

#[track_caller]
pub(crate) fn golden_head(
    name: &str,
    ext: &str,
    args: &[&str],
    code: i32,
    tmp: Option<&TempDir>,
    head: usize,
) -> Output {
    let o = run(args);
    let tmp = tmp.map(|t| t.0.as_path());
    let stdout = normalise(&o.stdout, tmp);
    let stderr = normalise(&o.stderr, tmp);
    assert_eq!(
        o.status.code(),
        Some(code),
        "{name}: {args:?}: exit code; stderr:\n{stderr}"
    );
    let kept: String = stdout.split_inclusive('\n').take(head).collect();
    compare(&format!("{name}.{ext}"), Some(&kept));
    let stderr = (!stderr.is_empty()).then_some(stderr.as_str());
    compare(&format!("{name}.stderr.txt"), stderr);
    o
}

/// 64-bit FNV-1a: a fingerprint of a written file for the listings (not for security).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The files under `dir`, one line each: the path relative to `dir`, the size in bytes and the
/// FNV-1a fingerprint, sorted by path. Text files (the plot, the CSV) are counted after
/// normalising the paths they hold, which name `dir`.
fn listing(dir: &Path) -> String {
    fn walk(dir: &Path, into: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("readable folder") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                walk(&path, into);
            } else {
                into.push(path);
            }
        }
    }
    let mut files = Vec::new();
    walk(dir, &mut files);
    files.sort();
    files
        .iter()
        .map(|p| {
            let mut bytes = std::fs::read(p).expect("readable file");
            if std::str::from_utf8(&bytes).is_ok() {
                bytes = normalise(&bytes, Some(dir)).into_bytes();
            }
            let name = p.strip_prefix(dir).expect("under the folder");
            format!(
                "{}  {}  {:016x}\n",
                name.display(),
                bytes.len(),
                fnv1a(&bytes)
            )
        })
        .collect()
}

/// A small synthetic recording: a `HAND` marker rowing against a fixed `BASE` at 50 Hz, 10
/// strokes of 2 s over 1000 frames with the stroke length growing, and three frames of `HAND`
/// missing mid-stroke.
fn synthetic(dir: &TempDir) -> PathBuf {
    let mut m = C3d::new(50.0);
    let hand: Vec<Option<[f32; 3]>> = (0..1000)
        .map(|f| {
            let t = f as f64 / 50.0;
            let reach = 400.0 + 2.0 * t;
            let x = 900.0 + reach * (std::f64::consts::PI * t).cos();
            (!(613..616).contains(&f)).then_some([x as f32, 100.0, 800.0])
        })
        .collect();
    m.add_point("HAND", &hand);
    m.add_point("BASE", &vec![Some([0.0, 0.0, 600.0]); 1000]);
    m.set_parameter("POINT", "UNITS", Value::string("mm"));
    let p = dir.path("synthetic.c3d");
    let bytes = to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Float32)).expect("writes");
    std::fs::write(&p, bytes).expect("written");
    p
}

const CUT: [&str; 4] = ["-m", "LFIN", "-r", "ERGO"];

/// `args` then the sample's cut options.
fn cut_args<'a>(head: &[&'a str], tail: &[&'a str]) -> Vec<&'a str> {
    head.iter().chain(&CUT).chain(tail).copied().collect()
}

#[test]
fn info_text() {
    golden("info", "txt", &["info", &sample()], 0, None);
}

#[test]
fn info_json() {
    golden("info", "json", &["info", &sample(), "--json"], 0, None);
}

#[test]
fn params_text_of_the_point_group() {
    golden(
        "params-point",
        "txt",
        &["params", &sample(), "--group", "POINT"],
        0,
        None,
    );
}

#[test]
fn params_json() {
    golden("params", "json", &["params", &sample(), "--json"], 0, None);
}

#[test]
fn export_csv_head() {
    let o = golden_head("export-head", "csv", &["export", &sample()], 0, None, 6);
    assert_eq!(o.stdout.split(|&b| b == b'\n').count(), 2 + 2500);
}

#[test]
fn export_residuals_head() {
    let args = ["export", &sample(), "--residuals", "--markers", "LFIN,ERGO"];
    golden_head("export-residuals-head", "csv", &args, 0, None, 6);
}

#[test]
fn export_analog_csv_of_two_frames() {
    let args = ["export", &sample(), "--analog", "--frames", "..2"];
    golden("export-analog", "csv", &args, 0, None);
}

#[test]
fn export_json_lines_of_three_frames() {
    let args = ["export", &sample(), "--json", "--frames", "1..3"];
    golden("export", "jsonl", &args, 0, None);
}

#[test]
fn cut_text() {
    let sample = sample();
    golden(
        "cut",
        "txt",
        &cut_args(&["cut", &sample], &["--no-files"]),
        0,
        None,
    );
}

#[test]
fn cut_json() {
    let sample = sample();
    let args = cut_args(&["cut", &sample], &["--no-files", "--json"]);
    golden("cut", "json", &args, 0, None);
}

#[test]
fn cut_csv() {
    let sample = sample();
    let args = cut_args(&["cut", &sample], &["--no-files", "--csv"]);
    golden("cut", "csv", &args, 0, None);
}

#[test]
fn cut_text_paper_method() {
    let sample = sample();
    let args = cut_args(&["cut", &sample], &["--no-files", "--method", "paper"]);
    golden("cut-paper", "txt", &args, 0, None);
}

#[test]
fn cut_text_at_events() {
    let args = ["cut", &sample(), "--at-events", "Catc", "--no-files"];
    golden("cut-at-events", "txt", &args, 0, None);
}

/// A cut that writes its files: the report, then the listing of what was written (phase files,
/// plot, summary, curves), the summary itself and the head of the curves.
#[test]
fn cut_with_files_into_a_folder() {
    let dir = TempDir::new("golden-cut");
    let sample = sample();
    let phases = dir.path("phases");
    let plot = dir.path("plot.svg");
    let summary = dir.path("summary.csv");
    let curves = dir.path("curves.csv");
    let tail = [
        "-o",
        s(&phases),
        "--plot",
        s(&plot),
        "--summary",
        s(&summary),
        "--curves",
        s(&curves),
    ];
    let args = cut_args(&["cut", &sample], &tail);
    golden("cut-files", "txt", &args, 0, Some(&dir));
    compare("cut-files.listing.txt", Some(&listing(&dir.0)));
    let summary = std::fs::read(&summary).expect("summary written");
    compare(
        "cut-files.summary.csv",
        Some(&normalise(&summary, Some(&dir.0))),
    );
    let curves = normalise(
        &std::fs::read(&curves).expect("curves written"),
        Some(&dir.0),
    );
    assert_eq!(
        curves.lines().count(),
        1 + 9 * 101,
        "a row per phase and percent"
    );
    let head: String = curves.split_inclusive('\n').take(6).collect();
    compare("cut-files.curves-head.csv", Some(&head));
}

#[test]
fn cut_errors() {
    let sample = sample();
    let missing = ["cut", &sample, "-m", "NOPE", "-r", "ERGO", "--no-files"];
    golden("cut-missing-marker", "txt", &missing, 2, None);
    let constant = ["cut", &sample, "-m", "ERGO", "-r", "ERGO", "--no-files"];
    golden("cut-constant", "txt", &constant, 2, None);
}

/// A batch: the sample, a copy too short for two strokes (no phase: exit 1) and a truncated
/// copy (an error: exit 2), reported in input order as text, one JSON array and one CSV.
#[test]
fn cut_a_batch() {
    let dir = TempDir::new("golden-batch");
    let sample = sample();
    let short = dir.path("short.c3d");
    let crop = ["crop", &sample, "--frames", "1..300", "-o", s(&short)];
    golden("batch-crop", "txt", &crop, 0, Some(&dir));
    let truncated = dir.path("truncated.c3d");
    let bytes = std::fs::read(&sample).expect("the bundled sample");
    std::fs::write(&truncated, &bytes[..700]).expect("write truncated copy");
    let files = [sample.as_str(), s(&short), s(&truncated)];
    for (ext, flag) in [
        ("txt", None),
        ("json", Some("--json")),
        ("csv", Some("--csv")),
    ] {
        let tail: Vec<&str> = ["--no-files", "--jobs", "2"]
            .into_iter()
            .chain(flag)
            .collect();
        let args = cut_args(&[&["cut"][..], &files[..]].concat(), &tail);
        golden("cut-batch", ext, &args, 2, Some(&dir));
    }
}

/// A truncated file: its read warning (the frames the data section holds) comes first in the
/// JSON report's warnings, and once on stderr, not again in the text report; cut to the first
/// 3000 bytes (28 frames), the report names the truncation and its duration is 0, not -0.
#[test]
fn cut_of_a_truncated_file() {
    let dir = TempDir::new("golden-truncated");
    let bytes = std::fs::read(sample()).expect("the bundled sample");
    let part = dir.path("part.c3d");
    std::fs::write(&part, &bytes[..80_000]).expect("write the truncated copy");
    let args = ["cut", s(&part), "-m", "LFIN", "-r", "ERGO", "--no-files"];
    golden("cut-truncated", "txt", &args, 0, Some(&dir));
    golden(
        "cut-truncated",
        "json",
        &[&args[..], &["--json"]].concat(),
        0,
        Some(&dir),
    );
    let head = dir.path("head.c3d");
    std::fs::write(&head, &bytes[..3000]).expect("write the truncated copy");
    let args = [
        "cut",
        s(&head),
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--no-files",
        "--json",
    ];
    let o = golden("cut-truncated-to-28-frames", "json", &args, 1, Some(&dir));
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(report["warnings"][0]["code"], "frame-count");
    assert_eq!(report["warnings"][0]["offset"], 1536);
    let message = report["warnings"][0]["message"]
        .as_str()
        .unwrap_or_default();
    assert!(
        message.starts_with("the file is truncated") && message.contains("holds 28"),
        "{message}"
    );
    assert!(report["totals"]["duration_s"]
        .as_f64()
        .is_some_and(|d| d == 0.0 && d.is_sign_positive()));
}

#[test]
fn synthetic_info_and_cut() {
    let dir = TempDir::new("golden-synthetic");
    let file = synthetic(&dir);
    let f = s(&file);
    golden("synthetic-info", "txt", &["info", f], 0, Some(&dir));
    let cut = ["cut", f, "-m", "HAND", "-r", "BASE", "--no-files"];
    golden("synthetic-cut", "txt", &cut, 0, Some(&dir));
    let json: Vec<&str> = cut.iter().copied().chain(["--json"]).collect();
    golden("synthetic-cut", "json", &json, 0, Some(&dir));
}

/// A file with no frames: `info` says so plainly, with the first frame the header names
/// (its JSON keeps the numbers: `last_frame` equal to `first_frame`, `frame_count` 0).
#[test]
fn info_of_a_file_without_frames() {
    let dir = TempDir::new("golden-empty");
    let mut m = C3d::new(50.0);
    m.first_frame = 10;
    m.add_point("HAND", &[]);
    let p = dir.path("empty.c3d");
    let bytes = to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Float32)).expect("writes");
    std::fs::write(&p, bytes).expect("written");
    golden("empty-info", "txt", &["info", s(&p)], 0, Some(&dir));
    golden(
        "empty-info",
        "json",
        &["info", s(&p), "--json"],
        0,
        Some(&dir),
    );
}

/// `crop` and `convert` write a file: their notes, the written file's `info`, and its
/// fingerprint; writing again without `--force` is refused.
#[test]
fn crop_and_convert() {
    let dir = TempDir::new("golden-write");
    let sample = sample();
    let part = dir.path("part.c3d");
    let crop = ["crop", &sample, "--frames", "100..300", "-o", s(&part)];
    golden("crop", "txt", &crop, 0, Some(&dir));
    golden("crop-again", "txt", &crop, 2, Some(&dir));
    golden("crop-info", "txt", &["info", s(&part)], 0, Some(&dir));

    let dec = dir.path("dec.c3d");
    let convert = [
        "convert",
        s(&part),
        "--processor",
        "dec",
        "--storage",
        "float32",
        "-o",
        s(&dec),
    ];
    golden("convert", "txt", &convert, 0, Some(&dir));
    golden("convert-info", "txt", &["info", s(&dec)], 0, Some(&dir));
    compare("crop-convert.listing.txt", Some(&listing(&dir.0)));
}

/// The diff a mismatch prints marks what changed, with context, and leaves out the rest.
#[test]
fn a_mismatch_shows_a_line_diff() {
    let want: String = (1..=20).map(|k| format!("line {k}\n")).collect();
    let got = want.replace("line 10\n", "line ten\n") + "line 21\n";
    let d = diff(&want, &got);
    assert_eq!(
        d,
        "…\n line 8\n line 9\n-line 10\n+line ten\n line 11\n line 12\n…\n line 19\n line 20\n+line 21\n"
    );
}
