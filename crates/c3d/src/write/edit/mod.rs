//! Byte-preserving edits of a parsed file: crop the frame range, set parameters, rename or drop
//! points and analog channels, and write the result.
//!
//! Every byte that the edit does not have to change is copied from the input: the header's
//! reserved words, blocks between sections, parameter order, locked flags, duplicate and unknown
//! records, descriptions, padding, and the raw frame records (no decoding, no rounding). With no
//! edit at all the output is the input, byte for byte.

use std::io::Write;
use std::ops::RangeInclusive;
use std::path::Path;

use crate::error::WriteError;
use crate::model::Value;
use crate::read::file::C3dFile;
use crate::write::atomic::{AtomicFile, SaveOptions};

use edits::Edits;
use plan::EditPlan;
use vectored::write_all_vectored;

pub use new_event::{NewEvent, MAX_EVENTS};

mod changes;
mod edits;
mod events;
mod header;
mod new_event;
mod plan;
mod selection;
mod vectored;

/// An edit of a parsed file, written with [`Editor::write_to_path`], [`Editor::write_to`] or
/// [`Editor::to_vec`].
///
/// Each edit is checked when it is made: one the file cannot take (an index it does not have,
/// a name too long, frames outside its own) fails at its call and is not made, so a write
/// fails only when the output cannot be written.
#[derive(Clone, Debug)]
pub struct Editor<'f, 'a> {
    edits: Edits<'f, 'a>,
}

/// The lengths of an [`Editor`]'s edit lists (and its crop), from before an edit.
#[derive(Clone, Copy, Debug)]
struct Mark {
    range: Option<(u32, u32)>,
    params: usize,
    point_names: usize,
    analog_names: usize,
    drop_points: usize,
    drop_analog: usize,
    new_events: usize,
    replace_labels: usize,
}

impl<'f, 'a> Editor<'f, 'a> {
    /// An edit that changes nothing yet.
    pub fn new(file: &'f C3dFile<'a>) -> Editor<'f, 'a> {
        Editor {
            edits: Edits {
                file,
                range: None,
                params: Vec::new(),
                point_names: Vec::new(),
                analog_names: Vec::new(),
                drop_points: Vec::new(),
                drop_analog: Vec::new(),
                new_events: Vec::new(),
                replace_labels: Vec::new(),
            },
        }
    }

    /// Keeps the frames `frames`, numbered as in the file ([`C3dFile::first_frame`] to
    /// [`C3dFile::last_frame`]); a later crop replaces an earlier one.
    ///
    /// # Errors
    /// [`WriteError::FramesOutOfRange`] when the range is empty or outside the file's frames;
    /// the edit is then not made.
    pub fn crop(&mut self, frames: RangeInclusive<i64>) -> Result<&mut Self, WriteError> {
        let (first, last) = (*frames.start(), *frames.end());
        let (f0, f1) = (self.edits.file.first_frame(), self.edits.file.last_frame());
        if self.edits.file.frame_count() == 0 || first > last || first < f0 || last > f1 {
            return Err(WriteError::FramesOutOfRange {
                first,
                last,
                file_first: f0,
                file_last: f1,
            });
        }
        // Within the file's frames, whose numbers are those of a u32 header field.
        let (Ok(first), Ok(last)) = (u32::try_from(first), u32::try_from(last)) else {
            return Err(WriteError::FramesOutOfRange {
                first,
                last,
                file_first: f0,
                file_last: f1,
            });
        };
        let before = self.mark();
        self.edits.range = Some((first, last));
        self.checked(before)
    }

    /// Sets a parameter's value, replacing the first `group:name` or adding it (and the group).
    ///
    /// # Errors
    /// When the value cannot be written (a name or value the format cannot hold, or a section
    /// past [`crate::spec::MAX_PARAMETER_BLOCKS`] blocks); the edit is then not made.
    pub fn set_parameter(
        &mut self,
        group: &str,
        name: &str,
        value: Value,
    ) -> Result<&mut Self, WriteError> {
        let before = self.mark();
        self.edits
            .params
            .push((group.to_string(), name.to_string(), value));
        self.checked(before)
    }

    /// Renames point `index`.
    ///
    /// # Errors
    /// [`WriteError::NoSuchPoint`] when the file has no point `index`,
    /// [`WriteError::EntryTooLong`] for a name over [`crate::spec::MAX_STRING_ENTRY`] bytes; the edit
    /// is then not made.
    pub fn rename_point(&mut self, index: usize, name: &str) -> Result<&mut Self, WriteError> {
        let before = self.mark();
        self.edits.point_names.push((index, name.to_string()));
        self.checked(before)
    }

