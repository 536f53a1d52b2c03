//! The arguments that choose data: a frame range numbered as in the file, and markers or
//! channels by name. A value of the wrong type is a `TypeError` that says what was expected.

use std::ops::Range;
use std::path::Path;

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyList, PyString, PyTuple};

use crate::error::bad_option;

/// `frames=(first, last)`: inclusive, numbered as in the file; `None` at either end means the
/// file's first or last frame.
pub type FrameArg = Option<Frames>;

/// The pair `(first, last)` a `frames=` argument gives.
#[derive(Debug, Clone, Copy)]
pub struct Frames(pub Option<i64>, pub Option<i64>);

/// The name of a value's type, for a `TypeError`.
fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".into(), |n| n.to_string())
}

impl<'a, 'py> FromPyObject<'a, 'py> for Frames {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Frames> {
        let expected = || {
            PyTypeError::new_err(format!(
                "expected (first, last): a tuple of two frame numbers (int or None), got {}",
                type_name(&obj)
            ))
        };
        let is_pair = obj.cast::<PyTuple>().is_ok() || obj.cast::<PyList>().is_ok();
        if !is_pair || obj.len().ok() != Some(2) {
            return Err(expected());
        }
        let end = |i: usize| -> PyResult<Option<i64>> {
            let v = obj.get_item(i)?;
            if v.is_none() {
                return Ok(None);
            }
            v.extract::<i64>().map(Some).map_err(|_| {
                PyTypeError::new_err(format!(
                    "expected (first, last): a tuple of two frame numbers (int or None), got \
                     {} at position {i}",
                    type_name(&v)
                ))
            })
        };
        Ok(Frames(end(0)?, end(1)?))
    }
}

/// Names of markers or channels: one `str` (the array has no name axis), or a sequence of
/// them (it has one).
#[derive(Debug)]
pub enum Names {
    /// One name.
    One(String),
    /// Several names, in the order wanted.
    Many(Vec<String>),
}

impl<'a, 'py> FromPyObject<'a, 'py> for Names {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Names> {
        if let Ok(s) = obj.cast::<PyString>() {
            return Ok(Names::One(s.extract::<String>()?));
        }
        let expected = |got: String| {
            PyTypeError::new_err(format!(
                "expected a name (str) or a list of names (list of str), got {got}"
            ))
        };
        if obj.cast::<PyList>().is_err() && obj.cast::<PyTuple>().is_err() {
            return Err(expected(type_name(&obj)));
        }
        let mut names = Vec::new();
        for item in obj.try_iter()? {
            let item = item?;
            match item.cast::<PyString>() {
                Ok(s) => names.push(s.extract::<String>()?),
                Err(_) => return Err(expected(format!("a list holding {}", type_name(&item)))),
            }
        }
        Ok(Names::Many(names))
    }
}

impl Names {
    /// Whether one bare name was given (the result has no name axis).
    pub fn is_one(names: Option<&Names>) -> bool {
        matches!(names, Some(Names::One(_)))
    }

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
/// `ValueError` (`walk.c3d: frames 5..900 are not within the file's frames 1..600`) when the
/// range is empty or leaves the file's frames.
pub fn frame_numbers(
    file: &c3d::C3dFile<'_>,
    frames: FrameArg,
    path: &Path,
) -> PyResult<(i64, i64)> {
    let (f0, f1) = (file.first_frame(), file.last_frame());
    let (first, last) = match frames {
        None => (f0, f1),
        Some(Frames(a, b)) => (a.unwrap_or(f0), b.unwrap_or(f1)),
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
