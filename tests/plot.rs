//! `cut --plot` (issue 16, and issue 15's frame-0 time axis): the extension chooses SVG or a
//! real PNG, unknown ones are refused before any work, missing folders are created, a plot
//! that cannot be written never loses the report, tick labels are plain, and the time axis
//! runs from 0 to the duration whatever the file's first frame.

use std::path::Path;
use std::process::Output;

use crate::util::{run, TempDir};

const SAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/samples/rowing.c3d");
const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1A, b'\n'];

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// `cut INPUT -m LFIN -r ERGO --no-files` then `args`.
fn cut(input: &str, args: &[&str]) -> Output {
    let mut a = vec!["cut", input, "-m", "LFIN", "-r", "ERGO", "--no-files"];
    a.extend_from_slice(args);
    run(&a)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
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

/// The PNG's width and height from its IHDR chunk, after checking the signature and that
/// IHDR comes first.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(bytes.get(..8), Some(&PNG_SIGNATURE[..]), "PNG signature");
    assert_eq!(bytes.get(8..12), Some(&[0, 0, 0, 13][..]), "IHDR length");
    assert_eq!(bytes.get(12..16), Some(&b"IHDR"[..]), "IHDR first");
    let word = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
    // The last chunk is IEND.
    assert_eq!(&bytes[bytes.len() - 8..bytes.len() - 4], b"IEND");
    (word(16), word(20))
}

/// The SVG's width and height attributes.
fn svg_size(text: &str) -> (u32, u32) {
    let doc = roxmltree::Document::parse(text).expect("valid SVG");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let get = |a: &str| {
        root.attribute(a)
            .and_then(|v| v.parse().ok())
            .expect("a size")
    };
    (get("width"), get("height"))
}

/// Every text of the SVG, trimmed, with its `y`.
fn texts(text: &str) -> Vec<(String, f64)> {
    let doc = roxmltree::Document::parse(text).expect("valid SVG");
    doc.root_element()
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| {
            let y = n.attribute("y").and_then(|v| v.parse().ok()).unwrap_or(0.0);
            (n.text().unwrap_or_default().trim().to_string(), y)
        })
        .collect()
}

/// The tick labels of the signal panel's time axis: the numbers between the panel's plot
/// area and its `time (s)` description (the first one in the document).
fn time_ticks(svg: &str) -> Vec<f64> {
    let all = texts(svg);
    let (_, desc_y) = all
        .iter()
        .find(|(t, _)| t == "time (s)")
        .expect("a time axis")
        .clone();
    all.iter()
        .filter(|(_, y)| *y < desc_y && *y > desc_y - 40.0)
        .filter_map(|(t, _)| t.parse::<f64>().ok())
        .collect()
}

/// `.png` writes a real PNG: its signature, an IHDR the size of the SVG (at 2 pixels per
/// SVG unit), IEND last; `.svg` (any case) still writes SVG; both into folders that did not
/// exist, created as -o creates its own.
#[test]
fn the_extension_chooses_png_or_svg_and_missing_folders_are_made() {
    let dir = TempDir::new("plot-png");
    let png = dir.path("new/deeper/rowing.png");
    let o = cut(SAMPLE, &["--plot", s(&png)]);
    assert_exit(&o, 0);
    assert!(stdout(&o).contains("9 phases"), "{}", stdout(&o));
    let bytes = std::fs::read(&png).expect("PNG written");
    let (w, h) = png_size(&bytes);

    let svg = dir.path("other/rowing.SVG");
    let o = cut(SAMPLE, &["--plot", s(&svg)]);
    assert_exit(&o, 0);
    let text = std::fs::read_to_string(&svg).expect("SVG written");
    assert!(text.starts_with("<svg"));
    let (sw, sh) = svg_size(&text);
    assert_eq!((w, h), (2 * sw, 2 * sh), "the PNG is the SVG at 2x");

    // The help's own example: -o and --plot into the same new folder.
    let cycles = dir.path("cycles");
    let signal = cycles.join("signal.svg");
    let o = run(&[
        "cut",
        SAMPLE,
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "-o",
        s(&cycles),
        "--plot",
        s(&signal),
    ]);
    assert_exit(&o, 0);
    assert!(signal.is_file() && cycles.join("rowing_phase01.c3d").is_file());

    // A folder of PNGs for a batch, with --plot-format.
    let plots = dir.path("plots/");
    let copy = dir.path("copy.c3d");
    std::fs::copy(SAMPLE, &copy).expect("copy");
    let o = run(&[
        "cut",
        SAMPLE,
        s(&copy),
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--no-files",
        "--plot",
        s(&plots),
        "--plot-format",
        "png",
    ]);
    assert_exit(&o, 0);
    for name in ["rowing.png", "copy.png"] {
        let bytes = std::fs::read(plots.join(name)).expect("PNG in the folder");
        assert_eq!(png_size(&bytes), (w, h), "{name}");
    }
}

/// Any other extension, or none for one input, is refused before any work: exit 2, a message
/// naming the choices, no report and no file. So is a .png/.svg --plot-format mismatch.
#[test]
fn an_unknown_plot_extension_is_refused_before_any_work() {
    let dir = TempDir::new("plot-ext");
    for name in ["p.pdf", "p.jpg", "plot"] {
        let target = dir.path(name);
        let o = cut(SAMPLE, &["--plot", s(&target)]);
        assert_exit(&o, 2);
        assert!(o.stdout.is_empty(), "{name}: no report: {}", stdout(&o));
        assert!(
            stderr(&o).contains(".svg or .png"),
            "{name}: {}",
            stderr(&o)
        );
        assert!(!target.exists(), "{name}");
    }
    let o = cut(
        SAMPLE,
        &["--plot", s(&dir.path("p.svg")), "--plot-format", "png"],
    );
    assert_exit(&o, 2);
    assert!(stderr(&o).contains("--plot-format"), "{}", stderr(&o));
}

