//! [`compute`]: a file's plates turned into forces, moments, COPs and free moments at every
//! analog sample, in the lab frame.

use std::ops::Range;

use crate::error::{Warning, WarningCode};
use crate::forces::math::{self, Local, PlateFrame, V3};
use crate::forces::options::{ForceError, ForceOptions, MAX_OUTPUT_BYTES};
use crate::forces::plate::{cop_polynomial, ForcePlate};
use crate::read::file::C3dFile;

/// Frames the baseline falls back to when FORCE_PLATFORM:ZERO cannot be used.
pub const FALLBACK_ZERO_FRAMES: usize = 10;

/// The forces of the selected plates over a window of frames.
///
/// Sample `i` of a window is frame `first_frame + i / samples_per_frame`, sample
/// `i % samples_per_frame` of it; its time is
/// [`Clock::sample_time`](crate::Clock::sample_time) of those, as `export --analog` has it.
#[derive(Clone, Debug, PartialEq)]
pub struct Forces {
    /// Analog samples per second.
    pub rate: f64,
    /// Analog samples per frame.
    pub samples_per_frame: usize,
    /// The file frame number of sample 0 (the window's first frame).
    pub first_frame: i64,
    /// POINT:UNITS: the unit of COPs, and of moments with N.
    pub units: String,
    /// The good selected plates, in plate-number order.
    pub plates: Vec<PlateForces>,
    /// A `force-plate` warning for each bad plate left out, the baseline's fallbacks …
    pub warnings: Vec<Warning>,
}

/// One plate's values, one per analog sample of the window, in the lab frame.
#[derive(Clone, Debug, PartialEq)]
pub struct PlateForces {
    /// The plate.
    pub plate: ForcePlate,
    /// The force on the plate, in N.
    pub force: Vec<[f64; 3]>,
    /// The moment about [`ForcePlate::centre`], in N × POINT:UNITS.
    pub moment: Vec<[f64; 3]>,
    /// The centre of pressure, in POINT:UNITS; `None` below the COP threshold.
    pub cop: Vec<Option<[f64; 3]>>,
    /// The free moment: the torque at the COP about the plate's normal, as a vector, in
    /// N × POINT:UNITS; `None` below the COP threshold. Moment = (COP − centre) × force +
    /// free moment.
    pub free_moment: Vec<Option<[f64; 3]>>,
}

/// Computes the forces of a file's plates.
///
/// Each channel is read as `export --analog` reads it ((raw − OFFSET) × SCALE × GEN_SCALE);
/// types 1–4 are computed (types 2–4 give ezc3d 1.7.2's values; type 1 keeps the identity
/// moment = (COP − centre) × force + free moment, which ezc3d's type 1 breaks by a sign).
///
/// # Errors
/// [`ForceError`] when every selected plate is bad, a plate asked for is missing or bad, or
/// the frames asked for are not the file's. A file without plates gives no plates and a
/// warning.
pub fn compute(file: &C3dFile<'_>, options: &ForceOptions) -> Result<Forces, ForceError> {
    let mut warnings = Vec::new();
    let selected = select(
        file.force_plates(),
        options.plates.as_deref(),
        &mut warnings,
    )?;
    let window = window(file, options)?;
    let analog = file.analog_info();
    let spf = analog.samples_per_frame;
    check_size(selected.len(), window.len().saturating_mul(spf))?;
    let mut plates: Vec<Computing> = selected
        .into_iter()
        .filter_map(|p| {
            let poly = cop_polynomial(file.parameters(), p.number - 1);
            Computing::new(p, poly)
        })
        .collect();
    let kept = window.len() * spf;
    for p in &mut plates {
        p.out.force.reserve_exact(kept);
        p.out.moment.reserve_exact(kept);
        p.out.cop.reserve_exact(kept);
        p.out.free_moment.reserve_exact(kept);
    }
    if options.baseline && !plates.is_empty() {
        let zero = zero_frames(file, &mut warnings);
        for p in &mut plates {
            p.baseline = baseline(file, &p.channels, zero.clone());
        }
    }
    let mut values = vec![0.0; analog.channels * spf];
    // No plate, no pass (a damaged file can claim millions of frames that hold nothing).
    let frames = if plates.is_empty() {
        0
    } else {
        file.frame_count()
    };
    for frame in file.frames().take(frames) {
        let n = frame.analog_into(&mut values);
        values[n..].fill(f64::NAN);
        let keep = window.contains(&frame.index());
        for p in &mut plates {
            for sample in values.chunks_exact(analog.channels.max(1)).take(spf) {
                p.push(sample, keep);
            }
        }
    }
    let plates = plates
        .into_iter()
        .map(|p| p.finish(options.cop_threshold))
        .collect();
    for w in &mut warnings {
        w.offset = named_offset(file, &w.message);
    }
    let first = i64::try_from(window.start).unwrap_or(i64::MAX);
    Ok(Forces {
        rate: analog.rate,
        samples_per_frame: spf,
        first_frame: file.first_frame().saturating_add(first),
        units: file.point_info().units.clone(),
        plates,
        warnings,
    })
}

