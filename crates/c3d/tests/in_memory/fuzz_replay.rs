//! Replays every committed fuzz input through the fuzz targets' properties, on stable and
//! without libFuzzer: `fuzz/src/lib.rs` (one function per target) is compiled in here.
//!
//! Inputs live in `tests/data/fuzz/`: `seeds/*.c3d` are small files from our writer, which
//! every property must check in full; `seeds/crop/*.bin` are the same with a crop range
//! selector in front; `regressions/<target>/*` are minimised inputs the fuzzer found, which
//! must never fail any target again. Those run in child processes under a memory cap and a
//! timeout, since an input that once asked for terabytes aborts a process instead of
//! panicking; one test run names every input that fails.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use c3d::write::{to_vec, WriteOptions};
use c3d::{C3d, C3dFile, Point, Processor, Storage};

#[path = "../../../../fuzz/src/lib.rs"]
mod targets;

use targets::{Outcome, CROP_SELECTOR_LEN};

fn data_dir() -> PathBuf {
    // The inputs stay at the workspace's root, where the fuzzers write them (`fuzz/`).
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/fuzz")
}

/// Every file below `dir`, sorted; README files are documentation, not inputs.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return out;
    };
    for e in entries {
        let path = e.expect("directory entry").path();
        if path.is_dir() {
            out.extend(files_under(&path));
        } else if !path
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("README"))
        {
            out.push(path);
        }
    }
    out.sort();
    out
}

/// The plain seed files (`seeds/*.c3d`).
fn seeds() -> Vec<PathBuf> {
    let v: Vec<PathBuf> = files_under(&data_dir().join("seeds"))
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "c3d"))
        .collect();
    assert!(
        v.len() >= 8,
        "expected the committed seeds, found {}",
        v.len()
    );
    v
}

/// Selectors the seeds are cropped with: first frames, last frames, one frame, everything.
const SELECTORS: [[u8; CROP_SELECTOR_LEN]; 5] = [
    [0, 0, 0, 0],
    [0, 0, 0xff, 0xff],
    [1, 0, 1, 0],
    [2, 0, 0, 0],
    [0xff, 0xff, 0xff, 0xff],
];

/// Runs `check` over every plain seed in this process; each must check the property in full.
fn assert_seeds(name: &str, check: fn(&[u8]) -> Outcome) {
    for seed in seeds() {
        let data = std::fs::read(&seed).expect("seed is readable");
        assert_eq!(check(&data), Outcome::Checked, "{name}: {}", seed.display());
    }
}

#[test]
fn parse_checks_every_seed_in_full() {
    assert_seeds("parse", targets::parse);
}

#[test]
fn roundtrip_holds_for_every_seed() {
    assert_seeds("roundtrip", targets::roundtrip);
}

#[test]
fn encodings_agree_for_every_seed() {
    assert_seeds("encodings_agree", targets::encodings_agree);
}

#[test]
fn crop_holds_for_every_seed_and_range() {
    // The plain seeds, behind each selector, and the committed crop seeds.
    for seed in seeds() {
        let file = std::fs::read(&seed).expect("seed");
        for sel in SELECTORS {
            let input = [&sel[..], &file].concat();
            assert_eq!(
                targets::crop(&input),
                Outcome::Checked,
                "{} with selector {sel:?}",
                seed.display()
            );
        }
    }
    let crop_seeds = files_under(&data_dir().join("seeds/crop"));
    assert!(crop_seeds.len() >= 8, "crop seeds: {}", crop_seeds.len());
    for path in crop_seeds {
        let input = std::fs::read(&path).expect("crop seed");
        assert_eq!(
            targets::crop(&input),
            Outcome::Checked,
            "{}",
            path.display()
        );
    }
}

/// Every target over one input, each in its own `catch_unwind`; the failures, one line each.
fn replay_all_targets(path: &Path) -> Vec<String> {
    let data = std::fs::read(path).expect("input is readable");
    let path = short(path);
    let mut failures = Vec::new();
    for (name, check) in targets::TARGETS {
        if let Err(e) = catch_unwind(AssertUnwindSafe(|| check(&data))) {
            let msg = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failures.push(format!("{path}: {name}: {msg}"));
        }
    }
    failures
}

