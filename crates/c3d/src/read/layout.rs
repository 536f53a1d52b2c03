//! What parsing works out about a file's data, and what decoding needs: where the frames are
//! and how big each is, what the points and analog channels are. The types come first, then
//! their derivation from the header and parameter section (data start, storage and scale,
//! point and analog layout, frame range and count, labels, rotations), which the reader
//! (`file`) calls in that order; the frame decoder (`frames`) reads by the types, so both import
//! this module and neither imports the other for it.

use crate::encoding::{Processor, Storage};
use crate::error::{Malformed, ReadError, WarningCode, Warnings};
use crate::limits::Limits;
use crate::read::header::Header;
use crate::read::params::{self, Parameters};
use crate::spec;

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

impl PointInfo {
    /// Metres per unit of [`units`](PointInfo::units), when it names a length: see
    /// [`metres_per_unit`].
    pub fn metres_per_unit(&self) -> Option<f64> {
        metres_per_unit(&self.units)
    }
}

/// Metres per unit of a POINT:UNITS value: `mm`, `cm`, `dm`, `m` and `in`, or those words
/// spelt out (metre or meter, singular or plural, any case). A spelt-out word cut short is
/// read too, down to 3 letters: writers size UNITS to 4 characters, so `"meters"` is stored as
/// `mete`. `None` for anything else (an empty unit included), so that a caller that needs a
/// length says so rather than guessing a scale for every coordinate.
///
/// ```
/// assert_eq!(c3d::metres_per_unit("mm"), Some(0.001));
/// assert_eq!(c3d::metres_per_unit("mete"), Some(1.0));
/// assert_eq!(c3d::metres_per_unit("deg"), None);
/// ```
pub fn metres_per_unit(units: &str) -> Option<f64> {
    const WORDS: [(&str, f64); 9] = [
        ("millimetres", 1e-3),
        ("millimeters", 1e-3),
        ("centimetres", 1e-2),
        ("centimeters", 1e-2),
        ("decimetres", 1e-1),
        ("decimeters", 1e-1),
        ("metres", 1.0),
        ("meters", 1.0),
        ("inches", 0.0254),
    ];
    let unit = units.trim().to_ascii_lowercase();
    match unit.as_str() {
        "mm" => return Some(1e-3),
        "cm" => return Some(1e-2),
        "dm" => return Some(1e-1),
        "m" => return Some(1.0),
        "in" | "inch" => return Some(0.0254),
        _ => {}
    }
    let cut_short = |word: &str| unit.len() >= 3 && word.starts_with(unit.as_str());
    WORDS.iter().find(|(w, _)| cut_short(w)).map(|&(_, m)| m)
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

/// Where the data section starts.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DataStart {
    /// The 1-based block number.
    pub(crate) block: u32,
    /// The byte offset.
    pub(crate) offset: usize,
}

/// Data section: where it starts decides which records are records at all. Header word 9,
/// else POINT:DATA_START; it must lie past the parameter section.
pub(crate) fn data_start(
    header: &Header,
    parameters: &Parameters<'_>,
    param_block: u8,
    warnings: &mut Warnings,
) -> Result<DataStart, ReadError> {
    let header_start = u32::from(header.data_start);
    let param_start = parameters
        .get("POINT", "DATA_START")
        .and_then(|q| q.first_count());
    let data_start_block = if header_start > 0 {
        if let Some(ps) = param_start {
            if ps != header_start && ps != 0 {
                warnings.push(WarningCode::DataStart,
                    format!("POINT:DATA_START is {ps} but header word 9 says {header_start}; using the header"),
                    Some(spec::header::DATA_START),
                );
            }
        }
        header_start
    } else if let Some(ps) = param_start.filter(|&s| s > 0) {
        warnings.push(
            WarningCode::DataStart,
            format!("header word 9 is 0; using POINT:DATA_START = {ps}"),
            Some(spec::header::DATA_START),
        );
        ps
    } else {
        return Err(ReadError::at(
            spec::header::DATA_START,
            Malformed::ZeroBlock {
                what: "the data section (header word 9 and POINT:DATA_START)",
            },
        ));
    };
    if data_start_block <= u32::from(param_block) {
        return Err(ReadError::at(
            spec::header::DATA_START,
            Malformed::DataStartOverlaps {
                block: data_start_block,
                parameters: u32::from(param_block),
            },
        ));
    }
    Ok(DataStart {
        block: data_start_block,
        offset: (data_start_block as usize - 1) * spec::BLOCK_SIZE,
    })
}

