//! The gait-event detector (`c3d_cut::events::detect`) on the corpus: against the force
//! plates' clean contacts (the plates' events reproduce each contact's threshold crossings;
//! the markers' events are measured against them, beside Zeni's, and must meet the issue's
//! bars), and against the events the labs marked (`auto` finds each, and adds none the lab
//! left out). The tables are printed (`cargo test --test integration gait -- --nocapture`);
//! the README's accuracy table is this test's output.
//!
//! See: issue 23, "Must show".

use std::collections::BTreeMap;
use std::path::Path;

use c3d::forces::{self, CopThreshold, ForceOptions};
use c3d_cut::events::detect::{
    gait, DetectedEvent, Detector, GaitOptions, Source, FOOT_OFF, FOOT_STRIKE, HEEL_NAMES,
    PELVIS_NAMES, PELVIS_PAIRS, TOE_NAMES,
};

use crate::util::{corpus_files, require_corpus};

/// The plate threshold (N), the detector's default.
const THRESHOLD: f64 = 20.0;
/// A contact whose peak |F| is below this is glancing (N).
const GLANCING_N: f64 = 200.0;
/// A contact longer than this × the file's median merges two stances.
const MERGED: f64 = 1.2;
/// The plate's corners are grown by this for "the foot is on the plate at onset".
const GROW: f64 = 0.05;
/// A marker or Zeni event farther than this (s) from the contact's is missing.
const MATCH_S: f64 = 0.25;
/// Contacts shorter than this (s, the file's median) are running.
const RUNNING_CONTACT_S: f64 = 0.4;

/// A position, in the file's units.
type V3 = [f64; 3];

/// One marker's positions, frame by frame.
type Track = Vec<Option<V3>>;

/// One threshold contact on a plate, found by the test itself.
#[derive(Debug, Clone)]
struct Contact {
    plate: usize,
    /// First sample at or over the threshold, and the first below it after.
    on: usize,
    off: usize,
    peak: f64,
    /// The sample rate, the time of sample 0 on the file's clock.
    rate: f64,
    t0: f64,
    /// Left 0, right 1: the heel nearest the COP just after onset.
    side: Option<usize>,
    /// Why it is left out, if it is.
    out: Option<String>,
}

impl Contact {
    fn time(&self, sample: usize) -> f64 {
        self.t0 + sample as f64 / self.rate
    }
}

/// Which gait a file is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Gait {
    Walking,
    Running,
}

/// The markers the test reads: heels, toes, ankles (for the onset check), pelvis.
struct Markers {
    heel: [Track; 2],
    toe: [Track; 2],
    ankle: [Option<Track>; 2],
    pelvis: Track,
    up: usize,
}

fn track(file: &c3d::C3dFile<'_>, i: usize) -> Track {
    file.trajectory(i)
        .into_iter()
        .map(|p| p.map(|v| v.map(f64::from)))
        .collect()
}

fn first_named(file: &c3d::C3dFile<'_>, names: &[String]) -> Option<Track> {
    names
        .iter()
        .filter_map(|n| file.point_index(n))
        .map(|i| track(file, i))
        .find(|t| t.iter().any(Option::is_some))
}

fn both_sides(file: &c3d::C3dFile<'_>, names: &[&str]) -> Option<[Track; 2]> {
    let left: Vec<String> = names.iter().map(|n| n.to_string()).collect();
    let right: Vec<String> = names.iter().map(|n| format!("R{}", &n[1..])).collect();
    Some([first_named(file, &left)?, first_named(file, &right)?])
}

/// The markers, by the detector's names (the ankle by Plug-in Gait's, Codamotion's, the
/// malleolus and Qualisys's names).
fn markers(file: &c3d::C3dFile<'_>) -> Option<Markers> {
    let heel = both_sides(file, &HEEL_NAMES)?;
    let toe = both_sides(file, &TOE_NAMES)?;
    let ankle_names = ["LANK", "L.Ankle", "LLMAL", "L_FAL", "LLM"];
    let ankle = [0, 1].map(|s| {
        let names: Vec<String> = ankle_names
            .iter()
            .map(|n| {
                if s == 0 {
                    n.to_string()
                } else {
                    format!("R{}", &n[1..])
                }
            })
            .collect();
        first_named(file, &names)
    });
    let single: Vec<String> = PELVIS_NAMES.iter().map(|n| n.to_string()).collect();
    let pelvis = first_named(file, &single).or_else(|| {
        PELVIS_PAIRS.iter().find_map(|[l, r]| {
            let (a, b) = (
                first_named(file, &[l.to_string()])?,
                first_named(file, &[r.to_string()])?,
            );
            Some(
                a.iter()
                    .zip(&b)
                    .map(|(a, b)| {
                        let (a, b) = ((*a)?, (*b)?);
                        Some([0, 1, 2].map(|k| (a[k] + b[k]) / 2.0))
                    })
                    .collect(),
            )
        })
    })?;
    let mut sum = [0.0; 3];
    for (p, h) in pelvis.iter().zip(&heel[0]) {
        if let (Some(p), Some(h)) = (p, h) {
            (0..3).for_each(|k| sum[k] += p[k] - h[k]);
        }
    }
    let up = (0..3).max_by(|&a, &b| sum[a].abs().total_cmp(&sum[b].abs()))?;
    Some(Markers {
        heel,
        toe,
        ankle,
        pelvis,
        up,
    })
}

