//! `c3dcut.C3dFile`: an opened, parsed file and its data as numpy arrays.

use std::ops::Range;
use std::path::{Path, PathBuf};

use numpy::ndarray::{Array1, Array2, Array3, ArrayView3, ShapeBuilder};
use numpy::{IntoPyArray, PyArray2, PyArray3, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use c3d::{C3dFile, DataType, FileData, Parameter, Point, Processor, Storage};

use crate::error::{bad_option, open_error};
use crate::lookup;
use crate::select::{frame_indices, FrameArg, Names};

self_cell::self_cell! {
    /// A file's bytes (mapped) and the parse that borrows them, kept together.
    pub struct Parsed {
        owner: FileData,
        #[covariant]
        dependent: C3dFile,
    }
}

impl Parsed {
    /// Maps and parses the file at `path`, mapping every page at once when `populate`.
    pub fn open(path: &Path, populate: bool) -> Result<Parsed, c3d::OpenError> {
        let data = if populate {
            FileData::open_populated(path)?
        } else {
            FileData::open(path)?
        };
        Parsed::try_new(data, |data| data.parse())
    }

    /// The parsed file.
    pub fn file(&self) -> &C3dFile<'_> {
        self.borrow_dependent()
    }

    /// The path it was opened at.
    pub fn path(&self) -> &Path {
        self.borrow_owner().path()
    }
}

/// A C3D file opened by :func:`c3dcut.open`: its header and parameters are read and
/// checked; its frames are decoded only when asked for, with the GIL released, so one object
/// can serve several threads.
///
/// >>> import c3dcut
/// >>> f = c3dcut.open("samples/rowing.c3d")
/// >>> f.first_frame, f.last_frame, f.point_labels
/// (1, 2500, ['LFIN', 'RFIN', 'ERGO', 'SEAT'])
/// >>> f.processor, f.storage, f.point_units
/// ('intel', 'int16', 'mm')
/// >>> f.events[1]
/// {'label': 'Catch', 'context': 'General', 'time_s': 1.0499999523162842, 'frame': 106, 'source': 'parameters'}
/// >>> f.parameters["POINT"]["LABELS"]
/// ['LFIN', 'RFIN', 'ERGO', 'SEAT']
#[pyclass(frozen, module = "c3dcut", name = "C3dFile")]
pub struct File {
    parsed: Parsed,
}

/// An invalid point, for a marker index a frame does not hold.
const INVALID: Point = Point {
    x: f32::NAN,
    y: f32::NAN,
    z: f32::NAN,
    residual: -1.0,
    cameras: 0,
};

impl File {
    /// Opens and parses `path` with the GIL released.
    pub fn open(py: Python<'_>, path: PathBuf) -> PyResult<File> {
        let parsed = py
            .detach(|| Parsed::open(&path, false))
            .map_err(|e| open_error(py, e))?;
        Ok(File { parsed })
    }

    /// The parsed file.
    pub fn file(&self) -> &C3dFile<'_> {
        self.parsed.file()
    }

    /// The path it was opened at.
    pub fn path(&self) -> &Path {
        self.parsed.path()
    }

    /// The marker indices and frame indices a call asks for.
    fn point_selection(
        &self,
        py: Python<'_>,
        markers: Option<Names>,
        frames: FrameArg,
    ) -> PyResult<(Vec<usize>, Range<usize>)> {
        let file = self.file();
        let markers = lookup::markers(py, file, markers.map(Names::into_vec), self.path())?;
        let rows = frame_indices(file, frames, self.path())?;
        Ok((markers, rows))
    }
}

/// Calls `each(row, frame_points)` for every frame of `rows`, with that frame's points of
/// `markers` in order (invalid where the frame does not hold one) and the output row of
/// `width × markers.len()` values that the frame fills.
fn each_frame<T>(
    file: &C3dFile<'_>,
    markers: &[usize],
    rows: Range<usize>,
    out: &mut [T],
    width: usize,
    each: &(impl Fn(&mut [T], &[Point]) + Sync),
) {
    let count = file.point_info().count;
    let all = markers.len() == count && markers.iter().enumerate().all(|(i, &j)| i == j);
    let mut buf = vec![INVALID; if all { count } else { markers.len() }];
    let row_len = (width * markers.len()).max(1);
    for (index, row) in rows.zip(out.chunks_exact_mut(row_len)) {
        let Some(frame) = file.frame(index) else {
            break;
        };
        if all {
            let n = frame.points_into(&mut buf);
            buf.get_mut(n..)
                .into_iter()
                .flatten()
                .for_each(|p| *p = INVALID);
        } else {
            for (slot, &j) in buf.iter_mut().zip(markers) {
                *slot = frame.point(j).unwrap_or(INVALID);
            }
        }
        each(row, &buf);
    }
}

