//! The shared corpus of real files: every file is read (or refused with a located error), and
//! what `info` and `export` print agrees with the reference readers ezc3d and py-c3d, except
//! where a reference reader is known to be wrong; each such case says what the C3D
//! specification requires and checks that instead.

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::Value;

use crate::util::{close, corpus_files, reference, run};

/// Whether a file could be read and why not.
#[test]
fn every_corpus_file_is_read_or_refused_with_a_located_error() {
    crate::util::require_corpus!();
    let files = corpus_files();
    assert!(files.len() >= 60, "corpus has {} files", files.len());
    let mut read = 0;
    let mut refused = Vec::new();
    for path in &files {
        let data = c3d::FileData::open(path).expect("corpus file opens");
        match data.parse() {
            Ok(f) => {
                read += 1;
                // Every frame decodes without panicking, and the count matches the layout.
                assert_eq!(f.frames().count(), f.frame_count());
            }
            Err(e) => {
                let msg = e.to_string();
                assert!(
                    msg.contains(&*path.to_string_lossy()) && msg.contains("at byte"),
                    "refusal must name the file and the byte offset: {msg}"
                );
                refused.push(msg);
            }
        }
    }
    assert!(
        read >= 58,
        "only {read} of {} read; refused: {refused:#?}",
        files.len()
    );
}

/// What our CLI says about one file, gathered once.
struct Ours {
    info: Value,
    /// Per frame index: per point, `None` when invalid.
    points: Vec<Vec<Option<[f64; 3]>>>,
    residuals: Vec<Vec<Option<f64>>>,
    /// `None` where the point is invalid (export leaves its camera cell empty).
    cameras: Vec<Vec<Option<u8>>>,
    /// Per frame index: per sample, per channel.
    analog: Vec<Vec<Vec<f64>>>,
}

fn cell(s: &str) -> Option<f64> {
    if s.is_empty() {
        None
    } else {
        Some(s.parse().expect("a number"))
    }
}

