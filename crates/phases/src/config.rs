//! What the caller can choose: method, boundary kind and the robust options.

use std::fmt;

use crate::error::Error;

/// Which detector runs, with its options: only the robust method has any, so
/// robust options cannot be given to the paper's method.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Method {
    /// The paper's method, exactly: global midline, crossings, one extreme per
    /// run. Kept as the reference, so it has no tuning knobs.
    Paper,
    /// Gap-aware, spike-proof, hysteresis and a local threshold; the default
    /// (with [`RobustOptions::default`]) because real recordings break the
    /// paper's method.
    Robust(RobustOptions),
}

impl Default for Method {
    fn default() -> Self {
        Method::Robust(RobustOptions::default())
    }
}

impl Method {
    /// Which method this is, without its options (what a
    /// [`Segmentation`](crate::Segmentation) records).
    pub fn kind(&self) -> MethodKind {
        match self {
            Method::Paper => MethodKind::Paper,
            Method::Robust(_) => MethodKind::Robust,
        }
    }

    /// The robust method's options; `None` for the paper's method.
    pub fn robust_options(&self) -> Option<&RobustOptions> {
        match self {
            Method::Paper => None,
            Method::Robust(options) => Some(options),
        }
    }

    /// The robust method's options, to change them; `None` for the paper's
    /// method.
    pub fn robust_options_mut(&mut self) -> Option<&mut RobustOptions> {
        match self {
            Method::Paper => None,
            Method::Robust(options) => Some(options),
        }
    }
}

/// Which detector ran: [`Method`] without its options. Serialises as
/// `"paper"` or `"robust"`, as [`MethodKind::as_str`] spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum MethodKind {
    /// [`Method::Paper`].
    Paper,
    /// [`Method::Robust`].
    Robust,
}

impl MethodKind {
    /// `"paper"` or `"robust"`: the method's name, as the JSON gives it.
    pub fn as_str(self) -> &'static str {
        match self {
            MethodKind::Paper => "paper",
            MethodKind::Robust => "robust",
        }
    }
}

impl fmt::Display for MethodKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Which extreme marks a boundary between phases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Boundary {
    /// Cut at minima (the paper: the catch is the hand nearest the post).
    #[default]
    Min,
    /// Cut at maxima, for signals whose event of interest is a peak
    /// (e.g. heel strike as the heel's most forward position).
    Max,
}

impl Boundary {
    /// +1 for minima, -1 for maxima: detection runs on `sign * d`, so the
    /// maxima case is the minima case of the negated signal.
    pub(crate) fn sign(self) -> f64 {
        match self {
            Boundary::Min => 1.0,
            Boundary::Max => -1.0,
        }
    }
}

/// Options of [`Method::Robust`]. Every duration is in seconds, so one
/// setting works at any sample rate.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RobustOptions {
    /// Interior gaps up to this long are linearly interpolated for detection
    /// (and flagged). Longer gaps hold the detector's state and flag the
    /// phase that holds them. Default 0.25 s.
    pub max_gap_s: f64,
    /// Half-width of the hysteresis band as a fraction of the local range
    /// (the neighbouring cycles' extremes): the signal must go below
    /// `mid - band` and back above `mid + band`. Default 0.05, in `[0, 0.5)`.
    pub hysteresis: f64,
    /// The band is also at least this many local noise SDs (from second
    /// differences), so noise cannot chatter across it. Default 5, `>= 0`.
    pub noise_band: f64,
    /// Minimum phase duration. `None` derives it at each boundary from the
    /// local period (`min_phase_periods` times the median duration of the
    /// neighbouring cycles). Default `None`.
    pub min_phase_s: Option<f64>,
    /// Minimum phase duration as a fraction of the local period, used
    /// when `min_phase_s` is `None`. Default 0.5.
    pub min_phase_periods: f64,
    /// The signal's period, if known; `None` estimates the fundamental by
    /// autocorrelation. It only sizes the seed threshold windows.
    pub period_s: Option<f64>,
    /// Longest period the estimator considers. Default 20 s.
    pub max_period_s: f64,
    /// Length of the seed threshold window, in periods. Default 2.
    pub window_periods: f64,
    /// Fixed seed window length; overrides `window_periods` when set.
    pub window_s: Option<f64>,
    /// Robust extremes are these percentiles (`p` and `100 - p`) instead of
    /// the raw min and max, so one outlier frame cannot move the midline.
    /// Default 5, in `[0, 50)`.
    pub percentile: f64,
    /// A seed window whose local range is below this fraction of the whole
    /// signal's robust range is a rest: it borrows its threshold from active
    /// neighbours instead of chasing noise. Default 0.3, in `[0, 1]`.
    pub rest_fraction: f64,
    /// A stretch at least this long where the signal stays still (each
    /// quarter second spans less than 15 % of the local range) is a rest:
    /// no boundary goes inside it and the phase holding it is flagged.
    /// Default 3 s, `> 0`.
    pub rest_min_s: f64,
    /// A sample further than this fraction of the robust range from the
    /// median of its 5-sample neighbourhood is a spike and treated as
    /// invalid, when such a deviation (at most 2 samples) is short against
    /// the signal: at most a tenth of its period (given, or estimated),
    /// i.e. at least 20 samples per period; at fewer (1 Hz frames of a 3 s
    /// movement) real extremes stand as far from their neighbours and
    /// nothing is removed. `None` disables it. Default `Some(0.5)`.
    pub spike_fraction: Option<f64>,
    /// Zero-phase Butterworth low-pass cutoff before detection, in Hz.
    /// `None` (default) filters nothing.
    pub lowpass_hz: Option<f64>,
    /// Butterworth order of each pass (forward and backward), 1 to 8.
    /// Default 2.
    pub filter_order: usize,
    /// Search radius on the unfiltered signal around a boundary found on the
    /// filtered one. Default 0.05 s.
    pub refine_s: f64,
    /// Level (fraction of the local range above the extreme) up to which the
    /// two-sided parabola is fitted to locate a noisy extreme. Default 0.5.
    pub fit_level: f64,
    /// A phase longer than this many times the median of its neighbours
    /// (up to three on each side) is flagged (a rest, a lost boundary).
    /// Default 1.5.
    pub long_phase_factor: f64,
}

