//! Writing a cut's phase files: one C3D file per phase, none over an existing file unless
//! asked. Into a folder that does not exist yet, the files are written into a hidden folder
//! beside it and appear together with one rename ([`crate::staging`]); into an existing one,
//! each is written under a temporary name and renamed into place
//! ([`c3d::Editor::write_to_path`]).

use std::path::{Path, PathBuf};

use c3d::write::{occupied, same_file};
use rayon::prelude::*;

use crate::error::CutError;
use crate::job::{crop_window, FrameWindow};
use crate::report::{CutReport, PhaseRow};
use crate::staging::{CommitError, Staged};

/// How [`CutReport::write_phases`] names and writes the phase files.
#[derive(Debug, Clone, Default)]
pub struct PhaseFileOptions {
    /// The start of each file's name: `<stem>_phaseNN.c3d` (the CLI: the input's file stem).
    pub stem: String,
    /// Replace existing files (`--force`); without it an existing file is an error and
    /// nothing is written.
    pub force: bool,
    /// Write no file for a flagged phase (`--skip-flagged`); it stays in the report.
    pub skip_flagged: bool,
    /// The input file, if it is a file: an output that is this file is refused even with
    /// `force`. `None` when the input is not a file of its own (bytes in memory), or when the
    /// caller has already made sure the outputs cannot be it.
    pub input: Option<PathBuf>,
}

/// The old name of [`PhaseFileOptions`], which reads like a list of files.
#[deprecated(since = "0.2.0", note = "renamed `PhaseFileOptions`")]
pub type PhaseFiles = PhaseFileOptions;

