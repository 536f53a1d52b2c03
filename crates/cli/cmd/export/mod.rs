//! `c3dcut export`: points or analog channels as CSV or JSON Lines (here), force plates
//! (`forces`), and OpenSim's TRC (`trc`) and MOT (`mot`) files.

use std::io::Write;

use serde::Serialize;

use crate::cli::ExportArgs;
use crate::output::{sink, CliError};

mod forces;
mod mot;
mod rows;
mod trc;

use rows::{csv_header, Rows};

pub fn run(args: &ExportArgs, out: &mut dyn Write, err: &mut dyn Write) -> Result<u8, CliError> {
    let data = c3d::FileData::open(&args.file)?;
    let file = data.parse()?;
    super::print_warnings(err, &args.file, &file);
    if args.y_up {
        warn_if_y_up(&file, &args.file, err);
    }
    if args.forces || args.format.mot {
        return forces::run(&file, args, out, err);
    }
    if args.analog && !args.markers.is_empty() {
        // `-m` picks markers; with --analog the names are meant as channels: check them as
        // channels (an unknown one gets the closest channel names), then say which flag.
        select_channels(&file, &args.markers, &args.file)?;
        return Err(CliError::msg(format!(
            "{}: --markers picks markers; with --analog, pick channels with --channels {}",
            args.file.display(),
            args.markers.join(",")
        )));
    }
    let selected = if args.analog {
        Vec::new()
    } else {
        select_markers(&file, &args.markers, &args.file)?
    };
    let channels = select_channels(&file, &args.channels, &args.file)?;
    let mut rows = rows(&file, &selected, args.analog, &args.file, err);
    if let Some(range) = args.frames {
        let only = frame_indices(&file, range, &args.file)?;
        let start = rows.start.max(only.start);
        rows = start..rows.end.min(only.end).max(start);
    }
    let mut sink = sink(out, args.output.as_deref(), args.force, &[&args.file])?;
    let w = sink.writer();
    if args.format.trc {
        let name = output_name(args, "trc");
        let options = trc::TrcOptions {
            name: &name,
            y_up: args.y_up,
        };
        trc::write(&file, &selected, rows, &options, w)?;
        return sink.finish().map(|()| 0);
    }
    match (args.analog, args.format.json) {
        (false, false) => points_csv(&file, &selected, args.residuals, rows, w)?,
        (false, true) => points_json(&file, &selected, args.residuals, rows, w)?,
        (true, false) => analog_csv(&file, &channels, rows, w)?,
        (true, true) => analog_json(&file, &channels, rows, w)?,
    }
    sink.finish()?;
    Ok(0)
}

/// Where `cut --trc` / `--mot` writes one phase's OpenSim file.
pub(crate) struct OpenSimFile<'a> {
    /// The file to write (`<stem>_phaseNN.trc`).
    pub target: &'a std::path::Path,
    /// Replace it if it exists.
    pub force: bool,
    /// The input, which is never written over.
    pub input: &'a std::path::Path,
}

/// Writes the TRC of every marker over `frames` (numbered as in the file) to `how.target`,
/// as `export --trc --frames` does.
pub(crate) fn trc_file(
    file: &c3d::C3dFile<'_>,
    frames: std::ops::RangeInclusive<i64>,
    how: &OpenSimFile<'_>,
) -> Result<(), CliError> {
    let f0 = file.first_frame();
    let index = |frame: i64| {
        usize::try_from(frame - f0)
            .unwrap_or(0)
            .min(file.frame_count())
    };
    let rows = index(*frames.start())..index(*frames.end() + 1);
    let selected: Vec<usize> = (0..file.point_info().count).collect();
    let name = file_name(how.target);
    let options = trc::TrcOptions {
        name: &name,
        y_up: false,
    };
    let mut out = crate::output::AtomicFile::create(how.target, how.force, &[how.input])?;
    trc::write(file, &selected, rows, &options, out.writer())?;
    // A cut writes one per phase: unsynced, as the phase files are.
    out.commit_unsynced()
}

