//! `c3dcut cut`: find the repeating phases of a movement and write each to its own C3D file.
//!
//! The phases come from a signal (`detect`) or from the file's own events (`--at-events`);
//! either way every report compares them (`compare`), and several inputs are cut in parallel
//! (`batch`) with the output in input order.

mod batch;
mod compare;
mod events;

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::cli::{axis_name, plane_name, BoundaryArg, CutArgs, MethodArg, SignalSpec};
use crate::output::{diag, AtomicFile, CliError};
use motion_phases::signal;
use motion_phases::{Boundary, Config};

use self::compare::{ComparisonReport, Totals};
use self::events::EventsUsed;

/// What was segmented, ready to report.
#[derive(Debug, Serialize)]
struct Report {
    file: String,
    /// What the statistics are of; `None` for `--at-events` without a signal.
    signal: Option<String>,
    units: String,
    rate_hz: f64,
    /// `paper`, `robust`, or `events` for `--at-events`.
    method: &'static str,
    boundary: Boundary,
    /// The detector's midline; `None` for `--at-events`.
    midline: Option<f64>,
    /// `--at-events`: the events cut at.
    at_events: Option<EventsUsed>,
    first_frame: u32,
    frame_count: usize,
    phases: Vec<PhaseRow>,
    comparison: Option<ComparisonReport>,
    totals: Totals,
    warnings: Vec<String>,
    params: Option<motion_phases::Params>,
    out_dir: Option<String>,
}

