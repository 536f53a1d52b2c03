//! The upper panel: the signal over time, its shading, the detector's thresholds and the
//! boundaries, as lines or, when they are dense, as ticks, numbered as often as fits.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{
    chart, count, min_max, runs, span, time, time_span, y_label, Area, Chart, DrawResult, Legend,
    Mark, PlotInput, PlotPhase, BOUNDARY, BOUNDARY_TEXT, FLAGGED, GAP, LEGEND, MARGIN, MIDLINE,
    OUTLIER, SIGNAL, THRESHOLD, WIDTH, Y_LABELS_AREA,
};

/// Below this many pixels between boundaries on average, full-height lines would merge into
/// a wall: the boundaries are drawn as ticks along the top edge instead.
const DENSE_PX: f64 = 8.0;
/// The boundary numbers' font size, and the width of one digit in it (plotters draws the
/// text at 1/1.24 of the size; a DejaVu Sans digit is 0.64 em).
const LABEL_PX: u32 = 14;
const DIGIT_PX: f64 = 7.3;
/// The space kept clear between two boundary numbers.
const LABEL_GAP_PX: f64 = 6.0;

/// Draws the upper panel; its legend entries.
pub(super) fn panel(area: &Area<'_>, input: &PlotInput<'_>) -> DrawResult<Legend> {
    let mut entries = Vec::new();
    let (t0, t1) = time_span(input);
    let (lo, hi) = span_of(input);
    let caption = format!(
        "{} ({}, {})",
        input.title,
        count(input.phases.len(), "phase", "phases"),
        count(input.boundaries.len(), "boundary", "boundaries")
    );
    let mut chart = chart(
        area,
        Some(&caption),
        ((t0, t1), (lo, hi)),
        ("time (s)", &y_label(input.units)),
    )?;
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

/// The plot area's width in pixels (the SVG's width less the legend, margins and value axis).
fn width_px() -> f64 {
    f64::from(WIDTH - LEGEND - 2 * MARGIN - Y_LABELS_AREA)
}

/// Whether `n` boundaries are too close for full-height lines.
fn dense(n: usize) -> bool {
    n > 0 && width_px() / n as f64 <= DENSE_PX
}

/// The share of the value axis kept above the signal for the boundary numbers (and, when
/// they are dense, the ticks below them).
fn strip(n: usize) -> f64 {
    match (n, dense(n)) {
        (0, _) => 0.0,
        (_, false) => 0.07,
        (_, true) => 0.14,
    }
}

/// The value axis: the signal's range, with the strip above it.
fn span_of(input: &PlotInput<'_>) -> (f64, f64) {
    let (lo, hi) = min_max(input.values.iter().copied());
    let (lo, hi) = span(lo, hi);
    let f = strip(input.boundaries.len());
    (lo, hi + f / (1.0 - f) * (hi - lo))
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
            // A gap covers its samples' whole time: half a sample on each side.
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

/// The first of 1, 2, 5, 10, 20, 50, … at which every `step`-th of `n` labels, each about
/// `label_px` wide, fits side by side in `width_px`.
fn label_step(n: usize, label_px: f64, width_px: f64) -> usize {
    let fits = ((width_px / label_px).floor() as usize).max(1);
    let mut step = 1;
    for k in 0.. {
        let base = 10usize.saturating_pow(k);
        for m in [1, 2, 5] {
            step = base.saturating_mul(m);
            if n.div_ceil(step) <= fits || step == usize::MAX {
                return step;
            }
        }
    }
    step
}

/// The boundaries, numbered from 1 along the top: full-height lines, or ticks along the top
/// edge when lines would be closer than [`DENSE_PX`]. The numbers are thinned to every 2nd,
/// 5th, 10th… so that they fit, and a number that would still touch its neighbour is left out.
fn draw_boundaries(
    chart: &mut Chart<'_, '_>,
    input: &PlotInput<'_>,
    (lo, hi): (f64, f64),
    entries: &mut Legend,
) -> DrawResult<()> {
    let n = input.boundaries.len();
    if n == 0 {
        return Ok(());
    }
    let time_at = |i: usize| time(input, i);
    let dense = dense(n);
    // The strip above the signal: lines end below it, and the numbers sit in it; dense
    // boundaries are ticks in its lower half, under their numbers.
    let strip = (hi - lo) * strip(n);
    let signal_top = hi - strip;
    let (bottom, top) = if dense {
        (signal_top, signal_top + strip * 0.45)
    } else {
        (lo, signal_top)
    };
    chart.draw_series(input.boundaries.iter().map(|&b| {
        PathElement::new(
            vec![(time_at(b), bottom), (time_at(b), top)],
            BOUNDARY.stroke_width(1),
        )
    }))?;
    let width_px = width_px();
    let digits = n.to_string().len() as f64;
    let label_px = digits * DIGIT_PX + LABEL_GAP_PX;
    let step = label_step(n, label_px, width_px);
    let font = ("sans-serif", LABEL_PX)
        .into_font()
        .color(&BOUNDARY_TEXT)
        .pos(Pos::new(HPos::Center, VPos::Center));
    // Greedy, left to right: a number is drawn when it is the first or a multiple of the
    // step, and clears the one before it.
    let mut last_right = f64::NEG_INFINITY;
    let mut labels = Vec::new();
    for (k, &b) in input.boundaries.iter().enumerate() {
        let number = k + 1;
        if number != 1 && number % step != 0 {
            continue;
        }
        let text = number.to_string();
        let half = text.len() as f64 * DIGIT_PX / 2.0;
        let (x, _) = chart.backend_coord(&(time_at(b), hi));
        let x = f64::from(x);
        if x - half < last_right + LABEL_GAP_PX {
            continue;
        }
        last_right = x + half;
        labels.push((time_at(b), text));
    }
    let label_y = if dense {
        signal_top + strip * 0.72
    } else {
        signal_top + strip * 0.5
    };
    chart.draw_series(
        labels
            .into_iter()
            .map(|(t, text)| Text::new(text, (t, label_y), font.clone())),
    )?;
    let what = if dense { "boundary tick" } else { "boundary" };
    entries.push((Mark::Bar(BOUNDARY.to_rgba()), what.to_string()));
    let numbered = match step {
        1 => "numbered from 1".to_string(),
        2 => "every 2nd numbered".to_string(),
        s => format!("every {s}th numbered"),
    };
    entries.push((Mark::Note, numbered));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::label_step;

    #[test]
    fn labels_thin_to_a_round_step_that_fits() {
        assert_eq!(label_step(10, 14.0, 776.0), 1);
        // 319 boundaries, three digits each, in 776 px: 26 fit, so every 20th.
        assert_eq!(label_step(319, 27.9, 776.0), 20);
        assert_eq!(label_step(5, 1000.0, 10.0), 5);
    }
}