/// `path` below `tests/data/fuzz/`, for messages.
fn short(path: &Path) -> std::path::Display<'_> {
    path.strip_prefix(data_dir().parent().expect("tests/data"))
        .unwrap_or(path)
        .display()
}

/// The environment variable that makes [`replay_child`] replay one input.
const CHILD_INPUT: &str = "C3D_FUZZ_REPLAY_INPUT";

/// Memory a replay child may map (KiB, `ulimit -v`): far more than any sound input needs, far
/// less than the machine has, so an input that asks for terabytes fails fast instead of
/// swapping.
const CHILD_MEMORY_KIB: u64 = 4 << 20;

/// How long one replay child may run before it counts as a hang.
const CHILD_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(120);

/// Every input the fuzzer found (`regressions/<target>/*`) holds every target's property.
///
/// These inputs once crashed, hung or exhausted memory, which can abort a process rather than
/// panic, so each runs in a child process (this test binary, running [`replay_child`]) under a
/// memory cap and a timeout; a child that fails, aborts or hangs fails this test, which names
/// every such input.
#[test]
fn every_fuzzer_found_input_holds_every_property() {
    let inputs = files_under(&data_dir().join("regressions"));
    assert!(!inputs.is_empty(), "no inputs under regressions/");
    let exe = std::env::current_exe().expect("the test binary");
    let mut failures = Vec::new();
    for path in &inputs {
        let args = [
            "fuzz_replay::replay_child",
            "--exact",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ];
        let mut cmd = if cfg!(unix) {
            let mut c = std::process::Command::new("sh");
            c.arg("-c")
                .arg(format!(
                    "ulimit -v {CHILD_MEMORY_KIB} && exec \"$0\" \"$@\""
                ))
                .arg(&exe)
                .args(args);
            c
        } else {
            let mut c = std::process::Command::new(&exe);
            c.args(args);
            c
        };
        let mut child = cmd
            .env(CHILD_INPUT, path)
            .env("RUST_BACKTRACE", "0")
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("the replay child starts");
        let start = std::time::Instant::now();
        let status = loop {
            if let Some(status) = child.try_wait().expect("child status") {
                break Some(status);
            }
            if start.elapsed() > CHILD_TIMEOUT {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        };
        let mut stderr = String::new();
        if let Some(mut e) = child.stderr.take() {
            use std::io::Read;
            let _ = e.read_to_string(&mut stderr);
        }
        match status {
            Some(s) if s.success() => {}
            Some(s) => {
                let why: Vec<&str> = stderr
                    .lines()
                    .filter(|l| l.starts_with("FAIL ") || l.contains("memory allocation"))
                    .collect();
                failures.push(format!("{}: {s}\n    {}", short(path), why.join("\n    ")));
            }
            None => failures.push(format!(
                "{}: still running after {CHILD_TIMEOUT:?} (hang)",
                short(path)
            )),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} fuzzer-found input(s) fail:\n{}",
        failures.len(),
        inputs.len(),
        failures.join("\n")
    );
}

/// Replays the input named by `C3D_FUZZ_REPLAY_INPUT` through every target (the child of
/// [`every_fuzzer_found_input_holds_every_property`]); without it, every fuzzer-found input
/// in this process.
#[test]
#[ignore = "run in a child process by every_fuzzer_found_input_holds_every_property"]
fn replay_child() {
    let inputs = match std::env::var_os(CHILD_INPUT) {
        Some(p) => vec![PathBuf::from(p)],
        None => files_under(&data_dir().join("regressions")),
    };
    assert!(!inputs.is_empty(), "no inputs to replay");
    let mut failures = Vec::new();
    for path in &inputs {
        failures.extend(replay_all_targets(path));
    }
    for f in &failures {
        eprintln!("FAIL {f}");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The crop selector picks an in-range, non-empty range for every frame count.
#[test]
fn crop_range_stays_in_the_file() {
    for n in [1usize, 2, 3, 7, 65536, 1 << 20] {
        for sel in SELECTORS {
            let (i0, len) = targets::crop_range(sel, n);
            assert!(len >= 1 && i0 + len <= n, "{sel:?} of {n}: {i0}+{len}");
        }
    }
    assert_eq!(targets::crop_range([2, 0, 0, 0], 5), (2, 1));
    // 65535 = 7 × 9362 + 1: two frames from the first.
    assert_eq!(targets::crop_range([0, 0, 0xff, 0xff], 7), (0, 2));
}

// ---- Seeds -------------------------------------------------------------------------------

/// A few frames of three points (one gap, residuals and camera masks), two analog channels at
/// two samples per frame, and two events.
fn seed_model(frames: usize, with_points: bool, channels: usize) -> C3d {
    let mut m = C3d::new(100.0);
    m.point_scale = 0.1;
    if with_points {
        for (j, label) in ["LASI", "RASI", "LFIN"].iter().enumerate() {
            let t: Vec<Option<[f32; 3]>> = (0..frames)
                .map(|f| {
                    (j != 2 || f != 1).then(|| {
                        let f = f as f32;
                        [100.0 * j as f32 + f, -50.5 + 2.0 * f, 900.0 - f * 0.5]
                    })
                })
                .collect();
            m.add_point(label, &t);
        }
        for (k, p) in m.point_data.iter_mut().enumerate() {
            if p.is_valid() {
                *p = Point {
                    residual: 0.1 * (k % 4) as f32,
                    cameras: (k % 5) as u8 * 3,
                    ..*p
                };
            }
        }
    } else {
        m.frame_count = frames;
    }
    let labels = ["Fx", "Fz", "EMG1"];
    m.analog_samples_per_frame = 2;
    for (c, label) in labels.iter().enumerate().take(channels) {
        m.analog_labels.push(label.to_string());
        m.analog_descriptions.push(format!("channel {}", c + 1));
        m.analog_scales.push(0.01 * (c + 1) as f32);
        m.analog_offsets.push(10 * c as i32);
    }
    m.analog_data = (0..frames * 2 * channels)
        .map(|i| (i as f32 * 37.0) % 2000.0 - 1000.0)
        .collect();
    if channels > 0 && with_points {
        m.events = vec![
            c3d::model::Event {
                label: "Foot Strike".into(),
                context: "Left".into(),
                description: "heel contact".into(),
                subject: "S1".into(),
                time_s: 0.01,
            },
            c3d::model::Event {
                label: "Foot Off".into(),
                context: "Right".into(),
                description: String::new(),
                subject: "S1".into(),
                time_s: 0.02,
            },
        ];
    }
    m
}

/// The seeds: name and bytes.
fn seed_files() -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let encodings = [
        (Processor::Intel, "intel"),
        (Processor::Dec, "dec"),
        (Processor::Mips, "mips"),
    ];
    for (p, pn) in encodings {
        for (s, sn) in [(Storage::Int16, "int16"), (Storage::Float32, "float32")] {
            let m = seed_model(4, true, 2);
            let bytes = to_vec(&m, &WriteOptions::new(p, s)).expect("seed writes");
            out.push((format!("points-analog-events-{pn}-{sn}.c3d"), bytes));
        }
    }
    let m = seed_model(3, false, 3);
    let bytes = to_vec(&m, &WriteOptions::new(Processor::Mips, Storage::Int16)).expect("writes");
    out.push(("analog-only-mips-int16.c3d".into(), bytes));
    let m = seed_model(2, true, 0);
    let bytes = to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Float32)).expect("writes");
    out.push(("points-only-intel-float32.c3d".into(), bytes));
    out.push(("plates-intel-float32.c3d".into(), plates_seed()));
    out
}

