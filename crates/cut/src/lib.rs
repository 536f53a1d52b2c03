#![doc = include_str!("../README.md")]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod compare;
mod error;
pub mod events;
pub mod files;
mod job;
pub mod lookup;
pub mod numbers;
#[cfg(feature = "plot")]
pub mod plot;
mod report;
pub mod signal;
mod write;

pub use error::CutError;
pub use job::{cut, CutOptions, FrameWindow};
pub use report::{BoundaryRow, CutReport, CutWarning, EventSpread, PhaseRow, Totals};
pub use signal::{Signal, SignalSpec};
pub use write::PhaseFiles;

pub use c3d;
pub use motion_phases;