/// [`each_frame`] on [`threads_for`] threads, each on its own frames and their rows of `out`.
fn each_frame_threaded<T: Send>(
    file: &C3dFile<'_>,
    markers: &[usize],
    rows: Range<usize>,
    out: &mut [T],
    width: usize,
    each: impl Fn(&mut [T], &[Point]) + Sync,
) {
    let row_len = (width * markers.len()).max(1);
    let chunks = frame_chunks(rows, threads_for(out.len()));
    let each = &each;
    if let [only] = chunks.as_slice() {
        return each_frame(file, markers, only.clone(), out, width, each);
    }
    std::thread::scope(|scope| {
        let mut rest = out;
        for chunk in chunks {
            let (mine, others) = rest.split_at_mut((chunk.len() * row_len).min(rest.len()));
            rest = others;
            scope.spawn(move || each_frame(file, markers, chunk, mine, width, each));
        }
    });
}

/// The positions of `markers` in `rows`, `(frames, markers, 3)`, NaN where invalid.
fn decode_points(file: &C3dFile<'_>, markers: &[usize], rows: Range<usize>) -> Array3<f32> {
    let shape = (rows.len(), markers.len(), 3);
    let mut out = vec![0f32; shape.0 * shape.1 * 3];
    each_frame_threaded(file, markers, rows, &mut out, 3, |row, points| {
        for (xyz, p) in row.chunks_exact_mut(3).zip(points) {
            xyz.copy_from_slice(&if p.is_valid() {
                [p.x, p.y, p.z]
            } else {
                [f32::NAN; 3]
            });
        }
    });
    Array3::from_shape_vec(shape, out).unwrap_or_else(|_| Array3::zeros((0, 0, 3)))
}

/// One value per point of `markers` in `rows`, `(frames, markers)`.
fn decode_per_point<T: Copy + Default + Send>(
    file: &C3dFile<'_>,
    markers: &[usize],
    rows: Range<usize>,
    value: impl Fn(&Point) -> T + Sync,
) -> Array2<T> {
    let shape = (rows.len(), markers.len());
    let mut out = vec![T::default(); shape.0 * shape.1];
    each_frame_threaded(file, markers, rows, &mut out, 1, |row, points| {
        for (slot, p) in row.iter_mut().zip(points) {
            *slot = value(p);
        }
    });
    Array2::from_shape_vec(shape, out).unwrap_or_else(|_| Array2::default((0, 0)))
}

/// The scaled samples of `channels` in the frames `rows`, `(channels, samples)`, decoded on
/// [`threads_for`] threads, each filling its frames' part of every channel's row.
fn decode_analogs(file: &C3dFile<'_>, channels: &[usize], rows: Range<usize>) -> Array2<f64> {
    let per_frame = file.analog_info().samples_per_frame;
    let samples = rows.len() * per_frame;
    let mut out = vec![0f64; channels.len() * samples];
    let chunks = frame_chunks(rows, threads_for(out.len()));
    // parts[k][c]: the samples of chunk k's frames in channel c's row.
    let mut parts: Vec<Vec<&mut [f64]>> = chunks.iter().map(|_| Vec::new()).collect();
    for row in out.chunks_exact_mut(samples.max(1)) {
        let mut rest = row;
        for (chunk, part) in chunks.iter().zip(&mut parts) {
            let (mine, others) = rest.split_at_mut((chunk.len() * per_frame).min(rest.len()));
            part.push(mine);
            rest = others;
        }
    }
    if let ([only], [part]) = (chunks.as_slice(), parts.as_mut_slice()) {
        fill_analogs(file, channels, only.clone(), part);
    } else {
        std::thread::scope(|scope| {
            for (chunk, mut part) in chunks.into_iter().zip(parts) {
                scope.spawn(move || fill_analogs(file, channels, chunk, &mut part));
            }
        });
    }
    Array2::from_shape_vec((channels.len(), samples), out).unwrap_or_else(|_| Array2::zeros((0, 0)))
}

