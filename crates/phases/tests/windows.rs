//! Windows of generated rowing (issue 15): recordings that start and end
//! mid-stroke, at every point of a stroke, clean and with 1 % noise, at 18
//! to 36 strokes per minute. Every catch with at least 15 % of a stroke of
//! data on both sides inside the window is found (clean within 1 frame,
//! noisy within 4) and no boundary is false; a window holding one stroke
//! gives one phase, and one holding one catch lists that boundary.

#[path = "common/session.rs"]
mod session;

use motion_phases::{detect, Config, RobustOptions, Segmentation};
use session::{Session, Stroke};

/// Where windows start and end, as fractions of a stroke after a catch.
const AT: [f64; 4] = [0.10, 0.35, 0.60, 0.85];

/// Stroke rates, per minute.
const RATES: [f64; 7] = [18.0, 21.0, 24.0, 27.0, 30.0, 33.0, 36.0];

/// A catch must be found when the window holds this share of a stroke on
/// both sides of it.
const MARGIN: f64 = 0.15;

const RATE_HZ: f64 = 100.0;

/// A steady session of `strokes` strokes at `spm`, its catches, and the
/// stroke length in samples.
fn session(spm: f64, strokes: usize) -> (Session, f64) {
    let s = session::sample(RATE_HZ, &vec![Stroke::new(60.0 / spm); strokes], 0.35);
    let p = ((60.0 / spm) * RATE_HZ).round();
    (s, p)
}

/// One window: samples `from..=to` of a session.
struct Window {
    d: Vec<f64>,
    /// Catches inside the window, in window samples, with whether the
    /// window holds at least [`MARGIN`] of a stroke on both sides.
    catches: Vec<(usize, bool)>,
    what: String,
}

/// The window from `fs` of a stroke after catch `a` to `fe` of a stroke
/// after catch `b`.
fn window(s: &Session, p: f64, a: usize, fs: f64, b: usize, fe: f64, what: &str) -> Window {
    let from = s.catches[a] + (fs * p).round() as usize;
    let to = s.catches[b] + (fe * p).round() as usize;
    let catches = s
        .catches
        .iter()
        .filter(|&&c| c >= from && c <= to)
        .map(|&c| {
            let room = (c - from).min(to - c) as f64;
            (c - from, room >= MARGIN * p - 0.5)
        })
        .collect();
    Window {
        d: s.d[from..=to].to_vec(),
        catches,
        what: format!("{what}, window {fs:.2}..{fe:.2}, catches {a}..{b}"),
    }
}

/// Checks `seg` against the window's catches; returns the problems found
/// and the largest error of a required catch.
fn judge(w: &Window, seg: &Segmentation, tol: usize) -> (Vec<String>, usize) {
    let found = seg.boundary_indices();
    let mut problems = Vec::new();
    let mut worst = 0;
    for &(c, required) in &w.catches {
        let near = found.iter().map(|&b| b.abs_diff(c)).min();
        match near {
            Some(e) if e <= tol => worst = worst.max(if required { e } else { 0 }),
            _ if required => problems.push(format!(
                "{}: catch {c} missed (nearest off by {near:?}); found {found:?}",
                w.what
            )),
            _ => {}
        }
    }
    for &b in &found {
        if !w.catches.iter().any(|&(c, _)| c.abs_diff(b) <= tol) {
            problems.push(format!(
                "{}: false boundary {b}; catches {:?}",
                w.what, w.catches
            ));
        }
    }
    (problems, worst)
}

/// Runs both methods on every window of every rate, clean and noisy.
fn run_windows(strokes_between: usize, check: impl Fn(&Window, &Segmentation) -> Vec<String>) {
    run_windows_at(&AT, &[7], strokes_between, check);
}

