//! `c3dcut.C3dFile`: an opened, parsed file and its data as numpy arrays; closed by
//! `close()` or a `with` block, pickled as the file's path, size and modification time.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, PoisonError};

use numpy::ndarray::{Array, Array1, Array2, Array3, ArrayView3, Axis, RemoveAxis, ShapeBuilder};
use numpy::{IntoPyArray, PyArray1, PyArray3, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use c3d::{C3dFile, Processor, Storage};

use crate::decode;
use crate::error::{bad_option, c3d_error, open_error};
use crate::lookup::{self, Kind};
use crate::parsed::Parsed;
use crate::select::{frame_indices, FrameArg, Names};
use crate::stamp::Stamp;
use crate::values;

/// A C3D file opened by :func:`c3dcut.open`: its header and parameters are read and
/// checked; its frames are decoded only when asked for, with the GIL released, so one object
/// can serve several threads. ``close()`` (or the end of a ``with`` block) releases the map
/// once no read is running and no ``point_data()`` view is alive; every later call raises
/// ``ValueError``. It pickles as the file's absolute path, size and modification time, so a
/// process pool can take it: the other process opens the file again, and raises
/// :class:`C3dError` if it has changed since.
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
/// >>> with c3dcut.open("samples/rowing.c3d") as g:
/// ...     g.frame_count
/// 2500
/// >>> g.closed
/// True
#[pyclass(frozen, module = "c3dcut", name = "C3dFile")]
pub struct File {
    /// The path as given.
    path: PathBuf,
    /// The file as it was when opened, for pickling.
    stamp: Stamp,
    /// The map and its parse; `None` once closed. Each call takes its own reference, so a
    /// read running on another thread keeps the map until it ends.
    parsed: Mutex<Option<Arc<Parsed>>>,
}

/// What a `point_data()` array keeps alive as its base: the map it views.
#[pyclass(frozen, module = "c3dcut._c3dcut", name = "_MapOwner")]
struct MapOwner {
    _parsed: Arc<Parsed>,
}

impl File {
    /// Opens and parses `path` with the GIL released.
    pub fn open(py: Python<'_>, path: PathBuf) -> PyResult<File> {
        let (parsed, stamp) = py
            .detach(|| {
                let parsed = Parsed::open(&path, false)?;
                let stamp = Stamp::of(&path).map_err(|source| c3d::OpenError::Io {
                    path: path.clone(),
                    source,
                })?;
                Ok((parsed, stamp))
            })
            .map_err(|e| open_error(py, e))?;
        Ok(File {
            path,
            stamp,
            parsed: Mutex::new(Some(Arc::new(parsed))),
        })
    }

    /// The map and its parse, for one call.
    ///
    /// # Errors
    /// `ValueError` once the file is closed.
    pub fn parsed(&self) -> PyResult<Arc<Parsed>> {
        let state = self.parsed.lock().unwrap_or_else(PoisonError::into_inner);
        state.clone().ok_or_else(|| {
            bad_option(format!(
                "{}: the C3dFile is closed (close() was called, or its with block ended)",
                self.path.display()
            ))
        })
    }

    /// The path it was opened at, as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The marker indices and frame indices a call asks for.
    fn point_selection(
        &self,
        py: Python<'_>,
        file: &C3dFile<'_>,
        markers: Option<Names>,
        index: Option<usize>,
        frames: FrameArg,
    ) -> PyResult<(Vec<usize>, Range<usize>)> {
        let markers = lookup::find(py, file, Kind::Marker, markers, index, self.path())?;
        let rows = frame_indices(file, frames, self.path())?;
        Ok((markers, rows))
    }

    /// One value per point of the markers and frames asked for, `(frames, markers)`, or
    /// `(frames,)` for one bare name.
    fn per_point<'py, T: numpy::Element + Copy + Default + Send>(
        &self,
        py: Python<'py>,
        markers: Option<Names>,
        index: Option<usize>,
        frames: FrameArg,
        value: impl Fn(&c3d::Point) -> T + Sync + Send,
    ) -> PyResult<Bound<'py, PyAny>> {
        let parsed = self.parsed()?;
        let file = parsed.file();
        let one = Names::is_one(markers.as_ref());
        let (markers, rows) = self.point_selection(py, file, markers, index, frames)?;
        let array = py.detach(|| decode::per_point(file, &markers, rows, value));
        Ok(without_name_axis(py, array, one.then_some(Axis(1))))
    }
}

