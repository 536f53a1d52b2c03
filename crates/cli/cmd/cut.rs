//! `c3dcut cut`: find the repeating phases of a movement and write each to its own C3D file.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::cli::{BoundaryArg, CutArgs, MethodArg};
use crate::output::{diag, AtomicFile, CliError};
use motion_phases::signal::{self, Axis, Plane};
use motion_phases::{Boundary, Config, Method};

/// What was segmented, ready to report.
#[derive(Debug, Serialize)]
struct Report {
    file: String,
    signal: String,
    units: String,
    rate_hz: f64,
    method: Method,
    boundary: Boundary,
    midline: f64,
    first_frame: u32,
    frame_count: usize,
    phases: Vec<PhaseRow>,
    warnings: Vec<String>,
    params: motion_phases::Params,
    out_dir: Option<String>,
}

/// One phase, frames numbered as in the original file.
#[derive(Debug, Serialize)]
struct PhaseRow {
    phase: usize,
    start_frame: u64,
    end_frame: u64,
    frames: usize,
    max: f64,
    min: f64,
    mean: f64,
    range: f64,
    duration_s: f64,
    /// The opposite extreme: in rowing, the finish between two catches.
    finish_frame: u64,
    drive_s: f64,
    recovery_s: f64,
    drive_recovery_ratio: Option<f64>,
    rate_per_min: Option<f64>,
    valid_frames: usize,
    flags: Vec<motion_phases::PhaseFlag>,
    /// Robust: the local threshold and period the detector used here.
    #[serde(skip_serializing_if = "Option::is_none")]
    local: Option<motion_phases::PhaseLocal>,
    file: Option<String>,
}

pub fn run(args: &CutArgs, out: &mut dyn Write, err: &mut dyn Write) -> Result<u8, CliError> {
    if args.plot.is_some() && args.files.len() > 1 {
        return Err(CliError::msg("--plot draws one file; give a single FILE"));
    }
    let config = config(args)?;
    let mut reports = Vec::new();
    let mut failures = 0;
    let mut empty = 0;
    let n = args.files.len();
    for (k, path) in args.files.iter().enumerate() {
        if n > 1 {
            diag(err, format_args!("[{}/{n}] {}", k + 1, path.display()));
        }
        match cut_one(args, &config, path, err) {
            Ok(r) => {
                if r.phases.is_empty() {
                    diag(
                        err,
                        format_args!(
                            "{}: no phases found ({})",
                            path.display(),
                            r.warnings.join("; ")
                        ),
                    );
                    empty += 1;
                }
                if !args.format.json && !args.format.csv {
                    write_text(out, &r)?;
                }
                reports.push(r);
            }
            Err(e) if e.is_broken_pipe() => return Err(e),
            Err(e) => {
                diag(err, e);
                failures += 1;
            }
        }
    }
    if args.format.json {
        if n == 1 {
            if let Some(r) = reports.first() {
                serde_json::to_writer_pretty(&mut *out, r)?;
            }
        } else {
            serde_json::to_writer_pretty(&mut *out, &reports)?;
        }
        writeln!(out)?;
    } else if args.format.csv {
        write_csv(out, &reports)?;
    }
    if failures > 0 {
        if n > 1 {
            diag(
                err,
                format_args!("{failures} of {n} files could not be cut"),
            );
        }
        return Ok(2);
    }
    Ok(if empty > 0 { 1 } else { 0 })
}

