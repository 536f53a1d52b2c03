//! The `c3d-cut` library gives what the CLI prints: the same report, byte for byte as JSON,
//! and the same phase files; its writer refuses to overwrite before writing anything.

use std::path::Path;

use c3d_cut::{c3d, cut, CutError, CutOptions, FrameWindow, PhaseFiles};

use crate::util::{run, run_json, TempDir};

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
        .write_phases(&file, &ours, &PhaseFiles::named("rowing"))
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
        .write_phases(&file, &out, &PhaseFiles::named("rowing"))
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
    let how = PhaseFiles {
        force: true,
        skip_flagged: true,
        ..PhaseFiles::named("rowing")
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
