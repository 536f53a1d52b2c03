//! The parameter section: groups and parameters, borrowed from the file's bytes.
//!
//! Records are kept in file order, duplicates included, each with the byte span it occupies, so
//! that the writer can reproduce untouched records byte for byte.

use crate::encoding::Processor;
use crate::error::{Malformed, ReadError, WarningCode, Warnings};
use crate::limits::Limits;
use crate::spec;
use crate::text::{name_eq, trim_bytes, trim_text};

pub use crate::text::name_text;

/// A parameter's data type (the record's type byte).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DataType {
    /// Characters, one byte each (type -1).
    Char,
    /// Bytes (type 1).
    Byte,
    /// 16-bit integers in the file's byte order (type 2).
    Int16,
    /// 32-bit floats in the file's encoding (type 4).
    Float,
}

impl DataType {
    /// Decodes the type byte.
    pub fn from_code(code: i8) -> Option<DataType> {
        match code {
            spec::TYPE_CHAR => Some(DataType::Char),
            spec::TYPE_BYTE => Some(DataType::Byte),
            spec::TYPE_INT16 => Some(DataType::Int16),
            spec::TYPE_FLOAT => Some(DataType::Float),
            _ => None,
        }
    }

    /// The type byte as written in the file.
    pub fn code(self) -> i8 {
        match self {
            DataType::Char => spec::TYPE_CHAR,
            DataType::Byte => spec::TYPE_BYTE,
            DataType::Int16 => spec::TYPE_INT16,
            DataType::Float => spec::TYPE_FLOAT,
        }
    }

    /// Bytes per element: 1, 1, 2 or 4.
    pub fn size(self) -> usize {
        self.code().unsigned_abs() as usize
    }

    /// The name used in reports: `char`, `byte`, `int16` or `float`.
    pub fn name(self) -> &'static str {
        match self {
            DataType::Char => "char",
            DataType::Byte => "byte",
            DataType::Int16 => "int16",
            DataType::Float => "float",
        }
    }
}

/// The placement of one record in the file, shared by groups and parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Span {
    /// Absolute offset of the record's first byte (its name length).
    pub start: usize,
    /// Absolute offset of the next record, or the end of what this record's fields occupy when it
    /// is the last.
    pub end: usize,
    /// Absolute offset just past the record's own fields (data and description). Past `end`
    /// when a damaged record's data runs into the records after it.
    pub fields_end: usize,
}

impl Span {
    /// Whether the record's fields run past the next record's start, sharing bytes with it.
    pub fn overlaps_next(&self) -> bool {
        self.fields_end > self.end
    }
}

/// A parameter group.
#[derive(Clone, Debug, PartialEq)]
pub struct Group<'a> {
    /// Where the record sits.
    pub span: Span,
    /// The group number (1–127) its parameters refer to.
    pub id: u8,
    /// The name as stored (upper case by convention).
    pub name: &'a [u8],
    /// Locked: the name length was stored negative.
    pub locked: bool,
    /// The description as stored.
    pub description: &'a [u8],
}

impl Group<'_> {
    /// The name as text.
    pub fn name_lossy(&self) -> String {
        trim_text(self.name)
    }

    /// The description as text, trailing spaces trimmed.
    pub fn description_lossy(&self) -> String {
        trim_text(self.description)
    }
}

/// A parameter: a typed array of up to 7 dimensions.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter<'a> {
    /// Where the record sits.
    pub span: Span,
    /// The number of the group it belongs to.
    pub group_id: u8,
    /// The name as stored.
    pub name: &'a [u8],
    /// Locked: the name length was stored negative.
    pub locked: bool,
    /// The element type.
    pub data_type: DataType,
    /// The dimensions, first varying fastest; empty for a scalar.
    pub dims: &'a [u8],
    /// The data bytes, in the file's encoding.
    pub data: &'a [u8],
    /// The description as stored.
    pub description: &'a [u8],
    /// Absolute offset of the first data byte.
    pub data_offset: usize,
    processor: Processor,
}

impl<'a> Parameter<'a> {
    /// The name as text.
    pub fn name_lossy(&self) -> String {
        trim_text(self.name)
    }

    /// The description as text, trailing spaces trimmed.
    pub fn description_lossy(&self) -> String {
        trim_text(self.description)
    }

    /// The processor whose encoding the data uses.
    pub fn processor(&self) -> Processor {
        self.processor
    }

    /// The dimensions as numbers.
    pub fn dimensions(&self) -> Vec<usize> {
        self.dims.iter().map(|&d| usize::from(d)).collect()
    }

    /// The number of elements (the product of the dimensions; 1 for a scalar).
    pub fn element_count(&self) -> usize {
        self.data.len() / self.data_type.size()
    }

    /// The values as 16-bit integers, when the type is int16.
    pub fn i16s(&self) -> Option<Vec<i16>> {
        (self.data_type == DataType::Int16).then(|| {
            self.data
                .chunks_exact(2)
                .map(|c| self.processor.i16([c[0], c[1]]))
                .collect()
        })
    }

    /// The values as unsigned 16-bit integers, when the type is int16 (for counts that exceed
    /// 32767, such as POINT:FRAMES or POINT:DATA_START).
    pub fn u16s(&self) -> Option<Vec<u16>> {
        (self.data_type == DataType::Int16).then(|| {
            self.data
                .chunks_exact(2)
                .map(|c| self.processor.u16([c[0], c[1]]))
                .collect()
        })
    }

