//! [`C3dFile`]: a parsed, borrowed view of a whole C3D file.

use crate::encoding::{Processor, Storage};
use crate::error::{Malformed, ReadError, Warning, Warnings};
use crate::limits::Limits;
use crate::read::events::{self, Event};
use crate::read::frames::{Decoder, Frame, Frames};
use crate::read::header::Header;
use crate::read::layout::{
    analog_info, analog_layout, bound_by_data, check_point_words, data_section, data_start,
    frame_count, frame_range, layout, point_info, point_layout, rotation_info, scale_and_storage,
    word10_layout, AnalogInfo, DataExtent, DataStart, Layout, PointInfo, RotationInfo,
};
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
        let shape = match word10_layout(
            &header,
            params,
            point_rate,
            data_extent(data, &header, params, start, point_count, storage),
            limits,
            warnings,
        ) {
            Some(shape) => shape,
            None => analog_layout(&header, params, point_rate, limits, warnings)?,
        };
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

/// The data section's extent for the word-10 rule ([`word10_layout`]): the claimed frame
/// count is worked out here without its warnings, which the reader gives in their place later.
fn data_extent(
    data: &[u8],
    header: &Header,
    params: &Parameters<'_>,
    start: DataStart,
    point_count: usize,
    storage: Storage,
) -> DataExtent {
    let (_, claimed) = frame_range(header, params, &mut Warnings::new());
    DataExtent {
        available_bytes: data.len().saturating_sub(start.offset),
        point_words: point_count * 4,
        storage,
        claimed,
    }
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
