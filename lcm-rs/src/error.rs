//! Errors of the LCM bindings.

use crate::codec::EncodeError;

#[derive(Debug, thiserror::Error)]
pub enum LcmError {
    #[error("cannot create LCM instance for `{url}`{hint}")]
    Create { url: String, hint: &'static str },
    #[error("provider URL `{0}` contains a NUL byte")]
    UrlNul(String),
    #[error("channel `{channel}` is invalid: {reason}")]
    BadChannel {
        channel: String,
        reason: &'static str,
    },
    #[error("message of {len} bytes on `{channel}` exceeds LCM's maximum of {max} bytes")]
    TooLarge {
        channel: String,
        len: usize,
        max: usize,
    },
    #[error("publishing on `{channel}` over `{url}` failed")]
    Publish { channel: String, url: String },
    #[error("subscribing to `{channel}` failed")]
    Subscribe { channel: String },
    #[error("handling messages on `{url}` failed")]
    Handle { url: String },
    #[error("encoding a message for `{channel}`: {source}")]
    Encode {
        channel: String,
        #[source]
        source: EncodeError,
    },
}

/// What the kernel needs for udpm when no route covers the multicast group.
pub(crate) const UDPM_HINT: &str =
    "; udpm needs a multicast route, e.g. `sudo ip route add 224.0.0.0/4 dev lo` \
(and `sudo ip link set lo up`) for a single host, or `dev <interface>` across hosts";
