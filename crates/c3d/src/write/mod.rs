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
    mut w: W,
    model: &C3d,
    options: &WriteOptions,
) -> Result<(), WriteError> {
    let plan = Plan::new(model, options)?;
    let p = options.processor;
    let mut recs = derived_records(model, options, &plan);
    // DATA_START depends on the section's size, which a scalar's value does not change.
    let size = encoded_size(&recs, p)?;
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
    let section = encode_section(&recs, p, blocks as u8)?;

    let header = encode_header(model, options, &plan, data_start_u16)?;
    w.write_all(&header)?;
    w.write_all(&section)?;
    let written = header.len() + section.len() + write_frames(&mut w, model, options, &plan)?;
    let pad = written.next_multiple_of(spec::BLOCK_SIZE) - written;
    w.write_all(&vec![0u8; pad])?;
    Ok(())
}

/// The parameters the model's fields decide, set over its records: POINT, the frame count,
/// ANALOG and EVENT, in that order.
fn derived_records(m: &C3d, o: &WriteOptions, plan: &Plan) -> Vec<Record> {
    let mut recs = m.records.clone();
    let r = &mut recs;
    records::set(r, "POINT", "USED", count16(m.point_count()));
    records::set(r, "POINT", "SCALE", Value::float(plan.scale));
    records::set(r, "POINT", "RATE", Value::float(m.point_rate));
    records::set_after(r, "POINT", "DATA_START", Value::int16(0), Some("SCALE"));
    frame_records(r, m, o, plan);
    set_strings(r, "POINT", "LABELS", &m.point_labels);
    set_strings(r, "POINT", "DESCRIPTIONS", &m.point_descriptions);
    analog_records(r, m, plan);
    event_records(r, m);
    recs
}

/// A count as an int16 scalar, capped at 65535.
fn count16(n: usize) -> Value {
    Value::int16(u16::try_from(n).unwrap_or(u16::MAX) as i16)
}

/// Frame count: POINT:FRAMES, and for long files POINT:LONG_FRAMES and the TRIAL fields as
/// the options ask.
fn frame_records(r: &mut Vec<Record>, m: &C3d, o: &WriteOptions, plan: &Plan) {
    let frames = m.frame_count;
    let long = plan.header_last == u16::MAX && (plan.last >= 65535 || frames >= 65535);
    let split = |v: u64| {
        let v = u32::try_from(v).unwrap_or(u32::MAX);
        Value::int16s(vec![(v & 0xffff) as u16 as i16, (v >> 16) as u16 as i16])
    };
    let (frames_value, long_frames, trial) = if !long {
        (
            count16(frames),
            records::get(r, "POINT", "LONG_FRAMES").is_some(),
            records::get(r, "TRIAL", "ACTUAL_START_FIELD").is_some(),
        )
    } else {
        match o.long_frames {
            LongFrames::Compatible => (count16(65535), true, true),
            LongFrames::TrialOnly => (count16(65535), false, true),
            LongFrames::LongFramesOnly => (count16(65535), true, false),
            LongFrames::FloatFrames => (Value::float(frames as f32), false, false),
        }
    };
    records::set_after(r, "POINT", "FRAMES", frames_value, Some("USED"));
    if long_frames {
        records::set_after(
            r,
            "POINT",
            "LONG_FRAMES",
            Value::float(frames as f32),
            Some("FRAMES"),
        );
    } else {
        records::remove(r, "POINT", "LONG_FRAMES");
    }
    if trial {
        records::set(r, "TRIAL", "ACTUAL_START_FIELD", split(plan.first));
        records::set(r, "TRIAL", "ACTUAL_END_FIELD", split(plan.last));
    } else if records::group_id(r, "TRIAL").is_some() {
        records::remove(r, "TRIAL", "ACTUAL_START_FIELD");
        records::remove(r, "TRIAL", "ACTUAL_END_FIELD");
    }
}

