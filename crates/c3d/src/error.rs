//! Errors and warnings.
//!
//! The parser sees only bytes, so [`ReadError`] has no I/O variant and every malformed-input
//! error carries the byte offset where the reader found the problem. Opening a path adds the path
//! ([`OpenError`]). Warnings are values handed to the caller; the library never prints.

use std::path::PathBuf;

use crate::encoding::FloatRangeError;
use crate::spec;

/// Why a C3D file could not be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The bytes break the format at `offset`.
    #[error("{kind} at byte {offset}")]
    Malformed {
        /// Absolute byte offset in the file.
        offset: u64,
        /// What was expected there.
        kind: Malformed,
    },
    /// A size read from the file exceeds a [`Limits`](crate::Limits) bound.
    #[error("{what} needs {requested}, over the limit of {limit}")]
    LimitExceeded {
        /// What was being sized.
        what: &'static str,
        /// What the file asked for.
        requested: u64,
        /// The configured limit.
        limit: u64,
    },
}

impl ReadError {
    /// Shorthand for a [`ReadError::Malformed`].
    pub(crate) fn at(offset: usize, kind: Malformed) -> ReadError {
        ReadError::Malformed {
            offset: offset as u64,
            kind,
        }
    }

    /// The byte offset of a malformed-input error.
    pub fn offset(&self) -> Option<u64> {
        match self {
            ReadError::Malformed { offset, .. } => Some(*offset),
            ReadError::LimitExceeded { .. } => None,
        }
    }
}

/// What a malformed file broke; each message says what the reader expected.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Malformed {
    /// The file ends before a structure that must be there.
    #[error("expected {what} ({needed} bytes), but the file ends")]
    UnexpectedEof {
        /// The structure being read.
        what: &'static str,
        /// How many bytes it needs.
        needed: u64,
    },
    /// Header byte 1 is not the C3D key.
    #[error("expected the C3D key {key:#04x} in header byte 1, found {found:#04x} (not a C3D file?)", key = spec::KEY)]
    BadKey {
        /// The byte found.
        found: u8,
    },
    /// A block pointer is zero; blocks are numbered from 1.
    #[error("expected a block number of 1 or more for {what}, found 0")]
    ZeroBlock {
        /// Which pointer.
        what: &'static str,
    },
    /// Parameter-section byte 3 is not a known processor.
    #[error(
        "expected processor type {intel} (Intel), {dec} (DEC) or {mips} (MIPS), found {found}",
        intel = spec::PROCESSOR_INTEL,
        dec = spec::PROCESSOR_DEC,
        mips = spec::PROCESSOR_MIPS
    )]
    UnknownProcessor {
        /// The byte found.
        found: u8,
    },
    /// A parameter record's data type is not -1, 1, 2 or 4.
    #[error(
        "expected parameter data type {char}, {byte}, {int16} or {float}, found {found}",
        char = spec::TYPE_CHAR,
        byte = spec::TYPE_BYTE,
        int16 = spec::TYPE_INT16,
        float = spec::TYPE_FLOAT
    )]
    BadDataType {
        /// The type code found.
        found: i8,
    },
    /// A parameter record runs past the end of the file.
    #[error("parameter record {name:?} runs past the end of the file")]
    RecordTruncated {
        /// The record's name, as far as it could be read.
        name: String,
    },
    /// A record's next-record offset points backwards or at itself.
    #[error(
        "expected the next-record offset to move forward, found {next} (a loop or corrupt section)"
    )]
    OffsetNotForward {
        /// The offset found.
        next: i16,
    },
    /// The data section does not hold even one frame's worth of bytes where it should start.
    #[error("expected the data section to start inside the file (block {block})")]
    DataStartPastEnd {
        /// The DATA_START block number.
        block: u32,
    },
    /// The data section overlaps the header or parameter section.
    #[error("expected the data section (block {block}) after the parameter section (block {parameters})")]
    DataStartOverlaps {
        /// The DATA_START block number.
        block: u32,
        /// The parameter section's block number.
        parameters: u32,
    },
    /// The file claims frames but its data section cannot hold even one.
    #[error("expected {claimed} frames of {frame_size} bytes in the data section, but it holds {available} bytes")]
    NoFrames {
        /// Frames the header and parameters claim.
        claimed: u64,
        /// Bytes per frame.
        frame_size: u64,
        /// Bytes from the data start to the end of the file.
        available: u64,
    },
    /// POINT:SCALE is not a finite number.
    #[error("expected a finite POINT:SCALE, found {value}")]
    BadScale {
        /// The value found.
        value: f32,
    },
    /// The analog words per frame are not a multiple of the channel count.
    #[error("expected analog words per frame ({words}) to be a multiple of ANALOG:USED ({used})")]
    AnalogNotMultiple {
        /// Header word 3.
        words: u32,
        /// ANALOG:USED.
        used: u32,
    },
}

