//! Constants of the C3D file format, as the C3D User Guide (c3d.org) defines them.
//!
//! Word numbers in the docs are the User Guide's 1-based 16-bit header words; byte offsets are
//! 0-based from the start of the file.

/// Every section of a C3D file starts on a 512-byte block; block numbers count from 1.
pub const BLOCK_SIZE: usize = 512;

/// The header occupies the first block.
pub const HEADER_SIZE: usize = BLOCK_SIZE;

/// Header byte 1 (and, by convention, byte 1 of the parameter section): the C3D key.
pub const KEY: u8 = 0x50;

/// The parameter section's byte 3 is `PROCESSOR_BASE + n`: 1 Intel, 2 DEC, 3 MIPS.
pub const PROCESSOR_BASE: u8 = 83;
/// Parameter-section byte 3 for Intel (little-endian IEEE) files.
pub const PROCESSOR_INTEL: u8 = 84;
/// Parameter-section byte 3 for DEC (VAX F-float, little-endian integers) files.
pub const PROCESSOR_DEC: u8 = 85;
/// Parameter-section byte 3 for MIPS/SGI (big-endian IEEE) files.
pub const PROCESSOR_MIPS: u8 = 86;

/// Parameter data type code: characters (one byte each).
pub const TYPE_CHAR: i8 = -1;
/// Parameter data type code: bytes.
pub const TYPE_BYTE: i8 = 1;
/// Parameter data type code: 16-bit integers.
pub const TYPE_INT16: i8 = 2;
/// Parameter data type code: 32-bit floats in the file's encoding.
pub const TYPE_FLOAT: i8 = 4;

/// The longest group or parameter name, in bytes: the record's first byte is a signed name
/// length (negative when the record is locked), so 127 at most; 0 ends the parameter list.
pub const MAX_NAME: usize = 127;

/// The longest group or parameter description, in bytes: its length is one unsigned byte.
pub const MAX_DESCRIPTION: usize = 255;

/// The largest next-record offset, a signed 16-bit number counted from the offset's own first
/// byte: so a record past its name (the offset, a parameter's type, dimensions and data, and
/// the description with its length byte) holds at most 32767 bytes.
pub const MAX_RECORD: usize = 32767;

/// The highest group number. A record's second byte is a signed group number: negative for a
/// group, the owning group's number for a parameter; 0 ends the list.
pub const MAX_GROUP_ID: u8 = 127;

/// The most 512-byte blocks a parameter section declares (its byte 2, one unsigned byte).
pub const MAX_PARAMETER_BLOCKS: usize = 255;

/// The most dimensions a parameter's dimension-count byte holds.
pub const MAX_DIMENSIONS: usize = 255;

/// The largest size of one dimension (a byte). A parameter therefore holds at most 255 entries
/// along its last dimension, which is why POINT:LABELS2 continues POINT:LABELS, and so on.
pub const MAX_DIMENSION_SIZE: usize = 255;

/// The longest string entry of a character array: its first dimension, so
/// [`MAX_DIMENSION_SIZE`] bytes.
pub const MAX_STRING_ENTRY: usize = MAX_DIMENSION_SIZE;

/// The largest count a header word holds (3-D points per frame, analog words per frame, the
/// last frame number), an unsigned 16-bit number.
pub const MAX_HEADER_COUNT: usize = 65535;

/// Header words 148 and 150 hold this value when the label-and-range section exists and when
/// event labels are four characters long.
pub const HEADER_MAGIC_12345: u16 = 12345;

/// The header holds at most 18 time events (words 153–234).
pub const HEADER_EVENTS: usize = 18;

/// Byte offsets of the header fields.
pub mod header {
    /// Byte 0: block number of the parameter section.
    pub const PARAMETER_BLOCK: usize = 0;
    /// Byte 1: the key, [`super::KEY`].
    pub const KEY: usize = 1;
    /// Word 2: number of 3-D points per frame.
    pub const POINT_COUNT: usize = 2;
    /// Word 3: analog measurements per 3-D frame (channels × samples per frame).
    pub const ANALOG_PER_FRAME: usize = 4;
    /// Word 4: first frame number.
    pub const FIRST_FRAME: usize = 6;
    /// Word 5: last frame number (capped at 65535).
    pub const LAST_FRAME: usize = 8;
    /// Word 6: maximum interpolation gap, in frames.
    pub const MAX_GAP: usize = 10;
    /// Words 7–8: POINT:SCALE as a float; negative means float storage.
    pub const SCALE: usize = 12;
    /// Word 9: first block of the 3-D and analog data.
    pub const DATA_START: usize = 16;
    /// Word 10: analog samples per 3-D frame, per channel.
    pub const ANALOG_SAMPLES_PER_FRAME: usize = 18;
    /// Words 11–12: 3-D frame rate in Hz, as a float.
    pub const FRAME_RATE: usize = 20;
    /// Words 13–147: reserved.
    pub const RESERVED_1: usize = 24;
    /// Word 148: 12345 when a label-and-range section exists.
    pub const LABEL_RANGE_KEY: usize = 294;
    /// Word 149: first block of the label-and-range section.
    pub const LABEL_RANGE_BLOCK: usize = 296;
    /// Word 150: 12345 when event labels are four characters long.
    pub const EVENT_LABEL_KEY: usize = 298;
    /// Word 151: number of header events (0–18).
    pub const EVENT_COUNT: usize = 300;
    /// Word 152: reserved.
    pub const RESERVED_2: usize = 302;
    /// Words 153–188: 18 event times in seconds, as floats.
    pub const EVENT_TIMES: usize = 304;
    /// Words 189–197: 18 event display flags, one byte each (1 = on).
    pub const EVENT_FLAGS: usize = 376;
    /// Word 198: reserved.
    pub const RESERVED_3: usize = 394;
    /// Words 199–234: 18 event labels of four characters.
    pub const EVENT_LABELS: usize = 396;
    /// Words 235–256: reserved.
    pub const RESERVED_4: usize = 468;
}
