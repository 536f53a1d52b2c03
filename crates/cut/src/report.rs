//! The report of a cut ([`CutReport`]): what was segmented, every boundary and phase numbered
//! as in the file, the comparison and the totals; serialised, it is `c3dcut cut --json`.

use serde::Serialize;

use motion_phases::{Boundary, Comparison, PhaseFlag};

use crate::events::recorded::{EventsUsed, PhaseEvent};
use crate::signal::Signal;

/// What a cut found in one file. Serialised with serde it is exactly the object `c3dcut cut
/// --json` prints for the file (see the crate docs for the schema); the signal itself and the
/// phases' sample indices are kept for the plot and for callers, but not serialised.
#[derive(Debug, Clone, Serialize)]
pub struct CutReport {
    /// The input's name as the caller gives it (the CLI: its path); [`cut`](crate::cut)
    /// leaves it empty.
    pub file: String,
    /// What the statistics are of (`3-D distance LFIN–ERGO`); `None` for a cut at events
    /// without a signal.
    pub signal: Option<String>,
    /// The signal's units; empty without a signal or when the file gives none.
    pub units: String,
    /// The file's frame rate (POINT:RATE).
    pub rate_hz: f64,
    /// `paper`, `robust`, or `events` for a cut at events.
    pub method: &'static str,
    /// Whether phases run between minima or maxima.
    pub boundary: Boundary,
    /// The detector's midline; `None` for a cut at events.
    pub midline: Option<f64>,
    /// The signal's samples per second: the frame rate, or an analog channel's own rate.
    pub sample_rate_hz: f64,
    /// The signal's samples in each frame (1 for a marker signal).
    pub samples_per_frame: usize,
    /// When the samples are finer than the frames, the sentence that says so; `None` for one
    /// sample per frame.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sampling: Option<String>,
    /// Every boundary found, whatever the count (one gives no phase).
    pub boundaries: Vec<BoundaryRow>,
    /// A cut at events: the events cut at; `None` when the phases were detected.
    pub at_events: Option<EventsUsed>,
    /// The file's first frame number.
    pub first_frame: i64,
    /// The file's frame count.
    pub frame_count: usize,
    /// A cut of a window: its first and last frame, numbered as in the file; `None` for a
    /// cut of every frame.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub window: Option<[i64; 2]>,
    /// The phases, in order.
    pub phases: Vec<PhaseRow>,
    /// The phases compared with each other ([`motion_phases::Comparison`]); `None` without a
    /// phase.
    pub comparison: Option<Comparison>,
    /// The totals over the phases.
    pub totals: Totals,
    /// What to warn about: `{code, message, offset}`, as `c3dcut info --json` gives a file's;
    /// first the file's own read warnings ([`c3d::C3dFile::warnings`], a truncation among
    /// them), then the cut's ([`CutReport::cut_warnings`]).
    pub warnings: Vec<CutWarning>,
    /// How many of `warnings`, from the first, are the file's read warnings (not
    /// serialised).
    #[serde(skip)]
    pub file_warnings: usize,
    /// The detector's parameters ([`motion_phases::Params`]); `None` for a cut at events.
    pub params: Option<motion_phases::Params>,
    /// Where the phase files were written ([`CutReport::write_phases`]); `None` when none
    /// were.
    pub out_dir: Option<String>,
    /// The signal itself (not serialised); `None` for a cut at events without a signal.
    #[serde(skip)]
    pub samples: Option<Signal>,
    /// The robust detector's local threshold at each boundary: (sample, value) (not
    /// serialised).
    #[serde(skip)]
    pub thresholds: Vec<(usize, f64)>,
}

/// A boundary: the frame holding it, numbered as in the file, and its time from the start of
/// the capture at the signal's own resolution (the sample's time).
#[derive(Debug, Clone, Serialize)]
pub struct BoundaryRow {
    /// The frame holding the boundary, numbered as in the file.
    pub frame: i64,
    /// Seconds from the start of the capture.
    pub time_s: f64,
}

