//! The signal a cut segments: what `--signal` names ([`SignalSpec`]), built from marker
//! trajectories or an analog channel ([`Signal`]).

use motion_phases::signal;

use crate::error::CutError;
use crate::lookup::{self, NameKind};
pub use crate::spec::SignalSpec;
use crate::spec::{axis_name, plane_name};

/// A signal built from a file: its samples (`NaN` where invalid), what it is of, its units and
/// its rate.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// One value per sample: per frame for a marker signal, per analog sample for a channel.
    pub values: Vec<f64>,
    /// What it is of: `3-D distance LFIN–ERGO`, `x of LKneeAngles`, `analog Fz1`.
    pub what: String,
    /// Its units (`mm`, `mm/s`, `deg`, `N`); empty when the file gives none.
    pub units: String,
    /// Samples per second: the frame rate, or an analog channel's own rate.
    pub rate: f64,
    /// Samples in each frame: 1 for a marker signal, ANALOG samples per frame for a channel
    /// (sample `k` lies in frame `k / samples_per_frame`, 0-based).
    pub samples_per_frame: usize,
}

impl Signal {
    /// The signal `spec` of the marker named `marker` (relative to `reference`, where the
    /// signal takes one), or of an analog channel, from every frame of `file`. Names are found
    /// as [`lookup::marker`] and [`lookup::channel`] find them.
    ///
    /// # Errors
    /// [`CutError::NeedsMarker`] when the signal needs a name that is not given; the lookup's
    /// errors; [`CutError::NoAnalogSamples`]; [`CutError::Phases`] when the trajectories'
    /// lengths disagree.
    pub fn from_file(
        file: &c3d::C3dFile<'_>,
        spec: &SignalSpec,
        marker: Option<&str>,
        reference: Option<&str>,
    ) -> Result<Signal, CutError> {
        let rate = file.point_info().rate;
        if let SignalSpec::Analog(channel) = spec {
            return analog_signal(file, channel);
        }
        let find =
            |name: Option<&str>, kind| name.map(|n| lookup::marker(file, n, kind)).transpose();
        let moving = find(marker, NameKind::MovingMarker)?;
        let (m, r) = trajectories(file, moving, find(reference, NameKind::ReferenceMarker)?);
        let units = marker_units(file, moving);
        let need = |v: Option<Trajectory>, what: &'static str| {
            v.ok_or_else(|| CutError::NeedsMarker {
                signal: spec.clone(),
                what,
            })
        };
        let name =
            |s: &str| marker.unwrap_or_default().to_string() + s + reference.unwrap_or_default();
        let (values, what, units) = match spec {
            SignalSpec::Distance => {
                let (m, r) = (need(m, "--marker")?, need(r, "--reference")?);
                (
                    signal::distance(&m, &r)?,
                    format!("3-D distance {}", name("–")),
                    units,
                )
            }
            SignalSpec::Planar(plane) => {
                let (m, r) = (need(m, "--marker")?, need(r, "--reference")?);
                (
                    signal::planar_distance(&m, &r, *plane)?,
                    format!("{} distance {}", plane_name(*plane), name("–")),
                    units,
                )
            }
            SignalSpec::Coordinate(axis) => {
                let m = need(m, "--marker")?;
                let axis_name = axis_name(*axis);
                match r {
                    Some(r) => (
                        signal::coordinate_difference(&m, &r, *axis)?,
                        format!("{axis_name} of {}", name(" − ")),
                        units,
                    ),
                    None => (
                        signal::coordinate(&m, *axis),
                        format!("{axis_name} of {}", name("")),
                        units,
                    ),
                }
            }
            SignalSpec::Speed => {
                let m = need(m, "--marker")?;
                (
                    signal::speed(&m, rate)?,
                    format!("speed of {}", name("")),
                    format!("{units}/s"),
                )
            }
            SignalSpec::Analog(channel) => return analog_signal(file, channel),
        };
        Ok(Signal {
            values,
            what,
            units,
            rate,
            samples_per_frame: 1,
        })
    }
}

/// How a signal's samples sit in the file's frames, and where they lie in the capture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sampling {
    /// Samples per second.
    pub(crate) rate: f64,
    /// Samples per frame, at least 1: sample `k` lies in frame `k / per_frame` (0-based).
    pub(crate) per_frame: usize,
    /// Samples of the capture before the signal's first (`--frames` starting after the
    /// file's first frame), so that times are from the start of the capture.
    pub(crate) origin: usize,
    /// Seconds from the start of the capture to the file's first frame: 0 for a file numbered
    /// from 0 or 1; (first − 1) / rate for a trimmed one ([`c3d::Clock`], as export and events).
    pub(crate) start_s: f64,
}

