//! Rows of numbers formatted by hand into one buffer: what every `export` writes.

use std::io::Write;

use crate::output::CliError;

/// The header row, quoted where a label needs it.
pub(super) fn csv_header(w: &mut dyn Write, header: &[String]) -> Result<(), CliError> {
    let mut wtr = csv::WriterBuilder::new().from_writer(w);
    wtr.write_record(header)?;
    wtr.flush()?;
    Ok(())
}

/// Output rows formatted into one reused buffer, written out in large pieces.
///
/// Numbers are printed by `zmij` (floats; the shortest round-trip formatter serde_json uses,
/// faster than `ryu`) and `itoa` (integers) rather than `core::fmt`: each float is the shortest
/// decimal that parses back to the same value (`f32` for points, `f64` for times), so nothing
/// is lost and no noise digits are printed.
pub(super) struct Rows {
    /// The formatted bytes not yet written out.
    pub(super) buf: Vec<u8>,
    floats: zmij::Buffer,
    ints: itoa::Buffer,
}

/// The buffer is written out once it holds this much.
const FLUSH_AT: usize = 64 * 1024;

impl Rows {
    pub(super) fn new() -> Rows {
        Rows {
            buf: Vec::with_capacity(FLUSH_AT + 4096),
            floats: zmij::Buffer::new(),
            ints: itoa::Buffer::new(),
        }
    }

    pub(super) fn push(&mut self, b: u8) {
        self.buf.push(b);
    }

    pub(super) fn extend(&mut self, b: &[u8]) {
        self.buf.extend_from_slice(b);
    }

    pub(super) fn int(&mut self, v: impl itoa::Integer) {
        self.buf.extend_from_slice(self.ints.format(v).as_bytes());
    }

    /// A CSV cell: shortest round-trip digits, integers without a `.0` (as `Display` prints
    /// them), `NaN`, `inf` and `-inf` for the non-finite.
    pub(super) fn csv_f32(&mut self, v: f32) {
        let s = self.floats.format(v);
        self.buf
            .extend_from_slice(s.strip_suffix(".0").unwrap_or(s).as_bytes());
    }

    /// As [`Rows::csv_f32`], for an `f64`.
    pub(super) fn csv_f64(&mut self, v: f64) {
        let s = self.floats.format(v);
        self.buf
            .extend_from_slice(s.strip_suffix(".0").unwrap_or(s).as_bytes());
    }

    /// A JSON number as `serde_json` writes it (`1.0`, `1e-7`), `null` when not finite.
    pub(super) fn json_f32(&mut self, v: f32) {
        if v.is_finite() {
            self.buf
                .extend_from_slice(self.floats.format_finite(v).as_bytes());
        } else {
            self.buf.extend_from_slice(b"null");
        }
    }

    /// As [`Rows::json_f32`], for an `f64`.
    pub(super) fn json_f64(&mut self, v: f64) {
        if v.is_finite() {
            self.buf
                .extend_from_slice(self.floats.format_finite(v).as_bytes());
        } else {
            self.buf.extend_from_slice(b"null");
        }
    }

    /// Ends the row, writing the buffer out when it is full enough.
    pub(super) fn end_line(&mut self, w: &mut dyn Write) -> Result<(), CliError> {
        self.buf.push(b'\n');
        if self.buf.len() >= FLUSH_AT {
            self.flush(w)?;
        }
        Ok(())
    }

    pub(super) fn flush(&mut self, w: &mut dyn Write) -> Result<(), CliError> {
        w.write_all(&self.buf)?;
        self.buf.clear();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn csv_cells_print_integers_without_a_fraction() {
        let mut row = Rows::new();
        for v in [1.0f32, -0.0, 1000.0, 0.5, f32::NAN, f32::INFINITY, 1e-7] {
            row.csv_f32(v);
            row.push(b' ');
        }
        assert_eq!(
            String::from_utf8(row.buf).expect("utf-8"),
            "1 -0 1000 0.5 NaN inf 1e-7 "
        );
    }

    proptest! {
        /// Every printed f32 parses back to the same f32, in CSV and in JSON.
        #[test]
        fn printed_f32_parses_back_exactly(bits in any::<u32>()) {
            let v = f32::from_bits(bits);
            let mut row = Rows::new();
            row.csv_f32(v);
            let csv = String::from_utf8(std::mem::take(&mut row.buf)).expect("utf-8");
            let back: f32 = csv.parse().expect("a number");
            prop_assert!(back.to_bits() == v.to_bits() || (v.is_nan() && back.is_nan()), "{v} -> {csv}");
            row.json_f32(v);
            let json = String::from_utf8(row.buf).expect("utf-8");
            if v.is_finite() {
                let back: f32 = serde_json::from_str(&json).expect("a number");
                prop_assert_eq!(back.to_bits(), v.to_bits(), "{} -> {}", v, json);
            } else {
                prop_assert_eq!(json, "null");
            }
        }

        /// Times and other f64 cells round-trip as f64.
        #[test]
        fn printed_f64_parses_back_exactly(bits in any::<u64>()) {
            let v = f64::from_bits(bits);
            let mut row = Rows::new();
            row.csv_f64(v);
            let csv = String::from_utf8(row.buf).expect("utf-8");
            let back: f64 = csv.parse().expect("a number");
            prop_assert!(back.to_bits() == v.to_bits() || (v.is_nan() && back.is_nan()), "{v} -> {csv}");
        }
    }
}
