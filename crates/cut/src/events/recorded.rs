//! The events the file records (header and EVENT group): selected by label and context as
//! phase boundaries (`--at-events`), and listed inside each phase. A leaf below the report,
//! which names these types, so that the report and the modules that build on it
//! ([`from_cut`](super::from_cut())) do not import each other in a circle.

use serde::Serialize;

use crate::error::CutError;
use crate::numbers;

/// The events a cut used, as reported.
#[derive(Debug, Clone, Serialize)]
pub struct EventsUsed {
    /// The label asked for.
    pub label: String,
    /// The context asked for; `None`: every context (then the label has at most one).
    pub context: Option<String>,
    /// The boundary frames, numbered as in the file (the frame `info` reports for each event),
    /// sorted, each once, within the file's frames.
    pub frames: Vec<i64>,
    /// Matching events left out because their frame lies outside the file's frames.
    pub outside: usize,
    /// Matching events that fell on a frame already taken (the same event in the header and
    /// in the EVENT group).
    pub duplicates: usize,
    /// Fewer than two matching events: why there are no phases, and what the file has.
    #[serde(skip)]
    pub problem: Option<String>,
}

impl EventsUsed {
    /// `"Foot Strike" (Left)`, for the text report.
    pub fn describe(&self) -> String {
        match &self.context {
            Some(c) => format!("{:?} ({c})", self.label),
            None => format!("{:?}", self.label),
        }
    }
}

/// Names compare trimmed and ignoring ASCII case.
fn same(a: &str, b: &str) -> bool {
    a.trim().eq_ignore_ascii_case(b.trim())
}

/// What `--at-events LABEL [--context C]` asks for, resolved against the file's events: the
/// label as stored, and the context (from `--context`, or from the label's first words when
/// the label is one `info` prints, `Left Foot Strike`).
#[derive(Debug, Clone, PartialEq, Eq)]
struct Asked {
    label: String,
    context: Option<String>,
}

/// Resolves `label` (and `context`): a label the file has is taken as it is; otherwise, when it
/// reads as `<context> <label>` for an event of the file (as `info` prints them), it means that
/// label in that context. `--context` then must agree with the one in the label.
fn resolve(file: &c3d::C3dFile<'_>, label: &str, context: Option<&str>) -> Result<Asked, CutError> {
    let exact = Asked {
        label: label.to_string(),
        context: context.map(str::to_string),
    };
    if file.events().iter().any(|e| same(&e.label, label)) {
        return Ok(exact);
    }
    let split = file.events().iter().find(|e| {
        !e.context.trim().is_empty()
            && same(&format!("{} {}", e.context.trim(), e.label.trim()), label)
    });
    let Some(e) = split else {
        return Ok(exact);
    };
    if let Some(c) = context.filter(|c| !same(c, &e.context)) {
        return Err(CutError::ContextMismatch {
            label: label.to_string(),
            named: e.context.trim().to_string(),
            given: c.to_string(),
        });
    }
    Ok(Asked {
        label: e.label.trim().to_string(),
        context: Some(e.context.trim().to_string()),
    })
}

/// The contexts of the events labelled `label`, with a count each, in order of first
/// appearance (an empty context is `""`).
fn contexts<'a>(file: &'a c3d::C3dFile<'_>, label: &str) -> Vec<(&'a str, usize)> {
    let mut seen: Vec<(&str, usize)> = Vec::new();
    for e in file.events().iter().filter(|e| same(&e.label, label)) {
        let c = e.context.trim();
        match seen.iter_mut().find(|(s, _)| same(s, c)) {
            Some(entry) => entry.1 += 1,
            None => seen.push((c, 1)),
        }
    }
    seen
}

/// The frames of the events labelled `label` (and of `context`, when given), in time order
/// whatever the order they are stored in. `Left Foot Strike` means label `Foot Strike` in
/// context `Left` (a label the file has is taken as it is). An error, naming the contexts
/// with their counts, when the label's events have more than one context and none was chosen:
/// mixing the sides would cut steps, not cycles.
///
/// # Errors
/// [`CutError::SeveralContexts`] as above; [`CutError::ContextMismatch`] when the label names
/// a context and `context` another.
pub fn select(
    file: &c3d::C3dFile<'_>,
    label: &str,
    context: Option<&str>,
) -> Result<EventsUsed, CutError> {
    let asked = resolve(file, label, context)?;
    let (label, context) = (asked.label.as_str(), asked.context.as_deref());
    if context.is_none() {
        let found = contexts(file, label);
        if found.len() > 1 {
            return Err(CutError::SeveralContexts {
                label: label.to_string(),
                contexts: found.iter().map(|(c, n)| (c.to_string(), *n)).collect(),
            });
        }
    }
    let (f0, f1) = (file.first_frame(), file.last_frame());
    let mut frames = Vec::new();
    let mut outside = 0;
    for e in file.events() {
        if !same(&e.label, label) || context.is_some_and(|c| !same(&e.context, c)) {
            continue;
        }
        if (f0..=f1).contains(&e.frame) && file.frame_count() > 0 {
            frames.push(e.frame);
        } else {
            outside += 1;
        }
    }
    frames.sort_unstable();
    let matched = frames.len();
    frames.dedup();
    let duplicates = matched - frames.len();
    let problem = (frames.len() < 2).then(|| {
        let asked = match context {
            Some(c) => format!("{label:?} with context {c:?}"),
            None => format!("{label:?}"),
        };
        let outside = if outside > 0 {
            format!(" ({outside} more outside the frames {f0}..{f1})")
        } else {
            String::new()
        };
        format!(
            "{} {asked}{outside}, at least 2 are needed; the file has {}",
            numbers::count(frames.len(), "event", "events"),
            inventory(file)
        )
    });
    Ok(EventsUsed {
        label: label.to_string(),
        context: context.map(str::to_string),
        frames,
        outside,
        duplicates,
        problem,
    })
}

