//! The pass over the frames that turns each plate's channels into its values: every sample's
//! force, and the moment, COP and free moment the caller asked for ([`Outputs`]), written in
//! place into buffers sized up front. The frames are split into consecutive shares, one per
//! thread, each decoding its frames' analog samples once for all the plates.

use std::ops::Range;

use crate::forces::math::{self, Local, PlateFrame, V3};
use crate::forces::options::{CopThreshold, Outputs};
use crate::forces::plate::ForcePlate;
use crate::read::file::C3dFile;

/// Work (samples × plates) under which one thread does it all: starting a thread would cost
/// more than it saves.
const MIN_THREADED_WORK: usize = 1 << 20;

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

/// What computing one good plate needs; read-only while the threads run.
#[derive(Clone, Debug)]
pub(crate) struct Plan {
    /// The plate.
    pub plate: ForcePlate,
    kind: Kind,
    /// 0-based analog channels.
    pub channels: Vec<usize>,
    /// Subtracted from each channel.
    pub baseline: Vec<f64>,
    frame: PlateFrame,
    origin: V3,
}

impl Plan {
    /// Ready to compute a good plate; `None` for one that [`ForcePlate::error`] rules out.
    pub fn new(plate: ForcePlate, cop_poly: Option<[f64; 12]>) -> Option<Plan> {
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
        Some(Plan {
            kind,
            baseline: vec![0.0; channels.len()],
            channels,
            frame: PlateFrame::new(&plate.corners)?,
            origin: math::sensor_origin(plate.origin),
            plate,
        })
    }

    /// The plate's channels in one analog sample (all channels), less the baseline.
    fn read(&self, sample: &[f64]) -> [f64; 8] {
        let mut ch = [0.0; 8];
        for (k, (&c, b)) in self.channels.iter().zip(&self.baseline).enumerate() {
            ch[k] = sample.get(c).copied().unwrap_or(f64::NAN) - b;
        }
        ch
    }

    /// |F| of one sample, from the plate-frame force alone (a rotation keeps it): what the
    /// threshold's peak needs outside the window, computed as [`Plan::local`] computes it.
    fn magnitude(&self, sample: &[f64]) -> f64 {
        let ch = self.read(sample);
        let six = [ch[0], ch[1], ch[2], ch[3], ch[4], ch[5]];
        let force = match &self.kind {
            Kind::One => [ch[0], ch[1], ch[2]],
            Kind::Six(cal) => math::six_channel_force(&six, cal.as_ref()),
            Kind::Kistler(_) => math::kistler_force(&ch),
        };
        math::norm(force)
    }

    /// One sample's plate-frame values.
    fn local(&self, sample: &[f64]) -> Local {
        let ch = self.read(sample);
        let six = [ch[0], ch[1], ch[2], ch[3], ch[4], ch[5]];
        match &self.kind {
            Kind::One => math::type1(&six),
            Kind::Six(cal) => math::six_channel(&six, cal.as_ref(), self.origin),
            Kind::Kistler(poly) => math::kistler(&ch, self.origin, poly.as_ref()),
        }
    }
}

/// One plate's values over the window (an output not asked for stays empty), and its largest
/// plate-frame |F| over the frames the pass read.
#[derive(Debug, Default)]
pub(crate) struct Values {
    /// Force, lab frame.
    pub force: Vec<V3>,
    /// Moment about the centre, lab frame.
    pub moment: Vec<V3>,
    /// COP, lab frame; `None` where it is not defined.
    pub cop: Vec<Option<V3>>,
    /// Free moment, lab frame; `None` where the COP is not.
    pub free_moment: Vec<Option<V3>>,
    /// The largest |F|, for a [`CopThreshold::Fraction`].
    pub peak: f64,
}

impl Values {
    /// Buffers for `samples` samples of the outputs asked for.
    fn new(samples: usize, outputs: Outputs) -> Values {
        let sized = |wanted: bool| if wanted { samples } else { 0 };
        Values {
            force: vec![[0.0; 3]; samples],
            moment: vec![[0.0; 3]; sized(outputs.moment)],
            cop: vec![None; sized(outputs.cop)],
            free_moment: vec![None; sized(outputs.free_moment)],
            peak: 0.0,
        }
    }

