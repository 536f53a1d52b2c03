//! What an [`Editor`](super::Editor) has been asked to do: the file and the edit lists, which the
//! selection and the plan read.

use crate::model::Value;

use super::new_event::NewEvent;
use crate::read::file::C3dFile;

/// The edits made so far, in the order made.
#[derive(Clone, Debug)]
pub(super) struct Edits<'f, 'a> {
    /// The file edited.
    pub(super) file: &'f C3dFile<'a>,
    /// The kept frames, numbered as in the file; `None` keeps them all.
    pub(super) range: Option<(u32, u32)>,
    /// Parameters set: group, name, value.
    pub(super) params: Vec<(String, String, Value)>,
    /// Points renamed: index, new name.
    pub(super) point_names: Vec<(usize, String)>,
    /// Analog channels renamed: index, new name.
    pub(super) analog_names: Vec<(usize, String)>,
    /// Points dropped.
    pub(super) drop_points: Vec<usize>,
    /// Analog channels dropped.
    pub(super) drop_analog: Vec<usize>,
    /// Events added to the EVENT group.
    pub(super) new_events: Vec<NewEvent>,
    /// Labels whose events the edit removes (EVENT group and header).
    pub(super) replace_labels: Vec<String>,
}