fn horizontal(up: usize) -> [usize; 2] {
    match up {
        0 => [1, 2],
        1 => [0, 2],
        _ => [0, 1],
    }
}

/// Whether `p` lies in the quadrilateral `corners` grown by `grow` about its centre.
fn inside(corners: &[V3; 4], up: usize, p: V3, grow: f64) -> bool {
    let [a0, a1] = horizontal(up);
    let c: Vec<[f64; 2]> = corners.iter().map(|c| [c[a0], c[a1]]).collect();
    let m = [0, 1].map(|k| c.iter().map(|v| v[k]).sum::<f64>() / 4.0);
    let g: Vec<[f64; 2]> = c
        .iter()
        .map(|v| [0, 1].map(|k| m[k] + (v[k] - m[k]) * (1.0 + grow)))
        .collect();
    let q = [p[a0], p[a1]];
    let s: Vec<f64> = (0..4)
        .map(|i| {
            let (a, b) = (g[i], g[(i + 1) % 4]);
            (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
        })
        .collect();
    s.iter().all(|&v| v >= 0.0) || s.iter().all(|&v| v <= 0.0)
}

/// |F| per sample.
fn norm(f: &V3) -> f64 {
    (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt()
}

/// The test's own baseline: the plate's mean force where it is unloaded, that is farther
/// than 50 ms from every sample over the threshold, those found against a first guess (the
/// median force of the fifth of the samples with the smallest |F|).
fn baseline(force: &[V3], rate: f64) -> V3 {
    let mut by: Vec<&V3> = force.iter().filter(|f| norm(f).is_finite()).collect();
    by.sort_by(|a, b| norm(a).total_cmp(&norm(b)));
    by.truncate((by.len() / 5).max(1));
    let guess = [0, 1, 2].map(|k| {
        let mut v: Vec<f64> = by.iter().map(|f| f[k]).collect();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(0.0)
    });
    let margin = (0.050 * rate).ceil() as i64;
    let over: Vec<i64> = (0..force.len())
        .filter(|&i| norm(&sub(force[i], guess)) >= THRESHOLD)
        .map(|i| i as i64)
        .collect();
    let (mut sum, mut n) = ([0.0; 3], 0.0);
    let mut k = 0;
    for (i, f) in force.iter().enumerate() {
        let i = i as i64;
        while k < over.len() && over[k] < i - margin {
            k += 1;
        }
        let near = k < over.len() && (over[k] - i).abs() <= margin;
        if !near && norm(f).is_finite() {
            (0..3).for_each(|c| sum[c] += f[c]);
            n += 1.0;
        }
    }
    if n < 10.0 {
        return guess;
    }
    sum.map(|v| v / n)
}

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Every contact of every plate (|F − baseline| at or over the threshold for 80 ms or more,
/// both ends inside the record), with the reasons to leave each out.
fn contacts(file: &c3d::C3dFile<'_>, m: &Markers) -> Vec<Contact> {
    let options = ForceOptions {
        cop_threshold: CopThreshold::Newtons(THRESHOLD),
        ..ForceOptions::default()
    };
    let Ok(f) = forces::compute(file, &options) else {
        return Vec::new();
    };
    let t0 = file
        .clock()
        .sample_time(f.first_frame, 0, f.samples_per_frame, f.rate);
    let mut out = Vec::new();
    for p in &f.plates {
        let b = baseline(&p.force, f.rate);
        let mag: Vec<f64> = p.force.iter().map(|v| norm(&sub(*v, b))).collect();
        let mut i = 0;
        while i < mag.len() {
            if mag[i] < THRESHOLD {
                i += 1;
                continue;
            }
            let a = i;
            while i < mag.len() && mag[i] >= THRESHOLD {
                i += 1;
            }
            if a == 0 || i == mag.len() || ((i - a) as f64) < 0.080 * f.rate {
                continue;
            }
            let peak = mag[a..i].iter().copied().fold(0.0, f64::max);
            let side = side(&p.cop[a..i], file, m, t0 + a as f64 / f.rate, f.rate);
            out.push(Contact {
                plate: p.plate.number,
                on: a,
                off: i,
                peak,
                rate: f.rate,
                t0,
                side,
                out: None,
            });
        }
        let corners = p.plate.corners;
        for c in out.iter_mut().filter(|c| c.plate == p.plate.number) {
            c.out = on_plate(c, file, m, &corners);
        }
    }
    let mut d: Vec<f64> = out.iter().map(|c| (c.off - c.on) as f64 / c.rate).collect();
    d.sort_by(f64::total_cmp);
    let median = d.get(d.len() / 2).copied().unwrap_or(0.0);
    for c in &mut out {
        let dur = (c.off - c.on) as f64 / c.rate;
        if c.peak < GLANCING_N {
            c.out = Some(format!("glancing (peak {:.0} N)", c.peak));
        } else if dur > MERGED * median {
            c.out = Some(format!(
                "merged ({:.0} ms > 1.2 × median {:.0} ms)",
                dur * 1e3,
                median * 1e3
            ));
        }
    }
    out
}

/// The frame index of time `t`.
fn frame_index(file: &c3d::C3dFile<'_>, t: f64) -> usize {
    let clock = file.clock();
    (clock.frame(t) - file.first_frame()).max(0) as usize
}

/// The side whose heel is nearest the COP (its mean over the contact's first fifth), at the
/// middle of that fifth.
fn side(
    cop: &[Option<V3>],
    file: &c3d::C3dFile<'_>,
    m: &Markers,
    t_on: f64,
    rate: f64,
) -> Option<usize> {
    let fifth = (cop.len() / 5).max(1);
    let early: Vec<V3> = cop.iter().take(fifth).flatten().copied().collect();
    if early.is_empty() {
        return None;
    }
    let c = [0, 1, 2].map(|k| early.iter().map(|p| p[k]).sum::<f64>() / early.len() as f64);
    let f = frame_index(file, t_on + fifth as f64 / 2.0 / rate);
    let [a0, a1] = horizontal(m.up);
    let d = |s: usize| {
        let h = m.heel[s].get(f).copied().flatten()?;
        Some((h[a0] - c[a0]).hypot(h[a1] - c[a1]))
    };
    match (d(0), d(1)) {
        (Some(l), Some(r)) => Some(usize::from(r < l)),
        (Some(_), None) => Some(0),
        (None, Some(_)) => Some(1),
        _ => None,
    }
}

/// Why the foot is not on the plate at onset: the heel (else the ankle) outside the corners
/// grown by 5 %, or neither tracked.
fn on_plate(
    c: &Contact,
    file: &c3d::C3dFile<'_>,
    m: &Markers,
    corners: &[V3; 4],
) -> Option<String> {
    let Some(s) = c.side else {
        return Some("no foot near the COP".into());
    };
    let f = frame_index(file, c.time(c.on));
    let heel = m.heel[s].get(f).copied().flatten();
    let ankle = m.ankle[s]
        .as_ref()
        .and_then(|a| a.get(f).copied().flatten());
    match heel.or(ankle) {
        None => Some("heel and ankle not tracked at onset".into()),
        Some(p) if !inside(corners, m.up, p, GROW) => Some("heel off the plate at onset".into()),
        Some(_) => None,
    }
}

/// Zeni et al. (2008) at frames: strikes at the heel's forward extremes against the pelvis,
/// offs at the toe's backward ones. Forward is the pelvis's travel along the axis it travels
/// most (over ground) or, on a treadmill, the way the heel moves while high.
fn zeni(file: &c3d::C3dFile<'_>, m: &Markers, s: usize) -> (Vec<f64>, Vec<f64>) {
    let [a0, a1] = horizontal(m.up);
    let n = m.pelvis.len();
    let range = |k: usize| {
        let v: Vec<f64> = m.pelvis.iter().flatten().map(|p| p[k]).collect();
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - v.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let rel = |t: &Track, i: usize, k: usize| Some(t[i]?[k] - m.pelvis[i]?[k]);
    // The pelvis travels less than half a metre: a treadmill.
    let treadmill = range(a0).max(range(a1)) * metres_per_unit(file) < 0.5;
    let ax = if treadmill {
        let spread = |k: usize| {
            let v: Vec<f64> = (0..n).filter_map(|i| rel(&m.heel[s], i, k)).collect();
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - v.iter().copied().fold(f64::INFINITY, f64::min)
        };
        if spread(a0) >= spread(a1) {
            a0
        } else {
            a1
        }
    } else if range(a0) >= range(a1) {
        a0
    } else {
        a1
    };
    let mut swing = 0.0;
    for j in 1..n {
        if let (Some(x0), Some(x1), Some(h)) = (
            rel(&m.heel[s], j - 1, ax),
            rel(&m.heel[s], j, ax),
            m.heel[s][j],
        ) {
            swing += (x1 - x0) * h[m.up];
        }
    }
    let up_sign = if swing < 0.0 { -1.0 } else { 1.0 };
    let sign: Vec<f64> = (0..n)
        .map(|i| {
            if treadmill {
                return up_sign;
            }
            let (a, b) = (i.saturating_sub(25), (i + 25).min(n - 1));
            match (m.pelvis[a], m.pelvis[b]) {
                (Some(p), Some(q)) if q[ax] < p[ax] => -1.0,
                _ => 1.0,
            }
        })
        .collect();
    let sig = |t: &Track, neg: f64| -> Vec<Option<f64>> {
        (0..n)
            .map(|i| rel(t, i, ax).map(|v| neg * v * sign[i]))
            .collect()
    };
    let peaks = |x: &[Option<f64>]| -> Vec<f64> {
        (1..n.saturating_sub(1))
            .filter(|&i| match (x[i - 1], x[i], x[i + 1]) {
                (Some(a), Some(b), Some(c)) => b > a && b >= c,
                _ => false,
            })
            .map(|i| file.clock().time(file.first_frame() + i as i64))
            .collect()
    };
    (peaks(&sig(&m.heel[s], 1.0)), peaks(&sig(&m.toe[s], -1.0)))
}

fn metres_per_unit(file: &c3d::C3dFile<'_>) -> f64 {
    match file.point_info().units.trim() {
        "m" => 1.0,
        "cm" => 0.01,
        _ => 0.001,
    }
}

/// The signed error (s) of the nearest of `times` to `truth`, within [`MATCH_S`].
fn nearest(times: &[f64], truth: f64) -> Option<f64> {
    times
        .iter()
        .map(|t| t - truth)
        .filter(|e| e.abs() <= MATCH_S)
        .min_by(|a, b| a.abs().total_cmp(&b.abs()))
}

fn times(events: &[DetectedEvent], label: &str, side: usize) -> Vec<f64> {
    let context = ["Left", "Right"][side];
    events
        .iter()
        .filter(|e| e.label == label && e.context == context)
        .map(|e| e.time_s)
        .collect()
}

/// Errors (s) of one method at one event; a missed event is `None`.
#[derive(Default, Clone)]
struct Errors(Vec<Option<f64>>);

impl Errors {
    fn mean_abs_ms(&self) -> f64 {
        let found: Vec<f64> = self.0.iter().flatten().map(|e| e.abs() * 1e3).collect();
        found.iter().sum::<f64>() / found.len().max(1) as f64
    }
    fn mean_ms(&self) -> f64 {
        let found: Vec<f64> = self.0.iter().flatten().map(|e| e * 1e3).collect();
        found.iter().sum::<f64>() / found.len().max(1) as f64
    }
    /// The share of the contacts (missed ones count against) within 20 ms.
    fn within_20(&self) -> f64 {
        let ok = self.0.iter().flatten().filter(|e| e.abs() <= 0.020).count();
        100.0 * ok as f64 / self.0.len().max(1) as f64
    }
    fn cell(&self) -> String {
        let missed = self.0.iter().filter(|e| e.is_none()).count();
        let miss = if missed > 0 {
            format!(", {missed} missed")
        } else {
            String::new()
        };
        format!(
            "{:5.1} ms ({:+5.1}) {:3.0} %{miss}",
            self.mean_abs_ms(),
            self.mean_ms(),
            self.within_20()
        )
    }
}

/// One file's results: [markers strike, markers off, Zeni strike, Zeni off].
#[derive(Default, Clone)]
struct Row([Errors; 4]);

/// The plates' events against one clean contact: the strike and the off within one analog
/// sample of the crossing; `Err` says how not.
fn check_plate(c: &Contact, plate_events: &[DetectedEvent]) -> Result<(), String> {
    let sample = 1.0 / c.rate + 1e-9;
    let context = c.side.map_or("", |s| ["Left", "Right"][s]);
    for (label, truth) in [(FOOT_STRIKE, c.time(c.on)), (FOOT_OFF, c.time(c.off))] {
        let best = plate_events
            .iter()
            .filter(|e| {
                e.label == label && e.plate == Some(c.plate) && e.detector == Detector::Plate
            })
            .min_by(|a, b| {
                (a.time_s - truth)
                    .abs()
                    .total_cmp(&(b.time_s - truth).abs())
            });
        match best {
            Some(e) if (e.time_s - truth).abs() > sample => {
                return Err(format!(
                    "{label} {:+.2} ms from the crossing",
                    (e.time_s - truth) * 1e3
                ))
            }
            Some(e) if e.context != context => {
                return Err(format!(
                    "{label} on the {:?} side, the COP says {context:?}",
                    e.context
                ))
            }
            Some(_) => {}
            None => return Err(format!("no {label} from plate {}", c.plate)),
        }
    }
    Ok(())
}

/// A clean contact that `--from plates` refused (a `plate-both-feet` or `plate-partial-foot`
/// warning names it and no plate event has its strike): `Ok` with the warning when the lab's
/// own events show the other foot on the plate (the lab's off for this side comes more than
/// 40 ms before the plate unloads: the plate carried the other foot after this one left),
/// `Err` otherwise. `None` when the detector did not refuse it.
fn refused(
    c: &Contact,
    warnings: &[c3d_cut::CutWarning],
    plate_events: &[DetectedEvent],
    lab: &[LabEvent],
) -> Option<Result<String, String>> {
    let named = format!("plate {}, contact at {:.3} s", c.plate, c.time(c.on));
    let w = warnings
        .iter()
        .find(|w| w.code.starts_with("plate-") && w.message.starts_with(&named))?;
    let struck = plate_events
        .iter()
        .any(|e| e.plate == Some(c.plate) && (e.time_s - c.time(c.on)).abs() < 0.01);
    if struck {
        return None;
    }
    let side = c.side?;
    let off = c.time(c.off);
    let lab_off = lab
        .iter()
        .filter(|e| e.side == side && !e.strike && (e.time_s - off).abs() < 0.3)
        .map(|e| e.time_s)
        .min_by(|a, b| (a - off).abs().total_cmp(&(b - off).abs()));
    Some(match lab_off {
        Some(t) if off - t > 0.040 => Ok(format!(
            "{} — the lab's {} Foot Off is {:.0} ms before the plate unloads",
            w.message,
            ["Left", "Right"][side],
            (off - t) * 1e3
        )),
        _ => Err(w.message.clone()),
    })
}

/// One file: its clean contacts checked against the plates' events, and the markers' and
/// Zeni's errors on them. `None` when it has no plates or no foot markers.
fn measure(path: &Path, report: &mut Vec<String>) -> Option<(Gait, Row, Vec<String>)> {
    let data = c3d::FileData::open(path).ok()?;
    let file = data.parse().ok()?;
    let m = markers(&file)?;
    let all = contacts(&file, &m);
    if all.is_empty() {
        return None;
    }
    let name = path.file_name()?.to_string_lossy().to_string();
    let run = |source| {
        gait(
            &file,
            &GaitOptions {
                source,
                ..GaitOptions::default()
            },
        )
    };
    let plates_found = run(Source::Plates).expect("plates detect");
    let lab = lab_events(&file);
    let plates = plates_found.events;
    let marked = run(Source::Markers).expect("markers detect").events;
    let mut d: Vec<f64> = all.iter().map(|c| (c.off - c.on) as f64 / c.rate).collect();
    d.sort_by(f64::total_cmp);
    let gait_kind = if d[d.len() / 2] < RUNNING_CONTACT_S {
        Gait::Running
    } else {
        Gait::Walking
    };
    let zeni_events = [zeni(&file, &m, 0), zeni(&file, &m, 1)];
    let (mut row, mut failures) = (Row::default(), Vec::new());
    for c in &all {
        let at = format!("{name} plate {} at {:.3} s", c.plate, c.time(c.on));
        if let Some(why) = &c.out {
            report.push(format!("  left out: {at}: {why}"));
            continue;
        }
        match refused(c, &plates_found.warnings, &plates, &lab) {
            Some(Ok(why)) => report.push(format!("  refused by --from plates: {at}: {why}")),
            Some(Err(why)) => failures.push(format!("{at}: --from plates refused it: {why}")),
            None => {
                if let Err(e) = check_plate(c, &plates) {
                    failures.push(format!("{at}: --from plates: {e}"));
                }
            }
        }
        let s = c.side.expect("a clean contact has a side");
        let (on, off) = (c.time(c.on), c.time(c.off));
        let hs = nearest(&times(&marked, FOOT_STRIKE, s), on);
        let to = nearest(&times(&marked, FOOT_OFF, s), off);
        if hs.is_none() || to.is_none() {
            report.push(format!(
                "  missed by the markers: {at}: strike {hs:?}, off {to:?}"
            ));
        }
        row.0[0].0.push(hs);
        row.0[1].0.push(to);
        row.0[2].0.push(nearest(&zeni_events[s].0, on));
        row.0[3].0.push(nearest(&zeni_events[s].1, off));
    }
    if row.0[0].0.is_empty() {
        report.push(format!("{name:<48} no clean contacts"));
        return Some((gait_kind, row, failures));
    }
    report.push(format!(
        "{name:<48} {:<7} {:>2} | {} | {} | {} | {}",
        format!("{gait_kind:?}"),
        row.0[0].0.len(),
        row.0[0].cell(),
        row.0[1].cell(),
        row.0[2].cell(),
        row.0[3].cell()
    ));
    Some((gait_kind, row, failures))
}

/// Against the plates: `--from plates` reproduces every clean contact; `--from markers` meets
/// the bars, pooled for walking and for running, and beats Zeni's on the same contacts.
#[test]
fn gait_events_against_the_plates() {
    require_corpus!();
    let mut report = vec![format!(
        "{:<48} {:<7} {:>2} | {:^30} | {:^30} | {:^30} | {:^30}",
        "file",
        "gait",
        "n",
        "markers strike: |e| (e) ≤20ms",
        "markers off",
        "Zeni strike",
        "Zeni off"
    )];
    let mut pooled: BTreeMap<Gait, Row> = BTreeMap::new();
    let mut failures = Vec::new();
    let mut files = 0;
    for path in corpus_files() {
        let Some((g, row, f)) = measure(&path, &mut report) else {
            continue;
        };
        files += 1;
        failures.extend(f);
        let p = pooled.entry(g).or_default();
        for k in 0..4 {
            p.0[k].0.extend(row.0[k].0.iter().copied());
        }
    }
    report.push("pooled:".into());
    for (g, row) in &pooled {
        report.push(format!(
            "  {:<53} {:>2} | {} | {} | {} | {}",
            format!("{g:?}"),
            row.0[0].0.len(),
            row.0[0].cell(),
            row.0[1].cell(),
            row.0[2].cell(),
            row.0[3].cell()
        ));
    }
    println!("{}", report.join("\n"));
    assert!(
        files >= 10,
        "only {files} corpus files with plates and foot markers"
    );
    assert!(
        failures.is_empty(),
        "--from plates:\n{}",
        failures.join("\n")
    );
    // The bars: (gait, event, mean |error| ms at most, % within 20 ms at least).
    let bars = [
        (Gait::Walking, 0, 15.0, 80.0),
        (Gait::Walking, 1, 15.0, 80.0),
        (Gait::Running, 0, 10.0, 95.0),
        (Gait::Running, 1, 15.0, 90.0),
    ];
    for (g, k, mean, within) in bars {
        let e = &pooled
            .get(&g)
            .unwrap_or_else(|| panic!("no {g:?} contacts"))
            .0[k];
        let what = format!("{g:?} {}", ["strike", "off"][k]);
        assert!(
            e.mean_abs_ms() <= mean,
            "{what}: mean |error| {:.1} ms > {mean}",
            e.mean_abs_ms()
        );
        assert!(
            e.within_20() >= within,
            "{what}: {:.0} % within 20 ms < {within}",
            e.within_20()
        );
        let z = &pooled[&g].0[k + 2];
        assert!(
            e.mean_abs_ms() < z.mean_abs_ms(),
            "{what}: not better than Zeni's {:.1} ms",
            z.mean_abs_ms()
        );
    }
}

/// One of the lab's gait events.
#[derive(Debug, Clone, Copy)]
struct LabEvent {
    side: usize,
    strike: bool,
    time_s: f64,
}

/// The lab's gait events: the EVENT group's Foot Strike / Foot Off (any case) with context
/// Left or Right, and the labels LHS, RHS, LTO, RTO (header or EVENT group), each once.
fn lab_events(file: &c3d::C3dFile<'_>) -> Vec<LabEvent> {
    let mut out: Vec<LabEvent> = Vec::new();
    for e in file.events() {
        let (label, context) = (
            e.label.trim().to_ascii_lowercase(),
            e.context.trim().to_ascii_lowercase(),
        );
        let parsed = match (label.as_str(), context.as_str()) {
            ("foot strike", "left") => Some((0, true)),
            ("foot strike", "right") => Some((1, true)),
            ("foot off", "left") => Some((0, false)),
            ("foot off", "right") => Some((1, false)),
            ("lhs", _) => Some((0, true)),
            ("rhs", _) => Some((1, true)),
            ("lto", _) => Some((0, false)),
            ("rto", _) => Some((1, false)),
            _ => None,
        };
        let Some((side, strike)) = parsed else {
            continue;
        };
        let twin = out
            .iter()
            .any(|o| o.side == side && o.strike == strike && (o.time_s - e.time_s).abs() < 0.002);
        if !twin {
            out.push(LabEvent {
                side,
                strike,
                time_s: e.time_s,
            });
        }
    }
    out.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    out
}

/// A lab event the detector may miss, with why (checked from the data by [`landed_before`]).
struct Excused {
    file: &'static str,
    side: usize,
    strike: bool,
    time_s: f64,
    why: &'static str,
}

/// The lab events `auto` may miss or place more than 60 ms away.
const EXCUSED: [Excused; 1] = [Excused {
    file: "c3dorg-s00-Vicon-pyCGM2_CGM24_Walking01.c3d",
    side: 1,
    strike: true,
    time_s: 3.33,
    why: "no plate under the right foot; its heel has landed before the lab's strike: \
          at the lab's time it is already still (speed under a quarter of its mean)",
}];

/// Whether the side's heel is already still at `t`: its speed (central differences over
/// ±1 frame) under a quarter of its mean speed over the file.
fn landed_before(file: &c3d::C3dFile<'_>, m: &Markers, side: usize, t: f64) -> bool {
    let heel = &m.heel[side];
    let speed = |i: usize| -> Option<f64> {
        let (a, b) = (
            heel.get(i.checked_sub(1)?)?.as_ref()?,
            heel.get(i + 1)?.as_ref()?,
        );
        Some((0..3).map(|k| (b[k] - a[k]).powi(2)).sum::<f64>().sqrt() * file.rate() / 2.0)
    };
    let all: Vec<f64> = (0..heel.len()).filter_map(speed).collect();
    let mean = all.iter().sum::<f64>() / all.len().max(1) as f64;
    speed(frame_index(file, t)).is_some_and(|v| v < 0.25 * mean)
}

/// Against the labs: on every corpus file with lab events and foot markers, `auto` finds each
/// lab event within 60 ms with its side and label, and adds none between a side's first and
/// last lab event that the lab did not mark; the exceptions are [`EXCUSED`], each checked.
#[test]
fn gait_events_against_the_labs() {
    require_corpus!();
    let (mut report, mut failures, mut files) = (Vec::new(), Vec::new(), 0);
    for path in corpus_files() {
        let data = c3d::FileData::open(&path).expect("open");
        let Ok(file) = data.parse() else { continue };
        let lab = lab_events(&file);
        let Some(m) = markers(&file) else { continue };
        if lab.is_empty() {
            continue;
        }
        let name = path
            .file_name()
            .expect("name")
            .to_string_lossy()
            .to_string();
        let found = gait(&file, &GaitOptions::default())
            .expect("auto detects")
            .events;
        files += 1;
        let label = |strike| if strike { FOOT_STRIKE } else { FOOT_OFF };
        let context = |s: usize| ["Left", "Right"][s];
        let (mut worst, mut excused) = (0.0f64, 0);
        for e in &lab {
            let best = found
                .iter()
                .filter(|d| d.label == label(e.strike) && d.context == context(e.side))
                .map(|d| d.time_s - e.time_s)
                .min_by(|a, b| a.abs().total_cmp(&b.abs()));
            let what = format!(
                "{name}: lab {} {} at {:.3} s",
                context(e.side),
                label(e.strike),
                e.time_s
            );
            match best {
                Some(err) if err.abs() <= 0.060 => worst = worst.max(err.abs()),
                _ => match EXCUSED.iter().find(|x| {
                    x.file == name
                        && x.side == e.side
                        && x.strike == e.strike
                        && (x.time_s - e.time_s).abs() < 0.002
                }) {
                    Some(x) if landed_before(&file, &m, x.side, x.time_s) => {
                        excused += 1;
                        report.push(format!("  excused: {what} (nearest {best:?}): {}", x.why));
                    }
                    _ => failures.push(format!("{what}: nearest detected {best:?}")),
                },
            }
        }
        for d in &found {
            let Some(side) = ["Left", "Right"].iter().position(|c| *c == d.context) else {
                continue;
            };
            let own: Vec<&LabEvent> = lab.iter().filter(|e| e.side == side).collect();
            let (Some(first), Some(last)) = (own.first(), own.last()) else {
                continue;
            };
            let marked = own
                .iter()
                .any(|e| label(e.strike) == d.label && (e.time_s - d.time_s).abs() <= 0.060);
            let excuse = EXCUSED.iter().any(|x| {
                x.file == name
                    && x.side == side
                    && label(x.strike) == d.label
                    && (x.time_s - d.time_s).abs() <= 0.1
            });
            if d.time_s >= first.time_s - 0.060
                && d.time_s <= last.time_s + 0.060
                && !marked
                && !excuse
            {
                failures.push(format!(
                    "{name}: {} {} at {:.3} s ({:?}) is not the lab's",
                    d.context, d.label, d.time_s, d.detector
                ));
            }
        }
        report.push(format!(
            "{name:<48} {:>2} lab events, all found within {:.0} ms{}",
            lab.len(),
            worst * 1e3,
            if excused > 0 {
                format!(" ({excused} excused)")
            } else {
                String::new()
            }
        ));
    }
    println!("{}", report.join("\n"));
    assert!(
        files >= 5,
        "only {files} corpus files with lab events and foot markers"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The heights (file units along `up`, which points up) of a track, NaN where invalid.
fn heights(track: &Track, up: usize) -> Vec<f64> {
    track
        .iter()
        .map(|p| p.map_or(f64::NAN, |p| p[up]))
        .collect()
}

/// The median of the valid heights over the frames of times `a..b`.
fn median_over(file: &c3d::C3dFile<'_>, h: &[f64], a: f64, b: f64) -> f64 {
    let mut v: Vec<f64> = h[frame_index(file, a)..frame_index(file, b)]
        .iter()
        .copied()
        .filter(|z| z.is_finite())
        .collect();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The first time after `from` where `h` crosses `level` (downwards with `down`), interpolated
/// between frames.
fn first_crossing(file: &c3d::C3dFile<'_>, h: &[f64], from: f64, level: f64, down: bool) -> f64 {
    let sign = if down { -1.0 } else { 1.0 };
    let i = (frame_index(file, from) + 1..h.len())
        .find(|&i| sign * (h[i] - level) >= 0.0 && sign * (h[i - 1] - level) < 0.0)
        .expect("crosses");
    let u = (level - h[i - 1]) / (h[i] - h[i - 1]);
    let clock = file.clock();
    clock.time(file.first_frame() + i as i64 - 1) + u / file.rate()
}

/// The end of a walk (issue: events at the ends are lost): on gaitwands the PSIS are lost
/// from 5.82 s and the subject stops at about 7 s. The right heel comes down onto its rest,
/// the left foot takes a last, short step. Each of the three events is found, within 30 ms
/// of where the data puts it:
/// - a strike where the heel comes within 3 mm of its height at rest (the median over
///   7.5–9.5 s, standing still): at the plates' strikes of this file the heel is that close
///   to its stance height. (The right heel dips to 28 mm at 6.18 s, 6 mm over its rest,
///   while moving forward at 2.7 m/s: that is no contact; it is down at 6.33 s.)
/// - the off where the toe has risen above its stance height by as much as it has at the
///   first of this file's plate Left Foot Offs (the toe marker is 28–36 mm up when the plate
///   unloads; the heel lifts 0.15–0.2 s before). That proxy is itself uncertain in a short,
///   slow last step, which pushes off less (the toe's rise at the off is then smaller, and
///   the off earlier), so the off is held to 40 ms of it: the detector puts it 32 ms before.
#[test]
fn gait_events_at_the_end_of_a_walk() {
    require_corpus!();
    let path = corpus_files()
        .into_iter()
        .find(|p| p.ends_with("c3dorg-s00-Codamotion-gaitwands_20150204.c3d"))
        .expect("gaitwands is in the corpus");
    let data = c3d::FileData::open(&path).expect("open");
    let file = data.parse().expect("parses");
    let m = markers(&file).expect("foot markers");
    assert_eq!(m.up, 2, "z is up in gaitwands");
    let found = gait(&file, &GaitOptions::default())
        .expect("detects")
        .events;
    let heel = [0, 1].map(|s| heights(&m.heel[s], m.up));
    let toe = heights(&m.toe[0], m.up);
    let down = |s: usize, from: f64| {
        let rest = median_over(&file, &heel[s], 7.5, 9.5);
        first_crossing(&file, &heel[s], from, rest + 3.0, true)
    };
    // The toe's rise at the plate's Left Foot Offs, over its height in the stance before.
    let plates = GaitOptions {
        source: Source::Plates,
        ..GaitOptions::default()
    };
    let plate_offs = times(&gait(&file, &plates).expect("plates").events, FOOT_OFF, 0);
    assert!(plate_offs.len() >= 2, "{plate_offs:?}");
    let rises: Vec<f64> = plate_offs
        .iter()
        .map(|&t| toe[frame_index(&file, t)] - median_over(&file, &toe, t - 0.45, t - 0.25))
        .collect();
    println!("gaitwands: the toe is up {rises:.1?} mm at the plate's Left Foot Offs");
    let left = times(&found, FOOT_STRIKE, 0);
    let before = *left
        .iter()
        .rfind(|&&t| t < 6.0)
        .expect("a left strike before");
    let stance = median_over(&file, &toe, before + 0.15, before + 0.45);
    let truth = [
        ("Right", FOOT_STRIKE, down(1, 6.0)),
        (
            "Left",
            FOOT_OFF,
            first_crossing(&file, &toe, before + 0.45, stance + rises[0], false),
        ),
        ("Left", FOOT_STRIKE, down(0, 6.6)),
    ];
    for (context, label, t) in truth {
        let e = found
            .iter()
            .filter(|e| e.context == context && e.label == label)
            .min_by(|a, b| (a.time_s - t).abs().total_cmp(&(b.time_s - t).abs()))
            .expect("an event");
        println!(
            "gaitwands {context} {label}: the data puts it at {t:.3} s, detected {:.3} s",
            e.time_s
        );
        let within = if label == FOOT_OFF { 0.040 } else { 0.030 };
        assert!(
            (e.time_s - t).abs() <= within,
            "{context} {label} at {t:.3} s: {e:?}"
        );
    }
    // The last complete left cycle, 5.68 → 6.82 s, has both its strikes.
    assert!(left.iter().any(|&t| t > 6.6), "{left:?}");
}

/// Heels without toes (c3dorg-s00-MAC-Walk1: LHEE/RHEE and VSAC, lab codes LHS/RHS/LTO/RTO):
/// `auto` finds each of the lab's strikes within 60 ms with its side, the plates' with their
/// side too, adds no strike the lab did not mark, gives no offs from the markers (only the
/// plates'), and says why (`no-toe`).
#[test]
fn gait_events_from_heels_without_toes() {
    require_corpus!();
    let path = corpus_files()
        .into_iter()
        .find(|p| p.ends_with("c3dorg-s00-MAC-Walk1.c3d"))
        .expect("MAC-Walk1 is in the corpus");
    let data = c3d::FileData::open(&path).expect("open");
    let file = data.parse().expect("parses");
    let found = gait(&file, &GaitOptions::default()).expect("detects");
    assert!(
        found.warnings.iter().any(|w| w.code == "no-toe"),
        "{:?}",
        found.warnings
    );
    // Cortex wrote the codes as the events' contexts here, with empty labels.
    let lab: Vec<LabEvent> = file
        .events()
        .iter()
        .filter_map(|e| {
            let code = format!("{}{}", e.label.trim(), e.context.trim()).to_ascii_uppercase();
            let side = ["LHS", "RHS"].iter().position(|c| *c == code)?;
            Some(LabEvent {
                side,
                strike: true,
                time_s: e.time_s,
            })
        })
        .collect();
    assert_eq!(lab.len(), 4, "{lab:?}");
    let strikes: Vec<&DetectedEvent> = found
        .events
        .iter()
        .filter(|e| e.label == FOOT_STRIKE)
        .collect();
    for e in &lab {
        let side = ["Left", "Right"][e.side];
        let err = strikes
            .iter()
            .filter(|d| d.context == side)
            .map(|d| d.time_s - e.time_s)
            .min_by(|a, b| a.abs().total_cmp(&b.abs()));
        println!(
            "MAC-Walk1: lab {side} strike at {:.3} s, detected {err:?} from it",
            e.time_s
        );
        assert!(err.is_some_and(|d| d.abs() <= 0.060), "{e:?}: {err:?}");
    }
    assert_eq!(strikes.len(), lab.len(), "{strikes:?}");
    let offs = found.events.iter().filter(|e| e.label == FOOT_OFF);
    assert!(
        offs.clone().all(|e| e.detector == Detector::Plate),
        "{found:?}"
    );
}
