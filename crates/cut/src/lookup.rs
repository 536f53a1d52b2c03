//! Finding markers and analog channels of a file by name: a `Subject:` prefix may be left out,
//! unless that makes the name ambiguous; a prefix the file does not know matches nothing; a
//! name that matches nothing gets the closest labels; a name that matches several labels (two
//! subjects', or a label held twice) is an error listing their positions, unless an
//! occurrence index picks one.
//!
//! ```
//! use c3d_cut::lookup::{self, NameKind};
//! # let bytes = c3d_cut::c3d::write::to_vec(&{
//! #     let mut m = c3d_cut::c3d::C3d::new(100.0);
//! #     for l in ["LFIN", "ERGO", "LFIN"] { m.add_point(l, &[Some([0.0; 3])]); }
//! #     m
//! # }, &c3d_cut::c3d::WriteOptions::new(c3d_cut::c3d::Processor::Intel, c3d_cut::c3d::Storage::Float32))?;
//! # let file = c3d_cut::c3d::C3dFile::parse(&bytes)?;
//! // POINT:LABELS is LFIN, ERGO, LFIN.
//! assert_eq!(lookup::marker(&file, "ergo", NameKind::Marker)?, 1);
//! let twice = lookup::marker(&file, "LFIN", NameKind::Marker).unwrap_err();
//! assert!(twice.to_string().contains("LFIN (position 0), LFIN (position 2)"));
//! assert_eq!(lookup::marker_occurrence(&file, "LFIN", NameKind::Marker, 1)?, 2);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::error::CutError;
pub use crate::names::{closest, matching, AmbiguousName, NameKind, UnknownName};

/// The subjects a file names: SUBJECTS:NAMES and SUBJECTS:LABEL_PREFIXES (without the colon),
/// and the older SUBJECT:NAME, so that `Rower:LFIN` finds a bare `LFIN` in a file of the
/// subject `Rower`, and only then.
pub fn subjects(file: &c3d::C3dFile<'_>) -> Vec<String> {
    let p = file.parameters();
    [
        ("SUBJECTS", "NAMES"),
        ("SUBJECTS", "LABEL_PREFIXES"),
        ("SUBJECT", "NAME"),
    ]
    .into_iter()
    .filter_map(|(group, name)| p.strings_continued(group, name))
    .flatten()
    .map(|s| s.trim().trim_end_matches(':').to_string())
    .filter(|s| !s.is_empty())
    .collect()
}

/// The one label of `labels` that `name` names, or the `occurrence`-th (0-based) of those it
/// matches when given.
fn find(
    kind: NameKind,
    labels: &[String],
    name: &str,
    subjects: &[String],
    occurrence: Option<usize>,
) -> Result<usize, CutError> {
    let found = matching(labels, name, subjects);
    let listed = || AmbiguousName {
        kind,
        name: name.to_string(),
        matches: found
            .iter()
            .map(|&i| (i, labels.get(i).cloned().unwrap_or_default()))
            .collect(),
    };
    match (found.as_slice(), occurrence) {
        ([], _) => Err(UnknownName::new(kind, name, labels).into()),
        (&[one], None) => Ok(one),
        (_, None) => Err(CutError::Ambiguous(listed())),
        (several, Some(k)) => several
            .get(k)
            .copied()
            .ok_or_else(|| CutError::NoOccurrence {
                occurrence: k,
                matched: listed(),
            }),
    }
}

/// The marker `name` names (its 0-based position in POINT:LABELS): the label equal to it, else
/// equal ignoring case, else across a `Subject:` prefix ([`matching`]'s rules).
///
/// # Errors
/// [`CutError::UnknownName`] of `kind`, with the closest labels, when it names none;
/// [`CutError::Ambiguous`] when it names several (pick one with [`marker_occurrence`]).
pub fn marker(file: &c3d::C3dFile<'_>, name: &str, kind: NameKind) -> Result<usize, CutError> {
    let labels = &file.point_info().labels;
    find(kind, labels, name, &subjects(file), None)
}

/// The `occurrence`-th (0-based) of the markers `name` names, in file order: `LFIN`, 1 is
/// the second label `LFIN` of a file that holds it twice; 0 is the one label of a name that
/// names one.
///
/// # Errors
/// [`CutError::UnknownName`] when it names none; [`CutError::NoOccurrence`] when it names
/// fewer than `occurrence + 1`.
pub fn marker_occurrence(
    file: &c3d::C3dFile<'_>,
    name: &str,
    kind: NameKind,
    occurrence: usize,
) -> Result<usize, CutError> {
    let labels = &file.point_info().labels;
    find(kind, labels, name, &subjects(file), Some(occurrence))
}

/// The analog channel `name` names (its 0-based position in ANALOG:LABELS), matched as
/// [`marker`] matches.
///
/// # Errors
/// [`CutError::UnknownName`], with the closest labels; [`CutError::Ambiguous`].
pub fn channel(file: &c3d::C3dFile<'_>, name: &str) -> Result<usize, CutError> {
    let labels = &file.analog_info().labels;
    find(NameKind::AnalogChannel, labels, name, &subjects(file), None)
}

/// The `occurrence`-th (0-based) of the analog channels `name` names, as
/// [`marker_occurrence`].
///
/// # Errors
/// [`CutError::UnknownName`]; [`CutError::NoOccurrence`].
pub fn channel_occurrence(
    file: &c3d::C3dFile<'_>,
    name: &str,
    occurrence: usize,
) -> Result<usize, CutError> {
    let labels = &file.analog_info().labels;
    let subjects = subjects(file);
    find(
        NameKind::AnalogChannel,
        labels,
        name,
        &subjects,
        Some(occurrence),
    )
}
