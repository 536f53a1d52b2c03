//! `c3dcut info`: a summary per file.

use std::io::Write;
use std::path::Path;

use serde::Serialize;

use crate::cli::InfoArgs;
use crate::output::{diag, CliError};

/// The `--json` document for one file.
#[derive(Debug, Serialize)]
pub struct Info {
    pub file: String,
    pub processor: &'static str,
    pub storage: &'static str,
    pub first_frame: i64,
    pub last_frame: i64,
    pub frame_count: usize,
    pub point_count: usize,
    pub point_rate: f64,
    pub point_units: String,
    pub analog_channels: usize,
    pub analog_rate: f64,
    pub analog_samples_per_frame: usize,
    pub point_labels: Vec<String>,
    pub analog_labels: Vec<String>,
    pub events: Vec<EventInfo>,
    /// FORCE_PLATFORM's plates (`[]` when there are none).
    pub force_plates: Vec<PlateInfo>,
    pub warnings: Vec<WarningInfo>,
}

/// One force plate as FORCE_PLATFORM describes it ([`c3d::forces::ForcePlate`]).
#[derive(Debug, Serialize)]
pub struct PlateInfo {
    /// 1-based, its position in FORCE_PLATFORM.
    pub number: usize,
    /// FORCE_PLATFORM:TYPE as stored.
    #[serde(rename = "type")]
    pub plate_type: i32,
    /// The analog channels, 1-based as stored.
    pub channels: Vec<i32>,
    /// The four corners in the lab frame, POINT:UNITS.
    pub corners: [[f64; 3]; 4],
    /// FORCE_PLATFORM:ORIGIN as stored.
    pub origin: [f64; 3],
    /// |c1 − c2| and |c2 − c3|, POINT:UNITS.
    pub size: [f64; 2],
    /// The mean of the corners.
    pub centre: [f64; 3],
    /// Why the plate's values cannot be computed, if they cannot.
    pub error: Option<String>,
}

impl PlateInfo {
    fn of(p: &c3d::forces::ForcePlate) -> PlateInfo {
        PlateInfo {
            number: p.number,
            plate_type: p.plate_type,
            channels: p.channels.clone(),
            corners: p.corners,
            origin: p.origin,
            size: p.size,
            centre: p.centre,
            error: p.error.clone(),
        }
    }
}

#[derive(Debug, Serialize)]
pub struct EventInfo {
    pub label: String,
    pub context: String,
    pub time_s: f64,
    pub frame: i64,
    pub source: &'static str,
}

/// A warning as every command's JSON gives it: a stable kebab-case code, the message, and
/// the byte offset in the file when the warning is about one place.
#[derive(Debug, Serialize)]
pub struct WarningInfo {
    pub code: String,
    pub message: String,
    pub offset: Option<u64>,
}

impl WarningInfo {
    /// A reader's warning about a C3D file.
    pub fn of_file(w: &c3d::Warning) -> WarningInfo {
        WarningInfo {
            code: w.code.as_str().to_string(),
            message: w.message.clone(),
            offset: w.offset,
        }
    }
}

impl Info {
    pub fn of(path: &Path, f: &c3d::C3dFile<'_>) -> Info {
        Info {
            file: path.display().to_string(),
            processor: f.processor().name(),
            storage: f.storage().name(),
            first_frame: f.first_frame(),
            last_frame: f.last_frame(),
            frame_count: f.frame_count(),
            point_count: f.point_info().count,
            point_rate: f.point_info().rate,
            point_units: f.point_info().units.clone(),
            analog_channels: f.analog_info().channels,
            analog_rate: f.analog_info().rate,
            analog_samples_per_frame: f.analog_info().samples_per_frame,
            point_labels: f.point_info().labels.clone(),
            analog_labels: f.analog_info().labels.clone(),
            events: f
                .events()
                .iter()
                .map(|e| EventInfo {
                    label: e.label.clone(),
                    context: e.context.clone(),
                    time_s: e.time_s,
                    frame: e.frame,
                    source: e.source.name(),
                })
                .collect(),
            force_plates: f.force_plates().iter().map(PlateInfo::of).collect(),
            warnings: f.warnings().iter().map(WarningInfo::of_file).collect(),
        }
    }
}

