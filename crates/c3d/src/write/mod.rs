//! Serialising an owned [`C3d`] model in any processor encoding and storage.
//!
//! Every derived field is recomputed from the model (header words, block counts, DATA_START,
//! POINT:USED / FRAMES / SCALE / RATE / LABELS, the ANALOG group, the EVENT group, and the
//! long-frame parameters), so the output never carries a stale header. Writing is
//! deterministic: `write(parse(write(m)))` equals `write(m)` byte for byte.

use std::io::Write;

use crate::encoding::{Processor, Storage};
pub use crate::error::WriteError;
use crate::model::{records, C3d, Record, Value};
use crate::read::frames::Point;
use crate::record::{self, RecordFields};
use crate::spec::{self, MAX_GROUP_ID};

pub use options::{LongFrames, WriteOptions};
use plan::Plan;

pub use atomic::{occupied, same_file, AtomicFile, SaveOptions};

mod atomic;
pub mod edit;
mod options;
mod plan;

/// Writes the model to a new vector.
///
/// # Errors
/// As [`to_writer`].
pub fn to_vec(model: &C3d, options: &WriteOptions) -> Result<Vec<u8>, WriteError> {
    let mut v = Vec::new();
    to_writer(&mut v, model, options)?;
    Ok(v)
}

/// Writes the model.
///
/// # Errors
/// A [`WriteError`] when the model is inconsistent or a value cannot be encoded (names over
/// [`spec::MAX_NAME`] bytes, DEC-unrepresentable floats, analog samples outside int16 …), or
/// when writing fails.
pub fn to_writer<W: Write>(
    mut writer: W,
    model: &C3d,
    options: &WriteOptions,
) -> Result<(), WriteError> {
    let plan = Plan::new(model, options)?;
    let processor = options.processor;
    let mut recs = derived_records(model, options, &plan);
    // DATA_START depends on the section's size, which a scalar's value does not change.
    let size = encoded_size(&recs, processor)?;
    let blocks = (4 + size).div_ceil(spec::BLOCK_SIZE).max(1);
    if blocks > spec::MAX_PARAMETER_BLOCKS {
        return Err(WriteError::TooManyBlocks { blocks });
    }
    let data_start = 2 + blocks;
    let data_start_u16 = u16::try_from(data_start).unwrap_or(u16::MAX);
    records::set_after(
        &mut recs,
        "POINT",
        "DATA_START",
        Value::int16(data_start_u16 as i16),
        Some("SCALE"),
    );
    let section = encode_section(&recs, processor, blocks as u8)?;

    let header = encode_header(model, options, &plan, data_start_u16)?;
    writer.write_all(&header)?;
    writer.write_all(&section)?;
    let written = header.len() + section.len() + write_frames(&mut writer, model, options, &plan)?;
    let pad = written.next_multiple_of(spec::BLOCK_SIZE) - written;
    writer.write_all(&vec![0u8; pad])?;
    Ok(())
}

/// The parameters the model's fields decide, set over its records: POINT, the frame count,
/// ANALOG and EVENT, in that order.
fn derived_records(model: &C3d, options: &WriteOptions, plan: &Plan) -> Vec<Record> {
    let mut out = model.records.clone();
    let recs = &mut out;
    records::set(recs, "POINT", "USED", count16(model.point_count()));
    records::set(recs, "POINT", "SCALE", Value::float(plan.scale));
    records::set(recs, "POINT", "RATE", Value::float(model.point_rate));
    records::set_after(recs, "POINT", "DATA_START", Value::int16(0), Some("SCALE"));
    frame_records(recs, model, options, plan);
    set_strings(recs, "POINT", "LABELS", &model.point_labels);
    set_strings(recs, "POINT", "DESCRIPTIONS", &model.point_descriptions);
    analog_records(recs, model, plan);
    event_records(recs, model);
    out
}

/// A count as an int16 scalar, capped at 65535.
fn count16(n: usize) -> Value {
    Value::int16(u16::try_from(n).unwrap_or(u16::MAX) as i16)
}

