//! [`C3dFile`]: a parsed, borrowed view of a whole C3D file.

use crate::encoding::{Processor, Storage};
use crate::error::{Malformed, ReadError, Warning, WarningCode, Warnings};
use crate::limits::Limits;
use crate::read::events::{self, Event};
use crate::read::frames::{Decoder, Frame, Frames};
use crate::read::header::Header;
use crate::read::layout::{AnalogInfo, Layout, PointInfo, RotationInfo};
use crate::read::params::{self, Parameters};
use crate::spec;

/// A C3D file parsed from bytes it borrows.
///
/// Parsing reads the header and the parameter section and works out the data layout, checked
/// against the file's length; the data section is neither copied nor decoded until a frame is
/// asked for.
#[derive(Clone, Debug)]
pub struct C3dFile<'a> {
    data: &'a [u8],
    header: Header,
    parameters: Parameters<'a>,
    layout: Layout,
    points: PointInfo,
    analog: AnalogInfo,
    events: Vec<Event>,
    rotation: Option<RotationInfo>,
    decoder: Decoder,
    warnings: Vec<Warning>,
}

impl<'a> C3dFile<'a> {
    /// Parses a whole file held in memory, with the default [`Limits`].
    ///
    /// # Errors
    /// A [`ReadError`] naming the byte offset and what was expected, when the header or
    /// parameter section is unreadable or the layout cannot fit the file.
    pub fn parse(data: &'a [u8]) -> Result<C3dFile<'a>, ReadError> {
        C3dFile::parse_with(data, &Limits::default())
    }

    /// Parses with explicit limits.
    ///
    /// # Errors
    /// As [`C3dFile::parse`], and [`ReadError::LimitExceeded`] when a size passes `limits`.
    pub fn parse_with(data: &'a [u8], limits: &Limits) -> Result<C3dFile<'a>, ReadError> {
        let mut collected = Warnings::new();
        let warnings = &mut collected;
        let (block, param_block) = header_block(data)?;
        let parameters = read_parameters(data, block, param_block, limits, warnings)?;
        let processor = parameters.processor;
        let header = Header::decode(block, processor);
        let start = data_start(&header, &parameters, param_block, warnings)?;
        let parameters = bound_by_data(parameters, start.offset, warnings);
        let params = &parameters;
        let (scale, storage) = scale_and_storage(&header, params, warnings)?;
        let (point_count, point_rate) = point_layout(&header, params, limits, warnings)?;
        let shape = analog_layout(&header, params, point_rate, limits, warnings)?;
        let frame_words = point_count * 4 + shape.words;
        let section = data_section(
            data,
            params,
            start,
            frame_words * storage.word_size(),
            warnings,
        )?;
        let (first_frame, claimed) = frame_range(&header, params, warnings);
        let frame_count = frame_count(claimed, &section, limits, warnings)?;
        let frames = (first_frame, claimed, frame_count);
        let layout = layout(processor, storage, start, &section, frames);
        let points = point_info(params, point_count, scale, point_rate, warnings);
        let analog = analog_info(params, &shape, warnings);
        let events = events::collect(
            &header,
            params,
            events::Clock::new(layout.first_frame, point_rate),
            warnings,
        );
        let rotation = rotation_info(params, point_rate);
        let decoder = Decoder::new(&layout, &points, &analog);
        check_point_words(data, &layout, point_count, warnings);
        Ok(C3dFile {
            data,
            header,
            parameters,
            layout,
            points,
            analog,
            events,
            rotation,
            decoder,
            warnings: collected.into_vec(),
        })
    }

    /// The bytes the file was parsed from.
    pub fn bytes(&self) -> &'a [u8] {
        self.data
    }

    /// The decoded header.
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// The parameter section.
    pub fn parameters(&self) -> &Parameters<'a> {
        &self.parameters
    }

    /// Where the frames are.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The processor encoding.
    pub fn processor(&self) -> Processor {
        self.layout.processor
    }

    /// int16 or float32 storage.
    pub fn storage(&self) -> Storage {
        self.layout.storage
    }

    /// The 3-D points' description: count, labels, scale, rate, units (the data is in each
    /// [`Frame`], or across frames in [`C3dFile::trajectory`]).
    pub fn point_info(&self) -> &PointInfo {
        &self.points
    }

