//! What a segmentation returns: phases, boundaries with reasons, warnings
//! and every parameter used, all serializable for a CLI's JSON.

use std::fmt;

use crate::config::{Boundary, MethodKind, RobustOptions};

/// The outcome of [`detect`](crate::detect).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Segmentation {
    /// The method that ran.
    pub method: MethodKind,
    /// Whether phases are cut at minima or maxima.
    pub boundary: Boundary,
    /// Paper: `(max + min) / 2` of the valid samples. Robust: the same formula
    /// over the robust (percentile) extremes; the threshold actually used
    /// follows the signal locally, see [`Segmentation::threshold`].
    pub midline: f64,
    /// Robust method only: a summary of the local threshold.
    pub threshold: Option<LocalThreshold>,
    /// Number of samples in the input.
    pub samples: usize,
    /// Number of valid (finite) samples in the input.
    pub valid_samples: usize,
    /// The phases, sorted; neighbours share their boundary sample.
    pub phases: Vec<Phase>,
    /// The accepted boundaries, sorted, each with the reason it was accepted.
    pub boundaries: Vec<BoundaryInfo>,
    /// Candidate boundaries that were rejected, with the reason.
    pub rejected: Vec<BoundaryInfo>,
    /// Everything a user should look at before trusting the phases.
    pub warnings: Vec<Warning>,
    /// Every parameter used, including derived ones (period, window, ...).
    pub params: Params,
}

/// How the robust method's local threshold came out, so a user can see what
/// was compared against.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LocalThreshold {
    /// Robust low extreme (percentile `p`) of the whole signal.
    pub global_low: f64,
    /// Robust high extreme (percentile `100 - p`) of the whole signal.
    pub global_high: f64,
    /// Smallest local midline.
    pub midline_min: f64,
    /// Largest local midline.
    pub midline_max: f64,
    /// Smallest hysteresis half-band.
    pub band_min: f64,
    /// Largest hysteresis half-band.
    pub band_max: f64,
    /// Number of threshold windows.
    pub windows: usize,
    /// Seed windows judged to be rests, which borrowed their neighbours' threshold.
    pub rest_windows: usize,
    /// Neighbouring-cycle segments of the final threshold (0 when too few
    /// cycles were found and the seed threshold stayed in force).
    pub cycles: usize,
}

/// What the robust detector used for one phase, where it varies along the
/// signal, so a user can see why a boundary is where it is.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PhaseLocal {
    /// The local midline in force at the phase's opposite extreme (the
    /// finish): the mean of the neighbouring cycles' extremes.
    pub midline: f64,
    /// The hysteresis half-band there: the signal had to pass
    /// `midline - band` and come back past `midline + band` (for maxima the
    /// other way round).
    pub band: f64,
    /// The local period at the phase's start boundary, in seconds: the
    /// median of the neighbouring cycles' durations.
    pub period_s: f64,
    /// The minimum phase duration applied between this phase's boundaries,
    /// in seconds.
    pub min_phase_s: f64,
}

/// One phase: the inclusive sample range `start..=end` between two
/// consecutive boundaries, with the paper's statistics and more.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Phase {
    /// Phase number, 1-based as in the paper's table.
    pub phase: usize,
    /// First sample (0-based index), a boundary.
    pub start: usize,
    /// Last sample (0-based index, inclusive), the next boundary.
    pub end: usize,
    /// Inclusive length `end - start + 1`, as the paper counts it.
    pub frames: usize,
    /// `(end - start) / rate`: the true period, one frame less than `frames`.
    pub duration_s: f64,
    /// Maximum of the valid samples in `start..=end`.
    pub max: f64,
    /// Minimum of the valid samples in `start..=end`.
    pub min: f64,
    /// Arithmetic mean of the valid samples in `start..=end`.
    pub mean: f64,
    /// `max - min` (e.g. handle travel in rowing).
    pub range: f64,
    /// Sample of the extreme opposite the boundary (the maximum when cutting
    /// at minima): in rowing the finish between two catches.
    pub opposite: usize,
    /// Time from `start` to `opposite` (rowing: the drive).
    pub drive_s: f64,
    /// Time from `opposite` to `end` (rowing: the recovery).
    pub recovery_s: f64,
    /// `drive_s / recovery_s`, `None` when the recovery takes no time.
    pub drive_recovery_ratio: Option<f64>,
    /// Phases per minute at this phase's duration (rowing: stroke rate).
    pub rate_per_min: Option<f64>,
    /// Valid samples in `start..=end`; the statistics use only these.
    pub valid_frames: usize,
    /// Invalid samples in `start..=end`.
    pub invalid_frames: usize,
    /// Longest run of invalid samples in `start..=end`.
    pub longest_gap_frames: usize,
    /// What to double-check about this phase.
    pub flags: Vec<PhaseFlag>,
    /// Robust method only: the local threshold and period it used here.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub local: Option<PhaseLocal>,
}

