//! What parsing works out about a file's data, and what decoding needs: where the frames are
//! and how big each is, what the points and analog channels are. The reader (`file`) fills
//! these in; the frame decoder (`frames`) reads by them, so both import this module and
//! neither imports the other for it.

use crate::encoding::{Processor, Storage};

/// Where the frames are and how big each is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// The processor encoding of every number.
    pub processor: Processor,
    /// int16 or float32 samples.
    pub storage: Storage,
    /// The data section's first block (1-based).
    pub data_start_block: u32,
    /// Absolute offset of the first frame.
    pub data_offset: usize,
    /// Bytes per frame: 3-D points, then analog samples.
    pub frame_size: usize,
    /// The first frame's number, as the file numbers it.
    pub first_frame: i64,
    /// Frames read: what the file claims, or fewer when the data section holds fewer.
    pub frame_count: usize,
    /// Frames the file claims (header, POINT:FRAMES, LONG_FRAMES or TRIAL).
    pub claimed_frame_count: usize,
    /// Whole frames the data section holds.
    pub frames_in_data: usize,
}

/// What the 3-D points are.
#[derive(Clone, Debug, PartialEq)]
pub struct PointInfo {
    /// Points per frame (header word 2).
    pub count: usize,
    /// POINT:SCALE (or header words 7–8): multiplies int16 coordinates; its magnitude is the
    /// residual unit.
    pub scale: f32,
    /// Frames per second (POINT:RATE, or header words 11–12).
    pub rate: f64,
    /// POINT:LABELS, LABELS2 … for the `count` points, trailing spaces trimmed.
    pub labels: Vec<String>,
    /// POINT:DESCRIPTIONS, DESCRIPTIONS2 …, one per point (empty where missing).
    pub descriptions: Vec<String>,
    /// POINT:UNITS, e.g. `mm`.
    pub units: String,
}

/// What the analog channels are and how to scale them.
#[derive(Clone, Debug, PartialEq)]
pub struct AnalogInfo {
    /// Channels (ANALOG:USED).
    pub channels: usize,
    /// Samples per channel per 3-D frame.
    pub samples_per_frame: usize,
    /// Samples per second per channel (ANALOG:RATE, or point rate × samples per frame).
    pub rate: f64,
    /// ANALOG:LABELS, LABELS2 …, one per channel.
    pub labels: Vec<String>,
    /// ANALOG:DESCRIPTIONS, one per channel.
    pub descriptions: Vec<String>,
    /// ANALOG:UNITS, one per channel.
    pub units: Vec<String>,
    /// ANALOG:SCALE (SCALE2 …) per channel.
    pub scales: Vec<f64>,
    /// ANALOG:OFFSET (OFFSET2 …) per channel, already read signed or unsigned per FORMAT.
    pub offsets: Vec<f64>,
    /// ANALOG:GEN_SCALE.
    pub gen_scale: f64,
    /// ANALOG:FORMAT is `UNSIGNED`: int16 samples and offsets are read as 0–65535.
    pub unsigned: bool,
}

/// Where the ROTATION group's data lives (C-Motion's 4×4 matrices): its own block after the
/// frames, `ratio` samples per 3-D frame, each sample `used` rotations of 17 floats (a 4×4
/// matrix column by column, then a reliability), always stored as floats.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotationInfo {
    /// ROTATION:DATA_START, the first block of the rotation data.
    pub data_start_block: u32,
    /// Absolute offset of that block.
    pub data_offset: usize,
    /// ROTATION:USED, the number of rotations.
    pub used: usize,
    /// ROTATION:RATE in Hz (0 when missing).
    pub rate: f64,
    /// Rotation samples per 3-D frame: ROTATION:RATIO, or RATE / POINT:RATE.
    pub ratio: usize,
}

impl RotationInfo {
    /// Bytes of rotation data per 3-D frame.
    pub fn frame_size(&self) -> usize {
        self.ratio * self.used * 17 * 4
    }
}