impl PhaseFileOptions {
    /// Files named `<stem>_phaseNN.c3d`, no overwriting, every phase written.
    pub fn named(stem: &str) -> PhaseFileOptions {
        PhaseFileOptions {
            stem: stem.to_string(),
            ..PhaseFileOptions::default()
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
    /// Nothing half-written is ever visible under a phase file's name. When `dir` does not
    /// exist, the files are written into `.<name>.<pid>.tmp/` beside it, which is then renamed
    /// to `dir` once (never over a folder that appeared meanwhile: then the files are written
    /// one by one into it, as into an existing folder). Into an existing folder, every target
    /// is checked before any is written, so a refusal leaves nothing half-written, and each
    /// file is written under a temporary name and renamed into place once whole. Nothing is
    /// forced to disk (a power loss can lose the last files); a crash can leave the hidden
    /// folder or a hidden temporary file behind. The files are written on the current rayon
    /// pool.
    ///
    /// # Errors
    /// [`CutError::Exists`] (without `force`) or [`CutError::OverInput`] for a target;
    /// [`CutError::OutDir`], [`CutError::Output`] or [`CutError::Write`] when writing fails;
    /// [`CutError::Window`] when the report's window no longer crops out of `file`.
    pub fn write_phases(
        &mut self,
        file: &c3d::C3dFile<'_>,
        dir: impl AsRef<Path>,
        how: &PhaseFileOptions,
    ) -> Result<(), CutError> {
        self.write_phases_in(file, dir.as_ref(), how)
    }

    /// [`CutReport::write_phases`], not generic.
    fn write_phases_in(
        &mut self,
        file: &c3d::C3dFile<'_>,
        dir: &Path,
        how: &PhaseFileOptions,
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

/// Writes the phase files of `phases` into `dir`: staged and renamed at once when `dir` does
/// not exist, else one by one; the file written for each phase.
fn write_files(
    file: &c3d::C3dFile<'_>,
    dir: &Path,
    phases: &[PhaseRow],
    how: &PhaseFileOptions,
) -> Result<Vec<Option<PathBuf>>, CutError> {
    let width = phases.len().to_string().len().max(2);
    let stem = &how.stem;
    let names: Vec<Option<String>> = phases
        .iter()
        .map(|p| {
            let skipped = how.skip_flagged && !p.flags.is_empty();
            (!skipped).then(|| format!("{stem}_phase{:0width$}.c3d", p.phase))
        })
        .collect();
    let out_dir = |source| CutError::OutDir {
        dir: dir.to_path_buf(),
        source,
    };
    if let Some(staged) = Staged::start(dir).map_err(out_dir)? {
        write_staged(file, staged.path(), phases, &names)?;
        return place(staged, file, dir, phases, &names, how);
    }
    write_each(file, dir, phases, &in_dir(dir, &names), how)
}

/// Renames the staged folder, whose files are whole, to `dir`; when `dir` appeared meanwhile,
/// removes it and writes the files one by one into `dir` instead.
fn place(
    mut staged: Staged,
    file: &c3d::C3dFile<'_>,
    dir: &Path,
    phases: &[PhaseRow],
    names: &[Option<String>],
    how: &PhaseFileOptions,
) -> Result<Vec<Option<PathBuf>>, CutError> {
    match staged.commit() {
        Ok(()) => Ok(in_dir(dir, names)),
        Err(CommitError::Appeared) => {
            drop(staged);
            write_each(file, dir, phases, &in_dir(dir, names), how)
        }
        Err(CommitError::Io(source)) => Err(CutError::OutDir {
            dir: dir.to_path_buf(),
            source,
        }),
    }
}

/// Each phase file's path in `dir`, `None` for a phase without a file.
fn in_dir(dir: &Path, names: &[Option<String>]) -> Vec<Option<PathBuf>> {
    names
        .iter()
        .map(|n| n.as_ref().map(|n| dir.join(n)))
        .collect()
}

/// Writes each phase file straight into `temp`, the hidden folder no one else writes into,
/// which becomes the output folder once every file is whole.
fn write_staged(
    file: &c3d::C3dFile<'_>,
    temp: &Path,
    phases: &[PhaseRow],
    names: &[Option<String>],
) -> Result<(), CutError> {
    let write_one = |p: &PhaseRow, path: &Path| -> Result<(), CutError> {
        let output = |source| CutError::Output {
            path: path.to_path_buf(),
            source,
        };
        let mut editor = c3d::Editor::new(file);
        editor.crop(p.start_frame..=p.end_frame)?;
        let mut out = std::fs::File::create_new(path).map_err(output)?;
        editor.write_to_file(&mut out).map_err(|e| match e {
            c3d::WriteError::Io(source) => output(source),
            other => CutError::Write(other),
        })
    };
    phases
        .par_iter()
        .zip(names)
        .try_for_each(|(p, name)| match name {
            Some(name) => write_one(p, &temp.join(name)),
            None => Ok(()),
        })
}

/// Writes the phase files of `phases` into the existing folder `dir`, each to its target
/// under a temporary name, then renamed; the file written for each phase.
fn write_each(
    file: &c3d::C3dFile<'_>,
    dir: &Path,
    phases: &[PhaseRow],
    targets: &[Option<PathBuf>],
    how: &PhaseFileOptions,
) -> Result<Vec<Option<PathBuf>>, CutError> {
    std::fs::create_dir_all(dir).map_err(|source| CutError::OutDir {
        dir: dir.to_path_buf(),
        source,
    })?;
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
        .zip(targets)
        .map(|(p, target)| match target {
            Some(target) => write_one(p, target).map(|()| Some(target.clone())),
            None => Ok(None),
        })
        .collect()
}

/// Refuses a target that is the input file (an existing target only: one `stat` per output).
fn refuse_input(target: &Path, input: Option<&Path>) -> Result<(), CutError> {
    if occupied(target) && input.is_some_and(|i| same_file(i, target)) {
        return Err(CutError::OverInput {
            path: target.to_path_buf(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file of 10 s at 100 Hz whose marker `M` swings around `R` once a second.
    fn swinging() -> Vec<u8> {
        let mut m = c3d::C3d::new(100.0);
        let swing: Vec<Option<[f32; 3]>> = (0..1000)
            .map(|i| {
                let t = f64::from(i) / 100.0;
                Some([
                    (500.0 + 300.0 * (std::f64::consts::TAU * t).sin()) as f32,
                    0.0,
                    0.0,
                ])
            })
            .collect();
        m.add_point("M", &swing);
        m.add_point("R", &vec![Some([0.0; 3]); 1000]);
        let options = c3d::WriteOptions::new(c3d::Processor::Intel, c3d::Storage::Float32);
        c3d::write::to_vec(&m, &options).expect("writes")
    }

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("c3d-cut-write-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("scratch folder");
        d
    }

    fn names_in(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .expect("reads")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_folder_that_appears_meanwhile_gets_the_files_one_by_one() {
        let bytes = swinging();
        let file = c3d::C3dFile::parse(&bytes).expect("parses");
        let report = crate::cut(&file, &crate::CutOptions::between("M", "R")).expect("cuts");
        assert!(report.phases.len() >= 8, "{}", report.phases.len());
        let d = scratch("appears");
        let dir = d.join("out");
        let how = PhaseFileOptions::named("swing");
        let names: Vec<Option<String>> = (report.phases.iter())
            .map(|p| Some(format!("swing_phase{:02}.c3d", p.phase)))
            .collect();
        let staged = Staged::start(&dir).expect("starts").expect("staged");
        write_staged(&file, staged.path(), &report.phases, &names).expect("staged files");
        // Another program makes the folder, with a file of its own, before the rename.
        std::fs::create_dir(&dir).expect("appears");
        std::fs::write(dir.join("theirs.txt"), b"theirs").expect("theirs");
        let written = place(staged, &file, &dir, &report.phases, &names, &how).expect("placed");
        assert_eq!(written.len(), report.phases.len());
        assert_eq!(names_in(&d), ["out"], "no hidden folder is left");
        let mut want: Vec<String> = names.iter().flatten().cloned().collect();
        want.push("theirs.txt".into());
        assert_eq!(names_in(&dir), want);
        assert_eq!(
            std::fs::read(dir.join("theirs.txt")).expect("kept"),
            b"theirs"
        );
        for (p, path) in report.phases.iter().zip(written.iter().flatten()) {
            let out = std::fs::read(path).expect("phase file");
            let back = c3d::C3dFile::parse(&out).expect("a C3D file");
            assert_eq!(back.first_frame(), p.start_frame);
            assert_eq!(back.last_frame(), p.end_frame);
        }
        // A file of theirs with a phase file's name is not replaced without `force`.
        let dir2 = d.join("out2");
        let staged = Staged::start(&dir2).expect("starts").expect("staged");
        write_staged(&file, staged.path(), &report.phases, &names).expect("staged files");
        std::fs::create_dir(&dir2).expect("appears");
        std::fs::write(dir2.join("swing_phase01.c3d"), b"theirs").expect("theirs");
        let e = place(staged, &file, &dir2, &report.phases, &names, &how).expect_err("refused");
        assert!(matches!(e, CutError::Exists { .. }), "{e}");
        assert_eq!(names_in(&dir2), ["swing_phase01.c3d"]);
        assert_eq!(names_in(&d), ["out", "out2"]);
        let _ = std::fs::remove_dir_all(&d);
    }
}