/// Scale and storage: the sign of POINT:SCALE (the header copy when it is missing).
pub(crate) fn scale_and_storage(
    header: &Header,
    parameters: &Parameters<'_>,
    warnings: &mut Warnings,
) -> Result<(f32, Storage), ReadError> {
    let param_scale = parameters
        .get("POINT", "SCALE")
        .and_then(|q| q.first_number());
    let scale = match param_scale {
        Some(s) => {
            let s = s as f32;
            if s != header.scale && header.scale.is_finite() {
                warnings.push(
                    WarningCode::HeaderMismatch,
                    format!(
                        "POINT:SCALE is {s} but the header says {}; using POINT:SCALE",
                        header.scale
                    ),
                    Some(spec::header::SCALE),
                );
            }
            s
        }
        None => header.scale,
    };
    if !scale.is_finite() {
        return Err(ReadError::at(
            spec::header::SCALE,
            Malformed::BadScale { value: scale },
        ));
    }
    let storage = if scale < 0.0 {
        Storage::Float32
    } else {
        Storage::Int16
    };
    Ok((scale, storage))
}

/// Points: the count per frame (the header's, checked against the limit and POINT:USED) and
/// the frame rate (POINT:RATE, else the header's).
pub(crate) fn point_layout(
    header: &Header,
    parameters: &Parameters<'_>,
    limits: &Limits,
    warnings: &mut Warnings,
) -> Result<(usize, f64), ReadError> {
    let point_count = usize::from(header.point_count);
    if point_count > limits.max_points {
        return Err(ReadError::LimitExceeded {
            what: "3-D points per frame",
            requested: point_count as u64,
            limit: limits.max_points as u64,
        });
    }
    if let Some(used) = parameters
        .get("POINT", "USED")
        .and_then(|q| q.first_count())
    {
        if used as usize != point_count {
            warnings.push(WarningCode::HeaderMismatch,
                format!("POINT:USED is {used} but the header says {point_count} points; the header sets the data layout"),
                Some(spec::header::POINT_COUNT),
            );
        }
    }
    let point_rate = match parameters
        .get("POINT", "RATE")
        .and_then(|q| q.first_number())
    {
        Some(r) if r.is_finite() && r > 0.0 => r,
        _ => f64::from(header.frame_rate),
    };
    Ok((point_count, point_rate))
}

/// The analog data's shape in a frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AnalogShape {
    /// Analog words per frame (header word 3).
    pub(crate) words: usize,
    /// Channels.
    pub(crate) channels: usize,
    /// Samples of each channel per frame.
    pub(crate) samples_per_frame: usize,
    /// Samples per second.
    pub(crate) rate: f64,
}

