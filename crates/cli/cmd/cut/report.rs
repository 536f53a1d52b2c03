//! The report of a cut: what was segmented, and the text table, JSON and CSV it is written as.

use std::io::Write;

use serde::Serialize;

use crate::cmd::info::WarningInfo;
use crate::output::CliError;
use motion_phases::Boundary;

use super::compare::{self, ComparisonReport};
use super::events::{EventsUsed, PhaseEvent};
use crate::numbers;

/// What was segmented, ready to report.
#[derive(Debug, Serialize)]
pub(super) struct Report {
    pub(super) file: String,
    /// What the statistics are of; `None` for `--at-events` without a signal.
    pub(super) signal: Option<String>,
    pub(super) units: String,
    pub(super) rate_hz: f64,
    /// `paper`, `robust`, or `events` for `--at-events`.
    pub(super) method: &'static str,
    pub(super) boundary: Boundary,
    /// The detector's midline; `None` for `--at-events`.
    pub(super) midline: Option<f64>,
    /// The signal's samples per second: the frame rate, or an analog channel's own rate.
    pub(super) sample_rate_hz: f64,
    /// The signal's samples in each frame (1 for a marker signal).
    pub(super) samples_per_frame: usize,
    /// When the samples are finer than the frames, the sentence that says so.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) sampling: Option<String>,
    /// Every boundary found, whatever the count (one gives no phase).
    pub(super) boundaries: Vec<BoundaryRow>,
    /// `--at-events`: the events cut at.
    pub(super) at_events: Option<EventsUsed>,
    pub(super) first_frame: i64,
    pub(super) frame_count: usize,
    /// `--frames`: the first and last frame cut, numbered as in the file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) window: Option<[i64; 2]>,
    pub(super) phases: Vec<PhaseRow>,
    pub(super) comparison: Option<ComparisonReport>,
    pub(super) totals: Totals,
    /// As `info --json` gives them: `{code, message, offset}`.
    pub(super) warnings: Vec<WarningInfo>,
    pub(super) params: Option<motion_phases::Params>,
    pub(super) out_dir: Option<String>,
}

/// A boundary: the frame holding it, numbered as in the file, and its time from the start of
/// the capture at the signal's own resolution (the sample's time).
#[derive(Debug, Serialize)]
pub(super) struct BoundaryRow {
    pub(super) frame: u64,
    pub(super) time_s: f64,
}

/// One phase, frames numbered as in the original file. The statistics of the signal are
/// `None` for `--at-events` without a signal.
#[derive(Debug, Serialize)]
pub(super) struct PhaseRow {
    pub(super) phase: usize,
    pub(super) start_frame: u64,
    pub(super) end_frame: u64,
    /// The start boundary's time from the start of the capture (the sample's time).
    pub(super) start_time_s: f64,
    /// The end boundary's time from the start of the capture.
    pub(super) end_time_s: f64,
    pub(super) frames: usize,
    pub(super) max: Option<f64>,
    pub(super) min: Option<f64>,
    pub(super) mean: Option<f64>,
    pub(super) range: Option<f64>,
    pub(super) duration_s: f64,
    /// The opposite extreme: in rowing, the finish between two catches.
    pub(super) finish_frame: Option<u64>,
    pub(super) drive_s: Option<f64>,
    pub(super) recovery_s: Option<f64>,
    pub(super) drive_recovery_ratio: Option<f64>,
    pub(super) rate_per_min: Option<f64>,
    pub(super) valid_frames: Option<usize>,
    pub(super) flags: Vec<motion_phases::PhaseFlag>,
    /// RMS distance of the normalised phase from the mean curve (see `comparison`).
    pub(super) rms_from_mean: Option<f64>,
    /// Beyond the comparison's outlier rule.
    pub(super) outlier: bool,
    /// Robust: the local threshold and period the detector used here.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) local: Option<motion_phases::PhaseLocal>,
    pub(super) file: Option<String>,
    /// The file's events in the phase's frames (both ends), in time order.
    pub(super) events: Vec<PhaseEvent>,
}

/// The JSON report: one object for a single input, otherwise an array in input order.
pub(super) fn write_json(
    out: &mut dyn Write,
    reports: &[Report],
    single: bool,
) -> Result<(), CliError> {
    if single {
        if let Some(r) = reports.first() {
            serde_json::to_writer_pretty(&mut *out, r)?;
            writeln!(out)?;
        }
    } else {
        serde_json::to_writer_pretty(&mut *out, reports)?;
        writeln!(out)?;
    }
    Ok(())
}

