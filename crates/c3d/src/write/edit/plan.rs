//! Planning an edit (the selection, the changed records, the parameter region, the header)
//! before any byte is written, and emitting it: head, frames, what follows them.

use std::io::Write;

use crate::error::WriteError;
use crate::read::file::C3dFile;
use crate::spec;

use super::changes::{rotation_block, zero_data_start, Changes, Out};
use super::edits::Edits;
use super::events;
use super::header::header_events;
use super::selection::Selection;

/// What an edit writes, worked out from the editor and the file before any byte is written:
/// the selection, the new header block, the parameter region and where the data now starts.
#[derive(Clone, Debug)]
pub(super) struct EditPlan {
    /// What is kept.
    pub(super) sel: Selection,
    /// The 512-byte header.
    pub(super) header: Vec<u8>,
    /// The parameter section, from its first block to the data section.
    pub(super) region: Vec<u8>,
    /// Whether the parameter section was rebuilt rather than copied.
    pub(super) rebuilt: bool,
    /// The output's data offset.
    pub(super) data_offset: usize,
}

impl EditPlan {
    /// Plans the edit: selection, parameter changes, the parameter region, then the header.
    pub(super) fn new(edits: &Edits<'_, '_>) -> Result<EditPlan, WriteError> {
        let file = edits.file;
        let sel = Selection::new(edits)?;
        let changes = EditPlan::changes(edits, &sel)?;
        let (region, data_offset, rebuilt) = EditPlan::region(file, changes, &sel)?;
        let mut plan = EditPlan {
            sel,
            header: Vec::new(),
            region,
            rebuilt,
            data_offset,
        };
        plan.header = plan.header_block(file, &edits.replace_labels)?;
        Ok(plan)
    }

    /// The parameter records the edit changes, keyed by record index.
    pub(super) fn changes(edits: &Edits<'_, '_>, sel: &Selection) -> Result<Changes, WriteError> {
        let file = edits.file;
        let n_points = file.point_info().count;
        let channels = file.analog_info().channels;
        let mut changes = Changes::new(file);
        // A full-range crop changes nothing, even where the file's own counts disagree.
        if sel.range_changed {
            changes.frame_count(file, sel.first, sel.last, sel.count)?;
        }
        // New or replaced events rewrite the EVENT group (crop included); a crop alone filters it.
        if !events::rewrite(&mut changes, edits, sel)? && sel.range_changed {
            changes.events(file, sel.first, sel.last)?;
        }
        if let Some((i, _)) = edits.point_names.iter().find(|(i, _)| *i >= n_points) {
            return Err(WriteError::NoSuchPoint {
                index: *i,
                count: n_points,
                action: "rename",
            });
        }
        if let Some((i, _)) = edits.analog_names.iter().find(|(i, _)| *i >= channels) {
            return Err(WriteError::NoSuchChannel {
                index: *i,
                count: channels,
                action: "rename",
            });
        }
        let (keep_point, keep_analog) = (&sel.keep_point, &sel.keep_analog);
        if sel.drops || !edits.point_names.is_empty() || !edits.analog_names.is_empty() {
            changes.entries(
                file,
                "POINT",
                "LABELS",
                &edits.point_names,
                keep_point,
                n_points,
            )?;
            let names = &edits.analog_names;
            changes.entries(file, "ANALOG", "LABELS", names, keep_analog, channels)?;
        }
        if sel.drops {
            changes.count(file, "POINT", "USED", sel.new_points)?;
            changes.entries(file, "POINT", "DESCRIPTIONS", &[], keep_point, n_points)?;
            changes.count(file, "ANALOG", "USED", sel.new_channels)?;
            for name in ["DESCRIPTIONS", "SCALE", "OFFSET", "UNITS"] {
                changes.entries(file, "ANALOG", name, &[], keep_analog, channels)?;
            }
        }
        for (g, n, v) in &edits.params {
            changes.set(file, g, n, v)?;
        }
        let data_offset = file.layout().data_offset;
        if sel.frames_changed() {
            let size = sel.frame_size(file);
            if let Some(block) = rotation_block(file, data_offset, true, sel.count, size) {
                changes.rotation_start(file, block)?;
            }
            changes.rotation_frames(file, sel.count)?;
        }
        // A damaged record that reaches into the data section reads frame bytes as its own: when
        // the frames change it must be written whole, from what was read.
        if sel.frames_changed()
            && file
                .parameters()
                .records
                .iter()
                .any(|r| r.span().fields_end > data_offset)
        {
            changes.touched = true;
        }
        Ok(changes)
    }

