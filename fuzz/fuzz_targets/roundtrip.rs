//! Any file the reader accepts: an unedited `Editor` write reproduces it byte for byte, and its
//! owned model, written in the file's own processor and storage, either fails with an error or
//! reads back with the same frame count, labels and point validity (`c3d_fuzz::roundtrip`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    c3d_fuzz::roundtrip(data);
});
