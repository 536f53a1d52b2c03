//! Gait events from the force plates: each contact's threshold crossings, the foot over its
//! centre of pressure, and the checks that make a contact one foot's whole stance.

use c3d::forces::{self, CopThreshold, ForceOptions, Outputs};

use super::feet::{Feet, V3};
use super::found::{warning, Found};
use super::markers::Stance;
use super::options::GaitOptions;
use crate::report::CutWarning;

/// The shortest contact (s): shorter ones are taps or noise.
const MIN_CONTACT_S: f64 = 0.080;
/// The baseline is estimated from windows this long (s).
const BASELINE_WINDOW_S: f64 = 0.050;
/// The unloaded samples are those farther than this (s) from any load over the threshold.
const UNLOADED_MARGIN_S: f64 = 0.050;
/// A baseline larger than this (N) is a load, not an offset: it is not removed.
const MAX_BASELINE_N: f64 = 100.0;
/// The side is read from the COP over this first fraction of the contact.
const EARLY: f64 = 0.2;
/// A foot farther than this (m) from the COP is not the one on the plate.
const SIDE_MAX_M: f64 = 0.15;
/// A contact longer than this × the file's median contact merges two stances.
const MERGED: f64 = 1.2;
/// A marker within this (m) of its lowest height is down on the ground.
const LOW_M: f64 = 0.020;
/// The plate's corners grown by this fraction for the foot-on-plate checks.
const GROW: f64 = 0.05;
/// The other foot must stand on the plate this long (s) during the contact to be on it too.
const OVERLAP_S: f64 = 0.040;

/// One plate's signal, in seconds and metres.
#[derive(Debug, Clone)]
pub(crate) struct Plate {
    /// FORCE_PLATFORM's number, 1-based.
    pub number: usize,
    /// The corners, in metres, in the lab frame.
    pub corners: [V3; 4],
    /// |F| with the baseline removed, per analog sample.
    pub magnitude: Vec<f64>,
    /// The COP, per analog sample, in POINT:UNITS: times [`Plate::scale`] in metres.
    pub cop: Vec<Option<V3>>,
    /// Metres per POINT:UNITS.
    pub scale: f64,
    /// The time of sample 0 on the file's clock, and the analog rate.
    pub t0: f64,
    /// Samples per second.
    pub rate: f64,
}

/// One contact: a stretch of samples over the threshold, at least [`MIN_CONTACT_S`] long.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Contact {
    /// Index into the plates.
    pub plate: usize,
    /// The strike's time, `None` when the contact was on at the first sample.
    pub on: Option<f64>,
    /// The off's time, `None` when it was still on at the last sample.
    pub off: Option<f64>,
    /// The first and one past the last sample over the threshold.
    pub samples: (usize, usize),
}

/// The plates and their contacts.
#[derive(Debug, Clone)]
pub(crate) struct Contacts {
    /// The usable plates.
    pub plates: Vec<Plate>,
    /// Every contact, plate by plate.
    pub contacts: Vec<Contact>,
}