/// Analog: ANALOG:USED, RATE, the label arrays, SCALE and OFFSET (re-coded where int16 storage
/// needs it), GEN_SCALE and FORMAT.
fn analog_records(r: &mut Vec<Record>, m: &C3d, plan: &Plan) {
    let channels = m.analog_channels();
    records::set(r, "ANALOG", "USED", count16(channels));
    // The rate agrees with header word 10 (the plan's samples per frame): py-c3d refuses a
    // file whose ANALOG:RATE / POINT:RATE differs from it. Without channels the rate is left
    // out (absent means 0 to every reader, and header word 10 is 0): py-c3d 0.6 decodes a DEC
    // scalar 0.0 as -1.7e38 and would refuse a DEC file with a zero rate.
    if channels == 0 {
        records::remove(r, "ANALOG", "RATE");
    } else {
        records::set(
            r,
            "ANALOG",
            "RATE",
            Value::float(m.point_rate * plan.spf as f32),
        );
    }
    set_strings(r, "ANALOG", "LABELS", &m.analog_labels);
    set_strings(r, "ANALOG", "DESCRIPTIONS", &m.analog_descriptions);
    let recode = |c: usize| plan.analog_recode.get(c).copied().flatten();
    let scales: Vec<f32> = m
        .analog_scales
        .iter()
        .enumerate()
        .map(|(c, &s)| recode(c).map_or(s, |r| (f64::from(s) * r.step) as f32))
        .collect();
    let scales: Vec<Value> = if scales.is_empty() {
        vec![Value::floats(Vec::new())]
    } else {
        scales
            .chunks(spec::MAX_DIMENSION_SIZE)
            .map(|c| Value::floats(c.to_vec()))
            .collect()
    };
    records::set_continued(r, "ANALOG", "SCALE", scales);
    // Offsets are int16 words; unsigned offsets are stored as their 16-bit pattern.
    let offsets: Vec<i32> = m
        .analog_offsets
        .iter()
        .enumerate()
        .map(|(c, &o)| recode(c).map_or(o, |r| r.offset))
        .collect();
    let offsets: Vec<Value> = if offsets.is_empty() {
        vec![Value::int16s(Vec::new())]
    } else {
        offsets
            .chunks(spec::MAX_DIMENSION_SIZE)
            .map(|c| Value::int16s(c.iter().map(|&o| o as u16 as i16).collect()))
            .collect()
    };
    records::set_continued(r, "ANALOG", "OFFSET", offsets);
    records::set(r, "ANALOG", "GEN_SCALE", Value::float(m.analog_gen_scale));
    if m.analog_unsigned {
        records::set(r, "ANALOG", "FORMAT", Value::string("UNSIGNED"));
    } else if records::get(r, "ANALOG", "FORMAT").is_some() {
        records::set(r, "ANALOG", "FORMAT", Value::string("SIGNED"));
    }
}

/// Events: the EVENT group, when the model has events or the records already had one.
fn event_records(r: &mut Vec<Record>, m: &C3d) {
    if !m.events.is_empty() || records::get(r, "EVENT", "USED").is_some() {
        let ev = &m.events;
        records::set(r, "EVENT", "USED", count16(ev.len()));
        let times: Vec<f32> = ev.iter().flat_map(|e| [0.0, e.time_s]).collect();
        records::set(
            r,
            "EVENT",
            "TIMES",
            Value::Float {
                dims: vec![2, u8::try_from(ev.len()).unwrap_or(u8::MAX)],
                data: times,
            },
        );
        let col = |f: fn(&crate::model::Event) -> &str| ev.iter().map(f).collect::<Vec<&str>>();
        set_strings(r, "EVENT", "LABELS", &col(|e| &e.label));
        set_strings(r, "EVENT", "CONTEXTS", &col(|e| &e.context));
        set_strings(r, "EVENT", "DESCRIPTIONS", &col(|e| &e.description));
        if ev.iter().any(|e| !e.subject.is_empty())
            || records::get(r, "EVENT", "SUBJECTS").is_some()
        {
            set_strings(r, "EVENT", "SUBJECTS", &col(|e| &e.subject));
        }
    }
}

/// Sets a string array, [`spec::MAX_DIMENSION_SIZE`] entries per parameter (`NAME`, `NAME2` …), keeping an existing
/// parameter's string width when it is wide enough.
fn set_strings<S: AsRef<str>>(r: &mut Vec<Record>, group: &str, name: &str, v: &[S]) {
    let width = records::get(r, group, name).map_or(0, Value::char_width);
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
    records::set_continued(r, group, name, chunks);
}