fn config(args: &CutArgs) -> Result<Config, CliError> {
    let mut c = match args.method {
        MethodArg::Paper => Config::paper(),
        MethodArg::Robust => Config::robust(),
    };
    c.boundary = match args.boundary {
        BoundaryArg::Min => Boundary::Min,
        BoundaryArg::Max => Boundary::Max,
    };
    let robust_only = [
        ("--lowpass", args.lowpass.is_some()),
        ("--min-phase", args.min_phase.is_some()),
        ("--hysteresis", args.hysteresis.is_some()),
        ("--max-gap", args.max_gap.is_some()),
    ];
    if args.method == MethodArg::Paper {
        if let Some((flag, _)) = robust_only.iter().find(|(_, set)| *set) {
            return Err(CliError::msg(format!(
                "{flag} tunes the robust method; the paper's method has no options"
            )));
        }
    }
    if let Some(v) = args.lowpass {
        c.robust.lowpass_hz = Some(v);
    }
    if let Some(v) = args.min_phase {
        c.robust.min_phase_s = Some(v);
    }
    if let Some(v) = args.hysteresis {
        c.robust.hysteresis = v;
    }
    if let Some(v) = args.max_gap {
        c.robust.max_gap_s = v;
    }
    Ok(c)
}

/// The signal named by `--signal`, with a description and its units.
fn build_signal(
    args: &CutArgs,
    file: &c3d::C3dFile<'_>,
    path: &Path,
) -> Result<(Vec<f64>, String, String), CliError> {
    let fail = |m: String| CliError::msg(format!("{}: {m}", path.display()));
    let marker =
        |name: &Option<String>, what: &str| -> Result<Option<Vec<signal::Point>>, CliError> {
            let Some(name) = name else { return Ok(None) };
            let j = file.point_index(name).ok_or_else(|| {
                fail(format!(
                    "no {what} marker {name:?} (markers: {})",
                    file.points().labels.join(", ")
                ))
            })?;
            Ok(Some(
                file.trajectory(j)
                    .into_iter()
                    .map(|p| p.map(|c| c.map(f64::from)))
                    .collect(),
            ))
        };
    let units = file.points().units.clone();
    let m = marker(&args.marker, "moving")?;
    let r = marker(&args.reference, "reference")?;
    let need = |v: Option<Vec<signal::Point>>, flag: &str| {
        v.ok_or_else(|| fail(format!("--signal {} needs {flag}", args.signal)))
    };
    let name = |s: &str| {
        args.marker.clone().unwrap_or_default() + s + &args.reference.clone().unwrap_or_default()
    };
    let ph = |e: motion_phases::Error| fail(e.to_string());
    let s = args.signal.to_ascii_lowercase();
    let (values, what, units) = match s.as_str() {
        "distance" => {
            let (m, r) = (need(m, "--marker")?, need(r, "--reference")?);
            (
                signal::distance(&m, &r).map_err(ph)?,
                format!("3-D distance {}", name("–")),
                units,
            )
        }
        "planar:xy" | "planar:xz" | "planar:yz" => {
            let plane = match &s[7..] {
                "xy" => Plane::Xy,
                "xz" => Plane::Xz,
                _ => Plane::Yz,
            };
            let (m, r) = (need(m, "--marker")?, need(r, "--reference")?);
            (
                signal::planar_distance(&m, &r, plane).map_err(ph)?,
                format!("{} distance {}", &s[7..], name("–")),
                units,
            )
        }
        "x" | "y" | "z" => {
            let axis = match s.as_str() {
                "x" => Axis::X,
                "y" => Axis::Y,
                _ => Axis::Z,
            };
            let m = need(m, "--marker")?;
            match r {
                Some(r) => (
                    signal::coordinate_difference(&m, &r, axis).map_err(ph)?,
                    format!("{s} of {}", name(" − ")),
                    units,
                ),
                None => (
                    signal::coordinate(&m, axis),
                    format!("{s} of {}", name("")),
                    units,
                ),
            }
        }
        "speed" => {
            let m = need(m, "--marker")?;
            (
                signal::speed(&m, file.points().rate).map_err(ph)?,
                format!("speed of {}", name("")),
                format!("{units}/s"),
            )
        }
        other if other.starts_with("analog:") => {
            let channel = &args.signal[7..];
            let c = file.analog_index(channel).ok_or_else(|| {
                fail(format!(
                    "no analog channel {channel:?} (channels: {})",
                    file.analog().labels.join(", ")
                ))
            })?;
            let spf = file.analog().samples_per_frame.max(1);
            let values: Vec<f64> = file
                .frames()
                .map(|f| {
                    let (sum, n) = (0..spf)
                        .filter_map(|s| f.analog(s, c).filter(|v| v.is_finite()))
                        .fold((0.0, 0), |(a, n), v| (a + v, n + 1));
                    if n == 0 {
                        f64::NAN
                    } else {
                        sum / f64::from(n)
                    }
                })
                .collect();
            let units = file.analog().units.get(c).cloned().unwrap_or_default();
            (values, format!("analog {channel} (mean per frame)"), units)
        }
        other => {
            return Err(fail(format!(
            "unknown --signal {other:?} (distance, planar:xy|xz|yz, x|y|z, speed, analog:CHANNEL)"
        )))
        }
    };
    Ok((values, what, units))
}