/// Fills `rows_out[c]` with the samples of `channels[c]` in the frames `rows`.
fn fill_analogs(
    file: &C3dFile<'_>,
    channels: &[usize],
    rows: Range<usize>,
    rows_out: &mut [&mut [f64]],
) {
    let a = file.analog_info();
    let per_frame = a.samples_per_frame;
    let mut values = vec![f64::NAN; a.channels * per_frame];
    for (i, index) in rows.enumerate() {
        let Some(frame) = file.frame(index) else {
            break;
        };
        let n = frame.analog_into(&mut values);
        values
            .get_mut(n..)
            .into_iter()
            .flatten()
            .for_each(|v| *v = f64::NAN);
        let at = i * per_frame;
        for (row, &channel) in rows_out.iter_mut().zip(channels) {
            let Some(dst) = row.get_mut(at..at + per_frame) else {
                break;
            };
            let src = values.get(channel..).unwrap_or_default();
            for (d, v) in dst.iter_mut().zip(src.iter().step_by(a.channels.max(1))) {
                *d = *v;
            }
        }
    }
}

/// Threads to decode `values` output values on: `$C3DCUT_THREADS` when set (for any read;
/// 1 turns the threads off, for callers that run a pool of their own), else every core up to
/// 4 for a large read (at least 2²¹ values, where starting a thread costs nothing in
/// comparison) and one for the rest.
fn threads_for(values: usize) -> usize {
    if let Some(n) = std::env::var("C3DCUT_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
    {
        return n.clamp(1, 64);
    }
    if values < 1 << 21 {
        return 1;
    }
    std::thread::available_parallelism().map_or(1, |n| n.get().min(4))
}

/// `rows` in `n` consecutive chunks of (nearly) equal length, none empty unless `rows` is.
fn frame_chunks(rows: Range<usize>, n: usize) -> Vec<Range<usize>> {
    let per = rows.len().div_ceil(n.max(1)).max(1);
    let mut chunks: Vec<Range<usize>> = rows
        .clone()
        .step_by(per)
        .map(|start| start..(start + per).min(rows.end))
        .collect();
    if chunks.is_empty() {
        chunks.push(rows);
    }
    chunks
}

/// A parameter's value: a `str` (a character scalar or line), a list of `str` (a character
/// array of two or more dimensions), or a numpy array shaped as the parameter's dimensions
/// reversed (C order: the first dimension varies fastest in C3D), of `uint8`, `int16` or
/// `float32`.
fn parameter_value<'py>(py: Python<'py>, p: &Parameter<'_>) -> PyResult<Bound<'py, PyAny>> {
    let mut shape: Vec<usize> = p.dimensions().into_iter().rev().collect();
    if shape.iter().product::<usize>() != p.element_count() {
        // A damaged record whose data does not fill its dimensions: its elements, flat.
        shape = vec![p.element_count()];
    }
    fn shaped<'py, T: numpy::Element>(
        py: Python<'py>,
        values: Vec<T>,
        shape: &[usize],
    ) -> PyResult<Bound<'py, PyAny>> {
        let flat = Array1::from_vec(values).into_pyarray(py);
        Ok(flat.reshape(shape.to_vec())?.into_any())
    }
    match p.data_type {
        DataType::Char => match p.strings() {
            Some(v) if p.dims.len() >= 2 => Ok(PyList::new(py, v)?.into_any()),
            _ => Ok(p.string().unwrap_or_default().into_pyobject(py)?.into_any()),
        },
        DataType::Byte => shaped(py, p.data.to_vec(), &shape),
        DataType::Int16 => shaped(py, p.i16s().unwrap_or_default(), &shape),
        DataType::Float => shaped(py, p.f32s().unwrap_or_default(), &shape),
    }
}

