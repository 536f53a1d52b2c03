//! The reader: borrowed, lazy views over a file's bytes. Each module uses only those before it:
//! the header, the parameter section, the data layout worked out from both, the frames decoded
//! with it, the events, and the file that joins them; `open` maps a file from disk.

pub mod events;
pub mod file;
pub mod frames;
pub mod header;
pub mod layout;
pub mod open;
pub mod params;
