//! One module per subcommand; each takes its arguments and the two output streams, so tests can
//! run them in-process.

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
    }
}

/// Prints a file's warnings to stderr, prefixed with its path.
pub fn print_warnings(err: &mut dyn Write, path: &std::path::Path, file: &c3d::C3dFile<'_>) {
    for w in file.warnings() {
        crate::output::diag(err, format_args!("{}: warning: {w}", path.display()));
    }
}