/// `C3dFile.events` and the cut's lists share these keys.
fn event_dict<'py>(py: Python<'py>, e: &c3d::Event) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("label", &e.label)?;
    d.set_item("context", &e.context)?;
    d.set_item("time_s", e.time_s)?;
    d.set_item("frame", e.frame)?;
    d.set_item("source", e.source.name())?;
    Ok(d)
}

#[pymethods]
impl File {
    /// The path the file was opened at, as given.
    #[getter(path)]
    fn path_str(&self) -> String {
        self.path().display().to_string()
    }

    /// The number of the first frame, as the file numbers it (header word 4).
    #[getter]
    fn first_frame(&self) -> i64 {
        self.file().first_frame()
    }

    /// The number of the last frame read (the first when there are none).
    #[getter]
    fn last_frame(&self) -> i64 {
        self.file().last_frame()
    }

    /// The number of frames that can be read.
    #[getter]
    fn frame_count(&self) -> usize {
        self.file().frame_count()
    }

    /// Frames per second (POINT:RATE).
    #[getter]
    fn point_rate(&self) -> f64 {
        self.file().point_info().rate
    }

    /// Samples per second of each analog channel (ANALOG:RATE).
    #[getter]
    fn analog_rate(&self) -> f64 {
        self.file().analog_info().rate
    }

    /// Analog samples per channel in each frame.
    #[getter]
    fn analog_samples_per_frame(&self) -> usize {
        self.file().analog_info().samples_per_frame
    }

    /// The markers' labels (POINT:LABELS, LABELS2 …), in storage order.
    #[getter]
    fn point_labels(&self) -> Vec<String> {
        self.file().point_info().labels.clone()
    }

    /// The analog channels' labels (ANALOG:LABELS, LABELS2 …), in storage order.
    #[getter]
    fn analog_labels(&self) -> Vec<String> {
        self.file().analog_info().labels.clone()
    }

    /// The unit of the point coordinates (POINT:UNITS), e.g. ``"mm"``.
    #[getter]
    fn point_units(&self) -> String {
        self.file().point_info().units.clone()
    }

