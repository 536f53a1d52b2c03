//! The library behind the `c3dcut` command line.
//!
//! This is the CLI's own library, not a stable API: it exists so that the binary
//! (`crates/cli/main.rs`) is a thin wrapper and so that tests can run the commands in-process,
//! with their output streams in memory, instead of spawning the binary. Use the `c3d`,
//! `motion-phases` and `c3d-cut` (the cut job) crates from other programs; what this crate
//! exports may change in any release.
//!
//! A run is [`cli::Cli`] (the arguments, parsed by clap) handed to [`run`], which calls
//! [`cmd::run`] and turns its result into the process's exit code and diagnostics exactly as
//! the binary does. [`run_args`] parses too, for tests that start from an argument list.

#![warn(missing_docs)]

pub mod cli;
pub mod cmd;
mod output;

/// How reports write numbers: the cut library's formatter ([`c3d_cut::text`]), which its plot
/// uses too.
pub use c3d_cut::text as numbers;

use std::io::Write;

pub use output::CliError;

/// Whether a batch may draw its progress bar. The bar goes to the process's stderr, so only
/// the binary, whose `err` is that stderr, asks for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// No bar: `err` is not the process's stderr (a test's buffer, say).
    Hidden,
    /// A bar on stderr while several files are cut, when stderr is a terminal.
    OnTerminal,
}

/// Runs the command `cli` with its data going to `out` and its diagnostics to `err`, and
/// returns the exit code: 0 success, 1 the command ran but found nothing (`cut`: no phase),
/// 2 an error, which has been written to `err` as one `c3dcut:` line.
///
/// `out` is flushed before returning. A closed `out` (a reader of `| head` went away) is not
/// an error: the run stops and the code is 0.
pub fn run(cli: &cli::Cli, out: &mut dyn Write, err: &mut dyn Write, progress: Progress) -> u8 {
    let status = cmd::run(cli, out, err, progress).and_then(|code| {
        out.flush().map_err(CliError::io)?;
        Ok(code)
    });
    match status {
        Ok(code) => code,
        Err(e) if e.is_broken_pipe() => 0,
        Err(e) => {
            output::diag(err, e);
            2
        }
    }
}

/// Parses `args` (the program name first, as in [`std::env::args_os`]) as the binary does and
/// runs them with [`run`], without a progress bar. Help and `--version` go to `out` with code
/// 0; a usage error goes to `err` with code 2. The messages are clap's, rendered without colour
/// (the binary colours them when they go to a terminal).
pub fn run_args<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    use clap::Parser;
    match cli::Cli::try_parse_from(args) {
        Ok(cli) => run(&cli, out, err, Progress::Hidden),
        Err(e) => {
            let (stream, code): (&mut dyn Write, u8) =
                if e.use_stderr() { (err, 2) } else { (out, 0) };
            // Best effort, as clap's own `print`: there is no stream left to report it on.
            let _ = write!(stream, "{}", e.render());
            let _ = stream.flush();
            code
        }
    }
}
