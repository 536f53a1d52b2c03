//! `c3dcut.events` and `c3dcut.write_events`: the gait-event detector of the `c3d-cut` crate
//! (`c3dcut events`), and writing events into a copy of a file's EVENT group
//! (`c3dcut events -o`).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use c3d_cut::events::detect::{self, DetectedEvent, Detection, Detector, GaitOptions, Source};

use crate::error::{bad_option, cut_error, exists_error};
use crate::output;
use crate::parsed::Parsed;
use crate::select::{FrameArg, Frames, Names};
use crate::warn;

/// A side's markers: `("LHEE", "RHEE")`, or `{"L": "LHEE", "R": "RHEE"}`.
#[derive(Debug, FromPyObject)]
pub enum Sides {
    /// `(left, right)`.
    Pair((String, String)),
    /// `{"L": …, "R": …}` (or `left` / `right`, any case).
    Map(HashMap<String, String>),
}

impl Sides {
    /// `[left, right]`, or the complaint naming the argument.
    fn both(self, what: &str) -> PyResult<[String; 2]> {
        match self {
            Sides::Pair((l, r)) => Ok([l, r]),
            Sides::Map(map) => {
                let side = |names: [&str; 2]| {
                    map.iter()
                        .find(|(k, _)| names.iter().any(|n| k.eq_ignore_ascii_case(n)))
                        .map(|(_, v)| v.clone())
                };
                match (side(["L", "left"]), side(["R", "right"])) {
                    (Some(l), Some(r)) => Ok([l, r]),
                    _ => Err(bad_option(format!(
                        "'{what}' needs both sides: {{\"L\": NAME, \"R\": NAME}} or (LEFT, RIGHT)"
                    ))),
                }
            }
        }
    }
}

/// The detector's options from `events`' keyword arguments, checked as the CLI checks them.
fn gait_options(
    detector: &str,
    threshold: f64,
    heel: Option<Sides>,
    toe: Option<Sides>,
    pelvis: Option<Names>,
    frames: FrameArg,
    file: &c3d::C3dFile<'_>,
) -> PyResult<GaitOptions> {
    let source = match detector {
        "auto" => Source::Auto,
        "plates" => Source::Plates,
        "markers" => Source::Markers,
        other => {
            return Err(bad_option(format!(
                "invalid value '{other}' for 'detector' [possible values: auto, plates, markers]"
            )))
        }
    };
    if !(threshold.is_finite() && threshold > 0.0) {
        return Err(bad_option(format!(
            "invalid value '{threshold}' for 'threshold': a force in newtons above 0"
        )));
    }
    Ok(GaitOptions {
        source,
        threshold_n: threshold,
        heel: heel.map(|s| s.both("heel")).transpose()?,
        toe: toe.map(|s| s.both("toe")).transpose()?,
        pelvis: pelvis.map(Names::into_vec),
        frames: frames
            .map(|Frames(a, b)| a.unwrap_or(file.first_frame())..=b.unwrap_or(file.last_frame())),
    })
}

/// The events as the dicts `c3dcut events --json` lists: `label`, `context`, `time_s`,
/// `frame`, `detector`, `plate`.
fn event_dicts<'py>(py: Python<'py>, events: &[DetectedEvent]) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for e in events {
        let d = PyDict::new(py);
        d.set_item("label", &e.label)?;
        d.set_item("context", &e.context)?;
        d.set_item("time_s", e.time_s)?;
        d.set_item("frame", e.frame)?;
        let detector = match e.detector {
            Detector::Plate => "plate",
            Detector::Markers => "markers",
            Detector::Signal => "signal",
        };
        d.set_item("detector", detector)?;
        d.set_item("plate", e.plate)?;
        list.append(d)?;
    }
    Ok(list)
}

/// Detects gait events in the file at `path` with `options`.
fn detect_in(
    py: Python<'_>,
    path: &Path,
    options: impl FnOnce(&c3d::C3dFile<'_>) -> PyResult<GaitOptions>,
) -> PyResult<(Parsed, Detection)> {
    let parsed = py
        .detach(|| Parsed::open(path, true))
        .map_err(|e| crate::error::open_error(py, e))?;
    warn::emit(py, path, parsed.file().warnings())?;
    let options = options(parsed.file())?;
    let detection = py
        .detach(|| detect::gait(parsed.file(), &options))
        .map_err(|e| cut_error(py, e, path))?;
    Ok((parsed, detection))
}

/// The gait events of the file at ``path``, as ``c3dcut events PATH --json`` lists them: a
/// list of dicts with ``label`` (``"Foot Strike"``, ``"Foot Off"``), ``context`` (``"Left"``,
/// ``"Right"``, or ``""`` when a plate's foot is unknown), ``time_s`` (seconds on the file's
/// clock, between frames where the detector says so), ``frame`` (the nearest frame, numbered
/// as ``C3dFile.events`` numbers them), ``detector`` (``"plate"`` or ``"markers"``) and
/// ``plate`` (its number, or ``None``), in time order.
///
/// ``detector``: ``"auto"`` (the plates where a foot struck one, the markers elsewhere),
/// ``"plates"`` or ``"markers"``; ``threshold``: the plate force (N) a contact starts and ends
/// at; ``heel`` and ``toe``: ``(left, right)`` or ``{"L": …, "R": …}`` marker names instead of
/// the names tried; ``pelvis``: a marker name or several to average; ``frames=(first, last)``:
/// only those frames. The file's warnings and the detector's (``plate-both-feet``,
/// ``no-side`` …) are emitted as :class:`C3dWarning`.
///
/// Raises ``ValueError`` naming what is missing and the argument to pass (no foot markers, no
/// plates with ``detector="plates"``), and as :func:`open` does for the file.
///
/// >>> import c3dcut
/// >>> c3dcut.events("samples/rowing.c3d")
/// Traceback (most recent call last):
/// ...
/// ValueError: samples/rowing.c3d: no left heel marker (...); name them with heel={"L": "NAME", "R": "NAME"}
#[pyfunction]
#[pyo3(signature = (path, *, detector="auto", threshold=20.0, heel=None, toe=None, pelvis=None, frames=None))]
#[allow(clippy::too_many_arguments)]
pub fn events<'py>(
    py: Python<'py>,
    path: PathBuf,
    detector: &str,
    threshold: f64,
    heel: Option<Sides>,
    toe: Option<Sides>,
    pelvis: Option<Names>,
    frames: FrameArg,
) -> PyResult<Bound<'py, PyList>> {
    let (_parsed, detection) = detect_in(py, &path, |file| {
        gait_options(detector, threshold, heel, toe, pelvis, frames, file)
    })?;
    warn::emit_cut(py, &path, &detection.warnings)?;
    event_dicts(py, &detection.events)
}

