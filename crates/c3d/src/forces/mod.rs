//! Force plates: FORCE_PLATFORM's plates turned into the force, the moment about each plate's
//! centre, the centre of pressure (COP) and the free moment, per analog sample, in the lab
//! frame.
//!
//! [`C3dFile::force_plates`](crate::C3dFile::force_plates) lists the plates (a plate whose
//! parameters are wrong says why in [`ForcePlate::error`]); [`compute()`] gives their values.
//! Forces are in N; COPs in POINT:UNITS; moments in N × POINT:UNITS. Types 1–4 are computed:
//! type 1 (Fx Fy Fz Px Py Tz), type 2 (Fx Fy Fz Mx My Mz), type 3 (Kistler's eight channels,
//! with ORIGIN's a and b) and type 4 (type 2 through the 6 × 6 CAL_MATRIX). Types 2–4 give
//! ezc3d 1.7.2's values; for every type, moment = (COP − centre) × force + free moment.
//!
//! ```
//! use c3d::forces::{self, CopThreshold, ForceOptions};
//! # let bytes = c3d::write::to_vec(&c3d::C3d::new(100.0), &c3d::WriteOptions::default())?;
//! let file = c3d::C3dFile::parse(&bytes)?;
//! let options = ForceOptions { cop_threshold: CopThreshold::Newtons(20.0), ..ForceOptions::default() };
//! let forces = forces::compute(&file, &options)?;
//! for plate in &forces.plates {
//!     let peak = plate.force.iter().map(|f| f[2].abs()).fold(0.0, f64::max);
//!     println!("plate {}: peak |Fz| {peak:.1} N", plate.plate.number);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod compute;
mod math;
mod options;
mod pass;
mod plate;

pub use compute::{compute, Forces, PlateForces, FALLBACK_ZERO_FRAMES};
pub use options::{CopThreshold, ForceError, ForceOptions, Outputs, MAX_OUTPUT_BYTES};
pub use plate::{ForcePlate, MAX_PLATES};
