//! Runs of samples beyond a threshold, and where in a run its extreme is: the steps the
//! paper's method ([`crate::paper`]) and the robust method ([`crate::robust`]) share. Both
//! methods import them from here; neither imports the other.

/// A run of samples beyond the midline (or threshold), `start..=end`, and
/// whether a crossing bounds it on each side.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Run {
    pub start: usize,
    pub end: usize,
    pub bounded: bool,
}

/// The maximal runs of samples beyond the threshold, from each sample's side: `Some(true)`
/// beyond, `Some(false)` within, `None` keeps the previous state. A run opened and closed by a
/// crossing is `bounded`; one touching either end of the signal is not.
pub(crate) fn runs_beyond(len: usize, sides: impl IntoIterator<Item = Option<bool>>) -> Vec<Run> {
    let mut runs = Vec::new();
    // None until the first sample that decides a side.
    let mut state: Option<bool> = None;
    let (mut start, mut bounded) = (0usize, false);
    for (i, side) in sides.into_iter().enumerate() {
        let Some(new) = side else { continue };
        match (state, new) {
            (None, true) => {
                start = i;
                bounded = false;
            }
            (Some(false), true) => {
                start = i;
                bounded = true;
            }
            (Some(true), false) => runs.push(Run {
                start,
                end: i - 1,
                bounded,
            }),
            _ => {}
        }
        state = Some(new);
    }
    if state == Some(true) {
        runs.push(Run {
            start,
            end: len.saturating_sub(1),
            bounded: false,
        });
    }
    runs
}

/// First sample of the most extreme value (`sign * d` smallest) among the
/// valid samples of `start..=end`: the first frame of a flat bottom.
pub(crate) fn first_extreme(
    d: &[f64],
    valid: &[bool],
    start: usize,
    end: usize,
    sign: f64,
) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (k, (&v, &ok)) in d
        .get(start..=end)?
        .iter()
        .zip(valid.get(start..=end)?)
        .enumerate()
    {
        if !ok || !v.is_finite() {
            continue;
        }
        let x = sign * v;
        if best.is_none_or(|(_, b)| x < b) {
            best = Some((start + k, x));
        }
    }
    best.map(|(i, _)| i)
}

/// True when a neighbour of `index` is invalid.
pub(crate) fn near_gap(valid: &[bool], index: usize) -> bool {
    let left = index.checked_sub(1).and_then(|i| valid.get(i)) == Some(&false);
    let right = valid.get(index + 1) == Some(&false);
    left || right
}
