//! `export --forces` (CSV or JSON Lines) and `export --mot`: each force plate's force,
//! moment, centre of pressure and free moment at every analog sample, from
//! [`c3d::forces::compute`].
//!
//! The rows are those of `export --analog`: `frame` (numbered as in the file), `sample`
//! (0-based within the frame) and `time` (the file's clock), then twelve columns per plate,
//! `FPn_Fx … FPn_Tz`, with the file's plate numbers. A file with no plates gives the header
//! and a warning; a bad plate is a warning and the others are written; a `--plates` list
//! naming a missing or bad plate, or no good plate at all, is an error (exit 2).

use std::io::Write;
use std::path::Path;

use c3d::forces::{ForceOptions, Forces, PlateForces};

use super::rows::{csv_header, Rows};
use crate::cli::ExportArgs;
use crate::output::{diag, sink, CliError};

/// Runs `export --forces` / `--mot` on the parsed `file`.
pub(super) fn run(
    file: &c3d::C3dFile<'_>,
    args: &ExportArgs,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> Result<u8, CliError> {
    let path = args.file.as_path();
    let forces = compute(file, args, path, err)?;
    let scale = if args.format.mot {
        Some(super::mot::metres_per_unit(path, &forces)?)
    } else {
        None
    };
    let mut sink = sink(out, args.output.as_deref(), args.force, &[path])?;
    let w = sink.writer();
    match scale {
        Some(scale) => {
            let options = super::mot::MotOptions {
                name: &super::output_name(args, "mot"),
                metres_per_unit: scale,
                y_up: args.y_up,
            };
            super::mot::write(file, &forces, &options, w)?;
        }
        None if args.format.json => json(file, &forces, w)?,
        None => csv(file, &forces, w)?,
    }
    sink.finish()?;
    Ok(0)
}

/// The plates' values over the frames asked for, their warnings printed (a file with no
/// plates has none and a warning; `--mot` refuses it).
fn compute(
    file: &c3d::C3dFile<'_>,
    args: &ExportArgs,
    path: &Path,
    err: &mut dyn Write,
) -> Result<Forces, CliError> {
    let frames = match args.frames {
        Some(range) => {
            let only = super::frame_indices(file, range, path)?;
            let first = file.first_frame();
            Some(first + only.start as i64..=first + only.end as i64 - 1)
        }
        None => None,
    };
    let options = ForceOptions {
        plates: (!args.plates.is_empty()).then(|| args.plates.clone()),
        frames,
        baseline: args.baseline,
        cop_threshold: args.cop_threshold,
        ..ForceOptions::default()
    };
    let forces = c3d::forces::compute(file, &options)
        .map_err(|e| CliError::msg(format!("{}: {e}", path.display())))?;
    if args.format.mot && forces.plates.is_empty() {
        return Err(CliError::msg(format!(
            "{}: the file has no force plates (FORCE_PLATFORM:USED is 0 or missing): no MOT \
             to write",
            path.display()
        )));
    }
    for w in &forces.warnings {
        diag(err, format_args!("{}: warning: {w}", path.display()));
    }
    Ok(forces)
}

/// The number of samples each plate has (all have the same).
pub(super) fn sample_count(forces: &Forces) -> usize {
    forces.plates.first().map_or(0, |p| p.force.len())
}

/// Sample `i`'s frame (numbered as in the file), sample within the frame and time.
pub(super) fn sample_at(file: &c3d::C3dFile<'_>, forces: &Forces, i: usize) -> (i64, usize, f64) {
    let per_frame = forces.samples_per_frame.max(1);
    let frame = forces.first_frame + (i / per_frame) as i64;
    let sample = i % per_frame;
    let time = file
        .clock()
        .sample_time(frame, sample, forces.samples_per_frame, forces.rate);
    (frame, sample, time)
}

/// The CSV: `frame,sample,time`, then `FPn_Fx … FPn_Tz` for each plate.
fn csv(file: &c3d::C3dFile<'_>, forces: &Forces, w: &mut dyn Write) -> Result<(), CliError> {
    let plates = &forces.plates;
    let mut header = vec!["frame".to_string(), "sample".into(), "time".into()];
    for p in plates {
        let n = p.plate.number;
        for what in ["F", "M", "COP", "T"] {
            header.extend(["x", "y", "z"].map(|axis| format!("FP{n}_{what}{axis}")));
        }
    }
    csv_header(w, &header)?;
    let mut row = Rows::new();
    for i in 0..sample_count(forces) {
        let (frame, sample, time) = sample_at(file, forces, i);
        row.int(frame);
        row.push(b',');
        row.int(sample);
        row.push(b',');
        row.csv_f64(time);
        for p in plates {
            let cells = [
                Some(p.force[i]),
                Some(p.moment[i]),
                p.cop[i],
                p.free_moment[i],
            ];
            for cell in cells {
                match cell {
                    // As analog cells are: float32 digits, more would be noise.
                    Some(v) => v.iter().for_each(|&x| {
                        row.push(b',');
                        row.csv_f32(x as f32);
                    }),
                    None => row.extend(b",,,"),
                }
            }
        }
        row.end_line(w)?;
    }
    row.flush(w)?;
    Ok(())
}

/// The JSON Lines header: the plates written, the analog rate, POINT:UNITS, and the
/// plates' warnings (`force-plate` for each bad plate …) as `info --json` gives warnings.
#[derive(serde::Serialize)]
#[serde(tag = "type", rename = "forces_header")]
struct Header<'a> {
    plates: Vec<usize>,
    rate: f64,
    samples_per_frame: usize,
    units: &'a str,
    warnings: Vec<crate::cmd::info::WarningInfo>,
}

