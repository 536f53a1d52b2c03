//! A file's map and the parse that borrows it, in one value that a Python object can own.

use std::path::Path;

use c3d::{C3dFile, FileData};

self_cell::self_cell! {
    /// A file's bytes (mapped) and the parse that borrows them, kept together.
    pub struct Parsed {
        owner: FileData,
        #[covariant]
        dependent: C3dFile,
    }
}

impl Parsed {
    /// Maps and parses the file at `path`, mapping every page at once when `populate`.
    pub fn open(path: &Path, populate: bool) -> Result<Parsed, c3d::OpenError> {
        let data = if populate {
            FileData::open_populated(path)?
        } else {
            FileData::open(path)?
        };
        Parsed::try_new(data, |data| data.parse())
    }

    /// The parsed file.
    pub fn file(&self) -> &C3dFile<'_> {
        self.borrow_dependent()
    }

    /// The path it was opened at.
    pub fn path(&self) -> &Path {
        self.borrow_owner().path()
    }
}
