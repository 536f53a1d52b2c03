//! `c3dcut export`: points or analog channels as CSV or JSON Lines.

use std::fmt::Write as _;
use std::io::Write;

use serde::Serialize;

use crate::cli::ExportArgs;
use crate::output::{sink, CliError};

pub fn run(args: &ExportArgs, out: &mut dyn Write, err: &mut dyn Write) -> Result<u8, CliError> {
    let data = c3d::FileData::open(&args.file)?;
    let file = data.parse()?;
    super::print_warnings(err, &args.file, &file);
    let selected = select_markers(&file, &args.markers, &args.file)?;
    let rows = rows(&file, &selected, args.analog, &args.file, err);
    let mut sink = sink(out, args.output.as_deref(), args.force, &[&args.file])?;
    let w = sink.writer();
    match (args.analog, args.format.json) {
        (false, false) => points_csv(&file, &selected, args.residuals, rows, w)?,
        (false, true) => points_json(&file, &selected, args.residuals, rows, w)?,
        (true, false) => analog_csv(&file, rows, w)?,
        (true, true) => analog_json(&file, rows, w)?,
    }
    sink.finish()?;
    Ok(0)
}

/// The frames (indices) to write rows for: all of them, or none where a row would hold no
/// value. A damaged header can claim billions of frames of zero bytes (no points, no analog
/// channels) or 65535 analog samples per frame with no channel; rows of nothing would then fill
/// a disk, so there are none, with a warning, and the output stays bounded by the data.
fn rows(
    file: &c3d::C3dFile<'_>,
    selected: &[usize],
    analog: bool,
    path: &std::path::Path,
    err: &mut dyn Write,
) -> std::ops::Range<usize> {
    let a = file.analog();
    let nothing = if analog {
        (a.channels == 0).then(|| match a.samples_per_frame {
            0 | 1 => "the file has no analog channels: no sample rows".to_string(),
            n => format!(
                "the file has no analog channels (its header says {n} samples per frame): no sample rows"
            ),
        })
    } else {
        selected
            .is_empty()
            .then(|| "the file has no 3-D points: no frame rows".to_string())
    };
    match nothing {
        Some(why) if file.frame_count() > 0 => {
            crate::output::diag(err, format_args!("{}: warning: {why}", path.display()));
            0..0
        }
        _ => 0..file.frame_count(),
    }
}

/// The indices of the markers asked for, or of all markers.
pub fn select_markers(
    file: &c3d::C3dFile<'_>,
    names: &[String],
    path: &std::path::Path,
) -> Result<Vec<usize>, CliError> {
    if names.is_empty() {
        return Ok((0..file.points().count).collect());
    }
    names
        .iter()
        .map(|n| {
            file.point_index(n).ok_or_else(|| {
                CliError::msg(format!(
                    "{}: no marker {n:?} (markers: {})",
                    path.display(),
                    file.points().labels.join(", ")
                ))
            })
        })
        .collect()
}

/// Seconds from the start of the capture: frame 1 is time 0, as for events.
fn frame_time(frame: u64, rate: f64) -> f64 {
    if rate > 0.0 {
        (frame as f64 - 1.0) / rate
    } else {
        0.0
    }
}

fn points_csv(
    file: &c3d::C3dFile<'_>,
    selected: &[usize],
    residuals: bool,
    rows: std::ops::Range<usize>,
    w: &mut dyn Write,
) -> Result<(), CliError> {
    let mut wtr = csv::WriterBuilder::new().from_writer(w);
    let labels = &file.points().labels;
    let mut header = vec!["frame".to_string(), "time".to_string()];
    for &j in selected {
        let l = &labels[j];
        header.extend([format!("{l}_x"), format!("{l}_y"), format!("{l}_z")]);
        if residuals {
            header.extend([format!("{l}_residual"), format!("{l}_cameras")]);
        }
    }
    wtr.write_record(&header)?;
    let rate = file.points().rate;
    let mut points = vec![c3d::Point::default(); file.points().count];
    let mut cell = String::new();
    for frame in file.frames().skip(rows.start).take(rows.len()) {
        frame.points_into(&mut points);
        cell.clear();
        write!(cell, "{}", frame.number()).ok();
        wtr.write_field(&cell)?;
        cell.clear();
        write!(cell, "{}", frame_time(frame.number(), rate)).ok();
        wtr.write_field(&cell)?;
        for &j in selected {
            let p = points[j];
            match p.position() {
                Some(xyz) => {
                    for v in xyz {
                        cell.clear();
                        write!(cell, "{v}").ok();
                        wtr.write_field(&cell)?;
                    }
                }
                None => {
                    for _ in 0..3 {
                        wtr.write_field("")?;
                    }
                }
            }
            if residuals {
                cell.clear();
                if p.is_valid() {
                    write!(cell, "{}", p.residual).ok();
                }
                wtr.write_field(&cell)?;
                cell.clear();
                write!(cell, "{}", p.cameras).ok();
                wtr.write_field(&cell)?;
            }
        }
        wtr.write_record(None::<&[u8]>)?;
    }
    wtr.flush()?;
    Ok(())
}

