//! [`ForcePlate`]: one plate as FORCE_PLATFORM describes it, read and checked, so that a plate
//! that cannot be computed says why (in [`ForcePlate::error`]) instead of giving wrong forces.

use crate::read::file::C3dFile;
use crate::read::params::Parameters;

/// The most plates read from FORCE_PLATFORM:USED (real files have up to 14); a larger count is
/// a damaged parameter, and reading it would make one warning per phantom plate.
pub const MAX_PLATES: usize = 256;

/// One plate as FORCE_PLATFORM describes it.
///
/// Positions are in the lab frame, in POINT:UNITS. A plate whose parameters cannot give
/// forces (a CHANNEL outside ANALOG:USED, CORNERS missing or not finite, a TYPE other than
/// 1–4, a type-4 plate without its 6 × 6 CAL_MATRIX …) is still listed, with
/// [`ForcePlate::error`] saying which parameter is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct ForcePlate {
    /// 1-based position in FORCE_PLATFORM.
    pub number: usize,
    /// FORCE_PLATFORM:TYPE as stored (1–4 are computed).
    pub plate_type: i32,
    /// The plate's FORCE_PLATFORM:CHANNEL entries: 1-based analog channels, as stored.
    pub channels: Vec<i32>,
    /// The four CORNERS in the lab frame, numbered as the C3D User Guide numbers them (corner
    /// 1 in the plate's +x +y quadrant); zeros where missing.
    pub corners: [[f64; 3]; 4],
    /// ORIGIN as stored: the plate's surface centre relative to its sensor, in the plate frame
    /// (vendors differ in its sign; computing takes its z below the surface, as ezc3d does).
    pub origin: [f64; 3],
    /// CAL_MATRIX for this plate, row by row (row = output channel), when the file holds a
    /// whole 6 × 6 one for it.
    pub cal_matrix: Option<[[f64; 6]; 6]>,
    /// The mean of the corners: the point the moments are taken about.
    pub centre: [f64; 3],
    /// Edge lengths |c1 − c2| and |c2 − c3|, in POINT:UNITS.
    pub size: [f64; 2],
    /// Why the plate cannot be computed (the file then carries a `force-plate` warning).
    pub error: Option<String>,
}

impl ForcePlate {
    /// The analog channels (1-based) a plate of `plate_type` reads: 6 for types 1, 2 and 4,
    /// 8 for type 3 (Kistler); `None` for the types not computed.
    pub fn channels_needed(plate_type: i32) -> Option<usize> {
        match plate_type {
            1 | 2 | 4 => Some(6),
            3 => Some(8),
            _ => None,
        }
    }
}

impl C3dFile<'_> {
    /// The plates that FORCE_PLATFORM describes, in its order; empty when the group is
    /// missing or USED is 0. Plates whose parameters are wrong are listed with their
    /// [`ForcePlate::error`].
    ///
    /// ```
    /// # let bytes = c3d::write::to_vec(&c3d::C3d::new(100.0), &c3d::WriteOptions::default())?;
    /// let file = c3d::C3dFile::parse(&bytes)?;
    /// assert!(file.force_plates().is_empty()); // no FORCE_PLATFORM group
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn force_plates(&self) -> Vec<ForcePlate> {
        let table = Table::read(self.parameters());
        (0..table.used)
            .map(|index| table.plate(index, self.analog_info().channels))
            .collect()
    }
}

/// FORCE_PLATFORM:FPCOPPOLY's 12 COP-correction coefficients for plate `index` (0-based), when
/// the file has them all and they are finite (Kistler's type-3 plates).
pub(crate) fn cop_polynomial(params: &Parameters<'_>, index: usize) -> Option<[f64; 12]> {
    let values = params.get("FORCE_PLATFORM", "FPCOPPOLY")?.numbers()?;
    let start = index.checked_mul(12)?;
    let mine: [f64; 12] = values.get(start..start + 12)?.try_into().ok()?;
    mine.iter().all(|v| v.is_finite()).then_some(mine)
}

