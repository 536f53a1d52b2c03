//! An event as the stages find it, before it gets its frame, and the detection's warnings:
//! shared by the plate and marker stages and the module that merges them.

use crate::report::CutWarning;

/// An event before it gets its frame: the label is strike or off, the side is
/// `Some(Left)`, `Some(Right)` or unknown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Found {
    /// Seconds on the file's clock.
    pub time_s: f64,
    /// A strike (true) or an off.
    pub strike: bool,
    /// `Some(0)` left, `Some(1)` right, `None` unknown.
    pub side: Option<usize>,
    /// The plate number for a plate event.
    pub plate: Option<usize>,
}

/// A warning of the detection.
pub(crate) fn warning(code: &str, message: String) -> CutWarning {
    CutWarning {
        code: code.to_string(),
        message,
        offset: None,
    }
}
