//! An event to write ([`NewEvent`]) and how many the EVENT group holds.

use crate::spec;

/// The most events one EVENT group holds: each per-event parameter's last dimension is one byte.
pub const MAX_EVENTS: usize = spec::MAX_DIMENSION_SIZE;

/// An event to write into the EVENT group with [`Editor::add_events`](super::Editor::add_events).
#[derive(Clone, Debug, PartialEq)]
pub struct NewEvent {
    /// The label, e.g. `Foot Strike`.
    pub label: String,
    /// The context, e.g. `Left`; empty for none.
    pub context: String,
    /// The description, e.g. `The instant the heel strikes the ground`; empty for none.
    pub description: String,
    /// Seconds on the file's [`Clock`](crate::Clock), as [`Event::time_s`](crate::Event::time_s) reads them back.
    pub time_s: f64,
}

impl NewEvent {
    /// An event with no description.
    pub fn new(label: &str, context: &str, time_s: f64) -> NewEvent {
        NewEvent {
            label: label.to_string(),
            context: context.to_string(),
            description: String::new(),
            time_s,
        }
    }

    /// The icon Vicon gives the label in EVENT:ICON_IDS: 1 for a foot strike, 2 for a foot
    /// off, 0 for any other.
    pub fn icon_id(label: &str) -> i16 {
        let l = label.trim().to_ascii_lowercase();
        if l.ends_with("strike") {
            1
        } else if l.ends_with(" off") || l == "off" {
            2
        } else {
            0
        }
    }
}