    /// Renames analog channel `index`.
    ///
    /// # Errors
    /// As [`Editor::rename_point`], with [`WriteError::NoSuchChannel`].
    pub fn rename_analog(&mut self, index: usize, name: &str) -> Result<&mut Self, WriteError> {
        let before = self.mark();
        self.edits.analog_names.push((index, name.to_string()));
        self.checked(before)
    }

    /// Drops points from every frame and from the POINT group's per-point parameters.
    ///
    /// # Errors
    /// [`WriteError::NoSuchPoint`] when an index is not a point of the file; the edit is then
    /// not made.
    pub fn drop_points(&mut self, indices: &[usize]) -> Result<&mut Self, WriteError> {
        let before = self.mark();
        self.edits.drop_points.extend_from_slice(indices);
        self.checked(before)
    }

    /// Drops analog channels from every sample and from the ANALOG group's per-channel
    /// parameters.
    ///
    /// # Errors
    /// [`WriteError::NoSuchChannel`] when an index is not a channel of the file; the edit is
    /// then not made.
    pub fn drop_analog(&mut self, indices: &[usize]) -> Result<&mut Self, WriteError> {
        let before = self.mark();
        self.edits.drop_analog.extend_from_slice(indices);
        self.checked(before)
    }

    /// Adds events to the EVENT group, after the file's own (which are kept), written as
    /// Vicon writes the group (see [`NewEvent`]); each gets SUBJECTS:NAMES\[0\] as its subject.
    /// The header's events are left as they are.
    ///
    /// ```
    /// use c3d::edit::NewEvent;
    /// let mut model = c3d::C3d::new(100.0);
    /// model.add_point("LHEE", &vec![Some([0.0, 0.0, 50.0]); 200]);
    /// let bytes = c3d::write::to_vec(&model, &c3d::WriteOptions::default())?;
    /// let file = c3d::C3dFile::parse(&bytes)?;
    /// let mut edit = c3d::Editor::new(&file);
    /// edit.add_events(&[NewEvent::new("Foot Strike", "Left", 0.42)])?;
    /// let out = edit.to_vec()?;
    /// let back = c3d::C3dFile::parse(&out)?;
    /// let e = &back.events()[0];
    /// assert_eq!((e.label.as_str(), e.context.as_str(), e.frame), ("Foot Strike", "Left", 43));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`WriteError::TooManyEvents`] when the group would hold more than [`MAX_EVENTS`];
    /// [`WriteError::EventTime`] for a time that is not finite; the edit is then not made.
    pub fn add_events(&mut self, events: &[NewEvent]) -> Result<&mut Self, WriteError> {
        let before = self.mark();
        self.edits.new_events.extend_from_slice(events);
        self.checked(before)
    }

    /// Removes the file's events labelled one of `labels` (trimmed, case ignored, in any
    /// context) from the EVENT group, and the header's events whose stored label is such a
    /// label's start (`Catc` for `Catch`): what [`Editor::add_events`] then writes replaces
    /// them.
    ///
    /// # Errors
    /// As [`Editor::add_events`]; the edit is then not made.
    pub fn replace_event_labels<S: AsRef<str>>(
        &mut self,
        labels: &[S],
    ) -> Result<&mut Self, WriteError> {
        let before = self.mark();
        let labels = labels.iter().map(|l| l.as_ref().to_string());
        self.edits.replace_labels.extend(labels);
        self.checked(before)
    }

    /// How much of each kind of edit has been made, to undo the one being checked.
    fn mark(&self) -> Mark {
        Mark {
            range: self.edits.range,
            params: self.edits.params.len(),
            point_names: self.edits.point_names.len(),
            analog_names: self.edits.analog_names.len(),
            drop_points: self.edits.drop_points.len(),
            drop_analog: self.edits.drop_analog.len(),
            new_events: self.edits.new_events.len(),
            replace_labels: self.edits.replace_labels.len(),
        }
    }

    /// Plans the edits made so far, so that an edit the file cannot take fails at its call (with
    /// the error writing would give) rather than at the write; a failed edit is undone, back to
    /// `before`.
    fn checked(&mut self, before: Mark) -> Result<&mut Self, WriteError> {
        match EditPlan::new(&self.edits) {
            Ok(_) => Ok(self),
            Err(e) => {
                self.edits.range = before.range;
                self.edits.params.truncate(before.params);
                self.edits.point_names.truncate(before.point_names);
                self.edits.analog_names.truncate(before.analog_names);
                self.edits.drop_points.truncate(before.drop_points);
                self.edits.drop_analog.truncate(before.drop_analog);
                self.edits.new_events.truncate(before.new_events);
                self.edits.replace_labels.truncate(before.replace_labels);
                Err(e)
            }
        }
    }

