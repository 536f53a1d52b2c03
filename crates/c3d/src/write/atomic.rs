//! Writing a file whole or not at all: a temporary file beside the target, renamed into place
//! once complete. [`Editor::write_to_path`](crate::Editor::write_to_path) writes through it, and
//! so can any other output (the `c3dcut` CLI writes every file it makes this way).

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use crate::error::WriteError;

/// How a file is put at its path: whether an existing file may be replaced, and whether the
/// data is forced to disk before the rename.
///
/// The default refuses to replace anything and syncs.
///
/// ```
/// let options = c3d::write::SaveOptions::new().overwrite(true).sync(false);
/// assert!(options.overwrites() && !options.syncs());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SaveOptions {
    overwrite: bool,
    sync: bool,
}

impl Default for SaveOptions {
    fn default() -> Self {
        SaveOptions::new()
    }
}

impl SaveOptions {
    /// Refuse an existing target; sync before the rename.
    pub fn new() -> SaveOptions {
        SaveOptions {
            overwrite: false,
            sync: true,
        }
    }

    /// Whether a file (or folder, or link) already at the target may be replaced.
    pub fn overwrite(mut self, yes: bool) -> SaveOptions {
        self.overwrite = yes;
        self
    }

    /// Whether the file is forced to disk before it is renamed into place. Without it the
    /// rename still happens only once the file is whole, so a failed or killed run never leaves
    /// a partial file under the target's name; but after a power loss or an operating-system
    /// crash the file system may lose a file written in the last seconds, or leave it empty.
    /// Runs that write many files skip it, as a sync each costs more than the writing.
    pub fn sync(mut self, yes: bool) -> SaveOptions {
        self.sync = yes;
        self
    }

    /// Whether an existing target is replaced.
    pub fn overwrites(&self) -> bool {
        self.overwrite
    }

    /// Whether the file is synced before the rename.
    pub fn syncs(&self) -> bool {
        self.sync
    }
}

/// A file written beside its target under a temporary name (`.{name}.{pid}.tmp`, in the
/// target's folder, so the rename stays on one file system) and renamed into place by
/// [`AtomicFile::commit`]. Dropped uncommitted, it is removed: no half-written output is ever
/// left under the target's name.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    options: SaveOptions,
    /// `None` once committed (commit consumes the value, so only `Drop` sees that state).
    file: Option<std::fs::File>,
}

impl AtomicFile {
    /// Creates the temporary file for `target`.
    ///
    /// # Errors
    /// [`WriteError::Exists`] when something is already at `target` and `options` does not
    /// overwrite; [`WriteError::Path`] when the temporary file cannot be made.
    pub fn create(
        target: impl AsRef<Path>,
        options: SaveOptions,
    ) -> Result<AtomicFile, WriteError> {
        let target = target.as_ref();
        if !options.overwrite && occupied(target) {
            return Err(WriteError::Exists {
                path: target.to_path_buf(),
            });
        }
        let dir = target
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "output".into());
        let temp = dir.join(format!(".{name}.{}.tmp", process_id()));
        let file = std::fs::File::create(&temp).map_err(|source| WriteError::Path {
            path: target.to_path_buf(),
            source,
        })?;
        Ok(AtomicFile {
            target: target.to_path_buf(),
            temp,
            options,
            file: Some(file),
        })
    }

    /// The path the file is renamed to on commit.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The temporary file, for writers that make a few large writes of their own.
    ///
    /// # Errors
    /// [`WriteError::Path`] once committed (which [`AtomicFile::commit`] taking `self` rules
    /// out, so it is never seen).
    pub fn file(&mut self) -> Result<&mut std::fs::File, WriteError> {
        match &mut self.file {
            Some(f) => Ok(f),
            None => Err(WriteError::Path {
                path: self.target.clone(),
                source: io::Error::other("already committed"),
            }),
        }
    }

    /// Syncs the file if the options ask for it, then renames it into place.
    ///
    /// # Errors
    /// [`WriteError::Path`] when the sync or the rename fails (the temporary file is removed).
    pub fn commit(mut self) -> Result<(), WriteError> {
        if let Some(f) = self.file.take() {
            if self.options.sync {
                if let Err(e) = f.sync_all() {
                    let _ = std::fs::remove_file(&self.temp);
                    return Err(self.error(e));
                }
            }
        }
        if let Err(e) = std::fs::rename(&self.temp, &self.target) {
            let _ = std::fs::remove_file(&self.temp);
            return Err(self.error(e));
        }
        Ok(())
    }

    /// A failure of the file at `target`, named by its target.
    fn error(&self, source: io::Error) -> WriteError {
        WriteError::Path {
            path: self.target.clone(),
            source,
        }
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.file {
            Some(f) => f.write(buf),
            None => Err(io::Error::other("already committed")),
        }
    }

    fn write_vectored(&mut self, bufs: &[io::IoSlice<'_>]) -> io::Result<usize> {
        match &mut self.file {
            Some(f) => f.write_vectored(bufs),
            None => Err(io::Error::other("already committed")),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.file {
            Some(f) => f.flush(),
            None => Ok(()),
        }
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
/// points nowhere): what a save refuses to replace unless told to overwrite.
pub fn occupied(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok()
}

/// Whether two paths name one existing file: on Unix the same device and inode (so hard and
/// symbolic links count too, for two `stat` calls rather than resolving both paths), elsewhere
/// the same canonical path. What a writer checks so that an output never replaces its input.
pub fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (std::fs::metadata(a), std::fs::metadata(b)) {
            (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
            (Ok(x), Ok(y)) => x == y,
            _ => false,
        }
    }
}

/// This process's id, asked of the system once (`getpid` is a system call each time).
fn process_id() -> u32 {
    static ID: std::sync::OnceLock<u32> = std::sync::OnceLock::new();
    *ID.get_or_init(std::process::id)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("c3d-atomic-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn commit_renames_and_a_drop_leaves_nothing() {
        let dir = scratch("commit");
        let target = dir.join("a.c3d");
        let mut f = AtomicFile::create(&target, SaveOptions::new()).unwrap();
        f.write_all(b"abc").unwrap();
        assert!(!target.exists(), "nothing under the name before commit");
        f.commit().unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"abc");
        let mut g = AtomicFile::create(dir.join("b.c3d"), SaveOptions::new()).unwrap();
        g.write_all(b"half").unwrap();
        drop(g);
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(left, ["a.c3d"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_existing_target_is_refused_unless_overwritten() {
        let dir = scratch("exists");
        let target = dir.join("a.c3d");
        std::fs::write(&target, b"old").unwrap();
        match AtomicFile::create(&target, SaveOptions::new()) {
            Err(e @ WriteError::Exists { .. }) => {
                assert_eq!(
                    e.to_string(),
                    format!("{}: already exists", target.display())
                );
            }
            other => panic!("{other:?}"),
        }
        let mut f =
            AtomicFile::create(&target, SaveOptions::new().overwrite(true).sync(false)).unwrap();
        f.write_all(b"new").unwrap();
        f.commit().unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_folder_names_the_target() {
        let target = std::env::temp_dir()
            .join("c3d-atomic-no-such-dir")
            .join("a.c3d");
        match AtomicFile::create(&target, SaveOptions::new()) {
            Err(e @ WriteError::Path { .. }) => {
                assert!(
                    e.to_string()
                        .starts_with(&format!("{}: ", target.display())),
                    "{e}"
                );
            }
            other => panic!("{other:?}"),
        }
    }
}
