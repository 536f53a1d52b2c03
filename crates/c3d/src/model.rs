//! An owned, editable C3D file: build one from scratch, or convert a parsed one, then write it in
//! any processor encoding and storage with [`write`](crate::write).
//!
//! The model holds what the writer derives parameters from (points, analog samples, labels,
//! rates, events) as typed fields, and every parameter record of the file in file order, so
//! that groups and parameters the model does not interpret survive conversion unchanged.

use crate::read::events::EventSource;
use crate::read::file::C3dFile;
use crate::read::frames::Point;
use crate::read::params::{self, DataType};

/// A parameter's value: its type, dimensions and elements.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// Characters; `dims[0]` is the string length.
    Char {
        /// Dimensions, first varying fastest.
        dims: Vec<u8>,
        /// The bytes, `product(dims)` of them.
        data: Vec<u8>,
    },
    /// Bytes.
    Byte {
        /// Dimensions.
        dims: Vec<u8>,
        /// The elements.
        data: Vec<u8>,
    },
    /// 16-bit integers.
    Int16 {
        /// Dimensions.
        dims: Vec<u8>,
        /// The elements.
        data: Vec<i16>,
    },
    /// 32-bit floats.
    Float {
        /// Dimensions.
        dims: Vec<u8>,
        /// The elements.
        data: Vec<f32>,
    },
}

impl Value {
    /// A scalar int16.
    pub fn int16(v: i16) -> Value {
        Value::Int16 {
            dims: Vec::new(),
            data: vec![v],
        }
    }

    /// A scalar float.
    pub fn float(v: f32) -> Value {
        Value::Float {
            dims: Vec::new(),
            data: vec![v],
        }
    }

    /// A 1-D float array.
    pub fn floats(v: Vec<f32>) -> Value {
        Value::Float {
            dims: vec![dim(v.len())],
            data: v,
        }
    }

    /// A 1-D int16 array.
    pub fn int16s(v: Vec<i16>) -> Value {
        Value::Int16 {
            dims: vec![dim(v.len())],
            data: v,
        }
    }

    /// One string (1-D character array).
    pub fn string(s: &str) -> Value {
        Value::Char {
            dims: vec![dim(s.len())],
            data: s.as_bytes().to_vec(),
        }
    }

    /// Strings padded with spaces to a common width of at least `min_width`.
    pub fn strings<S: AsRef<str>>(v: &[S], min_width: usize) -> Value {
        let width = v
            .iter()
            .map(|s| s.as_ref().len())
            .max()
            .unwrap_or(0)
            .max(min_width)
            .max(1);
        let mut data = Vec::with_capacity(width * v.len());
        for s in v {
            let b = s.as_ref().as_bytes();
            let b = b.get(..width).unwrap_or(b);
            data.extend_from_slice(b);
            data.resize(data.len() + width - b.len(), b' ');
        }
        Value::Char {
            dims: vec![dim(width), dim(v.len())],
            data,
        }
    }

    /// The data type.
    pub fn data_type(&self) -> DataType {
        match self {
            Value::Char { .. } => DataType::Char,
            Value::Byte { .. } => DataType::Byte,
            Value::Int16 { .. } => DataType::Int16,
            Value::Float { .. } => DataType::Float,
        }
    }

    /// The dimensions.
    pub fn dims(&self) -> &[u8] {
        match self {
            Value::Char { dims, .. }
            | Value::Byte { dims, .. }
            | Value::Int16 { dims, .. }
            | Value::Float { dims, .. } => dims,
        }
    }

    /// The number of elements.
    pub fn len(&self) -> usize {
        match self {
            Value::Char { data, .. } | Value::Byte { data, .. } => data.len(),
            Value::Int16 { data, .. } => data.len(),
            Value::Float { data, .. } => data.len(),
        }
    }

    /// Whether there are no elements.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The first string width of a character array (`dims[0]`), 0 otherwise.
    pub fn char_width(&self) -> usize {
        match self {
            Value::Char { dims, .. } => dims.first().map_or(0, |&d| usize::from(d)),
            _ => 0,
        }
    }

