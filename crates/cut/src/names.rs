//! Matching a name against a file's labels, without the file: which labels a name means
//! ([`matching`]), the closest labels when it means none ([`closest`], by the OSA distance),
//! and the two ways a lookup can fail ([`UnknownName`], [`AmbiguousName`]). The lookups in a
//! file ([`crate::lookup`]) build on it; it imports nothing of the crate, so that the error
//! type can hold these.

/// What kind of name was looked up, for the messages of [`UnknownName`] and [`AmbiguousName`].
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

    /// `markers` or `analog channels`.
    fn plural(self) -> &'static str {
        if self.is_analog() {
            "analog channels"
        } else {
            "markers"
        }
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
        let (kind, name, plural) = (self.kind.as_str(), &self.name, self.kind.plural());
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

/// A name that matches several labels: a bare name that two subjects' labels share
/// (`Anna:LFIN`, `Ben:LFIN`), or a label the file holds twice. Taking the first would pick
/// one silently; an occurrence index picks one on purpose
/// ([`lookup::marker_occurrence`](crate::lookup::marker_occurrence)).
///
/// Its message lists every match with its position (0-based, in POINT:LABELS or
/// ANALOG:LABELS): `marker "LFIN" is ambiguous: it matches Anna:LFIN (position 0), Ben:LFIN
/// (position 1); give the subject, e.g. "Anna:LFIN"`. A program with its own way to pick
/// one says so with [`AmbiguousName::message`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}", self.message(None))]
pub struct AmbiguousName {
    /// What was looked up.
    pub kind: NameKind,
    /// The name as given.
    pub name: String,
    /// Every label it matches, as (position, label), in file order.
    pub matches: Vec<(usize, String)>,
}

impl AmbiguousName {
    /// Whether the matches are different labels (subjects), so that naming the subject
    /// picks one; otherwise the file holds the same label more than once.
    pub fn subjects_differ(&self) -> bool {
        let mut labels: Vec<String> = self
            .matches
            .iter()
            .map(|(_, l)| l.trim().to_lowercase())
            .collect();
        labels.sort();
        labels.dedup();
        labels.len() == self.matches.len()
    }

    /// The message, with `how` (how to pick one) at the end instead of the default advice:
    /// naming the subject when the labels differ, nothing more when they are the same label.
    pub fn message(&self, how: Option<&str>) -> String {
        let (kind, name) = (self.kind.as_str(), &self.name);
        let list: Vec<String> = self
            .matches
            .iter()
            .map(|(at, label)| format!("{label} (position {at})"))
            .collect();
        let advice = match how {
            Some(how) => format!("; {how}"),
            None if self.subjects_differ() => {
                let first = self.matches.first().map_or("", |(_, l)| l.as_str());
                format!("; give the subject, e.g. {first:?}")
            }
            None => String::new(),
        };
        format!(
            "{kind} {name:?} is ambiguous: it matches {}{advice}",
            list.join(", ")
        )
    }
}

/// Splits `Subject:NAME` at its last colon: (the subject, if any, and the bare name).
fn split(label: &str) -> (Option<&str>, &str) {
    match label.rsplit_once(':') {
        Some((subject, bare)) => (Some(subject), bare),
        None => (None, label),
    }
}

