//! The subcommands: one module per subcommand; each takes its arguments and the two output
//! streams, so tests can run them in-process (through [`run`]).

mod convert;
mod crop;
mod cut;
mod export;
mod info;
mod params;

use std::io::Write;

use crate::cli::{Cli, Command};
use crate::output::CliError;
use crate::Progress;

/// Runs the command: its data goes to `out`, its warnings and notes to `err`. Returns the exit
/// code for a command that ran (0, or 1 when it found nothing), or the error that stopped it,
/// which the caller reports (as [`crate::run`] does). `progress` says whether a batch may draw
/// its progress bar on the process's stderr.
pub fn run(
    cli: &Cli,
    out: &mut dyn Write,
    err: &mut dyn Write,
    progress: Progress,
) -> Result<u8, CliError> {
    match &cli.command {
        Command::Info(a) => info::run(a, out, err),
        Command::Params(a) => params::run(a, out, err),
        Command::Export(a) => export::run(a, out, err),
        Command::Crop(a) => crop::run(a, out, err),
        Command::Cut(a) => cut::run(a, out, err, progress),
        Command::Convert(a) => convert::run(a, out, err),
    }
}

/// Prints a file's warnings to stderr, prefixed with its path.
pub(crate) fn print_warnings(err: &mut dyn Write, path: &std::path::Path, file: &c3d::C3dFile<'_>) {
    for w in file.warnings() {
        crate::output::diag(err, format_args!("{}: warning: {w}", path.display()));
    }
}

/// Writes `bytes` to the output of `args`: an atomic file, or stdout for `-`.
pub(crate) fn write_output(
    args: &crate::cli::OutputArgs,
    input: &std::path::Path,
    out: &mut dyn Write,
    write: impl FnOnce(&mut dyn Write) -> Result<(), crate::output::CliError>,
) -> Result<(), crate::output::CliError> {
    let mut sink = crate::output::sink(out, Some(&args.output), args.force, &[input])?;
    write(sink.writer())?;
    sink.finish()
}

/// The marker `name` names, as [`c3d::C3dFile::point_index`] finds it, except that a bare name
/// (no `Subject:` prefix) matching the labels of two or more subjects, and no label exactly,
/// is an error listing them: taking the first would silently pick one subject's marker.
/// `Ok(None)` when no label matches.
pub(crate) fn find_marker(
    file: &c3d::C3dFile<'_>,
    name: &str,
    path: &std::path::Path,
) -> Result<Option<usize>, CliError> {
    let labels = &file.point_info().labels;
    if !name.contains(':') && !labels.iter().any(|l| l.eq_ignore_ascii_case(name)) {
        let matching: Vec<&str> = labels
            .iter()
            .filter(|l| {
                l.rsplit_once(':')
                    .is_some_and(|(_, bare)| bare.eq_ignore_ascii_case(name))
            })
            .map(String::as_str)
            .collect();
        if matching.len() > 1 {
            return Err(CliError::msg(format!(
                "{}: marker {name:?} is ambiguous: it matches {}; give the subject, e.g. {:?}",
                path.display(),
                matching.join(", "),
                matching.first().copied().unwrap_or_default()
            )));
        }
    }
    Ok(file.point_index(name))
}

/// The message for a name that matches no label: `no {kind} "NAME"`, the closest labels (at
/// most five: those the name begins, or that begin it, then those within a few edits, ignoring
/// case and a `Subject:` prefix), how many there are, and how to list them all. A file's 311
/// labels would bury the one line that matters.
pub(crate) fn unknown_name(
    kind: &str,
    name: &str,
    labels: &[String],
    path: &std::path::Path,
) -> String {
    let (plural, listed) = if kind.ends_with("channel") {
        ("analog channels", "analog")
    } else {
        ("markers", "point")
    };
    let count = labels.len();
    let list = format!("`c3dcut info {}` lists the {listed} labels", path.display());
    if count == 0 {
        return format!("no {kind} {name:?}: the file has no {plural}");
    }
    let close = closest(name, labels);
    let close = if close.is_empty() {
        "none is close".to_string()
    } else {
        format!("closest: {}", close.join(", "))
    };
    format!("no {kind} {name:?}; {close} (of {count} {plural}; {list})")
}

/// Up to five labels close to `name`, the closest first: a prefix either way (distance 0),
/// else an edit distance of at most a third of the name's length (at least 1), on the
/// lowercased label and on its bare part after a `Subject:` prefix.
fn closest<'l>(name: &str, labels: &'l [String]) -> Vec<&'l str> {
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
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != cb));
            diagonal = above;
        }
    }
    row[b.len()]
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
    fn the_message_is_one_line_with_the_count_and_the_way_to_list_them() {
        let path = std::path::Path::new("walk.c3d");
        let l: Vec<String> = (0..311).map(|i| format!("Force.Fx{i}")).collect();
        let m = unknown_name("analog channel", "Force.Fz1", &l, path);
        assert_eq!(
            m,
            "no analog channel \"Force.Fz1\"; closest: Force.Fx1, Force.Fx0, Force.Fx2, \
             Force.Fx3, Force.Fx4 (of 311 analog channels; `c3dcut info walk.c3d` lists the \
             analog labels)"
        );
        assert_eq!(
            unknown_name("marker", "X", &[], path),
            "no marker \"X\": the file has no markers"
        );
    }
}