fn ours(path: &Path) -> Option<Ours> {
    let p = path.to_str().expect("utf-8 path");
    let out = run(&["info", p, "--json"]);
    if !out.status.success() {
        return None;
    }
    let info: Value = serde_json::from_slice(&out.stdout).expect("info --json parses");
    let n_points = info["point_count"].as_u64().expect("point_count") as usize;
    let out = run(&["export", p, "--residuals"]);
    assert!(
        out.status.success(),
        "export {p} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut rdr = csv::Reader::from_reader(&out.stdout[..]);
    let header = rdr.headers().expect("header row").clone();
    assert_eq!(header.len(), 2 + 5 * n_points, "{p}: export columns");
    let (mut points, mut residuals, mut cameras) = (Vec::new(), Vec::new(), Vec::new());
    for rec in rdr.records() {
        let rec = rec.expect("csv row");
        let mut fp = Vec::with_capacity(n_points);
        let mut fr = Vec::with_capacity(n_points);
        let mut fc = Vec::with_capacity(n_points);
        for j in 0..n_points {
            let b = 2 + 5 * j;
            let xyz = [cell(&rec[b]), cell(&rec[b + 1]), cell(&rec[b + 2])];
            fp.push(match xyz {
                [Some(x), Some(y), Some(z)] => Some([x, y, z]),
                _ => None,
            });
            fr.push(cell(&rec[b + 3]));
            fc.push(match &rec[b + 4] {
                "" => {
                    assert!(
                        fp.last().is_some_and(Option::is_none),
                        "{p}: an empty camera cell on a valid point"
                    );
                    None
                }
                c => Some(c.parse().expect("camera mask")),
            });
        }
        points.push(fp);
        residuals.push(fr);
        cameras.push(fc);
    }
    let channels = info["analog_channels"].as_u64().expect("channels") as usize;
    let mut analog: Vec<Vec<Vec<f64>>> = Vec::new();
    if channels > 0 {
        let out = run(&["export", p, "--analog"]);
        assert!(out.status.success());
        let mut rdr = csv::Reader::from_reader(&out.stdout[..]);
        let first = info["first_frame"].as_u64().expect("first frame");
        for rec in rdr.records() {
            let rec = rec.expect("csv row");
            let frame: u64 = rec[0].parse().expect("frame");
            let idx = (frame - first) as usize;
            if analog.len() <= idx {
                analog.resize(idx + 1, Vec::new());
            }
            analog[idx].push(
                (3..3 + channels)
                    .map(|c| rec[c].parse().expect("value"))
                    .collect(),
            );
        }
    }
    Some(Ours {
        info,
        points,
        residuals,
        cameras,
        analog,
    })
}

/// A difference between our output and one reference reader.
#[derive(Debug)]
struct Mismatch {
    reader: &'static str,
    field: &'static str,
    detail: String,
}

fn compare(ours: &Ours, reader: &'static str, r: &Value) -> Vec<Mismatch> {
    let mut out = Vec::new();
    let mut push = |field: &'static str, detail: String| {
        out.push(Mismatch {
            reader,
            field,
            detail,
        })
    };
    for key in [
        "first_frame",
        "frame_count",
        "point_count",
        "analog_channels",
        "analog_samples_per_frame",
    ] {
        if ours.info[key].as_u64() != r[key].as_u64() {
            push(
                key_static(key),
                format!("ours {} theirs {}", ours.info[key], r[key]),
            );
        }
    }
    for key in ["point_rate", "analog_rate"] {
        let (a, b) = (
            ours.info[key].as_f64().unwrap_or(f64::NAN),
            r[key].as_f64().unwrap_or(f64::NAN),
        );
        if !close(a, b) {
            push(key_static(key), format!("ours {a} theirs {b}"));
        }
    }
    for key in ["point_labels", "analog_labels"] {
        let trim = |v: &Value| -> Vec<String> {
            v.as_array()
                .map(|a| {
                    a.iter()
                        .map(|s| s.as_str().unwrap_or("").trim_end().to_string())
                        .collect()
                })
                .unwrap_or_default()
        };
        let (a, b) = (trim(&ours.info[key]), trim(&r[key]));
        if a != b {
            push(key_static(key), format!("ours {a:?}\n theirs {b:?}"));
        }
    }
    // Sampled frames: validity in the same places, coordinates within 1e-3 relative.
    if let Some(at) = r["points_at"].as_object() {
        for (idx, xyz) in at {
            let i: usize = idx.parse().expect("frame index");
            let Some(frame) = ours.points.get(i) else {
                push("points", format!("frame index {i} missing"));
                continue;
            };
            for (j, p) in frame.iter().enumerate() {
                let theirs: Option<[f64; 3]> = (0..3)
                    .map(|k| xyz[k][j].as_f64())
                    .collect::<Option<Vec<f64>>>()
                    .map(|v| [v[0], v[1], v[2]]);
                match (p, theirs) {
                    (Some(a), Some(b)) if (0..3).all(|k| close(a[k], b[k])) => {}
                    (None, None) => {}
                    (a, b) => push(
                        "points",
                        format!("frame index {i} point {j}: ours {a:?} theirs {b:?}"),
                    ),
                }
            }
        }
    }
    if let Some(valid) = r["point_valid_frames"].as_array() {
        for (j, v) in valid.iter().enumerate() {
            let n = ours
                .points
                .iter()
                .filter(|f| f.get(j).is_some_and(Option::is_some))
                .count();
            if Some(n as u64) != v.as_u64() {
                push(
                    "point_valid_frames",
                    format!("point {j}: ours {n} theirs {v}"),
                );
            }
        }
    }
    if let Some(means) = r["point_means"].as_array() {
        for k in 0..3 {
            for (j, m) in means[k].as_array().into_iter().flatten().enumerate() {
                let Some(m) = m.as_f64() else { continue };
                let vals: Vec<f64> = ours
                    .points
                    .iter()
                    .filter_map(|f| f.get(j).copied().flatten())
                    .map(|p| p[k])
                    .collect();
                let mean = vals.iter().sum::<f64>() / vals.len() as f64;
                if !close(mean, m) {
                    push(
                        "point_means",
                        format!("point {j} axis {k}: ours {mean} theirs {m}"),
                    );
                }
            }
        }
    }
    if let Some(at) = r["residuals_at"].as_object() {
        for (idx, res) in at {
            let i: usize = idx.parse().expect("frame index");
            for (j, v) in res.as_array().into_iter().flatten().enumerate() {
                let theirs = v.as_f64().unwrap_or(f64::NAN);
                let mine = ours
                    .residuals
                    .get(i)
                    .and_then(|f| f.get(j).copied())
                    .flatten()
                    .unwrap_or(-1.0);
                if !close(mine, theirs) {
                    push(
                        "residuals",
                        format!("frame index {i} point {j}: ours {mine} theirs {theirs}"),
                    );
                }
            }
        }
    }
    if let Some(at) = r["cameras_at"].as_object() {
        for (idx, cams) in at {
            let i: usize = idx.parse().expect("frame index");
            for (j, v) in cams.as_array().into_iter().flatten().enumerate() {
                let Some(mine) = ours.cameras.get(i).and_then(|f| f.get(j).copied()) else {
                    push(
                        "cameras",
                        format!("frame index {i} point {j}: not exported"),
                    );
                    continue;
                };
                // An invalid point's mask is not exported (the byte means nothing there).
                let Some(mine) = mine else { continue };
                if Some(u64::from(mine)) != v.as_u64() {
                    push(
                        "cameras",
                        format!("frame index {i} point {j}: ours {mine:?} theirs {v}"),
                    );
                }
            }
        }
    }
    if let Some(at) = r["analogs_at"].as_object() {
        for (idx, vals) in at {
            let i: usize = idx.parse().expect("frame index");
            for (c, v) in vals.as_array().into_iter().flatten().enumerate() {
                let Some(theirs) = v.as_f64() else { continue };
                let mine = ours
                    .analog
                    .get(i)
                    .and_then(|f| f.first())
                    .and_then(|s| s.get(c))
                    .copied();
                if !mine.is_some_and(|m| close(m, theirs)) {
                    push(
                        "analog",
                        format!("frame index {i} channel {c}: ours {mine:?} theirs {theirs}"),
                    );
                }
            }
        }
    }
    if let Some(means) = r["analog_means"].as_array() {
        for (c, m) in means.iter().enumerate() {
            let Some(m) = m.as_f64() else { continue };
            let vals: Vec<f64> = ours
                .analog
                .iter()
                .flatten()
                .filter_map(|s| s.get(c).copied())
                .collect();
            let mean = vals.iter().sum::<f64>() / vals.len().max(1) as f64;
            if !close(mean, m) {
                push(
                    "analog",
                    format!("channel {c} mean: ours {mean} theirs {m}"),
                );
            }
        }
    }
    out
}

