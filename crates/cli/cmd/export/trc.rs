//! `export --trc`: markers in OpenSim's TRC layout (`PathFileType 4`), which
//! `opensim.TimeSeriesTableVec3(path)` and OpenSim's GUI read.
//!
//! ```text
//! PathFileType 4 (X/Y/Z) walk.trc
//! DataRate CameraRate NumFrames NumMarkers Units OrigDataRate OrigDataStartFrame OrigNumFrames
//! 250 250 1249 44 mm 250 1 1249
//! Frame# Time RTH1 · · RFHD · · …
//!  · X1 Y1 Z1 X2 Y2 Z2 …
//!
//! 1 0 812.5 -41.25 903 …
//! ```
//! Every line is tab-separated (a `·` above is an empty cell between two tabs), with the
//! tabs where OpenSim's own writer puts them (the column lines and each row end with one).
//! Frames are numbered as in the file, times are those of
//! `export` (the file's clock), coordinates are in POINT:UNITS, printed as the CSV export
//! prints them; an invalid sample is three empty cells. The `Orig…` fields describe the
//! whole file, the others the rows written (`--frames`, `--markers`).

use std::io::Write;

use super::rows::Rows;
use crate::output::CliError;

/// What a TRC file holds besides the samples: its name and whether to turn Z-up into Y-up.
pub(super) struct TrcOptions<'a> {
    /// The name on the `PathFileType` line: the output file's name.
    pub name: &'a str,
    /// Map (x, y, z) to (x, z, −y) (`--y-up`).
    pub y_up: bool,
}

/// Writes the markers `selected` (point indices) over the frames `rows` (indices) as TRC.
pub(super) fn write(
    file: &c3d::C3dFile<'_>,
    selected: &[usize],
    rows: std::ops::Range<usize>,
    options: &TrcOptions<'_>,
    w: &mut dyn Write,
) -> Result<(), CliError> {
    header(file, selected, rows.len(), options.name, w)?;
    let clock = file.clock();
    let mut points = vec![c3d::Point::default(); file.point_info().count];
    let mut row = Rows::new();
    for frame in file.frames().skip(rows.start).take(rows.len()) {
        frame.points_into(&mut points);
        row.int(frame.number());
        row.push(b'\t');
        row.csv_f64(clock.time(frame.number()));
        for &j in selected {
            match points[j].position() {
                Some(p) => {
                    for v in super::axes(p, options.y_up) {
                        row.push(b'\t');
                        row.csv_f32(v);
                    }
                }
                None => row.extend(b"\t\t\t"),
            }
        }
        // OpenSim's own writer ends each row with a tab; its reader drops the empty field
        // after a row's last tab, so without one a last marker's empty cells would be short.
        row.push(b'\t');
        row.end_line(w)?;
    }
    row.flush(w)?;
    Ok(())
}

/// The five header lines and the blank line that ends them.
fn header(
    file: &c3d::C3dFile<'_>,
    selected: &[usize],
    frames: usize,
    name: &str,
    w: &mut dyn Write,
) -> Result<(), CliError> {
    let info = file.point_info();
    let mut numbers = Rows::new();
    let rate = {
        numbers.csv_f64(info.rate);
        String::from_utf8_lossy(&std::mem::take(&mut numbers.buf)).into_owned()
    };
    writeln!(w, "PathFileType\t4\t(X/Y/Z)\t{}", cell(name))?;
    writeln!(
        w,
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\t\
         OrigDataStartFrame\tOrigNumFrames"
    )?;
    writeln!(
        w,
        "{rate}\t{rate}\t{frames}\t{}\t{}\t{rate}\t{}\t{}",
        selected.len(),
        cell(&info.units),
        file.first_frame(),
        file.frame_count()
    )?;
    // Tabs as OpenSim's writer puts them: each name heads its three columns.
    write!(w, "Frame#\tTime\t")?;
    for &j in selected {
        write!(w, "{}\t\t\t", cell(&info.labels[j]))?;
    }
    write!(w, "\n\t\t")?;
    for k in 1..=selected.len() {
        write!(w, "X{k}\tY{k}\tZ{k}\t")?;
    }
    writeln!(w, "\n")?;
    Ok(())
}

/// A header cell: tabs and line breaks (which would shift or end the line) as spaces.
fn cell(s: &str) -> std::borrow::Cow<'_, str> {
    if s.contains(['\t', '\n', '\r']) {
        s.replace(['\t', '\n', '\r'], " ").into()
    } else {
        s.into()
    }
}
