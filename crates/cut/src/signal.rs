//! Building the signal `--signal` names: from marker trajectories or an analog channel.

use std::path::Path;

use crate::cli::{axis_name, plane_name, CutArgs, SignalSpec};
use crate::output::CliError;
use motion_phases::signal;

/// A signal's values, its description and its units.
pub(super) type Signal = (Vec<f64>, String, String);

/// How a signal's samples sit in the file's frames: a marker signal has one sample per frame,
/// an analog channel its own rate (ANALOG:RATE, `per_frame` samples in each frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Sampling {
    /// Samples per second.
    pub(super) rate: f64,
    /// Samples per frame, at least 1: sample `k` lies in frame `k / per_frame` (0-based).
    pub(super) per_frame: usize,
    /// Samples of the capture before the signal's first (`cut --frames` starting after the
    /// file's first frame), so that times are from the start of the capture.
    pub(super) origin: usize,
    /// Seconds from the start of the capture to the file's first frame: 0 for a file numbered
    /// from 0 or 1; (first − 1) / rate for a trimmed one (`c3d::Clock`, as export and events).
    pub(super) start_s: f64,
}

impl Sampling {
    /// One sample per frame, at the frame rate.
    pub(super) fn frames(rate: f64) -> Sampling {
        Sampling {
            rate,
            per_frame: 1,
            origin: 0,
            start_s: 0.0,
        }
    }

    /// The 0-based frame holding sample `k`.
    pub(super) fn frame_of(self, k: usize) -> usize {
        k / self.per_frame
    }

    /// The first sample of the 0-based frame `f`.
    pub(super) fn sample_of(self, f: usize) -> usize {
        f * self.per_frame
    }

    /// The time of sample `k` from the start of the capture, in seconds.
    pub(super) fn time_of(self, k: usize) -> f64 {
        self.start_s + (self.origin + k) as f64 / self.rate
    }

    /// The same samples, timed from the start of the capture of a file whose first frame
    /// lies `start_s` seconds into it.
    pub(super) fn timed_from(self, start_s: f64) -> Sampling {
        Sampling { start_s, ..self }
    }

    /// The same samples in a window of the capture that starts `frames` frames in.
    pub(super) fn starting(self, frames: usize) -> Sampling {
        Sampling {
            origin: frames * self.per_frame,
            ..self
        }
    }
}

