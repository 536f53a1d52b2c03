//! Rust errors as Python exceptions: `C3dError` (a `ValueError`) with `.path` and `.offset` for
//! a file that is not readable C3D, the `OSError` subclass that the system's error number
//! names (`FileNotFoundError`, `PermissionError` …) for a file that cannot be opened,
//! `FileExistsError` for an output that exists, and `ValueError` for a bad argument, each in
//! Python's words (`context="Right"`, `pass force=True`; see [`crate::words`]).

use std::path::Path;

use pyo3::exceptions::{PyFileExistsError, PyOSError, PyValueError};
use pyo3::prelude::*;

use c3d_cut::CutError;

use crate::words;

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
    let err = C3dError::new_err(words::python(&message));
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
        other => bad_option(other.to_string()),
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

/// A bad argument: `ValueError` with the message in Python's words.
pub fn bad_option(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(words::python(&message.into()))
}

/// An output that exists: `FileExistsError('out.c3d: already exists (pass force=True to
/// overwrite)')`.
pub fn exists_error(path: &Path) -> PyErr {
    PyFileExistsError::new_err(format!(
        "{}: already exists (pass force=True to overwrite)",
        path.display()
    ))
}

/// The Python exception for a cut's error (or a name lookup's), prefixed with the input's
/// path unless the error names its own (an output, a folder), in Python's words.
pub fn cut_error(py: Python<'_>, e: CutError, path: &Path) -> PyErr {
    let text = words::cut_error(&e);
    let prefixed = if e.names_path() {
        text
    } else {
        format!("{}: {text}", path.display())
    };
    match e {
        CutError::Read(source) => c3d_error(py, prefixed, path, source.offset()),
        CutError::Write(_) => c3d_error(py, prefixed, path, None),
        CutError::Exists { path: out } => exists_error(&out),
        CutError::OutDir { dir, source } => os_error(&dir, &source),
        CutError::Output { path: out, source } => os_error(&out, &source),
        _ => bad_option(prefixed),
    }
}
