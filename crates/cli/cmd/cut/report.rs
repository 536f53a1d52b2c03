//! How a cut's report is written: the text table, JSON and CSV (the report itself is
//! `c3d_cut::CutReport`).

use std::io::Write;

use c3d_cut::motion_phases::compare::{Comparison, Spread};
use c3d_cut::text::{self as numbers, events_cell, flag_words, flags_cell};
use c3d_cut::{CutReport, PhaseRow};

use crate::output::CliError;

/// The JSON report: one object for a single input, otherwise an array in input order.
pub(super) fn write_json(
    out: &mut dyn Write,
    reports: &[CutReport],
    single: bool,
) -> Result<(), CliError> {
    match (single, reports.first()) {
        (true, Some(r)) => serde_json::to_writer_pretty(&mut *out, r)?,
        (true, None) => return Ok(()),
        (false, _) => serde_json::to_writer_pretty(&mut *out, reports)?,
    }
    writeln!(out)?;
    Ok(())
}

/// The text report: a header line, the phase table, the comparison and the warnings.
pub(super) fn write_text(out: &mut dyn Write, report: &CutReport) -> Result<(), CliError> {
    write_heading(out, report)?;
    if let Some(note) = &report.sampling {
        writeln!(out, "  {note}")?;
    }
    if report.phases.is_empty() {
        if let [b] = report.boundaries.as_slice() {
            writeln!(
                out,
                "  1 boundary, at frame {} ({:.3} s); a phase needs 2",
                b.frame, b.time_s
            )?;
        }
        return Ok(());
    }
    let marks = event_columns(report);
    write_phase_table(out, &report.phases, &marks)?;
    write_event_summary(out, report)?;
    if let Some(comparison) = &report.comparison {
        write_comparison(out, comparison, &report.units)?;
    }
    // The file's own warnings went to stderr when it was opened.
    for warning in report.cut_warnings() {
        writeln!(out, "  warning: {}", warning.message)?;
    }
    Ok(())
}

/// The report's first line: the file, how many phases, and what they were cut at or by.
fn write_heading(out: &mut dyn Write, report: &CutReport) -> Result<(), CliError> {
    let units = if report.units.is_empty() {
        "no units"
    } else {
        &report.units
    };
    let phases = numbers::count(report.phases.len(), "phase", "phases");
    match (&report.at_events, &report.signal) {
        (Some(events), signal) => writeln!(
            out,
            "{}: {phases} between {} events{}",
            report.file,
            events.describe(),
            signal.as_ref().map_or_else(String::new, |s| format!(
                ", statistics of the {s} ({units})"
            ))
        )?,
        (None, signal) => writeln!(
            out,
            "{}: {phases} of the {} ({units}), {} method, midline {}",
            report.file,
            signal.as_deref().unwrap_or("signal"),
            report.method,
            numbers::fmt(report.midline.unwrap_or(f64::NAN))
        )?,
    }
    Ok(())
}

/// A number right-aligned in `width`, `-` for none.
fn num(v: Option<f64>, width: usize) -> String {
    match v {
        Some(v) => format!("{:>width$}", numbers::fmt(v)),
        None => format!("{:>width$}", "-"),
    }
}

