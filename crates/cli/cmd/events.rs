//! `c3dcut events`: detect gait events (or any movement's phase boundaries), print them, and
//! write them into the file's EVENT group.
//!
//! The detection is the library's ([`c3d_cut::events::detect::gait`],
//! [`c3d_cut::events::from_cut`]); so is what writing adds ([`c3d_cut::events::write`]). This
//! module holds the command line's part: the options, the table and JSON, where the output
//! goes, and the exit code.

use std::io::Write;
use std::path::{Path, PathBuf};

use c3d_cut::events::detect::{self, DetectedEvent, Detection, Detector, GaitOptions, Source};
use c3d_cut::events::write::EventWrite;
use c3d_cut::{CutOptions, CutWarning, FrameWindow};
use serde::Serialize;

use super::cut::{config, RobustArgs};
use super::cut_error;
use crate::cli::{BoundaryArg, EventsArgs, FromArg, MethodArg};
use crate::output::{diag, save_c3d, CliError};

/// Runs `c3dcut events`: detects, prints the events (table or JSON), writes them with `-o` or
/// `--in-place`. Returns 1 when detection found nothing.
pub fn run(args: &EventsArgs, out: &mut dyn Write, err: &mut dyn Write) -> Result<u8, CliError> {
    let target = target(args)?;
    let data = c3d::FileData::open_populated(&args.file)?;
    let file = data.parse()?;
    super::print_warnings(err, &args.file, &file);
    let detection = detect(args, &file)?;
    let write = target
        .as_ref()
        .map(|_| c3d_cut::events::write::prepare(&file, &detection.events, args.replace));
    let mut warnings = detection.warnings.clone();
    if let Some(w) = &write {
        warnings.extend(w.warnings.iter().cloned());
    }
    if args.json {
        write_json(out, &args.file, &detection.events, &warnings)?;
    } else {
        write_table(out, &args.file, &detection.events, args.marker.is_none())?;
        for w in &warnings {
            let path = args.file.display();
            diag(err, format_args!("{path}: warning: {}", w.message));
        }
    }
    out.flush()?;
    if detection.events.is_empty() {
        diag(
            err,
            format_args!("{}: no events found", args.file.display()),
        );
        return Ok(1);
    }
    if let (Some(target), Some(write)) = (target, write) {
        save(args, &file, &target, &write, &detection.events)?;
        let added: Vec<&DetectedEvent> = write
            .sources
            .iter()
            .map(|&k| &detection.events[k])
            .collect();
        let summary = summary(&added, args.marker.is_none());
        let n = crate::numbers::count(added.len(), "event", "events");
        diag(
            err,
            format_args!("{}: {n} written ({summary})", target.display()),
        );
    }
    Ok(0)
}

/// Where the events go: OUT (never FILE itself), FILE with `--in-place`, or nowhere.
fn target(args: &EventsArgs) -> Result<Option<PathBuf>, CliError> {
    if args.in_place {
        return Ok(Some(args.file.clone()));
    }
    let Some(out) = &args.output else {
        if args.replace || args.force {
            let flag = if args.replace { "--replace" } else { "--force" };
            return Err(CliError::msg(format!(
                "{flag} applies to a written file: pass -o OUT or --in-place"
            )));
        }
        return Ok(None);
    };
    if crate::output::occupied(out) && c3d::write::same_file(&args.file, out) {
        return Err(CliError::msg(format!(
            "{}: refusing to write over the input (use --in-place to add the events to it)",
            out.display()
        )));
    }
    Ok(Some(out.clone()))
}

/// Runs the detection the arguments ask for: a cut's boundaries with `-m`, gait otherwise.
fn detect(args: &EventsArgs, file: &c3d::C3dFile<'_>) -> Result<Detection, CliError> {
    let path = args.file.as_path();
    if let (Some(marker), Some(label)) = (&args.marker, &args.label) {
        let robust = RobustArgs {
            lowpass: args.lowpass,
            min_phase: args.min_phase,
            hysteresis: args.hysteresis,
            max_gap: args.max_gap,
        };
        let method = args.method.unwrap_or(MethodArg::Robust);
        let boundary = args.boundary.unwrap_or(BoundaryArg::Min);
        let options = CutOptions {
            signal: args.signal.clone().unwrap_or_default(),
            marker: Some(marker.clone()),
            reference: args.reference.clone(),
            frames: args.frames.map(|r| FrameWindow {
                first: r.first.map(i64::from),
                last: r.last.map(i64::from),
            }),
            config: config(method, boundary, &robust)?,
            ..CutOptions::default()
        };
        let report = c3d_cut::cut(file, &options).map_err(|e| cut_error(e, path))?;
        let finish = args.finish.as_deref();
        return Ok(c3d_cut::events::from_cut(file, &report, label, finish));
    }
    let defaults = GaitOptions::default();
    let options = GaitOptions {
        source: match args.from.unwrap_or(FromArg::Auto) {
            FromArg::Auto => Source::Auto,
            FromArg::Plates => Source::Plates,
            FromArg::Markers => Source::Markers,
        },
        threshold_n: args.threshold.unwrap_or(defaults.threshold_n),
        heel: args.heel.clone(),
        toe: args.toe.clone(),
        pelvis: (!args.pelvis.is_empty()).then(|| args.pelvis.clone()),
        frames: args.frames.map(|r| {
            let first = r.first.map_or(file.first_frame(), i64::from);
            first..=r.last.map_or(file.last_frame(), i64::from)
        }),
    };
    detect::gait(file, &options).map_err(|e| cut_error(e, path))
}

