//! `c3d::forces` on every corpus file that has plates, against ezc3d 1.7.2's values in
//! `forces/<file>.json` (see the corpus README): force, moment, COP and free moment.
//!
//! Tolerances: |Δ| ≤ 1e-6 × max|F| + 1e-4 N for forces, 1e-6 × max|M| + 1e-4 N·unit for moments
//! and free moments, 0.01 mm for the COP. The COP and free moment are compared where the plate
//! is loaded (the reference's `loaded`). Where ezc3d is not the truth (the exceptions below, each
//! with its reason), the values are checked by physics instead: the moment equals
//! (COP − centre) × force plus the free moment, and the COP lies inside the plate's corners grown
//! by 10 mm while |F| ≥ 20 % of the plate's peak.

use std::path::Path;

use c3d::forces::{self, CopThreshold, ForceOptions, PlateForces};
use serde_json::Value;

use crate::util::{corpus_dir, corpus_files};

/// The Intel twin whose reference holds a MIPS file's values (ezc3d cannot read MIPS files).
fn reference_name(name: &str) -> &str {
    match name {
        "c3dorg-s01-Eb015si.c3d" => "c3dorg-s01-Eb015pi.c3d",
        "c3dorg-s01-Eb015sr.c3d" => "c3dorg-s01-Eb015pr.c3d",
        "c3dorg-s02-sgi_real.c3d" => "c3dorg-s02-pc_real.c3d",
        other => other,
    }
}

/// Files whose plate values ezc3d does not give right, and why: checked by physics only.
fn physics_only(name: &str) -> Option<&'static str> {
    Some(match name {
        "c3dorg-s17-128analogchannels.c3d" => {
            "ANALOG:FORMAT is UNSIGNED: ezc3d reads the samples signed and takes |OFFSET| of the \
             signed offsets, while our analog values agree with py-c3d's (tests/corpus.rs); read \
             that way, our plates equal ezc3d's (s17_read_as_ezc3d_reads_it_gives_ezc3ds_values)"
        }
        "c3dorg-s28-dynamic.C3D" => {
            "type 1, and no ANALOG:RATE: ezc3d 1.7.2 reads no analog samples from it (its header \
             analog size 0, rate 0), so its plate has no values, and the reference holds the \
             extraction's error on that empty array; we take the rate as point rate × samples \
             per frame, as our reader does for every file without ANALOG:RATE"
        }
        _ => return None,
    })
}

/// Files that have plates but no ezc3d values (the reference holds `{"error": …}`), and the
/// evidence: checked by physics only.
fn refused(reference: &Value) -> Option<String> {
    reference
        .get("error")
        .and_then(Value::as_str)
        .map(|e| format!("ezc3d refuses the file: {e}"))
}

/// POINT:UNITS in millimetres (1 when unknown: the corpus's odd `mete` is metres cut short).
fn mm_per_unit(units: &str) -> f64 {
    match units.trim().to_ascii_lowercase().as_str() {
        "m" | "mete" | "meter" | "meters" | "metre" | "metres" => 1000.0,
        "cm" => 10.0,
        _ => 1.0,
    }
}

/// A reference's `[x, y, z]`, `None` for `null`s.
fn v3(v: &Value) -> Option<[f64; 3]> {
    let a = v.as_array()?;
    let mut out = [0.0; 3];
    for (o, x) in out.iter_mut().zip(a) {
        *o = x.as_f64()?;
    }
    (a.len() == 3).then_some(out)
}

/// The largest component difference.
fn delta(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max)
}

/// What one plate's comparison found: the worst differences, and how many values passed
/// their tolerance out of how many.
#[derive(Default)]
struct Compared {
    force: f64,
    moment: f64,
    cop: f64,
    free: f64,
    checked: usize,
    failures: Vec<String>,
}