pub fn run(args: &InfoArgs, out: &mut dyn Write, err: &mut dyn Write) -> Result<u8, CliError> {
    let mut infos = Vec::new();
    let mut failures = 0usize;
    for path in &args.files {
        let data = match c3d::FileData::open(path) {
            Ok(d) => d,
            Err(e) => {
                diag(err, e);
                failures += 1;
                continue;
            }
        };
        match data.parse() {
            Ok(f) => {
                if !args.json {
                    super::print_warnings(err, path, &f);
                    write_text(out, &Info::of(path, &f), &f)?;
                } else {
                    infos.push(Info::of(path, &f));
                }
            }
            Err(e) => {
                diag(err, e);
                failures += 1;
            }
        }
    }
    if args.json {
        if args.files.len() == 1 {
            if let Some(i) = infos.first() {
                serde_json::to_writer_pretty(&mut *out, i)?;
                writeln!(out)?;
            }
        } else {
            serde_json::to_writer_pretty(&mut *out, &infos)?;
            writeln!(out)?;
        }
    }
    if failures > 0 {
        // Each failure has had its own line; several files get a count as well.
        if args.files.len() > 1 {
            diag(
                err,
                format_args!("{failures} of {} files could not be read", args.files.len()),
            );
        }
        return Ok(2);
    }
    Ok(0)
}

fn write_text(out: &mut dyn Write, info: &Info, file: &c3d::C3dFile<'_>) -> Result<(), CliError> {
    writeln!(out, "{}", info.file)?;
    writeln!(out, "  encoding   {} {}", info.processor, info.storage)?;
    if info.frame_count == 0 {
        // An empty range has no last frame: `10..10 (0 frames)` would read as frame 10.
        writeln!(
            out,
            "  frames     none (first frame {}, {} Hz)",
            info.first_frame, info.point_rate
        )?;
    } else {
        writeln!(
            out,
            "  frames     {}..{} ({}, {:.3} s at {} Hz)",
            info.first_frame,
            info.last_frame,
            crate::numbers::count(info.frame_count, "frame", "frames"),
            if info.point_rate > 0.0 {
                info.frame_count as f64 / info.point_rate
            } else {
                0.0
            },
            info.point_rate
        )?;
    }
    writeln!(
        out,
        "  points     {} ({}), scale {}",
        info.point_count,
        if info.point_units.is_empty() {
            "no units"
        } else {
            &info.point_units
        },
        file.point_info().scale
    )?;
    writeln!(
        out,
        "  analog     {} × {} per frame at {} Hz{}",
        crate::numbers::count(info.analog_channels, "channel", "channels"),
        crate::numbers::count(info.analog_samples_per_frame, "sample", "samples"),
        info.analog_rate,
        if file.analog_info().unsigned {
            ", unsigned"
        } else {
            ""
        }
    )?;
    if !info.point_labels.is_empty() {
        writeln!(out, "  markers    {}", info.point_labels.join(" "))?;
    }
    if !info.analog_labels.is_empty() {
        writeln!(out, "  channels   {}", info.analog_labels.join(" "))?;
    }
    if !info.events.is_empty() {
        writeln!(out, "  events     {}", info.events.len())?;
        for event in &info.events {
            writeln!(
                out,
                "    {:>9.4} s  frame {:>6}  {}{}{}  ({})",
                event.time_s,
                event.frame,
                event.context,
                if event.context.is_empty() { "" } else { " " },
                event.label,
                event.source
            )?;
        }
    }
    write_plates(out, &info.force_plates, &info.point_units)?;
    if let Some(rotation) = file.rotation() {
        writeln!(
            out,
            "  rotation   {} rotations at {} Hz, data at block {} (byte {})",
            rotation.used, rotation.rate, rotation.data_start_block, rotation.data_offset
        )?;
    }
    if !info.warnings.is_empty() {
        writeln!(out, "  warnings   {}", info.warnings.len())?;
    }
    Ok(())
}

/// The plates, one line each: number, type, channels, size, centre, and why a plate cannot
/// be computed.
fn write_plates(out: &mut dyn Write, plates: &[PlateInfo], units: &str) -> Result<(), CliError> {
    if plates.is_empty() {
        return Ok(());
    }
    writeln!(out, "  plates     {}", plates.len())?;
    let n = crate::numbers::fmt;
    for p in plates {
        let channels: Vec<String> = p.channels.iter().map(i32::to_string).collect();
        write!(
            out,
            "    {}  type {}  channels {}  {} × {} {units}  centre ({}, {}, {})",
            p.number,
            p.plate_type,
            if channels.is_empty() {
                "none".to_string()
            } else {
                channels.join(",")
            },
            n(p.size[0]),
            n(p.size[1]),
            n(p.centre[0]),
            n(p.centre[1]),
            n(p.centre[2]),
        )?;
        match &p.error {
            Some(e) => writeln!(out, "  error: {e}")?,
            None => writeln!(out)?,
        }
    }
    Ok(())
}
