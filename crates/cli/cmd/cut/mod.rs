//! `c3dcut cut`: find the repeating phases of a movement and write each to its own C3D file.
//!
//! The phases come from a signal (`detect`) or from the file's own events (`--at-events`);
//! either way every report compares them (`compare`), and several inputs are cut in parallel
//! (`batch`) with the output in input order. This module holds the configuration, the run
//! and the cut of one file; `signal` builds what is segmented, `report` writes the
//! text table, JSON and CSV, and `tables` the CSV files of a whole run (`--summary`,
//! `--curves`).

mod batch;
mod compare;
mod events;
mod report;
mod signal;
mod tables;

use rayon::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::info::WarningInfo;
use crate::cli::{BoundaryArg, CutArgs, FrameRange, MethodArg};
use crate::output::{diag, occupied, save_c3d, AtomicFile, CliError};
use crate::plot::Format;
use crate::Progress;
use motion_phases::{Boundary, Config, Method, RobustOptions};

use self::compare::ComparisonReport;
use self::events::EventsUsed;
use self::report::{BoundaryRow, PhaseRow, Report, Totals};
use self::signal::{build_signal, wants_signal, Sampling, Signal};
use self::tables::Tables;

/// Runs `c3dcut cut`: cuts every input (in parallel), reports each in input order, and
/// returns 2 when a file could not be cut, 1 when one had no phase, 0 otherwise.
pub fn run(
    args: &CutArgs,
    out: &mut dyn Write,
    err: &mut dyn Write,
    progress: Progress,
) -> Result<u8, CliError> {
    let config = config(args)?;
    let files = batch::inputs(&args.files)?;
    let plan = batch::Plan::new(args, &files)?;
    let tables = Tables::open(args, &files)?;
    let outcomes = batch::map_in_order(files.len(), args.jobs, progress, |k| {
        let mut diagnostics = Vec::new();
        let target = plan.plot(k).map(|p| (p, plan.plot_format()));
        let mut plot = Ok(());
        let cut = cut_one(
            args,
            &config,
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
        report::write_csv(out, &tally.reports)?;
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
    cut: Result<Report, CliError>,
    plot: Result<(), CliError>,
    diagnostics: Vec<u8>,
}

/// What the files of a run gave: the reports of those that were cut, how many failed or had
/// no phase, and the plots that could not be written (reported after the reports).
struct Tally {
    reports: Vec<Report>,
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
            diag(
                err,
                format_args!("{} of {files} files could not be cut", self.failures),
            );
        }
        if files > 1 && self.plot_failures > 0 {
            diag(
                err,
                format_args!(
                    "{} of {files} plots could not be written",
                    self.plot_failures
                ),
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
    let mut tally = Tally {
        reports: Vec::new(),
        failures: 0,
        empty: 0,
        plot_errors: Vec::new(),
        plot_failures: 0,
    };
    let text = !args.format.json && !args.format.csv;
    for (outcome, path) in outcomes.into_iter().zip(files) {
        let Outcome {
            cut,
            plot,
            diagnostics,
        } = outcome;
        err.write_all(&diagnostics)?;
        match cut {
            Ok(report) => {
                if report.phases.is_empty() {
                    let reasons: Vec<&str> =
                        report.warnings.iter().map(|w| w.message.as_str()).collect();
                    diag(
                        err,
                        format_args!(
                            "{}: no phases found ({})",
                            path.display(),
                            reasons.join("; ")
                        ),
                    );
                    tally.empty += 1;
                }
                if text {
                    report::write_text(out, &report)?;
                }
                tally.reports.push(report);
                if let Err(e) = plot {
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

fn config(args: &CutArgs) -> Result<Config, CliError> {
    let robust_only = [
        ("--lowpass", args.lowpass.is_some()),
        ("--min-phase", args.min_phase.is_some()),
        ("--hysteresis", args.hysteresis.is_some()),
        ("--max-gap", args.max_gap.is_some()),
    ];
    let method = match args.method {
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
                lowpass_hz: args.lowpass.or(defaults.lowpass_hz),
                min_phase_s: args.min_phase.or(defaults.min_phase_s),
                hysteresis: args.hysteresis.unwrap_or(defaults.hysteresis),
                max_gap_s: args.max_gap.unwrap_or(defaults.max_gap_s),
                ..defaults
            })
        }
    };
    let boundary = match args.boundary {
        BoundaryArg::Min => Boundary::Min,
        BoundaryArg::Max => Boundary::Max,
    };
    Ok(Config { method, boundary })
}

/// A phase's place and, with a signal, its statistics.
struct Cut {
    phase: usize,
    /// 0-based sample indices of the signal (frame indices without a signal, or for a marker
    /// signal; see [`Sampling`]).
    start: usize,
    end: usize,
    stats: Option<motion_phases::Phase>,
}

/// Cuts one file into its report; its plot, when asked for, is drawn into `target`, and
/// whether that worked goes to `plotted`, so that a plot that cannot be written does not
/// lose the report.
fn cut_one(
    args: &CutArgs,
    config: &Config,
    path: &Path,
    target: Option<(&Path, Format)>,
    err: &mut dyn Write,
    plotted: &mut Result<(), CliError>,
) -> Result<Report, CliError> {
    // Every frame is read when there is a signal or phase files to write: map them all at
    // once then; a cut at events into a report only needs the header and parameters.
    let data = if wants_signal(args) || !args.no_files {
        c3d::FileData::open_populated(path)?
    } else {
        c3d::FileData::open(path)?
    };
    let whole = data.parse()?;
    super::print_warnings(err, path, &whole);
    let fail = |m: String| CliError::msg(format!("{}: {m}", path.display()));
    // `--frames A..B`: the window, cropped as `crop` crops it, so the cut is the cut of the
    // cropped file.
    let window = args
        .frames
        .map(|range| crop_window(&whole, range).map_err(fail))
        .transpose()?;
    let (file_first, file_frames) = (whole.first_frame(), whole.frame_count());
    let start_s = whole.clock().time(file_first);
    let file = match &window {
        Some((bytes, _)) => c3d::C3dFile::parse(bytes).map_err(|e| fail(e.to_string()))?,
        None => whole,
    };
    // Frames of the capture before the window (`crop` checked that it starts in the file).
    let skipped = (file.first_frame() - file_first).max(0) as usize;
    let rate = file.point_info().rate;
    if !(rate.is_finite() && rate > 0.0) {
        return Err(fail(format!("the point rate {rate} Hz is not usable")));
    }
    let (signal, sampling) = if wants_signal(args) {
        let (signal, sampling) = build_signal(args, &file, path)?;
        (Some(signal), sampling.starting(skipped))
    } else {
        (None, Sampling::frames(rate).starting(skipped))
    };
    let sampling = sampling.timed_from(start_s);
    let first = file.first_frame().unsigned_abs();
    let values = signal.as_ref().map(|s| s.0.as_slice());
    let found = match &args.at_events {
        Some(label) => {
            cuts_at_events(args, config, &file, label, values, sampling).map_err(fail)?
        }
        None => cuts_detected(config, values.unwrap_or_default(), sampling).map_err(fail)?,
    };
    let Found {
        cuts,
        bounds,
        segmentation,
        at_events,
        warnings,
    } = found;
    let boundaries: Vec<BoundaryRow> = bounds
        .iter()
        .map(|&k| BoundaryRow {
            frame: first + sampling.frame_of(k) as u64,
            time_s: sampling.time_of(k),
        })
        .collect();
    let out_dir = (!args.no_files).then(|| {
        args.out_dir
            .clone()
            .unwrap_or_else(|| path.with_file_name(format!("{}_phases", stem(path))))
    });
    let phase_files = match &out_dir {
        Some(dir) if !cuts.is_empty() => {
            write_phase_files(args, &file, path, dir, &cuts, sampling)?
        }
        _ => vec![None; cuts.len()],
    };
    let stats: Vec<motion_phases::Phase> = cuts.iter().filter_map(|c| c.stats.clone()).collect();
    let comparison = (!cuts.is_empty())
        .then(|| compare::build(values, &stats, &cuts_durations(&cuts, sampling.rate)))
        .transpose()
        .map_err(|e| fail(e.to_string()))?;
    let timeline = events::timeline(&file);
    let mut phases = phase_rows(&cuts, phase_files, comparison.as_ref(), sampling, first);
    for row in &mut phases {
        row.events = events::within(&timeline, row.start_frame, row.end_frame);
    }
    if let Some(target) = target {
        *plotted = match &signal {
            Some(signal) => {
                let drawn = Drawn {
                    signal,
                    segmentation: segmentation.as_ref(),
                    cuts: &cuts,
                    phases: &phases,
                    comparison: comparison.as_ref(),
                    // Every sample of the signal, at its own rate.
                    rate: sampling.rate,
                };
                write_plot(args, path, target, &drawn)
            }
            None => Err(fail("--plot needs a signal: give --marker".into())),
        };
    }
    let totals = Totals::of(&phases);
    let note = signal
        .as_ref()
        .and_then(|s| sampling_note(&s.1, sampling, rate));
    let (signal, units) = match signal {
        Some((_, what, units)) => (Some(what), units),
        None => (None, String::new()),
    };
    let method = match (&segmentation, args.method) {
        (None, _) => "events",
        (Some(_), MethodArg::Paper) => "paper",
        (Some(_), MethodArg::Robust) => "robust",
    };
    Ok(Report {
        file: path.display().to_string(),
        signal,
        units,
        rate_hz: rate,
        method,
        boundary: config.boundary,
        midline: segmentation.as_ref().map(|s| s.midline),
        sample_rate_hz: sampling.rate,
        samples_per_frame: sampling.per_frame,
        sampling: note,
        boundaries,
        at_events,
        first_frame: file_first,
        frame_count: file_frames,
        window: window.as_ref().map(|(_, range)| *range),
        phases,
        comparison,
        totals,
        warnings,
        params: segmentation.map(|s| s.params),
        out_dir: out_dir.map(|d| d.display().to_string()),
    })
}

/// The frames `range` of `file` (open ends are the file's own), cropped as `crop` crops them:
/// the bytes of a C3D file holding just those frames, numbered as in `file`, and the range.
fn crop_window(file: &c3d::C3dFile<'_>, range: FrameRange) -> Result<(Vec<u8>, [i64; 2]), String> {
    let first = range.first.map_or(file.first_frame(), i64::from);
    let last = range.last.map_or(file.last_frame(), i64::from);
    let mut editor = c3d::Editor::new(file);
    editor
        .crop(first..=last)
        .map_err(|e| format!("--frames {first}..{last}: {e}"))?;
    let bytes = editor
        .to_vec()
        .map_err(|e| format!("--frames {first}..{last}: {e}"))?;
    Ok((bytes, [first, last]))
}

/// What the report says when the signal's samples are finer than the frames: `analog Angle at
/// 1250 Hz, frames at 1 Hz: boundaries at the sample, phase files in whole frames`.
fn sampling_note(what: &str, sampling: Sampling, frame_rate: f64) -> Option<String> {
    (sampling.per_frame > 1).then(|| {
        format!(
            "{what} at {} Hz, frames at {} Hz: boundaries at the sample, phase files in whole frames",
            sampling.rate, frame_rate
        )
    })
}

/// The phases found in one file, how, and what to warn about.
struct Found {
    cuts: Vec<Cut>,
    /// Every boundary, as a sample of the signal, sorted: the detector's accepted ones, or the
    /// events' frames; there may be one and no phase.
    bounds: Vec<usize>,
    /// The detector's result; `None` for `--at-events`.
    segmentation: Option<motion_phases::Segmentation>,
    /// `--at-events`: the events cut at.
    at_events: Option<EventsUsed>,
    warnings: Vec<WarningInfo>,
}

/// `--at-events`: phase k runs from event k to event k+1, with the signal's statistics when
/// there is a signal. An error when the label's events have several contexts and none was
/// chosen.
fn cuts_at_events(
    args: &CutArgs,
    config: &Config,
    file: &c3d::C3dFile<'_>,
    label: &str,
    values: Option<&[f64]>,
    sampling: Sampling,
) -> Result<Found, String> {
    let first = file.first_frame();
    let used = events::select(file, label, args.context.as_deref())?;
    let warnings = used
        .problem
        .clone()
        .map(|message| WarningInfo {
            code: "too-few-events".into(),
            message,
            offset: None,
        })
        .into_iter()
        .collect();
    // Each event at the first sample of its frame (`select` keeps only the file's frames).
    let bounds: Vec<usize> = used
        .frames
        .iter()
        .filter_map(|&f| usize::try_from(i64::from(f) - first).ok())
        .map(|f| sampling.sample_of(f))
        .collect();
    let stats = match values {
        Some(values) => {
            // The paper's method bridges no gap, but the events' phases flag long gaps
            // as the robust method would, at its (default) limit.
            let max_gap_s = config
                .robust_options()
                .map_or(RobustOptions::default().max_gap_s, |o| o.max_gap_s);
            let max_gap = (max_gap_s * sampling.rate).round().max(0.0) as usize;
            motion_phases::compare::phases_between(
                values,
                sampling.rate,
                &bounds,
                config.boundary,
                max_gap,
            )
        }
        None => Vec::new(),
    };
    let cuts: Vec<Cut> = bounds
        .windows(2)
        .zip(1..)
        .filter_map(|(w, phase)| match w {
            [start, end] => Some(Cut {
                phase,
                start: *start,
                end: *end,
                stats: stats.iter().find(|p| p.phase == phase).cloned(),
            }),
            _ => None,
        })
        .collect();
    Ok(Found {
        cuts,
        bounds,
        segmentation: None,
        at_events: Some(used),
        warnings,
    })
}

/// The detector's phases in the signal; an error as its message.
fn cuts_detected(config: &Config, values: &[f64], sampling: Sampling) -> Result<Found, String> {
    let segmentation =
        motion_phases::detect(values, sampling.rate, config).map_err(|e| e.to_string())?;
    let warnings = segmentation
        .warnings
        .iter()
        .map(WarningInfo::of_phases)
        .collect();
    let cuts = segmentation
        .phases
        .iter()
        .map(|p| Cut {
            phase: p.phase,
            start: p.start,
            end: p.end,
            stats: Some(p.clone()),
        })
        .collect();
    let bounds = segmentation.boundaries.iter().map(|b| b.index).collect();
    Ok(Found {
        cuts,
        bounds,
        segmentation: Some(segmentation),
        at_events: None,
        warnings,
    })
}

/// The input's file name without its extension (`c3d` when it has none).
fn stem(path: &Path) -> String {
    path.file_stem()
        .map_or_else(|| "c3d".into(), |s| s.to_string_lossy().into_owned())
}

/// Writes each phase to `dir/<stem>_phaseNN.c3d` (none when one exists, without --force;
/// none for a flagged phase with --skip-flagged); the file written for each phase.
fn write_phase_files(
    args: &CutArgs,
    file: &c3d::C3dFile<'_>,
    path: &Path,
    dir: &Path,
    cuts: &[Cut],
    sampling: Sampling,
) -> Result<Vec<Option<PathBuf>>, CliError> {
    let fail = |m: String| CliError::msg(format!("{}: {m}", path.display()));
    let stem = stem(path);
    let first = file.first_frame().unsigned_abs();
    std::fs::create_dir_all(dir).map_err(|e| fail(format!("{}: {e}", dir.display())))?;
    let width = cuts.len().to_string().len().max(2);
    // The phases to write, each with its target; `--skip-flagged` leaves flagged ones out.
    let targets: Vec<Option<PathBuf>> = cuts
        .iter()
        .map(|cut| {
            let skipped =
                args.skip_flagged && cut.stats.as_ref().is_some_and(|s| !s.flags.is_empty());
            (!skipped).then(|| dir.join(format!("{stem}_phase{:0width$}.c3d", cut.phase)))
        })
        .collect();
    // Check every target first, so a refusal leaves nothing half-written.
    if !args.force {
        if let Some(existing) = targets.iter().flatten().find(|t| occupied(t)) {
            return Err(CliError::msg(format!(
                "{}: already exists (use --force to overwrite)",
                existing.display()
            )));
        }
    }
    // The files are independent, so the pool's threads share them: a lone file's phases
    // are written on every core, and in a batch a thread that has finished its files helps
    // with another's instead of waiting (the kernel's copy into the page cache is the cost).
    let write_one = |cut: &Cut, target: &Path| -> Result<(), CliError> {
        // The whole frames holding the boundary samples.
        let first_frame = first + sampling.frame_of(cut.start) as u64;
        let last_frame = first + sampling.frame_of(cut.end) as u64;
        let mut editor = c3d::Editor::new(file);
        editor
            .crop(first_frame as i64..=last_frame as i64)
            .map_err(|e| fail(e.to_string()))?;
        save_c3d(&editor, target, args.force, &[path], false, &path.display())
    };
    cuts.par_iter()
        .zip(&targets)
        .map(|(cut, target)| match target {
            Some(target) => write_one(cut, target).map(|()| Some(target.clone())),
            None => Ok(None),
        })
        .collect()
}

/// The report's rows: each phase's frames, statistics, comparison and file.
fn phase_rows(
    cuts: &[Cut],
    phase_files: Vec<Option<PathBuf>>,
    comparison: Option<&ComparisonReport>,
    sampling: Sampling,
    first: u64,
) -> Vec<PhaseRow> {
    cuts.iter()
        .zip(phase_files)
        .map(|(cut, phase_file)| {
            let stats = cut.stats.as_ref();
            let compared = comparison.and_then(|c| c.phase(cut.phase));
            let (start_time_s, end_time_s) =
                (sampling.time_of(cut.start), sampling.time_of(cut.end));
            let duration_s = (cut.end - cut.start) as f64 / sampling.rate;
            let (start, end) = (sampling.frame_of(cut.start), sampling.frame_of(cut.end));
            PhaseRow {
                phase: cut.phase,
                start_frame: first + start as u64,
                end_frame: first + end as u64,
                start_time_s,
                end_time_s,
                frames: end - start + 1,
                max: stats.map(|s| s.max),
                min: stats.map(|s| s.min),
                mean: stats.map(|s| s.mean),
                range: stats.map(|s| s.range),
                duration_s,
                finish_frame: stats.map(|s| first + sampling.frame_of(s.opposite) as u64),
                drive_s: stats.map(|s| s.drive_s),
                recovery_s: stats.map(|s| s.recovery_s),
                drive_recovery_ratio: stats.and_then(|s| s.drive_recovery_ratio),
                rate_per_min: (duration_s > 0.0).then(|| 60.0 / duration_s),
                valid_frames: stats.map(|s| s.valid_frames),
                flags: stats.map(|s| s.flags.clone()).unwrap_or_default(),
                local: stats.and_then(|s| s.local.clone()),
                rms_from_mean: compared.and_then(|c| c.rms_from_mean),
                outlier: compared.is_some_and(|c| c.outlier),
                file: phase_file.map(|f| f.display().to_string()),
                events: Vec::new(),
            }
        })
        .collect()
}

/// What the plot of one file draws.
struct Drawn<'a> {
    signal: &'a Signal,
    segmentation: Option<&'a motion_phases::Segmentation>,
    cuts: &'a [Cut],
    phases: &'a [PhaseRow],
    comparison: Option<&'a ComparisonReport>,
    rate: f64,
}

/// Draws the plot into `target` in `format`, creating its missing parent folders as `-o`
/// does.
fn write_plot(
    args: &CutArgs,
    path: &Path,
    (target, format): (&Path, Format),
    drawn: &Drawn<'_>,
) -> Result<(), CliError> {
    let (values, what, units) = drawn.signal;
    let segmentation = drawn.segmentation;
    let comparison = drawn.comparison;
    let input = crate::plot::PlotInput {
        title: &format!(
            "{}: {what}",
            path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into_owned()
            )
        ),
        units,
        values,
        rate: drawn.rate,
        midline: segmentation.map(|s| s.midline),
        thresholds: segmentation
            .map(|s| {
                s.boundaries
                    .iter()
                    .map(|b| (b.index, b.threshold))
                    .collect()
            })
            .unwrap_or_default(),
        boundaries: cut_bounds(drawn.cuts),
        phases: drawn
            .phases
            .iter()
            .zip(drawn.cuts)
            .map(|(row, cut)| crate::plot::PlotPhase {
                phase: row.phase,
                start: cut.start,
                end: cut.end,
                max: row.max,
                flagged: !row.flags.is_empty(),
                outlier: row.outlier,
                local: row.local.as_ref().map(|l| (l.midline, l.band)),
            })
            .collect(),
        curves: comparison.map(|c| c.curves.as_slice()).unwrap_or_default(),
        mean: comparison.map(|c| c.mean.as_slice()).unwrap_or_default(),
        sd: comparison.map(|c| c.sd.as_slice()).unwrap_or_default(),
    };
    let bytes = crate::plot::render(&input, format)
        .map_err(|e| CliError::msg(format!("{}: plot: {e}", path.display())))?;
    if let Some(parent) = target.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| {
            CliError::msg(format!(
                "{}: plot: {}: {e}",
                path.display(),
                parent.display()
            ))
        })?;
    }
    let mut output = AtomicFile::create(target, args.force, &[path])?;
    output.writer().write_all(&bytes)?;
    // Like the phase files: a batch writes one per input, and a sync each would cost more
    // than the drawing.
    output.commit_unsynced()?;
    Ok(())
}

/// Every phase's duration in seconds, in order.
fn cuts_durations(cuts: &[Cut], rate: f64) -> Vec<f64> {
    cuts.iter()
        .map(|c| (c.end - c.start) as f64 / rate)
        .collect()
}

/// The boundary samples: each phase's start, and the last phase's end.
fn cut_bounds(cuts: &[Cut]) -> Vec<usize> {
    let mut b: Vec<usize> = cuts.iter().map(|c| c.start).collect();
    b.extend(cuts.last().map(|c| c.end));
    b
}
