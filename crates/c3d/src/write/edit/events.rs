//! Writing events into the EVENT group as Vicon writes it, keeping the file's own: `USED`
//! (int16); `CONTEXTS`, `LABELS`, `DESCRIPTIONS`, `SUBJECTS` (character arrays as wide as the
//! longest entry); `TIMES` (2 × N floats, minutes then seconds); `ICON_IDS` (1 strike, 2 off,
//! 0 otherwise) and `GENERIC_FLAGS` (0). Nexus, Mokka, ezc3d, py-c3d and Kinetics Toolkit read
//! events from these.
//!
//! Replacing a label removes the EVENT group's events of that label (case ignored, any
//! context) and the header's events whose label is the label's start (its first four
//! characters, or two in a file of two-character labels): the header keeps only what is not
//! replaced, and new events go into the EVENT group alone.

use crate::error::WriteError;
use crate::model::Value;
use crate::read::events::{self, Event, EventSource};
use crate::read::file::C3dFile;
use crate::read::header::HeaderEvent;
use crate::read::params::DataType;
use crate::text::name_eq;

use super::changes::Changes;
use super::edits::Edits;
use super::new_event::{NewEvent, MAX_EVENTS};
use super::selection::Selection;

/// `[⌊t/60⌋, t − 60⌊t/60⌋]`: EVENT:TIMES's minutes and seconds for `t` seconds.
fn minutes_seconds(t: f64) -> [f32; 2] {
    let minutes = (t / 60.0).floor();
    [minutes as f32, (t - 60.0 * minutes) as f32]
}

/// Whether a stored label is one of `labels` (trimmed, case ignored).
fn is_replaced(label: &str, labels: &[String]) -> bool {
    labels
        .iter()
        .any(|l| l.trim().eq_ignore_ascii_case(label.trim()))
}

/// Whether header event `e` is replaced: its label (four characters, or two when header word
/// 150 says so) is the start of one of `labels`, case ignored.
pub(super) fn header_replaced(file: &C3dFile<'_>, e: &HeaderEvent, labels: &[String]) -> bool {
    let four = file.header().four_char_event_labels();
    let stored = e.label_lossy(four);
    if stored.is_empty() {
        return false;
    }
    let n = if four { 4 } else { 2 };
    labels.iter().any(|l| {
        let start: String = l.trim().chars().take(n).collect();
        start.trim().eq_ignore_ascii_case(&stored)
    })
}

/// One event of the rewritten group: its strings, its stored (minutes, seconds) and the index
/// of its entries in the input's per-event parameters (`None` for a new event).
struct Row {
    label: String,
    context: String,
    description: String,
    subject: String,
    times: [f32; 2],
    old: Option<usize>,
}

/// The EVENT group's events as stored (in the order of its per-event entries).
fn group_events(file: &C3dFile<'_>) -> Vec<Event> {
    events::stored(
        file.header(),
        file.parameters(),
        file.clock(),
        &mut crate::error::Warnings::new(),
    )
    .into_iter()
    .filter(|e| e.source == EventSource::Parameters)
    .collect()
}

/// The stored (minutes, seconds) of the input's event `k`.
fn stored_times(file: &C3dFile<'_>, k: usize, e: &Event) -> [f32; 2] {
    let Some(p) = file.parameters().get("EVENT", "TIMES") else {
        return minutes_seconds(e.time_s);
    };
    let dims = p.dimensions();
    match p.f32s() {
        Some(v) if dims.len() >= 2 && dims[0] >= 2 && v.len() >= (k + 1) * dims[0] => {
            [v[k * dims[0]], v[k * dims[0] + 1]]
        }
        _ => minutes_seconds(e.time_s),
    }
}

/// The rows of the rewritten group: the input's kept events, then the new ones; `None` when
/// the edit leaves the group as it is.
fn rows(edits: &Edits<'_, '_>, sel: &Selection) -> Result<Option<Vec<Row>>, WriteError> {
    let file = edits.file;
    let old = group_events(file);
    let in_range = |frame: i64| {
        !sel.range_changed || (frame >= i64::from(sel.first) && frame <= i64::from(sel.last))
    };
    let mut out = Vec::new();
    for (k, e) in old.iter().enumerate() {
        if in_range(e.frame) && !is_replaced(&e.label, &edits.replace_labels) {
            out.push(Row {
                label: e.label.clone(),
                context: e.context.clone(),
                description: e.description.clone(),
                subject: e.subject.clone(),
                times: stored_times(file, k, e),
                old: Some(k),
            });
        }
    }
    if edits.new_events.is_empty() && out.len() == old.len() {
        return Ok(None);
    }
    let subject = file
        .parameters()
        .strings_continued("SUBJECTS", "NAMES")
        .and_then(|v| v.into_iter().next())
        .unwrap_or_default();
    for e in &edits.new_events {
        if !e.time_s.is_finite() {
            return Err(WriteError::EventTime {
                label: e.label.clone(),
                time: e.time_s,
            });
        }
        out.push(Row {
            label: e.label.clone(),
            context: e.context.clone(),
            description: e.description.clone(),
            subject: subject.clone(),
            times: minutes_seconds(e.time_s),
            old: None,
        });
    }
    if out.len() > MAX_EVENTS {
        return Err(WriteError::TooManyEvents { events: out.len() });
    }
    Ok(Some(out))
}