/// Why a C3D file at a path could not be opened or read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OpenError {
    /// The file could not be opened or mapped.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path given.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The file's bytes are not a readable C3D file.
    #[error("{}: {source}", path.display())]
    Read {
        /// The path given.
        path: PathBuf,
        /// What is wrong with the bytes.
        #[source]
        source: ReadError,
    },
}

/// A recoverable problem: the file was read, but something in it is off.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    /// What kind of problem, stable for matching.
    pub code: WarningCode,
    /// A sentence for people.
    pub message: String,
    /// Where in the file, when it is one place.
    pub offset: Option<u64>,
}

/// The warnings of one read, in the order found: the one way every reader stage records a
/// quirk, so that each is built the same way and serialised alike (`code`, `message`,
/// `offset`).
#[derive(Clone, Debug, Default)]
pub(crate) struct Warnings(Vec<Warning>);

impl Warnings {
    /// No warnings yet.
    pub(crate) fn new() -> Warnings {
        Warnings::default()
    }

    /// Records a warning: its kind, a sentence for people, and the byte offset when the
    /// problem is at one place.
    pub(crate) fn push(
        &mut self,
        code: WarningCode,
        message: impl Into<String>,
        offset: Option<usize>,
    ) {
        self.0.push(Warning {
            code,
            message: message.into(),
            offset: offset.map(|at| at as u64),
        });
    }

    /// The warnings, in the order found.
    pub(crate) fn into_vec(self) -> Vec<Warning> {
        self.0
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.offset {
            Some(o) => write!(f, "{} (at byte {o})", self.message),
            None => f.write_str(&self.message),
        }
    }
}

