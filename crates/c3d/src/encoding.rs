//! Processor encodings: how integers and floats are stored in Intel, DEC and MIPS files.
//!
//! Intel and DEC files store integers little-endian; MIPS files big-endian. Intel and MIPS store
//! IEEE-754 floats; DEC stores VAX F-floats: the two 16-bit halves swapped, and an exponent bias
//! larger by 2 (VAX normalises the mantissa as 0.1f, IEEE as 1.f).
//!
//! Code that decodes many values at once is written generic over [`Encoding`] and dispatched once
//! per call through [`Processor::dispatch`], so the per-value work has no branch on the processor.

use crate::spec;

/// The processor type a file was written for (parameter-section byte 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Processor {
    /// Intel: little-endian integers, IEEE floats (byte 3 = 84).
    Intel,
    /// DEC: little-endian integers, VAX F-floats (byte 3 = 85).
    Dec,
    /// MIPS / SGI: big-endian integers and IEEE floats (byte 3 = 86).
    Mips,
}

impl Processor {
    /// All three processors, in the order of their type codes.
    pub const ALL: [Processor; 3] = [Processor::Intel, Processor::Dec, Processor::Mips];

    /// Decodes parameter-section byte 3.
    pub fn from_code(code: u8) -> Option<Processor> {
        match code {
            spec::PROCESSOR_INTEL => Some(Processor::Intel),
            spec::PROCESSOR_DEC => Some(Processor::Dec),
            spec::PROCESSOR_MIPS => Some(Processor::Mips),
            _ => None,
        }
    }

    /// The code written at parameter-section byte 3.
    pub fn code(self) -> u8 {
        match self {
            Processor::Intel => spec::PROCESSOR_INTEL,
            Processor::Dec => spec::PROCESSOR_DEC,
            Processor::Mips => spec::PROCESSOR_MIPS,
        }
    }

    /// The lower-case name used in reports: `intel`, `dec` or `mips`.
    pub fn name(self) -> &'static str {
        match self {
            Processor::Intel => "intel",
            Processor::Dec => "dec",
            Processor::Mips => "mips",
        }
    }

    /// Runs `f` with the zero-sized encoding for this processor, so that the loop inside is
    /// monomorphised for it.
    pub fn dispatch<R>(self, f: impl EncodingFn<R>) -> R {
        match self {
            Processor::Intel => f.call::<Intel>(),
            Processor::Dec => f.call::<Dec>(),
            Processor::Mips => f.call::<Mips>(),
        }
    }

    /// Reads an unsigned 16-bit integer.
    pub fn u16(self, b: [u8; 2]) -> u16 {
        match self {
            Processor::Intel => Intel::u16(b),
            Processor::Dec => Dec::u16(b),
            Processor::Mips => Mips::u16(b),
        }
    }

    /// Reads a signed 16-bit integer.
    pub fn i16(self, b: [u8; 2]) -> i16 {
        self.u16(b) as i16
    }

    /// Reads a float; a DEC reserved operand becomes NaN (see [`dec_to_ieee`] to tell it apart).
    pub fn f32(self, b: [u8; 4]) -> f32 {
        match self {
            Processor::Intel => Intel::f32(b),
            Processor::Dec => Dec::f32(b),
            Processor::Mips => Mips::f32(b),
        }
    }

    /// Encodes an unsigned 16-bit integer.
    pub fn put_u16(self, v: u16) -> [u8; 2] {
        match self {
            Processor::Intel => Intel::put_u16(v),
            Processor::Dec => Dec::put_u16(v),
            Processor::Mips => Mips::put_u16(v),
        }
    }

    /// Encodes a float.
    ///
    /// # Errors
    /// For DEC, values that VAX F-float cannot hold: NaN, infinities and |x| ≥ 2^127.
    pub fn put_f32(self, v: f32) -> Result<[u8; 4], FloatRangeError> {
        match self {
            Processor::Intel => Intel::put_f32(v),
            Processor::Dec => Dec::put_f32(v),
            Processor::Mips => Mips::put_f32(v),
        }
    }
}

impl std::fmt::Display for Processor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A float the target encoding cannot represent.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("{value} cannot be stored as a DEC (VAX F) float")]
pub struct FloatRangeError {
    /// The value that did not fit.
    pub value: f32,
}