#[derive(Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
enum Line<'a> {
    Header {
        labels: Vec<&'a str>,
        rate: f64,
        units: &'a str,
    },
    Frame {
        frame: u64,
        time: f64,
        points: Vec<Option<[f32; 3]>>,
        #[serde(skip_serializing_if = "Option::is_none")]
        residuals: Option<Vec<Option<f32>>>,
        #[serde(skip_serializing_if = "Option::is_none")]
        cameras: Option<Vec<u8>>,
    },
    AnalogHeader {
        labels: Vec<&'a str>,
        units: &'a [String],
        rate: f64,
        samples_per_frame: usize,
    },
    Sample {
        frame: u64,
        sample: usize,
        time: f64,
        values: &'a [f64],
    },
}

fn json_line(w: &mut dyn Write, line: &Line<'_>) -> Result<(), CliError> {
    serde_json::to_writer(&mut *w, line)?;
    w.write_all(b"\n")?;
    Ok(())
}

fn points_json(
    file: &c3d::C3dFile<'_>,
    selected: &[usize],
    residuals: bool,
    rows: std::ops::Range<usize>,
    w: &mut dyn Write,
) -> Result<(), CliError> {
    let info = file.points();
    json_line(
        w,
        &Line::Header {
            labels: selected.iter().map(|&j| info.labels[j].as_str()).collect(),
            rate: info.rate,
            units: &info.units,
        },
    )?;
    let mut points = vec![c3d::Point::default(); info.count];
    for frame in file.frames().skip(rows.start).take(rows.len()) {
        frame.points_into(&mut points);
        let chosen = selected.iter().map(|&j| points[j]);
        json_line(
            w,
            &Line::Frame {
                frame: frame.number(),
                time: frame_time(frame.number(), info.rate),
                points: chosen.clone().map(|p| p.position()).collect(),
                residuals: residuals.then(|| {
                    chosen
                        .clone()
                        .map(|p| p.is_valid().then_some(p.residual))
                        .collect()
                }),
                cameras: residuals.then(|| chosen.map(|p| p.cameras).collect()),
            },
        )?;
    }
    Ok(())
}

fn analog_csv(
    file: &c3d::C3dFile<'_>,
    rows: std::ops::Range<usize>,
    w: &mut dyn Write,
) -> Result<(), CliError> {
    let a = file.analog();
    let mut wtr = csv::WriterBuilder::new().from_writer(w);
    let mut header = vec!["frame".to_string(), "sample".into(), "time".into()];
    header.extend(a.labels.iter().cloned());
    wtr.write_record(&header)?;
    let mut values = vec![0.0f64; a.channels * a.samples_per_frame];
    let mut cell = String::new();
    for frame in file.frames().skip(rows.start).take(rows.len()) {
        frame.analog_into(&mut values);
        for s in 0..a.samples_per_frame {
            cell.clear();
            write!(cell, "{}", frame.number()).ok();
            wtr.write_field(&cell)?;
            cell.clear();
            write!(cell, "{s}").ok();
            wtr.write_field(&cell)?;
            cell.clear();
            write!(cell, "{}", analog_time(file, frame.number(), s)).ok();
            wtr.write_field(&cell)?;
            for v in &values[s * a.channels..(s + 1) * a.channels] {
                cell.clear();
                // Scales are stored as float32; more digits than that would be noise.
                write!(cell, "{}", *v as f32).ok();
                wtr.write_field(&cell)?;
            }
            wtr.write_record(None::<&[u8]>)?;
        }
    }
    wtr.flush()?;
    Ok(())
}

fn analog_time(file: &c3d::C3dFile<'_>, frame: u64, sample: usize) -> f64 {
    let rate = file.analog().rate;
    let spf = file.analog().samples_per_frame as f64;
    if rate > 0.0 {
        ((frame as f64 - 1.0) * spf + sample as f64) / rate
    } else {
        0.0
    }
}

fn analog_json(
    file: &c3d::C3dFile<'_>,
    rows: std::ops::Range<usize>,
    w: &mut dyn Write,
) -> Result<(), CliError> {
    let a = file.analog();
    json_line(
        w,
        &Line::AnalogHeader {
            labels: a.labels.iter().map(String::as_str).collect(),
            units: &a.units,
            rate: a.rate,
            samples_per_frame: a.samples_per_frame,
        },
    )?;
    let mut values = vec![0.0f64; a.channels * a.samples_per_frame];
    for frame in file.frames().skip(rows.start).take(rows.len()) {
        frame.analog_into(&mut values);
        for s in 0..a.samples_per_frame {
            json_line(
                w,
                &Line::Sample {
                    frame: frame.number(),
                    sample: s,
                    time: analog_time(file, frame.number(), s),
                    values: &values[s * a.channels..(s + 1) * a.channels],
                },
            )?;
        }
    }
    Ok(())
}
