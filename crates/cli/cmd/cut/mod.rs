//! `c3dcut cut`: find the repeating phases of a movement and write each to its own C3D file.
//!
//! The job is the `c3d-cut` library's ([`c3d_cut::cut`], [`c3d_cut::CutReport`]); this module
//! holds what is the command line's: the options from the arguments, the run over every
//! input (`batch`: in parallel, reported in input order), the text table, JSON and CSV
//! (`report`), the CSV files of a whole run (`tables`: `--summary`, `--curves`), the plots'
//! files and the exit code.

mod batch;
mod opensim;
mod report;
mod tables;

use std::io::Write;
use std::path::{Path, PathBuf};

use c3d_cut::plot::Format;
use c3d_cut::{CutOptions, CutReport, FrameWindow, PhaseFileOptions};
use motion_phases::{Boundary, Config, Method, RobustOptions};

use super::cut_error;
use crate::cli::{BoundaryArg, CutArgs, MethodArg};
use crate::output::{diag, AtomicFile, CliError};
use crate::Progress;

use self::tables::Tables;

/// Runs `c3dcut cut`: cuts every input (in parallel), reports each in input order, and
/// returns 2 when a file could not be cut, 1 when one had no phase, 0 otherwise.
pub fn run(
    args: &CutArgs,
    out: &mut dyn Write,
    err: &mut dyn Write,
    progress: Progress,
) -> Result<u8, CliError> {
    let options = options(args)?;
    let files = c3d_cut::files::inputs(&args.files).map_err(|e| CliError::msg(e.to_string()))?;
    let plan = batch::Plan::new(args, &files, options.wants_signal())?;
    let tables = Tables::open(args, &files)?;
    let outcomes = batch::map_in_order(files.len(), args.jobs, progress, |k| {
        let mut diagnostics = Vec::new();
        let target = plan.plot(k).map(|p| (p, plan.plot_format()));
        let mut plot = Ok(());
        let cut = cut_one(
            args,
            &options,
            &files[k],
            target,
            &mut diagnostics,
            &mut plot,
        );
        Outcome {
            cut,
            plot,
            diagnostics,
        }
    })?;
    let mut tally = report_each(args, outcomes, &files, out, err)?;
    if args.format.json {
        report::write_json(out, &tally.reports, files.len() == 1)?;
    } else if args.format.csv {
        report::write_csv(out, &tally.reports, None)?;
    }
    // A plot that could not be written never loses the report: the error comes after it.
    out.flush()?;
    for e in tally.plot_errors.drain(..) {
        diag(err, e);
    }
    tables.write(&tally.reports)?;
    Ok(tally.exit_code(files.len(), err))
}

/// What cutting one file gave: its report (or why not), whether its plot was written, and the
/// diagnostics to print before the report.
struct Outcome {
    cut: Result<CutReport, CliError>,
    plot: Result<(), CliError>,
    diagnostics: Vec<u8>,
}

/// What the files of a run gave: the reports of those that were cut, how many failed or had
/// no phase, and the plots that could not be written (reported after the reports).
#[derive(Default)]
struct Tally {
    reports: Vec<CutReport>,
    failures: usize,
    empty: usize,
    plot_errors: Vec<CliError>,
    plot_failures: usize,
}

impl Tally {
    /// 2 when a file failed or its plot could not be written (with a count of them for a
    /// batch), 1 when one had no phase.
    fn exit_code(&self, files: usize, err: &mut dyn Write) -> u8 {
        if files > 1 && self.failures > 0 {
            let n = self.failures;
            diag(err, format_args!("{n} of {files} files could not be cut"));
        }
        if files > 1 && self.plot_failures > 0 {
            let n = self.plot_failures;
            diag(
                err,
                format_args!("{n} of {files} plots could not be written"),
            );
        }
        if self.failures > 0 || self.plot_failures > 0 {
            2
        } else if self.empty > 0 {
            1
        } else {
            0
        }
    }
}

/// Writes each file's diagnostics, and its text report unless the run reports as JSON or CSV,
/// in input order; says which files had no phase and why. A closed stdout stops the run.
fn report_each(
    args: &CutArgs,
    outcomes: Vec<Outcome>,
    files: &[PathBuf],
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<Tally, CliError> {
    let mut tally = Tally::default();
    let text = !args.format.json && !args.format.csv;
    for (outcome, path) in outcomes.into_iter().zip(files) {
        err.write_all(&outcome.diagnostics)?;
        match outcome.cut {
            Ok(report) => {
                if report.phases.is_empty() {
                    let reasons: Vec<&str> = (report.cut_warnings().iter())
                        .map(|w| w.message.as_str())
                        .collect();
                    let (path, reasons) = (path.display(), reasons.join("; "));
                    diag(err, format_args!("{path}: no phases found ({reasons})"));
                    tally.empty += 1;
                }
                if text {
                    report::write_text(out, &report)?;
                }
                tally.reports.push(report);
                if let Err(e) = outcome.plot {
                    tally.plot_failures += 1;
                    if text {
                        out.flush()?;
                        diag(err, e);
                    } else {
                        tally.plot_errors.push(e);
                    }
                }
            }
            Err(e) if e.is_broken_pipe() => return Err(e),
            Err(e) => {
                diag(err, e);
                tally.failures += 1;
            }
        }
    }
    Ok(tally)
}

/// The cut's options from the arguments; the robust method's options with `--method paper`
/// are refused.
fn options(args: &CutArgs) -> Result<CutOptions, CliError> {
    let robust = RobustArgs {
        lowpass: args.lowpass,
        min_phase: args.min_phase,
        hysteresis: args.hysteresis,
        max_gap: args.max_gap,
    };
    let config = config(args.method, args.boundary, &robust)?;
    Ok(CutOptions {
        signal: args.signal.clone(),
        marker: args.marker.clone(),
        reference: args.reference.clone(),
        at_events: args.at_events.clone(),
        context: args.context.clone(),
        frames: args.frames.map(|r| FrameWindow {
            first: r.first.map(i64::from),
            last: r.last.map(i64::from),
        }),
        config,
    })
}

/// The robust method's options as given (`--lowpass --min-phase --hysteresis --max-gap`).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct RobustArgs {
    /// `--lowpass`.
    pub lowpass: Option<f64>,
    /// `--min-phase`.
    pub min_phase: Option<f64>,
    /// `--hysteresis`.
    pub hysteresis: Option<f64>,
    /// `--max-gap`.
    pub max_gap: Option<f64>,
}

