//! The native part of the `c3dcut` Python package (`c3dcut._c3dcut`): the `c3d` reader and
//! editor and the cut job, with numpy arrays. The package's `__init__.py` re-exports it; its
//! `__init__.pyi` documents the Python API.

mod cutting;
mod decode;
mod error;
mod events;
mod file;
mod lookup;
mod output;
mod parsed;
mod plates;
mod select;
mod stamp;
mod summary;
mod values;
mod warn;
mod words;

use std::io::Write;
use std::path::PathBuf;

use pyo3::prelude::*;

use c3d::{Processor, Storage};

use crate::error::{bad_option, C3dError};
use crate::file::File;
use crate::parsed::Parsed;
use crate::select::{frame_numbers, FrameArg};
use crate::warn::C3dWarning;

/// Maps the C3D file at ``path`` (``str`` or ``os.PathLike``), reads its header and
/// parameters, and returns a :class:`C3dFile`. Frames are decoded later, when asked for.
/// Each of the file's warnings (``C3dFile.warnings``) is emitted once as a
/// :class:`C3dWarning`.
///
/// Raises ``FileNotFoundError`` (or another ``OSError``) when the file cannot be opened and
/// :class:`C3dError` when it is not a readable C3D file.
///
/// >>> import c3dcut
/// >>> f = c3dcut.open("samples/rowing.c3d")
/// >>> f.frame_count, f.point_rate
/// (2500, 100.0)
#[pyfunction]
fn open(py: Python<'_>, path: PathBuf) -> PyResult<File> {
    let file = File::open(py, path)?;
    warn::emit(py, file.path(), file.parsed()?.file().warnings())?;
    Ok(file)
}

/// Opens `path` for `crop` or `convert` (every page mapped at once) and emits its warnings.
fn open_input(py: Python<'_>, path: &std::path::Path) -> PyResult<Parsed> {
    let parsed = py
        .detach(|| Parsed::open(path, true))
        .map_err(|e| error::open_error(py, e))?;
    warn::emit(py, path, parsed.file().warnings())?;
    Ok(parsed)
}

/// The processor a `convert` call names, in the CLI's words.
fn processor_arg(name: Option<&str>) -> PyResult<Option<Processor>> {
    Ok(match name {
        None => None,
        Some("intel") => Some(Processor::Intel),
        Some("dec") => Some(Processor::Dec),
        Some("mips") => Some(Processor::Mips),
        Some(other) => {
            return Err(bad_option(format!(
                "invalid value '{other}' for 'processor' [possible values: intel, dec, mips]"
            )))
        }
    })
}

/// The storage a `convert` call names, in the CLI's words.
fn storage_arg(name: Option<&str>) -> PyResult<Option<Storage>> {
    Ok(match name {
        None => None,
        Some("int16") => Some(Storage::Int16),
        Some("float32") => Some(Storage::Float32),
        Some(other) => {
            return Err(bad_option(format!(
                "invalid value '{other}' for 'storage' [possible values: int16, float32]"
            )))
        }
    })
}

/// Writes to ``out`` the frames ``frames = (first, last)`` of the file at ``path``
/// (inclusive, numbered as in the file; ``None`` at either end is the file's first or last
/// frame), byte for byte: the frame records are copied, not re-encoded, and the header,
/// parameters and events are brought in line. The output is written under a temporary name
/// and renamed into place; an existing ``out`` raises ``FileExistsError`` unless
/// ``force=True``; the input is never written. The input's warnings are emitted as for
/// :func:`open`.
///
/// >>> import c3dcut
/// >>> c3dcut.crop("samples/rowing.c3d", "part.c3d", (100, 199))
/// >>> c3dcut.open("part.c3d").frame_count
/// 100
#[pyfunction]
#[pyo3(signature = (path, out, frames, *, force=false))]
fn crop(
    py: Python<'_>,
    path: PathBuf,
    out: PathBuf,
    frames: FrameArg,
    force: bool,
) -> PyResult<()> {
    let parsed = open_input(py, &path)?;
    let file = parsed.file();
    let (first, last) = frame_numbers(file, frames, &path)?;
    output::refuse_input(&out, &path)?;
    py.detach(|| {
        let mut editor = c3d::Editor::new(file);
        editor.crop(first..=last).map_err(Err)?;
        editor.write_to_path(&out, output::save(force)).map_err(Ok)
    })
    .map_err(|e| match e {
        Err(range) => bad_option(format!("{}: {range}", path.display())),
        Ok(write) => output::write_error(py, write, &path),
    })
}

