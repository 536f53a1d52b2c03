//! Writing outputs as the CLI writes them: through `c3d::write::AtomicFile` (beside the
//! target under a temporary name, renamed into place once whole), never over the input, and
//! over an existing output only with `force=True`.

use std::path::Path;

use pyo3::prelude::*;

use c3d::write::{same_file, SaveOptions};
use c3d::WriteError;

use crate::error::{bad_option, c3d_error, exists_error, os_error};

/// How `crop` and `convert` save: an existing output is replaced only with `force=True`.
pub fn save(force: bool) -> SaveOptions {
    SaveOptions::new().overwrite(force)
}

/// Refuses an output that is the input file itself.
///
/// # Errors
/// `ValueError` in the CLI's words when `target` names the file `input`.
pub fn refuse_input(target: &Path, input: &Path) -> PyResult<()> {
    if same_file(input, target) {
        return Err(bad_option(format!(
            "{}: refusing to write over an input file",
            target.display()
        )));
    }
    Ok(())
}

/// A write's I/O failure, named by the path it was writing.
pub fn at_path(e: WriteError, target: &Path) -> WriteError {
    match e {
        WriteError::Io(source) => WriteError::Path {
            path: target.to_path_buf(),
            source,
        },
        other => other,
    }
}

/// The Python exception for a failed write of what was read from `input`: the `OSError` of
/// the system call for a path that could not be written, otherwise a `C3dError` saying why
/// the file cannot be written so (an int16 overflow, a value DEC cannot hold …).
pub fn write_error(py: Python<'_>, e: WriteError, input: &Path) -> PyErr {
    match e {
        WriteError::Path { path, source } => os_error(&path, &source),
        WriteError::Exists { path } => exists_error(&path),
        other => c3d_error(py, format!("{}: {other}", input.display()), input, None),
    }
}
