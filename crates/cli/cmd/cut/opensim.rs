//! `cut --trc` and `cut --mot`: OpenSim's marker and force files beside each phase file,
//! `<stem>_phaseNN.trc` / `.mot`, holding the phase's frames as `export --trc` / `--mot` of
//! the original file over those frames writes them (so the COP threshold is the whole
//! file's, as for `export --frames`).

use std::path::{Path, PathBuf};

use c3d_cut::CutReport;

use crate::cli::CutArgs;
use crate::output::CliError;

/// Refuses `--mot` on a file with no force plates before anything is written.
pub(super) fn check(args: &CutArgs, file: &c3d::C3dFile<'_>, path: &Path) -> Result<(), CliError> {
    if args.mot && file.force_plates().is_empty() {
        return Err(CliError::msg(format!(
            "{}: --mot: the file has no force plates (FORCE_PLATFORM:USED is 0 or missing)",
            path.display()
        )));
    }
    Ok(())
}

/// Writes the TRC and MOT files of every phase file of `report` (those `write_phases` wrote),
/// after checking that none exists (without `--force`), so a refusal writes none of them.
pub(super) fn write_beside(
    args: &CutArgs,
    file: &c3d::C3dFile<'_>,
    report: &CutReport,
    path: &Path,
    err: &mut dyn std::io::Write,
) -> Result<(), CliError> {
    let extensions: Vec<&str> = [(args.trc, "trc"), (args.mot, "mot")]
        .into_iter()
        .filter_map(|(on, ext)| on.then_some(ext))
        .collect();
    if extensions.is_empty() {
        return Ok(());
    }
    let targets: Vec<(PathBuf, &str, [i64; 2])> = report
        .phases
        .iter()
        .filter_map(|p| {
            Some((
                PathBuf::from(p.file.as_ref()?),
                [p.start_frame, p.end_frame],
            ))
        })
        .flat_map(|(c3d, frames)| {
            extensions
                .iter()
                .map(move |&ext| (c3d.with_extension(ext), ext, frames))
        })
        .collect();
    if !args.force {
        if let Some((existing, _, _)) = targets.iter().find(|(t, _, _)| crate::output::occupied(t))
        {
            return Err(CliError::msg(format!(
                "{}: already exists (use --force to overwrite)",
                existing.display()
            )));
        }
    }
    let mut warned = false;
    for (target, ext, [first, last]) in &targets {
        let frames = *first..=*last;
        let how = super::super::export::OpenSimFile {
            target,
            force: args.force,
            input: path,
        };
        if *ext == "trc" {
            super::super::export::trc_file(file, frames, &how)?;
            continue;
        }
        let warnings = super::super::export::mot_file(file, frames, &how)?;
        // Every phase has the file's plates, and so their warnings: once is enough.
        if !std::mem::replace(&mut warned, true) {
            for w in warnings {
                crate::output::diag(err, format_args!("{}: warning: {w}", path.display()));
            }
        }
    }
    Ok(())
}
