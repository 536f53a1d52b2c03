//! Frames: lazy, borrowed views of one frame's bytes that decode on access.

use crate::encoding::{Encoding, EncodingFn, Processor, Storage};
use crate::read::layout::{AnalogInfo, Layout, PointInfo};

/// A 3-D point sample as stored: coordinates in file units, and the fourth word decoded per the
/// specification (high byte: camera mask; low byte: residual in units of |POINT:SCALE|).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Point {
    /// X in file units (POINT:UNITS).
    pub x: f32,
    /// Y in file units.
    pub y: f32,
    /// Z in file units.
    pub z: f32,
    /// The residual in file units; negative (−1) when the point is invalid, 0 when it was
    /// interpolated or otherwise modified.
    pub residual: f32,
    /// Which of 7 cameras saw the point (bit 0 = camera 1).
    pub cameras: u8,
}

impl Point {
    /// Valid: the fourth word is not negative.
    pub fn is_valid(&self) -> bool {
        self.residual >= 0.0
    }

    /// The coordinates, or `None` when the point is invalid.
    pub fn position(&self) -> Option<[f32; 3]> {
        self.is_valid().then_some([self.x, self.y, self.z])
    }
}

/// The fourth word of a float point: the integer word stored as a number (the specification:
/// convert to a signed integer first). Writers store it signed or, like Vicon Workstation, as the
/// unsigned 16-bit value (65535.0: all cameras, residual 255, valid, as ezc3d and py-c3d agree).
/// A value outside both ranges is not such a number; some writers (Biogesta) store the int16
/// word itself there, so its first 16 bits are read as the word. Not-a-number is invalid.
#[inline]
pub(crate) fn fourth_word<E: Encoding>(fourth: f32, first_half: [u8; 2]) -> i32 {
    if (-32768.0..=65535.0).contains(&fourth) {
        fourth as i32
    } else if fourth.is_finite() {
        i32::from(E::i16(first_half))
    } else {
        -1
    }
}

/// Frames whose point bytes [`Decoder::trajectories`] gathers before decoding them.
const TRAJECTORY_BLOCK: usize = 64;

/// Points whose words [`Decoder::decode_points`] decodes as one slice.
const POINT_BLOCK: usize = 16;

/// Everything needed to decode a frame, worked out once per file.
#[derive(Clone, Debug)]
pub(crate) struct Decoder {
    processor: Processor,
    storage: Storage,
    points: usize,
    scale: f32,
    residual_unit: f32,
    channels: usize,
    samples_per_frame: usize,
    first_frame: i64,
    /// SCALE × GEN_SCALE per channel.
    gains: Vec<f64>,
    offsets: Vec<f64>,
    unsigned: bool,
}

impl Decoder {
    pub(crate) fn new(layout: &Layout, points: &PointInfo, analog: &AnalogInfo) -> Decoder {
        Decoder {
            processor: layout.processor,
            storage: layout.storage,
            points: points.count,
            scale: points.scale,
            residual_unit: points.scale.abs(),
            channels: analog.channels,
            samples_per_frame: analog.samples_per_frame,
            first_frame: layout.first_frame,
            gains: analog.scales.iter().map(|s| s * analog.gen_scale).collect(),
            offsets: analog.offsets.clone(),
            unsigned: analog.unsigned,
        }
    }

    fn point_bytes(&self) -> usize {
        self.points * 4 * self.storage.word_size()
    }

    #[inline]
    fn decode_point<E: Encoding>(&self, b: &[u8]) -> Point {
        match self.storage {
            Storage::Int16 => {
                let w = |i: usize| E::i16([b[2 * i], b[2 * i + 1]]);
                let fourth = w(3);
                self.finish(
                    f32::from(w(0)) * self.scale,
                    f32::from(w(1)) * self.scale,
                    f32::from(w(2)) * self.scale,
                    i32::from(fourth),
                )
            }
            Storage::Float32 => {
                let f = |i: usize| E::f32([b[4 * i], b[4 * i + 1], b[4 * i + 2], b[4 * i + 3]]);
                let word = fourth_word::<E>(f(3), [b[12], b[13]]);
                self.finish(f(0), f(1), f(2), word)
            }
        }
    }