/// The file's plates and their contacts; `Err` with why there are none.
pub(crate) fn contacts(
    file: &c3d::C3dFile<'_>,
    options: &GaitOptions,
    warnings: &mut Vec<CutWarning>,
) -> Result<Contacts, String> {
    let asked = ForceOptions {
        // The window's frames that the file has (a window partly past the file's end is
        // the part inside, as for the markers).
        frames: options.frames.as_ref().map(|r| {
            let (f0, f1) = (file.first_frame(), file.last_frame());
            (*r.start()).max(f0)..=(*r.end()).min(f1)
        }),
        cop_threshold: CopThreshold::Newtons(options.threshold_n),
        // The moments are not needed: an hour of two plates at 1000 Hz is 170 MB of each.
        outputs: Outputs::FORCE_AND_COP,
        ..ForceOptions::default()
    };
    let forces = match forces::compute(file, &asked) {
        Ok(f) => f,
        Err(e) => {
            // Plates the file describes but that cannot be computed: said, not silent.
            warnings.push(warning(
                "force-plate",
                format!("the force plates are not used: {e}"),
            ));
            return Err(e.to_string());
        }
    };
    if forces.plates.is_empty() {
        return Err("the file has no force plates (FORCE_PLATFORM:USED is 0)".into());
    }
    for w in &forces.warnings {
        warnings.push(warning(w.code.as_str(), w.message.clone()));
    }
    let scale = super::feet::metres(&forces.units);
    let clock = file.clock();
    let t0 = clock.sample_time(forces.first_frame, 0, forces.samples_per_frame, forces.rate);
    let (rate, threshold) = (forces.rate, options.threshold_n);
    let plates: Vec<Plate> = forces
        .plates
        .into_iter()
        .map(|p| {
            let (magnitude, w) = magnitude(&p.force, rate, threshold, p.plate.number);
            warnings.extend(w);
            // The COPs are taken over, not copied (an hour of two plates at 1000 Hz is
            // 230 MB of them), and scaled to metres where they are used.
            Plate {
                number: p.plate.number,
                corners: p.plate.corners.map(|c| c.map(|v| v * scale)),
                magnitude,
                cop: p.cop,
                scale,
                t0,
                rate,
            }
        })
        .collect();
    let contacts = plates
        .iter()
        .enumerate()
        .flat_map(|(k, p)| {
            crossings(p, options.threshold_n)
                .into_iter()
                .map(move |c| Contact { plate: k, ..c })
        })
        .collect();
    Ok(Contacts { plates, contacts })
}

/// |F − baseline| per sample. The baseline is the plate's mean force where it is unloaded:
/// over the samples farther than [`UNLOADED_MARGIN_S`] from any stretch over the threshold,
/// those stretches found against a first estimate ([`quiet_force`]), so that a plate reading
/// 20 N unloaded still crosses the threshold where a foot lands.
fn magnitude(
    force: &[[f64; 3]],
    rate: f64,
    threshold: f64,
    number: usize,
) -> (Vec<f64>, Option<CutWarning>) {
    let first = quiet_force(force, rate);
    if norm(first) > MAX_BASELINE_N {
        let w = warning(
            "plate-baseline",
            format!(
                "plate {number}: the unloaded force reads {:.0} N, more than {MAX_BASELINE_N} N: \
                 taken as a load and not removed",
                norm(first)
            ),
        );
        return (minus(force, [0.0; 3]), Some(w));
    }
    let near = near_load(
        &minus(force, first),
        threshold,
        (UNLOADED_MARGIN_S * rate).ceil() as usize,
    );
    let unloaded = |(f, &n): &(&V3, &bool)| !n && f.iter().all(|v| v.is_finite());
    let count = force.iter().zip(&near).filter(unloaded).count();
    let b = if count >= (force.len() / 10).max(10) {
        let samples = force.iter().zip(&near).filter(unloaded).map(|(f, _)| f);
        super::feet::mean_of(samples, count)
    } else {
        first
    };
    (minus(force, b), None)
}

/// Whether each sample is within `margin` samples of one at or over `threshold`: each
/// stretch over it grown by the margin on both sides, in one pass.
fn near_load(magnitude: &[f64], threshold: f64, margin: usize) -> Vec<bool> {
    let n = magnitude.len();
    let mut near = vec![false; n];
    let mut i = 0;
    while i < n {
        if magnitude[i] < threshold {
            i += 1;
            continue;
        }
        let a = i;
        while i < n && magnitude[i] >= threshold {
            i += 1;
        }
        near[a.saturating_sub(margin)..(i + margin).min(n)].fill(true);
    }
    near
}

/// |f − b| per sample (0 where the force is not a number).
fn minus(force: &[[f64; 3]], b: V3) -> Vec<f64> {
    force
        .iter()
        .map(|f| {
            let v = norm([f[0] - b[0], f[1] - b[1], f[2] - b[2]]);
            if v.is_finite() {
                v
            } else {
                0.0
            }
        })
        .collect()
}