    /// Takes out the COP and free moment where |F| is below the threshold, now that the peak
    /// is known (a threshold in newtons was applied sample by sample already).
    fn finish(&mut self, threshold: CopThreshold) {
        if let CopThreshold::Newtons(_) = threshold {
            return;
        }
        let limit = threshold.newtons(self.peak);
        for (i, force) in self.force.iter().enumerate() {
            let magnitude = math::norm(*force);
            if !(magnitude >= limit && magnitude > 0.0) {
                if let Some(c) = self.cop.get_mut(i) {
                    *c = None;
                }
                if let Some(f) = self.free_moment.get_mut(i) {
                    *f = None;
                }
            }
        }
    }
}

/// One thread's part of one plate's [`Values`]: the window's samples in its frames.
struct Share<'a> {
    force: &'a mut [V3],
    moment: &'a mut [V3],
    cop: &'a mut [Option<V3>],
    free_moment: &'a mut [Option<V3>],
}

impl Share<'_> {
    /// Sample `i` of the share from its plate-frame values. The COP and free moment are kept
    /// where both are finite and, with a threshold known up front (`limit`), |F| reaches it.
    fn put(&mut self, i: usize, plan: &Plan, local: Local, limit: Option<f64>) {
        let frame = plan.frame;
        let force = frame.to_lab(local.force);
        self.force[i] = force;
        if let Some(m) = self.moment.get_mut(i) {
            *m = frame.to_lab(local.moment);
        }
        if self.cop.is_empty() && self.free_moment.is_empty() {
            return;
        }
        let cop = math::add(frame.to_lab(local.cop), plan.plate.centre);
        let free = frame.to_lab(local.free);
        let magnitude = math::norm(force);
        let defined = cop.iter().chain(&free).all(|x| x.is_finite())
            && limit.is_none_or(|l| magnitude >= l && magnitude > 0.0);
        if let Some(c) = self.cop.get_mut(i) {
            *c = defined.then_some(cop);
        }
        if let Some(f) = self.free_moment.get_mut(i) {
            *f = defined.then_some(free);
        }
    }
}

/// The first `n` items of `rest` (fewer when it is shorter: an output not asked for), which
/// then holds the others.
fn cut<'a, T>(rest: &mut &'a mut [T], n: usize) -> &'a mut [T] {
    let all = std::mem::take(rest);
    let (head, tail) = all.split_at_mut(n.min(all.len()));
    *rest = tail;
    head
}

/// Computes every plate of `plans` over the file's frames: the values of the frames in
/// `window`, and the peak |F| over every frame read (the window alone when the threshold is
/// in newtons, which needs no peak).
pub(crate) fn run(
    file: &C3dFile<'_>,
    plans: &[Plan],
    window: Range<usize>,
    outputs: Outputs,
    threshold: CopThreshold,
) -> Vec<Values> {
    let analog = file.analog_info();
    // A file without channels has no samples to give (as a pass over its frames finds).
    let spf = if analog.channels == 0 || plans.is_empty() {
        0
    } else {
        analog.samples_per_frame
    };
    // No plate, no pass (a damaged file can claim millions of frames that hold nothing).
    let available = if spf == 0 { 0 } else { file.frames().len() };
    let window = window.start.min(available)..window.end.min(available);
    let limit = match threshold {
        CopThreshold::Newtons(n) => Some(n),
        CopThreshold::Fraction(_) => None,
    };
    let read = if limit.is_some() {
        window.clone()
    } else {
        0..available
    };
    let mut values: Vec<Values> = plans
        .iter()
        .map(|_| Values::new(window.len() * spf, outputs))
        .collect();
    let work = read.len().saturating_mul(spf).saturating_mul(plans.len());
    let shares = frame_shares(read, threads(work));
    let peaks = run_shares(file, plans, &window, &shares, &mut values, limit);
    for (v, peak) in values.iter_mut().zip(peaks) {
        v.peak = peak;
        v.finish(threshold);
    }
    values
}

