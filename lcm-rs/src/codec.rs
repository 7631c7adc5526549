//! The LCM wire encoding: big-endian primitives, length-prefixed NUL-terminated strings, and
//! arrays whose sizes live in earlier members. Generated message code calls into this module;
//! every decode is bounds-checked and returns a typed error instead of panicking.

use std::fmt;

/// Bounds applied while decoding data from outside.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DecodeLimits {
    /// Largest accepted element count of one variable-length array dimension.
    pub max_array_len: usize,
    /// Largest accepted string, in bytes (without the NUL).
    pub max_string_len: usize,
    /// Most memory, in bytes, that array elements able to take no bytes on the wire may
    /// occupy in one decode, beyond [`UNBACKED_BYTES_PER_BYTE`] per byte of the message. Such
    /// elements are the rows of `x[n][m]` when `m` is a size member (it may be 0), or values
    /// of an empty struct: nothing in the buffer bounds their count, so this does.
    pub max_unbacked_bytes: usize,
}

/// How many bytes of memory for elements that take no bytes on the wire each byte of the
/// message buys, on top of [`DecodeLimits::max_unbacked_bytes`]: a message whose rows are empty
/// but whose other per-row members are present (a `double` reward per sample) may hold up to
/// one empty row (a 24-byte `Vec`) per three bytes.
pub const UNBACKED_BYTES_PER_BYTE: usize = 8;

impl Default for DecodeLimits {
    /// LCM's own ceiling is a 2^28-byte message, so no array can honestly hold more elements than that.
    fn default() -> Self {
        DecodeLimits {
            max_array_len: 1 << 24,
            max_string_len: 1 << 24,
            max_unbacked_bytes: 1 << 20,
        }
    }
}

/// What went wrong while decoding.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DecodeErrorKind {
    /// The buffer ended before the value did.
    Truncated { needed: usize, available: usize },
    /// The first eight bytes are not the fingerprint of the expected type.
    WrongFingerprint {
        type_name: &'static str,
        expected: u64,
        found: u64,
    },
    /// An array size member is negative.
    NegativeLength { value: i64 },
    /// An array size member exceeds [`DecodeLimits::max_array_len`].
    LengthOverLimit { value: i64, limit: usize },
    /// An array claims more elements than the bytes left could hold, at the fewest bytes one
    /// element takes.
    LengthOverData {
        value: i64,
        min_element_size: usize,
        available: usize,
    },
    /// An array of elements that may take no bytes on the wire claims more elements than the
    /// decode's allowance for such elements ([`DecodeLimits::max_unbacked_bytes`]) covers.
    LengthOverUnbackedBudget {
        value: i64,
        element_bytes: usize,
        budget_left: usize,
    },
    /// A boolean byte other than 0 or 1.
    BadBoolean { value: u8 },
    /// A string length prefix below 1 (it counts the NUL) or over the limit.
    BadStringLength { value: i64, limit: usize },
    /// A string whose last byte is not NUL.
    StringNotTerminated,
    /// A string that is not UTF-8.
    InvalidUtf8,
}

/// A decode failure: what, where in the buffer, and in which field (`robots.pose.x`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DecodeError {
    pub kind: DecodeErrorKind,
    /// Byte offset in the buffer where the failing value starts.
    pub offset: usize,
    /// Dotted path of the field, outermost first; empty at the top level.
    pub field: String,
}

impl DecodeError {
    pub fn new(kind: DecodeErrorKind, offset: usize) -> Self {
        DecodeError {
            kind,
            offset,
            field: String::new(),
        }
    }

    /// Prefixes the field path with the name of the enclosing member; called by generated code
    /// on the way out of a failed decode, so the happy path pays nothing.
    pub fn within(mut self, member: &str) -> Self {
        if self.field.is_empty() {
            self.field = member.to_string();
        } else if self.field.starts_with('[') {
            self.field = format!("{member}{}", self.field);
        } else {
            self.field = format!("{member}.{}", self.field);
        }
        self
    }

    /// Prefixes the field path with an array index.
    pub fn at_index(mut self, index: usize) -> Self {
        if self.field.is_empty() || self.field.starts_with('[') {
            self.field = format!("[{index}]{}", self.field);
        } else {
            self.field = format!("[{index}].{}", self.field);
        }
        self
    }
}

