//! The words of the reports people read (the text table of `c3dcut cut`, its CSV cells, the
//! plot's labels): numbers with enough significant digits, counts with their noun, a phase's
//! flags and events as one cell, the outlier rule, the names of axes and planes.
//!
//! Hidden from the docs: these serve the crate's own front ends (the CLI and the Python
//! package), not a cut; their wording may change in any release. A report for programs is the
//! [`CutReport`](crate::CutReport) itself (serialised, `c3dcut cut --json`).
//!
//! ```text
//! fmt(1496.938)  -> "1497"        fmt(0.791_23) -> "0.7912"
//! mean_sd(419.85, 0.1985) -> ("419.85", "0.1985")
//! count(1, "phase", "phases") -> "1 phase"
//! ```

use motion_phases::compare as cmp;
use motion_phases::PhaseFlag;

pub use crate::numbers::{count, decimals, fmt, mean_sd, noun, with_decimals, MIN_SIGNIFICANT};
use crate::report::PhaseRow;
pub use crate::spec::{axis_name, plane_name};

/// The columns of `c3dcut cut --summary` (one CSV row per phase of every file), in order:
/// the CLI writes them and the Python package's `summary_rows` gives them, from this one list.
pub const SUMMARY_COLUMNS: &[&str] = &[
    "file",
    "phase",
    "start_frame",
    "end_frame",
    "frames",
    "duration_s",
    "max",
    "min",
    "mean",
    "rate_per_min",
    "rms_from_mean",
    "outlier",
    "flags",
    "events",
];

/// The outlier rule in the words of the text report, from motion-phases' constants:
/// `median + 3 × 1.4826 × MAD, at least 5% of the mean curve's range`.
pub fn outlier_rule_words() -> String {
    format!(
        "median + {} × {} × MAD, at least {}% of the mean curve's range",
        cmp::OUTLIER_MADS,
        cmp::MAD_TO_SD,
        (cmp::OUTLIER_FLOOR * 100.0).round()
    )
}

/// A phase's flags as one text: each flag in words (see [`flag_words`]), separated by `; `
/// (the CSV reports' `flags` cell).
pub fn flags_cell(phase: &PhaseRow) -> String {
    flag_words(phase).join("; ")
}

/// Each flag of a phase in words: `gap 12 frames bridged`, `gap 40 frames not bridged`, `long
/// ×1.8` (its frames over the median of its neighbours'), `rest 5.0 s`.
pub fn flag_words(phase: &PhaseRow) -> Vec<String> {
    phase
        .flags
        .iter()
        .map(|f| match f {
            PhaseFlag::InterpolatedGap { frames } => {
                format!("gap {} bridged", count(*frames, "frame", "frames"))
            }
            PhaseFlag::LongGap { frames } => {
                format!("gap {} not bridged", count(*frames, "frame", "frames"))
            }
            PhaseFlag::Long { median_frames } => format!(
                "long ×{:.1}",
                phase.frames as f64 / (*median_frames).max(1) as f64
            ),
            PhaseFlag::Rest { seconds, .. } => format!("rest {seconds:.1} s"),
            // A flag newer than this table: its tag, in words.
            other => other.code().replace('_', " "),
        })
        .collect()
}

/// A phase's events as one text: `<name> at <frame> (<percent>%)` for each, in time order,
/// separated by `; ` (`Left Foot Off at 190 (61.2%)`); empty when there is none (the CSV
/// reports' `events` cell).
pub fn events_cell(phase: &PhaseRow) -> String {
    let events: Vec<String> = phase
        .events
        .iter()
        .map(|e| format!("{} at {} ({:.1}%)", e.name(), e.frame, e.percent))
        .collect();
    events.join("; ")
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_rule_in_words_is_the_constants() {
        assert_eq!(
            super::outlier_rule_words(),
            "median + 3 × 1.4826 × MAD, at least 5% of the mean curve's range"
        );
    }
}
