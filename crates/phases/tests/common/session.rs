//! A generator of whole rowing sessions with known catches: any sequence of
//! strokes (period, reach, a hold at the finish or the catch), noise, at any
//! sample rate. Self-contained (std only), so the CLI tests at the
//! workspace root include this same file to write their C3D files.
#![allow(dead_code)]

use std::f64::consts::PI;

/// Hand–post distance at the finish (hand farthest from the post), mm.
pub const FINISH: f64 = 1500.0;
/// Hand–post distance at a full-reach catch, mm.
pub const CATCH: f64 = 340.0;
/// The full range, mm.
pub const RANGE: f64 = FINISH - CATCH;

/// One stroke: catch, drive to the finish, an optional hold there (a rest
/// at the finish), recovery to the next catch.
#[derive(Debug, Clone, Copy)]
pub struct Stroke {
    /// Catch to catch, seconds (holds excluded).
    pub period_s: f64,
    /// Stroke length as a fraction of the full range: the catch sits at
    /// `FINISH - reach * RANGE`.
    pub reach: f64,
    /// Seconds held at this stroke's finish (0 for none).
    pub finish_hold_s: f64,
    /// Seconds held at this stroke's catch before the drive (0 for none).
    pub catch_hold_s: f64,
}

impl Stroke {
    /// A plain stroke of `period_s` at full reach.
    pub fn new(period_s: f64) -> Stroke {
        Stroke {
            period_s,
            reach: 1.0,
            finish_hold_s: 0.0,
            catch_hold_s: 0.0,
        }
    }
}

/// A generated session: the distance signal and its true catches (the
/// first sample of each catch, i.e. the minimum, the first frame of a hold).
#[derive(Debug, Clone)]
pub struct Session {
    pub rate_hz: f64,
    pub d: Vec<f64>,
    pub catches: Vec<usize>,
    /// The holds (rests), as (first sample, samples): every sample held
    /// at the level. A hold of `h` s at the finish holds `round(h * rate)`
    /// samples plus the finish sample every stroke has and the recovery's
    /// first (both at the finish level), one at the catch `round(h * rate)`
    /// plus the drive's first.
    pub rests: Vec<(usize, usize)>,
}

/// SplitMix64 plus Box–Muller: seeded noise without a `rand` dependency.
pub struct Noise(u64);

impl Noise {
    pub fn new(seed: u64) -> Self {
        Noise(seed)
    }
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        let u = self.uniform().max(1e-300);
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
    }
}

/// `a` to `b` over `m` steps along a half cosine, at step `j`.
fn half_cosine(a: f64, b: f64, j: usize, m: usize) -> f64 {
    a + (b - a) * (1.0 - (PI * j as f64 / m as f64).cos()) / 2.0
}

/// Samples `strokes` at `rate_hz`. The signal starts at a finish (a lead-in
/// recovery as long as the first stroke's) and ends at the last stroke's
/// finish, so every catch is bounded by crossings on both sides. The drive
/// takes `drive` of each period (0.35 in rowing).
pub fn sample(rate_hz: f64, strokes: &[Stroke], drive: f64) -> Session {
    let mut d = Vec::new();
    let mut catches = Vec::new();
    let mut rests = Vec::new();
    let len = |s: &Stroke| ((s.period_s * rate_hz).round() as usize).max(4);
    let catch_value = |s: &Stroke| FINISH - s.reach * RANGE;
    let push_flank = |d: &mut Vec<f64>, a: f64, b: f64, m: usize| {
        for j in 0..m {
            d.push(half_cosine(a, b, j, m));
        }
    };
    if let Some(first) = strokes.first() {
        let m = len(first) - ((drive * len(first) as f64).round() as usize).max(1);
        push_flank(&mut d, FINISH, catch_value(first), m);
    }
    for (k, s) in strokes.iter().enumerate() {
        let n = len(s);
        let drive_n = ((drive * n as f64).round() as usize).clamp(1, n - 1);
        catches.push(d.len());
        let cv = catch_value(s);
        let catch_hold = (s.catch_hold_s * rate_hz).round() as usize;
        if catch_hold > 0 {
            rests.push((d.len(), catch_hold + 1));
        }
        d.extend(std::iter::repeat_n(cv, catch_hold));
        push_flank(&mut d, cv, FINISH, drive_n);
        let finish_hold = (s.finish_hold_s * rate_hz).round() as usize;
        if finish_hold > 0 {
            rests.push((d.len(), finish_hold + 2));
        }
        d.extend(std::iter::repeat_n(FINISH, finish_hold + 1));
        match strokes.get(k + 1) {
            Some(next) => push_flank(&mut d, FINISH, catch_value(next), n - drive_n - 1),
            None => d.extend(std::iter::repeat_n(FINISH, 3)),
        }
    }
    Session {
        rate_hz,
        d,
        catches,
        rests,
    }
}

