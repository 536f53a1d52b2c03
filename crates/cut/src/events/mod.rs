//! Events: selecting the file's own (header and EVENT group) as phase boundaries by label and
//! context (`--at-events`) and listing those inside each phase; detecting gait events
//! ([`detect`]); a cut's boundaries as events ([`from_cut()`], `c3dcut events -m`); and what
//! writing events into a file adds ([`mod@write`]).

pub mod detect;
mod from_cut;
pub(crate) mod recorded;
pub mod write;

pub use from_cut::{from_cut, GENERAL};
pub use recorded::{name, select, timeline, within, EventsUsed, PhaseEvent};