/// An event dict of `write_events`' `events`: `label` and `time_s`, `context` optional (the
/// rest of what `events` returns is taken as given, or left out).
fn event_from(py: Python<'_>, d: &Bound<'_, PyAny>, clock: c3d::Clock) -> PyResult<DetectedEvent> {
    let get = |key: &str| d.get_item(key).ok().filter(|v| !v.is_none());
    let label: String = get("label")
        .ok_or_else(|| bad_option("an event needs a 'label'"))?
        .extract()?;
    let time_s: f64 = get("time_s")
        .ok_or_else(|| bad_option(format!("event {label:?} needs a 'time_s'")))?
        .extract()?;
    let context: String = get("context")
        .map(|c| c.extract())
        .transpose()?
        .unwrap_or_default();
    let detector = match get("detector")
        .map(|v| v.extract::<String>())
        .transpose()?
        .as_deref()
    {
        Some("plate") => Detector::Plate,
        Some("markers") => Detector::Markers,
        _ => Detector::Signal,
    };
    let _ = py;
    Ok(DetectedEvent {
        frame: clock.frame(time_s),
        plate: get("plate").map(|p| p.extract()).transpose()?,
        label,
        context,
        time_s,
        detector,
    })
}

/// Writes to ``out`` a copy of the file at ``path`` with ``events`` added to its EVENT group
/// (dicts with ``label``, ``time_s`` and optionally ``context``, as :func:`events` returns
/// them; ``None`` detects them with :func:`events`' defaults), as ``c3dcut events PATH -o
/// OUT`` writes it: the group as Vicon writes it, the file's own events kept (an event within
/// 20 ms of one of them with the same label and context is left out, with a
/// ``kept-existing`` ``UserWarning``), every other byte as it was. ``replace=True`` first
/// removes the file's events of the labels written (any context, case ignored, and their
/// 4-character header events). Returns the events written.
///
/// Raises ``FileExistsError`` when ``out`` exists and ``force`` is false, ``ValueError`` when
/// ``out`` is ``path`` or the EVENT group would hold more than 255 events, and as
/// :func:`events` does.
///
/// >>> import c3dcut
/// >>> written = c3dcut.write_events("samples/rowing.c3d", "marked.c3d",
/// ...                               [{"label": "Catch", "context": "General", "time_s": 2.0}])
/// >>> [(e["label"], e["frame"]) for e in written]
/// [('Catch', 201)]
/// >>> [e["frame"] for e in c3dcut.open("marked.c3d").events if e["label"] == "Catch"]
/// [106, 201, 356, 606]
#[pyfunction]
#[pyo3(signature = (path, out, events=None, *, replace=false, force=false))]
pub fn write_events<'py>(
    py: Python<'py>,
    path: PathBuf,
    out: PathBuf,
    events: Option<Vec<Bound<'py, PyAny>>>,
    replace: bool,
    force: bool,
) -> PyResult<Bound<'py, PyList>> {
    output::refuse_input(&out, &path)?;
    if !force && c3d::write::occupied(&out) {
        return Err(exists_error(&out));
    }
    let (parsed, detection) = match events {
        None => detect_in(py, &path, |_| Ok(GaitOptions::default()))?,
        Some(list) => {
            let parsed = py
                .detach(|| Parsed::open(&path, false))
                .map_err(|e| crate::error::open_error(py, e))?;
            warn::emit(py, &path, parsed.file().warnings())?;
            let clock = parsed.file().clock();
            let events = list
                .iter()
                .map(|d| event_from(py, d, clock))
                .collect::<PyResult<Vec<_>>>()?;
            (
                parsed,
                Detection {
                    events,
                    warnings: Vec::new(),
                },
            )
        }
    };
    let file = parsed.file();
    let write = c3d_cut::events::write::prepare(file, &detection.events, replace);
    warn::emit_cut(py, &path, &detection.warnings)?;
    warn::emit_cut(py, &path, &write.warnings)?;
    let editor = write.editor(file).map_err(|e| cut_error(py, e, &path))?;
    let options = c3d::write::SaveOptions::new().overwrite(force);
    py.detach(|| editor.write_to_path(&out, options))
        .map_err(|e| output::write_error(py, e, &path))?;
    let written: Vec<DetectedEvent> = write
        .sources
        .iter()
        .map(|&k| detection.events[k].clone())
        .collect();
    event_dicts(py, &written)
}
