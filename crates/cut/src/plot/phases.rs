//! The lower panel: every phase resampled to 0–100 %, overlaid, with the mean ± SD band and
//! the outliers drawn apart in their own colour and named in the legend; each other event the
//! phases hold (a gait cycle's foot off) is a band over its range with a line at its median.

use plotters::prelude::*;

use super::{
    chart, count, min_max, span, y_label, Area, Chart, DrawResult, Legend, Mark, PlotInput, MEAN,
    OUTLIER, PHASE,
};

/// The lower panel: every phase normalised to 0–100 %, the mean ± SD, the outliers on top.
pub(super) fn panel(area: &Area<'_>, input: &PlotInput<'_>) -> DrawResult<Legend> {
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
            .flat_map(|c| c.curve.iter().copied())
            .chain(band()),
    );
    let (lo, hi) = span(lo, hi);
    let caption = format!(
        "{} normalised to 0–100 %: mean ± SD{}",
        count(input.curves.len(), "phase", "phases"),
        if outliers.is_empty() {
            ", no outlier".to_string()
        } else {
            let v: Vec<String> = outliers.iter().map(usize::to_string).collect();
            format!(", outliers: phase {}", v.join(", "))
        }
    );
    let mut chart = chart(
        area,
        Some(&caption),
        ((0.0, 100.0), (lo, hi)),
        ("% of phase", &y_label(input.units)),
    )?;
    draw_event_bands(&mut chart, input, (lo, hi))?;
    draw_sd_band(&mut chart, input, &mut entries)?;
    draw_curves(&mut chart, input, &outliers, &mut entries)?;
    draw_event_lines(&mut chart, input, (lo, hi), &mut entries)?;
    Ok(entries)
}

/// The events' colours, in the order the report names them (then again).
const EVENT_COLOURS: [RGBColor; 5] = [
    RGBColor(0x2C, 0xA0, 0x2C),
    RGBColor(0x94, 0x67, 0xBD),
    RGBColor(0x8C, 0x56, 0x4B),
    RGBColor(0xE3, 0x77, 0xC2),
    RGBColor(0x17, 0xBE, 0xCF),
];

/// Event `k`'s colour.
fn event_colour(k: usize) -> RGBColor {
    EVENT_COLOURS[k % EVENT_COLOURS.len()]
}

/// Each event's range over the phases, a faint band behind the curves (at least a pixel wide
/// in percent, so an event always at the same percent still shows).
fn draw_event_bands(
    chart: &mut Chart<'_, '_>,
    input: &PlotInput<'_>,
    (lo, hi): (f64, f64),
) -> DrawResult<()> {
    for (k, e) in input.events.iter().enumerate() {
        let (a, b) = (e.low.clamp(0.0, 100.0), e.high.clamp(0.0, 100.0));
        let (a, b) = if b - a < 0.2 {
            (a - 0.1, b + 0.1)
        } else {
            (a, b)
        };
        let fill = event_colour(k).mix(0.15).filled();
        chart.draw_series([Rectangle::new([(a, lo), (b, hi)], fill)])?;
    }
    Ok(())
}

/// Each event's median, a dashed line over the curves, named in the legend with its median
/// and range as the report's `events:` line gives them.
fn draw_event_lines(
    chart: &mut Chart<'_, '_>,
    input: &PlotInput<'_>,
    (lo, hi): (f64, f64),
    entries: &mut Legend,
) -> DrawResult<()> {
    for (k, e) in input.events.iter().enumerate() {
        let colour = event_colour(k);
        let x = e.median.clamp(0.0, 100.0);
        chart.draw_series(DashedLineSeries::new(
            [(x, lo), (x, hi)],
            6,
            4,
            colour.stroke_width(2),
        ))?;
        entries.push((
            Mark::Line(colour.to_rgba(), 2),
            format!("{} {:.1} %", e.name, e.median),
        ));
        entries.push((
            Mark::Fill(colour.mix(0.15).to_rgba()),
            format!(
                "range {:.1}–{:.1} %, {} of {}",
                e.low,
                e.high,
                e.phases,
                input.phases.len()
            ),
        ));
    }
    Ok(())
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
    for c in input.curves {
        if outliers.contains(&c.phase) {
            continue;
        }
        chart.draw_series(LineSeries::new(
            curve_points(&c.curve),
            PHASE.stroke_width(1),
        ))?;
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
    for c in input.curves {
        let (phase, curve) = (&c.phase, &c.curve);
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
