//! The parameter record's encoding and the group-number allocator, shared by the writer
//! ([`crate::write`]) and the editor ([`crate::write::edit`]), so both give one answer.
//!
//! A record is laid out as the reader expects it (`params::parse`): a signed name length
//! (negative when locked), a signed group number (negative for a group, the owning group's
//! number for a parameter), the name, a 16-bit offset from that field to the next record, the
//! parameter's data (empty for a group), then a description length byte and the description.

use crate::encoding::Processor;
use crate::error::WriteError;
use crate::spec::{MAX_DESCRIPTION, MAX_GROUP_ID, MAX_NAME, MAX_RECORD};

/// The fields of one record, already in the file's encoding.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RecordFields<'a> {
    /// Whether the record is locked (written as a negative name length).
    pub locked: bool,
    /// The group-number byte: `-id` for a group, the owner's `id` for a parameter.
    pub id: i8,
    /// The name's bytes, 1 to [`MAX_NAME`] of them.
    pub name: &'a [u8],
    /// A parameter's type, dimensions and data; empty for a group.
    pub body: &'a [u8],
    /// The description's bytes, at most [`MAX_DESCRIPTION`].
    pub description: &'a [u8],
}

/// Encodes one record. The next-record offset points at the record's own end, or is zero when
/// `last` (which ends the list).
///
/// # Errors
/// [`WriteError::NameTooLong`] for an empty name or one over [`MAX_NAME`] bytes,
/// [`WriteError::DescriptionTooLong`] for a description over [`MAX_DESCRIPTION`] bytes, and
/// [`WriteError::RecordTooLarge`] when the record past its name does not fit the offset
/// ([`MAX_RECORD`] bytes).
pub(crate) fn encode(
    fields: RecordFields<'_>,
    processor: Processor,
    last: bool,
) -> Result<Vec<u8>, WriteError> {
    let lossy = || String::from_utf8_lossy(fields.name).into_owned();
    if fields.name.is_empty() || fields.name.len() > MAX_NAME {
        return Err(WriteError::NameTooLong {
            name: lossy(),
            len: fields.name.len(),
        });
    }
    if fields.description.len() > MAX_DESCRIPTION {
        return Err(WriteError::DescriptionTooLong {
            name: lossy(),
            len: fields.description.len(),
        });
    }
    // The offset counts itself, the data and the description with its length byte.
    let size = 2 + fields.body.len() + 1 + fields.description.len();
    if size > MAX_RECORD {
        return Err(WriteError::RecordTooLarge {
            name: lossy(),
            size,
        });
    }
    let len = fields.name.len() as i8; // <= MAX_NAME, which fits i8
    let mut out = Vec::with_capacity(2 + fields.name.len() + size);
    out.push(if fields.locked {
        (-len) as u8
    } else {
        len as u8
    });
    out.push(fields.id as u8);
    out.extend_from_slice(fields.name);
    out.extend(processor.put_u16(if last { 0 } else { size as u16 }));
    out.extend_from_slice(fields.body);
    out.push(fields.description.len() as u8);
    out.extend_from_slice(fields.description);
    Ok(out)
}

