//! `c3d::forces` on files built here: a known load (force, COP and free moment in the lab) is
//! turned into a plate's channels by hand, written, read back and computed; the threshold, the
//! frame window, the baseline and bad plates are each checked on such files.

use c3d::forces::{self, CopThreshold, ForceError, ForceOptions};
use c3d::model::Value;
use c3d::{C3d, C3dFile, WarningCode, WriteOptions};

/// Frames in the test files (numbered from 1), analog samples per frame.
const FRAMES: usize = 40;
const SPF: usize = 5;
/// Each plate's surface: 464 × 508 mm, corners in the C3D User Guide's order for a plate
/// whose frame is the lab's turned over (x along lab x, y along −y, z down), as Vicon writes
/// them; plate 2 lies 600 mm along x.
fn corners(plate: usize) -> [[f32; 3]; 4] {
    let x0 = 600.0 * plate as f32;
    [
        [x0 + 464.0, 0.0, 0.0],
        [x0, 0.0, 0.0],
        [x0, 508.0, 0.0],
        [x0 + 464.0, 508.0, 0.0],
    ]
}

/// The lab-frame load on plate `plate` at sample `i`: force, COP and free moment about the
/// vertical. Loaded from sample 50 to 149 (a half sine of 800 N, with a COP walking along x),
/// plate 2 with half the load.
fn load(plate: usize, i: usize) -> ([f64; 3], [f64; 3], f64) {
    let centre = [600.0 * plate as f64 + 232.0, 254.0, 0.0];
    let s = if (50..150).contains(&i) {
        (std::f64::consts::PI * (i - 50) as f64 / 100.0).sin()
    } else {
        0.0
    };
    let weight = 800.0 / (1.0 + plate as f64);
    let force = [30.0 * s, -12.0 * s, weight * s];
    let cop = [
        centre[0] - 150.0 + 3.0 * (i as f64 - 50.0),
        centre[1] + 20.0,
        0.0,
    ];
    (force, cop, 2000.0 * s)
}

/// The six type-2 channels that `load` gives, with ORIGIN (0, 0, 40): the plate-frame force
/// and the moment about the sensor, 40 mm below the surface.
fn channels(plate: usize, i: usize) -> [f64; 6] {
    let (f, p, t) = load(plate, i);
    let centre = [600.0 * plate as f64 + 232.0, 254.0, 0.0];
    // Lab → plate frame: (x, y, z) → (x, −y, −z).
    let f = [f[0], -f[1], -f[2]];
    let r = [p[0] - centre[0], -(p[1] - centre[1]), 0.0];
    let m = [
        r[1] * f[2] - r[2] * f[1],
        r[2] * f[0] - r[0] * f[2],
        r[0] * f[1] - r[1] * f[0] - t,
    ];
    // About the sensor: m_sensor = m_surface − f × o, with o = (0, 0, −40) (ORIGIN's z below
    // the surface): f × o = (−40 fy, 40 fx, 0).
    [
        f[0],
        f[1],
        f[2],
        m[0] + 40.0 * f[1],
        m[1] - 40.0 * f[0],
        m[2],
    ]
}

/// A file of two type-2 plates on channels 1–6 and 7–12, the channels stored with scale 0.25,
/// offset 7 and gen-scale 2 (so reading must apply all three), with `extra` added to every
/// channel value (a baseline drift) and FORCE_PLATFORM:ZERO `zero`.
fn two_plates(extra: f64, zero: Option<[i16; 2]>) -> C3d {
    let mut m = C3d::new(100.0);
    m.frame_count = FRAMES;
    m.analog_labels = (1..=12).map(|c| format!("CH{c}")).collect();
    m.analog_descriptions = vec![String::new(); 12];
    m.analog_samples_per_frame = SPF;
    m.analog_scales = vec![0.25; 12];
    m.analog_offsets = vec![7; 12];
    m.analog_gen_scale = 2.0;
    for i in 0..FRAMES * SPF {
        for plate in 0..2 {
            for v in channels(plate, i) {
                m.analog_data.push(((v + extra) / 0.5 + 7.0) as f32);
            }
        }
    }
    m.set_parameter("POINT", "UNITS", Value::string("mm"));
    let set = |m: &mut C3d, name: &str, v: Value| m.set_parameter("FORCE_PLATFORM", name, v);
    set(&mut m, "USED", Value::int16(2));
    set(&mut m, "TYPE", Value::int16s(vec![2, 2]));
    set(
        &mut m,
        "CHANNEL",
        Value::Int16 {
            dims: vec![6, 2],
            data: (1..=12).collect(),
        },
    );
    let c: Vec<f32> = (0..2)
        .flat_map(|p| corners(p).into_iter().flatten())
        .collect();
    set(
        &mut m,
        "CORNERS",
        Value::Float {
            dims: vec![3, 4, 2],
            data: c,
        },
    );
    set(
        &mut m,
        "ORIGIN",
        Value::Float {
            dims: vec![3, 2],
            data: vec![0.0, 0.0, 40.0, 0.0, 0.0, 40.0],
        },
    );
    if let Some(zero) = zero {
        set(&mut m, "ZERO", Value::int16s(zero.to_vec()));
    }
    m
}

