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
    /// Seconds from the start of the capture: frame 1 is at time 0.
    pub time_s: f64,
    /// The frame number the time falls on, numbered as in the file: round(time × rate) + 1.
    pub frame: i64,
    /// The header's display flag; `None` for parameter events.
    pub display: Option<bool>,
    /// Where it came from.
    pub source: EventSource,
}

/// The frame number of a time, frame 1 being time 0.
pub(crate) fn frame_of(time_s: f64, rate: f64) -> i64 {
    if rate > 0.0 && time_s.is_finite() {
        (time_s * rate).round() as i64 + 1
    } else {
        1
    }
}

pub(crate) fn collect(
    header: &Header,
    params: &Parameters<'_>,
    rate: f64,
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
            frame: frame_of(time, rate),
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
            frame: frame_of(time, rate),
            display: None,
            source: EventSource::Parameters,
        });
    }
    out
}