/// The names the rewrite sets itself; any other EVENT parameter with one entry per event is
/// carried along.
const WRITTEN: &[&str] = &[
    "USED",
    "CONTEXTS",
    "LABELS",
    "DESCRIPTIONS",
    "SUBJECTS",
    "TIMES",
    "ICON_IDS",
    "GENERIC_FLAGS",
];

/// Rewrites the EVENT group for the edit's new and replaced events, and for its crop: the
/// kept events first, in their stored order, then the new ones. Returns whether it did (when
/// it did not, a crop's own event filter still applies).
pub(super) fn rewrite(
    changes: &mut Changes,
    edits: &Edits<'_, '_>,
    sel: &Selection,
) -> Result<bool, WriteError> {
    if edits.new_events.is_empty() && edits.replace_labels.is_empty() {
        return Ok(false);
    }
    let Some(rows) = rows(edits, sel)? else {
        return Ok(false);
    };
    let file = edits.file;
    let n = rows.len();
    let col = |f: fn(&Row) -> &str| rows.iter().map(f).collect::<Vec<&str>>();
    let icons: Vec<i16> = rows.iter().map(|r| old_icon(file, r)).collect();
    let flags: Vec<i16> = rows.iter().map(|r| old_flag(file, r)).collect();
    let dim = u8::try_from(n).unwrap_or(u8::MAX);
    let values = [
        ("USED", Value::int16(dim.into())),
        ("CONTEXTS", Value::strings(&col(|r| &r.context), 0)),
        ("LABELS", Value::strings(&col(|r| &r.label), 0)),
        ("DESCRIPTIONS", Value::strings(&col(|r| &r.description), 0)),
        ("SUBJECTS", Value::strings(&col(|r| &r.subject), 0)),
        (
            "TIMES",
            Value::Float {
                dims: vec![2, dim],
                data: rows.iter().flat_map(|r| r.times).collect(),
            },
        ),
        (
            "ICON_IDS",
            Value::Int16 {
                dims: vec![dim],
                data: icons,
            },
        ),
        (
            "GENERIC_FLAGS",
            Value::Int16 {
                dims: vec![dim],
                data: flags,
            },
        ),
    ];
    for (name, value) in &values {
        changes.set(file, "EVENT", name, value)?;
    }
    carry_others(changes, file, &rows)?;
    Ok(true)
}

/// A kept event's ICON_IDS entry, or the label's icon for a new event (or a file without one).
fn old_icon(file: &C3dFile<'_>, r: &Row) -> i16 {
    old_entry(file, "ICON_IDS", r).unwrap_or_else(|| NewEvent::icon_id(&r.label))
}

/// A kept event's GENERIC_FLAGS entry, or 0.
fn old_flag(file: &C3dFile<'_>, r: &Row) -> i16 {
    old_entry(file, "GENERIC_FLAGS", r).unwrap_or(0)
}

/// The input's integer entry `name` of a kept event, when it has one.
fn old_entry(file: &C3dFile<'_>, name: &str, r: &Row) -> Option<i16> {
    let k = r.old?;
    let v = file.parameters().get("EVENT", name)?.numbers()?;
    v.get(k).map(|&x| x as i16)
}

/// Other EVENT parameters with one entry per input event (a vendor's own): the kept events'
/// entries, then blanks (spaces or zeros) for the new ones.
fn carry_others(changes: &mut Changes, file: &C3dFile<'_>, rows: &[Row]) -> Result<(), WriteError> {
    let params = file.parameters();
    let Some(group) = params.group("EVENT") else {
        return Ok(());
    };
    let n_old = group_events(file).len();
    let ids: Vec<(usize, usize)> = params
        .records
        .iter()
        .enumerate()
        .filter_map(|(i, _)| Changes::param(file, i).map(|p| (i, p)))
        .filter(|(_, p)| p.group_id == group.id && !WRITTEN.iter().any(|w| name_eq(p.name, w)))
        .filter(|(_, p)| n_old > 0 && p.dims.last().is_some_and(|&d| usize::from(d) == n_old))
        .map(|(i, p)| (i, p.data.len() / n_old))
        .collect();
    for (i, stride) in ids {
        let Some(p) = Changes::param(file, i) else {
            continue;
        };
        let blank = if p.data_type == DataType::Char {
            b' '
        } else {
            0
        };
        let mut raw = Vec::with_capacity(stride * rows.len());
        for r in rows {
            match r.old.and_then(|k| p.data.get(k * stride..(k + 1) * stride)) {
                Some(entry) => raw.extend_from_slice(entry),
                None => raw.resize(raw.len() + stride, blank),
            }
        }
        let mut dims = p.dims.to_vec();
        if let Some(d) = dims.last_mut() {
            *d = u8::try_from(rows.len()).unwrap_or(u8::MAX);
        }
        changes.replace_raw(file, i, p.data_type, &dims, &raw)?;
    }
    Ok(())
}
