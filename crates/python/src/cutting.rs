//! `c3dcut.cut`: the cut job of the `c3d-cut` crate, returning the report `c3dcut cut --json`
//! prints.

use std::path::{Path, PathBuf};

use pyo3::prelude::*;

use c3d_cut::{CutError, CutOptions, FrameWindow, PhaseFileOptions, SignalSpec};
use motion_phases::{Boundary, Config, Method, RobustOptions};

use crate::error::{bad_option, cut_error};
use crate::parsed::Parsed;
use crate::select::{FrameArg, Frames};
use crate::warn;

/// The robust method's tuning, as `cut`'s keyword arguments give it.
pub struct Robust {
    pub lowpass: Option<f64>,
    pub min_phase: Option<f64>,
    pub hysteresis: Option<f64>,
    pub max_gap: Option<f64>,
}

/// Everything a `cut` call asks for, checked as the CLI checks its arguments.
pub struct CutCall {
    pub marker: Option<String>,
    pub reference: Option<String>,
    pub signal: String,
    pub method: String,
    pub boundary: String,
    pub at_events: Option<String>,
    pub context: Option<String>,
    pub frames: FrameArg,
    pub robust: Robust,
}

impl CutCall {
    /// The library's options, or the CLI's complaint about the arguments.
    pub fn options(&self) -> PyResult<CutOptions> {
        let boundary = match self.boundary.as_str() {
            "min" => Boundary::Min,
            "max" => Boundary::Max,
            other => {
                return Err(bad_option(format!(
                    "invalid value '{other}' for 'boundary' [possible values: min, max]"
                )))
            }
        };
        let signal: SignalSpec = self.signal.parse().map_err(|e| {
            bad_option(format!("invalid value '{}' for 'signal': {e}", self.signal))
        })?;
        let r = &self.robust;
        let tuned = [
            ("lowpass", r.lowpass.is_some()),
            ("min_phase", r.min_phase.is_some()),
            ("hysteresis", r.hysteresis.is_some()),
            ("max_gap", r.max_gap.is_some()),
        ];
        let first_tuned = tuned.iter().find(|(_, set)| *set).map(|(name, _)| *name);
        if self.at_events.is_some() {
            if let Some(name) = first_tuned.or((self.method != "robust").then_some("method")) {
                return Err(bad_option(format!(
                    "the argument 'at_events' cannot be used with '{name}'"
                )));
            }
        } else if self.context.is_some() {
            return Err(bad_option(
                "the argument 'context' needs 'at_events' (the events to cut at)",
            ));
        }
        let method = match self.method.as_str() {
            // The paper's method has no options to put them in: refuse them by name.
            "paper" => match first_tuned {
                Some(name) => {
                    return Err(bad_option(format!(
                        "{name} tunes the robust method; the paper's method has no options"
                    )))
                }
                None => Method::Paper,
            },
            "robust" => {
                let defaults = RobustOptions::default();
                Method::Robust(RobustOptions {
                    lowpass_hz: r.lowpass.or(defaults.lowpass_hz),
                    min_phase_s: r.min_phase.or(defaults.min_phase_s),
                    hysteresis: r.hysteresis.unwrap_or(defaults.hysteresis),
                    max_gap_s: r.max_gap.unwrap_or(defaults.max_gap_s),
                    ..defaults
                })
            }
            other => {
                return Err(bad_option(format!(
                    "invalid value '{other}' for 'method' [possible values: paper, robust]"
                )))
            }
        };
        let frames = self
            .frames
            .map(|Frames(first, last)| FrameWindow { first, last });
        Ok(CutOptions {
            signal,
            marker: self.marker.clone(),
            reference: self.reference.clone(),
            at_events: self.at_events.clone(),
            context: self.context.clone(),
            frames,
            config: Config { method, boundary },
        })
    }
}

/// Where the phase files go and how.
pub struct Output {
    pub dir: PathBuf,
    pub force: bool,
    pub skip_flagged: bool,
}

/// Cuts the file at `path` and returns its report as JSON text (the CLI's `--json`), with
/// the phase files written when `output` says where; the file's warnings are emitted first.
pub fn run(
    py: Python<'_>,
    path: &Path,
    call: &CutCall,
    output: Option<Output>,
) -> PyResult<String> {
    let options = call.options()?;
    let populate = options.wants_signal() || output.is_some();
    let parsed = py
        .detach(|| Parsed::open(path, populate))
        .map_err(|e| crate::error::open_error(py, e))?;
    warn::emit(py, path, parsed.file().warnings())?;
    let json = py.detach(|| -> Result<Result<String, serde_json::Error>, CutError> {
        let file = parsed.file();
        let mut report = c3d_cut::cut(file, &options)?;
        report.file = path.display().to_string();
        if let Some(out) = output {
            let how = PhaseFileOptions {
                stem: c3d_cut::files::stem(path),
                force: out.force,
                skip_flagged: out.skip_flagged,
                input: Some(path.to_path_buf()),
            };
            report.write_phases(file, &out.dir, &how)?;
        }
        Ok(serde_json::to_string(&report))
    });
    json.map_err(|e| cut_error(py, e, path))?
        .map_err(|e| bad_option(format!("{}: the report as JSON: {e}", path.display())))
}