/// Analog layout: channels from ANALOG:USED (else the header), samples per frame, and the rate.
pub(crate) fn analog_layout(
    header: &Header,
    parameters: &Parameters<'_>,
    point_rate: f64,
    limits: &Limits,
    warnings: &mut Warnings,
) -> Result<AnalogShape, ReadError> {
    let analog_words = usize::from(header.analog_per_frame);
    let used_param = parameters
        .get("ANALOG", "USED")
        .and_then(|q| q.first_count());
    let (channels, samples_per_frame) = match used_param {
        Some(used) if used > 0 => {
            let used = used as usize;
            if analog_words % used != 0 {
                return Err(ReadError::at(
                    spec::header::ANALOG_PER_FRAME,
                    Malformed::AnalogNotMultiple {
                        words: analog_words as u32,
                        used: used as u32,
                    },
                ));
            }
            (used, analog_words / used)
        }
        // No analog data: keep the header's samples per frame, which sets the analog
        // rate when ANALOG:RATE is missing.
        _ if analog_words == 0 => (0, usize::from(header.analog_samples_per_frame)),
        _ => {
            let spf = usize::from(header.analog_samples_per_frame).max(1);
            let ch = analog_words / spf;
            warnings.push(WarningCode::Analog,
                format!("ANALOG:USED is missing or 0 but the header has {analog_words} analog words per frame; reading {ch} channels"),
                Some(spec::header::ANALOG_PER_FRAME),
            );
            (ch, analog_words.checked_div(ch).unwrap_or(0))
        }
    };
    if channels > limits.max_analog_channels {
        return Err(ReadError::LimitExceeded {
            what: "analog channels",
            requested: channels as u64,
            limit: limits.max_analog_channels as u64,
        });
    }
    if channels > 0
        && header.analog_samples_per_frame != 0
        && usize::from(header.analog_samples_per_frame) != samples_per_frame
    {
        warnings.push(WarningCode::HeaderMismatch,
            format!(
                "header word 10 says {} analog samples per frame, words per frame / ANALOG:USED gives {samples_per_frame}",
                header.analog_samples_per_frame
            ),
            Some(spec::header::ANALOG_SAMPLES_PER_FRAME),
        );
    }
    let rate = analog_rate(
        parameters,
        point_rate,
        channels,
        samples_per_frame,
        warnings,
    );
    Ok(AnalogShape {
        words: analog_words,
        channels,
        samples_per_frame,
        rate,
    })
}

/// What a file's data section offers the word-10 rule: its bytes from the data start, the
/// 3-D words per frame, the storage, and the frames the file claims.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DataExtent {
    /// Bytes from the data start to the end of the file.
    pub(crate) available_bytes: usize,
    /// 3-D point words per frame (4 per point).
    pub(crate) point_words: usize,
    /// int16 or float32.
    pub(crate) storage: Storage,
    /// Frames the header and parameters claim.
    pub(crate) claimed: usize,
}

/// The analog layout of header word 10, when header word 3 gets it wrong: word 3 is not
/// ANALOG:USED × word 10, ANALOG:RATE / POINT:RATE is word 10 (to 1e-6), and the data section
/// holds exactly the claimed frames at word 10 samples per frame (as a MotionMonitor file
/// does, with word 3 = USED = 16, word 10 = 7, 980 / 140 Hz). With a `header-mismatch`
/// warning; `None` when the rule does not hold, and word 3 decides.
pub(crate) fn word10_layout(
    header: &Header,
    parameters: &Parameters<'_>,
    point_rate: f64,
    extent: DataExtent,
    limits: &Limits,
    warnings: &mut Warnings,
) -> Option<AnalogShape> {
    let used = parameters.get("ANALOG", "USED")?.first_count()? as usize;
    let spf = usize::from(header.analog_samples_per_frame);
    let words = used.checked_mul(spf)?;
    let rate = parameters.get("ANALOG", "RATE")?.first_number()?;
    let ratio_holds = point_rate > 0.0 && (rate / point_rate - spf as f64).abs() <= 1e-6;
    if used == 0 || spf == 0 || words == usize::from(header.analog_per_frame) || !ratio_holds {
        return None;
    }
    if used > limits.max_analog_channels || extent.claimed == 0 {
        return None;
    }
    let frame_bytes = (extent.point_words + words) * extent.storage.word_size();
    if extent.available_bytes / frame_bytes != extent.claimed {
        return None;
    }
    warnings.push(
        WarningCode::HeaderMismatch,
        format!(
            "header word 3 says {} analog words per frame, but ANALOG:USED {used} × header word 10's {spf} samples per frame is {words}, which the rates ({rate} / {point_rate} Hz) and the data section's {} frames agree with; reading {spf} samples per frame",
            header.analog_per_frame, extent.claimed
        ),
        Some(spec::header::ANALOG_PER_FRAME),
    );
    Some(AnalogShape {
        words,
        channels: used,
        samples_per_frame: spf,
        rate,
    })
}