    /// The analog channels' description: count, labels, scales, rate (the data is in each
    /// [`Frame`], or across frames in [`C3dFile::analog_channel`]).
    pub fn analog_info(&self) -> &AnalogInfo {
        &self.analog
    }

    /// The point rate, frames per second (POINT:RATE, or header words 11–12):
    /// [`PointInfo::rate`], the rate that [`C3dFile::clock`] counts in.
    pub fn rate(&self) -> f64 {
        self.points.rate
    }

    /// Header and EVENT-group events in time order (a stable sort: events at the same time
    /// keep the header's first, then each source's stored order).
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// The ROTATION group's data location, when the group is present.
    pub fn rotation(&self) -> Option<&RotationInfo> {
        self.rotation.as_ref()
    }

    /// Rotation `index` of sample `sample` of frame `frame` (0-based): the 4×4 matrix column by
    /// column, then the reliability; `None` when out of range or past the end of the file.
    pub fn rotation_at(&self, frame: usize, sample: usize, index: usize) -> Option<[f32; 17]> {
        let r = self.rotation.as_ref()?;
        if frame >= self.frame_count() || sample >= r.ratio || index >= r.used {
            return None;
        }
        let at = r.data_offset + frame * r.frame_size() + (sample * r.used + index) * 68;
        let b = self.data.get(at..at + 68)?;
        let mut out = [0f32; 17];
        for (o, c) in out.iter_mut().zip(b.chunks_exact(4)) {
            *o = self.layout.processor.f32([c[0], c[1], c[2], c[3]]);
        }
        Some(out)
    }

    /// Everything recoverable that was off, in the order found.
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// How this file's frame numbers map to seconds from the start of the capture (at the
    /// point rate): see [`Clock`](crate::Clock).
    pub fn clock(&self) -> events::Clock {
        events::Clock::new(self.layout.first_frame, self.points.rate)
    }

    /// The number of the first frame, as the file numbers it.
    pub fn first_frame(&self) -> i64 {
        self.layout.first_frame
    }

    /// The number of the last frame read (the first when there are none).
    pub fn last_frame(&self) -> i64 {
        let n = i64::try_from(self.layout.frame_count).unwrap_or(i64::MAX);
        self.layout
            .first_frame
            .saturating_add(n.saturating_sub(1).max(0))
    }

    /// Frames that can be read.
    pub fn frame_count(&self) -> usize {
        self.layout.frame_count
    }