/// Frame count: POINT:FRAMES, and for long files POINT:LONG_FRAMES and the TRIAL fields as
/// the options ask.
fn frame_records(recs: &mut Vec<Record>, model: &C3d, options: &WriteOptions, plan: &Plan) {
    let frames = model.frame_count;
    let long = plan.header_last == u16::MAX && (plan.last >= 65535 || frames >= 65535);
    let split = |v: u64| {
        let v = u32::try_from(v).unwrap_or(u32::MAX);
        Value::int16s(vec![(v & 0xffff) as u16 as i16, (v >> 16) as u16 as i16])
    };
    let (frames_value, long_frames, trial) = if !long {
        (
            count16(frames),
            records::get(recs, "POINT", "LONG_FRAMES").is_some(),
            records::get(recs, "TRIAL", "ACTUAL_START_FIELD").is_some(),
        )
    } else {
        match options.long_frames {
            LongFrames::Compatible => (count16(65535), true, true),
            LongFrames::TrialOnly => (count16(65535), false, true),
            LongFrames::LongFramesOnly => (count16(65535), true, false),
            LongFrames::FloatFrames => (Value::float(frames as f32), false, false),
        }
    };
    records::set_after(recs, "POINT", "FRAMES", frames_value, Some("USED"));
    if long_frames {
        records::set_after(
            recs,
            "POINT",
            "LONG_FRAMES",
            Value::float(frames as f32),
            Some("FRAMES"),
        );
    } else {
        records::remove(recs, "POINT", "LONG_FRAMES");
    }
    if trial {
        records::set(recs, "TRIAL", "ACTUAL_START_FIELD", split(plan.first));
        records::set(recs, "TRIAL", "ACTUAL_END_FIELD", split(plan.last));
    } else if records::group_id(recs, "TRIAL").is_some() {
        records::remove(recs, "TRIAL", "ACTUAL_START_FIELD");
        records::remove(recs, "TRIAL", "ACTUAL_END_FIELD");
    }
}

/// Analog: ANALOG:USED, RATE, the label arrays, SCALE and OFFSET (re-coded where int16 storage
/// needs it), GEN_SCALE and FORMAT.
fn analog_records(recs: &mut Vec<Record>, model: &C3d, plan: &Plan) {
    let channels = model.analog_channels();
    records::set(recs, "ANALOG", "USED", count16(channels));
    // The rate agrees with header word 10 (the plan's samples per frame): py-c3d refuses a
    // file whose ANALOG:RATE / POINT:RATE differs from it. Without channels the rate is left
    // out (absent means 0 to every reader, and header word 10 is 0): py-c3d 0.6 decodes a DEC
    // scalar 0.0 as -1.7e38 and would refuse a DEC file with a zero rate.
    if channels == 0 {
        records::remove(recs, "ANALOG", "RATE");
    } else {
        records::set(
            recs,
            "ANALOG",
            "RATE",
            Value::float(model.point_rate * plan.spf as f32),
        );
    }
    set_strings(recs, "ANALOG", "LABELS", &model.analog_labels);
    set_strings(recs, "ANALOG", "DESCRIPTIONS", &model.analog_descriptions);
    let recode = |c: usize| plan.analog_recode.get(c).copied().flatten();
    let scales: Vec<f32> = model
        .analog_scales
        .iter()
        .enumerate()
        .map(|(c, &s)| recode(c).map_or(s, |re| (f64::from(s) * re.step) as f32))
        .collect();
    let scales: Vec<Value> = if scales.is_empty() {
        vec![Value::floats(Vec::new())]
    } else {
        scales
            .chunks(spec::MAX_DIMENSION_SIZE)
            .map(|c| Value::floats(c.to_vec()))
            .collect()
    };
    records::set_continued(recs, "ANALOG", "SCALE", scales);
    // Offsets are int16 words; unsigned offsets are stored as their 16-bit pattern.
    let offsets: Vec<i32> = model
        .analog_offsets
        .iter()
        .enumerate()
        .map(|(c, &o)| recode(c).map_or(o, |re| re.offset))
        .collect();
    let offsets: Vec<Value> = if offsets.is_empty() {
        vec![Value::int16s(Vec::new())]
    } else {
        offsets
            .chunks(spec::MAX_DIMENSION_SIZE)
            .map(|c| Value::int16s(c.iter().map(|&o| o as u16 as i16).collect()))
            .collect()
    };
    records::set_continued(recs, "ANALOG", "OFFSET", offsets);
    records::set(
        recs,
        "ANALOG",
        "GEN_SCALE",
        Value::float(model.analog_gen_scale),
    );
    // Negative offsets without ANALOG:FORMAT leave a reader to guess (ours warns): say SIGNED.
    let negative = (0..channels).any(|c| {
        recode(c).map_or(model.analog_offsets.get(c).copied().unwrap_or(0), |re| {
            re.offset
        }) < 0
    });
    if model.analog_unsigned {
        records::set(recs, "ANALOG", "FORMAT", Value::string("UNSIGNED"));
    } else if negative || records::get(recs, "ANALOG", "FORMAT").is_some() {
        records::set(recs, "ANALOG", "FORMAT", Value::string("SIGNED"));
    }
}

