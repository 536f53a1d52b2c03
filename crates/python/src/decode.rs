//! Decoding a file's frames into the arrays `C3dFile` returns: points, per-point values and
//! analog samples, each large read on a few threads, each thread filling its own frames' rows.

use std::ops::Range;

use numpy::ndarray::{Array2, Array3};

use c3d::{C3dFile, Point};

/// An invalid point, for a marker index a frame does not hold.
const INVALID: Point = Point {
    x: f32::NAN,
    y: f32::NAN,
    z: f32::NAN,
    residual: -1.0,
    cameras: 0,
};

/// Calls `each(row, frame_points)` for every frame of `rows`, with that frame's points of
/// `markers` in order (invalid where the frame does not hold one) and the output row of
/// `width × markers.len()` values that the frame fills.
fn each_frame<T>(
    file: &C3dFile<'_>,
    markers: &[usize],
    rows: Range<usize>,
    out: &mut [T],
    width: usize,
    each: &(impl Fn(&mut [T], &[Point]) + Sync),
) {
    let count = file.point_info().count;
    let all = markers.len() == count && markers.iter().enumerate().all(|(i, &j)| i == j);
    let mut buf = vec![INVALID; if all { count } else { markers.len() }];
    let row_len = (width * markers.len()).max(1);
    for (index, row) in rows.zip(out.chunks_exact_mut(row_len)) {
        let Some(frame) = file.frame(index) else {
            break;
        };
        if all {
            let n = frame.points_into(&mut buf);
            buf.get_mut(n..)
                .into_iter()
                .flatten()
                .for_each(|p| *p = INVALID);
        } else {
            for (slot, &j) in buf.iter_mut().zip(markers) {
                *slot = frame.point(j).unwrap_or(INVALID);
            }
        }
        each(row, &buf);
    }
}

/// [`each_frame`] on [`threads_for`] threads, each on its own frames and their rows of `out`.
fn each_frame_threaded<T: Send>(
    file: &C3dFile<'_>,
    markers: &[usize],
    rows: Range<usize>,
    out: &mut [T],
    width: usize,
    each: impl Fn(&mut [T], &[Point]) + Sync,
) {
    let row_len = (width * markers.len()).max(1);
    let chunks = frame_chunks(rows, threads_for(out.len()));
    let each = &each;
    if let [only] = chunks.as_slice() {
        return each_frame(file, markers, only.clone(), out, width, each);
    }
    std::thread::scope(|scope| {
        let mut rest = out;
        for chunk in chunks {
            let (mine, others) = rest.split_at_mut((chunk.len() * row_len).min(rest.len()));
            rest = others;
            scope.spawn(move || each_frame(file, markers, chunk, mine, width, each));
        }
    });
}

/// The positions of `markers` in `rows`, `(frames, markers, 3)`, NaN where invalid.
pub fn points(file: &C3dFile<'_>, markers: &[usize], rows: Range<usize>) -> Array3<f32> {
    let shape = (rows.len(), markers.len(), 3);
    let mut out = vec![0f32; shape.0 * shape.1 * 3];
    each_frame_threaded(file, markers, rows, &mut out, 3, |row, points| {
        for (xyz, p) in row.chunks_exact_mut(3).zip(points) {
            xyz.copy_from_slice(&if p.is_valid() {
                [p.x, p.y, p.z]
            } else {
                [f32::NAN; 3]
            });
        }
    });
    Array3::from_shape_vec(shape, out).unwrap_or_else(|_| Array3::zeros((0, 0, 3)))
}

/// One value per point of `markers` in `rows`, `(frames, markers)`.
pub fn per_point<T: Copy + Default + Send>(
    file: &C3dFile<'_>,
    markers: &[usize],
    rows: Range<usize>,
    value: impl Fn(&Point) -> T + Sync,
) -> Array2<T> {
    let shape = (rows.len(), markers.len());
    let mut out = vec![T::default(); shape.0 * shape.1];
    each_frame_threaded(file, markers, rows, &mut out, 1, |row, points| {
        for (slot, p) in row.iter_mut().zip(points) {
            *slot = value(p);
        }
    });
    Array2::from_shape_vec(shape, out).unwrap_or_else(|_| Array2::default((0, 0)))
}

