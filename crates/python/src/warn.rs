//! A file's warnings (what was off but could be read: a truncated frame section, a vendor
//! quirk) surfaced as Python warnings, `C3dWarning('{path}: {message} [{code}]')`: once per
//! call of the functions that take a path (`open`, `crop`, `convert`, `cut`); the methods of
//! an open file emit nothing (its `warnings` lists them).

use std::path::Path;

use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;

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
    if warnings.is_empty() {
        return Ok(());
    }
    let warn = py.import("warnings")?.getattr("warn")?;
    let class = py.get_type::<C3dWarning>();
    let shown = path.display().to_string();
    for w in warnings {
        let code = w.code.as_str();
        let warning = class.call1((format!("{shown}: {} [{code}]", w.message),))?;
        warning.setattr("code", code)?;
        warning.setattr("offset", w.offset)?;
        warning.setattr("path", &shown)?;
        warn.call1((warning,))?;
    }
    Ok(())
}
