//! Rewriting the header block's events: those a crop or a replaced label leaves.

use crate::encoding::Processor;
use crate::error::WriteError;
use crate::read::file::C3dFile;
use crate::read::header::HeaderEvent;
use crate::spec;

/// Keeps the header's events that `keep` keeps, compacted; unused slots are cleared. When it
/// keeps them all the block is left as it is.
pub(super) fn header_events(
    header: &mut [u8],
    file: &C3dFile<'_>,
    keep: &dyn Fn(&HeaderEvent) -> bool,
    processor: Processor,
) -> Result<(), WriteError> {
    use spec::header as h;
    let hdr = file.header();
    let used = hdr.used_events();
    let kept: Vec<&HeaderEvent> = used.iter().filter(|e| keep(e)).collect();
    if kept.len() == used.len() {
        return Ok(());
    }
    header[h::EVENT_COUNT..h::EVENT_COUNT + 2]
        .copy_from_slice(&processor.put_u16(kept.len() as u16));
    for i in 0..spec::HEADER_EVENTS {
        let (time, flag, label) = match kept.get(i) {
            Some(e) => (
                processor
                    .put_f32(e.time)
                    .map_err(|source| WriteError::FloatRange {
                        what: "a header event time".into(),
                        source,
                    })?,
                u8::from(e.display),
                e.label,
            ),
            None => ([0; 4], 0, [0; 4]),
        };
        header[h::EVENT_TIMES + 4 * i..h::EVENT_TIMES + 4 * i + 4].copy_from_slice(&time);
        header[h::EVENT_FLAGS + i] = flag;
        header[h::EVENT_LABELS + 4 * i..h::EVENT_LABELS + 4 * i + 4].copy_from_slice(&label);
    }
    Ok(())
}