    /// The number encoding: ``"intel"``, ``"dec"`` or ``"mips"``.
    #[getter]
    fn processor(&self) -> &'static str {
        self.file().processor().name()
    }

    /// The sample storage: ``"int16"`` or ``"float32"``.
    #[getter]
    fn storage(&self) -> &'static str {
        self.file().storage().name()
    }

    /// The file's events (header and EVENT group), in time order.
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let mut events: Vec<&c3d::Event> = self.file().events().iter().collect();
        events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        let list = PyList::empty(py);
        for e in events {
            list.append(event_dict(py, e)?)?;
        }
        Ok(list)
    }

    /// What was off in the file but could be read.
    #[getter]
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for w in self.file().warnings() {
            let d = PyDict::new(py);
            d.set_item("code", w.code.as_str())?;
            d.set_item("message", &w.message)?;
            d.set_item("offset", w.offset)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// The parameter section: group name → parameter name → value.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let params = self.file().parameters();
        let groups = PyDict::new(py);
        for g in params.groups() {
            let name = g.name_lossy();
            if groups.contains(&name)? {
                continue;
            }
            let members = PyDict::new(py);
            for p in params.parameters_of(g.id) {
                let pname = p.name_lossy();
                if !members.contains(&pname)? {
                    members.set_item(pname, parameter_value(py, p)?)?;
                }
            }
            groups.set_item(name, members)?;
        }
        Ok(groups)
    }

    /// The markers' positions, float32 ``(frames, markers, 3)`` in ``point_units``, NaN
    /// where a sample is invalid. ``markers`` is a name or a list of names (matched as
    /// ``cut`` matches them: exact, then ignoring case, then a ``Subject:`` prefix); ``None``
    /// is every marker in storage order. ``frames`` is ``(first, last)``, inclusive,
    /// numbered as in the file.
    ///
    /// >>> f = c3dcut.open("samples/rowing.c3d")
    /// >>> f.points().shape
    /// (2500, 4, 3)
    /// >>> f.points(["LFIN", "ERGO"], frames=(100, 199)).shape
    /// (100, 2, 3)
    #[pyo3(signature = (markers=None, frames=None))]
    fn points<'py>(
        &self,
        py: Python<'py>,
        markers: Option<Names>,
        frames: FrameArg,
    ) -> PyResult<Bound<'py, PyArray3<f32>>> {
        let (markers, rows) = self.point_selection(py, markers, frames)?;
        let file = self.file();
        let array = py.detach(|| decode_points(file, &markers, rows));
        Ok(array.into_pyarray(py))
    }

    /// Each sample's residual in ``point_units``, float32 ``(frames, markers)``, NaN where
    /// the sample is invalid (0 where it was interpolated). Arguments as for ``points``.
    ///
    /// >>> c3dcut.open("samples/rowing.c3d").residuals().shape
    /// (2500, 4)
    #[pyo3(signature = (markers=None, frames=None))]
    fn residuals<'py>(
        &self,
        py: Python<'py>,
        markers: Option<Names>,
        frames: FrameArg,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let (markers, rows) = self.point_selection(py, markers, frames)?;
        let file = self.file();
        let array = py.detach(|| {
            decode_per_point(file, &markers, rows, |p| {
                if p.is_valid() {
                    p.residual
                } else {
                    f32::NAN
                }
            })
        });
        Ok(array.into_pyarray(py))
    }

    /// Which cameras saw each sample, uint8 ``(frames, markers)``: bit k is camera k + 1.
    /// Arguments as for ``points``.
    ///
    /// >>> c3dcut.open("samples/rowing.c3d").cameras().dtype
    /// dtype('uint8')
    #[pyo3(signature = (markers=None, frames=None))]
    fn cameras<'py>(
        &self,
        py: Python<'py>,
        markers: Option<Names>,
        frames: FrameArg,
    ) -> PyResult<Bound<'py, PyArray2<u8>>> {
        let (markers, rows) = self.point_selection(py, markers, frames)?;
        let file = self.file();
        let array = py.detach(|| decode_per_point(file, &markers, rows, |p| p.cameras));
        Ok(array.into_pyarray(py))
    }

    /// The analog channels, float64 ``(channels, samples)``, scaled as ``c3dcut export``
    /// scales them: (raw − ANALOG:OFFSET) × ANALOG:SCALE × ANALOG:GEN_SCALE. A frame holds
    /// ``analog_samples_per_frame`` samples of each channel, so ``frames=(first, last)``
    /// gives ``(last − first + 1) × analog_samples_per_frame`` samples.
    ///
    /// >>> f = c3dcut.open("samples/rowing.c3d")
    /// >>> f.analogs().shape, f.analog_rate
    /// ((1, 25000), 1000.0)
    /// >>> f.analogs("FORCE", frames=(1, 10)).shape
    /// (1, 100)
    #[pyo3(signature = (channels=None, frames=None))]
    fn analogs<'py>(
        &self,
        py: Python<'py>,
        channels: Option<Names>,
        frames: FrameArg,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let file = self.file();
        let channels = lookup::channels(py, file, channels.map(Names::into_vec), self.path())?;
        let rows = frame_indices(file, frames, self.path())?;
        let array = py.detach(|| decode_analogs(file, &channels, rows));
        Ok(array.into_pyarray(py))
    }

    /// The stored point words as they lie in the file, float32 ``(frames, points, 4)``:
    /// x, y, z and the fourth word (negative when invalid; otherwise camera mask × 256 +
    /// residual / |POINT:SCALE|). A read-only view of the file's memory map: nothing is
    /// copied or decoded, and the array keeps this object (and its map) alive as its
    /// ``base``. Only an Intel float32 file holds IEEE floats in this machine's order; any
    /// other encoding raises ``ValueError`` saying why (``points()`` decodes them all).
    ///
    /// >>> c3dcut.convert("samples/rowing.c3d", "rowing_f32.c3d", storage="float32")
    /// >>> f = c3dcut.open("rowing_f32.c3d")
    /// >>> raw = f.point_data()
    /// >>> raw.shape, raw.flags.writeable, raw.base is f
    /// ((2500, 4, 4), False, True)
    fn point_data<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray3<f32>>> {
        let py = slf.py();
        let this = slf.get();
        let file = this.file();
        let (processor, storage) = (file.processor(), file.storage());
        if processor != Processor::Intel || storage != Storage::Float32 {
            let why = if storage == Storage::Int16 {
                "its int16 samples must be multiplied by POINT:SCALE"
            } else if processor == Processor::Dec {
                "its DEC (VAX) floats are not IEEE floats"
            } else {
                "its big-endian floats are not this machine's"
            };
            return Err(bad_option(format!(
                "{}: point_data() views the stored words as they lie, which needs an Intel float32 \
                 file; this one is {processor} {storage} ({why}): use points(), which decodes any file",
                this.path().display()
            )));
        }
        let data = file.frame_data();
        let (frames, points) = (file.frame_count(), file.point_info().count);
        let stride = file.layout().frame_size / 4;
        let aligned = (data.as_ptr() as usize) % std::mem::align_of::<f32>() == 0;
        if !cfg!(target_endian = "little") || !aligned || frames == 0 || points == 0 {
            if frames == 0 || points == 0 {
                let empty = Array3::<f32>::zeros((frames, points, 4)).into_pyarray(py);
                empty.readwrite().make_nonwriteable();
                return Ok(empty);
            }
            return Err(bad_option(format!(
                "{}: point_data() needs the frames at a float-aligned address on a \
                 little-endian machine: use points()",
                this.path().display()
            )));
        }
        let needed = (frames - 1) * stride * 4 + points * 16;
        if data.len() < needed || stride < points * 4 {
            return Err(bad_option(format!(
                "{}: the frames are shorter than their points",
                this.path().display()
            )));
        }
        // SAFETY: `data` is the mapped (or read) frame section, owned by `slf`'s `FileData`,
        // which never moves or changes while `slf` lives; the view's last element lies inside
        // it (checked above), every element is an aligned f32 (checked above: the section
        // starts aligned and a frame is a whole number of 4-byte words), and any bit
        // pattern is a valid f32. `slf` becomes the array's base, so it outlives the array.
        let view = unsafe {
            ArrayView3::from_shape_ptr(
                (frames, points, 4).strides((stride, 4, 1)),
                data.as_ptr().cast::<f32>(),
            )
        };
        let array = unsafe { PyArray3::borrow_from_array(&view, slf.clone().into_any()) };
        // A write into a read-only map would crash the process: no writes.
        array.readwrite().make_nonwriteable();
        Ok(array)
    }

    /// Each force plate's force, moment, centre of pressure and free moment at every analog
    /// sample, as ``c3dcut export --forces`` writes them: a list of :class:`ForcePlate`
    /// (see ``crates/python/src/plates.rs``). ``plates`` picks plate numbers, ``frames``
    /// a window, ``baseline=True`` subtracts each channel's mean over FORCE_PLATFORM:ZERO,
    /// ``cop_threshold`` is ``"5%"`` of the plate's peak force or a number of newtons.
    /// Bad plates are left out with a warning; a ``plates`` list naming a missing or bad
    /// plate raises ``ValueError``.
    ///
    /// >>> c3dcut.open("samples/rowing.c3d").force_plates()
    /// []
    #[pyo3(signature = (plates=None, frames=None, *, baseline=false, cop_threshold=None))]
    fn force_plates(
        &self,
        py: Python<'_>,
        plates: Option<Vec<usize>>,
        frames: FrameArg,
        baseline: bool,
        cop_threshold: Option<crate::plates::ThresholdArg>,
    ) -> PyResult<Vec<crate::plates::ForcePlate>> {
        let threshold = cop_threshold.unwrap_or(crate::plates::ThresholdArg::Text("5%".into()));
        crate::plates::force_plates(
            py,
            self.file(),
            self.path(),
            plates,
            frames,
            baseline,
            threshold,
        )
    }

    fn __repr__(&self) -> String {
        let f = self.file();
        format!(
            "<c3dcut.C3dFile {:?}: {} frames {}..{} at {} Hz, {} points, {} analog channels, {} {}>",
            self.path().display().to_string(),
            f.frame_count(),
            f.first_frame(),
            f.last_frame(),
            f.point_info().rate,
            f.point_info().count,
            f.analog_info().channels,
            f.processor(),
            f.storage()
        )
    }
}
