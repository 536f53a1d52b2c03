//! `c3dcut cut`: find the repeating phases of a movement and write each to its own C3D file.
//!
//! The phases come from a signal (`detect`) or from the file's own events (`--at-events`);
//! either way every report compares them (`compare`), and several inputs are cut in parallel
//! (`batch`) with the output in input order. This module holds the configuration, the run
//! and the cut of one file; `signal` builds what is segmented and `report` writes the
//! text table, JSON and CSV.

mod batch;
mod compare;
mod events;
mod report;
mod signal;

use std::io::Write;
use std::path::{Path, PathBuf};

use super::info::WarningInfo;
use crate::cli::{BoundaryArg, CutArgs, MethodArg};
use crate::output::{diag, AtomicFile, CliError};
use motion_phases::{Boundary, Config};

use self::compare::Totals;
use self::report::{PhaseRow, Report};
use self::signal::{build_signal, wants_signal};

pub fn run(args: &CutArgs, out: &mut dyn Write, err: &mut dyn Write) -> Result<u8, CliError> {
    let config = config(args)?;
    let files = batch::inputs(&args.files)?;
    let plan = batch::Plan::new(args, &files)?;
    let inputs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    // The CSV outputs are opened first, so an existing one is refused before any work.
    let mut summary = args
        .summary
        .as_deref()
        .map(|p| AtomicFile::create(p, args.force, &inputs))
        .transpose()?;
    let mut curves = args
        .curves
        .as_deref()
        .map(|p| AtomicFile::create(p, args.force, &inputs))
        .transpose()?;
    let n = files.len();
    let outcomes = batch::map_in_order(n, args.jobs, |k| {
        let mut diagnostics = Vec::new();
        let path = &files[k];
        let r = cut_one(args, &config, path, plan.plot(k), &mut diagnostics);
        (r, diagnostics)
    })?;
    let mut reports = Vec::new();
    let mut failures = 0;
    let mut empty = 0;
    for ((r, diagnostics), path) in outcomes.into_iter().zip(&files) {
        err.write_all(&diagnostics)?;
        match r {
            Ok(r) => {
                if r.phases.is_empty() {
                    diag(
                        err,
                        format_args!(
                            "{}: no phases found ({})",
                            path.display(),
                            r.warnings
                                .iter()
                                .map(|w| w.message.as_str())
                                .collect::<Vec<_>>()
                                .join("; ")
                        ),
                    );
                    empty += 1;
                }
                if !args.format.json && !args.format.csv {
                    report::write_text(out, &r)?;
                }
                reports.push(r);
            }
            Err(e) if e.is_broken_pipe() => return Err(e),
            Err(e) => {
                diag(err, e);
                failures += 1;
            }
        }
    }
    if args.format.json {
        report::write_json(out, &reports, n == 1)?;
    } else if args.format.csv {
        report::write_csv(out, &reports)?;
    }
    if let Some(mut f) = summary.take() {
        compare::write_summary(f.writer(), &reports)?;
        f.commit_unsynced()?;
    }
    if let Some(mut f) = curves.take() {
        compare::write_curves(f.writer(), &reports)?;
        f.commit_unsynced()?;
    }
    if failures > 0 {
        if n > 1 {
            diag(
                err,
                format_args!("{failures} of {n} files could not be cut"),
            );
        }
        return Ok(2);
    }
    Ok(if empty > 0 { 1 } else { 0 })
}

fn config(args: &CutArgs) -> Result<Config, CliError> {
    let mut c = match args.method {
        MethodArg::Paper => Config::paper(),
        MethodArg::Robust => Config::robust(),
    };
    c.boundary = match args.boundary {
        BoundaryArg::Min => Boundary::Min,
        BoundaryArg::Max => Boundary::Max,
    };
    let robust_only = [
        ("--lowpass", args.lowpass.is_some()),
        ("--min-phase", args.min_phase.is_some()),
        ("--hysteresis", args.hysteresis.is_some()),
        ("--max-gap", args.max_gap.is_some()),
    ];
    if args.method == MethodArg::Paper {
        if let Some((flag, _)) = robust_only.iter().find(|(_, set)| *set) {
            return Err(CliError::msg(format!(
                "{flag} tunes the robust method; the paper's method has no options"
            )));
        }
    }
    if let Some(v) = args.lowpass {
        c.robust.lowpass_hz = Some(v);
    }
    if let Some(v) = args.min_phase {
        c.robust.min_phase_s = Some(v);
    }
    if let Some(v) = args.hysteresis {
        c.robust.hysteresis = v;
    }
    if let Some(v) = args.max_gap {
        c.robust.max_gap_s = v;
    }
    Ok(c)
}

