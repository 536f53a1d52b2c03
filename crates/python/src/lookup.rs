//! Markers and analog channels by name, as `cut` finds them (`c3d_cut::lookup`): exact, then
//! ignoring case, then across a `Subject:` prefix (of a subject the file names); a name that
//! matches several labels is an error listing their positions, unless `index=k` picks the
//! k-th (0-based) occurrence of one name.

use std::path::Path;

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use c3d_cut::lookup::{self, NameKind};

use crate::error::cut_error;
use crate::select::Names;

/// Markers or analog channels.
#[derive(Debug, Clone, Copy)]
pub enum Kind {
    /// POINT:LABELS.
    Marker,
    /// ANALOG:LABELS.
    Channel,
}

/// The positions of what `names` names (every label for `None`), `index` picking one
/// occurrence of a single name.
///
/// # Errors
/// `ValueError` naming the file, the name and the closest labels when a name matches none,
/// or every label it matches, with its position, when it matches several; `TypeError` for
/// `index` with anything but one name.
pub fn find(
    py: Python<'_>,
    file: &c3d::C3dFile<'_>,
    kind: Kind,
    names: Option<Names>,
    index: Option<usize>,
    path: &Path,
) -> PyResult<Vec<usize>> {
    let labels = match kind {
        Kind::Marker => file.point_info().count,
        Kind::Channel => file.analog_info().channels,
    };
    let one = |name: &str, occurrence: Option<usize>| {
        let found = match (kind, occurrence) {
            (Kind::Marker, None) => lookup::marker(file, name, NameKind::Marker),
            (Kind::Marker, Some(k)) => lookup::marker_occurrence(file, name, NameKind::Marker, k),
            (Kind::Channel, None) => lookup::channel(file, name),
            (Kind::Channel, Some(k)) => lookup::channel_occurrence(file, name, k),
        };
        found.map_err(|e| cut_error(py, e, path))
    };
    match (names, index) {
        (None, None) => Ok((0..labels).collect()),
        (Some(Names::One(name)), index) => Ok(vec![one(&name, index)?]),
        (Some(Names::Many(names)), None) => names.iter().map(|n| one(n, None)).collect(),
        (_, Some(_)) => Err(PyTypeError::new_err(
            "index= picks one occurrence of a single name: give the name as a str",
        )),
    }
}
