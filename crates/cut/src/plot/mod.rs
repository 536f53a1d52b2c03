//! The plot of a cut file, drawn with plotters' SVG backend, as SVG or as a PNG rasterised
//! from that SVG by resvg with an embedded font. Three panels, one above the other:
//!
//! - the signal over time (seconds from the file's first frame, so from 0 to the duration)
//!   with the midline or the local thresholds, each boundary as a numbered vertical line (a
//!   tick along the top edge when they are too dense for lines, numbered as often as the
//!   numbers fit), gaps shaded grey and flagged phases shaded orange (`signal`);
//! - the session: each phase's duration and its maximum against the same time axis, flagged
//!   phases and outliers marked, so a whole session reads at a glance (`session`);
//! - every phase resampled to 0–100 %, overlaid, with the mean ± SD band and the outliers
//!   drawn apart in their own colour and named in the legend (`phases`).
//!
//! The boundary marks are the only elements stroked in [`BOUNDARY`], one per boundary, so a
//! reader (or a test) can find them. Tick labels are plain (`1600`, not `1600.0`), with as
//! many decimals as the axis' step needs; other numbers carry 4 significant digits.

mod phases;
mod session;
mod signal;

use std::path::Path;
use std::sync::{Arc, OnceLock};

use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use resvg::{tiny_skia, usvg};

/// The colour of the boundary marks, used for nothing else (`#D62728` in the SVG).
pub const BOUNDARY: RGBColor = RGBColor(0xD6, 0x27, 0x28);
const BOUNDARY_TEXT: RGBColor = RGBColor(0x9A, 0x1B, 0x1C);
const SIGNAL: RGBColor = RGBColor(0x1F, 0x77, 0xB4);
const MIDLINE: RGBColor = RGBColor(0x66, 0x66, 0x66);
const THRESHOLD: RGBColor = RGBColor(0x2C, 0xA0, 0x2C);
const GAP: RGBColor = RGBColor(0xBB, 0xBB, 0xBB);
const FLAGGED: RGBColor = RGBColor(0xFF, 0xBB, 0x78);
/// Flagged phases' marks in the session panel: darker than their shading, to be seen.
const FLAGGED_MARK: RGBColor = RGBColor(0xF0, 0x8C, 0x00);
const PHASE: RGBColor = RGBColor(0x9E, 0xC3, 0xE0);
const MEAN: RGBColor = RGBColor(0x08, 0x30, 0x6B);
const OUTLIER: RGBColor = RGBColor(0xE6, 0x55, 0x0D);

const WIDTH: u32 = 1100;
/// The legend's column, right of every plot area.
const LEGEND: u32 = 230;
const UPPER: u32 = 420;
/// The session panel: two charts (duration, maximum) sharing the time axis.
const SESSION: u32 = 360;
const LOWER: u32 = 380;
/// Every chart's margin and axis areas, the same in each panel so that the time axes of
/// the signal and session panels line up.
const MARGIN: u32 = 12;
const X_LABELS_AREA: u32 = 40;
const Y_LABELS_AREA: u32 = 70;
/// The axis labels' font size (plotters writes 1/1.24 of it as the SVG's font size).
const AXIS_PX: u32 = 15;
/// How many tick labels an axis asks plotters for (its step follows from this).
const TICKS: usize = 10;
/// The PNG's pixels per SVG unit: 2 keeps 11 px labels sharp when zoomed or printed.
const PNG_SCALE: f32 = 2.0;
/// The embedded font's family, which the SVG's `sans-serif` resolves to in the PNG.
const FONT_FAMILY: &str = "DejaVu Sans";

/// The file format of a plot, chosen by the target's extension (or `--plot-format` for a
/// folder of plots).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// SVG text.
    Svg,
    /// A PNG image, the SVG rasterised.
    Png,
}

impl Format {
    /// The format a file named `path` asks for: `.svg` or `.png` (any case); `None` for any
    /// other extension or none.
    pub fn of_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?;
        if ext.eq_ignore_ascii_case("svg") {
            Some(Format::Svg)
        } else if ext.eq_ignore_ascii_case("png") {
            Some(Format::Png)
        } else {
            None
        }
    }

    /// The file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Png => "png",
        }
    }

    /// The file extension, with its dot.
    pub fn dot_extension(self) -> &'static str {
        match self {
            Format::Svg => ".svg",
            Format::Png => ".png",
        }
    }
}