/// The detector's configuration from `--method`, `--boundary` and the robust method's
/// options (shared by `cut` and `events -m`); those options with `--method paper` are
/// refused by name.
pub(crate) fn config(
    method: MethodArg,
    boundary: BoundaryArg,
    robust: &RobustArgs,
) -> Result<Config, CliError> {
    let robust_only = [
        ("--lowpass", robust.lowpass.is_some()),
        ("--min-phase", robust.min_phase.is_some()),
        ("--hysteresis", robust.hysteresis.is_some()),
        ("--max-gap", robust.max_gap.is_some()),
    ];
    let method = match method {
        // The paper's method has no options to put them in: refuse them by name.
        MethodArg::Paper => match robust_only.iter().find(|(_, set)| *set) {
            Some((flag, _)) => {
                return Err(CliError::msg(format!(
                    "{flag} tunes the robust method; the paper's method has no options"
                )))
            }
            None => Method::Paper,
        },
        MethodArg::Robust => {
            let defaults = RobustOptions::default();
            Method::Robust(RobustOptions {
                lowpass_hz: robust.lowpass.or(defaults.lowpass_hz),
                min_phase_s: robust.min_phase.or(defaults.min_phase_s),
                hysteresis: robust.hysteresis.unwrap_or(defaults.hysteresis),
                max_gap_s: robust.max_gap.unwrap_or(defaults.max_gap_s),
                ..defaults
            })
        }
    };
    let boundary = match boundary {
        BoundaryArg::Min => Boundary::Min,
        BoundaryArg::Max => Boundary::Max,
    };
    Ok(Config { method, boundary })
}

/// Cuts one file into its report and writes its phase files; its plot, when asked for, is
/// drawn into `target`, and whether that worked goes to `plotted`, so that a plot that cannot
/// be written does not lose the report.
fn cut_one(
    args: &CutArgs,
    options: &CutOptions,
    path: &Path,
    target: Option<(&Path, Format)>,
    err: &mut dyn Write,
    plotted: &mut Result<(), CliError>,
) -> Result<CutReport, CliError> {
    // Every frame is read when there is a signal or phase files to write: map them all at
    // once then; a cut at events into a report only needs the header and parameters.
    let data = if options.wants_signal() || !args.no_files {
        c3d::FileData::open_populated(path)?
    } else {
        c3d::FileData::open(path)?
    };
    let file = data.parse()?;
    super::print_warnings(err, path, &file);
    opensim::check(args, &file, path)?;
    let mut report = c3d_cut::cut(&file, options).map_err(|e| cut_error(e, path))?;
    report.file = path.display().to_string();
    if !args.no_files {
        let dir = args
            .out_dir
            .clone()
            .unwrap_or_else(|| c3d_cut::files::phases_dir(path));
        let how = PhaseFileOptions {
            stem: c3d_cut::files::stem(path),
            force: args.force,
            skip_flagged: args.skip_flagged,
            input: Some(path.to_path_buf()),
        };
        report
            .write_phases(&file, &dir, &how)
            .map_err(|e| cut_error(e, path))?;
        opensim::write_beside(args, &file, &report, path, err)?;
    }
    if let Some(target) = target {
        *plotted = write_plot(args, path, target, &report);
    }
    Ok(report)
}

/// Draws the plot of `report` into `target` in `format`, creating its missing parent folders
/// as `-o` does.
fn write_plot(
    args: &CutArgs,
    path: &Path,
    (target, format): (&Path, Format),
    report: &CutReport,
) -> Result<(), CliError> {
    let fail = |m: String| CliError::msg(format!("{}: {m}", path.display()));
    let bytes = report.plot(format).map_err(|e| fail(e.to_string()))?;
    if let Some(parent) = target.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .map_err(|e| fail(format!("plot: {}: {e}", parent.display())))?;
    }
    let mut output = AtomicFile::create(target, args.force, &[path])?;
    output.writer().write_all(&bytes)?;
    // Like the phase files: a batch writes one per input, and a sync each would cost more
    // than the drawing.
    output.commit_unsynced()?;
    Ok(())
}