fn encoded_size(recs: &[Record], p: Processor) -> Result<usize, WriteError> {
    let mut n = 0;
    for (i, r) in recs.iter().enumerate() {
        n += encode_record(r, p, i + 1 == recs.len())?.len();
    }
    Ok(n)
}

fn encode_section(recs: &[Record], p: Processor, blocks: u8) -> Result<Vec<u8>, WriteError> {
    let mut out = vec![1, spec::KEY, blocks, p.code()];
    for (i, r) in recs.iter().enumerate() {
        out.extend(encode_record(r, p, i + 1 == recs.len())?);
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
pub(crate) fn encode_record(r: &Record, p: Processor, last: bool) -> Result<Vec<u8>, WriteError> {
    let mut body = Vec::new();
    let (name, locked, description, id) = match r {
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
            encode_value(&mut body, name, value, p)?;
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
    record::encode(fields, p, last)
}

pub(crate) fn encode_value(
    out: &mut Vec<u8>,
    name: &str,
    v: &Value,
    p: Processor,
) -> Result<(), WriteError> {
    let dims = v.dims();
    let expect = dims.iter().map(|&d| usize::from(d)).product::<usize>();
    if expect != v.len() {
        return Err(WriteError::BadValue {
            name: name.to_string(),
            problem: format!("{} elements for dimensions {dims:?}", v.len()),
        });
    }
    out.push(v.data_type().code() as u8);
    if dims.len() > spec::MAX_DIMENSIONS {
        return Err(WriteError::BadValue {
            name: name.to_string(),
            problem: format!("more than {} dimensions", spec::MAX_DIMENSIONS),
        });
    }
    out.push(dims.len() as u8);
    out.extend_from_slice(dims);
    match v {
        Value::Char { data, .. } | Value::Byte { data, .. } => out.extend_from_slice(data),
        Value::Int16 { data, .. } => {
            for &x in data {
                out.extend(p.put_u16(x as u16));
            }
        }
        Value::Float { data, .. } => {
            for &x in data {
                out.extend(p.put_f32(x).map_err(|source| WriteError::FloatRange {
                    what: format!("parameter {name}"),
                    source,
                })?);
            }
        }
    }
    Ok(())
}

fn encode_header(
    m: &C3d,
    o: &WriteOptions,
    plan: &Plan,
    data_start: u16,
) -> Result<Vec<u8>, WriteError> {
    use spec::header as h;
    let p = o.processor;
    let mut b = vec![0u8; spec::HEADER_SIZE];
    let put16 = |b: &mut Vec<u8>, at: usize, v: u16| b[at..at + 2].copy_from_slice(&p.put_u16(v));
    let putf = |b: &mut Vec<u8>, at: usize, v: f32, what: &str| -> Result<(), WriteError> {
        let e = p.put_f32(v).map_err(|source| WriteError::FloatRange {
            what: what.to_string(),
            source,
        })?;
        b[at..at + 4].copy_from_slice(&e);
        Ok(())
    };
    b[h::PARAMETER_BLOCK] = 2;
    b[h::KEY] = spec::KEY;
    put16(&mut b, h::POINT_COUNT, m.point_count() as u16);
    put16(&mut b, h::ANALOG_PER_FRAME, plan.analog_words);
    put16(&mut b, h::FIRST_FRAME, plan.header_first);
    put16(&mut b, h::LAST_FRAME, plan.header_last);
    put16(&mut b, h::MAX_GAP, m.max_interpolation_gap);
    putf(&mut b, h::SCALE, plan.scale, "POINT:SCALE")?;
    put16(&mut b, h::DATA_START, data_start);
    put16(
        &mut b,
        h::ANALOG_SAMPLES_PER_FRAME,
        u16::try_from(plan.spf).unwrap_or(u16::MAX),
    );
    putf(&mut b, h::FRAME_RATE, m.point_rate, "POINT:RATE")?;
    put16(&mut b, h::EVENT_LABEL_KEY, spec::HEADER_MAGIC_12345);
    let derived: Vec<crate::model::HeaderEvent>;
    let events: &[crate::model::HeaderEvent] = if m.header_events.is_empty() {
        derived = m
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
        &m.header_events[..m.header_events.len().min(spec::HEADER_EVENTS)]
    };
    put16(&mut b, h::EVENT_COUNT, events.len() as u16);
    for (i, e) in events.iter().enumerate() {
        putf(
            &mut b,
            h::EVENT_TIMES + 4 * i,
            e.time_s,
            "a header event time",
        )?;
        b[h::EVENT_FLAGS + i] = u8::from(e.display);
        let mut label = [b' '; 4];
        for (d, s) in label.iter_mut().zip(e.label.bytes()) {
            *d = s;
        }
        b[h::EVENT_LABELS + 4 * i..h::EVENT_LABELS + 4 * i + 4].copy_from_slice(&label);
    }
    Ok(b)
}

/// Writes every frame; returns the bytes written.
fn write_frames<W: Write>(
    w: &mut W,
    m: &C3d,
    o: &WriteOptions,
    plan: &Plan,
) -> Result<usize, WriteError> {
    let p = o.processor;
    let n_points = m.point_count();
    let channels = m.analog_channels();
    let per_frame_analog = channels * plan.spf;
    let word = o.storage.word_size();
    let frame_size = (n_points * 4 + per_frame_analog) * word;
    let mut buf = Vec::with_capacity(frame_size);
    let unit = plan.scale.abs();
    let mut written = 0;
    for f in 0..m.frame_count {
        buf.clear();
        for pt in m
            .points
            .get(f * n_points..(f + 1) * n_points)
            .unwrap_or(&[])
        {
            encode_point(&mut buf, pt, o.storage, p, plan.scale, unit, f)?;
        }
        let raw = m
            .analog
            .get(f * per_frame_analog..(f + 1) * per_frame_analog)
            .unwrap_or(&[]);
        for (i, &v) in raw.iter().enumerate() {
            let c = i % channels.max(1);
            let recode = plan.analog_recode.get(c).copied().flatten();
            match o.storage {
                Storage::Float32 => {
                    buf.extend(p.put_f32(v).map_err(|source| WriteError::FloatRange {
                        what: format!("frame {f} analog"),
                        source,
                    })?)
                }
                Storage::Int16 => {
                    let r = match recode {
                        None => v.round(),
                        Some(rc) => {
                            let offset = f64::from(m.analog_offsets.get(c).copied().unwrap_or(0));
                            ((f64::from(v) - offset) / rc.step).round() as f32 + rc.offset as f32
                        }
                    };
                    let word = if m.analog_unsigned {
                        if !(0.0..=65535.0).contains(&r) {
                            return Err(WriteError::AnalogOverflow {
                                frame: f,
                                value: v,
                                kind: "unsigned",
                            });
                        }
                        r as u16
                    } else {
                        if !(-32768.0..=32767.0).contains(&r) {
                            return Err(WriteError::AnalogOverflow {
                                frame: f,
                                value: v,
                                kind: "signed",
                            });
                        }
                        r as i16 as u16
                    };
                    buf.extend(p.put_u16(word));
                }
            }
        }
        w.write_all(&buf)?;
        written += buf.len();
    }
    Ok(written)
}

fn encode_point(
    buf: &mut Vec<u8>,
    pt: &Point,
    storage: Storage,
    p: Processor,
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
                buf.extend(p.put_u16(r as i16 as u16));
            }
            buf.extend(p.put_u16(word as u16));
        }
        Storage::Float32 => {
            for c in [pt.x, pt.y, pt.z] {
                let c = if c.is_finite() { c } else { 0.0 };
                buf.extend(p.put_f32(c).map_err(|source| WriteError::FloatRange {
                    what: format!("frame {frame} point coordinate"),
                    source,
                })?);
            }
            buf.extend(
                p.put_f32(f32::from(word))
                    .map_err(|source| WriteError::FloatRange {
                        what: format!("frame {frame} point word"),
                        source,
                    })?,
            );
        }
    }
    Ok(())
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
        m.points.pop();
        assert!(matches!(
            to_vec(&m, &WriteOptions::default()),
            Err(WriteError::PointsShape {
                points: 2,
                frames: 3,
                labels: 1
            })
        ));
    }
}
