//! How to write: the processor encoding, the storage, and how counts of more than 65535
//! frames are recorded.

use crate::encoding::{Processor, Storage};

/// How a file of more than 65535 frames records its frame count (the header cannot).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LongFrames {
    /// The C3D.org compatibility advice: header last frame 65535, POINT:FRAMES 65535,
    /// POINT:LONG_FRAMES (float) and TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD, so that
    /// every reader gets the right count.
    #[default]
    Compatible,
    /// Only the TRIAL fields (Vicon's way).
    TrialOnly,
    /// Only POINT:LONG_FRAMES (C-Motion's way).
    LongFramesOnly,
    /// Only POINT:FRAMES stored as a float.
    FloatFrames,
}

/// How to write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WriteOptions {
    /// The processor encoding.
    pub processor: Processor,
    /// int16 or float32 samples.
    pub storage: Storage,
    /// The encoding of frame counts beyond 65535.
    pub long_frames: LongFrames,
}

impl Default for WriteOptions {
    fn default() -> Self {
        WriteOptions {
            processor: Processor::Intel,
            storage: Storage::Float32,
            long_frames: LongFrames::Compatible,
        }
    }
}

impl WriteOptions {
    /// Options for a processor and storage, with compatible long-frame counts.
    pub fn new(processor: Processor, storage: Storage) -> WriteOptions {
        WriteOptions {
            processor,
            storage,
            long_frames: LongFrames::Compatible,
        }
    }
}