/// One phase, frames numbered as in the original file. The statistics of the signal (`max`
/// to `valid_frames`) are `None` when the phase has none: in a cut at events without a signal,
/// and in one with a signal for a phase with no valid sample.
#[derive(Debug, Clone, Serialize)]
pub struct PhaseRow {
    /// The phase number, from 1.
    pub phase: usize,
    /// Its first frame (its start boundary's), numbered as in the file.
    pub start_frame: i64,
    /// Its last frame (its end boundary's, the next phase's first).
    pub end_frame: i64,
    /// The start boundary's time from the start of the capture (the sample's time).
    pub start_time_s: f64,
    /// The end boundary's time from the start of the capture.
    pub end_time_s: f64,
    /// Its frames, both ends included.
    pub frames: usize,
    /// The signal's maximum over the phase; `None` without statistics (see above).
    pub max: Option<f64>,
    /// The signal's minimum; `None` without statistics.
    pub min: Option<f64>,
    /// The signal's mean; `None` without statistics.
    pub mean: Option<f64>,
    /// `max − min`; `None` without statistics.
    pub range: Option<f64>,
    /// From the start boundary to the end boundary, in seconds.
    pub duration_s: f64,
    /// The opposite extreme (the maximum between two minima): in rowing, the finish between
    /// two catches; `None` without statistics.
    pub finish_frame: Option<i64>,
    /// From the start to the opposite extreme, in seconds; `None` without statistics.
    pub drive_s: Option<f64>,
    /// From the opposite extreme to the end, in seconds; `None` without statistics.
    pub recovery_s: Option<f64>,
    /// `drive_s / recovery_s`; `None` without statistics, or when the recovery takes no time
    /// (the opposite extreme on the end boundary).
    pub drive_recovery_ratio: Option<f64>,
    /// `60 / duration_s`; `None` for a phase of no duration.
    pub rate_per_min: Option<f64>,
    /// The samples with a valid value; `None` without statistics.
    pub valid_frames: Option<usize>,
    /// What is unusual about the phase (gaps, a rest, its length:
    /// [`motion_phases::PhaseFlag`]).
    pub flags: Vec<PhaseFlag>,
    /// RMS distance of the normalised phase from the mean curve (see `comparison`); `None`
    /// without a signal, and for a phase without statistics (it is not compared).
    pub rms_from_mean: Option<f64>,
    /// Beyond the comparison's outlier rule.
    pub outlier: bool,
    /// Robust: the local threshold and period the detector used here
    /// ([`motion_phases::PhaseLocal`]); `None` for the paper's method and at events.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub local: Option<motion_phases::PhaseLocal>,
    /// Its phase file, once written ([`CutReport::write_phases`]); `None` before, and for a
    /// flagged phase left out (`skip_flagged`).
    pub file: Option<String>,
    /// The file's events in the phase's frames (both ends), in time order.
    pub events: Vec<PhaseEvent>,
    /// The signal's sample of the start boundary, 0-based (a frame index for a marker
    /// signal or without a signal; not serialised).
    #[serde(skip)]
    pub start_sample: usize,
    /// The signal's sample of the end boundary (not serialised).
    #[serde(skip)]
    pub end_sample: usize,
}

/// A warning of a cut: one of the file's read warnings, or one about the signal or the
/// events; the same fields as a file's warning in `c3dcut info --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CutWarning {
    /// A stable tag in kebab case (a reader's code such as `frame-count`, `too-few-events`,
    /// a detector warning's code).
    pub code: String,
    /// The warning in words.
    pub message: String,
    /// The byte offset in the file a read warning is about. `None` for a read warning that
    /// is not about one place, and for the cut's own warnings (about the signal or the
    /// events, not the bytes).
    pub offset: Option<u64>,
}

impl From<&c3d::Warning> for CutWarning {
    /// A file's read warning, as `c3dcut info --json` gives it.
    fn from(w: &c3d::Warning) -> CutWarning {
        CutWarning {
            code: w.code.as_str().to_string(),
            message: w.message.clone(),
            offset: w.offset,
        }
    }
}

/// A file's totals.
#[derive(Debug, Clone, Serialize)]
pub struct Totals {
    /// How many phases.
    pub phases: usize,
    /// Frames from the first phase's start to the last phase's end, inclusive.
    pub frames: usize,
    /// The sum of the phase durations; `0.0` without a phase (never `-0.0`).
    pub duration_s: f64,
    /// Their mean; `None` without a phase.
    pub mean_duration_s: Option<f64>,
    /// Phases per minute over the whole span; `None` without a phase (or of no duration).
    pub rate_per_min: Option<f64>,
    /// Phases with a flag.
    pub flagged: usize,
    /// Outliers of the comparison.
    pub outliers: usize,
}