/// Events: the EVENT group, when the model has events or the records already had one.
fn event_records(recs: &mut Vec<Record>, model: &C3d) {
    if !model.events.is_empty() || records::get(recs, "EVENT", "USED").is_some() {
        let ev = &model.events;
        records::set(recs, "EVENT", "USED", count16(ev.len()));
        let times: Vec<f32> = ev.iter().flat_map(|e| [0.0, e.time_s]).collect();
        records::set(
            recs,
            "EVENT",
            "TIMES",
            Value::Float {
                dims: vec![2, u8::try_from(ev.len()).unwrap_or(u8::MAX)],
                data: times,
            },
        );
        let col = |f: fn(&crate::model::Event) -> &str| ev.iter().map(f).collect::<Vec<&str>>();
        set_strings(recs, "EVENT", "LABELS", &col(|e| &e.label));
        set_strings(recs, "EVENT", "CONTEXTS", &col(|e| &e.context));
        set_strings(recs, "EVENT", "DESCRIPTIONS", &col(|e| &e.description));
        if ev.iter().any(|e| !e.subject.is_empty())
            || records::get(recs, "EVENT", "SUBJECTS").is_some()
        {
            set_strings(recs, "EVENT", "SUBJECTS", &col(|e| &e.subject));
        }
    }
}

/// Sets a string array, [`spec::MAX_DIMENSION_SIZE`] entries per parameter (`NAME`, `NAME2` …), keeping an existing
/// parameter's string width when it is wide enough.
fn set_strings<S: AsRef<str>>(recs: &mut Vec<Record>, group: &str, name: &str, v: &[S]) {
    let width = records::get(recs, group, name).map_or(0, Value::char_width);
    let mut chunks: Vec<Value> = v
        .chunks(spec::MAX_DIMENSION_SIZE)
        .map(|c| Value::strings(c, width))
        .collect();
    if chunks.is_empty() {
        chunks.push(Value::Char {
            dims: vec![u8::try_from(width.max(1)).unwrap_or(u8::MAX), 0],
            data: Vec::new(),
        });
    }
    records::set_continued(recs, group, name, chunks);
}

fn encoded_size(recs: &[Record], processor: Processor) -> Result<usize, WriteError> {
    let mut size = 0;
    for (i, record) in recs.iter().enumerate() {
        size += encode_record(record, processor, i + 1 == recs.len())?.len();
    }
    Ok(size)
}

fn encode_section(
    recs: &[Record],
    processor: Processor,
    blocks: u8,
) -> Result<Vec<u8>, WriteError> {
    let mut out = vec![1, spec::KEY, blocks, processor.code()];
    for (i, record) in recs.iter().enumerate() {
        out.extend(encode_record(record, processor, i + 1 == recs.len())?);
    }
    let len = usize::from(blocks) * spec::BLOCK_SIZE;
    if out.len() > len {
        // Setting DATA_START replaces a scalar in place, so the sized section still fits;
        // anything else is a writer bug, which must not become a truncated section.
        return Err(WriteError::SectionResized {
            size: out.len(),
            blocks,
        });
    }
    out.resize(len, 0);
    Ok(out)
}

/// Encodes one record with [`record::encode`]; `last` writes a zero next-record offset, which
/// ends the list.
pub(crate) fn encode_record(
    model_record: &Record,
    processor: Processor,
    last: bool,
) -> Result<Vec<u8>, WriteError> {
    let mut body = Vec::new();
    let (name, locked, description, id) = match model_record {
        Record::Group {
            name,
            locked,
            description,
            id,
        } => (
            name,
            *locked,
            description,
            -((*id).clamp(1, MAX_GROUP_ID) as i8),
        ),
        Record::Parameter {
            name,
            locked,
            description,
            group_id,
            value,
        } => {
            encode_value(&mut body, name, value, processor)?;
            (
                name,
                *locked,
                description,
                (*group_id).clamp(1, MAX_GROUP_ID) as i8,
            )
        }
    };
    let fields = RecordFields {
        locked,
        id,
        name: name.as_bytes(),
        body: &body,
        description: description.as_bytes(),
    };
    record::encode(fields, processor, last)
}

