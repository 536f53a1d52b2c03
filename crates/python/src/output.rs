//! Writing an output file whole or not at all: beside its target under a temporary name,
//! renamed into place once written (as the CLI writes its outputs).

use std::io::Write;
use std::path::Path;

use pyo3::prelude::*;

use crate::error::{bad_option, os_error};

/// Writes `bytes` to `target` atomically. Refuses a target that is the file `input`; an
/// existing file of another name is replaced.
///
/// # Errors
/// `ValueError` for the input itself as target; the `OSError` of the failing call otherwise.
pub fn write_atomic(target: &Path, input: &Path, bytes: &[u8]) -> PyResult<()> {
    if same_file(input, target) {
        return Err(bad_option(format!(
            "{}: refusing to write over an input file",
            target.display()
        )));
    }
    let dir = target
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let temp = dir.join(format!(".{name}.c3dcut-{}.tmp", std::process::id()));
    let written = std::fs::File::create(&temp).and_then(|mut f| {
        f.write_all(bytes)?;
        f.sync_all()
    });
    let result = written.and_then(|()| std::fs::rename(&temp, target));
    result.map_err(|e| {
        let _ = std::fs::remove_file(&temp);
        os_error(target, &e)
    })
}

/// Whether two paths name one existing file (same device and inode on Unix).
fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(ma), Ok(mb)) => {
            #[cfg(unix)]
            {
                use std::os::unix::fs::MetadataExt;
                ma.dev() == mb.dev() && ma.ino() == mb.ino()
            }
            #[cfg(not(unix))]
            {
                let _ = (ma, mb);
                std::fs::canonicalize(a).ok() == std::fs::canonicalize(b).ok()
            }
        }
        _ => false,
    }
}
