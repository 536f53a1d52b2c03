//! Opening files from disk: memory-mapped where possible, read into memory otherwise.

use std::path::{Path, PathBuf};

use crate::error::OpenError;
use crate::limits::Limits;
use crate::read::file::C3dFile;

/// A file's bytes, memory-mapped or read, that [`C3dFile`] borrows from.
#[derive(Debug)]
pub struct FileData {
    path: PathBuf,
    bytes: Bytes,
}

#[derive(Debug)]
enum Bytes {
    Mapped(memmap2::Mmap),
    Owned(Vec<u8>),
}

impl FileData {
    /// Maps the file at `path` into memory, or reads it when mapping is not possible (pipes,
    /// empty files, some network file systems).
    ///
    /// # Errors
    /// [`OpenError::Io`] with the path when the file cannot be opened or read.
    pub fn open(path: impl AsRef<Path>) -> Result<FileData, OpenError> {
        FileData::open_mapped(path.as_ref(), false)
    }

    /// As [`FileData::open`], but the system maps every page of the file at once (Linux's
    /// `MAP_POPULATE`; elsewhere this is [`FileData::open`]): for a caller that goes on to
    /// read every frame, such as a cut into phases or a full export, for which faulting the
    /// pages in one by one as they are first touched costs more (a third of the time of
    /// reading two markers across a 135 MB file, measured on Linux). A caller that reads only
    /// the header and parameters should use [`FileData::open`], whose cost does not grow with
    /// the file.
    ///
    /// # Errors
    /// As [`FileData::open`].
    pub fn open_populated(path: impl AsRef<Path>) -> Result<FileData, OpenError> {
        FileData::open_mapped(path.as_ref(), true)
    }

    fn open_mapped(path: &Path, populate: bool) -> Result<FileData, OpenError> {
        let path = path.to_path_buf();
        let io = |source| OpenError::Io {
            path: path.clone(),
            source,
        };
        let file = std::fs::File::open(&path).map_err(io)?;
        let len = file.metadata().map_err(io)?.len();
        // Safety is not ours to promise for a mapping another process might truncate; memmap2
        // documents that. A read-only private map of a regular file is the standard trade-off
        // every mmap-based reader makes; on failure we fall back to reading.
        let mapped = if len > 0 && file.metadata().map(|m| m.is_file()).unwrap_or(false) {
            map(&file, populate).ok()
        } else {
            None
        };
        let bytes = match mapped {
            Some(m) => Bytes::Mapped(m),
            None => Bytes::Owned(std::fs::read(&path).map_err(io)?),
        };
        Ok(FileData { path, bytes })
    }

    /// Wraps bytes already in memory, with a path used in error messages.
    pub fn from_vec(path: impl Into<PathBuf>, bytes: Vec<u8>) -> FileData {
        FileData {
            path: path.into(),
            bytes: Bytes::Owned(bytes),
        }
    }

    /// The path the bytes came from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The bytes.
    pub fn bytes(&self) -> &[u8] {
        match &self.bytes {
            Bytes::Mapped(m) => m,
            Bytes::Owned(v) => v,
        }
    }

    /// Parses the bytes; errors name the path.
    ///
    /// # Errors
    /// [`OpenError::Read`] when the bytes are not a readable C3D file.
    pub fn parse(&self) -> Result<C3dFile<'_>, OpenError> {
        self.parse_with(&Limits::default())
    }

    /// Parses with explicit limits; errors name the path.
    ///
    /// # Errors
    /// As [`FileData::parse`].
    pub fn parse_with(&self, limits: &Limits) -> Result<C3dFile<'_>, OpenError> {
        C3dFile::parse_with(self.bytes(), limits).map_err(|source| OpenError::Read {
            path: self.path.clone(),
            source,
        })
    }
}

#[allow(unsafe_code)]
fn map(file: &std::fs::File, populate: bool) -> std::io::Result<memmap2::Mmap> {
    let mut options = memmap2::MmapOptions::new();
    if populate {
        options.populate();
    }
    // SAFETY: the map is read-only and private; if another process truncates the file while it
    // is mapped, reads may fault, which is the documented limit of memory-mapped readers.
    // `--no-mmap`-style callers can use `FileData::from_vec` instead.
    unsafe { options.map(file) }
}