    /// Writes the edited file to `path`, whole or not at all: into a temporary file in the same
    /// folder, renamed into place once complete (see [`AtomicFile`]). The bytes are those of
    /// [`Editor::write_to_file`].
    ///
    /// ```no_run
    /// use c3d::write::SaveOptions;
    /// let data = c3d::FileData::open("walk.c3d")?;
    /// let file = data.parse()?;
    /// let mut edit = c3d::Editor::new(&file);
    /// edit.crop(100..=250)?;
    /// edit.write_to_path("walk-part.c3d", SaveOptions::new())?; // refuses to replace a file
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// Writing over the file being edited is safe with `overwrite`: the rename replaces the
    /// name, and the parsed bytes (a memory map) keep the old file until they are dropped.
    ///
    /// # Errors
    /// [`WriteError::Exists`] when something is at `path` and `options` does not overwrite;
    /// [`WriteError::Path`] naming `path` when writing fails.
    pub fn write_to_path(
        &self,
        path: impl AsRef<Path>,
        options: SaveOptions,
    ) -> Result<(), WriteError> {
        let mut out = AtomicFile::create(path, options)?;
        self.write_to_file(out.file()?).map_err(|e| match e {
            WriteError::Io(source) => WriteError::Path {
                path: out.target().to_path_buf(),
                source,
            },
            other => other,
        })?;
        out.commit()
    }

    /// Writes the edited file to a vector.
    ///
    /// # Errors
    /// As [`Editor::write_to`].
    pub fn to_vec(&self) -> Result<Vec<u8>, WriteError> {
        let mut v = Vec::with_capacity(self.edits.file.bytes().len());
        self.write_to(&mut v)?;
        Ok(v)
    }

    /// Writes the edited file to `out`, a file open for writing at its start, with as few
    /// copies as we can make.
    ///
    /// The output is the bytes [`Editor::write_to`] writes. The bytes the edit makes (header,
    /// parameter section, padding) are gathered in small buffers; the kept frames go to the
    /// file straight from the parsed bytes (the memory map, for a file opened with
    /// [`crate::FileData::open`]), all in one vectored write when whole frames are kept, so the
    /// kernel's copy into the page cache is the only one.
    ///
    /// (`copy_file_range` from the input file would skip the map, but where a run does not
    /// start at the same offset within a page in both files, as a crop's frames seldom do, the
    /// kernel fills each output page in two parts and clears it first; measured on ext4, that
    /// costs more than the one write.)
    ///
    /// # Errors
    /// As [`Editor::write_to`].
    pub fn write_to_file(&self, out: &mut std::fs::File) -> Result<(), WriteError> {
        let plan = EditPlan::new(&self.edits)?;
        if plan.sel.drops {
            // Frames rebuilt one by one: a write at least as long as the buffer bypasses it,
            // after what is gathered.
            let mut writer = std::io::BufWriter::with_capacity(64 * 1024, out);
            plan.emit(self.edits.file, &mut writer)?;
            writer.flush()?;
            return Ok(());
        }
        // Whole frames: what comes before them and what follows are made in memory, the
        // frames are borrowed, and the three go out in one vectored write (one system call
        // for a file of any size, where a write per part costs three).
        let mut head = Vec::new();
        plan.emit_head(self.edits.file, &mut head)?;
        let frames = plan.frame_bytes(self.edits.file);
        let mut tail = Vec::new();
        plan.emit_after_frames(self.edits.file, plan.data_offset + frames.len(), &mut tail)?;
        let mut parts = [
            std::io::IoSlice::new(&head),
            std::io::IoSlice::new(frames),
            std::io::IoSlice::new(&tail),
        ];
        write_all_vectored(out, &mut parts)?;
        Ok(())
    }