/// One phase as the plot needs it (0-based sample indices).
#[derive(Debug)]
pub(crate) struct PlotPhase {
    pub(crate) phase: usize,
    pub(crate) start: usize,
    pub(crate) end: usize,
    /// The signal's maximum over the phase, when there are statistics.
    pub(crate) max: Option<f64>,
    pub(crate) flagged: bool,
    pub(crate) outlier: bool,
    /// Robust: the local midline and hysteresis half-band the detector used for this phase.
    pub(crate) local: Option<(f64, f64)>,
}

/// Everything drawn.
#[derive(Debug)]
pub(crate) struct PlotInput<'a> {
    pub(crate) title: &'a str,
    pub(crate) units: &'a str,
    /// The signal, one value per sample; NaN is a gap.
    pub(crate) values: &'a [f64],
    /// The signal's sample rate: sample `i` is at `i / rate` seconds from the first frame.
    pub(crate) rate: f64,
    /// The detector's midline, if there is one.
    pub(crate) midline: Option<f64>,
    /// The robust method's local threshold at each boundary (sample, value).
    pub(crate) thresholds: Vec<(usize, f64)>,
    /// The boundary samples, in order.
    pub(crate) boundaries: Vec<usize>,
    pub(crate) phases: Vec<PlotPhase>,
    /// The normalised curves by phase number, and their mean and SD.
    pub(crate) curves: &'a [motion_phases::PhaseComparison],
    pub(crate) mean: &'a [f64],
    pub(crate) sd: &'a [f64],
    /// The other events inside the phases, where they fall in percent
    /// ([`crate::CutReport::event_spread`]).
    pub(crate) events: Vec<crate::EventSpread>,
}

type DrawResult<T> = Result<T, Box<dyn std::error::Error>>;

/// The drawing area of one panel.
type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;

/// A chart: seconds or percent across, a value up.
type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A legend entry: a line, a filled box or a dot of a colour, and its text.
enum Mark {
    Line(RGBAColor, u32),
    Fill(RGBAColor),
    /// A thin upright bar, filled (not stroked) so it is not taken for a boundary mark.
    Bar(RGBAColor),
    /// A filled dot of this radius.
    Dot(RGBAColor, u32),
    /// No mark: the text goes on from the entry above.
    Note,
}

/// A panel's legend entries, in order.
type Legend = Vec<(Mark, String)>;

/// The plot in `format`: SVG text or PNG bytes.
pub(crate) fn render(input: &PlotInput<'_>, format: Format) -> Result<Vec<u8>, String> {
    let svg = svg(input)?;
    match format {
        Format::Svg => Ok(svg.into_bytes()),
        Format::Png => png(&svg),
    }
}

/// Why a report could not be drawn.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The cut had no signal (at events, with no marker): there is nothing to draw.
    #[error("--plot needs a signal: give --marker")]
    NoSignal,
    /// The drawing or the rasterising failed.
    #[error("plot: {0}")]
    Draw(String),
}