    /// The parameter region: verbatim when no record changed, rebuilt otherwise (growing by
    /// whole blocks when it must). Returns it, the new data offset and whether it was rebuilt.
    pub(super) fn region(
        file: &C3dFile<'_>,
        mut changes: Changes,
        sel: &Selection,
    ) -> Result<(Vec<u8>, usize, bool), WriteError> {
        let params = file.parameters();
        let region_start = params.offset;
        let old_data_offset = file.layout().data_offset;
        if changes.is_empty() {
            let region = file
                .bytes()
                .get(region_start..old_data_offset)
                .unwrap_or(&[]);
            return Ok((region.to_vec(), old_data_offset, false));
        }
        let recs = changes.output(file)?;
        // Data start may move; encode its new value once the section's size is known.
        let size: usize = recs.iter().map(|r| r.len()).sum::<usize>() + 4;
        let old_len = old_data_offset.saturating_sub(region_start);
        // The list must end inside the region: a zero next-record offset on the last record,
        // or a zero byte after it. A last record that does not end the list itself needs
        // that byte.
        let self_terminated = recs.last().is_none_or(Out::ends_list);
        let needed = if self_terminated { size } else { size + 1 };
        let new_len = if needed <= old_len {
            old_len
        } else {
            needed.next_multiple_of(spec::BLOCK_SIZE)
        };
        let data_offset = region_start + new_len;
        // POINT:DATA_START follows the data; a zero one (a placeholder some writers leave,
        // which the header overrules) is set too, now that the section is written anew, so
        // that it and header word 9 agree as the specification asks.
        if data_offset != old_data_offset || zero_data_start(file) {
            changes.data_start(file, data_offset)?;
        }
        let size = sel.frame_size(file);
        if let Some(block) =
            rotation_block(file, data_offset, sel.frames_changed(), sel.count, size)
        {
            changes.rotation_start(file, block)?;
        }
        let recs = changes.output(file)?;
        let blocks = new_len.div_ceil(spec::BLOCK_SIZE);
        let mut prefix = params.prefix;
        if new_len != old_len {
            if blocks > spec::MAX_PARAMETER_BLOCKS {
                return Err(WriteError::TooManyBlocks { blocks });
            }
            prefix[2] = blocks as u8;
        }
        let mut region = prefix.to_vec();
        let n = recs.len();
        for (k, r) in recs.into_iter().enumerate() {
            region.extend(r.finish(k + 1 == n, file.processor()));
        }
        region.resize(new_len, 0);
        Ok((region, data_offset, true))
    }

    /// The header block: the frame range, data start, counts and header events the edit moves
    /// (those outside a crop, and those of the `replaced` labels).
    pub(super) fn header_block(
        &self,
        file: &C3dFile<'_>,
        replaced: &[String],
    ) -> Result<Vec<u8>, WriteError> {
        let processor = file.processor();
        let sel = &self.sel;
        let mut header = file
            .bytes()
            .get(..spec::HEADER_SIZE)
            .unwrap_or(&[])
            .to_vec();
        let put16 = |h: &mut Vec<u8>, at: usize, v: u16| {
            h[at..at + 2].copy_from_slice(&processor.put_u16(v))
        };
        let hdr = file.header();
        if sel.range_changed {
            let first = u16::try_from(sel.first).unwrap_or(u16::MAX);
            put16(&mut header, spec::header::FIRST_FRAME, first);
            let capped = sel.last > 65535 || hdr.last_frame == u16::MAX && sel.count > 65535;
            let last = if capped { u16::MAX } else { sel.last as u16 };
            put16(&mut header, spec::header::LAST_FRAME, last);
        }
        // Header word 9 follows the data; where the input left it zero (DATA_START only in a
        // parameter, which a rebuilt section or changed frames may no longer hold) an edited
        // file gets it too.
        let moved = self.data_offset != file.layout().data_offset;
        if moved || ((self.rebuilt || sel.frames_changed()) && hdr.data_start == 0) {
            let block = self.data_offset / spec::BLOCK_SIZE + 1;
            let block = u16::try_from(block).unwrap_or(u16::MAX);
            put16(&mut header, spec::header::DATA_START, block);
        }
        if sel.drops {
            let words = sel.new_channels * file.analog_info().samples_per_frame;
            put16(
                &mut header,
                spec::header::POINT_COUNT,
                sel.new_points as u16,
            );
            put16(&mut header, spec::header::ANALOG_PER_FRAME, words as u16);
        }
        if sel.range_changed || !replaced.is_empty() {
            let clock = file.clock();
            let (first, last) = (i64::from(sel.first), i64::from(sel.last));
            let keep = |e: &crate::read::header::HeaderEvent| {
                let frame = clock.frame(f64::from(e.time));
                let inside = !sel.range_changed || (frame >= first && frame <= last);
                inside && !events::header_replaced(file, e, replaced)
            };
            header_events(&mut header, file, &keep, processor)?;
        }
        Ok(header)
    }