    /// Decodes consecutive points from `bytes` into `out`, as many as both hold; returns how
    /// many. The words of [`POINT_BLOCK`] points at a time are decoded as one slice
    /// ([`Encoding::f32_slice`], [`Encoding::i16_slice`]) into a stack buffer, then assembled:
    /// the same loops for every processor, with no branch per value.
    #[inline]
    fn decode_points<E: Encoding>(&self, bytes: &[u8], out: &mut [Point]) -> usize {
        let mut n = 0;
        match self.storage {
            Storage::Float32 => {
                let mut words = [0f32; 4 * POINT_BLOCK];
                for (outs, b) in out
                    .chunks_mut(POINT_BLOCK)
                    .zip(bytes.chunks(16 * POINT_BLOCK))
                {
                    let k = E::f32_slice(b, &mut words) / 4;
                    for ((o, w), raw) in outs
                        .iter_mut()
                        .zip(words.chunks_exact(4))
                        .zip(b.chunks_exact(16))
                        .take(k)
                    {
                        let word = fourth_word::<E>(w[3], [raw[12], raw[13]]);
                        *o = self.finish(w[0], w[1], w[2], word);
                        n += 1;
                    }
                    if k < outs.len() {
                        break;
                    }
                }
            }
            Storage::Int16 => {
                let mut words = [0i16; 4 * POINT_BLOCK];
                let scale = self.scale;
                // Under a scale that keeps every int16 finite, only the fourth word decides.
                let finite = (32768.0 * scale).is_finite();
                for (outs, b) in out
                    .chunks_mut(POINT_BLOCK)
                    .zip(bytes.chunks(8 * POINT_BLOCK))
                {
                    let k = E::i16_slice(b, &mut words) / 4;
                    for (o, w) in outs.iter_mut().zip(words.chunks_exact(4)).take(k) {
                        let (x, y, z) = (
                            f32::from(w[0]) * scale,
                            f32::from(w[1]) * scale,
                            f32::from(w[2]) * scale,
                        );
                        let word = i32::from(w[3]);
                        *o = if finite {
                            self.finish_valid(x, y, z, word, word >= 0)
                        } else {
                            self.finish(x, y, z, word)
                        };
                        n += 1;
                    }
                    if k < outs.len() {
                        break;
                    }
                }
            }
        }
        n
    }

    #[inline]
    fn finish(&self, x: f32, y: f32, z: f32, word: i32) -> Point {
        let valid = word >= 0 && x.is_finite() && y.is_finite() && z.is_finite();
        self.finish_valid(x, y, z, word, valid)
    }

    /// A point whose validity is known.
    #[inline]
    fn finish_valid(&self, x: f32, y: f32, z: f32, word: i32, valid: bool) -> Point {
        Point {
            x,
            y,
            z,
            residual: if valid {
                (word & 0xff) as f32 * self.residual_unit
            } else {
                -1.0
            },
            cameras: ((word >> 8) & 0x7f) as u8,
        }
    }

    fn point_at(&self, frame: &[u8], j: usize) -> Option<Point> {
        if j >= self.points {
            return None;
        }
        let size = 4 * self.storage.word_size();
        let b = frame.get(j * size..(j + 1) * size)?;
        Some(match self.processor {
            Processor::Intel => self.decode_point::<crate::encoding::Intel>(b),
            Processor::Dec => self.decode_point::<crate::encoding::Dec>(b),
            Processor::Mips => self.decode_point::<crate::encoding::Mips>(b),
        })
    }

    fn points_into(&self, frame: &[u8], out: &mut [Point]) -> usize {
        struct F<'d, 'o> {
            d: &'d Decoder,
            frame: &'d [u8],
            out: &'o mut [Point],
        }
        impl EncodingFn<usize> for F<'_, '_> {
            fn call<E: Encoding>(self) -> usize {
                let bytes = self.frame.get(..self.d.point_bytes()).unwrap_or(self.frame);
                self.d.decode_points::<E>(bytes, self.out)
            }
        }
        self.processor.dispatch(F {
            d: self,
            frame,
            out,
        })
    }