/// The model's bytes.
fn bytes(m: &C3d) -> Vec<u8> {
    c3d::write::to_vec(m, &WriteOptions::default()).expect("writes")
}

/// Whether two vectors agree to `tol`.
fn near(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    (0..3).all(|k| (a[k] - b[k]).abs() <= tol)
}

#[test]
fn a_known_load_comes_back_in_the_lab_frame() {
    let data = bytes(&two_plates(0.0, Some([1, 10])));
    let file = C3dFile::parse(&data).expect("parses");
    let plates = file.force_plates();
    assert_eq!(plates.len(), 2);
    assert_eq!(plates[1].centre, [832.0, 254.0, 0.0]);
    assert_eq!(plates[1].size, [464.0, 508.0]);
    assert_eq!(plates[0].origin, [0.0, 0.0, 40.0], "ORIGIN as stored");
    assert_eq!(
        (plates[0].channels.as_slice(), plates[0].error.as_deref()),
        (&[1, 2, 3, 4, 5, 6][..], None)
    );
    let options = ForceOptions {
        cop_threshold: CopThreshold::Newtons(1.0),
        ..ForceOptions::default()
    };
    let out = forces::compute(&file, &options).expect("computes");
    assert_eq!(
        (out.rate, out.samples_per_frame, out.first_frame),
        (500.0, SPF, 1)
    );
    assert_eq!(out.units, "mm");
    assert!(out.warnings.is_empty(), "{:?}", out.warnings);
    for (k, p) in out.plates.iter().enumerate() {
        assert_eq!(p.force.len(), FRAMES * SPF);
        for i in 0..FRAMES * SPF {
            let (f, cop, t) = load(k, i);
            assert!(
                near(p.force[i], f, 1e-3),
                "plate {k} sample {i}: {:?} vs {f:?}",
                p.force[i]
            );
            let c = p.plate.centre;
            let r = [cop[0] - c[0], cop[1] - c[1], cop[2] - c[2]];
            let m = [
                r[1] * f[2] - r[2] * f[1],
                r[2] * f[0] - r[0] * f[2],
                r[0] * f[1] - r[1] * f[0] + t,
            ];
            assert!(
                near(p.moment[i], m, 1e-1),
                "plate {k} sample {i}: {:?} vs {m:?}",
                p.moment[i]
            );
            if f[2] > 1.0 {
                assert!(
                    near(p.cop[i].expect("loaded"), cop, 1e-3),
                    "{:?} vs {cop:?}",
                    p.cop[i]
                );
                assert!(near(p.free_moment[i].expect("loaded"), [0.0, 0.0, t], 1e-1));
            } else if f[2] == 0.0 {
                assert_eq!((p.cop[i], p.free_moment[i]), (None, None), "unloaded");
            }
        }
    }
}

#[test]
fn the_threshold_is_of_the_whole_file_so_a_window_gives_the_same_rows() {
    let data = bytes(&two_plates(0.0, None));
    let file = C3dFile::parse(&data).expect("parses");
    let all = forces::compute(&file, &ForceOptions::default()).expect("computes");
    // 5 % of plate 1's 800 N peak is 40 N: sin > 0.05 from sample 52 to 147.
    let defined: Vec<usize> = (0..FRAMES * SPF)
        .filter(|&i| all.plates[0].cop[i].is_some())
        .collect();
    assert_eq!(
        (defined[0], *defined.last().unwrap(), defined.len()),
        (52, 148, 97)
    );
    for frames in [12..=20, 1..=1, 30..=40] {
        let options = ForceOptions {
            frames: Some(frames.clone()),
            ..ForceOptions::default()
        };
        let part = forces::compute(&file, &options).expect("computes");
        assert_eq!(part.first_frame, *frames.start());
        let start = (*frames.start() as usize - 1) * SPF;
        for (p, whole) in part.plates.iter().zip(&all.plates) {
            let n = p.force.len();
            assert_eq!(n, (frames.end() - frames.start() + 1) as usize * SPF);
            assert_eq!(p.force, whole.force[start..start + n]);
            assert_eq!(p.moment, whole.moment[start..start + n]);
            assert_eq!(p.cop, whole.cop[start..start + n], "{frames:?}");
            assert_eq!(p.free_moment, whole.free_moment[start..start + n]);
        }
    }
    // In newtons: 400 N cuts plate 1 where sin < 0.5, plate 2 (peak 401 N) all but at its peak.
    let options = ForceOptions {
        cop_threshold: "400".parse().unwrap(),
        ..ForceOptions::default()
    };
    let high = forces::compute(&file, &options).expect("computes");
    let count = |k: usize| high.plates[k].cop.iter().filter(|c| c.is_some()).count();
    assert_eq!(count(0), 67);
    assert!((1..10).contains(&count(1)), "{}", count(1));
    #[allow(clippy::reversed_empty_ranges)]
    for frames in [0..=3, 39..=41, 5..=4] {
        let options = ForceOptions {
            frames: Some(frames),
            ..ForceOptions::default()
        };
        let e = forces::compute(&file, &options).unwrap_err();
        assert!(matches!(e, ForceError::Frames { .. }), "{e}");
        assert!(
            e.to_string().contains("not within the file's frames 1..40"),
            "{e}"
        );
    }
}

