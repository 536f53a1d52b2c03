//! The events at the ends of a walk, where Zeni's extremes find no stride: a subject who
//! starts from standing or stops, and a pelvis that is lost before the feet are.
//!
//! Zeni's extremes need the pelvis and a stride on both sides of them, so the first off of a
//! foot that starts from rest and the last strike of a foot that comes to rest (with the off
//! before it, when the pelvis is gone) are often missed. Here each foot's swings are found
//! from its own speed over the ground, with the heel and toe alone:
//! - a swing is a stretch where the foot's speed (the lower of the heel's and the toe's, as
//!   for the strikes) is over [`STRIKE_K`] × the gait's speed, peaking over [`SWING_K`] × it
//!   and lasting at least [`MIN_SWING_S`];
//! - its strike is where that speed falls back through the strike level, if the foot then
//!   stays below it for [`REST_S`] (it has come to rest, not slowed in mid-swing);
//! - its off is where the toe's speed rises through the off level of the gait before the
//!   swing's peak, if the foot was at rest for [`REST_S`] before the swing.
//!
//! The gait's speed is the heel's mean speed over the ground over the stride next to the
//! side's events: the last stride before them for the end, the first after them for the
//! start, so a stopping subject's slowing does not make the threshold meaningless. Only
//! events before the side's first event found by the stride rules, or after its last, are
//! added, and none within [`SAME_S`] of one of the same label.

use super::feet::{quantile, Feet};
use super::signal::{crossing, derivative, runs, smooth, STRIKE_K};

/// A swing's foot speed peaks over this fraction of the gait's speed.
const SWING_K: f64 = 1.0;
/// A swing lasts at least this long (s).
const MIN_SWING_S: f64 = 0.12;
/// The foot is at rest (below the strike level) this long (s) after its strike, and before
/// its off.
const REST_S: f64 = 0.1;
/// A final strike's heel is down when it is this close (m) to its height at rest.
const LAND_M: f64 = 0.003;
/// An event this close (s) to one of the same label found already is that one.
const SAME_S: f64 = 0.25;

/// What the stride rules give the end rules.
pub(super) struct Rule<'a> {
    /// The off's level, as a fraction of the gait's speed (walking or running).
    pub off_k: f64,
    /// The stride time (s).
    pub stride: f64,
    /// The side's stretches (window frame indices `a..b`) with their ground velocity.
    pub grounds: &'a [(usize, usize, [f64; 3])],
}

/// One tracked stretch of one foot, pelvis or not.
struct Foot {
    /// The heel's speed and the foot's (the lower of heel and toe) and the toe's (m/s).
    heel: Vec<f64>,
    foot: Vec<f64>,
    /// The heel's height (m, low-passed).
    height: Vec<f64>,
    toe: Vec<f64>,
    /// The frame rate.
    rate: f64,
}

/// Adds the side's end events (times on the file's clock) to its `strikes` and `offs`.
pub(super) fn extend(
    feet: &Feet,
    side: usize,
    rule: &Rule<'_>,
    strikes: &mut Vec<f64>,
    offs: &mut Vec<f64>,
) {
    let all = strikes.iter().chain(offs.iter());
    let first = all.clone().copied().fold(f64::INFINITY, f64::min);
    let last = all.copied().fold(f64::NEG_INFINITY, f64::max);
    if !first.is_finite() {
        return;
    }
    let mut new: Vec<(f64, bool)> = Vec::new();
    for (a, b) in runs(feet, side, false) {
        let Some(foot) = foot(feet, side, a, b, rule) else {
            continue;
        };
        let time = |x: f64| feet.window.time((feet.window.start + a) as f64 + x);
        let index = |t: f64| feet.window.index(t) - (feet.window.start + a) as f64;
        let stride = rule.stride * foot.rate;
        for (at, end) in [(first, false), (last, true)] {
            let i = index(at);
            let (from, to) = if end {
                (i - stride, i)
            } else {
                (i, i + stride)
            };
            let Some(v) = foot.mean_heel(from, to) else {
                continue;
            };
            for (t, strike) in foot.events(v, rule.off_k, stride) {
                let t = time(t);
                if (end && t > last) || (!end && t < first) {
                    new.push((t, strike));
                }
            }
        }
    }
    for (t, strike) in new {
        let same = if strike { &mut *strikes } else { &mut *offs };
        if same.iter().all(|&s| (s - t).abs() > SAME_S) {
            same.push(t);
        }
    }
}