fn cut_one(
    args: &CutArgs,
    config: &Config,
    path: &Path,
    err: &mut dyn Write,
) -> Result<Report, CliError> {
    let data = c3d::FileData::open(path)?;
    let file = data.parse()?;
    super::print_warnings(err, path, &file);
    let fail = |m: String| CliError::msg(format!("{}: {m}", path.display()));
    let (values, what, units) = build_signal(args, &file, path)?;
    let rate = file.points().rate;
    let seg = motion_phases::detect(&values, rate, config).map_err(|e| fail(e.to_string()))?;
    let first = u64::from(file.first_frame());

    let stem = path
        .file_stem()
        .map_or_else(|| "c3d".into(), |s| s.to_string_lossy().into_owned());
    let out_dir = (!args.no_files).then(|| {
        args.out_dir
            .clone()
            .unwrap_or_else(|| path.with_file_name(format!("{stem}_phases")))
    });
    let mut phase_files: Vec<Option<PathBuf>> = vec![None; seg.phases.len()];
    if let (Some(dir), false) = (&out_dir, seg.phases.is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| fail(format!("{}: {e}", dir.display())))?;
        let width = seg.phases.len().to_string().len().max(2);
        // Check every target first, so a refusal leaves nothing half-written.
        let targets: Vec<PathBuf> = seg
            .phases
            .iter()
            .map(|p| dir.join(format!("{stem}_phase{:0width$}.c3d", p.phase)))
            .collect();
        if !args.force {
            if let Some(t) = targets.iter().find(|t| t.exists()) {
                return Err(CliError::msg(format!(
                    "{}: already exists (use --force to overwrite)",
                    t.display()
                )));
            }
        }
        for (k, (p, target)) in seg.phases.iter().zip(&targets).enumerate() {
            if args.skip_flagged && !p.flags.is_empty() {
                continue;
            }
            let a = first + p.start as u64;
            let b = first + p.end as u64;
            let mut editor = c3d::Editor::new(&file);
            editor
                .frames(a as u32, b as u32)
                .map_err(|e| fail(e.to_string()))?;
            let bytes = editor.to_vec().map_err(|e| fail(e.to_string()))?;
            let mut af = AtomicFile::create(target, args.force, &[path])?;
            af.writer().write_all(&bytes)?;
            af.commit()?;
            phase_files[k] = Some(target.clone());
        }
    }
    if let Some(plot) = &args.plot {
        let svg = crate::plot::svg(&values, &seg, first, &what, &units);
        let mut af = AtomicFile::create(plot, args.force, &[path])?;
        af.writer().write_all(svg.as_bytes())?;
        af.commit()?;
    }
    let phases = seg
        .phases
        .iter()
        .zip(phase_files)
        .map(|(p, f)| PhaseRow {
            phase: p.phase,
            start_frame: first + p.start as u64,
            end_frame: first + p.end as u64,
            frames: p.frames,
            max: p.max,
            min: p.min,
            mean: p.mean,
            range: p.range,
            duration_s: p.duration_s,
            finish_frame: first + p.opposite as u64,
            drive_s: p.drive_s,
            recovery_s: p.recovery_s,
            drive_recovery_ratio: p.drive_recovery_ratio,
            rate_per_min: p.rate_per_min,
            valid_frames: p.valid_frames,
            flags: p.flags.clone(),
            local: p.local.clone(),
            file: f.map(|f| f.display().to_string()),
        })
        .collect();
    Ok(Report {
        file: path.display().to_string(),
        signal: what,
        units,
        rate_hz: rate,
        method: seg.method,
        boundary: seg.boundary,
        midline: seg.midline,
        first_frame: file.first_frame(),
        frame_count: file.frame_count(),
        phases,
        warnings: seg.warnings.iter().map(|w| w.to_string()).collect(),
        params: seg.params.clone(),
        out_dir: out_dir.map(|d| d.display().to_string()),
    })
}