    #[inline]
    fn analog_raw<E: Encoding>(&self, b: &[u8]) -> f64 {
        match self.storage {
            Storage::Int16 => {
                let raw = [b[0], b[1]];
                if self.unsigned {
                    f64::from(E::u16(raw))
                } else {
                    f64::from(E::i16(raw))
                }
            }
            Storage::Float32 => f64::from(E::f32([b[0], b[1], b[2], b[3]])),
        }
    }

    /// One raw analog word, dispatching on the processor (for single values; loops use
    /// [`Decoder::analog_raw`] monomorphised).
    fn analog_raw_any(&self, b: &[u8]) -> f64 {
        match self.processor {
            Processor::Intel => self.analog_raw::<crate::encoding::Intel>(b),
            Processor::Dec => self.analog_raw::<crate::encoding::Dec>(b),
            Processor::Mips => self.analog_raw::<crate::encoding::Mips>(b),
        }
    }

    fn analog_at(&self, frame: &[u8], sample: usize, channel: usize) -> Option<f64> {
        if sample >= self.samples_per_frame || channel >= self.channels {
            return None;
        }
        let word = self.storage.word_size();
        let at = self.point_bytes() + (sample * self.channels + channel) * word;
        let b = frame.get(at..at + word)?;
        Some((self.analog_raw_any(b) - self.offsets[channel]) * self.gains[channel])
    }

    fn analog_into(&self, frame: &[u8], out: &mut [f64]) -> usize {
        struct F<'d, 'o> {
            d: &'d Decoder,
            frame: &'d [u8],
            out: &'o mut [f64],
        }
        impl EncodingFn<usize> for F<'_, '_> {
            fn call<E: Encoding>(self) -> usize {
                let d = self.d;
                let word = d.storage.word_size();
                let words = self.frame.get(d.point_bytes()..).unwrap_or(&[]);
                let total = (d.channels * d.samples_per_frame)
                    .min(self.out.len())
                    .min(words.len() / word);
                // Sample by sample, each channel with its own offset and gain; the storage
                // is matched once per frame, not once per value.
                let rows = self.out[..total]
                    .chunks_mut(d.channels)
                    .zip(words[..total * word].chunks(d.channels * word));
                let scales = d.offsets.iter().zip(&d.gains);
                match (d.storage, d.unsigned) {
                    (Storage::Float32, _) => {
                        for (out, bytes) in rows {
                            let words = bytes.chunks_exact(4).zip(scales.clone());
                            for (o, (b, (offset, gain))) in out.iter_mut().zip(words) {
                                let raw = E::f32([b[0], b[1], b[2], b[3]]);
                                *o = (f64::from(raw) - offset) * gain;
                            }
                        }
                    }
                    (Storage::Int16, unsigned) => {
                        for (out, bytes) in rows {
                            let words = bytes.chunks_exact(2).zip(scales.clone());
                            for (o, (b, (offset, gain))) in out.iter_mut().zip(words) {
                                let raw = if unsigned {
                                    f64::from(E::u16([b[0], b[1]]))
                                } else {
                                    f64::from(E::i16([b[0], b[1]]))
                                };
                                *o = (raw - offset) * gain;
                            }
                        }
                    }
                }
                total
            }
        }
        if self.channels == 0 {
            return 0;
        }
        self.processor.dispatch(F {
            d: self,
            frame,
            out,
        })
    }

