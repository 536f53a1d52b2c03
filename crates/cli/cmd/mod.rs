//! The subcommands: one module per subcommand; each takes its arguments and the two output
//! streams, so tests can run them in-process (through [`run`]).

mod convert;
mod crop;
mod cut;
mod events;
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
        Command::Events(a) => events::run(a, out, err),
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

/// The message for a name that matches no label ([`c3d_cut::lookup::UnknownName`]), with how
/// to list the labels: `` `c3dcut info FILE` lists the point labels``.
pub(crate) fn unknown_name(u: &c3d_cut::lookup::UnknownName, path: &std::path::Path) -> String {
    let listed = if u.kind.is_analog() {
        "analog"
    } else {
        "point"
    };
    let hint = format!("`c3dcut info {}` lists the {listed} labels", path.display());
    u.message(Some(&hint))
}

/// A cut's error as the CLI reports it: prefixed with the input's path, unless it names its
/// output or a folder; an unknown name says how to list the labels.
pub(crate) fn cut_error(e: c3d_cut::CutError, path: &std::path::Path) -> CliError {
    match &e {
        c3d_cut::CutError::UnknownName(u) => {
            CliError::msg(format!("{}: {}", path.display(), unknown_name(u, path)))
        }
        c3d_cut::CutError::NothingToCut => CliError::msg(format!(
            "{}: nothing to cut: give --marker (and --reference), or --at-events",
            path.display()
        )),
        e if e.names_path() => CliError::msg(e.to_string()),
        e => CliError::msg(format!("{}: {e}", path.display())),
    }
}

#[cfg(test)]
mod tests {
    use c3d_cut::lookup::{NameKind, UnknownName};

    #[test]
    fn an_unknown_name_says_how_to_list_the_labels() {
        let path = std::path::Path::new("walk.c3d");
        let l: Vec<String> = ["LFIN", "RFIN"].map(String::from).to_vec();
        assert_eq!(
            super::unknown_name(&UnknownName::new(NameKind::Marker, "LFIM", &l), path),
            "no marker \"LFIM\"; closest: LFIN (of 2 markers; `c3dcut info walk.c3d` lists \
             the point labels)"
        );
        assert_eq!(
            super::unknown_name(&UnknownName::new(NameKind::AnalogChannel, "Fz", &[]), path),
            "no analog channel \"Fz\": the file has no analog channels"
        );
    }
}