/// Two frames of one point, and six analog channels described as one type-2 force plate
/// (FORCE_PLATFORM: USED, TYPE, CHANNEL, CORNERS, ORIGIN, ZERO), loaded in the second frame:
/// the fuzzers' way into `c3d::forces`.
fn plates_seed() -> Vec<u8> {
    use c3d::model::Value;
    let mut m = seed_model(2, true, 0);
    m.analog_labels = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
        .map(String::from)
        .to_vec();
    m.analog_descriptions = vec![String::new(); 6];
    m.analog_scales = vec![1.0; 6];
    m.analog_offsets = vec![0; 6];
    let unloaded = [0.5, -0.5, 1.0, 10.0, -10.0, 0.0];
    let loaded = [12.0, -30.0, -700.0, 14000.0, 35000.0, 900.0];
    m.analog_data = [unloaded, unloaded, loaded, loaded].concat();
    let mut set = |name: &str, v: Value| m.set_parameter("FORCE_PLATFORM", name, v);
    set("USED", Value::int16(1));
    set("TYPE", Value::int16s(vec![2]));
    set("CHANNEL", Value::int16s(vec![1, 2, 3, 4, 5, 6]));
    let corners = vec![
        464.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 508.0, 0.0, 464.0, 508.0, 0.0,
    ];
    set(
        "CORNERS",
        Value::Float {
            dims: vec![3, 4, 1],
            data: corners,
        },
    );
    set("ORIGIN", Value::floats(vec![0.0, 0.0, 40.0]));
    set("ZERO", Value::int16s(vec![1, 1]));
    to_vec(&m, &WriteOptions::new(Processor::Intel, Storage::Float32)).expect("writes")
}

