//! The comparison of a file's phases: motion-phases' [`Comparison`], the one comparison schema
//! (the report's `comparison`), built for the phases of a cut.

use motion_phases::compare::{self as cmp, Comparison, Spread};

/// Compares `phases` (the phases with statistics) on `values`; without a signal only the
/// durations are compared. The spread of the durations is that of `durations`, every phase's
/// (a phase cut at events with no valid sample has a duration but no statistics).
pub(crate) fn build(
    values: Option<&[f64]>,
    phases: &[motion_phases::Phase],
    durations: &[f64],
) -> Result<Comparison, motion_phases::Error> {
    let Some(values) = values else {
        return Ok(Comparison::of_durations(cmp::DEFAULT_POINTS, durations));
    };
    let mut c = cmp::compare(values, phases, cmp::DEFAULT_POINTS)?;
    c.spread.duration_s = Spread::of(durations.iter().copied());
    Ok(c)
}
