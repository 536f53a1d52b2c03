//! What `--signal` names ([`SignalSpec`]), with its syntax, and the words for its planes and
//! axes: the part of a cut's options the error type holds, so it imports nothing of the crate.

use std::fmt;
use std::str::FromStr;

use motion_phases::signal::{Axis, Plane};

/// What to segment, with the syntax of `c3dcut cut --signal`: `distance`, `planar:xy|xz|yz`,
/// `x|y|z`, `speed`, `analog:CHANNEL` ([`FromStr`] takes the names in any case and keeps an
/// analog label's; [`Display`](fmt::Display) writes them back).
///
/// ```
/// use c3d_cut::SignalSpec;
/// let s: SignalSpec = "Planar:XZ".parse()?;
/// assert_eq!(s.to_string(), "planar:xz");
/// assert_eq!("analog:Force.Fz1".parse::<SignalSpec>()?, SignalSpec::Analog("Force.Fz1".into()));
/// # Ok::<(), String>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum SignalSpec {
    /// The 3-D distance between the marker and the reference (the default).
    #[default]
    Distance,
    /// The distance between the marker and the reference in one plane.
    Planar(Plane),
    /// One coordinate of the marker, or of marker − reference when there is a reference.
    Coordinate(Axis),
    /// The marker's speed.
    Speed,
    /// An analog channel (its label as given), every sample at the channel's own rate.
    Analog(String),
}

impl fmt::Display for SignalSpec {
    /// The spelling `--signal` accepts, lower case (an analog label as given).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Distance => f.write_str("distance"),
            Self::Planar(plane) => write!(f, "planar:{}", plane_name(*plane)),
            Self::Coordinate(axis) => f.write_str(axis_name(*axis)),
            Self::Speed => f.write_str("speed"),
            Self::Analog(channel) => write!(f, "analog:{channel}"),
        }
    }
}

impl FromStr for SignalSpec {
    type Err = String;

    /// The names in any case; an analog channel's label keeps its case. The error says what
    /// is accepted.
    fn from_str(s: &str) -> Result<SignalSpec, String> {
        const PREFIX: &str = "analog:";
        if let Some(prefix) = s.get(..PREFIX.len()) {
            if prefix.eq_ignore_ascii_case(PREFIX) {
                let channel = s.get(PREFIX.len()..).unwrap_or_default();
                if channel.is_empty() {
                    return Err("analog: needs a channel label, e.g. analog:Fx1".into());
                }
                return Ok(SignalSpec::Analog(channel.to_string()));
            }
        }
        let lower = s.to_ascii_lowercase();
        Ok(match lower.as_str() {
            "distance" => SignalSpec::Distance,
            "planar:xy" => SignalSpec::Planar(Plane::Xy),
            "planar:xz" => SignalSpec::Planar(Plane::Xz),
            "planar:yz" => SignalSpec::Planar(Plane::Yz),
            "x" => SignalSpec::Coordinate(Axis::X),
            "y" => SignalSpec::Coordinate(Axis::Y),
            "z" => SignalSpec::Coordinate(Axis::Z),
            "speed" => SignalSpec::Speed,
            _ => {
                return Err(format!(
                    "unknown signal {s:?} (distance, planar:xy|xz|yz, x|y|z, speed, analog:CHANNEL)"
                ))
            }
        })
    }
}

/// `xy`, `xz` or `yz`.
pub fn plane_name(plane: Plane) -> &'static str {
    match plane {
        Plane::Xy => "xy",
        Plane::Xz => "xz",
        Plane::Yz => "yz",
    }
}

/// `x`, `y` or `z`.
pub fn axis_name(axis: Axis) -> &'static str {
    match axis {
        Axis::X => "x",
        Axis::Y => "y",
        Axis::Z => "z",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signals_parse_in_any_case_and_print_back() {
        let parse = |s: &str| s.parse::<SignalSpec>();
        assert_eq!(parse("distance"), Ok(SignalSpec::Distance));
        assert_eq!(parse("Distance"), Ok(SignalSpec::Distance));
        assert_eq!(parse("PLANAR:XZ"), Ok(SignalSpec::Planar(Plane::Xz)));
        assert_eq!(parse("y"), Ok(SignalSpec::Coordinate(Axis::Y)));
        assert_eq!(parse("Z"), Ok(SignalSpec::Coordinate(Axis::Z)));
        assert_eq!(parse("speed"), Ok(SignalSpec::Speed));
        // The prefix in any case; the label as given, even with a colon or non-ASCII.
        assert_eq!(
            parse("Analog:Force.Fz1"),
            Ok(SignalSpec::Analog("Force.Fz1".into()))
        );
        assert_eq!(parse("analog:a:b"), Ok(SignalSpec::Analog("a:b".into())));
        assert_eq!(parse("analog:é"), Ok(SignalSpec::Analog("é".into())));
        for bad in [
            "",
            "analog:",
            "planar",
            "planar:xx",
            "w",
            "speedy",
            "é",
            "anal",
        ] {
            assert!(parse(bad).is_err(), "{bad:?}");
        }
        for spec in ["distance", "planar:yz", "x", "speed", "analog:EMG 1"] {
            assert_eq!(parse(spec).map(|s| s.to_string()).as_deref(), Ok(spec));
        }
    }
}
