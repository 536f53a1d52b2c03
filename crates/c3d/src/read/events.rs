//! Events from the header's 18 slots and from the EVENT group, as one list.

use crate::error::{WarningCode, Warnings};
use crate::read::header::Header;
use crate::read::params::Parameters;

/// Where an event was read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EventSource {
    /// One of the header's 18 event slots (words 151–234).
    Header,
    /// The EVENT parameter group (LABELS, CONTEXTS, TIMES …).
    Parameters,
}

impl EventSource {
    /// `header` or `parameters`, as used in reports.
    pub fn name(self) -> &'static str {
        match self {
            EventSource::Header => "header",
            EventSource::Parameters => "parameters",
        }
    }
}

/// A time event such as a foot strike.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// The label (EVENT:LABELS, or the header's 2- or 4-character label).
    pub label: String,
    /// The context (EVENT:CONTEXTS, e.g. `Left`), empty when there is none.
    pub context: String,
    /// The description (EVENT:DESCRIPTIONS), empty when there is none.
    pub description: String,
    /// The subject (EVENT:SUBJECTS), empty when there is none.
    pub subject: String,
    /// Seconds from the start of the capture (see [`Clock`]: frame 1 is at time 0, or frame 0
    /// in a file numbered from 0).
    pub time_s: f64,
    /// The frame number the time falls on, numbered as in the file: [`Clock::frame`], that is
    /// round(time × rate) + 1 (+ 0 in a file numbered from 0).
    pub frame: i64,
    /// The header's display flag; `None` for parameter events.
    pub display: Option<bool>,
    /// Where it came from.
    pub source: EventSource,
}

/// How a file's frame numbers map to seconds from the start of the capture, and back: the one
/// place the crate (and the CLI's export, events and reports) turns frames into times.
///
/// Time is `(frame − origin) / rate`, where the origin is the frame at time 0: frame 1, as the
/// C3D convention numbers a capture (a Vicon trial trimmed to start at frame 300 keeps the
/// numbering, and its event times, of the whole capture: frame 300 is at 299 / rate), or
/// frame 0 in a file whose first frame is 0 (OptiTrack numbers captures from 0). The
/// arithmetic is signed, so no frame number wraps.
///
/// ```
/// let clock = c3d::Clock::new(0, 160.0);
/// assert_eq!((clock.origin(), clock.time(0), clock.frame(0.5)), (0, 0.0, 80));
/// let clock = c3d::Clock::new(10, 50.0);
/// assert_eq!((clock.origin(), clock.time(10), clock.frame(0.18)), (1, 0.18, 10));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clock {
    origin: i64,
    rate: f64,
}

impl Clock {
    /// The clock of a file whose first frame is `first_frame`, at `rate` frames per second:
    /// origin 0 when the first frame is 0 (or, which no file has, below), otherwise 1.
    pub fn new(first_frame: i64, rate: f64) -> Clock {
        Clock {
            origin: first_frame.clamp(0, 1),
            rate,
        }
    }

    /// The frame number at time 0: 0 for a file numbered from 0, otherwise 1.
    pub fn origin(&self) -> i64 {
        self.origin
    }

    /// The frame rate (frames per second) the clock counts in.
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// Seconds from the start of the capture of frame `frame` (numbered as in the file);
    /// 0 when the rate is not positive.
    pub fn time(&self, frame: i64) -> f64 {
        if self.rate > 0.0 {
            (frame - self.origin) as f64 / self.rate
        } else {
            0.0
        }
    }

    /// The time of analog sample `sample` (0-based) of frame `frame`, with `samples_per_frame`
    /// samples per frame at `analog_rate` samples per second; 0 when that rate is not positive.
    pub fn sample_time(
        &self,
        frame: i64,
        sample: usize,
        samples_per_frame: usize,
        analog_rate: f64,
    ) -> f64 {
        if analog_rate > 0.0 {
            ((frame - self.origin) as f64 * samples_per_frame as f64 + sample as f64) / analog_rate
        } else {
            0.0
        }
    }

    /// The frame (numbered as in the file) that time `time_s` falls on: the nearest;
    /// the origin when the rate is not positive or the time not finite.
    pub fn frame(&self, time_s: f64) -> i64 {
        if self.rate > 0.0 && time_s.is_finite() {
            // `as` saturates: an absurd time gives an absurd but finite frame.
            ((time_s * self.rate).round() as i64).saturating_add(self.origin)
        } else {
            self.origin
        }
    }
}

/// The events of the header and the EVENT group in time order (stable: at equal times, header
/// events first, then each source's own order).
pub(crate) fn collect(
    header: &Header,
    params: &Parameters<'_>,
    clock: Clock,
    warnings: &mut Warnings,
) -> Vec<Event> {
    let mut out = stored(header, params, clock, warnings);
    out.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    out
}

/// The events as stored: the header's, then the EVENT group's, each in its own order.
pub(crate) fn stored(
    header: &Header,
    params: &Parameters<'_>,
    clock: Clock,
    warnings: &mut Warnings,
) -> Vec<Event> {
    let mut out = Vec::new();
    let four = header.four_char_event_labels();
    for e in header.used_events() {
        let time = f64::from(e.time);
        out.push(Event {
            label: e.label_lossy(four),
            context: String::new(),
            description: String::new(),
            subject: String::new(),
            time_s: time,
            frame: clock.frame(time),
            display: Some(e.display),
            source: EventSource::Header,
        });
    }
    let Some(times) = params.get("EVENT", "TIMES").and_then(|p| {
        let dims = p.dimensions();
        p.numbers().map(|v| (v, dims))
    }) else {
        return out;
    };
    let (values, dims) = times;
    // TIMES is 2 × n: minutes then seconds; a 1-D array holds seconds alone.
    let per = if dims.len() >= 2 { dims[0].max(1) } else { 1 };
    let available = values.len() / per;
    let used = params
        .get("EVENT", "USED")
        .and_then(|p| p.first_count())
        .map_or(available, |u| u as usize);
    if used > available {
        warnings.push(
            WarningCode::Event,
            format!("EVENT:USED is {used} but EVENT:TIMES holds {available} times"),
            None,
        );
    }
    let strings = |name: &str| params.strings_continued("EVENT", name).unwrap_or_default();
    let labels = strings("LABELS");
    let contexts = strings("CONTEXTS");
    let descriptions = strings("DESCRIPTIONS");
    let subjects = strings("SUBJECTS");
    let at = |v: &[String], i: usize| v.get(i).cloned().unwrap_or_default();
    for i in 0..used.min(available) {
        let time = if per >= 2 {
            values[i * per] * 60.0 + values[i * per + 1]
        } else {
            values[i]
        };
        out.push(Event {
            label: at(&labels, i),
            context: at(&contexts, i),
            description: at(&descriptions, i),
            subject: at(&subjects, i),
            time_s: time,
            frame: clock.frame(time),
            display: None,
            source: EventSource::Parameters,
        });
    }
    out
}