/// Checks that a value can be encoded: at most [`spec::MAX_DIMENSIONS`] dimensions, and as many
/// elements as they hold. A character value that holds more is told apart when its first
/// dimension is at the limit and the elements make whole strings of a wider width: strings too
/// long for C3D (what [`Value::string`] and [`Value::strings`] make of them).
fn check_shape(name: &str, value: &Value) -> Result<(), WriteError> {
    let dims = value.dims();
    if dims.len() > spec::MAX_DIMENSIONS {
        return Err(WriteError::TooManyDimensions {
            name: name.to_string(),
            dimensions: dims.len(),
        });
    }
    let expected = dims.iter().map(|&d| usize::from(d)).product::<usize>();
    let elements = value.len();
    if expected == elements {
        return Ok(());
    }
    if let (Value::Char { .. }, Some((&first, rest))) = (value, dims.split_first()) {
        let strings = rest.iter().map(|&d| usize::from(d)).product::<usize>();
        let width = elements.checked_div(strings).unwrap_or(0);
        if usize::from(first) == spec::MAX_STRING_ENTRY
            && width > spec::MAX_STRING_ENTRY
            && width * strings == elements
        {
            return Err(WriteError::StringTooWide {
                name: name.to_string(),
                width,
            });
        }
    }
    Err(WriteError::ValueShape {
        name: name.to_string(),
        elements,
        dims: dims.to_vec(),
        expected,
    })
}

pub(crate) fn encode_value(
    out: &mut Vec<u8>,
    name: &str,
    value: &Value,
    processor: Processor,
) -> Result<(), WriteError> {
    check_shape(name, value)?;
    let dims = value.dims();
    out.push(value.data_type().code() as u8);
    out.push(dims.len() as u8);
    out.extend_from_slice(dims);
    match value {
        Value::Char { data, .. } | Value::Byte { data, .. } => out.extend_from_slice(data),
        Value::Int16 { data, .. } => {
            for &x in data {
                out.extend(processor.put_u16(x as u16));
            }
        }
        Value::Float { data, .. } => {
            for &x in data {
                out.extend(put_f32(processor, x, || format!("parameter {name}"))?);
            }
        }
    }
    Ok(())
}

fn encode_header(
    model: &C3d,
    options: &WriteOptions,
    plan: &Plan,
    data_start: u16,
) -> Result<Vec<u8>, WriteError> {
    use spec::header as h;
    let processor = options.processor;
    let mut header = vec![0u8; spec::HEADER_SIZE];
    let put16 = |header: &mut Vec<u8>, at: usize, v: u16| {
        header[at..at + 2].copy_from_slice(&processor.put_u16(v))
    };
    let putf = |header: &mut Vec<u8>, at: usize, v: f32, what: &str| -> Result<(), WriteError> {
        header[at..at + 4].copy_from_slice(&put_f32(processor, v, || what.to_string())?);
        Ok(())
    };
    header[h::PARAMETER_BLOCK] = 2;
    header[h::KEY] = spec::KEY;
    put16(&mut header, h::POINT_COUNT, model.point_count() as u16);
    put16(&mut header, h::ANALOG_PER_FRAME, plan.analog_words);
    put16(&mut header, h::FIRST_FRAME, plan.header_first);
    put16(&mut header, h::LAST_FRAME, plan.header_last);
    put16(&mut header, h::MAX_GAP, model.max_interpolation_gap);
    putf(&mut header, h::SCALE, plan.scale, "POINT:SCALE")?;
    put16(&mut header, h::DATA_START, data_start);
    put16(
        &mut header,
        h::ANALOG_SAMPLES_PER_FRAME,
        u16::try_from(plan.spf).unwrap_or(u16::MAX),
    );
    putf(&mut header, h::FRAME_RATE, model.point_rate, "POINT:RATE")?;
    put16(&mut header, h::EVENT_LABEL_KEY, spec::HEADER_MAGIC_12345);
    let derived: Vec<crate::model::HeaderEvent>;
    let events: &[crate::model::HeaderEvent] = if model.header_events.is_empty() {
        derived = model
            .events
            .iter()
            .take(spec::HEADER_EVENTS)
            .map(|e| crate::model::HeaderEvent {
                label: e.label.clone(),
                time_s: e.time_s,
                display: true,
            })
            .collect();
        &derived
    } else {
        &model.header_events[..model.header_events.len().min(spec::HEADER_EVENTS)]
    };
    put16(&mut header, h::EVENT_COUNT, events.len() as u16);
    for (i, e) in events.iter().enumerate() {
        putf(
            &mut header,
            h::EVENT_TIMES + 4 * i,
            e.time_s,
            "a header event time",
        )?;
        header[h::EVENT_FLAGS + i] = u8::from(e.display);
        let mut label = [b' '; 4];
        for (d, s) in label.iter_mut().zip(e.label.bytes()) {
            *d = s;
        }
        header[h::EVENT_LABELS + 4 * i..h::EVENT_LABELS + 4 * i + 4].copy_from_slice(&label);
    }
    Ok(header)
}

