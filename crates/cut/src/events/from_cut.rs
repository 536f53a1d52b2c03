//! Any movement's events (`c3dcut events -m LFIN -r ERGO --label Catch --finish Finish`): a
//! cut's boundaries, and each phase's opposite extreme, as events of context `General`, so
//! that `cut --at-events Catch --context General` on the written file gives the same phases.

use super::detect::{DetectedEvent, Detection, Detector};
use crate::report::CutReport;

/// The context of the events [`from_cut`] makes.
pub const GENERAL: &str = "General";

/// The events of a cut: one `label` event at each boundary and, with `finish`, one `finish`
/// event at each phase's opposite extreme (the finish between two catches), in time order,
/// with the report's warnings. `file` gives the clock the times are on.
///
/// A boundary's time is its sample's (an analog signal's boundary may fall between frames)
/// unless its nearest frame is not the frame the cut put it in; then it is that frame's time,
/// so that the written events cut the same frames.
///
/// ```no_run
/// let data = c3d::FileData::open("row.c3d")?;
/// let file = data.parse()?;
/// let options = c3d_cut::CutOptions::between("LFIN", "ERGO");
/// let report = c3d_cut::cut(&file, &options)?;
/// let detection = c3d_cut::events::from_cut(&file, &report, "Catch", Some("Finish"));
/// assert_eq!(detection.events[0].context, "General");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn from_cut(
    file: &c3d::C3dFile<'_>,
    report: &CutReport,
    label: &str,
    finish: Option<&str>,
) -> Detection {
    let clock = file.clock();
    let event = |label: &str, time_s: f64, frame: i64| DetectedEvent {
        label: label.to_string(),
        context: GENERAL.to_string(),
        time_s,
        frame,
        detector: Detector::Signal,
        plate: None,
    };
    let mut events: Vec<DetectedEvent> = report
        .boundaries
        .iter()
        .map(|b| {
            let time = if clock.frame(b.time_s) == b.frame {
                b.time_s
            } else {
                clock.time(b.frame)
            };
            event(label, time, b.frame)
        })
        .collect();
    if let Some(finish) = finish {
        let finishes = report.phases.iter().filter_map(|p| p.finish_frame);
        events.extend(finishes.map(|f| event(finish, clock.time(f), f)));
    }
    events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    Detection {
        events,
        warnings: report.warnings.clone(),
    }
}
