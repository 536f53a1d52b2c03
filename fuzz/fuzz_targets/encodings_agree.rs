//! Any file the reader accepts: when its owned model writes as Intel, DEC and MIPS float32
//! without error, the three files decode to the same points (`c3d_fuzz::encodings_agree`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    c3d_fuzz::encodings_agree(data);
});
