//! The trait every generated LCM type implements.

use crate::codec::{DecodeError, DecodeLimits, Decoder, EncodeError, Encoder};
use crate::value::Value;

/// An LCM message type: its fingerprint, its body codec and a dynamic view of its fields.
/// Any struct can be sent on its own, so nested types implement it too.
pub trait Message: Sized {
    /// The package-qualified LCM name, e.g. `stp.vision_frame`.
    const TYPE_NAME: &'static str;
    /// The fingerprint that precedes the encoded body, as LCM computes it.
    const FINGERPRINT: u64;
    /// Fewest bytes the body can take (all variable arrays empty, all strings empty).
    const MIN_ENCODED_SIZE: usize;

    /// Appends the body (without fingerprint) to `w`.
    fn encode_body(&self, w: &mut Encoder) -> Result<(), EncodeError>;
    /// Reads a body (without fingerprint).
    fn decode_body(r: &mut Decoder<'_>) -> Result<Self, DecodeError>;
    /// The message as a dynamic value.
    fn to_value(&self) -> Value;

    /// Fingerprint and body, ready to publish.
    fn encode(&self) -> Result<Vec<u8>, EncodeError> {
        let mut w = Encoder::with_capacity(8 + Self::MIN_ENCODED_SIZE);
        self.encode_into(&mut w)?;
        Ok(w.into_bytes())
    }

    /// Appends fingerprint and body to a reusable encoder.
    fn encode_into(&self, w: &mut Encoder) -> Result<(), EncodeError> {
        w.put_u64(Self::FINGERPRINT);
        self.encode_body(w)
    }

    /// Decodes a whole message with the default limits.
    fn decode(bytes: &[u8]) -> Result<Self, DecodeError> {
        Self::decode_with_limits(bytes, DecodeLimits::default())
    }

    /// Decodes a whole message, checking the fingerprint first. Bytes after the message are
    /// ignored, as every LCM implementation does.
    fn decode_with_limits(bytes: &[u8], limits: DecodeLimits) -> Result<Self, DecodeError> {
        let mut r = Decoder::new(bytes, limits);
        r.expect_fingerprint(Self::TYPE_NAME, Self::FINGERPRINT)?;
        Self::decode_body(&mut r)
    }
}

/// Reads the fingerprint of an encoded message, if it is long enough to have one.
pub fn fingerprint_of(bytes: &[u8]) -> Option<u64> {
    let head: [u8; 8] = bytes.get(..8)?.try_into().ok()?;
    Some(u64::from_be_bytes(head))
}