/// One sample line's schema; the lines are written by hand ([`sample_json`]), and the tests
/// check those bytes against what `serde_json` makes of this.
#[cfg(test)]
#[derive(serde::Serialize)]
#[serde(tag = "type", rename = "sample")]
struct Sample {
    frame: i64,
    sample: usize,
    time: f64,
    plates: Vec<PlateSample>,
}

/// One plate of a [`Sample`].
#[cfg(test)]
#[derive(serde::Serialize)]
struct PlateSample {
    number: usize,
    force: [f64; 3],
    moment: [f64; 3],
    cop: Option<[f64; 3]>,
    free_moment: Option<[f64; 3]>,
}

/// JSON Lines: the header, then one line per sample.
fn json(file: &c3d::C3dFile<'_>, forces: &Forces, w: &mut dyn Write) -> Result<(), CliError> {
    let header = Header {
        plates: forces.plates.iter().map(|p| p.plate.number).collect(),
        rate: forces.rate,
        samples_per_frame: forces.samples_per_frame,
        units: &forces.units,
        warnings: forces
            .warnings
            .iter()
            .map(crate::cmd::info::WarningInfo::of_file)
            .collect(),
    };
    serde_json::to_writer(&mut *w, &header)?;
    w.write_all(b"\n")?;
    let mut row = Rows::new();
    for i in 0..sample_count(forces) {
        let (frame, sample, time) = sample_at(file, forces, i);
        sample_json(&mut row, (frame, sample, time), &forces.plates, i);
        row.end_line(w)?;
    }
    row.flush(w)?;
    Ok(())
}

/// A sample line without its newline, byte for byte what `serde_json` makes of the
/// tests' `Sample` schema.
fn sample_json(
    row: &mut Rows,
    (frame, sample, time): (i64, usize, f64),
    plates: &[PlateForces],
    i: usize,
) {
    row.extend(br#"{"type":"sample","frame":"#);
    row.int(frame);
    row.extend(br#","sample":"#);
    row.int(sample);
    row.extend(br#","time":"#);
    row.json_f64(time);
    row.extend(br#","plates":["#);
    for (k, p) in plates.iter().enumerate() {
        if k > 0 {
            row.push(b',');
        }
        row.extend(br#"{"number":"#);
        row.int(p.plate.number);
        let fields: [(&[u8], Option<[f64; 3]>); 4] = [
            (br#","force":"#, Some(p.force[i])),
            (br#","moment":"#, Some(p.moment[i])),
            (br#","cop":"#, p.cop[i]),
            (br#","free_moment":"#, p.free_moment[i]),
        ];
        for (key, v) in fields {
            row.extend(key);
            json_triple(row, v);
        }
        row.push(b'}');
    }
    row.extend(b"]}");
}

/// `[x,y,z]`, or `null` for an undefined value.
fn json_triple(row: &mut Rows, v: Option<[f64; 3]>) {
    match v {
        Some([x, y, z]) => {
            row.push(b'[');
            row.json_f64(x);
            row.push(b',');
            row.json_f64(y);
            row.push(b',');
            row.json_f64(z);
            row.push(b']');
        }
        None => row.extend(b"null"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plate(number: usize, samples: Vec<([f64; 3], Option<[f64; 3]>)>) -> PlateForces {
        PlateForces {
            plate: c3d::forces::ForcePlate {
                number,
                plate_type: 2,
                channels: vec![1, 2, 3, 4, 5, 6],
                corners: [[0.0; 3]; 4],
                origin: [0.0; 3],
                cal_matrix: None,
                centre: [0.0; 3],
                size: [0.0; 2],
                error: None,
            },
            force: samples.iter().map(|s| s.0).collect(),
            moment: samples.iter().map(|s| s.0.map(|v| v * -1000.5)).collect(),
            cop: samples.iter().map(|s| s.1).collect(),
            free_moment: samples
                .iter()
                .map(|s| s.1.map(|c| c.map(|v| v / 3.0)))
                .collect(),
        }
    }

    #[test]
    fn sample_lines_are_what_serde_json_writes() {
        let plates = vec![
            plate(
                1,
                vec![
                    ([0.0, -0.0, 1e-7], None),
                    ([2.185889959335327, -14.9, 700.0], Some([40.5, 1e20, 0.0])),
                ],
            ),
            plate(3, vec![([1.5, 2.5, f64::NAN], Some([1.0, 2.0, 3.0])); 2]),
        ];
        for i in 0..2 {
            for (frame, sample, time) in [(1, 0, 0.0), (625, 7, 2.4995)] {
                let mut row = Rows::new();
                sample_json(&mut row, (frame, sample, time), &plates, i);
                let want = serde_json::to_string(&Sample {
                    frame,
                    sample,
                    time,
                    plates: plates
                        .iter()
                        .map(|p| PlateSample {
                            number: p.plate.number,
                            force: p.force[i],
                            moment: p.moment[i],
                            cop: p.cop[i],
                            free_moment: p.free_moment[i],
                        })
                        .collect(),
                })
                .expect("serialises");
                assert_eq!(String::from_utf8(row.buf).expect("utf-8"), want);
            }
        }
        let mut row = Rows::new();
        sample_json(&mut row, (1, 0, 0.0), &[], 0);
        assert_eq!(
            String::from_utf8(row.buf).expect("utf-8"),
            r#"{"type":"sample","frame":1,"sample":0,"time":0.0,"plates":[]}"#
        );
    }
}