    /// The values as floats, when the type is float (a DEC reserved operand becomes NaN).
    pub fn f32s(&self) -> Option<Vec<f32>> {
        (self.data_type == DataType::Float).then(|| {
            self.data
                .chunks_exact(4)
                .map(|c| self.processor.f32([c[0], c[1], c[2], c[3]]))
                .collect()
        })
    }

    /// Any numeric type as `f64`: bytes unsigned, int16 signed, floats as stored. `None` for
    /// characters.
    pub fn numbers(&self) -> Option<Vec<f64>> {
        match self.data_type {
            DataType::Char => None,
            DataType::Byte => Some(self.data.iter().map(|&b| f64::from(b)).collect()),
            DataType::Int16 => self.i16s().map(|v| v.into_iter().map(f64::from).collect()),
            DataType::Float => self.f32s().map(|v| v.into_iter().map(f64::from).collect()),
        }
    }

    /// The first numeric value.
    pub fn first_number(&self) -> Option<f64> {
        self.numbers().and_then(|v| v.first().copied())
    }

    /// A count stored as int16 read unsigned (so 40000 is not -25536), or as byte or float.
    pub fn first_count(&self) -> Option<u32> {
        match self.data_type {
            DataType::Int16 => self.u16s()?.first().map(|&v| u32::from(v)),
            _ => {
                let v = self.first_number()?;
                (v.is_finite() && v >= 0.0 && v <= f64::from(u32::MAX)).then_some(v as u32)
            }
        }
    }

    /// The strings of a character array: the first dimension is the length of each, the rest
    /// count them. Trailing spaces and NULs are trimmed. `None` unless the type is char.
    pub fn strings(&self) -> Option<Vec<String>> {
        if self.data_type != DataType::Char {
            return None;
        }
        let len = self
            .dims
            .first()
            .map_or(self.data.len(), |&d| usize::from(d));
        if len == 0 {
            // Zero-width strings hold no bytes, so their count is not backed by the file:
            // none are returned (callers number missing labels themselves).
            return Some(Vec::new());
        }
        if self.dims.len() <= 1 {
            return Some(vec![trim_text(self.data)]);
        }
        Some(self.data.chunks(len).map(trim_text).collect())
    }

    /// A 0- or 1-dimensional character parameter as one string.
    pub fn string(&self) -> Option<String> {
        (self.data_type == DataType::Char).then(|| trim_text(self.data))
    }
}

/// A record of the parameter section, in file order.
#[derive(Clone, Debug, PartialEq)]
pub enum Record<'a> {
    /// A group record (negative group number byte).
    Group(Group<'a>),
    /// A parameter record (positive group number byte).
    Parameter(Parameter<'a>),
}

impl Record<'_> {
    /// Where the record sits.
    pub fn span(&self) -> Span {
        match self {
            Record::Group(g) => g.span,
            Record::Parameter(p) => p.span,
        }
    }
}

/// The parsed parameter section.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameters<'a> {
    /// Absolute offset of the section (its block's first byte).
    pub offset: usize,
    /// The four bytes that open the section: two reserved (byte 1 is usually 0x50), the block
    /// count, and the processor code.
    pub prefix: [u8; 4],
    /// Every record, in file order.
    pub records: Vec<Record<'a>>,
    /// Absolute offset just past the last record's span.
    pub end: usize,
    /// The processor the section declares.
    pub processor: Processor,
}

impl<'a> Parameters<'a> {
    /// The block count declared in the section's byte 2.
    pub fn block_count(&self) -> u8 {
        self.prefix[2]
    }

    /// Every group, in file order.
    pub fn groups(&self) -> impl Iterator<Item = &Group<'a>> {
        self.records.iter().filter_map(|r| match r {
            Record::Group(g) => Some(g),
            Record::Parameter(_) => None,
        })
    }

    /// Every parameter, in file order.
    pub fn parameters(&self) -> impl Iterator<Item = &Parameter<'a>> {
        self.records.iter().filter_map(|r| match r {
            Record::Parameter(p) => Some(p),
            Record::Group(_) => None,
        })
    }

    /// The first group of that name (ASCII case ignored).
    pub fn group(&self, name: &str) -> Option<&Group<'a>> {
        self.groups().find(|g| name_eq(g.name, name))
    }

    /// The number of the first group of that name that owns its number (see
    /// [`Parameters::get`]): where parameters of that group belong when added.
    pub fn owning_group_id(&self, name: &str) -> Option<u8> {
        self.groups()
            .find(|g| name_eq(g.name, name) && self.owns(g))
            .map(|g| g.id)
    }

    /// The parameters of group number `id`, in file order.
    pub fn parameters_of(&self, id: u8) -> impl Iterator<Item = &Parameter<'a>> {
        self.parameters().filter(move |p| p.group_id == id)
    }

    /// The first parameter `group:name` (ASCII case ignored), looking through every group of
    /// that name.
    ///
    /// A group whose number an earlier group of another name already has owns no parameters:
    /// they are that earlier group's (a damaged file cannot give one record two groups).
    pub fn get(&self, group: &str, name: &str) -> Option<&Parameter<'a>> {
        self.groups()
            .filter(|g| name_eq(g.name, group) && self.owns(g))
            .find_map(|g| self.parameters_of(g.id).find(|p| name_eq(p.name, name)))
    }

    /// Whether `g` is the first group with its number, so that its parameters are its own.
    fn owns(&self, g: &Group<'_>) -> bool {
        self.group_name(g.id).is_some_and(|n| n == g.name)
    }

    /// The name of group number `id`.
    pub fn group_name(&self, id: u8) -> Option<&'a [u8]> {
        self.groups().find(|g| g.id == id).map(|g| g.name)
    }

    /// `get(group, name)` as strings, with continuation parameters (`NAME2`, `NAME3` …)
    /// appended, as POINT:LABELS2 continues POINT:LABELS past 255 entries.
    pub fn strings_continued(&self, group: &str, name: &str) -> Option<Vec<String>> {
        let mut out = self.get(group, name)?.strings()?;
        for n in 2.. {
            match self
                .get(group, &format!("{name}{n}"))
                .and_then(|p| p.strings())
            {
                Some(more) => out.extend(more),
                None => break,
            }
        }
        Some(out)
    }

    /// `get(group, name)` as numbers, with continuation parameters appended.
    pub fn numbers_continued(&self, group: &str, name: &str) -> Option<Vec<f64>> {
        let mut out = self.get(group, name)?.numbers()?;
        for n in 2.. {
            match self
                .get(group, &format!("{name}{n}"))
                .and_then(|p| p.numbers())
            {
                Some(more) => out.extend(more),
                None => break,
            }
        }
        Some(out)
    }
}