    /// Several points' positions in every frame, in one pass over the frames: each frame's
    /// bytes are fetched from memory once for all the points, which is what a pass per point
    /// cannot do when the frames are larger than the caches. `outs[k]` (cleared first) gets
    /// `points[k]`'s positions; it stays empty when that point is out of range.
    pub(crate) fn trajectories(
        &self,
        frames: &[u8],
        frame_size: usize,
        points: &[usize],
        outs: &mut [Vec<Option<[f32; 3]>>],
    ) {
        struct F<'d, 'o> {
            d: &'d Decoder,
            frames: &'d [u8],
            frame_size: usize,
            offsets: Vec<(usize, usize)>,
            outs: &'o mut [Vec<Option<[f32; 3]>>],
        }
        impl EncodingFn<()> for F<'_, '_> {
            fn call<E: Encoding>(self) {
                let size = 4 * self.d.storage.word_size();
                let d = self.d;
                // The loop waits on memory. Gathering a block of frames' raw point bytes first
                // (a load and a store each, no branch on the data) keeps many fetches in
                // flight; decoding them one by one would let only a few frames' worth be.
                let mut raw = [[0u8; 16]; TRAJECTORY_BLOCK];
                for block in self.frames.chunks(TRAJECTORY_BLOCK * self.frame_size) {
                    let n = block.len() / self.frame_size;
                    for &(k, at) in &self.offsets {
                        let frames = raw.iter_mut().zip(block.chunks_exact(self.frame_size));
                        // A copy of constant length is a single load and store.
                        if size == 16 {
                            for (r, frame) in frames {
                                r.copy_from_slice(&frame[at..at + 16]);
                            }
                        } else {
                            for (r, frame) in frames {
                                r[..8].copy_from_slice(&frame[at..at + 8]);
                            }
                        }
                        let out = &mut self.outs[k];
                        out.extend(
                            raw[..n]
                                .iter()
                                .map(|r| d.decode_point::<E>(&r[..size]).position()),
                        );
                    }
                }
            }
        }
        let size = 4 * self.storage.word_size();
        let count = frames.len().checked_div(frame_size).unwrap_or(0);
        let mut offsets = Vec::with_capacity(points.len());
        for (k, (&j, out)) in points.iter().zip(outs.iter_mut()).enumerate() {
            out.clear();
            let at = j.saturating_mul(size);
            if j < self.points && at + size <= frame_size {
                out.reserve_exact(count);
                offsets.push((k, at));
            }
        }
        if offsets.is_empty() {
            return;
        }
        self.processor.dispatch(F {
            d: self,
            frames,
            frame_size,
            offsets,
            outs,
        });
    }
}

/// One frame: its bytes in the file, decoded on access.
#[derive(Clone, Copy, Debug)]
pub struct Frame<'f> {
    bytes: &'f [u8],
    index: usize,
    decoder: &'f Decoder,
}

impl<'f> Frame<'f> {
    pub(crate) fn new(bytes: &'f [u8], index: usize, decoder: &'f Decoder) -> Frame<'f> {
        Frame {
            bytes,
            index,
            decoder,
        }
    }

    /// The frame's position among the frames read, from 0.
    pub fn index(&self) -> usize {
        self.index
    }

    /// The frame number as the file numbers it (first frame + index).
    pub fn number(&self) -> i64 {
        let index = i64::try_from(self.index).unwrap_or(i64::MAX);
        self.decoder.first_frame.saturating_add(index)
    }

    /// The frame's raw bytes: points, then analog samples.
    pub fn raw(&self) -> &'f [u8] {
        self.bytes
    }

    /// Point `j`, or `None` when `j` is out of range.
    pub fn point(&self, j: usize) -> Option<Point> {
        self.decoder.point_at(self.bytes, j)
    }

    /// Decodes every point into `out`, as many as fit; returns how many were written.
    pub fn points_into(&self, out: &mut [Point]) -> usize {
        self.decoder.points_into(self.bytes, out)
    }

    /// Every point, in a new vector.
    pub fn points(&self) -> Vec<Point> {
        let mut v = vec![Point::default(); self.decoder.points];
        let n = self.points_into(&mut v);
        v.truncate(n);
        v
    }

    /// One analog value, scaled: (raw − OFFSET) × SCALE × GEN_SCALE.
    pub fn analog(&self, sample: usize, channel: usize) -> Option<f64> {
        self.decoder.analog_at(self.bytes, sample, channel)
    }

    /// Every analog sample of the frame as stored, before offset and scale (unsigned samples
    /// as 0–65535), into `out`; returns how many were written.
    pub fn analog_raw_into(&self, out: &mut [f32]) -> usize {
        let d = self.decoder;
        let word = d.storage.word_size();
        let words = self.bytes.get(d.point_bytes()..).unwrap_or(&[]);
        let total = d.channels * d.samples_per_frame;
        let mut n = 0;
        for (o, b) in out.iter_mut().zip(words.chunks_exact(word).take(total)) {
            *o = d.analog_raw_any(b) as f32;
            n += 1;
        }
        n
    }

    /// Every analog value of the frame, scaled, sample by sample (all channels of sample 0,
    /// then of sample 1 …), into `out`; returns how many were written.
    pub fn analog_into(&self, out: &mut [f64]) -> usize {
        self.decoder.analog_into(self.bytes, out)
    }
}