    /// Writes the edited file.
    ///
    /// # Errors
    /// [`WriteError::Io`] when writing fails. The edits were checked when they were made, so
    /// the other errors are theirs, given at their calls.
    pub fn write_to<W: Write>(&self, writer: W) -> Result<(), WriteError> {
        EditPlan::new(&self.edits)?.emit(self.edits.file, writer)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::C3d;
    use crate::spec;
    use crate::write::{to_vec, WriteOptions};

    /// 30 frames from 1 at 100 Hz, two points, Intel float.
    fn sample() -> Vec<u8> {
        let mut m = C3d::new(100.0);
        let path: Vec<Option<[f32; 3]>> = (0..30).map(|i| Some([i as f32, 0.0, 1.0])).collect();
        m.add_point("A", &path);
        m.add_point("B", &path);
        to_vec(&m, &WriteOptions::default()).unwrap()
    }

    fn word(h: &[u8], at: usize) -> u16 {
        u16::from_le_bytes([h[at], h[at + 1]])
    }

    #[test]
    fn no_edit_plans_the_input() {
        let bytes = sample();
        let f = C3dFile::parse(&bytes).unwrap();
        let plan = EditPlan::new(&Editor::new(&f).edits).unwrap();
        assert_eq!(plan.header, bytes[..spec::HEADER_SIZE]);
        let (start, data) = (f.parameters().offset, f.layout().data_offset);
        assert_eq!(plan.region, bytes[start..data]);
        assert!(!plan.rebuilt);
        assert_eq!(plan.data_offset, data);
        assert_eq!((plan.sel.i0, plan.sel.count), (0, 30));
        assert!(!plan.sel.range_changed && !plan.sel.drops && !plan.sel.frames_changed());
    }

    #[test]
    fn crop_plans_range_and_header() {
        let bytes = sample();
        let f = C3dFile::parse(&bytes).unwrap();
        let mut e = Editor::new(&f);
        e.crop(11..=20).unwrap();
        let plan = EditPlan::new(&e.edits).unwrap();
        assert_eq!((plan.sel.first, plan.sel.last), (11, 20));
        assert_eq!((plan.sel.i0, plan.sel.count), (10, 10));
        assert!(plan.sel.range_changed && plan.sel.frames_changed());
        assert_eq!(word(&plan.header, spec::header::FIRST_FRAME), 11);
        assert_eq!(word(&plan.header, spec::header::LAST_FRAME), 20);
        // POINT:FRAMES changes in place: the section keeps its size.
        assert!(plan.rebuilt);
        assert_eq!(plan.data_offset, f.layout().data_offset);
        assert_eq!(plan.region.len(), plan.data_offset - f.parameters().offset);
    }

    #[test]
    fn drop_plans_columns_and_counts() {
        let bytes = sample();
        let f = C3dFile::parse(&bytes).unwrap();
        let mut e = Editor::new(&f);
        e.drop_points(&[0]).unwrap();
        let plan = EditPlan::new(&e.edits).unwrap();
        assert_eq!(plan.sel.keep_point, [false, true]);
        assert_eq!(plan.sel.new_points, 1);
        assert!(plan.sel.drops && !plan.sel.range_changed);
        assert_eq!(plan.sel.frame_size(&f), 16);
        assert_eq!(word(&plan.header, spec::header::POINT_COUNT), 1);
    }

    #[test]
    fn out_of_range_indices_are_edit_errors() {
        let bytes = sample();
        let f = C3dFile::parse(&bytes).unwrap();
        let mut e = Editor::new(&f);
        assert!(matches!(
            e.drop_points(&[2]),
            Err(WriteError::NoSuchPoint {
                index: 2,
                count: 2,
                action: "drop"
            })
        ));
        let mut e = Editor::new(&f);
        assert!(matches!(
            e.rename_analog(0, "X"),
            Err(WriteError::NoSuchChannel {
                index: 0,
                count: 0,
                action: "rename"
            })
        ));
        let mut e = Editor::new(&f);
        assert!(matches!(
            e.crop(5..=31),
            Err(WriteError::FramesOutOfRange {
                first: 5,
                last: 31,
                file_first: 1,
                file_last: 30
            })
        ));
    }

    #[test]
    fn growing_parameters_move_the_data() {
        let bytes = sample();
        let f = C3dFile::parse(&bytes).unwrap();
        let mut e = Editor::new(&f);
        let big = Value::Float {
            dims: vec![255, 4],
            data: vec![0.0; 1020],
        };
        e.set_parameter("VENDOR", "BIG", big).unwrap();
        let plan = EditPlan::new(&e.edits).unwrap();
        let old = f.layout().data_offset;
        assert!(plan.rebuilt && plan.data_offset > old);
        assert_eq!(plan.data_offset % spec::BLOCK_SIZE, 0);
        let start = f.parameters().offset;
        assert_eq!(plan.region.len(), plan.data_offset - start);
        let blocks = (plan.data_offset - start) / spec::BLOCK_SIZE;
        assert_eq!(usize::from(plan.region[2]), blocks);
        let block = plan.data_offset / spec::BLOCK_SIZE + 1;
        assert_eq!(
            usize::from(word(&plan.header, spec::header::DATA_START)),
            block
        );
    }

    /// The parameter section of [`hand_made`], two blocks from byte 512: a locked group and
    /// locked parameter, two bytes of padding that a next-record offset skips, a locked
    /// parameter with a description, and an orphan parameter (of a group number, 2, that no
    /// group has) as the last record.
    #[rustfmt::skip]
    const SECTION: &[u8] = &[
        1, 0x50, 2, 84,                                 // prefix: two blocks, Intel
        (-5i8) as u8, (-1i8) as u8, b'P', b'O', b'I', b'N', b'T', 4, 0, 1, b'p',
        (-4i8) as u8, 1, b'U', b'S', b'E', b'D', 7, 0, 2, 0, 1, 0, 0,
        6, 1, b'F', b'R', b'A', b'M', b'E', b'S', 7, 0, 2, 0, 4, 0, 0,
        5, 1, b'S', b'C', b'A', b'L', b'E', 9, 0, 4, 0, 0x00, 0x00, 0x80, 0xbf, 0,
        4, 1, b'R', b'A', b'T', b'E', 9, 0, 4, 0, 0x00, 0x00, 0xc8, 0x42, 0,
        10, 1, b'D', b'A', b'T', b'A', b'_', b'S', b'T', b'A', b'R', b'T', 7, 0, 2, 0, 4, 0, 0,
        6, 1, b'L', b'A', b'B', b'E', b'L', b'S', 11, 0, (-1i8) as u8, 2, 4, 1, b'M', b'1', b' ', b' ', 0,
        // Group VENDOR, number 5; its offset (5) skips two padding bytes after its fields.
        6, (-5i8) as u8, b'V', b'E', b'N', b'D', b'O', b'R', 5, 0, 0, 0xee, 0xee,
        // VENDOR:X, locked, byte 3, description "vx"; its offset skips two bytes too.
        (-1i8) as u8, 5, b'X', 10, 0, 1, 0, 3, 2, b'v', b'x', 0xee, 0xee,
        // ORPHAN:O of group 2, int16 9, the last record.
        1, 2, b'O', 0, 0, 2, 0, 9, 0, 0,
    ];

    /// A file made by hand, not by our writer: the header, [`SECTION`] padded to its two
    /// blocks, then four float frames of one point at x = 0, 1, 2, 3 from block 4.
    fn hand_made() -> Vec<u8> {
        use spec::header as h;
        let mut bytes = vec![0u8; spec::HEADER_SIZE];
        bytes[h::PARAMETER_BLOCK] = 2;
        bytes[h::KEY] = spec::KEY;
        let mut put = |at: usize, b: &[u8]| bytes[at..at + b.len()].copy_from_slice(b);
        put(h::POINT_COUNT, &1u16.to_le_bytes());
        put(h::FIRST_FRAME, &1u16.to_le_bytes());
        put(h::LAST_FRAME, &4u16.to_le_bytes());
        put(h::SCALE, &(-1f32).to_le_bytes());
        put(h::DATA_START, &4u16.to_le_bytes());
        put(h::FRAME_RATE, &100f32.to_le_bytes());
        bytes.extend_from_slice(SECTION);
        bytes.resize(3 * spec::BLOCK_SIZE, 0);
        for x in 0..4 {
            for v in [x as f32, 0.0, 0.0, 0.0] {
                bytes.extend(v.to_le_bytes());
            }
        }
        bytes
    }

    /// The region a plan writes, parsed again as a parameter section at byte 0.
    fn region_parameters(region: &[u8]) -> crate::read::params::Parameters<'_> {
        let mut warnings = crate::error::Warnings::new();
        let limits = crate::Limits::default();
        crate::read::params::parse(region, 0, None, &limits, &mut warnings).expect("parses")
    }