impl Default for RobustOptions {
    fn default() -> Self {
        RobustOptions {
            max_gap_s: 0.25,
            hysteresis: 0.05,
            noise_band: 5.0,
            min_phase_s: None,
            min_phase_periods: 0.5,
            period_s: None,
            max_period_s: 20.0,
            window_periods: 2.0,
            window_s: None,
            percentile: 5.0,
            rest_fraction: 0.3,
            rest_min_s: 3.0,
            spike_fraction: Some(0.5),
            lowpass_hz: None,
            filter_order: 2,
            refine_s: 0.05,
            fit_level: 0.5,
            long_phase_factor: 1.5,
        }
    }
}

/// Everything [`detect`](crate::detect) needs besides the signal and its rate.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Config {
    /// Which detector runs, with its options (default robust, with the
    /// default options).
    pub method: Method,
    /// Which extreme cuts the phases (default minima).
    pub boundary: Boundary,
}

impl Config {
    /// The paper's method, for reproducing its Table 1.
    pub fn paper() -> Self {
        Config {
            method: Method::Paper,
            ..Config::default()
        }
    }

    /// The robust method with its defaults.
    pub fn robust() -> Self {
        Config::default()
    }

    /// The robust method with `options`.
    pub fn robust_with(options: RobustOptions) -> Self {
        Config {
            method: Method::Robust(options),
            ..Config::default()
        }
    }

    /// The robust method's options; `None` for the paper's method.
    pub fn robust_options(&self) -> Option<&RobustOptions> {
        self.method.robust_options()
    }

    /// The robust method's options, to change them; `None` for the paper's
    /// method.
    pub fn robust_options_mut(&mut self) -> Option<&mut RobustOptions> {
        self.method.robust_options_mut()
    }

    /// The same configuration cutting at `boundary`.
    pub fn with_boundary(mut self, boundary: Boundary) -> Self {
        self.boundary = boundary;
        self
    }
}

fn check(name: &'static str, value: f64, ok: bool, expected: &'static str) -> Result<(), Error> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            expected,
        })
    }
}

impl RobustOptions {
    /// Rejects values that would make the detector meaningless, before any
    /// work is done, with the option's name in the error.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first option out of range.
    pub fn validate(&self, rate_hz: f64) -> Result<(), Error> {
        check("max_gap_s", self.max_gap_s, self.max_gap_s >= 0.0, ">= 0")?;
        check(
            "hysteresis",
            self.hysteresis,
            (0.0..0.5).contains(&self.hysteresis),
            "in [0, 0.5)",
        )?;
        check(
            "noise_band",
            self.noise_band,
            self.noise_band >= 0.0,
            ">= 0",
        )?;
        check("rest_min_s", self.rest_min_s, self.rest_min_s > 0.0, "> 0")?;
        if let Some(v) = self.min_phase_s {
            check("min_phase_s", v, v >= 0.0, ">= 0")?;
        }
        check(
            "min_phase_periods",
            self.min_phase_periods,
            self.min_phase_periods >= 0.0,
            ">= 0",
        )?;
        if let Some(v) = self.period_s {
            check("period_s", v, v > 0.0, "> 0")?;
        }
        check(
            "max_period_s",
            self.max_period_s,
            self.max_period_s > 0.0,
            "> 0",
        )?;
        check(
            "window_periods",
            self.window_periods,
            self.window_periods > 0.0,
            "> 0",
        )?;
        if let Some(v) = self.window_s {
            check("window_s", v, v > 0.0, "> 0")?;
        }
        check(
            "percentile",
            self.percentile,
            (0.0..50.0).contains(&self.percentile),
            "in [0, 50)",
        )?;
        check(
            "rest_fraction",
            self.rest_fraction,
            (0.0..=1.0).contains(&self.rest_fraction),
            "in [0, 1]",
        )?;
        if let Some(v) = self.spike_fraction {
            check("spike_fraction", v, v > 0.0, "> 0")?;
        }
        if let Some(v) = self.lowpass_hz {
            check(
                "lowpass_hz",
                v,
                v > 0.0 && v < rate_hz / 2.0,
                "above 0 and below half the sample rate",
            )?;
        }
        let order = self.filter_order as f64;
        check(
            "filter_order",
            order,
            (1..=8).contains(&self.filter_order),
            "1 to 8",
        )?;
        check("refine_s", self.refine_s, self.refine_s >= 0.0, ">= 0")?;
        check(
            "fit_level",
            self.fit_level,
            self.fit_level > 0.0 && self.fit_level < 1.0,
            "in (0, 1)",
        )?;
        check(
            "long_phase_factor",
            self.long_phase_factor,
            self.long_phase_factor > 1.0,
            "> 1",
        )?;
        Ok(())
    }
}
