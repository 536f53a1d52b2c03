//! The one error type of the crate.

use std::fmt;

/// Why a segmentation (or a signal helper) could not run at all.
///
/// A signal that runs but yields fewer than two boundaries is *not* an error:
/// it gives a [`Segmentation`](crate::Segmentation) with no phases and a
/// [`Warning::FewBoundaries`](crate::Warning::FewBoundaries), so a caller can
/// still print the diagnostics.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// The signal has no samples.
    Empty,
    /// Every sample is invalid (NaN or infinite).
    NoValidSamples {
        /// Number of samples in the signal.
        len: usize,
    },
    /// The valid samples span no range, so no midline can separate them.
    Constant {
        /// The value every (robustly chosen) extreme has.
        value: f64,
    },
    /// The sample rate is not a finite number above zero.
    InvalidRate {
        /// The rate that was given, in Hz.
        rate_hz: f64,
    },
    /// A configuration value is out of its allowed range.
    InvalidParameter {
        /// The option's name, as in [`RobustOptions`](crate::RobustOptions).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What the value must satisfy.
        expected: &'static str,
    },
    /// Two series that must be sample-aligned have different lengths.
    LengthMismatch {
        /// Length of the first series.
        left: usize,
        /// Length of the second series.
        right: usize,
    },
    /// A phase range does not fit the signal it is read from.
    PhaseOutOfBounds {
        /// The phase's inclusive end sample.
        end: usize,
        /// The signal's length.
        len: usize,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Empty => write!(f, "signal is empty"),
            Error::NoValidSamples { len } => {
                write!(
                    f,
                    "signal has no valid samples (all {len} are NaN or infinite)"
                )
            }
            Error::Constant { value } => {
                write!(f, "signal is constant at {value}, so it has no midline")
            }
            Error::InvalidRate { rate_hz } => {
                write!(
                    f,
                    "sample rate must be finite and above 0 Hz, got {rate_hz}"
                )
            }
            Error::InvalidParameter {
                name,
                value,
                expected,
            } => write!(f, "option {name} = {value} is invalid: expected {expected}"),
            Error::LengthMismatch { left, right } => {
                write!(f, "series lengths differ: {left} vs {right} samples")
            }
            Error::PhaseOutOfBounds { end, len } => {
                write!(
                    f,
                    "phase ends at sample {end} but the signal has {len} samples"
                )
            }
        }
    }
}

impl std::error::Error for Error {}
