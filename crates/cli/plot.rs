//! The plot of a cut file, drawn with plotters' SVG backend. Two panels:
//!
//! - above, the signal over time (seconds from the start of the capture) with the midline or
//!   the local thresholds, each boundary as a numbered vertical line, gaps shaded grey and
//!   flagged phases shaded orange;
//! - below, every phase resampled to 0–100 %, overlaid, with the mean ± SD band and the
//!   outliers drawn apart in their own colour and named in the legend.
//!
//! The boundary lines are the only elements stroked in [`BOUNDARY`], so a reader (or a test)
//! can find them.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The colour of the boundary lines, used for nothing else (`#D62728` in the SVG).
pub const BOUNDARY: RGBColor = RGBColor(0xD6, 0x27, 0x28);
const BOUNDARY_TEXT: RGBColor = RGBColor(0x9A, 0x1B, 0x1C);
const SIGNAL: RGBColor = RGBColor(0x1F, 0x77, 0xB4);
const MIDLINE: RGBColor = RGBColor(0x66, 0x66, 0x66);
const THRESHOLD: RGBColor = RGBColor(0x2C, 0xA0, 0x2C);
const GAP: RGBColor = RGBColor(0xBB, 0xBB, 0xBB);
const FLAGGED: RGBColor = RGBColor(0xFF, 0xBB, 0x78);
const PHASE: RGBColor = RGBColor(0x9E, 0xC3, 0xE0);
const MEAN: RGBColor = RGBColor(0x08, 0x30, 0x6B);
const OUTLIER: RGBColor = RGBColor(0xE6, 0x55, 0x0D);

const WIDTH: u32 = 1100;
/// The legend's column, right of both plot areas.
const LEGEND: u32 = 230;
const UPPER: u32 = 420;
const LOWER: u32 = 380;

/// One phase as the plot needs it (0-based sample indices).
#[derive(Debug)]
pub struct PlotPhase {
    pub phase: usize,
    pub start: usize,
    pub end: usize,
    pub flagged: bool,
    pub outlier: bool,
    /// Robust: the local midline and hysteresis half-band the detector used for this phase.
    pub local: Option<(f64, f64)>,
}

/// Everything drawn.
#[derive(Debug)]
pub struct PlotInput<'a> {
    pub title: &'a str,
    pub units: &'a str,
    /// The signal, one value per frame; NaN is a gap.
    pub values: &'a [f64],
    pub rate: f64,
    /// The file's first frame number (frame 1 is time 0).
    pub first: u64,
    /// The detector's midline, if there is one.
    pub midline: Option<f64>,
    /// The robust method's local threshold at each boundary (sample, value).
    pub thresholds: Vec<(usize, f64)>,
    /// The boundary samples, in order.
    pub boundaries: Vec<usize>,
    pub phases: Vec<PlotPhase>,
    /// The normalised curves by phase number, and their mean and SD.
    pub curves: &'a [(usize, Vec<f64>)],
    pub mean: &'a [f64],
    pub sd: &'a [f64],
}

type DrawResult<T> = Result<T, Box<dyn std::error::Error>>;

/// A legend entry: a line or a filled box of a colour, and its text.
enum Mark {
    Line(RGBAColor, u32),
    Fill(RGBAColor),
    /// A thin upright bar, filled (not stroked) so it is not taken for a boundary line.
    Bar(RGBAColor),
}

/// Draws the legend entries down the column `area`, level with the plot area.
fn legend(area: &DrawingArea<SVGBackend<'_>, Shift>, entries: &[(Mark, String)]) -> DrawResult<()> {
    let font = ("sans-serif", 13).into_font();
    for (k, (mark, text)) in entries.iter().enumerate() {
        let y = 60 + 22 * k as i32;
        match mark {
            Mark::Line(c, w) => {
                area.draw(&PathElement::new(vec![(8, y), (36, y)], c.stroke_width(*w)))?
            }
            Mark::Fill(c) => area.draw(&Rectangle::new([(8, y - 6), (36, y + 6)], c.filled()))?,
            Mark::Bar(c) => area.draw(&Rectangle::new([(21, y - 8), (23, y + 8)], c.filled()))?,
        }
        area.draw(&Text::new(text.as_str(), (44, y - 7), font.clone()))?;
    }
    Ok(())
}

