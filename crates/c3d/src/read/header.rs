//! The 512-byte header block.

use crate::encoding::Processor;
use crate::spec::{self, header as off};

/// Every field of the header, decoded with the file's processor encoding.
///
/// Values are as stored; what they mean for the file as a whole (the frame count beyond 65535,
/// the data start when it disagrees with POINT:DATA_START) is decided by
/// [`C3dFile`](crate::C3dFile), which also reports disagreements as warnings.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    /// Byte 0: block number of the parameter section (1-based).
    pub parameter_block: u8,
    /// Byte 1: the key, normally 0x50.
    pub key: u8,
    /// Word 2: 3-D points per frame.
    pub point_count: u16,
    /// Word 3: analog measurements per 3-D frame (channels × samples per frame).
    pub analog_per_frame: u16,
    /// Word 4: first frame number.
    pub first_frame: u16,
    /// Word 5: last frame number (65535 when the true last frame does not fit).
    pub last_frame: u16,
    /// Word 6: maximum interpolation gap, in frames.
    pub max_interpolation_gap: u16,
    /// Words 7–8: the 3-D scale; negative means float storage.
    pub scale: f32,
    /// Word 9: first block of the data section (1-based).
    pub data_start: u16,
    /// Word 10: analog samples per 3-D frame, per channel.
    pub analog_samples_per_frame: u16,
    /// Words 11–12: 3-D frame rate in Hz.
    pub frame_rate: f32,
    /// Word 148: 12345 when a label-and-range section exists.
    pub label_range_key: u16,
    /// Word 149: first block of the label-and-range section.
    pub label_range_block: u16,
    /// Word 150: 12345 when event labels are four characters long (otherwise two).
    pub event_label_key: u16,
    /// Word 151: how many of the 18 event slots are used.
    pub event_count: u16,
    /// The 18 event slots, used or not.
    pub events: [HeaderEvent; spec::HEADER_EVENTS],
}

/// One of the header's 18 event slots.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct HeaderEvent {
    /// Time in seconds from the start of the trial.
    pub time: f32,
    /// Display flag: `true` when the event is shown (stored as 1).
    pub display: bool,
    /// The label's four bytes (two are meaningful unless word 150 is 12345).
    pub label: [u8; 4],
}

impl HeaderEvent {
    /// The label with trailing spaces and NULs trimmed, as text.
    pub fn label_lossy(&self, four_chars: bool) -> String {
        let n = if four_chars { 4 } else { 2 };
        let bytes = self.label.get(..n).unwrap_or(&self.label);
        crate::text::trim_text(bytes)
    }
}

impl Header {
    /// Decodes the header from the first 512 bytes, using `processor` for its numbers.
    pub fn decode(block: &[u8; spec::HEADER_SIZE], processor: Processor) -> Header {
        let word = |at: usize| processor.u16([block[at], block[at + 1]]);
        let float =
            |at: usize| processor.f32([block[at], block[at + 1], block[at + 2], block[at + 3]]);
        let mut events = [HeaderEvent::default(); spec::HEADER_EVENTS];
        for (i, e) in events.iter_mut().enumerate() {
            e.time = float(off::EVENT_TIMES + 4 * i);
            e.display = block[off::EVENT_FLAGS + i] == 1;
            let l = off::EVENT_LABELS + 4 * i;
            e.label = [block[l], block[l + 1], block[l + 2], block[l + 3]];
        }
        Header {
            parameter_block: block[off::PARAMETER_BLOCK],
            key: block[off::KEY],
            point_count: word(off::POINT_COUNT),
            analog_per_frame: word(off::ANALOG_PER_FRAME),
            first_frame: word(off::FIRST_FRAME),
            last_frame: word(off::LAST_FRAME),
            max_interpolation_gap: word(off::MAX_GAP),
            scale: float(off::SCALE),
            data_start: word(off::DATA_START),
            analog_samples_per_frame: word(off::ANALOG_SAMPLES_PER_FRAME),
            frame_rate: float(off::FRAME_RATE),
            label_range_key: word(off::LABEL_RANGE_KEY),
            label_range_block: word(off::LABEL_RANGE_BLOCK),
            event_label_key: word(off::EVENT_LABEL_KEY),
            event_count: word(off::EVENT_COUNT),
            events,
        }
    }

    /// Whether event labels are four characters long (word 150 = 12345).
    pub fn four_char_event_labels(&self) -> bool {
        self.event_label_key == spec::HEADER_MAGIC_12345
    }

    /// Whether a label-and-range section is present (word 148 = 12345).
    pub fn has_label_range(&self) -> bool {
        self.label_range_key == spec::HEADER_MAGIC_12345
    }

    /// The used event slots (at most 18, as word 151 says).
    pub fn used_events(&self) -> &[HeaderEvent] {
        let n = usize::from(self.event_count).min(spec::HEADER_EVENTS);
        &self.events[..n]
    }
}
