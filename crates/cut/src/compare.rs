//! The comparison of a file's phases as reported, and its summary lines under the text table.

use std::io::Write;

use motion_phases::compare::{self as cmp, Spread};
use serde::Serialize;

use crate::numbers;
use crate::output::CliError;

/// The phases compared: the time-normalised mean and SD curves, each phase's distance from the
/// mean and whether it is an outlier, and the spread of the per-phase statistics.
#[derive(Debug, Serialize)]
pub struct ComparisonReport {
    /// Points per normalised phase (0 to 100 % inclusive).
    pub points: usize,
    /// The mean curve (empty without a signal).
    pub mean: Vec<f64>,
    /// The sample SD curve (empty without a signal).
    pub sd: Vec<f64>,
    /// One entry per phase.
    pub phases: Vec<PhaseComparison>,
    /// The outliers' phase numbers.
    pub outliers: Vec<usize>,
    /// The distance above which a phase is an outlier; `None` with too few phases.
    pub outlier_threshold: Option<f64>,
    /// The rule, in words.
    pub outlier_rule: &'static str,
    /// The phase nearest the mean curve.
    pub most_typical: Option<usize>,
    /// The phase farthest from the mean curve.
    pub least_typical: Option<usize>,
    /// Mean, SD and CV of the durations and of max / min / mean across phases.
    pub spread: Spreads,
    /// The normalised curves, by phase number (`--curves`, the plot).
    #[serde(skip)]
    pub curves: Vec<(usize, Vec<f64>)>,
}

/// One phase in the comparison.
#[derive(Debug, Serialize)]
pub struct PhaseComparison {
    pub phase: usize,
    /// RMS distance from the mean curve, in signal units.
    pub rms_from_mean: Option<f64>,
    /// Pearson correlation with the mean curve.
    pub correlation: Option<f64>,
    pub outlier: bool,
}

/// The spread of the per-phase statistics.
#[derive(Debug, Serialize)]
pub struct Spreads {
    pub duration_s: Spread,
    pub max: Spread,
    pub min: Spread,
    pub mean: Spread,
}

impl ComparisonReport {
    /// The entry of phase `phase`.
    pub fn phase(&self, phase: usize) -> Option<&PhaseComparison> {
        self.phases.iter().find(|p| p.phase == phase)
    }
}

/// Compares `phases` (with their statistics) on `values`; without a signal only the durations
/// are compared.
pub fn build(
    values: Option<&[f64]>,
    phases: &[motion_phases::Phase],
    durations: &[f64],
) -> Result<ComparisonReport, motion_phases::Error> {
    let spread = Spreads {
        duration_s: Spread::of(durations.iter().copied()),
        max: Spread::of(phases.iter().map(|p| p.max)),
        min: Spread::of(phases.iter().map(|p| p.min)),
        mean: Spread::of(phases.iter().map(|p| p.mean)),
    };
    let Some(values) = values else {
        return Ok(ComparisonReport {
            points: cmp::DEFAULT_POINTS,
            mean: Vec::new(),
            sd: Vec::new(),
            phases: Vec::new(),
            outliers: Vec::new(),
            outlier_threshold: None,
            outlier_rule: cmp::OUTLIER_RULE,
            most_typical: None,
            least_typical: None,
            spread,
            curves: Vec::new(),
        });
    };
    let c = cmp::compare(values, phases, cmp::DEFAULT_POINTS)?;
    Ok(ComparisonReport {
        points: c.points,
        phases: c
            .phases
            .iter()
            .map(|p| PhaseComparison {
                phase: p.phase,
                rms_from_mean: Some(p.rms),
                correlation: p.correlation,
                outlier: p.outlier,
            })
            .collect(),
        outliers: c
            .phases
            .iter()
            .filter(|p| p.outlier)
            .map(|p| p.phase)
            .collect(),
        outlier_threshold: c.outlier_threshold,
        outlier_rule: cmp::OUTLIER_RULE,
        most_typical: c.most_typical,
        least_typical: c.least_typical,
        spread,
        curves: c.phases.into_iter().map(|p| (p.phase, p.curve)).collect(),
        mean: c.mean,
        sd: c.sd,
    })
}

/// The summary lines under the text table.
pub fn write_text_summary(
    out: &mut dyn Write,
    comparison: &ComparisonReport,
    units: &str,
) -> Result<(), CliError> {
    let unit = if units.is_empty() {
        String::new()
    } else {
        format!(" {units}")
    };
    // The mean with the decimals its SD needs (see `numbers::mean_sd`); the CV, a percent of
    // the mean, to 0.1 percentage point.
    let spread = |s: &Spread, unit: &str| -> String {
        if s.n == 0 {
            return "-".into();
        }
        let cv =
            s.cv.map_or_else(String::new, |cv| format!(" (CV {:.1}%)", 100.0 * cv));
        let (mean, sd) = numbers::mean_sd(s.mean, s.sd);
        format!("{mean} ± {sd}{unit}{cv}")
    };
    write!(
        out,
        "  spread: duration {}",
        spread(&comparison.spread.duration_s, " s")
    )?;
    if comparison.spread.max.n > 0 {
        write!(
            out,
            ", max {}, min {}, mean {}",
            spread(&comparison.spread.max, &unit),
            spread(&comparison.spread.min, &unit),
            spread(&comparison.spread.mean, &unit)
        )?;
    }
    writeln!(out)?;
    if comparison.mean.is_empty() {
        return Ok(());
    }
    let outliers = if comparison.outliers.is_empty() {
        "none".to_string()
    } else {
        let phases: Vec<String> = comparison
            .outliers
            .iter()
            .map(|p| format!("phase {p}"))
            .collect();
        phases.join(", ")
    };
    let threshold = comparison.outlier_threshold.map_or_else(
        || "too few phases to tell".to_string(),
        |t| format!("rms_mean above {}{unit}", numbers::fmt(t)),
    );
    writeln!(
        out,
        "  comparison: {} at {} points; outliers: {outliers} ({threshold}; median + 3 × 1.4826 × MAD, at least 5% of the mean curve's range)",
        numbers::count(comparison.phases.len(), "phase", "phases"),
        comparison.points
    )?;
    Ok(())
}