    #[test]
    fn a_hand_made_file_reads_as_made() {
        let bytes = hand_made();
        let f = C3dFile::parse(&bytes).unwrap();
        let codes: Vec<_> = f.warnings().iter().map(|w| w.code).collect();
        assert_eq!(codes, [crate::WarningCode::OrphanParameter]);
        assert_eq!((f.frame_count(), f.layout().data_offset), (4, 1536));
        assert_eq!(f.parameters().records.len(), 10);
        let plan = EditPlan::new(&Editor::new(&f).edits).unwrap();
        assert!(!plan.rebuilt);
        assert_eq!(plan.header, bytes[..512]);
        assert_eq!(plan.region, bytes[512..1536]);
        assert_eq!(Editor::new(&f).to_vec().unwrap(), bytes);
    }

    #[test]
    fn a_crop_of_a_hand_made_file_changes_only_the_frame_count() {
        let bytes = hand_made();
        let f = C3dFile::parse(&bytes).unwrap();
        let mut e = Editor::new(&f);
        e.crop(2..=3).unwrap();
        let plan = EditPlan::new(&e.edits).unwrap();
        assert!(plan.rebuilt);
        assert_eq!(plan.data_offset, 1536);
        // Every byte of the section as it was (locks, padding, the orphan, the zero last
        // offset), but POINT:FRAMES's value.
        let at = f.parameters().get("POINT", "FRAMES").unwrap().data_offset;
        let mut expect = bytes[512..1536].to_vec();
        expect[at - 512..at - 512 + 2].copy_from_slice(&2u16.to_le_bytes());
        assert_eq!(plan.region, expect);
        assert_eq!(word(&plan.header, spec::header::FIRST_FRAME), 2);
        assert_eq!(word(&plan.header, spec::header::LAST_FRAME), 3);
        let out = e.to_vec().unwrap();
        let back = C3dFile::parse(&out).unwrap();
        let xs: Vec<f32> = back.trajectory(0).iter().map(|p| p.unwrap()[0]).collect();
        assert_eq!(xs, [1.0, 2.0]);
        // The kept frames' raw bytes, then zeros to the end of their block.
        assert_eq!(out[1536..1568], bytes[1536 + 16..1536 + 48]);
        assert_eq!(out.len(), 2048);
        assert!(out[1568..].iter().all(|&b| b == 0));
    }

