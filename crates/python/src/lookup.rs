//! Markers and analog channels by name.

use std::path::Path;

use pyo3::prelude::*;

use crate::error::bad_option;

/// The indices of the markers `names` names, or of every marker for `None`.
///
/// # Errors
/// `ValueError` naming the file and the marker when a name matches no label.
pub fn markers(
    file: &c3d::C3dFile<'_>,
    names: Option<Vec<String>>,
    path: &Path,
) -> PyResult<Vec<usize>> {
    let Some(names) = names else {
        return Ok((0..file.points().count).collect());
    };
    names
        .iter()
        .map(|n| {
            file.point_index(n)
                .ok_or_else(|| bad_option(format!("{}: no marker {n:?}", path.display())))
        })
        .collect()
}

/// The indices of the analog channels `names` names, or of every channel for `None`.
///
/// # Errors
/// `ValueError` naming the file and the channel when a name matches no label.
pub fn channels(
    file: &c3d::C3dFile<'_>,
    names: Option<Vec<String>>,
    path: &Path,
) -> PyResult<Vec<usize>> {
    let Some(names) = names else {
        return Ok((0..file.analog().channels).collect());
    };
    names
        .iter()
        .map(|n| {
            file.analog_index(n)
                .ok_or_else(|| bad_option(format!("{}: no analog channel {n:?}", path.display())))
        })
        .collect()
}