/// A plot that cannot be written (its folder would be inside a file) never loses the report:
/// the report is printed in full, then the error naming the plot, and the exit code is 2; the
/// same for JSON, which still parses.
#[test]
fn an_unwritable_plot_keeps_the_report_and_exits_2() {
    let dir = TempDir::new("plot-unwritable");
    let file = dir.path("a-file");
    std::fs::write(&file, b"not a folder").expect("write");
    let target = file.join("p.svg");
    let o = cut(SAMPLE, &["--plot", s(&target)]);
    assert_exit(&o, 2);
    let out = stdout(&o);
    assert!(out.contains("9 phases") && out.contains("spread:"), "{out}");
    let err = stderr(&o);
    assert!(
        err.contains("a-file"),
        "the error names the plot's path: {err}"
    );
    let o = cut(SAMPLE, &["--json", "--plot", s(&target)]);
    assert_exit(&o, 2);
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).expect("the JSON report");
    assert_eq!(report["phases"].as_array().map(Vec::len), Some(9));
    assert!(stderr(&o).contains("a-file"), "{}", stderr(&o));
}

/// Tick labels are plain: the value axis reads `1600`, not `1600.0`, and no tick anywhere ends
/// in `.0`; the session panel's medians carry 4 significant digits.
#[test]
fn tick_labels_are_plain() {
    let dir = TempDir::new("plot-ticks");
    let svg = dir.path("p.svg");
    assert_exit(&cut(SAMPLE, &["--plot", s(&svg)]), 0);
    let text = std::fs::read_to_string(&svg).expect("plot");
    let all: Vec<String> = texts(&text).into_iter().map(|(t, _)| t).collect();
    for want in ["1600", "1400", "0", "100"] {
        assert!(all.iter().any(|t| t == want), "{want:?} in {all:?}");
    }
    let numeric: Vec<&String> = all.iter().filter(|t| t.parse::<f64>().is_ok()).collect();
    assert!(numeric.len() > 20, "{numeric:?}");
    for t in &numeric {
        assert!(!t.ends_with(".0"), "{t:?} in {numeric:?}");
    }
    assert!(
        all.iter().any(|t| t.contains("medians 2.500 s, 1521 mm")),
        "{all:?}"
    );
}

/// The sample with its frames renumbered from `first` (the header's first and last frame),
/// without its Catch events: event times count from the start of the capture, so renumbering
/// moves them to other frames, and the plot marks them where they then fall (issue 23).
fn renumbered(first: u16) -> Vec<u8> {
    let sample = std::fs::read(SAMPLE).expect("sample");
    let f = c3d::C3dFile::parse(&sample).expect("parses");
    let mut edit = c3d::Editor::new(&f);
    edit.replace_event_labels(&["Catch"]).expect("no events");
    let mut bytes = edit.to_vec().expect("written");
    assert!(c3d::C3dFile::parse(&bytes)
        .expect("parses")
        .events()
        .is_empty());
    let frames = {
        let f = c3d::C3dFile::parse(&bytes).expect("parses");
        f.frame_count() as u16
    };
    bytes[6..8].copy_from_slice(&first.to_le_bytes());
    bytes[8..10].copy_from_slice(&(first + frames - 1).to_le_bytes());
    let f = c3d::C3dFile::parse(&bytes).expect("renumbered parses");
    assert_eq!(i64::from(first), f.first_frame());
    bytes
}

/// A file numbered from frame 0 (as OptiTrack writes them) has a time axis from 0 s to its
/// duration, as one numbered from 1 or from 10 does: the three plots are the same SVG.
#[test]
fn a_frame_0_file_has_a_time_axis_from_0_to_its_duration() {
    let dir = TempDir::new("plot-frame0");
    let mut plots = Vec::new();
    for first in [0u16, 1, 10] {
        let folder = dir.path(&format!("from{first}"));
        std::fs::create_dir_all(&folder).expect("folder");
        let input = folder.join("rowing.c3d");
        std::fs::write(&input, renumbered(first)).expect("write");
        let svg = folder.join("p.svg");
        let o = cut(s(&input), &["--plot", s(&svg)]);
        assert_exit(&o, 0);
        plots.push(std::fs::read_to_string(&svg).expect("plot"));
    }
    let bytes = renumbered(0);
    let f = c3d::C3dFile::parse(&bytes).expect("parses");
    let duration = (f.frame_count() - 1) as f64 / f.point_info().rate;
    let ticks = time_ticks(&plots[0]);
    assert!(ticks.len() >= 3, "{ticks:?}");
    assert_eq!(ticks.first(), Some(&0.0), "{ticks:?}");
    let last = *ticks.last().expect("a tick");
    let step = ticks[1] - ticks[0];
    assert!(
        last <= duration && duration - last < step,
        "ticks {ticks:?} for a duration of {duration} s"
    );
    assert_eq!(
        plots[0], plots[1],
        "frame 0 and frame 1 files plot the same"
    );
    assert_eq!(
        plots[0], plots[2],
        "frame 0 and frame 10 files plot the same"
    );
}