impl crate::CutReport {
    /// The plot of the cut in `format` (SVG text or PNG bytes), titled with the report's
    /// `file` name and its signal: the signal with its boundaries and thresholds, the session
    /// (each phase's duration and maximum) and the normalised phases with their mean ± SD.
    ///
    /// # Errors
    /// [`PlotError::NoSignal`] for a cut without a signal; [`PlotError::Draw`].
    pub fn plot(&self, format: Format) -> Result<Vec<u8>, PlotError> {
        let signal = self.samples.as_ref().ok_or(PlotError::NoSignal)?;
        let path = Path::new(&self.file);
        let name = path
            .file_name()
            .map_or_else(|| self.file.clone(), |n| n.to_string_lossy().into_owned());
        let comparison = self.comparison.as_ref();
        let mut boundaries: Vec<usize> = self.phases.iter().map(|p| p.start_sample).collect();
        boundaries.extend(self.phases.last().map(|p| p.end_sample));
        let input = PlotInput {
            title: &format!("{name}: {}", signal.what),
            units: &signal.units,
            values: &signal.values,
            rate: signal.rate,
            midline: self.midline,
            thresholds: self.thresholds.clone(),
            boundaries,
            phases: self
                .phases
                .iter()
                .map(|row| PlotPhase {
                    phase: row.phase,
                    start: row.start_sample,
                    end: row.end_sample,
                    max: row.max,
                    flagged: !row.flags.is_empty(),
                    outlier: row.outlier,
                    local: row.local.as_ref().map(|l| (l.midline, l.band)),
                })
                .collect(),
            curves: comparison.map(|c| c.phases.as_slice()).unwrap_or_default(),
            mean: comparison.map(|c| c.mean.as_slice()).unwrap_or_default(),
            sd: comparison.map(|c| c.sd.as_slice()).unwrap_or_default(),
            events: self.event_spread(),
        };
        render(&input, format).map_err(PlotError::Draw)
    }
}

/// The SVG document.
pub(crate) fn svg(input: &PlotInput<'_>) -> Result<String, String> {
    let mut buf = String::new();
    draw(&mut buf, input).map_err(|e| e.to_string())?;
    Ok(buf)
}

/// The embedded font, loaded once for every plot of a run.
fn fonts() -> Arc<usvg::fontdb::Database> {
    static FONTS: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    FONTS
        .get_or_init(|| {
            let mut db = usvg::fontdb::Database::new();
            db.load_font_data(dejavu::sans::regular().to_vec());
            db.set_sans_serif_family(FONT_FAMILY);
            Arc::new(db)
        })
        .clone()
}

/// Rasterises `svg` to a PNG at [`PNG_SCALE`] on white, with the embedded font only.
fn png(svg: &str) -> Result<Vec<u8>, String> {
    let options = usvg::Options {
        font_family: FONT_FAMILY.to_string(),
        fontdb: fonts(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options).map_err(|e| e.to_string())?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(PNG_SCALE)
        .ok_or("the plot has no size")?;
    let mut pixmap =
        tiny_skia::Pixmap::new(size.width(), size.height()).ok_or("the plot is too large")?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(PNG_SCALE, PNG_SCALE),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| e.to_string())
}

/// The three panels and their legends into `buf`.
fn draw(buf: &mut String, input: &PlotInput<'_>) -> DrawResult<()> {
    let root = SVGBackend::with_string(buf, (WIDTH, UPPER + SESSION + LOWER)).into_drawing_area();
    root.fill(&WHITE)?;
    let (upper, rest) = root.split_vertically(UPPER);
    let (middle, lower) = rest.split_vertically(SESSION);
    let (upper, upper_legend) = upper.split_horizontally(WIDTH - LEGEND);
    let (middle, middle_legend) = middle.split_horizontally(WIDTH - LEGEND);
    let (lower, lower_legend) = lower.split_horizontally(WIDTH - LEGEND);
    legend(&upper_legend, &signal::panel(&upper, input)?)?;
    legend(&middle_legend, &session::panel(&middle, input)?)?;
    legend(&lower_legend, &phases::panel(&lower, input)?)?;
    root.present()?;
    Ok(())
}

/// Draws the legend entries down the column `area`, level with the plot area.
fn legend(area: &Area<'_>, entries: &[(Mark, String)]) -> DrawResult<()> {
    let font = ("sans-serif", 15).into_font();
    for (k, (mark, text)) in entries.iter().enumerate() {
        let y = 60 + 22 * k as i32;
        match mark {
            Mark::Line(c, w) => {
                area.draw(&PathElement::new(vec![(8, y), (36, y)], c.stroke_width(*w)))?
            }
            Mark::Fill(c) => area.draw(&Rectangle::new([(8, y - 6), (36, y + 6)], c.filled()))?,
            Mark::Bar(c) => area.draw(&Rectangle::new([(21, y - 8), (23, y + 8)], c.filled()))?,
            Mark::Dot(c, r) => area.draw(&Circle::new((22, y), *r, c.filled()))?,
            Mark::Note => {}
        }
        area.draw(&Text::new(text.as_str(), (44, y - 7), font.clone()))?;
    }
    Ok(())
}