impl Session {
    /// The same session with white noise of SD `fraction` of the range.
    pub fn with_noise(mut self, fraction: f64, seed: u64) -> Session {
        let mut rng = Noise::new(seed);
        for v in &mut self.d {
            *v += fraction * RANGE * rng.normal();
        }
        self
    }

    /// Largest distance from a true catch to its boundary in `found`;
    /// panics on a missed or a false boundary, or one more than `tol` off.
    pub fn check(&self, found: &[usize], tol: usize, what: &str) -> usize {
        assert_eq!(
            found.len(),
            self.catches.len(),
            "{what}: {} boundaries for {} catches",
            found.len(),
            self.catches.len()
        );
        let worst = found
            .iter()
            .zip(&self.catches)
            .map(|(f, t)| f.abs_diff(*t))
            .max()
            .unwrap_or(0);
        assert!(worst <= tol, "{what}: a boundary {worst} frames off");
        worst
    }

    /// Length in seconds.
    pub fn seconds(&self) -> f64 {
        self.d.len() as f64 / self.rate_hz
    }
}

/// Strokes at `spm` strokes per minute for `seconds`.
pub fn steady(spm: f64, seconds: f64) -> Vec<Stroke> {
    let p = 60.0 / spm;
    vec![Stroke::new(p); (seconds / p).round() as usize]
}

/// Rate steps: `seconds` at each rate.
pub fn rate_steps(rates: &[f64], seconds: f64) -> Vec<Stroke> {
    rates.iter().flat_map(|&r| steady(r, seconds)).collect()
}

/// A continuous ramp from `from` to `to` strokes per minute over `seconds`.
pub fn ramp(from: f64, to: f64, seconds: f64) -> Vec<Stroke> {
    let mut t = 0.0;
    let mut out = Vec::new();
    while t < seconds {
        let spm = from + (to - from) * t / seconds;
        let s = Stroke::new(60.0 / spm);
        t += s.period_s;
        out.push(s);
    }
    out
}

/// Work pieces of `work_s` at `spm`, separated by the given rests held at
/// the finish (`at_catch` holds them at the catch instead).
pub fn intervals(spm: f64, work_s: f64, rests_s: &[f64], at_catch: bool) -> Vec<Stroke> {
    let mut out = steady(spm, work_s);
    for &r in rests_s {
        if at_catch {
            let mut next = steady(spm, work_s);
            if let Some(first) = next.first_mut() {
                first.catch_hold_s = r;
            }
            out.extend(next);
        } else {
            if let Some(last) = out.last_mut() {
                last.finish_hold_s = r;
            }
            out.extend(steady(spm, work_s));
        }
    }
    out
}

/// Strokes of `period_s` whose reach cycles through `reaches`.
pub fn alternating(period_s: f64, reaches: &[f64], seconds: f64) -> Vec<Stroke> {
    let mut out = steady(60.0 / period_s, seconds);
    for (k, s) in out.iter_mut().enumerate() {
        s.reach = reaches[k % reaches.len()];
    }
    out
}

/// Stroke periods cycling through `periods` (a super-period of their sum).
pub fn super_period(periods: &[f64], seconds: f64) -> Vec<Stroke> {
    let mut out = Vec::new();
    let mut t = 0.0;
    let mut k = 0;
    while t < seconds {
        let p = periods[k % periods.len()];
        out.push(Stroke::new(p));
        t += p;
        k += 1;
    }
    out
}

/// Strokes whose period drifts slowly between `lo` and `hi` seconds with a
/// seeded stroke-to-stroke jitter of `jitter` (a fraction), for `seconds`.
pub fn wandering(lo: f64, hi: f64, jitter: f64, seconds: f64, seed: u64) -> Vec<Stroke> {
    let mut rng = Noise::new(seed);
    let mut out = Vec::new();
    let mut t = 0.0;
    while t < seconds {
        let mid = lo + (hi - lo) * (0.5 + 0.5 * (t / 300.0).sin());
        let p = mid * (1.0 + jitter * (2.0 * rng.uniform() - 1.0));
        out.push(Stroke::new(p.clamp(lo, hi)));
        t += p;
    }
    out
}