/// The text report: a header line, the phase table, the comparison and the warnings.
pub(super) fn write_text(out: &mut dyn Write, report: &Report) -> Result<(), CliError> {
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
    write_phase_table(out, &report.phases, report.at_events.as_ref())?;
    write_event_summary(out, &report.phases, report.at_events.as_ref())?;
    if let Some(comparison) = &report.comparison {
        compare::write_text_summary(out, comparison, &report.units)?;
    }
    for warning in &report.warnings {
        writeln!(out, "  warning: {}", warning.message)?;
    }
    Ok(())
}

/// The report's first line: the file, how many phases, and what they were cut at or by.
fn write_heading(out: &mut dyn Write, report: &Report) -> Result<(), CliError> {
    let units = if report.units.is_empty() {
        "no units"
    } else {
        &report.units
    };
    match (&report.at_events, &report.signal) {
        (Some(events), signal) => writeln!(
            out,
            "{}: {} between {} events{}",
            report.file,
            numbers::count(report.phases.len(), "phase", "phases"),
            events.describe(),
            signal.as_ref().map_or_else(String::new, |s| format!(
                ", statistics of the {s} ({units})"
            ))
        )?,
        (None, signal) => writeln!(
            out,
            "{}: {} of the {} ({units}), {} method, midline {}",
            report.file,
            numbers::count(report.phases.len(), "phase", "phases"),
            signal.as_deref().unwrap_or("signal"),
            report.method,
            numbers::fmt(report.midline.unwrap_or(f64::NAN))
        )?,
    }
    Ok(())
}