    #[test]
    fn a_new_value_keeps_the_records_lock_and_description() {
        let bytes = hand_made();
        let f = C3dFile::parse(&bytes).unwrap();
        let mut e = Editor::new(&f);
        let value = Value::Byte {
            dims: vec![3],
            data: vec![1, 2, 3],
        };
        e.set_parameter("vendor", "x", value).unwrap();
        let plan = EditPlan::new(&e.edits).unwrap();
        assert!(plan.rebuilt);
        assert_eq!(plan.data_offset, 1536);
        let params = region_parameters(&plan.region);
        let x = params.get("VENDOR", "X").unwrap();
        assert!(x.locked);
        assert_eq!((x.group_id, x.description), (5, &b"vx"[..]));
        assert_eq!((x.dims, x.data), (&[3][..], &[1, 2, 3][..]));
        // The new record ends where its fields do: its padding is gone, the group's is kept.
        assert!(!x.span.overlaps_next() && x.span.end == x.span.fields_end);
        let at = SECTION.windows(6).position(|w| w == b"VENDOR").unwrap() - 2;
        let group = &SECTION[at..at + 13];
        assert_eq!(group[..2], [6, (-5i8) as u8]);
        assert!(plan.region.windows(group.len()).any(|w| w == group));
        // The orphan is still there, and still of no group.
        let orphan = params.parameters_of(2).next().and_then(|q| q.first_count());
        assert_eq!((orphan, params.group_name(2)), (Some(9), None));
    }

    #[test]
    fn a_new_group_takes_a_number_no_record_has() {
        // Groups 1 and 5 exist, and the orphan parameter has number 2: the new group is 3,
        // so that it adopts no orphan.
        let bytes = hand_made();
        let f = C3dFile::parse(&bytes).unwrap();
        let mut e = Editor::new(&f);
        e.set_parameter("New", "Y", Value::int16(-7)).unwrap();
        let plan = EditPlan::new(&e.edits).unwrap();
        let params = region_parameters(&plan.region);
        assert_eq!(
            params.group("NEW").map(|g| (g.id, g.locked)),
            Some((3, false))
        );
        let y = params.get("new", "y").unwrap();
        assert_eq!((y.group_id, y.i16s()), (3, Some(vec![-7])));
        assert_eq!(params.records.len(), 12);
        // Added after every record of the file, the orphan included.
        let orphan = params.parameters_of(2).next().unwrap();
        assert!(orphan.span.start < params.group("NEW").unwrap().span.start);
    }

    #[test]
    fn a_label_over_the_string_entry_limit_is_a_typed_error() {
        let bytes = hand_made();
        let f = C3dFile::parse(&bytes).unwrap();
        let mut e = Editor::new(&f);
        let long = "L".repeat(spec::MAX_STRING_ENTRY + 1);
        match e.rename_point(0, &long) {
            Err(WriteError::EntryTooLong { group, name, len }) => {
                assert_eq!(
                    (group.as_str(), name.as_str(), len),
                    ("POINT", "LABELS", 256)
                );
            }
            other => panic!("{other:?}"),
        }
        // The refused rename was not kept: the editor still plans, and takes a name that fits.
        assert!(EditPlan::new(&e.edits).is_ok_and(|p| !p.rebuilt));
        e.rename_point(0, &long[..spec::MAX_STRING_ENTRY]).unwrap();
        let out = e.to_vec().unwrap();
        let back = C3dFile::parse(&out).unwrap();
        assert_eq!(back.point_info().labels, [&long[..255]]);
    }