fn key_static(k: &str) -> &'static str {
    match k {
        "first_frame" => "first_frame",
        "frame_count" => "frame_count",
        "point_count" => "point_count",
        "analog_channels" => "analog_channels",
        "analog_samples_per_frame" => "analog_samples_per_frame",
        "point_rate" => "point_rate",
        "analog_rate" => "analog_rate",
        "point_labels" => "point_labels",
        "analog_labels" => "analog_labels",
        _ => "other",
    }
}

/// Why a reference reader's value may differ from ours: a fault of that reader, named in the
/// corpus README or found here, with what the C3D specification says. Each excuse holds only when
/// its condition is checked: usually that the other reader, which follows the specification on
/// that point, agrees with us.
fn excuse(
    file: &str,
    m: &Mismatch,
    ours: &Ours,
    agrees_elsewhere: &dyn Fn(&str) -> bool,
) -> Option<&'static str> {
    let f = m.field;
    let path = crate::util::corpus_file(file);
    let data = std::fs::read(&path).expect("corpus file");
    let parsed = c3d::C3dFile::parse(&data).expect("parses");
    let header = parsed.header();
    match (m.reader, file) {
        ("ezc3d", _)
            if f == "analog"
                && (parsed.analog_info().unsigned
                    || parsed.analog_info().offsets.iter().any(|&o| o < 0.0))
                && agrees_elsewhere("analog") =>
        {
            // Spec (ANALOG:FORMAT, ANALOG:OFFSET): value = (raw − OFFSET) × SCALE × GEN_SCALE,
            // OFFSET signed unless FORMAT is UNSIGNED, then samples and offsets are 0–65535.
            // ezc3d takes |OFFSET| and ignores UNSIGNED; py-c3d follows the spec and agrees.
            Some("ezc3d takes |ANALOG:OFFSET| and ignores FORMAT UNSIGNED")
        }
        ("ezc3d", "c3dorg-s20-phasespace_sample.c3d") => {
            // No parameter records at all: the header alone describes the data (word 2 points,
            // words 4–5 frames, words 11–12 rate). ezc3d reads nothing without parameters.
            assert_eq!(
                ours.info["point_count"].as_u64(),
                Some(u64::from(header.point_count))
            );
            assert_eq!(
                ours.info["frame_count"].as_u64(),
                Some(u64::from(header.last_frame - header.first_frame + 1))
            );
            assert_eq!(
                ours.info["point_rate"].as_f64(),
                Some(f64::from(header.frame_rate))
            );
            Some("ezc3d reads no data from a file without parameters; the header describes it")
        }
        ("ezc3d", "c3dorg-s28-dynamic.C3D") if agrees_elsewhere(f) => {
            // The header's word 3 says 6 analog words per frame, and ANALOG:USED is 6. ezc3d
            // reports no analog channels and so reads each frame at a stride without them,
            // giving shifted coordinates; py-c3d reads the layout the header sets, as we do.
            assert_eq!(header.analog_per_frame, 6);
            Some("ezc3d drops the analog channels and misreads the frame stride")
        }
        ("pyc3d", "c3dorg-s30-admarche2.c3d")
            if matches!(
                f,
                "points" | "point_valid_frames" | "residuals" | "cameras" | "point_means"
            ) && (f == "residuals" || f == "cameras" || agrees_elsewhere(f)) =>
        {
            // Biogesta stores the fourth word as the int16 word 0x7F00 twice (bytes 00 7F 00 7F),
            // not as a float; as a float that is 1.7e38. The specification's fourth float must
            // convert to a signed 16-bit integer, which this cannot; py-c3d's conversion then
            // marks every point invalid. The stored word says cameras 1–7, residual 0, valid;
            // ezc3d also keeps the points valid.
            assert!(parsed
                .warnings()
                .iter()
                .any(|w| w.code == c3d::WarningCode::PointWord));
            let p = parsed
                .frame(0)
                .and_then(|fr| fr.point(3))
                .expect("point 3 of frame 0");
            assert_eq!((p.is_valid(), p.cameras, p.residual), (true, 0x7f, 0.0));
            Some("py-c3d cannot convert Biogesta's int16-in-float fourth word")
        }
        ("pyc3d", _)
            if matches!(f, "analog_labels" | "analog")
                && beyond_declared_blocks(&parsed, "ANALOG", "LABELS")
                && beyond_declared_blocks(&parsed, "ANALOG", "GEN_SCALE") =>
        {
            // The section's byte 2 declares how many 512-byte blocks it has; the records go on
            // past them (c3dorg-s13-Dance). The spec's chain of records is what defines the
            // section (each record's "next" pointer), and a record past the declared blocks is
            // still a record (ezc3d refuses this file for its float ANALOG:OFFSET, so there is
            // no second opinion). py-c3d stops at the declared blocks and so misses
            // ANALOG:LABELS (no labels) and ANALOG:GEN_SCALE, which is −1 here, so its values
            // have the opposite sign: checked below, value by value, and the labels are empty.
            let gen = parsed
                .parameters()
                .get("ANALOG", "GEN_SCALE")
                .and_then(|p| p.first_number());
            assert_eq!(gen, Some(-1.0));
            if f == "analog" {
                let opposite = m.detail.split_once("ours ").and_then(|(_, rest)| {
                    let (a, b) = rest.split_once(" theirs ")?;
                    let a = a.trim_start_matches("Some(").trim_end_matches(')');
                    Some((a.parse::<f64>().ok()?, b.parse::<f64>().ok()?))
                });
                let (a, b) = opposite.expect("a numeric analog mismatch");
                assert!(close(a, -b), "{}: not of opposite sign", m.detail);
            } else {
                assert!(m.detail.ends_with("theirs []"), "{}", m.detail);
            }
            Some("py-c3d stops at the declared parameter blocks and misses ANALOG:LABELS / GEN_SCALE")
        }
        ("pyc3d", "c3dorg-s20-phasespace_sample.c3d") if f == "point_labels" => {
            // No parameter records at all, so no POINT:LABELS: py-c3d gives an empty list, we
            // number the points as the header describes them (word 2 points). Both are fair
            // readings; the spec has no labels to give.
            assert_eq!(parsed.parameters().parameters().count(), 0);
            assert_eq!(
                ours.info["point_labels"].as_array().map(Vec::len),
                Some(usize::from(header.point_count))
            );
            Some("py-c3d gives no labels for a file without parameters; we number them")
        }
        ("ezc3d", "ezc3d-Kistler.c3d") => {
            // No 3-D points: ezc3d counts analog samples as frames (39690 = 3969 × 10) and
            // reports rates of 0. The header's words 4–5 say frames 1..3969 and word 10 says 10
            // samples per frame; the values themselves are checked sample by sample in
            // `kistler_analog_matches_ezc3d_sample_by_sample`.
            assert_eq!((header.first_frame, header.last_frame), (1, 3969));
            Some("ezc3d counts analog samples as frames when a file has no points")
        }
        _ => None,
    }
}