/// The phase table: a column header, then one line per phase. Where the
/// detector reports a local threshold (robust), its midline, band and period
/// come next; then the median percent of each event (other than those cut at)
/// in the phase, then the file, then the phase's flags in words.
fn write_phase_table(
    out: &mut dyn Write,
    phases: &[PhaseRow],
    cut_at: Option<&EventsUsed>,
) -> Result<(), CliError> {
    let with_local = phases.iter().any(|p| p.local.is_some());
    let local_head = if with_local {
        format!(" {:>10} {:>7} {:>8}", "midline", "band", "period_s")
    } else {
        String::new()
    };
    let marks = event_columns(phases, cut_at);
    let marks_head: String = marks
        .iter()
        .map(|(name, width)| format!(" {:>width$}", format!("{name} %")))
        .collect();
    writeln!(
        out,
        "{:>5} {:>6} {:>10} {:>10} {:>10} {:>7} {:>7} {:>8} {:>7} {:>9} {:>7}{local_head}{marks_head}  file",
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
        Some(v) => format!("{:>width$}", numbers::fmt(v)),
        None => format!("{:>width$}", "-"),
    };
    let finite = |v: f64| Some(v).filter(|v| v.is_finite());
    for phase in phases {
        let local = match (with_local, &phase.local) {
            (false, _) => String::new(),
            (true, l) => {
                let l = l.as_ref();
                format!(
                    " {} {} {}",
                    num(l.and_then(|l| finite(l.midline)), 10),
                    num(l.and_then(|l| finite(l.band)), 7),
                    num(l.and_then(|l| finite(l.period_s)), 8),
                )
            }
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
        let flags = phase.flag_words();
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
fn write_event_summary(
    out: &mut dyn Write,
    phases: &[PhaseRow],
    cut_at: Option<&EventsUsed>,
) -> Result<(), CliError> {
    let items: Vec<String> = event_columns(phases, cut_at)
        .into_iter()
        .filter_map(|(name, _)| {
            let mut percents: Vec<f64> = phases
                .iter()
                .filter_map(|p| p.median_percent(&name))
                .collect();
            percents.sort_by(f64::total_cmp);
            let median = median_of_sorted(&percents)?;
            let (lo, hi) = (percents.first()?, percents.last()?);
            Some(format!(
                "{name} at {median:.1}% ({lo:.1}–{hi:.1}%, {} of {})",
                percents.len(),
                numbers::count(phases.len(), "phase", "phases")
            ))
        })
        .collect();
    if !items.is_empty() {
        writeln!(out, "  events: {}", items.join(", "))?;
    }
    Ok(())
}

/// The median of sorted values; `None` for none.
fn median_of_sorted(v: &[f64]) -> Option<f64> {
    let n = v.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => v.get(n / 2).copied(),
        _ => Some((v.get(n / 2 - 1)? + v.get(n / 2)?) / 2.0),
    }
}

/// The event columns of the text table: each event name (`Left Foot Off`) found in a phase,
/// in order of first appearance, with its column's width; the events cut at are left out
/// (they are at 0 and 100 % by construction).
fn event_columns(phases: &[PhaseRow], cut_at: Option<&EventsUsed>) -> Vec<(String, usize)> {
    let is_cut_at = |e: &PhaseEvent| {
        cut_at.is_some_and(|c| {
            e.label.eq_ignore_ascii_case(c.label.trim())
                && c.context
                    .as_deref()
                    .is_none_or(|ctx| e.context.eq_ignore_ascii_case(ctx.trim()))
        })
    };
    let mut names: Vec<(String, usize)> = Vec::new();
    for e in phases.iter().flat_map(|p| &p.events) {
        if is_cut_at(e) {
            continue;
        }
        let name = e.name();
        if !names.iter().any(|(n, _)| *n == name) {
            let width = (name.chars().count() + 2).max(7);
            names.push((name, width));
        }
    }
    names
}

/// A field of a phase's local threshold as a CSV cell: empty without one
/// (the paper method) or where it is not finite.
fn local(phase: &PhaseRow, field: fn(&motion_phases::PhaseLocal) -> f64) -> String {
    phase
        .local
        .as_ref()
        .map(field)
        .filter(|v| v.is_finite())
        .map_or_else(String::new, |v| v.to_string())
}

/// The CSV report: one row per phase of every file; the local threshold's
/// columns come last.
pub(super) fn write_csv(out: &mut dyn Write, reports: &[Report]) -> Result<(), CliError> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record([
        "file",
        "phase",
        "frames",
        "max",
        "min",
        "mean",
        "start_frame",
        "end_frame",
        "start_time_s",
        "end_time_s",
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
        "local_midline",
        "local_band",
        "local_period_s",
        "local_min_phase_s",
        "events",
    ])?;
    for report in reports {
        for phase in &report.phases {
            writer.write_record([
                report.file.clone(),
                phase.phase.to_string(),
                phase.frames.to_string(),
                num(phase.max),
                num(phase.min),
                num(phase.mean),
                phase.start_frame.to_string(),
                phase.end_frame.to_string(),
                phase.start_time_s.to_string(),
                phase.end_time_s.to_string(),
                phase.duration_s.to_string(),
                phase
                    .finish_frame
                    .map_or_else(String::new, |v| v.to_string()),
                num(phase.drive_s),
                num(phase.recovery_s),
                num(phase.drive_recovery_ratio),
                num(phase.rate_per_min),
                phase
                    .valid_frames
                    .map_or_else(String::new, |v| v.to_string()),
                phase.flags_cell(),
                phase.file.clone().unwrap_or_default(),
                num(phase.rms_from_mean),
                phase.outlier.to_string(),
                local(phase, |l| l.midline),
                local(phase, |l| l.band),
                local(phase, |l| l.period_s),
                local(phase, |l| l.min_phase_s),
                phase.events_cell(),
            ])?;
        }
    }
    writer.flush()?;
    Ok(())
}

/// A file's totals, for the JSON report and batch summaries.
#[derive(Debug, Serialize)]
pub struct Totals {
    pub phases: usize,
    /// Frames from the first phase's start to the last phase's end, inclusive.
    pub frames: u64,
    /// The sum of the phase durations.
    pub duration_s: f64,
    pub mean_duration_s: Option<f64>,
    /// Phases per minute over the whole span.
    pub rate_per_min: Option<f64>,
    pub flagged: usize,
    pub outliers: usize,
}

impl Totals {
    pub fn of(phases: &[PhaseRow]) -> Totals {
        let duration_s: f64 = phases.iter().map(|p| p.duration_s).sum();
        let n = phases.len();
        let frames = match (phases.first(), phases.last()) {
            (Some(a), Some(b)) => b.end_frame - a.start_frame + 1,
            _ => 0,
        };
        Totals {
            phases: n,
            frames,
            duration_s,
            mean_duration_s: (n > 0).then(|| duration_s / n as f64),
            rate_per_min: (duration_s > 0.0).then(|| 60.0 * n as f64 / duration_s),
            flagged: phases.iter().filter(|p| !p.flags.is_empty()).count(),
            outliers: phases.iter().filter(|p| p.outlier).count(),
        }
    }
}

impl PhaseRow {
    /// The flags as a CSV cell: each flag in words (see [`PhaseRow::flag_words`]), separated
    /// by `; `.
    pub(super) fn flags_cell(&self) -> String {
        self.flag_words().join("; ")
    }

    /// Each flag in words: `gap 12 frames bridged`, `gap 40 frames not bridged`, `long ×1.8`
    /// (its frames over the median of its neighbours'), `rest 5.0 s`.
    pub(super) fn flag_words(&self) -> Vec<String> {
        use motion_phases::PhaseFlag;
        self.flags
            .iter()
            .map(|f| match f {
                PhaseFlag::InterpolatedGap { frames } => {
                    format!("gap {} bridged", numbers::count(*frames, "frame", "frames"))
                }
                PhaseFlag::LongGap { frames } => {
                    format!(
                        "gap {} not bridged",
                        numbers::count(*frames, "frame", "frames")
                    )
                }
                PhaseFlag::Long { median_frames } => format!(
                    "long ×{:.1}",
                    self.frames as f64 / (*median_frames).max(1) as f64
                ),
                PhaseFlag::Rest { seconds, .. } => format!("rest {seconds:.1} s"),
                // A flag newer than this table: its tag, in words.
                other => other.code().replace('_', " "),
            })
            .collect()
    }

    /// The events as a CSV cell: `<name> at <frame> (<percent>%)` for each, in time order,
    /// separated by `; ` (`Left Foot Off at 190 (61.2%)`); empty when there is none.
    pub(super) fn events_cell(&self) -> String {
        let events: Vec<String> = self
            .events
            .iter()
            .map(|e| format!("{} at {} ({:.1}%)", e.name(), e.frame, e.percent))
            .collect();
        events.join("; ")
    }

    /// The median percent of the events named `name` (`Left Foot Off`) that this phase holds;
    /// an event on the phase's last frame belongs to the next phase (where it is at 0 %).
    /// `None` when there is none.
    fn median_percent(&self, name: &str) -> Option<f64> {
        let mut percents: Vec<f64> = self
            .events
            .iter()
            .filter(|e| e.frame < self.end_frame && e.name() == name)
            .map(|e| e.percent)
            .collect();
        percents.sort_by(f64::total_cmp);
        median_of_sorted(&percents)
    }
}

/// A number as a CSV cell: empty when there is none.
pub(super) fn num(v: Option<f64>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use motion_phases::PhaseFlag;

    /// A phase of 181 frames (105..=285) with `flags` and the given events.
    fn row(flags: Vec<PhaseFlag>, events: Vec<PhaseEvent>) -> PhaseRow {
        PhaseRow {
            phase: 1,
            start_frame: 105,
            end_frame: 285,
            start_time_s: 1.04,
            end_time_s: 2.84,
            frames: 181,
            max: None,
            min: None,
            mean: None,
            range: None,
            duration_s: 1.8,
            finish_frame: None,
            drive_s: None,
            recovery_s: None,
            drive_recovery_ratio: None,
            rate_per_min: None,
            valid_frames: None,
            flags,
            rms_from_mean: None,
            outlier: false,
            local: None,
            file: None,
            events,
        }
    }

    fn event(label: &str, context: &str, frame: u64) -> PhaseEvent {
        PhaseEvent {
            label: label.into(),
            context: context.into(),
            frame,
            time_s: (frame - 1) as f64 / 100.0,
            percent: 100.0 * (frame - 105) as f64 / 180.0,
        }
    }

    #[test]
    fn every_flag_kind_is_said_in_words() {
        let r = row(
            vec![
                PhaseFlag::InterpolatedGap { frames: 12 },
                PhaseFlag::InterpolatedGap { frames: 1 },
                PhaseFlag::LongGap { frames: 40 },
                PhaseFlag::Long { median_frames: 100 },
                PhaseFlag::Rest {
                    start: 120,
                    frames: 500,
                    seconds: 5.0,
                },
            ],
            Vec::new(),
        );
        assert_eq!(
            r.flag_words(),
            [
                "gap 12 frames bridged",
                "gap 1 frame bridged",
                "gap 40 frames not bridged",
                "long ×1.8",
                "rest 5.0 s"
            ]
        );
        assert_eq!(
            r.flags_cell(),
            "gap 12 frames bridged; gap 1 frame bridged; gap 40 frames not bridged; long ×1.8; rest 5.0 s"
        );
        assert_eq!(row(Vec::new(), Vec::new()).flags_cell(), "");
    }

    #[test]
    fn the_events_cell_and_the_median_percent() {
        let r = row(
            Vec::new(),
            vec![
                event("Foot Strike", "Left", 105),
                event("Foot Off", "Left", 150),
                event("Foot Off", "Left", 213),
                event("Foot Off", "Left", 240),
                event("Foot Strike", "Left", 285),
            ],
        );
        assert_eq!(
            r.events_cell(),
            "Left Foot Strike at 105 (0.0%); Left Foot Off at 150 (25.0%); \
             Left Foot Off at 213 (60.0%); Left Foot Off at 240 (75.0%); \
             Left Foot Strike at 285 (100.0%)"
        );
        assert_eq!(r.median_percent("Left Foot Off"), Some(60.0));
        // The event on the last frame belongs to the next phase.
        assert_eq!(r.median_percent("Left Foot Strike"), Some(0.0));
        assert_eq!(r.median_percent("Right Foot Off"), None);
    }
}
