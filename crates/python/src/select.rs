//! The arguments that choose data: a frame range numbered as in the file, and markers or
//! channels by name.

use std::ops::Range;
use std::path::Path;

use pyo3::prelude::*;

use crate::error::bad_option;

/// `frames=(first, last)`: inclusive, numbered as in the file; `None` at either end means the
/// file's first or last frame.
pub type FrameArg = Option<(Option<i64>, Option<i64>)>;

/// Names of markers or channels: one `str`, or a sequence of them.
#[derive(Debug, FromPyObject)]
pub enum Names {
    /// One name.
    One(String),
    /// Several names, in the order wanted.
    Many(Vec<String>),
}

impl Names {
    /// The names as a list.
    pub fn into_vec(self) -> Vec<String> {
        match self {
            Names::One(name) => vec![name],
            Names::Many(names) => names,
        }
    }
}

/// The frame numbers `frames` asks for, checked against the file's: `(first, last)`.
///
/// # Errors
/// `ValueError` with the CLI's wording (`walk.c3d: frames 5..900 are not within the file's
/// frames 1..600`) when the range is empty or leaves the file's frames.
pub fn frame_numbers(
    file: &c3d::C3dFile<'_>,
    frames: FrameArg,
    path: &Path,
) -> PyResult<(i64, i64)> {
    let (f0, f1) = (file.first_frame(), file.last_frame());
    let (first, last) = match frames {
        None => (f0, f1),
        Some((a, b)) => (a.unwrap_or(f0), b.unwrap_or(f1)),
    };
    if file.frame_count() == 0 || first > last || first < f0 || last > f1 {
        return Err(bad_option(format!(
            "{}: frames {first}..{last} are not within the file's frames {f0}..{f1}",
            path.display()
        )));
    }
    Ok((first, last))
}

/// The frame indices (0-based) `frames` asks for.
///
/// # Errors
/// As [`frame_numbers`].
pub fn frame_indices(
    file: &c3d::C3dFile<'_>,
    frames: FrameArg,
    path: &Path,
) -> PyResult<Range<usize>> {
    if frames.is_none() {
        return Ok(0..file.frame_count());
    }
    let (first, last) = frame_numbers(file, frames, path)?;
    let f0 = file.first_frame();
    // Both lie within the file's frames, so the differences are frame indices.
    let index = |n: i64| usize::try_from(n - f0).unwrap_or(0);
    Ok(index(first)..index(last) + 1)
}
