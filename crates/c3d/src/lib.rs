//! Read and write C3D motion-capture files, without copying the data.
//!
//! [`C3dFile::parse`] takes the file's bytes (a memory map from [`FileData::open`] or any
//! `&[u8]`) and reads the header and parameter section; frames are decoded only when asked for,
//! one at a time, into the caller's buffers, or one marker at a time across all frames.
//!
//! Every processor encoding is supported — Intel, DEC (VAX F-float) and MIPS (big-endian) — in
//! int16 and float32 storage, with the specification's point residuals and camera masks, signed
//! and unsigned analog, LABELS2-style continuations, and all three ways to count more than 65535
//! frames. Vendor quirks that other readers refuse are read with a [`Warning`]; malformed input
//! is a [`ReadError`] that names the byte offset and what was expected, never a panic.
//!
//! ```
//! use c3d::{C3d, C3dFile, Editor, Processor, Storage, WriteOptions};
//!
//! // Build a file in memory: one marker moving along x for 100 frames at 100 Hz.
//! let mut model = C3d::new(100.0);
//! let path: Vec<Option<[f32; 3]>> = (0..100).map(|i| Some([i as f32, 0.0, 1000.0])).collect();
//! model.add_point("LFIN", &path);
//! let bytes = c3d::write::to_vec(&model, &WriteOptions::new(Processor::Dec, Storage::Int16))?;
//!
//! // Read it back: parsing borrows `bytes`; frames decode only when asked for.
//! let file = C3dFile::parse(&bytes)?;
//! assert_eq!((file.processor(), file.frame_count()), (Processor::Dec, 100));
//! let j = file.point_index("lfin").expect("labels match ignoring case");
//! assert_eq!(file.frame(42).and_then(|f| f.point(j)).and_then(|p| p.position()), Some([42.0, 0.0, 1000.0]));
//!
//! // Crop frames 11..=20 byte for byte: the raw frame records are copied, not re-encoded.
//! let mut edit = Editor::new(&file);
//! edit.crop(11..=20)?;
//! let part = C3dFile::parse(&edit.to_vec()?)?.frame_count();
//! assert_eq!(part, 10);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Reading a file from disk memory-maps it:
//!
//! ```no_run
//! let data = c3d::FileData::open("walk.c3d")?;
//! let file = data.parse()?; // errors name the path and the byte offset
//! for w in file.warnings() {
//!     eprintln!("warning: {w}"); // vendor quirks: read, and reported
//! }
//! # Ok::<(), c3d::OpenError>(())
//! ```
//!
//! The crate has three layers, which its folders show: `read/` gives [`C3dFile`] (borrowed,
//! lazy views over the bytes), over which [`forces`] computes force plates' forces, moments
//! and centres of pressure; [`model::C3d`] is an owned, editable file; `write/` writes a
//! model in any encoding ([`mod@write`]) and edits a read file keeping every untouched byte
//! ([`Editor`], which saves to a path through [`write::AtomicFile`]). It has no Cargo features and no unsafe code outside the one
//! memory-map call in [`FileData::open`].
#![deny(unsafe_code)]
#![deny(missing_docs)]
#![deny(missing_debug_implementations)]

// The layers, each using only those above it in this list:
// - `spec`, `text`, `encoding`, `error`, `limits`, `record`: the format's constants, the text
//   of stored names (trimming, Latin-1, case-blind matching), the three processors' number
//   encodings, the error and warning types (with the one warning collector), the reader's
//   bounds, and the parameter record's bytes (the one encoder and group-id allocator that the
//   model, the writer and the editor share);
// - `read/`: the borrowed, lazy reader (header → parameters → layout → frames → events → file;
//   `open` maps a file);
// - `forces/`: force plates over a read file (the types' arithmetic → options → plates →
//   compute);
// - `model`: the owned file, built from a `read::file::C3dFile` or from scratch;
// - `write/`: the writer of a model (`write`, with its `options` and `plan`), the
//   write-whole-or-not-at-all file (`atomic`) and the byte-preserving editor of a read file
//   (`edit`).
// No module imports one below it, and none imports a module that imports it back (a
// submodule does not import its parent: `write::plan` takes `WriteOptions` from
// `write::options`). `tests/in_memory/layers.rs` checks this order against the imports.
pub mod encoding;
mod error;
pub mod forces;
mod limits;
pub mod model;
mod read;
mod record;
pub mod spec;
mod text;
pub mod write;

pub use read::params;
pub use write::edit;

pub use encoding::{Processor, Storage};
pub use error::{Malformed, OpenError, ReadError, Warning, WarningCode, WriteError};
pub use limits::Limits;
pub use model::C3d;
pub use read::events::{Clock, Event, EventSource};
pub use read::file::C3dFile;
pub use read::frames::{Frame, Frames, Point};
pub use read::header::{Header, HeaderEvent};
pub use read::layout::{metres_per_unit, AnalogInfo, Layout, PointInfo, RotationInfo};
pub use read::open::FileData;
pub use read::params::{DataType, Group, Parameter, Parameters};
pub use write::edit::Editor;
pub use write::WriteOptions;

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
