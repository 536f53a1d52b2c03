//! Rust errors as Python exceptions: `C3dError` (a `ValueError`) with `.path` and `.offset` for
//! a file that is not readable C3D, the `OSError` subclass that the system's error number
//! names (`FileNotFoundError`, `PermissionError` …) for a file that cannot be opened, and
//! `ValueError` with the CLI's wording for a bad option.

use std::path::Path;

use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    c3dcut,
    C3dError,
    PyValueError,
    "A file that is not a readable C3D file, or that cannot be written as asked.\n\n\
     ``str(e)`` names the file and, where the problem is at one place, the byte offset\n\
     (``... at byte 0x200``); ``e.path`` is the path (``str``) and ``e.offset`` the byte\n\
     offset (``int``), or ``None`` when the problem is not at one place."
);

/// A `C3dError` with its message, path and byte offset.
pub fn c3d_error(py: Python<'_>, message: String, path: &Path, offset: Option<u64>) -> PyErr {
    let err = C3dError::new_err(message);
    let value = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail but for memory; the
    // exception is still raised then, without them (the class has `None` defaults).
    let _ = value.setattr("path", path.display().to_string());
    let _ = value.setattr("offset", offset);
    err
}

/// The Python exception for a failure to open or read `path`.
pub fn open_error(py: Python<'_>, e: c3d::OpenError) -> PyErr {
    match e {
        c3d::OpenError::Io { path, source } => os_error(&path, &source),
        c3d::OpenError::Read { path, source } => c3d_error(
            py,
            format!("{}: {source}", path.display()),
            &path,
            source.offset(),
        ),
        other => PyValueError::new_err(other.to_string()),
    }
}

/// The `OSError` subclass for the system's error number, with `filename` set, as Python's own
/// `open` raises it: `FileNotFoundError: [Errno 2] No such file or directory: 'walk.c3d'`.
pub fn os_error(path: &Path, source: &std::io::Error) -> PyErr {
    match source.raw_os_error() {
        Some(errno) => PyOSError::new_err((errno, strerror(source), path.display().to_string())),
        None => PyOSError::new_err(format!("{}: {source}", path.display())),
    }
}

/// The system's text for an error, without Rust's ` (os error N)` suffix.
fn strerror(e: &std::io::Error) -> String {
    let text = e.to_string();
    match text.rfind(" (os error ") {
        Some(at) => text[..at].to_string(),
        None => text,
    }
}

/// A bad option: `ValueError` with the message as given.
pub fn bad_option(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}