/// The signal named by `--signal`, with a description and its units, and how its samples
/// sit in the frames.
pub(super) fn build_signal(
    args: &CutArgs,
    file: &c3d::C3dFile<'_>,
    path: &Path,
) -> Result<(Signal, Sampling), CliError> {
    let frames = Sampling::frames(file.points().rate);
    // An analog signal needs no marker: decode none (a pass over every frame saved).
    let (m, r) = if matches!(args.signal, SignalSpec::Analog(_)) {
        (None, None)
    } else {
        trajectories(file, args, path)?
    };
    let units = marker_units(file, args.marker.as_deref());
    let need = |v: Option<Vec<signal::Point>>, flag: &str| {
        v.ok_or_else(|| fail(path, format!("--signal {} needs {flag}", args.signal)))
    };
    let name = |s: &str| {
        args.marker.clone().unwrap_or_default() + s + &args.reference.clone().unwrap_or_default()
    };
    let ph = |e: motion_phases::Error| fail(path, e.to_string());
    let signal = match &args.signal {
        SignalSpec::Distance => {
            let (m, r) = (need(m, "--marker")?, need(r, "--reference")?);
            (
                signal::distance(&m, &r).map_err(ph)?,
                format!("3-D distance {}", name("–")),
                units,
            )
        }
        SignalSpec::Planar(plane) => {
            let (m, r) = (need(m, "--marker")?, need(r, "--reference")?);
            (
                signal::planar_distance(&m, &r, *plane).map_err(ph)?,
                format!("{} distance {}", plane_name(*plane), name("–")),
                units,
            )
        }
        SignalSpec::Coordinate(axis) => {
            let m = need(m, "--marker")?;
            let axis_name = axis_name(*axis);
            match r {
                Some(r) => (
                    signal::coordinate_difference(&m, &r, *axis).map_err(ph)?,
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
                signal::speed(&m, file.points().rate).map_err(ph)?,
                format!("speed of {}", name("")),
                format!("{units}/s"),
            )
        }
        SignalSpec::Analog(channel) => return analog_signal(file, channel, path),
    };
    Ok((signal, frames))
}

/// An error about the file at `path`.
pub(super) fn fail(path: &Path, m: String) -> CliError {
    CliError::msg(format!("{}: {m}", path.display()))
}

/// A marker's positions in every frame, `None` where it is invalid.
type Trajectory = Vec<signal::Point>;

/// The trajectories of the moving and the reference marker, where they are named, decoded in
/// one pass over the frames.
fn trajectories(
    file: &c3d::C3dFile<'_>,
    args: &CutArgs,
    path: &Path,
) -> Result<(Option<Trajectory>, Option<Trajectory>), CliError> {
    let moving = marker(file, args.marker.as_deref(), "moving", path)?;
    let reference = marker(file, args.reference.as_deref(), "reference", path)?;
    let wanted: Vec<usize> = moving.iter().chain(&reference).copied().collect();
    let mut decoded = file
        .trajectories(&wanted)
        .into_iter()
        .map(|t| t.into_iter().map(|p| p.map(|c| c.map(f64::from))).collect());
    let moving = moving.and_then(|_| decoded.next());
    let reference = reference.and_then(|_| decoded.next());
    Ok((moving, reference))
}

/// The index of the marker `name` (`what`: moving or reference), if one is named.
fn marker(
    file: &c3d::C3dFile<'_>,
    name: Option<&str>,
    what: &str,
    path: &Path,
) -> Result<Option<usize>, CliError> {
    let Some(name) = name else { return Ok(None) };
    let index = super::super::find_marker(file, name, path)?.ok_or_else(|| {
        fail(
            path,
            super::super::unknown_name(
                &format!("{what} marker"),
                name,
                &file.points().labels,
                path,
            ),
        )
    })?;
    Ok(Some(index))
}

/// The analog channel `channel`, every sample at the channel's own rate (NaN where a sample is
/// missing), and how its samples sit in the frames.
fn analog_signal(
    file: &c3d::C3dFile<'_>,
    channel: &str,
    path: &Path,
) -> Result<(Signal, Sampling), CliError> {
    let c = file.analog_index(channel).ok_or_else(|| {
        fail(
            path,
            super::super::unknown_name("analog channel", channel, &file.analog().labels, path),
        )
    })?;
    let per_frame = file.analog().samples_per_frame;
    if per_frame == 0 {
        return Err(fail(
            path,
            format!("analog channel {channel:?} has no samples in the frames"),
        ));
    }
    // Sample k lies in frame k / per_frame, so the sample rate is the frame rate times the
    // samples per frame (which ANALOG:RATE is, or the reader warned).
    let sampling = Sampling {
        rate: file.points().rate * per_frame as f64,
        per_frame,
        origin: 0,
        start_s: 0.0,
    };
    let values = file.analog_channel(c);
    let units = file.analog().units.get(c).cloned().unwrap_or_default();
    Ok(((values, format!("analog {channel}"), units), sampling))
}

/// Whether the report has a signal: always when detecting; with `--at-events`, when a marker
/// or an analog channel is named.
pub(super) fn wants_signal(args: &CutArgs) -> bool {
    args.at_events.is_none()
        || args.marker.is_some()
        || matches!(args.signal, SignalSpec::Analog(_))
}

/// The units of a marker's coordinates: POINT:UNITS, except for the modelled outputs a lab's
/// software stores as points (listed in POINT:ANGLES, FORCES, MOMENTS or POWERS), whose units
/// are POINT:ANGLE_UNITS and so on.
fn marker_units(file: &c3d::C3dFile<'_>, marker: Option<&str>) -> String {
    let base = file.points().units.clone();
    let Some(j) = marker.and_then(|m| file.point_index(m)) else {
        return base;
    };
    let Some(label) = file.points().labels.get(j) else {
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
