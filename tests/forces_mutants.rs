//! FORCE_PLATFORM mutants of real plate files: every damaged parameter gives the plate an
//! error naming that parameter, a `force-plate` warning (the other plates are still computed)
//! or a one-line error, and never a panic or a hang. Each mutant is made with the c3d Editor,
//! which keeps every other byte of the file.

use c3d::forces::{self, ForceOptions};
use c3d::model::Value;
use c3d::{C3dFile, Editor, WarningCode};

use crate::util::corpus_file;

/// One mutation: the parameter changed, how, and the parameter the error must name (`None`
/// where the value is still good, or the damage is to the group as a whole).
struct Mutant {
    what: String,
    name: &'static str,
    how: How,
    names: Option<&'static str>,
}

/// How a parameter is changed.
enum How {
    /// A new value, through the Editor.
    Set(Value),
    /// Float element `index` overwritten in place with a value that is not finite (the
    /// Editor refuses to write one; a DEC file gets the reserved operand, its NaN).
    NotFinite { index: usize, infinite: bool },
}

/// A mutant that sets `name` to `value`.
fn set(what: String, name: &'static str, value: Value, names: Option<&'static str>) -> Mutant {
    Mutant {
        what,
        name,
        how: How::Set(value),
        names,
    }
}

/// The mutants of a file whose plates are `file`'s: CHANNEL 0, −1 and past ANALOG:USED;
/// TYPE 0, 5 and 99; CORNERS and ORIGIN short, NaN, infinite or not numbers; CAL_MATRIX of
/// the wrong size; USED past the other parameters' plates, negative and absurd; ZERO odd.
fn mutants(file: &C3dFile<'_>) -> Vec<Mutant> {
    let p = file.parameters();
    let numbers = |name: &str| {
        p.get("FORCE_PLATFORM", name)
            .and_then(|q| q.numbers())
            .unwrap_or_default()
    };
    let dims = |name: &str| {
        p.get("FORCE_PLATFORM", name)
            .map(|q| q.dims.to_vec())
            .unwrap_or_default()
    };
    let plates = file.force_plates().len();
    let used = file.analog_info().channels as i16;
    let type4 = (file.force_plates()[0].plate_type == 4).then_some("CAL_MATRIX");
    let mut out = Vec::new();
    let channel: Vec<i16> = numbers("CHANNEL").iter().map(|&c| c as i16).collect();
    for bad in [0, -1, used + 1, i16::MAX] {
        let mut data = channel.clone();
        data[0] = bad;
        let value = Value::Int16 {
            dims: dims("CHANNEL"),
            data,
        };
        out.push(set(
            format!("CHANNEL {bad}"),
            "CHANNEL",
            value,
            Some("CHANNEL"),
        ));
    }
    let one = Value::Int16 {
        dims: vec![1, plates as u8],
        data: vec![1; plates],
    };
    out.push(set(
        "CHANNEL 1 per plate".into(),
        "CHANNEL",
        one,
        Some("CHANNEL"),
    ));
    let types: Vec<i16> = numbers("TYPE").iter().map(|&t| t as i16).collect();
    for bad in [0, 5, 99, -3] {
        let mut t = types.clone();
        t[0] = bad;
        out.push(set(
            format!("TYPE {bad}"),
            "TYPE",
            Value::int16s(t),
            Some("TYPE"),
        ));
    }
    let empty = Value::Int16 {
        dims: vec![0],
        data: vec![],
    };
    out.push(set("TYPE empty".into(), "TYPE", empty, Some("TYPE")));
    for name in ["CORNERS", "ORIGIN"] {
        let v: Vec<f32> = numbers(name).iter().map(|&x| x as f32).collect();
        let short = Value::floats(v[..(plates - 1) * v.len() / plates + 2].to_vec());
        out.push(set(format!("{name} short"), name, short, Some(name)));
        out.push(set(
            format!("{name} text"),
            name,
            Value::string("not numbers"),
            Some(name),
        ));
        for (infinite, label) in [(false, "NaN"), (true, "infinite")] {
            // An element of plate 1 (a corner's y, or ORIGIN's y).
            let how = How::NotFinite { index: 1, infinite };
            out.push(Mutant {
                what: format!("{name} {label}"),
                name,
                how,
                names: Some(name),
            });
        }
    }
    let flat = vec![0.0f32; 12 * plates];
    let flat = Value::Float {
        dims: vec![3, 4, plates as u8],
        data: flat,
    };
    out.push(set(
        "CORNERS all at one point".into(),
        "CORNERS",
        flat,
        Some("CORNERS"),
    ));
    for shape in [[6u8, 5], [5, 5], [36, 1], [6, 6]] {
        let n = if shape == [6, 6] {
            0
        } else {
            usize::from(shape[0]) * usize::from(shape[1]) * plates
        };
        let last = if n == 0 { 0 } else { plates as u8 };
        let value = Value::Float {
            dims: vec![shape[0], shape[1], last],
            data: vec![1.0; n],
        };
        let what = format!("CAL_MATRIX {}×{}×{last}", shape[0], shape[1]);
        out.push(set(what, "CAL_MATRIX", value, type4));
    }
    for bad in [plates as i16 + 1, -1, i16::MAX, 0] {
        out.push(set(format!("USED {bad}"), "USED", Value::int16(bad), None));
    }
    for zero in [[30, 2], [i16::MIN, i16::MAX], [-5, -1]] {
        out.push(set(
            format!("ZERO {zero:?}"),
            "ZERO",
            Value::int16s(zero.to_vec()),
            None,
        ));
    }
    out
}