/// A first estimate of the plate's unloaded force: over windows of [`BASELINE_WINDOW_S`], those in the quietest
/// 30 % (the spread of their samples), and of these the quarter with the smallest mean |F|;
/// the component-wise median of their means.
fn quiet_force(force: &[[f64; 3]], rate: f64) -> V3 {
    let len = ((BASELINE_WINDOW_S * rate) as usize).max(4);
    let mut windows: Vec<(f64, V3)> = force
        .chunks_exact(len)
        .filter(|w| w.iter().all(|f| f.iter().all(|v| v.is_finite())))
        .map(|w| {
            let mean = super::feet::mean(w);
            let spread = w
                .iter()
                .map(|f| (0..3).map(|k| (f[k] - mean[k]).abs()).sum::<f64>())
                .sum::<f64>();
            (spread, mean)
        })
        .collect();
    if windows.is_empty() {
        return [0.0; 3];
    }
    windows.sort_by(|a, b| a.0.total_cmp(&b.0));
    windows.truncate((windows.len() * 3).div_ceil(10));
    windows.sort_by(|a, b| norm(a.1).total_cmp(&norm(b.1)));
    windows.truncate(windows.len().div_ceil(4));
    [0, 1, 2].map(|k| {
        let mut v: Vec<f64> = windows.iter().map(|w| w.1[k]).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    })
}

/// The length of a vector.
fn norm(v: V3) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The plate's contacts: each maximal stretch at or over `threshold`, at least
/// [`MIN_CONTACT_S`] long, its ends interpolated between samples.
fn crossings(p: &Plate, threshold: f64) -> Vec<Contact> {
    let m = &p.magnitude;
    let n = m.len();
    let time = |x: f64| p.t0 + x / p.rate;
    let at = |j: usize| (threshold - m[j - 1]) / (m[j] - m[j - 1]);
    let mut out = Vec::new();
    let mut i = 0;
    while i < n {
        if m[i] < threshold {
            i += 1;
            continue;
        }
        let a = i;
        while i < n && m[i] >= threshold {
            i += 1;
        }
        if ((i - a) as f64) < MIN_CONTACT_S * p.rate {
            continue;
        }
        out.push(Contact {
            plate: 0,
            on: (a > 0).then(|| time((a - 1) as f64 + at(a).clamp(0.0, 1.0))),
            off: (i < n).then(|| time((i - 1) as f64 + at(i).clamp(0.0, 1.0))),
            samples: (a, i),
        });
    }
    out
}

/// Why the file has no usable plates, for the error under `--from plates`.
pub(crate) fn why_none(reason: &str) -> String {
    format!("{reason}; detect from the markers with --from markers")
}

/// The contacts' events: each contact's side, and whether it is one foot's whole stance.
pub(crate) fn judge(
    found: &Contacts,
    feet: Option<&Feet>,
    stance: Option<&Stance>,
    warnings: &mut Vec<CutWarning>,
) -> Vec<Found> {
    let mut out = Vec::new();
    let mut unsided = 0;
    let typical = typical(&found.contacts);
    for c in &found.contacts {
        let plate = &found.plates[c.plate];
        let side = match feet {
            None => None,
            Some(feet) => match side(plate, c, feet) {
                Some(s) => Some(s),
                None => {
                    warnings.push(warning(
                        "no-side",
                        format!(
                            "plate {}, contact at {}: no tracked foot over the centre of pressure; \
                             its events have no context",
                            plate.number,
                            when(plate, c)
                        ),
                    ));
                    None
                }
            },
        };
        if let (Some(feet), Some(s)) = (feet, side) {
            let merged = merged(plate, c, typical);
            if let Some(w) = merged.or_else(|| refuse(plate, c, feet, s, stance)) {
                warnings.push(w);
                continue;
            }
        }
        unsided += usize::from(feet.is_none());
        let event = |t: f64, strike| Found {
            time_s: t,
            strike,
            side,
            plate: Some(plate.number),
        };
        out.extend(c.on.map(|t| event(t, true)));
        out.extend(c.off.map(|t| event(t, false)));
    }
    if unsided > 0 {
        warnings.push(warning(
            "no-side",
            format!(
                "the file has no foot markers: the {unsided} plate contacts' events have no \
                 context (name the markers with --heel L=A,R=B --toe L=A,R=B)"
            ),
        ));
    }
    out
}

