//! Building a 1-D signal from marker trajectories or an analog channel.
//!
//! A point is `Option<[T; 3]>` with `T` either `f32` (what the `c3d` crate's
//! `C3dFile::trajectory` returns, taken as it is) or `f64`: `None` (or any
//! non-finite coordinate) is an invalid sample, and every helper turns it
//! into `NaN` in the output, the crate's one convention for "no value here".
//! The arithmetic is in `f64` either way, so an `f32` trajectory gives
//! exactly what it gives widened to `f64` first.
//!
//! ```
//! use motion_phases::signal;
//!
//! // Two markers as a C3D reader hands them out: f32, None where occluded.
//! let hand: Vec<Option<[f32; 3]>> = vec![Some([3.0, 4.0, 12.0]), None];
//! let post: Vec<Option<[f32; 3]>> = vec![Some([0.0; 3]), Some([0.0; 3])];
//! let d = signal::distance(&hand, &post)?;
//! assert_eq!(d[0], 13.0);
//! assert!(d[1].is_nan());
//! # Ok::<(), motion_phases::Error>(())
//! ```

use crate::error::Error;

/// One marker sample: `None` when the marker is invalid (occluded, or a C3D
/// residual below zero). `T` is `f64` unless named: `Point<f32>` is what a
/// C3D reader returns.
pub type Point<T = f64> = Option<[T; 3]>;

/// A coordinate type the helpers take: `f32` or `f64`, widened to `f64`
/// before any arithmetic.
pub trait Coordinate: Copy + Into<f64> {}

impl Coordinate for f32 {}
impl Coordinate for f64 {}

/// A coordinate axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// First coordinate.
    X,
    /// Second coordinate.
    Y,
    /// Third coordinate.
    Z,
}

impl Axis {
    fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// A coordinate plane, for distances that ignore one axis (e.g. the
/// horizontal plane, so a hand's height does not count).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// X and Y.
    Xy,
    /// X and Z.
    Xz,
    /// Y and Z.
    Yz,
}

impl Plane {
    fn axes(self) -> [usize; 2] {
        match self {
            Plane::Xy => [0, 1],
            Plane::Xz => [0, 2],
            Plane::Yz => [1, 2],
        }
    }
}

/// The point in `f64`, `None` when it is invalid or a coordinate is not finite.
fn finite<T: Coordinate>(p: &Point<T>) -> Option<[f64; 3]> {
    let c = p.as_ref()?.map(Into::into);
    c.iter().all(|v| v.is_finite()).then_some(c)
}

fn same_len<A, B>(a: &[A], b: &[B]) -> Result<(), Error> {
    if a.len() == b.len() {
        Ok(())
    } else {
        Err(Error::LengthMismatch {
            left: a.len(),
            right: b.len(),
        })
    }
}

fn pairwise<T: Coordinate>(
    a: &[Point<T>],
    b: &[Point<T>],
    f: impl Fn([f64; 3], [f64; 3]) -> f64,
) -> Result<Vec<f64>, Error> {
    same_len(a, b)?;
    Ok(a.iter()
        .zip(b)
        .map(|(p, q)| match (finite(p), finite(q)) {
            (Some(p), Some(q)) => f(p, q),
            _ => f64::NAN,
        })
        .collect())
}

/// Points from raw coordinates and C3D residuals: a negative residual (or a
/// non-finite coordinate) makes the sample invalid, so a BTK-style `0, 0, 0`
/// never leaks in as a real position.
///
/// # Errors
/// [`Error::LengthMismatch`] when the two series differ in length.
pub fn points_from_residuals<T: Coordinate, R: Coordinate>(
    xyz: &[[T; 3]],
    residual: &[R],
) -> Result<Vec<Point<T>>, Error> {
    same_len(xyz, residual)?;
    Ok(xyz
        .iter()
        .zip(residual)
        .map(|(p, &r)| {
            let valid = r.into() >= 0.0 && finite(&Some(*p)).is_some();
            valid.then_some(*p)
        })
        .collect())
}

