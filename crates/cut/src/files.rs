//! The files of a cut: which files a batch of paths holds (folders are searched for `.c3d`
//! files), and where a file's phase files go by default.

use std::path::{Path, PathBuf};

use crate::error::CutError;

/// The files to cut: each path that is not a folder as given, and each folder's `.c3d` files
/// (any letter case), searched recursively in name order, leaving out hidden entries and the
/// `<stem>_phases` folders a cut writes beside its inputs ([`phases_dir`]).
///
/// # Errors
/// [`CutError::Folder`] when a folder cannot be read; [`CutError::NoC3dFiles`] for a folder
/// with none.
pub fn inputs(paths: &[PathBuf]) -> Result<Vec<PathBuf>, CutError> {
    let mut files = Vec::new();
    for a in paths {
        if a.is_dir() {
            let before = files.len();
            walk(a, &mut files, 0)?;
            if files.len() == before {
                return Err(CutError::NoC3dFiles { dir: a.clone() });
            }
        } else {
            files.push(a.clone());
        }
    }
    Ok(files)
}

/// The input's file name without its extension (`c3d` when it has none): the start of its
/// phase files' names.
pub fn stem(path: &Path) -> String {
    path.file_stem()
        .map_or_else(|| "c3d".into(), |s| s.to_string_lossy().into_owned())
}

/// Where the phase files of `path` go by default: `<stem>_phases` beside it.
pub fn phases_dir(path: &Path) -> PathBuf {
    path.with_file_name(format!("{}_phases", stem(path)))
}

/// Folders deeper than this are not searched (a guard against link loops).
const MAX_DEPTH: usize = 32;

fn is_c3d(p: &Path) -> bool {
    p.extension().is_some_and(|e| e.eq_ignore_ascii_case("c3d"))
}

fn walk(dir: &Path, files: &mut Vec<PathBuf>, depth: usize) -> Result<(), CutError> {
    if depth > MAX_DEPTH {
        return Ok(());
    }
    let read = |source| CutError::Folder {
        dir: dir.to_path_buf(),
        source,
    };
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(read)?
        .map(|e| e.map(|e| e.path()).map_err(read))
        .collect::<Result<_, _>>()?;
    entries.sort();
    entries.retain(|p| {
        !p.file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with('.'))
    });
    let stems: Vec<String> = entries
        .iter()
        .filter(|p| is_c3d(p) && p.is_file())
        .map(|p| stem(p))
        .collect();
    for p in entries {
        if p.is_dir() {
            let name = p
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let ours = stems.iter().any(|s| name == format!("{s}_phases"));
            if !ours {
                walk(&p, files, depth + 1)?;
            }
        } else if is_c3d(&p) {
            files.push(p);
        }
    }
    Ok(())
}
