//! A file's warnings (what was off but could be read: a truncated frame section, a vendor
//! quirk) surfaced as Python warnings, `C3dWarning('{path}: {message} [{code}]')`: once per
//! call of the functions that take a path (`open`, `crop`, `convert`, `cut`, `events`,
//! `write_events`); the methods of an open file emit nothing (its `warnings` lists them)
//! but what they find themselves (a bad force plate). The detector's and the cut's warnings
//! ([`c3d_cut::CutWarning`]) go the same way.

use std::path::Path;

use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;

use crate::words;

pyo3::create_exception!(
    c3dcut,
    C3dWarning,
    PyUserWarning,
    "What was off in a C3D file that could still be read, as the ``warnings`` module\n\
     shows it: ``'{path}: {message} [{code}]'``. ``w.code`` is the stable tag (e.g.\n\
     ``'truncated-frames'``), ``w.offset`` the byte offset it is about (``int``, or ``None``)\n\
     and ``w.path`` the file (``str``)."
);

/// Emits each of `warnings`, about the file at `path`, as a `C3dWarning`, at the caller's
/// line.
///
/// # Errors
/// The exception a warning raises where a filter turns warnings into errors.
pub fn emit(py: Python<'_>, path: &Path, warnings: &[c3d::Warning]) -> PyResult<()> {
    let all = warnings
        .iter()
        .map(|w| (w.code.as_str(), w.message.as_str(), w.offset));
    emit_each(py, path, all)
}

/// Emits each of a detector's or a cut's `warnings`, about the file at `path`, as a
/// `C3dWarning` (their `offset` is `None`), in Python's words.
///
/// # Errors
/// As [`emit`].
pub fn emit_cut(py: Python<'_>, path: &Path, warnings: &[c3d_cut::CutWarning]) -> PyResult<()> {
    let said: Vec<String> = warnings.iter().map(|w| words::python(&w.message)).collect();
    let all = warnings
        .iter()
        .zip(&said)
        .map(|(w, message)| (w.code.as_str(), message.as_str(), w.offset));
    emit_each(py, path, all)
}

/// Emits each `(code, message, offset)` as a `C3dWarning` about `path`.
fn emit_each<'w>(
    py: Python<'_>,
    path: &Path,
    warnings: impl Iterator<Item = (&'w str, &'w str, Option<u64>)>,
) -> PyResult<()> {
    let mut warnings = warnings.peekable();
    if warnings.peek().is_none() {
        return Ok(());
    }
    let warn = py.import("warnings")?.getattr("warn")?;
    let class = py.get_type::<C3dWarning>();
    let shown = path.display().to_string();
    for (code, message, offset) in warnings {
        let warning = class.call1((format!("{shown}: {message} [{code}]"),))?;
        warning.setattr("code", code)?;
        warning.setattr("offset", offset)?;
        warning.setattr("path", &shown)?;
        warn.call1((warning,))?;
    }
    Ok(())
}