mod sealed {
    pub trait Sealed {}
}

/// One processor's encoding as a type, for monomorphised decoding loops.
///
/// Implemented by the zero-sized [`Intel`], [`Dec`] and [`Mips`]; sealed.
pub trait Encoding: sealed::Sealed + Copy + 'static {
    /// The run-time value of this encoding.
    const PROCESSOR: Processor;
    /// Reads an unsigned 16-bit integer.
    fn u16(b: [u8; 2]) -> u16;
    /// Reads a float (a DEC reserved operand becomes NaN).
    fn f32(b: [u8; 4]) -> f32;
    /// Encodes an unsigned 16-bit integer.
    fn put_u16(v: u16) -> [u8; 2];
    /// Encodes a float.
    ///
    /// # Errors
    /// When the encoding cannot represent `v` (DEC only).
    fn put_f32(v: f32) -> Result<[u8; 4], FloatRangeError>;
    /// Reads a signed 16-bit integer.
    #[inline]
    fn i16(b: [u8; 2]) -> i16 {
        Self::u16(b) as i16
    }

    /// Reads consecutive floats, `out[i]` from `bytes[4 * i..4 * i + 4]`, as many as both
    /// hold; returns how many. One loop over the slice with no branch on the processor, which
    /// the compiler can vectorise.
    #[inline]
    fn f32_slice(bytes: &[u8], out: &mut [f32]) -> usize {
        let mut n = 0;
        for (o, c) in out.iter_mut().zip(bytes.chunks_exact(4)) {
            *o = Self::f32([c[0], c[1], c[2], c[3]]);
            n += 1;
        }
        n
    }

    /// Reads consecutive signed 16-bit integers, as [`Encoding::f32_slice`] reads floats.
    #[inline]
    fn i16_slice(bytes: &[u8], out: &mut [i16]) -> usize {
        let mut n = 0;
        for (o, c) in out.iter_mut().zip(bytes.chunks_exact(2)) {
            *o = Self::i16([c[0], c[1]]);
            n += 1;
        }
        n
    }
}

/// A generic function over [`Encoding`], the argument of [`Processor::dispatch`].
pub trait EncodingFn<R> {
    /// Runs with the encoding `E`.
    fn call<E: Encoding>(self) -> R;
}

/// Intel: little-endian IEEE.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Intel;
/// DEC: little-endian integers, VAX F-floats.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dec;
/// MIPS: big-endian IEEE.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Mips;

impl sealed::Sealed for Intel {}
impl sealed::Sealed for Dec {}
impl sealed::Sealed for Mips {}

impl Encoding for Intel {
    const PROCESSOR: Processor = Processor::Intel;
    #[inline]
    fn u16(b: [u8; 2]) -> u16 {
        u16::from_le_bytes(b)
    }
    #[inline]
    fn f32(b: [u8; 4]) -> f32 {
        f32::from_le_bytes(b)
    }
    #[inline]
    fn put_u16(v: u16) -> [u8; 2] {
        v.to_le_bytes()
    }
    #[inline]
    fn put_f32(v: f32) -> Result<[u8; 4], FloatRangeError> {
        Ok(v.to_le_bytes())
    }
}

impl Encoding for Mips {
    const PROCESSOR: Processor = Processor::Mips;
    #[inline]
    fn u16(b: [u8; 2]) -> u16 {
        u16::from_be_bytes(b)
    }
    #[inline]
    fn f32(b: [u8; 4]) -> f32 {
        f32::from_be_bytes(b)
    }
    #[inline]
    fn put_u16(v: u16) -> [u8; 2] {
        v.to_be_bytes()
    }
    #[inline]
    fn put_f32(v: f32) -> Result<[u8; 4], FloatRangeError> {
        Ok(v.to_be_bytes())
    }
}

impl Encoding for Dec {
    const PROCESSOR: Processor = Processor::Dec;
    #[inline]
    fn u16(b: [u8; 2]) -> u16 {
        u16::from_le_bytes(b)
    }
    #[inline]
    fn f32(b: [u8; 4]) -> f32 {
        dec_to_ieee(b).unwrap_or(f32::NAN)
    }
    #[inline]
    fn put_u16(v: u16) -> [u8; 2] {
        v.to_le_bytes()
    }
    #[inline]
    fn put_f32(v: f32) -> Result<[u8; 4], FloatRangeError> {
        ieee_to_dec(v)
    }