    /// Writes the planned file: header, the bytes before the parameters, the parameter region,
    /// the kept frames, then what follows them.
    pub(super) fn emit<W: Write>(
        &self,
        file: &C3dFile<'_>,
        mut writer: W,
    ) -> Result<(), WriteError> {
        self.emit_head(file, &mut writer)?;
        let written = self.emit_frames(file, &mut writer)?;
        self.emit_after_frames(file, written, &mut writer)
    }

    /// What precedes the frames: the header, the bytes before the parameters, the parameter
    /// region.
    pub(super) fn emit_head<W: Write>(
        &self,
        file: &C3dFile<'_>,
        writer: &mut W,
    ) -> Result<(), WriteError> {
        let data = file.bytes();
        writer.write_all(&self.header)?;
        let region_start = file.parameters().offset;
        writer.write_all(data.get(spec::HEADER_SIZE..region_start).unwrap_or(&[]))?;
        writer.write_all(&self.region)?;
        Ok(())
    }

    /// The kept frames' records in the input, whole.
    pub(super) fn frame_bytes<'a>(&self, file: &C3dFile<'a>) -> &'a [u8] {
        let layout = file.layout();
        let size = layout.frame_size;
        let start = layout.data_offset + self.sel.i0 * size;
        file.bytes()
            .get(start..start + self.sel.count * size)
            .unwrap_or(&[])
    }

    /// Frames: raw records, whole or with columns dropped. Returns the output offset after them.
    pub(super) fn emit_frames<W: Write>(
        &self,
        file: &C3dFile<'_>,
        writer: &mut W,
    ) -> Result<usize, WriteError> {
        let sel = &self.sel;
        let layout = file.layout();
        let n_points = file.point_info().count;
        let channels = file.analog_info().channels;
        let spf = file.analog_info().samples_per_frame;
        let fs = layout.frame_size;
        let frames = self.frame_bytes(file);
        if !sel.drops {
            writer.write_all(frames)?;
            return Ok(self.data_offset + frames.len());
        }
        let word = layout.storage.word_size();
        let mut buf = Vec::with_capacity(fs);
        let mut written = self.data_offset;
        for frame in frames.chunks_exact(fs.max(1)) {
            buf.clear();
            for (j, chunk) in frame.chunks_exact(4 * word).take(n_points).enumerate() {
                if sel.keep_point[j] {
                    buf.extend_from_slice(chunk);
                }
            }
            let analog = frame.get(n_points * 4 * word..).unwrap_or(&[]);
            for (i, v) in analog.chunks_exact(word).take(channels * spf).enumerate() {
                if sel.keep_analog[i % channels] {
                    buf.extend_from_slice(v);
                }
            }
            writer.write_all(&buf)?;
            written += buf.len();
        }
        Ok(written)
    }

    /// What follows the frames (rotation data, vendor blocks, padding): verbatim when the
    /// frames are, moved with them when the parameter section grew. Otherwise the kept
    /// frames' rotation data follows on the next block.
    pub(super) fn emit_after_frames<W: Write>(
        &self,
        file: &C3dFile<'_>,
        written: usize,
        writer: &mut W,
    ) -> Result<(), WriteError> {
        let data = file.bytes();
        if !self.sel.frames_changed() {
            let layout = file.layout();
            let end = layout.data_offset + file.frame_count() * layout.frame_size;
            writer.write_all(data.get(end..).unwrap_or(&[]))?;
            return Ok(());
        }
        let pad = written.next_multiple_of(spec::BLOCK_SIZE) - written;
        writer.write_all(&vec![0u8; pad])?;
        if let Some(r) = file.rotation() {
            let size = r.frame_size();
            let start = r.data_offset + self.sel.i0 * size;
            let bytes = data
                .get(start..start + self.sel.count * size)
                .unwrap_or(&[]);
            writer.write_all(bytes)?;
            let pad = bytes.len().next_multiple_of(spec::BLOCK_SIZE) - bytes.len();
            writer.write_all(&vec![0u8; pad])?;
        }
        Ok(())
    }
}
