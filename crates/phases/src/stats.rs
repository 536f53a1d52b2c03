//! Small NaN-aware statistics shared by the detectors.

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

/// Median of up to a handful of values (they are copied).
pub(crate) fn small_median(values: &mut [f64]) -> Option<f64> {
    percentile_in_place(values, 50.0)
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
    fn min_max_skips_invalid() {
        assert_eq!(
            min_max(&[f64::NAN, 2.0, f64::INFINITY, -1.0]),
            Some((-1.0, 2.0))
        );
        assert_eq!(min_max(&[f64::NAN]), None);
    }
}