/// The median length (s) of the contacts seen whole, when there are at least three.
fn typical(contacts: &[Contact]) -> Option<f64> {
    let mut d: Vec<f64> = contacts
        .iter()
        .filter_map(|c| Some(c.off? - c.on?))
        .collect();
    d.sort_by(f64::total_cmp);
    (d.len() >= 3).then(|| d[d.len() / 2])
}

/// A contact much longer than the file's typical one ([`MERGED`] × the median) holds two
/// stances: the other foot stepped on the plate before this one left (a split-belt
/// treadmill's cross-over step).
fn merged(plate: &Plate, c: &Contact, typical: Option<f64>) -> Option<CutWarning> {
    let (on, off, typical) = (c.on?, c.off?, typical?);
    (off - on > MERGED * typical).then(|| {
        warning(
            "plate-both-feet",
            format!(
                "plate {}, contact at {}: it lasts {:.0} ms, more than {MERGED} × the file's \
                 median contact ({:.0} ms): both feet were on the plate; the markers give its \
                 events",
                plate.number,
                when(plate, c),
                (off - on) * 1e3,
                typical * 1e3
            ),
        )
    })
}

/// `1.234 s`: when a contact starts.
fn when(plate: &Plate, c: &Contact) -> String {
    format!("{:.3} s", plate.t0 + c.samples.0 as f64 / plate.rate)
}

/// The window frame index (fractional) of analog sample `x` of `plate`.
fn frame_of(plate: &Plate, feet: &Feet, x: usize) -> f64 {
    feet.window.index(plate.t0 + x as f64 / plate.rate) - feet.window.start as f64
}

/// A marker's position at window frame `f` (rounded), if tracked.
fn at(track: &[Option<V3>], f: f64) -> Option<V3> {
    let i = f.round();
    (i >= 0.0)
        .then(|| track.get(i as usize).copied().flatten())
        .flatten()
}

/// The foot over the COP in the early contact: the side whose heel-to-toe segment passes
/// nearest the COP's mean, within [`SIDE_MAX_M`].
fn side(plate: &Plate, c: &Contact, feet: &Feet) -> Option<usize> {
    let (a, b) = c.samples;
    let early = a + (((b - a) as f64 * EARLY) as usize).max(1);
    let cops: Vec<V3> = plate.cop[a..early.min(b)]
        .iter()
        .flatten()
        .map(|c| c.map(|x| x * plate.scale))
        .collect();
    if cops.is_empty() {
        return None;
    }
    let cop = super::feet::mean(&cops);
    let mid = frame_of(plate, feet, (a + early) / 2);
    let [h0, h1] = feet.horizontal();
    let distance = |s: usize| {
        let foot = &feet.feet[s];
        let (h, t) = (at(&foot.heel, mid)?, at(&foot.toe, mid)?);
        Some(segment_distance(
            [cop[h0], cop[h1]],
            [h[h0], h[h1]],
            [t[h0], t[h1]],
        ))
    };
    let (l, r) = (distance(0), distance(1));
    let best = match (l, r) {
        (Some(l), Some(r)) => {
            if l <= r {
                (0, l)
            } else {
                (1, r)
            }
        }
        (Some(l), None) => (0, l),
        (None, Some(r)) => (1, r),
        (None, None) => return None,
    };
    (best.1 <= SIDE_MAX_M).then_some(best.0)
}

/// The distance from `q` to the segment `a`–`b`.
fn segment_distance(q: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (q[0] - a[0] - t * dx).hypot(q[1] - a[1] - t * dy)
}

