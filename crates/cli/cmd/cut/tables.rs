//! The CSV files of a whole run: `--summary` (one row per phase of every file) and `--curves`
//! (the time-normalised curves).

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::cli::CutArgs;
use crate::output::{AtomicFile, CliError};

use c3d_cut::CutReport;

use super::report;

/// The CSV files of a whole run (`--summary`, `--curves`), opened before any work so that an
/// existing one is refused before anything is cut.
pub(super) struct Tables {
    summary: Option<AtomicFile>,
    curves: Option<AtomicFile>,
}

impl Tables {
    pub(super) fn open(args: &CutArgs, files: &[PathBuf]) -> Result<Tables, CliError> {
        let inputs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
        let open = |path: Option<&Path>| {
            path.map(|p| AtomicFile::create(p, args.force, &inputs))
                .transpose()
        };
        Ok(Tables {
            summary: open(args.summary.as_deref())?,
            curves: open(args.curves.as_deref())?,
        })
    }

    /// Writes and commits the tables of `reports`.
    pub(super) fn write(self, reports: &[CutReport]) -> Result<(), CliError> {
        if let Some(mut file) = self.summary {
            report::write_csv(file.writer(), reports, Some(report::SUMMARY))?;
            file.commit_unsynced()?;
        }
        if let Some(mut file) = self.curves {
            write_curves(file.writer(), reports)?;
            file.commit_unsynced()?;
        }
        Ok(())
    }
}

/// `--curves`: one row per phase and percent of every file, with the mean and SD curves.
fn write_curves(out: &mut dyn Write, reports: &[CutReport]) -> Result<(), CliError> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(["file", "phase", "percent", "value", "mean", "sd", "outlier"])?;
    for report in reports {
        let Some(comparison) = &report.comparison else {
            continue;
        };
        let last = comparison.points.saturating_sub(1).max(1) as f64;
        for compared in &comparison.phases {
            for (k, v) in compared.curve.iter().enumerate() {
                writer.write_record([
                    report.file.clone(),
                    compared.phase.to_string(),
                    (100.0 * k as f64 / last).to_string(),
                    v.to_string(),
                    comparison
                        .mean
                        .get(k)
                        .map_or_else(String::new, |m| m.to_string()),
                    comparison
                        .sd
                        .get(k)
                        .map_or_else(String::new, |m| m.to_string()),
                    compared.outlier.to_string(),
                ])?;
            }
        }
    }
    writer.flush()?;
    Ok(())
}
