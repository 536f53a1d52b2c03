//! Writing a cut's phase files: one C3D file per phase, each written under a temporary name
//! and renamed into place, none over an existing file unless asked.

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::error::CutError;
use crate::job::{crop_window, FrameWindow};
use crate::report::{CutReport, PhaseRow};

/// How [`CutReport::write_phases`] names and writes the phase files.
#[derive(Debug, Clone, Default)]
pub struct PhaseFiles {
    /// The start of each file's name: `<stem>_phaseNN.c3d` (the CLI: the input's file stem).
    pub stem: String,
    /// Replace existing files (`--force`); without it an existing file is an error and
    /// nothing is written.
    pub force: bool,
    /// Write no file for a flagged phase (`--skip-flagged`); it stays in the report.
    pub skip_flagged: bool,
    /// The input file, if it is a file: an output that is this file is refused even with
    /// `force`.
    pub input: Option<PathBuf>,
}

impl PhaseFiles {
    /// Files named `<stem>_phaseNN.c3d`, no overwriting, every phase written.
    pub fn named(stem: &str) -> PhaseFiles {
        PhaseFiles {
            stem: stem.to_string(),
            ..PhaseFiles::default()
        }
    }
}

impl CutReport {
    /// Writes each phase of the cut of `file` (the file given to [`cut`](crate::cut)) to
    /// `dir/<stem>_phaseNN.c3d` (two digits at least, more when there are 100 phases or more),
    /// holding the phase's frames, both ends included, numbered as in the file, every other
    /// byte as the file has it; creates `dir` when missing. Sets each written phase's `file`
    /// and the report's `out_dir` (also with no phase, when nothing is written).
    ///
    /// Every target is checked before any is written, so a refusal leaves nothing
    /// half-written; each file is written under a temporary name and renamed into place once
    /// whole (not forced to disk: a power loss can lose the last files). The files are
    /// written on the current rayon pool.
    ///
    /// # Errors
    /// [`CutError::Exists`] (without `force`) or [`CutError::OverInput`] for a target;
    /// [`CutError::OutDir`], [`CutError::Output`] or [`CutError::Write`] when writing fails;
    /// [`CutError::Window`] when the report's window no longer crops out of `file`.
    pub fn write_phases(
        &mut self,
        file: &c3d::C3dFile<'_>,
        dir: &Path,
        how: &PhaseFiles,
    ) -> Result<(), CutError> {
        self.out_dir = Some(dir.display().to_string());
        if self.phases.is_empty() {
            return Ok(());
        }
        let cropped = match self.window {
            Some([first, last]) => Some(crop_window(
                file,
                FrameWindow {
                    first: Some(first),
                    last: Some(last),
                },
            )?),
            None => None,
        };
        let parsed = cropped
            .as_ref()
            .map(|(bytes, _)| c3d::C3dFile::parse(bytes))
            .transpose()?;
        let source = parsed.as_ref().unwrap_or(file);
        let written = write_files(source, dir, &self.phases, how)?;
        for (row, path) in self.phases.iter_mut().zip(written) {
            row.file = path.map(|p| p.display().to_string());
        }
        Ok(())
    }
}

/// Writes the phase files of `phases`; the file written for each phase.
fn write_files(
    file: &c3d::C3dFile<'_>,
    dir: &Path,
    phases: &[PhaseRow],
    how: &PhaseFiles,
) -> Result<Vec<Option<PathBuf>>, CutError> {
    std::fs::create_dir_all(dir).map_err(|source| CutError::OutDir {
        dir: dir.to_path_buf(),
        source,
    })?;
    let width = phases.len().to_string().len().max(2);
    let stem = &how.stem;
    let targets: Vec<Option<PathBuf>> = phases
        .iter()
        .map(|p| {
            let skipped = how.skip_flagged && !p.flags.is_empty();
            (!skipped).then(|| dir.join(format!("{stem}_phase{:0width$}.c3d", p.phase)))
        })
        .collect();
    if !how.force {
        if let Some(existing) = targets.iter().flatten().find(|t| occupied(t)) {
            return Err(CutError::Exists {
                path: existing.clone(),
            });
        }
    }
    // The files are independent, so the pool's threads share them: a lone file's phases are
    // written on every core, and in a batch a thread that has finished its files helps with
    // another's instead of waiting (the kernel's copy into the page cache is the cost).
    let write_one = |p: &PhaseRow, target: &Path| -> Result<(), CutError> {
        let mut editor = c3d::Editor::new(file);
        editor.frames(p.start_frame as u32, p.end_frame as u32)?;
        let mut output = TempFile::create(target, how.force, how.input.as_deref())?;
        editor.write_to_file(output.file()?)?;
        output.rename()
    };
    phases
        .par_iter()
        .zip(&targets)
        .map(|(p, target)| match target {
            Some(target) => write_one(p, target).map(|()| Some(target.clone())),
            None => Ok(None),
        })
        .collect()
}

/// Whether something already has the name `path` (a file, a folder, or a link, even one that
/// points nowhere): what an output refuses to replace without `force`.
pub(crate) fn occupied(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok()
}

/// A file written beside its target under a temporary name, renamed into place by
/// [`TempFile::rename`]; dropped before, it is removed, so no half-written output is ever left
/// under the target's name.
pub(crate) struct TempFile {
    target: PathBuf,
    temp: PathBuf,
    /// `None` once renamed.
    file: Option<io::BufWriter<std::fs::File>>,
}

impl TempFile {
    /// Refuses an existing target without `force`, and a target that is `input`.
    pub(crate) fn create(
        target: &Path,
        force: bool,
        input: Option<&Path>,
    ) -> Result<TempFile, CutError> {
        if occupied(target) {
            if input.is_some_and(|i| same_file(i, target)) {
                return Err(CutError::OverInput {
                    path: target.to_path_buf(),
                });
            }
            if !force {
                return Err(CutError::Exists {
                    path: target.to_path_buf(),
                });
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
        let temp = dir.join(format!(".{name}.c3dcut-{}.tmp", std::process::id()));
        let file = std::fs::File::create(&temp).map_err(|e| output(target, e))?;
        Ok(TempFile {
            target: target.to_path_buf(),
            temp,
            file: Some(io::BufWriter::new(file)),
        })
    }

    /// The file itself, for writers that make a few large writes of their own.
    pub(crate) fn file(&mut self) -> Result<&mut std::fs::File, CutError> {
        match &mut self.file {
            Some(f) => {
                f.flush().map_err(|e| output(&self.target, e))?;
                Ok(f.get_mut())
            }
            None => Err(output(&self.target, io::Error::other("already renamed"))),
        }
    }

    /// Renames the whole file into place (without forcing it to disk first).
    pub(crate) fn rename(mut self) -> Result<(), CutError> {
        if let Some(f) = self.file.take() {
            f.into_inner()
                .map_err(|e| output(&self.target, e.into_error()))?;
        }
        std::fs::rename(&self.temp, &self.target).map_err(|e| output(&self.target, e))
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// An error writing the output `path`.
fn output(path: &Path, source: io::Error) -> CutError {
    CutError::Output {
        path: path.to_path_buf(),
        source,
    }
}

/// Whether two paths name one file (the same device and inode, so links count too).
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
