//! Small statistics shared by the detectors. One is public: [`median`], the
//! crate's one median, for a caller that reports medians beside the
//! crate's own (the text report's event percentages, say).

/// The residual sum of squares of the least-squares fit of `c (t0 - t)^2`
/// before `t0` and 0 from `t0` on (`c` at least 0) to `pts` (position,
/// residual off the level).
pub(crate) fn arrival_sse(pts: &[(f64, f64)], t0: f64) -> f64 {
    let (mut qq, mut qr, mut rr) = (0.0, 0.0, 0.0);
    for &(t, r) in pts {
        rr += r * r;
        if t < t0 {
            let q = (t0 - t) * (t0 - t);
            qq += q * q;
            qr += q * r;
        }
    }
    let c = if qq > 0.0 { (qr / qq).max(0.0) } else { 0.0 };
    rr - 2.0 * c * qr + c * c * qq
}

#[cfg(test)]
/// `p`-th percentile (0..=100, linear interpolation) of the finite values,
/// `None` when there are none. Runs in O(n) by selection.
pub(crate) fn percentile(values: impl Iterator<Item = f64>, p: f64) -> Option<f64> {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    percentile_in_place(&mut v, p)
}

/// The `p`-th percentile (0..=100, linear interpolation) of `v`, which holds only finite
/// values, in O(n) by selection; `None` when `v` is empty. The buffer is the caller's, and
/// its order is destroyed.
pub(crate) fn percentile_in_place(v: &mut [f64], p: f64) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let last = v.len() - 1;
    let pos = (p.clamp(0.0, 100.0) / 100.0) * last as f64;
    let lo = (pos.floor() as usize).min(last);
    let frac = pos - lo as f64;
    let (_, a, upper) = v.select_nth_unstable_by(lo, f64::total_cmp);
    let a = *a;
    if frac <= 0.0 || upper.is_empty() {
        return Some(a);
    }
    let b = upper.iter().copied().fold(f64::INFINITY, f64::min);
    Some(a + (b - a) * frac)
}

/// Min and max of the finite values.
pub(crate) fn min_max(values: &[f64]) -> Option<(f64, f64)> {
    values
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(None, |acc, x| match acc {
            None => Some((x, x)),
            Some((lo, hi)) => Some((lo.min(x), hi.max(x))),
        })
}

/// Up to this many values, [`median`] sorts them by insertion (faster than a
/// selection on the 5-sample neighbourhoods of the spike test).
const INSERTION_MAX: usize = 8;

/// The median of `values`, `None` when there are none; with an even count,
/// the middle two `a <= b` averaged as `a + (b - a) / 2`. The values should be
/// finite (a NaN sorts by [`f64::total_cmp`], above every number); their
/// order in the buffer is destroyed. It is the 50th percentile of the
/// robust method's percentiles, value for value.
///
/// ```
/// use motion_phases::stats::median;
///
/// assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
/// assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), Some(2.5));
/// assert_eq!(median(&mut []), None);
/// ```
pub fn median(values: &mut [f64]) -> Option<f64> {
    let m = values.len();
    if m > INSERTION_MAX {
        return percentile_in_place(values, 50.0);
    }
    for i in 1..m {
        let mut j = i;
        while j > 0
            && values
                .get(j - 1)
                .zip(values.get(j))
                .is_some_and(|(a, b)| a.total_cmp(b).is_gt())
        {
            values.swap(j - 1, j);
            j -= 1;
        }
    }
    match m {
        0 => None,
        _ if m % 2 == 1 => values.get(m / 2).copied(),
        _ => {
            let (a, b) = (values.get(m / 2 - 1)?, values.get(m / 2)?);
            Some(a + (b - a) * 0.5)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_interpolates_between_ranks() {
        let v = [4.0, 1.0, 3.0, 2.0, f64::NAN, 5.0];
        assert_eq!(percentile(v.iter().copied(), 0.0), Some(1.0));
        assert_eq!(percentile(v.iter().copied(), 100.0), Some(5.0));
        assert_eq!(percentile(v.iter().copied(), 50.0), Some(3.0));
        assert_eq!(percentile(v.iter().copied(), 12.5), Some(1.5));
        assert_eq!(percentile([f64::NAN].into_iter(), 50.0), None);
    }

    #[test]
    fn the_median_is_the_50th_percentile() {
        for v in [
            vec![3.0, 1.0, 2.0],
            vec![4.0, -1.0, 2.5, 0.0],
            vec![5.0, 1.0, 4.0, 2.0, 3.0],
            vec![0.1, 0.7, 0.3, 0.9, 0.2, 0.8, 0.4, 0.6],
            vec![9.0, 0.1, 0.7, 0.3, 0.9, 0.2, 0.8, 0.4, 0.6, 1e-9],
        ] {
            let (mut a, mut b) = (v.clone(), v.clone());
            assert_eq!(median(&mut a), percentile_in_place(&mut b, 50.0), "{v:?}");
        }
        assert_eq!(median(&mut []), None);
    }

    #[test]
    fn min_max_skips_invalid() {
        assert_eq!(
            min_max(&[f64::NAN, 2.0, f64::INFINITY, -1.0]),
            Some((-1.0, 2.0))
        );
        assert_eq!(min_max(&[f64::NAN]), None);
    }
}