/// The scaled samples of `channels` in the frames `rows`, `(channels, samples)`, decoded on
/// [`threads_for`] threads, each filling its frames' part of every channel's row.
pub fn analogs(file: &C3dFile<'_>, channels: &[usize], rows: Range<usize>) -> Array2<f64> {
    let per_frame = file.analog_info().samples_per_frame;
    let samples = rows.len() * per_frame;
    let mut out = vec![0f64; channels.len() * samples];
    let chunks = frame_chunks(rows, threads_for(out.len()));
    // parts[k][c]: the samples of chunk k's frames in channel c's row.
    let mut parts: Vec<Vec<&mut [f64]>> = chunks.iter().map(|_| Vec::new()).collect();
    for row in out.chunks_exact_mut(samples.max(1)) {
        let mut rest = row;
        for (chunk, part) in chunks.iter().zip(&mut parts) {
            let (mine, others) = rest.split_at_mut((chunk.len() * per_frame).min(rest.len()));
            part.push(mine);
            rest = others;
        }
    }
    if let ([only], [part]) = (chunks.as_slice(), parts.as_mut_slice()) {
        fill_analogs(file, channels, only.clone(), part);
    } else {
        std::thread::scope(|scope| {
            for (chunk, mut part) in chunks.into_iter().zip(parts) {
                scope.spawn(move || fill_analogs(file, channels, chunk, &mut part));
            }
        });
    }
    Array2::from_shape_vec((channels.len(), samples), out).unwrap_or_else(|_| Array2::zeros((0, 0)))
}

/// Fills `rows_out[c]` with the samples of `channels[c]` in the frames `rows`.
fn fill_analogs(
    file: &C3dFile<'_>,
    channels: &[usize],
    rows: Range<usize>,
    rows_out: &mut [&mut [f64]],
) {
    let a = file.analog_info();
    let per_frame = a.samples_per_frame;
    let mut values = vec![f64::NAN; a.channels * per_frame];
    for (i, index) in rows.enumerate() {
        let Some(frame) = file.frame(index) else {
            break;
        };
        let n = frame.analog_into(&mut values);
        values
            .get_mut(n..)
            .into_iter()
            .flatten()
            .for_each(|v| *v = f64::NAN);
        let at = i * per_frame;
        for (row, &channel) in rows_out.iter_mut().zip(channels) {
            let Some(dst) = row.get_mut(at..at + per_frame) else {
                break;
            };
            let src = values.get(channel..).unwrap_or_default();
            for (d, v) in dst.iter_mut().zip(src.iter().step_by(a.channels.max(1))) {
                *d = *v;
            }
        }
    }
}

/// Threads to decode `values` output values on: `$C3DCUT_THREADS` when set (for any read;
/// 1 turns the threads off, for callers that run a pool of their own), else every core up to
/// 4 for a large read (at least 2²¹ values, where starting a thread costs nothing in
/// comparison) and one for the rest.
fn threads_for(values: usize) -> usize {
    if let Some(n) = std::env::var("C3DCUT_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
    {
        return n.clamp(1, 64);
    }
    if values < 1 << 21 {
        return 1;
    }
    std::thread::available_parallelism().map_or(1, |n| n.get().min(4))
}

/// `rows` in `n` consecutive chunks of (nearly) equal length, none empty unless `rows` is.
fn frame_chunks(rows: Range<usize>, n: usize) -> Vec<Range<usize>> {
    let per = rows.len().div_ceil(n.max(1)).max(1);
    let mut chunks: Vec<Range<usize>> = rows
        .clone()
        .step_by(per)
        .map(|start| start..(start + per).min(rows.end))
        .collect();
    if chunks.is_empty() {
        chunks.push(rows);
    }
    chunks
}