/// The lowest group number (1 to [`MAX_GROUP_ID`]) that no record in `used` has, so a new
/// group adopts no orphan parameters; [`MAX_GROUP_ID`] when all are taken.
pub(crate) fn free_group_id(used: impl IntoIterator<Item = u8>) -> u8 {
    let mut taken = [false; MAX_GROUP_ID as usize + 1];
    for id in used {
        if let Some(t) = taken.get_mut(usize::from(id)) {
            *t = true;
        }
    }
    (1..=MAX_GROUP_ID)
        .find(|&i| !taken[usize::from(i)])
        .unwrap_or(MAX_GROUP_ID)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields<'a>(name: &'a [u8], body: &'a [u8], description: &'a [u8]) -> RecordFields<'a> {
        RecordFields {
            locked: false,
            id: 1,
            name,
            body,
            description,
        }
    }

    #[test]
    fn group_record() {
        let r = RecordFields {
            locked: false,
            id: -3,
            name: b"POINT",
            body: &[],
            description: b"3-D",
        };
        #[rustfmt::skip]
        let expect: &[u8] = &[
            5,                          // name length, unlocked
            (-3i8) as u8,               // group number 3, negative for a group
            b'P', b'O', b'I', b'N', b'T', // name
            6, 0,                       // next: 2 + 0 data + 1 + 3 description bytes (Intel)
            3,                          // description length
            b'3', b'-', b'D',           // description
        ];
        assert_eq!(encode(r, Processor::Intel, false).unwrap(), expect);
    }

    #[test]
    fn locked_parameter_last_big_endian() {
        #[rustfmt::skip]
        let body: &[u8] = &[
            2,                  // type: int16
            0,                  // no dimensions: a scalar
            0x01, 0x2c,         // 300, big-endian
        ];
        let r = RecordFields {
            locked: true,
            id: 3,
            name: b"USED",
            body,
            description: b"",
        };
        #[rustfmt::skip]
        let expect: &[u8] = &[
            (-4i8) as u8,               // name length 4, negative: locked
            3,                          // owning group 3
            b'U', b'S', b'E', b'D',     // name
            0, 0,                       // next: zero, the last record
            2, 0, 0x01, 0x2c,           // the body as given
            0,                          // empty description
        ];
        assert_eq!(encode(r, Processor::Mips, true).unwrap(), expect);
    }

    #[test]
    fn next_offset_counts_body_and_description() {
        let body = [4u8, 1, 2, 7, 9]; // byte array of 2: [7, 9]
        let got = encode(fields(b"X", &body, b"ab"), Processor::Intel, false).unwrap();
        #[rustfmt::skip]
        let expect: &[u8] = &[
            1, 1,                       // name length, group
            b'X',                       // name
            10, 0,                      // next: 2 + 5 + 1 + 2
            4, 1, 2, 7, 9,              // body
            2, b'a', b'b',              // description
        ];
        assert_eq!(got, expect);
    }

    #[test]
    fn name_limits() {
        let long = [b'A'; 128];
        assert!(matches!(
            encode(fields(&long, &[], b""), Processor::Intel, false),
            Err(WriteError::NameTooLong { len: 128, .. })
        ));
        assert!(matches!(
            encode(fields(b"", &[], b""), Processor::Intel, false),
            Err(WriteError::NameTooLong { len: 0, .. })
        ));
        assert!(encode(fields(&long[..127], &[], b""), Processor::Intel, false).is_ok());
    }

    #[test]
    fn description_over_255_is_an_error() {
        let d = [b'd'; 256];
        match encode(fields(b"NAME", &[], &d), Processor::Intel, false) {
            Err(WriteError::DescriptionTooLong { name, len }) => {
                assert_eq!((name.as_str(), len), ("NAME", 256));
            }
            other => panic!("{other:?}"),
        }
        let ok = encode(fields(b"NAME", &[], &d[..255]), Processor::Intel, true).unwrap();
        assert_eq!(ok[2 + 4 + 2], 255);
        assert_eq!(ok.len(), 2 + 4 + 2 + 1 + 255);
    }

    #[test]
    fn record_too_large_even_when_last() {
        // 2 + 32764 + 1 + 0 = 32767 fits; one byte more does not.
        let body = vec![0u8; 32764];
        assert!(encode(fields(b"P", &body, b""), Processor::Intel, false).is_ok());
        let body = vec![0u8; 32765];
        for last in [false, true] {
            assert!(matches!(
                encode(fields(b"P", &body, b""), Processor::Intel, last),
                Err(WriteError::RecordTooLarge { size: 32768, .. })
            ));
        }
    }

    #[test]
    fn group_ids() {
        assert_eq!(free_group_id([]), 1);
        assert_eq!(free_group_id([1, 2, 4]), 3);
        assert_eq!(free_group_id([0, 200, 1]), 2);
        assert_eq!(free_group_id(1..=127), 127);
    }
}