/// ANALOG:RATE, checked against the point rate × samples per frame (which it is when missing).
pub(crate) fn analog_rate(
    parameters: &Parameters<'_>,
    point_rate: f64,
    channels: usize,
    samples_per_frame: usize,
    warnings: &mut Warnings,
) -> f64 {
    match parameters
        .get("ANALOG", "RATE")
        .and_then(|q| q.first_number())
    {
        Some(r) if r.is_finite() && r > 0.0 => {
            let expect = point_rate * samples_per_frame as f64;
            if channels > 0 && (r - expect).abs() > 1e-3 * expect.max(1.0) {
                warnings.push(
                    WarningCode::Analog,
                    format!(
                        "ANALOG:RATE is {r} Hz but point rate × samples per frame is {expect} Hz"
                    ),
                    None,
                );
            }
            r
        }
        _ => point_rate * samples_per_frame as f64,
    }
}

/// How many frames the data section holds.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DataSection {
    /// Where it starts.
    pub(crate) offset: usize,
    /// Bytes of one frame.
    pub(crate) frame_size: usize,
    /// Bytes from its start to the end of the file.
    pub(crate) available_bytes: usize,
    /// Whole frames in those bytes.
    pub(crate) frames_in_data: usize,
}

/// The data section's extent: it must start inside the file; parameters running into it are
/// reported.
pub(crate) fn data_section(
    data: &[u8],
    parameters: &Parameters<'_>,
    start: DataStart,
    frame_size: usize,
    warnings: &mut Warnings,
) -> Result<DataSection, ReadError> {
    let data_offset = start.offset;
    if parameters.end > data_offset {
        warnings.push(
            WarningCode::ParameterCorrupt,
            format!(
                "the parameter records run {} bytes into the data section",
                parameters.end - data_offset
            ),
            Some(data_offset),
        );
    }
    let available_bytes = data.len().saturating_sub(data_offset);
    if data_offset > data.len() {
        return Err(ReadError::at(
            spec::header::DATA_START,
            Malformed::DataStartPastEnd { block: start.block },
        ));
    }
    Ok(DataSection {
        offset: data_offset,
        frame_size,
        available_bytes,
        frames_in_data: available_bytes.checked_div(frame_size).unwrap_or(0),
    })
}

/// Frame count: the claimed count, cut to the whole frames the data section holds (to the limit
/// for frames that hold nothing); none at all of a claimed non-empty count is an error.
pub(crate) fn frame_count(
    claimed: usize,
    section: &DataSection,
    limits: &Limits,
    warnings: &mut Warnings,
) -> Result<usize, ReadError> {
    let (frame_size, frames_in_data) = (section.frame_size, section.frames_in_data);
    if claimed > 0 && frame_size > 0 && frames_in_data == 0 {
        return Err(ReadError::at(
            section.offset,
            Malformed::NoFrames {
                claimed: claimed as u64,
                frame_size: frame_size as u64,
                available: section.available_bytes as u64,
            },
        ));
    }
    let count = if frame_size == 0 {
        // No points and no analog: frames hold nothing, so all claimed frames are there,
        // up to a limit, since no data bounds their count.
        if claimed > limits.max_empty_frames {
            warnings.push(WarningCode::FrameCount,
                format!("the file claims {claimed} frames, which hold no data (no points, no analog channels); reading {}", limits.max_empty_frames),
                Some(section.offset),
            );
        }
        claimed.min(limits.max_empty_frames)
    } else if claimed > frames_in_data {
        warnings.push(WarningCode::FrameCount,
            format!("the file is truncated: it claims {claimed} frames but the data section holds {frames_in_data}; reading {frames_in_data}"),
            Some(section.offset),
        );
        frames_in_data
    } else {
        if frames_in_data > claimed {
            let extra_bytes = section.available_bytes - claimed * frame_size;
            // Padding to the next block is normal; more than that is worth saying.
            if extra_bytes >= spec::BLOCK_SIZE.max(frame_size) {
                warnings.push(WarningCode::FrameCount,
                    format!("the data section holds {frames_in_data} whole frames, {} more than the {claimed} claimed; reading {claimed}", frames_in_data - claimed),
                    None,
                );
            }
        }
        claimed
    };
    Ok(count)
}

