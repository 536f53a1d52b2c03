//! Any bytes: the reader, under tight limits, returns an error or a file on which every group,
//! parameter, frame, point, analog sample, trajectory, channel and event accessor, and the
//! force plates' computation, works without panicking, and the bulk and one-at-a-time views
//! agree (`c3d_fuzz::parse`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    c3d_fuzz::parse(data);
});