impl fmt::Display for DecodeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.field.is_empty() {
            write!(f, "field `{}`, ", self.field)?;
        }
        write!(f, "byte {}: ", self.offset)?;
        match &self.kind {
            DecodeErrorKind::Truncated { needed, available } => {
                write!(f, "truncated: needs {needed} bytes, {available} left")
            }
            DecodeErrorKind::WrongFingerprint {
                type_name,
                expected,
                found,
            } => write!(
                f,
                "fingerprint {found:#018x} is not that of {type_name} ({expected:#018x})"
            ),
            DecodeErrorKind::NegativeLength { value } => {
                write!(f, "negative array length {value}")
            }
            DecodeErrorKind::LengthOverLimit { value, limit } => {
                write!(f, "array length {value} exceeds the limit {limit}")
            }
            DecodeErrorKind::LengthOverData {
                value,
                min_element_size,
                available,
            } => write!(
                f,
                "array length {value} needs at least {} bytes ({min_element_size} per element), {available} left",
                (*value as u128) * (*min_element_size as u128)
            ),
            DecodeErrorKind::LengthOverUnbackedBudget {
                value,
                element_bytes,
                budget_left,
            } => write!(
                f,
                "array length {value} of elements that take no bytes on the wire would occupy {} bytes of memory, more than the {budget_left} allowed for such elements",
                (*value as u128) * (*element_bytes as u128)
            ),
            DecodeErrorKind::BadBoolean { value } => {
                write!(f, "boolean byte {value} is neither 0 nor 1")
            }
            DecodeErrorKind::BadStringLength { value, limit } => {
                write!(f, "string length prefix {value} is outside 1..={limit}")
            }
            DecodeErrorKind::StringNotTerminated => write!(f, "string is not NUL-terminated"),
            DecodeErrorKind::InvalidUtf8 => write!(f, "string is not valid UTF-8"),
        }
    }
}

impl std::error::Error for DecodeError {}

/// An encode failure: the message contradicts itself.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EncodeError {
    #[error("field `{field}`: the size member `{size_member}` says {declared} but the array holds {actual}")]
    LengthMismatch {
        field: &'static str,
        size_member: &'static str,
        declared: i64,
        actual: usize,
    },
    #[error("field `{field}`: a string of {len} bytes does not fit LCM's 32-bit length prefix")]
    StringTooLong { field: &'static str, len: usize },
}

/// Appends LCM-encoded values to a byte buffer.
#[derive(Debug, Default)]
pub struct Encoder {
    buf: Vec<u8>,
}

impl Encoder {
    pub fn new() -> Self {
        Encoder { buf: Vec::new() }
    }

    pub fn with_capacity(capacity: usize) -> Self {
        Encoder {
            buf: Vec::with_capacity(capacity),
        }
    }

    /// Clears the buffer but keeps its allocation, for encoders reused in a loop.
    pub fn clear(&mut self) {
        self.buf.clear();
    }

    pub fn as_bytes(&self) -> &[u8] {
        &self.buf
    }

    pub fn into_bytes(self) -> Vec<u8> {
        self.buf
    }

    pub fn put_i8(&mut self, v: i8) {
        self.buf.push(v as u8);
    }
    pub fn put_u8(&mut self, v: u8) {
        self.buf.push(v);
    }
    pub fn put_i16(&mut self, v: i16) {
        self.buf.extend_from_slice(&v.to_be_bytes());
    }
    pub fn put_i32(&mut self, v: i32) {
        self.buf.extend_from_slice(&v.to_be_bytes());
    }
    pub fn put_i64(&mut self, v: i64) {
        self.buf.extend_from_slice(&v.to_be_bytes());
    }
    pub fn put_u64(&mut self, v: u64) {
        self.buf.extend_from_slice(&v.to_be_bytes());
    }
    pub fn put_f32(&mut self, v: f32) {
        self.buf.extend_from_slice(&v.to_bits().to_be_bytes());
    }
    pub fn put_f64(&mut self, v: f64) {
        self.buf.extend_from_slice(&v.to_bits().to_be_bytes());
    }
    pub fn put_bool(&mut self, v: bool) {
        self.buf.push(u8::from(v));
    }

    /// int32 length (bytes + 1 for the NUL), the UTF-8 bytes, the NUL.
    pub fn put_string(&mut self, v: &str, field: &'static str) -> Result<(), EncodeError> {
        let len = i32::try_from(v.len() + 1).map_err(|_| EncodeError::StringTooLong {
            field,
            len: v.len(),
        })?;
        self.put_i32(len);
        self.buf.extend_from_slice(v.as_bytes());
        self.buf.push(0);
        Ok(())
    }

    /// Checks that a variable-size array holds as many elements as its size member declares.
    pub fn check_len(
        field: &'static str,
        size_member: &'static str,
        declared: i64,
        actual: usize,
    ) -> Result<(), EncodeError> {
        if declared >= 0 && declared as u64 == actual as u64 {
            Ok(())
        } else {
            Err(EncodeError::LengthMismatch {
                field,
                size_member,
                declared,
                actual,
            })
        }
    }
}