    /// [`sample`] with its frame range moved to start at `first` (header words 4 and 5).
    fn sample_from(first: u16) -> Vec<u8> {
        let mut bytes = sample();
        bytes[spec::header::FIRST_FRAME..][..2].copy_from_slice(&first.to_le_bytes());
        bytes[spec::header::LAST_FRAME..][..2].copy_from_slice(&(first + 29).to_le_bytes());
        bytes
    }

    /// Renames the first record called `name` (its last letter becomes `X`), so that the
    /// file lacks it.
    fn hide(bytes: &mut [u8], name: &[u8]) {
        let at = bytes.windows(name.len()).position(|w| w == name).unwrap();
        bytes[at + name.len() - 1] = b'X';
    }

    /// The names of the parameter records, in order.
    fn names(f: &C3dFile<'_>) -> Vec<String> {
        f.parameters()
            .parameters()
            .map(|p| p.name_lossy())
            .collect()
    }

    /// Crops `first..=last`, checks that the output reads back with that range, the input's
    /// raw frames and a header that says both, and returns it.
    fn crop_reads_back(bytes: &[u8], first: i64, last: i64) -> Vec<u8> {
        let f = C3dFile::parse(bytes).unwrap();
        let mut e = Editor::new(&f);
        e.crop(first..=last).unwrap();
        let out = e.to_vec().unwrap();
        let g = C3dFile::parse(&out).unwrap();
        let count = (last - first + 1) as usize;
        assert_eq!((g.first_frame(), g.last_frame()), (first, last));
        assert_eq!(g.frame_count(), count);
        for (k, frame) in g.frames().enumerate() {
            let orig = f.frame((first - f.first_frame()) as usize + k).unwrap();
            assert_eq!(frame.raw(), orig.raw());
        }
        let h = g.header();
        assert_eq!(
            (i64::from(h.first_frame), i64::from(h.last_frame)),
            (first, last)
        );
        assert_eq!(
            usize::from(h.data_start),
            g.layout().data_offset / spec::BLOCK_SIZE + 1
        );
        out
    }

    #[test]
    fn a_crop_without_point_frames_or_data_start_is_told_by_the_header() {
        let cases: [&[&[u8]]; 3] = [&[b"FRAMES"], &[b"DATA_START"], &[b"FRAMES", b"DATA_START"]];
        for hidden in cases {
            let mut bytes = sample();
            for name in hidden {
                hide(&mut bytes, name);
            }
            let f = C3dFile::parse(&bytes).unwrap();
            assert!(f.warnings().is_empty(), "{:?}", f.warnings());
            let out = crop_reads_back(&bytes, 5, 9);
            let g = C3dFile::parse(&out).unwrap();
            // Nothing added, nothing warned: the header alone says it, as in the input.
            assert_eq!(names(&g), names(&f));
            assert!(g.warnings().is_empty(), "{:?}", g.warnings());
            assert_eq!(out[..2], bytes[..2]);
            assert_eq!(word(&out, spec::header::DATA_START), 3);
        }
    }

    #[test]
    fn a_crop_sets_a_zero_point_data_start_to_the_data_block() {
        let mut bytes = sample();
        let f = C3dFile::parse(&bytes).unwrap();
        let at = f
            .parameters()
            .get("POINT", "DATA_START")
            .unwrap()
            .data_offset;
        bytes[at..at + 2].copy_from_slice(&[0, 0]);
        let f = C3dFile::parse(&bytes).unwrap();
        assert!(f.warnings().is_empty(), "{:?}", f.warnings());
        let out = crop_reads_back(&bytes, 5, 9);
        let g = C3dFile::parse(&out).unwrap();
        let ds = g.parameters().get("POINT", "DATA_START").unwrap();
        assert_eq!(ds.first_count(), Some(u32::from(g.header().data_start)));
        assert_eq!(ds.first_count(), Some(3));
        assert!(g.warnings().is_empty(), "{:?}", g.warnings());
        // Only the value changed: the section keeps its records and size.
        assert_eq!(names(&g), names(&f));
        assert_eq!(g.layout().data_offset, f.layout().data_offset);
        // An edit that leaves the section as it is leaves the zero too.
        assert_eq!(Editor::new(&f).to_vec().unwrap(), bytes);
    }