/// FORCE_PLATFORM's parameters, read once for all plates.
struct Table {
    /// USED, capped at [`MAX_PLATES`].
    used: usize,
    /// TYPE.
    types: Option<Vec<f64>>,
    /// CHANNEL and its first dimension (entries per plate).
    channels: Option<(Vec<f64>, usize)>,
    /// CORNERS.
    corners: Option<Vec<f64>>,
    /// ORIGIN.
    origin: Option<Vec<f64>>,
    /// CAL_MATRIX and its first two dimensions.
    cal: Option<(Vec<f64>, [usize; 2])>,
}

impl Table {
    /// Reads the group's parameters (each `None` when missing or not numeric).
    fn read(params: &Parameters<'_>) -> Table {
        let numbers = |name: &str| params.get("FORCE_PLATFORM", name).and_then(|p| p.numbers());
        let used = params
            .get("FORCE_PLATFORM", "USED")
            .and_then(|p| p.first_number())
            .filter(|u| u.is_finite() && *u > 0.0)
            .map_or(0, |u| (u as usize).min(MAX_PLATES));
        let channels = params.get("FORCE_PLATFORM", "CHANNEL").and_then(|p| {
            let per_plate = p.dimensions().first().copied().unwrap_or(1);
            p.numbers().map(|v| (v, per_plate))
        });
        let cal = params.get("FORCE_PLATFORM", "CAL_MATRIX").and_then(|p| {
            let d = p.dimensions();
            let shape = [
                d.first().copied().unwrap_or(0),
                d.get(1).copied().unwrap_or(0),
            ];
            p.numbers().map(|v| (v, shape))
        });
        Table {
            used,
            types: numbers("TYPE"),
            channels,
            corners: numbers("CORNERS"),
            origin: numbers("ORIGIN"),
            cal,
        }
    }

    /// Plate `index` (0-based), checked against `analog_used` channels.
    fn plate(&self, index: usize, analog_used: usize) -> ForcePlate {
        let mut errors = Vec::new();
        let plate_type = match self.types.as_ref().and_then(|t| t.get(index)) {
            Some(&t) if t.is_finite() => t as i32,
            _ => {
                errors.push("FORCE_PLATFORM:TYPE has no entry for it".to_string());
                0
            }
        };
        let needed = ForcePlate::channels_needed(plate_type);
        if needed.is_none() && errors.is_empty() {
            errors.push(format!(
                "FORCE_PLATFORM:TYPE {plate_type} is not a type this reader computes (1, 2, 3 or 4)"
            ));
        }
        let channels = self.channels(index, needed, analog_used, &mut errors);
        let corners = self.corners(index, &mut errors);
        let origin = self.origin(index, &mut errors);
        let cal_matrix = self.cal_matrix(index, plate_type == 4, &mut errors);
        let centre = mean_corner(&corners);
        let size = [
            distance(corners[0], corners[1]),
            distance(corners[1], corners[2]),
        ];
        ForcePlate {
            number: index + 1,
            plate_type,
            channels,
            corners,
            origin,
            cal_matrix,
            centre,
            size,
            error: (!errors.is_empty()).then(|| errors.join("; ")),
        }
    }

    /// The plate's CHANNEL entries, checked: as many as its type reads, each within
    /// 1..=ANALOG:USED.
    fn channels(
        &self,
        index: usize,
        needed: Option<usize>,
        analog_used: usize,
        errors: &mut Vec<String>,
    ) -> Vec<i32> {
        let Some((values, per_plate)) = &self.channels else {
            errors.push("FORCE_PLATFORM:CHANNEL is missing or not numbers".to_string());
            return Vec::new();
        };
        let stored: Vec<i32> = values
            .iter()
            .skip(index.saturating_mul(*per_plate))
            .take(*per_plate)
            .map(|&c| if c.is_finite() { c as i32 } else { 0 })
            .collect();
        let Some(needed) = needed else {
            return stored;
        };
        if stored.len() < needed {
            errors.push(format!(
                "FORCE_PLATFORM:CHANNEL has {} entries for it, its type needs {needed}",
                stored.len()
            ));
            return stored;
        }
        let outside: Vec<String> = stored[..needed]
            .iter()
            .filter(|&&c| c < 1 || c as usize > analog_used)
            .map(i32::to_string)
            .collect();
        if !outside.is_empty() {
            errors.push(format!(
                "FORCE_PLATFORM:CHANNEL {} outside the analog channels 1..={analog_used} (ANALOG:USED)",
                outside.join(", ")
            ));
        }
        stored
    }

