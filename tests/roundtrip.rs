//! Conversions through the owned model: every corpus file the reader reads, written in each of
//! the six encodings and read back, holds the same values (float32 exactly, int16 within half
//! the scale the writer chose), and writing is byte-stable.

use c3d::write::{to_vec, WriteOptions};
use c3d::{C3d, C3dFile, Storage};

use crate::util::corpus_files;

// The six encodings and the model comparison are shared with the c3d crate's own tests.
#[path = "../crates/c3d/tests/in_memory/convert.rs"]
mod convert;
use convert::{assert_same_data, ENCODINGS};

fn read_back(bytes: &[u8]) -> C3d {
    let f = C3dFile::parse(bytes).expect("our output parses");
    C3d::from_file(&f)
}

#[test]
fn corpus_converts_to_every_encoding_and_back() {
    crate::util::require_corpus!();
    let mut converted = 0;
    for path in corpus_files() {
        let data = std::fs::read(&path).expect("file");
        let Ok(file) = C3dFile::parse(&data) else {
            continue;
        };
        let name = path
            .file_name()
            .expect("name")
            .to_string_lossy()
            .into_owned();
        let original = C3d::from_file(&file);
        let back_options = WriteOptions::new(file.processor(), file.storage());
        for (processor, storage) in ENCODINGS {
            let what = format!("{name} → {processor} {storage}");
            let opts = WriteOptions::new(processor, storage);
            let bytes = match to_vec(&original, &opts) {
                Ok(b) => b,
                Err(e) => panic!("{what}: {e}"),
            };
            let converted_model = read_back(&bytes);
            // Writing is deterministic: the read-back model writes the same bytes.
            assert!(
                to_vec(&converted_model, &opts).expect("rewrite") == bytes,
                "{what}: not byte-stable"
            );
            let back = read_back(&to_vec(&converted_model, &back_options).expect("convert back"));
            let step = C3dFile::parse(&bytes).expect("parse").points().scale.abs();
            let (tol, res_tol) = match (file.storage(), storage) {
                (Storage::Float32, Storage::Float32) => (0.0, 0.0),
                (Storage::Int16, Storage::Int16) => (0.0, 0.0),
                (Storage::Int16, Storage::Float32) => (0.0, 0.0),
                // Float data quantised to the int16 step (and residuals to its units).
                (Storage::Float32, Storage::Int16) => {
                    let s = step;
                    (
                        s / 2.0 * 1.0001,
                        s / 2.0 * 1.0001 + file.points().scale.abs(),
                    )
                }
            };
            assert_same_data(&original, &back, tol, res_tol, &what);
            converted += 1;
        }
    }
    assert!(converted >= 58 * 6);
}
