//! Markers and analog channels by name, as `cut` finds them (`c3d_cut::lookup`): exact, then
//! ignoring case, then a `Subject:` prefix left out unless that is ambiguous.

use std::path::Path;

use pyo3::prelude::*;

use c3d_cut::lookup::{self, NameKind};

use crate::error::cut_error;

/// The indices of the markers `names` names, or of every marker for `None`.
///
/// # Errors
/// `ValueError` naming the file, the marker and the closest labels when a name matches none,
/// or the subjects when a bare name is ambiguous.
pub fn markers(
    py: Python<'_>,
    file: &c3d::C3dFile<'_>,
    names: Option<Vec<String>>,
    path: &Path,
) -> PyResult<Vec<usize>> {
    let Some(names) = names else {
        return Ok((0..file.point_info().count).collect());
    };
    names
        .iter()
        .map(|n| lookup::marker(file, n, NameKind::Marker).map_err(|e| cut_error(py, e, path)))
        .collect()
}

/// The indices of the analog channels `names` names, or of every channel for `None`.
///
/// # Errors
/// `ValueError` naming the file, the channel and the closest labels when a name matches none.
pub fn channels(
    py: Python<'_>,
    file: &c3d::C3dFile<'_>,
    names: Option<Vec<String>>,
    path: &Path,
) -> PyResult<Vec<usize>> {
    let Some(names) = names else {
        return Ok((0..file.analog_info().channels).collect());
    };
    names
        .iter()
        .map(|n| lookup::channel(file, n).map_err(|e| cut_error(py, e, path)))
        .collect()
}