/// Something unusual about one phase.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "snake_case"))]
#[non_exhaustive]
pub enum PhaseFlag {
    /// The phase holds a gap longer than the interpolation limit, so a
    /// boundary may be hidden in it.
    LongGap {
        /// Length of the longest gap, in samples.
        frames: usize,
    },
    /// The phase holds short gaps that were interpolated for detection.
    InterpolatedGap {
        /// Number of interpolated samples.
        frames: usize,
    },
    /// The phase is much longer than its neighbours (a rest, or a lost
    /// boundary).
    Long {
        /// The larger of the median lengths of up to three phases before it
        /// and of up to three after it, in samples.
        median_frames: usize,
    },
    /// The phase spans a rest: the signal held still (at the finish or the
    /// catch) for at least `rest_min_s`.
    Rest {
        /// First sample held at the rest's level inside this phase (0-based
        /// index): where the approach onto the rest meets that level, or the
        /// phase's start.
        start: usize,
        /// Length of the held part inside this phase, in samples (the slow
        /// ends of the approach and the departure are not in it).
        frames: usize,
        /// The same, in seconds.
        seconds: f64,
    },
}

impl PhaseFlag {
    /// The flag's stable tag in snake case, e.g. `"long_gap"`: the `kind` its
    /// JSON carries (with the `serde` feature). A tag never changes once
    /// published.
    pub fn code(&self) -> &'static str {
        match self {
            PhaseFlag::LongGap { .. } => "long_gap",
            PhaseFlag::InterpolatedGap { .. } => "interpolated_gap",
            PhaseFlag::Long { .. } => "long",
            PhaseFlag::Rest { .. } => "rest",
        }
    }
}

/// A boundary sample and why it was accepted or rejected.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BoundaryInfo {
    /// The sample (0-based index).
    pub index: usize,
    /// The signal's value there.
    pub value: f64,
    /// The threshold the run was compared with (paper: the midline; robust:
    /// the local midline at this sample).
    pub threshold: f64,
    /// The boundary sits next to an invalid sample, so the true extreme may
    /// have been hidden in the gap.
    pub near_gap: bool,
    /// Why it was accepted or rejected.
    pub reason: Reason,
}

/// Why a candidate boundary was accepted or rejected.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Reason {
    /// Accepted (paper): the extreme (first frame of a flat one) of a run
    /// beyond the midline with a crossing on both sides.
    RunExtreme {
        /// First sample of the run.
        run_start: usize,
        /// Last sample of the run.
        run_end: usize,
    },
    /// Accepted (robust): the extreme of an excursion that passed the far
    /// hysteresis threshold and came back past the near one.
    Excursion {
        /// First sample past the entry threshold.
        run_start: usize,
        /// Last sample before the exit threshold.
        run_end: usize,
        /// How the extreme was located inside the excursion.
        located: Located,
    },
    /// Accepted (robust): the extreme of a run that touches the start or end
    /// of the valid data (or a gap too long to bridge), so it has no
    /// crossing on that side, but is clear there: it is not the first or
    /// last valid sample, and the signal turns back from it towards the
    /// open side by `2 * noise_band` local noise SDs and 1 % of the local
    /// range (a run open on both sides also rises by the band's full width
    /// on one of them).
    EdgeExtreme {
        /// First sample of the run.
        run_start: usize,
        /// Last sample of the run.
        run_end: usize,
        /// How the extreme was located inside the run.
        located: Located,
        /// How far the signal rises from the extreme towards the open side
        /// (the smaller rise when both sides are open), in the signal's units.
        rise: f64,
        /// The rise needed towards an open side.
        needed: f64,
    },
    /// Rejected: the run touches the start or end of the signal, so it has
    /// no crossing on that side. The paper drops every such run; the robust
    /// method drops it when its extreme is not clear there (see
    /// [`Reason::EdgeExtreme`]): the extreme is the first or last valid
    /// sample, or the signal does not turn back from it clearly towards
    /// that edge (a slope still running into the edge).
    EdgeRun {
        /// First sample of the run.
        run_start: usize,
        /// Last sample of the run.
        run_end: usize,
    },
    /// Rejected: closer than the minimum phase duration to a more extreme
    /// boundary, which was kept.
    TooClose {
        /// The boundary kept instead.
        kept: usize,
        /// The minimum phase duration, in samples.
        min_frames: usize,
    },
    /// Rejected: the excursion runs into a gap too long to bridge and its
    /// extreme is not clear there (it lies next to the gap, or the signal
    /// does not turn back from it clearly towards the gap),
    /// so the true extreme may be hidden in the gap; the phase holding the
    /// gap is flagged instead.
    HiddenInGap {
        /// First sample of the run.
        run_start: usize,
        /// Last sample of the run.
        run_end: usize,
    },
    /// Rejected: every sample of the excursion is invalid.
    AllInvalid {
        /// First sample of the run.
        run_start: usize,
        /// Last sample of the run.
        run_end: usize,
    },
}

