//! One module per subcommand; each takes its arguments and the two output streams, so tests can
//! run them in-process.

mod convert;
mod crop;
mod cut;
mod export;
mod info;
mod params;

use std::io::Write;

use crate::cli::{Cli, Command};
use crate::output::CliError;

/// Runs the command; returns the exit code for a command that ran (0 or 1).
pub fn run(cli: &Cli, out: &mut dyn Write, err: &mut dyn Write) -> Result<u8, CliError> {
    match &cli.command {
        Command::Info(a) => info::run(a, out, err),
        Command::Params(a) => params::run(a, out, err),
        Command::Export(a) => export::run(a, out, err),
        Command::Crop(a) => crop::run(a, out, err),
        Command::Cut(a) => cut::run(a, out, err),
        Command::Convert(a) => convert::run(a, out, err),
    }
}

/// Prints a file's warnings to stderr, prefixed with its path.
pub fn print_warnings(err: &mut dyn Write, path: &std::path::Path, file: &c3d::C3dFile<'_>) {
    for w in file.warnings() {
        crate::output::diag(err, format_args!("{}: warning: {w}", path.display()));
    }
}

/// Writes `bytes` to the output of `args`: an atomic file, or stdout for `-`.
pub fn write_output(
    args: &crate::cli::OutputArgs,
    input: &std::path::Path,
    out: &mut dyn Write,
    write: impl FnOnce(&mut dyn Write) -> Result<(), crate::output::CliError>,
) -> Result<(), crate::output::CliError> {
    let mut sink = crate::output::sink(out, Some(&args.output), args.force, &[input])?;
    write(sink.writer())?;
    sink.finish()
}
