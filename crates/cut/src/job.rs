//! The cut of one file: its options ([`CutOptions`]) and the run ([`cut`]).

use motion_phases::{Config, RobustOptions, Segmentation};

use crate::compare;
use crate::error::CutError;
use crate::events::recorded::{self, EventsUsed};
use crate::report::{BoundaryRow, CutReport, CutWarning, PhaseRow, Totals};
use crate::signal::{Sampling, Signal, SignalSpec};

/// What to cut and how: the `c3dcut cut` options that are about the job rather than the
/// command line. Start from [`CutOptions::between`] (detect the phases of a signal) or
/// [`CutOptions::at_events`] (cut at the file's events); [`CutOptions::default()`] alone names
/// neither, and [`cut`] refuses it ([`CutError::NothingToCut`]).
///
/// ```
/// use c3d_cut::CutOptions;
/// let options = CutOptions::between("LFIN", "ERGO");
/// assert!(options.wants_signal());
/// let strikes = CutOptions::at_events("Foot Strike").context("Left");
/// assert_eq!(strikes.context.as_deref(), Some("Left"));
/// assert!(!strikes.wants_signal());
/// ```
#[derive(Debug, Clone, Default)]
pub struct CutOptions {
    /// What to segment (`--signal`; default the 3-D distance).
    pub signal: SignalSpec,
    /// The moving marker (`--marker`). `None`: no marker, which a cut at events or of an
    /// analog channel may do without.
    pub marker: Option<String>,
    /// The reference marker (`--reference`). `None`: no reference, for the signals that take
    /// none (a coordinate of the marker, its speed, an analog channel) and for a cut at events.
    pub reference: Option<String>,
    /// Cut at the file's own events with this label instead of detecting (`--at-events`):
    /// phase k runs from event k to event k+1. A marker then is optional; with one, the
    /// phases get the signal's statistics. `None`: the phases are detected in the signal.
    pub at_events: Option<String>,
    /// With `at_events`: only events of this context (`--context Left`). `None`: every
    /// context, which is an error when the label's events have several.
    pub context: Option<String>,
    /// Cut only these frames (`--frames A..B`), exactly as the file cropped to them would be
    /// cut, with times still from the start of the capture. `None`: every frame.
    pub frames: Option<FrameWindow>,
    /// The detector ([`motion_phases::Config`]): method, boundary and the robust method's
    /// options.
    pub config: Config,
}

/// An inclusive range of frames, numbered as in the file; an open end is the file's own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FrameWindow {
    /// The first frame; `None`: the file's first.
    pub first: Option<i64>,
    /// The last frame; `None`: the file's last.
    pub last: Option<i64>,
}

impl CutOptions {
    /// The default cut (robust method, minima) of the distance from `marker` to `reference`.
    pub fn between(marker: &str, reference: &str) -> CutOptions {
        CutOptions {
            marker: Some(marker.to_string()),
            reference: Some(reference.to_string()),
            ..CutOptions::default()
        }
    }

    /// The cut at the file's events labelled `label` (`Foot Strike`, or `Left Foot Strike` as
    /// `info` prints it), without a signal: phase k runs from event k to event k+1. Choose
    /// the context with [`CutOptions::context`], add a marker for the phases' statistics.
    pub fn at_events(label: &str) -> CutOptions {
        CutOptions {
            at_events: Some(label.to_string()),
            ..CutOptions::default()
        }
    }

    /// The same cut, only at events of `context` (`Left`, `General`).
    #[must_use]
    pub fn context(self, context: &str) -> CutOptions {
        CutOptions {
            context: Some(context.to_string()),
            ..self
        }
    }

    /// Whether the options name something to cut at: a marker or a reference, an analog
    /// channel, or events.
    fn names_a_cut(&self) -> bool {
        self.at_events.is_some()
            || self.marker.is_some()
            || self.reference.is_some()
            || matches!(self.signal, SignalSpec::Analog(_))
    }