/// How the robust method placed a boundary inside its excursion.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "by", rename_all = "snake_case"))]
pub enum Located {
    /// The raw extreme (first frame of a flat one), as the paper does: the
    /// signal is clean near it (or no fit could be made).
    RawExtreme {
        /// Noise SD near the extreme (from third differences), as a
        /// fraction of the local range.
        noise: Option<f64>,
    },
    /// The signal is noisy around the extreme (noise SD, from third
    /// differences, above 0.5 % of the local range, or above 0.1 % with the
    /// raw extreme more than two samples from the fitted vertex), so the
    /// vertex of a
    /// two-sided parabola fitted to the raw samples, rounded to a valid
    /// sample, is the boundary.
    ParabolaFit {
        /// The fitted vertex, in fractional samples.
        vertex: f64,
        /// Where the raw extreme was.
        raw: usize,
        /// Noise SD near the extreme (from third differences), as a
        /// fraction of the local range.
        noise: f64,
    },
    /// The excursion holds a rest (the signal still at its extreme for at
    /// least `rest_min_s`): the boundary is where the rest begins, the
    /// arrival at the extreme, so no boundary falls inside the rest.
    RestStart {
        /// Length of the rest (its samples held at the rest's level).
        rest_frames: usize,
    },
    /// Found on the low-pass filtered signal, then refined on the raw one:
    /// to the parabola vertex when the raw signal is noisy, otherwise to the
    /// raw extreme within the refine radius.
    Refined {
        /// Where the filtered signal had its extreme.
        filtered: usize,
        /// The fitted vertex on the raw signal, when used.
        vertex: Option<f64>,
    },
}

/// Something in the input or the result a user should look at.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Warning {
    /// Fewer than two boundaries were found, so there are no phases.
    FewBoundaries {
        /// Number of boundaries found.
        found: usize,
    },
    /// Some samples are invalid (NaN or infinite).
    InvalidSamples {
        /// Number of invalid samples.
        count: usize,
    },
    /// Short interior gaps were linearly interpolated for detection.
    GapsInterpolated {
        /// Number of gaps.
        gaps: usize,
        /// Number of interpolated samples.
        samples: usize,
    },
    /// Gaps longer than the interpolation limit; no boundary is placed in
    /// them and the phases holding them are flagged.
    LongGaps {
        /// Number of gaps.
        gaps: usize,
        /// Length of the longest, in samples.
        longest: usize,
    },
    /// Samples far from their neighbours' median were treated as invalid.
    SpikesRemoved {
        /// Number of samples removed.
        count: usize,
        /// The first few of them (0-based indices).
        first: Vec<usize>,
    },
    /// No period could be estimated: the seed threshold is global (the
    /// neighbouring cycles still make the final one local).
    NoPeriod,
    /// Phases that span a rest (see [`PhaseFlag::Rest`]).
    Rests {
        /// The phase numbers (1-based).
        phases: Vec<usize>,
    },
    /// Phases much longer than their neighbours (see [`PhaseFlag::Long`]).
    LongPhases {
        /// The phase numbers (1-based).
        phases: Vec<usize>,
    },
    /// Boundaries next to a gap: the true extreme may lie in the gap.
    BoundariesNearGap {
        /// The boundary samples.
        indices: Vec<usize>,
    },
    /// Samples exactly on the paper's midline kept the previous state.
    OnMidline {
        /// Number of such samples.
        count: usize,
    },
}