/// A `force-plate` warning.
fn warning(message: String) -> Warning {
    Warning {
        code: WarningCode::ForcePlate,
        message,
        offset: None,
    }
}

/// The byte offset of the data of the first FORCE_PLATFORM parameter a message names, when
/// the file has it: where a reader of the warning should look.
fn named_offset(file: &C3dFile<'_>, message: &str) -> Option<u64> {
    let (_, rest) = message.split_once("FORCE_PLATFORM:")?;
    let end = rest
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(rest.len());
    let p = file.parameters().get("FORCE_PLATFORM", &rest[..end])?;
    Some(p.data_offset as u64)
}

/// The plates asked for (all when `wanted` is `None`), each bad one a warning when it is left
/// out, an error when it was asked for by number.
fn select(
    all: Vec<ForcePlate>,
    wanted: Option<&[usize]>,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<ForcePlate>, ForceError> {
    if all.is_empty() {
        warnings.push(warning(
            "the file has no force plates (FORCE_PLATFORM:USED is 0 or missing)".to_string(),
        ));
        return match wanted.and_then(|w| w.first()) {
            Some(&number) => Err(ForceError::NoSuchPlate { number, count: 0 }),
            None => Ok(Vec::new()),
        };
    }
    let count = all.len();
    let chosen: Vec<ForcePlate> = match wanted {
        None => all,
        Some(numbers) => {
            let mut numbers = numbers.to_vec();
            numbers.sort_unstable();
            numbers.dedup();
            let mut chosen = Vec::new();
            for number in numbers {
                let plate = all
                    .get(number.wrapping_sub(1))
                    .ok_or(ForceError::NoSuchPlate { number, count })?;
                if let Some(reason) = &plate.error {
                    let reason = reason.clone();
                    return Err(ForceError::BadPlate { number, reason });
                }
                chosen.push(plate.clone());
            }
            chosen
        }
    };
    let bad: Vec<(usize, &String)> = chosen
        .iter()
        .filter_map(|p| p.error.as_ref().map(|e| (p.number, e)))
        .collect();
    if bad.len() == chosen.len() {
        let reasons = bad.iter().map(|(n, e)| format!("plate {n}: {e}")).collect();
        return Err(ForceError::NoGoodPlate { reasons });
    }
    for (n, e) in bad {
        warnings.push(warning(format!("force plate {n}: {e}; it is left out")));
    }
    Ok(chosen.into_iter().filter(|p| p.error.is_none()).collect())
}

/// Refuses a computation whose values would pass [`MAX_OUTPUT_BYTES`].
fn check_size(plates: usize, samples: usize) -> Result<(), ForceError> {
    // Force, moment, COP and free moment per sample.
    let per_sample = (2 * std::mem::size_of::<V3>() + 2 * std::mem::size_of::<Option<V3>>()) as u64;
    let bytes = (plates as u64)
        .saturating_mul(samples as u64)
        .saturating_mul(per_sample);
    if bytes > MAX_OUTPUT_BYTES {
        return Err(ForceError::TooLarge {
            plates,
            samples,
            bytes,
            limit: MAX_OUTPUT_BYTES,
        });
    }
    Ok(())
}

/// The frame indices of the window asked for.
fn window(file: &C3dFile<'_>, options: &ForceOptions) -> Result<Range<usize>, ForceError> {
    let Some(range) = &options.frames else {
        return Ok(0..file.frame_count());
    };
    let (f0, f1) = (file.first_frame(), file.last_frame());
    let (first, last) = (*range.start(), *range.end());
    if file.frame_count() == 0 || first > last || first < f0 || last > f1 {
        return Err(ForceError::Frames {
            first,
            last,
            file_first: f0,
            file_last: f1,
        });
    }
    Ok((first - f0) as usize..(last - f0) as usize + 1)
}

/// The frame indices FORCE_PLATFORM:ZERO names (numbered as in the file), or the first 10
/// frames with a warning when it is missing, [0, 0] or not within the file.
fn zero_frames(file: &C3dFile<'_>, warnings: &mut Vec<Warning>) -> Range<usize> {
    let fallback = 0..file.frame_count().min(FALLBACK_ZERO_FRAMES);
    let zero = file
        .parameters()
        .get("FORCE_PLATFORM", "ZERO")
        .and_then(|p| p.numbers());
    let why = match zero.as_deref() {
        None | Some([] | [_]) => "FORCE_PLATFORM:ZERO is missing".to_string(),
        Some([a, b, ..]) => {
            let (a, b) = (*a as i64, *b as i64);
            let (f0, f1) = (file.first_frame(), file.last_frame());
            if a == 0 && b == 0 {
                "FORCE_PLATFORM:ZERO is [0, 0]".to_string()
            } else if a > b {
                format!("FORCE_PLATFORM:ZERO [{a}, {b}] is not a frame range")
            } else if file.frame_count() == 0 || a < f0 || b > f1 {
                format!("FORCE_PLATFORM:ZERO [{a}, {b}] is not within the file's frames {f0}..{f1}")
            } else {
                return (a - f0) as usize..(b - f0) as usize + 1;
            }
        }
    };
    warnings.push(warning(format!(
        "{why}: the baseline is the mean of the first {} frames",
        fallback.len()
    )));
    fallback
}

/// Each channel's mean over `frames` (its finite samples; 0 where none is finite).
fn baseline(file: &C3dFile<'_>, channels: &[usize], frames: Range<usize>) -> Vec<f64> {
    let spf = file.analog_info().samples_per_frame;
    let mut sums = vec![(0.0, 0u64); channels.len()];
    for frame in file.frames().skip(frames.start).take(frames.len()) {
        for s in 0..spf {
            for (sum, &c) in sums.iter_mut().zip(channels) {
                match frame.analog(s, c) {
                    Some(v) if v.is_finite() => *sum = (sum.0 + v, sum.1 + 1),
                    _ => {}
                }
            }
        }
    }
    sums.iter()
        .map(|&(sum, n)| if n == 0 { 0.0 } else { sum / n as f64 })
        .collect()
}

/// How a plate's channels become its plate-frame values.
#[derive(Clone, Copy, Debug)]
enum Kind {
    /// Type 1: Fx Fy Fz Px Py Tz.
    One,
    /// Type 2 (no matrix) or 4 (its CAL_MATRIX).
    Six(Option<[[f64; 6]; 6]>),
    /// Type 3, Kistler, with its FPCOPPOLY COP correction when the file has one.
    Kistler(Option<[f64; 12]>),
}

/// A plate being computed: what it needs, and its values so far.
struct Computing {
    plate: ForcePlate,
    kind: Kind,
    /// 0-based analog channels.
    channels: Vec<usize>,
    /// Subtracted from each channel.
    baseline: Vec<f64>,
    frame: PlateFrame,
    origin: V3,
    peak: f64,
    out: PlateForces,
}

impl Computing {
    /// Ready to compute a good plate; `None` for one that [`ForcePlate::error`] rules out.
    fn new(plate: ForcePlate, cop_poly: Option<[f64; 12]>) -> Option<Computing> {
        let needed = ForcePlate::channels_needed(plate.plate_type)?;
        let kind = match plate.plate_type {
            1 => Kind::One,
            3 => Kind::Kistler(cop_poly),
            4 => Kind::Six(Some(plate.cal_matrix?)),
            _ => Kind::Six(None),
        };
        let channels: Vec<usize> = plate
            .channels
            .get(..needed)?
            .iter()
            .map(|&c| usize::try_from(c - 1).ok())
            .collect::<Option<_>>()?;
        Some(Computing {
            kind,
            baseline: vec![0.0; channels.len()],
            channels,
            frame: PlateFrame::new(&plate.corners)?,
            origin: math::sensor_origin(plate.origin),
            peak: 0.0,
            out: PlateForces {
                plate: plate.clone(),
                force: Vec::new(),
                moment: Vec::new(),
                cop: Vec::new(),
                free_moment: Vec::new(),
            },
            plate,
        })
    }

    /// One analog sample (all channels): its |F| counts towards the peak; its values are
    /// kept when it is in the window.
    fn push(&mut self, sample: &[f64], keep: bool) {
        let mut ch = [0.0; 8];
        for (k, (&c, b)) in self.channels.iter().zip(&self.baseline).enumerate() {
            ch[k] = sample.get(c).copied().unwrap_or(f64::NAN) - b;
        }
        let six = [ch[0], ch[1], ch[2], ch[3], ch[4], ch[5]];
        if !keep {
            // Outside the window only |F| counts, for the threshold's peak (a rotation keeps
            // it, so the plate frame's force serves, computed as below).
            let force = match &self.kind {
                Kind::One => [ch[0], ch[1], ch[2]],
                Kind::Six(cal) => math::six_channel_force(&six, cal.as_ref()),
                Kind::Kistler(_) => math::kistler_force(&ch),
            };
            self.peak = self.peak.max(math::norm(force));
            return;
        }
        let local: Local = match &self.kind {
            Kind::One => math::type1(&six),
            Kind::Six(cal) => math::six_channel(&six, cal.as_ref(), self.origin),
            Kind::Kistler(poly) => math::kistler(&ch, self.origin, poly.as_ref()),
        };
        self.peak = self.peak.max(math::norm(local.force));
        let out = &mut self.out;
        out.force.push(self.frame.to_lab(local.force));
        out.moment.push(self.frame.to_lab(local.moment));
        let cop = math::add(self.frame.to_lab(local.cop), self.plate.centre);
        out.cop.push(Some(cop));
        out.free_moment.push(Some(self.frame.to_lab(local.free)));
    }

    /// The values, with the COP and free moment taken out below the threshold (or where
    /// they are not finite).
    fn finish(mut self, threshold: crate::forces::options::CopThreshold) -> PlateForces {
        let limit = threshold.newtons(self.peak);
        let out = &mut self.out;
        for ((force, cop), free) in out.force.iter().zip(&mut out.cop).zip(&mut out.free_moment) {
            let finite = |v: &Option<V3>| v.is_some_and(|v| v.iter().all(|x| x.is_finite()));
            let magnitude = math::norm(*force);
            let defined = magnitude >= limit && magnitude > 0.0 && finite(cop) && finite(free);
            if !defined {
                *cop = None;
                *free = None;
            }
        }
        self.out
    }
}