/// The file's bytes with one FORCE_PLATFORM parameter changed.
fn mutate(file: &C3dFile<'_>, data: &[u8], name: &str, how: How) -> Vec<u8> {
    match how {
        How::Set(value) => {
            let mut edit = Editor::new(file);
            edit.set_parameter("FORCE_PLATFORM", name, value)
                .expect("the editor takes it");
            edit.to_vec().expect("writes")
        }
        How::NotFinite { index, infinite } => {
            let p = file
                .parameters()
                .get("FORCE_PLATFORM", name)
                .expect("the parameter");
            assert_eq!(
                p.data_type,
                c3d::DataType::Float,
                "{name} is stored as floats"
            );
            let value = if infinite { f32::INFINITY } else { f32::NAN };
            let bytes = match file.processor() {
                c3d::Processor::Intel => value.to_le_bytes(),
                c3d::Processor::Mips => value.to_be_bytes(),
                // F-float has neither: sign set with exponent 0 is its reserved operand.
                c3d::Processor::Dec => [0x00, 0x80, 0x00, 0x00],
            };
            let mut out = data.to_vec();
            let at = p.data_offset + 4 * index;
            out[at..at + 4].copy_from_slice(&bytes);
            out
        }
    }
}

/// Computes every way the CLI asks: all plates, each plate, the baseline, a frame window.
fn exercise(file: &C3dFile<'_>, what: &str) -> Vec<String> {
    let mut said = Vec::new();
    let count = file.force_plates().len();
    let last = file.last_frame();
    let asks = [
        ForceOptions::default(),
        ForceOptions {
            baseline: true,
            ..ForceOptions::default()
        },
        ForceOptions {
            frames: Some(last..=last),
            ..ForceOptions::default()
        },
    ];
    let singles = (1..=count.min(3) + 1).map(|n| ForceOptions {
        plates: Some(vec![n]),
        ..ForceOptions::default()
    });
    for options in asks.into_iter().chain(singles) {
        match forces::compute(file, &options) {
            Ok(out) => {
                for w in &out.warnings {
                    assert_eq!(w.code, WarningCode::ForcePlate, "{what}: {w}");
                    said.push(w.message.clone());
                }
                for p in &out.plates {
                    assert!(p.plate.error.is_none(), "{what}");
                    assert!(
                        p.force.iter().flatten().all(|v| !v.is_infinite()),
                        "{what}: infinite force"
                    );
                }
            }
            Err(e) => {
                let text = e.to_string();
                assert!(!text.contains('\n') && !text.is_empty(), "{what}: {text:?}");
                said.push(text);
            }
        }
    }
    said
}

#[test]
fn force_platform_mutants_give_warnings_or_one_line_errors() {
    crate::util::require_corpus!();
    let started = std::time::Instant::now();
    let files = [
        "c3dorg-s28-dynamic.C3D",           // type 1
        "c3dorg-s10-TYPE-2.C3D",            // type 2, one plate
        "ezc3d-Kistler.c3d",                // type 3
        "c3dorg-s17-128analogchannels.c3d", // 14 type-3 plates
        "c3dorg-s10-TYPE-4.C3D",            // type 4
        "c3dorg-s00-MAC-Walk1.c3d",         // two type-4 plates
    ];
    let mut made = 0;
    for name in files {
        let data = std::fs::read(corpus_file(name)).expect("corpus file");
        let file = C3dFile::parse(&data).expect("parses");
        assert!(!file.force_plates().is_empty(), "{name} has plates");
        for m in mutants(&file) {
            let what = format!("{name} with {}", m.what);
            let bytes = mutate(&file, &data, m.name, m.how);
            let mutant = C3dFile::parse(&bytes).expect("a FORCE_PLATFORM mutant still parses");
            made += 1;
            let plates = mutant.force_plates();
            let said = exercise(&mutant, &what);
            if let Some(param) = m.names {
                // A plate says what is wrong with it, and so does the warning or the error.
                let param = format!("FORCE_PLATFORM:{param}");
                let errors: Vec<&str> = plates.iter().filter_map(|p| p.error.as_deref()).collect();
                assert!(
                    errors.iter().any(|e| e.contains(&param)),
                    "{what}: {errors:?}"
                );
                assert!(
                    said.iter().any(|s| s.contains(&param)),
                    "{what}: nothing said of {param}: {said:?}"
                );
            }
        }
    }
    println!(
        "{made} FORCE_PLATFORM mutants of {} plate files in {:.1?}",
        files.len(),
        started.elapsed()
    );
    assert!(made >= 150, "{made}");
}
