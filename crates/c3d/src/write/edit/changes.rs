//! The parameter records an edit changes: new values, counts, labels and per-channel entries,
//! and the output list of records (the input's bytes where untouched, new ones elsewhere).

use crate::encoding::Processor;
use crate::error::WriteError;
use crate::model::Value;
use crate::read::file::C3dFile;
use crate::read::params::{DataType, Parameter, Record};
use crate::record::{self, RecordFields};
use crate::spec;
use crate::text::{name_eq, trim_text};
use crate::write::encode_value;

/// A parameter record in the output: the input's bytes, or new ones.
pub(super) enum Out<'a> {
    Original {
        bytes: &'a [u8],
        /// Where the next-record offset sits within `bytes`, and whether it was zero.
        next_at: usize,
        was_last: bool,
    },
    New(Vec<u8>),
}

impl Out<'_> {
    /// Whether, as the last record, it ends the list by itself: new records are written with a
    /// zero next-record offset there, copies only when the input's was zero.
    pub(super) fn ends_list(&self) -> bool {
        match self {
            Out::Original { was_last, .. } => *was_last,
            Out::New(_) => true,
        }
    }

    pub(super) fn len(&self) -> usize {
        match self {
            Out::Original { bytes, .. } => bytes.len(),
            Out::New(b) => b.len(),
        }
    }

    /// The record's bytes, with the next-record offset made to point past it (or zero for the
    /// last record when the input's last record was zero too).
    pub(super) fn finish(self, last: bool, processor: Processor) -> Vec<u8> {
        match self {
            Out::Original {
                bytes,
                next_at,
                was_last,
            } => {
                // Point the offset at the record's own end: the same bytes for a sound record,
                // and a fix for one cut short at the data section or followed by additions.
                let mut out = bytes.to_vec();
                if !(was_last && last) && out.len() >= next_at + 2 {
                    let next = (out.len() - next_at) as u16;
                    out[next_at..next_at + 2].copy_from_slice(&processor.put_u16(next));
                }
                out
            }
            Out::New(mut out) => {
                let n = usize::from((out[0] as i8).unsigned_abs());
                let next_at = 2 + n;
                let next = if last {
                    0
                } else {
                    (out.len() - next_at) as u16
                };
                out[next_at..next_at + 2].copy_from_slice(&processor.put_u16(next));
                out
            }
        }
    }
}

/// New values for parameter records, by record index, and records to add.
pub(super) struct Changes {
    pub(super) replaced: Vec<Option<Vec<u8>>>,
    pub(super) added: Vec<(String, Vec<u8>)>,
    pub(super) touched: bool,
}

impl Changes {
    pub(super) fn new(file: &C3dFile<'_>) -> Changes {
        Changes {
            replaced: vec![None; file.parameters().records.len()],
            added: Vec::new(),
            touched: false,
        }
    }

    pub(super) fn is_empty(&self) -> bool {
        !self.touched
    }

    pub(super) fn index_of(file: &C3dFile<'_>, group: &str, name: &str) -> Option<usize> {
        // The record the reader resolves `group:name` to, so an edit changes what is read.
        let params = file.parameters();
        let start = params.get(group, name)?.span.start;
        params.records.iter().position(|r| r.span().start == start)
    }

