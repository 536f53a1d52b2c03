//! The comparison of a file's phases as reported, the per-file totals, and the batch CSV files
//! (`--summary`, `--curves`).

use std::io::Write;

use motion_phases::compare::{self as cmp, Spread};
use serde::Serialize;

use super::{PhaseRow, Report};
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

/// A file's totals, for the JSON report and batch summaries.
#[derive(Debug, Serialize)]
pub struct Totals {
    pub phases: usize,
    /// Frames from the first phase's start to the last phase's end, inclusive.
    pub frames: u64,
    /// The sum of the phase durations.
    pub duration_s: f64,
    pub mean_duration_s: Option<f64>,
    /// Phases per minute over the whole span.
    pub rate_per_min: Option<f64>,
    pub flagged: usize,
    pub outliers: usize,
}

impl Totals {
    pub fn of(phases: &[PhaseRow]) -> Totals {
        let duration_s: f64 = phases.iter().map(|p| p.duration_s).sum();
        let n = phases.len();
        let frames = match (phases.first(), phases.last()) {
            (Some(a), Some(b)) => b.end_frame - a.start_frame + 1,
            _ => 0,
        };
        Totals {
            phases: n,
            frames,
            duration_s,
            mean_duration_s: (n > 0).then(|| duration_s / n as f64),
            rate_per_min: (duration_s > 0.0).then(|| 60.0 * n as f64 / duration_s),
            flagged: phases.iter().filter(|p| !p.flags.is_empty()).count(),
            outliers: phases.iter().filter(|p| p.outlier).count(),
        }
    }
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
    let spread = |s: &Spread, digits: usize, unit: &str| -> String {
        if s.n == 0 {
            return "-".into();
        }
        let cv =
            s.cv.map_or_else(String::new, |cv| format!(" (CV {:.1}%)", 100.0 * cv));
        format!("{:.digits$} ± {:.digits$}{unit}{cv}", s.mean, s.sd)
    };
    write!(
        out,
        "  spread: duration {}",
        spread(&comparison.spread.duration_s, 3, " s")
    )?;
    if comparison.spread.max.n > 0 {
        write!(
            out,
            ", max {}, min {}, mean {}",
            spread(&comparison.spread.max, 2, &unit),
            spread(&comparison.spread.min, 2, &unit),
            spread(&comparison.spread.mean, 2, &unit)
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
        |t| format!("rms_mean above {t:.2}{unit}"),
    );
    writeln!(
        out,
        "  comparison: {} phases at {} points; outliers: {outliers} ({threshold}; median + 3 × 1.4826 × MAD, at least 5% of the mean curve's range)",
        comparison.phases.len(),
        comparison.points
    )?;
    Ok(())
}

/// `--summary`: one row per phase of every file.
pub fn write_summary(out: &mut dyn Write, reports: &[Report]) -> Result<(), CliError> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record([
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
    ])?;
    let num = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
    for report in reports {
        for phase in &report.phases {
            let flags: Vec<String> = phase
                .flags
                .iter()
                .map(|f| serde_json::to_string(f).unwrap_or_default())
                .collect();
            writer.write_record([
                report.file.clone(),
                phase.phase.to_string(),
                phase.start_frame.to_string(),
                phase.end_frame.to_string(),
                phase.frames.to_string(),
                phase.duration_s.to_string(),
                num(phase.max),
                num(phase.min),
                num(phase.mean),
                num(phase.rate_per_min),
                num(phase.rms_from_mean),
                phase.outlier.to_string(),
                flags.join(";"),
            ])?;
        }
    }
    writer.flush()?;
    Ok(())
}

/// `--curves`: one row per phase and percent of every file, with the mean and SD curves.
pub fn write_curves(out: &mut dyn Write, reports: &[Report]) -> Result<(), CliError> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(["file", "phase", "percent", "value", "mean", "sd", "outlier"])?;
    for report in reports {
        let Some(comparison) = &report.comparison else {
            continue;
        };
        let last = comparison.points.saturating_sub(1).max(1) as f64;
        for (phase, curve) in &comparison.curves {
            let outlier = comparison.phase(*phase).is_some_and(|p| p.outlier);
            for (k, v) in curve.iter().enumerate() {
                writer.write_record([
                    report.file.clone(),
                    phase.to_string(),
                    (100.0 * k as f64 / last).to_string(),
                    v.to_string(),
                    comparison
                        .mean
                        .get(k)
                        .map_or_else(String::new, |m| m.to_string()),
                    comparison
                        .sd
                        .get(k)
                        .map_or_else(String::new, |m| m.to_string()),
                    outlier.to_string(),
                ])?;
            }
        }
    }
    writer.flush()?;
    Ok(())
}
