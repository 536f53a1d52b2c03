//! `c3dcut`: inspect, export, crop, convert and cut C3D motion-capture files.
//!
//! A thin wrapper: it parses the arguments and hands them to the `c3dcut` library, which runs
//! the command (see `crates/cli/lib.rs`).

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = match c3dcut::cli::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // clap prints help and version to stdout with exit 0, usage errors to stderr with 2.
            // `print` colours them on a terminal, which is why the binary parses them itself.
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut err = std::io::stderr().lock();
    let progress = c3dcut::Progress::OnTerminal;
    ExitCode::from(c3dcut::run(&cli, &mut out, &mut err, progress))
}