/// `array` for Python, without its name axis `axis` (of length 1) when one bare name was
/// given.
fn without_name_axis<'py, T: numpy::Element, D: RemoveAxis>(
    py: Python<'py>,
    array: Array<T, D>,
    axis: Option<Axis>,
) -> Bound<'py, PyAny> {
    match axis {
        Some(axis) => array.index_axis_move(axis, 0).into_pyarray(py).into_any(),
        None => array.into_pyarray(py).into_any(),
    }
}

/// The frame numbers a read asks for.
fn frame_rows(file: &C3dFile<'_>, frames: FrameArg, path: &Path) -> PyResult<Vec<i64>> {
    let rows = frame_indices(file, frames, path)?;
    let first = file.first_frame();
    Ok(rows.map(|i| first + i as i64).collect())
}

#[pymethods]
impl File {
    /// The path the file was opened at, as given.
    #[getter(path)]
    fn path_str(&self) -> String {
        self.path.display().to_string()
    }

    /// Whether ``close()`` was called (or a ``with`` block ended).
    #[getter]
    fn closed(&self) -> bool {
        self.parsed
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .is_none()
    }

    /// Releases the file: the map is unmapped once no read is running and no
    /// ``point_data()`` view is alive. Every later call raises ``ValueError``; closing
    /// twice does nothing.
    ///
    /// >>> f = c3dcut.open("samples/rowing.c3d")
    /// >>> f.close()
    /// >>> f.frame_count
    /// Traceback (most recent call last):
    /// ...
    /// ValueError: samples/rowing.c3d: the C3dFile is closed (close() was called, or its with block ended)
    fn close(&self) {
        let taken = self
            .parsed
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .take();
        drop(taken);
    }

    fn __enter__(slf: Bound<'_, Self>) -> PyResult<Bound<'_, Self>> {
        slf.get().parsed()?;
        Ok(slf)
    }

    #[pyo3(signature = (*_args))]
    fn __exit__(&self, _args: &Bound<'_, PyTuple>) -> bool {
        self.close();
        false
    }

    /// Pickled as ``(absolute path, size, mtime_ns)``: unpickling opens the file again.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        this.parsed()?;
        let reopen = py.import("c3dcut._c3dcut")?.getattr("_reopen")?;
        let s = &this.stamp;
        let args = (s.path.as_os_str(), s.size, s.mtime_ns);
        PyTuple::new(py, [reopen, args.into_pyobject(py)?.into_any()])
    }

    /// The number of the first frame, as the file numbers it (header word 4). Frame
    /// numbers, frame times and events all follow the file's clock: time 0 is frame 0 in a
    /// file numbered from 0, and frame 1 otherwise (so frame ``n`` is at ``(n - 1) / rate``
    /// in most files, but at ``n / rate`` in one whose first frame is 0); ``times()`` gives
    /// them.
    #[getter]
    fn first_frame(&self) -> PyResult<i64> {
        Ok(self.parsed()?.file().first_frame())
    }

    /// The number of the last frame read (the first when there are none).
    #[getter]
    fn last_frame(&self) -> PyResult<i64> {
        Ok(self.parsed()?.file().last_frame())
    }

    /// The number of frames that can be read.
    #[getter]
    fn frame_count(&self) -> PyResult<usize> {
        Ok(self.parsed()?.file().frame_count())
    }

    /// Frames per second (POINT:RATE).
    #[getter]
    fn point_rate(&self) -> PyResult<f64> {
        Ok(self.parsed()?.file().point_info().rate)
    }

    /// Samples per second of each analog channel (ANALOG:RATE).
    #[getter]
    fn analog_rate(&self) -> PyResult<f64> {
        Ok(self.parsed()?.file().analog_info().rate)
    }

    /// Analog samples per channel in each frame.
    #[getter]
    fn analog_samples_per_frame(&self) -> PyResult<usize> {
        Ok(self.parsed()?.file().analog_info().samples_per_frame)
    }

    /// The markers' labels (POINT:LABELS, LABELS2 …), in storage order.
    #[getter]
    fn point_labels(&self) -> PyResult<Vec<String>> {
        Ok(self.parsed()?.file().point_info().labels.clone())
    }

    /// The analog channels' labels (ANALOG:LABELS, LABELS2 …), in storage order.
    #[getter]
    fn analog_labels(&self) -> PyResult<Vec<String>> {
        Ok(self.parsed()?.file().analog_info().labels.clone())
    }

