//! What to detect gait events from, and how: [`GaitOptions`] and its [`Source`] (the
//! `--from` choice). A leaf of `detect`, so that the stages can take the options without
//! importing the module that runs them.

/// Where the events come from (`--from`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Source {
    /// The plates' contacts from the plates, every other event from the markers.
    #[default]
    Auto,
    /// The force plates only.
    Plates,
    /// The foot markers only.
    Markers,
}

/// What to detect from, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitOptions {
    /// Plates, markers or both.
    pub source: Source,
    /// The plate threshold in newtons (on |F|, baseline removed): a contact starts where the
    /// force rises through it and ends where it falls back.
    pub threshold_n: f64,
    /// The heel markers `[left, right]`, instead of the names tried ([`HEEL_NAMES`](super::HEEL_NAMES)).
    pub heel: Option<[String; 2]>,
    /// The toe markers `[left, right]`, instead of [`TOE_NAMES`](super::TOE_NAMES).
    pub toe: Option<[String; 2]>,
    /// The pelvis markers, averaged, instead of [`PELVIS_NAMES`](super::PELVIS_NAMES) / [`PELVIS_PAIRS`](super::PELVIS_PAIRS).
    pub pelvis: Option<Vec<String>>,
    /// Only these frames (numbered as in the file), as `export --frames`.
    pub frames: Option<std::ops::RangeInclusive<i64>>,
}

impl Default for GaitOptions {
    fn default() -> Self {
        GaitOptions {
            source: Source::Auto,
            threshold_n: 20.0,
            heel: None,
            toe: None,
            pelvis: None,
            frames: None,
        }
    }
}