    /// Whole slices without a branch per value: the common cases (exponent above 2, zero,
    /// reserved operand) are computed with selects the compiler vectorises, and the rare
    /// exponents 1 and 2 (IEEE subnormals) are fixed up in a second pass, only when present.
    fn f32_slice(bytes: &[u8], out: &mut [f32]) -> usize {
        let mut n = 0;
        let mut tiny = false;
        for (o, c) in out.iter_mut().zip(bytes.chunks_exact(4)) {
            let bits = dec_bits([c[0], c[1], c[2], c[3]]);
            let exponent = (bits >> 23) & 0xff;
            tiny |= exponent == 1 || exponent == 2;
            let ieee = if exponent == 0 {
                if bits & 0x8000_0000 == 0 {
                    0
                } else {
                    f32::NAN.to_bits()
                }
            } else {
                bits.wrapping_sub(2 << 23)
            };
            *o = f32::from_bits(ieee);
            n += 1;
        }
        if tiny {
            for (o, c) in out.iter_mut().zip(bytes.chunks_exact(4)) {
                let exponent = (dec_bits([c[0], c[1], c[2], c[3]]) >> 23) & 0xff;
                if exponent == 1 || exponent == 2 {
                    *o = Self::f32([c[0], c[1], c[2], c[3]]);
                }
            }
        }
        n
    }
}

/// A DEC float's four bytes as VAX F-float bits in IEEE order: the two little-endian 16-bit
/// words swapped, the first (sign, exponent, high mantissa) on top.
#[inline]
fn dec_bits(b: [u8; 4]) -> u32 {
    u32::from_le_bytes(b).rotate_left(16)
}

/// A VAX reserved operand: exponent 0 with the sign bit set. VAX hardware faults on it, so it
/// has no value; readers that decode it as a number produce garbage.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("DEC reserved operand (exponent 0 with the sign bit set)")]
pub struct ReservedOperand;

/// Decodes the four bytes of a VAX F-float as stored in a DEC C3D file.
///
/// # Errors
/// [`ReservedOperand`] for exponent 0 with the sign set. Exponent 0 with the sign clear is zero
/// (whatever the mantissa, as on the VAX). Exponents 1 and 2 decode to IEEE subnormals, rounded
/// to the nearest representable value.
#[inline]
pub fn dec_to_ieee(b: [u8; 4]) -> Result<f32, ReservedOperand> {
    // The file holds two little-endian 16-bit words; the first carries sign, exponent and the
    // high mantissa bits. Swapping them gives the IEEE bit layout with a bias of 128 + 1.
    let bits = dec_bits(b);
    let sign = bits & 0x8000_0000;
    let exponent = (bits >> 23) & 0xff;
    if exponent == 0 {
        return if sign == 0 {
            Ok(0.0)
        } else {
            Err(ReservedOperand)
        };
    }
    if exponent > 2 {
        return Ok(f32::from_bits(bits - (2 << 23)));
    }
    Ok(dec_subnormal(bits))
}

/// VAX exponents 1 and 2, IEEE subnormals: value = 1.m × 2^(exponent − 129), rounded.
#[cold]
fn dec_subnormal(bits: u32) -> f32 {
    let sign = bits & 0x8000_0000;
    let exponent = (bits >> 23) & 0xff;
    let mantissa = f64::from(bits & 0x007f_ffff) / f64::from(1u32 << 23);
    let magnitude = (1.0 + mantissa) * 2f64.powi(exponent as i32 - 129);
    let v = magnitude as f32;
    if sign != 0 {
        -v
    } else {
        v
    }
}

