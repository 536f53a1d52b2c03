//! Finding markers and analog channels by name: a `Subject:` prefix may be left out, unless
//! that makes the name ambiguous; a name that matches nothing gets the closest labels.

use crate::error::CutError;

/// What kind of name was looked up, for [`UnknownName`]'s message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NameKind {
    /// A marker (`export --markers`).
    Marker,
    /// The moving marker of a cut (`--marker`).
    MovingMarker,
    /// The reference marker of a cut (`--reference`).
    ReferenceMarker,
    /// An analog channel.
    AnalogChannel,
}

impl NameKind {
    /// `marker`, `moving marker`, `reference marker` or `analog channel`.
    pub fn as_str(self) -> &'static str {
        match self {
            NameKind::Marker => "marker",
            NameKind::MovingMarker => "moving marker",
            NameKind::ReferenceMarker => "reference marker",
            NameKind::AnalogChannel => "analog channel",
        }
    }

    /// Whether it names an analog channel rather than a marker.
    pub fn is_analog(self) -> bool {
        self == NameKind::AnalogChannel
    }
}

/// A name that matches no label: the closest labels (at most five: those the name begins, or
/// that begin it, then those within a few edits, ignoring case and a `Subject:` prefix) and
/// how many labels there are, so that a file's 311 labels do not bury the line that matters.
///
/// Its message is `no marker "LFNI"; closest: LFIN (of 12 markers)`; a program that can say
/// how to list the labels adds that with [`UnknownName::message`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}", self.message(None))]
pub struct UnknownName {
    /// What was looked up.
    pub kind: NameKind,
    /// The name as given.
    pub name: String,
    /// The closest labels, the closest first.
    pub closest: Vec<String>,
    /// How many labels of that kind the file has.
    pub count: usize,
}

impl UnknownName {
    /// Looks `name` up in `labels` for the message of a name that matched none.
    pub fn new(kind: NameKind, name: &str, labels: &[String]) -> UnknownName {
        UnknownName {
            kind,
            name: name.to_string(),
            closest: closest(name, labels)
                .into_iter()
                .map(str::to_string)
                .collect(),
            count: labels.len(),
        }
    }

    /// The message, with `hint` (how to list the labels) after the count:
    /// `no marker "X"; closest: A, B (of 12 markers; HINT)`.
    pub fn message(&self, hint: Option<&str>) -> String {
        let (kind, name) = (self.kind.as_str(), &self.name);
        let plural = if self.kind.is_analog() {
            "analog channels"
        } else {
            "markers"
        };
        if self.count == 0 {
            return format!("no {kind} {name:?}: the file has no {plural}");
        }
        let close = if self.closest.is_empty() {
            "none is close".to_string()
        } else {
            format!("closest: {}", self.closest.join(", "))
        };
        let hint = hint.map_or_else(String::new, |h| format!("; {h}"));
        format!(
            "no {kind} {name:?}; {close} (of {} {plural}{hint})",
            self.count
        )
    }
}

/// The marker `name` names, as [`c3d::C3dFile::point_index`] finds it, except that a bare name
/// (no `Subject:` prefix) matching the labels of two or more subjects, and no label exactly,
/// is an error listing them ([`CutError::AmbiguousMarker`]): taking the first would silently
/// pick one subject's marker. `Ok(None)` when no label matches.
///
/// # Errors
/// [`CutError::AmbiguousMarker`], as above.
pub fn find_marker(file: &c3d::C3dFile<'_>, name: &str) -> Result<Option<usize>, CutError> {
    let labels = &file.point_info().labels;
    if !name.contains(':') && !labels.iter().any(|l| l.eq_ignore_ascii_case(name)) {
        let matching: Vec<String> = labels
            .iter()
            .filter(|l| {
                l.rsplit_once(':')
                    .is_some_and(|(_, bare)| bare.eq_ignore_ascii_case(name))
            })
            .cloned()
            .collect();
        if matching.len() > 1 {
            return Err(CutError::AmbiguousMarker {
                name: name.to_string(),
                matching,
            });
        }
    }
    Ok(file.point_index(name))
}

/// The marker `name` names ([`find_marker`]); a name that matches none is an error with the
/// closest labels.
///
/// # Errors
/// [`CutError::AmbiguousMarker`], or [`CutError::UnknownName`] of `kind`.
pub fn marker(file: &c3d::C3dFile<'_>, name: &str, kind: NameKind) -> Result<usize, CutError> {
    find_marker(file, name)?
        .ok_or_else(|| UnknownName::new(kind, name, &file.point_info().labels).into())
}