/// Compares one plate with its reference; `moments` false for type 1, whose moments ezc3d gives
/// with the opposite sign (−(r × F) − T, as measured on a type-1 file from another lab).
fn compare_plate(ours: &PlateForces, reference: &Value, unit_mm: f64, moments: bool) -> Compared {
    let mut c = Compared::default();
    let samples = reference["sample"].as_array().expect("samples");
    let peak_f = reference["peak_N"].as_f64().expect("peak_N");
    let max_of = |key: &str| {
        reference[key]
            .as_array()
            .expect(key)
            .iter()
            .filter_map(v3)
            .map(|v| v.iter().fold(0.0f64, |m, x| m.max(x.abs())))
            .fold(0.0, f64::max)
    };
    let (max_m, max_t) = (max_of("moment"), max_of("free_moment"));
    let tol_f = 1e-6 * peak_f + 1e-4;
    let tol_m = 1e-6 * max_m + 1e-4;
    let tol_t = 1e-6 * max_t.max(max_m) + 1e-4;
    let tol_cop = 0.01 / unit_mm;
    let n = ours.plate.number;
    for (k, s) in samples.iter().enumerate() {
        let i = s.as_u64().expect("sample index") as usize;
        let Some(&force) = ours.force.get(i) else {
            c.failures.push(format!("plate {n}: no sample {i}"));
            continue;
        };
        let mut check = |what: &str,
                         ours: Option<[f64; 3]>,
                         theirs: Option<[f64; 3]>,
                         tol: f64,
                         worst: &mut f64| {
            let (Some(a), Some(b)) = (ours, theirs) else {
                if theirs.is_some() {
                    c.failures
                        .push(format!("plate {n} sample {i}: no {what}, ezc3d {theirs:?}"));
                }
                return;
            };
            let d = delta(a, b);
            *worst = worst.max(d);
            c.checked += 1;
            if d.is_nan() || d > tol {
                c.failures.push(format!(
                    "plate {n} sample {i}: {what} {a:?} vs ezc3d {b:?} (Δ {d:.3e} > {tol:.3e})"
                ));
            }
        };
        let (mut wf, mut wm, mut wc, mut wt) = (c.force, c.moment, c.cop, c.free);
        check(
            "force",
            Some(force),
            v3(&reference["force"][k]),
            tol_f,
            &mut wf,
        );
        if moments {
            check(
                "moment",
                Some(ours.moment[i]),
                v3(&reference["moment"][k]),
                tol_m,
                &mut wm,
            );
        }
        if reference["loaded"][k].as_bool() == Some(true) {
            check(
                "COP",
                ours.cop[i],
                v3(&reference["cop"][k]),
                tol_cop,
                &mut wc,
            );
            check(
                "free moment",
                ours.free_moment[i],
                v3(&reference["free_moment"][k]),
                tol_t,
                &mut wt,
            );
        }
        (c.force, c.moment, c.cop, c.free) = (wf, wm, wc, wt);
    }
    c
}

/// The physics every plate must obey, at every sample: moment = (COP − centre) × force + free
/// moment where the COP is defined; the COP inside the corners grown by 10 mm while |F| is at
/// least 20 % of the plate's peak. Returns how many COPs were checked against the corners, and
/// the failures.
fn physics(ours: &PlateForces, unit_mm: f64) -> (usize, Vec<String>) {
    let p = &ours.plate;
    let mut failures = Vec::new();
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let peak = ours.force.iter().map(|&f| norm(f)).fold(0.0, f64::max);
    let max_m = ours.moment.iter().map(|&m| norm(m)).fold(0.0, f64::max);
    // The plate's own axes, to test the COP against the corners in its plane.
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let x = sub(p.corners[0], p.corners[1]);
    let x = x.map(|v| v / norm(x));
    let w = sub(p.corners[0], p.corners[3]);
    let w = sub(w, x.map(|v| v * dot(w, x)));
    let y = w.map(|v| v / norm(w));
    let local = |q: [f64; 3]| [dot(sub(q, p.centre), x), dot(sub(q, p.centre), y)];
    let corners: Vec<[f64; 2]> = p.corners.iter().map(|&q| local(q)).collect();
    let grow = 10.0 / unit_mm;
    let (lo, hi) = corners.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), c| {
            (
                [lo[0].min(c[0]), lo[1].min(c[1])],
                [hi[0].max(c[0]), hi[1].max(c[1])],
            )
        },
    );
    let mut inside_checked = 0;
    for i in 0..ours.force.len() {
        let (Some(cop), Some(free)) = (ours.cop[i], ours.free_moment[i]) else {
            continue;
        };
        let f = ours.force[i];
        let r = sub(cop, p.centre);
        let rxf = [
            r[1] * f[2] - r[2] * f[1],
            r[2] * f[0] - r[0] * f[2],
            r[0] * f[1] - r[1] * f[0],
        ];
        let back = [rxf[0] + free[0], rxf[1] + free[1], rxf[2] + free[2]];
        let d = delta(back, ours.moment[i]);
        if d > 1e-6 * max_m + 1e-4 && failures.len() < 5 {
            failures.push(format!(
                "plate {}: sample {i}: moment {:?} but (COP − centre) × F + T = {back:?}",
                p.number, ours.moment[i]
            ));
        }
        if norm(f) >= 0.2 * peak && peak > 0.0 {
            inside_checked += 1;
            let [u, v] = local(cop);
            let out = u < lo[0] - grow || u > hi[0] + grow || v < lo[1] - grow || v > hi[1] + grow;
            if out && failures.len() < 5 {
                failures.push(format!(
                    "plate {}: sample {i}: COP {cop:?} outside the corners grown by 10 mm",
                    p.number
                ));
            }
        }
    }
    (inside_checked, failures)
}