/// [`run_windows`] with windows starting and ending at `at`, and noise of
/// each seed offset in `seeds`.
fn run_windows_at(
    at: &[f64],
    seeds: &[u64],
    strokes_between: usize,
    check: impl Fn(&Window, &Segmentation) -> Vec<String>,
) {
    let mut problems = Vec::new();
    let mut worst = [0usize; 2];
    let mut count = 0;
    let noise = std::iter::once(None).chain(seeds.iter().map(Some));
    for (k, &spm) in RATES.iter().enumerate() {
        let (s, p) = session(spm, strokes_between + 4);
        for seed in noise.clone() {
            let (noisy, tol) = (seed.is_some(), if seed.is_some() { 4 } else { 1 });
            let s = match seed {
                Some(seed) => s.clone().with_noise(0.01, seed + k as u64),
                None => s.clone(),
            };
            for &fs in at {
                for &fe in at {
                    let kind = if noisy { "1 % noise" } else { "clean" };
                    let w = window(
                        &s,
                        p,
                        1,
                        fs,
                        1 + strokes_between,
                        fe,
                        &format!("{spm}/min {kind}"),
                    );
                    let seg = detect(&w.d, RATE_HZ, &Config::robust()).expect("robust");
                    let (mut found, e) = judge(&w, &seg, tol);
                    worst[usize::from(noisy)] = worst[usize::from(noisy)].max(e);
                    problems.append(&mut found);
                    problems.extend(check(&w, &seg));
                    if !noisy {
                        // Robust finds every boundary the paper finds.
                        let paper = detect(&w.d, RATE_HZ, &Config::paper()).expect("paper");
                        let r = seg.boundary_indices();
                        for b in paper.boundary_indices() {
                            if !r.contains(&b) {
                                problems.push(format!(
                                    "{}: paper boundary {b} not found by robust {r:?}",
                                    w.what
                                ));
                            }
                        }
                    }
                    count += 1;
                }
            }
        }
    }
    println!(
        "{count} windows of {strokes_between} strokes ({at:?}): worst error clean {} frames, noisy {} frames; {} problems",
        worst[0],
        worst[1],
        problems.len()
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn long_windows_find_every_catch_with_room_on_both_sides() {
    run_windows(8, |_, _| Vec::new());
}

#[test]
fn a_window_of_one_stroke_gives_one_phase() {
    // From `fs` after catch 1 to `fe` after catch 3: catches 2 and 3 inside.
    run_windows(2, |w, seg| {
        let all = w.catches.iter().filter(|c| c.1).count() == w.catches.len();
        if all && w.catches.len() == 2 && seg.phases.len() != 1 {
            vec![format!(
                "{}: {} phases, boundaries {:?}",
                w.what,
                seg.phases.len(),
                seg.boundary_indices()
            )]
        } else {
            Vec::new()
        }
    });
}

#[test]
fn a_window_of_one_catch_lists_its_boundary() {
    run_windows(1, |w, seg| {
        if w.catches.len() == 1 && w.catches[0].1 {
            let ok = seg.boundaries.len() == 1 && seg.phases.is_empty();
            (!ok)
                .then(|| {
                    format!(
                        "{}: boundaries {:?}, {} phases",
                        w.what,
                        seg.boundary_indices(),
                        seg.phases.len()
                    )
                })
                .into_iter()
                .collect()
        } else {
            Vec::new()
        }
    });
}

#[test]
fn a_slope_into_the_edge_gives_no_boundary() {
    // Windows that start just after a catch (the signal rising from the
    // first sample) or end just before one (still falling into the last),
    // and those that hold a catch a few frames from an edge: no boundary is
    // false, with three noise seeds.
    run_windows_at(&[0.02, 0.05, 0.95, 0.98], &[11, 12, 13], 3, |_, _| {
        Vec::new()
    });
}

#[test]
fn a_one_stroke_window_gives_its_phase_whatever_the_period_says() {
    // The estimate finds no period in 1.5 strokes; a period given wrong (a
    // third, twice or five times the stroke) only sizes the seed windows,
    // and the phase is still found.
    for &spm in &RATES {
        let (s, p) = session(spm, 6);
        let w = window(&s, p, 1, 0.75, 3, 0.25, &format!("{spm}/min"));
        let truth: Vec<usize> = w.catches.iter().map(|c| c.0).collect();
        assert_eq!(truth.len(), 2, "{}", w.what);
        for factor in [None, Some(1.0 / 3.0), Some(2.0), Some(5.0)] {
            let config = Config::robust_with(RobustOptions {
                period_s: factor.map(|f| f * 60.0 / spm),
                ..RobustOptions::default()
            });
            let seg = detect(&w.d, RATE_HZ, &config).expect("robust");
            assert_eq!(
                seg.boundary_indices(),
                truth,
                "{}, period {factor:?} of a stroke",
                w.what
            );
            assert_eq!(seg.phases.len(), 1);
        }
    }
}