/// Runs each share of frames on its own thread (the last on this one), each filling its part
/// of every plate's values; returns each plate's peak |F| over all of them.
fn run_shares(
    file: &C3dFile<'_>,
    plans: &[Plan],
    window: &Range<usize>,
    shares: &[Range<usize>],
    values: &mut [Values],
    limit: Option<f64>,
) -> Vec<f64> {
    let spf = file.analog_info().samples_per_frame;
    let kept = |r: &Range<usize>| {
        r.end
            .min(window.end)
            .saturating_sub(r.start.max(window.start))
    };
    let mut rests: Vec<_> = values
        .iter_mut()
        .map(|v| {
            (
                &mut v.force[..],
                &mut v.moment[..],
                &mut v.cop[..],
                &mut v.free_moment[..],
            )
        })
        .collect();
    let mut parts: Vec<Vec<Share<'_>>> = Vec::with_capacity(shares.len());
    for r in shares {
        let n = kept(r) * spf;
        let part = rests
            .iter_mut()
            .map(|(f, m, c, x)| Share {
                force: cut(f, n),
                moment: cut(m, n),
                cop: cut(c, n),
                free_moment: cut(x, n),
            })
            .collect();
        parts.push(part);
    }
    let all: Vec<Vec<f64>> = std::thread::scope(|scope| {
        let mut parts = parts.into_iter().zip(shares).collect::<Vec<_>>();
        let last = parts.pop();
        let handles: Vec<_> = parts
            .into_iter()
            .map(|(mut part, r)| {
                let r = r.clone();
                scope.spawn(move || fill(file, plans, window, r, &mut part, limit))
            })
            .collect();
        let mut all: Vec<Vec<f64>> = Vec::with_capacity(shares.len());
        let mine = last.map(|(mut part, r)| fill(file, plans, window, r.clone(), &mut part, limit));
        for h in handles {
            all.push(h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)));
        }
        all.extend(mine);
        all
    });
    (0..plans.len())
        .map(|k| all.iter().fold(0.0, |peak: f64, p| peak.max(p[k])))
        .collect()
}

/// One share: frames `frames` of the file, decoded once for all the plates; the window's
/// samples go into `parts` (one per plate). Returns each plate's peak |F| over the share.
fn fill(
    file: &C3dFile<'_>,
    plans: &[Plan],
    window: &Range<usize>,
    frames: Range<usize>,
    parts: &mut [Share<'_>],
    limit: Option<f64>,
) -> Vec<f64> {
    let analog = file.analog_info();
    let (spf, channels) = (analog.samples_per_frame, analog.channels.max(1));
    let mut values = vec![0.0; analog.channels * spf];
    let mut peaks = vec![0.0f64; plans.len()];
    let mut at = 0;
    for frame in file.frames().skip(frames.start).take(frames.len()) {
        let n = frame.analog_into(&mut values);
        values[n..].fill(f64::NAN);
        let keep = window.contains(&frame.index());
        for ((plan, part), peak) in plans.iter().zip(parts.iter_mut()).zip(&mut peaks) {
            for (s, sample) in values.chunks_exact(channels).take(spf).enumerate() {
                if !keep {
                    *peak = peak.max(plan.magnitude(sample));
                    continue;
                }
                let local = plan.local(sample);
                *peak = peak.max(math::norm(local.force));
                part.put(at + s, plan, local, limit);
            }
        }
        if keep {
            at += spf;
        }
    }
    peaks
}

/// Threads for `work` samples × plates: `$C3DCUT_THREADS` when set (1 turns the threads off,
/// for callers that run a pool of their own, as the Python package's reads do), else every
/// core up to 4 for a large computation and one for the rest.
fn threads(work: usize) -> usize {
    if let Some(n) = std::env::var("C3DCUT_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
    {
        return n.clamp(1, 64);
    }
    if work < MIN_THREADED_WORK {
        return 1;
    }
    std::thread::available_parallelism().map_or(1, |n| n.get().min(4))
}

/// `frames` in `n` consecutive shares of (nearly) equal length; one (maybe empty) at least.
fn frame_shares(frames: Range<usize>, n: usize) -> Vec<Range<usize>> {
    let per = frames.len().div_ceil(n.max(1)).max(1);
    let mut shares: Vec<Range<usize>> = frames
        .clone()
        .step_by(per)
        .map(|start| start..(start + per).min(frames.end))
        .collect();
    if shares.is_empty() {
        shares.push(frames);
    }
    shares
}