#[test]
fn forces_equal_ezc3ds_on_every_corpus_file_with_plates() {
    crate::util::require_corpus!();
    let mut failures = Vec::new();
    let mut files_checked = 0;
    let mut summary = Vec::new();
    for path in corpus_files() {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let json = corpus_dir()
            .join("forces")
            .join(format!("{}.json", reference_name(&name)));
        let Ok(text) = std::fs::read_to_string(&json) else {
            continue;
        };
        let reference: Value = serde_json::from_str(&text).expect("forces JSON parses");
        files_checked += 1;
        let line = check_file(&path, &name, &reference, &mut failures);
        summary.push(line);
    }
    println!("{}", summary.join("\n"));
    assert!(
        files_checked >= 49,
        "{files_checked} files with forces references"
    );
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Checks one file against its reference, or by physics where ezc3d is not the truth; returns
/// the summary line.
fn check_file(path: &Path, name: &str, reference: &Value, failures: &mut Vec<String>) -> String {
    let data = std::fs::read(path).expect("corpus file");
    let file = c3d::C3dFile::parse(&data).expect("corpus file parses");
    let unit_mm = mm_per_unit(&file.point_info().units);
    let ours = match forces::compute(&file, &all_samples()) {
        Ok(f) => f,
        Err(e) => {
            failures.push(format!("{name}: {e}"));
            return format!("{name}: ERROR {e}");
        }
    };
    let mut line = format!("{name}: {} plates", ours.plates.len());
    if ours.plates.is_empty() {
        line.push_str(" (FORCE_PLATFORM:USED is 0 or missing)");
    }
    let why = physics_only(name)
        .map(str::to_string)
        .or_else(|| refused(reference));
    if let Some(why) = &why {
        let mut inside = 0;
        for p in &ours.plates {
            let (checked, bad) = physics(p, unit_mm);
            inside += checked;
            failures.extend(bad.into_iter().map(|f| format!("{name}: {f}")));
        }
        line.push_str(&format!(
            ", physics only: identity and {inside} loaded COPs inside the corners ({why})"
        ));
    }
    if reference.get("plates").is_none() {
        return line;
    }
    let mut found = Vec::new();
    let deltas = compare_file(&ours, reference, unit_mm, &mut found);
    if why.is_none() {
        for p in ours.plates.iter().filter(|p| p.plate.plate_type == 1) {
            let (_, bad) = physics(p, unit_mm);
            failures.extend(bad.into_iter().map(|f| format!("{name}: {f}")));
        }
        failures.extend(found.into_iter().map(|f| format!("{name}: {f}")));
        line.push_str(&format!(", vs ezc3d {deltas}"));
    } else {
        line.push_str(&format!("; vs ezc3d, not asserted: {deltas}"));
    }
    line
}

/// Every sample's COP where |F| > 0: the comparison looks at the reference's loaded samples.
fn all_samples() -> ForceOptions {
    ForceOptions {
        cop_threshold: CopThreshold::Newtons(0.0),
        ..ForceOptions::default()
    }
}

/// Compares every plate of a reference; returns the worst differences as text.
fn compare_file(
    ours: &forces::Forces,
    reference: &Value,
    unit_mm: f64,
    failures: &mut Vec<String>,
) -> String {
    let (mut df, mut dm, mut dc, mut dt, mut n) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0);
    for r in reference["plates"].as_array().expect("plates") {
        let number = r["number"].as_u64().expect("number") as usize;
        let Some(p) = ours.plates.iter().find(|p| p.plate.number == number) else {
            failures.push(format!("plate {number} not computed ({:?})", ours.warnings));
            continue;
        };
        let c = compare_plate(p, r, unit_mm, p.plate.plate_type != 1);
        (df, dm, dc, dt) = (
            df.max(c.force),
            dm.max(c.moment),
            dc.max(c.cop),
            dt.max(c.free),
        );
        n += c.checked;
        failures.extend(c.failures.into_iter().take(5));
    }
    format!(
        "{n} values: max ΔF {df:.1e} N, ΔM {dm:.1e}, ΔCOP {:.1e} mm, ΔT {dt:.1e}",
        dc * unit_mm
    )
}