    /// Whether the cut has a signal: always when detecting; at events, when a marker or an
    /// analog channel is named.
    pub fn wants_signal(&self) -> bool {
        self.at_events.is_none()
            || self.marker.is_some()
            || matches!(self.signal, SignalSpec::Analog(_))
    }
}

/// Cuts `file` into phases as `options` say, writing nothing: the signal, the boundaries
/// (detected, or the file's events), every phase with its frames numbered as in the file, its
/// times, statistics, flags and the events inside it, the comparison of the phases and the
/// totals. No phase is not an error: the report says why in its warnings. Write the phase
/// files with [`CutReport::write_phases`].
///
/// The report's warnings start with the file's own (a truncation, a damaged parameter: what
/// [`c3d::C3dFile::warnings`] holds), then come the cut's.
///
/// # Errors
/// A [`CutError`] when the options do not fit the file (a marker it lacks, a window outside
/// its frames, events in several contexts and none chosen), name nothing to cut at
/// ([`CutError::NothingToCut`]), or the detector refuses the signal.
pub fn cut(file: &c3d::C3dFile<'_>, options: &CutOptions) -> Result<CutReport, CutError> {
    if !options.names_a_cut() {
        return Err(CutError::NothingToCut);
    }
    let mut report = cut_whole_or_window(file, options)?;
    let read: Vec<CutWarning> = file.warnings().iter().map(CutWarning::from).collect();
    report.file_warnings = read.len();
    report.warnings.splice(0..0, read);
    Ok(report)
}

/// Cuts `file`, or the window of it that `options` names.
fn cut_whole_or_window(
    file: &c3d::C3dFile<'_>,
    options: &CutOptions,
) -> Result<CutReport, CutError> {
    let start_s = file.clock().time(file.first_frame());
    match options.frames {
        Some(range) => {
            let (bytes, window) = crop_window(file, range)?;
            let cropped = c3d::C3dFile::parse(&bytes)?;
            // Frames of the capture before the window (the crop checked it starts in the file).
            let skipped = usize::try_from(cropped.first_frame() - file.first_frame()).unwrap_or(0);
            let place = Place {
                start_s,
                skipped,
                first_frame: file.first_frame(),
                frame_count: file.frame_count(),
                window: Some(window),
            };
            cut_placed(&cropped, options, place)
        }
        None => {
            let place = Place {
                start_s,
                skipped: 0,
                first_frame: file.first_frame(),
                frame_count: file.frame_count(),
                window: None,
            };
            cut_placed(file, options, place)
        }
    }
}

/// Where the file cut lies in the capture: a window's place, or the whole file's.
struct Place {
    /// Seconds from the start of the capture to the whole file's first frame.
    start_s: f64,
    /// Frames of the whole file before the window.
    skipped: usize,
    /// The whole file's first frame and frame count.
    first_frame: i64,
    frame_count: usize,
    window: Option<[i64; 2]>,
}

/// The frames `range` of `file` (open ends are the file's own), cropped as `crop` crops them:
/// the bytes of a C3D file holding just those frames, numbered as in `file`, and the range.
pub(crate) fn crop_window(
    file: &c3d::C3dFile<'_>,
    range: FrameWindow,
) -> Result<(Vec<u8>, [i64; 2]), CutError> {
    let first = range.first.unwrap_or(file.first_frame());
    let last = range.last.unwrap_or(file.last_frame());
    let window = |source| CutError::Window {
        first,
        last,
        source,
    };
    let mut editor = c3d::Editor::new(file);
    editor.crop(first..=last).map_err(window)?;
    let bytes = editor.to_vec().map_err(window)?;
    Ok((bytes, [first, last]))
}

/// A phase's place (samples of the signal; frames without a signal) and, with a signal, its
/// statistics.
struct Cut {
    phase: usize,
    start: usize,
    end: usize,
    stats: Option<motion_phases::Phase>,
}