/// Whether horizontal point `p` lies inside the plate's corners grown by `grow` about their
/// centre.
pub(crate) fn inside(corners: &[V3; 4], axes: [usize; 2], p: V3, grow: f64) -> bool {
    let c: Vec<[f64; 2]> = corners.iter().map(|c| [c[axes[0]], c[axes[1]]]).collect();
    let centre = [0, 1].map(|k| c.iter().map(|v| v[k]).sum::<f64>() / 4.0);
    let g: Vec<[f64; 2]> = c
        .iter()
        .map(|v| [0, 1].map(|k| centre[k] + (v[k] - centre[k]) * (1.0 + grow)))
        .collect();
    let q = [p[axes[0]], p[axes[1]]];
    let signs: Vec<f64> = (0..4)
        .map(|i| {
            let (a, b) = (g[i], g[(i + 1) % 4]);
            (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
        })
        .collect();
    signs.iter().all(|&s| s >= 0.0) || signs.iter().all(|&s| s <= 0.0)
}

/// Why the contact gives no plate event, if it does not: the other foot on the plate too
/// (in its stance, during the contact, its heel or toe inside the corners grown by [`GROW`] and down on the
/// ground, within [`LOW_M`] of that marker's lowest, for [`OVERLAP_S`] or more), or
/// the foot only partly on it (the heel at the strike or the toe at the off outside the
/// corners grown by [`GROW`]).
fn refuse(
    plate: &Plate,
    c: &Contact,
    feet: &Feet,
    s: usize,
    stance: Option<&Stance>,
) -> Option<CutWarning> {
    let axes = feet.horizontal();
    let (a, b) = c.samples;
    let (ta, tb) = (
        plate.t0 + a as f64 / plate.rate,
        plate.t0 + b as f64 / plate.rate,
    );
    let other = &feet.feet[1 - s];
    let ground = feet.ground[1 - s];
    let both = stance.is_some_and(|st| {
        // The other side's stances are in time order: only those that end after this
        // contact's start and start before its end can overlap it.
        let theirs = &st.stances[1 - s];
        let first = theirs.partition_point(|&(_, y)| y < ta);
        theirs[first..]
            .iter()
            .take_while(|&&(x, _)| x < tb)
            .any(|&(x, y)| {
                let (lo, hi) = (x.max(ta), y.min(tb));
                let frame = |t: f64| feet.window.index(t) - feet.window.start as f64;
                let (fa, fb) = (
                    frame(lo).ceil().max(0.0) as usize,
                    frame(hi).floor().max(0.0) as usize,
                );
                let standing = |f: usize| {
                    [&other.heel, &other.toe].iter().zip(ground).any(|(t, g)| {
                        at(t, f as f64).is_some_and(|p| {
                            feet.height(p) <= g + LOW_M && inside(&plate.corners, axes, p, GROW)
                        })
                    })
                };
                hi > lo
                    && (fa..=fb).filter(|&f| standing(f)).count() as f64 / feet.window.rate
                        >= OVERLAP_S
            })
    });
    let sides = ["left", "right"];
    if both {
        return Some(warning(
            "plate-both-feet",
            format!(
                "plate {}, contact at {}: both feet on the plate; the markers give its events",
                plate.number,
                when(plate, c)
            ),
        ));
    }
    let foot = &feet.feet[s];
    let heel = at(&foot.heel, frame_of(plate, feet, a));
    let toe = at(&foot.toe, frame_of(plate, feet, b.saturating_sub(1)));
    let out = |p: Option<V3>| p.is_some_and(|p| !inside(&plate.corners, axes, p, GROW));
    (out(heel) || out(toe)).then(|| {
        warning(
            "plate-partial-foot",
            format!(
                "plate {}, contact at {}: the {} foot is only partly on the plate (its {} is \
                 outside); the markers give its events",
                plate.number,
                when(plate, c),
                sides[s],
                if out(heel) {
                    "heel at the strike"
                } else {
                    "toe at the off"
                }
            ),
        )
    })
}
