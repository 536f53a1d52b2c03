//! The session panel: each phase's duration, and its maximum, against the time axis of the
//! signal panel above, with flagged phases and outliers marked and the medians drawn, so a
//! whole session (a 650 s piece of 318 strokes) reads at a glance.

use plotters::prelude::*;

use crate::numbers::fmt;

use super::{
    chart, min_max, span, time, time_span, Area, Chart, DrawResult, Legend, Mark, PlotInput,
    PlotPhase, FLAGGED_MARK, MIDLINE, OUTLIER, SIGNAL,
};

/// The duration chart's share of the panel (it also holds the panel's caption).
const DURATION_SHARE: f64 = 0.53;

/// The narrowest value axis, as a share of the median.
const MIN_SPREAD: f64 = 0.1;

/// One phase's point: its middle in time, and a value.
struct Point {
    t: f64,
    v: f64,
    flagged: bool,
    outlier: bool,
}

/// Draws the session panel; its legend entries.
pub(super) fn panel(area: &Area<'_>, input: &PlotInput<'_>) -> DrawResult<Legend> {
    let (_, h) = area.dim_in_pixel();
    let (upper, lower) = area.split_vertically((f64::from(h) * DURATION_SHARE) as u32);
    let point = |p: &PlotPhase, v: f64| Point {
        t: time(input, p.start) + 0.5 * (time(input, p.end) - time(input, p.start)),
        v,
        flagged: p.flagged,
        outlier: p.outlier,
    };
    let durations: Vec<Point> = input
        .phases
        .iter()
        .map(|p| point(p, (p.end - p.start) as f64 / input.rate))
        .collect();
    let maxima: Vec<Point> = input
        .phases
        .iter()
        .filter_map(|p| p.max.filter(|m| m.is_finite()).map(|m| point(p, m)))
        .collect();
    let units = if input.units.is_empty() {
        String::new()
    } else {
        format!(" {}", input.units)
    };
    let caption = match (median(&durations), median(&maxima)) {
        (None, _) => "session: no phase".to_string(),
        (Some(d), None) => format!("session: each phase's duration (median {} s)", fmt(d)),
        (Some(d), Some(m)) => format!(
            "session: each phase's duration and max (medians {} s, {}{units})",
            fmt(d),
            fmt(m)
        ),
    };
    let max_desc = if input.units.is_empty() {
        "max".to_string()
    } else {
        format!("max ({})", input.units)
    };
    draw_points(
        &upper,
        Some(caption.as_str()),
        &durations,
        "duration (s)",
        input,
    )?;
    draw_points(&lower, None, &maxima, &max_desc, input)?;
    let mut entries = vec![
        (Mark::Dot(SIGNAL.to_rgba(), 3), "phase".to_string()),
        (Mark::Line(MIDLINE.to_rgba(), 1), "median".to_string()),
    ];
    if durations.iter().any(|p| p.flagged) {
        entries.push((Mark::Dot(FLAGGED_MARK.to_rgba(), 4), "flagged phase".into()));
    }
    if durations.iter().any(|p| p.outlier) {
        entries.push((Mark::Dot(OUTLIER.to_rgba(), 5), "outlier phase".into()));
    }
    Ok(entries)
}

/// The value axis of a chart: the points' range, at least [`MIN_SPREAD`] of the median wide,
/// so that a steady session (durations 2.48–2.51 s) looks steady instead of filling the chart
/// with frame-sized steps.
fn span_around(lo: f64, hi: f64, median: Option<f64>) -> (f64, f64) {
    let need = median.map_or(0.0, |m| MIN_SPREAD * m.abs());
    if lo.is_finite() && hi.is_finite() && hi - lo < need {
        let mid = 0.5 * (lo + hi);
        span(mid - 0.5 * need, mid + 0.5 * need)
    } else {
        span(lo, hi)
    }
}

/// The median of the points' values, if there is a point.
fn median(points: &[Point]) -> Option<f64> {
    let mut v: Vec<f64> = points.iter().map(|p| p.v).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

/// One chart of the panel: the points against time, joined by a faint line, the median
/// across, flagged phases and outliers drawn larger in their colours on top.
fn draw_points(
    area: &Area<'_>,
    caption: Option<&str>,
    points: &[Point],
    y_desc: &str,
    input: &PlotInput<'_>,
) -> DrawResult<()> {
    let (t0, t1) = time_span(input);
    let (lo, hi) = min_max(points.iter().map(|p| p.v));
    let (lo, hi) = span_around(lo, hi, median(points));
    let mut chart: Chart<'_, '_> =
        chart(area, caption, ((t0, t1), (lo, hi)), ("time (s)", y_desc))?;
    chart.draw_series(LineSeries::new(
        points.iter().map(|p| (p.t, p.v)),
        SIGNAL.mix(0.45).stroke_width(1),
    ))?;
    if let Some(m) = median(points) {
        chart.draw_series(LineSeries::new([(t0, m), (t1, m)], MIDLINE.stroke_width(1)))?;
    }
    // Fewer, smaller dots when there are hundreds, so they stay apart.
    let r = if points.len() > 120 { 2 } else { 3 };
    chart.draw_series(
        points
            .iter()
            .filter(|p| !p.flagged && !p.outlier)
            .map(|p| Circle::new((p.t, p.v), r, SIGNAL.filled())),
    )?;
    chart.draw_series(
        points
            .iter()
            .filter(|p| p.flagged)
            .map(|p| Circle::new((p.t, p.v), 4, FLAGGED_MARK.filled())),
    )?;
    chart.draw_series(
        points
            .iter()
            .filter(|p| p.outlier)
            .map(|p| Circle::new((p.t, p.v), 5, OUTLIER.filled())),
    )?;
    Ok(())
}