/// A phase's place and, with a signal, its statistics.
struct Cut {
    phase: usize,
    /// 0-based sample indices.
    start: usize,
    end: usize,
    stats: Option<motion_phases::Phase>,
}

fn cut_one(
    args: &CutArgs,
    config: &Config,
    path: &Path,
    plot: Option<&Path>,
    err: &mut dyn Write,
) -> Result<Report, CliError> {
    let data = c3d::FileData::open(path)?;
    let file = data.parse()?;
    super::print_warnings(err, path, &file);
    let fail = |m: String| CliError::msg(format!("{}: {m}", path.display()));
    let signal = if wants_signal(args) {
        Some(build_signal(args, &file, path)?)
    } else {
        None
    };
    let rate = file.points().rate;
    if !(rate.is_finite() && rate > 0.0) {
        return Err(fail(format!("the point rate {rate} Hz is not usable")));
    }
    let first = u64::from(file.first_frame());
    let mut warnings = Vec::new();
    let mut at_events = None;
    let (cuts, seg) = match &args.at_events {
        Some(label) => {
            let used = events::select(&file, label, args.context.as_deref());
            warnings.extend(used.problem.clone().map(|message| WarningInfo {
                code: "too-few-events".into(),
                message,
                offset: None,
            }));
            let bounds: Vec<usize> = used
                .frames
                .iter()
                .map(|&f| (u64::from(f) - first) as usize)
                .collect();
            let stats = match &signal {
                Some((values, _, _)) => {
                    let max_gap = (config.robust.max_gap_s * rate).round().max(0.0) as usize;
                    motion_phases::compare::phases_between(
                        values,
                        rate,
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
                    [a, b] => Some(Cut {
                        phase,
                        start: *a,
                        end: *b,
                        stats: stats.iter().find(|p| p.phase == phase).cloned(),
                    }),
                    _ => None,
                })
                .collect();
            at_events = Some(used);
            (cuts, None)
        }
        None => {
            let values = signal.as_ref().map(|s| s.0.as_slice()).unwrap_or_default();
            let seg =
                motion_phases::detect(values, rate, config).map_err(|e| fail(e.to_string()))?;
            warnings.extend(seg.warnings.iter().map(WarningInfo::of_phases));
            let cuts = seg
                .phases
                .iter()
                .map(|p| Cut {
                    phase: p.phase,
                    start: p.start,
                    end: p.end,
                    stats: Some(p.clone()),
                })
                .collect();
            (cuts, Some(seg))
        }
    };

    let stem = path
        .file_stem()
        .map_or_else(|| "c3d".into(), |s| s.to_string_lossy().into_owned());
    let out_dir = (!args.no_files).then(|| {
        args.out_dir
            .clone()
            .unwrap_or_else(|| path.with_file_name(format!("{stem}_phases")))
    });
    let mut phase_files: Vec<Option<PathBuf>> = vec![None; cuts.len()];
    if let (Some(dir), false) = (&out_dir, cuts.is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| fail(format!("{}: {e}", dir.display())))?;
        let width = cuts.len().to_string().len().max(2);
        // Check every target first, so a refusal leaves nothing half-written.
        let targets: Vec<PathBuf> = cuts
            .iter()
            .map(|p| dir.join(format!("{stem}_phase{:0width$}.c3d", p.phase)))
            .collect();
        if !args.force {
            if let Some(t) = targets.iter().find(|t| t.exists()) {
                return Err(CliError::msg(format!(
                    "{}: already exists (use --force to overwrite)",
                    t.display()
                )));
            }
        }
        for (k, (p, target)) in cuts.iter().zip(&targets).enumerate() {
            if args.skip_flagged && p.stats.as_ref().is_some_and(|s| !s.flags.is_empty()) {
                continue;
            }
            let a = first + p.start as u64;
            let b = first + p.end as u64;
            let mut editor = c3d::Editor::new(&file);
            editor
                .frames(a as u32, b as u32)
                .map_err(|e| fail(e.to_string()))?;
            let mut af = AtomicFile::create(target, args.force, &[path])?;
            editor
                .write_to_file(af.file()?)
                .map_err(|e| fail(e.to_string()))?;
            af.commit_unsynced()?;
            phase_files[k] = Some(target.clone());
        }
    }
    let stats: Vec<motion_phases::Phase> = cuts.iter().filter_map(|c| c.stats.clone()).collect();
    let comparison = (!cuts.is_empty())
        .then(|| {
            let values = signal.as_ref().map(|s| s.0.as_slice());
            compare::build(values, &stats, &cuts_durations(&cuts, rate))
        })
        .transpose()
        .map_err(|e| fail(e.to_string()))?;
    let phases: Vec<PhaseRow> = cuts
        .iter()
        .zip(phase_files)
        .map(|(c, f)| {
            let p = c.stats.as_ref();
            let cmp = comparison.as_ref().and_then(|x| x.phase(c.phase));
            let duration_s = (c.end - c.start) as f64 / rate;
            PhaseRow {
                phase: c.phase,
                start_frame: first + c.start as u64,
                end_frame: first + c.end as u64,
                frames: c.end - c.start + 1,
                max: p.map(|p| p.max),
                min: p.map(|p| p.min),
                mean: p.map(|p| p.mean),
                range: p.map(|p| p.range),
                duration_s,
                finish_frame: p.map(|p| first + p.opposite as u64),
                drive_s: p.map(|p| p.drive_s),
                recovery_s: p.map(|p| p.recovery_s),
                drive_recovery_ratio: p.and_then(|p| p.drive_recovery_ratio),
                rate_per_min: (duration_s > 0.0).then(|| 60.0 / duration_s),
                valid_frames: p.map(|p| p.valid_frames),
                flags: p.map(|p| p.flags.clone()).unwrap_or_default(),
                local: p.and_then(|p| p.local.clone()),
                rms_from_mean: cmp.and_then(|x| x.rms_from_mean),
                outlier: cmp.is_some_and(|x| x.outlier),
                file: f.map(|f| f.display().to_string()),
            }
        })
        .collect();
    if let Some(target) = plot {
        let Some((values, what, units)) = &signal else {
            return Err(fail("--plot needs a signal: give --marker".into()));
        };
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
            rate,
            first,
            midline: seg.as_ref().map(|s| s.midline),
            thresholds: seg
                .as_ref()
                .map(|s| {
                    s.boundaries
                        .iter()
                        .map(|b| (b.index, b.threshold))
                        .collect()
                })
                .unwrap_or_default(),
            boundaries: cut_bounds(&cuts),
            phases: phases
                .iter()
                .zip(&cuts)
                .map(|(r, c)| crate::plot::PlotPhase {
                    phase: r.phase,
                    start: c.start,
                    end: c.end,
                    flagged: !r.flags.is_empty(),
                    outlier: r.outlier,
                    local: r.local.as_ref().map(|l| (l.midline, l.band)),
                })
                .collect(),
            curves: comparison
                .as_ref()
                .map(|c| c.curves.as_slice())
                .unwrap_or_default(),
            mean: comparison
                .as_ref()
                .map(|c| c.mean.as_slice())
                .unwrap_or_default(),
            sd: comparison
                .as_ref()
                .map(|c| c.sd.as_slice())
                .unwrap_or_default(),
        };
        let svg = crate::plot::svg(&input).map_err(|e| fail(format!("plot: {e}")))?;
        let mut af = AtomicFile::create(target, args.force, &[path])?;
        af.writer().write_all(svg.as_bytes())?;
        // Like the phase files: a batch writes one per input, and a sync each would cost more
        // than the drawing.
        af.commit_unsynced()?;
    }
    let totals = Totals::of(&phases);
    let (signal, units) = match signal {
        Some((_, what, units)) => (Some(what), units),
        None => (None, String::new()),
    };
    let method = match (&seg, args.method) {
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
        midline: seg.as_ref().map(|s| s.midline),
        at_events,
        first_frame: file.first_frame(),
        frame_count: file.frame_count(),
        phases,
        comparison,
        totals,
        warnings,
        params: seg.map(|s| s.params),
        out_dir: out_dir.map(|d| d.display().to_string()),
    })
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
