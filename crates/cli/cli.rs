//! The command line, as clap types. Doc comments are the help text.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

const AFTER_HELP: &str = "\
Examples:
  c3dcut info trial.c3d                     summary of a file
  c3dcut info session/*.c3d --json          one JSON document for a folder
  c3dcut params trial.c3d --group POINT     the POINT group's parameters
  c3dcut export trial.c3d --markers LFIN,RFIN -o hands.csv
  c3dcut export trial.c3d --analog --json   analog channels as JSON Lines

Exit status: 0 success, 2 error (a bad file, a missing marker, a usage error).
Diagnostics go to stderr prefixed 'c3dcut:'; data goes to stdout or the -o file.";

/// Fast, correct tools for C3D motion-capture files.
///
/// Reads every processor type (Intel, DEC, MIPS) in int16 and float32 storage, with vendor
/// quirks reported as warnings instead of failures.
#[derive(Debug, Parser)]
#[command(name = "c3dcut", version, after_help = AFTER_HELP, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Summarise one or more C3D files: encoding, frames, rates, labels, events, warnings.
    #[command(
        after_help = "Examples:\n  c3dcut info trial.c3d\n  c3dcut info *.c3d --json > summary.json"
    )]
    Info(InfoArgs),
    /// Print the parameter section as the file holds it.
    #[command(
        after_help = "Examples:\n  c3dcut params trial.c3d\n  c3dcut params trial.c3d --group ANALOG --json"
    )]
    Params(ParamsArgs),
    /// Export 3-D points (default) or analog channels as CSV or JSON Lines.
    #[command(
        after_help = "Examples:\n  c3dcut export trial.c3d > points.csv\n  c3dcut export trial.c3d --markers LFIN,RFIN --residuals -o hands.csv\n  c3dcut export trial.c3d --analog --json | head"
    )]
    Export(ExportArgs),
}

/// Output format shared by the reporting commands.
#[derive(Debug, Args, Clone, Copy)]
pub struct FormatArgs {
    /// Print JSON instead of text.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print CSV instead of text.
    #[arg(long)]
    pub csv: bool,
}

#[derive(Debug, Args)]
pub struct InfoArgs {
    /// C3D files to describe.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Print JSON: one object for one file, an array for several.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct ParamsArgs {
    /// The C3D file.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Only this group (case ignored).
    #[arg(long, short = 'g', value_name = "G")]
    pub group: Option<String>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The C3D file.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Only these markers, comma-separated (case and a `Subject:` prefix are forgiven).
    #[arg(long, short = 'm', value_delimiter = ',', value_name = "A,B")]
    pub markers: Vec<String>,
    /// Add each marker's residual and camera mask columns.
    #[arg(long, conflicts_with = "analog")]
    pub residuals: bool,
    /// Export the analog channels instead of the points.
    #[arg(long)]
    pub analog: bool,
    #[command(flatten)]
    pub format: FormatArgs,
    /// Write to this file instead of stdout (`-` is stdout).
    #[arg(long, short = 'o', value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Overwrite OUT if it exists.
    #[arg(long)]
    pub force: bool,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn verify_cli() {
        Cli::command().debug_assert();
    }
}
