//! `export --mot`: the force plates as an OpenSim storage file (`.mot`) for ExternalLoads,
//! which `opensim.Storage(path)` reads.
//!
//! ```text
//! walk.mot
//! version=1
//! nRows=9992
//! nColumns=19
//! inDegrees=no
//! endheader
//! time ground_force_1_vx ground_force_1_vy ground_force_1_vz ground_force_1_px …
//! 0 0 0 0 0 …
//! ```
//! The header lines are OpenSim's; the column line and the rows are tab-separated.
//! For each plate n: the force (N), the point it acts at, which is the centre of pressure
//! (m), and the torque there, which is the free moment (N·m), all in the lab frame (or
//! OpenSim's Y-up frame with `--y-up`). While the plate is below the COP threshold its nine
//! values are 0: no force, so nothing for OpenSim to apply.

use std::io::Write;
use std::path::Path;

use c3d::forces::Forces;

use super::rows::Rows;
use crate::output::CliError;

/// How the MOT is written: its name, the unit conversion, the frame.
pub(super) struct MotOptions<'a> {
    /// The name on the header's first line: the output file's name.
    pub name: &'a str,
    /// Metres per POINT:UNITS (0.001 for mm).
    pub metres_per_unit: f64,
    /// Map (x, y, z) to (x, z, −y) (`--y-up`).
    pub y_up: bool,
}

/// Metres per POINT:UNITS: mm, cm and m, or those words spelt out, whole or cut short as
/// 4-character UNITS store them (`mete`; [`c3d::metres_per_unit`] reads them); any other unit
/// is an error that names it, since OpenSim needs metres and a guess would scale every COP.
pub(super) fn metres_per_unit(path: &Path, forces: &Forces) -> Result<f64, CliError> {
    const CONVERTED: [f64; 3] = [1e-3, 1e-2, 1.0];
    let units = forces.units.as_str();
    match c3d::metres_per_unit(units) {
        Some(scale) if CONVERTED.contains(&scale) => Ok(scale),
        _ => Err(CliError::msg(format!(
            "{}: POINT:UNITS is {units:?}: --mot converts mm, cm and m to metres, not that",
            path.display()
        ))),
    }
}

/// Writes the header and one row per analog sample.
pub(super) fn write(
    file: &c3d::C3dFile<'_>,
    forces: &Forces,
    options: &MotOptions<'_>,
    w: &mut dyn Write,
) -> Result<(), CliError> {
    let rows = super::forces::sample_count(forces);
    let name = options.name.replace(['\n', '\r'], " ");
    write!(
        w,
        "{name}\nversion=1\nnRows={rows}\nnColumns={}\ninDegrees=no\nendheader\ntime",
        1 + 9 * forces.plates.len()
    )?;
    for p in &forces.plates {
        let n = p.plate.number;
        for axis in ["x", "y", "z"] {
            write!(w, "\tground_force_{n}_v{axis}")?;
        }
        for axis in ["x", "y", "z"] {
            write!(w, "\tground_force_{n}_p{axis}")?;
        }
        for axis in ["x", "y", "z"] {
            write!(w, "\tground_torque_{n}_{axis}")?;
        }
    }
    writeln!(w)?;
    let mut row = Rows::new();
    for i in 0..rows {
        let (_, _, time) = super::forces::sample_at(file, forces, i);
        row.csv_f64(time);
        for p in &forces.plates {
            let (Some(cop), Some(torque)) = (p.cop[i], p.free_moment[i]) else {
                row.extend(b"\t0\t0\t0\t0\t0\t0\t0\t0\t0");
                continue;
            };
            let to_metres = |v: [f64; 3]| v.map(|x| x * options.metres_per_unit);
            for v in [p.force[i], to_metres(cop), to_metres(torque)] {
                for x in super::axes(v, options.y_up) {
                    row.push(b'\t');
                    // As the CSV's cells: float32 digits (0.1 µm, far below a COP's
                    // precision), more would be noise.
                    row.csv_f32(x as f32);
                }
            }
        }
        row.end_line(w)?;
    }
    row.flush(w)?;
    Ok(())
}