impl Sampling {
    /// One sample per frame, at the frame rate.
    pub(crate) fn frames(rate: f64) -> Sampling {
        Sampling::of(rate, 1)
    }

    /// `per_frame` samples per frame, at `rate` samples per second.
    pub(crate) fn of(rate: f64, per_frame: usize) -> Sampling {
        Sampling {
            rate,
            per_frame: per_frame.max(1),
            origin: 0,
            start_s: 0.0,
        }
    }

    /// The 0-based frame holding sample `k`.
    pub(crate) fn frame_of(self, k: usize) -> usize {
        k / self.per_frame
    }

    /// The first sample of the 0-based frame `f`.
    pub(crate) fn sample_of(self, f: usize) -> usize {
        f * self.per_frame
    }

    /// The time of sample `k` from the start of the capture, in seconds.
    pub(crate) fn time_of(self, k: usize) -> f64 {
        self.start_s + (self.origin + k) as f64 / self.rate
    }

    /// The same samples in a window of a capture whose first frame lies `start_s` seconds
    /// into it, the window starting `frames` frames after that first frame.
    pub(crate) fn placed(self, start_s: f64, frames: usize) -> Sampling {
        Sampling {
            start_s,
            origin: frames * self.per_frame,
            ..self
        }
    }
}

/// A marker's positions in every frame as the file holds them, `None` where it is invalid.
type Trajectory = Vec<signal::Point<f32>>;

/// The trajectories of the moving and the reference marker (their indices), where there are
/// both, decoded in one pass over the frames.
fn trajectories(
    file: &c3d::C3dFile<'_>,
    moving: Option<usize>,
    reference: Option<usize>,
) -> (Option<Trajectory>, Option<Trajectory>) {
    let wanted: Vec<usize> = moving.iter().chain(&reference).copied().collect();
    let mut decoded = file.trajectories(&wanted).into_iter();
    let moving = moving.and_then(|_| decoded.next());
    let reference = reference.and_then(|_| decoded.next());
    (moving, reference)
}

/// The analog channel `channel`, every sample at the channel's own rate (NaN where a sample is
/// missing).
fn analog_signal(file: &c3d::C3dFile<'_>, channel: &str) -> Result<Signal, CutError> {
    let c = lookup::channel(file, channel)?;
    let per_frame = file.analog_info().samples_per_frame;
    if per_frame == 0 {
        return Err(CutError::NoAnalogSamples {
            channel: channel.to_string(),
        });
    }
    // Sample k lies in frame k / per_frame, so the sample rate is the frame rate times the
    // samples per frame (which ANALOG:RATE is, or the reader warned).
    Ok(Signal {
        values: file.analog_channel(c),
        what: format!("analog {channel}"),
        units: file.analog_info().units.get(c).cloned().unwrap_or_default(),
        rate: file.point_info().rate * per_frame as f64,
        samples_per_frame: per_frame,
    })
}

/// The units of a marker's coordinates: POINT:UNITS, except for the modelled outputs a lab's
/// software stores as points (listed in POINT:ANGLES, FORCES, MOMENTS or POWERS), whose units
/// are POINT:ANGLE_UNITS and so on.
fn marker_units(file: &c3d::C3dFile<'_>, marker: Option<usize>) -> String {
    let base = file.point_info().units.clone();
    let Some(j) = marker else {
        return base;
    };
    let Some(label) = file.point_info().labels.get(j) else {
        return base;
    };
    let p = file.parameters();
    for (list, units) in [
        ("ANGLES", "ANGLE_UNITS"),
        ("FORCES", "FORCE_UNITS"),
        ("MOMENTS", "MOMENT_UNITS"),
        ("POWERS", "POWER_UNITS"),
    ] {
        let listed = p
            .strings_continued("POINT", list)
            .is_some_and(|v| v.iter().any(|l| l.trim() == label.trim()));
        if listed {
            if let Some(u) = p.get("POINT", units).and_then(|u| u.string()) {
                let u = u.trim().to_string();
                if !u.is_empty() {
                    return u;
                }
            }
        }
    }
    base
}
