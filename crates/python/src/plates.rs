//! `C3dFile.force_plates()`: each plate's force, moment, centre of pressure and free moment
//! at every analog sample, from [`c3d::forces::compute`], as `c3dcut export --forces` writes
//! them, in numpy arrays.

use std::path::Path;

use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use c3d::forces::{CopThreshold, ForceOptions, PlateForces};

use crate::error::bad_option;
use crate::select::{frame_numbers, FrameArg};

/// One force plate and its values over the samples asked for, in the lab frame: force in N,
/// moment about the plate's centre (the mean of its corners) in N × POINT:UNITS, centre of
/// pressure in POINT:UNITS, free moment (the torque at the COP about the plate's normal) in
/// N × POINT:UNITS. ``cop`` and ``free_moment`` are NaN while the force is below the COP
/// threshold. For example, the first plate of OpenSim's ``walking2.c3d`` (2000 Hz, 1249
/// frames of 8 samples) is number 1, type 2, channels ``[1, 2, 3, 4, 5, 6]``, and its
/// ``force`` has the shape ``(9992, 3)``.
#[pyclass(frozen, module = "c3dcut", name = "ForcePlate")]
pub struct ForcePlate {
    /// The plate's number: its 1-based position in FORCE_PLATFORM.
    #[pyo3(get)]
    number: usize,
    /// FORCE_PLATFORM:TYPE as stored (1 to 4).
    #[pyo3(get, name = "type")]
    plate_type: i32,
    /// Its analog channels, 1-based as FORCE_PLATFORM:CHANNEL stores them.
    #[pyo3(get)]
    channels: Vec<i32>,
    /// float64 ``(4, 3)``: the corners in the lab frame, POINT:UNITS.
    #[pyo3(get)]
    corners: Py<PyArray2<f64>>,
    /// float64 ``(3,)``: FORCE_PLATFORM:ORIGIN as stored.
    #[pyo3(get)]
    origin: Py<PyArray1<f64>>,
    /// float64 ``(3,)``: the mean of the corners, about which ``moment`` is taken.
    #[pyo3(get)]
    centre: Py<PyArray1<f64>>,
    /// float64 ``(samples, 3)``: the force, N.
    #[pyo3(get)]
    force: Py<PyArray2<f64>>,
    /// float64 ``(samples, 3)``: the moment about ``centre``, N × POINT:UNITS.
    #[pyo3(get)]
    moment: Py<PyArray2<f64>>,
    /// float64 ``(samples, 3)``: the centre of pressure, POINT:UNITS; NaN when undefined.
    #[pyo3(get)]
    cop: Py<PyArray2<f64>>,
    /// float64 ``(samples, 3)``: the free moment, N × POINT:UNITS; NaN when undefined.
    #[pyo3(get)]
    free_moment: Py<PyArray2<f64>>,
}

#[pymethods]
impl ForcePlate {
    /// `<ForcePlate 1 type 2 channels [1, 2, 3, 4, 5, 6], 9992 samples>`.
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "<ForcePlate {} type {} channels {:?}, {} samples>",
            self.number,
            self.plate_type,
            self.channels,
            self.force.bind(py).len().unwrap_or(0)
        )
    }
}

/// `cop_threshold`: `"5%"`, `"20"` (newtons), or a number of newtons.
pub enum ThresholdArg {
    /// As the CLI's `--cop-threshold` reads it.
    Text(String),
    /// Newtons.
    Newtons(f64),
}

impl<'a, 'py> FromPyObject<'a, 'py> for ThresholdArg {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<ThresholdArg> {
        if let Ok(text) = obj.extract::<String>() {
            return Ok(ThresholdArg::Text(text));
        }
        obj.extract::<f64>().map(ThresholdArg::Newtons).map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "expected a COP threshold: a number of newtons, or a str such as \"20\" or \"5%\", got {}",
                obj.get_type().name().map_or_else(|_| "?".into(), |n| n.to_string())
            ))
        })
    }
}

/// The plates of `file`, as `C3dFile.force_plates` documents them.
pub fn force_plates(
    py: Python<'_>,
    file: &c3d::C3dFile<'_>,
    path: &Path,
    plates: Option<Vec<usize>>,
    frames: FrameArg,
    baseline: bool,
    cop_threshold: ThresholdArg,
) -> PyResult<Vec<ForcePlate>> {
    let cop_threshold = match cop_threshold {
        ThresholdArg::Text(t) => t
            .parse::<CopThreshold>()
            .map_err(|e| bad_option(format!("cop_threshold {t:?}: {e}")))?,
        ThresholdArg::Newtons(n) => CopThreshold::Newtons(n),
    };
    let frames = match frames {
        None => None,
        Some(_) => {
            let (first, last) = frame_numbers(file, frames, path)?;
            Some(first..=last)
        }
    };
    let options = ForceOptions {
        plates,
        frames,
        baseline,
        cop_threshold,
        ..ForceOptions::default()
    };
    let forces = py
        .detach(|| c3d::forces::compute(file, &options))
        .map_err(|e| bad_option(format!("{}: {e}", path.display())))?;
    crate::warn::emit(py, path, &forces.warnings)?;
    Ok(forces.plates.iter().map(|p| plate(py, p)).collect())
}

/// One plate's values as numpy arrays, undefined values as NaN.
fn plate(py: Python<'_>, p: &PlateForces) -> ForcePlate {
    let rows = |v: &[[f64; 3]]| -> Py<PyArray2<f64>> {
        let flat: Vec<f64> = v.iter().flatten().copied().collect();
        numpy::ndarray::Array2::from_shape_vec((v.len(), 3), flat)
            .unwrap_or_else(|_| numpy::ndarray::Array2::zeros((0, 3)))
            .into_pyarray(py)
            .unbind()
    };
    let defined = |v: &[Option<[f64; 3]>]| -> Vec<[f64; 3]> {
        v.iter().map(|x| x.unwrap_or([f64::NAN; 3])).collect()
    };
    let vector = |v: [f64; 3]| v.to_vec().into_pyarray(py).unbind();
    ForcePlate {
        number: p.plate.number,
        plate_type: p.plate.plate_type,
        channels: p.plate.channels.clone(),
        corners: rows(&p.plate.corners),
        origin: vector(p.plate.origin),
        centre: vector(p.plate.centre),
        force: rows(&p.force),
        moment: rows(&p.moment),
        cop: rows(&defined(&p.cop)),
        free_moment: rows(&defined(&p.free_moment)),
    }
}