/// Writes the file at ``path`` to ``out`` in another number encoding (``processor``:
/// ``"intel"``, ``"dec"`` or ``"mips"``) and/or sample storage (``storage``: ``"int16"`` or
/// ``"float32"``); what is not given stays as it is. With neither, the file is copied
/// through the byte-preserving editor. Written under a temporary name and renamed into
/// place; an existing ``out`` raises ``FileExistsError`` unless ``force=True``; the input is
/// never written. The input's warnings are emitted as for :func:`open`.
///
/// >>> import c3dcut
/// >>> c3dcut.convert("samples/rowing.c3d", "rowing_dec.c3d", processor="dec")
/// >>> c3dcut.open("rowing_dec.c3d").processor
/// 'dec'
#[pyfunction]
#[pyo3(signature = (path, out, processor=None, storage=None, *, force=false))]
fn convert(
    py: Python<'_>,
    path: PathBuf,
    out: PathBuf,
    processor: Option<String>,
    storage: Option<String>,
    force: bool,
) -> PyResult<()> {
    let processor = processor_arg(processor.as_deref())?;
    let storage = storage_arg(storage.as_deref())?;
    let parsed = open_input(py, &path)?;
    let file = parsed.file();
    output::refuse_input(&out, &path)?;
    py.detach(|| {
        if processor.is_none() && storage.is_none() {
            c3d::Editor::new(file).write_to_path(&out, output::save(force))
        } else {
            let options = c3d::WriteOptions::new(
                processor.unwrap_or(file.processor()),
                storage.unwrap_or(file.storage()),
            );
            let model = c3d::C3d::from_file(file);
            let mut target = c3d::write::AtomicFile::create(&out, output::save(force))?;
            let mut w = std::io::BufWriter::new(target.file()?);
            c3d::write::to_writer(&mut w, &model, &options)
                .and_then(|()| w.flush().map_err(c3d::WriteError::Io))
                .map_err(|e| output::at_path(e, &out))?;
            drop(w);
            target.commit()
        }
    })
    .map_err(|e| output::write_error(py, e, &path))
}