    #[test]
    fn a_crop_fills_in_header_word_9_from_point_data_start() {
        let mut bytes = sample();
        bytes[spec::header::DATA_START..][..2].copy_from_slice(&[0, 0]);
        let f = C3dFile::parse(&bytes).unwrap();
        assert_eq!(f.warnings().len(), 1);
        let out = crop_reads_back(&bytes, 5, 9);
        assert_eq!(word(&out, spec::header::DATA_START), 3);
        assert!(C3dFile::parse(&out).unwrap().warnings().is_empty());
    }

    #[test]
    fn a_one_frame_crop_at_frame_0_without_point_frames_says_one_frame() {
        // The header's 0..0 alone reads as no frames: the edit adds POINT:FRAMES = 1.
        let mut bytes = sample_from(0);
        hide(&mut bytes, b"FRAMES");
        let out = crop_reads_back(&bytes, 0, 0);
        let g = C3dFile::parse(&out).unwrap();
        let frames = g.parameters().get("POINT", "FRAMES").unwrap();
        assert_eq!(frames.first_count(), Some(1));
        // Any other range needs no parameter.
        let out = crop_reads_back(&bytes, 0, 9);
        let g = C3dFile::parse(&out).unwrap();
        assert!(g.parameters().get("POINT", "FRAMES").is_none());
    }

    /// A file whose parameter section holds no record at all (one block of zeros after its
    /// prefix), as PhaseSpace writes them: the header says everything. One float point,
    /// frames 1..=`frames` at x = 0, 1, 2 …, data from block 3.
    fn no_parameters(first: u16, frames: u16) -> Vec<u8> {
        use spec::header as h;
        let mut bytes = vec![0u8; spec::HEADER_SIZE];
        bytes[h::PARAMETER_BLOCK] = 2;
        bytes[h::KEY] = spec::KEY;
        let mut put = |at: usize, b: &[u8]| bytes[at..at + b.len()].copy_from_slice(b);
        put(h::POINT_COUNT, &1u16.to_le_bytes());
        put(h::FIRST_FRAME, &first.to_le_bytes());
        put(h::LAST_FRAME, &(first + frames - 1).to_le_bytes());
        put(h::SCALE, &(-1f32).to_le_bytes());
        put(h::DATA_START, &3u16.to_le_bytes());
        put(h::FRAME_RATE, &30f32.to_le_bytes());
        bytes.extend_from_slice(&[1, 0x50, 1, 84]);
        bytes.resize(2 * spec::BLOCK_SIZE, 0);
        for x in 0..frames {
            for v in [f32::from(x), 0.0, 0.0, 0.0] {
                bytes.extend(v.to_le_bytes());
            }
        }
        bytes
    }

    #[test]
    fn a_crop_of_a_file_without_parameter_records() {
        let bytes = no_parameters(1, 20);
        let f = C3dFile::parse(&bytes).unwrap();
        assert_eq!(f.parameters().records.len(), 0);
        assert_eq!((f.first_frame(), f.frame_count()), (1, 20));
        let out = crop_reads_back(&bytes, 6, 15);
        // The section is copied as it was (no record to change), the frames follow it.
        assert_eq!(out[512..1024], bytes[512..1024]);
        assert_eq!(out[1024..1024 + 160], bytes[1024 + 80..1024 + 240]);
        let g = C3dFile::parse(&out).unwrap();
        let xs: Vec<f32> = g.trajectory(0).iter().map(|p| p.unwrap()[0]).collect();
        assert_eq!(xs, (5..15).map(|x| x as f32).collect::<Vec<_>>());
        // Dropping the point too: the header's count follows, with no POINT:USED to set.
        let mut e = Editor::new(&f);
        e.crop(6..=15).unwrap().drop_points(&[0]).unwrap();
        let g = e.to_vec().unwrap();
        let g = C3dFile::parse(&g).unwrap();
        assert_eq!(
            (g.point_info().count, g.frame_count(), g.first_frame()),
            (0, 10, 6)
        );
        // Frame 0 alone: a POINT group is added, with POINT:FRAMES = 1.
        let bytes = no_parameters(0, 20);
        let out = crop_reads_back(&bytes, 0, 0);
        let g = C3dFile::parse(&out).unwrap();
        assert_eq!(names(&g), ["FRAMES"]);
        assert!(g.parameters().group("POINT").is_some());
        assert_eq!(g.layout().data_offset, 1024);
    }
}
