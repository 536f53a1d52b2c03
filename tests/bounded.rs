//! Bounded work on damaged files: sizes that no data backs (analog samples per frame with no
//! channel, billions of frames of zero bytes, thousands of points with no frame) give no rows
//! of nothing, with a warning, so that no command's output grows past the data in the file.

use std::path::Path;

use c3d::write::{to_vec, WriteOptions};
use c3d::{C3d, Processor, Storage};
use serde_json::Value;

use crate::util::{run, TempDir};

fn write(dir: &TempDir, name: &str, m: &C3d) -> std::path::PathBuf {
    let p = dir.path(name);
    let bytes = to_vec(m, &WriteOptions::new(Processor::Intel, Storage::Float32)).expect("writes");
    std::fs::write(&p, bytes).expect("written");
    p
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// One point over 2000 frames, no analog channel, and header word 10 at 32767 (or 65535).
fn no_channels(spf: usize) -> C3d {
    let mut m = C3d::new(100.0);
    let t: Vec<Option<[f32; 3]>> = (0..2000).map(|f| Some([f as f32, 2.0, 3.0])).collect();
    m.add_point("M1", &t);
    m.analog_samples_per_frame = spf;
    m
}

/// The output's lines, and the warnings on stderr.
fn lines_and_warnings(o: &std::process::Output) -> (Vec<String>, String) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8(o.stdout.clone()).expect("utf-8");
    (
        out.lines().map(str::to_string).collect(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn analog_samples_per_frame_without_channels_give_no_rows() {
    let dir = TempDir::new("bounded-spf");
    for spf in [32767, 65535] {
        let f = write(&dir, &format!("spf{spf}.c3d"), &no_channels(spf));
        // The writer writes word 10 = 0 without channels: damage it as the file in the issue is.
        let mut bytes = std::fs::read(&f).expect("read");
        bytes[18..20].copy_from_slice(&(spf as u16).to_le_bytes());
        std::fs::write(&f, bytes).expect("written");
        // The file is 2000 frames of one float point: about 32 KB.
        assert!(std::fs::metadata(&f).expect("meta").len() < 40_000);
        let info: Value =
            serde_json::from_slice(&run(&["info", s(&f), "--json"]).stdout).expect("json");
        assert_eq!(info["analog_channels"], 0);
        assert_eq!(info["analog_samples_per_frame"], spf);
        for json in [false, true] {
            let mut args = vec!["export", s(&f), "--analog"];
            if json {
                args.push("--json");
            }
            let (lines, err) = lines_and_warnings(&run(&args));
            assert_eq!(lines.len(), 1, "{spf} json={json}: {} lines", lines.len());
            assert!(
                err.contains("no analog channels") && err.contains(&spf.to_string()),
                "{err}"
            );
        }
        // The points are still all there.
        let (lines, _) = lines_and_warnings(&run(&["export", s(&f)]));
        assert_eq!(lines.len(), 1 + 2000);
    }
}

#[test]
fn billions_of_empty_frames_are_read_up_to_the_limit() {
    let dir = TempDir::new("bounded-empty");
    let mut m = C3d::new(100.0);
    m.frame_count = 2_000_000_000;
    let f = write(&dir, "empty.c3d", &m);
    assert!(std::fs::metadata(&f).expect("meta").len() <= 2048);
    let o = run(&["info", s(&f), "--json"]);
    let info: Value = serde_json::from_slice(&o.stdout).expect("json");
    let limit = c3d::Limits::default().max_empty_frames;
    assert_eq!(info["frame_count"], limit);
    let warnings = info["warnings"].as_array().expect("warnings");
    assert!(
        warnings.iter().any(|w| w["code"] == "frame-count"
            && w["message"]
                .as_str()
                .is_some_and(|m| m.contains("2000000000"))),
        "{warnings:?}"
    );
    for args in [
        vec!["export", s(&f)],
        vec!["export", s(&f), "--json"],
        vec!["export", s(&f), "--analog"],
        vec!["export", s(&f), "--analog", "--json"],
    ] {
        let (lines, err) = lines_and_warnings(&run(&args));
        assert_eq!(lines.len(), 1, "{args:?}");
        assert!(err.contains("warning: the file has no"), "{args:?}: {err}");
    }
}

#[test]
fn many_points_without_frames_write_only_a_header() {
    let dir = TempDir::new("bounded-points");
    let mut m = C3d::new(100.0);
    for j in 0..10_000 {
        m.add_point(&format!("P{j}"), &[]);
    }
    assert_eq!(m.frame_count, 0);
    let f = write(&dir, "points.c3d", &m);
    let (lines, _) = lines_and_warnings(&run(&["export", s(&f)]));
    assert_eq!(lines.len(), 1);
    let (lines, _) = lines_and_warnings(&run(&["export", s(&f), "--json"]));
    assert_eq!(lines.len(), 1);
    // Nothing to cut: one line naming the file, exit 2.
    let o = run(&["cut", s(&f), "-m", "P1", "-r", "P2", "--no-files"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.lines().count() == 1 && err.contains(s(&f)), "{err}");
}