/// One of the file's events inside a phase.
#[derive(Debug, Clone, Serialize)]
pub struct PhaseEvent {
    /// The label (EVENT:LABELS, or the header's).
    pub label: String,
    /// The context (`Left`), empty when there is none.
    pub context: String,
    /// The frame it falls on, numbered as in the file.
    pub frame: i64,
    /// Seconds from the start of the capture (frame 1 at 0), as stored.
    pub time_s: f64,
    /// Where the frame lies in the phase: 0 at its first frame, 100 at its last.
    pub percent: f64,
}

impl PhaseEvent {
    /// `Left Foot Off`, as `info` names it.
    pub fn name(&self) -> String {
        name(&self.label, &self.context)
    }
}

/// `Left Foot Off`: the context, then the label (the label alone without a context).
pub fn name(label: &str, context: &str) -> String {
    let (label, context) = (label.trim(), context.trim());
    if context.is_empty() {
        label.to_string()
    } else {
        format!("{context} {label}")
    }
}

/// The file's events, each with the frame it falls on, in time order (frame, then time, then
/// name), for [`within`]. A header event that only repeats an EVENT-group event (the same
/// frame, its 4-character label the start of that event's label: `Catc` for `Catch`, as
/// writers fill the header's slots) is left out, so each event is listed once.
pub fn timeline<'f>(file: &'f c3d::C3dFile<'_>) -> Vec<(i64, &'f c3d::Event)> {
    let params: Vec<&c3d::Event> = file
        .events()
        .iter()
        .filter(|e| e.source == c3d::EventSource::Parameters)
        .collect();
    let repeats = |e: &c3d::Event| {
        let short = e.label.trim().to_ascii_lowercase();
        e.source == c3d::EventSource::Header
            && !short.is_empty()
            && params.iter().any(|p| {
                p.frame == e.frame && p.label.trim().to_ascii_lowercase().starts_with(&short)
            })
    };
    let mut all: Vec<(i64, &c3d::Event)> = file
        .events()
        .iter()
        .filter(|e| !repeats(e))
        .map(|e| (e.frame, e))
        .collect();
    all.sort_by(|(fa, a), (fb, b)| {
        fa.cmp(fb)
            .then(a.time_s.total_cmp(&b.time_s))
            .then_with(|| name(&a.label, &a.context).cmp(&name(&b.label, &b.context)))
    });
    all
}

/// The events of `timeline` whose frame lies in `start..=end` (frames numbered as in the
/// file), in time order, each with its percent of the phase: `100 × (frame − start) / (end −
/// start)`, so the events a phase was cut at are at 0 and 100.
pub fn within(timeline: &[(i64, &c3d::Event)], start: i64, end: i64) -> Vec<PhaseEvent> {
    let span = end.saturating_sub(start).max(1) as f64;
    timeline
        .iter()
        .filter(|(f, _)| (start..=end).contains(f))
        .map(|&(frame, e)| PhaseEvent {
            label: e.label.trim().to_string(),
            context: e.context.trim().to_string(),
            frame,
            time_s: e.time_s,
            percent: 100.0 * (frame - start) as f64 / span,
        })
        .collect()
}

/// The file's events by label and context, in order of first appearance with a count each:
/// `"Foot Strike" (Left) ×11, "Foot Strike" (Right) ×11`.
fn inventory(file: &c3d::C3dFile<'_>) -> String {
    let mut seen: Vec<(&str, &str, usize)> = Vec::new();
    for e in file.events() {
        match seen
            .iter_mut()
            .find(|(l, c, _)| *l == e.label.as_str() && *c == e.context.as_str())
        {
            Some(entry) => entry.2 += 1,
            None => seen.push((&e.label, &e.context, 1)),
        }
    }
    if seen.is_empty() {
        return "no events".into();
    }
    let list: Vec<String> = seen
        .iter()
        .map(|(l, c, n)| {
            if c.is_empty() {
                format!("{l:?} ×{n}")
            } else {
                format!("{l:?} ({c}) ×{n}")
            }
        })
        .collect();
    format!("these events: {}", list.join(", "))
}
