//! `c3dcut`: inspect, export, crop, convert and cut C3D motion-capture files.

mod cli;
mod cmd;
mod output;
mod plot;

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = match cli::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // clap prints help and version to stdout with exit 0, usage errors to stderr with 2.
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut err = std::io::stderr().lock();
    let status = cmd::run(&cli, &mut out, &mut err).and_then(|code| {
        out.flush().map_err(output::CliError::io)?;
        Ok(code)
    });
    match status {
        Ok(code) => ExitCode::from(code),
        Err(e) if e.is_broken_pipe() => ExitCode::SUCCESS,
        Err(e) => {
            output::diag(&mut err, e);
            ExitCode::from(2)
        }
    }
}