/// Reads LCM-encoded values from a byte slice, checking every bound.
#[derive(Debug)]
pub struct Decoder<'a> {
    buf: &'a [u8],
    pos: usize,
    limits: DecodeLimits,
    /// Bytes of memory that elements taking no bytes on the wire may still occupy.
    unbacked_budget: usize,
}

impl<'a> Decoder<'a> {
    pub fn new(buf: &'a [u8], limits: DecodeLimits) -> Self {
        Decoder {
            buf,
            pos: 0,
            limits,
            unbacked_budget: limits
                .max_unbacked_bytes
                .saturating_add(buf.len().saturating_mul(UNBACKED_BYTES_PER_BYTE)),
        }
    }

    pub fn position(&self) -> usize {
        self.pos
    }

    pub fn remaining(&self) -> usize {
        self.buf.len() - self.pos
    }

    pub fn limits(&self) -> DecodeLimits {
        self.limits
    }

    fn take<const N: usize>(&mut self) -> Result<[u8; N], DecodeError> {
        match self.buf.get(self.pos..self.pos + N) {
            Some(bytes) => {
                let mut out = [0u8; N];
                out.copy_from_slice(bytes);
                self.pos += N;
                Ok(out)
            }
            None => Err(self.truncated(N)),
        }
    }

    fn truncated(&self, needed: usize) -> DecodeError {
        DecodeError::new(
            DecodeErrorKind::Truncated {
                needed,
                available: self.remaining(),
            },
            self.pos,
        )
    }

    pub fn get_i8(&mut self) -> Result<i8, DecodeError> {
        Ok(i8::from_be_bytes(self.take::<1>()?))
    }
    pub fn get_u8(&mut self) -> Result<u8, DecodeError> {
        Ok(self.take::<1>()?[0])
    }
    pub fn get_i16(&mut self) -> Result<i16, DecodeError> {
        Ok(i16::from_be_bytes(self.take::<2>()?))
    }
    pub fn get_i32(&mut self) -> Result<i32, DecodeError> {
        Ok(i32::from_be_bytes(self.take::<4>()?))
    }
    pub fn get_i64(&mut self) -> Result<i64, DecodeError> {
        Ok(i64::from_be_bytes(self.take::<8>()?))
    }
    pub fn get_u64(&mut self) -> Result<u64, DecodeError> {
        Ok(u64::from_be_bytes(self.take::<8>()?))
    }
    pub fn get_f32(&mut self) -> Result<f32, DecodeError> {
        Ok(f32::from_bits(u32::from_be_bytes(self.take::<4>()?)))
    }
    pub fn get_f64(&mut self) -> Result<f64, DecodeError> {
        Ok(f64::from_bits(u64::from_be_bytes(self.take::<8>()?)))
    }

    pub fn get_bool(&mut self) -> Result<bool, DecodeError> {
        let at = self.pos;
        match self.get_u8()? {
            0 => Ok(false),
            1 => Ok(true),
            value => Err(DecodeError::new(DecodeErrorKind::BadBoolean { value }, at)),
        }
    }

    pub fn get_string(&mut self) -> Result<String, DecodeError> {
        let at = self.pos;
        let prefix = i64::from(self.get_i32()?);
        let limit = self.limits.max_string_len;
        if prefix < 1 || (prefix - 1) as u64 > limit as u64 {
            return Err(DecodeError::new(
                DecodeErrorKind::BadStringLength {
                    value: prefix,
                    limit,
                },
                at,
            ));
        }
        let len = prefix as usize;
        let start = self.pos;
        let bytes = match self.buf.get(start..start + len) {
            Some(b) => b,
            None => return Err(self.truncated(len)),
        };
        let (text, nul) = bytes.split_at(len - 1);
        if nul != [0] {
            return Err(DecodeError::new(
                DecodeErrorKind::StringNotTerminated,
                start,
            ));
        }
        let text = std::str::from_utf8(text)
            .map_err(|_| DecodeError::new(DecodeErrorKind::InvalidUtf8, start))?;
        self.pos += len;
        Ok(text.to_owned())
    }

    /// Validates a size member read earlier and returns it as an element count.
    pub fn array_len(&self, declared: i64) -> Result<usize, DecodeError> {
        if declared < 0 {
            return Err(DecodeError::new(
                DecodeErrorKind::NegativeLength { value: declared },
                self.pos,
            ));
        }
        let limit = self.limits.max_array_len;
        if declared as u64 > limit as u64 {
            return Err(DecodeError::new(
                DecodeErrorKind::LengthOverLimit {
                    value: declared,
                    limit,
                },
                self.pos,
            ));
        }
        Ok(declared as usize)
    }