/// A bounds-checked view of the file for parsing records.
struct Cursor<'a> {
    data: &'a [u8],
}

impl<'a> Cursor<'a> {
    fn byte(&self, at: usize) -> Option<u8> {
        self.data.get(at).copied()
    }
    fn bytes(&self, at: usize, len: usize) -> Option<&'a [u8]> {
        self.data.get(at..at.checked_add(len)?)
    }
}

/// Parses the parameter section at `offset` (the start of its block). The list ends at a zero
/// name length or group number, at a zero next-record offset, or where the next record would
/// start inside the data section at `data_offset` (a corrupt last offset, seen in real files).
pub(crate) fn parse<'a>(
    data: &'a [u8],
    offset: usize,
    data_offset: Option<usize>,
    limits: &Limits,
    warnings: &mut Warnings,
) -> Result<Parameters<'a>, ReadError> {
    let cur = Cursor { data };
    let (prefix, processor) = read_prefix(&cur, offset, warnings)?;
    let declared_end = offset + usize::from(prefix[2]).max(1) * spec::BLOCK_SIZE;
    let mut records: Vec<Record<'a>> = Vec::new();
    let mut pos = offset + 4;
    let mut end = pos;
    let mut warned_past = false;
    while let Some((name_len, id)) = record_start(&cur, pos, warnings) {
        if records.len() >= limits.max_parameter_records {
            return Err(ReadError::LimitExceeded {
                what: "parameter records",
                requested: records.len() as u64 + 1,
                limit: limits.max_parameter_records as u64,
            });
        }
        if pos >= declared_end && !warned_past {
            warned_past = true;
            warnings.push(
                WarningCode::ParametersPastBlockCount,
                format!(
                    "parameter records continue past the {} block(s) the section declares",
                    prefix[2]
                ),
                Some(pos),
            );
        }
        let head = read_head(&cur, pos, name_len, processor)?;
        let (mut record, fields_end) = if id < 0 {
            read_group(&cur, &head, id, warnings)?
        } else {
            read_parameter(&cur, &head, id, processor, warnings)?
        };
        end = head.next_pos.unwrap_or(fields_end).min(data.len());
        let span = span_mut(&mut record);
        span.end = end;
        span.fields_end = fields_end.min(data.len());
        records.push(record);
        match head.next_pos {
            Some(np) if data_offset.is_some_and(|d| np >= d && pos < d) => {
                end = stop_at_data(
                    &mut records,
                    &head,
                    np,
                    fields_end.min(data.len()),
                    warnings,
                );
                break;
            }
            Some(np) => pos = np,
            None => break,
        }
    }
    check_duplicates(&records, warnings);
    Ok(Parameters {
        offset,
        prefix,
        records,
        end: end.max(offset + 4),
        processor,
    })
}

/// The section's 4-byte prefix and the processor its byte 3 names; warns on a byte 1 that is
/// neither the key (0x50) nor 0.
fn read_prefix(
    cur: &Cursor<'_>,
    offset: usize,
    warnings: &mut Warnings,
) -> Result<([u8; 4], Processor), ReadError> {
    let prefix: [u8; 4] = cur
        .bytes(offset, 4)
        .and_then(|b| b.try_into().ok())
        .ok_or_else(|| {
            ReadError::at(
                offset,
                Malformed::UnexpectedEof {
                    what: "the parameter section's 4-byte prefix",
                    needed: 4,
                },
            )
        })?;
    let processor = Processor::from_code(prefix[3]).ok_or_else(|| {
        ReadError::at(offset + 3, Malformed::UnknownProcessor { found: prefix[3] })
    })?;
    if prefix[1] != spec::KEY && prefix[1] != 0 {
        warnings.push(
            WarningCode::ParameterKey,
            format!(
                "parameter section byte 1 is {:#04x}, expected 0x50",
                prefix[1]
            ),
            Some(offset + 1),
        );
    }
    Ok((prefix, processor))
}

/// The signed name length and group number of the record at `pos`, or `None` where the list
/// ends: a zero in either, or the end of the file (warned: no last record).
fn record_start(cur: &Cursor<'_>, pos: usize, warnings: &mut Warnings) -> Option<(i8, i8)> {
    let (Some(len_byte), Some(id_byte)) = (cur.byte(pos), cur.byte(pos + 1)) else {
        warnings.push(
            WarningCode::ParametersUnterminated,
            "the parameter list runs to the end of the file without a last record",
            Some(pos),
        );
        return None;
    };
    let (name_len, id) = (len_byte as i8, id_byte as i8);
    // A zero name length or group number ends the list.
    (name_len != 0 && id != 0).then_some((name_len, id))
}

