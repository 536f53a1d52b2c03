//! Shared test helpers: where the corpus is, and running the real binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The shared corpus of real files: `$C3D_CORPUS`, or `../shared/c3d-corpus` beside the
/// checkout. The files are not ours to commit, so they are read where they are.
pub fn corpus_dir() -> PathBuf {
    let dir = std::env::var_os("C3D_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/c3d-corpus"));
    assert!(
        dir.join("MANIFEST.tsv").is_file(),
        "the C3D corpus is not at {} (set C3D_CORPUS to the folder holding MANIFEST.tsv)",
        dir.display()
    );
    dir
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

/// Runs `c3dcut` with the arguments.
pub fn c3dcut(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_c3dcut"))
        .args(args)
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("c3dcut runs")
}

/// Shorthand for string arguments.
pub fn run(args: &[&str]) -> Output {
    let a: Vec<&std::ffi::OsStr> = args.iter().map(std::ffi::OsStr::new).collect();
    c3dcut(&a)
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
