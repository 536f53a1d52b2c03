//! Gait events from the foot markers: the foot's speed over the ground against a threshold
//! scaled by the gait's speed, in the stride that Zeni's extremes find.
//!
//! For each stretch of frames where a foot's heel, toe and the pelvis are tracked:
//! 1. the positions are low-passed (2nd-order Butterworth, zero lag, 6 Hz, as Winter
//!    recommends for gait markers);
//! 2. the walking direction is the pelvis's horizontal velocity (smoothed at 1 Hz), frame by
//!    frame, so a turn or a walk back is followed; on a treadmill (the pelvis stays put) it is
//!    the axis along which the heel swings against the pelvis, pointing the way the heel moves
//!    when it is high (the swing);
//! 3. the ground's velocity is zero over ground and, on a treadmill, the belt's: the heel's
//!    median horizontal velocity while it is low;
//! 4. each stride is found as Zeni et al. (2008) find it: the heel's forward extreme against
//!    the pelvis (strike) and the toe's backward extreme (off);
//! 5. the strike is where the foot's speed over the ground (the lower of the heel's and the
//!    toe's: a forefoot strike is timed by its toe) falls below `STRIKE_K` × the gait's
//!    speed (the heel's mean speed over the ground over the stride centred there), after
//!    the heel's extreme — Ghoussayni et al. (2004) and O'Connor et al. (2007) time contact
//!    from the foot's velocity; scaling the threshold by the speed makes one rule serve
//!    walking and running;
//! 6. the off is where the toe's speed rises through `OFF_K_WALK` × the speed in walking, or
//!    `OFF_K_RUN` × in running, before the toe's backward extreme. Walking and running are
//!    told apart by the duty factor (stance over stride: walking has double support, running
//!    flight), measured from the running rule's events against `RUNNING_DUTY`.
//!
//! Events fall between frames: each is the linear interpolation of the threshold crossing.

use motion_phases::filter::Butterworth;

use super::ends;
use super::feet::{quantile, Feet, V3};
use super::found::{warning, Found};
use super::signal::{crossing, derivative, runs, smooth, STRIKE_K};
use crate::report::CutWarning;

/// The smoothing of the pelvis's velocity for the walking direction (Hz).
const DIRECTION_HZ: f64 = 1.0;
/// The pelvis's median horizontal speed (m/s) under which the subject is on a treadmill.
const TREADMILL_SPEED: f64 = 0.25;
/// Off in walking: the toe's ground speed rises through this fraction of the gait's speed.
const OFF_K_WALK: f64 = 1.0;
/// Off in running.
const OFF_K_RUN: f64 = 0.4;
/// A duty factor below this is running.
const RUNNING_DUTY: f64 = 0.45;
/// A strike's heel or toe is this close (m) to its ground level.
const GROUND_M: f64 = 0.06;
/// Over this gait speed (m/s) a trial without a whole stride is taken as running.
const RUNNING_SPEED: f64 = 2.5;
/// The strike is searched from this long (s) before the heel's extreme …
const STRIKE_BEFORE_S: f64 = 0.05;
/// … to this long after it.
const STRIKE_AFTER_S: f64 = 0.25;
/// The off is searched from this long (s) before the toe's extreme …
const OFF_BEFORE_S: f64 = 0.3;
/// … to this long after it.
const OFF_AFTER_S: f64 = 0.05;

/// The gait the duty factor shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Gait {
    /// Double support: duty factor above [`RUNNING_DUTY`].
    Walking,
    /// Flight phases.
    Running,
}

/// What the markers give.
#[derive(Debug, Clone)]
pub(crate) struct Stance {
    /// The events, both sides, in no particular order.
    pub events: Vec<Found>,
    /// Each side's stances (strike time, off time), for the plates' both-feet check.
    pub stances: [Vec<(f64, f64)>; 2],
    /// What to tell the user.
    pub warnings: Vec<CutWarning>,
}

