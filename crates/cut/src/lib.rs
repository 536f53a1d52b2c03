#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

// No module imports one that imports it back: the words and types the error holds (`names`,
// `spec`) import nothing of the crate (tests/import_cycles.rs checks every `use crate::`).
mod compare;
mod error;
pub mod events;
pub mod files;
mod job;
pub mod lookup;
mod names;
mod numbers;
#[cfg(feature = "plot")]
pub mod plot;
mod report;
pub mod signal;
mod spec;
mod staging;
#[doc(hidden)]
pub mod text;
mod write;

pub use error::CutError;
pub use job::{cut, CutOptions, FrameWindow};
pub use report::{BoundaryRow, CutReport, CutWarning, EventSpread, PhaseRow, Totals};
pub use signal::{Signal, SignalSpec};
pub use write::PhaseFileOptions;
#[allow(deprecated)]
pub use write::PhaseFiles;

pub use c3d;
pub use motion_phases;