impl Warning {
    /// The warning's stable tag in snake case, e.g. `"few_boundaries"`: the
    /// `kind` its JSON carries (with the `serde` feature), for a caller that
    /// files warnings by kind. A tag never changes once published.
    pub fn code(&self) -> &'static str {
        match self {
            Warning::FewBoundaries { .. } => "few_boundaries",
            Warning::InvalidSamples { .. } => "invalid_samples",
            Warning::GapsInterpolated { .. } => "gaps_interpolated",
            Warning::LongGaps { .. } => "long_gaps",
            Warning::SpikesRemoved { .. } => "spikes_removed",
            Warning::NoPeriod => "no_period",
            Warning::Rests { .. } => "rests",
            Warning::LongPhases { .. } => "long_phases",
            Warning::BoundariesNearGap { .. } => "boundaries_near_gap",
            Warning::OnMidline { .. } => "on_midline",
        }
    }

    /// What both methods say about their accepted boundaries: those next to a gap, and too few
    /// to make a phase.
    pub(crate) fn about_boundaries(boundaries: &[BoundaryInfo]) -> Vec<Warning> {
        let mut out = Vec::new();
        let near: Vec<usize> = boundaries
            .iter()
            .filter(|b| b.near_gap)
            .map(|b| b.index)
            .collect();
        if !near.is_empty() {
            out.push(Warning::BoundariesNearGap { indices: near });
        }
        if boundaries.len() < 2 {
            out.push(Warning::FewBoundaries {
                found: boundaries.len(),
            });
        }
        out
    }
}

/// `singular` for exactly one, `plural` otherwise: `1 gap`, `2 gaps`.
fn noun<'a>(n: usize, singular: &'a str, plural: &'a str) -> &'a str {
    if n == 1 {
        singular
    } else {
        plural
    }
}

/// `phases [2, 5] are` / `phase 2 is`: a list of numbers with its noun and verb.
fn numbers_are(noun_: (&str, &str), list: &[usize], verb: (&str, &str)) -> String {
    match list {
        [one] => format!("{} {one} {}", noun_.0, verb.0),
        _ => format!("{} {list:?} {}", noun_.1, verb.1),
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::FewBoundaries { found } => write!(
                f,
                "found {found} {}; at least 2 are needed for a phase",
                noun(*found, "boundary", "boundaries")
            ),
            Warning::InvalidSamples { count } => write!(
                f,
                "{count} {}",
                noun(*count, "sample is invalid", "samples are invalid")
            ),
            Warning::GapsInterpolated { gaps, samples } => write!(
                f,
                "{gaps} short {} ({samples} {}) interpolated for detection",
                noun(*gaps, "gap", "gaps"),
                noun(*samples, "sample", "samples")
            ),
            Warning::LongGaps { gaps, longest } => write!(
                f,
                "{gaps} {} too long to interpolate (longest {longest} {}); phases holding them are flagged",
                noun(*gaps, "gap", "gaps"),
                noun(*longest, "sample", "samples")
            ),
            Warning::SpikesRemoved { count, first } => write!(
                f,
                "{count} spike {} treated as invalid (first: {first:?})",
                noun(*count, "sample", "samples")
            ),
            Warning::NoPeriod => write!(
                f,
                "no period found: the seed threshold is global"
            ),
            Warning::LongPhases { phases } => write!(
                f,
                "{} much longer than their neighbours",
                numbers_are(("phase", "phases"), phases, ("is", "are"))
            ),
            Warning::Rests { phases } => write!(
                f,
                "{} a rest",
                numbers_are(("phase", "phases"), phases, ("spans", "span"))
            ),
            Warning::BoundariesNearGap { indices } => write!(
                f,
                "{} next to a gap",
                numbers_are(("boundary", "boundaries"), indices, ("sits", "sit"))
            ),
            Warning::OnMidline { count } => write!(
                f,
                "{count} {} exactly on the midline and kept the previous state",
                noun(*count, "sample lies", "samples lie")
            ),
        }
    }
}

