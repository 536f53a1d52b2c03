//! The text of stored names, descriptions and labels: trailing spaces and NULs trimmed, UTF-8
//! when valid and Latin-1 otherwise, and names compared ignoring ASCII case.
//!
//! The reader (header event labels, parameter names and strings) and the editor (matching
//! groups and parameters by name) both use it; it uses no other module of the crate.

use std::borrow::Cow;

/// Strips trailing spaces and NULs.
pub(crate) fn trim_bytes(bytes: &[u8]) -> &[u8] {
    let n = bytes
        .iter()
        .rposition(|&c| c != b' ' && c != 0)
        .map_or(0, |i| i + 1);
    &bytes[..n]
}

/// Text of a stored name, borrowed when it is valid UTF-8 (otherwise read as Latin-1, the
/// usual encoding of old files), trailing spaces and NULs trimmed.
pub fn name_text(bytes: &[u8]) -> Cow<'_, str> {
    let trimmed = trim_bytes(bytes);
    match std::str::from_utf8(trimmed) {
        Ok(text) => Cow::Borrowed(text),
        Err(_) => Cow::Owned(trimmed.iter().map(|&c| char::from(c)).collect()),
    }
}

/// Text of a stored string, owned: [`name_text`].
pub(crate) fn trim_text(bytes: &[u8]) -> String {
    name_text(bytes).into_owned()
}

/// Whether a stored name equals `want`, ignoring ASCII case and trailing spaces.
pub(crate) fn name_eq(stored: &[u8], want: &str) -> bool {
    trim_bytes(stored).eq_ignore_ascii_case(want.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trims_trailing_spaces_and_nuls_only() {
        assert_eq!(trim_bytes(b"  LFIN \0 \0"), b"  LFIN");
        assert_eq!(trim_bytes(b" \0 "), b"");
        assert_eq!(trim_bytes(b""), b"");
        assert_eq!(trim_text(b"RATE   "), "RATE");
    }

    #[test]
    fn utf8_is_borrowed_and_latin1_is_decoded() {
        assert!(matches!(name_text(b"POINT  "), Cow::Borrowed("POINT")));
        assert_eq!(trim_text("Kraft µV ".as_bytes()), "Kraft µV");
        // 0xB5 alone is not UTF-8: Latin-1 MICRO SIGN.
        let latin1 = name_text(b"\xb5V\0");
        assert!(matches!(latin1, Cow::Owned(_)));
        assert_eq!(latin1, "µV");
    }

    #[test]
    fn names_match_ignoring_ascii_case_and_padding() {
        assert!(name_eq(b"LABELS  ", "labels"));
        assert!(name_eq(b"Used\0", "USED"));
        assert!(!name_eq(b"LABELS2", "LABELS"));
        assert!(!name_eq(b" USED", "USED"));
    }
}