/// The layout: encoding, where the data starts, the frame size, and `frames` = (first frame,
/// claimed count, count read).
pub(crate) fn layout(
    processor: Processor,
    storage: Storage,
    start: DataStart,
    section: &DataSection,
    frames: (u32, usize, usize),
) -> Layout {
    let (first_frame, claimed_frame_count, frame_count) = frames;
    Layout {
        processor,
        storage,
        data_start_block: start.block,
        data_offset: start.offset,
        frame_size: section.frame_size,
        first_frame: i64::from(first_frame),
        frame_count,
        claimed_frame_count,
        frames_in_data: section.frames_in_data,
    }
}

/// Labels: `group:name` (with its continuations) for `n` items, numbered past its end.
pub(crate) fn labels(
    parameters: &Parameters<'_>,
    group: &str,
    name: &str,
    n: usize,
    what: &str,
    warnings: &mut Warnings,
) -> Vec<String> {
    let mut v = parameters
        .strings_continued(group, name)
        .unwrap_or_default();
    if v.len() < n {
        if n > 0 {
            warnings.push(
                WarningCode::MissingLabels,
                format!(
                    "{group}:{name} has {} entries for {n} {what}; the rest are numbered",
                    v.len()
                ),
                None,
            );
        }
        let start = v.len();
        let prefix = if group == "POINT" {
            "uname*"
        } else {
            "channel"
        };
        v.extend((start..n).map(|i| format!("{prefix}{}", i + 1)));
    }
    v.truncate(n);
    v
}

/// `group:name` (with its continuations) for `n` items, empty past its end.
pub(crate) fn plain(parameters: &Parameters<'_>, group: &str, name: &str, n: usize) -> Vec<String> {
    let mut v = parameters
        .strings_continued(group, name)
        .unwrap_or_default();
    v.resize(n, String::new());
    v
}

/// The points' description: labels, descriptions and units.
pub(crate) fn point_info(
    parameters: &Parameters<'_>,
    count: usize,
    scale: f32,
    rate: f64,
    warnings: &mut Warnings,
) -> PointInfo {
    PointInfo {
        count,
        scale,
        rate,
        labels: labels(parameters, "POINT", "LABELS", count, "points", warnings),
        descriptions: plain(parameters, "POINT", "DESCRIPTIONS", count),
        units: parameters
            .get("POINT", "UNITS")
            .and_then(|q| q.string())
            .unwrap_or_default(),
    }
}

/// The analog channels' description: format, scales, offsets, general scale and labels.
pub(crate) fn analog_info(
    parameters: &Parameters<'_>,
    shape: &AnalogShape,
    warnings: &mut Warnings,
) -> AnalogInfo {
    let channels = shape.channels;
    let unsigned = parameters
        .get("ANALOG", "FORMAT")
        .and_then(|q| q.string())
        .is_some_and(|f| f.trim().eq_ignore_ascii_case("UNSIGNED"));
    let mut scales = parameters
        .numbers_continued("ANALOG", "SCALE")
        .unwrap_or_default();
    if channels > 0 && scales.len() < channels {
        warnings.push(
            WarningCode::MissingLabels,
            format!(
                "ANALOG:SCALE has {} entries for {channels} channels; the rest are 1",
                scales.len()
            ),
            None,
        );
    }
    scales.resize(channels, 1.0);
    let offsets = analog_offsets(parameters, channels, unsigned, warnings);
    let gen_scale = match parameters
        .get("ANALOG", "GEN_SCALE")
        .and_then(|q| q.first_number())
    {
        Some(g) if g != 0.0 && g.is_finite() => g,
        Some(g) => {
            warnings.push(
                WarningCode::Analog,
                format!("ANALOG:GEN_SCALE is {g}; using 1"),
                None,
            );
            1.0
        }
        None => 1.0,
    };
    let analog = AnalogInfo {
        channels,
        samples_per_frame: shape.samples_per_frame,
        rate: shape.rate,
        labels: labels(
            parameters, "ANALOG", "LABELS", channels, "channels", warnings,
        ),
        descriptions: plain(parameters, "ANALOG", "DESCRIPTIONS", channels),
        units: plain(parameters, "ANALOG", "UNITS", channels),
        scales,
        offsets,
        gen_scale,
        unsigned,
    };
    if !unsigned
        && parameters.get("ANALOG", "FORMAT").is_none()
        && analog.offsets.iter().any(|&o| o < 0.0)
    {
        warnings.push(WarningCode::Analog,
            "ANALOG:FORMAT is missing and ANALOG:OFFSET holds negative values: read as SIGNED, as the specification says; if the converter was unsigned, the file needs ANALOG:FORMAT = UNSIGNED",
            None,
        );
    }
    analog
}

