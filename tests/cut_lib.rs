//! The `c3d-cut` library gives what the CLI prints: the same report, byte for byte as JSON,
//! and the same phase files; its writer refuses to overwrite before writing anything.

use std::path::Path;

use c3d_cut::{c3d, cut, CutError, CutOptions, FrameWindow, PhaseFileOptions};

use crate::util::{dir_names, run, run_json, TempDir};

const SAMPLE: &str = "samples/rowing.c3d";

/// The report of the library, as the CLI names the file.
fn report(file: &c3d::C3dFile<'_>, options: &CutOptions) -> c3d_cut::CutReport {
    let mut report = cut(file, options).expect("the sample cuts");
    report.file = SAMPLE.to_string();
    report
}

#[test]
fn the_library_report_is_the_cli_json_byte_for_byte() {
    let data = c3d::FileData::open(SAMPLE).expect("sample");
    let file = data.parse().expect("parses");
    let report = report(&file, &CutOptions::between("LFIN", "ERGO"));
    let json = serde_json::to_string_pretty(&report).expect("serialises") + "\n";
    let cli = run(&[
        "cut",
        SAMPLE,
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--no-files",
        "--json",
    ]);
    assert!(cli.status.success());
    assert_eq!(json, String::from_utf8(cli.stdout).expect("utf-8"));
    assert_eq!(report.phases.len(), 9);
    let comparison = report.comparison.as_ref().expect("compared");
    assert_eq!(comparison.phases.len(), 9);
    assert!(comparison.phases.iter().all(|p| p.curve.len() == 101));
}

#[test]
fn a_window_gives_the_cli_phases_and_the_same_phase_files() {
    let dir = TempDir::new("cut-lib-window");
    let (ours, theirs) = (dir.path("lib"), dir.path("cli"));
    let data = c3d::FileData::open(SAMPLE).expect("sample");
    let file = data.parse().expect("parses");
    let options = CutOptions {
        frames: Some(FrameWindow {
            first: Some(300),
            last: Some(1500),
        }),
        ..CutOptions::between("LFIN", "ERGO")
    };
    let mut report = report(&file, &options);
    report
        .write_phases(&file, &ours, &PhaseFileOptions::named("rowing"))
        .expect("written");
    let cli = run_json(&[
        "cut",
        SAMPLE,
        "-m",
        "LFIN",
        "-r",
        "ERGO",
        "--frames",
        "300..1500",
        "-o",
        theirs.to_str().expect("utf-8"),
        "--json",
    ]);
    let ours_json = serde_json::to_string(&report).expect("serialises");
    let ours_json = ours_json.replace(ours.to_str().expect("utf-8"), "DIR");
    let theirs_json = cli
        .to_string()
        .replace(theirs.to_str().expect("utf-8"), "DIR");
    assert_eq!(
        serde_json::from_str::<serde_json::Value>(&ours_json).expect("json"),
        serde_json::from_str::<serde_json::Value>(&theirs_json).expect("json")
    );
    assert_eq!(report.window, Some([300, 1500]));
    assert!(!report.phases.is_empty());
    for p in &report.phases {
        let name = Path::new(p.file.as_deref().expect("written"))
            .file_name()
            .expect("a name")
            .to_owned();
        let a = std::fs::read(ours.join(&name)).expect("ours");
        let b = std::fs::read(theirs.join(&name)).expect("theirs");
        assert!(a == b, "{name:?} differs");
        let phase = c3d::C3dFile::parse(&a).expect("a phase file parses");
        assert_eq!(phase.first_frame(), p.start_frame);
        assert_eq!(phase.frame_count(), p.frames);
    }
}

