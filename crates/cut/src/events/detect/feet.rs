//! The feet and the pelvis as the detector sees them: positions in metres, the vertical axis
//! found from the data, the frames the detection covers and their times.

use super::options::GaitOptions;
use super::roles::{self, Roles};
use crate::error::CutError;

/// A position, in metres.
pub(crate) type V3 = [f64; 3];

/// The frames the detection covers: file frame indices `start..end` (0-based).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Window {
    /// The first frame index.
    pub start: usize,
    /// One past the last.
    pub end: usize,
    /// The file's first frame number.
    pub first_frame: i64,
    /// The point rate.
    pub rate: f64,
    /// The file's clock.
    pub clock: c3d::Clock,
}

impl Window {
    /// The whole file, or the frames `frames` (numbered as in the file) of it;
    /// [`CutError::Window`] when none of those frames is in the file.
    pub fn new(
        file: &c3d::C3dFile<'_>,
        frames: Option<&std::ops::RangeInclusive<i64>>,
    ) -> Result<Window, CutError> {
        let rate = file.rate();
        if !(rate.is_finite() && rate > 0.0) {
            return Err(CutError::Rate { rate });
        }
        let (f0, n) = (file.first_frame(), file.frame_count());
        let (start, end) = match frames {
            None => (0, n),
            Some(r) => {
                let a = (r.start() - f0).clamp(0, n as i64) as usize;
                let b = (r.end() - f0 + 1).clamp(0, n as i64) as usize;
                if b <= a {
                    // No frame of the file is asked for: say so, whatever the source.
                    return Err(CutError::Window {
                        first: *r.start(),
                        last: *r.end(),
                        source: c3d::WriteError::FramesOutOfRange {
                            first: *r.start(),
                            last: *r.end(),
                            file_first: f0,
                            file_last: f0 + n as i64 - 1,
                        },
                    });
                }
                (a, b)
            }
        };
        Ok(Window {
            start,
            end,
            first_frame: f0,
            rate,
            clock: file.clock(),
        })
    }

    /// The time (file clock) of frame index `index` plus `fraction` of a frame.
    pub fn time(&self, index: f64) -> f64 {
        let whole = index.floor();
        self.clock.time(self.first_frame + whole as i64) + (index - whole) / self.rate
    }

    /// The frame index (fractional) at time `t`.
    pub fn index(&self, t: f64) -> f64 {
        (t - self.clock.time(self.first_frame)) * self.rate
    }
}

/// One foot's markers, frame by frame over the window (`None` where invalid).
#[derive(Debug, Clone)]
pub(crate) struct FootTrack {
    /// The heel.
    pub heel: Vec<Option<V3>>,
    /// The toe.
    pub toe: Vec<Option<V3>>,
}

/// The markers the detector uses, in metres, over the window.
#[derive(Debug, Clone)]
pub(crate) struct Feet {
    /// The window they cover (index 0 here is frame index `window.start` of the file).
    pub window: Window,
    /// Left and right.
    pub feet: [FootTrack; 2],
    /// The pelvis (the mean of its markers, where all are valid).
    pub pelvis: Vec<Option<V3>>,
    /// The vertical axis (0, 1 or 2) and its sign (+1 when up is +axis).
    pub up: (usize, f64),
    /// Each side's heel and toe ground level: the marker's height's 5th percentile over the
    /// window (`-inf` when it is never tracked).
    pub ground: [[f64; 2]; 2],
    /// No toe markers: each foot's toe track is its heel's, and no offs are detected.
    pub heel_only: bool,
}

/// Metres per POINT:UNITS unit ([`c3d::metres_per_unit`]); a unit that names no length is
/// taken as mm, the unit of most files.
pub(crate) fn metres(units: &str) -> f64 {
    c3d::metres_per_unit(units).unwrap_or(0.001)
}