/// 3-D Euclidean distance per sample: the paper's signal (moving marker to
/// reference marker).
///
/// # Errors
/// [`Error::LengthMismatch`] when the two trajectories differ in length.
pub fn distance<T: Coordinate>(a: &[Point<T>], b: &[Point<T>]) -> Result<Vec<f64>, Error> {
    pairwise(a, b, |p, q| {
        let [dx, dy, dz] = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
        (dx * dx + dy * dy + dz * dz).sqrt()
    })
}

/// Distance within a plane (the third axis ignored).
///
/// # Errors
/// [`Error::LengthMismatch`] when the two trajectories differ in length.
pub fn planar_distance<T: Coordinate>(
    a: &[Point<T>],
    b: &[Point<T>],
    plane: Plane,
) -> Result<Vec<f64>, Error> {
    let [i, j] = plane.axes();
    pairwise(a, b, move |p, q| {
        let di = p.get(i).zip(q.get(i)).map_or(f64::NAN, |(u, v)| u - v);
        let dj = p.get(j).zip(q.get(j)).map_or(f64::NAN, |(u, v)| u - v);
        di.hypot(dj)
    })
}

/// Distance to a fixed point, e.g. the median position of a reference
/// marker that is truly static, so its gaps do not become gaps here.
pub fn distance_to_point<T: Coordinate>(a: &[Point<T>], fixed: [f64; 3]) -> Vec<f64> {
    a.iter()
        .map(|p| match finite(p) {
            Some(p) => {
                let [dx, dy, dz] = [p[0] - fixed[0], p[1] - fixed[1], p[2] - fixed[2]];
                (dx * dx + dy * dy + dz * dz).sqrt()
            }
            None => f64::NAN,
        })
        .collect()
}

/// One coordinate of a marker (e.g. the position along the erg's rail).
pub fn coordinate<T: Coordinate>(a: &[Point<T>], axis: Axis) -> Vec<f64> {
    let k = axis.index();
    a.iter()
        .map(|p| {
            finite(p)
                .and_then(|c| c.get(k).copied())
                .unwrap_or(f64::NAN)
        })
        .collect()
}

/// One coordinate of the difference `a - b` (e.g. heel minus sacrum along
/// the walking direction, Zeni's gait signal).
///
/// # Errors
/// [`Error::LengthMismatch`] when the two trajectories differ in length.
pub fn coordinate_difference<T: Coordinate>(
    a: &[Point<T>],
    b: &[Point<T>],
    axis: Axis,
) -> Result<Vec<f64>, Error> {
    let k = axis.index();
    pairwise(a, b, move |p, q| {
        p.get(k).zip(q.get(k)).map_or(f64::NAN, |(u, v)| u - v)
    })
}

/// A marker's speed in units per second, by central differences (one-sided
/// at the ends). A sample whose neighbours are invalid has no speed.
///
/// # Errors
/// [`Error::InvalidRate`] when `rate_hz` is not finite and above 0.
pub fn speed<T: Coordinate>(a: &[Point<T>], rate_hz: f64) -> Result<Vec<f64>, Error> {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(Error::InvalidRate { rate_hz });
    }
    let n = a.len();
    let at = |i: usize| a.get(i).and_then(finite);
    Ok((0..n)
        .map(|i| {
            let prev = i.checked_sub(1).and_then(at);
            let next = at(i + 1);
            let here = at(i);
            let (p, q, steps) = match (prev, here, next) {
                (Some(p), _, Some(q)) => (p, q, 2.0),
                (None, Some(h), Some(q)) => (h, q, 1.0),
                (Some(p), Some(h), None) => (p, h, 1.0),
                _ => return f64::NAN,
            };
            let [dx, dy, dz] = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
            (dx * dx + dy * dy + dz * dz).sqrt() * rate_hz / steps
        })
        .collect())
}

