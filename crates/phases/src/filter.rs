//! Zero-phase Butterworth low-pass (forward-backward, like `filtfilt`).

/// One second-order (or first-order, `b2 = a2 = 0`) section, normalised so
/// that `a0 = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    b0: f64,
    b1: f64,
    b2: f64,
    a1: f64,
    a2: f64,
}

impl Section {
    /// Runs the section over `x` in place (direct form II transposed),
    /// starting in the steady state of a constant input `x[0]`, so a
    /// filtered series does not start with a step transient.
    fn run(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else { return };
        let mut z2 = (self.b2 - self.a2) * x0;
        let mut z1 = (self.b1 - self.a1) * x0 + z2;
        for v in x.iter_mut() {
            let input = *v;
            let y = self.b0 * input + z1;
            z1 = self.b1 * input - self.a1 * y + z2;
            z2 = self.b2 * input - self.a2 * y;
            *v = y;
        }
    }

    /// [`Section::run`] over several series of the same length at once: each series' values
    /// are those of its own run, but the independent recurrences interleave, so the
    /// processor overlaps them instead of waiting on one. Series of unequal lengths are run
    /// one by one.
    fn run_each<const N: usize>(&self, xs: &mut [Vec<f64>; N]) {
        let n = xs.first().map_or(0, Vec::len);
        if n == 0 || xs.iter().any(|x| x.len() != n) {
            xs.iter_mut().for_each(|x| self.run(x));
            return;
        }
        let mut z2: [f64; N] = std::array::from_fn(|k| (self.b2 - self.a2) * xs[k][0]);
        let mut z1: [f64; N] = std::array::from_fn(|k| (self.b1 - self.a1) * xs[k][0] + z2[k]);
        // Sample i of every series, then sample i + 1: indexing both ways is the point.
        #[allow(clippy::needless_range_loop)]
        for i in 0..n {
            for k in 0..N {
                let input = xs[k][i];
                let y = self.b0 * input + z1[k];
                z1[k] = self.b1 * input - self.a1 * y + z2[k];
                z2[k] = self.b2 * input - self.a2 * y;
                xs[k][i] = y;
            }
        }
    }
}

/// A Butterworth low-pass of a given order as cascaded sections, designed by
/// the bilinear transform with a prewarped cutoff.
#[derive(Debug, Clone, PartialEq)]
pub struct Butterworth {
    sections: Vec<Section>,
    pad: usize,
}

impl Butterworth {
    /// Designs an `order`-th order low-pass at `cutoff_hz` for `rate_hz`.
    /// Returns `None` unless `0 < cutoff < rate / 2` and `order >= 1`.
    pub fn lowpass(order: usize, cutoff_hz: f64, rate_hz: f64) -> Option<Self> {
        if order == 0 || !(cutoff_hz > 0.0 && cutoff_hz < rate_hz / 2.0) || !rate_hz.is_finite() {
            return None;
        }
        let k = (std::f64::consts::PI * cutoff_hz / rate_hz).tan();
        let mut sections = Vec::new();
        for j in 0..order / 2 {
            let theta = (2 * j + 1) as f64 * std::f64::consts::PI / (2 * order) as f64;
            let q = 1.0 / (2.0 * theta.sin());
            let norm = 1.0 / (1.0 + k / q + k * k);
            let b0 = k * k * norm;
            sections.push(Section {
                b0,
                b1: 2.0 * b0,
                b2: b0,
                a1: 2.0 * (k * k - 1.0) * norm,
                a2: (1.0 - k / q + k * k) * norm,
            });
        }
        if order % 2 == 1 {
            let b0 = k / (1.0 + k);
            sections.push(Section {
                b0,
                b1: b0,
                b2: 0.0,
                a1: (k - 1.0) / (k + 1.0),
                a2: 0.0,
            });
        }
        // Pad by about three time constants so edge transients settle.
        let pad = (3.0 * rate_hz / cutoff_hz).ceil() as usize;
        Some(Butterworth { sections, pad })
    }

    fn run(&self, x: &mut [f64]) {
        for s in &self.sections {
            s.run(x);
        }
    }

    /// Filters `x` forward then backward, so the result has no phase lag
    /// (an extreme stays where it was) and the magnitude response squared.
    /// The ends are padded by odd reflection. `x` must be all finite.
    pub fn filtfilt(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        let (Some(&first), Some(&last)) = (x.first(), x.last()) else {
            return Vec::new();
        };
        if n < 2 {
            return x.to_vec();
        }
        let pad = self.pad.min(n - 1);
        let mut ext = Vec::with_capacity(n + 2 * pad);
        ext.extend(x.iter().skip(1).take(pad).rev().map(|v| 2.0 * first - v));
        ext.extend_from_slice(x);
        ext.extend(x.iter().rev().skip(1).take(pad).map(|v| 2.0 * last - v));
        self.run(&mut ext);
        ext.reverse();
        self.run(&mut ext);
        ext.reverse();
        ext.into_iter().skip(pad).take(n).collect()
    }

