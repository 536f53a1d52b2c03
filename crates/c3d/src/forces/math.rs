//! The per-sample arithmetic of the four plate types, in the plate's own frame and then in the
//! lab's: pure functions of the channel values, so each is tested on its own.
//!
//! The convention is ezc3d 1.7.2's, which equals OpenSim's standards for its walking trials:
//! the plate frame has x along corner 1 − corner 2, z = x × (corner 1 − corner 4), y = z × x;
//! ORIGIN's z is taken below the surface (a positive stored z is negated, all three values);
//! the moment is about the surface centre; the COP is on the surface; the free moment is the
//! moment left at the COP, along the plate's normal.

/// A 3-vector.
pub type V3 = [f64; 3];

/// `a × b`.
pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a − b`.
pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `a + b`.
pub fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// The length of `a`.
pub fn norm(a: V3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// `a / |a|`, `None` when `a` has no finite direction.
fn unit(a: V3) -> Option<V3> {
    let n = norm(a);
    (n.is_finite() && n > 0.0).then(|| [a[0] / n, a[1] / n, a[2] / n])
}

/// The plate frame: its axes in the lab frame (the columns of the rotation from plate to lab).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlateFrame {
    /// x, y, z: unit vectors in the lab frame, right-handed.
    axes: [V3; 3],
}

impl PlateFrame {
    /// The frame of a plate with these corners; `None` when they do not span a plane.
    pub fn new(corners: &[[f64; 3]; 4]) -> Option<PlateFrame> {
        let x = sub(corners[0], corners[1]);
        let z = cross(x, sub(corners[0], corners[3]));
        let y = cross(z, x);
        Some(PlateFrame {
            axes: [unit(x)?, unit(y)?, unit(z)?],
        })
    }

    /// A plate-frame vector in the lab frame.
    pub fn to_lab(self, v: V3) -> V3 {
        let [x, y, z] = self.axes;
        [
            x[0] * v[0] + y[0] * v[1] + z[0] * v[2],
            x[1] * v[0] + y[1] * v[1] + z[1] * v[2],
            x[2] * v[0] + y[2] * v[1] + z[2] * v[2],
        ]
    }
}

/// One sample of one plate, in the plate frame: the force, the moment about the surface
/// centre, and the COP relative to that centre (on the surface, z = 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Local {
    /// Force.
    pub force: V3,
    /// Moment about the surface centre.
    pub moment: V3,
    /// COP relative to the surface centre.
    pub cop: V3,
    /// Free moment: the moment left at the COP (along z).
    pub free: V3,
}

/// ORIGIN as computing uses it: a positive z (the surface above the sensor, in the plate's
/// z-down frame) is negated with the whole vector, as ezc3d does for types 1–4.
pub fn sensor_origin(origin: V3) -> V3 {
    if origin[2] > 0.0 {
        [-origin[0], -origin[1], -origin[2]]
    } else {
        origin
    }
}

/// The COP and free moment of a force and a moment about the surface centre: the point of the
/// surface where the moment left is along the normal.
fn on_surface(force: V3, moment: V3) -> Local {
    let cop = [-moment[1] / force[2], moment[0] / force[2], 0.0];
    let free = sub(moment, cross(cop, force));
    Local {
        force,
        moment,
        cop,
        free,
    }
}

/// Types 2 and 4: Fx Fy Fz Mx My Mz about the sensor (type 4 through its calibration matrix
/// first), the moment moved to the surface centre by ORIGIN.
pub fn six_channel(ch: &[f64; 6], cal: Option<&[[f64; 6]; 6]>, origin: V3) -> Local {
    let force = six_channel_force(ch, cal);
    let moment = match cal {
        Some(m) => [dot6(&m[3], ch), dot6(&m[4], ch), dot6(&m[5], ch)],
        None => [ch[3], ch[4], ch[5]],
    };
    let moment = add(moment, cross(force, origin));
    on_surface(force, moment)
}

/// The plate-frame force alone of types 2 and 4 (what the threshold's peak needs outside a
/// window of frames), computed as [`six_channel`] computes it.
pub fn six_channel_force(ch: &[f64; 6], cal: Option<&[[f64; 6]; 6]>) -> V3 {
    match cal {
        Some(m) => [dot6(&m[0], ch), dot6(&m[1], ch), dot6(&m[2], ch)],
        None => [ch[0], ch[1], ch[2]],
    }
}

/// A calibration matrix's row times the channels.
fn dot6(row: &[f64; 6], ch: &[f64; 6]) -> f64 {
    row.iter().zip(ch).map(|(a, b)| a * b).sum()
}

/// The plate-frame force alone of type 3, computed as [`kistler`] computes it.
pub fn kistler_force(ch: &[f64; 8]) -> V3 {
    [ch[0] + ch[1], ch[2] + ch[3], ch[4] + ch[5] + ch[6] + ch[7]]
}

/// Type 3 (Kistler): fx12 fx34 fy14 fy23 fz1 fz2 fz3 fz4, with ORIGIN's a and b the sensors'
/// offsets, and the moment moved to the surface by ORIGIN's z. With FORCE_PLATFORM:FPCOPPOLY's
/// 12 coefficients for the plate, the COP is corrected as Kistler documents (and ezc3d does),
/// the free moment then being what the moment leaves at the corrected COP.
pub fn kistler(ch: &[f64; 8], origin: V3, poly: Option<&[f64; 12]>) -> Local {
    let [a, b, dz] = origin;
    let force = kistler_force(ch);
    let moment = [
        b * (ch[4] + ch[5] - ch[6] - ch[7]),
        a * (ch[5] + ch[6] - ch[4] - ch[7]),
        b * (ch[1] - ch[0]) + a * (ch[2] - ch[3]),
    ];
    let moment = add(moment, cross(force, [0.0, 0.0, dz]));
    let mut local = on_surface(force, moment);
    if let Some(p) = poly {
        let [x, y, _] = local.cop;
        let (x2, y2) = (x * x, y * y);
        let dx =
            (p[0] * y2 * y2 + p[1] * y2 + p[2]) * x2 * x + (p[3] * y2 * y2 + p[4] * y2 + p[5]) * x;
        let dy = (p[6] * x2 * x2 + p[7] * x2 + p[8]) * y2 * y
            + (p[9] * x2 * x2 + p[10] * x2 + p[11]) * y;
        local.cop = [x - dx, y - dy, 0.0];
        local.free = sub(moment, cross(local.cop, force));
    }
    local
}

/// Type 1: Fx Fy Fz, the COP (Px, Py) relative to the surface centre, and Tz; the moment is
/// what the identity moment = COP × force + free moment gives.
pub fn type1(ch: &[f64; 6]) -> Local {
    let force = [ch[0], ch[1], ch[2]];
    let cop = [ch[3], ch[4], 0.0];
    let free = [0.0, 0.0, ch[5]];
    Local {
        force,
        moment: add(cross(cop, force), free),
        cop,
        free,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The C3D User Guide's corner order on a plate whose frame is the lab's turned over
    /// (x along lab x, z down): ezc3d's s10 plate.
    const S10: [[f64; 3]; 4] = [
        [464.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 508.0, 0.0],
        [464.0, 508.0, 0.0],
    ];

    #[test]
    fn the_frame_is_right_handed_and_follows_the_corners() {
        let f = PlateFrame::new(&S10).expect("a plane");
        assert_eq!(f.to_lab([1.0, 0.0, 0.0]), [1.0, 0.0, 0.0]);
        assert_eq!(f.to_lab([0.0, 1.0, 0.0]), [0.0, -1.0, 0.0]);
        assert_eq!(f.to_lab([0.0, 0.0, 1.0]), [0.0, 0.0, -1.0]);
        let line = [[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [3.0, 0.0, 0.0]];
        assert_eq!(PlateFrame::new(&line), None);
        assert_eq!(PlateFrame::new(&[[f64::NAN; 3]; 4]), None);
    }

    #[test]
    fn every_type_keeps_the_identity_of_moment_cop_and_free_moment() {
        let check = |l: Local| {
            let back = add(cross(l.cop, l.force), l.free);
            for (b, m) in back.iter().zip(l.moment) {
                assert!((b - m).abs() < 1e-9, "{l:?}");
            }
        };
        let ch = [3.0, -4.0, 700.0, 12000.0, -9000.0, 500.0];
        check(six_channel(&ch, None, sensor_origin([1.0, -0.5, 40.0])));
        let mut cal = [[0.0; 6]; 6];
        for (k, row) in cal.iter_mut().enumerate() {
            row[k] = 1.0 + k as f64;
        }
        check(six_channel(&ch, Some(&cal), [0.0, 0.0, -35.0]));
        let kistler_ch = [1.0, 2.0, 3.0, 4.0, 100.0, 150.0, 120.0, 130.0];
        check(kistler(&kistler_ch, [210.0, 260.0, -41.0], None));
        let poly = [
            1e-16, -5e-11, 3e-7, -9e-12, 3e-6, -8e-3, 2e-16, -2e-11, -7e-7, -3e-11, 3e-6, 5e-2,
        ];
        let corrected = kistler(&kistler_ch, [210.0, 260.0, -41.0], Some(&poly));
        check(corrected);
        assert_ne!(
            corrected.cop,
            kistler(&kistler_ch, [210.0, 260.0, -41.0], None).cop
        );
        check(type1(&[5.0, 6.0, 600.0, 10.0, -20.0, 3.0]));
    }

    #[test]
    fn a_pure_vertical_load_puts_the_cop_under_the_moment_it_makes() {
        // 800 N down the plate's z at (x, y) = (100, -50) from the centre, sensor at the
        // surface: Mx = y Fz, My = -x Fz.
        let l = six_channel(
            &[0.0, 0.0, 800.0, -50.0 * 800.0, -100.0 * 800.0, 0.0],
            None,
            [0.0; 3],
        );
        assert_eq!(l.cop, [100.0, -50.0, 0.0]);
        assert_eq!(l.free, [0.0, 0.0, 0.0]);
    }
}
