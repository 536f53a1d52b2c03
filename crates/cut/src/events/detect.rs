//! Gait events (`Foot Strike`, `Foot Off`, contexts `Left` and `Right`) detected from the
//! force plates and from the foot markers, for files whose lab marked none.
//!
//! - **Plates** ([`Source::Plates`]): each contact is where the plate's |F| (baseline
//!   removed) rises through the threshold and falls back, timed at the analog rate; the side
//!   is the foot over the centre of pressure early in the contact. A contact with both feet
//!   on the plate, or a foot only partly on it, gives no plate event (the markers give it).
//! - **Markers** ([`Source::Markers`]): each foot's speed over the ground (the belt on a
//!   treadmill) against a threshold scaled by the walking speed, stride by stride, with the
//!   thresholds of the gait (walking or running) the duty factor shows; see the README's
//!   "Gait events" section for the method, its sources and its accuracy against the plates.
//! - **Auto** ([`Source::Auto`], the default): the plates' contacts from the plates, the rest
//!   from the markers.
//!
//! ```no_run
//! use c3d_cut::events::detect::{gait, GaitOptions};
//!
//! let data = c3d::FileData::open("walk.c3d")?;
//! let file = data.parse()?;
//! let found = gait(&file, &GaitOptions::default())?;
//! for e in &found.events {
//!     println!("{:.3} s  frame {}  {} {}", e.time_s, e.frame, e.context, e.label);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod ends;
mod feet;
mod found;
mod markers;
mod options;
mod plates;
mod roles;
mod signal;
#[cfg(test)]
mod tests;

use serde::Serialize;

use crate::error::CutError;
use crate::report::CutWarning;

use found::Found;

pub use options::{GaitOptions, Source};
pub use roles::{HEEL_NAMES, PELVIS_NAMES, PELVIS_PAIRS, TOE_NAMES};

/// Which detector found an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Detector {
    /// A force plate's threshold crossing.
    Plate,
    /// The foot markers.
    Markers,
    /// A cut's boundaries (the any-movement mode).
    Signal,
}

/// One detected event.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DetectedEvent {
    /// `Foot Strike` or `Foot Off` (or the user's label in the any-movement mode).
    pub label: String,
    /// `Left`, `Right`, `General`, or empty when the side is unknown.
    pub context: String,
    /// Seconds on the file's clock ([`c3d::Clock`]); may fall between frames.
    pub time_s: f64,
    /// The nearest frame on that clock, numbered as `info` numbers events.
    pub frame: i64,
    /// Who found it.
    pub detector: Detector,
    /// The plate's number (1-based, as in FORCE_PLATFORM) for a plate event.
    pub plate: Option<usize>,
}

/// The events found, in time order, and what the detection had to say.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Detection {
    /// The events, in time order.
    pub events: Vec<DetectedEvent>,
    /// `plate-both-feet`, `plate-partial-foot`, `no-side`, …
    pub warnings: Vec<CutWarning>,
}

/// The label of a foot strike.
pub const FOOT_STRIKE: &str = "Foot Strike";
/// The label of a foot off.
pub const FOOT_OFF: &str = "Foot Off";

/// A marker event this close (seconds) to a plate event of the same side and label is the
/// same event: the plate's is kept.
const SAME_EVENT_S: f64 = 0.060;

/// Detects the gait events of `file`: see the [module](self) docs.
///
/// # Errors
/// [`CutError::NoFootMarkers`] when the markers are needed (`Source::Markers`, or `Auto` on
/// a file without usable plates) and a heel, toe or pelvis marker is missing;
/// [`CutError::NoPlates`] under `Source::Plates` when the file has no usable plate; and
/// [`CutError::Window`] when `frames` holds none of the file's frames.
pub fn gait(file: &c3d::C3dFile<'_>, options: &GaitOptions) -> Result<Detection, CutError> {
    let window = feet::Window::new(file, options.frames.as_ref())?;
    let plates = || -> (Result<plates::Contacts, String>, Vec<CutWarning>) {
        let mut warnings = Vec::new();
        let contacts = match options.source {
            Source::Markers => Err(String::new()),
            _ => plates::contacts(file, options, &mut warnings),
        };
        (contacts, warnings)
    };
    let markers = || {
        let feet = feet::Feet::load(file, options, &window);
        let stance = feet.as_ref().ok().map(markers::detect);
        (feet, stance)
    };
    // The plates and the markers are independent until their events merge: on two cores,
    // each gets one.
    let ((contacts, mut warnings), (feet, stance)) = if threaded() {
        std::thread::scope(|scope| {
            let from_plates = scope.spawn(plates);
            let from_markers = markers();
            let from_plates = from_plates
                .join()
                .unwrap_or_else(|e| std::panic::resume_unwind(e));
            (from_plates, from_markers)
        })
    } else {
        (plates(), markers())
    };
    if let (Source::Plates, Err(reason)) = (options.source, &contacts) {
        return Err(CutError::NoPlates {
            reason: plates::why_none(reason),
        });
    }
    let contacts = contacts.ok();
    let feet = match feet {
        Ok(f) => Some(f),
        // Markers named by hand must exist; found ones are only needed without plates.
        Err(e) if contacts.is_none() || named_by_hand(options) => return Err(e),
        Err(_) => None,
    };
    let mut found = Vec::new();
    if let Some(contacts) = &contacts {
        found = plates::judge(contacts, feet.as_ref(), stance.as_ref(), &mut warnings);
    }
    if options.source != Source::Plates {
        if let Some(stance) = &stance {
            let kept = merge_markers(&stance.events, &found);
            found.extend(kept);
            warnings.extend(stance.warnings.iter().cloned());
        }
    }
    Ok(Detection {
        events: finish(file, found),
        warnings,
    })
}

/// Whether to detect from the plates and the markers at once: unless `$C3DCUT_THREADS` is 1
/// (for callers that run a pool of their own), as for the force plates' own threads.
fn threaded() -> bool {
    std::env::var("C3DCUT_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .is_none_or(|n| n > 1)
}

/// Whether the user named any marker (`--heel`, `--toe`, `--pelvis`).
fn named_by_hand(options: &GaitOptions) -> bool {
    options.heel.is_some() || options.toe.is_some() || options.pelvis.is_some()
}

/// The marker events that no plate event stands for: those within [`SAME_EVENT_S`] of a plate
/// event of the same side and label are dropped.
fn merge_markers(markers: &[Found], plate: &[Found]) -> Vec<Found> {
    let mut plate: Vec<&Found> = plate.iter().collect();
    plate.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    markers
        .iter()
        .filter(|m| {
            let from = plate.partition_point(|p| p.time_s < m.time_s - SAME_EVENT_S);
            !plate[from..]
                .iter()
                .take_while(|p| p.time_s <= m.time_s + SAME_EVENT_S)
                .any(|p| p.strike == m.strike && p.side == m.side)
        })
        .copied()
        .collect()
}

/// The events in time order, each with its label, context and nearest frame.
fn finish(file: &c3d::C3dFile<'_>, mut found: Vec<Found>) -> Vec<DetectedEvent> {
    found.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    let clock = file.clock();
    found
        .into_iter()
        .map(|f| DetectedEvent {
            label: if f.strike { FOOT_STRIKE } else { FOOT_OFF }.to_string(),
            context: match f.side {
                Some(0) => "Left",
                Some(_) => "Right",
                None => "",
            }
            .to_string(),
            time_s: f.time_s,
            frame: clock.frame(f.time_s),
            detector: if f.plate.is_some() {
                Detector::Plate
            } else {
                Detector::Markers
            },
            plate: f.plate,
        })
        .collect()
}