/// The analog channel `name` names ([`c3d::C3dFile::analog_index`]); a name that matches
/// none is an error with the closest labels.
///
/// # Errors
/// [`CutError::UnknownName`].
pub fn channel(file: &c3d::C3dFile<'_>, name: &str) -> Result<usize, CutError> {
    file.analog_index(name).ok_or_else(|| {
        UnknownName::new(NameKind::AnalogChannel, name, &file.analog_info().labels).into()
    })
}

/// Up to five labels close to `name`, the closest first: a prefix either way (distance 0),
/// else an edit distance of at most a third of the name's length (at least 1), on the
/// lowercased label and on its bare part after a `Subject:` prefix.
pub fn closest<'l>(name: &str, labels: &'l [String]) -> Vec<&'l str> {
    let wanted = name.trim().to_lowercase();
    let wanted = wanted
        .rsplit_once(':')
        .map_or(wanted.as_str(), |(_, b)| b)
        .to_string();
    if wanted.is_empty() {
        return Vec::new();
    }
    let limit = (wanted.chars().count() / 3).max(1);
    let mut scored: Vec<(usize, usize, &str)> = labels
        .iter()
        .enumerate()
        .filter_map(|(i, label)| {
            let lower = label.trim().to_lowercase();
            let bare = lower.rsplit_once(':').map_or(lower.as_str(), |(_, b)| b);
            let d = [lower.as_str(), bare]
                .into_iter()
                .filter(|l| !l.is_empty())
                .map(|l| {
                    if l.starts_with(&wanted) || wanted.starts_with(l) {
                        0
                    } else {
                        edit_distance(&wanted, l)
                    }
                })
                .min()?;
            (d <= limit).then_some((d, i, label.as_str()))
        })
        .collect();
    scored.sort_unstable();
    scored.into_iter().take(5).map(|(_, _, l)| l).collect()
}

/// The Levenshtein distance between two strings, by characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row.first().copied().unwrap_or(0);
        if let Some(r) = row.first_mut() {
            *r = i + 1;
        }
        for (j, &cb) in b.iter().enumerate() {
            let (left, above) = match (row.get(j), row.get(j + 1)) {
                (Some(&l), Some(&a)) => (l, a),
                _ => break,
            };
            if let Some(r) = row.get_mut(j + 1) {
                *r = (above + 1)
                    .min(left + 1)
                    .min(diagonal + usize::from(ca != cb));
            }
            diagonal = above;
        }
    }
    row.last().copied().unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn edit_distance_counts_insertions_deletions_and_substitutions() {
        assert_eq!(edit_distance("", ""), 0);
        assert_eq!(edit_distance("lfin", "lfin"), 0);
        assert_eq!(edit_distance("lfin", "rfin"), 1);
        assert_eq!(edit_distance("lfin", "lfinx"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("fz1", ""), 3);
    }

    #[test]
    fn closest_names_come_first_and_stop_at_five() {
        let l = labels(&[
            "LFIN",
            "RFIN",
            "ERGO",
            "SEAT",
            "Anna:LHEE",
            "Fz1",
            "Fz2",
            "Fz3",
            "Fz4",
            "Fz5",
            "Fz6",
        ]);
        assert_eq!(
            closest("LFNI", &l),
            Vec::<&str>::new(),
            "two edits of four letters is too far"
        );
        assert_eq!(closest("LFIM", &l), vec!["LFIN"]);
        assert_eq!(closest("lhee", &l), vec!["Anna:LHEE"]);
        assert_eq!(closest("Force.Fz1", &l), Vec::<&str>::new());
        assert_eq!(closest("Fz", &l), vec!["Fz1", "Fz2", "Fz3", "Fz4", "Fz5"]);
        assert_eq!(closest("Fz7", &l), vec!["Fz1", "Fz2", "Fz3", "Fz4", "Fz5"]);
    }

    #[test]
    fn the_message_is_one_line_with_the_count_and_the_hint() {
        let l: Vec<String> = (0..311).map(|i| format!("Force.Fx{i}")).collect();
        let u = UnknownName::new(NameKind::AnalogChannel, "Force.Fz1", &l);
        assert_eq!(
            u.message(Some("`c3dcut info walk.c3d` lists the analog labels")),
            "no analog channel \"Force.Fz1\"; closest: Force.Fx1, Force.Fx0, Force.Fx2, \
             Force.Fx3, Force.Fx4 (of 311 analog channels; `c3dcut info walk.c3d` lists the \
             analog labels)"
        );
        assert_eq!(
            u.to_string(),
            "no analog channel \"Force.Fz1\"; closest: Force.Fx1, Force.Fx0, Force.Fx2, \
             Force.Fx3, Force.Fx4 (of 311 analog channels)"
        );
        assert_eq!(
            UnknownName::new(NameKind::Marker, "X", &[]).to_string(),
            "no marker \"X\": the file has no markers"
        );
    }
}
