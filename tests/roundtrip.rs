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
            let step = C3dFile::parse(&bytes)
                .expect("parse")
                .point_info()
                .scale
                .abs();
            let (tol, res_tol) = match (file.storage(), storage) {
                (Storage::Float32, Storage::Float32) => (0.0, 0.0),
                (Storage::Int16, Storage::Int16) => (0.0, 0.0),
                (Storage::Int16, Storage::Float32) => (0.0, 0.0),
                // Float data quantised to the int16 step (and residuals to its units).
                (Storage::Float32, Storage::Int16) => {
                    let s = step;
                    (
                        s / 2.0 * 1.0001,
                        s / 2.0 * 1.0001 + file.point_info().scale.abs(),
                    )
                }
            };
            assert_same_data(&original, &back, tol, res_tol, &what);
            converted += 1;
        }
    }
    assert!(converted >= 58 * 6);
}

/// Nothing we write makes our own reader warn: every corpus file, converted to each of the six
/// encodings, reads back without a warning, except for one the source gives itself and the
/// conversion keeps as it was (its message is the source's, word for word: a parameter the
/// model copies unchanged, such as a bad description or label array).
#[test]
fn converted_corpus_files_read_back_without_warnings() {
    crate::util::require_corpus!();
    let mut checked = 0;
    let mut kept = 0;
    let mut new = Vec::new();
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
        let source: Vec<String> = file.warnings().iter().map(|w| w.message.clone()).collect();
        let model = C3d::from_file(&file);
        for (processor, storage) in ENCODINGS {
            let bytes = to_vec(&model, &WriteOptions::new(processor, storage))
                .unwrap_or_else(|e| panic!("{name} → {processor} {storage}: {e}"));
            let back = C3dFile::parse(&bytes).expect("our output parses");
            for w in back.warnings() {
                if source.contains(&w.message) {
                    kept += 1;
                } else {
                    new.push(format!("{name} → {processor} {storage}: {w}"));
                }
            }
            checked += 1;
        }
    }
    assert!(checked >= 58 * 6, "{checked}");
    assert!(
        new.is_empty(),
        "{} warnings of our own making:\n{}",
        new.len(),
        new.join("\n")
    );
    eprintln!("{checked} conversions; {kept} warnings kept from their sources");
}

/// A float32 source converted to int16 keeps each analog value within one step of
/// range / 65534 (the range taking in 0): half a step where the samples were fractions, and
/// whole codes (a whole step of `ceil(range / 65535)`, so at most one step) where whole
/// samples overflowed; int16 sources keep their codes.
#[test]
fn int16_conversion_errs_by_at_most_a_step_of_the_range() {
    crate::util::require_corpus!();
    let mut float_sources = 0;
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
        let model = C3d::from_file(&file);
        let bytes = to_vec(&model, &WriteOptions::new(file.processor(), Storage::Int16))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let back = C3dFile::parse(&bytes).expect("parses");
        let a = file.analog_info();
        if file.storage() == Storage::Int16 {
            // The source's own codes are kept.
            let again = C3d::from_file(&back);
            assert_eq!(again.analog_data, model.analog_data, "{name}: analog codes");
            continue;
        }
        float_sources += 1;
        let (mut want, mut got) = (
            vec![0.0; a.channels * a.samples_per_frame],
            vec![0.0; a.channels * a.samples_per_frame],
        );
        let mut lo = vec![0f64; a.channels];
        let mut hi = vec![0f64; a.channels];
        for frame in file.frames() {
            frame.analog_into(&mut want);
            for (i, v) in want.iter().enumerate().filter(|(_, v)| v.is_finite()) {
                let c = i % a.channels.max(1);
                lo[c] = lo[c].min(*v);
                hi[c] = hi[c].max(*v);
            }
        }
        for (frame, other) in file.frames().zip(back.frames()) {
            frame.analog_into(&mut want);
            other.analog_into(&mut got);
            for (i, (w, g)) in want
                .iter()
                .zip(&got)
                .enumerate()
                .filter(|(_, (w, _))| w.is_finite())
            {
                let c = i % a.channels.max(1);
                let step = (hi[c] - lo[c]) / 65534.0;
                // One step, plus float32's rounding of the stored scale and of the value.
                let tol = step * 1.001 + 1e-6 * w.abs().max(1e-30);
                assert!(
                    (w - g).abs() <= tol,
                    "{name}: channel {c} sample {i}: {w} → {g} (step {step})"
                );
            }
        }
    }
    assert!(float_sources >= 10, "{float_sources}");
}
