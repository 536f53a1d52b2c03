//! Which points, channels and frames an edit keeps, checked against the file.

use crate::error::WriteError;
use crate::read::file::C3dFile;

use super::edits::Edits;

/// A frame number of the file as the header's and TRIAL's unsigned fields hold it (a file's
/// numbers are never negative; past `u32::MAX`, as a file of 2³² frames might go, it saturates).
pub(super) fn header_u32(frame: i64) -> u32 {
    u32::try_from(frame.max(0)).unwrap_or(u32::MAX)
}

/// Which points, channels and frames an edit keeps.
#[derive(Clone, Debug)]
pub(super) struct Selection {
    /// Per input point: whether it is kept.
    pub(super) keep_point: Vec<bool>,
    /// Per input channel: whether it is kept.
    pub(super) keep_analog: Vec<bool>,
    /// Points kept.
    pub(super) new_points: usize,
    /// Channels kept.
    pub(super) new_channels: usize,
    /// Whether any point or channel is dropped.
    pub(super) drops: bool,
    /// The kept frame range, numbered as in the file.
    pub(super) first: u32,
    /// The last kept frame.
    pub(super) last: u32,
    /// The first kept frame's 0-based index.
    pub(super) i0: usize,
    /// Frames kept.
    pub(super) count: usize,
    /// Whether the frame count changes.
    pub(super) range_changed: bool,
}

impl Selection {
    /// Checks the dropped indices and works out what is kept.
    pub(super) fn new(edits: &Edits<'_, '_>) -> Result<Selection, WriteError> {
        let file = edits.file;
        let n_points = file.point_info().count;
        let channels = file.analog_info().channels;
        if let Some(i) = edits.drop_points.iter().find(|&&i| i >= n_points) {
            return Err(WriteError::NoSuchPoint {
                index: *i,
                count: n_points,
                action: "drop",
            });
        }
        if let Some(i) = edits.drop_analog.iter().find(|&&i| i >= channels) {
            return Err(WriteError::NoSuchChannel {
                index: *i,
                count: channels,
                action: "drop",
            });
        }
        let keep_point: Vec<bool> = (0..n_points)
            .map(|i| !edits.drop_points.contains(&i))
            .collect();
        let keep_analog: Vec<bool> = (0..channels)
            .map(|i| !edits.drop_analog.contains(&i))
            .collect();
        let new_points = keep_point.iter().filter(|&&k| k).count();
        let new_channels = keep_analog.iter().filter(|&&k| k).count();
        let (first, last) = edits.range.unwrap_or((
            header_u32(file.first_frame()),
            header_u32(file.last_frame()),
        ));
        let (i0, count) = if file.frame_count() == 0 {
            (0, 0)
        } else {
            (
                (i64::from(first) - file.first_frame()) as usize,
                (last - first) as usize + 1,
            )
        };
        Ok(Selection {
            drops: new_points != n_points || new_channels != channels,
            keep_point,
            keep_analog,
            new_points,
            new_channels,
            first,
            last,
            i0,
            count,
            range_changed: count != file.frame_count(),
        })
    }

    /// Whether the frame records change: a new range or dropped columns.
    pub(super) fn frames_changed(&self) -> bool {
        self.range_changed || self.drops
    }

    /// The size of an output frame.
    pub(super) fn frame_size(&self, file: &C3dFile<'_>) -> usize {
        let spf = file.analog_info().samples_per_frame;
        (self.new_points * 4 + self.new_channels * spf) * file.storage().word_size()
    }
}