/// ANALOG:OFFSET with its continuations (`OFFSET2` …), read unsigned for an unsigned
/// converter, 0 past its end.
pub(crate) fn analog_offsets(
    parameters: &Parameters<'_>,
    channels: usize,
    unsigned: bool,
    warnings: &mut Warnings,
) -> Vec<f64> {
    let offsets_param = parameters.get("ANALOG", "OFFSET");
    if offsets_param.is_some_and(|q| q.data_type == params::DataType::Float) {
        warnings.push(
            WarningCode::ParameterType,
            "ANALOG:OFFSET is stored as float, not int16; using its values",
            offsets_param.map(|q| q.span.start),
        );
    }
    let mut offsets: Vec<f64> = Vec::new();
    if let Some(first) = offsets_param {
        let mut all = vec![first];
        for n in 2.. {
            match parameters.get("ANALOG", &format!("OFFSET{n}")) {
                Some(q) => all.push(q),
                None => break,
            }
        }
        for q in all {
            match (q.data_type, unsigned) {
                (params::DataType::Int16, true) => {
                    offsets.extend(q.u16s().unwrap_or_default().into_iter().map(f64::from))
                }
                _ => offsets.extend(q.numbers().unwrap_or_default()),
            }
        }
    }
    if channels > 0 && offsets.len() < channels {
        warnings.push(
            WarningCode::MissingLabels,
            format!(
                "ANALOG:OFFSET has {} entries for {channels} channels; the rest are 0",
                offsets.len()
            ),
            None,
        );
    }
    offsets.resize(channels, 0.0);
    offsets
}

/// Float storage: warns when points of the first frame store their fourth word as a 16-bit
/// integer rather than a float (the decoder reads them as such).
pub(crate) fn check_point_words(
    data: &[u8],
    layout: &Layout,
    point_count: usize,
    warnings: &mut Warnings,
) {
    if layout.storage != Storage::Float32 || layout.frame_count == 0 || point_count == 0 {
        return;
    }
    let data_offset = layout.data_offset;
    let first = data
        .get(data_offset..data_offset + point_count * 16)
        .unwrap_or(&[]);
    let odd = first
        .chunks_exact(16)
        .filter(|b| {
            let v = layout.processor.f32([b[12], b[13], b[14], b[15]]);
            v.is_finite() && !(-32768.0..=65535.0).contains(&v)
        })
        .count();
    if odd > 0 {
        warnings.push(WarningCode::PointWord,
            format!("{odd} point(s) of the first frame store their fourth word as a 16-bit integer, not as a float; read as such"),
            Some(data_offset),
        );
    }
}

/// Cuts the parameter list at the data section once its start is known (when header word 9 is
/// zero it is known only from POINT:DATA_START): records starting inside it are frame bytes,
/// not records, and a record's span ends there at the latest (its fields may run on, which
/// [`Span::overlaps_next`](crate::read::params::Span::overlaps_next) then says).
pub(crate) fn bound_by_data<'a>(
    mut parameters: Parameters<'a>,
    data_offset: usize,
    warnings: &mut Warnings,
) -> Parameters<'a> {
    if data_offset <= parameters.offset {
        return parameters;
    }
    let before = parameters.records.len();
    parameters.records.retain(|r| r.span().start < data_offset);
    if parameters.records.len() < before {
        warnings.push(
            WarningCode::ParameterCorrupt,
            format!(
                "{} parameter record(s) lie inside the data section and were dropped",
                before - parameters.records.len()
            ),
            Some(data_offset),
        );
    }
    for r in &mut parameters.records {
        let span = match r {
            params::Record::Group(g) => &mut g.span,
            params::Record::Parameter(q) => &mut q.span,
        };
        span.end = span.end.min(data_offset);
    }
    parameters.end = parameters.end.min(data_offset).max(parameters.offset + 4);
    parameters
}