/// Encodes an IEEE float as the four bytes of a VAX F-float, in DEC file order.
///
/// Values smaller in magnitude than VAX's smallest normal number (2^-128, so IEEE subnormals and
/// the smallest normals) are written as zero, the nearest value VAX can hold at that scale
/// boundary; negative zero is written as zero.
///
/// # Errors
/// NaN, infinities and |x| ≥ 2^127, which VAX F-float cannot represent.
pub fn ieee_to_dec(v: f32) -> Result<[u8; 4], FloatRangeError> {
    if !v.is_finite() {
        return Err(FloatRangeError { value: v });
    }
    let bits = v.to_bits();
    let exponent = (bits >> 23) & 0xff;
    if exponent >= 254 {
        return Err(FloatRangeError { value: v });
    }
    let vax = if v == 0.0 || v.abs() < VAX_MIN_POSITIVE {
        0
    } else if exponent == 0 {
        // IEEE subnormal ≥ 2^-128: renormalise to VAX exponent 1 or 2.
        let (m, e) = frexp(f64::from(v.abs()));
        // v = m × 2^e with m in [0.5, 1): VAX exponent = e + 128, mantissa = 2m − 1.
        let vax_exp = (e + 128) as u32;
        let frac = (((2.0 * m - 1.0) * f64::from(1u32 << 23)).round() as u32).min(0x7f_ffff);
        (bits & 0x8000_0000) | (vax_exp << 23) | frac
    } else {
        bits + (2 << 23)
    };
    let hi = ((vax >> 16) as u16).to_le_bytes();
    let lo = (vax as u16).to_le_bytes();
    Ok([hi[0], hi[1], lo[0], lo[1]])
}

/// The smallest positive VAX F-float, 0.5 × 2^-127 = 2^-128 (an IEEE subnormal).
const VAX_MIN_POSITIVE: f32 = f32::from_bits(1 << 21);

/// Splits a positive finite `x` into `m × 2^e` with `m` in [0.5, 1).
fn frexp(x: f64) -> (f64, i32) {
    let e = x.log2().floor() as i32 + 1;
    let m = x / 2f64.powi(e);
    if m >= 1.0 {
        (m / 2.0, e + 1)
    } else if m < 0.5 {
        (m * 2.0, e - 1)
    } else {
        (m, e)
    }
}

/// How 3-D and analog samples are stored, set by the sign of POINT:SCALE.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Storage {
    /// 16-bit integers, multiplied by POINT:SCALE (positive scale).
    Int16,
    /// 32-bit floats in the file's encoding (negative scale).
    Float32,
}

impl Storage {
    /// Bytes per stored value: 2 or 4.
    pub fn word_size(self) -> usize {
        match self {
            Storage::Int16 => 2,
            Storage::Float32 => 4,
        }
    }

    /// The name used in reports: `int16` or `float32`.
    pub fn name(self) -> &'static str {
        match self {
            Storage::Int16 => "int16",
            Storage::Float32 => "float32",
        }
    }
}