/// An iterator over frames.
#[derive(Clone, Debug)]
pub struct Frames<'f> {
    data: &'f [u8],
    frame_size: usize,
    next_index: usize,
    end_index: usize,
    decoder: &'f Decoder,
}

impl<'f> Frames<'f> {
    /// `count` frames of `frame_size` bytes from `data` (which holds them all unless the frames
    /// are empty, as in a file with neither points nor analog channels).
    pub(crate) fn new(
        data: &'f [u8],
        frame_size: usize,
        count: usize,
        decoder: &'f Decoder,
    ) -> Frames<'f> {
        // Empty frames (no points, no analog) need no bytes: all `count` of them exist.
        let end_index = data
            .len()
            .checked_div(frame_size)
            .map_or(count, |n| count.min(n));
        Frames {
            data,
            frame_size,
            next_index: 0,
            end_index,
            decoder,
        }
    }

    fn at(&self, i: usize) -> Frame<'f> {
        let start = i * self.frame_size;
        let bytes = self.data.get(start..start + self.frame_size).unwrap_or(&[]);
        Frame::new(bytes, i, self.decoder)
    }
}

impl<'f> Iterator for Frames<'f> {
    type Item = Frame<'f>;
    fn next(&mut self) -> Option<Frame<'f>> {
        if self.next_index >= self.end_index {
            return None;
        }
        let f = self.at(self.next_index);
        self.next_index += 1;
        Some(f)
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.end_index - self.next_index;
        (n, Some(n))
    }
    /// Jumps straight to the frame: `skip(n)` (as `export --frames` does) costs nothing.
    fn nth(&mut self, n: usize) -> Option<Frame<'f>> {
        self.next_index = self.next_index.saturating_add(n).min(self.end_index);
        self.next()
    }
}

impl DoubleEndedIterator for Frames<'_> {
    fn next_back(&mut self) -> Option<Self::Item> {
        if self.next_index >= self.end_index {
            return None;
        }
        self.end_index -= 1;
        Some(self.at(self.end_index))
    }
}

impl ExactSizeIterator for Frames<'_> {}

#[cfg(test)]
mod tests {
    use crate::{C3d, C3dFile, Processor, Storage, WriteOptions};

    /// 150 frames (two whole gather blocks and part of a third) of three markers, some frames
    /// invalid, in every encoding: one pass over several points gives what a pass per point
    /// gives, and what the frames give one by one.
    #[test]
    fn trajectories_agree_with_a_pass_per_point_in_every_encoding() {
        let mut model = C3d::new(100.0);
        for m in 0..3 {
            let path: Vec<Option<[f32; 3]>> = (0..150)
                .map(|i| {
                    let v = (i * (m + 1)) as f32;
                    (i % (7 + m) != 3).then_some([v, -v, 1000.0 + v])
                })
                .collect();
            model.add_point(&format!("M{m}"), &path);
        }
        for processor in [Processor::Intel, Processor::Dec, Processor::Mips] {
            for storage in [Storage::Int16, Storage::Float32] {
                let options = WriteOptions::new(processor, storage);
                let bytes = crate::write::to_vec(&model, &options).unwrap();
                let file = C3dFile::parse(&bytes).unwrap();
                let all = file.trajectories(&[2, 0, 1, 2, 9]);
                for (k, &j) in [2, 0, 1, 2].iter().enumerate() {
                    assert_eq!(all[k], file.trajectory(j), "{processor:?} {storage:?} {j}");
                    let by_frame: Vec<_> = file
                        .frames()
                        .map(|f| f.point(j).and_then(|p| p.position()))
                        .collect();
                    assert_eq!(all[k], by_frame, "{processor:?} {storage:?} {j}");
                    assert_eq!(all[k].len(), 150);
                    assert_eq!(
                        all[k].iter().filter(|p| p.is_none()).count(),
                        (149 - 3) / (7 + j) + 1
                    );
                }
                assert!(all[4].is_empty(), "no point 9");
            }
        }
    }
}