/// The positions of every label in `labels` that `name` means, at the first of these that
/// matches any: the labels equal to it; equal ignoring ASCII case; equal ignoring case across
/// a `Subject:` prefix (a bare name matches every subject's label, `LFIN` finds
/// `Rower:LFIN`). A prefixed name matches a bare label only when its subject is one of
/// `subjects` (the file's SUBJECTS:NAMES or LABEL_PREFIXES), so a made-up prefix matches
/// nothing; two different subjects never match each other. Several positions mean the name
/// is ambiguous.
pub fn matching(labels: &[String], name: &str, subjects: &[String]) -> Vec<usize> {
    let positions = |keep: &dyn Fn(&str) -> bool| -> Vec<usize> {
        labels
            .iter()
            .enumerate()
            .filter(|(_, l)| keep(l))
            .map(|(i, _)| i)
            .collect()
    };
    let exact = positions(&|l| l == name);
    if !exact.is_empty() {
        return exact;
    }
    let folded = positions(&|l| l.eq_ignore_ascii_case(name));
    if !folded.is_empty() {
        return folded;
    }
    let (want_subject, want_bare) = split(name);
    let known = |s: &str| {
        subjects.iter().any(|k| {
            k.trim()
                .trim_end_matches(':')
                .eq_ignore_ascii_case(s.trim())
        })
    };
    positions(&|l| {
        let (subject, bare) = split(l);
        bare.eq_ignore_ascii_case(want_bare)
            && match (want_subject, subject) {
                (Some(a), Some(b)) => a.eq_ignore_ascii_case(b),
                (Some(a), None) => known(a),
                (None, _) => true,
            }
    })
}

/// Up to five labels close to `name`, the closest first, each once: a prefix either way (distance 0),
/// else an OSA distance (an adjacent swap costs one edit, as do an insertion, a deletion and
/// a substitution) of at most a third of the name's length (at least 1), on the lowercased
/// label and on its bare part after a `Subject:` prefix.
pub fn closest<'l>(name: &str, labels: &'l [String]) -> Vec<&'l str> {
    let wanted = name.trim().to_lowercase();
    let wanted = split(&wanted).1.to_string();
    if wanted.is_empty() {
        return Vec::new();
    }
    let limit = (wanted.chars().count() / 3).max(1);
    let mut scored: Vec<(usize, usize, &str)> = labels
        .iter()
        .enumerate()
        .filter_map(|(i, label)| {
            let lower = label.trim().to_lowercase();
            let bare = split(&lower).1;
            let d = [lower.as_str(), bare]
                .into_iter()
                .filter(|l| !l.is_empty())
                .map(|l| {
                    if l.starts_with(&wanted) || wanted.starts_with(l) {
                        0
                    } else {
                        osa_distance(&wanted, l)
                    }
                })
                .min()?;
            (d <= limit).then_some((d, i, label.as_str()))
        })
        .collect();
    scored.sort_unstable();
    // A label the file holds twice is suggested once.
    let mut out: Vec<&str> = Vec::new();
    for (_, _, label) in scored {
        if out.len() == 5 {
            break;
        }
        if !out.contains(&label) {
            out.push(label);
        }
    }
    out
}