#[test]
fn the_baseline_is_the_mean_over_zero_or_the_first_ten_frames() {
    let drift = 5.0;
    let data = bytes(&two_plates(drift, Some([2, 8])));
    let file = C3dFile::parse(&data).expect("parses");
    let raw = forces::compute(&file, &ForceOptions::default()).expect("computes");
    assert!(
        near(raw.plates[0].force[0], [drift, -drift, -drift], 1e-4),
        "{:?}",
        raw.plates[0].force[0]
    );
    let options = ForceOptions {
        baseline: true,
        ..ForceOptions::default()
    };
    let zeroed = forces::compute(&file, &options).expect("computes");
    assert!(zeroed.warnings.is_empty(), "{:?}", zeroed.warnings);
    for i in 0..FRAMES * SPF {
        let (f, _, _) = load(0, i);
        assert!(near(zeroed.plates[0].force[i], f, 1e-3), "sample {i}");
    }
    // ZERO missing, [0, 0] or outside frames 1..40: the first 10 frames, with a warning that says why.
    for (zero, why) in [
        (None, "missing"),
        (Some([0, 0]), "[0, 0]"),
        (Some([35, 45]), "not within"),
        (Some([1, 0]), "not a frame range"),
    ] {
        let data = bytes(&two_plates(drift, zero));
        let file = C3dFile::parse(&data).expect("parses");
        let out = forces::compute(&file, &options).expect("computes");
        assert_eq!(out.warnings.len(), 1, "{:?}", out.warnings);
        let w = &out.warnings[0];
        assert_eq!(w.code, WarningCode::ForcePlate);
        assert!(
            w.message.contains(why) && w.message.contains("first 10 frames"),
            "{w}"
        );
        assert!(near(out.plates[1].force[7], [0.0; 3], 1e-3));
        // Without --baseline, ZERO is not looked at.
        assert!(forces::compute(&file, &ForceOptions::default())
            .unwrap()
            .warnings
            .is_empty());
    }
}

#[test]
fn a_bad_plate_is_a_warning_and_the_others_are_computed() {
    let mut m = two_plates(0.0, None);
    let mut channel: Vec<i16> = (1..=12).collect();
    channel[9] = 13;
    m.set_parameter(
        "FORCE_PLATFORM",
        "CHANNEL",
        Value::Int16 {
            dims: vec![6, 2],
            data: channel,
        },
    );
    let data = bytes(&m);
    let file = C3dFile::parse(&data).expect("parses");
    let plates = file.force_plates();
    let error = plates[1].error.as_deref().expect("plate 2 is bad");
    assert!(
        error.contains("FORCE_PLATFORM:CHANNEL 13") && error.contains("ANALOG:USED"),
        "{error}"
    );
    let out = forces::compute(&file, &ForceOptions::default()).expect("plate 1 is good");
    assert_eq!(
        out.plates
            .iter()
            .map(|p| p.plate.number)
            .collect::<Vec<_>>(),
        [1]
    );
    assert_eq!(out.warnings.len(), 1);
    assert_eq!(out.warnings[0].code, WarningCode::ForcePlate);
    assert!(
        out.warnings[0]
            .message
            .starts_with("force plate 2: FORCE_PLATFORM:CHANNEL"),
        "{}",
        out.warnings[0]
    );
    let channel = file
        .parameters()
        .get("FORCE_PLATFORM", "CHANNEL")
        .expect("CHANNEL");
    assert_eq!(
        out.warnings[0].offset,
        Some(channel.data_offset as u64),
        "points at CHANNEL"
    );
    let only = |plates: Vec<usize>| {
        forces::compute(
            &file,
            &ForceOptions {
                plates: Some(plates),
                ..ForceOptions::default()
            },
        )
    };
    assert_eq!(only(vec![1, 1]).unwrap().plates.len(), 1);
    let e = only(vec![2]).unwrap_err();
    assert!(matches!(e, ForceError::BadPlate { number: 2, .. }), "{e}");
    let e = only(vec![1, 3]).unwrap_err();
    assert_eq!(e.to_string(), "there is no force plate 3: the file has 2");
    assert!(matches!(
        only(vec![0]),
        Err(ForceError::NoSuchPlate { number: 0, .. })
    ));
    // Both bad: an error naming both.
    m.set_parameter("FORCE_PLATFORM", "TYPE", Value::int16s(vec![5, 2]));
    let data = bytes(&m);
    let file = C3dFile::parse(&data).expect("parses");
    let e = forces::compute(&file, &ForceOptions::default()).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("plate 1: FORCE_PLATFORM:TYPE 5") && text.contains("plate 2:"),
        "{text}"
    );
    assert!(!text.contains('\n'));
}

