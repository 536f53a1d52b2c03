//! Why a cut, or the writing of its phase files, failed.

use std::path::PathBuf;

use crate::names::{AmbiguousName, UnknownName};
use crate::spec::SignalSpec;

/// Why [`cut`](crate::cut) or [`CutReport::write_phases`](crate::CutReport::write_phases)
/// failed. The messages name the options as the `c3dcut cut` command line spells them
/// (`--signal distance needs --reference`). Most are about the input file and leave it
/// unnamed, so that the caller can prefix its path; those about an output or a folder name it
/// ([`CutError::names_path`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CutError {
    /// The frames asked for (`--frames A..B`) could not be cropped out of the file.
    #[error("--frames {first}..{last}: {source}")]
    Window {
        /// The first frame asked for, numbered as in the file.
        first: i64,
        /// The last frame asked for.
        last: i64,
        /// Why not.
        #[source]
        source: c3d::WriteError,
    },
    /// Gait events need each foot's heel and toe and the pelvis, and one is missing (the
    /// message names it, the names tried, and the flag that names it by hand).
    #[error("{missing}")]
    NoFootMarkers {
        /// What is missing, with the flag to pass.
        missing: String,
    },
    /// `--from plates` on a file without a usable force plate.
    #[error("no force plates: {reason}")]
    NoPlates {
        /// Why, with the flag to pass.
        reason: String,
    },
    /// The frames cropped out of the file did not read back as a C3D file.
    #[error(transparent)]
    Read(#[from] c3d::ReadError),
    /// The options say neither what to segment nor which events to cut at:
    /// [`CutOptions::default()`](crate::CutOptions) alone is no cut.
    #[error(
        "nothing to cut: neither a signal nor events; use CutOptions::between(marker, \
         reference) or CutOptions::at_events(label) (--marker/--reference or --at-events)"
    )]
    NothingToCut,
    /// The file's point rate (frames per second) is zero, negative or not a number.
    #[error("the point rate {rate} Hz is not usable")]
    Rate {
        /// The rate the file gives.
        rate: f64,
    },
    /// The signal needs a marker that was not given (`what` is `--marker` or
    /// `--reference`).
    #[error("--signal {signal} needs {what}")]
    NeedsMarker {
        /// The signal asked for.
        signal: SignalSpec,
        /// The missing option: `--marker` or `--reference`.
        what: &'static str,
    },
    /// A name matches several labels: a bare name two subjects' labels share (`Anna:LFIN`,
    /// `Ben:LFIN`), or a label the file holds twice; the message lists them with their
    /// positions.
    #[error(transparent)]
    Ambiguous(AmbiguousName),
    /// An occurrence index past the labels a name matches
    /// ([`lookup::marker_occurrence`](crate::lookup::marker_occurrence)).
    #[error(
        "{} {:?} has no occurrence {occurrence} (from 0): it matches {}",
        matched.kind.as_str(),
        matched.name,
        occurrences(matched)
    )]
    NoOccurrence {
        /// The occurrence asked for, 0-based.
        occurrence: usize,
        /// The name and every label it matches, with their positions.
        matched: AmbiguousName,
    },
    /// No marker or analog channel has the name given.
    #[error(transparent)]
    UnknownName(#[from] UnknownName),
    /// The analog channel has no samples in the frames (ANALOG:RATE is 0).
    #[error("analog channel {channel:?} has no samples in the frames")]
    NoAnalogSamples {
        /// The channel as given.
        channel: String,
    },
    /// `--at-events "Left Foot Strike"` names the context `Left`, `--context` another.
    #[error("--at-events {label:?} names the context {named:?}, but --context is {given:?}")]
    ContextMismatch {
        /// The label as given.
        label: String,
        /// The context the label names.
        named: String,
        /// The context given apart.
        given: String,
    },
    /// The label's events have several contexts and none was chosen: mixing left and right
    /// steps would cut steps, not cycles.
    #[error("{}", several_contexts(label, contexts))]
    SeveralContexts {
        /// The label, as the file stores it.
        label: String,
        /// Each context (`""` for none) with its count of events, in order of first
        /// appearance.
        contexts: Vec<(String, usize)>,
    },
    /// The detector, the signal or the comparison refused the data.
    #[error(transparent)]
    Phases(#[from] motion_phases::Error),
    /// The folder for the phase files could not be created.
    #[error("{}: {source}", dir.display())]
    OutDir {
        /// The folder.
        dir: PathBuf,
        /// Why not.
        #[source]
        source: std::io::Error,
    },
    /// A phase file could not be cropped out of the input or written.
    #[error(transparent)]
    Write(#[from] c3d::WriteError),
    /// A folder of inputs could not be read.
    #[error("{}: {source}", dir.display())]
    Folder {
        /// The folder.
        dir: PathBuf,
        /// Why not.
        #[source]
        source: std::io::Error,
    },
    /// A folder of inputs holds no `.c3d` file.
    #[error("{}: no .c3d files in this folder", dir.display())]
    NoC3dFiles {
        /// The folder.
        dir: PathBuf,
    },
    /// An output exists and overwriting was not allowed.
    #[error("{}: already exists (use --force to overwrite)", path.display())]
    Exists {
        /// The output.
        path: PathBuf,
    },
    /// An output would replace the input file.
    #[error("{}: refusing to write over an input file", path.display())]
    OverInput {
        /// The output.
        path: PathBuf,
    },
    /// An output could not be created, written or renamed into place.
    #[error("{}: {source}", path.display())]
    Output {
        /// The output.
        path: PathBuf,
        /// Why not.
        #[source]
        source: std::io::Error,
    },
}

impl CutError {
    /// Whether the message names the path it is about: an output ([`CutError::Exists`],
    /// [`CutError::OverInput`], [`CutError::Output`]) or a folder of inputs
    /// ([`CutError::Folder`], [`CutError::NoC3dFiles`]); the others are about the input file
    /// and leave its name to the caller.
    pub fn names_path(&self) -> bool {
        matches!(
            self,
            CutError::Exists { .. }
                | CutError::OverInput { .. }
                | CutError::Output { .. }
                | CutError::Folder { .. }
                | CutError::NoC3dFiles { .. }
        )
    }
}

/// `the "Foot Strike" events have 2 contexts: Right ×2, Left ×2; choose one: --context Right,
/// or --at-events "Right Foot Strike"`.
fn several_contexts(label: &str, contexts: &[(String, usize)]) -> String {
    let list: Vec<String> = contexts
        .iter()
        .map(|(c, n)| {
            let name = if c.is_empty() { "(none)" } else { c };
            format!("{name} ×{n}")
        })
        .collect();
    let example = contexts
        .iter()
        .find(|(c, _)| !c.is_empty())
        .map_or_else(String::new, |(c, _)| {
            format!(": --context {c}, or --at-events \"{c} {label}\"")
        });
    format!(
        "the {label:?} events have {} contexts: {}; choose one{example}",
        contexts.len(),
        list.join(", ")
    )
}

/// `LFIN (position 0), LFIN (position 2)`, or `1 label, LFIN (position 0)`.
fn occurrences(matched: &AmbiguousName) -> String {
    let list: Vec<String> = matched
        .matches
        .iter()
        .map(|(at, label)| format!("{label} (position {at})"))
        .collect();
    let count = crate::numbers::count(list.len(), "label", "labels");
    format!("{count}: {}", list.join(", "))
}