impl Totals {
    /// The totals of `phases`.
    pub fn of(phases: &[PhaseRow]) -> Totals {
        // From +0.0: an empty sum of floats is -0.0.
        let duration_s = phases.iter().fold(0.0, |sum, p| sum + p.duration_s);
        let n = phases.len();
        let frames = match (phases.first(), phases.last()) {
            (Some(a), Some(b)) => usize::try_from(b.end_frame - a.start_frame + 1).unwrap_or(0),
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

impl CutReport {
    /// The cut's own warnings (about the signal, the detection or the events): `warnings`
    /// after the file's read warnings, which whoever opened the file has already seen.
    pub fn cut_warnings(&self) -> &[CutWarning] {
        self.warnings.get(self.file_warnings..).unwrap_or_default()
    }

    /// The names (`Left Foot Off`) of the events found inside the phases, in order of first
    /// appearance, each once, leaving out those cut at (at 0 and 100 % by construction).
    pub fn event_names(&self) -> Vec<String> {
        let cut_at = |e: &PhaseEvent| {
            self.at_events.as_ref().is_some_and(|c| {
                e.label.eq_ignore_ascii_case(c.label.trim())
                    && c.context
                        .as_deref()
                        .is_none_or(|ctx| e.context.eq_ignore_ascii_case(ctx.trim()))
            })
        };
        let mut names: Vec<String> = Vec::new();
        for e in self.phases.iter().flat_map(|p| &p.events) {
            let name = e.name();
            if !cut_at(e) && !names.contains(&name) {
                names.push(name);
            }
        }
        names
    }

    /// Where each event found inside the phases falls ([`CutReport::event_names`], in that
    /// order): over the phases that hold it, the median of its percent (each phase's own
    /// median, [`PhaseRow::median_percent`]), the lowest and highest, and how many phases hold
    /// it. The report's `events:` line and the plot's normalised panel say these.
    pub fn event_spread(&self) -> Vec<EventSpread> {
        self.event_names()
            .into_iter()
            .filter_map(|name| {
                let mut percents: Vec<f64> = self
                    .phases
                    .iter()
                    .filter_map(|p| p.median_percent(&name))
                    .collect();
                percents.sort_by(f64::total_cmp);
                let (low, high) = (*percents.first()?, *percents.last()?);
                let phases = percents.len();
                let median = motion_phases::stats::median(&mut percents)?;
                Some(EventSpread {
                    name,
                    median,
                    low,
                    high,
                    phases,
                })
            })
            .collect()
    }
}

/// Where one event falls in the phases, in percent of phase ([`CutReport::event_spread`]).
#[derive(Debug, Clone, PartialEq)]
pub struct EventSpread {
    /// The event's name, `Left Foot Off`.
    pub name: String,
    /// The median over the phases that hold it.
    pub median: f64,
    /// The lowest.
    pub low: f64,
    /// The highest.
    pub high: f64,
    /// How many phases hold it.
    pub phases: usize,
}

impl PhaseRow {
    /// The median percent of the events named `name` (`Left Foot Off`) that this phase holds;
    /// an event on the phase's last frame belongs to the next phase (where it is at 0 %).
    /// `None` when there is none.
    pub fn median_percent(&self, name: &str) -> Option<f64> {
        let mut percents: Vec<f64> = self
            .events
            .iter()
            .filter(|e| e.frame < self.end_frame && e.name() == name)
            .map(|e| e.percent)
            .collect();
        motion_phases::stats::median(&mut percents)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
            start_sample: 104,
            end_sample: 284,
        }
    }

    fn event(label: &str, context: &str, frame: i64) -> PhaseEvent {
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
            crate::text::flag_words(&r),
            [
                "gap 12 frames bridged",
                "gap 1 frame bridged",
                "gap 40 frames not bridged",
                "long ×1.8",
                "rest 5.0 s"
            ]
        );
        assert_eq!(
            crate::text::flags_cell(&r),
            "gap 12 frames bridged; gap 1 frame bridged; gap 40 frames not bridged; long ×1.8; rest 5.0 s"
        );
        assert_eq!(crate::text::flags_cell(&row(Vec::new(), Vec::new())), "");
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
            crate::text::events_cell(&r),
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