#[test]
fn s17_read_as_ezc3d_reads_it_gives_ezc3ds_values() {
    // The evidence for s17's exception: with ANALOG:FORMAT SIGNED and |OFFSET| (what ezc3d
    // reads, ignoring UNSIGNED), our plates equal ezc3d's; as the file says, they do not.
    crate::util::require_corpus!();
    let name = "c3dorg-s17-128analogchannels.c3d";
    let data = std::fs::read(corpus_dir().join(name)).expect("s17");
    let file = c3d::C3dFile::parse(&data).expect("parses");
    assert!(file.analog_info().unsigned);
    let offsets = file
        .parameters()
        .get("ANALOG", "OFFSET")
        .and_then(|p| p.i16s())
        .expect("OFFSET");
    // As floats, since |−32768| is no int16 (the reader takes a float OFFSET, with a warning).
    let absolute: Vec<f32> = offsets.iter().map(|&o| f32::from(o).abs()).collect();
    let mut edit = c3d::Editor::new(&file);
    edit.set_parameter("ANALOG", "FORMAT", c3d::model::Value::string("SIGNED"))
        .expect("FORMAT");
    edit.set_parameter("ANALOG", "OFFSET", c3d::model::Value::floats(absolute))
        .expect("OFFSET");
    let as_ezc3d = edit.to_vec().expect("writes");
    let as_ezc3d = c3d::C3dFile::parse(&as_ezc3d).expect("parses");
    let text = std::fs::read_to_string(corpus_dir().join("forces").join(format!("{name}.json")));
    let reference: Value = serde_json::from_str(&text.expect("reference")).expect("JSON");
    let unit_mm = mm_per_unit(&file.point_info().units);
    let mut found = Vec::new();
    let ezc3d_like = forces::compute(&as_ezc3d, &all_samples()).expect("computes");
    let summary = compare_file(&ezc3d_like, &reference, unit_mm, &mut found);
    println!("{name} read as ezc3d reads it: {summary}");
    assert_eq!(ezc3d_like.plates.len(), 14);
    assert!(found.is_empty(), "{}", found.join("\n"));
    let mut differ = Vec::new();
    let ours = forces::compute(&file, &all_samples()).expect("computes");
    compare_file(&ours, &reference, unit_mm, &mut differ);
    assert!(
        !differ.is_empty(),
        "read as the file says, s17 differs from ezc3d's values"
    );
}

#[test]
fn s10_type_2_and_type_4_describe_the_same_plate() {
    crate::util::require_corpus!();
    let fz = |name: &str| {
        let data = std::fs::read(corpus_dir().join(name)).expect("s10");
        let file = c3d::C3dFile::parse(&data).expect("parses");
        let out = forces::compute(&file, &ForceOptions::default()).expect("computes");
        assert_eq!(out.plates.len(), 1);
        (
            out.plates[0].plate.plate_type,
            out.plates[0].force.iter().map(|f| f[2]).collect::<Vec<_>>(),
        )
    };
    let (t2, fz2) = fz("c3dorg-s10-TYPE-2.C3D");
    let (t4, fz4) = fz("c3dorg-s10-TYPE-4.C3D");
    assert_eq!((t2, t4, fz2.len()), (2, 4, fz4.len()));
    let peak = fz2.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = fz2
        .iter()
        .zip(&fz4)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "s10: max |Fz2 − Fz4| = {worst:.2} N = {:.2} % of max |Fz2| {peak:.1} N",
        100.0 * worst / peak
    );
    assert!(peak > 300.0, "{peak}");
    assert!(
        worst <= 0.02 * peak,
        "max |Fz2 − Fz4| {worst} N over 2 % of {peak} N"
    );
}
