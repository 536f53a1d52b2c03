//! Draws the README's gait-events picture: each foot's heel and toe height over time, the
//! force plates' contacts shaded, and the events `c3d_cut::events::detect::gait` finds (solid
//! lines for strikes, dashed for offs; plate events dark, marker events light).
//!
//! `cargo run --example gait_events_plot -- FILE.c3d OUT.png [SECONDS]` (the first SECONDS of
//! the file, 6 by default).

use std::error::Error;

use c3d_cut::events::detect::{
    gait, Detector, GaitOptions, FOOT_STRIKE, HEEL_NAMES, PELVIS_NAMES, PELVIS_PAIRS, TOE_NAMES,
};
use plotters::prelude::*;
use resvg::{tiny_skia, usvg};

const SIDES: [&str; 2] = ["Left", "Right"];
const HEEL: RGBColor = RGBColor(0x1F, 0x77, 0xB4);
const TOE: RGBColor = RGBColor(0xFF, 0x7F, 0x0E);
const PLATE: RGBColor = RGBColor(0x2C, 0xA0, 0x2C);
const MARKERS: RGBColor = RGBColor(0x94, 0x67, 0xBD);

/// A point's height (up axis `up`, metres) per frame, `None` where it is not tracked.
fn heights(file: &c3d::C3dFile<'_>, i: usize, up: usize, scale: f64) -> Vec<Option<f64>> {
    file.trajectory(i)
        .into_iter()
        .map(|p| p.map(|v| f64::from(v[up]) * scale))
        .collect()
}

/// The first of `names` (with `R` for `L` on the right side) the file has.
fn find(file: &c3d::C3dFile<'_>, names: &[&str], side: usize) -> Option<usize> {
    names.iter().find_map(|n| {
        let n = if side == 0 {
            n.to_string()
        } else {
            format!("R{}", &n[1..])
        };
        file.point_index(&n)
    })
}

/// The vertical axis: the one along which the pelvis stands farthest above the left heel.
fn up_axis(file: &c3d::C3dFile<'_>, heel: usize) -> usize {
    let pelvis = PELVIS_NAMES
        .iter()
        .find_map(|n| file.point_index(n))
        .or_else(|| PELVIS_PAIRS.iter().find_map(|[l, _]| file.point_index(l)));
    let Some(p) = pelvis else { return 2 };
    let mut sum = [0.0f64; 3];
    for (a, b) in file.trajectory(p).iter().zip(file.trajectory(heel)) {
        if let (Some(a), Some(b)) = (a, b) {
            (0..3).for_each(|k| sum[k] += f64::from(a[k] - b[k]));
        }
    }
    (0..3)
        .max_by(|&a, &b| sum[a].abs().total_cmp(&sum[b].abs()))
        .unwrap_or(2)
}

