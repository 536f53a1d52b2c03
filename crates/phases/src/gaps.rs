//! Runs of invalid samples and their linear interpolation.

/// One run of invalid samples, `start..=end`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Gap {
    pub start: usize,
    pub end: usize,
    /// Valid samples exist on both sides, so it can be interpolated.
    pub interior: bool,
}

impl Gap {
    pub fn len(&self) -> usize {
        self.end - self.start + 1
    }
}

/// Every run of `false` in `valid`.
pub(crate) fn find_gaps(valid: &[bool]) -> Vec<Gap> {
    let mut gaps = Vec::new();
    let mut start = None;
    for (i, &v) in valid.iter().enumerate() {
        match (v, start) {
            (false, None) => start = Some(i),
            (true, Some(s)) => {
                gaps.push(Gap {
                    start: s,
                    end: i - 1,
                    interior: s > 0,
                });
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        gaps.push(Gap {
            start: s,
            end: valid.len() - 1,
            interior: false,
        });
    }
    gaps
}

/// Fills `gap` in `x` by a straight line between its valid neighbours.
/// Does nothing for an edge gap.
pub(crate) fn interpolate(x: &mut [f64], gap: Gap) {
    if !gap.interior {
        return;
    }
    let (Some(&a), Some(&b)) = (x.get(gap.start.wrapping_sub(1)), x.get(gap.end + 1)) else {
        return;
    };
    let span = (gap.len() + 1) as f64;
    for (k, v) in x.iter_mut().enumerate().take(gap.end + 1).skip(gap.start) {
        let t = (k + 1 - gap.start) as f64 / span;
        *v = a + (b - a) * t;
    }
}

/// A copy of `x` with every gap filled: interior ones linearly, edge ones
/// with the nearest valid value. For filters and the period estimate,
/// which need a continuous series; callers restore NaN where needed.
pub(crate) fn fill_all(x: &[f64], gaps: &[Gap]) -> Vec<f64> {
    let mut y = x.to_vec();
    for &g in gaps {
        if g.interior {
            interpolate(&mut y, g);
        } else {
            let fill = if g.start == 0 {
                y.get(g.end + 1).copied()
            } else {
                y.get(g.start.wrapping_sub(1)).copied()
            };
            if let Some(f) = fill {
                for v in y.iter_mut().take(g.end + 1).skip(g.start) {
                    *v = f;
                }
            }
        }
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaps_are_found_and_interior_ones_interpolated() {
        let x = [f64::NAN, 1.0, f64::NAN, f64::NAN, 4.0, f64::NAN];
        let valid: Vec<bool> = x.iter().map(|v| v.is_finite()).collect();
        let gaps = find_gaps(&valid);
        assert_eq!(
            gaps,
            vec![
                Gap {
                    start: 0,
                    end: 0,
                    interior: false
                },
                Gap {
                    start: 2,
                    end: 3,
                    interior: true
                },
                Gap {
                    start: 5,
                    end: 5,
                    interior: false
                },
            ]
        );
        let filled = fill_all(&x, &gaps);
        assert_eq!(filled, vec![1.0, 1.0, 2.0, 3.0, 4.0, 4.0]);
    }
}