#[test]
fn an_existing_phase_file_stops_the_writer_before_it_writes_any() {
    let dir = TempDir::new("cut-lib-exists");
    let out = dir.path("phases");
    std::fs::create_dir_all(&out).expect("dir");
    std::fs::write(out.join("rowing_phase03.c3d"), b"keep").expect("existing");
    let data = c3d::FileData::open(SAMPLE).expect("sample");
    let file = data.parse().expect("parses");
    let mut report = report(&file, &CutOptions::between("LFIN", "ERGO"));
    let e = report
        .write_phases(&file, &out, &PhaseFileOptions::named("rowing"))
        .expect_err("refused");
    assert!(matches!(&e, CutError::Exists { path } if path.ends_with("rowing_phase03.c3d")));
    assert!(e.names_path());
    assert!(e
        .to_string()
        .ends_with("already exists (use --force to overwrite)"));
    let left: Vec<_> = std::fs::read_dir(&out).expect("read").collect();
    assert_eq!(left.len(), 1, "nothing else was written");
    assert_eq!(
        std::fs::read(out.join("rowing_phase03.c3d")).expect("kept"),
        b"keep"
    );
    assert!(report.phases.iter().all(|p| p.file.is_none()));
    // With force, every phase is written; skipping the flagged ones leaves them out.
    let how = PhaseFileOptions {
        force: true,
        skip_flagged: true,
        ..PhaseFileOptions::named("rowing")
    };
    report.write_phases(&file, &out, &how).expect("written");
    for p in &report.phases {
        assert_eq!(p.file.is_some(), p.flags.is_empty(), "phase {}", p.phase);
    }
    assert_eq!(report.totals.flagged, 1);
    assert_eq!(report.out_dir.as_deref(), out.to_str());
}

#[test]
fn option_errors_name_the_options_and_the_closest_labels() {
    let data = c3d::FileData::open(SAMPLE).expect("sample");
    let file = data.parse().expect("parses");
    let e = cut(&file, &CutOptions::between("LFIM", "ERGO")).expect_err("no LFIM");
    let CutError::UnknownName(u) = &e else {
        panic!("{e:?}")
    };
    assert_eq!(u.closest, ["LFIN"]);
    assert!(e
        .to_string()
        .starts_with("no moving marker \"LFIM\"; closest: LFIN (of "));
    let options = CutOptions {
        marker: Some("LFIN".into()),
        ..CutOptions::default()
    };
    let e = cut(&file, &options).expect_err("no reference");
    assert_eq!(e.to_string(), "--signal distance needs --reference");
}

#[test]
fn a_cut_into_a_new_folder_renames_it_into_place_once_and_leaves_no_temp_folder() {
    let dir = TempDir::new("cut-lib-new-folder");
    let data = c3d::FileData::open(SAMPLE).expect("sample");
    let file = data.parse().expect("parses");
    let mut report = report(&file, &CutOptions::between("LFIN", "ERGO"));
    // A folder two levels down that does not exist; with and without force alike.
    for (name, force) in [("a/phases", false), ("b/phases", true)] {
        let out = dir.path(name);
        let how = PhaseFileOptions {
            force,
            ..PhaseFileOptions::named("rowing")
        };
        report.write_phases(&file, &out, &how).expect("written");
        let parent = out.parent().expect("a parent");
        assert_eq!(
            dir_names(parent),
            ["phases"],
            "{name}: no hidden folder left"
        );
        let want: Vec<String> = (1..=9).map(|k| format!("rowing_phase{k:02}.c3d")).collect();
        assert_eq!(dir_names(&out), want, "{name}");
        for p in &report.phases {
            let path = p.file.as_deref().expect("written");
            assert!(Path::new(path).starts_with(&out), "{path}");
            let bytes = std::fs::read(path).expect("the phase file");
            let phase = c3d::C3dFile::parse(&bytes).expect("parses");
            assert_eq!(
                (phase.first_frame(), phase.frame_count()),
                (p.start_frame, p.frames)
            );
        }
    }
}

/// Into a folder that exists, the files are written one by one into it: the folder itself
/// (its inode) stays, and so does what else it holds.
#[cfg(unix)]
#[test]
fn a_cut_into_an_existing_folder_writes_file_by_file() {
    use std::os::unix::fs::MetadataExt;
    let dir = TempDir::new("cut-lib-existing-folder");
    let out = dir.path("phases");
    std::fs::create_dir_all(&out).expect("dir");
    std::fs::write(out.join("notes.txt"), b"mine").expect("a file of the user's");
    let inode = std::fs::metadata(&out).expect("stat").ino();
    let data = c3d::FileData::open(SAMPLE).expect("sample");
    let file = data.parse().expect("parses");
    let mut report = report(&file, &CutOptions::between("LFIN", "ERGO"));
    report
        .write_phases(&file, &out, &PhaseFileOptions::named("rowing"))
        .expect("written");
    assert_eq!(std::fs::metadata(&out).expect("stat").ino(), inode);
    let names = dir_names(&out);
    assert_eq!(names.len(), 10, "{names:?}");
    assert!(names.iter().all(|n| !n.starts_with('.')), "{names:?}");
    assert_eq!(std::fs::read(out.join("notes.txt")).expect("kept"), b"mine");
    assert_eq!(dir_names(&dir.0), ["phases"]);
}

