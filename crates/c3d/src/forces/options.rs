//! What [`compute`](crate::forces::compute()) is asked for ([`ForceOptions`], with its
//! [`CopThreshold`]) and why it can refuse ([`ForceError`]).

use std::fmt;
use std::ops::RangeInclusive;
use std::str::FromStr;

/// Where the COP and the free moment stop being defined: they are `None` while the plate's
/// |F| is below this. Written `20` (newtons) or `5%` (of the plate's largest |F| over the
/// whole file, so that a window of frames gets the rows of the whole export).
///
/// ```
/// use c3d::forces::CopThreshold;
/// assert_eq!("20".parse::<CopThreshold>()?, CopThreshold::Newtons(20.0));
/// assert_eq!("5%".parse::<CopThreshold>()?, CopThreshold::Fraction(0.05));
/// assert_eq!(CopThreshold::default().to_string(), "5%");
/// assert!("-3".parse::<CopThreshold>().is_err());
/// # Ok::<(), String>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CopThreshold {
    /// An absolute |F|, in newtons.
    Newtons(f64),
    /// A fraction (0–1) of the plate's largest |F| over the whole file.
    Fraction(f64),
}

impl Default for CopThreshold {
    /// 5 % of the plate's peak.
    fn default() -> CopThreshold {
        CopThreshold::Fraction(0.05)
    }
}

impl CopThreshold {
    /// The threshold in newtons for a plate whose largest |F| is `peak`.
    pub fn newtons(self, peak: f64) -> f64 {
        match self {
            CopThreshold::Newtons(n) => n,
            CopThreshold::Fraction(f) => f * peak,
        }
    }
}

impl FromStr for CopThreshold {
    type Err = String;

    /// `N` (newtons, ≥ 0) or `P%` (0–100).
    fn from_str(s: &str) -> Result<CopThreshold, String> {
        let s = s.trim();
        let (number, percent) = match s.strip_suffix('%') {
            Some(p) => (p.trim_end(), true),
            None => (s, false),
        };
        let bad = || {
            format!("expected a COP threshold in newtons (20) or a percentage of the plate's peak (5%), found {s:?}")
        };
        let value: f64 = number.parse().map_err(|_| bad())?;
        if !value.is_finite() || value < 0.0 || (percent && value > 100.0) {
            return Err(bad());
        }
        Ok(if percent {
            CopThreshold::Fraction(value / 100.0)
        } else {
            CopThreshold::Newtons(value)
        })
    }
}

impl fmt::Display for CopThreshold {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CopThreshold::Newtons(n) => write!(f, "{n}"),
            // Rounded to what a percentage typed in can hold, so 5% prints as 5%, not 5.000000000000001%.
            CopThreshold::Fraction(x) => write!(f, "{}%", (x * 100.0 * 1e9).round() / 1e9),
        }
    }
}

/// What to compute: which plates, which frames, whether to subtract the baseline, the COP
/// threshold, and which values.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ForceOptions {
    /// The file's plate numbers (1-based, as FORCE_PLATFORM numbers them); `None` for all.
    pub plates: Option<Vec<usize>>,
    /// Frame numbers as in the file, inclusive, as `export --frames`; `None` for all.
    pub frames: Option<RangeInclusive<i64>>,
    /// Subtract each channel's mean over FORCE_PLATFORM:ZERO (or the first 10 frames, with a
    /// warning, when ZERO is missing, [0, 0] or outside the file). Off by default, so that the
    /// values equal ezc3d's.
    pub baseline: bool,
    /// Below this |F| the COP and free moment are `None`.
    pub cop_threshold: CopThreshold,
    /// Which values to compute beside the force: all by default.
    pub outputs: Outputs,
}

/// Which per-sample values [`compute`](crate::forces::compute()) fills beside the force (which
/// it always does). One left out is an empty vector: a caller that needs only the force and
/// the COP (the gait-event detector) saves the memory and the time of the rest. The values
/// computed are the same whichever are asked for.
///
/// ```
/// use c3d::forces::{ForceOptions, Outputs};
/// assert_eq!(ForceOptions::default().outputs, Outputs::ALL);
/// let options = ForceOptions { outputs: Outputs::FORCE_AND_COP, ..ForceOptions::default() };
/// assert!(options.outputs.cop && !options.outputs.moment);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Outputs {
    /// [`PlateForces::moment`](crate::forces::PlateForces::moment).
    pub moment: bool,
    /// [`PlateForces::cop`](crate::forces::PlateForces::cop).
    pub cop: bool,
    /// [`PlateForces::free_moment`](crate::forces::PlateForces::free_moment).
    pub free_moment: bool,
}

impl Outputs {
    /// Every value: force, moment, COP and free moment.
    pub const ALL: Outputs = Outputs {
        moment: true,
        cop: true,
        free_moment: true,
    };
    /// The force and the COP only.
    pub const FORCE_AND_COP: Outputs = Outputs {
        moment: false,
        cop: true,
        free_moment: false,
    };
}

impl Default for Outputs {
    /// [`Outputs::ALL`].
    fn default() -> Outputs {
        Outputs::ALL
    }
}

/// The most memory [`compute`](crate::forces::compute()) fills with values (4 GiB): a real
/// file's 14 plates over an hour at 1000 Hz need 5.6 GB, so such a file is computed a frame
/// window at a time.
pub const MAX_OUTPUT_BYTES: u64 = 4 << 30;

/// Why [`compute`](crate::forces::compute()) gives no forces. Each message is one line.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ForceError {
    /// Every selected plate has an error.
    #[error("no force plate can be computed: {}", reasons.join("; "))]
    NoGoodPlate {
        /// Each plate's number and error.
        reasons: Vec<String>,
    },
    /// A plate number asked for is not in FORCE_PLATFORM.
    #[error("there is no force plate {number}: the file has {count}")]
    NoSuchPlate {
        /// The number asked for.
        number: usize,
        /// The plates the file has.
        count: usize,
    },
    /// A plate asked for cannot be computed.
    #[error("force plate {number} cannot be computed: {reason}")]
    BadPlate {
        /// Its number.
        number: usize,
        /// Its [`ForcePlate::error`](crate::forces::ForcePlate::error).
        reason: String,
    },
    /// The values asked for would take more memory than [`MAX_OUTPUT_BYTES`]: a damaged
    /// FORCE_PLATFORM can point hundreds of plates at the same channels.
    #[error("{plates} plates × {samples} samples need {bytes} bytes of values, over the limit of {limit}; ask for fewer plates or frames")]
    TooLarge {
        /// Plates selected.
        plates: usize,
        /// Analog samples in the window.
        samples: usize,
        /// Bytes their values need.
        bytes: u64,
        /// [`MAX_OUTPUT_BYTES`].
        limit: u64,
    },
    /// The frames asked for are not within the file's frames.
    #[error("frames {first}..{last} are not within the file's frames {file_first}..{file_last}")]
    Frames {
        /// First frame asked for.
        first: i64,
        /// Last frame asked for.
        last: i64,
        /// The file's first frame.
        file_first: i64,
        /// The file's last frame.
        file_last: i64,
    },
}
