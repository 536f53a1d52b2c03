//! Output plumbing shared by the subcommands: errors, atomic files, number formatting.

use std::fmt;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// A command's failure: a message for stderr, with its cause chain.
#[derive(Debug)]
pub struct CliError {
    message: String,
    source: Option<Box<dyn std::error::Error + Send + Sync>>,
}

impl CliError {
    /// A failure described by `message` alone.
    pub fn msg(message: impl Into<String>) -> CliError {
        CliError {
            message: message.into(),
            source: None,
        }
    }

    /// A failure of input or output, reported as the error's own message.
    pub fn io(source: io::Error) -> CliError {
        CliError {
            message: String::new(),
            source: Some(Box::new(source)),
        }
    }

    /// Whether the failure is stdout closing under us (`| head`), which is not an error.
    pub fn is_broken_pipe(&self) -> bool {
        self.source
            .as_ref()
            .and_then(|s| s.downcast_ref::<io::Error>())
            .is_some_and(|e| e.kind() == io::ErrorKind::BrokenPipe)
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.source, self.message.is_empty()) {
            (Some(s), true) => write!(f, "{s}"),
            (Some(s), false) => write!(f, "{}: {s}", self.message),
            (None, _) => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for CliError {}

impl From<io::Error> for CliError {
    fn from(e: io::Error) -> CliError {
        CliError::io(e)
    }
}

impl From<c3d::OpenError> for CliError {
    fn from(e: c3d::OpenError) -> CliError {
        CliError::msg(e.to_string())
    }
}

impl From<serde_json::Error> for CliError {
    fn from(e: serde_json::Error) -> CliError {
        if e.is_io() {
            CliError::io(io::Error::from(e))
        } else {
            CliError::msg(e.to_string())
        }
    }
}

impl From<csv::Error> for CliError {
    fn from(e: csv::Error) -> CliError {
        match e.into_kind() {
            csv::ErrorKind::Io(io) => CliError::io(io),
            other => CliError::msg(format!("{other:?}")),
        }
    }
}

/// Where a command's data goes: stdout, or a file written atomically.
pub enum Sink<'o> {
    Stdout(&'o mut dyn Write),
    File(AtomicFile),
}

impl Sink<'_> {
    pub fn writer(&mut self) -> &mut dyn Write {
        match self {
            Sink::Stdout(w) => *w,
            Sink::File(f) => f.writer(),
        }
    }

    pub fn finish(self) -> Result<(), CliError> {
        match self {
            Sink::Stdout(w) => w.flush().map_err(CliError::io),
            Sink::File(f) => f.commit(),
        }
    }
}

/// Opens the output for `-o`: stdout for `None` or `-`, otherwise an atomic file.
pub fn sink<'o>(
    out: &'o mut dyn Write,
    path: Option<&Path>,
    force: bool,
    inputs: &[&Path],
) -> Result<Sink<'o>, CliError> {
    match path {
        None => Ok(Sink::Stdout(out)),
        Some(p) if p.as_os_str() == "-" => Ok(Sink::Stdout(out)),
        Some(p) => Ok(Sink::File(AtomicFile::create(p, force, inputs)?)),
    }
}

/// A file written beside its target under a temporary name and renamed into place on
/// [`AtomicFile::commit`]; dropped uncommitted, it is removed, so no half-written output is
/// ever left under the target's name.
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    /// `None` once committed (commit consumes the value, so only `Drop` sees that state).
    file: Option<io::BufWriter<std::fs::File>>,
    /// What `writer` hands out if the file is gone, so it needs no panic.
    nowhere: io::Sink,
}

impl AtomicFile {
    /// Refuses an existing target without `force`, and any target that is one of `inputs`.
    pub fn create(target: &Path, force: bool, inputs: &[&Path]) -> Result<AtomicFile, CliError> {
        // A target that does not exist is no input (one `stat` per output, which counts when
        // a cut writes hundreds of them).
        if occupied(target) {
            if inputs.iter().any(|input| same_file(input, target)) {
                return Err(CliError::msg(format!(
                    "{}: refusing to write over an input file",
                    target.display()
                )));
            }
            if !force {
                return Err(CliError::msg(format!(
                    "{}: already exists (use --force to overwrite)",
                    target.display()
                )));
            }
        }
        let dir = target
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "output".into());
        let temp = dir.join(format!(".{name}.c3dcut-{}.tmp", process_id()));
        let file = std::fs::File::create(&temp)
            .map_err(|e| CliError::msg(format!("{}: {e}", target.display())))?;
        Ok(AtomicFile {
            target: target.to_path_buf(),
            temp,
            file: Some(io::BufWriter::new(file)),
            nowhere: io::sink(),
        })
    }

    pub fn writer(&mut self) -> &mut dyn Write {
        match &mut self.file {
            Some(f) => f,
            None => &mut self.nowhere,
        }
    }

    /// Forces the file to disk, then renames it into place: for a command's one output.
    pub fn commit(self) -> Result<(), CliError> {
        self.finish(true)
    }

    /// Renames the file into place without forcing it to disk first: for runs that write many
    /// files, where a sync per file would cost more than the writing. The rename still happens
    /// only once the file is whole, so a failed or killed run never leaves a partial file under
    /// the target's name; after a power loss or an operating-system crash the file system may
    /// lose a file written in the last seconds, or leave it empty or incomplete (see the
    /// README's performance section).
    pub fn commit_unsynced(self) -> Result<(), CliError> {
        self.finish(false)
    }

    fn finish(mut self, sync: bool) -> Result<(), CliError> {
        let target = self.target.clone();
        let ctx = |e: io::Error| CliError::msg(format!("{}: {e}", target.display()));
        if let Some(f) = self.file.take() {
            let f = f.into_inner().map_err(|e| ctx(e.into_error()))?;
            if sync {
                f.sync_all().map_err(ctx)?;
            }
        }
        std::fs::rename(&self.temp, &self.target).map_err(ctx)?;
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// Whether something already has the name `path` (a file, a folder, or a link, even one that
/// points nowhere): what an output refuses to replace without `--force`.
pub fn occupied(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok()
}

/// This process's id, asked of the system once (`getpid` is a system call each time).
fn process_id() -> u32 {
    static ID: std::sync::OnceLock<u32> = std::sync::OnceLock::new();
    *ID.get_or_init(std::process::id)
}

/// Whether two paths name one file: the same device and inode (so hard links and symbolic
/// links count too), two `stat` calls rather than resolving both paths.
#[cfg(unix)]
fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Writes one line of diagnostics to stderr with the `c3dcut: ` prefix.
pub fn diag(err: &mut dyn Write, msg: impl fmt::Display) {
    let _ = writeln!(err, "c3dcut: {msg}");
}