/// The phases found in one file, how, and what to warn about.
struct Found {
    cuts: Vec<Cut>,
    /// Every boundary, as a sample of the signal, sorted: the detector's accepted ones, or the
    /// events' frames; there may be one and no phase.
    bounds: Vec<usize>,
    /// The detector's result; `None` at events.
    segmentation: Option<Segmentation>,
    /// At events: the events cut at.
    at_events: Option<EventsUsed>,
    warnings: Vec<CutWarning>,
}

/// Cuts `file`, which lies in the capture as `place` says.
fn cut_placed(
    file: &c3d::C3dFile<'_>,
    options: &CutOptions,
    place: Place,
) -> Result<CutReport, CutError> {
    let rate = file.rate();
    if !(rate.is_finite() && rate > 0.0) {
        return Err(CutError::Rate { rate });
    }
    let signal = if options.wants_signal() {
        Some(Signal::from_file(
            file,
            &options.signal,
            options.marker.as_deref(),
            options.reference.as_deref(),
        )?)
    } else {
        None
    };
    let sampling = signal
        .as_ref()
        .map_or(Sampling::frames(rate), |s| {
            Sampling::of(s.rate, s.samples_per_frame)
        })
        .placed(place.start_s, place.skipped);
    let first = file.first_frame();
    let values = signal.as_ref().map(|s| s.values.as_slice());
    let config = &options.config;
    let found = match &options.at_events {
        Some(label) => cuts_at_events(options, file, label, values, sampling)?,
        None => cuts_detected(config, values.unwrap_or_default(), sampling)?,
    };
    let Found {
        cuts,
        bounds,
        segmentation,
        at_events,
        warnings,
    } = found;
    let boundaries = bounds
        .iter()
        .map(|&k| BoundaryRow {
            frame: first + frame_offset(sampling.frame_of(k)),
            time_s: sampling.time_of(k),
        })
        .collect();
    let stats: Vec<motion_phases::Phase> = cuts.iter().filter_map(|c| c.stats.clone()).collect();
    let durations: Vec<f64> = cuts
        .iter()
        .map(|c| (c.end - c.start) as f64 / sampling.rate)
        .collect();
    let comparison = (!cuts.is_empty())
        .then(|| compare::build(values, &stats, &durations))
        .transpose()?;
    let timeline = recorded::timeline(file);
    let phases: Vec<PhaseRow> = cuts
        .iter()
        .map(|cut| {
            let mut row = phase_row(cut, comparison.as_ref(), sampling, first);
            row.events = recorded::within(&timeline, row.start_frame, row.end_frame);
            row
        })
        .collect();
    let totals = Totals::of(&phases);
    let note = signal
        .as_ref()
        .and_then(|s| sampling_note(s, sampling, rate));
    let thresholds = segmentation.as_ref().map(thresholds).unwrap_or_default();
    Ok(CutReport {
        file: String::new(),
        signal: signal.as_ref().map(|s| s.what.clone()),
        units: signal.as_ref().map(|s| s.units.clone()).unwrap_or_default(),
        rate_hz: rate,
        method: method_name(segmentation.as_ref()),
        boundary: config.boundary,
        midline: segmentation.as_ref().map(|s| s.midline),
        sample_rate_hz: sampling.rate,
        samples_per_frame: sampling.per_frame,
        sampling: note,
        boundaries,
        at_events,
        first_frame: place.first_frame,
        frame_count: place.frame_count,
        window: place.window,
        phases,
        comparison,
        totals,
        warnings,
        file_warnings: 0,
        params: segmentation.map(|s| s.params),
        out_dir: None,
        samples: signal,
        thresholds,
    })
}

/// What the report says when the signal's samples are finer than the frames: `analog Angle at
/// 1250 Hz, frames at 1 Hz: boundaries at the sample, phase files in whole frames`.
fn sampling_note(signal: &Signal, sampling: Sampling, frame_rate: f64) -> Option<String> {
    (sampling.per_frame > 1).then(|| {
        format!(
            "{} at {} Hz, frames at {} Hz: boundaries at the sample, phase files in whole frames",
            signal.what, sampling.rate, frame_rate
        )
    })
}