/// A crashed cut's hidden folder (`.<name>.<pid>.tmp/`) holds `.c3d` files: a batch over the
/// folder does not take them for inputs.
#[test]
fn a_batch_search_skips_dot_folders() {
    let dir = TempDir::new("cut-lib-dot-folders");
    std::fs::copy(SAMPLE, dir.path("rowing.c3d")).expect("copy");
    let hidden = dir.path(".rowing_phases.4242.tmp");
    std::fs::create_dir_all(&hidden).expect("hidden folder");
    std::fs::copy(SAMPLE, hidden.join("rowing_phase01.c3d")).expect("copy");
    std::fs::create_dir_all(dir.path("day2")).expect("a subfolder");
    std::fs::copy(SAMPLE, dir.path("day2/rowing.c3d")).expect("copy");
    let found = c3d_cut::files::inputs(std::slice::from_ref(&dir.0)).expect("searched");
    assert_eq!(
        found,
        [dir.path("day2/rowing.c3d"), dir.path("rowing.c3d")],
        "the hidden folder's file is left out"
    );
}

/// The sample's strokes, cut at its own Catch events (context General), in a few lines.
#[test]
fn a_cut_at_events_with_a_context() {
    let data = c3d::FileData::open(SAMPLE).expect("sample");
    let file = data.parse().expect("parses");
    let report = cut(&file, &CutOptions::at_events("Catch").context("General")).expect("cuts");
    let used = report.at_events.as_ref().expect("at events");
    assert_eq!(
        (used.label.as_str(), used.context.as_deref()),
        ("Catch", Some("General"))
    );
    assert_eq!(report.method, "events");
    assert_eq!(report.phases.len() + 1, used.frames.len());
    assert!(!report.phases.is_empty());
    assert!(report.phases.iter().all(|p| p.max.is_none()), "no signal");
    // With a marker, the same phases get the signal's statistics.
    let with_signal = CutOptions {
        marker: Some("LFIN".into()),
        reference: Some("ERGO".into()),
        ..CutOptions::at_events("Catch").context("General")
    };
    let stats = cut(&file, &with_signal).expect("cuts");
    assert_eq!(stats.phases.len(), report.phases.len());
    assert!(stats.phases.iter().all(|p| p.max.is_some()));
}

#[test]
fn a_default_cut_is_an_error_that_names_between_and_at_events() {
    let data = c3d::FileData::open(SAMPLE).expect("sample");
    let file = data.parse().expect("parses");
    let e = cut(&file, &CutOptions::default()).expect_err("nothing to cut");
    assert!(matches!(e, CutError::NothingToCut), "{e:?}");
    let text = e.to_string();
    assert!(
        text.contains("CutOptions::between") && text.contains("CutOptions::at_events"),
        "{text}"
    );
    // The command line says it in its own words.
    let o = run(&["cut", SAMPLE, "--no-files"]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("--marker") && stderr.contains("--at-events"),
        "{stderr}"
    );
}

#[test]
fn a_swapped_pair_of_letters_gets_the_label() {
    let data = c3d::FileData::open(SAMPLE).expect("sample");
    let file = data.parse().expect("parses");
    let e = cut(&file, &CutOptions::between("LFNI", "ERGO")).expect_err("no LFNI");
    assert!(
        e.to_string()
            .starts_with("no moving marker \"LFNI\"; closest: LFIN (of "),
        "{e}"
    );
}

