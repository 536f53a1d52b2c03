//! A small SVG plot of a segmented signal: the signal, the midline, and each boundary.

use std::fmt::Write as _;

use motion_phases::Segmentation;

const W: f64 = 1000.0;
const H: f64 = 320.0;
const PAD_L: f64 = 70.0;
const PAD_R: f64 = 20.0;
const PAD_T: f64 = 30.0;
const PAD_B: f64 = 40.0;

/// Draws `values` (NaN = gap) with the midline and the boundaries of `seg`; frame numbers on
/// the x axis start at `first`.
pub fn svg(values: &[f64], seg: &Segmentation, first: u64, title: &str, units: &str) -> String {
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (lo, hi) = if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (0.0, 1.0)
    };
    let n = values.len().max(2) as f64;
    let x = |i: f64| PAD_L + (W - PAD_L - PAD_R) * i / (n - 1.0);
    let y = |v: f64| PAD_T + (H - PAD_T - PAD_B) * (1.0 - (v - lo) / (hi - lo));
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{W}" height="{H}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{PAD_L}" y="18">{} — {} phases</text>"#,
        escape(title),
        seg.phases.len()
    );
    // Axes with the value range and the frame range.
    let _ = writeln!(
        s,
        r##"<path d="M{PAD_L},{PAD_T} V{} H{}" stroke="#444" fill="none"/>"##,
        H - PAD_B,
        W - PAD_R
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="end">{hi:.0}</text>"#,
        PAD_L - 5.0,
        PAD_T + 4.0
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="end">{lo:.0}</text>"#,
        PAD_L - 5.0,
        H - PAD_B
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="end">{}</text>"#,
        PAD_L - 5.0,
        H / 2.0,
        escape(units)
    );
    let _ = writeln!(
        s,
        r#"<text x="{PAD_L}" y="{}">frame {first}</text>"#,
        H - PAD_B + 16.0
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="end">frame {}</text>"#,
        W - PAD_R,
        H - PAD_B + 16.0,
        first + values.len().saturating_sub(1) as u64
    );
    // The signal, broken at gaps.
    let mut d = String::new();
    let mut pen = false;
    for (i, v) in values.iter().enumerate() {
        if v.is_finite() {
            let _ = write!(
                d,
                "{}{:.1},{:.1} ",
                if pen { "L" } else { "M" },
                x(i as f64),
                y(*v)
            );
            pen = true;
        } else {
            pen = false;
        }
    }
    let _ = writeln!(
        s,
        r##"<path d="{d}" stroke="#1f77b4" stroke-width="1.2" fill="none"/>"##
    );
    if seg.midline.is_finite() && seg.midline >= lo && seg.midline <= hi {
        let _ = writeln!(
            s,
            r##"<line x1="{PAD_L}" x2="{}" y1="{m:.1}" y2="{m:.1}" stroke="#888" stroke-dasharray="5,4"/>"##,
            W - PAD_R,
            m = y(seg.midline)
        );
    }
    for b in &seg.boundaries {
        let bx = x(b.index as f64);
        let _ = writeln!(
            s,
            r##"<line x1="{bx:.1}" x2="{bx:.1}" y1="{PAD_T}" y2="{}" stroke="#d62728" stroke-width="1"/>"##,
            H - PAD_B
        );
    }
    for p in &seg.phases {
        let mx = x((p.start + p.end) as f64 / 2.0);
        let _ = writeln!(
            s,
            r#"<text x="{mx:.1}" y="{}" text-anchor="middle">{}</text>"#,
            PAD_T + 12.0,
            p.phase
        );
    }
    s.push_str("</svg>\n");
    s
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