    /// Frame `index` (0-based), or `None` past the end.
    pub fn frame(&self, index: usize) -> Option<Frame<'_>> {
        if index >= self.layout.frame_count {
            return None;
        }
        let start = self.layout.data_offset + index * self.layout.frame_size;
        let bytes = self
            .data
            .get(start..start + self.layout.frame_size)
            .unwrap_or(&[]);
        Some(Frame::new(bytes, index, &self.decoder))
    }

    /// Every frame in order.
    pub fn frames(&self) -> Frames<'_> {
        Frames::new(
            self.frame_data(),
            self.layout.frame_size,
            self.layout.frame_count,
            &self.decoder,
        )
    }

    /// The bytes of all frames read (the data section up to the last frame).
    pub fn frame_data(&self) -> &'a [u8] {
        let start = self.layout.data_offset;
        let len = self.layout.frame_count * self.layout.frame_size;
        self.data.get(start..start + len).unwrap_or(&[])
    }

    /// The index of a point by label: exact first, then ignoring ASCII case, then ignoring a
    /// `Subject:` prefix on either side.
    pub fn point_index(&self, label: &str) -> Option<usize> {
        find_label(&self.points.labels, label)
    }

    /// The index of an analog channel by label, matched as [`C3dFile::point_index`] does.
    pub fn analog_index(&self, label: &str) -> Option<usize> {
        find_label(&self.analog.labels, label)
    }

    /// One point's position in every frame, decoding nothing else; `None` where the point is
    /// invalid. Empty when `point` is out of range.
    pub fn trajectory(&self, point: usize) -> Vec<Option<[f32; 3]>> {
        let mut out = Vec::new();
        self.trajectory_into(point, &mut out);
        out
    }

    /// [`C3dFile::trajectory`] into a caller's buffer (cleared first).
    pub fn trajectory_into(&self, point: usize, out: &mut Vec<Option<[f32; 3]>>) {
        self.decoder.trajectories(
            self.frame_data(),
            self.layout.frame_size,
            &[point],
            std::slice::from_mut(out),
        );
    }

    /// Several points' positions in every frame, in one pass: `result[k]` is
    /// [`C3dFile::trajectory`] of `points[k]` (empty when out of range). Faster than a
    /// [`C3dFile::trajectory`] per point on files larger than the caches, because each frame is
    /// fetched from memory once for all of them.
    ///
    /// ```
    /// use c3d::{C3d, C3dFile, Processor, Storage, WriteOptions};
    ///
    /// let mut model = C3d::new(100.0);
    /// model.add_point("HAND", &[Some([1.0, 2.0, 3.0]), None]);
    /// model.add_point("POST", &[Some([0.0, 0.0, 0.0]), Some([4.0, 5.0, 6.0])]);
    /// let bytes = c3d::write::to_vec(&model, &WriteOptions::new(Processor::Intel, Storage::Float32))?;
    /// let file = C3dFile::parse(&bytes)?;
    /// let both = file.trajectories(&[0, 1, 7]);
    /// assert_eq!(both[0], [Some([1.0, 2.0, 3.0]), None]);
    /// assert_eq!(both[1], file.trajectory(1));
    /// assert!(both[2].is_empty()); // no point 7
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn trajectories(&self, points: &[usize]) -> Vec<Vec<Option<[f32; 3]>>> {
        let mut outs = vec![Vec::new(); points.len()];
        self.decoder
            .trajectories(self.frame_data(), self.layout.frame_size, points, &mut outs);
        outs
    }

    /// One analog channel across every frame and sample, scaled. Empty when out of range.
    pub fn analog_channel(&self, channel: usize) -> Vec<f64> {
        if channel >= self.analog.channels {
            return Vec::new();
        }
        let mut out = Vec::with_capacity(self.frame_count() * self.analog.samples_per_frame);
        for f in self.frames() {
            for s in 0..self.analog.samples_per_frame {
                out.push(f.analog(s, channel).unwrap_or(f64::NAN));
            }
        }
        out
    }

    /// Each frame's mean of one analog channel over its samples, scaled: the mean of the
    /// frame's finite values, NaN where none is finite (or the frame holds no samples). One
    /// value per frame, so it lines up with [`C3dFile::trajectory`]; empty when `channel` is out
    /// of range.
    pub fn analog_frame_means(&self, channel: usize) -> Vec<f64> {
        if channel >= self.analog.channels {
            return Vec::new();
        }
        let samples = self.analog.samples_per_frame;
        self.frames()
            .map(|frame| {
                let (sum, finite) = (0..samples)
                    .filter_map(|sample| frame.analog(sample, channel))
                    .filter(|value| value.is_finite())
                    .fold((0.0, 0u32), |(sum, n), value| (sum + value, n + 1));
                if finite == 0 {
                    f64::NAN
                } else {
                    sum / f64::from(finite)
                }
            })
            .collect()
    }
}

/// The 512-byte header block and the parameter section's block number (header byte 0), checked
/// for the key byte and a non-zero block.
fn header_block(data: &[u8]) -> Result<(&[u8; spec::HEADER_SIZE], u8), ReadError> {
    let block: &[u8; spec::HEADER_SIZE] = data
        .get(..spec::HEADER_SIZE)
        .and_then(|b| b.try_into().ok())
        .ok_or_else(|| {
            ReadError::at(
                data.len(),
                Malformed::UnexpectedEof {
                    what: "the 512-byte header",
                    needed: spec::HEADER_SIZE as u64,
                },
            )
        })?;
    if block[1] != spec::KEY {
        return Err(ReadError::at(1, Malformed::BadKey { found: block[1] }));
    }
    let param_block = block[0];
    if param_block == 0 {
        return Err(ReadError::at(
            0,
            Malformed::ZeroBlock {
                what: "the parameter section (header byte 0)",
            },
        ));
    }
    Ok((block, param_block))
}

