//! What the writer decides once, before it writes a byte: the scale, the frame numbering and
//! the analog layout (with the re-coding of channels whose samples do not fit int16).

use crate::encoding::{FloatRangeError, Storage};
use crate::model::C3d;
use crate::spec;

use crate::error::WriteError;
use crate::write::options::WriteOptions;

/// What the writer decides once: scale, frame numbering, analog layout.
pub(super) struct Plan {
    /// The POINT:SCALE to write (negative for float storage).
    pub(super) scale: f32,
    pub(super) first: u64,
    pub(super) last: u64,
    pub(super) header_first: u16,
    pub(super) header_last: u16,
    pub(super) analog_words: u16,
    /// Analog samples per channel per frame (header word 10; the model's value, at least 1,
    /// when there are channels; 0 without channels).
    pub(super) spf: usize,
    /// Per channel, how int16 storage re-codes samples that do not fit (never for float).
    pub(super) analog_recode: Vec<Option<Recode>>,
}

impl Plan {
    pub(super) fn new(model: &C3d, options: &WriteOptions) -> Result<Plan, WriteError> {
        let n_points = model.point_count();
        let channels = model.analog_channels();
        let frames = model.frame_count;
        let expect_points = frames.checked_mul(n_points);
        if expect_points != Some(model.point_data.len()) {
            return Err(WriteError::PointsShape {
                points: model.point_data.len(),
                frames,
                labels: n_points,
            });
        }
        // No channels: no samples, so header word 10 is 0 (and ANALOG:RATE absent), as
        // py-c3d and ezc3d expect; the model's count then means nothing.
        let spf = if channels == 0 {
            0
        } else {
            model.analog_samples_per_frame.max(1)
        };
        let expect_analog = frames
            .checked_mul(spf)
            .and_then(|v| v.checked_mul(channels));
        if expect_analog != Some(model.analog_data.len()) {
            return Err(WriteError::AnalogShape {
                samples: model.analog_data.len(),
                frames,
                samples_per_frame: spf,
                channels,
            });
        }
        if model.analog_scales.len() != channels || model.analog_offsets.len() != channels {
            return Err(WriteError::AnalogCalibration {
                scales: model.analog_scales.len(),
                offsets: model.analog_offsets.len(),
                channels,
            });
        }
        if n_points > spec::MAX_HEADER_COUNT {
            return Err(WriteError::TooManyPoints { points: n_points });
        }
        let analog_words =
            u16::try_from(channels * spf).map_err(|_| WriteError::TooManyAnalogWords {
                channels,
                samples_per_frame: spf,
            })?;
        let scale = match options.storage {
            Storage::Float32 => {
                let s = model.point_scale.abs();
                -(if s > 0.0 && s.is_finite() { s } else { 1.0 })
            }
            Storage::Int16 => int16_scale(model)?,
        };
        let analog_recode = match options.storage {
            Storage::Float32 => vec![None; channels],
            Storage::Int16 => analog_recoding(model),
        };
        // DEC cannot hold the tiniest floats: a scale flushed to zero would flip the storage.
        let stored =
            options
                .processor
                .f32(options.processor.put_f32(scale).map_err(|source| {
                    WriteError::FloatRange {
                        what: "POINT:SCALE".into(),
                        source,
                    }
                })?);
        if stored == 0.0 && scale != 0.0 {
            return Err(WriteError::FloatRange {
                what: "POINT:SCALE".into(),
                source: FloatRangeError { value: scale },
            });
        }
        // A first frame of 0 (OptiTrack's numbering) is kept: the header's 0..0 of one frame
        // (or of none) is told apart by POINT:FRAMES, which is always written.
        let first = u32::try_from(model.first_frame)
            .map(u64::from)
            .map_err(|_| WriteError::FirstFrame {
                first: model.first_frame,
            })?;
        // No frames: the header's range is empty (last = first − 1, or 0..0 from frame 0), as
        // C3D writes it.
        let last = (first + frames as u64).saturating_sub(1);
        // 65535 itself is ambiguous (POINT:FRAMES = 0xFFFF is how files say "more"), so it
        // is written the long way too.
        let long = last >= 65535 || frames >= 65535;
        Ok(Plan {
            scale,
            first,
            last,
            header_first: u16::try_from(first).unwrap_or(u16::MAX),
            // (No frames: first − 1, an empty range whatever the first frame; py-c3d counts
            // last − first + 1 frames.)
            header_last: if long { u16::MAX } else { last as u16 },
            analog_words,
            spf,
            analog_recode,
        })
    }
}

/// How one analog channel is re-coded for int16 storage when its raw samples are not int16
/// codes already (a float32 source) or do not fit 16 bits with their offset: value =
/// (raw − OFFSET) × SCALE is kept by a new offset and a new step (SCALE × `step`), rounding to
/// half a step. Integer samples that overflow keep whole codes (a whole `step`); fractional
/// signed samples get OFFSET 0 and the finest step under which the largest |value| fits, so
/// they err by at most half of max |value| / 32766 (at most a step of range / 65535, the range
/// taking in 0); fractional unsigned samples get the finest step spanning their range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Recode {
    pub(super) step: f64,
    pub(super) offset: i32,
}