/// Writes every frame; returns the bytes written.
fn write_frames<W: Write>(
    writer: &mut W,
    model: &C3d,
    options: &WriteOptions,
    plan: &Plan,
) -> Result<usize, WriteError> {
    let processor = options.processor;
    let n_points = model.point_count();
    let channels = model.analog_channels();
    let per_frame_analog = channels * plan.spf;
    let word = options.storage.word_size();
    let frame_size = (n_points * 4 + per_frame_analog) * word;
    let mut buf = Vec::with_capacity(frame_size);
    let unit = plan.scale.abs();
    let mut written = 0;
    for frame in 0..model.frame_count {
        buf.clear();
        for pt in model
            .point_data
            .get(frame * n_points..(frame + 1) * n_points)
            .unwrap_or(&[])
        {
            encode_point(
                &mut buf,
                pt,
                options.storage,
                processor,
                plan.scale,
                unit,
                frame,
            )?;
        }
        let raw = model
            .analog_data
            .get(frame * per_frame_analog..(frame + 1) * per_frame_analog)
            .unwrap_or(&[]);
        for (i, &v) in raw.iter().enumerate() {
            let channel = i % channels.max(1);
            let recode = plan.analog_recode.get(channel).copied().flatten();
            match options.storage {
                Storage::Float32 => {
                    buf.extend(put_f32(processor, v, || format!("frame {frame} analog"))?)
                }
                Storage::Int16 => {
                    let r = match recode {
                        None => v.round(),
                        Some(rc) => {
                            let offset =
                                f64::from(model.analog_offsets.get(channel).copied().unwrap_or(0));
                            ((f64::from(v) - offset) / rc.step).round() as f32 + rc.offset as f32
                        }
                    };
                    let word = if model.analog_unsigned {
                        if !(0.0..=65535.0).contains(&r) {
                            return Err(WriteError::AnalogOverflow {
                                frame,
                                value: v,
                                kind: "unsigned",
                            });
                        }
                        r as u16
                    } else {
                        if !(-32768.0..=32767.0).contains(&r) {
                            return Err(WriteError::AnalogOverflow {
                                frame,
                                value: v,
                                kind: "signed",
                            });
                        }
                        r as i16 as u16
                    };
                    buf.extend(processor.put_u16(word));
                }
            }
        }
        writer.write_all(&buf)?;
        written += buf.len();
    }
    Ok(written)
}

fn encode_point(
    buf: &mut Vec<u8>,
    pt: &Point,
    storage: Storage,
    processor: Processor,
    scale: f32,
    unit: f32,
    frame: usize,
) -> Result<(), WriteError> {
    let valid = pt.is_valid();
    let word: i16 = if valid {
        let res = if unit > 0.0 {
            (pt.residual / unit).round().clamp(0.0, 255.0) as i16
        } else {
            0
        };
        (i16::from(pt.cameras & 0x7f) << 8) | res
    } else {
        -1
    };
    match storage {
        Storage::Int16 => {
            for c in [pt.x, pt.y, pt.z] {
                // Quantise in f64 so the only error is the int16 step itself.
                let r = if c.is_finite() {
                    (f64::from(c) / f64::from(scale)).round() as f32
                } else {
                    0.0
                };
                let r = if valid { r } else { r.clamp(-32768.0, 32767.0) };
                buf.extend(processor.put_u16(r as i16 as u16));
            }
            buf.extend(processor.put_u16(word as u16));
        }
        Storage::Float32 => {
            for c in [pt.x, pt.y, pt.z] {
                let c = if c.is_finite() { c } else { 0.0 };
                let what = || format!("frame {frame} point coordinate");
                buf.extend(put_f32(processor, c, what)?);
            }
            let what = || format!("frame {frame} point word");
            buf.extend(put_f32(processor, f32::from(word), what)?);
        }
    }
    Ok(())
}