/// Writes the file with the events: refused past the EVENT group's 255 events, suggesting
/// `--frames`.
fn save(
    args: &EventsArgs,
    file: &c3d::C3dFile<'_>,
    target: &Path,
    write: &EventWrite,
    events: &[DetectedEvent],
) -> Result<(), CliError> {
    let path = args.file.display();
    let editor = write.editor(file).map_err(|e| match e {
        c3d_cut::CutError::Write(c3d::WriteError::TooManyEvents { events: n }) => {
            CliError::msg(format!(
                "{path}: {n} events do not fit one EVENT group (at most {max}; {} detected): \
                 write fewer with --frames A..B",
                events.len(),
                max = c3d::edit::MAX_EVENTS
            ))
        }
        e => CliError::msg(format!("{path}: {e}")),
    })?;
    let inputs: &[&Path] = if args.in_place {
        &[]
    } else {
        &[args.file.as_path()]
    };
    save_c3d(
        &editor,
        target,
        args.force || args.in_place,
        inputs,
        true,
        &path,
    )
}

/// `a Foot Strike, b Foot Off; p from plates, m from markers` (gait), or each label's count
/// and `n from the signal`.
fn summary(events: &[&DetectedEvent], gait: bool) -> String {
    let count = |f: &dyn Fn(&DetectedEvent) -> bool| events.iter().filter(|e| f(e)).count();
    if gait {
        let label = |l: &str| count(&|e| e.label.eq_ignore_ascii_case(l));
        let from = |d: Detector| count(&|e| e.detector == d);
        return format!(
            "{} Foot Strike, {} Foot Off; {} from plates, {} from markers",
            label("Foot Strike"),
            label("Foot Off"),
            from(Detector::Plate),
            from(Detector::Markers)
        );
    }
    let mut labels: Vec<(&str, usize)> = Vec::new();
    for e in events {
        match labels.iter_mut().find(|(l, _)| *l == e.label) {
            Some(entry) => entry.1 += 1,
            None => labels.push((&e.label, 1)),
        }
    }
    let labels: Vec<String> = labels.iter().map(|(l, n)| format!("{n} {l}")).collect();
    format!("{}; {} from the signal", labels.join(", "), events.len())
}

/// `Detector`'s name as the JSON gives it.
fn detector_name(d: Detector) -> &'static str {
    match d {
        Detector::Plate => "plate",
        Detector::Markers => "markers",
        Detector::Signal => "signal",
    }
}

/// The events as a table: a heading line with the counts, then one row per event.
fn write_table(
    out: &mut dyn Write,
    path: &Path,
    events: &[DetectedEvent],
    gait: bool,
) -> Result<(), CliError> {
    let all: Vec<&DetectedEvent> = events.iter().collect();
    let n = crate::numbers::count(events.len(), "event", "events");
    writeln!(out, "{}: {n} ({})", path.display(), summary(&all, gait))?;
    if events.is_empty() {
        return Ok(());
    }
    let width = |f: &dyn Fn(&DetectedEvent) -> usize, min: usize| {
        events.iter().map(f).max().unwrap_or(0).max(min)
    };
    let (wc, wl) = (width(&|e| e.context.len(), 7), width(&|e| e.label.len(), 5));
    writeln!(
        out,
        "  {:>10}  {:>7}  {:<wc$}  {:<wl$}  {:<8}  plate",
        "time_s", "frame", "context", "label", "detector"
    )?;
    for e in events {
        let plate = e.plate.map_or_else(|| "-".to_string(), |p| p.to_string());
        writeln!(
            out,
            "  {:>10.4}  {:>7}  {:<wc$}  {:<wl$}  {:<8}  {plate}",
            e.time_s,
            e.frame,
            e.context,
            e.label,
            detector_name(e.detector)
        )?;
    }
    Ok(())
}

/// One event of the JSON output.
#[derive(Serialize)]
struct JsonEvent<'a> {
    label: &'a str,
    context: &'a str,
    time_s: f64,
    frame: i64,
    detector: &'static str,
    plate: Option<usize>,
}

/// The JSON document: `{"file", "events", "warnings"}`.
#[derive(Serialize)]
struct JsonReport<'a> {
    file: String,
    events: Vec<JsonEvent<'a>>,
    warnings: &'a [CutWarning],
}

/// The events as one JSON document.
fn write_json(
    out: &mut dyn Write,
    path: &Path,
    events: &[DetectedEvent],
    warnings: &[CutWarning],
) -> Result<(), CliError> {
    let report = JsonReport {
        file: path.display().to_string(),
        events: events
            .iter()
            .map(|e| JsonEvent {
                label: &e.label,
                context: &e.context,
                time_s: e.time_s,
                frame: e.frame,
                detector: detector_name(e.detector),
                plate: e.plate,
            })
            .collect(),
        warnings,
    };
    serde_json::to_writer_pretty(&mut *out, &report)?;
    writeln!(out)?;
    Ok(())
}