#[test]
fn a_file_without_plates_gives_none_and_a_warning() {
    let mut m = two_plates(0.0, None);
    m.remove_parameter("FORCE_PLATFORM", "USED");
    let data = bytes(&m);
    let file = C3dFile::parse(&data).expect("parses");
    assert!(file.force_plates().is_empty());
    let out = forces::compute(&file, &ForceOptions::default()).expect("no plates is no error");
    assert!(out.plates.is_empty());
    assert_eq!(out.warnings.len(), 1);
    let asked = ForceOptions {
        plates: Some(vec![1]),
        ..ForceOptions::default()
    };
    assert!(matches!(
        forces::compute(&file, &asked),
        Err(ForceError::NoSuchPlate {
            number: 1,
            count: 0
        })
    ));
}

#[test]
fn type_4_through_its_matrix_equals_type_2_of_the_matrix_times_the_channels() {
    // A diagonal calibration that doubles the forces and halves the moments, on channels that
    // hold half the forces and twice the moments: the same plate as type 2.
    let mut m = two_plates(0.0, None);
    for (k, v) in m.analog_data.iter_mut().enumerate() {
        let c = k % 12;
        let value = (f64::from(*v) - 7.0) * 0.5;
        let scaled = if c % 6 < 3 { value / 2.0 } else { value * 2.0 };
        *v = (scaled / 0.5 + 7.0) as f32;
    }
    let mut cal = vec![0.0f32; 72];
    for p in 0..2 {
        for k in 0..6 {
            cal[p * 36 + k * 6 + k] = if k < 3 { 2.0 } else { 0.5 };
        }
    }
    m.set_parameter("FORCE_PLATFORM", "TYPE", Value::int16s(vec![4, 4]));
    m.set_parameter(
        "FORCE_PLATFORM",
        "CAL_MATRIX",
        Value::Float {
            dims: vec![6, 6, 2],
            data: cal,
        },
    );
    let four = bytes(&m);
    let four = C3dFile::parse(&four).expect("parses");
    assert!(four.force_plates()[0].cal_matrix.is_some());
    let two = bytes(&two_plates(0.0, None));
    let two = C3dFile::parse(&two).expect("parses");
    let (a, b) = (
        forces::compute(&four, &ForceOptions::default()).expect("type 4"),
        forces::compute(&two, &ForceOptions::default()).expect("type 2"),
    );
    for (p, q) in a.plates.iter().zip(&b.plates) {
        for i in 0..FRAMES * SPF {
            assert!(
                near(p.force[i], q.force[i], 1e-3) && near(p.moment[i], q.moment[i], 1e-1),
                "{i}"
            );
        }
    }
    // A matrix of the wrong size is the plate's error.
    m.set_parameter(
        "FORCE_PLATFORM",
        "CAL_MATRIX",
        Value::Float {
            dims: vec![6, 5, 2],
            data: vec![1.0; 60],
        },
    );
    let data = bytes(&m);
    let file = C3dFile::parse(&data).expect("parses");
    let error = file.force_plates()[0].error.clone().expect("bad matrix");
    assert!(error.contains("CAL_MATRIX is 6×5"), "{error}");
}

