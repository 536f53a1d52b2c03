//! A 4-byte frame-range selector followed by a file: when the file parses, an `Editor` crop to
//! the chosen frames fails with an error or writes a file that parses and holds exactly those
//! raw frames, numbered as chosen (`c3d_fuzz::crop`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    c3d_fuzz::crop(data);
});