/// Every parameter the detection used, so a run can be reproduced.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Params {
    /// The method that ran.
    pub method: MethodKind,
    /// Minima or maxima.
    pub boundary: Boundary,
    /// Sample rate, in Hz.
    pub rate_hz: f64,
    /// The robust method's options and derived values; `None` for the paper.
    pub robust: Option<RobustParams>,
}

/// The robust method's options as given plus the values derived from them.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RobustParams {
    /// The options as given.
    pub options: RobustOptions,
    /// The seed period, in seconds, if any: the fundamental (the shortest
    /// autocorrelation lag close to the best), which sizes the seed
    /// threshold windows only; detection then follows the local period.
    pub period_s: Option<f64>,
    /// Where the period came from.
    pub period_source: PeriodSource,
    /// The smallest minimum phase duration applied anywhere, in seconds
    /// (it follows the local period unless `min_phase_s` was given; each
    /// phase's own is in [`Phase::local`]).
    pub min_phase_s: f64,
    /// The same, in samples.
    pub min_phase_frames: usize,
    /// The shortest and longest local period, in seconds, when there were
    /// enough boundaries to measure one.
    pub local_period_s: Option<(f64, f64)>,
    /// The seed threshold window, in samples (the whole signal without a
    /// period).
    pub window_frames: usize,
    /// The longest interpolated gap, in samples.
    pub max_gap_frames: usize,
    /// The refine radius, in samples.
    pub refine_frames: usize,
}

/// Where the robust method's seed period came from. Serialises as
/// `"given"`, `"estimated"` or `"none"`, as [`PeriodSource::as_str`] spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum PeriodSource {
    /// Given in [`RobustOptions::period_s`].
    Given,
    /// Estimated by autocorrelation (the fundamental).
    Estimated,
    /// Neither: no period could be estimated, so the seed threshold is
    /// global ([`Warning::NoPeriod`]).
    None,
}

impl PeriodSource {
    /// `"given"`, `"estimated"` or `"none"`, as the JSON gives it.
    pub fn as_str(self) -> &'static str {
        match self {
            PeriodSource::Given => "given",
            PeriodSource::Estimated => "estimated",
            PeriodSource::None => "none",
        }
    }
}

impl fmt::Display for PeriodSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;

    /// The serde tag of a value's JSON (`kind`, or the string itself).
    fn tag(v: &impl serde::Serialize) -> String {
        let json = serde_json::to_value(v).unwrap();
        match json.get("kind") {
            Some(kind) => kind.as_str().unwrap().to_string(),
            None => json.as_str().unwrap().to_string(),
        }
    }

    #[test]
    fn codes_are_the_json_tags() {
        let warnings = [
            Warning::FewBoundaries { found: 1 },
            Warning::InvalidSamples { count: 2 },
            Warning::GapsInterpolated {
                gaps: 1,
                samples: 3,
            },
            Warning::LongGaps {
                gaps: 1,
                longest: 30,
            },
            Warning::SpikesRemoved {
                count: 1,
                first: vec![7],
            },
            Warning::NoPeriod,
            Warning::Rests { phases: vec![2] },
            Warning::LongPhases { phases: vec![3] },
            Warning::BoundariesNearGap { indices: vec![9] },
            Warning::OnMidline { count: 4 },
        ];
        for w in &warnings {
            assert_eq!(w.code(), tag(w), "{w:?}");
        }
        let flags = [
            PhaseFlag::LongGap { frames: 40 },
            PhaseFlag::InterpolatedGap { frames: 3 },
            PhaseFlag::Long { median_frames: 100 },
            PhaseFlag::Rest {
                start: 5,
                frames: 300,
                seconds: 3.0,
            },
        ];
        for f in &flags {
            assert_eq!(f.code(), tag(f), "{f:?}");
        }
        for s in [
            PeriodSource::Given,
            PeriodSource::Estimated,
            PeriodSource::None,
        ] {
            assert_eq!(s.as_str(), tag(&s));
            assert_eq!(s.to_string(), s.as_str());
        }
        for m in [MethodKind::Paper, MethodKind::Robust] {
            assert_eq!(m.as_str(), tag(&m));
        }
    }
}