/// The SVG document.
pub fn svg(input: &PlotInput<'_>) -> Result<String, String> {
    let mut buf = String::new();
    draw(&mut buf, input).map_err(|e| e.to_string())?;
    Ok(buf)
}

/// Both panels and their legends into `buf`.
fn draw(buf: &mut String, input: &PlotInput<'_>) -> DrawResult<()> {
    let root = SVGBackend::with_string(buf, (WIDTH, UPPER + LOWER)).into_drawing_area();
    root.fill(&WHITE)?;
    let (upper, lower) = root.split_vertically(UPPER);
    let (upper, upper_legend) = upper.split_horizontally(WIDTH - LEGEND);
    let (lower, lower_legend) = lower.split_horizontally(WIDTH - LEGEND);
    legend(&upper_legend, &signal_panel(&upper, input)?)?;
    legend(&lower_legend, &phases_panel(&lower, input)?)?;
    root.present()?;
    Ok(())
}

/// A range that plotters can draw: widened when empty or not finite.
fn span(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi > lo {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    } else {
        (lo - 1.0, hi + 1.0)
    }
}

fn min_max(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

fn y_label(units: &str) -> String {
    if units.is_empty() {
        "value".into()
    } else {
        format!("value ({units})")
    }
}

/// A panel's chart: seconds or percent across, the signal's value up.
type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A panel's legend entries, in order.
type Legend = Vec<(Mark, String)>;

/// Sample `i`'s time in seconds from the start of the capture (frame 1 is time 0).
fn time(input: &PlotInput<'_>, i: usize) -> f64 {
    (input.first + i as u64 - 1) as f64 / input.rate
}

/// The upper panel: the signal over time, its shading, thresholds and boundaries.
fn signal_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    input: &PlotInput<'_>,
) -> DrawResult<Legend> {
    let mut entries = Vec::new();
    let time_at = |i: usize| time(input, i);
    let samples = input.values.len();
    let (t0, t1) = (
        time_at(0),
        time_at(samples.saturating_sub(1)).max(time_at(0) + 1.0 / input.rate),
    );
    let (lo, hi) = min_max(input.values.iter().copied());
    let (lo, hi) = span(lo, hi);
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!(
                "{} ({} phases, {} boundaries)",
                input.title,
                input.phases.len(),
                input.boundaries.len()
            ),
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(t0..t1, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc(y_label(input.units))
        .light_line_style(WHITE)
        .draw()?;
    shade_phases_and_gaps(&mut chart, input, (lo, hi), &mut entries)?;
    draw_signal(&mut chart, input)?;
    entries.insert(0, (Mark::Line(SIGNAL.to_rgba(), 1), "signal".to_string()));
    if let Some(m) = input
        .midline
        .filter(|m| m.is_finite() && (lo..=hi).contains(m))
    {
        chart.draw_series(LineSeries::new([(t0, m), (t1, m)], MIDLINE.stroke_width(1)))?;
        entries.push((Mark::Line(MIDLINE.to_rgba(), 1), "midline".to_string()));
    }
    draw_thresholds(&mut chart, input, (lo, hi), &mut entries)?;
    draw_boundaries(&mut chart, input, (lo, hi), &mut entries)?;
    Ok(entries)
}

/// Flagged phases, outlier phases, then gaps, shaded under everything else.
fn shade_phases_and_gaps(
    chart: &mut Chart<'_, '_>,
    input: &PlotInput<'_>,
    (lo, hi): (f64, f64),
    entries: &mut Legend,
) -> DrawResult<()> {
    let time_at = |i: usize| time(input, i);
    let flagged: Vec<&PlotPhase> = input.phases.iter().filter(|p| p.flagged).collect();
    if !flagged.is_empty() {
        chart.draw_series(flagged.iter().map(|p| {
            Rectangle::new(
                [(time_at(p.start), lo), (time_at(p.end), hi)],
                FLAGGED.mix(0.35).filled(),
            )
        }))?;
        entries.push((
            Mark::Fill(FLAGGED.mix(0.35).to_rgba()),
            "flagged phase".to_string(),
        ));
    }
    let odd: Vec<&PlotPhase> = input.phases.iter().filter(|p| p.outlier).collect();
    if !odd.is_empty() {
        chart.draw_series(odd.iter().map(|p| {
            Rectangle::new(
                [(time_at(p.start), lo), (time_at(p.end), hi)],
                OUTLIER.mix(0.12).filled(),
            )
        }))?;
        entries.push((
            Mark::Fill(OUTLIER.mix(0.12).to_rgba()),
            "outlier phase".to_string(),
        ));
    }
    let gaps = runs(input.values, false);
    if !gaps.is_empty() {
        chart.draw_series(gaps.iter().map(|&(a, b)| {
            // A gap covers its frames' whole time: half a frame on each side.
            let h = 0.5 / input.rate;
            Rectangle::new(
                [(time_at(a) - h, lo), (time_at(b) + h, hi)],
                GAP.mix(0.5).filled(),
            )
        }))?;
        entries.push((
            Mark::Fill(GAP.mix(0.5).to_rgba()),
            "gap (no data)".to_string(),
        ));
    }
    Ok(())
}

/// The signal, broken at gaps.
fn draw_signal(chart: &mut Chart<'_, '_>, input: &PlotInput<'_>) -> DrawResult<()> {
    for (a, b) in runs(input.values, true) {
        chart.draw_series(LineSeries::new(
            (a..=b).filter_map(|i| input.values.get(i).map(|&v| (time(input, i), v))),
            SIGNAL.stroke_width(1),
        ))?;
    }
    Ok(())
}

/// The detector's thresholds: the robust method's local midline and hysteresis band per
/// phase, or else its local threshold at each boundary.
fn draw_thresholds(
    chart: &mut Chart<'_, '_>,
    input: &PlotInput<'_>,
    (lo, hi): (f64, f64),
    entries: &mut Legend,
) -> DrawResult<()> {
    let time_at = |i: usize| time(input, i);
    let local: Vec<(&PlotPhase, f64, f64)> = input
        .phases
        .iter()
        .filter_map(|p| p.local.map(|(m, b)| (p, m, b)))
        .filter(|(_, m, b)| m.is_finite() && b.is_finite())
        .collect();
    if !local.is_empty() {
        // The detector's own threshold: each phase's local midline, and the band the signal had
        // to cross on both sides.
        chart.draw_series(local.iter().map(|(p, m, b)| {
            Rectangle::new(
                [
                    (time_at(p.start), (m - b).max(lo)),
                    (time_at(p.end), (m + b).min(hi)),
                ],
                THRESHOLD.mix(0.12).filled(),
            )
        }))?;
        for (p, m, _) in &local {
            chart.draw_series(LineSeries::new(
                [(time_at(p.start), *m), (time_at(p.end), *m)],
                THRESHOLD.stroke_width(1),
            ))?;
        }
        entries.push((
            Mark::Line(THRESHOLD.to_rgba(), 1),
            "local midline".to_string(),
        ));
        entries.push((
            Mark::Fill(THRESHOLD.mix(0.12).to_rgba()),
            "hysteresis band".to_string(),
        ));
    } else if input.thresholds.len() >= 2 {
        chart.draw_series(LineSeries::new(
            input.thresholds.iter().map(|&(i, v)| (time_at(i), v)),
            THRESHOLD.stroke_width(1),
        ))?;
        entries.push((
            Mark::Line(THRESHOLD.to_rgba(), 1),
            "local threshold".to_string(),
        ));
    }
    Ok(())
}

/// The boundaries, numbered from 1 along the top.
fn draw_boundaries(
    chart: &mut Chart<'_, '_>,
    input: &PlotInput<'_>,
    (lo, hi): (f64, f64),
    entries: &mut Legend,
) -> DrawResult<()> {
    let time_at = |i: usize| time(input, i);
    entries.push((
        Mark::Bar(BOUNDARY.to_rgba()),
        "boundary (numbered)".to_string(),
    ));
    chart.draw_series(input.boundaries.iter().map(|&b| {
        PathElement::new(
            vec![(time_at(b), lo), (time_at(b), hi)],
            BOUNDARY.stroke_width(1),
        )
    }))?;
    chart.draw_series(input.boundaries.iter().enumerate().map(|(k, &b)| {
        Text::new(
            format!("{}", k + 1),
            (time_at(b), hi),
            ("sans-serif", 11).into_font().color(&BOUNDARY_TEXT),
        )
    }))?;
    Ok(())
}

/// The lower panel: every phase normalised to 0–100 %, the mean ± SD, the outliers on top.
fn phases_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    input: &PlotInput<'_>,
) -> DrawResult<Legend> {
    let mut entries = Vec::new();
    let outliers: Vec<usize> = input
        .phases
        .iter()
        .filter(|p| p.outlier)
        .map(|p| p.phase)
        .collect();
    let band = || {
        input
            .mean
            .iter()
            .zip(input.sd)
            .flat_map(|(m, s)| [m - s, m + s])
    };
    let (lo, hi) = min_max(
        input
            .curves
            .iter()
            .flat_map(|(_, c)| c.iter().copied())
            .chain(band()),
    );
    let (lo, hi) = span(lo, hi);
    let caption = format!(
        "{} phases normalised to 0–100 %: mean ± SD{}",
        input.curves.len(),
        if outliers.is_empty() {
            ", no outlier".to_string()
        } else {
            let v: Vec<String> = outliers.iter().map(usize::to_string).collect();
            format!(", outliers: phase {}", v.join(", "))
        }
    );
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..100.0, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("% of phase")
        .y_desc(y_label(input.units))
        .light_line_style(WHITE)
        .draw()?;
    draw_sd_band(&mut chart, input, &mut entries)?;
    draw_curves(&mut chart, input, &outliers, &mut entries)?;
    Ok(entries)
}