/// The optimal string alignment distance between two strings, by characters: the fewest
/// insertions, deletions, substitutions and swaps of two adjacent characters that turn one
/// into the other, no substring edited twice (Damerau–Levenshtein restricted so).
fn osa_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    // Three rows of the table: two back (for the swap), the previous, the current.
    let mut before: Vec<usize> = vec![0; b.len() + 1];
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    let mut current: Vec<usize> = vec![0; b.len() + 1];
    for (i, &ca) in a.iter().enumerate() {
        current[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let substitution = previous[j] + usize::from(ca != cb);
            let mut best = substitution.min(previous[j + 1] + 1).min(current[j] + 1);
            let swapped = i > 0 && j > 0 && a[i - 1] == cb && b[j - 1] == ca;
            if swapped {
                best = best.min(before[j - 1] + 1);
            }
            current[j + 1] = best;
        }
        std::mem::swap(&mut before, &mut previous);
        std::mem::swap(&mut previous, &mut current);
    }
    previous[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn the_osa_distance_counts_an_adjacent_swap_as_one_edit() {
        assert_eq!(osa_distance("", ""), 0);
        assert_eq!(osa_distance("lfin", "lfin"), 0);
        assert_eq!(osa_distance("lfin", "rfin"), 1);
        assert_eq!(osa_distance("lfin", "lfinx"), 1);
        assert_eq!(osa_distance("kitten", "sitting"), 3);
        assert_eq!(osa_distance("fz1", ""), 3);
        assert_eq!(osa_distance("", "fz1"), 3);
        // The swaps: one edit each, where Levenshtein counts two.
        assert_eq!(osa_distance("lfni", "lfin"), 1);
        assert_eq!(osa_distance("ab", "ba"), 1);
        assert_eq!(osa_distance("abcd", "badc"), 2);
        // OSA edits no substring twice: `ca` → `abc` is 3 (true Damerau–Levenshtein: 2).
        assert_eq!(osa_distance("ca", "abc"), 3);
        assert_eq!(osa_distance("é1", "1é"), 1);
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
        // A swap of two letters is one edit: within the limit of a four-letter name.
        assert_eq!(closest("LFNI", &l), vec!["LFIN"]);
        assert_eq!(closest("LIFN", &l), vec!["LFIN"]);
        assert_eq!(closest("NILF", &l), Vec::<&str>::new(), "too far");
        assert_eq!(closest("LFIM", &l), vec!["LFIN"]);
        assert_eq!(closest("lhee", &l), vec!["Anna:LHEE"]);
        assert_eq!(closest("Force.Fz1", &l), Vec::<&str>::new());
        assert_eq!(closest("Fz", &l), vec!["Fz1", "Fz2", "Fz3", "Fz4", "Fz5"]);
        assert_eq!(closest("Fz7", &l), vec!["Fz1", "Fz2", "Fz3", "Fz4", "Fz5"]);
        let twice = labels(&["RKNE", "LKNE", "RKNE", "LKNE"]);
        assert_eq!(closest("RKEN", &twice), vec!["RKNE"]);
        assert_eq!(closest("Zed:KNE", &twice), vec!["RKNE", "LKNE"]);
    }

    #[test]
    fn a_name_means_the_labels_of_the_first_rule_that_matches() {
        let l = labels(&[
            "LFIN",
            "lfin",
            "Anna:RFIN",
            "Ben:RFIN",
            "ERGO",
            "ERGO",
            "SEAT",
        ]);
        let none: [String; 0] = [];
        assert_eq!(matching(&l, "LFIN", &none), [0], "exact before case");
        assert_eq!(matching(&l, "Lfin", &none), [0, 1], "both, ignoring case");
        assert_eq!(matching(&l, "ERGO", &none), [4, 5], "a label held twice");
        assert_eq!(matching(&l, "rfin", &none), [2, 3], "two subjects");
        assert_eq!(matching(&l, "ben:rfin", &none), [3]);
        assert_eq!(matching(&l, "Cleo:RFIN", &none), Vec::<usize>::new());
        // A prefix on a bare label: only a subject the file knows.
        assert_eq!(matching(&l, "Zed:SEAT", &none), Vec::<usize>::new());
        assert_eq!(matching(&l, "Rower:SEAT", &labels(&["Rower"])), [6]);
        assert_eq!(matching(&l, "rower:SEAT", &labels(&["Rower:"])), [6]);
        assert_eq!(matching(&l, "X", &none), Vec::<usize>::new());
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

    #[test]
    fn an_ambiguous_name_lists_every_match_with_its_position() {
        let subjects = AmbiguousName {
            kind: NameKind::MovingMarker,
            name: "LFIN".into(),
            matches: vec![(0, "Anna:LFIN".into()), (3, "Ben:LFIN".into())],
        };
        assert!(subjects.subjects_differ());
        assert_eq!(
            subjects.to_string(),
            "moving marker \"LFIN\" is ambiguous: it matches Anna:LFIN (position 0), \
             Ben:LFIN (position 3); give the subject, e.g. \"Anna:LFIN\""
        );
        let twice = AmbiguousName {
            kind: NameKind::AnalogChannel,
            name: "Fz1".into(),
            matches: vec![(2, "Fz1".into()), (9, "Fz1".into())],
        };
        assert!(!twice.subjects_differ());
        assert_eq!(
            twice.to_string(),
            "analog channel \"Fz1\" is ambiguous: it matches Fz1 (position 2), Fz1 (position 9)"
        );
        assert_eq!(
            twice.message(Some("pick one by its occurrence")),
            "analog channel \"Fz1\" is ambiguous: it matches Fz1 (position 2), Fz1 (position \
             9); pick one by its occurrence"
        );
    }
}
