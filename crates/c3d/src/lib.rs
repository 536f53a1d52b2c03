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
//! ```no_run
//! let data = c3d::FileData::open("walk.c3d")?;
//! let file = data.parse()?;
//! println!("{} frames at {} Hz", file.frame_count(), file.points().rate);
//! if let Some(j) = file.point_index("LFIN") {
//!     for (frame, pos) in file.trajectory(j).iter().enumerate() {
//!         println!("{frame}: {pos:?}");
//!     }
//! }
//! for w in file.warnings() {
//!     eprintln!("warning: {w}");
//! }
//! # Ok::<(), c3d::OpenError>(())
//! ```
#![deny(unsafe_code)]
#![deny(missing_docs)]
#![deny(missing_debug_implementations)]

pub mod edit;
pub mod encoding;
mod error;
mod events;
mod file;
mod frames;
mod header;
mod limits;
pub mod model;
mod open;
pub mod params;
pub mod spec;
pub mod write;

pub use edit::Editor;
pub use encoding::{Processor, Storage};
pub use error::{Malformed, OpenError, ReadError, Warning, WarningCode};
pub use events::{Event, EventSource};
pub use file::{AnalogInfo, C3dFile, Layout, PointInfo, RotationInfo};
pub use frames::{Frame, Frames, Point};
pub use header::{Header, HeaderEvent};
pub use limits::Limits;
pub use model::C3d;
pub use open::FileData;
pub use params::{DataType, Group, Parameter, Parameters};
pub use write::{WriteError, WriteOptions};