    /// Validates a size member read earlier as the element count of an array whose elements
    /// take at least `min_element_size` bytes on the wire and `size_of::<T>()` in memory, and
    /// returns it. Beyond [`Decoder::array_len`]'s checks, the count must be backed by the
    /// bytes left (`count * min_element_size <= remaining`); when elements may take no bytes
    /// at all, their memory is charged to the decode's allowance instead
    /// ([`DecodeLimits::max_unbacked_bytes`]). Either way, `Vec::with_capacity(count)` is
    /// then bounded by the message's length.
    pub fn array_len_of<T>(
        &mut self,
        declared: i64,
        min_element_size: usize,
    ) -> Result<usize, DecodeError> {
        let n = self.array_len(declared)?;
        let available = self.remaining();
        // None: the elements may take no bytes on the wire.
        match available.checked_div(min_element_size) {
            Some(fits) if n <= fits => Ok(n),
            Some(_) => Err(DecodeError::new(
                DecodeErrorKind::LengthOverData {
                    value: declared,
                    min_element_size,
                    available,
                },
                self.pos,
            )),
            None => {
                // Zero-sized types still cost a loop turn each; count them as a byte.
                let element_bytes = std::mem::size_of::<T>().max(1);
                match n.checked_mul(element_bytes) {
                    Some(cost) if cost <= self.unbacked_budget => {
                        self.unbacked_budget -= cost;
                        Ok(n)
                    }
                    _ => Err(DecodeError::new(
                        DecodeErrorKind::LengthOverUnbackedBudget {
                            value: declared,
                            element_bytes,
                            budget_left: self.unbacked_budget,
                        },
                        self.pos,
                    )),
                }
            }
        }
    }

    /// How many elements to reserve for an array of `len` elements of at least `min_element_size`
    /// bytes each: never more than the bytes left could hold, so a lying size member cannot make
    /// us allocate more than the packet is long.
    pub fn capacity_hint(&self, len: usize, min_element_size: usize) -> usize {
        len.min(self.remaining() / min_element_size.max(1))
    }

    /// Reads and checks the 8-byte fingerprint that precedes a top-level message.
    pub fn expect_fingerprint(
        &mut self,
        type_name: &'static str,
        expected: u64,
    ) -> Result<(), DecodeError> {
        let at = self.pos;
        let found = self.get_u64()?;
        if found != expected {
            return Err(DecodeError::new(
                DecodeErrorKind::WrongFingerprint {
                    type_name,
                    expected,
                    found,
                },
                at,
            ));
        }
        Ok(())
    }
}

/// The fewest bytes an element takes whose fixed parts take `base` bytes and which holds, one
/// inside the other, arrays of the `counts` given by size members already decoded: `base`
/// times their product, saturating. A negative count counts as 0 here; the inner array's own
/// decode refuses it.
pub fn min_encoded_size(base: usize, counts: &[i64]) -> usize {
    counts.iter().fold(base, |size, &count| {
        size.saturating_mul(usize::try_from(count.max(0)).unwrap_or(usize::MAX))
    })
}