/// What every record starts with: its name and where the next record is.
#[derive(Clone, Copy, Debug)]
struct Head<'a> {
    /// The record's first byte.
    pos: usize,
    /// The name's bytes.
    name: &'a [u8],
    /// Whether the name length was negative.
    locked: bool,
    /// Where the next-record offset is.
    off_at: usize,
    /// Where the record's data (a group's description) begins.
    body: usize,
    /// Where the next record starts; `None` for a zero offset, which ends the list.
    next_pos: Option<usize>,
}

impl Head<'_> {
    /// The record does not fit the file.
    fn truncated(&self) -> ReadError {
        truncated(self.pos, self.name)
    }
}

/// A record that runs past the end of the file, named as far as it could be read.
fn truncated(pos: usize, name: &[u8]) -> ReadError {
    ReadError::at(
        pos,
        Malformed::RecordTruncated {
            name: trim_text(name),
        },
    )
}

/// Reads the name and the next-record offset, which must move forward.
fn read_head<'a>(
    cur: &Cursor<'a>,
    pos: usize,
    name_len: i8,
    processor: Processor,
) -> Result<Head<'a>, ReadError> {
    let n = usize::from(name_len.unsigned_abs());
    let name = cur.bytes(pos + 2, n).ok_or_else(|| truncated(pos, b""))?;
    let off_at = pos + 2 + n;
    let next = cur
        .bytes(off_at, 2)
        .map(|b| processor.i16([b[0], b[1]]))
        .ok_or_else(|| truncated(pos, name))?;
    let body = off_at + 2;
    let next_pos = if next == 0 {
        None
    } else {
        let np = off_at as i64 + i64::from(next);
        if np < body as i64 {
            return Err(ReadError::at(off_at, Malformed::OffsetNotForward { next }));
        }
        Some(np as usize)
    };
    Ok(Head {
        pos,
        name,
        locked: name_len < 0,
        off_at,
        body,
        next_pos,
    })
}

/// A span starting at `start`, its ends set once the record is read.
fn open_span(start: usize) -> Span {
    Span {
        start,
        end: 0,
        fields_end: 0,
    }
}

fn span_mut<'r>(r: &'r mut Record<'_>) -> &'r mut Span {
    match r {
        Record::Group(g) => &mut g.span,
        Record::Parameter(p) => &mut p.span,
    }
}

/// A group record (negative number `id`): its description. Returns it with its fields' end.
fn read_group<'a>(
    cur: &Cursor<'a>,
    head: &Head<'a>,
    id: i8,
    warnings: &mut Warnings,
) -> Result<(Record<'a>, usize), ReadError> {
    let (description, fields_end) =
        read_description(cur, head.body, head.next_pos, head.name, warnings)
            .ok_or_else(|| head.truncated())?;
    let group = Group {
        span: open_span(head.pos),
        id: id.unsigned_abs(),
        name: head.name,
        locked: head.locked,
        description,
    };
    Ok((Record::Group(group), fields_end))
}

/// A parameter record (of group `id`): type, dimensions, data and description; data running
/// into the next record is warned. Returns it with its fields' end.
fn read_parameter<'a>(
    cur: &Cursor<'a>,
    head: &Head<'a>,
    id: i8,
    processor: Processor,
    warnings: &mut Warnings,
) -> Result<(Record<'a>, usize), ReadError> {
    let body = head.body;
    let type_byte = cur.byte(body).ok_or_else(|| head.truncated())? as i8;
    let data_type = DataType::from_code(type_byte)
        .ok_or_else(|| ReadError::at(body, Malformed::BadDataType { found: type_byte }))?;
    let ndims = usize::from(cur.byte(body + 1).ok_or_else(|| head.truncated())?);
    let dims = cur.bytes(body + 2, ndims).ok_or_else(|| head.truncated())?;
    let count = dims
        .iter()
        .try_fold(1usize, |acc, &d| acc.checked_mul(usize::from(d)))
        .ok_or_else(|| head.truncated())?;
    let size = count
        .checked_mul(data_type.size())
        .ok_or_else(|| head.truncated())?;
    let data_offset = body + 2 + ndims;
    let pdata = cur
        .bytes(data_offset, size)
        .ok_or_else(|| head.truncated())?;
    let after = data_offset + size;
    if let Some(np) = head.next_pos {
        if after > np {
            warnings.push(
                WarningCode::ParameterCorrupt,
                format!(
                    "parameter {:?} holds {} data bytes, running {} bytes into the next record",
                    trim_text(head.name),
                    size,
                    after - np
                ),
                Some(head.pos),
            );
        }
    }
    let (description, fields_end) =
        read_description(cur, after, head.next_pos, head.name, warnings)
            .ok_or_else(|| head.truncated())?;
    let parameter = Parameter {
        span: open_span(head.pos),
        group_id: id as u8,
        name: head.name,
        locked: head.locked,
        data_type,
        dims,
        data: pdata,
        description,
        data_offset,
        processor,
    };
    Ok((Record::Parameter(parameter), fields_end))
}

