//! Writing detected events into a file's EVENT group (`c3dcut events -o`, Python's
//! `write_events`): the file's own events are kept, a detected event within
//! [`KEEP_EXISTING_S`] of one of the file's with the same label and context is left out (warning
//! `kept-existing`), and `replace` first removes the file's events of the labels written.

use c3d::edit::NewEvent;

use super::detect::DetectedEvent;
use crate::error::CutError;
use crate::report::CutWarning;

/// A detected event this close (seconds) to one of the file's own with the same label and
/// context is the same event: the file's is kept.
pub const KEEP_EXISTING_S: f64 = 0.020;

/// What [`prepare`] writes: the events added, the labels replaced and the warnings.
#[derive(Debug, Clone, Default)]
pub struct EventWrite {
    /// The events added to the EVENT group, in time order.
    pub added: Vec<NewEvent>,
    /// For each added event, its index in the detected events.
    pub sources: Vec<usize>,
    /// The labels whose events the file loses first (with `replace`), each once.
    pub replaced: Vec<String>,
    /// `kept-existing` for each detected event left out.
    pub warnings: Vec<CutWarning>,
}

/// Vicon's description of a gait event's label, or none.
fn description(label: &str) -> &'static str {
    match label.trim().to_ascii_lowercase().as_str() {
        "foot strike" => "The instant the heel strikes the ground",
        "foot off" => "The instant the toe leaves the ground",
        _ => "",
    }
}

/// Works out what writing `events` into `file` adds (see the module docs).
pub fn prepare(file: &c3d::C3dFile<'_>, events: &[DetectedEvent], replace: bool) -> EventWrite {
    let mut out = EventWrite::default();
    if replace {
        for e in events {
            if !out
                .replaced
                .iter()
                .any(|l| l.eq_ignore_ascii_case(&e.label))
            {
                out.replaced.push(e.label.clone());
            }
        }
    }
    let same = |a: &str, b: &str| a.trim().eq_ignore_ascii_case(b.trim());
    let own: Vec<&c3d::Event> = file
        .events()
        .iter()
        .filter(|e| !replace || !out.replaced.iter().any(|l| same(l, &e.label)))
        .collect();
    for (k, e) in events.iter().enumerate() {
        let existing = own.iter().find(|o| {
            same(&o.label, &e.label)
                && same(&o.context, &e.context)
                && (o.time_s - e.time_s).abs() <= KEEP_EXISTING_S
        });
        if let Some(o) = existing {
            out.warnings.push(CutWarning {
                code: "kept-existing".into(),
                message: format!(
                    "{} {} at {:.4} s: the file already has it at {:.4} s (frame {}); kept the file's",
                    e.context, e.label, e.time_s, o.time_s, o.frame
                )
                .trim_start()
                .to_string(),
                offset: None,
            });
            continue;
        }
        out.sources.push(k);
        out.added.push(NewEvent {
            label: e.label.clone(),
            context: e.context.clone(),
            description: description(&e.label).to_string(),
            time_s: e.time_s,
        });
    }
    out
}

impl EventWrite {
    /// An editor of `file` with these events written.
    ///
    /// # Errors
    /// [`CutError::Write`] when the EVENT group cannot take them (more than
    /// [`c3d::edit::MAX_EVENTS`]).
    pub fn editor<'f, 'a>(
        &self,
        file: &'f c3d::C3dFile<'a>,
    ) -> Result<c3d::Editor<'f, 'a>, CutError> {
        let mut editor = c3d::Editor::new(file);
        editor.replace_event_labels(&self.replaced)?;
        editor.add_events(&self.added)?;
        Ok(editor)
    }
}