/// Sample `k` of `n`'s place along a normalised phase, in percent.
fn percent(k: usize, n: usize) -> f64 {
    100.0 * k as f64 / (n.max(2) - 1) as f64
}

/// The mean ± SD band, when there is one.
fn draw_sd_band(
    chart: &mut Chart<'_, '_>,
    input: &PlotInput<'_>,
    entries: &mut Legend,
) -> DrawResult<()> {
    if input.mean.is_empty() || input.sd.len() != input.mean.len() {
        return Ok(());
    }
    let n = input.mean.len();
    let upper = input
        .mean
        .iter()
        .zip(input.sd)
        .enumerate()
        .map(|(k, (m, s))| (percent(k, n), m + s));
    let lower: Vec<(f64, f64)> = input
        .mean
        .iter()
        .zip(input.sd)
        .enumerate()
        .map(|(k, (m, s))| (percent(k, n), m - s))
        .collect();
    let outline: Vec<(f64, f64)> = upper.chain(lower.into_iter().rev()).collect();
    chart.draw_series([Polygon::new(outline, MEAN.mix(0.18).filled())])?;
    entries.push((
        Mark::Fill(MEAN.mix(0.18).to_rgba()),
        "mean ± SD".to_string(),
    ));
    Ok(())
}

/// The phases' curves, then the mean over them, then the outliers on top, each in the legend
/// by number.
fn draw_curves(
    chart: &mut Chart<'_, '_>,
    input: &PlotInput<'_>,
    outliers: &[usize],
    entries: &mut Legend,
) -> DrawResult<()> {
    let curve_points = |curve: &[f64]| -> Vec<(f64, f64)> {
        let n = curve.len();
        curve
            .iter()
            .enumerate()
            .map(|(k, &v)| (percent(k, n), v))
            .collect()
    };
    for (phase, curve) in input.curves {
        if outliers.contains(phase) {
            continue;
        }
        chart.draw_series(LineSeries::new(curve_points(curve), PHASE.stroke_width(1)))?;
    }
    if input.curves.len() > outliers.len() {
        entries.push((Mark::Line(PHASE.to_rgba(), 1), "phase".to_string()));
    }
    if !input.mean.is_empty() {
        chart.draw_series(LineSeries::new(
            curve_points(input.mean),
            MEAN.stroke_width(2),
        ))?;
        entries.push((Mark::Line(MEAN.to_rgba(), 2), "mean".to_string()));
    }
    for (phase, curve) in input.curves {
        if !outliers.contains(phase) {
            continue;
        }
        chart.draw_series(LineSeries::new(
            curve_points(curve),
            OUTLIER.stroke_width(3),
        ))?;
        entries.push((
            Mark::Line(OUTLIER.to_rgba(), 3),
            format!("phase {phase} (outlier)"),
        ));
    }
    Ok(())
}

/// The runs of valid (`valid = true`) or invalid samples, as inclusive index ranges.
fn runs(values: &[f64], valid: bool) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, v) in values.iter().enumerate() {
        match (v.is_finite() == valid, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((s, i - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, values.len() - 1));
    }
    out
}
