//! What a pickled `C3dFile` carries to another process: the file's absolute path, its size
//! and its modification time in nanoseconds. The other process opens the file again and
//! refuses one that has changed since, rather than read other data under the same name.

use std::path::{Path, PathBuf};
use std::time::UNIX_EPOCH;

/// A file as it was when opened.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Stamp {
    /// The absolute path.
    pub path: PathBuf,
    /// Its length in bytes.
    pub size: u64,
    /// Its modification time, in nanoseconds since the Unix epoch (negative before it).
    pub mtime_ns: i128,
}

impl Stamp {
    /// The stamp of the file at `path` now.
    ///
    /// # Errors
    /// The `stat` call's error.
    pub fn of(path: &Path) -> std::io::Result<Stamp> {
        let absolute = std::path::absolute(path)?;
        let meta = std::fs::metadata(&absolute)?;
        let mtime_ns = meta
            .modified()
            .map_or(0, |t| match t.duration_since(UNIX_EPOCH) {
                Ok(after) => after.as_nanos() as i128,
                Err(before) => -(before.duration().as_nanos() as i128),
            });
        Ok(Stamp {
            path: absolute,
            size: meta.len(),
            mtime_ns,
        })
    }

    /// How the file at the same path differs now, in words; `None` when it does not.
    pub fn changed(&self, now: &Stamp) -> Option<String> {
        if self.size != now.size {
            Some(format!(
                "its size changed from {} to {} bytes",
                self.size, now.size
            ))
        } else if self.mtime_ns != now.mtime_ns {
            Some(format!(
                "its modification time changed from {} to {} ns",
                self.mtime_ns, now.mtime_ns
            ))
        } else {
            None
        }
    }
}
