//! No truncation of any corpus file makes the reader panic, hang or over-allocate: every
//! length that cuts the header or parameter section is tried, byte by byte, and lengths that cut
//! the data section are tried around the first frames and at spread-out points. Where a cut
//! file still parses, its force plates are computed too (the plate files among them: types 1–4,
//! up to 14 plates).

use crate::util::corpus_files;

/// Parses `data` and, when that succeeds, decodes everything it claims to hold.
fn exercise(data: &[u8]) {
    let Ok(f) = c3d::C3dFile::parse(data) else {
        return;
    };
    let mut points = vec![c3d::Point::default(); f.point_info().count];
    let mut analog = vec![0.0; f.analog_info().channels * f.analog_info().samples_per_frame];
    let mut n = 0;
    for frame in f.frames() {
        frame.points_into(&mut points);
        frame.analog_into(&mut analog);
        n += 1;
    }
    assert_eq!(n, f.frame_count());
    assert!(f.frame_count() * f.layout().frame_size <= data.len());
    for j in 0..f.point_info().count.min(3) {
        assert_eq!(f.trajectory(j).len(), f.frame_count());
    }
    exercise_plates(&f);
}

/// Computes the plates of a (possibly cut) file, with and without the baseline: each gives
/// values for every sample read, or a one-line error, never a panic.
fn exercise_plates(f: &c3d::C3dFile<'_>) {
    let samples = f.frame_count() * f.analog_info().samples_per_frame;
    for baseline in [false, true] {
        let options = c3d::forces::ForceOptions {
            baseline,
            ..c3d::forces::ForceOptions::default()
        };
        match c3d::forces::compute(f, &options) {
            Ok(out) => {
                for p in &out.plates {
                    assert!(p.plate.error.is_none());
                    assert_eq!(p.force.len(), samples);
                    assert_eq!(
                        (p.moment.len(), p.cop.len(), p.free_moment.len()),
                        (samples, samples, samples)
                    );
                }
            }
            Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
        }
    }
}

#[test]
fn no_truncation_of_any_corpus_file_panics() {
    crate::util::require_corpus!();
    let files = corpus_files();
    std::thread::scope(|s| {
        for chunk in files.chunks(files.len().div_ceil(2)) {
            s.spawn(move || {
                for path in chunk {
                    let data = std::fs::read(path).expect("corpus file");
                    // Where the data section starts in the whole file bounds the exhaustive part.
                    let (data_offset, frame_size) = c3d::C3dFile::parse(&data)
                        .map(|f| (f.layout().data_offset, f.layout().frame_size.max(1)))
                        .unwrap_or((data.len(), 1));
                    let exhaustive_end = data_offset.min(data.len());
                    for len in 0..exhaustive_end {
                        // Parsing only: no frames can exist before the data section starts.
                        let _ = c3d::C3dFile::parse(&data[..len]);
                    }
                    let mut lens: Vec<usize> = (exhaustive_end
                        ..(exhaustive_end + 2 * frame_size + 2).min(data.len()))
                        .collect();
                    lens.extend(
                        (1..16).map(|k| exhaustive_end + (data.len() - exhaustive_end) * k / 16),
                    );
                    lens.push(data.len().saturating_sub(1));
                    for len in lens {
                        exercise(&data[..len.min(data.len())]);
                    }
                }
            });
        }
    });
}
