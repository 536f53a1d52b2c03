//! Shared test helpers: where the corpus is, and running `c3dcut`: in this process through the
//! CLI's library ([`run`]), or as the real binary ([`spawn`]).

use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Output};

/// The shared corpus of real files: `$C3D_CORPUS`, or `../shared/c3d-corpus` beside the
/// checkout. The files are not ours to commit, so they are read where they are.
///
/// `None` when neither exists (a user's fresh clone): the tests that need it then skip, through
/// [`require_corpus!`], and say so. A `C3D_CORPUS` that is set but holds no corpus is an error,
/// not a skip: CI sets it and must never skip.
pub fn corpus() -> Option<PathBuf> {
    if let Some(dir) = std::env::var_os("C3D_CORPUS").map(PathBuf::from) {
        assert!(
            dir.join("MANIFEST.tsv").is_file(),
            "C3D_CORPUS is {} but that folder has no MANIFEST.tsv",
            dir.display()
        );
        return Some(dir);
    }
    let beside = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/c3d-corpus");
    beside.join("MANIFEST.tsv").is_file().then_some(beside)
}

/// Whether the corpus is here; when it is not, says loudly (once per test binary) that the
/// corpus tests are skipped and how to run them, and names the skipped test.
///
/// The notice is written to the process's stderr directly, not through `eprintln!`, so that the
/// test harness's output capture cannot hide it.
pub fn have_corpus(test: &str) -> bool {
    use std::io::Write;
    use std::sync::Once;
    if corpus().is_some() {
        return true;
    }
    static NOTICE: Once = Once::new();
    let mut err = std::io::stderr().lock();
    NOTICE.call_once(|| {
        let _ = writeln!(
            err,
            "\n*** NOTICE: the C3D corpus is not here, so the tests that read real files are \
             SKIPPED.\n*** Set C3D_CORPUS to a folder holding MANIFEST.tsv (the team's \
             shared/c3d-corpus; see the README, \"Set up\"), or put it at ../shared/c3d-corpus \
             beside this checkout.\n"
        );
    });
    let _ = writeln!(err, "*** skipped (no C3D_CORPUS): {test}");
    false
}

/// Returns from the calling test, with a visible notice, when the corpus is not here.
macro_rules! require_corpus {
    () => {{
        fn here() {}
        let name = std::any::type_name_of_val(&here);
        if !$crate::util::have_corpus(name.trim_end_matches("::here")) {
            return;
        }
    }};
}
pub(crate) use require_corpus;

/// The corpus folder; only for tests that began with [`require_corpus!`].
pub fn corpus_dir() -> PathBuf {
    corpus().expect("the test checks for the corpus with require_corpus! first")
}

/// Every `.c3d` file of the corpus, sorted by name.
pub fn corpus_files() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(corpus_dir())
        .expect("corpus folder is readable")
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("c3d")))
        .collect();
    v.sort();
    v
}

/// The corpus file of that name.
pub fn corpus_file(name: &str) -> PathBuf {
    corpus_dir().join(name)
}

/// The reference values for a corpus file (`reference/<name>.json`).
pub fn reference(path: &Path) -> serde_json::Value {
    let name = path.file_name().expect("file name").to_string_lossy();
    let r = corpus_dir().join("reference").join(format!("{name}.json"));
    let text = std::fs::read_to_string(&r).unwrap_or_else(|e| panic!("{}: {e}", r.display()));
    serde_json::from_str(&text).expect("reference JSON parses")
}

/// Runs the real `c3dcut` binary with the arguments.
pub fn c3dcut(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_c3dcut"))
        .args(args)
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("c3dcut runs")
}

/// Runs `c3dcut` with `args` (a `cut … --json`, say), which must succeed, and parses its
/// stdout as JSON.
pub fn run_json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("json")
}

/// The boundary frames of a `cut --json` report, numbered as in the file: each phase's start
/// and the last phase's end.
pub fn boundary_frames(report: &serde_json::Value) -> Vec<u64> {
    let phases = report["phases"].as_array().expect("phases");
    let mut b: Vec<u64> = phases
        .iter()
        .map(|p| p["start_frame"].as_u64().expect("start"))
        .collect();
    b.extend(phases.last().map(|p| p["end_frame"].as_u64().expect("end")));
    b
}

/// Runs `c3dcut` with `args` in this process, through the CLI's library
/// ([`c3dcut::run_args`]): what the binary runs once it has parsed its arguments, with stdout
/// and stderr in memory, and no progress bar (the binary draws one on a terminal). The result
/// reads like a spawned run's: the exit code in `status`, the bytes of both streams. (The library renders clap's help and usage errors without
/// colour, as the binary prints them when they do not go to a terminal.)
///
/// Use [`spawn`] for what only the real process shows: its exit status as the system sees it,
/// pipes closed under it, a terminal on stderr (the progress bar), clap's own printing.
pub fn run(args: &[&str]) -> Output {
    let mut stdout = Vec::new();
    let mut stderr = Vec::new();
    let argv = std::iter::once("c3dcut").chain(args.iter().copied());
    let code = c3dcut::run_args(argv, &mut stdout, &mut stderr);
    Output {
        status: exit_status(code),
        stdout,
        stderr,
    }
}

/// Runs the real binary with string arguments (see [`run`] for the in-process run).
pub fn spawn(args: &[&str]) -> Output {
    let a: Vec<&std::ffi::OsStr> = args.iter().map(std::ffi::OsStr::new).collect();
    c3dcut(&a)
}

/// The status of a process that exited with `code`.
#[cfg(unix)]
fn exit_status(code: u8) -> ExitStatus {
    use std::os::unix::process::ExitStatusExt;
    // A wait status: the exit code in the second byte, no signal.
    ExitStatus::from_raw(i32::from(code) << 8)
}

/// The status of a process that exited with `code`.
#[cfg(windows)]
fn exit_status(code: u8) -> ExitStatus {
    use std::os::windows::process::ExitStatusExt;
    ExitStatus::from_raw(u32::from(code))
}

/// A fresh temporary directory under the target folder, removed on drop.
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> TempDir {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "c3dcut-test-{tag}-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("temp dir");
        TempDir(dir)
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `a` and `b` agree to 1e-3 relative (absolute near zero).
pub fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-3 * a.abs().max(b.abs()).max(1.0)
}

/// The bundled sample, `samples/rowing.c3d` (6 events: 3 Catch in the EVENT group and 3
/// `Catc` in the header).
pub fn sample_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/rowing.c3d")
}

/// The names in a directory, sorted.
pub fn dir_names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("readable dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}
