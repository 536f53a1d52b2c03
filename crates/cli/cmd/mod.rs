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
    let labels = &file.points().labels;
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
