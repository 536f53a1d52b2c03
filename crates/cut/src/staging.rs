//! A folder built under a hidden name and renamed into place once: a cut into a folder that
//! does not exist yet writes its phase files into `.<name>.<pid>.tmp/` beside it, then makes
//! them all visible with one rename, which never replaces a folder that appeared meanwhile
//! (`RENAME_NOREPLACE` on Linux).
//!
//! One rename for the folder instead of one per file: on ext4 a rename costs about as much as
//! writing a phase file, and a cut writes hundreds.

use std::io;
use std::path::{Path, PathBuf};

/// A folder being filled under a temporary name beside its target. Dropped without
/// [`Staged::commit`], it is removed with what it holds: only a crash leaves it behind (a
/// dot-folder, which the batch search skips: [`crate::files::inputs`]).
#[derive(Debug)]
pub(crate) struct Staged {
    /// The hidden folder being filled.
    temp: PathBuf,
    /// The name it gets on commit.
    target: PathBuf,
    /// Whether it has been renamed (then there is nothing to remove).
    done: bool,
}

/// Why a staged folder was not put in place.
#[derive(Debug)]
pub(crate) enum CommitError {
    /// Something appeared at the target while the folder was filled: the caller falls back to
    /// writing file by file into what is there.
    Appeared,
    /// The rename failed otherwise.
    Io(io::Error),
}

impl Staged {
    /// Starts a folder for `target` when nothing is at `target`: its parents are created, then
    /// `.<name>.<pid>.tmp` beside it. `Ok(None)` when something is at `target` already, when
    /// `target` has no name of its own (`..`, `/`), or when the hidden name is taken (another
    /// cut of this process, or a crashed run that had this pid): then the files are written
    /// one by one.
    ///
    /// # Errors
    /// When the parent folders cannot be created, or the hidden folder cannot for another
    /// reason than its name being taken.
    pub(crate) fn start(target: &Path) -> io::Result<Option<Staged>> {
        if std::fs::symlink_metadata(target).is_ok() {
            return Ok(None);
        }
        let Some(name) = target.file_name() else {
            return Ok(None);
        };
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(parent)?;
        let hidden = format!(".{}.{}.tmp", name.to_string_lossy(), std::process::id());
        let temp = parent.join(hidden);
        match std::fs::create_dir(&temp) {
            Ok(()) => Ok(Some(Staged {
                temp,
                target: target.to_path_buf(),
                done: false,
            })),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => Ok(None),
            Err(e) => Err(e),
        }
    }

    /// The hidden folder, to write the files into.
    pub(crate) fn path(&self) -> &Path {
        &self.temp
    }

    /// Renames the folder to its target, unless something is there by now.
    ///
    /// # Errors
    /// [`CommitError::Appeared`] when the target exists (the folder is removed when `self`
    /// drops); [`CommitError::Io`] when the rename fails otherwise.
    pub(crate) fn commit(&mut self) -> Result<(), CommitError> {
        match rename_no_replace(&self.temp, &self.target) {
            Ok(()) => {
                self.done = true;
                Ok(())
            }
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::AlreadyExists | io::ErrorKind::DirectoryNotEmpty
                ) =>
            {
                Err(CommitError::Appeared)
            }
            Err(e) => Err(CommitError::Io(e)),
        }
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.temp);
        }
    }
}

/// Renames `from` to `to`, failing with `AlreadyExists` when something is at `to`: atomically
/// with `renameat2(RENAME_NOREPLACE)` (through rustix, which wraps the call safely), or, on a
/// file system that does not support the flag, with a check just before the rename.
#[cfg(any(target_os = "linux", target_os = "android"))]
fn rename_no_replace(from: &Path, to: &Path) -> io::Result<()> {
    use rustix::fs::{renameat_with, RenameFlags, CWD};
    use rustix::io::Errno;
    match renameat_with(CWD, from, CWD, to, RenameFlags::NOREPLACE) {
        Ok(()) => Ok(()),
        // A kernel or file system without the flag.
        Err(e) if e == Errno::INVAL || e == Errno::NOSYS => checked_rename(from, to),
        Err(e) => Err(e.into()),
    }
}

/// Renames `from` to `to`, failing with `AlreadyExists` when something is at `to`, checked
/// just before the rename: where the OS has no no-replace rename.
#[cfg(not(any(target_os = "linux", target_os = "android")))]
fn rename_no_replace(from: &Path, to: &Path) -> io::Result<()> {
    checked_rename(from, to)
}

/// The check, then the rename: between the two, another process could still make `to`
/// (POSIX would then replace it if empty, Windows refuses).
fn checked_rename(from: &Path, to: &Path) -> io::Result<()> {
    if std::fs::symlink_metadata(to).is_ok() {
        return Err(io::Error::new(
            io::ErrorKind::AlreadyExists,
            format!("{} exists", to.display()),
        ));
    }
    std::fs::rename(from, to)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("c3d-cut-staging-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("scratch folder");
        d
    }

    #[test]
    fn a_staged_folder_appears_whole_under_its_name() {
        let d = scratch("whole");
        let target = d.join("deep/out_phases");
        let mut staged = Staged::start(&target).expect("starts").expect("staged");
        let temp = staged.path().to_path_buf();
        assert_eq!(
            temp.file_name().and_then(|n| n.to_str()),
            Some(format!(".out_phases.{}.tmp", std::process::id()).as_str())
        );
        std::fs::write(temp.join("a.c3d"), b"x").expect("write");
        assert!(!target.exists(), "nothing visible before the commit");
        staged.commit().expect("renamed");
        drop(staged);
        assert!(!temp.exists());
        assert_eq!(std::fs::read(target.join("a.c3d")).expect("moved"), b"x");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_folder_that_appears_meanwhile_is_not_replaced() {
        let d = scratch("appears");
        let target = d.join("out");
        let mut staged = Staged::start(&target).expect("starts").expect("staged");
        std::fs::write(staged.path().join("a.c3d"), b"new").expect("write");
        std::fs::create_dir(&target).expect("appears");
        std::fs::write(target.join("theirs.c3d"), b"theirs").expect("theirs");
        assert!(matches!(staged.commit(), Err(CommitError::Appeared)));
        let temp = staged.path().to_path_buf();
        drop(staged);
        assert!(!temp.exists(), "the hidden folder is removed");
        assert_eq!(
            std::fs::read(target.join("theirs.c3d")).expect("kept"),
            b"theirs"
        );
        assert!(!target.join("a.c3d").exists());
        // An empty folder that appeared is not replaced either.
        let empty = d.join("empty");
        let mut staged = Staged::start(&empty).expect("starts").expect("staged");
        std::fs::create_dir(&empty).expect("appears");
        assert!(matches!(staged.commit(), Err(CommitError::Appeared)));
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn an_existing_target_or_a_taken_name_is_not_staged() {
        let d = scratch("taken");
        assert!(Staged::start(&d).expect("checks").is_none(), "exists");
        let target = d.join("out");
        let first = Staged::start(&target).expect("starts").expect("staged");
        assert!(
            Staged::start(&target).expect("checks").is_none(),
            "name taken"
        );
        drop(first);
        let _ = std::fs::remove_dir_all(&d);
    }
}