/// The last record points to a next record at `np`, inside the data section: warns, ends the
/// last record at its own fields (`fields_end`) and returns that as the list's end.
fn stop_at_data(
    records: &mut [Record<'_>],
    head: &Head<'_>,
    np: usize,
    fields_end: usize,
    warnings: &mut Warnings,
) -> usize {
    warnings.push(WarningCode::ParameterCorrupt, format!(
            "the record {:?} points to a next record at byte {np}, inside the data section; the parameter list ends there",
            trim_text(head.name)
        ), Some(head.off_at));
    if let Some(last) = records.last_mut() {
        let span = span_mut(last);
        span.end = fields_end.max(span.start);
    }
    fields_end
}

/// Reads a description (length byte, then text) at `at`; tolerates a missing length byte when
/// the next record starts there (a known OptiTrack fault). Returns the text and the end of the
/// record's fields.
fn read_description<'a>(
    cur: &Cursor<'a>,
    at: usize,
    next_pos: Option<usize>,
    name: &[u8],
    warnings: &mut Warnings,
) -> Option<(&'a [u8], usize)> {
    if next_pos.is_some_and(|np| at >= np) {
        warnings.push(
            WarningCode::DescriptionTruncated,
            format!(
                "record {:?} has no description length byte before the next record",
                trim_text(name)
            ),
            Some(at),
        );
        return Some((&[], at));
    }
    let len = usize::from(cur.byte(at)?);
    let mut len = len;
    if let Some(np) = next_pos {
        if at + 1 + len > np {
            warnings.push(
                WarningCode::DescriptionTruncated,
                format!(
                    "the description of {:?} runs into the next record; cut at it",
                    trim_text(name)
                ),
                Some(at),
            );
            len = np - at - 1;
        }
    }
    let text = match cur.bytes(at + 1, len) {
        Some(t) => t,
        None => {
            warnings.push(
                WarningCode::DescriptionTruncated,
                format!(
                    "the description of {:?} runs past the end of the file",
                    trim_text(name)
                ),
                Some(at),
            );
            cur.data.get(at + 1..).unwrap_or(&[])
        }
    };
    Some((text, at + 1 + text.len()))
}

