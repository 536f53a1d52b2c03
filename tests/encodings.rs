//! The six `c3dorg-s01-Eb015*` files hold one capture in every processor × storage encoding:
//! Intel, DEC and MIPS, each as int16 and float32. They must decode equal.

use crate::util::corpus_file;

const NAMES: [&str; 6] = ["pi", "pr", "vi", "vr", "si", "sr"];

#[test]
fn six_encodings_of_eb015_decode_equal() {
    crate::util::require_corpus!();
    let datas: Vec<Vec<u8>> = NAMES
        .iter()
        .map(|n| std::fs::read(corpus_file(&format!("c3dorg-s01-Eb015{n}.c3d"))).expect("file"))
        .collect();
    let files: Vec<c3d::C3dFile<'_>> = datas
        .iter()
        .map(|d| c3d::C3dFile::parse(d).expect("parses"))
        .collect();
    let expect = [
        (c3d::Processor::Intel, c3d::Storage::Int16),
        (c3d::Processor::Intel, c3d::Storage::Float32),
        (c3d::Processor::Dec, c3d::Storage::Int16),
        (c3d::Processor::Dec, c3d::Storage::Float32),
        (c3d::Processor::Mips, c3d::Storage::Int16),
        (c3d::Processor::Mips, c3d::Storage::Float32),
    ];
    for (f, e) in files.iter().zip(expect) {
        assert_eq!((f.processor(), f.storage()), e);
    }
    let base = &files[0];
    let scale = base.point_info().scale.abs();
    for (name, f) in NAMES.iter().zip(&files).skip(1) {
        assert_eq!(f.frame_count(), base.frame_count(), "{name}");
        assert_eq!(f.first_frame(), base.first_frame(), "{name}");
        assert_eq!(f.point_info().labels, base.point_info().labels, "{name}");
        assert_eq!(f.analog_info().labels, base.analog_info().labels, "{name}");
        assert_eq!(f.point_info().rate, base.point_info().rate, "{name}");
        assert_eq!(f.analog_info().rate, base.analog_info().rate, "{name}");
        assert_eq!(f.events(), base.events(), "{name}");
        let mut analog_a = vec![0.0; 64];
        let mut analog_b = vec![0.0; 64];
        for (fa, fb) in base.frames().zip(f.frames()) {
            for (pa, pb) in fa.points().iter().zip(fb.points()) {
                assert_eq!(pa.is_valid(), pb.is_valid(), "{name} frame {}", fa.number());
                assert_eq!(pa.cameras, pb.cameras, "{name} frame {}", fa.number());
                assert_eq!(pa.residual, pb.residual, "{name} frame {}", fa.number());
                if pa.is_valid() {
                    // int16 holds coordinates to the scale; float32 holds them exactly.
                    for (a, b) in [(pa.x, pb.x), (pa.y, pb.y), (pa.z, pb.z)] {
                        assert!(
                            (a - b).abs() <= scale / 2.0,
                            "{name} frame {}: {a} vs {b}",
                            fa.number()
                        );
                    }
                }
            }
            let n = fa.analog_into(&mut analog_a);
            assert_eq!(fb.analog_into(&mut analog_b), n);
            for (a, b) in analog_a[..n].iter().zip(&analog_b[..n]) {
                assert!(
                    (a - b).abs() <= 1e-9 * a.abs().max(1.0),
                    "{name} analog {a} vs {b}"
                );
            }
        }
    }
    // The float encodings carry identical float values, bit for bit.
    for (i, j) in [(1, 3), (1, 5)] {
        for (fa, fb) in files[i].frames().zip(files[j].frames()) {
            assert_eq!(fa.points(), fb.points(), "{} vs {}", NAMES[i], NAMES[j]);
        }
    }
    for (i, j) in [(0, 2), (0, 4)] {
        for (fa, fb) in files[i].frames().zip(files[j].frames()) {
            assert_eq!(fa.points(), fb.points(), "{} vs {}", NAMES[i], NAMES[j]);
        }
    }
}