/// The phase table: a column header, then one line per phase. Where the detector reports a
/// local threshold (robust), its midline, band and period come next; then the median percent
/// of each event (other than those cut at) in the phase, then the file, then the phase's flags
/// in words.
fn write_phase_table(
    out: &mut dyn Write,
    phases: &[PhaseRow],
    marks: &[(String, usize)],
) -> Result<(), CliError> {
    let with_local = phases.iter().any(|p| p.local.is_some());
    let local_head = if with_local {
        format!(" {:>10} {:>7} {:>8}", "midline", "band", "period_s")
    } else {
        String::new()
    };
    let marks_head: String = marks
        .iter()
        .map(|(name, width)| format!(" {:>width$}", format!("{name} %")))
        .collect();
    writeln!(
        out,
        "{:>5} {:>6} {:>10} {:>10} {:>10} {:>7} {:>7} {:>8} {:>7} {:>9} {:>7}{local_head}{marks_head}  file",
        "phase", "frames", "max", "min", "mean", "start", "end", "time_s", "per_min", "rms_mean", "outlier"
    )?;
    let finite = |v: f64| Some(v).filter(|v| v.is_finite());
    for phase in phases {
        let local = match (with_local, phase.local.as_ref()) {
            (false, _) => String::new(),
            (true, l) => format!(
                " {} {} {}",
                num(l.and_then(|l| finite(l.midline)), 10),
                num(l.and_then(|l| finite(l.band)), 7),
                num(l.and_then(|l| finite(l.period_s)), 8),
            ),
        };
        let marks: String = marks
            .iter()
            .map(|(name, width)| {
                let cell = phase
                    .median_percent(name)
                    .map_or_else(|| "-".to_string(), |p| format!("{p:.1}"));
                format!(" {cell:>width$}")
            })
            .collect();
        let flags = flag_words(phase);
        writeln!(
            out,
            "{:>5} {:>6} {} {} {} {:>7} {:>7} {} {} {} {:>7}{local}{marks}  {}{}",
            phase.phase,
            phase.frames,
            num(phase.max, 10),
            num(phase.min, 10),
            num(phase.mean, 10),
            phase.start_frame,
            phase.end_frame,
            num(Some(phase.duration_s), 8),
            num(phase.rate_per_min, 7),
            num(phase.rms_from_mean, 9),
            if phase.outlier { "yes" } else { "-" },
            phase.file.as_deref().unwrap_or("-"),
            if flags.is_empty() {
                String::new()
            } else {
                format!("  ({})", flags.join("; "))
            }
        )?;
    }
    Ok(())
}

/// The line under the table that sums up the event columns: for each event, the median over
/// the phases of its percent, the range, and how many phases hold it
/// (`  events: Left Foot Off at 61.9% (61.6–63.2%, 10 of 10 phases)`). Nothing without events.
fn write_event_summary(out: &mut dyn Write, report: &CutReport) -> Result<(), CliError> {
    let items: Vec<String> = report
        .event_spread()
        .iter()
        .map(|e| {
            format!(
                "{} at {:.1}% ({:.1}–{:.1}%, {} of {})",
                e.name,
                e.median,
                e.low,
                e.high,
                e.phases,
                numbers::count(report.phases.len(), "phase", "phases")
            )
        })
        .collect();
    if !items.is_empty() {
        writeln!(out, "  events: {}", items.join(", "))?;
    }
    Ok(())
}

/// The event columns of the text table ([`CutReport::event_names`]), each with its width.
fn event_columns(report: &CutReport) -> Vec<(String, usize)> {
    let column = |name: String| {
        let width = (name.chars().count() + 2).max(7);
        (name, width)
    };
    report.event_names().into_iter().map(column).collect()
}

/// The summary lines under the table: the spread of the durations and statistics, then the
/// comparison of the curves and its outliers.
fn write_comparison(
    out: &mut dyn Write,
    comparison: &Comparison,
    units: &str,
) -> Result<(), CliError> {
    let unit = if units.is_empty() {
        String::new()
    } else {
        format!(" {units}")
    };
    // The mean with the decimals its SD needs (see `numbers::mean_sd`); the CV, a percent of
    // the mean, to 0.1 percentage point.
    let spread = |s: &Spread, unit: &str| -> String {
        if s.n == 0 {
            return "-".into();
        }
        let cv =
            s.cv.map_or_else(String::new, |cv| format!(" (CV {:.1}%)", 100.0 * cv));
        let (mean, sd) = numbers::mean_sd(s.mean, s.sd);
        format!("{mean} ± {sd}{unit}{cv}")
    };
    let s = &comparison.spread;
    write!(out, "  spread: duration {}", spread(&s.duration_s, " s"))?;
    if s.max.n > 0 {
        let (max, min, mean) = (
            spread(&s.max, &unit),
            spread(&s.min, &unit),
            spread(&s.mean, &unit),
        );
        write!(out, ", max {max}, min {min}, mean {mean}")?;
    }
    writeln!(out)?;
    if comparison.mean.is_empty() {
        return Ok(());
    }
    let outliers: Vec<String> = comparison
        .outliers
        .iter()
        .map(|p| format!("phase {p}"))
        .collect();
    let outliers = if outliers.is_empty() {
        "none".to_string()
    } else {
        outliers.join(", ")
    };
    let threshold = comparison.outlier_threshold.map_or_else(
        || "too few phases to tell".to_string(),
        |t| format!("rms_mean above {}{unit}", numbers::fmt(t)),
    );
    writeln!(
        out,
        "  comparison: {} at {} points; outliers: {outliers} ({threshold}; {})",
        numbers::count(comparison.phases.len(), "phase", "phases"),
        comparison.points,
        numbers::outlier_rule_words()
    )?;
    Ok(())
}