/// One foot's panel: heel and toe heights, its plate contacts, its events.
fn panel(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    side: usize,
    curves: [&[Option<f64>]; 2],
    found: &c3d_cut::events::detect::Detection,
    time: &dyn Fn(usize) -> f64,
    seconds: f64,
) -> Result<(), Box<dyn Error>> {
    let top = curves
        .iter()
        .flat_map(|c| c.iter().flatten())
        .fold(0.0f64, |a, &b| a.max(b));
    let mut chart = ChartBuilder::on(area)
        .caption(format!("{} foot", SIDES[side]), ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..seconds, 0.0..top * 1.55)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("height (m)")
        .label_style(("sans-serif", 14))
        .light_line_style(WHITE)
        .draw()?;
    let mine: Vec<_> = found
        .events
        .iter()
        .filter(|e| e.context == SIDES[side])
        .collect();
    let strikes = mine
        .iter()
        .filter(|e| e.detector == Detector::Plate && e.label == FOOT_STRIKE);
    for (k, e) in strikes.enumerate() {
        let off = mine
            .iter()
            .find(|o| o.plate == e.plate && o.label != FOOT_STRIKE && o.time_s > e.time_s);
        let end = off.map_or(seconds, |o| o.time_s);
        let shade = chart.draw_series([Rectangle::new(
            [(e.time_s, 0.0), (end, top * 1.55)],
            PLATE.mix(0.15).filled(),
        )])?;
        if k == 0 {
            shade.label("plate contact").legend(|(x, y)| {
                Rectangle::new([(x, y - 5), (x + 16, y + 5)], PLATE.mix(0.3).filled())
            });
        }
    }
    for (curve, colour, name) in [(curves[0], HEEL, "heel"), (curves[1], TOE, "toe")] {
        let points: Vec<(f64, f64)> = curve
            .iter()
            .enumerate()
            .filter_map(|(i, h)| h.map(|h| (time(i), h)))
            .filter(|(t, _)| *t <= seconds)
            .collect();
        chart
            .draw_series(LineSeries::new(points, colour.stroke_width(2)))?
            .label(name)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2)));
    }
    for e in mine.iter().filter(|e| e.time_s <= seconds) {
        let colour = if e.detector == Detector::Plate {
            PLATE
        } else {
            MARKERS
        };
        let style = colour.stroke_width(if e.label == FOOT_STRIKE { 3 } else { 2 });
        let line = [(e.time_s, 0.0), (e.time_s, top * 1.55)];
        if e.label == FOOT_STRIKE {
            chart.draw_series([PathElement::new(line, style)])?;
        } else {
            chart.draw_series(DashedLineSeries::new(line, 6, 4, style))?;
        }
    }
    chart
        .draw_series([PathElement::new(
            [(0.0, 0.0), (0.0, 0.0)],
            PLATE.stroke_width(3),
        )])?
        .label("strike (solid) / off (dashed): plate")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], PLATE.stroke_width(3)));
    chart
        .draw_series([PathElement::new(
            [(0.0, 0.0), (0.0, 0.0)],
            MARKERS.stroke_width(3),
        )])?
        .label("strike / off: markers")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], MARKERS.stroke_width(3)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.mix(0.3))
        .label_font(("sans-serif", 13))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

/// The SVG rasterised with the DejaVu font.
fn png(svg: &str) -> Result<Vec<u8>, Box<dyn Error>> {
    let mut db = usvg::fontdb::Database::new();
    db.load_font_data(dejavu::sans::regular().to_vec());
    db.set_sans_serif_family("DejaVu Sans");
    let options = usvg::Options {
        font_family: "DejaVu Sans".into(),
        fontdb: std::sync::Arc::new(db),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options)?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).ok_or("too large")?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(1.0, 1.0),
        &mut pixmap.as_mut(),
    );
    Ok(pixmap.encode_png()?)
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [input, out, rest @ ..] = args.as_slice() else {
        return Err("usage: gait_events_plot FILE.c3d OUT.png [SECONDS]".into());
    };
    let seconds: f64 = rest.first().map_or(Ok(6.0), |s| s.parse())?;
    let data = c3d::FileData::open(input)?;
    let file = data.parse()?;
    let found = gait(&file, &GaitOptions::default())?;
    let scale = if file.point_info().units.trim() == "m" {
        1.0
    } else {
        0.001
    };
    let heel0 = find(&file, &HEEL_NAMES, 0).ok_or("no heel")?;
    let up = up_axis(&file, heel0);
    let clock = file.clock();
    let first = file.first_frame();
    let time = move |i: usize| clock.time(first + i as i64);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1100, 720)).into_drawing_area();
        root.fill(&WHITE)?;
        let name = std::path::Path::new(input)
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let root = root.titled(&format!("{name}: gait events (auto)"), ("sans-serif", 22))?;
        let halves = root.split_evenly((2, 1));
        for (side, area) in halves.iter().enumerate() {
            let heel = heights(
                &file,
                find(&file, &HEEL_NAMES, side).ok_or("no heel")?,
                up,
                scale,
            );
            let toe = heights(
                &file,
                find(&file, &TOE_NAMES, side).ok_or("no toe")?,
                up,
                scale,
            );
            panel(area, side, [&heel, &toe], &found, &time, seconds)?;
        }
        root.present()?;
    }
    std::fs::write(out, png(&svg)?)?;
    println!("{out}: {} events", found.events.len());
    Ok(())
}