/// A chart on `area` over `x` × `y` with the caption, and its mesh drawn with plain tick
/// labels and the axis descriptions.
fn chart<'a, 'b>(
    area: &'a Area<'b>,
    caption: Option<&str>,
    (x, y): ((f64, f64), (f64, f64)),
    (x_desc, y_desc): (&str, &str),
) -> DrawResult<Chart<'a, 'b>> {
    let mut builder = ChartBuilder::on(area);
    if let Some(caption) = caption {
        builder.caption(caption, ("sans-serif", 20));
    }
    let mut chart = builder
        .margin(MARGIN)
        .x_label_area_size(X_LABELS_AREA)
        .y_label_area_size(Y_LABELS_AREA)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    let x_decimals = tick_decimals(x);
    let y_decimals = tick_decimals(y);
    let x_format = |v: &f64| tick_label(*v, x_decimals);
    let y_format = |v: &f64| tick_label(*v, y_decimals);
    chart
        .configure_mesh()
        .x_labels(TICKS)
        .y_labels(TICKS)
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .label_style(("sans-serif", AXIS_PX))
        .axis_desc_style(("sans-serif", AXIS_PX))
        .x_desc(x_desc)
        .y_desc(y_desc)
        .light_line_style(WHITE)
        .draw()?;
    Ok(chart)
}

/// How many decimals the tick labels of an axis over `lo..hi` need: the fewest that write
/// every tick plotters draws exactly (0 for steps of 1 or more, 1 for 0.5, 2 for 0.25, …).
fn tick_decimals((lo, hi): (f64, f64)) -> usize {
    let keys = RangedCoordf64::from(lo..hi).key_points(TICKS);
    (0..=9)
        .find(|&d| {
            let scale = 10f64.powi(d as i32);
            keys.iter()
                .all(|&k| ((k * scale).round() / scale - k).abs() <= 1e-9 * k.abs().max(1.0))
        })
        .unwrap_or(9)
}

/// A tick label with `decimals` decimals, never `-0`.
fn tick_label(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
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

/// Sample `i`'s time in seconds from the file's first frame (that frame is time 0).
fn time(input: &PlotInput<'_>, i: usize) -> f64 {
    i as f64 / input.rate
}

/// The time axis of the signal and session panels: the whole signal, from 0 to its
/// duration (at least one sample long).
fn time_span(input: &PlotInput<'_>) -> (f64, f64) {
    let last = time(input, input.values.len().saturating_sub(1));
    (0.0, last.max(1.0 / input.rate))
}

/// `n` and a noun, singular for 1: `1 phase`, `9 phases`.
fn count(n: usize, one: &str, many: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {many}")
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_have_the_decimals_their_step_needs() {
        assert_eq!(tick_decimals((0.0, 1600.0)), 0);
        assert_eq!(tick_label(1600.0, tick_decimals((0.0, 1600.0))), "1600");
        assert_eq!(tick_decimals((0.0, 0.8)), 1);
        assert_eq!(tick_decimals((0.52, 0.79)), 2);
        assert_eq!(tick_label(-0.0001, 2), "0.00");
        assert_eq!(tick_label(-0.25, 2), "-0.25");
    }

    #[test]
    fn other_numbers_have_4_significant_digits() {
        assert_eq!(crate::numbers::fmt(0.79123), "0.7912");
        assert_eq!(crate::numbers::fmt(12.3456), "12.35");
        assert_eq!(crate::numbers::fmt(1600.4), "1600");
        assert_eq!(crate::numbers::fmt(123456.0), "123456");
        assert_eq!(crate::numbers::fmt(0.0), "0");
        assert_eq!(crate::numbers::fmt(-2.0), "-2.000");
    }

    #[test]
    fn the_extension_chooses_the_format() {
        assert_eq!(Format::of_path(Path::new("a/p.svg")), Some(Format::Svg));
        assert_eq!(Format::of_path(Path::new("p.PNG")), Some(Format::Png));
        assert_eq!(Format::of_path(Path::new("p.pdf")), None);
        assert_eq!(Format::of_path(Path::new("plots")), None);
    }
}