    pub(super) fn param<'r>(file: &'r C3dFile<'_>, i: usize) -> Option<&'r Parameter<'r>> {
        match file.parameters().records.get(i) {
            Some(Record::Parameter(param)) => Some(param),
            _ => None,
        }
    }

    /// Replaces record `i`'s data (type, dims, bytes already in the file's encoding) unless
    /// they are what it holds.
    pub(super) fn replace_raw(
        &mut self,
        file: &C3dFile<'_>,
        i: usize,
        ty: DataType,
        dims: &[u8],
        raw: &[u8],
    ) -> Result<(), WriteError> {
        let Some(param) = Self::param(file, i) else {
            return Ok(());
        };
        if param.data_type == ty && param.dims == dims && param.data == raw {
            return Ok(());
        }
        let mut body = vec![ty.code() as u8, dims.len() as u8];
        body.extend_from_slice(dims);
        body.extend_from_slice(raw);
        self.replaced[i] = Some(record_bytes(
            param.locked,
            param.group_id as i8,
            param.name,
            &body,
            param.description,
            file.processor(),
        )?);
        self.touched = true;
        Ok(())
    }

    pub(super) fn replace_value(
        &mut self,
        file: &C3dFile<'_>,
        i: usize,
        v: &Value,
    ) -> Result<(), WriteError> {
        let Some(param) = Self::param(file, i) else {
            return Ok(());
        };
        let mut enc = Vec::new();
        encode_value(&mut enc, &param.name_lossy(), v, file.processor())?;
        let dims_len = usize::from(enc[1]);
        let (dims, raw) = enc[2..].split_at(dims_len);
        self.replace_raw(file, i, v.data_type(), dims, raw)
    }

    /// Sets a parameter: the first `group:name`, or a new record at the end of its group (a new
    /// group at the end of the section when there is none).
    pub(super) fn set(
        &mut self,
        file: &C3dFile<'_>,
        group: &str,
        name: &str,
        v: &Value,
    ) -> Result<(), WriteError> {
        if let Some(i) = Self::index_of(file, group, name) {
            return self.replace_value(file, i, v);
        }
        let params = file.parameters();
        let id = match params.owning_group_id(group) {
            Some(id) => id,
            None => {
                // A number no group and no (orphan) parameter has, so the new group adopts none.
                let id = record::free_group_id(params.records.iter().map(|r| match r {
                    Record::Group(g) => g.id,
                    Record::Parameter(param) => param.group_id,
                }));
                if !self
                    .added
                    .iter()
                    .any(|(g, _)| g.eq_ignore_ascii_case(group))
                {
                    let g = record_bytes(
                        false,
                        -(id as i8),
                        group.to_ascii_uppercase().as_bytes(),
                        &[],
                        b"",
                        file.processor(),
                    )?;
                    self.added.push((group.to_string(), g));
                }
                id
            }
        };
        let mut enc = Vec::new();
        encode_value(&mut enc, name, v, file.processor())?;
        let rec = record_bytes(
            false,
            id as i8,
            name.to_ascii_uppercase().as_bytes(),
            &enc,
            b"",
            file.processor(),
        )?;
        self.added.push((group.to_string(), rec));
        self.touched = true;
        Ok(())
    }

    pub(super) fn count(
        &mut self,
        file: &C3dFile<'_>,
        group: &str,
        name: &str,
        n: usize,
    ) -> Result<(), WriteError> {
        let Some(i) = Self::index_of(file, group, name) else {
            return Ok(());
        };
        let Some(param) = Self::param(file, i) else {
            return Ok(());
        };
        // The count in the parameter's own type and shape.
        let dims = param.dims.to_vec();
        let v = match param.data_type {
            DataType::Float => Value::Float {
                dims,
                data: vec![n as f32],
            },
            DataType::Byte => Value::Byte {
                dims,
                data: vec![u8::try_from(n).unwrap_or(u8::MAX)],
            },
            _ => Value::Int16 {
                dims,
                data: vec![u16::try_from(n).unwrap_or(u16::MAX) as i16],
            },
        };
        self.replace_value(file, i, &v)
    }

    pub(super) fn frame_count(
        &mut self,
        file: &C3dFile<'_>,
        first: u32,
        last: u32,
        count: usize,
    ) -> Result<(), WriteError> {
        if let Some(i) = Self::index_of(file, "POINT", "FRAMES") {
            let param = Self::param(file, i).map(|param| param.data_type);
            let v = match param {
                Some(DataType::Float) => Value::float(count as f32),
                _ => Value::int16(u16::try_from(count).unwrap_or(u16::MAX) as i16),
            };
            self.replace_value(file, i, &v)?;
        } else if first == 0 && last == 0 {
            // The header's 0..0 is ambiguous (one frame, or an empty range): say it is one.
            self.set(file, "POINT", "FRAMES", &Value::int16(1))?;
        }
        if let Some(i) = Self::index_of(file, "POINT", "LONG_FRAMES") {
            self.replace_value(file, i, &Value::float(count as f32))?;
        }
        let split =
            |v: u32| Value::int16s(vec![(v & 0xffff) as u16 as i16, (v >> 16) as u16 as i16]);
        let has_trial = Self::index_of(file, "TRIAL", "ACTUAL_START_FIELD").is_some();
        if has_trial || last > 65535 || count > 65535 {
            self.set(file, "TRIAL", "ACTUAL_START_FIELD", &split(first))?;
            self.set(file, "TRIAL", "ACTUAL_END_FIELD", &split(last))?;
        }
        Ok(())
    }

    pub(super) fn data_start(
        &mut self,
        file: &C3dFile<'_>,
        data_offset: usize,
    ) -> Result<(), WriteError> {
        let block = data_offset / spec::BLOCK_SIZE + 1;
        if let Some(i) = Self::index_of(file, "POINT", "DATA_START") {
            self.replace_value(
                file,
                i,
                &Value::int16(u16::try_from(block).unwrap_or(u16::MAX) as i16),
            )?;
        }
        Ok(())
    }

    pub(super) fn rotation_start(
        &mut self,
        file: &C3dFile<'_>,
        block: usize,
    ) -> Result<(), WriteError> {
        match Self::index_of(file, "ROTATION", "DATA_START") {
            Some(i) => self.replace_value(
                file,
                i,
                &Value::int16(u16::try_from(block).unwrap_or(u16::MAX) as i16),
            ),
            None => Ok(()),
        }
    }

    /// ROTATION:FRAMES counts 3-D frames or rotation samples; either way it follows the crop.
    pub(super) fn rotation_frames(
        &mut self,
        file: &C3dFile<'_>,
        count: usize,
    ) -> Result<(), WriteError> {
        let (Some(r), Some(i)) = (file.rotation(), Self::index_of(file, "ROTATION", "FRAMES"))
        else {
            return Ok(());
        };
        let old = Self::param(file, i)
            .and_then(|param| param.first_count())
            .unwrap_or(0) as usize;
        let new = if old == file.frame_count() * r.ratio && r.ratio > 1 {
            count * r.ratio
        } else {
            count
        };
        self.count(file, "ROTATION", "FRAMES", new)
    }

    /// Keeps the EVENT group's events whose frame lies in `first..=last`, filtering every EVENT
    /// parameter that has one entry per event.
    pub(super) fn events(
        &mut self,
        file: &C3dFile<'_>,
        first: u32,
        last: u32,
    ) -> Result<(), WriteError> {
        // In stored order (`file.events()` is in time order), to line up with the parameters.
        let stored = crate::read::events::stored(
            file.header(),
            file.parameters(),
            file.clock(),
            &mut crate::error::Warnings::new(),
        );
        let param_events: Vec<&crate::read::events::Event> = stored
            .iter()
            .filter(|e| e.source == crate::read::events::EventSource::Parameters)
            .collect();
        if param_events.is_empty() {
            return Ok(());
        }
        let keep: Vec<bool> = param_events
            .iter()
            .map(|e| e.frame >= i64::from(first) && e.frame <= i64::from(last))
            .collect();
        if keep.iter().all(|&k| k) {
            return Ok(());
        }
        let n = keep.len();
        let kept = keep.iter().filter(|&&k| k).count();
        let params = file.parameters();
        let Some(g) = params.group("EVENT") else {
            return Ok(());
        };
        let indices: Vec<usize> = params
            .records
            .iter()
            .enumerate()
            .filter_map(|(i, r)| match r {
                Record::Parameter(param) if param.group_id == g.id => Some(i),
                _ => None,
            })
            .collect();
        for i in indices {
            let Some(param) = Self::param(file, i) else {
                continue;
            };
            if name_eq(param.name, "USED") {
                self.count(file, "EVENT", "USED", kept)?;
                continue;
            }
            let Some(&last_dim) = param.dims.last() else {
                continue;
            };
            if usize::from(last_dim) != n {
                continue;
            }
            let stride = param.data.len() / n.max(1);
            let mut raw = Vec::with_capacity(stride * kept);
            for (k, chunk) in param.data.chunks_exact(stride.max(1)).enumerate() {
                if keep.get(k).copied().unwrap_or(true) {
                    raw.extend_from_slice(chunk);
                }
            }
            let mut dims = param.dims.to_vec();
            if let Some(d) = dims.last_mut() {
                *d = kept as u8;
            }
            self.replace_raw(file, i, param.data_type, &dims, &raw)?;
        }
        Ok(())
    }

    /// The records `NAME`, `NAME2` … of a group, in order.
    pub(super) fn continued(file: &C3dFile<'_>, group: &str, name: &str) -> Vec<usize> {
        let mut out = Vec::new();
        if let Some(i) = Self::index_of(file, group, name) {
            out.push(i);
        }
        for k in 2.. {
            match Self::index_of(file, group, &format!("{name}{k}")) {
                Some(i) => out.push(i),
                None => break,
            }
        }
        out
    }

    /// Rewrites a per-entry parameter (and its continuations `NAME2` …) along its last
    /// dimension: renames entries (character arrays, widened when a name is longer), then keeps
    /// the entries `keep` says; entries past `count` (spare labels) are kept.
    pub(super) fn entries(
        &mut self,
        file: &C3dFile<'_>,
        group: &str,
        name: &str,
        renames: &[(usize, String)],
        keep: &[bool],
        count: usize,
    ) -> Result<(), WriteError> {
        let recs = Self::continued(file, group, name);
        let mut entries: Vec<Vec<u8>> = Vec::new();
        let mut shapes = Vec::new();
        for &i in &recs {
            let Some(param) = Self::param(file, i) else {
                continue;
            };
            let Some(&n) = param.dims.last() else {
                continue;
            };
            let n = usize::from(n);
            let stride = param.data.len().checked_div(n).unwrap_or(0);
            for k in 0..n {
                entries.push(
                    param
                        .data
                        .get(k * stride..(k + 1) * stride)
                        .unwrap_or(&[])
                        .to_vec(),
                );
            }
            shapes.push((i, n));
        }
        let is_char = recs
            .first()
            .and_then(|&i| Self::param(file, i))
            .is_some_and(|param| param.data_type == DataType::Char);
        for (index, new_name) in renames {
            if !is_char {
                break;
            }
            if let Some(e) = entries.get_mut(*index) {
                *e = new_name.as_bytes().to_vec();
            }
        }
        let filtered: Vec<Vec<u8>> = entries
            .into_iter()
            .enumerate()
            .filter(|(k, _)| *k >= count || keep.get(*k).copied().unwrap_or(true))
            .map(|(_, e)| e)
            .collect();
        let mut it = filtered.into_iter();
        for (i, n) in shapes {
            let Some(param) = Self::param(file, i) else {
                continue;
            };
            let mut take: Vec<Vec<u8>> = it.by_ref().take(n).collect();
            let mut dims = param.dims.to_vec();
            if let Some(d) = dims.last_mut() {
                *d = take.len() as u8;
            }
            if is_char && dims.len() >= 2 {
                let width = take
                    .iter()
                    .map(Vec::len)
                    .max()
                    .unwrap_or(0)
                    .max(usize::from(dims[0]));
                if width > spec::MAX_STRING_ENTRY {
                    return Err(WriteError::EntryTooLong {
                        group: group.to_string(),
                        name: name.to_string(),
                        len: width,
                    });
                }
                dims[0] = width as u8;
                for e in &mut take {
                    e.resize(width, b' ');
                }
            }
            self.replace_raw(file, i, param.data_type, &dims, &take.concat())?;
        }
        Ok(())
    }

    /// The output records: originals (verbatim), replacements, and additions at the end of their
    /// groups.
    pub(super) fn output<'a>(&self, file: &'a C3dFile<'_>) -> Result<Vec<Out<'a>>, WriteError> {
        let params = file.parameters();
        let data = file.bytes();
        let mut out = Vec::with_capacity(params.records.len() + self.added.len());
        // Where each group's last record is, for additions.
        let mut last_of_group: Vec<(String, usize)> = Vec::new();
        for (i, r) in params.records.iter().enumerate() {
            let (id, _) = match r {
                Record::Group(g) => (g.id, g.name),
                Record::Parameter(param) => (param.group_id, param.name),
            };
            if let Some(name) = params.group_name(id) {
                let n = trim_text(name);
                match last_of_group
                    .iter_mut()
                    .find(|(g, _)| g.eq_ignore_ascii_case(&n))
                {
                    Some(e) => e.1 = i,
                    None => last_of_group.push((n, i)),
                }
            }
        }
        for (i, r) in params.records.iter().enumerate() {
            let span = r.span();
            match &self.replaced[i] {
                Some(b) => out.push(Out::New(b.clone())),
                // A damaged record whose fields run into the next one cannot be copied on its
                // own: it is written whole, as the reader read it, so both keep their values.
                None if span.overlaps_next() => out.push(Out::New(reencode(r, file.processor())?)),
                None => {
                    let (name_len, next_at) = match r {
                        Record::Group(g) => (g.name.len(), 2 + g.name.len()),
                        Record::Parameter(param) => (param.name.len(), 2 + param.name.len()),
                    };
                    let bytes = data.get(span.start..span.end).unwrap_or(&[]);
                    let was_last = bytes
                        .get(2 + name_len..4 + name_len)
                        .is_some_and(|b| b == [0, 0]);
                    out.push(Out::Original {
                        bytes,
                        next_at,
                        was_last,
                    });
                }
            }
            for (group, rec) in &self.added {
                if last_of_group
                    .iter()
                    .any(|(g, at)| *at == i && g.eq_ignore_ascii_case(group))
                {
                    out.push(Out::New(rec.clone()));
                }
            }
        }
        for (group, rec) in &self.added {
            if !last_of_group
                .iter()
                .any(|(g, _)| g.eq_ignore_ascii_case(group))
            {
                out.push(Out::New(rec.clone()));
            }
        }
        Ok(out)
    }
}