/// Collects exactly `N` decoded elements into an array. Used for fixed-size dimensions, which
/// may be longer than the sizes for which arrays implement `Default`.
pub fn collect_array<T, const N: usize>(
    mut element: impl FnMut(usize) -> Result<T, DecodeError>,
) -> Result<[T; N], DecodeError> {
    let mut items = Vec::with_capacity(N);
    for i in 0..N {
        items.push(element(i).map_err(|e| e.at_index(i))?);
    }
    match items.try_into() {
        Ok(array) => Ok(array),
        // The loop pushed exactly N elements.
        Err(_) => unreachable!("collect_array pushed N elements"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_string_is_five_bytes() {
        let mut e = Encoder::new();
        e.put_string("", "s").unwrap();
        assert_eq!(e.as_bytes(), &[0, 0, 0, 1, 0]);
    }

    #[test]
    fn string_round_trip_and_errors() {
        let mut e = Encoder::new();
        e.put_string("héllo", "s").unwrap();
        let bytes = e.into_bytes();
        let mut d = Decoder::new(&bytes, DecodeLimits::default());
        assert_eq!(d.get_string().unwrap(), "héllo");
        assert_eq!(d.remaining(), 0);

        let mut bad = bytes.clone();
        let last = bad.len() - 1;
        bad[last] = b'x';
        let err = Decoder::new(&bad, DecodeLimits::default())
            .get_string()
            .unwrap_err();
        assert_eq!(err.kind, DecodeErrorKind::StringNotTerminated);

        let invalid = [0, 0, 0, 2, 0xff, 0];
        let err = Decoder::new(&invalid, DecodeLimits::default())
            .get_string()
            .unwrap_err();
        assert_eq!(err.kind, DecodeErrorKind::InvalidUtf8);

        let zero = [0, 0, 0, 0];
        let err = Decoder::new(&zero, DecodeLimits::default())
            .get_string()
            .unwrap_err();
        assert!(matches!(err.kind, DecodeErrorKind::BadStringLength { .. }));
    }

    #[test]
    fn truncation_is_reported_with_offset() {
        let bytes = [0u8; 5];
        let mut d = Decoder::new(&bytes, DecodeLimits::default());
        d.get_i32().unwrap();
        let err = d.get_i32().unwrap_err();
        assert_eq!(err.offset, 4);
        assert_eq!(
            err.kind,
            DecodeErrorKind::Truncated {
                needed: 4,
                available: 1
            }
        );
    }

    #[test]
    fn lengths_are_checked_and_capacity_is_bounded_by_bytes() {
        let bytes = [0u8; 16];
        let d = Decoder::new(
            &bytes,
            DecodeLimits {
                max_array_len: 100,
                max_string_len: 10,
                ..Default::default()
            },
        );
        assert!(matches!(
            d.array_len(-1).unwrap_err().kind,
            DecodeErrorKind::NegativeLength { value: -1 }
        ));
        assert!(matches!(
            d.array_len(101).unwrap_err().kind,
            DecodeErrorKind::LengthOverLimit { .. }
        ));
        assert_eq!(d.array_len(100).unwrap(), 100);
        assert_eq!(d.capacity_hint(1_000_000, 8), 2);
    }

    #[test]
    fn array_lengths_are_backed_by_bytes_or_by_the_allowance() {
        let bytes = [0u8; 16];
        let limits = DecodeLimits {
            max_unbacked_bytes: 1000,
            ..Default::default()
        };
        let mut d = Decoder::new(&bytes, limits);
        assert!(matches!(
            d.array_len_of::<f64>(-1, 8).unwrap_err().kind,
            DecodeErrorKind::NegativeLength { value: -1 }
        ));
        assert_eq!(d.array_len_of::<f64>(2, 8).unwrap(), 2);
        assert_eq!(
            d.array_len_of::<f64>(3, 8).unwrap_err().kind,
            DecodeErrorKind::LengthOverData {
                value: 3,
                min_element_size: 8,
                available: 16
            }
        );
        // Elements of no wire size draw on 1000 + 8 * 16 bytes, across the whole decode.
        assert_eq!(d.array_len_of::<Vec<f64>>(40, 0).unwrap(), 40);
        assert_eq!(d.array_len_of::<Vec<f64>>(7, 0).unwrap(), 7);
        let err = d.array_len_of::<Vec<f64>>(1, 0).unwrap_err();
        assert_eq!(
            err.kind,
            DecodeErrorKind::LengthOverUnbackedBudget {
                value: 1,
                element_bytes: 24,
                budget_left: 0
            }
        );
        assert!(err.to_string().contains("array length 1 of elements"));
        // Zero-sized elements count a byte each.
        let mut d = Decoder::new(&[], limits);
        assert_eq!(d.array_len_of::<()>(1000, 0).unwrap(), 1000);
        assert!(d.array_len_of::<()>(1, 0).is_err());
    }

    #[test]
    fn min_encoded_size_multiplies_and_saturates() {
        assert_eq!(min_encoded_size(8, &[]), 8);
        assert_eq!(min_encoded_size(8, &[3, 2]), 48);
        assert_eq!(min_encoded_size(8, &[0, 5]), 0);
        assert_eq!(min_encoded_size(8, &[-4]), 0);
        assert_eq!(min_encoded_size(8, &[i64::MAX, i64::MAX]), usize::MAX);
    }

    #[test]
    fn field_paths_compose() {
        let e = DecodeError::new(DecodeErrorKind::InvalidUtf8, 3)
            .within("x")
            .within("pose")
            .at_index(2)
            .within("robots");
        assert_eq!(e.field, "robots[2].pose.x");
        assert!(e.to_string().contains("robots[2].pose.x"));
    }

    #[test]
    fn bad_boolean() {
        let err = Decoder::new(&[2], DecodeLimits::default())
            .get_bool()
            .unwrap_err();
        assert_eq!(err.kind, DecodeErrorKind::BadBoolean { value: 2 });
    }
}