/// `value` in the processor's float encoding, or [`WriteError::FloatRange`] naming it as
/// `what` says (called only on failure) when the encoding cannot hold it (DEC).
fn put_f32(
    processor: Processor,
    value: f32,
    what: impl FnOnce() -> String,
) -> Result<[u8; 4], WriteError> {
    processor
        .put_f32(value)
        .map_err(|source| WriteError::FloatRange {
            what: what(),
            source,
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_description_is_a_typed_error() {
        let mut m = C3d::new(100.0);
        m.set_parameter("VENDOR", "NOTE", Value::int16(1));
        for r in &mut m.records {
            if let Record::Parameter { description, .. } = r {
                *description = "d".repeat(256);
            }
        }
        match to_vec(&m, &WriteOptions::default()) {
            Err(WriteError::DescriptionTooLong { name, len }) => {
                assert_eq!((name.as_str(), len), ("NOTE", 256));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn inconsistent_shapes_name_their_counts() {
        let mut m = C3d::new(100.0);
        m.add_point("A", &[Some([0.0; 3]); 3]);
        m.point_data.pop();
        assert!(matches!(
            to_vec(&m, &WriteOptions::default()),
            Err(WriteError::PointsShape {
                points: 2,
                frames: 3,
                labels: 1
            })
        ));
    }

    /// What writing a model with `VENDOR:V = value` says.
    fn write_with(value: Value) -> Result<Vec<u8>, WriteError> {
        let mut m = C3d::new(100.0);
        m.set_parameter("VENDOR", "V", value);
        to_vec(&m, &WriteOptions::default())
    }

    #[test]
    fn a_value_that_does_not_fill_its_dimensions_names_both_counts() {
        let bad = Value::Int16 {
            dims: vec![2, 3],
            data: vec![0; 5],
        };
        match write_with(bad) {
            Err(WriteError::ValueShape {
                name,
                elements,
                dims,
                expected,
            }) => {
                assert_eq!((name.as_str(), elements, expected), ("V", 5, 6));
                assert_eq!(dims, [2, 3]);
            }
            other => panic!("{other:?}"),
        }
        // A character array of 255-byte strings, one short: a shape error, not a width one.
        let bad = Value::Char {
            dims: vec![255, 2],
            data: vec![b'x'; 509],
        };
        assert!(matches!(
            write_with(bad),
            Err(WriteError::ValueShape {
                elements: 509,
                expected: 510,
                ..
            })
        ));
    }

    #[test]
    fn too_many_dimensions_is_counted() {
        let bad = Value::Byte {
            dims: vec![1; 256],
            data: vec![0],
        };
        match write_with(bad) {
            Err(WriteError::TooManyDimensions { name, dimensions }) => {
                assert_eq!((name.as_str(), dimensions), ("V", 256));
            }
            other => panic!("{other:?}"),
        }
        let most = Value::Byte {
            dims: vec![1; spec::MAX_DIMENSIONS],
            data: vec![7],
        };
        assert!(write_with(most).is_ok());
    }

    #[test]
    fn a_string_over_the_entry_limit_gives_its_width() {
        let long = "s".repeat(300);
        match write_with(Value::string(&long)) {
            Err(WriteError::StringTooWide { name, width }) => {
                assert_eq!((name.as_str(), width), ("V", 300));
            }
            other => panic!("{other:?}"),
        }
        let strings = Value::strings(&["a", long.as_str(), "b"], 0);
        assert!(matches!(
            write_with(strings),
            Err(WriteError::StringTooWide { width: 300, .. })
        ));
        let widest = "s".repeat(spec::MAX_STRING_ENTRY);
        assert!(write_with(Value::string(&widest)).is_ok());
        assert!(write_with(Value::strings(&[widest.as_str(), "a"], 0)).is_ok());
    }
}