/// Writes the MOT of every plate over `frames` (numbered as in the file) to `how.target`, as
/// `export --mot --frames` does; returns the plates' warnings.
pub(crate) fn mot_file(
    file: &c3d::C3dFile<'_>,
    frames: std::ops::RangeInclusive<i64>,
    how: &OpenSimFile<'_>,
) -> Result<Vec<c3d::Warning>, CliError> {
    let options = c3d::forces::ForceOptions {
        frames: Some(frames),
        ..c3d::forces::ForceOptions::default()
    };
    let forces = c3d::forces::compute(file, &options)
        .map_err(|e| CliError::msg(format!("{}: {e}", how.input.display())))?;
    let name = file_name(how.target);
    let options = mot::MotOptions {
        name: &name,
        metres_per_unit: mot::metres_per_unit(how.input, &forces)?,
        y_up: false,
    };
    let mut out = crate::output::AtomicFile::create(how.target, how.force, &[how.input])?;
    mot::write(file, &forces, &options, out.writer())?;
    out.commit_unsynced()?;
    Ok(forces.warnings)
}

/// A path's file name, for the header of the file it names.
fn file_name(path: &std::path::Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// The name an OpenSim file gives itself in its header: the output's file name, or for stdout
/// the input's stem with `extension`.
fn output_name(args: &ExportArgs, extension: &str) -> String {
    match args.output.as_deref() {
        Some(p) if p.as_os_str() != "-" => file_name(p),
        _ => file_name(&args.file.with_extension(extension)),
    }
}

/// `--y-up` on a file that says it is Y-up already (POINT:Y_SCREEN `+Y` or `-Y`, as some
/// treadmill labs and ART record): the rotation is still applied, as asked, with a warning.
fn warn_if_y_up(file: &c3d::C3dFile<'_>, path: &std::path::Path, err: &mut dyn Write) {
    let y_screen = file
        .parameters()
        .get("POINT", "Y_SCREEN")
        .and_then(|p| p.string().or_else(|| p.strings()?.into_iter().next()));
    if let Some(axis) = y_screen.filter(|a| matches!(a.trim(), "+Y" | "-Y" | "Y")) {
        crate::output::diag(
            err,
            format_args!(
                "{}: warning: POINT:Y_SCREEN is {:?}: the file is Y-up already, and --y-up \
                 turns its Z axis up",
                path.display(),
                axis.trim()
            ),
        );
    }
}

/// A position, force or moment as written: unchanged, or turned into OpenSim's Y-up frame from
/// a Z-up lab, (x, y, z) → (x, z, −y) (`--y-up`), a rotation of −90° about x.
fn axes<T: std::ops::Neg<Output = T> + Copy>([x, y, z]: [T; 3], y_up: bool) -> [T; 3] {
    if y_up {
        [x, z, -y]
    } else {
        [x, y, z]
    }
}

/// `--frames A..B` as frame indices: numbered as in the file, inclusive, an open end being the
/// file's first or last frame; a range outside the file's frames is an error, as for `crop`.
fn frame_indices(
    file: &c3d::C3dFile<'_>,
    range: crate::cli::FrameRange,
    path: &std::path::Path,
) -> Result<std::ops::Range<usize>, CliError> {
    let (f0, f1) = (file.first_frame(), file.last_frame());
    let first = range.first.map_or(f0, i64::from);
    let last = range.last.map_or(f1, i64::from);
    if file.frame_count() == 0 || first > last || first < f0 || last > f1 {
        return Err(CliError::msg(format!(
            "{}: frames {first}..{last} are not within the file's frames {f0}..{f1}",
            path.display()
        )));
    }
    Ok((first - f0) as usize..(last - f0) as usize + 1)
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
    let a = file.analog_info();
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
        return Ok((0..file.point_info().count).collect());
    }
    names
        .iter()
        .map(|n| {
            c3d_cut::lookup::marker(file, n, c3d_cut::lookup::NameKind::Marker)
                .map_err(|e| super::cut_error(e, path))
        })
        .collect()
}

