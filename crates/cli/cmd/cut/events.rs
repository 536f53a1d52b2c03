//! `--at-events`: the file's own events (header and EVENT group) as phase boundaries.

use serde::Serialize;

/// The events a cut used, as reported.
#[derive(Debug, Clone, Serialize)]
pub struct EventsUsed {
    /// The label asked for.
    pub label: String,
    /// The context asked for, if any.
    pub context: Option<String>,
    /// The boundary frames, numbered as in the file (the frame `info` reports for each event),
    /// sorted, each once, within the file's frames.
    pub frames: Vec<u32>,
    /// Matching events left out because their frame lies outside the file's frames.
    pub outside: usize,
    /// Matching events that fell on a frame already taken (the same event in the header and
    /// in the EVENT group).
    pub duplicates: usize,
    /// Why there are no phases: fewer than two matching events, and what the file has.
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

/// The frames of the events labelled `label` (and of `context`, when given).
pub fn select(file: &c3d::C3dFile<'_>, label: &str, context: Option<&str>) -> EventsUsed {
    let (f0, f1) = (i64::from(file.first_frame()), i64::from(file.last_frame()));
    let mut frames = Vec::new();
    let mut outside = 0;
    for e in file.events() {
        if !same(&e.label, label) || context.is_some_and(|c| !same(&e.context, c)) {
            continue;
        }
        match u32::try_from(e.frame) {
            Ok(f) if (f0..=f1).contains(&e.frame) && file.frame_count() > 0 => frames.push(f),
            _ => outside += 1,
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
            "{} event{} {asked}{outside}, at least 2 are needed; the file has {}",
            frames.len(),
            if frames.len() == 1 { "" } else { "s" },
            inventory(file)
        )
    });
    EventsUsed {
        label: label.to_string(),
        context: context.map(str::to_string),
        frames,
        outside,
        duplicates,
        problem,
    }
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