/// Seeds of the shapes whose sizes no data backs (`tests/bounded.rs` runs the CLI on them):
/// 32767 analog samples per frame with no channel, and two billion frames of zero bytes. The
/// reader warns about each, so they are kept apart from [`seed_files`], which must read clean.
fn unbacked_seed_files() -> Vec<(String, Vec<u8>)> {
    let intel_float = WriteOptions::new(Processor::Intel, Storage::Float32);
    let mut spf = seed_model(4, true, 0);
    spf.analog_samples_per_frame = 32767;
    // The writer writes header word 10 = 0 without channels: damage it afterwards.
    let mut spf = to_vec(&spf, &intel_float).expect("writes");
    spf[18..20].copy_from_slice(&32767u16.to_le_bytes());
    let mut empty = C3d::new(100.0);
    empty.frame_count = 2_000_000_000;
    vec![
        ("no-channels-32767-samples-per-frame.c3d".into(), spf),
        (
            "two-billion-empty-frames.c3d".into(),
            to_vec(&empty, &intel_float).expect("writes"),
        ),
    ]
}

/// Regenerates `tests/data/fuzz/seeds/` from our writer:
/// `cargo test --test integration fuzz_replay::write_seeds -- --ignored`.
#[test]
#[ignore = "writes tests/data/fuzz/seeds/; run it to regenerate the seeds"]
fn write_seeds() {
    let dir = data_dir().join("seeds");
    std::fs::create_dir_all(dir.join("crop")).expect("seed folders");
    for (name, bytes) in seed_files() {
        assert!(bytes.len() < 8192, "{name} is {} bytes", bytes.len());
        let f = C3dFile::parse(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(f.warnings().is_empty(), "{name}: {:?}", f.warnings());
        std::fs::write(dir.join(&name), &bytes).expect("seed written");
        // The crop target's input: a selector (frames 2..=3 of 4, clamped for fewer) in front.
        let crop = [&[1u8, 0, 1, 0][..], &bytes].concat();
        let stem = name.trim_end_matches(".c3d");
        std::fs::write(dir.join("crop").join(format!("{stem}.bin")), crop).expect("written");
    }
    for (name, bytes) in unbacked_seed_files() {
        C3dFile::parse(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        std::fs::write(dir.join(&name), &bytes).expect("seed written");
    }
}