/// The block where the rotation data goes after the edit: after the kept frames when they
/// change; shifted with the data section when only the parameter section grew; `None` when it
/// stays where it is or there is none.
pub(super) fn rotation_block(
    file: &C3dFile<'_>,
    data_offset: usize,
    frames_changed: bool,
    count: usize,
    frame_size: usize,
) -> Option<usize> {
    let r = file.rotation()?;
    if frames_changed {
        let end = (data_offset + count * frame_size).next_multiple_of(spec::BLOCK_SIZE);
        return Some(end / spec::BLOCK_SIZE + 1);
    }
    let old = file.layout().data_offset;
    (data_offset != old).then(|| (r.data_offset + data_offset - old) / spec::BLOCK_SIZE + 1)
}

/// Whether the file has an integer POINT:DATA_START of zero.
pub(super) fn zero_data_start(file: &C3dFile<'_>) -> bool {
    file.parameters()
        .get("POINT", "DATA_START")
        .is_some_and(|p| p.data_type == DataType::Int16 && p.first_count() == Some(0))
}

/// A record re-encoded from its parsed fields, self-contained.
pub(super) fn reencode(record: &Record<'_>, processor: Processor) -> Result<Vec<u8>, WriteError> {
    match record {
        Record::Group(g) => record_bytes(
            g.locked,
            -(g.id as i8),
            g.name,
            &[],
            g.description,
            processor,
        ),
        Record::Parameter(param) => {
            let mut body = vec![param.data_type.code() as u8, param.dims.len() as u8];
            body.extend_from_slice(param.dims);
            body.extend_from_slice(param.data);
            record_bytes(
                param.locked,
                param.group_id as i8,
                param.name,
                &body,
                param.description,
                processor,
            )
        }
    }
}

/// A record's bytes from [`record::encode`]; [`Out::finish`] sets its next-record offset.
pub(super) fn record_bytes(
    locked: bool,
    id: i8,
    name: &[u8],
    body: &[u8],
    description: &[u8],
    processor: Processor,
) -> Result<Vec<u8>, WriteError> {
    let fields = RecordFields {
        locked,
        id,
        name,
        body,
        description,
    };
    record::encode(fields, processor, false)
}