/// Parses the parameter section at `param_block`, bounded by the header's data start.
fn read_parameters<'a>(
    data: &'a [u8],
    block: &[u8; spec::HEADER_SIZE],
    param_block: u8,
    limits: &Limits,
    warnings: &mut Warnings,
) -> Result<Parameters<'a>, ReadError> {
    let param_offset = (usize::from(param_block) - 1) * spec::BLOCK_SIZE;
    // The header's data start bounds the parameter list; its value is decoded properly
    // later, but either byte order gives a block past the parameters in a sound file.
    let data_start_hint = match data
        .get(param_offset + 3)
        .copied()
        .and_then(Processor::from_code)
    {
        Some(processor) => usize::from(processor.u16([block[16], block[17]])),
        None => 0,
    };
    let data_hint = (data_start_hint > usize::from(param_block))
        .then(|| (data_start_hint - 1) * spec::BLOCK_SIZE);
    params::parse(data, param_offset, data_hint, limits, warnings)
}

/// Where the data section starts.
#[derive(Clone, Copy, Debug)]
struct DataStart {
    /// The 1-based block number.
    block: u32,
    /// The byte offset.
    offset: usize,
}

/// Data section: where it starts decides which records are records at all. Header word 9,
/// else POINT:DATA_START; it must lie past the parameter section.
fn data_start(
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
fn scale_and_storage(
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
fn point_layout(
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
struct AnalogShape {
    /// Analog words per frame (header word 3).
    words: usize,
    /// Channels.
    channels: usize,
    /// Samples of each channel per frame.
    samples_per_frame: usize,
    /// Samples per second.
    rate: f64,
}

/// Analog layout: channels from ANALOG:USED (else the header), samples per frame, and the rate.
fn analog_layout(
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

/// ANALOG:RATE, checked against the point rate × samples per frame (which it is when missing).
fn analog_rate(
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
struct DataSection {
    /// Where it starts.
    offset: usize,
    /// Bytes of one frame.
    frame_size: usize,
    /// Bytes from its start to the end of the file.
    available_bytes: usize,
    /// Whole frames in those bytes.
    frames_in_data: usize,
}

/// The data section's extent: it must start inside the file; parameters running into it are
/// reported.
fn data_section(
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
fn frame_count(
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
            format!("the file claims {claimed} frames but the data section holds {frames_in_data}; reading {frames_in_data}"),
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
fn layout(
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
fn labels(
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
fn plain(parameters: &Parameters<'_>, group: &str, name: &str, n: usize) -> Vec<String> {
    let mut v = parameters
        .strings_continued(group, name)
        .unwrap_or_default();
    v.resize(n, String::new());
    v
}

/// The points' description: labels, descriptions and units.
fn point_info(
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
fn analog_info(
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
fn analog_offsets(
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
fn check_point_words(data: &[u8], layout: &Layout, point_count: usize, warnings: &mut Warnings) {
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
fn bound_by_data<'a>(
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

/// Finds a label: exact, then ASCII case-insensitive, then across a `Subject:` prefix: a bare
/// name matches a prefixed label (`LFIN` finds `Rower:LFIN`) and a prefixed name matches a bare
/// label, but two different subjects never match each other.
pub(crate) fn find_label(labels: &[String], want: &str) -> Option<usize> {
    if let Some(i) = labels.iter().position(|l| l == want) {
        return Some(i);
    }
    if let Some(i) = labels.iter().position(|l| l.eq_ignore_ascii_case(want)) {
        return Some(i);
    }
    let split = |s: &str| match s.rsplit_once(':') {
        Some((subject, name)) => (Some(subject.to_string()), name.to_string()),
        None => (None, s.to_string()),
    };
    let (want_subject, want_name) = split(want);
    labels.iter().position(|l| {
        let (subject, name) = split(l);
        name.eq_ignore_ascii_case(&want_name)
            && match (&want_subject, &subject) {
                (Some(a), Some(b)) => a.eq_ignore_ascii_case(b),
                _ => true,
            }
    })
}

/// Works out the first frame and the claimed frame count from the header, POINT:FRAMES,
/// POINT:LONG_FRAMES and TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD.
fn frame_range(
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

fn rotation_info(parameters: &Parameters<'_>, point_rate: f64) -> Option<RotationInfo> {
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

#[cfg(test)]
mod tests {
    use super::find_label;

    /// `frames` frames at 100 Hz of one point and two analog channels of three samples each,
    /// raw sample `f(frame, sample, channel)`, Intel float storage, channel 1 offset 10 and
    /// scale 0.5.
    fn analog_file(frames: usize, f: impl Fn(usize, usize, usize) -> f32) -> Vec<u8> {
        let mut m = crate::C3d::new(100.0);
        m.add_point("M", &vec![Some([0.0; 3]); frames]);
        m.analog_labels = vec!["A".into(), "B".into()];
        m.analog_descriptions = vec![String::new(); 2];
        m.analog_samples_per_frame = 3;
        m.analog_scales = vec![1.0, 0.5];
        m.analog_offsets = vec![0, 10];
        m.analog_data = (0..frames)
            .flat_map(|i| (0..3).flat_map(move |s| (0..2).map(move |c| (i, s, c))))
            .map(|(i, s, c)| f(i, s, c))
            .collect();
        crate::write::to_vec(&m, &crate::WriteOptions::default()).expect("writes")
    }

    #[test]
    fn analog_frame_means_average_each_frames_finite_samples() {
        // Channel 0: frame i holds i, i + 1, i + 2 (mean i + 1). Channel 1: raw 12, 14, NaN
        // in frame 0 (scaled (raw − 10) × 0.5: 1, 2), all NaN in frame 1, 10 + 2s in frame 2.
        let bytes = analog_file(3, |i, s, c| match (c, i, s) {
            (0, _, _) => (i + s) as f32,
            (_, 0, 2) | (_, 1, _) => f32::NAN,
            (_, 0, _) => 12.0 + 2.0 * s as f32,
            _ => 10.0 + 2.0 * s as f32,
        });
        let file = super::C3dFile::parse(&bytes).expect("parses");
        assert_eq!(file.analog_frame_means(0), [1.0, 2.0, 3.0]);
        let means = file.analog_frame_means(1);
        assert_eq!(means.len(), 3);
        assert_eq!(means[0], 1.5);
        assert!(means[1].is_nan(), "{means:?}");
        assert_eq!(means[2], 1.0);
        // One value per frame, the mean of what analog_channel gives sample by sample.
        let all = file.analog_channel(0);
        assert_eq!(all.len(), 9);
        assert_eq!(all[3..6].iter().sum::<f64>() / 3.0, 2.0);
    }

    #[test]
    fn analog_frame_means_out_of_range_or_without_samples() {
        let bytes = analog_file(2, |_, _, _| 1.0);
        let file = super::C3dFile::parse(&bytes).expect("parses");
        assert!(file.analog_frame_means(2).is_empty());
        assert!(file.analog_frame_means(usize::MAX).is_empty());
        // No frames: no means.
        let bytes = analog_file(0, |_, _, _| 1.0);
        let file = super::C3dFile::parse(&bytes).expect("parses");
        assert_eq!(file.analog_info().channels, 2);
        assert!(file.analog_frame_means(0).is_empty());
    }

    #[test]
    fn labels_match_across_a_subject_prefix_but_not_across_subjects() {
        let labels: Vec<String> = ["Rower:LFIN", "Rower:POST", "T10", "Other:T1"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(find_label(&labels, "Rower:LFIN"), Some(0));
        assert_eq!(find_label(&labels, "lfin"), Some(0));
        assert_eq!(find_label(&labels, "rower:post"), Some(1));
        assert_eq!(find_label(&labels, "Coach:LFIN"), None);
        assert_eq!(find_label(&labels, "T1"), Some(3));
        assert_eq!(find_label(&labels, "Subject:T10"), Some(2));
        assert_eq!(find_label(&labels, "Another:T1"), None);
        assert_eq!(find_label(&labels, "NOPE"), None);
    }

    #[test]
    fn frames_skip_lands_on_the_frame_that_frame_gives() {
        let mut m = crate::C3d::new(100.0);
        let t: Vec<Option<[f32; 3]>> = (0..10).map(|i| Some([i as f32, 0.0, 0.0])).collect();
        m.add_point("M", &t);
        let bytes = crate::write::to_vec(&m, &crate::WriteOptions::default()).expect("writes");
        let f = super::C3dFile::parse(&bytes).expect("parses");
        let x = |fr: Option<crate::Frame<'_>>| fr.and_then(|fr| fr.point(0)).map(|p| p.x);
        for k in 0..12 {
            assert_eq!(x(f.frames().nth(k)), x(f.frame(k)), "frame {k}");
            assert_eq!(f.frames().skip(k).count(), 10usize.saturating_sub(k));
        }
        let mut it = f.frames();
        assert_eq!(x(it.nth(3)), Some(3.0));
        assert_eq!(x(it.next()), Some(4.0));
        assert_eq!(x(it.nth(usize::MAX)), None);
        assert_eq!(x(it.next()), None);
    }
}