/// Whether the record `group:name` starts past the blocks that the parameter section's byte 2
/// declares.
fn beyond_declared_blocks(parsed: &c3d::C3dFile<'_>, group: &str, name: &str) -> bool {
    let params = parsed.parameters();
    let declared_end = params.offset + usize::from(params.block_count()) * 512;
    params
        .get(group, name)
        .is_some_and(|p| p.span.start >= declared_end)
}

#[test]
fn info_and_export_agree_with_reference_readers() {
    crate::util::require_corpus!();
    let mut unexplained = String::new();
    let mut excused = 0;
    for path in corpus_files() {
        let name = path
            .file_name()
            .expect("name")
            .to_string_lossy()
            .into_owned();
        let refs = reference(&path);
        let Some(ours) = ours(&path) else {
            unexplained.push_str(&format!("{name}: c3dcut info failed\n"));
            continue;
        };
        let mut by_reader: BTreeMap<&str, Vec<Mismatch>> = BTreeMap::new();
        let mut compared = Vec::new();
        for reader in ["ezc3d", "pyc3d"] {
            let r = &refs[reader];
            if r.get("error").is_some() || r.is_null() {
                continue;
            }
            compared.push(reader);
            by_reader.insert(reader, compare(&ours, reader, r));
        }
        for (reader, ms) in &by_reader {
            for m in ms {
                let other = if *reader == "ezc3d" { "pyc3d" } else { "ezc3d" };
                let agrees_elsewhere = |field: &str| {
                    compared.contains(&other)
                        && by_reader
                            .get(other)
                            .is_some_and(|v| v.iter().all(|o| o.field != field))
                };
                match excuse(&name, m, &ours, &agrees_elsewhere) {
                    Some(_) => excused += 1,
                    None => unexplained
                        .push_str(&format!("{name} {} {}: {}\n", m.reader, m.field, m.detail)),
                }
            }
        }
    }
    assert!(
        unexplained.is_empty(),
        "unexplained mismatches:\n{unexplained}"
    );
    assert!(
        excused > 0,
        "the known reference faults were expected to show"
    );
}

/// ezc3d numbers the samples of a point-less file as frames; mapped back to frame and sample,
/// its analog values must equal ours.
#[test]
fn kistler_analog_matches_ezc3d_sample_by_sample() {
    crate::util::require_corpus!();
    let path = crate::util::corpus_file("ezc3d-Kistler.c3d");
    let refs = reference(&path);
    let data = std::fs::read(&path).expect("file");
    let f = c3d::C3dFile::parse(&data).expect("parses");
    let spf = f.analog_info().samples_per_frame;
    assert_eq!(spf, 10);
    let at = refs["ezc3d"]["analogs_at"].as_object().expect("analogs_at");
    assert!(!at.is_empty());
    for (idx, vals) in at {
        let i: usize = idx.parse().expect("index");
        let frame = f.frame(i / spf).expect("frame in range");
        for (c, v) in vals.as_array().expect("values").iter().enumerate() {
            let theirs = v.as_f64().expect("number");
            let mine = frame.analog(i % spf, c).expect("sample");
            assert!(
                close(mine, theirs),
                "sample {i} channel {c}: {mine} vs {theirs}"
            );
        }
    }
}