/// An analog channel with a validity mask (`false` = invalid), e.g. a
/// force-plate channel with dropouts; non-finite values are invalid too.
///
/// # Errors
/// [`Error::LengthMismatch`] when the values and the mask differ in length.
pub fn analog<T: Coordinate>(values: &[T], valid: &[bool]) -> Result<Vec<f64>, Error> {
    same_len(values, valid)?;
    Ok(values
        .iter()
        .zip(valid)
        .map(|(&v, &ok)| {
            let v: f64 = v.into();
            if ok && v.is_finite() {
                v
            } else {
                f64::NAN
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: [Point; 3] = [Some([3.0, 4.0, 12.0]), None, Some([1.0, 1.0, 1.0])];
    const O: [Point; 3] = [Some([0.0; 3]), Some([0.0; 3]), Some([1.0, f64::NAN, 1.0])];

    #[test]
    fn distances_mark_invalid_samples_nan() {
        let d = distance(&A, &O).unwrap();
        assert_eq!(d[0], 13.0);
        assert!(d[1].is_nan() && d[2].is_nan());
        let p = planar_distance(&A, &O, Plane::Xy).unwrap();
        assert_eq!(p[0], 5.0);
        assert_eq!(distance_to_point(&A, [0.0; 3])[0], 13.0);
        assert_eq!(coordinate(&A, Axis::Z)[0], 12.0);
        assert_eq!(coordinate_difference(&A, &O, Axis::Y).unwrap()[0], 4.0);
        assert_eq!(
            distance(&A, &O[..2]),
            Err(Error::LengthMismatch { left: 3, right: 2 })
        );
    }

    #[test]
    fn residuals_below_zero_are_invalid() {
        let pts = points_from_residuals(&[[0.0; 3], [1.0, 2.0, 3.0]], &[-1.0, 0.5]).unwrap();
        assert_eq!(pts, vec![None, Some([1.0, 2.0, 3.0])]);
    }

    #[test]
    fn f32_trajectories_give_what_they_give_widened() {
        let a32: Vec<Point<f32>> = vec![Some([0.1, 0.2, 0.3]), None, Some([1.5, f32::NAN, 0.0])];
        let b32: Vec<Point<f32>> = vec![Some([1.0, -2.0, 0.7]); 3];
        let widen = |v: &[Point<f32>]| -> Vec<Point> {
            v.iter().map(|p| p.map(|c| c.map(f64::from))).collect()
        };
        let (a64, b64) = (widen(&a32), widen(&b32));
        let same = |x: Vec<f64>, y: Vec<f64>| {
            assert_eq!(x.len(), y.len());
            for (u, v) in x.iter().zip(&y) {
                assert!(u.to_bits() == v.to_bits(), "{x:?} vs {y:?}");
            }
        };
        same(distance(&a32, &b32).unwrap(), distance(&a64, &b64).unwrap());
        same(
            planar_distance(&a32, &b32, Plane::Xz).unwrap(),
            planar_distance(&a64, &b64, Plane::Xz).unwrap(),
        );
        same(coordinate(&a32, Axis::Y), coordinate(&a64, Axis::Y));
        same(
            coordinate_difference(&a32, &b32, Axis::X).unwrap(),
            coordinate_difference(&a64, &b64, Axis::X).unwrap(),
        );
        same(speed(&b32, 100.0).unwrap(), speed(&b64, 100.0).unwrap());
        same(
            distance_to_point(&a32, [0.5; 3]),
            distance_to_point(&a64, [0.5; 3]),
        );
        let pts = points_from_residuals(&[[1.0f32, 2.0, 3.0]; 2], &[0.5f32, -1.0]).unwrap();
        assert_eq!(pts, vec![Some([1.0f32, 2.0, 3.0]), None]);
        let a = analog(&[1.5f32, 2.0], &[true, true]).unwrap();
        assert_eq!(a, [1.5, 2.0]);
    }

    #[test]
    fn speed_uses_central_differences() {
        let pts: Vec<Point> = (0..5).map(|i| Some([2.0 * i as f64, 0.0, 0.0])).collect();
        let s = speed(&pts, 100.0).unwrap();
        assert!(s.iter().all(|v| (v - 200.0).abs() < 1e-9), "{s:?}");
        assert!(speed(&pts, 0.0).is_err());
        let a = analog(&[1.0, 2.0], &[true, false]).unwrap();
        assert!(a[0] == 1.0 && a[1].is_nan());
    }
}