/// A label the file holds twice: the name is ambiguous, the error lists the positions, and
/// an occurrence index picks one; a made-up subject prefix is an unknown name.
#[test]
fn a_label_held_twice_is_ambiguous_until_an_occurrence_picks_one() {
    use c3d_cut::lookup::{self, NameKind};
    let mut m = c3d::C3d::new(100.0);
    for (label, x) in [("LFIN", 1.0), ("ERGO", 2.0), ("LFIN", 3.0)] {
        m.add_point(label, &[Some([x, 0.0, 0.0]); 3]);
    }
    let options = c3d::WriteOptions::new(c3d::Processor::Intel, c3d::Storage::Float32);
    let bytes = c3d::write::to_vec(&m, &options).expect("writes");
    let file = c3d::C3dFile::parse(&bytes).expect("parses");
    let e = lookup::marker(&file, "lfin", NameKind::Marker).expect_err("twice");
    let CutError::Ambiguous(a) = &e else {
        panic!("{e:?}")
    };
    assert_eq!(
        a.matches,
        [(0, "LFIN".to_string()), (2, "LFIN".to_string())]
    );
    assert_eq!(
        e.to_string(),
        "marker \"lfin\" is ambiguous: it matches LFIN (position 0), LFIN (position 2)"
    );
    assert_eq!(
        lookup::marker_occurrence(&file, "LFIN", NameKind::Marker, 0).ok(),
        Some(0)
    );
    assert_eq!(
        lookup::marker_occurrence(&file, "LFIN", NameKind::Marker, 1).ok(),
        Some(2)
    );
    assert_eq!(
        lookup::marker_occurrence(&file, "ERGO", NameKind::Marker, 0).ok(),
        Some(1)
    );
    let past = lookup::marker_occurrence(&file, "LFIN", NameKind::Marker, 2).expect_err("past");
    assert_eq!(
        past.to_string(),
        "marker \"LFIN\" has no occurrence 2 (from 0): it matches 2 labels: LFIN (position 0), \
         LFIN (position 2)"
    );
    // The cut refuses the name too, and the CLI says the same.
    let e = cut(&file, &CutOptions::between("LFIN", "ERGO")).expect_err("ambiguous");
    assert!(
        e.to_string()
            .contains("LFIN (position 0), LFIN (position 2)"),
        "{e}"
    );
    let dir = TempDir::new("cut-lib-twice");
    let path = dir.path("twice.c3d");
    std::fs::write(&path, &bytes).expect("write");
    let path = path.to_str().expect("utf-8");
    for args in [
        &["cut", path, "-m", "LFIN", "-r", "ERGO", "--no-files"][..],
        &["export", path, "--markers", "LFIN"][..],
    ] {
        let o = run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(
            stderr.contains("LFIN (position 0), LFIN (position 2)"),
            "{stderr}"
        );
    }
    let e = lookup::marker(&file, "Zed:ERGO", NameKind::Marker).expect_err("made up");
    assert!(
        matches!(&e, CutError::UnknownName(u) if u.closest == ["ERGO"]),
        "{e:?}"
    );
}

/// The report starts its warnings with the file's read warnings: a truncated copy of the
/// sample (its first 3000 bytes, 28 frames) names the truncation; no phase, and a duration
/// of +0.
#[test]
fn the_report_of_a_truncated_file_names_the_truncation() {
    let bytes = std::fs::read(SAMPLE).expect("sample");
    let file = c3d::C3dFile::parse(&bytes[..3000]).expect("parses, with a warning");
    assert_eq!(file.frame_count(), 28);
    let report = cut(&file, &CutOptions::between("LFIN", "ERGO")).expect("a report");
    assert!(report.phases.is_empty());
    assert_eq!(report.file_warnings, 1);
    let first = report.warnings.first().expect("a warning");
    assert_eq!(first.code, "frame-count");
    assert_eq!(first.offset, Some(1536));
    assert!(
        first.message.starts_with("the file is truncated"),
        "{}",
        first.message
    );
    assert!(report
        .cut_warnings()
        .iter()
        .all(|w| w.code != "frame-count"));
    assert!(
        !report.cut_warnings().is_empty(),
        "the detector says why no phase"
    );
    assert!(report.totals.duration_s == 0.0 && report.totals.duration_s.is_sign_positive());
    let json = serde_json::to_string(&report).expect("serialises");
    assert!(json.contains("\"duration_s\":0.0"), "{json}");
}