    pub(crate) fn from_parameter(parameter: &params::Parameter<'_>) -> Value {
        let dims = parameter.dims.to_vec();
        match parameter.data_type {
            DataType::Char => Value::Char {
                dims,
                data: parameter.data.to_vec(),
            },
            DataType::Byte => Value::Byte {
                dims,
                data: parameter.data.to_vec(),
            },
            DataType::Int16 => Value::Int16 {
                dims,
                data: parameter.i16s().unwrap_or_default(),
            },
            DataType::Float => Value::Float {
                dims,
                data: parameter.f32s().unwrap_or_default(),
            },
        }
    }
}

/// Clamps a count to a dimension byte; the writer rejects values that do not fit.
fn dim(n: usize) -> u8 {
    u8::try_from(n).unwrap_or(u8::MAX)
}

/// One record of the parameter section, in file order.
#[derive(Clone, Debug, PartialEq)]
pub enum Record {
    /// A group.
    Group {
        /// Its number, 1–127, that parameters refer to.
        id: u8,
        /// The name.
        name: String,
        /// Locked (written with a negative name length).
        locked: bool,
        /// The description.
        description: String,
    },
    /// A parameter.
    Parameter {
        /// The number of its group.
        group_id: u8,
        /// The name.
        name: String,
        /// Locked.
        locked: bool,
        /// The description.
        description: String,
        /// The value.
        value: Value,
    },
}

/// An event of the EVENT group.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// EVENT:LABELS.
    pub label: String,
    /// EVENT:CONTEXTS.
    pub context: String,
    /// EVENT:DESCRIPTIONS.
    pub description: String,
    /// EVENT:SUBJECTS.
    pub subject: String,
    /// Seconds from the start of the capture (frame 1 is 0).
    pub time_s: f32,
}

/// One of the header's 18 event slots.
#[derive(Clone, Debug, PartialEq)]
pub struct HeaderEvent {
    /// Up to four characters.
    pub label: String,
    /// Seconds from the start of the capture.
    pub time_s: f32,
    /// Displayed.
    pub display: bool,
}

/// An owned C3D file.
#[derive(Clone, Debug, PartialEq)]
pub struct C3d {
    /// The first frame's number (header word 4; TRIAL fields past 65535).
    pub first_frame: i64,
    /// Frames in the file.
    pub frame_count: usize,
    /// POINT:RATE in Hz.
    pub point_rate: f32,
    /// The preferred |POINT:SCALE|: the int16 step, and the residual unit. For int16 output the
    /// writer keeps it unless a coordinate would overflow.
    pub point_scale: f32,
    /// Header word 6.
    pub max_interpolation_gap: u16,
    /// POINT:LABELS, one per point.
    pub point_labels: Vec<String>,
    /// POINT:DESCRIPTIONS, one per point.
    pub point_descriptions: Vec<String>,
    /// The points, frame by frame: `frame_count × point_labels.len()` (see [`C3d::point`]).
    pub point_data: Vec<Point>,
    /// ANALOG:LABELS, one per channel.
    pub analog_labels: Vec<String>,
    /// ANALOG:DESCRIPTIONS, one per channel.
    pub analog_descriptions: Vec<String>,
    /// Samples per channel per frame.
    pub analog_samples_per_frame: usize,
    /// ANALOG:SCALE per channel.
    pub analog_scales: Vec<f32>,
    /// ANALOG:OFFSET per channel (0–65535 when unsigned).
    pub analog_offsets: Vec<i32>,
    /// ANALOG:GEN_SCALE.
    pub analog_gen_scale: f32,
    /// ANALOG:FORMAT UNSIGNED.
    pub analog_unsigned: bool,
    /// Raw analog samples as stored, before offset and scale: frame, then sample, then channel.
    pub analog_data: Vec<f32>,
    /// The EVENT group's events.
    pub events: Vec<Event>,
    /// The header's event slots (up to 18); when empty, the writer fills them from `events`.
    pub header_events: Vec<HeaderEvent>,
    /// Every parameter record, in file order; those the writer derives (POINT:USED, LABELS …)
    /// are replaced on writing.
    pub records: Vec<Record>,
}