/// Works out the first frame and the claimed frame count from the header, POINT:FRAMES,
/// POINT:LONG_FRAMES and TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD.
pub(crate) fn frame_range(
    header: &Header,
    parameters: &Parameters<'_>,
    warnings: &mut Warnings,
) -> (u32, usize) {
    let first = u32::from(header.first_frame);
    let last = u32::from(header.last_frame);
    // 0..0 is ambiguous: one frame numbered 0, or none (some writers' empty range); the
    // parameters decide it below. Otherwise the range is inclusive.
    let zero_range = first == 0 && last == 0;
    let header_count = (last >= first && !zero_range).then(|| (last - first + 1) as usize);
    let frames_param = parameters
        .get("POINT", "FRAMES")
        .and_then(|q| match q.data_type {
            params::DataType::Float => q
                .first_number()
                .filter(|v| v.is_finite() && *v >= 0.0)
                .map(|v| v as usize),
            _ => q.first_count().map(|v| v as usize),
        });
    let long_frames = parameters
        .get("POINT", "LONG_FRAMES")
        .and_then(|q| q.first_number())
        .filter(|v| v.is_finite() && *v >= 0.0)
        .map(|v| v as usize);
    let trial_field = |name: &str| {
        let v = parameters.get("TRIAL", name)?.u16s()?;
        let lo = u32::from(*v.first()?);
        let hi = u32::from(v.get(1).copied().unwrap_or(0));
        Some(hi << 16 | lo)
    };
    let trial = match (
        trial_field("ACTUAL_START_FIELD"),
        trial_field("ACTUAL_END_FIELD"),
    ) {
        (Some(s), Some(e)) if e >= s && s > 0 => Some((s, (e - s + 1) as usize)),
        _ => None,
    };
    let capped = last == 0xFFFF
        || frames_param.is_some_and(|f| f >= 0xFFFF)
        || long_frames.is_some_and(|f| f > 0xFFFF)
        || trial.is_some_and(|(_, n)| n > 0xFFFF);
    if capped {
        // Beyond 65535 frames the header cannot count: TRIAL (two words of one 32-bit value),
        // then LONG_FRAMES, then a float POINT:FRAMES carry the true count.
        if let Some((s, n)) = trial {
            return (s, n);
        }
        if let Some(n) = long_frames {
            return (first, n);
        }
        if let Some(n) = frames_param.filter(|&n| n != 0xFFFF) {
            return (first, n);
        }
    }
    match (header_count, frames_param) {
        (Some(h), Some(f)) if h != f => {
            warnings.push(WarningCode::HeaderMismatch,
                format!("POINT:FRAMES is {f} but the header's frame range {first}..{last} holds {h}; using the header"),
                Some(spec::header::LAST_FRAME),
            );
            (first, h)
        }
        (Some(h), _) => (first, h),
        (None, Some(0)) => (first, 0),
        (None, Some(f)) if zero_range => (first, f),
        (None, Some(f)) => {
            warnings.push(
                WarningCode::HeaderMismatch,
                format!(
                    "the header's frame range {first}..{last} is empty; using POINT:FRAMES = {f}"
                ),
                Some(spec::header::LAST_FRAME),
            );
            (first, f)
        }
        (None, None) => (first, 0),
    }
}

pub(crate) fn rotation_info(parameters: &Parameters<'_>, point_rate: f64) -> Option<RotationInfo> {
    parameters.group("ROTATION")?;
    let block = parameters.get("ROTATION", "DATA_START")?.first_count()?;
    let rate = parameters
        .get("ROTATION", "RATE")
        .and_then(|q| q.first_number())
        .unwrap_or(0.0);
    let ratio = parameters
        .get("ROTATION", "RATIO")
        .and_then(|q| q.first_count())
        .map(|r| r as usize)
        .or_else(|| (rate > 0.0 && point_rate > 0.0).then(|| (rate / point_rate).round() as usize))
        .unwrap_or(1);
    Some(RotationInfo {
        data_start_block: block,
        data_offset: (block as usize).saturating_sub(1) * spec::BLOCK_SIZE,
        used: parameters
            .get("ROTATION", "USED")
            .and_then(|q| q.first_count())
            .unwrap_or(0) as usize,
        rate,
        ratio: ratio.max(1),
    })
}