fn check_duplicates(records: &[Record<'_>], warnings: &mut Warnings) {
    use std::collections::HashMap;
    let mut groups: HashMap<Vec<u8>, usize> = HashMap::new();
    let mut params: HashMap<(u8, Vec<u8>), usize> = HashMap::new();
    let mut group_ids: HashMap<u8, usize> = HashMap::new();
    for r in records {
        match r {
            Record::Group(g) => {
                *groups
                    .entry(trim_bytes(g.name).to_ascii_uppercase())
                    .or_default() += 1;
                *group_ids.entry(g.id).or_default() += 1;
            }
            Record::Parameter(p) => {
                *params
                    .entry((p.group_id, trim_bytes(p.name).to_ascii_uppercase()))
                    .or_default() += 1;
            }
        }
    }
    let dup_groups = groups.values().filter(|&&n| n > 1).count();
    let dup_params: usize = params.values().filter(|&&n| n > 1).map(|n| n - 1).sum();
    if dup_groups > 0 {
        let mut names: Vec<String> = groups
            .iter()
            .filter(|(_, &n)| n > 1)
            .map(|(k, _)| trim_text(k))
            .collect();
        names.sort();
        warnings.push(WarningCode::Duplicate, format!(
                "{dup_groups} group name(s) appear more than once ({}); all are kept, the first is used",
                names.join(", ")
            ), None);
    }
    if dup_params > 0 {
        warnings.push(WarningCode::Duplicate, format!(
                "{dup_params} duplicate parameter record(s); all are kept in file order, the first is used"
            ), None);
    }
    let orphans = params
        .keys()
        .filter(|(id, _)| !group_ids.contains_key(id))
        .count();
    if orphans > 0 {
        warnings.push(
            WarningCode::OrphanParameter,
            format!("{orphans} parameter(s) belong to no group"),
            None,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Warning;

    fn run(data: &[u8]) -> (Result<Parameters<'_>, ReadError>, Vec<Warning>) {
        let mut warnings = Warnings::new();
        let r = parse(data, 0, None, &Limits::default(), &mut warnings);
        (r, warnings.into_vec())
    }

    #[rustfmt::skip]
    const MINIMAL: &[u8] = &[
        // Section prefix.
        1, 0x50,                    // first-block pointer, key
        1,                          // one block
        84,                         // processor: Intel
        // Group POINT, number 1.
        5, (-1i8) as u8,            // name length 5, group number -1
        b'P', b'O', b'I', b'N', b'T',
        3, 0,                       // next record 3 bytes past this field
        0,                          // empty description
        // POINT:USED, int16 scalar 7, the last record.
        4, 1,                       // name length 4, group 1
        b'U', b'S', b'E', b'D',
        0, 0,                       // next: 0, the last record
        2, 0,                       // int16, no dimensions
        7, 0,                       // 7
        1, b'n',                    // description "n"
    ];

    #[test]
    fn minimal_section() {
        let (r, warnings) = run(MINIMAL);
        let p = r.expect("parses");
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(p.processor, Processor::Intel);
        assert_eq!(p.prefix, [1, 0x50, 1, 84]);
        assert_eq!(p.records.len(), 2);
        match &p.records[0] {
            Record::Group(g) => {
                assert_eq!((g.id, g.name, g.locked), (1, &b"POINT"[..], false));
                assert_eq!(
                    g.span,
                    Span {
                        start: 4,
                        end: 14,
                        fields_end: 14
                    }
                );
            }
            other => panic!("{other:?}"),
        }
        match &p.records[1] {
            Record::Parameter(q) => {
                assert_eq!(
                    (q.group_id, q.name, q.data_type),
                    (1, &b"USED"[..], DataType::Int16)
                );
                assert_eq!((q.dims, q.data, q.data_offset), (&[][..], &[7, 0][..], 24));
                assert_eq!(
                    q.span,
                    Span {
                        start: 14,
                        end: 28,
                        fields_end: 28
                    }
                );
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(p.end, MINIMAL.len());
        assert_eq!(
            p.get("point", "used").and_then(|q| q.first_count()),
            Some(7)
        );
    }

    #[test]
    fn truncated_record_names_its_start() {
        // Cut inside POINT:USED's data: the error is at the record's first byte (14).
        let (r, _) = run(&MINIMAL[..25]);
        match r {
            Err(ReadError::Malformed {
                offset: 14,
                kind: Malformed::RecordTruncated { name },
            }) => assert_eq!(name, "USED"),
            other => panic!("{other:?}"),
        }
        // Cut inside the name: the name is unknown.
        let (r, _) = run(&MINIMAL[..17]);
        assert!(matches!(
            r,
            Err(ReadError::Malformed { offset: 14, kind: Malformed::RecordTruncated { ref name } })
                if name.is_empty()
        ));
    }

    #[test]
    fn short_prefix_and_unknown_processor() {
        let (r, _) = run(&MINIMAL[..3]);
        assert!(matches!(
            r,
            Err(ReadError::Malformed {
                offset: 0,
                kind: Malformed::UnexpectedEof { needed: 4, .. }
            })
        ));
        let mut bad = MINIMAL.to_vec();
        bad[3] = 83;
        let (r, _) = run(&bad);
        assert!(matches!(
            r,
            Err(ReadError::Malformed {
                offset: 3,
                kind: Malformed::UnknownProcessor { found: 83 }
            })
        ));
    }

    #[test]
    fn next_pointer_past_the_end() {
        let mut data = MINIMAL.to_vec();
        data[20] = 100; // POINT:USED's next: byte 20 + 100, past the 28-byte file
        let (r, warnings) = run(&data);
        let p = r.expect("the records read are kept");
        assert_eq!(p.records.len(), 2);
        assert_eq!(p.records[1].span().end, data.len());
        assert_eq!(p.end, data.len());
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert_eq!(warnings[0].code, WarningCode::ParametersUnterminated);
        assert_eq!(warnings[0].offset, Some(120));
    }

    #[test]
    fn backward_next_pointer() {
        let mut data = MINIMAL.to_vec();
        data[11] = 1; // POINT's next: 1, before its own body
        let (r, _) = run(&data);
        assert!(matches!(
            r,
            Err(ReadError::Malformed {
                offset: 11,
                kind: Malformed::OffsetNotForward { next: 1 }
            })
        ));
    }

    #[test]
    fn record_limit() {
        let limits = Limits {
            max_parameter_records: 1,
            ..Limits::default()
        };
        let mut warnings = Warnings::new();
        let r = parse(MINIMAL, 0, None, &limits, &mut warnings);
        assert!(matches!(
            r,
            Err(ReadError::LimitExceeded {
                requested: 2,
                limit: 1,
                ..
            })
        ));
    }

    /// The warning codes, in order.
    fn codes(warnings: &[Warning]) -> Vec<WarningCode> {
        warnings.iter().map(|w| w.code).collect()
    }

    #[rustfmt::skip]
    const TWO_GROUPS: &[u8] = &[
        1, 0x50, 1, 84,                 // prefix: one block, Intel
        // 4: group POINT, number 1, locked: both bytes negative.
        (-5i8) as u8, (-1i8) as u8,
        b'P', b'O', b'I', b'N', b'T',
        6, 0,                           // 11: next at 11 + 6 = 17
        3, b'p', b't', b's',            // description "pts"
        // 17: POINT:LABELS, locked, 4 × 2 characters.
        (-6i8) as u8, 1,
        b'L', b'A', b'B', b'E', b'L', b'S',
        15, 0,                          // 25: next at 25 + 15 = 40
        (-1i8) as u8, 2, 4, 2,          // char, two dimensions: 4 × 2
        b'L', b'F', b'I', b'N', b'R', b'F', b'I', b'N',
        0,                              // no description
        // 40: group ANALOG, number 2, unlocked.
        6, (-2i8) as u8,
        b'A', b'N', b'A', b'L', b'O', b'G',
        3, 0,                           // 48: next at 51
        0,
        // 51: ANALOG:SCALE, float [2] = 0.5, -1.0, the last record.
        5, 2,
        b'S', b'C', b'A', b'L', b'E',
        0, 0,                           // 58: next 0, the last record
        4, 1, 2,                        // float, one dimension: 2
        0x00, 0x00, 0x00, 0x3f,         // 0.5
        0x00, 0x00, 0x80, 0xbf,         // -1.0
        0,
    ];

    #[test]
    fn groups_parameters_and_locked_records() {
        let (r, warnings) = run(TWO_GROUPS);
        let p = r.expect("parses");
        assert!(warnings.is_empty(), "{warnings:?}");
        let groups: Vec<(u8, String, bool)> = p
            .groups()
            .map(|g| (g.id, g.name_lossy(), g.locked))
            .collect();
        assert_eq!(
            groups,
            [
                (1, "POINT".to_string(), true),
                (2, "ANALOG".to_string(), false)
            ]
        );
        assert_eq!(
            p.group("point").map(|g| g.description_lossy()),
            Some("pts".into())
        );
        let labels = p.get("POINT", "LABELS").expect("POINT:LABELS");
        assert!(labels.locked);
        assert_eq!(
            (labels.data_type, labels.dims),
            (DataType::Char, &[4, 2][..])
        );
        assert_eq!(labels.strings(), Some(vec!["LFIN".into(), "RFIN".into()]));
        assert_eq!(
            labels.span,
            Span {
                start: 17,
                end: 40,
                fields_end: 40
            }
        );
        let scale = p.get("analog", "scale").expect("ANALOG:SCALE");
        assert!(!scale.locked);
        assert_eq!(scale.f32s(), Some(vec![0.5, -1.0]));
        assert_eq!(scale.element_count(), 2);
        assert_eq!(scale.data_offset, 63);
        assert_eq!(p.parameters_of(2).count(), 1);
        assert_eq!(p.group_name(2), Some(&b"ANALOG"[..]));
        assert_eq!(p.owning_group_id("ANALOG"), Some(2));
        assert!(p.get("POINT", "SCALE").is_none());
        assert_eq!(p.end, TWO_GROUPS.len());
    }

    #[rustfmt::skip]
    const GAP: &[u8] = &[
        1, 0x50, 1, 84,
        // 4: group G, number 1; its next-record offset skips three bytes of padding.
        1, (-1i8) as u8, b'G',
        6, 0,                           // 7: next at 7 + 6 = 13
        0,                              // 9: no description; the fields end at 10
        0xaa, 0xbb, 0xcc,               // 10: not a record
        // 13: G:P, byte scalar 42, the last record.
        1, 1, b'P',
        0, 0,
        1, 0, 42,                       // byte, no dimensions, 42
        0,
    ];

    #[test]
    fn chained_offsets_are_followed_past_padding() {
        let (r, warnings) = run(GAP);
        let p = r.expect("parses");
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(p.records.len(), 2);
        assert_eq!(
            p.records[0].span(),
            Span {
                start: 4,
                end: 13,
                fields_end: 10
            }
        );
        assert!(!p.records[0].span().overlaps_next());
        assert_eq!(
            p.records[1].span(),
            Span {
                start: 13,
                end: 22,
                fields_end: 22
            }
        );
        assert_eq!(p.get("G", "P").and_then(|q| q.first_count()), Some(42));
    }

    #[test]
    fn a_next_pointer_into_the_data_section_ends_the_list() {
        // POINT:USED (at 14, offset field at 20) points to byte 600, past the data start (512).
        let mut data = MINIMAL.to_vec();
        data[20..22].copy_from_slice(&580u16.to_le_bytes());
        data.resize(700, 0);
        let mut warnings = Warnings::new();
        let p = parse(&data, 0, Some(512), &Limits::default(), &mut warnings).expect("parses");
        let warnings = warnings.into_vec();
        assert_eq!(codes(&warnings), [WarningCode::ParameterCorrupt]);
        assert_eq!(warnings[0].offset, Some(20));
        assert!(
            warnings[0].message.contains("byte 600"),
            "{}",
            warnings[0].message
        );
        assert_eq!(p.records.len(), 2);
        // The last record ends at its own fields, and so does the list.
        assert_eq!(
            p.records[1].span(),
            Span {
                start: 14,
                end: 28,
                fields_end: 28
            }
        );
        assert_eq!(p.end, 28);
    }

    #[test]
    fn a_zero_name_length_or_group_number_ends_the_list() {
        for zero in [0, 1] {
            // A record after the group, its first or second byte zero: the list ends there.
            let mut data = MINIMAL[..14].to_vec();
            data.extend([4, 1, b'U', b'S', b'E', b'D', 0, 0, 2, 0, 7, 0, 0]);
            data[14 + zero] = 0;
            let (r, warnings) = run(&data);
            let p = r.expect("parses");
            assert!(warnings.is_empty(), "{warnings:?}");
            assert_eq!(p.records.len(), 1);
            assert_eq!(p.end, 14);
        }
        // Without any record or terminator: the list runs to the end of the file, warned.
        let (r, warnings) = run(&MINIMAL[..14]);
        assert_eq!(r.expect("parses").records.len(), 1);
        assert_eq!(codes(&warnings), [WarningCode::ParametersUnterminated]);
        assert_eq!(warnings[0].offset, Some(14));
    }

    #[test]
    fn descriptions_cut_short_are_warned_and_kept() {
        // POINT's next offset (at 11) is 2: the next record starts where its description
        // length byte should be (a known OptiTrack fault).
        #[rustfmt::skip]
        let missing: &[u8] = &[
            1, 0x50, 1, 84,
            5, (-1i8) as u8, b'P', b'O', b'I', b'N', b'T',
            2, 0,                       // 11: next at 13, no room for a description
            4, 1, b'U', b'S', b'E', b'D', 0, 0, 2, 0, 7, 0, 0,
        ];
        let (r, warnings) = run(missing);
        let p = r.expect("parses");
        assert_eq!(codes(&warnings), [WarningCode::DescriptionTruncated]);
        assert_eq!(warnings[0].offset, Some(13));
        assert_eq!(p.group("POINT").map(|g| g.description), Some(&[][..]));
        assert_eq!(
            p.get("POINT", "USED").and_then(|q| q.first_count()),
            Some(7)
        );

        // A description length of 9 where the next record starts 3 bytes on: cut at it.
        #[rustfmt::skip]
        let long: &[u8] = &[
            1, 0x50, 1, 84,
            5, (-1i8) as u8, b'P', b'O', b'I', b'N', b'T',
            5, 0,                       // 11: next at 16
            9, b'a', b'b',              // 13: length 9, but only "ab" before the next record
            4, 1, b'U', b'S', b'E', b'D', 0, 0, 2, 0, 7, 0, 0,
        ];
        let (r, warnings) = run(long);
        let p = r.expect("parses");
        assert_eq!(codes(&warnings), [WarningCode::DescriptionTruncated]);
        assert!(warnings[0].message.contains("runs into the next record"));
        assert_eq!(p.group("POINT").map(|g| g.description), Some(&b"ab"[..]));
        assert_eq!(p.records[1].span().start, 16);

        // The last record's description runs past the end of the file: what is there is kept.
        let mut cut = MINIMAL.to_vec();
        *cut.last_mut().expect("a byte") = b'x';
        cut[26] = 5; // "n" becomes a 5-byte description, of which one byte is there
        let (r, warnings) = run(&cut);
        let p = r.expect("parses");
        assert_eq!(codes(&warnings), [WarningCode::DescriptionTruncated]);
        assert!(warnings[0].message.contains("past the end of the file"));
        assert_eq!(
            p.get("POINT", "USED").map(|q| q.description),
            Some(&b"x"[..])
        );
    }

    #[test]
    fn data_running_into_the_next_record_is_warned() {
        // G:A claims 4 bytes of data, but the next record starts after 2 of them; its
        // description length byte would be inside that record too.
        #[rustfmt::skip]
        let data: &[u8] = &[
            1, 0x50, 1, 84,
            1, (-1i8) as u8, b'G', 3, 0, 0, // 4: group G, next at 7 + 3 = 10
            1, 1, b'A',                     // 10: G:A
            7, 0,                           // 13: next at 20
            1, 1, 4,                        // 15: bytes, one dimension: 4
            9, 9,                           // 18: two data bytes, then the next record
            1, 1, b'B', 0, 0, 1, 0, 5, 0,   // 20: G:B = 5, the last record
        ];
        let (r, warnings) = run(data);
        let p = r.expect("parses");
        assert_eq!(
            codes(&warnings),
            [
                WarningCode::ParameterCorrupt,
                WarningCode::DescriptionTruncated
            ]
        );
        assert_eq!(warnings[0].offset, Some(10));
        assert_eq!(warnings[1].offset, Some(22));
        let a = p.get("G", "A").expect("G:A");
        assert_eq!(a.data, [9, 9, 1, 1]);
        assert!(a.span.overlaps_next());
        assert_eq!(
            a.span,
            Span {
                start: 10,
                end: 20,
                fields_end: 22
            }
        );
        assert_eq!(p.get("G", "B").and_then(|q| q.first_count()), Some(5));
    }

    #[test]
    fn duplicates_and_orphans_are_warned_and_kept() {
        #[rustfmt::skip]
        let data: &[u8] = &[
            1, 0x50, 1, 84,
            1, (-1i8) as u8, b'G', 3, 0, 0,     // 4: group G, number 1
            1, (-2i8) as u8, b'G', 3, 0, 0,     // 10: group G again, number 2
            1, 1, b'A', 6, 0, 1, 0, 1, 0,       // 16: G:A = 1
            1, 1, b'A', 6, 0, 1, 0, 2, 0,       // 25: G:A = 2, a duplicate
            1, 9, b'O', 0, 0, 1, 0, 3, 0,       // 34: a parameter of group 9, which is not there
        ];
        let (r, warnings) = run(data);
        let p = r.expect("parses");
        assert_eq!(
            codes(&warnings),
            [
                WarningCode::Duplicate,
                WarningCode::Duplicate,
                WarningCode::OrphanParameter
            ]
        );
        assert!(warnings.iter().all(|w| w.offset.is_none()));
        assert_eq!(p.records.len(), 5);
        // The first of each is used.
        assert_eq!(p.get("G", "A").and_then(|q| q.first_count()), Some(1));
        assert_eq!(p.group("G").map(|g| g.id), Some(1));
    }

    #[test]
    fn prefix_key_and_block_count_are_warned() {
        // Byte 1 neither 0x50 nor 0, and a first record that runs past the one block declared.
        let mut data = vec![1, 0x12, 1, 84];
        data.extend([1, (-1i8) as u8, b'G']);
        let body_len = 1 + 1 + 2 + 600; // bytes, two dimensions: 200 × 3
        let next = 2 + body_len + 1;
        data.extend((next as u16).to_le_bytes());
        data.extend([1, 2, 200, 3]);
        data.extend([0u8; 600]);
        data.push(0);
        let second = data.len();
        data.extend([1, 1, b'P', 0, 0, 1, 0, 7, 0]);
        let (r, warnings) = run(&data);
        let p = r.expect("parses");
        assert_eq!(
            codes(&warnings),
            [
                WarningCode::ParameterKey,
                WarningCode::ParametersPastBlockCount
            ]
        );
        assert_eq!(warnings[0].offset, Some(1));
        assert_eq!(warnings[1].offset, Some(second as u64));
        assert_eq!(p.block_count(), 1);
        assert_eq!(p.records.len(), 2);
    }

    #[test]
    fn an_unknown_data_type_is_an_error_at_its_byte() {
        let mut data = MINIMAL.to_vec();
        data[22] = 3; // POINT:USED's type byte
        let (r, _) = run(&data);
        assert!(matches!(
            r,
            Err(ReadError::Malformed {
                offset: 22,
                kind: Malformed::BadDataType { found: 3 }
            })
        ));
    }

    #[test]
    fn big_endian_offsets_and_values() {
        #[rustfmt::skip]
        let data: &[u8] = &[
            1, 0x50, 1, 86,                 // MIPS
            5, (-1i8) as u8, b'P', b'O', b'I', b'N', b'T',
            0, 3,                           // next 3, big-endian
            0,
            4, 1, b'U', b'S', b'E', b'D',
            0, 0,
            2, 0, 0x01, 0x2c,               // int16 300, big-endian
            0,
        ];
        let (r, warnings) = run(data);
        let p = r.expect("parses");
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(p.processor, Processor::Mips);
        assert_eq!(
            p.get("POINT", "USED").and_then(|q| q.i16s()),
            Some(vec![300])
        );
    }
}
