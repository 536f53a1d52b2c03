//! A file's facts as Python values: parameters (str, list of str, or numpy arrays shaped as
//! stored), events and warnings as dicts.

use numpy::ndarray::Array1;
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use c3d::{DataType, Parameter};

/// A parameter's value: a `str` (a character scalar or line), a list of `str` (a character
/// array of two or more dimensions), or a numpy array shaped as the parameter's dimensions
/// reversed (C order: the first dimension varies fastest in C3D), of `uint8`, `int16` or
/// `float32`.
pub fn parameter_value<'py>(py: Python<'py>, p: &Parameter<'_>) -> PyResult<Bound<'py, PyAny>> {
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
pub fn event_dict<'py>(py: Python<'py>, e: &c3d::Event) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("label", &e.label)?;
    d.set_item("context", &e.context)?;
    d.set_item("time_s", e.time_s)?;
    d.set_item("frame", e.frame)?;
    d.set_item("source", e.source.name())?;
    Ok(d)
}

/// A file's warning as `C3dFile.warnings` and the cut's report give it: `code`, `message`,
/// `offset`.
pub fn warning_dict<'py>(py: Python<'py>, w: &c3d::Warning) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("code", w.code.as_str())?;
    d.set_item("message", &w.message)?;
    d.set_item("offset", w.offset)?;
    Ok(d)
}

/// The parameter section: group name → parameter name → value (the first of a repeated
/// name).
pub fn parameters<'py>(py: Python<'py>, file: &c3d::C3dFile<'_>) -> PyResult<Bound<'py, PyDict>> {
    let params = file.parameters();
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
