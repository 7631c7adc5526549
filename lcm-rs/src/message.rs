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

/// What a tool needs to handle a type it only knows at run time: its name, its fingerprint, a
/// dynamic decoder, and a source of sample messages for tests.
#[derive(Clone, Copy)]
pub struct TypeInfo {
    pub name: &'static str,
    pub fingerprint: u64,
    /// Decodes a whole message (fingerprint included) into a dynamic value.
    pub decode_value: fn(&[u8], DecodeLimits) -> Result<Value, DecodeError>,
    /// Encodes a pseudo-random message of the type (fingerprint included) and returns it with
    /// its dynamic value.
    pub sample: fn(&mut crate::sample::SampleGen) -> (Vec<u8>, Value),
    /// Decodes a whole message and encodes it again.
    pub reencode: fn(&[u8], DecodeLimits) -> Result<Vec<u8>, DecodeError>,
}

impl std::fmt::Debug for TypeInfo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "TypeInfo({}, {:#018x})", self.name, self.fingerprint)
    }
}

fn decode_value<M: Message>(bytes: &[u8], limits: DecodeLimits) -> Result<Value, DecodeError> {
    M::decode_with_limits(bytes, limits).map(|m| m.to_value())
}

fn sample<M: Message + crate::sample::RandomSample>(
    g: &mut crate::sample::SampleGen,
) -> (Vec<u8>, Value) {
    let m = M::random_sample(g);
    // Samples are consistent by construction: every size member equals its arrays' length.
    let bytes = m.encode().unwrap_or_default();
    (bytes, m.to_value())
}

fn reencode<M: Message>(bytes: &[u8], limits: DecodeLimits) -> Result<Vec<u8>, DecodeError> {
    let m = M::decode_with_limits(bytes, limits)?;
    // A decoded message is consistent: its arrays were read with the lengths its size members give.
    Ok(m.encode().unwrap_or_default())
}

impl TypeInfo {
    pub const fn of<M: Message + crate::sample::RandomSample>() -> TypeInfo {
        TypeInfo {
            name: M::TYPE_NAME,
            fingerprint: M::FINGERPRINT,
            decode_value: decode_value::<M>,
            sample: sample::<M>,
            reencode: reencode::<M>,
        }
    }
}
