//! Which markers are the heels, the toes and the pelvis: the names labs give them, tried in
//! order (the first that the file has, with valid frames, wins), or the user's own.

use crate::error::CutError;

/// The heel's names, for the left side (the right side's start with `R` instead of `L`):
/// Plug-in Gait, the CAST/IOR sets, Codamotion, the running sets, Qualisys' Visual3D names.
pub const HEEL_NAMES: [&str; 7] = [
    "LHEE",
    "LCAL",
    "L.Heel",
    "L.Heel.Bottom",
    "L_FCC",
    "L_HEEL",
    "LHEEL",
];

/// The toe's names (the forefoot: the 2nd or 1st metatarsal head), left side.
pub const TOE_NAMES: [&str; 8] = [
    "LTOE", "LMT2", "L.MT1", "L_FM1", "LMT1", "L.MT2", "L.Toe", "L_TOE",
];

/// The single pelvis markers (the sacrum), tried before the pairs.
pub const PELVIS_NAMES: [&str; 4] = ["SACR", "VSAC", "SACRUM", "S1"];

/// The posterior superior iliac spines, left and right, averaged when there is no sacrum.
pub const PELVIS_PAIRS: [[&str; 2]; 4] = [
    ["LPSI", "RPSI"],
    ["LPSIS", "RPSIS"],
    ["L.PSIS", "R.PSIS"],
    ["L_IPS", "R_IPS"],
];

/// The point indices of one foot's markers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Foot {
    /// The heel.
    pub heel: usize,
    /// The toe.
    pub toe: usize,
}

/// The points the detector uses.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Roles {
    /// Left and right.
    pub feet: [Foot; 2],
    /// Averaged into the pelvis.
    pub pelvis: Vec<usize>,
    /// No toe markers were found: the toes are the heels, and only strikes are given.
    pub heel_only: bool,
}

/// `L…` → `R…` for the right side's name.
fn right(name: &str) -> String {
    format!("R{}", &name[1..])
}

/// The first of `names` the file has with at least one valid frame.
fn first(file: &c3d::C3dFile<'_>, names: impl IntoIterator<Item = String>) -> Option<usize> {
    names
        .into_iter()
        .filter_map(|n| file.point_index(&n))
        .find(|&i| file.trajectory(i).iter().any(Option::is_some))
}

/// One named marker, which must exist.
fn named(file: &c3d::C3dFile<'_>, name: &str, flag: &str) -> Result<usize, CutError> {
    file.point_index(name)
        .ok_or_else(|| CutError::NoFootMarkers {
            missing: format!("no marker {name:?} (given with {flag})"),
        })
}

/// A role's two sides: the user's names, or the first of `names` each side has.
fn sides(
    file: &c3d::C3dFile<'_>,
    given: Option<&[String; 2]>,
    names: &[&str],
    role: &str,
    flag: &str,
) -> Result<[usize; 2], CutError> {
    if let Some([l, r]) = given {
        return Ok([named(file, l, flag)?, named(file, r, flag)?]);
    }
    let left = first(file, names.iter().map(|n| n.to_string()));
    let right_ = first(file, names.iter().map(|n| right(n)));
    match (left, right_) {
        (Some(l), Some(r)) => Ok([l, r]),
        (l, _) => Err(CutError::NoFootMarkers {
            missing: format!(
                "no {} {role} marker (tried {}); name them with {flag} L=NAME,R=NAME",
                if l.is_none() { "left" } else { "right" },
                names.join(", ")
            ),
        }),
    }
}

/// The pelvis: the user's markers, the sacrum, or the mean of the PSIS.
fn pelvis(file: &c3d::C3dFile<'_>, given: Option<&Vec<String>>) -> Result<Vec<usize>, CutError> {
    if let Some(names) = given {
        return names.iter().map(|n| named(file, n, "--pelvis")).collect();
    }
    if let Some(i) = first(file, PELVIS_NAMES.iter().map(|n| n.to_string())) {
        return Ok(vec![i]);
    }
    for [l, r] in PELVIS_PAIRS {
        if let (Some(a), Some(b)) = (first(file, [l.to_string()]), first(file, [r.to_string()])) {
            return Ok(vec![a, b]);
        }
    }
    Err(CutError::NoFootMarkers {
        missing: format!(
            "no pelvis marker (tried {}, and the pairs {}); name them with --pelvis A[,B]",
            PELVIS_NAMES.join(", "),
            PELVIS_PAIRS.map(|p| p.join("+")).join(", ")
        ),
    })
}

/// The detector's markers in `file`, as `options` names them or as found.
pub(crate) fn find(
    file: &c3d::C3dFile<'_>,
    options: &super::options::GaitOptions,
) -> Result<Roles, CutError> {
    let heel = sides(file, options.heel.as_ref(), &HEEL_NAMES, "heel", "--heel")?;
    let toe = sides(file, options.toe.as_ref(), &TOE_NAMES, "toe", "--toe");
    // Heels without toes still give the strikes (the heel's speed is the foot's); the
    // toes must be there when named.
    let heel_only = toe.is_err() && options.toe.is_none();
    let toe = if heel_only { heel } else { toe? };
    let pelvis = pelvis(file, options.pelvis.as_ref())?;
    Ok(Roles {
        heel_only,
        feet: [0, 1].map(|s| Foot {
            heel: heel[s],
            toe: toe[s],
        }),
        pelvis,
    })
}