/// The report's `method`: `paper` or `robust` for the detector, `events` without one.
fn method_name(segmentation: Option<&Segmentation>) -> &'static str {
    segmentation.map_or("events", |s| s.method.as_str())
}

/// The robust detector's local threshold at each boundary: (sample, value).
fn thresholds(segmentation: &Segmentation) -> Vec<(usize, f64)> {
    segmentation
        .boundaries
        .iter()
        .map(|b| (b.index, b.threshold))
        .collect()
}

/// At events: phase k runs from event k to event k+1, with the signal's statistics when there
/// is a signal.
fn cuts_at_events(
    options: &CutOptions,
    file: &c3d::C3dFile<'_>,
    label: &str,
    values: Option<&[f64]>,
    sampling: Sampling,
) -> Result<Found, CutError> {
    let first = file.first_frame();
    let used = recorded::select(file, label, options.context.as_deref())?;
    let warnings = used
        .problem
        .clone()
        .map(|message| CutWarning {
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
        .filter_map(|&f| usize::try_from(f - first).ok())
        .map(|f| sampling.sample_of(f))
        .collect();
    let stats = match values {
        Some(values) => {
            let config = &options.config;
            // The paper's method bridges no gap, but the events' phases flag long gaps as the
            // robust method would, at its (default) limit.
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

/// The detector's phases in the signal.
fn cuts_detected(config: &Config, values: &[f64], sampling: Sampling) -> Result<Found, CutError> {
    let segmentation = motion_phases::detect(values, sampling.rate, config)?;
    let warnings = segmentation.warnings.iter().map(warning).collect();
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

/// A detector's warning: its code, in kebab case.
fn warning(w: &motion_phases::Warning) -> CutWarning {
    CutWarning {
        code: w.code().replace('_', "-"),
        message: w.to_string(),
        offset: None,
    }
}

/// The report's row of one phase: its frames, statistics and comparison (the events and its
/// file come later).
fn phase_row(
    cut: &Cut,
    comparison: Option<&motion_phases::Comparison>,
    sampling: Sampling,
    first: i64,
) -> PhaseRow {
    let stats = cut.stats.as_ref();
    let compared = comparison.and_then(|c| c.phase(cut.phase));
    let duration_s = (cut.end - cut.start) as f64 / sampling.rate;
    let (start, end) = (sampling.frame_of(cut.start), sampling.frame_of(cut.end));
    PhaseRow {
        phase: cut.phase,
        start_frame: first + frame_offset(start),
        end_frame: first + frame_offset(end),
        start_time_s: sampling.time_of(cut.start),
        end_time_s: sampling.time_of(cut.end),
        frames: end - start + 1,
        max: stats.map(|s| s.max),
        min: stats.map(|s| s.min),
        mean: stats.map(|s| s.mean),
        range: stats.map(|s| s.range),
        duration_s,
        finish_frame: stats.map(|s| first + frame_offset(sampling.frame_of(s.opposite))),
        drive_s: stats.map(|s| s.drive_s),
        recovery_s: stats.map(|s| s.recovery_s),
        drive_recovery_ratio: stats.and_then(|s| s.drive_recovery_ratio),
        rate_per_min: (duration_s > 0.0).then(|| 60.0 / duration_s),
        valid_frames: stats.map(|s| s.valid_frames),
        flags: stats.map(|s| s.flags.clone()).unwrap_or_default(),
        local: stats.and_then(|s| s.local.clone()),
        rms_from_mean: compared.map(|c| c.rms_from_mean),
        outlier: compared.is_some_and(|c| c.outlier),
        file: None,
        events: Vec::new(),
        start_sample: cut.start,
        end_sample: cut.end,
    }
}

/// A 0-based frame index as an offset from the first frame's number.
fn frame_offset(index: usize) -> i64 {
    i64::try_from(index).unwrap_or(i64::MAX)
}