impl Default for C3d {
    fn default() -> Self {
        C3d {
            first_frame: 1,
            frame_count: 0,
            point_rate: 100.0,
            point_scale: 0.1,
            max_interpolation_gap: 0,
            point_labels: Vec::new(),
            point_descriptions: Vec::new(),
            point_data: Vec::new(),
            analog_labels: Vec::new(),
            analog_descriptions: Vec::new(),
            analog_samples_per_frame: 1,
            analog_scales: Vec::new(),
            analog_offsets: Vec::new(),
            analog_gen_scale: 1.0,
            analog_unsigned: false,
            analog_data: Vec::new(),
            events: Vec::new(),
            header_events: Vec::new(),
            records: Vec::new(),
        }
    }
}

impl C3d {
    /// An empty file at `rate` Hz.
    pub fn new(rate: f32) -> C3d {
        C3d {
            point_rate: rate,
            ..C3d::default()
        }
    }

    /// Points per frame.
    pub fn point_count(&self) -> usize {
        self.point_labels.len()
    }

    /// Analog channels.
    pub fn analog_channels(&self) -> usize {
        self.analog_labels.len()
    }

    /// Point `j` of frame `i` (0-based).
    pub fn point(&self, frame: usize, j: usize) -> Option<&Point> {
        self.point_data.get(frame * self.point_count() + j)
    }

    /// An analog sample, scaled: (raw − OFFSET) × SCALE × GEN_SCALE.
    pub fn analog_value(&self, frame: usize, sample: usize, channel: usize) -> Option<f64> {
        let ch = self.analog_channels();
        let at = (frame * self.analog_samples_per_frame + sample) * ch + channel;
        let raw = f64::from(*self.analog_data.get(at)?);
        let offset = f64::from(*self.analog_offsets.get(channel)?);
        let scale = f64::from(*self.analog_scales.get(channel)?);
        Some((raw - offset) * scale * f64::from(self.analog_gen_scale))
    }

    /// Adds a point with its trajectory (one entry per frame; `None` is invalid), setting the
    /// frame count from the first series added.
    pub fn add_point(&mut self, label: &str, trajectory: &[Option<[f32; 3]>]) {
        let old = self.point_count();
        if old == 0 && self.frame_count == 0 {
            self.frame_count = trajectory.len();
        }
        let frames = self.frame_count;
        let mut points = Vec::with_capacity(frames * (old + 1));
        for f in 0..frames {
            points.extend_from_slice(self.point_data.get(f * old..(f + 1) * old).unwrap_or(&[]));
            points.push(match trajectory.get(f).copied().flatten() {
                Some([x, y, z]) => Point {
                    x,
                    y,
                    z,
                    residual: 0.0,
                    cameras: 0,
                },
                None => Point {
                    residual: -1.0,
                    ..Point::default()
                },
            });
        }
        self.point_data = points;
        self.point_labels.push(label.to_string());
        self.point_descriptions.push(String::new());
    }

    /// The first parameter `group:name` (ASCII case ignored).
    pub fn parameter(&self, group: &str, name: &str) -> Option<&Value> {
        records::get(&self.records, group, name)
    }

    /// The number of the first group of that name.
    pub fn group_id(&self, group: &str) -> Option<u8> {
        records::group_id(&self.records, group)
    }

    /// Sets `group:name`, replacing the first such parameter or adding it after the group's
    /// last record (adding the group too when needed).
    pub fn set_parameter(&mut self, group: &str, name: &str, value: Value) {
        records::set(&mut self.records, group, name, value);
    }

    /// Removes every parameter `group:name`.
    pub fn remove_parameter(&mut self, group: &str, name: &str) {
        records::remove(&mut self.records, group, name);
    }

