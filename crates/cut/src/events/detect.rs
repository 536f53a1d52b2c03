//! TEMPORARY local stand-in for the detect branch's API (not committed).
#![allow(missing_docs)]
use serde::Serialize;
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Source {
    #[default]
    Auto,
    Plates,
    Markers,
}
#[derive(Debug, Clone, Default)]
pub struct GaitOptions {
    pub source: Source,
    pub threshold_n: f64,
    pub heel: Option<[String; 2]>,
    pub toe: Option<[String; 2]>,
    pub pelvis: Option<Vec<String>>,
    pub frames: Option<std::ops::RangeInclusive<i64>>,
}
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Detector {
    Plate,
    Markers,
    Signal,
}
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DetectedEvent {
    pub label: String,
    pub context: String,
    pub time_s: f64,
    pub frame: i64,
    pub detector: Detector,
    pub plate: Option<usize>,
}
#[derive(Debug, Clone, Default)]
pub struct Detection {
    pub events: Vec<DetectedEvent>,
    pub warnings: Vec<crate::CutWarning>,
}
pub fn gait(
    _file: &c3d::C3dFile<'_>,
    _options: &GaitOptions,
) -> Result<Detection, crate::CutError> {
    Ok(Detection::default())
}