#[test]
fn cop_thresholds_parse_and_print_as_typed() {
    for (text, value) in [
        ("20", CopThreshold::Newtons(20.0)),
        ("5%", CopThreshold::Fraction(0.05)),
        ("0", CopThreshold::Newtons(0.0)),
        ("12.5%", CopThreshold::Fraction(0.125)),
    ] {
        assert_eq!(text.parse::<CopThreshold>(), Ok(value));
        assert_eq!(value.to_string(), text);
    }
    for bad in ["", "%", "-1", "101%", "nan", "5 N", "inf"] {
        assert!(bad.parse::<CopThreshold>().is_err(), "{bad}");
    }
    assert_eq!(CopThreshold::default(), CopThreshold::Fraction(0.05));
    assert_eq!(CopThreshold::Fraction(0.05).newtons(800.0), 40.0);
}

#[test]
fn hundreds_of_plates_on_one_channel_are_refused_before_any_allocation() {
    // 255 type-2 plates all reading channel 1 of a 640 kB file: their values would need
    // 4.6 GB, past forces::MAX_OUTPUT_BYTES.
    let (plates, frames) = (255usize, 16_000usize);
    let mut m = C3d::new(100.0);
    m.frame_count = frames;
    m.analog_labels = vec!["A".into()];
    m.analog_descriptions = vec![String::new()];
    m.analog_samples_per_frame = 10;
    m.analog_scales = vec![1.0];
    m.analog_offsets = vec![0];
    m.analog_data = vec![1.0; frames * 10];
    let corners: Vec<f32> = (0..plates)
        .flat_map(|_| corners(0).into_iter().flatten())
        .collect();
    m.set_parameter("FORCE_PLATFORM", "USED", Value::int16(plates as i16));
    m.set_parameter("FORCE_PLATFORM", "TYPE", Value::int16s(vec![2; plates]));
    m.set_parameter(
        "FORCE_PLATFORM",
        "CHANNEL",
        Value::Int16 {
            dims: vec![6, plates as u8],
            data: vec![1; 6 * plates],
        },
    );
    m.set_parameter(
        "FORCE_PLATFORM",
        "CORNERS",
        Value::Float {
            dims: vec![3, 4, plates as u8],
            data: corners,
        },
    );
    m.set_parameter(
        "FORCE_PLATFORM",
        "ORIGIN",
        Value::Float {
            dims: vec![3, plates as u8],
            data: vec![0.0; 3 * plates],
        },
    );
    let data = bytes(&m);
    let file = C3dFile::parse(&data).expect("parses");
    assert_eq!(file.force_plates().len(), plates);
    let e = forces::compute(&file, &ForceOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            ForceError::TooLarge {
                plates: 255,
                samples: 160_000,
                ..
            }
        ),
        "{e}"
    );
    // A window, or fewer plates, fits.
    let few = ForceOptions {
        frames: Some(1..=100),
        ..ForceOptions::default()
    };
    assert_eq!(
        forces::compute(&file, &few).expect("fits").plates.len(),
        plates
    );
}

#[test]
fn type_1_keeps_the_identity_with_its_own_cop_and_free_moment() {
    // Fx Fy Fz Px Py Tz in the plate frame (z down): 600 N at (80, −40) mm from the centre,
    // Tz 1500 N·mm.
    let mut m = two_plates(0.0, None);
    let per_sample = [10.0, 20.0, -600.0, 80.0, -40.0, 1500.0];
    for (k, v) in m.analog_data.iter_mut().enumerate() {
        *v = (per_sample[k % 12 % 6] / 0.5 + 7.0) as f32;
    }
    m.set_parameter("FORCE_PLATFORM", "TYPE", Value::int16s(vec![1, 1]));
    let data = bytes(&m);
    let file = C3dFile::parse(&data).expect("parses");
    let out = forces::compute(&file, &ForceOptions::default()).expect("computes");
    let p = &out.plates[0];
    assert!(
        near(p.force[3], [10.0, -20.0, 600.0], 1e-3),
        "{:?}",
        p.force[3]
    );
    // The COP in the lab: x along x, y along −y from the centre (232, 254, 0).
    assert!(
        near(p.cop[3].expect("loaded"), [312.0, 294.0, 0.0], 1e-3),
        "{:?}",
        p.cop[3]
    );
    assert!(near(
        p.free_moment[3].expect("loaded"),
        [0.0, 0.0, -1500.0],
        1e-2
    ));
    let (f, r) = (p.force[3], [80.0, 40.0, 0.0]);
    let m = [
        r[1] * f[2] - r[2] * f[1],
        r[2] * f[0] - r[0] * f[2],
        r[0] * f[1] - r[1] * f[0] - 1500.0,
    ];
    assert!(near(p.moment[3], m, 1e-1), "{:?} vs {m:?}", p.moment[3]);
}