    /// Copies a parsed file into an owned model: every point, raw analog sample, event and
    /// parameter record.
    pub fn from_file(file: &C3dFile<'_>) -> C3d {
        let points_info = file.point_info();
        let analog_info = file.analog_info();
        let mut points = Vec::with_capacity(file.frame_count() * points_info.count);
        let mut buf = vec![Point::default(); points_info.count];
        let mut analog = Vec::with_capacity(
            file.frame_count() * analog_info.channels * analog_info.samples_per_frame,
        );
        let mut raw = vec![0f32; analog_info.channels * analog_info.samples_per_frame];
        for frame in file.frames() {
            frame.points_into(&mut buf);
            points.extend_from_slice(&buf);
            let n = frame.analog_raw_into(&mut raw);
            analog.extend_from_slice(&raw[..n]);
        }
        let records = file
            .parameters()
            .records
            .iter()
            .map(|r| match r {
                params::Record::Group(group) => Record::Group {
                    id: group.id,
                    name: group.name_lossy(),
                    locked: group.locked,
                    description: group.description_lossy(),
                },
                params::Record::Parameter(parameter) => Record::Parameter {
                    group_id: parameter.group_id,
                    name: parameter.name_lossy(),
                    locked: parameter.locked,
                    description: parameter.description_lossy(),
                    value: Value::from_parameter(parameter),
                },
            })
            .collect();
        let header = file.header();
        let four = header.four_char_event_labels();
        C3d {
            first_frame: file.first_frame(),
            frame_count: file.frame_count(),
            point_rate: points_info.rate as f32,
            point_scale: points_info.scale.abs(),
            max_interpolation_gap: header.max_interpolation_gap,
            point_labels: points_info.labels.clone(),
            point_descriptions: points_info.descriptions.clone(),
            point_data: points,
            analog_labels: analog_info.labels.clone(),
            analog_descriptions: analog_info.descriptions.clone(),
            analog_samples_per_frame: analog_info.samples_per_frame,
            analog_scales: analog_info.scales.iter().map(|&s| s as f32).collect(),
            analog_offsets: analog_info
                .offsets
                .iter()
                .map(|&o| o.round() as i32)
                .collect(),
            analog_gen_scale: analog_info.gen_scale as f32,
            analog_unsigned: analog_info.unsigned,
            analog_data: analog,
            // As stored (the file's `events()` are in time order): the model is the file's
            // contents, and a rewrite keeps the EVENT group's order.
            events: crate::read::events::stored(
                header,
                file.parameters(),
                file.clock(),
                &mut crate::error::Warnings::new(),
            )
            .iter()
            .filter(|e| e.source == EventSource::Parameters)
            .map(|e| Event {
                label: e.label.clone(),
                context: e.context.clone(),
                description: e.description.clone(),
                subject: e.subject.clone(),
                time_s: e.time_s as f32,
            })
            .collect(),
            header_events: header
                .used_events()
                .iter()
                .map(|e| HeaderEvent {
                    label: e.label_lossy(four),
                    time_s: e.time,
                    display: e.display,
                })
                .collect(),
            records,
        }
    }
}

/// Operations on a list of records, shared by the model and the writer.
pub(crate) mod records {
    use super::{Record, Value};

    /// The numbers of the groups of that name that own their number, in file order: a group
    /// whose number an earlier group of another name already has owns no parameters, as the
    /// reader sees it. A damaged file can have several (two TRIAL groups, say); the reader
    /// looks through all of them for a parameter, and so do [`get`] and [`remove`].
    fn owning_ids(records: &[Record], group: &str) -> Vec<u8> {
        let owner = |id: u8| {
            records.iter().find_map(|r| match r {
                Record::Group { id: i, name, .. } if *i == id => Some(name),
                _ => None,
            })
        };
        let mut ids: Vec<u8> = records
            .iter()
            .filter_map(|r| match r {
                Record::Group { id, name, .. }
                    if name.eq_ignore_ascii_case(group)
                        && owner(*id).is_some_and(|o| o.eq_ignore_ascii_case(group)) =>
                {
                    Some(*id)
                }
                _ => None,
            })
            .collect();
        ids.dedup();
        ids
    }

    /// The number of the first group of that name that owns its number.
    pub(crate) fn group_id(records: &[Record], group: &str) -> Option<u8> {
        owning_ids(records, group).first().copied()
    }