/// Cuts the file at ``path`` into phases (rowing strokes, gait cycles, wheelchair pushes) and
/// returns the report that ``c3dcut cut PATH --json`` prints, as a dict with the same keys
/// and values: ``boundaries``, ``phases`` (each with its frames numbered as in the file,
/// times, max / min / mean, flags and the events inside it), ``comparison``, ``totals`` …
///
/// ``marker`` and ``reference`` name the moving and the static marker (``--marker``,
/// ``--reference``); ``signal`` is what to segment (``"distance"``, ``"planar:xy"``, ``"x"``,
/// ``"speed"``, ``"analog:CHANNEL"``), ``method`` ``"robust"`` or ``"paper"``, ``boundary``
/// ``"min"`` or ``"max"``. ``at_events="Foot Strike"`` (with ``context="Left"``, or
/// ``at_events="Left Foot Strike"``) cuts at the file's own events instead. ``frames=(first,
/// last)`` cuts only that window. The robust method's ``lowpass`` (Hz), ``min_phase`` (s),
/// ``hysteresis`` and ``max_gap`` (s) are the CLI's options of those names. Phase files are
/// written only into ``out_dir`` (one C3D file per phase, as ``cut -o DIR`` writes them;
/// ``force=True`` replaces existing ones, ``skip_flagged=True`` leaves flagged phases out).
///
/// ``warnings`` in the result starts with the file's own (``code``, ``message``, ``offset``,
/// as ``C3dFile.warnings`` lists them), each also emitted as a :class:`C3dWarning`.
///
/// Raises ``ValueError`` for a bad option and ``TypeError`` for a value of the wrong type,
/// naming the keyword arguments, ``FileExistsError`` for a phase file that exists (unless
/// ``force=True``), and as :func:`open` does for the file.
///
/// >>> import c3dcut
/// >>> r = c3dcut.cut("samples/rowing.c3d", "LFIN", "ERGO")
/// >>> r["totals"]["phases"], r["phases"][0]["start_frame"], r["phases"][0]["end_frame"]
/// (9, 105, 356)
/// >>> [round(p["max"]) for p in r["phases"]][:3]
/// [1497, 1503, 1509]
#[pyfunction]
#[pyo3(signature = (
    path, marker=None, reference=None, *, signal=None, method=None, boundary=None,
    at_events=None, context=None, frames=None, out_dir=None, lowpass=None, min_phase=None,
    hysteresis=None, max_gap=None, skip_flagged=false, force=false
))]
#[pyo3(
    text_signature = "(path, marker=None, reference=None, *, signal='distance', \
    method='robust', boundary='min', at_events=None, context=None, frames=None, out_dir=None, \
    lowpass=None, min_phase=None, hysteresis=None, max_gap=None, skip_flagged=False, force=False)"
)]
#[allow(clippy::too_many_arguments)]
fn cut<'py>(
    py: Python<'py>,
    path: PathBuf,
    marker: Option<String>,
    reference: Option<String>,
    signal: Option<String>,
    method: Option<String>,
    boundary: Option<String>,
    at_events: Option<String>,
    context: Option<String>,
    frames: FrameArg,
    out_dir: Option<PathBuf>,
    lowpass: Option<f64>,
    min_phase: Option<f64>,
    hysteresis: Option<f64>,
    max_gap: Option<f64>,
    skip_flagged: bool,
    force: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let call = cutting::CutCall {
        marker,
        reference,
        signal: signal.unwrap_or_else(|| "distance".into()),
        method: method.unwrap_or_else(|| "robust".into()),
        boundary: boundary.unwrap_or_else(|| "min".into()),
        at_events,
        context,
        frames,
        robust: cutting::Robust {
            lowpass,
            min_phase,
            hysteresis,
            max_gap,
        },
    };
    let output = out_dir.map(|dir| cutting::Output {
        dir,
        force,
        skip_flagged,
    });
    let json = cutting::run(py, &path, &call, output)?;
    py.import("json")?.call_method1("loads", (json,))
}

/// The module `c3dcut._c3dcut`.
#[pymodule]
fn _c3dcut(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let error = py.get_type::<C3dError>();
    error.setattr("path", py.None())?;
    error.setattr("offset", py.None())?;
    m.add("C3dError", error)?;
    let warning = py.get_type::<C3dWarning>();
    warning.setattr("code", "")?;
    warning.setattr("path", "")?;
    warning.setattr("offset", py.None())?;
    m.add("C3dWarning", warning)?;
    m.add_class::<File>()?;
    m.add_function(wrap_pyfunction!(file::_reopen, m)?)?;
    m.add_function(wrap_pyfunction!(summary::summary_rows, m)?)?;
    m.add_class::<plates::ForcePlate>()?;
    m.add_function(wrap_pyfunction!(open, m)?)?;
    m.add_function(wrap_pyfunction!(crop, m)?)?;
    m.add_function(wrap_pyfunction!(convert, m)?)?;
    m.add_function(wrap_pyfunction!(cut, m)?)?;
    m.add_function(wrap_pyfunction!(events::events, m)?)?;
    m.add_function(wrap_pyfunction!(events::write_events, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
