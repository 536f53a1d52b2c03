//! The signals the marker rules share: the tracked stretches of a foot, the low-passed
//! positions, their derivative, a threshold crossing between frames, and the strike's level.
//! A leaf below the stride rules (`markers`) and the end rules (`ends`).

use motion_phases::filter::Butterworth;

use super::feet::{Feet, V3};

/// Gaps in a marker up to this long (s) are bridged linearly.
pub(super) const MAX_GAP_S: f64 = 0.1;
/// A tracked stretch shorter than this (s) gives no events.
pub(super) const MIN_RUN_S: f64 = 0.5;
/// Strike: the heel's ground speed falls below this fraction of the gait's speed.
pub(super) const STRIKE_K: f64 = 0.4;
/// The low-pass cutoff for the positions (Hz).
pub(super) const CUTOFF_HZ: f64 = 6.0;

/// The stretches (window frame indices `a..b`) where the side's heel and toe and (with
/// `pelvis`) the pelvis are tracked, short gaps bridged.
pub(super) fn runs(feet: &Feet, side: usize, pelvis: bool) -> Vec<(usize, usize)> {
    let foot = &feet.feet[side];
    let n = feet.pelvis.len();
    let ok: Vec<bool> = (0..n)
        .map(|i| {
            foot.heel[i].is_some() && foot.toe[i].is_some() && (!pelvis || feet.pelvis[i].is_some())
        })
        .collect();
    let max_gap = (MAX_GAP_S * feet.window.rate).round() as usize;
    let min_run = ((MIN_RUN_S * feet.window.rate).ceil() as usize).max(8);
    let mut out: Vec<(usize, usize)> = Vec::new();
    let mut i = 0;
    while i < n {
        if !ok[i] {
            i += 1;
            continue;
        }
        let a = i;
        while i < n && ok[i] {
            i += 1;
        }
        match out.last_mut() {
            Some(last) if a - last.1 <= max_gap => last.1 = i,
            _ => out.push((a, i)),
        }
    }
    out.retain(|(a, b)| b - a >= min_run);
    out
}

/// One coordinate of a track over `a..b`, gaps filled linearly (the ends are tracked).
fn column(track: &[Option<V3>], a: usize, b: usize, k: usize) -> Vec<f64> {
    let mut out: Vec<f64> = track[a..b]
        .iter()
        .map(|p| p.map_or(f64::NAN, |v| v[k]))
        .collect();
    let mut last = 0;
    for i in 1..out.len() {
        if out[i].is_nan() {
            continue;
        }
        if i - last > 1 {
            let (x0, x1) = (out[last], out[i]);
            for (j, v) in out.iter_mut().enumerate().take(i).skip(last + 1) {
                *v = x0 + (x1 - x0) * (j - last) as f64 / (i - last) as f64;
            }
        }
        last = i;
    }
    out
}

/// A track over `a..b` as three low-passed columns.
pub(super) fn smooth(track: &[Option<V3>], a: usize, b: usize, rate: f64) -> [Vec<f64>; 3] {
    let filter = Butterworth::lowpass(2, CUTOFF_HZ.min(0.4 * rate), rate);
    let x = [0, 1, 2].map(|k| column(track, a, b, k));
    match filter {
        Some(f) => f.filtfilt_each([&x[0][..], &x[1][..], &x[2][..]]),
        None => x,
    }
}

/// The derivative (central differences) times `rate`.
pub(super) fn derivative(x: &[f64], rate: f64) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            if b > a {
                (x[b] - x[a]) * rate / (b - a) as f64
            } else {
                0.0
            }
        })
        .collect()
}

/// Where `x` crosses `level` between samples `j - 1` and `j`, as a fractional index.
pub(super) fn crossing(x: &[f64], j: usize, level: f64) -> f64 {
    let (a, b) = (x[j - 1], x[j]);
    if (b - a).abs() < 1e-12 {
        j as f64
    } else {
        (j - 1) as f64 + ((level - a) / (b - a)).clamp(0.0, 1.0)
    }
}