impl std::fmt::Display for Storage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn dec_bytes(vax_bits: u32) -> [u8; 4] {
        let hi = ((vax_bits >> 16) as u16).to_le_bytes();
        let lo = (vax_bits as u16).to_le_bytes();
        [hi[0], hi[1], lo[0], lo[1]]
    }

    #[test]
    fn dec_known_values() {
        // VAX 1.0 = 0x40800000 (exponent 129, mantissa 0); stored word-swapped.
        assert_eq!(dec_to_ieee(dec_bytes(0x4080_0000)), Ok(1.0));
        assert_eq!(dec_to_ieee(dec_bytes(0xC080_0000)), Ok(-1.0));
        assert_eq!(dec_to_ieee(dec_bytes(0x4220_0000)), Ok(10.0));
        assert_eq!(dec_to_ieee([0, 0, 0, 0]), Ok(0.0));
        // Exponent 0, sign clear, mantissa junk: still zero.
        assert_eq!(dec_to_ieee(dec_bytes(0x0012_3456)), Ok(0.0));
        assert_eq!(dec_to_ieee(dec_bytes(0x8000_0000)), Err(ReservedOperand));
        assert_eq!(dec_to_ieee(dec_bytes(0x8012_3456)), Err(ReservedOperand));
        assert!(Dec::f32(dec_bytes(0x8000_0000)).is_nan());
        // Exponent 1: 0.5 × 2^-127 = 2^-128, an IEEE subnormal.
        assert_eq!(dec_to_ieee(dec_bytes(0x0080_0000)), Ok(VAX_MIN_POSITIVE));
        assert_eq!(
            dec_to_ieee(dec_bytes(0x8100_0000)),
            Ok(-f32::from_bits(1 << 22))
        );
    }

    #[test]
    fn dec_encode_edges() {
        assert_eq!(ieee_to_dec(1.0), Ok(dec_bytes(0x4080_0000)));
        assert_eq!(ieee_to_dec(-0.0), Ok([0; 4]));
        assert_eq!(ieee_to_dec(1e-45), Ok([0; 4]));
        assert!(ieee_to_dec(f32::NAN).is_err());
        assert!(ieee_to_dec(f32::INFINITY).is_err());
        assert!(ieee_to_dec(2f32.powi(127)).is_err());
        assert!(ieee_to_dec(f32::MAX).is_err());
        let just_below = f32::from_bits(2f32.powi(127).to_bits() - 1);
        assert_eq!(
            dec_to_ieee(ieee_to_dec(just_below).unwrap()),
            Ok(just_below)
        );
        assert_eq!(
            dec_to_ieee(ieee_to_dec(VAX_MIN_POSITIVE).unwrap()),
            Ok(VAX_MIN_POSITIVE)
        );
        assert_eq!(ieee_to_dec(VAX_MIN_POSITIVE / 2.0), Ok([0; 4]));
    }

    proptest! {
        #[test]
        fn dec_decode_never_panics_and_reserved_is_only_error(b in any::<[u8; 4]>()) {
            let bits = u32::from(u16::from_le_bytes([b[0], b[1]])) << 16
                | u32::from(u16::from_le_bytes([b[2], b[3]]));
            match dec_to_ieee(b) {
                Ok(v) => prop_assert!(v.is_finite()),
                Err(ReservedOperand) => prop_assert_eq!(bits & 0xff80_0000, 0x8000_0000),
            }
        }

        #[test]
        fn dec_ieee_round_trip_is_lossless_for_normal_range(bits in any::<u32>()) {
            let v = f32::from_bits(bits);
            prop_assume!(v.is_finite() && (v == 0.0 || (v.abs() >= 2f32.powi(-125) && v.abs() < 2f32.powi(127))));
            let enc = ieee_to_dec(v).unwrap();
            let back = dec_to_ieee(enc).unwrap();
            prop_assert_eq!(back, if v == 0.0 { 0.0 } else { v });
        }

        #[test]
        fn dec_to_ieee_to_dec_is_lossless_for_normal_vax(b in any::<[u8; 4]>()) {
            if let Ok(v) = dec_to_ieee(b) {
                let exp = (u16::from_le_bytes([b[0], b[1]]) >> 7) & 0xff;
                prop_assume!(exp > 2);
                prop_assert_eq!(ieee_to_dec(v).unwrap(), b);
            }
        }

        /// The slice decoders give what the one-value decoders give, bit for bit (DEC's
        /// subnormal fix-up and reserved operands included), and stop at the shorter side.
        #[test]
        fn slices_decode_as_single_values(
            words in proptest::collection::vec(any::<[u8; 4]>(), 0..40),
            room in 0usize..48,
        ) {
            fn check<E: Encoding>(bytes: &[u8], room: usize) -> Result<(), TestCaseError> {
                let mut out = vec![0f32; room];
                let n = E::f32_slice(bytes, &mut out);
                prop_assert_eq!(n, room.min(bytes.len() / 4));
                for (o, c) in out.iter().zip(bytes.chunks_exact(4)).take(n) {
                    let one = E::f32([c[0], c[1], c[2], c[3]]);
                    prop_assert!(o.to_bits() == one.to_bits() || (o.is_nan() && one.is_nan()));
                }
                let mut ints = vec![0i16; room];
                let n = E::i16_slice(bytes, &mut ints);
                prop_assert_eq!(n, room.min(bytes.len() / 2));
                for (o, c) in ints.iter().zip(bytes.chunks_exact(2)).take(n) {
                    prop_assert_eq!(*o, E::i16([c[0], c[1]]));
                }
                Ok(())
            }
            let bytes: Vec<u8> = words.concat();
            check::<Intel>(&bytes, room)?;
            check::<Dec>(&bytes, room)?;
            check::<Mips>(&bytes, room)?;
        }

        #[test]
        fn integer_encodings_round_trip(v in any::<u16>()) {
            for p in Processor::ALL {
                prop_assert_eq!(p.u16(p.put_u16(v)), v);
            }
        }
    }
}