/// One tracked stretch of one foot, ready for the rules.
struct Stretch {
    /// Its first frame, as an index into the detector's window.
    start: usize,
    /// The heel's and the toe's speed over the ground (m/s).
    heel_speed: Vec<f64>,
    toe_speed: Vec<f64>,
    /// Zeni's signals: heel and toe forward of the pelvis (m).
    heel_ahead: Vec<f64>,
    toe_ahead: Vec<f64>,
    /// The heel's mean speed over the ground over the whole stretch (the gait's speed where
    /// no stride is found, and for telling a run from a walk without one).
    speed: f64,
    /// The frame rate.
    rate: f64,
    /// The ground's velocity (m/s): zero over ground, the belt's on a treadmill.
    ground: [f64; 3],
}

/// The marker events of both feet.
pub(crate) fn detect(feet: &Feet) -> Stance {
    let stretches: Vec<(usize, Stretch)> = (0..2)
        .flat_map(|side| {
            runs(feet, side, true)
                .into_iter()
                .filter_map(move |(a, b)| stretch(feet, side, a, b).map(|s| (side, s)))
        })
        .collect();
    let strikes: Vec<Vec<f64>> = stretches.iter().map(|(_, s)| strikes(s)).collect();
    let offs_run: Vec<Vec<f64>> = stretches.iter().map(|(_, s)| offs(s, OFF_K_RUN)).collect();
    let gait = classify(&stretches, &strikes, &offs_run);
    let k = if gait == Gait::Running {
        OFF_K_RUN
    } else {
        OFF_K_WALK
    };
    let mut times: [[Vec<f64>; 2]; 2] = Default::default();
    let mut grounds: [Vec<(usize, usize, [f64; 3])>; 2] = Default::default();
    for ((side, s), hs) in stretches.iter().zip(&strikes) {
        let time = |x: f64| feet.window.time((feet.window.start + s.start) as f64 + x);
        times[*side][0].extend(hs.iter().map(|&x| time(x)));
        times[*side][1].extend(offs(s, k).iter().map(|&x| time(x)));
        grounds[*side].push((s.start, s.start + s.heel_speed.len(), s.ground));
    }
    let stride = stride_time(&times, gait);
    let mut out = Stance {
        events: Vec::new(),
        stances: [Vec::new(), Vec::new()],
        warnings: Vec::new(),
    };
    for (side, [hs_t, to_t]) in times.iter_mut().enumerate() {
        let rule = ends::Rule {
            off_k: k,
            stride,
            grounds: &grounds[side],
        };
        ends::extend(feet, side, &rule, hs_t, to_t);
        hs_t.retain(|&t| on_the_ground(feet, side, t));
        if feet.heel_only {
            to_t.clear();
        }
        for &t in hs_t.iter() {
            if let Some(&off) = to_t.get(to_t.partition_point(|&o| o <= t)) {
                out.stances[side].push((t, off));
            }
        }
        let event = |strike| {
            move |&t: &f64| Found {
                time_s: t,
                strike,
                side: Some(side),
                plate: None,
            }
        };
        out.events.extend(hs_t.iter().map(event(true)));
        out.events.extend(to_t.iter().map(event(false)));
    }
    for st in &mut out.stances {
        st.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    if feet.heel_only {
        out.warnings.push(warning(
            "no-toe",
            format!(
                "no toe markers (tried {}): the foot strikes come from the heels alone; \
                 foot offs need toe markers (name them with --toe L=A,R=B)",
                super::TOE_NAMES.join(", ")
            ),
        ));
    }
    out
}

/// Whether the foot is on the ground at `t` (a strike's sanity check): its heel or its toe
/// within [`GROUND_M`] of its ground level (the marker's 5th-percentile height); untracked
/// markers do not say no. A strike timed in the air comes from a marker's edge (one coming
/// into view in mid-swing), not from a landing.
fn on_the_ground(feet: &Feet, side: usize, t: f64) -> bool {
    let i = feet.window.index(t).round() as i64 - feet.window.start as i64;
    let foot = &feet.feet[side];
    let at = |track: &[Option<V3>]| usize::try_from(i).ok().and_then(|i| *track.get(i)?);
    let (heel, toe) = (at(&foot.heel), at(&foot.toe));
    if heel.is_none() && toe.is_none() {
        return true;
    }
    [heel, toe]
        .iter()
        .zip(feet.ground[side])
        .any(|(p, g)| p.is_some_and(|p| feet.height(p) - g < GROUND_M))
}

/// The stride time (s): the median spacing of each side's strikes, pooled; without two
/// strikes on a side, a typical stride of the gait.
fn stride_time(times: &[[Vec<f64>; 2]; 2], gait: Gait) -> f64 {
    let mut gaps: Vec<f64> = times
        .iter()
        .flat_map(|[hs, _]| {
            let mut hs = hs.clone();
            hs.sort_by(f64::total_cmp);
            hs.windows(2).map(|w| w[1] - w[0]).collect::<Vec<_>>()
        })
        .collect();
    quantile(&mut gaps, 0.5).unwrap_or(match gait {
        Gait::Walking => 1.1,
        Gait::Running => 0.7,
    })
}

/// The duty factor's verdict: the median over strides of stance ÷ stride, from the strikes
/// and the running rule's offs; without a whole stride, the gait's speed decides.
fn classify(stretches: &[(usize, Stretch)], strikes: &[Vec<f64>], offs: &[Vec<f64>]) -> Gait {
    let mut duty = Vec::new();
    for (hs, to) in strikes.iter().zip(offs) {
        for w in hs.windows(2) {
            let next = to.get(to.partition_point(|&o| o <= w[0]));
            if let Some(&o) = next.filter(|&&o| o < w[1]) {
                duty.push((o - w[0]) / (w[1] - w[0]));
            }
        }
    }
    if duty.is_empty() {
        let fast = stretches.iter().any(|(_, s)| s.speed > RUNNING_SPEED);
        return if fast { Gait::Running } else { Gait::Walking };
    }
    duty.sort_by(f64::total_cmp);
    if duty[duty.len() / 2] < RUNNING_DUTY {
        Gait::Running
    } else {
        Gait::Walking
    }
}

/// The rules' signals over one stretch; `None` when the foot hardly moves.
fn stretch(feet: &Feet, side: usize, a: usize, b: usize) -> Option<Stretch> {
    let rate = feet.window.rate;
    let [h0, h1] = feet.horizontal();
    let heel = smooth(&feet.feet[side].heel, a, b, rate);
    let toe = smooth(&feet.feet[side].toe, a, b, rate);
    let pelvis = smooth(&feet.pelvis, a, b, rate);
    let v = |x: &[Vec<f64>; 3]| [0, 1, 2].map(|k| derivative(&x[k], rate));
    let (vh, vt, vp) = (v(&heel), v(&toe), v(&pelvis));
    let dir = direction(feet, &heel, &pelvis, &vp);
    let ground = if dir.1 {
        belt(feet, &heel, &vh)
    } else {
        [0.0; 3]
    };
    let speed_of = |vel: &[Vec<f64>; 3], i: usize| {
        (0..3)
            .map(|k| (vel[k][i] - ground[k]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let n = b - a;
    let heel_speed: Vec<f64> = (0..n).map(|i| speed_of(&vh, i)).collect();
    let toe_speed: Vec<f64> = (0..n).map(|i| speed_of(&vt, i)).collect();
    let ahead = |x: &[Vec<f64>; 3], i: usize| {
        let d = dir.0[i];
        (x[h0][i] - pelvis[h0][i]) * d[0] + (x[h1][i] - pelvis[h1][i]) * d[1]
    };
    let speed = heel_speed.iter().sum::<f64>() / n as f64;
    (speed > 0.1).then(|| Stretch {
        start: a,
        heel_ahead: (0..n).map(|i| ahead(&heel, i)).collect(),
        toe_ahead: (0..n).map(|i| ahead(&toe, i)).collect(),
        heel_speed,
        toe_speed,
        speed,
        rate,
        ground,
    })
}

/// The walking direction frame by frame (a horizontal unit vector in the two horizontal
/// axes), and whether this is a treadmill.
fn direction(
    feet: &Feet,
    heel: &[Vec<f64>; 3],
    pelvis: &[Vec<f64>; 3],
    vp: &[Vec<f64>; 3],
) -> (Vec<[f64; 2]>, bool) {
    let rate = feet.window.rate;
    let [h0, h1] = feet.horizontal();
    let n = heel[0].len();
    let [v0, v1] = match Butterworth::lowpass(2, DIRECTION_HZ, rate) {
        Some(f) => f.filtfilt_each([&vp[h0][..], &vp[h1][..]]),
        None => [vp[h0].clone(), vp[h1].clone()],
    };
    let mut speeds: Vec<f64> = (0..n).map(|i| v0[i].hypot(v1[i])).collect();
    if quantile(&mut speeds, 0.5).unwrap_or(0.0) >= TREADMILL_SPEED {
        let dir = (0..n)
            .map(|i| {
                let s = v0[i].hypot(v1[i]).max(1e-9);
                [v0[i] / s, v1[i] / s]
            })
            .collect();
        return (dir, false);
    }
    let axis = swing_axis(feet, heel, pelvis);
    (vec![axis; n], true)
}

/// On a treadmill: the principal axis of the heel's horizontal motion against the pelvis,
/// pointing the way the heel moves while it is high.
fn swing_axis(feet: &Feet, heel: &[Vec<f64>; 3], pelvis: &[Vec<f64>; 3]) -> [f64; 2] {
    let [h0, h1] = feet.horizontal();
    let n = heel[0].len();
    let rel: Vec<[f64; 2]> = (0..n)
        .map(|i| [heel[h0][i] - pelvis[h0][i], heel[h1][i] - pelvis[h1][i]])
        .collect();
    let m = [0, 1].map(|k| rel.iter().map(|r| r[k]).sum::<f64>() / n as f64);
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for r in &rel {
        let (x, y) = (r[0] - m[0], r[1] - m[1]);
        sxx += x * x;
        sxy += x * y;
        syy += y * y;
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let mut axis = [angle.cos(), angle.sin()];
    let along: Vec<f64> = rel
        .iter()
        .map(|r| r[0] * axis[0] + r[1] * axis[1])
        .collect();
    let vel = derivative(&along, feet.window.rate);
    let height: Vec<f64> = (0..n).map(|i| feet.up.1 * heel[feet.up.0][i]).collect();
    let hm = height.iter().sum::<f64>() / n as f64;
    let cov: f64 = vel.iter().zip(&height).map(|(v, h)| v * (h - hm)).sum();
    if cov < 0.0 {
        axis = [-axis[0], -axis[1]];
    }
    axis
}

/// The belt's velocity: the heel's median horizontal velocity over the frames where it is in
/// its lowest fifth.
fn belt(feet: &Feet, heel: &[Vec<f64>; 3], vh: &[Vec<f64>; 3]) -> [f64; 3] {
    let height: Vec<f64> = heel[feet.up.0].iter().map(|z| feet.up.1 * z).collect();
    let low = quantile(&mut height.clone(), 0.2).unwrap_or(f64::INFINITY);
    let mut out = [0.0; 3];
    for k in feet.horizontal() {
        let mut v: Vec<f64> = (0..height.len())
            .filter(|&i| height[i] <= low)
            .map(|i| vh[k][i])
            .collect();
        out[k] = quantile(&mut v, 0.5).unwrap_or(0.0);
    }
    out
}

/// The interior local extremes of `x` (maxima; minima of `-x` through `sign`) that stand out:
/// the highest within ±0.15 s and at least a quarter of the signal's range (5th to 95th
/// percentile) above the lowest within ±0.4 s. Fractional positions are not needed: they only anchor the search.
fn extremes(x: &[f64], sign: f64, rate: f64) -> Vec<usize> {
    let n = x.len();
    let y: Vec<f64> = x.iter().map(|v| sign * v).collect();
    // The signal's range, robust to a glitch: from its 5th to its 95th percentile.
    let mut sorted = y.clone();
    let lo = quantile(&mut sorted, 0.05).unwrap_or(0.0);
    let hi = quantile(&mut sorted, 0.95).unwrap_or(0.0);
    let (near, far) = ((0.15 * rate) as usize, (0.4 * rate) as usize);
    (1..n.saturating_sub(1))
        .filter(|&i| y[i] > y[i - 1] && y[i] >= y[i + 1])
        .filter(|&i| {
            let a = i.saturating_sub(near);
            let b = (i + near + 1).min(n);
            y[i..b].iter().all(|&v| v <= y[i]) && y[a..i].iter().all(|&v| v < y[i])
        })
        .filter(|&i| {
            let (fa, fb) = (i.saturating_sub(far), (i + far + 1).min(n));
            let lowest = y[fa..fb].iter().copied().fold(f64::INFINITY, f64::min);
            y[i] - lowest >= 0.25 * (hi - lo)
        })
        .collect()
}

/// The strikes (fractional indices into the stretch): the first fall of the foot's speed
/// (the lower of the heel's and the toe's) through the threshold after each forward extreme
/// of the heel.
fn strikes(s: &Stretch) -> Vec<f64> {
    // The foot lands with whichever of its heel and forefoot comes down first: a forefoot
    // strike's heel keeps moving after the contact, its toe does not.
    let x: Vec<f64> = s
        .heel_speed
        .iter()
        .zip(&s.toe_speed)
        .map(|(h, t)| h.min(*t))
        .collect();
    let r = s.rate;
    let anchors = extremes(&s.heel_ahead, 1.0, r);
    let speed = local_speeds(s, &anchors);
    anchors
        .iter()
        .zip(speed)
        .filter_map(|(&p, v)| {
            let level = STRIKE_K * v;
            let a = p.saturating_sub((STRIKE_BEFORE_S * r) as usize).max(1);
            let b = (p + (STRIKE_AFTER_S * r) as usize).min(x.len() - 1);
            (a..=b)
                .find(|&j| x[j - 1] >= level && x[j] < level)
                .map(|j| crossing(&x, j, level))
        })
        .collect()
}

/// The gait's speed at each anchor: the heel's mean speed over the ground over one stride
/// centred on it (the anchors' median spacing), so that a rest or a change of pace elsewhere
/// in the stretch does not move the thresholds; the stretch's mean without two anchors.
fn local_speeds(s: &Stretch, anchors: &[usize]) -> Vec<f64> {
    let mut gaps: Vec<f64> = anchors.windows(2).map(|w| (w[1] - w[0]) as f64).collect();
    let Some(stride) = quantile(&mut gaps, 0.5) else {
        return vec![s.speed; anchors.len()];
    };
    let n = s.heel_speed.len();
    let mut sum = Vec::with_capacity(n + 1);
    sum.push(0.0);
    for v in &s.heel_speed {
        sum.push(sum.last().copied().unwrap_or(0.0) + v);
    }
    let half = (stride / 2.0) as usize;
    anchors
        .iter()
        .map(|&p| {
            // A whole stride inside the stretch, shifted in from its ends.
            let a = p.saturating_sub(half).min(n.saturating_sub(2 * half));
            let b = (a + 2 * half).min(n);
            if b > a {
                (sum[b] - sum[a]) / (b - a) as f64
            } else {
                s.speed
            }
        })
        .collect()
}

/// The offs: the last rise of the toe's speed through `k` × the speed before each backward
/// extreme of the toe (the window ends shortly after it).
fn offs(s: &Stretch, k: f64) -> Vec<f64> {
    let x = &s.toe_speed;
    let r = s.rate;
    let anchors = extremes(&s.toe_ahead, -1.0, r);
    let speed = local_speeds(s, &anchors);
    anchors
        .iter()
        .zip(speed)
        .filter_map(|(&q, v)| {
            let level = k * v;
            let a = q.saturating_sub((OFF_BEFORE_S * r) as usize).max(1);
            let b = (q + (OFF_AFTER_S * r) as usize).min(x.len() - 1);
            (a..=b)
                .rev()
                .find(|&j| x[j - 1] < level && x[j] >= level)
                .map(|j| crossing(x, j, level))
        })
        .collect()
}
