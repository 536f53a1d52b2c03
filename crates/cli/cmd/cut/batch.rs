//! Batches: where each file's outputs go, and cutting the files in parallel with the results
//! kept in input order (the inputs are `c3d_cut::files::inputs`).

use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::cli::{CutArgs, PlotFormatArg};
use crate::output::CliError;
use crate::Progress;
use c3d_cut::plot::Format;

/// Where each file's plot goes, checked before any work: several inputs never write to the
/// same file.
pub struct Plan {
    plots: Vec<Option<PathBuf>>,
    format: Format,
}

impl Plan {
    /// The plan for `files`; `signal` says whether the cut has a signal to draw.
    pub fn new(args: &CutArgs, files: &[PathBuf], signal: bool) -> Result<Plan, CliError> {
        if !signal && (args.plot.is_some() || args.curves.is_some()) {
            return Err(CliError::msg(
                "--plot and --curves draw a signal: with --at-events, also give --marker (or an analog --signal)",
            ));
        }
        // The same file twice would write the same outputs from two threads at once.
        let mut canonical: HashMap<PathBuf, &Path> = HashMap::new();
        for file in files {
            if let Ok(resolved) = std::fs::canonicalize(file) {
                if let Some(other) = canonical.insert(resolved, file) {
                    return Err(CliError::msg(format!(
                        "{} is given twice (also as {})",
                        file.display(),
                        other.display()
                    )));
                }
            }
        }
        let stem = |p: &Path| c3d_cut::files::stem(p);
        // A folder: for several files, an existing folder, or a path ending in a separator.
        let plot_dir = args.plot.as_ref().filter(|p| {
            files.len() > 1
                || p.is_dir()
                || p.as_os_str()
                    .to_string_lossy()
                    .ends_with(std::path::is_separator)
        });
        let format = plot_format(args, plot_dir.is_some(), files.len())?;
        // Shared folders: the phase files of -o DIR, and the plots of --plot DIR.
        let shared: Vec<(&str, &Path, &str)> = [
            args.out_dir
                .as_deref()
                .filter(|_| !args.no_files)
                .map(|d| ("-o", d, "_phaseNN.c3d")),
            plot_dir.map(|d| ("--plot", d.as_path(), format.dot_extension())),
        ]
        .into_iter()
        .flatten()
        .collect();
        for (flag, dir, suffix) in shared {
            let mut seen: HashMap<String, &Path> = HashMap::new();
            for file in files {
                if let Some(other) = seen.insert(stem(file), file) {
                    return Err(CliError::msg(format!(
                        "{} and {} would both write {}/{}{suffix} ({flag}): cut them separately",
                        other.display(),
                        file.display(),
                        dir.display(),
                        stem(file)
                    )));
                }
            }
        }
        if let Some(d) = plot_dir {
            std::fs::create_dir_all(d)
                .map_err(|e| CliError::msg(format!("{}: {e}", d.display())))?;
        }
        let plots = files
            .iter()
            .map(|f| match (&args.plot, plot_dir) {
                (_, Some(d)) => Some(d.join(format!("{}{}", stem(f), format.dot_extension()))),
                (Some(p), None) => Some(p.clone()),
                (None, None) => None,
            })
            .collect();
        Ok(Plan { plots, format })
    }

    /// The plots' format.
    pub fn plot_format(&self) -> Format {
        self.format
    }

    /// Where file `k`'s plot goes, if anywhere.
    pub fn plot(&self, k: usize) -> Option<&Path> {
        self.plots.get(k).and_then(|p| p.as_deref())
    }
}

/// The format of the plots, checked before any work: a --plot file's extension (`.svg` or
/// `.png`) chooses it, and must; a folder's plots are `--plot-format` (default SVG).
fn plot_format(args: &CutArgs, folder: bool, files: usize) -> Result<Format, CliError> {
    let asked = args.plot_format.map(|f| match f {
        PlotFormatArg::Svg => Format::Svg,
        PlotFormatArg::Png => Format::Png,
    });
    let Some(plot) = args.plot.as_deref() else {
        return Ok(Format::Svg);
    };
    let named = Format::of_path(plot);
    if folder {
        if let (Some(_), false) = (named, plot.is_dir()) {
            return Err(CliError::msg(format!(
                "--plot {}: one plot file, but {files} files are cut: give a folder (--plot-format chooses SVG or PNG)",
                plot.display()
            )));
        }
        return Ok(asked.unwrap_or(Format::Svg));
    }
    match (named, asked) {
        (None, _) => Err(CliError::msg(format!(
            "--plot {}: the extension chooses the format: .svg or .png (a folder of plots ends in /)",
            plot.display()
        ))),
        (Some(n), Some(a)) if n != a => Err(CliError::msg(format!(
            "--plot {} is .{}, but --plot-format is {}",
            plot.display(),
            n.extension(),
            a.extension()
        ))),
        (Some(n), _) => Ok(n),
    }
}

/// Runs `job` for `0..n` on `jobs` threads (default: every core) and returns the results in
/// index order, so the output never depends on the scheduling. A progress bar is drawn on
/// stderr while several files are cut, only when the caller allows it (the binary does) and
/// stderr is a terminal.
///
/// The bar is drawn from the calling thread, which may hold the stderr lock (`main` does):
/// the workers only send it a tick per finished file.
pub fn map_in_order<T: Send>(
    n: usize,
    jobs: Option<u16>,
    progress: Progress,
    job: impl Fn(usize) -> T + Sync,
) -> Result<Vec<T>, CliError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.map_or(0, usize::from))
        .build()
        .map_err(|e| CliError::msg(format!("cannot start the worker threads: {e}")))?;
    let drawn = progress == Progress::OnTerminal && std::io::stderr().is_terminal();
    let bar = (n > 1 && drawn).then(|| {
        let bar = indicatif::ProgressBar::new(n as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "c3dcut: cutting {bar:30} {pos}/{len} files ({elapsed}, {eta} left)",
        ) {
            bar.set_style(style);
        }
        bar
    });
    let (tick, ticks) = std::sync::mpsc::channel::<()>();
    let job = &job;
    let results = std::thread::scope(|scope| {
        let workers = scope.spawn(move || {
            pool.install(|| {
                (0..n)
                    .into_par_iter()
                    .map(|k| {
                        let r = job(k);
                        // The receiver outlives the workers; a failed send only loses a tick.
                        let _ = tick.send(());
                        r
                    })
                    .collect::<Vec<T>>()
            })
        });
        // Ends when the workers are done and the sender is dropped with their closure.
        for () in ticks {
            if let Some(b) = &bar {
                b.inc(1);
            }
        }
        workers.join()
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    results.map_err(|panic| std::panic::resume_unwind(panic))
}