/// A CSV column: its header, and its cell for a phase of a report.
type Column = (&'static str, fn(&CutReport, &PhaseRow) -> String);

/// The columns of `--csv`, in order (`--summary` takes [`SUMMARY`] of them). Numbers keep
/// every digit; an empty cell is no value.
const COLUMNS: &[Column] = &[
    ("file", |r, _| r.file.clone()),
    ("phase", |_, p| p.phase.to_string()),
    ("frames", |_, p| p.frames.to_string()),
    ("max", |_, p| cell(p.max)),
    ("min", |_, p| cell(p.min)),
    ("mean", |_, p| cell(p.mean)),
    ("start_frame", |_, p| p.start_frame.to_string()),
    ("end_frame", |_, p| p.end_frame.to_string()),
    ("start_time_s", |_, p| p.start_time_s.to_string()),
    ("end_time_s", |_, p| p.end_time_s.to_string()),
    ("duration_s", |_, p| p.duration_s.to_string()),
    ("finish_frame", |_, p| cell(p.finish_frame)),
    ("drive_s", |_, p| cell(p.drive_s)),
    ("recovery_s", |_, p| cell(p.recovery_s)),
    ("drive_recovery_ratio", |_, p| cell(p.drive_recovery_ratio)),
    ("rate_per_min", |_, p| cell(p.rate_per_min)),
    ("valid_frames", |_, p| cell(p.valid_frames)),
    ("flags", |_, p| flags_cell(p)),
    ("phase_file", |_, p| p.file.clone().unwrap_or_default()),
    ("rms_from_mean", |_, p| cell(p.rms_from_mean)),
    ("outlier", |_, p| p.outlier.to_string()),
    // The local threshold (robust): empty without one or where it is not finite.
    ("local_midline", |_, p| local(p, |l| l.midline)),
    ("local_band", |_, p| local(p, |l| l.band)),
    ("local_period_s", |_, p| local(p, |l| l.period_s)),
    ("local_min_phase_s", |_, p| local(p, |l| l.min_phase_s)),
    ("events", |_, p| events_cell(p)),
];

/// The columns of `--summary`, in order.
pub(super) const SUMMARY: &[&str] = c3d_cut::text::SUMMARY_COLUMNS;

/// A value as a CSV cell: empty when there is none.
fn cell<T: ToString>(v: Option<T>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

/// A field of a phase's local threshold as a CSV cell.
fn local(phase: &PhaseRow, field: fn(&c3d_cut::motion_phases::PhaseLocal) -> f64) -> String {
    cell(phase.local.as_ref().map(field).filter(|v| v.is_finite()))
}

/// The CSV report: one row per phase of every file, with the columns named `names` (every
/// column of `--csv` for `None`), in that order.
pub(super) fn write_csv(
    out: &mut dyn Write,
    reports: &[CutReport],
    names: Option<&[&str]>,
) -> Result<(), CliError> {
    let columns: Vec<&Column> = match names {
        None => COLUMNS.iter().collect(),
        Some(names) => names
            .iter()
            .filter_map(|n| COLUMNS.iter().find(|(name, _)| name == n))
            .collect(),
    };
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(columns.iter().map(|(name, _)| name))?;
    for report in reports {
        for phase in &report.phases {
            writer.write_record(columns.iter().map(|(_, cell)| cell(report, phase)))?;
        }
    }
    writer.flush()?;
    Ok(())
}