    /// The plate's four CORNERS, checked: present, finite, and spanning a plane.
    fn corners(&self, index: usize, errors: &mut Vec<String>) -> [[f64; 3]; 4] {
        let mut corners = [[0.0; 3]; 4];
        let Some(values) = self.slice(&self.corners, index, 12) else {
            errors.push(match &self.corners {
                None => "FORCE_PLATFORM:CORNERS is missing or not numbers".to_string(),
                Some(_) => "FORCE_PLATFORM:CORNERS has no 4 corners for it".to_string(),
            });
            return corners;
        };
        for (k, corner) in corners.iter_mut().enumerate() {
            corner.copy_from_slice(&values[3 * k..3 * k + 3]);
        }
        if values.iter().any(|v| !v.is_finite()) {
            errors.push("FORCE_PLATFORM:CORNERS is not finite".to_string());
        } else if crate::forces::math::PlateFrame::new(&corners).is_none() {
            errors.push("FORCE_PLATFORM:CORNERS do not span a plane".to_string());
        }
        corners
    }

    /// The plate's ORIGIN, checked: present and finite.
    fn origin(&self, index: usize, errors: &mut Vec<String>) -> [f64; 3] {
        let Some(values) = self.slice(&self.origin, index, 3) else {
            errors.push(match &self.origin {
                None => "FORCE_PLATFORM:ORIGIN is missing or not numbers".to_string(),
                Some(_) => "FORCE_PLATFORM:ORIGIN has no 3 values for it".to_string(),
            });
            return [0.0; 3];
        };
        if values.iter().any(|v| !v.is_finite()) {
            errors.push("FORCE_PLATFORM:ORIGIN is not finite".to_string());
        }
        [values[0], values[1], values[2]]
    }

    /// The plate's 6 × 6 CAL_MATRIX when the file has one (stored column by column, as
    /// ezc3d reads it); a type-4 plate must have one, whole and finite.
    fn cal_matrix(
        &self,
        index: usize,
        required: bool,
        errors: &mut Vec<String>,
    ) -> Option<[[f64; 6]; 6]> {
        let found = match &self.cal {
            None => Err("FORCE_PLATFORM:CAL_MATRIX is missing".to_string()),
            Some((_, shape)) if *shape != [6, 6] => Err(format!(
                "FORCE_PLATFORM:CAL_MATRIX is {}×{}, not 6×6",
                shape[0], shape[1]
            )),
            Some((values, _)) => values
                .get(index * 36..index * 36 + 36)
                .ok_or_else(|| "FORCE_PLATFORM:CAL_MATRIX has no 6×6 matrix for it".to_string()),
        };
        let matrix = found.and_then(|v| {
            if v.iter().all(|x| x.is_finite()) {
                let mut m = [[0.0; 6]; 6];
                for (k, &x) in v.iter().enumerate() {
                    m[k % 6][k / 6] = x;
                }
                Ok(m)
            } else {
                Err("FORCE_PLATFORM:CAL_MATRIX is not finite".to_string())
            }
        });
        match matrix {
            Ok(m) => Some(m),
            Err(why) => {
                if required {
                    errors.push(format!("{why} (type 4 needs it)"));
                }
                None
            }
        }
    }

    /// `len` values of a parameter for plate `index`, when it holds them all.
    fn slice<'v>(
        &self,
        values: &'v Option<Vec<f64>>,
        index: usize,
        len: usize,
    ) -> Option<&'v [f64]> {
        let start = index.checked_mul(len)?;
        values.as_ref()?.get(start..start + len)
    }
}

/// The mean of four corners.
fn mean_corner(corners: &[[f64; 3]; 4]) -> [f64; 3] {
    let mut c = [0.0; 3];
    for corner in corners {
        for (a, b) in c.iter_mut().zip(corner) {
            *a += b / 4.0;
        }
    }
    c
}

/// The distance between two points.
fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    a.iter()
        .zip(&b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}