/// The indices of the analog channels asked for (`--channels`, matched as markers are), or of
/// all channels.
fn select_channels(
    file: &c3d::C3dFile<'_>,
    names: &[String],
    path: &std::path::Path,
) -> Result<Vec<usize>, CliError> {
    if names.is_empty() {
        return Ok((0..file.analog_info().channels).collect());
    }
    names
        .iter()
        .map(|n| c3d_cut::lookup::channel(file, n).map_err(|e| super::cut_error(e, path)))
        .collect()
}

fn points_csv(
    file: &c3d::C3dFile<'_>,
    selected: &[usize],
    residuals: bool,
    rows: std::ops::Range<usize>,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let labels = &file.point_info().labels;
    let mut header = vec!["frame".to_string(), "time".to_string()];
    for &j in selected {
        let label = &labels[j];
        header.extend([
            format!("{label}_x"),
            format!("{label}_y"),
            format!("{label}_z"),
        ]);
        if residuals {
            header.extend([format!("{label}_residual"), format!("{label}_cameras")]);
        }
    }
    csv_header(out, &header)?;
    let clock = file.clock();
    let mut points = vec![c3d::Point::default(); file.point_info().count];
    let mut row = Rows::new();
    for frame in file.frames().skip(rows.start).take(rows.len()) {
        frame.points_into(&mut points);
        row.int(frame.number());
        row.push(b',');
        row.csv_f64(clock.time(frame.number()));
        for &j in selected {
            let point = points[j];
            match point.position() {
                Some([x, y, z]) => {
                    for v in [x, y, z] {
                        row.push(b',');
                        row.csv_f32(v);
                    }
                }
                None => row.extend(b",,,"),
            }
            if residuals {
                // An invalid sample has neither: both cells stay empty, as its coordinates do.
                row.push(b',');
                if point.is_valid() {
                    row.csv_f32(point.residual);
                    row.push(b',');
                    row.int(point.cameras);
                } else {
                    row.push(b',');
                }
            }
        }
        row.end_line(out)?;
    }
    row.flush(out)?;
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
    // The per-frame and per-sample lines are written by hand (`frame_json`, `sample_json`);
    // these variants are their schema, which the tests check the hand-written bytes against.
    #[allow(dead_code)]
    Frame {
        frame: i64,
        time: f64,
        points: Vec<Option<[f32; 3]>>,
        #[serde(skip_serializing_if = "Option::is_none")]
        residuals: Option<Vec<Option<f32>>>,
        #[serde(skip_serializing_if = "Option::is_none")]
        cameras: Option<Vec<Option<u8>>>,
    },
    AnalogHeader {
        labels: Vec<&'a str>,
        units: &'a [String],
        rate: f64,
        samples_per_frame: usize,
    },
    #[allow(dead_code)]
    Sample {
        frame: i64,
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
    let info = file.point_info();
    json_line(
        w,
        &Line::Header {
            labels: selected.iter().map(|&j| info.labels[j].as_str()).collect(),
            rate: info.rate,
            units: &info.units,
        },
    )?;
    let clock = file.clock();
    let mut points = vec![c3d::Point::default(); info.count];
    let mut row = Rows::new();
    for frame in file.frames().skip(rows.start).take(rows.len()) {
        frame.points_into(&mut points);
        frame_json(
            &mut row,
            frame.number(),
            clock.time(frame.number()),
            selected.iter().map(|&j| points[j]),
            residuals,
        );
        row.end_line(w)?;
    }
    row.flush(w)?;
    Ok(())
}

/// A `frame` line without its newline, byte for byte what `serde_json` makes of
/// [`Line::Frame`].
fn frame_json(
    row: &mut Rows,
    number: i64,
    time: f64,
    chosen: impl Iterator<Item = c3d::Point> + Clone,
    residuals: bool,
) {
    row.extend(br#"{"type":"frame","frame":"#);
    row.int(number);
    row.extend(br#","time":"#);
    row.json_f64(time);
    row.extend(br#","points":["#);
    for (k, p) in chosen.clone().enumerate() {
        if k > 0 {
            row.push(b',');
        }
        match p.position() {
            Some([x, y, z]) => {
                row.push(b'[');
                row.json_f32(x);
                row.push(b',');
                row.json_f32(y);
                row.push(b',');
                row.json_f32(z);
                row.push(b']');
            }
            None => row.extend(b"null"),
        }
    }
    row.push(b']');
    if residuals {
        row.extend(br#","residuals":["#);
        for (k, p) in chosen.clone().enumerate() {
            if k > 0 {
                row.push(b',');
            }
            if p.is_valid() {
                row.json_f32(p.residual);
            } else {
                row.extend(b"null");
            }
        }
        row.extend(br#"],"cameras":["#);
        for (k, p) in chosen.enumerate() {
            if k > 0 {
                row.push(b',');
            }
            if p.is_valid() {
                row.int(p.cameras);
            } else {
                row.extend(b"null");
            }
        }
        row.push(b']');
    }
    row.push(b'}');
}

fn analog_csv(
    file: &c3d::C3dFile<'_>,
    channels: &[usize],
    rows: std::ops::Range<usize>,
    w: &mut dyn Write,
) -> Result<(), CliError> {
    let a = file.analog_info();
    let mut header = vec!["frame".to_string(), "sample".into(), "time".into()];
    header.extend(channels.iter().map(|&c| a.labels[c].clone()));
    csv_header(w, &header)?;
    let mut values = vec![0.0f64; a.channels * a.samples_per_frame];
    let mut row = Rows::new();
    for frame in file.frames().skip(rows.start).take(rows.len()) {
        frame.analog_into(&mut values);
        for s in 0..a.samples_per_frame {
            row.int(frame.number());
            row.push(b',');
            row.int(s);
            row.push(b',');
            row.csv_f64(analog_time(file, &frame, s));
            let sample = &values[s * a.channels..(s + 1) * a.channels];
            for &c in channels {
                row.push(b',');
                // Scales are stored as float32; more digits than that would be noise.
                row.csv_f32(sample[c] as f32);
            }
            row.end_line(w)?;
        }
    }
    row.flush(w)?;
    Ok(())
}

/// The time of sample `sample` of `frame`, on the file's clock ([`c3d::Clock`]).
fn analog_time(file: &c3d::C3dFile<'_>, frame: &c3d::Frame<'_>, sample: usize) -> f64 {
    let a = file.analog_info();
    file.clock()
        .sample_time(frame.number(), sample, a.samples_per_frame, a.rate)
}

/// A frame's number as the signed number [`c3d::Clock`] counts in (frame numbers are at most
/// 2³² + 2³², far inside `i64`).
fn analog_json(
    file: &c3d::C3dFile<'_>,
    channels: &[usize],
    rows: std::ops::Range<usize>,
    w: &mut dyn Write,
) -> Result<(), CliError> {
    let a = file.analog_info();
    let units: Vec<String> = channels
        .iter()
        .map(|&c| a.units.get(c).cloned().unwrap_or_default())
        .collect();
    json_line(
        w,
        &Line::AnalogHeader {
            labels: channels.iter().map(|&c| a.labels[c].as_str()).collect(),
            units: &units,
            rate: a.rate,
            samples_per_frame: a.samples_per_frame,
        },
    )?;
    let mut values = vec![0.0f64; a.channels * a.samples_per_frame];
    let mut chosen = vec![0.0f64; channels.len()];
    let mut row = Rows::new();
    for frame in file.frames().skip(rows.start).take(rows.len()) {
        frame.analog_into(&mut values);
        for s in 0..a.samples_per_frame {
            let sample = &values[s * a.channels..(s + 1) * a.channels];
            for (v, &c) in chosen.iter_mut().zip(channels) {
                *v = sample[c];
            }
            sample_json(
                &mut row,
                frame.number(),
                s,
                analog_time(file, &frame, s),
                &chosen,
            );
            row.end_line(w)?;
        }
    }
    row.flush(w)?;
    Ok(())
}

/// A `sample` line without its newline, byte for byte what `serde_json` makes of
/// [`Line::Sample`].
fn sample_json(row: &mut Rows, frame: i64, sample: usize, time: f64, values: &[f64]) {
    row.extend(br#"{"type":"sample","frame":"#);
    row.int(frame);
    row.extend(br#","sample":"#);
    row.int(sample);
    row.extend(br#","time":"#);
    row.json_f64(time);
    row.extend(br#","values":["#);
    for (k, v) in values.iter().enumerate() {
        if k > 0 {
            row.push(b',');
        }
        row.json_f64(*v);
    }
    row.extend(b"]}");
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Floats that print in each of the formatter's shapes: integers, fractions, exponents both ways,
    /// signed zero, subnormals, extremes.
    const AWKWARD: [f32; 12] = [
        0.0,
        -0.0,
        1.0,
        -1060.8224,
        0.1,
        1e-7,
        1.5e20,
        f32::MIN_POSITIVE,
        1e-45,
        f32::MAX,
        123_456_790.0,
        65535.0,
    ];

    fn point(x: f32, residual: f32, cameras: u8) -> c3d::Point {
        c3d::Point {
            x,
            y: -x,
            z: x * 0.5,
            residual,
            cameras,
        }
    }

    #[test]
    fn frame_lines_are_what_serde_json_writes() {
        let mut pts: Vec<c3d::Point> = AWKWARD.iter().map(|&v| point(v, 0.25, 7)).collect();
        pts.push(point(1.0, -1.0, 0)); // invalid
        for residuals in [false, true] {
            for (number, time) in [(1, 0.0), (301, 2.4916666666666667), (70000, 1e-9)] {
                let mut row = Rows::new();
                frame_json(&mut row, number, time, pts.iter().copied(), residuals);
                let want = serde_json::to_string(&Line::Frame {
                    frame: number,
                    time,
                    points: pts.iter().map(|p| p.position()).collect(),
                    residuals: residuals.then(|| {
                        pts.iter()
                            .map(|p| p.is_valid().then_some(p.residual))
                            .collect()
                    }),
                    cameras: residuals.then(|| {
                        pts.iter()
                            .map(|p| p.is_valid().then_some(p.cameras))
                            .collect()
                    }),
                })
                .expect("serialises");
                assert_eq!(String::from_utf8(row.buf).expect("utf-8"), want);
            }
        }
    }

    #[test]
    fn sample_lines_are_what_serde_json_writes() {
        let mut values: Vec<f64> = AWKWARD.iter().map(|&v| f64::from(v)).collect();
        values.extend([f64::NAN, f64::INFINITY, -549.0392456054688, 1e300]);
        for (frame, sample, time) in [(1, 0, 0.0), (12, 3, 0.0575)] {
            let mut row = Rows::new();
            sample_json(&mut row, frame, sample, time, &values);
            let want = serde_json::to_string(&Line::Sample {
                frame,
                sample,
                time,
                values: &values,
            })
            .expect("serialises");
            assert_eq!(String::from_utf8(row.buf).expect("utf-8"), want);
        }
        let mut row = Rows::new();
        sample_json(&mut row, 1, 0, 0.0, &[]);
        let want = serde_json::to_string(&Line::Sample {
            frame: 1,
            sample: 0,
            time: 0.0,
            values: &[],
        })
        .expect("serialises");
        assert_eq!(String::from_utf8(row.buf).expect("utf-8"), want);
    }
}