macro_rules! warning_codes {
    ($($(#[$doc:meta])* $name:ident => $text:literal,)*) => {
        /// The kinds of [`Warning`].
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[non_exhaustive]
        pub enum WarningCode {
            $($(#[$doc])* $name,)*
        }
        impl WarningCode {
            /// A stable kebab-case name, as used in JSON reports.
            pub fn as_str(self) -> &'static str {
                match self { $(WarningCode::$name => $text,)* }
            }
        }
    };
}

warning_codes! {
    /// Parameter-section byte 1 is not 0x50 (harmless; many writers leave it zero).
    ParameterKey => "parameter-key",
    /// Parameter records continue past the block count declared in the section's byte 2.
    ParametersPastBlockCount => "parameters-past-block-count",
    /// The parameter list ends without a terminating record, at the end of the section.
    ParametersUnterminated => "parameters-unterminated",
    /// A parameter record is damaged; the list was read up to it.
    ParameterCorrupt => "parameter-corrupt",
    /// A record's description length is missing or runs into the next record.
    DescriptionTruncated => "description-truncated",
    /// A group or parameter appears more than once.
    Duplicate => "duplicate",
    /// A parameter names a group that does not exist.
    OrphanParameter => "orphan-parameter",
    /// A parameter has an unexpected type or shape, and was interpreted leniently.
    ParameterType => "parameter-type",
    /// Header and parameters disagree on a value.
    HeaderMismatch => "header-mismatch",
    /// The frame count claimed differs from what the data section holds.
    FrameCount => "frame-count",
    /// The data section start was taken from an alternative source.
    DataStart => "data-start",
    /// Fewer labels, scales or offsets than channels or points.
    MissingLabels => "missing-labels",
    /// Analog layout problems (rates, channel counts).
    Analog => "analog",
    /// A float that is a DEC reserved operand or not finite where a number is needed.
    BadFloat => "bad-float",
    /// Point fourth words stored in a form the specification does not describe.
    PointWord => "point-word",
    /// Event information that could not be fully interpreted.
    Event => "event",
    /// A force plate whose FORCE_PLATFORM parameters cannot give forces, or a force
    /// computation's fallback (a baseline without a usable FORCE_PLATFORM:ZERO).
    ForcePlate => "force-plate",
}

/// Why a model could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WriteError {
    /// An empty group or parameter name, or one longer than [`spec::MAX_NAME`] bytes.
    #[error("name {name:?} is {len} bytes; C3D names hold at most {max}", max = spec::MAX_NAME)]
    NameTooLong {
        /// The name.
        name: String,
        /// Its length.
        len: usize,
    },
    /// A description longer than [`spec::MAX_DESCRIPTION`] bytes.
    #[error("the description of {name:?} is {len} bytes; C3D descriptions hold at most {max}", max = spec::MAX_DESCRIPTION)]
    DescriptionTooLong {
        /// The record's name.
        name: String,
        /// Its length.
        len: usize,
    },
    /// A record whose size does not fit the 16-bit next-record offset.
    #[error("parameter {name:?} needs {size} bytes; a C3D record holds at most {max}", max = spec::MAX_RECORD)]
    RecordTooLarge {
        /// The parameter's name.
        name: String,
        /// Its size.
        size: usize,
    },
    /// A value whose element count is not the product of its dimensions.
    #[error(
        "parameter {name:?}: {elements} elements for dimensions {dims:?}, which hold {expected}"
    )]
    ValueShape {
        /// The parameter's name.
        name: String,
        /// Elements in the value.
        elements: usize,
        /// Its dimensions.
        dims: Vec<u8>,
        /// Elements the dimensions hold: their product.
        expected: usize,
    },
    /// A value with more than [`spec::MAX_DIMENSIONS`] dimensions.
    #[error("parameter {name:?} has {dimensions} dimensions; C3D allows at most {max}", max = spec::MAX_DIMENSIONS)]
    TooManyDimensions {
        /// The parameter's name.
        name: String,
        /// Its dimensions.
        dimensions: usize,
    },
    /// A character value whose strings are wider than its first dimension can say,
    /// [`spec::MAX_STRING_ENTRY`] bytes (a [`crate::model::Value::string`] of 300 bytes, say).
    #[error("parameter {name:?} holds strings of {width} bytes; C3D string entries hold at most {max}", max = spec::MAX_STRING_ENTRY)]
    StringTooWide {
        /// The parameter's name.
        name: String,
        /// The strings' width in bytes.
        width: usize,
    },
    /// The parameter section needs more than [`spec::MAX_PARAMETER_BLOCKS`] blocks.
    #[error("the parameter section needs {blocks} blocks; C3D allows at most {max}", max = spec::MAX_PARAMETER_BLOCKS)]
    TooManyBlocks {
        /// Blocks needed.
        blocks: usize,
    },
    /// The model's points are not one per label per frame.
    #[error("the model is inconsistent: {points} points for {frames} frames × {labels} labels")]
    PointsShape {
        /// Points in the model.
        points: usize,
        /// Its frame count.
        frames: usize,
        /// Its point labels.
        labels: usize,
    },
    /// The model's analog samples are not `frames × samples_per_frame × channels`.
    #[error("the model is inconsistent: {samples} analog samples for {frames} frames × {samples_per_frame} samples × {channels} channels")]
    AnalogShape {
        /// Samples in the model.
        samples: usize,
        /// Its frame count.
        frames: usize,
        /// Samples per channel per frame.
        samples_per_frame: usize,
        /// Analog channels.
        channels: usize,
    },
    /// The model's analog scales or offsets are not one per channel.
    #[error("the model is inconsistent: {scales} scales and {offsets} offsets for {channels} analog channels")]
    AnalogCalibration {
        /// Scales in the model.
        scales: usize,
        /// Offsets in the model.
        offsets: usize,
        /// Analog channels.
        channels: usize,
    },
    /// More points than the header's 16-bit count holds.
    #[error("the model is inconsistent: {points} points; the header holds at most {max}", max = spec::MAX_HEADER_COUNT)]
    TooManyPoints {
        /// Points per frame.
        points: usize,
    },
    /// More analog words per frame than the header's 16-bit count holds.
    #[error("the model is inconsistent: {channels} channels × {samples_per_frame} samples exceed {max} words per frame", max = spec::MAX_HEADER_COUNT)]
    TooManyAnalogWords {
        /// Analog channels.
        channels: usize,
        /// Samples per channel per frame.
        samples_per_frame: usize,
    },
    /// A first frame number that the header and TRIAL fields cannot hold: negative, or past
    /// `u32::MAX`.
    #[error("the model is inconsistent: first frame {first} is not within 0..={max}", max = u32::MAX)]
    FirstFrame {
        /// The model's first frame.
        first: i64,
    },
    /// The parameter section changed size after it was laid out: a writer bug, reported rather
    /// than written as a truncated section.
    #[error("the model is inconsistent: the parameter section changed size after DATA_START was set ({size} bytes for {blocks} blocks)")]
    SectionResized {
        /// Bytes encoded.
        size: usize,
        /// Blocks planned.
        blocks: u8,
    },
    /// A number the target encoding cannot represent.
    #[error("{what}: {source}")]
    FloatRange {
        /// Where the number is.
        what: String,
        /// The failing value.
        #[source]
        source: FloatRangeError,
    },
    /// A valid point with a coordinate that is not a finite number.
    #[error("frame {frame}, point {point}: a valid point has a non-finite coordinate")]
    NonFinite {
        /// 0-based frame index.
        frame: usize,
        /// Point index.
        point: usize,
    },
    /// An analog sample outside the 16-bit range of int16 storage.
    #[error("frame {frame}: analog sample {value} does not fit {kind} 16-bit storage")]
    AnalogOverflow {
        /// 0-based frame index.
        frame: usize,
        /// The raw value.
        value: f32,
        /// `signed` or `unsigned`.
        kind: &'static str,
    },
    /// An edit's frame range is empty or outside the file's frames.
    #[error("frames {first}..{last} are not within the file's frames {file_first}..{file_last}")]
    FramesOutOfRange {
        /// The first frame asked for.
        first: i64,
        /// The last frame asked for.
        last: i64,
        /// The file's first frame.
        file_first: i64,
        /// The file's last frame.
        file_last: i64,
    },
    /// An edit names a point the file does not have.
    #[error("no point {index} to {action} (the file has {count})")]
    NoSuchPoint {
        /// The 0-based index asked for.
        index: usize,
        /// Points in the file.
        count: usize,
        /// `drop` or `rename`.
        action: &'static str,
    },
    /// An edit names an analog channel the file does not have.
    #[error("no analog channel {index} to {action} (the file has {count})")]
    NoSuchChannel {
        /// The 0-based index asked for.
        index: usize,
        /// Channels in the file.
        count: usize,
        /// `drop` or `rename`.
        action: &'static str,
    },
    /// A string entry (a renamed label, say) longer than a CHAR parameter's widest entry,
    /// [`spec::MAX_STRING_ENTRY`] bytes.
    #[error("a {group}:{name} entry is {len} bytes; C3D string entries hold at most {max}", max = spec::MAX_STRING_ENTRY)]
    EntryTooLong {
        /// The parameter's group.
        group: String,
        /// The parameter's name.
        name: String,
        /// The longest entry's length.
        len: usize,
    },
    /// An edit that would leave more events in the EVENT group than its one-byte dimensions
    /// hold ([`crate::edit::MAX_EVENTS`]).
    #[error("{events} events do not fit one EVENT group, which holds at most {max}", max = spec::MAX_DIMENSION_SIZE)]
    TooManyEvents {
        /// The events the group would hold.
        events: usize,
    },
    /// An event to write whose time is not a finite number.
    #[error("event {label:?} has time {time}, not a finite number of seconds")]
    EventTime {
        /// The event's label.
        label: String,
        /// Its time.
        time: f64,
    },
    /// A save refused to replace what is already at its target
    /// ([`crate::write::SaveOptions::overwrite`] not set).
    #[error("{}: already exists", path.display())]
    Exists {
        /// The target.
        path: std::path::PathBuf,
    },
    /// Making, writing, syncing or renaming the file at a target failed.
    #[error("{}: {source}", path.display())]
    Path {
        /// The target.
        path: std::path::PathBuf,
        /// What failed.
        #[source]
        source: std::io::Error,
    },
    /// Writing failed.
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_spell_the_limits_out() {
        let key = Malformed::BadKey { found: 0 };
        assert_eq!(
            key.to_string(),
            "expected the C3D key 0x50 in header byte 1, found 0x00 (not a C3D file?)"
        );
        let processor = Malformed::UnknownProcessor { found: 83 };
        assert_eq!(
            processor.to_string(),
            "expected processor type 84 (Intel), 85 (DEC) or 86 (MIPS), found 83"
        );
        let data_type = Malformed::BadDataType { found: 3 };
        assert_eq!(
            data_type.to_string(),
            "expected parameter data type -1, 1, 2 or 4, found 3"
        );
        let name = WriteError::NameTooLong {
            name: "N".into(),
            len: 128,
        };
        assert_eq!(
            name.to_string(),
            "name \"N\" is 128 bytes; C3D names hold at most 127"
        );
        let description = WriteError::DescriptionTooLong {
            name: "N".into(),
            len: 256,
        };
        assert!(description.to_string().ends_with("hold at most 255"));
        let record = WriteError::RecordTooLarge {
            name: "N".into(),
            size: 32768,
        };
        assert!(record.to_string().ends_with("holds at most 32767"));
        let blocks = WriteError::TooManyBlocks { blocks: 256 };
        assert!(blocks.to_string().ends_with("allows at most 255"));
        let points = WriteError::TooManyPoints { points: 65536 };
        assert!(points.to_string().ends_with("holds at most 65535"));
        let entry = WriteError::EntryTooLong {
            group: "POINT".into(),
            name: "LABELS".into(),
            len: 256,
        };
        assert!(entry.to_string().ends_with("hold at most 255"));
        let shape = WriteError::ValueShape {
            name: "N".into(),
            elements: 5,
            dims: vec![2, 3],
            expected: 6,
        };
        assert_eq!(
            shape.to_string(),
            "parameter \"N\": 5 elements for dimensions [2, 3], which hold 6"
        );
        let dimensions = WriteError::TooManyDimensions {
            name: "N".into(),
            dimensions: 256,
        };
        assert_eq!(
            dimensions.to_string(),
            "parameter \"N\" has 256 dimensions; C3D allows at most 255"
        );
        let wide = WriteError::StringTooWide {
            name: "N".into(),
            width: 300,
        };
        assert_eq!(
            wide.to_string(),
            "parameter \"N\" holds strings of 300 bytes; C3D string entries hold at most 255"
        );
    }

    #[test]
    fn the_collector_keeps_order_and_offsets() {
        let mut warnings = Warnings::new();
        warnings.push(WarningCode::Event, "first", None);
        warnings.push(WarningCode::ParameterKey, String::from("second"), Some(513));
        let warnings = warnings.into_vec();
        assert_eq!(warnings.len(), 2);
        assert_eq!(
            (
                warnings[0].code,
                warnings[0].message.as_str(),
                warnings[0].offset
            ),
            (WarningCode::Event, "first", None)
        );
        assert_eq!(warnings[1].offset, Some(513));
        assert_eq!(warnings[1].to_string(), "second (at byte 513)");
    }
}