/// One phase, frames numbered as in the original file. The statistics of the signal are
/// `None` for `--at-events` without a signal.
#[derive(Debug, Serialize)]
struct PhaseRow {
    phase: usize,
    start_frame: u64,
    end_frame: u64,
    frames: usize,
    max: Option<f64>,
    min: Option<f64>,
    mean: Option<f64>,
    range: Option<f64>,
    duration_s: f64,
    /// The opposite extreme: in rowing, the finish between two catches.
    finish_frame: Option<u64>,
    drive_s: Option<f64>,
    recovery_s: Option<f64>,
    drive_recovery_ratio: Option<f64>,
    rate_per_min: Option<f64>,
    valid_frames: Option<usize>,
    flags: Vec<motion_phases::PhaseFlag>,
    /// RMS distance of the normalised phase from the mean curve (see `comparison`).
    rms_from_mean: Option<f64>,
    /// Beyond the comparison's outlier rule.
    outlier: bool,
    /// Robust: the local threshold and period the detector used here.
    #[serde(skip_serializing_if = "Option::is_none")]
    local: Option<motion_phases::PhaseLocal>,
    file: Option<String>,
}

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
                            r.warnings.join("; ")
                        ),
                    );
                    empty += 1;
                }
                if !args.format.json && !args.format.csv {
                    write_text(out, &r)?;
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
        if n == 1 {
            if let Some(r) = reports.first() {
                serde_json::to_writer_pretty(&mut *out, r)?;
                writeln!(out)?;
            }
        } else {
            serde_json::to_writer_pretty(&mut *out, &reports)?;
            writeln!(out)?;
        }
    } else if args.format.csv {
        write_csv(out, &reports)?;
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

/// A signal's values, its description and its units.
type Signal = (Vec<f64>, String, String);

/// The signal named by `--signal`, with a description and its units.
fn build_signal(args: &CutArgs, file: &c3d::C3dFile<'_>, path: &Path) -> Result<Signal, CliError> {
    let m = trajectory(file, args.marker.as_deref(), "moving", path)?;
    let r = trajectory(file, args.reference.as_deref(), "reference", path)?;
    let units = marker_units(file, args.marker.as_deref());
    let need = |v: Option<Vec<signal::Point>>, flag: &str| {
        v.ok_or_else(|| fail(path, format!("--signal {} needs {flag}", args.signal)))
    };
    let name = |s: &str| {
        args.marker.clone().unwrap_or_default() + s + &args.reference.clone().unwrap_or_default()
    };
    let ph = |e: motion_phases::Error| fail(path, e.to_string());
    Ok(match &args.signal {
        SignalSpec::Distance => {
            let (m, r) = (need(m, "--marker")?, need(r, "--reference")?);
            (
                signal::distance(&m, &r).map_err(ph)?,
                format!("3-D distance {}", name("–")),
                units,
            )
        }
        SignalSpec::Planar(plane) => {
            let (m, r) = (need(m, "--marker")?, need(r, "--reference")?);
            (
                signal::planar_distance(&m, &r, *plane).map_err(ph)?,
                format!("{} distance {}", plane_name(*plane), name("–")),
                units,
            )
        }
        SignalSpec::Coordinate(axis) => {
            let m = need(m, "--marker")?;
            let axis_name = axis_name(*axis);
            match r {
                Some(r) => (
                    signal::coordinate_difference(&m, &r, *axis).map_err(ph)?,
                    format!("{axis_name} of {}", name(" − ")),
                    units,
                ),
                None => (
                    signal::coordinate(&m, *axis),
                    format!("{axis_name} of {}", name("")),
                    units,
                ),
            }
        }
        SignalSpec::Speed => {
            let m = need(m, "--marker")?;
            (
                signal::speed(&m, file.points().rate).map_err(ph)?,
                format!("speed of {}", name("")),
                format!("{units}/s"),
            )
        }
        SignalSpec::Analog(channel) => analog_signal(file, channel, path)?,
    })
}

/// An error about the file at `path`.
fn fail(path: &Path, m: String) -> CliError {
    CliError::msg(format!("{}: {m}", path.display()))
}

/// The trajectory of the marker `name` (`what`: moving or reference), if one is named.
fn trajectory(
    file: &c3d::C3dFile<'_>,
    name: Option<&str>,
    what: &str,
    path: &Path,
) -> Result<Option<Vec<signal::Point>>, CliError> {
    let Some(name) = name else { return Ok(None) };
    let j = super::find_marker(file, name, path)?.ok_or_else(|| {
        fail(
            path,
            format!(
                "no {what} marker {name:?} (markers: {})",
                file.points().labels.join(", ")
            ),
        )
    })?;
    Ok(Some(
        file.trajectory(j)
            .into_iter()
            .map(|p| p.map(|c| c.map(f64::from)))
            .collect(),
    ))
}

/// The analog channel `channel`, averaged over each frame's samples (NaN where none is finite).
fn analog_signal(file: &c3d::C3dFile<'_>, channel: &str, path: &Path) -> Result<Signal, CliError> {
    let c = file.analog_index(channel).ok_or_else(|| {
        fail(
            path,
            format!(
                "no analog channel {channel:?} (channels: {})",
                file.analog().labels.join(", ")
            ),
        )
    })?;
    let spf = file.analog().samples_per_frame.max(1);
    let values: Vec<f64> = file
        .frames()
        .map(|f| {
            let (sum, n) = (0..spf)
                .filter_map(|s| f.analog(s, c).filter(|v| v.is_finite()))
                .fold((0.0, 0), |(a, n), v| (a + v, n + 1));
            if n == 0 {
                f64::NAN
            } else {
                sum / f64::from(n)
            }
        })
        .collect();
    let units = file.analog().units.get(c).cloned().unwrap_or_default();
    Ok((values, format!("analog {channel} (mean per frame)"), units))
}

/// Whether the report has a signal: always when detecting; with `--at-events`, when a marker
/// or an analog channel is named.
fn wants_signal(args: &CutArgs) -> bool {
    args.at_events.is_none()
        || args.marker.is_some()
        || matches!(args.signal, SignalSpec::Analog(_))
}

/// A phase's place and, with a signal, its statistics.
struct Cut {
    phase: usize,
    /// 0-based sample indices.
    start: usize,
    end: usize,
    stats: Option<motion_phases::Phase>,
}

/// The units of a marker's coordinates: POINT:UNITS, except for the modelled outputs a lab's
/// software stores as points (listed in POINT:ANGLES, FORCES, MOMENTS or POWERS), whose units
/// are POINT:ANGLE_UNITS and so on.
fn marker_units(file: &c3d::C3dFile<'_>, marker: Option<&str>) -> String {
    let base = file.points().units.clone();
    let Some(j) = marker.and_then(|m| file.point_index(m)) else {
        return base;
    };
    let Some(label) = file.points().labels.get(j) else {
        return base;
    };
    let p = file.parameters();
    for (list, units) in [
        ("ANGLES", "ANGLE_UNITS"),
        ("FORCES", "FORCE_UNITS"),
        ("MOMENTS", "MOMENT_UNITS"),
        ("POWERS", "POWER_UNITS"),
    ] {
        let listed = p
            .strings_continued("POINT", list)
            .is_some_and(|v| v.iter().any(|l| l.trim() == label.trim()));
        if listed {
            if let Some(u) = p.get("POINT", units).and_then(|u| u.string()) {
                let u = u.trim().to_string();
                if !u.is_empty() {
                    return u;
                }
            }
        }
    }
    base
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
            warnings.extend(used.problem.clone());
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
            warnings.extend(seg.warnings.iter().map(|w| w.to_string()));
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

fn write_text(out: &mut dyn Write, r: &Report) -> Result<(), CliError> {
    let units = if r.units.is_empty() {
        "no units"
    } else {
        &r.units
    };
    match (&r.at_events, &r.signal) {
        (Some(e), signal) => writeln!(
            out,
            "{}: {} phases between {} events{}",
            r.file,
            r.phases.len(),
            e.describe(),
            signal.as_ref().map_or_else(String::new, |s| format!(
                ", statistics of the {s} ({units})"
            ))
        )?,
        (None, signal) => writeln!(
            out,
            "{}: {} phases of the {} ({units}), {} method, midline {:.2}",
            r.file,
            r.phases.len(),
            signal.as_deref().unwrap_or("signal"),
            r.method,
            r.midline.unwrap_or(f64::NAN)
        )?,
    }
    if r.phases.is_empty() {
        return Ok(());
    }
    writeln!(
        out,
        "{:>5} {:>6} {:>10} {:>10} {:>10} {:>7} {:>7} {:>8} {:>7} {:>9} {:>7}  file",
        "phase",
        "frames",
        "max",
        "min",
        "mean",
        "start",
        "end",
        "time_s",
        "per_min",
        "rms_mean",
        "outlier"
    )?;
    let num = |v: Option<f64>, width: usize| match v {
        Some(v) => format!("{v:>width$.2}"),
        None => format!("{:>width$}", "-"),
    };
    for p in &r.phases {
        writeln!(
            out,
            "{:>5} {:>6} {} {} {} {:>7} {:>7} {:>8.3} {:>7} {} {:>7}  {}{}",
            p.phase,
            p.frames,
            num(p.max, 10),
            num(p.min, 10),
            num(p.mean, 10),
            p.start_frame,
            p.end_frame,
            p.duration_s,
            p.rate_per_min
                .map_or_else(|| "-".into(), |v| format!("{v:.1}")),
            num(p.rms_from_mean, 9),
            if p.outlier { "yes" } else { "-" },
            p.file.as_deref().unwrap_or("-"),
            if p.flags.is_empty() {
                ""
            } else {
                "  (flagged)"
            }
        )?;
    }
    if let Some(c) = &r.comparison {
        compare::write_text_summary(out, c, &r.units)?;
    }
    for w in &r.warnings {
        writeln!(out, "  warning: {w}")?;
    }
    Ok(())
}

fn write_csv(out: &mut dyn Write, reports: &[Report]) -> Result<(), CliError> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record([
        "file",
        "phase",
        "frames",
        "max",
        "min",
        "mean",
        "start_frame",
        "end_frame",
        "duration_s",
        "finish_frame",
        "drive_s",
        "recovery_s",
        "drive_recovery_ratio",
        "rate_per_min",
        "valid_frames",
        "flags",
        "phase_file",
        "rms_from_mean",
        "outlier",
    ])?;
    for r in reports {
        for p in &r.phases {
            let opt = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
            let flags: Vec<String> = p
                .flags
                .iter()
                .map(|f| serde_json::to_string(f).unwrap_or_default())
                .collect();
            let num = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
            w.write_record([
                r.file.clone(),
                p.phase.to_string(),
                p.frames.to_string(),
                num(p.max),
                num(p.min),
                num(p.mean),
                p.start_frame.to_string(),
                p.end_frame.to_string(),
                p.duration_s.to_string(),
                p.finish_frame.map_or_else(String::new, |v| v.to_string()),
                num(p.drive_s),
                num(p.recovery_s),
                opt(p.drive_recovery_ratio),
                opt(p.rate_per_min),
                p.valid_frames.map_or_else(String::new, |v| v.to_string()),
                flags.join(";"),
                p.file.clone().unwrap_or_default(),
                num(p.rms_from_mean),
                p.outlier.to_string(),
            ])?;
        }
    }
    w.flush()?;
    Ok(())
}
