//! The CSV files of a whole run: `--summary` (one row per phase of every file) and `--curves`
//! (the time-normalised curves).

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::cli::CutArgs;
use crate::output::{AtomicFile, CliError};

use super::report::{num, Report};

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
    pub(super) fn write(self, reports: &[Report]) -> Result<(), CliError> {
        if let Some(mut file) = self.summary {
            write_summary(file.writer(), reports)?;
            file.commit_unsynced()?;
        }
        if let Some(mut file) = self.curves {
            write_curves(file.writer(), reports)?;
            file.commit_unsynced()?;
        }
        Ok(())
    }
}

/// `--summary`: one row per phase of every file.
fn write_summary(out: &mut dyn Write, reports: &[Report]) -> Result<(), CliError> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record([
        "file",
        "phase",
        "start_frame",
        "end_frame",
        "frames",
        "duration_s",
        "max",
        "min",
        "mean",
        "rate_per_min",
        "rms_from_mean",
        "outlier",
        "flags",
        "events",
    ])?;
    for report in reports {
        for phase in &report.phases {
            writer.write_record([
                report.file.clone(),
                phase.phase.to_string(),
                phase.start_frame.to_string(),
                phase.end_frame.to_string(),
                phase.frames.to_string(),
                phase.duration_s.to_string(),
                num(phase.max),
                num(phase.min),
                num(phase.mean),
                num(phase.rate_per_min),
                num(phase.rms_from_mean),
                phase.outlier.to_string(),
                phase.flags_cell(),
                phase.events_cell(),
            ])?;
        }
    }
    writer.flush()?;
    Ok(())
}

/// `--curves`: one row per phase and percent of every file, with the mean and SD curves.
fn write_curves(out: &mut dyn Write, reports: &[Report]) -> Result<(), CliError> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(["file", "phase", "percent", "value", "mean", "sd", "outlier"])?;
    for report in reports {
        let Some(comparison) = &report.comparison else {
            continue;
        };
        let last = comparison.points.saturating_sub(1).max(1) as f64;
        for (phase, curve) in &comparison.curves {
            let outlier = comparison.phase(*phase).is_some_and(|p| p.outlier);
            for (k, v) in curve.iter().enumerate() {
                writer.write_record([
                    report.file.clone(),
                    phase.to_string(),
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
                    outlier.to_string(),
                ])?;
            }
        }
    }
    writer.flush()?;
    Ok(())
}
