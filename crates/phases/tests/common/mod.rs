//! Synthetic signals of known truth for the integration tests.
#![allow(dead_code)]

use std::f64::consts::PI;

pub mod session;

/// SplitMix64 with Box-Muller normals, seeded, so tests need no `rand`: the
/// session generator's.
pub use session::Noise as Rng;

/// One stroke: from a catch (minimum) up to a finish (maximum), an optional
/// hold at the finish, and down to the next catch; half-cosine flanks.
#[derive(Clone, Debug)]
pub struct Stroke {
    pub catch: i64,
    pub catch_value: f64,
    pub finish: i64,
    pub finish_value: f64,
    pub hold: i64,
}

/// A rowing-like wave defined by its strokes; the last stroke's next catch
/// is `end_catch`.
#[derive(Clone, Debug)]
pub struct Wave {
    pub strokes: Vec<Stroke>,
    pub end_catch: (i64, f64),
}

fn half_cosine(a: f64, b: f64, j: i64, m: i64) -> f64 {
    if m <= 0 {
        return b;
    }
    a + (b - a) * (1.0 - (PI * j as f64 / m as f64).cos()) / 2.0
}

impl Wave {
    pub fn value(&self, i: i64) -> f64 {
        for (k, s) in self.strokes.iter().enumerate() {
            let (next, next_v) = self
                .strokes
                .get(k + 1)
                .map_or(self.end_catch, |n| (n.catch, n.catch_value));
            if i >= s.catch && i < next {
                let hold_end = s.finish + s.hold;
                return if i <= s.finish {
                    half_cosine(
                        s.catch_value,
                        s.finish_value,
                        i - s.catch,
                        s.finish - s.catch,
                    )
                } else if i <= hold_end {
                    s.finish_value
                } else {
                    half_cosine(s.finish_value, next_v, i - hold_end, next - hold_end)
                };
            }
        }
        f64::NAN
    }

    pub fn sample(&self, n: usize) -> Vec<f64> {
        (0..n as i64).map(|i| self.value(i)).collect()
    }

    /// The catches inside `0..n` (the true minima boundaries).
    pub fn catches(&self, n: usize) -> Vec<usize> {
        self.strokes
            .iter()
            .map(|s| s.catch)
            .chain([self.end_catch.0])
            .filter(|&c| c >= 0 && (c as usize) < n)
            .map(|c| c as usize)
            .collect()
    }
}

pub const LO: f64 = 340.0;
pub const HI: f64 = 1500.0;
pub const RANGE: f64 = HI - LO;
pub const RATE: f64 = 100.0;

/// The research note's base signal at 100 Hz: strokes of about 1.55 s
/// (seeded jitter of up to +-6 frames), drive 35 % of the stroke, range
/// 340-1500 mm, starting and ending mid-recovery. `hold_at` adds a rest
/// (in frames) at one stroke's finish.
pub fn rowing(seed: u64, strokes: usize, hold_at: Option<(usize, i64)>) -> (Wave, usize) {
    let mut rng = Rng::new(seed);
    let mut catch = 100i64;
    let mut list = Vec::new();
    for k in 0..strokes + 1 {
        let len = 155 + (rng.uniform() * 13.0) as i64 - 6;
        let drive = (0.35 * len as f64).round() as i64;
        let hold = match hold_at {
            Some((at, h)) if at == k => h,
            _ => 0,
        };
        list.push(Stroke {
            catch,
            catch_value: LO,
            finish: catch + drive,
            finish_value: HI,
            hold,
        });
        catch += len + hold;
    }
    // A virtual stroke before the start so the signal begins mid-recovery.
    list.insert(
        0,
        Stroke {
            catch: 100 - 155,
            catch_value: LO,
            finish: 100 - 155 + 54,
            finish_value: HI,
            hold: 0,
        },
    );
    let last = list
        .pop()
        .map(|s| (s.catch, s.catch_value))
        .unwrap_or((catch, LO));
    let n = (last.0 - 60) as usize;
    (
        Wave {
            strokes: list,
            end_catch: (last.0 + 155, LO),
        },
        n,
    )
}

/// Asserts that `found` matches `truth` one to one within `tol` samples.
pub fn assert_matches(found: &[usize], truth: &[usize], tol: usize, what: &str) {
    assert_eq!(
        found.len(),
        truth.len(),
        "{what}: found {found:?}\n truth {truth:?}"
    );
    for (f, t) in found.iter().zip(truth) {
        assert!(
            f.abs_diff(*t) <= tol,
            "{what}: boundary {f} vs true {t}\n found {found:?}\n truth {truth:?}"
        );
    }
}

/// Largest error of `found` against `truth` (same length assumed).
pub fn max_error(found: &[usize], truth: &[usize]) -> usize {
    found
        .iter()
        .zip(truth)
        .map(|(f, t)| f.abs_diff(*t))
        .max()
        .unwrap_or(0)
}