    /// [`Butterworth::filtfilt`] of each of `xs` (of one length, as a marker's three
    /// coordinates are), with the same values, the series filtered together: a recursive
    /// filter waits on its last output, and interleaving independent series fills that wait.
    pub fn filtfilt_each<const N: usize>(&self, xs: [&[f64]; N]) -> [Vec<f64>; N] {
        let n = xs.first().map_or(0, |x| x.len());
        if n < 2 || xs.iter().any(|x| x.len() != n) {
            return xs.map(|x| self.filtfilt(x));
        }
        let pad = self.pad.min(n - 1);
        let mut ext: [Vec<f64>; N] = xs.map(|x| {
            let (first, last) = (x[0], x[n - 1]);
            let mut e = Vec::with_capacity(n + 2 * pad);
            e.extend(x.iter().skip(1).take(pad).rev().map(|v| 2.0 * first - v));
            e.extend_from_slice(x);
            e.extend(x.iter().rev().skip(1).take(pad).map(|v| 2.0 * last - v));
            e
        });
        for s in &self.sections {
            s.run_each(&mut ext);
        }
        ext.iter_mut().for_each(|e| e.reverse());
        for s in &self.sections {
            s.run_each(&mut ext);
        }
        ext.map(|mut e| {
            e.reverse();
            e.drain(..pad);
            e.truncate(n);
            e
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(freq: f64, rate: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| (2.0 * std::f64::consts::PI * freq * i as f64 / rate).sin())
            .collect()
    }

    fn amplitude(x: &[f64]) -> f64 {
        // Ignore the ends; the middle is the steady state.
        let mid = &x[x.len() / 4..3 * x.len() / 4];
        mid.iter().fold(0.0f64, |a, v| a.max(v.abs()))
    }

    #[test]
    fn filtering_together_gives_each_series_its_own_values() {
        for order in 1..=5 {
            let f = Butterworth::lowpass(order, 6.0, 200.0).unwrap();
            let (a, b, c) = (sine(1.3, 200.0, 900), sine(7.0, 200.0, 900), vec![2.5; 900]);
            let together = f.filtfilt_each([&a[..], &b[..], &c[..]]);
            assert_eq!(together, [f.filtfilt(&a), f.filtfilt(&b), f.filtfilt(&c)]);
            let short = f.filtfilt_each([&a[..1], &b[..1]]);
            assert_eq!(short, [f.filtfilt(&a[..1]), f.filtfilt(&b[..1])]);
            let uneven = f.filtfilt_each([&a[..], &b[..10]]);
            assert_eq!(uneven, [f.filtfilt(&a), f.filtfilt(&b[..10])]);
        }
    }

    #[test]
    fn dc_passes_unchanged() {
        for order in 1..=8 {
            let f = Butterworth::lowpass(order, 6.0, 100.0).unwrap();
            let y = f.filtfilt(&[3.5; 500]);
            assert!(y.iter().all(|v| (v - 3.5).abs() < 1e-9), "order {order}");
        }
    }

    #[test]
    fn cutoff_is_half_power_per_pass_so_quarter_after_filtfilt() {
        // |H(fc)| = 1/sqrt(2) per pass, so forward-backward gives 1/2.
        let f = Butterworth::lowpass(2, 5.0, 200.0).unwrap();
        let y = f.filtfilt(&sine(5.0, 200.0, 4000));
        assert!((amplitude(&y) - 0.5).abs() < 0.01, "{}", amplitude(&y));
    }

    #[test]
    fn stopband_is_attenuated_and_passband_kept_without_lag() {
        let f = Butterworth::lowpass(4, 5.0, 200.0).unwrap();
        let high = f.filtfilt(&sine(40.0, 200.0, 4000));
        assert!(amplitude(&high) < 1e-4);
        let low = sine(0.5, 200.0, 4000);
        let y = f.filtfilt(&low);
        let err = low[1000..3000]
            .iter()
            .zip(&y[1000..3000])
            .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
        assert!(err < 1e-3, "zero phase, unit gain in the passband: {err}");
    }

    #[test]
    fn design_rejects_impossible_cutoffs() {
        assert!(Butterworth::lowpass(2, 50.0, 100.0).is_none());
        assert!(Butterworth::lowpass(2, 0.0, 100.0).is_none());
        assert!(Butterworth::lowpass(0, 5.0, 100.0).is_none());
        assert!(Butterworth::lowpass(2, f64::NAN, 100.0).is_none());
    }
}