fn write_text(out: &mut dyn Write, r: &Report) -> Result<(), CliError> {
    let method = match r.method {
        Method::Paper => "paper",
        Method::Robust => "robust",
    };
    writeln!(
        out,
        "{}: {} phases of the {} ({}), {method} method, midline {:.2}",
        r.file,
        r.phases.len(),
        r.signal,
        if r.units.is_empty() {
            "no units"
        } else {
            &r.units
        },
        r.midline
    )?;
    if r.phases.is_empty() {
        return Ok(());
    }
    writeln!(
        out,
        "{:>5} {:>6} {:>10} {:>10} {:>10} {:>7} {:>7} {:>8} {:>7}  file",
        "phase", "frames", "max", "min", "mean", "start", "end", "time_s", "per_min"
    )?;
    for p in &r.phases {
        writeln!(
            out,
            "{:>5} {:>6} {:>10.2} {:>10.2} {:>10.2} {:>7} {:>7} {:>8.3} {:>7}  {}{}",
            p.phase,
            p.frames,
            p.max,
            p.min,
            p.mean,
            p.start_frame,
            p.end_frame,
            p.duration_s,
            p.rate_per_min
                .map_or_else(|| "-".into(), |v| format!("{v:.1}")),
            p.file.as_deref().unwrap_or("-"),
            if p.flags.is_empty() {
                ""
            } else {
                "  (flagged)"
            }
        )?;
    }
    for w in &r.warnings {
        writeln!(out, "  warning: {w}")?;
    }
    Ok(())
}

fn write_csv(out: &mut dyn Write, reports: &[Report]) -> Result<(), CliError> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record([
        "file",
        "phase",
        "frames",
        "max",
        "min",
        "mean",
        "start_frame",
        "end_frame",
        "duration_s",
        "finish_frame",
        "drive_s",
        "recovery_s",
        "drive_recovery_ratio",
        "rate_per_min",
        "valid_frames",
        "flags",
        "phase_file",
    ])?;
    for r in reports {
        for p in &r.phases {
            let opt = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
            let flags: Vec<String> = p
                .flags
                .iter()
                .map(|f| serde_json::to_string(f).unwrap_or_default())
                .collect();
            w.write_record([
                r.file.clone(),
                p.phase.to_string(),
                p.frames.to_string(),
                p.max.to_string(),
                p.min.to_string(),
                p.mean.to_string(),
                p.start_frame.to_string(),
                p.end_frame.to_string(),
                p.duration_s.to_string(),
                p.finish_frame.to_string(),
                p.drive_s.to_string(),
                p.recovery_s.to_string(),
                opt(p.drive_recovery_ratio),
                opt(p.rate_per_min),
                p.valid_frames.to_string(),
                flags.join(";"),
                p.file.clone().unwrap_or_default(),
            ])?;
        }
    }
    w.flush()?;
    Ok(())
}