/// Per channel, `None` when the stored samples are int16 codes that fit with their offset
/// (the source's own codes, kept); otherwise the re-coding.
fn analog_recoding(model: &C3d) -> Vec<Option<Recode>> {
    let channels = model.analog_channels();
    let (lo, hi) = if model.analog_unsigned {
        (0f64, 65535f64)
    } else {
        (-32768f64, 32767f64)
    };
    (0..channels)
        .map(|c| {
            let scale = model.analog_scales.get(c).copied().unwrap_or(1.0);
            let exact = |recode: Recode| Recode {
                step: exact_step(scale, recode.step),
                ..recode
            };
            let offset = f64::from(model.analog_offsets.get(c).copied().unwrap_or(0));
            let samples = model
                .analog_data
                .iter()
                .skip(c)
                .step_by(channels)
                .map(|&v| f64::from(v))
                .filter(|v| v.is_finite());
            let (mut min, mut max) = (offset, offset);
            let mut whole = true;
            for r in samples {
                whole &= r.fract() == 0.0;
                min = min.min(r);
                max = max.max(r);
            }
            if whole && min >= lo && max <= hi {
                return None;
            }
            // Counts relative to the offset, with 0 in the range so the new offset fits too.
            let (cmin, cmax) = ((min - offset).min(0.0), (max - offset).max(0.0));
            if !whole && !model.analog_unsigned {
                // Fractional samples, signed: codes centred on 0 with an OFFSET of 0, the
                // finest step under which the largest |value| fits (one count of headroom).
                // A zero offset is read alike by every reader (ezc3d takes |OFFSET|).
                let peak = cmax.max(-cmin);
                let step = if peak > 0.0 { peak / 32766.0 } else { 1.0 };
                return Some(exact(Recode { step, offset: 0 }));
            }
            let step = if whole {
                ((cmax - cmin) / (hi - lo)).ceil().max(1.0)
            } else if cmax > cmin {
                // One count short of the full span, so that rounding both ends cannot
                // overflow.
                (cmax - cmin) / (hi - lo - 1.0)
            } else {
                1.0
            };
            let new_min = (cmin / step).round();
            let offset = (lo - new_min.min(0.0)) as i32;
            Some(exact(Recode { step, offset }))
        })
        .collect()
}

/// The step a reader will see: the channel's new ANALOG:SCALE is `scale × step` stored as an
/// `f32`, so the codes are computed against that rounded product (as a step of the old scale);
/// otherwise the rounding of the scale, times codes up to 32767, adds up to 0.002 of a step to
/// the half step a conversion may err by. Slightly finer or coarser than asked (by 2^-24), which
/// the count of headroom in every step absorbs.
fn exact_step(scale: f32, step: f64) -> f64 {
    let scale = f64::from(scale);
    let written = f64::from((scale * step) as f32);
    if scale != 0.0 && scale.is_finite() && written != 0.0 && written.is_finite() {
        written / scale
    } else {
        step
    }
}

/// The int16 POINT:SCALE: the model's when its coordinates are already whole multiples of it
/// that fit (a source stored as int16: its own codes are kept), otherwise the finest scale
/// under which the largest coordinate fits, so a float-to-int16 conversion errs by at most
/// half of max |coordinate| / 32766; but never so fine that the largest residual (stored in
/// a byte, in units of the scale) no longer fits its 255 units.
fn int16_scale(model: &C3d) -> Result<f32, WriteError> {
    let points = model.point_count().max(1);
    let scale = model.point_scale.abs();
    let scale = if scale > 0.0 && scale.is_finite() {
        scale
    } else {
        1.0
    };
    let unit = f64::from(scale);
    let mut max_abs = 0f32;
    let mut max_residual = 0f32;
    let mut codes = true;
    for (i, point) in model.point_data.iter().enumerate() {
        if point.is_valid() {
            if !(point.x.is_finite() && point.y.is_finite() && point.z.is_finite()) {
                return Err(WriteError::NonFinite {
                    frame: i / points,
                    point: i % points,
                });
            }
            if point.residual.is_finite() {
                max_residual = max_residual.max(point.residual);
            }
            for v in [point.x, point.y, point.z] {
                max_abs = max_abs.max(v.abs());
                // A code × scale read back as float32 is within a few ulps of the code.
                let code = f64::from(v) / unit;
                codes &= (code - code.round()).abs() <= 0.01;
            }
        }
    }
    let fits = (f64::from(max_abs) / unit).round() <= 32767.0;
    if (codes && fits) || max_abs == 0.0 {
        Ok(scale)
    } else {
        // One count of headroom, so that rounding can never reach 32768.
        Ok((max_abs / 32766.0).max(max_residual / 255.0))
    }
}
