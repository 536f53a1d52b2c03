//! Writing a cut's phase files: one C3D file per phase, each written under a temporary name
//! and renamed into place ([`c3d::Editor::write_to_path`]), none over an existing file unless
//! asked.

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
    // Not synced: a cut writes hundreds of files, and a sync each would cost more than the
    // writing.
    let options = c3d::write::SaveOptions::new()
        .overwrite(how.force)
        .sync(false);
    let write_one = |p: &PhaseRow, target: &Path| -> Result<(), CutError> {
        let mut editor = c3d::Editor::new(file);
        editor.crop(p.start_frame..=p.end_frame)?;
        refuse_input(target, how.input.as_deref())?;
        editor.write_to_path(target, options).map_err(|e| match e {
            c3d::WriteError::Exists { path } => CutError::Exists { path },
            c3d::WriteError::Path { path, source } => CutError::Output { path, source },
            other => CutError::Write(other),
        })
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

use c3d::write::{occupied, same_file};

/// Refuses a target that is the input file (an existing target only: one `stat` per output).
fn refuse_input(target: &Path, input: Option<&Path>) -> Result<(), CutError> {
    if occupied(target) && input.is_some_and(|i| same_file(i, target)) {
        return Err(CutError::OverInput {
            path: target.to_path_buf(),
        });
    }
    Ok(())
}
