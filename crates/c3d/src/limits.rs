//! Bounds on what a file may make the reader allocate or walk.

/// Upper bounds checked before the reader allocates or iterates anything sized by the file.
///
/// The file's own length already bounds most sizes (every count is checked against the bytes
/// that back it); these limits bound the rest and let embedders parse untrusted files tightly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Most parameter records (groups and parameters) read from one section.
    pub max_parameter_records: usize,
    /// Most 3-D points per frame.
    pub max_points: usize,
    /// Most analog channels.
    pub max_analog_channels: usize,
    /// Most frames read from a file whose frames hold no bytes (no points and no analog
    /// channels). Such frames are not backed by data, so the file's length cannot bound their
    /// count, and a damaged POINT:LONG_FRAMES can claim billions of them.
    pub max_empty_frames: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_parameter_records: 65_536,
            max_points: 65_535,
            max_analog_channels: 65_535,
            max_empty_frames: 1 << 20,
        }
    }
}