impl Feet {
    /// Finds the markers ([`roles::find`]) and reads them over the window.
    pub fn load(
        file: &c3d::C3dFile<'_>,
        options: &GaitOptions,
        window: &Window,
    ) -> Result<Feet, CutError> {
        let Roles {
            feet,
            pelvis,
            heel_only,
        } = roles::find(file, options)?;
        let mut points: Vec<usize> = feet.iter().flat_map(|f| [f.heel, f.toe]).collect();
        points.extend(&pelvis);
        let scale = metres(&file.point_info().units);
        let tracks: Vec<Vec<Option<V3>>> = file
            .trajectories(&points)
            .into_iter()
            .map(|t| {
                t.get(window.start..window.end)
                    .unwrap_or(&[])
                    .iter()
                    .map(|p| p.map(|v| v.map(|c| f64::from(c) * scale)))
                    .collect()
            })
            .collect();
        let n = window.end - window.start;
        let pelvis: Vec<Option<V3>> = (0..n)
            .map(|i| {
                let all: Option<Vec<V3>> = tracks[4..].iter().map(|t| t[i]).collect();
                all.map(|v| mean(&v))
            })
            .collect();
        let feet = [0, 1].map(|s| FootTrack {
            heel: tracks[2 * s].clone(),
            toe: tracks[2 * s + 1].clone(),
        });
        let up = up_axis(&pelvis, &feet);
        let ground = [0, 1].map(|s| [&feet[s].heel, &feet[s].toe].map(|t| ground(t, up)));
        Ok(Feet {
            window: *window,
            feet,
            pelvis,
            up,
            ground,
            heel_only,
        })
    }

    /// Height along the up axis.
    pub fn height(&self, p: V3) -> f64 {
        self.up.1 * p[self.up.0]
    }

    /// The two horizontal axes.
    pub fn horizontal(&self) -> [usize; 2] {
        match self.up.0 {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        }
    }
}

/// The mean of some positions.
pub(crate) fn mean(v: &[V3]) -> V3 {
    mean_of(v.iter(), v.len())
}

/// The mean of the `count` vectors `v` yields, summed as [`mean`] sums them (each divided by
/// the count first), for those not worth collecting first.
pub(crate) fn mean_of<'a>(v: impl Iterator<Item = &'a V3>, count: usize) -> V3 {
    let n = count.max(1) as f64;
    let mut m = [0.0; 3];
    for p in v {
        for k in 0..3 {
            m[k] += p[k] / n;
        }
    }
    m
}

/// A marker's height's 5th percentile over the window (`-inf` when it is never tracked).
fn ground(track: &[Option<V3>], up: (usize, f64)) -> f64 {
    let mut h: Vec<f64> = track.iter().flatten().map(|p| up.1 * p[up.0]).collect();
    quantile(&mut h, 0.05).unwrap_or(f64::NEG_INFINITY)
}

/// The `q`-quantile of `v` (the element of rank ⌊q × (n − 1)⌋, reordering `v` in linear
/// time); `None` when `v` is empty.
pub(crate) fn quantile(v: &mut [f64], q: f64) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let k = ((v.len() - 1) as f64 * q.clamp(0.0, 1.0)) as usize;
    Some(*v.select_nth_unstable_by(k, f64::total_cmp).1)
}

/// The vertical axis: the one along which the pelvis is farthest from the heels, on average
/// (about 0.9 m above them in any lab frame); its sign points from the heels to the pelvis.
fn up_axis(pelvis: &[Option<V3>], feet: &[FootTrack; 2]) -> (usize, f64) {
    let mut sum = [0.0; 3];
    for (i, p) in pelvis.iter().enumerate() {
        for foot in feet {
            if let (Some(p), Some(h)) = (p, foot.heel[i]) {
                for k in 0..3 {
                    sum[k] += p[k] - h[k];
                }
            }
        }
    }
    let axis = (0..3)
        .max_by(|&a, &b| sum[a].abs().total_cmp(&sum[b].abs()))
        .unwrap_or(2);
    (axis, if sum[axis] < 0.0 { -1.0 } else { 1.0 })
}