    /// The first `group:name` in any group of that name, as the reader finds it.
    pub(crate) fn get<'r>(records: &'r [Record], group: &str, name: &str) -> Option<&'r Value> {
        owning_ids(records, group).into_iter().find_map(|id| {
            records.iter().find_map(|r| match r {
                Record::Parameter {
                    group_id,
                    name: n,
                    value,
                    ..
                } if *group_id == id && n.eq_ignore_ascii_case(name) => Some(value),
                _ => None,
            })
        })
    }

    pub(crate) fn ensure_group(records: &mut Vec<Record>, name: &str) -> u8 {
        if let Some(id) = group_id(records, name) {
            return id;
        }
        let id = crate::record::free_group_id(records.iter().map(|r| match r {
            Record::Group { id, .. } => *id,
            Record::Parameter { group_id, .. } => *group_id,
        }));
        records.push(Record::Group {
            id,
            name: name.to_ascii_uppercase(),
            locked: false,
            description: String::new(),
        });
        id
    }

    fn position(records: &[Record], id: u8, name: &str) -> Option<usize> {
        records.iter().position(|r| {
            matches!(r, Record::Parameter { group_id, name: n, .. }
                if *group_id == id && n.eq_ignore_ascii_case(name))
        })
    }

    fn end_of_group(records: &[Record], id: u8) -> usize {
        records
            .iter()
            .rposition(|r| match r {
                Record::Group { id: g, .. } => *g == id,
                Record::Parameter { group_id, .. } => *group_id == id,
            })
            .map_or(records.len(), |i| i + 1)
    }

    /// Replaces the first `group:name`, or inserts it after `after` (a parameter of the same
    /// group) or else at the end of the group.
    pub(crate) fn set_after(
        records: &mut Vec<Record>,
        group: &str,
        name: &str,
        value: Value,
        after: Option<&str>,
    ) {
        let id = ensure_group(records, group);
        if let Some(i) = position(records, id, name) {
            if let Some(Record::Parameter { value: v, .. }) = records.get_mut(i) {
                *v = value;
            }
            return;
        }
        let at = after
            .and_then(|a| position(records, id, a))
            .map_or_else(|| end_of_group(records, id), |i| i + 1);
        records.insert(
            at,
            Record::Parameter {
                group_id: id,
                name: name.to_ascii_uppercase(),
                locked: false,
                description: String::new(),
                value,
            },
        );
    }

    pub(crate) fn set(records: &mut Vec<Record>, group: &str, name: &str, value: Value) {
        set_after(records, group, name, value, None);
    }

    /// Removes `group:name` from every group of that name, so that the reader cannot find a
    /// copy of it in a second group of the name.
    pub(crate) fn remove(records: &mut Vec<Record>, group: &str, name: &str) {
        let ids = owning_ids(records, group);
        records.retain(|r| {
            !matches!(r, Record::Parameter { group_id, name: n, .. }
                if ids.contains(group_id) && n.eq_ignore_ascii_case(name))
        });
    }

    /// Sets `base`, `base2`, `base3` … to `chunks` (removing any further continuations), as
    /// LABELS2 continues LABELS past 255 entries.
    pub(crate) fn set_continued(
        records: &mut Vec<Record>,
        group: &str,
        base: &str,
        chunks: Vec<Value>,
    ) {
        let id = ensure_group(records, group);
        let is_continuation = |n: &str| {
            n.len() > base.len()
                && n.get(..base.len())
                    .is_some_and(|p| p.eq_ignore_ascii_case(base))
                && n.get(base.len()..)
                    .is_some_and(|d| d.parse::<u32>().is_ok_and(|k| k >= 2))
        };
        records.retain(|r| {
            !matches!(r, Record::Parameter { group_id, name, .. }
                if *group_id == id && is_continuation(name))
        });
        let mut prev = base.to_string();
        for (k, chunk) in chunks.into_iter().enumerate() {
            let name = if k == 0 {
                base.to_string()
            } else {
                format!("{base}{}", k + 1)
            };
            set_after(
                records,
                group,
                &name,
                chunk,
                (k > 0).then_some(prev.as_str()),
            );
            prev = name;
        }
    }
}
