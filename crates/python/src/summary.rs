//! `c3dcut.summary_rows(result)`: the rows `c3dcut cut --summary` writes, from a cut's
//! result, with the text cells (flags, events) in the CLI's words, made by the same code.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use c3d_cut::events::PhaseEvent;
use c3d_cut::motion_phases::PhaseFlag;
use c3d_cut::{text, PhaseRow};

/// The columns of `cut --summary`, in order, and where a row's value comes from: the
/// phase's key of that name, except `file` (the result's) and the two text cells.
const COLUMNS: &[&str] = text::SUMMARY_COLUMNS;

/// `d[key]`, which must be there.
fn item<'py>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<Bound<'py, PyAny>> {
    d.get_item(key)?.ok_or_else(|| {
        PyTypeError::new_err(format!(
            "expected a result of c3dcut.cut(): a phase without {key:?}"
        ))
    })
}

/// A number of `d` (0 where absent or null: only the text cells read these).
fn number<'py, T: FromPyObjectOwned<'py> + Default>(d: &Bound<'py, PyDict>, key: &str) -> T {
    d.get_item(key)
        .ok()
        .flatten()
        .and_then(|v| v.extract().ok())
        .unwrap_or_default()
}

/// A flag of a phase's `flags` list, as the report serialises it (`{"kind": "long_gap",
/// "frames": 12}`); `None` for a kind this version does not know.
fn flag(d: &Bound<'_, PyDict>) -> PyResult<Option<PhaseFlag>> {
    let kind: String = item(d, "kind")?.extract()?;
    Ok(match kind.as_str() {
        "long_gap" => Some(PhaseFlag::LongGap {
            frames: number(d, "frames"),
        }),
        "interpolated_gap" => Some(PhaseFlag::InterpolatedGap {
            frames: number(d, "frames"),
        }),
        "long" => Some(PhaseFlag::Long {
            median_frames: number(d, "median_frames"),
        }),
        "rest" => Some(PhaseFlag::Rest {
            start: number(d, "start"),
            frames: number(d, "frames"),
            seconds: number(d, "seconds"),
        }),
        _ => None,
    })
}

/// The part of a phase the text cells are made of, as a [`PhaseRow`].
fn phase_row(p: &Bound<'_, PyDict>) -> PyResult<PhaseRow> {
    let mut flags = Vec::new();
    for f in item(p, "flags")?.cast::<PyList>()?.iter() {
        flags.extend(flag(f.cast::<PyDict>()?)?);
    }
    let mut events = Vec::new();
    for e in item(p, "events")?.cast::<PyList>()?.iter() {
        let e = e.cast::<PyDict>()?;
        events.push(PhaseEvent {
            label: item(e, "label")?.extract()?,
            context: item(e, "context")?.extract()?,
            frame: item(e, "frame")?.extract()?,
            time_s: number(e, "time_s"),
            percent: item(e, "percent")?.extract()?,
        });
    }
    Ok(PhaseRow {
        phase: number(p, "phase"),
        start_frame: number(p, "start_frame"),
        end_frame: number(p, "end_frame"),
        start_time_s: 0.0,
        end_time_s: 0.0,
        frames: number(p, "frames"),
        max: None,
        min: None,
        mean: None,
        range: None,
        duration_s: 0.0,
        finish_frame: None,
        drive_s: None,
        recovery_s: None,
        drive_recovery_ratio: None,
        rate_per_min: None,
        valid_frames: None,
        flags,
        rms_from_mean: None,
        outlier: false,
        local: None,
        file: None,
        events,
        start_sample: 0,
        end_sample: 0,
    })
}

/// The rows of ``c3dcut cut --summary`` for a result of :func:`cut`: one dict per phase,
/// with the CSV's columns in its order (``file``, ``phase``, ``start_frame``, ``end_frame``,
/// ``frames``, ``duration_s``, ``max``, ``min``, ``mean``, ``rate_per_min``,
/// ``rms_from_mean``, ``outlier``, ``flags``, ``events``). Numbers stay numbers (``None``
/// where the CSV cell is empty); ``flags`` and ``events`` are the CSV's text cells
/// (``"gap 12 frames bridged"``, ``"Left Foot Off at 190 (61.2%)"``). A list of results
/// (a folder's) gives one table, as ``--summary`` does for a folder:
/// ``pandas.DataFrame(c3dcut.summary_rows(results))``.
///
/// >>> import c3dcut
/// >>> rows = c3dcut.summary_rows(c3dcut.cut("samples/rowing.c3d", "LFIN", "ERGO"))
/// >>> len(rows), list(rows[0])[:5]
/// (9, ['file', 'phase', 'start_frame', 'end_frame', 'frames'])
/// >>> rows[0]["start_frame"], rows[0]["end_frame"], rows[0]["flags"]
/// (105, 356, '')
#[pyfunction]
pub fn summary_rows<'py>(
    py: Python<'py>,
    result: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    let rows = PyList::empty(py);
    let results: Vec<Bound<'py, PyAny>> = match result.cast::<PyList>() {
        Ok(list) => list.iter().collect(),
        Err(_) => vec![result.clone()],
    };
    for r in results {
        let r = r.cast::<PyDict>().map_err(|_| {
            PyTypeError::new_err(format!(
                "expected a result of c3dcut.cut() (a dict) or a list of them, got {}",
                r.get_type()
                    .name()
                    .map_or_else(|_| "?".into(), |n| n.to_string())
            ))
        })?;
        let file = item(r, "file")?;
        for p in item(r, "phases")?.cast::<PyList>()?.iter() {
            let p = p.cast::<PyDict>()?;
            let cells = phase_row(p)?;
            let row = PyDict::new(py);
            for &column in COLUMNS {
                match column {
                    "file" => row.set_item(column, &file)?,
                    "flags" => row.set_item(column, text::flags_cell(&cells))?,
                    "events" => row.set_item(column, text::events_cell(&cells))?,
                    key => row.set_item(column, item(p, key)?)?,
                }
            }
            rows.append(row)?;
        }
    }
    Ok(rows)
}
