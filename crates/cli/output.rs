//! Output plumbing shared by the subcommands: errors, atomic files, number formatting.

use std::fmt;
use std::io::{self, Write};
use std::path::Path;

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
/// ever left under the target's name. The temporary file and the rename are the library's
/// ([`c3d::write::AtomicFile`], which [`c3d::Editor::write_to_path`] writes through too); this
/// adds the refusal to write over an input, a buffer, and the CLI's messages.
pub struct AtomicFile {
    /// `None` once committed (commit consumes the value, so only `Drop` sees that state).
    file: Option<io::BufWriter<c3d::write::AtomicFile>>,
    /// What `writer` hands out if the file is gone, so it needs no panic.
    nowhere: io::Sink,
}

impl AtomicFile {
    /// Refuses an existing target without `force`, and any target that is one of `inputs`.
    pub fn create(target: &Path, force: bool, inputs: &[&Path]) -> Result<AtomicFile, CliError> {
        refuse_inputs(target, inputs)?;
        // Unsynced: `commit` syncs itself, `commit_unsynced` does not.
        let options = c3d::write::SaveOptions::new().overwrite(force).sync(false);
        let file = c3d::write::AtomicFile::create(target, options).map_err(save_error)?;
        Ok(AtomicFile {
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
        let Some(f) = self.file.take() else {
            return Ok(());
        };
        let mut file = match f.into_inner() {
            Ok(file) => file,
            Err(e) => {
                let (e, f) = e.into_parts();
                let target = f.get_ref().target().display().to_string();
                return Err(CliError::msg(format!("{target}: {e}")));
            }
        };
        if sync {
            let target = file.target().display().to_string();
            file.file()
                .map_err(save_error)?
                .sync_all()
                .map_err(|e| CliError::msg(format!("{target}: {e}")))?;
        }
        file.commit().map_err(save_error)
    }
}

/// Writes `editor`'s file to `target` with [`c3d::Editor::write_to_path`] (whole or not at
/// all), refusing an existing target without `force` and any target that is one of `inputs`;
/// synced when `sync` (see [`AtomicFile::commit_unsynced`] for when not). `context` prefixes
/// an error of the edit itself (the input's path, say).
pub fn save_c3d(
    editor: &c3d::Editor<'_, '_>,
    target: &Path,
    force: bool,
    inputs: &[&Path],
    sync: bool,
    context: &dyn fmt::Display,
) -> Result<(), CliError> {
    refuse_inputs(target, inputs)?;
    let options = c3d::write::SaveOptions::new().overwrite(force).sync(sync);
    editor.write_to_path(target, options).map_err(|e| match e {
        e @ (c3d::WriteError::Exists { .. } | c3d::WriteError::Path { .. }) => save_error(e),
        other => CliError::msg(format!("{context}: {other}")),
    })
}

/// Refuses a target that already exists and is one of `inputs`.
fn refuse_inputs(target: &Path, inputs: &[&Path]) -> Result<(), CliError> {
    // A target that does not exist is no input (one `stat` per output, which counts when
    // a cut writes hundreds of them).
    if occupied(target) && inputs.iter().any(|input| same_file(input, target)) {
        return Err(CliError::msg(format!(
            "{}: refusing to write over an input file",
            target.display()
        )));
    }
    Ok(())
}

/// The CLI's message for a failed save: the library's, which names the target, with the flag
/// that overrides a refusal.
fn save_error(e: c3d::WriteError) -> CliError {
    match e {
        c3d::WriteError::Exists { path } => CliError::msg(format!(
            "{}: already exists (use --force to overwrite)",
            path.display()
        )),
        other => CliError::msg(other.to_string()),
    }
}

/// Whether something already has the name `path` (a file, a folder, or a link, even one that
/// points nowhere): what an output refuses to replace without `--force`.
pub use c3d::write::occupied;
use c3d::write::same_file;

/// Writes one line of diagnostics to stderr with the `c3dcut: ` prefix.
pub fn diag(err: &mut dyn Write, msg: impl fmt::Display) {
    let _ = writeln!(err, "c3dcut: {msg}");
}