/// The foot's speeds over `a..b`; `None` without a stretch of the stride rules to take the
/// ground's velocity from.
fn foot(feet: &Feet, side: usize, a: usize, b: usize, rule: &Rule<'_>) -> Option<Foot> {
    let overlap = |&&(s, e, _): &&(usize, usize, [f64; 3])| e.min(b).saturating_sub(s.max(a));
    let ground = rule.grounds.iter().max_by_key(overlap)?.2;
    let rate = feet.window.rate;
    let speed = |track| {
        let x = smooth(track, a, b, rate);
        let v = [0, 1, 2].map(|k| derivative(&x[k], rate));
        (0..b - a)
            .map(|i| {
                (0..3)
                    .map(|k| (v[k][i] - ground[k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .collect::<Vec<f64>>()
    };
    let heel = speed(&feet.feet[side].heel);
    let height = smooth(&feet.feet[side].heel, a, b, rate)[feet.up.0]
        .iter()
        .map(|z| feet.up.1 * z)
        .collect();
    let toe = speed(&feet.feet[side].toe);
    let foot = heel.iter().zip(&toe).map(|(h, t)| h.min(*t)).collect();
    Some(Foot {
        height,
        heel,
        foot,
        toe,
        rate,
    })
}

impl Foot {
    /// The heel's mean speed over the fractional indices `from..to`, clipped to the stretch;
    /// `None` when less than half a stride of it is inside.
    fn mean_heel(&self, from: f64, to: f64) -> Option<f64> {
        let n = self.heel.len() as f64;
        let (a, b) = (from.clamp(0.0, n) as usize, to.clamp(0.0, n) as usize);
        let v = &self.heel[a..b.max(a)];
        (v.len() as f64 >= 0.5 * (to - from)).then(|| v.iter().sum::<f64>() / v.len() as f64)
    }

    /// The strikes and offs (fractional indices, strike or not) of the swings, found with the
    /// gait's speed `v`. The off's level is `off_k` × the lower of `v` and the swing's own
    /// speed (the heel's path over the swing per `stride` frames): a starting or stopping
    /// step is short and its toe leaves the ground slowly.
    fn events(&self, v: f64, off_k: f64, stride: f64) -> Vec<(f64, bool)> {
        let (x, n) = (&self.foot, self.foot.len());
        let rest = (REST_S * self.rate).ceil() as usize;
        let still =
            |a: usize, b: usize, low: f64| a < b && b <= n && x[a..b].iter().all(|&s| s < low);
        let mut out = Vec::new();
        let mut i = 1;
        while i < n {
            if !(x[i - 1] <= STRIKE_K * v && x[i] > STRIKE_K * v) {
                i += 1;
                continue;
            }
            let up = i;
            while i < n && x[i] > STRIKE_K * v {
                i += 1;
            }
            let peak = (up..i).max_by(|&a, &b| x[a].total_cmp(&x[b])).unwrap_or(up);
            let long = (i - up) as f64 >= MIN_SWING_S * self.rate;
            // A swing that the record's end cuts short may not have peaked yet: still
            // speeding up at the end and past the off's level is enough; its own speed is
            // not known, so the off's level is the gait's.
            let cut = i == n && peak + 2 >= n && x[peak] > off_k * v;
            if !(long && (x[peak] > SWING_K * v || cut)) {
                continue;
            }
            let path = self.heel[up..i].iter().sum::<f64>() / stride;
            let step = if cut { v } else { v.min(path) };
            let low = STRIKE_K * v;
            if up >= rest && still(up - rest, up, low) {
                if let Some(j) = self.off(up, peak, off_k * step) {
                    out.push((j, false));
                }
            }
            let land = (peak + 1..n).find(|&j| x[j - 1] >= low && x[j] < low);
            if let Some(j) = land.filter(|&j| still(j, j + rest, low)) {
                out.push((
                    self.landed(peak, j, rest).unwrap_or(crossing(x, j, low)),
                    true,
                ));
            }
        }
        out
    }

    /// Where the heel, coming down from the swing that peaks at `peak`, first gets within
    /// [`LAND_M`] of its height over the rest that starts at `j` (`rest` frames long): the
    /// strike, if it comes before the speed's fall at `j` (a final step's heel may come down
    /// while still sliding forward).
    fn landed(&self, peak: usize, j: usize, rest: usize) -> Option<f64> {
        let h = &self.height;
        let mut resting = h[j..(j + rest).min(h.len())].to_vec();
        let level = quantile(&mut resting, 0.5)? + LAND_M;
        (peak.max(1)..j)
            .find(|&k| h[k - 1] > level && h[k] <= level)
            .map(|k| crossing(h, k, level))
    }

    /// The off of the swing that rises at `up` and peaks at `peak`: the last rise of the toe's
    /// speed through `level` between a rest's length before `up` and the peak.
    fn off(&self, up: usize, peak: usize, level: f64) -> Option<f64> {
        let x = &self.toe;
        let a = up.saturating_sub((REST_S * self.rate) as usize).max(1);
        (a..=peak)
            .rev()
            .find(|&j| x[j - 1] < level && x[j] >= level)
            .map(|j| crossing(x, j, level))
    }
}
