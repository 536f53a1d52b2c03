//! Cut a repetitive motion signal (rowing strokes, gait cycles,
//! repetitions) into phases.
//!
//! ```
//! use motion_phases::{detect, Config};
//!
//! // Five strokes at 100 Hz: a catch (minimum) every 150 samples.
//! let d: Vec<f64> = (0..800)
//!     .map(|i| 900.0 - 500.0 * (2.0 * std::f64::consts::PI * (i as f64 - 50.0) / 150.0).cos())
//!     .collect();
//! let seg = detect(&d, 100.0, &Config::default())?;
//! let starts: Vec<usize> = seg.phases.iter().map(|p| p.start).collect();
//! assert_eq!(starts, [50, 200, 350, 500]);
//! assert_eq!(seg.phases[0].frames, 151); // inclusive: both boundaries count
//! assert_eq!(seg.phases[0].opposite, 125); // the maximum between two catches
//! # Ok::<(), motion_phases::Error>(())
//! ```
//!
//! The input is a plain `&[f64]` plus a sample rate, no file format: `NaN`
//! (or any non-finite value) marks an invalid sample. [`signal`] builds such
//! series from marker trajectories (`Option<[f32; 3]>` per sample, as the
//! `c3d` crate returns them, or `Option<[f64; 3]>`).
//! All indices are 0-based sample indices; add a file's first frame number
//! when printing them.
//!
//! Two methods:
//! - [`Method::Paper`] reproduces Kowalczyk & Skublewska-Paszkowska's
//!   rowing method exactly: midline `(max + min) / 2`, a sample is below
//!   when `d < midline` (on the midline or invalid keeps the previous
//!   state), each run below the midline with a crossing on both sides gives
//!   its minimum (first frame of a flat bottom), phase `k` runs from minimum
//!   `k` to minimum `k + 1` inclusive.
//! - [`Method::Robust`] (the default) finds the same phases on a clean
//!   signal and survives gaps, spikes, noise near the midline, rests, drift
//!   and fading amplitude. Its [`RobustOptions`] ride in the variant, so the
//!   paper's method cannot be given any:
//!
//! ```
//! use motion_phases::{Config, RobustOptions};
//!
//! let config = Config::robust_with(RobustOptions {
//!     lowpass_hz: Some(6.0),
//!     ..RobustOptions::default()
//! });
//! assert_eq!(config.robust_options().map(|o| o.lowpass_hz), Some(Some(6.0)));
//! assert!(Config::paper().robust_options().is_none());
//! ```
//!
//! Phases carry the paper's statistics and more (duration in seconds, the
//! opposite extreme, drive / recovery times, rate per minute); [`compare()`]
//! time-normalises them and names the most and least typical.
//!
//! A [`Segmentation`] explains itself: each boundary's [`Reason`], each
//! phase's [`PhaseFlag`]s and each [`Warning`] (with a stable tag,
//! [`Warning::code`]). Those three enums are `#[non_exhaustive]`: a new
//! reason, flag or warning is not a breaking change, so a `match` on them
//! needs a `_` arm.
//!
//! # Cargo features
//! - `serde` (off by default): `Serialize` on the configuration and on every
//!   result type, in the JSON form a CLI prints (`snake_case` tags; a warning
//!   is `{"kind": "few_boundaries", ...}`, its `kind` being
//!   [`Warning::code`]; [`PeriodSource`] and [`MethodKind`] are plain
//!   strings).
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
#![cfg_attr(test, allow(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

mod config;
mod error;
mod gaps;
mod metrics;
mod paper;
mod result;
mod robust;
mod runs;

pub mod compare;
pub mod filter;
pub mod period;
pub mod signal;
pub mod stats;

pub use compare::{compare, Comparison, PhaseComparison};
pub use config::{Boundary, Config, Method, MethodKind, RobustOptions};
pub use error::Error;
pub use result::{
    BoundaryInfo, LocalThreshold, Located, Params, PeriodSource, Phase, PhaseFlag, PhaseLocal,
    Reason, RobustParams, Segmentation, Warning,
};

/// Segments `signal` (NaN = invalid sample) sampled at `rate_hz` into phases.
///
/// Fewer than two boundaries is not an error: the result then has no phases
/// and a [`Warning::FewBoundaries`].
///
/// # Errors
/// [`Error::Empty`], [`Error::InvalidRate`], [`Error::NoValidSamples`],
/// [`Error::Constant`] (no midline exists), or [`Error::InvalidParameter`]
/// for a robust option out of range.
pub fn detect(signal: &[f64], rate_hz: f64, config: &Config) -> Result<Segmentation, Error> {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(Error::InvalidRate { rate_hz });
    }
    if signal.is_empty() {
        return Err(Error::Empty);
    }
    match &config.method {
        Method::Paper => paper::detect(signal, rate_hz, config.boundary),
        Method::Robust(options) => robust::detect(signal, rate_hz, config.boundary, options),
    }
}

impl Segmentation {
    /// Compares this segmentation's phases of `signal` (the series it was
    /// detected on) at [`compare::DEFAULT_POINTS`] points.
    ///
    /// # Errors
    /// [`Error::PhaseOutOfBounds`] when `signal` is not the detected series.
    pub fn compare(&self, signal: &[f64]) -> Result<Comparison, Error> {
        compare::compare(signal, &self.phases, compare::DEFAULT_POINTS)
    }

    /// The accepted boundary samples, sorted.
    pub fn boundary_indices(&self) -> Vec<usize> {
        self.boundaries.iter().map(|b| b.index).collect()
    }
}

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