    /// The analog channels' units (ANALOG:UNITS), one per channel in storage order, ``""``
    /// where the file gives none.
    ///
    /// >>> c3dcut.open("samples/rowing.c3d").analog_units
    /// ['N']
    #[getter]
    fn analog_units(&self) -> PyResult<Vec<String>> {
        let parsed = self.parsed()?;
        let a = parsed.file().analog_info();
        Ok((0..a.channels)
            .map(|c| a.units.get(c).map_or("", |u| u.trim()).to_string())
            .collect())
    }

    /// The unit of the point coordinates (POINT:UNITS), e.g. ``"mm"``.
    #[getter]
    fn point_units(&self) -> PyResult<String> {
        Ok(self.parsed()?.file().point_info().units.clone())
    }

    /// The number encoding: ``"intel"``, ``"dec"`` or ``"mips"``.
    #[getter]
    fn processor(&self) -> PyResult<&'static str> {
        Ok(self.parsed()?.file().processor().name())
    }

    /// The sample storage: ``"int16"`` or ``"float32"``.
    #[getter]
    fn storage(&self) -> PyResult<&'static str> {
        Ok(self.parsed()?.file().storage().name())
    }

    /// The file's events (header and EVENT group), in time order, their times on the file's
    /// clock (see ``first_frame``).
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let parsed = self.parsed()?;
        let mut events: Vec<&c3d::Event> = parsed.file().events().iter().collect();
        events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        let list = PyList::empty(py);
        for e in events {
            list.append(values::event_dict(py, e)?)?;
        }
        Ok(list)
    }

    /// What was off in the file but could be read: ``code``, ``message``, ``offset``
    /// (``open`` emitted each as a :class:`C3dWarning`).
    #[getter]
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let parsed = self.parsed()?;
        let list = PyList::empty(py);
        for w in parsed.file().warnings() {
            list.append(values::warning_dict(py, w)?)?;
        }
        Ok(list)
    }

    /// The parameter section: group name → parameter name → value.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        values::parameters(py, self.parsed()?.file())
    }

    /// The frame numbers, int64 ``(frames,)``, as the file numbers them. ``frames`` is
    /// ``(first, last)``, inclusive, numbered as in the file.
    ///
    /// >>> c3dcut.open("samples/rowing.c3d").frame_numbers(frames=(1, 3))
    /// array([1, 2, 3])
    #[pyo3(signature = (frames=None))]
    fn frame_numbers<'py>(
        &self,
        py: Python<'py>,
        frames: FrameArg,
    ) -> PyResult<Bound<'py, PyArray1<i64>>> {
        let parsed = self.parsed()?;
        Ok(frame_rows(parsed.file(), frames, self.path())?.into_pyarray(py))
    }

    /// Each frame's time in seconds, float64 ``(frames,)``, on the file's clock (time 0 is
    /// frame 0 in a file numbered from 0, frame 1 otherwise): the ``time`` column of
    /// ``c3dcut export``, and the clock of the events. Arguments as for ``frame_numbers``.
    ///
    /// >>> c3dcut.open("samples/rowing.c3d").times(frames=(1, 3))
    /// array([0.  , 0.01, 0.02])
    #[pyo3(signature = (frames=None))]
    fn times<'py>(&self, py: Python<'py>, frames: FrameArg) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let parsed = self.parsed()?;
        let file = parsed.file();
        let clock = file.clock();
        let rows = frame_rows(file, frames, self.path())?;
        Ok(Array1::from_iter(rows.into_iter().map(|n| clock.time(n))).into_pyarray(py))
    }

    /// Each analog sample's time in seconds, float64 ``(frames × analog_samples_per_frame,)``,
    /// on the file's clock: the ``time`` column of ``c3dcut export --analog``, aligned with
    /// the columns of ``analogs(frames=...)``. Arguments as for ``frame_numbers``.
    ///
    /// >>> t = c3dcut.open("samples/rowing.c3d").analog_times(frames=(2, 3))
    /// >>> t.shape, float(t[0]), float(t[-1])
    /// ((20,), 0.01, 0.029)
    #[pyo3(signature = (frames=None))]
    fn analog_times<'py>(
        &self,
        py: Python<'py>,
        frames: FrameArg,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let parsed = self.parsed()?;
        let file = parsed.file();
        let (clock, a) = (file.clock(), file.analog_info());
        let rows = frame_rows(file, frames, self.path())?;
        let per_frame = a.samples_per_frame;
        let times = rows
            .into_iter()
            .flat_map(|n| (0..per_frame).map(move |s| clock.sample_time(n, s, per_frame, a.rate)));
        Ok(Array1::from_iter(times).into_pyarray(py))
    }

    /// The markers' positions, float32 ``(frames, markers, 3)`` in ``point_units``, NaN
    /// where a sample is invalid. ``markers`` is a list of names (matched as ``cut``
    /// matches them: exact, then ignoring case, then without a ``Subject:`` prefix), or one
    /// name as a bare ``str``, which gives ``(frames, 3)``; ``None`` is every marker in
    /// storage order. A name that matches several labels (two subjects', or a label the file
    /// holds twice) raises ``ValueError`` listing their positions; ``index=k`` picks the k-th
    /// (0-based) of them, for one name. ``frames`` is ``(first, last)``, inclusive, numbered
    /// as in the file.
    ///
    /// >>> f = c3dcut.open("samples/rowing.c3d")
    /// >>> f.points().shape
    /// (2500, 4, 3)
    /// >>> f.points(["LFIN", "ERGO"], frames=(100, 199)).shape
    /// (100, 2, 3)
    /// >>> f.points("LFIN").shape
    /// (2500, 3)
    #[pyo3(signature = (markers=None, frames=None, *, index=None))]
    fn points<'py>(
        &self,
        py: Python<'py>,
        markers: Option<Names>,
        frames: FrameArg,
        index: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let parsed = self.parsed()?;
        let file = parsed.file();
        let one = Names::is_one(markers.as_ref());
        let (markers, rows) = self.point_selection(py, file, markers, index, frames)?;
        let array = py.detach(|| decode::points(file, &markers, rows));
        Ok(without_name_axis(py, array, one.then_some(Axis(1))))
    }

    /// Each sample's residual in ``point_units``, float32 ``(frames, markers)`` (``(frames,)``
    /// for a bare name), NaN where the sample is invalid (0 where it was interpolated).
    /// Arguments as for ``points``.
    ///
    /// >>> c3dcut.open("samples/rowing.c3d").residuals().shape
    /// (2500, 4)
    #[pyo3(signature = (markers=None, frames=None, *, index=None))]
    fn residuals<'py>(
        &self,
        py: Python<'py>,
        markers: Option<Names>,
        frames: FrameArg,
        index: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.per_point(py, markers, index, frames, |p| {
            if p.is_valid() {
                p.residual
            } else {
                f32::NAN
            }
        })
    }

    /// Which cameras saw each sample, uint8 ``(frames, markers)`` (``(frames,)`` for a bare
    /// name): bit k is camera k + 1. Arguments as for ``points``.
    ///
    /// >>> c3dcut.open("samples/rowing.c3d").cameras().dtype
    /// dtype('uint8')
    #[pyo3(signature = (markers=None, frames=None, *, index=None))]
    fn cameras<'py>(
        &self,
        py: Python<'py>,
        markers: Option<Names>,
        frames: FrameArg,
        index: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.per_point(py, markers, index, frames, |p| p.cameras)
    }

    /// The analog channels, float64 ``(channels, samples)`` (``(samples,)`` for one channel
    /// named by a bare ``str``), scaled as ``c3dcut export`` scales them: (raw −
    /// ANALOG:OFFSET) × ANALOG:SCALE × ANALOG:GEN_SCALE. A frame holds
    /// ``analog_samples_per_frame`` samples of each channel, so ``frames=(first, last)``
    /// gives ``(last − first + 1) × analog_samples_per_frame`` samples, at the times
    /// ``analog_times(frames)`` gives.
    ///
    /// >>> f = c3dcut.open("samples/rowing.c3d")
    /// >>> f.analogs().shape, f.analog_rate
    /// ((1, 25000), 1000.0)
    /// >>> f.analogs("FORCE", frames=(1, 10)).shape
    /// (100,)
    #[pyo3(signature = (channels=None, frames=None, *, index=None))]
    fn analogs<'py>(
        &self,
        py: Python<'py>,
        channels: Option<Names>,
        frames: FrameArg,
        index: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let parsed = self.parsed()?;
        let file = parsed.file();
        let one = Names::is_one(channels.as_ref());
        let channels = lookup::find(py, file, Kind::Channel, channels, index, self.path())?;
        let rows = frame_indices(file, frames, self.path())?;
        let array: Array2<f64> = py.detach(|| decode::analogs(file, &channels, rows));
        Ok(without_name_axis(py, array, one.then_some(Axis(0))))
    }

    /// The stored point words as they lie in the file, float32 ``(frames, points, 4)``:
    /// x, y, z and the fourth word (negative when invalid; otherwise camera mask × 256 +
    /// residual / |POINT:SCALE|). A read-only view of the file's memory map: nothing is
    /// copied or decoded, and the array keeps the map alive (as its ``base``), even after
    /// ``close()``. Only an Intel float32 file holds IEEE floats in this machine's order; any
    /// other encoding raises ``ValueError`` saying why (``points()`` decodes them all).
    ///
    /// >>> c3dcut.convert("samples/rowing.c3d", "rowing_f32.c3d", storage="float32")
    /// >>> f = c3dcut.open("rowing_f32.c3d")
    /// >>> raw = f.point_data()
    /// >>> raw.shape, raw.flags.writeable
    /// ((2500, 4, 4), False)
    fn point_data<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f32>>> {
        let parsed = self.parsed()?;
        let file = parsed.file();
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
                self.path().display()
            )));
        }
        let data = file.frame_data();
        let (frames, points) = (file.frame_count(), file.point_info().count);
        let stride = file.layout().frame_size / 4;
        let aligned = (data.as_ptr() as usize) % std::mem::align_of::<f32>() == 0;
        if frames == 0 || points == 0 {
            let empty = Array3::<f32>::zeros((frames, points, 4)).into_pyarray(py);
            empty.readwrite().make_nonwriteable();
            return Ok(empty);
        }
        if !cfg!(target_endian = "little") || !aligned {
            return Err(bad_option(format!(
                "{}: point_data() needs the frames at a float-aligned address on a \
                 little-endian machine: use points()",
                self.path().display()
            )));
        }
        let needed = (frames - 1) * stride * 4 + points * 16;
        if data.len() < needed || stride < points * 4 {
            return Err(bad_option(format!(
                "{}: the frames are shorter than their points",
                self.path().display()
            )));
        }
        // SAFETY: `data` is the mapped (or read) frame section, owned by `parsed`'s
        // `FileData`, which never moves or changes while an `Arc` of it lives; the view's
        // last element lies inside it (checked above), every element is an aligned f32
        // (checked above: the section starts aligned and a frame is a whole number of 4-byte
        // words), and any bit pattern is a valid f32. The array's base holds that `Arc`, so
        // the map outlives the array, whatever becomes of this object.
        let view = unsafe {
            ArrayView3::from_shape_ptr(
                (frames, points, 4).strides((stride, 4, 1)),
                data.as_ptr().cast::<f32>(),
            )
        };
        let owner = Bound::new(
            py,
            MapOwner {
                _parsed: Arc::clone(&parsed),
            },
        )?;
        let array = unsafe { PyArray3::borrow_from_array(&view, owner.into_any()) };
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
        let parsed = self.parsed()?;
        crate::plates::force_plates(
            py,
            parsed.file(),
            self.path(),
            plates,
            frames,
            baseline,
            threshold,
        )
    }

    fn __repr__(&self) -> String {
        let shown = format!("{:?}", self.path.display().to_string());
        let Ok(parsed) = self.parsed() else {
            return format!("<c3dcut.C3dFile {shown} (closed)>");
        };
        let f = parsed.file();
        format!(
            "<c3dcut.C3dFile {shown}: {} frames {}..{} at {} Hz, {} points, {} analog channels, {} {}>",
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

/// Unpickles a `C3dFile`: opens the file at the absolute `path` again, if it is still the
/// file of `size` bytes modified at `mtime_ns`.
///
/// # Errors
/// `C3dError` when the file has changed; as `open` otherwise.
#[pyfunction]
pub fn _reopen(py: Python<'_>, path: PathBuf, size: u64, mtime_ns: i128) -> PyResult<File> {
    let then = Stamp {
        path: path.clone(),
        size,
        mtime_ns,
    };
    let file = File::open(py, path)?;
    match then.changed(&file.stamp) {
        None => Ok(file),
        Some(change) => Err(c3d_error(
            py,
            format!(
                "{}: the file changed after this C3dFile was pickled ({change}); open it again",
                file.path.display()
            ),
            &file.path,
            None,
        )),
    }
}
